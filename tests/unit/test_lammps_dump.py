"""LAMMPS text dumps as trajectory SOURCE of granulex synth: read back exactly in SI and
granulex's axes through the sidecar or explicit units; bad files are one line and exit 2."""

import csv
import json

import numpy as np
import pytest

from granulex.apps.cli import main
from granulex.core.errors import OptionError
from granulex.io.lammps_dump import read_lammps_dump, write_sidecar

# 3 frames of 4 atoms (ids out of order in frame 2, as LAMMPS writes them unsorted), a box
# periodic in x and y, walls in z; atom 4 leaves the cell through x = 10 between steps 200 and 300
STEPS = (100, 200, 300)
ATOMS = {  # id -> LAMMPS (x, y, z) at each step
    1: [(1.0, 2.0, 3.0), (1.5, 2.0, 3.25), (2.0, 2.0, 3.5)],
    2: [(4.0, 0.5, 1.0), (4.0, 0.75, 1.0), (4.0, 1.0, 1.0)],
    3: [(7.25, 5.0, 6.0), (7.0, 5.5, 6.0), (6.75, 6.0, 6.0)],
    4: [(9.0, 3.0, 2.0), (9.75, 3.0, 2.0), (0.5, 3.0, 2.0)],  # +0.75 per 100 steps, wrapped
}
ORDER = ([1, 2, 3, 4], [3, 1, 4, 2], [1, 2, 3, 4])


def dump_text(steps=STEPS, order=ORDER, columns="id x y z", box="pp pp ff"):
    out = []
    for k, step in enumerate(steps):
        out += ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", "4", f"ITEM: BOX BOUNDS {box}",
                "0 10", "0 8", "0 12", f"ITEM: ATOMS {columns}"]
        out += [f"{i} {' '.join(repr(v) for v in ATOMS[i][k])}" for i in order[k]]
    return "\n".join(out) + "\n"


def write_dump(tmp_path, text=None, sidecar=True, name="cell.dump"):
    path = tmp_path / name
    path.write_text(dump_text() if text is None else text)
    if sidecar:  # LAMMPS y is the streamwise axis, z wall-normal, x the depth (a permutation)
        write_sidecar(path, length_unit_m=2e-3, time_unit_s=4e-3, timestep=0.5e-2, dump_every=100, diameter=1.0,
                      axes={"x": "y", "y": "z", "z": "x"})
    return path


def expected(order_axes=(0, 1, 2), L=1.0, dt=1.0):
    """(t, id, xyz) of the table above, sorted by time then id."""
    rows = [(STEPS[k] * dt, i, np.array(ATOMS[i][k])[list(order_axes)] * L) for k in range(3) for i in sorted(ATOMS)]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows]), np.array([r[2] for r in rows])


def sorted_rows(d):
    order = np.lexsort((d.ids, d.t))
    return d.t[order], d.ids[order], d.xyz[order]


def test_a_dump_is_read_exactly_in_si_and_granulex_axes_through_its_sidecar(tmp_path):
    d = read_lammps_dump(write_dump(tmp_path))
    t, ids, xyz = sorted_rows(d)
    # granulex x, y, z = LAMMPS y, z, x; lengths in 2 mm; a step is 0.5e-2 × 4 ms = 20 µs
    te, ie, xe = expected((1, 2, 0), L=2e-3, dt=2e-5)
    assert np.array_equal(ids, ie)
    np.testing.assert_allclose(t, te, rtol=1e-15)
    np.testing.assert_allclose(xyz, xe, rtol=1e-15)
    assert d.diameter == pytest.approx(2e-3)
    # the periodic LAMMPS x and y (granulex z and x) with their lo and length in metres; z has walls
    assert d.periods == (pytest.approx((0.0, 16e-3)), None, pytest.approx((0.0, 20e-3)))
    # the directory holding the dump is the same SOURCE
    assert np.array_equal(read_lammps_dump(tmp_path).xyz, d.xyz)


def test_without_a_sidecar_explicit_units_are_used_and_lammps_axes_kept(tmp_path):
    path = write_dump(tmp_path, sidecar=False, name="cell.lammpstrj")
    t, ids, xyz = sorted_rows(read_lammps_dump(path, length_unit=1e-3, timestep=1e-5))
    te, ie, xe = expected(L=1e-3, dt=1e-5)
    assert np.array_equal(ids, ie)
    np.testing.assert_allclose(t, te, rtol=1e-15)
    np.testing.assert_allclose(xyz, xe, rtol=1e-15)
    # explicit units also override a sidecar
    side = write_dump(tmp_path, name="other.dump")
    t2, _, xyz2 = sorted_rows(read_lammps_dump(side, length_unit=1e-3, timestep=1e-5))
    np.testing.assert_allclose(t2, te, rtol=1e-15)
    np.testing.assert_allclose(xyz2, expected((1, 2, 0), L=1e-3)[2], rtol=1e-15)


def _synth(tmp_path, source, *extra):
    return main(["--quiet", "synth", str(source), "--frames", "3", "--out", str(tmp_path / "syn"), "--diameter-px",
                 "8", *extra])


def test_synth_of_a_dump_without_sidecar_names_what_is_missing(tmp_path, capsys):
    path = write_dump(tmp_path, sidecar=False)
    assert _synth(tmp_path, path, "--diameter", "1 mm") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--length-unit and --timestep = missing" in err[0] and "cell.dump" in err[0]
    assert _synth(tmp_path, path, "--length-unit", "1 mm", "--diameter", "1 mm") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "granulex: --timestep = missing" in err[0] and "--length-unit" not in err[0]
    # a dimension error in an explicit unit names the option
    assert _synth(tmp_path, path, "--length-unit", "1 mm", "--timestep", "1 mm", "--diameter", "1 mm") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--timestep" in err[0]
    # no sidecar and no --diameter: the diameter is missing
    assert _synth(tmp_path, path, "--length-unit", "1 mm", "--timestep", "1e-5 s") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--diameter" in err[0]


def test_dump_units_on_another_source_are_refused(tmp_path, capsys):
    (tmp_path / "t.csv").write_text("t_s,id,x_m,y_m\n0,1,0,0\n1,1,1,1\n")
    assert _synth(tmp_path, tmp_path / "t.csv", "--diameter", "1 mm", "--timestep", "1 s") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--timestep" in err[0] and "LAMMPS dump" in err[0]


BAD = {
    "empty": ("", "at least one frame"),
    "binary": (b"\x00\xff\xfe\x00ITEM", "not text"),
    "no timestep item": (dump_text().replace("ITEM: TIMESTEP", "ITEM: STEP", 1), "line 1: 'ITEM: TIMESTEP'"),
    "step not a number": (dump_text().replace("\n100\n", "\nabc\n", 1), "line 2: one integer"),
    "no number of atoms": (dump_text().replace("ITEM: NUMBER OF ATOMS", "ITEM: ATOMS COUNT", 1),
                           "line 3: 'ITEM: NUMBER OF ATOMS'"),
    "triclinic box": (dump_text(box="xy xz yz pp pp ff"), "line 5: 'ITEM: BOX BOUNDS' with three"),
    "no positions": (dump_text(columns="id vx vy vz"), "columns id and x y z"),
    "short row": ("\n".join(dump_text().splitlines()[:10] + ["2 1.0 2.0"] + dump_text().splitlines()[11:]),
                  "line 11: 4 numbers (id x y z)"),
    "truncated": ("\n".join(dump_text().splitlines()[:-2]), "4 atom lines"),
    "not finite": (dump_text().replace("1.0 2.0 3.0", "nan 2.0 3.0", 1), "finite positions"),
}


@pytest.mark.parametrize("case", BAD)
def test_a_bad_dump_is_one_line_naming_the_file_and_the_fault(tmp_path, capsys, case):
    text, fault = BAD[case]
    path = tmp_path / "bad.dump"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    with pytest.raises(OptionError, match="bad.dump"):
        read_lammps_dump(path, length_unit=1e-3, timestep=1e-5)
    assert _synth(tmp_path, path, "--length-unit", "1 mm", "--timestep", "1e-5 s", "--diameter", "1 mm") == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.dump" in err[0] and fault in err[0], err


@pytest.mark.parametrize("sidecar, fault", [("{not json", "readable JSON sidecar"),
                                            ('{"format": "other"}', "granulex-lammps-dump-sidecar"),
                                            ('{"format": "granulex-lammps-dump-sidecar", "length_unit_m": 1, '
                                             '"time_unit_s": 1, "timestep": 1, "axes": {"x": "x", "y": "x", "z": "z"}}',
                                             "not a permutation")])
def test_a_bad_sidecar_is_one_line_naming_it(tmp_path, capsys, sidecar, fault):
    path = write_dump(tmp_path, sidecar=False)
    (tmp_path / "cell.json").write_text(sidecar)
    assert _synth(tmp_path, path) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cell.json" in err[0] and fault in err[0], err


def test_synth_frames_of_a_dump_follow_spheres_across_a_periodic_face(tmp_path):
    """Frames at the dump's steps and at quarters between them: truth positions are the dump's,
    and between samples the linear interpolation, across a periodic face by the nearest image,
    placed from the nearer sample (halfway: the earlier)."""
    path = write_dump(tmp_path, sidecar=False)
    # one step 10 µs, dumps every 100 steps = 1 ms: 4000 frames/s puts frames on and between them
    assert _synth(tmp_path, path, "--length-unit", "1 mm", "--timestep", "1e-5 s", "--diameter", "1 mm",
                  "--frame-rate", "4000/s", "--frames", "9") == 0
    with open(tmp_path / "syn" / "truth.csv") as fh:
        rows = list(csv.DictReader(fh))
    got = {(int(r["frame"]), int(r["id"])): (float(r["x_m"]), float(r["y_m"]), float(r["t_s"])) for r in rows}
    box = np.array([10.0, 8.0])  # LAMMPS x and y are periodic
    for k in range(9):
        a, q = divmod(k, 4)
        for i in ATOMS:
            p = np.array(ATOMS[i][a])[:2]
            if q:
                step = np.array(ATOMS[i][a + 1])[:2] - p
                step -= box * np.round(step / box)
                p = p + q / 4 * step if q <= 2 else np.array(ATOMS[i][a + 1])[:2] - (1 - q / 4) * step
            x, y, t = got[(k, i)]
            assert t == pytest.approx(1e-3 + 0.25e-3 * k, rel=1e-12)
            assert (x, y) == pytest.approx(tuple(1e-3 * p), rel=1e-9, abs=1e-15), (k, i)
    # atom 4 leaving through x = 10: from x = 9.75 a quarter on at 9.9375, halfway at 10.125 (just
    # beyond the face), then at 0.3125 on the far side (never in the middle of the cell, near 5)
    assert [got[(k, 4)][0] for k in (5, 6, 7)] == pytest.approx([9.9375e-3, 10.125e-3, 0.3125e-3])
    camera = json.loads((tmp_path / "syn" / "camera.json").read_text())
    assert camera["diameter_m"] == 1e-3 and camera["source"] == str(path)

"""The DEM bridge (granulex dem / granulex compare): the cell it builds from a scene, always;
a tiny LAMMPS run (about 200 spheres, seconds) when the ``dem`` extra is installed."""

import csv
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from granulex.apps.cli import main
from granulex.apps.dem import setup
from granulex.apps.dem.engine import unavailable_reason
from granulex.core.errors import SceneError
from granulex.io.scene import Scene

from ..conftest import example_dict


def cell(arrangement="square", nu=0.3, Y="8 mm", wall_type="bumpy_spheres", gap="0 mm", **extra):
    """A shear cell between walls of 1 mm spheres (σ = 1 mm), H = Y − 2σ."""
    wall = {"type": wall_type, "bump_diameter": "1 mm", "bump_gap": gap, "restitution": 0.9}
    if wall_type == "bumpy_spheres":
        wall["arrangement"] = arrangement
    return {"title": "tiny DEM cell", "particles": {"diameter": "1 mm", "density": "2500 kg/m^3", "restitution": 0.9},
            "geometry": {"type": "channel", "bump_centre_separation": Y},
            "walls": {"bottom": dict(wall, velocity="-0.5 m/s", **extra), "top": dict(wall, velocity="0.5 m/s", **extra)},
            "flow": {"mean_volume_fraction": nu}}


# ------------------------------------------------------------------ the cell (no LAMMPS needed)
def test_cell_holds_the_scenes_mean_volume_fraction_and_lattices():
    case = setup.case_from_scene(Scene.from_dict(cell(Y="14 mm")), particles=600)
    assert case.H == 12.0 and case.Lx == round(case.Lx) and case.Lz == round(case.Lz)  # whole lattice periods
    assert case.n_flow == round(0.3 * case.H * case.Lx * case.Lz / (math.pi / 6))
    assert case.y_flow == (1.0, 13.0)
    # head-on impact at v_ref = U/2 compresses by δ = 0.1 % σ: k = m (v_ref/δ)²; 25 steps per contact
    assert case.stiffness == pytest.approx((0.5 / 1e-3) ** 2)
    assert case.dt == pytest.approx(math.pi * math.sqrt(0.5 / case.stiffness) / 25)
    rng = np.random.default_rng(0)
    sq = setup.wall_sphere_centres(case.walls[0], case.Lx, case.Lz, rng)
    assert len(sq) == case.Lx * case.Lz and np.all(sq[:, 1] == 0.0)


def _nearest(points, Lx, Lz):
    d = np.abs(points[:, None, [0, 2]] - points[None, :, [0, 2]])
    d = np.minimum(d, np.array([Lx, Lz]) - d)
    r = np.hypot(d[..., 0], d[..., 1])
    np.fill_diagonal(r, np.inf)
    return r.min(axis=1)


def test_hexagonal_and_random_walls_and_cylinder_rows():
    rng = np.random.default_rng(1)
    hexa = setup.case_from_scene(Scene.from_dict(cell("hexagonal", gap="0.2 mm")), size=8.0)
    w = hexa.walls[0]
    pts = setup.wall_sphere_centres(w, hexa.Lx, hexa.Lz, rng)
    assert np.allclose(_nearest(pts, hexa.Lx, hexa.Lz), w.spacing)  # every bump has neighbours d + s away
    assert len(pts) == pytest.approx(hexa.Lx * hexa.Lz / (w.spacing**2 * math.sqrt(3) / 2), rel=1e-9)
    rnd = setup.case_from_scene(Scene.from_dict(cell("random", gap="0.5 mm")), size=10.0)
    pts = setup.wall_sphere_centres(rnd.walls[0], rnd.Lx, rnd.Lz, rng)
    assert _nearest(pts, rnd.Lx, rnd.Lz).min() >= 1.0 and len(pts) == round(100 / 1.5**2)
    with pytest.raises(SceneError, match="random sequential"):  # touching random spheres cannot be placed
        setup.wall_sphere_centres(setup.case_from_scene(Scene.from_dict(cell("random"))).walls[0], 10, 10, rng)
    cyl = setup.case_from_scene(Scene.from_dict(cell(wall_type="bumpy_frictionless")), size=8.0)
    rows = setup.wall_sphere_centres(cyl.walls[0], cyl.Lx, cyl.Lz, rng)
    assert sorted(set(rows[:, 0])) == list(np.arange(8.0)) and cyl.walls[0].kind == "cylinders"
    # ripple of a row (spacing d/10): a sphere between two row spheres sits d²/(400(d + σ)) lower
    dz = np.diff(np.unique(rows[:, 2]))[0]
    assert dz == pytest.approx(0.1, rel=0.02) and (1 - math.sqrt(1 - dz**2 / 4)) > 1e-3


def _side_walls(d):
    d["geometry"]["side_wall_gap"] = "10 mm"
    d["walls"].update(front={"type": "flat", "restitution": 0.9}, rear={"type": "flat", "restitution": 0.9})


def _flat_top(d):
    d["walls"]["top"] = {"type": "flat", "restitution": 0.9, "velocity": "0.5 m/s"}


@pytest.mark.parametrize("change,field", [
    (_side_walls, "geometry.type"), (lambda d: d["flow"].update(body_force="1 m/s^2"), "flow.body_force"),
    (_flat_top, "walls.top.type")])
def test_cells_the_bridge_cannot_build_say_why(change, field):
    d = cell()
    change(d)
    with pytest.raises(SceneError) as err:
        setup.case_from_scene(Scene.from_dict(d))
    assert err.value.field == field
    annulus = example_dict("couette_fig3_5")
    with pytest.raises(SceneError) as err:
        setup.case_from_scene(Scene.from_dict(annulus))
    assert err.value.field == "geometry.type"


def test_tangential_damping_reproduces_the_tangential_restitution():
    # a sticking impact on a linear spring k_t = 2k/7 (effective mass 2m/7): the damping ratio
    # that returns −β₀ of the tangential velocity after half a period
    for beta in (0.2, 0.4, 0.8):
        model = setup._tangential(0.1, beta, 1e5, 0.9)
        k_t, x_gamma = map(float, model.split()[2:4])
        zeta_n = -math.log(0.9) / math.sqrt(math.pi**2 + math.log(0.9) ** 2)
        zeta_t = x_gamma * zeta_n / (2 / 7)  # γ_t = x γ_n, ζ = γ/(2√(k m)) with k_t m_t = (2/7)² k m
        assert k_t == pytest.approx(2e5 / 7)
        assert math.exp(-math.pi * zeta_t / math.sqrt(1 - zeta_t**2)) == pytest.approx(beta, rel=1e-5)


# ------------------------------------------------------------------ LAMMPS
REASON = unavailable_reason()
needs_lammps = pytest.mark.skipif(REASON is not None, reason=f"DEM extra not usable: {REASON}")


@needs_lammps
def test_the_mpi_library_needs_no_loader_path():
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    code = "from granulex.apps.dem.engine import unavailable_reason as r; import sys; sys.exit(r() is not None)"
    assert subprocess.run([sys.executable, "-c", code], env=env).returncode == 0


@needs_lammps
def test_tiny_dem_run_and_comparison(tmp_path, capsys):
    from tests.integration.test_cli import _write

    scene = _write(tmp_path, cell())
    out = tmp_path / "dem"
    assert main(["dem", str(scene), "--out", str(out), "--time", "12", "--particles", "200", "--blocks", "4"]) == 0
    progress = [line for line in capsys.readouterr().err.splitlines() if "% of" in line]
    assert len(progress) >= 9 and "100 %" in progress[-1]  # off a terminal: a line per tenth of the run
    summary = json.loads((out / "dem_summary.json").read_text())
    with open(out / "dem_profiles.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0])[:4] == ["y_over_H", "nu", "u_over_U", "sqrtT_over_U"]  # the Solution's column names
    case = summary["case"]
    assert 150 <= case["flow_spheres"] <= 260
    # every sphere is in a bin: Σν Δy / H over the whole profile is the scene's ν̄
    width = summary["case"]["H_over_sigma"] / round(summary["case"]["H_over_sigma"] / 0.5)
    assert sum(float(r["nu"]) for r in rows) * width / case["H_over_sigma"] == pytest.approx(0.3, rel=0.02)
    assert summary["overlap_max_over_sigma"] <= 1e-3  # the stiffness keeps overlaps below 0.1 % σ
    bottom, top = summary["walls"]
    # the walls drag the flow: the flow is faster than the bottom wall and slower than the top
    assert bottom["slip_over_U"] > 0 > top["slip_over_U"]
    assert bottom["stress_ratio"] < 0 < top["stress_ratio"] and bottom["N_over_rhosU2"] > 0 < top["N_over_rhosU2"]
    assert bottom["S_Pa"] == pytest.approx(bottom["S_over_rhosU2"] * 2500 * 1.0**2)
    # the start is recorded: the scene's continuum solution (ordered walls: the quadrature by default)
    assert summary["provenance"]["start"]["flux_models"] == ["quadrature", "quadrature"]
    assert "steady" in summary["steadiness"] and len(summary["steadiness"]["quantities"]["nu_c"]["blocks"]) == 4
    assert (out / "dem_profiles.png").stat().st_size > 0
    sol = tmp_path / "sol"
    assert main(["run", str(scene), "--out", str(sol)]) == 0
    capsys.readouterr()
    assert main(["compare", str(out), str(sol)]) == 0
    table = capsys.readouterr().out
    assert "T_c/U^2" in table and "S/N (top)" in table and (out / "compare.png").is_file()
    rows = json.loads((out / "compare.json").read_text())
    tc = next(r for r in rows if r["quantity"] == "T_c/U^2")
    assert tc["relative_error"] == pytest.approx((tc["continuum"] - tc["dem"]) / tc["dem"])


def test_compare_names_a_wrong_directory(tmp_path, capsys):
    assert main(["compare", str(tmp_path), str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "DEM_DIR" in err


def test_without_lammps_the_dem_command_says_how_to_install(tmp_path, capsys, monkeypatch):
    from granulex.apps.dem import engine
    from tests.integration.test_cli import _write

    monkeypatch.setattr(engine, "unavailable_reason", lambda: "the Python module lammps is not installed; "
                                                              + engine.INSTALL_HINT)
    assert main(["dem", str(_write(tmp_path, cell())), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and 'pip install "granulex[dem]"' in err
    assert not (tmp_path / "o").exists()


@needs_lammps
def test_dem_dump_is_a_synth_source_whose_frames_are_the_dump(tmp_path, capsys):
    """granulex dem --dump-every N: LAMMPS writes the flow spheres every N production steps, the
    sidecar puts them in SI; granulex synth of the output directory draws them where the dump
    has them (frames at the dump's instants)."""
    from tests.integration.test_cli import _write

    scene = _write(tmp_path, cell())
    out = tmp_path / "dem"
    assert main(["--quiet", "dem", str(scene), "--out", str(out), "--time", "4", "--particles", "100", "--blocks", "2",
                 "--dump-every", "200"]) == 0
    summary = json.loads((out / "dem_summary.json").read_text())
    side = json.loads((out / "trajectories.json").read_text())
    # σ = 1 mm, U = 1 m/s: the cell's lj units in SI, and its time step
    assert side["length_unit_m"] == 1e-3 and side["time_unit_s"] == pytest.approx(1e-3)
    assert side["timestep"] == summary["case"]["dt_over_sigma_per_U"] and side["diameter_m"] == 1e-3
    assert side["axes"] == {"x": "x", "y": "y", "z": "z"} and side["dump_every_steps"] == 200
    frames = {}  # step -> {id: (x, y, z)} in σ, read here from the documented text format
    for chunk in (out / "trajectories.dump").read_text().split("ITEM: TIMESTEP\n")[1:]:
        lines = chunk.splitlines()
        assert lines[7] == "ITEM: ATOMS id x y z"
        frames[int(lines[0])] = {int(r.split()[0]): tuple(map(float, r.split()[1:])) for r in lines[8:]}
    steps = sorted(frames)
    assert set(np.diff(steps)) == {200} and len(steps) >= 50  # production only: about 70 % of the run
    n = summary["case"]["flow_spheres"]
    assert all(sorted(f) == list(range(1, n + 1)) for f in frames.values())  # the flow spheres, no wall sphere
    x = np.array([p for f in frames.values() for p in f.values()])
    # wrapped into the periodic cell (LAMMPS wraps at re-neighbouring: at most the skin, 0.2σ, beyond a face)
    assert -0.2 < x[:, 0].min() < 0.5 and summary["case"]["Lx_over_sigma"] - 0.5 < x[:, 0].max() < \
        summary["case"]["Lx_over_sigma"] + 0.2
    y0, y1 = 1.0, 7.0  # the flow boundaries (sphere centres) of this cell, in σ from the bottom bump centres
    assert y0 - 0.5 < x[:, 1].min() and x[:, 1].max() < y1 + 0.5
    F = 1.0 / (side["timestep_s"] * 200)
    syn = tmp_path / "syn"
    assert main(["--quiet", "synth", str(out), "--frames", "4", "--out", str(syn), "--frame-rate", f"{F!r}/s",
                 "--diameter-px", "10"]) == 0
    with open(syn / "truth.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4 * n and len(list(syn.glob("frame_*.png"))) == 4
    for r in rows:
        p = frames[steps[int(r["frame"])]][int(r["id"])]
        assert float(r["x_m"]) == pytest.approx(1e-3 * p[0], rel=1e-7, abs=1e-12)
        assert float(r["y_m"]) == pytest.approx(1e-3 * p[1], rel=1e-7, abs=1e-12)
        assert float(r["z_over_d"]) == pytest.approx(p[2], abs=1e-4)
        assert float(r["t_s"]) == pytest.approx(steps[int(r["frame"])] * side["timestep_s"], rel=1e-8)  # %.9g

"""Synthetic image sequences and the §6.1 tracker (the 'measure' extra: scikit-image, trackpy, tqdm).

A 20-frame sequence of the Fig. 3.2 cell at 34 pixels per diameter (Fig. 6.1) is rendered
and tracked; the tracker is held to the targets of the issue against the known truth.
"""

import csv
import inspect
import json
import math
import tracemalloc

import numpy as np
import pytest

pytest.importorskip("skimage", reason="the tracker needs scikit-image (pip install 'granulex[measure]')")
pytest.importorskip("tqdm", reason="synth and track show progress with tqdm (pip install 'granulex[measure]')")

from PIL import Image  # noqa: E402

from granulex.apps.cli import main  # noqa: E402
from granulex.apps.measure.synth import synthesize  # noqa: E402
from granulex.apps.measure.track import frame_paths, read_frames, track  # noqa: E402
from granulex.apps.measure.validate import compare_detections, compare_links  # noqa: E402
from granulex.core.errors import OptionError  # noqa: E402

FRAMES = 20


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    out = tmp_path_factory.mktemp("synth")
    camera = synthesize("rectilinear_fig3_2", out, frames=FRAMES, points=64, quiet=True)
    return out, camera


@pytest.fixture(scope="module")
def tracked(sequence, tmp_path_factory):
    frames, _ = sequence
    return track(frames, tmp_path_factory.mktemp("track"), diameter_px=34, tracking_limit=0.25, quiet=True)


def test_synthetic_frames_are_8_bit_greyscale_with_truth_and_camera(sequence):
    out, camera = sequence
    paths = frame_paths(out)
    assert len(paths) == FRAMES
    with Image.open(paths[0]) as im:
        assert im.mode == "L" and im.size == (camera["width_px"], camera["height_px"])
        img = np.asarray(im)
    assert img.min() < 40 and img.max() == 255  # dark gaps and saturated specular spots
    assert camera["diameter_px"] == pytest.approx(34.0) and camera["F_over_F0"] == pytest.approx(1.25)
    with open(out / "truth.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert {int(r["frame"]) for r in rows} == set(range(FRAMES))
    # centres in pixels and metres agree with the camera's mapping
    r = rows[5]
    p = camera["pixel_size_m"]
    assert float(r["y_m"]) == pytest.approx(camera["y_top_m"] - (float(r["y_px"]) + 0.5) * p, abs=1e-8)
    # velocities in U: the flow of the solution (u/U between the walls' 0 and 1)
    vx = np.array([float(r["vx_over_U"]) for r in rows])
    assert 0.0 < vx.mean() < 1.0
    # the written flow is a source again
    assert json.loads((out / "flow" / "summary.json").read_text())["scales"]["U_m_per_s"] == pytest.approx(0.8)


def test_hard_sphere_sample_has_no_overlaps_and_collides(sequence):
    """The default 'contact' sample: no two centres closer than d (beyond the ≤ 2% of d a pair
    may move into each other in a substep), and collisions happen."""
    out, camera = sequence
    from scipy.spatial.distance import pdist

    with open(out / "truth.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["frame"] == "3"]
    xyz = np.array([[float(r["x_m"]), float(r["y_m"]), float(r["z_over_d"]) * camera["diameter_m"]] for r in rows])
    assert pdist(xyz).min() > 0.95 * camera["diameter_m"]
    assert np.mean([int(r["collisions"]) for r in rows]) > 0.05


def test_tracker_meets_the_detection_targets(sequence, tracked):
    """≥ 95% of the unoccluded spheres detected, centre error ≤ 0.5 px rms, at most one false
    detection per frame (34 pixels per diameter, two specular spots per sphere)."""
    frames, _ = sequence
    rep = compare_detections(tracked.out / "tracks.csv", frames / "truth.csv", 34)
    assert rep.unoccluded > 300
    assert rep.detection_rate >= 0.95, rep.describe()
    assert rep.centre_error_rms_px <= 0.5, rep.describe()
    assert rep.false_per_frame <= 1.0, rep.describe()


def test_links_follow_one_sphere_and_measure_its_displacement(sequence, tracked):
    """A link joins the same true sphere in two frames (all but ≤ 1%: partly occluded spheres
    can swap), and the tracked displacement is the true one to a fraction of a pixel."""
    frames, camera = sequence
    links = compare_links(tracked.out / "tracks.csv", frames / "truth.csv", 34)
    assert len(links.tracked) > 400 and links.wrong <= 0.01 * len(links.tracked)
    assert links.noise_px < 0.3
    assert np.max(np.linalg.norm(links.true, axis=1)) <= 0.25 * 34 + 1.0  # nothing beyond L_tr (+ noise)


def test_strip_statistics_are_the_links_pooled_by_strip(sequence, tracked):
    """strips.csv: the samples of the strips are the links (but the few whose mean position is
    beyond a wall's sphere-centre plane); values in px/frame, m/s and U."""
    frames, camera = sequence
    s = tracked.strips
    assert 0.99 * tracked.summary["velocity_samples"] <= np.nansum(s["samples"]) <= tracked.summary["velocity_samples"]
    p, F, U = camera["pixel_size_m"], camera["frame_rate_per_s"], camera["U_m_per_s"]
    np.testing.assert_allclose(s["u_x_m_per_s"], s["u_x_px_per_frame"] * p * F, rtol=1e-12)
    np.testing.assert_allclose(s["u_x_over_U"], s["u_x_px_per_frame"] * p * F / U, rtol=1e-12)
    with open(tracked.out / "tracks.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert {"track", "frame", "x_px", "y_px", "x_m", "y_m"} <= set(rows[0])
    # near the fixed wall u_x/U is small and positive (the solution's 0.07-0.14 there)
    assert 0.0 < s["u_x_over_U"][0] < 0.2
    assert (tracked.out / "overlay.png").read_bytes()[:4] == b"\x89PNG"


def test_trackpy_linker_agrees_with_the_nearest_linker(sequence, tracked, tmp_path):
    pytest.importorskip("trackpy", reason="the alternative linker is trackpy's (pip install 'granulex[measure]')")
    frames, _ = sequence
    other = track(frames, tmp_path, diameter_px=34, tracking_limit=0.25, linker="trackpy", quiet=True)
    assert other.summary["detections"] == tracked.summary["detections"]
    # below L_tr = d/4 no two spheres compete for a trajectory: the same links
    assert other.summary["velocity_samples"] == tracked.summary["velocity_samples"]


def test_neighbourhood_search_rescans_periodically(sequence, tracked, tmp_path):
    """rescan_every = 5: four full scans in 20 frames; between them only tracked spheres are
    followed, so the population can only shrink and no more is detected than by full scans."""
    frames, _ = sequence
    r = track(frames, tmp_path, diameter_px=34, tracking_limit=0.25, rescan_every=5, quiet=True)
    assert r.summary["full_scans"] == FRAMES // 5
    assert r.summary["detections"] <= tracked.summary["detections"]
    assert r.summary["velocity_samples"] > 0.5 * tracked.summary["velocity_samples"]


def test_frames_are_read_one_at_a_time(sequence, tmp_path):
    """read_frames is a generator, and tracking 3× the frames does not need 3× the memory."""
    frames, _ = sequence
    assert inspect.isgenerator(read_frames(frame_paths(frames)))
    peaks = []
    for n in (5, 15):
        sub = tmp_path / f"n{n}"
        sub.mkdir()
        for p in frame_paths(frames)[:n]:
            (sub / p.name).write_bytes(p.read_bytes())
        tracemalloc.start()
        track(sub, tmp_path / f"out{n}", diameter_px=34, tracking_limit=0.25, quiet=True)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    assert peaks[1] < 1.5 * peaks[0], peaks


def test_trajectory_csv_source(tmp_path):
    """Trajectories from a CSV: two spheres in uniform motion are rendered where the CSV puts
    them and tracked at their velocity (each link within 0.3 px, their mean within 0.05 px)."""
    path = tmp_path / "traj.csv"
    with open(path, "w") as fh:
        fh.write("t_s,id,x_m,y_m\n")
        for k in range(11):
            t = k * 1e-3
            fh.write(f"{t},1,{0.004 + 0.2 * t},{0.004}\n{t},2,{0.012 - 0.1 * t},{0.0085 + 0.05 * t}\n")
    out = tmp_path / "frames"
    cam = synthesize(path, out, frames=10, frame_rate="1000/s", diameter="2 mm", diameter_px=30, quiet=True)
    r = track(out, tmp_path / "t", diameter_px=30, tracking_limit=0.3, quiet=True)
    links = compare_links(r.out / "tracks.csv", out / "truth.csv", 30)
    assert len(links.tracked) == 18 and links.wrong == 0
    px_per_frame = 1e-3 / cam["pixel_size_m"]  # (m/s) -> px/frame at 1000 frames/s
    speeds = np.sort(np.linalg.norm(links.tracked, axis=1))
    for part, v in ((speeds[:9], math.hypot(0.1, 0.05)), (speeds[9:], 0.2)):
        assert np.all(np.abs(part - v * px_per_frame) < 0.3)
        assert abs(part.mean() - v * px_per_frame) < 0.05


def test_bad_frames_directories_are_one_line_errors(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(OptionError) as err:
        track(empty, tmp_path / "o", diameter_px=34, tracking_limit=0.25, quiet=True)
    assert err.value.field == "FRAMES_DIR"
    mixed = tmp_path / "mixed"
    mixed.mkdir()
    Image.fromarray(np.zeros((40, 50), np.uint8)).save(mixed / "a.png")
    Image.fromarray(np.zeros((41, 50), np.uint8)).save(mixed / "b.png")
    with pytest.raises(OptionError) as err:
        track(mixed, tmp_path / "o", diameter_px=34, tracking_limit=0.25, quiet=True)
    assert "one size" in err.value.expected and "b.png" in str(err.value.value)
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "a.png").write_bytes(b"not an image")
    for argv, option in ((["track", str(broken), "--diameter-px", "34", "--tracking-limit", "0.25", "--out",
                           str(tmp_path / "o")], "a.png"),
                         (["track", str(empty), "--diameter-px", "34", "--tracking-limit", "0.25", "--out",
                           str(tmp_path / "o")], "FRAMES_DIR"),
                         (["track", str(mixed), "--diameter-px", "34", "--tracking-limit", "-1", "--out",
                           str(tmp_path / "o")], "--tracking-limit"),
                         (["synth", "rectilinear_fig3_2", "--frames", "0", "--out", str(tmp_path / "s")], "--frames"),
                         (["synth", "rectilinear_fig3_2", "--frames", "2", "--frame-rate", "1000", "--out",
                           str(tmp_path / "s")], "--frame-rate")):
        assert main(argv) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and option in lines[0], lines


def test_cli_synth_and_track_show_progress(tmp_path, capsys):
    assert main(["synth", "rectilinear_fig3_2", "--frames", "3", "--width-px", "120", "--out", str(tmp_path / "s")]) == 0
    captured = capsys.readouterr()
    assert "synth: rendering" in captured.err and "3 frames of 120" in captured.out
    assert main(["track", str(tmp_path / "s"), "--diameter-px", "34", "--tracking-limit", "0.25", "--out",
                 str(tmp_path / "t")]) == 0
    captured = capsys.readouterr()
    assert "track" in captured.err and "against truth.csv" in captured.out


def test_poisson_collisions_happen_at_the_rate_7_9(tmp_path):
    """collisions='poisson' draws collisions at f_coll (7.9) at each sphere's position: the
    counted collisions per sphere and frame are α = f_coll/F within 4 Poisson standard errors;
    images=False writes the truth alone."""
    from granulex.apps.measure.profile import FlowProfile

    prof = FlowProfile.load("rectilinear_fig3_2", points=32)
    synthesize(prof, tmp_path, frames=30, collisions="poisson", images=False, quiet=True)
    assert not list(tmp_path.glob("*.png"))
    with open(tmp_path / "truth.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["frame"] != "0"]
    counts = np.array([int(r["collisions"]) for r in rows])
    expected = prof.collision_frequency(np.array([float(r["y_m"]) for r in rows])) / 1000.0
    assert abs(counts.sum() - expected.sum()) < 4 * math.sqrt(expected.sum())


def test_centres_relocated_to_pixel_centres_add_6_20(tmp_path):
    """The thesis's design of Fig. 6.3: every true centre moved to the centre of its pixel
    before the two-frame velocity is taken adds (pF)²/6 (6.20) to T_xx, paired sphere by
    sphere with the true-centre velocity; here at 12 pixels per diameter in the Fig. 3.2
    cell, where the displacements spread over several pixels (the validity of 6.20), each
    quarter of the cell within 4 batch-means standard errors (the measured z are below 1).
    The y-velocities from the true centres are blurred as the Poisson form of (6.30) says."""
    from granulex.apps.measure import errors as E
    from granulex.apps.measure.profile import FlowProfile
    from granulex.apps.measure.validate import truth_displacements

    prof = FlowProfile.load("rectilinear_fig3_2", points=32)
    cam = synthesize(prof, tmp_path, frames=30, collisions="poisson", images=False, diameter_px=12, quiet=True)
    moved = truth_displacements(tmp_path, np.linspace(0.0, 1.0, 5))
    theory = E.pixel_temperature_error(cam["pixel_size_m"], cam["frame_rate_per_s"]) / np.array(moved["T_instant"])
    z = (np.array(moved["pixel_error"]) - theory) / np.array(moved["pixel_error_se"])
    assert np.all(theory > 0.3) and np.all(np.abs(z) < 4.0), (moved["pixel_error"], theory, z)
    # the same true displacements in y are blurred by the Poisson collisions at (7.9) (Fig. 6.4's triangles)
    y = 0.5 * (np.linspace(0.0, 1.0, 5)[1:] + np.linspace(0.0, 1.0, 5)[:-1]) * prof.H
    blur = E.poisson_collision_factor(prof.collision_frequency(y) / cam["frame_rate_per_s"])
    z_yy = (np.array(moved["ratio_yy"]) - blur) / np.array(moved["ratio_yy_se"])
    assert np.all(blur < 0.92) and np.all(np.abs(z_yy) < 4.0), (moved["ratio_yy"], blur, z_yy)

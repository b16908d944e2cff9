"""The frame-rate trade-off and the virtual camera (core dependencies only)."""

import csv
import json
import math

import numpy as np
import pytest

from granulex.apps.cli import main
from granulex.apps.measure import errors as E
from granulex.apps.measure.camera import Camera, camera_window, measure_solution, predict
from granulex.apps.measure.profile import FlowProfile
from granulex.core.errors import OptionError

FIG65 = dict(u_over_U=0.5, sqrtT_over_U=0.08, nu=0.3, tracking_limit=0.25)


def test_fig_6_5_statements_hold_for_100_pixels_per_diameter():
    """Fig. 6.5's caption: a frame-rate window at ±10%, none at ±5%; at the window's ends the
    largest single error is the tolerance: at the low end the collision error (and, by a
    coincidence of this state, tracking within 0.01%), at the high end the pixel error."""
    ten = camera_window(**FIG65, diameter_px=100, tolerance=0.10, speed="0.8 m/s", diameter="2 mm")
    lo, hi = ten.interval
    for x in (lo, hi):
        r = E.relative_errors(x, u_star=0.5, T_star=0.0064, G=float(E.radial_G(0.3)), d_over_p=100, Ltr_over_d=0.25,
                              window="circle")
        assert max(abs(float(np.ravel(r[k])[0])) for k in ("tracking", "pixel", "collisions")) == pytest.approx(0.10, abs=1e-7)
    # collisions: α/3 = 0.1 at α = f_coll d/(2U F/F0) with f_coll of (6.24)
    assert lo == pytest.approx(24 / math.sqrt(math.pi) * float(E.radial_G(0.3)) * 0.08 / (2 * 0.3), rel=1e-4)
    # pixels: (2/3)(F/F0 / (d/p))² / T* = 0.1
    assert hi == pytest.approx(100 * math.sqrt(0.1 * 0.0064 * 1.5), rel=1e-6)
    assert ten.frames_per_second(lo) == pytest.approx(lo * 2 * 0.8 / 2e-3)
    five = camera_window(**FIG65, diameter_px=100, tolerance=0.05)
    assert five.interval is None and five.best_error > 0.05
    assert "no frame rate keeps every error" in five.describe()


def test_coarser_pixels_close_the_window():
    """At the experiment's 41 pixels per diameter the pixel error meets the collision error
    above 10%: the window closes (the reason Fig. 6.5 needs finer pixels)."""
    assert camera_window(**FIG65, diameter_px=41, tolerance=0.10).interval is None
    wider = [camera_window(**FIG65, diameter_px=dp, tolerance=0.1).interval[1] for dp in (60, 100, 200)]
    assert wider == sorted(wider)


def test_combined_criterion_bounds_the_error_of_everything_together():
    w = camera_window(**FIG65, diameter_px=41, tolerance=0.10, criterion="combined")
    for x in w.interval:
        r = E.relative_errors(x, u_star=0.5, T_star=0.0064, G=float(E.radial_G(0.3)), d_over_p=41, Ltr_over_d=0.25,
                              window="circle")
        assert abs(float(np.ravel(r["combined"])[0])) == pytest.approx(0.10, abs=1e-7)


@pytest.mark.parametrize("kw, field", [
    (dict(tracking_limit=0.0), "tracking_limit"), (dict(tracking_limit=-1), "tracking_limit"),
    (dict(tolerance=1.5), "tolerance"), (dict(nu=0.7), "nu"), (dict(window="square"), "window"),
    (dict(speed="0.8 m/s"), "diameter"), (dict(speed="0.8", diameter="2 mm"), "speed"),
])
def test_camera_window_rejects_bad_input_naming_the_field(kw, field):
    args = dict(FIG65, diameter_px=34, **kw)
    with pytest.raises(OptionError) as err:
        camera_window(**args)
    assert err.value.field == field


def uniform_shear(u0=0.3, gamma_H=0.4, sqrtT=0.1, nu=0.3, H=14e-3, d=2e-3, U=0.8):
    """A flow of uniform T and ν with a linear u (u/U = u0 + gamma_H (y/H - ½))."""
    y = np.linspace(0.0, 1.0, 201)
    return FlowProfile("uniform shear", y, u0 + gamma_H * (y - 0.5), np.full(y.size, sqrtT), np.full(y.size, nu),
                       d, U, H)


def test_virtual_camera_contributions_are_the_equations_of_chapter_6():
    prof = uniform_shear()
    cam = Camera(frame_rate=900.0, pixel_size=2e-3 / 34, tracking_limit=0.25, strip=2e-3)
    c = measure_solution(prof, cam).columns
    U, T = prof.U, (0.1 * prof.U) ** 2
    gamma = 0.4 * U / prof.H
    full = c["y_high_over_H"] - c["y_low_over_H"] > 0.99 * 2e-3 / prof.H
    # (6.35): γ²δ²/12 in every full strip; (6.20); (6.30) with f_coll of (6.24)
    np.testing.assert_allclose(c["dT_xx_strip_over_U2"][full], (gamma * 2e-3) ** 2 / 12 / U**2, rtol=1e-6)
    np.testing.assert_allclose(c["dT_xx_pixel_over_U2"], (2e-3 / 34 * 900.0) ** 2 / 6 / U**2, rtol=1e-12)
    alpha = E.collision_frequency(0.3, T, 2e-3) / 900.0
    np.testing.assert_allclose(c["alpha"], alpha, rtol=1e-9)
    np.testing.assert_allclose(c["dT_xx_collisions_over_U2"], -alpha / 3 * T / U**2, rtol=1e-9)
    # the true strip means of a linear profile are its centre values
    np.testing.assert_allclose(c["u_x_true_over_U"], 0.3 + 0.4 * (c["y_over_H"] - 0.5), atol=1e-12)
    # tracking alone: the window (6.5) at U_tr = L_tr d F, for the strip's own spread
    track = E.circle_window(c["u_x_true_over_U"] * U, T + (gamma * 2e-3) ** 2 / 12, 0.25 * 2e-3 * 900.0)
    np.testing.assert_allclose(c["du_x_tracking_over_U"][full], (track.u_x / U - c["u_x_true_over_U"])[full],
                               atol=2e-4)


def test_virtual_camera_without_errors_measures_the_truth():
    """F → ∞ would add pixel noise, so: no pixels (p → 0), no tracking limit, no collisions,
    thin strips: the camera reports the solution."""
    prof = uniform_shear()
    cam = Camera(frame_rate=1000.0, pixel_size=1e-12, tracking_limit=1e6, strip=2e-5, collisions="none")
    c = measure_solution(prof, cam).columns
    np.testing.assert_allclose(c["u_x_measured_over_U"], c["u_x_true_over_U"], atol=1e-12)
    np.testing.assert_allclose(c["T_xx_measured_over_U2"], c["T_xx_true_over_U2"], rtol=1e-5)  # γ²δ²/12 = 3e-6 T
    assert np.all(c["tracked_fraction"] == pytest.approx(1.0))


@pytest.fixture(scope="module")
def fig_3_2_measured(tmp_path_factory):
    cam = Camera.from_options(frame_rate="1000/s", pixel_size="0.049 mm", tracking_limit=0.25, strip="1 mm")
    m = measure_solution("rectilinear_fig3_2", cam, frames=1000, points=64)
    out = m.write(tmp_path_factory.mktemp("measured"))
    return m, out


def test_the_collapse_near_the_moving_wall_is_a_tracking_artefact(fig_3_2_measured):
    """Fig. 6.6: with L_tr = d/4 at 1000 frames/s the tracker cannot follow spheres faster than
    U_tr = 0.5 m/s: near the moving wall ũ_x stays below U_tr/U and T̃_xx collapses, while
    near the fixed wall the only errors are pixels and collisions."""
    m, _ = fig_3_2_measured
    c = m.columns
    Utr_over_U = 0.25 * 2e-3 * 1000.0 / 0.8
    top, bottom = -2, 0
    assert c["u_x_true_over_U"][top] > Utr_over_U > c["u_x_measured_over_U"][top]
    assert c["T_xx_measured_over_U2"][top] < 0.3 * c["T_xx_true_over_U2"][top]
    assert c["du_x_tracking_over_U"][bottom] == pytest.approx(0.0, abs=1e-9)
    expected = (c["T_xx_true_over_U2"] + c["dT_xx_pixel_over_U2"] + c["dT_xx_collisions_over_U2"]
                + c["dT_xx_strip_over_U2"])[bottom]
    assert c["T_xx_measured_over_U2"][bottom] == pytest.approx(expected, rel=0.01)
    # the 80% intervals (6.31)-(6.32) contain the measured values
    assert np.all(c["T_xx_low_over_U2"] <= c["T_xx_measured_over_U2"])
    assert np.all(c["T_xx_measured_over_U2"] <= c["T_xx_high_over_U2"])


def test_measured_csv_carries_units_and_dimensionless_groups(fig_3_2_measured):
    m, out = fig_3_2_measured
    with open(out / "measured.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(m.columns["y_over_H"])
    for key in ("u_x_true_over_U", "u_x_measured_over_U", "T_xx_true_over_U2", "T_xx_measured_over_U2",
                "dT_xx_tracking_over_U2", "dT_xx_pixel_over_U2", "dT_xx_collisions_over_U2", "dT_xx_strip_over_U2",
                "u_x_measured_m_per_s", "T_xx_measured_m2_per_s2"):
        assert key in rows[0]
    r = rows[3]
    assert float(r["u_x_measured_m_per_s"]) == pytest.approx(float(r["u_x_measured_over_U"]) * 0.8, rel=1e-6)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["F_over_F0"] == pytest.approx(1.25) and summary["d_over_p"] == pytest.approx(2 / 0.049)
    assert (out / "profiles.png").read_bytes()[:4] == b"\x89PNG"


def test_a_written_solution_is_a_source(tmp_path):
    import granulex

    sol = granulex.solve(granulex.load_scene("rectilinear_fig3_2"), n=32)
    sol.write(tmp_path / "sol")
    a, b = FlowProfile.from_solution(sol), FlowProfile.load(tmp_path / "sol")
    np.testing.assert_allclose(a.at(np.linspace(0, a.H, 7))[1], b.at(np.linspace(0, b.H, 7))[1], rtol=1e-10)
    assert (a.diameter, a.U, a.H) == pytest.approx((b.diameter, b.U, b.H))
    a.write(tmp_path / "again")
    c = FlowProfile.load(tmp_path / "again")
    np.testing.assert_allclose(c.u_over_U, a.u_over_U, rtol=1e-11)
    with pytest.raises(OptionError) as err:
        FlowProfile.load(tmp_path / "nothing here")
    assert err.value.field == "SOURCE"


def test_predict_reads_quantities_and_is_the_one_strip_camera():
    out = predict(u_x="0.4 m/s", granular_temperature="64 cm^2/s^2", nu=0.3, diameter="2 mm", frame_rate="1 kHz",
                  pixel_size="0.049 mm", tracking_limit=0.25, shear_rate="50 1/s", strip="1 mm")
    assert out["dT_xx_pixel"].to("m^2/s^2").magnitude == pytest.approx((0.049e-3 * 1000) ** 2 / 6)
    assert out["dT_xx_strip"].to("m^2/s^2").magnitude == pytest.approx((50 * 1e-3) ** 2 / 12, rel=1e-6)
    assert out["alpha"] == pytest.approx(float(E.collision_frequency(0.3, 0.0064, 2e-3)) / 1000)
    assert out["u_x"].to("m/s").magnitude < 0.4 and out["T_xx"].to("m^2/s^2").magnitude < 0.0064
    with pytest.raises(OptionError) as err:
        predict(u_x="0.4 m/s", granular_temperature="0.0064 m^2/s^2", nu=0.3, diameter="2 mm", frame_rate="1000",
                pixel_size="0.049 mm", tracking_limit=0.25)
    assert err.value.field == "frame_rate" and "unit" in err.value.expected


def _one_line_error(capsys, argv, option):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and option in err[0], err


def test_cli_camera_window_and_measure(tmp_path, capsys):
    assert main(["camera-window", "--u-over-U", "0.5", "--sqrtT-over-U", "0.08", "--nu", "0.3", "--diameter-px", "100",
                 "--tracking-limit", "0.25", "--speed", "0.8 m/s", "--diameter", "2 mm"]) == 0
    out = capsys.readouterr().out
    assert "admissible frame rates: F/F0 = 1.342 (1074 frames/s)" in out
    assert main(["camera-window", "rectilinear_fig3_2", "--y-over-H", "0.9", "--diameter-px", "41",
                 "--tracking-limit", "0.25"]) == 0
    assert "no frame rate keeps every error in T_xx within ±10%" in capsys.readouterr().out
    assert main(["measure", "rectilinear_fig3_2", "--frame-rate", "1000/s", "--pixel-size", "0.049 mm",
                 "--tracking-limit", "0.25", "--strip", "1 mm", "--out", str(tmp_path / "m")]) == 0
    assert (tmp_path / "m" / "measured.csv").is_file() and (tmp_path / "m" / "profiles.png").is_file()


@pytest.mark.parametrize("argv, option", [
    (["measure", "rectilinear_fig3_2", "--frame-rate", "1000", "--pixel-size", "0.049 mm", "--tracking-limit", "0.25"],
     "--frame-rate"),
    (["measure", "rectilinear_fig3_2", "--frame-rate", "1000/s", "--pixel-size", "0.049 mm", "--tracking-limit", "0"],
     "--tracking-limit"),
    (["measure", "rectilinear_fig3_2", "--frame-rate", "1000/s", "--pixel-size", "49", "--tracking-limit", "0.25"],
     "--pixel-size"),
    (["measure", "no_such_scene", "--frame-rate", "1000/s", "--pixel-size", "0.049 mm", "--tracking-limit", "0.25"],
     "SOURCE"),
    (["camera-window", "--u-over-U", "0.5", "--nu", "0.3", "--diameter-px", "34", "--tracking-limit", "0.25"],
     "--sqrtT-over-U"),
    (["camera-window", "--u-over-U", "0.5", "--sqrtT-over-U", "0.08", "--nu", "0.3", "--diameter-px", "34",
      "--tracking-limit", "-0.1"], "--tracking-limit"),
])
def test_cli_bad_options_are_one_line_exit_2(capsys, argv, option):
    _one_line_error(capsys, argv, option)


def test_cli_a_binary_file_as_source_is_one_line_exit_2(capsys, tmp_path):
    """An image given where a scene is expected is bad input (exit 2), not an internal error."""
    image = tmp_path / "frame_0000.png"
    image.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)))
    _one_line_error(capsys, ["measure", str(image), "--frame-rate", "1000/s", "--pixel-size", "0.049 mm",
                             "--tracking-limit", "0.25"], "SOURCE")

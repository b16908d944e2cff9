"""End-to-end validation of Chapter 6 on synthetic sequences of ≥ 200 frames (opt-in: -m slow).

docs/measurement.md quotes the same studies (python -m granulex.apps.measure.studies).
"""

import numpy as np
import pytest

pytest.importorskip("skimage", reason="the tracker needs scikit-image (pip install 'granulex[measure]')")
pytest.importorskip("tqdm", reason="synth and track show progress with tqdm (pip install 'granulex[measure]')")

from granulex.apps.measure import studies  # noqa: E402

pytestmark = pytest.mark.slow


def _assert_agrees(case):
    for key in ("u_x", "T_xx"):
        a = case["agreement"][key]
        assert a["strips"] >= 5, a
        assert a["rms_z"] <= 2.0 and a["max_abs_z"] <= 3.0 and a["within_2se"] >= 0.8, (key, a)


def test_fig_6_6_cell_tracked_end_to_end_reproduces_the_predicted_errors(tmp_path):
    """300 frames of the Fig. 6.6 cell (1000 frames/s, 41 pixels per diameter, L_tr = d/4):
    the detection targets hold, and the tracked ũ_x, T̃_xx of every strip with ≥ 200 samples
    agree with the error theory applied to the sequence's truth (rms z ≤ 2, |z| ≤ 3), including
    the collapse near the moving wall."""
    case = studies.study_fig_6_6(tmp_path, frames=300)["fig_6_6"]
    d = case["detection"]
    assert d["rate"] >= 0.95 and d["centre_error_rms_px"] <= 0.5 and d["false_per_frame"] <= 1.0, d
    _assert_agrees(case)
    s = case["strips"]
    y = np.array(s["y_over_H"])
    k = int(np.argmin(np.abs(y - 0.77)))
    assert s["T_xx_tracked"][k] < 0.7 * s["T_xx_true"][k]  # the artefact of Fig. 6.6
    assert s["u_x_tracked"][k] < s["u_x_true"][k]


def test_fig_6_2_tracking_loss_agrees_with_the_theory(tmp_path):
    cases = studies.study_fig_6_2(tmp_path, frames=200)["fig_6_2"]
    for case in cases.values():
        _assert_agrees(case)
        # as the thesis made Fig. 6.2: true instantaneous velocities, the faster than U_tr ignored, against (6.5)
        for key in ("u_x", "T_xx"):
            b = case["instantaneous"]["agreement"][key]
            assert b["strips"] >= 5 and b["rms_z"] <= 2.0 and b["max_abs_z"] <= 3.0, (key, b)
    lost, kept = cases["Utr_over_U=0.2"]["strips"], cases["Utr_over_U=1"]["strips"]
    # near the walls U_tr = 0.2 U loses the fast spheres: T̃ well below the U_tr = U measurement
    assert lost["T_xx_tracked"][0] < 0.6 * kept["T_xx_tracked"][0]


@pytest.mark.parametrize("F_over_F0", [1.85, 3.70])
def test_fig_6_3_relocated_centres_agree_with_6_20_off_the_centre(tmp_path, F_over_F0):
    """Fig. 6.3 as the thesis made it: d/p = 43, centres relocated to their pixel's centre,
    200 frames. Away from the centre of the cell the pixel error agrees with (6.20) within
    3 standard errors in every strip; in the centre, where the mean velocity vanishes and the
    displacements stay within a pixel at the higher rate, the thesis reports disagreement too."""
    prof = studies.flow(studies.FIG62)
    case = studies.run_case(prof, tmp_path, frames=200, diameter_px=43.0, F_over_F0=F_over_F0, tracking_limit=0.45,
                            tracked=False)
    m = case["true_displacements"]
    y, n = np.array(m["y_over_H"]), np.array(m["n"])
    z = (np.array(m["pixel_error"]) - np.array(m["pixel_theory_over_T"])) / np.array(m["pixel_error_se"])
    off = (np.abs(y - 0.5) > 0.1) & (n >= 200)
    assert off.sum() >= 5 and np.all(np.abs(z[off]) <= 3.0), z

"""The validation of docs/measurement.md: synthetic sequences with known truth, tracked, set
beside the error theory (Figs. 6.2-6.4 and 6.6).

Each case draws a sequence from a solution (:func:`~granulex.apps.measure.synth.synthesize`),
tracks it (:func:`~granulex.apps.measure.track.track`), and compares

- detections with the true centres (detection rate of unoccluded spheres, centre error, false
  detections), and each link's displacement with the true one (the detector's noise, as an
  effective pixel p′ in 6.20);
- the tracked strips with the virtual camera (:func:`~granulex.apps.measure.camera.measure_solution`)
  applied to the flow the sequence really has (:func:`~granulex.apps.measure.validate.truth_profile`:
  its u_x, T_xx and counted collision rate) with the measured p′; z-scores use the tracker's
  batch-means standard errors.

``python -m granulex.apps.measure.figures WORK --json docs/measurement_validation.json`` runs
every study (≈ 25 minutes on 2 cores) and collects the numbers docs/measurement.md quotes.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np

from ...core.tables import with_changes
from . import errors as E
from .camera import Camera, measure_solution, strip_edges
from .profile import FlowProfile
from .synth import synthesize
from .track import track
from .validate import (compare_detections, compare_links, compare_strips, speed_filtered_statistics, truth_displacements,
                       truth_profile)

FIG66 = {"example": "rectilinear_fig3_2", "set": {"flow.mean_volume_fraction": 0.3}}  # U = 0.8 m/s as bundled
FIG62 = {"example": "tracking_fig6_2", "set": {}}


def flow(spec: dict, points: int = 64) -> FlowProfile:
    """The solved flow of a bundled example with dotted-key changes."""
    from ...io.api import solve
    from ...io.examples import example_text
    from ...io.scene import Scene

    table = with_changes(tomllib.loads(example_text(spec["example"])), spec["set"])
    name = spec["example"] + "".join(f" {k}={v}" for k, v in spec["set"].items())
    return FlowProfile.from_solution(solve(Scene.from_dict(table, source=name), n=points), source=name)


def run_case(profile: FlowProfile, folder, *, frames: int, diameter_px: float, F_over_F0: float, tracking_limit: float,
             collisions: str = "contact", refine: str = "fit", seed: int = 1, reuse: bool = True,
             quiet: bool = True, tracked: bool = True) -> dict:
    """Synthesize, track and compare one case; returns a JSON-able record. With ``tracked``
    False only the truth is analysed (the true displacements of Fig. 6.4's design)."""
    folder = Path(folder)
    frames_dir, track_dir = folder / "frames", folder / f"track_{refine}_L{tracking_limit:g}"
    F = F_over_F0 * profile.F0
    settings = {"frames": frames, "diameter_px": diameter_px, "F_over_F0": F_over_F0, "frame_rate_per_s": F,
                "tracking_limit": tracking_limit, "collisions": collisions, "refine": refine, "seed": seed}
    cam_path = frames_dir / "camera.json"
    fresh = not (reuse and cam_path.is_file() and _same_sequence(json.loads(cam_path.read_text()), settings)
                 and (not tracked or (frames_dir / "frame_00000.png").is_file()))
    if fresh:
        synthesize(profile, frames_dir, frames=frames, frame_rate=f"{F!r} / s", diameter_px=diameter_px, seed=seed,
                   collisions=collisions, quiet=quiet, images=tracked)
    H = profile.H
    truth = truth_profile(frames_dir, population="unoccluded" if tracked else "window")
    U2 = profile.U**2
    edges = strip_edges(truth, profile.diameter) / H  # one diameter wide, as the tracker's
    moved = truth_displacements(frames_dir, edges, lambda y: float(truth.at(y)[0]))
    record = {"settings": settings, "folder": str(folder),
              "collision_rate": {"counted_alpha": float(np.mean(truth.f_coll)) / F,
                                 "theory_alpha_7_9": float(np.mean(profile.collision_frequency(truth.y_over_H * H))) / F},
              "truth": {"y_over_H": truth.y_over_H.tolist(), "u_over_U": truth.u_over_U.tolist(),
                        "T_over_U2": (truth.sqrtT_over_U**2).tolist(), "f_coll_per_s": truth.f_coll.tolist()},
              "true_displacements": {"y_over_H": (0.5 * (edges[1:] + edges[:-1])).tolist(), "n": moved["n"],
                                     "T_instant_over_U2": [x / U2 for x in moved["T_instant"]],
                                     "T_displacement_over_U2": [x / U2 for x in moved["T_displacement"]],
                                     "ratio": moved["ratio"], "ratio_se": moved["ratio_se"],
                                     "ratio_yy": moved["ratio_yy"], "ratio_yy_se": moved["ratio_yy_se"],
                                     "pixel_error": moved["pixel_error"], "pixel_error_se": moved["pixel_error_se"],
                                     "pixel_theory_over_T": [float(E.pixel_temperature_error(profile.diameter / diameter_px, F))
                                                             / x if x > 0 else None for x in moved["T_instant"]]}}
    if not tracked:
        return record
    if fresh or not (track_dir / "strips.csv").is_file():
        track(frames_dir, track_dir, diameter_px=diameter_px, tracking_limit=tracking_limit, refine=refine, quiet=quiet)
    det = compare_detections(track_dir / "tracks.csv", frames_dir / "truth.csv", diameter_px)
    links = compare_links(track_dir / "tracks.csv", frames_dir / "truth.csv", diameter_px, lambda y: y / H)
    p = profile.diameter / diameter_px
    camera = Camera(F, p, tracking_limit, effective_pixel=links.effective_pixel_ratio * p)
    predicted = measure_solution(truth, camera)
    comparison = compare_strips(track_dir, predicted)
    # per strip, the variance of the tracked and of the true displacements of the same links
    scale = (p * F / profile.U) ** 2
    j = np.searchsorted(edges, links.y_over_H, side="right") - 1
    by_strip = {"n": [], "T_tracked": [], "T_true": []}
    for k in range(len(edges) - 1):
        m = j == k
        by_strip["n"].append(int(m.sum()))
        by_strip["T_tracked"].append(float(np.var(links.tracked[m, 0]) * scale) if m.sum() > 2 else None)
        by_strip["T_true"].append(float(np.var(links.true[m, 0]) * scale) if m.sum() > 2 else None)
    return {**record,
            "detection": {"rate": det.detection_rate, "unoccluded": det.unoccluded, "centre_error_rms_px":
                          det.centre_error_rms_px, "centre_error_max_px": det.centre_error_max_px,
                          "false_per_frame": det.false_per_frame, "false": det.false_detections,
                          "occluded_detections": det.occluded_detections, "detections": det.detections,
                          "describe": det.describe()},
            "links": {"count": int(len(links.tracked)), "wrong": links.wrong, "noise_px": links.noise_px,
                      "effective_pixel_ratio": links.effective_pixel_ratio, "by_strip": by_strip,
                      "pixel_theory_over_U2": float(E.pixel_temperature_error(p, F)) / profile.U**2},
            "strips": {k: [None if not np.isfinite(x) else float(x) for x in v] for k, v in comparison.columns.items()},
            "solution": {k: [float(x) for x in v] for k, v in measure_solution(profile, camera).columns.items()
                         if k in ("y_over_H", "u_x_true_over_U", "T_xx_true_over_U2", "u_x_measured_over_U",
                                  "T_xx_measured_over_U2")},
            "agreement": {"u_x": comparison.agreement("u_x"), "T_xx": comparison.agreement("T_xx")}}


def _same_sequence(camera: dict, s: dict) -> bool:
    return (camera.get("frames") == s["frames"] and camera.get("seed") == s["seed"]
            and camera.get("collisions") == s["collisions"] and abs(camera.get("diameter_px", 0) - s["diameter_px"]) < 1e-9
            and abs(camera.get("frame_rate_per_s", 0) / s["frame_rate_per_s"] - 1) < 1e-9)


# ------------------------------------------------------------------ the studies
def study_fig_6_6(out, frames: int = 300, quiet: bool = True) -> dict:
    """The Fig. 6.6 cell end to end: acrylic cell of Fig. 3.2, U = 0.8 m/s, ν̄ = 0.3,
    1000 frames/s, 41 pixels per diameter, L_tr = d/4."""
    prof = flow(FIG66)
    return {"fig_6_6": run_case(prof, Path(out) / "fig_6_6", frames=frames, diameter_px=41.0,
                                F_over_F0=1000.0 / prof.F0, tracking_limit=0.25, quiet=quiet)}


def study_fig_6_2(out, frames: int = 200, quiet: bool = True) -> dict:
    """Tracking loss: the cell of Fig. 6.2 (walls at ±U/2, ν̄ = 0.45), F/F₀ = 1.25, 34 pixels
    per diameter, U_tr/U = 1 and 0.2 (L_tr/d = 0.4 and 0.08)."""
    prof = flow(FIG62)
    F_over_F0 = 1.25
    cases = {}
    for utr in (1.0, 0.2):
        L = utr / (2.0 * F_over_F0)
        case = run_case(prof, Path(out) / "fig_6_2", frames=frames, diameter_px=34.0, F_over_F0=F_over_F0,
                        tracking_limit=L, quiet=quiet)
        case["instantaneous"] = speed_window_case(prof, Path(case["folder"]) / "frames", utr * prof.U)
        cases[f"Utr_over_U={utr:g}"] = case
    return {"fig_6_2": cases}


def speed_window_case(profile: FlowProfile, frames_dir, U_tr: float) -> dict:
    """Fig. 6.2 as the thesis made it: the instantaneous velocities of every sphere within a
    diameter of the window, those faster than U_tr ignored, per strip of one diameter
    (:func:`~granulex.apps.measure.validate.speed_filtered_statistics`), beside the tracking
    window (6.5) alone (no pixels, no collisions) applied to the sequence's own flow of those
    spheres, and beside the square (6.9), (6.11) of the thesis's lines."""
    truth = truth_profile(frames_dir, population="window")
    U, d = profile.U, profile.diameter
    F = json.loads((Path(frames_dir) / "camera.json").read_text())["frame_rate_per_s"]
    L = U_tr / (F * d)
    out = {"U_tr_over_U": U_tr / U}
    for window in ("circle", "rectangle"):
        m = measure_solution(truth, Camera(F, 0.0, L, window=window, collisions="none")).columns
        out[window] = {"u_x_over_U": m["u_x_measured_over_U"].tolist(), "T_xx_over_U2": m["T_xx_measured_over_U2"].tolist()}
    edges = np.append(m["y_low_over_H"], m["y_high_over_H"][-1])
    s = speed_filtered_statistics(frames_dir, edges, U_tr)
    out.update({"y_over_H": m["y_over_H"].tolist(), "n": s["n"], "acceptance": s["acceptance"],
                "u_x_true_over_U": m["u_x_true_over_U"].tolist(), "T_xx_true_over_U2": m["T_xx_true_over_U2"].tolist(),
                "u_x_over_U": [x / U for x in s["u_x"]], "u_x_se_over_U": [x / U for x in s["u_x_se"]],
                "T_xx_over_U2": [x / U**2 for x in s["T_xx"]], "T_xx_se_over_U2": [x / U**2 for x in s["T_xx_se"]]})
    z = {k: (np.array(out[f"{k}_{u}"]) - np.array(out["circle"][f"{k}_{u}"])) / np.array(out[f"{k}_se_{u}"])
         for k, u in (("u_x", "over_U"), ("T_xx", "over_U2"))}
    use = np.array(s["n"]) >= 200
    out["agreement"] = {k: {"strips": int(use.sum()), "rms_z": float(np.sqrt(np.mean(v[use] ** 2))),
                            "max_abs_z": float(np.abs(v[use]).max())} for k, v in z.items()}
    return out


def study_fig_6_3(out, frames: int = 200, quiet: bool = True) -> dict:
    """Pixel size: the cell of Fig. 6.2. As the thesis's Fig. 6.3: d/p = 43, F/F₀ = 1.85 and
    3.70, every sphere of the slab behind the window, its velocity from its centres relocated
    to their pixel's centre in two frames, paired with the same from the true centres (no
    images). And tracked: F/F₀ = 1.85, d/p = 25, 34 and 50, with whole-pixel centres and with
    the sub-pixel fit; the pixel error is the tracked minus the true variance of the same
    links. Both against (6.20). (At d/p = 17 the tracker fails: docs/measurement.md.)"""
    prof = flow(FIG62)
    cases = {}
    for F in (1.85, 3.70):
        cases[f"thesis F/F0={F:g}"] = run_case(prof, Path(out) / f"fig_6_3_thesis_F{F:g}", frames=frames,
                                               diameter_px=43.0, F_over_F0=F, tracking_limit=0.45, quiet=quiet,
                                               tracked=False)
    for dp in (25.0, 34.0, 50.0):
        for refine in ("none", "fit"):
            cases[f"d/p={dp:g} {refine}"] = run_case(prof, Path(out) / f"fig_6_3_dp{dp:g}", frames=frames,
                                                     diameter_px=dp, F_over_F0=1.85, tracking_limit=0.45,
                                                     refine=refine, quiet=quiet)
    return {"fig_6_3": cases}


def study_fig_6_4(out, frames: int = 200, quiet: bool = True) -> dict:
    """Collisions: the cell of Fig. 6.2 at F/F₀ = 0.3 … 3 (α = f_coll/F from 3 to 0.3), L_tr =
    0.45 d. Hard-sphere contacts are tracked; a Poisson process at (7.9) (points that overlap,
    which a tracker by proximity cannot follow: docs/measurement.md) is measured as the
    thesis's simulations do, from the true positions in two frames (p = 0, U_tr = ∞)."""
    prof = flow(FIG62)
    cases = {}
    for mode in ("poisson", "contact"):
        for F in (0.3, 0.5, 0.8, 1.3, 2.0, 3.0):
            cases[f"{mode} F/F0={F:g}"] = run_case(prof, Path(out) / f"fig_6_4_{mode}_F{F:g}", frames=frames,
                                                   diameter_px=34.0, F_over_F0=F, tracking_limit=0.45,
                                                   collisions=mode, quiet=quiet, tracked=mode == "contact")
    return {"fig_6_4": cases}


STUDIES = {"6.2": study_fig_6_2, "6.3": study_fig_6_3, "6.4": study_fig_6_4, "6.6": study_fig_6_6}

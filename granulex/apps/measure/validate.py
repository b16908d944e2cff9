"""The tracker against the truth of a synthetic sequence (§6.1 targets, docs/measurement.md).

:func:`compare_detections` matches, frame by frame, the detected centres of tracks.csv to the
true centres of truth.csv: the detection rate of unoccluded spheres, the rms centre error,
the detections of partly occluded spheres and the false detections (near no sphere).
:func:`compare_strips` sets the tracked strip statistics beside the virtual camera's
prediction for the same camera (and the solution the sequence was drawn from).
:func:`speed_filtered_statistics` and :func:`truth_displacements` make, on the truth alone,
the measurements of the thesis's own simulations for Figs. 6.2-6.4 (speeds above U_tr
ignored; velocities from true or pixel-centred positions in two frames).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
from attrs import define


def _rows_by_frame(path, keys):
    out = {}
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            out.setdefault(int(r["frame"]), []).append([float(r[k]) for k in keys])
    return {k: np.array(v) for k, v in out.items()}


@define(frozen=True)
class DetectionReport:
    frames: int
    unoccluded: int  # unoccluded spheres in all frames
    detected: int  # of them, matched by a detection within ``match_radius``
    centre_error_rms_px: float  # over the matched unoccluded spheres, per coordinate pair |Δ|
    centre_error_max_px: float
    occluded_detections: int  # detections matched to partly occluded spheres
    false_detections: int  # detections near no sphere
    detections: int
    match_radius_px: float

    @property
    def detection_rate(self) -> float:
        return self.detected / self.unoccluded if self.unoccluded else float("nan")

    @property
    def false_per_frame(self) -> float:
        return self.false_detections / self.frames

    def describe(self) -> str:
        return (f"{self.frames} frames: {self.detected} of {self.unoccluded} unoccluded spheres detected "
                f"({100 * self.detection_rate:.2f}%), centre error {self.centre_error_rms_px:.3f} px rms "
                f"(max {self.centre_error_max_px:.2f}); {self.detections} detections, of which "
                f"{self.occluded_detections} of partly occluded spheres and {self.false_detections} false "
                f"({self.false_per_frame:.2f} per frame)")


def compare_detections(tracks_csv, truth_csv, diameter_px: float, match_fraction: float = 0.25) -> DetectionReport:
    """Match detections to true centres in every frame (one-to-one, nearest first, within
    ``match_fraction`` of a diameter)."""
    from scipy.optimize import linear_sum_assignment
    from scipy.spatial.distance import cdist

    det = _rows_by_frame(tracks_csv, ("x_px", "y_px"))
    truth = _rows_by_frame(truth_csv, ("x_px", "y_px", "unoccluded"))
    radius = match_fraction * diameter_px
    n_unocc = n_hit = n_occ = n_false = n_det = 0
    errors = []
    frames = sorted(truth)
    for k in frames:
        t = truth[k]
        d = det.get(k, np.zeros((0, 2)))
        n_det += len(d)
        unocc = t[:, 2] > 0.5
        n_unocc += int(unocc.sum())
        if not len(d):
            continue
        D = cdist(t[:, :2], d)
        r, c = linear_sum_assignment(np.where(D <= radius, D, 1e9))
        ok = D[r, c] <= radius
        r, c = r[ok], c[ok]
        hit = unocc[r]
        n_hit += int(hit.sum())
        n_occ += int((~hit).sum())
        n_false += len(d) - len(c)
        errors.append(D[r[hit], c[hit]])
    e = np.concatenate(errors) if errors else np.zeros(0)
    return DetectionReport(len(frames), n_unocc, n_hit, float(np.sqrt(np.mean(e**2))) if len(e) else float("nan"),
                           float(e.max()) if len(e) else float("nan"), n_occ, n_false, n_det, radius)


@define(frozen=True)
class StripComparison:
    """Tracked strip statistics beside the prediction, per strip: y/H, samples, measured
    ũ_x/U, T̃_xx/U² with their standard errors, predicted ones, the true ones, and
    z = (measured - predicted)/standard error."""

    columns: dict

    def agreement(self, key: str, min_samples: int = 200) -> dict:
        """rms and largest |z| of ``key`` ("u_x" or "T_xx") over the strips with enough samples,
        and the fraction within 2 standard errors."""
        c = self.columns
        z = c[f"z_{key}"]
        use = (c["samples"] >= min_samples) & np.isfinite(z)
        if not use.any():
            return {"strips": 0, "rms_z": float("nan"), "max_abs_z": float("nan"), "within_2se": float("nan")}
        zs = z[use]
        return {"strips": int(use.sum()), "rms_z": float(np.sqrt(np.mean(zs**2))), "max_abs_z": float(np.abs(zs).max()),
                "within_2se": float(np.mean(np.abs(zs) <= 2.0))}


def compare_strips(track_dir, measurement) -> StripComparison:
    """The strips of ``granulex track`` (strips.csv, in U and H) against a virtual-camera
    :class:`~granulex.apps.measure.camera.Measurement` with the same strip edges."""
    with open(Path(track_dir) / "strips.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    t = {k: np.array([float(r[k]) if r[k] != "" else math.nan for r in rows]) for k in rows[0]}
    m = measurement.columns
    n = min(len(t["samples"]), len(m["y_over_H"]))
    cols = {"y_over_H": m["y_over_H"][:n], "samples": t["samples"][:n]}
    for key, unit in (("u_x", "over_U"), ("T_xx", "over_U2")):
        meas, se = t[f"{key}_{unit}"][:n], t[f"{key}_se_{unit}"][:n]
        pred, true = m[f"{key}_measured_{unit}"][:n], m[f"{key}_true_{unit}"][:n]
        cols.update({f"{key}_tracked": meas, f"{key}_se": se, f"{key}_predicted": pred, f"{key}_true": true,
                     f"z_{key}": (meas - pred) / se})
    return StripComparison(cols)


def camera_of(frames_dir) -> dict:
    return json.loads((Path(frames_dir) / "camera.json").read_text())


def truth_profile(frames_dir, bins_per_diameter: int = 4, population: str = "unoccluded"):
    """The flow a synthetic sequence really has, from its truth.csv: u_x(y) and T_xx(y) of the
    unoccluded spheres (those the tracker is after; ``population`` "window": every sphere
    within a diameter of the window, for a sequence drawn without images) in bins of d/``bins_per_diameter``, the
    collision frequency counted in the sequence (collisions per sphere and frame × F, all
    spheres), and ν(y) of the flow it was drawn from (flow/). The error theory applied to this
    profile predicts what the tracker should measure; the synthetic flow itself departs from
    the solution by the free flights between collisions (docs/measurement.md)."""
    from .profile import FlowProfile

    folder = Path(frames_dir)
    cam = camera_of(folder)
    source = FlowProfile.from_directory(folder / "flow")
    d, H, F = cam["diameter_m"], cam["H_m"], cam["frame_rate_per_s"]
    y, vx, unocc, coll, frame = [], [], [], [], []
    with open(folder / "truth.csv", newline="") as fh:
        for r in csv.DictReader(fh):
            y.append(float(r["y_m"]))
            vx.append(float(r["vx_m_per_s"]))
            unocc.append(r["unoccluded"] == "1" if population == "unoccluded" else float(r["z_over_d"]) <= 1.5)
            coll.append(int(r["collisions"]))
            frame.append(int(r["frame"]))
    y, vx, unocc, coll, frame = map(np.asarray, (y, vx, unocc, coll, frame))
    n_bins = max(int(round(bins_per_diameter * H / d)), 2)
    edges = np.linspace(0.0, H, n_bins + 1)
    j = np.clip(np.searchsorted(edges, y, side="right") - 1, 0, n_bins - 1)
    u = np.full(n_bins, np.nan)
    T = np.full(n_bins, np.nan)
    f = np.full(n_bins, np.nan)
    for b in range(n_bins):
        m = unocc & (j == b)
        if m.sum() > 2:
            u[b], T[b] = vx[m].mean(), vx[m].var(ddof=1)
        c = (j == b) & (frame > 0)
        if c.any():
            f[b] = coll[c].mean() * F
    ok = np.isfinite(u) & np.isfinite(T) & np.isfinite(f)
    yc = 0.5 * (edges[1:] + edges[:-1])[ok]
    # the profile spans the walls: end nodes at 0 and H carry the outermost bins' values
    yn = np.concatenate([[0.0], yc, [H]])
    ext = lambda a: np.concatenate([[a[ok][0]], a[ok], [a[ok][-1]]])  # noqa: E731
    U = source.U
    nu = np.interp(yn / H, source.y_over_H, source.nu)
    return FlowProfile(f"truth of {folder.name}", yn / H, ext(u) / U, np.sqrt(ext(T)) / U, nu, d, U, H,
                       source.radial_distribution, str(folder), ext(f))


@define(frozen=True)
class LinkComparison:
    """Each link of the tracker (one sphere in two consecutive frames) beside the true
    displacement of the sphere it followed: ``tracked`` and ``true`` displacements (links, 2)
    in pixels per frame, the mean height y/H of each link, and how many links joined two
    different spheres."""

    tracked: np.ndarray
    true: np.ndarray
    y_over_H: np.ndarray
    wrong: int

    @property
    def noise_px(self) -> float:
        """rms error of a tracked displacement, per component [px]."""
        return float(np.sqrt(np.mean((self.tracked - self.true) ** 2)))

    @property
    def effective_pixel_ratio(self) -> float:
        """p′/p such that (6.20) with p′ is the measured noise: var = (p′F)²/6 per component in
        velocity, i.e. (p′/p)² = 6 var[px²]."""
        return math.sqrt(6.0) * self.noise_px


def compare_links(tracks_csv, truth_csv, diameter_px: float, height_over_H=None, match_fraction: float = 0.25):
    """Match every detection to a true sphere (as :func:`compare_detections`) and set each link
    of the tracker beside the true displacement; ``height_over_H`` (y_m → y/H) places links."""
    from scipy.optimize import linear_sum_assignment
    from scipy.spatial.distance import cdist

    det = {}
    with open(tracks_csv, newline="") as fh:
        for r in csv.DictReader(fh):
            det.setdefault(int(r["frame"]), []).append((float(r["x_px"]), float(r["y_px"]), int(r["track"])))
    truth = _rows_by_frame(truth_csv, ("x_px", "y_px", "id", "y_m"))
    radius = match_fraction * diameter_px
    assoc = {}
    for k, rows in det.items():
        D = np.array(rows)
        T = truth.get(k)
        if T is None:
            continue
        dist = cdist(D[:, :2], T[:, :2])
        a, b = linear_sum_assignment(np.where(dist <= radius, dist, 1e9))
        for i, j in zip(a, b):
            if dist[i, j] <= radius:
                assoc[(k, int(D[i, 2]))] = (int(T[j, 2]), T[j, :2], T[j, 3], D[i, :2])
    tracked, true, ys, wrong = [], [], [], 0
    for (k, lab), (sid, tpos, y_m, dpos) in assoc.items():
        prev = assoc.get((k - 1, lab))
        if prev is None:
            continue
        if prev[0] != sid:
            wrong += 1
            continue
        tracked.append(dpos - prev[3])
        true.append(tpos - prev[1])
        ys.append(0.5 * (y_m + prev[2]))
    ys = np.asarray(ys)
    return LinkComparison(np.asarray(tracked).reshape(-1, 2), np.asarray(true).reshape(-1, 2),
                          height_over_H(ys) if height_over_H else ys, wrong)


def truth_displacements(frames_dir, edges_over_H, mean_u=None, batches: int = 10) -> dict:
    """The measurement the thesis's simulations of Fig. 6.4 make: the velocity of every sphere
    from its true positions in two consecutive frames (p = 0, U_tr = ∞), pooled by strip of its
    mean height, beside the variance of the true instantaneous velocities in the strip; and
    their ratio with its standard error by batch means (``batches`` runs of frames). With
    ``mean_u`` (y [m] -> u_x [m/s]) the velocities are taken about the local mean, so that the
    spread of u_x across a strip (6.35), which collisions do not blur, is left out.
    The same displacements from the centres relocated to their pixel's centre (the thesis's
    simulations of Fig. 6.3, x̃ = x + ½pξ of 6.13) give the pixel error alone, paired sphere by
    sphere: "pixel_error" = (T̃ - T)/T_xx, the variance of the relocated minus that of the true
    displacements over the instantaneous T_xx, against (pF)²/6/T_xx of (6.20).
    The y-components, T̃_yy/T_yy, are "ratio_yy" and "ratio_yy_se" (the triangles of Fig. 6.4).
    Returns lists per strip: "n", "T_instant", "T_displacement", "T_pixels" [(m/s)²], "ratio",
    "ratio_se", "pixel_error", "pixel_error_se", "ratio_yy", "ratio_yy_se"."""
    folder = Path(frames_dir)
    cam = camera_of(folder)
    F, H, n_frames, p = cam["frame_rate_per_s"], cam["H_m"], cam["frames"], cam["pixel_size_m"]
    edges = np.asarray(edges_over_H, dtype=float) * H
    n_strips = len(edges) - 1
    # per batch and strip: n, Σv, Σv² of displacements; of instantaneous velocities; of the
    # displacements between pixel centres (x_px has its pixel centres at whole numbers); of the
    # y-displacements; of the instantaneous v_y
    sums = np.zeros((batches, n_strips, 15))
    last = {}
    with open(folder / "truth.csv", newline="") as fh:
        for r in csv.DictReader(fh):
            k, i = int(r["frame"]), int(r["id"])
            x, y, vx, col = float(r["x_m"]), float(r["y_m"]), float(r["vx_m_per_s"]), round(float(r["x_px"]))
            vy = float(r["vy_m_per_s"])
            vx -= mean_u(y) if mean_u else 0.0
            b = min(k * batches // max(n_frames, 1), batches - 1)
            j = int(np.searchsorted(edges, y, side="right")) - 1
            if 0 <= j < n_strips:
                sums[b, j, 3:6] += (1.0, vx, vx * vx)
                sums[b, j, 12:] += (1.0, vy, vy * vy)
            prev = last.get(i)
            last[i] = (k, x, y, col)
            if prev is None or prev[0] != k - 1 or abs(x - prev[1]) > 0.25 * H:  # no wrap in x
                continue
            ym = 0.5 * (y + prev[2])
            mean = mean_u(ym) if mean_u else 0.0
            v, vq, w = (x - prev[1]) * F - mean, (col - prev[3]) * p * F - mean, (y - prev[2]) * F
            j = int(np.searchsorted(edges, ym, side="right")) - 1
            if 0 <= j < n_strips:
                sums[b, j, :3] += (1.0, v, v * v)
                sums[b, j, 6:9] += (1.0, vq, vq * vq)
                sums[b, j, 9:12] += (1.0, w, w * w)

    def variance(s):
        with np.errstate(invalid="ignore", divide="ignore"):
            return (s[..., 2] - s[..., 1] ** 2 / s[..., 0]) / (s[..., 0] - 1)

    def batch_se(per_batch):
        with np.errstate(invalid="ignore"):
            return np.nanstd(per_batch, axis=0, ddof=1) / np.sqrt(np.sum(np.isfinite(per_batch), axis=0))

    total = sums.sum(axis=0)
    T_disp, T_inst, T_pix = variance(total[:, :3]), variance(total[:, 3:6]), variance(total[:, 6:9])
    inst = variance(sums[..., 3:6])
    ratio_b = variance(sums[..., :3]) / inst
    pixel_b = (variance(sums[..., 6:9]) - variance(sums[..., :3])) / inst
    ratio_yy = variance(total[:, 9:12]) / variance(total[:, 12:])
    ratio_yy_b = variance(sums[..., 9:12]) / variance(sums[..., 12:])
    return {"n": total[:, 0].tolist(), "T_instant": T_inst.tolist(), "T_displacement": T_disp.tolist(),
            "T_pixels": T_pix.tolist(), "ratio": (T_disp / T_inst).tolist(), "ratio_se": batch_se(ratio_b).tolist(),
            "pixel_error": ((T_pix - T_disp) / T_inst).tolist(), "pixel_error_se": batch_se(pixel_b).tolist(),
            "ratio_yy": ratio_yy.tolist(), "ratio_yy_se": batch_se(ratio_yy_b).tolist()}


def speed_filtered_statistics(frames_dir, edges_over_H, speed_limit: float, batches: int = 10) -> dict:
    """The measurement the thesis's simulations of Fig. 6.2 make: the strip statistics of the
    instantaneous velocities of every sphere within a diameter of the window whose in-plane
    speed is at most ``speed_limit`` = U_tr [m/s] (p = 0, no collisions between frames: the
    tracking window (6.5) alone), pooled by strip of its height. Returns lists per strip:
    "n", "acceptance", "u_x" [m/s] and "T_xx" [(m/s)²] of the kept spheres, with standard
    errors "u_x_se", "T_xx_se" by batch means (``batches`` runs of frames)."""
    folder = Path(frames_dir)
    n_frames, H = camera_of(folder)["frames"], camera_of(folder)["H_m"]
    edges = np.asarray(edges_over_H, dtype=float) * H
    n_strips = len(edges) - 1
    sums = np.zeros((batches, n_strips, 4))  # all spheres; kept: n, Σv, Σv²
    with open(folder / "truth.csv", newline="") as fh:
        for r in csv.DictReader(fh):
            if float(r["z_over_d"]) > 1.5:  # the "visible" spheres of §6.2.1
                continue
            j = int(np.searchsorted(edges, float(r["y_m"]), side="right")) - 1
            if not 0 <= j < n_strips:
                continue
            vx, vy = float(r["vx_m_per_s"]), float(r["vy_m_per_s"])
            b = min(int(r["frame"]) * batches // max(n_frames, 1), batches - 1)
            sums[b, j, 0] += 1.0
            if vx * vx + vy * vy <= speed_limit**2:
                sums[b, j, 1:] += (1.0, vx, vx * vx)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = sums[..., 2] / sums[..., 1]
        var = (sums[..., 3] - sums[..., 2] ** 2 / sums[..., 1]) / (sums[..., 1] - 1.0)
        t = sums.sum(axis=0)
        u, T = t[:, 2] / t[:, 1], (t[:, 3] - t[:, 2] ** 2 / t[:, 1]) / (t[:, 1] - 1.0)
        se = lambda a: np.nanstd(a, axis=0, ddof=1) / np.sqrt(np.sum(np.isfinite(a), axis=0))  # noqa: E731
        return {"n": t[:, 1].tolist(), "acceptance": (t[:, 1] / t[:, 0]).tolist(), "u_x": u.tolist(),
                "T_xx": T.tolist(), "u_x_se": se(mean).tolist(), "T_xx_se": se(var).tolist()}

"""The sphere-tracking algorithm of §6.1: ``granulex track FRAMES_DIR --diameter-px 34
--tracking-limit 0.25 --out DIR``.

For each frame, read one at a time (memory does not grow with the sequence):

1. a binary edge image one pixel wide: gradient, non-maximum suppression and hysteresis
   thresholds (Canny, ``skimage.feature.canny``);
2. a partition into non-overlapping circles: a binary circle-edge template of the sphere's
   diameter (a ring of radii R - 1, R, R + 1 pixels) scanned over every pixel, counting the
   template pixels that coincide with the edge image (the circular Hough transform,
   ``skimage.transform.hough_circle``); a match needs ``match_threshold`` times the pixels of
   one complete outline, and of two overlapping matches (centres closer than ``separation`` d) the one with
   more coincident pixels is kept (``skimage.feature.peak_local_max`` over a disc); optionally
   the centre is refined to sub-pixel by a least-squares circle through the coincident edge
   pixels (``skimage.measure.CircleModel``);
3. the spheres are linked to the trajectories by proximity to their last known location,
   within L_tr: (5a) a trajectory matched to a sphere is extended to its centre, one not
   matched is terminated; (5b, lost in the printed text, restored) a sphere within L_tr of
   several trajectories, or a trajectory with several spheres within L_tr, is resolved by the
   assignment that links the most pairs with the least total distance
   (``scipy.optimize.linear_sum_assignment``); (5c) a sphere matched to no trajectory starts a
   new one. ``linker="trackpy"`` uses trackpy's linker instead (``trackpy.link_iter``, memory 0).
4. optionally (``rescan_every`` = K > 1) only the neighbourhood of the tracked spheres is
   searched, with the whole image re-examined every K frames for new spheres.

Each link gives a velocity sample, displacement × F, assigned to the strip of its mean
position; strips.csv has per strip the number of samples, ũ_x, T̃_xx, ũ_y, T̃_yy, their
standard errors by batch means (samples of one sphere are correlated), and the 80%
intervals (6.31)-(6.32). With camera.json (written by ``granulex synth``) or ``pixel_size``
and ``frame_rate``, they are also in SI units, and in U and H when those are known.
"""

from __future__ import annotations

import collections
import csv
import json
import math
import time
from pathlib import Path

import numpy as np
from attrs import asdict, define

from ...core.errors import OptionError
from . import errors as E
from . import options as opt

IMAGE_SUFFIXES = (".png", ".tif", ".tiff", ".bmp", ".jpg", ".jpeg")
LINKERS = ("nearest", "trackpy")
REFINES = ("fit", "none")
BATCHES = 10  # batch means for the standard errors of the strip statistics


@define(frozen=True)
class TrackerSettings:
    """What the tracker needs: sphere diameter in pixels, L_tr/d, the linker, and the
    detection parameters (Canny σ; the hysteresis thresholds as fractions of the 99th
    percentile of the smoothed gradient magnitude, so that they follow the image's contrast
    whether spheres fill it or not; the fraction of an outline that must coincide; the least
    centre distance of two spheres over d; the sub-pixel refinement; the full-rescan period)."""

    diameter_px: float
    tracking_limit: float
    linker: str = "nearest"
    canny_sigma: float = 1.2
    low_threshold: float = 0.2
    high_threshold: float = 0.4
    match_threshold: float = 0.75
    separation: float = 0.85
    refine: str = "fit"
    rescan_every: int = 1

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter_px

    @property
    def L_px(self) -> float:
        return self.tracking_limit * self.diameter_px


# ------------------------------------------------------------------ frames
def frame_paths(folder, field: str = "FRAMES_DIR") -> list[Path]:
    folder = Path(folder)
    if not folder.is_dir():
        raise OptionError(field, str(folder), "a directory of image frames (PNG, TIFF)")
    paths = sorted(p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    if not paths:
        raise OptionError(field, str(folder), "a directory with at least one image frame (PNG, TIFF, BMP, JPEG)")
    return paths


def read_frames(paths, field: str = "FRAMES_DIR"):
    """Greyscale frames as float arrays, one at a time; every frame must have the first's size."""
    from PIL import Image, UnidentifiedImageError

    shape = None
    for p in paths:
        try:
            with Image.open(p) as im:
                img = np.asarray(im.convert("F") if im.mode not in ("L", "I;16", "I") else im, dtype=float)
        except (OSError, UnidentifiedImageError, ValueError) as err:
            raise OptionError(field, str(p), f"a readable image ({type(err).__name__}: {err})") from None
        if shape is None:
            shape = img.shape
        elif img.shape != shape:
            raise OptionError(field, str(p), f"frames of one size: {p.name} is {img.shape[1]} × {img.shape[0]} pixels, "
                                            f"the first frame {shape[1]} × {shape[0]}")
        yield img


# ------------------------------------------------------------------ detection (steps 1-2)
class Detector:
    """Steps 1-2 of §6.1 on one frame. The template is a ring of radii r_e - 1 … r_e + 1: a
    one-pixel edge may fall on any of the three rasterised circles, and a match is scored
    against the pixels of one complete outline of radius r_e. The edge of a shaded sphere
    lies inside its outline (the gradient is steepest where the limb darkens), so r_e is
    calibrated on the first frame (:meth:`calibrate`): the radius, between 0.7 and 1.05 of
    d/2, whose best matches coincide most with the edge image."""

    def __init__(self, s: TrackerSettings):
        self.s = s
        self.sep = max(int(math.floor(s.separation * s.diameter_px)), 2)
        self.set_edge_radius(int(round(s.radius)))

    def set_edge_radius(self, r: int):
        from skimage.draw import circle_perimeter

        self.edge_radius = int(r)
        self.radii = np.arange(max(self.edge_radius - 1, 2), self.edge_radius + 2)
        self.outline_pixels = len(circle_perimeter(0, 0, self.edge_radius)[0])

    def calibrate(self, img) -> int:
        """Choose the template radius on ``img``: the mean coincident fraction of the best
        matches (as many as spheres could be seen) is largest at the spheres' edge radius."""
        from skimage.draw import circle_perimeter
        from skimage.feature import peak_local_max
        from skimage.transform import hough_circle

        edges = self.edges(img)
        R = self.s.radius
        n_best = max(3, int(0.2 * img.size / (math.pi * R**2)))
        best, best_score = int(round(R)), -1.0
        for r in range(max(int(math.floor(0.7 * R)), 3), int(math.ceil(1.05 * R)) + 1):
            count = hough_circle(edges, np.arange(r - 1, r + 2), normalize=False).sum(axis=0)
            peaks = peak_local_max(count, footprint=np.ones((3, 3), dtype=bool), min_distance=self.sep, p_norm=2,
                                   exclude_border=int(math.ceil(R)), num_peaks=n_best)
            if not len(peaks):
                continue
            score = float(np.mean(count[peaks[:, 0], peaks[:, 1]])) / len(circle_perimeter(0, 0, r)[0])
            if score > best_score:
                best, best_score = r, score
        self.set_edge_radius(best)
        return best

    def edges(self, img, mask=None):
        from scipy import ndimage
        from skimage.feature import canny

        smooth = ndimage.gaussian_filter(img, self.s.canny_sigma)
        strong = np.percentile(np.hypot(ndimage.sobel(smooth, 0), ndimage.sobel(smooth, 1)), 99.0)
        e = canny(img, sigma=self.s.canny_sigma, low_threshold=self.s.low_threshold * strong,
                  high_threshold=self.s.high_threshold * strong)
        return e if mask is None else e & mask

    def __call__(self, img, mask=None):
        """Centres (n, 2) as (column, row) with pixel centres at whole numbers, and the
        fraction of one outline coinciding with edges."""
        from skimage.feature import peak_local_max
        from skimage.transform import hough_circle

        edges = self.edges(img, mask)
        count = hough_circle(edges, self.radii, normalize=False).sum(axis=0)
        # local maxima, then the greedy rule: highest count first, none within sep of a kept one
        peaks = peak_local_max(count, footprint=np.ones((3, 3), dtype=bool), min_distance=self.sep, p_norm=2,
                               threshold_abs=self.s.match_threshold * self.outline_pixels,
                               exclude_border=int(math.ceil(self.s.radius)))
        if mask is not None and len(peaks):
            peaks = peaks[mask[peaks[:, 0], peaks[:, 1]]]
        score = count[peaks[:, 0], peaks[:, 1]] / self.outline_pixels if len(peaks) else np.zeros(0)
        centres = peaks[:, ::-1].astype(float)
        if self.s.refine == "fit" and len(peaks):
            centres = self._refine(edges, centres)
        return centres, score

    def _refine(self, edges, centres):
        """Least-squares circle through the edge pixels within 2 pixels of each matched
        template (kept if its centre moves by less than 2 pixels and its radius is within 2
        pixels of the template's)."""
        from scipy.spatial import cKDTree
        from skimage.measure import CircleModel

        rows, cols = np.nonzero(edges)
        pts = np.column_stack([cols, rows]).astype(float)
        tree = cKDTree(pts)
        r_e = self.edge_radius
        out = centres.copy()
        for i, c in enumerate(centres):
            near = np.asarray(tree.query_ball_point(c, r_e + 2.5), dtype=np.int64)
            if len(near) < 12:
                continue
            ring = pts[near]
            ring = ring[np.abs(np.hypot(*(ring - c).T) - r_e) < 2.0]
            if len(ring) < 12:
                continue
            model = CircleModel.from_estimate(ring)
            if not model or np.hypot(*(model.center - c)) > 2.0 or abs(model.radius - r_e) > 2.0:
                continue
            out[i] = model.center
        return out


# ------------------------------------------------------------------ linking (step 5)
class NearestLinker:
    """Step 5 of §6.1: proximity within L_tr, one sphere per trajectory (the assignment
    that links the most pairs with the least total distance)."""

    def __init__(self, L: float):
        self.L = L
        self.next_id = 0
        self.prev = np.zeros((0, 2))
        self.prev_ids = np.zeros(0, dtype=np.int64)

    def __call__(self, coords):
        from scipy.optimize import linear_sum_assignment
        from scipy.spatial.distance import cdist

        n = len(coords)
        labels = np.arange(self.next_id, self.next_id + n, dtype=np.int64)
        if n and len(self.prev):
            D = cdist(self.prev, coords)
            allowed = D <= self.L
            if allowed.any():
                cost = np.where(allowed, D, 1e6 * (1.0 + self.L))  # a forbidden pair costs more than all allowed
                r, c = linear_sum_assignment(cost)
                ok = allowed[r, c]
                labels[c[ok]] = self.prev_ids[r[ok]]
        fresh = ~np.isin(labels, self.prev_ids)
        labels[fresh] = np.arange(self.next_id, self.next_id + int(fresh.sum()))
        self.next_id += int(fresh.sum())
        self.prev, self.prev_ids = coords, labels
        return labels


def link(detections, s: TrackerSettings):
    """(frame, coords) pairs -> (frame, coords, labels), by the chosen linker."""
    if s.linker == "trackpy":
        import trackpy

        trackpy.quiet()
        frames = {}

        def feed():
            for k, coords in detections:
                frames[k] = coords
                yield k, coords[:, ::-1]  # trackpy's order (row, column) is irrelevant to distances

        for k, labels in trackpy.link_iter(feed(), s.L_px, memory=0):
            yield k, frames.pop(k), np.asarray(labels, dtype=np.int64)
        return
    linker = NearestLinker(s.L_px)
    for k, coords in detections:
        yield k, coords, linker(coords)


# ------------------------------------------------------------------ strips
class StripStatistics:
    """Velocity samples pooled by strip (streaming sums per batch of frames)."""

    def __init__(self, edges_px, n_frames):
        self.edges = np.asarray(edges_px, dtype=float)  # in "y up" pixels
        n = len(self.edges) - 1
        self.batch_len = max(1, int(math.ceil(max(n_frames - 1, 1) / BATCHES)))
        self.sums = np.zeros((BATCHES, n, 5))  # N, Σu, Σu², Σv, Σv²

    def add(self, frame, y_up, u, v):
        j = np.searchsorted(self.edges, y_up, side="right") - 1
        ok = (j >= 0) & (j < len(self.edges) - 1)
        b = min((frame - 1) // self.batch_len, BATCHES - 1)
        for col, val in enumerate((np.ones_like(u), u, u**2, v, v**2)):
            np.add.at(self.sums[b, :, col], j[ok], val[ok])

    def table(self, confidence=0.8):
        tot = self.sums.sum(axis=0)
        N = tot[:, 0]
        with np.errstate(invalid="ignore", divide="ignore"):
            u, v = tot[:, 1] / N, tot[:, 3] / N
            Tu = (tot[:, 2] - N * u**2) / (N - 1)
            Tv = (tot[:, 4] - N * v**2) / (N - 1)
            bN = self.sums[:, :, 0]
            bu = self.sums[:, :, 1] / bN
            bT = (self.sums[:, :, 2] - bN * bu**2) / (bN - 1)
        # batch means: the spread of the batches' estimates over √(batches), where ≥ 3 batches count
        full = bN > 1
        n_full = full.sum(axis=0)

        def batch_se(x):
            x = np.where(full, x, 0.0)
            m = x.sum(axis=0) / np.maximum(n_full, 1)
            var = np.where(full, (x - m) ** 2, 0.0).sum(axis=0) / np.maximum(n_full - 1, 1)
            return np.where(n_full > 2, np.sqrt(var / np.maximum(n_full, 1)), np.nan)

        ulo, uhi = E.mean_interval(u, Tu, N, confidence)
        tlo, thi = E.temperature_interval(Tu, N, confidence)
        return {"N": N, "u_x": u, "T_xx": Tu, "u_y": v, "T_yy": Tv, "u_x_se": batch_se(bu), "T_xx_se": batch_se(bT),
                "u_x_low": ulo, "u_x_high": uhi, "T_xx_low": tlo, "T_xx_high": thi}


# ------------------------------------------------------------------ the command
@define(frozen=True)
class TrackResult:
    summary: dict
    strips: dict
    out: Path


def _camera(folder, pixel_size, frame_rate, shape):
    """Pixel size, frame rate and the flow geometry: camera.json of a synthetic sequence,
    overridden by the options."""
    cam = {}
    path = Path(folder) / "camera.json"
    if path.is_file():
        try:
            cam = json.loads(path.read_text())
        except ValueError as err:
            raise OptionError("FRAMES_DIR", str(path), f"a camera.json as granulex synth writes it ({err})") from None
    if pixel_size is not None:
        cam["pixel_size_m"] = opt.length("--pixel-size", pixel_size)
    if frame_rate is not None:
        cam["frame_rate_per_s"] = opt.frame_rate("--frame-rate", frame_rate)
    cam.setdefault("height_px", shape[0])
    return cam


def track(frames_dir, out_dir, *, diameter_px, tracking_limit, linker="nearest", strip=None, pixel_size=None,
          frame_rate=None, rescan_every=1, refine="fit", match_threshold=0.75, overlay_frame=None,
          quiet: bool = False) -> TrackResult:
    """Track the spheres of the frames in ``frames_dir`` (see the module docstring) and
    write tracks.csv, strips.csv, summary.json and overlay.png (like Fig. 6.1(c)) to ``out_dir``.

    ``strip`` is a length ("1 mm", needs the pixel size) or pixels ("30 px"); default one
    sphere diameter. ``overlay_frame`` (default the last) is the frame drawn in overlay.png.
    """
    opt.require_extra("skimage", *(["trackpy"] if linker == "trackpy" else []))

    s = TrackerSettings(opt.positive("--diameter-px", diameter_px, "the sphere diameter in pixels"),
                        opt.positive("--tracking-limit", tracking_limit, "the tracking limit L_tr/d"),
                        opt.choice("--linker", linker, LINKERS),
                        match_threshold=opt.fraction("--match-threshold", match_threshold,
                                                     "the fraction of the template that must coincide, in (0, 1)"),
                        refine=opt.choice("--refine", refine, REFINES),
                        rescan_every=opt.count("--rescan-every", rescan_every, "frames between full rescans"))
    if s.diameter_px < 8:
        raise OptionError("--diameter-px", diameter_px, "at least 8 pixels per sphere diameter")
    paths = frame_paths(frames_dir)
    first = next(read_frames(paths[:1]))
    cam = _camera(frames_dir, pixel_size, frame_rate, first.shape)
    p, F = cam.get("pixel_size_m"), cam.get("frame_rate_per_s")
    U, H, y_top = cam.get("U_m_per_s"), cam.get("H_m"), cam.get("y_top_m")
    height = first.shape[0]
    # strips along "y up": from the first wall's sphere centres when the geometry is known
    if strip is None:
        width_px = s.diameter_px
    elif isinstance(strip, str) and strip.strip().endswith("px"):
        width_px = opt.positive("--strip", strip.strip()[:-2].strip(), "a strip width ('1 mm' or '30 px')")
    else:
        if p is None:
            raise OptionError("--strip", strip, "a width in pixels ('30 px'), or give --pixel-size (or camera.json)")
        width_px = opt.length("--strip", strip) / p
    if y_top is not None and p is not None and H is not None:
        y0_px = (0.0 - (y_top - height * p)) / p  # y = 0 in "y up" pixels from the image's bottom edge
        top_px = y0_px + H / p
    else:
        y0_px, top_px = 0.0, float(height)
    n_strips = max(1, int(math.ceil((top_px - y0_px) / width_px - 1e-9)))
    edges_px = np.minimum(y0_px + width_px * np.arange(n_strips + 1), top_px)
    stats = StripStatistics(edges_px, len(paths))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    detect = Detector(s)
    detect.calibrate(first)
    live = {}  # label -> last (col, row), for the neighbourhood search and the velocities
    history = collections.defaultdict(lambda: collections.deque(maxlen=25))  # the overlay's recent paths
    counts = {"detections": 0, "links": 0, "full_scans": 0}
    overlay_k = len(paths) - 1 if overlay_frame is None else \
        min(opt.count("--overlay-frame", overlay_frame, "a frame index", minimum=0), len(paths) - 1)
    overlay = {}
    t_start = time.perf_counter()

    def detections():
        frames = read_frames(paths)
        for k in opt.progress(len(paths), "track", quiet):
            img = next(frames)
            mask = None
            if s.rescan_every > 1 and k % s.rescan_every and live:
                mask = _neighbourhood(img.shape, np.array(list(live.values())), s.radius + s.L_px + 3)
            else:
                counts["full_scans"] += 1
            centres, _ = detect(img, mask)
            counts["detections"] += len(centres)
            if k == overlay_k:
                overlay["image"] = img
            yield k, centres

    with open(out / "tracks.csv", "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(["track", "frame", "x_px", "y_px"] + (["x_m", "y_m"] if p and y_top is not None else []))
        for k, coords, labels in link(detections(), s):
            now = {int(lab): c for lab, c in zip(labels, coords)}
            both = [lab for lab in now if lab in live]
            if both:
                a = np.array([live[lab] for lab in both])
                b = np.array([now[lab] for lab in both])
                d = b - a
                mid_row = 0.5 * (a[:, 1] + b[:, 1])
                # velocities in "y up" pixels per frame
                stats.add(k, height - 0.5 - mid_row, d[:, 0], -d[:, 1])
                counts["links"] += len(both)
            for lab, c in now.items():
                row = [lab, k, f"{c[0]:.3f}", f"{c[1]:.3f}"]
                if p and y_top is not None:
                    x0 = cam.get("x_left_m", 0.0)
                    row += [f"{x0 + (c[0] + 0.5) * p:.9g}", f"{y_top - (c[1] + 0.5) * p:.9g}"]
                wr.writerow(row)
                history[lab].append(c)
            for lab in list(history):
                if lab not in now:
                    del history[lab]
            live.clear()
            live.update(now)
            if k == overlay_k:
                overlay.update(coords=coords, paths=[np.array(history[lab]) for lab in now])
    elapsed = time.perf_counter() - t_start
    table = stats.table()
    strips = _strip_columns(table, edges_px, y0_px, p, F, U, H)
    _write_csv(out / "strips.csv", strips)
    n_tracks = _count_tracks(out / "tracks.csv")
    summary = {"frames": len(paths), "image_px": [int(first.shape[1]), int(first.shape[0])],
               "settings": asdict(s), "detections": counts["detections"],
               "detections_per_frame": counts["detections"] / len(paths), "trajectories": n_tracks,
               "velocity_samples": counts["links"], "full_scans": counts["full_scans"],
               "mean_trajectory_length_frames": (counts["detections"] / n_tracks) if n_tracks else 0.0,
               "edge_radius_px": detect.edge_radius, "pixel_size_m": p, "frame_rate_per_s": F, "U_m_per_s": U,
               "H_m": H, "strip_px": width_px,
               "seconds": elapsed, "frames_per_second_processed": len(paths) / elapsed if elapsed else None}
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    if "coords" in overlay:
        _draw_overlay(out / "overlay.png", overlay, s, overlay_k)
    return TrackResult(summary, strips, out)


def _neighbourhood(shape, centres, radius):
    """Pixels within ``radius`` of any tracked centre."""
    from scipy import ndimage

    seeds = np.zeros(shape, dtype=bool)
    idx = np.clip(np.rint(centres[:, ::-1]).astype(int), 0, np.array(shape) - 1)
    seeds[idx[:, 0], idx[:, 1]] = True
    return ndimage.distance_transform_edt(~seeds) <= radius


def _strip_columns(t, edges_px, y0_px, p, F, U, H):
    cols = {"y_low_px": edges_px[:-1] - y0_px, "y_high_px": edges_px[1:] - y0_px, "samples": t["N"]}
    px = {"u_x": 1, "T_xx": 2, "u_y": 1, "T_yy": 2, "u_x_se": 1, "T_xx_se": 2, "u_x_low": 1, "u_x_high": 1,
          "T_xx_low": 2, "T_xx_high": 2}
    for k, power in px.items():
        cols[f"{k}_px{'2' if power == 2 else ''}_per_frame{'2' if power == 2 else ''}"] = t[k]
    if p and F:
        cols["y_low_m"], cols["y_high_m"] = (edges_px[:-1] - y0_px) * p, (edges_px[1:] - y0_px) * p
        for k, power in px.items():
            cols[f"{k}_{'m_per_s' if power == 1 else 'm2_per_s2'}"] = t[k] * (p * F) ** power
        if U and H:
            cols["y_over_H"] = 0.5 * (cols["y_low_m"] + cols["y_high_m"]) / H
            for k, power in px.items():
                cols[f"{k}_over_U{'2' if power == 2 else ''}"] = t[k] * (p * F / U) ** power
    return cols


def _write_csv(path, cols):
    with open(path, "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(cols)
        for row in zip(*cols.values()):
            wr.writerow(["" if not np.isfinite(x) else f"{x:.8g}" for x in row])


def _count_tracks(path) -> int:
    with open(path, newline="") as fh:
        return len({row[0] for row in csv.reader(fh)}) - 1


def _draw_overlay(path, overlay, s, k):
    """Fig. 6.1(c): the frame, the detected spheres and their recent trajectories."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    img = overlay["image"]
    h, w = img.shape
    fig, ax = plt.subplots(figsize=(min(12, w / 50), min(12, w / 50) * h / w))
    ax.imshow(img, cmap="gray", vmin=0, vmax=255)
    for c in overlay["coords"]:
        ax.add_patch(Circle(c, s.radius, fill=False, color="tab:orange", lw=0.8))
    for path_ in overlay["paths"]:
        if len(path_) > 1:
            ax.plot(path_[:, 0], path_[:, 1], "-", color="tab:cyan", lw=0.9)
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_axis_off()
    ax.set_title(f"frame {k}: {len(overlay['coords'])} spheres, trajectories of the last ≤ 25 frames", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

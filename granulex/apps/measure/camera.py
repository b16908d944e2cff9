"""A camera at the window: the frame-rate trade-off of §6.3 and the virtual camera on a Solution.

- :func:`camera_window` — ``granulex camera-window``: the frame rates F/F₀ (6.21) at which
  every error in T_xx stays within a tolerance (Fig. 6.5), or the statement that none does,
  with the best achievable error.
- :func:`measure_solution` — ``granulex measure``: what a camera with a given frame rate,
  pixel size, tracking limit and strip width reports of a solved flow, strip by strip, with
  each error contribution (Fig. 6.6); :meth:`Measurement.write` writes measured.csv,
  summary.json and profiles.png.
- :func:`predict` — the same at one point, from quantities with their units.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
from attrs import asdict, define, field
from attrs import evolve as attrs_evolve
from scipy import optimize

from ...core.errors import OptionError
from . import errors as E
from . import options as opt
from .profile import FlowProfile

WINDOWS = ("circle", "rectangle")
COLLISION_MODELS = ("single", "poisson", "none")
CRITERIA = ("each", "combined")


# ================================================================ frame-rate window
@define(frozen=True)
class FrameRateWindow:
    """The admissible frame rates of one flow state (Fig. 6.5): ``interval`` (F/F₀ low, high),
    or None when no frame rate keeps the errors within ``tolerance``; ``best`` the F/F₀ with
    the least error and ``best_error`` that error; ``errors_at`` the relative errors in T_xx
    of each contribution at the bounds (or at the best rate)."""

    state: dict
    tolerance: float
    criterion: str
    interval: tuple | None
    best: float
    best_error: float
    errors_at: dict
    F0: float | None = None  # 1/s, when the speed and diameter are known

    def frames_per_second(self, x: float) -> float | None:
        return None if self.F0 is None else x * self.F0

    def describe(self) -> str:
        s = self.state
        head = (f"u_x/U = {s['u_over_U']:.4g}, √T/U = {s['sqrtT_over_U']:.4g}, ν = {s['nu']:.4g}, "
                f"d/p = {s['d_over_p']:.4g}, L_tr/d = {s['Ltr_over_d']:.4g}, G = {s['G']:.4g}; "
                f"window {s['window']}, criterion '{self.criterion}', tolerance ±{100 * self.tolerance:.3g}%")
        lines = [head]

        def rate(x):
            fps = self.frames_per_second(x)
            return f"F/F0 = {x:.4g}" + (f" ({fps:.4g} frames/s)" if fps is not None else "")

        def errs(d):
            return ", ".join(f"{k} {100 * v:+.2f}%" for k, v in d.items() if k != "alpha") + f", α = {d['alpha']:.3g}"

        if self.interval is None:
            lines.append(f"no frame rate keeps every error in T_xx within ±{100 * self.tolerance:.3g}%: "
                         f"the best is {rate(self.best)} with a largest error of {100 * self.best_error:.2f}% "
                         "(a finer pixel or a longer tracking limit would help)")
            lines.append(f"  at the best rate: {errs(self.errors_at['best'])}")
        else:
            lo, hi = self.interval
            lines.append(f"admissible frame rates: {rate(lo)} to {rate(hi)}")
            lines.append(f"  at the low end: {errs(self.errors_at['low'])}")
            lines.append(f"  at the high end: {errs(self.errors_at['high'])}")
            lines.append(f"  least error {100 * self.best_error:.2f}% at {rate(self.best)}")
        if self.F0 is not None:
            lines.append(f"F0 = U/(d/2) = {self.F0:.4g} 1/s (6.21)")
        return "\n".join(lines)


def _scalar_errors(x, state, window):
    r = E.relative_errors(np.atleast_1d(x), u_star=state["u_over_U"], T_star=state["sqrtT_over_U"] ** 2, G=state["G"],
                          d_over_p=state["d_over_p"], Ltr_over_d=state["Ltr_over_d"], window=window)
    return r


def _criterion(r, criterion):
    if criterion == "each":
        return np.maximum.reduce([np.abs(r["tracking"]), np.abs(r["pixel"]), np.abs(r["collisions"])])
    return np.abs(r["combined"])


def camera_window(*, u_over_U, sqrtT_over_U, nu, diameter_px, tracking_limit, tolerance=0.1, speed=None,
                  diameter=None, radial_distribution: str = "carnahan_starling_torquato", window: str = "circle",
                  criterion: str = "each", F_range=(0.01, 100.0)) -> FrameRateWindow:
    """The frame rates at which the errors in T_xx stay within ``tolerance`` (§6.3, Fig. 6.5).

    A state u_x/U, √T/U, ν (U the wall speed that sets F₀ = U/(d/2), Eq. 6.21), the sphere
    diameter in pixels d/p and L_tr/d. With ``criterion`` "each" (the thesis's), every
    contribution alone — tracking (6.11), pixels (6.22), collisions (6.30) — stays within
    ±tolerance, so no admissible rate relies on errors compensating; "combined" bounds the
    error of all of them together (:func:`~granulex.apps.measure.errors.measured_moments`).
    Rates where α = f_coll/F ≥ 1 are outside the collision theory and never admissible.
    ``speed`` and ``diameter`` (quantities, e.g. "0.8 m/s", "2 mm") add frames per second.
    """
    u = opt.number("u_over_U", u_over_U, "u_x/U, a number")
    w = opt.positive("sqrtT_over_U", sqrtT_over_U, "√T/U")
    nu = opt.volume_fraction("nu", nu)
    dp = opt.positive("diameter_px", diameter_px, "the sphere diameter in pixels")
    L = opt.positive("tracking_limit", tracking_limit, "the tracking limit L_tr/d")
    tol = opt.fraction("tolerance", tolerance, "a relative tolerance in (0, 1)")
    window = opt.choice("window", window, WINDOWS)
    criterion = opt.choice("criterion", criterion, CRITERIA)
    F0 = None
    if (speed is None) != (diameter is None):
        raise OptionError("speed" if speed is None else "diameter", None, "both the speed and the diameter (or neither)")
    if speed is not None:
        F0 = 2.0 * opt.velocity("speed", speed) / opt.length("diameter", diameter)
    G = float(E.radial_G(nu, radial_distribution))
    state = {"u_over_U": u, "sqrtT_over_U": w, "nu": nu, "d_over_p": dp, "Ltr_over_d": L, "G": G, "window": window}
    f_star = 24.0 / E.SQRT_PI * G * w  # f_coll d/U; α = f_star/(2F/F0)
    lo_valid = max(F_range[0], f_star / (2.0 * E.COLLISION_VALIDITY) * (1 + 1e-9))
    grid = np.geomspace(lo_valid, F_range[1], 3000)

    def excess(x):
        return float(_criterion(_scalar_errors(x, state, window), criterion)[0]) - tol

    vals = _criterion(_scalar_errors(grid, state, window), criterion) - tol
    ok = vals <= 0
    k_best = int(np.argmin(vals))
    lo_b, hi_b = grid[max(k_best - 1, 0)], grid[min(k_best + 1, len(grid) - 1)]
    best = optimize.minimize_scalar(lambda x: excess(x), bounds=(lo_b, hi_b), method="bounded",
                                    options={"xatol": 1e-10 * grid[k_best]}).x
    best_err = excess(best) + tol
    at = lambda x: {k: float(v[0]) for k, v in _scalar_errors(x, state, window).items()}  # noqa: E731
    if not ok.any():
        return FrameRateWindow(state, tol, criterion, None, float(best), best_err, {"best": at(best)}, F0)
    # the admissible run that contains the best rate (the criterion "each" has only one)
    i = j = int(np.argmin(np.where(ok, vals, np.inf)))
    while i > 0 and ok[i - 1]:
        i -= 1
    while j < len(grid) - 1 and ok[j + 1]:
        j += 1
    low = grid[i] if i == 0 else optimize.brentq(excess, grid[i - 1], grid[i], xtol=1e-12)
    high = grid[j] if j == len(grid) - 1 else optimize.brentq(excess, grid[j], grid[j + 1], xtol=1e-12)
    return FrameRateWindow(state, tol, criterion, (float(low), float(high)), float(best), best_err,
                           {"low": at(low), "high": at(high), "best": at(best)}, F0)


# ================================================================ virtual camera
@define(frozen=True)
class Camera:
    """A camera at the window: frame rate F [1/s], pixel size p [m], tracking limit L_tr/d,
    strip width δ [m] (None: one sphere diameter), the tracking window's shape and the
    collision model of :func:`~granulex.apps.measure.errors.measured_moments`, and the
    effective resolution p′ of the centres [m] (None: p, the centre relocated to the centre of
    its pixel, 6.13; a sub-pixel detector has p′ < p, §6.2.2 and 6.23)."""

    frame_rate: float
    pixel_size: float
    tracking_limit: float
    strip: float | None = None
    window: str = "circle"
    collisions: str = "single"
    effective_pixel: float | None = None

    @property
    def resolution(self) -> float:
        return self.effective_pixel or self.pixel_size

    @classmethod
    def from_options(cls, *, frame_rate, pixel_size, tracking_limit, strip=None, window="circle",
                     collisions="single", effective_pixel=None, names=None) -> Camera:
        """Read the options (quantities with units as text or pint); errors name ``names[key]``
        (the command-line spelling) or the key."""
        n = {"frame_rate": "frame_rate", "pixel_size": "pixel_size", "tracking_limit": "tracking_limit",
             "strip": "strip", "window": "window", "collisions": "collisions", "effective_pixel": "effective_pixel",
             **(names or {})}
        return cls(opt.frame_rate(n["frame_rate"], frame_rate), opt.length(n["pixel_size"], pixel_size),
                   opt.positive(n["tracking_limit"], tracking_limit, "the tracking limit L_tr/d"),
                   None if strip is None else opt.length(n["strip"], strip), opt.choice(n["window"], window, WINDOWS),
                   opt.choice(n["collisions"], collisions, COLLISION_MODELS),
                   None if effective_pixel is None else opt.length(n["effective_pixel"], effective_pixel))


COLUMNS = (  # measured.csv: name, what it is
    ("y_low_over_H", "strip lower edge y/H"), ("y_high_over_H", "strip upper edge y/H"),
    ("y_over_H", "strip centre y/H"), ("y_m", "strip centre y [m]"), ("nu", "mean volume fraction in the strip"),
    ("u_x_true_over_U", "true u_x/U (ν-weighted strip mean)"),
    ("u_x_measured_over_U", "measured ũ_x/U, all errors"),
    ("du_x_tracking_over_U", "Δu_x/U from tracking loss alone (6.9)/(6.5)"),
    ("T_xx_true_over_U2", "true T_xx/U² (ν-weighted strip mean)"),
    ("T_xx_measured_over_U2", "measured T̃_xx/U², all errors"),
    ("dT_xx_tracking_over_U2", "ΔT_xx/U² from tracking loss alone (6.11)/(6.5)"),
    ("dT_xx_pixel_over_U2", "ΔT_xx/U² from the pixel size alone (6.20), with p′ if given"),
    ("dT_xx_collisions_over_U2", "ΔT_xx/U² from undetected collisions alone (6.30)"),
    ("dT_xx_strip_over_U2", "ΔT_xx/U² from the mean-velocity gradient across the strip (6.35)"),
    ("u_y_measured_over_U", "measured ũ_y/U (6.10)"), ("T_yy_measured_over_U2", "measured T̃_yy/U² (6.12)"),
    ("alpha", "collisions per frame α = f_coll/F (6.25); (6.30) holds for α < 1"),
    ("tracked_fraction", "fraction of the strip's spheres the tracker keeps, A"),
    ("u_x_true_m_per_s", "true u_x [m/s]"), ("u_x_measured_m_per_s", "measured ũ_x [m/s]"),
    ("T_xx_true_m2_per_s2", "true T_xx [m²/s²]"), ("T_xx_measured_m2_per_s2", "measured T̃_xx [m²/s²]"),
)
INTERVAL_COLUMNS = (
    ("samples", "expected velocity samples in the strip (spheres within a diameter of the window)"),
    ("u_x_low_over_U", "lower end of the (6.31) interval of ũ_x/U"), ("u_x_high_over_U", "upper end, (6.31)"),
    ("T_xx_low_over_U2", "lower end of the (6.32) interval of T̃_xx/U²"), ("T_xx_high_over_U2", "upper end, (6.32)"),
)
_NODES_PER_STRIP = 24


@define(frozen=True)
class Measurement:
    """The virtual camera's strips: ``columns`` (name -> array, see ``COLUMNS``), the
    profile and camera it was computed for, and the warnings (α ≥ 1, strips with nothing
    tracked)."""

    profile: FlowProfile
    camera: Camera
    columns: dict
    warnings: list = field(factory=list)
    frames: int | None = None
    confidence: float = 0.8

    def write(self, out_dir) -> Path:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        with open(out / "measured.csv", "w", newline="") as fh:
            wr = csv.writer(fh)
            wr.writerow(self.columns)
            for row in zip(*self.columns.values()):
                wr.writerow(["" if not np.isfinite(x) else f"{x:.8g}" for x in row])
        summary = {"title": self.profile.title, "source": self.profile.source,
                   "camera": {**asdict(self.camera), "frame_rate_unit": "1/s", "pixel_size_unit": "m",
                              "strip_unit": "m", "tracking_limit_unit": "L_tr/d"},
                   "F0_per_s": self.profile.F0, "F_over_F0": self.camera.frame_rate / self.profile.F0,
                   "d_over_p": self.profile.diameter / self.camera.pixel_size,
                   "U_m_per_s": self.profile.U, "diameter_m": self.profile.diameter, "H_m": self.profile.H,
                   "frames": self.frames, "confidence": self.confidence if self.frames else None,
                   "columns": dict(COLUMNS + (INTERVAL_COLUMNS if self.frames else ())),
                   "warnings": self.warnings}
        (out / "summary.json").write_text(json.dumps(summary, indent=2))
        self.plot(out / "profiles.png")
        return out

    def plot(self, path=None, title: str | None = None):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        c = self.columns
        y = c["y_over_H"]
        fig, axes = plt.subplots(1, 3, figsize=(11, 4), sharey=True)
        axes[0].plot(self.profile.u_over_U, self.profile.y_over_H, "k-", label="true (solution)")
        axes[0].plot(c["u_x_measured_over_U"], y, "ro--", ms=3, label="measured")
        axes[1].plot(self.profile.sqrtT_over_U**2, self.profile.y_over_H, "k-", label="true (solution)")
        axes[1].plot(c["T_xx_measured_over_U2"], y, "ro--", ms=3, label="measured")
        if self.frames:
            axes[1].fill_betweenx(y, c["T_xx_low_over_U2"], c["T_xx_high_over_U2"], color="r", alpha=0.15,
                                  label=f"{100 * self.confidence:.0f}% interval (6.32)")
            axes[0].fill_betweenx(y, c["u_x_low_over_U"], c["u_x_high_over_U"], color="r", alpha=0.15)
        T = c["T_xx_true_over_U2"]
        for key, label, style in (("dT_xx_tracking_over_U2", "tracking (6.11)", "-"),
                                  ("dT_xx_pixel_over_U2", "pixels (6.20)", "--"),
                                  ("dT_xx_collisions_over_U2", "collisions (6.30)", ":"),
                                  ("dT_xx_strip_over_U2", "strip (6.35)", "-.")):
            axes[2].plot(100 * c[key] / T, y, style, label=label)
        axes[2].plot(100 * (c["T_xx_measured_over_U2"] / T - 1), y, "k-", lw=2, label="all together")
        axes[2].axvline(0, color="0.6", lw=0.8)
        for ax, label in zip(axes, ("$u_x/U$", "$T_{xx}/U^2$", "relative error in $T_{xx}$ [%]")):
            ax.set_xlabel(label)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        axes[0].set_ylabel("$y/H$")
        cam = self.camera
        fig.suptitle(title or (f"{self.profile.title or 'virtual camera'}\nF = {cam.frame_rate:g}/s "
                               f"(F/F0 = {cam.frame_rate / self.profile.F0:.3g}), d/p = "
                               f"{self.profile.diameter / cam.pixel_size:.3g}, L_tr = {cam.tracking_limit:g} d, "
                               f"strip {1e3 * self.strip_width:.3g} mm, {cam.window} window"), fontsize=9)
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=120)
            plt.close(fig)
        return fig

    @property
    def strip_width(self) -> float:
        return self.camera.strip or self.profile.diameter


def strip_edges(profile: FlowProfile, width: float) -> np.ndarray:
    """Strips of ``width`` from the first wall's sphere-centre plane across the flow; the
    last one ends at the other wall (it is narrower if H is not a multiple of the width)."""
    n = max(1, int(math.ceil(profile.H / width - 1e-9)))
    return np.minimum(np.arange(n + 1) * width, profile.H)


def measure_solution(source, camera: Camera, *, frames: int | None = None, view_width: float | None = None,
                     confidence: float = 0.8, points: int | None = None) -> Measurement:
    """The virtual camera: what ``camera`` reports of the flow of ``source`` (a Solution, a
    written solution directory or a scene, see :class:`FlowProfile`), strip by strip.

    In each strip the camera samples spheres in proportion to ν(y); each point carries the
    local distribution (6.6) with u(y), T(y), ∂u/∂y, and is measured by
    :func:`~granulex.apps.measure.errors.measured_moments` (collisions at α = f_coll/F with
    f_coll of (6.24), or the profile's measured one, pixels (6.20), the tracking window abs(ṽ) ≤ L_tr F); the strip's statistics
    pool its points weighted by ν and the tracked fraction, so the mean-velocity gradient
    across the strip enters as (6.35) does. Each contribution is also computed alone. With
    ``frames``, the expected number of velocity samples (spheres within a diameter of the
    window, over ``view_width``, default 400 pixels) gives the intervals (6.31)-(6.32).
    """
    profile = source if isinstance(source, FlowProfile) else FlowProfile.load(source, points=points)
    cam = camera
    d, U = profile.diameter, profile.U
    width = cam.strip or d
    if width > profile.H:
        raise OptionError("strip", width, f"a strip no wider than the flow ({profile.H:.4g} m)")
    edges = strip_edges(profile, width)
    x, w = E.gauss_legendre(_NODES_PER_STRIP)
    lo, hi = edges[:-1, None], edges[1:, None]
    y = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x  # (strips, nodes)
    wq = 0.5 * (hi - lo) * w
    u, T, nu, gamma = profile.at(y)
    G = E.radial_G(nu, profile.radial_distribution)
    alpha = profile.collision_frequency(y) / cam.frame_rate
    noise = E.pixel_temperature_error(cam.resolution, cam.frame_rate)
    Utr = cam.tracking_limit * d * cam.frame_rate
    ds = d * gamma
    weight = nu * wq

    def pooled(m):
        a = np.nan_to_num(m.acceptance)
        wa = weight * a
        total = wa.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            um = np.sum(wa * np.nan_to_num(m.u_x), axis=1) / total
            Tm = np.sum(wa * (np.nan_to_num(m.T_xx) + (np.nan_to_num(m.u_x) - um[:, None]) ** 2), axis=1) / total
            uy = np.sum(wa * np.nan_to_num(m.u_y), axis=1) / total
            Tyy = np.sum(wa * (np.nan_to_num(m.T_yy) + (np.nan_to_num(m.u_y) - uy[:, None]) ** 2), axis=1) / total
        return um, Tm, uy, Tyy, total / weight.sum(axis=1)

    no_window = np.full_like(u, np.inf)
    kw = dict(d_shear=ds, G=G, window=cam.window, collisions=cam.collisions)
    everything = pooled(E.measured_moments(u, T, U_tr=Utr, pixel_noise=noise, alpha=alpha, **kw))
    tracking = pooled(E.measured_moments(u, T, U_tr=Utr, **kw))
    strip_only = pooled(E.measured_moments(u, T, U_tr=no_window, **kw))  # the velocity spread across the strip
    u_true = np.sum(weight * u, axis=1) / weight.sum(axis=1)
    T_true = np.sum(weight * T, axis=1) / weight.sum(axis=1)
    alpha_strip = np.sum(weight * alpha, axis=1) / weight.sum(axis=1)
    dT_coll = np.sum(weight * T * (np.asarray(E.measured_moments(u, T, U_tr=no_window, alpha=alpha, **kw).T_xx) / T
                                   - 1.0), axis=1) / weight.sum(axis=1)
    H = profile.H
    cols = {
        "y_low_over_H": edges[:-1] / H, "y_high_over_H": edges[1:] / H, "y_over_H": 0.5 * (edges[1:] + edges[:-1]) / H,
        "y_m": 0.5 * (edges[1:] + edges[:-1]), "nu": np.sum(weight, axis=1) / np.sum(wq, axis=1),
        "u_x_true_over_U": u_true / U, "u_x_measured_over_U": everything[0] / U,
        "du_x_tracking_over_U": (tracking[0] - u_true) / U,
        "T_xx_true_over_U2": T_true / U**2, "T_xx_measured_over_U2": everything[1] / U**2,
        "dT_xx_tracking_over_U2": (tracking[1] - strip_only[1]) / U**2,
        "dT_xx_pixel_over_U2": np.full(len(u_true), noise / U**2),
        "dT_xx_collisions_over_U2": dT_coll / U**2,
        "dT_xx_strip_over_U2": (strip_only[1] - T_true) / U**2,
        "u_y_measured_over_U": everything[2] / U, "T_yy_measured_over_U2": everything[3] / U**2,
        "alpha": alpha_strip, "tracked_fraction": everything[4],
        "u_x_true_m_per_s": u_true, "u_x_measured_m_per_s": everything[0],
        "T_xx_true_m2_per_s2": T_true, "T_xx_measured_m2_per_s2": everything[1],
    }
    warnings = []
    if np.any(alpha_strip >= E.COLLISION_VALIDITY) and cam.collisions == "single":
        k = np.flatnonzero(alpha_strip >= E.COLLISION_VALIDITY)
        warnings.append(f"α = f_coll/F ≥ 1 in {len(k)} strip(s) (largest {alpha_strip.max():.3g}): (6.30) assumes at "
                        "most one collision per frame there; raise the frame rate or use collisions='poisson'")
    empty = everything[4] < 1e-12
    if np.any(empty):
        warnings.append(f"the tracker keeps no sphere in {int(empty.sum())} strip(s) (the mean flow is faster than "
                        f"U_tr = L_tr F = {Utr:.3g} m/s there): their measured values are empty")
        for key in ("u_x_measured_over_U", "T_xx_measured_over_U2", "u_y_measured_over_U", "T_yy_measured_over_U2",
                    "u_x_measured_m_per_s", "T_xx_measured_m2_per_s2"):
            cols[key] = np.where(empty, np.nan, cols[key])
    if frames is not None:
        frames = opt.count("frames", frames, "the number of frames")
        view = view_width or 400 * cam.pixel_size
        # spheres per unit window area with centres within a diameter of it: n d = 6ν/(πd²)
        per_frame = np.sum(weight, axis=1) * 6.0 / (math.pi * d**2) * view
        N = np.maximum(per_frame * frames * everything[4], 2.0)
        cols["samples"] = N
        ulo, uhi = E.mean_interval(everything[0], everything[1], N, confidence)
        tlo, thi = E.temperature_interval(everything[1], N, confidence)
        cols.update(u_x_low_over_U=ulo / U, u_x_high_over_U=uhi / U, T_xx_low_over_U2=tlo / U**2,
                    T_xx_high_over_U2=thi / U**2)
    return Measurement(profile, cam, cols, warnings, frames, confidence)


# ================================================================ one point, with units
def predict(*, u_x, granular_temperature, nu, diameter, frame_rate, pixel_size, tracking_limit, shear_rate="0 1/s",
            strip=None, window: str = "circle", collisions: str = "single",
            radial_distribution: str = "carnahan_starling_torquato") -> dict:
    """What a camera reports at one point of a flow, from quantities with their units:
    u_x ("0.4 m/s"), T ("0.0064 m^2/s^2"), ν, d ("2 mm"), F ("1000/s"), p ("0.049 mm"), L_tr/d
    (a number), ∂u_x/∂y ("50 1/s") and the strip width δ (default: a strip too thin to
    matter). The virtual camera of :func:`measure_solution` on one strip of uniform shear.
    Returns pint quantities: the measured ũ_x, T̃_xx, ũ_y, T̃_yy and each contribution alone
    (du_x_tracking, dT_xx_tracking, dT_xx_pixel, dT_xx_collisions, dT_xx_strip), with α and the
    tracked fraction."""
    from ...core import units

    u = float(units.quantity("u_x", u_x, "[length] / [time]").magnitude)
    T = opt.quantity("granular_temperature", granular_temperature, units.GRANULAR_TEMPERATURE,
                     "a positive granular temperature with its unit, e.g. '0.0064 m^2/s^2'")
    nu = opt.volume_fraction("nu", nu)
    d = opt.length("diameter", diameter)
    gamma = float(units.quantity("shear_rate", shear_rate, "1 / [time]").magnitude)
    cam = Camera.from_options(frame_rate=frame_rate, pixel_size=pixel_size, tracking_limit=tracking_limit, strip=strip,
                              window=window, collisions=collisions)
    delta = cam.strip or 1e-6 * d
    # one strip of width δ in a uniform shear, with U = 1 m/s so that the columns are SI
    one = FlowProfile("", np.array([0.0, 1.0]), np.array([u - gamma * delta / 2, u + gamma * delta / 2]),
                      np.full(2, math.sqrt(T)), np.full(2, nu), d, 1.0, delta, radial_distribution)
    c = {k: float(v[0]) for k, v in measure_solution(one, attrs_evolve(cam, strip=delta)).columns.items()}
    ureg = units.registry()
    v, v2 = ureg("m/s"), ureg("m^2/s^2")
    return {"u_x": c["u_x_measured_over_U"] * v, "T_xx": c["T_xx_measured_over_U2"] * v2,
            "u_y": c["u_y_measured_over_U"] * v, "T_yy": c["T_yy_measured_over_U2"] * v2,
            "du_x_tracking": c["du_x_tracking_over_U"] * v, "dT_xx_tracking": c["dT_xx_tracking_over_U2"] * v2,
            "dT_xx_pixel": c["dT_xx_pixel_over_U2"] * v2, "dT_xx_collisions": c["dT_xx_collisions_over_U2"] * v2,
            "dT_xx_strip": c["dT_xx_strip_over_U2"] * v2, "alpha": c["alpha"], "tracked_fraction": c["tracked_fraction"]}

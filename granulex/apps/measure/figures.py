"""Figs. 6.2-6.6: the error theory against synthetic measurements (``granulex figure 6.x``).

Figs. 6.2-6.4 and the symbols of 6.6 track synthetic sequences (:mod:`.studies`; each figure
runs its cases, minutes to tens of minutes, with progress on stderr; ``granulex figure 6.x
--results FILE`` draws from stored study results instead, as the documentation build does
with docs/measurement_validation.json); Fig. 6.5 is the theory alone. The thesis's
molecular-dynamics data are not available; the synthetic sequences take their place.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import numpy as np

from ...core.errors import OptionError
from . import errors as E

FIG65 = {"u_over_U": 0.5, "sqrtT_over_U": 0.08, "nu": 0.3, "d_over_p": 100.0, "Ltr_over_d": 0.25,
         "d_over_p_experiment": 41.0}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path, title):
    fig.suptitle(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    _plt().close(fig)


def _arr(v):
    return np.array([np.nan if x is None else x for x in v], dtype=float)


# ------------------------------------------------------------------ Fig. 6.5
def figure_6_5(path):
    """Fig. 6.5: the relative errors in T_xx against F/F₀ for u_x/U = 0.5, √T/U = 0.08, ν = 0.3
    (the caption's state) with L_tr = d/4 and d/p = 100 (the caption gives neither; with these
    its two statements hold: a window at ±10%, none at ±5%), the pixel error at the
    experiment's 41 pixels per diameter beside it, and the admissible windows."""
    from .camera import camera_window

    plt = _plt()
    s = FIG65
    G = float(E.radial_G(s["nu"]))
    F = np.geomspace(0.4, 6.0, 600)
    kw = dict(u_star=s["u_over_U"], T_star=s["sqrtT_over_U"] ** 2, G=G, Ltr_over_d=s["Ltr_over_d"])
    circle = E.relative_errors(F, d_over_p=s["d_over_p"], window="circle", **kw)
    square = E.relative_errors(F, d_over_p=s["d_over_p"], window="rectangle", **kw)
    coarse = E.relative_errors(F, d_over_p=s["d_over_p_experiment"], window="circle", **kw)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    valid = circle["alpha"] < E.COLLISION_VALIDITY
    ax.plot(F, 100 * circle["tracking"], "k-", label="tracking, circle (6.5)")
    ax.plot(F, 100 * square["tracking"], "k-", lw=0.6, alpha=0.5, label="tracking, square (6.11)")
    ax.plot(F, 100 * circle["pixel"], "k--", label=f"pixels (6.22), d/p = {s['d_over_p']:g}")
    ax.plot(F, 100 * coarse["pixel"], "k--", lw=0.6, alpha=0.5, label=f"pixels, d/p = {s['d_over_p_experiment']:g}")
    ax.plot(F[valid], 100 * circle["collisions"][valid], "k:", lw=1.5, label="collisions (6.30), α < 1")
    ax.plot(F, 100 * circle["combined"], "-", color="tab:red", lw=1, label="all together")
    windows = []
    for tol, colour in ((0.10, "tab:blue"), (0.05, "tab:orange")):
        ax.axhline(100 * tol, color="0.5", ls=":", lw=0.8)
        ax.axhline(-100 * tol, color="0.5", ls=":", lw=0.8)
        w = camera_window(u_over_U=s["u_over_U"], sqrtT_over_U=s["sqrtT_over_U"], nu=s["nu"],
                          diameter_px=s["d_over_p"], tracking_limit=s["Ltr_over_d"], tolerance=tol)
        windows.append(w)
        if w.interval:
            ax.axvspan(*w.interval, color=colour, alpha=0.15, label=f"±{100 * tol:g}%: F/F0 {w.interval[0]:.2f}-"
                                                                    f"{w.interval[1]:.2f}")
    ax.set_xscale("log")
    ax.set_ylim(-40, 40)
    ax.set_xlabel("$F/F_0$, $F_0 = U/(d/2)$ (6.21)")
    ax.set_ylabel("relative error in $T_{xx}$ [%]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6.5, loc="lower right")
    none = [w for w in windows if w.interval is None]
    note = "; ".join(f"±{100 * w.tolerance:g}%: no frame rate (best {100 * w.best_error:.1f}% at F/F0 = {w.best:.2f})"
                     for w in none)
    _save(fig, path, "Fig. 6.5 conditions: $u_x/U$ = 0.5, $T^{1/2}/U$ = 0.08, ν = 0.3; L_tr = d/4, d/p = 100 (ours)"
          + (f"\n{note}" if note else ""))
    return windows


# ------------------------------------------------------------------ Fig. 6.6
def figure_6_6(path, frames: int = 200, synthetic: bool = True, work=None, cases=None):
    """Fig. 6.6: the cell of Fig. 3.2 (U = 0.8 m/s, ν̄ = 0.3), 1000 frames/s, 41 pixels per
    diameter, L_tr = d/4: the solution (solid), the virtual camera on it (dashed: the thesis's
    "simulation results corrupted by errors predicted by the theory"), and a synthetic
    sequence of the same flow tracked end to end (symbols, with the theory on the truth of the
    sequence as a dotted line)."""
    from .camera import Camera, measure_solution
    from .studies import FIG66, flow, study_fig_6_6

    plt = _plt()
    prof = flow(FIG66)
    p = prof.diameter / 41.0
    m = measure_solution(prof, Camera(1000.0, p, 0.25, strip=prof.diameter / 2))
    c = m.columns
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 4.0), sharey=True)
    axes[0].plot(prof.u_over_U, prof.y_over_H, "k-", label="solution")
    axes[0].plot(c["u_x_measured_over_U"], c["y_over_H"], "k--", label="virtual camera (theory)")
    axes[1].plot(prof.sqrtT_over_U**2, prof.y_over_H, "k-", label="solution")
    axes[1].plot(c["T_xx_measured_over_U2"], c["y_over_H"], "k--", label="virtual camera (theory)")
    title = "Fig. 6.6 conditions: Fig. 3.2 cell, U = 0.8 m/s, ν̄ = 0.3, 1000 frames/s, d/p = 41, L_tr = d/4"
    case = cases
    if synthetic and case is None:
        with tempfile.TemporaryDirectory() as tmp:
            case = study_fig_6_6(work or tmp, frames=frames, quiet=False)["fig_6_6"]
    if case is not None:
        frames = case["settings"]["frames"]
        _synthetic_profiles(axes, case)
        a = case["agreement"]
        title += (f"\nsynthetic, {frames} frames: tracked vs theory rms z = {a['u_x']['rms_z']:.2f} (u_x), "
                  f"{a['T_xx']['rms_z']:.2f} (T_xx) over {a['T_xx']['strips']} strips; detected "
                  f"{100 * case['detection']['rate']:.1f}% of unoccluded spheres")
    for ax, label in zip(axes, ("$u_x/U$", "$T_{xx}/U^2$")):
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("$y/H$ (moving wall at 1)")
    _save(fig, path, title)
    return {"measurement": m, "synthetic": case}


def _synthetic_profiles(axes, case, marker="o", label="tracked synthetic", colour="tab:red"):
    s = case["strips"]
    y = _arr(s["y_over_H"])
    use = _arr(s["samples"]) >= 200
    for ax, key in zip(axes, ("u_x", "T_xx")):
        ax.errorbar(_arr(s[f"{key}_tracked"])[use], y[use], xerr=2 * _arr(s[f"{key}_se"])[use], fmt=marker,
                    color=colour, ms=4, capsize=2, label=f"{label} (±2 s.e.)")
        ax.plot(_arr(s[f"{key}_predicted"])[use], y[use], ":", color=colour, lw=1,
                label="theory on the sequence's truth")


# ------------------------------------------------------------------ Fig. 6.2
def figure_6_2(path, frames: int = 200, work=None, cases=None):
    """Fig. 6.2: tracking loss in the cell of Figs. 6.2-6.4 (walls at ±U/2, ν̄ = 0.45),
    U_tr/U = 1 and 0.2: the tracked ũ_x and T̃_xx (filled symbols) against the theory on the
    sequence's truth (dotted), and, as the thesis made its figure, the true instantaneous
    velocities of the spheres within a diameter of the window with those faster than U_tr
    ignored (open symbols) against (6.9), (6.11) (black lines)."""
    from .studies import study_fig_6_2

    plt = _plt()
    if cases is None:
        with tempfile.TemporaryDirectory() as tmp:
            cases = study_fig_6_2(work or tmp, frames=frames, quiet=False)["fig_6_2"]
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 4.4), sharey=True)
    notes = []
    for (name, case), (marker, colour, style) in zip(cases.items(), (("s", "tab:blue", "-"), ("o", "tab:red", "-."))):
        label = name.replace("_over_", "/")
        _synthetic_profiles(axes, case, marker, label, colour)
        t = case["truth"]
        a = case["agreement"]
        note = f"{label}: tracked rms z {a['u_x']['rms_z']:.2f} (u), {a['T_xx']['rms_z']:.2f} (T)"
        inst = case.get("instantaneous")
        if inst:  # the thesis's design: instantaneous velocities, the faster than U_tr ignored
            y = _arr(inst["y_over_H"])
            use = _arr(inst["n"]) >= 200
            for ax, key, unit in ((axes[0], "u_x", "over_U"), (axes[1], "T_xx", "over_U2")):
                ax.errorbar(_arr(inst[f"{key}_{unit}"])[use], y[use], xerr=2 * _arr(inst[f"{key}_se_{unit}"])[use],
                            fmt=marker, color=colour, mfc="none", ms=6, capsize=2,
                            label=f"{label}, |v| ≤ U_tr of the true velocities")
                ax.plot(_arr(inst["rectangle"][f"{key}_{unit}"])[use], y[use], style, color="k", lw=0.8,
                        label=f"{label}, (6.9)/(6.11)")
            b = inst["agreement"]
            note += f", true velocities vs (6.5) {b['u_x']['rms_z']:.2f}, {b['T_xx']['rms_z']:.2f}"
        notes.append(note)
    axes[0].plot(_arr(t["u_over_U"]), _arr(t["y_over_H"]), "k-", lw=0.8, label="true (the sequence)")
    axes[1].plot(_arr(t["T_over_U2"]), _arr(t["y_over_H"]), "k-", lw=0.8, label="true (the sequence)")
    for ax, label in zip(axes, ("$u_x/U$", "$T_{xx}/U^2$")):
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    axes[0].set_ylabel("$y/H$")
    _save(fig, path, "Fig. 6.2 conditions: walls at ±U/2, ν̄ = 0.45, F/F0 = 1.25, d/p = 34\n" + "\n".join(notes))
    return cases


# ------------------------------------------------------------------ Fig. 6.3
def figure_6_3(path, frames: int = 200, work=None, cases=None):
    """Fig. 6.3: the pixel error. (a) As the thesis: ΔT_xx/T_xx across the cell at d/p = 43,
    F/F₀ = 1.85 and 3.70, centres relocated to their pixel's centre (symbols) against (6.20)
    (lines); (b) tracked, F/F₀ = 1.85, d/p = 25, 34, 50 with whole-pixel centres (tracked
    minus true variance of the same links); (c) the measured ΔT over (pF)²/6 against d/p,
    whole-pixel and sub-pixel."""
    from .studies import study_fig_6_3

    plt = _plt()
    if cases is None:
        with tempfile.TemporaryDirectory() as tmp:
            cases = study_fig_6_3(work or tmp, frames=frames, quiet=False)["fig_6_3"]
    fig, axes = plt.subplots(1, 3, figsize=(12.0, 4.0))
    for (name, case), (marker, style) in zip(((n, c) for n, c in cases.items() if "links" not in c),
                                             (("o", "--"), ("s", "-"))):
        m = case["true_displacements"]
        y, n = _arr(m["y_over_H"]), _arr(m["n"])
        use = n >= 200
        F = case["settings"]["F_over_F0"]
        axes[0].errorbar(100 * _arr(m["pixel_error"])[use], y[use], xerr=200 * _arr(m["pixel_error_se"])[use],
                         fmt=marker, color="k", mfc="none", ms=5, capsize=2, label=f"F/F0 = {F:g}, relocated centres")
        axes[0].plot(100 * _arr(m["pixel_theory_over_T"])[use], y[use], style, color="k", lw=1,
                     label=f"F/F0 = {F:g}, (6.20)")
    axes[0].set_xlabel("ΔT_xx/T_xx from pixels [%]")
    axes[0].set_title("(a) as the thesis: d/p = 43, true centres to pixel centres", fontsize=7)
    tracked = {n: c for n, c in cases.items() if "links" in c}
    ratios = {"none": [], "fit": []}
    for (name, case), colour in zip(tracked.items(), np.repeat(["tab:blue", "tab:orange", "tab:red"], 2)):
        dp = case["settings"]["diameter_px"]
        refine = case["settings"]["refine"]
        b = case["links"]["by_strip"]
        y = _arr(case["strips"]["y_over_H"])
        n = np.array(b["n"])
        dT = _arr(b["T_tracked"]) - _arr(b["T_true"])
        T = _arr(case["strips"]["T_xx_true"])
        theory = case["links"]["pixel_theory_over_U2"]
        use = n >= 200
        ratios[refine].append((dp, float(np.sum(n[use] * dT[use]) / np.sum(n[use]) / theory)))
        if refine == "none":
            axes[1].plot(100 * dT[use] / T[use], y[use], "o", color=colour, ms=4, label=f"d/p = {dp:g}, tracked")
            axes[1].plot(100 * theory / T[use], y[use], "-", color=colour, lw=1)
    axes[1].set_xlabel("ΔT_xx/T_xx from pixels [%]  (lines: (6.20))")
    axes[1].set_title("(b) tracked, whole-pixel centres, F/F0 = 1.85", fontsize=7)
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    axes[1].set_xscale("log")
    axes[1].set_xticks([5, 10, 20, 50, 100, 200, 500])
    axes[1].xaxis.set_major_formatter(ScalarFormatter())
    axes[1].xaxis.set_minor_formatter(NullFormatter())
    for ax in axes[:2]:
        ax.set_ylabel("$y/H$")
    for refine, style, label in (("none", "o-", "whole-pixel centres (template match)"),
                                 ("fit", "s-", "sub-pixel circle fit")):
        r = np.array(ratios[refine])
        axes[2].plot(r[:, 0], r[:, 1], style, label=label)
    axes[2].axhline(1.0, color="k", lw=0.8, label="(6.20): centre relocated to its pixel's centre")
    axes[2].set_xlabel("pixels per diameter d/p")
    axes[2].set_ylabel("measured ΔT_xx / ((pF)²/6)")
    axes[2].set_title("(c) tracked against (6.20), F/F0 = 1.85", fontsize=7)
    axes[2].set_ylim(bottom=0)
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6)
    _save(fig, path, "Fig. 6.3 conditions: the cell of Fig. 6.2, no tracking loss (±2 s.e.)")
    return cases


# ------------------------------------------------------------------ Fig. 6.4
def figure_6_4(path, frames: int = 200, work=None, cases=None):
    """Fig. 6.4: T̃_xx/T_xx and T̃_yy/T_yy against α = f_coll Δt at y/H ≈ 0.5 and 0.8, as the thesis measures it
    (velocities from the true positions in two frames, p = 0, U_tr = ∞) for collisions as a
    Poisson process at (7.9) and as hard-sphere contacts, and as the tracker measures the
    hard-sphere sequences (less the links' measured pixel noise); against (6.30) and its
    Poisson form."""
    from .studies import study_fig_6_4

    plt = _plt()
    if cases is None:
        with tempfile.TemporaryDirectory() as tmp:
            cases = study_fig_6_4(work or tmp, frames=frames, quiet=False)["fig_6_4"]
    fig, ax = plt.subplots(figsize=(6.8, 4.8))
    # the thesis's symbols: squares and circles T̃_xx/T_xx, triangles T̃_yy/T_yy, at y/H = 0.5 and 0.8
    markers = {("true", 0.5): "s", ("true", 0.8): "o", ("true yy", 0.5): "^", ("true yy", 0.8): "v",
               ("tracked", 0.5): "s", ("tracked", 0.8): "o"}
    what = {"true": "T̃xx/Txx, true positions", "true yy": "T̃yy/Tyy, true positions", "tracked": "T̃xx/Txx, tracked"}
    for key, pts in collision_points(cases).items():
        pts = np.array(pts)
        mode, how, yt = key
        colour = "tab:blue" if mode == "poisson" else "tab:red"
        ax.errorbar(pts[:, 0], pts[:, 1], yerr=2 * pts[:, 2], fmt=markers[how, yt], color=colour,
                    mfc=colour if how == "tracked" else "none", ms=5, capsize=2,
                    label=f"{mode}, {what[how]}, y/H ≈ {yt:g}")
    a = np.linspace(0.0, 3.0, 200)
    ax.plot(a, E.collision_factor(a), "k-", label="(6.30): 1 - α/3")
    a = np.linspace(0.0, 3.8, 200)
    ax.plot(a, E.poisson_collision_factor(a), "k--", label="every collision counted: 2(α - 1 + e^-α)/α²")
    ax.axvline(1.0, color="0.6", ls=":", lw=0.8)
    ax.set_xlabel("α = f_coll/F (counted in the sequence)")
    ax.set_ylabel("$\\tilde T_{xx}/T_{xx}$, $\\tilde T_{yy}/T_{yy}$")
    ax.set_ylim(0.0, 1.7)  # the tracked point at F/F0 = 3 is 1.56: its pixel noise, subtracted, is 2.5 T_xx
    ax.grid(alpha=0.3)
    ax.legend(fontsize=5.5, ncol=2, loc="lower left")
    _save(fig, path, "Fig. 6.4 conditions: the cell of Fig. 6.2, d/p = 34, L_tr = 0.45 d, F/F0 = 0.3-3 (±2 s.e.)")
    return cases


def collision_points(cases: dict, y_targets=(0.5, 0.8)) -> dict:
    """{(mode, "true" | "true yy" | "tracked", y): [(α, T̃/T, s.e.)]} in the strip nearest each
    y: α counted in the sequence; "true": the variance of the x-velocities from true positions
    over that of the instantaneous ones (s.e. by batch means), "true yy" the same of the
    y-velocities; "tracked": the tracker's T̃_xx less the links' measured pixel noise, over the
    true T_xx."""
    out = {}
    for case in cases.values():
        mode = case["settings"]["collisions"]
        F = case["settings"]["frame_rate_per_s"]
        t, moved = case["truth"], case["true_displacements"]
        y = _arr(moved["y_over_H"])
        for yt in y_targets:
            k = int(np.nanargmin(np.abs(y - yt)))
            alpha = float(np.interp(y[k], t["y_over_H"], t["f_coll_per_s"])) / F
            out.setdefault((mode, "true", yt), []).append((alpha, moved["ratio"][k], moved["ratio_se"][k]))
            if "ratio_yy" in moved:
                out.setdefault((mode, "true yy", yt), []).append((alpha, moved["ratio_yy"][k], moved["ratio_yy_se"][k]))
            if "strips" in case:
                s = case["strips"]
                T_true = s["T_xx_true"][k]
                noise = case["links"]["pixel_theory_over_U2"] * case["links"]["effective_pixel_ratio"] ** 2
                out.setdefault((mode, "tracked", yt), []).append((alpha, (s["T_xx_tracked"][k] - noise) / T_true,
                                                                  s["T_xx_se"][k] / T_true))
    return out


FIGURES = {"6.2": ("fig_6_2", "figure_6_2"), "6.3": ("fig_6_3", "figure_6_3"), "6.4": ("fig_6_4", "figure_6_4"),
           "6.6": ("fig_6_6", "figure_6_6")}


def stored_cases(number: str, path) -> dict:
    """The stored results of the study behind Fig. ``number`` (6.2, 6.3, 6.4 or 6.6) in the
    results file ``path`` (as :func:`main` writes it; docs/measurement_validation.json holds
    those docs/measurement.md quotes), for drawing the figure without rerunning its study."""
    if number not in FIGURES:
        raise OptionError("--results", str(path), f"nothing for figure {number}: stored results draw only the "
                                                  f"study figures {', '.join(FIGURES)}")
    key = FIGURES[number][0]
    p = Path(path)
    try:
        results = json.loads(p.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise OptionError("--results", str(path), f"a JSON file of the Chapter 6 studies ({err})") from None
    if not isinstance(results, dict) or key not in results:
        raise OptionError("--results", str(path), f"the results of the study {key!r} (python -m "
                                                  "granulex.apps.measure.figures WORK writes them)")
    return results[key]


def draw_from_results(results: dict, out) -> list:
    """Draw the figures of the studies in ``results`` (as :func:`~.studies.main` collects
    them) into ``out``, and Fig. 6.5; returns the paths."""
    out = Path(out)
    paths = [out / "figure_6_5.png"]
    figure_6_5(paths[0])
    for number, (key, func) in FIGURES.items():
        if key in results:
            path = out / f"figure_{number.replace('.', '_')}.png"
            globals()[func](path, cases=results[key])
            paths.append(path)
    return paths


def main(argv=None) -> int:
    """``python -m granulex.apps.measure.figures WORK [--json FILE] [--figures DIR] [6.2 6.3 6.4 6.6]``:
    run the studies (their sequences under WORK), collect them in FILE (default
    WORK/validation.json; studies not run are kept from it) and draw Figs. 6.2-6.6 from it into
    DIR (default WORK). docs/measurement.md quotes docs/measurement_validation.json."""
    import argparse

    ap = argparse.ArgumentParser(prog="python -m granulex.apps.measure.figures", description=main.__doc__)
    ap.add_argument("work")
    ap.add_argument("--json")
    ap.add_argument("--figures")
    ap.add_argument("studies", nargs="*", default=["6.2", "6.3", "6.4", "6.6"])
    args = ap.parse_intermixed_args(argv)
    work = Path(args.work)
    path = Path(args.json) if args.json else work / "validation.json"
    figures = Path(args.figures) if args.figures else work
    for folder in (path.parent, figures):
        folder.mkdir(parents=True, exist_ok=True)
    results = json.loads(path.read_text()) if path.is_file() else {}
    from .studies import STUDIES

    for key in args.studies:
        print(f"study {key} …", file=sys.stderr, flush=True)
        results.update(STUDIES[key](work, quiet=False))
        path.write_text(json.dumps(results, indent=1))
    for name in draw_from_results(results, figures):
        print(f"wrote {name}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Work–precision benchmark: what a digit of accuracy costs, for each method, in one run.

``granulex bench [--quick] [--out DIR]`` solves a fixed
set of scenes with the default solver and the baselines of Appendix C over a range of
resolutions or tolerances, measures the true error against a reference (Richardson
extrapolation of the finest default solutions, checked against a tight ``solve_bvp`` in
1-D), the wall time (median of repeats) and the peak memory, and writes

* ``work_precision.json`` — rows {scene, method, n, error, time_s, peak_mb, converged};
* ``work_precision.md`` — the table, the speed ratios of the default solver to each
  baseline at matched error, and the observed orders of convergence;
* ``work_precision.png`` (error vs time, log–log, one line per method) and ``order.png``;
* the targets of the performance issue, each marked reached or not with its measured
  number (``targets.md``, ``targets.png``; the full run also measures the start-up costs in
  fresh processes, as ``granulex bench --startup``).

The default solver runs twice: plain (``newton``: the second-order scheme) and with its
Richardson-extrapolated output (``newton_extrapolated``, ``solve(extrapolate=True)``); "the
default solver" at an error is the faster of the two that meets it.

Timings are measurements, reported as ratios from one run on one machine (with the load
average it ran at); no test asserts them.
"""

from __future__ import annotations

import json
import os
import time
import tracemalloc
from pathlib import Path

import numpy as np

from ..io.api import solve
from ..io.convert import problem_from_scene
from ..io.scene import load_scene
from ..models.fv_ops import cubic_interpolation
from .progress import note, steps

FIELDS = ("u", "w", "nu")
ONE_D = ("rectilinear_fig3_2", "symmetric_couette", "couette_fig3_5")
# models without a baseline of Appendix C: the default solver alone (a binary mixture, §3.2;
# a gas-grain flow, Chapter 4; the developing flows of Chapter 5 along a straight section, an
# axisymmetric cell with distributors and a gas–particle cell, whose error is measured along
# the track), each with its scene's model
OTHER_MODELS_1D = ("binary_fig3_8", "gas_fig4_5", "development_fig5_2", "development_fig5_7", "development_fig5_11")
TWO_D = ("cross_section_fig3_2",)
TARGETS_1D = (1e-4, 1e-6, 1e-8)
TARGETS_2D = (1e-3, 1e-4)
DEFAULT_METHODS = ("newton", "newton_extrapolated")  # the default solver, plain and extrapolated
REFERENCE_TOLERANCE = 5e-12  # Newton's residual for the references (the round-off floor at n = 8192 is ~3e-12)


# ------------------------------------------------------------------ runners
def _timed(fn, repeats: int):
    """Median wall time over ``repeats`` calls, the last result, and the peak memory (MB) of
    one extra traced call."""
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return float(np.median(times)), result, float(peak)


def _newton_1d(problem, n, model=None, extrapolate=False, tol=None):
    sol = solve(problem, n=n, model=model, extrapolate=extrapolate, tol=tol)
    return sol.y_over_H, {"u": sol.u_over_U, "w": sol.sqrtT_over_U, "nu": sol.nu}, True


def _extrapolated_1d(model=None):
    return lambda problem, n: _newton_1d(problem, n, model, extrapolate=True)


def _picard(problem, n):
    from ..baselines.picard import solve_picard

    res = solve_picard(problem, n=n, tol=1e-10)
    return res.x_over_H, res.fields(), bool(res.converged)


def _bvp(jac):
    def run(problem, tol):
        from ..baselines.bvp import solve_bvp_baseline

        res = solve_bvp_baseline(problem, tol=tol, jac=jac)
        return res.x_over_H, res.fields(), bool(res.converged)

    return run


def _newton_2d(problem, grid, extrapolate=False, tol=None):
    sol = solve(problem, grid=grid, model="cross_section", extrapolate=extrapolate, tol=tol)
    f = sol.fields_2d
    grid = (sol.y_over_H, f["z_over_W"])
    return grid, {"u": f["u_over_U_2d"], "w": f["sqrtT_over_U_2d"], "nu": f["nu_2d"]}, True


def _adi(problem, grid):
    from ..baselines.adi import solve_adi

    res = solve_adi(problem, *grid)
    grid_axes = (res.y / problem.H, res.z / problem.W)
    return grid_axes, {"u": res.u, "w": res.w, "nu": res.nu}, bool(res.converged)


# ------------------------------------------------------------------ references and errors
def reference_1d(problem, n: int, model=None):
    """The extrapolated default solution on n (with n/2 and n/4), Newton converged to near
    round-off (REFERENCE_TOLERANCE): ((x, fields, its nodes on kinks), its own error
    estimate). Its error is ~1e-12 (on a grid with a node on each kink it crosses)."""
    sol = solve(problem, n=n, model=model, extrapolate=True, tol=REFERENCE_TOLERANCE)
    x = sol.y_over_H
    on_kinks = [int(np.argmin(np.abs(x - k))) for k in sol.provenance.get("nodes_at_kinks_x_over_H", [])]
    return (x, {"u": sol.u_over_U, "w": sol.sqrtT_over_U, "nu": sol.nu}, on_kinks), sol.error


def reference_2d(problem, grid: tuple):
    sol = solve(problem, grid=grid, model="cross_section", extrapolate=True)
    f = sol.fields_2d
    return ((sol.y_over_H, f["z_over_W"]), {"u": f["u_over_U_2d"], "w": f["sqrtT_over_U_2d"], "nu": f["nu_2d"]}), \
        sol.error


def error_1d(x, fields, ref) -> float:
    """Max-norm error of ``fields`` at the nodes x against the reference, interpolated there by
    cubics that stop at its nodes on kinks (exact where the nodes coincide; linear interpolation
    of an n = 8192 reference would err by ~1e-9 between its nodes)."""
    xr, fr, on_kinks = ref
    return float(max(np.max(np.abs(np.asarray(fields[k]) - cubic_interpolation(x, xr, fr[k], on_kinks))) for k in FIELDS))


def error_2d(grid, fields, ref) -> float:
    from scipy.interpolate import RegularGridInterpolator

    (yr, zr), fr = ref
    y, z = grid
    pts = np.stack(np.meshgrid(y, z, indexing="ij"), axis=-1)
    return float(max(np.max(np.abs(fields[k] - RegularGridInterpolator((yr, zr), fr[k], method="cubic")(pts)))
                     for k in FIELDS))


# ------------------------------------------------------------------ the sweep
def plan(quick: bool) -> dict:
    if quick:
        return {"repeats": 1, "newton": (16, 32, 64, 128), "picard": (16, 32, 64), "bvp": (1e-3, 1e-4, 1e-5),
                "reference": 1024, "scenes_1d": ONE_D[:1] + ONE_D[1:2], "rtol": (1e-3, 1e-4, 1e-5),
                "newton_2d": ((8, 20), (16, 40)), "square_2d": (), "adi": ((8, 20),), "reference_2d": (32, 80),
                "other_models": OTHER_MODELS_1D, "startup": False}
    return {"repeats": 3, "newton": (16, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024),
            "picard": (16, 32, 64, 128, 256, 512, 1024), "bvp": (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8),
            "reference": 8192, "scenes_1d": ONE_D, "rtol": (1e-3, 1e-4, 1e-5, 1e-6, 1e-7),
            "newton_2d": ((8, 20), (16, 40), (32, 80), (64, 160)), "square_2d": ((64, 64),),
            "adi": ((8, 20), (16, 40), (32, 80)), "reference_2d": (128, 320), "other_models": OTHER_MODELS_1D,
            "startup": True}


def run(quick: bool = False, log=print) -> dict:
    p = plan(quick)
    rows, checks, accuracy_knob = [], {}, []
    load_at_start = os.getloadavg()[0]
    for name in p["scenes_1d"]:
        problem = problem_from_scene(load_scene(name))
        note(f"{name}: the reference, Richardson-extrapolated from {p['reference']} intervals ...")
        ref, ref_estimate = reference_1d(problem, p["reference"])
        methods = [("newton", _newton_1d, p["newton"]), ("newton_extrapolated", _extrapolated_1d(), p["newton"]),
                   ("picard", _picard, p["picard"]),
                   ("solve_bvp", _bvp("complex-step"), p["bvp"]), ("solve_bvp_fd_jacobian", _bvp(None), p["bvp"][:3])]
        for method, fn, params in methods:
            for param in params:
                row = _measure(name, method, fn, problem, param, p["repeats"], lambda out: error_1d(out[0], out[1], ref))
                rows.append(row)
                log(_format_row(row))
        # the reference against a tight solve_bvp, independent of the default solver
        note(f"{name}: the reference against solve_bvp at tol = 1e-9 ...")
        x, f, ok = _bvp("complex-step")(problem, 1e-9)
        checks[name] = {"reference_vs_tight_solve_bvp": error_1d(x, f, ref) if ok else None,
                        "reference_estimate": ref_estimate}
        if name == ONE_D[0]:
            accuracy_knob = [_rtol_row(problem, rtol, ref, extrapolate)
                             for extrapolate in (False, True) for rtol in steps(p["rtol"], f"{name}: solve(rtol)")]
    for name in p["other_models"]:
        scene = load_scene(name)
        problem, model = problem_from_scene(scene), scene.solver.model
        note(f"{name}: the reference, Richardson-extrapolated from {p['reference']} intervals ...")
        ref, ref_estimate = reference_1d(problem, p["reference"], model)
        checks[name] = {"reference_estimate": ref_estimate}
        for method, fn in (("newton", lambda pb, n: _newton_1d(pb, n, model)),
                           ("newton_extrapolated", _extrapolated_1d(model))):
            for n in p["newton"]:
                row = _measure(name, method, fn, problem, n, p["repeats"], lambda out: error_1d(out[0], out[1], ref))
                rows.append(row)
                log(_format_row(row))
    for name in TWO_D:
        problem = problem_from_scene(load_scene(name))
        note(f"{name}: the reference, Richardson-extrapolated from a {p['reference_2d']} grid ...")
        ref, ref_estimate = reference_2d(problem, p["reference_2d"])
        checks[name] = {"reference_estimate": ref_estimate}
        runs = ([("newton", _newton_2d, g) for g in p["newton_2d"]]
                + [("newton_extrapolated", lambda pb, g: _newton_2d(pb, g, extrapolate=True), g)
                   for g in p["newton_2d"] if all(k % 4 == 0 for k in g)]
                + [("newton_square_grid", _newton_2d, g) for g in p["square_2d"]]
                + [("adi", _adi, g) for g in p["adi"]])
        for method, fn, grid in runs:
            row = _measure(name, method, fn, problem, grid, 1 if method == "adi" else p["repeats"],
                           lambda out: error_2d(out[0], out[1], ref))
            rows.append(row)
            log(_format_row(row))
    out = {"rows": rows, "checks": checks, "quick": quick, "accuracy_knob": accuracy_knob,
           "load_average": [load_at_start, None]}
    if p["startup"]:
        from .startup import measure

        note("start-up costs, in fresh processes ...")
        out["startup"] = measure(5, log=lambda *a, **k: None)
    out["load_average"][1] = os.getloadavg()[0]
    return out


def _rtol_row(problem, rtol, ref, extrapolate=False) -> dict:
    """solve(rtol=...): requested vs estimated vs true error, grid chosen, and time."""
    t0 = time.perf_counter()
    sol = solve(problem, n=16, rtol=rtol, extrapolate=extrapolate)
    t = time.perf_counter() - t0
    true = error_1d(sol.y_over_H, {"u": sol.u_over_U, "w": sol.sqrtT_over_U, "nu": sol.nu}, ref)
    return {"rtol": rtol, "extrapolate": extrapolate, "estimated_error": sol.error, "true_error": true, "n": sol.n,
            "time_s": t}


def _measure(scene, method, fn, problem, param, repeats, error_of):
    try:
        t, out, peak = _timed(lambda: fn(problem, param), repeats)
        converged = bool(out[2])
        err = error_of(out) if converged else None
    except Exception as exc:  # a failed case is a row, never a lost sweep
        return {"scene": scene, "method": method, "n": param, "error": None, "time_s": None, "peak_mb": None,
                "converged": False, "message": f"{type(exc).__name__}: {exc}"}
    return {"scene": scene, "method": method, "n": param, "error": err, "time_s": t, "peak_mb": peak,
            "converged": converged}


def _format_row(r) -> str:
    err = "—" if r["error"] is None else f"{r['error']:.2e}"
    t = "—" if r["time_s"] is None else f"{r['time_s'] * 1e3:9.1f} ms"
    return f"{r['scene']:22s} {r['method']:22s} {r['n']!s:>8s}  error {err:>9s}  {t}  converged={r['converged']}"


# ------------------------------------------------------------------ analysis
def time_at_error(rows, target: float):
    """Wall time of the fastest converged run whose error is at most ``target`` (None when
    no run reaches it). No interpolation: timings of neighbouring runs are too noisy for it."""
    times = [r["time_s"] for r in rows if r["converged"] and r["error"] is not None and r["error"] <= target]
    return min(times) if times else None


def observed_order(rows) -> float | None:
    pts = [(np.prod(r["n"]) ** (1.0 / np.size(r["n"])), r["error"]) for r in rows if r["converged"] and r["error"]]
    if len(pts) < 3:
        return None
    n, e = np.log(np.array(pts, dtype=float)).T
    return float(-np.polyfit(n, e, 1)[0])


def analyse(result: dict) -> dict:
    """Speed ratios of the default solver (the faster of plain and extrapolated Newton that
    meets an error) to each baseline at matched errors, the default solver alone at each
    error, and the observed orders of convergence."""
    rows = result["rows"]
    scenes = sorted({r["scene"] for r in rows})
    out = {"ratios": [], "orders": []}
    for scene in scenes:
        by_method = {}
        for r in rows:
            if r["scene"] == scene:
                by_method.setdefault(r["method"], []).append(r)
        targets = TARGETS_2D if scene in TWO_D else TARGETS_1D
        base = [r for m in DEFAULT_METHODS for r in by_method.get(m, [])]
        for method, mrows in by_method.items():
            if method in ("newton", "newton_extrapolated", "picard"):
                out["orders"].append({"scene": scene, "method": method, "order": observed_order(mrows)})
            if method.startswith("newton"):
                continue  # the default solver and its variants (e.g. the square 2-D grid), not baselines
            for target in targets:
                tb, tn = time_at_error(mrows, target), time_at_error(base, target)
                out["ratios"].append({"scene": scene, "baseline": method, "error": target, "newton_time_s": tn,
                                      "baseline_time_s": tb, "ratio": tb / tn if tb and tn else None})
        for target in targets:
            out["ratios"].append({"scene": scene, "baseline": "-", "error": target,
                                  "newton_time_s": time_at_error(base, target), "ratio": None,
                                  "newton_time_s_plain": time_at_error(by_method.get("newton", []), target),
                                  "newton_extrapolated_time_s": time_at_error(by_method.get("newton_extrapolated", []),
                                                                              target)})
    return out


def _ratio(analysis, scene, baseline, error):
    for r in analysis["ratios"]:
        if r["scene"] == scene and r["baseline"] == baseline and r["error"] == error:
            return r
    return None


def _best_matched(analysis, scene, baseline, error):
    """The ratio at ``error``; where the baseline does not reach it, at the finest error both reach."""
    r = _ratio(analysis, scene, baseline, error)
    if r is not None and r["ratio"] is not None:
        return r["ratio"], error
    for e in sorted({x["error"] for x in analysis["ratios"] if x["scene"] == scene and x["error"] > error}):
        r = _ratio(analysis, scene, baseline, e)
        if r is not None and r["ratio"] is not None:
            return r["ratio"], e
    return None, None


def targets(result: dict, analysis: dict) -> list[dict]:
    """Every target of the performance issue with its measured number: {target, measured,
    reached (True, False or None when not measured), score (≥ 1 where reached, for the picture)}."""
    out = []

    def add(target, measured, value, limit, at_most=True, unit=""):
        if value is None:
            out.append({"target": target, "measured": measured or "not reached", "reached": False, "score": None})
            return
        reached = value <= limit if at_most else value >= limit
        out.append({"target": target, "measured": measured or f"{value:.3g}{unit}", "reached": bool(reached),
                    "score": (limit / value if at_most else value / limit) if value else None})

    scenes = {r["scene"] for r in result["rows"]}
    for scene in ONE_D:
        if scene not in scenes:
            continue
        t6 = _ratio(analysis, scene, "-", 1e-6)["newton_time_s"]
        add(f"{scene}: error 1e-6 in ≤ 5 ms", f"{t6 * 1e3:.1f} ms" if t6 else None, t6, 5e-3)
        ratio, at = _best_matched(analysis, scene, "solve_bvp", 1e-6)
        add(f"{scene}: ≥ 10× faster than solve_bvp at 1e-6",
            f"{ratio:.1f}× (at {at:.0e})" if ratio else None, ratio if at == 1e-6 else None, 10.0, at_most=False)
        ratio, at = _best_matched(analysis, scene, "picard", 1e-6)
        add(f"{scene}: ≥ 30× faster than Picard at matched error",
            f"{ratio:.1f}× (at {at:.0e}{', Picard does not reach 1e-6' if at != 1e-6 else ''})" if ratio else None,
            ratio, 30.0, at_most=False)
        t8 = _ratio(analysis, scene, "-", 1e-8)["newton_time_s"]
        add(f"{scene}: error 1e-8 in ≤ 20 ms", f"{t8 * 1e3:.1f} ms" if t8 else None, t8, 20e-3)
    for scene in OTHER_MODELS_1D:
        if scene in scenes:
            t6 = _ratio(analysis, scene, "-", 1e-6)["newton_time_s"]
            add(f"{scene}: error 1e-6 in ≤ 50 ms", f"{t6 * 1e3:.1f} ms" if t6 else None, t6, 50e-3)
    for scene in TWO_D:
        if scene in scenes:
            t4 = _ratio(analysis, scene, "-", 1e-4)["newton_time_s"]
            add(f"{scene}: error 1e-4 in ≤ 0.5 s", f"{t4:.2f} s" if t4 else None, t4, 0.5)
            r = _ratio(analysis, scene, "adi", 1e-3)
            add(f"{scene}: ≥ 100× faster than ADI at 1e-3", f"{r['ratio']:.0f}×" if r and r["ratio"] else None,
                r["ratio"] if r else None, 100.0, at_most=False)
    if result.get("startup"):
        st, cpu = result["startup"]["median_s"], result["startup"].get("cpu_median_s", {})
        for name, limit, label in (("import granulex", 0.3, "import granulex ≤ 0.3 s"),
                                   ("granulex run (CLI, end to end)", 0.8, "granulex run symmetric_couette ≤ 0.8 s"),
                                   ("import granulex + first solve", 1.0, "first solve in a fresh process ≤ 1 s")):
            add(label, f"{st[name]:.2f} s" + (f" (CPU {cpu[name]:.2f} s)" if name in cpu else ""), st[name], limit)
    peaks = [r["peak_mb"] for r in result["rows"] if r["method"] in DEFAULT_METHODS and r["scene"] not in TWO_D
             and r["converged"] and isinstance(r["n"], int) and r["n"] <= 1024 and r["peak_mb"] is not None]
    if peaks:
        add("peak memory of any 1-D solve at n ≤ 1024 ≤ 50 MB", f"{max(peaks):.1f} MB", max(peaks), 50.0)
    return out


def targets_markdown(rows: list[dict], result: dict) -> str:
    load = result.get("load_average") or [None, None]
    lines = ["| target | measured | reached |", "| --- | --- | --- |"]
    lines += [f"| {t['target']} | {t['measured']} | {'yes' if t['reached'] else 'no'} |" for t in rows]
    if load[0] is not None:
        lines += ["", f"Load average (1 min) at the start and end of the run: {load[0]:.2f}, "
                      f"{load[1]:.2f} (2 cores)."]
    return "\n".join(lines) + "\n"


def _fmt(x, spec, unit=""):
    return "not reached" if x is None else format(x, spec) + unit


def report_markdown(result: dict, analysis: dict) -> str:
    lines = ["# Work–precision benchmark", "",
             f"{'Quick' if result['quick'] else 'Full'} run; error = max over u/U, √T/U, ν of the max-norm error "
             "against the reference (the extrapolated default solution on the finest grid, Newton to near "
             "round-off). The default solver (Newton) at an error is the faster of `newton` (the second-order "
             "scheme) and `newton_extrapolated` (its Richardson-extrapolated output) that meets it.", "",
             "## Targets of the performance issue", "", targets_markdown(targets(result, analysis), result),
             "## Speed ratio of the default solver (Newton) to each baseline at matched error", "",
             "| scene | baseline | error | Newton time | baseline time | ratio |", "|---|---|---|---|---|---|"]
    for r in analysis["ratios"]:
        if r["baseline"] == "-":
            continue
        lines.append(f"| {r['scene']} | {r['baseline']} | {r['error']:.0e} | {_fmt(r['newton_time_s'], '.4f', ' s')} | "
                     f"{_fmt(r['baseline_time_s'], '.4f', ' s')} | {_fmt(r['ratio'], '.1f', '×')} |")
    lines += ["", "Default solver alone:", "", "| scene | error | plain | extrapolated | best |",
              "|---|---|---|---|---|"]
    for r in analysis["ratios"]:
        if r["baseline"] == "-":
            plain, ext = r.get("newton_time_s_plain", r.get("newton_time_s")), r.get("newton_extrapolated_time_s")
            lines.append(f"| {r['scene']} | {r['error']:.0e} | {_fmt(plain, '.4f', ' s')} | {_fmt(ext, '.4f', ' s')} | "
                         f"{_fmt(r['newton_time_s'], '.4f', ' s')} |")
    lines += ["", "## Observed order of convergence (least-squares slope of log error vs log n)", "",
              "| scene | method | order |", "|---|---|---|"]
    for r in analysis["orders"]:
        lines.append(f"| {r['scene']} | {r['method']} | {_fmt(r['order'], '.2f')} |")
    lines += ["", f"## Accuracy knob: solve(scene, rtol=...) on {ONE_D[0]}", "",
              "| requested rtol | extrapolated | estimated error | true error | grid n | time (s) |",
              "|---|---|---|---|---|---|"]
    for r in result["accuracy_knob"]:
        lines.append(f"| {r['rtol']:.0e} | {'yes' if r.get('extrapolate') else 'no'} | {r['estimated_error']:.2e} | "
                     f"{r['true_error']:.2e} | {r['n']} | {r['time_s']:.4f} |")
    if result.get("startup"):
        from .startup import report_markdown as startup_markdown

        lines += ["", "## Start-up (fresh processes)", "", startup_markdown(result["startup"])]
    if result.get("checks"):
        lines += ["", "## Reference check", ""]
        for scene, c in result["checks"].items():
            bvp = (f"; against solve_bvp (tol 1e-9): {_fmt(c['reference_vs_tight_solve_bvp'], '.2e')}"
                   if "reference_vs_tight_solve_bvp" in c else "")
            own = _fmt(c.get("reference_estimate"), ".2e")
            lines.append(f"- {scene}: the reference's own error estimate {own}{bvp}")
    lines += ["", "## All runs", "", "| scene | method | n or tol | error | time (s) | peak MB | converged |",
              "|---|---|---|---|---|---|---|"]
    for r in result["rows"]:
        lines.append(f"| {r['scene']} | {r['method']} | {r['n']} | {_fmt(r['error'], '.2e')} | "
                     f"{_fmt(r['time_s'], '.4f')} | {_fmt(r['peak_mb'], '.1f')} | {r['converged']} |")
    return "\n".join(lines) + "\n"


def _decorate(ax, xlabel: str, title: str):
    ax.set_xlabel(xlabel)
    ax.set_ylabel("max error")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)


def _save(fig, path):
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def figures(result: dict, out: Path):
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in result["rows"] if r["converged"] and r["error"]]
    scenes = sorted({r["scene"] for r in rows})
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 3.8), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        for method in sorted({r["method"] for r in rows if r["scene"] == scene}):
            # one line per method, in the order of its resolution (or tolerance) parameter
            mrows = [r for r in rows if r["scene"] == scene and r["method"] == method]
            mrows.sort(key=lambda r: (-r["n"] if isinstance(r["n"], float) else np.prod(r["n"])))
            ax.loglog([r["time_s"] for r in mrows], [r["error"] for r in mrows], "o-", label=method)
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        _decorate(ax, "wall time [s]", scene)
    _save(fig, out / "work_precision.png")
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 3.8), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        for method in ("newton", "newton_extrapolated", "picard"):
            pts = sorted((np.prod(r["n"]) ** (1.0 / np.size(r["n"])), r["error"]) for r in rows
                         if r["scene"] == scene and r["method"] == method)
            if pts:
                ax.loglog(*zip(*pts), "o-", label=method)
        ns = np.array([8.0, 1024.0])
        ax.loglog(ns, 0.5 * (ns / 8.0) ** -2, "k:", label="slope −2")
        ax.loglog(ns, 0.05 * (ns / 8.0) ** -4, "k--", lw=0.7, label="slope −4")
        _decorate(ax, "grid intervals n", scene)
    _save(fig, out / "order.png")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.4, 3.6))
    for extrapolate, style in ((False, "-"), (True, "--")):
        knob = [r for r in result["accuracy_knob"] if bool(r.get("extrapolate")) == extrapolate]
        if not knob:
            continue
        req = [r["rtol"] for r in knob]
        tag = " (extrapolated)" if extrapolate else ""
        a1.loglog(req, [r["estimated_error"] for r in knob], "o" + style, label="estimated" + tag)
        a1.loglog(req, [r["true_error"] for r in knob], "s" + style, label="true" + tag)
        a2.loglog(req, [r["time_s"] for r in knob], "o" + style, label="extrapolated" if extrapolate else "plain")
    req = sorted({r["rtol"] for r in result["accuracy_knob"]})
    a1.loglog(req, req, "k:", label="requested")
    a1.set_xlabel("requested rtol")
    a1.set_ylabel("achieved error")
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3, which="both")
    a2.legend(fontsize=7)
    a2.set_xlabel("requested rtol")
    a2.set_ylabel("wall time [s]")
    a2.grid(alpha=0.3, which="both")
    fig.suptitle(f"solve(scene, rtol=...) on {ONE_D[0]}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "accuracy_knob.png", dpi=120)
    plt.close(fig)
    target_rows = targets(result, analyse(result))
    if target_rows:
        fig, ax = plt.subplots(figsize=(11.0, 0.32 * len(target_rows) + 1.2))
        scores = [t["score"] for t in target_rows if t["score"]] or [1.0]
        ax.set_xlim(5e-3, 60.0 * max(max(scores), 1.0))
        ys = np.arange(len(target_rows))[::-1]
        for y, t in zip(ys, target_rows):
            score = t["score"] if t["score"] else 1e-2
            ax.barh(y, score, color="tab:green" if t["reached"] else "tab:red", left=0)
            ax.text(max(score, 1e-2) * 1.1, y, t["measured"], va="center", fontsize=7)
        ax.axvline(1.0, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.set_yticks(ys, [t["target"] for t in target_rows], fontsize=7)
        ax.set_xlabel("measured / target (≥ 1: reached)")
        ax.set_title("targets of the performance issue, one run", fontsize=9)
        _save(fig, out / "targets.png")


def bench(quick: bool, out_dir) -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    result = run(quick)
    analysis = analyse(result)
    (out / "work_precision.json").write_text(json.dumps(result["rows"], indent=1))
    (out / "work_precision.md").write_text(report_markdown(result, analysis))
    target_rows = targets(result, analysis)
    (out / "targets.md").write_text(targets_markdown(target_rows, result))
    (out / "work_precision_analysis.json").write_text(json.dumps(
        {**analysis, "checks": result["checks"], "accuracy_knob": result["accuracy_knob"], "targets": target_rows,
         "startup": result.get("startup"), "load_average": result.get("load_average")}, indent=1))
    figures(result, out)
    print(targets_markdown(target_rows, result))
    print(f"wrote {out / 'work_precision.json'}, {out / 'work_precision.md'}, {out / 'targets.md'}, "
          f"{out / 'work_precision.png'}, {out / 'order.png'}, {out / 'targets.png'}")
    return 0


"""Work–precision benchmark: what a digit of accuracy costs, for each method, in one run.

``granulex bench [--quick] [--out DIR]`` solves a fixed
set of scenes with the default solver and the baselines of Appendix C over a range of
resolutions or tolerances, measures the true error against a reference (Richardson
extrapolation of the finest default solutions, checked against a tight ``solve_bvp`` in
1-D), the wall time (median of repeats) and the peak memory, and writes

* ``work_precision.json`` — rows {scene, method, n, error, time_s, peak_mb, converged};
* ``work_precision.md`` — the table, the speed ratios of the default solver to each
  baseline at matched error, and the observed orders of convergence;
* ``work_precision.png`` (error vs time, log–log, one line per method) and ``order.png``.

Timings are measurements, reported as ratios from one run on one machine; no test
asserts them.
"""

from __future__ import annotations

import json
import time
import tracemalloc
from pathlib import Path

import numpy as np

from ..io.api import solve
from ..io.convert import problem_from_scene
from ..io.scene import load_scene
from .progress import note, steps

FIELDS = ("u", "w", "nu")
ONE_D = ("rectilinear_fig3_2", "symmetric_couette", "couette_fig3_5")
# models without a baseline of Appendix C: the default solver alone (a binary mixture, §3.2;
# a gas-grain flow, Chapter 4; the developing flows of Chapter 5 along a straight section, an
# axisymmetric cell with distributors and a gas–particle cell, whose error is measured along
# the track), each with its scene's model
OTHER_MODELS_1D = ("binary_fig3_8", "gas_fig4_5", "development_fig5_2", "development_fig5_7", "development_fig5_11")
TWO_D = ("cross_section_fig3_2",)
TARGETS_1D = (1e-4, 1e-6)
TARGETS_2D = (1e-3, 1e-4)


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


def _newton_1d(problem, n, model=None):
    sol = solve(problem, n=n, model=model)
    return sol.y_over_H, {"u": sol.u_over_U, "w": sol.sqrtT_over_U, "nu": sol.nu}, True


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


def _newton_2d(problem, grid):
    sol = solve(problem, grid=grid, model="cross_section")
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
    """Richardson extrapolation (4 f_h − f_2h)/3 of default solutions on n and n/2."""
    x, fine, _ = _newton_1d(problem, n, model)
    _, coarse, _ = _newton_1d(problem, n // 2, model)
    return x[::2], {k: (4 * fine[k][::2] - coarse[k]) / 3 for k in FIELDS}


def reference_2d(problem, grid: tuple):
    (y, z), fine, _ = _newton_2d(problem, grid)
    _, coarse, _ = _newton_2d(problem, tuple(g // 2 for g in grid))
    return (y[::2], z[::2]), {k: (4 * fine[k][::2, ::2] - coarse[k]) / 3 for k in FIELDS}


def error_1d(x, fields, ref) -> float:
    xr, fr = ref
    return float(max(np.max(np.abs(np.asarray(fields[k]) - np.interp(x, xr, fr[k]))) for k in FIELDS))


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
                "reference": 1024, "scenes_1d": ONE_D[:1] + ONE_D[1:2], "rtol": (1e-3, 1e-4, 1e-5), "newton_2d": ((8, 20), (16, 40)), "square_2d": (), "adi": ((8, 20),),
                "reference_2d": (32, 80), "other_models": OTHER_MODELS_1D}
    return {"repeats": 3, "newton": (16, 32, 64, 128, 256, 512, 1024), "picard": (16, 32, 64, 128, 256, 512, 1024),
            "bvp": (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8), "reference": 4096, "scenes_1d": ONE_D, "rtol": (1e-3, 1e-4, 1e-5, 1e-6, 1e-7),
            "newton_2d": ((8, 20), (16, 40), (32, 80), (64, 160)), "square_2d": ((64, 64),),
            "adi": ((8, 20), (16, 40), (32, 80)),
            "reference_2d": (128, 320), "other_models": OTHER_MODELS_1D}


def run(quick: bool = False, log=print) -> dict:
    p = plan(quick)
    rows, checks, accuracy_knob = [], {}, []
    for name in p["scenes_1d"]:
        problem = problem_from_scene(load_scene(name))
        note(f"{name}: the reference, Richardson-extrapolated from {p['reference']} intervals ...")
        ref = reference_1d(problem, p["reference"])
        methods = [("newton", _newton_1d, p["newton"]), ("picard", _picard, p["picard"]),
                   ("solve_bvp", _bvp("complex-step"), p["bvp"]), ("solve_bvp_fd_jacobian", _bvp(None), p["bvp"][:3])]
        for method, fn, params in methods:
            for param in params:
                row = _measure(name, method, fn, problem, param, p["repeats"], lambda out: error_1d(out[0], out[1], ref))
                rows.append(row)
                log(_format_row(row))
        # the reference against a tight solve_bvp, independent of the default solver
        note(f"{name}: the reference against solve_bvp at tol = 1e-9 ...")
        x, f, ok = _bvp("complex-step")(problem, 1e-9)
        checks[name] = {"reference_vs_tight_solve_bvp": error_1d(x, f, ref) if ok else None}
        if name == ONE_D[0]:
            accuracy_knob = [_rtol_row(problem, rtol, ref) for rtol in steps(p["rtol"], f"{name}: solve(rtol)")]
    for name in p["other_models"]:
        scene = load_scene(name)
        problem, model = problem_from_scene(scene), scene.solver.model
        note(f"{name}: the reference, Richardson-extrapolated from {p['reference']} intervals ...")
        ref = reference_1d(problem, p["reference"], model)
        for n in p["newton"]:
            row = _measure(name, "newton", lambda pb, n: _newton_1d(pb, n, model), problem, n, p["repeats"],
                           lambda out: error_1d(out[0], out[1], ref))
            rows.append(row)
            log(_format_row(row))
    for name in TWO_D:
        problem = problem_from_scene(load_scene(name))
        note(f"{name}: the reference, Richardson-extrapolated from a {p['reference_2d']} grid ...")
        ref = reference_2d(problem, p["reference_2d"])
        runs = ([("newton", _newton_2d, g) for g in p["newton_2d"]]
                + [("newton_square_grid", _newton_2d, g) for g in p["square_2d"]]
                + [("adi", _adi, g) for g in p["adi"]])
        for method, fn, grid in runs:
            row = _measure(name, method, fn, problem, grid, 1 if method == "adi" else p["repeats"],
                           lambda out: error_2d(out[0], out[1], ref))
            rows.append(row)
            log(_format_row(row))
    return {"rows": rows, "checks": checks, "quick": quick, "accuracy_knob": accuracy_knob}


def _rtol_row(problem, rtol, ref) -> dict:
    """solve(rtol=...): requested vs estimated vs true error, grid chosen, and time."""
    t0 = time.perf_counter()
    sol = solve(problem, n=16, rtol=rtol)
    t = time.perf_counter() - t0
    true = error_1d(sol.y_over_H, {"u": sol.u_over_U, "w": sol.sqrtT_over_U, "nu": sol.nu}, ref)
    return {"rtol": rtol, "estimated_error": sol.error, "true_error": true, "n": sol.n, "time_s": t}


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
    rows = result["rows"]
    scenes = sorted({r["scene"] for r in rows})
    out = {"ratios": [], "orders": []}
    for scene in scenes:
        by_method = {}
        for r in rows:
            if r["scene"] == scene:
                by_method.setdefault(r["method"], []).append(r)
        targets = TARGETS_2D if scene in TWO_D else TARGETS_1D
        base = by_method.get("newton", [])
        for method, mrows in by_method.items():
            if method in ("newton", "picard"):
                out["orders"].append({"scene": scene, "method": method, "order": observed_order(mrows)})
            if method.startswith("newton") and method != "newton":
                continue  # a variant of the default solver (e.g. the square 2-D grid), not a baseline
            if method == "newton":
                for target in targets:
                    out["ratios"].append({"scene": scene, "baseline": "-", "error": target,
                                          "newton_time_s": time_at_error(base, target), "ratio": None})
                continue
            for target in targets:
                tb, tn = time_at_error(mrows, target), time_at_error(base, target)
                out["ratios"].append({"scene": scene, "baseline": method, "error": target, "newton_time_s": tn,
                                      "baseline_time_s": tb, "ratio": tb / tn if tb and tn else None})
    return out


def _fmt(x, spec, unit=""):
    return "not reached" if x is None else format(x, spec) + unit


def report_markdown(result: dict, analysis: dict) -> str:
    lines = ["# Work–precision benchmark", "",
             f"{'Quick' if result['quick'] else 'Full'} run; error = max over u/U, √T/U, ν of the max-norm error "
             "against the reference (Richardson extrapolation of the finest default solutions).", "",
             "## Speed ratio of the default solver (Newton) to each baseline at matched error", "",
             "| scene | baseline | error | Newton time | baseline time | ratio |", "|---|---|---|---|---|---|"]
    for r in analysis["ratios"]:
        if r["baseline"] == "-":
            continue
        lines.append(f"| {r['scene']} | {r['baseline']} | {r['error']:.0e} | {_fmt(r['newton_time_s'], '.4f', ' s')} | "
                     f"{_fmt(r['baseline_time_s'], '.4f', ' s')} | {_fmt(r['ratio'], '.1f', '×')} |")
    lines += ["", "Default solver alone:", "", "| scene | error | time |", "|---|---|---|"]
    for r in analysis["ratios"]:
        if r["baseline"] == "-":
            lines.append(f"| {r['scene']} | {r['error']:.0e} | {_fmt(r['newton_time_s'], '.4f', ' s')} |")
    lines += ["", "## Observed order of convergence (least-squares slope of log error vs log n)", "",
              "| scene | method | order |", "|---|---|---|"]
    for r in analysis["orders"]:
        lines.append(f"| {r['scene']} | {r['method']} | {_fmt(r['order'], '.2f')} |")
    lines += ["", f"## Accuracy knob: solve(scene, rtol=...) on {ONE_D[0]}", "",
              "| requested rtol | estimated error | true error | grid n | time (s) |", "|---|---|---|---|---|"]
    for r in result["accuracy_knob"]:
        lines.append(f"| {r['rtol']:.0e} | {r['estimated_error']:.2e} | {r['true_error']:.2e} | {r['n']} | "
                     f"{r['time_s']:.4f} |")
    if result.get("checks"):
        lines += ["", "## Reference check", ""]
        for scene, c in result["checks"].items():
            lines.append(f"- {scene}: reference vs solve_bvp (tol 1e-9): "
                         f"{_fmt(c['reference_vs_tight_solve_bvp'], '.2e')}")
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
        for method in ("newton", "picard"):
            pts = sorted((r["n"], r["error"]) for r in rows if r["scene"] == scene and r["method"] == method)
            if pts:
                ax.loglog(*zip(*pts), "o-", label=method)
        ns = np.array([8.0, 1024.0])
        ax.loglog(ns, 0.5 * (ns / 8.0) ** -2, "k:", label="slope −2")
        _decorate(ax, "grid intervals n", scene)
    _save(fig, out / "order.png")
    knob = result["accuracy_knob"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.4, 3.6))
    req = [r["rtol"] for r in knob]
    a1.loglog(req, [r["estimated_error"] for r in knob], "o-", label="estimated (Richardson)")
    a1.loglog(req, [r["true_error"] for r in knob], "s-", label="true (vs reference)")
    a1.loglog(req, req, "k:", label="requested")
    a1.set_xlabel("requested rtol")
    a1.set_ylabel("achieved error")
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3, which="both")
    a2.loglog(req, [r["time_s"] for r in knob], "o-")
    a2.set_xlabel("requested rtol")
    a2.set_ylabel("wall time [s]")
    a2.grid(alpha=0.3, which="both")
    fig.suptitle(f"solve(scene, rtol=...) on {ONE_D[0]}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "accuracy_knob.png", dpi=120)
    plt.close(fig)


def bench(quick: bool, out_dir) -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    result = run(quick)
    analysis = analyse(result)
    (out / "work_precision.json").write_text(json.dumps(result["rows"], indent=1))
    (out / "work_precision_analysis.json").write_text(json.dumps(
        {**analysis, "checks": result["checks"], "accuracy_knob": result["accuracy_knob"]}, indent=1))
    (out / "work_precision.md").write_text(report_markdown(result, analysis))
    figures(result, out)
    print(f"wrote {out / 'work_precision.json'}, {out / 'work_precision.md'}, {out / 'work_precision.png'}, "
          f"{out / 'order.png'}")
    return 0


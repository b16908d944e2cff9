"""The continuum against DEM: centre temperature and volume fraction, slip, S/N and N at each
wall, with relative errors, and the profiles overlaid (``granulex compare``).

Centre values are taken alike from both: the ν-weighted mean of T and the mean of ν over the
bins within 1σ of the mid-plane (:mod:`granulex.apps.dem.reduce`), the continuum profile
averaged over the same window. The continuum normal stress at a wall is its pressure there
(N = P, Eq. 3.22).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ...core.errors import SceneError
from .reduce import CENTRE_HALF_WIDTH, read


def read_solution(solution_dir) -> tuple[dict, dict]:
    d = Path(solution_dir)
    for name in ("profiles.csv", "summary.json"):
        if not (d / name).is_file():
            raise SceneError("SOLUTION_DIR", str(d), f"an output directory of granulex run (no {name} there)")
    with open(d / "profiles.csv") as fh:
        rows = list(csv.reader(fh))
    cols = {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}
    return cols, json.loads((d / "summary.json").read_text())


def _window_mean(y, f, lo, hi, weight=None):
    grid = np.linspace(lo, hi, 201)
    fi = np.interp(grid, y, f)
    wi = np.interp(grid, y, weight) if weight is not None else np.ones_like(grid)
    return float(np.sum(fi * wi) / np.sum(wi))


def continuum_values(cols: dict, summary: dict) -> dict:
    H = summary["H_over_sigma"]
    y = cols["y_over_H"]
    half = CENTRE_HALF_WIDTH / H
    T = cols["sqrtT_over_U"] ** 2
    out = {"sqrtT_c_over_U": math.sqrt(_window_mean(y, T, 0.5 - half, 0.5 + half, cols["nu"])),
           "nu_c": _window_mean(y, cols["nu"], 0.5 - half, 0.5 + half)}
    P = cols["P_over_rhosU2"]
    for i, w in enumerate(summary["walls"]):
        out[f"slip_{w['name']}"] = w["slip_over_U"]
        out[f"stress_ratio_{w['name']}"] = w["stress_ratio"]
        out[f"N_{w['name']}"] = float(P[0] if i == 0 else P[-1])
    return out


def dem_values(summary: dict) -> dict:
    c = summary["centre"]
    out = {"sqrtT_c_over_U": (c["sqrtT_c_over_U"], c["sqrtT_c_over_U_se"]), "nu_c": (c["nu_c"], c["nu_c_se"])}
    for w in summary["walls"]:
        out[f"slip_{w['name']}"] = (w["slip_over_U"], w["slip_over_U_se"])
        out[f"stress_ratio_{w['name']}"] = (w["stress_ratio"], w["stress_ratio_se"])
        out[f"N_{w['name']}"] = (w["N_over_rhosU2"], w["N_over_rhosU2_se"])
    return out


LABELS = {"sqrtT_c_over_U": "sqrt(T_c)/U", "nu_c": "nu_c", "slip": "slip/U", "stress_ratio": "S/N",
          "N": "N/(rho_s U^2)"}


def comparison_rows(dem_summary: dict, solution_cols: dict, solution_summary: dict) -> list[dict]:
    """One row per quantity: DEM value and standard error, continuum value, relative error
    (continuum − DEM)/|DEM|; T_c is compared as T_c (twice the relative error of √T_c)."""
    dem, cont = dem_values(dem_summary), continuum_values(solution_cols, solution_summary)
    rows = []
    for key, (value, se) in dem.items():
        if key not in cont:
            raise SceneError("SOLUTION_DIR", key, "a solution of the same channel (walls bottom and top)")
        base, _, wall = key.partition("_") if key.split("_")[0] in ("slip", "N") else (key, "", "")
        if key.startswith("stress_ratio_"):
            base, wall = "stress_ratio", key[len("stress_ratio_"):]
        c = cont[key]
        rows.append({"quantity": LABELS.get(base, base) + (f" ({wall})" if wall else ""), "dem": value, "dem_se": se,
                     "continuum": c, "relative_error": (c - value) / abs(value) if value else float("nan")})
        if key == "sqrtT_c_over_U":
            rows.append({"quantity": "T_c/U^2", "dem": value**2, "dem_se": 2 * value * se, "continuum": c**2,
                         "relative_error": (c**2 - value**2) / value**2})
    return rows


def format_rows(rows) -> str:
    lines = [f"{'quantity':24s} {'DEM':>20s} {'continuum':>11s} {'rel. error':>10s}"]
    for r in rows:
        lines.append(f"{r['quantity']:24s} {r['dem']:>11.5g} +- {r['dem_se']:<6.2g} {r['continuum']:>11.5g} "
                     f"{100 * r['relative_error']:>+9.1f}%")
    return "\n".join(lines)


def compare(dem_dir, solution_dir, out=None) -> tuple[str, Path]:
    """Table (printed, and written as compare.csv and compare.json beside the PNG) and the
    profile figure of a continuum solution against a DEM run."""
    d = Path(dem_dir)
    if not (d / "dem_summary.json").is_file():
        raise SceneError("DEM_DIR", str(d), "an output directory of granulex dem (no dem_summary.json there)")
    dem_cols, dem_summary = read(d)
    cols, summary = read_solution(solution_dir)
    rows = comparison_rows(dem_summary, cols, summary)
    path = Path(out) if out else d / "compare.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".csv"), "w", newline="") as fh:
        wr = csv.DictWriter(fh, fieldnames=list(rows[0]))
        wr.writeheader()
        wr.writerows(rows)
    path.with_suffix(".json").write_text(json.dumps(rows, indent=1))
    plot(dem_cols, cols, rows, path, dem_summary.get("title", ""))
    return format_rows(rows), path


def plot(dem_cols, cols, rows, path, title=""):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(11, 4.3), sharey=True, constrained_layout=True)
    for ax, key, label in zip(axes, ("u_over_U", "sqrtT_over_U", "nu"), ("$u/U$", r"$\sqrt{T}/U$", r"$\nu$")):
        ax.errorbar(dem_cols[key], dem_cols["y_over_H"], xerr=dem_cols[key + "_se"], fmt="o", ms=3, color="C1",
                    label="DEM (LAMMPS)")
        ax.plot(cols[key], cols["y_over_H"], "-", color="C0", label="continuum")
        ax.set_xlabel(label)
        for yy in (0.0, 1.0):
            ax.axhline(yy, color="k", lw=0.5)
    axes[0].set_ylabel("$y/H$ (flow boundaries at 0 and 1)")
    axes[0].legend(fontsize=8, loc="upper left")
    text = "\n".join(f"{r['quantity']}: {100 * r['relative_error']:+.1f}%" for r in rows
                     if r["quantity"].split()[0] in ("T_c/U^2", "slip/U", "S/N", "nu_c"))
    axes[0].text(0.97, 0.03, text, transform=axes[0].transAxes, ha="right", va="bottom", fontsize=7,
                 bbox={"fc": "w", "alpha": 0.8})  # the lower right of the u panel is empty in a shear cell
    fig.suptitle(title, fontsize=9)
    fig.savefig(path, dpi=110)
    plt.close(fig)

"""From the sampled blocks of a DEM run to the Solution's columns, wall stresses and the
steadiness check.

Profiles (bins of sphere-centre position, as the theory's fields): ν = n π σ³/6 (n the
number density of centres), u/U, √T/U with T = ⟨|c − u|²⟩/3 (translational granular
temperature per unit mass, less the spread (u′h)²/36 of the mean velocity across a bin of
width h), each with the standard error over the production blocks.
``y_over_H`` = (y − y₀)/H, the flow boundaries at 0 and 1 (bins beyond them hold spheres
sitting in the hollows of a lattice wall).

Walls: the traction of each wall on the flow, S = −F_x/A and N = ∓F_y/A (F the summed
contact force on the wall, time-averaged over every step), so S/N has the sign of the
theory's stress ratio (odd in v = v_wall − u). The slip is the flow velocity at the flow
boundary (a straight-line fit of u over the bins within 2σ of it, extrapolated to y₀ or
y₁) minus the wall speed, as ``slip_over_U`` of a Solution. Centre values (T_c, ν_c) are
count-weighted means over the bins within 1σ of the mid-plane.

Steadiness: for each reported quantity, the drift over the production (the slope of a
straight line through the block values times the production length) must be below three
of its standard errors or below 2 % of the quantity's mean.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

WALL_FIT_WIDTH = 2.0  # σ: bins next to a flow boundary used for the slip
CENTRE_HALF_WIDTH = 1.0  # σ
DRIFT_SIGMAS = 3.0
DRIFT_RELATIVE = 0.02
RHO_S = 6.0 / math.pi  # m/σ³ of the DEM units


def _block_profiles(block, volume, width):
    c = np.asarray(block["count"], float)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.asarray(block["vx"]) / c
        mean2 = sum((np.asarray(block[k]) / c) ** 2 for k in ("vx", "vy", "vz"))
        T = (sum(np.asarray(block[k + k[-1]]) for k in ("vx", "vy", "vz")) / c - mean2) / 3.0
        # the mean velocity varies across a bin: its spread (u' h)²/12 in x is not temperature
        T -= (np.nan_to_num(np.gradient(u, width)) * width) ** 2 / 36.0
    nu = c / (block["samples"] * volume) * math.pi / 6.0
    return c, nu, u, T


def _boundary_value(y, u, c, y_edge, inward):
    sel = (c > 0) & ((y - y_edge) * inward >= 0) & ((y - y_edge) * inward <= WALL_FIT_WIDTH)
    if sel.sum() < 2:
        return float("nan")
    p = np.polyfit(y[sel], u[sel], 1, w=np.sqrt(c[sel]))
    return float(np.polyval(p, y_edge))


def _stats(values):
    v = np.asarray(values, float)
    B = len(v)
    mean = float(v.mean())
    se = float(v.std(ddof=1) / math.sqrt(B)) if B > 1 else float("nan")
    i = np.arange(B)
    slope, intercept = np.polyfit(i, v, 1)
    resid = v - (slope * i + intercept)
    se_slope = math.sqrt(float(resid @ resid) / max(B - 2, 1) / float(((i - i.mean()) ** 2).sum()))
    drift, se_drift = float(slope * (B - 1)), se_slope * (B - 1)
    steady = abs(drift) <= DRIFT_SIGMAS * se_drift or abs(drift) <= DRIFT_RELATIVE * abs(mean)
    return {"mean": mean, "se": se, "drift": drift, "drift_se": se_drift, "steady": bool(steady),
            "blocks": v.tolist()}


def reduce(record: dict) -> dict:
    """Profiles, walls, centre values and steadiness from a run record (run.run_case)."""
    case = record["case"]
    H, Lx, Lz, Y = case["H_over_sigma"], case["Lx_over_sigma"], case["Lz_over_sigma"], case["Y_over_sigma"]
    area = Lx * Lz
    edges = np.asarray(record["bins"]["edges"])
    y = 0.5 * (edges[1:] + edges[:-1])
    volume = record["bins"]["width"] * area
    walls = case["walls"]
    y0 = 0.5 * (walls[0]["bump_diameter"] + 1.0) + walls[0]["y"]
    y1 = walls[1]["y"] - 0.5 * (walls[1]["bump_diameter"] + 1.0)
    centre = np.abs(y - 0.5 * (y0 + y1)) <= CENTRE_HALF_WIDTH + 1e-9
    per_block = {k: [] for k in ("nu", "u", "T", "count")}
    scalars = {k: [] for k in ("sqrtT_c_over_U", "nu_c", "slip_bottom", "slip_top", "S_bottom", "N_bottom",
                                "S_top", "N_top", "ratio_bottom", "ratio_top")}
    for block in record["blocks"]:
        c, nu, u, T = _block_profiles(block, volume, record["bins"]["width"])
        for k, val in (("nu", nu), ("u", u), ("T", T), ("count", c)):
            per_block[k].append(val)
        scalars["sqrtT_c_over_U"].append(math.sqrt(float(np.sum(c[centre] * T[centre]) / np.sum(c[centre]))))
        scalars["nu_c"].append(float(np.mean(nu[centre])))
        scalars["slip_bottom"].append(_boundary_value(y, u, c, y0, +1) - walls[0]["velocity"])
        scalars["slip_top"].append(_boundary_value(y, u, c, y1, -1) - walls[1]["velocity"])
        F = np.asarray(block["force"]) / block["force_time"]
        S_b, N_b, S_t, N_t = -F[0] / area, -F[1] / area, -F[2] / area, F[3] / area
        scalars["S_bottom"].append(S_b / RHO_S)
        scalars["N_bottom"].append(N_b / RHO_S)
        scalars["S_top"].append(S_t / RHO_S)
        scalars["N_top"].append(N_t / RHO_S)
        scalars["ratio_bottom"].append(S_b / N_b)
        scalars["ratio_top"].append(S_t / N_t)
    B = len(record["blocks"])
    # bins every block saw spheres in (the empty ones lie in the bumps)
    keep = np.all(np.asarray(per_block["count"]) > 0, axis=0)
    prof = {}
    for k in ("nu", "u", "T"):
        arr = np.asarray(per_block[k])[:, keep]
        prof[k], prof[k + "_se"] = arr.mean(axis=0), arr.std(axis=0, ddof=1) / math.sqrt(B)
    w = np.sqrt(np.clip(prof["T"], 0.0, None))
    w_se = 0.5 * prof["T_se"] / np.where(w > 0, w, np.inf)
    y_all, y = y, y[keep]
    profiles = {"y_over_H": (y - y0) / H, "nu": prof["nu"], "u_over_U": prof["u"], "sqrtT_over_U": w,
                "nu_se": prof["nu_se"], "u_over_U_se": prof["u_se"], "sqrtT_over_U_se": w_se}
    stats = {k: _stats(v) for k, v in scalars.items()}
    scales = case.get("scales", {})
    rows = []
    for side, wspec in zip(("bottom", "top"), walls):
        row = {"name": wspec["name"], "kind": wspec["kind"], "arrangement": wspec["arrangement"],
               "wall_speed_over_U": wspec["velocity"]}
        for key, name in (("slip", "slip_over_U"), ("ratio", "stress_ratio"), ("S", "S_over_rhosU2"),
                          ("N", "N_over_rhosU2")):
            s = stats[f"{key}_{side}"]
            row[name], row[name + "_se"] = s["mean"], s["se"]
        rows.append(row)
    steady = all(s["steady"] for s in stats.values())
    return {"profiles": profiles, "walls": rows,
            "centre": {"sqrtT_c_over_U": stats["sqrtT_c_over_U"]["mean"], "sqrtT_c_over_U_se": stats["sqrtT_c_over_U"]["se"],
                       "T_c_over_U2": stats["sqrtT_c_over_U"]["mean"] ** 2, "nu_c": stats["nu_c"]["mean"],
                       "nu_c_se": stats["nu_c"]["se"]},
            "steadiness": {"steady": steady, "criterion": f"|drift| <= {DRIFT_SIGMAS:g} standard errors or "
                                                           f"<= {100 * DRIFT_RELATIVE:g} % of the mean",
                           "quantities": stats},
            "momentum_balance": (rows[0]["S_over_rhosU2"] + rows[1]["S_over_rhosU2"]) / 2.0,
            "nu_bar_measured": float(np.sum(prof["nu"][(y >= y0 - 1e-9) & (y <= y1 + 1e-9)]) * record["bins"]["width"] / H),
            "bins_used": int(keep.sum()), "bins": len(y_all)}


def write(reduced: dict, record: dict, out_dir, provenance: dict | None = None) -> Path:
    """dem_profiles.csv, dem_summary.json and dem_profiles.png in ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    cols = reduced["profiles"]
    with open(out / "dem_profiles.csv", "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(cols)
        for row in zip(*cols.values()):
            wr.writerow([f"{x:.8g}" for x in row])
    case = record["case"]
    scales = case.get("scales", {})
    stress_scale = scales.get("rho_s_kg_per_m3", float("nan")) * scales.get("U_m_per_s", float("nan")) ** 2
    walls = []
    for row in reduced["walls"]:
        r = dict(row)
        r["S_Pa"], r["N_Pa"] = row["S_over_rhosU2"] * stress_scale, row["N_over_rhosU2"] * stress_scale
        r["slip_m_per_s"] = row["slip_over_U"] * scales.get("U_m_per_s", float("nan"))
        walls.append(r)
    summary = {"title": case.get("title", ""), "case": case, "walls": walls, "centre": reduced["centre"],
               "nu_bar_measured": reduced["nu_bar_measured"], "momentum_balance_S_over_rhosU2":
               reduced["momentum_balance"], "steadiness": reduced["steadiness"],
               "overlap_max_over_sigma": record["overlap_max"], "time_steps": record["time_steps"],
               "simulated_time_sigma_over_U": record["simulated_time"], "wall_time_s": record["wall_time_s"],
               "sample_interval_sigma_over_U": record["sample_interval"], "blocks": len(record["blocks"]),
               "lammps_version": record["lammps_version"], "provenance": provenance or {}}
    (out / "dem_summary.json").write_text(json.dumps(summary, indent=1, default=float))
    plot(reduced["profiles"], out / "dem_profiles.png", case.get("title", ""))
    return out


def read(dem_dir) -> tuple[dict, dict]:
    """(profiles as arrays, summary) of a DEM output directory."""
    d = Path(dem_dir)
    with open(d / "dem_profiles.csv") as fh:
        rows = list(csv.reader(fh))
    cols = {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}
    return cols, json.loads((d / "dem_summary.json").read_text())


def plot(profiles: dict, path, title: str = ""):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(10, 4), sharey=True, constrained_layout=True)
    y = profiles["y_over_H"]
    for ax, key, label in zip(axes, ("u_over_U", "sqrtT_over_U", "nu"), ("$u/U$", r"$\sqrt{T}/U$", r"$\nu$")):
        ax.errorbar(profiles[key], y, xerr=profiles[key + "_se"], fmt="o", ms=3, label="DEM (LAMMPS)")
        ax.set_xlabel(label)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.axhline(1.0, color="k", lw=0.5)
    axes[0].set_ylabel("$y/H$")
    fig.suptitle(title, fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)

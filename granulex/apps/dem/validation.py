"""The continuum against the committed DEM cells (docs/validation.md): every wall and
bumpiness option and both flux models, the relative deviations in T_c, slip, S/N, ν_c and N,
and the figures.

    python -m granulex.apps.dem.validation [--figures DIR] [--markdown FILE]

needs no LAMMPS: it reads granulex/validation_data/<case>/dem_summary.json and solves the
case's scene under each option. The symmetric cells are folded: slip and S/N are the means
of the two walls' magnitudes, N their mean.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tomllib
from pathlib import Path

from ...core.tables import with_changes
from ...io.api import solve
from ...io.scene import Scene
from .campaign import CASES, data_dir, scene_path
from .compare import continuum_values

QUANTITIES = ("T_c", "slip", "S/N", "nu_c", "N")
TARGETS = {"T_c": 0.10, "slip": 0.10, "S/N": 0.05}  # issue 11, frictionless cells


def variants(case: str) -> dict[str, dict]:
    """Continuum options to compare for a case: name -> dotted wall-key changes (both walls)."""
    table = tomllib.loads(scene_path(case).read_text())
    wall = table["walls"]["bottom"]
    out = {}
    models = ("expansion", "quadrature")
    if wall["type"] == "bumpy_spheres":
        lattice = wall.get("arrangement", "random")
        options = [("random: sin θ = (d+s)/(d+σ)", {"arrangement": "random"}),
                   (f"{lattice}, arithmetic", {"arrangement": lattice, "bumpiness": "arithmetic"}),
                   (f"{lattice}, circumferential", {"arrangement": lattice, "bumpiness": "circumferential"})]
        for label, keys in options:
            for m in models:
                rules = (("stress_ratios", "stresses") if wall.get("friction") else (None,))
                for rule in rules:
                    name = f"{label}; {m}" + (f"; {rule}" if rule else "")
                    out[name] = dict(keys, flux_model=m, **({"superposition": rule} if rule else {}))
    else:
        for m in models:
            out[f"cylinders, sin θ = (d+s)/(d+σ); {m}"] = {"flux_model": m}
    return out


def _changed(table: dict, changes: dict) -> dict:
    sets = {f"walls.{side}.{k}": v for side in ("bottom", "top") for k, v in changes.items()}
    unset = [f"walls.{side}.bumpiness" for side in ("bottom", "top")
             if changes.get("arrangement") == "random" and "bumpiness" in table["walls"][side]]
    return with_changes(table, sets, unset)


def folded_dem(summary: dict) -> dict:
    """DEM values and their errors, the two walls folded. The slip's error is the larger of the
    block estimate and half the difference between the walls: the slip relaxes with the
    slowest (momentum-diffusion) mode of the cell, whose correlation time is not short
    against the blocks, and the wall-to-wall difference shows it."""
    b, t = summary["walls"]
    c = summary["centre"]
    slip_se = max(math.hypot(b["slip_over_U_se"], t["slip_over_U_se"]) / 2, abs(b["slip_over_U"] + t["slip_over_U"]) / 2)
    return {"T_c": (c["sqrtT_c_over_U"] ** 2, 2 * c["sqrtT_c_over_U"] * c["sqrtT_c_over_U_se"]),
            "slip": ((b["slip_over_U"] - t["slip_over_U"]) / 2, slip_se),
            "S/N": ((t["stress_ratio"] - b["stress_ratio"]) / 2, math.hypot(b["stress_ratio_se"], t["stress_ratio_se"]) / 2),
            "nu_c": (c["nu_c"], c["nu_c_se"]),
            "N": ((b["N_over_rhosU2"] + t["N_over_rhosU2"]) / 2, math.hypot(b["N_over_rhosU2_se"], t["N_over_rhosU2_se"]) / 2)}


def folded_continuum(sol) -> dict:
    cols = {k: v for k, v in sol.columns().items()}
    v = continuum_values(cols, sol.summary())
    return {"T_c": v["sqrtT_c_over_U"] ** 2, "slip": (v["slip_bottom"] - v["slip_top"]) / 2,
            "S/N": (v["stress_ratio_top"] - v["stress_ratio_bottom"]) / 2, "nu_c": v["nu_c"],
            "N": (v["N_bottom"] + v["N_top"]) / 2, "sin_theta": sol.walls[0]["sin_theta"]}


def case_rows(case: str) -> list[dict]:
    summary = json.loads((data_dir() / case / "dem_summary.json").read_text())
    dem = folded_dem(summary)
    table = tomllib.loads(scene_path(case).read_text())
    rows = []
    for name, changes in variants(case).items():
        sol = solve(Scene.from_dict(_changed(table, changes), source=str(scene_path(case))))
        cont = folded_continuum(sol)
        row = {"case": case, "option": name, "sin_theta": cont["sin_theta"], "steady": summary["steadiness"]["steady"]}
        for q in QUANTITIES:
            row[q] = cont[q]
            row[f"{q}_dem"], row[f"{q}_dem_se"] = dem[q]
            row[f"{q}_error"] = (cont[q] - dem[q][0]) / abs(dem[q][0])
        rows.append(row)
    return rows


def all_rows(cases=None) -> list[dict]:
    out = []
    for case in cases or CASES:
        if (data_dir() / case / "dem_summary.json").is_file():
            out += case_rows(case)
    return out


def dem_table(cases=None) -> str:
    """One line per committed DEM cell: size, run, folded results, overlap, steadiness."""
    from .reduce import read

    lines = ["| case | spheres | cell (σ) | time (σ/U) | T_c/U² | slip/U | S/N | ν_c | N/(ρ_s U²) | v/√T at the wall | "
             "max overlap (σ) | drifting | wall time (s) |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for case in cases or CASES:
        path = data_dir() / case / "dem_summary.json"
        if not path.is_file():
            continue
        profiles, s = read(path.parent)
        d, c = folded_dem(s), s["case"]
        near = [(0.0 <= y <= 1.0 / c["H_over_sigma"]) or (1.0 - 1.0 / c["H_over_sigma"] <= y <= 1.0)
                for y in profiles["y_over_H"]]
        w_wall = sum(w for w, k in zip(profiles["sqrtT_over_U"], near) if k) / sum(near)
        drifting = [k for k, q in s["steadiness"]["quantities"].items() if not q["steady"]]
        vals = " | ".join(f"{d[q][0]:.4g} ± {d[q][1]:.2g}" for q in QUANTITIES)
        lines.append(f"| `{case}` | {c['flow_spheres']} | {c['Lx_over_sigma']:.3g} × {c['H_over_sigma']:.3g} × "
                     f"{c['Lz_over_sigma']:.3g} | {s['simulated_time_sigma_over_U']:.0f} | {vals} | "
                     f"{d['slip'][0] / w_wall:.2f} | "
                     f"{s['overlap_max_over_sigma']:.1e} | {', '.join(drifting) or 'none'} | {s['wall_time_s']:.0f} |")
    return "\n".join(lines)


def markdown(rows) -> str:
    lines = []
    for case in dict.fromkeys(r["case"] for r in rows):
        sub = [r for r in rows if r["case"] == case]
        d = sub[0]
        lines += [f"**{case}** — DEM: T_c/U² = {d['T_c_dem']:.4g} ± {d['T_c_dem_se']:.2g}, slip/U = "
                  f"{d['slip_dem']:.4f} ± {d['slip_dem_se']:.4f}, S/N = {d['S/N_dem']:.4f} ± {d['S/N_dem_se']:.4f}, "
                  f"ν_c = {d['nu_c_dem']:.4f} ± {d['nu_c_dem_se']:.4f}, N/(ρ_s U²) = {d['N_dem']:.4g} ± "
                  f"{d['N_dem_se']:.2g}{'' if d['steady'] else ' (not steady by the drift test)'}", "",
                  "| option | sin θ | T_c | slip | S/N | ν_c | N |", "|---|---|---|---|---|---|---|"]
        for r in sub:
            cells = " | ".join(f"{100 * r[f'{q}_error']:+.1f}%" for q in QUANTITIES)
            lines.append(f"| {r['option']} | {r['sin_theta']:.4f} | {cells} |")
        lines.append("")
    return "\n".join(lines)


def figure(rows, path):
    """Relative deviation of each option from DEM in T_c, slip and S/N, per case."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    cases = list(dict.fromkeys(r["case"] for r in rows))
    fig, axes = plt.subplots(1, 3, figsize=(14, 0.45 * len(rows) + 1.5), sharey=True, constrained_layout=True)
    labels = [f"{r['case']}: {r['option']}" for r in rows]
    y = list(range(len(rows)))[::-1]
    colours = {c: f"C{i % 10}" for i, c in enumerate(cases)}
    for ax, q in zip(axes, ("T_c", "slip", "S/N")):
        ax.barh(y, [100 * r[f"{q}_error"] for r in rows], color=[colours[r["case"]] for r in rows])
        ax.errorbar([0.0] * len(rows), y, xerr=[100 * r[f"{q}_dem_se"] / abs(r[f"{q}_dem"]) for r in rows], fmt="none",
                    ecolor="k", capsize=2, lw=0.8)
        if q in TARGETS:
            for s in (-1, 1):
                ax.axvline(100 * s * TARGETS[q], color="r", ls="--", lw=0.8)
        ax.axvline(0.0, color="k", lw=0.6)
        ax.set_xlabel(f"{q}: (continuum − DEM)/DEM [%]")
    axes[0].set_yticks(y)
    axes[0].set_yticklabels(labels, fontsize=7)
    fig.suptitle("Continuum against DEM (LAMMPS): bars, the options; black, ±1 standard error of the DEM value; "
                 "red, the targets", fontsize=9)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def profile_figure(cases, path, options=("expansion", "quadrature")):
    """u/U, √T/U and ν across each cell: DEM (points, ±1 standard error) and the continuum with
    the recommended bumpiness (the lattice's arithmetic mean for ordered sphere walls) under
    each flux model (lines)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from .reduce import read

    cases = [c for c in cases if (data_dir() / c / "dem_summary.json").is_file()]
    fig, axes = plt.subplots(len(cases), 3, figsize=(10, 2.3 * len(cases)), sharey=True, squeeze=False,
                             constrained_layout=True)
    for row, case in zip(axes, cases):
        dem, summary = read(data_dir() / case)
        table = tomllib.loads(scene_path(case).read_text())
        for style, model in zip(("-", "--"), options):
            sol = solve(Scene.from_dict(_changed(table, {"flux_model": model})))
            cols = sol.columns()
            for ax, key in zip(row, ("u_over_U", "sqrtT_over_U", "nu")):
                ax.plot(cols[key], cols["y_over_H"], style, color="C0", lw=1.2, label=f"continuum, {model}")
        for ax, key, label in zip(row, ("u_over_U", "sqrtT_over_U", "nu"), ("$u/U$", r"$\sqrt{T}/U$", r"$\nu$")):
            ax.errorbar(dem[key], dem["y_over_H"], xerr=dem[key + "_se"], fmt="o", ms=2.5, color="C1", label="DEM")
            ax.set_xlabel(label, fontsize=8)
            ax.tick_params(labelsize=7)
        row[0].set_ylabel(case, fontsize=7)
    axes[0][0].legend(fontsize=6, loc="upper left")
    fig.suptitle("Profiles: DEM (LAMMPS) against the continuum (scene as committed)", fontsize=9)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m granulex.apps.dem.validation", description=__doc__.splitlines()[0])
    p.add_argument("--figures", default=None, help="directory for validation_options.png")
    p.add_argument("--markdown", default=None, help="write the tables to this file (default: print)")
    p.add_argument("--json", default=None, help="write the rows to this file")
    args = p.parse_args(argv)
    rows = all_rows()
    text = dem_table() + "\n\n" + markdown(rows)
    if args.markdown:
        Path(args.markdown).write_text(text)
    else:
        print(text)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    if args.figures:
        Path(args.figures).mkdir(parents=True, exist_ok=True)
        print(figure(rows, Path(args.figures) / "validation_options.png"))
        print(profile_figure(list(CASES), Path(args.figures) / "validation_profiles.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

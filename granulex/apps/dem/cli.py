"""``granulex dem`` and ``granulex compare``: their sub-parsers and handlers (the CLI module
only registers them)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ...core.errors import ConvergenceError


def _positive(kind):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if value <= 0:
            raise argparse.ArgumentTypeError(f"{text!r} must be positive")
        return value

    return parse


def dem_command(args) -> int:
    from ...io.api import solve
    from ...io.scene import load_scene
    from ..progress import quiet
    from .engine import DemUnavailable, unavailable_reason
    from .reduce import reduce, write
    from .run import run_case
    from .setup import case_from_scene

    scene = load_scene(args.scene)
    case = case_from_scene(scene, particles=args.particles, size=args.size, overlap=args.overlap,
                           impact_speed=args.impact_speed, seed=args.seed)
    reason = unavailable_reason()
    if reason:
        raise DemUnavailable(reason)
    try:
        initial = solve(scene)  # the continuum profile starts the spheres near the steady state
    except ConvergenceError as err:
        print(f"granulex dem: the continuum solution failed ({err}); starting from a linear profile", file=sys.stderr)
        initial = None
    out = Path(args.out)
    print(f"{scene.title or args.scene}: {case.n_flow} flow spheres, cell {case.Lx:.4g} x {case.H:.4g} x "
          f"{case.Lz:.4g} sigma (H between flow boundaries), dt = {case.dt:.3g} sigma/U, "
          f"{args.time:g} sigma/U ({round(args.time / case.dt):,} steps)")
    record = run_case(case, out, duration=args.time, equilibrate=args.equilibrate, blocks=args.blocks,
                      sample_interval=args.sample_interval, initial=initial, progress=not quiet(),
                      dump_every=args.dump_every)
    reduced = reduce(record)
    options = {"time": args.time, "particles": args.particles, "size": args.size, "equilibrate": args.equilibrate,
               "blocks": args.blocks, "sample-interval": args.sample_interval, "overlap": args.overlap,
               "impact-speed": args.impact_speed, "seed": args.seed, "dump-every": args.dump_every}
    command = " ".join(["granulex dem", str(args.scene), "--out", str(args.out)]
                       + [f"--{k} {v}" for k, v in options.items() if v is not None])
    # the start matters: a dense, dissipative cell still remembers it after 500 σ/U
    # (docs/validation.md), so the summary says which continuum profile the spheres started from
    start = ({"profile": "linear"} if initial is None else
             {"profile": "continuum solution of the scene", "flux_models": [w.get("flux_model") for w in
                                                                         initial.summary()["provenance"]["walls"]]})
    provenance = {"command": command, "scene": str(args.scene), "start": start}
    write(reduced, record, out, provenance)
    c = reduced["centre"]
    print(f"  sqrt(T_c)/U = {c['sqrtT_c_over_U']:.4f} +- {c['sqrtT_c_over_U_se']:.4f}, nu_c = {c['nu_c']:.4f}; "
          f"largest overlap {record['overlap_max']:.2e} sigma; {record['wall_time_s']:.0f} s")
    for w in reduced["walls"]:
        print(f"  {w['name']}: slip/U = {w['slip_over_U']:+.4f} +- {w['slip_over_U_se']:.4f}, "
              f"S/N = {w['stress_ratio']:+.4f} +- {w['stress_ratio_se']:.4f}, N/(rho_s U^2) = {w['N_over_rhosU2']:.4g}")
    if not reduced["steadiness"]["steady"]:
        drifting = [k for k, s in reduced["steadiness"]["quantities"].items() if not s["steady"]]
        print(f"  warning: not steady ({', '.join(drifting)} drift beyond "
              f"{reduced['steadiness']['criterion']}); run longer (--time)")
    print(f"  wrote {out / 'dem_profiles.csv'}, {out / 'dem_summary.json'}, {out / 'dem_profiles.png'}"
          + (f", {out / record['dump']['file']} (and its sidecar .json)" if "dump" in record else ""))
    return 0


def compare_command(args) -> int:
    from .compare import compare

    table, path = compare(args.dem_dir, args.solution_dir, args.out)
    print(table)
    print(f"wrote {path}")
    return 0


def add_parsers(sub) -> None:
    """Register ``dem`` and ``compare`` on the CLI's sub-parsers."""
    dem = sub.add_parser("dem", help="simulate a channel scene with LAMMPS (the dem extra) and reduce it to profiles")
    dem.add_argument("scene")
    dem.add_argument("--out", required=True, help="output directory")
    dem.add_argument("--time", type=_positive(float), default=600.0,
                     help="simulated time in sigma/U (default 600)")
    dem.add_argument("--particles", type=_positive(int), default=None,
                     help="about this many flow spheres (sets the lateral size; default 1000)")
    dem.add_argument("--size", type=_positive(float), default=None,
                     help="lateral size of the periodic cell in sigma (instead of --particles)")
    dem.add_argument("--equilibrate", type=float, default=0.3, help="fraction of --time discarded (default 0.3)")
    dem.add_argument("--blocks", type=int, default=8, help="production blocks for errors and drift (default 8)")
    dem.add_argument("--sample-interval", type=_positive(float), default=0.05,
                     help="sampling interval in sigma/U (default 0.05)")
    dem.add_argument("--overlap", type=_positive(float), default=1.0e-3,
                     help="largest overlap in sigma of a head-on impact at --impact-speed (default 0.001)")
    dem.add_argument("--impact-speed", type=_positive(float), default=0.5,
                     help="impact speed in U that sets the stiffness (default 0.5: the walls' speed about the "
                          "mid-plane)")
    dem.add_argument("--seed", type=int, default=1)
    dem.add_argument("--dump-every", type=_positive(int), default=None, metavar="N",
                     help="write the flow spheres' positions every N steps of production as a LAMMPS dump "
                          "(trajectories.dump, with the sidecar trajectories.json giving its units and axes)")
    dem.set_defaults(func=dem_command)
    cmp = sub.add_parser("compare", help="tabulate and plot a continuum solution against a DEM run")
    cmp.add_argument("dem_dir", help="output directory of granulex dem")
    cmp.add_argument("solution_dir", help="output directory of granulex run")
    cmp.add_argument("--out", help="PNG path (default DEM_DIR/compare.png)")
    cmp.set_defaults(func=compare_command)




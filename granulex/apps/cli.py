"""Command line: ``granulex run | sweep | examples | show | verify | bench | figure``.

Exit codes: 0 success, 2 invalid scene or usage (one line on stderr naming the field,
the value and what was expected), 3 solver failure (one line with the final residual;
for a sweep: some case failed, and every case, failed or not, is in the written table).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tomllib
from pathlib import Path

from ..core import registry
from ..core.errors import ConvergenceError, GranulexError, SceneError
from ..io.api import solve
from ..io.examples import example_names, example_path, example_summary
from ..io.scene import load_scene
from .figures import FIGURES


def _run(args) -> int:
    scene = load_scene(args.scene)
    sol = solve(scene, n=args.points, rtol=args.rtol)
    out = Path(args.out) if args.out else Path("granulex-out") / Path(str(args.scene)).stem
    sol.write(out)
    walls = ", ".join(f"{w['name']} slip {w['slip_over_U']:+.4f}" for w in sol.walls)
    print(f"{scene.title or args.scene}")
    print(f"  solved on {sol.n} intervals in {sol.wall_time_s:.3f} s: residual {sol.residual:.2e}, "
          f"estimated error {sol.error:.2e}, mean volume fraction {sol.nu_bar:.6f}")
    print(f"  effects: {', '.join(sol.active_effects)}; {walls}")
    for warning in sol.warnings:
        print(f"  warning: {warning}")
    print(f"  wrote {out / 'profiles.csv'}, {out / 'summary.json'}, {out / 'profiles.png'}")
    return 0


def _examples(args) -> int:
    if args.action is None:
        for name in example_names():
            print(f"{name}\t{example_summary(name)}")
        return 0
    if args.action != "copy" or len(args.rest) != 2:
        raise SceneError("examples", " ".join([args.action, *args.rest]), "'granulex examples' or "
                                                                         "'granulex examples copy NAME DIR'")
    name, directory = args.rest
    src = example_path(name)
    dest = Path(directory)
    dest.mkdir(parents=True, exist_ok=True)
    with src.open("rb") as fh, open(dest / f"{name}.toml", "wb") as out:
        shutil.copyfileobj(fh, out)
    print(dest / f"{name}.toml")
    return 0


def _show(args) -> int:
    for group, rows in registry.catalogue().items():
        print(f"{group}:")
        for name, doc in rows:
            print(f"  {name:28s} {doc}")
    return 0


def _verify(args) -> int:
    from ..symbolic.verify import format_table, regressions, wall_report

    rows = wall_report()
    print(format_table(rows))
    agree = sum(r["status"] == "agrees" for r in rows)
    print(f"{len(rows)} equations: {agree} agree, {len(rows) - agree} differ (see docs/verify_walls.md)")
    if args.json:
        Path(args.json).write_text(json.dumps([{k: r[k] for k in ("equation", "status", "detail")} for r in rows],
                                              indent=1))
    lost = regressions(rows)
    if lost:
        print(f"granulex: derivations that used to agree no longer do: {', '.join(lost)}", file=sys.stderr)
        return 1
    return 0


def _sweep_values(key: str, text: str) -> list:
    """KEY=V1,V2,...: the values as TOML values (numbers, "quoted strings"), or, when they are
    not valid TOML, as plain strings split at the commas (0.5 m/s,1 m/s)."""
    try:
        return tomllib.loads(f"v = [{text}]")["v"]
    except tomllib.TOMLDecodeError:
        return [v.strip() for v in text.split(",") if v.strip()]


def _sweep(args) -> int:
    from .sweep import sweep

    changes = {}
    for item in args.set:
        key, sep, text = item.partition("=")
        if not sep or not key.strip() or not text.strip():
            raise SceneError("--set", item, "KEY=VALUE1,VALUE2,... (a dotted scene key and the values to sweep)")
        changes[key.strip()] = _sweep_values(key, text)
    result = sweep(args.scene, changes, paired=args.paired, n=args.points)
    out = Path(args.out) if args.out else Path("granulex-out") / (Path(str(args.scene)).stem + "-sweep")
    table = result.write(out)
    for c in result.cases:
        inputs = ", ".join(f"{k} = {v}" for k, v in c.parameters.items())
        if c.solution is not None:
            s = c.solution
            print(f"case {c.index}: {inputs}: solved in {s.wall_time_s:.3f} s, residual {s.residual:.1e}, "
                  f"ν̄ {s.nu_bar:.4f}, √T/U {s.sqrtT_over_U.min():.4g}-{s.sqrtT_over_U.max():.4g}")
        else:
            print(f"case {c.index}: {inputs}: {c.status}: {c.error}")
    print(f"{len(result.solved)} of {len(result.cases)} cases solved; wrote {table}")
    return 0 if not result.failed else 3


def _figure(args) -> int:
    from .figures import figure

    print(figure(args.number, args.out))
    return 0


def _bench(args) -> int:
    if args.startup:
        from .startup import startup

        return startup(args.out)
    from .bench import bench

    return bench(args.quick, args.out)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="granulex", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="solve a scene (bundled example name or TOML path)")
    run.add_argument("scene")
    run.add_argument("--out", help="output directory (default granulex-out/NAME)")
    run.add_argument("--rtol", type=float, help="target estimated discretisation error (grid refined to meet it)")
    run.add_argument("--points", type=int, help="grid intervals (overrides solver.points)")
    run.set_defaults(func=_run)
    sw = sub.add_parser("sweep", help="solve a scene for every combination of swept inputs (failed cases are rows)")
    sw.add_argument("scene")
    sw.add_argument("--set", action="append", required=True, metavar="KEY=V1,V2,...",
                    help='a dotted scene key and its values, e.g. flow.mean_volume_fraction=0.1,0.3 or '
                         'walls.top.velocity="0.5 m/s","1 m/s" (repeat for more keys)')
    sw.add_argument("--paired", action="store_true", help="take the k-th value of every key together")
    sw.add_argument("--out", help="output directory (default granulex-out/NAME-sweep)")
    sw.add_argument("--points", type=int, help="grid intervals (overrides solver.points)")
    sw.set_defaults(func=_sweep)
    ex = sub.add_parser("examples", help="list bundled examples, or 'copy NAME DIR'")
    ex.add_argument("action", nargs="?", choices=["copy"])
    ex.add_argument("rest", nargs="*")
    ex.set_defaults(func=_examples)
    show = sub.add_parser("show", help="list registered closures, walls and geometries")
    show.set_defaults(func=_show)
    verify = sub.add_parser("verify", help="re-derive the wall equations of Chapter 2 and compare them")
    verify.add_argument("what", choices=["walls"])
    verify.add_argument("--json", help="also write the report as JSON to this file")
    verify.set_defaults(func=_verify)
    bench = sub.add_parser("bench", help="work-precision benchmark of the default solver against the baselines")
    bench.add_argument("--quick", action="store_true", help="a reduced sweep (under a minute)")
    bench.add_argument("--startup", action="store_true", help="what starting granulex costs, in fresh processes")
    bench.add_argument("--out", default="bench", help="output directory (default: bench/)")
    bench.set_defaults(func=_bench)
    fig = sub.add_parser("figure", help=f"draw a thesis figure by number ({', '.join(FIGURES)})")
    fig.add_argument("number")
    fig.add_argument("--out", help="PNG path (default figure_<number>.png)")
    fig.set_defaults(func=_figure)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except SceneError as err:
        print(f"granulex: invalid scene: {err}", file=sys.stderr)
        return 2
    except ConvergenceError as err:
        print(f"granulex: solver failed: {err}", file=sys.stderr)
        return 3
    except GranulexError as err:
        print(f"granulex: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

"""The command line of granulex: run, sweep, design, examples, show, verify, bench, figure, dem,
compare, and the measurement commands of Chapter 6 (camera-window, measure, synth, track:
granulex.apps.measure).

Every failure is one line on stderr and an exit code (EXIT_CODES); ``--debug`` shows the
traceback of an internal error instead.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tomllib
import warnings
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from ..core.tables import suggestion
from ..core.errors import CaseCrash, ConvergenceError, GranulexError, InputError, OptionError, SceneError
from ..io.api import positive_tolerance, solve
from ..io.examples import example_names, example_path, example_summary
from ..io.scene import intervals, load_scene
from . import catalogue
from .dem.cli import add_parsers as dem_parsers
from .figures import FIGURES
from .paths import output_directory, output_file
from .progress import set_quiet, steps

EXIT_CODES = {
    0: "success",
    1: "an internal error (a bug): a one-line summary; rerun with --debug for the traceback",
    2: "bad input of any kind: a scene, an option or a path (one line naming it, the value and what was expected)",
    3: "no converged solution (one line with the final residual and the likely cause; for a sweep: a case "
       "failed, and every case is in the written table)",
    4: "a tolerance not met: the solution is written, but the requested rtol was not reached",
    130: "interrupted (Ctrl-C); a sweep's finished cases are kept: 'granulex sweep --resume DIR' computes the rest",
}
EPILOG = "exit codes:\n" + "\n".join(f"  {code}  {what}" for code, what in EXIT_CODES.items())


def _points(args):
    return intervals("--points", args.points) if args.points is not None else None


# ------------------------------------------------------------------ commands
def _run(args) -> int:
    out = output_directory("--out", args.out or Path("granulex-out") / Path(str(args.scene)).stem, create=False)
    rtol = positive_tolerance("--rtol", args.rtol) if args.rtol is not None else None
    scene = load_scene(args.scene)
    with warnings.catch_warnings(record=True) as caught:  # shown once, below, with the solution's own
        warnings.simplefilter("always")
        sol = solve(scene, n=_points(args), rtol=rtol, extrapolate=True if args.extrapolate else None)
    sol.write(out, plot=not args.no_plot)
    walls = ", ".join(f"{w['name']} slip {w['slip_over_U']:+.4f} ({w['slip_m_per_s']:+.4g} m/s)" for w in sol.walls)
    print(f"{scene.title or args.scene}")
    print(f"  solved on {sol.n} intervals in {sol.wall_time_s:.3f} s: residual {sol.residual:.2e}, "
          f"estimated error {sol.error:.2e}, mean volume fraction {sol.nu_bar:.6f}")
    print(f"  effects: {', '.join(sol.active_effects)}; {walls}")
    shown = list(dict.fromkeys(sol.warnings + [str(w.message) for w in caught]))
    for warning in shown:
        print(f"  warning: {warning}")
    written = ["profiles.csv"] + (["cross_section.csv"] if sol.fields_2d else []) + ["summary.json"] + \
        ([] if args.no_plot else ["profiles.png"])
    print(f"  wrote {', '.join(str(out / name) for name in written)}")
    if not sol.tolerance_met:
        print(f"granulex: rtol = {rtol:g} not met (estimated error {sol.error:.3g} on the finest grid, "
              f"{sol.n} intervals)", file=sys.stderr)
        return 4
    return 0


def _examples(args) -> int:
    if args.action is None:
        if args.rest:
            raise OptionError("examples", " ".join(args.rest), "'granulex examples' or 'granulex examples copy NAME DEST'")
        for name in example_names():
            print(f"{name}\t{example_summary(name)}")
        return 0
    if len(args.rest) != 2:
        raise OptionError("examples copy", " ".join(args.rest), "NAME DEST (a bundled example and a directory or a "
                                                                 ".toml file)")
    name, dest = args.rest
    src = example_path(name)
    target = Path(dest)
    if target.is_dir() or target.suffix != ".toml":
        target = output_directory("DEST", target) / f"{name}.toml"
    else:
        target = output_file("DEST", target)
    if target.exists() and not args.force:
        raise OptionError("DEST", str(target), "a file that does not exist yet (it would be overwritten; give "
                                               "--force to replace it)")
    target.write_text(src.read_text())
    print(target)
    return 0


def _show(args) -> int:
    if args.name:
        print(catalogue.describe(args.name))
        return 0
    print(catalogue.listing())
    return 0


def _verify(args) -> int:
    from ..symbolic.verify import format_table, regressions, wall_report

    json_path = output_file("--json", args.json) if args.json else None
    rows = wall_report(each=lambda reports: steps(reports, "verify walls", label=lambda r: r[2]))
    print(format_table(rows))
    agree = sum(r["status"] == "agrees" for r in rows)
    print(f"{len(rows)} equations: {agree} agree, {len(rows) - agree} differ (see docs/verify_walls.md)")
    if json_path:
        json_path.write_text(json.dumps([{k: r[k] for k in ("equation", "status", "detail")} for r in rows], indent=1))
        print(f"wrote {json_path}")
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
    from .sweep import DEFINITION, resume, sweep

    run = dict(executor=args.executor, workers=args.workers, scheduler=args.scheduler)
    if args.resume is not None:
        if (args.scene is not None or args.set or args.paired or args.points is not None or args.out is not None
                or args.warm_start is not None):
            raise OptionError("--resume", args.resume, "a checkpoint directory alone (the scene, --set, --paired, "
                                                       "--points, --[no-]warm-start and --out are the checkpoint's "
                                                       "own)")
        out = output_directory("--resume", args.resume, create=False)
        result = resume(out, **run)
    else:
        if args.scene is None or not args.set:
            raise OptionError("sweep", " ".join(filter(None, [args.scene, *args.set])) or "(nothing)",
                              "SCENE --set KEY=V1,V2,... (or --resume DIR)")
        changes = {}
        for item in args.set:
            key, sep, text = item.partition("=")
            if not sep or not key.strip() or not text.strip():
                raise OptionError("--set", item, "KEY=VALUE1,VALUE2,... (a dotted scene key and the values to sweep)")
            changes[key.strip()] = _sweep_values(key, text)
        out = output_directory("--out", args.out or Path("granulex-out") / (Path(str(args.scene)).stem + "-sweep"),
                               create=False)
        if (out / DEFINITION).exists():
            raise OptionError("--out", str(out), f"a directory without a sweep checkpoint (it holds one: finish it "
                                                 f"with 'granulex sweep --resume {out}', or choose another --out)")
        solve_options = {"n": _points(args)} if args.points is not None else {}
        result = sweep(args.scene, changes, paired=args.paired, checkpoint=out, warm_start=bool(args.warm_start),
                       **run, **solve_options)
    table = result.write(out)
    for c in result.cases:
        inputs = ", ".join(f"{k} = {v}" for k, v in c.parameters.items())
        if c.solution is not None:
            s = c.solution
            print(f"case {c.index}: {inputs}: solved in {s.wall_time_s:.3f} s, residual {s.residual:.1e}, "
                  f"ν̄ {s.nu_bar:.4f}, √T/U {s.sqrtT_over_U.min():.4g}-{s.sqrtT_over_U.max():.4g}")
        else:
            print(f"case {c.index}: {inputs}: {c.status}: {c.error}")
        for warning in c.warnings:
            print(f"  warning: {warning}")
    print(f"{len(result.solved)} of {len(result.cases)} cases solved; wrote {table}")
    if any(isinstance(c.error, CaseCrash) for c in result.cases):
        return 1
    return 0 if not result.failed else 3


def _design(args) -> int:
    from .design.matrices import EXPERIMENTS, read_controls, run_matrix

    if args.experiment not in EXPERIMENTS:
        raise OptionError("design", args.experiment, f"one of {', '.join(EXPERIMENTS)}"
                                                     f"{suggestion(args.experiment, EXPERIMENTS)}")
    out = output_directory("--out", args.out or Path("granulex-out") / args.experiment, create=False)
    checkpoint = out / "cases" / "sweep-definition.json"
    if checkpoint.exists() and not args.resume:
        raise OptionError("--out", str(out), "a directory without an unfinished matrix (it holds one: finish it with "
                                             "--resume, or choose another --out)")
    controls = read_controls(args.controls, EXPERIMENTS[args.experiment]) if args.controls else None
    matrix = run_matrix(args.experiment, controls, out=out, executor=args.executor, workers=args.workers,
                        scheduler=args.scheduler, warm_start=bool(args.warm_start))
    paths = matrix.write(out)
    print(f"{args.experiment}: {len(matrix.rows) - len(matrix.failed)} of {len(matrix.rows)} rows solved; wrote "
          f"{', '.join(str(p) for p in paths)}")
    return 3 if matrix.failed else 0


def _figure(args) -> int:
    from .figures import figure

    print(figure(args.number, args.out, args.results))
    return 0


def _bench(args) -> int:
    out = output_directory("--out", args.out)
    if args.startup:
        from .startup import startup

        return startup(out)
    if args.matrices:
        from .design.bench import matrices_bench

        return matrices_bench(out, args.quick)
    from .bench import bench

    return bench(args.quick, out)


# ------------------------------------------------------------------ parser
class UsageError(OptionError):
    """A command line argparse refuses: its own message, on one line."""

    def __str__(self):
        return self.expected


class _Parser(argparse.ArgumentParser):
    """Usage errors are bad input: one line and exit code 2."""

    def error(self, message):
        raise UsageError(self.prog, None, f"{message} (see {self.prog} --help)")


def _executor_options(parser) -> None:
    """--executor, --workers, --scheduler, --no-warm-start: how the cases of a sweep run
    (granulex.apps.sweep)."""
    parser.add_argument("--executor", default="processes",
                        help="where the cases run: serial (in this process), processes (a local process pool, the "
                             "default, one worker per core) or dask (a Dask cluster: pip install \"granulex[dask]\")")
    parser.add_argument("--workers", type=int, help="processes, or LocalCluster workers (default: one per core)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                        help="a running Dask scheduler to submit the cases to (implies --executor dask; without it "
                             "--executor dask starts a LocalCluster)")
    parser.add_argument("--warm-start", action=argparse.BooleanOptionalAction,
                        help="start each case from its neighbour's solution when Newton converges from it in a few "
                             "iterations (default: --no-warm-start, every case from the default first guess; a warm "
                             "start may continue another branch than a fresh solve finds)")


def _package_version() -> str:
    try:
        return version("granulex")
    except PackageNotFoundError:
        return "unknown"


def _measurement(name: str):
    """A command of the measurement app (granulex.apps.measure, Chapter 6), imported when run."""
    def run(args):
        from .measure.commands import COMMANDS

        return COMMANDS[name](args)
    return run


MEASUREMENT_COMMANDS = {
    "camera-window": "frame rates at which the measured T_xx errs by less than a tolerance (§6.3, Fig. 6.5)",
    "measure": "what a camera at the window measures of a solution, strip by strip (§6.2, Fig. 6.6)",
    "synth": "synthetic image sequences of a solution or of trajectories, with their truth (§6.1)",
    "track": "track spheres in a directory of frames: edges, circle template, linking within L_tr (§6.1)",
}


def build_parser() -> argparse.ArgumentParser:
    common = dict(formatter_class=argparse.RawDescriptionHelpFormatter)
    p = _Parser(prog="granulex", description="Kinetic-theory predictions of collisional granular and gas-particle "
                                             "flows in bounded geometries.", epilog=EPILOG, **common)
    p.add_argument("--version", action="version", version=f"granulex {_package_version()}")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.add_argument("--debug", action="store_true", help="show the traceback of an internal error")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="solve a scene (bundled example name or TOML path)", epilog=EPILOG, **common)
    run.add_argument("scene")
    run.add_argument("--out", help="output directory (default granulex-out/NAME)")
    run.add_argument("--extrapolate", action="store_true",
                     help="Richardson-extrapolated output (fourth order where smooth; error estimated from a third grid)")
    run.add_argument("--rtol", type=float, help="target estimated discretisation error (grid refined to meet it; "
                                                "exit 4 if the finest grid does not)")
    run.add_argument("--points", type=int, help="grid intervals, even, >= 8 (overrides solver.points)")
    run.add_argument("--no-plot", action="store_true",
                     help="skip profiles.png (matplotlib's import and drawing are most of a small run's time)")
    run.set_defaults(func=_run)
    sw = sub.add_parser("sweep", help="solve a scene for every combination of swept inputs (failed cases are rows)",
                        epilog=EPILOG, **common)
    sw.add_argument("scene", nargs="?")
    sw.add_argument("--set", action="append", default=[], metavar="KEY=V1,V2,...",
                    help='a dotted scene key and its values, e.g. flow.mean_volume_fraction=0.1,0.3 or '
                         'walls.top.velocity="0.5 m/s","1 m/s" (repeat for more keys)')
    sw.add_argument("--paired", action="store_true", help="take the k-th value of every key together")
    sw.add_argument("--out", help="output directory (default granulex-out/NAME-sweep); every case is checkpointed "
                                  "there as it finishes")
    sw.add_argument("--points", type=int, help="grid intervals, even, >= 8 (overrides solver.points)")
    _executor_options(sw)
    sw.add_argument("--resume", metavar="DIR", help="finish the interrupted sweep in DIR: only its missing cases "
                                                    "are computed")
    sw.set_defaults(func=_sweep)
    ex = sub.add_parser("examples", help="list the bundled examples, or 'copy NAME DEST' (a directory or a .toml "
                                         "file)", **common)
    ex.add_argument("action", nargs="?", choices=["copy"])
    ex.add_argument("rest", nargs="*")
    ex.add_argument("--force", action="store_true", help="replace an existing file")
    ex.set_defaults(func=_examples)
    show = sub.add_parser("show", help="list what is registered (closures by slot, walls, geometries, models, "
                                       "effects, strategies, packs), or one item in full", **common)
    show.add_argument("name", nargs="?", help="a registered name: its family, reference, validity and parameters")
    show.set_defaults(func=_show)
    verify = sub.add_parser("verify", help="re-derive the wall equations of Chapter 2 and compare them", **common)
    verify.add_argument("what", choices=["walls"])
    verify.add_argument("--json", help="also write the report as JSON to this file")
    verify.set_defaults(func=_verify)
    bench = sub.add_parser("bench", help="work-precision benchmark of the default solver against the baselines",
                           **common)
    bench.add_argument("--quick", action="store_true", help="a reduced sweep (under a minute)")
    bench.add_argument("--startup", action="store_true", help="what starting granulex costs, in fresh processes")
    bench.add_argument("--matrices", action="store_true", help="regenerating both Appendix E matrices, serial "
                                                              "against 2 processes (--quick: 4 rows each)")
    bench.add_argument("--out", default="bench", help="output directory (default: bench/)")
    bench.set_defaults(func=_bench)
    design = sub.add_parser("design", help="the test matrices of Appendix E: viscous-dissipation (Table 1) or "
                                           "viscous-drag (Tables 2-6)", epilog=EPILOG, **common)
    design.add_argument("experiment", metavar="EXPERIMENT", help="viscous-dissipation or viscous-drag")
    design.add_argument("--controls", metavar="FILE.csv", help="the control rows (default: a grid spanning the "
                                                               "thesis's ranges; docs/design.md)")
    design.add_argument("--out", help="output directory (default granulex-out/EXPERIMENT)")
    design.add_argument("--resume", action="store_true", help="finish the interrupted matrix in --out")
    _executor_options(design)
    design.set_defaults(func=_design)
    fig = sub.add_parser("figure", help=f"draw a thesis figure by number ({', '.join(FIGURES)})", **common)
    fig.add_argument("number")
    fig.add_argument("--out", help="PNG file or directory (default figure_<number>.png)")
    fig.add_argument("--results", metavar="FILE.json", help="draw a Chapter 6 study figure (6.2, 6.3, 6.4, 6.6) "
                     "from stored study results (e.g. docs/measurement_validation.json) instead of rerunning it")
    fig.set_defaults(func=_figure)
    from .measure.commands import add_arguments

    for name, text in MEASUREMENT_COMMANDS.items():
        mp = sub.add_parser(name, help=text, **common)
        add_arguments(name, mp)
        mp.set_defaults(func=_measurement(name))
    dem_parsers(sub)  # granulex dem, granulex compare (granulex.apps.dem)
    return p


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv
    try:
        args = build_parser().parse_args(argv)
        set_quiet(args.quiet)
        return args.func(args)
    except SceneError as err:
        print(f"granulex: invalid scene: {err}", file=sys.stderr)
        return 2
    except InputError as err:
        print(f"granulex: {err}", file=sys.stderr)
        return 2
    except ConvergenceError as err:
        print(f"granulex: solver failed: {err}", file=sys.stderr)
        return 3
    except BrokenPipeError:  # the reader went away (e.g. | head): nothing more to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt as err:
        again = f"; finish it with: granulex sweep --resume {err.checkpoint}" if getattr(err, "checkpoint", None) else ""
        print(f"granulex: interrupted{': ' if str(err) else ''}{err}{again}", file=sys.stderr)
        return 130
    except Exception as err:  # a bug: one line, unless asked for the traceback
        if debug:
            raise
        kind = "" if isinstance(err, GranulexError) else f"{type(err).__name__}: "
        print(f"granulex: internal error: {kind}{err} (rerun with --debug for the traceback)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())

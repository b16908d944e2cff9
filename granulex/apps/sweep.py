"""Parameter sweeps: a scene solved at every combination of a few changed inputs.

``sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.1, 0.3, 0.5]})`` returns one
:class:`Case` per combination, in order. A case that is not a valid scene (a SceneError,
e.g. ν̄ ≥ ν_c), that the solver cannot converge (a ConvergenceError, with its residual
history) or that crashed (a :class:`~granulex.core.errors.CaseCrash`: a bug, or a worker
process that died) is a row of the result like the solved ones: one failure never loses the
rest of a sweep. Only a sweep in which no case solved and every case is bad input (a
misspelt key, a bad grid size) is an input error, raised once.

Keys are dotted scene keys and values are written as in a scene file ("walls.top.velocity"
= ["0.5 m/s", "1 m/s"]), so pint checks every value's units where the scene is built.

Cases run through an executor chosen by name: "serial" (in this process), "processes" (a
local process pool, the default, one worker per core) or "dask" (a Dask distributed cluster:
the one at ``scheduler``, or a ``LocalCluster`` started for the sweep; the optional extra
``granulex[dask]``). Scheduling is theirs: granulex only submits cases and collects them as
they finish.

With ``checkpoint=DIR`` every finished case is saved there as it finishes
(DIR/checkpoint/case_<k>.pkl, written atomically) beside the sweep's definition
(DIR/sweep-definition.json); the same sweep started again on DIR, or :func:`resume`, loads
the finished cases and computes only the missing ones, so an interrupted or killed sweep
loses no finished case. Crashed cases are not saved: a resumed sweep tries them again.
Checkpoints are Python pickles: resume only directories granulex wrote.

Warm starts (``warm_start=True``, ``--warm-start``; off by default): a case starts from the
solution of its neighbour in the sweep — the earlier case that differs from it in the fewest
swept values, the latest of those — or, when that one did not solve, from its own neighbour's,
and so on up. :func:`granulex.solve` accepts the start only if Newton converges from it within
a few iterations to a state that passes every check of a solve; otherwise the case is solved
from the default first guess. Each solution's ``provenance["start"]`` (the ``start`` column of
sweep.csv) says which. The neighbour is fixed by the sweep's values, not by which case finished
first: a case waits for its neighbour, so every executor, worker count and resumed checkpoint
gives the same starts and the same numbers. Off by default because a warm start follows the
branch of its neighbour where the fresh solve may find another: in the Appendix E matrix E.1
ten of 60 rows (ν̄ = 0.3-0.4, St ≥ 300) continue the loose branch of ν̄ = 0.2 where the
default first guess finds one with a nearly jammed layer (docs/scenes.md, "Warm starts").
"""

from __future__ import annotations

import csv
import functools
import itertools
import json
import logging
import multiprocessing
import os
import pickle
import traceback
import warnings
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import numpy as np
from attrs import define

from .. import __version__
from ..core.errors import CaseCrash, GranulexError, InputError, OptionError, SceneError
from ..core.tables import suggestion, with_changes
from ..io.api import solve
from ..io.plotting import plot_cases
from ..io.scene import Scene, scene_table
from .progress import Progress, note, steps

EXECUTORS = ("serial", "processes", "dask")
DEFINITION = "sweep-definition.json"


@define(frozen=True, repr=False)
class Case:
    """One combination of the swept inputs: the solution, or the error that ended it."""

    index: int
    parameters: dict
    solution: object = None
    error: GranulexError | None = None
    warnings: tuple = ()  # every warning of the case (closure validity, tolerance), once each

    @property
    def status(self) -> str:
        return "solved" if self.solution is not None else type(self.error).__name__

    def __repr__(self):
        inputs = ", ".join(f"{k} = {v!r}" for k, v in self.parameters.items())
        outcome = repr(self.solution) if self.solution is not None else f"{self.status}: {self.error}"
        return f"Case({self.index}: {inputs} -> {outcome})"

    def row(self) -> dict:
        """The case as one flat row: the swept inputs, the status, and what the solution gives."""
        row = {"case": self.index, **self.parameters, "status": self.status,
               "message": "" if self.error is None else str(self.error), "warnings": "; ".join(self.warnings)}
        sol = self.solution
        if sol is not None:
            row.update(start=sol.provenance.get("start", "fresh"), residual=sol.residual, error_estimate=sol.error,
                       nu_bar=sol.nu_bar,
                       u_over_U_min=float(np.min(sol.u_over_U)), u_over_U_max=float(np.max(sol.u_over_U)),
                       sqrtT_over_U_min=float(np.min(sol.sqrtT_over_U)),
                       sqrtT_over_U_max=float(np.max(sol.sqrtT_over_U)),
                       nu_min=float(np.min(sol.nu)), nu_max=float(np.max(sol.nu)), wall_time_s=sol.wall_time_s)
            for w in sol.walls:
                row[f"slip_over_U:{w['name']}"] = w["slip_over_U"]
        elif hasattr(self.error, "final_residual"):
            row["residual"] = self.error.final_residual
        return row


@define(frozen=True, repr=False)
class SweepResult:
    """The cases of a sweep, in order: ``len(result)``, ``result[k]``, ``for case in result``."""

    source: str
    keys: tuple
    cases: tuple

    def __len__(self):
        return len(self.cases)

    def __iter__(self):
        return iter(self.cases)

    def __getitem__(self, k):
        return self.cases[k]

    def __repr__(self):
        return (f"SweepResult({self.source!r} over {', '.join(self.keys)}: {len(self.solved)} of {len(self)} cases "
                "solved)")

    @property
    def solved(self) -> list:
        return [c for c in self.cases if c.solution is not None]

    @property
    def failed(self) -> list:
        return [c for c in self.cases if c.solution is None]

    def table(self) -> list[dict]:
        return [c.row() for c in self.cases]

    def to_xarray(self):
        """The sweep as an ``xarray.Dataset`` over ``case``: the swept inputs as coordinates, the
        status and message of every case, the scalars of each solved case (missing, NaN, for a
        failed one), and the solved cases' profiles over (case, node) when they share a grid.
        Needs the optional extra ``xarray``."""
        from ..io.solution import _xarray

        xr = _xarray()
        rows = self.table()
        coords = {"case": [c.index for c in self.cases],
                  **{k: ("case", [str(c.parameters[k]) for c in self.cases]) for k in self.keys}}
        data = {"status": ("case", [c.status for c in self.cases]), "message": ("case", [r["message"] for r in rows])}
        scalars = sorted({k for r in rows for k, v in r.items() if isinstance(v, float) and k not in self.keys})
        for key in scalars:
            data[key] = ("case", [float(r.get(key, np.nan)) for r in rows])
        grids = {len(c.solution.y_over_H) for c in self.solved}
        if len(grids) == 1:
            n = grids.pop()
            first = self.solved[0].solution
            units = first.units()
            for key in first.columns():
                values = np.full((len(self), n), np.nan)
                for i, c in enumerate(self.cases):
                    if c.solution is not None:
                        values[i] = c.solution.columns()[key]
                data[key] = (("case", "node"), values, {"units": units[key]})
        return xr.Dataset(data, coords=coords, attrs={"source": self.source, "swept": ", ".join(self.keys)})

    def write(self, directory, profiles: bool = True) -> Path:
        """sweep.csv (one row per case, failures included), sweep.json (the rows and each
        failure's residual history) and, with ``profiles``, case_<k>/ (profiles.csv,
        summary.json) for every solved case and sweep.png, their profiles over one another."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        rows = self.table()
        columns = list(dict.fromkeys(k for r in rows for k in r))
        with open(out / "sweep.csv", "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=columns)
            writer.writeheader()
            writer.writerows(rows)
        doc = {"source": self.source, "swept": list(self.keys), "cases": rows,
               "residual_histories": {c.index: list(getattr(c.error, "residual_history", []))
                                      for c in self.failed}}
        (out / "sweep.json").write_text(json.dumps(doc, indent=2, default=str))
        if profiles and self.solved:
            for c in steps(self.solved, "write", label=lambda c: f"case_{c.index}"):
                c.solution.write(out / f"case_{c.index}", plot=False)
            plot_cases([c.solution for c in self.solved], [_inputs(c.parameters) for c in self.solved],
                       f"{self.source}: sweep over {', '.join(self.keys)}", out / "sweep.png")
        return out / "sweep.csv"


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by Ctrl-C; its message says how many cases are saved, ``checkpoint``
    where (None without one)."""

    def __init__(self, message: str, checkpoint):
        super().__init__(message)
        self.checkpoint = checkpoint


def sweep(scene, changes: dict, paired: bool = False, *, executor: str = "processes", workers: int | None = None,
          scheduler: str | None = None, checkpoint=None, warm_start: bool = False, **solve_kwargs) -> SweepResult:
    """Solve ``scene`` (a bundled example name, a scene file, or a scene table) for every
    combination of the values in ``changes`` ({dotted key: [values]}); ``paired`` takes the
    k-th value of every key together instead of all combinations.

    ``executor`` "serial", "processes" (default) or "dask"; ``workers`` the number of
    processes (default: one per core, at most one per case) or of LocalCluster workers;
    ``scheduler`` the address of a running Dask scheduler ("tcp://HOST:PORT", implies
    "dask"); ``checkpoint`` a directory that keeps every finished case (see the module notes);
    ``warm_start`` True starts each case from its neighbour's solution (see the module notes;
    default False: every case from the default first guess, as :func:`granulex.solve` alone).
    ``solve_kwargs`` go to :func:`granulex.solve` (e.g. n, rtol)."""
    if isinstance(scene, dict):
        table, source = scene, "table"
    elif isinstance(scene, Scene):
        raise SceneError("scene", scene.source, "a scene name, a scene file or a scene table (a built Scene "
                                                "cannot be varied key by key)")
    else:
        table, source = scene_table(scene)
    return _sweep(table, source, changes, paired, executor, workers, scheduler, checkpoint, warm_start, solve_kwargs)


def resume(directory, *, executor: str = "processes", workers: int | None = None,
           scheduler: str | None = None) -> SweepResult:
    """Finish the sweep checkpointed in ``directory``: its finished cases are loaded, only the
    missing ones are computed, with the warm-start setting the sweep was started with."""
    path = Path(directory) / DEFINITION
    if not path.is_file():
        raise OptionError("checkpoint", str(directory), f"a directory holding a sweep checkpoint ({DEFINITION})")
    saved = json.loads(path.read_text())["sweep"]
    return _sweep(saved["table"], saved["source"], saved["changes"], saved["paired"], executor, workers, scheduler,
                  directory, saved.get("warm_start", False), saved["solve"])  # older checkpoints: fresh starts


def _sweep(table, source, changes, paired, executor, workers, scheduler, checkpoint, warm_start,
           solve_kwargs) -> SweepResult:
    keys, combos = _combinations(changes, paired)
    if not isinstance(warm_start, bool):
        raise OptionError("warm_start", warm_start, "True or False (start each case from its neighbour's solution)")
    executor = "dask" if scheduler is not None and executor == "processes" else executor
    # warm_start is recorded only when on, so that a checkpoint written before it existed resumes
    definition = dict(source=source, table=table, changes=changes, paired=paired, solve=solve_kwargs,
                      **({"warm_start": True} if warm_start else {}))
    store = _Checkpoint(checkpoint, definition) if checkpoint is not None else None
    cases = store.finished(len(combos)) if store else {}
    pending = [(k, dict(zip(keys, combo))) for k, combo in enumerate(combos) if k not in cases]
    run = _executor(executor, workers, scheduler, len(pending))
    if cases:
        note(f"resuming {checkpoint}: {len(cases)} of {len(combos)} cases finished, {len(pending)} to compute")
    solve_case = functools.partial(_solve_case, table, source, solve_kwargs)
    starts = _Starts(neighbours(combos) if warm_start else [None] * len(combos), cases)
    with Progress(len(combos), "sweep", done=len(cases)) as progress:
        try:
            for case in run(solve_case, pending, starts):
                cases[case.index] = case
                if store:
                    store.save(case)
                progress.advance(f"case {case.index}: {_inputs(case.parameters)}: {case.status}")
        except KeyboardInterrupt:
            saved = f"; the {len(cases)} finished are saved in {checkpoint}" if store else ""
            raise SweepInterrupted(f"{len(cases)} of {len(combos)} cases finished{saved}", checkpoint) from None
    ordered = tuple(cases[k] for k in range(len(combos)))
    if all(isinstance(c.error, InputError) for c in ordered):
        raise ordered[0].error
    return SweepResult(source, keys, ordered)


def _combinations(changes, paired):
    if not changes:
        raise SceneError("changes", changes, "at least one dotted scene key with a list of values")
    keys = tuple(changes)
    values = []
    for key in keys:
        v = changes[key]
        if not isinstance(v, (list, tuple)) or not v:
            raise SceneError(key, v, "a non-empty list of values to sweep")
        values.append(list(v))
    if not paired:
        return keys, list(itertools.product(*values))
    if len({len(v) for v in values}) != 1:
        raise SceneError(keys[-1], values[-1], f"as many values as {keys[0]} ({len(values[0])}) for a paired sweep")
    return keys, list(zip(*values))


def neighbours(combos: list) -> list:
    """For each case, the earlier case it warm-starts from (None for the first): the one whose
    swept values differ from its own in the fewest keys, the latest of those. Along one key
    that is the previous value; in a grid, the previous value of the fastest key that changed."""
    if not combos:
        return []
    codes = []  # each key's values coded by their repr (a value may be a list)
    for column in zip(*combos):
        texts = [repr(v) for v in column]
        number = {text: i for i, text in enumerate(dict.fromkeys(texts))}
        codes.append([number[text] for text in texts])
    codes = np.array(codes).T
    out = [None]
    for k in range(1, len(combos)):
        differ = np.count_nonzero(codes[:k] != codes[k], axis=1)
        out.append(int(np.flatnonzero(differ == differ.min())[-1]))
    return out


class _Starts:
    """Which finished case's solution each case starts from: its neighbour's, or when that did
    not solve, its neighbour's start, and so on (None: the default first guess). ``cases``
    are the finished cases by index, filled in as they finish."""

    def __init__(self, neighbour: list, cases: dict):
        self.neighbour, self.cases = neighbour, cases

    def _origin(self, index):
        """(ready, the solution to start from): not ready while a case on the way is unfinished."""
        j = self.neighbour[index]
        while j is not None:
            if j not in self.cases:
                return False, None
            if self.cases[j].solution is not None:
                return True, self.cases[j].solution
            j = self.neighbour[j]
        return True, None

    def ready(self, index) -> bool:
        return self._origin(index)[0]

    def initial(self, index):
        return self._origin(index)[1]


def _inputs(parameters: dict) -> str:
    return ", ".join(f"{key} = {value}" for key, value in parameters.items())


def _solve_case(table, source, solve_kwargs, index, parameters, initial=None) -> Case:
    """One case, wherever it runs: every way it can end is a Case, with the warnings it raised
    (kept in the case rather than printed by whichever process ran it); ``initial`` the
    neighbour's solution to warm-start from (or None)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)  # ClosureValidityWarning among them, once per case
        try:
            built = Scene.from_dict(with_changes(table, parameters), source=f"{source} case {index}")
            sol = solve(built, initial=initial, **solve_kwargs)
        except GranulexError as err:  # bad input, no convergence: a result of the case
            return Case(index, parameters, error=err, warnings=_messages(caught))
        except Exception as err:  # a bug shows in this case's row; the other cases go on
            return Case(index, parameters, error=_crash(err, "raised"), warnings=_messages(caught))
    return Case(index, parameters, solution=sol, warnings=_messages(caught, sol.warnings))


def _messages(caught, first=()) -> tuple:
    return tuple(dict.fromkeys([*first, *(str(w.message) for w in caught)]))


def _crash(err: BaseException, how: str) -> CaseCrash:
    return CaseCrash(f"the case {how} {type(err).__name__}: {err}",
                     "".join(traceback.format_exception(type(err), err, err.__traceback__)))


# ------------------------------------------------------------------ executors
def _executor(name, workers, scheduler, n_pending):
    """The function running the pending cases with the named executor, checked now (before
    any case runs): ``run(solve_case, pending, starts)`` yields each Case as it finishes,
    submitting a case once the case it starts from has finished (see :class:`_Starts`)."""
    if name not in EXECUTORS:
        raise OptionError("executor", name, f"one of {', '.join(EXECUTORS)}{suggestion(name, EXECUTORS)}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise OptionError("workers", workers, "a whole number of workers >= 1")
    if scheduler is not None and name != "dask":
        raise OptionError("scheduler", scheduler, f"no scheduler with executor = {name!r} (a scheduler is Dask's)")
    if scheduler is not None and workers is not None:
        raise OptionError("workers", workers, "no worker count with a scheduler (its cluster has its workers)")
    count = max(1, min(workers or _cores(), n_pending))
    if name == "serial" or (name == "processes" and count == 1):
        return _run_serial
    if name == "processes":
        return functools.partial(_run_processes, count)
    try:
        import distributed
    except ImportError:
        raise OptionError("executor", "dask", 'Dask installed: pip install "granulex[dask]"') from None
    return functools.partial(_run_dask, distributed, scheduler, workers or _cores())


def _cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def _run_serial(solve_case, pending, starts):
    for index, parameters in pending:  # in order: a case's neighbour is an earlier one
        yield solve_case(index, parameters, starts.initial(index))


def _ready(waiting: dict, starts) -> list:
    """The waiting cases ({index: args}) whose start is known, taken off ``waiting``, in order."""
    ready = [index for index in waiting if starts.ready(index)]
    return [waiting.pop(index) for index in ready]


def _run_processes(workers, solve_case, pending, starts):
    """The cases on a pool of ``workers`` processes. A worker that dies (killed, out of memory)
    breaks the pool and loses the cases it was running and queuing; those are run again, in
    order, each alone in a process of its own, so that only a case that itself kills its
    process is a crash."""
    lost = []
    for case, args in _pooled(workers, solve_case, pending, starts):
        if case is None:
            lost.append(args)
        else:
            yield case
    for index, parameters in sorted(lost, key=lambda args: args[0]):
        for case, _ in _pooled(1, solve_case, [(index, parameters)], starts):
            yield case or Case(index, parameters, error=CaseCrash("the process solving the case died"))


def _pooled(workers, solve_case, pending, starts):
    """(Case, args) as each finishes on a fresh pool, (None, args) for a case its broken pool
    lost or never started."""
    # fork, where there is one, so that workers see what this session registered at run time
    methods = multiprocessing.get_all_start_methods()
    pool = ProcessPoolExecutor(max_workers=workers,
                               mp_context=multiprocessing.get_context("fork" if "fork" in methods else None))
    waiting, futures, broken = {args[0]: args for args in pending}, {}, False
    try:
        while futures or (waiting and not broken):
            if not broken:
                for args in _ready(waiting, starts):
                    try:
                        futures[pool.submit(solve_case, *args, starts.initial(args[0]))] = args
                    except BrokenProcessPool:
                        broken = True
                        waiting[args[0]] = args
            if not futures:
                break
            done, _ = wait(futures, return_when=FIRST_COMPLETED)
            for future in sorted(done, key=lambda f: futures[f][0]):
                args = futures.pop(future)
                try:
                    yield future.result(), args
                except BrokenProcessPool:
                    broken = True
                    yield None, args
                except Exception as err:  # the case's result could not come back (e.g. it does not pickle)
                    yield Case(*args, error=_crash(err, "was lost:")), args
        for args in waiting.values():
            yield None, args
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _run_dask(distributed, scheduler, workers, solve_case, pending, starts):
    if scheduler is None:
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
    else:
        cluster = None
    try:
        client = distributed.Client(scheduler or cluster, timeout="20s")
    except OSError as err:
        raise OptionError("scheduler", scheduler, f"the address of a running Dask scheduler ({err})") from None
    try:
        waiting, futures = {args[0]: args for args in pending}, {}
        finished = distributed.as_completed()

        def submit_ready():
            for args in _ready(waiting, starts):
                future = client.submit(solve_case, *args, starts.initial(args[0]), pure=False)
                futures[future] = args
                finished.add(future)

        submit_ready()
        for future in finished:  # Dask itself reruns the cases of a worker that died
            try:
                yield future.result()
            except Exception as err:  # KilledWorker: the case killed every worker it was given to
                yield Case(*futures[future], error=_crash(err, "was lost:"))
            submit_ready()  # the caller has recorded the case: the cases starting from it are ready
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


# ------------------------------------------------------------------ checkpoint
class _Checkpoint:
    """A directory keeping a sweep's finished cases: its definition (refusing a different sweep
    or another granulex version) and one pickle per finished case."""

    def __init__(self, directory, definition: dict):
        self.directory = Path(directory)
        if self.directory.exists() and not self.directory.is_dir():
            raise OptionError("checkpoint", str(directory), "a directory (it is a file)")
        try:
            self.text = json.dumps({"granulex": __version__, "sweep": definition}, indent=2, default=_plain)
        except TypeError as err:
            raise OptionError("checkpoint", str(directory), f"a sweep of scene-file values to checkpoint ({err})") \
                from None
        path = self.directory / DEFINITION
        self.defined = path.is_file()  # written with the first finished case
        if self.defined:
            saved, now = json.loads(path.read_text()), json.loads(self.text)
            if saved.get("granulex") != __version__:
                raise OptionError("checkpoint", str(directory), f"a checkpoint of granulex {__version__} (it was "
                                                                f"written by granulex {saved.get('granulex')})")
            keys = {**saved["sweep"], **now["sweep"]}
            differ = [k for k in keys if saved["sweep"].get(k) != now["sweep"].get(k)]
            if differ:
                raise OptionError("checkpoint", str(directory), "a directory holding this sweep's checkpoint (it "
                                                                f"holds a sweep that differs in {', '.join(differ)})")

    def finished(self, n_cases: int) -> dict:
        cases = {}
        for k in range(n_cases):
            path = self.directory / "checkpoint" / f"case_{k}.pkl"
            if path.is_file():
                try:
                    cases[k] = pickle.loads(path.read_bytes())
                except Exception:  # unreadable (a disk that filled up): computed again
                    note(f"{path} is unreadable: case {k} will be computed again")
        return cases

    def save(self, case: Case) -> None:
        if isinstance(case.error, CaseCrash):
            return
        folder = self.directory / "checkpoint"
        if not self.defined:
            folder.mkdir(parents=True, exist_ok=True)
            (self.directory / DEFINITION).write_text(self.text)
            self.defined = True
        path = folder / f"case_{case.index}.pkl"
        partial = path.with_suffix(".part")
        partial.write_bytes(pickle.dumps(case))
        os.replace(partial, path)  # atomic: a killed sweep leaves whole cases only


def _plain(value):
    """numpy numbers and arrays (np.linspace sweeps) as the JSON numbers and lists they are."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{value!r} is not a scene-file value")

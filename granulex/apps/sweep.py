"""Parameter sweeps: a scene solved at every combination of a few changed inputs.

``sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.1, 0.3, 0.5]})`` returns one
:class:`Case` per combination, in order. A case that is not a valid scene (a SceneError,
e.g. ν̄ ≥ ν_c) or that the solver cannot converge (a ConvergenceError, with its residual
history) is a row of the result like the solved ones: one failure never loses the rest of
a sweep. Only a sweep in which no case is a valid scene (a misspelt key) is an input
error, raised once.

Keys are dotted scene keys and values are written as in a scene file ("walls.top.velocity"
= ["0.5 m/s", "1 m/s"]), so pint checks every value's units where the scene is built.
"""

from __future__ import annotations

import csv
import itertools
import json
from pathlib import Path

import numpy as np
from attrs import define

from ..core.errors import GranulexError, SceneError
from ..core.tables import with_changes
from ..io.api import solve
from ..io.scene import Scene, scene_table
from .progress import steps


@define(frozen=True, repr=False)
class Case:
    """One combination of the swept inputs: the solution, or the error that ended it."""

    index: int
    parameters: dict
    solution: object = None
    error: GranulexError | None = None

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
               "message": "" if self.error is None else str(self.error)}
        sol = self.solution
        if sol is not None:
            row.update(residual=sol.residual, error_estimate=sol.error, nu_bar=sol.nu_bar,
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
        failure's residual history) and, with ``profiles``, case_<k>/ for every solved case."""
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
        if profiles:
            for c in self.solved:
                c.solution.write(out / f"case_{c.index}")
        return out / "sweep.csv"


def sweep(scene, changes: dict, paired: bool = False, **solve_kwargs) -> SweepResult:
    """Solve ``scene`` (a bundled example name, a scene file, or a scene table) for every
    combination of the values in ``changes`` ({dotted key: [values]}); ``paired`` takes the
    k-th value of every key together instead of all combinations. ``solve_kwargs`` go to
    :func:`granulex.solve` (e.g. n, rtol)."""
    if isinstance(scene, dict):
        table, source = scene, "table"
    elif isinstance(scene, Scene):
        raise SceneError("scene", scene.source, "a scene name, a scene file or a scene table (a built Scene "
                                                "cannot be varied key by key)")
    else:
        table, source = scene_table(scene)
    if not changes:
        raise SceneError("changes", changes, "at least one dotted scene key with a list of values")
    keys = tuple(changes)
    values = []
    for key in keys:
        v = changes[key]
        if not isinstance(v, (list, tuple)) or not v:
            raise SceneError(key, v, "a non-empty list of values to sweep")
        values.append(list(v))
    if paired:
        if len({len(v) for v in values}) != 1:
            raise SceneError(keys[-1], values[-1], f"as many values as {keys[0]} ({len(values[0])}) for a paired sweep")
        combos = list(zip(*values))
    else:
        combos = list(itertools.product(*values))
    cases, first_scene_error = [], None
    label = lambda kc: ", ".join(f"{key} = {value}" for key, value in zip(keys, kc[1]))  # noqa: E731
    for k, combo in steps(list(enumerate(combos)), "sweep", label=label):
        parameters = dict(zip(keys, combo))
        try:
            built = Scene.from_dict(with_changes(table, parameters), source=f"{source} case {k}")
            sol = solve(built, **solve_kwargs)
        except SceneError as err:
            first_scene_error = first_scene_error or err
            cases.append(Case(k, parameters, error=err))
        except GranulexError as err:  # ConvergenceError and the solver's other typed errors
            cases.append(Case(k, parameters, error=err))
        else:
            cases.append(Case(k, parameters, solution=sol))
    if all(isinstance(c.error, SceneError) for c in cases):
        raise first_scene_error
    return SweepResult(source, keys, tuple(cases))

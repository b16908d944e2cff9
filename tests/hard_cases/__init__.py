"""Hard cases of the accuracy issue (items 6-7): a table of scenes (cases.toml) at the
edges of the model's range, the generator that turns a row into a scene, and the contract
every scene must meet (shared with tests/integration/test_properties.py).

The contract: ``granulex.solve(scene)`` either returns a solution with residual ≤ the
scene's tolerance (1e-10), finite fields, √T > 0 and 0 < ν < ν_c everywhere, ν̄ equal to
the target to 1e-10 and an energy budget that closes to 1e-8; or it raises
:class:`granulex.ConvergenceError` with a non-empty residual history of finite values and
a hint naming a likely cause. Never NaN or inf, never another exception type.
"""

from __future__ import annotations

import math
import time
import tomllib
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import granulex
from granulex.core.errors import ConvergenceError
from granulex.core.tables import with_changes
from granulex.io.examples import example_text
from granulex.io.scene import Scene

CASES_FILE = Path(__file__).with_name("cases.toml")
NU_C = 0.64
RESIDUAL_TOL = 1e-10
NU_BAR_TOL = 1e-10
BUDGET_TOL = 1e-8
# The solver's last-resort hint restates the failure instead of naming a cause
# (granulex/solvers/diagnose.py::diagnose); the contract asks for a likely cause.
GENERIC_HINTS = ("Newton stalled; continuation did not reach the scene",)


@dataclass(frozen=True)
class Case:
    name: str
    group: str
    tests: str
    base: str
    set: dict
    unset: tuple
    slow: bool = False
    xfail: str = ""

    def scene_dict(self) -> dict:
        """The scene of this case as a plain dict (what a TOML scene file holds)."""
        base = tomllib.loads(example_text(self.base))
        return with_changes(base, {"title": f"hard case {self.name}: {self.tests}", **self.set}, self.unset)

    def scene(self) -> Scene:
        return Scene.from_dict(self.scene_dict(), source=f"{CASES_FILE.name}:{self.name}")


def load_cases(path=CASES_FILE) -> dict[str, Case]:
    raw = tomllib.loads(Path(path).read_text())["case"]
    allowed = {"group", "tests", "base", "set", "unset", "slow", "xfail"}
    cases = {}
    for name, row in raw.items():
        unknown = set(row) - allowed
        if unknown:
            raise ValueError(f"{path}: case {name}: unknown keys {sorted(unknown)}")
        cases[name] = Case(name, row["group"], row["tests"], row["base"], dict(row.get("set", {})),
                           tuple(row.get("unset", ())), bool(row.get("slow", False)), str(row.get("xfail", "")))
    return cases


# ------------------------------------------------------------------ the contract
@dataclass
class Outcome:
    """What one solve did, and every way it broke the contract (``violations``)."""

    kind: str  # "solved", "convergence_error" or "other_exception"
    wall_time_s: float
    solution: object = None
    error: BaseException | None = None
    traceback: str = ""
    violations: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.violations

    @property
    def iterations(self):
        if self.solution is not None:
            return self.solution.iterations
        if isinstance(self.error, ConvergenceError):
            return len(self.error.residual_history) - 1
        return None

    @property
    def continuation(self) -> bool:
        return bool(self.solution is not None and self.solution.continuation_path)

    @property
    def label(self) -> str:
        if self.kind == "solved":
            return "solved (continuation)" if self.continuation else "solved"
        if self.kind == "convergence_error":
            return "ConvergenceError"
        return type(self.error).__name__

    def describe(self) -> str:
        head = f"{self.label} in {self.wall_time_s:.2f} s"
        if self.error is not None:
            head += f": {self.error}"
        if self.violations:
            head += "\ncontract broken:\n  - " + "\n  - ".join(self.violations)
            if self.traceback:
                head += "\n" + self.traceback
        return head


def _finite(x) -> bool:
    return bool(np.all(np.isfinite(np.asarray(x, dtype=float))))


def solution_violations(sol, nu_bar_target: float, tol: float = RESIDUAL_TOL) -> list[str]:
    """Every way a returned solution breaks the contract (empty list: none)."""
    out = []
    fields = {"u_over_U": sol.u_over_U, "sqrtT_over_U": sol.sqrtT_over_U, "nu": sol.nu, "pressure": sol.pressure}
    for key, arr in fields.items():
        if not _finite(arr):
            out.append(f"{key} is not finite")
    if not (math.isfinite(sol.residual) and sol.residual <= tol):
        out.append(f"residual {sol.residual:.3e} > {tol:.0e}")
    if not np.all(sol.sqrtT_over_U > 0):
        out.append(f"min √T/U = {np.min(sol.sqrtT_over_U):.3e} is not > 0")
    if not np.all((sol.nu > 0) & (sol.nu < NU_C)):
        out.append(f"ν spans [{np.min(sol.nu):.6f}, {np.max(sol.nu):.6f}], not inside (0, {NU_C})")
    if not abs(sol.nu_bar - nu_bar_target) <= NU_BAR_TOL:
        out.append(f"ν̄ = {sol.nu_bar!r} differs from the target {nu_bar_target!r} by more than {NU_BAR_TOL:.0e}")
    if not abs(sol.nu_bar_target - nu_bar_target) <= 1e-15:
        out.append(f"solution.nu_bar_target = {sol.nu_bar_target!r} is not the scene's {nu_bar_target!r}")
    if not _finite(list(sol.energy_budget.values())):
        out.append(f"energy budget is not finite: {sol.energy_budget}")
    elif not sol.budget_closure < BUDGET_TOL:
        out.append(f"energy budget closure {sol.budget_closure:.3e} ≥ {BUDGET_TOL:.0e}")
    for w in sol.walls:
        if not _finite([w["slip_over_U"], w["stress_ratio"], w["energy_flux"]]):
            out.append(f"wall {w['name']}: non-finite wall quantities {w}")
    return out


def error_violations(err: ConvergenceError) -> list[str]:
    out = []
    hist = err.residual_history
    if not hist:
        out.append("ConvergenceError with an empty residual_history")
    elif not _finite(hist):
        out.append(f"ConvergenceError residual_history holds non-finite values: {hist}")
    if not err.hint:
        out.append(f"ConvergenceError without a hint: {err}")
    elif err.hint in GENERIC_HINTS:
        out.append(f"ConvergenceError names no likely cause, only the fallback hint {err.hint!r}")
    elif err.hint not in str(err):
        out.append("the hint is not part of the message")
    return out


def target_nu_bar(scene: Scene) -> float:
    from granulex.io.convert import problem_from_scene

    if scene.flow.mean_volume_fraction is not None:
        return scene.flow.mean_volume_fraction
    return problem_from_scene(scene).nu_bar


def check_scene(scene: Scene, **solve_kwargs) -> Outcome:
    """Solve ``scene`` and judge the result against the contract."""
    target = target_nu_bar(scene)
    tol = solve_kwargs.get("tol") or scene.solver.tolerance
    t0 = time.perf_counter()
    try:
        with np.errstate(all="ignore"):
            sol = granulex.solve(scene, **solve_kwargs)
    except ConvergenceError as err:
        out = Outcome("convergence_error", time.perf_counter() - t0, error=err)
        out.violations = error_violations(err)
        return out
    except Exception as err:  # noqa: BLE001 - any other type breaks the contract
        out = Outcome("other_exception", time.perf_counter() - t0, error=err, traceback=traceback.format_exc())
        out.violations = [f"raised {type(err).__name__}: {err}"]
        return out
    out = Outcome("solved", time.perf_counter() - t0, solution=sol)
    out.violations = solution_violations(sol, target, tol)
    return out

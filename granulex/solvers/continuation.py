"""Continuation: reaching a hard problem from an easier one.

* :class:`Route` — a path of problems λ ∈ [0, 1] from an easy problem to the scene's, in
  named parameters; :func:`follow` walks it by natural-parameter continuation with step
  control, and switches to pseudo-arclength continuation (:func:`arclength`) where the
  branch folds.
* :func:`homotopy` — follows a model's own homotopy (``model.continuation_parameters()``,
  e.g. a binary mixture's segregation and load switched on together) from its first guess.
* :class:`Continuation` — a registered solution strategy (entry-point group
  ``granulex.continuations``), named by ``solver.continuation``. "auto" (here) continues in
  the base flow's parameters that make scenes hard; physics packs add their own (the gas
  pack's "stokes").
"""

from __future__ import annotations

import abc
from typing import Callable, ClassVar

import numpy as np
from attrs import define

from ..core.errors import ConvergenceError
from .diagnose import diagnose
from .newton import MAX_LOG_STEP, newton, newton_with_restarts, pseudo_transient

CONTINUATION_MAX_STEPS = 60
CONTINUATION_MAX_JUMP = 1.0  # largest change of ln T or ln P accepted in one continuation step
ARCLENGTH_MAX_STEPS = 30
CORRECTOR_ITERATIONS = 12


@define(frozen=True)
class Attempt:
    """One solve on one grid, as a strategy sees it: the problem, the model class and grid,
    Newton's tolerance and iteration limit, the continuation path being recorded, the first
    guess of a model (its warm start and homotopies included), and the default solve of
    another problem on the same grid (returns (model, z, residual history, path))."""

    problem: object
    model_cls: type
    grid: tuple
    tol: float
    max_iter: int
    path: list
    first_guess: Callable
    solve: Callable

    def model(self, problem):
        return self.model_cls(problem, *self.grid)


class Continuation(abc.ABC):
    """A solution strategy. ``first``: it solves the problem itself, instead of the default
    pipeline (Newton from the first guess, restarts, pseudo-transient continuation, then
    "auto" continuation, then the rescues); ``rescue_order``: not None for a strategy the
    default pipeline tries, in that order, when all else failed on a problem it
    :meth:`applies` to."""

    name: ClassVar[str] = ""
    first: ClassVar[bool] = True
    rescue_order: ClassVar[int | None] = None

    @classmethod
    def check(cls, problem) -> None:
        """Raise SceneError if the strategy cannot be asked for on ``problem``."""

    @classmethod
    def applies(cls, problem) -> bool:
        return True

    @abc.abstractmethod
    def solve(self, attempt: Attempt):
        """(z, residual history) of the problem, or a ConvergenceError."""

    def rescue(self, attempt: Attempt):
        """(z, residual history) when the default pipeline failed, None if there is nothing to
        start from, or a ConvergenceError."""
        return None


# ------------------------------------------------------------------ routes of problems
def blend(easy, target, lam, reciprocal: bool = False):
    if isinstance(easy, tuple):
        return tuple(e + lam * (t - e) for e, t in zip(easy, target))
    if reciprocal:  # linear in 1/p (e.g. St: the gas viscosity and density scale together)
        return 1.0 / (1.0 / easy + lam * (1.0 / target - 1.0 / easy))
    return easy + lam * (target - easy)


@define(frozen=True)
class Route:
    """Problems from ``easy`` (λ = 0) to ``target`` (λ = 1) values of named parameters:
    ``apply(problem, values)`` sets them, ``describe(problem)`` is what the recorded path
    shows of a problem on the route, ``reciprocal`` names the parameters blended in 1/p."""

    problem: object
    easy: dict
    target: dict
    apply: Callable
    describe: Callable
    reciprocal: tuple = ()

    @property
    def moving(self) -> set:
        return {k for k in self.easy if self.easy[k] != self.target[k]}

    def at(self, lam: float):
        return self.apply(self.problem, {k: blend(self.easy[k], self.target[k], lam, k in self.reciprocal)
                                         for k in self.moving})


def jump(model, z_new, z_old) -> float:
    """The largest change of ln T or ln P between two states: a step that moves a state by
    more than CONTINUATION_MAX_JUMP is not trusted to stay on the branch (Newton from a warm
    start converges to whichever steady state attracts it, e.g. another branch past the end
    of this one)."""
    return float(np.max(np.abs((z_new - z_old)[model.log_unknowns])))


def follow(route: Route, attempt: Attempt, z, hist):
    """Natural-parameter continuation along ``route``, λ: 0 → 1, from the converged state z
    (residual history ``hist``) of the problem at λ = 0, with step control (grow after
    success, halve after failure); records the path it took in ``attempt.path``."""
    tol, max_iter, path = attempt.tol, attempt.max_iter, attempt.path

    def at(lam):
        return attempt.model(route.at(lam))

    def record(lam, pb, hist):
        path.append({"lambda": lam, **route.describe(pb), "iterations": len(hist) - 1})

    model = at(0.0)
    record(0.0, model.problem, hist)
    lam, step, previous = 0.0, 0.25, None
    for _ in range(CONTINUATION_MAX_STEPS):
        if lam >= 1.0:
            break
        trial_lam = min(1.0, lam + step)
        trial_model = at(trial_lam)
        try:
            z_new, hist = newton(trial_model, z, tol, max_iter)
            if jump(trial_model, z_new, z) > CONTINUATION_MAX_JUMP:
                # converged far from the last state: Newton left the branch (or it bends sharply)
                raise ConvergenceError("the continuation step jumped", hist)
        except ConvergenceError as err:
            step *= 0.5
            if step < 1e-3:
                if previous is not None:
                    # natural continuation stalls at a fold: follow the branch by arclength
                    return arclength(at, previous, (z, lam), tol, max_iter, path, record)
                raise ConvergenceError(f"continuation stalled at λ = {lam:.4f}", err.residual_history,
                                       diagnose(trial_model, err.last_iterate if err.last_iterate is not None
                                                else z), last_iterate=err.last_iterate) from None
            continue
        previous = (z, lam)
        lam, z, model = trial_lam, z_new, trial_model
        record(lam, model.problem, hist)
        step = min(0.5, step * 1.5)
    if lam < 1.0:
        raise ConvergenceError(f"continuation made too little progress (λ = {lam:.4f} after "
                               f"{CONTINUATION_MAX_STEPS} steps)", hist, diagnose(model, z), last_iterate=z)
    return z, hist


def arclength(at, first, second, tol: float, max_iter: int, path: list, record):
    """Pseudo-arclength continuation in λ from two converged points (z, λ): secant
    predictor, Newton corrector on R(z, λ) = 0 with the hyperplane constraint
    t·(y − y_pred) = 0 (bordered solve with the model's factorisation), step control. It
    follows the branch through a fold; if the branch turns back before λ = 1, the scene
    has no steady state on it, and the error says where the fold is."""
    (z0, l0), (z1, l1) = first, second
    scale = max(float(np.linalg.norm(z1 - z0)), 1e-12) / max(abs(l1 - l0), 1e-12)  # weights λ like z
    ds = float(np.hypot(np.linalg.norm(z1 - z0), scale * (l1 - l0)))
    history: list = []
    turning = None
    for _ in range(ARCLENGTH_MAX_STEPS):
        dz, dl = z1 - z0, scale * (l1 - l0)
        norm = float(np.hypot(np.linalg.norm(dz), dl))
        tz, tl = dz / norm, dl / norm
        z, lam = z1 + ds * tz, l1 + ds * tl / scale
        ok = False
        for _ in range(CORRECTOR_ITERATIONS):
            model = at(lam)
            with np.errstate(all="ignore"):
                R = model.residual(z)
            if not np.all(np.isfinite(R)):
                break
            N = tz @ (z - z1) + tl * scale * (lam - l1) - ds
            history.append(float(np.max(np.abs(R))))
            if history[-1] <= tol and abs(N) <= 1e-10 * max(ds, 1.0):
                ok = True
                break
            delta = 1e-7
            try:
                with np.errstate(all="ignore"):
                    R_l = (at(lam + delta).residual(z) - R) / delta
                    solve = model.linearise(z)
                    a, b = solve(R), solve(R_l)
            except (np.linalg.LinAlgError, ValueError, RuntimeError):
                break
            dlam = (tz @ a - N) / (tl * scale - tz @ b)
            step_z = -a - b * dlam
            if not (np.all(np.isfinite(step_z)) and np.isfinite(dlam)):
                break
            biggest = np.max(np.abs(step_z[model.log_unknowns]))
            damp = min(1.0, MAX_LOG_STEP / biggest) if biggest > 0 else 1.0
            z, lam = z + damp * step_z, lam + damp * dlam
        if not ok or jump(model, z, z1) > CONTINUATION_MAX_JUMP:
            ds *= 0.5
            if ds < 1e-6:
                break
            continue
        z0, l0, z1, l1 = z1, l1, z, lam
        record(lam, model.problem, history[-1:])
        path[-1]["arclength"] = True
        if l1 < l0 and turning is None:
            turning = l0  # the branch turns back: a fold at about λ = l0
        if turning is not None and l1 < turning - 0.05:
            break
        if l1 >= 1.0:
            final = at(1.0)
            z_final, hist = newton(final, z1 + (z1 - z0) * (1.0 - l1) / (l1 - l0), tol, max_iter)
            record(1.0, final.problem, hist)
            return z_final, hist
        ds = min(ds * 1.5, 4.0 * ds)
    with np.errstate(all="ignore"):  # end the record with the scene's own residual at the last state
        history.append(float(np.max(np.abs(at(1.0).residual(z1)))))
    if turning is not None:
        hint = (f"the solution branch folds back at {describe_lambda(path, turning)} on the way from an easier "
                "scene: no steady state on this branch beyond the fold")
        raise ConvergenceError("the solution branch folds before reaching the scene", history or [float("nan")],
                               hint, last_iterate=z1)
    raise ConvergenceError("arclength continuation did not reach the scene", history or [float("nan")],
                           diagnose(at(l1), z1), last_iterate=z1)


def describe_lambda(path, lam) -> str:
    near = min((p for p in path if "lambda" in p), key=lambda p: abs(p["lambda"] - lam), default=None)
    if near is None:
        return ""

    def show(v):
        return "(" + ", ".join(f"{x:.4g}" for x in v) + ")" if isinstance(v, tuple) else f"{v:.4g}"

    return ", ".join(f"{k} = {show(v)}" for k, v in near.items() if k not in ("lambda", "iterations", "arclength"))


# ------------------------------------------------------------------ a model's own homotopies
def homotopy(parameter, z):
    """Follow a model's :class:`~granulex.models.base.ContinuationParameter` s: 0 → 1 from z
    with step control; returns the state at s = 1, or the last converged one (the solve goes
    on from it) unless ``parameter.on_stall`` raises the error that names the cause."""
    s_done, step, history = None, parameter.first_step, []
    while s_done is None or s_done < 1.0:
        s = 0.0 if s_done is None else min(1.0, s_done + step)
        try:
            z, hist = newton(parameter.at(s), z, parameter.tolerance, parameter.max_iterations)
        except ConvergenceError as err:
            history += err.residual_history
            step *= 0.5
            if s_done is None or step < parameter.min_step:
                break
            continue
        history += hist
        s_done, step = s, min(0.5, 1.5 * step)
    if s_done is not None and s_done < 1.0 and parameter.on_stall is not None:
        parameter.on_stall(parameter.at(1.0), z, s_done, history)
    return z


# ------------------------------------------------------------------ the "auto" strategy
EASY = {"Fr": 0.0, "nu_bar": (0.05, 0.35), "e_eff": 0.9, "H": 10.0}


class AutoContinuation(Continuation):
    """Continuation from an easier version of the problem, then by arclength through folds.

    The easier problem has no body force (unless it is the only drive), moderate loading,
    weak dissipation, a narrow gap, and in an annulus walls counter-moving at the scene's
    relative speed (the common rotation matters there, through the centripetal acceleration).
    Newton (or pseudo-transient continuation) solves the easy problem from the default guess;
    :func:`follow` takes it to the scene."""

    name = "auto"
    first = False

    @staticmethod
    def route(problem) -> Route:
        lo, hi = EASY["nu_bar"]
        a, b = problem.wall_speeds
        driven_by_walls = a != b
        easy = {"Fr": EASY["Fr"] if driven_by_walls else problem.Fr, "nu_bar": float(np.clip(problem.nu_bar, lo, hi)),
                "e_eff": max(problem.e_eff, EASY["e_eff"]), "H": min(problem.H, EASY["H"])}
        if problem.metric == "cylindrical" and driven_by_walls:
            easy["wall_speeds"] = (0.5 * (a - b), 0.5 * (b - a))
        target = {k: getattr(problem, k) for k in easy}
        moving = sorted(k for k in easy if easy[k] != target[k])
        return Route(problem, easy, target, lambda pb, values: pb.with_(**values),
                     lambda pb: {k: getattr(pb, k) for k in moving})

    def solve(self, attempt: Attempt):
        route = self.route(attempt.problem)
        if not route.moving:
            raise ConvergenceError("no easier problem to continue from", [], "")
        model = attempt.model(route.at(0.0))
        guess = attempt.first_guess(model)
        try:  # with the hotter and colder restarts of a default guess: the easy problem can be cold too
            z, hist = newton_with_restarts(model, guess, attempt.tol, attempt.max_iter, True, [])
        except ConvergenceError:
            z, hist = pseudo_transient(model, guess, attempt.tol)
        return follow(route, attempt, z, hist)

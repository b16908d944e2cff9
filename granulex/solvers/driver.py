"""The solve driver: one problem on one grid, and the grid refinement that meets a tolerance.

:func:`solve_problem` runs the default pipeline — Newton from the model's first guess (with
restarts from a hotter and a colder guess), pseudo-transient continuation, "auto"
continuation from an easier problem, then any registered rescue strategy that applies —
or the strategy ``solver.continuation`` names. The first guess of a model is its own, seeded
by the solution of its :attr:`~granulex.models.base.DiscreteModel.warm_start` model and
taken along its homotopies, unless Newton from the guess of its direct start (a simpler
problem's solution) solves it first (:func:`first_guess`). :func:`solve_refined` doubles the grid
until the Richardson estimate meets ``rtol``, and extrapolates on request; given the state of
a neighbouring problem's solution (a sweep's warm start), it tries Newton from that state
first (:func:`solve_warm`) and falls back to the default pipeline when the check fails.
Nothing here knows a particular model or physics pack.
"""

from __future__ import annotations

import numpy as np
from attrs import define

from ..core import registry
from ..core.errors import ConvergenceError, OptionError
from .continuation import Attempt, Continuation, homotopy
from .diagnose import FALLBACK_HINT, best_hint, diagnose
from .newton import newton, newton_with_restarts, pseudo_transient
from .richardson import extrapolate as extrapolate_fields
from .richardson import extrapolation_error, richardson

MAX_INTERVALS = 16384  # the finest grid solve_refined tries
DIRECT_START_TOLERANCE = 1e-8  # Newton's tolerance of a direct start outside a solve (as a homotopy's steps)
DIRECT_START_ITERATIONS = 40
SEQUENCE_FROM = 32  # an extrapolated solve starts on a grid of 32-63 intervals (or n/4 when coarser)
#: the fewest intervals on the coarsest grid of an extrapolated family for which it is fitted
#: to its kinks: fitting costs two or three more solves, and on coarser grids the error is
#: still dominated by the smooth terms (measured: docs/numerics.md, "Grids with a node on each
#: kink"), so a uniform family is cheaper for the same error there
FIT_FROM = 64
MAX_REFITS = 2  # solves of an extrapolated family again on grids refitted to its kinks (one suffices, measured)
#: a fitted node closer to its kink than KINK_TOLERANCE × H/n², i.e. than a fraction of h²/H,
#: stays put (the offset δ leaves an error term ∝ δh in the extrapolation, which stays below
#: its h³ terms)
KINK_TOLERANCE = 1.0
#: A warm start is accepted only if Newton converges from it within this many iterations (no
#: restarts, no continuation): a state that close lies in the basin of the branch continued from
#: the neighbour. Each iteration must cut the residual to WARM_START_CONTRACTION of the last or
#: the start is given up at once, so a hopeless one costs one Newton step, not eight; anything
#: refused is solved from the default first guess instead.
WARM_START_ITERATIONS = 8
WARM_START_CONTRACTION = 0.8


def model_class(name: str):
    """The discrete model registered as ``name`` (group ``granulex.models``)."""
    return registry.resolve("granulex.models", name, field="solver.model")


def strategy(name: str) -> Continuation:
    """The solution strategy registered as ``name`` (group ``granulex.continuations``)."""
    return registry.resolve("granulex.continuations", name, field="solver.continuation")()


def rescues(problem) -> list[Continuation]:
    """The registered strategies the default pipeline tries last, in order, for ``problem``."""
    found = [cls for cls in registry.load_all("granulex.continuations")
             if cls.rescue_order is not None and cls.applies(problem)]
    return [cls() for cls in sorted(found, key=lambda cls: cls.rescue_order)]


def first_guess(model, path=None, tol: float = DIRECT_START_TOLERANCE, max_iter: int = DIRECT_START_ITERATIONS):
    """The model's first guess: seeded by its warm-start model's solution (solved here, on the
    model's warm-start grid), then taken along the model's homotopies. A model that offers a
    :class:`~granulex.models.base.DirectStart` is first solved by Newton (to ``tol``) from the
    guess its simpler problem's solution seeds; the homotopies are the fallback when that
    fails. Which start was taken is recorded in ``path`` ({"first_guess": ...})."""
    z = _direct_start(model, [] if path is None else path, tol, max_iter)
    if z is not None:
        return z
    seed = None
    if model.warm_start is not None:
        seeding, z, _, _ = solve_problem(model.problem, model.warm_start_grid(),
                                         model_cls=model_class(model.warm_start))
        seed = (seeding, z)
    z = model.initial_guess(seed)
    for parameter in model.continuation_parameters():
        z = homotopy(parameter, z)
    return z


def _direct_start(model, path: list, tol: float, max_iter: int):
    """Newton on ``model`` from the guess its direct start seeds; None (and the reason, in
    ``path``) if the model has none, or the seeding solve or Newton fails, or Newton ends in
    an unphysical state."""
    start = model.direct_start()
    if start is None:
        return None
    try:
        seeding, z, _, _ = solve_problem(start.problem, model.grid, model_cls=model_class(start.model))
        z, hist = newton(model, model.initial_guess((seeding, z)), tol, max_iter)
        check_physical(model, z, hist)  # a state the solve would reject is no start either
    except ConvergenceError as err:
        homotopies = ", ".join(p.name for p in model.continuation_parameters()) or "none"
        path.append({"first_guess": f"the model's homotopies ({homotopies}) from its plain guess: Newton from "
                                    f"the solution of {start.what} failed ({err})"})
        return None
    path.append({"first_guess": f"Newton from the solution of {start.what} ({len(hist) - 1} iterations)"})
    return z


def make_attempt(problem, model_cls, grid: tuple, tol: float = 1e-10, max_iter: int = 60, path=None) -> Attempt:
    """An :class:`~granulex.solvers.continuation.Attempt` at ``problem`` on ``grid``, whose path
    records into ``path``: what a strategy is given."""
    return Attempt(problem, model_cls, grid, tol, max_iter, [] if path is None else path, first_guess,
                   lambda pb: solve_problem(pb, grid, tol, max_iter, model_cls=model_cls))


def solve_problem(problem, n, tol: float = 1e-10, max_iter: int = 60, guess=None, model_cls=None,
                  continuation: str = "auto"):
    """Solve on one grid (``n`` intervals, or a grid tuple for ``model_cls``, by default the
    single-species 1-D model); continuation is tried automatically when a direct solve fails.

    ``guess`` is (z, model) of a solution on another grid. ``continuation`` names the
    strategy (default "auto": the default pipeline); a strategy that solves first (e.g. the
    gas pack's "stokes") is used without a guess instead of it. Returns (model, z, residual
    history, continuation path).
    """
    model_cls = model_cls or model_class("fully_developed_1d")
    grid = tuple(np.atleast_1d(n).tolist())
    model = model_cls(problem, *grid)
    chosen = strategy(continuation)
    chosen.check(problem)
    attempt = make_attempt(problem, model_cls, grid, tol, max_iter)
    path = attempt.path
    if chosen.first and guess is None:
        z, hist = chosen.solve(attempt)
        check_physical(model, z, hist)
        return model, z, hist, path
    z0 = first_guess(model, path, tol, max_iter) if guess is None else model.interpolate(*guess)
    try:
        z, hist = newton_with_restarts(model, z0, tol, max_iter, guess is None, path)
    except ConvergenceError as direct:
        try:
            z, hist = pseudo_transient(model, z0, tol)
            path.append({"pseudo_transient_steps": len(hist) - 1})
        except ConvergenceError as transient:
            try:
                z, hist = strategy("auto").solve(attempt)
            except ConvergenceError as first:
                err = first
                for rescue in rescues(problem):
                    try:
                        out = rescue.rescue(attempt)
                    except ConvergenceError as rescue_err:
                        err = rescue_err
                        continue
                    if out is not None:
                        z, hist = out
                        check_physical(model, z, hist)
                        return model, z, hist, path
                hint = best_hint(model, direct.last_iterate, transient.last_iterate, err.last_iterate)
                if err.hint and err.hint != FALLBACK_HINT:
                    hint = err.hint
                raise ConvergenceError("the solver did not converge: Newton, pseudo-transient continuation and "
                                       "parameter continuation all failed",
                                       direct.residual_history + transient.residual_history + err.residual_history,
                                       hint, err.last_iterate) from None
    check_physical(model, z, hist)
    return model, z, hist, path


def solve_warm(problem, model_cls, grid: tuple, tol: float, start: tuple, continuation: str = "auto"):
    """Newton alone, from ``start`` = (grid, z): the converged state of a neighbouring problem
    with the same model (prolonged or restricted when its grid differs). Accepted only if Newton
    converges within WARM_START_ITERATIONS, every step cutting the residual to
    WARM_START_CONTRACTION of the last, and the state passes :func:`check_physical`, the contract of every
    solve. A named strategy other than "auto" chooses its branch itself, so it
    is never bypassed. Returns (what :func:`solve_problem` returns, "") or (None, why the start
    was refused): the caller then solves from the default first guess."""
    if continuation != "auto":
        return None, f"solver.continuation = {continuation!r} chooses the branch itself"
    model = model_cls(problem, *grid)
    start_grid, z_start = tuple(start[0]), np.asarray(start[1])
    try:
        z0 = z_start.copy() if start_grid == grid else model.interpolate(z_start, model_cls(problem, *start_grid))
    except (ValueError, IndexError) as err:  # another layout of unknowns (e.g. a gas's fields)
        return None, f"its state does not fit this problem's unknowns ({err})"
    if np.shape(z0) != np.shape(model.log_unknowns):
        return None, f"its state has {np.size(z0)} unknowns, this problem {np.size(model.log_unknowns)}"
    try:
        z, hist = newton(model, z0, tol, WARM_START_ITERATIONS, contraction=WARM_START_CONTRACTION)
        check_physical(model, z, hist)
    except ConvergenceError as err:
        return None, str(err)
    return (model, z, hist, [{"warm_start_newton_iterations": len(hist) - 1}]), ""


def check_physical(model, z, hist):
    """A converged state must be finite, keep 0 < ν < ν_max and close its energy budget."""
    f = model.fields(z)
    if not all(np.all(np.isfinite(v)) for v in f.values()):
        raise ConvergenceError("the converged state is not finite", hist)
    if np.min(f["nu"]) <= 0 or np.max(f["nu"]) >= model.nu_max:
        raise ConvergenceError("the volume fraction left (0, ν_max)", hist, diagnose(model, z))
    budget = np.array(list(model.budget_terms(z).values()))
    closure = abs(budget.sum()) / max(np.abs(budget).sum(), 1e-300)
    if not closure < 1e-6:
        raise ConvergenceError(f"the fluctuation-energy budget does not close ({closure:.1e}): a runaway state, "
                               "not a steady solution", hist, "", last_iterate=z)


@define(frozen=True)
class Refined:
    """What :func:`solve_refined` returns: the finest solve (model, z, its residual history),
    the continuation path, the error estimate by field and how it was made, the Newton
    iterations of all grids, and — for an extrapolated solution — the solve on the grid twice
    as coarse it is extrapolated with and the kinks its error estimate had to allow for."""

    model: object
    z: np.ndarray
    history: list
    path: list
    error: dict
    iterations: int
    estimate: str
    coarse: tuple | None = None
    kinks: tuple = ()
    seed: tuple = ()  # (grid, z) of the coarsest solve: where a neighbour's warm start begins
    start: str = "fresh"  # how the coarsest solve started: "fresh" (the default first guess) or "warm"
    refused: str = ""  # why a warm start offered was refused (then the start is "fresh")

    @property
    def extrapolated(self) -> bool:
        return self.coarse is not None


def solve_refined(problem, model_cls, grid: tuple, tol: float, max_iter: int, rtol: float | None,
                  continuation: str = "auto", extrapolate: bool = False, initial: tuple | None = None) -> Refined:
    """Solve on ``grid`` and on a grid twice as coarse (the strategy applied on the coarsest,
    whose solution starts the finer ones) for a Richardson estimate; with ``extrapolate``, also
    on a grid four times as coarse, and the solution is the Richardson extrapolation of the two
    finest, whose error the third estimates (granulex.solvers.richardson). With ``rtol``,
    double the grid until the estimate meets it (at most MAX_INTERVALS). ``initial`` = (grid,
    z), a neighbouring problem's seed, starts the first solve if :func:`solve_warm` accepts it;
    the finer grids start from the coarser ones as always.

    An extrapolated solution whose model has non-uniform grids, on a family whose coarsest
    grid has FIT_FROM intervals or more, is solved on grids with a node on each kink it
    crosses (:func:`fit_kinks`), so that every grid of the family sees each kink at the same
    place and the error expansion is smooth in h again."""
    levels = 3 if extrapolate else 2
    factor = 2 ** (levels - 1)
    if any(g % factor for g in grid) or any(g // factor < 2 for g in grid):
        raise OptionError("grid", grid, "even numbers of intervals (the error estimate solves on half of each)"
                          if not extrapolate else "multiples of 4 of at least 8 intervals (the extrapolated "
                                                  "solution solves on a half and a quarter of each too)")
    start = tuple(g // factor for g in grid)
    if extrapolate:  # grid sequencing: Newton from a first guess is cheapest and surest on a coarse grid
        while min(start) >= 2 * SEQUENCE_FROM and all(g % 2 == 0 for g in start):
            start = tuple(g // 2 for g in start)
    first, refused = solve_warm(problem, model_cls, start, tol, initial, continuation) if initial else (None, "")
    how = "fresh" if first is None else "warm"
    if first is None:
        first = solve_problem(problem, start, tol, max_iter, model_cls=model_cls, continuation=continuation)
    seed = (first[0].grid, first[1])
    iterations = len(first[2]) - 1
    path = first[3]
    coarsest = tuple(g // factor for g in grid)
    while 2 * first[0].grid[0] < coarsest[0]:
        first = solve_problem(problem, tuple(2 * g for g in first[0].grid), tol, max_iter,
                              guess=(first[1], first[0]), model_cls=model_cls)
        iterations += len(first[2]) - 1
    fit = extrapolate and min(coarsest) >= FIT_FROM
    if fit:  # a node on each kink the solution so far crosses, on the coarsest grid of the family
        model_cls = first[0].fitted_model(first[0].kink_positions(first[0].fields(first[1])),
                                          int(np.prod(coarsest))) or model_cls
    if first[0].grid != coarsest or type(first[0]) is not model_cls:
        first = solve_problem(problem, coarsest, tol, max_iter, guess=(first[1], first[0]), model_cls=model_cls)
        iterations += len(first[2]) - 1
    chain = [first]
    for k in range(levels - 2, 0, -1):
        chain.append(solve_problem(problem, tuple(g // 2**k for g in grid), tol, max_iter,
                                   guess=(chain[-1][1], chain[-1][0]), model_cls=model_cls))
        iterations += len(chain[-1][2]) - 1
    if fit:  # the kinks located on the extrapolation of the two coarser grids: cheap to refit there
        chain, positions, more = refit_family(problem, chain, grid, tol, max_iter, refits=1)
        iterations += more
        model_cls = type(chain[-1][0])
    while True:
        fine = solve_problem(problem, grid, tol, max_iter, guess=(chain[-1][1], chain[-1][0]), model_cls=model_cls)
        chain.append(fine)
        iterations += len(fine[2]) - 1
        kinks = ()
        if extrapolate:
            positions = ()
            if min(grid) // 4 >= FIT_FROM:  # (rtol may have refined the grid past FIT_FROM)
                chain, positions, more = refit_family(problem, chain[-3:], grid, tol, max_iter)
                iterations += more
            fine = chain[-1]
            model_cls = type(fine[0])
            kinks = tuple(fine[0].kinks(fine[1]))
            err, estimate = extrapolation_error(fine[:2], chain[-2][:2], chain[-3][:2], kinks,
                                                fitted=bool(positions) and on_nodes(fine[0], positions, grid))
        else:
            err = richardson(fine[:2], chain[-2][:2])
            estimate = "Richardson: the difference of the two finest grids / 3"
        if rtol is None or max(err.values()) <= rtol or max(grid) >= MAX_INTERVALS:
            break
        chain, grid = chain[-(levels - 1):], tuple(2 * g for g in grid)
    model, z, hist, fine_path = fine
    return Refined(model, z, hist, path + fine_path, err, iterations, estimate,
                   coarse=chain[-2][:2] if extrapolate else None, kinks=kinks, seed=seed, start=how,
                   refused=refused)


def on_nodes(model, positions, grid: tuple) -> bool:
    """Whether each kink at ``positions`` is within KINK_TOLERANCE × H/n² of a node of the
    model's grid fitted to kinks, n the intervals of ``grid`` (the finest of the family)."""
    if not model.fitted_nodes:
        return False
    nodes = model.x[list(model.fitted_nodes)]
    tolerance = KINK_TOLERANCE * model.problem.H / int(np.prod(grid)) ** 2
    return all(np.min(np.abs(nodes - x)) <= tolerance for x in positions)


def refit_family(problem, family: list, grid: tuple, tol: float, max_iter: int, refits: int = MAX_REFITS):
    """A family of nested solves (coarsest first) refitted to its kinks until they stay put
    (at most ``refits`` times, :func:`fit_kinks`), the kinks located on the extrapolation of
    its two finest grids — far better than on one grid: (the family, the kinks' positions,
    the Newton iterations of the new solves). With ``refits`` = 1 the refitted family is not
    checked again (the positions returned are those it was fitted to)."""
    iterations = 0
    for _ in range(refits):
        positions = family[-1][0].kink_positions(extrapolate_fields(family[-1][:2], family[-2][:2]))
        refit = fit_kinks(problem, family, positions, grid, tol, max_iter)
        if refit is None:
            break
        family, more = refit
        iterations += more
    return family, positions, iterations


def fit_kinks(problem, solved: list, positions, grid: tuple, tol: float, max_iter: int):
    """The solves ``solved`` (a family of nested grids, coarsest first) solved again, each
    from the solve it replaces, on grids with a node on each kink at ``positions`` that such
    a grid can take (the model's :meth:`~granulex.models.base.DiscreteModel.fitted_model`,
    segments counted on the coarsest grid): (the new solves, their Newton iterations) — or
    None when the model has no such grids, there is no kink to fit, the nodes fitted already
    sit on those kinks (:func:`on_nodes`, for a family whose finest grid is ``grid``), or a
    solve on the new grids fails (the family solved so far stands)."""
    model = solved[-1][0]
    fitted = model.fitted_model(positions, int(np.prod(solved[0][0].grid)))
    if fitted is None or (len(fitted.fitted_breaks) == len(model.fitted_nodes)
                          and on_nodes(model, fitted.fitted_breaks, grid)):
        return None
    try:
        out = [solve_problem(problem, m.grid, tol, max_iter, guess=(z, m), model_cls=fitted) for m, z, *_ in solved]
    except ConvergenceError:
        return None
    return out, sum(len(s[2]) - 1 for s in out)

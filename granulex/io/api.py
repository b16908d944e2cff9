"""``solve()``: a scene (or a dimensionless problem) to a :class:`~granulex.io.solution.Solution`."""

from __future__ import annotations

import numbers
import os
import time

from ..core.errors import OptionError
from ..physics.problem import FlowProblem, require_energy_sink
from ..solvers.driver import model_class, solve_refined
from .convert import problem_from_scene
from .scene import DEFAULT_MODEL, Scene, intervals, load_scene
from .solution import Solution


def positive_tolerance(field: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0 < value < float("inf"):
        raise OptionError(field, value, "a positive tolerance")
    return float(value)


def solve(scene_or_problem, n: int | None = None, rtol: float | None = None, tol: float | None = None,
          model: str | None = None, grid: tuple | None = None, continuation: str | None = None,
          extrapolate: bool | None = None, initial: Solution | None = None):
    """Solve a scene — a :class:`~granulex.io.scene.Scene`, a bundled example's name or a path to
    a TOML scene — or a dimensionless :class:`~granulex.physics.problem.FlowProblem`; returns a
    :class:`~granulex.io.solution.Solution`.

    ``n`` grid intervals across the channel (default: the scene's ``solver.points``);
    ``model`` the discrete model by name (default: the scene's ``solver.model``,
    "fully_developed_1d" or a physics pack's); ``grid`` the full grid of intervals, e.g.
    (n_y, n_z), instead of the model's default for ``n``. With ``rtol`` the grid is doubled
    until the Richardson estimate of the error of u/U, √T/U and ν is below rtol.
    ``continuation`` (default: the scene's ``solver.continuation``, "auto") names the solution
    strategy, e.g. "stokes" for the branch of a gas scene connected to St → ∞; it is applied
    on the coarse grid, whose solution starts the finer ones. A requested ``rtol`` that the
    finest grid (16384 intervals) cannot meet is reported in the solution's warnings and
    ``tolerance_met`` (the command line exits with code 4). ``extrapolate`` (default: the
    scene's ``solver.extrapolate``, False) returns the Richardson extrapolation of the
    solutions on n and n/2 — fourth order where the solution is smooth — with its error
    estimated from a third grid, n/4 (``rtol`` then applies to that estimate); walls,
    profiles and fields are extrapolated, the energy budget is that of the finest grid.
    ``initial``, the solution of a neighbouring scene solved with the same model (a warm start,
    as a sweep does), starts the coarsest grid's Newton iteration instead of the default first
    guess — accepted only if Newton converges from it within a few iterations to a state that
    passes every check of a solve, otherwise the scene is solved from the default first guess.
    ``provenance["start"]`` says which: "fresh", "warm start from …" or why it was refused.
    """
    t0 = time.perf_counter()
    if isinstance(scene_or_problem, (str, os.PathLike)):
        scene_or_problem = load_scene(scene_or_problem)
    if isinstance(scene_or_problem, FlowProblem):
        problem, scene, options = scene_or_problem, None, None
    elif isinstance(scene_or_problem, Scene):
        scene = scene_or_problem
        problem = problem_from_scene(scene)
        options = scene.solver
    else:
        raise OptionError("scene", type(scene_or_problem).__name__, "a Scene, a bundled example's name, a path to a "
                                                                     "TOML scene, or a FlowProblem")
    n = intervals("n", n) if n is not None else (options.points if options else 128)
    rtol = positive_tolerance("rtol", rtol) if rtol is not None else (options.rtol if options else None)
    tol = positive_tolerance("tol", tol) if tol is not None else (options.tolerance if options else 1e-10)
    max_iter = options.max_iterations if options else 60
    continuation = continuation or (options.continuation if options else "auto")
    if extrapolate is None:
        extrapolate = options.extrapolate if options else False
    elif not isinstance(extrapolate, bool):
        raise OptionError("extrapolate", extrapolate, "True or False")
    require_energy_sink(problem)
    cls = model_class(model or (options.model if options else DEFAULT_MODEL))
    grid = tuple(grid) if grid is not None else cls.default_grid(n, problem)
    seed, refused = _warm_start(initial, cls)
    refined = solve_refined(problem, cls, grid, tol, max_iter, rtol, continuation, extrapolate, initial=seed)
    solution = Solution.build(scene, refined, time.perf_counter() - t0, rtol)
    solution.provenance["start"] = _start_note(initial, refined, refused)
    return solution


def _warm_start(initial, cls) -> tuple:
    """(the seed to start from or None, why ``initial`` cannot start this solve)."""
    if initial is None:
        return None, ""
    if not isinstance(initial, Solution):
        raise OptionError("initial", type(initial).__name__, "a Solution of an earlier solve (or None)")
    if initial.provenance.get("model") != cls.name:
        return None, f"it was solved with model {initial.provenance.get('model')!r}, this scene with {cls.name!r}"
    if not initial.seed:
        return None, "it carries no solver state"
    return initial.seed, ""


def _start_note(initial, refined, refused: str) -> str:
    if initial is None:
        return "fresh"
    origin = initial.provenance.get("scene") or "the given solution"
    if refined.start == "warm":
        return f"warm start from {origin} ({refined.path[0]['warm_start_newton_iterations']} Newton iterations)"
    return f"fresh: the warm start from {origin} was refused ({refused or refined.refused})"

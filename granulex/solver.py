"""Damped Newton on the banded discrete system, with warm starts, continuation and a
Richardson estimate of the discretisation error."""

from __future__ import annotations

import time

import numpy as np

from .errors import ConvergenceError, GranulexError, SceneError
from .model import Model, Problem, problem_from_scene

MAX_LOG_STEP = 1.0  # largest Newton change of ln T or ln P accepted in one step
STAGNATION_WINDOW = 8  # iterations over which the residual must fall by 10%


def newton(model, z, tol: float, max_iter: int):
    """Damped Newton with backtracking; returns (z, residual history) or raises.

    ``model`` provides ``residual(z)``, ``linearise(z)`` (a function solving J dz = rhs at z)
    and ``log_unknowns`` (mask of the unknowns that are logarithms, whose steps are limited).
    """
    R = model.residual(z)
    history = [float(np.max(np.abs(R)))]
    if not np.isfinite(history[0]):
        raise ConvergenceError("the initial guess gives a non-finite residual", history)
    for _ in range(max_iter):
        if history[-1] <= tol:
            return z, history
        try:
            dz = model.linearise(z)(-R)
        except (np.linalg.LinAlgError, ValueError, RuntimeError):
            raise ConvergenceError("singular Newton matrix", history, last_iterate=z) from None
        if not np.all(np.isfinite(dz)):
            raise ConvergenceError("singular Newton matrix", history, last_iterate=z)
        biggest = np.max(np.abs(dz[model.log_unknowns]))
        alpha = min(1.0, MAX_LOG_STEP / biggest) if biggest > 0 else 1.0
        merit = np.linalg.norm(R)
        while True:
            trial = z + alpha * dz
            with np.errstate(all="ignore"):
                Rt = model.residual(trial)
            if np.all(np.isfinite(Rt)):
                if np.linalg.norm(Rt) <= (1.0 - 1e-4 * alpha) * merit or np.max(np.abs(Rt)) <= tol:
                    break
            alpha *= 0.5
            if alpha < 1e-6:
                raise ConvergenceError("the line search found no decrease", history, last_iterate=z)
        z, R = trial, Rt
        history.append(float(np.max(np.abs(R))))
        if len(history) > STAGNATION_WINDOW and history[-1] > 0.9 * history[-1 - STAGNATION_WINDOW]:
            # damped steps creeping along a valley of |R|: hand over to continuation early
            raise ConvergenceError("Newton stagnated", history, last_iterate=z)
    if history[-1] <= tol:
        return z, history
    raise ConvergenceError(f"no convergence in {max_iter} Newton iterations", history, last_iterate=z)


PTC_DT0 = 0.1  # first pseudo-time step, in σ/U
PTC_MAX_STEPS = 150


def pseudo_transient(model, z, tol: float, max_steps: int = PTC_MAX_STEPS):
    """Pseudo-transient continuation: implicit-Euler steps of the transient balances
    (``model.mass``) with a pseudo-time step grown by switched evolution relaxation
    (Δt ← Δt ‖R_old‖/‖R_new‖), which becomes Newton's method as Δt → ∞. It follows the
    physical approach to the steady state where Newton from a poor guess cannot."""
    R = model.residual(z)
    history = [float(np.max(np.abs(R)))]
    if not np.isfinite(history[0]):
        raise ConvergenceError("the initial guess gives a non-finite residual", history)
    dt = PTC_DT0
    for _ in range(max_steps):
        if history[-1] <= tol:
            return z, history
        try:
            dz = model.linearise(z, shift=model.mass(z) / dt)(-R)
        except (np.linalg.LinAlgError, ValueError, RuntimeError):
            dz = None
        if dz is not None and np.all(np.isfinite(dz)):
            biggest = np.max(np.abs(dz[model.log_unknowns]))
            trial = z + (min(1.0, MAX_LOG_STEP / biggest) if biggest > 0 else 1.0) * dz
            with np.errstate(all="ignore"):
                Rt = model.residual(trial)
            if np.all(np.isfinite(Rt)) and np.linalg.norm(Rt) < 2.0 * np.linalg.norm(R):
                dt = min(dt * np.clip(np.linalg.norm(R) / np.linalg.norm(Rt), 0.5, 4.0), 1e12)
                z, R = trial, Rt
                history.append(float(np.max(np.abs(R))))
                continue
        dt *= 0.25
        if dt < 1e-8:
            break
    if history[-1] <= tol:
        return z, history
    raise ConvergenceError(f"pseudo-transient continuation did not converge in {max_steps} steps", history,
                           last_iterate=z)


def _diagnose(model, z) -> str:
    """The likely cause of a failure, from the last iterate."""
    try:
        s = model.state(z)
    except Exception:  # diagnosing must never mask the original error
        return ""
    nu = np.real(s.nu).ravel()
    nu_max = model.problem.radial_distribution.nu_max
    j = int(np.argmax(nu))
    if nu[j] > 0.95 * nu_max:
        return (f"a layer near ν_c formed at {model.locate(j)} (ν = {nu[j]:.3f}): "
                "the collisional theory does not apply")
    T = np.real(s.T).ravel()
    k = int(np.argmin(T))
    if T[k] < 1e-3 * np.max(T):
        return (f"the granular temperature collapses at {model.locate(k)} (T_min/T_max = {T[k] / np.max(T):.1e}): "
                "the walls and the shear supply too little fluctuation energy there")
    return FALLBACK_HINT


FALLBACK_HINT = "Newton stalled; continuation did not reach the scene"


def _best_hint(model, *iterates) -> str:
    """The most specific diagnosis among several failed iterates."""
    hints = [_diagnose(model, z) for z in iterates if z is not None]
    specific = [h for h in hints if h and h != FALLBACK_HINT]
    return specific[0] if specific else (hints[0] if hints else FALLBACK_HINT)


EASY = {"Fr": 0.0, "nu_bar": (0.05, 0.35), "e_eff": 0.9, "H": 10.0, "St_prime": 100.0}
CONTINUATIONS = ("auto", "stokes")  # values of solver.continuation
RECIPROCAL = ("St",)  # parameters continued in their reciprocal (µ_g and ρ_g ∝ 1/St at fixed Re)


def _easy_problem_parameters(problem: Problem, mode: str = "auto", St_start: float | None = None) -> dict:
    """Values of the parameters that make a scene hard, moved to where Newton converges
    from the default guess: no body force (unless it is the only drive), moderate loading,
    weak dissipation, narrow gap.

    ``mode = "stokes"`` (gas scenes) moves the Stokes number alone, to St' = 100 (4.25),
    where the gas terms are O(1/St') and Newton reaches the dry-like solution; the rest of
    the scene is kept, so that the continuation follows the branch connected to St → ∞.
    ``St_start`` starts it from another Stokes number instead (:func:`_nearby_stokes_start`)."""
    if mode == "stokes":
        if not problem.has_gas:
            raise SceneError("solver.continuation", mode, "a scene with a [gas] table (continuation in the Stokes "
                                                          "number), or 'auto'")
        return {"St": St_start if St_start is not None else _dry_like_stokes(problem)}
    if mode != "auto":
        raise SceneError("solver.continuation", mode, f"one of {', '.join(map(repr, CONTINUATIONS))}")
    lo, hi = EASY["nu_bar"]
    a, b = problem.wall_speeds
    driven_by_walls = a != b
    easy = {"Fr": EASY["Fr"] if driven_by_walls else problem.Fr, "nu_bar": float(np.clip(problem.nu_bar, lo, hi)),
            "e_eff": max(problem.e_eff, EASY["e_eff"]), "H": min(problem.H, EASY["H"])}
    if problem.metric == "cylindrical" and driven_by_walls:
        # in an annulus the common rotation of the walls matters (centripetal acceleration):
        # start from walls counter-moving at the same relative speed
        easy["wall_speeds"] = (0.5 * (a - b), 0.5 * (b - a))
    return easy


def _dry_like_stokes(problem: Problem) -> float:
    """St at St' = 100 (4.25), or the scene's if larger: the gas terms are O(1/St') there."""
    return max(problem.St, EASY["St_prime"] * problem.Y_prime / problem.H)


STOKES_LADDER = 1.5  # ratio between the Stokes numbers tried as starts of the gas fallback


def _nearby_stokes_start(problem: Problem, model_cls, grid, tol: float, max_iter: int):
    """The smallest St = St_scene·1.5^k (k = 1, 2, …, up to St' = 100) at which Newton from
    the default guess converges, with that solution: (St, z, residual history), or None. A gas–grain flow at small St' can have several
    branches and Newton may reach none of them from the default guess; the nearest solvable
    Stokes number is where its own default-guess branch is continued from."""
    St, top = problem.St, _dry_like_stokes(problem)
    while St < top:
        St = min(STOKES_LADDER * St, top)
        model = model_cls(problem.with_(St=St), *grid)
        try:
            z, hist = _newton_with_restarts(model, model.initial_guess(), tol, max_iter, True, [])
        except ConvergenceError:
            continue
        return St, z, hist
    return None


def _blend(easy, target, lam, reciprocal: bool = False):
    if isinstance(easy, tuple):
        return tuple(e + lam * (t - e) for e, t in zip(easy, target))
    if reciprocal:  # linear in 1/p: for St, the gas viscosity and density scale together
        return 1.0 / (1.0 / easy + lam * (1.0 / target - 1.0 / easy))
    return easy + lam * (target - easy)


def _continuation(problem: Problem, model_cls, grid, tol: float, max_iter: int, path: list, mode: str = "auto",
                  start: tuple | None = None):
    """Natural-parameter continuation from an easy problem to the scene, λ: 0 → 1, with
    step control (grow after success, halve after failure); records the path it took.

    ``mode`` selects the easy problem (:func:`_easy_problem_parameters`). With "stokes" the
    start, St' = 100, is solved as any scene (Newton, restarts, pseudo-transient, "auto"
    continuation), and λ scales µ_g and ρ_g together (Re, ε_m fixed) down to the scene's;
    ``start`` = (St, z, residual history) is an already converged start at another St."""
    easy = _easy_problem_parameters(problem, mode, start[0] if start else None)
    target = {k: getattr(problem, k) for k in easy}
    moving = {k for k in easy if easy[k] != target[k]}
    if not moving and mode == "auto":
        raise ConvergenceError("no easier problem to continue from", [], "")

    def at(lam):
        return model_cls(problem.with_(**{k: _blend(easy[k], target[k], lam, k in RECIPROCAL) for k in moving}),
                         *grid)

    def record(lam, pb, hist):
        entry = {"lambda": lam, **{k: getattr(pb, k) for k in sorted(moving)}}
        if "St" in moving:
            entry["St_prime"] = pb.St_prime  # the group of Figs. 4.3-4.7, (4.25)
        path.append({**entry, "iterations": len(hist) - 1})

    model = at(0.0)
    if mode == "auto":
        try:
            z, hist = newton(model, model.initial_guess(), tol, max_iter)
        except ConvergenceError:
            z, hist = pseudo_transient(model, model.initial_guess(), tol)
    elif start is not None:
        _, z, hist = start
    else:
        model, z, hist, start_path = solve_problem(model.problem, grid, tol, max_iter, model_cls=model_cls)
        path.extend(start_path)
        if not moving:
            return z, hist
    record(0.0, model.problem, hist)
    lam, step, previous = 0.0, 0.25, None
    for _ in range(CONTINUATION_MAX_STEPS):
        if lam >= 1.0:
            break
        trial_lam = min(1.0, lam + step)
        trial_model = at(trial_lam)
        try:
            z_new, hist = newton(trial_model, z, tol, max_iter)
            if _jump(trial_model, z_new, z) > CONTINUATION_MAX_JUMP:
                # converged far from the last state: Newton left the branch (or it bends sharply)
                raise ConvergenceError("the continuation step jumped", hist)
        except ConvergenceError as err:
            step *= 0.5
            if step < 1e-3:
                if previous is not None:
                    # natural continuation stalls at a fold: follow the branch by arclength
                    return _arclength(at, previous, (z, lam), tol, max_iter, path, record)
                raise ConvergenceError(f"continuation stalled at λ = {lam:.4f}", err.residual_history,
                                       _diagnose(trial_model, err.last_iterate if err.last_iterate is not None
                                                 else z), last_iterate=err.last_iterate) from None
            continue
        previous = (z, lam)
        lam, z, model = trial_lam, z_new, trial_model
        record(lam, model.problem, hist)
        step = min(0.5, step * 1.5)
    if lam < 1.0:
        raise ConvergenceError(f"continuation made too little progress (λ = {lam:.4f} after "
                               f"{CONTINUATION_MAX_STEPS} steps)", hist, _diagnose(model, z), last_iterate=z)
    return z, hist


ARCLENGTH_MAX_STEPS = 30
CORRECTOR_ITERATIONS = 12
CONTINUATION_MAX_STEPS = 60
CONTINUATION_MAX_JUMP = 1.0  # largest change of ln T or ln P accepted in one continuation step


def _jump(model, z_new, z_old) -> float:
    """The largest change of ln T or ln P between two states: a step that moves a state by
    more than CONTINUATION_MAX_JUMP is not trusted to stay on the branch (Newton from a warm
    start converges to whichever steady state attracts it, e.g. another branch past the end
    of this one)."""
    return float(np.max(np.abs((z_new - z_old)[model.log_unknowns])))


def _arclength(at, first, second, tol: float, max_iter: int, path: list, record):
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
        if not ok or _jump(model, z, z1) > CONTINUATION_MAX_JUMP:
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
        hint = (f"the solution branch folds back at {_describe_lambda(path, turning)} on the way from an easier "
                "scene: no steady state on this branch beyond the fold")
        raise ConvergenceError("the solution branch folds before reaching the scene", history or [float("nan")],
                               hint, last_iterate=z1)
    raise ConvergenceError("arclength continuation did not reach the scene", history or [float("nan")],
                           _diagnose(at(l1), z1), last_iterate=z1)


def _describe_lambda(path, lam) -> str:
    near = min((p for p in path if "lambda" in p), key=lambda p: abs(p["lambda"] - lam), default=None)
    if near is None:
        return ""

    def show(v):
        return "(" + ", ".join(f"{x:.4g}" for x in v) + ")" if isinstance(v, tuple) else f"{v:.4g}"

    return ", ".join(f"{k} = {show(v)}" for k, v in near.items() if k not in ("lambda", "iterations", "arclength"))


RESTART_TEMPERATURE_FACTORS = (10.0, 0.1)  # hotter, then colder first guesses


def _newton_with_restarts(model, z0, tol, max_iter, default_guess: bool, path: list):
    """Newton from the guess; from the default guess, also from a hotter and a colder one
    (a too-cold guess can fall into a cold, sliding-plug state)."""
    try:
        return newton(model, z0, tol, max_iter)
    except ConvergenceError as first:
        if not default_guess:
            raise
        for factor in RESTART_TEMPERATURE_FACTORS:
            z = z0.copy()
            z[model.log_unknowns] += np.log(factor)  # T and P together: ν unchanged
            try:
                out = newton(model, z, tol, max_iter)
            except ConvergenceError:
                continue
            path.append({"restart_temperature_factor": factor})
            return out
        raise first


def solve_problem(problem: Problem, n, tol: float = 1e-10, max_iter: int = 60, guess=None, model_cls=Model,
                  continuation: str = "auto"):
    """Solve on one grid (``n`` intervals, or a grid tuple for ``model_cls``); continuation
    is tried automatically when a direct solve fails.

    ``guess`` is (z, model) of a solution on another grid. ``continuation = "stokes"``
    (without a guess) reaches a gas scene by continuation in the Stokes number from
    St' = 100 instead of Newton from the default guess: the solution is then the one on the
    branch connected to St → ∞. Returns (model, z, residual history, continuation path).
    """
    grid = tuple(np.atleast_1d(n).tolist())
    model = model_cls(problem, *grid)
    path: list = []
    _easy_problem_parameters(problem, continuation)  # a SceneError for an unknown mode, or "stokes" without gas
    if continuation == "stokes" and guess is None:
        try:
            z, hist = _continuation(problem, model_cls, grid, tol, max_iter, path, mode="stokes")
        except ConvergenceError as err:
            reached = [p["St_prime"] for p in path if "St_prime" in p]
            end = f"; the last steady state on it is at St' = {min(reached):.4g}" if reached else ""
            raise ConvergenceError(f"the branch connected to St' → ∞ does not reach St' = {problem.St_prime:.4g}"
                                   f"{end}", err.residual_history, err.hint or _diagnose(model, err.last_iterate),
                                   err.last_iterate) from None
        _check_physical(model, z, hist)
        return model, z, hist, path
    z0 = model.initial_guess() if guess is None else model.interpolate(*guess)
    try:
        z, hist = _newton_with_restarts(model, z0, tol, max_iter, guess is None, path)
    except ConvergenceError as direct:
        try:
            z, hist = pseudo_transient(model, z0, tol)
            path.append({"pseudo_transient_steps": len(hist) - 1})
        except ConvergenceError as transient:
            try:
                z, hist = _continuation(problem, model_cls, grid, tol, max_iter, path)
            except ConvergenceError as first:
                err = first
                start = _nearby_stokes_start(problem, model_cls, grid, tol, max_iter) if problem.has_gas else None
                if start is not None:  # a gas scene: continue in St from the nearest solvable St'
                    try:
                        z, hist = _continuation(problem, model_cls, grid, tol, max_iter, path, "stokes", start)
                    except ConvergenceError as gas_err:
                        err = gas_err
                    else:
                        _check_physical(model, z, hist)
                        return model, z, hist, path
                hint = _best_hint(model, direct.last_iterate, transient.last_iterate, err.last_iterate)
                if err.hint and err.hint != FALLBACK_HINT:
                    hint = err.hint
                raise ConvergenceError("the solver did not converge: Newton, pseudo-transient continuation and "
                                       "parameter continuation all failed",
                                       direct.residual_history + transient.residual_history + err.residual_history,
                                       hint, err.last_iterate) from None
    _check_physical(model, z, hist)
    return model, z, hist, path


def _check_physical(model, z, hist):
    f = model.fields(z)
    if not all(np.all(np.isfinite(v)) for v in f.values()):
        raise ConvergenceError("the converged state is not finite", hist)
    nu_max = model.problem.radial_distribution.nu_max
    if np.min(f["nu"]) <= 0 or np.max(f["nu"]) >= nu_max:
        raise ConvergenceError("the volume fraction left (0, ν_max)", hist, _diagnose(model, z))
    budget = np.array(list(model.residual(z, parts=True)[2].values()))
    closure = abs(budget.sum()) / max(np.abs(budget).sum(), 1e-300)
    if not closure < 1e-6:
        raise ConvergenceError(f"the fluctuation-energy budget does not close ({closure:.1e}): a runaway state, "
                               "not a steady solution", hist, "", last_iterate=z)


def richardson(fine: tuple, coarse: tuple, order: float = 2.0) -> dict:
    """Error estimate of the fine solution from a grid twice as coarse:
    max |f_h − f_2h| / (2^p − 1) at the common nodes, per field."""
    mf, zf = fine
    mc, zc = coarse
    ff, fc = mf.fields(zf), mc.fields(zc)
    return {k: float(np.max(np.abs(mf.common_nodes(ff[k]) - fc[k])) / (2.0**order - 1.0)) for k in ff}


DISSIPATIVE_EFFECTS = ("inelastic_dissipation", "viscous_dissipation")


def _require_energy_sink(problem: Problem):
    """Without any sink of fluctuation energy there is no steady state: T grows for ever."""
    walls = tuple(problem.walls) + tuple(problem.side_walls)
    if any(e.name in DISSIPATIVE_EFFECTS for e in problem.effects):
        return
    if any(w.inelastic or w.frictional for w in walls):
        return
    if any(getattr(w, "imposed_fluctuation_velocity", None) is not None for w in walls):
        return  # a plane of imposed T (Fig. 3.11) carries the surplus energy out of the flow
    raise SceneError("particles.restitution", problem.e,
                     "a sink of fluctuation energy: with elastic, frictionless grains and walls there is no "
                     "steady state (give e < 1, friction, or an inelastic or frictional wall)")


def model_class(name: str):
    """The discrete model registered as ``name`` (group ``granulex.models``)."""
    from . import registry

    return registry.resolve("granulex.models", name, field="solver.model")


def solve(scene_or_problem, n: int | None = None, rtol: float | None = None, tol: float | None = None,
          model: str | None = None, grid: tuple | None = None, continuation: str | None = None):
    """Solve a scene (or a dimensionless :class:`Problem`); returns a :class:`Solution`.

    ``n`` grid intervals across the channel (default: the scene's ``solver.points``);
    ``model`` the discrete model by name (default: the scene's ``solver.model``,
    "fully_developed_1d"); ``grid`` the full grid of intervals, e.g. (n_y, n_z), instead of
    the model's default for ``n``. With ``rtol`` the grid is doubled until the Richardson
    estimate of the error of u/U, √T/U and ν is below rtol. ``continuation`` (default: the
    scene's ``solver.continuation``, "auto") = "stokes" selects, in a gas scene, the solution
    branch connected to St → ∞ (:func:`solve_problem`); it is applied on the coarse grid,
    whose solution starts the finer ones.
    """
    from .solution import Solution  # solution imports solver helpers

    t0 = time.perf_counter()
    if isinstance(scene_or_problem, Problem):
        problem, scene, options = scene_or_problem, None, None
    else:
        scene = scene_or_problem
        problem = problem_from_scene(scene)
        options = scene.solver
    n = n or (options.points if options else 128)
    rtol = rtol if rtol is not None else (options.rtol if options else None)
    tol = tol or (options.tolerance if options else 1e-10)
    max_iter = options.max_iterations if options else 60
    continuation = continuation or (getattr(options, "continuation", "auto") if options else "auto")
    _require_energy_sink(problem)
    cls = model_class(model or (options.model if options else "fully_developed_1d"))
    grid = tuple(grid) if grid is not None else cls.default_grid(n, problem)
    if any(g % 2 for g in grid):
        raise GranulexError(f"grid = {grid}: expected even numbers of intervals (Richardson uses half of each)")

    coarse = solve_problem(problem, tuple(g // 2 for g in grid), tol, max_iter, model_cls=cls,
                           continuation=continuation)
    iterations = len(coarse[2]) - 1
    while True:
        fine = solve_problem(problem, grid, tol, max_iter, guess=(coarse[1], coarse[0]), model_cls=cls)
        iterations += len(fine[2]) - 1
        err = richardson(fine[:2], coarse[:2])
        if rtol is None or max(err.values()) <= rtol or max(grid) >= 16384:
            break
        coarse, grid = fine, tuple(2 * g for g in grid)
    model_, z, hist, path = fine
    return Solution.build(scene, model_, z, hist, coarse[3] + path, err, time.perf_counter() - t0, iterations)

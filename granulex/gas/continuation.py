"""Continuation in the Stokes number: the gas-grain branch connected to St → ∞ (§4.2).

Registered in ``granulex.continuations`` as "stokes": ``solver.continuation = "stokes"``
reaches a gas scene from St' = 100 (4.25), where the gas terms are O(1/St') and Newton
reaches the dry-like solution, keeping the rest of the scene, so that the solution is the
one on the branch connected to St → ∞. The same strategy rescues a gas scene the default
pipeline cannot solve: it is continued in St from the nearest Stokes number at which Newton
converges from the default guess.
"""

from __future__ import annotations

from ..core.errors import ConvergenceError, SceneError
from ..solvers.continuation import Attempt, Continuation, Route, follow
from ..solvers.diagnose import diagnose
from ..solvers.newton import newton_with_restarts

DRY_LIKE_STOKES_PRIME = 100.0  # St' at which the gas terms are O(1/St'), and the start of the continuation
STOKES_LADDER = 1.5  # ratio between the Stokes numbers tried as starts of the rescue


def dry_like_stokes(problem) -> float:
    """St at St' = 100 (4.25), or the scene's if larger: the gas terms are O(1/St') there."""
    gas = problem.part("gas")
    return max(gas.St, DRY_LIKE_STOKES_PRIME * gas.Y_prime(problem.H) / problem.H)


def _route(problem, St_start: float) -> Route:
    """λ scales µ_g and ρ_g together (St linear in 1/St; Re, ε_m fixed) from St_start to the scene's."""
    return Route(problem, {"St": St_start}, {"St": problem.part("gas").St},
                 lambda pb, values: pb.with_part("gas", **values),
                 lambda pb: {"St": pb.part("gas").St, "St_prime": pb.part("gas").St_prime(pb.H)},
                 reciprocal=("St",))


class StokesContinuation(Continuation):
    """Continuation in the Stokes number from St' = 100: the branch connected to St → ∞.

    See the module docstring; as a rescue, from the nearest Stokes number Newton solves."""

    name = "stokes"
    first = True
    rescue_order = 10

    @classmethod
    def check(cls, problem):
        if "gas" not in problem.parts:
            raise SceneError("solver.continuation", cls.name, "a scene with a [gas] table (continuation in the "
                                                              "Stokes number), or 'auto'")

    @classmethod
    def applies(cls, problem):
        return "gas" in problem.parts

    def solve(self, attempt: Attempt):
        problem = attempt.problem
        route = _route(problem, dry_like_stokes(problem))
        try:
            model, z, hist, start_path = attempt.solve(route.at(0.0))
            attempt.path.extend(start_path)
            if not route.moving:
                return z, hist
            return follow(route, attempt, z, hist)
        except ConvergenceError as err:
            reached = [p["St_prime"] for p in attempt.path if "St_prime" in p]
            end = f"; the last steady state on it is at St' = {min(reached):.4g}" if reached else ""
            raise ConvergenceError(f"the branch connected to St' → ∞ does not reach St' = "
                                   f"{problem.part('gas').St_prime(problem.H):.4g}{end}", err.residual_history,
                                   err.hint or diagnose(attempt.model(problem), err.last_iterate),
                                   err.last_iterate) from None

    def rescue(self, attempt: Attempt):
        """Continue from the smallest St = St_scene·1.5^k (k = 1, 2, …, up to St' = 100) at which
        Newton from the default guess converges: a gas–grain flow at small St' can have
        several branches and Newton may reach none of them from the default guess; the
        nearest solvable Stokes number is where its own default-guess branch is continued
        from. None if no such Stokes number exists."""
        problem = attempt.problem
        St, top = problem.part("gas").St, dry_like_stokes(problem)
        while St < top:
            St = min(STOKES_LADDER * St, top)
            model = attempt.model(problem.with_part("gas", St=St))
            try:
                z, hist = newton_with_restarts(model, attempt.first_guess(model), attempt.tol, attempt.max_iter,
                                               True, [])
            except ConvergenceError:
                continue
            return follow(_route(problem, St), attempt, z, hist)
        return None

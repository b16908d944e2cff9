"""Damped Newton and pseudo-transient continuation on any discrete model."""

from __future__ import annotations

import numpy as np

from ..core.errors import ConvergenceError

MAX_LOG_STEP = 1.0  # largest Newton change of ln T or ln P accepted in one step
STAGNATION_WINDOW = 8  # iterations over which the residual must fall by 10%


def newton(model, z, tol: float, max_iter: int, contraction: float | None = None):
    """Damped Newton with backtracking; returns (z, residual history) or raises.

    ``model`` provides ``residual(z)``, ``linearise(z)`` (a function solving J dz = rhs at z)
    and ``log_unknowns`` (mask of the unknowns that are logarithms, whose steps are limited).
    With ``contraction``, every step must cut the largest residual to that fraction of the last,
    as in Newton's basin of convergence (where a warm start must be), or it raises at once.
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
        if contraction is not None and not history[-1] <= max(contraction * history[-2], tol):
            raise ConvergenceError(f"a Newton step took the residual from {history[-2]:.2e} to {history[-1]:.2e}, "
                                   f"not below {contraction:g} of it", history, last_iterate=z)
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


RESTART_TEMPERATURE_FACTORS = (10.0, 0.1)  # hotter, then colder first guesses


def newton_with_restarts(model, z0, tol, max_iter, default_guess: bool, path: list):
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

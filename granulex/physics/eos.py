"""The equation of state of a single species, inverted: ν from P/(ρ_s T)."""

from __future__ import annotations

import numpy as np

from ..core.numerics import COMPLEX_STEP


def volume_fraction(problem, p_over_T):
    """ν from P/(ρ_s T) by inverting the closure's equation of state (3.6).

    Safeguarded Newton on the real part, seeded by the closure (Appendix C fit (C.8) for
    Jenkins–Richman); a complex argument is carried by one Newton correction from the
    converged real root, which gives the exact complex-step derivative dν/dP̃ = 1/P̃'(ν).
    """
    rd, tr = problem.radial_distribution, problem.transport
    nu_max = rd.nu_max
    target = np.real(p_over_T)
    if target.ndim > 1 and np.array_equal(target, np.broadcast_to(target[0], target.shape)):
        # a batch of complex-step perturbations shares one real state: invert it once
        target = target[0]

    def eos(nu):
        return tr.pressure(nu, rd.G(nu))

    def eos_and_slope(nu):
        val = eos(nu + 1j * COMPLEX_STEP)
        return np.real(val), np.imag(val) / COMPLEX_STEP

    nu = np.asarray(tr.seed_volume_fraction(target, nu_max), dtype=float)
    lo = np.zeros_like(nu)
    hi = np.full_like(nu, nu_max)
    for _ in range(80):
        val, slope = eos_and_slope(nu)
        f = val - target
        open_ = np.abs(f) > 1e-14 * target
        if not np.any(open_):
            break
        hi = np.where(open_ & (f > 0), nu, hi)
        lo = np.where(open_ & (f < 0), nu, lo)
        with np.errstate(divide="ignore", invalid="ignore"):
            trial = nu - f / slope
        bad = ~np.isfinite(trial) | (trial < lo) | (trial > hi)  # Newton left the bracket: bisect
        nu = np.where(open_, np.where(bad, 0.5 * (lo + hi), trial), nu)
    if np.iscomplexobj(p_over_T):
        val, slope = eos_and_slope(nu)
        return nu + (p_over_T - val) / slope
    return nu

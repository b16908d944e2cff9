"""The cross-sectional averages of Chapter 5: the terms of the streamwise balances.

Each function is one term of the averaged balances (5.14)-(5.16) of a straight section
(δ = 0) and of their first-order-in-δ form (5.24)-(5.26) in a curved one, as derived by
granulex.symbolic.development (tests/unit/test_development_symbolic.py checks every term
against the derivation and the δ → 0 limit against the printed (5.15)-(5.16)). The
parallel profile is u(x, s) = ū(x) + f(s) (5.9), (5.21)-(5.22), with s = (r − R)/H ∈ [−½, ½]
from the boundary at s = −½ (granulex's first bounding wall: the bottom of a channel, the
inner cylinder of an annulus) to the one at s = ½; u_sh = u(½) − u(−½) and A = −H²(F_side +
ρf)/η the curvature of the fully developed profile ((5.13), (5.23)).

Units: lengths in σ, velocities in U, stresses in ρ_s U² (λ, η in ρ_s σ U). All functions
take numpy arrays (complex ones too: the Jacobian is built by complex-step differentiation).
The profile itself, f(s) = u_sh s + (A/2)(s² − 1/12) + δ[u_sh(1/24 − s²/2) + (A/6)(s/4 − s³)],
enters only through its wall values and the averages below.
"""

from __future__ import annotations


def wall_velocities(u_sh, A, delta):
    """f(∓½), the flow's velocity relative to ū at the two bounding walls:
    A/12 − δu_sh/12 ∓ u_sh/2 (from (5.21)-(5.22); (5.12) at δ = 0)."""
    common = A / 12.0 - delta * u_sh / 12.0
    return common - 0.5 * u_sh, common + 0.5 * u_sh


def momentum_flux(Q, nu, P, lam, eta, nu_x, u_sh, A, delta):
    """Π of the averaged momentum balance dΠ/dx = wall tractions + side-wall force + body
    force ((5.15) at δ = 0, (5.25) to O(δ)): ⟨(1 + δs)(νu² + P − τ_θθ)⟩ =
    Q²/ν + ν(u_sh²/12 + A²/720) + P + [(λ + 4η/3)Q/ν² − δηu_sh/(6ν)] ν_x + δ(Aνu_sh/180 + Qu_sh/6).
    The viscous normal stress τ_xx = (λ + 4η/3)∂ū/∂x with ū = Q/ν gives the ν_x term: K ν_x,
    K = (λ + 4η/3)Q/ν² of (5.15)."""
    return (Q**2 / nu + nu * (u_sh**2 / 12.0 + A**2 / 720.0) + P
            + ((lam + 4.0 * eta / 3.0) * Q / nu**2 - delta * eta * u_sh / (6.0 * nu)) * nu_x
            + delta * (A * nu * u_sh / 180.0 + Q * u_sh / 6.0))


def shear_production(ub, eta, H, u_sh, A, delta):
    """⟨(1 + δs) η (r ∂(u/r)/∂r)²⟩ = (η/H²)[u_sh² + A²/12 − δu_sh(A/6 + 2ū)]: the shear
    production of (5.16) (with the square on A* that the extracted text lost) and of (5.26).
    At O(δ) the rigid rotation ū/r of the mean flow reduces the shear rate."""
    return eta / H**2 * (u_sh**2 + A**2 / 12.0 - delta * u_sh * (A / 6.0 + 2.0 * ub))


def normal_production(Q, nu, lam, eta, nu_x, u_sh, A, delta):
    """Production by the normal viscous stresses, ⟨(1 + δs)[λ(∇·u)² + 2η(e_rr² + e_θθ² −
    (∇·u)²/3)]⟩, with ∂v/∂r from continuity: (ν_x/ν)²{(λ + 4η/3)(ū² + u_sh²/12 + A²/720) −
    δu_sh[ū(2η/9 + λ/6) + A(η/135 + λ/180)]}. At δ = 0 the last term of (5.16),
    (λ + 4η/3)(dū/dx)²(1 + u_sh²/(12ū²) + A²/(720ū²))."""
    ub = Q / nu
    g2 = (nu_x / nu) ** 2
    return g2 * ((lam + 4.0 * eta / 3.0) * (ub**2 + u_sh**2 / 12.0 + A**2 / 720.0)
                 - delta * u_sh * (ub * (2.0 * eta / 9.0 + lam / 6.0) + A * (eta / 135.0 + lam / 180.0)))


def pressure_working(P, Q, nu, nu_x):
    """−⟨(1 + δs) P ∇·u⟩ = −P dū/dx (exact: ν depends on x only), dū/dx = −Qν_x/ν²."""
    return P * Q * nu_x / nu**2


def wall_weights(delta):
    """((r/R)² of the two walls' tractions in the torque balance, r/R of their energy fluxes):
    ((1 − δ/2)², (1 + δ/2)²) and (1 − δ/2, 1 + δ/2)."""
    lo, hi = 1.0 - 0.5 * delta, 1.0 + 0.5 * delta
    return (lo**2, hi**2), (lo, hi)

r"""The collision integrals (2.1)-(2.2) of a bumpy frictionless wall by fixed Gauss quadrature,
without the small-bumpiness and large-slip expansions of (2.16)-(2.25): the ``quadrature``
flux model of the bumpy walls.

With the Maxwellian part of the distribution (2.3)-(2.4) (the velocity-gradient corrections
cancel from S/N and Q at the order the thesis keeps; docs/wall_expansion_accuracy.md), the
velocity integrals (2.7)-(2.8) are partial Gaussian moments of ζ = −C·k with
m = (v/√T) τ, τ = t·k the tangential component of the contact direction:

    ψ(m) = (1 + m²)Φ(m) + mφ(m),   φ₃(m) = (m³ + 3m)Φ(m) + (m² + 2)φ(m).

Folding each contact direction with its mirror image (τ → −τ) leaves smooth integrands:

    ψ(m) + ψ(−m) = 1 + m²,
    ψ(m) − ψ(−m) = (1 + m²) erf(m/√2) + 2mφ(m),
    φ₃(m) + φ₃(−m) = (m³ + 3m) erf(m/√2) + 2(m² + 2)φ(m),

whose only fast variation (width √T/v in τ) sits at τ = 0, an end point of the folded
range where Gauss–Legendre nodes cluster. With the thesis's normalisation of (2.5)-(2.6)
(σ̄α = 1/(2 sin θ) for cylinders, n_A π σ̄² sin²θ = 1 for spherical caps, dΩ = sin k dk dφ):

    ñ = N/(½ρχT) = (1 + e_w) I_N,   S/N = I_S/I_N,   Q/(N√T) = ((v/√T) I_S − (1 − e_w) I_D)/I_N,

cylinders (τ = sin k, k ∈ [0, θ] after folding):
    I_N = (1/sin θ)∫(1 + m²)cos k dk = 1 + v² sin²θ/(3T)   (the normal part of (2.18), exact),
    I_S = (1/sin θ)∫ sin k [ψ(m) − ψ(−m)] dk,   I_D = (1/(2 sin θ))∫[φ₃(m) + φ₃(−m)] dk;
spheres (τ = sin k cos φ, k ∈ [0, θ], φ ∈ [0, π/2] after folding):
    I_N = 1 + v² sin²θ/(4T)   (the normal stress behind (2.24), exact),
    I_S = (4/(π sin²θ))∫∫ sin²k cos φ [ψ(m) − ψ(−m)] dφ dk,
    I_D = (2/(π sin²θ))∫∫ sin k [φ₃(m) + φ₃(−m)] dφ dk.

At small v sin θ/√T these reduce to (2.20)-(2.21) and (2.24)-(2.25). Only numpy and
scipy.special.erf are used, both defined for complex arguments, so the fluxes are
complex-step differentiable (the Newton Jacobian) and vectorised over v and √T. With 24
nodes (cylinders) and 16 × 16 (spheres) the integrals agree with the adaptive reference
quadrature of granulex.verification.bumpy_quadrature to 3e-11 and 4e-9 relative for
v/√T ≤ 40 and 0.05 ≤ sin θ ≤ 1 (the issue asks for 1e-4; tested at 1e-8).
Valid, as the model itself, for a Maxwellian at the wall, every contact direction of the
cap or arc reachable, and 1 − e_w small.
"""

from __future__ import annotations

import numpy as np

_PDF0 = 1.0 / np.sqrt(2.0 * np.pi)
CYLINDER_NODES = 24
SPHERE_NODES = (16, 16)  # (polar k, azimuth φ)


def erf(x):
    # scipy.special costs ~0.2 s to import (its array-API machinery): imported when a quadrature
    # wall is first evaluated, not whenever the wall kinds are registered
    from scipy.special import erf as scipy_erf

    return scipy_erf(x)


def _odd_psi(m):  # ψ(m) − ψ(−m)
    return (1.0 + m * m) * erf(m / np.sqrt(2.0)) + 2.0 * m * _PDF0 * np.exp(-0.5 * m * m)


def _even_phi(m):  # φ₃(m) + φ₃(−m)
    return (m**3 + 3.0 * m) * erf(m / np.sqrt(2.0)) + 2.0 * (m * m + 2.0) * _PDF0 * np.exp(-0.5 * m * m)


def _gauss(n, a, b):
    x, w = np.polynomial.legendre.leggauss(n)
    return a + 0.5 * (b - a) * (x + 1.0), 0.5 * (b - a) * w


class CylinderQuadrature:
    """I_N, I_S, I_D of a wall of cylinders with maximum contact angle θ (see the module)."""

    def __init__(self, sin_theta: float, nodes: int = CYLINDER_NODES):
        self.sin_theta = float(sin_theta)
        theta = float(np.arcsin(self.sin_theta))
        k, wk = _gauss(nodes, 0.0, theta)
        self.tau = np.sin(k)  # t·k at the nodes
        self.w_S = wk * np.sin(k) / self.sin_theta
        self.w_D = wk / (2.0 * self.sin_theta)
        self.normal_coefficient = self.sin_theta**2 / 3.0

    def integrals(self, a):
        """(I_N, I_S, I_D) at a = v/√T (any shape, complex allowed)."""
        a = np.asarray(a)
        m = a[..., None] * self.tau
        return (1.0 + self.normal_coefficient * a * a, _odd_psi(m) @ self.w_S, _even_phi(m) @ self.w_D)


class SphereQuadrature(CylinderQuadrature):
    """I_N, I_S, I_D of a wall of spherical caps with maximum contact angle θ."""

    def __init__(self, sin_theta: float, nodes: tuple[int, int] = SPHERE_NODES):
        self.sin_theta = float(sin_theta)
        theta = float(np.arcsin(self.sin_theta))
        k, wk = _gauss(nodes[0], 0.0, theta)
        phi, wphi = _gauss(nodes[1], 0.0, 0.5 * np.pi)
        K, P = np.meshgrid(k, phi, indexing="ij")
        W = np.outer(wk, wphi)
        s2 = self.sin_theta**2
        self.tau = (np.sin(K) * np.cos(P)).ravel()
        self.w_S = (4.0 / (np.pi * s2) * W * np.sin(K) ** 2 * np.cos(P)).ravel()
        self.w_D = (2.0 / (np.pi * s2) * W * np.sin(K)).ravel()
        self.normal_coefficient = s2 / 4.0


def flux_functions(quadrature: CylinderQuadrature, v, w, e_w: float):
    """(ñ, S/N, Q/(N√T)) of the wall at slip v and √T = w."""
    a = v / w
    i_n, i_s, i_d = quadrature.integrals(a)
    return (1.0 + e_w) * i_n, i_s / i_n, (a * i_s - (1.0 - e_w) * i_d) / i_n

"""Jenkins & Richman kinetic theory of slightly inelastic, identical spheres."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from granulex.physics.closures import TransportCoefficients

SQRT_PI = np.sqrt(np.pi)

# Appendix C, Eq. (C.8): least-squares constants of the rational fit of ν(P/T),
# fitted by the thesis on 0 ≤ ν ≤ 0.3 with ν_c = 0.64.
FIT_A, FIT_B, FIT_C, FIT_D = 1.53650, 0.39083, 4.70196, 3.08592
FIT_NU_C = 0.64


def F(G):
    """Eq. (3.13): F = 1 + 1/(4G)."""
    return 1.0 + 1.0 / (4.0 * G)


def J(G):
    """Eq. (3.14): J = 1 + (π/12)(1 + 5/(8G))²."""
    return 1.0 + np.pi / 12.0 * (1.0 + 5.0 / (8.0 * G)) ** 2


def M(G):
    """Eq. (3.15): M = 1 + (9π/32)(1 + 5/(12G))²."""
    return 1.0 + 9.0 * np.pi / 32.0 * (1.0 + 5.0 / (12.0 * G)) ** 2


def rational_fit_nu(p_over_T, nu_c=FIT_NU_C):
    """Eq. (C.8): ν ≈ P̃(ν_c P̃² + aP̃ + b)/(P̃³ + cP̃² + dP̃ + b), P̃ = P*/T*.

    Honours ν(0) = 0, dν/dP̃(0) = 1 and ν → ν_c (C.2)-(C.4). The thesis states it is within
    1.5% of the exact inverse on 0 ≤ ν ≤ 0.6; that holds for g₀ with the Torquato
    correction (tests/unit/test_closures.py measures it).
    """
    p = np.asarray(p_over_T, dtype=float)
    return p * (nu_c * p**2 + FIT_A * p + FIT_B) / (p**3 + FIT_C * p**2 + FIT_D * p + FIT_B)


class JenkinsRichman(TransportCoefficients):
    """Jenkins & Richman (1985) constitutive relations, Eqs. (3.6)-(3.10) with (3.13)-(3.15).

    In units of ρ_s, σ and w = √T, with ρ = ρ_s ν and G = ν g₀:
    P = 4ρFGT (3.6), λ = 8/(3√π) ρσG T^½ (3.7), η = 8J/(5√π) ρσG T^½ (3.8),
    κ = 4M/√π ρσG T^½ (3.9), γ = 24/√π (1 − e) ρ T^{3/2} G/σ (3.10). Valid to lowest order in
    1 − e (slightly inelastic spheres); the bulk viscosity (3.7) does not enter unidirectional
    flows, only the developing ones of Chapter 5.
    """

    name: ClassVar[str] = "jenkins_richman"
    reference: ClassVar[str] = "Eqs. (3.6)-(3.10), (3.13)-(3.15)"
    validity: ClassVar[dict] = {"e_eff": (0.5, 1.0)}

    def pressure(self, nu, G):
        return 4.0 * nu * F(G) * G

    def viscosity(self, nu, G):
        return 8.0 * J(G) / (5.0 * SQRT_PI) * nu * G

    def conductivity(self, nu, G):
        return 4.0 * M(G) / SQRT_PI * nu * G

    def bulk_viscosity(self, nu, G):
        return 8.0 / (3.0 * SQRT_PI) * nu * G

    def dissipation(self, nu, G, e_eff):
        return 24.0 / SQRT_PI * (1.0 - e_eff) * nu * G

    def seed_volume_fraction(self, p_over_T, nu_max):
        """Appendix C rational fit (C.8), clipped inside (0, ν_max)."""
        return np.clip(rational_fit_nu(p_over_T, min(nu_max, FIT_NU_C)), 1e-14, 0.999 * nu_max)

    def seed_symbolic(self, p_over_T, nu_max):
        """(C.8), as above (the compiled kernels clip it the same way)."""
        p, nu_c = p_over_T, min(nu_max, FIT_NU_C)
        return p * (nu_c * p**2 + FIT_A * p + FIT_B) / (p**3 + FIT_C * p**2 + FIT_D * p + FIT_B)

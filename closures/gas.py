"""Gas–particle closures of thesis Chapter 4, §4.1 (Eqs. 4.7-4.11, 4.17): the thesis's
correlations for the four closure families of the gas pack (granulex.gas.families):

* ``viscous_dissipation``: :class:`SanganiStokes` (Re_T → 0) and :class:`VerbergKoch`
  (finite Re_T, Eq. 4.7);
* ``drag``: :class:`KochSanganiCarman` (Eq. 4.10 for ν < 0.4, Eq. 4.11 above, joined
  continuously);
* ``relative_motion_production``: :class:`KochSanganiProduction` (Eq. 4.9);
* ``suspension_viscosity``: :class:`HappelBrenner` (Eq. 4.17).

Arguments are dimensionless and complex-step safe, as the families require.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from granulex.core.numerics import cwhere
from granulex.gas.families import Drag, RelativeMotionProduction, SuspensionViscosity, ViscousDissipation

SQRT_PI = np.sqrt(np.pi)
SQRT_2 = np.sqrt(2.0)


def _xlogx(x):
    """x ln x, continued by its limit 0 at x = 0 (complex-step safe away from 0)."""
    x = np.asarray(x)
    zero = x == 0
    return cwhere(zero, 0.0 * x, x * np.log(cwhere(zero, 1.0, x)))


def _dilute_terms(nu):
    """1 + (3/√2) ν^½ + (135/64) ν ln ν: the dilute expansion shared by (4.7) and (4.10)."""
    return 1.0 + 3.0 / SQRT_2 * np.sqrt(nu) + 135.0 / 64.0 * _xlogx(nu)


# =========================================================================== viscous dissipation
# Eq. (4.7) constants (Verberg & Koch's lattice-Boltzmann fit, as printed in the thesis).
VK_LINEAR_S, VK_LINEAR_L = 7.4221, 14.7569
VK_KS = (3.1490, -8.5426, 24.9271)
VK_KL = (2.2423, -7.1515, 19.9250)


def _poly(nu, c):
    return nu * (c[0] + c[1] * nu + c[2] * nu**2)


def R_diss_s(nu, G, eps_m):
    """R_diss,s = 1 + (3/√2)ν^½ + (135/64)ν ln ν + 7.4221ν + G ln(1/ε_m)."""
    return _dilute_terms(nu) + VK_LINEAR_S * nu - G * np.log(eps_m)


def R_diss_l(nu, G, eps_m):
    """R_diss,l = 1 + (3/√2)ν^½ + (135/64)ν ln ν + 14.7569ν + G ln(1/ε_m)."""
    return _dilute_terms(nu) + VK_LINEAR_L * nu - G * np.log(eps_m)


def K_s(nu):
    """K_s(ν) = ν (3.1490 − 8.5426ν + 24.9271ν²)."""
    return _poly(nu, VK_KS)


def K_l(nu):
    """K_l(ν) = ν (2.2423 − 7.1515ν + 19.9250ν²)."""
    return _poly(nu, VK_KL)


def Re_T0(nu):
    """Re_T,0 = (R_diss,l − R_diss,s)/(K_s − K_l): where the two lines of (4.7) cross.

    R_diss,l − R_diss,s = (14.7569 − 7.4221)ν, so Re_T,0 depends on ν only (≈ 9.0 at ν = 0.1,
    ≈ 6.4 at ν = 0.4); K_s − K_l > 0 for every ν.
    """
    return (VK_LINEAR_L - VK_LINEAR_S) / ((VK_KS[0] - VK_KL[0]) + (VK_KS[1] - VK_KL[1]) * nu
                                          + (VK_KS[2] - VK_KL[2]) * nu**2)


class SanganiStokes(ViscousDissipation):
    """R_diss at vanishing Reynolds number, Sangani et al. (1996): Eq. (4.7) at Re_T → 0.

    R_diss = R_diss,s = 1 + (3/√2)ν^½ + (135/64)ν ln ν + 7.4221ν + G(ν) ln(1/ε_m).

    The thesis gives Sangani et al.'s Re = 0 result only through this limit of the
    Verberg–Koch fit; ``Re_T`` is accepted and ignored. The lubrication term G ln(1/ε_m)
    is the ε_m ≪ 1 asymptote of the non-continuum cut-off.
    """

    name: ClassVar[str] = "sangani_stokes"
    reference: ClassVar[str] = "Eq. (4.7) with Re_T → 0 (R_diss,s; Sangani et al. [107])"
    # ν: the ν^½ and ν ln ν terms are the exact dilute expansion, the linear term was fitted
    # on 0.1 ≤ ν ≤ 0.4. Re_T: declared here (not in the thesis) as where the neglected
    # K_s Re_T of (4.7) stays below ~3.3% of R_diss,s (any ε_m ≤ 1, 0.1 ≤ ν ≤ 0.4).
    validity: ClassVar[dict] = {"nu": (0.0, 0.4), "Re_T": (0.0, 0.1), "eps_m": (0.0, 1.0)}

    def R_diss(self, nu, G, eps_m, Re_T=0.0):
        return R_diss_s(nu, G, eps_m)


class VerbergKoch(ViscousDissipation):
    """Verberg & Koch's fit of the viscous dissipation at finite Reynolds number, Eq. (4.7).

    R_diss = R_diss,0(ν) + K(ν) Re_T with

    Re_T ≤ Re_T,0:  R_diss,0 = R_diss,s (… + 7.4221ν …), K = K_s = ν(3.1490 − 8.5426ν + 24.9271ν²);
    Re_T >  Re_T,0: R_diss,0 = R_diss,l (… + 14.7569ν …), K = K_l = ν(2.2423 − 7.1515ν + 19.9250ν²);
    Re_T,0 = (R_diss,l − R_diss,s)/(K_s − K_l), Re_T = ρ_g σ T^½/µ_g.

    The branches cross at Re_T,0, so R_diss is continuous there (a kink: slope K_s → K_l);
    equivalently R_diss = min(R_diss,s + K_s Re_T, R_diss,l + K_l Re_T). Within ±6% of the
    lattice-Boltzmann data for 0 ≤ Re_T ≤ 40, 0.1 ≤ ν ≤ 0.4 (thesis Fig. 4.1).
    """

    name: ClassVar[str] = "verberg_koch"
    reference: ClassVar[str] = "Eq. (4.7)"
    validity: ClassVar[dict] = {"nu": (0.1, 0.4), "Re_T": (0.0, 40.0), "eps_m": (0.0, 1.0)}

    @staticmethod
    def Re_T0(nu):
        return Re_T0(nu)

    def R_diss_0(self, nu, G, eps_m, Re_T):
        """R_diss,0 of the branch selected by Re_T."""
        return cwhere(np.real(Re_T) <= np.real(Re_T0(nu)), R_diss_s(nu, G, eps_m), R_diss_l(nu, G, eps_m))

    def K(self, nu, Re_T):
        """K(ν) of the branch selected by Re_T."""
        return cwhere(np.real(Re_T) <= np.real(Re_T0(nu)), K_s(nu), K_l(nu))

    def R_diss(self, nu, G, eps_m, Re_T=0.0):
        small = R_diss_s(nu, G, eps_m) + K_s(nu) * Re_T
        large = R_diss_l(nu, G, eps_m) + K_l(nu) * Re_T
        return cwhere(np.real(Re_T) <= np.real(Re_T0(nu)), small, large)


# =========================================================================== drag
KS_SWITCH = 0.4


def R_drag_koch_sangani(nu):
    """Eq. (4.10): [1 + 3(ν/2)^½ + (135/64)ν ln ν + 17.14ν] / [1 + 0.681ν − 8.48ν² + 8.16ν³]."""
    return (_dilute_terms(nu) + 17.14 * nu) / (1.0 + 0.681 * nu - 8.48 * nu**2 + 8.16 * nu**3)


def R_drag_carman(nu, offset):
    """Eq. (4.11): 10ν/(1 − ν)³ + offset (the thesis prints offset = 0.7)."""
    return 10.0 * nu / (1.0 - nu) ** 3 + offset


#: The offset that makes (4.11) meet (4.10) exactly at ν = 0.4: 0.722575…; the thesis rounds it to 0.7.
CARMAN_OFFSET = float(R_drag_koch_sangani(KS_SWITCH) - R_drag_carman(KS_SWITCH, 0.0))


class KochSanganiCarman(Drag):
    """Koch & Sangani (4.10) for ν < 0.4, Carman (4.11) for ν ≥ 0.4.

    The thesis adds a constant 0.7 to Carman's 10ν/(1 − ν)³ "to match the two equations at
    ν = 0.4". The exact matching constant is R_drag,KS(0.4) − 10(0.4)/0.6³ = 0.722575…
    (:data:`CARMAN_OFFSET`), which this class uses by default, so R_drag is continuous at
    ν = 0.4 to round-off (its slope is nearly continuous too: dR_drag/dν ≈ 139.5 below, 138.9
above). Set ``carman_offset = 0.7``
    in a subclass for the thesis's rounded value (a jump of 0.0225, 0.12%).
    """

    name: ClassVar[str] = "koch_sangani_carman"
    reference: ClassVar[str] = "Eqs. (4.10)-(4.11)"
    # (4.10) is stated for 0 < ν < 0.4, Carman's packed-bed law above; 0.64 is random close packing.
    validity: ClassVar[dict] = {"nu": (0.0, 0.64)}
    nu_switch: ClassVar[float] = KS_SWITCH
    carman_offset: ClassVar[float] = CARMAN_OFFSET

    def R_drag(self, nu):
        return cwhere(np.real(nu) < self.nu_switch, R_drag_koch_sangani(nu), R_drag_carman(nu, self.carman_offset))


# =========================================================================== relative-motion production
class KochSanganiProduction(RelativeMotionProduction):
    """Koch & Sangani's S*, Eq. (4.9): S*(ν) = ν R_drag² / [2√π G(ν) (1 + 3.5ν^½ + 5.9ν)].

    With G = ν g₀, S* = R_drag²/[2√π g₀ (1 + 3.5ν^½ + 5.9ν)] → 1/(2√π) as ν → 0.
    """

    name: ClassVar[str] = "koch_sangani_production"
    reference: ClassVar[str] = "Eqs. (4.8)-(4.9)"
    # Koch & Sangani's analysis accompanies (4.10), stated for 0 < ν < 0.4.
    validity: ClassVar[dict] = {"nu": (0.0, 0.4)}

    def S_star(self, nu, G, R_drag):
        return nu * R_drag**2 / (2.0 * SQRT_PI * G * (1.0 + 3.5 * np.sqrt(nu) + 5.9 * nu))


# =========================================================================== suspension viscosity
class HappelBrenner(SuspensionViscosity):
    """Happel & Brenner's suspension viscosity, Eq. (4.17): R_µ(ν) = exp(4.58ν)."""

    name: ClassVar[str] = "happel_brenner"
    reference: ClassVar[str] = "Eqs. (4.15)-(4.17)"
    # "fits experimental data well in the moderate range ν ≲ 0.4" (thesis, after Eq. 4.17)
    validity: ClassVar[dict] = {"nu": (0.0, 0.4)}

    def R_mu(self, nu):
        return np.exp(4.58 * nu)

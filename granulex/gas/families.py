"""The closure families of the gas pack (thesis Chapter 4, §4.1), as abstract classes.

Users implement a family by subclassing it (and registering the class in
``granulex.closures``); the thesis's correlations are in ``granulex.closures.gas``. Each
family is defined by the rate it closes:

* ``viscous_dissipation`` — R_diss in γ_vis = 54 µ_g T ν R_diss/σ² (Sangani et al., §4.1);
* ``drag`` — R_drag in β = 18 µ_g ν (1 − ν)² R_drag/σ² (after Eq. 4.3);
* ``relative_motion_production`` — S*(ν) in γ_rel (Eq. 4.8);
* ``suspension_viscosity`` — R_µ = µ_mixture/µ_g in the stresses (4.15)-(4.16).

Closure methods take dimensionless arguments (volume fraction ν, G = ν g₀(ν) from the
scene's radial distribution, lubrication cut-off ε_m, Reynolds number Re_T) and are
complex-step safe. The dimensional helpers below are plain arithmetic, so they accept SI
floats, numpy arrays or pint Quantities.
"""

from __future__ import annotations

import abc
from typing import ClassVar

import numpy as np

from ..physics.closures import Closure


# =========================================================================== helpers
def reynolds_number(rho_g, sigma, T, mu_g):
    """Re_T ≡ ρ_g σ T^½ / µ_g (after Eq. 4.7); T is the granular temperature."""
    return rho_g * sigma * T**0.5 / mu_g


def viscous_dissipation_rate(mu_g, T, nu, sigma, R_diss):
    """γ_vis = 54 µ_g T ν R_diss / σ² (Sangani et al., §4.1) [W/m³ in SI]."""
    return 54.0 * mu_g * T * nu * R_diss / sigma**2


def drag_coefficient(mu_g, nu, sigma, R_drag):
    """β ≡ 18 µ_g ν (1 − ν)² R_drag / σ² (after Eq. 4.3) [kg/(m³ s) in SI]."""
    return 18.0 * mu_g * nu * (1.0 - nu) ** 2 * R_drag / sigma**2


def relative_motion_production_rate(mu_g, nu, rho_s, sigma, T, S_star, slip_squared):
    """Eq. (4.8): γ_rel = 162 µ_g² ν (1 − ν)² S*(ν) (u_g − u_s)·(u_g − u_s) / (ρ_s σ³ T^½).

    ``slip_squared`` is (u_g − u_s)·(u_g − u_s); in a unidirectional flow, (u_g − u_s)².
    """
    return 162.0 * mu_g**2 * nu * (1.0 - nu) ** 2 * S_star * slip_squared / (rho_s * sigma**3 * T**0.5)


def mixture_stress(R_mu, mu_g, grad_ug):
    """Eq. (4.16): T_gs + T_g = R_µ µ_g [∇u_g + (∇u_g)ᵀ − (2/3)(∇·u_g) I].

    ``grad_ug`` has shape (..., 3, 3) (or (..., n, n)); the result has the same shape.
    """
    g = grad_ug if hasattr(grad_ug, "shape") else np.asarray(grad_ug)  # keeps pint Quantities
    n = g.shape[-1]
    div = sum(g[..., i, i] for i in range(n))[..., None, None]  # np.trace does not keep pint units
    return R_mu * mu_g * (g + np.swapaxes(g, -1, -2) - 2.0 / 3.0 * div * np.eye(n))


def stress_split(nu, total):
    """Eq. (4.15): T_gs/ν = T_g/(1 − ν), with T_gs + T_g = ``total`` (Eq. 4.16).

    Returns (T_gs, T_g) = (ν total, (1 − ν) total): the gas-transmitted stress on the solids
    and the gas-phase stress.
    """
    return nu * total, (1.0 - nu) * total


def shear_stresses(nu, R_mu, mu_g, dug_dy):
    """(4.15)-(4.16) in a unidirectional shear flow u_g(y): the xy components (T_gs, T_g) of
    R_µ µ_g du_g/dy split in proportion to ν and 1 − ν."""
    return stress_split(nu, R_mu * mu_g * dug_dy)


# =========================================================================== families
class ViscousDissipation(Closure):
    """Viscous dissipation of fluctuation energy: γ_vis = 54 µ_g T ν R_diss/σ².

    Subclasses implement :meth:`R_diss` (dimensionless, complex-safe).
    """

    family: ClassVar[str] = "viscous_dissipation"

    @abc.abstractmethod
    def R_diss(self, nu, G, eps_m, Re_T=0.0):
        """R_diss(ν, G = ν g₀, ε_m, Re_T)."""

    def gamma_vis(self, mu_g, T, nu, sigma, G, eps_m, Re_T=0.0):
        return viscous_dissipation_rate(mu_g, T, nu, sigma, self.R_diss(nu, G, eps_m, Re_T))


class Drag(Closure):
    """Gas–particle drag: β = 18 µ_g ν (1 − ν)² R_drag(ν)/σ². Subclasses implement :meth:`R_drag`,
    normalised so that R_drag → 1 (Stokes drag on an isolated sphere) as ν → 0."""

    family: ClassVar[str] = "drag"

    @abc.abstractmethod
    def R_drag(self, nu):
        """R_drag(ν), complex-safe."""

    def beta(self, mu_g, nu, sigma):
        return drag_coefficient(mu_g, nu, sigma, self.R_drag(nu))


class RelativeMotionProduction(Closure):
    """Production of fluctuation energy by the mean gas–solid slip, Eq. (4.8), through S*(ν).
    Subclasses implement :meth:`S_star`."""

    family: ClassVar[str] = "relative_motion_production"

    @abc.abstractmethod
    def S_star(self, nu, G, R_drag):
        """S*(ν; G = ν g₀, R_drag), complex-safe."""

    def gamma_rel(self, mu_g, nu, rho_s, sigma, T, G, R_drag, slip_squared):
        return relative_motion_production_rate(mu_g, nu, rho_s, sigma, T, self.S_star(nu, G, R_drag),
                                               slip_squared)


class SuspensionViscosity(Closure):
    """Ratio R_µ(ν) of the suspension viscosity to µ_g, entering the stresses (4.15)-(4.16)."""

    family: ClassVar[str] = "suspension_viscosity"

    @abc.abstractmethod
    def R_mu(self, nu):
        """R_µ(ν), complex-safe."""

    def stresses(self, nu, mu_g, grad_ug):
        """(T_gs, T_g) from (4.15)-(4.16) for a velocity-gradient tensor ∇u_g."""
        return stress_split(nu, mixture_stress(self.R_mu(nu), mu_g, grad_ug))


#: family -> (abstract class, default registry name), chosen in a scene's [closures]
FAMILIES = {
    "viscous_dissipation": (ViscousDissipation, "verberg_koch"),
    "drag": (Drag, "koch_sangani_carman"),
    "relative_motion_production": (RelativeMotionProduction, "koch_sangani_production"),
    "suspension_viscosity": (SuspensionViscosity, "happel_brenner"),
}

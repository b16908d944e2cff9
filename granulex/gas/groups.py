"""The gas part of a problem: the dimensionless groups of Chapter 4 and the gas closures."""

from __future__ import annotations

import warnings
from typing import ClassVar

import numpy as np
from attrs import define

from ..core.errors import ClosureValidityWarning, SceneError
from ..physics.problem import ProblemPart
from .families import FAMILIES


@define(frozen=True)
class GasGroups(ProblemPart):
    """The thesis's groups, with H the flow width and U the reference velocity (§4.2.1):
    St = ρ_s σ² U/(18 µ_g H), Re = ρ_g σ² U/(4 µ_g H) (Sangani et al.'s Re with Γ = U/H),
    ε_m = 9.76 λ_g/σ (4.4; None without a gas pressure) and R_τ = −(dP_g/dx)/(ρ_s σ (U/H)²);
    the four gas closures; and the SI scales µ_g, ρ_g. Quantities that also depend on H (in
    σ) take it from the problem, whose H a continuation may change at fixed St."""

    St: float
    Re: float
    eps_m: float | None
    R_tau: float
    viscous_dissipation: object
    drag: object
    relative_motion_production: object
    suspension_viscosity: object
    mu_g_Pa_s: float
    rho_g_kg_per_m3: float
    name: ClassVar[str] = "gas"

    @property
    def closures(self) -> dict:
        return {family: getattr(self, family) for family in FAMILIES}

    @property
    def scales(self) -> dict:
        return {"mu_g_Pa_s": self.mu_g_Pa_s, "rho_g_kg_per_m3": self.rho_g_kg_per_m3}

    def mu_g(self, H: float) -> float:
        """µ_g/(ρ_s σ U) = 1/(18 St H/σ)."""
        return 1.0 / (18.0 * self.St * H)

    @property
    def rho_g(self) -> float:
        """ρ_g/ρ_s = (2/9) Re/St."""
        return 2.0 * self.Re / (9.0 * self.St)

    def dpg_dx(self, H: float) -> float:
        """(dP_g/dx) σ/(ρ_s U²) = −R_τ/(H/σ)²."""
        return -self.R_tau / H**2

    @staticmethod
    def Y_prime(H: float) -> float:
        """Y'/σ: the distance between the crests of the boundaries, a radius beyond each flow boundary."""
        return H + 1.0

    def St_prime(self, H: float) -> float:
        """Verberg & Koch's St' = ρ_s σ² U/(18 µ_g Y') (4.25)."""
        return self.St * H / self.Y_prime(H)

    def Re_prime(self, H: float) -> float:
        """Verberg & Koch's Re' = ρ_g σ² U/(4 µ_g Y') (4.24)."""
        return self.Re * H / self.Y_prime(H)

    def groups(self, H: float) -> dict:
        return {"St": self.St, "Re": self.Re, "St_prime": self.St_prime(H), "Re_prime": self.Re_prime(H),
                "eps_m": self.eps_m, "R_tau": self.R_tau, "mu_g_over_rho_s_sigma_U": self.mu_g(H),
                "rho_g_over_rho_s": self.rho_g}


def groups_from_scene(scene, base) -> GasGroups:
    """The dimensionless gas groups and closures of a scene with a [gas] table (§4.2.1), for
    the base flow problem ``base`` (its H and U); warns where ν̄ or ε_m leaves a closure's
    validity range."""
    part, p = scene.part("gas"), scene.reference_phase
    gas = part.gas
    sigma = p.diameter
    U = base.scales["U_m_per_s"]
    H_m = base.H * sigma
    St = p.density * sigma**2 * U / (18.0 * gas.viscosity * H_m)
    Re = gas.density * sigma**2 * U / (4.0 * gas.viscosity * H_m)
    R_tau = 0.0 - part.pressure_gradient / (p.density * sigma * (U / H_m) ** 2)  # no −0.0
    eps_m = part.lubrication_cutoff  # an explicit ε_m, or (4.4) from the mean free path
    if eps_m is None and gas.pressure is not None:
        eps_m = gas.lubrication_cutoff(sigma)
        if not eps_m < 1.0:
            raise SceneError("gas.pressure", gas.pressure,
                             f"a pressure at which the lubrication cut-off ε_m = 9.76 λ_g/σ (4.4) is below 1 "
                             f"(it is {eps_m:.3g}: λ_g = {gas.mean_free_path:.3g} m against σ = {sigma:.3g} m, "
                             "a rarefied gas the viscous_dissipation closures do not describe)")
        eps_m = float(eps_m)
    closures = {}
    for family in FAMILIES:
        closure = scene.closure(family)
        closures[family] = closure
        values = {"nu": base.nu_bar, **({"eps_m": eps_m} if eps_m is not None else {})}
        for message in closure.check_validity(**values):
            warnings.warn(f"flow.mean_volume_fraction: {message}", ClosureValidityWarning, stacklevel=4)
    return GasGroups(St, Re, eps_m, R_tau, mu_g_Pa_s=gas.viscosity, rho_g_kg_per_m3=gas.density, **closures)


def side_wall_k(W, nu, R_drag, R_mu):
    """k = (W/σ)[18ν(1 − ν)R_drag/R_µ]^½ of (4.44): W over the depth of the gas's boundary
    layer at a side wall."""
    return W * np.sqrt(18.0 * nu * (1.0 - nu) * R_drag / R_mu)

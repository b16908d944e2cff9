"""Wall flux models of Chapter 2: bumpy frictionless walls, flat frictional walls, and their
superposition at bumpy frictional walls.

All functions are dimensionless (velocities in U; see
:class:`granulex.physics.boundaries.Wall`) and complex-safe. ``v`` is the velocity of the
wall relative to the flow; ``w = √T``.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from attrs import define, field

from granulex.core import units
from granulex.core.errors import SceneError
from granulex.core.numerics import cmin, csign
from granulex.physics.boundaries import Wall, compiled_form_of
from granulex.physics.phases import SolidPhase

from ._generated import bumpy_kernels, sphere_kernels

SQRT_2_PI = np.sqrt(2.0 / np.pi)


def _restitution(prefix, t):
    return units.number(f"{prefix}.restitution", t.get("restitution", 1.0), low=0, high=1, low_open=True,
                        what="a coefficient of restitution")


@define(frozen=True)
class BumpyFrictionlessWall(Wall):
    """Cylindrical bumps of diameter d and gap s (in σ); smooth, inelastic impacts (e_w).

    Large-slip results of §2.1 with sin θ = (d + s)/(d + σ):
    N = ½(1 + e_w)ρχT(1 + v² sin²θ/(3T))  (normal part of Eq. 2.18),
    S/N = √(2/π)(θ csc θ − cos θ)(v/√T)/(1 + v² sin²θ/(3T))  (Eq. 2.20),
    Q = ½(1 + e_w)ρχT^{3/2} √(2/π)[(θ csc θ − cos θ)v²/T − θ csc θ (1 − e_w)]  (Eq. 2.21).
    Valid for moderate bumpiness (sin θ = O(ε^¼)), v/√(2T) = O(1) and 1 − e_w = O(ε).
    """

    bump_diameter: float
    gap: float
    restitution: float
    name: ClassVar[str] = "bumpy_frictionless"
    reference: ClassVar[str] = "Eqs. (2.18)-(2.21)"

    def __attrs_post_init__(self):
        if not 0.0 < self.sin_theta <= 1.0:
            raise SceneError("bump_gap", self.gap, f"a gap smaller than one sphere diameter (sin θ = "
                                                   f"{self.sin_theta:.3g} must lie in (0, 1])")

    @property
    def inelastic(self) -> bool:
        return self.restitution < 1.0

    @property
    def centre_offset(self) -> float:
        return 0.5 * (self.bump_diameter + 1.0)

    @property
    def sin_theta(self) -> float:
        return (self.bump_diameter + self.gap) / (self.bump_diameter + 1.0)

    @property
    def theta(self) -> float:
        return float(np.arcsin(self.sin_theta))

    @property
    def _a(self) -> float:  # θ csc θ − cos θ
        return self.theta / self.sin_theta - np.cos(self.theta)

    def _growth(self, v, w):  # 1 + v² sin²θ / (3T)
        return 1.0 + (v * self.sin_theta) ** 2 / (3.0 * w**2)

    def normal_stress_factor(self, v, w):
        return (1.0 + self.restitution) * self._growth(v, w)

    # S/N and Q/(N√T) and their derivatives come from the kernels generated from the
    # symbolic derivation (granulex.symbolic.bumpy); see geometries/_generated/
    def stress_ratio(self, v, w):
        return bumpy_kernels.stress_ratio(v, w, self.sin_theta)

    def energy_flux(self, v, w):
        return bumpy_kernels.energy_flux(v, w, self.sin_theta, self.restitution)

    def flux_factor(self, v, w):
        """Q/(½ρχT^{3/2}) of Eq. (2.21)."""
        return self.energy_flux(v, w) * self.normal_stress_factor(v, w)

    def stress_ratio_derivatives(self, v, w):
        """(∂(S/N)/∂v, ∂(S/N)/∂w), generated."""
        return bumpy_kernels.stress_ratio_dv(v, w, self.sin_theta), bumpy_kernels.stress_ratio_dw(v, w, self.sin_theta)

    def energy_flux_derivatives(self, v, w):
        """(∂(Q/(N√T))/∂v, ∂(Q/(N√T))/∂w), generated."""
        e = self.restitution
        return (bumpy_kernels.energy_flux_dv(v, w, self.sin_theta, e),
                bumpy_kernels.energy_flux_dw(v, w, self.sin_theta, e))

    def compiled_form(self):
        return "bumpy_cylinders", (self.sin_theta, self.restitution)

    def max_stress_ratio(self) -> tuple[float, float]:
        """Eq. (2.22): (S/N)_max = √(3/(2π))(θ csc θ − cos θ)/sin θ, at v/√T = √3/sin θ."""
        return float(np.sqrt(3.0 / (2.0 * np.pi)) * self._a / self.sin_theta), float(np.sqrt(3.0) / self.sin_theta)

    def max_energy_flux(self) -> float:
        """Eq. (2.23): (Q/(N√T))_max = 3√(2/π)(θ csc θ − cos θ)/sin²θ (elastic limit, v → ∞)."""
        return float(3.0 * SQRT_2_PI * self._a / self.sin_theta**2)

    def describe(self):
        return {"type": self.name, "reference": self.reference, "bump_diameter_over_sigma": self.bump_diameter,
                "gap_over_sigma": self.gap, "sin_theta": self.sin_theta, "restitution": self.restitution}

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase):
        d = units.quantity(f"{prefix}.bump_diameter", t.get("bump_diameter"), "[length]", positive=True)
        s = units.quantity(f"{prefix}.bump_gap", t.get("bump_gap", "0 m"), "[length]", nonnegative=True)
        sigma = particles.diameter
        try:
            return cls(float(d.magnitude) / sigma, float(s.magnitude) / sigma, _restitution(prefix, t))
        except SceneError as err:
            raise SceneError(f"{prefix}.bump_gap", t.get("bump_gap"), err.expected) from None


@define(frozen=True)
class FlatFrictionalWall(Wall):
    """A flat wall with Walton's impact law: restitution e, friction μ, tangential restitution β₀.

    Stress ratio, Jenkins (1992) as Eq. (2.88), with μ̄₀ = (mσ²/(4I) + 1)(1 + e)μ/(1 + β₀)
    (§2.2; = (7/2)(1 + e)μ/(1 + β₀) for homogeneous spheres):
    S/N = √(3/2)(μ/μ̄₀) g/√(2T) if g/√(2T) ≤ √(2/3) μ̄₀, else μ (sign of the slip g).
    Energy flux: friction alone, Jenkins & Louge (1997) as Eq. (2.89),
    φ_F = (π/2)^{3/2} μ (g²/(3T) − 1) if g²/(3T) ≤ 1 + 28μ/(3π²), else √(2/π)(7/3)μ².
    (2.89) prints φ_F as Q_F/(½ρχT^{3/2}); the thesis uses that scale for the flat contact's
    N√T (it converts (B.4) into (2.89) that way, and the side-wall form (3.28) multiplies
    φ_F by P w), so we take Q_F = φ_F N√T with N = ½(1 + e)ρχT. The inelastic loss is
    −½ρχT^{3/2}(1 − e²)√(2/π), i.e. −√(2/π)(1 − e) N√T. As side walls (N = P) this is
    (3.28) without the stray 7μ² of the extracted text (docs/theory.md), and the stress
    ratio is (3.27) with (1 + e) kept where (3.27) writes 2.
    Valid for small μ and 1 − e; particle spin ignored.
    """

    restitution: float
    friction: float = 0.0
    tangential_restitution: float = 0.0
    inertia_factor: float = 3.5  # mσ²/(4I) + 1 for homogeneous spheres
    name: ClassVar[str] = "flat"
    reference: ClassVar[str] = "Eqs. (2.88)-(2.89), (3.27)-(3.28)"

    @property
    def frictional(self) -> bool:
        return self.friction > 0

    @property
    def inelastic(self) -> bool:
        return self.restitution < 1.0

    @property
    def mu_bar0(self) -> float:
        return self.inertia_factor * (1.0 + self.restitution) * self.friction / (1.0 + self.tangential_restitution)

    def normal_stress_factor(self, v, w):
        return (1.0 + self.restitution) + 0.0 * v

    def stress_ratio(self, v, w):
        if self.friction == 0.0:
            return 0.0 * v
        xi = v / (np.sqrt(2.0) * w)
        sticking = np.sqrt(1.5) * (self.friction / self.mu_bar0) * xi
        return csign(v) * cmin(csign(v) * sticking, self.friction + 0.0 * v)

    def switches(self, v, w):
        if self.friction == 0.0:
            return {}
        sticking = np.sqrt(1.5) * (self.friction / self.mu_bar0) * v / (np.sqrt(2.0) * w)
        x = v**2 / (3.0 * w**2)
        return {"sticking to sliding contacts (2.88)": csign(v) * sticking - self.friction,
                "the friction flux saturates (2.89)": (np.pi / 2.0) ** 1.5 * self.friction * (x - 1.0)
                - SQRT_2_PI * 7.0 / 3.0 * self.friction**2}

    def friction_coefficient_flux(self, v, w):
        """φ_F of Eq. (2.89): the friction flux Q_F in units of N√T of the flat contact."""
        mu = self.friction
        if mu == 0.0:
            return 0.0 * v
        x = v**2 / (3.0 * w**2)
        return cmin((np.pi / 2.0) ** 1.5 * mu * (x - 1.0), SQRT_2_PI * 7.0 / 3.0 * mu**2 + 0.0 * v)

    def friction_flux(self, v, w):
        """Q_F/(½ρχT^{3/2}) = (1 + e) φ_F, friction alone (see the class docstring)."""
        return (1.0 + self.restitution) * self.friction_coefficient_flux(v, w)

    def energy_flux(self, v, w):
        inelastic = -(1.0 - self.restitution**2) * SQRT_2_PI
        return (self.friction_flux(v, w) + inelastic) / self.normal_stress_factor(v, w)

    def compiled_form(self):
        if self.friction == 0.0:
            return "flat_frictionless", (self.restitution,)
        return "flat", (self.restitution, self.friction, self.mu_bar0)

    def describe(self):
        return {"type": self.name, "reference": self.reference, "restitution": self.restitution,
                "friction": self.friction, "tangential_restitution": self.tangential_restitution}

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase):
        mu = units.number(f"{prefix}.friction", t.get("friction", 0.0), low=0, what="a friction coefficient")
        b0 = units.number(f"{prefix}.tangential_restitution", t.get("tangential_restitution", 0.0), low=-1,
                          high=1, what="a tangential restitution")
        return cls(_restitution(prefix, t), mu, b0)


@define(frozen=True)
class SuperposedWall(Wall):
    """A bumpy frictional wall as the superposition of a bumpy frictionless wall (bumps) and a
    flat frictional wall (friction), §2.4.

    Rule "stress_ratios" (the thesis's choice): S/N = (S/N)^B + (S/N)^F (Eq. 2.86) and
    Q = Q^B + Q^F (Eq. 2.87), the frictional parts from Eqs. (2.88)-(2.89) with the
    bump-averaged contact slip ḡ₀ = v (mean particle spin not modelled). Q^B already holds
    the inelastic loss, so only the friction part of the flat wall's flux is added.
    Rule "stresses" (Jenkins 1992): the stresses superpose, S = S^B + (S/N)^F N_flat with
    the flat contact's normal stress N_flat = ½(1 + e)ρχT, and N = N^B; so the friction
    part of S/N is (S/N)^F/(1 + v² sin²θ/(3T)). The fluxes superpose the same way in both.
    """

    bumps: BumpyFrictionlessWall
    friction_part: FlatFrictionalWall | None = None
    rule: str = field(default="stress_ratios")
    name: ClassVar[str] = "bumpy"
    reference: ClassVar[str] = "Eqs. (2.20)-(2.21), (2.86)-(2.89)"
    rules: ClassVar[tuple[str, ...]] = ("stress_ratios", "stresses")

    def __attrs_post_init__(self):
        if self.rule not in self.rules:
            raise SceneError("superposition", self.rule, f"one of {', '.join(self.rules)}")

    @property
    def frictional(self) -> bool:
        return self.friction_part is not None and self.friction_part.frictional

    @property
    def inelastic(self) -> bool:
        return self.bumps.inelastic

    @property
    def centre_offset(self) -> float:
        return self.bumps.centre_offset

    def normal_stress_factor(self, v, w):
        return self.bumps.normal_stress_factor(v, w)

    def stress_ratio(self, v, w):
        ratio = self.bumps.stress_ratio(v, w)
        if self.frictional:
            friction = self.friction_part.stress_ratio(v, w)
            if self.rule == "stresses":
                friction = friction * self.friction_part.normal_stress_factor(v, w) / self.bumps.normal_stress_factor(v, w)
            ratio = ratio + friction
        return ratio

    def energy_flux(self, v, w):
        q = self.bumps.flux_factor(v, w)
        if self.frictional:
            q = q + self.friction_part.friction_flux(v, w)
        return q / self.bumps.normal_stress_factor(v, w)

    def switches(self, v, w):
        return self.friction_part.switches(v, w) if self.frictional else {}

    def compiled_form(self):
        bumps = compiled_form_of(self.bumps)
        if bumps is None or bumps[0] != "bumpy_cylinders":
            return None
        if not self.frictional:
            return bumps
        friction = compiled_form_of(self.friction_part)
        if friction is None or friction[0] != "flat":
            return None
        e_flat, mu, mu_bar0 = friction[1]
        return f"bumpy_cylinders_friction_{self.rule}", (*bumps[1], e_flat, mu, mu_bar0)

    def describe(self):
        out = self.bumps.describe()
        out.update(type=self.name, reference=self.reference, superposition=self.rule)
        if self.frictional:
            out.update(friction=self.friction_part.friction,
                       tangential_restitution=self.friction_part.tangential_restitution)
        return out


class BumpyWall(SuperposedWall):
    """Bumpy wall of cylinders, frictional or not: (2.20)-(2.21), superposed with (2.88)-(2.89)
    when the wall has friction (§2.4)."""

    name: ClassVar[str] = "bumpy"

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase):
        bumps = BumpyFrictionlessWall.from_table(t, prefix, particles)
        flat = FlatFrictionalWall.from_table(t, prefix, particles)
        rule = t.get("superposition", "stress_ratios")
        if not isinstance(rule, str) or rule not in cls.rules:
            raise SceneError(f"{prefix}.superposition", rule, f"one of {', '.join(cls.rules)}")
        return cls(bumps, flat if flat.frictional else None, rule)


@define(frozen=True)
class RandomSphereWall(Wall):
    """Bumpy wall of randomly placed spheres of diameter d and mean gap s (in σ); smooth,
    inelastic impacts (e_w). With sin θ = (d + s)/(d + σ) and c = cos θ:
    S/N = √(2/π)(2/3)(2/(1 + c) − c)(v/√T)/(1 + ¼ sin²θ v²/T)  (Eq. 2.24),
    Q/(N√T) = (S/N)(v/√T) − √(2/π)(2/(1 + c))(1 − e_w)/(1 + ¼ sin²θ v²/T)  (Eq. 2.25 with the
    √(2/π) of the margin note, which the derivation confirms, for the printed 2/√π),
    N = ½(1 + e_w)ρχT(1 + ¼ sin²θ v²/T)  (the normal stress behind 2.24-2.25).
    All are evaluated by the kernels generated from the derivation of §2.1 over spherical
    caps (granulex.symbolic.bumpy; geometries/_generated/sphere_kernels.py), so the wall needs
    no sympy. Valid, as (2.20)-(2.21), for sin θ = O(ε^¼), v/√(2T) = O(1), 1 − e_w = O(ε).
    """

    bump_diameter: float
    gap: float
    restitution: float
    name: ClassVar[str] = "bumpy_spheres"
    reference: ClassVar[str] = "Eqs. (2.24)-(2.25), derived"

    def __attrs_post_init__(self):
        if not 0.0 < self.sin_theta <= 1.0:
            raise SceneError("bump_gap", self.gap, f"a gap leaving sin θ = {self.sin_theta:.3g} in (0, 1]")

    @property
    def sin_theta(self) -> float:
        return float((self.bump_diameter + self.gap) / (self.bump_diameter + 1.0))

    @property
    def centre_offset(self) -> float:
        return 0.5 * (self.bump_diameter + 1.0)

    @property
    def inelastic(self) -> bool:
        return self.restitution < 1.0

    def normal_stress_factor(self, v, w):
        return sphere_kernels.normal_stress_factor(v, w, self.sin_theta, self.restitution)

    def stress_ratio(self, v, w):
        return sphere_kernels.stress_ratio(v, w, self.sin_theta)

    def energy_flux(self, v, w):
        return sphere_kernels.energy_flux(v, w, self.sin_theta, self.restitution)

    def stress_ratio_derivatives(self, v, w):
        """(∂(S/N)/∂v, ∂(S/N)/∂w) of Eq. (2.24), generated."""
        return sphere_kernels.stress_ratio_dv(v, w, self.sin_theta), sphere_kernels.stress_ratio_dw(v, w, self.sin_theta)

    def energy_flux_derivatives(self, v, w):
        """(∂(Q/(N√T))/∂v, ∂(Q/(N√T))/∂w) of Eq. (2.25), generated."""
        e = self.restitution
        return (sphere_kernels.energy_flux_dv(v, w, self.sin_theta, e),
                sphere_kernels.energy_flux_dw(v, w, self.sin_theta, e))

    def compiled_form(self):
        return "bumpy_spheres", (self.sin_theta, self.restitution)

    def describe(self):
        return {"type": self.name, "geometry": "spheres", "reference": self.reference,
                "bump_diameter_over_sigma": self.bump_diameter, "gap_over_sigma": self.gap,
                "sin_theta": self.sin_theta, "restitution": self.restitution}

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase):
        d = units.quantity(f"{prefix}.bump_diameter", t.get("bump_diameter"), "[length]", positive=True)
        s = units.quantity(f"{prefix}.bump_gap", t.get("bump_gap", "0 m"), "[length]", nonnegative=True)
        sigma = particles.diameter
        return cls(float(d.magnitude) / sigma, float(s.magnitude) / sigma, _restitution(prefix, t))

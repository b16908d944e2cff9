"""Closures: the correlations that close the balance equations, by family.

A closure family is an abstract class; concrete closures live in plug-in packages
(``granulex.closures`` or any outside package) and are found by name through the registry
(group ``granulex.closures``). :data:`FAMILIES` holds the families of the dry single-species
flow and their defaults in one place; a physics pack declares its own families the same way
(:attr:`granulex.physics.pack.PhysicsPack.closure_families`).

Numerical contract: closures work on dimensionless floats or numpy arrays and must accept
complex arrays (the Newton Jacobian is built by complex-step differentiation). Use
:mod:`granulex.core.numerics` (``csign``, ``cabs``, ``cmin``, ``cwhere``) instead of
``abs``/``min``/``np.sign`` on quantities that carry a derivative.
"""

from __future__ import annotations

import abc
from typing import ClassVar

import numpy as np

from ..core import registry


class Closure(abc.ABC):
    """A correlation: a registry ``name``, the thesis ``reference``, and a ``validity`` range.

    ``validity`` maps an argument name to its (low, high) interval. :meth:`check_validity`
    reports where an evaluated state leaves it (solutions carry these as warnings).
    """

    name: ClassVar[str] = ""
    family: ClassVar[str] = ""
    reference: ClassVar[str] = ""
    validity: ClassVar[dict[str, tuple[float, float]]] = {}

    def check_validity(self, **values) -> list[str]:
        out = []
        for key, (lo, hi) in self.validity.items():
            if key not in values:
                continue
            x = np.real(np.asarray(values[key], dtype=complex))
            if x.size and (x.min() < lo or x.max() > hi):
                out.append(f"{self.family} '{self.name}': {key} spans [{x.min():.4g}, {x.max():.4g}],"
                           f" outside its validity range [{lo}, {hi}] ({self.reference})")
        return out

    def describe(self) -> dict:
        return {"name": self.name, "family": self.family, "reference": self.reference,
                "validity": {k: list(v) for k, v in self.validity.items()}}


class RadialDistribution(Closure):
    """Radial distribution function at contact g₀(ν) of identical spheres.

    Subclasses implement :meth:`g0`. ``nu_max`` is the volume fraction at which the
    closure diverges or stops being physical; the solver keeps ν below it.
    """

    family: ClassVar[str] = "radial_distribution"
    nu_max: ClassVar[float] = 1.0
    #: volume fractions where g₀ changes form (a kink: continuous, with a jump in slope)
    kinks: ClassVar[tuple[float, ...]] = ()

    @abc.abstractmethod
    def g0(self, nu):
        """g₀(ν), complex-safe."""

    def G(self, nu):
        """G ≡ ν g₀(ν) (thesis §3.1.1, after Eq. 3.10)."""
        return nu * self.g0(nu)

    def g0_symbolic(self, nu, sp):
        """g₀ as a sympy expression of the symbol ``nu`` (``sp`` is the sympy module, handed in
        by the generator of the compiled kernels, granulex.symbolic.fused, so that closures
        never import it). The default evaluates :meth:`g0`, right for a closure written in
        plain arithmetic; a closure with branches returns a ``sp.Piecewise``."""
        return self.g0(nu)


class TransportCoefficients(Closure):
    """Dimensionless constitutive relations of a kinetic theory.

    With lengths in σ, velocities in U, and stresses in ρ_s U², for volume fraction ν,
    G = ν g₀ and fluctuation velocity w = √T:
    pressure P/(ρ_s T), viscosity η/(ρ_s σ w), conductivity κ/(ρ_s σ w),
    and collisional dissipation γ σ/(ρ_s w³). The bulk viscosity λ/(ρ_s σ w) is optional: only
    flows that are not unidirectional need it (the flow development of Chapter 5).
    """

    family: ClassVar[str] = "transport"

    @abc.abstractmethod
    def pressure(self, nu, G): ...

    @abc.abstractmethod
    def viscosity(self, nu, G): ...

    @abc.abstractmethod
    def conductivity(self, nu, G): ...

    @abc.abstractmethod
    def dissipation(self, nu, G, e_eff): ...

    def bulk_viscosity(self, nu, G):
        """λ/(ρ_s σ w); a closure that does not give it cannot be used where ∇·u ≠ 0."""
        raise NotImplementedError(f"the transport closure '{self.name}' gives no bulk viscosity")

    def seed_volume_fraction(self, p_over_T, nu_max):
        """A first guess of ν for a given P/(ρ_s T), refined by Newton in the model."""
        return np.clip(p_over_T, 0.0, 0.5 * nu_max)

    def seed_symbolic(self, p_over_T, nu_max):
        """The unclipped seed of :meth:`seed_volume_fraction` as an expression of the symbol
        ``p_over_T`` (for the compiled kernels, which clip it as the closure does), or None
        for the default seed P/(ρ_s T) clipped to [0, ν_max/2]."""
        return None


class EffectiveRestitution(Closure):
    """Effective coefficient of restitution of frictional impacts, replacing e in γ."""

    family: ClassVar[str] = "effective_restitution"

    @abc.abstractmethod
    def e_eff(self, e: float, mu: float, beta0: float) -> float: ...


#: family -> (abstract class, default registry name) of the dry single-species flow (§3.1)
FAMILIES: dict[str, tuple[type, str]] = {
    "radial_distribution": (RadialDistribution, "carnahan_starling_torquato"),
    "transport": (TransportCoefficients, "jenkins_richman"),
    "effective_restitution": (EffectiveRestitution, "jenkins_zhang"),
}


def resolve(family: str, name, base: type) -> type:
    """The closure class registered as ``name`` within ``family`` (its abstract class ``base``);
    an UnknownNameError naming ``closures.<family>`` offers only that family's names."""
    return registry.resolve("granulex.closures", name, field=f"closures.{family}", base=base)

"""The abstractions users subclass: Phase, Closure (and its families), Wall, Geometry.

Concrete classes live in the plug-in packages ``granulex.closures`` and
``granulex.geometries`` (or in any outside package); the framework reaches them only
through :mod:`granulex.registry`.

Numerical contract: closures and walls work on dimensionless floats or numpy arrays and
must accept complex arrays (the Newton Jacobian is built by complex-step
differentiation). Use :mod:`granulex.numerics` (``csign``, ``cabs``, ``cmin``,
``cwhere``) instead of ``abs``/``min``/``np.sign`` on quantities that carry a derivative.
"""

from __future__ import annotations

import abc
from typing import ClassVar

import numpy as np
from attrs import define, field, validators

from . import units
from .errors import SceneError


# --------------------------------------------------------------------------- phases
class Phase(abc.ABC):
    """What flows. Parameters are physical (SI) at this level."""

    kind: ClassVar[str] = "phase"


def _fraction(lo, hi, *, lo_open=False, hi_open=False):
    def check(inst, attribute, value):
        units.number(attribute.name, value, low=lo, high=hi, low_open=lo_open, high_open=hi_open)

    return check


@define(frozen=True)
class SolidPhase(Phase):
    """Identical spheres: diameter σ [m], material density ρ_s [kg/m³] and impact properties
    (normal restitution e, Coulomb friction μ, tangential restitution β₀ of sticking impacts;
    Walton's model as used by Jenkins & Zhang, §3.1.1)."""

    diameter: float = field(validator=_fraction(0, None, lo_open=True))
    density: float = field(validator=_fraction(0, None, lo_open=True))
    restitution: float = field(validator=_fraction(0, 1, lo_open=True))
    friction: float = field(default=0.0, validator=_fraction(0, None))
    tangential_restitution: float = field(default=0.0, validator=_fraction(-1, 1))
    kind: ClassVar[str] = "solid"

    @property
    def frictional(self) -> bool:
        return self.friction > 0

    @classmethod
    def from_table(cls, t: dict, prefix: str = "particles") -> "SolidPhase":
        from .scene import require  # local: scene imports base

        d = units.quantity(f"{prefix}.diameter", require(t, "diameter", prefix), "[length]", positive=True)
        rho = units.quantity(f"{prefix}.density", require(t, "density", prefix), "[mass] / [length] ** 3",
                             positive=True)
        e = units.number(f"{prefix}.restitution", require(t, "restitution", prefix), low=0, high=1,
                         low_open=True, what="a coefficient of restitution")
        mu = units.number(f"{prefix}.friction", t.get("friction", 0.0), low=0, what="a friction coefficient")
        b0 = units.number(f"{prefix}.tangential_restitution", t.get("tangential_restitution", 0.0),
                          low=-1, high=1, what="a tangential restitution")
        return cls(float(d.magnitude), float(rho.magnitude), e, mu, b0)


# --------------------------------------------------------------------------- closures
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

    @abc.abstractmethod
    def g0(self, nu):
        """g₀(ν), complex-safe."""

    def G(self, nu):
        """G ≡ ν g₀(ν) (thesis §3.1.1, after Eq. 3.10)."""
        return nu * self.g0(nu)


class TransportCoefficients(Closure):
    """Dimensionless constitutive relations of a kinetic theory.

    With lengths in σ, velocities in U, and stresses in ρ_s U², for volume fraction ν,
    G = ν g₀ and fluctuation velocity w = √T:
    pressure P/(ρ_s T), viscosity η/(ρ_s σ w), conductivity κ/(ρ_s σ w),
    and collisional dissipation γ σ/(ρ_s w³).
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

    def seed_volume_fraction(self, p_over_T, nu_max):
        """A first guess of ν for a given P/(ρ_s T), refined by Newton in the model."""
        return np.clip(p_over_T, 0.0, 0.5 * nu_max)


class EffectiveRestitution(Closure):
    """Effective coefficient of restitution of frictional impacts, replacing e in γ."""

    family: ClassVar[str] = "effective_restitution"

    @abc.abstractmethod
    def e_eff(self, e: float, mu: float, beta0: float) -> float: ...


# --------------------------------------------------------------------------- walls
class Wall(abc.ABC):
    """A bounding surface and its flux model.

    All quantities are dimensionless: ``v`` is the velocity of the wall relative to the
    flow at the flow boundary (in U), ``w = √T`` (in U). A wall returns

    * :meth:`normal_stress_factor` ñ ≡ N / (½ρχT), the normal stress in the unit the thesis
      uses for collisional transfers;
    * :meth:`stress_ratio` S/N (odd in v: the wall drags the flow towards its velocity);
    * :meth:`energy_flux` Q/(N√T), positive when fluctuation energy enters the flow.

    ``velocity`` is the wall's own speed in U (set when a scene is made dimensionless).
    """

    name: ClassVar[str] = ""
    reference: ClassVar[str] = ""

    @abc.abstractmethod
    def normal_stress_factor(self, v, w): ...

    @abc.abstractmethod
    def stress_ratio(self, v, w): ...

    @abc.abstractmethod
    def energy_flux(self, v, w): ...

    @property
    def frictional(self) -> bool:
        return False

    @property
    def inelastic(self) -> bool:
        return True

    @property
    def imposed_fluctuation_velocity(self) -> float | None:
        """√T [m/s] imposed at this boundary if it is a plane of imposed state (u and T given
        instead of a wall condition, thesis Fig. 3.11; see :mod:`granulex.planes`), else None.
        A plane's u is its ``velocity``; it has no flux model (the models recover the stress
        and energy flux through it from the half-cell balance)."""
        return None

    def describe(self) -> dict:
        return {"type": self.name, "reference": self.reference}


# --------------------------------------------------------------------------- geometry
class Geometry(abc.ABC):
    """A 1-D domain across the flow, x ∈ [0, H] (in σ), between two bounding walls.

    ``metric`` is "planar" (rectilinear channel) or "cylindrical" (axisymmetric annulus,
    r = r_inner + x); ``wall_names`` names the walls at x = 0 and x = H; ``depth`` is the
    side-wall gap W available to sphere centres (None: no side walls, periodic in z).
    """

    name: ClassVar[str] = ""
    wall_names: ClassVar[tuple[str, str]] = ("bottom", "top")
    side_wall_names: ClassVar[tuple[str, str]] = ("front", "rear")

    @property
    @abc.abstractmethod
    def metric(self) -> str: ...

    @abc.abstractmethod
    def flow_width(self, sigma: float, bump_diameters: tuple[float, float]) -> float:
        """H/σ: the span available to sphere centres."""

    @property
    @abc.abstractmethod
    def depth(self) -> float | None:
        """Side-wall gap Z in metres (None without side walls)."""

    def flow_inner_radius(self, sigma: float, bump_diameters: tuple[float, float]) -> float | None:
        """r at x = 0 in σ (cylindrical metric only)."""
        return None

    def wall_speed_factor(self, which: int, sigma: float, bump_diameters) -> float:
        """Ratio of the wall's speed at the flow boundary to its given speed (rigid rotation)."""
        return 1.0

    @classmethod
    @abc.abstractmethod
    def from_table(cls, t: dict, prefix: str = "geometry") -> "Geometry": ...

    def describe(self) -> dict:
        return {"type": self.name}

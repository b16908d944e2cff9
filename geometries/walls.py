"""Wall flux models of Chapter 2: bumpy frictionless walls of cylinders or spheres, flat
frictional walls, and their superposition at bumpy frictional walls (§2.4).

All functions are dimensionless (velocities in U; see
:class:`granulex.physics.boundaries.Wall`) and complex-safe. ``v`` is the velocity of the
wall relative to the flow; ``w = √T``. Every bumpy wall offers two flux models: the closed
forms of the thesis (``flux_model = "expansion"``, the default: (2.20)-(2.21) for cylinders,
(2.24)-(2.25) for spheres, generated kernels) and the collision integrals (2.1)-(2.2)
evaluated by quadrature without their expansions (``"quadrature"``, geometries/wall_quadrature.py;
the default of ordered sphere walls, which docs/validation.md measured against DEM).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from attrs import define, field

from granulex.core import units
from granulex.core.errors import SceneError
from granulex.core.numerics import cmin, csign
from granulex.core.tables import check_keys
from granulex.physics.boundaries import Wall, compiled_form_of
from granulex.physics.phases import SolidPhase

from . import wall_quadrature
from ._generated import bumpy_kernels, sphere_kernels

SQRT_2_PI = np.sqrt(2.0 / np.pi)
FLUX_MODELS = ("expansion", "quadrature")
#: the flux model of a wall table that names none: the thesis's closed forms, on which the
#: bundled thesis examples and figures are built. The quadrature is closer to the DEM cells of
#: docs/validation.md on average (T_c, slip and S/N), but not in every cell.
DEFAULT_FLUX_MODEL = "expansion"
#: ... except on ordered sphere walls (arrangement = "square" or "hexagonal", new with the DEM
#: comparison and used by no thesis example), where the quadrature is closer to DEM in T_c in
#: 7 of the 8 lattice cells of docs/validation.md: there the default is the quadrature.
ORDERED_FLUX_MODEL = "quadrature"
RULES = ("stress_ratios", "stresses")
ARRANGEMENTS = ("random", "square", "hexagonal")
BUMPINESS = ("arithmetic", "circumferential")
#: the keys every wall table may hold besides its own (read by the scene)
SCENE_KEYS = ("type", "velocity")
FLAT_KEYS = SCENE_KEYS + ("restitution", "friction", "tangential_restitution")
CYLINDER_KEYS = SCENE_KEYS + ("bump_diameter", "bump_gap", "restitution", "sin_theta", "flux_model")
BUMPY_KEYS = CYLINDER_KEYS + ("friction", "tangential_restitution", "superposition")
SPHERE_KEYS = BUMPY_KEYS + ("arrangement", "bumpiness")


def _restitution(prefix, t):
    return units.number(f"{prefix}.restitution", t.get("restitution", 1.0), low=0, high=1, low_open=True,
                        what="a coefficient of restitution")


def default_flux_model(arrangement: str = "random") -> str:
    """The flux model of a bumpy wall that names none: the quadrature on an ordered sphere wall
    (validated against DEM), the closed forms elsewhere (the thesis's)."""
    return ORDERED_FLUX_MODEL if arrangement in ("square", "hexagonal") else DEFAULT_FLUX_MODEL


def _choice(prefix, t, key, options, default):
    value = t.get(key, default)
    if not isinstance(value, str) or value not in options:
        raise SceneError(f"{prefix}.{key}", value, f"one of {', '.join(options)}")
    return value


def _bump_lengths(prefix, t, particles) -> tuple[float, float]:
    """(d/σ, s/σ) from bump_diameter and bump_gap."""
    d = units.quantity(f"{prefix}.bump_diameter", t.get("bump_diameter"), "[length]", positive=True)
    s = units.quantity(f"{prefix}.bump_gap", t.get("bump_gap", "0 m"), "[length]", nonnegative=True)
    return float(d.magnitude) / particles.diameter, float(s.magnitude) / particles.diameter


def _sin_theta_given(prefix, t):
    if "sin_theta" not in t:
        return None
    return units.number(f"{prefix}.sin_theta", t["sin_theta"], low=0, high=1, low_open=True,
                        what="a bumpiness sin θ")


class _Bumps(Wall):
    """What the bumpy frictionless walls share: geometry, the choice of flux model, and the
    normal stress ñ = N/(½ρχT), S/N and Q/(N√T) under either model."""

    quadrature_class: ClassVar[type]

    def _check(self):
        if not 0.0 < self.sin_theta <= 1.0:
            raise SceneError("bump_gap", self.gap, f"a gap smaller than one sphere diameter (sin θ = "
                                                   f"{self.sin_theta:.3g} must lie in (0, 1])")
        if self.flux_model not in FLUX_MODELS:
            raise SceneError("flux_model", self.flux_model, f"one of {', '.join(FLUX_MODELS)}")
        if self.flux_model == "quadrature":
            object.__setattr__(self, "_quadrature", self.quadrature_class(self.sin_theta))

    @property
    def geometric_sin_theta(self) -> float:
        """(d + s)/(d + σ): the contact angle at which a sphere resting in the gap between two
        neighbouring bumps touches them."""
        return float((self.bump_diameter + self.gap) / (self.bump_diameter + 1.0))

    @property
    def sin_theta(self) -> float:
        return self.geometric_sin_theta if self.sin_theta_given is None else float(self.sin_theta_given)

    @property
    def theta(self) -> float:
        return float(np.arcsin(self.sin_theta))

    @property
    def inelastic(self) -> bool:
        return self.restitution < 1.0

    @property
    def centre_offset(self) -> float:
        return 0.5 * (self.bump_diameter + 1.0)

    def _quadrature_fluxes(self, v, w):
        return wall_quadrature.flux_functions(self._quadrature, v, w, self.restitution)

    def normal_stress_factor(self, v, w):
        if self.flux_model == "quadrature":
            return self._quadrature_fluxes(v, w)[0]
        return self._expansion_normal_stress_factor(v, w)

    def stress_ratio(self, v, w):
        if self.flux_model == "quadrature":
            return self._quadrature_fluxes(v, w)[1]
        return self._expansion_stress_ratio(v, w)

    def energy_flux(self, v, w):
        if self.flux_model == "quadrature":
            return self._quadrature_fluxes(v, w)[2]
        return self._expansion_energy_flux(v, w)

    def flux_factor(self, v, w):
        """Q/(½ρχT^{3/2}) = (Q/(N√T)) ñ."""
        return self.energy_flux(v, w) * self.normal_stress_factor(v, w)

    def _describe(self, **extra):
        out = {"type": self.name, "reference": self.reference, "bump_diameter_over_sigma": self.bump_diameter,
               "gap_over_sigma": self.gap, "sin_theta": self.sin_theta,
               "sin_theta_source": "given" if self.sin_theta_given is not None else self.sin_theta_rule,
               "restitution": self.restitution, "flux_model": self.flux_model}
        out.update(extra)
        return out


@define(frozen=True)
class BumpyFrictionlessWall(_Bumps):
    """Cylindrical bumps of diameter d and gap s (in σ); smooth, inelastic impacts (e_w).

    Large-slip results of §2.1 with sin θ = (d + s)/(d + σ) (or a given ``sin_theta``):
    N = ½(1 + e_w)ρχT(1 + v² sin²θ/(3T))  (normal part of Eq. 2.18),
    S/N = √(2/π)(θ csc θ − cos θ)(v/√T)/(1 + v² sin²θ/(3T))  (Eq. 2.20),
    Q = ½(1 + e_w)ρχT^{3/2} √(2/π)[(θ csc θ − cos θ)v²/T − θ csc θ (1 − e_w)]  (Eq. 2.21).
    Valid for moderate bumpiness (sin θ = O(ε^¼)), v/√(2T) = O(1) and 1 − e_w = O(ε);
    ``flux_model = "quadrature"`` evaluates (2.1)-(2.2) without these expansions.
    """

    bump_diameter: float
    gap: float
    restitution: float
    sin_theta_given: float | None = None
    flux_model: str = "expansion"
    _quadrature: object = field(init=False, default=None, eq=False, repr=False)
    name: ClassVar[str] = "bumpy_frictionless"
    reference: ClassVar[str] = "Eqs. (2.18)-(2.21)"
    keys: ClassVar[tuple[str, ...]] = CYLINDER_KEYS
    sin_theta_rule: ClassVar[str] = "(d + s)/(d + sigma), Fig. 2.1"
    quadrature_class: ClassVar[type] = wall_quadrature.CylinderQuadrature

    def __attrs_post_init__(self):
        self._check()

    @property
    def _a(self) -> float:  # θ csc θ − cos θ
        return self.theta / self.sin_theta - np.cos(self.theta)

    def _expansion_normal_stress_factor(self, v, w):
        return (1.0 + self.restitution) * (1.0 + (v * self.sin_theta) ** 2 / (3.0 * w**2))

    # S/N and Q/(N√T) and their derivatives come from the kernels generated from the
    # symbolic derivation (granulex.symbolic.bumpy); see geometries/_generated/
    def _expansion_stress_ratio(self, v, w):
        return bumpy_kernels.stress_ratio(v, w, self.sin_theta)

    def _expansion_energy_flux(self, v, w):
        return bumpy_kernels.energy_flux(v, w, self.sin_theta, self.restitution)

    def stress_ratio_derivatives(self, v, w):
        """(∂(S/N)/∂v, ∂(S/N)/∂w) of (2.20), generated."""
        return bumpy_kernels.stress_ratio_dv(v, w, self.sin_theta), bumpy_kernels.stress_ratio_dw(v, w, self.sin_theta)

    def energy_flux_derivatives(self, v, w):
        """(∂(Q/(N√T))/∂v, ∂(Q/(N√T))/∂w) of (2.21), generated."""
        e = self.restitution
        return (bumpy_kernels.energy_flux_dv(v, w, self.sin_theta, e),
                bumpy_kernels.energy_flux_dw(v, w, self.sin_theta, e))

    def compiled_form(self):
        if self.flux_model != "expansion":  # the kernels are the closed forms (2.20)-(2.21)
            return None
        return "bumpy_cylinders", (self.sin_theta, self.restitution)

    def max_stress_ratio(self) -> tuple[float, float]:
        """Eq. (2.22): (S/N)_max = √(3/(2π))(θ csc θ − cos θ)/sin θ, at v/√T = √3/sin θ."""
        return float(np.sqrt(3.0 / (2.0 * np.pi)) * self._a / self.sin_theta), float(np.sqrt(3.0) / self.sin_theta)

    def max_energy_flux(self) -> float:
        """Eq. (2.23): (Q/(N√T))_max = 3√(2/π)(θ csc θ − cos θ)/sin²θ (elastic limit, v → ∞)."""
        return float(3.0 * SQRT_2_PI * self._a / self.sin_theta**2)

    def describe(self):
        return self._describe(geometry="cylinders")

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase, keys=None):
        """``keys``: the table's known keys (default the class's; a superposed wall passes its own)."""
        check_keys(t, keys or cls.keys, prefix)
        d, s = _bump_lengths(prefix, t, particles)
        e, given = _restitution(prefix, t), _sin_theta_given(prefix, t)
        model = _choice(prefix, t, "flux_model", FLUX_MODELS, DEFAULT_FLUX_MODEL)
        try:
            return cls(d, s, e, given, model)
        except SceneError as err:
            raise SceneError(f"{prefix}.bump_gap", t.get("bump_gap"), err.expected) from None


def lattice_contact_angles(sin_theta_min: float, arrangement: str):
    """sin θ(α) of an ordered wall of spheres: the largest contact angle on a bump in the
    azimuthal direction α from its nearest neighbour, sin θ(α) = min(1, sin θ_min/cos α),
    α ∈ [0, A] with A = π/4 (square lattice) or π/6 (hexagonal), sin θ_min = (d + s)/(d + σ).

    (A flow sphere touching the bump at polar angle k, azimuth α has its centre (d + σ)/2 from
    the bump's; it first touches the neighbour a distance d + s away when
    sin k cos α = (d + s)/(d + σ).) Returns (sin θ(α) as a function, A)."""
    A = {"square": np.pi / 4.0, "hexagonal": np.pi / 6.0}[arrangement]
    return (lambda alpha: np.minimum(1.0, sin_theta_min / np.cos(alpha))), A


def lattice_sin_theta(sin_theta_min: float, arrangement: str, bumpiness: str) -> float:
    """The bumpiness of an ordered wall of spheres (thesis §4.2.2, Fig. 4.2).

    ``arithmetic``: ½(sin θ_min + sin θ_max), with sin θ_max = sin θ(A), i.e.
    √2 (d + s)/(d + σ) for a square lattice and (2/√3)(d + s)/(d + σ) for a hexagonal one
    (both at most 1). For touching equal spheres of a hexagonal wall this is
    ½(½ + 1/√3) = 0.5387, the thesis's value; the printed sin θ_max = 5(d + s)/[4(d + σ)]
    reproduces neither that value nor either lattice (a garbled 2/√3; docs/validation.md).
    ``circumferential``: sin θ̄ with θ̄ = (1/A)∫₀^A θ(α) dα, the contact angle averaged round
    the bump (Jenkins' circumferential average, as described in §4.2.2; 0.5247 for the
    touching hexagonal wall, where the thesis quotes 0.5216: the integrand Jenkins used is not
    given, and the mean of sin θ(α) instead, 0.5245, is no closer)."""
    f, A = lattice_contact_angles(sin_theta_min, arrangement)
    if bumpiness == "arithmetic":
        return float(0.5 * (sin_theta_min + f(A)))
    # Where sin θ_min/cos α reaches 1 (α* = arccos sin θ_min < A), θ(α) = π/2 − O(√(α* − α)):
    # with α = α* − t² the integrand is smooth in t; beyond α*, θ = π/2.
    x, wt = np.polynomial.legendre.leggauss(48)
    kink = float(np.arccos(sin_theta_min))
    if kink >= A:
        alpha = 0.5 * A * (x + 1.0)
        return float(np.sin(0.5 * A * float(np.arcsin(f(alpha)) @ wt) / A))
    t = 0.5 * np.sqrt(kink) * (x + 1.0)
    below = 0.5 * np.sqrt(kink) * float((np.arcsin(f(kink - t * t)) * 2.0 * t) @ wt)
    return float(np.sin((below + 0.5 * np.pi * (A - kink)) / A))


@define(frozen=True)
class SphereBumpsWall(_Bumps):
    """A bumpy frictionless wall of spheres of diameter d and gap s (in σ); smooth, inelastic
    impacts (e_w). With sin θ and c = cos θ:
    S/N = √(2/π)(2/3)(2/(1 + c) − c)(v/√T)/(1 + ¼ sin²θ v²/T)  (Eq. 2.24),
    Q/(N√T) = (S/N)(v/√T) − √(2/π)(2/(1 + c))(1 − e_w)/(1 + ¼ sin²θ v²/T)  (Eq. 2.25 with the
    √(2/π) of the margin note, which the derivation confirms, for the printed 2/√π),
    N = ½(1 + e_w)ρχT(1 + ¼ sin²θ v²/T)  (the normal stress behind 2.24-2.25).
    All are evaluated by the kernels generated from the derivation of §2.1 over spherical
    caps (granulex.symbolic.bumpy; geometries/_generated/sphere_kernels.py), so the wall needs
    no sympy; ``flux_model = "quadrature"`` evaluates (2.1)-(2.2) over the caps instead.

    sin θ: ``arrangement = "random"`` (randomly attached spheres, Chapter 2): (d + s)/(d + σ);
    ``"square"`` or ``"hexagonal"`` (ordered walls, §4.2.2): :func:`lattice_sin_theta` with
    ``bumpiness`` "arithmetic" (default) or "circumferential"; or a given ``sin_theta``.
    Valid, as (2.20)-(2.21), for sin θ = O(ε^¼), v/√(2T) = O(1), 1 − e_w = O(ε).
    Flux model: an ordered wall that names none uses the quadrature (closer to DEM,
    docs/validation.md), a random one the closed forms (:func:`default_flux_model`).
    """

    bump_diameter: float
    gap: float
    restitution: float
    sin_theta_given: float | None = None
    flux_model: str | None = None  # None: default_flux_model(arrangement)
    arrangement: str = "random"
    bumpiness: str | None = None
    _quadrature: object = field(init=False, default=None, eq=False, repr=False)
    _sin_theta: float = field(init=False, default=0.0, eq=False, repr=False)
    name: ClassVar[str] = "bumpy_spheres"
    reference: ClassVar[str] = "Eqs. (2.24)-(2.25), derived"
    keys: ClassVar[tuple[str, ...]] = SPHERE_KEYS
    quadrature_class: ClassVar[type] = wall_quadrature.SphereQuadrature

    def __attrs_post_init__(self):
        if self.arrangement not in ARRANGEMENTS:
            raise SceneError("arrangement", self.arrangement, f"one of {', '.join(ARRANGEMENTS)}")
        if self.bumpiness is not None and (self.arrangement == "random" or self.bumpiness not in BUMPINESS):
            raise SceneError("bumpiness", self.bumpiness,
                             f"one of {', '.join(BUMPINESS)}, for arrangement = square or hexagonal (a random wall "
                             "has sin θ = (d + s)/(d + σ), Eqs. 2.24-2.25)")
        if self.bumpiness is not None and self.sin_theta_given is not None:
            raise SceneError("sin_theta", self.sin_theta_given, "either sin_theta or bumpiness, not both")
        if self.flux_model is None:
            object.__setattr__(self, "flux_model", default_flux_model(self.arrangement))
        object.__setattr__(self, "_sin_theta", self._lattice_sin_theta())
        self._check()

    @property
    def ordered(self) -> bool:
        return self.arrangement != "random"

    @property
    def sin_theta_rule(self) -> str:
        if not self.ordered:
            return "(d + s)/(d + sigma), random spheres"
        return f"{self.bumpiness or 'arithmetic'} average over the {self.arrangement} lattice, §4.2.2"

    @property
    def sin_theta(self) -> float:
        return self._sin_theta

    def _lattice_sin_theta(self) -> float:
        if self.sin_theta_given is not None:
            return float(self.sin_theta_given)
        if not self.ordered or self.geometric_sin_theta > 1.0:  # (> 1: rejected by _check)
            return self.geometric_sin_theta
        return lattice_sin_theta(self.geometric_sin_theta, self.arrangement, self.bumpiness or "arithmetic")

    def _expansion_normal_stress_factor(self, v, w):
        return sphere_kernels.normal_stress_factor(v, w, self.sin_theta, self.restitution)

    def _expansion_stress_ratio(self, v, w):
        return sphere_kernels.stress_ratio(v, w, self.sin_theta)

    def _expansion_energy_flux(self, v, w):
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
        if self.flux_model != "expansion":  # the kernels are the closed forms (2.24)-(2.25)
            return None
        return "bumpy_spheres", (self.sin_theta, self.restitution)

    def describe(self):
        extra = {"geometry": "spheres", "arrangement": self.arrangement}
        if self.ordered:
            f, A = lattice_contact_angles(self.geometric_sin_theta, self.arrangement)
            extra.update(bumpiness=self.bumpiness or "arithmetic", sin_theta_min=self.geometric_sin_theta,
                         sin_theta_max=float(f(A)))
        return self._describe(**extra)

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase, keys=None):
        check_keys(t, keys or cls.keys, prefix)
        d, s = _bump_lengths(prefix, t, particles)
        arrangement = _choice(prefix, t, "arrangement", ARRANGEMENTS, "random")
        bumpiness = None
        if "bumpiness" in t:
            if arrangement == "random":
                raise SceneError(f"{prefix}.bumpiness", t["bumpiness"], "no bumpiness for arrangement = 'random' "
                                 "(sin θ = (d + s)/(d + σ)); give arrangement = 'square' or 'hexagonal'")
            bumpiness = _choice(prefix, t, "bumpiness", BUMPINESS, "arithmetic")
        given = _sin_theta_given(prefix, t)
        if given is not None and bumpiness is not None:
            raise SceneError(f"{prefix}.sin_theta", given, "either sin_theta or bumpiness, not both")
        model = _choice(prefix, t, "flux_model", FLUX_MODELS, default_flux_model(arrangement))
        e = _restitution(prefix, t)
        try:
            return cls(d, s, e, given, model, arrangement, bumpiness)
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
    keys: ClassVar[tuple[str, ...]] = FLAT_KEYS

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
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase, keys=None):
        """``keys``: the table's known keys (default the class's; a superposed wall reads its
        friction part from its own table and passes its own keys)."""
        check_keys(t, keys or cls.keys, prefix)
        mu = units.number(f"{prefix}.friction", t.get("friction", 0.0), low=0, what="a friction coefficient")
        b0 = units.number(f"{prefix}.tangential_restitution", t.get("tangential_restitution", 0.0), low=-1,
                          high=1, what="a tangential restitution")
        return cls(_restitution(prefix, t), mu, b0)


@define(frozen=True)
class SuperposedWall(Wall):
    """A bumpy frictional wall as the superposition of a bumpy frictionless wall (bumps: of
    cylinders or of spheres) and a flat frictional wall (friction), §2.4.

    Rule "stress_ratios" (the thesis's choice): S/N = (S/N)^B + (S/N)^F (Eq. 2.86) and
    Q = Q^B + Q^F (Eq. 2.87), the frictional parts from Eqs. (2.88)-(2.89) with the
    bump-averaged contact slip ḡ₀ = v (mean particle spin not modelled). Q^B already holds
    the inelastic loss, so only the friction part of the flat wall's flux is added.
    Rule "stresses" (Jenkins 1992): the stresses superpose, S = S^B + (S/N)^F N_flat with
    the flat contact's normal stress N_flat = ½(1 + e)ρχT, and N = N^B; so the friction
    part of S/N is (S/N)^F ñ_flat/ñ^B, ñ^B = (1 + e)(1 + v² sin²θ/(3T)) for cylinders and
    (1 + e)(1 + v² sin²θ/(4T)) for spheres. The fluxes superpose the same way in both.
    Valid where both parts are: small μ and 1 − e, the bumps' range of (2.20)-(2.25).
    """

    bumps: Wall
    friction_part: FlatFrictionalWall | None = None
    rule: str = field(default="stress_ratios")
    name: ClassVar[str] = "bumpy"
    reference: ClassVar[str] = "Eqs. (2.20)-(2.21), (2.86)-(2.89)"
    rules: ClassVar[tuple[str, ...]] = RULES
    bumps_class: ClassVar[type] = BumpyFrictionlessWall
    keys: ClassVar[tuple[str, ...]] = BUMPY_KEYS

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

    @property
    def sin_theta(self) -> float:
        return self.bumps.sin_theta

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
        if bumps is None or not self.frictional:
            return bumps
        if bumps[0] != "bumpy_cylinders":  # the kernels superpose friction on cylinders only
            return None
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

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase):
        check_keys(t, cls.keys, prefix)
        bumps = cls.bumps_class.from_table(t, prefix, particles, keys=cls.keys)
        flat = FlatFrictionalWall.from_table(t, prefix, particles, keys=cls.keys)
        rule = _choice(prefix, t, "superposition", cls.rules, "stress_ratios")
        return cls(bumps, flat if flat.frictional else None, rule)


class BumpyWall(SuperposedWall):
    """Bumpy wall of cylinders, frictional or not: (2.20)-(2.21), superposed with (2.88)-(2.89)
    when the wall has friction (§2.4)."""

    name: ClassVar[str] = "bumpy"


class BumpySphereWall(SuperposedWall):
    """Bumpy wall of spheres (random, square or hexagonal), frictional or not: (2.24)-(2.25),
    superposed with the flat frictional contact (2.88)-(2.89) when the wall has friction (§2.4),
    by either rule, as for cylinders."""

    name: ClassVar[str] = "bumpy_spheres"
    reference: ClassVar[str] = "Eqs. (2.24)-(2.25), derived; (2.86)-(2.89)"
    bumps_class: ClassVar[type] = SphereBumpsWall
    keys: ClassVar[tuple[str, ...]] = SPHERE_KEYS

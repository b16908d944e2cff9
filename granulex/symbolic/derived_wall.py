"""Walls whose flux model the symbolic pipeline derives from a bump geometry (§2.1).

A :class:`DerivedBumpyWall` subclass names a :class:`~granulex.symbolic.bump_geometry.BumpGeometry`
as a scene wall ``type``; its S/N, Q/(N√T) and N/(½ρχT) are derived by
:mod:`granulex.symbolic.bumpy` as Eqs. (2.1)-(2.21) are for cylinders, and lambdified on
first use (a few seconds of sympy, cached for the process). docs/extending.md has a worked
example. The bundled wall types evaluate kernels generated ahead of time instead
(geometries/_generated/), so that they need no sympy at run time.
"""

from __future__ import annotations

from functools import lru_cache
from typing import ClassVar

import sympy as sp
from attrs import define

from ..core import units
from ..core.errors import SceneError
from ..core.tables import check_keys
from ..physics.boundaries import Wall
from ..physics.phases import SolidPhase
from . import bumpy
from .bump_geometry import BumpGeometry, SphericalCaps


@lru_cache(maxsize=None)
def kernels(geometry: BumpGeometry):
    """Numeric S/N(v, w, sin θ) and Q/(N√T)(v, w, sin θ, e_w) (the analogues of (2.20) and
    (2.21) for ``geometry``), and the normal-stress factor N/(½ρχT) (the normal part of
    (2.18)), lambdified (with common-subexpression elimination) from the derivation."""
    exprs = bumpy.bumpy_kernel_expressions(geometry)
    return tuple(sp.lambdify(*exprs[name], "numpy", cse=True)
                 for name in ("stress_ratio", "energy_flux", "normal_stress_factor"))


@define(frozen=True)
class DerivedBumpyWall(Wall):
    """A bumpy, frictionless wall whose flux model is derived by the symbolic pipeline from
    its :attr:`geometry` (class attribute; subclass to set it). Smooth, inelastic impacts
    with restitution e_w, as in §2.1."""

    bump_diameter: float
    gap: float
    restitution: float
    geometry: ClassVar[BumpGeometry] = SphericalCaps()
    name: ClassVar[str] = "derived_bumpy"
    keys: ClassVar[tuple[str, ...]] = ("type", "velocity", "bump_diameter", "bump_gap", "restitution")
    reference: ClassVar[str] = "derived as Eqs. (2.1)-(2.21) for the geometry's contact surface"

    def __attrs_post_init__(self):
        if not 0.0 < self.sin_theta <= 1.0:
            raise SceneError("bump_gap", self.gap, f"a gap leaving sin θ = {self.sin_theta:.3g} in (0, 1]")

    @property
    def sin_theta(self) -> float:
        return float(self.geometry.sin_theta(self.bump_diameter, self.gap))

    @property
    def inelastic(self) -> bool:
        return self.restitution < 1.0

    @property
    def centre_offset(self) -> float:
        return 0.5 * (self.bump_diameter + 1.0)

    def normal_stress_factor(self, v, w):
        return kernels(self.geometry)[2](v, w, self.sin_theta, self.restitution)

    def stress_ratio(self, v, w):
        return kernels(self.geometry)[0](v, w, self.sin_theta) + 0.0 * v

    def energy_flux(self, v, w):
        return kernels(self.geometry)[1](v, w, self.sin_theta, self.restitution) + 0.0 * v

    def describe(self):
        return {"type": self.name, "geometry": self.geometry.name, "reference": self.reference,
                "bump_diameter_over_sigma": self.bump_diameter, "gap_over_sigma": self.gap,
                "sin_theta": self.sin_theta, "restitution": self.restitution}

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase):
        check_keys(t, cls.keys, prefix)
        d = units.quantity(f"{prefix}.bump_diameter", t.get("bump_diameter"), "[length]", positive=True)
        s = units.quantity(f"{prefix}.bump_gap", t.get("bump_gap", "0 m"), "[length]", nonnegative=True)
        e = units.number(f"{prefix}.restitution", t.get("restitution", 1.0), low=0, high=1, low_open=True,
                         what="a coefficient of restitution")
        sigma = particles.diameter
        return cls(float(d.magnitude) / sigma, float(s.magnitude) / sigma, e)

"""Phases: what flows. Parameters are physical (SI floats) at this level."""

from __future__ import annotations

import abc
from typing import ClassVar

from attrs import define, field

from ..core import units
from ..core.tables import require


class Phase(abc.ABC):
    """What flows. Parameters are physical (SI) at this level."""

    kind: ClassVar[str] = "phase"


def _fraction(lo, hi, *, lo_open=False, hi_open=False):
    def check(inst, attribute, value):
        units.number(attribute.name, value, low=lo, high=hi, low_open=lo_open, high_open=hi_open)

    return check


PARTICLE_KEYS = ("diameter", "density", "restitution", "friction", "tangential_restitution")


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
        d = units.quantity(f"{prefix}.diameter", require(t, "diameter", prefix), "[length]", positive=True)
        rho = units.quantity(f"{prefix}.density", require(t, "density", prefix), "[mass] / [length] ** 3",
                             positive=True)
        e = units.number(f"{prefix}.restitution", require(t, "restitution", prefix), low=0, high=1,
                         low_open=True, what="a coefficient of restitution")
        mu = units.number(f"{prefix}.friction", t.get("friction", 0.0), low=0, what="a friction coefficient")
        b0 = units.number(f"{prefix}.tangential_restitution", t.get("tangential_restitution", 0.0),
                          low=-1, high=1, what="a tangential restitution")
        return cls(float(d.magnitude), float(rho.magnitude), e, mu, b0)

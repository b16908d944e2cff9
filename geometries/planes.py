"""Planes of imposed state (thesis §3.2.3, Fig. 3.11), a boundary type of the scenes."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from attrs import define

from granulex.core import units
from granulex.core.errors import MISSING, SceneError
from granulex.core.tables import check_keys
from granulex.physics.boundaries import ImposedPlane
from granulex.physics.phases import SolidPhase

PLANE_KEYS = ("type", "velocity", "fluctuation_velocity", "granular_temperature")


@define(frozen=True)
class ImposedStatePlane(ImposedPlane):
    """A plane across the flow where u and T are imposed instead of a wall condition (§3.2.3).

    Thesis Fig. 3.11: "we set the values of u and T measured in the simulations at y/Y = 0.1
    and 0.55", so that an interior region is solved without the walls' influence.

    Scene keys: ``velocity`` (u at the plane, m/s, required) and exactly one of
    ``fluctuation_velocity`` (√T, m/s; for a binary mixture w = (T/m̄)^½ with m̄ = m_AB/2,
    the model's fluctuation velocity) or ``granular_temperature`` (T per unit mass, m²/s²,
    the square of it). The plane lies at sphere-centre positions: it *is* the flow boundary
    (centre offset 0), so between two planes H is their separation.

    There is no flux model: :class:`granulex.models.planes.ImposedPlanes` turns the end
    node's u and T rows into Dirichlet rows and recovers the stress and energy flux through
    the plane from the half-cell balances.
    """

    fluctuation_velocity: float  # √T at the plane [m/s]
    name: ClassVar[str] = "imposed_state"
    keys: ClassVar[tuple[str, ...]] = PLANE_KEYS
    reference: ClassVar[str] = "§3.2.3, Fig. 3.11 (u and T imposed at y/Y = 0.1 and 0.55)"

    def __attrs_post_init__(self):
        if not (isinstance(self.fluctuation_velocity, (int, float)) and self.fluctuation_velocity > 0
                and np.isfinite(self.fluctuation_velocity)):
            raise SceneError("fluctuation_velocity", self.fluctuation_velocity, "a positive fluctuation velocity √T")

    def describe(self):
        return {"type": self.name, "reference": self.reference,
                "fluctuation_velocity_m_per_s": self.fluctuation_velocity}

    @classmethod
    def from_table(cls, t: dict, prefix: str, particles: SolidPhase):
        check_keys(t, cls.keys, prefix)
        if "velocity" not in t:
            raise SceneError(f"{prefix}.velocity", MISSING, "the mean velocity u imposed at the plane")
        given = [k for k in ("fluctuation_velocity", "granular_temperature") if k in t]
        if len(given) != 1:
            raise SceneError(f"{prefix}.fluctuation_velocity", t.get("fluctuation_velocity", MISSING),
                             "exactly one of fluctuation_velocity (√T, m/s) and granular_temperature (T, m²/s²)")
        if given[0] == "fluctuation_velocity":
            w = units.quantity(f"{prefix}.fluctuation_velocity", t["fluctuation_velocity"], "[length] / [time]",
                               positive=True).magnitude
        else:
            T = units.quantity(f"{prefix}.granular_temperature", t["granular_temperature"],
                               "[length] ** 2 / [time] ** 2", positive=True).magnitude
            w = np.sqrt(T)
        return cls(float(w))

"""Axisymmetric Couette annulus between two rotating bumpy cylinders, with flat side walls."""

from __future__ import annotations

from typing import ClassVar

from attrs import define

from granulex.core import units
from granulex.core.errors import SceneError
from granulex.core.tables import check_keys
from granulex.physics.geometry import Geometry


@define(frozen=True)
class CouetteAnnulus(Geometry):
    """Azimuthal flow between bumpy cylinders whose bump axes sit at radii R_i and R_o
    (§3.1.2 'Axisymmetric flow', Eqs. 3.31-3.35).

    Sphere centres span r ∈ [R_i + (d_i + σ)/2, R_o − (d_o + σ)/2]; H is that span and R̄ its
    mid-radius (the thesis's Eq. 3.34 uses the same H and R̄ without stating where the flow
    boundary sits; we place it as in the rectilinear channel). Each wall turns rigidly:
    its given velocity is that of its bump axes, so at the flow boundary it is scaled by
    r/R_wall.
    """

    inner_radius: float  # R_i [m]
    outer_radius: float  # R_o [m]
    side_wall_gap: float | None = None
    name: ClassVar[str] = "annulus"
    wall_names: ClassVar[tuple[str, str]] = ("inner", "outer")
    keys: ClassVar[tuple[str, ...]] = ("type", "inner_radius", "outer_radius", "side_wall_gap")

    @property
    def metric(self) -> str:
        return "cylindrical"

    @property
    def depth(self):
        return self.side_wall_gap

    def _flow_radii(self, sigma, boundaries):
        r_in = self.inner_radius / sigma + boundaries[0].centre_offset
        r_out = self.outer_radius / sigma - boundaries[1].centre_offset
        return r_in, r_out

    def flow_width(self, sigma, boundaries):
        r_in, r_out = self._flow_radii(sigma, boundaries)
        if r_out <= r_in:
            raise SceneError("geometry.outer_radius", self.outer_radius,
                             "a radius larger than inner_radius + (d_i + d_o)/2 + σ")
        return r_out - r_in

    def flow_inner_radius(self, sigma, boundaries):
        return self._flow_radii(sigma, boundaries)[0]

    def wall_speed_factor(self, which, sigma, boundaries):
        r_flow = self._flow_radii(sigma, boundaries)[which]
        r_wall = (self.inner_radius, self.outer_radius)[which] / sigma
        return r_flow / r_wall

    @classmethod
    def from_table(cls, t, prefix="geometry"):
        check_keys(t, cls.keys, prefix)
        Ri = units.quantity(f"{prefix}.inner_radius", t.get("inner_radius"), "[length]", positive=True)
        Ro = units.quantity(f"{prefix}.outer_radius", t.get("outer_radius"), "[length]", positive=True)
        if Ro.magnitude <= Ri.magnitude:
            raise SceneError(f"{prefix}.outer_radius", t.get("outer_radius"), "a radius larger than inner_radius")
        Z = t.get("side_wall_gap")
        if Z is not None:
            Z = float(units.quantity(f"{prefix}.side_wall_gap", Z, "[length]", positive=True).magnitude)
        return cls(float(Ri.magnitude), float(Ro.magnitude), Z)

    def describe(self):
        return {"type": self.name, "inner_radius_m": self.inner_radius, "outer_radius_m": self.outer_radius,
                "side_wall_gap_m": self.side_wall_gap}

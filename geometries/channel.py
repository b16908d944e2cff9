"""Rectilinear channel between two parallel bumpy walls, with or without flat side walls."""

from __future__ import annotations

from typing import ClassVar

from attrs import define

from granulex.core import units
from granulex.core.errors import SceneError
from granulex.core.tables import check_keys
from granulex.physics.boundaries import ImposedPlane
from granulex.physics.geometry import Geometry


@define(frozen=True)
class RectilinearChannel(Geometry):
    """Fully developed flow between bumpy walls at y = 0 and y = H (§3.1.2, Fig. 3.1).

    Y is the distance between the centres of opposite bumps; sphere centres span
    H = Y − (d₀ + d₁)/2 − σ. With side walls a distance Z apart, the depth available to
    sphere centres is W = Z − σ and the depth-averaged equations (3.24)-(3.30) apply;
    without them the flow is periodic in z.

    In general the flow spans H = Y − c₀ − c₁ with c the boundaries' centre offsets
    ((d + σ)/2 for bumps of diameter d). Between two imposed-state planes (thesis Fig. 3.11;
    ``walls.*.type = "imposed_state"``) give ``plane_separation`` instead of
    ``bump_centre_separation``: a plane sits at sphere centres (c = 0), so H = plane
    separation/σ.
    """

    bump_centre_separation: float  # Y [m] (or the plane separation)
    side_wall_gap: float | None = None  # Z [m]
    between_planes: bool = False  # Y was given as geometry.plane_separation
    name: ClassVar[str] = "channel"
    wall_names: ClassVar[tuple[str, str]] = ("bottom", "top")
    keys: ClassVar[tuple[str, ...]] = ("type", "bump_centre_separation", "plane_separation", "side_wall_gap")

    @property
    def metric(self) -> str:
        return "planar"

    @property
    def depth(self):
        return self.side_wall_gap

    def flow_width(self, sigma, boundaries):
        if self.between_planes and not all(isinstance(b, ImposedPlane) for b in boundaries):
            raise SceneError("geometry.plane_separation", self.bump_centre_separation,
                             "two bounding walls of type 'imposed_state' (or give bump_centre_separation)")
        H = (self.bump_centre_separation - sum(b.centre_offset for b in boundaries) * sigma) / sigma
        if H <= 0:
            raise SceneError("geometry.bump_centre_separation", self.bump_centre_separation,
                             "a separation larger than (d0 + d1)/2 + σ, so that spheres fit between the bumps")
        return H

    @classmethod
    def from_table(cls, t, prefix="geometry"):
        check_keys(t, cls.keys, prefix)
        planes = "plane_separation" in t
        if planes and "bump_centre_separation" in t:
            raise SceneError(f"{prefix}.plane_separation", t["plane_separation"],
                             "either bump_centre_separation or plane_separation")
        key = "plane_separation" if planes else "bump_centre_separation"
        Y = units.quantity(f"{prefix}.{key}", t.get(key), "[length]", positive=True)
        Z = t.get("side_wall_gap")
        if Z is not None:
            Z = float(units.quantity(f"{prefix}.side_wall_gap", Z, "[length]", positive=True).magnitude)
        return cls(float(Y.magnitude), Z, planes)

    def describe(self):
        key = "plane_separation_m" if self.between_planes else "bump_centre_separation_m"
        return {"type": self.name, key: self.bump_centre_separation, "side_wall_gap_m": self.side_wall_gap}

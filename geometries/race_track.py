"""A shear cell shaped as a race track: straight channels joined by bends (thesis §5.3)."""

from __future__ import annotations

import math
from typing import ClassVar

from attrs import define, field

from granulex.core import units
from granulex.core.errors import SceneError
from granulex.core.tables import check_keys, require
from granulex.physics.geometry import Geometry

from .annulus import CouetteAnnulus

KEYS = ("type", "inner_radius", "outer_radius", "straight_length", "side_wall_gap", "sections")
SECTION_KEYS = {"straight": ("type", "length"), "curve": ("type", "angle")}


@define(frozen=True)
class RaceTrack(CouetteAnnulus):
    """The race-track cell of Louge et al. (Fig. 5.1): a channel of one cross section that runs
    along straight sections and bends. In the bends the boundaries are the cylinders whose
    bump axes sit at radii R_i and R_o, and the flow spans, as in the Couette annulus, the
    sphere centres between R_i + (d_i + σ)/2 and R_o − (d_o + σ)/2; the straight sections
    continue that channel, with the inner boundary on the inside of the bends.

    ``sections`` lists the track from its origin, each ("straight", length [m]) or ("curve",
    angle [rad]); by default two straights of ``straight_length`` joined by two half turns,
    [straight, curve π, straight, curve π]. The boundaries are belts: they move at their
    given speed everywhere (no rigid-rotation factor). As a cross-flow geometry (the fully
    developed flow of Chapter 3) the race track is its bend, an annulus; the streamwise
    models of the development pack (granulex.development) follow the whole track.
    """

    sections: tuple = field(kw_only=True)  # (("straight", m) | ("curve", rad), ...)
    name: ClassVar[str] = "race_track"
    keys: ClassVar[tuple[str, ...]] = KEYS
    # the belts move at their given speed everywhere, not as a rigidly turning cylinder
    wall_speed_factor = Geometry.wall_speed_factor

    def track_sections(self) -> tuple:
        """The sections along the track: ("straight", length [m]) or ("curve", angle [rad])."""
        return self.sections

    @property
    def symmetric(self) -> bool:
        """Whether the second half of the track repeats the first (a half cell is a period)."""
        n = len(self.sections)
        return n % 2 == 0 and self.sections[: n // 2] == self.sections[n // 2:]

    @classmethod
    def from_table(cls, t, prefix="geometry"):
        check_keys(t, cls.keys, prefix)
        Ri = units.quantity(f"{prefix}.inner_radius", require(t, "inner_radius", prefix), "[length]", positive=True)
        Ro = units.quantity(f"{prefix}.outer_radius", require(t, "outer_radius", prefix), "[length]", positive=True)
        if Ro.magnitude <= Ri.magnitude:
            raise SceneError(f"{prefix}.outer_radius", t.get("outer_radius"), "a radius larger than inner_radius")
        Z = t.get("side_wall_gap")
        if Z is not None:
            Z = float(units.quantity(f"{prefix}.side_wall_gap", Z, "[length]", positive=True).magnitude)
        if "sections" in t:
            if "straight_length" in t:
                raise SceneError(f"{prefix}.straight_length", t["straight_length"],
                                 "either straight_length (the default race track) or sections")
            sections = _sections(t["sections"], f"{prefix}.sections")
        else:
            L = units.quantity(f"{prefix}.straight_length", require(t, "straight_length", prefix), "[length]",
                               positive=True)
            L = float(L.magnitude)
            sections = (("straight", L), ("curve", math.pi), ("straight", L), ("curve", math.pi))
        return cls(float(Ri.magnitude), float(Ro.magnitude), Z, sections=sections)

    def describe(self):
        return {"type": self.name, "inner_radius_m": self.inner_radius, "outer_radius_m": self.outer_radius,
                "side_wall_gap_m": self.side_wall_gap,
                "sections": [{"type": k, ("length_m" if k == "straight" else "angle_rad"): v} for k, v in self.sections]}


def _sections(rows, prefix) -> tuple:
    if not isinstance(rows, list) or not rows:
        raise SceneError(prefix, rows, "a list of tables, each {type = \"straight\", length = ...} or "
                                       "{type = \"curve\", angle = ...}")
    out = []
    for k, row in enumerate(rows):
        where = f"{prefix}[{k}]"
        if not isinstance(row, dict):
            raise SceneError(where, row, "a table")
        kind = require(row, "type", where)
        if kind not in SECTION_KEYS:
            raise SceneError(f"{where}.type", kind, "'straight' or 'curve'")
        check_keys(row, SECTION_KEYS[kind], where)
        if kind == "straight":
            value = units.quantity(f"{where}.length", require(row, "length", where), "[length]", positive=True)
            out.append(("straight", float(value.magnitude)))
        else:
            value = units.quantity(f"{where}.angle", require(row, "angle", where), "[]", positive=True)
            out.append(("curve", float(value.to("radian").magnitude)))
    return tuple(out)

"""Geometry: the domain across the flow and where its boundaries sit."""

from __future__ import annotations

import abc
from typing import ClassVar


class Geometry(abc.ABC):
    """A 1-D domain across the flow, x ∈ [0, H] (in σ), between two bounding boundaries.

    ``metric`` is "planar" (rectilinear channel) or "cylindrical" (axisymmetric annulus,
    r = r_inner + x); ``wall_names`` names the boundaries at x = 0 and x = H; ``depth`` is the
    side-wall gap W available to sphere centres (None: no side walls, periodic in z).

    The methods that place the flow take σ [m] and the two bounding boundaries
    (:class:`granulex.physics.boundaries.Boundary`): the flow spans the sphere centres, a
    boundary's ``centre_offset`` (in σ) from where the geometry puts it.
    """

    name: ClassVar[str] = ""
    wall_names: ClassVar[tuple[str, str]] = ("bottom", "top")
    side_wall_names: ClassVar[tuple[str, str]] = ("front", "rear")
    #: the keys of its [geometry] table ("type" included); ``from_table`` rejects any other
    #: with granulex.core.tables.check_keys ("did you mean")
    keys: ClassVar[tuple[str, ...]] = ()

    @property
    @abc.abstractmethod
    def metric(self) -> str: ...

    @abc.abstractmethod
    def flow_width(self, sigma: float, boundaries: tuple) -> float:
        """H/σ: the span available to sphere centres."""

    @property
    @abc.abstractmethod
    def depth(self) -> float | None:
        """Side-wall gap Z in metres (None without side walls)."""

    def flow_inner_radius(self, sigma: float, boundaries: tuple) -> float | None:
        """r at x = 0 in σ (cylindrical metric only)."""
        return None

    def wall_speed_factor(self, which: int, sigma: float, boundaries: tuple) -> float:
        """Ratio of the wall's speed at the flow boundary to its given speed (rigid rotation)."""
        return 1.0

    @classmethod
    @abc.abstractmethod
    def from_table(cls, t: dict, prefix: str = "geometry") -> "Geometry": ...

    def describe(self) -> dict:
        return {"type": self.name}

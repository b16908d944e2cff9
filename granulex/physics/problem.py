"""The dimensionless problem: what a scene becomes once, at the io boundary, and all the
layers below io see.

A :class:`FlowProblem` holds the base flow (lengths in σ, velocities in U, stresses in
ρ_s U²: the channel or annulus, its boundaries and their speeds, the mean loading, the body
force, the restitution and the base flow's closures) and, by name, the **parts** that
physics packs add (:class:`ProblemPart`: the gas groups of Chapter 4, the species of a
binary mixture of §3.2, …). The effects the problem calls for are selected from the
registry when it is built (granulex.physics.effects); a changed problem (continuation) gets
its own selection.
"""

from __future__ import annotations

import abc
from typing import ClassVar

from attrs import define, evolve, field

from ..core.errors import GranulexError, SceneError
from .boundaries import ImposedPlane
from .effects import select_effects


class ProblemPart(abc.ABC):
    """What a physics pack adds to a problem: dimensionless groups and its closures.

    ``closures`` maps each of the pack's closure families to the closure in use (listed in a
    solution's ``closures``); ``scales`` are SI scales the pack adds to the problem's (listed
    in a solution's ``scales``)."""

    name: ClassVar[str] = ""

    @property
    def closures(self) -> dict:
        return {}

    @property
    def scales(self) -> dict:
        return {}


@define(frozen=True)
class FlowProblem:
    """A scene made dimensionless (σ, U, ρ_s) — the only thing the models and solvers see.

    ``closures`` maps the base flow's closure families (granulex.physics.closures.FAMILIES:
    radial distribution, transport, effective restitution) to instances; ``parts`` maps a
    pack's name to its :class:`ProblemPart`.
    """

    H: float
    metric: str
    r0: float  # r at x = 0 (σ); 1 with planar metric, where r plays no role
    W: float | None
    walls: tuple  # (boundary at x = 0, boundary at x = H)
    wall_names: tuple
    wall_speeds: tuple  # at the flow boundary, in U
    side_walls: tuple
    nu_bar: float
    Fr: float
    e: float
    e_eff: float
    closures: dict
    exclude_effects: tuple = ()
    scales: dict = field(factory=dict)
    parts: dict = field(factory=dict)
    effects: list = field(init=False)

    def __attrs_post_init__(self):
        object.__setattr__(self, "effects", select_effects(self, self.exclude_effects))

    @property
    def R_bar(self) -> float:
        return self.r0 + 0.5 * self.H if self.metric == "cylindrical" else 1.0

    @property
    def active_effects(self) -> list[str]:
        return [e.name for e in self.effects]

    @property
    def radial_distribution(self):
        return self.closures["radial_distribution"]

    @property
    def transport(self):
        return self.closures["transport"]

    def part(self, name: str) -> ProblemPart:
        """The part the physics pack ``name`` added (a GranulexError naming the missing part)."""
        try:
            return self.parts[name]
        except KeyError:
            raise GranulexError(f"the problem has no '{name}' part (its parts: {', '.join(self.parts) or 'none'})") \
                from None

    def with_(self, **changes) -> "FlowProblem":
        """The problem with some base fields changed (its effects selected anew)."""
        return evolve(self, **changes)

    def with_part(self, name: str, **changes) -> "FlowProblem":
        """The problem with some fields of the part ``name`` changed."""
        return evolve(self, parts={**self.parts, name: evolve(self.part(name), **changes)})


def require_energy_sink(problem: FlowProblem) -> None:
    """Without any sink of fluctuation energy there is no steady state: T grows for ever."""
    walls = tuple(problem.walls) + tuple(problem.side_walls)
    if any(e.dissipative for e in problem.effects):
        return
    if any(w.inelastic or w.frictional for w in walls):
        return
    if any(isinstance(w, ImposedPlane) for w in walls):
        return  # a plane of imposed T (Fig. 3.11) carries the surplus energy out of the flow
    raise SceneError("particles.restitution", problem.e,
                     "a sink of fluctuation energy: with elastic, frictionless grains and walls there is no "
                     "steady state (give e < 1, friction, or an inelastic or frictional wall)")

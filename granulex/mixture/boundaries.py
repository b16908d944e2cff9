"""Walls seen by a binary mixture: one wall per species, and the reference constituent's."""

from __future__ import annotations

from typing import ClassVar

from attrs import define

from ..core.errors import SceneError
from ..physics.boundaries import Boundary, Wall
from .species import PAIR_PROPERTIES, SPECIES, pair_number

WALL_SPECIES_KEYS = tuple(PAIR_PROPERTIES)  # wall impact properties that may differ per species


@define(frozen=True)
class MixtureBoundary(Boundary):
    """A bounding or side wall of a binary mixture: the single-species wall of each species
    (lengths in its own diameter; the exact theory's boundary conditions (3.53)-(3.54)) and
    that of the reference constituent of diameter r_AB (the simplified theory's, §3.2.2, and
    where the flow boundary sits)."""

    reference_wall: Wall
    species: tuple  # (wall for A, wall for B)
    reference: ClassVar[str] = "Eqs. (3.53)-(3.54)"

    @property
    def name(self):
        return self.reference_wall.name

    @property
    def centre_offset(self) -> float:
        return self.reference_wall.centre_offset

    @property
    def frictional(self) -> bool:
        return any(w.frictional for w in (self.reference_wall, *self.species))

    @property
    def inelastic(self) -> bool:
        return any(w.inelastic for w in (self.reference_wall, *self.species))

    def describe(self):
        d = self.reference_wall.describe()
        d["species"] = {i: w.describe() for i, w in zip(SPECIES, self.species)}
        return d


def mixture_boundary(wcls, t: dict, prefix: str, phases: dict, XA: float, reference) -> MixtureBoundary:
    """A :class:`MixtureBoundary` of the wall type ``wcls`` from a wall table whose
    restitution, friction and tangential restitution may be tables {A = .., B = ..} (one
    value per species); the reference wall takes their number-fraction means."""
    per_species = {}
    for key in WALL_SPECIES_KEYS:
        value = t.get(key)
        if isinstance(value, dict):
            extra = set(value) - set(SPECIES)
            if extra or set(value) != set(SPECIES):
                raise SceneError(f"{prefix}.{key}", value, "a number, or a table with the keys A and B")
            per_species[key] = {i: pair_number(f"{prefix}.{key}.{i}", value[i], key) for i in SPECIES}

    def table(species):
        out = dict(t)
        for key, vals in per_species.items():
            out[key] = vals[species] if species else XA * vals["A"] + (1.0 - XA) * vals["B"]
        return out

    walls = tuple(wcls.from_table(table(i), prefix, phases[i]) for i in SPECIES)
    return MixtureBoundary(wcls.from_table(table(None), prefix, reference), walls)

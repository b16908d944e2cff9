"""The gas pack: grains in a viscous gas (thesis Chapter 4).

It owns the scene table [gas] (granulex.gas.scene), the closure families of §4.1
(granulex.gas.families; the thesis's correlations are granulex.closures.gas), the gas
effects (granulex.gas.effects, registered in ``granulex.effects``), the continuation in the
Stokes number (granulex.gas.continuation, ``granulex.continuations`` "stokes") and the gas
part of a problem (granulex.gas.groups). Its scenes are solved by the single-species
models, 1-D or the cross section, whose effects it adds.
"""

from __future__ import annotations

from ..physics.pack import PhysicsPack
from .families import FAMILIES
from .groups import groups_from_scene
from .scene import gas_from_table


class GasPack(PhysicsPack):
    """Grains in a viscous gas (Chapter 4): the [gas] table, the gas closures, effects and groups."""

    name = "gas"
    title = "grains in a viscous gas (Chapter 4)"
    tables = ("gas",)
    closure_families = FAMILIES

    def parse(self, table):
        return gas_from_table(table["gas"])

    def to_part(self, scene, base):
        return groups_from_scene(scene, base)

"""The development pack: where a bounded flow becomes fully developed (thesis Chapter 5).

It owns the scene table [development] (granulex.development.scene), the streamwise layout
of a track and its dimensionless data (granulex.development.part), the cross-sectional
averages of the balances (granulex.development.averaging, derived by
granulex.symbolic.development) and the model "streamwise_1d" that solves them
(granulex.development.model), the only one for its scenes. For the gas–particle
development of §5.4 it uses the gas pack's families and groups.
"""

from __future__ import annotations

from ..core.errors import SceneError
from ..gas.families import FAMILIES as GAS_FAMILIES
from ..physics.pack import PhysicsPack
from .part import development_part
from .scene import check_development_scene, development_from_table


class DevelopmentPack(PhysicsPack):
    """Flow development (Chapter 5): the [development] table, the streamwise layout and model."""

    name = "development"
    title = "flow development (Chapter 5)"
    tables = ("development",)
    closure_families = GAS_FAMILIES  # for the gas of §5.4 ([development.gas])
    default_model = "streamwise_1d"
    models = ("streamwise_1d",)

    def parse(self, table):
        return development_from_table(table)

    def closures(self, part, given, closures):
        """The gas closures only with a gas: without [development.gas] they are dropped, and
        naming one is an error."""
        if part.gas is not None:
            return closures
        for family in GAS_FAMILIES:
            if family in given:
                raise SceneError(f"closures.{family}", given[family], "no gas closure: the scene has no "
                                                                      "[development.gas] table")
        return {k: v for k, v in closures.items() if k not in GAS_FAMILIES}

    def check_scene(self, scene):
        check_development_scene(scene)

    def to_part(self, scene, base):
        return development_part(scene, base)

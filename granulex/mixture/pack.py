"""The mixture pack: binary mixtures of spheres (thesis §3.2).

It owns the scene tables [species.A], [species.B], [species.AB] and the gravity keys of
[flow] (granulex.mixture.scene), the closure family "mixture_theory"
(granulex.mixture.families; the exact and simplified theories are granulex.closures.mixture),
the walls seen by two species (granulex.mixture.boundaries), the mixture part of a problem
(granulex.mixture.problem) and its model, "binary_mixture_1d" (granulex.mixture.model), the
only one that solves its scenes.
"""

from __future__ import annotations

from ..physics.boundaries import ImposedPlane
from ..physics.pack import PhysicsPack
from .boundaries import mixture_boundary
from .families import FAMILIES
from .scene import OPTIONS, check_mixture_scene, mixture_closures, mixture_from_table, mixture_part


class MixturePack(PhysicsPack):
    """Binary mixtures (§3.2): the [species] tables, the mixture theories, walls and model."""

    name = "mixture"
    title = "binary mixtures (§3.2)"
    tables = ("species",)
    flow_keys = ("gravity", "gravity_number")
    closure_families = FAMILIES
    closure_options = OPTIONS
    default_model = "binary_mixture_1d"
    models = ("binary_mixture_1d",)

    def parse(self, table):
        return mixture_from_table(table)

    def closures(self, part, given, closures):
        return mixture_closures(given, closures)

    def boundary(self, part, wall_class, table, prefix):
        if issubclass(wall_class, ImposedPlane):
            return None  # a plane of imposed u and T is the same for both species
        return mixture_boundary(wall_class, table, prefix, part.phases, part.number_fraction_A, part.constituent)

    def check_scene(self, scene):
        check_mixture_scene(scene)

    def to_part(self, scene, base):
        return mixture_part(scene, base)

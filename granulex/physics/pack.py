"""Physics packs: self-contained slices of physics that plug into the framework.

A pack (registered in the entry-point group ``granulex.physics``) owns its scene tables,
its closure families and their defaults, its effects (``granulex.effects``), its solution
strategies (``granulex.continuations``), its part of the problem and, optionally, the model
its scenes use by default. The framework below the apps finds packs only through the
registry; no module of the core, physics, models, solve or io layers imports one.

The life of a pack's data: :meth:`PhysicsPack.parse` turns its tables into a
:class:`ScenePart` (SI units, validated, a SceneError naming the field otherwise), held by
the scene under the pack's name; :meth:`PhysicsPack.to_part` makes it dimensionless, a
:class:`granulex.physics.problem.ProblemPart` held by the problem under the same name, which
the pack's effects read as ``problem.part(name)``.
"""

from __future__ import annotations

import abc
from typing import ClassVar


class ScenePart(abc.ABC):
    """What a pack read from a scene, in SI units. ``reference_phase`` is the phase that sets
    the length and density scales and the restitution of the base flow when the scene has
    no [particles] table (a binary mixture's reference constituent), else None.
    ``loading`` is a nominal mean volume fraction when the part sets the loading of the flow
    in place of flow.mean_volume_fraction (a developing section given its flow rate), else
    None; the [flow] table then gives no loading."""

    @property
    def reference_phase(self):
        return None

    @property
    def loading(self) -> float | None:
        return None


class PhysicsPack(abc.ABC):
    """The contract of a physics pack (see the module docstring).

    Class attributes: ``name`` (the key of its scene and problem parts), ``title`` (what it
    adds, for messages), ``tables`` (the top-level scene tables it owns; a scene with one of
    them activates the pack), ``flow_keys`` (keys of [flow] it reads), ``closure_families``
    (family → (abstract class, default registry name), chosen in [closures]),
    ``closure_options`` (other keys of [closures] it reads → default), ``default_model`` (the
    registered model of its scenes unless ``solver.model`` says otherwise, or None) and
    ``models`` (the only models that solve its scenes, or None: any model whose effects
    support it).
    """

    name: ClassVar[str] = ""
    title: ClassVar[str] = ""
    tables: ClassVar[tuple[str, ...]] = ()
    flow_keys: ClassVar[tuple[str, ...]] = ()
    closure_families: ClassVar[dict] = {}
    closure_options: ClassVar[dict] = {}
    default_model: ClassVar[str | None] = None
    models: ClassVar[tuple[str, ...] | None] = None

    def active(self, table: dict) -> bool:
        """Whether a scene table calls for this pack (it has one of the pack's tables)."""
        return any(t in table for t in self.tables)

    @abc.abstractmethod
    def parse(self, table: dict) -> ScenePart:
        """The pack's part of a scene from the whole scene table (its own tables and flow keys)."""

    def closures(self, part: ScenePart, given: dict, closures: dict) -> dict:
        """The scene's closure names once the pack is active: ``given`` is the [closures]
        table as written, ``closures`` the names chosen so far (defaults filled in); returns
        them, with any the pack's physics fixes (a SceneError where a given one conflicts)."""
        return closures

    def boundary(self, part: ScenePart, wall_class: type, table: dict, prefix: str):
        """A boundary of ``wall_class`` read from its scene table, if the pack reads walls its
        own way (a binary mixture: one wall per species); None to read it as usual."""
        return None

    def check_scene(self, scene) -> None:
        """Cross-checks once the whole scene is built (SceneError naming the field)."""

    @abc.abstractmethod
    def to_part(self, scene, base):
        """The dimensionless :class:`~granulex.physics.problem.ProblemPart` of ``scene`` given
        the base flow problem ``base`` (its H, U, ν̄, scales; without parts)."""

"""Effects: the pieces of physics a problem calls for. Each contributes its own terms.

An effect is a registered class (entry-point group ``granulex.effects``). A problem selects
the effects that apply to it (:meth:`Effect.applies`), less those a scene excludes; a
model evaluates the selected effects it supports (:attr:`Effect.supports`) and nothing
else — an absent effect is never evaluated. The hooks, all optional, return dimensionless
terms (stresses in ρ_s U², lengths in σ) evaluated on the model's state
(granulex.physics.state):

* :meth:`momentum` — a streamwise force per unit volume (momentum balance);
* :meth:`momentum_flux` — a streamwise momentum flux, a shear stress added to the solid's;
* :meth:`energy` — sources of fluctuation energy per unit volume, each a named term of the
  energy budget, signed + for a source and − for a sink;
* :meth:`pressure_gradient` — a transverse pressure gradient;
* :attr:`fields` with :meth:`equation` and :meth:`initial_field` — unknown fields the effect
  adds and owns; other effects contribute to their equations with :meth:`extra_sources`;
* :meth:`report` and :meth:`validity_warnings` — what a solution shows.

Declarations: :attr:`fields` (unknowns it adds), :attr:`requires` (effects that must be
present with it), :attr:`supports` (the models, by name or by discretisation, that evaluate
its hooks), :attr:`required` (cannot be excluded), :attr:`dissipative` (a sink of fluctuation
energy, so that a steady state can exist), :attr:`order` (the assembly order: terms are
summed in it, and solutions list effects in it).
"""

from __future__ import annotations

from typing import ClassVar

from ..core import registry
from ..core.errors import SceneError


class Effect:
    name: ClassVar[str] = ""
    reference: ClassVar[str] = ""
    order: ClassVar[int] = 1000
    fields: ClassVar[tuple[str, ...]] = ()
    requires: ClassVar[tuple[str, ...]] = ()
    supports: ClassVar[tuple[str, ...]] = ()
    required: ClassVar[bool] = False
    dissipative: ClassVar[bool] = False

    @classmethod
    def applies(cls, problem) -> bool:
        """Whether a problem calls for this effect."""
        return False

    @classmethod
    def check(cls, problem) -> None:
        """Raise SceneError if the problem lacks what this (selected) effect needs."""

    @classmethod
    def evaluated_by(cls, model) -> bool:
        """Whether ``model`` (a granulex.models.base.DiscreteModel) evaluates this effect's
        hooks: its registry name or its discretisation is in :attr:`supports`."""
        return model.name in cls.supports or model.discretisation in cls.supports

    def momentum(self, s):
        return None

    def momentum_flux(self, s):
        """A streamwise momentum flux (shear stress) added to the solid's, in the model's face
        layout (1-D: the n + 2 places [x = 0, the n faces, x = H]); ``s.extra_sources`` holds
        the sources of the extra fields."""
        return None

    def energy(self, s) -> dict:
        return {}

    def pressure_gradient(self, s):
        return None

    def extra_sources(self, s) -> dict:
        """Volumetric sources in the equations of fields other effects add: {field: array}."""
        return {}

    def equation(self, s, field: str, sources):
        """Residual rows of a field this effect adds, given the others' ``sources``."""
        raise NotImplementedError(f"{type(self).__name__} adds no field {field!r}")

    def initial_field(self, model, field: str, base: dict):
        """A first guess of a field this effect adds, from the base fields' guess."""
        raise NotImplementedError(f"{type(self).__name__} adds no field {field!r}")

    def initial_temperature(self, problem, shear: float):
        """A first guess of T (in U²) for a mean shear rate ``shear`` (in U/σ), or None. The
        model starts from the lowest guess its effects propose."""
        return None

    def report(self, s) -> dict:
        """Profiles and wall quantities this effect adds to a solution's summary."""
        return {}

    def validity_warnings(self, s) -> list[str]:
        """Where a converged state leaves the validity ranges of this effect's closures."""
        return []


def registered_effects() -> list[type[Effect]]:
    """Every registered effect, in assembly order."""
    return sorted(registry.load_all("granulex.effects"), key=lambda cls: (cls.order, cls.name))


def select_effects(problem, exclude=()) -> list[Effect]:
    """The effects a problem calls for, less those the user excluded; an effect whose
    ``requires`` were excluded, or whose :meth:`Effect.check` fails, is a SceneError."""
    known = {e.name: e for e in registered_effects()}
    for name in exclude:
        if name not in known:
            raise SceneError("effects.exclude", name, f"one of {', '.join(known)}")
        if known[name].required:
            raise SceneError("effects.exclude", name, f"an effect that can be removed ('{name}' is the model "
                                                      "itself)")
        if not known[name].applies(problem):
            raise SceneError("effects.exclude", name, "an effect this scene has (it is not present)")
    selected = [cls for cls in known.values() if cls.applies(problem) and cls.name not in exclude]
    names = {cls.name for cls in selected}
    for cls in selected:
        for needed in cls.requires:
            if needed not in names:
                raise SceneError("effects.exclude", needed,
                                 f"'{needed}' kept, or '{cls.name}' excluded too: the effect '{cls.name}' needs "
                                 f"'{needed}'" + (f" (the field {', '.join(known[needed].fields)})"
                                                  if known[needed].fields else ""))
        cls.check(problem)
    return [cls() for cls in selected]

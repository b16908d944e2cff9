"""What bounds the flow: walls with a flux model, and planes of imposed state.

A :class:`Boundary` is anything a geometry places at either end of its domain (or at its
side walls). Two kinds are provided, as separate abstract classes:

* :class:`Wall` — a surface with a flux model (Chapter 2): the stress ratio S/N and the
  fluctuation-energy flux Q/(N√T) as functions of the slip and √T;
* :class:`ImposedPlane` — a plane across the flow where u and T are given instead of a wall
  condition (thesis §3.2.3, Fig. 3.11); it has no flux model (the models recover the stress
  and the energy flux through it from the half-cell balances, granulex.models.planes).

Concrete boundaries live in plug-in packages (``granulex.geometries``) and are found by
name in the registry group ``granulex.walls``. All quantities are dimensionless (velocities
in U, lengths in σ) except where a docstring says otherwise.
"""

from __future__ import annotations

import abc
from typing import ClassVar


class Boundary(abc.ABC):
    """A bounding surface. ``centre_offset`` is the distance, in σ, from the boundary's
    reference surface (where a geometry places it: the bump centres of a bumpy wall, the face
    of a flat wall, or the plane itself) to the nearest sphere centre: the flow spans the
    sphere-centre positions between the two offsets."""

    name: ClassVar[str] = ""
    reference: ClassVar[str] = ""
    #: the keys its scene table may hold ("type" and "velocity" included); ``from_table``
    #: rejects any other with granulex.core.tables.check_keys ("did you mean")
    keys: ClassVar[tuple[str, ...]] = ()

    @property
    def centre_offset(self) -> float:
        """(d + σ)/2 in σ for bumps of diameter d; ½ for a flat wall."""
        return 0.5

    @property
    def frictional(self) -> bool:
        return False

    @property
    def inelastic(self) -> bool:
        return True

    def describe(self) -> dict:
        return {"type": self.name, "reference": self.reference}


class Wall(Boundary):
    """A bounding surface and its flux model.

    ``v`` is the velocity of the wall relative to the flow at the flow boundary (in U),
    ``w = √T`` (in U). A wall returns

    * :meth:`normal_stress_factor` ñ ≡ N / (½ρχT), the normal stress in the unit the thesis
      uses for collisional transfers;
    * :meth:`stress_ratio` S/N (odd in v: the wall drags the flow towards its velocity);
    * :meth:`energy_flux` Q/(N√T), positive when fluctuation energy enters the flow.

    Each must accept complex arrays (complex-step Jacobians). A scene builds a wall with the
    classmethod ``from_table(table, prefix, particles)``.
    """

    @abc.abstractmethod
    def normal_stress_factor(self, v, w): ...

    @abc.abstractmethod
    def stress_ratio(self, v, w): ...

    @abc.abstractmethod
    def energy_flux(self, v, w): ...

    def switches(self, v, w) -> dict:
        """Functions of (v, w) whose change of sign switches the wall's flux model between
        branches (e.g. sticking to sliding contacts): {what: array}. A side wall's switch
        inside the flow is a kink of the sources, which limits what extrapolation gains."""
        return {}

    def compiled_form(self):
        """``(kind, parameters)`` of this wall's S/N and Q/(N√T) in the generated, compiled
        kernels of the 1-D models (the kinds are listed by granulex.symbolic.fused), or None:
        a model then evaluates the wall through its methods, with complex-step derivatives.
        Read it with :func:`compiled_form_of`, which refuses the form to a subclass that
        overrides the fluxes without declaring its own."""
        return None


def compiled_form_of(wall):
    """``wall.compiled_form()``, or None when the class that declares that form is not the one
    that defines the wall's ``stress_ratio``, ``energy_flux`` and ``normal_stress_factor`` (a
    user subclass changed the physics: its fluxes are evaluated as written)."""
    cls = type(wall)
    owner = next((k for k in cls.__mro__ if "compiled_form" in k.__dict__), None)
    if owner is None or owner is Wall:
        return None
    for method in ("stress_ratio", "energy_flux", "normal_stress_factor"):
        if getattr(cls, method, None) is not getattr(owner, method, None):
            return None
    return wall.compiled_form()


class ImposedPlane(Boundary):
    """A plane of imposed state (thesis §3.2.3, Fig. 3.11): the mean velocity u is its
    ``velocity`` (as for a wall) and the fluctuation velocity √T [m/s] is
    :attr:`fluctuation_velocity`. The plane lies at sphere-centre positions: it *is* the flow
    boundary (``centre_offset`` = 0). It has no flux model and carries away whatever
    fluctuation energy the flow does not dissipate, so it counts as an energy sink."""

    @property
    @abc.abstractmethod
    def fluctuation_velocity(self) -> float:
        """√T imposed at the plane [m/s]."""

    @property
    def centre_offset(self) -> float:
        return 0.0

    @property
    def inelastic(self) -> bool:
        return False

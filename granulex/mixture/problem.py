"""The mixture part of a problem: the species, their kinetic theory and the transverse load."""

from __future__ import annotations

from typing import ClassVar

from attrs import define

from ..physics.problem import ProblemPart


@define(frozen=True)
class MixturePart(ProblemPart):
    """A binary mixture (thesis §3.2): its kinetic theory (family "mixture_theory", built for
    the two species' size and mass ratios and pair properties), the mean composition n̄_A/n̄,
    the transverse gravity g r_AB/U² towards −y (3.37), and e_eff of the reference constituent (the base
    flow's e_eff at the scene), to which the theory's dissipation is referred when a
    continuation softens the base flow's e_eff."""

    theory: object
    number_fraction_A: float
    gravity: float
    e_eff_ref: float
    name: ClassVar[str] = "mixture"

    @property
    def closures(self) -> dict:
        return {"mixture_theory": self.theory}

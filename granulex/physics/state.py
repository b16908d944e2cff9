"""The typed state a model evaluates at one iterate, which the effects read.

Every array holds values at the model's nodes (a leading batch axis is allowed: the
Jacobian evaluates its complex-step perturbations in one call). Fields an effect adds as
unknowns (e.g. the gas velocity u_g) are in :attr:`State.fields` by name; the sources other
effects put into their equations are in :attr:`State.extra_sources`; quantities several
effects share are computed once per state with :meth:`State.memo`. A model with more
unknowns (a binary mixture's species) subclasses the state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable


@dataclass(eq=False, slots=True, kw_only=True)
class State:
    """Point values, dimensionless: u/U, T/U², w = √T/U, P/(ρ_s U²), ν, ρ/ρ_s (``rho``), the
    number density in volume-fraction units (``n_nu``), η/(ρ_s σ U) and κ/(ρ_s σ U)."""

    problem: Any  # granulex.physics.problem.FlowProblem
    model: Any  # the discrete model (its grid spacing and control volumes)
    u: Any
    T: Any
    w: Any
    P: Any
    nu: Any
    rho: Any
    n_nu: Any
    eta: Any
    kappa: Any
    G: Any = None  # ν g₀(ν) of a single species
    fields: dict = field(default_factory=dict)
    extra_sources: dict = field(default_factory=dict)
    cache: dict = field(default_factory=dict)

    def memo(self, key: str, compute: Callable[["State"], Any]):
        """``compute(self)``, evaluated once per state and ``key``."""
        if key not in self.cache:
            self.cache[key] = compute(self)
        return self.cache[key]


@dataclass(eq=False, slots=True, kw_only=True)
class FlowState1D(State):
    """The state of a 1-D vertex-centred finite-volume model (granulex.models.fv1d): the
    metric r (r = r₀ + x in an annulus, 1 in a channel), face values (shear rate r d(u/r)/dr,
    η, momentum flux r²ηγ̇, heat flux rκ dT/dr), the bounding walls' slip v, S/N, Q/(N√T),
    shear stress τ and energy flux Q, and the nodal shear production. (The contact of a side
    wall with the flow is the model's: ``model.side_wall_contact(state, wall)``.)"""

    r: Any = None
    shear_face: Any = None
    eta_face: Any = None
    mom_face: Any = None
    heat_face: Any = None
    slip: Any = None
    stress_ratio: Any = None
    energy_flux: Any = None
    tau_wall: Any = None
    Q_wall: Any = None
    shear_production: Any = None

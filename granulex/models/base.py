"""The contract of a discrete model, which the solve layer drives without knowing the model.

A model turns a :class:`~granulex.physics.problem.FlowProblem` on a grid into a residual
R(z) of its unknown vector z. The solve layer (Newton, pseudo-transient and parameter
continuation, Richardson estimates) uses only the methods below. A model never calls the
solver: a homotopy it needs is offered as :meth:`DiscreteModel.continuation_parameters`,
a model whose first guess comes from another model's solution names it in
:attr:`DiscreteModel.warm_start`, and a model that can often skip its homotopies offers a
:class:`DirectStart` (:meth:`DiscreteModel.direct_start`); the solve layer runs them all.

Models are registered in the entry-point group ``granulex.models`` and chosen by
``solver.model`` (or by a physics pack's ``default_model``).
"""

from __future__ import annotations

import abc
from typing import Callable, ClassVar

import numpy as np
from attrs import define

from ..core.errors import SceneError
from .compiled import volume_fraction


@define(frozen=True)
class ContinuationParameter:
    """A homotopy the model offers: ``at(s)`` is the model with its parameter at s ∈ [0, 1]
    (s = 1 is the problem itself), followed from s = 0 by the solve layer with step control
    before the model's own solve (grow after success, halve after failure; Newton to
    ``tolerance`` with at most ``max_iterations`` per step). If it stalls before s = 1,
    ``on_stall(model, z, s, residual_history)`` may raise the typed error that names the
    cause; otherwise the solve goes on from the last converged state."""

    name: str
    at: Callable
    first_step: float = 0.25
    min_step: float = 1e-3
    tolerance: float = 1e-8
    max_iterations: int = 40
    on_stall: Callable | None = None


@define(frozen=True)
class DirectStart:
    """A cheaper start than a model's homotopies: a simpler ``problem``, solved by the
    registered model ``model``, whose solution seeds the model's first guess
    (``initial_guess(seed)``), from which Newton solves the model's own problem directly. If
    the seeding solve or that Newton solve fails, the solve layer follows the homotopies from
    the plain first guess instead; ``what`` names the simpler problem where the solution
    says which start it took."""

    problem: object
    model: str
    what: str


class DiscreteModel(abc.ABC):
    """A discrete model of one problem on one grid.

    Class attributes: ``name`` (registry name), ``method`` (shown in provenance),
    ``discretisation`` (the layout effects declare support for: "fv1d", "fv2d"),
    ``native_effects`` (effects whose physics the model implements in its own equations;
    their hooks are not called, but they are active), ``supersedes`` (effects the model
    resolves by its own geometry instead, not listed as active), ``warm_start`` (a model
    whose solution seeds this one, or None), ``parts_required`` (problem parts, by pack name,
    the model needs) and ``parts_supported`` (the only other parts it takes; None: any part,
    whose effects then say whether they support the model).
    """

    name: ClassVar[str] = ""
    method: ClassVar[str] = ""
    discretisation: ClassVar[str] = ""
    native_effects: ClassVar[tuple[str, ...]] = ()
    supersedes: ClassVar[tuple[str, ...]] = ()
    warm_start: ClassVar[str | None] = None
    parts_required: ClassVar[tuple[str, ...]] = ()
    parts_supported: ClassVar[tuple[str, ...] | None] = None

    problem: object
    grid: tuple
    field_names: tuple
    #: indices of the interior nodes a grid fitted to kinks placed on them (the error
    #: expansion is smooth on each side; an extrapolation's interpolated correction stops there)
    fitted_nodes: tuple = ()

    # ------------------------------------------------------------------ compatibility
    @classmethod
    def check(cls, problem) -> None:
        """Raise SceneError if ``problem`` is not one this model solves (missing or foreign parts)."""
        for part in cls.parts_required:
            if part not in problem.parts:
                raise SceneError("solver.model", cls.name, f"a model for the scene's physics: '{cls.name}' needs the "
                                                           f"'{part}' physics")
        for part in problem.parts:
            if cls.parts_supported is not None and part not in cls.parts_supported + cls.parts_required:
                raise SceneError("solver.model", cls.name, f"a model that takes the '{part}' physics")

    def evaluated_effects(self) -> list:
        """The problem's effects whose hooks this model evaluates, in assembly order; an effect
        the model neither evaluates, implements nor supersedes is a SceneError."""
        out = []
        for eff in self.problem.effects:
            if eff.name in self.native_effects or eff.name in self.supersedes:
                continue
            if not eff.evaluated_by(self):
                raise SceneError("solver.model", self.name, f"a model that supports the effect '{eff.name}' "
                                                            f"(it is evaluated by: {', '.join(eff.supports)})")
            out.append(eff)
        return out

    @property
    def active_effects(self) -> list[str]:
        return [e.name for e in self.problem.effects if e.name not in self.supersedes]

    @property
    def nu_max(self) -> float:
        """The volume fraction at which the model's closures stop being physical."""
        return self.problem.radial_distribution.nu_max

    # ------------------------------------------------------------------ grid
    @classmethod
    @abc.abstractmethod
    def default_grid(cls, points: int, problem) -> tuple:
        """The grid (intervals per direction) for ``points`` intervals across the flow."""

    @staticmethod
    @abc.abstractmethod
    def common_nodes(field_fine):
        """The nodes of a grid twice as coarse."""

    @abc.abstractmethod
    def locate(self, index: int) -> str:
        """Where node ``index`` is, in words (for messages)."""

    # ------------------------------------------------------------------ equations
    @abc.abstractmethod
    def state(self, z):
        """The state (granulex.physics.state) of the unknowns z."""

    @abc.abstractmethod
    def residual(self, z, parts: bool = False):
        """R(z); with ``parts``, also (state, energy budget)."""

    @abc.abstractmethod
    def linearise(self, z, shift=None):
        """A solver of (J(z) + diag(shift)) dz = rhs."""

    @abc.abstractmethod
    def mass(self, z):
        """Diagonal of ∂R/∂(dz/dt) of the transient balances (pseudo-transient continuation)."""

    @property
    @abc.abstractmethod
    def log_unknowns(self):
        """Mask of the unknowns that are logarithms (their Newton steps are limited)."""

    # ------------------------------------------------------------------ guesses and outputs
    @abc.abstractmethod
    def initial_guess(self, seed=None):
        """A first guess; ``seed`` = (model, z) of the :attr:`warm_start` model's solution, or
        of the :meth:`direct_start` model's."""

    def warm_start_grid(self) -> tuple | None:
        """The grid of the :attr:`warm_start` model's seeding solve."""
        return None

    def continuation_parameters(self) -> list[ContinuationParameter]:
        """Homotopies the solve layer follows from the first guess before solving."""
        return []

    def direct_start(self) -> DirectStart | None:
        """A :class:`DirectStart` tried before the homotopies, or None."""
        return None

    @abc.abstractmethod
    def interpolate(self, z_coarse, coarse):
        """Prolong a solution of the same model on another grid (warm starts)."""

    @abc.abstractmethod
    def fields(self, z) -> dict:
        """u/U, √T/U, ν and further fields at the nodes (for error estimates)."""

    @abc.abstractmethod
    def summarise(self, z) -> dict:
        """Profiles, wall quantities, budget and mean loading of a converged state."""

    def diagnosis(self, z) -> str:
        """The likely cause of a failed solve that only this model can name, read off the
        last iterate z ("" to leave it to the generic diagnosis of the solve layer)."""
        return ""

    def profiles(self, z) -> dict:
        """What an extrapolation needs of a coarser grid's solution: the profiles, fields and
        wall rows of :meth:`summarise` (by default all of it)."""
        return self.summarise(z)

    def budget_terms(self, z) -> dict:
        """The signed terms of the fluctuation-energy budget of the state z (they sum to zero
        at a steady state): what the solver checks before it returns a state."""
        return self.residual(z, parts=True)[2]

    def kinks(self, z) -> list[str]:
        """Where a converged state crosses a kink of its closures or walls — a switch between
        two branches, continuous but with a jump in slope, such as g₀ changing form at ν_f —
        in words (the first crossing of each of :meth:`kink_functions`). Between nodes a kink
        leaves the discretisation error erratic in h, so an extrapolated solution either puts
        a node on it (:attr:`fitted_nodes`) or estimates its error conservatively there
        (granulex.solvers.richardson)."""
        return [f"{what}, {self.locate(j)}" for what, f in self.kink_functions(self.fields(z))
                for j in sign_changes(f)[:1]]

    def kink_functions(self, fields) -> list[tuple[str, np.ndarray]]:
        """(what, f): functions of the nodal ``fields`` (:meth:`fields`) whose change of sign
        is a kink — here the radial distribution's kinks ν = ν_k, as P/(ρ_sT)(ν) − P/(ρ_sT)(ν_k)
        where the problem has a transport closure: ν itself has a jump in slope at ν_k, P/T
        is smooth there, so its roots interpolate to second order between nodes."""
        rd = self.problem.closures.get("radial_distribution")
        level = self._pressure_over_temperature() or (lambda nu: nu)
        return [(f"g₀ '{rd.name}' changes form at ν = {value:g}", level(fields["nu"]) - level(value))
                for value in getattr(rd, "kinks", ())]

    def kinked_fields(self) -> dict:
        """{field: (g, g⁻¹)} for the nodal fields that have a jump in slope at a kink
        themselves, g a smooth function of them there (its inverse g⁻¹): an extrapolation at
        a node on the kink extrapolates g (granulex.solvers.richardson.extrapolate_array).
        Here ν, through P/(ρ_sT)(ν) of the transport closure (and the equation of state
        inverted, in C where compiled), where the radial distribution has kinks."""
        level = self._pressure_over_temperature()
        if not getattr(self.problem.closures.get("radial_distribution"), "kinks", ()) or level is None:
            return {}
        return {"nu": (level, lambda p_over_T: volume_fraction(self.problem, p_over_T))}

    def _pressure_over_temperature(self):
        """ν ↦ P/(ρ_sT) of the problem's transport closure with its radial distribution (smooth
        across g₀'s kinks), or None without a transport closure."""
        closures = self.problem.closures
        if "transport" not in closures:
            return None
        rd = closures.get("radial_distribution")
        return lambda nu: closures["transport"].pressure(nu, rd.G(nu))

    def kink_positions(self, fields) -> list[float]:
        """Coordinates of the kinks the nodal ``fields`` cross, for a grid fitted to them;
        none by default (a model without fitted grids)."""
        return []

    def fitted_model(self, positions, intervals: int):
        """The model class whose grids have nodes at the kinks at ``positions`` for grids of
        intervals × 2^k, or None (by default: the model has only uniform grids)."""
        return None


def collect_extra_sources(model, s) -> dict:
    """The sources the model's evaluated effects put into the equations of the fields effects
    add, summed in assembly order and kept in ``s.extra_sources``: gathered before the other
    hooks run, which may use them (e.g. a wall stress recovered from the balance of a half
    cell next to a Dirichlet row)."""
    zeros = np.zeros_like(s.u)
    sources = {f: zeros for f in model.extra_fields}
    for eff in model.effects:
        for f, src in eff.extra_sources(s).items():
            sources[f] = sources[f] + src
    s.extra_sources = sources
    return sources


def profile_name(key: str) -> str:
    """The reported name of a field: velocities are in U (u_g → u_g_over_U)."""
    return f"{key}_over_U" if key.startswith("u_") and not key.endswith("_over_U") else key


def sign_changes(a) -> list[int]:
    """Flat indices of the nodes after which ``a`` changes sign along some axis."""
    a = np.sign(np.real(np.asarray(a)))
    if a.ndim == 1:
        return np.flatnonzero(np.diff(a)).tolist()
    found = set()
    for axis in range(a.ndim):
        idx = np.argwhere(np.diff(a, axis=axis) != 0)
        found |= {int(np.ravel_multi_index(tuple(i), a.shape)) for i in idx}
    return sorted(found)

"""Fully developed 1-D flow of a binary mixture of spheres A and B (thesis §3.2).

Rectilinear cell, periodic in z or between flat side walls (depth-averaged as the single
species, (3.24)-(3.30)), bounding walls moving in x, optional gravity g towards −y; or the
axisymmetric Couette cell (geometry "annulus", §3.2.3, Fig. 3.12) with the metric of the
single-species model (torque r²η r d(u/r)/dr, heat flux r κ dT/dr, r-weighted constraints
(3.34)) and the centripetal acceleration u²/r in place of g in (3.37) and in the segregation
equation: dP/dr = +ρu²/r. The side-wall terms and u²/r are those of the effects
``side_walls`` and ``curvature`` (granulex.effects), evaluated on the mixture state with the
mixture's side-wall contact (:meth:`BinaryMixtureModel.wall_contact`). The balances (3.36)-(3.38) with the mixture closures of
``closures/mixture.py`` (registered "jenkins_mancini" or "arnarson_jenkins"), equipartition
T_A = T_B = T:

* streamwise momentum (3.36): dS/dy = 0 (+ ρf with a streamwise body force), S = η du/dy;
* fluctuation energy (3.38): −dq/dy + S du/dy − γ = 0, q = −κ dT/dy;
* transverse momentum (3.37): dP/dy = −ρg, P from (3.39) (exact) or (3.56) (simplified);
* composition: d ln(n_A/n_B)/dy = 4/(1 − 4x²) dx/dy, x = (n_A − n_B)/(2n), from (3.51)-(3.52)
  combined (exact theory) or the re-derived (3.60) (simplified theory), ``log_ratio_gradient``
  of either (x loses its digits where one species nearly vanishes);
* integral constraints (3.55) on each species, written for ν_i = v_i n_i:
  I_i(0) = 0, dI_i/dy = ν_i/H, I_i(H) = ν̄_i.

Unknowns per node (interleaved, banded as in :class:`granulex.model.Model`):
u, ℓ = ln T, ln ν_A, ln ν_B, I_A, I_B. n_A, n_B > 0 for every iterate by construction.
The simplified theory's ζ form (3.61)-(3.65) is not needed: constraining both I_A and I_B
is equivalent to constraining the mean ν and the mean ζ (ζ and ν are linear in n_A, n_B).

Boundary conditions: (3.53)-(3.54) for the exact theory, each species seeing the
single-species wall built with its own diameter (θ_i = arcsin((d + s)/(d + 2r_i))) and
fluctuation velocity w_i = (T/m_i)^½ (T an energy); S = Σ_i P_i (S/N)_i, Q = Σ_i Q_i,
Q_i = (Q/(N√T))_i P_i w_i. The simplified theory uses the single-species wall of the
equivalent constituent (diameter r_AB, mass m_AB/2) (§3.2.2).

Units: those of closures/mixture.py — lengths in r_AB (mean diameter), masses in
m̄ = m_AB/2, velocities in U, T/(m̄U²), stresses in ρ_ref U² with ρ_ref = m̄/(π r_AB³/6). For
identical species they are those of the single-species model.
"""

from __future__ import annotations

import inspect
import math
from types import SimpleNamespace
from typing import ClassVar

import numpy as np
from attrs import define

from . import registry, units
from .base import Closure, SolidPhase, Wall
from .errors import MISSING, SceneError
from .model import Model, nodal_shear_production

FIELDS = ("u", "lnT", "ln_nu_A", "ln_nu_B", "I_A", "I_B")
SHARED_EFFECTS = ("side_walls", "curvature")  # evaluated by granulex.effects on the mixture state
U_, L_, A_, B_, IA_, IB_ = range(len(FIELDS))
NU_C = 0.64  # the mixture closures are not evaluated at or above random close packing
SPECIES = ("A", "B")
PAIR_PROPERTIES = {"restitution": (0.0, 1.0, True, "a coefficient of restitution"),
                   "friction": (0.0, None, False, "a friction coefficient"),
                   "tangential_restitution": (-1.0, 1.0, False, "a tangential restitution")}
SPECIES_KEYS = ("diameter", "density", "restitution", "friction", "tangential_restitution", "number_fraction")
WALL_SPECIES_KEYS = tuple(PAIR_PROPERTIES)  # wall impact properties that may differ per species


# --------------------------------------------------------------------------- scene parts
class BinaryMixture(Closure):
    """A binary mixture: its kinetic theory (family "mixture_theory"), the two species and the
    mean composition. Carried to the model as the Problem's ``transport``."""

    family: ClassVar[str] = "transport"

    def __init__(self, theory, phases: dict, number_fraction_A: float, gravity: float = 0.0,
                 gravity_number: float | None = None, e_eff_ref: float = 1.0):
        self.theory = theory
        self.phases = phases
        self.number_fraction_A = number_fraction_A
        self.gravity = gravity  # m/s², towards −y
        self.gravity_number = gravity_number  # g r_AB/U² if given directly
        self.e_eff_ref = e_eff_ref  # e_eff of the equivalent constituent (Problem.e_eff of the scene)
        self.name = theory.name
        self.reference = theory.reference
        self.validity = dict(theory.validity)

    def gravity_over(self, problem) -> float:
        """g r_AB/U² (towards −y)."""
        if self.gravity_number is not None:
            return self.gravity_number
        return self.gravity * problem.scales["sigma_m"] / problem.scales["U_m_per_s"] ** 2

    def describe(self) -> dict:
        d = self.theory.describe()
        d.update(number_fraction_A=self.number_fraction_A,
                 species={i: {"diameter_m": p.diameter, "density_kg_per_m3": p.density} for i, p in self.phases.items()})
        return d


@define(frozen=True)
class MixtureWall(Wall):
    """A bounding wall seen by a binary mixture: the single-species wall of each species
    (lengths in its own diameter; used by the exact theory, (3.53)-(3.54)) and that of the
    equivalent constituent of diameter r_AB (simplified theory, and the flow width H)."""

    equivalent: Wall
    species: tuple  # (wall for A, wall for B)
    reference: ClassVar[str] = "Eqs. (3.53)-(3.54)"

    @property
    def name(self):
        return self.equivalent.name

    @property
    def bumps(self):  # what problem_from_scene reads for H = Y − (d₀ + d₁)/2 − r_AB
        return getattr(self.equivalent, "bumps", self.equivalent)

    @property
    def frictional(self) -> bool:
        return any(w.frictional for w in (self.equivalent, *self.species))

    @property
    def inelastic(self) -> bool:
        return any(w.inelastic for w in (self.equivalent, *self.species))

    @property
    def imposed_fluctuation_velocity(self):  # a plane of imposed state (granulex.planes)
        return self.equivalent.imposed_fluctuation_velocity

    def normal_stress_factor(self, v, w):
        return self.equivalent.normal_stress_factor(v, w)

    def stress_ratio(self, v, w):
        return self.equivalent.stress_ratio(v, w)

    def energy_flux(self, v, w):
        return self.equivalent.energy_flux(v, w)

    def describe(self):
        d = self.equivalent.describe()
        d["species"] = {i: w.describe() for i, w in zip(SPECIES, self.species)}
        return d


def _pair_number(field, value, key):
    lo, hi, lo_open, what = PAIR_PROPERTIES[key]
    return units.number(field, value, low=lo, high=hi, low_open=lo_open, what=what)


def species_from_table(t: dict, check_keys, require):
    """[species.A], [species.B] and the optional cross-impact table [species.AB]:
    returns ({"A": SolidPhase, "B": SolidPhase}, n̄_A/n̄, {property: {"AA", "AB", "BB"}})."""
    check_keys(t, ("A", "B", "AB"), "species")
    phases, fractions = {}, {}
    for i in SPECIES:
        ti = require(t, i, "species")
        prefix = f"species.{i}"
        check_keys(ti, SPECIES_KEYS, prefix)
        phases[i] = SolidPhase.from_table({k: v for k, v in ti.items() if k != "number_fraction"}, prefix)
        if "number_fraction" in ti:
            fractions[i] = units.number(f"{prefix}.number_fraction", ti["number_fraction"], low=0, high=1,
                                        low_open=True, high_open=True, what="a species number fraction n̄_i/n̄")
    if not fractions:
        raise SceneError("species.A.number_fraction", MISSING,
                         "the number fraction n̄_A/n̄ of one species (the other is 1 − it)")
    XA = fractions.get("A", 1.0 - fractions.get("B", 0.0))
    if len(fractions) == 2 and abs(fractions["A"] + fractions["B"] - 1.0) > 1e-9:
        raise SceneError("species.B.number_fraction", fractions["B"],
                         f"1 − species.A.number_fraction = {1.0 - fractions['A']:.6g} (or give only one)")
    cross_t = t.get("AB", {})
    check_keys(cross_t, tuple(PAIR_PROPERTIES), "species.AB")
    pairs = {}
    for key in PAIR_PROPERTIES:
        a, b = getattr(phases["A"], key), getattr(phases["B"], key)
        ab = _pair_number(f"species.AB.{key}", cross_t[key], key) if key in cross_t else 0.5 * (a + b)
        pairs[key] = {"AA": a, "AB": ab, "BB": b}
    return phases, XA, pairs


def equivalent_phase(phases: dict, XA: float, pairs: dict) -> SolidPhase:
    """The equivalent single constituent of §3.2.2: diameter r_AB = (σ_A + σ_B)/2, mass m_AB/2
    (so density ρ_ref = m̄/(π r_AB³/6)); impact properties averaged over the pairs with the
    collision weights X_A², 2X_AX_B, X_B² (used only for the equivalent e_eff)."""
    A, B = phases["A"], phases["B"]
    d = 0.5 * (A.diameter + B.diameter)
    m_bar = 0.5 * (A.density * A.diameter**3 + B.density * B.diameter**3)  # × π/6
    weights = {"AA": XA**2, "AB": 2.0 * XA * (1.0 - XA), "BB": (1.0 - XA) ** 2}
    mean = {k: sum(weights[p] * pairs[k][p] for p in weights) for k in pairs}
    return SolidPhase(d, m_bar / d**3, mean["restitution"], mean["friction"], mean["tangential_restitution"])


def mixture_wall_from_table(wcls, t: dict, prefix: str, phases: dict, XA: float, equivalent: SolidPhase):
    """A :class:`MixtureWall` from a wall table whose restitution, friction and tangential
    restitution may be tables {A = .., B = ..} (one value per species)."""
    per_species = {}
    for key in WALL_SPECIES_KEYS:
        value = t.get(key)
        if isinstance(value, dict):
            extra = set(value) - set(SPECIES)
            if extra or set(value) != set(SPECIES):
                raise SceneError(f"{prefix}.{key}", value, "a number, or a table with the keys A and B")
            per_species[key] = {i: _pair_number(f"{prefix}.{key}.{i}", value[i], key) for i in SPECIES}

    def table(species):
        out = dict(t)
        for key, vals in per_species.items():
            out[key] = vals[species] if species else XA * vals["A"] + (1.0 - XA) * vals["B"]
        return out

    walls = tuple(wcls.from_table(table(i), prefix, phases[i]) for i in SPECIES)
    return MixtureWall(wcls.from_table(table(None), prefix, equivalent), walls)


def mixture_theory(name: str, phases: dict, XA: float, pairs: dict, diffusion_terms: int):
    """The registered mixture theory ``name`` for the two species."""
    cls = registry.resolve("granulex.closures", name, field="closures.mixture_theory", base=Closure)
    if getattr(cls, "family", None) != "mixture_theory":
        raise SceneError("closures.mixture_theory", name, "a mixture theory ('jenkins_mancini' or 'arnarson_jenkins')")
    A, B = phases["A"], phases["B"]
    kw = {"diffusion_terms": diffusion_terms}
    if "x_bar" in inspect.signature(cls).parameters:
        kw["x_bar"] = XA - 0.5  # x̄ ≈ (n̄_A − n̄_B)/(2n̄) (§3.2.2)
    return cls(size_ratio=A.diameter / B.diameter, mass_ratio=A.density * A.diameter**3 / (B.density * B.diameter**3),
               restitution=pairs["restitution"], friction=pairs["friction"],
               tangential_restitution=pairs["tangential_restitution"], **kw)


# --------------------------------------------------------------------------- discrete model
class _Invalid(Exception):
    """An iterate outside the theory's domain (ν ≥ ν_c): the residual is not finite there."""


class BinaryMixtureModel(Model):
    """Residual of the discrete balances of a binary mixture on ``n`` intervals.

    Shares the vertex-centred layout, the banded complex-step Jacobian, linearisation,
    packing and interpolation of :class:`granulex.model.Model`.
    """

    name = "binary_mixture_1d"
    method = "newton, banded LU, complex-step Jacobian (binary mixture)"

    def __init__(self, problem, n: int):
        mix = problem.transport
        if not isinstance(mix, BinaryMixture):
            raise SceneError("solver.model", self.name, "a scene with [species.A] and [species.B] tables "
                                                        "(or solver.model = 'fully_developed_1d')")
        if problem.has_gas:
            raise SceneError("gas", "[gas]", "no gas: the binary-mixture model is for dry flows")
        self.problem, self.mixture, self.theory = problem, mix, mix.theory
        self.exact = hasattr(self.theory, "segregation_gradient")
        self._set_grid(n)  # the channel or annulus metric of the single-species model
        # the effects whose terms the mixture takes from the effect classes (with the mixture's
        # side-wall contact and ρ); the collisional terms are the mixture theory's own
        self.effects = [e for e in problem.effects if e.name in SHARED_EFFECTS]
        self.extra_fields = {}
        self.field_names = FIELDS
        self.nf = len(FIELDS)
        self.band = 2 * self.nf - 1
        th = self.theory
        self.v = dict(th.v)  # particle volumes in r_AB³
        self.m = dict(th.m)  # masses in m̄
        XA = mix.number_fraction_A
        n_bar = problem.nu_bar / (self.v["A"] * XA + self.v["B"] * (1.0 - XA))
        self.n_bar = {"A": XA * n_bar, "B": (1.0 - XA) * n_bar, "total": n_bar}
        self.nu_bar_species = {i: self.v[i] * self.n_bar[i] for i in SPECIES}
        self.g = self.g_target = mix.gravity_over(problem)
        # continuation may soften the dissipation (Problem.e_eff → larger): scale γ with 1 − e_eff
        self.dissipation_factor = ((1.0 - problem.e_eff) / (1.0 - mix.e_eff_ref)) if mix.e_eff_ref < 1.0 else 1.0
        if not self.exact:
            self.e_bar = float(th.mean_restitution(problem.nu_bar))  # (3.59) averaged e at (ν̄, x̄)
        self.segregation_scale = 1.0  # < 1 only while the initial guess is built (see initial_guess)
        self.curvature_scale = 1.0  # likewise for the centripetal load u²/r

    @property
    def active_effects(self):
        return [e.name for e in self.problem.effects] + (["transverse_gravity"] if self.g else [])

    def fields(self, z) -> dict:
        s = self.state(z)
        return {"u": np.real(s.u), "w": np.real(s.w), "nu": np.real(s.nu), "nu_A": np.real(s.nu_A),
                "nu_B": np.real(s.nu_B)}

    @property
    def log_unknowns(self):
        mask = np.zeros((self.n + 1, self.nf), dtype=bool)
        mask[:, [L_, A_, B_]] = True
        return mask.ravel()

    # ------------------------------------------------------------------ state
    def state(self, z):
        pb, th, h = self.problem, self.theory, self.h
        u, lnT, aA, aB, IA, IB = self.unpack(z)
        T, w = np.exp(lnT), np.exp(0.5 * lnT)
        nuA, nuB = np.exp(aA), np.exp(aB)
        nu = nuA + nuB
        if not np.all(np.real(nu) < NU_C):
            raise _Invalid
        nA, nB = nuA / self.v["A"], nuB / self.v["B"]
        s = SimpleNamespace(u=u, T=T, w=w, nu_A=nuA, nu_B=nuB, nu=nu, n_A=nA, n_B=nB, I_A=IA, I_B=IB,
                            lnT=lnT, ln_nu_A=aA, ln_nu_B=aB, x=0.5 * (nA - nB) / (nA + nB))
        s.rho = np.pi / 6.0 * (nA * self.m["A"] + nB * self.m["B"])
        s.n_nu = np.pi / 6.0 * (nA + nB)
        if self.exact:
            s.P = th.pressure(nuA, nuB, T)
            s.P_species = th.partial_pressures(nuA, nuB, T)
            s.eta = th.viscosity(nuA, nuB, T)
            s.kappa = th.conductivity(nuA, nuB, T)
            s.gamma = th.dissipation(nuA, nuB, T) * self.dissipation_factor
        else:
            G = pb.radial_distribution.G(nu)
            s.P = th.pressure(nu, G) * T
            s.eta = th.viscosity(nu, G) * w
            s.kappa = th.conductivity(nu, G) * w
            s.gamma = th.dissipation(nu, G, self.e_bar) * w**3 * self.dissipation_factor
        # the metric of the single-species model: face shear rate r d(u/r)/dr (du/dy in a
        # channel), momentum flux r²η r d(u/r)/dr (torque, 3.32) and heat flux r κ dT/dr (3.33)
        r, rf = self.r, self.rf
        s.problem, s.r = pb, r
        s.shear_face = rf * np.diff(u / r) / h
        s.eta_face = 0.5 * (s.eta[..., 1:] + s.eta[..., :-1])
        s.mom_face = rf**2 * s.eta_face * s.shear_face
        s.heat_face = rf * 0.5 * (s.kappa[..., 1:] + s.kappa[..., :-1]) * np.diff(T) / h
        # side walls at rest (slip −u at every node), for granulex.effects.SideWalls
        s.side_wall_contact = lambda wall: self.wall_contact(s, wall, -u, slice(None))
        # bounding walls: v = wall speed − flow speed; (3.53)-(3.54) per species, or the equivalent wall
        s.slip, s.stress_ratio, s.Q_wall = [], [], []
        for k, node in ((0, 0), (1, -1)):
            v = pb.wall_speeds[k] - u[..., node]
            S, Q = self.wall_contact(s, pb.walls[k], v, node)
            s.slip.append(v)
            s.stress_ratio.append(S / s.P[..., node])
            s.Q_wall.append(Q)
        s.tau_wall = (-s.stress_ratio[0] * s.P[..., 0], s.stress_ratio[1] * s.P[..., -1])
        s.shear_production = nodal_shear_production(s.eta, s.eta_face, s.shear_face, s.tau_wall)
        return s

    def wall_contact(self, s, wall, v, node):
        """Shear traction S and fluctuation-energy flux Q of a :class:`MixtureWall` on the flow
        at ``node`` (an index, or slice(None) for a side wall along the whole profile), the wall
        moving at ``v`` relative to the flow. Exact theory, (3.53)-(3.54): S = Σ_i P_i (S/N)_i(v, w_i)
        and Q = Σ_i P_i w_i (Q/(N√T))_i(v, w_i), w_i = (T/m_i)^½, each species seeing its own wall
        (its diameter; its own impact properties if the scene gives them per species). Simplified
        theory (§3.2.2): the equivalent constituent's wall, S = P (S/N)(v, w), Q = P w (Q/(N√T))(v, w).
        For side walls N = P as in (3.27)-(3.28)."""
        P, T = s.P[..., node], s.T[..., node]
        if not self.exact:
            w = s.w[..., node]
            return P * wall.equivalent.stress_ratio(v, w), P * w * wall.equivalent.energy_flux(v, w)
        S, Q = 0.0, 0.0
        for i, wall_i, P_i in zip(SPECIES, wall.species, s.P_species):
            w_i = np.sqrt(T / self.m[i])
            S = S + P_i[..., node] * wall_i.stress_ratio(v, w_i)
            Q = Q + P_i[..., node] * w_i * wall_i.energy_flux(v, w_i)
        return S, Q

    def _composition_gradient(self, s):
        """d ln(n_A/n_B)/dy at the faces, = 4/(1 − 4x²) dx/dy: (3.51)-(3.52) (exact) or the
        re-derived (3.60) (simplified), with the body acceleration g of (3.37), −u²/r in the
        annulus (§3.2.3). Written for ln(n_A/n_B) rather than x = (n_A − n_B)/(2n), which
        loses its digits near ±½ (one species nearly absent, as at the outer wall of Fig. 3.12)."""
        h = self.h
        avg = lambda a: 0.5 * (a[..., 1:] + a[..., :-1])  # noqa: E731
        nuA, nuB, T = avg(s.nu_A), avg(s.nu_B), avg(s.T)
        g = avg(s.body_acceleration)
        if self.exact:
            grad = self.theory.log_ratio_gradient(nuA, nuB, T, np.diff(s.T) / h, g)
        else:
            grad = self.theory.log_ratio_gradient(nuA + nuB, 0.5 * np.diff(s.lnT) / h, g / T)
        return grad if self.segregation_scale == 1.0 else self.segregation_scale * grad

    def _effect_force(self, s):
        """What the shared effects contribute to the mixture's momentum balances: the streamwise
        force (side-wall shear Σ S/W, (3.25)/(3.32)) and the transverse pressure gradient
        dP/dx = −ρg (3.37), + ρu²/r (3.31) in the annulus. Sets ``s.dP_dx`` and
        ``s.body_acceleration`` = −(dP/dx)/ρ, the g of the segregation equations (3.51)-(3.52),
        (3.60)/(3.63): the centripetal acceleration u²/r replaces g (§3.2.3)."""
        force, _, dP = self.effect_momentum_terms(s, self.curvature_scale)
        if self.g:
            dP = dP - s.rho * self.g
        s.dP_dx = dP
        s.body_acceleration = -dP / s.rho
        return force

    def _energy_sources(self, s) -> dict:
        """Sources of (3.38): shear production and collisional dissipation, and the shared
        effects' terms (side-wall flux Σ Q/W and the production of the z-linear side-wall
        stress, (3.26)/(3.33) via :func:`granulex.effects.side_wall_production`)."""
        terms = {"shear_production": s.shear_production, "collisional_dissipation": -s.gamma}
        for eff in self.effects:
            terms.update(eff.energy(s))
        return terms

    # ------------------------------------------------------------------ residual
    def residual(self, z, parts: bool = False):
        try:
            s = self.state(z)
        except _Invalid:
            if parts:
                raise
            return np.full(z.shape, np.nan)
        pb, h, H, r = self.problem, self.h, self.problem.H, self.r
        force = self._effect_force(s)
        if pb.Fr:
            force = force + s.rho * pb.Fr
        # (3.36), (3.38) with the torque and energy metric of the annulus, and imposed planes,
        # as the single-species model
        R_u, R_T, energy_terms = self.balance_rows(s, force, lambda: self._energy_sources(s))
        # (3.37)/(3.31) on each interval, at its left node; the last node holds I_A(H) = ν̄_A
        lnP = np.log(s.P)
        load = s.dP_dx / s.P
        R_A = np.concatenate([np.diff(lnP) - 0.5 * h * (load[..., 1:] + load[..., :-1]),
                              (s.I_A[..., -1] - self.nu_bar_species["A"])[..., None]], axis=-1)
        # composition on each interval; the last node holds I_B(H) = ν̄_B
        log_ratio = s.ln_nu_A - s.ln_nu_B  # ln(n_A/n_B) + const
        R_B = np.concatenate([np.diff(log_ratio) - h * self._composition_gradient(s),
                              (s.I_B[..., -1] - self.nu_bar_species["B"])[..., None]], axis=-1)
        # (3.55) with the annulus weight r/R̄ of (3.34): I_i' = ν_i r/(R̄H)
        weight = r / pb.R_bar
        R_I = [np.concatenate([I[..., :1], np.diff(I) - 0.5 * h * (f[..., 1:] + f[..., :-1]) / H], axis=-1)
               for I, f in ((s.I_A, s.nu_A * weight), (s.I_B, s.nu_B * weight))]
        res = self.pack(R_u / (s.P * r**2), R_T / (s.P * s.w * r), R_A, R_B, *R_I)
        if not parts:
            return res
        budget = self.energy_budget(s, energy_terms)
        if pb.Fr:
            budget["body_force_work"] = 0.0  # the body force does no work on the fluctuations
        return res, s, budget

    # ------------------------------------------------------------------ outputs
    def summarise(self, z) -> dict:
        pb = self.problem
        R, s, budget = self.residual(z, parts=True)
        walls = []
        for i, name in enumerate(pb.wall_names):
            walls.append({"name": name, "type": pb.walls[i].name, "wall_speed_over_U": pb.wall_speeds[i],
                          "slip_over_U": -float(np.real(s.slip[i])), "stress_ratio": float(np.real(s.stress_ratio[i])),
                          "energy_flux": float(np.real(s.Q_wall[i] / (s.P[[0, -1][i]] * s.w[[0, -1][i]])))})
        nA, nB = np.real(s.n_A), np.real(s.n_B)
        n_total = nA + nB
        nbar = self.n_bar
        extra = {"nu_A": np.real(s.nu_A), "nu_B": np.real(s.nu_B),
                 "phi_A": nA / n_total / (nbar["A"] / nbar["total"]),
                 "phi_B": nB / n_total / (nbar["B"] / nbar["total"]),
                 "number_fraction_A": nA / n_total, "number_fraction_B": nB / n_total}
        nu = np.real(s.nu)
        warnings = self.theory.check_validity(nu=nu, e_eff=min(self.theory.e_eff.values()))
        cyl = pb.metric == "cylindrical"
        if cyl:  # per unit area of the mean cylinder, as the single-species model
            budget = {k: v / pb.R_bar for k, v in budget.items()}
        weight = self.volume * self.r / (pb.R_bar * pb.H)  # the mean of (3.34) (1/H ∫ dy in a channel)
        return {"residual": float(np.max(np.abs(R))), "x_over_H": self.x / pb.H,
                "r_over_sigma": self.r.copy() if cyl else None,
                "u": np.real(s.u), "w": np.real(s.w), "nu": nu, "P": np.real(s.P), "walls": walls,
                "budget": budget, "nu_bar": float(np.sum(weight * nu)), "extra": extra,
                "effects": {}, "warnings": warnings,
                "species_mean_number_density": {i: float(np.sum(weight * np.real(getattr(s, f"n_{i}"))))
                                                for i in SPECIES},
                "species_mean_number_density_target": {i: self.n_bar[i] for i in SPECIES}}

    HOMOTOPY_FIRST_STEP = 0.25
    HOMOTOPY_MIN_STEP = 1e-3
    PACKED = 0.95 * NU_C  # a layer this dense means the load is close to jamming it

    def initial_guess(self):
        """A uniform mixture, then Newton along a homotopy s: 0 → 1 that switches the
        composition gradient and the transverse load on together (s·dx/dy, s·g or s·u²/r), with step
        control (grow after success, halve after failure): strong segregation or stratification
        from a uniform guess can lead Newton into a wrong valley. Returns the state at s = 1,
        or the last converged one for the solver to continue from. If the homotopy stalls
        with a layer near ν_c, the load packs the mixture: no collisional steady state is
        reached, and that is the error (where it happens, and how dense the layer is)."""
        from .errors import ConvergenceError
        from .solver import newton  # local: the solver imports the model layer

        z = self._uniform_guess()
        s_done, step, history = None, self.HOMOTOPY_FIRST_STEP, []
        try:
            while s_done is None or s_done < 1.0:
                s = 0.0 if s_done is None else min(1.0, s_done + step)
                self.segregation_scale = self.curvature_scale = s
                self.g = s * self.g_target
                try:
                    z, hist = newton(self, z, 1e-8, 40)
                except ConvergenceError as err:
                    history += err.residual_history
                    step *= 0.5
                    if s_done is None or step < self.HOMOTOPY_MIN_STEP:
                        break
                    continue
                history += hist
                s_done, step = s, min(0.5, 1.5 * step)
        finally:
            self.segregation_scale, self.curvature_scale, self.g = 1.0, 1.0, self.g_target
        if s_done is not None and s_done < 1.0 and (self.g_target or self.problem.metric == "cylindrical"):
            nu = np.real(self.state(z).nu)
            if np.max(nu) > self.PACKED:
                where = self.locate(int(np.argmax(nu)))
                raise ConvergenceError(
                    "the transverse load packs the mixture", history,
                    f"at {self._load_reached(s_done)} a layer at {where} "
                    f"reaches ν = {np.max(nu):.4f}, near random close packing {NU_C}: under a stronger load the "
                    "layer jams and the collisional theory does not apply", last_iterate=z)
        return z

    def _load_reached(self, s: float) -> str:
        """How far the homotopy brought the transverse load: g r_AB/U², or its parameter s (u²/r)."""
        if self.g_target:
            return f"g r_AB/U² = {s * self.g_target:.4g} (of {self.g_target:.4g})"
        return f"s = {s:.3g} of the homotopy that switches segregation and the centripetal load u²/r on together"

    def _uniform_guess(self):
        xi, u, _, T0 = self.shear_guess()
        lnT = np.full_like(u, math.log(T0))
        out = [u, lnT]
        for i in SPECIES:
            out.append(np.full_like(u, math.log(self.nu_bar_species[i])))
        unit = self.volume_integral_of_unity()  # x/H in a channel
        for i in SPECIES:
            out.append(self.nu_bar_species[i] * unit)
        return self.pack(*out)

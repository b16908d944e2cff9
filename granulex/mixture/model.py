"""Fully developed 1-D flow of a binary mixture of spheres A and B (thesis §3.2).

Rectilinear cell, periodic in z or between flat side walls (depth-averaged as the single
species, (3.24)-(3.30)), bounding walls moving in x, optional gravity g towards −y; or the
axisymmetric Couette cell (geometry "annulus", §3.2.3, Fig. 3.12) with the metric of the
single-species model (torque r²η r d(u/r)/dr, heat flux r κ dT/dr, r-weighted constraints
(3.34)) and the centripetal acceleration u²/r in place of g in (3.37) and in the segregation
equation: dP/dr = +ρu²/r. The side-wall terms and u²/r are those of the effects
``side_walls`` and ``curvature`` (granulex.physics.dry_effects), evaluated on the mixture
state with the mixture's side-wall contact (:meth:`BinaryMixture1D.wall_contact`); the
collisional terms, the dissipation and a body force are the mixture theory's own (the
model's native effects). The balances (3.36)-(3.38) with the mixture closures of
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

Unknowns per node (interleaved, banded, on the layout of :class:`granulex.models.fv1d.FV1DModel`):
u, ℓ = ln T, ln ν_A, ln ν_B, I_A, I_B. n_A, n_B > 0 for every iterate by construction.
The simplified theory's ζ form (3.61)-(3.65) is not needed: constraining both I_A and I_B
is equivalent to constraining the mean ν and the mean ζ (ζ and ν are linear in n_A, n_B).

Boundary conditions: (3.53)-(3.54) for the exact theory, each species seeing the
single-species wall built with its own diameter (θ_i = arcsin((d + s)/(d + 2r_i))) and
fluctuation velocity w_i = (T/m_i)^½ (T an energy); S = Σ_i P_i (S/N)_i, Q = Σ_i Q_i,
Q_i = (Q/(N√T))_i P_i w_i. The simplified theory uses the single-species wall of the
reference constituent (diameter r_AB, mass m_AB/2) (§3.2.2).

The solve layer starts Newton from the solution of the single-species equivalent
(:meth:`BinaryMixture1D.direct_start`); where that fails, it follows the homotopy that switches
the composition gradient and the transverse load on together from a uniform mixture
(:meth:`BinaryMixture1D.continuation_parameters`).

Units: those of closures/mixture.py — lengths in r_AB (mean diameter), masses in
m̄ = m_AB/2, velocities in U, T/(m̄U²), stresses in ρ_ref U² with ρ_ref = m̄/(π r_AB³/6). For
identical species they are those of the single-species model.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core import registry
from ..core.errors import ConvergenceError
from ..models.base import ContinuationParameter, DirectStart
from ..models.fv1d import FV1DModel
from ..models.fv_ops import nodal_shear_production
from ..models.planes import wall_ratios
from ..physics.boundaries import ImposedPlane
from ..physics.state import FlowState1D
from .families import NU_MAX as NU_C
from .species import SPECIES

FIELDS = ("u", "lnT", "ln_nu_A", "ln_nu_B", "I_A", "I_B")


@dataclass(eq=False, slots=True, kw_only=True)
class MixtureState(FlowState1D):
    """The species' volume fractions ν_i, number densities n_i (in r_AB⁻³), integrals I_i,
    the unknowns ln T, ln ν_i, the segregation parameter x = (n_A − n_B)/(2n), the partial
    pressures (exact theory), the dissipation γ, and dP/dx and the body acceleration g of the
    segregation equations (set with the momentum terms)."""

    nu_A: Any = None
    nu_B: Any = None
    n_A: Any = None
    n_B: Any = None
    I_A: Any = None
    I_B: Any = None
    lnT: Any = None
    ln_nu_A: Any = None
    ln_nu_B: Any = None
    x: Any = None
    P_species: Any = None
    gamma: Any = None
    dP_dx: Any = None
    body_acceleration: Any = None


class _Invalid(Exception):
    """An iterate outside the theory's domain (ν ≥ ν_c): the residual is not finite there."""


class BinaryMixture1D(FV1DModel):
    """Fully developed 1-D flow of a binary mixture across a channel or the Couette cell, Eqs. (3.36)-(3.55).

    The residual of the discrete balances on ``n`` intervals, on the vertex-centred layout
    (banded complex-step Jacobian, linearisation, packing, interpolation, planes) of
    :class:`granulex.models.fv1d.FV1DModel`."""

    name = "binary_mixture_1d"
    method = "newton, banded LU, complex-step Jacobian (binary mixture)"
    base_fields = FIELDS
    log_fields = ("lnT", "ln_nu_A", "ln_nu_B")
    # the collisional terms, the dissipation and a body force are the mixture theory's own
    native_effects = ("collisional_transport", "inelastic_dissipation", "body_force")
    parts_required = ("mixture",)
    parts_supported = ()

    def __init__(self, problem, n: int):
        super().__init__(problem, n)
        mix = problem.part("mixture")
        self.mixture, self.theory = mix, mix.theory
        self.exact = hasattr(self.theory, "segregation_gradient")
        th = self.theory
        self.v = dict(th.v)  # particle volumes in r_AB³
        self.m = dict(th.m)  # masses in m̄
        XA = mix.number_fraction_A
        n_bar = problem.nu_bar / (self.v["A"] * XA + self.v["B"] * (1.0 - XA))
        self.n_bar = {"A": XA * n_bar, "B": (1.0 - XA) * n_bar, "total": n_bar}
        self.nu_bar_species = {i: self.v[i] * self.n_bar[i] for i in SPECIES}
        self.g = self.g_target = mix.gravity
        # continuation may soften the dissipation (Problem.e_eff → larger): scale γ with 1 − e_eff
        self.dissipation_factor = ((1.0 - problem.e_eff) / (1.0 - mix.e_eff_ref)) if mix.e_eff_ref < 1.0 else 1.0
        if not self.exact:
            self.e_bar = float(th.mean_restitution(problem.nu_bar))  # (3.59) averaged e at (ν̄, x̄)
        self.segregation_scale = 1.0  # < 1 only along the homotopy (continuation_parameters)
        self.curvature_scale = 1.0  # likewise for the centripetal load u²/r

    @property
    def active_effects(self):
        return super().active_effects + (["transverse_gravity"] if self.g else [])

    @property
    def nu_max(self) -> float:
        return NU_C

    def fields(self, z) -> dict:
        s = self.state(z)
        return {"u": np.real(s.u), "w": np.real(s.w), "nu": np.real(s.nu), "nu_A": np.real(s.nu_A),
                "nu_B": np.real(s.nu_B)}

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
        rho = np.pi / 6.0 * (nA * self.m["A"] + nB * self.m["B"])
        n_nu = np.pi / 6.0 * (nA + nB)
        P_species = None
        if self.exact:
            P = th.pressure(nuA, nuB, T)
            P_species = th.partial_pressures(nuA, nuB, T)
            eta = th.viscosity(nuA, nuB, T)
            kappa = th.conductivity(nuA, nuB, T)
            gamma = th.dissipation(nuA, nuB, T) * self.dissipation_factor
        else:
            G = pb.radial_distribution.G(nu)
            P = th.pressure(nu, G) * T
            eta = th.viscosity(nu, G) * w
            kappa = th.conductivity(nu, G) * w
            gamma = th.dissipation(nu, G, self.e_bar) * w**3 * self.dissipation_factor
        # the metric of the single-species model: face shear rate r d(u/r)/dr (du/dy in a
        # channel), momentum flux r²η r d(u/r)/dr (torque, 3.32) and heat flux r κ dT/dr (3.33)
        r, rf = self.r, self.rf
        s = MixtureState(problem=pb, model=self, u=u, T=T, w=w, P=P, nu=nu, rho=rho, n_nu=n_nu, eta=eta,
                         kappa=kappa, r=r, nu_A=nuA, nu_B=nuB, n_A=nA, n_B=nB, I_A=IA, I_B=IB, lnT=lnT,
                         ln_nu_A=aA, ln_nu_B=aB, x=0.5 * (nA - nB) / (nA + nB), P_species=P_species, gamma=gamma)
        s.shear_face = rf * np.diff(u / r) / h
        s.eta_face = 0.5 * (s.eta[..., 1:] + s.eta[..., :-1])
        s.mom_face = rf**2 * s.eta_face * s.shear_face
        s.heat_face = rf * 0.5 * (s.kappa[..., 1:] + s.kappa[..., :-1]) * np.diff(T) / h
        # bounding walls: v = wall speed − flow speed; (3.53)-(3.54) per species, or the reference wall
        slip, stress_ratio, Q_wall = [], [], []
        for k, node in ((0, 0), (1, -1)):
            v = pb.wall_speeds[k] - u[..., node]
            S, Q = self.wall_contact(s, pb.walls[k], v, node)
            slip.append(v)
            stress_ratio.append(S / s.P[..., node])
            Q_wall.append(Q)
        s.slip, s.stress_ratio, s.Q_wall = slip, stress_ratio, Q_wall
        s.tau_wall = (-s.stress_ratio[0] * s.P[..., 0], s.stress_ratio[1] * s.P[..., -1])
        s.shear_production = nodal_shear_production(s.eta, s.eta_face, s.shear_face, s.tau_wall)
        return s

    def wall_contact(self, s, wall, v, node):
        """Shear traction S and fluctuation-energy flux Q of a :class:`MixtureBoundary` on the
        flow at ``node`` (an index, or slice(None) for a side wall along the whole profile), the
        wall moving at ``v`` relative to the flow. Exact theory, (3.53)-(3.54):
        S = Σ_i P_i (S/N)_i(v, w_i) and Q = Σ_i P_i w_i (Q/(N√T))_i(v, w_i), w_i = (T/m_i)^½, each
        species seeing its own wall (its diameter; its own impact properties if the scene gives
        them per species). Simplified theory (§3.2.2): the reference constituent's wall,
        S = P (S/N)(v, w), Q = P w (Q/(N√T))(v, w). For side walls N = P as in (3.27)-(3.28). A
        plane of imposed state has no flux model: zero here, recovered from the half cells."""
        P, T = s.P[..., node], s.T[..., node]
        if not self.exact or isinstance(wall, ImposedPlane):
            w = s.w[..., node]
            S_N, Q_N = wall_ratios(wall if isinstance(wall, ImposedPlane) else wall.reference_wall, v, w)
            return P * S_N, P * w * Q_N
        S, Q = 0.0, 0.0
        for i, wall_i, P_i in zip(SPECIES, wall.species, s.P_species):
            w_i = np.sqrt(T / self.m[i])
            S = S + P_i[..., node] * wall_i.stress_ratio(v, w_i)
            Q = Q + P_i[..., node] * w_i * wall_i.energy_flux(v, w_i)
        return S, Q

    def side_wall_contact(self, s, wall):
        """A side wall at rest (slip −u at every node), for granulex.physics.dry_effects.SideWalls."""
        return self.wall_contact(s, wall, -s.u, slice(None))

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
        stress, (3.26)/(3.33) via :func:`granulex.physics.dry_effects.side_wall_production`)."""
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
        walls = self.wall_rows(s)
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

    EQUIVALENT_TRANSPORT = "jenkins_richman"  # the single-species closure of the direct start's problem
    EQUIVALENT_MODEL = "fully_developed_1d"
    COMPOSITION_ITERATIONS = 30  # Newton in the constant of the seed's composition (converges in a few)

    def direct_start(self) -> DirectStart:
        """The single-species equivalent of the scene (§3.2.2: one constituent of diameter
        r_AB and mass m_AB/2, the units of the mixture's unknowns): the reference
        constituent's walls, the Jenkins–Richman transport with the Carnahan–Starling g₀ of
        (3.40) for identical spheres, no composition and no transverse load. Its u, T and ν
        (by the compiled single-species kernel, in about a millisecond) start Newton on the
        mixture with the composition uniform (:meth:`initial_guess`); the homotopy of
        :meth:`continuation_parameters` is the fallback."""
        pb = self.problem
        transport = registry.resolve("granulex.closures", self.EQUIVALENT_TRANSPORT)()
        reference = lambda walls: tuple(getattr(w, "reference_wall", w) for w in walls)  # noqa: E731
        equivalent = pb.with_(walls=reference(pb.walls), side_walls=reference(pb.side_walls),
                              closures={**pb.closures, "transport": transport}, parts={})
        return DirectStart(equivalent, self.EQUIVALENT_MODEL,
                           "the single-species equivalent (reference constituent, Jenkins–Richman transport)")

    def initial_guess(self, seed=None):
        """A uniform mixture: u and T from the walls' shear, each species at its mean volume
        fraction; or, with ``seed`` = (model, z) of the single-species equivalent's solution
        (:meth:`direct_start`), its u, T and ν (below 0.95 ν_c), the composition from the
        segregation equation on that state, integrated across the flow with the species'
        means ν̄_i."""
        if seed is not None:
            return self._guess_from_equivalent(*seed)
        xi, u, _, T0 = self.shear_guess()
        lnT = np.full_like(u, math.log(T0))
        out = [u, lnT]
        for i in SPECIES:
            out.append(np.full_like(u, math.log(self.nu_bar_species[i])))
        unit = self.volume_integral_of_unity()  # x/H in a channel
        for i in SPECIES:
            out.append(self.nu_bar_species[i] * unit)
        return self.pack(*out)

    def _guess_from_equivalent(self, single, z):
        f = single.fields(z)
        u, w, nu = (np.interp(self.x, single.x, np.real(f[k])) for k in ("u", "w", "nu"))
        nu = np.minimum(nu, self.PACKED)  # the single species may pack where the mixture does not
        lnT, weight = 2.0 * np.log(w), self.r / (self.problem.R_bar * self.problem.H)

        def unknowns(log_ratio):  # ν_A/ν_B = exp(log_ratio) at the seed's ν, and I_i(x) (3.55)
            nu_A = nu / (1.0 + np.exp(-log_ratio))
            species = (nu_A, nu - nu_A)
            integrals = [self.cumulative_integral(g) for g in (nu_A * weight, (nu - nu_A) * weight)]
            return self.pack(u, lnT, *np.log(species), *integrals), integrals[0][-1]

        # the composition of the seed's u, T and ν by (3.51)-(3.52) (or 3.60), integrated across
        # the flow from a uniform one; its constant gives species A its mean ν̄_A (Newton in it)
        uniform = math.log(self.nu_bar_species["A"] / self.nu_bar_species["B"])
        s = self.state(unknowns(np.full_like(u, uniform))[0])
        self._effect_force(s)
        shape = np.concatenate([[0.0], np.cumsum(self.h * np.real(self._composition_gradient(s)))])
        c = uniform - shape.mean()
        for _ in range(self.COMPOSITION_ITERATIONS):
            z_guess, mean_A = unknowns(shape + c)
            nu_A = nu / (1.0 + np.exp(-(shape + c)))
            d_mean = np.sum(self.volume * weight * nu_A * (1.0 - nu_A / nu))  # ∂(mean ν_A)/∂c, trapezoid
            step = (mean_A - self.nu_bar_species["A"]) / d_mean
            c -= step
            if abs(step) < 1e-12:
                break
        return unknowns(shape + c)[0]

    def admissible(self, z) -> bool:
        """A prolonged guess must keep 0 < ν < ν_c (the cubic may overshoot near packing)."""
        fields = self.unpack(z)
        nu = np.exp(fields[FIELDS.index("ln_nu_A")]) + np.exp(fields[FIELDS.index("ln_nu_B")])
        return bool(np.all(np.isfinite(nu) & (nu < NU_C)))

    def continuation_parameters(self):
        """The homotopy s: 0 → 1 that switches the composition gradient and the transverse load
        on together (s·dx/dy, s·g or s·u²/r): strong segregation or stratification from a
        uniform guess can lead Newton into a wrong valley. If it stalls with a layer near ν_c,
        the load packs the mixture (:meth:`_packing_error`)."""
        return [ContinuationParameter("segregation_and_load", self.with_homotopy, self.HOMOTOPY_FIRST_STEP,
                                      self.HOMOTOPY_MIN_STEP, 1e-8, 40, self._packing_error)]

    def with_homotopy(self, s: float) -> "BinaryMixture1D":
        """The model with the composition gradient and the transverse load scaled by s."""
        model = copy.copy(self)
        model.segregation_scale = model.curvature_scale = s
        model.g = s * self.g_target
        return model

    def _packing_error(self, model, z, s_done: float, history) -> None:
        """Where the homotopy stalled with a layer near ν_c, no collisional steady state is
        reached under the load: the error says where it happens and how dense the layer is."""
        if not (self.g_target or self.problem.metric == "cylindrical"):
            return
        nu = np.real(model.state(z).nu)
        if np.max(nu) > self.PACKED:
            where = self.locate(int(np.argmax(nu)))
            raise ConvergenceError(
                "the transverse load packs the mixture", history,
                f"at {self._load_reached(s_done)} a layer at {where} "
                f"reaches ν = {np.max(nu):.4f}, near random close packing {NU_C}: under a stronger load the "
                "layer jams and the collisional theory does not apply", last_iterate=z)

    def _load_reached(self, s: float) -> str:
        """How far the homotopy brought the transverse load: g r_AB/U², or its parameter s (u²/r)."""
        if self.g_target:
            return f"g r_AB/U² = {s * self.g_target:.4g} (of {self.g_target:.4g})"
        return f"s = {s:.3g} of the homotopy that switches segregation and the centripetal load u²/r on together"

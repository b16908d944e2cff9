"""Fully developed 1-D flow of identical spheres: the discrete balances (3.25)-(3.30),
(3.32)-(3.35) on the vertex-centred layout of granulex.models.fv1d.

Unknowns at each node: u (mean velocity), ℓ = ln T, π = ln P, and the volume-fraction
integral I (3.29)/(3.34), then any fields the effects add (e.g. the gas velocity). ν follows
from P/T through the equation of state (3.6), inverted locally, so T > 0, P > 0 and
0 < ν < ν_max hold for every iterate by construction.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.errors import ClosureValidityWarning
from ..physics.state import FlowState1D
from .base import collect_extra_sources
from .compiled import compiled_kernel, volume_fraction
from .fv1d import FV1DModel
from .fv_ops import nodal_shear_production
from .planes import wall_ratios


@dataclass(eq=False, slots=True, kw_only=True)
class SingleSpeciesState(FlowState1D):
    """With the model's own unknowns ln P and the volume-fraction integral I."""

    lnP: Any = None
    I: Any = None


class SingleSpecies1D(FV1DModel):
    """Fully developed 1-D flow of identical spheres across a channel or an annulus, Eqs. (3.25)-(3.35).

    The residual of the discrete balances of one species for a problem on ``n`` intervals."""

    name = "fully_developed_1d"
    base_fields = ("u", "lnT", "lnP", "I")
    log_fields = ("lnT", "lnP")
    nonuniform_grids = True  # every face and interval below has its own width h_j

    def __init__(self, problem, n: int):
        super().__init__(problem, n)
        # the compiled residual and exact Jacobian (granulex.models.compiled), or why not
        self.kernel, self.kernel_fallback = compiled_kernel(self)

    @property
    def method(self) -> str:
        if self.kernel is not None:
            return "newton, banded LU, compiled kernels (generated C, exact Jacobian)"
        return f"newton, banded LU, complex-step Jacobian (Python residual: {self.kernel_fallback})"

    def budget_terms(self, z) -> dict:
        if self.kernel is None:
            return super().budget_terms(z)
        terms = self.kernel.budget(z)  # by wall and by effect (the Python path names each term)
        return dict(zip([f"wall_flux:{w}" for w in self.problem.wall_names] + [e.name for e in self.effects], terms))

    def jacobian(self, z):
        if self.kernel is not None:
            return self.kernel.jacobian(z)
        return super().jacobian(z)

    def state(self, z):
        pb = self.problem
        u, lnT, lnP, I, *extra = self.unpack(z)
        if self.kernel is not None and z.ndim == 1 and not np.iscomplexobj(z):
            T, w, P, nu = self.kernel.nodes(z)  # the same inversion, in C
        else:
            T = np.exp(lnT)
            w = np.exp(0.5 * lnT)
            P = np.exp(lnP)
            nu = volume_fraction(pb, P / T)
        G = pb.radial_distribution.G(nu)
        eta = pb.transport.viscosity(nu, G) * w
        kappa = pb.transport.conductivity(nu, G) * w
        # ρ/ρ_s and the number density in volume-fraction units are both ν for one species
        s = SingleSpeciesState(problem=pb, model=self, u=u, T=T, w=w, P=P, lnP=lnP, nu=nu, rho=nu, n_nu=nu, G=G,
                               eta=eta, kappa=kappa, r=self.r, I=I, fields=dict(zip(self.extra_fields, extra)))
        h, r, rf = self.h, self.r, self.rf
        # face shear rate r d(u/r)/dr (du/dy with planar metric) and momentum flux r² η γ̇
        s.shear_face = rf * np.diff(u / r) / h
        s.eta_face = 0.5 * (eta[..., 1:] + eta[..., :-1])
        s.mom_face = rf**2 * s.eta_face * s.shear_face
        s.heat_face = rf * 0.5 * (kappa[..., 1:] + kappa[..., :-1]) * np.diff(T) / h
        # bounding walls: v = wall speed − flow speed at the flow boundary
        wall0, wall1 = pb.walls
        v0 = pb.wall_speeds[0] - u[..., 0]
        v1 = pb.wall_speeds[1] - u[..., -1]
        w0, w1 = w[..., 0], w[..., -1]
        s.slip = (v0, v1)
        (S0, Q0), (S1, Q1) = wall_ratios(wall0, v0, w0), wall_ratios(wall1, v1, w1)
        s.stress_ratio, s.energy_flux = (S0, S1), (Q0, Q1)
        # shear stress at the walls, from the traction S = (S/N) N, N = P (3.22)
        s.tau_wall = (-s.stress_ratio[0] * P[..., 0], s.stress_ratio[1] * P[..., -1])
        s.Q_wall = (s.energy_flux[0] * P[..., 0] * w0, s.energy_flux[1] * P[..., -1] * w1)
        s.shear_production = nodal_shear_production(eta, s.eta_face, s.shear_face, s.tau_wall)
        return s

    def residual(self, z, parts: bool = False):
        if self.kernel is not None and not parts and z.ndim == 1 and not np.iscomplexobj(z):
            return self.kernel.residual(z)
        pb, h, r = self.problem, self.h, self.r
        s = self.state(z)
        extra_sources = collect_extra_sources(self, s)
        force, flux_extra, dP = self.effect_momentum_terms(s)
        dlnP = dP / s.P
        R_u, R_T, energy_terms = self.balance_rows(
            s, force, lambda: {k: v for eff in self.effects for k, v in eff.energy(s).items()}, flux_extra)

        # pressure: d ln P/dx (trapezoid) on intervals j..j+1 placed at node j; I rows at node j
        weight = s.nu * r / (pb.R_bar * pb.H)
        R_P = np.concatenate([np.diff(s.lnP) - 0.5 * h * (dlnP[..., 1:] + dlnP[..., :-1]),
                              (s.I[..., -1] - pb.nu_bar)[..., None]], axis=-1)
        R_I = np.concatenate([s.I[..., :1], np.diff(s.I) - 0.5 * h * (weight[..., 1:] + weight[..., :-1])], axis=-1)

        # equations of the extra fields, assembled by the effects that own them
        R_extra = [owner.equation(s, f, extra_sources[f]) for f, owner in self.extra_fields.items()]

        # scale: momentum by P r² and energy by P w r (the (3.26) normalisation; r: annulus metric)
        res = self.pack(R_u / (s.P * r**2), R_T / (s.P * s.w * r), R_P, R_I, *R_extra)
        if not parts:
            return res
        return res, s, self.energy_budget(s, energy_terms)

    # ------------------------------------------------------------------ outputs
    def fields(self, z) -> dict:
        """u/U, √T/U, ν and the fields effects add (e.g. u_g/U) at the nodes (for error estimates)."""
        if self.kernel is not None:
            _, w, _, nu = self.kernel.nodes(z)
            return {"u": z[0::self.nf].copy(), "w": w, "nu": nu}
        s = self.state(z)
        out = {"u": np.real(s.u), "w": np.real(s.w), "nu": np.real(s.nu)}
        out.update({f: np.real(s.fields[f]) for f in self.extra_fields})
        return out

    def profiles(self, z) -> dict:
        if self.kernel is None:  # an effect's report may need the sources the residual gathers
            return super().profiles(z)
        s = self.state(z)
        reports = {eff.name: eff.report(s) for eff in self.effects}
        return {"u": np.real(s.u), "w": np.real(s.w), "nu": np.real(s.nu), "P": np.real(s.P), "extra": {},
                "walls": self.wall_rows(s), "effects": {k: v for k, v in reports.items() if v}}

    def summarise(self, z) -> dict:
        """Profiles, wall quantities, budget and mean loading of a converged state."""
        pb = self.problem
        R, s, budget = self.residual(z, parts=True)
        if pb.metric == "cylindrical":  # per unit area of the mean cylinder
            budget = {k: v / pb.R_bar for k, v in budget.items()}
        nu = np.real(s.nu)
        weight = self.r / (pb.R_bar * pb.H)
        out = {"residual": float(np.max(np.abs(R))), "x_over_H": self.x / pb.H,
               "r_over_sigma": self.r.copy() if pb.metric == "cylindrical" else None,
               "u": np.real(s.u), "w": np.real(s.w), "nu": nu, "P": np.real(s.P), "walls": self.wall_rows(s),
               "budget": budget, "nu_bar": float(np.sum(self.volume * weight * nu)), "extra": {}}
        # what the effects add: their own profiles and wall quantities, and validity warnings
        reports, notes = {}, []
        for eff in self.effects:
            report = eff.report(s)
            if report:
                reports[eff.name] = report
            notes += eff.validity_warnings(s)
        notes = list(dict.fromkeys(notes))  # two effects may check one closure
        for note in notes:
            warnings.warn(note, ClosureValidityWarning, stacklevel=2)
        out.update(effects=reports, warnings=notes)
        return out

    # ------------------------------------------------------------------ guesses
    def initial_guess(self, seed=None):
        pb = self.problem
        xi, u, shear, T0 = self.shear_guess()
        proposals = [T for T in (e.initial_temperature(pb, shear) for e in self.effects) if T is not None]
        T0 = min([T0, *proposals])
        nu = pb.nu_bar
        P_over_T = pb.transport.pressure(nu, pb.radial_distribution.G(nu))
        if abs(pb.Fr) > 0:
            # a body force is held by the wall shear stresses, 2(S/N)P ≈ ν|Fr|H with S/N ≈ 0.3,
            # and makes the grains slide over the walls at a few √T
            T_force = nu * abs(pb.Fr) * pb.H / (0.6 * P_over_T)
            if T_force > T0:
                T0 = float(min(T_force, 0.25))
                u = u + np.sign(pb.Fr) * 2.0 * np.sqrt(T0) * (1.0 + 4.0 * xi * (1.0 - xi))
        P0 = P_over_T * T0
        lnT = np.full_like(u, np.log(T0))
        lnP = np.full_like(u, np.log(P0))
        if pb.metric == "cylindrical":
            # the centripetal pressure rise dP/dr = ρu²/r (3.31) can be many times P
            dP = nu * u**2 / self.r
            P = P0 + self.cumulative_integral(dP)
            lnP = np.log(P * P0 / np.mean(P))
        I = self.volume_integral_of_unity() * nu
        base = dict(u=u, lnT=lnT, lnP=lnP, I=I)
        return self.pack(u, lnT, lnP, I, *(owner.initial_field(self, f, base) for f, owner in self.extra_fields.items()))

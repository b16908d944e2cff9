"""The streamwise model of Chapter 5: cross-sectional averages that vary along a track.

Unknowns at each node x_j along the track: ℓ = ln T and π = ln P (ν follows from the
equation of state (3.6), inverted locally, as in the fully developed models); with a gas
(§5.4) also the gas pressure P_g at the node and the gas flow rate Q*_g = (1 − ν)ū_g of the
interval that starts there. Global unknowns: the flow rate Q* (when the mean volume
fraction ν̿ is given instead), the fully developed limit of each region (ln T_F, ln P_F) and
the shape u_sh, A of its parallel profile, and the counter-flow force of Eq. (5.28) when
asked for; and, for each region, its fully developed cross section: the depth-averaged flow
of Chapter 3 (3.24)-(3.35), solved by the model "fully_developed_1d" at the region's
volume fraction ν_F and force, whose profile u_FD(y) the parallel profile (5.9) follows. ū =
Q*/ν at every node: mass (5.14)/(5.24) holds exactly.

Balances (granulex.development.averaging, derived in granulex.symbolic.development):

* momentum (5.15)/(5.25): dΠ/dx = [(1 − δ/2)² S₀ + (1 + δ/2)² S₁]/H + F_side + f, with the
  walls' tractions S = (S/N)(v, √T) P at the slips of the parallel profile (Chapter 2), the
  sliding side walls' F_side = −(2/W)µ_sw P ⟨sgn u⟩ ((5.10), (5.23)), and the body force
  f = νFr, or −dP_g/dx with a gas ((σ/H)²R_τ in (5.29));
* energy (5.16)/(5.26): d/dx(κ dT/dx) − (3/2)Q* dT/dx − P dū/dx + normal-stress and shear
  production + wall fluxes [(1 − δ/2)Q₀ + (1 + δ/2)Q₁]/H + side-wall flux and production −
  γ (− γ_vis with a gas) = 0, or one of the two simpler theories of Fig. 5.2;
* gas (5.31)-(5.33): dP_g/dx = β(ū_s − ū_g)/(1 − ν), dQ*_g/dx = −c(P_g − P_ext), P_g given
  at the distributors.

The parallel profile of a region is that of its fully developed cross section (5.9):
u_sh = u_FD(H) − u_FD(0), and A of (5.13)/(5.23) at the section's mean temperature T̄_FD
and volume fraction. The fully developed limit of a region is the x-uniform solution of the
averaged balances with that profile (momentum and energy): the middle of a long enough
region reaches it exactly. It differs from the cross section's own means by the error of
the uniform-section assumption 1 of §5.1 (docs/development.md gives its size).

Discretisation: vertex-centred finite volumes. Each control volume is two half cells, each
in the region of its interval; the momentum flux Π and the sources of a half cell use its
region's profile, with the node's state and central derivatives at the node, so that ν,
dν/dx, T and dT/dx are continuous across a junction or a distributor, as (5.27) asks; inside
a region the half-cell fluxes telescope into the usual conservative scheme. The gas fields
are staggered (P_g at nodes, Q*_g on intervals). The Jacobian is sparse, by complex-step
differentiation with a distance-2 colouring of the nodes (≤ 5 colours × fields) and one
column per global unknown, factorised by SuperLU.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import splu

from ..core.errors import ClosureValidityWarning, SceneError
from ..core.numerics import COMPLEX_STEP, cabs
from ..models.base import ContinuationParameter, DiscreteModel
from ..models.single_1d import SingleSpecies1D
from ..physics.dry_effects import side_wall_production
from ..physics.eos import volume_fraction
from ..physics.state import State
from . import averaging as av
from .regions import fully_developed_nodes, fully_developed_regions

#: the slip, in √T, at which a side wall is taken in its all-sliding limit (5.10): beyond the
#: sticking and the small-slip branches of the flat wall's (2.88)-(2.89) for µ up to ~10
SLIDING_SLIP = 100.0
SECTION_INTERVALS = 32  # intervals across the fully developed cross section of each region
#: curvature δ = H/R above which a solution warns that the first-order theory of §5.2 is
#: stretched (the thesis's race track, δ = 1/5.4, already shows O(δ²) discrepancies)
DELTA_WARNING = 0.25


@dataclass(eq=False, slots=True, kw_only=True)
class StreamwiseState(State):
    """The state along the track: x (σ), ū, dν/dx, λ, the flow rate, the globals and the gas fields."""

    x: Any = None
    ub: Any = None
    nu_x: Any = None
    lam: Any = None
    Q: Any = None
    globals: Any = None
    P_g: Any = None
    Q_g: Any = None


class StreamwiseModel(DiscreteModel):
    """The streamwise balances of Chapter 5 on a track of ``n`` intervals (see the module docstring)."""

    name = "streamwise_1d"
    method = "newton, sparse LU with the globals bordered, complex-step Jacobian"
    discretisation = "streamwise"
    native_effects = ("collisional_transport", "inelastic_dissipation", "side_walls", "body_force", "curvature")
    warm_start = "fully_developed_1d"  # the fully developed cross section seeds the state
    parts_required = ("development",)
    parts_supported = ()

    def __init__(self, problem, n: int):
        self.check(problem)
        self.problem = problem
        self.part = problem.part("development")
        self.effects = self.evaluated_effects()
        self.gas = self.part.gas
        self.field_names = ("lnT", "lnP") + (("P_g", "Q_g") if self.gas is not None else ())
        self.nf = len(self.field_names)
        self._layout(n)
        self._globals()
        self._sections()
        self._colours = None
        self._start = None

    # ------------------------------------------------------------------ compatibility
    @classmethod
    def check(cls, problem) -> None:
        super().check(problem)
        part = problem.part("development")
        if part.gas is not None and problem.metric != "cylindrical":
            raise SceneError("development.gas", "[development.gas]", "an axisymmetric cell with distributors")

    @classmethod
    def default_grid(cls, points: int, problem) -> tuple:
        return (points,)

    def warm_start_grid(self) -> tuple:
        return (SECTION_INTERVALS,)  # its solution is the first guess of every cross section

    @staticmethod
    def common_nodes(field_fine):
        return field_fine[::2]

    def locate(self, index: int) -> str:
        j = int(index) % self.N
        return f"x/L = {self.x[j] / self.part.track_length:.3f} ({self.region_names[self.node_region[j]]})"

    # ------------------------------------------------------------------ layout
    def _layout(self, n: int):
        """Nodes along the track: every junction and distributor is a node; the intervals of
        each segment are uniform, their numbers allotted in proportion to the segment
        lengths so that a grid of 2n intervals holds the nodes of the grid of n."""
        part = self.part
        lengths = np.array([seg.length for seg in part.segments])
        counts = allot(lengths, n)
        self.n, self.grid = n, (n,)
        h = np.concatenate([np.full(c, L / c) for c, L in zip(counts, lengths)])
        self.interval_region = np.concatenate([np.full(c, seg.region) for c, seg in zip(counts, part.segments)])
        self.interval_delta = np.concatenate([np.full(c, 0.0 if seg.mean_radius is None else
                                                      self.problem.H / seg.mean_radius)
                                              for c, seg in zip(counts, part.segments)])
        x = np.concatenate([[0.0], np.cumsum(h)])
        self.periodic = part.periodic
        n_int = len(h)
        if self.periodic:
            self.N = n_int
            self.x = x[:-1]
            self.i0, self.i1 = np.arange(n_int), (np.arange(n_int) + 1) % n_int
        else:
            self.N = n_int + 1
            self.x = x
            self.i0, self.i1 = np.arange(n_int), np.arange(1, n_int + 1)
        self.h = h
        self.length = float(np.sum(h))
        self.volume = np.zeros(self.N)
        np.add.at(self.volume, self.i0, 0.5 * h)
        np.add.at(self.volume, self.i1, 0.5 * h)
        # neighbours and spacings for the node derivatives (one-sided at open ends)
        self.hL, self.hR = np.zeros(self.N), np.zeros(self.N)
        self.hR[self.i0], self.hL[self.i1] = h, h
        self.left, self.right = np.arange(self.N), np.arange(self.N)
        self.right[self.i0], self.left[self.i1] = self.i1, self.i0
        self.open_ends = () if self.periodic else (0, self.N - 1)
        # the region of each node (for outputs): that of the interval that starts there
        self.node_region = np.empty(self.N, dtype=int)
        self.node_region[self.i1] = self.interval_region
        self.node_region[self.i0] = self.interval_region
        self.region_names = [r.name for r in part.regions]
        self.region_length = np.bincount(self.interval_region, weights=h, minlength=len(part.regions))
        self.distributor_nodes = np.array([int(np.argmin(np.abs(self.x - xd))) for _, xd, _ in part.distributors],
                                          dtype=int)

    def _globals(self):
        """Indices of the global unknowns: Q* (given ν̿), four per region (ln T_F, ln P_F, u_sh,
        A) and the force of Eq. (5.28)."""
        part = self.part
        g = 0
        self.iQ = None
        if part.flow_rate is None:
            self.iQ, g = 0, 1
        self.iregion = g + 4 * np.arange(len(part.regions))
        g += 4 * len(part.regions)
        self.ibalance = None
        if any(r.forcing == ("balance",) for r in part.regions):
            self.ibalance, g = g, g + 1
        self.n_globals = g
        self.n_own = self.N * self.nf + g

    def _sections(self):
        """The fully developed cross section of each region ("fully_developed_1d" on
        SECTION_INTERVALS intervals) and where its unknowns sit in z, after the model's own."""
        pb = self.problem
        self.section_models = [SingleSpecies1D(self.section_problem(k, pb.nu_bar, 0.0), SECTION_INTERVALS)
                               for k in range(len(self.part.regions))]
        sizes = [m.nf * (m.n + 1) for m in self.section_models]
        self.section_slices = [slice(self.n_own + a, self.n_own + a + s)
                               for a, s in zip(np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(int), sizes)]
        self.n_unknowns = self.n_own + sum(sizes)
        weight = np.full(SECTION_INTERVALS + 1, 1.0 / SECTION_INTERVALS)
        weight[[0, -1]] *= 0.5
        self.section_weight = weight  # the trapezoid mean over the height

    def section_problem(self, k, nu_bar, Fr):
        """The fully developed cross section of region k: the base flow with the region's metric
        (a bend: the annulus of its mean radius; a straight: the channel), mean volume fraction
        and body force (Fr = fσ/U²)."""
        pb, region = self.problem, self.part.regions[k]
        if region.mean_radius is None:
            return pb.with_(metric="planar", r0=1.0, nu_bar=nu_bar, Fr=Fr)
        return pb.with_(metric="cylindrical", r0=region.mean_radius - 0.5 * pb.H, nu_bar=nu_bar, Fr=Fr)

    # ------------------------------------------------------------------ unknowns
    @property
    def log_unknowns(self):
        mask = np.zeros(self.n_unknowns, dtype=bool)
        mask[0:self.N * self.nf:self.nf] = True
        mask[1:self.N * self.nf:self.nf] = True
        for k in self.iregion:
            mask[self.N * self.nf + k:self.N * self.nf + k + 2] = True
        for m, sl in zip(self.section_models, self.section_slices):
            mask[sl] = m.log_unknowns
        return mask

    def split(self, z):
        """The node fields (…, N, nf) and the globals of the model's own unknowns."""
        nodes = z[..., :self.N * self.nf].reshape(z.shape[:-1] + (self.N, self.nf))
        return nodes, z[..., self.N * self.nf:self.n_own]

    def sections(self, z):
        """The unknowns of each region's cross section (of the first state of a batch: the
        model's own Jacobian columns do not move them)."""
        z0 = z if z.ndim == 1 else z[0]
        return [z0[sl] for sl in self.section_slices]

    @staticmethod
    def pack(nodes, glob):
        return np.concatenate([nodes.reshape(nodes.shape[:-2] + (-1,)), glob], axis=-1)

    # ------------------------------------------------------------------ physics
    def _closures(self, lnT, lnP):
        """T, √T, P, ν, G and the transport coefficients at a state."""
        pb = self.problem
        T, w, P = np.exp(lnT), np.exp(0.5 * lnT), np.exp(lnP)
        nu = volume_fraction(pb, P / T)
        G = pb.radial_distribution.G(nu)
        tr = pb.transport
        return dict(T=T, w=w, P=P, nu=nu, G=G, eta=tr.viscosity(nu, G) * w, kappa=tr.conductivity(nu, G) * w,
                    lam=tr.bulk_viscosity(nu, G) * w, gamma=tr.dissipation(nu, G, pb.e_eff) * w**3)

    def _viscous_dissipation(self, c):
        """γ_vis = 54 µ_g T ν R_diss, in ρ_s U³/σ (§4.1), with Re_T = (ρ_g/ρ_s)√T/(µ_g/(ρ_s σ U))."""
        g = self.gas.groups
        mu = g.mu_g(self.problem.H)
        Re_T = g.rho_g * c["w"] / mu
        return 54.0 * mu * c["T"] * c["nu"] * g.viscous_dissipation.R_diss(c["nu"], c["G"], g.eps_m, Re_T)

    def _section(self, c, ub, u_sh, A, delta):
        """What the walls do to a cross section in the state ``c`` with mean velocity ``ub`` and
        the parallel profile (u_sh, A) of a region of curvature δ: the slips, tractions S and
        energy fluxes Q of the two bounding walls (Chapter 2, N = P as in (3.22)); and, from
        the flat side walls in their all-sliding limit (5.10) (Jenkins; Jenkins & Louge: the
        grains slide over them), their force per volume F_side = Σ S_sw P ⟨sgn u⟩/W with the
        sign of the local mean velocity averaged over the height as (5.23) does,
        ⟨sgn u⟩ = (u₀ + u₁)/(|u₀| + |u₁|), their energy flux Σ Q_sw P √T/W and the production
        ⟨τ_xz²⟩/η of their shear stress (linear in z, (3.26))."""
        pb = self.problem
        w, P = c["w"], c["P"]
        f0, f1 = av.wall_velocities(u_sh, A, delta)
        u0, u1 = ub + f0, ub + f1
        v = (pb.wall_speeds[0] - u0, pb.wall_speeds[1] - u1)
        S = tuple(wall.stress_ratio(vk, w) * P for wall, vk in zip(pb.walls, v))
        Qw = tuple(wall.energy_flux(vk, w) * P * w for wall, vk in zip(pb.walls, v))
        out = {"slip": v, "S": S, "Q": Qw, "F_side": 0.0 * P, "q_side": 0.0 * P, "side_production": 0.0 * P}
        if pb.W is not None:
            out["F_side"], out["q_side"], out["side_production"] = self._side_walls(w, P, c["eta"], u0, u1)
        return out

    def _side_walls(self, w, P, eta, u0, u1):
        """The sliding side walls (5.10), (5.23): force per volume, energy flux per volume and
        the production of their shear stress, for a profile with wall velocities u₀, u₁."""
        pb = self.problem
        sliding = SLIDING_SLIP * w
        tractions = [wall.stress_ratio(-sliding, w) * P for wall in pb.side_walls]  # on a forward flow
        sign = (u0 + u1) / (cabs(u0) + cabs(u1))
        return (sum(tractions) * sign / pb.W, sum(wall.energy_flux(sliding, w) for wall in pb.side_walls) * P * w / pb.W,
                side_wall_production(*tractions, eta))

    def _coupling(self, k, z_sec, nu_F, Fr):
        """(u_FD(H) − u_FD(0), A of (5.13)/(5.23)) of region k's cross section ``z_sec`` (a batch
        axis allowed): A = −H²(F_side + ν Fr)/η at the section's volume fraction ν_F and mean
        temperature T̄_FD, with the side-wall stress's sign averaged between the walls."""
        pb, m = self.problem, self.section_models[k]
        u, lnT, *_ = m.unpack(z_sec)
        T_bar = np.sum(self.section_weight * np.exp(lnT), axis=-1)
        u0, u1 = u[..., 0], u[..., -1]
        G = pb.radial_distribution.G(nu_F)
        w = np.sqrt(T_bar)
        P, eta = pb.transport.pressure(nu_F, G) * T_bar, pb.transport.viscosity(nu_F, G) * w
        F_side = self._side_walls(w, P, eta, u0, u1)[0] if pb.W is not None else 0.0
        return u1 - u0, -pb.H**2 * (F_side + nu_F * Fr) / eta

    def _section_froude(self, k, forcing, nu_F):
        """The body force of region k's cross section, Fr = fσ/U² (a gas region's mean pressure
        force per unit volume, carried by the solid fraction ν_F)."""
        kind, value = forcing[k]
        return value if kind == "froude" else value / nu_F

    def _wall_force(self, sec, delta):
        """[(1 − δ/2)² S₀ + (1 + δ/2)² S₁]/H: the tractions in the torque balance (5.25)."""
        (a0, a1), _ = av.wall_weights(delta)
        return (a0 * sec["S"][0] + a1 * sec["S"][1]) / self.problem.H

    def _energy_terms(self, c, sec, ub, Q, nu_x, u_sh, A, delta, gamma_vis):
        """The sources of fluctuation energy per volume (signed), by name, for the energy
        option: "full" (5.16)/(5.26); "no_normal_stress_work" drops the working of the normal
        stress (P + τ_xx); "local_balance" keeps only production and dissipation (Fig. 5.2)."""
        pb, option = self.problem, self.part.energy
        terms = {"shear_production": av.shear_production(ub, c["eta"], pb.H, u_sh, A, delta),
                 "side_wall_shear_production": sec["side_production"],
                 "collisional_dissipation": -c["gamma"]}
        if gamma_vis is not None:
            terms["viscous_dissipation"] = -gamma_vis
        if option == "local_balance":
            return terms
        if option == "full":
            terms["normal_stress_working"] = (av.pressure_working(c["P"], Q, c["nu"], nu_x)
                                              + av.normal_production(Q, c["nu"], c["lam"], c["eta"], nu_x, u_sh, A,
                                                                     delta))
        _, (b0, b1) = av.wall_weights(delta)
        for name, b, q in zip(pb.wall_names, (b0, b1), sec["Q"]):
            terms[f"wall_flux:{name}"] = b * q / pb.H
        terms["side_wall_flux"] = sec["q_side"]
        return terms

    # ------------------------------------------------------------------ the residual
    def _region_constants(self, glob):
        """Per region: the fully developed state's closures, u_sh and A (arrays over regions)."""
        k = self.iregion
        lnT_F, lnP_F, u_sh, A = (glob[..., k + i] for i in range(4))
        return self._closures(lnT_F, lnP_F), u_sh, A

    def _forcing(self, glob, s):
        """Each region's force: ("froude", Fr) per unit ν (the balanced one a global unknown),
        or ("section", (P_a − P_b)/ℓ), the mean gas pressure gradient of a gas region."""
        out = []
        for k, region in enumerate(self.part.regions):
            kind = region.forcing[0]
            if kind == "froude_number":
                out.append(("froude", s * region.forcing[1]))
            elif kind == "balance":
                out.append(("froude", glob[..., self.ibalance]))
            else:
                a, b = region.forcing[1:]
                Pa, Pb = (s * self.part.distributors[i][2] for i in (a, b))
                out.append(("section", (Pa - Pb) / self.region_length[k] + 0.0 * glob[..., 0]))
        return out

    def _evaluate(self, z, keep: bool = False):
        """Node rows (…, N, nf), the per-node contributions to the global rows (…, G, N) and
        their node-independent parts (…, G); with ``keep``, also what the outputs need."""
        part = self.part
        s = part.homotopy
        nodes, glob = self.split(z)
        c = self._closures(nodes[..., 0], nodes[..., 1])
        nu, T, P = c["nu"], c["T"], c["P"]
        Q = glob[..., self.iQ] if self.iQ is not None else part.flow_rate + 0.0 * glob[..., 0]
        Qn = Q[..., None]
        ub = Qn / nu
        nu_x = self._node_derivative(nu)
        F, u_sh_r, A_r = self._region_constants(glob)
        forcing = self._forcing(glob, s)
        gamma_vis = self._viscous_dissipation(c) if self.gas is not None else None
        i0, i1, h = self.i0, self.i1, self.h
        reg, delta = self.interval_region, self.interval_delta
        u_sh, A = u_sh_r[..., reg], A_r[..., reg]
        # the body force per volume on each interval's two half cells
        force0, force1 = 0.0 * u_sh, 0.0 * u_sh
        if self.gas is not None:
            P_g = nodes[..., 2]
            force0 = force1 = -(P_g[..., i1] - P_g[..., i0]) / h  # −dP_g/dx, (σ/H)² R_τ of (5.29)
        for k, (kind, value) in enumerate(forcing):
            if kind == "froude":
                on = reg == k
                value = np.asarray(value)[..., None]
                force0 = np.where(on, nu[..., i0] * value, force0)
                force1 = np.where(on, nu[..., i1] * value, force1)
        halves = []
        for idx, force in ((i0, force0), (i1, force1)):
            ci = {key: val[..., idx] for key, val in c.items()}
            ubi, nxi = ub[..., idx], nu_x[..., idx]
            sec = self._section(ci, ubi, u_sh, A, delta)
            flux = av.momentum_flux(Qn, ci["nu"], ci["P"], ci["lam"], ci["eta"], nxi, u_sh, A, delta)
            source = self._wall_force(sec, delta) + sec["F_side"] + force
            gv = gamma_vis[..., idx] if gamma_vis is not None else None
            terms = self._energy_terms(ci, sec, ubi, Qn, nxi, u_sh, A, delta, gv)
            halves.append((flux, source, terms, sec))

        def face(f):
            return 0.5 * (f[..., i0] + f[..., i1])

        face_flux = av.momentum_flux(Qn, face(nu), face(P), face(c["lam"]), face(c["eta"]),
                                     (nu[..., i1] - nu[..., i0]) / h, u_sh, A, delta)
        conduction = face(c["kappa"]) * (T[..., i1] - T[..., i0]) / h
        convection = -1.5 * Qn * face(T)
        R_mom = scatter(scatter(0.0 * nu, i0, face_flux - halves[0][0] - 0.5 * h * halves[0][1]),
                        i1, halves[1][0] - face_flux - 0.5 * h * halves[1][1])
        local = part.energy == "local_balance"
        R_E = 0.0 * nu
        if not local:
            R_E = scatter(scatter(R_E, i0, conduction + convection), i1, -(conduction + convection))
        for (_, _, terms, _), idx in zip(halves, (i0, i1)):
            R_E = scatter(R_E, idx, 0.5 * h * sum(terms.values()))
        R_E, R_mom = R_E / (P * c["w"]), R_mom / P  # the (3.26) normalisation
        for j, end in zip(self.open_ends, (part.entrance, part.exit)):  # ν and T given at open ends
            lnT_e, lnP_e = self._end_state(end, j)
            R_mom[..., j] = (nodes[..., j, 1] - nodes[..., j, 0]) - (lnP_e - lnT_e)  # ν, through P/T
            if not local:  # T is algebraic in the local-balance theory
                R_E[..., j] = nodes[..., j, 0] - lnT_e
        rows = [R_E, R_mom]  # in the order of the unknowns they balance (ℓ, π)
        if self.gas is not None:
            rows += self._gas_rows(nodes, c, Qn, s)
        node_rows = np.stack(rows, axis=-1)
        contrib, direct = self._global_rows(glob, c, F, Q, u_sh_r, A_r, forcing, self.sections(z))
        if not keep:
            return node_rows, contrib, direct
        return node_rows, contrib, direct, dict(c=c, Q=Q, ub=ub, nu_x=nu_x, halves=halves, conduction=conduction,
                                                convection=convection, glob=glob, nodes=nodes)

    def _end_state(self, end, j):
        """ln T, ln P at an open end: the given state, or on the homotopy's way to it."""
        pb, part = self.problem, self.part
        nu_e, T_e = end
        s = part.homotopy
        if s < 1.0 and part.homotopy_start is not None:
            nu0, T0 = part.homotopy_start[0 if j == 0 else 1]
            nu_e, T_e = nu0 + s * (nu_e - nu0), float(np.exp(np.log(T0) + s * (np.log(T_e) - np.log(T0))))
        P_e = pb.transport.pressure(nu_e, pb.radial_distribution.G(nu_e)) * T_e
        return np.log(T_e), np.log(P_e)

    def _node_derivative(self, f):
        """df/dx at the nodes: the three-point formula of a non-uniform grid, exact for
        quadratics; one-sided at open ends."""
        hL, hR = self.hL, self.hR
        fl, fr = f[..., self.left], f[..., self.right]
        out = np.empty_like(f)
        inner = (hL > 0) & (hR > 0)
        out[..., inner] = ((hL**2 * (fr - f) + hR**2 * (f - fl)) / np.where(inner, hL * hR * (hL + hR), 1.0))[..., inner]
        for j in self.open_ends:
            k = self.right[j] if j == 0 else self.left[j]
            out[..., j] = (f[..., k] - f[..., j]) / (self.x[k] - self.x[j])
        return out

    def _gas_rows(self, nodes, c, Qn, s):
        """Gas mass with leaks (5.31)-(5.32) on each node's control volume, or the given
        pressure at a distributor; Darcy (5.33) on each interval. Scaled by the span of the
        distributors' pressures."""
        g = self.gas
        P_g, Q_g = nodes[..., 2], nodes[..., 3]
        i0, i1, h = self.i0, self.i1, self.h
        nu_f = 0.5 * (c["nu"][..., i0] + c["nu"][..., i1])
        drag = self._drag(nu_f)
        scale = self.pressure_scale
        darcy = ((P_g[..., i1] - P_g[..., i0]) - h * drag * (Qn / nu_f - Q_g / (1.0 - nu_f))) / scale
        mass = Q_g - Q_g[..., self.left] + self.volume * g.leak_conductance * (P_g - s * g.void_pressure)
        for j, (_, _, p) in zip(self.distributor_nodes, self.part.distributors):
            mass[..., j] = (P_g[..., j] - s * p) / scale
        return [mass, darcy]

    def _drag(self, nu):
        """σβ/(ρ_s U (1 − ν)) of the Darcy balance (5.33), with β = 18 µ_g ν (1 − ν)² R_drag/σ²."""
        groups = self.gas.groups
        return 18.0 * groups.mu_g(self.problem.H) * nu * (1.0 - nu) * groups.drag.R_drag(nu)

    @property
    def pressure_scale(self) -> float:
        return max((abs(p) for _, _, p in self.part.distributors), default=1.0) or 1.0

    def _global_rows(self, glob, c, F, Q, u_sh, A, forcing, sections):
        """The global rows: the mean volume fraction (with Q* unknown); for each region, the
        momentum and energy balances of its fully developed limit and the shape of its profile
        from its cross section; Eq. (5.28). As per-node contributions and direct parts."""
        pb, part = self.problem, self.part
        N, G = self.N, self.n_globals
        shape = glob.shape[:-1]
        contrib = np.zeros(shape + (G, N), dtype=np.result_type(glob, c["nu"]))
        direct = np.zeros(shape + (G,), dtype=contrib.dtype)
        if self.iQ is not None:
            contrib[..., self.iQ, :] = self.volume * c["nu"] / self.length
            direct[..., self.iQ] = -pb.nu_bar
        ub_F = Q[..., None] / F["nu"]
        delta = np.array([0.0 if r.mean_radius is None else pb.H / r.mean_radius for r in part.regions])
        f_F = np.stack([F["nu"][..., k] * value if kind == "froude" else value + 0.0 * F["nu"][..., k]
                        for k, (kind, value) in enumerate(forcing)], axis=-1)
        sec = self._section(F, ub_F, u_sh, A, delta)
        momentum = self._wall_force(sec, delta) + sec["F_side"] + f_F
        # the energy sources at the uniform state (no gradients: no working of the normal stress)
        gamma_vis = self._viscous_dissipation(F) if self.gas is not None else None
        energy = sum(self._energy_terms(F, sec, ub_F, Q[..., None], 0.0 * ub_F, u_sh, A, delta, gamma_vis).values())
        k = self.iregion
        direct[..., k] = momentum * pb.H / F["P"]
        direct[..., k + 1] = energy * pb.H / (F["P"] * F["w"])
        for r, z_sec in enumerate(sections):  # (5.9): the profile of the fully developed cross section
            nu_r = F["nu"][..., r]
            shear, A_FD = self._coupling(r, z_sec, nu_r, self._section_froude(r, forcing, nu_r))
            direct[..., k[r] + 2] = u_sh[..., r] - shear
            direct[..., k[r] + 3] = A[..., r] - A_FD
        if self.ibalance is not None:
            # (5.28): Σ_regions Fr_region ∫_region ν dx = 0, over the half cells
            per_region = np.stack([np.asarray(value) + 0.0 * Q if kind == "froude" else 0.0 * Q
                                   for kind, value in forcing], axis=-1)
            per_interval = per_region[..., self.interval_region]
            weight = scatter(scatter(0.0 * per_interval[..., :1] * np.zeros(N), self.i0, 0.5 * self.h * per_interval),
                             self.i1, 0.5 * self.h * per_interval)
            scale = self.length * max(abs(r.forcing[1]) for r in part.regions if r.forcing[0] == "froude_number")
            contrib[..., self.ibalance, :] = weight * c["nu"] / scale
        return contrib, direct

    def _section_inputs(self, glob):
        """(ν_F, Fr) of each region's cross section, from the globals."""
        F = self._region_constants(glob)[0]
        forcing = self._forcing(glob, self.part.homotopy)
        return [(F["nu"][..., k], self._section_froude(k, forcing, F["nu"][..., k])) for k in range(len(forcing))]

    def section_model(self, k, nu_F, Fr):
        return SingleSpecies1D(self.section_problem(k, nu_F, Fr), SECTION_INTERVALS)

    def residual(self, z, parts: bool = False):
        out = self._evaluate(z, keep=parts)
        node_rows, contrib, direct = out[:3]
        glob = self.split(z)[1]
        sections = [self.section_model(k, nu, Fr).residual(z_sec)
                    for k, ((nu, Fr), z_sec) in enumerate(zip(self._section_inputs(glob), self.sections(z)))]
        res = np.concatenate([self.pack(node_rows, direct + contrib.sum(axis=-1)), *sections], axis=-1)
        if not parts:
            return res
        return res, self.state(z, out[3]), self.energy_budget(out[3])

    # ------------------------------------------------------------------ budget and state
    def energy_terms(self, kept) -> dict:
        """The energy terms per unit volume at every node (its two half cells averaged), with
        conduction and convection from the face fluxes: at a balance node they sum to the
        node's residual (times P√T), so the budget closes."""
        i0, i1, h = self.i0, self.i1, self.h
        out = {}
        for (_, _, terms, _), idx in zip(kept["halves"], (i0, i1)):
            for key, val in terms.items():
                out[key] = scatter(out.get(key, 0.0 * self.volume), idx, 0.5 * h * val)
        if self.part.energy != "local_balance":
            for key in ("conduction", "convection"):
                flux = kept[key] + 0.0 * h
                out[key] = scatter(scatter(0.0 * self.volume, i0, flux), i1, -flux)
        return {k: v / self.volume for k, v in out.items()}

    def balance_nodes(self):
        """The nodes whose energy row is a balance (not a given T at an open end)."""
        mask = np.ones(self.N, dtype=bool)
        if self.part.energy != "local_balance":
            mask[list(self.open_ends)] = False
        return mask

    def energy_budget(self, kept) -> dict:
        """The terms integrated over the balance control volumes, per unit cross-section area
        (ρ_s U³/σ² times σ of track): conduction and convection are the net fluxes into them
        through their ends (zero around a closed track)."""
        terms = self.energy_terms(kept)
        mask = self.balance_nodes()
        return {k: float(np.sum((self.volume * np.real(v))[mask])) for k, v in terms.items()}

    def state(self, z, kept=None):
        if kept is None:
            kept = self._evaluate(z, keep=True)[3]
        c = kept["c"]
        st = StreamwiseState(problem=self.problem, model=self, u=kept["ub"], T=c["T"], w=c["w"], P=c["P"], nu=c["nu"],
                             rho=c["nu"], n_nu=c["nu"], eta=c["eta"], kappa=c["kappa"], G=c["G"], x=self.x,
                             ub=kept["ub"], nu_x=kept["nu_x"], lam=c["lam"], Q=kept["Q"], globals=kept["glob"])
        if self.gas is not None:
            st.P_g, st.Q_g = kept["nodes"][..., 2], kept["nodes"][..., 3]
        return st

    # ------------------------------------------------------------------ Jacobian
    def _colouring(self):
        """A distance-2 colouring of the nodes (the rows of node j touch nodes j − 1, j, j + 1):
        j mod 3, the last nodes of a closed track recoloured greedily; and for each node and
        colour, the node of that colour among j − 1, j, j + 1 (−1: none)."""
        if self._colours is None:
            N = self.N
            colours = np.arange(N) % 3
            if self.periodic and N % 3:
                for j in range(N - 3, N):
                    near = [(j + d) % N for d in (-2, -1, 1, 2)]
                    taken = {colours[k] for k in near if k < j}
                    colours[j] = min(c for c in range(5) if c not in taken)
            owner = np.full((N, int(colours.max()) + 1), -1)
            for d in (-1, 0, 1):
                k = (np.arange(N) + d) % N if self.periodic else np.arange(N) + d
                ok = (k >= 0) & (k < N)
                owner[np.flatnonzero(ok), colours[k[ok]]] = k[ok]
            self._colours = (colours, owner)
        return self._colours

    def jacobian(self, z):
        """Sparse Jacobian by complex-step differentiation: the model's own node columns by
        colour and one column per global unknown, all in one batched evaluation; each cross
        section's block (its own banded Jacobian), its dependence on ν_F and Fr, and the
        profile-shape rows' dependence on it."""
        colours, owner = self._colouring()
        N, nf, G = self.N, self.nf, self.n_globals
        n_col = owner.shape[1]
        perturb = np.zeros((n_col * nf + G, z.size), dtype=complex)
        for c in range(n_col):
            for f in range(nf):
                perturb[c * nf + f, np.flatnonzero(colours == c) * nf + f] = 1j * COMPLEX_STEP
        perturb[n_col * nf + np.arange(G), N * nf + np.arange(G)] = 1j * COMPLEX_STEP
        node_rows, contrib, direct = self._evaluate(z[None, :] + perturb)
        d_nodes = np.imag(node_rows) / COMPLEX_STEP  # (batch, N, nf)
        d_glob = np.imag(direct + contrib.sum(axis=-1)) / COMPLEX_STEP  # (batch, G)
        d_contrib = np.imag(contrib) / COMPLEX_STEP  # (batch, G, N)
        rows, cols, vals = [], [], []
        jn = np.arange(N)
        for c in range(n_col):
            k = owner[:, c]
            ok = k >= 0
            mine = colours == c  # a node's own contributions to the global rows
            for f in range(nf):
                b = c * nf + f
                for g in range(nf):
                    rows.append(jn[ok] * nf + g)
                    cols.append(k[ok] * nf + f)
                    vals.append(d_nodes[b, ok, g])
                for g in range(G):
                    rows.append(np.full(mine.sum(), N * nf + g))
                    cols.append(jn[mine] * nf + f)
                    vals.append(d_contrib[b, g, mine])
        for q in range(G):
            b = n_col * nf + q
            rows += [np.arange(N * nf), N * nf + np.arange(G)]
            cols += [np.full(N * nf, N * nf + q), np.full(G, N * nf + q)]
            vals += [d_nodes[b].ravel(), d_glob[b]]
        self._section_jacobian(z, rows, cols, vals)
        n = self.n_unknowns
        return sparse.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))

    def _section_jacobian(self, z, rows, cols, vals):
        """The cross sections' entries of the Jacobian (appended to rows, cols, vals)."""
        h = COMPLEX_STEP
        glob = self.split(z)[1]
        base = self.N * self.nf
        lnT_F, lnP_F = glob[self.iregion], glob[self.iregion + 1]
        # dν_F/d ln P_F = −dν_F/d ln T_F, through the equation of state
        dnu = np.imag(volume_fraction(self.problem, np.exp(lnP_F - lnT_F + 1j * h))) / h
        forcing = self._forcing(glob, self.part.homotopy)
        for k, ((nu, Fr), z_sec, sl) in enumerate(zip(self._section_inputs(glob), self.sections(z), self.section_slices)):
            m = self.section_model(k, nu, Fr)
            idx = np.arange(sl.start, sl.stop)
            # the section's own block, from LAPACK band storage: ab[band + i − j, j] = J[i, j]
            ab, band = m.jacobian(z_sec), m.band
            r, j = np.meshgrid(np.arange(2 * band + 1), np.arange(len(idx)), indexing="ij")
            i = j + r - band
            ok = (i >= 0) & (i < len(idx))
            rows.append(idx[i[ok]])
            cols.append(idx[j[ok]])
            vals.append(ab[ok])
            # its rows' dependence on ν_F (ln T_F, ln P_F) and on Fr (the balanced force, or ν_F for a gas region)
            d_nu = np.imag(self.section_model(k, nu + 1j * h, Fr).residual(z_sec)) / h
            d_Fr = np.imag(self.section_model(k, nu, Fr + 1j * h).residual(z_sec)) / h
            kind = forcing[k][0]
            if kind == "section":  # Fr = f/ν_F
                d_nu = d_nu - d_Fr * Fr / nu
            gk = base + self.iregion[k]
            rows += [idx, idx]
            cols += [np.full(len(idx), gk + 1), np.full(len(idx), gk)]
            vals += [d_nu * dnu[k], -d_nu * dnu[k]]
            if self.part.regions[k].forcing == ("balance",):
                rows.append(idx)
                cols.append(np.full(len(idx), base + self.ibalance))
                vals.append(d_Fr)
            # the shape rows u_sh − (u(H) − u(0)) and A − A_FD against the section's unknowns
            batch = z_sec[None, :] + 1j * h * np.eye(len(idx))
            shear, A_FD = self._coupling(k, batch, nu, Fr)
            rows += [np.full(len(idx), gk + 2), np.full(len(idx), gk + 3)]
            cols += [idx, idx]
            vals += [-np.imag(shear) / h, -np.imag(A_FD) / h]

    def linearise(self, z, shift=None):
        J = self.jacobian(z)
        if shift is not None:
            J = (J + sparse.diags(shift)).tocsc()
        return splu(J, permc_spec="COLAMD").solve

    def mass(self, z):
        """Diagonal of the transient terms for pseudo-transient continuation: (3/2)ρ dT/dt and
        ρ dū/dt in the energy and momentum rows of the balance nodes, with the sign of their
        diffusion (∂R/∂ℓ, ∂R/∂π < 0); given ends, the gas and the globals are algebraic."""
        s = self.state(z)
        m = np.zeros((self.N, self.nf))
        m[:, 0] = -np.real(1.5 * self.volume * s.nu * s.w / s.P)
        m[:, 1] = -np.real(self.volume * s.nu / s.P)
        for j in self.open_ends:
            m[j, :2] = 0.0
        if self.part.energy == "local_balance":
            m[:, 0] = 0.0
        return np.concatenate([m.ravel(), np.zeros(self.n_unknowns - self.N * self.nf)])

    # ------------------------------------------------------------------ guesses
    def initial_guess(self, seed=None):
        """From the fully developed cross section of the scene (the warm start, Chapter 3): it
        is every region's cross section, its means of ν, T and u, u_sh = u(H) − u(0) and the
        mean curvature A are every region's fully developed limit and the whole track's state.
        The homotopy then brings in the forces, the gas pressures and the end data."""
        pb, part = self.problem, self.part
        model1d, z1d = seed
        f = model1d.fields(z1d)
        y = model1d.x / pb.H
        T3, u3 = float(np.trapezoid(f["w"] ** 2, y)), float(np.trapezoid(f["u"], y))
        u_sh = float(f["u"][-1] - f["u"][0])
        du = np.gradient(f["u"], model1d.x)
        A = float(pb.H * (du[-1] - du[0]))
        Q = part.flow_rate if part.flow_rate is not None else pb.nu_bar * u3
        nu_F = pb.nu_bar if part.flow_rate is None or u3 <= 0 else float(np.clip(Q / u3, 0.02, 0.6))
        p_over_T = float(pb.transport.pressure(nu_F, pb.radial_distribution.G(nu_F)))
        lnT_F, lnP_F = np.log(T3), np.log(p_over_T * T3)
        if not self.periodic:
            self._start = ((nu_F, T3), (nu_F, T3))
        nodes = [np.full(self.N, lnT_F), np.full(self.N, lnP_F)]
        if self.gas is not None:
            nodes += [np.zeros(self.N), np.full(self.N, (1.0 - nu_F) * Q / nu_F)]
        glob = np.zeros(self.n_globals)
        if self.iQ is not None:
            glob[self.iQ] = Q
        for k in self.iregion:
            glob[k:k + 4] = lnT_F, lnP_F, u_sh, A
        if self.ibalance is not None:
            known = sum(r.forcing[1] * self.region_length[k] for k, r in enumerate(part.regions)
                        if r.forcing[0] == "froude_number")
            balanced = sum(self.region_length[k] for k, r in enumerate(part.regions) if r.forcing == ("balance",))
            glob[self.ibalance] = -known / balanced * part.homotopy
        return np.concatenate([self.pack(np.stack(nodes, axis=-1), glob)] + [z1d] * len(self.section_slices))

    def continuation_parameters(self):
        """The development homotopy s: 0 → 1 (forces, gas pressures and end data from the
        fully developed guess to the scene's), when there is something to bring in."""
        part = self.part
        driven = (not self.periodic or self.gas is not None
                  or any(r.forcing[0] != "froude_number" or r.forcing[1] != 0.0 for r in part.regions))
        if not driven or part.homotopy != 1.0:
            return []
        start, problem, n = self._start, self.problem, self.n

        def at(s):
            return type(self)(problem.with_part("development", homotopy=float(s), homotopy_start=start), n)

        return [ContinuationParameter("development", at, first_step=0.25, min_step=1e-3, tolerance=1e-8)]

    def interpolate(self, z_coarse, coarse):
        """Prolong the node fields (linear in x); the globals and the cross sections carry over."""
        nodes, glob = coarse.split(z_coarse)
        period = coarse.length if coarse.periodic else None
        fine = np.stack([np.interp(self.x, coarse.x, nodes[:, f], period=period) for f in range(self.nf)], axis=-1)
        return np.concatenate([self.pack(fine, glob), z_coarse[coarse.n_own:]])

    # ------------------------------------------------------------------ diagnosis
    def diagnosis(self, z) -> str:
        """What stopped a solve that only this model can name: bends too tight for the first-
        order theory, a region with no fully developed limit, a cross section that did not
        converge."""
        delta = float(np.max(self.interval_delta, initial=0.0))
        if delta > DELTA_WARNING:
            return (f"the bends' curvature δ = H/R = {delta:.3g} is beyond the first-order theory of §5.2 "
                    "(5.21)-(5.26), which needs δ ≪ 1")
        R = np.real(self.residual(z))
        glob = R[self.N * self.nf:self.n_own]
        for k, name in enumerate(self.region_names):
            sl = self.section_slices[k]
            if np.max(np.abs(R[sl])) > 1e-3:
                return (f"the fully developed cross section of the region '{name}' (Chapter 3, at ν = "
                        f"{float(np.real(self._section_inputs(np.real(self.split(z)[1]))[k][0])):.3f}) did not converge")
            if np.max(np.abs(glob[self.iregion[k]:self.iregion[k] + 2])) > 1e-3:
                return (f"the region '{name}' has no fully developed limit near the last iterate: its uniform "
                        "momentum and energy balances (5.25)-(5.26) do not close")
        return ""

    # ------------------------------------------------------------------ outputs
    def fields(self, z) -> dict:
        s = self.state(z)
        out = {"u": np.real(s.ub), "w": np.real(s.w), "nu": np.real(s.nu)}
        if self.gas is not None:
            out["u_g"] = np.real(self.gas_velocity(s))
        return out

    def gas_velocity(self, s):
        """ū_g at the nodes: the mean of the two adjacent intervals' Q*_g/(1 − ν)."""
        return 0.5 * (s.Q_g + s.Q_g[..., self.left]) / (1.0 - s.nu)

    def region_states(self, z) -> list[dict]:
        """Each region: its fully developed limit (where its flow goes on a long enough
        stretch), how close the solution comes to it (the smallest, over the region's nodes,
        of the largest relative departure of ν, √T and ū: a region develops fully when it is
        within the tolerance), the shape of its profile and its fully developed cross section
        (the depth-averaged flow of Chapter 3: its means). With a gas, the limit's gas velocity
        from the Darcy balance (5.33) at the region's mean pressure gradient. And what the
        experiment sees: the means (over the control volumes) of ν, √T, ū (and ū_g) over the
        region's own fully developed nodes (those of `fully_developed_regions` in it, its ends
        at junctions and distributors excluded), or None if it has none."""
        glob = np.real(self.split(z)[1])
        F, u_sh, A = self._region_constants(glob)
        Q = glob[self.iQ] if self.iQ is not None else self.part.flow_rate
        f = self.fields(z)
        f["T"] = f["w"] ** 2
        fd_nodes = fully_developed_nodes(self.x, f, self.part.track_length, self.part.tolerance,
                                         self.length if self.periodic else None)
        forcing = self._forcing(glob, 1.0)
        region_nodes = [np.unique(np.concatenate([self.i0[self.interval_region == k], self.i1[self.interval_region == k]]))
                        for k in range(len(self.part.regions))]
        out = []
        for k, region in enumerate(self.part.regions):
            nodes = region_nodes[k]
            others = np.concatenate([region_nodes[j] for j in range(len(region_nodes)) if j != k] or [[]])
            own = np.setdiff1d(nodes, others.astype(int))
            seen = own[fd_nodes[own]]
            nu_F, w_F, u_F = (float(np.real(v)) for v in (F["nu"][k], F["w"][k], Q / F["nu"][k]))
            departure = np.max([np.abs(f["nu"][nodes] / nu_F - 1), np.abs(f["w"][nodes] / w_F - 1),
                                np.abs(f["u"][nodes] / u_F - 1)], axis=0)
            m, z_sec = self.section_models[k], np.real(z[self.section_slices[k]])
            sec = m.fields(z_sec)
            y = m.x / self.problem.H
            row = {"name": region.name, "kind": region.kind,
                   "length_over_L": float(self.region_length[k] / self.part.track_length),
                   "nu_FD": nu_F, "sqrtT_FD_over_U": w_F, "u_FD_over_U": u_F,
                   "closest_approach": float(np.min(departure)),
                   "develops_fully": bool(np.min(departure) <= self.part.tolerance),
                   "u_sh_over_U": float(u_sh[k]), "A_over_U": float(A[k]),
                   "cross_section": {"nu_bar": float(np.trapezoid(sec["nu"], y)),
                                     "sqrtT_bar_over_U": float(np.trapezoid(sec["w"], y)),
                                     "u_bar_over_U": float(np.trapezoid(sec["u"], y)),
                                     "u_walls_over_U": [float(sec["u"][0]), float(sec["u"][-1])]}}
            if region.forcing[0] == "froude_number":
                row["froude_number"] = region.forcing[1]
            elif region.forcing == ("balance",):
                row["froude_number"] = float(np.real(glob[self.ibalance]))
                row["froude_number_from"] = "Eq. (5.28)"
            else:
                # −dP_g/dx = (P_a − P_b)/ℓ = drag (ū_g − ū_s) at the uniform limit (5.33)
                row["mean_pressure_force"] = force = float(forcing[k][1])
                row["u_g_FD_over_U"] = u_F + force / float(self._drag(nu_F))
                row["Q_g_FD"] = (1.0 - nu_F) * row["u_g_FD_over_U"]
            if len(seen):
                vol = self.volume[seen]

                def mean(v):
                    return float(np.sum(vol * v[seen]) / np.sum(vol))

                row["fully_developed"] = {"length_over_L": float(np.sum(vol) / self.part.track_length),
                                          "nodes": int(len(seen)), "nu_FD": mean(f["nu"]),
                                          "sqrtT_FD_over_U": mean(f["w"]), "u_FD_over_U": mean(f["u"]),
                                          **({"u_g_FD_over_U": mean(f["u_g"])} if "u_g" in f else {})}
            else:
                row["fully_developed"] = None
            out.append(row)
        return out

    def summarise(self, z) -> dict:
        pb, part = self.problem, self.part
        node_rows, contrib, direct, kept = self._evaluate(z, keep=True)
        R = self.pack(node_rows, direct + contrib.sum(axis=-1))
        s = self.state(z, kept)
        L = part.track_length
        nu, w, ub = np.real(s.nu), np.real(s.w), np.real(s.ub)
        Q = float(np.real(kept["Q"]))
        extra = {"x_over_sigma": self.x.copy()}
        if part.angle_per_length is not None:
            extra["theta_over_pi"] = self.x * part.angle_per_length / np.pi
        profiles = {"nu": nu, "u": ub, "T": w**2, "w": w}
        if self.gas is not None:
            u_g, Pg = np.real(self.gas_velocity(s)), np.real(s.P_g)
            p1, p2 = part.listed_pressures
            extra.update(u_g=u_g, Q_g=np.real(0.5 * (s.Q_g + s.Q_g[self.left])), P_g_ratio=(Pg - p2) / (p1 - p2),
                         R_tau=-self._node_derivative(Pg) * pb.H**2)
            profiles["u_g"] = u_g
        extra.update({f"energy:{k}": np.real(v) for k, v in self.energy_terms(kept).items()})
        walls = []
        sec = kept["halves"][0][3]  # at the start node of every interval
        weight = self.h / self.length
        for i, name in enumerate(pb.wall_names):
            slip, w0 = sec["slip"][i], s.w[self.i0]
            ratio, flux = (np.real(f(slip, w0)) for f in (pb.walls[i].stress_ratio, pb.walls[i].energy_flux))
            walls.append({"name": name, "type": pb.walls[i].name, "wall_speed_over_U": pb.wall_speeds[i],
                          "slip_over_U": -float(np.sum(weight * np.real(slip))),
                          "stress_ratio": float(np.sum(weight * ratio)), "energy_flux": float(np.sum(weight * flux)),
                          "averaged_over": "x"})
            extra[f"slip_over_U:{name}"] = -np.interp(self.x, self.x[self.i0], np.real(slip))
        fd = fully_developed_regions(self.x, profiles, L, part.tolerance, self.length if self.periodic else None,
                                     self.node_region, self.region_names)
        notes = list(pb.radial_distribution.check_validity(nu=nu))
        delta = float(np.max(self.interval_delta, initial=0.0))
        if delta > DELTA_WARNING:
            notes.append(f"the bends' curvature δ = H/R = {delta:.3g}: the theory treats centripetal accelerations "
                         "to first order in δ (§5.2), expect errors of O(δ²)")
        if self.gas is not None:
            g = self.gas.groups
            notes += g.viscous_dissipation.check_validity(nu=nu, Re_T=g.rho_g * w / g.mu_g(pb.H), eps_m=g.eps_m)
            notes += g.drag.check_validity(nu=nu)
        notes = list(dict.fromkeys(notes))
        for note in notes:
            warnings.warn(note, ClosureValidityWarning, stacklevel=2)
        summary = {"Q_star": Q, "fully_developed_regions": fd, "regions": self.region_states(z),
                   "energy_theory": part.energy,
                   "track": {"periodic": self.periodic, "half_cell": part.half_cell, "length_over_sigma": L,
                             "solved_length_over_sigma": self.length,
                             "segments": [{"kind": seg.kind, "length_over_sigma": seg.length,
                                           "region": self.region_names[seg.region],
                                           "delta": 0.0 if seg.mean_radius is None else pb.H / seg.mean_radius}
                                          for seg in part.segments]}}
        if self.gas is not None:
            g = self.gas.groups
            summary["gas"] = {"St": g.St, "Re": g.Re, "eps_m": g.eps_m, "R_tau_exp": g.R_tau,
                              "leak_conductance": self.gas.leak_conductance,
                              "distributors": [{"name": nm, "x_over_L": x / L, "P_g_over_rhosU2": p,
                                                "Q_g_after": float(np.real(s.Q_g[j]))}
                                               for (nm, x, p), j in zip(part.distributors, self.distributor_nodes)]}
        return {"residual": float(np.max(np.abs(R))), "x_over_H": self.x / L, "coordinate": "x_over_L",
                "r_over_sigma": None, "u": ub, "w": w, "nu": nu, "P": np.real(s.P), "walls": walls,
                "wall_pressures": (float(np.sum(weight * np.real(s.P)[self.i0])),) * 2,  # N = P, track-averaged
                "budget": self.energy_budget(kept), "nu_bar": float(np.sum(self.volume * nu) / self.length),
                "nu_bar_target": pb.nu_bar if part.flow_rate is None else None, "extra": extra, "effects": {},
                "warnings": notes, "summary": summary}


def scatter(out, idx, values):
    """``out`` with ``values`` added at the (distinct) node indices ``idx`` of its last axis; a
    batch axis of ``values`` is broadcast in."""
    out = out + 0.0 * values[..., :1]
    out[..., idx] += values
    return out


def allot(lengths, n: int) -> list[int]:
    """Intervals per segment for a grid of n: in proportion to the lengths (largest
    remainders, at least one each) on the coarsest grid n/2^k that keeps four intervals per
    segment, refined by 2^k, so that a grid of 2n holds the nodes of the grid of n."""
    k = len(lengths)
    if n < k:
        raise SceneError("solver.points", n, f"at least {k} grid intervals (one per segment of the track)")
    m = n
    while m % 2 == 0 and m // 2 >= 4 * k:
        m //= 2
    share = lengths / lengths.sum() * m
    counts = np.maximum(np.floor(share).astype(int), 1)
    while counts.sum() < m:
        counts[np.argmax(share - counts)] += 1
    while counts.sum() > m:
        counts[np.argmax(np.where(counts > 1, counts - share, -np.inf))] -= 1
    return list(counts * (n // m))

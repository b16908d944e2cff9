"""Dimensionless fully developed 1-D problems and their discrete balance equations.

Unknowns at each of the n + 1 nodes x_j = jH/n, interleaved so that the Jacobian is banded:
u (mean velocity), ℓ = ln T, π = ln P, and the volume-fraction integral I (3.29)/(3.34).
ν follows from P/T through the equation of state (3.6), inverted locally, so T > 0,
P > 0 and 0 < ν < ν_max hold for every iterate by construction.

Vertex-centred finite volumes (half cells at the walls) make the momentum and energy
balances conservative: the discrete fluxes telescope, and the cross-channel integrals of
the energy terms sum to the residual (the budget closes to round-off at convergence).
"""

from __future__ import annotations

import math
import warnings
from functools import cached_property
from types import SimpleNamespace

import numpy as np
from attrs import define, field
from scipy.linalg import solve_banded

from .effects import Effect, select_effects
from .errors import SceneError
from .gas import ClosureValidityWarning
from .planes import ImposedPlanes, check_planes

BASE_FIELDS = ("u", "lnT", "lnP", "I")  # effects may add fields (e.g. the gas velocity)
U_, L_, P_, I_ = range(len(BASE_FIELDS))
COMPLEX_STEP = 1e-30


@define(frozen=True)
class Problem:
    """A scene made dimensionless (σ, U, ρ_s) — the only thing the solver sees."""

    H: float
    metric: str
    r0: float  # r at x = 0 (σ); 1 with planar metric, where r plays no role
    W: float | None
    walls: tuple  # (wall at x = 0, wall at x = H)
    wall_names: tuple
    wall_speeds: tuple  # at the flow boundary, in U
    side_walls: tuple
    nu_bar: float
    Fr: float
    e: float
    e_eff: float
    radial_distribution: object
    transport: object
    restitution_closure: object
    exclude_effects: tuple = ()
    scales: dict = field(factory=dict)
    # interstitial gas (Chapter 4; all None without a gas). The thesis's groups, with H the
    # flow width and U the reference velocity: St = ρ_s σ² U/(18 µ_g H), Re = ρ_g σ² U/(4 µ_g H)
    # (§4.2.1 and Sangani et al.'s Re with Γ = U/H), ε_m = 9.76 λ_g/σ (4.4), and
    # R_τ = −(dP_g/dx)/(ρ_s σ (U/H)²).
    St: float | None = None
    Re: float | None = None
    eps_m: float | None = None
    R_tau: float = 0.0
    viscous_dissipation: object = None
    drag: object = None
    relative_motion_production: object = None
    suspension_viscosity: object = None
    effects: list = field(init=False)

    def __attrs_post_init__(self):
        object.__setattr__(self, "effects", select_effects(self, self.exclude_effects))
        check_planes(self)

    @property
    def R_bar(self) -> float:
        return self.r0 + 0.5 * self.H if self.metric == "cylindrical" else 1.0

    @property
    def active_effects(self) -> list[str]:
        return [e.name for e in self.effects]

    # ---------------------------------------------------------------- gas groups
    @property
    def has_gas(self) -> bool:
        return self.St is not None

    @property
    def mu_g(self) -> float:
        """µ_g/(ρ_s σ U) = 1/(18 St H/σ)."""
        return 1.0 / (18.0 * self.St * self.H)

    @property
    def rho_g(self) -> float:
        """ρ_g/ρ_s = (2/9) Re/St."""
        return 2.0 * self.Re / (9.0 * self.St)

    @property
    def dpg_dx(self) -> float:
        """(dP_g/dx) σ/(ρ_s U²) = −R_τ/(H/σ)²."""
        return -self.R_tau / self.H**2

    @property
    def Y_prime(self) -> float:
        """Y'/σ: the distance between the crests of the boundaries, a radius beyond each flow boundary."""
        return self.H + 1.0

    @property
    def St_prime(self) -> float:
        """Verberg & Koch's St' = ρ_s σ² U/(18 µ_g Y') (4.25)."""
        return self.St * self.H / self.Y_prime

    @property
    def Re_prime(self) -> float:
        """Verberg & Koch's Re' = ρ_g σ² U/(4 µ_g Y') (4.24)."""
        return self.Re * self.H / self.Y_prime

    def gas_groups(self) -> dict:
        if not self.has_gas:
            return {}
        return {"St": self.St, "Re": self.Re, "St_prime": self.St_prime, "Re_prime": self.Re_prime,
                "eps_m": self.eps_m, "R_tau": self.R_tau, "mu_g_over_rho_s_sigma_U": self.mu_g,
                "rho_g_over_rho_s": self.rho_g}

    def with_(self, **changes) -> "Problem":
        from attrs import evolve

        return evolve(self, **changes)


def problem_from_scene(scene) -> Problem:
    """Convert a :class:`~granulex.scene.Scene` to dimensionless groups, once, at the boundary."""
    p = scene.particles
    sigma = p.diameter
    geo = scene.geometry
    w0, w1 = scene.bounding_walls
    bumps = tuple(getattr(getattr(w, "bumps", w), "bump_diameter", 0.0) for w in (w0, w1))
    H = geo.flow_width(sigma, bumps)
    names = geo.wall_names
    speeds = [scene.wall_velocities[n] * geo.wall_speed_factor(i, sigma, bumps) for i, n in enumerate(names)]
    f = scene.flow
    U = f.reference_velocity or abs(speeds[1] - speeds[0])
    if U == 0.0:
        if f.body_force:
            U = math.sqrt(abs(f.body_force) * sigma)
        else:
            raise SceneError(f"walls.{names[1]}.velocity", scene.wall_velocities[names[1]],
                             f"a speed different from walls.{names[0]}.velocity (or a body force or "
                             "flow.reference_velocity): nothing drives the flow")
    Fr = f.froude_number if f.froude_number is not None else f.body_force * sigma / U**2
    rd = scene.closure("radial_distribution")
    if f.mean_volume_fraction is not None:
        nu_bar = f.mean_volume_fraction
    else:
        # λ = σ/(6√π ν) as printed in §3.1.2 ("Flow at Knudsen number of O(1)"), Kn = λ/H
        nu_bar = 1.0 / (6.0 * math.sqrt(math.pi) * f.knudsen_number * H)
    if not 0.0 < nu_bar < rd.nu_max:
        raise SceneError("flow.mean_volume_fraction", nu_bar,
                         f"a mean volume fraction in (0, {rd.nu_max}) for radial distribution '{rd.name}'")
    restitution = scene.closure("effective_restitution")
    e_eff = restitution.e_eff(p.restitution, p.friction, p.tangential_restitution)
    depth = geo.depth
    W = None if depth is None else (depth - sigma) / sigma
    if W is not None and W <= 0:
        raise SceneError("geometry.side_wall_gap", depth, "a gap larger than one sphere diameter")
    r0 = geo.flow_inner_radius(sigma, bumps) if geo.metric == "cylindrical" else 1.0
    scales = {"sigma_m": sigma, "U_m_per_s": U, "rho_s_kg_per_m3": p.density}
    gas = _gas_groups(scene, H, U, nu_bar, W) if getattr(scene, "gas", None) is not None else {}
    if gas:
        scales.update(mu_g_Pa_s=scene.gas.viscosity, rho_g_kg_per_m3=scene.gas.density)
    return Problem(H, geo.metric, float(r0), W, (w0, w1), tuple(names), tuple(s / U for s in speeds), scene.side_walls, nu_bar,
                   Fr, p.restitution, e_eff, rd, scene.closure("transport"), restitution, scene.exclude_effects,
                   scales, **gas)


GAS_FAMILIES = ("viscous_dissipation", "drag", "relative_motion_production", "suspension_viscosity")


def _gas_groups(scene, H: float, U: float, nu_bar: float, W) -> dict:
    """The dimensionless gas groups and closures of a scene with a [gas] table (§4.2.1)."""
    gas, p = scene.gas, scene.particles
    sigma = p.diameter
    if scene.geometry.metric != "planar":
        raise SceneError("gas", "[gas]", "a rectilinear channel: the gas effects (gas_momentum, drag, ...) implement "
                                         "the rectilinear flows (4.18)-(4.23) and, with side walls, (4.30)-(4.50), "
                                         "not an annulus")
    H_m = H * sigma
    out = {"St": p.density * sigma**2 * U / (18.0 * gas.viscosity * H_m),
           "Re": gas.density * sigma**2 * U / (4.0 * gas.viscosity * H_m),
           "R_tau": 0.0 - scene.gas_pressure_gradient / (p.density * sigma * (U / H_m) ** 2)}  # no −0.0
    if gas.pressure is not None:
        eps_m = gas.lubrication_cutoff(sigma)
        if not eps_m < 1.0:
            raise SceneError("gas.pressure", gas.pressure,
                             f"a pressure at which the lubrication cut-off ε_m = 9.76 λ_g/σ (4.4) is below 1 "
                             f"(it is {eps_m:.3g}: λ_g = {gas.mean_free_path:.3g} m against σ = {sigma:.3g} m, "
                             "a rarefied gas the viscous_dissipation closures do not describe)")
        out["eps_m"] = float(eps_m)
    for family in GAS_FAMILIES:
        closure = scene.closure(family)
        out[family] = closure
        values = {"nu": nu_bar, **({"eps_m": out["eps_m"]} if "eps_m" in out else {})}
        for message in closure.check_validity(**values):
            warnings.warn(f"flow.mean_volume_fraction: {message}", ClosureValidityWarning, stacklevel=3)
    return out


# ------------------------------------------------------------------ equation of state
def volume_fraction(problem: Problem, p_over_T):
    """ν from P/(ρ_s T) by inverting the closure's equation of state (3.6).

    Safeguarded Newton on the real part, seeded by the closure (Appendix C fit (C.8) for
    Jenkins–Richman); a complex argument is carried by one Newton correction from the
    converged real root, which gives the exact complex-step derivative dν/dP̃ = 1/P̃'(ν).
    """
    rd, tr = problem.radial_distribution, problem.transport
    nu_max = rd.nu_max
    target = np.real(p_over_T)
    if target.ndim > 1 and np.array_equal(target, np.broadcast_to(target[0], target.shape)):
        # a batch of complex-step perturbations shares one real state: invert it once
        target = target[0]

    def eos(nu):
        return tr.pressure(nu, rd.G(nu))

    def eos_and_slope(nu):
        val = eos(nu + 1e-30j)
        return np.real(val), np.imag(val) / 1e-30

    nu = np.asarray(tr.seed_volume_fraction(target, nu_max), dtype=float)
    lo = np.zeros_like(nu)
    hi = np.full_like(nu, nu_max)
    for _ in range(80):
        val, slope = eos_and_slope(nu)
        f = val - target
        open_ = np.abs(f) > 1e-14 * target
        if not np.any(open_):
            break
        hi = np.where(open_ & (f > 0), nu, hi)
        lo = np.where(open_ & (f < 0), nu, lo)
        with np.errstate(divide="ignore", invalid="ignore"):
            trial = nu - f / slope
        bad = ~np.isfinite(trial) | (trial < lo) | (trial > hi)  # Newton left the bracket: bisect
        nu = np.where(open_, np.where(bad, 0.5 * (lo + hi), trial), nu)
    if np.iscomplexobj(p_over_T):
        val, slope = eos_and_slope(nu)
        return nu + (p_over_T - val) / slope
    return nu


# ------------------------------------------------------------------ discrete model
def nodal_shear_production(eta, eta_face, shear_face, tau_wall):
    """Shear production at the nodes: the mean of the two adjacent faces' η γ̇², and at a
    wall node the mean of its face and the wall's τ_w²/η (second order, conservative)."""
    prod_face = eta_face * shear_face**2
    prod = np.empty_like(prod_face, shape=eta.shape)
    prod[..., 1:-1] = 0.5 * (prod_face[..., 1:] + prod_face[..., :-1])
    prod[..., 0] = 0.5 * (tau_wall[0] ** 2 / eta[..., 0] + prod_face[..., 0])
    prod[..., -1] = 0.5 * (tau_wall[1] ** 2 / eta[..., -1] + prod_face[..., -1])
    return prod


class Model:
    """Residual of the discrete balances for a :class:`Problem` on ``n`` intervals."""

    name = "fully_developed_1d"
    method = "newton, banded LU, complex-step Jacobian"

    def __init__(self, problem: Problem, n: int):
        self.problem = problem
        self._set_grid(n)
        self.effects: list[Effect] = problem.effects
        # fields beyond the base four, each owned by the effect that adds its equation
        self.extra_fields = {f: e for e in self.effects for f in e.fields}
        self.field_names = BASE_FIELDS + tuple(self.extra_fields)
        self.nf = len(self.field_names)
        self.band = 2 * self.nf - 1  # rows of node j touch the unknowns of nodes j-1, j, j+1

    def _set_grid(self, n: int):
        """Nodes x_j = jH/n, the metric (r = r₀ + x in an annulus, 1 in a channel; r at the
        faces and where the momentum fluxes sit) and the control-volume widths (half cells at
        the walls). Shared with the binary-mixture model."""
        pb = self.problem
        self.n = n
        self.grid = (n,)
        self.h = pb.H / n
        self.x = np.linspace(0.0, pb.H, n + 1)
        cyl = pb.metric == "cylindrical"
        self.r = pb.r0 + self.x if cyl else np.ones(n + 1)
        self.rf = 0.5 * (self.r[1:] + self.r[:-1])
        self.r_flux = np.concatenate([self.r[:1], self.rf, self.r[-1:]])  # where momentum fluxes sit
        self.volume = np.full(n + 1, self.h)  # control-volume widths
        self.volume[[0, -1]] = 0.5 * self.h

    def volume_integral_of_unity(self):
        """(1/(R̄H)) ∫₀ˣ r dx at the nodes (trapezoid; x/H in a channel): I(x)/ν of a uniform ν,
        the weight of the mean-loading constraint (3.29)/(3.34)."""
        pb = self.problem
        weight = self.r / (pb.R_bar * pb.H)
        return np.concatenate([[0.0], np.cumsum(0.5 * self.h * (weight[1:] + weight[:-1]))])

    @classmethod
    def default_grid(cls, points: int, problem: Problem) -> tuple:
        return (points,)

    @property
    def active_effects(self):
        return [e.name for e in self.effects]

    @cached_property
    def planes(self) -> ImposedPlanes:
        """Bounding walls that are planes of imposed state (Fig. 3.11), see granulex.planes."""
        return ImposedPlanes(self.problem, self.r)

    def fields(self, z) -> dict:
        """u/U, √T/U, ν and the fields effects add (e.g. u_g/U) at the nodes (for error estimates)."""
        s = self.state(z)
        out = {"u": np.real(s.u), "w": np.real(s.w), "nu": np.real(s.nu)}
        out.update({f: np.real(getattr(s, f)) for f in self.extra_fields})
        return out

    @staticmethod
    def common_nodes(field_fine):
        """The nodes of a grid twice as coarse."""
        return field_fine[::2]

    def locate(self, index: int) -> str:
        return f"x/H = {self.x[index] / self.problem.H:.2f}"

    def summarise(self, z) -> dict:
        """Profiles, wall quantities, budget and mean loading of a converged state."""
        pb = self.problem
        R, s, budget = self.residual(z, parts=True)
        if pb.metric == "cylindrical":  # per unit area of the mean cylinder
            budget = {k: v / pb.R_bar for k, v in budget.items()}
        walls = []
        for i, name in enumerate(pb.wall_names):
            walls.append({"name": name, "type": pb.walls[i].name, "wall_speed_over_U": pb.wall_speeds[i],
                          "slip_over_U": -float(np.real(s.slip[i])), "stress_ratio": float(np.real(s.stress_ratio[i])),
                          "energy_flux": float(np.real(s.energy_flux[i]))})
        nu = np.real(s.nu)
        weight = self.r / (pb.R_bar * pb.H)
        out = {"residual": float(np.max(np.abs(R))), "x_over_H": self.x / pb.H,
               "r_over_sigma": self.r.copy() if pb.metric == "cylindrical" else None,
               "u": np.real(s.u), "w": np.real(s.w), "nu": nu, "P": np.real(s.P), "walls": walls,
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

    @property
    def log_unknowns(self):
        mask = np.zeros((self.n + 1, self.nf), dtype=bool)
        mask[:, [L_, P_]] = True
        return mask.ravel()

    def jacobian(self, z):
        """Jacobian in LAPACK band storage by complex-step differentiation.

        Unknowns three nodes apart never share an equation, so 3 × (number of fields) complex
        perturbations (evaluated together, along a batch axis) give every entry, exact to
        round-off.
        """
        n_unknowns, band = z.size, self.band
        colours, (take_colour, take_row, put_row, put_col) = self._colouring(n_unknowns)
        dz = np.zeros((colours.max() + 1, n_unknowns), dtype=complex)
        dz[colours, np.arange(n_unknowns)] = 1j * COMPLEX_STEP
        deriv = np.imag(self.residual(z[None, :] + dz)) / COMPLEX_STEP  # all colours at once
        ab = np.zeros((2 * band + 1, n_unknowns))
        ab[put_row, put_col] = deriv[take_colour, take_row]
        return ab

    def _colouring(self, n_unknowns):
        """Colour of each unknown, and where each derivative goes in band storage: column c
        (block k, field f) touches the rows of blocks k−1..k+1, i.e. offsets −nf−f … 2nf−f−1."""
        if getattr(self, "_colours", None) is None:
            nf = self.nf
            idx = np.arange(n_unknowns)
            colours = (idx // nf % 3) * nf + idx % nf
            f = idx % nf
            d = np.arange(-2 * nf, 2 * nf)[None, :]
            rows = idx[:, None] + d
            ok = (d >= -nf - f[:, None]) & (d < 2 * nf - f[:, None]) & (rows >= 0) & (rows < n_unknowns)
            col = np.broadcast_to(idx[:, None], rows.shape)[ok]
            self._colours = (colours, (colours[col], rows[ok], self.band + (rows[ok] - col), col))
        return self._colours

    def linearise(self, z, shift=None):
        """A solver of (J(z) + diag(shift)) dz = rhs (banded LU)."""
        ab = self.jacobian(z)
        if shift is not None:
            ab[self.band] += shift
        return lambda rhs: solve_banded((self.band, self.band), ab, rhs)

    def mass(self, z):
        """Diagonal of ∂(scaled residual)/∂(dz/dt) of the transient balances: ρ du/dt in the
        momentum rows and (3/2)ρ T dℓ/dt in the energy rows (scaled as the residual);
        the pressure and volume-fraction rows are algebraic. Used by pseudo-transient
        continuation."""
        s = self.state(z)
        m = np.zeros((self.n + 1, self.nf))
        m[:, U_] = np.real(self.volume * s.rho / s.P)
        m[:, L_] = np.real(1.5 * self.volume * s.n_nu * s.w / s.P)
        return self.planes.algebraic_rows(m.ravel(), self.nf, (U_, L_))

    # unknown vector <-> fields; a leading batch axis is allowed throughout (the Jacobian
    # evaluates all its complex-step perturbations in one call)
    def unpack(self, z):
        """The fields (base four, then extras) as arrays over the nodes."""
        zz = z.reshape(z.shape[:-1] + (self.n + 1, self.nf))
        return tuple(zz[..., k] for k in range(self.nf))

    @staticmethod
    def pack(*fields):
        out = np.stack(fields, axis=-1)
        return out.reshape(out.shape[:-2] + (-1,))

    def state(self, z):
        pb = self.problem
        u, lnT, lnP, I, *extra = self.unpack(z)
        T = np.exp(lnT)
        w = np.exp(0.5 * lnT)
        P = np.exp(lnP)
        nu = volume_fraction(pb, P / T)
        G = pb.radial_distribution.G(nu)
        eta = pb.transport.viscosity(nu, G) * w
        kappa = pb.transport.conductivity(nu, G) * w
        # ρ/ρ_s and the number density in volume-fraction units are both ν for one species
        s = SimpleNamespace(problem=pb, model=self, u=u, T=T, w=w, P=P, lnP=lnP, nu=nu, rho=nu, n_nu=nu, G=G,
                            eta=eta, kappa=kappa,
                            r=self.r, I=I, **dict(zip(self.extra_fields, extra)))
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
        s.stress_ratio = (wall0.stress_ratio(v0, w0), wall1.stress_ratio(v1, w1))
        s.energy_flux = (wall0.energy_flux(v0, w0), wall1.energy_flux(v1, w1))
        # shear stress at the walls, from the traction S = (S/N) N, N = P (3.22)
        s.tau_wall = (-s.stress_ratio[0] * P[..., 0], s.stress_ratio[1] * P[..., -1])
        s.Q_wall = (s.energy_flux[0] * P[..., 0] * w0, s.energy_flux[1] * P[..., -1] * w1)
        s.shear_production = nodal_shear_production(eta, s.eta_face, s.shear_face, s.tau_wall)
        return s

    def residual(self, z, parts: bool = False):
        pb, h, r = self.problem, self.h, self.r
        s = self.state(z)
        zeros = np.zeros_like(s.u)

        # sources in the equations of the extra fields first: the other hooks may use them
        # (a wall stress recovered from the balance of a half cell next to a Dirichlet row)
        extra_sources = {f: zeros for f in self.extra_fields}
        for eff in self.effects:
            for f, src in eff.extra_sources(s).items():
                extra_sources[f] = extra_sources[f] + src
        s.extra_sources = extra_sources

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

    def effect_momentum_terms(self, s, pressure_scale: float = 1.0):
        """The effects' streamwise force per unit volume, extra streamwise stress (at
        [x = 0, the faces, x = H], None without one) and transverse pressure gradient dP/dx
        (times ``pressure_scale``, which a homotopy may lower)."""
        zeros = np.zeros_like(s.u)
        force, flux_extra, dP = zeros, None, zeros
        for eff in self.effects:
            m = eff.momentum(s)
            if m is not None:
                force = force + m
            flux = eff.momentum_flux(s)
            if flux is not None:
                flux_extra = flux if flux_extra is None else flux_extra + flux
            g = eff.pressure_gradient(s)
            if g is not None:
                dP = dP + pressure_scale * g
        return force, flux_extra, dP

    def balance_rows(self, s, force, energy_sources, flux_extra=None):
        """The rows of the streamwise momentum and fluctuation-energy balances at every node,
        vertex-centred finite volumes of (3.25)-(3.26) / (3.32)-(3.33):

        * momentum: the divergence of the stress at [x = 0, the faces, x = H] (r² for the
          torque in the annulus; the walls' tractions, plus ``flux_extra`` of the effects) and
          the volumetric ``force``;
        * energy: the divergence of the heat flux r q (the walls' Q at the ends) and the
          sources ``energy_sources()`` ({term: array}), evaluated after the stress through an
          imposed plane is recovered (the shear production at a plane node uses it);
        * imposed planes (Fig. 3.11, granulex.planes) turn their end rows into Dirichlet rows.

        Returns (R_u, R_T, the energy terms). Shared by the single-species and mixture models."""
        r, V = self.r, self.volume
        mom_flux = np.concatenate([(r[0] ** 2 * s.tau_wall[0])[..., None], s.mom_face,
                                   (r[-1] ** 2 * s.tau_wall[1])[..., None]], axis=-1)
        if flux_extra is not None:
            mom_flux = mom_flux + self.r_flux**2 * flux_extra
        R_u = np.diff(mom_flux) + V * r**2 * force
        self.planes.recover_stress(s, R_u)
        terms = energy_sources()
        heat_flux = np.concatenate([(-r[0] * s.Q_wall[0])[..., None], s.heat_face, (r[-1] * s.Q_wall[1])[..., None]],
                                   axis=-1)
        R_T = np.diff(heat_flux) + V * r * sum(terms.values())
        R_u, R_T = self.planes.impose(s, R_u, R_T)
        return R_u, R_T, terms

    def energy_budget(self, s, terms) -> dict:
        """Signed terms of the fluctuation-energy budget: the flux through each wall (r Q) and
        the volume integral (r-weighted) of each source term."""
        r, V = self.r, self.volume
        budget = {f"wall_flux:{name}": float(np.real(r_ * Q)) for name, r_, Q in
                  zip(self.problem.wall_names, (r[0], r[-1]), s.Q_wall)}
        budget.update({key: float(np.sum(V * r * np.real(arr))) for key, arr in terms.items()})
        return budget

    # ------------------------------------------------------------------ guesses
    def shear_guess(self):
        """A first guess driven by the walls: u linear between 20% and 80% of the way from one
        wall speed to the other, and a uniform T from a rough simple-shear balance (dense-limit
        J, dissipation at least that of e_eff = 0.98). Returns (x/H, u, shear rate, T)."""
        pb = self.problem
        xi = self.x / pb.H
        a, b = pb.wall_speeds
        u = a + (b - a) * (0.2 + 0.6 * xi)
        shear = max(abs(b - a), 1e-3) * 0.6 / pb.H
        T0 = shear**2 * (1.0 + np.pi / 12.0) / (15.0 * max(1.0 - pb.e_eff, 0.02))
        u, T0 = self.planes.guess(xi, u, float(np.clip(T0, 1e-3 * max(abs(b - a), 1e-3) ** 2, 0.25)))
        return xi, u, shear, T0

    def initial_guess(self):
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
            P = P0 + np.concatenate([[0.0], np.cumsum(0.5 * self.h * (dP[1:] + dP[:-1]))])
            lnP = np.log(P * P0 / np.mean(P))
        I = self.volume_integral_of_unity() * nu
        base = dict(u=u, lnT=lnT, lnP=lnP, I=I)
        return self.pack(u, lnT, lnP, I, *(owner.initial_field(self, f, base) for f, owner in self.extra_fields.items()))

    def interpolate(self, z_coarse, coarse: "Model"):
        """Prolong a solution from another grid (linear in x), for warm starts."""
        fields = coarse.unpack(z_coarse)
        return self.pack(*(np.interp(self.x, coarse.x, f) for f in fields))

"""Fully developed flow in the (y, z) cross section of a rectilinear channel, Eqs. (3.18)-(3.23).

Two bumpy walls at y = 0 and y = H and two flat frictional side walls at z = ±W/2 bound
the flow; every side carries its Chapter 2 wall condition. Unknowns at each of the
(n_y + 1)(n_z + 1) nodes: u and ℓ = ln T; one global unknown ln P (3.19: P is uniform),
fixed by the cross-section mean volume fraction (1/(WH))∬ν dy dz = ν̄ (trapezoid rule).

The discretisation is the 2-D counterpart of :mod:`granulex.models.fv1d`: vertex-centred
finite volumes with half (corner: quarter) cells at the boundaries, face fluxes from
arithmetic means of η and κ, wall fluxes at the boundary nodes, shear production from the
mean of the adjacent faces. The Jacobian is sparse: complex-step differentiation with a
5-colour distance-3 colouring of the 5-point stencil (plus the dense ln P column),
factorised by sparse LU.

Effects that support the layout "fv2d" are evaluated on the (y, z) state: pointwise terms as
in 1-D, and fields they add (one more unknown per node, e.g. a gas velocity) with their
equations, which effects may assemble with :meth:`CrossSectionModel.divergence`; an
effect's ``momentum_flux`` here is the divergence of its extra stress at each node (Σ flux ×
face length). The depth-averaged ``side_walls`` effect is superseded: the side walls are
resolved.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import LinearOperator, gmres, spilu, splu

from ..core.errors import SceneError
from ..core.numerics import COMPLEX_STEP
from ..physics.boundaries import ImposedPlane
from ..physics.state import State
from .base import DiscreteModel, collect_extra_sources, profile_name, sign_changes
from .compiled import volume_fraction

N_COLOURS = 5  # (i + 3k) mod 5: nodes of one colour are ≥ 3 apart in the Manhattan metric
STENCIL = ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1))


@dataclass(eq=False, slots=True, kw_only=True)
class CrossSectionState(State):
    """The (y, z) state: faces normal to y (n_y × n_z+1) and to z (n_y+1 × n_z) with η, the
    shear rates and the heat fluxes there; the bumpy walls' slip; the tractions S = (S/N)P and
    energy fluxes Q of the four boundaries (bottom, top along z; rear, front along y) and
    their shear stresses; the nodal shear production."""

    eta_fy: Any = None
    eta_fz: Any = None
    shear_y: Any = None
    shear_z: Any = None
    heat_y: Any = None
    heat_z: Any = None
    slip: Any = None
    traction: Any = None
    flux: Any = None
    tau_boundary: Any = None
    shear_production: Any = None


class CrossSectionModel(DiscreteModel):
    """Fully developed flow in the (y, z) cross section of a channel with side walls, Eqs. (3.18)-(3.23).

    The residual of the discrete (y, z) balances of a :class:`~granulex.physics.problem.FlowProblem`."""

    name = "cross_section"
    method = "newton, bordered sparse LU (SuperLU) or ILU-GMRES, complex-step Jacobian"
    discretisation = "fv2d"
    supersedes = ("side_walls",)
    warm_start = "fully_developed_1d"  # the depth-averaged solution, extended in z, is the first guess
    krylov_threshold = 150_000  # unknowns of the sparse block above which GMRES is used

    def __init__(self, problem, ny: int, nz: int):
        self.check(problem)
        self.problem, self.ny, self.nz = problem, ny, nz
        self.hy, self.hz = problem.H / ny, problem.W / nz
        self.y = np.linspace(0.0, problem.H, ny + 1)
        self.z = np.linspace(-0.5 * problem.W, 0.5 * problem.W, nz + 1)
        self.Ly = np.full(ny + 1, self.hy)
        self.Ly[[0, -1]] *= 0.5
        self.Lz = np.full(nz + 1, self.hz)
        self.Lz[[0, -1]] *= 0.5
        self.area = np.outer(self.Ly, self.Lz)
        self.effects = self.evaluated_effects()
        # fields beyond u and ℓ, each owned by the effect that adds its equation
        self.extra_fields = {f: e for e in self.effects for f in e.fields}
        self.field_names = ("u", "lnT") + tuple(self.extra_fields)
        self.nf = len(self.field_names)
        self.front, self.rear = problem.side_walls  # z = +W/2, z = −W/2
        self.n_nodes = (ny + 1) * (nz + 1)
        self.grid = (ny, nz)
        self.boundary = np.ones((ny + 1, nz + 1), dtype=bool)  # the nodes on the four sides
        self.boundary[1:-1, 1:-1] = False

    @classmethod
    def check(cls, problem):
        super().check(problem)
        if problem.W is None:
            raise SceneError("geometry.side_wall_gap", None, "side walls: the cross-section model needs them")
        if problem.metric != "planar":
            raise SceneError("solver.model", "cross_section", "a rectilinear channel (the annulus is 1-D only)")
        if any(isinstance(w, ImposedPlane) for w in problem.walls):
            raise SceneError("solver.model", "cross_section", "the 1-D model 'fully_developed_1d' for imposed "
                                                              "planes (granulex.models.planes is 1-D)")

    @classmethod
    def default_grid(cls, points: int, problem) -> tuple:
        """``points`` intervals across H, and as many across W as keep the cells square-ish
        (even, between points and 4·points)."""
        cls.check(problem)
        nz = int(np.clip(2 * round(0.5 * points * problem.W / problem.H), points, 4 * points))
        return (points, nz)

    def warm_start_grid(self) -> tuple:
        return (2 * max(8, self.ny // 2),)

    def fields(self, z) -> dict:
        s = self.state(z)
        out = {"u": np.real(s.u), "w": np.real(s.w), "nu": np.real(s.nu)}
        out.update({f: np.real(s.fields[f]) for f in self.extra_fields})
        return out

    @staticmethod
    def common_nodes(field_fine):
        return field_fine[::2, ::2]

    def locate(self, index: int) -> str:
        i, k = np.unravel_index(index, (self.ny + 1, self.nz + 1))
        return f"y/H = {self.y[i] / self.problem.H:.2f}, z/W = {self.z[k] / self.problem.W:+.2f}"

    def kinks(self, z) -> list[str]:
        """The closures' kinks, and where a side wall's contact switches branch along it."""
        out = super().kinks(z)
        s = self.state(z)
        u, w = np.real(s.u), np.real(s.w)
        for name, wall, col in (("front", self.front, -1), ("rear", self.rear, 0)):
            for what, f in wall.switches(-u[:, col], w[:, col]).items():
                out += [f"side wall {name!r}: {what}, y/H = {self.y[j] / self.problem.H:.2f}"
                        for j in sign_changes(f)[:1]]
        return out

    def depth_average(self, f):
        return (f * self.Lz).sum(axis=1) / self.problem.W

    def summarise(self, z) -> dict:
        """Side-wall-to-side-wall averages as the 1-D profile, plus the full fields."""
        pb = self.problem
        R, s, budget = self.residual(z, parts=True)
        walls = []
        for i, name in enumerate(pb.wall_names):
            v = np.real(s.slip[i])
            w_edge = np.real(s.w[0] if i == 0 else s.w[-1])
            walls.append({"name": name, "type": pb.walls[i].name, "wall_speed_over_U": pb.wall_speeds[i],
                          "slip_over_U": -float(self.depth_average(v[None, :])[0]),
                          "stress_ratio": float(self.depth_average(np.real(pb.walls[i].stress_ratio(v, w_edge))[None, :])[0]),
                          "energy_flux": float(self.depth_average(np.real(pb.walls[i].energy_flux(v, w_edge))[None, :])[0]),
                          "averaged_over": "z"})
        u, w, nu = np.real(s.u), np.real(s.w), np.real(s.nu)
        extra = {"z_over_W": self.z / pb.W, "u_over_U_2d": u, "sqrtT_over_U_2d": w, "nu_2d": nu}
        extra.update({f"{profile_name(f)}_2d": np.real(s.fields[f]) for f in self.extra_fields})
        reports, notes = {}, []
        for eff in self.effects:
            report = eff.report(s)
            if report:
                reports[eff.name] = report
            notes += eff.validity_warnings(s)
        notes = list(dict.fromkeys(notes))
        return {"residual": float(np.max(np.abs(R))), "x_over_H": self.y / pb.H, "r_over_sigma": None,
                "u": self.depth_average(u), "w": self.depth_average(w), "nu": self.depth_average(nu),
                "P": np.full(self.ny + 1, float(np.real(s.P))), "walls": walls, "budget": budget,
                "nu_bar": float(np.sum(self.area * nu) / (pb.H * pb.W)), "extra": extra,
                "effects": reports, "warnings": notes}

    @property
    def boundary_lengths(self):
        """Lengths of the boundary faces of the boundary nodes: bottom, top (over z), rear, front (over y)."""
        return self.Lz, self.Lz, self.Ly, self.Ly

    @property
    def log_unknowns(self):
        mask = np.zeros(self.nf * self.n_nodes + 1, dtype=bool)
        mask[1::self.nf] = True  # ℓ at every node, and ln P (the last unknown)
        return mask

    def unpack(self, z):
        """(u, ℓ, ln P, then the effects' fields): the node fields as (n_y + 1, n_z + 1) arrays."""
        fields = z[:-1].reshape(self.ny + 1, self.nz + 1, self.nf)
        return (fields[..., 0], fields[..., 1], z[-1], *(fields[..., f] for f in range(2, self.nf)))

    @staticmethod
    def pack(u, lnT, lnP, *extra):
        return np.concatenate([np.stack([u, lnT, *extra], axis=-1).ravel(), np.atleast_1d(lnP)])

    # ------------------------------------------------------------------ state
    def state(self, z):
        pb = self.problem
        u, lnT, lnP, *extra = self.unpack(z)
        T, w, P = np.exp(lnT), np.exp(0.5 * lnT), np.exp(lnP)
        nu = volume_fraction(pb, P / T)
        G = pb.radial_distribution.G(nu)
        eta = pb.transport.viscosity(nu, G) * w
        kappa = pb.transport.conductivity(nu, G) * w
        s = CrossSectionState(problem=pb, model=self, u=u, T=T, w=w, P=P, nu=nu, rho=nu, n_nu=nu, G=G, eta=eta,
                              kappa=kappa, fields=dict(zip(self.extra_fields, extra)))
        # faces normal to y (ny × nz+1) and to z (ny+1 × nz)
        s.eta_fy, s.eta_fz = 0.5 * (eta[1:] + eta[:-1]), 0.5 * (eta[:, 1:] + eta[:, :-1])
        s.shear_y, s.shear_z = np.diff(u, axis=0) / self.hy, np.diff(u, axis=1) / self.hz
        s.heat_y = 0.5 * (kappa[1:] + kappa[:-1]) * np.diff(T, axis=0) / self.hy
        s.heat_z = 0.5 * (kappa[:, 1:] + kappa[:, :-1]) * np.diff(T, axis=1) / self.hz
        # walls: v = wall speed − flow speed; tractions S = (S/N) P on the flow
        wall0, wall1 = pb.walls
        v0, v1 = pb.wall_speeds[0] - u[0], pb.wall_speeds[1] - u[-1]
        s.slip = (v0, v1)
        s.traction = (wall0.stress_ratio(v0, w[0]) * P, wall1.stress_ratio(v1, w[-1]) * P,
                      self.rear.stress_ratio(-u[:, 0], w[:, 0]) * P, self.front.stress_ratio(-u[:, -1], w[:, -1]) * P)
        s.flux = (wall0.energy_flux(v0, w[0]) * P * w[0], wall1.energy_flux(v1, w[-1]) * P * w[-1],
                  self.rear.energy_flux(-u[:, 0], w[:, 0]) * P * w[:, 0],
                  self.front.energy_flux(-u[:, -1], w[:, -1]) * P * w[:, -1])
        # shear stresses on the boundaries: τ_xy(0) = −S_bottom, τ_xy(H) = S_top,
        # τ_xz(−W/2) = −S_rear, τ_xz(W/2) = S_front
        tau_b, tau_t, tau_r, tau_f = -s.traction[0], s.traction[1], -s.traction[2], s.traction[3]
        s.tau_boundary = (tau_b, tau_t, tau_r, tau_f)
        py = s.eta_fy * s.shear_y**2
        pz = s.eta_fz * s.shear_z**2
        prod_y = np.empty_like(u)
        prod_y[1:-1] = 0.5 * (py[1:] + py[:-1])
        prod_y[0] = 0.5 * (tau_b**2 / eta[0] + py[0])
        prod_y[-1] = 0.5 * (tau_t**2 / eta[-1] + py[-1])
        prod_z = np.empty_like(u)
        prod_z[:, 1:-1] = 0.5 * (pz[:, 1:] + pz[:, :-1])
        prod_z[:, 0] = 0.5 * (tau_r**2 / eta[:, 0] + pz[:, 0])
        prod_z[:, -1] = 0.5 * (tau_f**2 / eta[:, -1] + pz[:, -1])
        s.shear_production = prod_y + prod_z
        return s

    def divergence(self, face_y, face_z, bottom, top, rear, front):
        """Σ over the faces of a control volume of flux × face length (outward positive)."""
        Fy = np.concatenate([bottom[None, :], face_y, top[None, :]], axis=0)
        Fz = np.concatenate([rear[:, None], face_z, front[:, None]], axis=1)
        return np.diff(Fy, axis=0) * self.Lz[None, :] + np.diff(Fz, axis=1) * self.Ly[:, None]

    def boundary_stresses(self, boundary_flux):
        """Shear stresses τ_xy(0), τ_xy(H) along z and τ_xz(−W/2), τ_xz(W/2) along y from the
        boundary fluxes of the boundary nodes (a corner's flux is given to its bumpy wall, and
        the side-wall stress is 0 there)."""
        side = np.ones(self.ny + 1)
        side[[0, -1]] = 0.0
        return (-boundary_flux[0] / self.Lz, boundary_flux[-1] / self.Lz,
                -side * boundary_flux[:, 0] / self.Ly, side * boundary_flux[:, -1] / self.Ly)

    def residual(self, z, parts: bool = False):
        pb = self.problem
        s = self.state(z)
        extra_sources = collect_extra_sources(self, s)
        force = np.zeros_like(s.u)
        energy_terms = {}
        for eff in self.effects:
            m = eff.momentum(s)
            if m is not None:
                force = force + m
        tb, tt, tr, tf = s.tau_boundary
        R_u = self.divergence(s.eta_fy * s.shear_y, s.eta_fz * s.shear_z, tb, tt, tr, tf) + self.area * force
        for eff in self.effects:
            flux = eff.momentum_flux(s)  # the divergence of an effect's extra stress at each node
            if flux is not None:
                R_u = R_u + flux
            energy_terms.update(eff.energy(s))
        extra = [owner.equation(s, f, extra_sources[f]) for f, owner in self.extra_fields.items()]
        qb, qt, qr, qf = s.flux
        source = sum(energy_terms.values())
        R_T = self.divergence(s.heat_y, s.heat_z, -qb, qt, -qr, qf) + self.area * source
        R_nu = np.sum(self.area * s.nu) / (pb.H * pb.W) - pb.nu_bar
        res = self.pack(R_u / s.P, R_T / (s.P * s.w), R_nu, *extra)
        if not parts:
            return res
        lengths_y, lengths_z = self.Lz, self.Ly
        budget = {f"wall_flux:{pb.wall_names[0]}": np.sum(lengths_y * qb),
                  f"wall_flux:{pb.wall_names[1]}": np.sum(lengths_y * qt),
                  "side_wall_flux": np.sum(lengths_z * (qr + qf))}
        for key, arr in energy_terms.items():
            budget[key] = np.sum(self.area * arr)
        # per unit wall area of the bumpy walls, as in the depth-averaged model
        budget = {k: float(np.real(v)) / pb.W for k, v in budget.items()}
        return res, s, budget

    # ------------------------------------------------------------------ Jacobian
    def jacobian(self, z):
        """Sparse Jacobian by complex-step differentiation: 5 colours × 2 fields for the
        stencil rows, one dense evaluation for the ln P column, and the constraint row from
        the local derivative of the equation of state."""
        ny1, nz1 = self.ny + 1, self.nz + 1
        pb = self.problem
        i, k = np.meshgrid(np.arange(ny1), np.arange(nz1), indexing="ij")
        colour = ((i + 3 * k) % N_COLOURS).ravel()
        n_unknowns = z.size
        rows, cols, vals = [], [], []
        nf = self.nf
        for c in range(N_COLOURS):
            nodes = np.nonzero(colour == c)[0]
            ii, kk = np.divmod(nodes, nz1)
            for f in range(nf):
                col = nf * nodes + f
                dz = np.zeros(n_unknowns, dtype=complex)
                dz[col] = 1j * COMPLEX_STEP
                deriv = np.imag(self.residual(z + dz)) / COMPLEX_STEP
                for di, dk in STENCIL:
                    ri, rk = ii + di, kk + dk
                    ok = (ri >= 0) & (ri < ny1) & (rk >= 0) & (rk < nz1)
                    node = ri[ok] * nz1 + rk[ok]
                    for g in range(nf):
                        rows.append(nf * node + g)
                        cols.append(col[ok])
                        vals.append(deriv[nf * node + g])
        # constraint row: ∂(mean ν)/∂ℓ = (area/(HW)) ∂ν/∂ℓ, with P/T ∝ e^{−ℓ}
        u, lnT, lnP, *_ = self.unpack(z)
        p_over_T = np.exp(lnP - lnT)
        dnu_dl = np.imag(volume_fraction(pb, p_over_T * (1.0 - 1j * COMPLEX_STEP))) / COMPLEX_STEP
        rows.append(np.full(self.n_nodes, n_unknowns - 1))
        cols.append(nf * np.arange(self.n_nodes) + 1)
        vals.append((self.area * dnu_dl).ravel() / (pb.H * pb.W))
        # the dense ln P column
        dz = np.zeros(n_unknowns, dtype=complex)
        dz[-1] = 1j * COMPLEX_STEP
        rows.append(np.arange(n_unknowns))
        cols.append(np.full(n_unknowns, n_unknowns - 1))
        vals.append(np.imag(self.residual(z + dz)) / COMPLEX_STEP)
        return sparse.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                 shape=(n_unknowns, n_unknowns))

    def mass(self, z):
        """Diagonal of the transient terms (ρ du/dt, (3/2)ρ T dℓ/dt), scaled as the residual."""
        s = self.state(z)
        m = np.zeros((self.ny + 1, self.nz + 1, self.nf))  # the effects' fields are quasi-steady
        m[..., 0] = np.real(self.area * s.nu / s.P)
        m[..., 1] = np.real(1.5 * self.area * s.nu * s.w / s.P)
        return np.concatenate([m.ravel(), [0.0]])

    def linearise(self, z, shift=None):
        """A solver of J dz = rhs. The ln P unknown borders the sparse 5-point block A, so
        it is eliminated (two solves with one factorisation of A) rather than letting its
        dense row and column fill the factors. A is factorised by SuperLU, or — above
        ``krylov_threshold`` unknowns — solved by GMRES preconditioned with an incomplete LU."""
        J = self.jacobian(z).tocsc()
        if shift is not None:
            J = (J + sparse.diags(shift)).tocsc()
        A = J[:-1, :-1].tocsc()
        b = J[:-1, -1].toarray().ravel()
        c = J[-1, :-1].toarray().ravel()
        d = J[-1, -1]
        if A.shape[0] <= self.krylov_threshold:
            solve_A = splu(A, permc_spec="MMD_AT_PLUS_A").solve
        else:
            ilu = spilu(A, drop_tol=1e-6, fill_factor=30)
            M = LinearOperator(A.shape, ilu.solve)

            def solve_A(rhs):
                x, info = gmres(A, rhs, M=M, rtol=1e-11, atol=0.0, restart=60, maxiter=20)
                if info != 0:
                    raise RuntimeError(f"GMRES did not converge (info = {info})")
                return x

        x_border = solve_A(b)
        schur = d - c @ x_border

        def solve(rhs):
            x = solve_A(rhs[:-1])
            dp = (rhs[-1] - c @ x) / schur
            return np.concatenate([x - x_border * dp, [dp]])

        return solve

    # ------------------------------------------------------------------ guesses
    def initial_guess(self, seed=None):
        """From the depth-averaged 1-D solution ``seed`` = (model, z) (u, T, P as functions of
        y), extended in z; the effects' fields from their own guesses, given the seed's fields
        at the nodes' y (``base["seed"]``)."""
        model1d, z1d = seed
        fields1d = dict(zip(model1d.field_names, model1d.unpack(z1d)))
        x = model1d.x
        u = np.interp(self.y, x, fields1d["u"])[:, None] * np.ones(self.nz + 1)
        lnT = np.interp(self.y, x, fields1d["lnT"])[:, None] * np.ones(self.nz + 1)
        base = {"u": u, "lnT": lnT, "seed": {k: np.interp(self.y, x, f) for k, f in fields1d.items()}}
        extra = [owner.initial_field(self, f, base) for f, owner in self.extra_fields.items()]
        return self.pack(u, lnT, float(np.mean(fields1d["lnP"])), *extra)

    def interpolate(self, z_coarse, coarse: "CrossSectionModel"):
        from scipy.interpolate import RegularGridInterpolator

        u, lnT, lnP, *extra = coarse.unpack(z_coarse)
        pts = np.stack(np.meshgrid(self.y, self.z, indexing="ij"), axis=-1)
        out = [RegularGridInterpolator((coarse.y, coarse.z), f)(pts) for f in (u, lnT, *extra)]
        return self.pack(out[0], out[1], lnP, *out[2:])

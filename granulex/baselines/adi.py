"""The alternating-direction line iteration of the thesis, Appendix C.3, as an independent
baseline for the 2-D cross-section model (:class:`granulex.models.cross_section.CrossSectionModel`).

Equations (3.18), (3.21) in the generic forms (C.21)-(C.22)

    u_yy + u_zz + p_u u_y + q_u u_z + r_u u = s_u,   w_yy + w_zz + p_w w_y + q_w w_z + r_w w = s_w,

on the (n_y + 1) × (n_z + 1) nodes y_j = j h_y ∈ [0, H], z_i = −W/2 + i h_z (the production
grid), with the central differences (C.27)-(C.30) — read as (u_{j+1} − u_{j−1})/(2h): the
printed (C.27)-(C.28) drop the −1, which (C.31) contradicts — giving the 5-point equations
(C.31). The Robin conditions (C.23)-(C.26) ∂u/∂n = a u + b on all four sides (the printed
"z = 0" and "z = H" are the side walls z = ∓W/2) remove the virtual nodes as in (C.17):
(C.32) on the sides, (C.33) at the corners (both conditions). P is uniform (3.19);
ν = ν(P/w²) by the exact inverse of the closure's equation of state.

Splitting of the terms (as in the 1-D baseline :mod:`granulex.baselines.picard`):

* momentum ∇·(η∇u) + νFr = 0 divided by η = η̂(ν) w: p_u, q_u = ∂ ln η/∂y, ∂ ln η/∂z
  (central inside, second-order one-sided on the boundary), r_u = 0, s_u = −νFr/η.
* energy ∇·(K∇w) + η|∇u|² − γ̂ w³ = 0 with K = 2κ̂(ν) w² (κ∇T = K∇w; K/P = 2κ̂/P̃ is the
  M/F of (3.21)): p_w, q_w = ∇ ln K, r_w = −γ̂ w²/K, s_w = −η|∇u|²/K with ∇u of the previous
  iterate (central differences; on a wall the normal derivative is a u + b of that wall).
* walls (3.22)-(3.23), traction S = (S/N) P, flux Q = (Q/(N√T)) P w, all of Chapter 2 as
  ``problem.walls`` (y = 0, H) and ``problem.side_walls`` (front z = +W/2, rear z = −W/2)
  provide them: a_u = ratio·P/η with ratio = (S/N)(v)/v, the secant at the previous slip
  (b_u = −ratio·P·U_wall/η; zero on the side walls at rest); for w, dw/dn = ±(Q/(N√T))(P/K) w
  goes to a_w where the wall is a sink and to b_w (previous w) where it is a source.

The iteration, steps [1]-[10] of C.3: with every coefficient from the previous iterate,
solve all lines of constant z (along y; the z-neighbours lagged to the right side, (C.34)),
u and w, by the TDMA; adjust P (step [5]); re-evaluate the coefficients; solve all lines of
constant y (along z, (C.35)); adjust P (step [9]); repeat. Step [3] evaluates the
coefficients of line i from iterate k on lines i−1, i, i+1, i.e. the off-line neighbours are
the previous iterate's, not those of a line just solved in the same sweep: a line-Jacobi
sweep, here done for all lines at once as one block-diagonal tridiagonal system. The
printed line matrices A_{u,i} omit the −2h_y²/h_z² of the lagged z-second difference from
both A and b; the diagonal here is that of (C.31)-(C.33), −2(1 + h_y²/h_z²) + h_y² r (the
only reading whose fixed point is (C.31)).

Pressure (step [5]/[9]): the level ln P is found by Newton–Raphson so that m = ν̄, m the
trapezoidal cross-section mean of ν(P/T_{j,i}) (the production's quadrature). Newton acts on
(ν_{j,i}, ln P) together — P̃(ν) = P/T at each node and m = ν̄ — warm-started from the
previous iterate, to |P̃(ν) − P/T| ≤ 1e-13 P/T and |m − ν̄| ≤ 1e-14; the first call (and any
step leaving (0, ν_max)) uses Newton on ln P alone with the exact inversion ν(P/T) of
:func:`granulex.physics.eos.volume_fraction` at every step, kept in a bracket by bisection.

Stopping rule ("identical to those in one dimension", C.2): max-norm changes of u, w and ν
between successive iterates k → k + 1 below ε_u, ε_w, ε_ν, tested at step [10], i.e. over
the z half-sweep just made (``history`` keeps both half-sweeps). The rule tests changes,
not errors: with a contraction factor ρ near 1 the iteration error is ≈ ε/(1 − ρ), which
grows like the number of nodes (``extra["contraction"]`` is the measured ρ per double sweep).

Relaxation: none is needed for Fig. 3.2. Unlike the 1-D Picard scheme, where the source
s_w ∝ 1/w makes the w-map w ↦ C/w (derivative −1, a 2-cycle) and ω ≈ 0.3 is required, the
plain C.3 iteration (ω = 1) converges on every grid tried, (8, 20) to (64, 64) (presumably
because lagging the off-line neighbours already damps each line update, much as an
under-relaxation would). The default is therefore ω = 1; only if that run fails
is it repeated with u and w under-relaxed after each half-sweep, f ← f + ω(f* − f),
ω = 0.5 then 0.25 (ν follows from the relaxed w through P, not relaxed separately).
Measured contraction per double sweep: 0.974 (8, 20), 0.9932 (16, 40), 0.9983 (32, 80),
0.9984 (64, 64) — 1 − ρ falls about fourfold per doubling, O(h²), and so the number of
double sweeps to ε = 1e-10 rises fourfold (638, 2277, 8248, 7894); the iteration error left
at the stop, ≈ ε/(1 − ρ) ≈ 6e-8 on the finest, stays far below the discretisation error.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..core.errors import GranulexError, SceneError
from ..models.single_1d import SingleSpecies1D
from ..physics.eos import volume_fraction
from ..physics.problem import FlowProblem
from .picard import COMPLEX_STEP, BaselineResult, _as_problem, ddx, secant_ratio, tridiagonal_solve

DEFAULT_RELAX = (1.0, 0.5, 0.25)
STAGNATION_START, STAGNATION_WINDOW = 2000, 1000


@dataclass
class ADIResult(BaselineResult):
    """2-D fields (n_y + 1, n_z + 1) on the nodes: u/U, √T/U, ν, P/(ρ_s U²) (uniform);
    ``x`` = ``y`` ∈ [0, H], ``z`` ∈ [−W/2, W/2] in σ; ``I`` is ∫₀^y of the depth-averaged ν
    over H (I(H) = ν̄); ``iterations`` counts double sweeps (steps [2]-[10])."""

    y: np.ndarray = None
    z: np.ndarray = None
    W: float = 1.0
    grid: tuple = ()

    def depth_average(self, f):
        """(1/W)∫ f dz by the trapezoid rule: the side-wall-to-side-wall average."""
        f = np.asarray(f)
        hz = self.W / (f.shape[1] - 1)
        return hz * (f.sum(axis=1) - 0.5 * (f[:, 0] + f[:, -1])) / self.W

    def depth_averaged(self) -> dict:
        return {k: self.depth_average(v) for k, v in self.fields().items()}


class ADIScheme:
    """The discrete operators and line sweeps of Appendix C.3 for one :class:`FlowProblem`."""

    def __init__(self, problem: FlowProblem, ny: int, nz: int):
        if problem.W is None:
            raise SceneError("geometry.side_wall_gap", None, "side walls: the cross-section baseline needs them")
        if problem.metric != "planar":
            raise SceneError("solver.model", "cross_section", "a rectilinear channel (the annulus is 1-D only)")
        if ny < 4 or nz < 4:
            raise GranulexError(f"grid = ({ny}, {nz}): expected at least 4 intervals each way")
        self.problem, self.ny, self.nz = problem, ny, nz
        self.hy, self.hz = problem.H / ny, problem.W / nz
        self.y = np.linspace(0.0, problem.H, ny + 1)
        self.z = np.linspace(-0.5 * problem.W, 0.5 * problem.W, nz + 1)
        Ly = np.full(ny + 1, self.hy)
        Ly[[0, -1]] *= 0.5
        Lz = np.full(nz + 1, self.hz)
        Lz[[0, -1]] *= 0.5
        self.weight = np.outer(Ly, Lz) / (problem.H * problem.W)  # trapezoid weights of the mean
        self.front, self.rear = problem.side_walls  # z = +W/2, z = −W/2
        active = problem.active_effects
        self.dissipation = "inelastic_dissipation" in active
        self.body = "body_force" in active
        self._lnP = None

    # ------------------------------------------------------------------ pressure, step [5]
    def mean_nu(self, nu):
        return float(np.sum(self.weight * nu))

    def eos_and_slope(self, nu):
        """P̃(ν) and dP̃/dν (complex step) of the closure's equation of state."""
        rd, tr = self.problem.radial_distribution, self.problem.transport
        z = np.asarray(nu, dtype=float) + COMPLEX_STEP * 1j
        val = tr.pressure(z, rd.G(z))
        return np.real(val), np.imag(val) / COMPLEX_STEP

    def adjust_pressure(self, T, nu=None):
        """ln P such that the trapezoidal mean of ν(P/T) is ν̄, and the resulting ν.

        Newton–Raphson on (ν_{j,i}, ln P) together, P̃(ν) = P/T at every node and the mean
        of ν = ν̄, warm-started from the previous ν and ln P (two or three steps once the
        iteration settles); the safeguarded route (an exact inversion ν(P/T) per Newton step
        on ln P alone) is used for the first call and whenever a step leaves (0, ν_max)."""
        pb = self.problem
        nu_max = pb.radial_distribution.nu_max
        if nu is not None and self._lnP is not None:
            lnP = self._lnP
            nu = np.array(nu, dtype=float)
            for _ in range(20):
                pt, slope = self.eos_and_slope(nu)
                target = np.exp(lnP) / T
                if (np.max(np.abs(target - pt) / target) <= 1e-13
                        and abs(self.mean_nu(nu) - pb.nu_bar) <= 1e-14):
                    self._lnP = lnP
                    return lnP, nu
                base = nu + (target - pt) / slope
                lnP += (pb.nu_bar - self.mean_nu(base)) / self.mean_nu(target / slope)
                nu = nu + (np.exp(lnP) / T - pt) / slope
                if not (np.all(np.isfinite(nu)) and np.min(nu) > 0.0 and np.max(nu) < nu_max):
                    break
        return self._adjust_pressure_safeguarded(T)

    def _adjust_pressure_safeguarded(self, T):
        pb = self.problem
        lnT = np.log(T)
        if self._lnP is None:
            lnP = math.log(float(pb.transport.pressure(pb.nu_bar, pb.radial_distribution.G(pb.nu_bar)))) + \
                float(np.sum(self.weight * lnT))
        else:
            lnP = self._lnP
        lo, hi = -np.inf, np.inf
        for _ in range(200):
            pt = np.exp(lnP - lnT)
            nu = volume_fraction(pb, pt)
            f = self.mean_nu(nu) - pb.nu_bar
            if abs(f) <= 1e-14:
                break
            if f > 0:
                hi = min(hi, lnP)
            else:
                lo = max(lo, lnP)
            slope = float(np.sum(self.weight * pt / self.eos_and_slope(nu)[1]))  # dm/d ln P
            step = lnP - f / slope
            if not (lo < step < hi) or not np.isfinite(step):
                step = 0.5 * (lo + hi) if np.isfinite(lo) and np.isfinite(hi) else lnP + (1.0 if f < 0 else -1.0)
            if abs(step - lnP) <= 1e-15 * max(1.0, abs(lnP)):
                lnP = step
                break
            lnP = step
        else:
            raise GranulexError("the pressure level of step [5] was not found in 200 Newton steps")
        self._lnP = lnP
        return lnP, volume_fraction(pb, np.exp(lnP - lnT))

    # ------------------------------------------------------------------ coefficients
    def _grad(self, f):
        """(∂f/∂y, ∂f/∂z): central inside, second-order one-sided on the boundary."""
        return ddx(f, self.hy), ddx(f.T, self.hz).T

    def coefficients(self, u, w, nu, P):
        """p, q, r, s of (C.21)-(C.22) and the Robin coefficients of (C.23)-(C.26), each side
        as (a, b) with ∂f/∂n_coord = a f + b (n_coord = y or z, increasing)."""
        pb, hy, hz = self.problem, self.hy, self.hz
        rd, tr = pb.radial_distribution, pb.transport
        G = rd.G(nu)
        T = w * w
        eta = tr.viscosity(nu, G) * w
        K = 2.0 * tr.conductivity(nu, G) * T
        p_u, q_u = self._grad(np.log(eta))
        p_w, q_w = self._grad(np.log(K))
        r_u = np.zeros_like(u)
        s_u = -nu * pb.Fr / eta if self.body else np.zeros_like(u)

        # ---- u on the four sides: y = 0, y = H (bumpy, moving), z = −W/2, z = +W/2 (flat, at rest)
        U0, U1 = pb.wall_speeds
        wall0, wall1 = pb.walls
        g_b, g_t = P / eta[0], P / eta[-1]
        g_r, g_f = P / eta[:, 0], P / eta[:, -1]
        ratio_b = secant_ratio(wall0.stress_ratio, U0 - u[0], w[0])
        ratio_t = secant_ratio(wall1.stress_ratio, U1 - u[-1], w[-1])
        ratio_r = secant_ratio(self.rear.stress_ratio, -u[:, 0], w[:, 0])
        ratio_f = secant_ratio(self.front.stress_ratio, -u[:, -1], w[:, -1])
        bc_u = {"y0": (ratio_b * g_b, -ratio_b * g_b * U0), "y1": (-ratio_t * g_t, ratio_t * g_t * U1),
                "z0": (ratio_r * g_r, 0.0 * g_r), "z1": (-ratio_f * g_f, 0.0 * g_f)}

        # ---- shear production from the previous iterate: central differences, wall-normal
        # derivative from the wall condition (C.23)-(C.26)
        uy = np.empty_like(u)
        uy[1:-1] = (u[2:] - u[:-2]) / (2.0 * hy)
        uy[0] = bc_u["y0"][0] * u[0] + bc_u["y0"][1]
        uy[-1] = bc_u["y1"][0] * u[-1] + bc_u["y1"][1]
        uz = np.empty_like(u)
        uz[:, 1:-1] = (u[:, 2:] - u[:, :-2]) / (2.0 * hz)
        uz[:, 0] = bc_u["z0"][0] * u[:, 0] + bc_u["z0"][1]
        uz[:, -1] = bc_u["z1"][0] * u[:, -1] + bc_u["z1"][1]
        r_w = -tr.dissipation(nu, G, pb.e_eff) * T / K if self.dissipation else np.zeros_like(u)
        s_w = -eta * (uy**2 + uz**2) / K

        # ---- w on the four sides: dw/dn = ∓E (P/K) w (outward normal −y, +y, −z, +z); a sink
        # (E < 0) is implicit (a), a source explicit (b, previous w)
        def split(E, g, sign, w_side):
            coef = sign * E * g  # dw/d(coordinate) = coef · w
            sink = E < 0
            return np.where(sink, coef, 0.0), np.where(sink, 0.0, coef * w_side)

        E_b = np.real(wall0.energy_flux(U0 - u[0], w[0]))
        E_t = np.real(wall1.energy_flux(U1 - u[-1], w[-1]))
        E_r = np.real(self.rear.energy_flux(-u[:, 0], w[:, 0]))
        E_f = np.real(self.front.energy_flux(-u[:, -1], w[:, -1]))
        bc_w = {"y0": split(E_b, P / K[0], -1.0, w[0]), "y1": split(E_t, P / K[-1], 1.0, w[-1]),
                "z0": split(E_r, P / K[:, 0], -1.0, w[:, 0]), "z1": split(E_f, P / K[:, -1], 1.0, w[:, -1])}
        return {"u": (p_u, q_u, r_u, s_u, bc_u), "w": (p_w, q_w, r_w, s_w, bc_w)}

    def stencil(self, p, q, r, s, bc):
        """The 5-point equations (C.31)-(C.33), multiplied by h_y²: coefficients of
        f_{j−1,i}, f_{j+1,i}, f_{j,i−1}, f_{j,i+1}, f_{j,i} and the right side, with the
        virtual nodes eliminated through the wall conditions."""
        hy, hz = self.hy, self.hz
        rho = hy * hy / (hz * hz)
        cym = 1.0 - 0.5 * hy * p
        cyp = 1.0 + 0.5 * hy * p
        czm = rho * (1.0 - 0.5 * hz * q)
        czp = rho * (1.0 + 0.5 * hz * q)
        diag = -2.0 * (1.0 + rho) + hy * hy * r
        rhs = hy * hy * s
        # y = 0: f_{−1,i} = f_{1,i} − 2h_y (a f_{0,i} + b)   (C.18)
        a, b = bc["y0"]
        diag[0] -= 2.0 * hy * a * cym[0]
        rhs[0] += 2.0 * hy * b * cym[0]
        cyp[0] += cym[0]
        cym[0] = 0.0
        # y = H: f_{n+1,i} = f_{n−1,i} + 2h_y (c f_{n,i} + d)   (C.19)
        c, d = bc["y1"]
        diag[-1] += 2.0 * hy * c * cyp[-1]
        rhs[-1] -= 2.0 * hy * d * cyp[-1]
        cym[-1] += cyp[-1]
        cyp[-1] = 0.0
        # z = −W/2 and z = +W/2, the same way in z (h_y²/h_z² (2h_z) = 2h_y²/h_z of (C.33))
        a, b = bc["z0"]
        diag[:, 0] -= 2.0 * hz * a * czm[:, 0]
        rhs[:, 0] += 2.0 * hz * b * czm[:, 0]
        czp[:, 0] += czm[:, 0]
        czm[:, 0] = 0.0
        c, d = bc["z1"]
        diag[:, -1] += 2.0 * hz * c * czp[:, -1]
        rhs[:, -1] -= 2.0 * hz * d * czp[:, -1]
        czm[:, -1] += czp[:, -1]
        czp[:, -1] = 0.0
        return cym, cyp, czm, czp, diag, rhs

    # ------------------------------------------------------------------ line sweeps
    @staticmethod
    def _lines(lower, diag, upper, rhs, tdma):
        """All lines (rows of the arrays) at once: one block-diagonal tridiagonal system,
        lines uncoupled (each line's first lower and last upper entry are unused)."""
        n_lines, n = diag.shape
        lower = lower.copy()
        upper = upper.copy()
        lower[:, 0] = 0.0
        upper[:, -1] = 0.0
        x = tridiagonal_solve(lower.ravel(), diag.ravel(), upper.ravel(), rhs.ravel(), method=tdma)
        return x.reshape(n_lines, n)

    def sweep(self, f, coeffs, direction, tdma):
        """One line sweep of (C.34) (direction "y": lines of constant z) or (C.35) ("z")."""
        cym, cyp, czm, czp, diag, rhs = self.stencil(*coeffs)
        if direction == "y":  # off-line (z) neighbours from the previous iterate
            b = rhs.copy()
            b[:, 1:] -= czm[:, 1:] * f[:, :-1]
            b[:, :-1] -= czp[:, :-1] * f[:, 1:]
            return self._lines(cym.T, diag.T, cyp.T, b.T, tdma).T
        b = rhs.copy()
        b[1:] -= cym[1:] * f[:-1]
        b[:-1] -= cyp[:-1] * f[1:]
        return self._lines(czm, diag, czp, b, tdma)

    def half_step(self, u, w, nu, lnP, direction, relax, tdma):
        """Steps [3]-[5] (direction "y") or [7]-[9] ("z")."""
        c = self.coefficients(u, w, nu, math.exp(lnP))
        u_new = self.sweep(u, c["u"], direction, tdma)
        w_new = self.sweep(w, c["w"], direction, tdma)
        u_new = u + relax * (u_new - u)
        w_new = w + relax * (w_new - w)
        if not (np.all(np.isfinite(u_new)) and np.all(np.isfinite(w_new))):
            return u_new, w_new, nu, lnP, "the iterate is not finite"
        if np.min(w_new) <= 0.0:
            return u_new, w_new, nu, lnP, "the fluctuation velocity w left (0, ∞)"
        lnP_new, nu_new = self.adjust_pressure(w_new * w_new, nu)
        nu_max = self.problem.radial_distribution.nu_max
        if not (np.all(np.isfinite(nu_new)) and np.min(nu_new) > 0.0 and np.max(nu_new) < nu_max):
            return u_new, w_new, nu_new, lnP_new, f"the volume fraction left (0, {nu_max})"
        return u_new, w_new, nu_new, lnP_new, ""

    def run(self, u, w, tol, max_iter, relax, tdma):
        eps = np.asarray(tol, dtype=float)
        self._lnP = None
        lnP, nu = self.adjust_pressure(w * w)  # ν⁽⁰⁾ from the guesses (step [1])
        history = []
        for k in range(1, max_iter + 1):
            for direction in ("y", "z"):
                u_new, w_new, nu_new, lnP_new, failure = self.half_step(u, w, nu, lnP, direction, relax, tdma)
                changes = (float(np.max(np.abs(u_new - u))), float(np.max(np.abs(w_new - w))),
                           float(np.max(np.abs(nu_new - nu))))
                history.append(changes)
                if failure:
                    return u, w, nu, lnP, k, False, failure, history
                u, w, nu, lnP = u_new, w_new, nu_new, lnP_new
            if np.all(np.array(changes) <= eps):  # step [10], on the z half-sweep k → k + 1
                return u, w, nu, lnP, k, True, "converged", history
            # a cycle: the changes have stopped falling over the window (a slow contraction,
            # ρ^window ≪ 0.95, is not one)
            if k > STAGNATION_START and max(changes) > 0.95 * max(history[-2 * STAGNATION_WINDOW]):
                return u, w, nu, lnP, k, False, f"stagnated (a cycle) after {k} iterations", history
        return u, w, nu, lnP, max_iter, False, f"no convergence in {max_iter} iterations", history

    # ------------------------------------------------------------------ guesses
    def initial_guess(self):
        """The 1-D production model's simple guess (linear u, uniform T), uniform in z."""
        model = SingleSpecies1D(self.problem, self.ny)
        u, lnT, _, _ = model.unpack(model.initial_guess())
        ones = np.ones(self.nz + 1)
        return u[:, None] * ones, np.exp(0.5 * lnT)[:, None] * ones

    def interpolate(self, res: "ADIResult"):
        from scipy.interpolate import RegularGridInterpolator

        pts = np.stack(np.meshgrid(self.y, self.z, indexing="ij"), axis=-1)
        return tuple(RegularGridInterpolator((res.y, res.z), f)(pts) for f in (res.u, res.w))


def contraction(history, window: int = 20) -> float:
    """Measured contraction factor of the change per double sweep over the last ``window``."""
    z_changes = [max(h) for h in history[1::2]]
    if len(z_changes) < window + 1 or z_changes[-window - 1] <= 0:
        return float("nan")
    return float((z_changes[-1] / z_changes[-window - 1]) ** (1.0 / window))


def solve_adi(scene_or_problem, ny: int = 16, nz: int = 40, tol=1e-10, max_iter: int = 100000,
              relax: float | None = None, tdma: str = "lapack", guess=None,
              raise_on_failure: bool = False) -> ADIResult:
    """Appendix C.3 alternating-direction line iteration on (ny + 1) × (nz + 1) nodes.

    ``tol`` is ε (the same for u, w and ν) or (ε_u, ε_w, ε_ν), applied to the max-norm
    changes of step [10]. ``max_iter`` counts double sweeps. ``relax`` is the
    under-relaxation factor ω of u and w: 1 is the thesis's plain iteration; None (default)
    tries ω = 1, then 0.5 and 0.25 if a run fails (``extra["attempts"]``). ``guess`` is an
    earlier :class:`ADIResult` (interpolated) or None (linear u, uniform T and ν̄).
    Returns an :class:`ADIResult` with ``converged`` False (never silent NaN) when the
    iteration fails, or raises :class:`~granulex.errors.ConvergenceError` with
    ``raise_on_failure``. For comparison only: :func:`granulex.solve` never uses it.
    """
    t0 = time.perf_counter()
    pb = _as_problem(scene_or_problem)
    tol = (tol, tol, tol) if np.isscalar(tol) else tuple(tol)
    factors = DEFAULT_RELAX if relax is None else (relax,)
    if not all(0.0 < om <= 1.0 for om in factors):
        raise GranulexError(f"relax = {relax}: expected 0 < ω ≤ 1")
    scheme = ADIScheme(pb, ny, nz)
    u0, w0 = scheme.initial_guess() if guess is None else scheme.interpolate(guess)
    attempts = []
    for omega in factors:
        with np.errstate(all="ignore"):
            try:
                u, w, nu, lnP, its, ok, msg, hist = scheme.run(u0, w0, tol, max_iter, omega, tdma)
            except (GranulexError, FloatingPointError, np.linalg.LinAlgError, ValueError) as err:
                u, w, nu, lnP, its, ok, msg, hist = u0, w0, np.full_like(u0, pb.nu_bar), np.nan, 0, False, \
                    f"failed: {err}", []
        attempts.append({"relax": omega, "iterations": its, "message": msg})
        if ok:
            break
    P = np.full_like(u, math.exp(lnP)) if np.isfinite(lnP) else np.full_like(u, np.nan)
    nu_y = (scheme.hz * (nu.sum(axis=1) - 0.5 * (nu[:, 0] + nu[:, -1]))) / pb.W
    I = np.concatenate([[0.0], np.cumsum(0.5 * scheme.hy * (nu_y[1:] + nu_y[:-1]))]) / pb.H
    res = ADIResult(f"adi[line-Jacobi ADI, ω={omega}]", scheme.y, u, w, nu, P, I, its, ok, msg,
                    hist, time.perf_counter() - t0, ny, pb.H,
                    {"relax": omega, "attempts": attempts, "half_sweeps": len(hist),
                     "contraction": contraction(hist)},
                    y=scheme.y, z=scheme.z, W=pb.W, grid=(ny, nz))
    if raise_on_failure:
        res.raise_if_failed()
    return res

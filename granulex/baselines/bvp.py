"""The 1-D fully developed equations as a first-order boundary-value problem for
:func:`scipy.integrate.solve_bvp` (4th-order collocation with residual control and mesh
refinement): an independent check of the production finite-volume solver.

Unknowns (x from the wall at x = 0, r = r₀ + x in the annulus):

* u, the mean velocity;
* τ, the shear stress η γ̇ with γ̇ = du/dx (channel) or r d(u/r)/dr (annulus);
* T, the granular temperature;
* q = −κ dT/dx, the flux of fluctuation energy in +x;
* ln P in the annulus, where (3.31) makes it vary; in the channel P is uniform (3.24) and
  its (unknown) level ln P is a parameter of the problem;
* I, the volume-fraction integral (3.29)/(3.34), with ν = ν(P/T) from the equation of
  state (3.6) inverted exactly (:func:`granulex.physics.eos.volume_fraction`).

Equations (η = η̂(ν)√T, κ = κ̂(ν)√T, F = side-wall traction/W + ν Fr, S = the energy sources):

    u' = τ/η (+ u/r),  τ' = −F (− 2τ/r),  T' = −q/κ,  q' = S (− q/r),
    (ln P)' = ν u²/(r P) (annulus),  I' = ν r/(R̄ H),

S = τ²/η + side-wall flux and production (3.26)-(3.28) − γ̂ T^{3/2}. Boundary conditions:
τ = ∓(S/N)(v) P, q = ±(Q/(N√T)) P √T at x = 0, H (v = wall speed − u; N = P, (3.22)-(3.23)),
I(0) = 0, I(H) = ν̄. Six conditions close five ODEs plus one parameter (channel) or six ODEs
(annulus).

The Jacobian is given by complex-step differentiation of the (complex-safe) right-hand
side and boundary conditions (``jac="complex-step"``), or left to solve_bvp's forward
differences (``jac=None``). Internally the unknowns are divided by reference scales taken
from the initial guess, so that solve_bvp's relative residual test (|res|/(1 + |f|) < tol)
means the same thing for u ~ 1 and for T, τ, q ~ 1e-4..1e-2.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_bvp

from ..core.errors import GranulexError
from ..models.single_1d import SingleSpecies1D
from ..physics.eos import volume_fraction
from ..physics.problem import FlowProblem
from .picard import BaselineResult, _as_problem, ddx, has_effect, side_wall_terms, solve_picard

COMPLEX_STEP = 1e-30


class FirstOrderSystem:
    """Right-hand side and boundary conditions of the 1-D problem, in scaled unknowns."""

    def __init__(self, problem: FlowProblem):
        self.problem = problem
        self.cyl = problem.metric == "cylindrical"
        self.names = ["u", "tau", "T", "q"] + (["lnP"] if self.cyl else []) + ["I"]
        self.m = len(self.names)
        self.k = 0 if self.cyl else 1  # the channel's uniform ln P is a parameter
        self.side = has_effect(problem, "side_walls")
        self.body = has_effect(problem, "body_force")
        self.dissipation = has_effect(problem, "inelastic_dissipation")
        self.curvature = has_effect(problem, "curvature")
        self.scale = np.ones(self.m)

    # physical unknowns from the scaled ones
    def unscale(self, ys, p):
        y = ys * self.scale.reshape((-1,) + (1,) * (ys.ndim - 1))
        u, tau, T, q = y[0], y[1], y[2], y[3]
        lnP = y[4] if self.cyl else p[0] + 0.0 * u
        return u, tau, T, q, lnP, y[-1]

    def closure(self, T, lnP):
        pb = self.problem
        P = np.exp(lnP)
        w = np.sqrt(T)
        nu = volume_fraction(pb, P / T)
        G = pb.radial_distribution.G(nu)
        tr = pb.transport
        return P, w, nu, G, tr.viscosity(nu, G) * w, tr.conductivity(nu, G) * w

    def rhs(self, x, ys, p=None):
        pb = self.problem
        u, tau, T, q, lnP, I = self.unscale(ys, p)
        P, w, nu, G, eta, kappa = self.closure(T, lnP)
        r = pb.r0 + x if self.cyl else 1.0
        shear = tau / eta
        force = 0.0 * u
        source = tau * shear
        if self.side:
            side_force, side_flux, side_prod = side_wall_terms(pb, u, w, P, eta)
            force = force + side_force
            source = source + side_flux + side_prod
        if self.body:
            force = force + nu * pb.Fr
        if self.dissipation:
            source = source - pb.transport.dissipation(nu, G, pb.e_eff) * w**3
        du = shear + (u / r if self.cyl else 0.0)
        dtau = -force - (2.0 * tau / r if self.cyl else 0.0)
        dT = -q / kappa
        dq = source - (q / r if self.cyl else 0.0)
        dI = nu * r / (pb.R_bar * pb.H) + 0.0 * u
        out = [du, dtau, dT, dq]
        if self.cyl:
            out.append(nu * u**2 / (r * P) if self.curvature else 0.0 * u)
        out.append(dI)
        return np.array(out) / self.scale.reshape(-1, 1)

    def bc(self, ya, yb, p=None):
        pb = self.problem
        (U0, U1), (wall0, wall1) = pb.wall_speeds, pb.walls
        u0, tau0, T0, q0, lnP0, I0 = self.unscale(ya, p)
        u1, tau1, T1, q1, lnP1, I1 = self.unscale(yb, p)
        P0, P1 = np.exp(lnP0), np.exp(lnP1)
        w0, w1 = np.sqrt(T0), np.sqrt(T1)
        s = self.scale
        return np.array([
            (tau0 + wall0.stress_ratio(U0 - u0, w0) * P0) / s[1],
            (q0 - wall0.energy_flux(U0 - u0, w0) * P0 * w0) / s[3],
            (tau1 - wall1.stress_ratio(U1 - u1, w1) * P1) / s[1],
            (q1 + wall1.energy_flux(U1 - u1, w1) * P1 * w1) / s[3],
            I0 / s[-1],
            (I1 - pb.nu_bar) / s[-1],
        ])

    # complex-step Jacobians (every closure and wall is complex-safe)
    def rhs_jac(self, x, ys, p=None):
        m, N = ys.shape
        dfdy = np.empty((m, m, N))
        for j in range(m):
            yc = ys.astype(complex)
            yc[j] += COMPLEX_STEP * 1j
            dfdy[:, j, :] = np.imag(self.rhs(x, yc, p)) / COMPLEX_STEP
        if not self.k:
            return dfdy
        pc = p.astype(complex) + COMPLEX_STEP * 1j
        dfdp = (np.imag(self.rhs(x, ys.astype(complex), pc)) / COMPLEX_STEP)[:, None, :]
        return dfdy, dfdp

    def bc_jac(self, ya, yb, p=None):
        m = len(ya)
        dya = np.empty((m + self.k, m))
        dyb = np.empty((m + self.k, m))
        for j in range(m):
            e = np.zeros(m, dtype=complex)
            e[j] = COMPLEX_STEP * 1j
            dya[:, j] = np.imag(self.bc(ya + e, yb + 0j, p)) / COMPLEX_STEP
            dyb[:, j] = np.imag(self.bc(ya + 0j, yb + e, p)) / COMPLEX_STEP
        if not self.k:
            return dya, dyb
        dp = (np.imag(self.bc(ya + 0j, yb + 0j, p + COMPLEX_STEP * 1j)) / COMPLEX_STEP)[:, None]
        return dya, dyb, dp


@dataclass
class BVPResult(BaselineResult):
    """A :class:`BaselineResult` on solve_bvp's final mesh, plus the C¹ interpolant."""

    system: FirstOrderSystem | None = None
    sol: object = None

    def at(self, x) -> dict:
        """u, w, ν, P at the points x (in σ) from the collocation interpolant."""
        x = np.asarray(x, dtype=float)
        ys = self.sol.sol(x)
        u, tau, T, q, lnP, I = self.system.unscale(ys, self.sol.p)
        P, w, nu, *_ = self.system.closure(T, lnP)
        return {"u": u, "w": w, "nu": nu, "P": P, "tau": tau, "q": q, "I": I}


def _guess_from(system: FirstOrderSystem, x, u, w, I, P):
    """First-order unknowns on a mesh from nodal u, w, I and P (τ and q by differences)."""
    pb = system.problem
    T = w * w
    P = np.broadcast_to(P, np.shape(x)).astype(float)
    nu = volume_fraction(pb, P / T)
    G = pb.radial_distribution.G(nu)
    eta = pb.transport.viscosity(nu, G) * w
    kappa = pb.transport.conductivity(nu, G) * w
    h = x[1] - x[0]
    r = pb.r0 + x if system.cyl else 1.0
    tau = eta * (ddx(u, h) - (u / r if system.cyl else 0.0))
    q = -kappa * ddx(T, h)
    rows = [u, tau, T, q] + ([np.log(P)] if system.cyl else []) + [I]
    return np.array(rows), (np.array([]) if system.cyl else np.array([np.log(np.mean(P))]))


def solve_bvp_baseline(scene_or_problem, tol: float = 1e-8, jac: str | None = "complex-step",
                       guess="picard", nodes: int = 33, max_nodes: int = 20_000, bc_tol: float | None = None,
                       verbose: int = 0) -> BVPResult:
    """Solve the first-order system with scipy.integrate.solve_bvp.

    ``tol`` is solve_bvp's relative collocation-residual tolerance (in the scaled unknowns);
    ``jac`` "complex-step" (analytic-quality Jacobians of rhs and bc) or None (solve_bvp's
    finite differences); ``guess`` "picard" (a coarse Appendix C Picard solve on ``nodes``
    points — independent of the production solver), "simple" (linear u, uniform T and ν,
    the production model's starting point) or a :class:`BaselineResult`. Returns a
    :class:`BVPResult`; ``converged`` is solve_bvp's success flag (status 0).
    """
    t0 = time.perf_counter()
    pb = _as_problem(scene_or_problem)
    if jac not in ("complex-step", None):
        raise GranulexError(f"jac = {jac!r}: expected 'complex-step' or None")
    system = FirstOrderSystem(pb)
    if isinstance(guess, BaselineResult):
        start = guess
    elif guess == "picard":
        start = solve_picard(pb, n=nodes - 1, tol=1e-6)
        if not start.converged:
            guess = "simple"
    elif guess != "simple":
        raise GranulexError(f"guess = {guess!r}: expected 'picard', 'simple' or a BaselineResult")
    if guess == "simple":
        model = SingleSpecies1D(pb, nodes - 1)
        u, lnT, lnP, I = model.unpack(model.initial_guess())
        x = model.x
        y0, p0 = _guess_from(system, x, u, np.exp(0.5 * lnT), I, np.exp(lnP))
    else:
        x = np.linspace(0.0, pb.H, nodes)
        u, w, I, P = (np.interp(x, start.x, f) for f in (start.u, start.w, start.I, start.P))
        y0, p0 = _guess_from(system, x, u, w, I, P)
    # reference scales: the largest magnitude of each unknown in the guess
    system.scale = np.array([max(np.max(np.abs(row)), 1e-12) for row in y0])
    P_ref, T_ref = float(np.max(np.exp(p0 if not system.cyl else y0[4]))), system.scale[2]
    system.scale[1] = max(system.scale[1], 0.1 * P_ref)  # τ, q: at least a tenth of P, P√T
    system.scale[3] = max(system.scale[3], 0.1 * P_ref * np.sqrt(T_ref))
    if system.cyl:
        system.scale[4] = 1.0
    ys0 = y0 / system.scale[:, None]
    kwargs = dict(tol=tol, max_nodes=max_nodes, verbose=verbose)
    if bc_tol is not None:
        kwargs["bc_tol"] = bc_tol
    if jac == "complex-step":
        kwargs.update(fun_jac=system.rhs_jac, bc_jac=system.bc_jac)
    args = (system.rhs, system.bc, x, ys0) + ((p0,) if system.k else ())
    with np.errstate(all="ignore"):
        sol = solve_bvp(*args, **kwargs)
        u, tau, T, q, lnP, I = system.unscale(sol.y, sol.p)
        ok = bool(sol.success) and np.all(np.isfinite(sol.y)) and np.min(T) > 0
        P, w, nu, *_ = system.closure(np.where(T > 0, T, np.nan), lnP)
    msg = sol.message if ok or not sol.success else "solve_bvp returned a non-physical state"
    res = BVPResult(f"solve_bvp[{jac or 'finite-difference'}, tol={tol:g}]", sol.x, np.real(u), np.real(w),
                    np.real(nu), np.real(P), np.real(I), int(sol.niter), bool(ok), msg,
                    [float(np.max(sol.rms_residuals))] if sol.rms_residuals is not None else [],
                    time.perf_counter() - t0, len(sol.x) - 1, pb.H,
                    {"nodes": len(sol.x), "status": int(sol.status),
                     "P_level": float(np.exp(sol.p[0])) if system.k else None},
                    system, sol)
    return res

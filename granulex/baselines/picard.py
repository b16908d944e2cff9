"""The Picard iteration of the thesis, Appendix C.2, as an independent baseline.

The 1-D fully developed equations the production :class:`granulex.models.single_1d.SingleSpecies1D` solves —
the depth-averaged rectilinear channel (3.25), (3.26), (3.30) with side walls and body
force, and the annulus (3.32), (3.33), (3.35) — are written in the generic linear forms
(C.10)-(C.12)

    u'' + p_u u' + r_u u = s_u,   w'' + p_w w' + r_w w = s_w,   I'' + p_ν I' + r_ν I = s_ν,

with p, r, s evaluated from the previous iterate, on n + 1 equally spaced nodes with the
central differences (C.15)-(C.16). The Robin conditions (C.13)-(C.14) du/dy = a u + b,
dw/dy = a w + b enter through the virtual nodes (C.17)-(C.19); I has the Dirichlet values
I(0) = 0, I(H) = ν̄. Each iteration makes three tridiagonal solves (TDMA) and stops when
the max-norm changes of u, w and ν fall below ε_u, ε_w, ε_ν (the rule printed after step [5]).

How each term is split between p, r and s (the thesis leaves this to the reader):

* momentum, η u'' + η' u' (+ metric terms) + F = 0 divided by η = η̂(ν) w:
  p_u = d ln η/dy, r_u = (Σ side-wall traction)/(W η u) (a secant of the traction, which is
  odd in u), s_u = −ν Fr/η. The annulus adds p_u += 1/r, r_u −= (d ln η/dr)/r + 1/r².
* energy, d/dy(K w') + sources = 0 with K = 2κ̂(ν) w² (κ dT/dy = K dw/dy):
  p_w = d ln K/dy (+1/r), r_w = [−γ̂ w² + Σ (Q_side/(P w)) P/W]/K (dissipation and side-wall
  fluxes proportional to w, as printed in (3.26)), s_w = −(η γ̇² + side-wall production)/K.
  A side-wall flux that is a net source (positive) goes to s_w instead, from the previous w.
* volume-fraction integral, (3.30)/(3.35) with ν = (R̄H/r) I' (C.15):
  ``volume_equation="printed"`` takes p_ν = d ln(FGT)/dy (−1/r − ν u²/(P r) in the annulus),
  r_ν = s_ν = 0 (P is uniform in the channel, (3.24)); ``"expanded"`` first moves the ν'
  hidden in d(FGT)/dy to the left (chain rule), p_ν = −(T'/T)/(d ln P̃/d ln ν) (annulus:
  −1/r − u²/(r T dP̃/dν) + ...): the same equation, but ν' no longer feeds back through the
  coefficient. (Measured: slower than "printed" in the channel, 413 vs 270 iterations at
  n = 64; tolerates ω up to 0.8 in the annulus but stalls there at n ≥ 128.)
* wall conditions from the traction S = (S/N) N with N = P, (3.22)-(3.23):
  a_u = ratio P/η (+1/r), b_u = −ratio P U₀/η with ratio = (S/N)(v)/v at the previous slip;
  dw/dy = −(Q/(N√T)) (P/K) w at y = 0 goes to a_w when the wall is a sink (Q < 0) and to
  b_w (with the previous w) when it is a source: putting a source in a_w makes the linear
  w-problem indefinite (negative w after one step from the initial guess). Mirror images
  c, d at y = H.

F ≡ 1 + 1/(4G) enters only through FGT = P̃T/(4ν), P̃ = P/(ρ_s T) of the transport closure,
so any registered closure works. ν at the two end nodes, where (C.15) would need I beyond
the walls, comes from the second-order one-sided difference.

The pressure is an output here: P_j = P̃(ν_j) T_j at the nodes. With ``volume="pressure"``
the scheme instead determines ν the way the opening of Appendix C describes: after the u
and w solves, the pressure level P* is adjusted (scalar root find) until the trapezoidal
mean of ν(P*/T_j) equals ν̄, with ν(P̃) the exact inverse of the equation of state
(``eos="exact"``, Newton seeded by the fit (C.8)) or the rational fit (C.8) itself
(``eos="fit"``: within 1.5% of the exact inverse; measured 1.3e-3 in ν for Fig. 3.2).
In the annulus the shape of P(r) comes from (3.31) integrated with the previous iterate.

Pure Picard (ω = 1) does not converge for these equations: the shear-production source
J(u')²/(5Fw) of (3.26) makes the w-map w ↦ C/w (derivative −1, a 2-cycle), and the printed
I-equation feeds ν back through d(FGT)/dy with gain ν(FG)'/(FG) ≈ 1.6-3 at ν = 0.3-0.45.
So the new iterate is under-relaxed, z ← z + ω (z* − z) for u, w and I (or ν), ω =
``relax``: by default 0.3 in the channel (0.5 suffices for Figs. 3.2 and the symmetric
Couette flow but not for Fig. 3.4 or Kn = 0.75; 0.7 fails on Fig. 3.2) and 0.2 in the
annulus, where ν reaches 0.54 and the gain ≈ 6 (0.3 fails), halved on failure. A run whose
changes stop falling (a 2-cycle) is stopped early as "stagnated".
The stopping test applies to the relaxed iterates, as printed.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import solve_banded
from scipy.optimize import brentq

from ..core.errors import ConvergenceError, GranulexError
from ..io.convert import problem_from_scene
from ..models.single_1d import SingleSpecies1D
from ..physics.eos import volume_fraction
from ..physics.problem import FlowProblem

COMPLEX_STEP = 1e-30


# ------------------------------------------------------------------ linear algebra
def thomas(lower, diag, upper, rhs):
    """Tridiagonal matrix algorithm (TDMA): A x = rhs with A[j, j-1] = lower[j],
    A[j, j] = diag[j], A[j, j+1] = upper[j] (lower[0] and upper[-1] unused)."""
    n = len(diag)
    c = np.empty(n)
    d = np.empty(n)
    c[0] = upper[0] / diag[0]
    d[0] = rhs[0] / diag[0]
    for j in range(1, n):
        m = diag[j] - lower[j] * c[j - 1]
        c[j] = upper[j] / m if j < n - 1 else 0.0
        d[j] = (rhs[j] - lower[j] * d[j - 1]) / m
    x = np.empty(n)
    x[-1] = d[-1]
    for j in range(n - 2, -1, -1):
        x[j] = d[j] - c[j] * x[j + 1]
    return x


def tridiagonal_solve(lower, diag, upper, rhs, method="lapack"):
    """TDMA through LAPACK (scipy.linalg.solve_banded with (1, 1)) or :func:`thomas`."""
    if method == "thomas":
        return thomas(lower, diag, upper, rhs)
    ab = np.zeros((3, len(diag)))
    ab[0, 1:] = upper[:-1]
    ab[1] = diag
    ab[2, :-1] = lower[1:]
    return solve_banded((1, 1), ab, rhs)


def robin_system(h, p, r, s, a, b, c, d):
    """(C.16) on j = 0..n with the virtual nodes (C.18)-(C.19) eliminated:
    A00 = −2 + h²r₀ − 2ha(1 − hp₀/2), Ann = −2 + h²r_n + 2hc(1 + hp_n/2)."""
    lower = 1.0 - 0.5 * h * p
    upper = 1.0 + 0.5 * h * p
    diag = -2.0 + h * h * r
    rhs = h * h * s
    diag = diag.copy()
    rhs = rhs.copy()
    diag[0] -= 2.0 * h * a * lower[0]
    rhs[0] += 2.0 * h * b * lower[0]
    up0 = upper[0] + lower[0]
    diag[-1] += 2.0 * h * c * upper[-1]
    rhs[-1] -= 2.0 * h * d * upper[-1]
    lown = lower[-1] + upper[-1]
    upper = upper.copy()
    lower = lower.copy()
    upper[0] = up0
    lower[-1] = lown
    return lower, diag, upper, rhs


def dirichlet_system(h, p, r, s, left, right):
    """(C.16) on the interior nodes j = 1..n−1 with I₀, I_n known (the A_ν of C.2)."""
    lower = (1.0 - 0.5 * h * p)[1:-1]
    upper = (1.0 + 0.5 * h * p)[1:-1]
    diag = (-2.0 + h * h * r)[1:-1]
    rhs = (h * h * s)[1:-1].copy()
    rhs[0] -= lower[0] * left
    rhs[-1] -= upper[-1] * right
    return lower, diag, upper, rhs


def ddx(f, h):
    """Central differences inside, second-order one-sided differences at the ends."""
    d = np.empty_like(f)
    d[1:-1] = (f[2:] - f[:-2]) / (2.0 * h)
    d[0] = (-3.0 * f[0] + 4.0 * f[1] - f[2]) / (2.0 * h)
    d[-1] = (3.0 * f[-1] - 4.0 * f[-2] + f[-3]) / (2.0 * h)
    return d


# ------------------------------------------------------------------ physics shared by the baselines
def secant_ratio(fn, v, w):
    """fn(v, w)/v for a function odd in v, with its slope at v = 0 where |v| is tiny."""
    v = np.asarray(v, dtype=float)
    w = np.asarray(w, dtype=float)
    tiny = np.abs(v) < 1e-12
    safe = np.where(tiny, 1.0, v)
    ratio = np.real(fn(safe, w)) / safe
    if np.any(tiny):
        slope = np.imag(fn(COMPLEX_STEP * 1j + 0.0 * v, w + 0j)) / COMPLEX_STEP
        ratio = np.where(tiny, slope, ratio)
    return ratio


def side_wall_terms(problem: FlowProblem, u, w, P, eta):
    """Depth-averaged side-wall traction sum (τ⁺ − τ⁻)/W, flux Σq/W and shear production of
    (3.25)-(3.28), as the production :class:`granulex.physics.dry_effects.SideWalls` defines them."""
    W = problem.W
    front, rear = (wall.stress_ratio(-u, w) * P for wall in problem.side_walls)
    force = (front + rear) / W
    flux = sum(wall.energy_flux(-u, w) for wall in problem.side_walls) * P * w / W
    production = ((front + rear) ** 2 / 12.0 + (front - rear) ** 2 / 4.0) / eta
    return force, flux, production


def has_effect(problem: FlowProblem, name: str) -> bool:
    return name in problem.active_effects


def pressure_slope(problem: FlowProblem, nu):
    """dP̃/dν of the equation of state P̃(ν) = P/(ρ_s T), by complex step."""
    rd, tr = problem.radial_distribution, problem.transport
    z = np.asarray(nu, dtype=float) + COMPLEX_STEP * 1j
    return np.imag(tr.pressure(z, rd.G(z))) / COMPLEX_STEP


def nu_from_eos(problem: FlowProblem, p_over_T, eos: str):
    if eos == "exact":
        return volume_fraction(problem, p_over_T)
    if eos == "fit":  # Appendix C (C.8) as the transport closure provides it
        return np.asarray(problem.transport.seed_volume_fraction(p_over_T, problem.radial_distribution.nu_max),
                          dtype=float)
    raise GranulexError(f"eos = {eos!r}: expected 'exact' or 'fit'")


# ------------------------------------------------------------------ result
@dataclass
class BaselineResult:
    """Profiles on the nodes, dimensionless like the production solver (σ, U, ρ_s)."""

    method: str
    x: np.ndarray  # x/σ from the wall at x = 0
    u: np.ndarray  # u/U
    w: np.ndarray  # √T/U
    nu: np.ndarray
    P: np.ndarray  # P/(ρ_s U²)
    I: np.ndarray
    iterations: int
    converged: bool
    message: str = ""
    history: list = field(default_factory=list)
    wall_time_s: float = 0.0
    n: int = 0
    H: float = 1.0
    extra: dict = field(default_factory=dict)

    @property
    def x_over_H(self):
        return self.x / self.H

    def fields(self) -> dict:
        return {"u": self.u, "w": self.w, "nu": self.nu}

    def raise_if_failed(self):
        if not self.converged:
            norms = [max(h) if isinstance(h, tuple) else float(h) for h in self.history]
            raise ConvergenceError(f"{self.method}: {self.message}", norms)
        return self


def _as_problem(obj) -> FlowProblem:
    return obj if isinstance(obj, FlowProblem) else problem_from_scene(obj)


# ------------------------------------------------------------------ the scheme
class PicardScheme:
    """The discrete operators of Appendix C.2 for one :class:`FlowProblem` on ``n`` intervals."""

    def __init__(self, problem: FlowProblem, n: int, volume="integral", volume_equation="printed", eos="exact"):
        if n < 4:
            raise GranulexError(f"n = {n}: expected at least 4 intervals")
        if volume not in ("integral", "pressure"):
            raise GranulexError(f"volume = {volume!r}: expected 'integral' or 'pressure'")
        if volume_equation not in ("printed", "expanded"):
            raise GranulexError(f"volume_equation = {volume_equation!r}: expected 'printed' or 'expanded'")
        self.problem = problem
        self.n = n
        self.h = problem.H / n
        self.x = np.linspace(0.0, problem.H, n + 1)
        self.cyl = problem.metric == "cylindrical"
        self.r = problem.r0 + self.x if self.cyl else np.ones(n + 1)
        self.lam = problem.R_bar * problem.H / self.r  # ν = λ I' (C.15; λ = H in the channel)
        self.volume = volume
        self.volume_equation = volume_equation
        self.eos = eos
        self.side = has_effect(problem, "side_walls")
        self.body = has_effect(problem, "body_force")
        self.dissipation = has_effect(problem, "inelastic_dissipation")
        self.curvature = has_effect(problem, "curvature")

    # ν from I (C.15), one-sided at the end nodes
    def nu_from_I(self, I):
        return self.lam * ddx(I, self.h)

    def trapezoid_mean(self, nu):
        pb = self.problem
        weight = nu * self.r / (pb.R_bar * pb.H)
        return float(np.sum(0.5 * self.h * (weight[1:] + weight[:-1])))

    def cumulative_I(self, nu):
        pb = self.problem
        weight = nu * self.r / (pb.R_bar * pb.H)
        return np.concatenate([[0.0], np.cumsum(0.5 * self.h * (weight[1:] + weight[:-1]))])

    def coefficients(self, u, w, nu):
        pb, h, r = self.problem, self.h, self.r
        rd, tr = pb.radial_distribution, pb.transport
        G = rd.G(nu)
        Pt = tr.pressure(nu, G)
        T = w * w
        P = Pt * T
        eta = tr.viscosity(nu, G) * w
        K = 2.0 * tr.conductivity(nu, G) * T
        dln_eta = ddx(np.log(eta), h)
        dlnK = ddx(np.log(K), h)
        U0, U1 = pb.wall_speeds
        wall0, wall1 = pb.walls

        # ---- momentum (3.25)/(3.32)
        p_u = dln_eta.copy()
        r_u = np.zeros_like(u)
        s_u = np.zeros_like(u)
        if self.cyl:
            p_u += 1.0 / r
            r_u -= dln_eta / r + 1.0 / r**2
        side_prod = 0.0
        side_flux_coef = 0.0
        if self.side:
            coef = sum(secant_ratio(wall.stress_ratio, -u, w) for wall in pb.side_walls)  # τ = −coef·u·P
            r_u -= coef * P / (pb.W * eta)
            _, flux, side_prod = side_wall_terms(pb, u, w, P, eta)
            side_flux_coef = flux / w
        if self.body:
            s_u -= nu * pb.Fr / eta
        ratio0 = secant_ratio(wall0.stress_ratio, np.array([U0 - u[0]]), np.array([w[0]]))[0]
        ratio1 = secant_ratio(wall1.stress_ratio, np.array([U1 - u[-1]]), np.array([w[-1]]))[0]
        a_u = ratio0 * P[0] / eta[0]
        b_u = -ratio0 * P[0] * U0 / eta[0]
        c_u = -ratio1 * P[-1] / eta[-1]
        d_u = ratio1 * P[-1] * U1 / eta[-1]
        if self.cyl:
            a_u += 1.0 / r[0]
            c_u += 1.0 / r[-1]

        # ---- energy (3.26)/(3.33): shear rate of the previous iterate, walls from (C.13a)/(C.14a)
        du = np.empty_like(u)
        du[1:-1] = (u[2:] - u[:-2]) / (2.0 * h)
        du[0] = a_u * u[0] + b_u
        du[-1] = c_u * u[-1] + d_u
        shear = du - u / r if self.cyl else du
        p_w = dlnK + (1.0 / r if self.cyl else 0.0)
        r_w = np.zeros_like(u)
        if self.dissipation:
            r_w -= tr.dissipation(nu, G, pb.e_eff) * T / K
        # a flux Q = (Q/(N√T)) P w is a sink (∝ w, in r or a) where it is negative and a source
        # (in s or b, from the previous w) where it is positive
        side_sink = np.minimum(side_flux_coef, 0.0)
        r_w = r_w + side_sink / K
        s_w = -(eta * shear**2 + side_prod + (side_flux_coef - side_sink) * w) / K
        E0 = float(wall0.energy_flux(U0 - u[0], w[0]))
        E1 = float(wall1.energy_flux(U1 - u[-1], w[-1]))
        g0, g1 = P[0] / K[0], P[-1] / K[-1]  # dw/dy = ∓(Q/(N√T)) (P/K) w at y = 0, H (3.23)
        a_w, b_w = (-E0 * g0, 0.0) if E0 < 0 else (0.0, -E0 * g0 * w[0])
        c_w, d_w = (E1 * g1, 0.0) if E1 < 0 else (0.0, E1 * g1 * w[-1])

        # ---- volume-fraction integral (3.30)/(3.35)
        if self.volume_equation == "printed":
            p_I = ddx(np.log(Pt * T / nu), h)  # d ln(FGT)/dy, FGT = P̃T/(4ν)
            if self.cyl:
                p_I = p_I - 1.0 / r - nu * u**2 / (P * r)
        else:
            slope = pressure_slope(pb, nu)
            dlnT = ddx(np.log(T), h)
            p_I = Pt / (nu * slope) * dlnT
            if self.cyl:
                p_I = p_I - 1.0 / r - u**2 / (r * T * slope)
        zeros = np.zeros_like(u)
        return dict(u=(p_u, r_u, s_u, a_u, b_u, c_u, d_u), w=(p_w, r_w, s_w, a_w, b_w, c_w, d_w),
                    I=(p_I, zeros, zeros), P=P)

    def pressure_volume_fraction(self, u, w, nu_prev, P_prev):
        """Opening of Appendix C: the pressure level for which mean ν(P/T) = ν̄."""
        pb, h = self.problem, self.h
        T = w * w
        if self.cyl:  # shape of P(r) from (3.31) with the previous iterate
            g = nu_prev * u**2 / (self.r * P_prev)
            shape = np.exp(np.concatenate([[0.0], np.cumsum(0.5 * h * (g[1:] + g[:-1]))]))
        else:
            shape = np.ones_like(T)
        nu_max = pb.radial_distribution.nu_max
        pt_max = float(np.real(pb.transport.pressure(0.999 * nu_max, pb.radial_distribution.G(0.999 * nu_max))))

        def mismatch(lnP0):
            nu = nu_from_eos(pb, math.exp(lnP0) * shape / T, self.eos)
            return self.trapezoid_mean(nu) - pb.nu_bar

        hi_limit = math.log(pt_max * np.min(T / shape))  # ν < 0.999 ν_max everywhere
        guess = getattr(self, "_lnP0", None)
        if guess is None or not guess < hi_limit:
            lo, hi = math.log(1e-8 * np.min(T)), hi_limit
        else:  # bracket the root near the previous level, widening as needed
            lo, hi, step = guess - 0.05, min(guess + 0.05, hi_limit), 0.05
            while mismatch(lo) > 0:
                step *= 2
                lo = guess - step
            while hi < hi_limit and mismatch(hi) < 0:
                step *= 2
                hi = min(guess + step, hi_limit)
        lnP0 = brentq(mismatch, lo, hi, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=200)
        self._lnP0 = lnP0
        P = math.exp(lnP0) * shape
        return nu_from_eos(pb, P / T, self.eos), P

    def run(self, u, w, I, tol, max_iter, relax, tdma):
        pb = self.problem
        eps_u, eps_w, eps_nu = tol
        nu = self.nu_from_I(I) if self.volume == "integral" else None
        if nu is None:
            P0 = np.full_like(u, pb.transport.pressure(pb.nu_bar, pb.radial_distribution.G(pb.nu_bar))) * w**2
            nu, P = self.pressure_volume_fraction(u, w, np.full_like(u, pb.nu_bar), P0)
        else:
            P = None
        nu_max = pb.radial_distribution.nu_max
        history = []
        for k in range(1, max_iter + 1):
            c = self.coefficients(u, w, nu)
            u_new = tridiagonal_solve(*robin_system(self.h, *c["u"]), method=tdma)
            w_new = tridiagonal_solve(*robin_system(self.h, *c["w"]), method=tdma)
            u_new = u + relax * (u_new - u)
            w_new = w + relax * (w_new - w)
            if self.volume == "integral":
                interior = tridiagonal_solve(*dirichlet_system(self.h, *c["I"], 0.0, pb.nu_bar), method=tdma)
                I_new = np.concatenate([[0.0], interior, [pb.nu_bar]])
                I_new = I + relax * (I_new - I)
                nu_new = self.nu_from_I(I_new)
            else:
                if not (np.all(np.isfinite(w_new)) and np.min(w_new) > 0):
                    return u_new, w_new, nu, I, P, k, False, "w left (0, ∞)", history
                nu_star, P = self.pressure_volume_fraction(u_new, w_new, nu, c["P"])
                nu_new = nu + relax * (nu_star - nu)
                I_new = self.cumulative_I(nu_new)
            changes = (float(np.max(np.abs(u_new - u))), float(np.max(np.abs(w_new - w))),
                       float(np.max(np.abs(nu_new - nu))))
            history.append(changes)
            u, w, I, nu = u_new, w_new, I_new, nu_new
            if not all(np.isfinite(changes)) or not np.all(np.isfinite(u)):
                return u, w, nu, I, P, k, False, "the iterate is not finite", history
            if np.min(w) <= 0.0:
                return u, w, nu, I, P, k, False, "the fluctuation velocity w left (0, ∞)", history
            if np.min(nu) <= 0.0 or np.max(nu) >= nu_max:
                return u, w, nu, I, P, k, False, f"the volume fraction left (0, {nu_max})", history
            if changes[0] <= eps_u and changes[1] <= eps_w and changes[2] <= eps_nu:
                return u, w, nu, I, P, k, True, "converged", history
            if k > STAGNATION_START and max(changes) > 0.5 * max(history[-STAGNATION_WINDOW]):
                return u, w, nu, I, P, k, False, f"stagnated (a cycle) after {k} iterations", history
        return u, w, nu, I, P, max_iter, False, f"no convergence in {max_iter} iterations", history


DEFAULT_RELAX = {"planar": (0.3, 0.15, 0.075), "cylindrical": (0.2, 0.1, 0.05)}
STAGNATION_START, STAGNATION_WINDOW = 1000, 500


def solve_picard(scene_or_problem, n: int = 128, tol=1e-10, max_iter: int = 20000, relax: float | None = None,
                 volume: str = "integral", volume_equation: str = "printed", eos: str = "exact",
                 tdma: str = "lapack", guess=None, raise_on_failure: bool = False) -> BaselineResult:
    """Appendix C.2 Picard iteration on n + 1 equally spaced nodes.

    ``tol`` is ε (the same for u, w and ν) or a tuple (ε_u, ε_w, ε_ν). ``relax`` is the
    under-relaxation factor ω: 1 is the thesis's plain iteration, which does not converge
    for these equations. With ``relax=None`` (default) ω = 0.3 in the channel and 0.2 in
    the annulus (where ν exceeds 0.5 and the printed I-equation's feedback gain
    ν(FG)'/(FG) reaches ≈ 6); if that run fails, it is restarted from the same guess with ω
    halved, twice at most (``extra["attempts"]`` records each try). ``guess`` is an earlier
    :class:`BaselineResult` (interpolated) or None (the production model's initial guess:
    linear u, uniform T and ν). ``volume``, ``volume_equation`` and ``eos`` select how ν is
    found (module docstring). Returns a :class:`BaselineResult` with ``converged`` False
    (never silent NaN) when the iteration fails, or raises
    :class:`~granulex.errors.ConvergenceError` with ``raise_on_failure``.
    """
    t0 = time.perf_counter()
    pb = _as_problem(scene_or_problem)
    tol = (tol, tol, tol) if np.isscalar(tol) else tuple(tol)
    factors = DEFAULT_RELAX[pb.metric] if relax is None else (relax,)
    if not all(0.0 < om <= 1.0 for om in factors):
        raise GranulexError(f"relax = {relax}: expected 0 < ω ≤ 1")
    scheme = PicardScheme(pb, n, volume, volume_equation, eos)
    if guess is None:
        model = SingleSpecies1D(pb, n)
        u0, lnT, _, I0 = model.unpack(model.initial_guess())
        u0, w0, I0 = u0.copy(), np.exp(0.5 * lnT), I0.copy()
    else:
        xg = guess.x
        u0, w0, I0 = (np.interp(scheme.x, xg, f) for f in (guess.u, guess.w, guess.I))
    attempts = []
    for omega in factors:
        scheme._lnP0 = None
        with np.errstate(all="ignore"):
            u, w, nu, I, P, its, ok, msg, hist = scheme.run(u0, w0, I0, tol, max_iter, omega, tdma)
            if P is None:
                rd, tr = pb.radial_distribution, pb.transport
                P = tr.pressure(nu, rd.G(nu)) * w**2
        attempts.append({"relax": omega, "iterations": its, "message": msg})
        if ok:
            break
    method = f"picard[{volume}/{volume_equation if volume == 'integral' else eos}, ω={omega}]"
    res = BaselineResult(method, scheme.x, u, w, nu, np.asarray(P, dtype=float), I, its, ok, msg, hist,
                         time.perf_counter() - t0, n, pb.H, {"relax": omega, "attempts": attempts})
    if raise_on_failure:
        res.raise_if_failed()
    return res

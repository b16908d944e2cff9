"""Symbolic derivation of §2.1 (smooth bumpy boundaries), Eqs. (2.10)-(2.25) of the thesis.

Every ``*_derived`` function computes its result from the previous step with sympy; every
``*_published`` function is our reconstruction of the printed equation from the extracted
text (garbled by PDF extraction).  :mod:`granulex.symbolic.report` compares the two.

Notation (thesis §2.1): ``a = v·k``; C = −(ξ i + ζ k + z j), so g·k = ζ + a; Dᵢⱼ = eᵢ·D̂·eⱼ with
(e₁, e₂, e₃) = (i, k, j); D̂ is deviatoric, so D₁₁ + D₂₂ + D₃₃ = 0.

Ordering used for (2.16)-(2.25) (bookkeeping parameter λ = ε^{1/4}):
    t·k (= sin k for cylinders)       → λ·(t·k)       sin k = O(δ), δ = O(ε^{1/4})
    g = σu'/√T,  ḡ = σ̄u'/√T          → λ²·g, λ²·ḡ     O(ε^{1/2})
    cos k − 1                         → λ²(cos k − 1)   O(δ²)
    v/√(2T), cos k, B                 → O(1)
Terms of O(λ⁴) = O(ε) are dropped.  For ψ, φ the truncation is applied to ψ, φ themselves; for M
and D it is applied to the integrands k_t ψ, k_N ψ and φ (the tangential component carries an
extra t·k).  The k-integrals are then done exactly (no expansion of θ), which is why θ csc θ −
cos θ appears.  For Q, 1 − e_w = O(ε) and terms of Q beyond O(ε) are dropped.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import sympy as sp

from .bump_geometry import as_geometry
from .gaussian import T, a, full_moment, integrate_gaussian  # noqa: F401  (a, T re-exported)

# ---------------------------------------------------------------------------------------------
# symbols
# ---------------------------------------------------------------------------------------------
xi, zeta, z = sp.symbols("xi zeta z", real=True)
D11, D22, D33, D12, D13, D23 = sp.symbols("D11 D22 D33 D12 D13 D23", real=True)
eta1, eta2, eta3 = sp.symbols("eta1 eta2 eta3", real=True)
B, sigma, sigma_bar = sp.symbols("B sigma sigma_bar", positive=True)
v = sp.Symbol("v", real=True)                 # slip speed |v|, v = v t
theta = sp.Symbol("theta", positive=True)     # maximum contact angle, sin θ = (d + s)/(d + σ)
k = sp.Symbol("k", real=True)                 # contact angle
e_w = sp.Symbol("e_w", positive=True)         # wall restitution
rho, chi = sp.symbols("rho chi", positive=True)
g = sp.Symbol("g", real=True)                 # σ u'/√T
gbar = sp.Symbol("gbar", real=True)           # σ̄ u'/√T
tk = sp.Symbol("tau", real=True)              # t·k  (sin k for cylinders, sin k cos φ for spheres)
ck = sp.Symbol("c", real=True)                # N·k = cos k
lam = sp.Symbol("lambda", positive=True)      # ordering parameter λ = ε^{1/4}
u = sp.Symbol("u", positive=True)             # v/√T
w = sp.Symbol("w", positive=True)             # √T
s_th = sp.Symbol("sin_theta", positive=True)  # sin θ (code generation)

SQ2PI = sp.sqrt(2 / sp.pi)
X = a / sp.sqrt(2 * T)                        # (v·k)/√(2T)
Y = v / sp.sqrt(2 * T)                        # v/√(2T)
_half = sp.Rational(1, 2)


# ---------------------------------------------------------------------------------------------
# (2.10)-(2.11): integrands
# ---------------------------------------------------------------------------------------------
def _Lambda_vector_form():
    """Λ of Eq. (2.9) from the vector form, with C = −(ξ, ζ, z) in the basis (i, k, j)."""
    C = sp.Matrix([-xi, -zeta, -z])
    Dh = sp.Matrix([[D11, D12, D13], [D12, D22, D23], [D13, D23, D33]])
    eta = sp.Matrix([eta1, eta2, eta3])
    return 1 + (eta.T * C)[0] - SQ2PI * sigma * B / T ** sp.Rational(3, 2) * (C.T * Dh * C)[0]


def _gk_vector_form():
    """g·k = (−C + v)·k with k = e₂."""
    C = sp.Matrix([-xi, -zeta, -z])
    return -C[1] + a


def integrand_2_10_derived():
    """Integrand of ψ (without the Gaussian), from (2.7) and (2.9): (g·k)² Λ / (T (2πT)^{3/2})."""
    return sp.expand(_gk_vector_form() ** 2 * _Lambda_vector_form()) / (T * (2 * sp.pi * T) ** sp.Rational(3, 2))


def integrand_2_11_derived():
    """Integrand of φ (without the Gaussian), from (2.8) and (2.9)."""
    return sp.expand(_gk_vector_form() ** 3 * _Lambda_vector_form()) / (T ** sp.Rational(3, 2) * (2 * sp.pi * T) ** sp.Rational(3, 2))


def _printed_bracket():
    quad = D11 * xi**2 + D22 * zeta**2 + D33 * z**2 + 2 * D12 * xi * zeta + 2 * D13 * xi * z + 2 * D23 * zeta * z
    return 1 - SQ2PI * sigma * B / T ** sp.Rational(3, 2) * quad - eta1 * xi - eta2 * zeta - eta3 * z


def integrand_2_10_published():
    return (zeta**2 + 2 * a * zeta + a**2) * _printed_bracket() / (T * (2 * sp.pi * T) ** sp.Rational(3, 2))


def integrand_2_11_published():
    return ((zeta**3 + 3 * a * zeta**2 + 3 * a**2 * zeta + a**3) * _printed_bracket()
            / (T ** sp.Rational(3, 2) * (2 * sp.pi * T) ** sp.Rational(3, 2)))


# ---------------------------------------------------------------------------------------------
# (2.12)-(2.13): ψ(k), φ(k)
# ---------------------------------------------------------------------------------------------
def _integrate_over_C(integrand, deviatoric=True):
    res = integrate_gaussian(integrand, zeta, -a, (xi, z))
    if deviatoric:
        res = res.subs(D33, -D11 - D22)
    return sp.expand(res)


@lru_cache(maxsize=None)
def psi_derived(deviatoric: bool = True) -> sp.Expr:
    """ψ(k) of (2.12), integrated from (2.10) with the derived Gaussian moments.

    With ``deviatoric=True`` the trace-free condition D₃₃ = −D₁₁ − D₂₂ is imposed (D̂ is the
    deviatoric part of D); the D₁₁, D₃₃ terms then cancel, as in the printed result.
    """
    return _integrate_over_C(integrand_2_10_derived(), deviatoric)


@lru_cache(maxsize=None)
def phi_derived(deviatoric: bool = True) -> sp.Expr:
    """φ(k) of (2.13), integrated from (2.11)."""
    return _integrate_over_C(integrand_2_11_derived(), deviatoric)


def psi_published() -> sp.Expr:
    """(2.12) as printed (reconstructed)."""
    E, ex = 1 + sp.erf(X), sp.exp(-X**2)
    return ((a**2 / (2 * T) + _half) * E + X * ex / sp.sqrt(sp.pi)
            - sp.sqrt(2) * eta2 * sp.sqrt(T) * (X * E + ex / sp.sqrt(sp.pi))
            - 1 / sp.sqrt(2 * sp.pi) * B * sigma * D22 / sp.sqrt(T) * E)


def phi_published() -> sp.Expr:
    """(2.13) as printed (reconstructed)."""
    E, ex = 1 + sp.erf(X), sp.exp(-X**2)
    return (a / sp.sqrt(T) * (a**2 / (2 * T) + sp.Rational(3, 2)) * E + SQ2PI * (a**2 / (2 * T) + 1) * ex
            - 6 / sp.sqrt(sp.pi) * B * sigma * D22 / sp.sqrt(T) * (X * E + ex / sp.sqrt(sp.pi))
            - 3 * eta2 * sp.sqrt(T) * ((a**2 / (2 * T) + _half) * E + X * ex / sp.sqrt(sp.pi)))


def split_terms(expr) -> dict:
    """Split ψ or φ into its Maxwellian, η₂ and D₂₂ parts."""
    ex = sp.expand(expr)
    p_eta, p_D = ex.coeff(eta2), ex.coeff(D22)
    rest = sp.expand(ex - eta2 * p_eta - D22 * p_D)
    return {"maxwellian": rest, "eta2": eta2 * p_eta, "D22": D22 * p_D}


# ---------------------------------------------------------------------------------------------
# ordering and truncation
# ---------------------------------------------------------------------------------------------
_SCALE = {tk: lam * tk, g: lam**2 * g, gbar: lam**2 * gbar}


def truncate(expr, order: int = 4, scaled: bool = False) -> sp.Expr:
    """Drop terms of O(λ^order) (λ = ε^{1/4}) from an expression in τ = t·k, c, g, ḡ.

    With ``scaled=False`` the expression is first scaled (τ → λτ, g → λ²g, ḡ → λ²ḡ); with
    ``scaled=True`` it already holds λ.  λ is set to 1 in the result.
    """
    e = expr if scaled else expr.subs(_SCALE, simultaneous=True)
    e = sp.expand(e)
    if e.is_polynomial(lam):
        p = sp.Poly(e, lam)
        out = sum(cf * lam**m[0] for m, cf in p.terms() if m[0] < order)
    else:
        out = sp.series(e, lam, 0, order).removeO()
    return sp.expand(sp.sympify(out).subs(lam, 1))


def _scaled_substitution():
    """Substitutions (2.14)-(2.15) with λ bookkeeping: a = v τ, η₂ = (σ̄u'/T) τ (c − 1), D₂₂ = u' τ c."""
    up = g * sp.sqrt(T) / sigma                   # u' from g = σu'/√T
    return {a: v * lam * tk,
            eta2: (lam**2 * gbar / sp.sqrt(T)) * (lam * tk) * (lam**2 * (ck - 1)),  # σ̄u'/T = ḡ/√T
            D22: (lam**2 * up) * (lam * tk) * ck}


def _series_in_lambda(expr, order):
    e = expr.subs(_scaled_substitution(), simultaneous=True)
    terms = [sp.diff(e, lam, n).subs(lam, 0) / sp.factorial(n) for n in range(order)]
    return sp.expand(sp.simplify(sum(terms)))


@lru_cache(maxsize=None)
def psi_expanded_derived(order: int = 4) -> sp.Expr:
    """(2.16): ψ with (2.14)-(2.15) and a = v·k = v τ substituted, truncated at O(λ^order)."""
    return _series_in_lambda(psi_derived(), order)


@lru_cache(maxsize=None)
def phi_expanded_derived(order: int = 4) -> sp.Expr:
    """(2.17)."""
    return _series_in_lambda(phi_derived(), order)


def psi_expanded_published() -> sp.Expr:
    """(2.16) as printed, with sin k → τ (= t·k) and cos k → c."""
    return (_half + 2 / sp.sqrt(sp.pi) * Y * tk + v**2 / (2 * T) * tk**2
            - sp.Rational(2, 3) / sp.sqrt(sp.pi) * Y**3 * tk**3 - 1 / sp.sqrt(2 * sp.pi) * B * g * tk * ck)


def phi_expanded_published() -> sp.Expr:
    """(2.17) as printed."""
    return (SQ2PI + 3 / sp.sqrt(2) * Y * tk + 3 * SQ2PI * v**2 / (2 * T) * tk**2
            - sp.sqrt(2) * Y**3 * tk**3 - 6 / sp.pi * B * g * tk * ck)


# ---------------------------------------------------------------------------------------------
# integrals over the contact surface
# ---------------------------------------------------------------------------------------------
def _surface_integral(poly, geometry):
    """∫ poly(τ, c) over the contact surface of one bump of ``geometry`` (a name or a
    :class:`~granulex.symbolic.bump_geometry.BumpGeometry`)."""
    geo = as_geometry(geometry)
    p = sp.Poly(sp.expand(poly), tk, ck)
    return sp.expand(sum(cf * geo.surface_monomial(*m, theta, k) for m, cf in p.terms()))


def _normalisation(geometry):
    """σ̄α (cylinders, = 1/(2 sin θ)) or n_A σ̄² (spheres, = 1/(π sin²θ): caps tile the wall)."""
    return as_geometry(geometry).normalisation(theta)


@lru_cache(maxsize=None)
def wall_moments(geometry: str = "cylinders", order: int = 4) -> dict:
    """M_t = M·t, M_N = M·N and D from (2.5)-(2.6) with the truncated ψ, φ of (2.16)-(2.17).

    ``geometry="spheres"`` integrates over spherical caps of half-angle θ instead of arcs (the
    randomly placed spheres of (2.24)-(2.25); n_A π σ̄² sin²θ = 1 so that the projected caps
    cover the wall, which reduces to the flat wall as θ → 0).
    """
    psi = psi_expanded_derived(order)
    phi = phi_expanded_derived(order)
    nrm = _normalisation(geometry)
    pre_M = (1 + e_w) * rho * chi * T * nrm
    pre_D = _half * (1 - e_w**2) * rho * chi * T ** sp.Rational(3, 2) * nrm
    return {
        "M_t": pre_M * _surface_integral(truncate(tk * psi, order), geometry),
        "M_N": pre_M * _surface_integral(truncate(ck * psi, order), geometry),
        "D": pre_D * _surface_integral(truncate(phi, order), geometry),
    }


@lru_cache(maxsize=None)
def neglected_tangential_stress(geometry: str = "cylinders") -> sp.Expr:
    """The O(ε) part of M_t dropped in (2.18): from the τ³ and σu' terms of ψ."""
    psi5 = psi_expanded_derived(5)
    nrm = _normalisation(geometry)
    pre_M = (1 + e_w) * rho * chi * T * nrm
    full = truncate(tk * psi5, 5) - truncate(tk * psi5, 4)
    return sp.simplify(pre_M * _surface_integral(full, geometry))


def _N(geometry="cylinders"):
    return wall_moments(geometry)["M_N"]


def m_published():
    """(2.18): (M_t, M_N)."""
    pre = _half * (1 + e_w) * rho * chi * T
    return (pre * SQ2PI * v / sp.sqrt(T) * (theta / sp.sin(theta) - sp.cos(theta)),
            pre * (1 + v**2 / (3 * T) * sp.sin(theta) ** 2))


def d_published():
    """(2.19)."""
    A = theta / sp.sin(theta) - sp.cos(theta)
    return (_half * (1 - e_w**2) * rho * chi * T ** sp.Rational(3, 2) * SQ2PI
            * (theta / sp.sin(theta) + sp.Rational(3, 4) * A * v**2 / T))


@lru_cache(maxsize=None)
def stress_ratio_derived(geometry: str = "cylinders") -> sp.Expr:
    """(2.20) / (2.24): S/N = M_t / M_N."""
    m = wall_moments(geometry)
    return sp.simplify(m["M_t"] / m["M_N"])


def stress_ratio_published() -> sp.Expr:
    """(2.20)."""
    return (SQ2PI * (theta / sp.sin(theta) - sp.cos(theta)) * v / sp.sqrt(T)
            / (1 + v**2 / (3 * T) * sp.sin(theta) ** 2))


@lru_cache(maxsize=None)
def flux_exact(geometry: str = "cylinders") -> sp.Expr:
    """Q = M·v − D with the M and D of (2.18)-(2.19) (v = v t)."""
    m = wall_moments(geometry)
    return sp.expand(m["M_t"] * v - m["D"])


def _delta_order(coeff) -> int:
    """Leading power of θ (θ = O(δ) = O(λ)) in a θ-dependent coefficient."""
    if not coeff.has(theta):
        return 0
    lt = sp.series(coeff, theta, 0, 8).removeO()
    return min(m[0] for m in sp.Poly(sp.expand(lt), theta).monoms())


@lru_cache(maxsize=None)
def flux_split(geometry: str = "cylinders") -> tuple:
    """Q = M·v − D split into kept (order ≤ ε) and dropped terms, with 1 − e_w = O(ε).

    Returns (kept, dropped, orders) where orders maps each dropped term to its order in λ.
    """
    eps_e = sp.Symbol("epsilon_e", positive=True)            # 1 − e_w
    pre = _half * (1 + e_w) * rho * chi * T ** sp.Rational(3, 2)
    br = sp.expand(sp.simplify(flux_exact(geometry) / pre).subs(e_w, 1 - eps_e))
    kept, dropped, orders = sp.S.Zero, sp.S.Zero, {}
    p = sp.Poly(br, eps_e, v)
    for (de, dv), cf in p.terms():
        term = cf * eps_e**de * v**dv
        order = 4 * de + _delta_order(cf)
        if order <= 4:
            kept += term
        else:
            dropped += term
            orders[term.subs(eps_e, 1 - e_w)] = order
    back = {eps_e: 1 - e_w}
    return sp.simplify(pre * kept.subs(back)), sp.simplify(pre * dropped.subs(back)), orders


def flux_derived(geometry: str = "cylinders") -> sp.Expr:
    """(2.21): Q truncated at O(ε)."""
    return flux_split(geometry)[0]


def flux_published() -> sp.Expr:
    """(2.21)."""
    return (_half * (1 + e_w) * rho * chi * T ** sp.Rational(3, 2) * SQ2PI
            * ((theta / sp.sin(theta) - sp.cos(theta)) * v**2 / T - theta / sp.sin(theta) * (1 - e_w)))


@lru_cache(maxsize=None)
def flux_ratio_derived(geometry: str = "cylinders") -> sp.Expr:
    """Q/(N√T)."""
    return sp.simplify(flux_derived(geometry) / (_N(geometry) * sp.sqrt(T)))


def in_u(expr):
    """Rewrite in u = v/√T (T drops out of the ratios)."""
    return sp.simplify(expr.subs(v, u * sp.sqrt(T)))


@lru_cache(maxsize=None)
def max_stress_ratio_derived(geometry: str = "cylinders") -> tuple:
    """(2.22): (u*, (S/N)(u*)) from d(S/N)/du = 0, u = v/√T > 0."""
    sn = in_u(stress_ratio_derived(geometry))
    crit = [r for r in sp.solve(sp.diff(sn, u), u) if r.subs(sp.sin(theta), s_th).is_positive]
    if len(crit) != 1:
        raise RuntimeError(f"expected one positive stationary point, got {crit}")
    ustar = sp.simplify(crit[0])
    curvature = sp.simplify(sp.diff(sn, u, 2).subs(u, ustar))
    return ustar, sp.simplify(sn.subs(u, ustar)), curvature


def max_stress_ratio_published():
    A = theta / sp.sin(theta) - sp.cos(theta)
    return sp.sqrt(3) / sp.sin(theta), sp.sqrt(3 / (2 * sp.pi)) * A / sp.sin(theta)


@lru_cache(maxsize=None)
def flux_limit_derived(geometry: str = "cylinders", elastic: bool = True):
    """(2.23): lim_{v→∞} Q/(N√T)."""
    q = in_u(flux_ratio_derived(geometry))
    if elastic:
        q = q.subs(e_w, 1)
    return sp.simplify(sp.limit(q, u, sp.oo))


def flux_limit_published():
    return 3 * SQ2PI * (theta / sp.sin(theta) - sp.cos(theta)) / sp.sin(theta) ** 2


# ---------------------------------------------------------------------------------------------
# (2.24)-(2.25): walls of randomly placed spheres
# ---------------------------------------------------------------------------------------------
def sphere_stress_ratio_published() -> sp.Expr:
    """(2.24), read as √(2/π)·(2/3)(2/(1 + cos θ) − cos θ) (v/√T)/(1 + ¼ sin²θ v²/T)."""
    c = sp.cos(theta)
    return SQ2PI * sp.Rational(2, 3) * (2 / (1 + c) - c) * u / (1 + sp.sin(theta) ** 2 * u**2 / 4)


def sphere_flux_ratio_published(factor=None) -> sp.Expr:
    """(2.25) in u = v/√T; ``factor`` defaults to the printed 2/√π (the margin note: √(2/π))."""
    f = 2 / sp.sqrt(sp.pi) if factor is None else factor
    c = sp.cos(theta)
    return (sphere_stress_ratio_published() * u
            - f * (2 / (1 + c)) / (1 + sp.sin(theta) ** 2 * u**2 / 4) * (1 - e_w))


def zero_slip_flux_ratio_exact(geometry: str = "cylinders") -> sp.Expr:
    """Q/(N√T) at v = 0 and u' = 0 with NO expansion: ψ = ½ and φ = √(2/π) exactly there.

    Q/(N√T) = −(1 − e_w) √(2/π) ⟨1⟩/⟨cos k⟩, ⟨·⟩ the integral over the contact arc or cap.
    """
    assert sp.simplify(psi_derived().subs({a: 0, eta2: 0, D22: 0}) - _half) == 0
    assert sp.simplify(phi_derived().subs({a: 0, eta2: 0, D22: 0}) - SQ2PI) == 0
    one = _surface_integral(sp.S.One, geometry)
    cos_ = _surface_integral(ck, geometry)
    nrm = _normalisation(geometry)
    N = (1 + e_w) * rho * chi * T * nrm * _half * cos_
    D = _half * (1 - e_w**2) * rho * chi * T ** sp.Rational(3, 2) * nrm * SQ2PI * one
    return sp.simplify(-D / (N * sp.sqrt(T)))


def numeric_wall_average(geometry: str, theta_value: float, u_value: float, restitution: float,
                         n_k: int = 64, n_phi: int = 64) -> dict:
    """S/N and Q/(N√T) by quadrature of the *un-expanded* Maxwellian ψ, φ (u' = 0) over the arc
    or cap, T = 1.  Independent of the λ-truncation; used to check (2.20)-(2.25) numerically.
    """
    import numpy as np

    psi0 = sp.lambdify(a, split_terms(psi_derived())["maxwellian"].subs(T, 1), ["scipy", "numpy"])
    phi0 = sp.lambdify(a, split_terms(phi_derived())["maxwellian"].subs(T, 1), ["scipy", "numpy"])
    xg, wg = np.polynomial.legendre.leggauss(n_k)
    if geometry == "cylinders":
        kk = theta_value * xg
        wk = theta_value * wg
        tau, c, meas = np.sin(kk), np.cos(kk), wk
    else:
        kk = 0.5 * theta_value * (xg + 1)
        wk = 0.5 * theta_value * wg
        ph = 2 * np.pi * np.arange(n_phi) / n_phi
        K, P = np.meshgrid(kk, ph, indexing="ij")
        tau, c = np.sin(K) * np.cos(P), np.cos(K)
        meas = (wk * np.sin(kk))[:, None] * (2 * np.pi / n_phi) * np.ones_like(P)
    ps, ph_ = psi0(u_value * tau), phi0(u_value * tau)
    mt = (1 + restitution) * np.sum(meas * tau * ps)
    mn = (1 + restitution) * np.sum(meas * c * ps)
    d = 0.5 * (1 - restitution**2) * np.sum(meas * ph_)
    return {"stress_ratio": mt / mn, "energy_flux": (mt * u_value - d) / mn}


# ---------------------------------------------------------------------------------------------
# code generation
# ---------------------------------------------------------------------------------------------
def _to_kernel_vars(expr):
    """Express in (v, w = √T, sin θ, e_w)."""
    e = expr.subs(T, w**2).subs(theta, sp.asin(s_th))
    return sp.simplify(e)


@lru_cache(maxsize=None)
def normal_factor_expression(geometry="cylinders"):
    """(arguments, N/(½ρχT)) in (v, w, sin θ, e_w), from the derived M·N."""
    nf = _to_kernel_vars(sp.simplify(_N(geometry) / (_half * rho * chi * T)))
    return (v, w, s_th, e_w), nf


@lru_cache(maxsize=None)
def bumpy_kernel_expressions(geometry="cylinders") -> dict:
    """name → (argument symbols, sympy expression) for the kernels of ``geometry``: S/N and
    Q/(N√T) ((2.20)-(2.21) for cylinders, (2.24)-(2.25) for spheres), their v- and
    w-derivatives, and N/(½ρχT) (the normal part of (2.18) for cylinders)."""
    sn = _to_kernel_vars(stress_ratio_derived(geometry))
    qn = _to_kernel_vars(flux_ratio_derived(geometry))
    a3, a4 = (v, w, s_th), (v, w, s_th, e_w)
    return {
        "stress_ratio": (a3, sn),
        "stress_ratio_dv": (a3, sp.diff(sn, v)),
        "stress_ratio_dw": (a3, sp.diff(sn, w)),
        "energy_flux": (a4, qn),
        "energy_flux_dv": (a4, sp.diff(qn, v)),
        "energy_flux_dw": (a4, sp.diff(qn, w)),
        "normal_stress_factor": normal_factor_expression(geometry),
    }


class KernelFile(NamedTuple):
    """A generated kernel module: its file name (in geometries/_generated/), the header lines
    naming its inputs, its module docstring, and kernel name → docstring (citing the thesis)
    for the kernels of :func:`bumpy_kernel_expressions` it holds, in file order."""

    file: str
    inputs: tuple[str, ...]
    title: str
    docs: dict


def _kernel_docs(stress_ratio: str, energy_flux: str, **more: str) -> dict:
    """The docstrings of S/N, Q/(N√T) and their derivatives (and of ``more`` kernels)."""
    return {"stress_ratio": stress_ratio, "stress_ratio_dv": "∂(S/N)/∂v", "stress_ratio_dw": "∂(S/N)/∂w, w = √T",
            "energy_flux": energy_flux, "energy_flux_dv": "∂(Q/(N√T))/∂v",
            "energy_flux_dw": "∂(Q/(N√T))/∂w, w = √T", **more}


# N/(½ρχT) of the cylinders is written out in geometries/walls.py (the normal part of (2.18));
# the sphere wall takes it from its kernel file.
KERNEL_FILES = {
    "cylinders": KernelFile(
        "bumpy_kernels.py",
        ("S/N = stress_ratio_derived('cylinders') and Q/(N√T) = flux_ratio_derived('cylinders'),",
         "  i.e. (2.20) and (2.21)/(2.18) re-derived from (2.1)-(2.4), truncated at O(ε);"),
        "Bumpy frictionless wall kernels (thesis §2.1): v slip, w = √T, sin θ, e_w.",
        _kernel_docs("S/N of Eq. (2.20)", "Q/(N√T) of Eqs. (2.18), (2.21)")),
    "spheres": KernelFile(
        "sphere_kernels.py",
        ("S/N = stress_ratio_derived('spheres'), Q/(N√T) = flux_ratio_derived('spheres') and",
         "  N/(½ρχT) = normal_factor_expression('spheres'), i.e. (2.24) and (2.25) (with the √(2/π) of",
         "  the margin note) re-derived from (2.1)-(2.4) over spherical caps, truncated at O(ε);"),
        "Random-sphere wall kernels (thesis §2.1, Eqs. (2.24)-(2.25)): v slip, w = √T, sin θ, e_w.",
        _kernel_docs("S/N of Eq. (2.24)", "Q/(N√T) of Eq. (2.25), with the √(2/π) of the margin note",
                     normal_stress_factor="N/(½ρχT), N = M·N of Eq. (2.5) over the caps (its growth with slip "
                                          "is the denominator of (2.24)-(2.25))")),
}


def generate_bumpy_kernels(geometry: str = "cylinders") -> str:
    """Python source (numpy) of the kernel file :data:`KERNEL_FILES` [``geometry``]: S/N and
    Q/(N√T) of the bumpy frictionless wall ((2.20)-(2.21) for cylinders, (2.24)-(2.25) for
    spheres) with their v- and w-derivatives, and the other kernels the file lists."""
    from sympy.printing.numpy import NumPyPrinter

    spec = KERNEL_FILES[geometry]
    exprs = bumpy_kernel_expressions(geometry)
    names = {v: "v", w: "w", s_th: "sin_theta", e_w: "restitution"}
    lines = ["# generated by granulex.symbolic.bumpy.generate_bumpy_kernels — do not edit",
             f"# sympy {sp.__version__}",
             f"# inputs: {spec.inputs[0]}",
             *(f"# {line}" for line in spec.inputs[1:]),
             "#   regenerate with: python -m granulex.symbolic.generate",
             f'"""{spec.title}"""',
             "", "import numpy", ""]
    for name, doc in spec.docs.items():
        args, expr = exprs[name]
        printer = NumPyPrinter({"fully_qualified_modules": True})
        ren = {sym: sp.Symbol(names[sym]) for sym in args}
        reps, (body,) = sp.cse([expr.subs(ren, simultaneous=True)], symbols=sp.numbered_symbols("x_"))
        lines.append("")
        lines.append(f"def {name}({', '.join(names[s] for s in args)}):")
        lines.append(f'    """{doc}."""')
        for lhs, rhs in reps:
            lines.append(f"    {lhs} = {printer.doprint(rhs)}")
        lines.append(f"    return {printer.doprint(body)}")
        lines.append("")
    return "\n".join(lines)

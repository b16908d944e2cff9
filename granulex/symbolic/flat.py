"""Symbolic derivation of §2.2 (disks, or planar flows of spheres, at a flat frictional wall),
Eqs. (2.38)-(2.59) and Appendix B (B.1)-(B.8) of the thesis.

Every ``*_derived`` function computes its result with sympy from Walton's impact model
(2.35)-(2.37) and the kinematics (2.26)-(2.27); every ``*_published`` function is our
reconstruction of the printed equation from the extracted text (garbled by PDF extraction).
:func:`granulex.symbolic.flat_report.report` compares the two, equation by equation, and
:mod:`granulex.symbolic.flat_figures` draws Figs. 2.5, 2.6, B.1 and B.2 (both import this module).

Conventions (thesis §2.2): n is the wall normal pointing into the flow, t the tangent,
x = C·t, y = C·n (a particle hits the wall iff y ≤ 0), g0 = g₀·t the mean contact slip,
g = g₀ + C (no spin fluctuation), s = sgn(g·t).  f(C) = n X(x) Y(y) with X Maxwellian of
temperature Txx; ρ = m n.  r = g0/√(2Txx), a = µ̄0/√(2Txx), γ = µ̄0 √(Tyy/Txx)/√2, and
µ̄0 = (mσ²/(4I) + 1)(1 + e)µ/(1 + β0); I = mσ²/8 (disks) or mσ²/10 (spheres).

The x-integrals are done exactly (antiderivatives of ξᵏe^{−ξ²} from ``sympy.integrate``) over the
sticking interval |r + ξ| ≤ −a y and the two sliding half-lines.  The y-integral is a linear
functional: the twin-δ distribution is a substitution, and for the Maxwellian and Weibull
distributions y = λt turns every yⁿ erf(r ± a y) and yⁿ e^{−(r ± a y)²} into Ierf(r; n', ±aλ) and
Iexp(r; n', ±aλ) of :mod:`granulex.symbolic.flat_integrals` (λ and n' derived from Y).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from .flat_integrals import NUMERIC_MODULES, IerfF, IexpF, closed_form_substitution

# ---------------------------------------------------------------------------------------------
# symbols
# ---------------------------------------------------------------------------------------------
m, sigma, I_ = sp.symbols("m sigma I", positive=True)
e = sp.Symbol("e", positive=True)              # normal restitution
mu = sp.Symbol("mu", positive=True)            # friction coefficient
beta0 = sp.Symbol("beta0", real=True)          # tangential restitution, −1 ≤ β0 ≤ 1
mub = sp.Symbol("mubar0", positive=True)       # µ̄0
rho, chi, nd = sp.symbols("rho chi n", positive=True)
Txx, Tyy = sp.symbols("T_xx T_yy", positive=True)
g0 = sp.Symbol("g0", real=True)
r = sp.Symbol("r", real=True)                  # g0/√(2Txx)
a = sp.Symbol("a", positive=True)              # µ̄0/√(2Txx)
gamma = sp.Symbol("gamma", positive=True)      # µ̄0 √(Tyy/Txx)/√2
x = sp.Symbol("x", real=True)                  # C·t
y = sp.Symbol("y", negative=True)              # C·n (≤ 0 for a collision)
gt, gn = sp.symbols("g_t g_n", real=True)      # g·t, g·n before the collision
sg = sp.Symbol("s", real=True)                 # sgn(g·t), s² = 1
Jt, Jn = sp.symbols("J_t J_n", real=True)
xi = sp.Symbol("xi", real=True)                # x/√(2Txx)
tt = sp.Symbol("t", negative=True)             # y/λ

K = m * sigma**2 / (4 * I_) + 1                # mσ²/(4I) + 1
INERTIA = {"disks": m * sigma**2 / 8, "spheres": m * sigma**2 / 10}
DISTRIBUTIONS = ("twin_delta", "maxwellian", "weibull")
_S2 = sp.sqrt(2)
_SPI = sp.sqrt(sp.pi)
_half = sp.Rational(1, 2)
_quarter = sp.Rational(1, 4)


def mubar0_published(body: str | None = None) -> sp.Expr:
    """µ̄0 ≡ (mσ²/(4I) + 1)(1 + e)µ/(1 + β0); ``body`` = "disks" or "spheres" substitutes I."""
    expr = K * (1 + e) * mu / (1 + beta0)
    return expr if body is None else sp.simplify(expr.subs(I_, INERTIA[body]))


def mubar0_body_published(body: str) -> sp.Expr:
    """The printed special cases: 3(1 + e)µ/(1 + β0) (disks), 7(1 + e)µ/(2(1 + β0)) (spheres)."""
    return {"disks": 3 * (1 + e) * mu / (1 + beta0), "spheres": 7 * (1 + e) * mu / (2 * (1 + beta0))}[body]


# ---------------------------------------------------------------------------------------------
# (2.26)-(2.41): impulses and energy
# ---------------------------------------------------------------------------------------------
_n3 = sp.Matrix([0, 1, 0])
_t3 = sp.Matrix([1, 0, 0])


def _delta_g(J):
    """Change of the contact velocity g = c − (σ/2)ω×n caused by the impulse J, from
    m(c' − c) = J (2.26) and I(ω' − ω) = −(σ/2) n×J (2.27)."""
    d_omega = -(sigma / 2) / I_ * _n3.cross(J)
    return J / m - (sigma / 2) * d_omega.cross(_n3)


@lru_cache(maxsize=None)
def impulses_derived() -> dict:
    """Solve Walton's model for J: sticking (2.35)+(2.36) and sliding (2.35)+(2.37).

    Returns J⁽¹⁾, J⁽²⁾ as (J·t, J·n) in terms of g·t, g·n (s = sgn(g·t)) and the µ̄0 implied by
    the sticking criterion |J⁽¹⁾·t| ≤ µ|J⁽¹⁾·n|.
    """
    J = sp.Matrix([Jt, Jn, 0])
    g = sp.Matrix([gt, gn, 0])
    gp = g + _delta_g(J)
    stick = sp.solve([gp.dot(_n3) + e * gn, gp.dot(_t3) + beta0 * gt], [Jt, Jn], dict=True)[0]
    # sliding: J·s = −µ J·n with s = sgn(g·t) t
    slide = sp.solve([gp.dot(_n3) + e * gn, sg * Jt + mu * Jn], [Jt, Jn], dict=True)[0]
    J1 = (sp.simplify(stick[Jt]), sp.simplify(stick[Jn]))
    J2 = (_sign_power(sp.simplify(slide[Jt])), sp.simplify(slide[Jn]))
    # |J1·t| ≤ µ|J1·n|  ⇔  |g·t| ≤ µ̄0 |g·n| with µ̄0 = µ (J1·n/g·n)/(J1·t/g·t)
    mub_derived = sp.simplify(mu * (J1[1] / gn) / (J1[0] / gt))
    return {"J1": J1, "J2": J2, "mubar0": mub_derived}


def _sign_power(expr):
    """Reduce powers of s = sgn(g·t) ∈ {−1, 1}: s^k → s^(k mod 2)."""
    return sp.expand(expr.replace(lambda z: z.is_Pow and z.base == sg and z.exp.is_integer,
                                  lambda z: sg ** int(z.exp % 2)))


def impulses_published() -> dict:
    """(2.38) J⁽¹⁾ = −m(1+e)[(n·g)n + (µ/µ̄0)(t·g)t]; (2.39) J⁽²⁾ = −m(1+e)(n·g)(n − µs)."""
    J1 = (-m * (1 + e) * mu / mub * gt, -m * (1 + e) * gn)
    J2 = (m * (1 + e) * gn * mu * sg, -m * (1 + e) * gn)
    return {"J1": J1, "J2": J2}


def _sub_mub(expr):
    return expr.subs(mub, mubar0_published())


@lru_cache(maxsize=None)
def energy_derived() -> dict:
    """ΔK from K = ½m c² + ½Iω² (checked against the general form of (2.28)), and
    q = ΔK − g0·J (from Q = −g0·M − D, (2.29)-(2.31)), checked against (2.34); then
    q⁽¹⁾, q⁽²⁾ by substituting J⁽¹⁾, J⁽²⁾ with g = (g0 + x, y)."""
    ct, cn, w = sp.symbols("c_t c_n omega", real=True)
    c = sp.Matrix([ct, cn, 0])
    om = sp.Matrix([0, 0, w])
    J = sp.Matrix([Jt, Jn, 0])
    d_omega = -(sigma / 2) / I_ * _n3.cross(J)
    cp, omp = c + J / m, om + d_omega
    dK = sp.expand(m / 2 * (cp.dot(cp) - c.dot(c)) + I_ / 2 * (omp.dot(omp) - om.dot(om)))
    g = c - (sigma / 2) * om.cross(_n3)
    nxJ = _n3.cross(J)
    general = g.dot(J) + J.dot(J) / (2 * m) + sigma**2 / (8 * I_) * nxJ.dot(nxJ)      # (2.28), any I
    check_228 = sp.simplify(dK - general)
    disk_228 = sp.simplify((general - (g.dot(J) + J.dot(J) / (2 * m) + nxJ.dot(nxJ) / m)).subs(I_, INERTIA["disks"]))
    # with ω = ⟨ω⟩: g = g0 t + C, C = (x, y); g_t = c_t + σω/2 (ω×n = −ω t)
    sub = {ct: g0 + x - sigma * w / 2, cn: y}
    q = sp.expand(dK.subs(sub) - g0 * Jt)
    C = sp.Matrix([x, y, 0])
    check_234 = sp.simplify(q - (C.dot(J) + J.dot(J) / (2 * m) + sigma**2 / (8 * I_) * nxJ.dot(nxJ)))
    imp = impulses_derived()
    gs = {gt: g0 + x, gn: y}
    q1 = sp.factor(q.subs({Jt: imp["J1"][0].subs(gs), Jn: imp["J1"][1].subs(gs)}))
    q2 = sp.expand(q.subs({Jt: imp["J2"][0].subs(gs), Jn: imp["J2"][1].subs(gs)}))
    q2 = _sign_power(q2)
    return {"dK_minus_2_28": check_228, "disk_2_28": disk_228, "q_minus_2_34": check_234, "q": q, "q1": q1, "q2": q2}


def q1_published():
    """(2.40) q⁽¹⁾ = −½m(1+e){(1−e)y² + (µ/µ̄0)(g0 + x)[(1−β0)x − (1+β0)g0]}."""
    return -_half * m * (1 + e) * ((1 - e) * y**2 + mu / mub * (g0 + x) * ((1 - beta0) * x - (1 + beta0) * g0))


def q2_published(sign_corrected: bool = False):
    """(2.41) q⁽²⁾ = −½m(1+e){[(1−e) − µµ̄0(1+β0)]y² + 2µ y x} as printed; with
    ``sign_corrected`` the last term is −2µ s y x, s = sgn(g·t) (what the derivation gives)."""
    last = -2 * mu * sg * y * x if sign_corrected else 2 * mu * y * x
    return -_half * m * (1 + e) * (((1 - e) - mu * mub * (1 + beta0)) * y**2 + last)


# ---------------------------------------------------------------------------------------------
# (2.42)-(2.44): averages over X(x), then integrands in y
# ---------------------------------------------------------------------------------------------
_S = sp.sqrt(2 * Txx)
_E = sp.Function("E_")   # E_(c) ≡ erf(r + c y)
_G = sp.Function("G_")   # G_(c) ≡ exp(−(r + c y)²)


@lru_cache(maxsize=None)
def _antiderivative(k: int):
    """F_k(ξ) = ∫ ξᵏ e^{−ξ²}/√π dξ and its limits at ±∞.

    k = 0, 1 with ``sympy.integrate``/``sympy.limit``; k ≥ 2 by parts,
    F_k = −ξ^{k−1}e^{−ξ²}/(2√π) + ½(k − 1)F_{k−2}, checked by differentiation."""
    if k < 2:
        F = sp.integrate(xi**k * sp.exp(-xi**2) / _SPI, xi)
        return F, sp.limit(F, xi, sp.oo), sp.limit(F, xi, -sp.oo)
    Fm2, Pm2, Mm2 = _antiderivative(k - 2)
    F = -xi ** (k - 1) * sp.exp(-xi**2) / (2 * _SPI) + sp.Rational(k - 1, 2) * Fm2
    assert sp.expand(sp.diff(F, xi) - xi**k * sp.exp(-xi**2) / _SPI) == 0
    # the boundary term ξ^{k−1}e^{−ξ²} vanishes at ±∞
    return F, sp.Rational(k - 1, 2) * Pm2, sp.Rational(k - 1, 2) * Mm2


def _integrate_xi(poly, lo, hi):
    """∫_lo^hi poly(ξ) e^{−ξ²}/√π dξ, poly a polynomial in ξ; lo, hi may be ±∞."""
    total = sp.S.Zero
    for (k,), coef in sp.Poly(sp.expand(poly), xi).terms():
        F, Fp, Fm = _antiderivative(k)
        up = Fp if hi is sp.oo else F.subs(xi, hi)
        dn = Fm if lo is -sp.oo else F.subs(xi, lo)
        total += coef * (up - dn)
    return total


def _x_average(pieces):
    """Σ ∫ ψ X(x) dx over the pieces [(ψ(x), ξ_lo, ξ_hi)], X Maxwellian (Txx), x = √(2Txx) ξ,
    g0 = √(2Txx) r."""
    out = sp.S.Zero
    for expr, lo, hi in pieces:
        out += _integrate_xi(sp.expand(expr.subs({x: _S * xi, g0: _S * r})), lo, hi)
    return out


def _tokens(expr):
    """Rewrite erf(±r + c y) and exp(−(±r + c y)²) with y-free placeholders E_(c), G_(c)."""
    def erf_rule(arg):
        if not arg.has(y):
            return sp.erf(arg)
        p = sp.Poly(sp.expand(arg), y)
        c1, c0 = (p.all_coeffs() + [0])[:2] if p.degree() == 1 else (None, None)
        if c0 == r:
            return _E(c1)
        if c0 == -r:
            return -_E(-c1)
        raise ValueError(f"unexpected erf argument {arg}")

    def exp_rule(arg):
        if not arg.has(y):
            return sp.exp(arg)
        p = sp.Poly(sp.expand(arg), y)
        p2, p1, p0 = p.all_coeffs()
        c1 = -p1 / (2 * r)
        if sp.expand(p0 + r**2) != 0 or sp.cancel(p2 + c1**2) != 0:
            raise ValueError(f"unexpected exponent {arg}")
        return _G(sp.cancel(c1))

    return sp.expand(expr.replace(sp.erf, erf_rule).replace(sp.exp, exp_rule))


def _untokens(expr):
    """Inverse of :func:`_tokens`."""
    return expr.replace(_E, lambda c: sp.erf(r + c * y)).replace(_G, lambda c: sp.exp(-(r + c * y) ** 2))


def _sticking_pieces(stick, plus, minus):
    """Sticking for |r + ξ| ≤ −a y, i.e. ξ ∈ [a y − r, −a y − r]; sliding with s = +1 above, −1 below."""
    lo, hi = a * y - r, -a * y - r
    return [(stick, lo, hi), (plus, hi, sp.oo), (minus, -sp.oo, lo)]


@lru_cache(maxsize=None)
def integrands_derived() -> dict:
    """y-integrands h(y) of N, S, Q (N = ∫_{−∞}^0 h_N Y dy, …) from Θ[ψ] = −χ∫∫ ψ f (C·n) dC."""
    imp = impulses_derived()
    gs = {gt: g0 + x, gn: y}
    J1t, J1n = (_sub_mub_inverse(v.subs(gs)) for v in imp["J1"])
    J2t, J2n = (v.subs(gs) for v in imp["J2"])
    en = energy_derived()
    q1, q2 = _sub_mub_inverse(en["q1"]), _sub_mub_inverse(en["q2"])
    # S = −Θ[J·t] = χ n ∫ y Y ⟨J·t⟩ dy;  N = Θ[J·n];  Q = Θ[q]
    avg_t = _x_average(_sticking_pieces(J1t, J2t.subs(sg, 1), J2t.subs(sg, -1)))
    avg_n = _x_average(_sticking_pieces(J1n, J2n, J2n))
    avg_q = _x_average(_sticking_pieces(q1, q2.subs(sg, 1), q2.subs(sg, -1)))
    to_rho = {nd: rho / m}
    hS = _tokens((chi * nd * y * avg_t).subs(to_rho))
    hN = _tokens((-chi * nd * y * avg_n).subs(to_rho))
    hQ = _tokens((-chi * nd * y * avg_q).subs(to_rho))
    return {"N": hN, "S": hS, "Q": hQ}


_PRE = rho * chi * (1 + e) / 2   # N = ½ρχ(1+e)Tyy for every symmetric Y


@lru_cache(maxsize=None)
def normalized_integrands() -> dict:
    """h(y)/(½ρχ(1+e)), so that N̂ = ∫ 2y² Y = Tyy, S/N = ∫ĥ_S Y/Tyy, Q/(N√Tyy) = ∫ĥ_Q Y/Tyy^{3/2}."""
    return {k: sp.expand(sp.cancel(v / _PRE)) for k, v in integrands_derived().items()}


@lru_cache(maxsize=None)
def _inertia_for_mub():
    return sp.solve(sp.Eq(mubar0_published(), mub), I_)[0]


def _sub_mub_inverse(expr):
    """Write the impact parameters with µ̄0: replace I by the value that makes
    K(1+e)µ/(1+β0) = µ̄0 (so that expressions read with µ/µ̄0, µµ̄0 as in print)."""
    return sp.expand(sp.cancel(expr.subs(I_, _inertia_for_mub())))


def integrands_published() -> dict:
    """Integrands of (2.42)-(2.44) as printed (E± = erf(r ± a y), G± = e^{−(r ± a y)²})."""
    Ep, Em = sp.erf(r + a * y), sp.erf(r - a * y)
    Gp, Gm = sp.exp(-(r + a * y) ** 2), sp.exp(-(r - a * y) ** 2)
    sq = sp.sqrt(Txx / (2 * sp.pi))
    pre = rho * chi * (1 + e)
    hN = pre * y**2
    hS = pre * (mu / 2 * (Ep + Em) * y**2 + mu / (2 * mub) * g0 * (Ep - Em) * y + mu / mub * sq * (Gp - Gm) * y)
    hQ = _half * pre * (((1 - e) - mu * mub * (1 + beta0)) * y**3
                        + _half * mu * mub * (1 + beta0) * (Em - Ep) * y**3
                        - mu * (1 + beta0) * sq * (Gp + Gm) * y**2
                        - mu / (2 * mub) * ((1 + beta0) * g0**2 - (1 - beta0) * Txx) * (Em - Ep) * y
                        - mu / mub * (1 + beta0) * g0 * sq * (Gm - Gp) * y)
    sub = {g0: _S * r}
    return {k: _tokens(v.subs(sub)) for k, v in (("N", hN), ("S", hS), ("Q", hQ))}


# ---------------------------------------------------------------------------------------------
# distributions Y(y) and the y-functional
# ---------------------------------------------------------------------------------------------
_yr = sp.Symbol("y_real", real=True)           # Y is defined on ℝ; y itself is negative
_Yr = {
    "maxwellian": sp.exp(-_yr**2 / (2 * Tyy)) / sp.sqrt(2 * sp.pi * Tyy),
    "weibull": sp.Abs(_yr) / Tyy * sp.exp(-_yr**2 / Tyy),
}
_Y = {k: v.subs(_yr, y) for k, v in _Yr.items()}   # on y ≤ 0 (|y| = −y)
_SCALE = {"maxwellian": sp.sqrt(2 * Tyy), "weibull": sp.sqrt(Tyy)}


def distribution(name: str, var=None):
    """Y(y) (twin-δ with sympy DiracDelta)."""
    v = y if var is None else var
    if name == "twin_delta":
        return _half * (sp.DiracDelta(v + sp.sqrt(Tyy)) + sp.DiracDelta(v - sp.sqrt(Tyy)))
    return _Yr[name].subs(_yr, v)


@lru_cache(maxsize=None)
def distribution_moments(name: str) -> tuple:
    """(∫Y, ∫yY, ∫y²Y over ℝ, ∫_{−∞}^0 y²Y): must be (1, 0, Tyy, Tyy/2).  The two half-lines are
    integrated separately (sympy mishandles |y| over ℝ)."""
    yn, yp = sp.Symbol("yn", negative=True), sp.Symbol("yp", positive=True)
    Yn, Yp = distribution(name, yn), distribution(name, yp)
    half = [sp.integrate(yn**k * Yn, (yn, -sp.oo, 0)) for k in range(3)]
    if name == "twin_delta":   # the δ at +√Tyy lies on the positive half-line
        half = [sp.integrate(yn**k * Yn, (yn, -sp.oo, -sp.sqrt(Tyy) / 2)) for k in range(3)]
        upper = [sp.integrate(yp**k * Yp, (yp, sp.sqrt(Tyy) / 2, sp.oo)) for k in range(3)]
    else:
        upper = [sp.integrate(yp**k * Yp, (yp, 0, sp.oo)) for k in range(3)]
    full = tuple(sp.simplify(h + u) for h, u in zip(half, upper))
    return (*full, sp.simplify(half[2]))


@lru_cache(maxsize=None)
def _weight(name: str):
    """y = λ t (t < 0): Y(y) dy = C tᵖ e^{−t²} dt; returns (λ, C, p)."""
    lam = _SCALE[name]
    w = sp.simplify(_Y[name].subs(y, lam * tt) * lam)
    mono = sp.simplify(w * sp.exp(tt**2))
    p = sp.degree(mono, tt)
    C = sp.simplify(mono / tt**p)
    assert not C.has(tt)
    return lam, C, int(p)


@lru_cache(maxsize=None)
def _plain_moment(k: int):
    return sp.integrate(tt**k * sp.exp(-tt**2), (tt, -sp.oo, 0))


def y_average(h, name: str):
    """∫_{−∞}^0 h(y) Y(y) dy for an integrand in placeholder form (see :func:`_tokens`)."""
    total = sp.S.Zero
    for term in sp.Add.make_args(sp.expand(h)):
        coef, ypart = term.as_independent(y, as_Add=False)
        n = 0 if ypart == 1 else sp.degree(ypart, y)
        assert ypart == y**n, term
        toks = [f for f in coef.atoms(sp.Function) if f.func in (_E, _G)]
        assert len(toks) <= 1, term
        if name == "twin_delta":      # Y = ½δ(y + √Tyy) on y ≤ 0
            yv = -sp.sqrt(Tyy)
            val = coef * yv**n
            if toks:
                tok = toks[0]
                arg = r + tok.args[0] * yv
                val = val.subs(tok, sp.erf(arg) if tok.func is _E else sp.exp(-arg**2))
            total += _half * val
            continue
        lam, C, p = _weight(name)
        if toks:
            tok = toks[0]
            c_rest = sp.cancel(coef / tok)
            assert not c_rest.has(_E) and not c_rest.has(_G)
            F = IerfF if tok.func is _E else IexpF
            total += c_rest * lam**n * C * F(r, n + p, sp.expand(tok.args[0] * lam))
        else:
            total += coef * lam**n * C * _plain_moment(n + p)
    return total


def _canon(expr):
    """Express in r, γ: g0 = r√(2Txx), µ̄0 = √2 γ √(Txx/Tyy), a = γ/√Tyy."""
    sub = {g0: r * _S, mub: _S2 * gamma * sp.sqrt(Txx / Tyy), a: gamma / sp.sqrt(Tyy)}
    return sp.sympify(expr).xreplace(sub)


# ---------------------------------------------------------------------------------------------
# (2.45)-(2.51): the exact results
# ---------------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def exact_derived(name: str) -> dict:
    """N, S/N and Q/(N√Tyy) for the distribution ``name`` (S/N, Q/N in r and γ, via _canon)."""
    h = normalized_integrands()
    Nhat = sp.expand(y_average(h["N"], name))
    assert Nhat == Tyy, Nhat
    N = _PRE * Nhat
    SN = sp.expand(_canon(y_average(h["S"], name) / Tyy))
    QN = sp.expand(_canon(y_average(h["Q"], name) / Tyy ** sp.Rational(3, 2)))
    return {"N": N, "S/N": SN, "Q/N": QN}


def is_zero(expr, seed: int = 7) -> bool:
    """True if ``expr`` (after _canon) vanishes identically.

    First ``expand`` (which also splits exp of sums), then ``cancel`` (rational functions of the
    parameters with the erf/exp/Ierf/Iexp as generators); a non-zero remainder is evaluated at a few
    random parameter points (placeholders and Owen's T numerically): a value clearly ≠ 0 proves
    the expressions differ; otherwise ``simplify`` decides."""
    d = sp.expand(_canon(expr))
    if d == 0 or sp.cancel(d) == 0:
        return True
    rng = np.random.default_rng(seed)
    d = _untokens(d)
    free = sorted(d.free_symbols, key=str)
    f = sp.lambdify(free, d, modules=NUMERIC_MODULES)
    for _ in range(3):
        vals = []
        for s_ in free:
            lo, hi = (-0.9, 0.9) if s_ == beta0 else ((-2.0, 2.0) if s_ in (r, x, g0) else (0.2, 1.5))
            lo, hi = (-2.0, -0.2) if s_ == y else (lo, hi)
            vals.append(rng.uniform(lo, hi))
        if abs(complex(f(*vals))) > 1e-9:
            return False
    return sp.simplify(d) == 0


def display(expr):
    """A readable form: µ̄0 written back for √2γ√(Txx/Tyy), then simplified."""
    return sp.simplify(_collect_mub(sp.expand(_canon(expr))))


def _collect_mub(expr):
    """Write µ̄0 back: replace Txx by µ̄0²Tyy/(2γ²), the inverse of the definition of γ."""
    return sp.expand(expr.subs(Txx, mub**2 * Tyy / (2 * gamma**2)))


def _ierf(n, c):
    return IerfF(r, n, c)


def _iexp(n, c):
    return IexpF(r, n, c)


def exact_published(name: str) -> dict:
    """(2.45)-(2.51) reconstructed from the extracted text."""
    N = _half * rho * chi * (1 + e) * Tyy
    A = mu * mub * (1 + beta0)
    D = A - (1 - e)
    h = _half * (1 - beta0) / (1 + beta0)
    if name == "twin_delta":
        Ep, Em = sp.erf(r + gamma), sp.erf(r - gamma)
        Gp, Gm = sp.exp(-(r + gamma) ** 2), sp.exp(-(r - gamma) ** 2)
        SN = mu / 2 * (Ep + Em) + mu / (2 * gamma) * r * (Ep - Em) + mu / (2 * _SPI * gamma) * (Gp - Gm)
        QN = _half * D + _quarter * A * (1 / gamma**2 * (r**2 - 1 - h) * (Ep - Em)
                                         - 1 / (gamma * _SPI) * (Gp + Gm) - r / (_SPI * gamma**2) * (Gp - Gm))
    elif name == "maxwellian":
        c = _S2 * gamma
        SN = mu * 2 / _SPI * ((_ierf(2, c) + _ierf(2, -c)) + r / (_S2 * gamma) * (_ierf(1, c) - _ierf(1, -c))
                              + 1 / (sp.sqrt(2 * sp.pi) * gamma) * (_iexp(1, c) - _iexp(1, -c)))
        QN = (sp.sqrt(2 / sp.pi) * D + sp.sqrt(2 / sp.pi) * A * (
            (_ierf(3, -c) - _ierf(3, c)) - 1 / (gamma * sp.sqrt(2 * sp.pi)) * (_iexp(2, c) + _iexp(2, -c))
            + 1 / (2 * gamma**2) * (r**2 - h) * (_ierf(1, c) - _ierf(1, -c))
            + r / (2 * _SPI * gamma**2) * (_iexp(1, c) - _iexp(1, -c))))
    elif name == "weibull":
        c = gamma
        SN = mu * ((_ierf(3, c) + _ierf(3, -c)) + r / gamma * (_ierf(2, c) - _ierf(2, -c))
                   + 1 / (gamma * _SPI) * (_iexp(2, c) - _iexp(2, -c)))
        QN = (3 * _SPI / 8 * D + A * (
            (_ierf(4, -c) - _ierf(4, c)) - 1 / (gamma * _SPI) * (_iexp(3, c) + _iexp(3, -c))
            + 1 / gamma**2 * (r**2 - h) * (_ierf(2, c) - _ierf(2, -c))
            + r / (_SPI * gamma**2) * (_iexp(2, c) - _iexp(2, -c))))
    else:
        raise ValueError(f"distribution {name!r}: expected one of {DISTRIBUTIONS}")
    return {"N": N, "S/N": SN, "Q/N": QN}


# ---------------------------------------------------------------------------------------------
# (2.52)-(2.59), (B.1)-(B.8): the limits
# ---------------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def limit_derived(regime: str, name: str) -> dict:
    """All-sticking (J⁽¹⁾, q⁽¹⁾ for every collision) or all-sliding (J⁽²⁾, q⁽²⁾) results."""
    imp = impulses_derived()
    gs = {gt: g0 + x, gn: y}
    en = energy_derived()
    if regime == "sticking":
        Jt_, Jn_ = (_sub_mub_inverse(v.subs(gs)) for v in imp["J1"])
        q_ = _sub_mub_inverse(en["q1"])
        pieces = lambda f: [(f, -sp.oo, sp.oo)]  # noqa: E731
        avg = {k: _x_average(pieces(v)) for k, v in (("t", Jt_), ("n", Jn_), ("q", q_))}
    elif regime == "sliding":
        Jt_, Jn_ = (v.subs(gs) for v in imp["J2"])
        q_ = _sub_mub_inverse(en["q2"])
        # s = sgn(g0 + x) = +1 for ξ > −r
        avg = {k: _x_average([(v.subs(sg, 1), -r, sp.oo), (v.subs(sg, -1), -sp.oo, -r)])
               for k, v in (("t", Jt_), ("n", Jn_), ("q", q_))}
    else:
        raise ValueError("regime must be 'sticking' or 'sliding'")
    to_rho = {nd: rho / m}
    h = {k: sp.expand(sp.cancel(_tokens((sgn * chi * nd * y * avg[c]).subs(to_rho)) / _PRE)) for k, c, sgn in
         (("N", "n", -1), ("S", "t", 1), ("Q", "q", -1))}
    assert sp.expand(y_average(h["N"], name)) == Tyy
    SN = sp.expand(_canon(y_average(h["S"], name) / Tyy))
    QN = sp.expand(_canon(y_average(h["Q"], name) / Tyy ** sp.Rational(3, 2)))
    return {"S/N": SN, "Q/N": QN}


def limit_published(eq: str) -> dict:
    """(2.52)-(2.59) and (B.1)-(B.8) as printed; both forms where two are printed.

    Entries: "exact" (the '=' form(s)), "approx" (the '≈' form, a large-slip limit)."""
    A = mu * mub * (1 + beta0)
    ratio = Txx / Tyy
    rg = g0**2 / (2 * Txx)
    k = mu / mub
    erf_form = [mu * sp.erf(g0 / sp.sqrt(2 * Txx))]
    table = {
        "2.52": {"exact": [mu / gamma * r, _S2 * sp.sqrt(Txx / Tyy) * k * g0 / sp.sqrt(2 * Txx)]},
        "2.53": {"exact": [A / (2 * gamma**2) * r**2 - mu * mub * (1 - beta0) / (4 * gamma**2) - _half * (1 - e),
                           k * (1 + beta0) * ratio * rg - _half * k * (1 - beta0) * ratio - _half * (1 - e)]},
        "2.54": {"exact": erf_form, "approx": mu},
        "2.55": {"exact": [_half * A - _half * (1 - e) - sp.sqrt(2 / sp.pi) * mu * ratio * sp.exp(-rg)],
                 "approx": _half * (A - (1 - e))},
        "2.56": {"exact": [mu / gamma * sp.erf(gamma) * r]},
        "2.57": {"exact": [A / (2 * gamma**2) * sp.erf(gamma) * r**2 - mu * mub * (1 - beta0) / (4 * gamma**2)
                           - _half * (1 - e) + _half * A * (1 - sp.erf(gamma) - sp.exp(-gamma**2) / (_SPI * gamma))]},
        "2.58": {"exact": erf_form, "approx": mu},
        "2.59": {"approx": _half * A - _half * (1 - e)},
        "B.1": {"exact": [sp.sqrt(2 / sp.pi) * mu / gamma * r]},
        "B.2": {"exact": [sp.sqrt(2 / sp.pi) * (A / (2 * gamma**2) * r**2 - mu * mub * (1 - beta0) / (4 * gamma**2) - (1 - e)),
                          sp.sqrt(2 / sp.pi) * (k * (1 + beta0) * ratio * rg - _half * k * (1 - beta0) * ratio - (1 - e))]},
        "B.3": {"exact": erf_form, "approx": mu},
        "B.4": {"approx": sp.sqrt(2 / sp.pi) * (A - (1 - e))},
        "B.5": {"exact": [_SPI / 2 * mu / gamma * r]},
        # (B.6) is partly lost in extraction; the legible fragments (√π/2{1/(2γ²)µµ̄0(1+β0) … 4γ² µµ̄0(1−β0)
        # … − ¾(1−e)} = √π/2{… − ½µ … − ¾(1−e)}) are completed after the pattern of (B.2)
        "B.6": {"exact": [_SPI / 2 * (A / (2 * gamma**2) * r**2 - mu * mub * (1 - beta0) / (4 * gamma**2)
                                      - sp.Rational(3, 4) * (1 - e)),
                          _SPI / 2 * (k * (1 + beta0) * ratio * rg - _half * k * (1 - beta0) * ratio
                                      - sp.Rational(3, 4) * (1 - e))]},
        "B.7": {"exact": erf_form, "approx": mu},
        "B.8": {"approx": 3 * _SPI / 8 * (A - (1 - e))},
    }
    return table[eq]


# ---------------------------------------------------------------------------------------------
# numerics (figures, tests)
# ---------------------------------------------------------------------------------------------
_ARGS = (r, gamma, mu, mub, e, beta0, Txx, Tyy)


@lru_cache(maxsize=None)
def _lambdified(kind: str, name: str, what: str):
    if kind == "exact":
        expr = exact_derived(name)[what]
    else:
        expr = limit_derived(kind, name)[what]
    expr = _canon(expr)
    return sp.lambdify(_ARGS, expr, modules=NUMERIC_MODULES)


def parameters(mu_value: float, e_value: float, beta0_value: float, body: str = "disks",
               txx_over_tyy: float = 1.0) -> dict:
    """Numeric µ̄0 and γ for impact parameters (µ̄0 = (mσ²/(4I) + 1)(1+e)µ/(1+β0))."""
    kfac = {"disks": 3.0, "spheres": 3.5}[body]
    mb = kfac * (1 + e_value) * mu_value / (1 + beta0_value)
    return {"mu": mu_value, "e": e_value, "beta0": beta0_value, "mubar0": mb, "Txx": txx_over_tyy, "Tyy": 1.0,
            "gamma": mb / np.sqrt(2.0) * np.sqrt(1.0 / txx_over_tyy)}


def evaluate(kind: str, name: str, what: str, r_values, p: dict):
    """Numeric S/N ("S/N") or Q/(N√Tyy) ("Q/N"): kind "exact", "sticking" or "sliding"."""
    f = _lambdified(kind, name, what)
    rv = np.asarray(r_values, dtype=float)
    out = f(rv, p["gamma"], p["mu"], p["mubar0"], p["e"], p["beta0"], p["Txx"], p["Tyy"])
    return np.broadcast_to(np.asarray(out, dtype=float), rv.shape).copy()


def two_limit(name: str, what: str, r_values, p: dict):
    """The two-limit approximation: the all-sticking form up to its crossing with the large-slip
    all-sliding form ('≈' of (2.54)-(2.55)/(B.3)-(B.4)/(B.7)-(B.8)), then the latter; i.e. the
    smaller of the two (both are increasing in slip), which keeps it continuous."""
    rv = np.asarray(r_values, dtype=float)
    stick = evaluate("sticking", name, what, rv, p)
    sliding_inf = _large_slip_value(name, what, p)
    return np.minimum(stick, sliding_inf)


def _large_slip_value(name, what, p):
    if what == "S/N":
        return p["mu"]
    c = {"twin_delta": 0.5, "maxwellian": np.sqrt(2 / np.pi), "weibull": 3 * np.sqrt(np.pi) / 8}[name]
    return c * (p["mu"] * p["mubar0"] * (1 + p["beta0"]) - (1 - p["e"]))


def numeric_quadrature(name: str, what: str, r_value: float, p: dict) -> float:
    """S/N or Q/(N√Tyy) with the x-average from the derivation but the y-integral done by
    scipy quadrature of h(y)Y(y) (no Ierf/Iexp) — a check of the y-functional."""
    from scipy import integrate as si

    h = integrands_derived()
    sub = {mub: p["mubar0"], a: p["mubar0"] / np.sqrt(2 * p["Txx"]), mu: p["mu"], e: p["e"], beta0: p["beta0"],
           Txx: p["Txx"], Tyy: p["Tyy"], rho: 1.0, chi: 1.0, r: r_value}

    untok = _untokens
    yy = sp.Symbol("yy", real=True)
    fN = sp.lambdify(yy, untok(h["N"]).subs(sub).subs(y, yy), "numpy")
    key = "S" if what == "S/N" else "Q"
    fX = sp.lambdify(yy, untok(h[key]).subs(sub).subs(y, yy), modules=NUMERIC_MODULES)
    Tv = p["Tyy"]
    if name == "twin_delta":
        yv = -np.sqrt(Tv)
        num, den = 0.5 * fX(yv), 0.5 * fN(yv)
    else:
        Yf = sp.lambdify(yy, _Y[name].subs(y, yy).subs(Tyy, Tv), "numpy")
        num = si.quad(lambda s: fX(s) * Yf(s), -np.inf, 0, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
        den = si.quad(lambda s: fN(s) * Yf(s), -np.inf, 0, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    return num / den if what == "S/N" else num / (den * np.sqrt(Tv))


__all__ = ["DISTRIBUTIONS", "closed_form_substitution", "distribution", "evaluate", "exact_derived",
           "exact_published", "impulses_derived", "impulses_published", "integrands_derived",
           "integrands_published", "limit_derived", "limit_published", "numeric_quadrature", "parameters",
           "two_limit"]


# ---------------------------------------------------------------------------------------------
# small- and large-slip behaviour of the exact results
# ---------------------------------------------------------------------------------------------
def large_slip_limit(expr) -> sp.Expr:
    """lim_{r→∞} of an exact result (after _canon), by the asymptotics of its building blocks:
    erf(±r + c) → ±1 and 1 ∓ erf(±r + c) = O(e^{−(r ± c)²}); any term carrying e^{−r²}·e^{kr}
    → 0 against polynomial prefactors; Ierf(r; n, c) → ∫_{−∞}^0 tⁿe^{−t²}dt (the difference is
    O(e^{−r²/c²}) or smaller) and Iexp(r; n, c) → 0 (O(e^{−r²/(1+c²)})).  The result must be free
    of r (asserted), so no growing term is silently dropped."""
    d = sp.expand(_canon(expr))
    keep = []
    for term in sp.Add.make_args(d):
        decays = False
        for f in term.atoms(sp.exp):
            arg = sp.expand(f.args[0])
            if arg.has(r) and sp.Poly(arg, r).degree() == 2 and sp.Poly(arg, r).LC().is_negative:
                decays = True
        if not decays:
            keep.append(term)
    d = sp.Add(*keep)

    def erf_rule(arg):
        if not arg.has(r):
            return sp.erf(arg)
        c = sp.Poly(sp.expand(arg), r).all_coeffs()
        assert len(c) == 2 and c[0] in (1, -1), arg
        return sp.Integer(c[0])

    d = d.replace(sp.erf, erf_rule)
    d = d.replace(IerfF, lambda rr, n, c: _plain_moment(int(n))).replace(IexpF, lambda rr, n, c: sp.S.Zero)
    d = sp.expand(d)
    assert not d.has(r), d
    return d


def taylor_coefficients(expr, order: int = 2) -> list:
    """[c₀, c₁, …] of expr = Σ c_k r^k about r = 0: derivatives at r = 0 (Ierf/Iexp differentiated
    under the integral sign, then their closed forms at r = 0 substituted)."""
    f = sp.expand(_canon(expr))
    out = []
    for k in range(order + 1):
        dk = f if k == 0 else sp.diff(f, r, k)
        c = closed_form_substitution(dk.subs(r, 0)) / sp.factorial(k)
        out.append(sp.simplify(sp.expand(c)))
    return out


@lru_cache(maxsize=None)
def small_slip_slope(name: str) -> sp.Expr:
    """d(S/N)/dr at r = 0 of the exact result for ``name`` (a function of µ and γ)."""
    return taylor_coefficients(exact_derived(name)["S/N"], 1)[1]


def corrected_published(eq: str) -> sp.Expr:
    """Our corrected forms of the equations that differ (each proved equal to the derivation in
    :func:`granulex.symbolic.flat_report.report`)."""
    A = mu * mub * (1 + beta0)
    D = A - (1 - e)
    h = _half * (1 - beta0) / (1 + beta0)
    if eq == "2.41":
        return q2_published(sign_corrected=True)
    if eq == "2.47":
        Ep, Em = sp.erf(r + gamma), sp.erf(r - gamma)
        Gp, Gm = sp.exp(-(r + gamma) ** 2), sp.exp(-(r - gamma) ** 2)
        return _half * D + _quarter * A * (1 / gamma**2 * (r**2 - gamma**2 - h) * (Ep - Em)
                                           - 1 / (gamma * _SPI) * (Gp + Gm) + r / (_SPI * gamma**2) * (Gp - Gm))
    if eq == "2.50":
        return -exact_published("weibull")["S/N"]
    if eq == "2.51":
        pub = exact_published("weibull")["Q/N"]
        const = 3 * _SPI / 8 * D
        return const - _half * (pub - const)
    if eq == "2.55":
        return _half * A - _half * (1 - e) - sp.sqrt(2 / sp.pi) * mu * sp.sqrt(Txx / Tyy) * sp.exp(-g0**2 / (2 * Txx))
    if eq == "2.57":
        return (A / (2 * gamma**2) * sp.erf(gamma) * r**2 - mu * mub * beta0 / (_SPI * gamma) * sp.exp(-gamma**2) * r**2
                - mu * mub * (1 - beta0) / (4 * gamma**2) * sp.erf(gamma) - _half * (1 - e)
                + _half * A * (1 - sp.erf(gamma) - sp.exp(-gamma**2) / (_SPI * gamma)))
    raise KeyError(eq)


def half_line_reading(expr) -> sp.Expr:
    """Re-read Ierf/Iexp as integrals over [0, ∞): ∫_0^∞ tⁿe^{−t²}F(r + ct)dt = (−1)ⁿ I_F(r; n, −c)."""
    return expr.replace(IerfF, lambda rr, n, c: (-1) ** int(n) * IerfF(rr, n, -c)).replace(
        IexpF, lambda rr, n, c: (-1) ** int(n) * IexpF(rr, n, -c))

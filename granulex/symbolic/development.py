"""The cross-sectional averages of Chapter 5, derived with sympy (side branch; never imported
at run time).

§5.1 averages the balances (5.1)-(5.3) of a straight channel over its cross section, with
ν and T uniform in it and the mean velocity parallel to its fully developed profile (5.9),
(5.12)-(5.13), into the streamwise equations (5.14)-(5.16). §5.2 does the same in the
axisymmetric cell, (5.17)-(5.23), keeping terms of first order in δ = H/R, but the printed
results (5.25)-(5.26) are truncated in the extracted text. This module derives them again:

* :func:`parallel_profile` solves the fully developed momentum balance (5.20),
  (1/r²) d/dr[r³ d(u/r)/dr] = A/H², to O(δ) and recovers the profile (5.21)-(5.22);
* :func:`averaged_terms` integrates, over the cross section, the angular-momentum balance
  (r² × (5.18)) and the fluctuation-energy balance (r × (5.19)): the balances over the
  volume r dr dθ dz of a wedge of the cell, whose flux terms are then exact (the
  divergences telescope to the wall values). The mass balance (r × (5.17)) gives (5.24),
  νū = Q, with ū the plain cross-section mean of the thesis; the transverse velocity v and
  ∂v/∂r follow from it. The results are the streamwise momentum flux Π, the shear and
  normal-stress productions and the wall shear rates, each to O(δ);
* :func:`straight_limit` puts the derived equations at δ = 0 in the normalised form of
  (5.15)-(5.16) (divided by K* and κ*, in x* = x/L) and returns their differences with the
  printed (5.15)-(5.16), which simplify to 0 (tests/unit/test_development_symbolic.py).

Coordinates: s = (r − R)/H ∈ [−½, ½] from the mean radius R toward the boundary at the
larger radius, r = R(1 + δs); x = Rθ, the arc length at the mean radius. u_sh is
u(s = ½) − u(s = −½), the difference across the channel in the direction of s (for the
straight section of §5.1, s = y/H − ½ from the outer boundary y = 0 to the inner one, and
u_sh = u_i − u_o as printed); the printed (5.21)-(5.22) hold with this u_sh. Lengths are
in σ, velocities in U, stresses in ρ_s U² (granulex's dimensionless units); ν, T, P and the
transport coefficients λ, η, κ are functions of x only (assumption 2 of §5.2).

The numerical model (granulex.development.averaging) hand-codes these results; the test
compares every term with the expressions derived here.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

s, delta, H = sp.symbols("s delta H", real=True)
u_sh, A, Q = sp.symbols("u_sh A Q", real=True)
x = sp.Symbol("x", real=True)
HALF = sp.Rational(1, 2)


def cross_section_mean(expr):
    """⟨expr⟩ = ∫_{−½}^{½} expr ds (the plain mean over the channel height)."""
    return sp.integrate(sp.expand(expr), (s, -HALF, HALF))


def to_first_order(expr):
    """The terms of ``expr`` (a polynomial in δ once expanded) up to first order in δ."""
    e = sp.expand(expr)
    return e.coeff(delta, 0) + delta * e.coeff(delta, 1)


#: 1/(1 + δs) to the order that products truncated at O(δ) need
INVERSE = 1 - delta * s + (delta * s) ** 2


@lru_cache(maxsize=1)
def parallel_profile():
    """u_FD(s) − ū_FD = f₀(s) + δ f₁(s): the fully developed profile of (5.20), to O(δ).

    With r = H(1/δ + s), the operator H²(1/r²) d/dr[r³ d(u/r)/dr] = u_ss + δu_s/(1 + δs) +
    O(δ²u); the constant A/H² on the right is −(2τ_w/W + ρf)/η ((5.13), (5.23)). f₀ is the
    parabola of (5.12); f₁ solves f₁'' = −f₀' with zero mean (ū_FD is the plain mean) and
    no change of the difference across the channel (u_sh is that of f₀). Returns (f₀, f₁)."""
    f0 = u_sh * s + A / 2 * (s**2 - sp.Rational(1, 12))
    b = sp.symbols("b0:5")
    f1 = sum(bk * s**k for k, bk in enumerate(b))
    r = H * (1 / delta + s)
    u = f0 + delta * f1
    operator = H**2 / r**2 * sp.diff(r**3 * sp.diff(u / r, s) / H, s) / H
    residual = sp.expand(sp.series(sp.simplify(operator - A), delta, 0, 2).removeO())
    equations = sp.Poly(residual.coeff(delta, 1), s).coeffs()
    equations += [cross_section_mean(f1), f1.subs(s, HALF) - f1.subs(s, -HALF)]
    (solution,) = sp.solve(equations, b, dict=True)
    return f0, sp.expand(f1.subs(solution))


def printed_first_order_profile():
    """δ f₁ of the printed (5.22): u_sh(1/24 − r*²/2) + (A/6)(r*/4 − r*³)."""
    return u_sh * (sp.Rational(1, 24) - s**2 / 2) + A / 6 * (s / 4 - s**3)


@lru_cache(maxsize=1)
def averaged_terms() -> dict:
    """The cross-sectional averages of the axisymmetric balances, to O(δ).

    Symbols: ν, its derivative ν_x, P, λ, η at the section (values; the averages hold no
    derivative of them), Q = νū. Returns

    * ``momentum_flux`` Π = ⟨(1 + δs)(νu² + P − τ_θθ)⟩, whose x-derivative balances the wall
      tractions and the body forces (the r²-weighted integral of (5.18) over R_i ≤ r ≤ R_o,
      divided by R²H);
    * ``shear_production`` ⟨(1 + δs) η γ̇²⟩, γ̇ = r ∂(u/r)/∂r (with ∂v/r∂θ neglected in τ_rθ,
      as (5.4) neglects ∂v/∂x in τ_xy);
    * ``normal_production`` ⟨(1 + δs)[λ(∇·u)² + 2η(e_rr² + e_θθ² − (∇·u)²/3)]⟩, the
      production by the normal viscous stresses (e_zz = 0);
    * ``divergence`` ∇·u (= −u ν_x/(ν(1 + δs)) exactly: ρ depends on θ only) and
      ``pressure_working`` −⟨(1 + δs) P ∇·u⟩, the working of the pressure (= −P ū_x exactly);
    * ``wall_velocities`` (u − ū at s = −½ and s = ½).
    """
    nu, nu_x, P, lam, eta = sp.symbols("nu nu_x P lambda eta", real=True)
    f0, f1 = parallel_profile()
    f = f0 + delta * f1
    t = sp.Symbol("t", real=True)
    Phi = sp.integrate(f.subs(s, t), (t, -HALF, s))  # ∫ (u − ū) ds' from the wall at s = −½
    ub = Q / nu
    ub_x = -Q * nu_x / nu**2  # from νū = Q (5.24)
    u = ub + f
    inv_r = delta * INVERSE / H  # 1/r, r = R(1 + δs), R = H/δ
    # mass (5.17) × r: ∂(ρu)/∂θ + ∂(rρv)/∂r = 0 with v = 0 at r = R_i gives rν v = −R H ν_x Φ
    v = -H * nu_x * Phi * INVERSE / nu
    e_rr = sp.diff(v, s) / H
    e_tt = ub_x * INVERSE + v * inv_r
    div = e_rr + e_tt
    shear = sp.diff(f, s) / H - u * inv_r
    tau_tt = (lam - 2 * eta / 3) * div + 2 * eta * e_tt

    def mean(expr):
        return sp.expand(cross_section_mean(to_first_order(expr)))

    return {
        "symbols": (nu, nu_x, P, lam, eta),
        "velocity": v,
        "divergence": div,
        "divergence_exact": -u * nu_x * INVERSE / nu,
        "momentum_flux": mean((1 + delta * s) * (nu * u**2 + P - tau_tt)),
        "shear_production": mean((1 + delta * s) * eta * shear**2),
        "normal_production": mean((1 + delta * s) * (lam * div**2 + 2 * eta * (e_rr**2 + e_tt**2 - div**2 / 3))),
        "pressure_working": mean(-(1 + delta * s) * P * div),
        "wall_velocities": tuple(to_first_order(f.subs(s, side)) for side in (-HALF, HALF)),
    }


def wall_weights():
    """The weights of the wall terms: (r/R)² of the tractions at r = R ∓ H/2 in the torque
    balance and r/R of the energy fluxes, (1 ∓ δ/2)² and (1 ∓ δ/2)."""
    return ((1 - delta / 2) ** 2, (1 + delta / 2) ** 2), (1 - delta / 2, 1 + delta / 2)


# ---------------------------------------------------------------------- the straight limit
def straight_limit() -> dict:
    """The derived balances at δ = 0, written as (5.15) and (5.16) are printed, minus the
    printed equations; each difference simplifies to 0.

    Momentum: dΠ/dx = (S₀ + S₁)/H + F_side + ν Fr with Π of :func:`averaged_terms`; expanded,
    multiplied by L²/K (K = ΛQ/ν², Λ = λ + 4η/3) in x* = x/L, it is (5.15) with
    K* = K/(H/σ), (S/N)_i − (S/N)_o = s₁ + s₀ (granulex's tractions are both positive along
    the flow, §3.1.2) and the side-wall force F_side = −2µ_sw P/W of (5.10).

    Energy: d/dx(κ T_x) − (3/2)Q T_x − P ū_x + normal and shear production + wall fluxes +
    side-wall flux and production − γ = 0, multiplied by L²/κ, with the Jenkins–Richman
    transport coefficients (3.7)-(3.10), is (5.16) with the square restored on A* in the
    shear-production factor (u*_sh² + A*²/12): the extracted text prints A*/12, which is not
    ⟨(du/dy)²⟩H² = u_sh² + A²/12 of the parabola (5.12), nor dimensionally a square."""
    xs = sp.Symbol("x_star", real=True)
    Lx, W, Fr, e_eff, mu_sw, s0, s1, qz, qi, qo = sp.symbols("L W Fr e_eff mu_sw s_0 s_1 q_z q_i q_o", real=True)
    nu_f, T_f, G_f = (sp.Function(n)(xs) for n in ("nu", "T", "G"))
    F = 1 + 1 / (4 * G_f)
    J = 1 + sp.pi / 12 * (1 + 5 / (8 * G_f)) ** 2
    M = 1 + 9 * sp.pi / 32 * (1 + 5 / (12 * G_f)) ** 2
    w = sp.sqrt(T_f)
    # Jenkins–Richman in units of ρ_s, σ = 1, U (3.6)-(3.10)
    P_ = 4 * nu_f * F * G_f * T_f
    lam_ = 8 / (3 * sp.sqrt(sp.pi)) * nu_f * G_f * w
    eta_ = 8 * J / (5 * sp.sqrt(sp.pi)) * nu_f * G_f * w
    kap_ = 4 * M / sp.sqrt(sp.pi) * nu_f * G_f * w
    gamma_ = 24 / sp.sqrt(sp.pi) * (1 - e_eff) * nu_f * G_f * w**3
    terms = averaged_terms()
    nu, nu_x, P, lam, eta = terms["symbols"]
    d_dx = lambda f: sp.diff(f, xs) / Lx  # noqa: E731 - x = L x*

    def at(expr):
        return expr.subs(delta, 0).subs({nu_x: d_dx(nu_f), nu: nu_f, P: P_, lam: lam_, eta: eta_})

    c2 = u_sh**2 / 12 + A**2 / 720
    Lam = lam_ + 4 * eta_ / 3
    K = Lam * Q / nu_f**2
    K_star = K / H
    # momentum
    force = P_ * (s0 + s1) / H - 2 * mu_sw * P_ / W + nu_f * Fr
    derived = (d_dx(at(terms["momentum_flux"])) - force) * Lx**2 / K
    nup = sp.diff(nu_f, xs)
    printed = (sp.diff(nup, xs) + (sp.diff(K_star, xs) - Lx / H * ((Q / nu_f) ** 2 - c2)) * nup / K_star
               - nu_f * Fr / K_star * Lx**2 / H + Lx / H / K_star * sp.diff(P_, xs)
               - Lx**2 / H**2 * P_ / K_star * (s0 + s1 - 2 * H / W * mu_sw))
    # energy
    side_production = (2 * mu_sw * P_) ** 2 / 12 / eta_  # τ_xz linear in z, ±µ_sw P at the walls (3.26)
    energy = (d_dx(kap_ * d_dx(T_f)) - sp.Rational(3, 2) * Q * d_dx(T_f) + at(terms["pressure_working"])
              + at(terms["normal_production"]) + at(terms["shear_production"])
              + P_ * w * (qi + qo) / H + 2 * P_ * w * qz / W + side_production - gamma_)
    derived_energy = energy * Lx**2 / kap_
    kap_star, eta_star = kap_ / H, eta_ / H
    Tp = sp.diff(T_f, xs)
    printed_energy = (sp.diff(Tp, xs) + (sp.diff(kap_star, xs) - 3 * Lx / (2 * H) * Q) * Tp / kap_star
                      + Lx**2 / M * (5 * sp.pi * F**2 / (6 * J) * mu_sw**2 - 6 * (1 - e_eff)) * T_f
                      + Lx**2 / H**2 * (u_sh**2 + A**2 / 12) * eta_star / kap_star
                      + Lx**2 / H**2 * P_ * w / kap_star * (2 * H / W * qz + qi + qo)
                      - Lx / H * P_ / kap_star * sp.diff(Q / nu_f, xs)
                      + 2 / (3 * M) * (1 + 4 * J / 5) * (1 + (u_sh**2 / 12 + A**2 / 720) * (nu_f / Q) ** 2)
                      * sp.diff(Q / nu_f, xs) ** 2)
    return {"momentum": _vanishes(derived - printed, (nu_f, T_f, G_f), xs),
            "energy": _vanishes(derived_energy - printed_energy, (nu_f, T_f, G_f), xs),
            "pressure_working": sp.simplify(terms["pressure_working"] + P * (-Q * nu_x / nu**2)),
            "divergence": sp.simplify(to_first_order(terms["divergence"] - terms["divergence_exact"]))}


def _vanishes(expr, functions, xs):
    """``expr`` as a rational function of the functions of x* and their first two
    derivatives (independent symbols: the identity must hold for any profiles), cancelled."""
    subs = {}
    for k, fn in enumerate(functions):
        for order in (2, 1):
            subs[sp.diff(fn, xs, order)] = sp.Symbol(f"f{k}_{order}")
    reduced = expr.subs(subs)
    reduced = reduced.subs({fn: sp.Symbol(f"f{k}_0", positive=True) for k, fn in enumerate(functions)})
    return sp.cancel(sp.together(reduced))


def first_order_equations() -> dict:
    """(5.25) and (5.26) as derived, in the conservative form the model discretises:
    {"momentum_flux": Π, "shear_production": ..., "normal_production": ...} with the
    constant term δQu_sh/6 of Π (no x-derivative inside a region) kept, for the docs."""
    terms = averaged_terms()
    return {k: sp.collect(terms[k], delta) for k in ("momentum_flux", "shear_production", "normal_production")}

"""Symbolic flat frictional wall (§2.2, Appendix B): derivation vs print, closed forms vs
quadrature, limits, continuity, Monte Carlo, figures."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from granulex.symbolic import flat as F
from granulex.symbolic import flat_figures as FF
from granulex.symbolic import flat_integrals as FI
from granulex.symbolic import flat_report as FR

EQUATIONS = [f"2.{k}" for k in range(38, 60)] + [f"B.{k}" for k in range(1, 9)]
DIFFER = {"2.41", "2.47", "2.50", "2.51", "2.55", "2.57"}
P_ANISO = F.parameters(0.3, 0.9, 0.2, txx_over_tyy=1.5)


# ---------------------------------------------------------------------------------------------
# report
# ---------------------------------------------------------------------------------------------
def test_report_covers_every_equation_with_the_expected_status():
    rep = FR.report()
    assert [d["equation"] for d in rep] == EQUATIONS
    for d in rep:
        assert d["status"] in ("agrees", "differs")
        assert isinstance(d["detail"], str) and d["detail"]
        if d["status"] == "agrees":
            assert "identical" in d["detail"] or "equal after simplification" in d["detail"], d
    assert {d["equation"] for d in rep if d["status"] == "differs"} == DIFFER


def test_collision_model_reproduces_the_printed_impulses_and_mubar0():
    imp, pub = F.impulses_derived(), F.impulses_published()
    for d, p in zip(imp["J1"], pub["J1"]):
        assert F.is_zero(F._sub_mub_inverse(d) - p)
    for d, p in zip(imp["J2"], pub["J2"]):
        assert F.is_zero(d - p)
    assert sp.simplify(imp["mubar0"] - F.mubar0_published()) == 0
    assert sp.simplify(F.mubar0_published("disks") - 3 * (1 + F.e) * F.mu / (1 + F.beta0)) == 0
    assert sp.simplify(F.mubar0_published("spheres") - sp.Rational(7, 2) * (1 + F.e) * F.mu / (1 + F.beta0)) == 0
    en = F.energy_derived()
    assert en["dK_minus_2_28"] == 0 and en["q_minus_2_34"] == 0 and en["disk_2_28"] == 0
    assert F.is_zero(F._sub_mub_inverse(en["q1"]) - F.q1_published())                       # (2.40)
    q2 = F._sub_mub_inverse(en["q2"])
    assert F.is_zero(q2 - F.q2_published(sign_corrected=True))
    assert not F.is_zero(q2 - F.q2_published())                                              # (2.41) as printed


def test_legible_equations_equal_the_derivation():
    h, hp = F.integrands_derived(), F.integrands_published()
    for k in ("N", "S", "Q"):                                                                # (2.42)-(2.44)
        assert F.is_zero(h[k] - hp[k])
    for name, keys in (("twin_delta", ("S/N",)), ("maxwellian", ("S/N", "Q/N"))):           # (2.46), (2.48)-(2.49)
        d, p = F.exact_derived(name), F.exact_published(name)
        for k in keys:
            assert F.is_zero(d[k] - p[k]), (name, k)
    for eq, regime, name, what in (("2.52", "sticking", "twin_delta", "S/N"), ("2.53", "sticking", "twin_delta", "Q/N"),
                                   ("2.54", "sliding", "twin_delta", "S/N"), ("B.1", "sticking", "maxwellian", "S/N"),
                                   ("B.2", "sticking", "maxwellian", "Q/N"), ("B.5", "sticking", "weibull", "S/N"),
                                   ("B.6", "sticking", "weibull", "Q/N"), ("B.7", "sliding", "weibull", "S/N")):
        for form in F.limit_published(eq)["exact"]:
            assert F.is_zero(F.limit_derived(regime, name)[what] - form), eq


def test_differing_equations_equal_their_corrected_forms_and_not_the_print():
    d_t, d_w = F.exact_derived("twin_delta"), F.exact_derived("weibull")
    for eq, derived, printed in (("2.47", d_t["Q/N"], F.exact_published("twin_delta")["Q/N"]),
                                 ("2.50", d_w["S/N"], F.exact_published("weibull")["S/N"]),
                                 ("2.51", d_w["Q/N"], F.exact_published("weibull")["Q/N"]),
                                 ("2.55", F.limit_derived("sliding", "twin_delta")["Q/N"],
                                  F.limit_published("2.55")["exact"][0])):
        assert F.is_zero(derived - F.corrected_published(eq)), eq
        assert not F.is_zero(derived - printed), eq
    # (2.50) as printed is right only with the integrals read over [0, ∞)
    assert F.is_zero(d_w["S/N"] - F.half_line_reading(F.exact_published("weibull")["S/N"]))


# ---------------------------------------------------------------------------------------------
# Ierf, Iexp
# ---------------------------------------------------------------------------------------------
def test_ierf_iexp_closed_forms_equal_quadrature_to_1e_10():
    rng = np.random.default_rng(2024)
    pts = list(zip(rng.uniform(-3, 5, 6), rng.uniform(-4, 4, 6))) + [(0.0, 1.3), (2.0, 0.0), (-1.0, -2.5)]
    worst = 0.0
    for n in range(6):
        sym_erf = sp.lambdify((FI._r, FI._a), FI.ierf_closed(FI._r, n, FI._a), modules=FI.NUMERIC_MODULES)
        sym_exp = sp.lambdify((FI._r, FI._a), FI.iexp_closed(FI._r, n, FI._a), modules=FI.NUMERIC_MODULES)
        for r, a in pts:
            qe, qx = FI.ierf_quad(r, n, a), FI.iexp_quad(r, n, a)
            for v, q in ((FI.ierf(r, n, a), qe), (sym_erf(r, a), qe), (FI.iexp(r, n, a), qx), (sym_exp(r, a), qx)):
                worst = max(worst, abs(v - q))
    assert worst < 1e-10
    # one point at 30 digits, and the sympy closed form evaluated by sympy itself (Owen T via mpmath)
    assert abs(float(sp.N(FI.ierf_closed(sp.Rational(3, 10), 2, sp.Rational(11, 10)), 20))
               - FI.ierf_quad(0.3, 2, 1.1, method="mpmath")) < 1e-12


def test_owen_t_form_and_derivative_rules_are_proved():
    assert FI.owen_t_identity() == {"derivative_difference": 0, "limit": 0}
    assert FI.derivative_rules() == {"Ierf": 0, "Iexp": 0}


def test_quadrature_detects_a_wrong_closed_form():
    # the check is sensitive: a closed form off by a tiny relative amount fails the 1e-10 bar
    assert abs(1.000001 * FI.ierf(0.7, 3, 0.9) - FI.ierf_quad(0.7, 3, 0.9)) > 1e-10


# ---------------------------------------------------------------------------------------------
# limits
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", F.DISTRIBUTIONS)
def test_stress_ratio_tends_to_mu_at_large_slip_and_never_exceeds_it(name):
    assert F.large_slip_limit(F.exact_derived(name)["S/N"]) == F.mu
    for p in (F.parameters(0.1, 0.9, 0.0), F.parameters(0.4, 0.9, 0.4), P_ANISO):
        r = np.linspace(0.0, 12.0, 121)
        sn = F.evaluate("exact", name, "S/N", r, p)
        assert np.all(sn <= p["mu"] * (1 + 1e-12)) and np.all(np.diff(sn) >= -1e-12)
        assert abs(sn[-1] - p["mu"]) < 1e-6 * p["mu"]
        # and the flux tends to the printed large-slip constants (2.59), (B.4), (B.8)
        qn = F.evaluate("exact", name, "Q/N", np.array([12.0]), p)[0]
        assert abs(qn - F._large_slip_value(name, "Q/N", p)) < 1e-6


@pytest.mark.parametrize("name", F.DISTRIBUTIONS)
def test_sticking_slope_at_small_slip(name):
    slope_stick = {"twin_delta": 1.0, "maxwellian": np.sqrt(2 / np.pi), "weibull": np.sqrt(np.pi) / 2}[name]
    closed = sp.lambdify((F.mu, F.gamma), F.small_slip_slope(name), "numpy")
    for p in (F.parameters(0.3, 0.9, 0.0), F.parameters(1.0, 1.0, 0.0), P_ANISO):
        h = 1e-5
        num = (F.evaluate("exact", name, "S/N", [h], p)[0] - F.evaluate("exact", name, "S/N", [-h], p)[0]) / (2 * h)
        assert num == pytest.approx(closed(p["mu"], p["gamma"]), rel=1e-7)
        ratio = num / (slope_stick * p["mu"] / p["gamma"])        # exact / all-sticking (2.52), (B.1), (B.5)
        assert ratio < 1.0
        if p["gamma"] > 4:       # µ = e = 1: γ = 3√2 — the all-sticking slope is then accurate
            assert ratio > 0.97
    assert closed(0.3, 0.5) / (slope_stick * 0.3 / 0.5) < 0.8     # ... and poor for small γ


def test_twin_delta_small_slip_expansion():
    c = F.taylor_coefficients(F.exact_derived("twin_delta")["S/N"], 3)
    assert F.is_zero(c[1] - F.mu * sp.erf(F.gamma) / F.gamma) and c[0] == 0 and c[2] == 0      # (2.56)
    cq = F.taylor_coefficients(F.exact_derived("twin_delta")["Q/N"], 2)
    assert cq[1] == 0
    assert F.is_zero(cq[0] + cq[2] * F.r**2 - F.corrected_published("2.57"))
    assert not F.is_zero(cq[0] + cq[2] * F.r**2 - F.limit_published("2.57")["exact"][0])


# ---------------------------------------------------------------------------------------------
# continuity
# ---------------------------------------------------------------------------------------------
def test_impulse_and_energy_are_continuous_at_the_stick_slip_boundary():
    imp, en = F.impulses_derived(), F.energy_derived()
    for s, gt in ((1, -F.mub * F.gn), (-1, F.mub * F.gn)):   # |g·t| = µ̄0|g·n|, g·n < 0
        d = (F._sub_mub_inverse(imp["J1"][0]) - imp["J2"][0]).subs({F.gt: gt, F.sg: s})
        assert sp.simplify(d) == 0
    q1, q2 = F._sub_mub_inverse(en["q1"]), F._sub_mub_inverse(en["q2"])
    for s, xb in ((1, -F.mub * F.y - F.g0), (-1, F.mub * F.y - F.g0)):
        assert sp.simplify((q1 - q2).subs({F.x: xb, F.sg: s})) == 0
        assert sp.simplify((F.q1_published() - F.q2_published()).subs({F.x: xb, F.sg: s})) != 0 or s == -1


@pytest.mark.parametrize("name", F.DISTRIBUTIONS)
def test_results_are_continuous(name):
    p = F.parameters(0.3, 0.9, 0.0)
    r = np.linspace(0.0, 4.0, 4001)
    for what in ("S/N", "Q/N"):
        for curve in (F.evaluate("exact", name, what, r, p), F.two_limit(name, what, r, p)):
            assert np.all(np.isfinite(curve))
            assert np.max(np.abs(np.diff(curve))) < 5e-3        # no jump (step 1e-3, slopes O(1))


@pytest.mark.parametrize("name", ["maxwellian", "weibull"])
def test_y_functional_matches_direct_quadrature(name):
    for r in (0.0, 0.8, 2.5):
        for what in ("S/N", "Q/N"):
            direct = F.numeric_quadrature(name, what, r, P_ANISO)
            assert F.evaluate("exact", name, what, [r], P_ANISO)[0] == pytest.approx(direct, abs=1e-9)


# ---------------------------------------------------------------------------------------------
# Monte Carlo: Walton's rules applied to sampled collisions, no use of the derivation
# ---------------------------------------------------------------------------------------------
def _monte_carlo(name, p, r, regime=None, n=400_000, seed=20240611):
    rng = np.random.default_rng(seed)
    m, sigma = 1.0, 1.0
    inertia = m * sigma**2 / 8                        # disks
    Txx, Tyy, e, mu, b0 = p["Txx"], p["Tyy"], p["e"], p["mu"], p["beta0"]
    g0 = r * np.sqrt(2 * Txx)
    x = rng.normal(0.0, np.sqrt(Txx), n)
    # y < 0 sampled with the collision-flux weight |y|Y(y)
    if name == "twin_delta":
        y = -np.sqrt(Tyy) * np.ones(n)
    elif name == "maxwellian":
        y = -np.sqrt(Tyy) * np.sqrt(-2 * np.log(rng.uniform(size=n)))
    else:  # |y|·|y|e^{−y²/Tyy} ∝ χ₃ scaled by √(Tyy/2)
        y = -np.sqrt(Tyy / 2) * np.sqrt(rng.chisquare(3, n))
    ct, cn, w = g0 + x, y, 0.0                         # mean spin 0: g0 = slip
    gt = ct + sigma * w / 2
    Jn = -(1 + e) * m * cn                             # g'·n = −e g·n
    Jt_stick = -(1 + b0) * gt / (1 / m + sigma**2 / (4 * inertia))   # g'·t = −β0 g·t
    Jt_slide = -mu * np.sign(gt) * Jn                  # Coulomb
    stick = np.abs(Jt_stick) <= mu * np.abs(Jn) if regime is None else np.full(n, regime == "sticking")
    Jt = np.where(stick, Jt_stick, Jt_slide)
    ct2, cn2 = ct + Jt / m, cn + Jn / m
    w2 = w + sigma / (2 * inertia) * Jt                # I Δω = −(σ/2)(n×J)_z = (σ/2) J_t
    dK = 0.5 * m * (ct2**2 + cn2**2 - ct**2 - cn**2) + 0.5 * inertia * (w2**2 - w**2)
    q = dK - g0 * Jt
    return -Jt.mean() / Jn.mean(), q.mean() / (Jn.mean() * np.sqrt(Tyy))


@pytest.mark.parametrize("name", F.DISTRIBUTIONS)
def test_exact_results_match_monte_carlo(name):
    for r in (0.3, 1.0, 2.2):
        sn_mc, qn_mc = _monte_carlo(name, P_ANISO, r)
        assert F.evaluate("exact", name, "S/N", [r], P_ANISO)[0] == pytest.approx(sn_mc, abs=4e-3)
        assert F.evaluate("exact", name, "Q/N", [r], P_ANISO)[0] == pytest.approx(qn_mc, abs=8e-3)


def test_monte_carlo_rejects_the_printed_forms_that_differ():
    p = P_ANISO
    f_pub = sp.lambdify(F._ARGS, F._canon(F.exact_published("twin_delta")["Q/N"]), modules=FI.NUMERIC_MODULES)
    r = 1.0
    _, qn_mc = _monte_carlo("twin_delta", p, r)
    assert abs(f_pub(r, p["gamma"], p["mu"], p["mubar0"], p["e"], p["beta0"], p["Txx"], p["Tyy"]) - qn_mc) > 0.05
    # (2.55) exact form with Txx/Tyy vs the derived √(Txx/Tyy), all-sliding, Txx = 1.5 Tyy
    _, qn_mc = _monte_carlo("twin_delta", p, 0.5, regime="sliding")
    derived = F.evaluate("sliding", "twin_delta", "Q/N", [0.5], p)[0]
    printed = sp.lambdify(F._ARGS, F._canon(F.limit_published("2.55")["exact"][0]))(
        0.5, p["gamma"], p["mu"], p["mubar0"], p["e"], p["beta0"], p["Txx"], p["Tyy"])
    assert derived == pytest.approx(qn_mc, abs=5e-3) and abs(printed - qn_mc) > 0.02


@pytest.mark.parametrize("regime", ["sticking", "sliding"])
def test_limits_match_monte_carlo(regime):
    for name in F.DISTRIBUTIONS:
        sn_mc, qn_mc = _monte_carlo(name, P_ANISO, 0.7, regime=regime, n=200_000)
        assert F.evaluate(regime, name, "S/N", [0.7], P_ANISO)[0] == pytest.approx(sn_mc, abs=5e-3)
        assert F.evaluate(regime, name, "Q/N", [0.7], P_ANISO)[0] == pytest.approx(qn_mc, abs=1e-2)


# ---------------------------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------------------------
def test_figures_are_written(tmp_path):
    for fn in (FF.figure_2_5, FF.figure_2_6, FF.figure_B_1, FF.figure_B_2):
        path = tmp_path / f"{fn.__name__}.png"
        data = fn(path)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 20_000
        assert len(data) in (18, 12)        # 3 rows × 2 values × (3 distributions | exact + two-limit)

"""Symbolic derivation of §2.1 (Eqs. 2.10-2.25) against the printed thesis and the numeric walls."""

import numpy as np
import pytest
import sympy as sp
from scipy import integrate as si

from granulex.geometries.walls import BumpyFrictionlessWall, SphereBumpsWall
from granulex.symbolic import bumpy as b
from granulex.symbolic import gaussian as gs
from granulex.symbolic.report import bumpy_report

A_CYL = b.theta / sp.sin(b.theta) - sp.cos(b.theta)          # θ csc θ − cos θ


def eq(x, y):
    return sp.simplify(sp.expand(x - y)) == 0


# ---------------------------------------------------------------- Appendix A


def test_moments_agree_with_appendix_a_and_quadrature():
    for n in range(7):
        der = gs.tail_moment(n)
        assert eq(der, gs.appendix_a_moment(n)), n
        # independent checks: d/da I(n, a) = −aⁿ e^{−a²/2T}, and numbers from scipy quad
        assert eq(sp.diff(der, gs.a), -gs.a**n * sp.exp(-gs.a**2 / (2 * gs.T))), n
        f = sp.lambdify((gs.a, gs.T), der, ["scipy", "numpy"])
        for av, tv in ((-1.3, 0.7), (0.4, 2.0)):
            ref = si.quad(lambda x: x**n * np.exp(-x**2 / (2 * tv)), av, np.inf)[0]
            assert f(av, tv) == pytest.approx(ref, rel=1e-10, abs=1e-12)
    assert eq(gs.tail_moment(3), gs.tail_moment(3, method="integrate"))
    assert eq(gs.full_moment(4), 3 * gs.T**2 * sp.sqrt(2 * sp.pi * gs.T))


def test_appendix_a_even_formula_needs_signed_root():
    # printed (a²/2T)^{k+½}, read with the principal root, fails for a < 0
    lit = gs.appendix_a_moment(2, literal=True).subs({gs.a: -1, gs.T: 1})
    der = gs.tail_moment(2).subs({gs.a: -1, gs.T: 1})
    assert abs(float(lit - der)) > 0.1
    assert float(gs.appendix_a_moment(2).subs({gs.a: -1, gs.T: 1}) - der) == pytest.approx(0, abs=1e-14)


# ---------------------------------------------------------------- (2.10)-(2.13)


def test_integrands_2_10_2_11_follow_from_vector_form():
    assert sp.expand(b.integrand_2_10_derived() - b.integrand_2_10_published()) == 0
    assert sp.expand(b.integrand_2_11_derived() - b.integrand_2_11_published()) == 0


def test_psi_2_12_agrees_except_shear_term_factor_two():
    d, p = b.split_terms(b.psi_derived()), b.split_terms(b.psi_published())
    assert eq(d["maxwellian"], p["maxwellian"])
    assert eq(d["eta2"], p["eta2"])
    assert not eq(d["D22"], p["D22"])
    assert eq(d["D22"], 2 * p["D22"])          # derived −√(2/π), printed −1/√(2π)


def test_phi_2_13_agrees():
    d, p = b.split_terms(b.phi_derived()), b.split_terms(b.phi_published())
    for part in ("maxwellian", "eta2", "D22"):
        assert eq(d[part], p[part]), part


def test_psi_phi_against_direct_quadrature():
    # independent of the moment machinery: Gauss–Hermite in ξ, z and quad in ζ, trace-free D̂
    T, av = 0.8, -0.35
    Dv = {b.D11: 0.3, b.D22: -0.5, b.D12: 0.1, b.D13: -0.2, b.D23: 0.25}
    Dv[b.D33] = -Dv[b.D11] - Dv[b.D22]
    par = {b.sigma: 1.0, b.B: 0.7, b.eta1: 0.2, b.eta2: -0.4, b.eta3: 0.3, **Dv}
    xh, wh = np.polynomial.hermite_e.hermegauss(8)                 # weight e^{−x²/2}
    X, Z = np.meshgrid(np.sqrt(T) * xh, np.sqrt(T) * xh, indexing="ij")
    W2 = np.outer(wh, wh) * T
    for integrand, closed in ((b.integrand_2_10_derived(), b.psi_derived()),
                              (b.integrand_2_11_derived(), b.phi_derived())):
        f = sp.lambdify((b.xi, b.zeta, b.z), integrand.subs(par).subs({b.a: av, b.T: T}), "numpy")
        val = si.quad(lambda zt: np.sum(W2 * f(X, zt, Z)) * np.exp(-zt**2 / (2 * T)), -av, np.inf)[0]
        ref = float(closed.subs(par).subs({b.a: av, b.T: T}))
        assert val == pytest.approx(ref, rel=1e-9)


# ---------------------------------------------------------------- (2.16)-(2.17)


def test_expansions_2_16_2_17_differ_exactly_as_reported():
    Y, tk, c, g = b.Y, b.tk, b.ck, b.g
    dpsi = sp.expand(b.psi_expanded_derived() - b.psi_expanded_published())
    expected = (sp.Rational(4, 3) / sp.sqrt(sp.pi) * Y**3 * tk**3
                - (sp.sqrt(2 / sp.pi) - 1 / sp.sqrt(2 * sp.pi)) * b.B * g * tk * c)
    assert eq(dpsi, expected)
    dphi = sp.expand(b.phi_expanded_derived() - b.phi_expanded_published())
    assert eq(dphi, 2 * sp.sqrt(2) * Y**3 * tk**3)
    # no η₂ (σ̄u') term survives at this order; the next ψ term is O(ε)
    assert not b.psi_expanded_derived().has(b.gbar)
    assert sp.expand(b.psi_expanded_derived(5) - b.psi_expanded_derived(4)) != 0


def test_cubic_coefficient_sign_from_exact_psi():
    x = sp.Symbol("x")
    psi0 = b.split_terms(b.psi_derived())["maxwellian"].subs(b.a, x * sp.sqrt(2 * b.T))
    assert eq(sp.diff(psi0, x, 3).subs(x, 0) / 6, sp.Rational(2, 3) / sp.sqrt(sp.pi))   # positive


# ---------------------------------------------------------------- (2.18)-(2.23)


def test_moments_2_18_2_19_and_ratio_2_20():
    m = b.wall_moments()
    mt, mn = b.m_published()
    assert eq(m["M_t"], mt) and eq(m["M_N"], mn)
    assert eq(m["D"], b.d_published())
    assert eq(b.stress_ratio_derived(), b.stress_ratio_published())


def test_flux_2_21_drops_an_order_eps_three_halves_term():
    kept, dropped, orders = b.flux_split()
    assert eq(kept, b.flux_published())
    pre = sp.Rational(1, 2) * (1 + b.e_w) * b.rho * b.chi * b.T ** sp.Rational(3, 2) * b.SQ2PI
    assert eq(dropped, -pre * sp.Rational(3, 4) * (1 - b.e_w) * A_CYL * b.v**2 / b.T)
    assert eq(b.flux_exact(), kept + dropped)
    assert sorted(orders.values()) == [6]                       # λ⁶ = ε^{3/2}


def test_max_stress_ratio_2_22():
    us, val, curv = b.max_stress_ratio_derived()
    up, vp = b.max_stress_ratio_published()
    assert eq(us, up) and eq(val, vp)
    assert float(curv.subs(b.theta, 0.3)) < 0


def test_small_and_large_slip_limits():
    sn = b.in_u(b.stress_ratio_derived())
    slope = sp.limit(sn / b.u, b.u, 0)
    assert eq(slope, b.SQ2PI * A_CYL)                            # Richman–Chou linear slope
    assert eq(sp.series(sn, b.u, 0, 3).removeO(), b.SQ2PI * A_CYL * b.u)
    assert sp.limit(sn, b.u, sp.oo) == 0
    assert eq(sp.limit(sn * b.u, b.u, sp.oo), 3 * b.SQ2PI * A_CYL / sp.sin(b.theta) ** 2)
    qn = b.in_u(b.flux_ratio_derived())
    assert eq(qn.subs(b.u, 0), b.zero_slip_flux_ratio_exact())   # exact at v = 0
    assert eq(qn.subs(b.u, 0), -b.SQ2PI * b.theta / sp.sin(b.theta) * (1 - b.e_w))


def test_flux_limit_2_23_is_a_supremum():
    assert eq(b.flux_limit_derived(), b.flux_limit_published())
    assert eq(b.flux_limit_derived(elastic=False), b.flux_limit_published())
    q = sp.lambdify((b.u, b.theta, b.e_w), b.in_u(b.flux_ratio_derived()))
    uu = np.linspace(0, 50, 400)
    for th, e in ((0.2, 1.0), (0.7, 0.9)):
        vals = q(uu, th, e)
        lim = float(b.flux_limit_published().subs(b.theta, th))
        assert np.all(np.diff(vals) > 0) and np.all(vals < lim)


# ---------------------------------------------------------------- (2.24)-(2.25)


def test_random_spheres_2_24_and_margin_note_on_2_25():
    sn = b.in_u(b.stress_ratio_derived("spheres"))
    assert eq(sn, b.sphere_stress_ratio_published())
    qn = b.in_u(b.flux_ratio_derived("spheres"))
    assert not eq(qn, b.sphere_flux_ratio_published())          # printed 2/√π
    assert eq(qn, b.sphere_flux_ratio_published(b.SQ2PI))      # margin note √(2/π)
    # flat-wall limit of the zero-slip flux: −√(2/π)(1 − e_w)
    z0 = b.zero_slip_flux_ratio_exact("spheres")
    assert eq(sp.limit(z0, b.theta, 0), -b.SQ2PI * (1 - b.e_w))
    assert eq(qn.subs(b.u, 0), z0)
    # small-slip slope of (2.24)
    c = sp.cos(b.theta)
    assert eq(sp.limit(sn / b.u, b.u, 0), b.SQ2PI * sp.Rational(2, 3) * (1 - c) * (2 + c) / (1 + c))


@pytest.mark.parametrize("geometry", ["cylinders", "spheres"])
def test_direct_quadrature_of_unexpanded_distribution(geometry):
    sn = sp.lambdify((b.u, b.theta), b.in_u(b.stress_ratio_derived(geometry)))
    qn = sp.lambdify((b.u, b.theta, b.e_w), b.in_u(b.flux_ratio_derived(geometry)))
    printed = sp.lambdify((b.u, b.theta, b.e_w), b.sphere_flux_ratio_published())
    e = 0.9
    for th in (0.1, 0.2):
        r0 = b.numeric_wall_average(geometry, th, 0.0, e)
        assert r0["energy_flux"] == pytest.approx(qn(0.0, th, e), rel=1e-12)       # exact at v = 0
        for uu in (0.5, 1.0):
            r = b.numeric_wall_average(geometry, th, uu, e)
            assert r["stress_ratio"] == pytest.approx(sn(uu, th), rel=3 * th**2)
            err = abs(r["energy_flux"] - qn(uu, th, e))
            assert err < 2e-3
            if geometry == "spheres":
                assert abs(r["energy_flux"] - printed(uu, th, e)) > 10 * err


# ---------------------------------------------------------------- report


def test_report_covers_every_equation_with_expected_status():
    rep = bumpy_report()
    eqs = [r["equation"] for r in rep]
    assert eqs == ["2.10", "2.11", "2.12", "2.13", "2.16", "2.17", "2.18", "2.19", "2.20", "2.21", "2.22",
                   "2.23", "2.24", "2.25"]
    status = {r["equation"]: r["status"] for r in rep}
    assert {k for k, s in status.items() if s == "differs"} == {"2.12", "2.16", "2.17", "2.25"}
    for r in rep:
        assert set(r) == {"equation", "status", "detail", "derived"}
        assert r["derived"]
        if r["status"] == "agrees":
            assert "identical" in r["detail"] or "equal after simplification" in r["detail"]


# ---------------------------------------------------------------- generated kernels


WALLS = {"cylinders": BumpyFrictionlessWall, "spheres": SphereBumpsWall}


@pytest.fixture(scope="module", params=sorted(b.KERNEL_FILES))
def kernels(request):
    src = b.generate_bumpy_kernels(request.param)
    ns = {}
    exec(compile(src, f"<{request.param} kernels>", "exec"), ns)
    return request.param, src, ns


def test_generated_header(kernels):
    _, src, _ = kernels
    lines = src.splitlines()
    assert lines[0] == "# generated by granulex.symbolic.bumpy.generate_bumpy_kernels — do not edit"
    assert lines[1] == f"# sympy {sp.__version__}"
    assert lines[2].startswith("# inputs: ")


def test_generated_kernels_match_lambdify_and_walls(kernels):
    geometry, _, ns = kernels
    exprs = b.bumpy_kernel_expressions(geometry)
    generated = b.KERNEL_FILES[geometry].docs
    assert set(generated) <= set(exprs) and all(name in ns for name in generated)
    lam = {name: sp.lambdify(args, ex, "numpy") for name, (args, ex) in exprs.items()}
    ratios = np.linspace(0.0, 5.0, 26)
    e, h = 0.9, 1e-30
    for st in np.linspace(0.1, 0.8, 8):
        wall = WALLS[geometry](st / (1 - st), 0.0, e)       # sin θ = d/(d + 1), no gap
        assert wall.sin_theta == pytest.approx(st, rel=1e-14)
        for w in (0.5, 1.0, 2.0):
            v = ratios * w
            for name in generated:
                args = (v, w, st) if name.startswith("stress") else (v, w, st, e)
                np.testing.assert_allclose(ns[name](*args), lam[name](*args), rtol=1e-12, atol=1e-12)
            ref = {
                "stress_ratio": wall.stress_ratio(v, w),
                "stress_ratio_dv": wall.stress_ratio(v + 1j * h, w).imag / h,      # complex step
                "stress_ratio_dw": wall.stress_ratio(v, w + 1j * h).imag / h,
                "energy_flux": wall.energy_flux(v, w),
                "energy_flux_dv": wall.energy_flux(v + 1j * h, w).imag / h,
                "energy_flux_dw": wall.energy_flux(v, w + 1j * h).imag / h,
                # generated for spheres, written out as the normal part of (2.18) for cylinders
                "normal_stress_factor": wall.normal_stress_factor(v, w),
            }
            for name, r in ref.items():
                args = (v, w, st) if name.startswith("stress") else (v, w, st, e)
                np.testing.assert_allclose(lam[name](*args), r, rtol=1e-12, atol=1e-12, err_msg=name)
        if geometry == "cylinders":
            smax, umax = wall.max_stress_ratio()
            assert ns["stress_ratio"](umax, 1.0, st) == pytest.approx(smax, rel=1e-12)

"""Binary-mixture closures (thesis §3.2): exact (Jenkins–Mancini) and simplified (Arnarson–Jenkins).

The symbolic perturbation (granulex/symbolic/mixture.py) is cached; the whole file runs in ~15 s.
"""

import numpy as np
import pytest
import sympy as sp

from granulex.closures.mixture import (
    ExactMixtureTheory,
    G_cs,
    SimplifiedMixtureTheory,
    buoyancy_coefficient,
    mass_coefficient,
    no_segregation_mass_ratio,
    R_coefficient,
)
from granulex.closures.radial_distribution import CarnahanStarling
from granulex.closures.restitution import JenkinsZhang
from granulex.closures.transport import JenkinsRichman
from granulex.core.errors import SceneError
from granulex.symbolic import mixture as sym

NU = np.array([0.02, 0.1, 0.25, 0.4, 0.55])


def species(dr, dm, **kw):
    """Theory objects for δr = r_A/r_B − 1 and δm = (m_A − m_B)/m_AB."""
    return dict(size_ratio=1.0 + dr, mass_ratio=(1.0 + dm) / (1.0 - dm), **kw)


# --------------------------------------------------------------------------- identical species
@pytest.mark.parametrize("fraction_A", [0.1, 0.5, 0.8])
def test_identical_species_reduce_to_jenkins_richman(fraction_A):
    ex = ExactMixtureTheory(restitution=0.85)
    jr, G = JenkinsRichman(), CarnahanStarling().G(NU)
    nA, nB, T = fraction_A * NU, (1 - fraction_A) * NU, 1.7
    np.testing.assert_allclose(ex.pressure(nA, nB, T), jr.pressure(NU, G) * T, rtol=1e-12)
    np.testing.assert_allclose(ex.viscosity(nA, nB, T), jr.viscosity(NU, G) * T**0.5, rtol=1e-12)
    np.testing.assert_allclose(ex.conductivity(nA, nB, T), jr.conductivity(NU, G) * T**0.5, rtol=1e-12)
    np.testing.assert_allclose(ex.dissipation(nA, nB, T), jr.dissipation(NU, G, 0.85) * T**1.5, rtol=1e-12)
    for gij in ex.radial_distribution(nA, nB).values():
        np.testing.assert_allclose(gij, CarnahanStarling().g0(NU), rtol=1e-13)
    # no thermal diffusion and no segregation between identical spheres
    assert np.max(np.abs(ex.thermal_diffusion(nA, nB))) < 1e-14
    assert np.max(np.abs(ex.segregation_gradient(nA, nB, 1.3, 0.4, gravity=0.6))) < 1e-13
    PA, PB = ex.partial_pressures(nA, nB, T)
    np.testing.assert_allclose(PA + PB, ex.pressure(nA, nB, T), rtol=1e-13)


def test_frictional_pairs_use_the_jenkins_zhang_effective_restitution():
    ex = ExactMixtureTheory(restitution=0.9, friction=0.2, tangential_restitution=0.3)
    e_eff = JenkinsZhang().e_eff(0.9, 0.2, 0.3)
    assert ex.e_eff == {"AA": e_eff, "AB": e_eff, "BB": e_eff} and e_eff < 0.9
    jr, G = JenkinsRichman(), CarnahanStarling().G(NU)
    np.testing.assert_allclose(ex.dissipation(0.4 * NU, 0.6 * NU), jr.dissipation(NU, G, e_eff), rtol=1e-12)


# --------------------------------------------------------------------------- exact theory internals
@pytest.mark.parametrize("terms", [1, 2])
def test_numerical_exact_theory_matches_the_symbolic_transcription(terms):
    ex = ExactMixtureTheory(**species(0.3, -0.2, restitution={"AA": 0.9, "AB": 0.8, "BB": 0.7}),
                            diffusion_terms=terms)
    e = sym.exact_expressions(terms)
    args = [sym.nA, sym.nB, sym.rA, sym.rB, sym.mA, sym.mB]
    gAB = e["gamma_pair"]["A", "B"] + e["gamma_pair"]["B", "A"]
    f = sp.lambdify(args, [e["P"], e["eta"], e["kappa"], e["KT"], gAB], "numpy")
    nA, nB = np.array([0.05, 0.2]), np.array([0.25, 0.15])
    n = [nA / ex.v["A"], nB / ex.v["B"]]
    P, eta, kappa, KT, gAB = f(*n, ex.r["A"], ex.r["B"], ex.m["A"], ex.m["B"])
    c = np.pi / 6
    np.testing.assert_allclose(ex.pressure(nA, nB), c * P, rtol=1e-12)
    np.testing.assert_allclose(ex.viscosity(nA, nB), c * eta, rtol=1e-12)
    np.testing.assert_allclose(ex.conductivity(nA, nB), c * kappa, rtol=1e-12)
    np.testing.assert_allclose(ex.thermal_diffusion(nA, nB), KT, rtol=1e-12)
    np.testing.assert_allclose(ex.dissipation_pairs(nA, nB)["AB"], c * gAB * (1 - 0.8), rtol=1e-12)


def test_chemical_potential_and_appendix_d_are_consistent_with_the_pressure():
    r = sym.exact_theory_checks()
    for key in ("gibbs_duhem_A", "gibbs_duhem_B", "maxwell", "bmcsl", "D1", "D2", "D3", "D4"):
        assert abs(r[key]) < 1e-25, key
    assert abs(r["D3_as_printed"]) > 1.0  # the printed sign of the ξ₂³ bracket is wrong


def test_numerical_appendix_d_equals_complex_step_derivatives():
    ex = ExactMixtureTheory(**species(0.25, 0.15))
    a, b, h = np.array([0.12, 0.3]), np.array([0.2, 0.05]), 1e-30
    vA, vB = ex.v["A"], ex.v["B"]
    dPA, dPB = ex.pressure_derivatives(a, b)
    np.testing.assert_allclose(dPA, 6 / np.pi * vA * ex.pressure(a + 1j * h, b).imag / h, rtol=1e-12)
    np.testing.assert_allclose(dPB, 6 / np.pi * vB * ex.pressure(a, b + 1j * h).imag / h, rtol=1e-12)
    dmuAA, dmuAB = ex.chemical_potential_derivatives(a, b)
    np.testing.assert_allclose(dmuAA, vA * ex.chemical_potential(a + 1j * h, b).imag / h, rtol=1e-12)
    np.testing.assert_allclose(dmuAB, vB * ex.chemical_potential(a, b + 1j * h).imag / h, rtol=1e-12)
    # Gibbs–Duhem: n_A dμ_A + n_B dμ_B = dP at constant T
    nA, nB = ex.number_densities(a, b)
    dmuBA = vA * ex.chemical_potential(a + 1j * h, b, "B").imag / h
    np.testing.assert_allclose(nA * dmuAA + nB * dmuBA, dPA, rtol=1e-12)


@pytest.mark.parametrize("gravity", [0.0, 0.8])
def test_species_gradients_satisfy_the_diffusion_and_momentum_balances(gravity):
    ex = ExactMixtureTheory(**species(0.2, -0.3))
    a, b, T, dT = np.array([0.1, 0.25]), np.array([0.2, 0.1]), 1.4, np.array([0.3, -0.5])
    dnA, dnB = ex.number_density_gradients(a, b, T, dT, gravity)
    nA, nB = ex.number_densities(a, b)
    rho = nA * ex.m["A"] + nB * ex.m["B"]
    dPA, dPB = ex.pressure_derivatives(a, b)
    P = ex.pressure(a, b, T) * 6 / np.pi
    dP = dPA * dnA * T + dPB * dnB * T + P / T * dT                     # (3.50) left side
    np.testing.assert_allclose(dP, -rho * gravity, atol=1e-12)
    res = ex.diffusion_residual(a, b, T, dnA, dnB, dT, -rho * gravity * np.pi / 6)
    assert np.max(np.abs(res)) < 1e-12


def test_exchanging_species_A_and_B():
    e = {"AA": 0.95, "AB": 0.85, "BB": 0.7}
    ab = ExactMixtureTheory(size_ratio=1.3, mass_ratio=0.6, restitution=e)
    ba = ExactMixtureTheory(size_ratio=1 / 1.3, mass_ratio=1 / 0.6, restitution={"AA": 0.7, "AB": 0.85, "BB": 0.95})
    a, b, T, dT, g = np.array([0.05, 0.2]), np.array([0.3, 0.15]), 1.2, 0.4, 0.9
    for name in ("pressure", "viscosity", "conductivity", "dissipation"):
        np.testing.assert_allclose(getattr(ab, name)(a, b, T), getattr(ba, name)(b, a, T), rtol=1e-12)
    np.testing.assert_allclose(ab.thermal_diffusion(a, b), -ba.thermal_diffusion(b, a), rtol=1e-12)
    dA, dB = ab.number_density_gradients(a, b, T, dT, g)
    eB, eA = ba.number_density_gradients(b, a, T, dT, g)
    np.testing.assert_allclose([dA, dB], [eA, eB], rtol=1e-10)
    gab, gba = ab.radial_distribution(a, b), ba.radial_distribution(b, a)
    np.testing.assert_allclose(gab["AA"], gba["BB"], rtol=1e-14)
    # simplified theory: x → −x, δr → −δr, δm → −δm
    s1, s2 = SimplifiedMixtureTheory(**species(0.1, 0.05)), SimplifiedMixtureTheory(**species(-0.1, -0.05))
    G = G_cs(NU)
    for name in ("pressure", "viscosity", "conductivity"):
        np.testing.assert_allclose(getattr(s1, name)(NU, G, x=0.2), getattr(s2, name)(NU, G, x=-0.2), rtol=1e-14)
    np.testing.assert_allclose(s1.x_gradient(0.2, NU, 0.3, 0.5), -s2.x_gradient(-0.2, NU, 0.3, 0.5), rtol=1e-12)


def test_exact_theory_is_complex_step_safe():
    ex = ExactMixtureTheory(**species(0.2, 0.1, restitution=0.8))
    b, h = 0.2, 1e-30
    for f in (ex.pressure, ex.viscosity, ex.conductivity, ex.dissipation, ex.thermal_diffusion,
              lambda a, b: ex.segregation_gradient(a, b, 1.0, 0.3, 0.5)):
        a = np.array([0.1, 0.3])
        cs = f(a + 1j * h, b).imag / h
        fd = (f(a + 1e-6, b) - f(a - 1e-6, b)) / 2e-6
        np.testing.assert_allclose(cs, fd, rtol=1e-6)


# --------------------------------------------------------------------------- exact vs simplified
def _errors(h, terms, dr0=1.0, dm0=-0.7, nu=0.3, x=0.15, T=1.2, dT=0.4, g=0.7, c_m=None, b_m=None):
    dr, dm = dr0 * h, dm0 * h
    ex = ExactMixtureTheory(**species(dr, dm), diffusion_terms=terms)
    si = SimplifiedMixtureTheory(**species(dr, dm), diffusion_terms=terms)
    a, b = ex.volume_fractions(nu, x)
    G = G_cs(nu)
    dx_ex = ex.segregation_gradient(a, b, T, dT, g)
    dx_si = si.x_gradient(x, nu, 0.5 * dT / T, g / T)
    if c_m is not None:  # a trial form of the segregation equation
        dx_si = -0.5 * (1 - 4 * x**2) * (0.5 * dT / T * (R_coefficient(nu) * dr + c_m(nu) * dm) + g / T * b_m(nu) * dm)
    return np.array([
        dx_ex - dx_si,
        ex.pressure(a, b, T) - si.pressure(nu, G, x=x) * T,
        ex.viscosity(a, b, T) - si.viscosity(nu, G, x=x) * T**0.5,
        ex.conductivity(a, b, T) - si.conductivity(nu, G, x=x) * T**0.5,
        ex.dissipation(a, b, T) - si.dissipation(nu, G, 0.9, x=x) * T**1.5,
    ]), dx_ex


@pytest.mark.parametrize("terms", [1, 2])
@pytest.mark.parametrize("state", [dict(nu=0.3, x=0.15), dict(nu=0.1, x=-0.3, dr0=-0.5, dm0=1.0),
                                   dict(nu=0.45, x=0.0, g=0.0)])
def test_exact_and_simplified_agree_to_first_order(terms, state):
    h = 0.01
    e1, dx = _errors(h, terms, **state)
    e2, _ = _errors(h / 2, terms, **state)
    ratio = np.abs(e1 / e2)
    assert np.all((ratio > 3.6) & (ratio < 4.4)), ratio            # error ∝ h²
    assert np.all(np.abs(e1) < 10 * h**2)
    assert abs(dx) > 10 * abs(e1[0])                                # first-order segregation is captured


def test_the_printed_segregation_equation_is_not_first_order_accurate():
    # (3.60) as printed: δm coefficient 105/116 and gravity term (179/29)G (g/w²)δm
    printed = dict(c_m=lambda nu: 105 / 116 + 0 * nu, b_m=lambda nu: 179 / 29 * G_cs(nu))
    e1, _ = _errors(0.02, 1, **printed)
    e2, _ = _errors(0.01, 1, **printed)
    assert 1.8 < abs(e1[0] / e2[0]) < 2.2                           # error ∝ h: wrong at first order
    # the two-term t_A0 of (3.48) is not what the published coefficients perturb
    def mixed(h):
        ex = ExactMixtureTheory(**species(h, -0.7 * h), diffusion_terms=2)
        si = SimplifiedMixtureTheory(**species(h, -0.7 * h), diffusion_terms=1)
        a, b = ex.volume_fractions(0.3, 0.15)
        return ex.segregation_gradient(a, b, 1.0, 0.4, 0.0) - si.x_gradient(0.15, 0.3, 0.2, 0.0)

    assert 1.8 < abs(mixed(4e-4) / mixed(2e-4)) < 2.2


def test_zeta_form_matches_the_exact_theory_to_first_order():
    def err(h):
        dr, dm = h, 0.6 * h
        ex, si = ExactMixtureTheory(**species(dr, dm), diffusion_terms=1), SimplifiedMixtureTheory(**species(dr, dm))
        nu, x, T, dT, g = 0.28, 0.1, 1.0, 0.3, 0.5
        a, b = ex.volume_fractions(nu, x)
        nA, nB = ex.number_densities(a, b)
        nbar = 1.1 * (nA + nB)
        tilde = (ex.v["A"] * nbar, ex.v["B"] * nbar)
        zeta = 0.5 * (nA - nB) / nbar
        fA, fB = si.number_fractions(zeta, nu, tilde)                      # (3.64)-(3.65)
        assert fA == pytest.approx(0.5 + x, rel=1e-12) and fB == pytest.approx(0.5 - x, rel=1e-12)
        dnA, dnB = ex.number_density_gradients(a, b, T, dT, g)
        dzeta_ex = 0.5 * (dnA - dnB) / nbar
        return dzeta_ex - si.zeta_gradient(zeta, nu, 0.5 * dT / T, g / T, tilde)

    assert 3.6 < abs(err(0.02) / err(0.01)) < 4.4


# --------------------------------------------------------------------------- derivation vs print
def test_derived_simplified_coefficients_equal_the_published_ones():
    p = sym.perturbation(1)
    pub, G = sym.published(), sym.G_cs
    assert p.zeroth_dxdy == 0 and p.x_free
    for key in ("P", "eta", "kappa", "gamma"):                          # (3.56)-(3.59)
        assert all(sp.simplify(a - b) == 0 for a, b in zip(p.relative[key], pub["relative"][key])), key
    assert sp.simplify(p.R - pub["R"]) == 0                             # R(ν) as printed
    assert sp.simplify(p.c_m - sp.Rational(105, 116) - sp.Rational(179, 29) * G) == 0
    assert sp.limit(p.c_m, sym.nu, 0) == sp.Rational(105, 116)
    assert p.b_m == 1                                                   # barometric: (g/w²)δm
    assert sp.simplify(p.b_r + 6 * sym.nu * sym.H_cs / (1 + 4 * G + 4 * sym.nu * sym.H_cs)) == 0
    # the closed forms hard-coded in closures/mixture.py
    nus = np.linspace(0.01, 0.6, 13)
    for expr, f in ((p.R, R_coefficient), (p.c_m, mass_coefficient), (p.b_r, buoyancy_coefficient)):
        np.testing.assert_allclose(sp.lambdify(sym.nu, expr, "numpy")(nus), f(nus), rtol=1e-12)


def test_two_term_diffusion_changes_58_into_59():
    p = sym.perturbation(2)
    G = sym.G_cs
    assert sp.simplify(p.c_m - sp.Rational(105, 118) - sp.Rational(362, 59) * G) == 0
    assert sp.limit(p.R, sym.nu, 0) == sp.Rational(10, 59)
    nus = np.linspace(0.01, 0.6, 7)
    np.testing.assert_allclose(sp.lambdify(sym.nu, p.R, "numpy")(nus), R_coefficient(nus, 2), rtol=1e-12)
    np.testing.assert_allclose(sp.lambdify(sym.nu, p.c_m, "numpy")(nus), mass_coefficient(nus, 2), rtol=1e-12)


def test_no_segregation_mass_ratio():
    nus = np.linspace(0.3, 0.55, 6)
    assert np.all(np.abs(no_segregation_mass_ratio(nus) - 0.38) < 0.01)   # "≈ 0.38 when ν > 0.2"
    assert no_segregation_mass_ratio(0.2) == pytest.approx(0.350, abs=2e-3)
    assert no_segregation_mass_ratio(1e-8) == pytest.approx(-4 / 21, rel=1e-6)
    # the printed reading −116 R/105 is far from 0.38
    assert -116 * R_coefficient(0.3) / 105 == pytest.approx(2.286, abs=1e-3)
    # at that ratio neither theory segregates in a temperature gradient alone
    nu, dr = 0.35, 0.01
    dm = no_segregation_mass_ratio(nu) * dr
    si = SimplifiedMixtureTheory(**species(dr, dm))
    assert abs(si.x_gradient(0.1, nu, 0.5)) < 1e-15
    ex = ExactMixtureTheory(**species(dr, dm), diffusion_terms=1)
    ex0 = ExactMixtureTheory(**species(dr, 0.0), diffusion_terms=1)
    a, b = ex.volume_fractions(nu, 0.1)
    a0, b0 = ex0.volume_fractions(nu, 0.1)
    assert abs(ex.segregation_gradient(a, b, 1.0, 1.0)) < 0.02 * abs(ex0.segregation_gradient(a0, b0, 1.0, 1.0))


def test_mean_restitution_makes_the_simplified_dissipation_exact():
    si = SimplifiedMixtureTheory(**species(0.1, 0.05, restitution={"AA": 0.95, "AB": 0.85, "BB": 0.75}))
    e_bar = si.mean_restitution(0.3, x=0.2)
    ex = ExactMixtureTheory(si.size_ratio, si.mass_ratio, si.restitution)
    a, b = ex.volume_fractions(0.3, 0.2)
    assert si.dissipation(0.3, G_cs(0.3), e_bar, x=0.2) == pytest.approx(ex.dissipation(a, b), rel=1e-12)
    assert 0.75 < e_bar < 0.95


# --------------------------------------------------------------------------- metadata and errors
def test_names_families_and_validity():
    for cls, name in ((ExactMixtureTheory, "jenkins_mancini"), (SimplifiedMixtureTheory, "arnarson_jenkins")):
        assert cls.name == name and cls.family == "mixture_theory" and cls.reference.startswith("Eqs.")
        assert "nu" in cls.validity
    assert ExactMixtureTheory().check_validity(nu=[0.1, 0.6])  # beyond the declared range: a warning


@pytest.mark.parametrize("call, field", [
    (lambda: ExactMixtureTheory().pressure(-0.1, 0.2), "nu_A"),
    (lambda: ExactMixtureTheory().viscosity(0.3, np.array([0.1, 0.0])), "nu_B"),
    (lambda: ExactMixtureTheory().pressure(0.4, 0.3), "nu"),
    (lambda: ExactMixtureTheory().volume_fractions(0.3, 0.5), "x"),
    (lambda: ExactMixtureTheory.from_species(0.0, 1.0), "diameter_A"),
    (lambda: SimplifiedMixtureTheory.from_species(1.0, 0.0), "diameter_B"),
    (lambda: ExactMixtureTheory(size_ratio=0.0), "size_ratio"),
    (lambda: ExactMixtureTheory(restitution={"AA": 1.2, "AB": 0.9, "BB": 0.9}), "restitution.AA"),
    (lambda: SimplifiedMixtureTheory(x_bar=-0.7), "x_bar"),
    (lambda: SimplifiedMixtureTheory().x_gradient(0.6, 0.3, 0.1), "x"),
    (lambda: SimplifiedMixtureTheory().x_gradient(0.1, 0.64, 0.1), "nu"),
    (lambda: SimplifiedMixtureTheory().nu_tilde(0.3, 1.0), "number_fraction_bar"),
    (lambda: no_segregation_mass_ratio(0.7), "nu"),
])
def test_bad_inputs_raise_scene_errors_naming_the_field(call, field):
    with pytest.raises(SceneError) as err:
        call()
    assert err.value.field == field
    assert str(err.value).startswith(field)

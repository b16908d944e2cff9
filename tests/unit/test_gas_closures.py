"""Gas phase (granulex.gas) and gas–particle closures (granulex.closures.gas), thesis §4.1."""

from typing import ClassVar

import numpy as np
import pytest

import granulex
from granulex.core import registry
from granulex.closures import gas as cg
from granulex.gas import families as gf
from granulex.closures.radial_distribution import CarnahanStarlingTorquato
from granulex.core.errors import SceneError
from granulex.gas import GasPhase, gap_warnings
from granulex.core.units import ureg

RD = CarnahanStarlingTorquato()
EPS_M = 0.01


# --------------------------------------------------------------------------- gas phase
def test_air_at_one_atmosphere_and_293_K():
    air = GasPhase.air(pressure="1 atm", temperature="293 K")
    assert air.density == pytest.approx(1.20, abs=0.01)
    assert air.pressure == pytest.approx(101325.0)
    assert air.viscosity == pytest.approx(1.81e-5, rel=0.01)  # Sutherland's law
    assert 65e-9 <= air.mean_free_path <= 68e-9


def test_lubrication_cutoff_for_a_millimetre_sphere():
    air = GasPhase.air()
    eps = air.lubrication_cutoff("1 mm")
    assert eps == pytest.approx(9.76 * air.mean_free_path / 1e-3, rel=1e-12)
    assert 6.3e-4 < eps < 6.7e-4  # 9.76 × (65-68 nm) / 1 mm
    assert air.lubrication_cutoff(1e-3) == eps  # a bare number is SI metres


def test_gas_built_from_density_or_from_ideal_gas_state():
    by_state = GasPhase.create(viscosity="1.8e-5 Pa*s", pressure="100 kPa", temperature="300 K",
                               molar_mass="28 g/mol")
    assert by_state.density == pytest.approx(1e5 * 0.028 / (8.314462618 * 300), rel=1e-12)
    by_density = GasPhase.create(viscosity="1.8e-5 Pa*s", density="1.12 kg/m^3")
    assert by_density.pressure is None
    with pytest.raises(SceneError, match="gas.pressure"):
        by_density.mean_free_path
    # three of four complete the state
    inferred = GasPhase.create(viscosity="1.8e-5 Pa*s", density="1.2 kg/m^3", temperature="293 K",
                               molar_mass="28.9644 g/mol")
    assert inferred.pressure == pytest.approx(1.2 * 8.314462618 * 293 / 0.0289644)
    assert GasPhase.air(temperature="20 degC").temperature == pytest.approx(293.15)


def test_gap_diagnostics_and_warnings():
    air = GasPhase.air()
    sigma, T = 1e-3, 0.01  # 1 mm grains with 0.1 m/s fluctuations
    h_c = air.compressibility_gap(sigma, T)
    assert h_c == pytest.approx(np.sqrt(air.viscosity * sigma * np.sqrt(T) / air.pressure), rel=1e-12)
    E, nu_p = 70e9, 0.22  # glass
    e_star = E / (2 * (1 - nu_p**2))
    h_d = air.elasticity_gap(sigma, T, E, nu_p)
    assert h_d == pytest.approx((np.sqrt(2) * air.viscosity * sigma**1.5 * np.sqrt(T) / (np.pi * e_star)) ** 0.4)
    cutoff = air.lubrication_cutoff(sigma) * sigma
    assert h_c < cutoff and h_d < cutoff
    assert gap_warnings(air, sigma, T, E, nu_p) == []
    # fast (T = 100 m²/s²) and soft (E = 1 MPa) grains: both gaps exceed ε_m σ = 9.76 λ_g
    hot = gap_warnings(air, sigma, 100.0, "1 MPa", 0.45)
    assert len(hot) == 2 and "h_c" in hot[0] and "(Eq. 4.5)" in hot[0] and "h_d" in hot[1]


@pytest.mark.parametrize("kwargs, field", [
    (dict(pressure="-1 atm"), "gas.pressure"),
    (dict(pressure="2 m"), "gas.pressure"),
    (dict(pressure=101325), "gas.pressure"),  # no unit
    (dict(temperature="-3 K"), "gas.temperature"),
    (dict(temperature="1 atm"), "gas.temperature"),
])
def test_bad_air_inputs_name_the_field(kwargs, field):
    with pytest.raises(SceneError) as err:
        GasPhase.air(**kwargs)
    assert err.value.field == field and field in str(err.value)


def test_density_inconsistent_with_ideal_gas_law():
    with pytest.raises(SceneError) as err:
        GasPhase.create(viscosity="1.8e-5 Pa*s", density="1.5 kg/m^3", pressure="1 atm",
                        temperature="293 K", molar_mass="28.96 g/mol")
    assert err.value.field == "gas.density" and "ideal-gas" in str(err.value) and "1.5 kg/m^3" in str(err.value)
    # rounded but consistent inputs are accepted
    GasPhase.create(viscosity="1.8e-5 Pa*s", density="1.20 kg/m^3", pressure="1 atm",
                    temperature="293 K", molar_mass="28.96 g/mol")


def test_other_bad_gas_inputs():
    with pytest.raises(SceneError, match="gas.viscosity"):
        GasPhase.create(viscosity="1.8e-5 m", density="1.2 kg/m^3")
    with pytest.raises(SceneError, match="gas.molar_mass"):
        GasPhase.create(viscosity="1.8e-5 Pa*s", pressure="1 atm", temperature="293 K")
    with pytest.raises(SceneError, match="gas.pressure"):
        GasPhase.from_table({"preset": "air", "pressure": "3 kg"})
    with pytest.raises(SceneError, match="sigma"):
        GasPhase.air().lubrication_cutoff("1 s")


# --------------------------------------------------------------------------- viscous dissipation
NU_VK = np.linspace(0.1, 0.4, 13)


def test_R_diss_tends_to_its_stokes_limit():
    vk, st = cg.VerbergKoch(), cg.SanganiStokes()
    G = RD.G(NU_VK)
    stokes = st.R_diss(NU_VK, G, EPS_M)
    # the Re_T → 0 value printed in (4.7), recomputed independently
    expect = (1 + 3 / np.sqrt(2) * np.sqrt(NU_VK) + 135 / 64 * NU_VK * np.log(NU_VK) + 7.4221 * NU_VK
              + G * np.log(1 / EPS_M))
    assert np.allclose(stokes, expect, rtol=1e-14)
    for Re in (1e-3, 1e-6, 1e-9):
        assert np.allclose(vk.R_diss(NU_VK, G, EPS_M, Re), stokes, rtol=3 * Re)
    assert np.array_equal(vk.R_diss(NU_VK, G, EPS_M, 0.0), stokes)
    # with neither inertia nor lubrication (ε_m = 1), an isolated sphere: R_diss → 1 as ν → 0
    assert st.R_diss(1e-12, RD.G(1e-12), 1.0) == pytest.approx(1.0, abs=1e-5)


def test_branches_of_4_7_meet_at_Re_T0():
    vk = cg.VerbergKoch()
    G = RD.G(NU_VK)
    Re0 = vk.Re_T0(NU_VK)
    assert np.all((Re0 > 6) & (Re0 < 10))
    small = cg.R_diss_s(NU_VK, G, EPS_M) + cg.K_s(NU_VK) * Re0
    large = cg.R_diss_l(NU_VK, G, EPS_M) + cg.K_l(NU_VK) * Re0
    assert np.allclose(small, large, rtol=1e-13)
    below = vk.R_diss(NU_VK, G, EPS_M, Re0 * (1 - 1e-10))
    above = vk.R_diss(NU_VK, G, EPS_M, Re0 * (1 + 1e-10))
    assert np.allclose(below, above, rtol=1e-9)
    # below the switch the small-Re line is taken, above the large-Re one: R_diss is their minimum
    Re = np.linspace(0, 40, 81)[:, None]
    r = vk.R_diss(NU_VK, G, EPS_M, Re)
    lines = np.minimum(cg.R_diss_s(NU_VK, G, EPS_M) + cg.K_s(NU_VK) * Re,
                       cg.R_diss_l(NU_VK, G, EPS_M) + cg.K_l(NU_VK) * Re)
    assert np.allclose(r, lines, rtol=1e-14)
    assert np.all(np.diff(r, axis=0) > 0)


# --------------------------------------------------------------------------- drag
def test_R_drag_dilute_limit():
    drag = cg.KochSanganiCarman()
    assert drag.R_drag(0.0) == 1.0
    assert drag.R_drag(1e-10) == pytest.approx(1.0, abs=1e-4)
    assert drag.R_drag(1e-6) == pytest.approx(1 + 3 * np.sqrt(1e-6 / 2), rel=1e-4)


def test_drag_is_continuous_at_0_4():
    drag = cg.KochSanganiCarman()
    below, at = drag.R_drag(0.4 - 1e-12), drag.R_drag(0.4)
    assert abs(at - below) / at < 1e-9  # continuous to round-off (slope ≈ 139 × 1e-12)
    assert cg.CARMAN_OFFSET == pytest.approx(0.7, abs=0.025)  # the thesis's rounded constant
    nu = np.linspace(0.01, 0.6, 600)
    assert np.all(np.diff(drag.R_drag(nu)) > 0)

    class ThesisRounded(cg.KochSanganiCarman):
        carman_offset: ClassVar[float] = 0.7

    jump = ThesisRounded().R_drag(0.4) - ThesisRounded().R_drag(0.4 - 1e-12)
    assert 0.02 < abs(jump) < 0.025  # the printed 0.7 leaves a 0.12% step


def test_S_star_of_4_9():
    prod, drag = cg.KochSanganiProduction(), cg.KochSanganiCarman()
    nu = np.array([1e-8, 0.1, 0.3])
    G, R = RD.G(nu), drag.R_drag(nu)
    s = prod.S_star(nu, G, R)
    # S* = ν R_drag² / (2√π G (1 + 3.5 ν^½ + 5.9 ν)) with G = ν g₀  ->  1/(2√π) as ν -> 0
    assert s[0] == pytest.approx(1 / (2 * np.sqrt(np.pi)), rel=1e-3)
    g0 = (2 - nu) / (2 * (1 - nu) ** 3)  # Carnahan–Starling (ν < 0.49)
    assert np.allclose(s, R**2 / (2 * np.sqrt(np.pi) * g0 * (1 + 3.5 * np.sqrt(nu) + 5.9 * nu)), rtol=1e-12)


# --------------------------------------------------------------------------- dimensions
def test_rates_and_drag_coefficient_have_the_right_dimensions():
    mu = ureg.Quantity(1.8e-5, "Pa*s")
    T = ureg.Quantity(0.01, "m^2/s^2")
    sigma = ureg.Quantity(1.0, "mm")
    rho_s = ureg.Quantity(2500.0, "kg/m^3")
    slip = ureg.Quantity(0.1, "m/s")
    nu = 0.3
    G = float(RD.G(nu))
    R_drag = float(cg.KochSanganiCarman().R_drag(nu))
    beta = gf.drag_coefficient(mu, nu, sigma, R_drag)
    assert beta.check("[mass] / [length] ** 3 / [time]")
    assert (beta * slip).check("[force] / [length] ** 3")
    assert beta.to("kg/m^3/s").magnitude == pytest.approx(18 * 1.8e-5 * 0.3 * 0.49 * R_drag / 1e-6)
    R_diss = float(cg.VerbergKoch().R_diss(nu, G, EPS_M, 1.0))
    g_vis = gf.viscous_dissipation_rate(mu, T, nu, sigma, R_diss)
    assert g_vis.check("[power] / [length] ** 3")
    assert g_vis.to("W/m^3").magnitude == pytest.approx(54 * 1.8e-5 * 0.01 * 0.3 * R_diss / 1e-6)
    s_star = float(cg.KochSanganiProduction().S_star(nu, G, R_drag))
    g_rel = gf.relative_motion_production_rate(mu, nu, rho_s, sigma, T, s_star, slip**2)
    assert g_rel.check("[power] / [length] ** 3")
    assert g_rel.to("W/m^3").magnitude == pytest.approx(
        162 * 1.8e-5**2 * 0.3 * 0.49 * s_star * 0.01 / (2500 * 1e-9 * 0.1))
    Re = gf.reynolds_number(ureg.Quantity(1.2, "kg/m^3"), sigma, T, mu)
    assert Re.check("[]") and Re.to("").magnitude == pytest.approx(1.2 * 1e-3 * 0.1 / 1.8e-5)
    grad = ureg.Quantity(np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0]]), "1/s")
    stress = gf.mixture_stress(1.0, mu, grad)
    assert stress.check("[pressure]") and stress[0, 1].to("Pa").magnitude == pytest.approx(3.6e-5)


def test_stress_split_and_suspension_viscosity():
    hb = cg.HappelBrenner()
    assert hb.R_mu(0.0) == 1.0 and hb.R_mu(0.2) == pytest.approx(np.exp(0.916))
    shear = np.zeros((3, 3))
    shear[1, 0] = 2.0  # du_x/dy (∇u)_yx = 2 1/s
    Tgs, Tg = hb.stresses(0.3, 1.8e-5, shear)
    total = hb.R_mu(0.3) * 1.8e-5 * 2.0
    assert Tgs[0, 1] == pytest.approx(0.3 * total) and Tg[0, 1] == pytest.approx(0.7 * total)
    assert np.allclose(Tgs / 0.3, Tg / 0.7) and np.allclose(Tgs, Tgs.T)
    # traceless for any gradient (deviatoric form of 4.16)
    rng = np.random.default_rng(1)
    assert abs(np.trace(gf.mixture_stress(1.3, 2.0, rng.normal(size=(3, 3))))) < 1e-12
    a, b = gf.shear_stresses(0.3, hb.R_mu(0.3), 1.8e-5, 2.0)
    assert (a, b) == pytest.approx((Tgs[0, 1], Tg[0, 1]))


# --------------------------------------------------------------------------- complex step
def _check_complex_step(f, x, h=1e-30, d=1e-6):
    cs = np.imag(f(x + 1j * h)) / h
    fd = (f(x + d) - f(x - d)) / (2 * d)
    assert np.all(np.isfinite(cs))
    assert np.allclose(cs, fd, rtol=1e-6, atol=1e-9), (x, cs, fd)


@pytest.mark.parametrize("x", [0.12, 0.25, 0.38])
def test_complex_step_viscous_dissipation_in_nu(x):
    for clo in (cg.SanganiStokes(), cg.VerbergKoch()):
        for Re in (2.0, 20.0):  # both branches of (4.7)
            _check_complex_step(lambda nu: clo.R_diss(nu, RD.G(nu), EPS_M, Re), x)


@pytest.mark.parametrize("Re", [0.5, 3.0, 15.0, 35.0])
def test_complex_step_viscous_dissipation_in_Re_and_eps(Re):
    vk = cg.VerbergKoch()
    G = RD.G(0.3)
    _check_complex_step(lambda r: vk.R_diss(0.3, G, EPS_M, r), Re)
    _check_complex_step(lambda e: vk.R_diss(0.3, G, e, Re), EPS_M, d=1e-8)


@pytest.mark.parametrize("x", [0.05, 0.2, 0.39, 0.45, 0.55])
def test_complex_step_drag_production_viscosity(x):
    drag = cg.KochSanganiCarman()
    _check_complex_step(drag.R_drag, x)
    _check_complex_step(lambda nu: cg.KochSanganiProduction().S_star(nu, RD.G(nu), drag.R_drag(nu)), x)
    _check_complex_step(cg.HappelBrenner().R_mu, x)
    _check_complex_step(lambda nu: drag.beta(1.8e-5, nu, 1e-3), x)


# --------------------------------------------------------------------------- plug-ins
class WenYuLike(gf.Drag):
    """A user drag law, R_drag = (1 − ν)^(−3.65) (Wen–Yu's voidage exponent at Re → 0)."""

    name: ClassVar[str] = "test_wen_yu_like"
    reference: ClassVar[str] = "user-supplied"
    validity: ClassVar[dict] = {"nu": (0.0, 0.2)}

    def R_drag(self, nu):
        return (1.0 - nu) ** -3.65


def test_user_defined_drag_subclass():
    granulex.register("granulex.closures", "test_wen_yu_like")(WenYuLike)
    cls = registry.resolve("granulex.closures", "test_wen_yu_like", base=gf.Drag)
    drag = cls()
    assert drag.family == "drag" and drag.R_drag(0.0) == 1.0
    assert drag.beta(1.8e-5, 0.1, 1e-3) == pytest.approx(18 * 1.8e-5 * 0.1 * 0.81 * 0.9**-3.65 / 1e-6)
    assert drag.check_validity(nu=np.array([0.1, 0.3]))  # outside its declared range
    _check_complex_step(drag.R_drag, 0.1)
    with pytest.raises(TypeError):  # the family method is abstract
        type("Incomplete", (gf.Drag,), {})()


@pytest.mark.parametrize("cls, family", [
    (cg.SanganiStokes, "viscous_dissipation"), (cg.VerbergKoch, "viscous_dissipation"),
    (cg.KochSanganiCarman, "drag"), (cg.KochSanganiProduction, "relative_motion_production"),
    (cg.HappelBrenner, "suspension_viscosity"),
])
def test_closures_declare_name_reference_validity(cls, family):
    c = cls()
    assert isinstance(c, granulex.Closure) and c.family == family
    assert c.name and c.reference.startswith("Eq") and "nu" in c.validity
    assert c.describe()["name"] == c.name


def test_validity_reports_out_of_range_states():
    vk = cg.VerbergKoch()
    assert vk.check_validity(nu=np.array([0.2, 0.3]), Re_T=np.array([1.0, 30.0])) == []
    msgs = vk.check_validity(nu=np.array([0.05, 0.3]), Re_T=np.array([1.0, 50.0]))
    assert len(msgs) == 2 and "Eq. (4.7)" in msgs[0]

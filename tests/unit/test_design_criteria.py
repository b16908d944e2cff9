"""The design criteria of Chapter 7 (granulex.apps.design.criteria): each formula against an
independent evaluation, a limit, a dimensional identity or a statement of the thesis text."""

import math
import warnings

import numpy as np
import pytest

from granulex.apps.design import criteria as C
from granulex.closures import gas as cg
from granulex.closures.radial_distribution import CarnahanStarlingTorquato
from granulex.closures.transport import J
from granulex.core.errors import ClosureValidityWarning, SceneError, UnknownNameError
from granulex.gas import GasPhase
from granulex.gas import families as gf
from granulex.gas import simple_shear as ss
from granulex.geometries.walls import BumpyFrictionlessWall, FlatFrictionalWall

SQRT_PI = math.sqrt(math.pi)
SIGMA, RHO_S = 2e-3, 6710.0  # Appendix E: Nitinol spheres
H = 14e-3  # Appendix E: R_o − R_i − σ − (d_i + d_o)/2
AIR = GasPhase.air(pressure="0.5 atm", temperature="293 K")


def g0_carnahan_starling(nu):
    return (1 - nu / 2) / (1 - nu) ** 3


def number_density(nu, sigma=SIGMA):
    return 6 * nu / (math.pi * sigma**3)


# ------------------------------------------------------------------ (7.8)-(7.9), (7.2), (7.10)-(7.12)
def test_collision_frequency_is_the_hard_sphere_collision_rate_7_9():
    # f = n g₀ πσ² <|c_rel|> with the Maxwellian mean relative speed <|c_rel|> = 4 (T/π)^½
    nu, w = 0.3, 0.012
    expected = number_density(nu) * g0_carnahan_starling(nu) * math.pi * SIGMA**2 * 4 * w / SQRT_PI
    f = C.collision_frequency(nu, "1.2 cm/s", "2 mm")
    assert f.to("1/s").magnitude == pytest.approx(expected, rel=1e-12)
    assert C.collision_frequency(nu, w, SIGMA).magnitude == pytest.approx(expected, rel=1e-12)  # SI numbers
    # profiles (the measurement module evaluates it strip by strip)
    prof = C.collision_frequency(np.array([0.1, 0.3]), np.array([0.02, w]), SIGMA).magnitude
    assert prof.shape == (2,) and prof[1] == pytest.approx(expected, rel=1e-12)
    assert C.collision_frequency(nu, 0.0, SIGMA).magnitude == 0.0


def test_local_stokes_number_is_f_coll_times_tau_v_7_8():
    nu, w = 0.2, 0.03
    tau = RHO_S * SIGMA**2 / (18 * AIR.viscosity)
    assert C.viscous_relaxation_time(diameter="2 mm", particle_density="6.71 g/cm^3", gas=AIR).to("s").magnitude \
        == pytest.approx(tau, rel=1e-12)
    f = 24 / SQRT_PI * float(CarnahanStarlingTorquato().G(nu)) * w / SIGMA
    St = C.local_stokes_number(nu, w, diameter=SIGMA, particle_density=RHO_S, gas=AIR)
    assert St == pytest.approx(f * tau, rel=1e-12)


def test_design_stokes_number_and_wall_speed_invert_each_other():
    # St ≡ ρ_s σ² U/(18 µ_g H) (Appendix E)
    U = 0.004
    St = C.design_stokes_number("4 mm/s", gap="14 mm", diameter="2 mm", particle_density="6.71 g/cm^3", gas=AIR)
    assert St == pytest.approx(RHO_S * SIGMA**2 * U / (18 * AIR.viscosity * H), rel=1e-12)
    back = C.wall_speed_for_stokes_number(St, gap=H, diameter=SIGMA, particle_density=RHO_S, gas=AIR)
    assert back.to("m/s").magnitude == pytest.approx(U, rel=1e-12)


def test_R_diss_is_the_registered_closure_and_warns_outside_its_range_7_2():
    nu, eps, Re = 0.3, 0.01, 2.0
    G = float(CarnahanStarlingTorquato().G(nu))
    assert C.viscous_dissipation_coefficient(nu, eps_m=eps, Re_T=Re) == pytest.approx(
        float(cg.R_diss_s(nu, G, eps) + cg.K_s(nu) * Re), rel=1e-12)
    with pytest.warns(ClosureValidityWarning, match="sangani_stokes"):  # it neglects K Re_T: valid for Re_T ≤ 0.1
        R_s = C.viscous_dissipation_coefficient(nu, eps_m=eps, Re_T=Re, viscous_dissipation="sangani_stokes")
    assert R_s == pytest.approx(float(cg.R_diss_s(nu, G, eps)), rel=1e-12)
    with pytest.warns(ClosureValidityWarning, match="verberg_koch"):
        C.viscous_dissipation_coefficient(0.05, eps_m=eps)  # the fit (4.7) starts at ν = 0.1


def test_critical_stokes_number_limits_and_the_claim_of_section_7_2_1():
    R = 3.7
    # dilute limit G → 0: St_cr = (5/2)(3/ε_p − 1) R_diss
    assert C.critical_stokes_number(1e-9, R, eps_p=0.1) == pytest.approx(2.5 * 29 * R, rel=1e-7)
    # no anisotropy tolerated, no Stokes number is enough
    assert C.critical_stokes_number(0.3, R, eps_p=1e-9) > 1e9 * R
    # "(7.12) is much more stringent than (7.10) for any tolerance ε_p ≤ 20%": St_cr > 2 R_diss for every
    # ν; the densest case is the closest, where (1 + 8G/5)/(1 + 4G) → 2/5 gives St_cr/R_diss → 12.5
    nus = np.linspace(0.01, 0.6, 60)
    for eps_p in (0.05, 0.1, 0.2):
        ratio = np.array([C.critical_stokes_number(n, R, eps_p=eps_p) for n in nus]) / R
        assert ratio.min() > C.MAXWELLIAN_FACTOR * 5
    G = float(CarnahanStarlingTorquato().G(0.3))
    assert C.critical_stokes_number(0.3, R) == pytest.approx(2.5 * (30 * (1 + 1.6 * G) / (1 + 4 * G) - 1) * R)


def test_reynolds_numbers_7_3_and_7_13():
    # Re_T = ρ_g σ T^½/µ_g; with T^½ = xΓσ it is 18 (ρ_g/ρ_s) St x (the identity behind (7.4))
    shear, x = 12.0, 0.4
    St = shear * RHO_S * SIGMA**2 / (18 * AIR.viscosity)
    Re_T = C.fluctuation_reynolds_number(x * shear * SIGMA, diameter=SIGMA, gas=AIR)
    assert Re_T == pytest.approx(18 * AIR.density / RHO_S * St * x, rel=1e-12)
    assert C.relative_reynolds_number("3 cm/s", "1 cm/s", diameter="2 mm", gas=AIR) == pytest.approx(
        AIR.density * 0.02 * SIGMA / AIR.viscosity, rel=1e-12)
    assert C.relative_reynolds_number(0.01, 0.03, diameter=SIGMA, gas=AIR) < 0  # signed as printed


# ------------------------------------------------------------------ (7.7)
def test_drag_balance_is_the_gas_momentum_4_13_and_stokes_drag_when_dilute_7_7():
    nu, u_s, u_g = 0.3, 0.01, 0.05
    dPdx = C.drag_pressure_gradient(nu, "1 cm/s", "5 cm/s", diameter="2 mm", gas=AIR).to("Pa/m").magnitude
    R_drag = float(cg.KochSanganiCarman().R_drag(nu))
    # (4.13) for the gas in a uniform flow: (1 − ν) dP_g/dx = β (u_s − u_g)
    beta = gf.drag_coefficient(AIR.viscosity, nu, SIGMA, R_drag)
    assert (1 - nu) * dPdx == pytest.approx(beta * (u_s - u_g), rel=1e-12)
    # dilute: n Stokes drags 3πµσ(u_s − u_g) per unit volume
    nu0 = 1e-7
    dilute = C.drag_pressure_gradient(nu0, u_s, u_g, diameter=SIGMA, gas=AIR).magnitude
    assert dilute == pytest.approx(number_density(nu0) * 3 * math.pi * AIR.viscosity * SIGMA * (u_s - u_g), rel=1e-3)
    # what the drag experiments infer (§7.1.2) is the closure back
    assert C.inferred_drag_coefficient(f"{dPdx} Pa/m", nu, u_s, u_g, diameter=SIGMA, gas=AIR) == pytest.approx(R_drag)
    with pytest.raises(SceneError, match="gas_velocity"):
        C.inferred_drag_coefficient(dPdx, nu, u_s, u_s, diameter=SIGMA, gas=AIR)


# ------------------------------------------------------------------ (7.14)-(7.25)
def test_images_7_14_7_15_the_N_min_column_and_the_duration_of_7_25_agree():
    nu, U = 0.25, 0.004
    assert C.minimum_images(nu) == pytest.approx(700 / nu)
    F0 = C.tracking_frame_rate(wall_speed_difference=U, diameter=SIGMA).to("1/s").magnitude
    assert F0 == pytest.approx(2 * U / SIGMA)
    # at the image frequency of the simulations, (7.15) is (7.14)
    assert C.images_required(nu, F0, wall_speed_difference=U, diameter=SIGMA) == pytest.approx(700 / nu)
    # at any frame rate the images cover the duration N_min σ/(2U) that (7.25) adds to t_ss
    w = 0.001
    t_ss = C.relaxation_time(nu, w, wall_speed_difference=U, gap=H).to("s").magnitude
    t_mg = C.microgravity_time(nu, w, wall_speed_difference=U, gap=H, diameter=SIGMA).to("s").magnitude
    for F in (3.0, 10.0, 40.0):
        N = C.images_required(nu, f"{F} Hz", wall_speed_difference=f"{U} m/s", diameter="2 mm")
        assert N / F == pytest.approx(t_mg - t_ss, rel=1e-12)


def test_tracer_images_7_16_give_the_stated_confidence_by_monte_carlo():
    # N n Gaussian samples of variance T estimate ū_g within 5% with probability 95% when a_t = 1.96
    w, u_g, n = 0.02, 0.03, 5
    N = C.tracer_images_required(w, u_g, n, a_t=1.959964)
    assert N == pytest.approx((1.959964 / 0.05) ** 2 / n * w**2 / u_g**2)
    samples = int(round(N * n))
    rng = np.random.default_rng(7)
    means = rng.normal(u_g, w, size=(4000, samples)).mean(axis=1)
    inside = np.mean(np.abs(means - u_g) <= 0.05 * u_g)
    assert inside == pytest.approx(0.95, abs=0.012)
    # the thesis's a_t ≈ 2 is slightly conservative
    assert C.tracer_images_required(w, u_g, n) > N


def test_relaxation_time_7_24_carries_its_constant_and_scales_with_H_over_U():
    nu, U, w = 0.33, 0.5, 0.06
    G = float(CarnahanStarlingTorquato().G(nu))
    t = C.relaxation_time(nu, f"{w} m/s", wall_speed_difference=f"{U} m/s", gap="14 mm").to("s").magnitude
    assert t * U / H * (1 + 4 * G) * (w / U) == pytest.approx(42.0, rel=1e-12)
    # doubling every speed (same T*) halves the time; t_ss U/H depends on ν̄ and T* only
    assert C.relaxation_time(nu, 2 * w, wall_speed_difference=2 * U, gap=H).magnitude == pytest.approx(t / 2)


# ------------------------------------------------------------------ (7.37)-(7.41)
def test_residual_acceleration_fit_and_limit_7_38_7_39():
    assert C.residual_acceleration_coefficient(0.2) == pytest.approx(10.69 + 80.39 * 0.2 - 183.4 * 0.04)
    with pytest.warns(ClosureValidityWarning, match=r"\(7.38\)"):
        C.residual_acceleration_coefficient(0.45)
    nu, w, U = 0.2, 0.004, 0.02
    g_max = C.residual_acceleration_limit(nu, w, wall_speed_difference=U, diameter=SIGMA).to("m/s^2").magnitude
    # at the limit, (7.37) moves the centre line by exactly 5% of U
    Fr, T_star = g_max * SIGMA / U**2, (w / U) ** 2
    assert C.residual_acceleration_coefficient(nu) * Fr / math.sqrt(T_star) == pytest.approx(0.05, rel=1e-12)
    assert C.residual_acceleration_limit(nu, w, wall_speed_difference=U, diameter=SIGMA, coefficient=40.0).magnitude \
        == pytest.approx(g_max * C.residual_acceleration_coefficient(nu) / 40.0)


def test_linear_wall_coefficient_is_the_small_slip_slope_of_2_20():
    for gap in (0.0, 0.25, 0.5):
        wall = BumpyFrictionlessWall(bump_diameter=1.0, gap=gap, restitution=0.9)
        th = wall.theta
        # (2.20) at v → 0: S/N = √(2/π)(θ csc θ − cos θ) v/√T
        assert C.linear_wall_coefficient(wall) == pytest.approx(math.sqrt(2 / math.pi) * (th / math.sin(th)
                                                                                          - math.cos(th)), rel=1e-12)
    # a flat frictionless wall does not grip
    assert C.linear_wall_coefficient(FlatFrictionalWall(restitution=0.9, friction=0.0,
                                                        tangential_restitution=0.0)) == pytest.approx(0.0, abs=1e-12)


def test_simple_residual_coefficient_is_7_32_plus_7_36():
    nu, h, b_i, b_o = 0.25, 7.0, 0.37, 0.14
    G = float(CarnahanStarlingTorquato().G(nu))
    expected = 5 * SQRT_PI * h**2 / (64 * float(J(G)) * G) + h / ((b_i + b_o) * (1 + 4 * G))
    assert C.simple_residual_acceleration_coefficient(nu, gap_over_diameter=h, b_inner=b_i, b_outer=b_o) \
        == pytest.approx(expected, rel=1e-12)


def test_vibration_limit_is_where_the_rms_velocity_of_a_sinusoid_equals_T_half_7_40_7_41():
    w, f = 0.01, 35.0
    g = C.vibration_limit("1 cm/s", "35 Hz").to("m/s^2").magnitude
    t = np.linspace(0.0, 1.0 / f, 20001)
    velocity = -math.sqrt(2) * g / (2 * math.pi * f) * np.cos(2 * math.pi * f * t)  # ∫ √2 g sin(2πft) dt
    assert math.sqrt(np.trapezoid(velocity**2, t) * f) == pytest.approx(w, rel=1e-6)


def test_critical_impact_velocity_7_42_lies_in_the_range_the_thesis_states():
    # "For the sphere materials we considered, the critical impact velocity is about 0.1 ~ 1 m/s":
    # Nitinol (austenite: E ≈ 75 GPa, ν_p ≈ 0.33, σ_c ≈ 1.2 GPa) and hardened chrome steel
    # (E ≈ 203 GPa, ν_p ≈ 0.29, σ_c ≈ 2 GPa), typical handbook values
    nitinol = C.critical_impact_velocity(youngs_modulus="75 GPa", poisson_ratio=0.33, yield_strength="1.2 GPa",
                                         particle_density="6.71 g/cm^3").to("m/s").magnitude
    steel = C.critical_impact_velocity(youngs_modulus="203 GPa", poisson_ratio=0.29, yield_strength="2 GPa",
                                       particle_density="7.83 g/cm^3").to("m/s").magnitude
    assert 0.1 < steel < nitinol < 1.0
    # u_cr ∝ σ_c^{5/2}/E*²: a dimensional identity
    twice = C.critical_impact_velocity(youngs_modulus="150 GPa", poisson_ratio=0.33, yield_strength="2.4 GPa",
                                       particle_density="6.71 g/cm^3").magnitude
    assert twice == pytest.approx(nitinol * 2**2.5 / 4)


# ------------------------------------------------------------------ (7.43)-(7.45)
def test_knudsen_numbers_7_43_to_7_45():
    nu, w = 0.3, 0.01
    # the gap between spheres is the distance a sphere moves between collisions, T^½/f_coll
    gap = w / C.collision_frequency(nu, w, SIGMA).magnitude
    assert C.gas_knudsen_number(nu, diameter=SIGMA, gas=AIR) == pytest.approx(AIR.mean_free_path / gap, rel=1e-12)
    # dilute: the sphere size is the smaller length
    assert C.gas_knudsen_number(0.01, diameter=SIGMA, gas=AIR) == pytest.approx(AIR.mean_free_path / SIGMA)
    # λ_s = 1/(√2 π n σ² g₀)
    lam = C.particle_mean_free_path(nu, diameter="2 mm").to("m").magnitude
    assert lam == pytest.approx(1 / (math.sqrt(2) * math.pi * number_density(nu) * SIGMA**2
                                     * g0_carnahan_starling(nu)), rel=1e-12)
    assert C.particle_knudsen_number(nu, diameter=SIGMA, gap="14 mm") == pytest.approx(lam / H)


# ------------------------------------------------------------------ (7.46)-(7.51)
def test_gas_flow_rate_7_46_follows_from_the_drag_balance_7_7_and_R_tau():
    nu, u_s, R_tau, U = 0.3, 0.002, 0.05, 0.004  # U = U_i (drag tests: U_o = 0)
    dPdx = -C.pressure_gradient(R_tau, particle_density=RHO_S, diameter=SIGMA, wall_speed=U, gap=H).to("Pa/m").magnitude
    # u_g from (7.7): dP/dx = 18 µ ν(1 − ν) R_drag (u_s − u_g)/σ²
    R_drag = float(cg.KochSanganiCarman().R_drag(nu))
    u_g = u_s - dPdx * SIGMA**2 / (18 * AIR.viscosity * nu * (1 - nu) * R_drag)
    St = C.design_stokes_number(U, gap=H, diameter=SIGMA, particle_density=RHO_S, gas=AIR)
    Q_star = C.gas_flow_rate(nu, u_s / U, R_tau * St, gap_over_diameter=H / SIGMA)
    assert Q_star == pytest.approx((1 - nu) * u_g / U, rel=1e-12)


def test_flow_rate_sensitivity_7_48_7_49_is_the_first_order_change_and_7_51_its_inverse():
    nu, u_bar, h, X = 0.3, 0.5, 7.0, 12.0
    R = float(cg.KochSanganiCarman().R_drag(nu))

    def Q(R_drag):
        return C.gas_flow_rate(nu, u_bar, X, gap_over_diameter=h, R_drag=R_drag)

    eps = 1e-6
    exact = abs(Q(R * (1 + eps)) - Q(R)) / Q(R)
    # (7.48) is (7.49) with C_Q = ū*_s H/σ
    assert C.flow_rate_sensitivity(nu, X, eps_drag=eps, C_Q=u_bar * h) == pytest.approx(exact, rel=1e-5)
    # limits: all the flow is driven through the solids (R_τSt → ∞), or none
    assert C.flow_rate_sensitivity(nu, 1e12) == pytest.approx(C.DRAG_CHANGE, rel=1e-9)
    assert C.flow_rate_sensitivity(nu, 0.0) == 0.0
    # (7.51): at the smallest R_τSt, the change just equals the accuracy ε_Q
    X_min = C.minimum_pressure_gradient_group(nu, eps_Q=0.05)
    assert C.flow_rate_sensitivity(nu, X_min) == pytest.approx(0.05, rel=1e-12)
    with pytest.raises(SceneError, match="eps_Q"):
        C.minimum_pressure_gradient_group(nu, eps_Q=0.2)  # ε_Q ≥ ε_drag: no R_τSt is enough


def test_flow_rate_fit_7_50_is_a_mean_solid_velocity_between_the_walls():
    # C_Q = ū*_s H/σ; with only the inner wall moving, 0 < ū*_s < 1 in the thesis's cell (H/σ = 7)
    nus = np.linspace(0.05, 0.4, 36)
    u_bar = C.flow_rate_coefficient(nus) / (H / SIGMA)
    assert np.all((u_bar > 0.4) & (u_bar < 0.9))
    assert C.flow_rate_coefficient(0.3) == pytest.approx(2.571 * 0.3**-0.2835)
    with pytest.warns(ClosureValidityWarning, match=r"\(7.50\)"):
        C.flow_rate_coefficient(0.6)


# ------------------------------------------------------------------ a design point
def point(**changes):
    kw = dict(diameter="2 mm", particle_density="6.71 g/cm^3", gas=AIR, gap="14 mm", wall_speed_difference="5 mm/s",
              mean_volume_fraction=0.25, fluctuation_velocity="0.4 mm/s")
    kw.update(changes)
    return C.DesignPoint(**kw)


def test_a_design_point_evaluates_what_it_has_the_inputs_for():
    ev = point().criteria()
    assert [c.name for c in ev] == ["maxwellian", "isotropy", "compressibility_gap", "gas_continuum",
                                    "particle_continuum"]
    assert set(ev.skipped) == {"frame_rate", "images", "tracer_images", "microgravity_time", "residual_acceleration",
                               "vibration", "impact_velocity", "elasticity_gap", "asperities", "flow_rate_accuracy"}
    assert ev.skipped["flow_rate_accuracy"] == "R_tau, eps_Q"
    full = point(frame_rate="10 Hz", images=8000, microgravity_time="30 min", residual_acceleration="1e-6 m/s^2",
                 vibration_acceleration="1e-4 m/s^2", youngs_modulus="75 GPa", poisson_ratio=0.33,
                 yield_strength="1.2 GPa", asperity_height="50 nm", gas_velocity="3 mm/s", solid_velocity="2 mm/s",
                 tracers=5, R_tau=0.05, eps_Q=0.02).criteria()
    assert full.skipped == {}
    assert len(full.criteria) == 15
    assert set(full.verdicts()) == {f"pass_{c.name}" for c in full.criteria}
    g = point().groups()
    iso = ev["isotropy"]
    assert iso.value == pytest.approx(g["St_local"]) and iso.limit == pytest.approx(g["St_cr"])
    assert iso.equation == "(7.12)" and iso.passed == (g["St_local"] > g["St_cr"])


def test_each_criterion_value_is_its_function_at_the_point():
    p = point(frame_rate="10 Hz", images=3000, residual_acceleration="1e-6 m/s^2", microgravity_time="5 min",
              R_tau=0.05, eps_Q=0.02)
    ev = p.criteria()
    nu, w, U = 0.25, 4e-4, 5e-3
    assert ev["images"].limit == pytest.approx(C.images_required(nu, 10.0, wall_speed_difference=U, diameter=SIGMA))
    assert ev["images"].passed == (3000 >= ev["images"].limit)
    assert ev["residual_acceleration"].limit == pytest.approx(
        C.residual_acceleration_limit(nu, w, wall_speed_difference=U, diameter=SIGMA).magnitude)
    assert ev["microgravity_time"].limit == pytest.approx(
        C.microgravity_time(nu, w, wall_speed_difference=U, gap=H, diameter=SIGMA).magnitude)
    St = C.design_stokes_number(U, gap=H, diameter=SIGMA, particle_density=RHO_S, gas=AIR)
    assert ev["flow_rate_accuracy"].value == pytest.approx(0.05 * St)
    assert ev["gas_continuum"].limit == 0.01 and ev["particle_continuum"].limit == 0.4


def test_margin_and_pass_at_and_around_the_limit():
    strict = C.Criterion("x", "(0)", "v < l", 2.0, 2.0, "<")
    loose = C.Criterion("x", "(0)", "v ≤ l", 2.0, 2.0, "<=")
    assert strict.margin == 0.0 and not strict.passed and loose.passed
    above = C.Criterion("x", "(0)", "v > l", 3.0, 2.0, ">")
    assert above.margin == pytest.approx(0.5) and above.passed
    assert C.Criterion("x", "(0)", "v < l", 3.0, 2.0, "<").margin == pytest.approx(-0.5)
    assert "FAILS" in str(C.Criterion("x", "(0)", "v < l", 3.0, 2.0, "<"))
    zero = C.Criterion("x", "(0)", "v ≥ 0", 1e-9, 0.0, ">=")
    assert zero.margin == math.inf and zero.passed and C.Criterion("x", "(0)", "v ≥ 0", 0.0, 0.0, ">=").passed
    with pytest.raises(SceneError, match="relation"):
        C.Criterion("x", "(0)", "", 1.0, 1.0, "=")


def test_without_a_fluctuation_velocity_the_point_uses_the_simple_shear_estimate_7_4():
    p = point(fluctuation_velocity=None, effective_restitution=0.8)
    expected = ss.simple_shear(f"{5e-3 / H} 1/s", diameter="2 mm", particle_density="6.71 g/cm^3", gas=AIR,
                               volume_fraction=0.25, effective_restitution=0.8)
    assert p.sqrtT == pytest.approx(expected.fluctuation_velocity.to("m/s").magnitude, rel=1e-12)
    with pytest.raises(SceneError, match="effective_restitution"):
        point(fluctuation_velocity=None).criteria()


def test_validity_warnings_are_collected_not_lost():
    ev = point(mean_volume_fraction=0.04).criteria()
    assert any("verberg_koch" in m for m in ev.warnings)
    assert any("(7.38)" in m for m in ev.warnings)


def test_bad_inputs_name_the_field():
    for changes, name in ((dict(diameter="2 m/s"), "diameter"), (dict(gap=-1.0), "gap"),
                          (dict(mean_volume_fraction=1.2), "mean_volume_fraction"),
                          (dict(frame_rate="10 m"), "frame_rate"), (dict(gas="air"), "gas"),
                          (dict(eps_p=0.0), "eps_p"), (dict(fluctuation_velocity=[0.1, 0.2]), "fluctuation_velocity")):
        with pytest.raises(SceneError) as err:
            point(**changes)
        assert err.value.field == name
    with pytest.raises(UnknownNameError, match="verberg_koch"):
        point(viscous_dissipation="verberg_coch").criteria()
    with pytest.raises(SceneError, match="gas.pressure"):
        point(gas=GasPhase(viscosity=1.8e-5, density=1.2)).criteria()  # λ_g needs the pressure
    with pytest.raises(SceneError) as err:
        C.collision_frequency(0.3, "1 cm", SIGMA)
    assert err.value.field == "fluctuation_velocity"


def test_units_strings_quantities_and_SI_numbers_agree():
    from granulex.core.units import ureg

    a = C.relaxation_time(0.3, "6 cm/s", wall_speed_difference="0.5 m/s", gap="14 mm").magnitude
    b = C.relaxation_time(0.3, ureg.Quantity(60, "mm/s"), wall_speed_difference=ureg.Quantity(50, "cm/s"),
                          gap=ureg.Quantity(1.4, "cm")).magnitude
    c = C.relaxation_time(0.3, 0.06, wall_speed_difference=0.5, gap=0.014).magnitude
    assert a == pytest.approx(b, rel=1e-12) and a == pytest.approx(c, rel=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning inside the ranges
        point(residual_acceleration="1e-6 m/s^2").criteria()

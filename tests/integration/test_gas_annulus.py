"""Gas–grain flow in the axisymmetric Couette annulus (issue 14): the Chapter 4 gas effects in
the cylindrical coordinates of (3.31)-(3.35), checked with the channel's invariants."""

import numpy as np
import pytest

from granulex.io.convert import problem_from_scene
from tests.conftest import example_dict, scene_from

from .test_gas_flows import summarise

AIR = {"preset": "air", "pressure": "1 atm", "temperature": "293.15 K"}


def annulus(inner_mm=1000, gas=None, pressure_gradient=None, **flow):
    """symmetric_couette bent into an annulus: its 30 mm between bump centres around the
    radius ``inner_mm``, its walls (±0.5 m/s) as the inner and outer wall; air unless ``gas``
    is False. (Much below R = 1 m the centripetal pressure of grains at ±0.5 m/s, ρu²/r
    against ρT/H, packs the outer part of this 30 mm gap: no steady solution, dry or not.)"""
    d = example_dict("symmetric_couette")
    d["geometry"] = {"type": "annulus", "inner_radius": f"{inner_mm} mm", "outer_radius": f"{inner_mm + 30} mm"}
    d["walls"] = {"inner": d["walls"]["bottom"], "outer": d["walls"]["top"]}
    d["flow"].update(flow)
    if gas is not False:
        d["gas"] = dict(gas or AIR)
        if pressure_gradient:
            d["gas"]["pressure_gradient"] = pressure_gradient
    return d


def difference(a, b):
    return max(np.max(np.abs(a[k] - b[k])) for k in ("u", "w", "nu"))


def test_the_gas_effects_act_in_the_annulus():
    pb, out = summarise(annulus())
    assert pb.metric == "cylindrical"
    assert {"curvature", "gas_momentum", "drag", "viscous_dissipation", "relative_motion_production",
            "gas_viscous_stress", "gas_centripetal_pressure"} <= set(pb.active_effects)
    u_g = out["effects"]["gas_momentum"]["u_g"]
    assert u_g[0] == pytest.approx(pb.wall_speeds[0]) and u_g[-1] == pytest.approx(pb.wall_speeds[1])


def test_large_stokes_number_recovers_the_dry_annulus():
    _, dry = summarise(annulus(gas=False))
    diffs = []
    for k in (1, 100, 10000):  # µ_g and ρ_g divided by k: Re fixed, St ∝ k
        _, out = summarise(annulus(gas={"viscosity": f"{1.8e-5 / k} Pa*s", "density": f"{1.2 / k} kg/m^3",
                                             "pressure": "1 atm"}))
        diffs.append(difference(out, dry))
    assert diffs[0] > 1e-2 and diffs[-1] < 1e-5
    assert 70 < diffs[0] / diffs[1] < 110 and 70 < diffs[1] / diffs[2] < 110  # O(1/St), ln(1/ε_m) slowly growing


def test_a_wide_annulus_approaches_the_channel():
    # curvature terms vanish like H/R: the cylindrical gas shear r d(u_g/r)/dr, the torques
    # r²τ and the centripetal pressures all reduce to the channel's
    d = example_dict("symmetric_couette")
    d["gas"] = dict(AIR)
    _, channel = summarise(d)
    diffs = [difference(summarise(annulus(R))[1], channel) for R in (3000, 30000, 300000)]
    assert diffs[0] > 1e-3
    assert 7 < diffs[0] / diffs[1] < 13 and 7 < diffs[1] / diffs[2] < 13  # first order in H/R


def test_torque_and_energy_balances_close_with_a_pressure_gradient():
    pb, out = summarise(annulus(pressure_gradient="-30 Pa/m"))
    assert "gas_pressure_gradient" in pb.active_effects
    P, r = out["P"], out["r_over_sigma"]
    solid = (-out["walls"][0]["stress_ratio"] * P[0], out["walls"][1]["stress_ratio"] * P[-1])
    on_solid = out["effects"]["gas_viscous_stress"]["gas_on_solid_shear_stress_walls"]
    gas = out["effects"]["gas_momentum"]["gas_shear_stress_walls"]
    torque = [r[i] ** 2 * (solid[i] + on_solid[i] + gas[i]) for i in (0, -1)]
    # (1/r)∂P_g/∂θ = (dP_g/dx) R̄/r: its torque on the gap is ∫ r² (dP_g/dx) R̄/r dr = (dP_g/dx) R̄² H
    applied = pb.part("gas").dpg_dx(pb.H) * pb.R_bar**2 * pb.H
    assert torque[1] - torque[0] == pytest.approx(applied, rel=1e-10)
    assert abs(applied) > 0.1 * abs(torque[0])
    assert out["nu_bar"] == pytest.approx(pb.nu_bar, abs=1e-10)
    b = out["budget"]
    assert abs(sum(b.values())) / sum(abs(v) for v in b.values()) < 1e-10
    assert {"viscous_dissipation", "relative_motion_production", "gas_stress_production"} <= set(b)


def test_the_gas_centripetal_pressure_buoys_the_grains():
    # the solved pressure obeys d ln P/dr = ν(u² − ρ̃ u_g²)/(rP) (trapezoid, as discretised);
    # the gas's part is a fraction ρ̃ ⟨u_g²⟩/⟨u²⟩ ≈ ρ_g/ρ_s of the rise (u_g ≈ u, strong drag)
    d = annulus(gas={"preset": "air", "pressure": "10 atm", "temperature": "293.15 K"})
    pb, out = summarise(d, n=128)
    rho_g = pb.part("gas").rho_g
    r, nu, u, P = out["r_over_sigma"], out["nu"], out["u"], out["P"]
    u_g = out["effects"]["gas_momentum"]["u_g"]
    rise = np.log(P[-1] / P[0])
    grains, buoyancy = (np.trapezoid(nu * v**2 / (r * P), r) for v in (u, np.sqrt(rho_g) * u_g))
    assert rise == pytest.approx(grains - buoyancy, rel=1e-12, abs=1e-14)
    assert buoyancy / rise == pytest.approx(rho_g, rel=0.3) and rho_g > 5e-3


def test_the_gas_annulus_converges_at_second_order():
    fields = []
    for n in (32, 64, 128, 256):
        _, out = summarise(annulus(), n=n)
        fields.append({"u": out["u"], "w": out["w"], "u_g": out["effects"]["gas_momentum"]["u_g"]})
    for key in ("u", "w", "u_g"):
        diffs = [np.max(np.abs(fields[i + 1][key][::2] - fields[i][key])) for i in range(3)]
        orders = np.log2(np.array(diffs[:-1]) / np.array(diffs[1:]))
        assert np.all(orders > 1.8), (key, orders)


# ------------------------------------------------------------------ the Appendix E cell
def test_the_appendix_e_cell_is_the_printed_apparatus():
    pb = problem_from_scene(scene_from(example_dict("gas_cell_appendix_e")))
    sigma = pb.scales["sigma_m"]
    gas = pb.part("gas")
    # H = Ro − Ri − σ − (di + do)/2 = 14 mm (E.1), R̄ = (Ri + Ro)/2 = 219 mm
    assert pb.H * sigma == pytest.approx(0.014, rel=1e-12) and pb.R_bar * sigma == pytest.approx(0.219, rel=1e-12)
    assert pb.W * sigma == pytest.approx(0.020 - sigma, rel=1e-12)
    # St = ρs σ² U/(18 µg H) with U = Ui − Uo = 2 Ui = 1 cm/s at the cylinder axes; the model's U
    # is taken at the flow boundaries (rigid rotation: r/R of the axis speed), 0.04% more here
    mu_g = gas.mu_g_Pa_s
    assert gas.St == pytest.approx(6710 * 0.002**2 * 0.01 / (18 * mu_g * 0.014), rel=5e-4)
    assert gas.St == pytest.approx(58.76, abs=0.01)
    # ε_m = 9.76 λg/σ (4.4) at 1 atm
    assert gas.eps_m == pytest.approx(9.76 * 66.28e-9 / 0.002, rel=1e-3)
    d = example_dict("gas_cell_appendix_e")
    assert d["walls"]["inner"]["velocity"] == "0.5 cm/s" and d["walls"]["outer"]["velocity"] == "-0.5 cm/s"
    assert pb.wall_speeds[0] - pb.wall_speeds[1] == pytest.approx(1.0, rel=1e-12)  # U at the flow boundaries


def test_an_explicit_lubrication_cutoff_replaces_the_mean_free_path():
    d = example_dict("gas_cell_appendix_e")
    d["gas"]["lubrication_cutoff"] = 0.01
    assert problem_from_scene(scene_from(d)).part("gas").eps_m == 0.01
    del d["gas"]["pressure"]  # an explicit ε_m needs no pressure (the preset's 1 atm is not used for it)
    d["gas"] = {"viscosity": "1.8e-5 Pa*s", "density": "1.2 kg/m^3", "lubrication_cutoff": 0.01}
    assert problem_from_scene(scene_from(d)).part("gas").eps_m == 0.01
    from granulex.core.errors import SceneError
    for bad, expected in ((1.5, r"in \(0, 1\)"), (0, r"in \(0, 1\)"), ("0.01 m", "takes no unit")):
        d["gas"]["lubrication_cutoff"] = bad
        with pytest.raises(SceneError, match=expected) as err:
            problem_from_scene(scene_from(d))
        assert err.value.field == "gas.lubrication_cutoff"

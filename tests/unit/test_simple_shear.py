"""Steady simple shear of grains in a gas: T^½/(Γσ) of (4.26)-(4.29) and (7.1)-(7.6)."""

import math

import numpy as np
import pytest

from granulex.gas import simple_shear as ss
from granulex.closures import gas as cg
from granulex.gas import families as gf
from granulex.closures.radial_distribution import CarnahanStarlingTorquato
from granulex.closures.transport import J
from granulex.core.errors import SceneError
from granulex.gas import GasPhase

SQRT_PI = math.sqrt(math.pi)
NU, EPS = 0.3, 0.01
G = float(CarnahanStarlingTorquato().G(NU))
GJ = G * float(J(G))


def eq_4_26(St, Re, R0, K):
    return (-R0 + math.sqrt(R0**2 + 128.0 / (15.0 * SQRT_PI) * GJ * St * K * Re)) / (8.0 * K * Re)


def test_the_root_balances_production_and_dissipation_with_units():
    # (7.1) evaluated independently, in SI, at the root returned by simple_shear
    air = GasPhase.air(pressure="1 atm", temperature="293 K")
    sigma, rho_s, shear, e = 1e-4, 2500.0, 300.0, 0.9
    out = ss.simple_shear(f"{shear} 1/s", diameter="0.1 mm", particle_density="2.5 g/cm^3", gas=air,
                          volume_fraction=NU, effective_restitution=e)
    T = out.granular_temperature.to("m^2/s^2").magnitude
    assert out.fluctuation_velocity.to("m/s").magnitude == pytest.approx(out.x * shear * sigma, rel=1e-12)
    eps = air.lubrication_cutoff(sigma)
    Re_T = air.density * sigma * math.sqrt(T) / air.viscosity
    R = float(cg.VerbergKoch().R_diss(NU, G, eps, Re_T))
    production = 8.0 / (5.0 * SQRT_PI) * rho_s * sigma * math.sqrt(T) * NU * GJ * shear**2
    sinks = (gf.viscous_dissipation_rate(air.viscosity, T, NU, sigma, R)
             + 24.0 / SQRT_PI * (1.0 - e) * rho_s * NU * G * T**1.5 / sigma)
    assert production == pytest.approx(sinks, rel=1e-10)
    assert out.St == pytest.approx(shear * rho_s * sigma**2 / (18 * air.viscosity), rel=1e-12)
    assert out.Re == pytest.approx(air.density * shear * sigma**2 / (4 * air.viscosity), rel=1e-12)


@pytest.mark.parametrize("St, Re", [(20.0, 0.1), (100.0, 0.1), (100.0, 6.3), (100.0, 20.0)])
def test_elastic_spheres_follow_4_26_on_the_branch_Re_T_selects(St, Re):
    x = ss.fluctuation_velocity(NU, St, Re=Re, eps_m=EPS)
    small = eq_4_26(St, Re, float(cg.R_diss_s(NU, G, EPS)), float(cg.K_s(NU)))
    large = eq_4_26(St, Re, float(cg.R_diss_l(NU, G, EPS)), float(cg.K_l(NU)))
    Re_T0 = float(cg.Re_T0(NU))
    expected = small if 4 * Re * small <= Re_T0 else large  # Re_T = ρ_g σ T^½/µ_g = 4 Re x
    assert x == pytest.approx(expected, rel=1e-10)
    # (4.27): the same root written with ρ_g/ρ_s, since Re/St = (9/2) ρ_g/ρ_s
    assert ss.fluctuation_velocity(NU, St, density_ratio=2 * Re / (9 * St), eps_m=EPS) == pytest.approx(x, rel=1e-12)


def test_viscous_dissipation_lowers_T_as_St_falls_or_Re_rises():
    xs = [ss.fluctuation_velocity(NU, St, Re=0.1, eps_m=EPS) for St in (5, 10, 20, 50, 100)]
    assert np.all(np.diff(xs) > 0)
    xr = [ss.fluctuation_velocity(NU, 100, Re=Re, eps_m=EPS) for Re in (0.1, 1, 2, 10)]
    assert np.all(np.diff(xr) < 0)


def test_large_stokes_limit_7_5_and_4_28():
    r, e = 1.29e-3 / 6.71, 0.8  # the parameters of Fig. 7.1
    K_l = float(cg.K_l(NU))
    expected = math.sqrt(8 / (5 * SQRT_PI) * GJ / (24 / SQRT_PI * (1 - e) * G + 54 * K_l * r))
    assert ss.large_stokes_limit(NU, density_ratio=r, e_eff=e) == pytest.approx(expected, rel=1e-6)
    assert ss.fluctuation_velocity(NU, 1e9, density_ratio=r, e_eff=e, eps_m=EPS) == pytest.approx(expected, rel=1e-5)
    # ρ_g/ρ_s ~ 1e-4: (7.5) ≈ √(J/(15(1 − e_eff))), the dry value (0.15% here)
    assert ss.dry_limit(NU, e) == pytest.approx(math.sqrt(float(J(G)) / (15 * (1 - e))), rel=1e-12)
    assert ss.large_stokes_limit(NU, density_ratio=r, e_eff=e) == pytest.approx(ss.dry_limit(NU, e), rel=2e-3)
    # elastic spheres: the limit of (4.27) is √(4 GJ ρ_s/(135√π K ρ_g)); the printed (4.28) has 16,
    # i.e. it is the limit of 2T^½/(Γσ)
    x = ss.large_stokes_limit(NU, density_ratio=r)
    assert x == pytest.approx(math.sqrt(4 * GJ / (135 * SQRT_PI * K_l * r)), rel=1e-6)
    assert ss.fluctuation_velocity(NU, 1e9, density_ratio=r, eps_m=EPS) == pytest.approx(x, rel=1e-4)


def test_small_stokes_limit_7_6():
    R0 = float(cg.R_diss_s(NU, G, EPS))
    assert ss.small_stokes_limit(NU, 2.0, eps_m=EPS) == pytest.approx(8 / (15 * SQRT_PI) * GJ * 2.0 / R0, rel=1e-12)
    for St in (1e-2, 1e-3):
        x = ss.fluctuation_velocity(NU, St, density_ratio=1e-3, e_eff=0.8, eps_m=EPS)
        assert x == pytest.approx(ss.small_stokes_limit(NU, St, eps_m=EPS), rel=St)


def test_viscous_effective_restitution_4_29():
    r = 1e-3
    e_vis = ss.viscous_effective_restitution(NU, r)
    assert e_vis == pytest.approx(1 - 9 * SQRT_PI / 4 * float(cg.K_l(NU)) / G * r, rel=1e-6)
    # it stands for the inertial viscous dissipation: both give the same St → ∞ temperature
    assert ss.dry_limit(NU, e_vis) == pytest.approx(ss.large_stokes_limit(NU, density_ratio=r), rel=1e-6)


def test_groups_with_units_and_bad_inputs():
    assert ss.stokes_number("200 1/s", "1 mm", "2.5 g/cm^3", "1.8e-5 Pa*s") == pytest.approx(
        200 * 2500 * 1e-6 / (18 * 1.8e-5))
    assert ss.reynolds_number("200 Hz", "0.1 cm", "1.2 kg/m^3", "1.8e-4 P") == pytest.approx(
        1.2 * 200 * 1e-6 / (4 * 1.8e-5))
    with pytest.raises(SceneError, match="shear_rate"):
        ss.stokes_number("200 m/s", "1 mm", "2.5 g/cm^3", "1.8e-5 Pa*s")
    with pytest.raises(SceneError, match="volume_fraction"):
        ss.simple_shear("100 1/s", diameter="1 mm", particle_density="2 g/cm^3", gas=GasPhase.air(),
                        volume_fraction=0.7)

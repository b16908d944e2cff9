"""Wall flux models of Chapter 2 against the published limits."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from granulex.geometries.walls import BumpyFrictionlessWall, FlatFrictionalWall, SuperposedWall

GEOMETRIES = [(1.0, 0.0), (1.5875, 0.0), (1.0, 0.5)]  # (d/σ, s/σ): Fig. 2.2 walls and a gapped one


@pytest.mark.parametrize("d,s", GEOMETRIES)
def test_maximum_stress_ratio_and_its_location(d, s):
    # Eq. (2.22): (S/N)_max = √(3/(2π))(θ csc θ − cos θ)/sin θ at v/√T = √3/sin θ
    wall = BumpyFrictionlessWall(d, s, 0.9)
    th = wall.theta
    expected = np.sqrt(3 / (2 * np.pi)) * (th / np.sin(th) - np.cos(th)) / np.sin(th)
    res = minimize_scalar(lambda v: -wall.stress_ratio(v, 1.0), bounds=(0.0, 50.0), method="bounded",
                          options={"xatol": 1e-10})
    assert -res.fun == pytest.approx(expected, rel=1e-10)
    assert res.x == pytest.approx(np.sqrt(3) / np.sin(th), rel=1e-5)
    assert wall.max_stress_ratio() == pytest.approx((expected, np.sqrt(3) / np.sin(th)))


@pytest.mark.parametrize("d,s", GEOMETRIES)
def test_heat_flux_approaches_its_maximum(d, s):
    # Eq. (2.23): Q/(N√T) → 3√(2/π)(θ csc θ − cos θ)/sin²θ as slip grows (elastic wall)
    wall = BumpyFrictionlessWall(d, s, 1.0)
    q = [wall.energy_flux(v, 1.0) for v in (10.0, 100.0, 1e4)]
    assert np.all(np.diff(q) > 0)
    assert q[-1] == pytest.approx(wall.max_energy_flux(), rel=1e-6)


def test_small_slip_is_the_linear_richman_chou_limit():
    # for v ≪ √T the normal stress is slip-independent and S/N is linear in slip
    wall = BumpyFrictionlessWall(1.0, 0.0, 0.95)
    th = wall.theta
    slope = np.sqrt(2 / np.pi) * (th / np.sin(th) - np.cos(th))
    for v in (1e-4, 1e-3):
        assert wall.stress_ratio(v, 1.0) / v == pytest.approx(slope, rel=1e-6)
    # and the zero-slip flux is the inelastic loss −√(2/π) θ csc θ (1 − e)/1 (Eq. 2.21 / N)
    assert wall.energy_flux(0.0, 1.0) == pytest.approx(-np.sqrt(2 / np.pi) * th / np.sin(th) * 0.05)


def test_symmetry_in_slip():
    walls = [BumpyFrictionlessWall(1.0, 0.0, 0.9), FlatFrictionalWall(0.9, 0.2, 0.3),
             SuperposedWall(BumpyFrictionlessWall(1.0, 0.0, 0.9), FlatFrictionalWall(0.9, 0.2, 0.3))]
    v = np.linspace(0.0, 4.0, 41)
    for wall in walls:
        assert np.allclose(wall.stress_ratio(-v, 0.7), -wall.stress_ratio(v, 0.7), atol=1e-15)
        assert np.allclose(wall.energy_flux(-v, 0.7), wall.energy_flux(v, 0.7), atol=1e-15)
        # and S/N, Q/(N√T) depend on v and w only through v/w
        assert np.allclose(wall.stress_ratio(2 * v, 1.4), wall.stress_ratio(v, 0.7))


def test_flat_wall_all_sliding_and_sticking_limits():
    mu, e, b0 = 0.2, 0.9, 0.3
    wall = FlatFrictionalWall(e, mu, b0)
    mu0 = 3.5 * (1 + e) * mu / (1 + b0)  # μ̄₀ for homogeneous spheres (§2.2)
    assert wall.mu_bar0 == pytest.approx(mu0)
    # all sliding at large slip: S/N → μ (2.88)
    assert wall.stress_ratio(50.0, 1.0) == pytest.approx(mu)
    # sticking at small slip: linear, S/N = √(3/2)(μ/μ̄₀) v/√(2T)
    assert wall.stress_ratio(1e-3, 1.0) == pytest.approx(np.sqrt(1.5) * mu / mu0 * 1e-3 / np.sqrt(2))
    # continuous where the branches meet, v/√(2T) = √(2/3) μ̄₀
    v_star = np.sqrt(2) * np.sqrt(2 / 3) * mu0
    assert wall.stress_ratio(v_star * (1 - 1e-9), 1.0) == pytest.approx(mu, rel=1e-8)


def test_flat_wall_friction_flux_is_continuous_at_its_switch():
    # (2.89): the branches meet at g²/(3T) = 1 + 28μ/(3π²)
    mu = 0.15
    wall = FlatFrictionalWall(1.0, mu, 0.4)
    v_star = np.sqrt(3 * (1 + 28 * mu / (3 * np.pi**2)))
    below = wall.friction_coefficient_flux(v_star * (1 - 1e-9), 1.0)
    above = wall.friction_coefficient_flux(v_star * (1 + 1e-9), 1.0)
    assert below == pytest.approx(above, rel=1e-7)
    assert above == pytest.approx(np.sqrt(2 / np.pi) * 7 / 3 * mu**2)
    # friction dissipates at zero slip
    assert wall.friction_coefficient_flux(0.0, 1.0) == pytest.approx(-(np.pi / 2) ** 1.5 * mu)


@pytest.mark.parametrize("u", [0.05, 0.5, 3.0])
def test_flat_side_wall_flux_is_eq_3_28(u):
    # (3.28) with N = P: q/(P w) = min(√(π/2)(π/2)μ(u²/(3w²) − 1), √(2/π)(7/3)μ²) − √(2/π)(1 − e)
    e, mu, w = 0.83, 0.12, 0.4
    wall = FlatFrictionalWall(e, mu, 0.34)
    sticking = np.sqrt(np.pi / 2) * (np.pi / 2) * mu * (u**2 / (3 * w**2) - 1)
    sliding = np.sqrt(2 / np.pi) * 7 / 3 * mu**2
    expected = min(sticking, sliding) - np.sqrt(2 / np.pi) * (1 - e)
    assert wall.energy_flux(-u, w) == pytest.approx(expected, rel=1e-12)


def test_superposition_of_stress_ratios_and_fluxes():
    # (2.86)-(2.87): S/N = (S/N)^B + (S/N)^F and Q = Q^B + Q^F, both over the bumps' N
    bumps, flat = BumpyFrictionlessWall(1.5875, 0.0, 0.965), FlatFrictionalWall(0.965, 0.219, 0.28)
    wall = SuperposedWall(bumps, flat)
    v = np.linspace(-3, 3, 13)
    assert np.allclose(wall.stress_ratio(v, 1.0), bumps.stress_ratio(v, 1.0) + flat.stress_ratio(v, 1.0))
    n = bumps.normal_stress_factor(v, 1.0)
    assert np.allclose(wall.energy_flux(v, 1.0) * n, bumps.flux_factor(v, 1.0) + flat.friction_flux(v, 1.0))
    # the friction part enters over the bumps' normal stress: φ_F/(1 + v² sin²θ/(3T))
    growth = n / (1 + 0.965)
    assert np.allclose(wall.energy_flux(v, 1.0) - bumps.energy_flux(v, 1.0),
                       flat.friction_coefficient_flux(v, 1.0) / growth)
    # a frictionless superposition is the bumpy wall itself
    assert np.allclose(SuperposedWall(bumps, None).stress_ratio(v, 1.0), bumps.stress_ratio(v, 1.0))


def test_gap_too_large_is_rejected():
    from granulex.core.errors import SceneError

    with pytest.raises(SceneError, match="bump_gap"):
        BumpyFrictionlessWall(1.0, 1.5, 0.9)


def test_the_two_superposition_rules():
    # Jenkins (1992) superposes stresses: the friction part of S/N is reduced by N_flat/N_B
    # = 1/(1 + v² sin²θ/(3T)); at zero friction, and at small slip, the rules coincide
    bumps, flat = BumpyFrictionlessWall(1.6, 0.0, 0.96), FlatFrictionalWall(0.96, 0.1, 0.0)
    ratios, stresses = SuperposedWall(bumps, flat, "stress_ratios"), SuperposedWall(bumps, flat, "stresses")
    v = np.array([0.5, 2.0, 8.0])
    x = v**2 * bumps.sin_theta**2 / 3
    gap = ratios.stress_ratio(v, 1.0) - stresses.stress_ratio(v, 1.0)
    assert np.allclose(gap, flat.stress_ratio(v, 1.0) * x / (1 + x))
    assert np.allclose(ratios.energy_flux(v, 1.0), stresses.energy_flux(v, 1.0))
    frictionless = FlatFrictionalWall(0.96, 0.0, 0.0)
    assert np.allclose(SuperposedWall(bumps, None, "stresses").stress_ratio(v, 1.0), bumps.stress_ratio(v, 1.0))
    assert not frictionless.frictional

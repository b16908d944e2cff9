"""Issue 11's wall options: ordered sphere walls (arrangement, bumpiness), the sin_theta
override, frictional sphere walls by the §2.4 superposition, and the quadrature flux model."""

import numpy as np
import pytest

from granulex.core import registry
from granulex.core.errors import SceneError
from granulex.geometries import wall_quadrature
from granulex.geometries.walls import (BumpyFrictionlessWall, BumpySphereWall, BumpyWall, FlatFrictionalWall,
                                       SphereBumpsWall, lattice_sin_theta)
from granulex.physics.phases import SolidPhase
from granulex.verification import bumpy_quadrature as reference

SIGMA = SolidPhase(0.001, 2500.0, 0.9)


def table(**kw):
    t = {"type": "bumpy_spheres", "bump_diameter": "1 mm", "bump_gap": "0 mm", "restitution": 0.9}
    t.update(kw)
    return t


# ------------------------------------------------------------------ ordered sphere walls
def test_lattice_bumpiness_of_touching_equal_spheres():
    # §4.2.2: the arithmetic mean of sin θ_min = 1/2 and sin θ_max for a hexagonal wall is
    # 0.5387 (printed); sin θ_max = (2/√3)/2 there and √2/2 on a square lattice
    assert lattice_sin_theta(0.5, "hexagonal", "arithmetic") == pytest.approx(0.5387, abs=5e-5)
    assert lattice_sin_theta(0.5, "hexagonal", "arithmetic") == pytest.approx((0.5 + 1 / np.sqrt(3)) / 2, rel=1e-14)
    assert lattice_sin_theta(0.5, "square", "arithmetic") == pytest.approx((1 + np.sqrt(2)) / 4, rel=1e-14)
    # Jenkins' circumferential average: the thesis quotes 0.5216 for the hexagonal wall; the
    # mean contact angle round the bump gives 0.5247 (0.6 % above; docs/validation.md)
    hexa = lattice_sin_theta(0.5, "hexagonal", "circumferential")
    assert hexa == pytest.approx(0.5216, rel=0.01) and hexa == pytest.approx(0.52474, abs=1e-5)
    for arrangement in ("square", "hexagonal"):
        circ = lattice_sin_theta(0.5, arrangement, "circumferential")
        assert 0.5 < circ < lattice_sin_theta(0.5, arrangement, "arithmetic")


def test_circumferential_average_against_direct_integration():
    # θ̄ = (1/A)∫θ(α)dα with sin θ(α) = min(1, sin θ_min / cos α), including the capped part
    from scipy.integrate import quad

    for s0, arrangement, A in ((0.3, "square", np.pi / 4), (0.8, "square", np.pi / 4), (0.95, "hexagonal", np.pi / 6)):
        mean = quad(lambda a: np.arcsin(min(1.0, s0 / np.cos(a))), 0, A, points=[np.arccos(s0)] if s0 > np.cos(A)
                    else None, epsabs=1e-13)[0] / A
        assert lattice_sin_theta(s0, arrangement, "circumferential") == pytest.approx(np.sin(mean), rel=1e-10)
    # wide gaps: sin θ_max is capped at 1 (a sphere reaches the floor of the hollow)
    assert lattice_sin_theta(0.8, "square", "arithmetic") == pytest.approx(0.9)


def test_random_arrangement_is_the_default_and_unchanged():
    wall = registry.resolve("granulex.walls", "bumpy_spheres").from_table(table(), "walls.top", SIGMA)
    assert wall.sin_theta == 0.5 and wall.describe()["arrangement"] == "random"
    plain = SphereBumpsWall(1.0, 0.0, 0.9)
    v = np.linspace(-3, 3, 13)
    for f in ("normal_stress_factor", "stress_ratio", "energy_flux"):
        assert np.array_equal(getattr(wall, f)(v, 0.7), getattr(plain, f)(v, 0.7))


@pytest.mark.parametrize("arrangement,bumpiness,expected", [
    ("square", None, (1 + np.sqrt(2)) / 4), ("square", "arithmetic", (1 + np.sqrt(2)) / 4),
    ("hexagonal", "circumferential", 0.524739)])
def test_ordered_walls_from_a_table(arrangement, bumpiness, expected):
    extra = {"arrangement": arrangement} | ({"bumpiness": bumpiness} if bumpiness else {})
    wall = BumpySphereWall.from_table(table(**extra), "walls.top", SIGMA)
    assert wall.sin_theta == pytest.approx(expected, rel=1e-5)
    d = wall.describe()
    assert d["sin_theta"] == wall.sin_theta and d["sin_theta_min"] == 0.5 and d["arrangement"] == arrangement
    # the fluxes are those of the cap model with that sin θ (an ordered wall: the quadrature by default)
    assert d["flux_model"] == "quadrature"
    same = SphereBumpsWall(1.0, 0.0, 0.9, sin_theta_given=wall.sin_theta, flux_model="quadrature")
    assert wall.stress_ratio(0.4, 0.2) == pytest.approx(same.stress_ratio(0.4, 0.2), rel=1e-14)


@pytest.mark.parametrize("type_,extra,model", [
    ("bumpy_spheres", {}, "expansion"), ("bumpy_spheres", {"arrangement": "random"}, "expansion"),
    ("bumpy_spheres", {"arrangement": "square"}, "quadrature"), ("bumpy_spheres", {"arrangement": "hexagonal"}, "quadrature"),
    ("bumpy_spheres", {"arrangement": "square", "flux_model": "expansion"}, "expansion"),
    ("bumpy_spheres", {"flux_model": "quadrature"}, "quadrature"),
    ("bumpy", {}, "expansion"), ("bumpy_frictionless", {}, "expansion")])
def test_default_flux_model(type_, extra, model):
    # the closed forms of the thesis, except on ordered sphere walls, where the quadrature is
    # the one closer to DEM (docs/validation.md); a given flux_model always wins
    wall = registry.resolve("granulex.walls", type_).from_table(table(type=type_, **extra), "walls.top", SIGMA)
    assert wall.describe()["flux_model"] == model
    bumps = wall.bumps if hasattr(wall, "bumps") else wall
    v, w = np.array([0.3, 1.5]), 0.4
    ref = type(bumps)(1.0, 0.0, 0.9, sin_theta_given=bumps.sin_theta, flux_model=model)
    assert np.allclose(wall.stress_ratio(v, w), ref.stress_ratio(v, w), rtol=1e-13, atol=0)
    assert np.allclose(wall.energy_flux(v, w), ref.energy_flux(v, w), rtol=1e-13, atol=0)
    if "arrangement" in extra:  # the constructor resolves the default the same way
        assert SphereBumpsWall(1.0, 0.0, 0.9, arrangement=extra["arrangement"],
                               flux_model=extra.get("flux_model")).flux_model == model


@pytest.mark.parametrize("extra,field", [
    ({"bumpiness": "arithmetic"}, "walls.top.bumpiness"),  # random walls have no bumpiness option
    ({"arrangement": "triangular"}, "walls.top.arrangement"),
    ({"arrangement": "square", "bumpiness": "geometric"}, "walls.top.bumpiness"),
    ({"arrangement": "square", "bumpiness": "arithmetic", "sin_theta": 0.6}, "walls.top.sin_theta"),
    ({"sin_theta": 1.2}, "walls.top.sin_theta"), ({"sin_theta": 0}, "walls.top.sin_theta"),
    ({"flux_model": "exact"}, "walls.top.flux_model"), ({"superposition": "sum"}, "walls.top.superposition")])
def test_bad_wall_options_name_the_field(extra, field):
    with pytest.raises(SceneError) as err:
        BumpySphereWall.from_table(table(**extra), "walls.top", SIGMA)
    assert err.value.field == field


@pytest.mark.parametrize("cls,type_", [(BumpyWall, "bumpy"), (BumpyFrictionlessWall, "bumpy_frictionless"),
                                       (BumpySphereWall, "bumpy_spheres")])
def test_sin_theta_override_on_every_bumpy_wall(cls, type_):
    wall = cls.from_table(table(type=type_, sin_theta=0.6), "walls.top", SIGMA)
    assert wall.sin_theta == 0.6 and wall.describe()["sin_theta"] == 0.6
    assert wall.describe()["sin_theta_source"] == "given"
    bumps = wall.bumps if hasattr(wall, "bumps") else wall
    assert bumps.geometric_sin_theta == 0.5 and bumps.centre_offset == 1.0  # geometry still places the flow
    ref = type(bumps)(1.5, 0.0, 0.9)  # d/(d + σ) = 0.6
    assert wall.stress_ratio(0.5, 0.3) == pytest.approx(ref.stress_ratio(0.5, 0.3), rel=1e-14)
    assert wall.energy_flux(0.5, 0.3) == pytest.approx(ref.energy_flux(0.5, 0.3), rel=1e-14)


# ------------------------------------------------------------------ frictional sphere walls
def test_frictional_sphere_wall_is_the_superposition_of_section_2_4():
    mu, b0 = 0.1, 0.4
    v, w = np.linspace(-2, 2, 21), 0.4
    bumps, flat = SphereBumpsWall(1.0, 0.0, 0.9, arrangement="square"), FlatFrictionalWall(0.9, mu, b0)
    by_ratio = BumpySphereWall.from_table(table(arrangement="square", friction=mu, tangential_restitution=b0),
                                          "walls.top", SIGMA)
    by_stress = BumpySphereWall.from_table(table(arrangement="square", friction=mu, tangential_restitution=b0,
                                                 superposition="stresses"), "walls.top", SIGMA)
    assert by_ratio.frictional and by_ratio.describe()["friction"] == mu
    assert by_ratio.describe()["superposition"] == "stress_ratios"
    # (2.86): S/N = (S/N)^B + (S/N)^F; (2.87): Q = Q^B + Q^F
    assert np.allclose(by_ratio.stress_ratio(v, w), bumps.stress_ratio(v, w) + flat.stress_ratio(v, w), rtol=1e-14)
    n_b = bumps.normal_stress_factor(v, w)
    assert np.allclose(by_ratio.energy_flux(v, w) * n_b,
                       bumps.energy_flux(v, w) * n_b + flat.friction_flux(v, w), rtol=1e-13)
    # "stresses": the friction part carries the flat contact's N, ñ_F/ñ_B = 1/(1 + v² sin²θ/(4T)) for spheres
    growth = 1.0 + (v * bumps.sin_theta) ** 2 / (4.0 * w**2)
    assert np.allclose(by_stress.stress_ratio(v, w), bumps.stress_ratio(v, w) + flat.stress_ratio(v, w) / growth,
                       rtol=1e-13)
    # μ → 0: the frictionless wall
    still = BumpySphereWall.from_table(table(arrangement="square", friction=0.0), "walls.top", SIGMA)
    assert not still.frictional
    assert np.array_equal(still.stress_ratio(v, w), bumps.stress_ratio(v, w))
    # friction drags harder and feeds more energy in at large slip
    assert np.all(np.abs(by_ratio.stress_ratio(v, w)) >= np.abs(bumps.stress_ratio(v, w)))


# ------------------------------------------------------------------ quadrature flux model
GRID_A = (0.0, 0.05, 0.3, 1.0, 2.0, 5.0, 10.0, 20.0)
GRID_S = (0.05, 0.3, 0.5, 0.6036, 0.8, 1.0)


@pytest.mark.parametrize("sin_theta", GRID_S)
def test_quadrature_fluxes_match_the_reference_quadrature(sin_theta):
    e = 0.9
    cyl = BumpyFrictionlessWall(1.0, 0.0, e, sin_theta_given=sin_theta, flux_model="quadrature")
    sph = SphereBumpsWall(1.0, 0.0, e, sin_theta_given=sin_theta, flux_model="quadrature")
    floor = reference.flux_floor(sin_theta, e)
    for a in GRID_A:
        w = 0.37
        ex_sr, ex_q = reference.collision_moments(a, sin_theta, e, method="quad")
        sp = reference.sphere_wall_integrals(a, sin_theta)
        sph_sr, sph_q = sp["tangential"] / sp["normal"], (a * sp["tangential"] - (1 - e) * sp["dissipation"]) / sp["normal"]
        for wall, sr, q, n in ((cyl, ex_sr, ex_q, None), (sph, sph_sr, sph_q, sp["normal"])):
            assert abs(wall.stress_ratio(a * w, w) - sr) <= 1e-8 * abs(sr) + 1e-15, (wall.name, a)
            assert abs(wall.energy_flux(a * w, w) - q) <= 1e-8 * max(abs(q), floor), (wall.name, a)
        assert sph.normal_stress_factor(a * w, w) == pytest.approx((1 + e) * sp["normal"], rel=1e-12)


def test_quadrature_tends_to_the_expansions_at_small_bumpiness_and_slip():
    # (2.20)-(2.21) and (2.24)-(2.25) are the small v sin θ/√T limits: the S/N difference is
    # O((v sin θ/√T)²) relative (docs/wall_expansion_accuracy.md), so shrinking v sin θ by 10
    # shrinks it by ~100
    for cls in (BumpyFrictionlessWall, SphereBumpsWall):
        errs = []
        for a in (0.5, 0.05):
            walls = [cls(1.0, 0.0, 1.0, sin_theta_given=0.3, flux_model=m) for m in ("expansion", "quadrature")]
            sr = [wl.stress_ratio(a, 1.0) for wl in walls]
            errs.append(abs(sr[0] - sr[1]) / abs(sr[1]))
            assert walls[0].normal_stress_factor(a, 1.0) == pytest.approx(walls[1].normal_stress_factor(a, 1.0), rel=1e-13)
        assert 50 < errs[0] / errs[1] < 200, (cls.name, errs)


def test_quadrature_is_complex_step_differentiable():
    for wall in (BumpyFrictionlessWall(1.0, 0.0, 0.9, flux_model="quadrature"),
                 SphereBumpsWall(1.0, 0.0, 0.9, arrangement="hexagonal", flux_model="quadrature")):
        v, w, h = np.array([-1.3, 0.02, 0.4, 2.5]), 0.3, 1e-30
        for f in (wall.normal_stress_factor, wall.stress_ratio, wall.energy_flux):
            cs_v = np.imag(f(v + 1j * h, w)) / h
            cs_w = np.imag(f(v, w + 1j * h)) / h
            d = 1e-6
            assert np.allclose(cs_v, (f(v + d, w) - f(v - d, w)) / (2 * d), rtol=1e-6, atol=1e-8)
            assert np.allclose(cs_w, (f(v, w + d) - f(v, w - d)) / (2 * d), rtol=1e-6, atol=1e-8)


def test_quadrature_is_exactly_odd_and_even_in_slip_and_vectorised():
    q = wall_quadrature.SphereQuadrature(0.55)
    a = np.linspace(-6, 6, 25)
    n, s, d = q.integrals(a)
    assert np.allclose(s, -s[::-1], atol=1e-15) and np.allclose(d, d[::-1], rtol=1e-14)
    assert np.allclose(n, 1 + a**2 * 0.55**2 / 4, rtol=1e-15)
    two_d = q.integrals(a.reshape(5, 5))
    assert two_d[1].shape == (5, 5) and np.allclose(two_d[1].ravel(), s)

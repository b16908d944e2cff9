"""Fully developed flows of binary mixtures (thesis §3.2; granulex.mixture)."""

import re

import numpy as np
import pytest

import granulex
from granulex.io.convert import problem_from_scene
from granulex.closures.mixture import no_segregation_mass_ratio
from granulex.core.errors import ConvergenceError, SceneError
from tests.conftest import assert_scene_error, example_dict, scene_from

THEORIES = ("jenkins_mancini", "arnarson_jenkins")


def mixture_dict(delta_r=0.0, k=1.0, theory="jenkins_mancini", X=0.5, nu=0.338, e_AB=0.9, symmetric=False,
                 points=32, **flow):
    """The cell of Fig. 3.8 with species of size ratio 1 + δr (mean diameter 2 mm) and
    δm = k δr; all pairs e = 0.9 unless e_AB is given."""
    d = example_dict("binary_fig3_8")
    q = 1.0 + delta_r
    sB = 4.0 / (2.0 + delta_r)
    dm = k * delta_r
    mass_ratio = (1.0 + dm) / (1.0 - dm)
    d["species"]["A"].update(diameter=f"{sB * q} mm", density="2 g/cm^3", number_fraction=X)
    d["species"]["B"].update(diameter=f"{sB} mm", density=f"{2.0 * q**3 / mass_ratio} g/cm^3")
    d["species"]["AB"]["restitution"] = e_AB
    d["closures"]["mixture_theory"] = theory
    d["flow"].update(mean_volume_fraction=nu, **flow)
    d["solver"]["points"] = points
    if symmetric:
        d["walls"]["top"]["bump_gap"] = "0 mm"
    return d


def solve(d):
    return granulex.solve(scene_from(d))


# ------------------------------------------------------------------ identical species
@pytest.mark.parametrize("theory", THEORIES)
def test_identical_species_reproduce_the_single_species_solution(theory):
    d = mixture_dict(theory=theory, X=0.3, points=48)
    for i in "AB":
        d["species"][i].update(diameter="2 mm", density="2 g/cm^3", restitution=0.9, friction=0.1,
                               tangential_restitution=0.4)
    d["species"]["AB"] = {"restitution": 0.9, "friction": 0.1, "tangential_restitution": 0.4}
    for wall in d["walls"].values():
        wall.update(friction=0.15, tangential_restitution=0.3)
    mix = solve(d)
    single = {k: v for k, v in d.items() if k not in ("species", "closures", "solver")}
    single["particles"] = {"diameter": "2 mm", "density": "2 g/cm^3", "restitution": 0.9, "friction": 0.1,
                           "tangential_restitution": 0.4}
    single["closures"] = {"radial_distribution": "carnahan_starling"}  # (3.40) for identical spheres
    single["solver"] = {"points": 48}
    ref = solve(single)
    assert np.max(np.abs(mix.u_over_U - ref.u_over_U)) < 1e-9
    assert np.max(np.abs(mix.sqrtT_over_U - ref.sqrtT_over_U)) < 1e-9
    assert np.max(np.abs(mix.nu - ref.nu)) < 1e-9
    for i in "AB":
        assert np.max(np.abs(mix.profiles[f"phi_{i}"] - 1.0)) < 1e-10
    assert mix.profiles["nu_A"] == pytest.approx(0.3 * mix.nu, abs=1e-10)


# ------------------------------------------------------------------ constraints and outputs
@pytest.mark.parametrize("theory", THEORIES)
def test_each_species_mean_number_density_is_exact(theory):
    d = example_dict("binary_fig3_9")
    d["closures"]["mixture_theory"] = theory
    scene = scene_from(d)
    sol = granulex.solve(scene)
    th = problem_from_scene(scene).part("mixture").theory
    X, nu_bar = scene.part("mixture").number_fraction_A, sol.nu_bar_target
    n_bar = nu_bar / (th.v["A"] * X + th.v["B"] * (1 - X))
    y = sol.y_over_H
    for i, target in (("A", X * n_bar), ("B", (1 - X) * n_bar)):
        n_i = sol.profiles[f"nu_{i}"] / th.v[i]
        assert np.trapezoid(n_i, y) == pytest.approx(target, rel=1e-10, abs=0)
    assert sol.residual <= 1e-10 and sol.budget_closure < 1e-8
    # strong segregation in the temperature gradient: the larger A go where the grains are cold
    cold = int(np.argmin(sol.sqrtT_over_U))
    assert sol.profiles["phi_A"][cold] > 1.3 and sol.profiles["phi_B"][cold] < 0.8
    assert {"nu_A", "nu_B", "phi_A", "phi_B"} <= set(sol.columns())


# ------------------------------------------------------------------ exact vs simplified
def test_exact_and_simplified_theories_agree_to_first_order():
    """δm = δr = δ: the segregation φ_A − 1 is O(δ); the two theories differ by O(δ²)."""
    rows = []
    for delta in (0.08, 0.04, 0.02):
        ex, si = (solve(mixture_dict(delta, theory=t)) for t in THEORIES)
        rows.append((np.max(np.abs(ex.profiles["phi_A"] - 1.0)),
                     np.max(np.abs(ex.profiles["phi_A"] - si.profiles["phi_A"])),
                     np.max(np.abs(ex.sqrtT_over_U - si.sqrtT_over_U)),
                     np.max(np.abs(ex.u_over_U - si.u_over_U))))
    rows = np.array(rows)
    ratios = rows[:-1] / rows[1:]  # halving δ
    assert np.all((ratios[:, 0] > 1.8) & (ratios[:, 0] < 2.2))  # segregation: first order
    assert np.all(ratios[:, 1:] > 3.4)  # theory difference: second order


# ------------------------------------------------------------------ symmetry
@pytest.mark.parametrize("theory", THEORIES)
def test_counter_moving_symmetric_cell_is_symmetric(theory):
    d = mixture_dict(0.1, k=0.5, theory=theory, X=0.4, e_AB=0.85, symmetric=True)
    sol = solve(d)
    assert np.max(np.abs(sol.u_over_U + sol.u_over_U[::-1])) < 1e-10
    for f in (sol.sqrtT_over_U, sol.nu, sol.profiles["nu_A"], sol.profiles["phi_B"]):
        assert np.max(np.abs(f - f[::-1])) < 1e-10
    bottom, top = sol.walls
    assert bottom["slip_over_U"] == pytest.approx(-top["slip_over_U"], abs=1e-10)
    assert np.ptp(sol.profiles["phi_A"]) > 1e-3  # it does segregate (symmetrically)


# ------------------------------------------------------------------ no segregation (3.66)
def test_no_segregation_mass_ratio_mixes_and_the_reversed_ratio_segregates():
    nu, delta_r = 0.3, 0.1
    ratio = no_segregation_mass_ratio(nu)  # δm/δr = −R/c_m (corrected Eq. 3.66)
    spread = {}
    for theory in THEORIES:
        for sign in (1, -1):
            sol = solve(mixture_dict(delta_r, k=sign * ratio, theory=theory, nu=nu))
            spread[theory, sign] = max(np.max(np.abs(sol.profiles[f"phi_{i}"] - 1.0)) for i in "AB")
    assert spread["arnarson_jenkins", 1] < 0.01
    assert spread["jenkins_mancini", 1] < 0.01
    assert spread["arnarson_jenkins", -1] > 0.1 and spread["jenkins_mancini", -1] > 0.1


# ------------------------------------------------------------------ gravity (3.37)
@pytest.mark.parametrize("theory", THEORIES)
def test_transverse_gravity_stratifies_the_mixture(theory):
    flat, same = (solve(mixture_dict(0.0, k=0.0, theory=theory, nu=0.3, **g)) for g in ({}, {"gravity_number": 0.002}))
    assert "transverse_gravity" in same.active_effects and "transverse_gravity" not in flat.active_effects
    assert np.ptp(flat.pressure) < 1e-10 * flat.pressure[0]  # dP/dy = 0 without gravity
    assert np.all(np.diff(same.pressure) < 0)  # dP/dy = −ρg
    assert same.nu[0] > flat.nu[0] + 0.01 and same.nu[-1] < flat.nu[-1] - 0.01  # denser at the bottom
    assert np.max(np.abs(same.profiles["phi_A"] - 1.0)) < 1e-10  # identical species do not segregate
    mixed = solve(mixture_dict(0.1, k=1.0, theory=theory, nu=0.3, gravity_number=0.002))
    assert mixed.residual <= 1e-10 and mixed.budget_closure < 1e-8


@pytest.mark.parametrize("theory", THEORIES)
def test_a_load_that_packs_the_bottom_is_a_typed_error_saying_where(theory):
    """Stratification grows with g r_AB/U² until the bottom layer reaches random close
    packing; beyond, the solver reports how far the load got and how dense the layer is."""
    d = example_dict("binary_fig3_8")
    d["closures"]["mixture_theory"] = theory
    bottom = []
    for g in (0.002, 0.005, 0.01):
        d["flow"]["gravity_number"] = g
        sol = granulex.solve(scene_from(d))
        bottom.append(sol.nu[0])
    assert np.all(np.diff(bottom) > 0) and sol.nu[0] == np.max(sol.nu)  # the load piles the grains at y = 0
    d["flow"]["gravity_number"] = 0.02
    with pytest.raises(ConvergenceError, match="packs the mixture") as err:
        granulex.solve(scene_from(d))
    reached = float(re.search(r"g r_AB/U² = ([0-9.e-]+) \(of 0.02\)", err.value.hint).group(1))
    assert 0.01 < reached < 0.02  # beyond the load that still solves, short of the scene's
    nu_layer = float(re.search(r"reaches ν = ([0-9.]+)", err.value.hint).group(1))
    assert 0.95 * 0.64 < nu_layer <= 0.64 and "x/H = 0.00" in err.value.hint
    assert err.value.residual_history and err.value.last_iterate is not None


def test_number_fractions_are_reported_and_sum_to_one():
    sol = solve(mixture_dict(0.2, k=1.0, X=0.3))
    x_A, x_B = sol.profiles["number_fraction_A"], sol.profiles["number_fraction_B"]
    assert np.allclose(x_A + x_B, 1.0, atol=1e-14)
    assert np.allclose(x_A / 0.3, sol.profiles["phi_A"], rtol=1e-12)  # φ_i = (n_i/n)/(n̄_i/n̄)


# ------------------------------------------------------------------ bad inputs
@pytest.mark.parametrize("change, field", [
    (lambda d: d["species"]["A"].update(number_fraction=0.0), "species.A.number_fraction"),
    (lambda d: d["species"]["A"].update(number_fraction=1.0), "species.A.number_fraction"),
    (lambda d: d["species"]["A"].update(number_fraction=1.3), "species.A.number_fraction"),
    (lambda d: d["species"]["A"].pop("number_fraction"), "species.A.number_fraction"),
    (lambda d: d["species"]["B"].update(number_fraction=0.7), "species.B.number_fraction"),
    (lambda d: d["flow"].update(mean_volume_fraction=0.64), "flow.mean_volume_fraction"),
    (lambda d: d["flow"].update(mean_volume_fraction=0.7), "flow.mean_volume_fraction"),
    (lambda d: d["species"]["B"].update(diameter="0 mm"), "species.B.diameter"),
    (lambda d: d["species"]["A"].update(density="-1 g/cm^3"), "species.A.density"),
    (lambda d: d["species"]["AB"].update(restitution=1.2), "species.AB.restitution"),
    (lambda d: d["species"]["A"].update(colour="red"), "species.A.colour"),
    (lambda d: d["walls"]["top"].update(restitution={"A": 0.8}), "walls.top.restitution"),
    (lambda d: d["closures"].update(mixture_theory="jenkins_richman"), "closures.mixture_theory"),
    (lambda d: d["closures"].update(mixture_diffusion_terms=3), "closures.mixture_diffusion_terms"),
    (lambda d: d["solver"].update(model="fully_developed_1d"), "solver.model"),
    (lambda d: d.update(gas={"preset": "air", "pressure": "1 atm", "temperature": "293 K"}), "gas"),
    (lambda d: d.update(particles={"diameter": "2 mm", "density": "1 g/cm^3", "restitution": 0.9}), "particles"),
])
def test_bad_mixture_inputs_raise_scene_errors(change, field):
    d = example_dict("binary_fig3_8")
    change(d)
    assert_scene_error(d, field)


def test_single_species_scenes_reject_mixture_options():
    d = example_dict("symmetric_couette")
    d["flow"]["gravity"] = "9.81 m/s^2"
    with pytest.raises(SceneError, match="flow.gravity"):
        scene_from(d)
    d = example_dict("symmetric_couette")
    d["solver"] = {"model": "binary_mixture_1d"}
    with pytest.raises(SceneError, match="solver.model"):
        scene_from(d)


def test_per_species_wall_properties():
    d = example_dict("binary_fig3_8")
    d["walls"]["top"]["restitution"] = {"A": 0.7, "B": 0.9}
    scene = scene_from(d)
    top = scene.walls["top"]
    assert [w.bumps.restitution for w in top.species] == [0.7, 0.9]
    assert top.reference_wall.bumps.restitution == pytest.approx(0.8)  # number-fraction mean (n̄_A/n̄ = 0.5)
    assert granulex.solve(scene).residual <= 1e-10

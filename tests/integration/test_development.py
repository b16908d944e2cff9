"""Flow development (Chapter 5): the streamwise model against its limits, its conservation
laws and the thesis's claims (issue "Flow development", Tests (physics))."""

import json
import tomllib
import warnings
from functools import lru_cache

import numpy as np
import pytest

import granulex
from granulex.core.errors import ConvergenceError, SceneError
from granulex.core.tables import with_changes
from granulex.io.examples import example_text
from granulex.io.scene import Scene, scene_table


def scene(name, changes=None, unset=()):
    table, source = scene_table(name)
    return Scene.from_dict(with_changes(table, changes or {}, unset), source=source)


@lru_cache(maxsize=None)
def _solve(name, changes, unset, n):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", granulex.ClosureValidityWarning)
        return granulex.solve(scene(name, dict(changes), unset), n=n)


def solve(name, changes=None, unset=(), n=None):
    """The solution of an example with changes (solved once per module)."""
    return _solve(name, tuple(sorted((changes or {}).items())), tuple(unset), n)


EXPECTED_EFFECTS = {  # the registered effects a development scene calls for (the model implements them all)
    **{name: {"collisional_transport", "inelastic_dissipation", "side_walls"}
       for name in ("development_fig5_2", "development_fig5_4_frictional", "development_fig5_4_wide",
                    "development_fig5_5_L280", "development_fig5_5_L560", "development_fig5_7",
                    "development_fig5_7_fr0p00017", "development_fig5_8", "development_fig5_9",
                    "development_fig5_11", "development_fig5_11_st1000", "development_fig5_12",
                    "development_fig5_13", "development_cell_appendix_e")},
    **{name: {"collisional_transport", "inelastic_dissipation", "side_walls", "curvature"}
       for name in ("development_fig5_10", "development_fig5_10_frictional")},
}
for _name in ("development_fig5_7", "development_fig5_7_fr0p00017", "development_fig5_8", "development_fig5_9",
              "development_fig5_11", "development_fig5_11_st1000", "development_fig5_12", "development_fig5_13",
              "development_cell_appendix_e"):
    EXPECTED_EFFECTS[_name] = EXPECTED_EFFECTS[_name] | {"curvature"}


def test_every_development_example_is_listed():
    assert {n for n in granulex.example_names() if n.startswith("development_")} == set(EXPECTED_EFFECTS)


@pytest.mark.parametrize("name", sorted(EXPECTED_EFFECTS))
def test_every_development_example_solves_to_its_contract(name):
    """Each bundled development scene: its effects, the residual, 0 < ν < ν_c, ν̿ exact, a
    closed budget, production a source and dissipation a sink, the discretisation error
    estimate below 1e-3 on the scene's grid."""
    sol = solve(name)
    assert set(sol.active_effects) == EXPECTED_EFFECTS[name]
    assert sol.residual <= 1e-10 and np.all((sol.nu > 0) & (sol.nu < 0.64)) and np.all(sol.sqrtT_over_U > 0)
    assert sol.nu_bar == pytest.approx(sol.nu_bar_target, abs=1e-10)
    assert sol.budget_closure < 1e-8
    assert sol.energy_budget["shear_production"] > 0 > sol.energy_budget["collisional_dissipation"]
    assert sol.error < 1e-3


@pytest.fixture(scope="module")
def straight():
    return solve("development_fig5_2")


@pytest.fixture(scope="module")
def cell():
    return solve("development_fig5_7")


@pytest.fixture(scope="module")
def gas():
    return solve("development_fig5_11")


def region(sol, name):
    return next(r for r in sol.model_summary["regions"] if r["name"] == name)


def cross_section_means(table, n=64):
    """ν̄, ū/U, √T̄/U (plain means over y) of the depth-averaged solution of Chapter 3."""
    sol = granulex.solve(Scene.from_dict(table), n=n)
    y = sol.y_over_H
    return (float(np.trapezoid(sol.nu, y)), float(np.trapezoid(sol.u_over_U, y)),
            float(np.sqrt(np.trapezoid(sol.sqrtT_over_U**2, y))))


def long_section(table, U, nu, T, H_sigma, sigma_mm, n=512):
    """The channel of ``table`` made a straight section L = 250 H long, with ν̿ and the end
    states at the Chapter 3 means."""
    dev = {"length": f"{250 * H_sigma * sigma_mm} mm",
           "entrance": {"volume_fraction": nu, "fluctuation_velocity": f"{np.sqrt(T) * U} m/s"},
           "exit": {"volume_fraction": nu, "fluctuation_velocity": f"{np.sqrt(T) * U} m/s"}}
    return granulex.solve(Scene.from_dict({**table, "development": dev}), n=n)


# ------------------------------------------------------------------ the straight section and Chapter 3
def test_a_long_straight_section_from_the_chapter_3_state_reaches_its_fully_developed_limit():
    """The rectilinear_fig3_2 cell, L/H = 250, ν̿ and the end states those of its depth-averaged
    solution (Chapter 3): the middle is the section's fully developed limit to discretisation
    accuracy, whose cross section is the Chapter 3 solution itself; the limit departs from the
    Chapter 3 means by the error of assumption 1 of §5.1 (ν and T uniform across the section),
    which is large in this cell (ν spans 0.24–0.39 across it) and shrinks as the section thins."""
    table = tomllib.loads(example_text("rectilinear_fig3_2"))
    nu3, u3, w3 = cross_section_means(table)
    pb = granulex.solve(Scene.from_dict(table), n=16)  # for H/σ
    sol = long_section(table, 0.8, nu3, w3**2, pb.H_over_sigma, 2.0)
    mid = len(sol.nu) // 2
    fd = region(sol, "section")
    assert abs(sol.nu[mid] - fd["nu_FD"]) < 1e-8
    assert abs(sol.u_over_U[mid] - fd["u_FD_over_U"]) < 1e-8
    assert abs(sol.sqrtT_over_U[mid] - fd["sqrtT_FD_over_U"]) < 1e-8
    assert sol.error < 5e-3  # the Richardson estimate (the end layers dominate it)
    # the parallel profile is that of the Chapter 3 flow at the limit's volume fraction
    section = fd["cross_section"]
    assert section["nu_bar"] == pytest.approx(fd["nu_FD"], abs=1e-10)
    ref = with_changes(table, {"flow.mean_volume_fraction": fd["nu_FD"], "solver.points": 32})
    nu_r, u_r, _ = cross_section_means(ref, n=32)
    assert section["u_bar_over_U"] == pytest.approx(u_r, rel=1e-8)
    assert fd["u_sh_over_U"] == pytest.approx(section["u_walls_over_U"][1] - section["u_walls_over_U"][0], rel=1e-12)
    # ν̿ holds, so ν is that of Chapter 3; ū and √T carry the closure error of assumption 1
    assert sol.nu[mid] == pytest.approx(nu3, rel=1e-3)
    assert 0.10 < sol.u_over_U[mid] / u3 - 1 < 0.20
    assert abs(sol.sqrtT_over_U[mid] / w3 - 1) < 0.06


def test_in_a_thin_cell_the_long_section_reproduces_the_chapter_3_solution():
    """As the cross section becomes uniform (the same cell, 2.2σ high), the fully developed
    middle of a long section and the Chapter 3 solution agree within 0.5%."""
    table = with_changes(tomllib.loads(example_text("rectilinear_fig3_2")), {"geometry.bump_centre_separation": "9 mm"})
    nu3, u3, w3 = cross_section_means(table)
    sol = long_section(table, 0.8, nu3, w3**2, 2.20625, 2.0, n=256)
    mid = len(sol.nu) // 2
    for got, want in ((sol.nu[mid], nu3), (sol.u_over_U[mid], u3), (sol.sqrtT_over_U[mid], w3)):
        assert got == pytest.approx(want, rel=5e-3)


# ------------------------------------------------------------------ conservation and the budget
@pytest.mark.parametrize("fixture", ["straight", "cell", "gas"])
def test_mass_is_conserved_exactly_and_the_energy_terms_close(fixture, request):
    sol = request.getfixturevalue(fixture)
    Q = sol.model_summary["Q_star"]
    assert np.max(np.abs(sol.nu * sol.u_over_U - Q)) < 1e-13 * Q  # νū* = Q* (5.14)
    assert sol.budget_closure < 1e-8
    # locally: the terms at every balance node sum to zero (relative to their size)
    terms = np.array([v for k, v in sol.profiles.items() if k.startswith("energy:")])
    inner = slice(1, -1) if sol.coordinate == "x_over_L" and not sol.model_summary["track"]["periodic"] else slice(None)
    local = np.abs(terms[:, inner].sum(axis=0)) / np.abs(terms[:, inner]).sum(axis=0)
    assert local.max() < 1e-8
    if "Q_g" in sol.profiles:  # gas mass (5.31): (1 − ν) ū_g = Q*_g
        assert np.allclose((1 - sol.nu) * sol.profiles["u_g_over_U"], sol.profiles["Q_g"], rtol=1e-13, atol=0)


def test_the_energy_terms_of_fig_5_3_are_reported_signed(straight):
    b = straight.energy_budget
    for name in ("shear_production", "collisional_dissipation", "normal_stress_working", "wall_flux:bottom",
                 "wall_flux:top", "conduction", "convection", "side_wall_flux"):
        assert name in b
    assert b["shear_production"] > 0 > b["collisional_dissipation"]
    assert b["side_wall_flux"] < 0  # inelastic smooth side walls only take energy


# ------------------------------------------------------------------ the axisymmetric cell
def test_the_cell_without_force_or_distributors_is_uniform():
    sol = solve("development_fig5_7", unset=("development.distributors",))
    for f in (sol.nu, sol.u_over_U, sol.sqrtT_over_U):
        assert np.ptp(f) < 1e-10 * np.mean(np.abs(f))
    assert np.mean(sol.nu) == pytest.approx(0.33, abs=1e-12)
    fd = sol.model_summary["fully_developed_regions"]
    assert len(fd) == 1 and fd[0]["length_over_L"] == pytest.approx(1.0, abs=1e-12)
    assert region(sol, "cell")["nu_FD"] == pytest.approx(0.33, abs=1e-10)


def test_a_larger_body_force_gives_larger_variations_of_the_volume_fraction(cell):
    """Fig. 5.7: Fr_θ,co = 0.00083 against 0.00017."""
    weak = solve("development_fig5_7_fr0p00017")
    assert np.ptp(cell.nu) > 3.0 * np.ptp(weak.nu)
    # the co-flow region thins and speeds up, the counter-flow one compacts
    assert region(cell, "co-flow")["nu_FD"] < region(weak, "co-flow")["nu_FD"] < 0.33
    assert region(cell, "counter-flow")["nu_FD"] > region(weak, "counter-flow")["nu_FD"] > 0.33


def test_the_counter_flow_force_balances_the_co_flow_one(cell):
    """(5.28): f_co ∫_co ν dθ + f_cf ∫_cf ν dθ = 0, on the solved profile."""
    th = cell.profiles["theta_over_pi"]
    co = th < 1.0
    x = cell.profiles["x_over_sigma"]
    h = np.diff(np.append(x, x[0] + cell.model_summary["track"]["length_over_sigma"]))
    nu_next = np.roll(cell.nu, -1)
    integral = 0.5 * h * (cell.nu + nu_next)  # trapezoid, interval by interval
    fr_co, fr_cf = region(cell, "co-flow")["froude_number"], region(cell, "counter-flow")["froude_number"]
    total = fr_co * integral[co].sum() + fr_cf * integral[~co].sum()
    assert abs(total) < 1e-10 * fr_co * integral.sum()
    assert fr_cf < 0


def test_a_narrow_co_flow_region_does_not_develop_fully():
    """Fig. 5.8: with θ_D2 = π/2 and Fr_θ,co = 0.00083 the co-flow region does not develop
    fully; with θ_D2 = π it comes much closer to its fully developed limit."""
    narrow = solve("development_fig5_8")
    wide = solve("development_fig5_7")
    co = region(narrow, "co-flow")
    assert not co["develops_fully"]
    assert co["closest_approach"] > 3 * region(wide, "co-flow")["closest_approach"]
    assert not any("co-flow" in r["regions"] for r in narrow.model_summary["fully_developed_regions"])


def test_the_profile_is_smooth_across_the_distributors(cell):
    """(5.27): ν and dν/dx are continuous at a distributor: the one-sided slopes on either side
    of D2 agree to the discretisation error, though the force jumps there."""
    th, nu = cell.profiles["theta_over_pi"], cell.nu
    j = int(np.argmin(np.abs(th - 1.0)))
    x = cell.profiles["x_over_sigma"]
    left = (nu[j] - nu[j - 1]) / (x[j] - x[j - 1])
    right = (nu[j + 1] - nu[j]) / (x[j + 1] - x[j])
    curvature = np.max(np.abs(np.diff(nu, 2))) / (x[1] - x[0]) ** 2
    assert abs(right - left) <= 2.0 * curvature * (x[1] - x[0])


# ------------------------------------------------------------------ the race track
def test_the_half_race_track_is_a_period_of_the_whole_track():
    half = solve("development_fig5_10", n=128)
    full = solve("development_fig5_10", {"development.half_cell": False}, n=256)
    n = len(half.nu)
    assert np.allclose(full.nu[:n], half.nu, rtol=1e-8)
    assert np.allclose(full.nu[n:], half.nu, rtol=1e-8)
    assert full.model_summary["Q_star"] == pytest.approx(half.model_summary["Q_star"], rel=1e-10)


def test_the_race_track_bends_slow_and_compact_the_flow():
    sol = solve("development_fig5_10", n=128)
    straight, bend = region(sol, "straight"), region(sol, "bend")
    assert bend["nu_FD"] > straight["nu_FD"] and bend["u_FD_over_U"] < straight["u_FD_over_U"]
    seg = sol.model_summary["track"]["segments"]
    assert [s["kind"] for s in seg] == ["straight", "curve"]
    assert seg[1]["delta"] == pytest.approx(1 / 5.4, rel=2e-3)


# ------------------------------------------------------------------ gas–particle development
def test_the_isokinetic_region_moves_gas_and_solids_together():
    """Fig. 5.13: in the region D3 → D1, whose pressures a servo keeps equal, the mean gas and
    solid velocities agree within 2% (they differ by half elsewhere)."""
    sol = solve("development_fig5_13")
    th, ug, us = sol.profiles["theta_over_pi"], sol.profiles["u_g_over_U"], sol.u_over_U
    iso = (th > 1.75 + 0.02) & (th < 2.0 - 0.02)  # inside the region, away from the distributors' nodes
    assert abs(np.mean(ug[iso]) / np.mean(us[iso]) - 1) < 0.02
    # pointwise too, once ν has adjusted to the region (its first fifth) and before D1
    middle = (th > 1.8) & (th < 1.97)
    assert np.max(np.abs(ug[middle] / us[middle] - 1)) < 0.02
    co = (th > 0.1) & (th < 0.9)
    assert np.mean(ug[co]) / np.mean(us[co]) > 1.5


def test_leaks_reduce_the_gas_flow_downstream_of_the_injector(gas):
    """Fig. 5.12: with leaks, Q*_g falls downstream of D1 while the gas pressure is above the
    void's (the first quarter of the cell), and gains it back near D2; without, it is constant."""
    leaky = solve("development_fig5_12")
    th = leaky.profiles["theta_over_pi"]
    after, quarter = np.argmin(np.abs(th - 0.05)), np.argmin(np.abs(th - 0.5))
    assert leaky.profiles["Q_g"][quarter] < leaky.profiles["Q_g"][after] - 1e-3
    co = (th > 0.05) & (th < 0.95)
    assert np.ptp(gas.profiles["Q_g"][co]) < 1e-10
    assert leaky.model_summary["gas"]["leak_conductance"] > 0 == gas.model_summary["gas"]["leak_conductance"]


def test_the_same_overall_pressure_gradient_moves_the_particles_alike_at_both_stokes_numbers(gas):
    """Fig. 5.11: St = 400 and 1000 at R_τ,exp = 0.008: the particles' ν, ū and √T hardly
    change; at the larger St the gas slips more past them."""
    fast = solve("development_fig5_11_st1000")
    assert gas.model_summary["gas"]["St"] == pytest.approx(400, rel=1e-4)
    assert fast.model_summary["gas"]["St"] == pytest.approx(1000, rel=1e-4)
    for a, b in ((gas.nu, fast.nu), (gas.u_over_U, fast.u_over_U)):
        assert np.max(np.abs(a - b)) < 0.01 * np.max(np.abs(a))
    # the viscous dissipation, ∝ 1/St, cools the slower flow a little
    assert 1.0 < np.mean(fast.sqrtT_over_U) / np.mean(gas.sqrtT_over_U) < 1.03
    slip = lambda s: np.max(np.abs(s.profiles["u_g_over_U"] - s.u_over_U))  # noqa: E731
    assert slip(fast) > slip(gas)
    # R_τ (5.29) is local; R_τ,exp (5.30) the overall gradient: they vary in tandem
    th = gas.profiles["theta_over_pi"]
    co = (th > 0.3) & (th < 0.7)
    assert gas.profiles["R_tau"][co] == pytest.approx(0.008, rel=0.1)
    assert gas.model_summary["gas"]["R_tau_exp"] == pytest.approx(0.008, rel=1e-9)


def test_each_region_reports_what_the_experiment_measures(gas):
    """ν̄_FD, √T̄_FD and ū_g per region (the design of experiments of Appendix E): the means over
    a region's own fully developed nodes are those of the fully developed run that lies in it;
    the gas velocity of a region's limit follows from Darcy (5.33) at its mean pressure
    gradient: the injected gas outruns the solids in the co-flow region and lags them in the
    counter-flow one, and it is close to what the solution reaches there; with no mean gradient
    (the isokinetic region, P_D3 = P_D1) there is no slip at all."""
    for name, faster in (("co-flow", True), ("counter-flow", False)):
        r = region(gas, name)
        (run,) = [f for f in gas.model_summary["fully_developed_regions"] if f["regions"] == [name]]
        fd = r["fully_developed"]
        for key in ("nu_FD", "sqrtT_FD_over_U", "u_FD_over_U", "u_g_FD_over_U"):
            assert fd[key] == pytest.approx(run[key], rel=1e-3), key
        assert (r["u_g_FD_over_U"] > r["u_FD_over_U"]) is faster
        assert r["u_g_FD_over_U"] == pytest.approx(fd["u_g_FD_over_U"], rel=0.03)
    iso = region(solve("development_fig5_13"), "isokinetic")
    assert iso["mean_pressure_force"] == 0.0
    assert iso["u_g_FD_over_U"] == pytest.approx(iso["u_FD_over_U"], rel=1e-12)
    dry = solve("development_fig5_7")
    assert "u_g_FD_over_U" not in region(dry, "counter-flow")
    assert region(dry, "counter-flow")["fully_developed"]["nodes"] >= 3


# ------------------------------------------------------------------ Fig. 5.2 and the two simpler theories
def test_only_the_full_theory_captures_the_temperature_rise_before_the_exit(straight):
    """Fig. 5.2: the compression near the exit heats the flow through the working of the normal
    stress; the theory without it has no rise; production = dissipation solves too."""
    no_work = solve("development_fig5_2", {"development.energy": "no_normal_stress_work"})
    local = solve("development_fig5_2", {"development.energy": "local_balance"})
    x = straight.y_over_H
    plateau, end = (x > 0.5) & (x < 0.8), (x > 0.85) & (x < 0.99)
    rise = lambda s: np.max(s.sqrtT_over_U[end]) / np.mean(s.sqrtT_over_U[plateau])  # noqa: E731
    assert rise(straight) > 1.05
    assert rise(no_work) < 1.01
    assert "normal_stress_working" not in no_work.energy_budget
    assert set(local.energy_budget) == {"shear_production", "side_wall_shear_production", "collisional_dissipation"}


def test_a_given_flow_rate_and_the_mean_volume_fraction_it_gives_are_the_same_problem(straight):
    Q = straight.model_summary["Q_star"]
    again = solve("development_fig5_2", {"development.flow_rate": Q}, unset=("flow.mean_volume_fraction",))
    assert again.nu_bar == pytest.approx(0.3, abs=1e-9)
    assert np.allclose(again.nu, straight.nu, atol=1e-9)
    assert again.nu_bar_target is None and again.summary()["nu_bar_target"] is None


def test_longer_sections_develop_over_a_longer_stretch():
    """Fig. 5.5: L/σ = 140, 280, 560 — the fully developed stretch grows with L."""
    lengths = []
    for name in ("development_fig5_2", "development_fig5_5_L280", "development_fig5_5_L560"):
        sol = solve(name, n=256)
        L = sol.model_summary["track"]["length_over_sigma"]
        lengths.append(sum(r["length_over_L"] for r in sol.model_summary["fully_developed_regions"]) * L)
    assert lengths[0] < lengths[1] < lengths[2]


def test_the_tolerance_sets_where_the_flow_counts_as_fully_developed(cell):
    strict = solve("development_fig5_7", {"development.fully_developed_tolerance": 0.001})
    covered = lambda s: sum(r["length_over_L"] for r in s.model_summary["fully_developed_regions"])  # noqa: E731
    assert covered(strict) < covered(cell)
    for r in cell.model_summary["fully_developed_regions"]:
        assert {"start_x_over_L", "end_x_over_L", "nu_FD", "sqrtT_FD_over_U", "u_FD_over_U", "regions"} <= set(r)


# ------------------------------------------------------------------ the grid
def test_the_scheme_converges_at_second_order():
    """Three grids of the cell of Fig. 5.7 (weak force): the differences between successive
    grids at their common nodes fall four-fold (the distributors are nodes of every grid)."""
    sols = [solve("development_fig5_7_fr0p00017", n=n) for n in (128, 256, 512)]
    for key in ("nu", "u_over_U", "sqrtT_over_U"):
        f = [getattr(s, key) for s in sols]
        d1, d2 = np.max(np.abs(f[0] - f[1][::2])), np.max(np.abs(f[1] - f[2][::2]))
        assert 1.8 < np.log2(d1 / d2) < 2.3, key


# ------------------------------------------------------------------ scenes and the command line
@pytest.mark.parametrize("changes, unset, field", [
    ({"development.lenght": "1 m"}, (), "development.lenght"),
    ({}, ("development.entrance",), "development.entrance"),
    ({"development.energy": "adiabatic"}, (), "development.energy"),
    ({"development.half_cell": True}, (), "development.half_cell"),
    ({"development.flow_rate": 0.1}, (), "flow.mean_volume_fraction"),
    ({"development.distributors": [{"name": "D1", "angle": "0 deg"}]}, (), "development.distributors"),
])
def test_a_bad_straight_section_is_one_clear_error(changes, unset, field):
    with pytest.raises(SceneError) as err:
        scene("development_fig5_2", changes, unset)
    assert err.value.field == field


@pytest.mark.parametrize("changes, field", [
    ({"development.distributors": [{"name": "D1", "angle": "0 deg", "froude_number": "balance"}]},
     "development.distributors.froude_number"),
    ({"development.length": "1 m"}, "development.length"),
    ({"flow.body_force": "1 m/s^2"}, "flow.body_force"),
    ({"closures.drag": "koch_sangani_carman"}, "closures.drag"),
])
def test_a_bad_cell_is_one_clear_error(changes, field):
    with pytest.raises(SceneError) as err:
        scene("development_fig5_7", changes)
    assert err.value.field == field


def test_a_gas_cell_needs_its_pressures():
    with pytest.raises(SceneError) as err:
        scene("development_fig5_11", unset=("development.gas.R_tau_exp",))
    assert err.value.field == "development.distributors.D1.pressure"
    with pytest.raises(SceneError) as err:
        scene("development_fig5_13", {"development.distributors": [
            {"name": "D1", "angle": "0 deg"}, {"name": "D2", "angle": "180 deg"}, {"name": "D3", "angle": "315 deg"}]})
    assert err.value.field == "development.distributors.D3.pressure"


def test_a_gas_cell_takes_the_gas_packs_closures_by_name():
    """The development pack shares the gas pack's closure families (§5.4) without a [gas] table."""
    s = scene("development_fig5_11", {"closures.drag": "koch_sangani_carman", "closures.viscous_dissipation":
                                      "sangani_stokes"})
    assert s.closures["drag"] == "koch_sangani_carman" and s.closures["viscous_dissipation"] == "sangani_stokes"
    with pytest.raises(SceneError) as err:
        scene("development_fig5_11", {"closures.drag": "stokes_drag"})
    assert err.value.field == "closures.drag"


def test_the_cli_writes_the_streamwise_profiles_and_the_summary(tmp_path):
    from granulex.apps.cli import main

    assert main(["run", "development_fig5_11", "--out", str(tmp_path), "--points", "64"]) == 0
    header = (tmp_path / "profiles.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["x_over_L", "nu", "u_over_U", "sqrtT_over_U"]
    assert {"u_g_over_U", "Q_g", "P_g_ratio", "theta_over_pi"} <= set(header)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["coordinate"] == "x_over_L"
    assert {"Q_star", "fully_developed_regions", "regions", "energy_budget", "gas"} <= set(summary)
    assert (tmp_path / "profiles.png").stat().st_size > 0


def test_figure_5_3_is_drawn(tmp_path):
    from granulex.apps.figures import figure

    out = figure("5.3", tmp_path / "f.png")
    assert out.stat().st_size > 0


@pytest.mark.slow
@pytest.mark.parametrize("number", ["5.2", "5.4", "5.5", "5.7", "5.8", "5.9", "5.10", "5.11", "5.12", "5.13"])
def test_every_chapter_5_figure_is_drawn_with_all_its_cases(number, tmp_path):
    from granulex.apps.figures import figure, development_figure

    sols = development_figure(tmp_path / "f.png", number)
    assert not any(isinstance(s, ConvergenceError) for s in sols.values())
    assert figure(number, tmp_path / "g.png").stat().st_size > 0

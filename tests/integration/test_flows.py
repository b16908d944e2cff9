"""Fully developed dry flows: symmetry, constraints, scaling, convergence order, budgets."""

import numpy as np
import pytest

import granulex
from granulex.physics import dry_effects
from granulex.core.errors import ConvergenceError
from tests.conftest import example_dict, scene_from

EXPECTED_EFFECTS = {
    "symmetric_couette": {"collisional_transport", "inelastic_dissipation"},
    "knudsen_fig3_7_kn015": {"collisional_transport", "inelastic_dissipation"},
    "knudsen_fig3_7_kn030": {"collisional_transport", "inelastic_dissipation"},
    "knudsen_fig3_7_kn075": {"collisional_transport", "inelastic_dissipation"},
    "rectilinear_fig3_2": {"collisional_transport", "inelastic_dissipation", "side_walls"},
    "body_force_fig3_4": {"collisional_transport", "inelastic_dissipation", "side_walls", "body_force"},
    "couette_fig3_5": {"collisional_transport", "inelastic_dissipation", "side_walls", "curvature"},
    "cross_section_fig3_2": {"collisional_transport", "inelastic_dissipation"},
    "tracking_fig6_2": {"collisional_transport", "inelastic_dissipation", "side_walls"},  # Figs. 6.2-6.4
    # binary mixtures (Figs. 3.8-3.11), model binary_mixture_1d
    **{name: {"collisional_transport", "inelastic_dissipation"} for name in ("binary_fig3_8", "binary_fig3_9",
                                                                               "binary_fig3_10", "binary_fig3_11",
                                                                               "binary_fig3_11_cell")},
    # the binary mixture in the Couette cell with side walls (Fig. 3.12)
    "binary_fig3_12": {"collisional_transport", "inelastic_dissipation", "side_walls", "curvature"},
    # elastic spheres in a gas (Figs. 4.3, 4.7): the gas is the only sink
    **{name: {"collisional_transport", "gas_momentum", "drag", "viscous_dissipation", "relative_motion_production",
              "gas_viscous_stress"} for name in ("gas_fig4_3_st5", "gas_fig4_3_st100", "gas_fig4_7_re10", "gas_fig4_5",
                                                 "gas_fig4_10_nu0p1", "gas_fig4_10_nu0p2", "gas_fig4_10_nu0p3",
                                                 "gas_fig4_10_nu0p4", "gas_fig4_11_y8", "gas_fig4_11_y6")},
    # with side walls (§4.2.4): Fig. 4.12 solved in the cross section (which resolves the side
    # walls), Fig. 4.13 by the depth-averaged integral form
    "gas_fig4_12": {"collisional_transport", "gas_momentum", "drag", "viscous_dissipation", "relative_motion_production",
                    "gas_viscous_stress"},
    "gas_fig4_13": {"collisional_transport", "inelastic_dissipation", "side_walls", "gas_momentum", "drag",
                    "viscous_dissipation", "relative_motion_production", "gas_viscous_stress", "gas_pressure_gradient"},
    # the microgravity cell of Appendix E: gas and grains in an annulus with side walls
    "gas_cell_appendix_e": {"collisional_transport", "inelastic_dissipation", "side_walls", "curvature",
                            "gas_momentum", "drag", "viscous_dissipation", "relative_motion_production",
                            "gas_viscous_stress", "gas_centripetal_pressure"},
}


@pytest.fixture(scope="module")
def solutions():
    return {name: granulex.solve(granulex.load_scene(name)) for name in fully_developed_examples()}


def fully_developed_examples():
    """The bundled examples of the fully developed models (the developing flows of Chapter 5
    are tested in tests/integration/test_development.py)."""
    return [n for n in granulex.example_names() if not n.startswith("development_")]


def test_every_bundled_example_has_an_expected_effect_set():
    assert set(fully_developed_examples()) == set(EXPECTED_EFFECTS)


@pytest.mark.parametrize("name", sorted(EXPECTED_EFFECTS))
def test_bundled_example_solves_with_closed_budget(solutions, name):
    sol = solutions[name]
    assert set(sol.active_effects) == EXPECTED_EFFECTS[name]
    assert sol.residual <= 1e-10
    assert np.all(sol.sqrtT_over_U > 0) and np.all((sol.nu > 0) & (sol.nu < 0.64))
    # the mean volume fraction is imposed exactly (same quadrature as the constraint)
    assert sol.nu_bar == pytest.approx(sol.nu_bar_target, abs=1e-10)
    # the fluctuation-energy budget closes; production is a source, dissipation a sink
    assert sol.budget_closure < 1e-8
    b = sol.energy_budget
    sink = "collisional_dissipation" if "inelastic_dissipation" in sol.active_effects else "viscous_dissipation"
    assert b["shear_production"] > 0 and b[sink] < 0
    if "side_walls" in sol.active_effects:
        assert b["side_wall_shear_production"] > 0
    assert sol.error < 1e-3 and sol.wall_time_s > 0


def test_symmetric_couette_is_symmetric(solutions):
    sol = solutions["symmetric_couette"]
    assert np.max(np.abs(sol.u_over_U + sol.u_over_U[::-1])) < 1e-10
    assert np.max(np.abs(sol.sqrtT_over_U - sol.sqrtT_over_U[::-1])) < 1e-10
    assert np.max(np.abs(sol.nu - sol.nu[::-1])) < 1e-10
    bottom, top = sol.walls
    assert bottom["slip_over_U"] == pytest.approx(-top["slip_over_U"], abs=1e-10)


@pytest.mark.parametrize("name", ["symmetric_couette", "rectilinear_fig3_2"])
def test_pressure_is_uniform_across_a_channel(solutions, name):
    # (3.19), (3.24): P = const in rectilinear flow without transverse body force
    p = solutions[name].pressure
    assert np.ptp(p) / p.mean() < 1e-12


def test_annulus_pressure_balances_centripetal_acceleration(solutions):
    # (3.31): dP/dr = ρ u²/r, so P grows outward; check the discrete balance to O(h²)
    sol = solutions["couette_fig3_5"]
    r, p = sol.r_over_sigma, sol.pressure
    dpdr = np.gradient(p, r)
    rhs = sol.nu * sol.u_over_U**2 / r
    assert np.all(np.diff(p) > 0)
    assert np.max(np.abs(dpdr[2:-2] - rhs[2:-2])) < 1e-3 * np.max(rhs)


def test_doubling_the_wall_speed_doubles_velocities_without_body_force(fig32_dict):
    base = granulex.solve(scene_from(fig32_dict), n=64)
    fig32_dict["walls"]["top"]["velocity"] = "1.6 m/s"
    fig32_dict["flow"]["reference_velocity"] = "0.8 m/s"  # keep U, so profiles are in the same unit
    fast = granulex.solve(scene_from(fig32_dict), n=64)
    assert np.allclose(fast.u_over_U, 2 * base.u_over_U, rtol=1e-8)
    assert np.allclose(fast.sqrtT_over_U, 2 * base.sqrtT_over_U, rtol=1e-8)
    assert np.allclose(fast.nu, base.nu, rtol=1e-8)


def _self_convergence_orders(d, grids):
    sols = [granulex.solve(scene_from(d), n=n) for n in grids]
    orders = {}
    for key in ("u_over_U", "sqrtT_over_U", "nu"):
        f = [getattr(s, key) for s in sols]
        diffs = [np.max(np.abs(f[i + 1][::2] - f[i])) for i in range(len(f) - 1)]
        orders[key] = np.log2(np.array(diffs[:-1]) / np.array(diffs[1:]))
    return sols, orders


def test_smooth_scene_converges_at_second_order(couette_dict):
    _, orders = _self_convergence_orders(couette_dict, (32, 64, 128, 256))
    for key, p in orders.items():
        assert np.all(np.abs(p - 2.0) < 0.05), (key, p)


def test_depth_averaged_solution_is_second_order(fig32_dict):
    # the side-wall traction and flux switch from sticking to sliding at some y (kinks in
    # the sources, Eqs. 2.88-2.89), so successive orders oscillate about 2 (2.19, 1.56,
    # 2.08, 1.96 for √T); over four refinements the order is 2
    sols, orders = _self_convergence_orders(fig32_dict, (32, 64, 128, 256, 512))
    for key, p in orders.items():
        mean_order = p.mean()
        assert 1.85 < mean_order < 2.15, (key, p)
    # and the two-grid Richardson estimate of the n = 64 solution predicts its error
    # against the n = 512 solution (64 times more accurate)
    for key, field in (("u", "u_over_U"), ("w", "sqrtT_over_U"), ("nu", "nu")):
        true_err = np.max(np.abs(getattr(sols[1], field) - getattr(sols[4], field)[::8]))
        assert sols[1].error_estimate[key] == pytest.approx(true_err, rel=0.3), key


def test_body_force_raises_slip_at_the_stationary_wall(solutions):
    # Fig. 3.4: the Poiseuille part raises the slip at the stationary boundary, heats the
    # grains there and packs them near the moving boundary
    plain, forced = solutions["rectilinear_fig3_2"], solutions["body_force_fig3_4"]
    assert forced.wall("bottom")["slip_over_U"] > 3 * plain.wall("bottom")["slip_over_U"]
    assert forced.sqrtT_over_U[0] > forced.sqrtT_over_U[-1]
    assert forced.nu[-1] > forced.nu[0]


def test_absent_effects_are_never_evaluated(monkeypatch, couette_dict):
    def forbidden(self, s):
        raise AssertionError(f"{type(self).__name__} evaluated in a scene without it")

    for cls in (dry_effects.SideWalls, dry_effects.BodyForce, dry_effects.Curvature):
        for method in ("momentum", "energy", "pressure_gradient"):
            monkeypatch.setattr(cls, method, forbidden)
    sol = granulex.solve(scene_from(couette_dict), n=32)
    assert sol.active_effects == ["collisional_transport", "inelastic_dissipation"]


def test_elastic_frictionless_spheres_have_no_dissipation_effect(couette_dict):
    couette_dict["particles"].update(restitution=1.0, friction=0.0)
    sol = granulex.solve(scene_from(couette_dict), n=32)
    assert "inelastic_dissipation" not in sol.active_effects
    assert "collisional_dissipation" not in sol.energy_budget
    # the inelastic bumpy walls are then the only sink: they absorb all shear work
    assert sol.energy_budget["wall_flux:bottom"] < 0
    assert sol.budget_closure < 1e-8


def test_excluding_an_effect_the_scene_lacks_is_rejected(couette_dict):
    couette_dict["effects"] = {"exclude": ["side_walls"]}
    with pytest.raises(granulex.SceneError, match="effects.exclude"):
        granulex.solve(scene_from(couette_dict))


def test_solver_failure_is_a_typed_error_with_history(couette_dict):
    couette_dict["solver"] = {"max_iterations": 1}
    with pytest.raises(ConvergenceError) as err:
        granulex.solve(scene_from(couette_dict), n=32)
    assert len(err.value.residual_history) >= 2
    assert np.isfinite(err.value.final_residual) and err.value.final_residual > 1e-10


def test_rtol_refines_until_the_estimate_meets_it(fig32_dict):
    sol = granulex.solve(scene_from(fig32_dict), n=16, rtol=1e-6)
    assert sol.error <= 1e-6 and sol.n > 16


def test_continuation_reaches_a_scene_newton_cannot_start(fig32_dict):
    # strongly dissipative grains: Newton from the default guess stagnates; continuation
    # from weakly dissipative grains reaches the scene and records its path (e = 0.75: since
    # the first guess takes T from the simple-shear balance, Newton starts e = 0.8 by itself)
    from granulex.io.convert import problem_from_scene
    from granulex.models.single_1d import SingleSpecies1D
    from granulex.solvers.driver import make_attempt, strategy
    from granulex.solvers.newton import newton

    fig32_dict["particles"]["restitution"] = 0.75
    problem = problem_from_scene(scene_from(fig32_dict))
    model = SingleSpecies1D(problem, 64)
    with pytest.raises(ConvergenceError):
        newton(model, model.initial_guess(), 1e-10, 60)
    path = []
    z, hist = strategy("auto").solve(make_attempt(problem, SingleSpecies1D, (64,), path=path))
    lams = [p["lambda"] for p in path]
    assert lams[0] == 0.0 and lams[-1] == 1.0 and np.all(np.diff(lams) > 0)
    assert path[0]["e_eff"] == pytest.approx(0.9) and path[-1]["e_eff"] == pytest.approx(problem.e_eff)
    assert np.max(np.abs(model.residual(z))) <= 1e-10
    sol = granulex.solve(scene_from(fig32_dict), n=64)
    assert np.allclose(sol.u_over_U, model.unpack(z)[0], atol=1e-9)
    assert sol.continuation_path  # the solution says how it got there


def test_a_jammed_scene_fails_with_the_likely_cause(fig32_dict):
    fig32_dict["particles"]["restitution"] = 0.5
    # from weakly dissipative grains, the branch of steady solutions folds back before
    # e = 0.5 (pseudo-arclength continuation finds the fold), with a dense layer forming
    with pytest.raises(ConvergenceError, match="folds back at e_eff|layer near ν_c") as err:
        granulex.solve(scene_from(fig32_dict), n=64)
    assert err.value.residual_history and err.value.final_residual > 1e-10


def test_a_scene_without_any_energy_sink_is_rejected(couette_dict):
    # elastic, frictionless grains and walls: T grows for ever, no steady state exists
    couette_dict["particles"].update(restitution=1.0, friction=0.0)
    for wall in ("bottom", "top"):
        couette_dict["walls"][wall].update(restitution=1.0, friction=0.0)
    with pytest.raises(granulex.SceneError, match="sink of fluctuation energy") as err:
        granulex.solve(scene_from(couette_dict), n=32)
    assert err.value.field == "particles.restitution"

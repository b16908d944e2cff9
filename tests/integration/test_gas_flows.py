"""Gas–particle flows of Chapter 4: 1-D rectilinear flow (4.18)-(4.20) between bumpy walls."""

import warnings

import attrs
import numpy as np
import pytest

import granulex
from granulex.core import registry
from granulex.core.errors import ClosureValidityWarning, ConvergenceError, SceneError, UnknownNameError
from granulex.gas import scene_with_groups
from granulex.gas.effects import GasEffect
from granulex.io.convert import problem_from_scene
from granulex.physics.effects import registered_effects
from granulex.solvers.driver import solve_problem
from tests.conftest import example_dict, scene_from

GAS_EFFECTS = ["gas_momentum", "drag", "viscous_dissipation", "relative_motion_production", "gas_viscous_stress"]
AIR = {"preset": "air", "pressure": "1 atm", "temperature": "293.15 K"}


def with_gas(name="symmetric_couette", **gas):
    d = example_dict(name)
    d["gas"] = dict(gas or AIR)
    return d


def solve(d, n=64):
    """Solve a scene, or a scene dict."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClosureValidityWarning)
        return granulex.solve(scene_from(d) if isinstance(d, dict) else d, n=n)


def summarise(d, n=64):
    """(problem, model summary) of a scene: the summary holds what the gas effects report."""
    pb = problem_from_scene(scene_from(d))
    model, z, _, _ = solve_problem(pb, n)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClosureValidityWarning)
        return pb, model.summarise(z)


def max_difference(a, b):
    return max(np.max(np.abs(a.u_over_U - b.u_over_U)), np.max(np.abs(a.sqrtT_over_U - b.sqrtT_over_U)),
               np.max(np.abs(a.nu - b.nu)))


@pytest.fixture(scope="module")
def dry():
    return granulex.solve(granulex.load_scene("symmetric_couette"), n=64)


# --------------------------------------------------------------------------- groups and examples
@pytest.mark.parametrize("name, St_prime, Re_prime", [("gas_fig4_3_st5", 5.0, 0.1), ("gas_fig4_3_st100", 100.0, 0.1),
                                                      ("gas_fig4_7_re10", 100.0, 10.0)])
def test_bundled_gas_examples_realise_the_thesis_groups(name, St_prime, Re_prime):
    pb = problem_from_scene(granulex.load_scene(name))
    gas = pb.part("gas")
    assert gas.St_prime(pb.H) == pytest.approx(St_prime, rel=1e-4) and gas.Re_prime(pb.H) == pytest.approx(Re_prime, rel=1e-4)
    assert gas.Y_prime(pb.H) == pytest.approx(12.0, rel=1e-5) and pb.H == pytest.approx(11.0, rel=1e-5)
    # St = St' Y'/H (the thesis's St, on the flow width, is "slightly" larger, §4.2.2)
    assert gas.St == pytest.approx(St_prime * 12 / 11, rel=1e-4)
    assert gas.eps_m == pytest.approx(0.01, rel=1e-4) and gas.R_tau == 0.0
    for wall in pb.walls:  # averaged bumpiness of §4.2.2 for d = 5.84, s = 0.16, σ = 5.84
        assert wall.sin_theta == pytest.approx(0.5 * (6 / 11.68 + 5 * 6 / (4 * 11.68)), rel=1e-5)
    assert pb.e_eff == 1.0 and "inelastic_dissipation" not in pb.active_effects


# --------------------------------------------------------------------------- limits
def test_large_stokes_number_recovers_the_dry_solution_continuously(dry):
    # µ_g and ρ_g divided by k: Re fixed, St ∝ k; the gas terms vanish like 1/St
    diffs, St = [], []
    for k in (1, 10, 100, 1000, 10000):
        d = with_gas(viscosity=f"{1.8e-5 / k} Pa*s", density=f"{1.2 / k} kg/m^3", pressure="1 atm")
        sol = solve(d)
        diffs.append(max_difference(sol, dry))
        St.append(problem_from_scene(scene_from(d)).part("gas").St)
    assert np.all(np.diff(diffs) < 0)
    assert diffs[0] > 1e-3 and diffs[-1] < 2e-6
    # first order in 1/St (×10 in St, ÷ 8.5-9.5: ln(1/ε_m) grows slowly as ε_m ∝ k^-½)
    ratios = np.array(diffs[:-1]) / np.array(diffs[1:])
    assert np.all((8.0 < ratios) & (ratios < 10.5)), ratios
    assert St[-1] > 5e6


def test_excluding_every_gas_effect_gives_the_dry_solution(dry):
    d = with_gas()
    d["effects"] = {"exclude": GAS_EFFECTS}
    sol = solve(d)
    assert sol.active_effects == dry.active_effects
    assert max_difference(sol, dry) < 1e-10


def test_without_a_gas_no_gas_closure_is_evaluated(monkeypatch, couette_dict):
    def forbidden(*args, **kwargs):
        raise AssertionError("a gas closure was evaluated in a scene without gas")

    for family, method in (("verberg_koch", "R_diss"), ("sangani_stokes", "R_diss"), ("koch_sangani_carman", "R_drag"),
                           ("koch_sangani_production", "S_star"), ("happel_brenner", "R_mu")):
        monkeypatch.setattr(registry.resolve("granulex.closures", family), method, forbidden)
    for cls in registered_effects():
        if issubclass(cls, GasEffect):
            for method in ("momentum", "energy", "extra_sources", "momentum_flux", "initial_temperature"):
                monkeypatch.setattr(cls, method, forbidden)
    pb = problem_from_scene(scene_from(couette_dict))
    assert "gas" not in pb.parts and not any(isinstance(e, GasEffect) for e in pb.effects)
    sol = granulex.solve(scene_from(couette_dict), n=32)
    assert sol.active_effects == ["collisional_transport", "inelastic_dissipation"]


# --------------------------------------------------------------------------- structure of the flow
def test_identical_walls_without_pressure_gradient():
    pb, out = summarise(example_dict("gas_fig4_3_st5"), n=128)
    gas = out["effects"]["gas_momentum"]
    u_s, u_g, x = out["u"], gas["u_g"], out["x_over_H"]
    # antisymmetric about the centre line, gas no-slip at the flow boundary
    assert np.max(np.abs(u_g + u_g[::-1])) < 1e-10 and u_g[0] == pytest.approx(pb.wall_speeds[0], abs=1e-14)
    slip = np.abs(u_g - u_s)
    core = (x > 0.25) & (x < 0.75)
    assert slip[0] > 0.05  # the solids slip at the walls, the gas does not
    assert np.max(slip[core]) < 0.01 * slip[0]  # ... and they move together away from the walls
    b = out["budget"]
    assert 0 < b["relative_motion_production"] < 0.01 * b["shear_production"]
    assert b["gas_stress_production"] > 0 and b["viscous_dissipation"] < 0


def _scene(key, v, continuation="auto"):
    """gas_fig4_3_st100 (St' = 100, Re' = 0.1) with St' or Re' set to v (granulex.gas.scene_with_groups)."""
    scene = scene_with_groups(granulex.load_scene("gas_fig4_3_st100"), **{key: v})
    scene = scene.evolve(solver=attrs.evolve(scene.solver, continuation=continuation))
    pb = problem_from_scene(scene)
    gas = pb.part("gas")
    assert getattr(gas, key)(pb.H) == pytest.approx(v, rel=1e-12)
    assert gas.eps_m == pytest.approx(0.01, rel=1e-5) and gas.Y_prime(pb.H) == pytest.approx(12.0, rel=1e-5)
    return scene


def _sweep(key, values, continuation="auto"):
    """2T^½/(Γσ), Γ = U/Y', Y' = 12σ (Fig. 4.3), and the solutions."""
    sols = [solve(_scene(key, v, continuation)) for v in values]
    return np.array([24.0 * sol.sqrtT_over_U for sol in sols]), sols


def test_temperature_falls_with_decreasing_stokes_number_on_the_branch_from_the_dry_limit():
    # Fig. 4.3: St' = 100, 50, 40, 30, 20, 15, 10 and 5 at Re' = 0.1, from top to bottom. The
    # branch Fig. 4.3 follows is the one connected to St → ∞ (the LB runs, and the thesis's
    # discussion, lower St' from the nearly dry flow): continuation in St' from St' = 100
    St = (100.0, 50.0, 40.0, 30.0, 20.0, 15.0, 10.0)
    w, sols = _sweep("St_prime", St, continuation="stokes")
    centre = w[:, w.shape[1] // 2]
    assert np.all(np.diff(centre) < 0) and np.all(np.diff(w.mean(axis=1)) < 0)
    assert np.all(np.diff(w, axis=0) < 0)  # T falls at every y
    assert 8.5 < w[0].mean() < 9.5
    # the walls become the main source, so the profile turns concave (hotter at the walls)
    assert w[-1][0] > 5 * centre[-1]
    # the path is recorded: St' lowered monotonically from 100 to the scene's
    path = [p["St_prime"] for p in sols[-1].continuation_path if "St_prime" in p]
    assert path[0] == pytest.approx(100.0, rel=1e-4) and path[-1] == pytest.approx(St[-1], rel=1e-4)
    assert np.all(np.diff(path) < 0)
    # for St' ≥ 10 Newton from the default guess lands on the same branch
    direct = solve(_scene("St_prime", St[-1]))
    assert max_difference(direct, sols[-1]) < 1e-8

    # St' = 5: as St' falls the cold core densifies and reaches ν_c before St' = 5 (the
    # branch has no collisional steady state there), and the error says so
    with pytest.raises(ConvergenceError, match="connected to St' → ∞") as err:
        solve(_scene("St_prime", 5.0, continuation="stokes"))
    assert "ν_c" in err.value.hint and "x/H = 0.50" in err.value.hint and err.value.residual_history
    # ... while Newton from the simple-shear guess (7.4) finds a nearly homogeneous state on
    # another branch: colder on average than St' = 10, but hotter in the centre
    uniform = 24.0 * solve(_scene("St_prime", 5.0)).sqrtT_over_U
    assert uniform.mean() < w[-1].mean() and uniform[len(uniform) // 2] > centre[-1]
    assert np.ptp(uniform) < 0.5 * uniform.mean() < np.ptp(w[-1])


def test_scene_with_groups_keeps_the_other_groups_and_rejects_bad_requests():
    base = granulex.load_scene("gas_fig4_3_st100")
    pb0 = problem_from_scene(base)
    pb = problem_from_scene(scene_with_groups(base, St_prime=20.0, Re_prime=2.0))
    gas = pb.part("gas")
    assert (gas.St_prime(pb.H), gas.Re_prime(pb.H)) == (pytest.approx(20.0, rel=1e-12), pytest.approx(2.0, rel=1e-12))
    assert gas.eps_m == pb0.part("gas").eps_m and pb.H == pb0.H and pb.nu_bar == pb0.nu_bar
    with pytest.raises(SceneError) as err:
        scene_with_groups(base, St_prime=-5.0)
    assert err.value.field == "St_prime"
    with pytest.raises(SceneError) as err:
        scene_with_groups(granulex.load_scene("symmetric_couette"), Re_prime=1.0)
    assert err.value.field == "gas"


def test_stokes_continuation_is_a_validated_solver_option():
    d = example_dict("gas_fig4_3_st100")
    d["solver"] = {"continuation": "stoke"}
    with pytest.raises(SceneError) as err:
        scene_from(d)
    assert err.value.field == "solver.continuation"
    dry = example_dict("symmetric_couette")
    dry["solver"] = {"continuation": "stokes"}  # parses, but there is no Stokes number to continue in
    with pytest.raises(SceneError, match="gas") as err:
        granulex.solve(scene_from(dry), n=16)
    assert err.value.field == "solver.continuation"


def test_temperature_falls_with_increasing_reynolds_number():
    # Fig. 4.7: Re' = 0.1, 0.5, 1, 2, 10 at St' = 100; T falls to "about 1/16" at Re' = 10
    w, _ = _sweep("Re_prime", (0.1, 0.5, 1.0, 2.0, 10.0))
    assert np.all(np.diff(w, axis=0) < 0)
    T_ratio = (w[-1] ** 2).mean() / (w[0] ** 2).mean()
    assert 1 / 25 < T_ratio < 1 / 10


# --------------------------------------------------------------------------- budgets
def test_momentum_and_energy_budgets_close_with_a_pressure_gradient():
    d = with_gas(**AIR, pressure_gradient="-30 Pa/m")
    pb, out = summarise(d)
    assert "gas_pressure_gradient" in pb.active_effects and pb.part("gas").R_tau > 0
    P = out["P"]
    solid = (-out["walls"][0]["stress_ratio"] * P[0], out["walls"][1]["stress_ratio"] * P[-1])
    on_solid = out["effects"]["gas_viscous_stress"]["gas_on_solid_shear_stress_walls"]
    gas = out["effects"]["gas_momentum"]["gas_shear_stress_walls"]
    total = [solid[i] + on_solid[i] + gas[i] for i in range(2)]
    # solid + gas: the walls' shear stresses balance the pressure-gradient force over the channel
    force = pb.H * pb.part("gas").dpg_dx(pb.H)
    assert total[1] - total[0] == pytest.approx(force, rel=1e-10, abs=1e-15)
    assert abs(force) > 0.1 * abs(solid[0])  # and the force matters
    # mean volume fraction and the fluctuation-energy budget
    assert out["nu_bar"] == pytest.approx(pb.nu_bar, abs=1e-10)
    b = out["budget"]
    assert abs(sum(b.values())) / sum(abs(v) for v in b.values()) < 1e-10
    assert {"viscous_dissipation", "relative_motion_production", "gas_stress_production"} <= set(b)


def test_gas_solution_converges_at_second_order():
    d = example_dict("gas_fig4_3_st100")
    fields = []
    for n in (32, 64, 128, 256):
        pb, out = summarise(d, n=n)
        fields.append({"u": out["u"], "w": out["w"], "u_g": out["effects"]["gas_momentum"]["u_g"]})
    for key in ("u", "w", "u_g"):
        diffs = [np.max(np.abs(fields[i + 1][key][::2] - fields[i][key])) for i in range(3)]
        orders = np.log2(np.array(diffs[:-1]) / np.array(diffs[1:]))
        assert np.all(orders > 1.8), (key, orders)


# --------------------------------------------------------------------------- units
def test_a_scene_in_cgs_and_in_si_gives_identical_dimensionless_answers():
    si = example_dict("gas_fig4_3_st5")
    si["gas"] = {"viscosity": "1.8134058821488238e-5 Pa*s", "pressure": "101325 Pa", "temperature": "293.15 K",
                 "molar_mass": "0.0289644 kg/mol", "pressure_gradient": "-0.5 Pa/m"}
    cgs = example_dict("gas_fig4_3_st5")
    cgs["particles"].update(diameter="0.00646872 cm", density="0.270919 g/cm^3")
    cgs["geometry"]["bump_centre_separation"] = "0.0840933 cm"
    for wall, sign in (("bottom", "-"), ("top", "")):
        cgs["walls"][wall].update(bump_diameter="0.00646872 cm", bump_gap="0.00100797 cm",
                                  velocity=f"{sign}55.8768 cm/s")
    cgs["gas"] = {"viscosity": "1.8134058821488238e-4 P", "pressure": "1013250 Ba", "temperature": "293.15 K",
                  "molar_mass": "28.9644 g/mol", "pressure_gradient": "-0.05 dyn/cm^3"}
    a, b = problem_from_scene(scene_from(si)), problem_from_scene(scene_from(cgs))
    for key, value in a.part("gas").groups(a.H).items():
        assert b.part("gas").groups(b.H)[key] == pytest.approx(value, rel=1e-12), key
    assert a.part("gas").R_tau != 0.0 and a.active_effects == b.active_effects
    sa, sb = solve(si, n=32), solve(cgs, n=32)
    assert max_difference(sa, sb) < 1e-10


# --------------------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("gas, field", [
    ({"viscosity": "1.8e-5 Pa*s", "pressure": "-1 atm", "temperature": "293 K", "molar_mass": "29 g/mol"},
     "gas.pressure"),
    ({"viscosity": "1.8e-5 Pa*s", "density": "12 kg/m^3", "pressure": "1 atm", "temperature": "293 K",
      "molar_mass": "28.96 g/mol"}, "gas.density"),
    ({"viscosity": "1.8e-5 m/s", "density": "1.2 kg/m^3"}, "gas.viscosity"),
    ({"preset": "air", "pressure_gradient": "5 Pa"}, "gas.pressure_gradient"),
    ({"preset": "air", "presure": "1 atm"}, "gas.presure"),
    # ε_m = 9.76 λ_g/σ ≥ 1: a rarefied gas
    ({"preset": "air", "pressure": "1 Pa"}, "gas.pressure"),
])
def test_bad_gas_inputs_name_the_field(gas, field):
    with pytest.raises(SceneError) as err:
        problem_from_scene(scene_from(with_gas(**gas)))
    assert err.value.field == field


def test_gas_closures_are_resolved_within_their_family():
    d = with_gas()
    d["closures"] = {"drag": "koch_sangani_carmen"}
    with pytest.raises(UnknownNameError, match="did you mean 'koch_sangani_carman'"):
        scene_from(d)
    d["closures"] = {"drag": "happel_brenner"}  # registered, but a suspension viscosity
    with pytest.raises(UnknownNameError, match="closures.drag"):
        scene_from(d)
    d["closures"] = {"viscous_dissipation": "sangani_stokes"}
    assert problem_from_scene(scene_from(d)).part("gas").viscous_dissipation.name == "sangani_stokes"


def test_incompatible_effect_choices_are_rejected():
    d = with_gas()
    d["effects"] = {"exclude": ["gas_momentum"]}  # drag etc. need the gas velocity
    with pytest.raises(SceneError, match="'drag' needs 'gas_momentum'"):
        problem_from_scene(scene_from(d))
    d = with_gas(viscosity="1.8e-5 Pa*s", density="1.2 kg/m^3")  # no pressure: no mean free path, no ε_m
    with pytest.raises(SceneError, match="viscous_dissipation") as err:
        problem_from_scene(scene_from(d))
    assert err.value.field == "gas.pressure"
    d["effects"] = {"exclude": ["viscous_dissipation"]}
    assert "viscous_dissipation" not in problem_from_scene(scene_from(d)).active_effects
    d = with_gas()
    d["effects"] = {"exclude": ["gas_pressure_gradient"]}  # the scene has no pressure gradient
    with pytest.raises(SceneError, match="not present"):
        problem_from_scene(scene_from(d))


def test_volume_fractions_outside_the_correlations_are_reported():
    d = with_gas()
    d["flow"]["mean_volume_fraction"] = 0.45
    with pytest.warns(ClosureValidityWarning) as record:
        problem_from_scene(scene_from(d))
    text = " ".join(str(w.message) for w in record)
    for name in ("verberg_koch", "koch_sangani_production", "happel_brenner"):
        assert name in text
    assert "koch_sangani_carman" not in text  # (4.11) covers ν ≥ 0.4
    # a user drag correlation with a narrower range is named too, before and after the solve
    from granulex.gas.families import Drag

    class NarrowDrag(Drag):
        name = "test_narrow_drag"
        reference = "test"
        validity = {"nu": (0.0, 0.2)}

        def R_drag(self, nu):
            return (1.0 - nu) ** -3.65

    registry.register("granulex.closures")(NarrowDrag)
    d = with_gas()
    d["closures"] = {"drag": "test_narrow_drag"}
    with pytest.warns(ClosureValidityWarning, match="drag 'test_narrow_drag': nu spans"):
        granulex.solve(scene_from(d), n=32)


# --------------------------------------------------------------------------- wide channels and simple shear
def _core_against_simple_shear(pb, n):
    """(T^½/(Γσ) at the centre line over simple shear's (7.4) at the centre's ν, shear rate Γ
    and gas, the walls' net supply of fluctuation energy over the bulk production)."""
    from granulex.gas.simple_shear import fluctuation_velocity

    model, z, _, _ = solve_problem(pb, n)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClosureValidityWarning)
        out = model.summarise(z)
    j, x = n // 2, model.x
    shear = (out["u"][j + 1] - out["u"][j - 1]) / (x[j + 1] - x[j - 1])  # Γ in U/σ
    gas = pb.part("gas")
    simple = fluctuation_velocity(out["nu"][j], shear / (18.0 * gas.mu_g(pb.H)), density_ratio=gas.rho_g,
                                  e_eff=pb.e_eff, eps_m=gas.eps_m, radial_distribution=pb.radial_distribution,
                                  transport=pb.transport, viscous_dissipation=gas.viscous_dissipation)
    b = out["budget"]
    supply = sum(v for k, v in b.items() if k.startswith("wall_flux:"))
    production = sum(v for k, v in b.items() if not k.startswith("wall_flux:") and v > 0)
    return out["w"][j] / shear / simple, supply / production


def test_a_wide_channel_approaches_simple_shear_in_its_core():
    # Issue 6: with weakly dissipative walls the core of a wide channel obeys the local balance
    # of simple shear (7.1)/(7.4). Elastic bumpy walls (e_w = 1, the walls of Fig. 4.2) with the
    # gas of Fig. 4.3 at St' = 100 on the narrow channel, ν̄ = 0.1, widened at a fixed overall
    # shear rate and gas (St on the width and Re held: the wall speed grows with H).
    base = problem_from_scene(scene_from(example_dict("gas_fig4_3_st100"))).with_(nu_bar=0.1)
    assert all(w.restitution == 1.0 for w in base.walls) and base.e_eff == 1.0
    widths = (20.0, 40.0, 80.0, 160.0, 320.0)
    ratio, supply = np.array([_core_against_simple_shear(base.with_(H=H), int(2 * H)) for H in widths]).T
    # elastic walls supply energy (slip work); it is a fixed flux per wall while the bulk
    # production grows like H, so its share falls like σ/H ...
    assert np.all(supply > 0) and np.all(np.diff(supply) < 0)
    assert np.allclose(supply[:-1] / supply[1:], 2.0, rtol=0.15)
    # ... and the core is hotter than simple shear by less than that share (were all of it
    # dissipated in the core, with production ∝ T^½ and viscous dissipation growing at least
    # like T, T^½ would rise by that fraction at most): the deviation falls like σ/H too
    deviation = ratio - 1.0
    assert np.all(deviation > 0) and np.all(deviation < supply)
    assert np.all(deviation[:-1] / deviation[1:] > 1.6)
    # once H is many conduction lengths the wall layers leave the core: faster than σ/H, and
    # at 320σ less than half the walls' share reaches the centre
    assert deviation[-2] / deviation[-1] > 3.0  # first order would give 2
    assert deviation[-1] < 0.5 * supply[-1] and deviation[-1] < 0.02


def test_gas_sweep_figures_are_registered_and_draw_their_cases(tmp_path):
    """`granulex figure 4.3 | 4.7 | 4.10 | 4.11`: one mechanism over the bundled gas examples."""
    from granulex.apps.figures import FIGURES, GAS_FIGURES, gas_figure

    assert set(GAS_FIGURES) <= set(FIGURES)
    out = gas_figure(tmp_path / "f.png", "4.10", points=32)
    assert (tmp_path / "f.png").stat().st_size > 10_000
    for label, sol in out.items():  # "ν̄ = 0.k": each case carries its own mean loading
        assert sol.nu_bar == pytest.approx(float(label.split("= ")[1]), abs=1e-10)


def test_a_gas_scene_newton_cannot_start_is_continued_from_the_nearest_solvable_stokes_number():
    """St' = 3 in the Fig. 4.5 channel: Newton, pseudo-transient and the dry-parameter
    continuation fail from the default guess; the solver then starts at the nearest larger
    St'·1.5^k that Newton solves and lowers St' to the scene's (the rescue of the "stokes"
    strategy, granulex.gas.continuation)."""
    scene = scene_with_groups(granulex.load_scene("gas_fig4_5"), St_prime=3.0)
    sol = solve(scene)
    path = [p["St_prime"] for p in sol.continuation_path if "St_prime" in p]
    assert path[0] == pytest.approx(3.0 * 1.5, rel=1e-9)  # the first rung of the ladder Newton solves
    assert path[-1] == pytest.approx(3.0, rel=1e-9) and np.all(np.diff(path) < 0)
    assert sol.residual <= 1e-10 and sol.budget_closure < 1e-8 and np.all(sol.nu < 0.64)

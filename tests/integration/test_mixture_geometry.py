"""Binary mixtures with flat side walls and in the axisymmetric Couette cell (thesis §3.2.3, Fig. 3.12;
granulex.mixture with the side_walls and curvature effects)."""

import copy

import numpy as np
import pytest

import granulex
from granulex.io.convert import problem_from_scene
from tests.conftest import assert_scene_error, example_dict, scene_from

THEORIES = ("jenkins_mancini", "arnarson_jenkins")
IMPACT = ("restitution", "friction", "tangential_restitution")
CERAMIC = {"diameter": "2 mm", "density": "3.92 g/cm^3", "restitution": 0.98, "friction": 0.1,
           "tangential_restitution": 0.42}


def fig3_12(theory="jenkins_mancini", points=32, **flow):
    d = example_dict("binary_fig3_12")
    d["closures"]["mixture_theory"] = theory
    d["solver"]["points"] = points
    d["flow"].update(flow)
    return d


def channel_with_side_walls(theory):
    """The cell of Fig. 3.8 with the side walls (gap and per-species impact properties) of Fig. 3.12."""
    d = example_dict("binary_fig3_8")
    d12 = example_dict("binary_fig3_12")
    d["geometry"]["side_wall_gap"] = d12["geometry"]["side_wall_gap"]
    d["walls"]["front"] = d12["walls"]["front"]
    d["walls"]["rear"] = d12["walls"]["rear"]
    d["closures"]["mixture_theory"] = theory
    d["solver"]["points"] = 32
    return d


def make_identical(d):
    """Both species ceramic, every wall property per species {A = x, B = x} (the A value): one
    constituent written as a mixture. Returns (mixture dict, the same scene as a single species)."""
    d = copy.deepcopy(d)
    for i in "AB":
        d["species"][i].update(CERAMIC)
    d["species"]["AB"] = {k: CERAMIC[k] for k in IMPACT}
    for wall in d["walls"].values():
        for k in IMPACT:
            a = wall.get(k, 0.0 if k != "restitution" else 1.0)
            a = a["A"] if isinstance(a, dict) else a
            wall[k] = {"A": a, "B": a}
    single = copy.deepcopy({k: v for k, v in d.items() if k not in ("species", "closures", "solver")})
    single["particles"] = dict(CERAMIC)
    for wall in single["walls"].values():
        for k in IMPACT:
            wall[k] = wall[k]["A"]
    single["closures"] = {"radial_distribution": "carnahan_starling"}  # (3.40) for identical spheres
    single["solver"] = {"points": d["solver"]["points"]}
    return d, single


def log_ratio(sol, theory):
    """ln(n_A/n_B) at the nodes."""
    return np.log(sol.profiles["nu_A"] / theory.v["A"]) - np.log(sol.profiles["nu_B"] / theory.v["B"])


def rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


# ------------------------------------------------------------------ (a) single-species limit
@pytest.mark.parametrize("geometry", ("annulus", "channel"))
@pytest.mark.parametrize("theory", THEORIES)
def test_identical_species_with_side_walls_reproduce_the_single_species_model(theory, geometry):
    base = fig3_12(theory) if geometry == "annulus" else channel_with_side_walls(theory)
    d, single = make_identical(base)
    mix, ref = granulex.solve(scene_from(d)), granulex.solve(scene_from(single))
    assert {"side_walls"} <= set(mix.active_effects) and ("curvature" in mix.active_effects) == (geometry == "annulus")
    assert mix.active_effects[:4] == ref.active_effects[:4]
    assert rel(mix.u_over_U, ref.u_over_U) < 1e-8
    assert rel(mix.sqrtT_over_U, ref.sqrtT_over_U) < 1e-8
    assert rel(mix.nu, ref.nu) < 1e-8
    for i in "AB":
        assert np.max(np.abs(mix.profiles[f"phi_{i}"] - 1.0)) < 1e-10
    for key, value in ref.energy_budget.items():  # the same terms, side walls included
        assert mix.energy_budget[key] == pytest.approx(value, rel=1e-7, abs=1e-12 * max(map(abs, ref.energy_budget.values())))


# ------------------------------------------------------------------ (b) species constraints
@pytest.mark.parametrize("theory", THEORIES)
def test_each_species_mean_number_density_is_exact_in_the_couette_cell(theory):
    scene = scene_from(fig3_12(theory))
    sol = granulex.solve(scene)
    th = problem_from_scene(scene).part("mixture").theory
    X = scene.part("mixture").number_fraction_A
    n_bar = sol.nu_bar_target / (th.v["A"] * X + th.v["B"] * (1 - X))
    r = sol.r_over_sigma
    H, R_bar = r[-1] - r[0], 0.5 * (r[0] + r[-1])
    for i, target in (("A", X * n_bar), ("B", (1 - X) * n_bar)):
        n_i = sol.profiles[f"nu_{i}"] / th.v[i]
        assert np.trapezoid(r * n_i, r) / (R_bar * H) == pytest.approx(target, rel=1e-10, abs=0)  # (3.34)
    assert sol.nu_bar == pytest.approx(sol.nu_bar_target, rel=1e-10)


# ------------------------------------------------------------------ (c) energy budget
@pytest.mark.parametrize("theory", THEORIES)
def test_energy_budget_closes_with_the_side_wall_terms(theory):
    scene = scene_from(fig3_12(theory))
    sol = granulex.solve(scene)
    b = sol.energy_budget
    assert {"side_wall_flux", "side_wall_shear_production", "shear_production", "collisional_dissipation",
            "wall_flux:inner", "wall_flux:outer"} <= set(b)
    assert sol.budget_closure < 1e-8
    assert b["side_wall_shear_production"] > 0  # ⟨τ²⟩/η of (3.33): a sum of squares
    assert b["shear_production"] > 0 and b["collisional_dissipation"] < 0
    # the side-wall flux is the per-species sum (3.53)-(3.54) with each species' own side-wall
    # impact properties (exact theory), or the equivalent constituent's wall (simplified)
    pb = problem_from_scene(scene)
    th = problem_from_scene(scene).part("mixture").theory
    nuA, nuB, u, T = sol.profiles["nu_A"], sol.profiles["nu_B"], sol.u_over_U, sol.sqrtT_over_U**2
    r = sol.r_over_sigma

    def side_flux(per_species):
        if per_species:
            P_i = th.partial_pressures(nuA, nuB, T)
            q = sum(P * np.sqrt(T / th.m[i]) * wall.species[k].energy_flux(-u, np.sqrt(T / th.m[i]))
                    for wall in pb.side_walls for k, (i, P) in enumerate(zip("AB", P_i)))
        else:
            P = sol.pressure
            q = sum(P * np.sqrt(T) * wall.reference_wall.energy_flux(-u, np.sqrt(T)) for wall in pb.side_walls)
        return np.trapezoid(r * q / pb.W, r) / pb.R_bar  # per unit area of the mean cylinder, as the budget

    exact = theory == "jenkins_mancini"
    assert b["side_wall_flux"] == pytest.approx(side_flux(exact), rel=1e-9)
    if exact:  # the species' own walls matter: B's side walls are far more elastic than A's
        assert abs(side_flux(False) - b["side_wall_flux"]) > 1e-3 * abs(b["side_wall_flux"])


# ------------------------------------------------------------------ (d) radial momentum
def test_radial_pressure_gradient_is_the_centripetal_load():
    """dP/dr = ρu²/r (3.31) with ρ = Σ ρ_i ν_i: second-order convergence of the residual of the
    differentiated profiles (P increases outwards everywhere)."""
    errors = []
    for points in (32, 64):
        scene = scene_from(fig3_12(points=points))
        sol = granulex.solve(scene)
        rho = sum(sol.profiles[f"nu_{i}"] * scene.part("mixture").phases[i].density for i in "AB") / scene.reference_phase.density
        r, P, u = sol.r_over_sigma, sol.pressure, sol.u_over_U
        load = rho * u**2 / r
        assert np.all(np.diff(P) > 0)
        dP = (P[2:] - P[:-2]) / (r[2:] - r[:-2])
        errors.append(np.max(np.abs(dP - load[1:-1])) / np.max(load))
    assert errors[1] < 0.35 * errors[0]  # O(h²): a factor 4 per halving
    assert errors[1] < 1e-2


# ------------------------------------------------------------------ (e) centripetal segregation
@pytest.mark.parametrize("theory", THEORIES)
def test_centripetal_load_drives_the_heavier_species_outward(theory):
    """With r_A = r_B the load enters the segregation only through the mass difference: for the
    simplified theory d ln(n_A/n_B)/dr gains −2δm (g/w²) with g = −u²/r, i.e. 2δm u²/(r w²) < 0 since
    δm = (m_A − m_B)/m_AB < 0 (ceramic lighter than nitinol): the load drives B outward, as in a
    centrifuge (the dilute limit of the exact theory is the barometric
    d ln(n_A/n_B)/dr = (m_A − m_B) u²/(r T) < 0). Checked face by face on the converged state (the
    derived statement), then on the whole solution against one with the centripetal term (effect
    'curvature') removed: there the temperature field changes too, so this second check holds
    because the direct effect dominates the change, which the first check does not prove."""
    d = fig3_12(theory)
    scene = scene_from(d)
    th = problem_from_scene(scene).part("mixture").theory
    assert th.delta_m < 0 and th.delta_r == 0
    sol = granulex.solve(scene)
    avg = lambda a: 0.5 * (a[1:] + a[:-1])  # noqa: E731
    r, u, T = sol.r_over_sigma, sol.u_over_U, sol.sqrtT_over_U**2
    nuA, nuB, Tf, dr = avg(sol.profiles["nu_A"]), avg(sol.profiles["nu_B"]), avg(T), np.diff(r)
    g = -avg(u**2 / r)
    if theory == "jenkins_mancini":
        with_load = th.log_ratio_gradient(nuA, nuB, Tf, np.diff(T) / dr, g)
        without = th.log_ratio_gradient(nuA, nuB, Tf, np.diff(T) / dr, 0.0)
    else:
        lnw = 0.5 * np.diff(np.log(T)) / dr
        with_load = th.log_ratio_gradient(nuA + nuB, lnw, g / Tf)
        without = th.log_ratio_gradient(nuA + nuB, lnw, 0.0)
    assert np.all(with_load - without < 0)  # A (lighter) fraction decreases outward: B outward
    # the whole solution: without the centripetal term there is no radial pressure gradient, and B
    # sits less far out (ln(n_A/n_B) falls less, or rises more, from the inner to the outer wall)
    d["effects"] = {"exclude": ["curvature"]}
    flat = granulex.solve(scene_from(d))
    assert "curvature" not in flat.active_effects and "curvature" in sol.active_effects
    # uniform to Newton's tolerance: each interval's row Δ ln P = 0 holds to its residual (≤ 1e-10)
    assert np.ptp(np.log(flat.pressure)) <= flat.n * flat.residual
    assert np.ptp(np.log(sol.pressure)) > 1e-3  # with the load, dP/dr = ρu²/r
    drop = lambda s: log_ratio(s, th)[-1] - log_ratio(s, th)[0]  # noqa: E731
    assert drop(sol) < drop(flat)


# ------------------------------------------------------------------ (f) Fig. 3.12, both theories
def test_fig3_12_both_theories_agree_qualitatively():
    """The thesis finds the simplified theory as good as the exact one for u and T (Figs. 3.8-3.11:
    "agree almost perfectly" in Fig. 3.11) and for "the extent to which the two species segregate"
    (§3.2.3). The simplified theory is first order in δm = −0.26 (δr = 0), so u/U, √T/U and the number
    fractions may differ by O(δm²) ≈ 0.07 of their scales: we allow 0.1 (u in U, √T in its maximum,
    φ_i in the largest |φ_i − 1| of the exact solution), and require the same segregation pattern
    (the sign of φ_i − 1 at each wall, and where φ_A crosses 1 to within 0.1 H)."""
    ex, si = (granulex.solve(scene_from(fig3_12(t, points=64))) for t in THEORIES)
    for sol in (ex, si):
        assert sol.residual <= 1e-10 and sol.budget_closure < 1e-8
        assert np.all((sol.nu > 0) & (sol.nu < 0.64))
    assert np.max(np.abs(ex.u_over_U - si.u_over_U)) < 0.1
    assert np.max(np.abs(ex.sqrtT_over_U - si.sqrtT_over_U)) < 0.1 * np.max(ex.sqrtT_over_U)
    for i in "AB":
        assert np.max(np.abs(ex.profiles[f"phi_{i}"] - si.profiles[f"phi_{i}"])) < 0.1 * np.max(
            np.abs(ex.profiles[f"phi_{i}"] - 1.0))
        for wall in (0, -1):
            assert np.sign(ex.profiles[f"phi_{i}"][wall] - 1.0) == np.sign(si.profiles[f"phi_{i}"][wall] - 1.0)
    rising = [(s.profiles["phi_A"] - 1.0) * np.sign(s.profiles["phi_A"][-1] - 1.0) for s in (ex, si)]
    assert all(np.all(np.diff(f) > 0) for f in rising)  # one crossing each, for np.interp
    crossing = [np.interp(0.0, f, s.y_over_H) for f, s in zip(rising, (ex, si))]
    assert 0.0 < crossing[0] < 1.0 and abs(crossing[0] - crossing[1]) < 0.1


def test_fig3_12_runs_from_the_cli_with_both_theories(tmp_path):
    from granulex.apps.cli import main

    assert main(["run", "binary_fig3_12", "--out", str(tmp_path / "exact")]) == 0
    assert example_dict("binary_fig3_12")["closures"]["mixture_theory"] == "jenkins_mancini"
    toml = (granulex.io.examples.example_text("binary_fig3_12")
            .replace('mixture_theory = "jenkins_mancini"', 'mixture_theory = "arnarson_jenkins"'))
    path = tmp_path / "simplified.toml"
    path.write_text(toml)
    assert main(["run", str(path), "--out", str(tmp_path / "simplified")]) == 0
    assert (tmp_path / "simplified" / "profiles.csv").is_file()


# ------------------------------------------------------------------ inputs
@pytest.mark.parametrize("change, field", [
    (lambda d: d["flow"].update(gravity="9.81 m/s^2"), "flow.gravity"),
    (lambda d: d["flow"].update(gravity_number=0.01), "flow.gravity_number"),
    (lambda d: d.update(gas={"preset": "air", "pressure": "1 atm", "temperature": "293 K"}), "gas"),
    (lambda d: d["walls"]["front"].update(friction={"A": 0.1}), "walls.front.friction"),
    (lambda d: d["walls"]["rear"].update(restitution={"A": 0.9, "B": 1.2}), "walls.rear.restitution.B"),
    (lambda d: d["walls"]["front"].update(velocity="1 m/s"), "walls.front.velocity"),
])
def test_bad_couette_mixture_inputs_raise_scene_errors(change, field):
    d = example_dict("binary_fig3_12")
    change(d)
    assert_scene_error(d, field)


def test_per_species_side_walls():
    scene = scene_from(example_dict("binary_fig3_12"))
    front, rear = scene.side_walls
    assert [w.restitution for w in front.species] == [0.96, 0.995]
    assert [w.friction for w in rear.species] == [0.175, 0.15]
    assert front.reference_wall.restitution == pytest.approx(0.5 * (0.96 + 0.995))  # n̄_A/n̄ = 0.5
    inner = scene.walls["inner"]
    assert [w.friction_part.tangential_restitution for w in inner.species] == [0.2, 0.68]  # bumpy, frictional


def test_every_mixture_figure_draws_both_theories_from_its_example(tmp_path):
    """`granulex figure 3.8` … `3.12`: one mechanism, the figure's bundled example, both theories."""
    from granulex.apps.figures import FIGURES, MIXTURE_FIGURES, figure, mixture_figure

    assert set(MIXTURE_FIGURES) <= set(FIGURES)
    for number in MIXTURE_FIGURES:
        out = figure(number, tmp_path / f"{number}.png")
        assert out.stat().st_size > 10_000  # a drawn PNG, not an empty canvas
    spread = {}
    for number in ("3.8", "3.10"):
        sols = mixture_figure(tmp_path / "x.png", number, points=32)
        assert set(sols) == {"jenkins_mancini", "arnarson_jenkins"}
        spread[number] = max(np.max(np.abs(sol.profiles["phi_A"] - 1.0)) for sol in sols.values())
    # Fig. 3.10's printed (rounded) radii and density ratio sit near, not on, the no-segregation
    # ratio (3.66): an order of magnitude less segregation than the density-ratio mixture of Fig. 3.8
    assert spread["3.10"] < 0.1 * spread["3.8"]

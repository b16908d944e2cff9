"""Planes of imposed state (thesis §3.2.3, Fig. 3.11; granulex.planes, wall type "imposed_state").

u and T are imposed at two planes instead of wall conditions. The interior rows of the
discrete balances are those of a full cell, so a problem between two planes carrying the
u and √T of a full-cell solution at two of its nodes (and the mean loading between them)
must reproduce the full-cell profiles on those nodes.
"""

import copy

import numpy as np
import pytest

import granulex
from granulex.core.errors import SceneError
from granulex.io.convert import problem_from_scene
from tests.conftest import assert_scene_error, example_dict, scene_from

NEWTON = 1e-8  # same discrete equations on the same nodes: agreement to the solver tolerance
J, K = 8, 48  # plane nodes in a full cell of 64 intervals (both grids of the sub-problem coincide with it)


def _ms(v):
    return f"{float(v)!r} m/s"


def _mm(v):
    return f"{float(v) * 1e3!r} mm"


def planes_dict(d, full, j, k, sigma, U):
    """The region between nodes j and k of the full-cell solution ``full`` of scene dict ``d``,
    bounded by imposed planes carrying its u and √T (scene scales: σ [m], U [m/s])."""
    x = full.y_over_H * full.H_over_sigma
    sub = copy.deepcopy(d)
    sub["geometry"] = {"type": "channel", "plane_separation": _mm((x[k] - x[j]) * sigma),
                       **({"side_wall_gap": d["geometry"]["side_wall_gap"]} if "side_wall_gap" in d["geometry"] else {})}
    sub["walls"].update({name: {"type": "imposed_state", "velocity": _ms(full.u_over_U[i] * U),
                           "fluctuation_velocity": _ms(full.sqrtT_over_U[i] * U)}
                    for name, i in (("bottom", j), ("top", k))})
    sub["flow"] = {"mean_volume_fraction": float(np.trapezoid(full.nu[j:k + 1], x[j:k + 1]) / (x[k] - x[j])),
                   "reference_velocity": _ms(U)}
    sub.setdefault("solver", {})["points"] = k - j
    return sub


def assert_reproduces(sub, full, sl):
    for f in ("u_over_U", "sqrtT_over_U", "nu"):
        diff = np.max(np.abs(getattr(sub, f) - getattr(full, f)[sl]))
        assert diff < NEWTON
        assert diff <= full.error_estimate[{"u_over_U": "u", "sqrtT_over_U": "w", "nu": "nu"}[f]]


def assert_planes_met(sol, u, w):
    """The Dirichlet values are met exactly, and the summary reports the plane fluxes."""
    assert abs(sol.u_over_U[0] - u[0]) < 1e-12 and abs(sol.u_over_U[-1] - u[1]) < 1e-12
    assert abs(sol.sqrtT_over_U[0] - w[0]) < 1e-12 and abs(sol.sqrtT_over_U[-1] - w[1]) < 1e-12
    assert [wall["type"] for wall in sol.walls] == ["imposed_state", "imposed_state"]
    assert {"wall_flux:bottom", "wall_flux:top"} <= set(sol.energy_budget)
    assert sol.budget_closure < 1e-10
    for wall in sol.walls:
        assert wall["slip_over_U"] == 0.0


# ------------------------------------------------------------------ single species
def _full(name):
    d = example_dict(name)
    d["solver"] = {"points": 64}
    scene = scene_from(d)
    return d, scene, granulex.solve(scene)


@pytest.fixture(scope="module")
def couette():
    return _full("symmetric_couette")


@pytest.fixture(scope="module")
def side_walls():
    return _full("rectilinear_fig3_2")  # flat frictional side walls: volumetric terms at the plane nodes too


@pytest.mark.parametrize("cell", ["couette", "side_walls"])
def test_single_species_planes_reproduce_the_full_cell(cell, request):
    d, scene, full = request.getfixturevalue(cell)
    U = problem_from_scene(scene).scales["U_m_per_s"]
    sub_d = planes_dict(d, full, J, K, scene.reference_phase.diameter, U)
    sub = granulex.solve(scene_from(sub_d))
    assert sub.H_over_sigma == pytest.approx((full.y_over_H[K] - full.y_over_H[J]) * full.H_over_sigma, rel=1e-14)
    assert_reproduces(sub, full, slice(J, K + 1))
    assert_planes_met(sub, full.u_over_U[[J, K]], full.sqrtT_over_U[[J, K]])
    if cell == "couette":  # the stress through a plane is the wall's (uniform without body force or side walls)
        for plane, wall in zip(sub.walls, full.walls):
            assert plane["stress_ratio"] == pytest.approx(wall["stress_ratio"], rel=1e-8)
    # budget: what the planes let in or out balances production and dissipation of the interior
    b = sub.energy_budget
    interior = sum(v for k, v in b.items() if not k.startswith("wall_flux:"))
    assert b["wall_flux:bottom"] + b["wall_flux:top"] == pytest.approx(-interior, rel=1e-10)


def test_one_plane_and_one_wall(couette):
    """A plane at node J and the full cell's top wall: the flow-width rule counts the plane as
    a bump of diameter −σ (it sits at the sphere centres), so H = H_full − x_J."""
    d, scene, full = couette
    sigma = scene.reference_phase.diameter
    x = full.y_over_H * full.H_over_sigma
    sub_d = copy.deepcopy(d)
    d0 = float(granulex.ureg.Quantity(d["walls"]["bottom"]["bump_diameter"]).to("m").magnitude)
    Y = float(granulex.ureg.Quantity(d["geometry"]["bump_centre_separation"]).to("m").magnitude)
    sub_d["geometry"]["bump_centre_separation"] = _mm(Y - 0.5 * (d0 + sigma) - x[J] * sigma)
    U = problem_from_scene(scene).scales["U_m_per_s"]
    sub_d["walls"]["bottom"] = {"type": "imposed_state", "velocity": _ms(full.u_over_U[J] * U),
                                "granular_temperature": f"{float(full.sqrtT_over_U[J] * U) ** 2!r} m^2/s^2"}
    sub_d["flow"] = {"mean_volume_fraction": float(np.trapezoid(full.nu[J:], x[J:]) / (x[-1] - x[J])),
                     "reference_velocity": _ms(U)}
    sub_d["solver"]["points"] = 64 - J
    sub = granulex.solve(scene_from(sub_d))
    assert sub.H_over_sigma == pytest.approx(x[-1] - x[J], rel=1e-12)
    assert_reproduces(sub, full, slice(J, None))
    assert sub.walls[1]["slip_over_U"] == pytest.approx(full.walls[1]["slip_over_U"], abs=NEWTON)


def test_elastic_grains_between_planes_need_no_other_sink():
    """No inelastic effect and no wall: the planes carry the shear production out (the
    solver's energy-sink check accepts them)."""
    d = symmetric_planes_dict()
    d["particles"].update(restitution=1.0, friction=0.0)
    sol = granulex.solve(scene_from(d))
    assert "inelastic_dissipation" not in sol.active_effects
    b = sol.energy_budget
    assert b["wall_flux:bottom"] + b["wall_flux:top"] == pytest.approx(-b["shear_production"], rel=1e-10)
    assert b["wall_flux:bottom"] < 0 and b["wall_flux:top"] < 0


# ------------------------------------------------------------------ binary mixture
@pytest.fixture(scope="module")
def fig3_9():
    d = example_dict("binary_fig3_9")  # exact theory: no closure depends on the mean composition
    scene = scene_from(d)
    return d, scene, granulex.solve(scene)


def mixture_planes_dict(d, scene, full, j, k):
    th = problem_from_scene(scene).part("mixture").theory
    U = problem_from_scene(scene).scales["U_m_per_s"]
    sub = planes_dict(d, full, j, k, scene.reference_phase.diameter, U)
    x = full.y_over_H[j:k + 1]
    n = {i: np.trapezoid(full.profiles[f"nu_{i}"][j:k + 1] / th.v[i], x) for i in "AB"}
    sub["species"]["A"]["number_fraction"] = float(n["A"] / (n["A"] + n["B"]))
    return sub


def test_mixture_planes_reproduce_the_full_cell(fig3_9):
    d, scene, full = fig3_9
    sub = granulex.solve(scene_from(mixture_planes_dict(d, scene, full, J, K)))
    sl = slice(J, K + 1)
    assert_reproduces(sub, full, sl)
    for i in "AB":
        assert np.max(np.abs(sub.profiles[f"nu_{i}"] - full.profiles[f"nu_{i}"][sl])) < NEWTON
    assert_planes_met(sub, full.u_over_U[[J, K]], full.sqrtT_over_U[[J, K]])
    b = sub.energy_budget
    assert b["wall_flux:bottom"] + b["wall_flux:top"] == pytest.approx(
        -(b["shear_production"] + b["collisional_dissipation"]), rel=1e-10)


def test_simplified_theory_between_planes_meets_the_planes(fig3_9):
    """The simplified theory's coefficients use the region's mean composition x̄ and ē
    (3.57)-(3.59), so it reproduces a full cell only to O(δ(x̄_region − x̄_cell)); the
    Dirichlet rows and the budget hold exactly."""
    d, scene, full = fig3_9
    sub_d = mixture_planes_dict(d, scene, full, J, K)
    sub_d["closures"]["mixture_theory"] = "arnarson_jenkins"
    sub = granulex.solve(scene_from(sub_d))
    assert_planes_met(sub, full.u_over_U[[J, K]], full.sqrtT_over_U[[J, K]])


# ------------------------------------------------------------------ symmetry
def symmetric_planes_dict(mixture=False):
    d = example_dict("binary_fig3_9") if mixture else example_dict("symmetric_couette")
    d["geometry"] = {"type": "channel", "plane_separation": "16 mm"}
    d["walls"] = {name: {"type": "imposed_state", "velocity": v, "fluctuation_velocity": "0.12 m/s"}
                  for name, v in (("bottom", "-0.3 m/s"), ("top", "0.3 m/s"))}
    d.setdefault("solver", {})["points"] = 32
    return d


@pytest.mark.parametrize("theory", [None, "jenkins_mancini", "arnarson_jenkins"])
def test_symmetric_planes_give_symmetric_profiles(theory):
    d = symmetric_planes_dict(mixture=theory is not None)
    if theory:
        d["closures"]["mixture_theory"] = theory
    sol = granulex.solve(scene_from(d))
    assert np.max(np.abs(sol.u_over_U + sol.u_over_U[::-1])) < 1e-10
    profiles = [sol.sqrtT_over_U, sol.nu] + ([sol.profiles["nu_A"], sol.profiles["phi_A"]] if theory else [])
    for f in profiles:
        assert np.max(np.abs(f - f[::-1])) < 1e-10
    bottom, top = sol.walls
    assert bottom["stress_ratio"] == pytest.approx(-top["stress_ratio"], rel=1e-9)
    assert sol.energy_budget["wall_flux:bottom"] == pytest.approx(sol.energy_budget["wall_flux:top"], rel=1e-9)
    assert sol.budget_closure < 1e-10


# ------------------------------------------------------------------ bad inputs
def _plane(d, name="bottom", **changes):
    d["walls"][name].update(changes)


@pytest.mark.parametrize("change, field", [
    (lambda d: _plane(d, fluctuation_velocity="-0.1 m/s"), "walls.bottom.fluctuation_velocity"),
    (lambda d: _plane(d, fluctuation_velocity="0 m/s"), "walls.bottom.fluctuation_velocity"),
    (lambda d: _plane(d, fluctuation_velocity="0.1 m"), "walls.bottom.fluctuation_velocity"),
    (lambda d: d["walls"]["top"].pop("fluctuation_velocity"), "walls.top.fluctuation_velocity"),
    (lambda d: _plane(d, granular_temperature="0.01 m^2/s^2"), "walls.bottom.fluctuation_velocity"),
    (lambda d: (d["walls"]["bottom"].pop("fluctuation_velocity"),
                _plane(d, granular_temperature="-0.01 m^2/s^2")), "walls.bottom.granular_temperature"),
    (lambda d: d["walls"]["bottom"].pop("velocity"), "walls.bottom.velocity"),
    (lambda d: _plane(d, bump_diameter="2 mm"), "walls.bottom.bump_diameter"),
    (lambda d: d["geometry"].update(bump_centre_separation="16 mm"), "geometry.plane_separation"),
])
@pytest.mark.parametrize("mixture", [False, True])
def test_bad_plane_inputs_raise_scene_errors(change, field, mixture):
    d = symmetric_planes_dict(mixture)
    change(d)
    assert_scene_error(d, field, exact=True)


@pytest.mark.parametrize("change, field", [
    # a plane_separation needs two planes (a bumpy wall's flow boundary is (d + σ)/2 from its bumps)
    (lambda d: d["walls"].update(top=example_dict("symmetric_couette")["walls"]["top"]), "geometry.plane_separation"),
    (lambda d: d.update(gas={"preset": "air", "pressure": "1 atm", "temperature": "293.15 K"}), "walls.bottom.type"),
])
def test_planes_in_unsupported_scenes_raise_scene_errors(change, field):
    d = symmetric_planes_dict()
    change(d)
    assert_scene_error(d, field, build=lambda d: granulex.solve(scene_from(d)), exact=True)


def test_planes_in_an_annulus_or_the_cross_section_model_raise_scene_errors():
    d = example_dict("couette_fig3_5")
    d["walls"]["inner"] = {"type": "imposed_state", "velocity": "0.2 m/s", "fluctuation_velocity": "0.05 m/s"}
    with pytest.raises(SceneError) as err:
        problem_from_scene(scene_from(d))
    assert err.value.field == "walls.inner.type"
    d = example_dict("cross_section_fig3_2")
    d["walls"]["bottom"] = {"type": "imposed_state", "velocity": "0 m/s", "fluctuation_velocity": "0.05 m/s"}
    with pytest.raises(SceneError) as err:
        granulex.solve(scene_from(d))
    assert err.value.field == "solver.model"
    d = symmetric_planes_dict()
    d["geometry"]["side_wall_gap"] = "20 mm"
    d["walls"]["front"] = d["walls"]["rear"] = {"type": "imposed_state", "fluctuation_velocity": "0.1 m/s"}
    with pytest.raises(SceneError) as err:
        scene_from(d)
    assert err.value.field.startswith("walls.front")


# ------------------------------------------------------------------ the examples of Fig. 3.11
def _interior(sol, lo=0.1, hi=0.55):
    """x (in r_AB) of y/Y = lo, hi in the full cell: y from the bottom bump centres, the flow
    boundary (d₀ + r_AB)/2 above them (the reading stated in binary_fig3_11_cell.toml)."""
    d = example_dict("binary_fig3_11_cell")
    q = lambda v: float(granulex.ureg.Quantity(v).to("m").magnitude)  # noqa: E731
    r_AB = 0.5 * (q(d["species"]["A"]["diameter"]) + q(d["species"]["B"]["diameter"]))
    Y, d0 = q(d["geometry"]["bump_centre_separation"]), q(d["walls"]["bottom"]["bump_diameter"])
    return [(f * Y - 0.5 * (d0 + r_AB)) / r_AB for f in (lo, hi)]


def test_fig3_11_planes_carry_the_full_cell_solution():
    """binary_fig3_11's plane values are the cell's u and √T at y/Y = 0.1 and 0.55 (to the
    cell's estimated discretisation error), and the cell's interior has the thesis's
    composition ν̄_A/ν̄ = 0.11/0.28."""
    cell = granulex.solve(granulex.load_scene("binary_fig3_11_cell"))
    x = cell.y_over_H * cell.H_over_sigma
    a, b = _interior(cell)
    planes = example_dict("binary_fig3_11")
    assert float(granulex.ureg.Quantity(planes["geometry"]["plane_separation"]).to("m").magnitude) == pytest.approx(
        (b - a) * 1.8e-3, rel=1e-12)
    for name, at in (("bottom", a), ("top", b)):
        wall = planes["walls"][name]
        for key, profile in (("velocity", cell.u_over_U), ("fluctuation_velocity", cell.sqrtT_over_U)):
            printed = float(granulex.ureg.Quantity(wall[key]).to("m/s").magnitude)
            assert printed == pytest.approx(float(np.interp(at, x, profile)), abs=cell.error)
    xs = np.concatenate([[a], x[(x > a) & (x < b)], [b]])
    mean = {k: np.trapezoid(np.interp(xs, x, p), xs) / (b - a) for k, p in (("nu", cell.nu),
                                                                             ("nu_A", cell.profiles["nu_A"]))}
    assert mean["nu_A"] / mean["nu"] == pytest.approx(0.11 / 0.28, rel=1e-3)


@pytest.mark.parametrize("theory", ["jenkins_mancini", "arnarson_jenkins"])
def test_fig3_11_interior_solves_with_both_theories(theory):
    d = example_dict("binary_fig3_11")
    d["closures"]["mixture_theory"] = theory
    scene = scene_from(d)
    sol = granulex.solve(scene)
    th = problem_from_scene(scene).part("mixture").theory
    y = sol.y_over_H
    assert np.trapezoid(sol.nu, y) == pytest.approx(0.28, rel=1e-10)
    assert np.trapezoid(sol.profiles["nu_A"], y) == pytest.approx(0.11, rel=1e-5)  # n_A/n printed to 6 digits
    assert sol.budget_closure < 1e-10
    w = [float(granulex.ureg.Quantity(d["walls"][n]["fluctuation_velocity"]).to("m/s").magnitude)
         for n in ("bottom", "top")]
    assert sol.sqrtT_over_U[[0, -1]] == pytest.approx(w, abs=1e-12)  # U = 1 m/s
    assert th.v["A"] / th.v["B"] == pytest.approx(1.25**3)

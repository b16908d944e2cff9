"""The 2-D (y, z) cross-section model, Eqs. (3.18)-(3.23)."""

import numpy as np
import pytest

import granulex
from granulex.models.cross_section import CrossSectionModel
from granulex.core.errors import SceneError
from granulex.io.convert import problem_from_scene
from granulex.solvers.driver import first_guess, solve_problem
from granulex.solvers.newton import newton
from tests.conftest import example_dict, scene_from


@pytest.fixture(scope="module")
def fig32_problem():
    return problem_from_scene(granulex.load_scene("rectilinear_fig3_2"))


def test_jacobian_is_exact(fig32_problem):
    m = CrossSectionModel(fig32_problem, 8, 12)
    z0 = first_guess(m)
    d = np.random.default_rng(1).standard_normal(z0.size) * 1e-6
    fd = (m.residual(z0 + d) - m.residual(z0 - d)) / 2  # central difference, error O(|d|³)
    assert np.max(np.abs(m.jacobian(z0) @ d - fd)) < 1e-12


def test_side_wall_average_reproduces_the_depth_averaged_solution(fig32_problem):
    # Fig. 3.3: the depth-averaged equations (3.25)-(3.26) give nearly the same profiles as
    # the 2-D solution averaged from side wall to side wall. Measured: |Δu/U| ≤ 0.0023,
    # |Δ√T/U| ≤ 0.0006, |Δν| ≤ 0.0004 (grid-converged to 1e-4)
    m1, z1, _, _ = solve_problem(fig32_problem, 64)
    s1 = m1.state(z1)
    m = CrossSectionModel(fig32_problem, 32, 64)
    z, _ = newton(m, m.initial_guess((m1, z1)), 1e-10, 60)
    s = m.state(z)
    for f2, f1, bound in ((s.u, s1.u, 0.004), (s.w, s1.w, 0.001), (s.nu, s1.nu, 0.001)):
        avg = m.depth_average(np.real(f2))
        assert np.max(np.abs(avg - np.interp(m.y, m1.x, np.real(f1)))) < bound
    # but the 2-D solution does vary across the depth (the side walls matter)
    assert np.ptp(np.real(s.u[-1])) > 0.1


def test_cross_section_scene_contract_and_symmetry():
    d = example_dict("cross_section_fig3_2")
    d["walls"]["front"] = dict(d["walls"]["rear"])  # identical side walls: u, T, ν even in z
    d["solver"]["points"] = 16
    sol = granulex.solve(scene_from(d))
    f = sol.fields_2d
    for key in ("u_over_U_2d", "sqrtT_over_U_2d", "nu_2d"):
        assert np.max(np.abs(f[key] - f[key][:, ::-1])) < 1e-10
    assert sol.residual <= 1e-10
    assert sol.nu_bar == pytest.approx(0.311, abs=1e-10)
    assert sol.budget_closure < 1e-8
    assert sol.energy_budget["side_wall_flux"] < 0 < sol.energy_budget["shear_production"]
    assert sol.provenance["model"] == "cross_section"


def test_cross_section_converges_at_second_order(fig32_problem):
    fields = []
    for ny, nz in ((8, 16), (16, 32), (32, 64)):
        m = CrossSectionModel(fig32_problem, ny, nz)
        z, _ = newton(m, first_guess(m), 1e-10, 60)
        fields.append(m.fields(z)["u"])
    d1 = np.max(np.abs(fields[1][::2, ::2] - fields[0]))
    d2 = np.max(np.abs(fields[2][::2, ::2] - fields[1]))
    assert 1.7 < np.log2(d1 / d2) < 2.3


def test_krylov_path_gives_the_direct_answer(fig32_problem):
    m = CrossSectionModel(fig32_problem, 16, 24)
    z0 = first_guess(m)
    z_direct, _ = newton(m, z0, 1e-10, 60)
    m.krylov_threshold = 0
    z_krylov, _ = newton(m, z0, 1e-10, 60)
    assert np.max(np.abs(z_krylov - z_direct)) < 1e-9


@pytest.mark.parametrize("example,message", [("symmetric_couette", "side walls"), ("couette_fig3_5", "rectilinear")])
def test_cross_section_needs_a_channel_with_side_walls(example, message):
    with pytest.raises(SceneError, match=message):
        granulex.solve(granulex.load_scene(example), model="cross_section")

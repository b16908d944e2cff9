"""Extrapolated solutions on grids with a node on each kink (granulex.solvers.driver.fit_kinks,
for families whose coarsest grid has FIT_FROM intervals or more): the order of the
extrapolation restored across the Torquato g₀ kink and the side walls' switches, an error
estimate that still bounds the true error, nodes that sit on the kinks, default solutions,
coarser families and the other models left on their uniform grids."""

import numpy as np
import pytest

import granulex
from granulex.io.convert import problem_from_scene
from granulex.models.fv_ops import cubic_interpolation
from granulex.solvers.driver import FIT_FROM, KINK_TOLERANCE, model_class

SCENES = ("couette_fig3_5", "rectilinear_fig3_2")  # g₀ and four side-wall switches; two saturations 0.002 H apart
NS = (256, 512, 1024, 2048)


def _profiles(sol):
    return {"u": sol.u_over_U, "w": sol.sqrtT_over_U, "nu": sol.nu}


def _on_kinks(sol):
    return [int(np.argmin(np.abs(sol.y_over_H - k))) for k in sol.provenance["nodes_at_kinks_x_over_H"]]


@pytest.fixture(scope="module")
def references():
    """Extrapolated on n = 8192 with Newton to near round-off (estimated error ~1e-12)."""
    out = {}
    for name in SCENES:
        pb = problem_from_scene(granulex.load_scene(name))
        sol = granulex.solve(pb, n=8192, extrapolate=True, tol=5e-12)
        assert sol.error < 1e-11
        out[name] = (pb, sol)
    return out


def true_error(sol, ref) -> float:
    nodes, on_kinks = ref.y_over_H, _on_kinks(ref)
    return max(float(np.max(np.abs(v - cubic_interpolation(sol.y_over_H, nodes, _profiles(ref)[k], on_kinks))))
               for k, v in _profiles(sol).items())


@pytest.mark.parametrize("name", SCENES)
def test_the_extrapolated_order_is_restored_across_the_kinks(references, name):
    """Measured 3.0 (annulus) and 3.4 (channel) over n = 256-2048; the same extrapolation with
    the kinks between the nodes of uniform grids: 2.2 and 1.1, its errors 3-160× larger."""
    pb, ref = references[name]
    errors = []
    for n in NS:
        sol = granulex.solve(pb, n=n, extrapolate=True)
        assert sol.provenance["nodes_at_kinks_x_over_H"], n
        errors.append(true_error(sol, ref))
    order = -np.polyfit(np.log(NS), np.log(errors), 1)[0]
    assert order >= 2.7, (order, errors)
    assert errors[0] < 1e-7 and errors[1] < 1e-8, errors  # measured 5.9e-9, 2.8e-8 on n = 256; 1.3e-9, 3.3e-9 on 512


@pytest.mark.parametrize("name", SCENES)
def test_the_error_estimate_bounds_the_true_error(references, name):
    pb, ref = references[name]
    for n in (256, 384, 512, 768, 1024):
        sol = granulex.solve(pb, n=n, extrapolate=True)
        true = true_error(sol, ref)
        assert "node on each kink" in sol.error_estimate_method
        assert true <= sol.error <= 10 * true, (n, true, sol.error, sol.error_estimate_method)


def test_a_family_coarser_than_fit_from_stays_uniform():
    """Below FIT_FROM intervals on its coarsest grid the family is uniform, its estimate the
    undivided difference where it crosses a kink."""
    sol = granulex.solve("couette_fig3_5", n=4 * FIT_FROM - 4, extrapolate=True)
    assert sol.provenance["kinks"] and sol.provenance["nodes_at_kinks_x_over_H"] == []
    assert np.ptp(np.diff(sol.y_over_H)) < 1e-14 and "undivided" in sol.error_estimate_method


def test_the_nodes_sit_on_the_kinks_of_the_solution(references):
    """Each kink the annulus crosses has a node within KINK_TOLERANCE·H/n² of where the
    reference crosses it (so at the g₀ node ν is 0.49 to within |dν/dx| × that distance)."""
    pb, ref = references["couette_fig3_5"]
    n = 256
    sol = granulex.solve(pb, n=n, extrapolate=True)
    nodes = np.array(sol.provenance["nodes_at_kinks_x_over_H"])
    crossings = np.array(ref.provenance["nodes_at_kinks_x_over_H"])
    assert len(nodes) == len(crossings) == len(ref.provenance["kinks"]) == 5
    assert np.max(np.abs(nodes - crossings)) <= KINK_TOLERANCE / n**2
    g0 = _on_kinks(sol)[int(np.argmin(np.abs(nodes - 0.836)))]
    assert sol.nu[g0] == pytest.approx(0.49, abs=1e-5)  # |dν/d(x/H)| ≈ 0.6 there
    assert "node on each kink" in sol.error_estimate_method and "/ 3" in sol.error_estimate_method
    # the grid is uniform within each segment, and the plain solution's grid uniform throughout
    segments = np.split(np.diff(sol.y_over_H), _on_kinks(sol))
    assert all(np.ptp(s) < 1e-14 for s in segments)
    plain = granulex.solve(pb, n=n)
    assert np.ptp(np.diff(plain.y_over_H)) < 1e-14 and plain.provenance["nodes_at_kinks_x_over_H"] == []


def test_a_grid_fitted_to_its_own_uniform_nodes_is_the_uniform_grid():
    """Breaks at nodes of the uniform grid, with proportional segments: the same nodes, control
    volumes and residual as the uniform model (to round-off), in both kernels."""
    pb = problem_from_scene(granulex.load_scene("couette_fig3_5"))
    uniform_cls = model_class("fully_developed_1d")
    fitted_cls = uniform_cls.fitted_to((pb.H * 3 / 8, pb.H * 3 / 4), (3, 3, 2))
    uniform, fitted = uniform_cls(pb, 32), fitted_cls(pb, 32)
    assert fitted.fitted_nodes == (12, 24) and uniform.fitted_nodes == ()
    assert np.allclose(fitted.x, uniform.x, rtol=0, atol=1e-14 * pb.H)
    assert np.allclose(fitted.volume, uniform.volume, rtol=1e-13, atol=0)
    z = uniform.initial_guess()
    assert np.allclose(fitted.residual(z), uniform.residual(z), rtol=1e-11, atol=1e-13)
    for model in (uniform, fitted):
        model.kernel = None  # the Python residual
    assert np.allclose(fitted.residual(z), uniform.residual(z), rtol=1e-11, atol=1e-13)


def test_models_without_non_uniform_grids_are_left_uniform():
    """The 2-D cross section, the binary mixture and a model whose effects add fields (the
    gas) have no fitted grids: their extrapolated solutions are those of uniform grids."""
    mixture = granulex.solve("binary_fig3_8", n=32, extrapolate=True)
    assert mixture.provenance["nodes_at_kinks_x_over_H"] == []
    assert np.ptp(np.diff(mixture.y_over_H)) < 1e-14
    for scene, grid in (("cross_section_fig3_2", (8, 20)), ("gas_fig4_5", (32,)), ("binary_fig3_8", (32,))):
        loaded = granulex.load_scene(scene)
        model = model_class(loaded.solver.model)(problem_from_scene(loaded), *grid)
        assert model.fitted_model([0.5 * model.problem.H], 8) is None, scene

"""Richardson-extrapolated solutions (solver.extrapolate): their order of convergence, the
honesty of their error estimate with and without kinks, the rtol knob, and bad input."""

import numpy as np
import pytest

import granulex
from granulex.core.errors import OptionError
from granulex.io.convert import problem_from_scene
from granulex.models.fv_ops import cubic_interpolation
from granulex.solvers.driver import FIT_FROM, model_class, solve_problem, solve_refined
from tests.conftest import assert_scene_error, example_dict, scene_from


def _profiles(sol):
    return {"u": sol.u_over_U, "w": sol.sqrtT_over_U, "nu": sol.nu}


def nodes_on_kinks(sol) -> list[int]:
    return [int(np.argmin(np.abs(sol.y_over_H - k))) for k in sol.provenance["nodes_at_kinks_x_over_H"]]


@pytest.fixture(scope="module")
def references():
    """The extrapolation of n = 1024 with n = 512 (error ~1e-10; the channel's on a grid with a
    node on each of its kinks), and its nodes on kinks."""
    out = {}
    for name in ("symmetric_couette", "rectilinear_fig3_2"):
        pb = problem_from_scene(granulex.load_scene(name))
        sol = granulex.solve(pb, n=1024, extrapolate=True)
        out[name] = (pb, sol.y_over_H, _profiles(sol), nodes_on_kinks(sol))
    return out


def true_error(sol, reference) -> float:
    """Against the reference, cubic between its nodes and never across its nodes on kinks."""
    _, x, ref, on_kinks = reference
    return max(float(np.max(np.abs(v - cubic_interpolation(sol.y_over_H, x, ref[k], on_kinks)))) for k, v in _profiles(sol).items())


def test_the_extrapolated_solution_converges_faster_than_second_order(references):
    pb = references["symmetric_couette"][0]
    plain = [true_error(granulex.solve(pb, n=n), references["symmetric_couette"]) for n in (32, 64, 128)]
    ext = [true_error(granulex.solve(pb, n=n, extrapolate=True), references["symmetric_couette"]) for n in (32, 64, 128)]
    orders = np.log2(np.array(ext[:-1]) / np.array(ext[1:]))
    assert np.all(orders > 3.0), orders  # measured 3.2-3.5 (the plain scheme: 2.0)
    assert np.all(np.array(ext) < 0.05 * np.array(plain))


def test_the_extrapolated_error_estimate_bounds_the_true_error_where_smooth(references):
    pb = references["symmetric_couette"][0]
    for n in (32, 64, 128):
        sol = granulex.solve(pb, n=n, extrapolate=True)
        true = true_error(sol, references["symmetric_couette"])
        assert sol.extrapolated and not sol.provenance["kinks"]
        assert true <= sol.error <= 10 * true, (n, true, sol.error)


def test_a_kink_is_named_and_its_estimate_stays_on_the_safe_side(references):
    """The Fig. 3.2 channel crosses the saturation of the side walls' friction flux (2.89) at
    two places 0.002 H apart: on the uniform grids of a family coarser than FIT_FROM (the
    error is erratic in n) the estimate is the undivided difference of two extrapolations;
    on finer ones each kink has its node and the estimate is divided again."""
    pb = references["rectilinear_fig3_2"][0]
    for n in (32, 64, 128, 256):
        sol = granulex.solve(pb, n=n, extrapolate=True)
        assert any("friction flux saturates (2.89)" in k for k in sol.provenance["kinks"])
        fitted = len(sol.provenance["nodes_at_kinks_x_over_H"]) == 2
        assert fitted == (n // 4 >= FIT_FROM), (n, sol.provenance["nodes_at_kinks_x_over_H"])
        assert ("node on each kink" in sol.error_estimate_method) == fitted
        assert ("undivided" in sol.error_estimate_method) == (not fitted)
        assert true_error(sol, references["rectilinear_fig3_2"]) <= sol.error


def test_rtol_with_extrapolation_meets_the_request(references):
    pb = references["symmetric_couette"][0]
    sol = granulex.solve(pb, n=16, rtol=1e-7, extrapolate=True)
    assert sol.tolerance_met and sol.error <= 1e-7
    assert true_error(sol, references["symmetric_couette"]) <= 1e-7
    assert sol.n < granulex.solve(pb, n=16, rtol=1e-7).n  # coarser than the second-order scheme needs


def test_extrapolated_outputs_keep_the_fine_grid_budget_and_extrapolate_the_walls():
    """On the grids the extrapolation solved (the channel's at n = 256: a node on each of its
    kinks), the budget is the fine grid's and the wall quantities are extrapolated."""
    pb = problem_from_scene(granulex.load_scene("rectilinear_fig3_2"))
    ext = granulex.solve(pb, n=256, extrapolate=True)
    used = type(solve_refined(pb, model_class("fully_developed_1d"), (256,), 1e-10, 60, None, extrapolate=True).model)
    assert len(used.fitted_breaks) == 2 and ext.provenance["nodes_at_kinks_x_over_H"] == pytest.approx(
        [x / pb.H for x in used.fitted_breaks], abs=1e-15)
    (fine, zf), (coarse, zc) = (solve_problem(pb, n, model_cls=used)[:2] for n in (256, 128))
    plain, coarse_plain = fine.summarise(zf), coarse.summarise(zc)
    assert ext.budget_closure < 1e-10 and ext.energy_budget == pytest.approx(plain["budget"], rel=1e-9)
    for a, b, e in zip(plain["walls"], coarse_plain["walls"], ext.walls):
        assert e["slip_over_U"] == pytest.approx((4 * a["slip_over_U"] - b["slip_over_U"]) / 3, rel=1e-9)
    assert ext.summary()["extrapolated"] is True and "Richardson extrapolation" in ext.summary()["error_estimate_method"]
    # the extrapolation moves the profiles by about the second-order scheme's error estimate
    plain_error = np.max(np.abs(plain["u"][::2] - coarse_plain["u"])) / 3
    shift = np.max(np.abs(ext.u_over_U - plain["u"]))
    assert 0.3 * plain_error <= shift <= 3 * plain_error


def test_bad_extrapolation_options_are_named():
    with pytest.raises(OptionError) as err:
        granulex.solve("symmetric_couette", n=18, extrapolate=True)
    assert err.value.field == "grid"
    with pytest.raises(OptionError) as err:
        granulex.solve("symmetric_couette", extrapolate="yes")
    assert err.value.field == "extrapolate"
    d = example_dict("symmetric_couette")
    d["solver"] = {"extrapolate": "yes"}
    assert_scene_error(d, "solver.extrapolate", exact=True)
    d["solver"] = {"extrapolate": True, "points": 32}
    assert granulex.solve(scene_from(d)).extrapolated


def test_periodic_upsampling_is_fourth_order_and_wraps_around():
    """A closed track has n nodes for n intervals: the midpoints of its coarse grid wrap
    around, and the cubic interpolation's error falls 16-fold per halving."""
    from granulex.solvers.richardson import nested, upsample

    def error(n):
        x = np.arange(n) / n
        fine = np.sin(2 * np.pi * x) + 0.3 * np.cos(4 * np.pi * x)
        coarse = fine[::2]
        assert nested(fine, coarse)
        return float(np.max(np.abs(upsample(coarse, periodic=True) - fine)))

    e = [error(n) for n in (32, 64, 128)]
    assert 14 < e[0] / e[1] < 18 and 14 < e[1] / e[2] < 18


def test_a_closed_development_track_extrapolates_within_the_plain_estimate():
    """The axisymmetric cell of Fig. 5.7 (periodic in θ, n nodes) extrapolates; the
    extrapolated profiles differ from the plain ones by about the plain Richardson estimate
    (the distributors make the scheme first order next to them, so extrapolation gains little
    there: docs/development.md)."""
    plain = granulex.solve("development_fig5_7", n=128)
    extrapolated = granulex.solve("development_fig5_7", n=128, extrapolate=True)
    assert extrapolated.extrapolated and len(extrapolated.nu) == len(plain.nu) == 128
    assert 0 < np.max(np.abs(extrapolated.nu - plain.nu)) < 3 * plain.error
    assert extrapolated.error < 3 * plain.error

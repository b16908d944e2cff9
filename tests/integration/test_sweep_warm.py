"""Warm starts across the cases of a sweep (issue 15, item 3; opt-in, warm_start=True): each
case starts from its neighbour's solution when Newton converges from it in a few contracting
iterations, and the result is the fresh solve's to far below the discretisation error;
otherwise it falls back to the fresh solve and says so."""

import json

import numpy as np
import pytest

import granulex
from granulex.apps import sweep as sweep_module
from granulex.apps.cli import main
from granulex.apps.sweep import neighbours
from granulex.core.errors import OptionError
from granulex.solvers import driver

# steps a sweep would take (ν̄ = 0.1 -> 0.5 is too far: test below)
GRID = {"flow.mean_volume_fraction": [0.1, 0.15, 0.2], "particles.restitution": [0.9, 0.95]}
LOADINGS = {"flow.mean_volume_fraction": [0.1, 0.15, 0.7, 0.2]}  # 0.7 > ν_c fails: case 3 starts from case 1


def _max_difference(a, b):
    return max(np.max(np.abs(getattr(a, k) - getattr(b, k))) for k in ("u_over_U", "sqrtT_over_U", "nu"))


def test_the_neighbour_is_the_earlier_case_differing_in_fewest_values_the_latest_of_those():
    # a 3 x 2 grid, the second key fastest: along it the previous value, else the previous first key
    combos = [(a, b) for a in (1, 2, 3) for b in ("x", "y")]
    assert neighbours(combos) == [None, 0, 0, 2, 2, 4]
    assert neighbours([(1,), (2,), (3,)]) == [None, 0, 1]
    # paired: (2, y) differs from (1, x) in both values, from (1, y) in one
    assert neighbours([(1, "x"), (1, "y"), (2, "x"), (2, "y")]) == [None, 0, 0, 2]


def test_warm_and_fresh_sweeps_agree_far_below_the_discretisation_error():
    fresh = granulex.sweep("symmetric_couette", GRID, executor="serial", n=32)  # fresh starts are the default
    warm = granulex.sweep("symmetric_couette", GRID, executor="serial", warm_start=True, n=32)
    assert [c.status for c in warm] == [c.status for c in fresh] == ["solved"] * 6
    for f, w, origin in zip(fresh, warm, neighbours([tuple(c.parameters.values()) for c in warm])):
        assert f.solution.provenance["start"] == "fresh"
        start = w.solution.provenance["start"]
        if origin is None:
            assert start == "fresh"
        else:
            assert start.startswith(f"warm start from example:symmetric_couette case {origin} (")
        # both converged to the Newton tolerance on the same branch: the same discrete solution,
        # against a discretisation error of about 1e-3 on 32 intervals
        assert _max_difference(f.solution, w.solution) < 1e-9
        assert max(w.solution.error_estimate.values()) > 1e-5
        assert w.row()["start"] == start


def test_an_extrapolated_warm_sweep_on_kink_fitted_grids_agrees_with_the_fresh_one():
    # the channel crosses the g0 kink and the side-wall switches: its family of grids is fitted
    # to the kinks (64 intervals on the coarsest); the warm start seeds only the first solve
    changes = {"flow.mean_volume_fraction": [0.3, 0.311]}
    fresh = granulex.sweep("rectilinear_fig3_2", changes, executor="serial", extrapolate=True, n=256)
    warm = granulex.sweep("rectilinear_fig3_2", changes, executor="serial", warm_start=True, extrapolate=True, n=256)
    assert warm[1].solution.provenance["start"].startswith("warm start from example:rectilinear_fig3_2 case 0 (")
    assert warm[1].solution.error_estimate_method == fresh[1].solution.error_estimate_method
    assert _max_difference(warm[1].solution, fresh[1].solution) < 1e-9  # against an estimated error of ~7e-8
    assert max(fresh[1].solution.error_estimate.values()) > 1e-8


def test_a_neighbour_on_another_grid_is_prolonged():
    changes = {"solver.points": [32, 64]}  # case 1 starts from case 0's 16 intervals, prolonged to 32
    fresh = granulex.sweep("symmetric_couette", changes, executor="serial")
    warm = granulex.sweep("symmetric_couette", changes, executor="serial", warm_start=True)
    assert warm[1].solution.n == 64
    assert warm[1].solution.provenance["start"].startswith("warm start from example:symmetric_couette case 0 (")
    assert _max_difference(warm[1].solution, fresh[1].solution) < 1e-9


def test_a_warm_start_that_newton_cannot_finish_in_a_few_iterations_falls_back_and_says_so(monkeypatch):
    fresh = granulex.sweep("symmetric_couette", LOADINGS, executor="serial", n=32)
    monkeypatch.setattr(driver, "WARM_START_ITERATIONS", 1)  # no neighbour is one Newton step away
    refused = granulex.sweep("symmetric_couette", LOADINGS, executor="serial", warm_start=True, n=32)
    assert [c.status for c in refused] == ["solved", "solved", "SceneError", "solved"]
    assert refused[0].solution.provenance["start"] == "fresh"
    for k, origin in ((1, 0), (3, 1)):  # case 3's neighbour, case 2, did not solve: its neighbour's solution
        start = refused[k].solution.provenance["start"]
        assert start.startswith(f"fresh: the warm start from example:symmetric_couette case {origin} was refused "
                                "(no convergence in 1 Newton iterations")
        assert _max_difference(refused[k].solution, fresh[k].solution) == 0.0  # the fresh solve itself


def test_a_warm_start_too_far_for_newton_to_contract_is_refused_after_one_step():
    changes = {"flow.mean_volume_fraction": [0.1, 0.5]}  # T changes by far more than a factor e: damped steps
    fresh = granulex.sweep("symmetric_couette", changes, executor="serial", n=32)
    warm = granulex.sweep("symmetric_couette", changes, executor="serial", warm_start=True, n=32)
    assert warm[1].solution.provenance["start"].startswith(
        "fresh: the warm start from example:symmetric_couette case 0 was refused (a Newton step took the residual "
        "from ")
    assert "not below 0.8 of it" in warm[1].solution.provenance["start"]
    assert _max_difference(warm[1].solution, fresh[1].solution) == 0.0


def test_past_the_end_of_a_branch_the_warm_start_is_refused_and_the_fresh_result_kept():
    # the annulus of issue 15 (e = 0.81, μ = 0.213): its sheared branch ends near ν̄ = 0.061
    changes = {"flow.mean_volume_fraction": [0.05, 0.06, 0.07], "particles.restitution": [0.81],
               "particles.friction": [0.213]}
    fresh = granulex.sweep("couette_fig3_5", changes, executor="serial", n=32)
    warm = granulex.sweep("couette_fig3_5", changes, executor="serial", warm_start=True, n=32)
    assert [c.status for c in warm] == [c.status for c in fresh]
    assert warm[2].status == "ConvergenceError" and str(warm[2].error) == str(fresh[2].error)
    for f, w in zip(fresh, warm):
        if f.solution is not None:
            assert _max_difference(f.solution, w.solution) < 1e-9


def test_solve_refuses_a_start_of_another_model_and_checks_the_argument():
    dry = granulex.solve("symmetric_couette", n=16)
    gas = granulex.solve("gas_fig4_5", n=16, initial=dry)  # the same model, with the gas's unknowns too
    assert gas.provenance["start"] == ("fresh: the warm start from example:symmetric_couette was refused (its "
                                       "state has 36 unknowns, this problem 45)")  # 9 nodes of the coarse grid: 4 and 5 per node
    mixture = granulex.solve("binary_fig3_8", n=16, initial=dry)
    assert mixture.provenance["start"] == ("fresh: the warm start from example:symmetric_couette was refused (it "
                                           "was solved with model 'fully_developed_1d', this scene with "
                                           "'binary_mixture_1d')")
    again = granulex.solve("symmetric_couette", n=16, initial=dry)  # its own solution: already converged
    assert again.provenance["start"] == "warm start from example:symmetric_couette (0 Newton iterations)"
    assert _max_difference(again, dry) == 0.0
    with pytest.raises(OptionError, match="a Solution of an earlier solve") as err:
        granulex.solve("symmetric_couette", n=16, initial="symmetric_couette")
    assert err.value.field == "initial"


@pytest.mark.parametrize("value", ["no", 0, None])
def test_a_bad_warm_start_option_is_one_option_error_before_any_case_runs(value, tmp_path):
    with pytest.raises(OptionError, match="True or False") as err:
        granulex.sweep("symmetric_couette", LOADINGS, checkpoint=tmp_path / "out", warm_start=value, n=16)
    assert err.value.field == "warm_start" and err.value.value == value
    assert not (tmp_path / "out").exists()


def test_a_resumed_warm_sweep_gives_exactly_the_uninterrupted_cases(tmp_path):
    whole = granulex.sweep("symmetric_couette", GRID, executor="serial", warm_start=True, n=32)
    granulex.sweep("symmetric_couette", GRID, executor="serial", checkpoint=tmp_path, warm_start=True, n=32)
    for k in (1, 2, 5):  # as if interrupted: cases 3 and 4 finished, their neighbours did not
        (tmp_path / "checkpoint" / f"case_{k}.pkl").unlink()
    resumed = sweep_module.resume(tmp_path, executor="processes", workers=2)
    for a, b in zip(whole, resumed):
        assert a.solution.provenance["start"] == b.solution.provenance["start"]
        assert _max_difference(a.solution, b.solution) == 0.0  # bit for bit
    with pytest.raises(OptionError, match="differs in warm_start"):  # the setting is the checkpoint's own
        granulex.sweep("symmetric_couette", GRID, checkpoint=tmp_path, n=32)
    assert json.loads((tmp_path / "sweep-definition.json").read_text())["sweep"]["warm_start"] is True
    # a fresh sweep's definition is as before warm starts existed: its older checkpoints resume
    granulex.sweep("symmetric_couette", LOADINGS, executor="serial", checkpoint=tmp_path / "fresh", n=16)
    assert "warm_start" not in json.loads((tmp_path / "fresh" / "sweep-definition.json").read_text())["sweep"]


def test_every_executor_gives_the_same_warm_started_numbers():
    serial = granulex.sweep("symmetric_couette", GRID, executor="serial", warm_start=True, n=32)
    pooled = granulex.sweep("symmetric_couette", GRID, executor="processes", workers=2, warm_start=True, n=32)
    for a, b in zip(serial, pooled):  # a case waits for its neighbour, whichever worker finished first
        assert a.solution.provenance["start"] == b.solution.provenance["start"]
        assert _max_difference(a.solution, b.solution) == 0.0
    pytest.importorskip("distributed", reason="the Dask executor needs the optional extra granulex[dask]")
    on_dask = granulex.sweep("symmetric_couette", GRID, executor="dask", workers=2, warm_start=True, n=32)
    for a, b in zip(serial, on_dask):
        assert a.solution.provenance["start"] == b.solution.provenance["start"]
        assert _max_difference(a.solution, b.solution) == 0.0


def test_cli_warm_start_is_recorded_per_case_and_belongs_to_the_checkpoint(tmp_path, capsys):
    import csv

    base = ["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.1,0.2", "--points", "16",
            "--executor", "serial"]
    assert main([*base, "--out", str(tmp_path / "fresh")]) == 0
    assert [r["start"] for r in csv.DictReader(open(tmp_path / "fresh" / "sweep.csv"))] == ["fresh", "fresh"]
    assert main([*base, "--warm-start", "--out", str(tmp_path / "warm")]) == 0
    starts = [r["start"] for r in csv.DictReader(open(tmp_path / "warm" / "sweep.csv"))]
    assert starts[0] == "fresh" and starts[1].startswith("warm start from example:symmetric_couette case 0 (")
    assert main(["sweep", "--resume", str(tmp_path / "warm"), "--no-warm-start"]) == 2
    assert "--[no-]warm-start and --out are the checkpoint's own" in capsys.readouterr().err
    assert main(["design", "viscous-dissipation", "--warm-start=yes"]) == 2  # a flag, not a value
    assert "--warm-start/--no-warm-start: ignored explicit argument 'yes'" in capsys.readouterr().err

"""Parameter sweeps (granulex.sweep, `granulex sweep`): every case is a row, solved or not."""

import csv
import json

import numpy as np
import pytest

import granulex
from granulex.apps.cli import main
from granulex.core.errors import SceneError
from tests.conftest import example_dict


def test_a_sweep_keeps_every_case_and_each_solution_meets_its_inputs(tmp_path):
    result = granulex.sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.1, 0.3, 0.7]}, n=32)
    assert [c.status for c in result.cases] == ["solved", "solved", "SceneError"]
    for c in result.solved:  # each case is the scene with its own input: the exact mean loading
        assert c.solution.nu_bar == pytest.approx(c.parameters["flow.mean_volume_fraction"], abs=1e-10)
    bad = result.failed[0]
    assert bad.error.field == "flow.mean_volume_fraction" and bad.error.value == 0.7
    table = result.write(tmp_path)
    rows = list(csv.DictReader(open(table)))
    assert [r["status"] for r in rows] == ["solved", "solved", "SceneError"]
    assert "expected a mean volume fraction" in rows[2]["message"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case_0", "case_1", "sweep.csv", "sweep.json", "sweep.png"]


def test_a_case_the_solver_cannot_converge_is_a_row_with_its_residual_history(tmp_path):
    # the mixture of Fig. 3.8 under a transverse gravity that packs the bottom at g r_AB/U² ≈ 0.015
    result = granulex.sweep("binary_fig3_8", {"flow.gravity_number": [0.002, 0.02]}, n=32)
    assert [c.status for c in result.cases] == ["solved", "ConvergenceError"]
    result.write(tmp_path, profiles=False)
    doc = json.loads((tmp_path / "sweep.json").read_text())
    history = doc["residual_histories"]["1"]
    assert history and all(np.isfinite(history))
    assert doc["cases"][1]["residual"] == history[-1]


def test_all_combinations_or_paired_values():
    changes = {"flow.mean_volume_fraction": [0.2, 0.3], "walls.top.velocity": ["0.5 m/s", "1.5 m/s"]}
    grid = granulex.sweep("symmetric_couette", changes, n=16)
    assert [tuple(c.parameters.values()) for c in grid.cases] == [(0.2, "0.5 m/s"), (0.2, "1.5 m/s"),
                                                                 (0.3, "0.5 m/s"), (0.3, "1.5 m/s")]
    paired = granulex.sweep("symmetric_couette", changes, paired=True, n=16)
    assert [tuple(c.parameters.values()) for c in paired.cases] == [(0.2, "0.5 m/s"), (0.3, "1.5 m/s")]
    # rate independence: with U = |Δ wall speed|, the profiles in units of U do not change
    a, b = (c.solution for c in grid.cases[:2])
    assert np.allclose(a.sqrtT_over_U, b.sqrtT_over_U, rtol=1e-8) and np.allclose(a.nu, b.nu, rtol=1e-8)


@pytest.mark.parametrize("changes, paired, field", [
    ({"flow.mean_volume_fractoin": [0.2, 0.3]}, False, "flow"),  # misspelt: no case is a scene
    ({"flow.mean_volume_fraction": []}, False, "flow.mean_volume_fraction"),
    ({"flow.mean_volume_fraction": 0.3}, False, "flow.mean_volume_fraction"),
    ({"flow.mean_volume_fraction": [0.2, 0.3], "walls.top.velocity": ["1 m/s"]}, True, "walls.top.velocity"),
    ({}, False, "changes"),
])
def test_bad_sweeps_are_one_scene_error(changes, paired, field):
    with pytest.raises(SceneError) as err:
        granulex.sweep("symmetric_couette", changes, paired=paired, n=16)
    assert err.value.field.startswith(field)


def test_a_sweep_of_a_scene_table():
    d = example_dict("symmetric_couette")
    result = granulex.sweep(d, {"particles.restitution": [0.8, 0.95]}, n=16)
    T = [np.mean(c.solution.sqrtT_over_U) for c in result.cases]
    assert T[1] > T[0]  # less dissipative grains are hotter at the same shear


def test_cli_sweep_writes_every_case_and_signals_a_failure(tmp_path, capsys):
    out = tmp_path / "ok"
    assert main(["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.2,0.3", "--points", "16",
                 "--out", str(out)]) == 0
    assert len(list(csv.DictReader(open(out / "sweep.csv")))) == 2
    out = tmp_path / "partly"
    code = main(["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.3,0.9",
                 "--set", "walls.top.velocity=0.5 m/s,1 m/s", "--points", "16", "--out", str(out)])
    assert code == 3  # a case failed; the table still holds all four
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert [r["status"] for r in rows] == ["solved", "solved", "SceneError", "SceneError"]
    assert rows[1]["walls.top.velocity"] == "1 m/s"
    assert "2 of 4 cases solved" in capsys.readouterr().out
    assert main(["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction"]) == 2
    assert "--set" in capsys.readouterr().err


def test_with_changes_sets_and_deletes_dotted_keys_without_touching_the_original():
    from granulex.core.tables import with_changes

    d = example_dict("symmetric_couette")
    out = with_changes(d, {"walls.top.velocity": "2 m/s", "effects.exclude": ["body_force"]},
                       ["flow.mean_volume_fraction"])
    assert out["walls"]["top"]["velocity"] == "2 m/s" and out["effects"]["exclude"] == ["body_force"]
    assert "mean_volume_fraction" not in out["flow"] and "mean_volume_fraction" in d["flow"]
    assert d["walls"]["top"]["velocity"] != "2 m/s" and "effects" not in d
    with pytest.raises(SceneError) as err:
        with_changes(d, {"flow.mean_volume_fraction.x": 1})
    assert err.value.field == "flow.mean_volume_fraction.x"
    with pytest.raises(SceneError) as err:
        with_changes(d, unset=["flow.no_such_key"])
    assert err.value.field == "flow.no_such_key"

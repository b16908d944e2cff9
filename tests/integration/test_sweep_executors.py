"""Sweeps that scale out (issue 14): the same cases through every executor, checkpoints that
survive a killed sweep, crashed cases and workers that die kept as rows."""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import granulex
from granulex.apps import sweep as sweep_module
from granulex.apps.cli import main
from granulex.core.errors import CaseCrash, OptionError

LOADINGS = {"flow.mean_volume_fraction": [0.1, 0.3, 0.7, 0.2]}  # 0.7 > ν_c: a failed case among the solved


def _profiles(result):
    return [None if c.solution is None else (c.solution.u_over_U, c.solution.sqrtT_over_U, c.solution.nu)
            for c in result]


def _same_cases(a, b):
    assert [c.status for c in a] == [c.status for c in b]
    assert [c.parameters for c in a] == [c.parameters for c in b]
    for pa, pb in zip(_profiles(a), _profiles(b)):
        if pa is not None:  # the same solve wherever it ran
            for x, y in zip(pa, pb):
                np.testing.assert_allclose(x, y, rtol=0, atol=1e-13)


def test_serial_and_process_pool_give_the_same_cases_in_order():
    serial = granulex.sweep("symmetric_couette", LOADINGS, executor="serial", n=32)
    pooled = granulex.sweep("symmetric_couette", LOADINGS, executor="processes", workers=2, n=32)
    assert [c.index for c in pooled] == [0, 1, 2, 3]
    assert [c.status for c in serial] == ["solved", "solved", "SceneError", "solved"]
    _same_cases(serial, pooled)


def test_a_sweep_on_a_dask_local_cluster_with_two_workers():
    distributed = pytest.importorskip("distributed", reason="the Dask executor needs the optional extra granulex[dask]")
    serial = granulex.sweep("symmetric_couette", LOADINGS, executor="serial", n=32)
    owned = granulex.sweep("symmetric_couette", LOADINGS, executor="dask", workers=2, n=32)  # a LocalCluster of its own
    _same_cases(serial, owned)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
        remote = granulex.sweep("symmetric_couette", LOADINGS, scheduler=cluster.scheduler_address, n=32)
    _same_cases(serial, remote)


@pytest.mark.parametrize("options, field, expected", [
    ({"executor": "dusk"}, "executor", "did you mean 'dask'"),
    ({"workers": 0}, "workers", "a whole number of workers >= 1"),
    ({"workers": 2.5}, "workers", "a whole number of workers >= 1"),
    ({"executor": "serial", "scheduler": "tcp://localhost:8786"}, "scheduler", "a scheduler is Dask's"),
    ({"scheduler": "tcp://localhost:8786", "workers": 2}, "workers", "its cluster has its workers"),
])
def test_bad_executor_options_are_one_option_error_before_any_case_runs(options, field, expected, tmp_path):
    with pytest.raises(OptionError, match=expected) as err:
        granulex.sweep("symmetric_couette", LOADINGS, checkpoint=tmp_path / "out", n=16, **options)
    assert err.value.field == field
    assert not (tmp_path / "out").exists()  # nothing written for a sweep that never started


def _crash_at(loading, how):
    real = sweep_module.solve

    def solve(scene, **kwargs):
        if scene.flow.mean_volume_fraction == loading:
            if how == "die":
                os._exit(1)  # the worker process dies (as if killed, or out of memory)
            raise ZeroDivisionError("a bug in one case")
        return real(scene, **kwargs)
    return solve


def test_a_case_that_raises_a_bug_is_a_row_and_is_computed_again_on_resume(tmp_path, monkeypatch):
    monkeypatch.setattr(sweep_module, "solve", _crash_at(0.3, "raise"))
    first = granulex.sweep("symmetric_couette", LOADINGS, executor="serial", checkpoint=tmp_path, n=16)
    crash = first[1].error
    assert isinstance(crash, CaseCrash) and "ZeroDivisionError: a bug in one case" in str(crash)
    assert "Traceback" in crash.details
    assert [c.status for c in first] == ["solved", "CaseCrash", "SceneError", "solved"]
    saved = sorted(p.name for p in (tmp_path / "checkpoint").iterdir())
    assert saved == ["case_0.pkl", "case_2.pkl", "case_3.pkl"]  # a crash is not a result: not saved
    monkeypatch.undo()
    again = granulex.sweep("symmetric_couette", LOADINGS, executor="serial", checkpoint=tmp_path, n=16)
    assert [c.status for c in again] == ["solved", "solved", "SceneError", "solved"]


def test_a_worker_process_that_dies_costs_only_its_own_case(tmp_path, monkeypatch):
    monkeypatch.setattr(sweep_module, "solve", _crash_at(0.3, "die"))  # forked workers inherit the patch
    first = granulex.sweep("symmetric_couette", LOADINGS, executor="processes", workers=2, checkpoint=tmp_path, n=16)
    assert [c.status for c in first] == ["solved", "CaseCrash", "SceneError", "solved"]
    assert "the process solving the case died" in str(first[1].error)
    saved = {int(p.stem.split("_")[1]) for p in (tmp_path / "checkpoint").glob("case_*.pkl")}
    assert saved == {0, 2, 3}
    monkeypatch.undo()
    again = sweep_module.resume(tmp_path, executor="serial")  # the crashed case is tried again
    _same_cases(granulex.sweep("symmetric_couette", LOADINGS, executor="serial", n=16), again)


def test_a_checkpoint_refuses_a_different_sweep_or_another_version(tmp_path):
    granulex.sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.1]}, executor="serial", checkpoint=tmp_path,
                   n=16)
    with pytest.raises(OptionError, match="differs in changes"):
        granulex.sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.2]}, checkpoint=tmp_path, n=16)
    with pytest.raises(OptionError, match="differs in solve"):
        granulex.sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.1]}, checkpoint=tmp_path, n=32)
    definition = tmp_path / sweep_module.DEFINITION
    doc = json.loads(definition.read_text())
    definition.write_text(json.dumps({**doc, "granulex": "0.0.1"}))
    with pytest.raises(OptionError, match="written by granulex 0.0.1"):
        sweep_module.resume(tmp_path)
    with pytest.raises(OptionError, match="holding a sweep checkpoint"):
        sweep_module.resume(tmp_path / "nowhere")


def test_an_unreadable_case_file_is_computed_again(tmp_path, capsys):
    changes = {"flow.mean_volume_fraction": [0.1, 0.2]}
    granulex.sweep("symmetric_couette", changes, executor="serial", checkpoint=tmp_path, n=16)
    (tmp_path / "checkpoint" / "case_1.pkl").write_bytes(b"\x80\x04 truncated")
    again = granulex.sweep("symmetric_couette", changes, executor="serial", checkpoint=tmp_path, n=16)
    assert [c.status for c in again] == ["solved", "solved"]
    assert "case_1.pkl is unreadable: case 1 will be computed again" in capsys.readouterr().err


# ------------------------------------------------------------------ the command line, killed and resumed
SLOW_CASES = ["--set", "flow.mean_volume_fraction=0.10,0.15,0.20,0.25,0.30,0.35,0.40,0.45", "--points", "2048",
              "--executor", "serial"]
# the cases must last long enough to be interrupted halfway on a loaded machine (the compiled kernels
# solve one in ~30 ms): the Python residual, ~0.25 s a case
SLOW_KERNELS = {**os.environ, "GRANULEX_KERNELS": "python"}


def _default_sigint():  # a background shell may start us with SIGINT ignored; Ctrl-C must reach the sweep
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(out):
    return subprocess.Popen([sys.executable, "-m", "granulex", "sweep", "symmetric_couette", *SLOW_CASES,
                             "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_sigint, env=SLOW_KERNELS)


def _wait_for_cases(out, k, proc, timeout=120):
    folder = out / "checkpoint"
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if folder.is_dir() and len(list(folder.glob("case_*.pkl"))) >= k:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    raise AssertionError(f"no {k} cases within {timeout} s")


def test_a_killed_sweep_resumes_computing_only_the_missing_cases(tmp_path, monkeypatch):
    out = tmp_path / "sweep"
    proc = _start(out)
    _wait_for_cases(out, 2, proc)
    proc.kill()  # SIGKILL: no chance to clean up
    proc.communicate()
    finished = {p.name: p.read_bytes() for p in (out / "checkpoint").glob("case_*.pkl")}
    assert 2 <= len(finished) < 8 and not list((out / "checkpoint").glob("*.part"))
    resumed = subprocess.run([sys.executable, "-m", "granulex", "sweep", "--resume", str(out)], capture_output=True,
                             text=True, timeout=300, env=SLOW_KERNELS)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{len(finished)} of 8 cases finished, {8 - len(finished)} to compute" in resumed.stderr
    assert resumed.stderr.count("sweep [") == 8 - len(finished)  # the finished cases were not solved again
    for name, data in finished.items():
        assert (out / "checkpoint" / name).read_bytes() == data
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert [r["status"] for r in rows] == ["solved"] * 8
    monkeypatch.setenv("GRANULEX_KERNELS", "python")  # the same arithmetic as the interrupted sweep's
    fresh = granulex.sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.10, 0.15, 0.20, 0.25, 0.30, 0.35,
                                                                               0.40, 0.45]}, executor="serial", n=2048)
    for row, case in zip(rows, fresh):  # as if never interrupted
        assert float(row["sqrtT_over_U_max"]) == pytest.approx(float(np.max(case.solution.sqrtT_over_U)), rel=1e-12)
    assert sorted(p.name for p in out.iterdir() if p.name.startswith("case_")) == [f"case_{k}" for k in range(8)]


def test_ctrl_c_stops_a_sweep_with_exit_130_and_says_how_to_finish_it(tmp_path):
    out = tmp_path / "sweep"
    proc = _start(out)
    _wait_for_cases(out, 1, proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    line = err.strip().splitlines()[-1]
    assert line.startswith("granulex: interrupted: ") and "cases finished" in line
    assert line.endswith(f"finish it with: granulex sweep --resume {out}") and "Traceback" not in err


def test_cli_sweep_options_are_checked_and_a_crash_exits_1(tmp_path, capsys, monkeypatch):
    out = tmp_path / "o"
    assert main(["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.1", "--points", "16",
                 "--executor", "serial", "--out", str(out)]) == 0
    argv = ["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.1", "--out", str(out)]
    assert main(argv) == 2
    assert f"finish it with 'granulex sweep --resume {out}'" in capsys.readouterr().err
    assert main(["sweep", "--resume", str(out), "--points", "32"]) == 2
    assert "a checkpoint directory alone" in capsys.readouterr().err
    assert main(["sweep"]) == 2 and "SCENE --set" in capsys.readouterr().err
    monkeypatch.setattr(sweep_module, "solve", _crash_at(0.1, "raise"))
    code = main(["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.1,0.2", "--points", "16",
                 "--executor", "serial", "--out", str(tmp_path / "crash")])
    assert code == 1 and "CaseCrash: the case raised ZeroDivisionError" in capsys.readouterr().out
    assert Path(tmp_path / "crash" / "sweep.csv").is_file()


def test_errors_travel_between_processes_with_their_fields():
    import pickle

    from granulex.core.errors import ConvergenceError, SceneError, UnknownKeyError, UnknownNameError

    errors = [SceneError("flow.mean_volume_fraction", 0.7, "a mean volume fraction in (0, 0.64)"),
              UnknownKeyError("flow.mean_volum_fraction", "x", ["mean_volume_fraction"], "mean_volume_fraction"),
              UnknownNameError("closures.radial_distribution", "carnahan", "closures", ["carnahan_starling"],
                               ["carnahan_starling"]),
              ConvergenceError("Newton stalled", [1.0, 0.1, 0.05], hint="try continuation = 'stokes'"),
              CaseCrash("the case raised ValueError: x", "Traceback ...")]
    for err in errors:
        back = pickle.loads(pickle.dumps(err))
        assert type(back) is type(err) and str(back) == str(err) and vars(back) == vars(err)

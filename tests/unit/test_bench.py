"""The benchmark's analysis: interpolation at matched error, observed order, ratios."""

import json

import numpy as np
import pytest

from granulex.apps import bench


def _rows(method, ns, errors, times, scene="s"):
    return [{"scene": scene, "method": method, "n": n, "error": e, "time_s": t, "peak_mb": 1.0, "converged": True}
            for n, e, t in zip(ns, errors, times)]


def test_observed_order_of_a_second_order_method():
    ns = [16, 32, 64, 128]
    assert bench.observed_order(_rows("m", ns, [3.0 / n**2 for n in ns], [1] * 4)) == pytest.approx(2.0)
    # 2-D grids count by their geometric-mean spacing
    grids = [(8, 20), (16, 40), (32, 80)]
    assert bench.observed_order(_rows("m", grids, [1.0 / (n * m) for n, m in grids], [1] * 3)) == pytest.approx(2.0)


def test_time_at_error_is_the_fastest_run_meeting_it():
    rows = _rows("m", [1, 2, 3, 4], [1e-2, 1e-4, 1e-6, 1e-7], [0.01, 0.1, 1.0, 0.5])
    assert bench.time_at_error(rows, 1e-5) == pytest.approx(0.5)  # a noisy finer run was faster
    assert bench.time_at_error(rows, 1e-8) is None
    assert bench.time_at_error(rows, 1e-1) == pytest.approx(0.01)


def test_ratios_compare_methods_at_the_same_error():
    rows = (_rows("newton", [16, 32], [1e-3, 1e-5], [0.01, 0.02])
            + _rows("picard", [16, 32], [1e-3, 1e-5], [0.1, 0.4]))
    result = {"rows": rows, "checks": {}, "quick": True, "accuracy_knob": []}
    ratios = [r for r in bench.analyse(result)["ratios"] if r["baseline"] == "picard"]
    assert ratios[0]["error"] == 1e-4
    assert ratios[0]["ratio"] == pytest.approx(0.4 / 0.02)
    text = bench.report_markdown(result, bench.analyse(result))
    assert "| s | picard | 1e-04 |" in text


def test_a_failing_case_is_a_row_not_a_lost_sweep():
    def boom(problem, param):
        raise RuntimeError("diverged")

    row = bench._measure("s", "m", boom, None, 8, 1, lambda out: 0.0)
    assert row["converged"] is False and row["error"] is None and "diverged" in row["message"]
    json.dumps(row)


@pytest.mark.slow
def test_quick_benchmark_writes_its_outputs(tmp_path):
    assert bench.bench(True, tmp_path) == 0
    rows = json.loads((tmp_path / "work_precision.json").read_text())
    assert {"scene", "method", "n", "error", "time_s", "peak_mb", "converged"} <= set(rows[0])
    for name in ("work_precision.md", "work_precision.png", "order.png", "accuracy_knob.png"):
        assert (tmp_path / name).stat().st_size > 0

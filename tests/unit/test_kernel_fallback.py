"""Without the compiled extension (no C compiler at install time) granulex solves all the same,
through the Python residuals with complex-step Jacobians and scipy's banded solver, and every
solution says so and why. Runs whether or not the extension is built: where it is, its
absence is simulated and the two paths are compared."""

import numpy as np
import pytest

import granulex
from granulex.models import compiled


@pytest.mark.parametrize("name", ["symmetric_couette", "couette_fig3_5"])
def test_without_the_extension_a_solve_names_the_python_path_and_agrees(name, monkeypatch):
    default = granulex.solve(name, n=32)
    why = compiled.NATIVE_MISSING or "the compiled extension granulex.models._fv1d_native is not built (simulated)"
    monkeypatch.setattr(compiled, "native", None)
    monkeypatch.setattr(compiled, "NATIVE_MISSING", why)
    python = granulex.solve(name, n=32)
    assert "complex-step Jacobian" in python.provenance["method"] and why in python.provenance["method"]
    # one discrete problem, two evaluations of it: the same solution to Newton's tolerance
    for field in ("u_over_U", "sqrtT_over_U", "nu"):
        assert np.max(np.abs(getattr(python, field) - getattr(default, field))) <= 1e-9, field
    assert python.error == pytest.approx(default.error, rel=1e-6)

"""Generated wall kernels: reproducible from the symbolic derivation, and used by the walls."""

import numpy as np
import pytest
import sympy

from granulex.geometries._generated import bumpy_kernels
from granulex.geometries.walls import BumpyFrictionlessWall
from granulex.symbolic.generate import TARGETS, generated_dir


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_checked_in_kernels_regenerate_byte_for_byte(name):
    checked_in = (generated_dir() / name).read_text()
    assert f"# sympy {sympy.__version__}" in checked_in.splitlines()[1]
    assert TARGETS[name]() == checked_in, "regenerate with: python -m granulex.symbolic.generate"


def test_every_checked_in_kernel_file_has_a_generator():
    files = {p.name for p in generated_dir().glob("*.py")} - {"__init__.py"}
    assert files == set(TARGETS) >= {"bumpy_kernels.py", "sphere_kernels.py"}


def test_walls_use_the_generated_kernels_and_their_derivatives_agree():
    wall = BumpyFrictionlessWall(1.5875, 0.0, 0.965)
    v = np.linspace(-5, 5, 41)
    w = 0.8
    assert np.array_equal(wall.stress_ratio(v, w), bumpy_kernels.stress_ratio(v, w, wall.sin_theta))
    # generated analytic derivatives = complex-step derivatives of the values
    h = 1e-30
    for value, derivs in ((wall.stress_ratio, wall.stress_ratio_derivatives),
                          (wall.energy_flux, wall.energy_flux_derivatives)):
        dv, dw = derivs(v, w)
        assert np.allclose(np.imag(value(v + 1j * h, w)) / h, dv, rtol=1e-12, atol=1e-14)
        assert np.allclose(np.imag(value(v, w + 1j * h)) / h, dw, rtol=1e-12, atol=1e-14)

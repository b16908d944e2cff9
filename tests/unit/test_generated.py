"""Generated wall kernels: reproducible from the symbolic derivation, and used by the walls."""

import subprocess
import sys

import numpy as np
import pytest
import sympy

from granulex.geometries._generated import bumpy_kernels, sphere_kernels
from granulex.geometries.walls import BumpyFrictionlessWall, SphereBumpsWall
from granulex.symbolic.generate import TARGETS, generated_dir


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_checked_in_kernels_regenerate_byte_for_byte(name):
    checked_in = (generated_dir() / name).read_text()
    assert f"# sympy {sympy.__version__}" in checked_in.splitlines()[1]
    assert TARGETS[name]() == checked_in, "regenerate with: python -m granulex.symbolic.generate"


def test_every_checked_in_kernel_file_has_a_generator():
    files = {p.name for p in generated_dir().glob("*.py")} - {"__init__.py"}
    assert files == set(TARGETS) >= {"bumpy_kernels.py", "sphere_kernels.py"}


@pytest.mark.parametrize("wall, kernels", [(BumpyFrictionlessWall(1.5875, 0.0, 0.965), bumpy_kernels),
                                           (SphereBumpsWall(1.5875, 0.0, 0.965), sphere_kernels)],
                         ids=["cylinders", "spheres"])
def test_walls_use_the_generated_kernels_and_their_derivatives_agree(wall, kernels):
    v = np.linspace(-5, 5, 41)
    w = 0.8
    assert np.array_equal(wall.stress_ratio(v, w), kernels.stress_ratio(v, w, wall.sin_theta))
    assert np.array_equal(wall.energy_flux(v, w), kernels.energy_flux(v, w, wall.sin_theta, wall.restitution))
    # generated analytic derivatives = complex-step derivatives of the values
    h = 1e-30
    for value, derivs in ((wall.stress_ratio, wall.stress_ratio_derivatives),
                          (wall.energy_flux, wall.energy_flux_derivatives)):
        dv, dw = derivs(v, w)
        assert np.allclose(np.imag(value(v + 1j * h, w)) / h, dv, rtol=1e-12, atol=1e-14)
        assert np.allclose(np.imag(value(v, w + 1j * h)) / h, dw, rtol=1e-12, atol=1e-14)


def test_sphere_wall_is_the_wall_the_pipeline_derives_over_spherical_caps():
    """The generated SphereBumpsWall against the kernels lambdified from the derivation
    (DerivedBumpyWall over SphericalCaps, what bumpy_spheres evaluated before): values,
    complex arguments and complex-step derivatives over (v, w, sin θ, e_w)."""
    from granulex.symbolic.bump_geometry import SphericalCaps
    from granulex.symbolic.derived_wall import DerivedBumpyWall

    class Derived(DerivedBumpyWall):
        geometry = SphericalCaps()
        name = SphereBumpsWall.name
        reference = SphereBumpsWall.reference

    h = 1e-30
    for st in (0.1, 0.3, 0.5, 0.7, 0.9, 1.0):
        d, s = (st / (1 - st), 0.0) if st < 1 else (1.0, 1.0)
        for e in (0.5, 0.9, 1.0):
            new, old = SphereBumpsWall(d, s, e), Derived(d, s, e)
            assert new.sin_theta == pytest.approx(st, rel=1e-14)
            assert {k: new.describe()[k] for k in old.describe()} == old.describe()
            for w in (0.3, 1.0, 2.5):
                v = np.linspace(-8, 8, 33) * w
                cases = ((v, w, np.asarray), (v + 1j * h, w, np.imag), (v, w + 1j * h, np.imag),
                         (v * (1 + 0.3j), w * (1 - 0.2j), np.asarray))
                for f in ("normal_stress_factor", "stress_ratio", "energy_flux"):
                    for vv, ww, part in cases:
                        a, b = part(getattr(new, f)(vv, ww)), part(getattr(old, f)(vv, ww))
                        # relative to the curve (S/N and the derivatives cross zero)
                        assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(b)), (f, st, e, w)


def test_a_scene_with_sphere_walls_solves_without_sympy():
    """No bundled wall needs sympy at run time: the sphere walls evaluate generated kernels."""
    code = (
        "import sys, tomllib\n"
        "import granulex\n"
        "from granulex.io.examples import example_text\n"
        "from granulex.io.scene import Scene\n"
        "from granulex.geometries.walls import SphereBumpsWall\n"
        "d = tomllib.loads(example_text('symmetric_couette'))\n"
        "for wall in d['walls'].values():\n"
        "    wall['type'] = 'bumpy_spheres'\n"
        "    for key in ('friction', 'tangential_restitution'):\n"
        "        wall.pop(key)\n"
        "sol = granulex.solve(Scene.from_dict(d, source='test'), n=16)\n"
        "assert [w['type'] for w in sol.walls] == ['bumpy_spheres', 'bumpy_spheres']\n"
        "assert sol.residual <= 1e-10 and sol.budget_closure < 1e-8\n"
        "top = sol.wall('top')\n"
        "ratio = SphereBumpsWall(1.0, 0.0, 0.9).stress_ratio(-top['slip_over_U'] / sol.sqrtT_over_U[-1], 1.0)\n"
        "assert abs(top['stress_ratio'] - ratio) <= 1e-10 * abs(ratio), (top['stress_ratio'], ratio)\n"
        "assert 'sympy' not in sys.modules, sorted(m for m in sys.modules if m.startswith('granulex'))\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)

"""Plug-ins resolve by name; the framework loads no concrete closure or geometry until asked
(the import contract itself is tests/test_architecture.py)."""

import subprocess
import sys

import numpy as np
import pytest

import granulex
from granulex import RadialDistribution, register
from granulex.core import registry
from granulex.core.errors import UnknownNameError



def test_importing_and_using_the_framework_loads_plugins_only_on_demand():
    code = (
        "import sys, granulex, granulex.apps.cli, granulex.solvers.driver, granulex.io.scene\n"
        "assert not [m for m in sys.modules if m.startswith(('granulex.closures', 'granulex.geometries'))]\n"
        "granulex.solve(granulex.load_scene('symmetric_couette'), n=16)\n"
        "assert 'granulex.closures.radial_distribution' in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_in_tree_plugins_are_registered_through_entry_points():
    from importlib.metadata import entry_points

    for group in registry.GROUPS:
        declared = {ep.name for ep in entry_points(group=group)}
        assert declared and declared <= set(registry.names(group))


class VirialG0(RadialDistribution):
    """A deliberately crude g0 = 1 + 2.5ν + 4.59ν² (third virial order), defined in a test."""

    name = "test_virial_g0"
    reference = "test"
    validity = {"nu": (0.0, 0.3)}
    nu_max = 0.64

    def g0(self, nu):
        return 1.0 + 2.5 * nu + 4.59 * nu**2


def test_a_user_radial_distribution_is_used_by_name(couette_dict):
    register("granulex.closures")(VirialG0)
    couette_dict["closures"] = {"radial_distribution": "test_virial_g0"}
    from tests.conftest import scene_from

    sol = granulex.solve(scene_from(couette_dict), n=32)
    assert sol.closures["radial_distribution"] == "test_virial_g0"
    # the equation of state uses it: P/(ρ_s T) = ν(1 + 4ν g0)
    g0 = VirialG0().g0(sol.nu)
    assert np.allclose(sol.pressure / sol.sqrtT_over_U**2, sol.nu * (1 + 4 * sol.nu * g0), rtol=1e-10)
    default = granulex.solve(granulex.load_scene("symmetric_couette"), n=32)
    assert np.max(np.abs(default.nu - sol.nu)) > 1e-3
    # and its validity range is reported when the solution leaves it
    assert any("test_virial_g0" in w for w in sol.warnings)


def test_misspelt_name_suggests_the_right_one():
    with pytest.raises(UnknownNameError) as err:
        registry.resolve("granulex.closures", "carnahan_starlin_torquato", field="closures.radial_distribution",
                         base=RadialDistribution)
    msg = str(err.value)
    assert "closures.radial_distribution" in msg and "did you mean 'carnahan_starling_torquato'" in msg
    # a closure of another family is not offered
    assert "jenkins_zhang" not in msg

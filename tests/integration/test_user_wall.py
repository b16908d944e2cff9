"""A user-defined wall type: hemispherical bumps on a square lattice, derived by the symbolic
pipeline (the worked example of docs/extending.md)."""

from typing import ClassVar

import numpy as np
import pytest

import granulex
from granulex.symbolic.bump_geometry import SphericalCaps
from granulex.symbolic.derived_wall import DerivedBumpyWall
from tests.conftest import scene_from


class SquareLatticeHemispheres(SphericalCaps):
    """Hemispheres on a square lattice of pitch d + s. A flow sphere nests deepest along the
    diagonal (sin θ_max = √2(d + s)/(d + σ), at most 1) and least along the lattice axes
    (sin θ_min = (d + s)/(d + σ)); as in §4.2.2 we take the arithmetic average."""

    name = "square_lattice_hemispheres"

    def sin_theta(self, bump_diameter, gap):
        lo = (bump_diameter + gap) / (bump_diameter + 1.0)
        return 0.5 * (lo + min(np.sqrt(2.0) * lo, 1.0))


@granulex.register("granulex.walls")
class HemisphereLatticeWall(DerivedBumpyWall):
    geometry: ClassVar = SquareLatticeHemispheres()
    name: ClassVar[str] = "hemisphere_lattice"


def test_derived_kernels_are_the_sphere_results_at_the_averaged_bumpiness():
    wall = HemisphereLatticeWall(1.0, 0.0, 0.9)
    s = wall.sin_theta
    assert s == pytest.approx(0.5 * (0.5 + np.sqrt(2) / 2))
    c = np.sqrt(1 - s**2)
    # small slip: S/N = √(2/π)(2/3)(2/(1 + cos θ) − cos θ) v/√T, as (2.24)
    slope = np.sqrt(2 / np.pi) * 2 / 3 * (2 / (1 + c) - c)
    assert wall.stress_ratio(1e-4, 1.0) / 1e-4 == pytest.approx(slope, rel=1e-6)
    # zero slip: Q/(N√T) = −√(2/π)(2/(1 + cos θ))(1 − e_w), (2.25) with the √(2/π) of the note
    assert wall.energy_flux(0.0, 1.0) == pytest.approx(-np.sqrt(2 / np.pi) * 2 / (1 + c) * 0.1)
    # N grows with slip as 1 + ¼ sin²θ v²/T
    assert wall.normal_stress_factor(2.0, 1.0) / wall.normal_stress_factor(0.0, 1.0) == pytest.approx(1 + s**2)


def test_the_new_wall_type_is_used_by_name_in_a_scene(couette_dict):
    for name in ("bottom", "top"):
        couette_dict["walls"][name].update(type="hemisphere_lattice")
        for key in ("friction", "tangential_restitution"):
            couette_dict["walls"][name].pop(key)
    sol = granulex.solve(scene_from(couette_dict), n=32)
    assert sol.walls[0]["type"] == "hemisphere_lattice"
    assert sol.residual <= 1e-10 and sol.budget_closure < 1e-8
    assert sol.wall("top")["stress_ratio"] == pytest.approx(
        HemisphereLatticeWall(1.0, 0.0, 0.9).stress_ratio(-sol.wall("top")["slip_over_U"] / sol.sqrtT_over_U[-1], 1.0))

"""Warm starts between grids (FV1DModel.interpolate): the cubic prolongation starts Newton
closer to the finer grid's solution than linear interpolation, falls back to linear where
the cubic is not an admissible state, and leaves the converged solution where it was."""

import numpy as np
import pytest

import granulex
from granulex.io.convert import problem_from_scene
from granulex.models.single_1d import SingleSpecies1D
from granulex.solvers.driver import solve_problem


def _linear(fine, coarse, z_coarse):
    return fine.pack(*(np.interp(fine.x, coarse.x, f) for f in coarse.unpack(z_coarse)))


@pytest.mark.parametrize("name", ["couette_fig3_5", "symmetric_couette", "gas_fig4_5"])
def test_the_cubic_prolongation_starts_newton_closer_than_linear(name):
    problem = problem_from_scene(granulex.load_scene(name))
    coarse, z_coarse, _, _ = solve_problem(problem, 32)
    fine = type(coarse)(problem, 64)
    cubic = fine.interpolate(z_coarse, coarse)
    assert np.max(np.abs(fine.residual(cubic))) < 0.25 * np.max(np.abs(fine.residual(_linear(fine, coarse, z_coarse))))


def test_an_inadmissible_cubic_falls_back_to_linear_interpolation():
    class Fussy(SingleSpecies1D):
        def admissible(self, z):
            return False

    problem = problem_from_scene(granulex.load_scene("couette_fig3_5"))
    coarse, z_coarse, _, _ = solve_problem(problem, 32)
    fine = Fussy(problem, 64)
    assert np.array_equal(fine.interpolate(z_coarse, coarse), _linear(fine, coarse, z_coarse))


def test_the_start_does_not_move_the_converged_solution():
    problem = problem_from_scene(granulex.load_scene("couette_fig3_5"))
    coarse, z_coarse, _, _ = solve_problem(problem, 32)
    fine, z_cubic, _, _ = solve_problem(problem, 64, guess=(z_coarse, coarse))
    _, z_fresh, _, _ = solve_problem(problem, 64)
    assert np.max(np.abs(z_cubic - z_fresh)) < 1e-9

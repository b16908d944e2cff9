"""The binary mixture's start (granulex.mixture.model, docs/mixtures.md): Newton directly from
the single-species equivalent's solution, the segregation-and-load homotopy as the fallback,
and the cubic prolongation between grids. The start must not change the solution."""

import numpy as np
import pytest

import granulex
from granulex.io.convert import problem_from_scene
from granulex.mixture.model import BinaryMixture1D
from granulex.models.fv_ops import cubic_interpolation
from granulex.solvers.driver import model_class, solve_problem
from tests.conftest import example_dict, scene_from

DIRECT = "Newton from the solution of the single-species equivalent"
FALLBACK = "the model's homotopies (segregation_and_load) from its plain guess"


def scene(base, theory=None, points=32, **flow):
    d = example_dict(base)
    if theory:
        d["closures"]["mixture_theory"] = theory
    d["flow"].update(flow)
    d["solver"]["points"] = points
    return scene_from(d)


def fields(sol):
    return np.concatenate([sol.u_over_U, sol.sqrtT_over_U, sol.nu])


def homotopy_only(monkeypatch):
    """The model as it was before the direct start: the homotopy from a uniform mixture."""
    monkeypatch.setattr(BinaryMixture1D, "direct_start", lambda self: None)


# a strongly segregating channel (the mass ratio of Fig. 3.8), a stratifying load, the
# simplified theory, and the annulus of Fig. 3.12 (side walls, the centripetal load u²/r)
SCENES = [("binary_fig3_8", None, {}), ("binary_fig3_8", None, {"gravity_number": 0.005}),
          ("binary_fig3_8", "arnarson_jenkins", {}), ("binary_fig3_12", None, {})]


@pytest.mark.parametrize("base,theory,flow", SCENES)
def test_the_direct_start_lands_on_the_homotopy_solution(base, theory, flow, monkeypatch):
    direct = granulex.solve(scene(base, theory, **flow))
    assert direct.provenance["first_guess"].startswith(DIRECT)
    with monkeypatch.context() as m:
        homotopy_only(m)
        reference = granulex.solve(scene(base, theory, **flow))
    assert "first_guess" not in reference.provenance
    assert direct.n == reference.n
    assert np.max(np.abs(fields(direct) - fields(reference))) <= 1e-10
    assert direct.error == pytest.approx(reference.error, rel=1e-6)


def test_the_extrapolated_fig3_8_solution_does_not_depend_on_the_start(monkeypatch):
    """The bench's case: n = 48, Richardson-extrapolated (grids 12, 24, 48)."""
    direct = granulex.solve(scene("binary_fig3_8", points=48), extrapolate=True)
    with monkeypatch.context() as m:
        homotopy_only(m)
        reference = granulex.solve(scene("binary_fig3_8", points=48), extrapolate=True)
    assert np.max(np.abs(fields(direct) - fields(reference))) <= 1e-10
    assert direct.error == pytest.approx(reference.error, rel=1e-6)


def test_a_failed_direct_start_falls_back_to_the_homotopy_and_says_why(monkeypatch):
    direct = granulex.solve(scene("binary_fig3_8"))

    def packed_guess(self, single, z):  # a seed beyond random close packing: no finite residual
        guess = self.unpack(self.initial_guess())
        return self.pack(*guess[:2], *(np.full_like(g, np.log(0.7)) for g in guess[2:4]), *guess[4:])

    monkeypatch.setattr(BinaryMixture1D, "_guess_from_equivalent", packed_guess)
    fallback = granulex.solve(scene("binary_fig3_8"))
    start = fallback.provenance["first_guess"]
    assert start.startswith(FALLBACK) and "non-finite residual" in start
    assert "first_guess" not in str(fallback.continuation_path)  # provenance, not a continuation step
    assert np.max(np.abs(fields(direct) - fields(fallback))) <= 1e-10


def test_a_load_that_packs_the_bottom_still_names_the_cause_after_the_direct_start_fails():
    with pytest.raises(granulex.ConvergenceError, match="packs the mixture") as err:
        granulex.solve(scene("binary_fig3_8", gravity_number=0.02))
    assert "near random close packing" in err.value.hint


@pytest.mark.parametrize("base,theory,flow", SCENES)
def test_the_seeded_guess_keeps_each_species_mean_and_is_closer_than_a_uniform_mixture(base, theory, flow):
    problem = problem_from_scene(scene(base, theory, **flow))
    model = BinaryMixture1D(problem, 32)
    start = model.direct_start()
    assert not start.problem.parts and "transport" in start.problem.closures
    seeding, z_single, _, _ = solve_problem(start.problem, model.grid, model_cls=model_class(start.model))
    seeded = model.initial_guess((seeding, z_single))
    *_, I_A, I_B = model.unpack(seeded)
    assert I_A[-1] == pytest.approx(model.nu_bar_species["A"], rel=1e-12)  # (3.55), species A by its constant
    assert I_B[-1] == pytest.approx(model.nu_bar_species["B"], rel=1e-9)  # B: ν_B = ν − ν_A of the seed's ν
    uniform = model.initial_guess()
    assert np.max(np.abs(model.residual(seeded))) < 0.2 * np.max(np.abs(model.residual(uniform)))
    if not flow:  # without a transverse load (which the single species does not feel) it is near the solution
        _, z, _, _ = solve_problem(problem, model.grid, model_cls=BinaryMixture1D)
        rms = lambda guess: np.sqrt(np.mean((guess - z) ** 2))  # noqa: E731
        assert rms(seeded) < 0.2 * rms(uniform)


# ------------------------------------------------------------------ cubic prolongation
def test_cubic_interpolation_is_exact_for_cubics_and_fourth_order():
    x = np.linspace(0.0, 2.0, 9)
    x_new = np.linspace(0.0, 2.0, 17)
    for p in range(4):
        assert np.allclose(cubic_interpolation(x_new, x, x**p), x_new**p, atol=1e-13)
    errors = []
    for n in (8, 16, 32):
        x = np.linspace(0.0, 2.0, n + 1)
        x_new = np.linspace(0.0, 2.0, 2 * n + 1)
        errors.append(np.max(np.abs(cubic_interpolation(x_new, x, np.sin(3 * x)) - np.sin(3 * x_new))))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 3.7)
    two = np.array([0.0, 1.0])  # too few nodes for a cubic: linear
    assert np.allclose(cubic_interpolation(np.array([0.25, 0.5]), two, np.array([1.0, 3.0])), [1.5, 2.0])


def test_the_finer_grid_starts_closer_to_its_solution_than_after_linear_interpolation():
    problem = problem_from_scene(scene("binary_fig3_8"))
    coarse, z_coarse, _, _ = solve_problem(problem, 16, model_cls=BinaryMixture1D)
    fine = BinaryMixture1D(problem, 32)
    cubic = fine.interpolate(z_coarse, coarse)
    linear = fine.pack(*(np.interp(fine.x, coarse.x, f) for f in coarse.unpack(z_coarse)))
    assert np.max(np.abs(fine.residual(cubic))) < 0.1 * np.max(np.abs(fine.residual(linear)))

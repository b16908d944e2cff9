"""The compiled kernels of the 1-D model (granulex.models.compiled): the same residual and the
exact Jacobian of the Python residual with complex steps, for every bundled closure, wall
kind and effect; their band solver; and the visible fall-back for what has no compiled form."""

import numpy as np
import pytest

import granulex
from granulex.core.numerics import COMPLEX_STEP
from granulex.io.convert import problem_from_scene
from granulex.models import compiled
from granulex.models.fv1d import FV1DModel
from granulex.models.single_1d import SingleSpecies1D
from granulex.physics.boundaries import compiled_form_of
from tests.conftest import example_dict, scene_from

native = compiled.native
if native is None:
    pytest.skip(f"no compiled kernels: {compiled.NATIVE_MISSING}", allow_module_level=True)


def _variants():
    """Scenes that together use every closure, wall kind and dry effect the kernels hold."""
    out = {name: example_dict(name) for name in ("symmetric_couette", "rectilinear_fig3_2", "couette_fig3_5",
                                                 "body_force_fig3_4")}
    spheres = example_dict("symmetric_couette")
    for wall in spheres["walls"].values():
        wall["type"] = "bumpy_spheres"
        for key in ("friction", "tangential_restitution"):
            wall.pop(key)
    out["sphere walls"] = spheres
    flat = example_dict("rectilinear_fig3_2")
    flat["walls"]["bottom"] = {"type": "flat", "restitution": 0.9, "friction": 0.3, "velocity": "0 m/s"}
    flat["walls"]["top"].update(superposition="stresses")
    out["flat bottom, stresses rule"] = flat
    smooth = example_dict("symmetric_couette")
    smooth["walls"]["top"] = {"type": "bumpy_frictionless", "bump_diameter": "2 mm", "restitution": 0.9,
                              "velocity": "0.5 m/s"}
    smooth["walls"]["bottom"] = {"type": "flat", "restitution": 0.95, "velocity": "-0.5 m/s"}
    out["frictionless walls"] = smooth
    for rd in ("carnahan_starling", "lun_savage", "ma_ahmadi"):
        d = example_dict("couette_fig3_5")
        d.setdefault("closures", {})["radial_distribution"] = rd
        out[rd] = d
    return out


VARIANTS = _variants()


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_compiled_residual_and_jacobian_are_those_of_the_python_residual(name):
    model = SingleSpecies1D(problem_from_scene(scene_from(VARIANTS[name])), 24)
    assert model.kernel is not None, model.kernel_fallback
    rng = np.random.default_rng(1)
    z = model.initial_guess()
    z = z + 0.05 * rng.standard_normal(z.size) * np.abs(z).mean()  # away from any symmetry
    kernel, model.kernel = model.kernel, None
    R_python, J_python = model.residual(z), FV1DModel.jacobian(model, z)
    model.kernel = kernel
    R, J = model.residual(z), model.jacobian(z)
    assert np.max(np.abs(R - R_python)) <= 1e-13 * np.max(np.abs(R_python))
    assert np.max(np.abs(J - J_python)) <= 1e-11 * np.max(np.abs(J_python))
    # and the node quantities and the energy budget by effect
    s = model.state(z)
    kernel, model.kernel = model.kernel, None
    s_python = model.state(z)
    budget = model.residual(z, parts=True)[2]
    model.kernel = kernel
    assert np.allclose(s.nu, s_python.nu, rtol=1e-13, atol=0)
    terms = model.budget_terms(z)
    assert sum(terms.values()) == pytest.approx(sum(budget.values()), rel=1e-12, abs=1e-15)


WALLS = {  # a wall of every compiled kind, by its (name, parameters)
    "bumpy_cylinders": ("bumpy_frictionless", {"bump_diameter": "3 mm", "bump_gap": "0.5 mm", "restitution": 0.9}),
    "bumpy_spheres": ("bumpy_spheres", {"bump_diameter": "3 mm", "bump_gap": "0.5 mm", "restitution": 0.9}),
    "flat": ("flat", {"restitution": 0.9, "friction": 0.25, "tangential_restitution": 0.3}),
    "flat_frictionless": ("flat", {"restitution": 0.8}),
    "bumpy_cylinders_friction_stress_ratios": ("bumpy", {"bump_diameter": "2 mm", "restitution": 0.95,
                                                         "friction": 0.2, "tangential_restitution": 0.4}),
    "bumpy_cylinders_friction_stresses": ("bumpy", {"bump_diameter": "2 mm", "restitution": 0.95, "friction": 0.2,
                                                    "tangential_restitution": 0.4, "superposition": "stresses"}),
}


@pytest.mark.parametrize("kind", sorted(WALLS))
def test_compiled_wall_kernels_are_the_walls_with_their_derivatives(kind):
    from granulex.core import registry
    from granulex.physics.phases import SolidPhase

    name, table = WALLS[kind]
    particles = SolidPhase.from_table({"diameter": "2 mm", "density": "1.19 g/cm^3", "restitution": 0.95},
                                      "particles")
    wall = registry.resolve("granulex.walls", name).from_table(table, "walls.test", particles)
    form = compiled_form_of(wall)
    assert form[0] == kind
    index, count = compiled.tables.WALLS[kind]
    params = np.zeros(compiled.N_WALL_PARAMETERS)
    params[:count] = form[1]
    h = COMPLEX_STEP
    for w in (0.3, 1.0, 2.2):
        for v in np.linspace(-6, 6, 49) * w:
            SN, SN_v, SN_w, Q, Q_v, Q_w = native.wall(index, v, w, params)
            assert SN == pytest.approx(float(wall.stress_ratio(v, w)), rel=1e-13, abs=1e-15)
            assert Q == pytest.approx(float(wall.energy_flux(v, w)), rel=1e-13, abs=1e-15)
            for value, dv, dw in ((wall.stress_ratio, SN_v, SN_w), (wall.energy_flux, Q_v, Q_w)):
                assert dv == pytest.approx(np.imag(value(v + 1j * h, w)) / h, rel=1e-11, abs=1e-13)
                assert dw == pytest.approx(np.imag(value(v, w + 1j * h)) / h, rel=1e-11, abs=1e-13)


def test_compiled_closures_and_the_equation_of_state_are_the_closures():
    from granulex.core import registry

    for (rd_name, tr_name), index in compiled.tables.CLOSURES.items():
        rd = next(c for c in registry.load_all("granulex.closures") if compiled.qualified_name(c) == rd_name)()
        tr = next(c for c in registry.load_all("granulex.closures") if compiled.qualified_name(c) == tr_name)()
        for nu in np.linspace(0.01, 0.995 * rd.nu_max, 40):
            G, G_nu, Pt, Pt_nu, eta, eta_nu, kappa, kappa_nu, inverse = native.closure(index, nu)
            assert G == pytest.approx(rd.G(nu), rel=1e-13)
            assert Pt == pytest.approx(tr.pressure(nu, rd.G(nu)), rel=1e-13)
            assert eta == pytest.approx(tr.viscosity(nu, rd.G(nu)), rel=1e-13)
            assert kappa == pytest.approx(tr.conductivity(nu, rd.G(nu)), rel=1e-13)
            step = nu + 1j * COMPLEX_STEP
            assert Pt_nu == pytest.approx(np.imag(tr.pressure(step, rd.G(step))) / COMPLEX_STEP, rel=1e-11)
            assert G_nu == pytest.approx(np.imag(rd.G(step)) / COMPLEX_STEP, rel=1e-11)
            assert inverse == pytest.approx(nu, rel=1e-12)  # the inversion of (3.6) in C


def test_band_solver_solves_banded_systems_and_says_when_they_are_singular():
    rng = np.random.default_rng(3)
    N, band = 60, 7
    A = np.zeros((N, N))
    for k in range(-band, band + 1):
        A += np.diag(rng.standard_normal(N - abs(k)), k)
    ab = np.zeros((2 * band + 1, N))
    for i in range(N):
        for j in range(max(0, i - band), min(N, i + band + 1)):
            ab[band + i - j, j] = A[i, j]
    b = rng.standard_normal(N)
    assert np.allclose(compiled.band_solver(ab, band)(b), np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)
    ab[:, 10] = 0.0  # a zero column
    with pytest.raises(np.linalg.LinAlgError):
        compiled.band_solver(ab, band)(b)


def test_the_kernel_evaluates_only_the_problem_s_effects():
    """Absent effects are never evaluated: the kernel's plan holds the problem's effects only,
    and side-wall contacts only with the side-wall effect."""
    for name, expected_side in (("symmetric_couette", 0), ("rectilinear_fig3_2", 2)):
        model = SingleSpecies1D(problem_from_scene(scene_from(example_dict(name))), 16)
        ints, _, n_effects = compiled.kernel_parameters(model)
        expected = [compiled.tables.EFFECTS[(compiled.qualified_name(e), compiled.qualified_name(model.problem.transport))][0]
                    for e in model.effects]
        assert list(ints[-n_effects:]) == expected and n_effects == len(model.effects)
        assert ints[3] == expected_side  # the number of side walls the kernel evaluates


def test_what_has_no_compiled_form_falls_back_visibly_to_the_python_residual(monkeypatch):
    from granulex.core import registry
    from granulex.physics.closures import RadialDistribution

    class MyG0(RadialDistribution):  # a user's closure: Carnahan-Starling written anew
        name = "test_cs_copy"
        nu_max = 0.999

        def g0(self, nu):
            return (2.0 - nu) / (2.0 * (1.0 - nu) ** 3)

    registry.names("granulex.closures")  # the installed ones first, then this one for the test only
    monkeypatch.setitem(registry._registered["granulex.closures"], "test_cs_copy", MyG0)

    d = example_dict("symmetric_couette")
    base = granulex.solve(scene_from(d), n=32)
    d.setdefault("closures", {})["radial_distribution"] = "carnahan_starling"
    compiled_cs = granulex.solve(scene_from(d), n=32)
    d["closures"]["radial_distribution"] = "test_cs_copy"
    user = granulex.solve(scene_from(d), n=32)
    assert "compiled kernels" in compiled_cs.provenance["method"]
    assert "complex-step Jacobian" in user.provenance["method"] and "MyG0" in user.provenance["method"]
    assert np.max(np.abs(user.u_over_U - compiled_cs.u_over_U)) <= 1e-10
    assert np.max(np.abs(user.nu - compiled_cs.nu)) <= 1e-10
    # the environment switch, for a run that wants the Python path
    monkeypatch.setenv(compiled.ENVIRONMENT, "python")
    forced = granulex.solve("symmetric_couette", n=32)
    assert "GRANULEX_KERNELS=python" in forced.provenance["method"]
    assert np.max(np.abs(forced.sqrtT_over_U - base.sqrtT_over_U)) <= 1e-10


def test_a_wall_subclass_that_changes_the_fluxes_loses_the_compiled_form():
    from granulex.geometries.walls import FlatFrictionalWall

    class Stickier(FlatFrictionalWall):
        def stress_ratio(self, v, w):
            return 1.1 * super().stress_ratio(v, w)

    class Renamed(FlatFrictionalWall):  # same physics: keeps it
        name = "renamed_flat"

    assert compiled_form_of(FlatFrictionalWall(0.9, 0.2, 0.3))[0] == "flat"
    assert compiled_form_of(Stickier(0.9, 0.2, 0.3)) is None
    assert compiled_form_of(Renamed(0.9, 0.2, 0.3))[0] == "flat"


def test_a_gas_scene_says_why_it_uses_the_python_residual():
    sol = granulex.solve("gas_fig4_5", n=16)
    assert "complex-step Jacobian" in sol.provenance["method"] and "u_g" in sol.provenance["method"]


def test_a_build_from_other_kernel_sources_is_not_used(monkeypatch):
    """A checkout whose generated kernels changed since the extension was built falls back."""
    monkeypatch.setattr(compiled, "_sources_digest", lambda: "0" * 64)
    module, why = compiled._load_native()
    assert module is None and "built from other kernel sources" in why
    monkeypatch.undo()
    assert compiled._load_native()[0] is not None


@pytest.mark.parametrize("name", ["couette_fig3_5", "rectilinear_fig3_2", "body_force_fig3_4"])
def test_on_a_grid_fitted_to_kinks_the_compiled_residual_is_still_the_python_one(name):
    """Non-uniform intervals (a grid with nodes on kinks, granulex.models.fv1d.FV1DModel.fitted_to):
    every face, interval and control volume has its own width in both kernels."""
    pb = problem_from_scene(scene_from(VARIANTS[name]))
    cls = SingleSpecies1D.fitted_to((0.113 * pb.H, 0.52 * pb.H, 0.53 * pb.H), (3, 10, 1, 10))
    model = cls(pb, 48)
    assert model.kernel is not None and np.ptp(np.diff(model.x)) > 0.3 * pb.H / 48
    rng = np.random.default_rng(2)
    z = model.initial_guess()
    z = z + 0.05 * rng.standard_normal(z.size) * np.abs(z).mean()
    kernel, model.kernel = model.kernel, None
    R_python, J_python = model.residual(z), FV1DModel.jacobian(model, z)
    budget = model.residual(z, parts=True)[2]
    model.kernel = kernel
    R, J = model.residual(z), model.jacobian(z)
    assert np.max(np.abs(R - R_python)) <= 1e-13 * np.max(np.abs(R_python))
    assert np.max(np.abs(J - J_python)) <= 1e-11 * np.max(np.abs(J_python))
    assert sum(model.budget_terms(z).values()) == pytest.approx(sum(budget.values()), rel=1e-12, abs=1e-15)

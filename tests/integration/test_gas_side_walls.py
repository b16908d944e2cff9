"""Gas-particle flows with side walls (§4.2.4): the 2-D cross section (4.30)-(4.37) and the
depth-averaged integral form (4.38)-(4.41) with the side-wall gas gradient model (4.43)-(4.50)."""

import warnings

import numpy as np
import pytest

import granulex
from granulex.models.cross_section import CrossSectionModel
from granulex.core.errors import ClosureValidityWarning
from granulex.gas import cross_section as gas_2d
from granulex.gas import effects as gas_effects
from granulex.io.convert import problem_from_scene
from granulex.physics.dry_effects import SideWalls
from granulex.physics.effects import registered_effects
from granulex.solvers.driver import first_guess, solve_problem
from granulex.solvers.newton import newton
from tests.conftest import example_dict, scene_from

GAS_EFFECTS = ["gas_momentum", "drag", "viscous_dissipation", "relative_motion_production", "gas_viscous_stress"]
AIR = {"preset": "air", "pressure": "1 atm", "temperature": "293.15 K"}


def problem(d):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClosureValidityWarning)
        return problem_from_scene(scene_from(d))


def solve_both(pb, n1=128, n2=(64, 64)):
    """The integral form on n1 intervals and the 2-D solution started from it."""
    m1, z1, _, _ = solve_problem(pb, n1)
    m2 = CrossSectionModel(pb, *n2)
    z2, _ = newton(m2, m2.initial_guess((m1, z1)), 1e-10, 60)
    return (m1, z1), (m2, z2)


def differences(one, two):
    """max |2-D side-wall average − integral form| of u, √T, ν, u_g at the nodes off the bumpy
    walls (on them the 2-D average of u_g includes the side walls' no-slip values)."""
    (m1, z1), (m2, z2) = one, two
    f1, f2 = m1.fields(z1), m2.fields(z2)
    inner = slice(1, -1)
    return {k: float(np.max(np.abs(m2.depth_average(f2[k])[inner] - np.interp(m2.y, m1.x, f1[k])[inner])))
            for k in ("u", "w", "nu", "u_g")}


@pytest.fixture(scope="module")
def fig4_13():
    pb = problem(example_dict("gas_fig4_13"))
    return pb, *solve_both(pb)


@pytest.fixture(scope="module")
def fig4_12():
    pb = problem(example_dict("gas_fig4_12"))
    return pb, *solve_both(pb)


# --------------------------------------------------------------------------- examples
@pytest.mark.parametrize("name, St_prime, R_tau, e", [("gas_fig4_12", 30.0, 0.0, 1.0), ("gas_fig4_13", 100.0, 0.2, 0.9)])
def test_bundled_side_wall_examples_realise_the_captions(name, St_prime, R_tau, e):
    pb = problem(example_dict(name))
    assert pb.H == pytest.approx(11.0, rel=1e-5) and pb.W == pytest.approx(11.0, rel=1e-5)
    gas = pb.part("gas")
    assert gas.St_prime(pb.H) == pytest.approx(St_prime, rel=1e-4) and gas.Re_prime(pb.H) == pytest.approx(0.1, rel=1e-4)
    assert gas.eps_m == pytest.approx(0.01, rel=1e-4) and gas.R_tau == pytest.approx(R_tau, rel=1e-4, abs=0)
    assert pb.nu_bar == 0.3 and pb.e == e and pb.wall_speeds == pytest.approx((-0.5, 0.5), rel=1e-5)
    for wall in pb.side_walls:
        assert (wall.restitution, wall.friction, wall.tangential_restitution) == (1.0, 0.1, 0.4)
    assert {"side_walls", "gas_momentum", "gas_viscous_stress"} <= set(pb.active_effects)


# --------------------------------------------------------------------------- 2-D vs integral form
def test_integral_form_matches_the_side_wall_average_of_the_2d_solution(fig4_13):
    # Fig. 4.13 (St' = 100, R_τ = 0.2): "almost identical" solid velocity, fluctuation velocity and
    # volume fraction, gas velocity "only slightly different". Measured (1-D n = 128, 2-D 64 × 64):
    # |Δu_s| = 0.0085 (1.7 % of its range), |Δw| = 0.0037 (1.3 %), |Δν| = 0.0029, |Δu_g| = 0.134
    # (2.4 % of its range 5.45 U); grid-converged (n = 256, 128 × 128): 0.0076, 0.0033, 0.0030, 0.130
    pb, one, two = fig4_13
    d = differences(one, two)
    assert d["u"] < 0.012 and d["w"] < 0.005 and d["nu"] < 0.004
    ug = two[0].fields(two[1])["u_g"]
    assert d["u_g"] < 0.04 * np.ptp(ug)
    assert np.max(ug) > 4.0  # the pressure gradient drives the gas well past the walls' speed


def test_integral_form_matches_the_2d_solution_of_fig4_12(fig4_12):
    # no pressure gradient, elastic grains. Measured: |Δu_s| = 0.0037, |Δw| = 0.0070 (5 % of w;
    # the dry depth average of this channel with e = 0.9 differs by 0.002), |Δν| = 0.0014,
    # |Δu_g| = 0.0058 (grid-converged: 0.0037, 0.0070, 0.0015, 0.0055)
    pb, one, two = fig4_12
    d = differences(one, two)
    assert d["u"] < 0.006 and d["w"] < 0.009 and d["nu"] < 0.003 and d["u_g"] < 0.008


def test_cross_section_with_gas_structure(fig4_12):
    # Fig. 4.12: symmetric in z, (anti)symmetric about y = H/2; no slip on all four walls; the
    # gas and the grains move together except near the walls
    pb, _, (m, z) = fig4_12
    f = m.fields(z)
    u, w, ug = f["u"], f["w"], f["u_g"]
    for g in (u, w, ug, f["nu"]):
        assert np.max(np.abs(g - g[:, ::-1])) < 1e-10
    assert np.max(np.abs(u + u[::-1])) < 1e-10 and np.max(np.abs(ug + ug[::-1])) < 1e-10
    assert np.max(np.abs(w - w[::-1])) < 1e-10
    assert np.max(np.abs(ug[1:-1, [0, -1]])) < 1e-14 and np.max(np.abs(ug[0, 1:-1] - pb.wall_speeds[0])) < 1e-14
    core = (slice(m.ny // 4, 3 * m.ny // 4 + 1), slice(m.nz // 4, 3 * m.nz // 4 + 1))
    assert np.max(np.abs(ug - u)[core]) < 0.01 and np.max(np.abs(ug - u)[0]) > 0.1
    assert np.ptp(u[-1]) > 0.05 and np.ptp(w[m.ny // 2]) > 0.002  # not flat from side wall to side wall


# --------------------------------------------------------------------------- limits
def test_large_stokes_number_recovers_the_dry_side_wall_solution():
    dry_pb = problem_from_scene(granulex.load_scene("rectilinear_fig3_2"))
    m0, z0, _, _ = solve_problem(dry_pb, 64)
    dry = m0.fields(z0)
    diffs = []
    for k in (1, 100, 10000):
        d = example_dict("rectilinear_fig3_2")
        d["gas"] = {"viscosity": f"{1.8e-5 / k} Pa*s", "density": f"{1.2 / k} kg/m^3", "pressure": "1 atm"}
        pb = problem(d)
        m, z, _, _ = solve_problem(pb, 64)
        f = m.fields(z)
        diffs.append(max(np.max(np.abs(f[key] - dry[key])) for key in ("u", "w", "nu")))
    assert diffs[0] > 1e-3 and diffs[1] < diffs[0] / 50 and diffs[2] < 1e-5, diffs
    # the 2-D model too
    m2d = CrossSectionModel(dry_pb, 8, 16)
    zd, _ = newton(m2d, m2d.initial_guess((m0, z0)), 1e-10, 60)
    m2g = CrossSectionModel(pb, 8, 16)
    zg, _ = newton(m2g, m2g.initial_guess((m, z)), 1e-10, 60)
    fd, fg = m2d.fields(zd), m2g.fields(zg)
    assert max(np.max(np.abs(fd[key] - fg[key])) for key in ("u", "w", "nu")) < 1e-5


def test_excluding_every_gas_effect_takes_the_dry_code_path(monkeypatch):
    dry_pb = problem_from_scene(granulex.load_scene("rectilinear_fig3_2"))
    d = example_dict("rectilinear_fig3_2")
    d["gas"] = dict(AIR, pressure_gradient="-30 Pa/m")
    d["effects"] = {"exclude": GAS_EFFECTS + ["gas_pressure_gradient"]}
    pb = problem(d)

    def forbidden(*args, **kwargs):
        raise AssertionError("a gas effect was evaluated with every gas effect excluded")

    for cls in registered_effects():
        if issubclass(cls, gas_effects.GasEffect):
            for method in ("momentum", "energy", "extra_sources", "momentum_flux", "equation", "report"):
                monkeypatch.setattr(cls, method, forbidden)
    monkeypatch.setattr(gas_effects, "_side_wall_gas_gradient", forbidden)
    monkeypatch.setattr(gas_2d, "assembly", forbidden)
    assert pb.active_effects == dry_pb.active_effects
    (ma, za), (mb, zb) = (solve_problem(p, 64)[:2] for p in (pb, dry_pb))
    assert ma.nf == mb.nf and np.max(np.abs(za - zb)) < 1e-10
    ca, cb = CrossSectionModel(pb, 8, 16), CrossSectionModel(dry_pb, 8, 16)
    assert ca.nf == cb.nf == 2 and ca.active_effects == cb.active_effects
    za2, _ = newton(ca, ca.initial_guess((ma, za)), 1e-10, 60)
    zb2, _ = newton(cb, cb.initial_guess((mb, zb)), 1e-10, 60)
    assert np.max(np.abs(za2 - zb2)) < 1e-10


# --------------------------------------------------------------------------- budgets, Jacobian
def test_budgets_close_in_the_integral_form(fig4_13):
    pb, (m, z), _ = fig4_13
    _, s, budget = m.residual(z, parts=True)
    b = np.array(list(budget.values()))
    assert abs(b.sum()) / np.abs(b).sum() < 1e-10
    assert budget["side_wall_gas_stress_production"] > 0
    # solid + gas momentum: the bumpy walls' shear stresses (collisional, gas-on-solid, gas) and
    # the side walls' (grains' friction (3.27) and the gas gradient model (4.47)) balance H dP_g/dx
    on_solid = gas_effects._gas_on_solid_at_walls(s)
    gas = gas_effects.gas_wall_stress(s)
    total = [np.real(s.tau_wall[i] + on_solid[i] + gas[i]) for i in range(2)]
    side = sum(SideWalls().tractions(s)) / pb.W + gas_effects._gas(s).side.force
    force = pb.H * pb.part("gas").dpg_dx(pb.H)
    assert total[1] - total[0] + np.sum(m.volume * np.real(side)) == pytest.approx(force, rel=1e-10)
    assert abs(np.sum(m.volume * np.real(gas_effects._gas(s).side.force))) > 0.01 * abs(force)  # and the walls matter


def test_budgets_close_in_the_cross_section(fig4_13):
    pb, _, (m, z) = fig4_13
    _, s, budget = m.residual(z, parts=True)
    b = np.array(list(budget.values()))
    assert abs(b.sum()) / np.abs(b).sum() < 1e-10
    assert np.sum(m.area * np.real(s.nu)) / (pb.H * pb.W) == pytest.approx(pb.nu_bar, abs=1e-12)
    # Σ of the boundary fluxes (grains' tractions, gas-on-solid and gas reactions) = H W dP_g/dx
    tb, tt, tr, tf = s.tau_boundary
    solid = np.sum(-tb * m.Lz) + np.sum(tt * m.Lz) + np.sum(-tr * m.Ly) + np.sum(tf * m.Ly)
    gas = gas_2d.assembly(s)
    total = solid + np.sum(gas.boundary_flux) + np.sum(gas.on_solid_boundary_flux)
    assert np.real(total) == pytest.approx(pb.H * pb.W * pb.part("gas").dpg_dx(pb.H), rel=1e-9)


def test_cross_section_jacobian_with_gas_is_exact():
    pb = problem(example_dict("gas_fig4_13"))
    m = CrossSectionModel(pb, 8, 10)
    assert m.field_names == ("u", "lnT", "u_g")
    z0 = first_guess(m)
    d = np.random.default_rng(2).standard_normal(z0.size) * 1e-6
    fd = (m.residual(z0 + d) - m.residual(z0 - d)) / 2
    assert np.max(np.abs(m.jacobian(z0) @ d - fd)) < 1e-12

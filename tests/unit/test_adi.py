"""The Appendix C.3 ADI line iteration (granulex.baselines.adi) against the production 2-D
cross-section model (granulex.solve(..., model="cross_section")).

Both discretise (3.18)-(3.23) to second order on the same node grid, with different
stencils (central differences with virtual nodes vs. vertex-centred finite volumes), so
they must agree to within their discretisation errors. The measure is the side-wall
(depth) average of u/U, √T/U and ν at the common y-nodes: ADI (16, 40) against production
(64, 160), and the ADI error as the grid doubles against the Richardson-extrapolated
production solution (4 f(64, 160) − f(32, 80))/3."""

import numpy as np
import pytest

import granulex
from granulex.baselines import tridiagonal_solve
from granulex.baselines.adi import ADIScheme, solve_adi
from granulex.core.errors import ConvergenceError
from granulex.io.convert import problem_from_scene

SCENE = "cross_section_fig3_2"
FIELDS = (("u", "u_over_U"), ("w", "sqrtT_over_U"), ("nu", "nu"))
TOL = 1e-10

_cache = {}


def problem():
    if "pb" not in _cache:
        _cache["pb"] = problem_from_scene(granulex.load_scene(SCENE))
    return _cache["pb"]


def production(grid):
    key = ("prod", grid)
    if key not in _cache:
        _cache[key] = granulex.solve(granulex.load_scene(SCENE), grid=grid, model="cross_section")
    return _cache[key]


def extrapolated_reference():
    """Richardson extrapolation of the production depth averages: (4 f_h − f_2h)/3 at the
    nodes of (32, 80)."""
    if "ref" not in _cache:
        fine, coarse = production((64, 160)), production((32, 80))
        _cache["ref"] = {f: (4.0 * getattr(fine, a)[::2] - getattr(coarse, a)) / 3.0 for f, a in FIELDS}
    return _cache["ref"]


def adi(grid, **kw):
    key = ("adi", grid, tuple(sorted(kw.items())))
    if key not in _cache:
        _cache[key] = solve_adi(problem(), *grid, tol=TOL, **kw)
    return _cache[key]


def depth_average_errors(res, ref_fields, ref_ny):
    k = ref_ny // res.grid[0]
    assert k * res.grid[0] == ref_ny
    avg = res.depth_averaged()
    return {f: float(np.max(np.abs(avg[f] - ref_fields[f][::k]))) for f, _ in FIELDS}


# ------------------------------------------------------------------ the discrete equations
def test_boundary_rows_are_those_printed_in_c32_and_c33():
    pb = problem()
    sch = ADIScheme(pb, 6, 8)
    rng = np.random.default_rng(1)
    shape = (7, 9)
    p, q, r, s = (rng.normal(size=shape) for _ in range(4))
    bc = {"y0": (rng.normal(size=9), rng.normal(size=9)), "y1": (rng.normal(size=9), rng.normal(size=9)),
          "z0": (rng.normal(size=7), rng.normal(size=7)), "z1": (rng.normal(size=7), rng.normal(size=7))}
    cym, cyp, czm, czp, diag, rhs = sch.stencil(p, q, r, s, bc)
    hy, hz = sch.hy, sch.hz
    rho = hy**2 / hz**2
    ay, by = bc["y0"]
    az, bz = bc["z0"]
    # (C.32) at (0, z_i)
    i = 3
    assert diag[0, i] == pytest.approx(-2 * (1 + rho) + hy**2 * r[0, i] - 2 * hy * ay[i] * (1 - hy / 2 * p[0, i]))
    assert (cym[0, i], cyp[0, i]) == (0.0, pytest.approx(2.0))
    assert czm[0, i] == pytest.approx(rho * (1 - hz / 2 * q[0, i]))
    assert czp[0, i] == pytest.approx(rho * (1 + hz / 2 * q[0, i]))
    assert rhs[0, i] == pytest.approx(hy**2 * s[0, i] + 2 * hy * (1 - hy / 2 * p[0, i]) * by[i])
    # (C.33) at the corner (0, 0)
    assert diag[0, 0] == pytest.approx(-2 * (1 + rho) + hy**2 * r[0, 0] - 2 * hy * ay[0] * (1 - hy / 2 * p[0, 0])
                                       - 2 * hy**2 / hz * az[0] * (1 - hz / 2 * q[0, 0]))
    assert (cyp[0, 0], czp[0, 0], czm[0, 0]) == (pytest.approx(2.0), pytest.approx(2 * rho), 0.0)
    assert rhs[0, 0] == pytest.approx(hy**2 * s[0, 0] + 2 * hy * (1 - hy / 2 * p[0, 0]) * by[0]
                                      + 2 * hy**2 / hz * (1 - hz / 2 * q[0, 0]) * bz[0])
    # A_nn and b_n of (C.34) at y = H (with the z-terms of (C.31))
    cy, dy = bc["y1"]
    assert diag[-1, i] == pytest.approx(-2 * (1 + rho) + hy**2 * r[-1, i] + 2 * hy * cy[i] * (1 + hy / 2 * p[-1, i]))
    assert rhs[-1, i] == pytest.approx(hy**2 * s[-1, i] - 2 * hy * (1 + hy / 2 * p[-1, i]) * dy[i])
    # interior (C.31)
    assert diag[3, 4] == pytest.approx(-2 * (1 + rho) + hy**2 * r[3, 4])
    assert cym[3, 4] == pytest.approx(1 - hy / 2 * p[3, 4]) and cyp[3, 4] == pytest.approx(1 + hy / 2 * p[3, 4])


def test_all_lines_at_once_equal_line_by_line_tdma():
    rng = np.random.default_rng(2)
    lines, n = 5, 9
    lower, upper, rhs = rng.normal(size=(lines, n)), rng.normal(size=(lines, n)), rng.normal(size=(lines, n))
    diag = 4.0 + rng.random((lines, n))
    x = ADIScheme._lines(lower, diag, upper, rhs, "lapack")
    for k in range(lines):
        assert np.allclose(x[k], tridiagonal_solve(lower[k], diag[k], upper[k], rhs[k]), rtol=1e-13, atol=1e-13)


# ------------------------------------------------------------------ convergence and agreement
def test_adi_converges_and_agrees_with_production_within_discretisation_error():
    pb = problem()
    res = adi((16, 40))
    assert res.converged and res.message == "converged"
    assert res.extra["relax"] == 1.0  # the plain iteration of C.3: no under-relaxation needed
    # the stopping rule of step [10]: changes of the z half-sweep below ε, first time
    assert max(res.history[-1]) <= TOL < max(res.history[-3])
    assert res.u.shape == res.w.shape == res.nu.shape == (17, 41)
    assert res.y[0] == 0.0 and res.y[-1] == pytest.approx(pb.H)
    assert res.z[0] == pytest.approx(-pb.W / 2) and res.z[-1] == pytest.approx(pb.W / 2)
    for f in ("u", "w", "nu", "P"):
        assert np.all(np.isfinite(getattr(res, f)))
    assert np.ptp(res.P) == 0.0  # one pressure level (3.19)
    mean = float(np.sum(ADIScheme(pb, 16, 40).weight * res.nu))
    assert mean == pytest.approx(pb.nu_bar, abs=1e-13)
    assert res.I[-1] == pytest.approx(pb.nu_bar, abs=1e-13)
    # the fixed point satisfies the full 5-point equations (C.31)-(C.33)
    sch = ADIScheme(pb, 16, 40)
    c = sch.coefficients(res.u, res.w, res.nu, float(res.P[0, 0]))
    for name in ("u", "w"):
        f = getattr(res, name)
        cym, cyp, czm, czp, diag, rhs = sch.stencil(*c[name])
        R = diag * f - rhs
        R[1:] += cym[1:] * f[:-1]
        R[:-1] += cyp[:-1] * f[1:]
        R[:, 1:] += czm[:, 1:] * f[:, :-1]
        R[:, :-1] += czp[:, :-1] * f[:, 1:]
        assert np.max(np.abs(R)) < 1e-8

    ref = production((64, 160))
    err = depth_average_errors(res, {f: getattr(ref, a) for f, a in FIELDS}, 64)
    full = {f: float(np.max(np.abs(getattr(res, f) - ref.fields_2d[k][::4, ::4])))
            for f, k in (("u", "u_over_U_2d"), ("w", "sqrtT_over_U_2d"), ("nu", "nu_2d"))}
    own = production((16, 40)).error_estimate  # the production's Richardson estimate at (16, 40)
    print(f"\nADI (16, 40) vs production (64, 160), side-wall averages: "
          + ", ".join(f"{k} {v:.2e}" for k, v in err.items())
          + "\n  full 2-D fields at the common nodes: " + ", ".join(f"{k} {v:.2e}" for k, v in full.items())
          + "\n  production (16, 40) Richardson estimate: " + ", ".join(f"{k} {v:.2e}" for k, v in own.items())
          + f"\n  {res.iterations} double sweeps, contraction {res.extra['contraction']:.4f}, {res.wall_time_s:.1f} s")
    coarse = adi((8, 20)).depth_averaged()
    fine = res.depth_averaged()
    richardson = {f: float(np.max(np.abs(fine[f][::2] - coarse[f]))) / 3.0 for f in err}
    print("  ADI (16, 40) Richardson estimate from (8, 20): "
          + ", ".join(f"{k} {v:.2e}" for k, v in richardson.items()))
    # measured: u 1.0e-3, w 2.6e-4, ν 9.7e-4 — O(h²) at h_y = H/16: the ADI's own Richardson
    # estimate (u 9.0e-4, w 2.1e-4, ν 7.8e-4) and the size of the production's error at
    # (16, 40) (u 4.7e-4, w 1.5e-4, ν 6.2e-4)
    for f in err:
        assert err[f] < 2.0 * richardson[f]
        assert err[f] < 3.0 * own[f]
    assert max(full.values()) < 2e-3


def test_adi_error_falls_at_second_order():
    ref = extrapolated_reference()
    e8, e16 = (depth_average_errors(adi(g), ref, 32) for g in ((8, 20), (16, 40)))
    for f, _ in FIELDS:
        order = np.log2(e8[f] / e16[f])
        print(f"\n{f}: ADI errors (8, 20) {e8[f]:.2e}, (16, 40) {e16[f]:.2e}, observed order {order:.2f}")
        assert 1.6 < order < 2.6


@pytest.mark.slow
def test_adi_error_falls_at_second_order_to_32_by_80():
    ref = extrapolated_reference()
    errs = [depth_average_errors(adi(g), ref, 32) for g in ((8, 20), (16, 40), (32, 80))]
    for f, _ in FIELDS:
        e = np.array([x[f] for x in errs])
        orders = np.log2(e[:-1] / e[1:])
        print(f"\n{f}: ADI errors {['%.2e' % x for x in e]}, observed orders {np.round(orders, 2)}")
        assert np.all((orders > 1.6) & (orders < 2.6))


def test_a_run_that_cannot_converge_says_so():
    pb = problem()
    short = solve_adi(pb, 8, 20, max_iter=5)
    assert not short.converged and "no convergence in 5 iterations" in short.message
    assert short.iterations == 5 and len(short.history) == 10
    for f in ("u", "w", "nu", "P"):
        assert np.all(np.isfinite(getattr(short, f)))
    with pytest.raises(ConvergenceError):
        solve_adi(pb, 8, 20, max_iter=5, raise_on_failure=True)
    # a converged result as the guess: the stopping rule holds after one double sweep
    again = solve_adi(pb, 8, 20, tol=TOL, guess=adi((8, 20)))
    assert again.converged and again.iterations == 1
    # under-relaxation is accepted (and converges to the same fixed point, more slowly)
    slow = solve_adi(pb, 8, 20, relax=0.5, max_iter=5)
    assert not slow.converged and slow.extra["relax"] == 0.5

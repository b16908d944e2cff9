"""Independent baselines (granulex.baselines) against the production Newton solver.

The thesis's Picard scheme (Appendix C.2) is second order in h on a different stencil from
the production finite volumes, and solve_bvp is a 4th-order collocation with residual
control, so both must reproduce granulex.solve to within their discretisation error."""

import time

import numpy as np
import pytest

import granulex
from granulex.baselines import FirstOrderSystem, solve_bvp_baseline, solve_picard, thomas, tridiagonal_solve
from granulex.core.errors import ConvergenceError
from granulex.io.convert import problem_from_scene

PLANAR = ["rectilinear_fig3_2", "symmetric_couette"]
FIELDS = (("u", "u_over_U"), ("w", "sqrtT_over_U"), ("nu", "nu"))
N_REF = 1024

_cache = {}


def reference(name, n=N_REF):
    """Production solution (cached for the module)."""
    key = (name, n)
    if key not in _cache:
        _cache[key] = granulex.solve(granulex.load_scene(name), n=n)
    return _cache[key]


def problem(name):
    return problem_from_scene(granulex.load_scene(name))


def nodal_errors(res, ref):
    """max |baseline − production| per field at the baseline's nodes (a subset of ref's)."""
    k = ref.n // res.n
    assert k * res.n == ref.n
    return {f: float(np.max(np.abs(getattr(res, f) - getattr(ref, a)[::k]))) for f, a in FIELDS}


# ------------------------------------------------------------------ tridiagonal solves
def test_thomas_agrees_with_lapack_banded_solve():
    rng = np.random.default_rng(0)
    n = 50
    lower, upper = rng.normal(size=n), rng.normal(size=n)
    diag = 4.0 + rng.random(n)
    rhs = rng.normal(size=n)
    A = np.diag(diag) + np.diag(lower[1:], -1) + np.diag(upper[:-1], 1)
    x = np.linalg.solve(A, rhs)
    assert np.allclose(thomas(lower, diag, upper, rhs), x, rtol=1e-12, atol=1e-12)
    assert np.allclose(tridiagonal_solve(lower, diag, upper, rhs), x, rtol=1e-12, atol=1e-12)


def test_picard_with_the_thomas_algorithm_matches_the_lapack_path():
    pb = problem("symmetric_couette")
    a = solve_picard(pb, n=32, tdma="thomas")
    b = solve_picard(pb, n=32, tdma="lapack")
    assert a.converged and b.converged and a.iterations == b.iterations
    for f in ("u", "w", "nu"):
        assert np.allclose(getattr(a, f), getattr(b, f), rtol=0, atol=1e-12)


# ------------------------------------------------------------------ Picard (Appendix C.2)
@pytest.mark.parametrize("name", PLANAR)
def test_picard_converges_and_matches_production_within_discretisation_error(name):
    tol = 1e-10
    res = solve_picard(problem(name), n=128, tol=tol)
    assert res.converged and res.message == "converged"
    # the printed stopping rule: max-norm changes of u, w, ν all below ε at the last step only
    assert max(res.history[-1]) <= tol < max(res.history[-2])
    for f in ("u", "w", "nu", "P"):
        assert np.all(np.isfinite(getattr(res, f)))
    assert res.I[0] == 0.0 and res.I[-1] == pytest.approx(problem(name).nu_bar, abs=1e-15)
    err = nodal_errors(res, reference(name, 512))
    print(f"\n{name}: Picard n=128 vs production n=512: " + ", ".join(f"{k} {v:.2e}" for k, v in err.items()))
    # measured: ≤ 1.0e-5 (fig3_2) and ≤ 5.1e-5 (couette, ν); O(h²) with h = H/128
    assert max(err.values()) < 1e-4
    # P = P̃(ν)T is uniform (3.24) up to the discretisation error of the I-equation
    assert np.ptp(res.P) / np.mean(res.P) < 1e-3


@pytest.mark.parametrize("name", PLANAR)
def test_picard_error_falls_at_second_order(name):
    pb, ref = problem(name), reference(name)
    errs = [nodal_errors(solve_picard(pb, n=n), ref) for n in (32, 64, 128)]
    for f in ("u", "w", "nu"):
        e = [x[f] for x in errs]
        orders = np.log2(np.array(e[:-1]) / np.array(e[1:]))
        print(f"\n{name} {f}: errors {['%.2e' % x for x in e]}, observed orders {np.round(orders, 2)}")
        # measured 1.8-2.2 (fig3_2 w: 2.0, 1.8 — the friction-flux switch of (2.89) at y/H ≈ 0.08)
        assert np.all((orders > 1.6) & (orders < 2.4))


def test_plain_picard_does_not_converge_and_says_so():
    pb = problem("rectilinear_fig3_2")
    res = solve_picard(pb, n=32, relax=1.0)  # the thesis's unrelaxed iteration
    assert not res.converged and res.message != "converged"
    with pytest.raises(ConvergenceError):
        solve_picard(pb, n=32, relax=1.0, raise_on_failure=True)
    short = solve_picard(pb, n=32, max_iter=5)
    assert not short.converged and "no convergence in 5 iterations" in short.message
    assert np.all(np.isfinite(short.u)) and np.all(np.isfinite(short.w))


def test_picard_pressure_level_matching_of_appendix_c():
    name = "rectilinear_fig3_2"
    pb, ref = problem(name), reference(name, 512)
    exact = solve_picard(pb, n=128, volume="pressure", eos="exact")
    fit = solve_picard(pb, n=128, volume="pressure", eos="fit")
    assert exact.converged and fit.converged
    assert np.ptp(exact.P) == 0.0  # one pressure level (3.24)
    e_exact, e_fit = nodal_errors(exact, ref), nodal_errors(fit, ref)
    print(f"\npressure matching, exact EOS: {e_exact}\nrational fit (C.8): {e_fit}")
    assert max(e_exact.values()) < 1e-4  # measured 1.9e-5
    assert 1e-4 < e_fit["nu"] < 1e-2  # the fit's own error (≤ 1.5%), measured 1.3e-3


def test_picard_annulus():
    name = "couette_fig3_5"
    pb, ref = problem(name), reference(name, 512)
    errs = [nodal_errors(solve_picard(pb, n=n), ref) for n in (64, 128)]
    print(f"\nannulus Picard vs production n=512: {errs}")
    # u, w at second order; ν is first order at the single node where ν crosses the freezing
    # fraction 0.49 of g₀ (the Torquato kink makes d(FGT)/dr jump), measured 7.6e-5 → 6.7e-5
    assert errs[1]["u"] < 2e-4 and errs[1]["w"] < 3e-5 and errs[1]["nu"] < 1.5e-4
    assert 3.5 < errs[0]["u"] / errs[1]["u"] < 4.5


@pytest.mark.parametrize("name", ["body_force_fig3_4", "knudsen_fig3_7_kn075"])
def test_both_baselines_on_body_force_and_rarefied_scenes(name):
    pb, ref = problem(name), reference(name, 512)
    pic = solve_picard(pb, n=128)
    assert pic.converged
    # measured 1.9e-4 (Fig. 3.4: ν crosses the g₀ kink at 0.49) and 2e-7 (Kn = 0.75)
    assert max(nodal_errors(pic, ref).values()) < 5e-4
    bvp = solve_bvp_baseline(pb, tol=1e-8)
    f = bvp.at(ref.y_over_H * pb.H)
    assert bvp.converged and max(float(np.max(np.abs(f[k] - getattr(ref, a)))) for k, a in FIELDS) < 2e-6


# ------------------------------------------------------------------ solve_bvp
@pytest.mark.parametrize("jac", ["complex-step", None])
@pytest.mark.parametrize("name", PLANAR + ["couette_fig3_5"])
def test_solve_bvp_agrees_with_production(name, jac):
    pb, ref = problem(name), reference(name)
    res = solve_bvp_baseline(pb, tol=1e-8, jac=jac)
    assert res.converged, res.message
    f = res.at(ref.y_over_H * pb.H)
    err = {k: float(np.max(np.abs(f[k] - getattr(ref, a)))) for k, a in FIELDS}
    print(f"\n{name} solve_bvp(tol=1e-8, jac={jac}) vs production n={N_REF}: {err}")
    # measured ≤ 2.4e-7: the production solver's own error at n = 1024
    assert max(err.values()) < 1e-6
    if pb.metric == "planar":
        assert res.extra["P_level"] == pytest.approx(float(np.mean(ref.pressure)), rel=1e-6)


def test_solve_bvp_complex_step_jacobian_matches_finite_differences():
    res = solve_bvp_baseline(problem("rectilinear_fig3_2"), tol=1e-6)
    system: FirstOrderSystem = res.system
    x, ys, p = res.sol.x, res.sol.y, res.sol.p
    dfdy, dfdp = system.rhs_jac(x, ys, p)
    for j in range(system.m):
        step = 1e-6
        e = np.zeros_like(ys)
        e[j] = step
        fd = (system.rhs(x, ys + e, p) - system.rhs(x, ys - e, p)) / (2 * step)
        assert np.allclose(dfdy[:, j, :], fd, rtol=1e-5, atol=1e-7 * np.max(np.abs(fd)) + 1e-12)
    fd_p = (system.rhs(x, ys, p + 1e-6) - system.rhs(x, ys, p - 1e-6)) / 2e-6
    assert np.allclose(dfdp[:, 0, :], fd_p, rtol=1e-5, atol=1e-9)


def test_solve_bvp_failure_is_flagged_not_silent():
    # from the production solver's crude starting profile (no Picard warm start) the
    # collocation Newton breaks down: the result must say so
    res = solve_bvp_baseline(problem("rectilinear_fig3_2"), guess="simple", max_nodes=200)
    assert not res.converged and res.message


# ------------------------------------------------------------------ cost (printed, not asserted)
@pytest.mark.slow
def test_print_timings():
    rows = []
    for name in PLANAR:
        scene = granulex.load_scene(name)
        pb = problem_from_scene(scene)
        for n in (64, 256, 1024):
            t = time.perf_counter()
            granulex.solve(scene, n=n)
            rows.append((name, f"granulex.solve n={n}", time.perf_counter() - t))
            t = time.perf_counter()
            r = solve_picard(pb, n=n)
            rows.append((name, f"picard n={n} ({r.iterations} its)", time.perf_counter() - t))
        for tol in (1e-6, 1e-8):
            for jac in ("complex-step", None):
                t = time.perf_counter()
                r = solve_bvp_baseline(pb, tol=tol, jac=jac)
                rows.append((name, f"solve_bvp tol={tol:g} jac={jac} ({len(r.x)} nodes)", time.perf_counter() - t))
    print()
    for row in rows:
        print(f"{row[0]:20s} {row[1]:48s} {row[2]:.3f} s")

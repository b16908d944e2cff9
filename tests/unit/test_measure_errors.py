"""The error theory of Chapter 6 against direct Monte Carlo sampling of the same distributions.

Every Monte Carlo estimate is repeated in independent batches; its standard error is the
spread of the batch estimates over √(batches). A prediction agrees when every z-score of a
test is below 4.5 and their sum of squares is below the 99.99% quantile of χ² (a correct
theory fails about once in 10⁴ seeds; a bias of two standard errors everywhere fails).
Core dependencies only: nothing here needs the measure extra.
"""

import math
import warnings

import numpy as np
import pytest
from scipy import stats

from granulex.apps.measure import errors as E

BATCHES = 40


def mc_z(estimate, draw, predicted, rng, batch=25_000):
    """z-scores of ``predicted`` (a tuple) against the batch means of ``estimate(draw(rng, n))``."""
    runs = np.array([estimate(draw(rng, batch)) for _ in range(BATCHES)])
    mean, se = runs.mean(axis=0), runs.std(axis=0, ddof=1) / math.sqrt(BATCHES)
    return (np.asarray(predicted) - mean) / se


def assert_calibrated(zs):
    zs = np.concatenate([np.ravel(z) for z in zs])
    assert np.all(np.abs(zs) < 4.5), zs
    assert np.sum(zs**2) < stats.chi2.ppf(0.9999, len(zs)), zs


def weighted_moments(v, w=None):
    """Mean and variance of samples ``v`` (weights ``w``, e.g. importance weights)."""
    w = np.ones(len(v)) if w is None else w
    m = np.sum(w * v) / np.sum(w)
    return m, np.sum(w * (v - m) ** 2) / np.sum(w)


# ------------------------------------------------------------------------ (6.1)-(6.4)
@pytest.mark.parametrize("name, dist, a, b", [
    ("gaussian", stats.norm(1.0, 2.0), 0.0, 3.0),
    ("skewed gamma", stats.gamma(2.0, scale=0.5), 0.3, 1.7),
    ("one-sided", stats.norm(0.0, 1.0), -np.inf, 0.5),
])
def test_biased_sampling_matches_sampling_within_an_interval(name, dist, a, b):
    rng = np.random.default_rng(11)
    m = E.biased_sampling(dist.pdf, a, b, support=dist.support())
    assert m.true_mean == pytest.approx(dist.mean(), rel=1e-9)
    assert m.true_variance == pytest.approx(dist.var(), rel=1e-8)

    def kept(rng, n):
        x = dist.rvs(size=n, random_state=rng)
        return x[(x >= a) & (x <= b)]

    def est(x):
        return (len(x) / 25_000, *weighted_moments(x))

    assert_calibrated([mc_z(est, kept, (m.acceptance, m.mean, m.variance), rng)])


def test_biased_sampling_of_a_gaussian_is_the_truncated_normal():
    m = E.biased_sampling(stats.norm(0.3, 1.5).pdf, -1.0, 2.0)
    ref = stats.truncnorm((-1.0 - 0.3) / 1.5, (2.0 - 0.3) / 1.5, loc=0.3, scale=1.5)
    assert (m.mean, m.variance) == pytest.approx((ref.mean(), ref.var()), rel=1e-9)


# ----------------------------------------------------------------- (6.5)-(6.12)
def draw_jenkins_richman(T):
    """Maxwellian samples (C_x, C_y); the B term of (6.6) enters as the importance weight 1 - k C_x C_y."""
    def draw(rng, n):
        return rng.normal(0.0, math.sqrt(T), size=(n, 2))
    return draw


def window_estimator(u_x, U_tr, k, shape):
    def est(C):
        vx, vy = u_x + C[:, 0], C[:, 1]
        keep = (vx**2 + vy**2 <= U_tr**2) if shape == "circle" else ((np.abs(vx) <= U_tr) & (np.abs(vy) <= U_tr))
        w = (1.0 - k * C[:, 0] * C[:, 1])[keep]
        mx, Txx = weighted_moments(vx[keep], w)
        my, Tyy = weighted_moments(vy[keep], w)
        return np.sum(w) / len(C), mx, my, Txx, Tyy
    return est


# u_x, T, U_tr, d ∂u/∂y, G in units of U: the Fig. 6.5 state, a loss of most spheres, a mean
# flow above U_tr (every kept sphere slower than the mean), a strong shear correction
WINDOW_CASES = [(0.5, 0.0064, 0.6, 0.05, 0.743), (0.5, 0.0064, 0.45, 0.05, 0.743), (0.85, 0.0144, 0.625, 0.1, 0.475),
                (-0.2, 0.01, 0.25, 0.2, 1.5)]


@pytest.mark.parametrize("shape", ["rectangle", "circle"])
def test_tracking_window_matches_sampling_of_the_jenkins_richman_distribution(shape):
    """(6.8)-(6.12) over the square D, and the quadrature over the circle (6.5), against
    sampling (6.6) and keeping what the window keeps: A, ũ_x, ũ_y, T̃_xx, T̃_yy."""
    rng = np.random.default_rng(2)
    zs = []
    for u, T, U_tr, ds, G in WINDOW_CASES:
        k = float(E.shear_coefficient(T, ds, G))
        fn = E.rectangle_window if shape == "rectangle" else E.circle_window
        m = fn(u, T, U_tr, ds, G)
        predicted = (m.acceptance, m.u_x, m.u_y, m.T_xx, m.T_yy)
        zs.append(mc_z(window_estimator(u, U_tr, k, shape), draw_jenkins_richman(T), predicted, rng))
    assert_calibrated(zs)


def test_rectangle_closed_forms_equal_their_quadrature_and_the_truncated_normal():
    u = np.array([0.5, 0.5, 0.85, -0.2, 3.0, -3.0])
    T = np.array([0.0064, 0.0064, 0.0144, 0.01, 0.0064, 0.0064])
    U_tr = np.array([0.6, 0.45, 0.625, 0.25, 2.5, 2.5])  # the last two: the window 6σ in a tail
    closed = E.rectangle_window(u, T, U_tr, 0.05, 0.743)
    quad = E._window_quadrature(u, T, U_tr, 0.05, 0.743, "rectangle")
    for name in ("u_x", "u_y", "T_xx", "T_yy"):
        np.testing.assert_allclose(getattr(closed, name), getattr(quad, name), rtol=1e-9, atol=1e-14)
    ref = stats.truncnorm((-U_tr - u) / np.sqrt(T), (U_tr - u) / np.sqrt(T), loc=u, scale=np.sqrt(T))
    np.testing.assert_allclose(closed.u_x, ref.mean(), rtol=1e-10)
    np.testing.assert_allclose(closed.T_xx, ref.var(), rtol=1e-8)


def test_window_limits():
    """U_tr → ∞: nothing lost. U_tr → 0: the kept velocities fill the window uniformly
    (T̃_yy → U_tr²/3). u_x → -u_x mirrors ũ_x. No shear: ũ_y = 0."""
    big = E.rectangle_window(0.5, 0.0064, 50.0, 0.05, 0.743)
    assert (big.u_x, big.T_xx, big.T_yy) == pytest.approx((0.5, 0.0064, 0.0064), rel=1e-12)
    assert big.u_y == pytest.approx(0.0, abs=1e-15)
    tiny = E.rectangle_window(0.0, 1.0, 1e-3)
    assert tiny.T_yy == pytest.approx(1e-6 / 3.0, rel=1e-5) and tiny.T_xx == pytest.approx(1e-6 / 3.0, rel=1e-5)
    plus, minus = E.circle_window(0.5, 0.0064, 0.6), E.circle_window(-0.5, 0.0064, 0.6)
    assert plus.u_x == pytest.approx(-minus.u_x, rel=1e-12) and plus.T_xx == pytest.approx(minus.T_xx, rel=1e-12)
    assert E.rectangle_window(0.5, 0.0064, 0.6).u_y == 0.0


def test_the_square_keeps_more_than_the_circle():
    """The square D contains the circle (6.5), so its errors are smaller (§6.2.1)."""
    for u, T, U_tr, ds, G in WINDOW_CASES:
        sq, ci = E.rectangle_window(u, T, U_tr, ds, G), E.circle_window(u, T, U_tr, ds, G)
        assert sq.acceptance > ci.acceptance
        assert abs(sq.T_yy / T - 1) < abs(ci.T_yy / T - 1)


def test_jenkins_richman_distribution_is_normalised_and_isotropic():
    T, ds, G = 0.01, 0.05, 0.743
    c = np.linspace(-12, 12, 1201) * math.sqrt(T)
    Cx, Cy = np.meshgrid(c, c, indexing="ij")
    f = E.jenkins_richman_pdf(Cx, Cy, T, ds, G)
    h = c[1] - c[0]
    assert np.sum(f) * h * h == pytest.approx(1.0, rel=1e-10)
    assert np.sum(Cx**2 * f) * h * h == pytest.approx(T, rel=1e-10)
    assert np.sum(Cy**2 * f) * h * h == pytest.approx(T, rel=1e-10)
    k = E.shear_coefficient(T, ds, G)
    assert np.sum(Cx * Cy * f) * h * h == pytest.approx(-k * T**2, rel=1e-10)  # the shear stress sign
    assert E.shear_correction_B(1e12) == pytest.approx(math.pi / (12 * math.sqrt(2)))


# ----------------------------------------------------------------- (6.13)-(6.24)
def test_pixel_difference_has_the_triangular_density_and_its_moments():
    rng = np.random.default_rng(3)
    eta = rng.uniform(-1, 1, 400_000) - rng.uniform(-1, 1, 400_000)
    hist, edges = np.histogram(eta, bins=40, range=(-2, 2), density=True)
    centres = 0.5 * (edges[1:] + edges[:-1])
    se = np.sqrt(E.pixel_difference_pdf(centres) / (len(eta) * (edges[1] - edges[0])))
    assert_calibrated([(E.pixel_difference_pdf(centres) - hist) / se])
    from scipy.integrate import quad
    assert quad(lambda x: x * x * E.pixel_difference_pdf(x), -2, 2)[0] == pytest.approx(2 / 3)


def quantised_velocities(rng, n, u, T, p, F):
    """Centres relocated to the centre of their pixel in two frames Δt = 1/F apart."""
    x0 = rng.uniform(0.0, 1000.0 * p, n)
    v = rng.normal(u, math.sqrt(T), n)
    q = lambda x: p * (np.floor(x / p) + 0.5)  # noqa: E731
    return (q(x0 + v / F) - q(x0)) * F


def test_pixel_quantisation_adds_one_sixth_of_pF_squared():
    """(6.19)-(6.20) against real quantisation of moving centres: the displacement spans
    many pixels (√T/F = 5p and 1.2p), so the mean is unchanged and ΔT = (pF)²/6."""
    rng = np.random.default_rng(4)
    zs = []
    for u, T, p, F in [(0.3, 0.0064, 0.05e-3 / 2, 1000.0), (0.0, 0.0064, 0.05e-3, 1340.0)]:
        def draw(rng, n, u=u, T=T, p=p, F=F):
            return quantised_velocities(rng, n, u, T, p, F)
        zs.append(mc_z(weighted_moments, draw, (u, T + E.pixel_temperature_error(p, F)), rng, batch=50_000))
    assert_calibrated(zs)


def test_pixel_error_fails_when_the_displacement_stays_within_a_pixel():
    """The stated validity range of (6.20): at √T/F = p/5 most spheres stay in their pixel
    and T + (pF)²/6 misses the measured T by more than T itself."""
    rng = np.random.default_rng(5)
    T, p = 0.0064, 0.08e-3
    F = math.sqrt(T) / (p / 5)
    _, T_seen = weighted_moments(quantised_velocities(rng, 400_000, 0.0, T, p, F))
    assert abs(T_seen - (T + E.pixel_temperature_error(p, F))) > T


def test_regression_over_n_frames_reduces_the_pixel_error():
    """The sub-pixel remark: least squares over n positions each off by ½pξ has
    ΔT = (pF)²/(n(n²-1)); n = 2 is (6.20); and the bound (6.23)."""
    rng = np.random.default_rng(6)
    p, F = 1.0, 1.0
    zs = []
    for n in (2, 3, 5, 10):
        t = np.arange(n)

        def draw(rng, m, n=n, t=t):
            err = 0.5 * p * rng.uniform(-1, 1, size=(m, n))
            return np.polyfit(t, err.T, 1)[0] * F  # the fitted velocity error

        zs.append(mc_z(lambda v: np.mean(v**2), draw, E.regression_temperature_error(p, F, n), rng, batch=5000))
    assert_calibrated(zs)
    assert E.regression_temperature_error(0.05, 1000.0, 2) == pytest.approx(E.pixel_temperature_error(0.05, 1000.0))
    assert E.pixel_error_lower_bound(0.05, 300.0) == pytest.approx(E.pixel_temperature_error(0.05, 300.0))


def test_relative_pixel_error_is_6_22():
    """(6.22) = (6.20)/T with F = (F/F₀) 2U/d (6.21)."""
    U, d, p, T = 0.8, 2e-3, 2e-3 / 41, 0.0064 * 0.8**2
    F = 1.25 * 2 * U / d
    assert E.pixel_relative_error(p / d, 1.25, T / U**2) == pytest.approx(E.pixel_temperature_error(p, F) / T)


def test_collision_frequency_is_7_9():
    nu, T, d = 0.3, 0.0064, 2e-3
    G = nu * (2 - nu) / (2 * (1 - nu) ** 3)  # Carnahan–Starling, printed with (6.6)
    assert E.collision_frequency(nu, T, d) == pytest.approx(24 / math.sqrt(math.pi) * G * math.sqrt(T) / d)
    assert float(E.radial_G(0.3, "carnahan_starling")) == pytest.approx(G)


# ----------------------------------------------------------------- (6.25)-(6.30)
def collided_velocities(alpha, T, poisson: bool):
    """One collision with probability α at a uniform instant (6.26), or a Poisson number of
    them; independent Gaussian velocities before and after each."""
    def draw(rng, n):
        if not poisson:
            xi = rng.uniform(size=n)
            ua, ub = rng.normal(0.4, math.sqrt(T), size=(2, n))
            collided = rng.uniform(size=n) < alpha
            return np.where(collided, xi * ua + (1 - xi) * ub, ua)
        out = np.empty(n)
        counts = rng.poisson(alpha, n)
        for k in np.unique(counts):
            idx = np.flatnonzero(counts == k)
            cuts = np.sort(rng.uniform(size=(len(idx), k)), axis=1)
            tau = np.diff(np.concatenate([np.zeros((len(idx), 1)), cuts, np.ones((len(idx), 1))], axis=1), axis=1)
            out[idx] = np.sum(tau * rng.normal(0.4, math.sqrt(T), size=tau.shape), axis=1)
        return out
    return draw


def test_undetected_collisions_reduce_T_by_alpha_over_3():
    """(6.28) and (6.30) against sampling the model of (6.26), and the Poisson version."""
    rng = np.random.default_rng(7)
    T = 0.01
    zs = []
    for alpha in (0.1, 0.4, 0.9):
        zs.append(mc_z(weighted_moments, collided_velocities(alpha, T, False), (0.4, T * E.collision_factor(alpha)),
                       rng))
    for alpha in (0.3, 1.0, 2.5):
        zs.append(mc_z(weighted_moments, collided_velocities(alpha, T, True),
                       (0.4, T * E.poisson_collision_factor(alpha)), rng, batch=10_000))
    assert_calibrated(zs)


def test_single_collision_theory_is_conservative():
    """§6.2.3: counting one collision at most overstates the error; the two agree as α → 0."""
    a = np.linspace(0.01, 3.0, 300)
    assert np.all(E.collision_factor(a) < E.poisson_collision_factor(a))
    assert E.poisson_collision_factor(1e-3) == pytest.approx(E.collision_factor(1e-3), abs=1e-7)


# ----------------------------------------------------------------- (6.31)-(6.35)
def test_strip_intervals_cover_the_truth_at_their_confidence():
    """(6.31)-(6.32) for N = 20 Gaussian samples: the 80% intervals contain the true u_x and
    T_xx in 80% of the experiments (binomial standard error)."""
    rng = np.random.default_rng(8)
    trials, N, u, T = 20_000, 20, 0.3, 0.01
    x = rng.normal(u, math.sqrt(T), size=(trials, N))
    m, s2 = x.mean(axis=1), x.var(axis=1, ddof=1)
    lo, hi = E.mean_interval(m, s2, N, 0.8)
    tlo, thi = E.temperature_interval(s2, N, 0.8)
    se = math.sqrt(0.8 * 0.2 / trials)
    zs = [(0.8 - np.mean((lo <= u) & (u <= hi))) / se, (0.8 - np.mean((tlo <= T) & (T <= thi))) / se]
    assert_calibrated([np.array(zs)])


def test_large_sample_coefficients_are_the_chi2_quantiles():
    """The printed large-N a, b, c of (6.31)-(6.32) at C = 80%."""
    N = 2000
    a, b, c = E.large_sample_coefficients(N)
    assert a == pytest.approx(stats.norm.ppf(0.9), rel=1e-3)
    assert b == pytest.approx(stats.chi2.ppf(0.1, N - 1), rel=1e-3)
    assert c == pytest.approx(stats.chi2.ppf(0.9, N - 1), rel=1e-3)


def test_strip_in_a_shear_adds_gamma_delta_squared_over_12():
    """(6.33)-(6.35): positions uniform across a strip of width δ in a uniform shear γ."""
    rng = np.random.default_rng(9)
    T, gamma, delta = 0.01, 40.0, 2e-3

    def draw(rng, n):
        y = rng.uniform(-delta / 2, delta / 2, n)
        return np.stack([0.2 + gamma * y + rng.normal(0, math.sqrt(T), n), rng.normal(0, math.sqrt(T), n)])

    def est(v):
        return (*weighted_moments(v[0]), weighted_moments(v[1])[1])

    predicted = (0.2, T + E.strip_temperature_error(gamma, delta), T)
    assert_calibrated([mc_z(est, draw, predicted, rng)])


# ----------------------------------------------------------- (6.36) and combined
def test_window_arguments_are_the_tracking_window_in_groups():
    U, d, Ltr, F, u, T = 0.8, 2e-3, 0.5e-3, 1000.0, 0.4, 0.0064 * 0.64
    am, ap = E.window_arguments(F / (2 * U / d), Ltr / d, u / U, T / U**2)
    Utr = Ltr * F
    assert (am, ap) == pytest.approx(((Utr - u) / math.sqrt(2 * T), (Utr + u) / math.sqrt(2 * T)))


def test_relative_errors_limits_and_the_fig_6_5_statement():
    """Fig. 6.5's state: each contribution vanishes or grows where it should, and the combined
    error is their sum while they are small."""
    G = float(E.radial_G(0.3))
    F = np.array([2.0, 3.0, 50.0])
    r = E.relative_errors(F, u_star=0.5, T_star=0.0064, G=G, d_over_p=100.0, Ltr_over_d=0.25)
    assert abs(r["tracking"][-1]) < 1e-12 and abs(r["collisions"][-1]) < 0.01 and r["pixel"][-1] > 10
    small = E.relative_errors(3.0, u_star=0.5, T_star=0.0064, G=G, d_over_p=400.0, Ltr_over_d=0.25)
    total = small["tracking"] + small["pixel"] + small["collisions"]
    assert small["combined"] == pytest.approx(total, abs=0.02 * abs(total) + 1e-4)


def test_combined_moments_against_the_whole_measurement_process():
    """measured_moments against sampling the process itself: velocities blurred by one
    collision with probability α, both centres relocated to their pixel centre, then the
    tracker's circle |ṽ| ≤ U_tr. The composition approximates the blurred, pixel-noised
    distribution by a Gaussian of the same variance; with the displacement spread over
    √T/(pF) = 4 pixels it errs by 0.5% in A and T (the measured values; docs/measurement.md).
    U_tr is not a whole number of pixels per frame, where the lattice of quantised
    displacements would meet the window's rim."""
    rng = np.random.default_rng(10)
    u, T, U_tr, alpha, p, F = 0.5, 0.0064, 0.61, 0.3, 0.002, 10.0  # velocities in U, lengths in d
    n = 2_000_000
    v = collided_velocities(alpha, T, False)(rng, n) + 0.1  # mean 0.5
    vy = collided_velocities(alpha, T, False)(rng, n) - 0.4  # mean 0
    x0 = rng.uniform(0, 1000 * p, size=(2, n))
    q = lambda x: p * (np.floor(x / p) + 0.5)  # noqa: E731
    vx_seen, vy_seen = (q(x0[0] + v / F) - q(x0[0])) * F, (q(x0[1] + vy / F) - q(x0[1])) * F
    keep = vx_seen**2 + vy_seen**2 <= U_tr**2
    m = E.measured_moments(u, T, U_tr=U_tr, pixel_noise=E.pixel_temperature_error(p, F), alpha=alpha)
    mx, Txx = weighted_moments(vx_seen[keep])
    assert np.mean(keep) == pytest.approx(float(m.acceptance), abs=0.01)
    assert mx == pytest.approx(float(m.u_x), abs=0.02 * math.sqrt(T))
    assert Txx == pytest.approx(float(m.T_xx), rel=0.015)


@pytest.mark.parametrize("window", ["circle", "rectangle"])
def test_measured_moments_without_spread_is_the_limit_T_to_0(window):
    """No spread left to measure (T = 0, or p = 0 and the collisions of (6.30) clamped at
    α ≥ 3): a delta at u_x, kept whole if |u_x| ≤ U_tr, else lost with the kept ones at the
    window's edge — the same as a vanishing T, without a warning or a NaN."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for u in (0.3, 0.7, -0.7):
            sharp = E.measured_moments(u, 0.0, U_tr=0.5, d_shear=0.1, window=window)
            clamped = E.measured_moments(u, 0.01, U_tr=0.5, alpha=3.5, d_shear=0.1, window=window)
            near = E.measured_moments(u, 1e-9, U_tr=0.5, window=window)
            for m in (sharp, clamped):
                assert float(m.acceptance) == pytest.approx(float(near.acceptance), abs=1e-12)
                assert float(m.u_x) == pytest.approx(float(near.u_x), abs=1e-4)
                assert float(m.T_xx) == float(m.T_yy) == float(m.u_y) == 0.0
        mixed = E.measured_moments(0.3, np.array([0.0064, 0.0]), U_tr=0.5, alpha=0.3, d_shear=0.05, window=window)
        alone = E.measured_moments(0.3, 0.0064, U_tr=0.5, alpha=0.3, d_shear=0.05, window=window)
    assert mixed.T_xx[0] == pytest.approx(float(alone.T_xx), rel=1e-12) and mixed.T_xx[1] == 0.0
    assert mixed.u_y[0] == pytest.approx(float(alone.u_y), rel=1e-12)


def test_closed_forms_6_8_to_6_12_are_rederived_by_sympy():
    """(6.8)-(6.12) integrated anew by sympy over the square D (6.7) from (6.6), written
    f = g(C_x) g(C_y) (1 - k C_x C_y) with g the 1-D Maxwellian (so every moment over D is a
    sum of products of 1-D moments), and compared with the restored closed forms."""
    import sympy as sp

    c = sp.symbols("c", real=True)
    T, Utr, k = sp.symbols("T U_tr k", positive=True)
    u = sp.symbols("u", real=True)
    g = sp.exp(-c**2 / (2 * T)) / sp.sqrt(2 * sp.pi * T)
    X = [sp.integrate(c**n * g, (c, -(Utr + u), Utr - u)) for n in range(4)]  # moments of C_x over D
    Y = [sp.integrate(c**n * g, (c, -Utr, Utr)) for n in range(4)]  # of C_y

    def over_D(nx, ny):  # ∫∫_D C_x^nx C_y^ny f
        return X[nx] * Y[ny] - k * X[nx + 1] * Y[ny + 1]

    A = over_D(0, 0)
    mx, my = over_D(1, 0) / A, over_D(0, 1) / A
    derived = sp.lambdify((u, T, Utr, k), [A, u + mx, my, over_D(2, 0) / A - mx**2, over_D(0, 2) / A - my**2],
                          "mpmath")
    for uu, TT, UU, ds, G in [(0.5, 0.0064, 0.6, 0.05, 0.743), (-0.2, 0.01, 0.25, 0.2, 1.5), (0.1, 0.02, 0.4, 0.0, 1.0)]:
        kk = float(E.shear_coefficient(TT, ds, G))
        m = E.rectangle_window(uu, TT, UU, ds, G)
        got = [float(v) for v in derived(uu, TT, UU, kk)]
        assert got == pytest.approx([float(m.acceptance), float(m.u_x), float(m.u_y), float(m.T_xx), float(m.T_yy)],
                                    rel=1e-9, abs=1e-15)

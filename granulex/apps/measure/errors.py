"""The error theory of thesis §6.2: what a camera at the window measures of u_x and T_xx.

Every function here works on plain floats or numpy arrays in **any consistent units**
(velocities in one unit, temperatures in its square, lengths and times to match), so the
same function serves SI values and the dimensionless groups of (6.36) (velocities in U,
lengths in d). The unit-checked entry points that read quantities with their units are
:func:`granulex.apps.measure.camera.predict`, :func:`~granulex.apps.measure.camera.camera_window`
and the virtual camera :func:`~granulex.apps.measure.camera.measure_solution`.

Equations, as reconstructed from the garbled extraction (docs/measurement.md lists what was
restored and why):

- biased sampling (6.1)-(6.4): :func:`biased_sampling`;
- the tracking window (6.5) with the Jenkins–Richman distribution (6.6):
  :func:`jenkins_richman_pdf`, :func:`circle_window` (quadrature over the circle), and the
  closed forms of the rectangular approximation (6.7)-(6.12): :func:`rectangle_window`;
- pixel quantisation (6.13)-(6.24): :func:`pixel_difference_pdf`,
  :func:`pixel_temperature_error`, :func:`pixel_relative_error`,
  :func:`regression_temperature_error` (the sub-pixel/regression remark),
  :func:`pixel_error_lower_bound`, :func:`collision_frequency`;
- undetected collisions (6.25)-(6.30): :func:`collision_factor` (and
  :func:`poisson_collision_factor`, the same model with every collision counted);
- strip statistics (6.31)-(6.35): :func:`mean_interval`, :func:`temperature_interval`,
  :func:`large_sample_coefficients`, :func:`strip_temperature_error`;
- the combined relative error (6.36): :func:`window_arguments`, :func:`measured_moments`,
  :func:`relative_errors`.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from attrs import define
from scipy import integrate, special, stats

SQRT_PI = math.sqrt(math.pi)
COLLISION_VALIDITY = 1.0  # (6.30) assumes at most one collision per frame interval: α < 1


# --------------------------------------------------------------------- (6.1)-(6.4)
@define(frozen=True)
class SampledMoments:
    """What a technique that samples x only within [a, b] reports, (6.1)-(6.4)."""

    acceptance: float  # A = ∫_a^b f dx, the fraction of samples kept (6.1)
    mean: float  # the measured mean <x̃> (6.2)
    variance: float  # the measured variance σ̃² (6.4)
    true_mean: float  # x̄ = ∫ x f dx
    true_variance: float  # ∫ (x - x̄)² f dx


def biased_sampling(pdf, a: float, b: float, support=(-np.inf, np.inf)) -> SampledMoments:
    """Eqs. (6.1)-(6.4): a variable of density ``pdf`` (normalised on ``support``) sampled
    only within [a, b].

    (6.1) f̃ = f/A on [a, b], A = ∫_a^b f dx; (6.2) <x̃> = x̄ + (1/A) ∫_{a-x̄}^{b-x̄} x′ f dx′;
    (6.4) σ̃² = (1/A) ∫_{a-x̄}^{b-x̄} x′² f dx′ - ((1/A) ∫_{a-x̄}^{b-x̄} x′ f dx′)², where
    x′ = x - x̄ is the fluctuation about the true mean x̄. Evaluated by adaptive quadrature.
    """
    lo, hi = support
    quad = lambda g, p, q: integrate.quad(g, p, q, limit=200, epsabs=1e-13, epsrel=1e-11)[0]  # noqa: E731
    mean = quad(lambda x: x * pdf(x), lo, hi)
    var = quad(lambda x: (x - mean) ** 2 * pdf(x), lo, hi)
    a, b = max(a, lo), min(b, hi)
    A = quad(pdf, a, b)
    m1 = quad(lambda x: (x - mean) * pdf(x), a, b) / A
    m2 = quad(lambda x: (x - mean) ** 2 * pdf(x), a, b) / A
    return SampledMoments(A, mean + m1, m2 - m1**2, mean, var)


# ------------------------------------------------------------------------- (6.6)
def radial_G(nu, radial_distribution: str = "carnahan_starling_torquato"):
    """G(ν) = ν g₀(ν) of a registered radial distribution. Chapter 6 prints Carnahan–Starling,
    G = ν(2 - ν)/(2(1 - ν)³) (after Eq. 6.6); the default closure of granulex equals it for
    ν < 0.49 and adds Torquato's form above (Eqs. 3.11-3.12)."""
    from ...core import registry
    from ...physics.closures import RadialDistribution

    rd = registry.resolve("granulex.closures", radial_distribution, field="radial_distribution",
                          base=RadialDistribution)()
    return rd.G(np.asarray(nu, dtype=float))


def shear_correction_B(G):
    """B = π(1 + 5/(8G))/(12√2), the dense-flow correction to the Maxwellian in (6.6)
    (Jenkins & Richman 1988); B → π/(12√2) as G → ∞."""
    return math.pi * (1.0 + 5.0 / (8.0 * np.asarray(G, dtype=float))) / (12.0 * math.sqrt(2.0))


def shear_coefficient(T, d_shear, G):
    """k of (6.6) written f = f_M (1 - k C_x C_y): k = √(2/π) B d (∂u_x/∂y) / T^{3/2}
    (``d_shear`` = d ∂u_x/∂y, a velocity; so k T is the dimensionless correlation)."""
    return math.sqrt(2.0 / math.pi) * shear_correction_B(G) * d_shear / np.asarray(T, dtype=float) ** 1.5


def jenkins_richman_pdf(Cx, Cy, T, d_shear=0.0, G=1.0):
    """Eq. (6.6): f(C_x, C_y) = (1 - √(2/π) (dB/T^{3/2}) C_x (∂u_x/∂y) C_y) exp(-(C_x² + C_y²)/2T)/(2πT),
    the in-plane fluctuation velocities of slightly inelastic spheres (Jenkins & Richman 1988),
    first order in the shear; isotropic: ∫∫ C_x² f = ∫∫ C_y² f = T. Valid while
    abs(k) C_x C_y < 1 (it turns negative beyond: a first-order expansion)."""
    k = shear_coefficient(T, d_shear, G)
    return (1.0 - k * Cx * Cy) * np.exp(-(Cx**2 + Cy**2) / (2.0 * T)) / (2.0 * math.pi * T)


# --------------------------------------------------------------- (6.5), (6.7)-(6.12)
@define(frozen=True)
class WindowMoments:
    """The measured in-plane statistics of the spheres a tracker keeps (arrays broadcast
    over the inputs): the kept fraction A and ũ_x, ũ_y, T̃_xx, T̃_yy."""

    acceptance: np.ndarray
    u_x: np.ndarray
    u_y: np.ndarray
    T_xx: np.ndarray
    T_yy: np.ndarray


def _edge_terms(a_minus, a_plus):
    """E/Z and Q/Z of (6.9)-(6.11), with Z = erf(a₋) + erf(a₊), E = exp(-a₋²) - exp(-a₊²) and
    Q = a₋ exp(-a₋²) + a₊ exp(-a₊²) (a± = U±/√(2T), a₋ + a₊ > 0), and Z/2. Evaluated with
    erfcx when the window lies in a tail of the distribution (a₋ < 0: every kept sphere is
    slower than the mean; a₊ < 0: faster), where Z, E and Q all underflow together."""
    am, ap = np.broadcast_arrays(np.asarray(a_minus, float), np.asarray(a_plus, float))
    with np.errstate(over="ignore", invalid="ignore", under="ignore", divide="ignore"):
        Z = special.erf(am) + special.erf(ap)
        E = np.exp(-am**2) - np.exp(-ap**2)
        Q = am * np.exp(-am**2) + ap * np.exp(-ap**2)
        # window in the tail a₋ < 0 < -a₋ < a₊: factor exp(-a₋²) out of Z, E and Q
        d = np.exp(-(ap**2 - am**2))
        Z1 = special.erfcx(-am) - special.erfcx(ap) * d
        E1, Q1 = 1.0 - d, am + ap * d
        # mirror image a₊ < 0: factor exp(-a₊²)
        d2 = np.exp(-(am**2 - ap**2))
        Z2 = special.erfcx(-ap) - special.erfcx(am) * d2
        E2, Q2 = d2 - 1.0, am * d2 + ap
        EZ = np.where(am < 0, E1 / Z1, np.where(ap < 0, E2 / Z2, E / Z))
        QZ = np.where(am < 0, Q1 / Z1, np.where(ap < 0, Q2 / Z2, Q / Z))
    return EZ, QZ, Z / 2.0


def _y_window_factor(s):
    """1 - (2/√π) s exp(-s²)/erf(s), s = U_tr/√(2T): T̃_yy/T of a Gaussian cut at |C_y| ≤ U_tr
    (the bracket of (6.10) and (6.12))."""
    s = np.asarray(s, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        small = 2.0 * s**2 / 3.0 - 8.0 * s**4 / 45.0 + 16.0 * s**6 / 945.0  # series for s → 0
        full = 1.0 - 2.0 / SQRT_PI * s * np.exp(-s**2) / special.erf(s)
    return np.where(s < 1e-2, small, full)


def rectangle_window(u_x, T, U_tr, d_shear=0.0, G=1.0) -> WindowMoments:
    """Eqs. (6.7)-(6.12): the tracking window (6.5) replaced by the square D,
    -(U_tr + u_x) ≤ C_x ≤ U_tr - u_x, -U_tr ≤ C_y ≤ U_tr (6.7), integrated in closed form over
    the distribution (6.6) (mean velocity (u_x, 0), isotropic T).

    With U± = U_tr ± u_x, a± = U±/√(2T), s = U_tr/√(2T):

    - A = ½ erf(s) [erf(a₋) + erf(a₊)]                                        (6.8)
    - ũ_x = u_x - √(2T/π) [e^{-a₋²} - e^{-a₊²}]/[erf(a₋) + erf(a₊)]           (6.9)
    - ũ_y = (2B/π) d ∂u_x/∂y [1 - (2/√π) s e^{-s²}/erf(s)] [e^{-a₋²} - e^{-a₊²}]/[erf(a₋) + erf(a₊)]  (6.10)
    - T̃_xx/T = 1 - (2/√π) [a₋e^{-a₋²} + a₊e^{-a₊²}]/[erf(a₋) + erf(a₊)]
               - (2/π) ([e^{-a₋²} - e^{-a₊²}]/[erf(a₋) + erf(a₊)])²             (6.11)
    - T̃_yy/T = 1 - (2/√π) s e^{-s²}/erf(s) - ũ_y²/T                            (6.12)

    The B term of (6.6) is odd in C_y, so it leaves A, ũ_x and T̃_xx unchanged. The square
    contains the circle, so these slightly underpredict the errors of a real tracker
    (:func:`circle_window`; docs/measurement.md gives the difference).
    """
    u_x, T, U_tr = (np.asarray(v, dtype=float) for v in (u_x, T, U_tr))
    r = np.sqrt(2.0 * T)
    EZ, QZ, half_Z = _edge_terms((U_tr - u_x) / r, (U_tr + u_x) / r)
    s = U_tr / r
    Y = _y_window_factor(s)
    ux = u_x - np.sqrt(2.0 * T / math.pi) * EZ
    uy = 2.0 * shear_correction_B(G) / math.pi * d_shear * Y * EZ
    Txx = T * (1.0 - 2.0 / SQRT_PI * QZ - 2.0 / math.pi * EZ**2)
    Tyy = T * Y - uy**2
    return WindowMoments(special.erf(s) * half_Z, ux, uy, Txx, Tyy)


_GL_NODES = 96


@lru_cache(maxsize=4)
def gauss_legendre(n: int):
    """Gauss–Legendre nodes and weights on [-1, 1] (computed once per n)."""
    return np.polynomial.legendre.leggauss(n)

_TAIL = 9.0  # the window is integrated within ±9√T of its point nearest the mean (the rest is < e^-40)


def _window_quadrature(u_x, T, U_tr, d_shear, G, shape: str) -> WindowMoments:
    """The moments of (6.6) over the window |v| ≤ U_tr (``shape`` "circle", Eq. 6.5) or the
    square (6.7) ("rectangle", to check the closed forms), v = (u_x + C_x, C_y) the measured
    velocity. For each v_x the integral over C_y is closed-form (the B term is odd in C_y):
    ∫ g = erf(h), ∫ C_y² g = T (erf(h) - (2/√π) h e^{-h²}), h = s(v_x)/√(2T), s the half
    height of the window at v_x; the v_x integral is Gauss–Legendre in θ, v_x = U_tr sin θ
    for the circle (smooth at the rim), over the part of the window within ±9√T of its point
    c nearest the mean, where the kept density decays at least as fast as a Gaussian about c
    (in a tail the kept spheres crowd at the window's edge). Densities are scaled by their
    value at c, so the moments stay finite where the acceptance underflows."""
    u_x, T, U_tr, d_shear = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (u_x, T, U_tr, d_shear)))
    G = np.broadcast_to(np.asarray(G, dtype=float), u_x.shape)
    x, w = gauss_legendre(_GL_NODES)
    ux, TT, Ut, ds = (v[..., None] for v in (u_x, T, U_tr, d_shear))
    k = shear_coefficient(TT, ds, G[..., None])
    sq = np.sqrt(TT)
    c = np.clip(ux, -Ut, Ut)
    lo, hi = np.clip(c - _TAIL * sq, -Ut, Ut), np.clip(c + _TAIL * sq, -Ut, Ut)
    if shape == "circle":
        lo, hi = np.arcsin(lo / Ut), np.arcsin(hi / Ut)
        theta = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x
        vx, half = Ut * np.sin(theta), Ut * np.cos(theta)
        jac = 0.5 * (hi - lo) * Ut * np.cos(theta) * w
    elif shape == "rectangle":
        vx = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x
        half, jac = Ut * np.ones_like(vx), 0.5 * (hi - lo) * w
    else:
        raise ValueError(shape)
    h = half / np.sqrt(2.0 * TT)
    scale = np.exp(-(c - ux) ** 2 / (2.0 * TT))
    gx = np.exp(-((vx - ux) ** 2 - (c - ux) ** 2) / (2.0 * TT)) / np.sqrt(2.0 * math.pi * TT) * jac
    m0 = special.erf(h)
    m2 = TT * (m0 - 2.0 / SQRT_PI * h * np.exp(-h**2))
    A = np.sum(gx * m0, axis=-1)
    mx = np.sum(gx * m0 * vx, axis=-1) / A
    Txx = np.sum(gx * m0 * (vx - mx[..., None]) ** 2, axis=-1) / A
    my = -np.sum(k * gx * (vx - ux) * m2, axis=-1) / A
    Tyy = np.sum(gx * m2, axis=-1) / A - my**2
    return WindowMoments(A * scale[..., 0], mx, my, Txx, Tyy)


def circle_window(u_x, T, U_tr, d_shear=0.0, G=1.0) -> WindowMoments:
    """Eq. (6.5): the statistics of the spheres whose in-plane speed satisfies
    C_y² + (u_x + C_x)² ≤ U_tr², the rule of a tracker that links a sphere only within
    L_tr = U_tr/F of its last position, for the distribution (6.6); by quadrature
    (:func:`_window_quadrature`), accurate to round-off, also far in a tail of the
    distribution (where the acceptance underflows to 0, the moments stay finite)."""
    return _window_quadrature(u_x, T, U_tr, d_shear, G, "circle")


# ------------------------------------------------------------------ (6.13)-(6.24)
def pixel_difference_pdf(eta):
    """Eq. (6.16): the density of η = ξ₁ - ξ₀ for ξ₀, ξ₁ independent and uniform on [-1, 1]
    (a triangle on [-2, 2]: ½ - abs(η)/4); <η> = 0, <η²> = 2/3."""
    eta = np.asarray(eta, dtype=float)
    return np.where(np.abs(eta) <= 2.0, 0.5 - 0.25 * np.abs(eta), 0.0)


def pixel_temperature_error(pixel_size, frame_rate):
    """Eqs. (6.13)-(6.20): ΔT = <η²> (pF)²/4 = (pF)²/6, the granular temperature added by
    relocating every centre to the centre of its pixel (x̃ = x + ½pξ, ξ uniform on [-1, 1],
    6.13-6.14) in a velocity measured from two frames, ũ = u + ½ηpF (6.15); the mean is
    unchanged, Δu = 0 (6.19). Valid when the distribution of the displacement u/F spans many
    pixels (√T/F ≳ p): then the fractional pixel offset of the displacement is uniform and
    ΔT = p²F² <φ(1-φ)> = (pF)²/6 exactly, even though ξ₀ and ξ₁ are not independent.
    The same for the y-components."""
    return (np.asarray(pixel_size, dtype=float) * np.asarray(frame_rate, dtype=float)) ** 2 / 6.0


def pixel_relative_error(p_over_d, F_over_F0, T_star):
    """Eq. (6.22) over T*: ΔT_xx/T_xx = (2/3)(p/d · F/F₀)²/T*, with F₀ = U/(d/2) (6.21) and
    T* = T/U²."""
    return 2.0 / 3.0 * (np.asarray(p_over_d) * np.asarray(F_over_F0)) ** 2 / np.asarray(T_star)


def regression_temperature_error(pixel_size, frame_rate, n_frames):
    """The sub-pixel/regression remark after (6.22): a collision-free straight trajectory seen in
    n frames, its velocity fitted by least squares through n positions each off by ½pξ
    (variance p²/12): ΔT = p²/(12 Δt² Σ(k - k̄)²) = (pF)²/(n(n² - 1)); n = 2 is (6.20)."""
    n = np.asarray(n_frames, dtype=float)
    return (np.asarray(pixel_size) * np.asarray(frame_rate)) ** 2 / (n * (n**2 - 1.0))


def pixel_error_lower_bound(effective_pixel_size, f_coll):
    """Eq. (6.23): ΔT > (1/6)(p′ f_coll)², the least pixel error of a velocity inferred over a
    collision-free stretch: the effective frame rate cannot fall below f_coll, p′ the effective
    (sub-pixel) resolution."""
    return (np.asarray(effective_pixel_size) * np.asarray(f_coll)) ** 2 / 6.0


def collision_frequency(nu, T, d, G=None, radial_distribution: str = "carnahan_starling_torquato"):
    """Eqs. (6.24) = (7.9): f_coll = (24/√π) G(ν) √T/d, the collision frequency of one sphere in
    the kinetic theory (G = ν g₀; pass ``G`` or the radial distribution's name)."""
    G = radial_G(nu, radial_distribution) if G is None else np.asarray(G, dtype=float)
    return 24.0 / SQRT_PI * G * np.sqrt(np.asarray(T, dtype=float)) / np.asarray(d, dtype=float)


# ------------------------------------------------------------------ (6.25)-(6.30)
def collision_factor(alpha):
    """Eqs. (6.25)-(6.30): T̃/T = 1 - α/3, α = f_coll Δt (6.25): a fraction α of the spheres
    collides once between two frames at a uniform instant ξΔt, and reports
    ũᶜ = ξu_a + (1 - ξ)u_b (6.26) with T̃ᶜ = (2/3)T (6.29) for independent pre- and post-collision
    velocities; the mean is unchanged (6.28). Valid for α < 1 (``COLLISION_VALIDITY``): at
    most one collision per interval."""
    return 1.0 - np.asarray(alpha, dtype=float) / 3.0


def poisson_collision_factor(alpha):
    """The model of (6.26)-(6.29) with every collision counted: collisions a Poisson process of
    rate f_coll, independent velocities between them, so the measured velocity is the
    time-weighted mean of the segments: T̃/T = <Σ τᵢ²>/Δt² = 2(α - 1 + e^{-α})/α².
    = 1 - α/3 + α²/12 - … (6.30 to first order), and above (6.30) for every α > 0: one
    sphere colliding twice errs less than two spheres colliding once, as §6.2.3 says."""
    a = np.asarray(alpha, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        exact = 2.0 * (a - 1.0 + np.exp(-a)) / a**2
    return np.where(a < 1e-4, 1.0 - a / 3.0 + a**2 / 12.0, exact)


# ------------------------------------------------------------------ (6.31)-(6.35)
def mean_interval(sample_mean, sample_variance, N, confidence=0.8):
    """Eq. (6.31): u_x = u_s ± a(C, N) s/√N, s² the sample variance of N Gaussian samples and
    a = t_{(1+C)/2, N-1} the Student-t quantile (a → 1.282 at C = 80%, N → ∞). Returns (lo, hi)."""
    N = np.asarray(N, dtype=float)
    a = stats.t.ppf(0.5 * (1.0 + confidence), N - 1.0)
    half = a * np.sqrt(np.asarray(sample_variance) / N)
    return np.asarray(sample_mean) - half, np.asarray(sample_mean) + half


def temperature_interval(sample_variance, N, confidence=0.8):
    """Eq. (6.32), restored: (N - 1)s²/c(C, N) ≤ T_xx ≤ (N - 1)s²/b(C, N), s² the sample variance
    (σ_s,xx of the thesis), b and c the (1 - C)/2 and (1 + C)/2 quantiles of χ² with N - 1
    degrees of freedom. Returns (lo, hi)."""
    N = np.asarray(N, dtype=float)
    b = stats.chi2.ppf(0.5 * (1.0 - confidence), N - 1.0)
    c = stats.chi2.ppf(0.5 * (1.0 + confidence), N - 1.0)
    ss = (N - 1.0) * np.asarray(sample_variance)
    return ss / c, ss / b


def large_sample_coefficients(N, z=1.282):
    """The large-N forms printed after (6.32) for C = 80% (z = 1.282): a ≈ z,
    b ≈ (√(2N - 3) - z)²/2, c ≈ (√(2N - 3) + z)²/2 (Fisher's approximation of the χ²
    quantiles with N - 1 degrees of freedom)."""
    r = np.sqrt(2.0 * np.asarray(N, dtype=float) - 3.0)
    return z, (r - z) ** 2 / 2.0, (r + z) ** 2 / 2.0


def strip_temperature_error(shear_rate, width):
    """Eqs. (6.33)-(6.35), restored with the strip average (1/δ)∫: in a strip of width δ
    across a uniform shear γ = ∂u_x/∂y, ũ_x = u_x (6.33), T̃_yy = T_yy (6.34) and
    T̃_xx = T_xx + (1/δ) ∫_{-δ/2}^{δ/2} γ² y² dy = T_xx + γ²δ²/12 (6.35)."""
    return (np.asarray(shear_rate, dtype=float) * np.asarray(width, dtype=float)) ** 2 / 12.0


# ---------------------------------------------------------------- (6.36), combined
def window_arguments(F_over_F0, Ltr_over_d, u_star, T_star):
    """Eq. (6.36): U±/√(2T) = ((F/F₀)(2L_tr/d) ± u*_x)/√(2T*), the tracking window in the groups
    of the frame-rate trade-off (U_tr = L_tr F and F₀ = 2U/d, so U_tr/U = (F/F₀)(2L_tr/d));
    u*_x = u_x/U, T* = T/U². Returns (U₋/√(2T), U₊/√(2T))."""
    Utr = np.asarray(F_over_F0) * 2.0 * np.asarray(Ltr_over_d)
    r = np.sqrt(2.0 * np.asarray(T_star))
    return (Utr - np.asarray(u_star)) / r, (Utr + np.asarray(u_star)) / r


def measured_moments(u_x, T, *, U_tr, pixel_noise=0.0, alpha=0.0, d_shear=0.0, G=1.0, window="circle",
                     collisions="single") -> WindowMoments:
    """All the errors of §6.2 at once, at one point of the flow: what a camera reports of a
    local distribution (6.6) with mean (u_x, 0) and temperature T.

    The velocity a tracker sees is the displacement over Δt: collisions blur it to
    T (1 - α/3) (6.30; ``collisions="poisson"`` for :func:`poisson_collision_factor`, "none"),
    pixels add ``pixel_noise`` = (pF)²/6 (6.20) to each component, and the tracker keeps the
    displacements shorter than L_tr, abs(ṽ) ≤ U_tr (``window`` "circle", 6.5, or the square
    "rectangle", 6.7; U_tr = ∞ keeps everything) — applied in that order to a Gaussian of that variance whose C_x C_y
    correlation is the one of (6.6), averaged by the collisions. Each error alone is its own
    equation: pixel_noise = 0, alpha = 0 gives (6.9)-(6.12); U_tr → ∞ gives T(1 - α/3) + (pF)²/6.
    """
    factor = {"single": collision_factor, "poisson": poisson_collision_factor,
              "none": lambda a: np.ones_like(np.asarray(a, dtype=float))}[collisions](alpha)
    # (6.30) reaches 0 at α = 3, far outside its validity (α < 1): it is not let go negative
    factor = np.maximum(factor, 0.0)
    T_seen = np.asarray(T, dtype=float) * factor + np.asarray(pixel_noise, dtype=float)
    u_x, T, T_seen, U_tr = np.broadcast_arrays(np.asarray(u_x, dtype=float), np.asarray(T, dtype=float), T_seen,
                                               np.asarray(U_tr, dtype=float))
    # a measured spread of zero (T = 0, or collisions blurring it away with p = 0) is the limit
    # T → 0 of the window: every sphere moves at u_x, kept if |u_x| ≤ U_tr; otherwise the kept
    # ones crowd at the window's edge, as circle_window finds in a tail
    sharp = T_seen <= 0.0
    T_win = np.where(sharp, 1.0, T_seen)
    # the covariance -k T² of (6.6) is averaged by collisions like T and untouched by pixel noise
    d_shear_seen = np.asarray(d_shear, dtype=float) * factor * np.sqrt(np.where(sharp, 0.0, T / T_win))
    if np.all(np.isinf(U_tr)):  # no tracking limit: nothing is lost
        one = np.ones(u_x.shape)
        return WindowMoments(one, u_x * one, 0.0 * one, T_seen * one, T_seen * one)
    if window == "rectangle":
        m = rectangle_window(u_x, T_win, U_tr, d_shear_seen, G)
    else:
        m = circle_window(u_x, T_win, U_tr, d_shear_seen, G)
    if not np.any(sharp):
        return m
    zero = np.zeros(u_x.shape)
    return WindowMoments(np.where(sharp, (np.abs(u_x) <= U_tr).astype(float), m.acceptance),
                         np.where(sharp, np.clip(u_x, -U_tr, U_tr), m.u_x), np.where(sharp, zero, m.u_y),
                         np.where(sharp, zero, m.T_xx), np.where(sharp, zero, m.T_yy))


def relative_errors(F_over_F0, *, u_star, T_star, G, d_over_p, Ltr_over_d, window="rectangle") -> dict:
    """The relative errors in T_xx against the frame rate F/F₀ (Fig. 6.5): each contribution
    alone and all together, with u* = u_x/U, T* = T/U², G = ν g₀(ν), d/p pixels per diameter
    and L_tr/d:

    - "tracking": T̃_xx/T - 1 of (6.11) with the window (6.36) (``window`` "circle" for 6.5);
    - "pixel": (6.22)/T*;
    - "collisions": -α/3 (6.30), α = f_coll/F = (24/√π) G √T*/(2F/F₀) by (6.24) and (6.21);
    - "combined": :func:`measured_moments` with all three;
    - "alpha": α, valid below 1.
    """
    F = np.asarray(F_over_F0, dtype=float)
    Utr = F * 2.0 * Ltr_over_d
    alpha = 24.0 / SQRT_PI * G * math.sqrt(T_star) / (2.0 * F)
    noise = pixel_relative_error(1.0 / d_over_p, F, T_star) * T_star
    seen = {"tracking": measured_moments(u_star, T_star, U_tr=Utr, window=window),
            "combined": measured_moments(u_star, T_star, U_tr=Utr, pixel_noise=noise, alpha=alpha, window=window)}
    return {"tracking": seen["tracking"].T_xx / T_star - 1.0, "pixel": noise / T_star,
            "collisions": collision_factor(alpha) - 1.0, "combined": seen["combined"].T_xx / T_star - 1.0,
            "alpha": alpha}

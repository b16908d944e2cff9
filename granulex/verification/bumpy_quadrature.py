r"""Direct quadrature of the bumpy-wall collision integrals (2.1)-(2.2), no expansion in θ or slip.

Formulation
-----------
Wall of parallel cylinders (thesis §2.1, Fig. 2.1); ``N`` inward normal, ``t`` along the wall
across the cylinders, ``j`` along them. The contact direction at contact angle ``k`` is
``k = sin k t + cos k N`` with ``-θ ≤ k ≤ θ`` and ``sin θ = (d + s)/(d + σ)``. The wall moves
with ``v = v t`` relative to the mean flow, ``g = v − C`` and ``g·k = v sin k − C·k``.

The velocity distribution is the **Maxwellian part** of (2.3)-(2.4): the velocity-gradient
corrections are switched off (``η_i = 0`` and ``D̂ = 0``, i.e. ``Λ = 1`` in (2.9)), so
``f = n (2πT)^{-3/2} exp(−C²/2T)``. Then only ``ζ = −C·k ~ N(0, T)`` matters and, with
``m = v sin k / √T`` and ``X ~ N(0, 1)``, the velocity integrals (2.7)-(2.8) are the partial
Gaussian moments

    ψ(k) = E[(X + m)² ; X + m ≥ 0] = (1 + m²) Φ(m) + m φ(m),
    φ(k) = E[(X + m)³ ; X + m ≥ 0] = (m³ + 3m) Φ(m) + (m² + 2) φ(m),

(Φ, φ the standard normal cdf and pdf; these are (2.12)-(2.13) with η₂ = D₂₂ = 0, *not*
expanded in sin k). They are then integrated over ``k`` with the thesis's normalisation
(2.5)-(2.6), ``ασ̄ = 1/(2 sin θ)``:

    M = ½(1 + e_w) ρχT · (1/sin θ) ∫ k ψ(k) dk,
    D = ½(1 − e_w²) ρχT^{3/2} · (1/(2 sin θ)) ∫ φ(k) dk,

so that ``N = M·N``, ``S = M·t``, ``Q = M·v − D = v S − D`` and

    S/N = ∫ sin k ψ dk / ∫ cos k ψ dk,
    Q/(N√T) = [ (v/√T) ∫ sin k ψ dk − ((1 − e_w)/2) ∫ φ dk ] / ∫ cos k ψ dk,

which are directly comparable with (2.20) and with (2.21) divided by the normal part of
(2.18) (``BumpyFrictionlessWall.stress_ratio`` and ``.energy_flux`` at ``w = √T = 1``).

Two facts follow from the symmetry ψ(m) + ψ(−m) = 1 + m² (exact) and are checked by the
tests: the normal part of (2.18), ``N = ½(1 + e_w)ρχT(1 + v² sin²θ/(3T))``, is exact for the
Maxwellian part; all the truncation error of (2.20) sits in the shear stress ``S``.
The k-integrals use Gauss–Legendre quadrature (96 nodes) on ``[0, θ]`` after folding
``k → −k`` (the integrand varies on a scale ``√T/v`` about ``k = 0``, where the nodes
cluster), or ``scipy.integrate.quad`` on ``[−θ, 0]`` and ``[0, θ]`` (``method="quad"``); the
two agree to ~1e-14.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import integrate, special

from ..core import registry

SQRT_2_PI = np.sqrt(2.0 / np.pi)
_PDF0 = 1.0 / np.sqrt(2.0 * np.pi)

#: the two geometries of the caption of thesis Fig. 2.2 (lengths in units of σ), e_w = 0.96
FIG_2_2_GEOMETRIES = ({"label": r"$\sigma = d = 2,\ s = 0$", "bump_diameter": 1.0, "gap": 0.0},
                      {"label": r"$\sigma = 2,\ d = 3.2,\ s = 0$", "bump_diameter": 1.6, "gap": 0.0})
FIG_2_2_RESTITUTION = 0.96


# ----------------------------------------------------------------------------- velocity integrals
def _pdf(m):
    return _PDF0 * np.exp(-0.5 * m * m)


def psi(m):
    """(2.7) with Λ = 1: E[(X + m)²; X + m ≥ 0], X ~ N(0, 1), m = v·k/√T."""
    m = np.asarray(m, dtype=float)
    return (1.0 + m * m) * special.ndtr(m) + m * _pdf(m)


def phi(m):
    """(2.8) with Λ = 1: E[(X + m)³; X + m ≥ 0], X ~ N(0, 1), m = v·k/√T."""
    m = np.asarray(m, dtype=float)
    return (m**3 + 3.0 * m) * special.ndtr(m) + (m * m + 2.0) * _pdf(m)


def psi_phi_by_quadrature(m: float) -> tuple[float, float]:
    """ψ and φ by direct 1-D quadrature over ζ = −C·k (cross-check of the closed forms above)."""
    def moment(n):
        f = lambda x: (x + m) ** n * _pdf(x)  # noqa: E731
        return integrate.quad(f, -m, np.inf, epsabs=0.0, epsrel=1e-13, limit=200)[0]

    return moment(2), moment(3)


# ----------------------------------------------------------------------------- contact-angle integrals
def _legendre(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return x, w


def wall_integrals(v_over_sqrtT, sin_theta: float, *, method: str = "gauss", nodes: int = 96) -> dict:
    """The three dimensionless contact-angle integrals (Maxwellian part, T = 1):

    ``normal``      = (1/sin θ) ∫ cos k ψ dk = M·N / (½(1 + e_w)ρχT),
    ``tangential``  = (1/sin θ) ∫ sin k ψ dk = M·t / (½(1 + e_w)ρχT),
    ``dissipation`` = (1/(2 sin θ)) ∫ φ dk   = D / (½(1 − e_w²)ρχT^{3/2}).

    ``v_over_sqrtT`` may be an array (``method="gauss"``, vectorised) or a scalar (``"quad"``).
    """
    s = float(sin_theta)
    if not 0.0 < s <= 1.0:
        raise ValueError(f"sin θ must lie in (0, 1], got {s}")
    th = float(np.arcsin(s))
    if method == "gauss":
        w = np.asarray(v_over_sqrtT, dtype=float)
        x, wt = _legendre(nodes)
        # ∫_{−θ}^{θ} h(k) dk = ∫_0^θ [h(k) + h(−k)] dk, Gauss–Legendre on [0, θ] (nodes cluster at
        # k = 0, where the integrand varies on the scale √T/v); folding makes S exactly odd in v
        k = 0.5 * th * (x + 1.0)
        wk = 0.5 * th * wt
        m = w[..., None] * np.sin(k)
        p_plus, p_minus = psi(m), psi(-m)
        return {"normal": ((p_plus + p_minus) * np.cos(k)) @ wk / s,
                "tangential": ((p_plus - p_minus) * np.sin(k)) @ wk / s,
                "dissipation": (phi(m) + phi(-m)) @ wk / (2.0 * s)}
    if method == "quad":
        w = float(v_over_sqrtT)
        opts = dict(epsabs=0.0, epsrel=1e-13, limit=200)

        def q(fun):
            return sum(integrate.quad(fun, a, b, **opts)[0] for a, b in ((-th, 0.0), (0.0, th)))

        return {"normal": q(lambda k: np.cos(k) * psi(w * np.sin(k))) / s,
                "tangential": q(lambda k: np.sin(k) * psi(w * np.sin(k))) / s,
                "dissipation": q(lambda k: phi(w * np.sin(k))) / (2.0 * s)}
    raise ValueError(f"method must be 'gauss' or 'quad', got {method!r}")


def _ratios(ints, w, e_w):
    stress_ratio = ints["tangential"] / ints["normal"]
    flux = (w * ints["tangential"] - (1.0 - e_w) * ints["dissipation"]) / ints["normal"]
    return stress_ratio, flux


def collision_moments(v_over_sqrtT, sin_theta: float, e_w: float, *, method: str = "gauss"):
    """Exact (quadrature, Maxwellian part) ``(S/N, Q/(N√T))`` of a bumpy frictionless wall.

    ``S/N = M·t / M·N`` and ``Q/(N√T) = (M·v − D)/(N√T)``; comparable with (2.20) and with
    (2.21)/(normal part of (2.18)). Vectorised over ``v_over_sqrtT`` for ``method="gauss"``.
    """
    if not 0.0 < e_w <= 1.0:
        raise ValueError(f"e_w must lie in (0, 1], got {e_w}")
    if method == "quad" and np.ndim(v_over_sqrtT):
        out = np.array([collision_moments(v, sin_theta, e_w, method="quad") for v in np.ravel(v_over_sqrtT)])
        shape = np.shape(v_over_sqrtT)
        return out[:, 0].reshape(shape), out[:, 1].reshape(shape)
    w = np.asarray(v_over_sqrtT, dtype=float) if method == "gauss" else float(v_over_sqrtT)
    sr, q = _ratios(wall_integrals(w, sin_theta, method=method), w, e_w)
    if np.ndim(sr) == 0:
        return float(sr), float(q)
    return sr, q


def sphere_wall_integrals(v_over_sqrtT: float, sin_theta: float, *, azimuths: int = 720) -> dict:
    """The integrals of :func:`wall_integrals` for a wall of spherical caps (contact directions
    k = (sin k cos φ, cos k, sin k sin φ), dΩ = sin k dk dφ over k ≤ θ, normalisation
    n_A π σ̄² sin²θ = 1 as for (2.24)-(2.25)):

    ``normal``      = (2/(π sin²θ)) ∫∫ cos k ψ dΩ,
    ``tangential``  = (2/(π sin²θ)) ∫∫ sin k cos φ ψ dΩ,
    ``dissipation`` = (1/(π sin²θ)) ∫∫ φ₃ dΩ,

    with ψ and φ₃ of m = (v/√T) sin k cos φ. Reference evaluation, unfolded: the periodic
    azimuthal integral by the trapezoidal rule (``azimuths`` points, spectrally accurate),
    the polar one adaptively (scipy.integrate.quad_vec, relative tolerance 1e-12)."""
    s = float(sin_theta)
    if not 0.0 < s <= 1.0:
        raise ValueError(f"sin θ must lie in (0, 1], got {s}")
    th = float(np.arcsin(s))
    a = float(v_over_sqrtT)
    phi_ = np.linspace(0.0, 2.0 * np.pi, azimuths, endpoint=False)
    dphi = 2.0 * np.pi / azimuths
    cphi = np.cos(phi_)

    def integrand(k):
        m = a * np.sin(k) * cphi
        p2, p3 = psi(m), phi(m)
        return np.sin(k) * dphi * np.array([np.cos(k) * p2.sum(), np.sin(k) * (cphi * p2).sum(), p3.sum()])

    total = integrate.quad_vec(integrand, 0.0, th, epsabs=0.0, epsrel=1e-12)[0]
    scale = 1.0 / (np.pi * s * s)
    return {"normal": 2.0 * scale * total[0], "tangential": 2.0 * scale * total[1], "dissipation": scale * total[2]}


def sphere_collision_moments(v_over_sqrtT: float, sin_theta: float, e_w: float) -> tuple[float, float]:
    """Exact (reference quadrature, Maxwellian part) ``(S/N, Q/(N√T))`` of a bumpy
    frictionless wall of spheres; comparable with (2.24)-(2.25)."""
    sr, q = _ratios(sphere_wall_integrals(v_over_sqrtT, sin_theta), float(v_over_sqrtT), e_w)
    return float(sr), float(q)


def monte_carlo_integrals(v_over_sqrtT: float, sin_theta: float, samples: int = 1_000_000, seed: int = 0) -> dict:
    """The integrals of :func:`wall_integrals` by Monte Carlo over the full 3-D velocity space.

    Independent of the 1-D reduction: samples C ~ Maxwellian(T = 1) in the (t, N, j) frame and
    k uniformly in [−θ, θ], builds the vectors k = (sin k, cos k, 0) and g = v t − C, and keeps
    the approaching pairs g·k ≥ 0. Returns means and standard errors (keys ``*_se``).
    """
    rng = np.random.default_rng(seed)
    th = float(np.arcsin(sin_theta))
    C = rng.standard_normal((samples, 3))
    k = rng.uniform(-th, th, samples)
    kv = np.stack([np.sin(k), np.cos(k), np.zeros_like(k)], axis=1)
    g = np.array([v_over_sqrtT, 0.0, 0.0]) - C
    gk = np.einsum("ij,ij->i", g, kv)
    gk = np.where(gk >= 0.0, gk, 0.0)
    out = {}
    for name, vals, scale in (("normal", kv[:, 1] * gk**2, 2 * th / sin_theta),
                              ("tangential", kv[:, 0] * gk**2, 2 * th / sin_theta),
                              ("dissipation", gk**3, th / sin_theta)):
        out[name] = scale * vals.mean()
        out[name + "_se"] = scale * vals.std(ddof=1) / np.sqrt(samples)
    return out


# ----------------------------------------------------------------------------- closed forms
def closed_form_wall(sin_theta: float, e_w: float):
    """A :class:`BumpyFrictionlessWall` with the given sin θ (gap 0, d/σ = sin θ/(1 − sin θ))."""
    # resolved by name through the plug-in registry: granulex never imports a plug-in
    BumpyFrictionlessWall = registry.resolve("granulex.walls", "bumpy_frictionless")
    s = float(sin_theta)
    wall = BumpyFrictionlessWall(1.0, 1.0, e_w) if s == 1.0 else BumpyFrictionlessWall(s / (1.0 - s), 0.0, e_w)
    assert abs(wall.sin_theta - s) < 1e-12
    return wall


def closed_form_moments(v_over_sqrtT, sin_theta: float, e_w: float):
    """(2.20) and (2.21)/N of (2.18), from the registered wall ``bumpy_frictionless``
    (``granulex.geometries.walls.BumpyFrictionlessWall``)."""
    wall = closed_form_wall(sin_theta, e_w)
    w = np.asarray(v_over_sqrtT, dtype=float)
    sr, q = wall.stress_ratio(w, 1.0), wall.energy_flux(w, 1.0)
    return (float(sr), float(q)) if np.ndim(sr) == 0 else (sr, q)


def richman_chou_moments(v_over_sqrtT, sin_theta: float, e_w: float):
    """Linear small-slip theory (Richman & Chou): the linear-in-slip limit of (2.20) with N
    independent of slip, S/N = √(2/π)(θ csc θ − cos θ) v/√T, and
    Q/(N√T) = √(2/π)[(θ csc θ − cos θ) v²/T − θ csc θ (1 − e_w)] with N = ½(1 + e_w)ρχT."""
    s = float(sin_theta)
    th = np.arcsin(s)
    a = th / s - np.cos(th)
    w = np.asarray(v_over_sqrtT, dtype=float)
    return SQRT_2_PI * a * w, SQRT_2_PI * (a * w * w - th / s * (1.0 - e_w))


def large_slip_stress_ratio(sin_theta: float) -> float:
    """lim_{v/√T→∞} of the quadrature S/N: only the faces with sin k > 0 are hit and ψ → m²,
    so S/N → 3∫₀^θ sin³k dk / sin³θ = 3(2/3 − cos θ + cos³θ/3)/sin³θ (≈ 3 sin θ/4 at small θ)."""
    s = float(sin_theta)
    c = np.sqrt(1.0 - s * s)
    # 2/3 − c + c³/3 = (1 − c)²(2 + c)/3, written without cancellation
    return float((1.0 - c) ** 2 * (2.0 + c) / s**3)


def leading_stress_ratio_error(v_over_sqrtT, sin_theta: float):
    """Leading term of (quadrature − closed form) for S/N: the m³/(3√(2π)) term of ψ dropped by
    (2.16)-(2.18) [the thesis prints it with a minus sign; it is +], divided by the exact N:
    (v/√T)³ ∫ sin⁴k dk / (3√(2π) sin θ (1 + v² sin²θ/(3T))) ≈ (2/15)(v/√T)³ sin⁴θ/√(2π)."""
    s = float(sin_theta)
    th = np.arcsin(s)
    w = np.asarray(v_over_sqrtT, dtype=float)
    i4 = 0.75 * th - 0.5 * np.sin(2 * th) + np.sin(4 * th) / 16.0  # ∫_{−θ}^{θ} sin⁴k dk
    return _PDF0 * w**3 * i4 / (3.0 * s) / (1.0 + (w * s) ** 2 / 3.0)


# ----------------------------------------------------------------------------- error table
def _relative(closed, exact, floor):
    closed, exact = np.asarray(closed, float), np.asarray(exact, float)
    den = np.maximum(np.abs(exact), floor)
    with np.errstate(invalid="ignore", divide="ignore"):
        err = (closed - exact) / den
    return np.where((den == 0.0) & (closed == exact), 0.0, err)


def flux_floor(sin_theta: float, e_w: float) -> float:
    """|Q/(N√T)| at zero slip, √(2/π)(1 − e_w)θ csc θ: the floor of the flux-error denominator."""
    th = np.arcsin(sin_theta)
    return float(SQRT_2_PI * (1.0 - e_w) * th / sin_theta)


def expansion_error_table(v_grid, sin_theta_grid, e_w: float) -> list[dict]:
    """Closed forms (2.20)-(2.21) against the quadrature on a grid of v/√T and sin θ.

    Errors are signed and relative, ``(closed − exact)/|exact|``; for the flux the denominator
    is ``max(|exact|, √(2/π)(1 − e_w)θ csc θ)`` so that the error stays meaningful near the slip
    at which Q changes sign. Both errors are 0 where both values vanish (S/N at v = 0).
    """
    rows = []
    v_grid = np.atleast_1d(np.asarray(v_grid, dtype=float))
    for s in np.atleast_1d(np.asarray(sin_theta_grid, dtype=float)):
        ex_sr, ex_q = collision_moments(v_grid, s, e_w)
        cf_sr, cf_q = closed_form_moments(v_grid, s, e_w)
        e_sr = _relative(cf_sr, ex_sr, 0.0)
        e_q = _relative(cf_q, ex_q, flux_floor(s, e_w))
        for i, v in enumerate(v_grid):
            rows.append({"v_over_sqrtT": float(v), "sin_theta": float(s),
                         "exact_stress_ratio": float(ex_sr[i]), "closed_form_stress_ratio": float(cf_sr[i]),
                         "stress_ratio_error": float(e_sr[i]), "exact_flux": float(ex_q[i]),
                         "closed_form_flux": float(cf_q[i]), "flux_error": float(e_q[i])})
    return rows


# ----------------------------------------------------------------------------- figures
def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def figure_expansion_error(path, e_w: float = FIG_2_2_RESTITUTION, *, v_max: float = 5.0,
                           sin_theta_range: tuple[float, float] = (0.1, 0.8)):
    """Heat maps of |relative error| of (2.20) and of (2.21)/N versus the quadrature over
    v/√T ∈ [0, v_max] and sin θ ∈ sin_theta_range, with the 1 % and 10 % contours."""
    plt = _pyplot()
    from matplotlib.colors import LogNorm

    v = np.linspace(0.0, v_max, 126)
    s = np.linspace(*sin_theta_range, 71)
    rows = expansion_error_table(v, s, e_w)
    e_sr = np.abs(np.array([r["stress_ratio_error"] for r in rows])).reshape(len(s), len(v))
    e_q = np.abs(np.array([r["flux_error"] for r in rows])).reshape(len(s), len(v))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True)
    norm = LogNorm(1e-4, 1.0)
    for ax, err, title in ((axes[0], e_sr, r"stress ratio $S/N$, Eq. (2.20)"),
                           (axes[1], e_q, r"heat flux $Q/(N\sqrt{T})$, Eq. (2.21)")):
        im = ax.pcolormesh(v, s, np.clip(err, 1e-4, 1.0), norm=norm, cmap="viridis", shading="auto")
        cs = ax.contour(v, s, err, levels=[0.01, 0.1], colors=["w", "r"], linewidths=1.4)
        ax.clabel(cs, fmt={0.01: "1%", 0.1: "10%"}, fontsize=9)
        ax.plot(np.sqrt(3.0) / s[np.sqrt(3.0) / s <= v_max], s[np.sqrt(3.0) / s <= v_max], "k--", lw=1,
                label=r"$v/\sqrt{T} = \sqrt{3}/\sin\theta$ (max. of 2.20)")
        ax.set_xlabel(r"$v/\sqrt{T}$")
        ax.set_ylabel(r"$\sin\theta$")
        ax.set_title(title, fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(im, ax=axes, label="|closed form − quadrature| / |quadrature|")
    fig.suptitle(f"Truncation error of the bumpy-wall closed forms (Maxwellian part, $e_w$ = {e_w:g})", fontsize=11)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return Path(path)


def figure_2_2(path, *, v_max: float = 8.0):
    """Thesis Fig. 2.2 without the simulation data: S/N (top) and Q/(N√T) (bottom) versus
    v/√T for the two geometries of the caption (e_w = 0.96): the large-slip closed forms
    (2.20)-(2.21) (solid), the linear theory of Richman & Chou (dashed) and the quadrature of
    (2.1)-(2.2) with the Maxwellian part of the distribution (dotted, markers)."""
    plt = _pyplot()
    v = np.linspace(0.0, v_max, 321)
    e_w = FIG_2_2_RESTITUTION
    fig, (top, bot) = plt.subplots(2, 1, figsize=(6.4, 8.2), sharex=True, constrained_layout=True)
    qmax = 0.0
    for geo, color, marker in zip(FIG_2_2_GEOMETRIES, ("C0", "C3"), ("o", "s")):
        s = (geo["bump_diameter"] + geo["gap"]) / (geo["bump_diameter"] + 1.0)
        cf_sr, cf_q = closed_form_moments(v, s, e_w)
        rc_sr, rc_q = richman_chou_moments(v, s, e_w)
        ex_sr, ex_q = collision_moments(v, s, e_w)
        lab = geo["label"] + rf", $\sin\theta$ = {s:.3f}"
        top.plot(v, cf_sr, "-", color=color, label=lab + ": Eq. (2.20)")
        top.plot(v, rc_sr, "--", color=color, label="Richman & Chou (linear)")
        top.plot(v, ex_sr, ":", color=color, marker=marker, markevery=20, mfc="none",
                 label="quadrature of (2.1)")
        top.axhline(large_slip_stress_ratio(s), color=color, lw=0.6, alpha=0.6)
        bot.plot(v, cf_q, "-", color=color, label=lab + ": Eq. (2.21)")
        bot.plot(v, rc_q, "--", color=color, label="Richman & Chou (linear)")
        bot.plot(v, ex_q, ":", color=color, marker=marker, markevery=20, mfc="none",
                 label="quadrature of (2.1)-(2.2)")
        qmax = max(qmax, float(np.max(ex_q)))
    top.set_ylabel(r"$S/N$")
    top.set_ylim(0.0, 0.8)
    top.legend(fontsize=7, loc="upper left")
    top.set_title(r"Smooth bumpy boundary, $e_w = 0.96$ (thin lines: quadrature limit $v/\sqrt{T}\to\infty$)",
                  fontsize=9)
    bot.set_ylabel(r"$Q/(N\sqrt{T})$")
    bot.set_xlabel(r"$v/\sqrt{T}$")
    bot.set_ylim(-0.3, 1.1 * qmax)
    bot.axhline(0.0, color="k", lw=0.5)
    bot.legend(fontsize=7, loc="upper left")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return Path(path)

"""Figures 7.1, 7.3, 7.4 and 7.5 of thesis Chapter 7, drawn from the theory
(``granulex figure 7.1`` …; docs/design.md, docs/gallery.md).

The thesis's simulation and numerical data behind Figs. 7.3-7.5 are not available; what is
drawn is what follows from the theory, with every parameter a caption omits chosen here and
stated in the function's docstring:

* 7.1: T^½/(Γσ) of steady simple shear against St, Eq. (7.4), and its limits (7.5), (7.6);
* 7.3: the relaxation time (7.24) against [(1 + 4G) T̄*_ss^½]⁻¹, with the steady states of
  the nine simulations of Figs. 7.2-7.3 solved by granulex;
* 7.4: the residual-acceleration coefficient c(ν) of (7.37): the fit (7.38), the simple
  analysis (7.32) + (7.36), and granulex's integration of (7.26)-(7.28) in the Appendix E
  channel, with the centre-line velocity change against Fr_x/T*^½;
* 7.5: the relative change of the gas flow rate (7.49) with the fit (7.50) for ε_drag = 20%.
"""

from __future__ import annotations

import math
import textwrap
import warnings

import numpy as np

from ..progress import steps
from . import criteria as C

FIG_7_1 = {"nu": 0.3, "e_eff": 0.8, "rho_g": 1.29e-3, "rho_s": 6.71, "eps_m": 0.01}  # its caption (g/cm³)
# Figs. 7.2-7.3 (caption of 7.2): H/σ = 6.4, d_i = 3, d_o = σ = 2 (mm), s_i = s_o = 0, µ = 0.1,
# β0 = 0.4; ν̄ = 0.23, 0.33, 0.43 and e = 0.75, 0.85, 0.95.
FIG_7_3 = {"H_over_sigma": 6.4, "sigma_mm": 2.0, "d_inner_mm": 3.0, "d_outer_mm": 2.0, "friction": 0.1,
           "tangential_restitution": 0.4, "nu_bar": (0.23, 0.33, 0.43), "restitution": (0.75, 0.85, 0.95)}
# Appendix E: R_i = 210, R_o = 228 mm at the bump centres, d_i = d_o = 2 mm, s_i = 1 mm, s_o = 0,
# σ = 2 mm, ρ_s = 6.71 g/cm³ (Nitinol): H = R_o − R_i − σ − (d_i + d_o)/2 = 14 mm = 7σ.
APPENDIX_E_CELL = {"bump_centre_separation_mm": 18.0, "sigma_mm": 2.0, "d_mm": 2.0, "s_inner_mm": 1.0,
                   "s_outer_mm": 0.0, "density": "6.71 g/cm^3"}
# Impact properties for Fig. 7.4 (the thesis does not give those of its integrations):
# "nitinol": species B of Fig. 3.12, the thesis's Nitinol spheres on the bumpy boundaries of
# its cell (e = 0.92, µ = 0.22, β0 = 0.25; walls e_w = 0.86, µ_w = 0.15, β0w = 0.68);
# "nearly elastic": frictionless spheres and walls with e = e_w = 0.95.
IMPACTS_7_4 = {
    "Nitinol (Fig. 3.12)": {"sphere": (0.92, 0.22, 0.25), "wall": (0.86, 0.15, 0.68)},
    "e = e_w = 0.95, frictionless": {"sphere": (0.95, 0.0, 0.0), "wall": (0.95, 0.0, 0.0)},
}
NU_7_4 = (0.05, 0.1, 0.2, 0.3, 0.4)  # the range of the fit (7.38)
FR_RATIOS_7_4 = (2.5e-4, 5e-4, 1e-3, 1.5e-3)  # Fr_x/T*^½: Δu*_s up to about the 5% of (7.39) and a little beyond
NU_7_5 = (0.1, 0.2, 0.3, 0.4)
POINTS = 64  # grid intervals: c changes by less than 0.1% from 64 to 128 (docs/design.md)


def _axes(ncols: int, width: float):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, ncols, figsize=(width, 3.9), squeeze=False)
    return fig, axes[0]


def _save(fig, path, title: str) -> None:
    import matplotlib.pyplot as plt

    fig.suptitle(textwrap.fill(title, int(16 * fig.get_figwidth())), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ------------------------------------------------------------------ Fig. 7.1
def figure_7_1(path, St=None) -> dict:
    """Fig. 7.1: T^½/(Γσ) of a steady simple shear against St = Γτ_v: the balance (7.4) (solid),
    St → ∞ (7.5) (dashed) and small St (7.6) (dash-dotted), with the caption's ν = 0.3,
    e_eff = 0.8, ρ_g = 1.29 × 10⁻³, ρ_s = 6.71 (g/cm³), ε_m = 0.01; R_diss of Verberg & Koch
    (4.7). The caption gives no St range: 0.1 ≤ St ≤ 10⁴ spans both limits (Re_T stays ≤ 21,
    inside the fit's 40). Returns the curves."""
    from ...gas import simple_shear as ss

    p = FIG_7_1
    r = p["rho_g"] / p["rho_s"]
    St = np.logspace(-1, 4, 121) if St is None else np.asarray(St, dtype=float)
    x = np.array([ss.fluctuation_velocity(p["nu"], s, density_ratio=r, e_eff=p["e_eff"], eps_m=p["eps_m"]) for s in St])
    large = ss.large_stokes_limit(p["nu"], density_ratio=r, e_eff=p["e_eff"], eps_m=p["eps_m"])
    small = np.array([ss.small_stokes_limit(p["nu"], s, eps_m=p["eps_m"]) for s in St])
    fig, (ax,) = _axes(1, 5.2)
    ax.loglog(St, x, "k-", label="energy balance (7.4)")
    ax.loglog(St, np.full_like(St, large), "k--", label="St → ∞ (7.5)")
    keep = small < 3 * large
    ax.loglog(St[keep], small[keep], "k-.", label="small St (7.6)")
    ax.set_xlabel("St = Γτ_v")
    ax.set_ylabel("$T^{1/2}/(\\Gamma\\sigma)$")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    _save(fig, path, "Fig. 7.1 conditions: ν = 0.3, e_eff = 0.8, ρ_g/ρ_s = 1.29e-3/6.71, ε_m = 0.01")
    return {"St": St, "x": x, "large_St": large, "small_St": small}


# ------------------------------------------------------------------ scenes of the channel
def _channel(*, sigma_mm, d_bottom_mm, d_top_mm, s_bottom_mm, s_top_mm, separation_mm, nu_bar, sphere, wall,
             froude=0.0, density="6.71 g/cm^3"):
    """A periodic channel (no side walls) between bumpy walls moving at ∓U/2, U = 1 m/s."""
    from ...io.scene import Scene

    def side(d, s, speed):
        e, mu, beta = wall
        return {"type": "bumpy", "bump_diameter": f"{d} mm", "bump_gap": f"{s} mm", "restitution": e,
                "friction": mu, "tangential_restitution": beta, "velocity": f"{speed} m/s"}

    e, mu, beta = sphere
    return Scene.from_dict({
        "particles": {"diameter": f"{sigma_mm} mm", "density": density, "restitution": e, "friction": mu,
                      "tangential_restitution": beta},
        "geometry": {"type": "channel", "bump_centre_separation": f"{separation_mm} mm"},
        "walls": {"bottom": side(d_bottom_mm, s_bottom_mm, -0.5), "top": side(d_top_mm, s_top_mm, 0.5)},
        "flow": {"mean_volume_fraction": nu_bar, "froude_number": froude},
        "solver": {"points": POINTS}}, source="granulex.apps.design.figures")


def _solve(scene):
    from ...core.errors import ClosureValidityWarning
    from ...io.api import solve

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClosureValidityWarning)  # the solution records them
        return solve(scene)


def _cell_mean_T(sol) -> float:
    """T̄/U²: the granular temperature averaged across the cell (trapezoid over y/H)."""
    return float(np.trapezoid(sol.sqrtT_over_U**2, sol.y_over_H))


# ------------------------------------------------------------------ Fig. 7.3
def figure_7_3(path, nu_bar=None, restitution=None) -> dict:
    """Fig. 7.3: the relaxation time t_ss U/H against [(1 + 4G) T̄*_ss^½]⁻¹, Eq. (7.24) with its
    constant 42 (line). The thesis's points are discrete-element simulations (not available);
    granulex solves the steady states of their conditions (Fig. 7.2 caption: H/σ = 6.4,
    d_i = 3 mm, d_o = σ = 2 mm, s_i = s_o = 0, µ = 0.1, β0 = 0.4, ν̄ = 0.23, 0.33, 0.43 and
    e = 0.75, 0.85, 0.95), which places each on the line: the relaxation time (7.24)
    predicts for it. Chosen (not in the caption): a periodic channel, bumpy frictional walls
    with the spheres' e, µ and β0, G at ν̄. Returns {(ν̄, e): (x, t_ss U/H)}."""
    p = FIG_7_3
    nus = p["nu_bar"] if nu_bar is None else tuple(nu_bar)
    es = p["restitution"] if restitution is None else tuple(restitution)
    rd = C.closure(None, "radial_distribution")
    separation = p["sigma_mm"] * (p["H_over_sigma"] + 1.0) + 0.5 * (p["d_inner_mm"] + p["d_outer_mm"])
    cases = [(nu, e) for nu in nus for e in es]
    out = {}
    for nu, e in steps(cases, "figure 7.3", label=lambda c: f"ν̄ = {c[0]}, e = {c[1]}"):
        props = (e, p["friction"], p["tangential_restitution"])
        sol = _solve(_channel(sigma_mm=p["sigma_mm"], d_bottom_mm=p["d_inner_mm"], d_top_mm=p["d_outer_mm"],
                              s_bottom_mm=0.0, s_top_mm=0.0, separation_mm=separation, nu_bar=nu, sphere=props,
                              wall=props))
        G = float(rd.G(nu))
        x = 1.0 / ((1.0 + 4.0 * G) * math.sqrt(_cell_mean_T(sol)))
        t = C.relaxation_time(nu, math.sqrt(_cell_mean_T(sol)), wall_speed_difference=1.0, gap=1.0).magnitude
        out[(nu, e)] = (x, float(t))
    fig, (ax,) = _axes(1, 5.2)
    xs = np.array([v[0] for v in out.values()])
    line = np.linspace(0.0, 1.1 * xs.max(), 50)
    ax.plot(line, C.RELAXATION_CONSTANT * line, "k-", label=f"(7.24): $t_{{ss}}U/H$ = {C.RELAXATION_CONSTANT:g} x")
    for marker, nu in zip("o^s", nus):
        pts = [(out[(nu, e)], e) for e in es]
        ax.plot([q[0][0] for q in pts], [q[0][1] for q in pts], marker, mfc="none", color="C0",
                label=f"ν̄ = {nu:g} (e = {', '.join(f'{e:g}' for e in es)})")
    ax.set_xlabel("$[(1 + 4G)\\,(\\bar T_{ss}/U^2)^{1/2}]^{-1}$")
    ax.set_ylabel("$t_{ss}U/H$")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    _save(fig, path, "Fig. 7.3: relaxation time (7.24) at the steady states granulex finds for the conditions of "
                     "Fig. 7.2 (H/σ = 6.4, d_i = 1.5σ, d_o = σ, µ = 0.1, β0 = 0.4); points predicted, not simulated")
    return out


# ------------------------------------------------------------------ Fig. 7.4
def _centre_velocity(sol) -> float:
    return float(np.interp(0.5, sol.y_over_H, sol.u_over_U))


def residual_response(nu_bar, impacts, ratios=FR_RATIOS_7_4) -> dict:
    """Integrate (7.26)-(7.28) with granulex in the Appendix E cell as a periodic channel (side
    walls ignored, as in (7.33)): the flow at rest in Fr_x (walls at ∓U/2), then with a
    streamwise Fr_x = (Fr_x/T*^½) T̄*^½ for each ratio, and with ±Fr_x at the smallest ratio,
    whose centred difference is the linear response c = Δu*_s T̄*^½/Fr_x of (7.37)."""
    cell = APPENDIX_E_CELL
    kw = dict(sigma_mm=cell["sigma_mm"], d_bottom_mm=cell["d_mm"], d_top_mm=cell["d_mm"],
              s_bottom_mm=cell["s_inner_mm"], s_top_mm=cell["s_outer_mm"],
              separation_mm=cell["bump_centre_separation_mm"], nu_bar=nu_bar, density=cell["density"], **impacts)
    base = _solve(_channel(**kw))
    w = math.sqrt(_cell_mean_T(base))
    u0 = _centre_velocity(base)
    du = [_centre_velocity(_solve(_channel(froude=r * w, **kw))) - u0 for r in ratios]
    h = ratios[0] * w
    c = (_centre_velocity(_solve(_channel(froude=h, **kw)))
         - _centre_velocity(_solve(_channel(froude=-h, **kw)))) / 2.0 * w / h
    return {"sqrtT_bar": w, "ratios": np.asarray(ratios), "du": np.asarray(du), "c": c}


def figure_7_4(path, nu=NU_7_4, impacts=None) -> dict:
    """Fig. 7.4: the coefficient c(ν) of Δu*_s ≈ c Fr_x/T*^½ (7.37): the fit (7.38) (solid),
    the simple analysis (7.32) + (7.36) with b_i, b_o of the walls (7.20) (dashed), and
    granulex's integration of (7.26)-(7.28) (markers, :func:`residual_response`); right, the
    centre-line velocity change against Fr_x/T*^½ from the integration (markers) and from (7.37)
    with (7.38) (lines). Geometry of Appendix E (H/σ = 7, d = σ, s_i = σ/2, s_o = 0); the
    thesis does not give the impact properties of its integrations, so two sets are drawn
    (:data:`IMPACTS_7_4`). Returns {label: {ν: response}, "simple": {label: c(ν)}}."""
    from ...io.convert import problem_from_scene

    impacts = IMPACTS_7_4 if impacts is None else impacts
    cell = APPENDIX_E_CELL
    out, simple = {}, {}
    cases = [(label, v) for label in impacts for v in nu]
    for label, v in steps(cases, "figure 7.4", label=lambda c: f"{c[0]}, ν = {c[1]}"):
        ratios = FR_RATIOS_7_4 if label == next(iter(impacts)) else FR_RATIOS_7_4[:1]
        out.setdefault(label, {})[v] = residual_response(v, impacts[label], ratios)
    grid = np.linspace(C.RESIDUAL_FIT_RANGE[0], C.RESIDUAL_FIT_RANGE[1], 60)
    for label, props in impacts.items():
        pb = problem_from_scene(_channel(sigma_mm=cell["sigma_mm"], d_bottom_mm=cell["d_mm"], d_top_mm=cell["d_mm"],
                                         s_bottom_mm=cell["s_inner_mm"], s_top_mm=cell["s_outer_mm"],
                                         separation_mm=cell["bump_centre_separation_mm"], nu_bar=0.2, **props))
        b_i, b_o = (C.linear_wall_coefficient(w) for w in pb.walls)
        simple[label] = np.array([C.simple_residual_acceleration_coefficient(g, gap_over_diameter=pb.H, b_inner=b_i,
                                                                             b_outer=b_o) for g in grid])
    fig, (ax, bx) = _axes(2, 10.0)
    ax.plot(grid, C.residual_acceleration_coefficient(grid), "k-", label="fit (7.38)")
    for k, label in enumerate(impacts):
        ax.plot(grid, simple[label], "--", color=f"C{k}", label=f"simple analysis (7.32)+(7.36), {label}")
        ax.plot(list(out[label]), [r["c"] for r in out[label].values()], "o", color=f"C{k}",
                label=f"kinetic theory (7.26)-(7.28), {label}")
    ax.set_xlabel("ν̄")
    ax.set_ylabel("c")
    ax.set_ylim(0.0, 1.6 * max(r["c"] for label in impacts for r in out[label].values()))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)
    first = next(iter(impacts))
    for k, (v, r) in enumerate(out[first].items()):
        xs = np.concatenate([[0.0], r["ratios"]])
        bx.plot(r["ratios"], r["du"], "o", color=f"C{k}", label=f"ν̄ = {v:g}")
        bx.plot(xs, C.residual_acceleration_coefficient(v) * xs, "-", color=f"C{k}")
    bx.set_xlabel("$Fr_x/T^{*1/2}$")
    bx.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
    bx.set_ylabel("$\\Delta u^*_{s}$ at the centre line")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7, title=f"{first}: markers kinetic theory, lines (7.37)+(7.38)", title_fontsize=6)
    _save(fig, path, "Fig. 7.4: residual acceleration along the flow, Appendix E cell as a periodic channel "
                     "(H/σ = 7, walls at ∓U/2): c(ν) and the centre-line velocity change")
    out["simple"] = dict(zip(impacts, simple.values()))
    out["simple_nu"] = grid
    return out


# ------------------------------------------------------------------ Fig. 7.5
def figure_7_5(path, nu_bar=NU_7_5, R_tau_St=None, eps_drag=C.DRAG_CHANGE) -> dict:
    """Fig. 7.5: the relative change of the gas flow rate |ΔQ*_g/Q*_g| for a change ε_drag = 20%
    of R_drag, Eq. (7.49) with C_Q of (7.50) and R_drag of the thesis's drag closure
    (4.10)-(4.11), against R_τ St (solid); dotted, the same change without the linearisation
    in ε_drag (a factor 1/(1 + ε_drag)). The caption is not in our copy: ν̄ = 0.1 … 0.4 and
    0.1 ≤ R_τ St ≤ 10³ are our choice; the thesis's numerical points need the gas flow in the
    annulus and are not drawn. Returns {ν̄: (R_τ St, ΔQ/Q)}."""
    X = np.logspace(-1, 3, 121) if R_tau_St is None else np.asarray(R_tau_St, dtype=float)
    fig, (ax,) = _axes(1, 5.2)
    out = {}
    for k, v in enumerate(nu_bar):
        y = np.array([C.flow_rate_sensitivity(v, x, eps_drag=eps_drag) for x in X])
        out[v] = (X, y)
        ax.semilogx(X, y, "-", color=f"C{k}", label=f"ν̄ = {v:g}")
        ax.semilogx(X, y / (1.0 + eps_drag), ":", color=f"C{k}")
    ax.axhline(eps_drag, color="k", lw=0.6)
    ax.set_xlabel("$R_\\tau St$")
    ax.set_ylabel("$|\\Delta Q^*_g / Q^*_g|$")
    ax.set_ylim(0.0, 1.05 * eps_drag)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, title="(7.49) with (7.50); dotted: exact in ε_drag", title_fontsize=6)
    _save(fig, path, f"Fig. 7.5: change of the gas flow rate for ε_drag = {eps_drag:g}, C_Q = 2.571 ν̄^-0.2835 (7.50)")
    return out

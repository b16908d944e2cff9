"""Thesis figures by number: ``granulex figure 2.2 [--out PATH]``.

Each figure is drawn with the parameters of its thesis caption by the module that derives
or checks the equations it shows; the docs gallery (docs/gallery.md) shows them.
"""

from __future__ import annotations

import importlib
import textwrap
from pathlib import Path

import numpy as np

from ..core.errors import OptionError
from ..core.tables import suggestion
from .paths import output_file
from .progress import steps

def _save(fig, path, title: str, fontsize: int = 9):
    """Title, lay out, write the PNG and release the figure."""
    import matplotlib.pyplot as plt

    fig.suptitle(title, fontsize=fontsize)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def figure_3_3(path, points: int = 64):
    """Fig. 3.3: side-wall-to-side-wall averages of the 2-D cross-section solution (3.18)-(3.23)
    against the depth-averaged equations (3.25)-(3.26), conditions of Fig. 3.2."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..io.api import solve
    from ..io.scene import load_scene

    one_d, two_d = (solve(load_scene(name), n=points)
                    for name in steps(("rectilinear_fig3_2", "cross_section_fig3_2"), "figure 3.3"))
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.8), sharey=True)
    for ax, key, label in zip(axes, ("u_over_U", "sqrtT_over_U"), ("$u/U$", "$T^{1/2}/U$")):
        ax.plot(getattr(two_d, key), two_d.y_over_H, "k-", label="2-D solution averaged over z")
        ax.plot(getattr(one_d, key), one_d.y_over_H, "r--", label="depth-averaged (3.25)-(3.26)")
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("$y/H$")
    axes[0].legend(fontsize=7)
    du = np.max(np.abs(two_d.u_over_U - np.interp(two_d.y_over_H, one_d.y_over_H, one_d.u_over_U)))
    dw = np.max(np.abs(two_d.sqrtT_over_U - np.interp(two_d.y_over_H, one_d.y_over_H, one_d.sqrtT_over_U)))
    _save(fig, path, f"Fig. 3.3 conditions: max |Δu/U| = {du:.4f}, max |Δ√T/U| = {dw:.4f}")


GAS_FIGURES = {  # thesis figure -> (what, [(label, example, St', Re', solver.continuation)], draw ν too)
    "4.3": ("St' = 100 … 5 at Re' = 0.1, on the branch from the dry limit (continuation 'stokes')",
            [(f"St' = {St:g}", "gas_fig4_3_st100", St, None, "stokes") for St in (100, 50, 40, 30, 20, 15, 10, 5)],
            False),
    "4.7": ("Re' = 0.1 … 10 at St' = 100",
            [(f"Re' = {Re:g}", "gas_fig4_3_st100", None, Re, "auto") for Re in (0.1, 0.5, 1, 2, 10)], False),
    "4.10": ("ν̄ = 0.1 … 0.4 at St' = 30, Re' = 0.1",
             [(f"ν̄ = 0.{k}", f"gas_fig4_10_nu0p{k}", None, None, "auto") for k in (1, 2, 3, 4)], True),
    "4.11": ("Y'/σ = 6, 8, 12 at St' = 20, Re' = 0.1",
             [("Y'/σ = 6", "gas_fig4_11_y6", None, None, "auto"), ("Y'/σ = 8", "gas_fig4_11_y8", None, None, "auto"),
              ("Y'/σ = 12", "gas_fig4_5", None, None, "auto")], True),
}


def gas_figure(path, number: str, points: int = 64):
    """Figs. 4.3, 4.7, 4.10, 4.11: the granular temperature 2T^½/(Γσ), Γ = U/Y' (and ν for
    4.10-4.11) across the channel for the thesis's sweeps, from the bundled gas examples moved
    to each St', Re' by :func:`granulex.gas.scene_with_groups`. A case without a steady
    state (e.g. St' = 5 on the branch from the dry limit) is listed in the title, the others
    are drawn. Returns {label: Solution or the ConvergenceError}."""
    import matplotlib

    matplotlib.use("Agg")
    import warnings

    import attrs
    import matplotlib.pyplot as plt

    from ..core.errors import ClosureValidityWarning, ConvergenceError
    from ..gas.scene import scene_with_groups
    from ..io.api import solve
    from ..io.convert import problem_from_scene
    from ..io.scene import load_scene

    what, cases, with_nu = GAS_FIGURES[number]
    fig, axes = plt.subplots(1, 2 if with_nu else 1, figsize=(8.4 if with_nu else 4.8, 3.8), squeeze=False)
    out, failed = {}, []
    for label, example, St, Re, continuation in steps(cases, f"figure {number}", label=lambda case: case[0]):
        scene = load_scene(example)
        if St is not None or Re is not None:
            scene = scene_with_groups(scene, St_prime=St, Re_prime=Re)
        scene = scene.evolve(solver=attrs.evolve(scene.solver, continuation=continuation))
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ClosureValidityWarning)  # the solution records them
                sol = solve(scene, n=points)
        except ConvergenceError as err:
            out[label] = err
            failed.append(label)
            continue
        out[label] = sol
        pb = problem_from_scene(scene)
        Y = pb.part("gas").Y_prime(pb.H)  # Γσ = Uσ/Y'
        axes[0, 0].plot(2.0 * Y * sol.sqrtT_over_U, sol.y_over_H, label=label)
        if with_nu:
            axes[0, 1].plot(sol.nu, sol.y_over_H, label=label)
    axes[0, 0].set_xlabel("$2T^{1/2}/(\\Gamma\\sigma)$")
    if with_nu:
        axes[0, 1].set_xlabel("$\\nu$")
    for ax in axes[0]:
        ax.set_ylabel("$y/H$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    title = textwrap.fill(f"Fig. {number} conditions: {what}", 60 if not with_nu else 110)
    if failed:
        title += f"\nno steady state: {', '.join(failed)}"
    _save(fig, path, title, fontsize=8)
    return out


MIXTURE_FIGURES = {  # thesis figure -> (example scene, what the caption describes)
    "3.8": ("binary_fig3_8", "same size, ρ_A/ρ_B = 0.5842, bumpy walls at ±U/2"),
    "3.9": ("binary_fig3_9", "r_A/r_B = 1.25, same material"),
    "3.10": ("binary_fig3_10", "a mixture with no segregation (3.66)"),
    "3.11": ("binary_fig3_11", "interior 0.1 ≤ y/Y ≤ 0.55 of a wide cell, u and T imposed at its planes"),
    "3.12": ("binary_fig3_12", "ceramic (A) and nitinol (B) in the Couette cell, side walls"),
}


def mixture_figure(path, number: str, points: int = 64):
    """Figs. 3.8-3.12: a binary mixture's number fractions φ_i = (n_i/n)/(n̄_i/n̄), u/U and
    √T/U across the cell from the bundled example of the figure, exact (Jenkins–Mancini,
    solid) and simplified (Arnarson–Jenkins, dashed) theories. A theory that does not solve
    the scene is named in the title (the other is still drawn)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import tomllib

    from ..core.errors import ConvergenceError
    from ..io.api import solve
    from ..io.examples import example_text
    from ..io.scene import Scene

    example, what = MIXTURE_FIGURES[number]
    d = tomllib.loads(example_text(example))
    sols, failed = {}, []
    for theory in steps(("jenkins_mancini", "arnarson_jenkins"), f"figure {number}"):
        d["closures"]["mixture_theory"] = theory
        try:
            sols[theory] = solve(Scene.from_dict(d, source=f"example:{example}"), n=points)
        except ConvergenceError:
            failed.append(theory)
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.8), sharey=True)
    style = {"jenkins_mancini": ("-", "exact"), "arnarson_jenkins": ("--", "simplified")}
    for theory, sol in sols.items():
        ls, name = style[theory]
        y = sol.y_over_H
        axes[0].plot(sol.profiles["phi_A"], y, "b" + ls, label=f"$\\phi_A$ {name}")
        axes[0].plot(sol.profiles["phi_B"], y, "r" + ls, label=f"$\\phi_B$ {name}")
        axes[1].plot(sol.u_over_U, y, "k" + ls, label=name)
        axes[2].plot(sol.sqrtT_over_U, y, "k" + ls, label=name)
    for ax, label in zip(axes, ("$(n_i/n)/(\\bar n_i/\\bar n)$", "$u/U$", "$T^{1/2}/U$")):
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    annulus = d["geometry"]["type"] == "annulus"
    axes[0].set_ylabel("$(r - r_i)/H$ (inner cylinder at 0)" if annulus else "$y/H$")
    title = f"Fig. {number} conditions: {what}"
    if failed:
        title += f" ({', '.join(style[t][1] for t in failed)} theory: no steady state)"
    _save(fig, path, title)
    return sols


DEVELOPMENT_FIGURES = {  # thesis figure -> (what, layout, [(label, example, scene changes)])
    "5.2": ("the straight section: the theory (5.14)-(5.16) and the two simpler theories", "straight",
            [("(5.16)", "development_fig5_2", {}),
             ("production = dissipation", "development_fig5_2", {"development.energy": "local_balance"}),
             ("no working of the normal stress", "development_fig5_2",
              {"development.energy": "no_normal_stress_work"})]),
    "5.3": ("terms of the energy balance along the straight section of Fig. 5.2", "energy",
            [("", "development_fig5_2", {})]),
    "5.4": ("effect of the flat side walls", "straight",
            [("µ_sw = 0, W = 8.85 mm", "development_fig5_2", {}),
             ("µ_sw = 0.1, W = 8.85 mm", "development_fig5_4_frictional", {}),
             ("µ_sw = 0.1, W = 36.86 mm", "development_fig5_4_wide", {})]),
    "5.5": ("effect of the length of the straight section", "straight",
            [("L/σ = 140", "development_fig5_2", {}), ("L/σ = 280", "development_fig5_5_L280", {}),
             ("L/σ = 560", "development_fig5_5_L560", {})]),
    "5.7": ("axisymmetric cell, two distributors: the co-flow body force", "cell",
            [("Fr_θ,co = 0.00083", "development_fig5_7", {}),
             ("Fr_θ,co = 0.00017", "development_fig5_7_fr0p00017", {})]),
    "5.8": ("axisymmetric cell: the distributors' separation (Fr_θ,co = 0.00083)", "cell",
            [("θ_D2 = π", "development_fig5_7", {}), ("θ_D2 = π/2", "development_fig5_8", {})]),
    "5.9": ("axisymmetric cell: the boundaries' velocities (Fr_θ,co = 0.00083, θ_D2 = π)", "cell",
            [("U_i = U, U_o = 0", "development_fig5_7", {}),
             ("U_i = 0.75U, U_o = −0.25U", "development_fig5_9", {})]),
    "5.10": ("race track, half of the cell (δ = 1/5.4)", "track",
             [("smooth side walls", "development_fig5_10", {}),
              ("µ_sw = 0.1", "development_fig5_10_frictional", {})]),
    "5.11": ("gas–particle flow, two distributors, R_τ,exp = 0.008", "gas",
             [("St = 400", "development_fig5_11", {}), ("St = 1000", "development_fig5_11_st1000", {})]),
    "5.12": ("gas–particle flow: leaks (St = 400)", "leaks",
             [("no leaks", "development_fig5_11", {}), ("L_l/R = 0.0688, δ_l/L_l = 0.0133", "development_fig5_12", {})]),
    "5.13": ("gas–particle flow: the isokinetic region (St = 1000)", "gas",
             [("three distributors", "development_fig5_13", {}), ("two distributors", "development_fig5_11_st1000", {})]),
}


def development_figure(path, number: str):
    """Figs. 5.2-5.13: the developing flows of Chapter 5 from the bundled examples of each
    figure (docs/development.md): ν, ū/U and √T/U along the track (x/L, or θ/π in the
    axisymmetric cell), the energy terms of Fig. 5.3, and for the gas–particle flows the gas
    pressure (P_g − P_D2)/(P_D1 − P_D2), the gas and solid velocities and, with leaks, the gas
    flow rate Q*_g. A case that does not solve is named in the title. Returns {label:
    Solution or the ConvergenceError}."""
    import matplotlib

    matplotlib.use("Agg")
    import warnings

    import matplotlib.pyplot as plt

    from ..core.errors import ClosureValidityWarning, ConvergenceError
    from ..core.tables import with_changes
    from ..io.api import solve
    from ..io.scene import Scene, scene_table

    what, layout, cases = DEVELOPMENT_FIGURES[number]
    sols, failed = {}, []
    for label, example, changes in steps(cases, f"figure {number}", label=lambda case: case[0] or case[1]):
        table, source = scene_table(example)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ClosureValidityWarning)  # the solution records them
                sols[label] = solve(Scene.from_dict(with_changes(table, changes), source=source))
        except ConvergenceError as err:
            sols[label] = err
            failed.append(label)
    solved = {k: v for k, v in sols.items() if not isinstance(v, ConvergenceError)}

    def abscissa(sol):
        if "theta_over_pi" in sol.profiles:
            return sol.profiles["theta_over_pi"], r"$\theta/\pi$"
        return sol.y_over_H, "$x/L$"

    styles = ("-", "--", "-.", ":")
    if layout == "energy":
        fig, ax = plt.subplots(figsize=(7.0, 4.0))
        sol = next(iter(solved.values()))
        x, xlabel = abscissa(sol)
        fd = sol.model_summary["fully_developed_regions"]
        gamma = sol.profiles["energy:collisional_dissipation"]
        inside = np.zeros(len(x), dtype=bool)
        for r in fd:
            inside |= (x >= r["start_x_over_L"]) & (x <= r["end_x_over_L"])
        scale = np.mean(np.abs(gamma[inside])) if inside.any() else np.median(np.abs(gamma))
        walls = sum(v for k, v in sol.profiles.items() if k.startswith("energy:wall_flux:"))
        terms = [("shear production", sol.profiles["energy:shear_production"], "k-", 1.0),
                 ("heat flux through the bumpy walls", walls, "k-.", 1.0),
                 ("working of the normal stress", sol.profiles["energy:normal_stress_working"], "k--", 1.0),
                 ("inelastic dissipation", gamma, "k-", 2.2),
                 ("conduction", sol.profiles["energy:conduction"], "b:", 1.0),
                 ("convection", sol.profiles["energy:convection"], "g:", 1.0),
                 ("side walls (flux and shear production)", sol.profiles["energy:side_wall_flux"]
                  + sol.profiles["energy:side_wall_shear_production"], "r:", 1.0)]
        inner = slice(1, -1)  # the end nodes hold the given temperatures, not a balance
        for label, f, style, lw in terms:
            ax.plot(x[inner], f[inner] / scale, style, lw=lw, label=label)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("term / |inelastic dissipation| (fully developed)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        _save(fig, path, f"Fig. {number} conditions: {what}")
        return sols
    if layout == "leaks":
        fig, axes = plt.subplots(3, 2, figsize=(9.0, 8.0), sharex=True)
        keys = (("P_g_ratio", "$(P_g - P_{D2})/(P_{D1} - P_{D2})$"), ("Q_g", "$Q^*_g$"), ("u", r"$\bar u^*_s$"),
                ("u_g_over_U", r"$\bar u^*_g$"), ("nu", r"$\nu$"), ("w", "$T^{*1/2}$"))
        for k, (label, sol) in enumerate(solved.items()):
            x, xlabel = abscissa(sol)
            data = {"u": sol.u_over_U, "nu": sol.nu, "w": sol.sqrtT_over_U, **sol.profiles}
            for ax, (key, name) in zip(axes.ravel(), keys):
                ax.plot(x, data[key], "k" + styles[k], label=label)
                ax.set_ylabel(name)
                ax.grid(alpha=0.3)
        for ax in axes[-1]:
            ax.set_xlabel(xlabel)
        axes[0, 0].legend(fontsize=7)
    else:
        rows = 3
        fig, axes = plt.subplots(rows, 1, figsize=(6.4, 8.0), sharex=True)
        for k, (label, sol) in enumerate(solved.items()):
            x, xlabel = abscissa(sol)
            ls = styles[k]
            if layout == "gas":
                axes[0].plot(x, sol.profiles["P_g_ratio"], "k" + ls, label=label)
                axes[1].plot(x, sol.u_over_U, "k" + ls, label=f"solids, {label}")
                axes[1].plot(x, sol.profiles["u_g_over_U"], "b" + ls, label=f"gas, {label}")
                axes[2].plot(x, sol.nu, "k" + ls, label=f"ν, {label}")
                axes[2].plot(x, sol.sqrtT_over_U, "r" + ls, label=f"√T*, {label}")
            else:
                for ax, f in zip(axes, (sol.nu, sol.u_over_U, sol.sqrtT_over_U)):
                    ax.plot(x, f, "k" + ls, label=label)
            if layout == "track":
                for seg_end in np.cumsum([s["length_over_sigma"] for s in sol.model_summary["track"]["segments"]])[:-1]:
                    for ax in axes:
                        ax.axvline(seg_end / sol.model_summary["track"]["length_over_sigma"], color="0.5", ls="-.")
        labels = (("$(P_g - P_{D2})/(P_{D1} - P_{D2})$", r"$\bar u^*_s$, $\bar u^*_g$", r"$\nu$, $T^{*1/2}$")
                  if layout == "gas" else (r"$\nu$", r"$\bar u^*$", "$T^{*1/2}$"))
        for ax, name in zip(axes, labels):
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        axes[-1].set_xlabel(xlabel)
    title = textwrap.fill(f"Fig. {number} conditions: {what}", 70)
    if failed:
        title += f"\nno steady state: {', '.join(failed)}"
    _save(fig, path, title, fontsize=8)
    return sols


_APP = "granulex.apps.figures"  # the figures drawn by this module
FIGURES = {
    "2.2": ("granulex.verification.bumpy_quadrature", "figure_2_2",
            "stress ratio and heat flux at smooth bumpy walls: large-slip theory, quadrature, Richman & Chou"),
    "2.5": ("granulex.symbolic.flat_figures", "figure_2_5", "flat frictional wall, disks (§2.2)"),
    "2.6": ("granulex.symbolic.flat_figures", "figure_2_6", "flat frictional wall, disks (§2.2)"),
    "2.8": ("granulex.symbolic.bumpy_frictional", "figure_2_8", "bumpy frictional wall, planar flows (§2.3)"),
    "2.9": ("granulex.symbolic.bumpy_frictional", "figure_2_9", "3-D spheres at bumpy frictional walls (§2.4)"),
    "3.3": (_APP, "figure_3_3", "2-D cross section averaged over z vs the depth-averaged equations"),
    "3.8": (_APP, "mixture_figure", "binary mixture, both theories: density ratio", {"number": "3.8"}),
    "3.9": (_APP, "mixture_figure", "binary mixture, both theories: size ratio", {"number": "3.9"}),
    "3.10": (_APP, "mixture_figure", "binary mixture, both theories: no segregation", {"number": "3.10"}),
    "3.11": (_APP, "mixture_figure", "binary mixture, both theories: imposed planes", {"number": "3.11"}),
    "3.12": (_APP, "mixture_figure", "binary mixture, both theories: Couette cell", {"number": "3.12"}),
    "4.3": (_APP, "gas_figure", "gas-particle flow: granular temperature against St'", {"number": "4.3"}),
    "4.7": (_APP, "gas_figure", "gas-particle flow: granular temperature against Re'", {"number": "4.7"}),
    "4.10": (_APP, "gas_figure", "gas-particle flow: effect of the mean volume fraction",
             {"number": "4.10"}),
    "4.11": (_APP, "gas_figure", "gas-particle flow: effect of the channel width", {"number": "4.11"}),
    **{number: (_APP, "development_figure", f"flow development (Chapter 5): {what}", {"number": number})
       for number, (what, _, _) in DEVELOPMENT_FIGURES.items()},
    "6.2": ("granulex.apps.measure.figures", "figure_6_2", "tracking loss: tracked synthetic profiles vs the error theory"),
    "6.3": ("granulex.apps.measure.figures", "figure_6_3", "pixel size: the tracker's pixel error vs (6.20)"),
    "6.4": ("granulex.apps.measure.figures", "figure_6_4", "undetected collisions: measured T_xx vs (6.30)"),
    "6.5": ("granulex.apps.measure.figures", "figure_6_5", "frame rate: the errors in T_xx against F/F0 (§6.3)"),
    "6.6": ("granulex.apps.measure.figures", "figure_6_6", "what the camera measures in the Fig. 3.2 cell (§6.3)"),
    "7.1": ("granulex.apps.design.figures", "figure_7_1", "simple shear in a gas: T^½/(Γσ) against St (7.4)-(7.6)"),
    "7.3": ("granulex.apps.design.figures", "figure_7_3", "relaxation time to a steady state (7.24)"),
    "7.4": ("granulex.apps.design.figures", "figure_7_4", "residual acceleration: c(ν) of (7.37)-(7.38)"),
    "7.5": ("granulex.apps.design.figures", "figure_7_5", "accuracy of the gas flow rate (7.49)-(7.50)"),
    "B.1": ("granulex.symbolic.flat_figures", "figure_B_1", "flat walls, Appendix B"),
    "B.2": ("granulex.symbolic.flat_figures", "figure_B_2", "flat walls, Appendix B"),
}


def figure(number: str, path=None, results=None) -> Path:
    """Write thesis figure ``number`` as a PNG: to ``path`` (".png" added to a name without a
    suffix), into it if it is a directory, or to figure_<number>.png. ``results``: a file of
    stored Chapter 6 study results to draw a study figure (6.2, 6.3, 6.4, 6.6) from, instead
    of rerunning its synthetic study. Returns the file written."""
    if number not in FIGURES:
        raise OptionError("figure", number, f"one of {', '.join(FIGURES)}{suggestion(number, FIGURES, cutoff=0.5)}")
    module, func, _, *kwargs = FIGURES[number]
    kwargs = dict(kwargs[0] if kwargs else {})
    if results is not None:
        from .measure.figures import stored_cases

        kwargs["cases"] = stored_cases(number, results)
    default = f"figure_{number.replace('.', '_')}.png"
    out = output_file("--out", path, ".png", default) if path is not None else Path(default)
    getattr(importlib.import_module(module), func)(out, **kwargs)
    return out

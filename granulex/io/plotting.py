"""Pictures of a solution: its profiles (and, for the cross-section model, its (y, z) fields)."""

from __future__ import annotations

import numpy as np


def plot_solution(sol, path=None):
    """u/U, √T/U and ν across the flow (with the further profiles of the same kind dashed),
    and the cross-section fields below them for a 2-D solution. Returns the figure, or
    writes it as a PNG to ``path``."""
    two_d = "z_over_W" in sol.fields_2d
    along = sol.coordinate != "y_over_H"  # profiles along the flow: drawn against the abscissa
    size = (10, 7.2 if two_d else 3.6)
    if path is None:  # a figure pyplot manages (shown by notebooks and plt.show())
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=size)
    else:  # drawn straight to the file: pyplot and its backends are not imported (start-up cost)
        from matplotlib.figure import Figure

        fig = Figure(figsize=size)
    axes = fig.subplots(2 if two_d else 1, 3, squeeze=False)
    y = sol.y_over_H
    U = sol.scales["U_m_per_s"]
    # plain Unicode labels: matplotlib's mathtext parser alone costs ~0.15 s to set up
    labels = ("u/U", "√T/U", "ν")
    physical = ("u [m/s]", "√T [m/s]", None)  # velocities also in m/s, on a second axis
    for ax, data, label, second in zip(axes[0], (sol.u_over_U, sol.sqrtT_over_U, sol.nu), labels, physical):
        draw = (lambda f, *a, **k: ax.plot(y, f, *a, **k)) if along else (lambda f, *a, **k: ax.plot(f, y, *a, **k))
        prefix = {"u/U": "u_", "ν": "nu_"}.get(label)
        others = {name: profile for name, profile in sol.profiles.items() if prefix and name.startswith(prefix)}
        draw(data, "k-", label=label + (" (total)" if label == "ν" else " (solid)"))
        for name, profile in others.items():
            draw(profile, "--", label=name)
        if others:
            ax.legend(fontsize=7)
        if along:
            ax.set_xlabel(sol.coordinate.replace("_over_", "/"))
            ax.set_ylabel(label)
        else:
            ax.set_xlabel(label + (" (side-wall average)" if two_d else ""))
            ax.set_ylabel("y/H")
        ax.grid(alpha=0.3)
        if second and along:
            ax.secondary_yaxis("right", functions=(lambda v: v * U, lambda v: v / U)).set_ylabel(second, fontsize=8)
        elif second:
            ax.secondary_xaxis("top", functions=(lambda v: v * U, lambda v: v / U)).set_xlabel(second, fontsize=8)
    if two_d:
        f = sol.fields_2d
        for ax, key, label in zip(axes[1], ("u_over_U_2d", "sqrtT_over_U_2d", "nu_2d"), labels):
            cs = ax.contourf(f["z_over_W"], y, f[key], levels=20, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=label)
            ax.set_xlabel("z/W")
            ax.set_ylabel("y/H")
    fig.suptitle(sol.title or "granulex solution", fontsize=10)
    if two_d or along:
        fig.tight_layout()
    else:  # fixed margins: tight_layout measures every text, a third of the drawing time
        fig.subplots_adjust(left=0.06, right=0.985, bottom=0.15, top=0.76, wspace=0.28)
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


def plot_cases(solutions, labels, title: str, path=None):
    """u/U, √T/U and ν of several solutions (a sweep's solved cases) over one another, one
    colour each, labelled while there are few enough to tell apart. Returns the figure, or
    writes it as a PNG to ``path``."""
    from matplotlib import colormaps

    if path is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(10, 3.8))
    else:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(10, 3.8))
    axes = fig.subplots(1, 3)
    colours = colormaps["viridis"](np.linspace(0, 0.9, max(len(solutions), 1)))
    for sol, label, colour in zip(solutions, labels, colours):
        for ax, data in zip(axes, (sol.u_over_U, sol.sqrtT_over_U, sol.nu)):
            ax.plot(data, sol.y_over_H, color=colour, label=label)
    for ax, label in zip(axes, ("u/U", "√T/U", "ν")):
        ax.set_xlabel(label)
        ax.set_ylabel("y/H")
        ax.grid(alpha=0.3)
    labelled = len(solutions) <= 10
    if labelled:  # below the panels, where it hides no profile
        fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=min(len(solutions), 3), fontsize=7)
    fig.suptitle(f"{title} ({len(solutions)} cases, dark to light in case order)", fontsize=10)
    fig.tight_layout(rect=(0, 0.06 * -(-len(solutions) // 3) if labelled else 0, 1, 1))
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig

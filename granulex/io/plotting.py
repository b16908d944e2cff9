"""Pictures of a solution: its profiles (and, for the cross-section model, its (y, z) fields)."""

from __future__ import annotations


def plot_solution(sol, path=None):
    """u/U, √T/U and ν across the flow (with the further profiles of the same kind dashed),
    and the cross-section fields below them for a 2-D solution. Returns the figure, or
    writes it as a PNG to ``path`` and closes it."""
    two_d = "z_over_W" in sol.fields_2d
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
    physical = ("u [m/s]", "√T [m/s]", None)  # velocities also in m/s, on the top axis
    for ax, data, label, top in zip(axes[0], (sol.u_over_U, sol.sqrtT_over_U, sol.nu), labels, physical):
        prefix = {"u/U": "u_", "ν": "nu_"}.get(label)
        others = {name: profile for name, profile in sol.profiles.items() if prefix and name.startswith(prefix)}
        ax.plot(data, y, "k-", label=label + (" (total)" if label == "ν" else " (solid)"))
        for name, profile in others.items():
            ax.plot(profile, y, "--", label=name)
        if others:
            ax.legend(fontsize=7)
        ax.set_xlabel(label + (" (side-wall average)" if two_d else ""))
        ax.set_ylabel("y/H")
        ax.grid(alpha=0.3)
        if top:
            ax.secondary_xaxis("top", functions=(lambda v: v * U, lambda v: v / U)).set_xlabel(top, fontsize=8)
    if two_d:
        f = sol.fields_2d
        for ax, key, label in zip(axes[1], ("u_over_U_2d", "sqrtT_over_U_2d", "nu_2d"), labels):
            cs = ax.contourf(f["z_over_W"], y, f[key], levels=20, cmap="viridis")
            fig.colorbar(cs, ax=ax, label=label)
            ax.set_xlabel("z/W")
            ax.set_ylabel("y/H")
    fig.suptitle(sol.title or "granulex solution", fontsize=10)
    if two_d:
        fig.tight_layout()
    else:  # fixed margins: tight_layout measures every text, a third of the drawing time
        fig.subplots_adjust(left=0.06, right=0.985, bottom=0.15, top=0.76, wspace=0.28)
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig

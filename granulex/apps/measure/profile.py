"""The flow a camera looks at: the profiles of a Solution in SI units.

A :class:`FlowProfile` is built from a :class:`~granulex.io.solution.Solution`, from the
directory a solution was written to (``profiles.csv`` and ``summary.json``, as
``granulex run`` writes them), or from a scene (bundled example name or TOML path), which is
solved. The coordinate y runs across the flow between the two bounding walls (the radius in
an annulus), from the centre plane of the first wall's flow spheres; the camera looks at the
window, where the solution's profiles are taken as they are (depth-averaged, or averaged
between the side walls for the cross-section model).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
from attrs import define

from ...core.errors import OptionError, SceneError
from . import errors as E


@define(frozen=True)
class FlowProfile:
    """u(y), T(y), ν(y) on the solution's nodes, with the scales that make them SI."""

    title: str
    y_over_H: np.ndarray
    u_over_U: np.ndarray
    sqrtT_over_U: np.ndarray
    nu: np.ndarray
    diameter: float  # d = σ [m]
    U: float  # reference velocity [m/s]
    H: float  # distance between the centre planes of the flow spheres at the two walls [m]
    radial_distribution: str = "carnahan_starling_torquato"
    source: str = ""
    f_coll: np.ndarray | None = None  # measured collision frequency on the nodes [1/s]; None: (7.9)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_solution(cls, sol, source: str = "") -> FlowProfile:
        s = sol.scales
        return cls(sol.title, np.asarray(sol.y_over_H, float), np.asarray(sol.u_over_U, float),
                   np.asarray(sol.sqrtT_over_U, float), np.asarray(sol.nu, float), float(s["sigma_m"]),
                   float(s["U_m_per_s"]), float(sol.H_over_sigma * s["sigma_m"]),
                   sol.closures.get("radial_distribution", "carnahan_starling_torquato"), source)

    @classmethod
    def from_directory(cls, folder, field: str = "SOURCE") -> FlowProfile:
        """A solution written by ``Solution.write`` / ``granulex run``."""
        folder = Path(folder)
        try:
            summary = json.loads((folder / "summary.json").read_text())
            with open(folder / "profiles.csv", newline="") as fh:
                rows = list(csv.DictReader(fh))
            cols = {k: np.array([float(r[k]) for r in rows]) for k in ("y_over_H", "u_over_U", "sqrtT_over_U", "nu")}
            scales = summary["scales"]
            d, U, H = float(scales["sigma_m"]), float(scales["U_m_per_s"]), float(summary["H_over_sigma"])
        except (OSError, KeyError, ValueError, TypeError) as err:
            raise OptionError(field, str(folder), "a scene, or a solution directory with profiles.csv and "
                                                 f"summary.json as granulex run writes them ({err})") from None
        if len(rows) < 2:
            raise OptionError(field, str(folder), "a solution with at least two nodes in profiles.csv")
        rd = summary.get("closures", {}).get("radial_distribution", "carnahan_starling_torquato")
        return cls(summary.get("title", ""), cols["y_over_H"], cols["u_over_U"], cols["sqrtT_over_U"], cols["nu"],
                   d, U, H * d, rd, str(folder))

    @classmethod
    def load(cls, source, field: str = "SOURCE", points: int | None = None) -> FlowProfile:
        """A Solution, a written solution directory, or a scene (bundled example name or TOML
        path), solved on ``points`` intervals (default: the scene's)."""
        if hasattr(source, "scales") and hasattr(source, "y_over_H"):
            return cls.from_solution(source)
        path = Path(str(source))
        if path.is_dir():
            return cls.from_directory(path, field)
        from ...io.api import solve
        from ...io.examples import example_names
        from ...io.scene import load_scene

        if not path.is_file() and str(source) not in example_names():
            raise OptionError(field, str(source), "a bundled example (granulex examples), a scene file or a "
                                                 "solution directory (profiles.csv, summary.json)")
        try:
            scene = load_scene(str(source))
        except SceneError as err:
            if err.field != "scene":  # an error inside the scene: it names its own field
                raise
            raise OptionError(field, str(source), f"a scene file, a bundled example or a solution directory: "
                                                 f"{err.expected}") from None
        return cls.from_solution(solve(scene, n=points), source=str(source))

    def write(self, folder) -> Path:
        """profiles.csv and summary.json in the layout of ``Solution.write`` (the columns and
        keys :meth:`from_directory` reads), so that a written profile is a SOURCE again."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        cols = {"y_over_H": self.y_over_H, "nu": self.nu, "u_over_U": self.u_over_U, "sqrtT_over_U": self.sqrtT_over_U}
        with open(folder / "profiles.csv", "w", newline="") as fh:
            wr = csv.writer(fh)
            wr.writerow(cols)
            for row in zip(*cols.values()):
                wr.writerow([f"{x:.12g}" for x in row])
        summary = {"title": self.title, "source": self.source, "H_over_sigma": self.H / self.diameter,
                   "scales": {"sigma_m": self.diameter, "U_m_per_s": self.U},
                   "closures": {"radial_distribution": self.radial_distribution}}
        (folder / "summary.json").write_text(json.dumps(summary, indent=2))
        return folder

    # ------------------------------------------------------------------ evaluation
    def at(self, y):
        """(u [m/s], T [m²/s²], ν, ∂u/∂y [1/s]) at positions y [m] across the flow (linear
        interpolation between the nodes)."""
        yn = self.y_over_H * self.H
        u = self.u_over_U * self.U
        gamma = np.gradient(u, yn)
        y = np.asarray(y, dtype=float)
        return (np.interp(y, yn, u), np.interp(y, yn, (self.sqrtT_over_U * self.U) ** 2), np.interp(y, yn, self.nu),
                np.interp(y, yn, gamma))

    def collision_frequency(self, y):
        """f_coll [1/s] at positions y: the measured one if the profile has it, else (7.9),
        (24/√π) G(ν) √T/d with the profile's radial distribution."""
        if self.f_coll is not None:
            return np.interp(np.asarray(y, dtype=float), self.y_over_H * self.H, self.f_coll)
        _, T, nu, _ = self.at(y)
        return E.collision_frequency(nu, T, self.diameter, G=E.radial_G(nu, self.radial_distribution))

    @property
    def F0(self) -> float:
        """F₀ = U/(d/2), Eq. (6.21) [1/s]."""
        return 2.0 * self.U / self.diameter

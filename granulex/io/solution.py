"""Solutions: profiles, wall quantities, energy budget, convergence record and provenance."""

from __future__ import annotations

import csv
import json
import platform
from functools import lru_cache
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
from attrs import define, field

from ..models.base import profile_name
from .plotting import plot_solution


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return np.real(obj).tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return obj


@lru_cache(maxsize=1)
def _versions() -> dict:
    out = {"python": platform.python_version()}
    for pkg in ("granulex", "numpy", "scipy", "sympy", "pint", "attrs"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out


@define(frozen=True)
class Solution:
    """A converged, fully developed profile (dimensionless: lengths in σ, velocities in U,
    stresses in ρ_s U²; ``scales`` turns them back into SI)."""

    title: str
    x_over_H: np.ndarray
    r_over_sigma: np.ndarray | None
    u_over_U: np.ndarray
    sqrtT_over_U: np.ndarray
    nu: np.ndarray
    pressure: np.ndarray  # P/(ρ_s U²)
    walls: list
    energy_budget: dict
    active_effects: list
    nu_bar_target: float
    nu_bar: float
    residual: float
    residual_history: list
    iterations: int
    error_estimate: dict
    wall_time_s: float
    n: int
    H_over_sigma: float
    scales: dict
    closures: dict
    continuation_path: list = field(factory=list)
    warnings: list = field(factory=list)
    provenance: dict = field(factory=dict)
    fields_2d: dict = field(factory=dict)  # cross-section model: z_over_W and the (y, z) fields
    profiles: dict = field(factory=dict)  # further profiles over the nodes (e.g. u_g_over_U, nu_A)
    effect_reports: dict = field(factory=dict)  # what each effect reports (wall stresses, ...)

    @classmethod
    def build(cls, scene, model, z, history, path, error, wall_time, iterations):
        pb = model.problem
        out = model.summarise(z)
        nu_all = np.asarray(out["extra"].get("nu_2d", out["nu"])).ravel()
        warnings = []
        j = int(np.argmax(nu_all))
        if nu_all[j] > 0.95 * model.nu_max:
            warnings.append(f"a dense layer (ν = {nu_all[j]:.4f}) formed at {model.locate(j)}: "
                            "the collisional theory is doubtful there")
        warnings += out.get("warnings", [])
        warnings += pb.radial_distribution.check_validity(nu=nu_all)
        if "transport" in pb.closures:
            warnings += pb.transport.check_validity(e_eff=pb.e_eff)
        if scene is not None:
            p = scene.reference_phase
            warnings += pb.closures["effective_restitution"].check_validity(e=p.restitution, mu=p.friction)
        closures = {family: closure.name for family, closure in pb.closures.items()}
        for part in pb.parts.values():
            closures.update({family: closure.name for family, closure in part.closures.items()})
        extra = out["extra"]
        two_d = "z_over_W" in extra
        n_nodes = len(out["x_over_H"])
        profiles = {} if two_d else {profile_name(k): np.asarray(v) for k, v in extra.items()}
        for report in out.get("effects", {}).values():
            for key, value in report.items():
                if np.ndim(value) == 1 and len(value) == n_nodes:
                    profiles[profile_name(key)] = np.asarray(value)
        provenance = {"versions": dict(_versions()), "scene": scene.source if scene else "",
                      "walls": [w.describe() for w in pb.walls],
                      "side_walls": [w.describe() for w in pb.side_walls],
                      "e_eff": pb.e_eff, "model": model.name, "grid_intervals": list(model.grid),
                      "method": model.method}
        return cls(
            title=scene.title if scene else "",
            x_over_H=out["x_over_H"], r_over_sigma=out["r_over_sigma"],
            u_over_U=out["u"], sqrtT_over_U=out["w"], nu=out["nu"], pressure=out["P"], walls=out["walls"],
            energy_budget=out["budget"], active_effects=model.active_effects, nu_bar_target=pb.nu_bar,
            nu_bar=out["nu_bar"], residual=out["residual"], residual_history=list(history), iterations=iterations,
            error_estimate=error, wall_time_s=wall_time, n=model.grid[0], H_over_sigma=pb.H,
            scales=dict(pb.scales), closures=closures, continuation_path=list(path), warnings=warnings,
            provenance=provenance, fields_2d=extra if two_d else {}, profiles=profiles,
            effect_reports=_jsonable(out.get("effects", {})))

    # ------------------------------------------------------------------ derived
    @property
    def budget_closure(self) -> float:
        """|Σ terms| / Σ |terms| of the fluctuation-energy budget."""
        vals = np.array(list(self.energy_budget.values()))
        return float(abs(vals.sum()) / np.abs(vals).sum())

    @property
    def error(self) -> float:
        return max(self.error_estimate.values())

    def wall(self, name: str) -> dict:
        return next(w for w in self.walls if w["name"] == name)

    def summary(self) -> dict:
        return {
            "title": self.title,
            "active_effects": self.active_effects,
            "nu_bar_target": self.nu_bar_target,
            "nu_bar": self.nu_bar,
            "H_over_sigma": self.H_over_sigma,
            "walls": self.walls,
            "energy_budget": self.energy_budget,
            "energy_budget_units": "rho_s U^3 per unit wall area",
            "energy_budget_closure": self.budget_closure,
            "residual": self.residual,
            "residual_history": self.residual_history,
            "iterations": self.iterations,
            "error_estimate": self.error,
            "error_estimate_by_field": self.error_estimate,
            "grid_intervals": self.n,
            "wall_time_s": self.wall_time_s,
            "closures": self.closures,
            "continuation_path": self.continuation_path,
            "warnings": self.warnings,
            "effects": self.effect_reports,
            "scales": self.scales,
            "provenance": self.provenance,
        }

    # ------------------------------------------------------------------ output
    def columns(self) -> dict:
        cols = {"y_over_H": self.x_over_H}
        if self.r_over_sigma is not None:
            cols["r_over_sigma"] = self.r_over_sigma
        cols.update(nu=self.nu, u_over_U=self.u_over_U, sqrtT_over_U=self.sqrtT_over_U,
                    P_over_rhosU2=self.pressure)
        cols.update(self.profiles)
        return cols

    def write_csv(self, path):
        cols = self.columns()
        with open(path, "w", newline="") as fh:
            wr = csv.writer(fh)
            wr.writerow(cols)
            for row in zip(*cols.values()):
                wr.writerow([f"{x:.12g}" for x in row])

    def write_json(self, path):
        Path(path).write_text(json.dumps(self.summary(), indent=2))

    def write_cross_section_csv(self, path):
        f = self.fields_2d
        y, z = np.meshgrid(self.x_over_H, f["z_over_W"], indexing="ij")
        cols = {"y_over_H": y, "z_over_W": z}
        cols.update({key[:-3]: value for key, value in f.items() if key.endswith("_2d")})  # nu, u_over_U, …
        with open(path, "w", newline="") as fh:
            wr = csv.writer(fh)
            wr.writerow(cols)
            for row in zip(*(np.ravel(v) for v in cols.values())):
                wr.writerow([f"{x:.12g}" for x in row])

    def plot(self, path=None):
        """Profiles of u/U, √T/U and ν (and the cross-section fields), as a matplotlib figure;
        written as a PNG to ``path`` if given."""
        return plot_solution(self, path)

    def write(self, out_dir):
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        self.write_csv(out / "profiles.csv")
        if self.fields_2d:
            self.write_cross_section_csv(out / "cross_section.csv")
        self.write_json(out / "summary.json")
        self.plot(out / "profiles.png")
        return out

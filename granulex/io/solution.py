"""Solutions: profiles, wall quantities, energy budget, convergence record and provenance.

A solution is dimensionless (lengths in σ, velocities in U, stresses in ρ_s U²) and carries
the scene's scales, so every output also has its physical value: the profiles' columns in
m, m/s, m²/s² and Pa (:meth:`Solution.columns`), the walls' slip in m/s and stresses in Pa,
the energy budget in W/m², and an xarray Dataset with units as attributes
(:meth:`Solution.to_xarray`, the ``xarray`` extra).
"""

from __future__ import annotations

import csv
import json
import platform
import warnings as warnings_module
from functools import lru_cache
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
from attrs import define, field

from ..core.errors import OptionError
from ..models.base import profile_name
from ..solvers.richardson import extrapolate_array, nested
from .plotting import plot_solution

# dimensionless column -> (physical column, the scale it is multiplied by, unit)
PHYSICAL = {"y_over_H": ("y_m", "H_m", "m"), "x_over_sigma": ("x_m", "sigma_m", "m"), "u_over_U": ("u_m_per_s", "U", "m/s"),
            "sqrtT_over_U": ("sqrtT_m_per_s", "U", "m/s"), "P_over_rhosU2": ("P_Pa", "rho_U2", "Pa")}


def _with_physical_units(wall: dict, P: float, scales: dict) -> dict:
    """A wall row with its physical values: the slip and the wall speed [m/s], and the normal
    and shear stresses N = P and S = (S/N) N [Pa] (3.22). (The energy flux through the wall,
    in W/m², is the wall's term of the energy budget.)"""
    U, rho = scales["U_m_per_s"], scales["rho_s_kg_per_m3"]
    N = float(np.real(P)) * rho * U**2
    return {**wall, "slip_m_per_s": wall["slip_over_U"] * U, "wall_speed_m_per_s": wall["wall_speed_over_U"] * U,
            "normal_stress_Pa": N, "shear_stress_Pa": wall["stress_ratio"] * N}


def _xarray():
    try:
        import xarray
    except ImportError:
        raise OptionError("to_xarray", "xarray", 'the optional extra: pip install "granulex[xarray]"') from None
    return xarray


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


def extrapolated_summary(fine: dict, coarse: dict, breaks=(), through=None) -> dict:
    """A model's summary of the fine grid with its profiles, fields and wall quantities
    Richardson-extrapolated with those of the grid twice as coarse
    (granulex.solvers.richardson.extrapolate_array, whose interpolated correction stops at
    the coarse grid's nodes ``breaks`` fitted to kinks, and which extrapolates the fields of
    ``through`` ({key: (g, g⁻¹)}, the model's kinked_fields) there through g; coordinates
    agree at the common nodes, so they are unchanged); the residual, energy budget, mean
    loading and effect scalars stay those of the fine grid."""
    through = through or {}

    def ext(f, c, key=None):
        if isinstance(f, np.ndarray) and nested(f, c) and np.issubdtype(f.dtype, np.number):
            one_d = np.ndim(f) == 1
            return extrapolate_array(np.real(f), np.real(c), breaks=breaks if one_d else (),
                                     through=through.get(key) if one_d else None)
        return f

    out = dict(fine)
    for key in ("u", "w", "nu", "P"):
        out[key] = ext(fine[key], coarse[key], key)
    out["extra"] = {k: ext(v, coarse["extra"].get(k)) for k, v in fine["extra"].items()}
    out["effects"] = {name: {k: ext(v, coarse.get("effects", {}).get(name, {}).get(k)) for k, v in rep.items()}
                      for name, rep in fine.get("effects", {}).items()}
    walls = []
    for wf, wc in zip(fine["walls"], coarse["walls"]):
        walls.append({k: (4.0 * v - wc[k]) / 3.0 if isinstance(v, float) and isinstance(wc.get(k), float) else v
                      for k, v in wf.items()})
    out["walls"] = walls
    return out


@define(frozen=True, repr=False)
class Solution:
    """A converged profile (dimensionless: lengths in σ, velocities in U, stresses in ρ_s U²;
    ``scales`` turns them back into SI). ``y_over_H`` is the abscissa of the profiles: the
    position across a fully developed flow, from the boundary at x = 0 (the inner cylinder of
    an annulus), or what the model's summary names in ``coordinate`` (x/L along a developing
    flow, docs/development.md); ``model_summary`` holds the entries the model adds to
    summary.json. With a requested ``rtol`` that the finest grid did not meet,
    ``tolerance_met`` is False and the warnings say so."""

    title: str
    y_over_H: np.ndarray
    r_over_sigma: np.ndarray | None
    u_over_U: np.ndarray
    sqrtT_over_U: np.ndarray
    nu: np.ndarray
    pressure: np.ndarray  # P/(ρ_s U²)
    walls: list
    energy_budget: dict
    active_effects: list
    nu_bar_target: float | None  # None where the scene sets no mean loading (a given flow rate)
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
    rtol: float | None = None  # the requested discretisation error, if any
    tolerance_met: bool = True
    coordinate: str = "y_over_H"  # the name of the abscissa column
    model_summary: dict = field(factory=dict)  # entries the model adds to summary.json
    extrapolated: bool = False  # Richardson-extrapolated profiles (solver.extrapolate)
    error_estimate_method: str = ""
    seed: tuple = ()  # (grid, z) of the coarsest solve: what solve(initial=this) starts from (not written)

    @classmethod
    def build(cls, scene, refined, wall_time, rtol=None):
        """The solution of a :class:`granulex.solvers.driver.Refined` solve."""
        model, z, history, path = refined.model, refined.z, refined.history, refined.path
        # the start a model's direct start or homotopies took is provenance, not a continuation step
        starts = [p["first_guess"] for p in path if "first_guess" in p]
        path = [p for p in path if "first_guess" not in p]
        error, iterations = refined.error, refined.iterations
        pb = model.problem
        out = model.summarise(z)
        if refined.extrapolated:
            with warnings_module.catch_warnings():  # the coarse grid's validity notes are the fine one's
                warnings_module.simplefilter("ignore")
                out = extrapolated_summary(out, refined.coarse[0].profiles(refined.coarse[1]),
                                           refined.coarse[0].fitted_nodes, model.kinked_fields())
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
        tolerance_met = rtol is None or max(error.values()) <= rtol
        if not tolerance_met:
            warnings.append(f"rtol = {rtol:g} was not met: the estimated error is {max(error.values()):.3g} on "
                            f"{model.grid[0]} intervals, the finest grid tried")
        scales = dict(pb.scales)
        # the normal stress on each wall: P at its node, or what the model gives (a track's mean)
        wall_P = out.get("wall_pressures", (out["P"][0], out["P"][-1]))
        walls = [_with_physical_units(w, P, scales) for w, P in zip(out["walls"], wall_P)]
        for row, wall in zip(walls, pb.walls):  # the bumpiness each wall used (None: no bumps)
            row.setdefault("sin_theta", wall.describe().get("sin_theta"))
        provenance = {"versions": dict(_versions()), "scene": scene.source if scene else "",
                      "walls": [w.describe() for w in pb.walls],
                      "side_walls": [w.describe() for w in pb.side_walls],
                      "e_eff": pb.e_eff, "model": model.name, "grid_intervals": list(model.grid),
                      "method": model.method, "error_estimate": refined.estimate,
                      "kinks": list(refined.kinks),
                      "nodes_at_kinks_x_over_H": [float(model.x[j] / pb.H) for j in model.fitted_nodes],
                      **({"first_guess": starts[0]} if starts else {})}
        return cls(
            title=scene.title if scene else "",
            y_over_H=out["x_over_H"], r_over_sigma=out["r_over_sigma"],
            u_over_U=out["u"], sqrtT_over_U=out["w"], nu=out["nu"], pressure=out["P"], walls=walls,
            energy_budget=out["budget"], active_effects=model.active_effects,
            nu_bar_target=out.get("nu_bar_target", pb.nu_bar),
            nu_bar=out["nu_bar"], residual=out["residual"], residual_history=list(history), iterations=iterations,
            error_estimate=error, wall_time_s=wall_time, n=model.grid[0], H_over_sigma=pb.H,
            scales=scales, closures=closures, continuation_path=list(path), warnings=warnings,
            provenance=provenance, fields_2d=extra if two_d else {}, profiles=profiles,
            effect_reports=_jsonable(out.get("effects", {})), rtol=rtol, tolerance_met=tolerance_met,
            coordinate=out.get("coordinate", "y_over_H"), model_summary=_jsonable(out.get("summary", {})),
            extrapolated=refined.extrapolated, error_estimate_method=refined.estimate, seed=refined.seed)

    def __repr__(self):
        return (f"Solution({self.title or 'untitled'!r}: {self.provenance.get('model', '')} on {self.n} intervals, "
                f"ν̄ = {self.nu_bar:.4g}, residual {self.residual:.1e}, estimated error {self.error:.1e}, "
                f"{len(self.warnings)} warning(s))")

    # ------------------------------------------------------------------ derived
    @property
    def budget_closure(self) -> float:
        """abs(Σ terms) / Σ abs(terms) of the fluctuation-energy budget: 0 when it closes."""
        vals = np.array(list(self.energy_budget.values()))
        return float(abs(vals.sum()) / np.abs(vals).sum())

    @property
    def error(self) -> float:
        return max(self.error_estimate.values())

    def wall(self, name: str) -> dict:
        """The row of the bounding wall ``name`` (slip, S/N, Q/(N√T), and their physical values)."""
        for w in self.walls:
            if w["name"] == name:
                return w
        raise OptionError("wall", name, f"one of this solution's walls ({', '.join(w['name'] for w in self.walls)})")

    @property
    def H_m(self) -> float:
        """The flow width H [m]."""
        return self.H_over_sigma * self.scales["sigma_m"]

    def _scale(self, which: str) -> float:
        U = self.scales["U_m_per_s"]
        return {"H_m": self.H_m, "sigma_m": self.scales["sigma_m"], "U": U,
                "rho_U2": self.scales["rho_s_kg_per_m3"] * U**2}[which]

    @property
    def energy_budget_W_per_m2(self) -> dict:
        """The energy budget in W/m² of wall area (the dimensionless one is in ρ_s U³)."""
        scale = self.scales["rho_s_kg_per_m3"] * self.scales["U_m_per_s"] ** 3
        return {k: v * scale for k, v in self.energy_budget.items()}

    def summary(self) -> dict:
        return {
            "title": self.title,
            "coordinate": self.coordinate,
            "active_effects": self.active_effects,
            "nu_bar_target": self.nu_bar_target,
            "nu_bar": self.nu_bar,
            "H_over_sigma": self.H_over_sigma,
            "walls": self.walls,
            "energy_budget": self.energy_budget,
            "energy_budget_units": "rho_s U^3 per unit wall area",
            "energy_budget_W_per_m2": self.energy_budget_W_per_m2,
            "energy_budget_closure": self.budget_closure,
            "residual": self.residual,
            "residual_history": self.residual_history,
            "iterations": self.iterations,
            "error_estimate": self.error,
            "error_estimate_by_field": self.error_estimate,
            "error_estimate_method": self.error_estimate_method,
            "extrapolated": self.extrapolated,
            "rtol": self.rtol,
            "tolerance_met": self.tolerance_met,
            "grid_intervals": self.n,
            "wall_time_s": self.wall_time_s,
            "closures": self.closures,
            "continuation_path": self.continuation_path,
            "warnings": self.warnings,
            "effects": self.effect_reports,
            "scales": self.scales,
            "provenance": self.provenance,
            **self.model_summary,
        }

    # ------------------------------------------------------------------ output
    def columns(self) -> dict:
        """The profiles by column name: dimensionless (the abscissa, y/H across a fully developed
        flow or the one the model's summary names, ν, u/U, √T/U, P/(ρ_s U²), and the profiles
        the effects add), then the same in physical units (y [m], u, √T and further
        velocities [m/s], T [m²/s²], P [Pa]); the unit is in each name."""
        cols = {self.coordinate: self.y_over_H}
        if self.r_over_sigma is not None:
            cols["r_over_sigma"] = self.r_over_sigma
        cols.update(nu=self.nu, u_over_U=self.u_over_U, sqrtT_over_U=self.sqrtT_over_U,
                    P_over_rhosU2=self.pressure)
        cols.update(self.profiles)
        physical = {}
        for key, value in cols.items():
            if key in PHYSICAL:
                name, scale, _ = PHYSICAL[key]
            elif key.endswith("_over_U"):  # a velocity an effect adds, e.g. u_g_over_U
                name, scale = key[: -len("_over_U")] + "_m_per_s", "U"
            else:
                continue
            physical[name] = np.asarray(value) * self._scale(scale)
            if key == "sqrtT_over_U":
                physical["T_m2_per_s2"] = physical[name] ** 2
        return {**cols, **physical}

    def units(self) -> dict:
        """The unit of each column of :meth:`columns` ("1" for a dimensionless one)."""
        known = {name: unit for name, _, unit in PHYSICAL.values()}
        return {k: known.get(k, "m/s" if k.endswith("_m_per_s") else "m^2/s^2" if k.endswith("_m2_per_s2") else "1")
                for k in self.columns()}

    def to_xarray(self):
        """The profiles as an ``xarray.Dataset`` over the nodes (coordinate ``y_over_H``, and
        ``y_m``), each variable with its unit in ``attrs["units"]``, the scalars of the summary
        as dataset attributes. Needs the optional extra ``xarray`` (``pip install
        "granulex[xarray]"``)."""
        xr = _xarray()
        cols, units = self.columns(), self.units()
        coords = {self.coordinate: ("node", self.y_over_H, {"units": "1"})}
        for physical in ("y_m", "x_m"):  # the abscissa in metres, across or along the flow
            if physical in cols:
                coords[physical] = ("node", cols[physical], {"units": "m"})
        data = {k: ("node", np.asarray(v), {"units": units[k]}) for k, v in cols.items() if k not in coords}
        attrs = {"title": self.title, "model": self.provenance.get("model", ""), "nu_bar": self.nu_bar,
                 "H_over_sigma": self.H_over_sigma, "grid_intervals": self.n, "residual": self.residual,
                 "error_estimate": self.error, "tolerance_met": int(self.tolerance_met),
                 **{f"scale_{k}": v for k, v in self.scales.items()}}
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def write_netcdf(self, path):
        """:meth:`to_xarray` written as NetCDF (scipy's writer: no further library needed)."""
        self.to_xarray().to_netcdf(path, engine="scipy")
        return Path(path)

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
        y, z = np.meshgrid(self.y_over_H, f["z_over_W"], indexing="ij")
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

    def write(self, out_dir, plot: bool = True):
        """profiles.csv, summary.json (and cross_section.csv for a 2-D solution) in ``out_dir``;
        with ``plot`` also profiles.png."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        self.write_csv(out / "profiles.csv")
        if self.fields_2d:
            self.write_cross_section_csv(out / "cross_section.csv")
        self.write_json(out / "summary.json")
        if plot:
            self.plot(out / "profiles.png")
        return out

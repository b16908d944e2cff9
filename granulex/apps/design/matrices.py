"""The test matrices of Appendix E, computed: ``granulex design viscous-dissipation`` (E.1)
and ``granulex design viscous-drag`` (E.2).

A matrix is a table of controls (a CSV, or the default grid spanning the thesis's ranges),
one solve of the Appendix E cell per row (E.1: the fully developed gas-grain annulus, the
bundled scene ``gas_cell_appendix_e``; E.2: the Chapter 5 gas-particle development model
with two distributors, ``development_cell_appendix_e``), run as
a paired :func:`~granulex.apps.sweep.sweep` (so through any executor, checkpointed case by
case and resumable), and the columns of the appendix computed from each solution with the
criteria of Chapter 7 (:mod:`granulex.apps.design.criteria`) and the measurement errors of
Chapter 6 (:mod:`granulex.apps.measure`). A row whose solve fails stays a row: its
predictions are empty and the report says why.

docs/design.md defines every column with its equation and recomputes rows by hand.
"""

from __future__ import annotations

import csv
import itertools
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from attrs import define
from scipy import optimize

from ...core.errors import InputError, OptionError, UnknownKeyError
from ...core.tables import closest
from ...gas.phase import GasPhase
from ...io.convert import problem_from_scene
from ...io.scene import Scene, scene_table
from ..measure import errors as E
from ..progress import note
from ..sweep import sweep
from .criteria import DesignPoint

GAS_TEMPERATURE = "293.15 K"  # the cell's air (the bundled scene's)


@define(frozen=True)
class Experiment:
    """One series of Appendix E: its control columns, the default grid of each control (the
    thesis's ranges), the columns of its table, the file it is written to, the bundled scene
    of its cell, the scene keys of a control row (``case(cell, row)``), the columns of a
    solved row (``row(cell, row, case)``) and the further columns its markdown table shows."""

    name: str
    controls: tuple
    default_grid: dict
    columns: tuple
    table: str
    scene: str
    case: Callable
    row: Callable
    shown: tuple = ()


def default_controls(experiment: Experiment) -> list[dict]:
    """Every combination of the default grid, in order."""
    keys = experiment.controls
    return [dict(zip(keys, values)) for values in itertools.product(*(experiment.default_grid[k] for k in keys))]


def read_controls(path, experiment: Experiment) -> list[dict]:
    """The rows of a controls CSV with exactly the experiment's columns (in any order), each a
    positive finite number; one InputError naming the file, the row and the column otherwise."""
    where = str(path)
    p = Path(path)
    if not p.is_file():
        raise OptionError("--controls", where, f"a CSV file with the columns {','.join(experiment.controls)}")
    with open(p, newline="") as fh:
        rows = list(csv.reader(fh))
    rows = [r for r in rows if any(cell.strip() for cell in r)]
    if not rows:
        raise OptionError("--controls", where, f"a CSV file with the columns {','.join(experiment.controls)} (it is "
                                               "empty)")
    header = [h.strip() for h in rows[0]]
    for h in header:
        if h not in experiment.controls:
            raise UnknownKeyError(f"{where}: column {h!r}", h, experiment.controls, closest(h, experiment.controls))
    missing = [c for c in experiment.controls if c not in header]
    if missing or len(set(header)) != len(header):
        raise OptionError(f"{where}: header", ",".join(header), f"each of the columns {','.join(experiment.controls)} "
                                                                 f"once ({'missing: ' + ', '.join(missing) if missing else 'a column repeats'})")
    out = []
    for k, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise OptionError(f"{where}: line {k}", ",".join(row), f"{len(header)} values, one per column")
        values = {}
        for column, text in zip(header, row):
            try:
                x = float(text)
            except ValueError:
                x = math.nan
            if not (math.isfinite(x) and x > 0):
                raise InputError(f"{where}: line {k}, {column}", text.strip(), "a positive number")
            values[column] = x
        out.append(values)
    if not out:
        raise OptionError("--controls", where, "at least one row of controls below the header")
    return out


# ------------------------------------------------------------------ the cell
@define(frozen=True)
class Cell:
    """The Appendix E cell as the matrices use it: its scene table, sphere, flow width H
    (E.1: Ro − Ri − σ − (di + do)/2), effective restitution and mean radius."""

    table: dict
    diameter: float  # σ [m]
    inner_radius: float  # R_i, at the bump axes [m]
    outer_radius: float  # R_o [m]
    particle_density: float  # ρ_s [kg/m³]
    gap: float  # H [m]
    effective_restitution: float
    r0: float  # radius of the inner flow boundary [m]
    nu_c: float  # the radial distribution's volume fraction at contact (random close packing)

    @classmethod
    def load(cls, name: str) -> "Cell":
        table, _ = scene_table(name)
        scene = Scene.from_dict(table, source=name)
        pb = problem_from_scene(scene)
        sigma = pb.scales["sigma_m"]
        return cls(table, sigma, scene.geometry.inner_radius, scene.geometry.outer_radius,
                   pb.scales["rho_s_kg_per_m3"], pb.H * sigma, pb.e_eff, pb.r0 * sigma, pb.radial_distribution.nu_max)

    def gas(self, Pg_atm: float) -> GasPhase:
        return GasPhase.air(pressure=f"{Pg_atm!r} atm", temperature=GAS_TEMPERATURE)

    def point(self, nu_bar, U, gas, **planned) -> DesignPoint:
        return DesignPoint(diameter=self.diameter, particle_density=self.particle_density, gas=gas, gap=self.gap,
                           wall_speed_difference=U, mean_volume_fraction=nu_bar,
                           effective_restitution=self.effective_restitution, **planned)

    def wall_speed(self, St, gas) -> float:
        """U = 18 µ_g H St/(ρ_s σ²) [m/s]: U = U_i − U_o in E.1, U_i in E.2."""
        return 18.0 * gas.viscosity * self.gap * St / (self.particle_density * self.diameter**2)

    def jammed(self, sol) -> list[str]:
        """The note of a solved profile whose ν exceeds JAMMED_FRACTION of ν_c (or none): a
        solution of the equations, not of the flow they describe."""
        nu_max = float(np.max(sol.nu))
        if nu_max <= JAMMED_FRACTION * self.nu_c:
            return []
        return [f"ν reaches {nu_max:.4f} (ν_c = {self.nu_c:g}): a nearly jammed layer, outside the kinetic theory "
                "and the gas closures; another branch may exist at these controls"]

    def cross_section_average(self, sol, column: str) -> float:
        """The area average over the cell's cross section, ∫ f r dr / ∫ r dr (the 1-D model is
        already the side-wall average)."""
        cols = sol.columns()
        r = self.r0 + cols["y_m"]
        return float(np.trapezoid(cols[column] * r, r) / np.trapezoid(r, r))


#: A solved profile whose ν exceeds this fraction of ν_c has a nearly jammed layer (reported).
JAMMED_FRACTION = 0.98


# ------------------------------------------------------------------ F_min (Chapter 6)
#: The tolerated relative error in T from each of tracking (6.11)-(6.12) and undetected
#: collisions (6.30): the ±10% of Fig. 6.5 (about 5% in T^½).
FRAME_RATE_TOLERANCE = 0.10
#: The tracking limit L_tr/d of the thesis's tracker (Fig. 6.6: L_tr = d/4).
TRACKING_LIMIT = 0.25


def minimum_frame_rate(cell: Cell, sol, tolerance: float = FRAME_RATE_TOLERANCE,
                       tracking_limit: float = TRACKING_LIMIT) -> float:
    """F_min [1/s]: the least frame rate F at which, in every strip of the solved profile, the
    tracking window (U_tr = L_tr F, the square of (6.7)) biases T_xx (6.11) and T_yy (6.12)
    and undetected collisions (α = f_coll/F, (6.30)) bias T by at most ``tolerance`` each
    (Appendix E.1; pixel noise (6.22) grows with F and does not bound it from below). Every
    error falls as F grows, so F_min is the root of the largest one."""
    cols = sol.columns()
    u, T, nu = cols["u_m_per_s"], cols["T_m2_per_s2"], sol.nu
    G = E.radial_G(nu)
    d = cell.diameter
    d_shear = d * np.gradient(u, cols["y_m"])  # d ∂u_x/∂y of (6.6)
    f_coll = E.collision_frequency(nu, T, d, G=G)  # (6.24) = (7.9)

    def excess(log_F):
        F = math.exp(log_F)
        seen = E.rectangle_window(u, T, tracking_limit * d * F, d_shear, G)
        worst = max(np.max(np.abs(seen.T_xx / T - 1.0)), np.max(np.abs(seen.T_yy / T - 1.0)),
                    np.max(f_coll / F) / 3.0)
        return worst - tolerance

    lo = math.log(np.max(f_coll) / (3.0 * tolerance))  # the collision bound alone
    hi = lo + math.log(1e6)
    if excess(lo) <= 0:
        return math.exp(lo)
    return math.exp(optimize.brentq(excess, lo, hi, xtol=1e-10))


# ------------------------------------------------------------------ E.1: viscous dissipation
def viscous_dissipation_case(cell: Cell, row: dict) -> dict:
    """The scene keys of an E.1 row: ν̄, P_g and the wall speeds U_i = −U_o = U/2 from
    St = ρ_s σ² U/(18 µ_g H)."""
    U = cell.wall_speed(row["St"], cell.gas(row["Pg_atm"]))
    return {"flow.mean_volume_fraction": row["nu_bar"], "gas.pressure": f"{row['Pg_atm']!r} atm",
            "walls.inner.velocity": f"{0.5 * U!r} m/s", "walls.outer.velocity": f"{-0.5 * U!r} m/s"}


def viscous_dissipation_row(cell: Cell, row: dict, case) -> dict:
    """The columns of Table 1 (E.1) for one control row and its solved case (empty predictions
    for a failed case), the simple-shear estimate beside T̄^½, and each criterion's verdict."""
    gas = cell.gas(row["Pg_atm"])
    U = cell.wall_speed(row["St"], gas)
    out = {**row, "Ui_cm_s": 100.0 * U / 2.0}
    if case.solution is None:  # its controls may be no flow at all (ν̄ ≥ ν_c): no estimate either
        return {**out, "status": case.status, "message": str(case.error)}
    out["sqrtT_simple_shear_cm_s"] = 100.0 * cell.point(row["nu_bar"], U, gas).sqrtT
    sol = case.solution
    notes = list(case.warnings)
    notes = cell.jammed(sol) + notes
    sqrtT = cell.cross_section_average(sol, "sqrtT_m_per_s")
    F_min = minimum_frame_rate(cell, sol)
    point = cell.point(row["nu_bar"], U, gas, fluctuation_velocity=sqrtT, frame_rate=F_min)
    groups = point.groups()
    evaluation = point.criteria()
    out.update(sqrtT_cm_s=100.0 * sqrtT, Re_T=groups["Re_T"], St_local=groups["St_local"], St_cr=groups["St_cr"],
               F_min_fps=F_min, N_min=groups["N_images"],  # (7.15) at F = F_min
               t_microgravity_min_s=groups["t_microgravity_min"].to("s").magnitude, status="solved",
               message="; ".join(dict.fromkeys(notes + list(evaluation.warnings))))
    out.update(evaluation.verdicts())
    return out


# ------------------------------------------------------------------ E.2: viscous drag
#: The two regions of the drag cell (the distributors D1 at 0 and D2 at π open them) and the
#: prefix of their columns.
DRAG_REGIONS = (("co-flow", "co"), ("counter-flow", "cf"))


def model_pressure_gradient(cell: Cell, R_tau: float) -> float:
    """The development model's R_τ,exp (5.30) for the R_τ of E.2.

    E.2 defines R_τ = ΔP_g/(πR)/(ρ_s σ (U_i/H)²) with U_i the speed of the inner bump axes
    (radius R_i) and R = (R_i + R_o)/2. (5.30) divides the same ΔP_g by the arc R̄π at the
    mean flow radius R̄ and by the model's velocity scale, the speed of the inner flow boundary
    r_0 = U_i r_0/R_i (the wall turns rigidly). So R_τ,exp = R_τ (R/R̄)(R_i/r_0)²."""
    R = 0.5 * (cell.inner_radius + cell.outer_radius)
    R_bar = cell.r0 + 0.5 * cell.gap
    return R_tau * (R / R_bar) * (cell.inner_radius / cell.r0) ** 2


def viscous_drag_case(cell: Cell, row: dict) -> dict:
    """The scene keys of an E.2 row: ν̿, P_g (the mean of the distributors', which the
    model's (5.30) splits ±ΔP_g/2 about it), the inner wall speed U_i from
    St = ρ_s σ² U_i/(18 µ_g H) (the outer wall at rest) and R_τ,exp."""
    U_i = cell.wall_speed(row["St"], cell.gas(row["Pg_atm"]))
    return {"flow.mean_volume_fraction": row["nu_bar_cell"], "development.gas.pressure": f"{row['Pg_atm']!r} atm",
            "walls.inner.velocity": f"{U_i!r} m/s",
            "development.gas.R_tau_exp": model_pressure_gradient(cell, row["R_tau"])}


def viscous_drag_row(cell: Cell, row: dict, case) -> dict:
    """The columns of the drag tables (E.2) for one control row and its solved case: in each
    of the co-flow and counter-flow regions, the means of ν, √T and ū_g over its fully
    developed nodes (where |dψ/dx| is below the model's tolerance, its end nodes at the
    distributors left out; docs/development.md), and whether the region reaches its fully
    developed state. A region without such a stretch has empty columns and the row says so."""
    gas = cell.gas(row["Pg_atm"])
    U_i = cell.wall_speed(row["St"], gas)
    out = {**row, "Ui_cm_s": 100.0 * U_i}
    if case.solution is None:
        return {**out, "status": case.status, "message": str(case.error)}
    sol = case.solution
    U = sol.scales["U_m_per_s"]
    summary = sol.model_summary
    notes = []
    states = {r["name"]: r for r in summary["regions"]}
    for name, prefix in DRAG_REGIONS:
        state = states[name]
        fd = state["fully_developed"]  # the region's fully developed nodes, docs/development.md
        out[f"{prefix}_develops_fully"] = state["develops_fully"]
        out[f"{prefix}_closest_approach"] = state["closest_approach"]
        if fd is None:
            notes.append(f"the {name} region does not develop fully: no stretch of it where ν, ū and T vary by "
                         f"less than the tolerance per L/10")
            continue
        out.update({f"{prefix}_nu_FD": fd["nu_FD"], f"{prefix}_sqrtT_FD_cm_s": 100.0 * U * fd["sqrtT_FD_over_U"],
                    f"{prefix}_ug_cm_s": 100.0 * U * fd["u_g_FD_over_U"],
                    f"{prefix}_us_cm_s": 100.0 * U * fd["u_FD_over_U"],
                    f"{prefix}_FD_length_deg": 360.0 * fd["length_over_L"]})
        if not state["develops_fully"]:
            # both carry the flow rate Q*: a large gap is more likely the other branch of that
            # cross section than a slow approach (docs/design.md)
            notes.append(f"the {name} region levels off at ν = {fd['nu_FD']:.3g}, "
                         f"{100 * state['closest_approach']:.2g}% at best from the Chapter 3 cross section the "
                         f"model pairs with it (ν = {state['nu_FD']:.3g}, the same flow rate): still developing, "
                         "or that cross section's other branch")
    notes = cell.jammed(sol) + notes
    out.update(Q_star=summary["Q_star"], R_tau_exp_model=summary["gas"]["R_tau_exp"], status="solved",
               message="; ".join(dict.fromkeys(notes + list(case.warnings))))
    return out


# ------------------------------------------------------------------ the two series
VISCOUS_DISSIPATION = Experiment(
    "viscous-dissipation", ("nu_bar", "St", "Pg_atm"),
    # ν̄ over the gas closures' fitted range 0.1-0.4 (4.7); St from where the gas dominates the
    # fluctuation energy to the dry limit of Fig. 7.1; Pg down to ε_m = 9.76 λ_g/σ ≈ 0.0065 and
    # Re_T well below 1 (§7.2.2: "partially evacuating the cell")
    {"nu_bar": (0.1, 0.2, 0.3, 0.4), "St": (10.0, 30.0, 100.0, 300.0, 1000.0), "Pg_atm": (0.05, 0.2, 1.0)},
    ("nu_bar", "St", "Pg_atm", "Ui_cm_s", "sqrtT_cm_s", "Re_T", "St_local", "St_cr", "F_min_fps", "N_min"),
    "table1", "gas_cell_appendix_e", viscous_dissipation_case, viscous_dissipation_row,
    shown=("sqrtT_simple_shear_cm_s",))

VISCOUS_DRAG = Experiment(
    "viscous-drag", ("nu_bar_cell", "St", "R_tau", "Pg_atm"),
    # ν̿ inside the gas closures' range 0.1-0.4 in both regions (the gas compacts the counter
    # flow); St around those of Figs. 5.11-5.13 (400, 1000) and down to 100; R_τ around Fig.
    # 5.11's 0.008, where a layer of the counter flow packs at larger values
    {"nu_bar_cell": (0.2, 0.3), "St": (100.0, 400.0, 1000.0), "R_tau": (0.002, 0.008), "Pg_atm": (1.0,)},
    ("nu_bar_cell", "St", "R_tau", "Pg_atm", "Ui_cm_s", "co_nu_FD", "co_sqrtT_FD_cm_s", "co_ug_cm_s", "cf_nu_FD",
     "cf_sqrtT_FD_cm_s", "cf_ug_cm_s"),
    "drag", "development_cell_appendix_e", viscous_drag_case, viscous_drag_row,
    shown=("co_develops_fully", "cf_develops_fully"))

EXPERIMENTS = {e.name: e for e in (VISCOUS_DISSIPATION, VISCOUS_DRAG)}


# ------------------------------------------------------------------ running and writing a matrix
def paired_changes(case, cell: Cell, controls: list[dict]) -> dict:
    """The swept scene keys of a matrix, paired: for each key, its value at every control
    row, from ``case(cell, row)`` (the scene keys of one row)."""
    rows = [case(cell, row) for row in controls]
    return {key: [r[key] for r in rows] for key in rows[0]}




@define(frozen=True)
class Matrix:
    """A computed test matrix: one row per control row, in order (failed solves included)."""

    experiment: Experiment
    rows: tuple

    @property
    def failed(self) -> list[dict]:
        return [r for r in self.rows if r["status"] != "solved"]

    def write(self, directory) -> list[Path]:
        """<table>.csv with exactly the experiment's columns (a failed row: its controls and
        empty predictions), <table>_details.csv with every computed column, status and
        message, and <table>.md: the table with the simple-shear estimate, a pass/fail column
        per criterion, and the reason of every failed row."""
        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        name = self.experiment.table
        columns = self.experiment.columns
        details = list(dict.fromkeys(k for r in self.rows for k in r))
        paths = [out / f"{name}.csv", out / f"{name}_details.csv", out / f"{name}.md"]
        for path, keys in zip(paths, (columns, details)):
            with open(path, "w", newline="") as fh:
                writer = csv.writer(fh)
                writer.writerow(keys)
                writer.writerows([_cell(r.get(k)) for k in keys] for r in self.rows)
        paths[2].write_text(self.markdown())
        return paths

    def markdown(self) -> str:
        e = self.experiment
        verdicts = list(dict.fromkeys(k for r in self.rows for k in r if k.startswith("pass_")))
        extra = [k for k in e.shown if any(k in r for r in self.rows)]
        keys = list(e.columns) + extra + verdicts
        lines = [f"# {e.name}: {len(self.rows)} rows, {len(self.rows) - len(self.failed)} solved", "",
                 "| " + " | ".join(k.removeprefix("pass_") for k in keys) + " |",
                 "|" + "---|" * len(keys)]
        for r in self.rows:
            cells = []
            for k in keys:
                v = r.get(k)
                cells.append(("pass" if v else "FAIL") if k.startswith("pass_") and v is not None else _cell(v) or "—")
            lines.append("| " + " | ".join(cells) + " |")
        notes = [(k, r) for k, r in enumerate(self.rows, 1) if r.get("message")]
        if notes:
            lines += ["", "Notes:", ""]
            lines += [f"- row {k} ({r['status']}): {r['message']}" for k, r in notes]
        return "\n".join(lines) + "\n"


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def run_matrix(name: str, controls: list[dict] | None = None, *, out, executor: str = "processes",
               workers: int | None = None, scheduler: str | None = None, warm_start: bool = False) -> Matrix:
    """The test matrix ``name`` ("viscous-dissipation" or "viscous-drag") for the control rows (default: the
    experiment's grid): the cell solved at every row through ``executor`` (see
    :func:`~granulex.apps.sweep.sweep`, also for ``warm_start``), checkpointed in ``out``/cases
    (the same run on the same directory resumes), the table computed from the solutions."""
    experiment = EXPERIMENTS[name]
    cell = Cell.load(experiment.scene)
    controls = controls if controls is not None else default_controls(experiment)
    changes = paired_changes(experiment.case, cell, controls)
    cases_dir = Path(out) / "cases"
    result = sweep(cell.table, changes, paired=True, executor=executor, workers=workers, scheduler=scheduler,
                   checkpoint=cases_dir, warm_start=warm_start)
    result.write(cases_dir)
    note(f"{len(result.solved)} of {len(result)} solves of the cell converged")
    return Matrix(experiment, tuple(experiment.row(cell, row, case) for row, case in zip(controls, result)))

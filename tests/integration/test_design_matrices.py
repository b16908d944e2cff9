"""The test matrices of Appendix E (`granulex design`): the controls file, the columns of
Table 1 recomputed by hand from the written solutions, failed rows, resuming."""

import csv
import json
import math

import numpy as np
import pytest

from granulex.apps.cli import main
from granulex.apps.design import matrices
from granulex.apps.measure import errors as E
from granulex.core import registry
from granulex.physics.closures import RadialDistribution

TABLE1 = "nu_bar,St,Pg_atm,Ui_cm_s,sqrtT_cm_s,Re_T,St_local,St_cr,F_min_fps,N_min".split(",")
SIGMA, RHO_S, H, R_BAR = 0.002, 6710.0, 0.014, 0.219  # Appendix E


def air(P_atm, T=293.15):
    """µ_g by Sutherland (U.S. Standard Atmosphere 1976), ρ_g by the ideal-gas law."""
    mu = 1.458e-6 * T**1.5 / (T + 110.4)
    return mu, P_atm * 101325.0 * 28.9644e-3 / (8.314462618 * T)


def write_controls(path, rows, header="nu_bar,St,Pg_atm"):
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


@pytest.fixture(scope="module")
def matrix(tmp_path_factory):
    out = tmp_path_factory.mktemp("design")
    controls = write_controls(out / "controls.csv", ["0.3,100,1", "0.2,300,0.2", "0.7,100,1"])
    code = main(["--quiet", "design", "viscous-dissipation", "--controls", str(controls), "--out", str(out / "m"),
                 "--executor", "serial"])
    return code, out / "m"


def rows_of(path):
    return list(csv.DictReader(open(path)))


def test_table1_has_exactly_the_appendix_columns_and_a_row_per_control(matrix):
    code, out = matrix
    assert code == 3  # one row's solve failed (ν̄ = 0.7 > ν_c), every row is written
    with open(out / "table1.csv") as fh:
        assert next(csv.reader(fh)) == TABLE1
    rows = rows_of(out / "table1.csv")
    assert [(r["nu_bar"], r["St"], r["Pg_atm"]) for r in rows] == [("0.3", "100", "1"), ("0.2", "300", "0.2"),
                                                                    ("0.7", "100", "1")]
    assert all(rows[2][k] == "" for k in ("sqrtT_cm_s", "St_local", "F_min_fps"))  # no prediction for it
    details = rows_of(out / "table1_details.csv")
    assert details[2]["status"] == "SceneError" and "mean volume fraction" in details[2]["message"]
    md = (out / "table1.md").read_text()
    assert "isotropy" in md and "row 3 (SceneError)" in md and "sqrtT_simple_shear_cm_s" in md


@pytest.mark.parametrize("k", [0, 1])
def test_every_column_recomputed_by_hand(matrix, k):
    _, out = matrix
    row = {key: float(v) for key, v in rows_of(out / "table1.csv")[k].items()}
    nu_bar, St, P = row["nu_bar"], row["St"], row["Pg_atm"]
    mu, rho_g = air(P)
    U = 18 * mu * H * St / (RHO_S * SIGMA**2)  # St ≡ ρ_s σ² U/(18 µ_g H), U = U_i − U_o = 2U_i
    assert row["Ui_cm_s"] == pytest.approx(100 * U / 2, rel=1e-5)
    prof = rows_of(out / "cases" / f"case_{k}" / "profiles.csv")
    y = np.array([float(p["y_m"]) for p in prof])
    w = np.array([float(p["sqrtT_m_per_s"]) for p in prof])
    r = R_BAR - H / 2 + y
    sqrtT = np.trapezoid(w * r, r) / np.trapezoid(r, r)  # the cross-section average T̄^½
    assert row["sqrtT_cm_s"] == pytest.approx(100 * sqrtT, rel=1e-5)
    assert row["Re_T"] == pytest.approx(rho_g * SIGMA * sqrtT / mu, rel=1e-4)  # (7.3)
    G = nu_bar * (2 - nu_bar) / (2 * (1 - nu_bar) ** 3)  # Carnahan–Starling, ν < 0.49
    tau_v = RHO_S * SIGMA**2 / (18 * mu)
    assert row["St_local"] == pytest.approx(24 / math.sqrt(math.pi) * G * sqrtT / SIGMA * tau_v, rel=1e-4)  # (7.8)-(7.9)
    eps_m = 9.76 * 16 / 5 * mu / math.sqrt(2 * math.pi * P * 101325.0 * rho_g) / SIGMA  # (4.4)
    R_diss = registry.resolve("granulex.closures", "verberg_koch")().R_diss(nu_bar, G, eps_m, row["Re_T"])
    St_cr = 2.5 * (3 / 0.1 * (1 + 1.6 * G) / (1 + 4 * G) - 1) * R_diss  # (7.11), ε_p = 10%
    assert row["St_cr"] == pytest.approx(St_cr, rel=1e-4)
    assert row["N_min"] == pytest.approx(700 / nu_bar * row["F_min_fps"] * SIGMA / (2 * U), rel=1e-5)  # (7.14)-(7.15)


def test_f_min_is_where_the_worst_tracking_or_collision_error_reaches_the_tolerance(matrix):
    _, out = matrix
    row = rows_of(out / "table1.csv")[0]
    prof = rows_of(out / "cases" / "case_0" / "profiles.csv")
    u, T, nu, y = (np.array([float(p[k]) for p in prof]) for k in ("u_m_per_s", "T_m2_per_s2", "nu", "y_m"))
    G = registry.resolve("granulex.closures", "carnahan_starling_torquato", base=RadialDistribution)().G(nu)
    f_coll = 24 / math.sqrt(math.pi) * G * np.sqrt(T) / SIGMA

    def worst(F):  # |T̃/T − 1| of (6.11), (6.12) with U_tr = (d/4)F, and α/3 of (6.30)
        seen = E.rectangle_window(u, T, 0.25 * SIGMA * F, SIGMA * np.gradient(u, y), G)
        return max(np.max(np.abs(seen.T_xx / T - 1)), np.max(np.abs(seen.T_yy / T - 1)), np.max(f_coll / F) / 3)

    F_min = float(row["F_min_fps"])
    assert worst(F_min) == pytest.approx(0.10, abs=2e-4)
    assert worst(0.95 * F_min) > 0.10 > worst(1.05 * F_min)


def test_rerunning_a_matrix_needs_resume_and_then_solves_nothing_again(matrix, capsys):
    _, out = matrix
    controls = out.parent / "controls.csv"
    argv = ["design", "viscous-dissipation", "--controls", str(controls), "--out", str(out), "--executor", "serial"]
    assert main(argv) == 2
    assert "finish it with --resume" in capsys.readouterr().err
    assert main(argv + ["--resume"]) == 3
    assert "3 of 3 cases finished, 0 to compute" in capsys.readouterr().err


@pytest.mark.parametrize("text, expected", [
    ("nu_bat,St,Pg_atm\n0.3,20,1\n", "did you mean 'nu_bar'"),
    ("nu_bar,St\n0.3,20\n", "missing: Pg_atm"),
    ("nu_bar,St,Pg_atm\n0.3,twenty,1\n", "line 2, St = 'twenty': expected a positive number"),
    ("nu_bar,St,Pg_atm\n0.3,20,-1\n", "line 2, Pg_atm = '-1': expected a positive number"),
    ("nu_bar,St,Pg_atm\n0.3,20\n", "3 values, one per column"),
    ("", "it is empty"),
    ("nu_bar,St,Pg_atm\n", "at least one row"),
])
def test_a_bad_controls_file_is_one_line_naming_what_is_wrong(tmp_path, capsys, text, expected):
    path = tmp_path / "c.csv"
    path.write_text(text)
    assert main(["design", "viscous-dissipation", "--controls", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert expected in err and err.count("\n") == 1 and not (tmp_path / "o").exists()


def test_unknown_experiments_and_missing_files_are_bad_input(tmp_path, capsys):
    assert main(["design", "viscous-dissipaton", "--out", str(tmp_path / "o")]) == 2
    assert "did you mean 'viscous-dissipation'" in capsys.readouterr().err
    assert main(["design", "viscous-dissipation", "--controls", str(tmp_path / "none.csv")]) == 2
    assert "a CSV file with the columns nu_bar,St,Pg_atm" in capsys.readouterr().err


def test_the_default_grid_spans_the_thesis_ranges():
    rows = matrices.default_controls(matrices.VISCOUS_DISSIPATION)
    assert len(rows) == 4 * 5 * 3
    assert {r["nu_bar"] for r in rows} == {0.1, 0.2, 0.3, 0.4}  # the gas closures' fitted range (4.7)
    assert min(r["St"] for r in rows) == 10 and max(r["St"] for r in rows) == 1000  # both limits of Fig. 7.1
    # the lowest pressure keeps ε_m = 9.76 λ_g/σ < 0.01, a continuum lubrication layer (4.4)
    mu, rho = air(min(r["Pg_atm"] for r in rows))
    assert 9.76 * 16 / 5 * mu / math.sqrt(2 * math.pi * 0.05 * 101325 * rho) / SIGMA < 0.01


# ------------------------------------------------------------------ E.2: viscous drag
DRAG = ("nu_bar_cell,St,R_tau,Pg_atm,Ui_cm_s,co_nu_FD,co_sqrtT_FD_cm_s,co_ug_cm_s,cf_nu_FD,cf_sqrtT_FD_cm_s,"
        "cf_ug_cm_s").split(",")
R_I, R_O = 0.210, 0.228  # the bump axes (E.2: R = (R_i + R_o)/2)


@pytest.fixture(scope="module")
def drag(tmp_path_factory):
    """Fig. 5.11's pressure gradient at St = 100, a weaker one at St = 400 (its co-flow never
    levels off), and R_τ → 0 (no gas circulation)."""
    out = tmp_path_factory.mktemp("drag")
    controls = write_controls(out / "controls.csv", ["0.3,100,0.008,1", "0.2,400,0.002,1", "0.3,100,1e-6,1"],
                              header="nu_bar_cell,St,R_tau,Pg_atm")
    code = main(["--quiet", "design", "viscous-drag", "--controls", str(controls), "--out", str(out / "m"),
                 "--workers", "2"])
    return code, out / "m", rows_of(out / "m" / "drag_details.csv")


def case_summary(out, k):
    return json.loads((out / "cases" / f"case_{k}" / "summary.json").read_text())


def test_the_drag_table_has_exactly_the_appendix_columns_and_says_where_a_region_does_not_develop(drag):
    code, out, details = drag
    assert code == 0
    with open(out / "drag.csv") as fh:
        assert next(csv.reader(fh)) == DRAG
    rows = rows_of(out / "drag.csv")
    assert [r["R_tau"] for r in rows] == ["0.008", "0.002", "1e-06"]
    assert all(rows[0][k] for k in DRAG)  # both regions of Fig. 5.11's gradient level off
    assert all(rows[1][k] == "" for k in ("co_nu_FD", "co_sqrtT_FD_cm_s", "co_ug_cm_s")) and rows[1]["cf_nu_FD"]
    assert "the co-flow region does not develop fully" in details[1]["message"]
    assert "row 2 (solved): the co-flow region does not develop fully" in (out / "drag.md").read_text()


@pytest.mark.parametrize("k", [0, 1])
def test_the_controls_are_those_of_appendix_e2(drag, k):
    """St = ρ_s σ² U_i/(18 µ_g H) with the inner wall's speed, the outer wall at rest, and
    R_τ = ΔP_g/(πR)/(ρ_s σ (U_i/H)²) from the distributors' solved pressures."""
    _, out, details = drag
    row, s = details[k], case_summary(out, k)
    mu, _ = air(float(row["Pg_atm"]))
    inner, outer = (next(w for w in s["walls"] if w["name"] == n) for n in ("inner", "outer"))
    assert outer["wall_speed_m_per_s"] == 0.0
    U_i = inner["wall_speed_m_per_s"] * 210.0 / 212.0  # the rigid wall's speed at the flow boundary, r = 212 mm
    assert float(row["Ui_cm_s"]) == pytest.approx(100.0 * U_i, rel=1e-5)  # as written (6 digits)
    assert RHO_S * SIGMA**2 * U_i / (18.0 * mu * H) == pytest.approx(float(row["St"]), rel=1e-9)
    P = {d["name"]: d["P_g_over_rhosU2"] for d in s["gas"]["distributors"]}
    U = s["scales"]["U_m_per_s"]
    dP = (P["D1"] - P["D2"]) * RHO_S * U**2
    R = 0.5 * (R_I + R_O)
    assert dP / (math.pi * R) / (RHO_S * SIGMA * (U_i / H) ** 2) == pytest.approx(float(row["R_tau"]), rel=1e-9)


@pytest.mark.parametrize("k", [0, 1])
def test_the_fully_developed_means_conserve_the_mass_of_each_phase(drag, k):
    """In a fully developed stretch ν ū_s = Q* U (the solids, (5.14)) and (1 − ν) ū_g = Q_g* U
    (the gas of that region, (5.31) without leaks), to the small variation left in the stretch."""
    _, out, details = drag
    row, s = details[k], case_summary(out, k)
    U = 100.0 * s["scales"]["U_m_per_s"]  # cm/s
    Q_g = {d["name"]: d["Q_g_after"] for d in s["gas"]["distributors"]}
    for prefix, injector in (("co", "D1"), ("cf", "D2")):
        if not row[f"{prefix}_nu_FD"]:
            continue
        nu, u_s, u_g = (float(row[f"{prefix}_{c}"]) for c in ("nu_FD", "us_cm_s", "ug_cm_s"))
        assert nu * u_s == pytest.approx(s["Q_star"] * U, rel=1e-3)
        assert (1.0 - nu) * u_g == pytest.approx(Q_g[injector] * U, rel=1e-3)


def test_without_a_pressure_gradient_both_regions_are_the_same_uniform_flow_and_the_gas_moves_with_it(drag):
    """R_τ → 0: no gas circulates, the two regions are one θ-uniform flow at ν̿, and the gas,
    moved by the drag alone, has the solids' velocity."""
    _, out, details = drag
    row = details[2]
    for c in ("nu_FD", "sqrtT_FD_cm_s", "ug_cm_s"):
        assert float(row[f"co_{c}"]) == pytest.approx(float(row[f"cf_{c}"]), rel=1e-3)
    assert float(row["co_nu_FD"]) == pytest.approx(0.3, rel=1e-3)
    assert float(row["co_ug_cm_s"]) == pytest.approx(float(row["co_us_cm_s"]), rel=1e-3)
    assert row["co_develops_fully"] == row["cf_develops_fully"] == "true"


def test_a_drag_controls_file_with_the_dissipation_columns_is_one_line_with_a_suggestion(tmp_path, capsys):
    path = write_controls(tmp_path / "c.csv", ["0.3,100,1"])
    assert main(["design", "viscous-drag", "--controls", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'nu_bar_cell'" in err and err.count("\n") == 1 and not (tmp_path / "o").exists()


def test_the_default_drag_grid_is_the_figures_range_of_the_development_model():
    rows = matrices.default_controls(matrices.VISCOUS_DRAG)
    assert len(rows) == 2 * 3 * 2
    assert {r["St"] for r in rows} >= {400.0, 1000.0}  # Figs. 5.11-5.13
    assert max(r["R_tau"] for r in rows) == 0.008  # Fig. 5.11's R_τ,exp
    assert all(0.1 <= r["nu_bar_cell"] <= 0.4 for r in rows)  # the gas closures' fitted range (4.7)

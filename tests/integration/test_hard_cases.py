"""Hard cases stay numerically stable (accuracy issue, items 6-7).

Every scene of tests/hard_cases/cases.toml either solves cleanly (residual ≤ 1e-10, finite
fields, √T > 0, 0 < ν < ν_c, exact ν̄, closed energy budget) or raises a ConvergenceError
with a finite residual history and a hint naming the likely cause — never NaN, inf or
another exception type (the contract is tests/hard_cases/__init__.py). Known contract
breaks are xfail(strict=True) in the table, so they stay visible and the test fails once
the solver is fixed. The outcome table is docs/hard_cases.md (`python -m tests.hard_cases`).
"""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import granulex
from granulex.io.convert import problem_from_scene
from tests.hard_cases import CASES_FILE, GENERIC_HINTS, check_scene, error_violations, load_cases, solution_violations

CASES = load_cases()
DOC = Path(__file__).resolve().parents[2] / "docs" / "hard_cases.md"


def _param(case):
    marks = []
    if case.slow:
        marks.append(pytest.mark.slow)
    if case.xfail:
        marks.append(pytest.mark.xfail(strict=True, reason=case.xfail))
    return pytest.param(case, id=case.name, marks=marks)


@pytest.mark.parametrize("case", [_param(c) for c in CASES.values()])
def test_hard_case_meets_the_contract(case):
    outcome = check_scene(case.scene())
    assert outcome.ok, f"{case.name} ({case.tests}): {outcome.describe()}"


# ------------------------------------------------------------------ the table itself
def test_the_table_has_at_least_30_named_cases_with_a_purpose():
    assert len(CASES) >= 30
    for case in CASES.values():
        assert case.name.isidentifier() and case.tests and case.group, case.name


def test_every_case_is_a_valid_scene():
    for case in CASES.values():
        scene = case.scene()
        assert scene.source.endswith(case.name)
        assert problem_from_scene(scene).H > 0


def bumps(wall):
    """The bumps of a bounding wall (a binary mixture's: its reference constituent's)."""
    wall = getattr(wall, "reference_wall", wall)
    return getattr(wall, "bumps", wall)


def test_the_table_spans_the_required_ranges():
    scenes = {name: c.scene() for name, c in CASES.items()}
    problems = {name: problem_from_scene(s) for name, s in scenes.items()}
    nu_bar = [p.nu_bar for p in problems.values()]
    assert min(nu_bar) <= 0.02 and max(nu_bar) >= 0.60
    e = [s.reference_phase.restitution for s in scenes.values()]
    assert min(e) <= 0.5 and max(e) == 1.0
    # e = 1 with dissipative walls
    assert any(s.particles is not None and s.particles.restitution == 1.0 and s.particles.friction == 0.0
               and any(bumps(w).restitution < 1 for w in s.bounding_walls) for s in scenes.values())
    assert any(bumps(w).restitution >= 0.999 for s in scenes.values() for w in s.bounding_walls)
    sin_theta = [bumps(w).sin_theta for s in scenes.values() for w in s.bounding_walls]
    assert max(sin_theta) >= 0.999 and min(sin_theta) <= 0.05
    speeds = [p.wall_speeds for p in problems.values()]
    assert any(a * b < 0 for a, b in speeds), "counter-moving walls"
    assert any(a * b > 0 for a, b in speeds), "co-moving walls"
    assert any(a == b == 0 for a, b in speeds), "walls at rest, body-force driven"
    assert max(abs(p.Fr) for p in problems.values()) >= 0.02
    H = [p.H for p in problems.values()]
    assert min(H) <= 3.0 + 1e-9 and max(H) >= 200.0 - 1e-9
    annuli = [p for p in problems.values() if p.metric == "cylindrical"]
    assert max(p.H / p.R_bar for p in annuli) >= 1 / 3 - 1e-9
    assert max(getattr(w, "reference_wall", w).friction for s in scenes.values() for w in s.side_walls) >= 0.5
    assert any(not s.side_walls for s in scenes.values()) and any(s.side_walls for s in scenes.values())
    # binary mixtures (§3.2): a size ratio of 2, a trace species, both theories, the Couette cell
    mixtures = {n: p.part("mixture") for n, p in problems.items() if "mixture" in p.parts}
    assert max(m.theory.size_ratio for m in mixtures.values()) >= 2.0
    assert min(min(m.number_fraction_A, 1 - m.number_fraction_A) for m in mixtures.values()) <= 0.01
    assert {m.theory.name for m in mixtures.values()} == {"jenkins_mancini", "arnarson_jenkins"}
    assert any(problems[n].metric == "cylindrical" for n in mixtures)
    # gas (Chapter 4): St' down to 1, Re' up to 50, ν̄ from 0.05 to 0.5
    gas = [p for p in problems.values() if "gas" in p.parts]
    assert min(p.part("gas").St_prime(p.H) for p in gas) <= 1.0 + 1e-4
    assert max(p.part("gas").Re_prime(p.H) for p in gas) >= 50.0 * (1 - 1e-4)
    assert min(p.nu_bar for p in gas) <= 0.05 and max(p.nu_bar for p in gas) >= 0.5


def test_the_slow_cases_are_the_long_ones():
    slow = {c.name for c in CASES.values() if c.slow}
    assert {"H_200_periodic", "H_200_side_walls"} <= slow
    for case in CASES.values():
        points = case.set.get("solver.points", 128)
        if points > 512:
            assert case.slow, case.name


def test_docs_table_lists_every_case():
    text = DOC.read_text()
    for name in CASES:
        assert f"`{name}`" in text, f"{name} is missing from {DOC.name}; regenerate with python -m tests.hard_cases"


def test_the_case_file_is_where_the_doc_says():
    assert CASES_FILE.name == "cases.toml" and CASES_FILE.is_file()


# ------------------------------------------------------------------ the contract checker
def _fake_solution(**changes):
    n = 9
    base = dict(u_over_U=np.linspace(-0.4, 0.4, n), sqrtT_over_U=np.full(n, 0.1), nu=np.full(n, 0.3),
                pressure=np.full(n, 0.01), residual=1e-12, nu_bar=0.3, nu_bar_target=0.3,
                energy_budget={"a": 1.0, "b": -1.0}, budget_closure=0.0,
                walls=[{"name": "bottom", "slip_over_U": 0.1, "stress_ratio": 0.3, "energy_flux": 0.1}])
    base.update(changes)
    return SimpleNamespace(**base)


def test_the_checker_accepts_a_clean_solution():
    assert solution_violations(_fake_solution(), 0.3) == []


@pytest.mark.parametrize("changes, fragment", [
    ({"u_over_U": np.array([0.0, np.nan])}, "u_over_U is not finite"),
    ({"sqrtT_over_U": np.array([0.1, 0.0])}, "√T/U"),
    ({"nu": np.array([0.3, 0.64])}, "not inside"),
    ({"residual": 2e-10}, "residual"),
    ({"residual": float("nan")}, "residual"),
    ({"nu_bar": 0.3 + 1e-9}, "differs from the target"),
    ({"budget_closure": 1.0}, "closure"),
    ({"energy_budget": {"a": np.inf, "b": -1.0}}, "not finite"),
])
def test_the_checker_flags_every_broken_bound(changes, fragment):
    found = solution_violations(_fake_solution(**changes), 0.3)
    assert any(fragment in v for v in found), found


def test_the_checker_wants_a_cause_and_a_finite_history():
    ok = granulex.ConvergenceError("no convergence", [1.0, 0.5], "a layer near ν_c formed at x/H = 0.00")
    assert error_violations(ok) == []
    assert error_violations(granulex.ConvergenceError("x", [1.0], ""))
    assert error_violations(granulex.ConvergenceError("x", [], "cause"))
    assert error_violations(granulex.ConvergenceError("x", [1.0, float("nan")], "cause"))
    assert error_violations(granulex.ConvergenceError("x", [1.0], GENERIC_HINTS[0]))

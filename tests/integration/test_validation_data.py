"""The committed DEM data (granulex/validation_data): physically consistent, and the continuum
against it (docs/validation.md). The re-run of a committed case is opt-in (-m slow)."""

import json
import math

import pytest

from granulex.apps.dem.campaign import CASES, data_dir, dem_arguments, scene_path
from granulex.apps.dem.engine import unavailable_reason
from granulex.apps.dem.reduce import read

COMMITTED = [c for c in CASES if (data_dir() / c / "dem_summary.json").is_file()]


def test_every_campaign_case_is_committed_with_its_scene():
    assert COMMITTED == list(CASES)
    for case in CASES:
        assert scene_path(case).is_file()


@pytest.mark.parametrize("case", COMMITTED)
def test_committed_cell_is_consistent(case):
    profiles, s = read(data_dir() / case)
    bottom, top = s["walls"]
    # steady shear: one shear stress through the cell, so the two walls' tractions balance
    se = math.hypot(bottom["S_over_rhosU2_se"], top["S_over_rhosU2_se"])
    assert abs(bottom["S_over_rhosU2"] + top["S_over_rhosU2"]) <= 3.5 * se + 1e-12, case
    # and one normal stress (no body force): N equal at both walls
    se_n = math.hypot(bottom["N_over_rhosU2_se"], top["N_over_rhosU2_se"])
    assert abs(bottom["N_over_rhosU2"] - top["N_over_rhosU2"]) <= 3.5 * se_n, case
    # the symmetric cell is symmetric: S/N opposite at the two walls (the slips too, but they
    # relax with the slowest mode of the cell and differ by more than their block errors in
    # some cells; docs/validation.md folds them with that difference as their error)
    se_r = math.hypot(bottom["stress_ratio_se"], top["stress_ratio_se"])
    assert abs(bottom["stress_ratio"] + top["stress_ratio"]) <= 3.5 * se_r, case
    assert bottom["slip_over_U"] > 0 > top["slip_over_U"]
    assert s["overlap_max_over_sigma"] <= 1e-3, case  # rigid spheres: overlaps below 0.1 % σ
    # the profiles hold the scene's spheres (within the bins every block saw)
    width = s["case"]["H_over_sigma"] / round(s["case"]["H_over_sigma"] / 0.5)
    assert sum(profiles["nu"]) * width / s["case"]["H_over_sigma"] == pytest.approx(s["case"]["nu_bar"], rel=0.02)
    assert set(s["steadiness"]["quantities"]) >= {"sqrtT_c_over_U", "nu_c", "slip_bottom", "ratio_top"}


@pytest.mark.slow
@pytest.mark.skipif(unavailable_reason() is not None, reason=f"DEM extra not usable: {unavailable_reason()}")
def test_a_committed_case_is_reproduced(tmp_path):
    """`granulex dem` with the campaign's options reproduces a committed cell within the
    statistical errors (a different machine gives a different trajectory, not different
    averages). The spheres start as the committed run's did, from the scene's continuum
    solution with the closed-form walls (the default when the campaign ran): this dense,
    dissipative cell still remembers its start after 500 σ/U (started from the quadrature's
    hotter profile, its T_c came out 4.5 standard errors higher and still falling;
    docs/validation.md). About 4 minutes."""
    import tomllib

    from granulex.apps.cli import main
    from granulex.apps.dem.validation import _changed

    from .test_cli import _write

    case = "square_e080_nu30"
    start = _write(tmp_path, _changed(tomllib.loads(scene_path(case).read_text()), {"flux_model": "expansion"}))
    args = dem_arguments(case, tmp_path / case)
    args[1] = str(start)
    assert main(["--quiet"] + args) == 0
    new = json.loads((tmp_path / case / "dem_summary.json").read_text())
    old = json.loads((data_dir() / case / "dem_summary.json").read_text())
    for a, b in zip(new["walls"], old["walls"]):
        for key in ("slip_over_U", "stress_ratio", "N_over_rhosU2"):
            assert abs(a[key] - b[key]) <= 4 * math.hypot(a[key + "_se"], b[key + "_se"]), (key, a[key], b[key])
    c, d = new["centre"], old["centre"]
    for key in ("sqrtT_c_over_U", "nu_c"):
        assert abs(c[key] - d[key]) <= 4 * math.hypot(c[key + "_se"], d[key + "_se"]), (key, c[key], d[key])


def _errors(case, **changes):
    from granulex.apps.dem.validation import _changed, folded_continuum, folded_dem
    from granulex.io.api import solve
    from granulex.io.scene import Scene
    import tomllib

    table = tomllib.loads(scene_path(case).read_text())
    cont = folded_continuum(solve(Scene.from_dict(_changed(table, changes))))
    dem = folded_dem(json.loads((data_dir() / case / "dem_summary.json").read_text()))
    return {q: ((cont[q] - dem[q][0]) / abs(dem[q][0]), dem[q][1] / abs(dem[q][0])) for q in dem}


SQUARE_FRICTIONLESS = [c for c in COMMITTED if c.startswith("square_") and "_mu" not in c]


@pytest.mark.parametrize("case", SQUARE_FRICTIONLESS)
def test_lattice_bumpiness_beats_the_minimum_sin_theta(case):
    """Issue 11: sin θ = (d + s)/(d + σ), the minimum over the lattice, puts T_c far too low and
    the slip far too high; the lattice's arithmetic mean (arrangement = "square") is closer to
    DEM in both, under either flux model."""
    for model in ("expansion", "quadrature"):
        minimum = _errors(case, arrangement="random", flux_model=model)
        lattice = _errors(case, arrangement="square", flux_model=model)
        for q in ("T_c", "slip"):
            assert abs(lattice[q][0]) < abs(minimum[q][0]), (case, model, q, lattice[q], minimum[q])


TARGETS = {"T_c": 0.10, "slip": 0.10, "S/N": 0.05}  # issue 11, frictionless cells
E090_SQUARE = [c for c in SQUARE_FRICTIONLESS if c.startswith("square_e090_")]


@pytest.mark.parametrize("case", E090_SQUARE)
def test_square_lattice_scene_meets_the_targets_at_e_0p9(case):
    """The committed scene as a user writes it (arrangement = "square": the arithmetic mean of
    §4.2.2 and, by default on an ordered wall, flux_model = "quadrature"; nothing else) is
    within 10 % of DEM in T_c and slip and 5 % in S/N, each widened by twice the DEM value's
    own relative standard error, for e = 0.9 at every ν̄ (docs/validation.md gives the e = 0.8
    and 0.95 cells, where it is not)."""
    errors = _errors(case)
    for q, target in TARGETS.items():
        err, se = errors[q]
        assert abs(err) <= target + 2 * se, (case, q, err, se)

"""Figures 7.1, 7.3, 7.4, 7.5 (granulex.apps.design.figures): drawn, and what they show checked
against the limits and the thesis's fits."""

import numpy as np
import pytest

from granulex.apps import figures as table
from granulex.apps.design import criteria as C
from granulex.apps.design import figures as F


def _png(path):
    assert path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("number", ["7.1", "7.5"])
def test_the_cli_table_draws_the_closed_form_figures(tmp_path, number):
    _png(table.figure(number, tmp_path))


def test_figure_7_1_joins_its_two_limits(tmp_path):
    out = F.figure_7_1(tmp_path / "f71.png")
    _png(tmp_path / "f71.png")
    x, St = out["x"], out["St"]
    assert np.all(np.diff(x) > 0)  # more inertia, more agitation
    assert x[-1] == pytest.approx(out["large_St"], rel=0.01)  # (7.5) at St = 10⁴
    assert x[0] == pytest.approx(out["small_St"][0], rel=0.01)  # (7.6) at St = 0.1
    # with e_eff = 0.8 the St → ∞ value is the dry √(J/(15(1 − e_eff))) (§7.1.1: gas inertia negligible)
    from granulex.gas.simple_shear import dry_limit
    assert out["large_St"] == pytest.approx(dry_limit(0.3, 0.8), rel=2e-3)


def test_figure_7_3_places_the_steady_states_of_fig_7_2(tmp_path):
    out = F.figure_7_3(tmp_path / "f73.png")
    _png(tmp_path / "f73.png")
    assert len(out) == 9
    for nu in F.FIG_7_3["nu_bar"]:
        x = [out[(nu, e)][0] for e in F.FIG_7_3["restitution"]]
        # more elastic grains are hotter, so they relax faster (smaller [(1 + 4G) T̄*^½]⁻¹)
        assert np.all(np.diff(x) < 0)
    # denser flows carry more pressure per unit T (1 + 4G): at one e, the densest relaxes fastest
    assert out[(0.43, 0.85)][0] < out[(0.33, 0.85)][0] < out[(0.23, 0.85)][0]


def test_figure_7_4_kinetic_theory_against_the_fit_7_38(tmp_path):
    out = F.figure_7_4(tmp_path / "f74.png")
    _png(tmp_path / "f74.png")
    nitinol, elastic = (out[label] for label in F.IMPACTS_7_4)
    for r in nitinol.values():
        # the premise of (7.37): the response to Fr_x is linear, Δu* ≈ c Fr/T*^½, within 20% up to the
        # 5% of U that (7.39) allows (it grows faster than linearly: +14% at Δu* = 4% for ν̄ = 0.3)
        small = r["du"] <= C.RESIDUAL_TOLERANCE
        assert small.sum() >= 3
        assert np.all(np.abs(r["du"][small] / r["ratios"][small] / r["c"] - 1) < 0.2)
    # nearly elastic, frictionless grains reproduce the thesis's fit within 25% over its range
    # (docs/design.md: with the Nitinol impact properties c is up to 2.3 times the fit)
    for nu, r in elastic.items():
        assert r["c"] == pytest.approx(C.residual_acceleration_coefficient(nu), rel=0.25)
    # the simple analysis (7.32) + (7.36) has the size of the kinetic theory's c, not its value
    simple = np.interp(list(elastic), out["simple_nu"], out["simple"][list(F.IMPACTS_7_4)[1]])
    assert np.all((simple > 0.3 * np.array([r["c"] for r in elastic.values()]))
                  & (simple < 1.1 * np.array([r["c"] for r in elastic.values()])))


def test_figure_7_5_flow_rate_sensitivity(tmp_path):
    out = F.figure_7_5(tmp_path / "f75.png")
    _png(tmp_path / "f75.png")
    for nu, (X, y) in out.items():
        assert np.all(np.diff(y) > 0) and y[-1] == pytest.approx(C.DRAG_CHANGE, rel=0.02)
        # half the change where the driven flow equals the entrained one, R_τSt = C_Q ν̄(1 − ν̄) R_drag
        half = C.flow_rate_coefficient(nu) * nu * (1 - nu) * C._R_drag(nu, None, None)
        assert C.flow_rate_sensitivity(nu, half) == pytest.approx(C.DRAG_CHANGE / 2, rel=1e-12)
    # denser beds need a larger pressure gradient for the same sensitivity
    at_10 = [np.interp(10.0, X, y) for X, y in out.values()]
    assert np.all(np.diff(at_10) < 0)

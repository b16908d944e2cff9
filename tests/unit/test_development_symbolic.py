"""The averaged balances of Chapter 5: the sympy derivation of (5.25)-(5.26), its straight
limit against the printed (5.15)-(5.16), and the hand-coded terms the model evaluates."""

import numpy as np
import pytest

sp = pytest.importorskip("sympy", reason="the derivation of Chapter 5's averages needs sympy")

from granulex.development import averaging as av  # noqa: E402
from granulex.symbolic import development as d  # noqa: E402


def test_the_first_order_profile_is_the_printed_one():
    """(5.20) solved to O(δ) is (5.21)-(5.22) as printed, with u_sh = u(R_o) − u(R_i)."""
    f0, f1 = d.parallel_profile()
    assert sp.simplify(f1 - d.printed_first_order_profile()) == 0
    # zero plain mean (ū_FD is the mean) and the difference across the channel is u_sh
    f = f0 + d.delta * f1
    assert sp.simplify(d.cross_section_mean(f)) == 0
    assert sp.simplify(f.subs(d.s, d.HALF) - f.subs(d.s, -d.HALF) - d.u_sh) == 0


def test_the_derived_equations_reduce_to_the_printed_straight_ones_as_delta_vanishes():
    """δ → 0: the averaged angular-momentum and energy balances are (5.15) and (5.16) (with
    A*² in the shear production), symbolically; the divergence and pressure working are exact."""
    out = d.straight_limit()
    assert out == {"momentum": 0, "energy": 0, "pressure_working": 0, "divergence": 0}


def test_the_hand_coded_terms_are_the_derived_ones():
    """Every term of granulex.development.averaging against the derivation, at random points
    (δ up to 0.3, both signs of the shear and curvature)."""
    terms = d.averaged_terms()
    nu, nu_x, P, lam, eta = terms["symbols"]
    args = (d.Q, nu, P, lam, eta, nu_x, d.u_sh, d.A, d.delta, d.H)
    f = {k: sp.lambdify(args, terms[k]) for k in ("momentum_flux", "shear_production", "normal_production",
                                                 "pressure_working")}
    walls = sp.lambdify(args, terms["wall_velocities"])
    rng = np.random.default_rng(12)
    for _ in range(20):
        Q, n, p, l, e, nx, ush, A, dl, H = (rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6), rng.uniform(0.01, 1),
                                            rng.uniform(0.01, 1), rng.uniform(0.01, 1), rng.normal(0, 0.01),
                                            rng.normal(0, 0.7), rng.normal(0, 0.7), rng.uniform(0, 0.3),
                                            rng.uniform(2, 20))
        a = (Q, n, p, l, e, nx, ush, A, dl, H)
        assert av.momentum_flux(Q, n, p, l, e, nx, ush, A, dl) == pytest.approx(f["momentum_flux"](*a), rel=1e-12)
        assert av.shear_production(Q / n, e, H, ush, A, dl) == pytest.approx(f["shear_production"](*a), rel=1e-12)
        assert av.normal_production(Q, n, l, e, nx, ush, A, dl) == pytest.approx(f["normal_production"](*a),
                                                                                 rel=1e-12, abs=1e-300)
        assert av.pressure_working(p, Q, n, nx) == pytest.approx(f["pressure_working"](*a), rel=1e-12)
        assert np.allclose(av.wall_velocities(ush, A, dl), walls(*a), rtol=1e-12)


def test_the_wall_weights_are_the_radii_of_the_walls():
    """The tractions enter the torque balance with (r/R)², the fluxes the energy balance with r/R."""
    assert av.wall_weights(0.2) == ((0.9**2, 1.1**2), (0.9, 1.1))
    assert av.wall_weights(0.0) == ((1.0, 1.0), (1.0, 1.0))

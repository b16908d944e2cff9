"""The equations of Chapter 7 that are derived in the thesis, re-derived with sympy, and the
restorations docs/design.md records checked against them. sympy is imported here only: the
design functions (granulex.apps.design.criteria) never import it."""

import math

import pytest

sp = pytest.importorskip("sympy")

from granulex.apps.design import criteria as C  # noqa: E402

pos = dict(positive=True)
rho_s, sigma, nu, G, J, d, mu_g, rho_g, K, R0, Gamma, x, St = sp.symbols(
    "rho_s sigma nu G J d mu_g rho_g K R_0 Gamma x St", **pos)  # d = 1 − e_eff
sqrt_pi = sp.sqrt(sp.pi)


def test_7_4_is_the_positive_root_of_the_balance_7_1_with_7_2_and_its_limits_7_5_7_6():
    T_half = x * Gamma * sigma  # x = T^½/(Γσ)
    tau_v = St / Gamma  # St = Γ τ_v, τ_v = ρ_s σ²/(18 µ_g)
    mu = rho_s * sigma**2 / (18 * tau_v)
    Re_T = rho_g * sigma * T_half / mu
    production = 8 / (5 * sqrt_pi) * rho_s * sigma * T_half * nu * G * J * Gamma**2
    viscous = 54 / sigma**2 * mu * T_half**2 * nu * (R0 + K * Re_T)
    inelastic = 24 / (sqrt_pi * sigma) * d * rho_s * nu * G * T_half**3
    balance = sp.expand((production - viscous - inelastic) / (rho_s * nu * sigma**2 * Gamma**3 * x))
    A = 24 / sqrt_pi * d * G + 54 * K * rho_g / rho_s
    printed = (-sp.Rational(3, 2) * R0 / St + sp.sqrt((sp.Rational(3, 2) * R0 / St) ** 2
                                                      + 8 / (5 * sqrt_pi) * G * J * A)) / A
    assert sp.simplify(balance.subs(x, printed)) == 0
    # (7.5): St → ∞, and √(J/(15(1 − e_eff))) when ρ_g/ρ_s → 0
    large = sp.limit(printed, St, sp.oo)
    assert sp.simplify(large**2 - 8 / (5 * sqrt_pi) * G * J / A) == 0  # both positive
    assert sp.simplify(large.subs(rho_g, 0) - sp.sqrt(J / (15 * d))) == 0
    # (7.6): small St, 8 G J St/(15√π R_diss,0)
    small = sp.limit(printed / St, St, 0)
    assert sp.simplify(small - 8 * G * J / (15 * sqrt_pi * R0)) == 0


def test_7_22_7_23_follow_from_7_18_and_the_linear_wall_7_20_7_21():
    T, H, U, b_i, b_o, d_i, d_o, S_N, t = sp.symbols("T H U b_i b_o d_ci d_co S_N t", **pos)
    N = rho_s * nu * (1 + 4 * G) * T  # the normal stress is the pressure of the interior
    q = lambda b, d: N * sp.sqrt(T) * (S_N**2 / b - d)  # (7.21) = (7.19) with v/√T = (S/N)/b (7.20)
    dT_dt = (q(b_i, d_i) + q(b_o, d_o)) / H / (sp.Rational(3, 2) * nu * rho_s)  # (7.18)
    printed_7_22 = sp.Rational(2, 3) * (1 + 4 * G) / H * T**sp.Rational(3, 2) * ((1 / b_i + 1 / b_o) * S_N**2
                                                                                 - d_i - d_o)
    assert sp.simplify(dT_dt - printed_7_22) == 0
    # (7.23): d ln T*/dt* with T* = T/U², t* = tU/H is A_b (1 + 4G) √T*, A_b a constant of the walls
    T_star = T / U**2
    dlnT_dtstar = (H / U) * dT_dt / T
    A_b = sp.simplify(dlnT_dtstar / ((1 + 4 * G) * sp.sqrt(T_star)))
    assert A_b.free_symbols <= {b_i, b_o, d_i, d_o, S_N}


def test_7_29_and_7_30_from_7_26_7_28_with_the_kinetic_theory_stresses():
    # P = 4ρ_s ν F G T (3.6) and η = 8J/(5√π) ρ_s σ ν G T^½ (3.8), J, F, G, ν, T any functions of (y, z)
    y, z, H_, U, g_x, g_y, g_z, g_eff = sp.symbols("y z H U g_x g_y g_z g_eff", positive=True)
    Jf, Ff, Gf, Tf, nuf, us = (sp.Function(n)(y, z) for n in ("J", "F", "G", "T", "nu", "u"))
    P = 4 * rho_s * nuf * Ff * Gf * Tf
    eta = 8 * Jf / (5 * sqrt_pi) * rho_s * sigma * nuf * Gf * sp.sqrt(Tf)
    t_xy, t_xz = eta * sp.diff(us, y), eta * sp.diff(us, z)
    body = nuf * rho_s
    x_momentum = sp.diff(t_xy, y) + sp.diff(t_xz, z) + body * (g_x + g_eff)  # (7.26)
    r_xy, r_xz = t_xy / P, t_xz / P
    # (7.29): (7.26) rewritten with ∂P/∂y = νρ_s g_y (7.27) and ∂P/∂z = νρ_s g_z (7.28)
    printed_7_29 = P * (sp.diff(r_xy, y) + sp.diff(r_xz, z)) + r_xy * body * g_y + r_xz * body * g_z \
        + body * (g_x + g_eff)
    product_rule = P * (sp.diff(r_xy, y) + sp.diff(r_xz, z)) + r_xy * sp.diff(P, y) + r_xz * sp.diff(P, z) \
        + body * (g_x + g_eff)
    assert sp.simplify(x_momentum - product_rule) == 0
    # (7.30): (7.29) divided by P (2σJ/(5√π F √T)) U/H², in y* = y/H, u* = u/U, T* = T/U², Fr = gσ/U²
    scale = P * 2 * sigma * Jf / (5 * sqrt_pi * Ff * sp.sqrt(Tf)) * U / H_**2
    W = Ff * sp.sqrt(Tf) / Jf
    printed_7_30 = (H_**2 / U) * (sp.diff(us, y, 2) + sp.diff(us, z, 2) + W * sp.diff(1 / W, y) * sp.diff(us, y)
                                  + W * sp.diff(1 / W, z) * sp.diff(us, z)) \
        + 5 * sqrt_pi / (8 * Jf * Gf * sp.sqrt(Tf) / U) * (H_ / sigma) ** 2 * (
            (g_x + g_eff + r_xy * g_y + r_xz * g_z) * sigma / U**2)
    assert sp.simplify(sp.expand(printed_7_29 / scale - printed_7_30)) == 0


def test_7_32_and_7_36_centre_line_and_slip_increments():
    ys, kappa, h, Fr, T_s, b1, b0 = sp.symbols("y_s kappa h Fr T_s b_1 b_0", positive=True)
    # (7.31): u*'' = −κ, κ = 5√π/(8JG√T*) (H/σ)² Fr; the extra profile vanishes at both walls
    kappa_731 = 5 * sqrt_pi / (8 * J * G * sp.sqrt(T_s)) * h**2 * Fr
    du = sp.Function("du")
    sol = sp.dsolve(sp.Eq(du(ys).diff(ys, 2), -kappa), du(ys), ics={du(0): 0, du(1): 0}).rhs
    assert sp.simplify(sol.subs(ys, sp.Rational(1, 2)).subs(kappa, kappa_731)
                       - 5 * sqrt_pi / (64 * J * G * sp.sqrt(T_s)) * h**2 * Fr) == 0  # (7.32)
    # (7.35) with S/N = b v/√T at each wall and an equal extra slip Δv* at both: (7.36)
    dv = sp.symbols("dv")
    slip = sp.solve(sp.Eq(b1 * dv / sp.sqrt(T_s) + b0 * dv / sp.sqrt(T_s), h * Fr / ((1 + 4 * G) * T_s)), dv)[0]
    assert sp.simplify(slip - h * Fr / ((b1 + b0) * (1 + 4 * G) * sp.sqrt(T_s))) == 0
    # the design function is the sum of the two, c = Δu* √T*/Fr
    c = C.simple_residual_acceleration_coefficient(0.2, gap_over_diameter=7.0, b_inner=0.3, b_outer=0.2)
    from granulex.closures.radial_distribution import CarnahanStarlingTorquato
    from granulex.closures.transport import J as J_of
    g = float(CarnahanStarlingTorquato().G(0.2))
    total = (5 * sqrt_pi / (64 * J * G) * h**2 + h / ((b1 + b0) * (1 + 4 * G)))
    assert c == pytest.approx(float(total.subs({J: float(J_of(g)), G: g, h: 7, b1: 0.3, b0: 0.2})), rel=1e-12)


def test_7_42_is_the_hertz_impact_velocity_that_reaches_the_yield_pressure():
    E_star, p_y, V, delta = sp.symbols("E_star p_y V delta", positive=True)
    R_star = sigma / 4  # two spheres of radius σ/2
    m_star = rho_s * sp.pi * sigma**3 / 12  # half the mass of one sphere
    energy = sp.integrate(sp.Rational(4, 3) * E_star * sp.sqrt(R_star) * delta ** sp.Rational(3, 2), (delta, 0, delta))
    p0 = 2 * E_star / sp.pi * sp.sqrt(delta / R_star)  # Hertz: the largest contact pressure
    delta_y = sp.solve(sp.Eq(p0, p_y), delta)[0]
    V_y = sp.solve(sp.Eq(m_star * V**2 / 2, energy.subs(delta, delta_y)), V)[0]
    printed = (sp.pi / E_star) ** 2 * sp.sqrt(p_y**5 / (160 * rho_s))
    assert sp.simplify(V_y / printed) == 1
    # and the function, with E* = E/(2(1 − ν_p²)) (4.6)
    u = C.critical_impact_velocity(youngs_modulus=75e9, poisson_ratio=0.33, yield_strength=1.2e9,
                                   particle_density=6710.0).magnitude
    e_star = 75e9 / (2 * (1 - 0.33**2))
    assert u == pytest.approx(float(V_y.subs({E_star: e_star, p_y: 1.2e9, rho_s: 6710.0})), rel=1e-12)


def test_7_47_7_48_are_the_first_order_change_of_7_46_and_7_51_its_inversion():
    u, h, X, R, eps, C_Q, eQ = sp.symbols("u h X R epsilon C_Q epsilon_Q", positive=True)
    nb = sp.symbols("nu_bar", positive=True)
    Q = lambda R_drag: (1 - nb) * u + X / (h * nb * R_drag)  # (7.46)
    dQ = sp.simplify(Q(R * (1 + eps)) - Q(R))
    assert sp.simplify(dQ - X / (h * nb) * (1 / (R * (1 + eps)) - 1 / R)) == 0  # (7.47), ΔR = εR
    # the restored step: R_drag (1/(R_drag + ΔR_drag) − 1/R_drag) = −ε_drag to first order (printed "≈ ε_drag")
    assert sp.series(R * (1 / (R * (1 + eps)) - 1 / R), eps, 0, 2).removeO() == -eps
    first_order = sp.series(-dQ / Q(R), eps, 0, 2).removeO()
    printed_7_48 = eps * X / (u * h * nb * (1 - nb) * R + X)
    assert sp.simplify(first_order - printed_7_48) == 0
    # exactly, the change is the printed one divided by (1 + ε_drag) (the dotted curves of Fig. 7.5)
    assert sp.simplify(-dQ / Q(R) - printed_7_48 / (1 + eps)) == 0
    # (7.51): ΔQ/Q of (7.49) reaches ε_Q at R_τSt = C_Q ν̄(1 − ν̄) R ε_Q/(ε − ε_Q)
    s49 = eps * X / (C_Q * nb * (1 - nb) * R + X)
    X_min = sp.solve(sp.Eq(s49, eQ), X)[0]
    assert sp.simplify(X_min - C_Q * nb * (1 - nb) * R * eQ / (eps - eQ)) == 0


def test_7_16_is_the_student_t_bound_on_the_mean_gas_velocity():
    a_t, T, u_g, N, n = sp.symbols("a_t T u_g N n", positive=True)
    half_width = a_t * sp.sqrt(T / (N * n))  # confidence half-width of the mean of N n samples of variance T
    N_req = sp.solve(sp.Eq(half_width, sp.Rational(1, 20) * u_g), N)[0]
    assert sp.simplify(N_req - (a_t / sp.Rational(5, 100)) ** 2 / n * T / u_g**2) == 0


def test_7_43_7_45_are_the_free_path_and_the_free_time_of_the_kinetic_theory():
    g0, T = sp.symbols("g_0 T", positive=True)
    n = 6 * nu / (sp.pi * sigma**3)
    f_coll = n * g0 * sp.pi * sigma**2 * 4 * sp.sqrt(T / sp.pi)  # collision rate, mean relative speed 4√(T/π)
    assert sp.simplify(f_coll - 24 / sqrt_pi * (nu * g0) * sp.sqrt(T) / sigma) == 0  # (7.9)
    gap = sp.sqrt(T) / f_coll  # the distance between collisions at speed T^½ (7.43)
    assert sp.simplify(gap - sqrt_pi * sigma / (24 * nu * g0)) == 0
    lam_s = 1 / (sp.sqrt(2) * sp.pi * n * sigma**2 * g0)
    assert sp.simplify(lam_s - sigma / (6 * sp.sqrt(2) * nu * g0)) == 0  # (7.45)
    assert math.isclose(C.GAS_KNUDSEN_LIMIT, 0.01) and math.isclose(C.PARTICLE_KNUDSEN_LIMIT, 0.4)

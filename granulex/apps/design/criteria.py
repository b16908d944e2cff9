"""The design criteria of thesis Chapter 7 (§7.1-§7.2) as unit-checked functions.

Each function cites its equation. Inputs are quantities with units — strings such as
"2 mm", pint Quantities — or bare numbers taken as SI (numpy arrays too, so that a
criterion can be evaluated on a profile). Dimensional results are pint Quantities;
dimensionless groups are floats (or arrays). Closures (g₀, the transport coefficients,
R_diss, R_drag) are taken by registry name, the thesis's by default.

:class:`DesignPoint` holds one test of the viscous-dissipation or viscous-drag experiments
(a sphere, a gas, the cell gap, the wall speeds and the flow's ν̄ and T̄^½, plus whatever the
experimenter plans: frame rate, images, microgravity time, …) and
:meth:`DesignPoint.criteria` returns every criterion it has the inputs for as a
:class:`Criterion` (value, limit, relation, margin, passed, equation).

The equations as extracted from the thesis are garbled in places; docs/design.md records
each one restored, and tests/unit/test_design_derivations.py re-derives them with sympy.
Notation: σ sphere diameter, ρ_s its density, ν (ν̄) the (mean) volume fraction,
G = ν g₀(ν), T the granular temperature (T^½ the fluctuation velocity), U = U_i − U_o the
relative speed of the walls, H the distance between the spheres touching the crests of the
inner and outer bumps (Appendix E), µ_g, ρ_g, λ_g the gas viscosity, density and mean free
path, τ_v = ρ_s σ²/(18 µ_g) the viscous relaxation time.
"""

from __future__ import annotations

import math
import numbers
import warnings

import numpy as np
from attrs import define, field

from ...core import units
from ...core.errors import MISSING, ClosureValidityWarning, SceneError
from ...gas.families import reynolds_number
from ...gas.phase import LUBRICATION_CUTOFF_COEFFICIENT, GasPhase
from ...gas.simple_shear import SimpleShear, closure, simple_shear, stokes_number
from ..measure import errors as measurement_errors

SQRT_PI = math.sqrt(math.pi)

#: §7.2.1, after (7.12): the tolerated relative normal-stress difference ε_p of (7.11).
ISOTROPY_TOLERANCE = 0.10
#: (7.10): the isotropic Maxwellian theory holds for St_local > 2 R_diss (Wylie et al.).
MAXWELLIAN_FACTOR = 2.0
#: (7.14): N_min ≈ 700/ν̄ images at 2U/σ for a 2.5% error in T^½ with 20 strips.
MINIMUM_IMAGES_COEFFICIENT = 700.0
#: (7.16): a_t ≈ 2, the 2.5% point of Student's t for large samples, and the 5% accuracy on ū_g.
STUDENT_T = 2.0
GAS_VELOCITY_ACCURACY = 0.05
#: (7.24): t_ss U/H ≈ 42 [(1 + 4G) T̄*_ss^½]⁻¹, the constant fitted to the simulations of Fig. 7.3.
RELAXATION_CONSTANT = 42.0
#: (7.38): c(ν) = 10.69 + 80.39ν − 183.4ν², fitted on 0.05 ≤ ν ≤ 0.4 for the thesis's cell.
RESIDUAL_FIT = (10.69, 80.39, -183.4)
RESIDUAL_FIT_RANGE = (0.05, 0.4)
#: (7.39): the centre-line velocity may change by at most 5% of U.
RESIDUAL_TOLERANCE = 0.05
#: (7.43)-(7.44): Kn_g ≤ 0.01 (continuum gas), Kn_s ≤ 0.4 (continuum solids).
GAS_KNUDSEN_LIMIT = 0.01
PARTICLE_KNUDSEN_LIMIT = 0.4
#: (7.50): C_Q = 2.571 ν̄^−0.2835 for the thesis's cell (H/σ = 7). No range is printed; we
#: warn outside that of the companion fit (7.38) for the same cell (docs/design.md).
FLOW_RATE_FIT = (2.571, -0.2835)
FLOW_RATE_FIT_RANGE = (0.05, 0.4)
#: Fig. 7.5: the change in R_drag the flow-rate measurement must resolve, ε_drag = 20%.
DRAG_CHANGE = 0.2

# ------------------------------------------------------------------ input handling
LENGTH = units.LENGTH
DENSITY = units.DENSITY
PRESSURE = units.PRESSURE
VELOCITY = "[length] / [time]"
ACCELERATION = "[length] / [time] ** 2"
FREQUENCY = "1 / [time]"
TIME = "[time]"
PRESSURE_GRADIENT = "[mass] / [length] ** 2 / [time] ** 2"
_DIMENSIONS = {  # dimension -> (what, SI unit, example)
    LENGTH: ("length", "m", "'2 mm'"),
    DENSITY: ("density", "kg/m^3", "'6.71 g/cm^3'"),
    PRESSURE: ("pressure", "Pa", "'1 GPa'"),
    VELOCITY: ("velocity", "m/s", "'1 cm/s'"),
    ACCELERATION: ("acceleration", "m/s^2", "'1e-5 m/s^2'"),
    FREQUENCY: ("frequency", "1/s", "'100 Hz'"),
    TIME: ("time", "s", "'60 s'"),
    PRESSURE_GRADIENT: ("pressure gradient", "Pa/m", "'20 Pa/m'"),
}


def _si(field_name: str, value, dimension: str, *, sign: str = "positive"):
    """SI magnitude (float or array) of a quantity given with its unit (string or pint Quantity)
    or as SI number(s); ``sign`` is "positive", "nonnegative" or "any". SceneError names the field."""
    what, si, example = _DIMENSIONS[dimension]
    article = {"positive": "a positive ", "nonnegative": "a non-negative ", "any": "a "}[sign]
    expected = f"{article}{what} with its unit (e.g. {example}), or a number in SI units ({si})"
    if value is None or isinstance(value, bool):
        raise SceneError(field_name, MISSING if value is None else value, expected)
    if isinstance(value, (numbers.Real, np.ndarray, list, tuple)):
        try:
            x = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise SceneError(field_name, value, expected) from None
    else:
        try:
            x = np.asarray(units.quantity(field_name, value, dimension).magnitude, dtype=float)
        except SceneError:
            raise SceneError(field_name, value, expected) from None
    ok = np.isfinite(x)
    if sign == "positive":
        ok &= x > 0
    elif sign == "nonnegative":
        ok &= x >= 0
    if x.size == 0 or not np.all(ok):
        raise SceneError(field_name, value, expected)
    return float(x) if x.ndim == 0 else x


def _number(field_name: str, value, *, low=0.0, high=math.inf, low_open=True, high_open=True, what="a number"):
    """A dimensionless number or array within (low, high) (ends closed where asked)."""
    lo, hi = ("(" if low_open else "["), (")" if high_open else "]")
    expected = f"{what} in {lo}{low:g}, {high:g}{hi}"
    if isinstance(value, (numbers.Real, np.ndarray, list, tuple)) and not isinstance(value, bool):
        try:
            x = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise SceneError(field_name, value, expected) from None
    elif isinstance(value, str):
        x = np.asarray(units.number(field_name, value, what=what))
    else:
        raise SceneError(field_name, MISSING if value is None else value, expected)
    ok = np.isfinite(x) & ((x > low) if low_open else (x >= low)) & ((x < high) if high_open else (x <= high))
    if x.size == 0 or not np.all(ok):
        raise SceneError(field_name, value, expected)
    return float(x) if x.ndim == 0 else x


def _volume_fraction(field_name: str, value, rd=None):
    """ν in (0, ν_max) of the radial distribution (0 < ν < 1 without one)."""
    return _number(field_name, value, high=1.0 if rd is None else float(rd.nu_max), what="a volume fraction")


def _gas(value) -> GasPhase:
    if not isinstance(value, GasPhase):
        raise SceneError("gas", value, "a granulex.gas.GasPhase (e.g. GasPhase.air(pressure='0.1 atm'))")
    return value


def _quantity(x, unit: str):
    return units.registry().Quantity(x, unit)


def _G(volume_fraction, radial_distribution):
    """(ν, G = ν g₀(ν)) with ν checked against the closure's ν_max."""
    rd = closure(radial_distribution, "radial_distribution")
    nu = _volume_fraction("volume_fraction", volume_fraction, rd)
    return nu, np.real(rd.G(nu))


def _warn_validity(obj, **values) -> None:
    for message in obj.check_validity(**values):
        warnings.warn(message, ClosureValidityWarning, stacklevel=3)


def _fit_range(name: str, equation: str, x, bounds) -> None:
    lo, hi = bounds
    x = np.asarray(x)
    if x.min() < lo or x.max() > hi:
        warnings.warn(f"{name} spans [{x.min():.4g}, {x.max():.4g}], outside the range [{lo}, {hi}] of the fit "
                      f"{equation}", ClosureValidityWarning, stacklevel=3)


def _scalar(x):
    return float(x) if np.ndim(x) == 0 else x


# ================================================================== §7.1: the two experiments
def design_stokes_number(wall_speed_difference, *, gap, diameter, particle_density, gas) -> float:
    """St ≡ (ρ_s σ²/(18 µ_g)) U/H (Appendix E; §7.1.1 with the nominal shear rate Γ = U/H)."""
    U = _si("wall_speed_difference", wall_speed_difference, VELOCITY)
    H = _si("gap", gap, LENGTH)
    return stokes_number(U / H, diameter, particle_density, _gas(gas).viscosity)


def wall_speed_for_stokes_number(St, *, gap, diameter, particle_density, gas):
    """U = 18 µ_g H St/(ρ_s σ²): the relative wall speed of a test at Stokes number St (Appendix E)
    [m/s]; in the viscous-dissipation tests U_i = −U_o = U/2."""
    St = _number("St", St, what="a Stokes number")
    H = _si("gap", gap, LENGTH)
    s = _si("diameter", diameter, LENGTH)
    rho_s = _si("particle_density", particle_density, DENSITY)
    return _quantity(18.0 * _gas(gas).viscosity * H * St / (rho_s * s**2), "m/s")


def drag_pressure_gradient(volume_fraction, solid_velocity, gas_velocity, *, diameter, gas, drag=None):
    """dP_g/dx = 18 (µ_g/σ²) ν(1 − ν) R_drag(ν) (u_s − u_g), Eq. (7.7) [Pa/m].

    The gas-phase momentum balance (4.13) in a uniform flow, (1 − ν) dP_g/dx = β (u_s − u_g)
    with β = 18 µ_g ν(1 − ν)² R_drag/σ²: the gas carries its share (1 − ν) of the gradient.
    ``drag`` names the drag closure (default: the thesis's, Eqs. 4.10-4.11).
    """
    nu = _volume_fraction("volume_fraction", volume_fraction)
    u_s = _si("solid_velocity", solid_velocity, VELOCITY, sign="any")
    u_g = _si("gas_velocity", gas_velocity, VELOCITY, sign="any")
    s = _si("diameter", diameter, LENGTH)
    dr = closure(drag, "drag")
    _warn_validity(dr, nu=nu)
    R_drag = np.real(dr.R_drag(nu))
    return _quantity(18.0 * _gas(gas).viscosity / s**2 * nu * (1.0 - nu) * R_drag * (u_s - u_g), "Pa/m")


def inferred_drag_coefficient(pressure_gradient, volume_fraction, solid_velocity, gas_velocity, *, diameter, gas):
    """R_drag = (dP_g/dx) σ²/[18 µ_g ν(1 − ν)(u_s − u_g)]: Eq. (7.7) solved for the drag
    coefficient the viscous-drag experiments measure (§7.1.2)."""
    dPdx = _si("pressure_gradient", pressure_gradient, PRESSURE_GRADIENT, sign="any")
    nu = _volume_fraction("volume_fraction", volume_fraction)
    u_s = _si("solid_velocity", solid_velocity, VELOCITY, sign="any")
    u_g = _si("gas_velocity", gas_velocity, VELOCITY, sign="any")
    s = _si("diameter", diameter, LENGTH)
    slip = np.asarray(u_s - u_g)
    if np.any(slip == 0):
        raise SceneError("gas_velocity", gas_velocity, "a gas velocity that differs from the solid velocity "
                                                       "(without slip (7.7) does not determine R_drag)")
    return _scalar(dPdx * s**2 / (18.0 * _gas(gas).viscosity * nu * (1.0 - nu) * slip))


# ================================================================== §7.2.1-§7.2.2: particle and gas inertia
def viscous_relaxation_time(*, diameter, particle_density, gas):
    """τ_v = ρ_s σ²/(18 µ_g), the viscous relaxation time of a sphere (§7.1.1) [s]."""
    s = _si("diameter", diameter, LENGTH)
    rho_s = _si("particle_density", particle_density, DENSITY)
    return _quantity(rho_s * s**2 / (18.0 * _gas(gas).viscosity), "s")


def collision_frequency(volume_fraction, fluctuation_velocity, diameter, *, radial_distribution=None):
    """f_coll = (24/√π) G(ν) T^½/σ, Eq. (7.9) (= Eq. 6.24) [1/s]: the collision frequency of a
    sphere in the kinetic theory, 4 n σ² g₀ (πT)^½ with n = 6ν/(πσ³).

    Shared by the design criteria (7.8), (7.41) and the measurement errors of Chapter 6
    (granulex.apps.measure). ``volume_fraction``, ``fluctuation_velocity`` (T^½) and
    ``diameter`` may be arrays (profiles); bare numbers are SI.
    """
    nu, G = _G(volume_fraction, radial_distribution)
    w = _si("fluctuation_velocity", fluctuation_velocity, VELOCITY, sign="nonnegative")
    s = _si("diameter", diameter, LENGTH)
    return _quantity(measurement_errors.collision_frequency(nu, w**2, s, G=G), "1/s")


def local_stokes_number(volume_fraction, fluctuation_velocity, *, diameter, particle_density, gas,
                        radial_distribution=None):
    """St_local = f_coll τ_v, Eq. (7.8), with f_coll of (7.9): particle inertia on the time
    between collisions, from the local T (arrays: a profile)."""
    f = collision_frequency(volume_fraction, fluctuation_velocity, diameter,
                            radial_distribution=radial_distribution).magnitude
    tau = viscous_relaxation_time(diameter=diameter, particle_density=particle_density, gas=gas).magnitude
    return _scalar(f * tau)


def fluctuation_reynolds_number(fluctuation_velocity, *, diameter, gas):
    """Re_T ≡ ρ_g σ T^½/µ_g, Eq. (7.3): gas inertia on the fluctuation velocity."""
    w = _si("fluctuation_velocity", fluctuation_velocity, VELOCITY, sign="nonnegative")
    g = _gas(gas)
    return _scalar(reynolds_number(g.density, _si("diameter", diameter, LENGTH), w**2, g.viscosity))


def relative_reynolds_number(gas_velocity, solid_velocity, *, diameter, gas):
    """Re_rel ≡ ρ_g (u_g − u_s) σ/µ_g, Eq. (7.13): gas inertia on the mean slip (signed as printed)."""
    u_g = _si("gas_velocity", gas_velocity, VELOCITY, sign="any")
    u_s = _si("solid_velocity", solid_velocity, VELOCITY, sign="any")
    g = _gas(gas)
    return _scalar(g.density * (u_g - u_s) * _si("diameter", diameter, LENGTH) / g.viscosity)


def lubrication_cutoff(*, diameter, gas, eps_m=None) -> float:
    """ε_m: the given override, or 9.76 λ_g/σ from the gas's mean free path, Eq. (4.4)."""
    if eps_m is not None:
        return _number("eps_m", eps_m, high=1.0, what="a lubrication cut-off ε_m")
    return float(_gas(gas).lubrication_cutoff(_si("diameter", diameter, LENGTH)))


def viscous_dissipation_coefficient(volume_fraction, *, eps_m, Re_T=0.0, radial_distribution=None,
                                    viscous_dissipation=None):
    """R_diss = R_diss,0(ν, ε_m) + K(ν) Re_T, Eq. (7.2), from the ``viscous_dissipation`` closure
    (default: Verberg & Koch's fit, Eq. 4.7); a ClosureValidityWarning outside its range."""
    nu, G = _G(volume_fraction, radial_distribution)
    eps = _number("eps_m", eps_m, high=1.0, what="a lubrication cut-off ε_m")
    Re = _number("Re_T", Re_T, low_open=False, what="a Reynolds number Re_T")
    vd = closure(viscous_dissipation, "viscous_dissipation")
    _warn_validity(vd, nu=nu, eps_m=eps, Re_T=Re)
    return _scalar(np.real(vd.R_diss(nu, G, eps, Re)))


def critical_stokes_number(volume_fraction, R_diss, *, eps_p=ISOTROPY_TOLERANCE, radial_distribution=None):
    """St_cr = (5/2) [(3/ε_p)(1 + 8G/5)/(1 + 4G) − 1] R_diss, Eq. (7.11) (Sangani et al.): the
    local Stokes number above which the normal stresses differ by less than ε_p (7.12).

    For every ν it exceeds the Maxwellian bound 2R_diss of (7.10) when ε_p ≤ 20%, as §7.2.1
    says; ε_p → 0 demands St_cr → ∞.
    """
    nu, G = _G(volume_fraction, radial_distribution)
    eps = _number("eps_p", eps_p, high=1.0, what="a relative normal-stress difference ε_p")
    R = _number("R_diss", R_diss, what="a viscous dissipation coefficient R_diss")
    return _scalar(2.5 * (3.0 / eps * (1.0 + 1.6 * G) / (1.0 + 4.0 * G) - 1.0) * R)


# ================================================================== §7.2.3: duration of microgravity
def tracking_frame_rate(*, wall_speed_difference, diameter):
    """2U/σ [1/s]: the image frequency of the simulations behind (7.14), and the camera
    frequency F ≥ 2U/σ the tracking usually requires (§7.2.3, before Eq. 7.15)."""
    U = _si("wall_speed_difference", wall_speed_difference, VELOCITY)
    return _quantity(2.0 * U / _si("diameter", diameter, LENGTH), "1/s")


def minimum_images(mean_volume_fraction):
    """N_min ≈ 700/ν̄, Eq. (7.14): images taken at 2U/σ for an error below 2.5% in the
    measured fluctuation velocity with 20 strips across the cell (the thesis's simulations)."""
    return _scalar(MINIMUM_IMAGES_COEFFICIENT / _volume_fraction("mean_volume_fraction", mean_volume_fraction))


def images_required(mean_volume_fraction, frame_rate, *, wall_speed_difference, diameter):
    """N_images ≥ N_min F σ/(2U), Eq. (7.15): the images at frame rate F that cover the
    duration N_min σ/(2U) of the N_min images of (7.14). This is the N_min column of
    Appendix E (evaluated at F = F_min); it equals (7.14) at F = 2U/σ."""
    F = _si("frame_rate", frame_rate, FREQUENCY)
    F0 = tracking_frame_rate(wall_speed_difference=wall_speed_difference, diameter=diameter).magnitude
    return _scalar(minimum_images(mean_volume_fraction) * F / F0)


def tracer_images_required(fluctuation_velocity, gas_velocity, tracers, *, a_t=STUDENT_T,
                           accuracy=GAS_VELOCITY_ACCURACY):
    """N_images ≥ (a_t/0.05)² T/(n_tracer u_g²), Eq. (7.16): N_images n_tracer samples of the
    tracer velocity, Gaussian with variance ~T, put ū_g within ``accuracy`` (5%) at the
    confidence of a_t (≈ 2: 95%, Student's t for large samples)."""
    w = _si("fluctuation_velocity", fluctuation_velocity, VELOCITY, sign="nonnegative")
    u_g = _si("gas_velocity", gas_velocity, VELOCITY, sign="any")
    if np.any(np.asarray(u_g) == 0):
        raise SceneError("gas_velocity", gas_velocity, "a non-zero mean gas velocity (7.16 bounds its relative error)")
    n = _number("tracers", tracers, what="a number of tracers in the measurement volume")
    a = _number("a_t", a_t, what="a percentage point of Student's t")
    eps = _number("accuracy", accuracy, high=1.0, what="a relative accuracy")
    return _scalar((a / eps) ** 2 / n * w**2 / u_g**2)


def relaxation_time(mean_volume_fraction, fluctuation_velocity, *, wall_speed_difference, gap,
                    radial_distribution=None):
    """t_ss ≈ 42 (H/U) [(1 + 4G) T̄*_ss^½]⁻¹, Eq. (7.24), T̄* = T̄_ss/U² [s]: the time for the
    granular temperature to relax to its steady cell average T̄_ss from a start at rest, the
    scale of (7.23) with the constant fitted to the simulations of Fig. 7.3. Also the wait
    after a thruster firing (§7.2.4)."""
    nu, G = _G(mean_volume_fraction, radial_distribution)
    w = _si("fluctuation_velocity", fluctuation_velocity, VELOCITY)
    U = _si("wall_speed_difference", wall_speed_difference, VELOCITY)
    H = _si("gap", gap, LENGTH)
    return _quantity(RELAXATION_CONSTANT * H / U / ((1.0 + 4.0 * G) * (w / U)), "s")


def microgravity_time(mean_volume_fraction, fluctuation_velocity, *, wall_speed_difference, gap, diameter,
                      radial_distribution=None):
    """t_µg > t_ss + N_min σ/(2U), Eq. (7.25) [s]: the flow settles (7.24), then the N_min images
    of (7.14) are taken (a duration independent of the frame rate, by 7.15)."""
    t_ss = relaxation_time(mean_volume_fraction, fluctuation_velocity, wall_speed_difference=wall_speed_difference,
                           gap=gap, radial_distribution=radial_distribution).magnitude
    F0 = tracking_frame_rate(wall_speed_difference=wall_speed_difference, diameter=diameter).magnitude
    return _quantity(t_ss + minimum_images(mean_volume_fraction) / F0, "s")


# ================================================================== §7.2.4: quality of microgravity
def residual_acceleration_coefficient(volume_fraction):
    """c(ν) = 10.69 + 80.39ν − 183.4ν², Eq. (7.38), fitted for 0.05 ≤ ν ≤ 0.4 to numerical
    integrations of (7.26)-(7.28) in the thesis's cell (H/σ = 7): Δu*_s ≈ c Fr_x/T*^½ (7.37).
    A ClosureValidityWarning outside the fitted range."""
    nu = _volume_fraction("volume_fraction", volume_fraction)
    _fit_range("ν", "(7.38)", nu, RESIDUAL_FIT_RANGE)
    a, b, c = RESIDUAL_FIT
    return _scalar(a + b * nu + c * nu**2)


def linear_wall_coefficient(wall) -> float:
    """b of Richman's linear boundary condition S/N = b v/T^½, Eq. (7.20), for a granulex
    ``Wall``: the slope of its stress ratio at vanishing slip (by complex step)."""
    if not hasattr(wall, "stress_ratio"):
        raise SceneError("wall", wall, "a granulex Wall (with a stress_ratio)")
    h = 1e-20
    return float(np.imag(wall.stress_ratio(1j * h, 1.0)) / h)


def simple_residual_acceleration_coefficient(volume_fraction, *, gap_over_diameter, b_inner, b_outer,
                                             radial_distribution=None, transport=None):
    """c of the simple analysis (7.31)-(7.37) at constant ν and T: the extra curvature of the
    velocity profile, Δu*_c = 5√π (H/σ)² Fr_x/(64 J G T*^½) (7.32), plus the extra slip at the
    walls, Δu*_b = (H/σ) Fr_x/[(b_i + b_o)(1 + 4G) T*^½] (7.36).

    J G and 1 + 4G are read from the transport closure (η = 8JG ν ρ_s σ T^½/(5√π), P = (1 + 4G)
    ν ρ_s T for Jenkins–Richman), b_i, b_o from :func:`linear_wall_coefficient`.
    """
    rd = closure(radial_distribution, "radial_distribution")
    tr = closure(transport, "transport")
    nu = _volume_fraction("volume_fraction", volume_fraction, rd)
    G = np.real(rd.G(nu))
    h = _number("gap_over_diameter", gap_over_diameter, what="H/σ")
    b = _number("b_inner", b_inner, what="a wall coefficient b") + _number("b_outer", b_outer,
                                                                          what="a wall coefficient b")
    JG = 5.0 * SQRT_PI / (8.0 * nu) * np.real(tr.viscosity(nu, G))
    pressure_factor = np.real(tr.pressure(nu, G)) / nu  # 1 + 4G
    return _scalar(5.0 * SQRT_PI * h**2 / (64.0 * JG) + h / (b * pressure_factor))


def residual_acceleration_limit(volume_fraction, fluctuation_velocity, *, wall_speed_difference, diameter,
                                tolerance=RESIDUAL_TOLERANCE, coefficient=None):
    """The largest quasi-steady residual acceleration, from Fr ≡ g_r σ/U² < 0.05 T*^½/c(ν),
    Eq. (7.39): g_r < 0.05 T^½ U/(c σ) [m/s²], so that the centre-line velocity changes by
    less than 5% of U (7.37). ``coefficient`` replaces the fit (7.38) of c."""
    w = _si("fluctuation_velocity", fluctuation_velocity, VELOCITY)
    U = _si("wall_speed_difference", wall_speed_difference, VELOCITY)
    s = _si("diameter", diameter, LENGTH)
    tol = _number("tolerance", tolerance, high=1.0, what="a relative velocity change")
    c = (residual_acceleration_coefficient(volume_fraction) if coefficient is None
         else _number("coefficient", coefficient, what="a coefficient c"))
    return _quantity(tol * w * U / (c * s), "m/s^2")


def vibration_limit(fluctuation_velocity, frequency):
    """g_rms ≤ 2πf T^½ [m/s²]: the rms acceleration at frequency f whose velocity amplitude
    g_rms/(2πf) stays below the fluctuation velocity, Eq. (7.40); at f = f_coll it is (7.41),
    the thesis's criterion (docs/design.md: (7.40) is read over f ≥ f_coll)."""
    w = _si("fluctuation_velocity", fluctuation_velocity, VELOCITY)
    f = _si("frequency", frequency, FREQUENCY)
    return _quantity(2.0 * math.pi * f * w, "m/s^2")


# ================================================================== §7.2.5: sphere properties
def critical_impact_velocity(*, youngs_modulus, poisson_ratio, yield_strength, particle_density):
    """u_s,cr = (π/E*)² (σ_c⁵/(160 ρ_s))^½, Eq. (7.42), E* = E/[2(1 − ν_p²)] (4.6) [m/s]: the
    relative impact velocity of two identical spheres at which the Hertzian contact pressure
    reaches the yield strength σ_c (Thornton & Ning); below it e does not depend on the
    impact velocity."""
    E = _si("youngs_modulus", youngs_modulus, PRESSURE)
    nu_p = _number("poisson_ratio", poisson_ratio, low=-1.0, high=0.5, high_open=False, what="a Poisson's ratio")
    sigma_c = _si("yield_strength", yield_strength, PRESSURE)
    rho_s = _si("particle_density", particle_density, DENSITY)
    e_star = E / (2.0 * (1.0 - nu_p**2))
    return _quantity((math.pi / e_star) ** 2 * math.sqrt(sigma_c**5 / (160.0 * rho_s)), "m/s")


# ================================================================== §7.2.6: continuum flow
def gas_knudsen_number(volume_fraction, *, diameter, gas, radial_distribution=None):
    """Kn_g ≡ λ_g/min(σ, √π σ/(24G)), Eq. (7.43): the mean free path of the gas on the smaller of
    the sphere size and the gap between spheres, T^½/f_coll (7.9)."""
    nu, G = _G(volume_fraction, radial_distribution)
    s = _si("diameter", diameter, LENGTH)
    gap = np.minimum(s, SQRT_PI * s / (24.0 * G))
    return _scalar(_gas(gas).mean_free_path / gap)


def particle_mean_free_path(volume_fraction, *, diameter, radial_distribution=None):
    """λ_s = σ/(6√2 G), Eq. (7.45) [m]: 1/(√2 π n σ² g₀) with n = 6ν/(πσ³)."""
    nu, G = _G(volume_fraction, radial_distribution)
    return _quantity(_si("diameter", diameter, LENGTH) / (6.0 * math.sqrt(2.0) * G), "m")


def particle_knudsen_number(volume_fraction, *, diameter, gap, radial_distribution=None):
    """Kn_s ≡ λ_s/H, Eq. (7.44), λ_s of (7.45)."""
    lam = particle_mean_free_path(volume_fraction, diameter=diameter, radial_distribution=radial_distribution)
    return _scalar(lam.magnitude / _si("gap", gap, LENGTH))


# ================================================================== §7.2.7: accuracy of the gas flow rate
def pressure_gradient(R_tau, *, particle_density, diameter, wall_speed, gap):
    """ΔP_g/(πR) = R_τ ρ_s σ (U_i/H)² [Pa/m]: the pressure gradient of a viscous-drag test from
    its dimensionless R_τ (Appendix E.2; R = (R_i + R_o)/2, U_i the inner wall speed)."""
    R = _number("R_tau", R_tau, low_open=False, what="a dimensionless pressure gradient R_τ")
    rho_s = _si("particle_density", particle_density, DENSITY)
    s = _si("diameter", diameter, LENGTH)
    U = _si("wall_speed", wall_speed, VELOCITY)
    return _quantity(R * rho_s * s * (U / _si("gap", gap, LENGTH)) ** 2, "Pa/m")


def flow_rate_coefficient(mean_volume_fraction):
    """C_Q = 2.571 ν̄^−0.2835, Eq. (7.50), fitted to the thesis's numerical solutions for its cell:
    C_Q = ū*_s H/σ of (7.48) (so C_Q/(H/σ) is the mean solid velocity in U, between 0 and 1)."""
    nu = _volume_fraction("mean_volume_fraction", mean_volume_fraction)
    _fit_range("ν̄", "(7.50)", nu, FLOW_RATE_FIT_RANGE)
    a, p = FLOW_RATE_FIT
    return _scalar(a * nu**p)


def _R_drag(nu, R_drag, drag):
    if R_drag is not None:
        return _number("R_drag", R_drag, what="a drag coefficient R_drag")
    dr = closure(drag, "drag")
    _warn_validity(dr, nu=nu)
    return np.real(dr.R_drag(nu))


def gas_flow_rate(mean_volume_fraction, mean_solid_velocity, R_tau_St, *, gap_over_diameter, R_drag=None, drag=None):
    """Q*_g ≈ (1 − ν̄) ū*_s + (σ/H) R_τ St/(ν̄ R_drag), Eq. (7.46): the gas volume flow rate per
    cross-sectional area in U, entrained by the solids plus driven through them by the pressure
    gradient (7.7), boundaries ignored. R_drag from the ``drag`` closure at ν̄ unless given."""
    nu = _volume_fraction("mean_volume_fraction", mean_volume_fraction)
    u = _number("mean_solid_velocity", mean_solid_velocity, low=-math.inf, what="ū_s/U")
    X = _number("R_tau_St", R_tau_St, low=-math.inf, what="R_τ St")
    h = _number("gap_over_diameter", gap_over_diameter, what="H/σ")
    return _scalar((1.0 - nu) * u + X / (h * nu * _R_drag(nu, R_drag, drag)))


def flow_rate_sensitivity(mean_volume_fraction, R_tau_St, *, eps_drag=DRAG_CHANGE, C_Q=None, R_drag=None, drag=None):
    """The size of ΔQ*_g/Q*_g ≈ ε_drag R_τSt/[C_Q ν̄(1 − ν̄) R_drag + R_τSt], Eq. (7.49): the relative change
    of the gas flow rate that a relative change ε_drag of R_drag causes, to first order in
    ε_drag. C_Q defaults to the fit (7.50); C_Q = ū*_s H/σ gives (7.48)."""
    nu = _volume_fraction("mean_volume_fraction", mean_volume_fraction)
    X = _number("R_tau_St", R_tau_St, low_open=False, what="R_τ St")
    eps = _number("eps_drag", eps_drag, what="a relative change of R_drag")
    C = flow_rate_coefficient(nu) if C_Q is None else _number("C_Q", C_Q, what="a coefficient C_Q")
    return _scalar(eps * X / (C * nu * (1.0 - nu) * _R_drag(nu, R_drag, drag) + X))


def minimum_pressure_gradient_group(mean_volume_fraction, *, eps_Q, eps_drag=DRAG_CHANGE, C_Q=None, R_drag=None,
                                    drag=None):
    """R_τ St ≥ C_Q ν̄(1 − ν̄) R_drag ε_Q/(ε_drag − ε_Q), Eq. (7.51): the smallest pressure-gradient
    group at which a change ε_drag of R_drag moves Q*_g by more than the accuracy ε_Q of its
    measurement (7.49); ε_Q must be below ε_drag."""
    nu = _volume_fraction("mean_volume_fraction", mean_volume_fraction)
    eps = _number("eps_drag", eps_drag, what="a relative change of R_drag")
    eQ = _number("eps_Q", eps_Q, high=eps, what=f"a flow-rate accuracy below ε_drag = {eps:g}")
    C = flow_rate_coefficient(nu) if C_Q is None else _number("C_Q", C_Q, what="a coefficient C_Q")
    return _scalar(C * nu * (1.0 - nu) * _R_drag(nu, R_drag, drag) * eQ / (eps - eQ))


# ================================================================== pass or fail at a design point
_RELATIONS = ("<", "<=", ">", ">=")


@define(frozen=True)
class Criterion:
    """One criterion of Chapter 7 evaluated at a design point: it passes when
    ``value relation limit`` holds. ``unit`` is the SI unit of both ("" for a group)."""

    name: str
    equation: str
    statement: str
    value: float
    limit: float
    relation: str = field()
    unit: str = ""

    @relation.validator
    def _check(self, attribute, value):
        if value not in _RELATIONS:
            raise SceneError("relation", value, f"one of {', '.join(_RELATIONS)}")

    @property
    def margin(self) -> float:
        """How far the value lies inside its limit, relative to the limit: > 0 passes, < 0 fails
        (e.g. 0.25: the value could grow by 25% of the limit, or shrink, before failing)."""
        distance = self.limit - self.value if self.relation.startswith("<") else self.value - self.limit
        if self.limit == 0:
            return math.copysign(math.inf, distance) if distance else 0.0
        return distance / abs(self.limit)

    @property
    def passed(self) -> bool:
        m = self.margin
        return m > 0 or (m == 0 and self.relation.endswith("="))

    def quantities(self):
        """(value, limit) as pint Quantities."""
        return _quantity(self.value, self.unit or "dimensionless"), _quantity(self.limit, self.unit or "dimensionless")

    def row(self) -> dict:
        return {"criterion": self.name, "equation": self.equation, "statement": self.statement, "value": self.value,
                "relation": self.relation, "limit": self.limit, "unit": self.unit, "margin": self.margin,
                "passed": self.passed}

    def __str__(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        verdict = "passes" if self.passed else "FAILS"
        return (f"{self.name} {self.equation} {self.statement}: {self.value:.4g} {self.relation} {self.limit:.4g}{unit}"
                f" {verdict} (margin {self.margin:+.1%})")


@define(frozen=True)
class DesignEvaluation:
    """The criteria a :class:`DesignPoint` has the inputs for, those it has not (name → the
    inputs missing), and the validity warnings of the closures and fits it used."""

    criteria: tuple
    skipped: dict
    warnings: tuple = ()

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.criteria)

    @property
    def failed(self) -> tuple:
        return tuple(c.name for c in self.criteria if not c.passed)

    def __getitem__(self, name: str) -> Criterion:
        for c in self.criteria:
            if c.name == name:
                return c
        known = [c.name for c in self.criteria]
        raise KeyError(f"no criterion {name!r} evaluated here (evaluated: {', '.join(known)};"
                       f" skipped: {', '.join(self.skipped) or 'none'})")

    def __iter__(self):
        return iter(self.criteria)

    def rows(self) -> list[dict]:
        return [c.row() for c in self.criteria]

    def verdicts(self) -> dict:
        """{"pass_<name>": bool} per evaluated criterion: the pass/fail columns of a test matrix."""
        return {f"pass_{c.name}": c.passed for c in self.criteria}


def _converter(field_name: str, dimension=None, *, sign="positive", optional=True, **number):
    """attrs converter: a scalar quantity (dimension given) or number, parsed and checked."""
    def convert(value):
        if value is None and optional:
            return None
        x = (_si(field_name, value, dimension, sign=sign) if dimension is not None
             else _number(field_name, value, **number))
        if np.ndim(x) != 0:
            raise SceneError(field_name, value, "a single value (one design point)")
        return x
    return convert


def _name_or_none(value):
    if value is not None and not isinstance(value, str):
        raise SceneError("closure", value, "a registered closure name (granulex show lists them) or None")
    return value


@define(frozen=True, kw_only=True)
class DesignPoint:
    """One test of the viscous-dissipation or viscous-drag experiments (§7.1, Appendix E).

    Every dimensional field takes a quantity with its unit or an SI number. Required: the
    sphere (``diameter`` σ, ``particle_density`` ρ_s), the ``gas`` (a GasPhase with its
    pressure, e.g. ``GasPhase.air(pressure="0.5 atm")``), the ``gap`` H between the spheres
    touching the crests of the two bump rows, the relative wall speed
    ``wall_speed_difference`` U = U_i − U_o (U_i in the drag tests, where U_o = 0) and the
    ``mean_volume_fraction`` ν̄. ``fluctuation_velocity`` is the cell-average T̄^½ (from a
    solve of the cell); without it the simple-shear estimate (7.4) with Γ = U/H is used,
    which needs ``effective_restitution``.

    What the experimenter plans makes more criteria evaluable (:meth:`criteria`):
    ``frame_rate`` and ``images`` (7.15); ``tracers`` per measurement volume with
    ``gas_velocity`` (7.16); the available ``microgravity_time`` (7.25); the quasi-steady
    ``residual_acceleration`` (7.39) and the rms ``vibration_acceleration`` at the collision
    frequency (7.41); ``youngs_modulus``, ``poisson_ratio``, ``yield_strength`` (7.42), (4.6);
    ``asperity_height`` (§7.2.5); ``R_tau`` and the flow-rate accuracy ``eps_Q`` (7.51).
    ``eps_m`` overrides the lubrication cut-off (4.4); ``eps_p`` (7.11) defaults to 10%,
    ``eps_drag`` (7.49) to 20%. Closures by registry name (the thesis's by default).
    """

    diameter: float = field(converter=_converter("diameter", LENGTH, optional=False))
    particle_density: float = field(converter=_converter("particle_density", DENSITY, optional=False))
    gas: GasPhase = field(converter=_gas)
    gap: float = field(converter=_converter("gap", LENGTH, optional=False))
    wall_speed_difference: float = field(converter=_converter("wall_speed_difference", VELOCITY, optional=False))
    mean_volume_fraction: float = field(converter=_converter("mean_volume_fraction", optional=False, high=1.0,
                                                             what="a volume fraction"))
    fluctuation_velocity: float | None = field(default=None, converter=_converter("fluctuation_velocity", VELOCITY))
    effective_restitution: float | None = field(default=None, converter=_converter(
        "effective_restitution", high=1.0, high_open=False, what="an effective restitution"))
    eps_m: float | None = field(default=None, converter=_converter("eps_m", high=1.0, what="a lubrication cut-off"))
    eps_p: float = field(default=ISOTROPY_TOLERANCE, converter=_converter(
        "eps_p", optional=False, high=1.0, what="a relative normal-stress difference ε_p"))
    frame_rate: float | None = field(default=None, converter=_converter("frame_rate", FREQUENCY))
    images: float | None = field(default=None, converter=_converter("images", what="a number of images"))
    microgravity_time: float | None = field(default=None, converter=_converter("microgravity_time", TIME))
    residual_acceleration: float | None = field(default=None, converter=_converter(
        "residual_acceleration", ACCELERATION, sign="nonnegative"))
    vibration_acceleration: float | None = field(default=None, converter=_converter(
        "vibration_acceleration", ACCELERATION, sign="nonnegative"))
    youngs_modulus: float | None = field(default=None, converter=_converter("youngs_modulus", PRESSURE))
    poisson_ratio: float | None = field(default=None, converter=_converter(
        "poisson_ratio", low=-1.0, high=0.5, high_open=False, what="a Poisson's ratio"))
    yield_strength: float | None = field(default=None, converter=_converter("yield_strength", PRESSURE))
    asperity_height: float | None = field(default=None, converter=_converter("asperity_height", LENGTH,
                                                                             sign="nonnegative"))
    gas_velocity: float | None = field(default=None, converter=_converter("gas_velocity", VELOCITY, sign="any"))
    solid_velocity: float | None = field(default=None, converter=_converter("solid_velocity", VELOCITY, sign="any"))
    tracers: float | None = field(default=None, converter=_converter("tracers", what="a number of tracers"))
    R_tau: float | None = field(default=None, converter=_converter(
        "R_tau", low_open=False, what="a dimensionless pressure gradient R_τ"))
    eps_Q: float | None = field(default=None, converter=_converter("eps_Q", high=1.0, what="a flow-rate accuracy"))
    eps_drag: float = field(default=DRAG_CHANGE, converter=_converter(
        "eps_drag", optional=False, what="a relative change of R_drag"))
    radial_distribution: str | None = field(default=None, converter=_name_or_none)
    transport: str | None = field(default=None, converter=_name_or_none)
    viscous_dissipation: str | None = field(default=None, converter=_name_or_none)
    drag: str | None = field(default=None, converter=_name_or_none)

    # ------------------------------------------------------------------ derived quantities
    @property
    def St(self) -> float:
        """St = τ_v U/H (Appendix E)."""
        return design_stokes_number(self.wall_speed_difference, gap=self.gap, diameter=self.diameter,
                                    particle_density=self.particle_density, gas=self.gas)

    @property
    def lubrication_cutoff(self) -> float:
        return lubrication_cutoff(diameter=self.diameter, gas=self.gas, eps_m=self.eps_m)

    def simple_shear(self) -> SimpleShear:
        """The steady simple shear (7.1)-(7.6) at Γ = U/H, ν = ν̄ (granulex.gas.simple_shear)."""
        if self.effective_restitution is None:
            raise SceneError("effective_restitution", MISSING,
                             "a value: the simple-shear estimate (7.4) of T^½ needs the effective restitution")
        return simple_shear(self.wall_speed_difference / self.gap, diameter=self.diameter,
                            particle_density=self.particle_density, gas=self.gas,
                            volume_fraction=self.mean_volume_fraction, effective_restitution=self.effective_restitution,
                            eps_m=self.eps_m, radial_distribution=self.radial_distribution, transport=self.transport,
                            viscous_dissipation=self.viscous_dissipation)

    @property
    def sqrtT(self) -> float:
        """T̄^½ [m/s]: the given fluctuation velocity, else the simple-shear estimate (7.4)."""
        if self.fluctuation_velocity is not None:
            return self.fluctuation_velocity
        return float(self.simple_shear().fluctuation_velocity.to("m/s").magnitude)

    def groups(self) -> dict:
        """The groups and scales of the criteria at this point (floats, pint Quantities)."""
        w, nu, kw = self.sqrtT, self.mean_volume_fraction, dict(radial_distribution=self.radial_distribution)
        sphere = dict(diameter=self.diameter, particle_density=self.particle_density, gas=self.gas)
        Re_T = fluctuation_reynolds_number(w, diameter=self.diameter, gas=self.gas)
        R = viscous_dissipation_coefficient(nu, eps_m=self.lubrication_cutoff, Re_T=Re_T,
                                            viscous_dissipation=self.viscous_dissipation, **kw)
        out = {"St": self.St, "sqrtT": _quantity(w, "m/s"), "Re_T": Re_T, "eps_m": self.lubrication_cutoff,
               "R_diss": R, "tau_v": viscous_relaxation_time(**sphere),
               "f_coll": collision_frequency(nu, w, self.diameter, **kw),
               "St_local": local_stokes_number(nu, w, **sphere, **kw),
               "St_cr": critical_stokes_number(nu, R, eps_p=self.eps_p, **kw),
               "N_min": minimum_images(nu),
               "t_ss": relaxation_time(nu, w, wall_speed_difference=self.wall_speed_difference, gap=self.gap, **kw),
               "t_microgravity_min": microgravity_time(nu, w, wall_speed_difference=self.wall_speed_difference,
                                                       gap=self.gap, diameter=self.diameter, **kw),
               "Kn_g": gas_knudsen_number(nu, diameter=self.diameter, gas=self.gas, **kw),
               "Kn_s": particle_knudsen_number(nu, diameter=self.diameter, gap=self.gap, **kw)}
        out["g_r_max"] = residual_acceleration_limit(nu, w, wall_speed_difference=self.wall_speed_difference,
                                                     diameter=self.diameter)
        if self.frame_rate is not None:
            out["N_images"] = images_required(nu, self.frame_rate, wall_speed_difference=self.wall_speed_difference,
                                              diameter=self.diameter)
        if self.gas_velocity is not None and self.solid_velocity is not None:
            out["Re_rel"] = relative_reynolds_number(self.gas_velocity, self.solid_velocity, diameter=self.diameter,
                                                     gas=self.gas)
        if None not in (self.youngs_modulus, self.poisson_ratio, self.yield_strength):
            out["u_s_cr"] = critical_impact_velocity(youngs_modulus=self.youngs_modulus,
                                                     poisson_ratio=self.poisson_ratio,
                                                     yield_strength=self.yield_strength,
                                                     particle_density=self.particle_density)
        return out

    # ------------------------------------------------------------------ criteria
    def criteria(self) -> DesignEvaluation:
        """Every criterion of §7.2 this point has the inputs for, each passed or failed."""
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ClosureValidityWarning)
            out, skipped = self._criteria()
        notes = []
        for w in caught:
            if issubclass(w.category, ClosureValidityWarning):
                notes.append(str(w.message))
            else:
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        return DesignEvaluation(tuple(out), skipped, tuple(dict.fromkeys(notes)))

    def _criteria(self):
        g = self.groups()
        nu, w, U, s = self.mean_volume_fraction, self.sqrtT, self.wall_speed_difference, self.diameter
        out, skipped = [], {}

        def needs(name, *fields_):
            missing = [f for f in fields_ if getattr(self, f) is None]
            if missing:
                skipped[name] = ", ".join(missing)
            return not missing

        out += [Criterion("maxwellian", "(7.10)", "St_local > 2 R_diss", g["St_local"], MAXWELLIAN_FACTOR * g["R_diss"],
                          ">"),
                Criterion("isotropy", "(7.12)", f"St_local > St_cr (ε_p = {self.eps_p:g})", g["St_local"], g["St_cr"],
                          ">")]
        if needs("frame_rate", "frame_rate"):
            out.append(Criterion("frame_rate", "§7.2.3", "F ≥ 2U/σ", self.frame_rate, 2.0 * U / s, ">=", "1/s"))
        if needs("images", "frame_rate", "images"):
            out.append(Criterion("images", "(7.15)", "N_images ≥ N_min Fσ/(2U)", self.images, g["N_images"], ">="))
        if needs("tracer_images", "images", "gas_velocity", "tracers"):
            out.append(Criterion("tracer_images", "(7.16)", "N_images ≥ (a_t/0.05)² T/(n_tracer u_g²)", self.images,
                                 tracer_images_required(w, self.gas_velocity, self.tracers), ">="))
        if needs("microgravity_time", "microgravity_time"):
            out.append(Criterion("microgravity_time", "(7.25)", "t_µg > t_ss + N_min σ/(2U)", self.microgravity_time,
                                 g["t_microgravity_min"].magnitude, ">", "s"))
        if needs("residual_acceleration", "residual_acceleration"):
            out.append(Criterion("residual_acceleration", "(7.39)", "g_r σ/U² < 0.05 T*^½/c(ν)",
                                 self.residual_acceleration, g["g_r_max"].magnitude, "<", "m/s^2"))
        if needs("vibration", "vibration_acceleration"):
            limit = vibration_limit(w, g["f_coll"]).magnitude
            out.append(Criterion("vibration", "(7.41)", "g_rms(f_coll) ≤ 2π f_coll T^½", self.vibration_acceleration,
                                 limit, "<=", "m/s^2"))
        if needs("impact_velocity", "youngs_modulus", "poisson_ratio", "yield_strength"):
            out.append(Criterion("impact_velocity", "(7.42)", "T^½ < u_s,cr", w, g["u_s_cr"].magnitude, "<", "m/s"))
        cutoff = LUBRICATION_CUTOFF_COEFFICIENT * self.gas.mean_free_path
        out.append(Criterion("compressibility_gap", "§7.2.5, (4.5)", "h_c < 9.76 λ_g",
                             float(self.gas.compressibility_gap(s, w**2)), cutoff, "<", "m"))
        if needs("elasticity_gap", "youngs_modulus", "poisson_ratio"):
            h_d = float(self.gas.elasticity_gap(s, w**2, self.youngs_modulus, self.poisson_ratio))
            out.append(Criterion("elasticity_gap", "§7.2.5, (4.6)", "h_d < 9.76 λ_g", h_d, cutoff, "<", "m"))
        if needs("asperities", "asperity_height"):
            out.append(Criterion("asperities", "§7.2.5", "δ < ε_m σ", self.asperity_height,
                                 self.lubrication_cutoff * s, "<", "m"))
        out += [Criterion("gas_continuum", "(7.43)", "Kn_g ≤ 0.01", g["Kn_g"], GAS_KNUDSEN_LIMIT, "<="),
                Criterion("particle_continuum", "(7.44)", "Kn_s ≤ 0.4", g["Kn_s"], PARTICLE_KNUDSEN_LIMIT, "<=")]
        if needs("flow_rate_accuracy", "R_tau", "eps_Q"):
            limit = minimum_pressure_gradient_group(nu, eps_Q=self.eps_Q, eps_drag=self.eps_drag, drag=self.drag)
            out.append(Criterion("flow_rate_accuracy", "(7.51)", "R_τ St ≥ C_Q ν̄(1 − ν̄) R_drag ε_Q/(ε_drag − ε_Q)",
                                 self.R_tau * g["St"], limit, ">="))
        return out, skipped

"""Steady simple shear of grains in a gas: the fluctuation velocity T^½/(Γσ), thesis
(4.26)-(4.29) and (7.1)-(7.6).

In a homogeneous shear flow of rate Γ the flux of fluctuation energy vanishes and the
shear production balances the collisional and the viscous dissipation (7.1):

    η Γ² = γ_inelas + γ_vis,   γ_vis = 54 µ_g T ν R_diss/σ²,   R_diss = R_diss,0 + K Re_T.

With x = T^½/(Γσ), St = Γ ρ_s σ²/(18 µ_g), Re = ρ_g Γ σ²/(4 µ_g) (Sangani et al.) and
Re_T = ρ_g σ T^½/µ_g = 4 Re x, dividing by ρ_s ν σ² Γ³ x gives, for Jenkins–Richman,

    [24/√π (1 − e_eff) G + 54 K ρ_g/ρ_s] x² + (3 R_diss,0/St) x − 8/(5√π) G J = 0,

whose positive root is (7.4); with e_eff = 1 it is (4.26) (written with Re) or (4.27)
(written with ρ_g/ρ_s, using Re/St = (9/2) ρ_g/ρ_s). K and R_diss,0 depend on the branch of
the Verberg–Koch fit (4.7) that Re_T selects, so the root is found with the closure itself
(any registered viscous_dissipation closure works): η and γ_inelas come from the transport
closure (η/(ρ_s σ T^½) and γ σ/(ρ_s T^{3/2})), so G J = 5√π η/(8 ρ_s σ ν T^½) and the
inelastic coefficient are those of the closure in use.

Limits: St → ∞ at fixed ρ_g/ρ_s, (7.5) (and (4.28) for e_eff = 1); small St, (7.6); the
effective restitution that stands for the inertial viscous dissipation, (4.29).

(4.28) as extracted reads √(16 GJ ρ_s/(135√π K ρ_g)); the limit of (4.27) (and of (7.5) with
e_eff = 1) is √(4 GJ ρ_s/(135√π K ρ_g)): the printed 16 is the square of the factor 2 of the
2T^½/(Γσ) the figures plot. :func:`large_stokes_limit` returns the consistent value.

The functions in the first part are dimensionless; :func:`simple_shear` takes quantities
with units (strings such as "100 1/s", pint Quantities, or SI floats).
"""

from __future__ import annotations

import math

import numpy as np
from attrs import define

from ..core import units
from ..core.errors import SceneError
from ..core.units import parse_si
from ..physics import closures
from .families import FAMILIES
from .phase import GasPhase

SQRT_PI = math.sqrt(math.pi)
LARGE_RE_T = 1e8  # where the slope dR_diss/dRe_T of a closure is read for the St → ∞ limit


def closure(obj, family: str):
    """A closure instance: given, or resolved by registry name within its family (default:
    the family's default, the thesis's). Any family of the dry flow or of the gas pack
    (also used by the design criteria of granulex.apps.design)."""
    base, default = {**closures.FAMILIES, **FAMILIES}[family]
    if obj is None:
        obj = default
    if isinstance(obj, str):
        return closures.resolve(family, obj, base)()
    return obj


def _coefficients(nu, e_eff, radial_distribution, transport):
    rd = closure(radial_distribution, "radial_distribution")
    tr = closure(transport, "transport")
    G = float(rd.G(nu))
    eta = float(tr.viscosity(nu, G))  # η/(ρ_s σ T^½) = 8/(5√π) ν G J for Jenkins–Richman
    diss = float(tr.dissipation(nu, G, e_eff))  # γσ/(ρ_s T^{3/2}) = 24/√π (1 − e) ν G
    return G, eta, diss


def _density_ratio(St, density_ratio, Re):
    if Re is not None and density_ratio is not None:
        raise ValueError("give either density_ratio or Re, not both")
    if Re is not None:
        return 2.0 * Re / (9.0 * St)  # Re/St = (9/2) ρ_g/ρ_s
    return 0.0 if density_ratio is None else float(density_ratio)


def fluctuation_velocity(nu, St, *, density_ratio=None, Re=None, e_eff=1.0, eps_m, radial_distribution=None,
                         transport=None, viscous_dissipation=None) -> float:
    """T^½/(Γσ) of steady simple shear, Eq. (7.4); (4.26) with ``Re`` and e_eff = 1, (4.27)
    with ``density_ratio`` = ρ_g/ρ_s and e_eff = 1.

    ``St`` = Γρ_sσ²/(18µ_g) and ``Re`` = ρ_gΓσ²/(4µ_g) are Sangani et al.'s groups (§4.1).
    The Reynolds number of the fluctuations, Re_T = 4 Re x = 18 (ρ_g/ρ_s) St x, selects the
    branch of (4.7). Returns inf when nothing dissipates (e_eff = 1 and St = inf).
    """
    G, eta, diss = _coefficients(nu, e_eff, radial_distribution, transport)
    vd = closure(viscous_dissipation, "viscous_dissipation")
    if not np.isfinite(St):
        return large_stokes_limit(nu, density_ratio=0.0 if density_ratio is None else density_ratio, e_eff=e_eff,
                                  eps_m=eps_m, radial_distribution=radial_distribution, transport=transport,
                                  viscous_dissipation=viscous_dissipation)
    r = _density_ratio(St, density_ratio, Re)

    def balance(x):  # production − dissipation, divided by ρ_s σ² Γ³ x
        R = float(np.real(vd.R_diss(nu, G, eps_m, 18.0 * r * St * x)))
        return eta - diss * x**2 - 3.0 * nu * R * x / St

    # R_diss grows with Re_T, so the root lies below the root at Re_T = 0
    b = 3.0 * nu * float(np.real(vd.R_diss(nu, G, eps_m, 0.0))) / St
    x0 = (-b + math.sqrt(b * b + 4.0 * diss * eta)) / (2.0 * diss) if diss > 0 else eta / b
    if balance(x0) >= 0.0:
        return x0
    from scipy.optimize import brentq  # scipy.optimize costs ~0.2 s to import: only when a root is wanted

    return brentq(balance, 0.0, x0, xtol=1e-15, rtol=1e-14)


def large_stokes_limit(nu, *, density_ratio=0.0, e_eff=1.0, eps_m=0.01, radial_distribution=None,
                       transport=None, viscous_dissipation=None) -> float:
    """T^½/(Γσ) as St → ∞ at fixed ρ_g/ρ_s, Eq. (7.5) (Eq. 4.28 for e_eff = 1; see the module
    note on its printed factor): √(8GJ/(5√π) / [24(1 − e_eff)G/√π + 54 K ρ_g/ρ_s]), K the slope of
    R_diss at large Re_T (the large-Re_T branch K_l of Eq. 4.7). ε_m drops out."""
    G, eta, diss = _coefficients(nu, e_eff, radial_distribution, transport)
    vd = closure(viscous_dissipation, "viscous_dissipation")
    K = float(np.real(vd.R_diss(nu, G, eps_m, 2 * LARGE_RE_T) - vd.R_diss(nu, G, eps_m, LARGE_RE_T))) / LARGE_RE_T
    sink = diss + 54.0 * nu * K * density_ratio
    return math.sqrt(eta / sink) if sink > 0 else math.inf


def dry_limit(nu, e_eff, *, radial_distribution=None, transport=None) -> float:
    """The right side of (7.5): T^½/(Γσ) = √(J/(15(1 − e_eff))) for Jenkins–Richman (no gas)."""
    G, eta, diss = _coefficients(nu, e_eff, radial_distribution, transport)
    return math.sqrt(eta / diss) if diss > 0 else math.inf


def small_stokes_limit(nu, St, *, eps_m, radial_distribution=None, transport=None,
                       viscous_dissipation=None) -> float:
    """T^½/(Γσ) = 8 G J St/(15√π R_diss,0), Eq. (7.6): viscous dissipation at Re_T → 0 alone."""
    G, eta, _ = _coefficients(nu, 1.0, radial_distribution, transport)
    vd = closure(viscous_dissipation, "viscous_dissipation")
    return eta * St / (3.0 * nu * float(np.real(vd.R_diss(nu, G, eps_m, 0.0))))


def viscous_effective_restitution(nu, density_ratio, *, eps_m=0.01, radial_distribution=None, transport=None,
                                  viscous_dissipation=None) -> float:
    """e_eff,vis = 1 − (9√π/4)(K/G) ρ_g/ρ_s, Eq. (4.29): the restitution whose collisional
    dissipation equals the inertial part 54 µ_g T ν K Re_T/σ² of the viscous dissipation."""
    rd = closure(radial_distribution, "radial_distribution")
    tr = closure(transport, "transport")
    vd = closure(viscous_dissipation, "viscous_dissipation")
    G = float(rd.G(nu))
    K = float(np.real(vd.R_diss(nu, G, eps_m, 2 * LARGE_RE_T) - vd.R_diss(nu, G, eps_m, LARGE_RE_T))) / LARGE_RE_T
    per_unit_1_minus_e = float(tr.dissipation(nu, G, 0.0))  # 24/√π ν G for Jenkins–Richman
    return 1.0 - 54.0 * nu * K * density_ratio / per_unit_1_minus_e


# ------------------------------------------------------------------ with units
_RATE = "1 / [time]"


def _shear_group(shear_rate, diameter, density_field: str, density, gas_viscosity, divisor: float) -> float:
    """Γ ρ σ²/(divisor µ_g) from quantities with units (the density named ``density_field``)."""
    G = parse_si("shear_rate", shear_rate, _RATE)
    s = parse_si("diameter", diameter, "[length]")
    rho = parse_si(density_field, density, "[mass] / [length] ** 3")
    mu = parse_si("gas_viscosity", gas_viscosity, "[mass] / [length] / [time]")
    return G * rho * s**2 / (divisor * mu)


def stokes_number(shear_rate, diameter, particle_density, gas_viscosity) -> float:
    """St = Γ ρ_s σ²/(18 µ_g) = Γ τ_v (§4.1, 7.1.1)."""
    return _shear_group(shear_rate, diameter, "particle_density", particle_density, gas_viscosity, 18.0)


def reynolds_number(shear_rate, diameter, gas_density, gas_viscosity) -> float:
    """Re = ρ_g Γ σ²/(4 µ_g) (Sangani et al., §4.1)."""
    return _shear_group(shear_rate, diameter, "gas_density", gas_density, gas_viscosity, 4.0)


@define(frozen=True)
class SimpleShear:
    """A steady simple shear of grains in a gas, solved by :func:`simple_shear`."""

    St: float
    Re: float
    density_ratio: float
    eps_m: float
    x: float  # T^½/(Γσ), Eq. (7.4)
    x_large_St: float  # Eq. (7.5)
    x_small_St: float  # Eq. (7.6)
    e_eff_vis: float  # Eq. (4.29)
    fluctuation_velocity: object  # T^½ as a pint Quantity [m/s]
    granular_temperature: object  # T as a pint Quantity [m²/s²]


def simple_shear(shear_rate, *, diameter, particle_density, gas: GasPhase, volume_fraction, effective_restitution=1.0,
                 eps_m=None, radial_distribution=None, transport=None, viscous_dissipation=None) -> SimpleShear:
    """T^½ of a steady simple shear of rate Γ (e.g. "200 1/s"), with the groups and limits.

    ``eps_m`` defaults to the gas's lubrication cut-off 9.76 λ_g/σ (4.4), which needs the gas
    pressure. Raises SceneError naming a bad input.
    """
    G = parse_si("shear_rate", shear_rate, _RATE)
    s = parse_si("diameter", diameter, "[length]")
    rho_s = parse_si("particle_density", particle_density, "[mass] / [length] ** 3")
    nu = units.number("volume_fraction", volume_fraction, low=0, high=0.64, low_open=True, high_open=True,
                      what="a volume fraction")
    e = units.number("effective_restitution", effective_restitution, low=0, high=1, low_open=True,
                     what="an effective restitution")
    if not isinstance(gas, GasPhase):
        raise SceneError("gas", gas, "a granulex.gas.GasPhase")
    if eps_m is None:
        eps_m = gas.lubrication_cutoff(s)
    St = stokes_number(G, s, rho_s, gas.viscosity)
    Re = reynolds_number(G, s, gas.density, gas.viscosity)
    r = gas.density / rho_s
    kw = dict(radial_distribution=radial_distribution, transport=transport, viscous_dissipation=viscous_dissipation)
    x = fluctuation_velocity(nu, St, density_ratio=r, e_eff=e, eps_m=eps_m, **kw)
    w = units.ureg.Quantity(x * G * s, "m/s")
    return SimpleShear(St, Re, r, float(eps_m), x,
                       large_stokes_limit(nu, density_ratio=r, e_eff=e, eps_m=eps_m, **kw),
                       small_stokes_limit(nu, St, eps_m=eps_m, **kw),
                       viscous_effective_restitution(nu, r, eps_m=eps_m, **kw), w, (w**2).to("m^2/s^2"))

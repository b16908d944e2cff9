"""The interstitial gas of Chapter 4: its state, mean free path and lubrication scales.

A :class:`GasPhase` holds the molecular viscosity µ_g [Pa s] and density ρ_g [kg/m³] that
the gas–particle closures (``granulex.closures.gas``) need, and, when known, the absolute
pressure P_g [Pa], the (thermodynamic) temperature T_g [K] and the molar mass M [kg/mol].
Any three of ρ_g, P_g, T_g, M determine the fourth through the ideal-gas law
ρ_g = P_g M / (R T_g); given all four, they must agree.

The gap diagnostics follow thesis §4.1:

* lubrication cut-off, Eq. (4.4): ε_m = 9.76 λ_g/σ (Sundararajakumar & Koch), so the
  continuum lubrication force breaks down below the gap ε_m σ = 9.76 λ_g;
* gas-compressibility gap, Eq. (4.5): h_c = (µ_g σ T^½ / P_g)^½;
* grain-elasticity gap, Eq. (4.6): h_d ~ (√2 µ_g σ^{3/2} T^½ / (π E*))^{2/5},
  E* = E / [2(1 − ν_p²)],

where T is the *granular* temperature [m²/s²] (T^½ estimates the approach velocity of
colliding spheres), E Young's modulus and ν_p Poisson's ratio of the grains. The thesis
neglects both effects when h_c, h_d < ε_m σ; :func:`gap_warnings` reports where they are
not.
"""

from __future__ import annotations

import numbers
from typing import ClassVar

import numpy as np
from attrs import define, field

from ..core import units
from ..core.errors import MISSING, SceneError
from ..core.tables import check_keys
from ..core.units import (DENSITY, GRANULAR_TEMPERATURE, LENGTH, MOLAR_MASS, PRESSURE, TEMPERATURE, VISCOSITY, parse,
                          parse_si)
from ..physics.phases import Phase

#: Molar gas constant [J/(mol K)] (exact in the 2019 SI).
R_GAS = 8.314462618
#: Mean molar mass of dry air [kg/mol], U.S. Standard Atmosphere (1976).
AIR_MOLAR_MASS = 28.9644e-3
#: Sutherland's law for air, U.S. Standard Atmosphere (1976): µ = β T^{3/2}/(T + S).
AIR_SUTHERLAND_BETA = 1.458e-6  # kg/(m s K^½)
AIR_SUTHERLAND_S = 110.4  # K
#: Coefficient of Eq. (4.4), from Sundararajakumar & Koch's non-continuum lubrication analysis.
LUBRICATION_CUTOFF_COEFFICIENT = 9.76
#: Relative tolerance on ρ_g = P_g M/(R T_g) when all four are given (room for rounded inputs).
IDEAL_GAS_RTOL = 0.01
GAS_KEYS = ("preset", "viscosity", "density", "pressure", "temperature", "molar_mass")


def _name(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def _positive_or_none(inst, attribute, value):
    if value is None:
        return
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not value > 0:
        raise SceneError(attribute.name, value, "a positive number in SI units (or None)")


def _positive(inst, attribute, value):
    units.number(attribute.name, value, low=0, low_open=True, what="a positive number in SI units")


def resolve_state(density=None, pressure=None, temperature=None, molar_mass=None, *, prefix: str = "",
                  rtol: float = IDEAL_GAS_RTOL, shown_density=None):
    """Complete (ρ_g, P_g, T_g, M) with the ideal-gas law P_g M = ρ_g R T_g (SI floats).

    Three given: the fourth is inferred. Four given: ρ_g must be within ``rtol`` of
    P_g M/(R T_g), else SceneError on ``density`` (showing ``shown_density``, the value as the
    user wrote it, if given). Without a density, the other three are required.
    """
    given = {k: v for k, v in dict(density=density, pressure=pressure, temperature=temperature,
                                   molar_mass=molar_mass).items() if v is not None}
    rho, p, T, M = density, pressure, temperature, molar_mass
    if len(given) == 4:
        ideal = p * M / (R_GAS * T)
        if abs(rho - ideal) > rtol * ideal:
            raise SceneError(_name(prefix, "density"), rho if shown_density is None else shown_density,
                             f"a density consistent with the ideal-gas law P M/(R T) = {ideal:.6g} kg/m^3"
                             f" (within {rtol:.0%}) for pressure {p:.6g} Pa, temperature {T:.6g} K and"
                             f" molar mass {M:.6g} kg/mol")
    elif len(given) == 3:
        if rho is None:
            rho = p * M / (R_GAS * T)
        elif p is None:
            p = rho * R_GAS * T / M
        elif T is None:
            T = p * M / (rho * R_GAS)
        else:
            M = rho * R_GAS * T / p
    elif rho is None:
        missing = [k for k in ("pressure", "temperature", "molar_mass") if k not in given]
        raise SceneError(_name(prefix, missing[0]), MISSING,
                         "a value: give the gas density, or pressure, temperature and molar mass"
                         " (ideal gas)")
    return rho, p, T, M


def sutherland_air_viscosity(temperature: float) -> float:
    """µ of air [Pa s] at ``temperature`` [K] by Sutherland's law (U.S. Standard Atmosphere 1976)."""
    return AIR_SUTHERLAND_BETA * temperature**1.5 / (temperature + AIR_SUTHERLAND_S)


@define(frozen=True)
class GasPhase(Phase):
    """An interstitial gas: viscosity µ_g [Pa s], density ρ_g [kg/m³] (SI floats), and optionally
    pressure P_g [Pa], temperature T_g [K] and molar mass M [kg/mol].

    Construct with SI floats, ``GasPhase(viscosity=1.8e-5, density=1.2)``, or with units through
    :meth:`create` / :meth:`air`. The density may be omitted if pressure, temperature and
    molar mass are given (ideal gas); any three of the four complete the state.
    """

    viscosity: float = field(validator=_positive)
    density: float | None = field(default=None, validator=_positive_or_none)
    pressure: float | None = field(default=None, validator=_positive_or_none)
    temperature: float | None = field(default=None, validator=_positive_or_none)
    molar_mass: float | None = field(default=None, validator=_positive_or_none)
    kind: ClassVar[str] = "gas"

    def __attrs_post_init__(self):
        state = resolve_state(self.density, self.pressure, self.temperature, self.molar_mass)
        for key, value in zip(("density", "pressure", "temperature", "molar_mass"), state):
            object.__setattr__(self, key, None if value is None else float(value))

    # ------------------------------------------------------------------ construction
    @classmethod
    def create(cls, *, viscosity, density=None, pressure=None, temperature=None, molar_mass=None,
               prefix: str = "gas") -> "GasPhase":
        """Build from quantities with units (strings such as "1 atm" or pint Quantities)."""
        mu = parse(_name(prefix, "viscosity"), viscosity, VISCOSITY)
        rho = None if density is None else parse(_name(prefix, "density"), density, DENSITY)
        p = None if pressure is None else parse(_name(prefix, "pressure"), pressure, PRESSURE)
        T = None if temperature is None else parse(_name(prefix, "temperature"), temperature, TEMPERATURE)
        M = None if molar_mass is None else parse(_name(prefix, "molar_mass"), molar_mass, MOLAR_MASS)
        rho, p, T, M = resolve_state(rho, p, T, M, prefix=prefix, shown_density=density)
        return cls(mu, rho, p, T, M)

    @classmethod
    def air(cls, pressure="1 atm", temperature="293 K", viscosity=None, prefix: str = "gas") -> "GasPhase":
        """Dry air as an ideal gas (M = 28.9644 g/mol); µ_g from Sutherland's law unless given."""
        T = parse(_name(prefix, "temperature"), temperature, TEMPERATURE)
        if viscosity is None:
            viscosity = units.ureg.Quantity(sutherland_air_viscosity(T), "Pa*s")
        return cls.create(viscosity=viscosity, pressure=pressure, temperature=units.ureg.Quantity(T, "K"),
                          molar_mass=units.ureg.Quantity(AIR_MOLAR_MASS, "kg/mol"), prefix=prefix)

    @classmethod
    def from_table(cls, t: dict, prefix: str = "gas") -> "GasPhase":
        """From a scene table: ``{preset = "air", pressure = "1 atm", temperature = "293 K"}`` or
        explicit ``viscosity`` with ``density`` and/or ``pressure``, ``temperature``, ``molar_mass``."""
        check_keys(t, GAS_KEYS, prefix)
        preset = t.get("preset")
        if preset is not None:
            if preset != "air":
                raise SceneError(_name(prefix, "preset"), preset, "'air' (the only preset)")
            if "density" in t or "molar_mass" in t:
                key = "density" if "density" in t else "molar_mass"
                raise SceneError(_name(prefix, key), t[key], "nothing: the 'air' preset sets it")
            return cls.air(t.get("pressure", "1 atm"), t.get("temperature", "293 K"), t.get("viscosity"),
                           prefix=prefix)
        if "viscosity" not in t:
            raise SceneError(_name(prefix, "viscosity"), MISSING, "a value (required field)")
        return cls.create(viscosity=t["viscosity"], density=t.get("density"), pressure=t.get("pressure"),
                          temperature=t.get("temperature"), molar_mass=t.get("molar_mass"), prefix=prefix)

    # ------------------------------------------------------------------ properties
    def _require_pressure(self, what: str) -> float:
        if self.pressure is None:
            raise SceneError("gas.pressure", MISSING, f"the gas pressure (needed by {what})")
        return self.pressure

    @property
    def kinematic_viscosity(self) -> float:
        return self.viscosity / self.density

    @property
    def mean_free_path(self) -> float:
        """λ_g [m] of a hard-sphere gas with the same viscosity (first Chapman–Enskog approximation).

        λ_g = (16/5) µ_g / (ρ_g √(2π R T_g/M)) = (16/5) µ_g / √(2π P_g ρ_g)

        with R T_g/M = P_g/ρ_g. This is the hard-sphere mean free path 1/(√2 π n d²) with d
        eliminated through the Chapman–Enskog viscosity µ = (5/16)√(π m k T)/(π d²); see
        Chapman & Cowling, *The Mathematical Theory of Non-Uniform Gases* (1970), and Bird,
        *Molecular Gas Dynamics and the Direct Simulation of Gas Flows* (1994), for the
        variable-hard-sphere form with ω = 1/2. Air at 1 atm and 293 K: ≈ 66 nm.
        """
        p = self._require_pressure("the mean free path")
        return 16.0 / 5.0 * self.viscosity / np.sqrt(2.0 * np.pi * p * self.density)

    def reynolds_number(self, sigma, granular_temperature):
        """Re_T = ρ_g σ T^½ / µ_g (thesis, after Eq. 4.7); σ, T as SI floats or with units."""
        s = parse_si("sigma", sigma, LENGTH)
        T = _granular_temperature(granular_temperature)
        return self.density * s * np.sqrt(T) / self.viscosity

    def lubrication_cutoff(self, sigma) -> float:
        """Eq. (4.4): ε_m = 9.76 λ_g/σ (σ in m, or with its unit)."""
        s = parse_si("sigma", sigma, LENGTH)
        return LUBRICATION_CUTOFF_COEFFICIENT * self.mean_free_path / s

    def compressibility_gap(self, sigma, granular_temperature):
        """Eq. (4.5): h_c = (µ_g σ T^½ / P_g)^½ [m]; T is the granular temperature [m²/s²]."""
        s = parse_si("sigma", sigma, LENGTH)
        T = _granular_temperature(granular_temperature)
        p = self._require_pressure("the compressibility gap h_c, Eq. (4.5)")
        return np.sqrt(self.viscosity * s * np.sqrt(T) / p)

    def elasticity_gap(self, sigma, granular_temperature, youngs_modulus, poisson_ratio):
        """Eq. (4.6): h_d = (√2 µ_g σ^{3/2} T^½ / (π E*))^{2/5} [m], E* = E/[2(1 − ν_p²)].

        An order-of-magnitude scale (the thesis writes h_d ~ ...), from Davis, Serayssol &
        Hinch's elastohydrodynamic parameter for two identical spheres of radius σ/2.
        """
        s = parse_si("sigma", sigma, LENGTH)
        T = _granular_temperature(granular_temperature)
        E = parse_si("youngs_modulus", youngs_modulus, PRESSURE)
        nu_p = units.number("poisson_ratio", poisson_ratio, low=-1, high=0.5, low_open=True,
                            what="a Poisson's ratio")
        e_star = E / (2.0 * (1.0 - nu_p**2))
        return (np.sqrt(2.0) * self.viscosity * s**1.5 * np.sqrt(T) / (np.pi * e_star)) ** 0.4

    def gap_warnings(self, sigma, granular_temperature, youngs_modulus=None, poisson_ratio=None):
        return gap_warnings(self, sigma, granular_temperature, youngs_modulus, poisson_ratio)

    def describe(self) -> dict:
        out = {"viscosity": self.viscosity, "density": self.density}
        for key in ("pressure", "temperature", "molar_mass"):
            if getattr(self, key) is not None:
                out[key] = getattr(self, key)
        if self.pressure is not None:
            out["mean_free_path"] = self.mean_free_path
        return out


def _granular_temperature(value):
    """Granular temperature T [m²/s²] (a float, array, or with units); the largest value is used
    for gap estimates since h_c ∝ T^{1/4} and h_d ∝ T^{1/5}."""
    if isinstance(value, (np.ndarray, list, tuple)):
        arr = np.asarray(value, dtype=float)
        if arr.size == 0 or not np.all(arr > 0):
            raise SceneError("granular_temperature", value, "positive granular temperatures [m^2/s^2]")
        return float(arr.max())
    return parse_si("granular_temperature", value, GRANULAR_TEMPERATURE)


def gap_warnings(gas: GasPhase, sigma, granular_temperature, youngs_modulus=None, poisson_ratio=None) -> list[str]:
    """Warnings where the neglected gap effects of §4.1 reach beyond the lubrication cut-off.

    Compares h_c (4.5) and, if Young's modulus and Poisson's ratio are given, h_d (4.6) with
    ε_m σ = 9.76 λ_g (4.4). The thesis neglects gas compressibility and grain elasticity in
    R_diss when they are below ε_m σ; each returned string names the effect, both lengths
    and the equation. ``granular_temperature`` may be a profile (its maximum is used).
    """
    s = parse_si("sigma", sigma, LENGTH)
    cutoff = gas.lubrication_cutoff(s) * s
    out = []
    h_c = gas.compressibility_gap(s, granular_temperature)
    if h_c > cutoff:
        out.append(f"gas compressibility: h_c = {h_c:.3g} m (Eq. 4.5) exceeds the lubrication cut-off"
                   f" ε_m σ = {cutoff:.3g} m (Eq. 4.4); R_diss neglects compressibility")
    if youngs_modulus is not None or poisson_ratio is not None:
        if youngs_modulus is None or poisson_ratio is None:
            key = "youngs_modulus" if youngs_modulus is None else "poisson_ratio"
            raise SceneError(key, MISSING, "both Young's modulus and Poisson's ratio for the elasticity gap")
        h_d = gas.elasticity_gap(s, granular_temperature, youngs_modulus, poisson_ratio)
        if h_d > cutoff:
            out.append(f"grain elasticity: h_d = {h_d:.3g} m (Eq. 4.6) exceeds the lubrication cut-off"
                       f" ε_m σ = {cutoff:.3g} m (Eq. 4.4); R_diss neglects elastohydrodynamic deformation")
    return out

"""Radial distribution functions at contact, g₀(ν), for identical spheres."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from granulex.core.numerics import cwhere
from granulex.physics.closures import RadialDistribution


def carnahan_starling(nu):
    """Eq. (3.11): g₀,CS = (2 − ν) / (2 (1 − ν)³)."""
    return (2.0 - nu) / (2.0 * (1.0 - nu) ** 3)


class CarnahanStarling(RadialDistribution):
    """Carnahan & Starling, Eq. (3.11): g₀ = (2 − ν)/(2(1 − ν)³).

    Accurate up to ν ≈ 0.5 (thesis §3.1.1); it stays finite at random close packing,
    so it does not keep ν below ν_c by itself.
    """

    name: ClassVar[str] = "carnahan_starling"
    reference: ClassVar[str] = "Eq. (3.11)"
    validity: ClassVar[dict] = {"nu": (0.0, 0.5)}
    nu_max: ClassVar[float] = 0.999

    def g0(self, nu):
        return carnahan_starling(nu)


class CarnahanStarlingTorquato(RadialDistribution):
    """Carnahan–Starling (3.11) up to the freezing fraction ν_f, Torquato's form (3.12) above.

    g₀ = g₀,CS(ν_f) (ν_c − ν_f)/(ν_c − ν) for ν ≥ ν_f = 0.49; diverges at ν_c = 0.64.
    The default of granulex, as in the thesis.
    """

    name: ClassVar[str] = "carnahan_starling_torquato"
    reference: ClassVar[str] = "Eqs. (3.11)-(3.12)"
    validity: ClassVar[dict] = {"nu": (0.0, 0.64)}
    nu_f: ClassVar[float] = 0.49
    nu_c: ClassVar[float] = 0.64
    nu_max: ClassVar[float] = 0.64
    kinks: ClassVar[tuple[float, ...]] = (0.49,)  # ν_f: (3.11) and (3.12) meet with different slopes

    def g0(self, nu):
        return cwhere(np.real(nu) < self.nu_f, carnahan_starling(nu), self._frozen(nu))

    def _frozen(self, nu):
        return carnahan_starling(self.nu_f) * (self.nu_c - self.nu_f) / (self.nu_c - nu)

    def g0_symbolic(self, nu, sp):
        return sp.Piecewise((carnahan_starling(nu), nu < self.nu_f), (self._frozen(nu), True))


class LunSavage(RadialDistribution):
    """Lun & Savage (1986): g₀ = (1 − ν/ν_m)^(−5ν_m/2), ν_m = 0.64 (not in the thesis).

    Diverges at ν_m; close to Carnahan–Starling for ν ≲ 0.3.
    """

    name: ClassVar[str] = "lun_savage"
    reference: ClassVar[str] = "Lun & Savage, Acta Mech. 63 (1986); alternative to Eq. (3.11)"
    validity: ClassVar[dict] = {"nu": (0.0, 0.64)}
    nu_m: ClassVar[float] = 0.64
    nu_max: ClassVar[float] = 0.64

    def g0(self, nu):
        return (1.0 - nu / self.nu_m) ** (-2.5 * self.nu_m)


class MaAhmadi(RadialDistribution):
    """Ma & Ahmadi (1986): g₀ = (1 + 2.5ν + 4.5904ν² + 4.515439ν³)/[1 − (ν/ν_m)³]^0.67802,
    ν_m = 0.64356 (not in the thesis)."""

    name: ClassVar[str] = "ma_ahmadi"
    reference: ClassVar[str] = "Ma & Ahmadi, J. Chem. Phys. 84 (1986); alternative to Eq. (3.11)"
    validity: ClassVar[dict] = {"nu": (0.0, 0.64356)}
    nu_m: ClassVar[float] = 0.64356
    nu_max: ClassVar[float] = 0.64356

    def g0(self, nu):
        num = 1.0 + 2.5 * nu + 4.5904 * nu**2 + 4.515439 * nu**3
        return num / (1.0 - (nu / self.nu_m) ** 3) ** 0.67802

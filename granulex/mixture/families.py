"""The closure family of the mixture pack: kinetic theories of a binary mixture (thesis §3.2).

:class:`MixtureTheory` is the abstract family ("mixture_theory"), with the kinematics both
theories share; the exact (Jenkins–Mancini) and simplified (Arnarson–Jenkins) theories are
in ``granulex.closures.mixture``. Units: lengths in r_AB ≡ r_A + r_B (the mean diameter),
masses in m̄ ≡ m_AB/2, velocities in U (see closures/mixture.py).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from ..core.errors import SceneError
from ..core.units import positive_number, real_in
from ..physics import closures
from ..physics.closures import Closure

K43 = 4.0 * np.pi / 3.0
NU_MAX = 0.64          # random close packing: the theories are not used at or above it
PAIRS = ("AA", "AB", "BB")


def _pair_values(field, spec, lo, hi, what, lo_open=False):
    """A scalar (all pairs) or a mapping {"AA", "AB" (or "BA"), "BB"} → dict over PAIRS."""
    if isinstance(spec, Mapping):
        table = {("AB" if k == "BA" else k): v for k, v in spec.items()}
        unknown = set(table) - set(PAIRS)
        if unknown:
            raise SceneError(field, spec, "a number or a mapping with keys 'AA', 'AB', 'BB'")
        missing = [p for p in PAIRS if p not in table]
        if missing:
            raise SceneError(f"{field}.{missing[0]}", None, what)
        return {p: real_in(f"{field}.{p}", table[p], lo, hi, what, lo_open) for p in PAIRS}
    v = real_in(field, spec, lo, hi, what, lo_open)
    return {p: v for p in PAIRS}


def check_nu(nu, field="nu"):
    v = np.real(np.asarray(nu))
    if v.size and not np.all((v > 0) & (v < NU_MAX)):
        bad = v[~((v > 0) & (v < NU_MAX))] if v.ndim else v
        raise SceneError(field, float(np.ravel(bad)[0]), f"a volume fraction in (0, {NU_MAX})")


def check_x(x, field="x"):
    v = np.real(np.asarray(x))
    if v.size and not np.all(np.abs(v) < 0.5):
        bad = v[~(np.abs(v) < 0.5)] if v.ndim else v
        raise SceneError(field, float(np.ravel(bad)[0]),
                         "a segregation parameter x = (n_A − n_B)/(2n) in (−1/2, 1/2), i.e. a species"
                         " number fraction n_A/n in (0, 1)")


class MixtureTheory(Closure):
    """Kinetic theory of a binary mixture of spheres A and B (family "mixture_theory").

    Species are set by the ratios r_A/r_B (``size_ratio``) and m_A/m_B (``mass_ratio``), and the
    impact properties of the pairs AA, AB, BB (``restitution``, ``friction``,
    ``tangential_restitution``: a number for all pairs or a mapping by pair). Frictional pairs
    use an effective restitution in place of e_ij (§3.2.1): ``effective_restitution``, an
    :class:`~granulex.physics.closures.EffectiveRestitution` (default: the family's default,
    Jenkins–Zhang (3.16)-(3.17), as the thesis; a scene passes its own
    ``closures.effective_restitution``, the one its reference constituent uses).
    """

    family: ClassVar[str] = "mixture_theory"

    def __init__(self, size_ratio=1.0, mass_ratio=1.0, restitution=0.9, friction=0.0,
                 tangential_restitution=0.0, effective_restitution=None):
        self.size_ratio = positive_number("size_ratio", size_ratio, "a positive radius ratio r_A/r_B")
        self.mass_ratio = positive_number("mass_ratio", mass_ratio, "a positive mass ratio m_A/m_B")
        self.restitution = _pair_values("restitution", restitution, 0.0, 1.0,
                                        "a coefficient of restitution in (0, 1]", lo_open=True)
        self.friction = _pair_values("friction", friction, 0.0, np.inf, "a friction coefficient ≥ 0")
        self.tangential_restitution = _pair_values("tangential_restitution", tangential_restitution,
                                                   -1.0, 1.0, "a tangential restitution in [−1, 1]")
        if effective_restitution is None:
            base, default = closures.FAMILIES["effective_restitution"]
            effective_restitution = closures.resolve("effective_restitution", default, base)()
        self.effective_restitution = effective_restitution
        self.e_eff = {p: (effective_restitution.e_eff(self.restitution[p], self.friction[p],
                                                      self.tangential_restitution[p])
                          if self.friction[p] > 0 else self.restitution[p]) for p in PAIRS}
        q, mu = self.size_ratio, self.mass_ratio
        # r_A + r_B = 1 (lengths in r_AB), m_A + m_B = 2 (masses in m̄ = m_AB/2)
        self.r = {"A": q / (1.0 + q), "B": 1.0 / (1.0 + q)}
        self.m = {"A": 2.0 * mu / (1.0 + mu), "B": 2.0 / (1.0 + mu)}
        self.v = {i: K43 * self.r[i] ** 3 for i in "AB"}          # particle volumes
        self.delta_r = q - 1.0                                    # δr ≡ r_A/r_B − 1
        self.delta_m = (mu - 1.0) / (mu + 1.0)                    # δm ≡ (m_A − m_B)/m_AB

    @classmethod
    def from_species(cls, diameter_A, diameter_B, density_A=1.0, density_B=1.0, **kw):
        """From diameters and material densities (any consistent units; only ratios matter)."""
        dA = positive_number("diameter_A", diameter_A, "a positive diameter")
        dB = positive_number("diameter_B", diameter_B, "a positive diameter")
        rhoA = positive_number("density_A", density_A, "a positive material density")
        rhoB = positive_number("density_B", density_B, "a positive material density")
        return cls(size_ratio=dA / dB, mass_ratio=rhoA * dA**3 / (rhoB * dB**3), **kw)

    @classmethod
    def from_phases(cls, phase_A, phase_B, *, restitution_AB=None, friction_AB=None,
                    tangential_restitution_AB=None, **kw):
        """From two :class:`granulex.base.SolidPhase`; cross-pair properties default to the mean."""
        def cross(a, b, given):
            return 0.5 * (a + b) if given is None else given
        return cls.from_species(
            phase_A.diameter, phase_B.diameter, phase_A.density, phase_B.density,
            restitution={"AA": phase_A.restitution, "BB": phase_B.restitution,
                         "AB": cross(phase_A.restitution, phase_B.restitution, restitution_AB)},
            friction={"AA": phase_A.friction, "BB": phase_B.friction,
                      "AB": cross(phase_A.friction, phase_B.friction, friction_AB)},
            tangential_restitution={"AA": phase_A.tangential_restitution, "BB": phase_B.tangential_restitution,
                                    "AB": cross(phase_A.tangential_restitution, phase_B.tangential_restitution,
                                                tangential_restitution_AB)},
            **kw)

    # ---- kinematics shared by both theories
    def volume_fractions(self, nu, x):
        """(ν_A, ν_B) of a mixture of total volume fraction ν and segregation parameter x."""
        check_nu(nu)
        check_x(x)
        nu, x = np.asarray(nu), np.asarray(x)
        n = nu / (self.v["A"] * (0.5 + x) + self.v["B"] * (0.5 - x))
        return self.v["A"] * n * (0.5 + x), self.v["B"] * n * (0.5 - x)

    def segregation_parameter(self, nu_A, nu_B):
        """x ≡ (n_A − n_B)/(2n) (after Eq. 3.56)."""
        nA, nB = np.asarray(nu_A) / self.v["A"], np.asarray(nu_B) / self.v["B"]
        return 0.5 * (nA - nB) / (nA + nB)

    def describe(self) -> dict:
        d = super().describe()
        d.update(size_ratio=self.size_ratio, mass_ratio=self.mass_ratio,
                 restitution=dict(self.restitution), e_eff=dict(self.e_eff),
                 effective_restitution=self.effective_restitution.name)
        return d


#: family -> (abstract class, default registry name), chosen in a scene's [closures]
FAMILIES = {"mixture_theory": (MixtureTheory, "jenkins_mancini")}

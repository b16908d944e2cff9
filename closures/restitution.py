"""Effective coefficients of restitution that fold friction into the collisional dissipation."""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from granulex.physics.closures import EffectiveRestitution


def jenkins_zhang_mu0(e, mu, beta0):
    """Eq. (3.17): μ₀ ≡ (7/2)(1 + e)μ/(1 + β₀)."""
    return 3.5 * (1.0 + e) * mu / (1.0 + beta0)


class JenkinsZhang(EffectiveRestitution):
    """Jenkins & Zhang (2002), Eqs. (3.16)-(3.17): e_eff = e − a₁/2 + (a₂/2)(b₁/b₂).

    For nearly elastic, slightly frictional spheres obeying Walton's impact model
    (sticking impacts with tangential restitution β₀, sliding with Coulomb μ).
    Reduces to e when μ = 0.
    """

    name: ClassVar[str] = "jenkins_zhang"
    reference: ClassVar[str] = "Eqs. (3.16)-(3.17)"
    validity: ClassVar[dict] = {"e": (0.5, 1.0), "mu": (0.0, 0.5)}

    def e_eff(self, e, mu, beta0):
        if mu == 0.0:
            return float(e)
        m0 = jenkins_zhang_mu0(e, mu, beta0)
        r = mu / m0
        at = np.pi / 2.0 * m0 * (1.0 - 2.0 / np.pi * np.arctan(m0))
        s = m0**2 / (1.0 + m0**2)
        a1 = r * (2.0 * at + 2.0 * s * (1.0 - 2.0 * r))
        a2 = 2.5 * r * (at + (m0**2 - m0**4) / (1.0 + m0**2) ** 2)
        b1 = r**2 * s
        b2 = 0.5 * r * (at + s)
        return float(e - 0.5 * a1 + 0.5 * a2 * b1 / b2)


class NormalRestitutionOnly(EffectiveRestitution):
    """Frictionless spheres: e_eff = e (Eq. 3.10 as written)."""

    name: ClassVar[str] = "normal_restitution"
    reference: ClassVar[str] = "Eq. (3.10)"
    validity: ClassVar[dict] = {"e": (0.5, 1.0)}

    def e_eff(self, e, mu, beta0):
        return float(e)

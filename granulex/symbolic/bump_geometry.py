"""Bump geometries for the symbolic wall pipeline of §2.1.

A bumpy wall is described, for the derivation of §2.1, by how its contact points are
distributed: the integral over the contact surface of one bump of τ^m c^n (τ = t·k and
c = N·k, with k the unit vector from the bump's centre to the flow sphere's) and the
number of bumps per unit wall area (the normalisation of (2.5)-(2.6)). From these the
pipeline of :mod:`granulex.symbolic.bumpy` derives M, D, S/N and Q/(N√T). A user adds a
wall type by subclassing :class:`BumpGeometry` (and
:class:`granulex.symbolic.derived_wall.DerivedBumpyWall` to give it a scene ``type``);
docs/extending.md has a worked example (hemispherical bumps on a square lattice), which is
also a test. This module imports nothing from granulex (the pipeline imports it).
"""

from __future__ import annotations

import abc
from typing import ClassVar

import sympy as sp


class BumpGeometry(abc.ABC):
    """The contact surface of a bump, for the symbolic pipeline. ``theta`` is the sympy
    symbol of the maximum contact angle (from :mod:`granulex.symbolic.bumpy`)."""

    name: ClassVar[str] = ""

    @abc.abstractmethod
    def surface_monomial(self, m: int, n: int, theta, k) -> sp.Expr:
        """∫ τ^m c^n over the contact surface of one bump (k: the contact-angle symbol)."""

    @abc.abstractmethod
    def normalisation(self, theta) -> sp.Expr:
        """Bumps per unit wall area times the area element's scale (σ̄α for cylinders)."""

    @abc.abstractmethod
    def sin_theta(self, bump_diameter: float, gap: float) -> float:
        """sin θ for bumps of diameter d and gap s (both in σ)."""

    def __hash__(self):  # geometries of one class are interchangeable for the derivation
        return hash(type(self))

    def __eq__(self, other):
        return type(self) is type(other)


class Cylinders(BumpGeometry):
    """Parallel cylinders (Fig. 2.1): contact points on arcs −θ ≤ k ≤ θ, σ̄α = 1/(2 sin θ)."""

    name = "cylinders"

    def surface_monomial(self, m, n, theta, k):
        return sp.simplify(sp.integrate(sp.sin(k) ** m * sp.cos(k) ** n, (k, -theta, theta)))

    def normalisation(self, theta):
        return 1 / (2 * sp.sin(theta))

    def sin_theta(self, bump_diameter, gap):
        return (bump_diameter + gap) / (bump_diameter + 1.0)


class SphericalCaps(BumpGeometry):
    """Spheres: contact points on caps of half-angle θ, τ = sin k cos φ, dΩ = sin k dk dφ; the
    projected caps tile the wall (n_A π σ̄² sin²θ = 1), as for (2.24)-(2.25)."""

    name = "spheres"

    def surface_monomial(self, m, n, theta, k):
        phi = sp.Symbol("varphi", real=True)
        az = sp.integrate(sp.cos(phi) ** m, (phi, 0, 2 * sp.pi))
        if az == 0:
            return sp.S.Zero
        return sp.simplify(az * sp.integrate(sp.sin(k) ** (m + 1) * sp.cos(k) ** n, (k, 0, theta)))

    def normalisation(self, theta):
        return 1 / (sp.pi * sp.sin(theta) ** 2)

    def sin_theta(self, bump_diameter, gap):
        return (bump_diameter + gap) / (bump_diameter + 1.0)


GEOMETRIES = {"cylinders": Cylinders(), "spheres": SphericalCaps()}


def as_geometry(geometry) -> BumpGeometry:
    """A :class:`BumpGeometry`, given one or the name of a bundled one (a key of GEOMETRIES)."""
    if isinstance(geometry, BumpGeometry):
        return geometry
    return GEOMETRIES[geometry]


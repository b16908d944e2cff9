"""Planes of imposed state: u and T given at a bounding node instead of a wall condition.

Thesis §3.2.3, Fig. 3.11: to test the segregation theory without the walls' influence, the
flow in an interior region (0.1 ≤ y/Y ≤ 0.55 of a wide cell) is solved with "the values of
u and T measured in the simulations at y/Y = 0.1 and 0.55" imposed there. A bounding
boundary that is a :class:`granulex.physics.boundaries.ImposedPlane` (the registered type
``imposed_state``) is such a plane.

One mechanism for every 1-D model that assembles its balances as the vertex-centred
finite volumes of :class:`granulex.models.fv1d.FV1DModel` (the single-species model and the
binary-mixture model of the mixture pack):

* the plane has no flux model: the state is built with zero wall stress and energy flux
  there, so the end rows of the momentum and energy balances are the half-cell balances
  R* without the flux through the plane;
* :meth:`ImposedPlanes.recover_stress` takes the stress through the plane from the
  momentum half cell (R_u = 0 ⇔ r²τ = ±R*_u) and rebuilds the end node's shear production
  with it (so the production there is the same second-order mean as at a wall);
* :meth:`ImposedPlanes.impose` takes the energy flux through the plane from the energy
  half cell (r Q = −R*_T, positive into the flow) and replaces the two end rows by the
  Dirichlet rows u = u_plane, ln T = ln T_plane.

The interior rows are those of a full cell, so the solution between two planes given the
u and T of a full-cell solution at two of its nodes (and the mean loading between them)
reproduces that solution on those nodes; and because the plane fluxes are the half-cell
residuals, the fluctuation-energy budget still telescopes to round-off.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.errors import SceneError
from ..physics.boundaries import ImposedPlane
from .fv_ops import nodal_shear_production


def plane_indices(problem) -> list[int]:
    """Which bounding boundaries (0: x = 0, 1: x = H) are imposed planes."""
    return [k for k, w in enumerate(problem.walls) if isinstance(w, ImposedPlane)]


def check_planes(problem) -> None:
    """Reject imposed planes where the 1-D models do not implement them (a SceneError naming
    the plane): in an annulus. (An effect that cannot meet a plane says so itself.)"""
    planes = plane_indices(problem)
    if planes and problem.metric != "planar":
        raise SceneError(f"walls.{problem.wall_names[planes[0]]}.type", "imposed_state",
                         "a wall condition: imposed planes are implemented for the rectilinear channel "
                         "(geometry.type = 'channel'), not an annulus")


class ImposedPlanes:
    """The imposed planes of a model's problem (none, one or two), see the module docstring.

    ``r`` holds the metric factor at the nodes (ones in a channel): the momentum flux at a
    node is r²τ and the heat flux r q, as in :class:`granulex.models.fv1d.FV1DModel`.
    """

    def __init__(self, problem, r):
        self.planes = []  # (k, node, u/U, ln(T/U²))
        for k in plane_indices(problem):
            w = problem.walls[k].fluctuation_velocity / problem.scales["U_m_per_s"]
            self.planes.append((k, (0, -1)[k], float(problem.wall_speeds[k]), 2.0 * math.log(w)))
        self.r_end = (float(r[0]), float(r[-1]))

    def __bool__(self):
        return bool(self.planes)

    # ------------------------------------------------------------------ guesses
    def guess(self, xi, u, T0):
        """A first guess that meets the planes: u linear between the end speeds (no slip at a
        plane) and T the geometric mean of the imposed temperatures."""
        if not self.planes:
            return u, T0
        a, b = u[0], u[-1]
        for k, _, u_plane, _ in self.planes:
            a, b = (u_plane, b) if k == 0 else (a, u_plane)
        if len(self.planes) == 2:
            u = a + (b - a) * xi
        else:  # one plane: shift the wall-driven guess to meet it
            u = u + (a - u[0] if self.planes[0][0] == 0 else b - u[-1])
        return u, float(np.exp(np.mean([lnT for *_, lnT in self.planes])))

    # ------------------------------------------------------------------ residual hooks
    def recover_stress(self, s, R_u):
        """Stress through each plane from its momentum half cell, R_u assembled with zero plane
        stress: row 0 is F_½ − r₀²τ₀ + … and row n is r_H²τ_H − F_{n−½} + …; updates
        ``s.tau_wall``, ``s.stress_ratio`` (τ/P, signed as at a wall) and the shear production."""
        if not self.planes:
            return
        tau, ratio = list(s.tau_wall), list(s.stress_ratio)
        for k, node, *_ in self.planes:
            r2 = self.r_end[k] ** 2
            tau[k] = R_u[..., node] / r2 if k == 0 else -R_u[..., node] / r2
            ratio[k] = (-tau[k] if k == 0 else tau[k]) / s.P[..., node]
        s.tau_wall, s.stress_ratio = tuple(tau), tuple(ratio)
        s.shear_production = nodal_shear_production(s.eta, s.eta_face, s.shear_face, s.tau_wall)

    def impose(self, s, R_u, R_T):
        """Energy flux through each plane from its energy half cell (R_T assembled with zero
        plane flux: r Q = −R*_T at either end, Q > 0 into the flow), stored in ``s.Q_wall``
        and ``s.energy_flux`` (Q/(P√T)); returns R_u, R_T with the plane rows replaced by
        u = u_plane and ln T = ln T_plane."""
        if not self.planes:
            return R_u, R_T
        R_u, R_T = np.array(R_u, copy=True), np.array(R_T, copy=True)
        Q = list(s.Q_wall)
        # Q/(P√T) at both ends (a wall's entry is kept; a state without it gets it from Q)
        flux = list(s.energy_flux if s.energy_flux is not None else
                    (Q_k / (s.P[..., node] * s.w[..., node]) for Q_k, node in zip(s.Q_wall, (0, -1))))
        for k, node, u_plane, lnT_plane in self.planes:
            Q[k] = -R_T[..., node] / self.r_end[k]
            flux[k] = Q[k] / (s.P[..., node] * s.w[..., node])
            R_u[..., node] = s.u[..., node] - u_plane
            R_T[..., node] = np.log(s.T[..., node]) - lnT_plane
        s.Q_wall, s.energy_flux = tuple(Q), tuple(flux)
        return R_u, R_T

    def algebraic_rows(self, mass, nf: int, fields=(0, 1)):
        """Zero the pseudo-transient mass of the Dirichlet rows (u and ln T of a plane node)."""
        if self.planes:
            m = mass.reshape(-1, nf)
            for _, node, *_ in self.planes:
                m[node, list(fields)] = 0.0
        return mass


def wall_ratios(wall, v, w):
    """(S/N, Q/(N√T)) of a bounding boundary at slip v and √T = w: its flux model, or zero for
    an imposed plane, which has none (:class:`ImposedPlanes` recovers the stress and energy
    flux through it from the half cells)."""
    if isinstance(wall, ImposedPlane):
        return 0.0 * v, 0.0 * v
    return wall.stress_ratio(v, w), wall.energy_flux(v, w)

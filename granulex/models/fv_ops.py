"""Finite-volume operators shared by the 1-D models and the imposed planes."""

from __future__ import annotations

import numpy as np


def nodal_shear_production(eta, eta_face, shear_face, tau_wall):
    """Shear production at the nodes: the mean of the two adjacent faces' η γ̇², and at a
    wall node the mean of its face and the wall's τ_w²/η (second order, conservative)."""
    prod_face = eta_face * shear_face**2
    prod = np.empty_like(prod_face, shape=eta.shape)
    prod[..., 1:-1] = 0.5 * (prod_face[..., 1:] + prod_face[..., :-1])
    prod[..., 0] = 0.5 * (tau_wall[0] ** 2 / eta[..., 0] + prod_face[..., 0])
    prod[..., -1] = 0.5 * (tau_wall[1] ** 2 / eta[..., -1] + prod_face[..., -1])
    return prod

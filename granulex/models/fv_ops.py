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


def cubic_interpolation(x_new, x, f):
    """``f`` (nodes ``x`` increasing along its last axis) at ``x_new`` by the cubic through the
    four nearest nodes (one-sided at the ends; error O(h⁴) of f''''), linear with fewer than
    four nodes. A warm start from a coarser grid interpolated so starts Newton a few orders
    of magnitude closer to a smooth solution than linear interpolation does."""
    x, x_new, f = np.asarray(x), np.asarray(x_new), np.asarray(f)
    if x.size < 4:
        return np.interp(x_new, x, f)
    start = np.clip(np.searchsorted(x, x_new) - 2, 0, x.size - 4)
    stencil = start[:, None] + np.arange(4)
    X = x[stencil]
    weights = np.ones_like(X)
    for k in range(4):  # Lagrange basis of the stencil's nodes
        for j in range(4):
            if j != k:
                weights[:, k] *= (x_new - X[:, j]) / (X[:, k] - X[:, j])
    return np.sum(weights * f[..., stencil], axis=-1)

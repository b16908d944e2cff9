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


def cubic_interpolation(x_new, x, f, breaks=()):
    """``f`` (nodes ``x`` increasing along its last axis) at the points ``x_new``: exact at the
    nodes, the cubic through the four nearest nodes between them (one-sided near the ends;
    error O(h⁴) of f⁗), never across the nodes listed in ``breaks`` (indices of nodes on
    kinks, where f is smooth on each side only: each segment between them is interpolated on
    its own); a segment of fewer than four nodes takes the polynomial through all of them. A
    warm start from a coarser grid so interpolated starts Newton a few orders of magnitude
    closer to a smooth solution than linear interpolation does; it also compares solutions on
    grids that do not nest, e.g. with a reference fitted to its kinks."""
    x, x_new, f = np.asarray(x, dtype=float), np.asarray(x_new, dtype=float), np.asarray(f)
    edges = [0, *sorted(int(b) for b in breaks), x.size - 1]
    if len(edges) == 2:
        return _nearest_polynomial(x_new, x, f)
    interval = np.clip(np.searchsorted(x, x_new, side="right") - 1, 0, x.size - 2)  # x_new in [x[j], x[j + 1]]
    segment = np.searchsorted(edges, interval, side="right") - 1
    out = np.empty(f.shape[:-1] + x_new.shape)
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        at = segment == k
        out[..., at] = _nearest_polynomial(x_new[at], x[a:b + 1], f[..., a:b + 1])
    return out


def _nearest_polynomial(x_new, x, f):
    """``f`` at ``x_new`` by the polynomial through the four nodes nearest each point (one-sided
    at the ends), or through all of them where there are fewer."""
    width = min(4, x.size)
    start = np.clip(np.searchsorted(x, x_new) - 2, 0, x.size - width)
    stencil = start[:, None] + np.arange(width)
    X = x[stencil]
    weights = np.ones_like(X)
    for k in range(width):  # Lagrange basis of the stencil's nodes
        for j in range(width):
            if j != k:
                weights[:, k] *= (x_new - X[:, j]) / (X[:, k] - X[:, j])
    return np.sum(weights * f[..., stencil], axis=-1)

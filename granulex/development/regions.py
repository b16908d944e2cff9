"""Where a developing flow is fully developed (issue: "where the cameras go").

A node is fully developed when the streamwise gradients of ν, ū and T are all below a
tolerance: |dψ/dx| ≤ tol · range(ψ) / (L/10), i.e. ψ changes by less than ``tol`` of its
range along the track over a tenth of the track length L (default tol = 1%). A fully
developed region is a run of such nodes (three at least); for each, its extent and the
means of ν, √T, ū (and ū_g with a gas) over it.
"""

from __future__ import annotations

import numpy as np

MIN_NODES = 3
#: the range of a field is at least this fraction of its mean magnitude (a uniform state is
#: fully developed everywhere, not judged on round-off)
RANGE_FLOOR = 1e-6


def node_gradient(x, f, period: float | None):
    """df/dx at the nodes x (second order on a non-uniform grid; one-sided at open ends)."""
    if period is not None:
        xl, xr = np.roll(x, 1), np.roll(x, -1)
        hl, hr = (x - xl) % period, (xr - x) % period
        fl, fr = np.roll(f, 1), np.roll(f, -1)
        return (hl**2 * (fr - f) + hr**2 * (f - fl)) / (hl * hr * (hl + hr))
    return np.gradient(f, x, edge_order=2)


def fully_developed_mask(x, fields: dict, length: float, tol: float, period: float | None):
    """Nodes where every field of ``fields`` (ν, ū, T) is fully developed."""
    ok = np.ones(len(x), dtype=bool)
    for f in fields.values():
        span = max(float(np.ptp(f)), RANGE_FLOOR * float(np.mean(np.abs(f))), 1e-300)
        ok &= np.abs(node_gradient(x, f, period)) <= tol * span / (0.1 * length)
    return ok


def _runs(mask, periodic: bool) -> list[tuple[int, int]]:
    """(first, last) node indices of the runs of True (a run may wrap around a periodic track)."""
    n = len(mask)
    if mask.all():
        return [(0, n - 1)]
    idx = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    runs = [(int(a), int(b) - 1) for a, b in zip(idx[::2], idx[1::2])]
    if periodic and len(runs) > 1 and runs[0][0] == 0 and runs[-1][1] == n - 1:
        (a, _), (_, b) = runs[-1], runs[0]
        runs = [(a, b + n)] + runs[1:-1]  # joined across the origin: indices beyond n wrap
    return runs


def fully_developed_nodes(x, profiles: dict, length: float, tol: float, period: float | None):
    """The nodes that lie in a fully developed region (a run of ``MIN_NODES`` or more)."""
    mask = fully_developed_mask(x, {k: profiles[k] for k in ("nu", "u", "T")}, length, tol, period)
    keep = np.zeros(len(x), dtype=bool)
    for a, b in _runs(mask, period is not None):
        if b - a + 1 >= MIN_NODES:
            keep[np.arange(a, b + 1) % len(x)] = True
    return keep


def fully_developed_regions(x, profiles: dict, length: float, tol: float, period: float | None,
                            region_of_node=None, region_names=()) -> list[dict]:
    """The fully developed regions of a solution: x at the nodes (σ), ``profiles`` with at
    least "nu", "u", "T" (and "w", "u_g" for the means), the track length L, the tolerance,
    ``period`` (None for an open section) and, optionally, the region index of each node.
    Each region: start and end as x/L, its length L_FD/L, the means over it and the
    track regions it lies in."""
    mask = fully_developed_mask(x, {k: profiles[k] for k in ("nu", "u", "T")}, length, tol, period)
    n = len(x)
    out = []
    for a, b in _runs(mask, period is not None):
        if b - a + 1 < MIN_NODES:
            continue
        idx = np.arange(a, b + 1) % n
        xs = x[a] + np.concatenate([[0.0], np.cumsum((np.diff(x[idx]) % period) if period else np.diff(x[idx]))])
        if period is not None and len(idx) == n:  # the whole closed track
            idx, xs = np.append(idx, idx[0]), np.append(xs, x[a] + period)
        span = xs[-1] - xs[0]

        def mean(f):
            return float(np.trapezoid(f[idx], xs) / span) if span > 0 else float(f[idx][0])

        end = xs[-1] % period if period is not None and span < period else xs[-1]
        row = {"start_x_over_L": float(x[a] / length), "end_x_over_L": float(end / length),
               "length_over_L": float(span / length), "nodes": int(min(b - a + 1, n)),
               "nu_FD": mean(profiles["nu"]), "sqrtT_FD_over_U": mean(profiles["w"]),
               "u_FD_over_U": mean(profiles["u"])}
        if "u_g" in profiles:
            row["u_g_FD_over_U"] = mean(profiles["u_g"])
        if region_of_node is not None:
            row["regions"] = sorted({region_names[k] for k in np.asarray(region_of_node)[idx]})
        out.append(row)
    return out

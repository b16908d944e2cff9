"""Richardson estimates of the discretisation error, and Richardson-extrapolated solutions.

The default scheme is second order: on a grid twice as fine the error falls by 4, so the
difference of two solutions estimates the error of the finer (:func:`richardson`), and
(4 f_h − f_2h)/3 — the extrapolation — removes the leading h² term (:func:`extrapolate`). The
error of an extrapolated solution is estimated from a third grid (:func:`extrapolation_error`).

Grids are uniform and nested: the nodes of the coarse grid are every other node of the fine
one along each axis (``model.common_nodes``); a closed 1-D track (periodic, n nodes for n
intervals) wraps around.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

SCHEME_ORDER = 2.0
#: the divisor of the difference of two extrapolated solutions that estimates the error of the
#: finer one: 2³ − 1, i.e. at least third order assumed of the extrapolation, whose observed
#: order on the bundled smooth scenes is 3.5-4 (2⁴ − 1 = 15 underestimated their true error by
#: up to 1.8×; docs/accuracy.md)
EXTRAPOLATED_DIVISOR = 7.0
#: the same on grids with a node on each kink (granulex.solvers.driver.fit_kinks): 2² − 1, i.e.
#: only second order assumed of the extrapolation's remainder — its observed order there is
#: 3-3.5 once every kink has its node, but /7 underestimated the true error of the Fig. 3.5
#: annulus by up to 1.6× on coarse grids (n = 64), where its segments are one interval long
FITTED_DIVISOR = 3.0


def richardson(fine: tuple, coarse: tuple, order: float = SCHEME_ORDER) -> dict:
    """Error estimate of the fine solution from a grid twice as coarse:
    max |f_h − f_2h| / (2^p − 1) at the common nodes, per field."""
    mf, zf = fine
    mc, zc = coarse
    ff, fc = mf.fields(zf), mc.fields(zc)
    return {k: float(np.max(np.abs(mf.common_nodes(ff[k]) - fc[k])) / (2.0**order - 1.0)) for k in ff}


def every_other(a):
    """The entries of a nodal array at the nodes of the grid twice as coarse (all axes)."""
    return a[(slice(None, None, 2),) * np.ndim(a)]


def periodic(fine, coarse) -> bool:
    """Whether ``fine`` and ``coarse`` are the nodes of two nested grids over a closed 1-D
    track (n nodes for n intervals)."""
    fine, coarse = np.shape(fine), np.shape(coarse)
    return len(fine) == len(coarse) == 1 and fine[0] == 2 * coarse[0]


def nested(fine, coarse) -> bool:
    """Whether ``coarse`` has the shape of the nodes of a grid twice as coarse as ``fine``'s
    (or, in 1-D, of a periodic one)."""
    if periodic(fine, coarse):
        return True
    fine, coarse = np.shape(fine), np.shape(coarse)
    return len(fine) == len(coarse) > 0 and all(f == 2 * (c - 1) + 1 for f, c in zip(fine, coarse))


def _midpoints(a):
    """Values half-way between the entries of ``a`` along axis 0 by cubic interpolation (the
    four nearest entries; one-sided at the ends), or linear with fewer than four entries."""
    if a.shape[0] < 4:
        return 0.5 * (a[1:] + a[:-1])
    mid = np.empty((a.shape[0] - 1,) + a.shape[1:])
    mid[1:-1] = (-a[:-3] + 9.0 * a[1:-2] + 9.0 * a[2:-1] - a[3:]) / 16.0
    mid[0] = (5.0 * a[0] + 15.0 * a[1] - 5.0 * a[2] + a[3]) / 16.0
    mid[-1] = (5.0 * a[-1] + 15.0 * a[-2] - 5.0 * a[-3] + a[-4]) / 16.0
    return mid


def upsample(c, periodic: bool = False):
    """A nodal array of the coarse grid interpolated to the nodes of the fine grid: the common
    nodes kept, the midpoints by cubic interpolation along each axis in turn (error O(h⁴) of
    the array's fourth derivative). ``periodic``: a 1-D array over a closed track (its last
    node's neighbour is the first), whose midpoints wrap around."""
    out = np.asarray(c, dtype=float)
    if periodic:
        new = np.empty(2 * out.shape[0])
        new[::2] = out
        new[1::2] = (-np.roll(out, 1) + 9.0 * out + 9.0 * np.roll(out, -1) - np.roll(out, -2)) / 16.0
        return new
    for axis in range(out.ndim):
        a = np.moveaxis(out, axis, 0) if out.ndim > 1 else out
        new = np.empty((2 * a.shape[0] - 1,) + a.shape[1:])
        new[::2] = a
        new[1::2] = _midpoints(a)
        out = np.moveaxis(new, 0, axis) if out.ndim > 1 else new
    return out


def extrapolate_array(fine, coarse, order: float = SCHEME_ORDER, breaks=(), through=None):
    """f_h + (f_h − f_2h)/(2^p − 1) at every node of the fine grid: at the common nodes, and with
    the correction (an O(h²) smooth function) interpolated between them (:func:`upsample`) —
    in 1-D, separately on each side of the coarse grid's nodes ``breaks`` (the kinks a grid is
    fitted to, where the correction is smooth only on each side). ``through`` = (g, g⁻¹): at
    the nodes ``breaks``, a field with a jump in slope there (ν at g₀'s kink) is extrapolated
    as g⁻¹ of the extrapolation of g(f), g smooth across the kink (P/(ρ_sT)(ν)): its two
    grids' values may lie on the two branches."""
    fine, coarse = np.asarray(fine, dtype=float), np.asarray(coarse, dtype=float)
    correction = (every_other(fine) - coarse) / (2.0**order - 1.0)
    if not breaks:
        return fine + upsample(correction, periodic(fine, coarse))
    out = upsample(correction)
    index, nodes, weights = _open_stencils(len(correction), tuple(int(b) for b in breaks))
    out[index] = np.sum(weights * correction[nodes], axis=1)
    out = fine + out
    if through is not None:
        g, inverse = through
        at = np.asarray(breaks, dtype=int)
        smooth_fine, smooth_coarse = g(fine[2 * at]), g(coarse[at])
        out[2 * at] = inverse(smooth_fine + (smooth_fine - smooth_coarse) / (2.0**order - 1.0))
    return out


@lru_cache(maxsize=256)
def _open_stencils(size: int, breaks: tuple) -> tuple:
    """Where the correction of a 1-D array of ``size`` coarse nodes is interpolated without
    crossing or touching its ``breaks`` (coarse nodes on kinks): (indices of the upsampled
    array, coarse nodes (k × 4), Lagrange weights (k × 4)).

    The cubic midpoint stencils of :func:`upsample` that reach a break are replaced by the
    four nearest nodes of the midpoint's own segment, the break itself left out: at a node
    on a kink a field such as ν (which has a jump in slope there) takes the branch of its own
    discrete value, which may be the other side's, so the correction there is the limit from
    one side only. A segment with fewer than four other nodes is interpolated within itself,
    its ends included (there the one-sided limit is the lesser error)."""
    def stencil(i):  # the coarse nodes upsample's midpoint i + ½ uses
        lo = min(max(i - 1, 0), size - 4) if size >= 4 else 0
        return range(lo, min(lo + 4, size)) if size >= 4 else (i, i + 1)

    edges = [0, *breaks, size - 1]
    index, nodes, weights = [], [], []
    for a, b in zip(edges[:-1], edges[1:]):
        bad = {a} if a > 0 else set()
        bad |= {b} if b < size - 1 else set()
        inner = np.array([k for k in range(a, b + 1) if k not in bad])
        if len(inner) < 4:  # too short to do without its ends: upsample within the segment, ends included
            bad, inner = set(), np.arange(a, b + 1)
        for i in sorted({a, a + 1, b - 2, b - 1} & set(range(a, b))):
            if all(a <= k <= b and k not in bad for k in stencil(i)):
                continue
            t = i + 0.5
            near = np.sort(inner[np.argsort(np.abs(inner - t), kind="stable")[:4]])
            w = np.array([np.prod([(t - q) / (p - q) for q in near if q != p]) for p in near])
            index.append(2 * i + 1)
            nodes.append(np.pad(near, (0, 4 - len(near)), constant_values=near[0]))
            weights.append(np.pad(w, (0, 4 - len(near))))
    return (np.array(index, dtype=int), np.array(nodes, dtype=int).reshape(-1, 4),
            np.array(weights, dtype=float).reshape(-1, 4))


def extrapolate(fine: tuple, coarse: tuple) -> dict:
    """The Richardson-extrapolated fields (u, √T, ν, ...) of the fine solution, at its nodes."""
    (mf, zf), (mc, zc) = fine, coarse
    ff, fc = mf.fields(zf), mc.fields(zc)
    through = mf.kinked_fields() if mc.fitted_nodes else {}
    return {k: extrapolate_array(ff[k], fc[k], breaks=mc.fitted_nodes, through=through.get(k)) for k in ff}


def extrapolation_error(finest: tuple, middle: tuple, coarsest: tuple, kinks=(), fitted: bool = False
                        ) -> tuple[dict, str]:
    """Error estimate of the extrapolation of ``finest`` with ``middle`` from that of ``middle``
    with ``coarsest``: max |E_h − E_2h| / 7 at the common nodes, per field — or, where the
    solution crosses a kink of its closures or walls (``kinks``, from ``model.kinks``) between
    nodes, which leaves the extrapolation's error erratic in h, the undivided difference
    |E_h − E_2h|. On grids ``fitted`` with a node on each kink the error expands in powers of
    h again, but the kinks' nodes add odd powers and short segments keep it from its
    asymptotic order for longer: the divisor is FITTED_DIVISOR. Returns (estimate by field,
    how it was made)."""
    fine, coarse = extrapolate(finest, middle), extrapolate(middle, coarsest)
    erratic = bool(kinks) and not fitted
    divisor = 1.0 if erratic else FITTED_DIVISOR if kinks else EXTRAPOLATED_DIVISOR
    est = {k: float(np.max(np.abs(every_other(fine[k]) - coarse[k])) / divisor) for k in fine}
    how = ("Richardson extrapolation of the two finest grids"
           + (f" on grids with a node on each kink ({'; '.join(kinks)})" if kinks and fitted else "")
           + "; error estimated from the third "
           + (f"as the undivided difference of the two extrapolations (the solution crosses a kink: {'; '.join(kinks)})"
              if erratic else f"as the difference of the two extrapolations / {divisor:g}"))
    return est, how

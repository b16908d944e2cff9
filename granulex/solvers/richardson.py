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

import numpy as np

SCHEME_ORDER = 2.0
#: the divisor of the difference of two extrapolated solutions that estimates the error of the
#: finer one: 2³ − 1, i.e. at least third order assumed of the extrapolation, whose observed
#: order on the bundled smooth scenes is 3.5-4 (2⁴ − 1 = 15 underestimated their true error by
#: up to 1.8×; docs/accuracy.md)
EXTRAPOLATED_DIVISOR = 7.0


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


def extrapolate_array(fine, coarse, order: float = SCHEME_ORDER):
    """f_h + (f_h − f_2h)/(2^p − 1) at every node of the fine grid: at the common nodes, and with
    the correction (an O(h²) smooth function) interpolated between them (:func:`upsample`)."""
    fine, coarse = np.asarray(fine, dtype=float), np.asarray(coarse, dtype=float)
    return fine + upsample((every_other(fine) - coarse) / (2.0**order - 1.0), periodic(fine, coarse))


def extrapolate(fine: tuple, coarse: tuple) -> dict:
    """The Richardson-extrapolated fields (u, √T, ν, ...) of the fine solution, at its nodes."""
    (mf, zf), (mc, zc) = fine, coarse
    ff, fc = mf.fields(zf), mc.fields(zc)
    return {k: extrapolate_array(ff[k], fc[k]) for k in ff}


def extrapolation_error(finest: tuple, middle: tuple, coarsest: tuple, kinks=()) -> tuple[dict, str]:
    """Error estimate of the extrapolation of ``finest`` with ``middle`` from that of ``middle``
    with ``coarsest``: max |E_h − E_2h| / 7 at the common nodes, per field — or, where the
    solution crosses a kink of its closures or walls (``kinks``, from ``model.kinks``), which
    leaves the extrapolation's error erratic in h, the undivided difference |E_h − E_2h|.
    Returns (estimate by field, how it was made)."""
    fine, coarse = extrapolate(finest, middle), extrapolate(middle, coarsest)
    divisor = 1.0 if kinks else EXTRAPOLATED_DIVISOR
    est = {k: float(np.max(np.abs(every_other(fine[k]) - coarse[k])) / divisor) for k in fine}
    how = ("Richardson extrapolation of the two finest grids; error estimated from the third "
           + (f"as the undivided difference of the two extrapolations (the solution crosses a kink: {'; '.join(kinks)})"
              if kinks else f"as the difference of the two extrapolations / {EXTRAPOLATED_DIVISOR:g}"))
    return est, how

"""Richardson estimate of the discretisation error from two grids."""

from __future__ import annotations

import numpy as np


def richardson(fine: tuple, coarse: tuple, order: float = 2.0) -> dict:
    """Error estimate of the fine solution from a grid twice as coarse:
    max |f_h − f_2h| / (2^p − 1) at the common nodes, per field."""
    mf, zf = fine
    mc, zc = coarse
    ff, fc = mf.fields(zf), mc.fields(zc)
    return {k: float(np.max(np.abs(mf.common_nodes(ff[k]) - fc[k])) / (2.0**order - 1.0)) for k in ff}

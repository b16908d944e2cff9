"""Complex-step-safe elementary functions (layer core).

The Newton Jacobian is computed by complex-step differentiation (exact to round-off, no
subtractive cancellation), so every function on the residual path must treat the imaginary
part as an infinitesimal perturbation: branches are chosen on the real part.
"""

from __future__ import annotations

import numpy as np

COMPLEX_STEP = 1e-30  # the imaginary step of every complex-step derivative


def cwhere(cond, a, b):
    return np.where(np.real(cond) if np.iscomplexobj(cond) else cond, a, b)


def csign(x):
    return np.where(np.real(x) < 0, -1.0, 1.0)


def cabs(x):
    return np.where(np.real(x) < 0, -x, x)


def cmin(a, b):
    return np.where(np.real(a) <= np.real(b), a, b)


def cmax(a, b):
    return np.where(np.real(a) >= np.real(b), a, b)


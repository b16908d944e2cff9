"""The likely cause of a failed solve, read off the last iterate."""

from __future__ import annotations

import numpy as np

FALLBACK_HINT = "Newton stalled; continuation did not reach the scene"
#: T/U² (U: the fastest wall) below which a failed iterate's temperature has collapsed everywhere
COLLAPSE = 1e-6


def diagnose(model, z) -> str:
    """The likely cause of a failure, from the last iterate."""
    try:
        s = model.state(z)
        specific = model.diagnosis(z)  # what only the model can name
    except Exception:  # diagnosing must never mask the original error
        return ""
    nu = np.real(s.nu).ravel()
    j = int(np.argmax(nu))
    if nu[j] > 0.95 * model.nu_max:
        return (f"a layer near ν_c formed at {model.locate(j)} (ν = {nu[j]:.3f}): "
                "the collisional theory does not apply")
    T = np.real(s.T).ravel()
    drive = max(abs(v) for v in getattr(model.problem, "wall_speeds", (1.0,))) or 1.0
    if np.max(T) < COLLAPSE * drive**2:
        return (f"the granular temperature collapses everywhere (√T/U ≤ {np.sqrt(np.max(T)) / drive:.1e}): the walls "
                f"supply too little fluctuation energy to keep the grains agitated against their dissipation "
                f"(e_eff = {model.problem.e_eff:.3g}), so there is no sheared steady state on this branch")
    k = int(np.argmin(T))
    if T[k] < 1e-3 * np.max(T):
        return (f"the granular temperature collapses at {model.locate(k)} (T_min/T_max = {T[k] / np.max(T):.1e}): "
                "the walls and the shear supply too little fluctuation energy there")
    return specific or FALLBACK_HINT


def best_hint(model, *iterates) -> str:
    """The most specific diagnosis among several failed iterates."""
    hints = [diagnose(model, z) for z in iterates if z is not None]
    specific = [h for h in hints if h and h != FALLBACK_HINT]
    return specific[0] if specific else (hints[0] if hints else FALLBACK_HINT)

"""The two species of a binary mixture, read from a scene's [species] tables (thesis §3.2)."""

from __future__ import annotations

from ..core import units
from ..core.errors import MISSING, SceneError
from ..core.tables import check_keys, require
from ..physics.phases import SolidPhase

SPECIES = ("A", "B")
PAIR_PROPERTIES = {"restitution": (0.0, 1.0, True, "a coefficient of restitution"),
                   "friction": (0.0, None, False, "a friction coefficient"),
                   "tangential_restitution": (-1.0, 1.0, False, "a tangential restitution")}
SPECIES_KEYS = ("diameter", "density", "restitution", "friction", "tangential_restitution", "number_fraction")


def pair_number(field, value, key):
    """An impact property (restitution, friction, tangential restitution) in its range."""
    lo, hi, lo_open, what = PAIR_PROPERTIES[key]
    return units.number(field, value, low=lo, high=hi, low_open=lo_open, what=what)


def species_from_table(t: dict):
    """[species.A], [species.B] and the optional cross-impact table [species.AB]:
    returns ({"A": SolidPhase, "B": SolidPhase}, n̄_A/n̄, {property: {"AA", "AB", "BB"}})."""
    check_keys(t, ("A", "B", "AB"), "species")
    phases, fractions = {}, {}
    for i in SPECIES:
        ti = require(t, i, "species")
        prefix = f"species.{i}"
        check_keys(ti, SPECIES_KEYS, prefix)
        phases[i] = SolidPhase.from_table({k: v for k, v in ti.items() if k != "number_fraction"}, prefix)
        if "number_fraction" in ti:
            fractions[i] = units.number(f"{prefix}.number_fraction", ti["number_fraction"], low=0, high=1,
                                        low_open=True, high_open=True, what="a species number fraction n̄_i/n̄")
    if not fractions:
        raise SceneError("species.A.number_fraction", MISSING,
                         "the number fraction n̄_A/n̄ of one species (the other is 1 − it)")
    XA = fractions.get("A", 1.0 - fractions.get("B", 0.0))
    if len(fractions) == 2 and abs(fractions["A"] + fractions["B"] - 1.0) > 1e-9:
        raise SceneError("species.B.number_fraction", fractions["B"],
                         f"1 − species.A.number_fraction = {1.0 - fractions['A']:.6g} (or give only one)")
    cross_t = t.get("AB", {})
    check_keys(cross_t, tuple(PAIR_PROPERTIES), "species.AB")
    pairs = {}
    for key in PAIR_PROPERTIES:
        a, b = getattr(phases["A"], key), getattr(phases["B"], key)
        ab = pair_number(f"species.AB.{key}", cross_t[key], key) if key in cross_t else 0.5 * (a + b)
        pairs[key] = {"AA": a, "AB": ab, "BB": b}
    return phases, XA, pairs


def reference_constituent(phases: dict, XA: float, pairs: dict) -> SolidPhase:
    """The equivalent single constituent of §3.2.2, the mixture's reference phase: diameter
    r_AB = (σ_A + σ_B)/2, mass m_AB/2 (so density ρ_ref = m̄/(π r_AB³/6)); impact properties
    averaged over the pairs with the collision weights X_A², 2X_AX_B, X_B² (used only for its
    e_eff, the reference of the species' dissipation). It sets the scales of a mixture scene."""
    A, B = phases["A"], phases["B"]
    d = 0.5 * (A.diameter + B.diameter)
    m_bar = 0.5 * (A.density * A.diameter**3 + B.density * B.diameter**3)  # × π/6
    weights = {"AA": XA**2, "AB": 2.0 * XA * (1.0 - XA), "BB": (1.0 - XA) ** 2}
    mean = {k: sum(weights[p] * pairs[k][p] for p in weights) for k in pairs}
    return SolidPhase(d, m_bar / d**3, mean["restitution"], mean["friction"], mean["tangential_restitution"])

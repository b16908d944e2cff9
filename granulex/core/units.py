"""The one pint registry of granulex, and conversion of quantities at the API boundary.

Numbers inside granulex are SI floats or dimensionless; pint is used only where a user's
input is read (scene tables, the unit-checked public functions), through :func:`quantity`,
:func:`number`, :func:`parse` and :func:`parse_si`. The registry is built on first use
(about 0.04 s from pint's on-disk cache, 0.25 s without it), so importing granulex does not
pay for it.
"""

from __future__ import annotations

import numbers
import re
from functools import lru_cache

from .errors import SceneError

_EXAMPLES = {
    "[length]": "a length (e.g. '2 mm')",
    "[mass] / [length] ** 3": "a density (e.g. '1.19 g/cm^3')",
    "[length] / [time]": "a velocity (e.g. '0.8 m/s')",
    "[length] / [time] ** 2": "an acceleration (e.g. '9.81 m/s^2')",
}
PRESSURE = "[mass] / [length] / [time] ** 2"
VISCOSITY = "[mass] / [length] / [time]"
DENSITY = "[mass] / [length] ** 3"
MOLAR_MASS = "[mass] / [substance]"
TEMPERATURE = "[temperature]"
LENGTH = "[length]"
GRANULAR_TEMPERATURE = "[length] ** 2 / [time] ** 2"
# what a positive quantity of each dimension looks like, for the messages of parse()
_POSITIVE = {
    PRESSURE: "pressure with its unit (e.g. '1 atm', '101.325 kPa')",
    VISCOSITY: "dynamic viscosity with its unit (e.g. '1.81e-5 Pa*s')",
    DENSITY: "density with its unit (e.g. '1.2 kg/m^3')",
    MOLAR_MASS: "molar mass with its unit (e.g. '28.96 g/mol')",
    TEMPERATURE: "absolute temperature with its unit (e.g. '293 K', '20 degC')",
    LENGTH: "length with its unit (e.g. '1 mm')",
    GRANULAR_TEMPERATURE: "granular temperature with its unit (e.g. '0.01 m^2/s^2')",
}


@lru_cache(maxsize=1)
def registry():
    """The unit registry (built once, on first use). pint parses its definition files into an
    on-disk cache (``cache_folder=":auto:"``, the user's cache directory), which cuts the
    build from ~0.25 s to ~0.04 s after the first run; where that directory cannot be used,
    the registry is built without it."""
    import pint

    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # an unwritable or corrupt cache must never stop a scene from loading
        return pint.UnitRegistry()


def __getattr__(name):  # ``units.ureg`` and ``units.Quantity`` without building the registry at import
    if name == "ureg":
        return registry()
    if name == "Quantity":
        return registry().Quantity
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def quantity(field: str, value, dimension: str, *, positive: bool = False, nonnegative: bool = False):
    """Parse ``value`` (a string such as "2 mm", or a pint Quantity) and check its dimension.

    Returns a pint Quantity in base SI units. Raises :class:`SceneError` naming ``field``.
    """
    expected = _EXAMPLES.get(dimension, f"a quantity of dimension {dimension}")
    if isinstance(value, bool) or value is None:
        raise SceneError(field, value, expected)
    if isinstance(value, numbers.Number):
        raise SceneError(field, value, expected + " with its unit")
    ureg = registry()
    try:
        q = value if isinstance(value, ureg.Quantity) else ureg.Quantity(str(value))
    except Exception:  # pint raises several unrelated types for bad text
        raise SceneError(field, value, expected) from None
    if not isinstance(q, ureg.Quantity) or not q.check(dimension):
        raise SceneError(field, value, expected)
    q = q.to_base_units()
    if positive and not q.magnitude > 0:
        raise SceneError(field, value, f"a positive {expected[2:] if expected.startswith('a ') else expected}")
    if nonnegative and not q.magnitude >= 0:
        raise SceneError(field, value, f"a non-negative {expected[2:] if expected.startswith('a ') else expected}")
    return q


def number(field: str, value, *, low=None, high=None, low_open=False, high_open=False, what="a number"):
    """A plain (dimensionless) number within [low, high] (bounds open where asked)."""
    lo = "(" if low_open else "["
    hi = ")" if high_open else "]"
    rng = f" in {lo}{'-inf' if low is None else low}, {'inf' if high is None else high}{hi}"
    expected = what + (rng if low is not None or high is not None else "")
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        if isinstance(value, str):
            ureg = registry()
            try:
                q = ureg.Quantity(value)
            except Exception:
                raise SceneError(field, value, expected) from None
            if isinstance(q, ureg.Quantity) and q.dimensionless:
                value = float(q.to("dimensionless").magnitude)
            elif isinstance(q, ureg.Quantity):
                raise SceneError(field, value, f"{expected} (a plain number: it takes no unit)")
            else:
                raise SceneError(field, value, expected)
        else:
            raise SceneError(field, value, expected)
    x = float(value)
    if x != x:
        raise SceneError(field, value, expected)
    if low is not None and (x < low or (low_open and x == low)):
        raise SceneError(field, value, expected)
    if high is not None and (x > high or (high_open and x == high)):
        raise SceneError(field, value, expected)
    return x


def parse(field: str, value, dimension: str) -> float:
    """A positive quantity given with its unit (string or pint Quantity) -> SI float.

    Temperatures may use offset units ('20 degC'). Raises SceneError naming ``field``.
    """
    expected = "a positive " + _POSITIVE.get(dimension, f"quantity of dimension {dimension}")
    try:
        q = quantity(field, value, dimension, positive=True)
    except SceneError:
        q = _offset_temperature(value) if dimension == TEMPERATURE else None
        if q is None or not q.magnitude > 0:
            raise SceneError(field, value, expected) from None
    return float(q.magnitude)


def _offset_temperature(value):
    """'20 degC' / '68 degF': pint refuses offset units in parsed expressions."""
    if not isinstance(value, str):
        return None
    m = re.fullmatch(r"\s*([-+]?[0-9.]+(?:[eE][-+]?\d+)?)\s*(\S.*?)\s*", value)
    if not m:
        return None
    try:
        q = registry().Quantity(float(m.group(1)), m.group(2))
    except Exception:
        return None
    if not q.check(TEMPERATURE):
        return None
    return q.to("kelvin")


def parse_si(field: str, value, dimension: str) -> float:
    """Like :func:`parse`, but a bare real number is taken as already in SI units."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        expected = "a positive " + _POSITIVE.get(dimension, f"quantity of dimension {dimension}")
        x = float(value)
        if not x > 0:  # also rejects NaN
            raise SceneError(field, value, expected)
        return x
    return parse(field, value, dimension)


def positive_number(field: str, value, what: str) -> float:
    """A finite real number > 0 given without unit (ratios, counts in closure constructors)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0 < value < float("inf"):
        raise SceneError(field, value, what)  # (NaN fails the comparison too)
    return float(value)


def real_in(field: str, value, lo: float, hi: float, what: str, lo_open: bool = False) -> float:
    """A finite real number in [lo, hi] ((lo, hi] with ``lo_open``), given without unit; ``what``
    is the whole expectation of the message (it states the range itself)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not abs(value) < float("inf"):
        raise SceneError(field, value, what)
    if value < lo or value > hi or (lo_open and value == lo):
        raise SceneError(field, value, what)
    return float(value)

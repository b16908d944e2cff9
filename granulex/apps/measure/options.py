"""Reading the options of the measurement commands: one SceneError naming the option, the
value and what was expected (quantities with their units through granulex.core.units)."""

from __future__ import annotations

import importlib
import numbers

from ...core import units
from ...core.errors import GranulexError, SceneError

EXTRA_MODULES = {"skimage": "scikit-image", "trackpy": "trackpy", "tqdm": "tqdm"}


def require_extra(*modules: str) -> None:
    """The optional 'measure' extra is installed, or one clear error saying how to get it."""
    missing = []
    for name in modules:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(EXTRA_MODULES.get(name, name))
    if missing:
        raise GranulexError(f"this needs {', '.join(missing)} (the optional extra): pip install 'granulex[measure]'")


def quantity(field: str, value, dimension: str, example: str) -> float:
    """A positive quantity with its unit -> SI float, e.g. ``quantity("--frame-rate", "1000/s",
    "1 / [time]", "a frame rate with its unit, e.g. '1000/s' or '1 kHz'")``."""
    try:
        q = units.quantity(field, value, dimension, positive=True)
    except SceneError:
        raise SceneError(field, value, example) from None
    return float(q.magnitude)


def frame_rate(field: str, value) -> float:
    return quantity(field, value, "1 / [time]", "a frame rate with its unit, e.g. '1000/s' or '1 kHz'")


def length(field: str, value) -> float:
    return quantity(field, value, "[length]", "a positive length with its unit, e.g. '0.049 mm'")


def velocity(field: str, value) -> float:
    return quantity(field, value, "[length] / [time]", "a positive speed with its unit, e.g. '0.8 m/s'")


def positive(field: str, value, what: str) -> float:
    """A finite number > 0 given without unit (e.g. L_tr/d, pixels per diameter)."""
    return units.number(field, value, low=0.0, low_open=True, high=float("inf"), high_open=True,
                        what=what)


def nonnegative(field: str, value, what: str) -> float:
    """A finite number ≥ 0 given without unit (noise, blur)."""
    return units.number(field, value, low=0.0, high=float("inf"), high_open=True, what=what)


def fraction(field: str, value, what: str) -> float:
    """A number in (0, 1) (a tolerance, a confidence)."""
    return units.number(field, value, low=0.0, high=1.0, low_open=True, high_open=True, what=what)


def count(field: str, value, what: str, minimum: int = 1) -> int:
    """A whole number ≥ ``minimum`` (given as int or text)."""
    try:
        n = int(value) if isinstance(value, str) else value
    except ValueError:
        raise SceneError(field, value, f"{what}, a whole number ≥ {minimum}") from None
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < minimum:
        raise SceneError(field, value, f"{what}, a whole number ≥ {minimum}")
    return int(n)


def choice(field: str, value, choices) -> str:
    if value not in choices:
        from ...core.tables import suggestion

        raise SceneError(field, value, f"one of {', '.join(choices)}{suggestion(value, choices)}")
    return value

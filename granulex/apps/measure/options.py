"""Reading the options of the measurement commands and the arguments of their functions: one
OptionError naming the option, the value and what was expected (exit code 2 on the command
line); quantities with their units go through granulex.core.units."""

from __future__ import annotations

import importlib
import numbers

from ...core import units
from ...core.errors import OptionError, SceneError

EXTRA_MODULES = {"skimage": "scikit-image", "trackpy": "trackpy"}


class MissingExtraError(OptionError):
    """A command of the optional 'measure' extra run without it: one line saying how to get it."""

    def __init__(self, missing):
        super().__init__("granulex[measure]", ", ".join(missing), "the optional extra installed")
        self.missing = list(missing)

    def __str__(self):
        return f"this needs {', '.join(self.missing)} (the optional extra): pip install 'granulex[measure]'"


def require_extra(*modules: str) -> None:
    """The optional 'measure' extra is installed, or one clear error saying how to get it."""
    missing = []
    for name in modules:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(EXTRA_MODULES.get(name, name))
    if missing:
        raise MissingExtraError(missing)


def _as_option(call, field, value, expected=None):
    """``call()``, with the SceneError of granulex.core.units turned into an OptionError."""
    try:
        return call()
    except SceneError as err:
        raise OptionError(field, value, expected or err.expected) from None


def quantity(field: str, value, dimension: str, example: str) -> float:
    """A positive quantity with its unit -> SI float, e.g. ``quantity("--frame-rate", "1000/s",
    "1 / [time]", "a frame rate with its unit, e.g. '1000/s' or '1 kHz'")``."""
    q = _as_option(lambda: units.quantity(field, value, dimension, positive=True), field, value, example)
    return float(q.magnitude)


def frame_rate(field: str, value) -> float:
    return quantity(field, value, "1 / [time]", "a frame rate with its unit, e.g. '1000/s' or '1 kHz'")


def length(field: str, value) -> float:
    return quantity(field, value, "[length]", "a positive length with its unit, e.g. '0.049 mm'")


def velocity(field: str, value) -> float:
    return quantity(field, value, "[length] / [time]", "a positive speed with its unit, e.g. '0.8 m/s'")


def number(field: str, value, what: str, **bounds) -> float:
    """A plain number (text or number) within ``bounds`` (as granulex.core.units.number)."""
    return _as_option(lambda: units.number(field, value, what=what, **bounds), field, value)


def positive(field: str, value, what: str) -> float:
    """A finite number > 0 given without unit (e.g. L_tr/d, pixels per diameter)."""
    return number(field, value, what, low=0.0, low_open=True, high=float("inf"), high_open=True)


def nonnegative(field: str, value, what: str) -> float:
    """A finite number ≥ 0 given without unit (noise, blur)."""
    return number(field, value, what, low=0.0, high=float("inf"), high_open=True)


def fraction(field: str, value, what: str) -> float:
    """A number in (0, 1) (a tolerance, a confidence)."""
    return number(field, value, what, low=0.0, high=1.0, low_open=True, high_open=True)


def volume_fraction(field: str, value) -> float:
    return number(field, value, "a volume fraction", low=0.0, high=0.64, low_open=True, high_open=True)


def count(field: str, value, what: str, minimum: int = 1) -> int:
    """A whole number ≥ ``minimum`` (given as int or text)."""
    try:
        n = int(value) if isinstance(value, str) else value
    except ValueError:
        raise OptionError(field, value, f"{what}, a whole number ≥ {minimum}") from None
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < minimum:
        raise OptionError(field, value, f"{what}, a whole number ≥ {minimum}")
    return int(n)


def choice(field: str, value, choices) -> str:
    if value not in choices:
        from ...core.tables import suggestion

        raise OptionError(field, value, f"one of {', '.join(choices)}{suggestion(value, choices)}")
    return value


def progress(n: int, desc: str, quiet: bool):
    """range(n), its steps shown by granulex.apps.progress unless ``quiet`` (the command line's
    --quiet silences it as well)."""
    if quiet:
        return range(n)
    from ..progress import steps

    return steps(range(n), desc, label=lambda k: f"frame {k}")

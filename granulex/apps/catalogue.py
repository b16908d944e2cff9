"""What is registered, as ``granulex show`` prints it: every group, closures by the slot they
fill, each with the first sentence of its description; or one item in full."""

from __future__ import annotations

import inspect
import re

import attrs

from ..core import registry
from ..core.errors import OptionError
from ..core.tables import suggestion

WIDTH = 28


def plain(text: str) -> str:
    """A docstring's reStructuredText markup dropped: :class:`~a.b.C` → C, ``x`` → x."""
    text = re.sub(r":\w+:`~?([^`<]+?)(?:\s*<[^>]*>)?`", lambda m: m.group(1).rsplit(".", 1)[-1], text)
    return text.replace("``", "")


ABBREVIATIONS = ("Eq", "Eqs", "Fig", "Figs", "e.g", "i.e", "al", "cf", "vs", "resp")


def first_sentence(cls) -> str:
    """The first sentence of a class's docstring, on one line (never cut inside a sentence)."""
    doc = " ".join(plain(inspect.getdoc(cls) or cls.__name__).split("\n\n")[0].split())
    for m in re.finditer(r"\.(?=\s|$)", doc):
        word = re.findall(r"[\w.]+$", doc[: m.start()])
        if not word or word[0] not in ABBREVIATIONS:
            return doc[: m.end()]
    return doc


def listing() -> str:
    lines = []
    for group in registry.GROUPS:
        lines.append(f"{group}:")
        classes = {name: registry.resolve(group, name) for name in registry.names(group)}
        if group == "granulex.closures":  # by the slot of [closures] each fills
            families = sorted({getattr(cls, "family", "") for cls in classes.values()})
            for family in families:
                lines.append(f"  closures.{family}:")
                lines += [f"    {name:{WIDTH - 2}s} {first_sentence(cls)}" for name, cls in classes.items()
                          if getattr(cls, "family", "") == family]
        else:
            lines += [f"  {name:{WIDTH}s} {first_sentence(cls)}" for name, cls in classes.items()]
    return "\n".join(lines)


def _parameters(cls) -> list[str]:
    if attrs.has(cls):
        return [f"{a.name}" + ("" if a.default is attrs.NOTHING else f" = {a.default!r}") for a in attrs.fields(cls)
                if a.init]
    try:
        sig = inspect.signature(cls)
    except (TypeError, ValueError):
        return []
    return [str(p) for p in sig.parameters.values() if p.name not in ("self", "args", "kwargs")]


def describe(name: str) -> str:
    """Everything a registered item declares: its group, class, family (the [closures] slot),
    reference, validity, parameters and description, for each group that has ``name``."""
    blocks = []
    for group in registry.GROUPS:
        if name not in registry.names(group):
            continue
        cls = registry.resolve(group, name)
        lines = [f"{name} ({group}): {cls.__module__}.{cls.__qualname__}"]
        if getattr(cls, "family", ""):
            lines.append(f"  family: {cls.family} (the slot closures.{cls.family})")
        if getattr(cls, "reference", ""):
            lines.append(f"  reference: {cls.reference}")
        validity = getattr(cls, "validity", None)
        if validity:
            lines.append("  validity: " + ", ".join(f"{k} in [{lo}, {hi}]" for k, (lo, hi) in validity.items()))
        if hasattr(cls, "nu_max") and group == "granulex.closures":
            lines.append(f"  nu_max: {cls.nu_max}")
        parameters = _parameters(cls)
        if parameters:
            lines.append("  parameters: " + ", ".join(parameters))
        if getattr(cls, "keys", ()):  # a wall's or geometry's scene table (strict: nothing else)
            lines.append("  table keys: " + ", ".join(cls.keys))
        lines.append("")
        lines += ["  " + line for line in plain(inspect.getdoc(cls) or "").splitlines()]
        blocks.append("\n".join(lines).rstrip())
    if not blocks:
        known = sorted({n for g in registry.GROUPS for n in registry.names(g)})
        raise OptionError("show", name, f"a registered name (granulex show lists them){suggestion(name, known)}")
    return "\n\n".join(blocks)

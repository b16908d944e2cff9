"""Scene tables: required keys, strict key checks with "did you mean", and dotted-key edits."""

from __future__ import annotations

import copy
import difflib

from .errors import MISSING, SceneError, UnknownKeyError


def require(table: dict, key: str, prefix: str):
    """``table[key]``, or a SceneError naming ``prefix.key`` as a required field."""
    if key not in table:
        raise SceneError(f"{prefix}.{key}", MISSING, "a value (required field)")
    return table[key]


def closest(name: str, known, cutoff: float = 0.6) -> str | None:
    """The closest of ``known`` to ``name``, or None."""
    close = difflib.get_close_matches(str(name), list(known), n=1, cutoff=cutoff)
    return close[0] if close else None


def suggestion(name: str, known, cutoff: float = 0.6) -> str:
    """"; did you mean 'x'?" for the closest of ``known`` to ``name``, or ""."""
    close = closest(name, known, cutoff)
    return f"; did you mean {close!r}?" if close else ""


def check_keys(table, allowed, prefix: str):
    """Every key of ``table`` (which must be a table) is one of ``allowed``; else a SceneError
    naming the first unknown key, the known ones and the closest of them."""
    if not isinstance(table, dict):
        raise SceneError(prefix, table, "a table")
    for key in table:
        if key not in allowed:
            raise UnknownKeyError(f"{prefix}.{key}" if prefix else key, table[key], allowed, closest(key, allowed))


def with_changes(table: dict, set_: dict | None = None, unset=()) -> dict:
    """A copy of a scene table with dotted keys set ("walls.top.velocity" = "1 m/s"; values as
    in a scene file; missing tables are created) and others deleted."""
    out = copy.deepcopy(table)
    for key, value in (set_ or {}).items():
        *path, last = key.split(".")
        t = out
        for part in path:
            t = t.setdefault(part, {})
            if not isinstance(t, dict):
                raise SceneError(key, value, f"a key inside a table ({part!r} is a value)")
        t[last] = copy.deepcopy(value)
    for key in unset:
        *path, last = key.split(".")
        t = out
        for part in path:
            t = t.get(part, {})
        if not isinstance(t, dict) or last not in t:
            raise SceneError(key, MISSING, "a key the scene has (to delete)")
        del t[last]
    return out

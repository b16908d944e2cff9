"""Resolve plug-ins by name (layer core).

In-tree plug-ins and outside packages fill the registry the same way: through entry-point
groups declared in a package's metadata, or at run time with :func:`register`:

* ``granulex.closures`` — correlations (radial distributions, transport, restitution, and
  the closure families of the physics packs);
* ``granulex.walls`` — boundaries (flux walls and imposed planes);
* ``granulex.geometries`` — domains;
* ``granulex.models`` — discrete models;
* ``granulex.effects`` — effects, the pieces of physics a problem calls for;
* ``granulex.continuations`` — solution strategies named by ``solver.continuation``;
* ``granulex.physics`` — physics packs (their scene tables, families, parts and defaults).

Entry points are loaded lazily, the first time a name of that group is asked for, so
importing granulex imports no concrete plug-in.
"""

from __future__ import annotations

import difflib
from importlib.metadata import entry_points

from .errors import UnknownNameError

GROUPS = ("granulex.closures", "granulex.walls", "granulex.geometries", "granulex.models", "granulex.effects",
          "granulex.continuations", "granulex.physics")

_registered: dict[str, dict[str, type]] = {g: {} for g in GROUPS}
_entry_points_loaded: set[str] = set()


_installed = []  # every installed entry point, read once (each read scans every installed distribution)


def _load_entry_points(group: str) -> None:
    if group in _entry_points_loaded:
        return
    _entry_points_loaded.add(group)
    if not _installed:
        _installed.append(entry_points())
    for ep in _installed[0].select(group=group):
        # run-time registrations win over installed ones of the same name
        _registered[group].setdefault(ep.name, ep)


def register(group: str, name: str | None = None):
    """Class decorator: ``@register("granulex.closures", "my_g0")``.

    The class is registered under ``name`` (default: its ``name`` attribute).
    """
    if group not in _registered:
        raise ValueError(f"group = {group!r}: expected one of {', '.join(GROUPS)}")

    def deco(cls):
        key = name or getattr(cls, "name", None)
        if not key:
            raise ValueError(f"{cls.__name__}.name is empty: expected a registry name")
        _registered[group][key] = cls
        return cls

    return deco


def names(group: str) -> list[str]:
    _load_entry_points(group)
    return sorted(_registered[group])


def resolve(group: str, name: str, *, field: str = "name", base: type | None = None) -> type:
    """The class registered as ``name`` in ``group``; ``base`` restricts it to one family."""
    _load_entry_points(group)
    table = _registered[group]
    if name in table:  # the common case: no family to search, no suggestion to make
        try:
            obj = _loaded(table, name)
        except Exception:
            if base is None:
                raise
        else:
            if base is None or (isinstance(obj, type) and issubclass(obj, base)):
                return obj
    candidates = [k for k in table if base is None or _is_family(table, k, base)]
    suggestions = difflib.get_close_matches(str(name), candidates, n=3, cutoff=0.5)
    kind = base.__name__ if base is not None else group.split(".")[1]
    elsewhere = None
    if name in table:  # registered, but of another family: say which slot it fills
        family = getattr(resolve(group, name), "family", "")
        elsewhere = f"a {family} closure: its slot is closures.{family}" if family else None
    raise UnknownNameError(field, name, kind, candidates, suggestions, elsewhere)


def _loaded(table: dict, key: str):
    """The class registered as ``key``, its entry point loaded (once: the class replaces it)."""
    obj = table[key]
    if not isinstance(obj, type):  # an entry point not loaded yet
        obj = obj.load()
        table[key] = obj
    return obj


def _is_family(table: dict, key: str, base: type) -> bool:
    try:  # loading an entry point is needed to know its family
        cls = _loaded(table, key)
    except Exception:
        return False
    return isinstance(cls, type) and issubclass(cls, base)


def load_all(group: str) -> list[type]:
    """Every class registered in ``group``, by name."""
    return [resolve(group, n) for n in names(group)]


def catalogue() -> dict[str, list[tuple[str, str]]]:
    """Every registered plug-in: group -> [(name, one-line description)]."""
    out = {}
    for group in GROUPS:
        rows = []
        for n in names(group):
            cls = resolve(group, n)
            doc = (cls.__doc__ or "").strip().splitlines()
            rows.append((n, doc[0] if doc else cls.__name__))
        out[group] = rows
    return out

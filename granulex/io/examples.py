"""The bundled example scenes (TOML files in the package granulex.examples)."""

from __future__ import annotations

import tomllib
from importlib import resources

from ..core.errors import SceneError
from ..core.tables import suggestion


def example_names() -> list[str]:
    root = resources.files("granulex.examples")
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def example_path(name: str):
    root = resources.files("granulex.examples")
    p = root / f"{name}.toml"
    if not p.is_file():
        names = example_names()
        raise SceneError("scene", name, f"a path to a TOML file or a bundled example ({', '.join(names)})"
                                        f"{suggestion(name, names, cutoff=0.5)}")
    return p


def example_text(name: str) -> str:
    return example_path(name).read_text()


def example_summary(name: str) -> str:
    data = tomllib.loads(example_text(name))
    return str(data.get("title", ""))

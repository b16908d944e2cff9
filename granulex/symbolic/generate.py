"""Write the generated wall kernels into the source tree: ``python -m granulex.symbolic.generate``.

The kernels are checked in (``geometries/_generated/``); tests/unit/test_generated.py
regenerates them and compares byte for byte.
"""

from __future__ import annotations

import sys
from functools import partial
from pathlib import Path

from .bumpy import KERNEL_FILES, generate_bumpy_kernels

TARGETS = {spec.file: partial(generate_bumpy_kernels, geometry) for geometry, spec in KERNEL_FILES.items()}


def generated_dir() -> Path:
    from ..core import registry

    # the plug-in package that uses the kernels, found through the registry
    wall = registry.resolve("granulex.walls", "bumpy_frictionless")
    return Path(sys.modules[wall.__module__].__file__).parent / "_generated"


def main() -> int:
    out = generated_dir()
    out.mkdir(exist_ok=True)
    for name, make in TARGETS.items():
        (out / name).write_text(make())
        print(out / name)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Write the generated kernels into the source tree: ``python -m granulex.symbolic.generate``.

The kernels are checked in: the wall kernels of the bumpy walls (``geometries/_generated/``,
Python) and the node-local kernels of the compiled 1-D model with their table
(``granulex/models/_generated/``, C and Python; compiled when granulex is installed).
tests/unit/test_generated.py regenerates them and compares byte for byte.
"""

from __future__ import annotations

import sys
from functools import partial
from pathlib import Path

from . import fused
from .bumpy import KERNEL_FILES, generate_bumpy_kernels

TARGETS = {spec.file: partial(generate_bumpy_kernels, geometry) for geometry, spec in KERNEL_FILES.items()}
FUSED_TARGETS = {"fv1d_kernels.h": fused.generate_header, "fv1d_tables.py": fused.generate_tables}


def generated_dir() -> Path:
    from ..core import registry

    # the plug-in package that uses the kernels, found through the registry
    wall = registry.resolve("granulex.walls", "bumpy_frictionless")
    return Path(sys.modules[wall.__module__].__file__).parent / "_generated"


def fused_dir() -> Path:
    """granulex/models/_generated (found by path: the side branch imports no model)."""
    return Path(__file__).resolve().parents[1] / "models" / "_generated"


def main() -> int:
    for out, targets in ((generated_dir(), TARGETS), (fused_dir(), FUSED_TARGETS)):
        out.mkdir(exist_ok=True)
        for name, make in targets.items():
            (out / name).write_text(make())
            print(out / name)
    return 0


if __name__ == "__main__":
    sys.exit(main())

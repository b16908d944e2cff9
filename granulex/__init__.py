"""granulex — kinetic-theory predictions of collisional granular flows in bounded geometries.

Typical use::

    import granulex
    scene = granulex.load_scene("rectilinear_fig3_2")   # or a path to a TOML scene
    sol = granulex.solve(scene)
    sol.write("out/")
"""

from pathlib import Path as _Path

# In a source checkout the plug-in packages granulex.closures and granulex.geometries sit
# beside this folder (installed wheels map them inside it, see pyproject.toml). When the
# checkout itself is on sys.path (``python -m pytest`` from the repository root) Python
# finds this folder first, so let it also find those two packages where they are.
_checkout = _Path(__file__).resolve().parent.parent
if (_checkout / "pyproject.toml").is_file() and (_checkout / "closures" / "__init__.py").is_file():
    __path__.append(str(_checkout))

from .base import (Closure, EffectiveRestitution, Geometry, Phase, RadialDistribution, SolidPhase,
                   TransportCoefficients, Wall)
from .errors import ConvergenceError, GranulexError, SceneError, UnknownNameError
from .registry import register
from .scene import Scene, example_names, load_scene
from .solver import solve
from .sweep import sweep
from .units import ureg

__version__ = "0.1.0"

__all__ = [
    "Closure", "ConvergenceError", "EffectiveRestitution", "Geometry", "GranulexError", "Phase",
    "RadialDistribution", "Scene", "SceneError", "SolidPhase", "TransportCoefficients", "UnknownNameError",
    "Wall", "example_names", "load_scene", "register", "solve", "sweep", "ureg",
]

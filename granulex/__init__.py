"""granulex — kinetic-theory predictions of collisional granular flows in bounded geometries.

Typical use::

    import granulex
    scene = granulex.load_scene("rectilinear_fig3_2")   # or a path to a TOML scene
    sol = granulex.solve(scene)
    sol.write("out/")

The names below are loaded on first use, so ``import granulex`` costs almost nothing; the
layers they come from are described in docs/architecture.md.
"""

from importlib import import_module as _import_module
from pathlib import Path as _Path

# In a source checkout the plug-in packages granulex.closures and granulex.geometries sit
# beside this folder (installed wheels map them inside it, see pyproject.toml). When the
# checkout itself is on sys.path (``python -m pytest`` from the repository root) Python
# finds this folder first, so let it also find those two packages where they are.
_checkout = _Path(__file__).resolve().parent.parent
if (_checkout / "pyproject.toml").is_file() and (_checkout / "closures" / "__init__.py").is_file():
    __path__.append(str(_checkout))

__version__ = "0.1.0"

_EXPORTS = {
    "granulex.core.errors": ("ClosureValidityWarning", "ConvergenceError", "GranulexError", "SceneError",
                             "UnknownNameError"),
    "granulex.core.registry": ("register",),
    "granulex.core.units": ("ureg",),
    "granulex.physics.phases": ("Phase", "SolidPhase"),
    "granulex.physics.closures": ("Closure", "EffectiveRestitution", "RadialDistribution", "TransportCoefficients"),
    "granulex.physics.boundaries": ("Boundary", "ImposedPlane", "Wall"),
    "granulex.physics.geometry": ("Geometry",),
    "granulex.physics.effects": ("Effect",),
    "granulex.physics.pack": ("PhysicsPack", "ScenePart"),
    "granulex.physics.problem": ("FlowProblem", "ProblemPart"),
    "granulex.models.base": ("DiscreteModel",),
    "granulex.solvers.continuation": ("Continuation",),
    "granulex.io.scene": ("Scene", "load_scene"),
    "granulex.io.examples": ("example_names",),
    "granulex.io.api": ("solve",),
    "granulex.apps.sweep": ("sweep",),
}
_WHERE = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = sorted(_WHERE)


def __getattr__(name):
    if name not in _WHERE:
        raise AttributeError(f"module 'granulex' has no attribute {name!r}")
    value = getattr(_import_module(_WHERE[name]), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_WHERE))

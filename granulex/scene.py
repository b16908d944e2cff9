"""Scenes: what a user describes, with units. Read from TOML or built in Python.

A scene holds the particles, the geometry, its walls, the flow loading, the closures by
name, effect options and solver options. It is validated on construction: a wrong value
or dimension raises :class:`~granulex.errors.SceneError` naming the field.
The schema is documented in docs/scenes.md.
"""

from __future__ import annotations

import copy

import difflib
import tomllib
from importlib import resources
from pathlib import Path

from attrs import define, field, evolve

from . import registry, units
from .base import (Closure, EffectiveRestitution, Geometry, RadialDistribution, SolidPhase, TransportCoefficients,
                   Wall)
from .errors import MISSING, SceneError, UnknownNameError
from .gas import GasPhase

DEFAULT_CLOSURES = {
    "radial_distribution": "carnahan_starling_torquato",
    "transport": "jenkins_richman",
    "effective_restitution": "jenkins_zhang",
}
CLOSURE_FAMILIES = {
    "radial_distribution": RadialDistribution,
    "transport": TransportCoefficients,
    "effective_restitution": EffectiveRestitution,
}
# Gas–particle closure families (thesis §4.1), used only by a scene with a [gas] table. Their
# base classes live in the plug-in package, so a name is checked against the family a
# closure declares (Closure.family) rather than by subclass.
GAS_CLOSURE_DEFAULTS = {
    "viscous_dissipation": "verberg_koch",
    "drag": "koch_sangani_carman",
    "relative_motion_production": "koch_sangani_production",
    "suspension_viscosity": "happel_brenner",
}
TOP_LEVEL = ("title", "description", "particles", "species", "geometry", "walls", "flow", "gas", "closures",
             "effects", "solver")
GAS_KEYS = ("preset", "viscosity", "density", "pressure", "temperature", "molar_mass", "pressure_gradient")
FLOW_KEYS = ("mean_volume_fraction", "knudsen_number", "body_force", "froude_number", "reference_velocity", "gravity",
             "gravity_number")
# binary mixtures (thesis §3.2; granulex.mixture_model): [species.A], [species.B], [species.AB]
MIXTURE_CLOSURE_KEYS = ("mixture_theory", "mixture_diffusion_terms")
MIXTURE_DEFAULTS = {"mixture_theory": "jenkins_mancini", "mixture_diffusion_terms": 1}
MIXTURE_MODEL = "binary_mixture_1d"
SOLVER_KEYS = ("points", "tolerance", "max_iterations", "rtol", "model", "continuation")


def require(table: dict, key: str, prefix: str):
    if key not in table:
        raise SceneError(f"{prefix}.{key}", MISSING, "a value (required field)")
    return table[key]


def _check_keys(table: dict, allowed, prefix: str):
    if not isinstance(table, dict):
        raise SceneError(prefix, table, "a table")
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, list(allowed), n=1, cutoff=0.6)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise SceneError(f"{prefix}.{key}" if prefix else key, table[key],
                             f"no such field (known: {', '.join(allowed)}){hint}")


@define(frozen=True)
class FlowSpec:
    """Loading and forcing. Exactly one of ``mean_volume_fraction`` and ``knudsen_number``;
    ``body_force`` is the streamwise acceleration f [m/s²] (or give ``froude_number``
    Fr = fσ/U² in the scene file)."""

    mean_volume_fraction: float | None = None
    knudsen_number: float | None = None
    body_force: float = 0.0
    froude_number: float | None = None
    reference_velocity: float | None = None  # U [m/s]; default: the relative speed of the walls
    gravity: float = 0.0  # transverse g [m/s²] towards −y (binary mixtures only, Eq. 3.37)
    gravity_number: float | None = None  # or g r_AB/U² directly


@define(frozen=True)
class SolverOptions:
    points: int = 128
    tolerance: float = 1e-10
    max_iterations: int = 60
    rtol: float | None = None
    model: str = "fully_developed_1d"
    continuation: str = "auto"  # or "stokes": follow the gas scene's branch from St' = 100 (granulex.solver)


@define(frozen=True)
class Scene:
    particles: SolidPhase
    geometry: Geometry
    walls: dict  # name -> Wall (the two bounding walls, then side walls if any)
    wall_velocities: dict  # name -> m/s
    flow: FlowSpec
    closures: dict = field(factory=lambda: dict(DEFAULT_CLOSURES))
    exclude_effects: tuple = ()
    solver: SolverOptions = field(factory=SolverOptions)
    title: str = ""
    source: str = ""
    gas: GasPhase | None = None  # the interstitial gas (None: a dry granular flow)
    gas_pressure_gradient: float = 0.0  # streamwise dP_g/dx [Pa/m]
    mixture: object = None  # a binary mixture (granulex.mixture_model.BinaryMixture); particles is then
    #                         the equivalent single constituent of §3.2.2

    # -------------------------------------------------------------- derived views
    @property
    def bounding_walls(self) -> tuple[Wall, Wall]:
        a, b = self.geometry.wall_names
        return self.walls[a], self.walls[b]

    @property
    def side_walls(self) -> tuple[Wall, ...]:
        return tuple(self.walls[n] for n in self.geometry.side_wall_names if n in self.walls)

    def closure(self, family: str):
        if family == "transport" and self.mixture is not None:
            return self.mixture
        if family in GAS_CLOSURE_DEFAULTS:
            return resolve_gas_closure(family, self.closures.get(family, GAS_CLOSURE_DEFAULTS[family]))()
        cls = registry.resolve("granulex.closures", self.closures[family], field=f"closures.{family}",
                               base=CLOSURE_FAMILIES[family])
        return cls()

    def evolve(self, **changes) -> "Scene":
        return evolve(self, **changes)

    # -------------------------------------------------------------- construction
    @classmethod
    def from_dict(cls, d: dict, source: str = "") -> "Scene":
        _check_keys(d, TOP_LEVEL, "")
        mix = None
        if "species" in d:
            from . import mixture_model  # local: the mixture model imports the framework

            if "particles" in d:
                raise SceneError("particles", d["particles"], "no [particles] table in a mixture scene "
                                                              "(the species are [species.A] and [species.B])")
            phases, XA, pairs = mixture_model.species_from_table(d["species"], _check_keys, require)
            particles = mixture_model.equivalent_phase(phases, XA, pairs)
            mix = (phases, XA, pairs)
        else:
            particles = SolidPhase.from_table(require(d, "particles", "scene"), "particles")
            _check_keys(d["particles"], ("diameter", "density", "restitution", "friction",
                                         "tangential_restitution"), "particles")

        gtable = require(d, "geometry", "scene")
        gtype = require(gtable, "type", "geometry")
        gcls = registry.resolve("granulex.geometries", gtype, field="geometry.type")
        geometry = gcls.from_table({k: v for k, v in gtable.items() if k != "type"}, "geometry")

        wtables = require(d, "walls", "scene")
        expected_walls = list(geometry.wall_names)
        if geometry.depth is not None:
            expected_walls += list(geometry.side_wall_names)
        _check_keys(wtables, expected_walls, "walls")
        walls, velocities = {}, {}
        for name in expected_walls:
            t = require(wtables, name, "walls")
            prefix = f"walls.{name}"
            if not isinstance(t, dict):
                raise SceneError(prefix, t, "a table")
            wtype = require(t, "type", prefix)
            wcls = registry.resolve("granulex.walls", wtype, field=f"{prefix}.type")
            if mix is not None:
                walls[name] = mixture_model.mixture_wall_from_table(wcls, t, prefix, mix[0], mix[1], particles)
            else:
                walls[name] = wcls.from_table(t, prefix, particles)
            is_side = name in geometry.side_wall_names
            if is_side and "velocity" in t:
                raise SceneError(f"{prefix}.velocity", t["velocity"], "no velocity: side walls are at rest")
            velocities[name] = 0.0 if is_side else float(
                units.quantity(f"{prefix}.velocity", t.get("velocity", "0 m/s"), "[length] / [time]").magnitude)
        for name in wtables:
            if name in geometry.side_wall_names and geometry.depth is None:
                raise SceneError(f"walls.{name}", wtables[name], "no side wall: geometry.side_wall_gap is not given")

        flow = _flow_from_table(require(d, "flow", "scene"))
        gas, dpg_dx = _gas_from_table(d["gas"]) if "gas" in d else (None, 0.0)
        closures = dict(DEFAULT_CLOSURES)
        closures.update(GAS_CLOSURE_DEFAULTS)
        ctable = dict(d.get("closures", {}))
        _check_keys(ctable, tuple(DEFAULT_CLOSURES) + tuple(GAS_CLOSURE_DEFAULTS) + MIXTURE_CLOSURE_KEYS, "closures")
        mixture_options = {k: ctable.pop(k) for k in MIXTURE_CLOSURE_KEYS if k in ctable}
        if mix is None and mixture_options:
            key = next(iter(mixture_options))
            raise SceneError(f"closures.{key}", mixture_options[key], "no mixture option: the scene has no [species]")
        closures.update(ctable)
        effects = d.get("effects", {})
        _check_keys(effects, ("exclude",), "effects")
        exclude = effects.get("exclude", [])
        if not isinstance(exclude, list) or not all(isinstance(x, str) for x in exclude):
            raise SceneError("effects.exclude", exclude, "a list of effect names")
        stable = d.get("solver", {})
        _check_keys(stable, SOLVER_KEYS, "solver")
        solver = _solver_from_table(stable)
        mixture = None
        if mix is not None:
            closures, solver, mixture = _mixture_parts(mix, mixture_options, ctable, closures, stable, solver, flow,
                                                       geometry, gas, particles)
        elif flow.gravity or flow.gravity_number:
            raise SceneError("flow.gravity" if flow.gravity else "flow.gravity_number",
                             flow.gravity or flow.gravity_number,
                             "no transverse gravity: it is implemented for binary mixtures ([species]) only")
        elif solver.model == MIXTURE_MODEL:
            raise SceneError("solver.model", solver.model, "a scene with [species.A] and [species.B] tables for "
                                                           "the binary-mixture model")
        scene = cls(particles, geometry, walls, velocities, flow, closures, tuple(exclude), solver,
                    str(d.get("title", "")), source, gas, dpg_dx, mixture)
        for family in CLOSURE_FAMILIES:  # resolve now: a misspelt name fails at construction
            scene.closure(family)
        for family in GAS_CLOSURE_DEFAULTS:  # looked up (not evaluated), with or without a gas
            resolve_gas_closure(family, closures[family])
        return scene

    @classmethod
    def from_file(cls, path) -> "Scene":
        return cls.from_dict(_read_toml(Path(path)), source=str(path))


def _flow_from_table(t: dict) -> FlowSpec:
    _check_keys(t, FLOW_KEYS, "flow")
    has_nu, has_kn = "mean_volume_fraction" in t, "knudsen_number" in t
    if has_nu == has_kn:
        raise SceneError("flow.mean_volume_fraction", t.get("mean_volume_fraction", MISSING),
                         "exactly one of flow.mean_volume_fraction and flow.knudsen_number")
    nu = kn = None
    if has_nu:
        nu = units.number("flow.mean_volume_fraction", t["mean_volume_fraction"], low=0, high=0.64, low_open=True,
                          high_open=True, what="a mean volume fraction")
    else:
        kn = units.number("flow.knudsen_number", t["knudsen_number"], low=0, low_open=True, what="a Knudsen number")
    if "body_force" in t and "froude_number" in t:
        raise SceneError("flow.froude_number", t["froude_number"], "either flow.body_force or flow.froude_number")
    f = 0.0
    if "body_force" in t:
        f = float(units.quantity("flow.body_force", t["body_force"], "[length] / [time] ** 2").magnitude)
    fr = units.number("flow.froude_number", t["froude_number"], what="a Froude number") if "froude_number" in t else None
    uref = None
    if "reference_velocity" in t:
        uref = float(units.quantity("flow.reference_velocity", t["reference_velocity"], "[length] / [time]",
                                    positive=True).magnitude)
    g, g_number = 0.0, None
    if "gravity" in t and "gravity_number" in t:
        raise SceneError("flow.gravity_number", t["gravity_number"], "either flow.gravity or flow.gravity_number")
    if "gravity" in t:
        g = float(units.quantity("flow.gravity", t["gravity"], "[length] / [time] ** 2").magnitude)
    if "gravity_number" in t:
        g_number = units.number("flow.gravity_number", t["gravity_number"], what="a gravity number g r_AB/U²")
    return FlowSpec(nu, kn, f, fr, uref, g, g_number)


def _mixture_parts(mix, options, ctable, closures, stable, solver, flow, geometry, gas, particles):
    """Closures, solver options and the :class:`~granulex.mixture_model.BinaryMixture` of a mixture scene."""
    from . import mixture_model

    phases, XA, pairs = mix
    for family in ("transport", "radial_distribution"):
        if family in ctable:
            raise SceneError(f"closures.{family}", ctable[family],
                             "no single-species closure in a mixture scene (choose closures.mixture_theory; "
                             "the radial distributions are those of Eq. 3.40)")
    closures = dict(closures, radial_distribution="carnahan_starling")  # (3.40) for identical spheres
    if "model" in stable and stable["model"] != MIXTURE_MODEL:
        raise SceneError("solver.model", stable["model"], f"'{MIXTURE_MODEL}' for a scene with [species]")
    solver = evolve(solver, model=MIXTURE_MODEL)
    if gas is not None:
        raise SceneError("gas", "[gas]", "no gas: the binary-mixture model is for dry flows")
    if geometry.metric != "planar" and (flow.gravity or flow.gravity_number):
        key = "gravity" if flow.gravity else "gravity_number"
        raise SceneError(f"flow.{key}", getattr(flow, key),
                         "no transverse gravity in an annulus: the centripetal acceleration u²/r takes the place "
                         "of g in (3.37) and the segregation equation (§3.2.3)")
    if flow.mean_volume_fraction is None:
        raise SceneError("flow.mean_volume_fraction", MISSING, "the total mean volume fraction of the mixture")
    opts = dict(MIXTURE_DEFAULTS, **options)
    terms = opts["mixture_diffusion_terms"]
    if terms not in (1, 2) or isinstance(terms, bool):
        raise SceneError("closures.mixture_diffusion_terms", terms, "1 or 2 (Sonine terms of the diffusion coefficient)")
    theory = mixture_model.mixture_theory(opts["mixture_theory"], phases, XA, pairs, terms)
    restitution = registry.resolve("granulex.closures", closures["effective_restitution"],
                                   field="closures.effective_restitution", base=EffectiveRestitution)()
    e_ref = restitution.e_eff(particles.restitution, particles.friction, particles.tangential_restitution)
    mixture = mixture_model.BinaryMixture(theory, phases, XA, flow.gravity, flow.gravity_number, e_ref)
    closures["mixture_theory"] = opts["mixture_theory"]
    closures["mixture_diffusion_terms"] = terms
    return closures, solver, mixture


def resolve_gas_closure(family: str, name) -> type:
    """The registered closure ``name`` of the gas family ``family`` (checked by ``Closure.family``)."""
    field_name = f"closures.{family}"
    cls = registry.resolve("granulex.closures", name, field=field_name, base=Closure)
    if getattr(cls, "family", None) != family:
        known = [n for n in registry.names("granulex.closures")
                 if getattr(registry.resolve("granulex.closures", n), "family", None) == family]
        close = difflib.get_close_matches(str(name), known, n=3, cutoff=0.5)
        raise UnknownNameError(field_name, name, f"{family} closures", known, close)
    return cls


def _gas_from_table(t) -> tuple[GasPhase, float]:
    """The [gas] table: the gas state (granulex.gas.GasPhase.from_table) and dP_g/dx [Pa/m]."""
    _check_keys(t, GAS_KEYS, "gas")
    dpg_dx = 0.0
    if "pressure_gradient" in t:
        try:
            dpg_dx = float(units.quantity("gas.pressure_gradient", t["pressure_gradient"],
                                          "[mass] / [length] ** 2 / [time] ** 2").magnitude)
        except SceneError:
            raise SceneError("gas.pressure_gradient", t["pressure_gradient"],
                             "a streamwise gas pressure gradient dP_g/dx with its unit (e.g. '-50 Pa/m')") from None
        if dpg_dx != dpg_dx or abs(dpg_dx) == float("inf"):
            raise SceneError("gas.pressure_gradient", t["pressure_gradient"], "a finite pressure gradient")
    gas = GasPhase.from_table({k: v for k, v in t.items() if k != "pressure_gradient"}, "gas")
    return gas, dpg_dx


def _solver_from_table(t: dict) -> SolverOptions:
    opts = SolverOptions()
    kw = {}
    if "points" in t:
        n = t["points"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 8:
            raise SceneError("solver.points", n, "an integer number of grid intervals >= 8")
        kw["points"] = n
    if "tolerance" in t:
        kw["tolerance"] = units.number("solver.tolerance", t["tolerance"], low=0, low_open=True, what="a tolerance")
    if "max_iterations" in t:
        m = t["max_iterations"]
        if isinstance(m, bool) or not isinstance(m, int) or m < 1:
            raise SceneError("solver.max_iterations", m, "a positive integer")
        kw["max_iterations"] = m
    if "rtol" in t:
        kw["rtol"] = units.number("solver.rtol", t["rtol"], low=0, low_open=True, what="a relative tolerance")
    if "model" in t:
        kw["model"] = t["model"]
        registry.resolve("granulex.models", t["model"], field="solver.model")
    if "continuation" in t:
        from .solver import CONTINUATIONS

        if t["continuation"] not in CONTINUATIONS:
            raise SceneError("solver.continuation", t["continuation"], f"one of {', '.join(map(repr, CONTINUATIONS))}")
        kw["continuation"] = t["continuation"]
    return evolve(opts, **kw)


# ------------------------------------------------------------------ bundled examples
def example_names() -> list[str]:
    root = resources.files("granulex.examples")
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def example_path(name: str):
    root = resources.files("granulex.examples")
    p = root / f"{name}.toml"
    if not p.is_file():
        close = difflib.get_close_matches(name, example_names(), n=1, cutoff=0.5)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise SceneError("scene", name, f"a path to a TOML file or a bundled example ({', '.join(example_names())})"
                         f"{hint}")
    return p


def example_text(name: str) -> str:
    return example_path(name).read_text()


def example_summary(name: str) -> str:
    data = tomllib.loads(example_text(name))
    return str(data.get("title", ""))


def _read_toml(path: Path) -> dict:
    try:
        text = path.read_text()
    except OSError as err:
        raise SceneError("scene", str(path), f"a readable TOML file ({err.strerror})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SceneError("scene", str(path), f"valid TOML ({err})") from None


def scene_table(name_or_path) -> tuple[dict, str]:
    """The plain table (what a TOML scene file holds) of a scene file or a bundled example
    by name, and its source label; :func:`with_changes` builds variants of it."""
    p = Path(str(name_or_path))
    if p.suffix == ".toml" or p.exists():
        return _read_toml(p), str(p)
    return tomllib.loads(example_text(str(name_or_path))), f"example:{name_or_path}"


def load_scene(name_or_path) -> Scene:
    """A scene from a file path, or a bundled example by name."""
    table, source = scene_table(name_or_path)
    return Scene.from_dict(table, source=source)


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

"""Scenes: what a user describes, with units. Read from TOML or built in Python.

A scene holds the particles, the geometry, its boundaries, the flow loading, the closures by
name, effect options and solver options, and the parts of the physics packs its tables call
for (e.g. [gas] for the gas pack, [species] for binary mixtures), each read by its pack. It is
validated on construction: a wrong value or dimension raises
:class:`~granulex.core.errors.SceneError` naming the field. The schema is documented in
docs/scenes.md.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from attrs import define, evolve, field

from ..core import registry, units
from ..core.errors import MISSING, OptionError, SceneError
from ..core.tables import check_keys, require
from ..physics import closures as closure_families
from ..physics.boundaries import ImposedPlane, Wall
from ..physics.phases import PARTICLE_KEYS, SolidPhase
from .examples import example_text

BASE_TABLES = ("title", "description", "particles", "geometry", "walls", "flow", "closures", "effects", "solver")
FLOW_KEYS = ("mean_volume_fraction", "knudsen_number", "body_force", "froude_number", "reference_velocity")
SOLVER_KEYS = ("points", "tolerance", "max_iterations", "rtol", "model", "continuation", "extrapolate")
DEFAULT_MODEL = "fully_developed_1d"


def physics_packs() -> list:
    """Every registered physics pack (group ``granulex.physics``), instantiated."""
    return [cls() for cls in registry.load_all("granulex.physics")]


def physics_pack(name: str):
    return registry.resolve("granulex.physics", name, field="physics")()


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


@define(frozen=True)
class SolverOptions:
    points: int = 128
    tolerance: float = 1e-10
    max_iterations: int = 60
    rtol: float | None = None
    model: str = DEFAULT_MODEL
    continuation: str = "auto"  # a registered strategy (granulex.continuations), e.g. the gas pack's "stokes"
    extrapolate: bool = False  # Richardson-extrapolated output (fourth order where smooth), granulex.solvers.richardson


@define(frozen=True)
class Scene:
    """``particles`` is None where a pack's part sets the reference phase (a binary mixture's
    species); ``parts`` maps a physics pack's name to what it read from its tables."""

    particles: SolidPhase | None
    geometry: object
    walls: dict  # name -> Boundary (the two bounding ones, then side walls if any)
    wall_velocities: dict  # name -> m/s
    flow: FlowSpec
    closures: dict = field(factory=lambda: {f: default for f, (_, default) in closure_families.FAMILIES.items()})
    exclude_effects: tuple = ()
    solver: SolverOptions = field(factory=SolverOptions)
    title: str = ""
    source: str = ""
    parts: dict = field(factory=dict)

    # -------------------------------------------------------------- derived views
    @property
    def bounding_walls(self) -> tuple:
        a, b = self.geometry.wall_names
        return self.walls[a], self.walls[b]

    @property
    def side_walls(self) -> tuple:
        return tuple(self.walls[n] for n in self.geometry.side_wall_names if n in self.walls)

    @property
    def reference_phase(self) -> SolidPhase:
        """The phase that sets σ, ρ_s and the restitution of the base flow: the particles, or
        the reference constituent a pack's part defines."""
        if self.particles is not None:
            return self.particles
        for part in self.parts.values():
            if part.reference_phase is not None:
                return part.reference_phase
        raise SceneError("particles", MISSING, "a [particles] table")

    def part(self, name: str):
        """What the physics pack ``name`` read from this scene (a SceneError if it has none)."""
        if name not in self.parts:
            tables = ", ".join(f"[{t}]" for t in physics_pack(name).tables)
            raise SceneError(name, MISSING, f"a {tables} table")
        return self.parts[name]

    def closure_family(self, family: str) -> type:
        """The abstract class of the closure family ``family`` (the base flow's or a pack's)."""
        if family in closure_families.FAMILIES:
            return closure_families.FAMILIES[family][0]
        for name in self.parts:
            families = physics_pack(name).closure_families
            if family in families:
                return families[family][0]
        raise SceneError(f"closures.{family}", MISSING, "a closure family of the scene")

    def closure_class(self, family: str) -> type:
        return closure_families.resolve(family, self.closures[family], self.closure_family(family))

    def closure(self, family: str):
        """An instance of the scene's closure of ``family`` (closures that take no arguments)."""
        return self.closure_class(family)()

    def evolve(self, **changes) -> "Scene":
        return evolve(self, **changes)

    # -------------------------------------------------------------- construction
    @classmethod
    def from_dict(cls, d: dict, source: str = "") -> "Scene":
        if not d:
            raise SceneError("scene", source or d, "a scene table (the file is empty)")
        packs = physics_packs()
        check_keys(d, BASE_TABLES + tuple(t for p in packs for t in p.tables), "")
        active = [p for p in packs if p.active(d)]
        inactive = [p for p in packs if not p.active(d)]
        parts = {p.name: p.parse(d) for p in active}
        particles = None
        if "particles" in d or not any(part.reference_phase is not None for part in parts.values()):
            particles = SolidPhase.from_table(require(d, "particles", "scene"), "particles")
            check_keys(d["particles"], PARTICLE_KEYS, "particles")
        reference = particles if particles is not None else next(
            part.reference_phase for part in parts.values() if part.reference_phase is not None)

        gtable = require(d, "geometry", "scene")
        gtype = require(gtable, "type", "geometry")
        gcls = registry.resolve("granulex.geometries", gtype, field="geometry.type")
        geometry = gcls.from_table({k: v for k, v in gtable.items() if k != "type"}, "geometry")
        walls, velocities = _walls_from_table(require(d, "walls", "scene"), geometry, active, parts, reference)

        loads = any(parts[p.name].loading is not None for p in active)  # then [flow] may be left out
        flow = _flow_from_table(d.get("flow", {}) if loads else require(d, "flow", "scene"), active, inactive, parts)
        closures = _closures_from_table(d.get("closures", {}), active, inactive, parts)
        effects = d.get("effects", {})
        check_keys(effects, ("exclude",), "effects")
        exclude = effects.get("exclude", [])
        if not isinstance(exclude, list) or not all(isinstance(x, str) for x in exclude):
            raise SceneError("effects.exclude", exclude, "a list of effect names")
        stable = d.get("solver", {})
        check_keys(stable, SOLVER_KEYS, "solver")
        solver = _solver_from_table(stable, active)
        scene = cls(particles, geometry, walls, velocities, flow, closures, tuple(exclude), solver,
                    str(d.get("title", "")), source, parts)
        for p in active:
            p.check_scene(scene)
        for family in closures:  # resolve now: a misspelt name fails at construction
            scene.closure_class(family)
        return scene

    @classmethod
    def from_file(cls, path) -> "Scene":
        return cls.from_dict(read_toml(Path(path)), source=str(path))


def _walls_from_table(wtables, geometry, active, parts, reference) -> tuple[dict, dict]:
    """The boundaries by name and their speeds [m/s]; a pack may read a wall its own way."""
    expected = list(geometry.wall_names)
    if geometry.depth is not None:
        expected += list(geometry.side_wall_names)
    check_keys(wtables, expected, "walls")
    walls, velocities = {}, {}
    for name in expected:
        t = require(wtables, name, "walls")
        prefix = f"walls.{name}"
        if not isinstance(t, dict):
            raise SceneError(prefix, t, "a table")
        wtype = require(t, "type", prefix)
        wcls = registry.resolve("granulex.walls", wtype, field=f"{prefix}.type")
        is_side = name in geometry.side_wall_names
        if is_side and not issubclass(wcls, Wall):
            raise SceneError(f"{prefix}.type", wtype, "a flat side wall (a plane of imposed state can only bound the "
                                                      "flow in y)" if issubclass(wcls, ImposedPlane) else
                             "a wall with a flux model")
        wall = next((b for b in (p.boundary(parts[p.name], wcls, t, prefix) for p in active) if b is not None), None)
        walls[name] = wall if wall is not None else wcls.from_table(t, prefix, reference)
        if is_side and "velocity" in t:
            raise SceneError(f"{prefix}.velocity", t["velocity"], "no velocity: side walls are at rest")
        velocities[name] = 0.0 if is_side else float(
            units.quantity(f"{prefix}.velocity", t.get("velocity", "0 m/s"), "[length] / [time]").magnitude)
    for name in wtables:
        if name in geometry.side_wall_names and geometry.depth is None:
            raise SceneError(f"walls.{name}", wtables[name], "no side wall: geometry.side_wall_gap is not given")
    return walls, velocities


def _not_without(key: str, value, pack) -> SceneError:
    """The error for a key that belongs to a physics pack the scene does not call for."""
    tables = " or ".join(f"[{t}]" for t in pack.tables)
    return SceneError(key, value, f"no {key}: it belongs to {pack.title}, and the scene has no {tables} table")


def _flow_from_table(t: dict, active, inactive, parts) -> FlowSpec:
    owners = {k: p for p in inactive for k in p.flow_keys}
    for key in t if isinstance(t, dict) else ():
        if key in owners:
            raise _not_without(f"flow.{key}", t[key], owners[key])
    check_keys(t, FLOW_KEYS + tuple(k for p in active for k in p.flow_keys), "flow")
    has_nu, has_kn = "mean_volume_fraction" in t, "knudsen_number" in t
    loaded_by = next((p for p in active if parts[p.name].loading is not None), None)
    if loaded_by is not None:  # the pack's part sets the loading (e.g. a flow rate)
        if has_nu or has_kn:
            key = "mean_volume_fraction" if has_nu else "knudsen_number"
            raise SceneError(f"flow.{key}", t[key], f"no loading in [flow]: the [{loaded_by.tables[0]}] table sets it")
    elif has_nu == has_kn:
        raise SceneError("flow.mean_volume_fraction", t.get("mean_volume_fraction", MISSING),
                         "exactly one of flow.mean_volume_fraction and flow.knudsen_number")
    nu = kn = None
    if has_nu:
        nu = units.number("flow.mean_volume_fraction", t["mean_volume_fraction"], low=0, high=0.64, low_open=True,
                          high_open=True, what="a mean volume fraction")
    elif has_kn:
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
    return FlowSpec(nu, kn, f, fr, uref)


def _closures_from_table(given, active, inactive, parts) -> dict:
    """Closure names by family: the base flow's and the active packs' defaults, with the
    [closures] table's choices (a pack's options there are the pack's to read); a pack's keys
    need the pack's tables (or those of another active pack that shares the family)."""
    shared = {k for p in active for k in (*p.closure_families, *p.closure_options)}
    owners = {k: p for p in inactive for k in (*p.closure_families, *p.closure_options) if k not in shared}
    for key in given if isinstance(given, dict) else ():
        if key in owners:
            raise _not_without(f"closures.{key}", given[key], owners[key])
    known = (*closure_families.FAMILIES, *(k for p in active for k in (*p.closure_families, *p.closure_options)))
    check_keys(given, known, "closures")
    closures = {f: default for f, (_, default) in closure_families.FAMILIES.items()}
    for p in active:
        closures.update({f: default for f, (_, default) in p.closure_families.items()})
    options = {k for p in active for k in p.closure_options}  # read by their packs' parse
    closures.update({k: v for k, v in given.items() if k not in options})
    for p in active:
        closures = p.closures(parts[p.name], given, closures)
    return closures


def intervals(field: str, n, error=OptionError) -> int:
    """A number of grid intervals: an even integer ≥ 8 (the Richardson estimate solves on half
    of them too); else ``error`` (a SceneError for a scene's field) naming ``field``."""
    if isinstance(n, bool) or not isinstance(n, int) or n < 8 or n % 2:
        raise error(field, n, "an even integer number of grid intervals >= 8 (the error estimate solves on half "
                              "of them too)")
    return n


def _integer(field: str, value, low: int, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise SceneError(field, value, what)
    return value


def _solver_from_table(t: dict, active) -> SolverOptions:
    kw = {}
    if "points" in t:
        kw["points"] = intervals("solver.points", t["points"], SceneError)
    if "tolerance" in t:
        kw["tolerance"] = units.number("solver.tolerance", t["tolerance"], low=0, low_open=True, what="a tolerance")
    if "max_iterations" in t:
        kw["max_iterations"] = _integer("solver.max_iterations", t["max_iterations"], 1, "a positive integer")
    if "rtol" in t:
        kw["rtol"] = units.number("solver.rtol", t["rtol"], low=0, low_open=True, what="a relative tolerance")
    defaults = [p.default_model for p in active if p.default_model]
    model = t.get("model", defaults[0] if defaults else DEFAULT_MODEL)
    model_cls = registry.resolve("granulex.models", model, field="solver.model")
    for p in active:
        if p.models is not None and model not in p.models:
            raise SceneError("solver.model", model, f"{' or '.join(map(repr, p.models))} for a scene with "
                                                    f"[{p.tables[0]}]")
        if model_cls.parts_supported is not None and p.name not in model_cls.parts_supported + model_cls.parts_required:
            raise SceneError(p.tables[0], f"[{p.tables[0]}]", f"no [{p.tables[0]}] table: the model '{model}' does "
                                                              f"not take {p.title}")
    for needed in model_cls.parts_required:
        if needed not in {p.name for p in active}:
            tables = " and ".join(f"[{t}]" for t in physics_pack(needed).tables)
            raise SceneError("solver.model", model, f"a scene with {tables} tables for the model '{model}'")
    kw["model"] = model
    if "extrapolate" in t:
        if not isinstance(t["extrapolate"], bool):
            raise SceneError("solver.extrapolate", t["extrapolate"], "true or false")
        kw["extrapolate"] = t["extrapolate"]
    if "continuation" in t:
        registry.resolve("granulex.continuations", t["continuation"], field="solver.continuation")
        kw["continuation"] = t["continuation"]
    return SolverOptions(**kw)


def read_toml(path: Path) -> dict:
    try:
        text = path.read_text()
    except OSError as err:
        raise SceneError("scene", str(path), f"a readable TOML file ({err.strerror})") from None
    except UnicodeDecodeError:
        raise SceneError("scene", str(path), "a TOML file (it is not text: an image or another binary file?)") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SceneError("scene", str(path), f"valid TOML ({err})") from None


def scene_table(name_or_path) -> tuple[dict, str]:
    """The plain table (what a TOML scene file holds) of a scene file or a bundled example
    by name, and its source label; :func:`granulex.core.tables.with_changes` builds variants."""
    p = Path(str(name_or_path))
    if p.suffix == ".toml" or p.is_file():  # a directory named like an example (its output) is not a scene
        return read_toml(p), str(p)
    return tomllib.loads(example_text(str(name_or_path))), f"example:{name_or_path}"


def load_scene(name_or_path) -> Scene:
    """A scene from a file path, or a bundled example by name."""
    table, source = scene_table(name_or_path)
    return Scene.from_dict(table, source=source)

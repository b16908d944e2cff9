"""The [development] table of a scene: where the streamwise model of Chapter 5 applies.

The table, in SI units (docs/scenes.md, docs/development.md)::

    [development]
    length = "420 mm"                 # a straight section (geometry "channel") only
    flow_rate = 0.12                  # Q* = νū/U, instead of flow.mean_volume_fraction (straight section)
    energy = "full"                   # or "local_balance", "no_normal_stress_work" (the theories of Fig. 5.2)
    half_cell = false                 # race track: solve over the symmetric half of the track
    fully_developed_tolerance = 0.01  # fully developed where |dψ/dx| < tol·range(ψ) per L/10

    [development.entrance]            # and [development.exit]: a straight section's end data
    volume_fraction = 0.4
    fluctuation_velocity = "0.12 m/s" # √T

    [[development.distributors]]      # the axisymmetric cell: each opens a region
    name = "D1"
    angle = "0 deg"
    region = "co-flow"
    froude_number = 0.00083           # or body_force = "...", or "balance" for Eq. (5.28)
    pressure = "101325 Pa"            # with [development.gas]: the gas pressure there, or "D1" (servo)

    [development.gas]                 # §5.4: the gas (GasPhase keys) and its circulation
    preset = "air"
    R_tau_exp = 0.008                 # (5.30), instead of the distributors' pressures
    void_pressure = "..."             # P_ext of (5.32), default (P_D1 + P_D2)/2
    leak_path_length = "15 mm"        # L_l, and the clearance δ_l, of (5.32)
    leak_clearance = "0.2 mm"
    leak_paths = 1
"""

from __future__ import annotations

import math

from attrs import define

from ..core import units
from ..core.errors import MISSING, SceneError
from ..core.tables import check_keys, require
from ..gas.phase import GAS_KEYS, GasPhase
from ..physics.pack import ScenePart

KEYS = ("length", "flow_rate", "energy", "half_cell", "fully_developed_tolerance", "entrance", "exit",
        "distributors", "gas")
END_KEYS = ("volume_fraction", "fluctuation_velocity")
DISTRIBUTOR_KEYS = ("name", "angle", "region", "froude_number", "body_force", "pressure")
GAS_EXTRA_KEYS = ("R_tau_exp", "void_pressure", "leak_path_length", "leak_clearance", "leak_paths")
ENERGY_OPTIONS = ("full", "local_balance", "no_normal_stress_work")
BALANCE = "balance"  # a region's force set by Eq. (5.28)


@define(frozen=True)
class EndState:
    """ν and √T [m/s] at the entrance or exit of a straight section."""

    volume_fraction: float
    fluctuation_velocity: float


@define(frozen=True)
class Distributor:
    """A gas distributor at ``angle`` [rad] that opens the region ``region``, whose streamwise
    force is ``forcing``: ("froude_number", Fr), ("body_force", f [m/s²]), ("balance",) for
    (5.28), or None (no force, or the gas's); ``pressure`` [Pa], the name of the distributor
    whose pressure a servo holds here (D3 of Fig. 5.13), or None."""

    name: str
    angle: float
    region: str
    forcing: tuple | None = None
    pressure: float | str | None = None


@define(frozen=True)
class GasCirculation:
    """The gas of §5.4: its state, the overall pressure gradient R_τ,exp (5.30) if given instead
    of the distributors' pressures, the void pressure P_ext [Pa] of (5.32) (None: the mean of
    the first two distributors') and the leak paths (length L_l, clearance δ_l [m], count)."""

    gas: GasPhase
    R_tau_exp: float | None = None
    void_pressure: float | None = None
    leak_path_length: float | None = None
    leak_clearance: float | None = None
    leak_paths: int = 1

    @property
    def leaks(self) -> bool:
        return self.leak_clearance is not None


@define(frozen=True)
class DevelopmentScene(ScenePart):
    """What the development pack read from a scene (SI units)."""

    length: float | None = None
    flow_rate: float | None = None
    energy: str = "full"
    half_cell: bool = False
    tolerance: float = 0.01
    entrance: EndState | None = None
    exit: EndState | None = None
    distributors: tuple = ()
    gas: GasCirculation | None = None

    @property
    def loading(self) -> float | None:
        """With a flow rate Q* given, the loading is the pack's: nominally the mean of the end
        volume fractions (the section's ν̿ is then an output)."""
        if self.flow_rate is None:
            return None
        return 0.5 * (self.entrance.volume_fraction + self.exit.volume_fraction)


def development_from_table(table: dict) -> DevelopmentScene:
    t = table["development"]
    check_keys(t, KEYS, "development")
    kw = {}
    if "length" in t:
        kw["length"] = float(units.quantity("development.length", t["length"], "[length]", positive=True).magnitude)
    if "flow_rate" in t:
        kw["flow_rate"] = units.number("development.flow_rate", t["flow_rate"], low=0, low_open=True,
                                       what="a dimensionless flow rate Q* = νū/U")
    if "energy" in t:
        if t["energy"] not in ENERGY_OPTIONS:
            raise SceneError("development.energy", t["energy"], f"one of {', '.join(ENERGY_OPTIONS)}")
        kw["energy"] = t["energy"]
    if "half_cell" in t:
        if not isinstance(t["half_cell"], bool):
            raise SceneError("development.half_cell", t["half_cell"], "true or false")
        kw["half_cell"] = t["half_cell"]
    if "fully_developed_tolerance" in t:
        kw["tolerance"] = units.number("development.fully_developed_tolerance", t["fully_developed_tolerance"],
                                       low=0, high=1, low_open=True, what="a fraction of the range per L/10")
    for end in ("entrance", "exit"):
        if end in t:
            kw[end] = _end_state(t[end], f"development.{end}")
    if "flow_rate" in t and not ("entrance" in t and "exit" in t):
        raise SceneError("development.flow_rate", t["flow_rate"], "a straight section's flow rate, with "
                                                                  "[development.entrance] and [development.exit]")
    if "distributors" in t:
        kw["distributors"] = _distributors(t["distributors"])
    if "gas" in t:
        kw["gas"] = _gas(t["gas"], kw.get("distributors", ()))
    return DevelopmentScene(**kw)


def _end_state(t, prefix) -> EndState:
    check_keys(t, END_KEYS, prefix)
    nu = units.number(f"{prefix}.volume_fraction", require(t, "volume_fraction", prefix), low=0, high=0.64,
                      low_open=True, high_open=True, what="a volume fraction")
    w = units.quantity(f"{prefix}.fluctuation_velocity", require(t, "fluctuation_velocity", prefix),
                       "[length] / [time]", positive=True)
    return EndState(nu, float(w.magnitude))


def _distributors(rows) -> tuple:
    prefix = "development.distributors"
    if not isinstance(rows, list) or not rows:
        raise SceneError(prefix, rows, "a list of tables ([[development.distributors]])")
    out, names, regions = [], set(), set()
    for k, row in enumerate(rows):
        where = f"{prefix}[{k}]"
        check_keys(row, DISTRIBUTOR_KEYS, where)
        name = require(row, "name", where)
        region = row.get("region", name)
        for key, value, seen in (("name", name, names), ("region", region, regions)):
            if not isinstance(value, str) or not value:
                raise SceneError(f"{where}.{key}", value, "a non-empty name")
            if value in seen:
                raise SceneError(f"{where}.{key}", value, f"a {key} no other distributor has")
            seen.add(value)
        angle = units.quantity(f"{where}.angle", require(row, "angle", where), "[]")
        angle = float(angle.to("radian").magnitude) % (2.0 * math.pi)
        if "froude_number" in row and "body_force" in row:
            raise SceneError(f"{where}.froude_number", row["froude_number"], "either froude_number or body_force")
        forcing = None
        if "froude_number" in row:
            forcing = (BALANCE,) if row["froude_number"] == BALANCE else (
                "froude_number", units.number(f"{where}.froude_number", row["froude_number"],
                                              what="a Froude number fσ/U² (or \"balance\" for Eq. 5.28)"))
        elif "body_force" in row:
            forcing = (BALANCE,) if row["body_force"] == BALANCE else (
                "body_force", float(units.quantity(f"{where}.body_force", row["body_force"],
                                                   "[length] / [time] ** 2").magnitude))
        pressure = row.get("pressure")
        if pressure is not None and not (isinstance(pressure, str) and pressure in names - {name}):
            try:
                pressure = float(units.parse_si(f"{where}.pressure", pressure, units.PRESSURE))
            except SceneError:
                raise SceneError(f"{where}.pressure", pressure, "a gas pressure (e.g. '101325 Pa') or the name of "
                                                                "an earlier distributor a servo holds it to") from None
        out.append(Distributor(name, angle, region, forcing, pressure))
    balanced = [d for d in out if d.forcing == (BALANCE,)]
    if balanced and (len(balanced) > 1 or not any(d.forcing and d.forcing[0] != BALANCE for d in out)):
        raise SceneError(f"{prefix}.froude_number", BALANCE, "\"balance\" in one region, with a force given in "
                                                             "another (Eq. 5.28 sets one from the other)")
    angles = sorted(d.angle for d in out)
    if any(b - a < 1e-9 for a, b in zip(angles, angles[1:])):
        raise SceneError(f"{prefix}.angle", angles, "distinct distributor angles")
    return tuple(out)


def _gas(t, distributors) -> GasCirculation:
    prefix = "development.gas"
    check_keys(t, GAS_KEYS + GAS_EXTRA_KEYS, prefix)
    gas = GasPhase.from_table({k: v for k, v in t.items() if k in GAS_KEYS}, prefix)
    kw = {}
    if "R_tau_exp" in t:
        kw["R_tau_exp"] = units.number(f"{prefix}.R_tau_exp", t["R_tau_exp"], low=0, low_open=True,
                                       what="a dimensionless overall pressure gradient (5.30)")
    if "void_pressure" in t:
        kw["void_pressure"] = float(units.parse_si(f"{prefix}.void_pressure", t["void_pressure"], units.PRESSURE))
    leak = [k for k in ("leak_path_length", "leak_clearance") if k in t]
    if len(leak) == 1:
        missing = ({"leak_path_length", "leak_clearance"} - set(leak)).pop()
        raise SceneError(f"{prefix}.{missing}", MISSING, "a value: a leak (5.32) needs its path length and clearance")
    for key in leak:
        kw[key] = float(units.quantity(f"{prefix}.{key}", t[key], "[length]", positive=True).magnitude)
    if "leak_paths" in t:
        n = t["leak_paths"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise SceneError(f"{prefix}.leak_paths", n, "a positive integer (the number of leak channels)")
        kw["leak_paths"] = n
    if len(distributors) < 2:
        raise SceneError("development.distributors", len(distributors),
                         "two distributors or more for a gas circulation (injection and withdrawal)")
    given = [d for d in distributors if isinstance(d.pressure, float)]
    servo = [d for d in distributors if isinstance(d.pressure, str)]
    if "R_tau_exp" in kw:
        if given:
            raise SceneError(f"development.distributors.{given[0].name}.pressure", given[0].pressure,
                             "no pressure: gas.R_tau_exp sets those of the first two distributors")
        if any(d.pressure is None for d in distributors[2:]):
            d = next(d for d in distributors[2:] if d.pressure is None)
            raise SceneError(f"development.distributors.{d.name}.pressure", MISSING,
                             "the name of the distributor a servo holds it to (R_tau_exp sets only D1 and D2)")
    elif len(given) + len(servo) != len(distributors):
        d = next(d for d in distributors if d.pressure is None)
        raise SceneError(f"development.distributors.{d.name}.pressure", MISSING,
                         "the gas pressure at the distributor (or give development.gas.R_tau_exp)")
    for d in distributors:
        if d.forcing is not None:
            raise SceneError(f"development.distributors.{d.name}.froude_number", d.forcing[-1],
                             "no body force: with [development.gas] the gas pressure gradient drives the grains")
    return GasCirculation(gas, **kw)


def check_development_scene(scene) -> None:
    """Cross-checks of the [development] table against the geometry and the flow."""
    part = scene.part("development")
    geo = scene.geometry
    track = hasattr(geo, "track_sections")
    straight = geo.metric == "planar"
    what = "a race track" if track else "a straight section" if straight else "an axisymmetric cell"
    if straight:
        for key in ("length", "entrance", "exit"):
            if getattr(part, key) is None:
                raise SceneError(f"development.{key}", MISSING, f"a value: {what} (geometry 'channel') needs its "
                                                                 "length and the state at its entrance and exit")
    else:
        for key in ("length", "entrance", "exit", "flow_rate"):
            if getattr(part, key) is not None:
                raise SceneError(f"development.{key}", getattr(part, key),
                                 f"nothing: {what} is closed, the mean volume fraction sets its flow rate")
    if part.half_cell and not (track and geo.symmetric):
        raise SceneError("development.half_cell", True, "a race track whose second half repeats its first")
    if part.distributors and (straight or track):
        raise SceneError("development.distributors", "[[development.distributors]]",
                         "no distributors: they are placed by angle in an axisymmetric cell (geometry 'annulus')")
    if part.distributors and (scene.flow.body_force or scene.flow.froude_number):
        raise SceneError("flow.body_force", scene.flow.body_force or scene.flow.froude_number,
                         "no uniform body force with distributors: give each region's force there")
    if part.gas is not None and scene.flow.mean_volume_fraction is None:
        raise SceneError("flow.mean_volume_fraction", MISSING, "the cell's mean volume fraction")
    transport = scene.closure("transport")
    try:
        transport.bulk_viscosity(0.3, 0.6)
    except NotImplementedError:
        raise SceneError("closures.transport", transport.name, "a transport closure with a bulk viscosity (3.7): "
                                                               "the developing flow compresses") from None

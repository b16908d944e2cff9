"""The [gas] table of a scene, and gas scenes moved to given groups."""

from __future__ import annotations

from attrs import define, evolve

from ..core import units
from ..core.errors import MISSING, SceneError
from ..core.tables import check_keys
from ..io.convert import problem_from_scene
from ..physics.pack import ScenePart
from .phase import GAS_KEYS, GasPhase

SCENE_KEYS = GAS_KEYS + ("pressure_gradient", "lubrication_cutoff")


@define(frozen=True)
class GasScene(ScenePart):
    """The interstitial gas of a scene, the streamwise gas pressure gradient dP_g/dx [Pa/m]
    and, when given, the lubrication cut-off ε_m that replaces 9.76 λ_g/σ of (4.4)."""

    gas: GasPhase
    pressure_gradient: float = 0.0
    lubrication_cutoff: float | None = None


def gas_from_table(t) -> GasScene:
    """The [gas] table: the gas state (:meth:`GasPhase.from_table`), dP_g/dx [Pa/m] and an
    explicit ε_m (``lubrication_cutoff``, a number in (0, 1))."""
    check_keys(t, SCENE_KEYS, "gas")
    eps_m = t.get("lubrication_cutoff")
    if eps_m is not None:
        eps_m = units.number("gas.lubrication_cutoff", eps_m, low=0, low_open=True, high=1, high_open=True,
                             what="a lubrication cut-off ε_m (the gap of (4.4) in units of σ)")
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
    gas = GasPhase.from_table({k: v for k, v in t.items() if k not in ("pressure_gradient", "lubrication_cutoff")},
                              "gas")
    return GasScene(gas, dpg_dx, eps_m)


def scene_with_groups(scene, St_prime: float | None = None, Re_prime: float | None = None):
    """The gas scene ``scene`` moved to the groups St', Re' of (4.24)-(4.25) by the inputs
    a Lattice-Boltzmann sweep changes (Figs. 4.3, 4.7): with the gas, σ and the channel
    fixed (so ε_m and Y'/σ are kept), Re' = ρ_g σ²U/(4µ_g Y') ∝ U sets the wall speeds and
    St' = ρ_s σ²U/(18µ_g Y') ∝ ρ_s U then sets the particle density."""
    if "gas" not in scene.parts:
        raise SceneError("gas", MISSING, "a [gas] table: St' and Re' are groups of the gas-particle flow")
    for name, value in (("St_prime", St_prime), ("Re_prime", Re_prime)):
        if value is not None and not value > 0:
            raise SceneError(name, value, "a positive number")
    pb = problem_from_scene(scene)
    gas = pb.part("gas")
    speed = Re_prime / gas.Re_prime(pb.H) if Re_prime is not None else 1.0
    density = (St_prime / gas.St_prime(pb.H) if St_prime is not None else 1.0) / speed
    particles = evolve(scene.particles, density=scene.particles.density * density)
    velocities = {name: v * speed for name, v in scene.wall_velocities.items()}
    return scene.evolve(particles=particles, wall_velocities=velocities)

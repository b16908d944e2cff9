"""A scene made dimensionless, once, at the boundary: :func:`problem_from_scene`."""

from __future__ import annotations

import math

from attrs import evolve

from ..core import registry
from ..core.errors import SceneError
from ..physics.closures import FAMILIES
from ..physics.problem import FlowProblem
from .scene import physics_pack


def problem_from_scene(scene) -> FlowProblem:
    """Convert a :class:`~granulex.io.scene.Scene` to dimensionless groups: the base flow in
    σ, U and ρ_s of the scene's reference phase, and each pack's part; checked against the
    scene's model (``solver.model``)."""
    p = scene.reference_phase
    sigma = p.diameter
    geo = scene.geometry
    boundaries = scene.bounding_walls
    H = geo.flow_width(sigma, boundaries)
    names = geo.wall_names
    speeds = [scene.wall_velocities[n] * geo.wall_speed_factor(i, sigma, boundaries) for i, n in enumerate(names)]
    f = scene.flow
    U = f.reference_velocity or abs(speeds[1] - speeds[0])
    if U == 0.0:
        if f.body_force:
            U = math.sqrt(abs(f.body_force) * sigma)
        else:
            raise SceneError(f"walls.{names[1]}.velocity", scene.wall_velocities[names[1]],
                             f"a speed different from walls.{names[0]}.velocity (or a body force or "
                             "flow.reference_velocity): nothing drives the flow")
    Fr = f.froude_number if f.froude_number is not None else f.body_force * sigma / U**2
    closures = {family: scene.closure(family) for family in FAMILIES if family in scene.closures}
    rd = closures["radial_distribution"]
    if f.mean_volume_fraction is not None:
        nu_bar = f.mean_volume_fraction
    elif f.knudsen_number is None:  # a pack's part sets the loading: its nominal ν̄
        nu_bar = next(part.loading for part in scene.parts.values() if part.loading is not None)
    else:
        # λ = σ/(6√π ν) as printed in §3.1.2 ("Flow at Knudsen number of O(1)"), Kn = λ/H
        nu_bar = 1.0 / (6.0 * math.sqrt(math.pi) * f.knudsen_number * H)
    if not 0.0 < nu_bar < rd.nu_max:
        raise SceneError("flow.mean_volume_fraction", nu_bar,
                         f"a mean volume fraction in (0, {rd.nu_max}) for radial distribution '{rd.name}'")
    e_eff = closures["effective_restitution"].e_eff(p.restitution, p.friction, p.tangential_restitution)
    depth = geo.depth
    W = None if depth is None else (depth - sigma) / sigma
    if W is not None and W <= 0:
        raise SceneError("geometry.side_wall_gap", depth, "a gap larger than one sphere diameter")
    r0 = geo.flow_inner_radius(sigma, boundaries) if geo.metric == "cylindrical" else 1.0
    scales = {"sigma_m": sigma, "U_m_per_s": U, "rho_s_kg_per_m3": p.density}
    base = FlowProblem(H, geo.metric, float(r0), W, tuple(boundaries), tuple(names), tuple(s / U for s in speeds),
                       scene.side_walls, nu_bar, Fr, p.restitution, e_eff, closures, (), scales)
    parts = {name: physics_pack(name).to_part(scene, base) for name in scene.parts}
    for part in parts.values():
        scales = {**scales, **part.scales}
    problem = evolve(base, exclude_effects=scene.exclude_effects, scales=scales, parts=parts)
    registry.resolve("granulex.models", scene.solver.model, field="solver.model").check(problem)
    return problem

"""The development part of a problem: the streamwise layout of a track, made dimensionless.

A track is a sequence of **segments** (straight, or a bend of mean flow radius R̄, with
δ = H/R̄), each in a **region**: a stretch whose fully developed profile (5.12)/(5.21)-(5.22)
the parallel profile (5.9) follows, with its own streamwise force. Where the geometry
comes from:

* a channel (geometry "channel"): one open straight section of ``development.length``,
  with the state given at both ends (§5.1);
* an axisymmetric cell (geometry "annulus"): one closed bend of 2π, cut into regions by
  the distributors (§5.2, §5.4);
* a race track (geometry "race_track"): its sections, closed, or half of them when the
  cell is symmetric and ``development.half_cell`` (§5.3).

Lengths are in σ, velocities in U, stresses and gas pressures in ρ_s U².
"""

from __future__ import annotations

import math
from typing import ClassVar

from attrs import define

from ..core.errors import SceneError
from ..gas.families import FAMILIES as GAS_FAMILIES
from ..gas.groups import GasGroups
from ..physics.problem import ProblemPart


@define(frozen=True)
class Segment:
    """A piece of the track: its length (σ), region (index), kind ("straight" or "curve") and,
    for a bend, the mean radius R̄ of the flow (σ)."""

    length: float
    region: int
    kind: str = "straight"
    mean_radius: float | None = None


@define(frozen=True)
class Region:
    """A stretch of one fully developed profile: its name, whether it is a bend (and its
    mean radius), and its streamwise force: ("froude_number", Fr), ("balance",) (Eq. 5.28:
    set from the other regions'), or ("gas", a, b), driven by the gas between distributors a
    and b (indices)."""

    name: str
    kind: str
    mean_radius: float | None
    forcing: tuple


@define(frozen=True)
class GasPart:
    """The gas of §5.4: µ_g/(ρ_s σ U), ρ_g/ρ_s, ε_m (4.4), the four gas closures, the leak
    conductance c of dQ*_g/dx = −c (P_g − P_ext) (5.32) per σ of track (with P in ρ_s U²),
    P_ext, the cross-section area A_c = HW (σ²) that makes Q_g dimensionless, and St, Re, the
    Chapter 4 groups with H the channel height (GasGroups)."""

    groups: GasGroups
    leak_conductance: float
    void_pressure: float
    area: float

    @property
    def mu_g(self):
        return self.groups.mu_g

    @property
    def closures(self) -> dict:
        return self.groups.closures


@define(frozen=True)
class DevelopmentPart(ProblemPart):
    """The streamwise layout and its data (see the module docstring). ``distributors`` are
    (name, x, pressure) with x along the track (σ) and the gas pressure (ρ_s U², relative to
    ``pressure_reference``) or None; ``homotopy`` s ∈ [0, 1] scales what drives the
    development (the forces and gas pressure differences, and the end data's departure from
    ``homotopy_start``), for the continuation the model offers."""

    segments: tuple
    regions: tuple
    periodic: bool
    track_length: float
    flow_rate: float | None
    energy: str
    tolerance: float
    entrance: tuple | None = None  # (ν, T/U²)
    exit: tuple | None = None
    distributors: tuple = ()
    gas: GasPart | None = None
    pressure_reference: float = 0.0  # Pa
    listed_pressures: tuple = ()  # (P_D1, P_D2) relative to the reference, in ρ_s U²
    half_cell: bool = False
    angle_per_length: float | None = None  # dθ/dx (1/R̄) of an axisymmetric cell, for θ outputs
    homotopy: float = 1.0
    homotopy_start: tuple | None = None
    name: ClassVar[str] = "development"

    @property
    def period(self) -> float:
        """The length the model solves over (σ): the track, or its symmetric half."""
        return sum(seg.length for seg in self.segments)

    @property
    def closures(self) -> dict:
        return {} if self.gas is None else dict(self.gas.closures)

    @property
    def scales(self) -> dict:
        return {} if self.gas is None else {"mu_g_Pa_s": self.gas.groups.mu_g_Pa_s,
                                            "rho_g_kg_per_m3": self.gas.groups.rho_g_kg_per_m3}


def development_part(scene, base) -> DevelopmentPart:
    """The dimensionless part of a scene with a [development] table, given the base flow
    problem ``base`` (its H, W, walls, speeds and scales)."""
    part = scene.part("development")
    sigma, U, rho_s = (base.scales[k] for k in ("sigma_m", "U_m_per_s", "rho_s_kg_per_m3"))
    geo = scene.geometry
    kw = dict(periodic=True, flow_rate=part.flow_rate, energy=part.energy, tolerance=part.tolerance,
              half_cell=part.half_cell)

    def froude(forcing):
        if forcing is None:
            return ("froude_number", base.Fr)
        if forcing[0] == "body_force":
            return ("froude_number", forcing[1] * sigma / U**2)
        return forcing

    if hasattr(geo, "track_sections"):  # a race track
        R_bar = base.R_bar
        regions = (Region("straight", "straight", None, froude(None)), Region("bend", "curve", R_bar, froude(None)))
        sections = geo.track_sections()
        if part.half_cell:
            sections = sections[: len(sections) // 2]
        segments = tuple(Segment(length / sigma, 0) if kind == "straight" else Segment(length * R_bar, 1, "curve", R_bar)
                         for kind, length in sections)
        kw["track_length"] = sum(s.length for s in segments) * (2 if part.half_cell else 1)
    elif geo.metric == "planar":  # a straight section
        regions = (Region("section", "straight", None, froude(None)),)
        segments = (Segment(part.length / sigma, 0),)
        kw.update(periodic=False, track_length=part.length / sigma)
        kw["entrance"], kw["exit"] = (_end(scene, base, end) for end in (part.entrance, part.exit))
    else:  # an axisymmetric cell
        R_bar = base.R_bar
        kw["track_length"] = 2.0 * math.pi * R_bar
        kw["angle_per_length"] = 1.0 / R_bar
        segments, regions, distributors = _cell(part, R_bar, froude)
        kw["distributors"] = distributors
        if part.gas is not None:
            gas, reference, kw["distributors"], kw["listed_pressures"] = _gas(scene, base, part, distributors, R_bar)
            kw.update(gas=gas, pressure_reference=reference)
    return DevelopmentPart(tuple(segments), tuple(regions), **kw)


def _end(scene, base, end):
    """(ν, T/U²) of an end state."""
    U = base.scales["U_m_per_s"]
    return end.volume_fraction, (end.fluctuation_velocity / U) ** 2


def _cell(part, R_bar, froude):
    """Segments, regions and distributors (name, x, pressure in Pa or a servo name) of an
    axisymmetric cell: each distributor opens a region that ends at the next one (in θ)."""
    if not part.distributors:
        return [Segment(2.0 * math.pi * R_bar, 0, "curve", R_bar)], [Region("cell", "curve", R_bar, froude(None))], ()
    ds = sorted(part.distributors, key=lambda d: d.angle)
    regions = []
    for k, d in enumerate(ds):
        forcing = ("gas", k, (k + 1) % len(ds)) if part.gas is not None else froude(d.forcing)
        regions.append(Region(d.region, "curve", R_bar, forcing))
    cuts = [0.0] + [d.angle for d in ds if d.angle > 0.0] + [2.0 * math.pi]
    segments = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        owner = max((k for k, d in enumerate(ds) if d.angle <= a + 1e-12), default=len(ds) - 1)
        segments.append(Segment((b - a) * R_bar, owner, "curve", R_bar))
    return segments, regions, tuple((d.name, d.angle * R_bar, d.pressure) for d in ds)


def _gas(scene, base, part, distributors, R_bar):
    """The gas part, the pressure reference [Pa] (P_D2), the distributors with their pressures
    in ρ_s U² relative to it (servo names resolved), and (P_D1, P_D2) so (D1, D2: the first
    two distributors as listed)."""
    sigma, U, rho_s = (base.scales[k] for k in ("sigma_m", "U_m_per_s", "rho_s_kg_per_m3"))
    spec, gas = part.gas, part.gas.gas
    if gas.pressure is None:
        raise SceneError("development.gas.pressure", None, "the absolute gas pressure: the viscous dissipation "
                                                           "needs the lubrication cut-off ε_m = 9.76 λ_g/σ (4.4)")
    H_m = base.H * sigma
    if base.W is None:
        raise SceneError("geometry.side_wall_gap", None, "the side-wall gap: the gas flow rate is per area HW")
    stress = rho_s * U**2  # the pressure unit
    listed = part.distributors  # D1, D2 are the first two as written
    x_of = {name: x for name, x, _ in distributors}
    if spec.R_tau_exp is not None:
        # (5.30): R_τ,exp = (P_D1 − P_D2)/(R(θ_D2 − θ_D1)) / (ρ_s σ (U/H)²), D1 → D2 along the flow
        span = ((x_of[listed[1].name] - x_of[listed[0].name]) % (2.0 * math.pi * R_bar)) * sigma
        drop = spec.R_tau_exp * rho_s * sigma * (U / H_m) ** 2 * span
        pressures = {listed[0].name: gas.pressure + 0.5 * drop, listed[1].name: gas.pressure - 0.5 * drop}
    else:
        pressures = {d.name: d.pressure for d in listed if isinstance(d.pressure, float)}
    for d in listed:  # servo-held distributors (D3 of Fig. 5.13): P = that of the one named
        if isinstance(d.pressure, str):
            pressures[d.name] = pressures[d.pressure]
    reference = pressures[listed[1].name]
    void = spec.void_pressure if spec.void_pressure is not None else 0.5 * (pressures[listed[0].name]
                                                                            + pressures[listed[1].name])
    St = rho_s * sigma**2 * U / (18.0 * gas.viscosity * H_m)
    Re = gas.density * sigma**2 * U / (4.0 * gas.viscosity * H_m)
    eps_m = float(gas.lubrication_cutoff(sigma))
    if not eps_m < 1.0:
        raise SceneError("development.gas.pressure", gas.pressure, f"a pressure at which ε_m = 9.76 λ_g/σ (4.4) is "
                                                                    f"below 1 (it is {eps_m:.3g})")
    closures = {family: scene.closure(family) for family in GAS_FAMILIES}
    R_tau_exp = ((pressures[listed[0].name] - pressures[listed[1].name]) / stress
                 / ((x_of[listed[1].name] - x_of[listed[0].name]) % (2.0 * math.pi * R_bar)) * base.H**2)
    groups = GasGroups(St, Re, eps_m, R_tau_exp, mu_g_Pa_s=gas.viscosity, rho_g_kg_per_m3=gas.density, **closures)
    area = base.H * base.W  # σ²
    conductance = 0.0
    if spec.leaks:
        # (5.32): dQ_g/dx = −n δ_l³ (P_g − P_ext)/(12 µ_g L_l) per unit length of track [m²/s],
        # Q*_g = Q_g/(U A_c): per σ of track and per ρ_s U² of pressure
        conductance = (spec.leak_paths * spec.leak_clearance**3 * stress * sigma
                       / (12.0 * gas.viscosity * spec.leak_path_length * U * area * sigma**2))
    gas_part = GasPart(groups, conductance, (void - reference) / stress, area)
    out = tuple((name, x, (pressures[name] - reference) / stress) for name, x, _ in distributors)
    return gas_part, reference, out, tuple((pressures[d.name] - reference) / stress for d in listed[:2])

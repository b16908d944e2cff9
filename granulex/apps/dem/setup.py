"""A scene turned into a LAMMPS granular shear cell (lengths in σ, masses in m, speeds in U).

The cell is the rectilinear channel of the scene, periodic in x (the flow direction) and z:

* **flow spheres** of diameter σ = 1 and mass m = 1 (density 6/π), ``N = ν̄ H L_x L_z/(π/6)``
  of them, so that the mean volume fraction over the span H of sphere centres is the scene's
  ν̄ (the theory's definition);
* **sphere walls** (``bumpy_spheres``): frozen spheres of diameter d whose centres lie in the
  planes y = 0 and y = Y, on a square lattice of spacing d + s (rows along x, the direction
  of motion), a hexagonal one (nearest neighbours d + s apart, one lattice row along x), or
  placed at random without overlap at the areal density 1/(d + s)²; moved rigidly at the
  wall speed by ``fix move`` and given a mass 10⁶ m so that the contact law sees them as
  infinitely heavy (the restitution e_w then is the flow–wall restitution);
* **cylinder walls** (``bumpy``, ``bumpy_frictionless``): dense rows of frozen spheres of
  diameter d along z (the cylinders' axes, in the planes y = 0 and y = Y, spaced d + s in
  x), ``ROW_SPACING`` = d/10 apart along each row, moved like sphere walls. The envelope of
  a row is a cylinder with ripples of depth d²/(400 (d + σ)) (0.00125σ for d = σ), deeper
  than the largest overlap, so a sphere touches one row sphere at a time and the contact
  law is the one of a single impact; the contact normal tilts along the axis by at most
  sin⁻¹(0.1d/(d + σ)) (3° for d = σ), which adds a small bumpiness along the axes.
  (Moving ``fix wall/gran/region`` cylinders are exact but, with one region per cylinder
  and the periodic wrap-around, ran 12 times slower than the rows in a test cell.)
* behind every wall a flat plane at the bump centres (frictionless, e_w) keeps a sphere
  that slips through a gap inside the box; between touching bumps none reaches it.

Contact law (LAMMPS ``pair_style granular``): Hookean normal spring k_n with the damping that
gives the restitution e exactly (``damping coeff_restitution``); k_n = m_eff (v_ref/δ)²
makes the overlap of a head-on impact at the relative speed v_ref = ``impact_speed`` · U at
most δ = ``overlap`` · σ (defaults U/2, the walls' speed about the mid-plane, and 0.1 % σ;
impacts are far slower than that on average, and the largest overlap measured in the run
is reported). Frictionless impacts: no tangential force.
Frictional ones (μ > 0): Coulomb friction μ on a linear tangential spring k_t = (2/7) k_n
(whose sticking period equals the normal one) with the damping that makes a sticking impact
return −β₀ of its tangential contact velocity (β₀ the scene's tangential restitution,
β₀ ≥ 0; approximate: the damped normal contact is slightly shorter). The time step is
1/25 of the shortest contact time π(m_eff/k_n)^½.
"""

from __future__ import annotations

import math

import numpy as np
from attrs import define, field

from ...core.errors import SceneError

WALL_MASS = 1.0e6  # frozen wall spheres: effectively infinite mass for the contact law
STEPS_PER_CONTACT = 25
RANDOM_COVERAGE_LIMIT = 0.49  # 90 % of the jamming coverage of random sequential adsorption
MIN_SITE_SPACING = 1.0  # initial flow lattice: sites at least one diameter apart (no overlap)
ROW_SPACING = 0.1  # cylinder rows: sphere spacing along the axis, in units of d


@define(frozen=True)
class WallSpec:
    """One bounding wall of the DEM cell (lengths in σ, speed in U)."""

    name: str
    kind: str  # "spheres" | "cylinders"
    arrangement: str  # "square" | "hexagonal" | "random" (spheres); "rows" (cylinders)
    bump_diameter: float
    gap: float
    restitution: float
    friction: float
    tangential_restitution: float
    velocity: float
    y: float  # plane of the bump centres

    @property
    def spacing(self) -> float:
        return self.bump_diameter + self.gap

    @property
    def centre_offset(self) -> float:
        return 0.5 * (self.bump_diameter + 1.0)


@define(frozen=True)
class DemCase:
    """A shear cell: everything LAMMPS needs, dimensionless (σ = m = U = 1)."""

    walls: tuple  # (bottom, top) WallSpec
    H: float  # span of sphere centres between the flow boundaries
    Lx: float
    Lz: float
    n_flow: int
    nu_bar: float
    restitution: float
    friction: float
    tangential_restitution: float
    scales: dict  # sigma_m, U_m_per_s, rho_s_kg_per_m3
    title: str = ""
    overlap: float = 1.0e-3
    impact_speed: float = 0.5
    seed: int = 1
    stiffness: float = field(init=False)
    dt: float = field(init=False)

    def __attrs_post_init__(self):
        k = (self.impact_speed / self.overlap) ** 2  # m_eff = m for a sphere on a wall
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "dt", math.pi * math.sqrt(0.5 / k) / STEPS_PER_CONTACT)

    @property
    def Y(self) -> float:
        return self.walls[0].centre_offset + self.H + self.walls[1].centre_offset

    @property
    def area(self) -> float:
        return self.Lx * self.Lz

    @property
    def y_flow(self) -> tuple[float, float]:
        """Sphere-centre positions of the flow boundaries, y₀ = c₀ and y₁ = Y − c₁."""
        return self.walls[0].centre_offset, self.Y - self.walls[1].centre_offset

    def describe(self) -> dict:
        return {"title": self.title, "scales": dict(self.scales), "H_over_sigma": self.H, "Lx_over_sigma": self.Lx, "Lz_over_sigma": self.Lz,
                "Y_over_sigma": self.Y, "flow_spheres": self.n_flow, "nu_bar": self.nu_bar,
                "restitution": self.restitution, "friction": self.friction,
                "tangential_restitution": self.tangential_restitution,
                "stiffness_kn_over_mU2_per_sigma2": self.stiffness, "dt_over_sigma_per_U": self.dt,
                "overlap_target_over_sigma": self.overlap, "impact_speed_over_U": self.impact_speed,
                "seed": self.seed, "walls": [_spec_dict(w) for w in self.walls]}


def _spec_dict(w: WallSpec) -> dict:
    return {k: getattr(w, k) for k in ("name", "kind", "arrangement", "bump_diameter", "gap", "restitution",
                                       "friction", "tangential_restitution", "velocity", "y")}


# ----------------------------------------------------------------------------- from a scene
def _wall_spec(name, wall, velocity, y) -> WallSpec:
    d = wall.describe()
    kind = d.get("geometry")
    if kind not in ("spheres", "cylinders"):
        raise SceneError(f"walls.{name}.type", d.get("type"), "a bumpy wall (bumpy, bumpy_frictionless or "
                                                              "bumpy_spheres) for the DEM bridge")
    arrangement = d.get("arrangement", "rows") if kind == "spheres" else "rows"
    return WallSpec(name, kind, arrangement, float(d["bump_diameter_over_sigma"]), float(d["gap_over_sigma"]),
                    float(d["restitution"]), float(d.get("friction", 0.0) or 0.0),
                    float(d.get("tangential_restitution", 0.0) or 0.0), float(velocity), float(y))


def _period(wall: WallSpec) -> tuple[float, float]:
    """The lattice periods of a wall along x and z."""
    a = wall.spacing
    if wall.kind == "cylinders":
        return a, ROW_SPACING * wall.bump_diameter
    if wall.arrangement == "hexagonal":
        return a, a * math.sqrt(3.0)  # two rows
    if wall.arrangement == "square":
        return a, a
    return 0.0, 0.0  # random: any size


def _fit(length: float, periods) -> float:
    """The multiple of every lattice period (periods commensurate or not: the first that is
    non-zero wins, the other wall must fit it within 1 %) nearest to ``length``."""
    p = next((q for q in periods if q > 0), 0.0)
    if p == 0.0:
        return length
    L = max(1, round(length / p)) * p
    for q in periods:
        if q > 0 and abs(L / q - round(L / q)) > 0.01:
            raise SceneError("walls", q, f"wall lattices that fit one periodic cell (period {p:.4g}σ and {q:.4g}σ "
                                         f"do not share a multiple near {length:.3g}σ)")
    return L


def case_from_scene(scene, *, particles: int | None = None, size: float | None = None, overlap: float = 1.0e-3,
                    impact_speed: float = 0.5, seed: int = 1) -> DemCase:
    """The DEM cell of a channel scene. The lateral size is ``size`` σ (square cell, rounded to
    whole lattice periods) or chosen to hold about ``particles`` flow spheres (default 1000)."""
    geometry = scene.geometry
    if geometry.name != "channel" or geometry.depth is not None:
        raise SceneError("geometry.type", geometry.name, "a channel periodic in z (no side_wall_gap): the DEM "
                                                          "bridge builds rectilinear shear cells")
    if scene.parts:
        raise SceneError("scene", ", ".join(scene.parts), "a dry scene (no physics pack) for the DEM bridge")
    if scene.flow.body_force or scene.flow.froude_number:
        raise SceneError("flow.body_force", scene.flow.body_force, "no body force for the DEM bridge")
    if scene.flow.mean_volume_fraction is None:
        raise SceneError("flow.mean_volume_fraction", None, "a mean volume fraction for the DEM bridge")
    p = scene.particles
    sigma = p.diameter
    names = geometry.wall_names
    speeds = [scene.wall_velocities[n] for n in names]
    U = scene.flow.reference_velocity or abs(speeds[1] - speeds[0])
    if U <= 0:
        raise SceneError("walls", speeds, "walls moving relative to each other (a shear cell)")
    Y = geometry.bump_centre_separation / sigma
    walls = (_wall_spec(names[0], scene.walls[names[0]], speeds[0] / U, 0.0),
             _wall_spec(names[1], scene.walls[names[1]], speeds[1] / U, Y))
    H = Y - walls[0].centre_offset - walls[1].centre_offset
    if H <= 2.0:
        raise SceneError("geometry.bump_centre_separation", geometry.bump_centre_separation,
                         "a cell more than two sphere diameters wide for the DEM bridge")
    nu = scene.flow.mean_volume_fraction
    if size is None:
        n_target = particles or 1000
        size = math.sqrt(n_target * (math.pi / 6.0) / (nu * H))
    Lx = _fit(size, [_period(w)[0] for w in walls])
    Lz = _fit(size, [_period(w)[1] for w in walls])
    n = int(round(nu * H * Lx * Lz / (math.pi / 6.0)))
    if n < 2:
        raise SceneError("--particles", particles, "enough flow spheres for a cell (at least 2)")
    return DemCase(walls, H, Lx, Lz, n, nu, p.restitution, p.friction, p.tangential_restitution,
                   {"sigma_m": sigma, "U_m_per_s": U, "rho_s_kg_per_m3": p.density}, scene.title, overlap,
                   impact_speed, seed)


# ----------------------------------------------------------------------------- positions
def wall_sphere_centres(wall: WallSpec, Lx: float, Lz: float, rng) -> np.ndarray:
    """Centres (x, y, z) of the frozen spheres of a wall (spheres, or rows making cylinders)."""
    a = wall.spacing
    if wall.kind == "cylinders":
        nx, nz = round(Lx / a), round(Lz / (ROW_SPACING * wall.bump_diameter))
        x, z = np.meshgrid(np.arange(nx) * a, np.arange(nz) * Lz / nz, indexing="ij")
    elif wall.arrangement == "square":
        nx, nz = round(Lx / a), round(Lz / a)
        x, z = np.meshgrid(np.arange(nx) * a, np.arange(nz) * a, indexing="ij")
    elif wall.arrangement == "hexagonal":
        nx, rows = round(Lx / a), round(Lz / (a * math.sqrt(3.0) / 2.0))
        i, j = np.meshgrid(np.arange(nx), np.arange(rows), indexing="ij")
        x, z = (i + 0.5 * (j % 2)) * a, j * a * math.sqrt(3.0) / 2.0
    elif wall.arrangement == "random":
        x, z = _random_sequential(wall, Lx, Lz, rng)
    else:
        raise SceneError(f"walls.{wall.name}.arrangement", wall.arrangement, "square, hexagonal or random")
    x, z = np.ravel(x), np.ravel(z)
    return np.column_stack([x, np.full_like(x, wall.y), z])


def _random_sequential(wall: WallSpec, Lx, Lz, rng):
    """Random sequential placement of non-overlapping bumps (periodic in x and z) at the areal
    number density 1/(d + s)²."""
    d = wall.bump_diameter
    n = int(round(Lx * Lz / wall.spacing**2))
    coverage = n * math.pi * d * d / 4.0 / (Lx * Lz)
    if coverage > RANDOM_COVERAGE_LIMIT:
        raise SceneError(f"walls.{wall.name}.bump_gap", wall.gap,
                         f"a gap of at least {math.sqrt(math.pi / (4 * RANDOM_COVERAGE_LIMIT)) - 1:.3g} d for a random "
                         f"wall in the DEM bridge (coverage {coverage:.3f} is beyond random sequential packing)")
    pts = np.empty((0, 2))
    tries = 0
    while len(pts) < n:
        tries += 1
        if tries > 1000 * n:
            raise SceneError(f"walls.{wall.name}.bump_gap", wall.gap, "a gap that random placement can reach")
        q = rng.uniform((0, 0), (Lx, Lz))
        if len(pts):
            dd = np.abs(pts - q)
            dd = np.minimum(dd, (Lx, Lz) - dd)
            if np.min(np.hypot(dd[:, 0], dd[:, 1])) < d:
                continue
        pts = np.vstack([pts, q])
    return pts[:, 0], pts[:, 1]


def flow_sphere_centres(case: DemCase, rng) -> np.ndarray:
    """N flow spheres on random sites of a simple cubic lattice (spacing ≥ σ: no overlaps)
    spanning the sphere-centre region between the flow boundaries."""
    y0, y1 = case.y_flow
    nx, nz = int(case.Lx / MIN_SITE_SPACING + 1e-9), int(case.Lz / MIN_SITE_SPACING + 1e-9)
    ny = int((y1 - y0) / MIN_SITE_SPACING + 1e-9) + 1
    if nx * ny * nz < case.n_flow:
        raise SceneError("flow.mean_volume_fraction", case.nu_bar,
                         f"a volume fraction the DEM bridge can insert on a lattice ({nx * ny * nz} sites for "
                         f"{case.n_flow} spheres)")
    ys = np.linspace(y0, y1, ny) if ny > 1 else np.array([0.5 * (y0 + y1)])
    xs, zs = (np.arange(nx) + 0.5) * case.Lx / nx, (np.arange(nz) + 0.5) * case.Lz / nz
    sites = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1).reshape(-1, 3)
    return sites[rng.choice(len(sites), case.n_flow, replace=False)]


# ----------------------------------------------------------------------------- LAMMPS input
def _tangential(mu: float, beta: float, k: float, e: float) -> str:
    if mu <= 0.0:
        return "tangential linear_nohistory 0.0 0.0"
    # sticking impact: tangential oscillator of period = the normal one, damping ratio ζ_t
    # for a rebound −β₀; x_γt = γ_t/γ_n with γ ∝ ζ√(k m), k_t = 2k/7, m_t = 2m/7
    zeta_n = -math.log(e) / math.sqrt(math.pi**2 + math.log(e) ** 2) if e < 1 else 0.0
    b = min(max(beta, 1e-3), 0.999)
    zeta_t = -math.log(b) / math.sqrt(math.pi**2 + math.log(b) ** 2)
    x_gamma = (2.0 / 7.0) * zeta_t / zeta_n if zeta_n > 0 else 0.0
    return f"tangential linear_history {2.0 * k / 7.0:.8g} {x_gamma:.6g} {mu:.6g}"


def _model(k: float, e: float, mu: float, beta: float) -> str:
    return f"hooke {k:.8g} {e:.8g} {_tangential(mu, beta, k, e)} damping coeff_restitution"


def lammps_commands(case: DemCase) -> list[str]:
    """The LAMMPS input that sets up the cell (atoms are created afterwards from Python)."""
    b, t = case.walls
    ylo = b.y - 0.5 * b.bump_diameter - 1.0
    yhi = t.y + 0.5 * t.bump_diameter + 1.0
    k = case.stiffness
    cmds = [
        "units lj", "atom_style sphere", "dimension 3", "boundary p f p", "newton off", "comm_modify vel yes",
        f"region box block 0 {case.Lx:.10g} {ylo:.10g} {yhi:.10g} 0 {case.Lz:.10g} units box",
        "create_box 3 box",
        "pair_style granular",
        f"pair_coeff * * {_model(k, case.restitution, case.friction, case.tangential_restitution)}",
    ]
    for typ, w in ((2, b), (3, t)):
        e_pw = w.restitution
        mu_pw = max(w.friction, 0.0)
        cmds.append(f"pair_coeff 1 {typ} {_model(k, e_pw, mu_pw, w.tangential_restitution)}")
    cmds += ["neigh_modify exclude type 2 2 exclude type 3 3 exclude type 2 3",
             "neighbor 0.2 bin", "neigh_modify delay 0 every 1 check yes",
             f"timestep {case.dt:.10g}"]
    return cmds


def lammps_wall_commands(case: DemCase) -> list[str]:
    """Groups, wall motion, the backstop planes and the wall-force averages (after the atoms
    exist)."""
    cmds = ["group flow type 1", "group wall_bottom type 2", "group wall_top type 3",
            "fix integrate flow nve/sphere"]
    k = case.stiffness
    force_terms = []
    for typ, w, side in ((2, case.walls[0], "bottom"), (3, case.walls[1], "top")):
        plane = f"fix backstop_{side} flow wall/gran granular {_model(k, w.restitution, 0.0, 0.0)} yplane "
        plane += f"{w.y:.10g} NULL" if side == "bottom" else f"NULL {w.y:.10g}"
        cmds.append(f"fix move_{side} wall_{side} move linear {w.velocity:.10g} 0 0")
        cmds.append(f"compute force_{side} wall_{side} reduce sum fx fy")
        force_terms += [f"c_force_{side}[1]", f"c_force_{side}[2]"]
        cmds.append(plane)
    # the force on each wall, averaged over every step of an interval (fix ave/time, set by run)
    for i, term in enumerate(force_terms):
        cmds.append(f"variable wf{i} equal {term}")
    return cmds

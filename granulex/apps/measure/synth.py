"""Synthetic image sequences with known truth: ``granulex synth SOURCE --frames N --out DIR``.

Greyscale PNG frames (0-255) of spheres seen through the window, as in Fig. 6.1(a): diffuse
shading with darkened limbs, a specular spot from each of two light sources, spheres behind
the first layer dimmer and occluded by those in front, optics blur and sensor noise, at a
settable pixel size and frame rate. Beside the frames: ``truth.csv`` (every sphere in view in
every frame: centre in pixels and metres, depth, velocity, visible fraction, whether it is
unoccluded, collisions since the last frame; "unoccluded" means wholly inside the image,
at least 99% of its disc not hidden by nearer spheres, and within a diameter of the window,
centre z ≤ 1.5 d, as the "visible spheres" of §6.2.1) and ``camera.json`` (pixel size, frame rate, the
image's place in the flow, d, U, H), which ``granulex track`` reads, and for a continuum
source ``flow/`` (its profiles, as ``granulex run`` writes them).

SOURCE is
- a continuum solution (a scene, a solution directory, a Solution): positions are sampled
  from ν(y) in a slab of three diameters behind the window, velocities from the local
  distribution (6.6), and spheres move ballistically between collisions sampled as a Poisson
  process of rate f_coll (7.9) at their position, each collision drawing a new velocity from
  the local distribution (so the collision error of §6.2.3 is exercised); they reflect at the
  walls and the slab's faces, and the flow is periodic in x beyond the view;
- or particle trajectories, interpolated linearly to the frame times: a CSV with columns t_s,
  id, x_m, y_m (and z_m, the depth of the centre behind the window, default d/2), or a LAMMPS
  text dump (``*.dump``, ``*.lammpstrj``, or a ``granulex dem --dump-every`` output directory
  holding one) put in SI and granulex's axes by its sidecar (:mod:`granulex.io.lammps_dump`),
  a sphere crossing a periodic face of its box followed by the nearest image.

Frames are rendered and written one at a time (memory does not grow with N).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
from attrs import define

from ...core.errors import OptionError
from ...io.lammps_dump import is_dump, read_lammps_dump
from . import errors as E
from . import options as opt
from .profile import FlowProfile

BURN_IN_FRAMES = 20  # frames of motion before the first one drawn (hard-sphere samples)
SLAB_DEPTH = 3.0  # diameters of flow rendered behind the window (deeper spheres are hidden at ν ≳ 0.2)


@define(frozen=True)
class Lighting:
    """Two light sources either side of the camera (unit vectors towards them, camera looking
    along +z into the cell, image x right and y down), Lambertian shading darkened towards
    the limb, Blinn–Phong specular spots, and the dimming of spheres deeper in the cell."""

    lights: tuple = ((-0.42, 0.0, -0.91), (0.42, 0.0, -0.91))
    ambient: float = 0.1
    diffuse: float = 200.0  # grey level of the brightest diffuse point of a sphere at the window
    specular: float = 255.0
    shininess: float = 120.0
    limb: float = 0.5  # brightness ∝ cos(view angle)^limb
    depth_decay: float = 0.7  # e-folding of brightness per diameter behind the first layer
    background: float = 20.0


@define(frozen=True)
class ImageSpec:
    """The camera of a synthetic sequence: pixel size p [m], frame rate F [1/s], the image
    size, the flow position of its left edge and top edge [m], sensor noise (grey levels rms)
    and optics blur (Gaussian σ in pixels)."""

    pixel_size: float
    frame_rate: float
    width: int
    height: int
    x_left: float
    y_top: float
    noise: float = 3.0
    blur: float = 0.6

    def to_pixels(self, x, y):
        """Flow (x, y) [m] -> image (column, row) with pixel centres at whole numbers
        (the scikit-image convention)."""
        return (np.asarray(x) - self.x_left) / self.pixel_size - 0.5, (self.y_top - np.asarray(y)) / self.pixel_size - 0.5

    def to_flow(self, col, row):
        return self.x_left + (np.asarray(col) + 0.5) * self.pixel_size, self.y_top - (np.asarray(row) + 0.5) * self.pixel_size


def render(cols, rows, depth_over_d, radius_px: float, spec: ImageSpec, light: Lighting, rng):
    """One frame: spheres at image positions (cols, rows), depths z/d behind the window, drawn
    far to near with anti-aliased rims (coverage clip(R + ½ - ρ, 0, 1)). Returns the 8-bit
    image and each sphere's visible fraction (its pixels not covered by nearer spheres nor
    outside the image, over πR²)."""
    from scipy import ndimage

    img = np.full((spec.height, spec.width), light.background)
    owner = np.full((spec.height, spec.width), -1, dtype=np.int64)
    L = np.array([np.asarray(v) / np.linalg.norm(v) for v in light.lights])
    Hv = np.array([(v + np.array([0.0, 0.0, -1.0])) / np.linalg.norm(v + np.array([0.0, 0.0, -1.0])) for v in L])
    R = radius_px
    n_sph = len(cols)
    brightest = light.ambient + np.clip(-L[:, 2], 0.0, None).sum()  # the diffuse term facing the camera
    for i in np.argsort(-np.asarray(depth_over_d), kind="stable"):  # far first
        c, r = cols[i], rows[i]
        c0, c1 = max(int(math.floor(c - R - 1)), 0), min(int(math.ceil(c + R + 1)), spec.width - 1)
        r0, r1 = max(int(math.floor(r - R - 1)), 0), min(int(math.ceil(r + R + 1)), spec.height - 1)
        if c0 > c1 or r0 > r1:
            continue
        X, Y = np.meshgrid(np.arange(c0, c1 + 1) - c, np.arange(r0, r1 + 1) - r)
        rho = np.hypot(X, Y)
        cover = np.clip(R + 0.5 - rho, 0.0, 1.0)
        s = np.minimum(rho / R, 0.999)  # the rim's normal on the partly covered pixels outside R
        nx, ny = X * (s / np.maximum(rho, 1e-12)), Y * (s / np.maximum(rho, 1e-12))
        nz = -np.sqrt(1.0 - s**2)
        dots = np.clip(nx[..., None] * L[:, 0] + ny[..., None] * L[:, 1] + nz[..., None] * L[:, 2], 0.0, None)
        spots = np.clip(nx[..., None] * Hv[:, 0] + ny[..., None] * Hv[:, 1] + nz[..., None] * Hv[:, 2], 0.0, None)
        dim = math.exp(-light.depth_decay * max(depth_over_d[i] - 0.5, 0.0))
        value = dim * (light.diffuse * (light.ambient + dots.sum(-1)) / brightest * (-nz) ** light.limb
                       + light.specular * (spots**light.shininess).sum(-1))
        patch = img[r0:r1 + 1, c0:c1 + 1]
        patch[...] = cover * value + (1.0 - cover) * patch
        owner[r0:r1 + 1, c0:c1 + 1][cover >= 0.5] = i
    if spec.blur > 0:
        img = ndimage.gaussian_filter(img, spec.blur)
    if spec.noise > 0:
        img = img + rng.normal(0.0, spec.noise, img.shape)
    seen = np.bincount(owner[owner >= 0].ravel(), minlength=n_sph)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8), seen / (math.pi * R**2)


# ------------------------------------------------------------------ sources
COLLISION_MODES = ("contact", "poisson", "none")


class SolutionSource:
    """Spheres of a continuum solution: positions from ν(y), velocities from the local
    distribution (6.6), ballistic motion between collisions.

    ``collisions``:
    - "contact" (default): hard spheres. The sample is made overlap-free, and a collision
      happens where two spheres touch and approach; both then draw new velocities from the
      local distribution (6.6) (their fluctuations mirrored across the contact plane if they
      would still approach): the post-collision velocities are independent of the pre-collision ones, as
      §6.2.3 assumes, the local distribution is kept, and the collision rate is the hard
      spheres' own, which (7.9) predicts (docs/measurement.md gives the measured ratio);
    - "poisson": points that may overlap, each drawing a new velocity at the instants of a
      Poisson process of rate f_coll (7.9) at its position (α = f_coll/F exactly);
    - "none": points in free flight (to isolate the errors of tracking and pixels).
    """

    def __init__(self, profile: FlowProfile, spec: ImageSpec, rng, collisions: str = "contact"):
        self.profile, self.spec, self.rng, self.mode = profile, spec, rng, collisions
        d, H = profile.diameter, profile.H
        self.d = d
        self.Lx = spec.width * spec.pixel_size + 2.0 * d  # periodic beyond the view: wraps are out of sight
        self.z_range = (0.5 * d, (0.5 + SLAB_DEPTH) * d)
        yn = profile.y_over_H * H
        # inverse CDF of the number density ∝ ν(y)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (profile.nu[1:] + profile.nu[:-1]) * np.diff(yn))])
        n_per_volume = 6.0 / (math.pi * d**3)
        n = int(rng.poisson(n_per_volume * cum[-1] * self.Lx * (self.z_range[1] - self.z_range[0])))
        self.ids = np.arange(n)
        self.pos = np.column_stack([rng.uniform(0.0, self.Lx, n), np.interp(rng.uniform(size=n), cum / cum[-1], yn),
                                    rng.uniform(*self.z_range, n)])
        if collisions == "contact":
            self._remove_overlaps()
        self.vel = self._draw_velocities(self.pos[:, 1])
        self.t = 0.0
        self.collided = np.zeros(n, dtype=np.int64)
        if collisions == "contact":  # forget the packing made by the overlap removal: ~10 collisions each
            for _ in range(BURN_IN_FRAMES):
                self.advance(1.0 / spec.frame_rate)
            self.t = 0.0

    def _draw_velocities(self, y):
        """(6.6) as the bivariate Gaussian with its covariance, [[T, -kT²], [-kT², T]] (whose
        first-order expansion in k is 6.6 and whose x-marginal is exactly its x-marginal; the
        correlation -kT is kept within ±0.95), and C_z ~ N(0, T)."""
        p, rng = self.profile, self.rng
        u, T, nu, gamma = p.at(y)
        G = E.radial_G(nu, p.radial_distribution)
        rho = np.clip(-E.shear_coefficient(T, p.diameter * gamma, G) * T, -0.95, 0.95)
        z1, z2, z3 = rng.standard_normal((3, len(y)))
        s = np.sqrt(T)
        return np.column_stack([u + s * z1, s * (rho * z1 + np.sqrt(1.0 - rho**2) * z2), s * z3])

    # ---------------------------------------------------------------- hard spheres
    def _contacts(self):
        """Pairs (i, j) closer than d (periodic in x) and their separation r_i - r_j."""
        from scipy.spatial import cKDTree

        big = 10.0 * (self.profile.H + self.z_range[1] + self.d)
        tree = cKDTree(self.pos, boxsize=[self.Lx, big, big])
        pairs = tree.query_pairs(self.d, output_type="ndarray")
        if not len(pairs):
            return pairs, np.zeros((0, 3))
        r = self.pos[pairs[:, 0]] - self.pos[pairs[:, 1]]
        r[:, 0] -= self.Lx * np.round(r[:, 0] / self.Lx)
        return pairs, r

    def _confine(self):
        self.pos[:, 0] %= self.Lx
        np.clip(self.pos[:, 1], 0.0, self.profile.H, out=self.pos[:, 1])
        np.clip(self.pos[:, 2], *self.z_range, out=self.pos[:, 2])

    def _remove_overlaps(self, sweeps: int = 2000):
        """Push overlapping spheres apart along their line of centres until none overlaps
        (at most ν ≈ 0.5 is reachable this way; random close packing is 0.64)."""
        for _ in range(sweeps):
            pairs, r = self._contacts()
            if not len(pairs):
                return
            dist = np.linalg.norm(r, axis=1)
            push = (0.5 * (self.d - dist) + 1e-4 * self.d)[:, None] * r / np.maximum(dist, 1e-12)[:, None]
            np.add.at(self.pos, pairs[:, 0], push)
            np.add.at(self.pos, pairs[:, 1], -push)
            self._confine()
        raise OptionError("SOURCE", self.profile.source, "a flow whose volume fraction lets the spheres of the "
                                                        "synthetic sample be placed without overlap (ν ≲ 0.5)")

    def _collide(self):
        """Touching, approaching pairs collide (each sphere once per substep): both draw new
        velocities from the local distribution; if the pair would still approach, each
        fluctuation C = v - u(y) is mirrored in the plane normal to the line of centres (a
        symmetry of the isotropic part of 6.6, so T and the local mean are kept; exchanging
        the velocities' normal components instead would carry u from one height to the other
        and heat the flow by ~ (d ∂u/∂y)²)."""
        pairs, r = self._contacts()
        if not len(pairs):
            return np.zeros(len(self.ids), dtype=np.int64)
        i, j = pairs[:, 0], pairs[:, 1]
        approaching = np.einsum("ij,ij->i", self.vel[i] - self.vel[j], r) < 0
        i, j, r = i[approaching], j[approaching], r[approaching]
        taken = np.zeros(len(self.ids), dtype=bool)
        keep = []
        for k in range(len(i)):  # a sphere in several contacts collides with the first one
            if not taken[i[k]] and not taken[j[k]]:
                taken[i[k]] = taken[j[k]] = True
                keep.append(k)
        i, j, r = i[keep], j[keep], r[keep]
        n = r / np.linalg.norm(r, axis=1)[:, None]
        for a in (i, j):
            self.vel[a] = self._draw_velocities(self.pos[a, 1])
        still = np.einsum("ij,ij->i", self.vel[i] - self.vel[j], n) < 0
        for a in (i, j):
            mean = np.zeros((len(a), 3))
            mean[:, 0] = self.profile.at(self.pos[a, 1])[0]
            c = self.vel[a] - mean
            mirrored = c - 2.0 * np.einsum("ij,ij->i", c, n)[:, None] * n
            self.vel[a] = np.where(still[:, None], mean + mirrored, self.vel[a])
        return taken.astype(np.int64)

    # ---------------------------------------------------------------- motion
    def _move(self, idx, dt):
        """Ballistic motion for dt (array), reflecting at the walls y = 0, H and the slab's
        faces, periodic in x."""
        self.pos[idx] += self.vel[idx] * dt[:, None]
        self.pos[idx, 0] %= self.Lx
        for k, (a, b) in ((1, (0.0, self.profile.H)), (2, self.z_range)):
            q = self.pos[idx, k] - a
            span = b - a
            m = np.floor(q / span)
            t = q - m * span
            odd = (m.astype(np.int64) % 2) == 1
            self.pos[idx, k] = np.where(odd, b - t, a + t)
            self.vel[idx, k] = np.where(odd, -self.vel[idx, k], self.vel[idx, k])

    def advance(self, dt: float):
        n = len(self.ids)
        everyone = np.arange(n)
        if self.mode == "contact":
            # substeps short enough that an approaching pair moves into each other by ≤ 2% of d
            speed = 4.0 * float(np.sqrt(np.max(self.profile.at(self.pos[:, 1])[1], initial=0.0)))
            steps = min(max(int(math.ceil(speed * dt / (0.02 * self.d))), 1), 50)
            self.collided = np.zeros(n, dtype=np.int64)
            for _ in range(steps):
                self._move(everyone, np.full(n, dt / steps))
                self.collided += self._collide()
            self.t += dt
            return
        if self.mode == "poisson":
            counts = self.rng.poisson(self.profile.collision_frequency(self.pos[:, 1]) * dt)
        else:
            counts = np.zeros(n, dtype=np.int64)
        self.collided = counts
        elapsed = np.zeros(n)
        for k in range(1, int(counts.max(initial=0)) + 1):  # the k-th collision of those with ≥ k
            idx = np.flatnonzero(counts >= k)
            # the instants in order: the next of the m = counts - k + 1 left is the least of m uniforms
            remaining = dt - elapsed[idx]
            step = remaining * (1.0 - self.rng.uniform(size=len(idx)) ** (1.0 / (counts[idx] - k + 1)))
            self._move(idx, step)
            elapsed[idx] += step
            self.vel[idx] = self._draw_velocities(self.pos[idx, 1])
        self._move(everyone, dt - elapsed)
        self.t += dt

    def frames(self, n_frames: int):
        dt = 1.0 / self.spec.frame_rate
        for k in range(n_frames):
            if k:
                self.advance(dt)
            yield self.t, self.ids, self.pos.copy(), self.vel.copy(), self.collided.copy()


class TrajectorySource:
    """Particle trajectories (a CSV of t_s, id, x_m, y_m[, z_m], or a LAMMPS dump) at the frame
    times. ``periods`` gives each axis's periodic (lo, length) [m] or None: a step between two
    samples is then the nearest image's, so a sphere leaving a periodic cell is not drawn
    crossing it; between samples it is placed from the nearer one (a little beyond the cell's
    face, as LAMMPS's own positions are between re-neighbourings, or already on the far side)."""

    def __init__(self, data, spec: ImageSpec, periods=(None, None, None)):
        self.spec, self.data = spec, data  # (t, id, xyz) of read_trajectories
        self.length = np.array([p[1] if p else 1.0 for p in periods])
        self.periodic = np.array([bool(p) for p in periods])

    def frames(self, n_frames: int):
        t, ids, xyz = self.data
        order = np.lexsort((t, ids))
        t, ids, xyz = t[order], ids[order], xyz[order]
        starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]])
        tracks = [(ids[s], t[s:e], xyz[s:e]) for s, e in zip(starts, np.r_[starts[1:], len(ids)]) if e - s >= 2]
        t0 = t.min()
        for k in range(n_frames):
            tk = t0 + k / self.spec.frame_rate
            rows_id, rows_p, rows_v = [], [], []
            for i, tt, pp in tracks:
                if not tt[0] <= tk <= tt[-1]:
                    continue
                b = min(max(int(np.searchsorted(tt, tk, side="right")), 1), len(tt) - 1)
                step = pp[b] - pp[b - 1]
                step -= self.periodic * self.length * np.round(step / self.length)
                v = step / (tt[b] - tt[b - 1])
                a = b if tt[b] - tk < tk - tt[b - 1] else b - 1  # from the nearer sample (its own image)
                rows_id.append(i)
                rows_p.append(pp[a] + v * (tk - tt[a]))
                rows_v.append(v)
            n = len(rows_id)
            yield (tk, np.array(rows_id, dtype=np.int64), np.array(rows_p).reshape(n, 3),
                   np.array(rows_v).reshape(n, 3), np.zeros(n, dtype=np.int64))


def read_trajectories(path, diameter: float):
    """(t, id, xyz) from a CSV with columns t_s, id, x_m, y_m and optionally z_m."""
    path = Path(path)
    try:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except OSError as err:
        raise OptionError("SOURCE", str(path), f"a readable CSV of trajectories ({err.strerror})") from None
    need = ("t_s", "id", "x_m", "y_m")
    if not rows or any(k not in rows[0] for k in need):
        raise OptionError("SOURCE", str(path), "a CSV of trajectories with columns t_s, id, x_m, y_m (and z_m, the "
                                              "depth of the centre behind the window)")
    try:
        t = np.array([float(r["t_s"]) for r in rows])
        ids = np.array([int(r["id"]) for r in rows])
        z = [float(r["z_m"]) if r.get("z_m") not in (None, "") else 0.5 * diameter for r in rows]
        xyz = np.column_stack([[float(r["x_m"]) for r in rows], [float(r["y_m"]) for r in rows], z])
    except ValueError as err:
        raise OptionError("SOURCE", str(path), f"numbers in every row of t_s, id, x_m, y_m, z_m ({err})") from None
    return t, ids, xyz


# ------------------------------------------------------------------ the sequence
TRUTH_COLUMNS = ("frame", "t_s", "id", "x_px", "y_px", "z_over_d", "x_m", "y_m", "vx_m_per_s", "vy_m_per_s",
                 "vx_over_U", "vy_over_U", "visible_fraction", "unoccluded", "collisions")


def synthesize(source, out_dir, *, frames: int, frame_rate="1000/s", pixel_size=None, diameter_px: float | None = None,
               width_px: int | None = None, noise: float = 3.0, blur: float = 0.6, seed: int = 1,
               collisions: str = "contact",
               diameter=None, lighting: Lighting = Lighting(), points: int | None = None, quiet: bool = False,
               images: bool = True, length_unit=None, timestep=None) -> dict:
    """Render ``frames`` frames of ``source`` to ``out_dir`` (see the module docstring).

    ``pixel_size`` (a length, e.g. "0.0588 mm") or ``diameter_px`` (pixels per sphere
    diameter; default 34, Fig. 6.1); ``frame_rate`` (e.g. "1000/s"); ``noise`` grey levels
    rms; ``blur`` the optics' Gaussian σ in pixels; ``collisions`` "contact", "poisson" or
    "none" (see :class:`SolutionSource`); ``diameter`` (a length) is
    needed for a trajectory CSV, and for a LAMMPS dump without a sidecar, which needs
    ``length_unit`` (one LAMMPS length, e.g. "1 mm") and ``timestep`` (one step, e.g.
    "1e-5 s") too; ``images`` False writes the truth alone (no frames, and no
    visible fractions: nothing is marked unoccluded), for studies of the motion itself. Returns
    the camera description written to camera.json.
    """
    from PIL import Image

    frames = opt.count("--frames", frames, "the number of frames")
    F = opt.frame_rate("--frame-rate", frame_rate)
    noise = opt.nonnegative("--noise", noise, "sensor noise in grey levels rms")
    blur = opt.nonnegative("--blur", blur, "the optics blur in pixels (Gaussian σ)")
    width = None if width_px is None else opt.count("--width-px", width_px, "the image width in pixels", minimum=16)
    dump = not isinstance(source, FlowProfile) and is_dump(source)
    trajectories = dump or str(source).lower().endswith(".csv")
    if not dump and (length_unit is not None or timestep is not None):
        raise OptionError("--length-unit" if length_unit is not None else "--timestep", length_unit or timestep,
                          "a LAMMPS dump as SOURCE (these options give its units)")
    if dump:
        L = None if length_unit is None else opt.length("--length-unit", length_unit)
        dt = None if timestep is None else opt.quantity("--timestep", timestep, "[time]",
                                                        "a positive time step with its unit, e.g. '1e-5 s'")
        data = read_lammps_dump(source, length_unit=L, timestep=dt)
        periods = data.periods
        if diameter is None and data.diameter is None:
            raise OptionError("--diameter", None, f"the sphere diameter with its unit (e.g. '2 mm'): {data.path} has no "
                                                  f"sidecar giving it")
    if trajectories:
        if diameter is None and not dump:
            raise OptionError("--diameter", None, "the sphere diameter with its unit (e.g. '2 mm') for a trajectory CSV")
        d = opt.length("--diameter", diameter) if diameter is not None else data.diameter
        profile = None
    else:
        profile = source if isinstance(source, FlowProfile) else FlowProfile.load(source, points=points)
        d = profile.diameter
    if pixel_size is not None and diameter_px is not None:
        raise OptionError("--pixel-size", pixel_size, "either --pixel-size or --diameter-px, not both")
    p = opt.length("--pixel-size", pixel_size) if pixel_size is not None else \
        d / opt.positive("--diameter-px", 34 if diameter_px is None else diameter_px, "pixels per sphere diameter")
    rng = np.random.default_rng(opt.count("--seed", seed, "a random seed", minimum=0))
    if trajectories:
        t, ids, xyz = (data.t, data.ids, data.xyz) if dump else read_trajectories(source, d)
        x_left, y_top = xyz[:, 0].min() - 0.5 * d, xyz[:, 1].max() + 0.5 * d
        height = int(math.ceil((xyz[:, 1].max() - xyz[:, 1].min() + d) / p))
        width = width or int(math.ceil((xyz[:, 0].max() - xyz[:, 0].min() + d) / p))
        spec = ImageSpec(p, F, width, height, x_left, y_top, noise, blur)
        U, H = None, None
    else:
        height = int(math.ceil((profile.H + d) / p))
        spec = ImageSpec(p, F, width or 400, height, d, profile.H + 0.5 * d, noise, blur)
        U, H = profile.U, profile.H
    if spec.width * spec.height > 4096 * 4096:
        raise OptionError("--pixel-size", p, f"a pixel size giving at most 4096 × 4096 pixels (this gives "
                                            f"{spec.width} × {spec.height})")
    src = TrajectorySource((t, ids, xyz), spec, periods if dump else (None, None, None)) if trajectories else \
        SolutionSource(profile, spec, rng, opt.choice("--collisions", collisions, COLLISION_MODES))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    R = 0.5 * d / p
    camera = {"pixel_size_m": p, "frame_rate_per_s": F, "width_px": spec.width, "height_px": spec.height,
              "x_left_m": spec.x_left, "y_top_m": spec.y_top, "diameter_m": d, "diameter_px": d / p,
              "U_m_per_s": U, "H_m": H, "F_over_F0": F * d / (2 * U) if U else None, "noise": noise, "blur_px": blur,
              "collisions": None if trajectories else collisions, "frames": frames, "seed": seed,
              "source": str(getattr(profile, "source", "") or source) if profile is not None else str(source),
              "title": profile.title if profile is not None else "", "pixel_convention":
              "x_px, y_px: column and row with pixel centres at whole numbers; y_m = y_top_m - (y_px + 0.5) p"}
    (out / "camera.json").write_text(json.dumps(camera, indent=2))
    if profile is not None:
        profile.write(out / "flow")  # the flow the sequence was drawn from (a SOURCE for granulex measure)
    with open(out / "truth.csv", "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(TRUTH_COLUMNS)
        sequence = src.frames(frames)
        for k in opt.progress(frames, "synth: rendering", quiet):
            t, ids, pos, vel, coll = next(sequence)
            cols, rows = spec.to_pixels(pos[:, 0], pos[:, 1])
            near = (cols > -R - 1) & (cols < spec.width + R) & (rows > -R - 1) & (rows < spec.height + R)
            cols, rows, zd = cols[near], rows[near], pos[near, 2] / d
            if images:
                img, visible = render(cols, rows, zd, R, spec, lighting, rng)
                Image.fromarray(img).save(out / f"frame_{k:05d}.png")
            else:
                visible = np.zeros(len(cols))
            inside = (cols - R >= -0.5) & (cols + R <= spec.width - 0.5) & (rows - R >= -0.5) & \
                     (rows + R <= spec.height - 0.5)
            unocc = inside & (visible >= 0.99) & (zd <= 1.5)
            v = vel[near]
            for j, i in enumerate(np.flatnonzero(near)):
                wr.writerow([k, f"{t:.9g}", int(ids[i]), f"{cols[j]:.4f}", f"{rows[j]:.4f}", f"{zd[j]:.4f}",
                             f"{pos[i, 0]:.9g}", f"{pos[i, 1]:.9g}", f"{v[j, 0]:.6g}", f"{v[j, 1]:.6g}",
                             f"{v[j, 0] / U:.6g}" if U else "", f"{v[j, 1] / U:.6g}" if U else "",
                             f"{visible[j]:.4f}", int(unocc[j]), int(coll[i])])
    return camera


"""Running a DEM cell in LAMMPS with a progress display, and sampling it in blocks.

The run has an equilibration stage and a production stage split into equal blocks. Every
``sample_interval`` (in σ/U) the flow spheres' positions and velocities are binned across
the channel (bins of about ½σ, aligned with the flow boundaries); the force on each wall
is averaged over every time step (``fix ave/time`` on the wall's summed contact forces).
:mod:`granulex.apps.dem.reduce` turns the blocks into profiles, wall stresses and the
steadiness check.
"""

from __future__ import annotations

import json
import math
import sys
import time as clock
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from ...core.errors import SceneError
from ...io.lammps_dump import write_sidecar
from .engine import load_lammps
from .setup import WALL_MASS, DemCase, flow_sphere_centres, lammps_commands, lammps_wall_commands, wall_sphere_centres

BIN_WIDTH = 0.5  # σ, approximately (a whole number of bins spans H)
OVERLAP_EVERY = 20  # samples between overlap measurements


class Bins:
    """Bins in y of sphere-centre positions: whole bins of width ≈ ½σ over [y₀, y₁], extended
    by whole bins to the bump planes (spheres in the hollows of a lattice sit below y₀)."""

    def __init__(self, case: DemCase):
        y0, y1 = case.y_flow
        n = max(2, int(round(case.H / BIN_WIDTH)))
        self.width = case.H / n
        below = int(math.ceil((y0 - case.walls[0].y) / self.width))
        above = int(math.ceil((case.walls[1].y - y1) / self.width))
        self.edges = y0 + self.width * np.arange(-below, n + above + 1)
        self.centres = 0.5 * (self.edges[1:] + self.edges[:-1])
        self.volume = self.width * case.area

    def index(self, y):
        return np.clip(np.searchsorted(self.edges, y) - 1, 0, len(self.centres) - 1)


class Block:
    """Sums over the samples of one block."""

    FIELDS = ("count", "vx", "vy", "vz", "vxx", "vyy", "vzz")

    def __init__(self, nbins):
        self.sums = {f: np.zeros(nbins) for f in self.FIELDS}
        self.samples = 0
        self.force = np.zeros(4)  # Fx, Fy on the bottom wall, then on the top wall (time integral)
        self.force_time = 0.0

    def add(self, idx, v):
        s = self.sums
        s["count"] += np.bincount(idx, minlength=len(s["count"]))
        for k, c in (("vx", 0), ("vy", 1), ("vz", 2)):
            s[k] += np.bincount(idx, weights=v[:, c], minlength=len(s[k]))
            s[k + k[-1]] += np.bincount(idx, weights=v[:, c] ** 2, minlength=len(s[k]))
        self.samples += 1

    def to_dict(self):
        return {"samples": self.samples, "force_time": self.force_time, "force": self.force.tolist(),
                **{k: v.tolist() for k, v in self.sums.items()}}


def _initial_velocities(case: DemCase, pos, rng, initial):
    """Velocities of the flow spheres: the continuum profile u(y), √T(y) if given (a
    :class:`~granulex.io.solution.Solution`), else a linear u between the wall speeds with
    √T = U/10; Maxwellian about them."""
    y0, _ = case.y_flow
    xi = np.clip((pos[:, 1] - y0) / case.H, 0.0, 1.0)
    if initial is not None:
        u = np.interp(xi, initial.y_over_H, initial.u_over_U)
        w = np.interp(xi, initial.y_over_H, initial.sqrtT_over_U)
    else:
        a, b = case.walls[0].velocity, case.walls[1].velocity
        u, w = a + (b - a) * xi, np.full_like(xi, 0.1)
    v = rng.standard_normal(pos.shape) * w[:, None]
    v[:, 0] += u
    return v


def _create(lmp, case: DemCase, rng, initial):
    """Atoms: flow spheres (type 1), bottom wall spheres (type 2), top (type 3)."""
    flow = flow_sphere_centres(case, rng)
    parts = [(1, flow, 1.0)]
    for typ, w in ((2, case.walls[0]), (3, case.walls[1])):
        parts.append((typ, wall_sphere_centres(w, case.Lx, case.Lz, rng), w.bump_diameter))
    n0 = 0
    for typ, x, _ in parts:
        n = len(x)
        lmp.create_atoms(n, list(range(n0 + 1, n0 + n + 1)), [typ] * n, x.ravel().tolist())
        n0 += n
    for typ, x, d in parts:
        density = 6.0 / math.pi if typ == 1 else WALL_MASS / (math.pi / 6.0 * d**3)
        if len(x):
            lmp.command(f"set type {typ} diameter {d:.10g} density {density:.10g}")
    types = np.asarray(lmp.numpy.extract_atom("type")).copy()
    vel = lmp.numpy.extract_atom("v")
    flow_mask = types == 1
    vel[flow_mask] = _initial_velocities(case, np.asarray(lmp.numpy.extract_atom("x"))[flow_mask], rng, initial)
    return int(n0)


def max_overlap(case: DemCase, x_flow, x_walls) -> float:
    """The largest overlap (in σ) of any contact in a snapshot: flow–flow pairs, flow spheres on
    wall spheres (and cylinder rows) and on the backstop planes."""
    box = np.array([case.Lx, 2.0 * (case.Y + 4.0), case.Lz])
    shift = np.array([0.0, case.Y + 4.0, 0.0])
    xf = np.mod(x_flow + shift, box)
    tree = cKDTree(xf, boxsize=box)
    d, _ = tree.query(xf, k=2)
    worst = max(0.0, 1.0 - float(d[:, 1].min()))
    for w, xw in zip(case.walls, x_walls):
        reach = 0.5 * (w.bump_diameter + 1.0)
        if len(xw):
            dw, _ = tree.query(np.mod(xw + shift, box), k=1)
            worst = max(worst, reach - float(dw.min()))
        side = x_flow[:, 1] - w.y if w is case.walls[0] else w.y - x_flow[:, 1]
        worst = max(worst, 0.5 - float(side.min()))
    return worst


DUMP_FILE = "trajectories.dump"


def run_case(case: DemCase, out_dir, *, duration: float, equilibrate: float = 0.4, blocks: int = 8,
             sample_interval: float = 0.05, initial=None, progress: bool = True, dump_every: int | None = None) -> dict:
    """Run the cell for ``duration`` σ/U (the first fraction ``equilibrate`` of it discarded),
    sampling every ``sample_interval`` σ/U into ``blocks`` production blocks; writes
    ``in.lammps``, ``log.lammps`` and ``dem_blocks.json`` to ``out_dir`` and returns the raw
    record (what :func:`granulex.apps.dem.reduce.reduce` reads). With ``dump_every`` N,
    LAMMPS also writes the flow spheres' positions every N steps of production to
    ``trajectories.dump`` (``dump custom``: id x y z), with its sidecar ``trajectories.json``
    (:mod:`granulex.io.lammps_dump`)."""
    if dump_every is not None and dump_every < 1:
        raise SceneError("--dump-every", dump_every, "a positive number of time steps")
    if not 0.0 <= equilibrate < 1.0:
        raise SceneError("--equilibrate", equilibrate, "a fraction of the run in [0, 1)")
    if blocks < 2:
        raise SceneError("--blocks", blocks, "at least 2 production blocks")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(case.seed)
    every = max(1, int(round(sample_interval / case.dt)))
    n_samples = int(round(duration / (every * case.dt)))
    n_equil = int(round(equilibrate * n_samples))
    per_block = (n_samples - n_equil) // blocks
    if per_block < 1:
        raise SceneError("--time", duration, f"a run long enough for {blocks} blocks of samples every "
                                             f"{sample_interval} σ/U")
    lmp = load_lammps(log=str(out / "log.lammps"))
    setup = lammps_commands(case)
    lmp.commands_list(setup)
    n_atoms = _create(lmp, case, rng, initial)
    walls = lammps_wall_commands(case)
    lmp.commands_list(walls)
    lmp.command(f"fix wallforce all ave/time 1 {every} {every} v_wf0 v_wf1 v_wf2 v_wf3")
    (out / "in.lammps").write_text("# granulex dem: the cell's LAMMPS commands; atoms are created from Python\n"
                                   "# (lammps.create_atoms) between the two parts\n" + "\n".join(setup + walls) + "\n")
    bins = Bins(case)
    record = {"case": case.describe(), "bins": {"edges": bins.edges.tolist(), "width": bins.width},
              "steps_per_sample": every, "sample_interval": every * case.dt, "equilibration_samples": n_equil,
              "blocks": [], "overlap_max": 0.0, "lammps_version": lmp.version()}
    total_steps = n_samples * every
    bar = _Progress(total_steps, progress, case.title)
    block = Block(len(bins.centres))
    started = clock.perf_counter()
    lmp.command("run 0")
    for k in range(n_samples):
        if k == n_equil and dump_every:
            _start_dump(lmp, case, out, dump_every)
            record["dump"] = {"file": DUMP_FILE, "every_steps": dump_every, "first_step": k * every}
        # a run after a new dump command sets up again (pre yes) so that LAMMPS opens it
        lmp.command(f"run {every} pre {'yes' if k == n_equil and dump_every else 'no'} post no")
        force = np.array([lmp.extract_fix("wallforce", 0, 1, i) for i in range(4)])
        if k >= n_equil:
            # LAMMPS reorders its atoms (spatial sorting): read the types with the positions
            types = np.asarray(lmp.numpy.extract_atom("type"))[:n_atoms]
            flow = types == 1
            x = np.asarray(lmp.numpy.extract_atom("x"))[:n_atoms]
            v = np.asarray(lmp.numpy.extract_atom("v"))[:n_atoms]
            block.add(bins.index(x[flow, 1]), v[flow])
            block.force += force * every * case.dt
            block.force_time += every * case.dt
            if (k - n_equil) % OVERLAP_EVERY == 0:
                record["overlap_max"] = max(record["overlap_max"], _overlap_now(case, x, types))
            if block.samples == per_block and len(record["blocks"]) < blocks:
                record["blocks"].append(block.to_dict())
                block = Block(len(bins.centres))
        bar.update(every, "equilibrating" if k < n_equil else f"block {min(len(record['blocks']) + 1, blocks)}/{blocks}")
    bar.close()
    record["wall_time_s"] = clock.perf_counter() - started
    record["time_steps"] = total_steps
    record["simulated_time"] = total_steps * case.dt
    if dump_every:
        lmp.command("undump trajectories")  # closes (flushes) the file
    lmp.close()
    (out / "dem_blocks.json").write_text(json.dumps(record))
    return record


def _start_dump(lmp, case: DemCase, out: Path, every: int) -> None:
    """LAMMPS writes the flow spheres' positions (wrapped into the periodic cell, sorted by id)
    every ``every`` steps from now on; the sidecar says what the numbers are in SI: lengths in
    σ, times in σ/U (LAMMPS lj units of this cell), granulex's axes being LAMMPS's (x the flow
    direction, y normal to the walls, from the bottom wall's bump centres, z periodic)."""
    path = out / DUMP_FILE
    lmp.command(f"dump trajectories flow custom {every} \"{path}\" id x y z")
    lmp.command("dump_modify trajectories sort id format float %.10g")
    sigma, U = case.scales["sigma_m"], case.scales["U_m_per_s"]
    y0, y1 = case.y_flow
    write_sidecar(path, length_unit_m=sigma, time_unit_s=sigma / U, timestep=case.dt, dump_every=every,
                  diameter=1.0, axes={"x": "x", "y": "y", "z": "z"},
                  notes={"lammps_units": "lj (sigma = m = U = 1)", "group": "flow spheres (LAMMPS type 1)",
                         "axes_meaning": {"x": "streamwise, periodic", "y": "wall-normal, 0 at the bottom wall's bump "
                                          "centres", "z": "depth, periodic"},
                         "flow_boundaries_y": [y0, y1], "title": case.title})


def _overlap_now(case, x, types) -> float:
    return max_overlap(case, x[types == 1], [x[types == 2], x[types == 3]])


class _Progress:
    """The run's progress: a tqdm bar on a terminal, else a plain line at every tenth of the
    run (logs stay readable); nothing when disabled (``granulex --quiet``)."""

    def __init__(self, total, enabled, title):
        self.total, self.done, self.enabled, self.title = total, 0, enabled, (title or "DEM")[:40]
        self.bar = None
        self.stage = ""
        self.next_line = total / 10.0
        self.started = clock.perf_counter()
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="step", unit_scale=True, desc=self.title, mininterval=1.0,
                            file=sys.stderr)

    def update(self, steps, stage):
        self.done += steps
        if self.bar is not None:
            self.bar.update(steps)
            self.bar.set_postfix_str(stage, refresh=False)
        elif self.enabled and self.done >= self.next_line:
            self.next_line += self.total / 10.0
            rate = self.done / max(clock.perf_counter() - self.started, 1e-9)
            print(f"{self.title}: {100 * self.done / self.total:3.0f} % of {self.total:,} steps ({stage}), "
                  f"{rate:,.0f} steps/s", file=sys.stderr, flush=True)

    def close(self):
        if self.bar is not None:
            self.bar.close()

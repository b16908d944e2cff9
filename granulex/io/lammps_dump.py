"""LAMMPS text dumps of particle trajectories and their granulex sidecar (layer io).

``granulex dem --dump-every N`` has LAMMPS write the flow spheres' positions (``dump custom``
with the columns id x y z) and writes beside the dump a sidecar, ``<dump stem>.json``, with
what a reader needs to put them in SI and in granulex's axes::

    {"format": "granulex-lammps-dump-sidecar", "version": 1, "dump": "trajectories.dump",
     "columns": ["id", "x", "y", "z"], "length_unit_m": σ, "time_unit_s": σ/U,
     "timestep": Δt (LAMMPS time units), "dump_every_steps": N,
     "axes": {"x": "x", "y": "y", "z": "z"},   # granulex axis -> LAMMPS column
     "diameter": 1.0 (LAMMPS length units), ...}

granulex's axes: x streamwise, y wall-normal, z the depth behind the window.

The text format read is the documented one of ``dump atom/custom`` (no small established
reader is a dependency: ASE and MDAnalysis are heavy for this), frame after frame::

    ITEM: TIMESTEP            (ITEM: UNITS and ITEM: TIME, if dump_modify adds them, are skipped)
    <step>
    ITEM: NUMBER OF ATOMS
    <n>
    ITEM: BOX BOUNDS pp ff pp (orthogonal boxes only; 'p' marks a periodic axis)
    <lo> <hi>   three lines
    ITEM: ATOMS id x y z ...  (x y z, or unwrapped xu yu zu)
    n lines

Anything else is bad input: one :class:`OptionError` naming the file, the line and what was
expected.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from attrs import define

from ..core.errors import MISSING, OptionError

DUMP_SUFFIXES = (".dump", ".lammpstrj")
SIDECAR_FORMAT = "granulex-lammps-dump-sidecar"
SIDECAR_VERSION = 1
AXES = ("x", "y", "z")


def is_dump(source) -> bool:
    """A LAMMPS dump file (by its suffix) or a directory holding one (a ``granulex dem`` output)."""
    try:
        p = Path(source)
    except TypeError:
        return False
    if p.suffix.lower() in DUMP_SUFFIXES:
        return True
    return p.is_dir() and bool(_dumps_in(p))


def _dumps_in(directory: Path) -> list[Path]:
    return sorted(q for q in directory.iterdir() if q.suffix.lower() in DUMP_SUFFIXES and q.is_file())


def sidecar_path(dump: Path) -> Path:
    return dump.with_suffix(".json")


def write_sidecar(dump, *, length_unit_m: float, time_unit_s: float, timestep: float, dump_every: int,
                  diameter: float, axes: dict, notes: dict | None = None) -> Path:
    """Write the sidecar of ``dump`` (see the module docstring); returns its path."""
    dump = Path(dump)
    record = {"format": SIDECAR_FORMAT, "version": SIDECAR_VERSION, "dump": dump.name, "columns": ["id", *AXES],
              "length_unit_m": length_unit_m, "time_unit_s": time_unit_s, "timestep": timestep,
              "timestep_s": timestep * time_unit_s, "dump_every_steps": dump_every, "axes": dict(axes),
              "diameter": diameter, "diameter_m": diameter * length_unit_m, **(notes or {})}
    path = sidecar_path(dump)
    path.write_text(json.dumps(record, indent=2))
    return path


@define(frozen=True)
class DumpTrajectories:
    """Trajectories of a dump in SI and granulex's axes: times t [s], ids, positions xyz [m]
    (rows in file order), each axis's periodic (lo, length) [m] or None, and the sphere
    diameter [m] if the sidecar gives it."""

    path: Path
    t: np.ndarray
    ids: np.ndarray
    xyz: np.ndarray
    periods: tuple
    diameter: float | None


def find_dump(source) -> Path:
    """The dump file of SOURCE: the file itself, or the only dump in a directory."""
    p = Path(source)
    if p.is_dir():
        found = _dumps_in(p)
        if len(found) != 1:
            raise OptionError("SOURCE", str(p), f"a directory holding one LAMMPS dump (*.dump or *.lammpstrj), not "
                                                f"{len(found)}")
        return found[0]
    if not p.is_file():
        raise OptionError("SOURCE", str(p), "an existing LAMMPS dump file")
    return p


def _read_sidecar(path: Path) -> dict:
    try:
        record = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise OptionError("SOURCE", str(path), f"a readable JSON sidecar of the LAMMPS dump ({err})") from None
    if not isinstance(record, dict) or record.get("format") != SIDECAR_FORMAT:
        raise OptionError("SOURCE", str(path), f"a sidecar with \"format\": \"{SIDECAR_FORMAT}\"")
    try:
        axes = record["axes"]
        units = float(record["length_unit_m"]), float(record["time_unit_s"]) * float(record["timestep"])
        if sorted(axes) != list(AXES) or sorted(axes.values()) != list(AXES):
            raise ValueError(f"axes {axes!r} is not a permutation of x, y, z")
        if not all(u > 0 for u in units):
            raise ValueError("length_unit_m, time_unit_s and timestep must be positive")
    except (KeyError, TypeError, ValueError) as err:
        raise OptionError("SOURCE", str(path), f"a sidecar with length_unit_m, time_unit_s, timestep and axes ({err})") from None
    return record


def read_lammps_dump(source, *, length_unit: float | None = None, timestep: float | None = None) -> DumpTrajectories:
    """The trajectories of a LAMMPS text dump (a file, or a directory holding one) in SI.

    The units come from the sidecar ``<stem>.json``; ``length_unit`` [m] and ``timestep`` [s]
    (one LAMMPS length unit and one time step in SI) override it, and are required without
    one. Without a sidecar the axes are LAMMPS's (x, y, z) and the diameter is unknown."""
    dump = find_dump(source)
    side = sidecar_path(dump)
    record = _read_sidecar(side) if side.is_file() else None
    if record is None:
        missing = [name for name, v in (("--length-unit", length_unit), ("--timestep", timestep)) if v is None]
        if missing:
            raise OptionError(" and ".join(missing), MISSING, f"the units of the LAMMPS dump {dump} in SI (e.g. "
                                                              f"'1 mm' and '1e-5 s' for one length unit and one time "
                                                              f"step): it has no sidecar {side.name}")
        axes = {a: a for a in AXES}
    else:
        axes = record["axes"]
    L = length_unit if length_unit is not None else float(record["length_unit_m"])
    dt = timestep if timestep is not None else float(record["time_unit_s"]) * float(record["timestep"])
    steps, ids, pos, boxes = _parse(dump)
    col = [AXES.index(axes[a]) for a in AXES]  # granulex axis -> LAMMPS column
    periods = tuple((boxes[c][0] * L, (boxes[c][1] - boxes[c][0]) * L) if boxes[c][2] else None for c in col)
    diameter = float(record["diameter"]) * L if record is not None and "diameter" in record else None
    return DumpTrajectories(dump, steps * dt, ids, pos[:, col] * L, periods, diameter)


def _parse(path: Path):
    """(step of each row, id, LAMMPS x y z, box [(lo, hi, periodic)] of the first frame)."""
    try:
        lines = path.read_text().splitlines()
    except UnicodeDecodeError:
        raise OptionError("SOURCE", str(path), "a LAMMPS text dump (this is not text)") from None
    except OSError as err:
        raise OptionError("SOURCE", str(path), f"a readable LAMMPS dump ({err.strerror})") from None

    def bad(i, what):
        found = repr(lines[i][:60]) if i < len(lines) else "the end of the file"
        return OptionError("SOURCE", str(path), f"a LAMMPS text dump: line {i + 1}: {what}, found {found}")

    def number(i, kind=int):
        try:
            return kind(lines[i].split()[0]) if len(lines[i].split()) == 1 else kind("")
        except (ValueError, IndexError):
            raise bad(i, f"one {'integer' if kind is int else 'number'}") from None

    steps, ids, pos, box = [], [], [], None
    i = 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        if lines[i].strip() != "ITEM: TIMESTEP":
            raise bad(i, "'ITEM: TIMESTEP'")
        step = number(i + 1)
        i += 2
        while i < len(lines) and lines[i].strip() in ("ITEM: UNITS", "ITEM: TIME"):
            i += 2
        if i >= len(lines) or lines[i].strip() != "ITEM: NUMBER OF ATOMS":
            raise bad(i, "'ITEM: NUMBER OF ATOMS'")
        n = number(i + 1)
        i += 2
        head = lines[i].split() if i < len(lines) else []
        if head[:3] != ["ITEM:", "BOX", "BOUNDS"] or len(head) != 6:
            raise bad(i, "'ITEM: BOX BOUNDS' with three boundary flags (an orthogonal box)")
        bounds = []
        for k in range(3):
            try:
                lo, hi = (float(v) for v in lines[i + 1 + k].split())
            except (ValueError, IndexError):
                raise bad(i + 1 + k, "the two numbers lo hi of a box bound") from None
            bounds.append((lo, hi, head[3 + k] == "pp"))
        box = box or bounds
        i += 4
        head = lines[i].split() if i < len(lines) else []
        if head[:2] != ["ITEM:", "ATOMS"]:
            raise bad(i, "'ITEM: ATOMS' and its columns")
        cols = head[2:]
        try:
            idx = [cols.index("id")] + [cols.index(c) if c in cols else cols.index(c + "u") for c in AXES]
        except ValueError:
            raise bad(i, "columns id and x y z (or xu yu zu)") from None
        block = lines[i + 1:i + 1 + n]
        if len(block) < n:
            raise bad(i + 1 + len(block), f"{n} atom lines (ITEM: NUMBER OF ATOMS)")
        try:
            table = np.array([r.split() for r in block], dtype=float)
            if table.ndim != 2 or table.shape[1] != len(cols):
                raise ValueError
        except ValueError:
            rows = [k for k, r in enumerate(block) if len(r.split()) != len(cols)] or [0]
            raise bad(i + 1 + rows[0], f"{len(cols)} numbers ({' '.join(cols)})") from None
        if not np.all(np.isfinite(table[:, idx])) or np.any(table[:, idx[0]] != np.round(table[:, idx[0]])):
            raise bad(i + 1, "finite positions and whole-number ids")
        steps.append(np.full(n, step))
        ids.append(table[:, idx[0]].astype(np.int64))
        pos.append(table[:, idx[1:]])
        i += 1 + n
    if not steps:
        raise OptionError("SOURCE", str(path), "a LAMMPS text dump with at least one frame (the file is empty)")
    return np.concatenate(steps), np.concatenate(ids), np.concatenate(pos), box

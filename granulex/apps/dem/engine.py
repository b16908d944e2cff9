"""Loading LAMMPS (PyPI ``lammps``) with the MPI library of PyPI ``mpich`` (the ``dem`` extra).

The wheel's ``liblammps.so`` links ``libmpi.so.12`` but carries no run path to it: mpich's
wheel puts the library in ``<prefix>/lib`` (the environment's own lib directory), which
is not on the loader path, so ``import lammps`` followed by ``lammps()`` fails with
"libmpi.so.12: cannot open shared object file". :func:`load_lammps` preloads that library
with ``RTLD_GLOBAL`` before LAMMPS is opened, so nothing has to be exported. For the
``lmp`` executable in a shell, export ``LD_LIBRARY_PATH="$(python -c 'import sys; print(sys.prefix)')/lib"``
(:func:`mpi_library_dir` prints it).
"""

from __future__ import annotations

import ctypes
import glob
import os
import sys
from functools import cache

from ...core.errors import InputError

MPI_SONAME = "libmpi.so.12"
INSTALL_HINT = 'pip install "granulex[dem]" (PyPI lammps and mpich)'


class DemUnavailable(InputError):
    """The ``dem`` extra is not installed, or its libraries cannot be loaded (bad input to
    ``granulex dem``: one line and exit code 2)."""

    def __init__(self, reason: str):
        super().__init__("granulex dem", "LAMMPS", f"a usable LAMMPS: {reason}")


def mpi_library_dir() -> str | None:
    """The directory holding mpich's ``libmpi.so.12``: ``<sys.prefix>/lib`` for the PyPI
    wheel, or any directory of ``LD_LIBRARY_PATH`` that has it; None if none does."""
    candidates = [os.path.join(sys.prefix, "lib"), os.path.join(sys.base_prefix, "lib")]
    candidates += [p for p in os.environ.get("LD_LIBRARY_PATH", "").split(os.pathsep) if p]
    for d in candidates:
        if glob.glob(os.path.join(d, MPI_SONAME)):
            return d
    return None


@cache
def _preload_mpi() -> str:
    d = mpi_library_dir()
    if d is None:
        raise DemUnavailable(f"the MPI library {MPI_SONAME} was not found in {sys.prefix}/lib or on "
                             f"LD_LIBRARY_PATH; {INSTALL_HINT}")
    path = os.path.join(d, MPI_SONAME)
    ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    return path


def unavailable_reason() -> str | None:
    """Why the DEM bridge cannot run here (None if it can): for skipping tests and for the CLI."""
    try:
        import lammps  # noqa: F401
    except ImportError:
        return f"the Python module lammps is not installed; {INSTALL_HINT}"
    try:
        _preload_mpi()
        lmp = load_lammps()
        missing = [s for s in (("pair", "granular"), ("fix", "wall/gran"), ("fix", "move")) if not lmp.has_style(*s)]
        lmp.close()
    except (OSError, DemUnavailable) as err:
        return f"LAMMPS cannot be loaded: {err}"
    if missing:
        return f"this LAMMPS build lacks the GRANULAR styles {missing}"
    return None


def load_lammps(log: str | None = None):
    """A LAMMPS instance (serial: one MPI rank, one OpenMP thread), screen output off."""
    _preload_mpi()
    try:
        from lammps import lammps
    except ImportError as err:
        raise DemUnavailable(f"the Python module lammps is not installed; {INSTALL_HINT}") from err
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    return lammps(cmdargs=["-screen", "none", "-log", log or "none", "-nocite"])

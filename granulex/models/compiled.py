"""The compiled kernels of the single-species 1-D model, and the banded solver of every 1-D
model.

``granulex.models._fv1d_native`` is a C extension built when granulex is installed
(setup.py; optional: without a compiler granulex installs all the same). It evaluates the
residual of :class:`~granulex.models.single_1d.SingleSpecies1D` and its exact banded Jacobian
in one pass, calling the node-local kernels that granulex.symbolic.fused generated from the
closures', walls' and effects' sympy forms (``_generated/fv1d_kernels.h``, indexed by
``_generated/fv1d_tables.py``), and solves band systems by LU with partial pivoting.

A model uses it when everything its problem evaluates has a compiled form: the closures
(by class), both bounding walls and the side walls (:func:`~granulex.physics.boundaries.
compiled_form_of`), every evaluated effect (by class, with the transport closure), no field
added by an effect and no imposed plane. Otherwise — a user's closure, wall or effect, the
gas pack's fields — it evaluates its Python residual with complex-step Jacobians, exactly as
before, and says why in :func:`compiled_kernel`'s reason (shown in a solution's provenance).
Setting the environment variable ``GRANULEX_KERNELS=python`` makes every model do so.
"""

from __future__ import annotations

import os
import weakref

import numpy as np

from ..physics import eos
from ..physics.boundaries import compiled_form_of
from ._generated import fv1d_tables as tables

SOURCES = ("_native/fv1d_native.c", "_generated/fv1d_kernels.h")  # relative to this package, as in setup.py


def _installed_extension():
    """The extension of an installed granulex elsewhere on sys.path, for a source checkout
    imported first (``python -m pytest`` from the repository root beside an installed copy,
    as CI runs), or None."""
    import importlib.machinery
    import importlib.util
    import sys
    from pathlib import Path

    here = Path(__file__).resolve().parent
    for entry in sys.path:
        folder = (Path(entry or ".") / "granulex" / "models").resolve()
        if folder == here:
            continue
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            candidate = folder / f"_fv1d_native{suffix}"
            if candidate.is_file():
                spec = importlib.util.spec_from_file_location(f"{__package__}._fv1d_native", candidate)
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                return module
    return None


def _sources_digest():
    """SHA-256 of the extension's sources beside this file (a source checkout), or None."""
    import hashlib
    from pathlib import Path

    here = Path(__file__).resolve().parent
    paths = [here / f for f in SOURCES]
    if not all(p.is_file() for p in paths):
        return None  # an installed wheel: its extension was built from its own sources
    return hashlib.sha256(b"".join(p.read_bytes() for p in paths)).hexdigest()


def _load_native():
    try:
        from . import _fv1d_native as module
    except ImportError as err:  # not built here: a source checkout, or no compiler at install time
        module = _installed_extension()
        if module is None:
            return None, f"the compiled extension granulex.models._fv1d_native is not built ({err})"
    digest = _sources_digest()
    if digest is not None and getattr(module, "SOURCES_SHA256", None) != digest:
        return None, ("the compiled extension was built from other kernel sources than these (rebuild it: "
                      "pip install .)")
    return module, ""


native, NATIVE_MISSING = _load_native()

ENVIRONMENT = "GRANULEX_KERNELS"  # "python": always the Python residual and complex-step Jacobian
N_WALL_PARAMETERS = 6


def qualified_name(obj) -> str:
    cls = obj if isinstance(obj, type) else type(obj)
    return f"{cls.__module__}.{cls.__qualname__}"


def python_kernels_requested() -> bool:
    return os.environ.get(ENVIRONMENT, "").strip().lower() == "python"


def _wall(wall, where: str):
    form = compiled_form_of(wall)
    if form is None or form[0] not in tables.WALLS:
        return None, f"the {where} ({qualified_name(wall)}) has no compiled form"
    index, count = tables.WALLS[form[0]]
    params = [float(x) for x in form[1]]
    if len(params) != count:
        return None, f"the {where}'s compiled form {form[0]!r} has {len(params)} parameters, not {count}"
    return (index, params + [0.0] * (N_WALL_PARAMETERS - count)), ""


class CompiledKernel:
    """The residual and exact banded Jacobian of one single-species model on one grid, in C."""

    def __init__(self, plan, n_unknowns: int, band: int, n_effects: int):
        self._plan = plan
        self._shape = (2 * band + 1, n_unknowns)
        self._n_effects = n_effects

    def residual(self, z):
        """R(z). The Jacobian at z is evaluated in the same pass (it costs a third more) and
        kept: Newton asks for it at the iterate its line search has just accepted."""
        z = np.array(z, dtype=float)
        R = np.empty(z.size)
        ab = np.empty(self._shape)
        native.evaluate(self._plan, z, R, ab)
        self._last = (z, ab)
        return R

    def budget(self, z) -> np.ndarray:
        """r Q through the walls at x = 0 and x = H, then the r-weighted volume integral of
        each evaluated effect's energy sources, in the model's effect order."""
        out = np.empty(2 + self._n_effects)
        native.budget(self._plan, np.ascontiguousarray(z, dtype=float), out)
        return out

    def nodes(self, z):
        """T, √T, P and ν at the nodes (the equation of state inverted in C)."""
        out = np.empty((4, z.size // 4))
        native.nodes(self._plan, np.ascontiguousarray(z, dtype=float), out)
        return out

    def jacobian(self, z):
        """The Jacobian at z in the band storage of scipy.linalg.solve_banded (:func:`band_solver`)."""
        last = getattr(self, "_last", None)
        if last is not None and np.array_equal(last[0], z):
            return last[1].copy()
        R = np.empty(z.size)
        ab = np.empty(self._shape)
        native.evaluate(self._plan, np.ascontiguousarray(z, dtype=float), R, ab)
        return ab


_SPECS: dict = {}  # id(problem) -> (weak reference to it, its kernel parameters or why it has none)


def compiled_kernel(model) -> tuple[CompiledKernel | None, str]:
    """(the compiled kernel of a single-species 1-D ``model``, "") or (None, why not)."""
    if native is None:
        return None, NATIVE_MISSING
    if python_kernels_requested():
        return None, f"{ENVIRONMENT}=python"
    pb = model.problem
    cached = _SPECS.get(id(pb))
    if cached is None or cached[0]() is not pb:
        cached = (weakref.ref(pb, lambda _, key=id(pb): _SPECS.pop(key, None)), kernel_parameters(model))
        _SPECS[id(pb)] = cached
    spec = cached[1]
    if isinstance(spec, str):
        return None, spec
    ints, doubles, n_effects = spec
    ints = np.concatenate([[model.n], ints]).astype(np.intc)
    plan = native.plan(ints, doubles, *(np.ascontiguousarray(a, dtype=float) for a in (
        model.r, model.rf, model.volume, np.broadcast_to(model.h, (model.n,)))))
    return CompiledKernel(plan, (model.n + 1) * model.nf, model.band, n_effects), ""


def kernel_parameters(model):
    """The grid-independent parameters of the compiled kernel of ``model``'s problem (integers,
    doubles, number of effects), or why it has none (a str)."""
    pb = model.problem
    if model.extra_fields:
        return f"the fields {', '.join(model.extra_fields)} added by effects have no compiled form"
    if model.planes:
        return "imposed planes have no compiled form"
    closure = tables.CLOSURES.get((qualified_name(pb.radial_distribution), qualified_name(pb.transport)))
    if closure is None:
        return (f"the closures {qualified_name(pb.radial_distribution)} with {qualified_name(pb.transport)} "
                "have no compiled form")
    effects, reads = [], set()
    for eff in model.effects:
        entry = tables.EFFECTS.get((qualified_name(eff), qualified_name(pb.transport)))
        if entry is None:
            return f"the effect {eff.name!r} ({qualified_name(eff)}) has no compiled form"
        effects.append(entry[0])
        reads |= set(entry[1])
    walls = []
    for wall, name in zip(pb.walls, pb.wall_names):
        form, why = _wall(wall, f"wall {name!r}")
        if form is None:
            return why
        walls.append(form)
    sides = []
    if reads & {"S0", "Q0", "S1", "Q1"}:
        if len(pb.side_walls) > 2:
            return "more than two side walls"
        for k, wall in enumerate(pb.side_walls):
            form, why = _wall(wall, f"side wall {k}")
            if form is None:
                return why
            sides.append(form)
    side_kinds = [s[0] for s in sides] + [0] * (2 - len(sides))
    side_params = [s[1] for s in sides] + [[0.0] * N_WALL_PARAMETERS] * (2 - len(sides))
    ints = np.array([closure, walls[0][0], walls[1][0], len(sides), *side_kinds, len(effects), *effects])
    params = {"e_eff": pb.e_eff, "Fr": pb.Fr, "W": pb.W if pb.W is not None else np.inf}
    doubles = np.array([pb.nu_bar, 1.0 / (pb.R_bar * pb.H), *pb.wall_speeds, *(params[k] for k in tables.PARAMETERS),
                        *walls[0][1], *walls[1][1], *side_params[0], *side_params[1]])
    if np.iscomplexobj(doubles):  # e.g. a cross section inside another model's complex-step Jacobian
        return "complex-valued parameters have no compiled form"
    return ints, doubles.astype(float), len(effects)


def volume_fraction(problem, p_over_T):
    """ν from P/(ρ_s T): :func:`granulex.physics.eos.volume_fraction`, with the inversion in C
    when the problem's closures have a compiled form (the same safeguarded Newton iteration;
    a complex argument gets the same one-step correction, exact for complex steps)."""
    index = None if native is None or python_kernels_requested() else tables.CLOSURES.get(
        (qualified_name(problem.radial_distribution), qualified_name(problem.transport)))
    if index is None:
        return eos.volume_fraction(problem, p_over_T)
    target = np.real(p_over_T)
    if target.ndim > 1 and np.array_equal(target, np.broadcast_to(target[0], target.shape)):
        target = target[0]  # a batch of complex-step perturbations shares one real state
    target = np.ascontiguousarray(target, dtype=float)
    nu, value, slope = np.empty_like(target), np.empty_like(target), np.empty_like(target)
    native.invert(index, target, nu, value, slope)
    if np.iscomplexobj(p_over_T):
        return nu + (p_over_T - value) / slope
    return nu


def band_solver(ab, band: int):
    """A solver of A x = rhs for A in the band storage of scipy.linalg.solve_banded (``band``
    sub- and super-diagonals): the compiled LU when it is built, else scipy's (LAPACK gbsv).
    A singular matrix raises numpy.linalg.LinAlgError."""
    if native is not None:
        ab = np.ascontiguousarray(ab, dtype=float)

        def solve(rhs):
            x = np.array(rhs, dtype=float, copy=True)
            if native.band_solve(ab, band, x):
                raise np.linalg.LinAlgError("singular matrix")
            return x

        return solve
    from scipy.linalg import solve_banded  # ~0.3 s to import: only without the extension

    return lambda rhs: solve_banded((band, band), ab, rhs)

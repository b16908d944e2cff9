"""The layer contract of docs/architecture.md, over every import (function-local ones too).

Layers, each importing only those below it: core < physics < models < solvers < io < apps.
The side branch granulex.symbolic / granulex.verification (sympy derivations, independent
quadratures) sits on core and physics. Physics packs (granulex.gas, granulex.mixture, granulex.development) and
the plug-in packages (closures/ → granulex.closures, geometries/ → granulex.geometries) may
use the layers, but no module of core, physics, models, solvers or io imports them, nor
apps, nor the side branch, nor sympy.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = {"granulex": ROOT / "granulex", "granulex.closures": ROOT / "closures",
            "granulex.geometries": ROOT / "geometries"}
LAYERS = ("granulex.core", "granulex.physics", "granulex.models", "granulex.solvers", "granulex.io",
          "granulex.apps")
SIDE = ("granulex.symbolic", "granulex.verification")
PACKS = ("granulex.gas", "granulex.mixture", "granulex.development", "granulex.closures", "granulex.geometries")


def _modules() -> dict[str, Path]:
    mods = {}
    for pkg, folder in PACKAGES.items():
        for f in folder.rglob("*.py"):
            parts = [p for p in f.relative_to(folder).with_suffix("").parts if p != "__init__"]
            mods[".".join([pkg, *parts])] = f
    return mods


MODULES = _modules()


def _owner(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def imports(module: str) -> set[str]:
    """Every module ``module`` imports, anywhere in its body (third-party names kept as written)."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                pkg = package
                for _ in range(node.level - 1):
                    pkg = pkg.rpartition(".")[0]
                base = f"{pkg}.{base}" if base else pkg
            for a in node.names:  # "from pkg import module" imports that module
                out.add(f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base)
    return out


GRAPH = {m: {_owner(t) or t for t in imports(m)} - {m} for m in MODULES}


def _group(module: str) -> str:
    for prefix in (*LAYERS, *SIDE, *PACKS, "granulex.baselines", "granulex.examples"):
        if module == prefix or module.startswith(prefix + "."):
            return prefix
    return module  # granulex itself (the lazy facade)


def test_no_import_cycle():
    """Tarjan's strongly connected components of the whole graph: none has two modules (a
    package's __init__ and its own modules aside)."""
    index, low, stack, on, cycles, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10_000)

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in GRAPH.get(v, ()):
            if w not in MODULES:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            real = [m for m in component if MODULES[m].name != "__init__.py"]
            if len(real) > 1:
                cycles.append(sorted(real))

    for v in MODULES:
        if v not in index:
            visit(v)
    assert cycles == []


@pytest.mark.parametrize("layer", LAYERS[:-1])
def test_lower_layers_import_only_layers_below_and_never_a_pack_apps_the_side_branch_or_sympy(layer):
    allowed = set(LAYERS[: LAYERS.index(layer) + 1])
    offenders = []
    for module, targets in GRAPH.items():
        if _group(module) != layer:
            continue
        for target in targets:
            if target.split(".")[0] == "sympy":
                offenders.append(f"{module} imports sympy")
            elif target.startswith("granulex") and _group(target) not in allowed:
                offenders.append(f"{module} imports {target}")
    assert offenders == []


def test_the_side_branch_sits_on_core_and_physics_only():
    offenders = [f"{m} imports {t}" for m, targets in GRAPH.items() if _group(m) in SIDE for t in targets
                 if t.startswith("granulex") and _group(t) not in {"granulex.core", "granulex.physics", *SIDE}]
    assert offenders == []


def test_packs_and_plugins_never_import_apps_and_bundled_plugins_never_sympy():
    offenders = [f"{m} imports {t}" for m, targets in GRAPH.items() if _group(m) in PACKS for t in targets
                 if _group(t) == "granulex.apps"
                 or (_group(m) in ("granulex.closures", "granulex.geometries", "granulex.gas", "granulex.mixture",
                                   "granulex.development")
                     and (t.split(".")[0] == "sympy" or _group(t) in SIDE))]
    assert offenders == []


def test_importing_granulex_imports_nothing_else_of_it():
    code = "import sys, granulex\nprint(sorted(m for m in sys.modules if m.startswith(('granulex.', 'numpy', 'pint'))))"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert out.strip() == "[]"


def test_a_closed_form_wall_scene_loads_and_solves_without_scipy_special():
    # scipy.special (~0.2 s to import) is for the quadrature wall fluxes only: a scene whose walls
    # use the closed forms must not pay for it when it is loaded and solved
    code = ("import sys, granulex\n"
            "granulex.solve(granulex.load_scene('symmetric_couette'))\n"
            "print('scipy.special' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert out.strip() == "False"


def test_solving_every_bundled_scene_imports_no_sympy():
    code = (
        "import sys, warnings\n"
        "import granulex\n"
        "warnings.simplefilter('ignore')\n"
        "granulex.solve(granulex.load_scene('couette_fig3_5'))\n"
        "for name in granulex.example_names():\n"
        "    try:\n"
        "        granulex.solve(granulex.load_scene(name), n=16)\n"
        "    except granulex.ConvergenceError:\n"
        "        pass  # a coarse grid may not converge: what matters is what it imported\n"
        "assert 'sympy' not in sys.modules, sorted(m for m in sys.modules if m.startswith('granulex'))\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)

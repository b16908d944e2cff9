"""What starting granulex costs: ``granulex bench --startup``.

Each step runs in a fresh interpreter (the costs are those of a first use), several times;
the median wall time is reported, with its ratio to an empty interpreter and to importing
numpy, measured in the same run. Steps: the interpreter alone; the libraries granulex
could load (numpy, scipy's banded solver, pint with its registry, sympy, matplotlib's
figure and Agg canvas); ``import granulex``; loading a bundled scene (pint's registry is
built here); the first solve; and ``granulex run`` end to end, with and without its picture. Whether the first solve imported sympy is reported too. The
CPU time (user + system) of each child is reported beside its wall time: on a machine shared
with other jobs the wall time also counts the waiting for a core, the CPU time does not.
"""

from __future__ import annotations

import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SCENE = "symmetric_couette"
STEPS = {
    "python (nothing imported)": "pass",
    "import numpy": "import numpy",
    "import scipy.linalg": "import scipy.linalg",
    "import pint + UnitRegistry()": "import pint; pint.UnitRegistry()",
    "import sympy": "import sympy",
    "import matplotlib (Figure + Agg)": "from matplotlib.figure import Figure; "
                                        "from matplotlib.backends.backend_agg import FigureCanvasAgg",
    "import granulex": "import granulex",
    "import granulex + load_scene": f"import granulex; granulex.load_scene({SCENE!r})",
    "import granulex + first solve": f"import granulex; granulex.solve(granulex.load_scene({SCENE!r}))",
}


def _times(argv: list[str]) -> tuple[float, float]:
    """(wall time, CPU time) [s] of one fresh process running ``argv``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def measure(repeats: int = 5, log=print) -> dict:
    """Median wall time and median CPU time [s] of each step over ``repeats`` fresh processes."""
    rows, cpu = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        commands = {name: [sys.executable, "-c", code] for name, code in STEPS.items()}
        run = [sys.executable, "-m", "granulex", "run", SCENE, "--out", str(Path(tmp) / "run")]
        commands["granulex run (CLI, end to end)"] = run
        commands["granulex run --no-plot"] = run + ["--no-plot"]
        for name, argv in commands.items():
            times = [_times(argv) for _ in range(repeats)]
            rows[name] = statistics.median(t[0] for t in times)
            cpu[name] = statistics.median(t[1] for t in times)
            log(f"  {name:36s} {rows[name]:.3f} s (CPU {cpu[name]:.3f} s)", flush=True)
    check = ("import sys, granulex; granulex.solve(granulex.load_scene(%r)); print('sympy' in sys.modules)" % SCENE)
    loaded = subprocess.run([sys.executable, "-c", check], check=True, capture_output=True, text=True).stdout.strip()
    return {"median_s": rows, "cpu_median_s": cpu, "repeats": repeats, "sympy_imported_by_a_solve": loaded == "True",
            "python": sys.version.split()[0]}


def report_markdown(result: dict) -> str:
    rows = result["median_s"]
    empty, numpy = rows["python (nothing imported)"], rows["import numpy"]
    lines = [f"Median of {result['repeats']} fresh processes (python {result['python']}); the interpreter's own "
             "start is included in every row.", "",
             "| step | wall time (s) | CPU time (s) | over the empty interpreter | over import numpy |",
             "| --- | ---: | ---: | ---: | ---: |"]
    cpu = result.get("cpu_median_s", {})
    lines += [f"| {name} | {t:.3f} | {cpu[name]:.3f} | {t / empty:.2f} | {t / numpy:.2f} |" if name in cpu
              else f"| {name} | {t:.3f} | — | {t / empty:.2f} | {t / numpy:.2f} |" for name, t in rows.items()]
    lines += ["", f"A bundled scene's solve imports sympy: {'yes' if result['sympy_imported_by_a_solve'] else 'no'}."]
    return "\n".join(lines) + "\n"


def startup(out_dir, repeats: int = 5) -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    print("start-up costs (fresh processes):", flush=True)
    result = measure(repeats)
    (out / "startup.json").write_text(json.dumps(result, indent=1))
    (out / "startup.md").write_text(report_markdown(result))
    print(report_markdown(result))
    print(f"wrote {out / 'startup.json'}, {out / 'startup.md'}")
    return 0

"""What regenerating the Appendix E matrices costs: ``granulex bench --matrices``.

Each matrix (E.1 viscous dissipation, E.2 viscous drag) is computed twice in one run, from
its default grid (``--quick``: its first rows), serially and through a pool of two processes
(the machine's size this benchmark is written for), after one untimed row; the report gives
both wall times, the speed-up, and whether the two tables agree (an executor must not
change a result). The speed-up of a matrix is bounded by its slowest rows: a drag row takes
from seconds to a minute.
"""

from __future__ import annotations

import csv
import json
import time
from pathlib import Path

from ..progress import note
from .matrices import EXPERIMENTS, default_controls, run_matrix

QUICK_ROWS = 4  # per matrix, with --quick
WORKERS = 2


def _table(path: Path) -> list[list[str]]:
    with open(path, newline="") as fh:
        return list(csv.reader(fh))


def matrices_bench(out_dir, quick: bool = False) -> int:
    """Both matrices, serial against ``WORKERS`` processes; writes matrices.json and
    matrices.md in ``out_dir``."""
    out = Path(out_dir) / "matrices"
    rows = []
    for name, experiment in EXPERIMENTS.items():
        controls = default_controls(experiment)[:QUICK_ROWS] if quick else default_controls(experiment)
        times, tables = {}, {}
        # one row first, untimed: the first solve in a process pays for imports and caches,
        # which the forked workers would inherit and the serial run would not
        run_matrix(name, controls[:1], out=out / "warm-up" / name, executor="serial")
        for executor, workers in (("serial", None), ("processes", WORKERS)):
            where = out / executor / name
            note(f"{name}: {len(controls)} rows, {executor}" + (f" ({workers} workers)" if workers else ""))
            t0 = time.perf_counter()
            matrix = run_matrix(name, controls, out=where, executor=executor, workers=workers)
            times[executor] = time.perf_counter() - t0
            tables[executor] = _table(matrix.write(where)[0])
        rows.append({"matrix": name, "rows": len(controls), "solved": len(matrix.rows) - len(matrix.failed),
                     "serial_s": times["serial"], "processes_s": times["processes"], "workers": WORKERS,
                     "speed_up": times["serial"] / times["processes"],
                     "same_table": tables["serial"] == tables["processes"]})
    (out / "matrices.json").write_text(json.dumps(rows, indent=1))
    lines = [f"# Regenerating the Appendix E matrices: serial against {WORKERS} processes", "",
             "| matrix | rows | solved | serial [s] | processes [s] | speed-up | same table |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['matrix']} | {r['rows']} | {r['solved']} | {r['serial_s']:.1f} | {r['processes_s']:.1f} | "
              f"{r['speed_up']:.2f}× | {'yes' if r['same_table'] else 'NO'} |" for r in rows]
    (out / "matrices.md").write_text("\n".join(lines) + "\n")
    for r in rows:
        print(f"{r['matrix']}: {r['rows']} rows, serial {r['serial_s']:.1f} s, {WORKERS} processes "
              f"{r['processes_s']:.1f} s: speed-up {r['speed_up']:.2f}×, tables "
              f"{'identical' if r['same_table'] else 'DIFFER'}")
    print(f"wrote {out / 'matrices.json'}, {out / 'matrices.md'}")
    return 0 if all(r["same_table"] for r in rows) else 1

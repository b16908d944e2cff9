"""``granulex verify walls``: every wall equation of Chapter 2, derived and compared.

Collects the reports of the symbolic modules (§2.1 bumpy, §2.2 flat, §2.3-2.4 bumpy
frictional — whichever are present) into one list of
``{"equation", "status": "agrees" | "differs", "detail", "source"}``, and compares the
statuses with the record in ``expected_status.json``: a derivation that used to agree and
no longer does is a regression (exit code 1).
"""

from __future__ import annotations

import importlib
import json
from pathlib import Path

REPORTS = (
    ("granulex.symbolic.report", "bumpy_report", "§2.1 bumpy frictionless walls"),
    ("granulex.symbolic.flat_report", "report", "§2.2 flat frictional walls"),
    ("granulex.symbolic.bumpy_frictional", "bumpy_frictional_report", "§2.3-2.4 bumpy frictional walls"),
)
EXPECTED = Path(__file__).with_name("expected_status.json")


def _sort_key(eq: str):
    head, _, tail = eq.partition(".")
    return (not head.isdigit(), head, int("".join(c for c in tail if c.isdigit()) or 0), eq)


def wall_report(each=iter) -> list[dict]:
    """Every equation's row, from each report of REPORTS (``each`` wraps their sequence, e.g. to
    show progress: the derivations take tens of seconds)."""
    rows = []
    for module, func, source in each(REPORTS):
        try:
            mod = importlib.import_module(module)
        except ModuleNotFoundError:
            continue
        for row in getattr(mod, func)():
            rows.append({"equation": row["equation"], "status": row["status"], "detail": row["detail"],
                         "source": source})
    return sorted(rows, key=lambda r: _sort_key(r["equation"]))


def expected_statuses() -> dict:
    return json.loads(EXPECTED.read_text()) if EXPECTED.is_file() else {}


def regressions(rows, expected=None) -> list[str]:
    """Equations recorded as agreeing that now differ or are missing."""
    expected = expected_statuses() if expected is None else expected
    now = {r["equation"]: r["status"] for r in rows}
    return [eq for eq, status in expected.items() if status == "agrees" and now.get(eq) != "agrees"]


def format_table(rows, width: int = 110) -> str:
    lines = [f"{'eq.':7s} {'status':8s} detail", "-" * width]
    for r in rows:
        detail = " ".join(r["detail"].split())
        first, rest = detail[: width - 17], detail[width - 17:]
        lines.append(f"{r['equation']:7s} {r['status']:8s} {first}")
        while rest:
            lines.append(" " * 17 + rest[: width - 17])
            rest = rest[width - 17:]
    return "\n".join(lines)

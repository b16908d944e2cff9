"""``granulex verify walls``: every wall equation of Chapter 2 is derived and compared."""

import json

import pytest

from granulex.apps.cli import main
from granulex.symbolic.verify import expected_statuses, regressions, wall_report

ISSUE_EQUATIONS = ([f"2.{i}" for i in (10, 11, 12, 13, *range(16, 26), *range(38, 60), 63, 64, 66, 67, 68, 69, 70,
                                          71, 75, 76, 77, 78, 80, 81, 82, 83, 84, 85, 86, 87, 88, 89)]
                   + [f"B.{i}" for i in range(1, 9)])


@pytest.fixture(scope="module")
def rows():
    return wall_report()


def test_every_equation_of_chapter_2_is_reported(rows):
    reported = {r["equation"].rstrip("abcde") for r in rows} | {r["equation"] for r in rows}
    assert [eq for eq in ISSUE_EQUATIONS if eq not in reported] == []
    assert {r["status"] for r in rows} <= {"agrees", "differs"}
    assert all(r["detail"] for r in rows)


def test_no_derivation_that_agreed_has_stopped_agreeing(rows):
    assert expected_statuses(), "the record expected_status.json is missing"
    assert regressions(rows) == []
    # and a regression would be caught
    fake = {"2.20": "agrees"}
    broken = [dict(r, status="differs") if r["equation"] == "2.20" else r for r in rows]
    assert regressions(broken, fake) == ["2.20"]


def test_cli_prints_the_table_and_writes_json(tmp_path, capsys, rows):
    out = tmp_path / "walls.json"
    assert main(["verify", "walls", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "2.20" in text and "agrees" in text and "differs" in text
    data = json.loads(out.read_text())
    assert {"equation", "status", "detail"} == set(data[0])
    assert len(data) == len(rows)

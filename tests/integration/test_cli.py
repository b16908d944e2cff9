"""The command line: outputs, listings, and one-line errors with exit codes 2 and 3."""

import csv
import json
import subprocess
import sys
import tomllib

import pytest

from granulex import example_names
from granulex.apps.cli import main
from tests.conftest import example_dict


def _write(tmp_path, d, name="scene.toml"):
    # a tiny TOML writer for the flat tables of a scene
    lines = []

    def emit(prefix, table):
        scalars = {k: v for k, v in table.items() if not isinstance(v, dict)}
        if prefix:
            lines.append(f"[{prefix}]")
        for k, v in scalars.items():
            lines.append(f"{k} = {json.dumps(v)}")
        for k, v in table.items():
            if isinstance(v, dict):
                emit(f"{prefix}.{k}" if prefix else k, v)

    emit("", d)
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    assert tomllib.loads(path.read_text()) == d
    return path


def test_run_writes_profiles_summary_and_figure(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", "rectilinear_fig3_2", "--out", str(out), "--points", "64"]) == 0
    with open(out / "profiles.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert {"y_over_H", "nu", "u_over_U", "sqrtT_over_U"} <= set(rows[0])
    assert len(rows) == 65 and float(rows[0]["y_over_H"]) == 0.0 and float(rows[-1]["y_over_H"]) == 1.0
    summary = json.loads((out / "summary.json").read_text())
    for key in ("active_effects", "nu_bar_target", "nu_bar", "walls", "energy_budget", "residual", "iterations",
                "error_estimate", "wall_time_s", "closures"):
        assert key in summary
    assert summary["nu_bar"] == pytest.approx(0.311, abs=1e-10)
    assert {w["name"] for w in summary["walls"]} == {"bottom", "top"}
    assert {"slip_over_U", "stress_ratio", "energy_flux"} <= set(summary["walls"][0])
    assert abs(sum(summary["energy_budget"].values())) < 1e-8 * sum(map(abs, summary["energy_budget"].values()))
    assert (out / "profiles.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_run_no_plot_writes_the_tables_and_no_picture(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", "symmetric_couette", "--out", str(out), "--points", "32", "--no-plot"]) == 0
    assert (out / "profiles.csv").is_file() and (out / "summary.json").is_file()
    assert not (out / "profiles.png").exists()
    wrote = [line for line in capsys.readouterr().out.splitlines() if "wrote" in line]
    assert wrote == [f"  wrote {out / 'profiles.csv'}, {out / 'summary.json'}"]


def test_run_accepts_a_path(tmp_path):
    path = _write(tmp_path, example_dict("symmetric_couette"))
    assert main(["run", str(path), "--out", str(tmp_path / "o"), "--points", "32"]) == 0


def test_examples_lists_names_first_and_copies(tmp_path, capsys):
    assert main(["examples"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert [line.split("\t")[0] for line in lines] == example_names()
    assert main(["examples", "copy", "couette_fig3_5", str(tmp_path)]) == 0
    copied = tomllib.loads((tmp_path / "couette_fig3_5.toml").read_text())
    assert copied["geometry"]["type"] == "annulus"


def test_show_lists_every_registered_plugin(capsys):
    assert main(["show"]) == 0
    out = capsys.readouterr().out
    for name in ("carnahan_starling_torquato", "lun_savage", "jenkins_richman", "jenkins_zhang", "bumpy", "flat",
                 "channel", "annulus"):
        assert f"  {name} " in out


BAD_INPUTS = [
    (("particles", "diameter"), "-2 mm", "particles.diameter", "positive length"),
    (("flow", "mean_volume_fraction"), 0.64, "flow.mean_volume_fraction", "mean volume fraction"),
    (("particles", "restitution"), 1.2, "particles.restitution", "(0, 1]"),
    (("particles", "restitution"), 0.0, "particles.restitution", "(0, 1]"),
    (("geometry", "bump_centre_separation"), "0.8 m/s", "geometry.bump_centre_separation", "a length"),
    (("closures", "radial_distribution"), "carnahan_starlng", "closures.radial_distribution",
     "did you mean 'carnahan_starling'"),
    (("walls", "top", "type"), "bumpi", "walls.top.type", "did you mean 'bumpy'"),
    (("particles", "diametre"), "2 mm", "particles.diametre", "did you mean 'diameter'"),
]


@pytest.mark.parametrize("path,value,field,expected", BAD_INPUTS)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, path, value, field, expected):
    d = example_dict("symmetric_couette")
    table = d
    for key in path[:-1]:
        table = table.setdefault(key, {})
    table[path[-1]] = value
    scene = _write(tmp_path, d)
    assert main(["run", str(scene), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert field in err and expected in err and repr(value) in err


def test_missing_required_field_is_named(tmp_path, capsys):
    d = example_dict("symmetric_couette")
    del d["particles"]["diameter"]
    assert main(["run", str(_write(tmp_path, d))]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "particles.diameter = missing" in err and "required" in err


def test_solver_failure_is_one_line_and_exit_3(tmp_path, capsys):
    d = example_dict("symmetric_couette")
    d["solver"] = {"max_iterations": 1}
    assert main(["run", str(_write(tmp_path, d)), "--out", str(tmp_path / "o")]) == 3
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "final residual" in err
    assert not (tmp_path / "o").exists()


def test_console_script_runs(tmp_path):
    res = subprocess.run([sys.executable, "-m", "granulex", "run", "nonexistent_example"], capture_output=True,
                         text=True)
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "bundled example" in res.stderr


def test_a_study_figure_draws_from_stored_results_and_refuses_other_figures(tmp_path, capsys):
    """`granulex figure 6.x --results FILE` draws the study figure from its stored cases (as
    the documentation build does) without rerunning the study; a figure without a study, or a
    file without its study, is one line and exit 2."""
    from pathlib import Path

    from granulex.apps.cli import main

    stored = Path(__file__).resolve().parents[2] / "docs" / "measurement_validation.json"
    assert main(["figure", "6.4", "--results", str(stored), "--out", str(tmp_path / "f.png")]) == 0
    assert (tmp_path / "f.png").stat().st_size > 10_000
    assert main(["figure", "3.3", "--results", str(stored)]) == 2
    assert "only the study figures 6.2, 6.3, 6.4, 6.6" in capsys.readouterr().err
    (tmp_path / "other.json").write_text('{"fig_6_2": {}}')
    assert main(["figure", "6.4", "--results", str(tmp_path / "other.json"), "--out", str(tmp_path / "g.png")]) == 2
    err = capsys.readouterr().err
    assert "the results of the study 'fig_6_4'" in err and err.count("\n") == 1 and not (tmp_path / "g.png").exists()

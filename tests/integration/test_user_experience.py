"""What a careful new user hits (issue 16): each defect found from a fresh clone, fixed and
checked here — exit codes, paths, the Python API, grid options, progress, messages,
physical units, and the listings."""

import json
import subprocess
import sys

import numpy as np
import pytest

import granulex
from granulex.apps import cli
from granulex.apps.catalogue import first_sentence, listing
from granulex.core import registry
from granulex.core.errors import OptionError, SceneError
from granulex.core.tables import with_changes
from granulex.io.scene import Scene, scene_table
from tests.conftest import example_dict, scene_from


def run_cli(*argv):
    """Exit code, stdout and stderr of ``granulex argv`` in a fresh process (not a terminal)."""
    res = subprocess.run([sys.executable, "-m", "granulex", *argv], capture_output=True, text=True)
    return res.returncode, res.stdout, res.stderr


# ------------------------------------------------------------------ 1. rtol
def test_a_tolerance_the_finest_grid_cannot_meet_is_said_and_exits_4(tmp_path, capsys):
    sol = granulex.solve("rectilinear_fig3_2", n=4096, rtol=1e-13)
    assert not sol.tolerance_met and sol.rtol == 1e-13 and sol.n == 16384
    assert any("rtol = 1e-13 was not met" in w for w in sol.warnings) and sol.error > 1e-13
    assert cli.main(["run", "rectilinear_fig3_2", "--points", "4096", "--rtol", "1e-13", "--out", str(tmp_path)]) == 4
    assert (tmp_path / "profiles.csv").exists()  # the solution is still written
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["tolerance_met"] is False and summary["rtol"] == 1e-13
    # a tolerance that is met says so too
    ok = granulex.solve("symmetric_couette", n=16, rtol=1e-3)
    assert ok.tolerance_met and ok.error <= 1e-3


@pytest.mark.parametrize("rtol", [-1.0, 0.0, float("nan")])
def test_a_non_positive_rtol_is_bad_input(rtol, capsys):
    with pytest.raises(OptionError) as err:
        granulex.solve("symmetric_couette", rtol=rtol)
    assert err.value.field == "rtol"
    assert cli.main(["run", "symmetric_couette", "--rtol", str(rtol)]) == 2
    assert "--rtol" in capsys.readouterr().err


# ------------------------------------------------------------------ 2. examples copy
def test_examples_copy_never_overwrites_and_copies_to_a_file_name(tmp_path, capsys):
    target = tmp_path / "mine.toml"
    assert cli.main(["examples", "copy", "symmetric_couette", str(target)]) == 0
    assert target.is_file() and Scene.from_file(target).title  # a file, not a directory
    target.write_text(target.read_text() + "# my edit\n")
    assert cli.main(["examples", "copy", "symmetric_couette", str(target)]) == 2
    assert "--force" in capsys.readouterr().err and target.read_text().endswith("# my edit\n")
    assert cli.main(["examples", "copy", "symmetric_couette", str(target), "--force"]) == 0
    assert not target.read_text().endswith("# my edit\n")
    assert cli.main(["examples", "copy", "symmetric_couette", str(tmp_path)]) == 0  # into a directory
    assert (tmp_path / "symmetric_couette.toml").is_file()


# ------------------------------------------------------------------ 3-4. paths
def test_path_mistakes_are_bad_input_before_any_work(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    for argv in (["run", "symmetric_couette", "--out", str(afile)],
                 ["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.2", "--out", str(afile)],
                 ["verify", "walls", "--json", str(tmp_path)]):
        code, out, err = run_cli(*argv)
        assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err, (argv, err)
        assert str(afile if "--out" in argv else tmp_path) in err


def test_figure_out_names_the_file_it_writes(tmp_path):
    code, out, _ = run_cli("figure", "2.2", "--out", str(tmp_path / "nodir" / "sub" / "f.png"))
    assert code == 0 and out.strip() == str(tmp_path / "nodir" / "sub" / "f.png")
    assert (tmp_path / "nodir" / "sub" / "f.png").stat().st_size > 1000
    code, out, _ = run_cli("figure", "2.2", "--out", str(tmp_path / "fig22"))
    assert out.strip() == str(tmp_path / "fig22.png") and (tmp_path / "fig22.png").is_file()
    code, out, _ = run_cli("figure", "2.2", "--out", str(tmp_path))
    assert out.strip() == str(tmp_path / "figure_2_2.png") and (tmp_path / "figure_2_2.png").is_file()


# ------------------------------------------------------------------ 5. warnings once
def test_validity_warnings_are_printed_once_without_internal_paths(tmp_path):
    code, out, err = run_cli("run", "gas_fig4_10_nu0p1", "--points", "32", "--out", str(tmp_path))
    assert code == 0
    warnings = [line for line in out.splitlines() if line.strip().startswith("warning:")]
    assert warnings and len(warnings) == len(set(warnings))
    assert "ClosureValidityWarning" not in out + err and ".py:" not in out + err


# ------------------------------------------------------------------ 6. Python API
def test_solve_takes_a_name_or_a_path_as_sweep_does(tmp_path):
    by_name = granulex.solve("symmetric_couette", n=16)
    path = tmp_path / "s.toml"
    cli.main(["examples", "copy", "symmetric_couette", str(path)])
    by_path = granulex.solve(str(path), n=16)
    assert np.array_equal(by_name.u_over_U, by_path.u_over_U)
    with pytest.raises(OptionError) as err:
        granulex.solve(42)
    assert err.value.field == "scene"


def test_an_output_directory_named_like_an_example_does_not_hide_the_example(tmp_path, monkeypatch):
    """`granulex run NAME --out NAME` leaves a directory NAME: the next command naming the
    example still finds the example, not the directory."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "symmetric_couette").mkdir()
    table, source = scene_table("symmetric_couette")
    assert source == "example:symmetric_couette" and table["walls"]


def test_a_missing_wall_is_a_clear_error_and_reprs_are_short():
    annulus = granulex.solve("couette_fig3_5", n=16)
    with pytest.raises(OptionError, match="inner, outer") as err:
        annulus.wall("top")
    assert err.value.field == "wall"
    assert annulus.wall("inner")["name"] == "inner"
    text = repr(annulus)
    assert len(text) < 300 and "array" not in text and "couette" in text.lower()
    result = granulex.sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.2, 0.7]}, n=16)
    assert len(result) == 2 and [c.index for c in result] == [0, 1] and result[1].status == "SceneError"
    assert len(repr(result)) < 300 and all(len(repr(c)) < 500 and "array" not in repr(c) for c in result)


# ------------------------------------------------------------------ 7. grid options
def test_grid_options_are_checked_and_named(capsys):
    for n in (0, 127, 4, 2.5):
        with pytest.raises(OptionError) as err:
            granulex.solve("symmetric_couette", n=n)
        assert err.value.field == "n"
    for points in ("0", "127"):
        assert cli.main(["run", "symmetric_couette", "--points", points]) == 2
        assert "--points" in capsys.readouterr().err
    d = example_dict("symmetric_couette")
    d["solver"] = {"points": 127}
    with pytest.raises(SceneError) as err:
        scene_from(d)
    assert err.value.field == "solver.points"


# ------------------------------------------------------------------ 8. progress
def test_long_commands_report_progress_on_stderr_and_quiet_silences_it(tmp_path):
    argv = ["sweep", "symmetric_couette", "--set", "flow.mean_volume_fraction=0.2,0.3", "--points", "16"]
    code, out, err = run_cli(*argv, "--out", str(tmp_path / "a"))
    assert code == 0 and "sweep [1/2]" in err and "sweep [2/2]" in err and "sweep [" not in out
    code, out, err = run_cli("--quiet", *argv, "--out", str(tmp_path / "b"))
    assert code == 0 and "sweep [" not in err
    code, out, err = run_cli("figure", "3.8", "--out", str(tmp_path / "f.png"))
    assert code == 0 and "figure 3.8 [1/2]" in err and "figure 3.8 [2/2]" in err


def test_verify_shows_each_report_as_it_starts(monkeypatch):
    from granulex.symbolic import verify

    seen = []
    monkeypatch.setattr(verify, "REPORTS", (("granulex.symbolic.verify", "expected_statuses", "a stub report"),))
    monkeypatch.setattr(verify, "expected_statuses", lambda: [{"equation": "1.1", "status": "agrees", "detail": ""}],
                        raising=False)
    rows = verify.wall_report(each=lambda reports: (seen.append(r[2]) or r for r in reports))
    assert seen == ["a stub report"] and rows[0]["equation"] == "1.1"


# ------------------------------------------------------------------ 9. messages
def test_messages_say_what_is_wrong_in_plain_words(tmp_path, capsys):
    table, _ = scene_table("symmetric_couette")
    cases = [
        (with_changes(table, {"particles.frcition": 0.1}), "particles.frcition = 0.1: unknown key; did you mean "
                                                           "'friction'?"),
        (with_changes(table, {"gass.pressure": "1 atm"}), "gass = [a table]: unknown key; did you mean 'gas'?"),
        (with_changes(table, {"particles.restitution": "0.95 m/s"}), "it takes no unit"),
        (with_changes(with_changes(table, {"gas.preset": "air", "gas.pressure": "1 atm", "gas.temperature": "293 K"}),
                      {"closures.drag": "happel_brenner"}), "its slot is closures.suspension_viscosity"),
    ]
    for d, text in cases:
        with pytest.raises(SceneError) as err:
            Scene.from_dict(d)
        assert text in str(err.value), str(err.value)
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    with pytest.raises(SceneError, match="the file is empty"):
        granulex.load_scene(empty)
    assert cli.main(["figure", "9.9"]) == 2
    err = capsys.readouterr().err
    assert "invalid scene" not in err and "figure = '9.9'" in err
    assert cli.main(["frobnicate"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_an_internal_error_is_one_line_with_a_hint_or_the_traceback_with_debug(monkeypatch, capsys):
    def broken(args):
        raise RuntimeError("a planted bug")

    monkeypatch.setattr(cli, "_show", broken)
    assert cli.main(["show"]) == 1
    err = capsys.readouterr().err.strip()
    assert err == "granulex: internal error: RuntimeError: a planted bug (rerun with --debug for the traceback)"
    with pytest.raises(RuntimeError, match="a planted bug"):
        cli.main(["--debug", "show"])


# ------------------------------------------------------------------ 10. physical units
def test_outputs_carry_physical_units_from_the_scales(tmp_path):
    sol = granulex.solve("rectilinear_fig3_2", n=32)
    U, rho, sigma = sol.scales["U_m_per_s"], sol.scales["rho_s_kg_per_m3"], sol.scales["sigma_m"]
    cols, units = sol.columns(), sol.units()
    assert np.allclose(cols["u_m_per_s"], sol.u_over_U * U) and units["u_m_per_s"] == "m/s"
    assert np.allclose(cols["T_m2_per_s2"], (sol.sqrtT_over_U * U) ** 2) and units["T_m2_per_s2"] == "m^2/s^2"
    assert np.allclose(cols["P_Pa"], sol.pressure * rho * U**2) and units["P_Pa"] == "Pa"
    assert cols["y_m"][-1] == pytest.approx(sol.H_over_sigma * sigma)
    for k, wall in enumerate(sol.walls):
        assert wall["normal_stress_Pa"] == pytest.approx(cols["P_Pa"][[0, -1][k]])
        assert wall["shear_stress_Pa"] == pytest.approx(wall["stress_ratio"] * wall["normal_stress_Pa"])
        assert wall["slip_m_per_s"] == pytest.approx(wall["slip_over_U"] * U)
    assert sum(sol.energy_budget_W_per_m2.values()) == pytest.approx(0.0, abs=1e-8 * rho * U**3)
    sol.write(tmp_path)
    header = (tmp_path / "profiles.csv").read_text().splitlines()[0].split(",")
    assert {"u_m_per_s", "sqrtT_m_per_s", "T_m2_per_s2", "P_Pa", "y_m"} <= set(header)
    gas = granulex.solve("gas_fig4_5", n=16)
    assert np.allclose(gas.columns()["u_g_m_per_s"], gas.profiles["u_g_over_U"] * gas.scales["U_m_per_s"])


def test_solutions_and_sweeps_as_xarray_datasets(tmp_path):
    xr = pytest.importorskip("xarray", reason="the xarray extra is not installed")
    sol = granulex.solve("symmetric_couette", n=16)
    ds = sol.to_xarray()
    assert ds["u_m_per_s"].attrs["units"] == "m/s" and ds.attrs["scale_U_m_per_s"] == sol.scales["U_m_per_s"]
    assert np.array_equal(ds["u_over_U"].values, sol.u_over_U)
    back = xr.open_dataset(sol.write_netcdf(tmp_path / "s.nc"), engine="scipy")
    assert np.allclose(back["nu"].values, sol.nu) and back["P_Pa"].attrs["units"] == "Pa"
    result = granulex.sweep("symmetric_couette", {"flow.mean_volume_fraction": [0.2, 0.3, 0.7]}, n=16)
    sw = result.to_xarray()
    assert list(sw["status"].values) == ["solved", "solved", "SceneError"]
    assert sw["nu"].shape == (3, 17) and np.isnan(sw["nu"].values[2]).all()
    assert np.allclose(sw["nu"].values[1], result[1].solution.nu)


# ------------------------------------------------------------------ 11. show and help
def test_show_lists_every_item_with_a_whole_sentence_closures_by_slot():
    text = listing()
    for group in registry.GROUPS:
        for name in registry.names(group):
            cls = registry.resolve(group, name)
            sentence = first_sentence(cls)
            assert sentence.endswith((".", ")")), (name, sentence)
            assert f"{name} " in text
            if group == "granulex.closures":
                block = text.split(f"closures.{cls.family}:")[1].split("closures.")[0]
                assert name in block
    for model in registry.names("granulex.models"):
        assert not first_sentence(registry.resolve("granulex.models", model)).startswith("Residual")


def test_help_is_plain_text_with_exit_codes_and_there_is_a_version():
    code, out, _ = run_cli("--help")
    assert code == 0 and "``" not in out and "exit codes:" in out and "4  a tolerance not met" in out
    code, out, _ = run_cli("--version")
    assert code == 0 and out.strip() == f"granulex {granulex.__version__}"
    code, out, _ = run_cli("show", "koch_sangani_carman")
    assert code == 0 and "family: drag" in out and "reference: Eqs. (4.10)-(4.11)" in out and "validity: nu" in out


def test_a_binary_file_given_as_a_scene_is_bad_input(tmp_path, capsys):
    image = tmp_path / "image.png"
    image.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe" * 8)
    assert cli.main(["run", str(image), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "it is not text" in err and err.count("\n") == 1

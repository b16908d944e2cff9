"""Strict tables (issue 11): every registered wall, plane and geometry rejects an unknown key
with the field, the value and the closest known key; scenes exit 2 on the command line; the
issue's own examples; sin θ reported per wall in summary.json."""

import json

import pytest

from granulex.apps.cli import main
from granulex.core import registry
from granulex.core.errors import SceneError
from granulex.physics.phases import SolidPhase

from ..conftest import example_dict, scene_from
from .test_cli import _write

PARTICLES = SolidPhase(0.002, 1190.0, 0.95)


def _misspelt(key: str) -> str:
    return key[:2] + key[3] + key[2] + key[4:]  # two letters swapped: "restitution" -> "rsetitution"


def _own_keys(cls):
    return [k for k in cls.keys if k not in ("type", "velocity") and len(k) > 4]


@pytest.mark.parametrize("name", registry.names("granulex.walls"))
def test_every_registered_wall_rejects_a_misspelt_key(name):
    cls = registry.resolve("granulex.walls", name)
    assert cls.keys, f"{name} declares no table keys"
    for key in _own_keys(cls):
        bad = _misspelt(key)
        with pytest.raises(SceneError) as err:
            cls.from_table({"type": name, bad: 0.1}, "walls.top", PARTICLES)
        assert err.value.field == f"walls.top.{bad}" and f"did you mean {key!r}" in str(err.value), str(err.value)


@pytest.mark.parametrize("name", registry.names("granulex.geometries"))
def test_every_registered_geometry_rejects_a_misspelt_key(name):
    cls = registry.resolve("granulex.geometries", name)
    assert cls.keys, f"{name} declares no table keys"
    for key in _own_keys(cls):
        bad = _misspelt(key)
        with pytest.raises(SceneError) as err:
            cls.from_table({bad: "1 mm"}, "geometry")
        assert err.value.field == f"geometry.{bad}" and f"did you mean {key!r}" in str(err.value), str(err.value)


def _couette(**wall):
    d = example_dict("symmetric_couette")
    for w in d["walls"].values():
        w.update(wall)
    return d


@pytest.mark.parametrize("change,field,hint", [
    ({"frcition": 0.1}, "walls.bottom.frcition", "did you mean 'friction'"),  # silently dropped before
    ({"lattice": "square"}, "walls.bottom.lattice", "unknown key"),
    ({"type": "bumpy_frictionless", "arrangement": "square"}, "walls.bottom.arrangement", "unknown key"),
    ({"type": "flat", "bump_diameter": "2 mm"}, "walls.bottom.bump_diameter", "unknown key"),
])
def test_issue_examples_fail_with_exit_2(tmp_path, capsys, change, field, hint):
    d = _couette(**change)
    for w in d["walls"].values():
        if w.get("type") == "bumpy_frictionless":
            w.pop("friction"), w.pop("tangential_restitution")
    with pytest.raises(SceneError) as err:
        scene_from(d)
    assert err.value.field == field
    path = _write(tmp_path, d)
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 2
    out = capsys.readouterr().err.strip()
    assert len(out.splitlines()) == 1 and field in out and hint in out


def test_geometry_table_is_strict_in_a_scene(capsys, tmp_path):
    d = example_dict("symmetric_couette")
    d["geometry"]["side_wal_gap"] = "10 mm"
    path = _write(tmp_path, d)
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert "geometry.side_wal_gap" in err and "did you mean 'side_wall_gap'" in err


def test_issue_examples_that_now_mean_something(tmp_path):
    # friction on bumpy_spheres (§2.4 superposition) and sin_theta on any bumpy wall now solve,
    # and summary.json reports the sin θ each wall used
    d = _couette(type="bumpy_spheres", arrangement="square")
    d["walls"]["top"]["sin_theta"] = 0.6
    path = _write(tmp_path, d)
    assert main(["run", str(path), "--out", str(tmp_path / "o")]) == 0
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    rows = {w["name"]: w for w in summary["walls"]}
    assert rows["top"]["sin_theta"] == 0.6
    assert rows["bottom"]["sin_theta"] == pytest.approx((1 + 2**0.5) / 4)
    described = summary["provenance"]["walls"]
    assert described[0]["friction"] == 0.1 and described[0]["arrangement"] == "square"
    assert described[1]["sin_theta_source"] == "given"


def test_show_lists_a_walls_table_keys(capsys):
    assert main(["show", "bumpy_spheres"]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if "table keys:" in x)
    for key in ("arrangement", "bumpiness", "sin_theta", "flux_model", "friction", "superposition"):
        assert key in line

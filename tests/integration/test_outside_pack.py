"""A physics pack and an effect from an outside package, registered by entry points: the toy
tilt pack of docs/extending.md (tests/outside_packages/tilt), run in a fresh process that has
it on its path as an installed distribution."""

import json
import os
import subprocess
import sys
from pathlib import Path

OUTSIDE = Path(__file__).resolve().parent.parent / "outside_packages" / "tilt"

SCRIPT = r"""
import json, math, sys
import numpy as np
import granulex
from granulex.core.tables import with_changes
from granulex.io.scene import Scene, scene_table

table, _ = scene_table("symmetric_couette")
tilted = Scene.from_dict(with_changes(table, {"tilt.angle": "5 deg", "tilt.gravity": "9.81 m/s^2"}), source="tilt")
force = Scene.from_dict(with_changes(table, {"flow.body_force": f"{9.81 * math.sin(math.radians(5))} m/s^2"}),
                        source="force")
a, b, dry = (granulex.solve(s, n=32) for s in (tilted, force, Scene.from_dict(table)))
out = {"effects": a.active_effects, "force_effects": b.active_effects,
       "diff": max(float(np.max(np.abs(getattr(a, k) - getattr(b, k)))) for k in ("u_over_U", "sqrtT_over_U", "nu")),
       "shift": float(np.max(np.abs(a.u_over_U - dry.u_over_U))), "closure": a.budget_closure,
       "loaded": sorted(m for m in sys.modules if m.startswith("tilt"))}
try:
    Scene.from_dict(with_changes(table, {"tilt.angel": "5 deg"}))
except granulex.SceneError as err:
    out["error"] = str(err)
print(json.dumps(out))
"""


def run(code: str) -> dict:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(OUTSIDE), os.environ.get("PYTHONPATH", "")]))
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_an_outside_pack_adds_its_table_and_effect_through_entry_points():
    out = run(SCRIPT)
    # its effect is selected by its table and evaluated by the model it supports ...
    assert out["effects"] == ["collisional_transport", "inelastic_dissipation", "tilt_force"]
    assert out["loaded"] == ["tilt_pack"]
    # ... and it is the body force of (3.18): the same flow as flow.body_force = g sin α
    assert out["diff"] < 1e-10 and out["shift"] > 1e-3
    assert out["force_effects"] == ["collisional_transport", "inelastic_dissipation", "body_force"]
    assert out["closure"] < 1e-10
    # its table is strict like granulex's own
    assert "tilt.angel" in out["error"] and "did you mean 'angle'" in out["error"]


def test_without_the_outside_package_its_table_is_unknown():
    code = ("import granulex\nfrom granulex.core.tables import with_changes\nfrom granulex.io.scene import Scene, scene_table\n"
            "t, _ = scene_table('symmetric_couette')\n"
            "try:\n    Scene.from_dict(with_changes(t, {'tilt.angle': '5 deg'}))\n"
            "except granulex.SceneError as err:\n    print(__import__('json').dumps({'field': err.field}))\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(res.stdout)["field"] == "tilt"

"""A physics pack from outside granulex (the worked example of docs/extending.md).

A toy: the shear cell tilted by an angle α about the vorticity axis, so that gravity g has
the streamwise component g sin α — a body force ρ g sin α on the grains, ν (g sin α σ/U²) in
granulex's units, the term ρf of (3.18)/(3.25). It adds a scene table and an effect:

    [tilt]
    angle = "5 deg"
    gravity = "9.81 m/s^2"      # optional, default standard gravity

The package registers itself by entry points (tilt_pack-0.1.dist-info/entry_points.txt, what
``pip install`` writes from a pyproject.toml):

    [granulex.physics]
    tilt = tilt_pack:TiltPack
    [granulex.effects]
    tilt_force = tilt_pack:TiltForce
"""

import math
from typing import ClassVar

from attrs import define

from granulex import Effect, PhysicsPack, ProblemPart, ScenePart
from granulex.core import units
from granulex.core.tables import check_keys, require

STANDARD_GRAVITY = "9.80665 m/s^2"


@define(frozen=True)
class TiltScene(ScenePart):
    """What the [tilt] table says, in SI: the tilt angle [rad] and the gravity [m/s²]."""

    angle: float
    gravity: float


@define(frozen=True)
class TiltPart(ProblemPart):
    """The dimensionless streamwise gravity Fr_t = g sin α σ/U²."""

    froude: float
    name: ClassVar[str] = "tilt"


class TiltForce(Effect):
    """The streamwise component of gravity on the grains, ρ g sin α in (3.18)/(3.25):
    ν Fr_t per unit volume."""

    name = "tilt_force"
    reference = "Eqs. (3.18), (3.25) with f = g sin α"
    order = 45  # after the body force
    supports = ("fv1d", "fv2d")

    @classmethod
    def applies(cls, problem):
        return "tilt" in problem.parts

    def momentum(self, s):
        return s.nu * s.problem.part("tilt").froude


class TiltPack(PhysicsPack):
    name = "tilt"
    title = "a tilted cell (the toy pack of docs/extending.md)"
    tables = ("tilt",)

    def parse(self, table):
        t = table["tilt"]
        check_keys(t, ("angle", "gravity"), "tilt")
        angle = units.quantity("tilt.angle", require(t, "angle", "tilt"), "[]")
        g = units.quantity("tilt.gravity", t.get("gravity", STANDARD_GRAVITY), "[length] / [time] ** 2",
                           positive=True)
        return TiltScene(float(angle.to("radian").magnitude), float(g.magnitude))

    def to_part(self, scene, base):
        tilt = scene.part("tilt")
        sigma, U = base.scales["sigma_m"], base.scales["U_m_per_s"]
        return TiltPart(tilt.gravity * math.sin(tilt.angle) * sigma / U**2)

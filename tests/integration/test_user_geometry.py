"""A user-defined geometry (the worked example of docs/extending.md): a channel given by the
span of the sphere centres, registered at run time."""

from typing import ClassVar

import numpy as np
import pytest
from attrs import define

import granulex
from granulex.core import units
from granulex.core.tables import check_keys, require
from tests.conftest import assert_scene_error, scene_from


@granulex.register("granulex.geometries")
@define(frozen=True)
class CentreSpanChannel(granulex.Geometry):
    """A rectilinear channel, periodic in z, given by the span H of the sphere centres."""

    span: float  # H [m]
    name: ClassVar[str] = "centre_span_channel"
    keys: ClassVar[tuple[str, ...]] = ("type", "span")

    @property
    def metric(self):
        return "planar"

    @property
    def depth(self):
        return None

    def flow_width(self, sigma, boundaries):
        return self.span / sigma

    @classmethod
    def from_table(cls, t, prefix="geometry"):
        check_keys(t, cls.keys, prefix)
        H = units.quantity(f"{prefix}.span", require(t, "span", prefix), "[length]", positive=True)
        return cls(float(H.magnitude))


def test_a_user_geometry_solves_the_channel_it_describes(couette_dict):
    channel = granulex.solve(scene_from(couette_dict), n=32)
    # the channel's sphere centres span Y − (d + σ) (bumps of d = σ = 2 mm at both walls)
    Y = units.quantity("Y", couette_dict["geometry"]["bump_centre_separation"], "[length]").magnitude
    couette_dict["geometry"] = {"type": "centre_span_channel", "span": f"{Y - 4e-3} m"}
    sol = granulex.solve(scene_from(couette_dict), n=32)
    assert sol.H_over_sigma == pytest.approx(channel.H_over_sigma, rel=1e-12)
    for key in ("u_over_U", "sqrtT_over_U", "nu"):
        assert np.max(np.abs(getattr(sol, key) - getattr(channel, key))) < 1e-10
    assert sol.provenance["walls"] == channel.provenance["walls"]


def test_a_user_geometry_table_is_checked_by_its_own_reader(couette_dict):
    couette_dict["geometry"] = {"type": "centre_span_channel", "spam": "20 mm"}
    assert_scene_error(couette_dict, "geometry.spam", exact=True)

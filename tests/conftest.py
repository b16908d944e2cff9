import tomllib

import pytest

from granulex.io.examples import example_text
from granulex.io.scene import Scene


def example_dict(name: str) -> dict:
    """A bundled example as a plain dict, to be modified by a test."""
    return tomllib.loads(example_text(name))


def scene_from(d: dict) -> Scene:
    return Scene.from_dict(d, source="test")


def assert_scene_error(d: dict, field: str, build=scene_from, exact: bool = False):
    """Building (or solving, with ``build``) the scene ``d`` raises one SceneError naming
    ``field`` (or a field under it, unless ``exact``)."""
    from granulex.core.errors import SceneError

    with pytest.raises(SceneError) as err:
        build(d)
    assert err.value.field == field if exact else err.value.field.startswith(field), err.value.field


@pytest.fixture
def couette_dict():
    return example_dict("symmetric_couette")


@pytest.fixture
def fig32_dict():
    return example_dict("rectilinear_fig3_2")

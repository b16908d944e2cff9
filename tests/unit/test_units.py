import pytest

from granulex.core import units
from granulex.core.errors import SceneError


def test_quantities_convert_to_si():
    assert units.quantity("d", "2 mm", "[length]").magnitude == pytest.approx(2e-3)
    assert units.quantity("rho", "1.19 g/cm^3", "[mass] / [length] ** 3").magnitude == pytest.approx(1190.0)
    assert units.quantity("U", "0.8 m/s", "[length] / [time]").magnitude == pytest.approx(0.8)
    assert units.quantity("U", "80 cm/s", "[length] / [time]").magnitude == pytest.approx(0.8)


@pytest.mark.parametrize("value", ["0.8 m/s", "3", 3.0, "two mm", None])
def test_a_length_must_be_a_length(value):
    with pytest.raises(SceneError) as err:
        units.quantity("particles.diameter", value, "[length]")
    msg = str(err.value)
    assert "particles.diameter" in msg and "a length" in msg and repr(value) in msg


def test_positive_quantity():
    with pytest.raises(SceneError, match="positive"):
        units.quantity("particles.diameter", "-2 mm", "[length]", positive=True)


def test_numbers_respect_open_bounds():
    assert units.number("e", 1.0, low=0, high=1, low_open=True) == 1.0
    with pytest.raises(SceneError, match=r"in \(0, 1\]"):
        units.number("e", 0.0, low=0, high=1, low_open=True)
    with pytest.raises(SceneError):
        units.number("e", True, low=0, high=1)


@pytest.mark.parametrize("table,key,value,field", [
    ("particles", "diameter", "-2 mm", "particles.diameter"),
    ("particles", "restitution", 1.5, "particles.restitution"),
    ("particles", "density", "2 mm", "particles.density"),
    ("flow", "mean_volume_fraction", 0.7, "flow.mean_volume_fraction"),
    ("geometry", "side_wall_gap", "3 s", "geometry.side_wall_gap"),
])
def test_scene_construction_raises_a_typed_error_naming_the_field(couette_dict, table, key, value, field):
    from tests.conftest import scene_from

    couette_dict[table][key] = value
    with pytest.raises(SceneError) as err:
        scene_from(couette_dict)
    assert err.value.field == field and err.value.value == value

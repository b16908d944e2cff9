"""The [species] tables of a binary-mixture scene, and what the mixture fixes in the rest."""

from __future__ import annotations

import inspect

from attrs import define

from ..core import units
from ..core.errors import MISSING, SceneError
from ..physics.pack import ScenePart
from .problem import MixturePart
from .species import reference_constituent, species_from_table

FLOW_KEYS = ("gravity", "gravity_number")
OPTIONS = {"mixture_diffusion_terms": 1}  # Sonine terms of the diffusion coefficient (closures.*)
SINGLE_SPECIES_FAMILIES = ("transport", "radial_distribution")
RADIAL_DISTRIBUTION = "carnahan_starling"  # (3.40) for identical spheres, the reference constituent's


@define(frozen=True)
class MixtureScene(ScenePart):
    """The species (SI phases), n̄_A/n̄, the impact properties of the pairs AA, AB, BB, the
    transverse gravity g [m/s²] towards −y or g r_AB/U² directly (``gravity_number``), the
    number of Sonine terms of the diffusion coefficient, and the reference constituent."""

    phases: dict
    number_fraction_A: float
    pairs: dict
    gravity: float
    gravity_number: float | None
    diffusion_terms: int
    constituent: object

    @property
    def reference_phase(self):
        return self.constituent


def mixture_from_table(d: dict) -> MixtureScene:
    """The mixture part of a scene table: [species], the gravity keys of [flow] and the
    mixture options of [closures]."""
    if "particles" in d:
        raise SceneError("particles", d["particles"], "no [particles] table in a mixture scene "
                                                      "(the species are [species.A] and [species.B])")
    phases, XA, pairs = species_from_table(d["species"])
    flow = d.get("flow", {}) if isinstance(d.get("flow"), dict) else {}
    if "gravity" in flow and "gravity_number" in flow:
        raise SceneError("flow.gravity_number", flow["gravity_number"], "either flow.gravity or flow.gravity_number")
    g = float(units.quantity("flow.gravity", flow["gravity"], "[length] / [time] ** 2").magnitude) \
        if "gravity" in flow else 0.0
    g_number = units.number("flow.gravity_number", flow["gravity_number"], what="a gravity number g r_AB/U²") \
        if "gravity_number" in flow else None
    closures = d.get("closures", {}) if isinstance(d.get("closures"), dict) else {}
    terms = closures.get("mixture_diffusion_terms", OPTIONS["mixture_diffusion_terms"])
    if terms not in (1, 2) or isinstance(terms, bool):
        raise SceneError("closures.mixture_diffusion_terms", terms,
                         "1 or 2 (Sonine terms of the diffusion coefficient)")
    return MixtureScene(phases, XA, pairs, g, g_number, terms, reference_constituent(phases, XA, pairs))


def mixture_closures(given: dict, closures: dict) -> dict:
    """A mixture scene's closure names: no single-species transport, and the reference
    constituent's radial distribution is (3.40)'s identical-sphere limit, Carnahan–Starling."""
    for family in SINGLE_SPECIES_FAMILIES:
        if family in given:
            raise SceneError(f"closures.{family}", given[family],
                             "no single-species closure in a mixture scene (choose closures.mixture_theory; "
                             "the radial distributions are those of Eq. 3.40)")
    out = {k: v for k, v in closures.items() if k != "transport"}
    out["radial_distribution"] = RADIAL_DISTRIBUTION
    return out


def check_mixture_scene(scene) -> None:
    part = scene.part("mixture")
    if scene.geometry.metric != "planar" and (part.gravity or part.gravity_number):
        key = "gravity" if part.gravity else "gravity_number"
        raise SceneError(f"flow.{key}", getattr(part, key),
                         "no transverse gravity in an annulus: the centripetal acceleration u²/r takes the place "
                         "of g in (3.37) and the segregation equation (§3.2.3)")
    if scene.flow.mean_volume_fraction is None:
        raise SceneError("flow.mean_volume_fraction", MISSING, "the total mean volume fraction of the mixture")


def mixture_part(scene, base) -> MixturePart:
    """The mixture theory built for the two species (with the scene's effective restitution
    for frictional pairs, the one the reference constituent's e_eff uses), and g r_AB/U²."""
    part = scene.part("mixture")
    phases, XA, pairs = part.phases, part.number_fraction_A, part.pairs
    cls = scene.closure_class("mixture_theory")
    kw = {"diffusion_terms": part.diffusion_terms, "effective_restitution": base.closures["effective_restitution"]}
    if "x_bar" in inspect.signature(cls).parameters:
        kw["x_bar"] = XA - 0.5  # x̄ ≈ (n̄_A − n̄_B)/(2n̄) (§3.2.2)
    A, B = phases["A"], phases["B"]
    theory = cls(size_ratio=A.diameter / B.diameter, mass_ratio=A.density * A.diameter**3 / (B.density * B.diameter**3),
                 restitution=pairs["restitution"], friction=pairs["friction"],
                 tangential_restitution=pairs["tangential_restitution"], **kw)
    if part.gravity_number is not None:
        gravity = part.gravity_number
    else:
        gravity = part.gravity * base.scales["sigma_m"] / base.scales["U_m_per_s"] ** 2
    return MixturePart(theory, XA, gravity, base.e_eff)

"""Effects: the pieces of physics a scene calls for. Each contributes its own terms.

The model is assembled from the active effects only; an absent effect is never evaluated.
An effect may contribute a streamwise force per unit volume (momentum balance), a
streamwise momentum flux (a shear stress added to the solid's), sources of fluctuation
energy per unit volume (each a named term of the energy budget, signed + for a source and
− for a sink), a transverse pressure gradient, and unknown fields with their equations.
All terms are dimensionless (stresses in ρ_s U², lengths in σ).

The gas effects of Chapter 4 (1-D rectilinear flow, Eqs. 4.18-4.20) are present only
when the scene has a gas; each can be excluded, and one that needs another (the gas
velocity of ``gas_momentum``) is rejected without it.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import ClassVar

import numpy as np

from .errors import MISSING, SceneError


class Effect:
    name: ClassVar[str] = ""
    reference: ClassVar[str] = ""
    fields: ClassVar[tuple[str, ...]] = ()  # unknown fields this effect adds (it owns their equations)
    requires: ClassVar[tuple[str, ...]] = ()  # effects that must be present with this one

    @classmethod
    def applies(cls, problem) -> bool:
        """Whether a scene's parts call for this effect."""
        return False

    @classmethod
    def check(cls, problem) -> None:
        """Raise SceneError if the problem lacks what this (selected) effect needs."""

    def momentum(self, s):
        return None

    def momentum_flux(self, s):
        """A streamwise momentum flux (shear stress) added to the solid's, at the n + 2 places
        [x = 0, the n faces, x = H]; ``s.extra_sources`` holds the sources of the extra fields."""
        return None

    def energy(self, s) -> dict:
        return {}

    def pressure_gradient(self, s):
        return None

    def extra_sources(self, s) -> dict:
        """Volumetric sources in the equations of fields other effects add: {field: array}."""
        return {}

    def equation(self, s, field: str, sources):
        """Residual rows of a field this effect adds, given the others' ``sources``."""
        raise NotImplementedError(f"{type(self).__name__} adds no field {field!r}")

    def initial_field(self, model, field: str, base: dict):
        """A first guess of a field this effect adds, from the base fields' guess."""
        raise NotImplementedError(f"{type(self).__name__} adds no field {field!r}")

    def initial_temperature(self, problem, shear: float):
        """A first guess of T (in U²) for a mean shear rate ``shear`` (in U/σ), or None. The
        model starts from the lowest guess its effects propose."""
        return None

    def report(self, s) -> dict:
        """Profiles and wall quantities this effect adds to a solution's summary."""
        return {}

    def validity_warnings(self, s) -> list[str]:
        """Where a converged state leaves the validity ranges of this effect's closures."""
        return []


class CollisionalTransport(Effect):
    """Collisional stress and conduction (always): the divergence terms of (3.25)/(3.32) and
    (3.26)/(3.33), assembled by the model, and shear production η (r d(u/r)/dr)²."""

    name = "collisional_transport"
    reference = "Eqs. (3.25)-(3.26), (3.32)-(3.33)"

    @classmethod
    def applies(cls, problem):
        return True

    def energy(self, s):
        return {"shear_production": s.shear_production}


class InelasticDissipation(Effect):
    """Collisional dissipation γ (3.10) with the effective restitution e_eff (3.16)."""

    name = "inelastic_dissipation"
    reference = "Eqs. (3.10), (3.16)-(3.17)"

    @classmethod
    def applies(cls, problem):
        return problem.e_eff < 1.0

    def energy(self, s):
        gamma = s.problem.transport.dissipation(s.nu, s.G, s.problem.e_eff) * s.w**3
        return {"collisional_dissipation": -gamma}


class SideWalls(Effect):
    """Flat frictional side walls a depth W apart, depth-averaged (Jenkins & Arnarson):
    the side-wall shear (τ⁺ − τ⁻)/W in (3.25), the fluxes (q⁺ + q⁻)/W and the shear
    production of the z-linear side-wall stress in (3.26)/(3.33), with the walls of
    (3.27)-(3.28)."""

    name = "side_walls"
    reference = "Eqs. (3.25)-(3.28), (3.32)-(3.33)"

    @classmethod
    def applies(cls, problem):
        return problem.W is not None

    @staticmethod
    def contact(s, wall):
        """(traction S, energy flux Q) of a side wall at rest on the flow, at every node: the
        slip is −u and N = P, so S = (S/N)(−u, w) P (3.27) and Q = (Q/(N√T))(−u, w) P w (3.28).
        A state may bring its own ``side_wall_contact(wall)``: a binary mixture sums the
        species' contributions (3.53)-(3.54) (granulex.mixture_model)."""
        own = getattr(s, "side_wall_contact", None)
        if own is not None:
            return own(wall)
        return wall.stress_ratio(-s.u, s.w) * s.P, wall.energy_flux(-s.u, s.w) * s.P * s.w

    def _contacts(self, s):
        return [self.contact(s, wall) for wall in s.problem.side_walls]

    def _tractions(self, s):
        return [S for S, _ in self._contacts(s)]

    def momentum(self, s):
        return sum(self._tractions(s)) / s.problem.W

    def energy(self, s):
        flux = sum(Q for _, Q in self._contacts(s)) / s.problem.W
        return {"side_wall_flux": flux, "side_wall_shear_production": side_wall_production(*self._tractions(s), s.eta)}


def side_wall_production(front, rear, eta):
    """Depth average of τ_xz²/η for a stress linear in z between the side walls, whose
    tractions on the flow are ``front`` (z = +W/2) and ``rear`` (z = −W/2): with
    τ⁺ − τ⁻ = S_front + S_rear and τ⁺ + τ⁻ = S_front − S_rear (3.26), (4.40),
    ⟨τ²⟩ = (τ⁺ − τ⁻)²/12 + (τ⁺ + τ⁻)²/4."""
    return ((front + rear) ** 2 / 12.0 + (front - rear) ** 2 / 4.0) / eta


class BodyForce(Effect):
    """Streamwise body force ρf in (3.18)/(3.25); dimensionless νFr with Fr = fσ/U²."""

    name = "body_force"
    reference = "Eqs. (3.18), (3.25)"

    @classmethod
    def applies(cls, problem):
        return problem.Fr != 0.0

    def momentum(self, s):
        return s.nu * s.problem.Fr


class Curvature(Effect):
    """Centripetal acceleration of the azimuthal flow in an annulus: dP/dr = ρu²/r (3.31),
    which makes the pressure non-uniform and enters the volume-fraction balance (3.35).
    (The metric factors r², r³ of (3.32)-(3.33) belong to the annulus geometry.) ρ is the
    state's mass density (ν for one species, in ρ_s; Σ ρ_i for a binary mixture, where u²/r
    replaces g in (3.37) and in the segregation equation, §3.2.3)."""

    name = "curvature"
    reference = "Eqs. (3.31), (3.35); for mixtures (3.37), (3.51)-(3.52), (3.63) with g → −u²/r (§3.2.3)"

    @classmethod
    def applies(cls, problem):
        return problem.metric == "cylindrical"

    def pressure_gradient(self, s):
        return s.rho * s.u**2 / s.r



# =========================================================================== gas (Chapter 4)
# Rectilinear flow between bumpy walls, planar metric (the scene conversion rejects a gas in
# an annulus): the 1-D flow (4.18)-(4.20) and, with side walls, its depth-averaged integral
# form (4.38)-(4.41) with the side-wall gas gradient model (4.43)-(4.50). In units of σ, U
# and ρ_s: µ̃ = µ_g/(ρ_s σ U) = 1/(18 St H), ρ̃ = ρ_g/ρ_s, w = √T, and the gas velocity u_g is
# the field "u_g" of GasMomentum. The formulas of Drag, ViscousDissipation,
# RelativeMotionProduction and GasPressureGradient are pointwise: the 2-D cross-section model
# passes them its (y, z) state.


def _gas(s):
    """Node and face quantities of the gas shared by the gas effects (computed once per state).

    R_µ(ν) at the nodes; at the faces ν_f and the mixture stress (T_gs + T_g)_xy =
    R_µ µ_g du_g/dy of (4.16), with R_µ and ν averaged from the adjacent nodes; the
    gas-phase part (1 − ν_f) of it is the gas flux, the part ν_f acts on the solid (4.15).
    """
    g = getattr(s, "_gas_cache", None)
    if g is None:
        pb = s.problem
        R_mu = pb.suspension_viscosity.R_mu(s.nu)
        nu_f = 0.5 * (s.nu[..., 1:] + s.nu[..., :-1])
        R_mu_f = 0.5 * (R_mu[..., 1:] + R_mu[..., :-1])
        mixture = R_mu_f * pb.mu_g * np.diff(s.u_g) / s.model.h
        g = SimpleNamespace(R_mu=R_mu, nu_f=nu_f, mixture=mixture, gas_flux=(1.0 - nu_f) * mixture,
                            side=_side_wall_gas_gradient(s, R_mu) if pb.W is not None else None)
        s._gas_cache = g
    return g


def _side_wall_gas_gradient(s, R_mu):
    """The side-wall gas gradient model (4.43)-(4.50) of the depth-averaged equations.

    Gas and grains sheared between two flat plates a depth W apart, the gas with no slip at
    the plates: u_g = (u_s − (1 − ν) dP_g/dx/β)[1 − cosh(kz/W)/cosh(k/2)] (4.43), with
    k = (W/σ)[18ν(1 − ν)R_drag/R_µ]^½ (4.44), i.e. k²/W² = β/((1 − ν)R_µ µ_g). For k ≫ 1 the
    depth average ū_g is the core value (4.46), so ∂u_g/∂z = ∓(k/W) ū_g at z = ±W/2 (4.47),
    relative to the side walls at rest. The mixture stress R_µ µ_g ∂u_g/∂z then exerts the
    same traction t = −R_µ µ_g k ū_g/W on the flow at both walls, a force
    (τ⁺ − τ⁻)/W = 2t/W per unit volume; (4.15) splits it: (1 − ν) on the gas, (4.48) and
    (4.50), and ν on the grains, (4.39) and (4.49).
    """
    pb = s.problem
    k = pb.W * np.sqrt(18.0 * s.nu * (1.0 - s.nu) * pb.drag.R_drag(s.nu) / R_mu)
    traction = -R_mu * pb.mu_g * k * s.u_g / pb.W  # mixture stress on the flow at each side wall
    return SimpleNamespace(k=k, traction=traction, force=2.0 * traction / pb.W)


def _side_wall_gas_on_solid(s):
    """ν t at each side wall, the gas-transmitted traction on the grains (4.39), (4.49)."""
    return s.nu * _gas(s).side.traction


def gas_wall_stress(s):
    """The gas-phase shear stress T_g = (1 − ν)R_µ µ_g du_g/dy at x = 0 and x = H.

    The gas velocity is imposed at the walls (Dirichlet rows), so the stress there is the
    reaction that balances the wall half cells: T_g(0) = F_½ + V₀ S₀ and
    T_g(H) = F_{n−½} − V_n S_n, with F the face fluxes and S the gas sources (drag, pressure
    gradient). With it the gas momentum telescopes exactly, walls included.
    """
    g = _gas(s)
    S = s.extra_sources["u_g"]
    V = s.model.volume
    return g.gas_flux[..., 0] + V[0] * S[..., 0], g.gas_flux[..., -1] - V[-1] * S[..., -1]


def _gas_on_solid_at_walls(s):
    """T_gs at the walls: the gas-phase wall stress split in proportion ν/(1 − ν), Eq. (4.15)."""
    return tuple(nu / (1.0 - nu) * tau for nu, tau in zip((s.nu[..., 0], s.nu[..., -1]), gas_wall_stress(s)))


def _beta(s):
    """β σ/(ρ_s U) = 18 µ̃ ν (1 − ν)² R_drag(ν) (after Eq. 4.3)."""
    pb = s.problem
    return 18.0 * pb.mu_g * s.nu * (1.0 - s.nu) ** 2 * pb.drag.R_drag(s.nu)


def _Re_T(s):
    """Re_T = ρ_g σ T^½/µ_g = ρ̃ w/µ̃ (after Eq. 4.7)."""
    return s.problem.rho_g * s.w / s.problem.mu_g


class GasEffect(Effect):
    """Present when the scene has a gas."""

    @classmethod
    def applies(cls, problem):
        return problem.has_gas


class GasMomentum(GasEffect):
    """The gas velocity u_g and its momentum balance (4.19):
    d/dy[(1 − ν)R_µ µ_g du_g/dy] − β(u_g − u_s) − (1 − ν) dP_g/dx = 0, the source terms given
    by the drag and gas_pressure_gradient effects, with no slip for the gas at the flow
    boundary (u_g = wall speed, a radius from the crests of the wall spheres, §4.2.1). With
    side walls u_g is the side-wall average of the integral form (4.41), whose side-wall
    shear the side-wall gas gradient model (4.47)-(4.50) closes."""

    name = "gas_momentum"
    reference = "Eqs. (4.13), (4.15)-(4.17), (4.19); with side walls (4.41), (4.43)-(4.50)"
    fields = ("u_g",)

    def equation(self, s, field, sources):
        pb = s.problem
        V = s.model.volume
        interior = np.diff(_gas(s).gas_flux) + V[1:-1] * sources[..., 1:-1]
        # scaled by µ̃, so that they do not vanish with the gas viscosity (St → ∞)
        return np.concatenate([(s.u_g[..., 0] - pb.wall_speeds[0])[..., None], interior / pb.mu_g,
                               (s.u_g[..., -1] - pb.wall_speeds[1])[..., None]], axis=-1)

    def extra_sources(self, s):
        """With side walls, the depth-averaged gas-phase side-wall shear (τ_g⁺ − τ_g⁻)/W =
        −2(1 − ν)R_µ µ_g k ū_g/W² of (4.41), (4.48), (4.50)."""
        if s.problem.W is None:
            return {}
        return {"u_g": (1.0 - s.nu) * _gas(s).side.force}

    def initial_field(self, model, field, base):
        return np.array(base["u"], dtype=float)

    SIDE_WALL_K_MIN = 3.0  # below it tanh(k/2) and the mean-to-core ratio 1 − 2 tanh(k/2)/k of (4.43) are far from 1

    def validity_warnings(self, s):
        notes = s.problem.suspension_viscosity.check_validity(nu=s.nu)
        if s.problem.W is not None:
            k = np.real(_gas(s).side.k)
            if np.min(k) < self.SIDE_WALL_K_MIN:
                notes.append(f"gas_momentum: the side-wall gas gradient model (4.47) assumes k ≫ 1, but "
                             f"k = (W/σ)[18ν(1 − ν)R_drag/R_µ]^½ falls to {np.min(k):.3g}")
        return notes

    def report(self, s):
        g = _gas(s)
        walls = gas_wall_stress(s)
        out = {"u_g": np.real(s.u_g), "slip_gas_minus_solid": np.real(s.u_g - s.u),
               "mixture_shear_stress_faces": np.real(g.mixture),  # R_µ µ_g du_g/dy (Figs. 4.6, 4.9)
               "gas_shear_stress_walls": [float(np.real(t)) for t in walls]}
        if g.side is not None:
            out.update(side_wall_k=np.real(g.side.k),  # (4.44)
                       gas_side_wall_shear_stress=np.real((1.0 - s.nu) * g.side.traction))  # τ_g⁺ (4.48)
        return out


class Drag(GasEffect):
    """Gas–solid drag β(u_g − u_s) in the solid momentum (4.18), −β(u_g − u_s) in the gas's (4.19)."""

    name = "drag"
    reference = "Eqs. (4.2), (4.10)-(4.11), (4.13), (4.18)-(4.19)"
    requires = ("gas_momentum",)

    def momentum(self, s):
        return _beta(s) * (s.u_g - s.u)

    def extra_sources(self, s):
        return {"u_g": -_beta(s) * (s.u_g - s.u)}

    def validity_warnings(self, s):
        return s.problem.drag.check_validity(nu=s.nu)


class ViscousDissipation(GasEffect):
    """Viscous dissipation of fluctuation energy −γ_vis = −54 µ_g T ν R_diss/σ² in (4.20), with
    R_diss(ν, G, ε_m, Re_T) from the scene's viscous_dissipation closure."""

    name = "viscous_dissipation"
    reference = "Eqs. (4.3)-(4.4), (4.7), (4.20)"

    @classmethod
    def check(cls, problem):
        if problem.eps_m is None:
            raise SceneError("gas.pressure", MISSING,
                             "the gas pressure (with its temperature and molar mass, or density): the effect "
                             "'viscous_dissipation' needs the lubrication cut-off ε_m = 9.76 λ_g/σ (4.4), hence "
                             "the mean free path; or exclude viscous_dissipation")

    def initial_temperature(self, problem, shear):
        """The simple-shear balance of production with collisional and viscous dissipation, (7.4)."""
        from .simple_shear import fluctuation_velocity

        pb = problem
        x = fluctuation_velocity(pb.nu_bar, shear / (18.0 * pb.mu_g), density_ratio=pb.rho_g, e_eff=pb.e_eff,
                                 eps_m=pb.eps_m, radial_distribution=pb.radial_distribution, transport=pb.transport,
                                 viscous_dissipation=pb.viscous_dissipation)
        return (x * shear) ** 2

    def energy(self, s):
        pb = s.problem
        R = pb.viscous_dissipation.R_diss(s.nu, s.G, pb.eps_m, _Re_T(s))
        return {"viscous_dissipation": -54.0 * pb.mu_g * s.T * s.nu * R}

    def validity_warnings(self, s):
        pb = s.problem
        return pb.viscous_dissipation.check_validity(nu=s.nu, Re_T=_Re_T(s), eps_m=pb.eps_m)


class RelativeMotionProduction(GasEffect):
    """Production by the mean gas–solid slip, +γ_rel of Eq. (4.8) in (4.20):
    γ_rel = 162 µ_g² ν (1 − ν)² S*(ν) (u_g − u_s)²/(ρ_s σ³ T^½), S* from the scene's closure
    with the drag closure's R_drag."""

    name = "relative_motion_production"
    reference = "Eqs. (4.3), (4.8)-(4.9), (4.20)"
    requires = ("gas_momentum",)

    def energy(self, s):
        pb = s.problem
        S_star = pb.relative_motion_production.S_star(s.nu, s.G, pb.drag.R_drag(s.nu))
        rate = 162.0 * pb.mu_g**2 * s.nu * (1.0 - s.nu) ** 2 * S_star * (s.u_g - s.u) ** 2 / s.w
        return {"relative_motion_production": rate}

    def validity_warnings(self, s):
        pb = s.problem
        return pb.relative_motion_production.check_validity(nu=s.nu) + pb.drag.check_validity(nu=s.nu)


class GasViscousStress(GasEffect):
    """The stress the gas transmits to the solid, T_gs = ν R_µ µ_g du_g/dy (4.14)-(4.17): the
    flux νR_µ µ_g du_g/dy added to the solid stress in (4.18) and its production
    νR_µ µ_g (du_g/dy)(du_s/dy) in (4.20). At the walls T_gs is the gas wall stress split by
    (4.15), T_gs = ν T_g/(1 − ν), and du_s/dy = τ_w/η as in the shear production. With side
    walls, the gas-on-solid side-wall shear of (4.38)-(4.39) and its part of the side-wall
    shear production (4.40), from the side-wall gas gradient model (4.47), (4.49)."""

    name = "gas_viscous_stress"
    reference = "Eqs. (4.14)-(4.17), (4.18), (4.20); with side walls (4.38)-(4.40), (4.49)"
    requires = ("gas_momentum",)

    def momentum_flux(self, s):
        g = _gas(s)
        t0, t1 = _gas_on_solid_at_walls(s)
        return np.concatenate([t0[..., None], g.nu_f * g.mixture, t1[..., None]], axis=-1)

    def momentum(self, s):
        """With side walls, the gas-on-solid side-wall shear (τ_gs⁺ − τ_gs⁻)/W = 2νt/W of (4.38)."""
        if s.problem.W is None:
            return None
        return 2.0 * _side_wall_gas_on_solid(s) / s.problem.W

    def energy(self, s):
        g = _gas(s)
        face = g.nu_f * g.mixture * s.shear_face
        t0, t1 = _gas_on_solid_at_walls(s)
        prod = np.empty_like(face, shape=s.u.shape)
        prod[..., 1:-1] = 0.5 * (face[..., 1:] + face[..., :-1])
        prod[..., 0] = 0.5 * (t0 * s.tau_wall[0] / s.eta[..., 0] + face[..., 0])
        prod[..., -1] = 0.5 * (t1 * s.tau_wall[1] / s.eta[..., -1] + face[..., -1])
        out = {"gas_stress_production": prod}
        if s.problem.W is not None:
            out["side_wall_gas_stress_production"] = self._side_wall_production(s)
        return out

    @staticmethod
    def _side_wall_production(s):
        """What the gas-on-solid side-wall traction adds to the production of the z-linear
        side-wall stress: (4.40) squares the total traction τ_s + τ_gs at each side wall, so
        this is ⟨(τ_s + τ_gs)²⟩/η − ⟨τ_s²⟩/η (the second is side_walls' term)."""
        t = _side_wall_gas_on_solid(s)
        if "side_walls" in s.problem.active_effects:
            front, rear = SideWalls()._tractions(s)
        else:
            front = rear = 0.0
        return side_wall_production(front + t, rear + t, s.eta) - side_wall_production(front, rear, s.eta)

    def report(self, s):
        out = {"gas_on_solid_shear_stress_walls": [float(np.real(t)) for t in _gas_on_solid_at_walls(s)]}
        if s.problem.W is not None:
            out["gas_on_solid_side_wall_shear_stress"] = np.real(_side_wall_gas_on_solid(s))  # τ_gs⁺ (4.39)
        return out


class GasPressureGradient(GasEffect):
    """A streamwise gas pressure gradient: −ν dP_g/dx on the solid (4.18), −(1 − ν) dP_g/dx on the
    gas (4.19); dimensionless (dP_g/dx) σ/(ρ_s U²) = −R_τ/(H/σ)²."""

    name = "gas_pressure_gradient"
    reference = "Eqs. (4.2), (4.13), (4.18)-(4.19)"
    requires = ("gas_momentum",)

    @classmethod
    def applies(cls, problem):
        return problem.has_gas and problem.R_tau != 0.0

    def momentum(self, s):
        return -s.nu * s.problem.dpg_dx

    def extra_sources(self, s):
        return {"u_g": -(1.0 - s.nu) * s.problem.dpg_dx}


EFFECTS = (CollisionalTransport, InelasticDissipation, SideWalls, BodyForce, Curvature,
           GasMomentum, Drag, ViscousDissipation, RelativeMotionProduction, GasViscousStress, GasPressureGradient)
REQUIRED = ("collisional_transport",)


def select_effects(problem, exclude=()) -> list[Effect]:
    """The effects a problem calls for, less those the user excluded; an effect whose
    ``requires`` were excluded, or whose :meth:`Effect.check` fails, is a SceneError."""
    known = {e.name: e for e in EFFECTS}
    for name in exclude:
        if name not in known:
            raise SceneError("effects.exclude", name, f"one of {', '.join(known)}")
        if name in REQUIRED:
            raise SceneError("effects.exclude", name, "an effect that can be removed (collisional transport "
                                                      "is the model itself)")
        if not known[name].applies(problem):
            raise SceneError("effects.exclude", name, "an effect this scene has (it is not present)")
    selected = [cls for cls in EFFECTS if cls.applies(problem) and cls.name not in exclude]
    names = {cls.name for cls in selected}
    for cls in selected:
        for needed in cls.requires:
            if needed not in names:
                raise SceneError("effects.exclude", needed,
                                 f"'{needed}' kept, or '{cls.name}' excluded too: the effect '{cls.name}' needs "
                                 f"'{needed}'" + (f" (the field {', '.join(known[needed].fields)})"
                                                  if known[needed].fields else ""))
        cls.check(problem)
    return [cls() for cls in selected]

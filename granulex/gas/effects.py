"""The gas effects of Chapter 4, registered in ``granulex.effects``.

Flow between bumpy walls: the 1-D flow (4.18)-(4.20) and, with side walls, its
depth-averaged integral form (4.38)-(4.41) with the side-wall gas gradient model
(4.43)-(4.50); and the 2-D cross section (4.30)-(4.37), whose flux terms are assembled in
granulex.gas.cross_section. In units of σ, U and ρ_s: µ̃ = µ_g/(ρ_s σ U) = 1/(18 St H),
ρ̃ = ρ_g/ρ_s, w = √T, and the gas velocity u_g is the field "u_g" of :class:`GasMomentum`.
The formulas of Drag, ViscousDissipation, RelativeMotionProduction and GasPressureGradient
are pointwise, the same in both models.

In the axisymmetric Couette annulus (1-D model), the same equations in the cylindrical
coordinates of (3.31)-(3.35), y → r and x → θ: the gas shear rate is r d(u_g/r)/dr as the
solid's, the gas momentum balance is the torque balance
(1/r²) d/dr[r²(1 − ν)R_µ µ_g r d(u_g/r)/dr] − β(u_g − u_s) − (1 − ν)(1/r)∂P_g/∂θ = 0, a
constant ∂P_g/∂θ (gas injected at a distributor) gives R_τ at the mean radius and falls as
R̄/r across the gap, and the gas's centripetal pressure dP_g/dr = ρ_g u_g²/r buoys the grains
in (3.31) (:class:`GasCentripetalPressure`). The model's r² and r weights of the solid's
torque and energy balances apply to the gas terms as to the dry ones.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..core.errors import MISSING, SceneError
from ..physics.boundaries import ImposedPlane
from ..physics.dry_effects import SideWalls, side_wall_production
from ..physics.effects import Effect
from . import cross_section as two_d
from .groups import side_wall_k
from .simple_shear import fluctuation_velocity

MODELS = ("fully_developed_1d", "cross_section")


def _in_2d(s) -> bool:
    return s.model.discretisation == "fv2d"


def _gas(s):
    """Node and face quantities of the gas shared by the 1-D gas effects (computed once per
    state). R_µ(ν) at the nodes; at the faces ν_f and the mixture stress (T_gs + T_g)_xy =
    R_µ µ_g du_g/dy of (4.16), with R_µ and ν averaged from the adjacent nodes; the gas-phase
    part (1 − ν_f) of it is the gas flux, the part ν_f acts on the solid (4.15)."""

    def compute(s):
        pb = s.problem
        gas = pb.part("gas")
        R_mu = gas.suspension_viscosity.R_mu(s.nu)
        nu_f = 0.5 * (s.nu[..., 1:] + s.nu[..., :-1])
        R_mu_f = 0.5 * (R_mu[..., 1:] + R_mu[..., :-1])
        m = s.model  # the gas shear rate r d(u_g/r)/dr at the faces (du_g/dy in a channel, where r = 1)
        mixture = R_mu_f * gas.mu_g(pb.H) * m.rf * np.diff(s.fields["u_g"] / m.r) / m.h
        return SimpleNamespace(R_mu=R_mu, nu_f=nu_f, mixture=mixture, gas_flux=(1.0 - nu_f) * mixture,
                               side=_side_wall_gas_gradient(s, R_mu) if pb.W is not None else None)

    return s.memo("gas", compute)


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
    gas = pb.part("gas")
    k = side_wall_k(pb.W, s.nu, drag_resistance(s), R_mu)
    traction = -R_mu * gas.mu_g(pb.H) * k * s.fields["u_g"] / pb.W  # mixture stress on the flow at each side wall
    return SimpleNamespace(k=k, traction=traction, force=2.0 * traction / pb.W)


def _side_wall_gas_on_solid(s):
    """ν t at each side wall, the gas-transmitted traction on the grains (4.39), (4.49)."""
    return s.nu * _gas(s).side.traction


def gas_wall_stress(s):
    """The gas-phase shear stress T_g = (1 − ν)R_µ µ_g du_g/dy at x = 0 and x = H.

    The gas velocity is imposed at the walls (Dirichlet rows), so the stress there is the
    reaction that balances the wall half cells: T_g(0) = F_½ + V₀ S₀ and
    T_g(H) = F_{n−½} − V_n S_n, with F the face fluxes and S the gas sources (drag, pressure
    gradient); in the annulus the same balance of torques, r²F and r²S. With it the gas
    momentum telescopes exactly, walls included.
    """
    g, m = _gas(s), s.model
    S = s.extra_sources["u_g"]
    V, r2, rf2 = m.volume, m.r**2, m.rf**2
    return ((rf2[0] * g.gas_flux[..., 0] + V[0] * r2[0] * S[..., 0]) / r2[0],
            (rf2[-1] * g.gas_flux[..., -1] - V[-1] * r2[-1] * S[..., -1]) / r2[-1])


def _gas_on_solid_at_walls(s):
    """T_gs at the walls: the gas-phase wall stress split in proportion ν/(1 − ν), Eq. (4.15)."""
    return tuple(nu / (1.0 - nu) * tau for nu, tau in zip((s.nu[..., 0], s.nu[..., -1]), gas_wall_stress(s)))


def drag_resistance(s):
    """R_drag(ν) of the scene's drag closure, once per state (several effects read it)."""
    return s.memo("R_drag", lambda st: st.problem.part("gas").drag.R_drag(st.nu))


def beta(s):
    """β σ/(ρ_s U) = 18 µ̃ ν (1 − ν)² R_drag(ν) (after Eq. 4.3), once per state."""
    def compute(st):
        pb = st.problem
        return 18.0 * pb.part("gas").mu_g(pb.H) * st.nu * (1.0 - st.nu) ** 2 * drag_resistance(st)

    return s.memo("beta", compute)


def _Re_T(s):
    """Re_T = ρ_g σ T^½/µ_g = ρ̃ w/µ̃ (after Eq. 4.7)."""
    gas = s.problem.part("gas")
    return gas.rho_g * s.w / gas.mu_g(s.problem.H)


class GasEffect(Effect):
    """Present when the problem has a gas part; evaluated by the 1-D model and the cross section."""

    supports = MODELS

    @classmethod
    def applies(cls, problem):
        return "gas" in problem.parts


class GasMomentum(GasEffect):
    """The gas velocity u_g and its momentum balance (4.19):
    d/dy[(1 − ν)R_µ µ_g du_g/dy] − β(u_g − u_s) − (1 − ν) dP_g/dx = 0, the source terms given
    by the drag and gas_pressure_gradient effects, with no slip for the gas at the flow
    boundary (u_g = wall speed, a radius from the crests of the wall spheres, §4.2.1). With
    side walls u_g is the side-wall average of the integral form (4.41), whose side-wall
    shear the side-wall gas gradient model (4.47)-(4.50) closes. In the cross section, the
    2-D balance (4.32) with no slip on all four sides (granulex.gas.cross_section)."""

    name = "gas_momentum"
    reference = "Eqs. (4.13), (4.15)-(4.17), (4.19); with side walls (4.41), (4.43)-(4.50); 2-D (4.30)-(4.32)"
    order = 100
    fields = ("u_g",)

    @classmethod
    def check(cls, problem):
        for k, wall in enumerate(problem.walls):
            if isinstance(wall, ImposedPlane):
                raise SceneError(f"walls.{problem.wall_names[k]}.type", "imposed_state",
                                 "a wall condition: imposed planes are implemented for dry flows (the gas velocity "
                                 "would need its own value at the plane)")

    def equation(self, s, field, sources):
        if _in_2d(s):
            return two_d.assembly(s).R_g
        pb, m = s.problem, s.model
        r2 = m.r**2  # torques in the annulus; ones in a channel
        interior = (np.diff(m.rf**2 * _gas(s).gas_flux) + (m.volume * r2)[1:-1] * sources[..., 1:-1]) / r2[1:-1]
        # scaled by µ̃, so that they do not vanish with the gas viscosity (St → ∞)
        u_g = s.fields["u_g"]
        return np.concatenate([(u_g[..., 0] - pb.wall_speeds[0])[..., None], interior / pb.part("gas").mu_g(pb.H),
                               (u_g[..., -1] - pb.wall_speeds[1])[..., None]], axis=-1)

    def extra_sources(self, s):
        """With side walls, the depth-averaged gas-phase side-wall shear (τ_g⁺ − τ_g⁻)/W =
        −2(1 − ν)R_µ µ_g k ū_g/W² of (4.41), (4.48), (4.50) (the cross section resolves it)."""
        if s.problem.W is None or _in_2d(s):
            return {}
        return {"u_g": (1.0 - s.nu) * _gas(s).side.force}

    def initial_field(self, model, field, base):
        if model.discretisation == "fv2d":
            return two_d.initial_gas_velocity(model, base)
        return np.array(base["u"], dtype=float)

    SIDE_WALL_K_MIN = 3.0  # below it tanh(k/2) and the mean-to-core ratio 1 − 2 tanh(k/2)/k of (4.43) are far from 1

    def validity_warnings(self, s):
        notes = s.problem.part("gas").suspension_viscosity.check_validity(nu=s.nu)
        if s.problem.W is not None and not _in_2d(s):
            k = np.real(_gas(s).side.k)
            if np.min(k) < self.SIDE_WALL_K_MIN:
                notes.append(f"gas_momentum: the side-wall gas gradient model (4.47) assumes k ≫ 1, but "
                             f"k = (W/σ)[18ν(1 − ν)R_drag/R_µ]^½ falls to {np.min(k):.3g}")
        return notes

    def report(self, s):
        if _in_2d(s):
            return two_d.gas_report(s)
        g = _gas(s)
        walls = gas_wall_stress(s)
        u_g = s.fields["u_g"]
        out = {"u_g": np.real(u_g), "slip_gas_minus_solid": np.real(u_g - s.u),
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
    order = 110
    requires = ("gas_momentum",)

    def momentum(self, s):
        return beta(s) * (s.fields["u_g"] - s.u)

    def extra_sources(self, s):
        return {"u_g": -beta(s) * (s.fields["u_g"] - s.u)}

    def validity_warnings(self, s):
        return s.problem.part("gas").drag.check_validity(nu=s.nu)


class ViscousDissipation(GasEffect):
    """Viscous dissipation of fluctuation energy −γ_vis = −54 µ_g T ν R_diss/σ² in (4.20), with
    R_diss(ν, G, ε_m, Re_T) from the scene's viscous_dissipation closure."""

    name = "viscous_dissipation"
    reference = "Eqs. (4.3)-(4.4), (4.7), (4.20)"
    order = 120
    dissipative = True

    @classmethod
    def check(cls, problem):
        if problem.part("gas").eps_m is None:
            raise SceneError("gas.pressure", MISSING,
                             "the gas pressure (with its temperature and molar mass, or density): the effect "
                             "'viscous_dissipation' needs the lubrication cut-off ε_m = 9.76 λ_g/σ (4.4), hence "
                             "the mean free path; or exclude viscous_dissipation")

    def initial_temperature(self, problem, shear):
        """The simple-shear balance of production with collisional and viscous dissipation, (7.4)."""
        pb, gas = problem, problem.part("gas")
        x = fluctuation_velocity(pb.nu_bar, shear / (18.0 * gas.mu_g(pb.H)), density_ratio=gas.rho_g, e_eff=pb.e_eff,
                                 eps_m=gas.eps_m, radial_distribution=pb.radial_distribution, transport=pb.transport,
                                 viscous_dissipation=gas.viscous_dissipation)
        return (x * shear) ** 2

    def energy(self, s):
        pb, gas = s.problem, s.problem.part("gas")
        R = gas.viscous_dissipation.R_diss(s.nu, s.G, gas.eps_m, _Re_T(s))
        return {"viscous_dissipation": -54.0 * gas.mu_g(pb.H) * s.T * s.nu * R}

    def validity_warnings(self, s):
        gas = s.problem.part("gas")
        return gas.viscous_dissipation.check_validity(nu=s.nu, Re_T=_Re_T(s), eps_m=gas.eps_m)


class RelativeMotionProduction(GasEffect):
    """Production by the mean gas–solid slip, +γ_rel of Eq. (4.8) in (4.20):
    γ_rel = 162 µ_g² ν (1 − ν)² S*(ν) (u_g − u_s)²/(ρ_s σ³ T^½), S* from the scene's closure
    with the drag closure's R_drag."""

    name = "relative_motion_production"
    reference = "Eqs. (4.3), (4.8)-(4.9), (4.20)"
    order = 130
    requires = ("gas_momentum",)

    def energy(self, s):
        pb, gas = s.problem, s.problem.part("gas")
        S_star = gas.relative_motion_production.S_star(s.nu, s.G, drag_resistance(s))
        rate = 162.0 * gas.mu_g(pb.H) ** 2 * s.nu * (1.0 - s.nu) ** 2 * S_star * (s.fields["u_g"] - s.u) ** 2 / s.w
        return {"relative_motion_production": rate}

    def validity_warnings(self, s):
        gas = s.problem.part("gas")
        return gas.relative_motion_production.check_validity(nu=s.nu) + gas.drag.check_validity(nu=s.nu)


class GasViscousStress(GasEffect):
    """The stress the gas transmits to the solid, T_gs = ν R_µ µ_g du_g/dy (4.14)-(4.17): the
    flux νR_µ µ_g du_g/dy added to the solid stress in (4.18) and its production
    νR_µ µ_g (du_g/dy)(du_s/dy) in (4.20). At the walls T_gs is the gas wall stress split by
    (4.15), T_gs = ν T_g/(1 − ν), and du_s/dy = τ_w/η as in the shear production. With side
    walls, the gas-on-solid side-wall shear of (4.38)-(4.39) and its part of the side-wall
    shear production (4.40), from the side-wall gas gradient model (4.47), (4.49). In the
    cross section, the 2-D forms (4.30), (4.33) (granulex.gas.cross_section)."""

    name = "gas_viscous_stress"
    reference = "Eqs. (4.14)-(4.17), (4.18), (4.20); with side walls (4.38)-(4.40), (4.49); 2-D (4.30), (4.33)"
    order = 140
    requires = ("gas_momentum",)

    def momentum_flux(self, s):
        if _in_2d(s):
            return two_d.assembly(s).on_solid
        g = _gas(s)
        t0, t1 = _gas_on_solid_at_walls(s)
        return np.concatenate([t0[..., None], g.nu_f * g.mixture, t1[..., None]], axis=-1)

    def momentum(self, s):
        """With side walls, the gas-on-solid side-wall shear (τ_gs⁺ − τ_gs⁻)/W = 2νt/W of (4.38)."""
        if s.problem.W is None or _in_2d(s):
            return None
        return 2.0 * _side_wall_gas_on_solid(s) / s.problem.W

    def energy(self, s):
        if _in_2d(s):
            return {"gas_stress_production": two_d.assembly(s).production}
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
            front, rear = SideWalls().tractions(s)
        else:
            front = rear = 0.0
        return side_wall_production(front + t, rear + t, s.eta) - side_wall_production(front, rear, s.eta)

    def report(self, s):
        if _in_2d(s):
            return two_d.gas_on_solid_report(s)
        out = {"gas_on_solid_shear_stress_walls": [float(np.real(t)) for t in _gas_on_solid_at_walls(s)]}
        if s.problem.W is not None:
            out["gas_on_solid_side_wall_shear_stress"] = np.real(_side_wall_gas_on_solid(s))  # τ_gs⁺ (4.39)
        return out


class GasPressureGradient(GasEffect):
    """A streamwise gas pressure gradient: −ν dP_g/dx on the solid (4.18), −(1 − ν) dP_g/dx on the
    gas (4.19); dimensionless (dP_g/dx) σ/(ρ_s U²) = −R_τ/(H/σ)². In the annulus the gradient
    is (1/r)∂P_g/∂θ with ∂P_g/∂θ uniform across the gap, R_τ its value at the mean radius R̄
    (as R_τ = ΔP_g/(πR)/(ρ_s σ (U/H)²) of Appendix E.2): it falls as R̄/r."""

    name = "gas_pressure_gradient"
    reference = "Eqs. (4.2), (4.13), (4.18)-(4.19); annulus: Appendix E.2"
    order = 150
    requires = ("gas_momentum",)

    @classmethod
    def applies(cls, problem):
        return "gas" in problem.parts and problem.part("gas").R_tau != 0.0

    @staticmethod
    def gradient(s):
        pb = s.problem
        dpg_dx = pb.part("gas").dpg_dx(pb.H)
        return dpg_dx * pb.R_bar / s.r if pb.metric == "cylindrical" else dpg_dx

    def momentum(self, s):
        return -s.nu * self.gradient(s)

    def extra_sources(self, s):
        return {"u_g": -(1.0 - s.nu) * self.gradient(s)}


class GasCentripetalPressure(GasEffect):
    """The gas's centripetal pressure in an annulus, dP_g/dr = ρ_g u_g²/r (the gas's radial
    balance, as (3.31) is the grains'), buoys the grains: −ν dP_g/dr in their radial balance,
    dP/dr = ν(ρ_s u² − ρ_g u_g²)/r, with (4.13)'s −ν∇P_g. (In a channel without gravity the
    transverse gas pressure is uniform.)"""

    name = "gas_centripetal_pressure"
    reference = "Eqs. (3.31), (4.13)"
    order = 160
    requires = ("gas_momentum",)
    supports = ("fully_developed_1d",)

    @classmethod
    def applies(cls, problem):
        return "gas" in problem.parts and problem.metric == "cylindrical"

    def pressure_gradient(self, s):
        return -s.nu * s.problem.part("gas").rho_g * s.fields["u_g"] ** 2 / s.r

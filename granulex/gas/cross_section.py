"""The gas terms of the cross-section model (thesis §4.2.4, Eqs. 4.30-4.37).

The gas velocity u_g is a third unknown per node of the (y, z) grid, with no slip on all
four sides of the flow domain (a flow-sphere radius from the bumpy crests and from the flat
side walls): u_g = wall speed on the bumpy walls, 0 on the side walls (at the four corners,
the mean of the two). Its balance ∇·[(1 − ν)R_µ µ_g ∇u_g] + sources = 0 (4.32) and the
gas-transmitted stress νR_µ µ_g ∇u_g on the grains (4.30), with its production
νR_µ µ_g ∇u_g·∇u_s (4.33), are discretised as the model discretises the collisional
stress (its :meth:`~granulex.models.cross_section.CrossSectionModel.divergence`). These are
the 2-D forms of the ``gas_momentum`` and ``gas_viscous_stress`` effects
(granulex.gas.effects), which call them when the cross-section model evaluates them.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from .groups import side_wall_k


def wall_values(model):
    """u_g on the boundary nodes: the bumpy-wall speeds on y = 0, H, the side walls at rest,
    the corners the mean of the two."""
    ug = np.zeros((model.ny + 1, model.nz + 1))
    ug[0], ug[-1] = model.problem.wall_speeds
    ug[[0, 0, -1, -1], [0, -1, 0, -1]] *= 0.5
    return ug


def assembly(s):
    """The gas flux (4.32) and the gas-transmitted stress on the grains (4.30), (4.33),
    computed once per state (from the sources ``s.extra_sources["u_g"]``).

    At a face, ν_f and R_µ,f are the means of the adjacent nodes and the mixture stress
    (4.16) is R_µ,f µ_g ∂u_g/∂n; (1 − ν_f) of it is the gas flux, ν_f acts on the grains
    (4.15). As in the 1-D model, u_g is imposed on the boundary, so the gas stress there
    is the reaction B of the boundary cell (its face fluxes plus its sources), and the
    gas-on-solid boundary stress is ν B/(1 − ν): the solid and gas momenta telescope
    exactly. The production νR_µ µ_g ∇u_g·∇u_s is the mean of the adjacent faces (at the
    boundary, the adjacent face). Returns the gas rows R_g, the boundary stresses, and the
    divergence of the gas-on-solid stress and its production (None without the effect
    gas_viscous_stress)."""

    def compute(s):
        model, pb = s.model, s.problem
        gas = pb.part("gas")
        mu_g = gas.mu_g(pb.H)
        u_g = s.fields["u_g"]
        R_mu = gas.suspension_viscosity.R_mu(s.nu)
        nu_fy, nu_fz = 0.5 * (s.nu[1:] + s.nu[:-1]), 0.5 * (s.nu[:, 1:] + s.nu[:, :-1])
        mix_y = 0.5 * (R_mu[1:] + R_mu[:-1]) * mu_g * np.diff(u_g, axis=0) / model.hy
        mix_z = 0.5 * (R_mu[:, 1:] + R_mu[:, :-1]) * mu_g * np.diff(u_g, axis=1) / model.hz
        zy, zz = np.zeros_like(s.u[0]), np.zeros_like(s.u[:, 0])
        D = (model.divergence((1.0 - nu_fy) * mix_y, (1.0 - nu_fz) * mix_z, zy, zy, zz, zz)
             + model.area * s.extra_sources["u_g"])
        # the gas's boundary flux (Σ stress × length, as the wall terms enter the divergence) per node
        reaction = np.where(model.boundary, -D, 0.0)
        out = SimpleNamespace(R_g=np.where(model.boundary, u_g - wall_values(model), D / mu_g),
                              boundary_flux=reaction, wall_stress=model.boundary_stresses(reaction), on_solid=None,
                              on_solid_boundary_flux=None, on_solid_wall_stress=None, production=None)
        if "gas_viscous_stress" in pb.active_effects:
            out.on_solid_boundary_flux = s.nu / (1.0 - s.nu) * reaction
            out.on_solid_wall_stress = model.boundary_stresses(out.on_solid_boundary_flux)
            out.on_solid = (model.divergence(nu_fy * mix_y, nu_fz * mix_z, zy, zy, zz, zz)
                            + out.on_solid_boundary_flux)
            py, pz = nu_fy * mix_y * s.shear_y, nu_fz * mix_z * s.shear_z
            prod = np.zeros_like(s.u)
            prod[1:-1] += 0.5 * (py[1:] + py[:-1])
            prod[[0, -1]] += py[[0, -1]]
            prod[:, 1:-1] += 0.5 * (pz[:, 1:] + pz[:, :-1])
            prod[:, [0, -1]] += pz[:, [0, -1]]
            out.production = prod
        return out

    return s.memo("gas_2d", compute)


def _boundary_means(model, stresses):
    """Each boundary stress averaged along its boundary."""
    return [float(np.real(np.sum(t * L)) / L.sum()) for t, L in zip(stresses, model.boundary_lengths)]


def gas_report(s):
    """The depth-averaged gas velocity and gas–solid slip, and the gas shear stress on each boundary."""
    model, u_g = s.model, np.real(s.fields["u_g"])
    return {"u_g": model.depth_average(u_g), "slip_gas_minus_solid": model.depth_average(u_g - np.real(s.u)),
            "gas_shear_stress_walls": _boundary_means(model, assembly(s).wall_stress)}


def gas_on_solid_report(s):
    """The gas-on-solid shear stress on each boundary."""
    return {"gas_on_solid_shear_stress_walls": _boundary_means(s.model, assembly(s).on_solid_wall_stress)}


def initial_gas_velocity(model, base):
    """The depth-averaged profile of the seeding 1-D solution (its u_g, else u), times the
    shape of (4.43) between the side walls at rest, with the no-slip values on the boundary."""
    pb = model.problem
    gas = pb.part("gas")
    seed = base["seed"]
    ug = seed["u_g"] if "u_g" in seed else base["u"][:, 0]
    nu = pb.nu_bar
    k = float(np.clip(side_wall_k(pb.W, nu, gas.drag.R_drag(nu), gas.suspension_viscosity.R_mu(nu)), 1e-2, 100.0))
    shape = 1.0 - np.cosh(k * model.z / pb.W) / np.cosh(0.5 * k)
    shape /= 1.0 - 2.0 * np.tanh(0.5 * k) / k  # unit depth average
    return np.where(model.boundary, wall_values(model), ug[:, None] * shape[None, :])

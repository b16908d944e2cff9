"""The effects of a dry granular flow (thesis Chapter 3), registered in ``granulex.effects``."""

from __future__ import annotations

from .effects import Effect


class CollisionalTransport(Effect):
    """Collisional stress and conduction (always): the divergence terms of (3.25)/(3.32) and
    (3.26)/(3.33), assembled by the model, and shear production η (r d(u/r)/dr)²."""

    name = "collisional_transport"
    reference = "Eqs. (3.25)-(3.26), (3.32)-(3.33)"
    order = 10
    supports = ("fv1d", "fv2d")
    required = True

    @classmethod
    def applies(cls, problem):
        return True

    def energy(self, s):
        return {"shear_production": s.shear_production}


class InelasticDissipation(Effect):
    """Collisional dissipation γ (3.10) with the effective restitution e_eff (3.16)."""

    name = "inelastic_dissipation"
    reference = "Eqs. (3.10), (3.16)-(3.17)"
    order = 20
    supports = ("fv1d", "fv2d")
    dissipative = True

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
    (3.27)-(3.28). The contact of each side wall with the flow, (traction S, energy flux Q)
    at every node, is the model's (``model.side_wall_contact``): for one species
    S = (S/N)(−u, w) P (3.27) and Q = (Q/(N√T))(−u, w) P w (3.28); a binary mixture sums the
    species' contributions (3.53)-(3.54)."""

    name = "side_walls"
    reference = "Eqs. (3.25)-(3.28), (3.32)-(3.33)"
    order = 30
    supports = ("fv1d",)

    @classmethod
    def applies(cls, problem):
        return problem.W is not None

    def contacts(self, s):
        """(S, Q) of each side wall, once per state (the momentum and energy terms share them)."""
        return s.memo("side_wall_contacts", lambda st: [st.model.side_wall_contact(st, wall)
                                                         for wall in st.problem.side_walls])

    def tractions(self, s):
        return [S for S, _ in self.contacts(s)]

    def momentum(self, s):
        return sum(self.tractions(s)) / s.problem.W

    def energy(self, s):
        flux = sum(Q for _, Q in self.contacts(s)) / s.problem.W
        return {"side_wall_flux": flux, "side_wall_shear_production": side_wall_production(*self.tractions(s), s.eta)}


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
    order = 40
    supports = ("fv1d", "fv2d")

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
    order = 50
    supports = ("fv1d",)

    @classmethod
    def applies(cls, problem):
        return problem.metric == "cylindrical"

    def pressure_gradient(self, s):
        return s.rho * s.u**2 / s.r

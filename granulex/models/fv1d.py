"""The vertex-centred 1-D finite-volume layout shared by the 1-D models.

Unknowns at each of the n + 1 nodes x_j = jH/n, interleaved so that the Jacobian is banded
(rows of node j touch the unknowns of nodes j − 1, j, j + 1). Half cells at the walls make
the momentum and energy balances conservative: the discrete fluxes telescope, and the
cross-channel integrals of the energy terms sum to the residual (the budget closes to
round-off at convergence). The annulus metric (r = r₀ + x, torque r²τ, heat flux r q,
r-weighted constraints (3.32)-(3.34)) and the imposed planes of Fig. 3.11
(granulex.models.planes) are part of the layout, so every 1-D model has them.

The Jacobian is exact to round-off: complex-step differentiation with 3 × (number of
fields) colours, evaluated together along a batch axis, in LAPACK band storage (a model with
compiled kernels, granulex.models.compiled, computes it analytically instead), and solved by
banded LU.
"""

from __future__ import annotations

from functools import cached_property, lru_cache
from typing import ClassVar

import numpy as np
from ..core.numerics import COMPLEX_STEP
from .base import DiscreteModel, sign_changes
from .compiled import band_solver
from .fv_ops import cubic_interpolation
from .planes import ImposedPlanes, check_planes


COLOURS_TIMES_UNKNOWNS = 24_000  # the size of one batched complex-step evaluation of the residual
MIN_SEGMENT = 0.05  # the shortest segment of a grid fitted to kinks, in uniform intervals


def segment_counts(H: float, positions, intervals: int) -> tuple[tuple, tuple]:
    """The kinks at ``positions`` (x in σ) that get a node on a grid of ``intervals``
    intervals over [0, H], and the intervals of each segment between walls and kinks: in
    proportion to its length (largest remainders), at least one. A kink closer than
    MIN_SEGMENT uniform intervals to a wall or to a kink already taken gets none (its own
    error term stays): that bounds the ratio of neighbouring intervals."""
    min_gap = MIN_SEGMENT * H / intervals
    breaks = []
    for x in sorted(positions):
        if min_gap <= x <= H - min_gap and (not breaks or x - breaks[-1] >= min_gap):
            breaks.append(float(x))
    if breaks and H - breaks[-1] < min_gap:
        breaks.pop()
    if not breaks:
        return (), ()
    lengths = np.diff([0.0, *breaks, H])
    share = lengths / H * intervals
    counts = np.maximum(np.floor(share).astype(int), 1)
    while counts.sum() < intervals:  # largest remainders first
        counts[np.argmax(share - counts)] += 1
    while counts.sum() > intervals:
        counts[np.argmax(np.where(counts > 1, counts - share, -np.inf))] -= 1
    return tuple(breaks), tuple(int(c) for c in counts)


@lru_cache(maxsize=256)
def fitted_nodes(H: float, n: int, breaks: tuple, counts: tuple):
    """The nodes of the grid of ``n`` intervals (a multiple of sum(counts)) with a node at each
    x of ``breaks`` and counts × n/sum(counts) uniform intervals in each segment (read-only:
    one array per grid, as every solve of a family builds its models anew)."""
    base = sum(counts)
    if n % base:
        raise ValueError(f"a grid fitted to kinks with {base} intervals takes multiples of {base}, not {n}")
    per_segment = np.asarray(counts) * (n // base)
    edges = np.array([0.0, *breaks, H])
    segment = np.repeat(np.arange(len(per_segment)), per_segment)
    first = np.concatenate([[0], np.cumsum(per_segment)[:-1]])
    step = np.diff(edges) / per_segment
    x = np.append(edges[segment] + (np.arange(n) - first[segment]) * step[segment], H)
    x.flags.writeable = False
    return x


@lru_cache(maxsize=128)  # the classes of the solves under way (a sweep makes new ones for each case)
def _fitted_class(cls, breaks: tuple, counts: tuple) -> type:
    """The subclass of ``cls`` fitted to ``breaks`` and ``counts`` (:meth:`FV1DModel.fitted_to`)."""
    return type(cls.__name__, (cls,), {"fitted_breaks": breaks, "fitted_counts": counts, "__module__": cls.__module__,
                                       "__qualname__": cls.__qualname__, "__doc__": cls.__doc__})


class FV1DModel(DiscreteModel):
    """The shared layout; a subclass gives its base fields (the first two are u and ℓ = ln T),
    which of them are logarithms, and its state, residual and outputs. Fields the evaluated
    effects add follow the base fields."""

    discretisation = "fv1d"
    base_fields: ClassVar[tuple[str, ...]] = ()
    log_fields: ClassVar[tuple[str, ...]] = ()

    def __init__(self, problem, n: int):
        self.check(problem)
        self.problem = problem
        self._set_grid(n)
        self.effects = self.evaluated_effects()
        # fields beyond the base ones, each owned by the effect that adds its equation
        self.extra_fields = {f: e for e in self.effects for f in e.fields}
        self.field_names = self.base_fields + tuple(self.extra_fields)
        self.nf = len(self.field_names)
        self.band = 2 * self.nf - 1  # rows of node j touch the unknowns of nodes j-1, j, j+1

    @classmethod
    def check(cls, problem) -> None:
        super().check(problem)
        check_planes(problem)

    def _set_grid(self, n: int):
        """Nodes x_j, the metric (r = r₀ + x in an annulus, 1 in a channel; r at the faces and
        where the momentum fluxes sit) and the control-volume widths (half cells at the walls).
        The grid is uniform, x_j = jH/n, or — for a class made by :meth:`fitted_to` — uniform
        within each segment between the walls and the kinks it is fitted to (``h`` is then the
        array of the interval widths)."""
        pb = self.problem
        self.n = n
        self.grid = (n,)
        if self.fitted_breaks:
            self.x = fitted_nodes(pb.H, n, self.fitted_breaks, self.fitted_counts)
            self.h = np.diff(self.x)
            self.fitted_nodes = tuple(int(k) for k in np.cumsum(self.fitted_counts)[:-1] * (n // sum(self.fitted_counts)))
        else:
            self.h = pb.H / n
            self.x = np.linspace(0.0, pb.H, n + 1)
        cyl = pb.metric == "cylindrical"
        self.r = pb.r0 + self.x if cyl else np.ones(n + 1)
        self.rf = 0.5 * (self.r[1:] + self.r[:-1])
        self.r_flux = np.concatenate([self.r[:1], self.rf, self.r[-1:]])  # where momentum fluxes sit
        h = np.broadcast_to(self.h, (n,))
        self.volume = np.concatenate([0.5 * h[:1], 0.5 * (h[1:] + h[:-1]), 0.5 * h[-1:]])  # control-volume widths

    # ------------------------------------------------------------------ grids fitted to kinks
    #: a class made by fitted_to: the kinks' x (in σ) its grids have nodes at, and the intervals
    #: of each segment between walls and kinks on the coarsest grid of the family
    fitted_breaks: ClassVar[tuple[float, ...]] = ()
    fitted_counts: ClassVar[tuple[int, ...]] = ()
    #: whether this model's residual is written for non-uniform grids (a subclass whose
    #: equations use a uniform spacing says False)
    nonuniform_grids: ClassVar[bool] = False

    @classmethod
    def fitted_to(cls, breaks: tuple, counts: tuple) -> type:
        """The model class whose grids put a node at each x in ``breaks`` (σ), with
        ``counts`` intervals in the segments between them on a grid of sum(counts) intervals
        (and 2^k × counts on the grids 2^k times as fine, so that the grids nest)."""
        cls = cls.__bases__[0] if cls.fitted_breaks else cls  # refitting a fitted class: its parent's
        return _fitted_class(cls, tuple(float(b) for b in breaks), tuple(int(c) for c in counts))

    def kink_positions(self, fields) -> list[float]:
        """x (σ) where the nodal ``fields`` (u, w, ν: :meth:`fields`, or an extrapolation of
        them) cross a kink: the roots of :meth:`kink_functions`, linear between nodes."""
        x, out = self.x, []
        for _, f in self.kink_functions(fields):
            f = np.real(np.asarray(f, dtype=float))
            for j in sign_changes(f):
                den = f[j + 1] - f[j]
                out.append(float(x[j] - f[j] * (x[j + 1] - x[j]) / den) if den else float(x[j]))
        return sorted(out)

    def fitted_model(self, positions, intervals: int) -> type | None:
        """The model class fitted to the kinks at ``positions`` (σ) for a family of grids of
        intervals × 2^k (:func:`segment_counts`), or None when this model has no non-uniform
        grids or no kink is far enough from the walls and from the others to take a node."""
        if not self.nonuniform_grids or self.extra_fields or self.planes:
            return None  # an effect's field or an imposed plane may assume a uniform spacing
        breaks, counts = segment_counts(self.problem.H, positions, intervals)
        if not breaks:
            return None
        return type(self).fitted_to(breaks, counts)

    @classmethod
    def default_grid(cls, points: int, problem) -> tuple:
        return (points,)

    def volume_integral_of_unity(self):
        """(1/(R̄H)) ∫₀ˣ r dx at the nodes (trapezoid; x/H in a channel): I(x)/ν of a uniform ν,
        the weight of the mean-loading constraint (3.29)/(3.34)."""
        pb = self.problem
        return self.cumulative_integral(self.r / (pb.R_bar * pb.H))

    def cumulative_integral(self, g):
        """∫₀ˣ g dx at the nodes, by the trapezoid rule on the grid's intervals."""
        return np.concatenate([[0.0], np.cumsum(0.5 * self.h * (g[1:] + g[:-1]))])

    @cached_property
    def planes(self) -> ImposedPlanes:
        """Bounding boundaries that are planes of imposed state (Fig. 3.11), see granulex.models.planes."""
        return ImposedPlanes(self.problem, self.r)

    @staticmethod
    def common_nodes(field_fine):
        return field_fine[::2]

    def locate(self, index: int) -> str:
        return f"x/H = {self.x[index] / self.problem.H:.2f}"

    @cached_property
    def log_unknowns(self):
        mask = np.zeros((self.n + 1, self.nf), dtype=bool)
        mask[:, [self.field_names.index(f) for f in self.log_fields]] = True
        mask.flags.writeable = False
        return mask.ravel()

    # ------------------------------------------------------------------ Jacobian
    def jacobian(self, z):
        """Jacobian in LAPACK band storage by complex-step differentiation.

        Unknowns three nodes apart never share an equation, so 3 × (number of fields) complex
        perturbations (evaluated together, along a batch axis) give every entry, exact to
        round-off.
        """
        n_unknowns, band = z.size, self.band
        colours, (take_colour, take_row, put_row, put_col) = self._colouring(n_unknowns)
        n_colours = colours.max() + 1
        dz = np.zeros((n_colours, n_unknowns), dtype=complex)
        dz[colours, np.arange(n_unknowns)] = 1j * COMPLEX_STEP
        # all colours in one call on small grids; on large ones a few at a time, which bounds
        # the memory of the batch's temporaries (a few MB) at no cost in speed there
        chunk = max(1, min(n_colours, COLOURS_TIMES_UNKNOWNS // n_unknowns))
        deriv = np.concatenate([np.imag(self.residual(z[None, :] + dz[k:k + chunk])) / COMPLEX_STEP
                                for k in range(0, n_colours, chunk)])
        ab = np.zeros((2 * band + 1, n_unknowns))
        ab[put_row, put_col] = deriv[take_colour, take_row]
        return ab

    def _colouring(self, n_unknowns):
        """Colour of each unknown, and where each derivative goes in band storage: column c
        (block k, field f) touches the rows of blocks k−1..k+1, i.e. offsets −nf−f … 2nf−f−1."""
        if getattr(self, "_colours", None) is None:
            nf = self.nf
            idx = np.arange(n_unknowns)
            colours = (idx // nf % 3) * nf + idx % nf
            f = idx % nf
            d = np.arange(-2 * nf, 2 * nf)[None, :]
            rows = idx[:, None] + d
            ok = (d >= -nf - f[:, None]) & (d < 2 * nf - f[:, None]) & (rows >= 0) & (rows < n_unknowns)
            col = np.broadcast_to(idx[:, None], rows.shape)[ok]
            self._colours = (colours, (colours[col], rows[ok], self.band + (rows[ok] - col), col))
        return self._colours

    def linearise(self, z, shift=None):
        """A solver of (J(z) + diag(shift)) dz = rhs (banded LU)."""
        ab = self.jacobian(z)
        if shift is not None:
            ab[self.band] += shift
        return band_solver(ab, self.band)

    def mass(self, z):
        """Diagonal of ∂(scaled residual)/∂(dz/dt) of the transient balances: ρ du/dt in the
        momentum rows and (3/2)ρ T dℓ/dt in the energy rows (scaled as the residual); the
        other rows are algebraic. Used by pseudo-transient continuation."""
        s = self.state(z)
        m = np.zeros((self.n + 1, self.nf))
        m[:, 0] = np.real(self.volume * s.rho / s.P)
        m[:, 1] = np.real(1.5 * self.volume * s.n_nu * s.w / s.P)
        return self.planes.algebraic_rows(m.ravel(), self.nf, (0, 1))

    # ------------------------------------------------------------------ unknowns
    # a leading batch axis is allowed throughout (the Jacobian evaluates all its complex-step
    # perturbations in one call)
    def unpack(self, z):
        """The fields (base, then extras) as arrays over the nodes."""
        zz = z.reshape(z.shape[:-1] + (self.n + 1, self.nf))
        return tuple(zz[..., k] for k in range(self.nf))

    @staticmethod
    def pack(*fields):
        out = np.stack(fields, axis=-1)
        return out.reshape(out.shape[:-2] + (-1,))

    def interpolate(self, z_coarse, coarse):
        """Prolong a solution from another grid, for warm starts: cubic in x (a Newton iteration
        or two fewer on the finer grids of a Richardson family than linear interpolation),
        linear where the cubic is not an admissible state (:meth:`admissible`)."""
        fields = np.array(coarse.unpack(z_coarse))
        cubic = self.pack(*cubic_interpolation(self.x, coarse.x, fields))
        if self.admissible(cubic):
            return cubic
        return self.pack(*(np.interp(self.x, coarse.x, f) for f in fields))

    def admissible(self, z) -> bool:
        """Whether ``z`` is a state the residual can be evaluated at (a prolonged guess must be):
        every state with finite unknowns here, whose temperature and pressure are logarithms."""
        return bool(np.all(np.isfinite(z)))

    # ------------------------------------------------------------------ balances
    def side_wall_contact(self, s, wall):
        """(traction S, energy flux Q) of a side wall at rest on the flow, at every node: the
        slip is −u and N = P, so S = (S/N)(−u, w) P (3.27) and Q = (Q/(N√T))(−u, w) P w (3.28)."""
        return wall.stress_ratio(-s.u, s.w) * s.P, wall.energy_flux(-s.u, s.w) * s.P * s.w

    def kink_functions(self, fields) -> list[tuple[str, np.ndarray]]:
        """The closures' kinks, and the functions whose sign change switches a side wall's
        contact (its :meth:`~granulex.physics.boundaries.Wall.switches` at slip −u)."""
        out = super().kink_functions(fields)
        if self.problem.side_walls and "side_walls" in {e.name for e in self.effects}:
            for name, wall in zip(("front", "rear"), self.problem.side_walls):  # z = +W/2, −W/2
                switches = getattr(wall, "switches", None)  # a Wall (a mixture's boundary has its species')
                if switches is None:
                    continue
                out += [(f"side wall {name!r}: {what}", f) for what, f in switches(-fields["u"], fields["w"]).items()]
        return out

    def effect_momentum_terms(self, s, pressure_scale: float = 1.0):
        """The effects' streamwise force per unit volume, extra streamwise stress (at
        [x = 0, the faces, x = H], None without one) and transverse pressure gradient dP/dx
        (times ``pressure_scale``, which a homotopy may lower)."""
        zeros = np.zeros_like(s.u)
        force, flux_extra, dP = zeros, None, zeros
        for eff in self.effects:
            m = eff.momentum(s)
            if m is not None:
                force = force + m
            flux = eff.momentum_flux(s)
            if flux is not None:
                flux_extra = flux if flux_extra is None else flux_extra + flux
            g = eff.pressure_gradient(s)
            if g is not None:
                dP = dP + pressure_scale * g
        return force, flux_extra, dP

    def balance_rows(self, s, force, energy_sources, flux_extra=None):
        """The rows of the streamwise momentum and fluctuation-energy balances at every node,
        vertex-centred finite volumes of (3.25)-(3.26) / (3.32)-(3.33):

        * momentum: the divergence of the stress at [x = 0, the faces, x = H] (r² for the
          torque in the annulus; the walls' tractions, plus ``flux_extra`` of the effects) and
          the volumetric ``force``;
        * energy: the divergence of the heat flux r q (the walls' Q at the ends) and the
          sources ``energy_sources()`` ({term: array}), evaluated after the stress through an
          imposed plane is recovered (the shear production at a plane node uses it);
        * imposed planes (Fig. 3.11, granulex.models.planes) turn their end rows into
          Dirichlet rows.

        Returns (R_u, R_T, the energy terms)."""
        r, V = self.r, self.volume
        mom_flux = np.concatenate([(r[0] ** 2 * s.tau_wall[0])[..., None], s.mom_face,
                                   (r[-1] ** 2 * s.tau_wall[1])[..., None]], axis=-1)
        if flux_extra is not None:
            mom_flux = mom_flux + self.r_flux**2 * flux_extra
        R_u = np.diff(mom_flux) + V * r**2 * force
        self.planes.recover_stress(s, R_u)
        terms = energy_sources()
        heat_flux = np.concatenate([(-r[0] * s.Q_wall[0])[..., None], s.heat_face, (r[-1] * s.Q_wall[1])[..., None]],
                                   axis=-1)
        R_T = np.diff(heat_flux) + V * r * sum(terms.values())
        R_u, R_T = self.planes.impose(s, R_u, R_T)
        return R_u, R_T, terms

    def energy_budget(self, s, terms) -> dict:
        """Signed terms of the fluctuation-energy budget: the flux through each wall (r Q) and
        the volume integral (r-weighted) of each source term."""
        r, V = self.r, self.volume
        budget = {f"wall_flux:{name}": float(np.real(r_ * Q)) for name, r_, Q in
                  zip(self.problem.wall_names, (r[0], r[-1]), s.Q_wall)}
        budget.update({key: float(np.sum(V * r * np.real(arr))) for key, arr in terms.items()})
        return budget

    # ------------------------------------------------------------------ guesses
    def shear_guess(self):
        """A first guess driven by the walls: u linear between 20% and 80% of the way from one
        wall speed to the other, and a uniform T from the simple-shear balance at ν̄
        (:func:`simple_shear_temperature`). Returns (x/H, u, shear rate, T)."""
        pb = self.problem
        xi = self.x / pb.H
        a, b = pb.wall_speeds
        u = a + (b - a) * (0.2 + 0.6 * xi)
        shear = max(abs(b - a), 1e-3) * 0.6 / pb.H
        T0 = simple_shear_temperature(pb, shear)
        u, T0 = self.planes.guess(xi, u, float(np.clip(T0, 1e-3 * max(abs(b - a), 1e-3) ** 2, 0.25)))
        return xi, u, shear, T0

    def wall_rows(self, s) -> list[dict]:
        """The bounding walls of a converged state, for a summary: slip, S/N and Q/(N√T) (from
        Q/(P√T) where the state has no flux ratio of its own)."""
        pb = self.problem
        rows = []
        for i, (name, node) in enumerate(zip(pb.wall_names, (0, -1))):
            flux = s.energy_flux[i] if s.energy_flux is not None else s.Q_wall[i] / (s.P[node] * s.w[node])
            rows.append({"name": name, "type": pb.walls[i].name, "wall_speed_over_U": pb.wall_speeds[i],
                         "slip_over_U": -float(np.real(s.slip[i])), "stress_ratio": float(np.real(s.stress_ratio[i])),
                         "energy_flux": float(np.real(flux))})
        return rows


def simple_shear_temperature(problem, shear: float) -> float:
    """T of homogeneous simple shear at the mean volume fraction: shear production η γ̇²
    balances the collisional dissipation γ (3.8), (3.10), so T = η̃ γ̇²/γ̃ with the problem's
    own transport closure (η̃ = η/(ρ_s σ √T), γ̃ = γσ/(ρ_s T^{3/2})), dissipation at least that
    of e_eff = 0.98. Without a single-species transport closure (a mixture's reference), the
    dense-limit Jenkins–Richman value J γ̇²/(15(1 − e)) with J = 1 + π/12."""
    e = min(problem.e_eff, 0.98)
    closures = problem.closures
    if "transport" in closures and "radial_distribution" in closures:
        nu = problem.nu_bar
        G = closures["radial_distribution"].G(nu)
        return float(shear**2 * closures["transport"].viscosity(nu, G) / closures["transport"].dissipation(nu, G, e))
    return shear**2 * (1.0 + np.pi / 12.0) / (15.0 * (1.0 - e))

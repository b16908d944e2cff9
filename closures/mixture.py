"""Binary mixtures of nearly elastic spheres (thesis §3.2): exact and simplified kinetic theories,
the closures of the mixture pack's family "mixture_theory" (granulex.mixture.families).

* :class:`ExactMixtureTheory` — Jenkins & Mancini (1989) with the corrections of Arnarson &
  Willits (1998), Eqs. (3.39)-(3.52) and Appendix D, with equipartition T_A = T_B = T.
* :class:`SimplifiedMixtureTheory` — Arnarson & Jenkins (2004): the first-order perturbation in
  δr ≡ r_A/r_B − 1 and δm ≡ (m_A − m_B)/m_AB, Eqs. (3.56)-(3.66), in the form re-derived by
  :mod:`granulex.symbolic.mixture` (the printed (3.60), (3.63) and (3.66) are garbled; see
  docs/mixtures.md).
* :func:`no_segregation_mass_ratio` — δm/δr at which a temperature gradient does not segregate.

Dimensionless units (the single-constituent conventions of closures/transport.py, with the
"equivalent single constituent" of §3.2.2 as reference): lengths in r_AB ≡ r_A + r_B (the mean
diameter), masses in m̄ ≡ m_AB/2, velocities in U. The temperature argument ``T`` is T/(m̄U²) =
w²/U² with w ≡ (2T/m_AB)^½ (T itself is an energy in the thesis). With ρ_ref ≡ m̄/(π r_AB³/6):
pressure P/(ρ_ref U²), viscosity η/(ρ_ref r_AB U), conductivity κ̃/(ρ_ref r_AB U) with
q = −κ̃ d(w²)/dy (κ̃ = m̄κ), dissipation γ r_AB/(ρ_ref U³), number densities n r_AB³, gravity
g r_AB/U² (acting towards −y, Eq. 3.37). For identical species these are exactly the
Jenkins–Richman values of closures/transport.py (times T, T^½, T^½, T^{3/2}) with the
Carnahan–Starling g₀.

All state functions are vectorised over ν_A, ν_B and complex-step safe.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from granulex.closures.radial_distribution import carnahan_starling as g0_carnahan_starling
from granulex.closures.transport import J as _J
from granulex.closures.transport import M as _M
from granulex.core.errors import SceneError
from granulex.mixture.families import K43, NU_MAX, PAIRS, MixtureTheory, check_nu, check_x

SQRT_PI = np.sqrt(np.pi)
SQRT2 = np.sqrt(2.0)
_OTHER = {"A": "B", "B": "A"}


def _check_fraction_pair(nu_A, nu_B, nu_max=NU_MAX):
    a, b = np.real(np.asarray(nu_A)), np.real(np.asarray(nu_B))
    for field, v in (("nu_A", a), ("nu_B", b)):
        if v.size and not np.all(v > 0):
            raise SceneError(field, v.min() if v.size > 1 else float(v),
                             "a species volume fraction > 0 (each species fraction ν_i/ν in (0, 1))")
    tot = a + b
    if tot.size and not np.all(tot < nu_max):
        raise SceneError("nu", tot.max() if tot.size > 1 else float(tot),
                         f"a total volume fraction ν = ν_A + ν_B below random close packing {nu_max}")


def G_cs(nu):
    """G = ν g₀,CS."""
    return nu * g0_carnahan_starling(nu)


def H_cs(nu):
    """H ≡ dG/dν = (2 + 2ν − ν²)/(2(1 − ν)⁴) (after Eq. 3.60)."""
    return (2.0 + 2.0 * nu - nu**2) / (2.0 * (1.0 - nu) ** 4)


# --------------------------------------------------------------------------- exact theory
class ExactMixtureTheory(MixtureTheory):
    """Jenkins & Mancini (1989), corrected by Arnarson & Willits (1998); thesis §3.2.1.

    Mixture pressure (3.39) with K_ij and g_ij (3.40), viscosity (3.42), conductivity (3.44),
    dissipation (3.45) (e_ij → e_ij,eff for frictional pairs), thermal diffusion coefficient
    (3.47)-(3.48), chemical potential (3.49), the zero-diffusion-velocity balance (3.46) and the
    species gradients (3.50)-(3.52) with the derivatives (D.1)-(D.4).

    ``diffusion_terms`` = 2 uses t_A0 of (3.48) as printed (with the t_i1 terms, i.e. the second
    Sonine approximation of the diffusion coefficient); 1 drops the t_i1 terms, the version of
    which the published simplified theory is the first-order perturbation (docs/mixtures.md).
    Equipartition T_A = T_B is assumed (small dissipation); valid to lowest order in 1 − e.
    """

    name: ClassVar[str] = "jenkins_mancini"
    reference: ClassVar[str] = ("Eqs. (3.39)-(3.52), (D.1)-(D.4); Jenkins & Mancini, Phys. Fluids A 1 (1989);"
                                " Arnarson & Willits, Phys. Fluids 10 (1998)")
    validity: ClassVar[dict] = {"nu": (0.0, 0.5), "e_eff": (0.5, 1.0), "size_ratio": (0.5, 2.0)}

    def __init__(self, size_ratio=1.0, mass_ratio=1.0, restitution=0.9, friction=0.0,
                 tangential_restitution=0.0, diffusion_terms=2, effective_restitution=None):
        super().__init__(size_ratio, mass_ratio, restitution, friction, tangential_restitution, effective_restitution)
        if diffusion_terms not in (1, 2):
            raise SceneError("diffusion_terms", diffusion_terms, "1 or 2 (Sonine terms of the diffusion coefficient)")
        self.diffusion_terms = diffusion_terms
        m, r = self.m, self.r
        self._mm = {(i, j): m[i] + m[j] for i in "AB" for j in "AB"}
        self._M = {(i, j): m[i] / (m[i] + m[j]) for i in "AB" for j in "AB"}        # M_ij = m_i/m_ij
        self._rr = {(i, j): r[i] + r[j] for i in "AB" for j in "AB"}

    # ---- state
    def _state(self, nu_A, nu_B):
        """The quantities every closure function of a state shares (number densities, ξ, g_ij,
        K_ij), computed once per state: a model's state evaluates all of them on the same arrays."""
        last = self.__dict__.get("_last_state")
        if last is not None and last[0] is nu_A and last[1] is nu_B:
            return last[2]
        out = self._compute_state(nu_A, nu_B)
        self._last_state = (nu_A, nu_B, out)  # holding the arrays keeps their identity unique
        return out

    def _compute_state(self, nu_A, nu_B):
        _check_fraction_pair(nu_A, nu_B)
        nu_A, nu_B = np.asarray(nu_A), np.asarray(nu_B)
        r, rr = self.r, self._rr
        n = {"A": nu_A / self.v["A"], "B": nu_B / self.v["B"]}
        xi1 = n["A"] * (K43 * r["A"]) + n["B"] * (K43 * r["B"])
        xi2 = n["A"] * (K43 * r["A"] ** 2) + n["B"] * (K43 * r["B"] ** 2)
        nu = nu_A + nu_B
        inv = 1.0 / (1.0 - nu)
        a = xi2 * inv
        g, K = {}, {}
        for i, j in (("A", "A"), ("A", "B"), ("B", "B")):  # g_ij = g_ji, K_ij = K_ji
            ha = (r[i] * r[j] / (r[i] + r[j])) * a
            # 1/(1 − ν) + 3h ξ₂/(1 − ν)² + 2h² ξ₂²/(1 − ν)³ with h = r_i r_j/(r_i + r_j)
            g[i, j] = g[j, i] = inv * (1.0 + ha * (3.0 + 2.0 * ha))
            K[i, j] = K[j, i] = (2.0 / 3.0 * np.pi * rr[i, j] ** 3) * (n[i] * n[j]) * g[i, j]
        # shared by (3.42), (3.44) and (3.48): 1/(g_AB n_A n_B), and (n_k/n_i)(g_kk/g_ik) of β_i and α_i
        inv_gnn = 1.0 / (g["A", "B"] * (n["A"] * n["B"]))
        ratio = {"A": (n["B"] * n["B"]) * g["B", "B"] * inv_gnn, "B": (n["A"] * n["A"]) * g["A", "A"] * inv_gnn}
        return dict(n=n, ntot=n["A"] + n["B"], xi1=xi1, xi2=xi2, nu=nu, nu_A=nu_A, nu_B=nu_B, g=g, K=K, inv=inv,
                    inv_gnn=inv_gnn, ratio=ratio)

    def number_densities(self, nu_A, nu_B):
        """(n_A, n_B) r_AB³."""
        s = self._state(nu_A, nu_B)
        return s["n"]["A"], s["n"]["B"]

    def radial_distribution(self, nu_A, nu_B):
        """Eq. (3.40): {"AA": g_AA, "AB": g_AB, "BB": g_BB} (Boublík–Mansoori–Carnahan–Starling–Leland)."""
        g = self._state(nu_A, nu_B)["g"]
        return {"AA": g["A", "A"], "AB": g["A", "B"], "BB": g["B", "B"]}

    # ---- constitutive relations
    def _P_over_T(self, s):
        K = s["K"]
        return s["ntot"] + K["A", "A"] + K["B", "B"] + 2.0 * K["A", "B"]

    def pressure(self, nu_A, nu_B, T=1.0):
        """Eq. (3.39): P = (n + K_AA + K_BB + 2K_AB) T, K_ij = (2/3)π n_i n_j g_ij r_ij³; in ρ_ref U²."""
        return np.pi / 6.0 * self._P_over_T(self._state(nu_A, nu_B)) * T

    def partial_pressures(self, nu_A, nu_B, T=1.0):
        """P_i = (n_i + K_ii + K_ik) T (after Eq. 3.53), in ρ_ref U²; P_A + P_B = P."""
        s = self._state(nu_A, nu_B)
        K, n = s["K"], s["n"]
        return tuple(np.pi / 6.0 * (n[i] + K[i, i] + K[i, _OTHER[i]]) * T for i in "AB")

    def viscosity(self, nu_A, nu_B, T=1.0):
        """Eq. (3.42): η = ½ Σ_i b_i0 T^½ n_i K'_i + (2/5) Σ_ij (2T m_i m_j/(π m_ij))^½ K_ij r_ij.

        K'_i = 1 + (2/5)K_ii/n_i + (4/5)M_ki K_ik/n_i,
        b_i0 = 15√2 m_i^½ (β_i n_i K'_i + 4 n_k K'_k M_ki) / [8√π g_ik n_i n_k r_ik² M_ki^½ (β_iβ_k − 16 M_ik M_ki)],
        β_i = 10M_ki + 6M_ik + 3√2 (n_k/n_i)(g_kk/g_ik)(r_kk²/r_ik²) M_ik^{−½}.  In ρ_ref r_AB U.
        """
        s = self._state(nu_A, nu_B)
        n, K, inv_gnn = s["n"], s["K"], s["inv_gnn"]
        M, rr, m, mm = self._M, self._rr, self.m, self._mm
        nKp, beta = {}, {}
        for i in "AB":
            k = _OTHER[i]
            nKp[i] = n[i] + (0.4 * K[i, i] + (0.8 * M[k, i]) * K[i, k])  # n_i K'_i
            beta[i] = (10.0 * M[k, i] + 6.0 * M[i, k]
                       + (3.0 * SQRT2 * rr[k, k] ** 2 / rr[i, k] ** 2 / np.sqrt(M[i, k])) * s["ratio"][i])
        den = beta["A"] * beta["B"] - 16.0 * M["A", "B"] * M["B", "A"]  # β_iβ_k − 16 M_ik M_ki, symmetric
        eta = 0.0
        for i in "AB":
            k = _OTHER[i]
            b0 = ((15.0 * SQRT2 * np.sqrt(m[i]) / (8.0 * SQRT_PI * rr[i, k] ** 2 * np.sqrt(M[k, i]))) * inv_gnn
                  * (beta[i] * nKp[i] + (4.0 * M[k, i]) * nKp[k]) / den)
            eta = eta + 0.5 * b0 * nKp[i]
        for i, j, pairs in (("A", "A", 1.0), ("A", "B", 2.0), ("B", "B", 1.0)):  # K_AB = K_BA
            eta = eta + (pairs * 0.4 * np.sqrt(2.0 * m[i] * m[j] / (np.pi * mm[i, j])) * rr[i, j]) * K[i, j]
        return np.pi / 6.0 * eta * np.sqrt(T)

    def _a1(self, s):
        n, g, inv_gnn = s["n"], s["g"], s["inv_gnn"]
        M, rr = self._M, self._rr
        Kc, alpha = {}, {}
        for i in "AB":
            k = _OTHER[i]
            Kc[i] = (1.0 + (0.4 * np.pi * rr[i, i] ** 3) * (n[i] * g[i, i])
                     + (1.6 * np.pi * M[i, k] * M[k, i] * rr[i, k] ** 3) * (n[k] * g[i, k]))
            alpha[i] = (15.0 * M[k, i] ** 2 + 8.0 * M[i, k] * M[k, i] + 6.0 * M[i, k] ** 2
                        + (2.0 * SQRT2 * rr[k, k] ** 2 / rr[i, k] ** 2 / np.sqrt(M[i, k])) * s["ratio"][i])
        den = 169.0 * M["A", "B"] ** 2 * M["B", "A"] ** 2 - alpha["A"] * alpha["B"]  # symmetric in i, k
        a1 = {}
        for i in "AB":
            k = _OTHER[i]
            a1[i] = ((15.0 / (8.0 * SQRT_PI * rr[i, k] ** 2 * np.sqrt(M[k, i]))) * inv_gnn
                     * (alpha[i] * (n[i] * Kc[i]) + (13.0 * M[i, k] * M[k, i]) * (n[k] * Kc[k])) / den)
        return Kc, alpha, a1

    def conductivity(self, nu_A, nu_B, T=1.0):
        """Eq. (3.44): κ = −(5/4) Σ_i n_i K_i (2T/m_i)^½ a_i1 + 2 Σ_ij K_ij r_ij (2T m_i m_j/(π m_ij³))^½.

        K_i = 1 + (2/5)π n_i g_ii r_ii³ + (8/5)π M_ik M_ki n_k g_ik r_ik³,
        a_i1 = 15 (α_i n_i K_i + 13 M_ik M_ki n_k K_k) / [8√π n_i n_k g_ik r_ik² M_ki^½ (169 M_ik² M_ki² − α_iα_k)],
        α_i = 15M_ki² + 8M_ik M_ki + 6M_ik² + 2√2 (n_k/n_i)(g_kk/g_ik)(r_kk²/r_ik²) M_ik^{−½}.
        Returned as m̄κ/(ρ_ref r_AB U), the coefficient of q = −κ̃ d(w²)/dy.
        """
        s = self._state(nu_A, nu_B)
        n, K = s["n"], s["K"]
        m, mm, rr = self.m, self._mm, self._rr
        Kc, _, a1 = self._a1(s)
        kappa = 0.0
        for i in "AB":
            kappa = kappa - (1.25 * np.sqrt(2.0 / m[i])) * (n[i] * Kc[i]) * a1[i]
        for i, j, pairs in (("A", "A", 1.0), ("A", "B", 2.0), ("B", "B", 1.0)):  # K_AB = K_BA
            kappa = kappa + (pairs * 2.0 * rr[i, j] * np.sqrt(2.0 * m[i] * m[j] / (np.pi * mm[i, j] ** 3))) * K[i, j]
        return np.pi / 6.0 * kappa * np.sqrt(T)

    def dissipation_pairs(self, nu_A, nu_B, T=1.0):
        """Eq. (3.45) term by unordered pair: {"AA", "AB", "BB"} → γ_ij r_AB/(ρ_ref U³) with (1 − e_ij,eff)."""
        s = self._state(nu_A, nu_B)
        n, g = s["n"], s["g"]
        M, rr, m, mm = self._M, self._rr, self.m, self._mm
        out, T32 = {}, T**1.5
        for p in PAIRS:
            i, j = p
            # Σ over the ordered pairs (i, j) and (j, i) of 4 g r² n n M_ba (2π m_ab/(m_a m_b))^½: g, r, n n symmetric
            weight = sum(4.0 * rr[a, b] ** 2 * M[b, a] * np.sqrt(2.0 * np.pi * mm[a, b] / (m[a] * m[b]))
                         for a, b in (((i, j), (j, i)) if i != j else ((i, j),)))
            out[p] = (np.pi / 6.0 * weight * (1.0 - self.e_eff[p])) * (g[i, j] * (n[i] * n[j])) * T32
        return out

    def dissipation(self, nu_A, nu_B, T=1.0):
        """Eq. (3.45): γ = Σ_ij 4 g_ij r_ij² n_i n_j M_ji (1 − e_ij) (2π m_ij T³/(m_i m_j))^½, in ρ_ref U³/r_AB."""
        d = self.dissipation_pairs(nu_A, nu_B, T)
        return d["AA"] + d["AB"] + d["BB"]

    def thermal_diffusion(self, nu_A, nu_B):
        """Eqs. (3.47)-(3.48): K_T^(A) = a_A0/(n t_A0) (dimensionless; K_T^(B) = −K_T^(A)).

        a_A0 = (m_AB m_B)^½ n_B (M_BA^{3/2} a_A1 − M_AB^{3/2} a_B1)/(2ρ),
        t_A0 = 3m_B/(8√π ρ n_A g_AB r_AB² M_BA^½) + (m_AB m_B)^½ n_B (M_BA^{3/2} t_A1 + M_AB^{3/2} t_B1)/(2ρ),
        t_i1 = 3 M_ki^½ (α_i − 13M_ik²) / [8√π n_i n_k g_ik r_ik² (α_iα_k − 169 M_ik² M_ki²)]
        (the t_i1 terms only with ``diffusion_terms`` = 2).
        """
        s = self._state(nu_A, nu_B)
        return self._KT(s)

    def _mass_density(self, n):
        """ρ = n_A m_A + n_B m_B."""
        return n["A"] * self.m["A"] + n["B"] * self.m["B"]

    def _partial_pressure_factor(self, n, K):
        """n_A + K_AA + 2 M_AB K_AB, the coefficient of T in species A's share of (3.39)."""
        return n["A"] + K["A", "A"] + 2.0 * self._M["A", "B"] * K["A", "B"]

    def _KT(self, s):
        n, g = s["n"], s["g"]
        M, rr, m, mm = self._M, self._rr, self.m, self._mm
        _, alpha, a1 = self._a1(s)
        rho = self._mass_density(n)
        pre = np.sqrt(mm["A", "B"] * m["B"]) * n["B"] / (2.0 * rho)
        aA0 = pre * (M["B", "A"] ** 1.5 * a1["A"] - M["A", "B"] ** 1.5 * a1["B"])
        tA0 = 3.0 * m["B"] / (8.0 * SQRT_PI * rho * n["A"] * g["A", "B"] * rr["A", "B"] ** 2 * np.sqrt(M["B", "A"]))
        if self.diffusion_terms == 2:
            t1 = {}
            for i in "AB":
                k = _OTHER[i]
                t1[i] = (3.0 * np.sqrt(M[k, i]) / (8.0 * SQRT_PI * n[i] * n[k] * g[i, k] * rr[i, k] ** 2)
                         * (alpha[i] - 13.0 * M[i, k] ** 2) / (alpha[i] * alpha[k] - 169.0 * M[i, k] ** 2 * M[k, i] ** 2))
            tA0 = tA0 + pre * (M["B", "A"] ** 1.5 * t1["A"] + M["A", "B"] ** 1.5 * t1["B"])
        return aA0 / (s["ntot"] * tA0)

    def chemical_potential(self, nu_A, nu_B, species="A"):
        """Eq. (3.49): μ_i/T (number densities in r_AB⁻³, so defined up to a constant)."""
        s = self._state(nu_A, nu_B)
        ri, ni, nu = self.r[species], s["n"][species], s["nu"]
        xi1, xi2 = s["xi1"], s["xi2"]
        L = np.log(1.0 - nu)
        y = xi2 * ri / nu
        return (np.log(ni) - L + K43 * ri**3 * self._P_over_T(s) + 3.0 * xi2 * ri / (1.0 - nu)
                + 3.0 * xi1 * ri**2 / (1.0 - nu) + 4.5 * xi2**2 * ri**2 / (1.0 - nu) ** 2
                + 3.0 * y**2 * (L + nu / (1.0 - nu) - nu**2 / (2.0 * (1.0 - nu) ** 2))
                - y**3 * (2.0 * L + nu * (2.0 - nu) / (1.0 - nu)))

    # ---- Appendix D
    def _dP(self, s):
        r, g, nu, xi2 = self.r, s["g"], s["nu"], s["xi2"]
        nuA, nuB = s["nu_A"], s["nu_B"]
        RAB, RBA = r["A"], r["B"]           # R_ij = r_i/(r_i + r_j), r_A + r_B = 1
        w = s["inv"]  # 1/(1 − ν)
        w2 = w * w
        x3, x4 = xi2 * (w2 * w), (xi2 * xi2) * (w2 * w2)  # ξ₂/(1 − ν)³, ξ₂²/(1 − ν)⁴
        squares, cross = {"A": nuA * nuA, "B": nuB * nuB}, nuA * nuB

        def d(i, k, Rik, Rki):
            ni, nk, ri = s["nu_" + i], s["nu_" + k], r[i]
            ni2, nk2 = squares[i], squares[k]
            return (1.0 + 8.0 * ni * g[i, i] + nk * g[i, k] / Rki**3
                    + (10.0 * ni2 + 4.0 * Rik**2 / Rki**2 * (Rik / Rki + 1.5) * nk2
                       + (1.0 + 3.0 * Rki) / Rki**3 * cross) * w2
                    + (16.0 * ni2 + 4.0 * Rik / Rki * (3.0 * Rik / Rki + 1.0) * nk2
                       + (6.0 + 4.0 * Rki) / Rki**2 * cross) * (ri * x3)
                    + (ni2 + Rik / Rki * nk2 + cross / Rki) * (6.0 * ri**2 * x4))

        return d("A", "B", RAB, RBA), d("B", "A", RBA, RAB)

    def _dmu(self, s, dPA, dPB):
        r, nu, xi1, xi2 = self.r, s["nu"], s["xi1"], s["xi2"]
        rA, vA, vB = r["A"], self.v["A"], self.v["B"]
        q = r["A"] / r["B"]
        L = np.log(1.0 - nu)
        w, y = s["inv"], 1.0 / nu  # 1/(1 − ν), 1/ν
        w2, y2 = w * w, y * y
        Ly2, y2w = L * y2, y2 * w
        Ly3 = Ly2 * y
        # the ξ₂³ bracket; the thesis prints + 1/(ν²(1 − ν)²): the sign is corrected (docs/mixtures.md)
        c3 = (6.0 - 2.0 * nu) * (y2w * y) + 6.0 * (Ly3 * y) - y2w * w
        dense = (1.0 + nu) * (y * (w2 * w))  # (1 + ν)/(ν(1 − ν)³)
        c2_AA = dense - (4.0 - nu) * y2w - 4.0 * Ly3
        c2_AB = dense - (2.0 + q * (2.0 - nu)) * y2w - (2.0 * (1.0 + q)) * Ly3
        t = rA * xi2
        t3, t2 = 3.0 * t, 3.0 * (t * t)  # 3 r_A ξ₂, 3 r_A² ξ₂²
        common = (3.0 * rA**2) * xi1 * w2 + c3 * (t * t * t)
        logs = 2.0 * (y * w) + 2.0 * Ly2  # 2/(ν(1 − ν)) + 2 ln(1 − ν)/ν²
        muAA = vA * dPA + 1.0 / s["n"]["A"] + vA * (7.0 * w + (3.0 * w2 + logs) * t3 + c2_AA * t2 + common)
        muAB = vA * dPB + vB * ((1.0 + 3.0 * q + 3.0 * q**2) * w + ((1.0 + 2.0 * q) * w2 + q * logs) * t3
                                + c2_AB * t2 + common)
        return muAA, muAB

    def pressure_derivatives(self, nu_A, nu_B):
        """(D.1)-(D.2): ((1/T) ∂P/∂n_A, (1/T) ∂P/∂n_B), dimensionless."""
        return self._dP(self._state(nu_A, nu_B))

    def chemical_potential_derivatives(self, nu_A, nu_B):
        """(D.3)-(D.4): ((1/T) ∂μ_A/∂n_A, (1/T) ∂μ_A/∂n_B) in r_AB³ (ξ₂³ sign corrected)."""
        s = self._state(nu_A, nu_B)
        return self._dmu(s, *self._dP(s))

    # ---- species balance
    def _species_balance_terms(self, nu_A, nu_B):
        """What (3.46) and (3.51)-(3.52) both use: the state, n, ρ, ∂P/∂n_i, ∂μ_A/∂n_i (D.1)-(D.4)
        and the partial-pressure factor n_A + K_AA + 2M_AB K_AB."""
        s = self._state(nu_A, nu_B)
        n = s["n"]
        dPA, dPB = self._dP(s)
        muAA, muAB = self._dmu(s, dPA, dPB)
        return (s, n, s["ntot"], self._mass_density(n), dPA, dPB, muAA, muAB,
                self._partial_pressure_factor(n, s["K"]))

    def diffusion_residual(self, nu_A, nu_B, T, dnA_dy, dnB_dy, dT_dy, dP_dy):
        """Left side of Eq. (3.46) (zero diffusion velocity), in 1/r_AB:

        −ρ_A/(nρT) dP/dy + [(n_A + 2M_AB K_AB + K_AA)/n + K_T^(A)] (1/T) dT/dy
        + (n_A/(nT)) (∂μ_A/∂n_A dn_A/dy + ∂μ_A/∂n_B dn_B/dy).
        ``dP_dy`` in ρ_ref U²/r_AB (as :meth:`pressure`), number-density gradients in r_AB⁻⁴.
        """
        s, n, ntot, rho, dPA, dPB, muAA, muAB, PAp = self._species_balance_terms(nu_A, nu_B)
        m = self.m
        dP = dP_dy * 6.0 / np.pi
        return (-n["A"] * m["A"] / (ntot * rho * T) * dP + (PAp / ntot + self._KT(s)) * dT_dy / T
                + n["A"] / ntot * (muAA * dnA_dy + muAB * dnB_dy))

    def number_density_gradients(self, nu_A, nu_B, T, dT_dy, gravity=0.0):
        """Eqs. (3.51)-(3.52): (dn_A/dy, dn_B/dy) in r_AB⁻⁴, from (3.46) and (3.50) with dP/dy = −ρg.

        Written without dividing by dT/dy:  dn_A/dy = −(n/(DT)) {(n/n_A)(1/T ∂P/∂n_B)[ρ_A g/n +
        ((n_A + K_AA + 2M_AB K_AB)/n + K_T) dT/dy] − (n/T ∂μ_A/∂n_B)[ρ g/n + P/(nT) dT/dy]}, and
        D = det[[n/T ∂μ_A/∂n_A, n/T ∂μ_A/∂n_B], [1/T ∂P/∂n_A, 1/T ∂P/∂n_B]].
        ``gravity`` = g r_AB/U² (towards −y).
        """
        s, n, ntot, rho, PA, PB, muAA, muAB, PAp = self._species_balance_terms(nu_A, nu_B)
        m = self.m
        muAA, muAB = ntot * muAA, ntot * muAB
        D = muAA * PB - muAB * PA
        b1 = n["A"] * m["A"] * gravity / ntot + (PAp / ntot + self._KT(s)) * dT_dy
        b2 = rho * gravity / ntot + self._P_over_T(s) / ntot * dT_dy
        dnA = -ntot / (D * T) * (ntot / n["A"] * PB * b1 - muAB * b2)
        dnB = ntot / (D * T) * (ntot / n["A"] * PA * b1 - muAA * b2)
        return dnA, dnB

    def volume_fraction_gradients(self, nu_A, nu_B, T, dT_dy, gravity=0.0):
        """(dν_A/dy, dν_B/dy) in 1/r_AB from (3.51)-(3.52)."""
        dnA, dnB = self.number_density_gradients(nu_A, nu_B, T, dT_dy, gravity)
        return self.v["A"] * dnA, self.v["B"] * dnB

    def segregation_gradient(self, nu_A, nu_B, T, dT_dy, gravity=0.0):
        """dx/dy = (n_B dn_A/dy − n_A dn_B/dy)/n², x ≡ (n_A − n_B)/(2n), from (3.51)-(3.52)."""
        nA, nB = self.number_densities(nu_A, nu_B)
        dnA, dnB = self.number_density_gradients(nu_A, nu_B, T, dT_dy, gravity)
        return (nB * dnA - nA * dnB) / (nA + nB) ** 2

    def log_ratio_gradient(self, nu_A, nu_B, T, dT_dy, gravity=0.0):
        """d ln(n_A/n_B)/dy = (1/n_A) dn_A/dy − (1/n_B) dn_B/dy from (3.51)-(3.52); equals
        dx/dy · 4/(1 − 4x²), without the loss of digits of x = (n_A − n_B)/(2n) near ±½ when one
        species nearly vanishes. ``gravity`` may be an array (e.g. −u²/r in an annulus, §3.2.3)."""
        nA, nB = self.number_densities(nu_A, nu_B)
        dnA, dnB = self.number_density_gradients(nu_A, nu_B, T, dT_dy, gravity)
        return dnA / nA - dnB / nB


# --------------------------------------------------------------------------- simplified theory
def R_coefficient(nu, diffusion_terms=1):
    """R(ν) of Eq. (3.60), as printed (and re-derived; λ = 58/59 with two-term diffusion):

    R = λ(5/58)[2 + ν(3 − ν)/(2 − ν) − (12/5)G] + 2G[3 + ν(3 − ν)/(2 − ν)] − 12νH(1 + 4G)/(1 + 4G + 4νH).
    """
    lam = 1.0 if diffusion_terms == 1 else 58.0 / 59.0
    G, H = G_cs(nu), H_cs(nu)
    a = nu * (3.0 - nu) / (2.0 - nu)
    return (lam * 5.0 / 58.0 * (2.0 + a - 2.4 * G) + 2.0 * G * (3.0 + a)
            - 12.0 * nu * H * (1.0 + 4.0 * G) / (1.0 + 4.0 * G + 4.0 * nu * H))


def mass_coefficient(nu, diffusion_terms=1):
    """Coefficient of δm (1/w)(dw/dy) in the segregation equation, re-derived:

    c_m = λ(105/116)(1 + (12/5)G) + 4G = 105/116 + (179/29) G   (λ = 1).
    The printed (3.60) shows 105/116 here and (179/29)G in front of (g/w²)δm: a misprint.
    """
    lam = 1.0 if diffusion_terms == 1 else 58.0 / 59.0
    G = G_cs(nu)
    return lam * 105.0 / 116.0 * (1.0 + 2.4 * G) + 4.0 * G


def buoyancy_coefficient(nu):
    """Coefficient b_r of (g/w²)δr (absent in the printed 3.60): b_r = −6νH/(1 + 4G + 4νH)."""
    G, H = G_cs(nu), H_cs(nu)
    return -6.0 * nu * H / (1.0 + 4.0 * G + 4.0 * nu * H)


def no_segregation_mass_ratio(nu, diffusion_terms=1):
    """Eq. (3.66), corrected: δm/δr = −R(ν)/c_m(ν) at which the simplified theory predicts no
    segregation in a temperature gradient (no body force). ≈ 0.35-0.385 for 0.2 ≤ ν ≤ 0.55
    (the thesis: "≈ 0.38 when ν > 0.2"); −4/21 in the dilute limit."""
    check_nu(nu)
    return -R_coefficient(nu, diffusion_terms) / mass_coefficient(nu, diffusion_terms)


class SimplifiedMixtureTheory(MixtureTheory):
    """Arnarson & Jenkins (2004): first order in δr and δm; thesis §3.2.2.

    The mixture is an equivalent single constituent of diameter r_AB and mass m_AB/2 with
    modified transport coefficients (3.56)-(3.59) (signatures of
    :class:`granulex.base.TransportCoefficients`: ``(nu, G)``, any g₀), and the segregation
    parameter x obeys, with ℓ = (1/w) dw/dy and w² = 2T/m_AB (re-derived form of 3.60):

        dx/dy = −(1 − 4x²)/2 {ℓ [R(ν)δr + c_m(ν)δm] + (g/w²)[δm + b_r(ν)δr]},

    R, c_m, b_r from :func:`R_coefficient`, :func:`mass_coefficient`, :func:`buoyancy_coefficient`
    (Carnahan–Starling G, as in the derivation). ``x_bar`` is the flow-field average x̄ of
    (3.56)-(3.59). ``diffusion_terms`` = 1: published coefficients; 2: those consistent with the
    two-term t_A0 of (3.48) (58 → 59).
    """

    name: ClassVar[str] = "arnarson_jenkins"
    reference: ClassVar[str] = ("Eqs. (3.56)-(3.66); Arnarson & Jenkins, Phys. Fluids 16 (2004);"
                                " (3.60), (3.63), (3.66) as re-derived in docs/mixtures.md")
    validity: ClassVar[dict] = {"nu": (0.0, 0.5), "delta_r": (-0.3, 0.3), "delta_m": (-0.3, 0.3),
                                "e_eff": (0.5, 1.0)}

    def __init__(self, size_ratio=1.0, mass_ratio=1.0, restitution=0.9, friction=0.0,
                 tangential_restitution=0.0, x_bar=0.0, diffusion_terms=1, effective_restitution=None):
        super().__init__(size_ratio, mass_ratio, restitution, friction, tangential_restitution, effective_restitution)
        check_x(x_bar, "x_bar")
        if diffusion_terms not in (1, 2):
            raise SceneError("diffusion_terms", diffusion_terms, "1 or 2")
        self.x_bar = float(x_bar)
        self.diffusion_terms = diffusion_terms

    def _x(self, x):
        if x is None:
            return self.x_bar
        check_x(x)
        return x

    # ---- (3.56)-(3.59), in the units of closures/transport.py with ρ_ref, r_AB, w
    def pressure(self, nu, G, x=None):
        """Eq. (3.56): P = 6ν/(π r_AB³) (1 − 3x̄δr) T(1 + 4G) → P/(ρ_ref w²) = ν(1 − 3x̄δr)(1 + 4G)."""
        return nu * (1.0 - 3.0 * self._x(x) * self.delta_r) * (1.0 + 4.0 * G)

    def viscosity(self, nu, G, x=None):
        """Eq. (3.57): η = (4/5)√(2/π) G J [1 + x̄(δr + δm)] n r_AB m_AB^½ T^½, in ρ_ref r_AB w."""
        xb = self._x(x)
        return 8.0 / (5.0 * SQRT_PI) * _J(G) * G * nu * (1.0 - 3.0 * xb * self.delta_r) \
            * (1.0 + xb * (self.delta_r + self.delta_m))

    def conductivity(self, nu, G, x=None):
        """Eq. (3.58): κ = 4√(2/π) G M [1 + x̄(δr − δm)] n r_AB (T/m_AB)^½; m̄κ in ρ_ref r_AB w."""
        xb = self._x(x)
        return 4.0 / SQRT_PI * _M(G) * G * nu * (1.0 - 3.0 * xb * self.delta_r) \
            * (1.0 + xb * (self.delta_r - self.delta_m))

    def dissipation(self, nu, G, e_eff, x=None):
        """Eq. (3.59): γ = 24√(2/π) G(1 − e)[1 − x̄(δr + δm)] n T^{3/2}/(r_AB m_AB^½), in ρ_ref w³/r_AB."""
        xb = self._x(x)
        return 24.0 / SQRT_PI * (1.0 - e_eff) * G * nu * (1.0 - 3.0 * xb * self.delta_r) \
            * (1.0 - xb * (self.delta_r + self.delta_m))

    def mean_restitution(self, nu, x=None):
        """The averaged e of (3.59) for which it equals the exact (3.45) at (ν, x) (CS g_ij, e_ij,eff)."""
        xb = self._x(x)
        exact = ExactMixtureTheory(self.size_ratio, self.mass_ratio, self.e_eff)
        nuA, nuB = exact.volume_fractions(nu, xb)
        return 1.0 - exact.dissipation(nuA, nuB) / self.dissipation(nu, G_cs(nu), 0.0, x=xb)

    # ---- segregation
    def R(self, nu):
        return R_coefficient(nu, self.diffusion_terms)

    def x_gradient(self, x, nu, dlnw_dy, g_over_w2=0.0):
        """dx/dy (re-derived Eq. 3.60) for ℓ = (1/w) dw/dy and g/w² (g towards −y), in 1/r_AB."""
        check_x(x)
        return 0.25 * (1.0 - 4.0 * x**2) * self.log_ratio_gradient(nu, dlnw_dy, g_over_w2)

    def log_ratio_gradient(self, nu, dlnw_dy, g_over_w2=0.0):
        """d ln(n_A/n_B)/dy = 4/(1 − 4x²) dx/dy = −2{ℓ[R δr + c_m δm] + (g/w²)[δm + b_r δr]} (the
        re-derived 3.60 without its factor (1 − 4x²)/2, which holds no information near x = ±½).
        ``g_over_w2`` may be an array: in an annulus g → −u²/r (§3.2.3, "replace g in (3.63)")."""
        check_nu(nu)
        dr, dm = self.delta_r, self.delta_m
        bracket = (dlnw_dy * (R_coefficient(nu, self.diffusion_terms) * dr
                              + mass_coefficient(nu, self.diffusion_terms) * dm)
                   + g_over_w2 * (dm + buoyancy_coefficient(nu) * dr))
        return -2.0 * bracket

    def nu_tilde(self, nu_bar, number_fraction_bar):
        """(ν̃_A, ν̃_B) of (3.62): ν̃_i ≡ ν̄_i n̄/n̄_i = v_i n̄ (the printed ν̄n̄/n̄_i lacks the index i)."""
        check_nu(nu_bar, "nu_bar")
        X = np.asarray(number_fraction_bar)
        if not np.all((np.real(X) > 0) & (np.real(X) < 1)):
            raise SceneError("number_fraction_bar", number_fraction_bar, "a species number fraction in (0, 1)")
        nbar = nu_bar / (self.v["A"] * X + self.v["B"] * (1.0 - X))
        return self.v["A"] * nbar, self.v["B"] * nbar

    @staticmethod
    def x_from_zeta(zeta, nu, nu_tilde):
        """Eq. (3.62): x = (ν̃_A + ν̃_B)ζ / (2[ν − (ν̃_A − ν̃_B)ζ]), ζ ≡ (n_A − n_B)/(2n̄) (3.61)."""
        tA, tB = nu_tilde
        return (tA + tB) * zeta / (2.0 * (nu - (tA - tB) * zeta))

    @staticmethod
    def number_fractions(zeta, nu, nu_tilde):
        """Eqs. (3.64)-(3.65): (n_A/n, n_B/n) = ((ν + 2ν̃_Bζ), (ν − 2ν̃_Aζ)) / (2[ν − (ν̃_A − ν̃_B)ζ])."""
        tA, tB = nu_tilde
        den = 2.0 * (nu - (tA - tB) * zeta)
        return (nu + 2.0 * tB * zeta) / den, (nu - 2.0 * tA * zeta) / den

    def zeta_gradient(self, zeta, nu, dlnw_dy, g_over_w2, nu_tilde):
        """dζ/dy (Eq. 3.63, re-derived) = (n/n̄) dx/dy + ζ (1/n) dn/dy, with the momentum balance

        (1/n) dn/dy = −[2(1 + 4G)ℓ + (g/w²)(1 + 2xδm)]/(1 + 4G + 4νH)  (G, H Carnahan–Starling),
        n/n̄ = 2[ν − (ν̃_A − ν̃_B)ζ]/(ν̃_A + ν̃_B). In β form: −ℓ[2ζ(1 + 4G + β_g + β_mδm)/(1 + 4G + 4νH)
        + (ν + 2ν̃_Bζ)(ν − 2ν̃_Aζ)/([ν − (ν̃_A − ν̃_B)ζ](ν̃_A + ν̃_B)) (Rδr + c_mδm + 2β_g(δm + b_rδr))].
        """
        check_nu(nu)
        tA, tB = nu_tilde
        x = self.x_from_zeta(zeta, nu, nu_tilde)
        G, H = G_cs(nu), H_cs(nu)
        dlnn = -(2.0 * (1.0 + 4.0 * G) * dlnw_dy + g_over_w2 * (1.0 + 2.0 * x * self.delta_m)) \
            / (1.0 + 4.0 * G + 4.0 * nu * H)
        n_over_nbar = 2.0 * (nu - (tA - tB) * zeta) / (tA + tB)
        return n_over_nbar * self.x_gradient(x, nu, dlnw_dy, g_over_w2) + zeta * dlnn

    def no_segregation_mass_ratio(self, nu):
        return no_segregation_mass_ratio(nu, self.diffusion_terms)

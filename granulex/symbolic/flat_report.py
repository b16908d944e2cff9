"""Equation-by-equation comparison of the §2.2 / Appendix B derivation with the printed thesis.

"agrees" means sympy proves derived − reconstruction = 0 (``expand`` gives 0: "identical";
``simplify`` gives 0: "equal after simplification"); "differs" means a non-zero difference,
proved by evaluating it at a parameter point.  Limits and Taylor coefficients are stated as such.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import flat as F

_GARBLE = "extracted text garbled (fractions split over lines, lone √); reconstructed as "
_S = sp.sqrt(2 * F.Txx)


def _how(expr) -> str | None:
    """'identical' / 'equal after simplification' if expr ≡ 0, else None."""
    d = sp.expand(F._canon(expr))
    if d == 0:
        return "identical"
    return "equal after simplification" if F.is_zero(expr) else None


def _show(expr) -> str:
    return str(F._collect_mub(sp.expand(F._canon(expr))))


def _entry(eq, ok, detail, derived):
    return {"equation": eq, "status": "agrees" if ok else "differs", "detail": detail, "derived": _show(derived)
            if isinstance(derived, sp.Basic) else str(derived)}


def _collisions():
    out = []
    imp, pub = F.impulses_derived(), F.impulses_published()
    mub_def = F.mubar0_published()
    j1 = [_how(F._sub_mub_inverse(d) - p) for d, p in zip(imp["J1"], pub["J1"])]
    mub_ok = _how(imp["mubar0"] - mub_def)
    bodies = {b: _how(F.mubar0_published(b) - F.mubar0_body_published(b)) for b in ("disks", "spheres")}
    ok = all(j1) and mub_ok and all(bodies.values())
    out.append(_entry("2.38", ok,
                      "J⁽¹⁾ solved from g'·n = −e g·n (2.35) and g'·t = −β0 g·t (2.36), with Δg = J/m + (σ²/4I)(J·t)t "
                      f"from (2.26)-(2.27): J·t {j1[0]}, J·n {j1[1]} to −m(1+e)[(n·g)n + (µ/µ̄0)(t·g)t]. The sticking "
                      "criterion |J⁽¹⁾·t| ≤ µ|J⁽¹⁾·n| ⇔ |g·t| ≤ µ̄0|g·n| gives µ̄0 = (mσ²/(4I) + 1)(1+e)µ/(1+β0) "
                      f"({mub_ok} to the printed definition); I = mσ²/8 gives 3(1+e)µ/(1+β0) ({bodies['disks']}), "
                      f"I = mσ²/10 gives 7(1+e)µ/(2(1+β0)) ({bodies['spheres']}).",
                      sp.Matrix(imp["J1"])))
    j2 = [_how(d - p) for d, p in zip(imp["J2"], pub["J2"])]
    out.append(_entry("2.39", all(j2),
                      "J⁽²⁾ solved from (2.35) and J·s = −µ J·n (2.37), s = sgn(g·t)t: J·t " f"{j2[0]}, J·n {j2[1]} "
                      "to −m(1+e)(n·g)(n − µs).", sp.Matrix(imp["J2"])))
    en = F.energy_derived()
    pre = (f"ΔK from ½mc² + ½Iω² equals g·J + J·J/(2m) + (σ²/8I)|n×J|² (difference {en['dK_minus_2_28']}; "
           f"(2.28)'s 1/m is the disk value of σ²/8I, difference {en['disk_2_28']}); with ω = ⟨ω⟩, q = ΔK − g0·J "
           f"equals (2.34) (difference {en['q_minus_2_34']}). ")
    q1 = F._sub_mub_inverse(en["q1"])
    h1 = _how(q1 - F.q1_published())
    out.append(_entry("2.40", bool(h1), pre + f"q⁽¹⁾ = q with J = J⁽¹⁾, g = (g0 + x, y): {h1} to the printed (2.40).", q1))
    q2 = F._sub_mub_inverse(en["q2"])
    h2 = _how(q2 - F.q2_published())
    h2c = _how(q2 - F.q2_published(sign_corrected=True))
    diff = sp.factor(q2 - F.q2_published())
    # continuity at the sticking/sliding boundary g0 + x = −µ̄0 y (s = +1)
    at = {F.x: -F.mub * F.y - F.g0, F.sg: 1}
    cont_d = sp.simplify((q1 - q2).subs(at))
    cont_p = sp.factor(sp.simplify((F.q1_published() - F.q2_published()).subs(at)))
    jt_cont = sp.simplify((F._sub_mub_inverse(imp["J1"][0]) - imp["J2"][0]).subs(
        {F.gt: -F.mub * F.gn, F.sg: 1}))
    out.append(_entry("2.41", bool(h2),
                      "q⁽²⁾ = q with J = J⁽²⁾ is −½m(1+e){[(1−e) − µµ̄0(1+β0)]y² − 2µ s x y}, s = sgn(g·t) "
                      f"({h2c}); the printed +2µ(C·n)(C·t) is wrong in sign and lacks s: derived − printed = {diff}, "
                      "zero only for s = −1. Checks: J⁽¹⁾ = J⁽²⁾ on the regime boundary |g·t| = µ̄0|g·n| (difference "
                      f"{jt_cont}), and q⁽¹⁾ − q⁽²⁾ there is {cont_d} with the derived q⁽²⁾ but {cont_p} with the printed "
                      "one; the printed (2.44) follows from the derived q⁽²⁾, not from the printed one (see 2.44). "
                      "Energy check: for x > 0, y < 0, s = +1 friction removes fluctuation energy (the derived "
                      "term +m(1+e)µ s x y < 0).", q2))
    return out


def _integrands():
    out = []
    h, hp = F.integrands_derived(), F.integrands_published()
    base = ("Θ[ψ] = −χ∫∫_{y≤0} ψ nX(x)Y(y) y dx dy, X Maxwellian; x-integral exact over the sticking interval "
            "µ̄0y − g0 ≤ x ≤ −µ̄0y − g0 and the two sliding half-lines (s = ±1); a ≡ µ̄0/√(2Txx), r ≡ g0/√(2Txx). "
            "Integrands in y compared: ")
    out.append(_entry("2.42", bool(_how(h["N"] - hp["N"])), base + f"N: {_how(h['N'] - hp['N'])} to ρχ(1+e)y².",
                      h["N"]))
    out.append(_entry("2.43", bool(_how(h["S"] - hp["S"])), base + f"S = −Θ[J·t]: {_how(h['S'] - hp['S'])} to the "
                      "printed integrand.", h["S"]))
    ok = _how(h["Q"] - hp["Q"])
    # with the printed (2.41) instead
    q2p = F.q2_published()
    q1 = F._sub_mub_inverse(F.energy_derived()["q1"])
    avg = F._x_average(F._sticking_pieces(q1, q2p, q2p))
    hq_printed = F._tokens((-F.chi * F.nd * F.y * avg).subs({F.nd: F.rho / F.m}))
    printed_ok = _how(hq_printed - hp["Q"])
    out.append(_entry("2.44", bool(ok), base + f"Q = Θ[q]: {ok} to the printed integrand (with the derived q⁽²⁾; "
                      + ("the printed (2.41) would give a different integrand)." if not printed_ok else
                         "the printed (2.41) gives the same)."), h["Q"]))
    return out


def _exact():
    out = []
    moms = {n: F.distribution_moments(n) for n in F.DISTRIBUTIONS}
    ok_m = all(sp.simplify(sp.Matrix(m) - sp.Matrix([1, 0, F.Tyy, F.Tyy / 2])) == sp.zeros(4, 1) for m in moms.values())
    Ns = {n: _how(F.exact_derived(n)["N"] - F.exact_published(n)["N"]) for n in F.DISTRIBUTIONS}
    out.append(_entry("2.45", ok_m and all(Ns.values()),
                      f"∫Y = 1, ∫yY = 0, ∫y²Y = Tyy, ∫_{{−∞}}^0 y²Y = Tyy/2 for twin-δ, Maxwellian, Weibull ({ok_m}); "
                      f"N = ½ρχ(1+e)Tyy: {Ns}.", F.exact_derived("maxwellian")["N"]))
    mapping = ("y-integral: twin-δ → ½h(−√Tyy); Maxwellian y = √(2Tyy)t, Y dy = e^{−t²}dt/√π, so yⁿerf(r ± ay) → "
               "(2Tyy)^{n/2}/√π·Ierf(r; n, ±√2γ); Weibull y = √Tyy t, Y dy = −t e^{−t²}dt, yⁿerf(r ± ay) → "
               "−Tyy^{n/2}·Ierf(r; n+1, ±γ) (likewise Iexp), with Ierf, Iexp over t ∈ (−∞, 0] as defined after (2.49). ")
    d, p = F.exact_derived("twin_delta"), F.exact_published("twin_delta")
    how = _how(d["S/N"] - p["S/N"])
    out.append(_entry("2.46", bool(how), mapping + f"S/N {how} to the printed (2.46).", d["S/N"]))
    how = _how(d["Q/N"] - p["Q/N"])
    corr = _how(d["Q/N"] - F.corrected_published("2.47"))
    A = F.mu * F.mub * (1 + F.beta0)
    Ep, Em = sp.erf(F.r + F.gamma), sp.erf(F.r - F.gamma)
    Gp, Gm = sp.exp(-(F.r + F.gamma) ** 2), sp.exp(-(F.r - F.gamma) ** 2)
    delta = A / 4 * ((1 - F.gamma**2) / F.gamma**2 * (Ep - Em) + 2 * F.r / (sp.sqrt(sp.pi) * F.gamma**2) * (Gp - Gm))
    dok = _how(d["Q/N"] - p["Q/N"] - delta)
    out.append(_entry("2.47", bool(how),
                      mapping + _GARBLE + "½[µµ̄0(1+β0) − (1−e)] + ¼µµ̄0(1+β0){γ⁻²[r² − 1 − ½(1−β0)/(1+β0)]"
                      "[erf(r+γ) − erf(r−γ)] − (γ√π)⁻¹[e^{−(r+γ)²} + e^{−(r−γ)²}] − (r/(√πγ²))[e^{−(r+γ)²} − e^{−(r−γ)²}]}. "
                      "Differs. Derived (" + str(corr) + "): the same with γ⁻²[r² − γ² − ½(1−β0)/(1+β0)] (i.e. −1 outside "
                      "the γ⁻², from the ½µµ̄0(1+β0)∫(erf − erf)y³Y term of (2.44)) and +(r/(√πγ²))[e^{−(r+γ)²} − "
                      "e^{−(r−γ)²}]. Derived − printed = ¼µµ̄0(1+β0){(1 − γ²)γ⁻²[erf(r+γ) − erf(r−γ)] + (2r/(√πγ²))"
                      f"[e^{{−(r+γ)²}} − e^{{−(r−γ)²}}]}} ({dok}). Both signs follow the pattern of the agreeing (2.49) "
                      "(Maxwellian). The difference vanishes as r → ∞, so (2.59) is unaffected.", d["Q/N"]))
    d, p = F.exact_derived("maxwellian"), F.exact_published("maxwellian")
    how = _how(d["S/N"] - p["S/N"])
    out.append(_entry("2.48", bool(how), mapping + f"S/N {how} to the printed (2.48) (placeholders Ierf, Iexp kept "
                      "symbolic).", d["S/N"]))
    how = _how(d["Q/N"] - p["Q/N"])
    out.append(_entry("2.49", bool(how), mapping + f"Q/(N√Tyy) {how} to the printed (2.49); " + _GARBLE +
                      "√(2/π)[µµ̄0(1+β0) − (1−e)] + √(2/π)µµ̄0(1+β0){[Ierf(r;3,−√2γ) − Ierf(r;3,√2γ)] − "
                      "(γ√(2π))⁻¹[Iexp(r;2,√2γ) + Iexp(r;2,−√2γ)] + (2γ²)⁻¹[r² − ½(1−β0)/(1+β0)][Ierf(r;1,√2γ) − "
                      "Ierf(r;1,−√2γ)] + (r/(2√πγ²))[Iexp(r;1,√2γ) − Iexp(r;1,−√2γ)]}.", d["Q/N"]))
    d, p = F.exact_derived("weibull"), F.exact_published("weibull")
    how = _how(d["S/N"] - p["S/N"])
    neg = _how(d["S/N"] + p["S/N"])
    half = _how(d["S/N"] - F.half_line_reading(p["S/N"]))
    out.append(_entry("2.50", bool(how),
                      mapping + f"Differs: derived S/N = −(printed (2.50)) ({neg}). With Ierf, Iexp defined over "
                      "(−∞, 0] as printed, Ierf(r;3,±γ) < 0 and the printed S/N would be negative (→ −µ as r → ∞). The "
                      "printed form is right if its Ierf, Iexp are read as integrals over [0, ∞) (t = |y|/√Tyy): "
                      f"{half}. The Maxwellian (2.48) uses (−∞, 0].", d["S/N"]))
    how = _how(d["Q/N"] - p["Q/N"])
    corr = _how(d["Q/N"] - F.corrected_published("2.51"))
    const = 3 * sp.sqrt(sp.pi) / 8 * (A - (1 - F.e))
    hl = F.half_line_reading(p["Q/N"])
    half = _how(d["Q/N"] - (const + (hl - const) / 2))
    out.append(_entry("2.51", bool(how),
                      mapping + "Differs: the constant (3√π/8)[µµ̄0(1+β0) − (1−e)] agrees, but the braces are "
                      f"multiplied by −½µµ̄0(1+β0), not µµ̄0(1+β0) ({corr}). Read over [0, ∞) as for (2.50), the printed "
                      f"braces are twice the derived ones, i.e. the prefactor should be ½µµ̄0(1+β0) ({half}). "
                      "The constant alone (the large-slip limit (B.8)) is unaffected.", d["Q/N"]))
    return out


_LIMIT_EQS = {("sticking", "twin_delta"): ("2.52", "2.53"), ("sliding", "twin_delta"): ("2.54", "2.55"),
              ("sticking", "maxwellian"): ("B.1", "B.2"), ("sliding", "maxwellian"): ("B.3", "B.4"),
              ("sticking", "weibull"): ("B.5", "B.6"), ("sliding", "weibull"): ("B.7", "B.8")}


def _limits():
    out = {}
    for (regime, name), eqs in _LIMIT_EQS.items():
        d = F.limit_derived(regime, name)
        for what, eq in zip(("S/N", "Q/N"), eqs):
            pub = F.limit_published(eq)
            hows = [_how(d[what] - f) for f in pub.get("exact", [])]
            lim = None
            if "approx" in pub:
                lim = _how(F.large_slip_limit(d[what]) - pub["approx"])
            regime_txt = ("all-sticking (J⁽¹⁾, q⁽¹⁾ for every collision)" if regime == "sticking"
                          else "all-sliding (J⁽²⁾, q⁽²⁾ for every collision)")
            detail = f"{regime_txt}, {name.replace('_', '-')} Y: "
            if hows:
                detail += "printed '=' form(s) " + ", ".join(str(h) for h in hows)
            if lim is not None:
                detail += ("; " if hows else "") + f"the '≈' form is the r → ∞ limit ({lim})"
            ok = all(hows) and (lim is None or bool(lim))
            out[eq] = [eq, ok, detail + ".", d[what]]
    # notes
    out["2.52"][2] += " Independent of µ (µ/µ̄0 = (1+β0)/((mσ²/4I + 1)(1+e))), as the thesis says."
    out["2.54"][2] += (" S/N = µ erf(r) exactly for every Y (the x-average of sgn(g0 + x)); S/N → µ as r → ∞, and "
                       "S/N ≤ µ always.")
    out["2.55"][2] = ("all-sliding, twin-δ Y: " + _GARBLE + "½µµ̄0(1+β0) − ½(1−e) − √(2/π)µ(Txx/Tyy)e^{−g0²/2Txx} "
                      "(radical over 2/π only, as in (2.53)/(B.2)). Differs: derived coefficient of e^{−g0²/2Txx} is "
                      "−√(2/π)µ(Txx/Tyy)^{1/2}; it comes from ∫s x X dx = √(2Txx/π)e^{−r²} times ∫y²Y = Tyy/2, so the "
                      "Txx/Tyy should be its square root (equal only for isotropic Txx = Tyy; if the printed radical "
                      "was meant to cover Txx/Tyy, it must not cover µ). The '≈' form is the r → ∞ limit ("
                      f"{_how(F.large_slip_limit(F.limit_derived('sliding', 'twin_delta')['Q/N']) - F.limit_published('2.55')['approx'])}"
                      f"); derived form {_how(F.limit_derived('sliding', 'twin_delta')['Q/N'] - F.corrected_published('2.55'))}"
                      " to the corrected one.")
    out["2.55"][1] = False
    for eq, nm in (("B.4", "Maxwellian"), ("B.8", "Weibull")):
        out[eq][2] += (f" The exact all-sliding result, derived, is the printed constant − √(2/π)µ(Txx/Tyy)^{{1/2}}"
                       f"e^{{−g0²/2Txx}} (the same decaying term as (2.55), for any Y). {nm}.")
    for eq in ("B.1", "B.5"):
        out[eq][2] += " The heading 'small-slip/all-sliding' before (B.1) and (B.5) should read 'all-sticking'."
    out["B.6"][2] = ("all-sticking, Weibull Y: " + _GARBLE.replace("reconstructed as ", "") +
                     "most of (B.6) is lost (fragments left: √π/2{1/(2γ²)µµ̄0(1+β0) … 4γ² µµ̄0(1−β0) … − ¾(1−e)} = "
                     "√π/2{… − ½µ … − ¾(1−e)}); completed after the pattern of (B.2) as √π/2{(2γ²)⁻¹µµ̄0(1+β0)r² − "
                     "(4γ²)⁻¹µµ̄0(1−β0) − ¾(1−e)} = √π/2{(µ/µ̄0)(1+β0)(Txx/Tyy)g0²/(2Txx) − ½(µ/µ̄0)(1−β0)Txx/Tyy − "
                     "¾(1−e)}. The derivation gives exactly this (" + out["B.6"][2].split("form(s) ")[1].rstrip(".") +
                     "); every legible fragment is consistent with it.")
    return [out[k] for k in ("2.52", "2.53", "2.54", "2.55", "B.1", "B.2", "B.3", "B.4", "B.5", "B.6", "B.7", "B.8")]


def _small_large():
    out = []
    d = F.exact_derived("twin_delta")
    c = F.taylor_coefficients(d["S/N"], 2)
    pub = F.limit_published("2.56")["exact"][0]
    how = _how(c[0] + c[1] * F.r + c[2] * F.r**2 - pub)
    ratios = {n: sp.simplify(F.small_slip_slope(n) / sp.diff(F._canon(F.limit_derived("sticking", n)["S/N"]), F.r))
              for n in F.DISTRIBUTIONS}
    lims = {n: sp.limit(v, F.gamma, sp.oo) for n, v in ratios.items()}
    out.append(["2.56", bool(how),
                f"Taylor expansion of the derived (2.46) about r = 0 (r ≪ γ): S/N = (µ/γ)erf(γ) r + O(r³), {how} to the "
                f"printed form. Thesis claim checked: the exact small-slip slope over the all-sticking slope is "
                f"{ratios} for twin-δ, Maxwellian, Weibull: < 1, → {lims} as γ → ∞, so the all-sticking limit is "
                "good only for large γ = µ̄0√(Tyy/Txx)/√2, i.e. large µ or e and/or small β0.", c[1] * F.r])
    cq = F.taylor_coefficients(d["Q/N"], 2)
    series = cq[0] + cq[2] * F.r**2
    how = _how(series - F.limit_published("2.57")["exact"][0])
    corr = _how(series - F.corrected_published("2.57"))
    out.append(["2.57", bool(how),
                "Taylor expansion of the derived (2.47) about r = 0 to O(r²) (odd terms vanish, cq[1] = "
                f"{cq[1]}): differs from the printed (2.57). Derived ({corr}): (2γ²)⁻¹µµ̄0(1+β0)erf(γ)r² − "
                "(µµ̄0β0/(√πγ))e^{−γ²}r² − (4γ²)⁻¹µµ̄0(1−β0)erf(γ) − ½(1−e) + ½µµ̄0(1+β0)[1 − erf(γ) − e^{−γ²}/(√πγ)]: "
                "the printed form lacks the r² term −(µµ̄0β0/(√πγ))e^{−γ²}r² and the factor erf(γ) on the (1−β0) "
                "term. Both differences vanish as γ → ∞ (and the first for β0 = 0), so the thesis's conclusion "
                "(agreement with (2.53) only for large γ) stands.", series])
    lim_s = F.large_slip_limit(d["S/N"])
    lim_s_m = {n: F.large_slip_limit(F.exact_derived(n)["S/N"]) for n in F.DISTRIBUTIONS}
    how = _how(lim_s - F.mu)
    gap = F.large_slip_limit(d["S/N"] - F.mu * sp.erf(F.r))
    out.append(["2.58", bool(how) and all(v == F.mu for v in lim_s_m.values()) and gap == 0,
                f"r → ∞ (r ≫ γ) limit of the derived (2.46): µ ({how}); lim (S/N − µ erf(r)) = {gap}. Thesis claim "
                f"'S/N nearly equals µ at large slip' checked for every Y: limits {lim_s_m}. The '= µ erf(r)' is "
                "the all-sliding form (2.54), to which (2.46) tends, not its large-r expansion.", lim_s])
    lim_q = F.large_slip_limit(d["Q/N"])
    how = _how(lim_q - F.limit_published("2.59")["approx"])
    others = {n: _how(F.large_slip_limit(F.exact_derived(n)["Q/N"]) - F.limit_published(eq)["approx"])
              for n, eq in (("maxwellian", "B.4"), ("weibull", "B.8"))}
    out.append(["2.59", bool(how),
                f"r → ∞ limit of the derived (2.47): ½[µµ̄0(1+β0) − (1−e)] ({how}); the printed (2.47) has the same "
                f"limit. Large-slip limits of the derived (2.49), (2.51) versus (B.4), (B.8): {others}.", lim_q])
    return out


@lru_cache(maxsize=None)
def _report() -> tuple:
    rows = _collisions() + _integrands() + _exact()
    rows += [_entry(*x) for x in _limits()]
    rows += [_entry(*x) for x in _small_large()]
    order = [f"2.{k}" for k in range(38, 60)] + [f"B.{k}" for k in range(1, 9)]
    rows.sort(key=lambda d: order.index(d["equation"]))
    return tuple(rows)


def report() -> list[dict]:
    """One dict per equation 2.38-2.59 and B.1-B.8: equation, status ("agrees"/"differs"), detail,
    derived (copies: the derivation is cached)."""
    return [dict(d) for d in _report()]

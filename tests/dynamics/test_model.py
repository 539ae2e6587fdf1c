"""The linear model against independent references: classical 4×4 forms, a published airplane, rotations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import linalg

from app.dynamics import (
    Aerodynamics,
    DimensionalDerivatives,
    FlightCondition,
    MassProperties,
    ModelError,
    ReferenceGeometry,
    ReferenceMotion,
    analyse,
    build_model,
    build_model_dimensional,
)
from app.dynamics.axes import body_to_stability, stability_to_body
from app.dynamics.model import LATERAL, LONGITUDINAL, rotate_inertia
from tests.helpers import cases
from tests.helpers.models import RICH, RICH_COEFS, navion_parts, sorted_roots

G = 9.80665

def _classical(mass: MassProperties, geo: ReferenceGeometry, cond: FlightCondition, d: dict[str, float],
               c: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """Longitudinal [u, w, q, θ] and lateral [v, p, r, φ] 4×4 matrices in the textbook (Nelson/Etkin) form,
    level flight, stability axes, built from the dimensional derivatives of docs/conventions.md,
    Dimensional derivatives, not from the 8×8 code."""
    U, m = cond.V, mass.mass
    Q = 0.5 * cond.rho * U**2 * geo.S
    cbar, b = geo.c, geo.b
    g = lambda k: d.get(k, 0.0)  # noqa: E731
    CL, CD = c["CL"], c.get("CD", 0.0)
    Xu = -(g("CD_u") + 2 * CD) * Q / (m * U)
    Xw = -(g("CD_alpha") - CL) * Q / (m * U)
    Zu = -(g("CL_u") + 2 * CL) * Q / (m * U)
    Zw = -(g("CL_alpha") + CD) * Q / (m * U)
    Zwd = -g("CL_alphadot") * (cbar / (2 * U)) * Q / (m * U)
    Zq = -g("CL_q") * (cbar / (2 * U)) * Q / m
    Mu = g("Cm_u") * Q * cbar / (U * mass.Iy)
    Mw = g("Cm_alpha") * Q * cbar / (U * mass.Iy)
    Mwd = g("Cm_alphadot") * (cbar / (2 * U)) * Q * cbar / (U * mass.Iy)
    Mq = g("Cm_q") * (cbar / (2 * U)) * Q * cbar / mass.Iy
    k = 1.0 - Zwd
    lon = np.array([
        [Xu, Xw, 0.0, -G],
        [Zu / k, Zw / k, (U + Zq) / k, 0.0],
        [Mu + Mwd * Zu / k, Mw + Mwd * Zw / k, Mq + Mwd * (U + Zq) / k, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ])
    Yv = g("CY_beta") * Q / (m * U)
    Yp = g("CY_p") * (b / (2 * U)) * Q / m
    Yr = g("CY_r") * (b / (2 * U)) * Q / m
    Lrow = np.array([g("Cl_beta") / U, g("Cl_p") * b / (2 * U), g("Cl_r") * b / (2 * U)]) * Q * b  # [v, p, r]
    Nrow = np.array([g("Cn_beta") / U, g("Cn_p") * b / (2 * U), g("Cn_r") * b / (2 * U)]) * Q * b
    J = np.array([[mass.Ix, -mass.Ixz], [-mass.Ixz, mass.Iz]])
    pr = np.linalg.solve(J, np.vstack([Lrow, Nrow]))  # ṗ, ṙ with inertia coupling
    lat = np.array([
        [Yv, Yp, Yr - U, G],
        [pr[0, 0], pr[0, 1], pr[0, 2], 0.0],
        [pr[1, 0], pr[1, 1], pr[1, 2], 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ])
    return lon, lat


@pytest.mark.parametrize("ixz_fraction", [0.0, 0.08])
def test_decoupled_model_equals_classical_quartics(ixz_fraction: float) -> None:
    mass, geo, cond = navion_parts()
    mass = MassProperties(mass.mass, mass.Ix, mass.Iy, mass.Iz, ixz_fraction * mass.Ix)
    model = build_model(mass, geo, cond, ReferenceMotion(0.0), Aerodynamics(RICH, RICH_COEFS, "stability"))
    lon, lat = _classical(mass, geo, cond, RICH, RICH_COEFS)
    ours = sorted_roots(np.linalg.eigvals(model.A))
    ref = sorted_roots(np.concatenate([np.linalg.eigvals(lon), np.linalg.eigvals(lat)]))
    assert np.allclose(ours, ref, rtol=1e-9, atol=1e-12)
    result = analyse(model)
    assert result.decoupled
    quart = {q.block: q for q in result.quartics}
    for block, mat in (("longitudinal", lon), ("lateral", lat)):
        poly = np.poly(mat).real
        q = quart[block]
        assert np.allclose([q.A, q.B, q.C, q.D, q.E], poly, rtol=1e-9, atol=1e-12)
        assert q.routh_discriminant == pytest.approx(poly[1] * poly[2] * poly[3] - poly[3] ** 2 - poly[1] ** 2 * poly[4])


def _check_published(result_modes: list, tol: float = 0.01) -> None:
    by_name = {m.name: m for m in result_modes}
    assert set(by_name) == set(cases.NAVION_PUBLISHED)
    for name, lam in cases.NAVION_PUBLISHED.items():
        mode = by_name[name]
        wn, zeta = abs(lam), -lam.real / abs(lam)
        assert mode.wn == pytest.approx(wn, rel=tol), name
        assert mode.zeta == pytest.approx(zeta, rel=tol), name


def test_navion_dimensional_form_reproduces_published_modes() -> None:
    mass, _, cond = navion_parts()
    model = build_model_dimensional(mass, cond, ReferenceMotion(0.0), DimensionalDerivatives(cases.navion_dimensional_si()))
    _check_published(list(analyse(model).modes))


def test_navion_nondimensional_form_reproduces_published_modes() -> None:
    mass, geo, cond = navion_parts()
    derivs, coefs = cases.navion_nondimensional()
    model = build_model(mass, geo, cond, ReferenceMotion(0.0), Aerodynamics(derivs, coefs, "stability"))
    _check_published(list(analyse(model).modes))


def test_primed_dimensional_derivatives_apply_ixz_once() -> None:
    mass, _, cond = navion_parts()
    mass = MassProperties(mass.mass, mass.Ix, mass.Iy, mass.Iz, 0.1 * mass.Ix)
    dim = cases.navion_dimensional_si()
    unprimed = build_model_dimensional(mass, cond, ReferenceMotion(0.0), DimensionalDerivatives(dim))
    k = 1.0 - mass.Ixz**2 / (mass.Ix * mass.Iz)
    primed = dict(dim)
    for x in ("beta", "p", "r"):  # docs/conventions.md, Dimensional derivatives: L' = (L + Ixz/Ix N)/k, N' = (N + Ixz/Iz L)/k
        L, N = dim[f"L{x}"], dim[f"N{x}"]
        primed[f"L{x}"] = (L + mass.Ixz / mass.Ix * N) / k
        primed[f"N{x}"] = (N + mass.Ixz / mass.Iz * L) / k
    model = build_model_dimensional(mass, cond, ReferenceMotion(0.0), DimensionalDerivatives(primed, primed=True))
    assert np.allclose(sorted_roots(np.linalg.eigvals(model.A)), sorted_roots(np.linalg.eigvals(unprimed.A)), rtol=1e-9)


def _rotate_by_hand(d: dict[str, float], a: float) -> dict[str, float]:
    """Stability → body for the lateral set, written out term by term (Etkin & Reid ch. 4 relations)."""
    c, s = math.cos(a), math.sin(a)
    out = dict(d)
    out["Cl_beta"] = d["Cl_beta"] * c - d["Cn_beta"] * s
    out["Cn_beta"] = d["Cl_beta"] * s + d["Cn_beta"] * c
    out["Cl_p"] = d["Cl_p"] * c * c - (d["Cl_r"] + d["Cn_p"]) * s * c + d["Cn_r"] * s * s
    out["Cl_r"] = d["Cl_r"] * c * c - (d["Cn_r"] - d["Cl_p"]) * s * c - d["Cn_p"] * s * s
    out["Cn_p"] = d["Cn_p"] * c * c - (d["Cn_r"] - d["Cl_p"]) * s * c - d["Cl_r"] * s * s
    out["Cn_r"] = d["Cn_r"] * c * c + (d["Cl_r"] + d["Cn_p"]) * s * c + d["Cl_p"] * s * s
    out["CY_p"] = d["CY_p"] * c - d["CY_r"] * s
    out["CY_r"] = d["CY_p"] * s + d["CY_r"] * c
    return out


def test_axis_rotation_matches_hand_written_relations() -> None:
    a = math.radians(12.0)
    body = stability_to_body(RICH, a)
    ref = _rotate_by_hand(RICH, a)
    for name, value in ref.items():
        assert body[name] == pytest.approx(value, rel=1e-12, abs=1e-15), name
    back = body_to_stability(body, a)
    for name, value in RICH.items():
        assert back[name] == pytest.approx(value, rel=1e-12, abs=1e-15), name


def test_body_axis_model_equals_stability_axis_dimensional_model() -> None:
    """At α0 = 8°: the 8×8 body-axis build from stability-axis coefficients against the stability-axis
    build from Appendix B dimensional derivatives with the inertia rotated to stability axes."""
    mass, geo, cond = navion_parts()
    mass = MassProperties(mass.mass, mass.Ix, mass.Iy, mass.Iz, 0.05 * mass.Ix)
    alpha = 8.0
    motion = ReferenceMotion(alpha)
    body_model = build_model(mass, geo, cond, motion, Aerodynamics(RICH, RICH_COEFS, "stability"))
    ms = rotate_inertia(mass, math.radians(alpha))
    U, m = cond.V, mass.mass
    Q = 0.5 * cond.rho * U**2 * geo.S
    c, b = geo.c, geo.b
    d, CL, CD = RICH, RICH_COEFS["CL"], RICH_COEFS["CD"]
    dim = {
        "Xu": -(d["CD_u"] + 2 * CD) * Q / (m * U), "Xw": -(d["CD_alpha"] - CL) * Q / (m * U),
        "Zu": -(d["CL_u"] + 2 * CL) * Q / (m * U), "Zw": -(d["CL_alpha"] + CD) * Q / (m * U),
        "Zwdot": -d["CL_alphadot"] * (c / (2 * U)) * Q / (m * U), "Zq": -d["CL_q"] * (c / (2 * U)) * Q / m,
        "Mu": d["Cm_u"] * Q * c / (U * ms.Iy), "Mw": d["Cm_alpha"] * Q * c / (U * ms.Iy),
        "Mwdot": d["Cm_alphadot"] * (c / (2 * U)) * Q * c / (U * ms.Iy), "Mq": d["Cm_q"] * (c / (2 * U)) * Q * c / ms.Iy,
        "Yv": d["CY_beta"] * Q / (m * U), "Yp": d["CY_p"] * (b / (2 * U)) * Q / m, "Yr": d["CY_r"] * (b / (2 * U)) * Q / m,
        "Lbeta": d["Cl_beta"] * Q * b / ms.Ix, "Lp": d["Cl_p"] * (b / (2 * U)) * Q * b / ms.Ix,
        "Lr": d["Cl_r"] * (b / (2 * U)) * Q * b / ms.Ix,
        "Nbeta": d["Cn_beta"] * Q * b / ms.Iz, "Np": d["Cn_p"] * (b / (2 * U)) * Q * b / ms.Iz,
        "Nr": d["Cn_r"] * (b / (2 * U)) * Q * b / ms.Iz,
    }
    stab_model = build_model_dimensional(mass, cond, motion, DimensionalDerivatives(dim))
    assert np.allclose(sorted_roots(np.linalg.eigvals(body_model.A)), sorted_roots(np.linalg.eigvals(stab_model.A)), rtol=1e-9)


def test_implicit_alphadot_terms_solved_not_dropped() -> None:
    """E⁻¹F against the generalised eigenproblem F v = λ E v, with large α̇ and β̇ derivatives present."""
    mass, geo, cond = navion_parts()
    d = dict(RICH, CL_alphadot=3.0, Cm_alphadot=-9.0, CY_betadot=0.4, Cn_betadot=-0.2, Cl_betadot=0.1, Cm_betadot=0.3)
    model = build_model(mass, geo, cond, ReferenceMotion(5.0), Aerodynamics(d, RICH_COEFS, "stability"))
    assert not np.allclose(model.E, np.diag(np.diag(model.E)))
    gen = linalg.eigvals(model.F, model.E)
    assert np.allclose(sorted_roots(np.linalg.eigvals(model.A)), sorted_roots(gen), rtol=1e-9)


def test_turn_reference_rates_follow_seed_003() -> None:
    """n = 2: the flight path is banked 60° (AEDC missile sensitivity's arccos(1/n)); the body axes, 6° above the velocity,
    have the Euler bank tanΦ0 = tan60°/cos6° and the turn is coordinated (no side force needed)."""
    mass, geo, cond = navion_parts()
    model = build_model(mass, geo, cond, ReferenceMotion(6.0, load_factor=2.0), Aerodynamics(RICH, {}, "stability"))
    t = model.trim
    assert math.tan(t.phi) == pytest.approx(math.tan(math.radians(60.0)) / math.cos(math.radians(6.0)))
    assert t.turn_rate == pytest.approx(G * math.tan(math.radians(60.0)) / cond.V)
    # coordinated: the side-force equation balances with CY0 = 0, m(R0 U0 − P0 W0) = m g cosΘ0 sinΦ0
    assert pytest.approx(G * math.cos(t.theta) * math.sin(t.phi), rel=1e-12) == t.R0 * t.U0 - t.P0 * t.W0
    omega_body = math.sqrt(t.P0**2 + t.Q0**2 + t.R0**2)
    assert omega_body == pytest.approx(t.turn_rate)
    # level turn: the velocity vector is horizontal, sinγ = cosα sinΘ − sinα cosΘ cosΦ = 0
    a = math.radians(6.0)
    assert math.cos(a) * math.sin(t.theta) - math.sin(a) * math.cos(t.theta) * math.cos(t.phi) == pytest.approx(0.0, abs=1e-12)
    # inertial coupling makes the turn's model coupled
    assert not analyse(model).decoupled
    # trim lift from n·m·g when CL is not given
    assert pytest.approx(2.0 * mass.mass * G / (0.5 * cond.rho * cond.V**2 * geo.S)) == t.CL


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"load_factor": 0.5}, "motion.load_factor"), ({"gamma_deg": 5.0, "load_factor": 2.0}, "motion.gamma_deg"),
     ({"alpha_deg": 95.0}, "motion.alpha_deg")],
)
def test_impossible_reference_motions_are_refused(kwargs: dict[str, float], field: str) -> None:
    mass, geo, cond = navion_parts()
    args = {"alpha_deg": 2.0, **kwargs}
    with pytest.raises(ModelError) as err:
        build_model(mass, geo, cond, ReferenceMotion(**args), Aerodynamics(RICH, RICH_COEFS))
    assert err.value.field == field


def test_missing_derivatives_are_listed_and_unknown_names_not_used() -> None:
    mass, geo, cond = navion_parts()
    model = build_model(mass, geo, cond, ReferenceMotion(0.0),
                        Aerodynamics({"CL_alpha": 4.4, "Cm_q": -9.9, "Cm_alpha-k2*Cm_qdot": -0.5}, {"CL": 0.4}))
    assert "Cm_alpha" in model.assumed_zero and "CD" in model.assumed_zero
    assert "CL_alpha" not in model.assumed_zero
    assert model.not_used == ("Cm_alpha-k2*Cm_qdot",)


def test_blocks_split_exactly_without_cross_coupling() -> None:
    mass, geo, cond = navion_parts()
    model = build_model(mass, geo, cond, ReferenceMotion(4.0), Aerodynamics(RICH, RICH_COEFS, "stability"))
    assert np.all(model.A[np.ix_(LONGITUDINAL, LATERAL)] == 0.0)
    assert np.all(model.A[np.ix_(LATERAL, LONGITUDINAL)] == 0.0)
    coupled = build_model(mass, geo, cond, ReferenceMotion(4.0), Aerodynamics(dict(RICH, Cm_p=0.2), RICH_COEFS, "stability"))
    assert np.abs(coupled.A[np.ix_(LONGITUDINAL, LATERAL)]).max() > 0.0

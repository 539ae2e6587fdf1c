"""One aircraft, one answer: every input form of the modes request gives the same eigenvalues, and the linear
model equals an independent linearisation of the nonlinear rigid-body equations (``tests/helpers/rigid_body``).

The forms: non-dimensional derivatives in stability and in body axes; dimensional derivatives in stability and
in body axes, primed and unprimed, SI and US. Each is derived here from one random physical aircraft (its
stability-axis non-dimensional set) by the test's own rotation and by complex-step differentiation of the
nonlinear aerodynamic loads, never by the product's code, and all of them go through the public request
(``app.analysis.service.modes``, the notebook entry point that the API and the CLI call).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

from app.analysis.service import modes
from app.dynamics import Aerodynamics, FlightCondition, MassProperties, ReferenceGeometry, ReferenceMotion, build_model
from tests.helpers.rigid_body import (
    LENGTH_POWER,
    Aero,
    Airframe,
    RigidBody,
    dimensional,
    stability_to_body_nd,
    steady_motion,
)

FT = 0.3048
SLUG = 14.59390294
EIG_REL = 1e-9  # eigenvalues of every form equal to 1e-9 relative
ABS_ULPS = 100  # ...or, for a root near zero, within this many ulps of the spectral radius
A_REL = 1e-6  # state matrix against the nonlinear linearisation


def _match_error(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |λa − λb| / |λa| over the best one-to-one pairing of two spectra. A root near zero (a spiral or
    phugoid that is zero but for rounding) is measured against a floor instead: the larger of a millionth of the
    spectral radius ρ and the size at which EIG_REL of it is ABS_ULPS units in the last place of ρ. No eigenvalue
    solver places a root closer than a few ulps of ‖A‖ times its condition number (Golub & Van Loan, Matrix
    Computations, 4th ed., §7.2.2), so a relative error of a root that small means nothing. (Against the floor of
    1e-6 ρ alone, one run found a root 1.1e-9 of that floor from its twin: about 5 ulps of ρ.)"""
    cost = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(cost)
    rho = float(np.max(np.abs(a)))
    floor = max(1e-6 * rho, ABS_ULPS * float(np.finfo(float).eps) * rho / EIG_REL)
    return float(max(cost[i, j] / max(abs(a[i]), floor) for i, j in zip(rows, cols, strict=True)))


def _eig(out: Any) -> np.ndarray:
    return np.array([complex(z.re, z.im) for z in out.eigenvalues])


def _inline_nd(frame: Airframe, V: float, rho: float, motion: dict[str, float], derivs: dict[str, float],
               coefs: dict[str, float], axes: str) -> dict[str, Any]:
    return {"inline": {
        "mass": {"mass": frame.mass, "Ix": frame.Ix, "Iy": frame.Iy, "Iz": frame.Iz, "Ixz": frame.Ixz},
        "reference": {"S": frame.S, "b": frame.b, "c": frame.c},
        "condition": {"V": V, "rho": rho}, "motion": motion, "axes": axes,
        "coefficients": coefs, "derivatives": derivs, "allow_missing": True}}


def _inline_dim(frame: Airframe, V: float, rho: float, motion: dict[str, float], dim: dict[str, float], axes: str,
                primed: bool, us: bool) -> dict[str, Any]:
    m, ix, iy, iz, ixz = frame.mass, frame.Ix, frame.Iy, frame.Iz, frame.Ixz
    if us:  # the request carries the same physical numbers in slug, ft, s
        inertia = SLUG * FT**2
        m, ix, iy, iz, ixz = m / SLUG, ix / inertia, iy / inertia, iz / inertia, ixz / inertia
        V, rho = V / FT, rho / (SLUG / FT**3)
        dim = {k: v / FT ** LENGTH_POWER.get(k, 0) for k, v in dim.items()}
    return {"inline": {
        "units": "us" if us else "si", "mass": {"mass": m, "Ix": ix, "Iy": iy, "Iz": iz, "Ixz": ixz},
        "condition": {"V": V, "rho": rho}, "motion": motion, "axes": axes,
        "dimensional": {**dim, "primed": primed}, "allow_missing": True}}


@st.composite
def aircraft(draw: st.DrawFn) -> dict[str, Any]:
    """A physically valid rigid aircraft: positive inertias with Ixz² < Ix·Iz, a speed and density, a reference
    motion (level, climb or level turn) at α0 in [−5°, 25°], and a stability-axis derivative set of the usual
    signs and sizes (no β̇ terms: dimensional sets have no v̇ derivatives)."""
    span = draw(st.floats(1.0, 60.0))
    mass = draw(st.floats(50.0, 3e5))
    kx, ky = (draw(st.floats(0.1, 0.4)) * span for _ in range(2))
    Ix, Iy, Iz = mass * kx**2, mass * ky**2, mass * (kx**2 + ky**2) * draw(st.floats(0.7, 1.1))
    Ixz = draw(st.floats(-0.3, 0.3)) * math.sqrt(Ix * Iz)
    frame = Airframe(mass, Ix, Iy, Iz, Ixz, S=span**2 / draw(st.floats(3.0, 10.0)), b=span,
                     c=span / draw(st.floats(3.0, 10.0)))
    V = draw(st.floats(40.0, 300.0))
    rho = draw(st.floats(0.3, 1.225))
    kind = draw(st.sampled_from(["level", "climb", "turn"]))
    motion = {"alpha_deg": draw(st.floats(-5.0, 25.0)), "gamma_deg": 0.0, "load_factor": 1.0}
    if kind == "climb":
        motion["gamma_deg"] = draw(st.floats(-10.0, 15.0))
    elif kind == "turn":
        motion["load_factor"] = draw(st.floats(1.2, 5.0))

    def f(lo: float, hi: float) -> float:
        return draw(st.floats(lo, hi))

    derivs = {
        "CL_alpha": f(2.0, 6.0), "CD_alpha": f(0.0, 1.0), "Cm_alpha": f(-2.0, -0.1), "CL_q": f(0.0, 8.0),
        "Cm_q": f(-30.0, -2.0), "CL_alphadot": f(0.0, 3.0), "Cm_alphadot": f(-10.0, 0.0), "CL_u": f(-0.2, 0.2),
        "CD_u": f(-0.05, 0.05), "Cm_u": f(-0.05, 0.05), "CY_beta": f(-1.5, -0.1), "Cl_beta": f(-0.3, -0.01),
        "Cn_beta": f(0.01, 0.3), "CY_p": f(-0.3, 0.3), "Cl_p": f(-0.8, -0.2), "Cn_p": f(-0.2, 0.1),
        "CY_r": f(0.0, 0.8), "Cl_r": f(0.0, 0.4), "Cn_r": f(-0.5, -0.05),
    }
    qS = 0.5 * rho * V**2 * frame.S
    coefs = {"CL": motion["load_factor"] * mass * 9.80665 * math.cos(math.radians(motion["gamma_deg"])) / qS,
             "CD": f(0.02, 0.1), "Cm": f(-0.02, 0.02), "Cl": f(-0.01, 0.01), "Cn": f(-0.01, 0.01)}
    return {"frame": frame, "V": V, "rho": rho, "motion": motion, "derivs": derivs, "coefs": coefs}


def _forms(a: dict[str, Any]) -> dict[str, dict[str, Any]]:
    frame, V, rho, motion = a["frame"], a["V"], a["rho"], a["motion"]
    derivs, coefs = a["derivs"], a["coefs"]
    alpha0 = math.radians(motion["alpha_deg"])
    body_nd = stability_to_body_nd({**derivs, "Cl": coefs["Cl"], "Cn": coefs["Cn"]}, alpha0)
    body_coefs = {**coefs, "Cl": body_nd.pop("Cl"), "Cn": body_nd.pop("Cn")}
    ref = steady_motion(V, rho, motion["alpha_deg"], motion["gamma_deg"], motion["load_factor"])
    aero = Aero(derivs, coefs)
    forms = {"nd-stability": _inline_nd(frame, V, rho, motion, derivs, coefs, "stability"),
             "nd-body": _inline_nd(frame, V, rho, motion, body_nd, body_coefs, "body")}
    for axes in ("stability", "body"):
        for primed in (False, True):
            dim, _ = dimensional(frame, ref, aero, axes, primed)
            for us in (False, True):
                forms[f"dim-{axes}-{'primed' if primed else 'plain'}-{'us' if us else 'si'}"] = _inline_dim(
                    frame, V, rho, motion, dim, axes, primed, us)
    return forms


WORST: dict[str, float] = {}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(aircraft())
def test_every_form_of_one_aircraft_gives_the_same_eigenvalues(a: dict[str, Any]) -> None:
    forms = _forms(a)
    reference = _eig(modes(forms["nd-stability"]))
    for name, body in forms.items():
        err = _match_error(reference, _eig(modes(body)))
        WORST[name] = max(WORST.get(name, 0.0), err)
        assert err <= EIG_REL, (name, err, a["motion"])


def _independent_A(frame: Airframe, V: float, rho: float, motion: dict[str, float], derivs: dict[str, float],
                   coefs: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    ref = steady_motion(V, rho, motion["alpha_deg"], motion.get("gamma_deg", 0.0), motion.get("load_factor", 1.0))
    A_ref = RigidBody(frame, ref, Aero(derivs, coefs)).linearise()
    model = build_model(MassProperties(frame.mass, frame.Ix, frame.Iy, frame.Iz, frame.Ixz),
                        ReferenceGeometry(frame.S, frame.b, frame.c), FlightCondition(V, rho),
                        ReferenceMotion(motion["alpha_deg"], motion.get("gamma_deg", 0.0), motion.get("load_factor", 1.0)),
                        Aerodynamics(derivs, coefs, "stability"))
    return np.asarray(model.A), A_ref


def _assert_A_equal(A: np.ndarray, A_ref: np.ndarray) -> float:
    """Entry by entry within A_REL of the entry, with a floor of A_REL times the largest entry of its row (the
    units of a row differ: m/s², rad/s²)."""
    floor = np.max(np.abs(A_ref), axis=1, keepdims=True)
    rel = np.abs(A - A_ref) / np.maximum(np.abs(A_ref), floor)
    assert float(rel.max()) <= A_REL, (float(rel.max()), np.unravel_index(int(rel.argmax()), rel.shape))
    return float(rel.max())


def test_missile_in_a_10g_turn_at_25_degrees_matches_the_nonlinear_linearisation() -> None:
    """A slender finned missile (AEDC missile sensitivity's bank-to-turn airframe, tests/helpers/cases.py) pulling 10 g at
    α0 = 25°, with cross-coupling rate derivatives and non-zero reference moments."""
    from tests.helpers import cases

    m = cases.BTT_MASS
    ref = cases.BTT_REF
    frame = Airframe(m["mass"], m["Ix"], m["Iy"], m["Iz"], 0.0, ref["S"], ref["b"], ref["c"])
    V, rho = 400.0, 0.9
    derivs = {**cases.BTT_TABLE1A, "CL_alpha": 25.0, "CD_alpha": 2.0, "Cm_alpha": -8.0, "CY_beta": -22.0,
              "Cn_beta": 9.0, "Cl_beta": -0.5, "CL_alphadot": 3.0, "Cm_alphadot": -40.0, "Cm_p": 2.0, "Cl_q": -1.5,
              "Cn_q": 3.0, "CL_u": 0.4, "Cm_u": -0.3}
    qS = 0.5 * rho * V**2 * frame.S
    coefs = {"CL": 10 * frame.mass * 9.80665 / qS, "CD": 1.2, "Cm": 0.05, "Cl": 0.01, "Cn": -0.02, "CY": 0.0}
    A, A_ref = _independent_A(frame, V, rho, {"alpha_deg": 25.0, "load_factor": 10.0}, derivs, coefs)
    _assert_A_equal(A, A_ref)


def test_light_aircraft_in_a_3g_turn_matches_the_nonlinear_linearisation() -> None:
    """The Navion of Nelson (tests/helpers/cases.py) with Ixz, in a 3 g level turn at α0 = 8°."""
    from tests.helpers import cases

    derivs, coefs = cases.navion_nondimensional()
    derivs = {**derivs, "CL_q": 3.9, "CL_alphadot": 1.7, "CY_r": 0.2, "CY_p": -0.05, "Cm_u": 0.01}
    m, ref = cases.NAVION_MASS, cases.NAVION_REF
    frame = Airframe(m["mass"], m["Ix"], m["Iy"], m["Iz"], 0.12 * math.sqrt(m["Ix"] * m["Iz"]), ref["S"], ref["b"], ref["c"])
    V, rho = cases.NAVION_V * 1.2, cases.NAVION_RHO
    qS = 0.5 * rho * V**2 * frame.S
    coefs = {**coefs, "CL": 3 * frame.mass * 9.80665 / qS, "Cm": 0.01, "Cn": 0.002, "Cl": -0.001}
    A, A_ref = _independent_A(frame, V, rho, {"alpha_deg": 8.0, "load_factor": 3.0}, derivs, coefs)
    _assert_A_equal(A, A_ref)


@pytest.mark.parametrize("motion", [{"alpha_deg": 12.0}, {"alpha_deg": -4.0, "gamma_deg": 10.0},
                                    {"alpha_deg": 20.0, "load_factor": 4.0}])
def test_a_random_looking_set_matches_in_level_flight_climb_and_turn(motion: dict[str, float]) -> None:
    frame = Airframe(9000.0, 2.0e4, 6.0e4, 7.5e4, 3.0e3, 27.9, 11.6, 2.6)
    derivs = {"CL_alpha": 4.8, "CD_alpha": 0.4, "Cm_alpha": -0.9, "CL_q": 5.0, "Cm_q": -14.0, "CL_alphadot": 1.2,
              "Cm_alphadot": -5.0, "CY_beta": -0.9, "Cl_beta": -0.11, "Cn_beta": 0.12, "Cl_p": -0.45, "Cn_p": -0.05,
              "Cl_r": 0.15, "Cn_r": -0.2, "CY_r": 0.3, "CD_u": 0.02, "CL_u": 0.05}
    V, rho = 150.0, 0.7
    qS = 0.5 * rho * V**2 * frame.S
    n, gam = motion.get("load_factor", 1.0), motion.get("gamma_deg", 0.0)
    coefs = {"CL": n * frame.mass * 9.80665 * math.cos(math.radians(gam)) / qS, "CD": 0.04, "Cm": 0.0}
    A, A_ref = _independent_A(frame, V, rho, motion, derivs, coefs)
    _assert_A_equal(A, A_ref)

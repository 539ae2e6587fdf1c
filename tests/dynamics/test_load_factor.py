"""n/α from the model: q̄SC_Lα/W and −VZ_w/g against their closed forms, the body-axis Z_w against a rotation of
the model's own force Jacobian, and the reasons given where there is no n/α."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.dynamics import DimensionalDerivatives, FlightCondition, MassProperties, ReferenceMotion, build_model_dimensional
from app.dynamics.load_factor import from_heave_damping, from_lift_slope
from tests.helpers import cases


def test_lift_slope_closed_form_for_the_navion() -> None:
    """Nelson's Navion at sea level, 176 ft/s: q̄ = ½ρV², W = 2750 lb, S = 184 ft², C_Lα 4.44 per rad."""
    qbar = 0.5 * cases.NAVION_RHO * cases.NAVION_V**2
    weight = cases.NAVION_MASS["mass"] * 9.80665
    got = from_lift_slope(qbar, cases.NAVION_REF["S"], weight, {"CL_alpha": 4.44, "Cm_alpha": -0.683})
    # the same figure in US units: 0.5·0.002377·176²·184·4.44/2750
    assert got.value == pytest.approx(0.5 * 0.002377 * 176**2 * 184 * 4.44 / 2750, rel=1e-3)
    assert got.value == pytest.approx(10.94, abs=0.01) and "C_Lα = 4.44" in got.basis


def test_the_body_axis_normal_force_slopes_stand_in_for_c_l_alpha() -> None:
    assert from_lift_slope(1000.0, 2.0, 400.0, {"CN_alpha": 3.0}).value == pytest.approx(15.0)
    got = from_lift_slope(1000.0, 2.0, 400.0, {"CZ_alpha": -3.0})
    assert got.value == pytest.approx(15.0) and "−C_Zα" in got.basis
    assert from_lift_slope(1000.0, 2.0, 400.0, {"CL_alpha": 2.0, "CZ_alpha": -3.0}).value == pytest.approx(10.0)


def test_no_slope_or_a_negative_one_is_no_n_alpha_and_says_why() -> None:
    got = from_lift_slope(1000.0, 2.0, 400.0, {"Cm_alpha": -1.0})
    assert got.value is None and "no C_Lα" in got.basis
    got = from_lift_slope(1000.0, 2.0, 400.0, {"CL_alpha": -0.5})
    assert got.value is None and "not a positive load factor" in got.basis
    got = from_heave_damping(50.0, 9.81, {"Mw": -0.05}, "stability", 0.0)
    assert got.value is None and "no Z_w" in got.basis
    assert from_heave_damping(50.0, 9.81, {"Zw": 0.3}, "stability", 0.0).value is None


def test_heave_damping_closed_form_for_the_navion() -> None:
    """Nelson's Z_w = −2.02 1/s at 176 ft/s: n/α = 176·2.02/32.174 = 11.05 g/rad, = V/(gT_θ2)."""
    got = from_heave_damping(176.0, 32.174, cases.NAVION_DIM_US, "stability", 0.0)
    assert got.value == pytest.approx(176.0 * 2.02 / 32.174) and "V/(gT_θ2)" in got.basis


def test_body_axis_heave_damping_is_rotated_as_the_model_rotates_its_forces() -> None:
    """Z_w in stability axes from the model's own body-axis F (per unit mass): Rᵀ·F·R on the (u, w) block."""
    dim = {"Xu": -0.00276, "Xw": 0.0389, "Zu": -0.065, "Zw": -0.317, "Mw": -0.00105, "Mq": -0.339}
    alpha0 = math.radians(4.6)
    model = build_model_dimensional(MassProperties(1000.0, 1.0, 2.0, 3.0), FlightCondition(236.0, 0.3),
                                    ReferenceMotion(4.6), DimensionalDerivatives(dim, axes="body"))
    force = model.F[np.ix_([0, 2], [0, 2])] / 1000.0  # [[X_u, X_w], [Z_u, Z_w]] in body axes
    c, s = math.cos(alpha0), math.sin(alpha0)
    r = np.array([[c, -s], [s, c]])  # stability → body components of a vector in the x-z plane
    zw_stability = float((r.T @ force @ r)[1, 1])
    got = from_heave_damping(236.0, 9.80665, dim, "body", alpha0)
    assert got.value == pytest.approx(-236.0 * zw_stability / 9.80665, rel=1e-12)
    assert got.value != pytest.approx(-236.0 * dim["Zw"] / 9.80665, rel=1e-3)  # the rotation matters here

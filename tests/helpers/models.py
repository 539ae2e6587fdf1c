"""Models the tests share: the Nelson Navion as dynamics-core objects and as an inline API body, a rich
airplane-like derivative set, and eigenvalues sorted for comparison."""

from __future__ import annotations

from typing import Any

import numpy as np

from app.dynamics import FlightCondition, MassProperties, ReferenceGeometry
from tests.helpers import cases

# A rich, airplane-like derivative set (per rad) used where the published case has too few terms.
RICH = {
    "CL_alpha": 5.1, "CD_alpha": 0.28, "Cm_alpha": -0.9, "CL_u": 0.05, "CD_u": 0.02, "Cm_u": -0.01,
    "CL_alphadot": 1.6, "Cm_alphadot": -5.2, "CL_q": 4.1, "Cm_q": -14.0,
    "CY_beta": -0.6, "Cl_beta": -0.08, "Cn_beta": 0.09, "CY_p": -0.05, "CY_r": 0.3,
    "Cl_p": -0.45, "Cl_r": 0.12, "Cn_p": -0.04, "Cn_r": -0.16,
}
RICH_COEFS = {"CL": 0.45, "CD": 0.04}


def navion_parts() -> tuple[MassProperties, ReferenceGeometry, FlightCondition]:
    return (MassProperties(**cases.NAVION_MASS), ReferenceGeometry(**cases.NAVION_REF),
            FlightCondition(V=cases.NAVION_V, rho=cases.NAVION_RHO))


def sorted_roots(values: np.ndarray) -> np.ndarray:
    return np.array(sorted(np.asarray(values, dtype=complex), key=lambda z: (round(z.real, 9), z.imag)))


def navion_inline_nd() -> dict[str, Any]:
    derivs, coefs = cases.navion_nondimensional()
    return {"inline": {
        "units": "si", "mass": dict(cases.NAVION_MASS), "reference": dict(cases.NAVION_REF),
        "condition": {"V": cases.NAVION_V, "rho": cases.NAVION_RHO},
        "motion": {"alpha_deg": 0.0, "gamma_deg": 0, "load_factor": 1}, "axes": "stability",
        "coefficients": coefs, "derivatives": derivs}, "criteria": {"vehicle_class": "I", "category": "B"}}

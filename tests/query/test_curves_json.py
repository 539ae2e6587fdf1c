"""The JSON curve answer is serialised from plain data, not from the response models: it must be the very bytes
the models would give (field order, floats, nulls, near misses), on both engines."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.query.curves import CurveQuery, curves, curves_cached

CASES: list[dict[str, Any]] = [
    {"configuration": "btt-missile", "coefficients": ("Cm_q",), "mach": 0.8},
    {"configuration": "btt-missile", "coefficients": ("Cm_q", "Cn_r", "CL"), "mach": 0.8, "units": "per_deg"},
    {"configuration": "btt-missile", "coefficients": ("Cl_p", "Cn_r"), "mach": 0.8, "axes": "body"},
    {"configuration": "btt-missile", "coefficients": ("Cm_q",), "mach": None, "alpha_deg": 5.8, "x": "mach"},
    {"configuration": "btt-missile", "coefficients": ("Cm_q",), "mach": 0.81},  # nothing: the near misses
    {"configuration": "saccon", "coefficients": ("Cl_p", "Cn_p", "Cl_r", "Cn_r"), "mach": 0.2, "axes": "stability"},
    {"configuration": "saccon", "coefficients": ("Cl_p", "Cn_r"), "mach": 0.2, "sources": ("seed001-saccon-fluent",)},
]


@pytest.mark.parametrize("case", CASES, ids=range(len(CASES)))
def test_json_curve_is_the_models_own_serialisation(seeded: Any, client: TestClient, case: dict[str, Any]) -> None:
    base = {"configuration": "saccon", "source": "seed001-saccon-fluent", "beta_deg": 0.0, "axes": "body"}
    rows = [{**base, "coefficient": c, "mach": 0.2, "alpha_deg": a, "value": v, "uncertainty": 0.01}
            for a in (0.0, 8.0) for c, v in (("Cl_p", -0.4), ("Cn_r", -0.15), ("Cl_r", 0.12))]
    assert client.post("/api/v1/derivatives", json={"values": rows}).status_code == 201
    from app.db import read_session_scope

    q = CurveQuery(**{"beta_deg": 0.0, "alpha_deg": None, "offset": (None, None, None), "sources": None, **case})
    with read_session_scope() as db:
        expected = curves(db, q).model_dump_json().encode()
    with read_session_scope() as db:
        got = curves_cached(db, q, "json")
    assert got == expected
    assert b'"points"' in got or b'"nearest":[{' in got  # every case answers something to compare

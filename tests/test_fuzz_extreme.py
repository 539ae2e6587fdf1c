"""Fuzzing with the shapes a schema fuzzer does not try: floats at the ends of the double range and subnormals in
every number of a valid analysis body, long lists, deep objects, chunked bodies, and every form field of the
reduction endpoint. Zero 5xx: each answer is a 2xx, or a 4xx in the one error envelope."""

from __future__ import annotations

import copy
import json
import os
from collections.abc import Iterator
from typing import Any

from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.helpers.models import navion_inline_nd

EXTREME = st.sampled_from([1e308, -1e308, 1.7976931348623157e308, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-320,
                           0.0, -0.0, 1e-300, 1e300, 4.9e-324, 123456789012345.0]) | st.floats(allow_nan=False,
                                                                                              allow_infinity=False)
EXAMPLES = int(os.environ.get("STABDB_FUZZ_EXAMPLES", "12")) * 8  # as tests/test_fuzz.py, for a bounded CI time
ENDPOINTS = ["modes", "root-locus", "sensitivity", "uncertainty", "response", "report"]


def _paths(obj: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    """Every path to a number in a JSON object."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, (*prefix, i))
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield prefix


def _set(obj: Any, path: tuple[Any, ...], value: Any) -> None:
    for p in path[:-1]:
        obj = obj[p]
    obj[path[-1]] = value


def _deep(depth: int) -> Any:
    out: Any = 1.0
    for _ in range(depth):
        out = {"a": out}
    return out


def _check(r: Any) -> None:
    assert r.status_code < 500, r.text[:500]
    if r.status_code >= 400:
        body = r.json()
        assert set(body) == {"error"} and {"code", "message", "details"} <= set(body["error"]), body


BASE = navion_inline_nd()
NUMBER_PATHS = list(_paths(BASE))


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
@given(endpoint=st.sampled_from(ENDPOINTS), path=st.sampled_from(NUMBER_PATHS), value=EXTREME,
       extra=st.sampled_from(["none", "steps", "range", "samples", "duration", "long", "deep", "sigma"]))
def test_extreme_numbers_in_every_field_never_500(client: TestClient, endpoint: str, path: tuple[Any, ...],
                                                  value: float, extra: str) -> None:
    body = copy.deepcopy(BASE)
    _set(body, path, value)
    if endpoint in ("root-locus", "report"):
        body["derivative"] = "Cm_q"
    if extra == "steps":
        body["steps"] = 10_000 if endpoint in ("root-locus", "report") else 3
    elif extra == "range":
        body["range"] = [-abs(value) or -1.0, abs(value) or 1.0]
    elif extra == "samples":
        body["samples"] = 5_000
    elif extra == "duration":
        body.update(duration=3600, dt=value if value > 0 else 1e-5)
    elif extra == "long":
        body["derivatives"] = ["Cm_q"] * 5000
    elif extra == "deep":
        body["inline"]["coefficients"] = _deep(200)
    elif extra == "sigma":
        body["uncertainties"] = {"Cm_q": value}
    _check(client.post(f"/api/v1/analysis/{endpoint}", content=json.dumps(body),
                       headers={"content-type": "application/json"}))


def test_deeply_nested_and_long_json_bodies_are_refused_cleanly(client: TestClient) -> None:
    for body in ("[" * 100_000 + "]" * 100_000, '{"inline": ' + '{"a": ' * 5000 + "1" + "}" * 5001,
                 json.dumps({**BASE, "derivatives": ["Cm_q"] * 200_000})):
        _check(client.post("/api/v1/analysis/root-locus", content=body, headers={"content-type": "application/json"}))


def test_chunked_json_body_over_the_limit_is_413(client: TestClient) -> None:
    def chunks() -> Iterator[bytes]:
        yield b'{"inline": {"derivatives": {'
        for i in range(100_000):
            yield f'"x{i}": 1.0,'.encode() * 4

    r = client.post("/api/v1/analysis/modes", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413 and "STABDB_MAX_JSON_MB" in r.json()["error"]["message"]


FORM_FIELDS = ["alpha0_deg", "beta0_deg", "mach", "velocity", "reduced_frequency", "amplitude_deg", "frequency_hz",
               "transient_s", "reynolds", "trim", "store", "angle_units", "primary_axis", "configuration", "source"]
TEXT = st.sampled_from(["nan", "inf", "-inf", "1e308", "-1e308", "5e-324", "1e-400", "-0", "0", "1e999", "", " ", "x",
                        "true", "0x10", "1_000", "\u00a0", "９", "1" * 500]) | st.text(max_size=20)


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
@given(field=st.sampled_from(FORM_FIELDS), value=TEXT, meta=st.booleans())
def test_every_reduction_form_field_never_500(seeded: Any, client: TestClient, field: str, value: str,
                                              meta: bool) -> None:
    run = "time,theta,Cm\n" + "".join(f"{i / 100},{(i % 10) / 10},{i / 1000}\n" for i in range(200))
    if meta:  # the same value as a per-run line of a zip member's header
        run = f"# {field} = {value}\n" + run
    form = {"configuration": "saccon", "primary_axis": "pitch", "alpha0_deg": "0", "mach": "0.147", "velocity": "50"}
    if not meta:
        form[field] = value
    _check(client.post("/api/v1/reduction/oscillation", data=form, files={"file": ("run.csv", run.encode())}))

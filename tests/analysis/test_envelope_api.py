"""POST /api/v1/analysis/envelope on both engines: every condition equals the POST /modes answer at that condition
(to 1e-12), on the stored Mach × α grid, on stored derivatives and on coefficient tables, and on Mach × altitude
with the trim solved; a condition /modes refuses is listed with that refusal; the budget and bad inputs."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope
from tests.helpers.settings import settings_from

ENVELOPE = "/api/v1/analysis/envelope"
MODES = "/api/v1/analysis/modes"
IV_A = {"vehicle_class": "IV", "category": "A"}
MODE_NUMBERS = ("wn", "zeta", "period", "t_half", "t_double", "cycles_to_half", "time_constant")


def _close(a: float | None, b: float | None) -> bool:
    return (a is None and b is None) or (a is not None and b is not None and abs(a - b) <= 1e-12 * max(1.0, abs(b)))


def _modes_body(env: dict[str, Any], c: dict[str, Any]) -> dict[str, Any]:
    """The modes request a client would send for one condition of the envelope, written out here by hand."""
    stored = {k: env[k] for k in ("configuration", "sources", "extrapolate", "allow_missing") if k in env}
    motion: dict[str, Any] = {} if env.get("grid") == "mach_altitude" else {"alpha_deg": c["alpha_deg"]}
    stored.update(condition={"mach": c["mach"], "altitude": c["altitude"]}, motion=motion)
    return {"stored": stored, "criteria": env["criteria"]}


def _assert_equal_to_modes(client: TestClient, env: dict[str, Any], answer: dict[str, Any]) -> int:
    """Each condition against its own POST /modes; the number of conditions analysed."""
    analysed = 0
    for c in answer["conditions"]:
        r = client.post(MODES, json=_modes_body(env, c))
        if not c["analysed"]:
            assert c["error"] == assert_envelope(r, 422)["message"]
            continue
        analysed += 1
        assert r.status_code == 200, r.text
        one = r.json()
        assert [m["name"] for m in c["modes"]] == [m["name"] for m in one["modes"]]
        for got, want in zip(c["modes"], one["modes"], strict=True):
            assert all(_close(got[k], want[k]) for k in MODE_NUMBERS), (got, want)
            assert _close(got["eigenvalue"]["re"], want["eigenvalue"]["re"])
            assert _close(got["eigenvalue"]["im"], want["eigenvalue"]["im"])
            assert got["warnings"] == want["warnings"] and got["stable"] == want["stable"]
        assert len(c["verdicts"]) == len(one["criteria"])
        for got, want in zip(c["verdicts"], one["criteria"], strict=True):
            assert (got["criterion"], got["mode"], got["quantity"], got["level"], got["passed"], got["sentence"]) == (
                want["criterion"], want["mode"], want["quantity"], want["level"], want["passed"], want["sentence"])
            assert _close(got["value"], want["value"])
        assert _close(c["alpha_deg"], one["trim"]["alpha_deg"]) and _close(c["V"], one["trim"]["V"])
        assert c["warnings"] == one["warnings"] and c["assumed_zero"] == one["assumed_zero"]
        assert c["derived"] == [f"{u['name']} derived: {u['note']}" for u in one["derivatives_used"]
                                if u["kind"] == "derived"]
    return analysed


def test_the_stored_grid_equals_the_modes_at_each_condition(seeded: Any, client: TestClient) -> None:
    env = {"configuration": "navion", "altitude": 609.6, "criteria": {"vehicle_class": "I", "category": "B"}}
    r = client.post(ENVELOPE, json=env)
    assert r.status_code == 200, r.text
    answer = r.json()
    # seed_data/SOURCES.md: the Navion's DATCOM run, one Mach and nine α
    assert answer["grid"] == "mach_alpha" and answer["mach"] == [0.158] and answer["altitude"] == [609.6]
    assert answer["alpha_deg"] == pytest.approx([-2, 0, 1, 2, 4, 8, 12, 16, 20])
    assert [(c["mach"], c["alpha_deg"]) for c in answer["conditions"]] == [
        (m, a) for m in answer["mach"] for a in answer["alpha_deg"]]  # Mach-major
    assert _assert_equal_to_modes(client, env, answer) == 7
    # past the stall DATCOM gives no C_mα: /modes refuses those two, and the envelope says so
    assert [c["alpha_deg"] for c in answer["conditions"] if not c["analysed"]] == [16.0, 20.0]
    assert answer["warnings"] == ["2 of 9 conditions could not be analysed (each one's 'error' says why)"]
    maps = {(m["mode"], m["quantity"]) for m in answer["maps"]}
    assert {("short_period", "zeta"), ("dutch_roll", "zeta"), ("roll", "time_constant"), ("phugoid", "zeta")} <= maps
    assert all(m["criterion"].startswith("MIL-F-8785C") for m in answer["maps"])  # the one-cycle rule has no level


def test_coefficient_tables_give_derived_slopes_at_each_condition(seeded: Any, client: TestClient) -> None:
    env = {"configuration": "f-16", "altitude": 3048.0, "mach": [0.5, 0.3], "alpha_deg": [10.0, 5.0, 5.0],
           "criteria": IV_A}
    r = client.post(ENVELOPE, json=env)
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["mach"] == [0.3, 0.5] and answer["alpha_deg"] == [5.0, 10.0]  # sorted, without repeats
    assert _assert_equal_to_modes(client, env, answer) == 4
    assert all(any(d.startswith("CL_alpha derived: ") for d in c["derived"]) for c in answer["conditions"])


def test_mach_altitude_solves_the_trim_at_each_condition(seeded: Any, client: TestClient) -> None:
    env = {"configuration": "btt-missile", "grid": "mach_altitude", "mach": [0.8, 1.1], "altitudes": [6000.0, 3048.0],
           "criteria": IV_A}
    r = client.post(ENVELOPE, json=env)
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["alpha_deg"] == [] and answer["altitude"] == [3048.0, 6000.0]
    assert _assert_equal_to_modes(client, env, answer) == 2
    at = {(c["mach"], c["altitude"]): c for c in answer["conditions"]}
    assert at[(0.8, 3048.0)]["alpha_deg"] == pytest.approx(1.5, abs=0.05)  # as the modes test's trim
    assert at[(0.8, 6000.0)]["alpha_deg"] > at[(0.8, 3048.0)]["alpha_deg"]  # thinner air, more α
    assert "trim α" in at[(0.8, 3048.0)]["warnings"][0]
    assert not at[(1.1, 3048.0)]["analysed"] and at[(1.1, 3048.0)]["alpha_deg"] is None


def test_the_budget_is_named_beyond_it(seeded: Any, client: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    env = {"configuration": "btt-missile", "altitude": 3048.0, "criteria": IV_A}
    with settings_from(monkeypatch, STABDB_ANALYSIS_MAX_POINTS="1000"):
        err = assert_envelope(client.post(ENVELOPE, json=env), 422)  # 3 Mach × 30 α = 90 conditions, over 20
    assert "STABDB_ANALYSIS_MAX_POINTS" in err["message"] and "90 conditions" in err["message"]
    assert "at most 20 conditions" in err["message"] and err["details"][0]["field"] == "grid"
    many = {**env, "mach": [0.8 + i / 100 for i in range(20)], "alpha_deg": [i / 10 for i in range(21)]}
    err = assert_envelope(client.post(ENVELOPE, json=many), 422)  # 420 conditions, over the default 20,000 points
    assert "420 conditions" in err["message"] and "20000" in err["message"]


@pytest.mark.parametrize(("change", "status", "field"), [
    ({"configuration": "no-such"}, 404, None),
    ({"mass_case": "nope"}, 404, "stored.mass_case"),
    ({"sources": ["nope"]}, 404, "sources"),
    ({"configuration": "seneca-ii"}, 422, "stored.mass_case"),  # no mass case: refused once, not at each condition
    ({"altitude": None}, 422, ""),
    ({"grid": "mach_altitude"}, 422, ""),
    ({"mach": [0.8, -1.0]}, 422, "mach.1"),
    ({"alpha_deg": [95.0]}, 422, "alpha_deg.0"),
    ({"criteria": None}, 422, "criteria"),
    ({"stored": {}}, 422, "stored"),
])
def test_bad_requests_name_the_field(seeded: Any, client: TestClient, change: dict[str, Any], status: int,
                                     field: str | None) -> None:
    env = {"configuration": "btt-missile", "altitude": 3048.0, "mach": [0.8], "alpha_deg": [1.5], "criteria": IV_A}
    env.update(change)
    err = assert_envelope(client.post(ENVELOPE, json={k: v for k, v in env.items() if v is not None}), status)
    if field:
        assert any((d.get("field") or "").startswith(field) for d in err["details"]), err


def test_python_function_gives_the_same_answer(seeded: Any, client: TestClient) -> None:
    from app.analysis.envelope import envelope

    env = {"configuration": "navion", "altitude": 609.6, "mach": [0.158], "alpha_deg": [0.0, 2.0],
           "criteria": {"vehicle_class": "I", "category": "B"}}
    assert envelope(env).model_dump(mode="json") == client.post(ENVELOPE, json=env).json()

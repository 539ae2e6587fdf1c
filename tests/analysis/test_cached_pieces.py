"""The pieces an analysis keeps between requests (a lookup's α-sweeps per Mach and β, the coefficient tables slopes
are taken from: app/derivatives/sweeps.py, app/analysis/derived.py) are never used after a write: each is filed
under the store version, which every write bumps. Checked against closed forms of the stored tables, on SQLite and
PostgreSQL; and the swept lookup against the lookup that reads the bracketing values by query."""

from __future__ import annotations

import math
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app import read_cache
from app.analysis.derived import RAD
from app.db import read_session_scope
from app.derivatives.lookup import Condition, lookup, resolve_sources
from app.derivatives.sweeps import lookup_swept
from app.dynamics.inputs import MODEL_DERIVATIVES

CM, CX, CZ = (0.05, -0.012, -0.0004), (-0.03, 0.001, 0.00015), (-0.2, -0.08, 0.0002)  # C(α) = c0 + c1·α + c2·α²


def _q(c: tuple[float, float, float], x: float) -> float:
    return c[0] + c[1] * x + c[2] * x * x


def _dq(c: tuple[float, float, float], x: float) -> float:  # [per deg]
    return c[1] + 2 * c[2] * x


def _cfg(client: TestClient, slug: str) -> None:
    cfg = {"slug": slug, "name": slug, "vehicle_kind": "aircraft", "s_ref": 16.0, "b_ref": 10.0, "c_ref": 1.6,
           "mass_cases": [{"name": "m", "mass": 1000.0, "ix": 1500.0, "iy": 3000.0, "iz": 4000.0, "ixz": 0.0}]}
    assert client.post("/api/v1/configurations", json=cfg).status_code == 201
    assert client.post("/api/v1/sources", json={"slug": f"{slug}-src", "kind": "measured", "name": "t"}).status_code == 201


def _ingest(client: TestClient, text: str) -> dict[str, Any]:
    r = client.post("/api/v1/ingest", files={"file": ("t.csv", text.encode())})
    assert r.status_code == 201, r.text
    return r.json()  # type: ignore[no-any-return]


def _tables(slug: str) -> str:
    """C_m, C_X, C_Z tabulated every 5° of α (quadratics), and rate and lateral derivatives stored as such."""
    lines = ["configuration,source,coefficient,mach,alpha_deg,beta_deg,value,axes"]
    for a in range(-10, 21, 5):
        lines += [f"{slug},{slug}-src,{name},0.2,{a},0,{_q(c, a)!r},body" for name, c in (("Cm", CM), ("CX", CX), ("CZ", CZ))]
        lines += [f"{slug},{slug}-src,{name},0.2,{a},0,{v},stability" for name, v in (
            ("Cm_q", -12.0), ("Cl_p", -0.45), ("Cn_r", -0.1), ("Cl_beta", -0.08), ("Cn_beta", 0.1), ("CY_beta", -0.5))]
    return "\n".join(lines) + "\n"


def _used(client: TestClient, slug: str, alpha: float) -> dict[str, dict[str, Any]]:
    r = client.post("/api/v1/analysis/modes", json={"stored": {
        "configuration": slug, "condition": {"mach": 0.2, "altitude": 1000.0}, "motion": {"alpha_deg": alpha},
        "allow_missing": True}})
    assert r.status_code == 200, r.text
    return {u["name"]: u for u in r.json()["derivatives_used"]}


def test_a_write_is_seen_by_the_next_analysis_at_the_same_mach(seeded: Engine, client: TestClient) -> None:
    _cfg(client, "cached")
    _ingest(client, _tables("cached"))
    first = _used(client, "cached", 1.0)
    assert first["Cm_alpha"]["value"] == pytest.approx(_dq(CM, 2.5) * RAD, rel=1e-9)  # the slope over [0, 5]
    assert first["Cm_q"]["value"] == pytest.approx(-12.0, rel=1e-12)
    hits = read_cache.result_cache().hits
    _used(client, "cached", 2.0)  # another α at the same Mach: the sweeps and tables come from the cache
    assert read_cache.result_cache().hits >= hits + 2
    # a new breakpoint at α = 2.5 in the C_m table and the stored C_m_q
    cm_new, cmq_new = _q(CM, 2.5) + 0.01, -20.0
    batch = _ingest(client, "configuration,source,coefficient,mach,alpha_deg,beta_deg,value,axes\n"
                            f"cached,cached-src,Cm,0.2,2.5,0,{cm_new!r},body\n"
                            f"cached,cached-src,Cm_q,0.2,2.5,0,{cmq_new},stability\n")["batch"]
    after = _used(client, "cached", 1.0)
    assert after["Cm_alpha"]["value"] == pytest.approx((cm_new - _q(CM, 0.0)) / 2.5 * RAD, rel=1e-12)
    assert after["Cm_q"]["value"] == pytest.approx(-12.0 + (1.0 / 2.5) * (cmq_new + 12.0), rel=1e-12)
    assert client.delete(f"/api/v1/ingest/{batch}").status_code == 200
    again = _used(client, "cached", 1.0)  # rolled back: what was kept while the point was stored is not used
    assert again["Cm_alpha"]["value"] == first["Cm_alpha"]["value"]
    assert again["Cm_q"]["value"] == pytest.approx(-12.0, rel=1e-12)


@pytest.mark.parametrize("nearest", [False, True])
def test_the_swept_lookup_answers_as_the_lookup_by_query(seeded: Engine, nearest: bool) -> None:
    """Every α of the stored grid, between its breakpoints and outside it: the same values, the same points with
    the same weights, the same refusals."""
    with read_session_scope() as db:
        from app.configurations.service import configuration_view

        cid = configuration_view(db, "btt-missile").id
        sources = resolve_sources(db, None)
        names = [*MODEL_DERIVATIVES, "CL", "CD"]
        for alpha in (-30.0, 0.0, 3.0, 4.4, 19.9, 45.0):
            for mach in (0.8, 9.0):
                cond = Condition(mach, alpha, 0.0, None)
                read_cache.result_cache().clear()
                want = lookup(db, cid, names, sources, cond, nearest)
                read_cache.result_cache().clear()
                got = lookup_swept(db, cid, names, sources, cond, nearest)
                assert got.not_covered == want.not_covered
                assert got.found.keys() == want.found.keys()
                for name, f in want.found.items():
                    g = got.found[name]
                    assert (g.source.slug, g.axes, g.result.extrapolated) == (f.source.slug, f.axes, f.result.extrapolated)
                    assert g.result.value == f.result.value or math.isclose(g.result.value, f.result.value, rel_tol=1e-15)
                    assert sorted((p.ref["id"], w) for p, w in g.result.used) == sorted(  # type: ignore[index]
                        (p.ref["id"], w) for p, w in f.result.used)  # type: ignore[index]

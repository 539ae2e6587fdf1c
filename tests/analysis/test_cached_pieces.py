"""The pieces an analysis keeps between requests (a lookup's α-sweeps per Mach and β, the coefficient tables slopes
are taken from: app/derivatives/sweeps.py, app/analysis/derived.py) are never used after a write: each is filed
under the store version, which every write bumps. Checked against closed forms of the stored tables, on SQLite and
PostgreSQL; and the swept lookup against the lookup that reads the bracketing values by query."""

from __future__ import annotations

import math

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app import read_cache
from app.analysis.derived import RAD
from app.db import read_session_scope
from app.derivatives.lookup import Condition, lookup, resolve_sources
from app.derivatives.sweeps import lookup_swept
from app.dynamics.inputs import MODEL_DERIVATIVES
from tests.analysis.test_derived import CM, _cfg, _dq, _ingest, _q, _tables, _used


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

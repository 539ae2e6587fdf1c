"""The result cache never serves an answer after the data it came from changed: every write bumps the version."""

from __future__ import annotations

from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app import read_cache, store_version

Q = {"configuration": "btt-missile", "coefficient": "Cm_q", "mach": 0.8}
CSV = b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nbtt-missile,seed003-btt-datcom,Cm_q,0.8,12,0,-7.5\n"


def _points(client: TestClient) -> list[tuple[float, float]]:
    r = client.get("/api/v1/curves", params=Q)
    assert r.status_code == 200
    return [(p["alpha_deg"], p["value"]) for s in r.json()["series"] for p in s["points"]]


def test_every_write_invalidates_cached_curves(seeded: Engine, client: TestClient) -> None:
    cache = read_cache.result_cache()
    first = _points(client)
    hits = cache.hits
    assert _points(client) == first and cache.hits == hits + 1  # served from the cache
    r = client.post("/api/v1/ingest", files={"file": ("n.csv", CSV)})
    assert r.status_code == 201
    after = _points(client)
    assert (12.0, -7.5) in after and (12.0, -7.5) not in first
    client.delete(f"/api/v1/ingest/{r.json()['batch']}")
    assert _points(client) == first  # rolled back: the cached answer with the value is not served
    name = client.get("/api/v1/curves", params=Q).json()["series"][0]["source"]
    assert client.patch(f"/api/v1/sources/{name}", json={"name": "renamed"}).status_code == 200
    v = store_version.current
    with seeded.connect() as c:
        from sqlalchemy.orm import Session

        before = v(Session(bind=c))
    assert client.patch("/api/v1/configurations/btt-missile", json={"description": "x"}).status_code == 200
    with seeded.connect() as c:
        from sqlalchemy.orm import Session

        assert v(Session(bind=c))[1] == before[1] + 1


def test_interpolation_is_cached_and_invalidated(seeded: Engine, client: TestClient) -> None:
    q = {"configuration": "btt-missile", "coefficient": "Cm_q", "mach": 0.8, "alpha_deg": 12, "sources": "seed003-btt-datcom"}
    a = client.get("/api/v1/values/interpolate", params=q)
    assert client.get("/api/v1/values/interpolate", params=q).json() == a.json()
    r = client.post("/api/v1/ingest", files={"file": ("n.csv", CSV)})
    assert r.status_code == 201
    b = client.get("/api/v1/values/interpolate", params=q)
    assert a.status_code == 200 and b.status_code == 200
    assert b.json()["value"] == -7.5 != a.json()["value"]  # the new stored point at α = 12, not the cached answer


def test_disabled_cache_stores_nothing() -> None:
    c = read_cache.ResultCache(0)
    c.put("k", (1, 1), b"x")
    assert c.get("k", (1, 1)) is None
    lru = read_cache.ResultCache(2)
    for k in "abc":
        lru.put(k, (1, 1), k)
    assert lru.get("a", (1, 1)) is None and lru.get("c", (1, 1)) == "c" and lru.get("c", (1, 2)) is None

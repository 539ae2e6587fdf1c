"""Assertions and small helpers the tests share: the error envelope, value counts, hand-written values,
waiting for a server."""

from __future__ import annotations

from typing import Any

from sqlalchemy import Connection, Engine, text


def insert_values(conn: Connection, rows: list[dict[str, Any]]) -> list[int]:
    """Values written by hand (not by an ingest), each in its series as the ingest would put it; their ids."""
    import threading

    from sqlalchemy import insert

    from app.derivatives.models import DerivativeValue
    from app.ingest.series import SeriesIds

    series = SeriesIds(conn, threading.Lock(), defer=False).for_rows(rows)
    return [int(conn.execute(insert(DerivativeValue).values(**row, series_id=sid).returning(DerivativeValue.id))
                .scalar_one()) for row, sid in zip(rows, series, strict=True)]


def count_values(engine: Engine) -> int:
    with engine.connect() as conn:
        return int(conn.execute(text("SELECT count(*) FROM derivative_value")).scalar_one())


def values_of(engine: Engine, source: str) -> dict[tuple[str, float, float, float], float]:
    """Every stored value of one source (by slug), keyed by (coefficient, Mach, α, β)."""
    with engine.connect() as conn:
        rows = conn.execute(text("SELECT v.coefficient, v.mach, v.alpha_deg, v.beta_deg, v.value FROM derivative_value v "
                                 "JOIN source s ON s.id = v.source_id WHERE s.slug = :slug"), {"slug": source}).all()
    return {(r.coefficient, r.mach, r.alpha_deg, r.beta_deg): r.value for r in rows}


def assert_envelope(resp: object, status: int) -> dict:  # type: ignore[type-arg]
    from httpx import Response

    assert isinstance(resp, Response)
    assert resp.status_code == status, resp.text
    body = resp.json()
    assert set(body) == {"error"}, body
    err = body["error"]
    assert isinstance(err["code"], str) and err["code"]
    assert isinstance(err["message"], str) and err["message"]
    assert isinstance(err["details"], list)
    assert err["request_id"] == resp.headers["x-request-id"], (err, resp.headers)  # the one id of app/observability.py
    return err  # type: ignore[no-any-return]


def wait_ready(base: str, path: str = "/readyz", tries: int = 300) -> None:
    """Poll a just-started server until ``path`` answers 200 (about 30 s at most)."""
    import time

    import httpx

    for _ in range(tries):
        try:
            if httpx.get(f"{base}{path}", timeout=1).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise RuntimeError(f"{base}{path} did not answer")

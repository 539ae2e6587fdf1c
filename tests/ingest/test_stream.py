"""`POST /api/v1/ingest/stream` (app/ingest/process.py ``ingest_body``, app/ingest/arriving.py): a file sent as the
request body is ingested while it arrives, against a real server on both engines. The same report as the multipart
upload; a body over the limit, a client that goes away and a refused header leave nothing written and no spool
file behind."""

from __future__ import annotations

import hashlib
import socket
import time
from collections.abc import Iterator
from urllib.parse import urlparse

import httpx
import pytest

from tests.helpers.api import assert_envelope
from tests.helpers.server import Server, serve_param, spool_files

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
ROUTE = "/api/v1/ingest/stream"


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    with serve_param(request, tmp_path_factory, "stream") as s:
        yield s


def _csv(mach: float, n: int) -> bytes:
    return (HEAD + "".join(f"saccon,seed001-saccon-fluent,Cm_q,{mach},{a % 1000 / 10},{a // 1000},{-a / 1000}\n"
                           for a in range(n))).encode()


def _slowly(data: bytes, piece: int = 64 * 1024, pause: float = 0.01) -> Iterator[bytes]:
    """The body in pieces with pauses: the ingest reads ahead of what has arrived and must wait for the rest."""
    for i in range(0, len(data), piece):
        time.sleep(pause)
        yield data[i:i + piece]


def _post(server: Server, body: bytes | Iterator[bytes], key: str | None = "writer", **params: str) -> httpx.Response:
    headers = {"Content-Type": "text/csv"} | ({"Authorization": f"Bearer {server.key}"} if key else {})
    return httpx.post(server.base + ROUTE, content=body, params=params, headers=headers, timeout=120)


def _stored(server: Server, mach: float, betas: int = 1) -> int:
    """Points stored at ``mach`` on the curves of β = 0, 1, … ``betas`` - 1 [deg]."""
    total = 0
    for beta in range(betas):
        answer = httpx.get(f"{server.base}/api/v1/curves", params={
            "configuration": "saccon", "coefficient": "Cm_q", "source": "seed001-saccon-fluent", "mach": mach,
            "beta_deg": beta}).json()
        total += sum(len(s["points"]) for s in answer.get("series", []))
    return total


def _batches(server: Server) -> list[int]:
    return [b["id"] for b in httpx.get(server.base + "/api/v1/ingest").json()]


def _spool_empty(server: Server, wait: float = 20.0) -> bool:
    deadline = time.monotonic() + wait
    while time.monotonic() < deadline:
        if not spool_files(server.spool):
            return True
        time.sleep(0.05)
    return False


def test_a_body_sent_slowly_is_ingested_as_it_arrives(server: Server) -> None:
    data = _csv(0.31, 20_000)  # ~1 MB in 64 KiB pieces: the ingest reaches the end of what has come many times
    r = _post(server, _slowly(data), file_name="slow.csv")
    assert r.status_code == 201, r.text[:500]
    report = r.json()
    sha = hashlib.sha256(data).hexdigest()
    assert (report["status"], report["inserted"], report["file_name"], report["sha256"]) == \
        ("committed", 20_000, "slow.csv", sha)
    assert _stored(server, 0.31, betas=20) == 20_000
    batch = httpx.get(f"{server.base}/api/v1/ingest/{report['batch']}").json()
    assert batch["sha256"] == sha and batch["rows_inserted"] == 20_000
    again = _post(server, data, file_name="again.csv")  # the hash is known only at the end, then checked
    assert again.status_code == 200 and again.json()["status"] == "already_ingested"
    assert again.json()["batch"] == report["batch"] and again.json()["sha256"] == sha
    assert _stored(server, 0.31, betas=21) == 20_000 and _batches(server)[0] == report["batch"]
    assert _spool_empty(server)


def test_a_file_uploaded_once_by_multipart_is_already_ingested_by_stream(server: Server) -> None:
    data = _csv(0.32, 10)
    first = httpx.post(server.base + "/api/v1/ingest", files={"file": ("m.csv", data, "text/csv")},
                       headers={"Authorization": f"Bearer {server.key}"}, timeout=60)
    assert first.status_code == 201, first.text
    again = _post(server, data)
    assert again.json()["status"] == "already_ingested" and again.json()["batch"] == first.json()["batch"]


def test_rejections_name_the_line_and_write_nothing(server: Server) -> None:
    before = _batches(server)
    bad = _csv(0.33, 5000) + b"saccon,seed001-saccon-fluent,Cm_q,0.33,1.0,77,oops\n"
    r = _post(server, _slowly(bad, pause=0.001))
    report = assert_envelope(r, 422)["report"]
    assert report["status"] == "rejected" and report["sha256"] == hashlib.sha256(bad).hexdigest()
    assert (report["errors"][0]["line"], report["errors"][0]["column"], report["errors"][0]["value"]) == \
        (5002, "value", "oops")
    # the same row twice: the direct write hits the unique index and the ingest re-reads the file from its start
    twice = _csv(0.33, 3000) + b"saccon,seed001-saccon-fluent,Cm_q,0.33,0.1,0,-0.5\n"
    report = assert_envelope(_post(server, _slowly(twice, pause=0.001)), 422)["report"]
    assert report["error_count"] >= 1 and "duplicate" in report["errors"][0]["message"].lower(), report["errors"]
    assert report["sha256"] == hashlib.sha256(twice).hexdigest()
    # a header without beta_deg is refused on the first block; the rest of the body is only hashed
    header_bad = b"configuration,source,coefficient,mach,alpha_deg,value\n" + b"saccon,x,Cm_q,0.33,1,2\n" * 50_000
    report = assert_envelope(_post(server, _slowly(header_bad, pause=0.001)), 422)["report"]
    assert report["sha256"] == hashlib.sha256(header_bad).hexdigest()
    assert [(e["line"], e["column"]) for e in report["errors"]] == [(1, "beta_deg")], report["errors"]
    assert _stored(server, 0.33, betas=6) == 0 and _batches(server) == before
    assert _spool_empty(server)


def test_dry_run_and_parquet(server: Server) -> None:
    import io

    import pyarrow as pa
    import pyarrow.parquet as pq

    r = _post(server, _slowly(_csv(0.34, 3000)), dry_run="true")
    assert r.status_code == 200 and r.json()["status"] == "dry_run" and r.json()["inserted"] == 3000
    assert _stored(server, 0.34, betas=3) == 0
    buf = io.BytesIO()
    pq.write_table(pa.table({"configuration": ["saccon"] * 3, "source": ["seed001-saccon-fluent"] * 3,
                             "coefficient": ["Cm_q"] * 3, "mach": [0.34] * 3, "alpha_deg": [1.0, 2.0, 3.0],
                             "beta_deg": [0.0] * 3, "value": [-1.0, -2.0, -3.0]}), buf)
    # Parquet is read from its footer: the reader waits for the end of the body, then reads it like a file
    r = httpx.post(server.base + ROUTE, content=_slowly(buf.getvalue(), piece=256), params={"file_name": "p.parquet"},
                   headers={"Content-Type": "application/vnd.apache.parquet",
                            "Authorization": f"Bearer {server.key}"}, timeout=60)
    assert r.status_code == 201, r.text
    assert r.json()["inserted"] == 3 and _stored(server, 0.34) == 3


def test_refusals_before_the_body(server: Server) -> None:
    err = assert_envelope(_post(server, _csv(0.35, 3), key=None), 401)
    assert "key" in err["message"].lower()
    r = httpx.post(server.base + ROUTE, content=_csv(0.35, 3), timeout=30,
                   headers={"Content-Type": "application/json", "Authorization": f"Bearer {server.key}"})
    err = assert_envelope(r, 415)
    assert err["details"][0]["field"] == "Content-Type" and err["details"][0]["value"] == "application/json"
    err = assert_envelope(_post(server, _csv(0.35, 3), units="per_furlong"), 422)
    assert any(d.get("loc", [None])[-1] == "units" or d.get("field") == "units" for d in err["details"]), err
    assert _stored(server, 0.35) == 0


def test_a_client_that_goes_away_leaves_nothing(server: Server) -> None:
    """Half a body, then the connection closes: the ingest reading behind it is abandoned and rolled back."""
    before = _batches(server)
    data = _csv(0.36, 40_000)
    u = urlparse(server.base)
    with socket.create_connection((u.hostname, u.port)) as sock:
        sock.sendall((f"POST {ROUTE}?file_name=gone.csv HTTP/1.1\r\nHost: {u.hostname}\r\n"
                      f"Content-Type: text/csv\r\nAuthorization: Bearer {server.key}\r\n"
                      f"Content-Length: {len(data)}\r\n\r\n").encode())
        sock.sendall(data[:len(data) // 2])
        time.sleep(0.5)  # the ingest has started on what came
    assert _spool_empty(server), "the abandoned upload's spool file is still there"
    assert _batches(server) == before and _stored(server, 0.36) == 0
    r = _post(server, _csv(0.36, 10))  # the ingest process is free again
    assert r.status_code == 201 and r.json()["inserted"] == 10


def test_the_openapi_schema_documents_the_body(server: Server) -> None:
    op = httpx.get(server.base + "/openapi.json").json()["paths"][ROUTE]["post"]
    content = op["requestBody"]["content"]
    assert {"text/csv", "application/octet-stream", "application/vnd.apache.parquet"} <= set(content)
    assert {p["name"] for p in op["parameters"]} >= {"file_name", "on_conflict", "units", "dry_run"}
    assert op["responses"]["201"]["content"]["application/json"]["schema"]["$ref"].endswith("IngestReportOut")


def test_no_spool_file_outlives_its_request(server: Server) -> None:
    assert _spool_empty(server)

"""A hostile client against a real server process (`stabdb serve`, STABDB_WRITE_AUTH=required), on both engines.

One test per thing seen: huge analysis requests, a zip bomb, chunked uploads with and without a key, blank-line
floods, finite extremes, nan and inf, misleading messages, HEAD, and a replace that changes nothing. Each is
refused for the right reason, without the server reading what it should not and with its memory growing by at
most 300 MB. How fast each answer comes is measured in bench/hostile_bench.py, not asserted here (the machines
are shared); the one time bound below only tells linear from quadratic, with a margin of more than 20×.
"""

from __future__ import annotations

import io
import json
import math
import time
import zipfile
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.helpers.db import PG_URL
from tests.helpers.models import navion_inline_nd
from tests.helpers.server import Server, chunked_post, serve

MB = 1024 * 1024
MEMORY = 300 * MB
MULTIPART_START = (b'--xx\r\nContent-Disposition: form-data; name="file"; filename="big.csv"\r\n'
                   b"Content-Type: text/csv\r\n\r\nconfiguration,source,coefficient,mach,alpha_deg,beta_deg,value\n")


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    if request.param == "postgres" and not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    with serve(request.param, tmp_path_factory.mktemp(f"hostile-{request.param}"), STABDB_MAX_UPLOAD_MB="5",
               STABDB_ANALYSIS_CONCURRENCY="1", STABDB_ANALYSIS_QUEUE="0") as s:
        yield s


def _envelope(r: httpx.Response, status: int) -> dict[str, Any]:
    assert r.status_code == status, r.text[:500]
    err = r.json()["error"]
    assert err["code"] and err["message"] and isinstance(err["details"], list)
    return err  # type: ignore[no-any-return]


# 1. huge analysis requests are refused before any work
def test_huge_locus_and_report_requests_are_refused_by_budget(server: Server) -> None:
    body = {**navion_inline_nd(), "derivatives": ["Cm_q"] * 50, "steps": 10000}
    for path in ("/api/v1/analysis/root-locus", "/api/v1/analysis/report"):
        with server.peak_rss() as mem:
            r = httpx.post(server.base + path, json=body, timeout=30)
        err = _envelope(r, 422)
        assert "derivatives" in json.dumps(err)  # at most 20 in a list
        assert mem[1] - mem[0] < MEMORY
    body = {**navion_inline_nd(), "derivatives": ["Cm_q"] * 10, "steps": 10000}
    err = _envelope(httpx.post(server.base + "/api/v1/analysis/root-locus", json=body, timeout=30), 422)
    assert "STABDB_ANALYSIS_MAX_POINTS" in err["message"] and "100000" in err["message"]


# 2. a zip bomb to the (keyless) reduction preview
def test_zip_bomb_to_the_reduction_preview_is_413_in_flat_memory(server: Server) -> None:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
        z.writestr("run.csv", b"time,theta,Cm\n" + b"0,0,0\n" * (256 * MB // 6))
    data = buf.getvalue()
    assert len(data) < 2 * MB
    form = {"configuration": "saccon", "primary_axis": "pitch", "alpha0_deg": "0", "mach": "0.147", "velocity": "50"}
    with server.peak_rss() as mem:
        r = httpx.post(server.base + "/api/v1/reduction/oscillation", data=form, files={"file": ("runs.zip", data)},
                       timeout=60)
    err = _envelope(r, 413)
    assert "STABDB_MAX_UNZIPPED_MB" in err["message"]
    assert mem[1] - mem[0] < MEMORY, (mem[1] - mem[0]) / MB


# 3. chunked uploads: no key means no body is read; with a key the limit holds as bytes arrive
def test_chunked_upload_without_a_key_is_401_before_the_body(server: Server) -> None:
    before = sum(f.stat().st_size for f in server.spool.rglob("*") if f.is_file())
    status, sent, _ = chunked_post(server.base, "/api/v1/ingest", {"Content-Type": "multipart/form-data; boundary=xx"},
                                3 * 1024 * MB, prefix=MULTIPART_START)
    assert status == 401 and sent < 64 * MB, (status, sent / MB)
    status, sent, _ = chunked_post(server.base, "/api/v1/ingest/stream", {"Content-Type": "text/csv"}, 3 * 1024 * MB)
    assert status == 401 and sent < 64 * MB, (status, sent / MB)
    after = sum(f.stat().st_size for f in server.spool.rglob("*") if f.is_file())
    assert after - before < MB


def test_chunked_bodies_over_the_limits_are_413_as_they_arrive(server: Server) -> None:
    auth = {"Authorization": f"Bearer {server.key}"}
    with server.peak_rss() as mem:
        status, sent, _ = chunked_post(server.base, "/api/v1/ingest",
                                    {**auth, "Content-Type": "multipart/form-data; boundary=xx"}, 3 * 1024 * MB,
                                    prefix=MULTIPART_START)
    assert status == 413 and sent < 64 * MB, (status, sent / MB)
    # the streamed ingest is parsing and writing these rows as they come: refused at the limit, nothing kept
    batches = httpx.get(server.base + "/api/v1/ingest").json()
    rows = b"".join(b"saccon,seed001-saccon-fluent,Cm_q,0.41,%d,0,-1.0\n" % a for a in range(1000))
    status, sent, _ = chunked_post(server.base, "/api/v1/ingest/stream", {**auth, "Content-Type": "text/csv"},
                                   3 * 1024 * MB, prefix=MULTIPART_START.split(b"\r\n\r\n")[1], block=rows)
    assert status == 413 and sent < 64 * MB, (status, sent / MB)
    assert httpx.get(server.base + "/api/v1/ingest").json() == batches
    for path in ("/api/v1/analysis/modes", "/api/v1/derivatives"):
        status, sent, _ = chunked_post(server.base, path, {**auth, "Content-Type": "application/json"}, 400 * MB)
        assert status == 413 and sent < 64 * MB, (path, status, sent / MB)
    assert mem[1] - mem[0] < MEMORY
    r = httpx.post(server.base + "/api/v1/analysis/modes", content=b"[" * (3 * MB),
                   headers={"content-type": "application/json"})
    assert "STABDB_MAX_JSON_MB" in _envelope(r, 413)["message"]


# 4. blank and comment lines before the header are linear
def test_blank_line_flood_before_the_header_is_linear(server: Server) -> None:
    """1.6 million blank and comment lines: about 2 s here; the quadratic reader took 46 s for 400,000 (so about
    12 minutes for these), which the 60 s request timeout tells apart."""
    rows = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nsaccon,seed001-saccon-fluent,Cm_q,0.2,1,0,-1\n"
    body = ("\n" * 1_400_000 + "# note\n" * 200_000 + rows).encode()
    r = httpx.post(server.base + "/api/v1/ingest", files={"file": ("flood.csv", body)}, data={"dry_run": "true"},
                   headers={"Authorization": f"Bearer {server.key}"}, timeout=60)
    assert r.status_code == 200, r.text[:300]
    assert r.json()["status"] == "dry_run" and r.json()["rows_total"] == 1


# 5. long lines do not make the ingest's memory grow with the file
def test_long_lines_keep_the_ingest_flat(tmp_path: Path) -> None:
    """100 MB of 60 KB lines: the reader cuts chunks at 4 MiB as well as at 16,384 rows, so the server tree grows
    by well under 300 MB (cut by rows alone the whole file was one chunk, about 4x its size in memory)."""
    line = ("saccon,seed001-saccon-fluent,Cm_q,0.2,1,0," + "9" * (60 * 1024) + "\n").encode()
    path = tmp_path / "long.csv"
    with path.open("wb") as fh:
        fh.write(b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n")
        for _ in range(100 * MB // len(line)):
            fh.write(line)
    # one ingest process, warmed by a small file first: what is measured is what the long lines cost, not the
    # start of a second process (ProcessPoolExecutor spawns on demand)
    with serve("sqlite", tmp_path / "srv", STABDB_MAX_UPLOAD_MB="128", STABDB_INGEST_PROCESSES="1") as s:
        auth = {"Authorization": f"Bearer {s.key}"}
        warm = b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nsaccon,seed001-saccon-fluent,Cm_q,0.2,1,0,-1\n"
        assert httpx.post(s.base + "/api/v1/ingest", files={"file": ("w.csv", warm)}, data={"dry_run": "true"},
                          headers=auth).status_code == 200
        with path.open("rb") as fh, s.peak_rss() as mem:
            r = httpx.post(s.base + "/api/v1/ingest", files={"file": ("long.csv", fh)}, data={"dry_run": "true"},
                           headers=auth, timeout=300)
    assert r.status_code == 422 and "not a number" in r.json()["error"]["message"], r.text[:300]
    assert mem[1] - mem[0] < MEMORY, (mem[1] - mem[0]) / MB


# 6. finite extremes are 422s naming the field, never 500s
@pytest.mark.parametrize(("mutate", "field"), [
    (lambda b: b["inline"]["mass"].update(Ixz=1e308), "inline.mass.Ixz"),
    (lambda b: b["inline"]["mass"].update(Ixz=-1e308), "inline.mass.Ixz"),
    (lambda b: b["inline"]["condition"].update(V=1e308), "inline.condition.V"),
    (lambda b: b["inline"]["condition"].update(V=1e-320), "inline.condition.V"),
    (lambda b: b["inline"]["mass"].update(mass=1e308), "inline.mass.mass"),
    (lambda b: b.update(uncertainties={"Cm_q": 1e308}), "uncertainties.Cm_q"),
])
def test_finite_extremes_name_their_field(server: Server, mutate: Any, field: str) -> None:
    body = navion_inline_nd()
    mutate(body)
    path = "/api/v1/analysis/uncertainty" if "uncertainties" in body else "/api/v1/analysis/modes"
    err = _envelope(httpx.post(server.base + path, json=body), 422)
    assert err["details"][0]["field"] == field, err


def test_locus_range_and_reduction_extremes_are_422(server: Server) -> None:
    body = {**navion_inline_nd(), "derivative": "Cm_q", "range": [-1e308, 1e308]}
    assert _envelope(httpx.post(server.base + "/api/v1/analysis/root-locus", json=body), 422)["details"][0]["field"] \
        .startswith("range")
    run = b"time,theta,Cm\n" + b"".join(f"{i / 100},{math.sin(i / 100 * 6 * math.pi)},{0.01 * i}\n".encode()
                                        for i in range(400))
    base = {"configuration": "saccon", "primary_axis": "pitch", "alpha0_deg": "0", "mach": "0.147", "velocity": "50"}
    for name, value in (("transient_s", "inf"), ("frequency_hz", "1e300"), ("alpha0_deg", "nan"), ("mach", "inf"),
                        ("reduced_frequency", "inf"), ("amplitude_deg", "nan"), ("velocity", "-inf")):
        r = httpx.post(server.base + "/api/v1/reduction/oscillation", data={**base, name: value},
                       files={"file": ("run.csv", run)})
        assert _envelope(r, 422)["details"][0]["field"] == name, (name, r.text[:300])


# 7. nan and inf in queries
def test_query_floats_refuse_inf_and_nan(server: Server) -> None:
    for q in ("mach=inf", "mach=nan", "beta_deg=nan"):
        r = httpx.get(f"{server.base}/api/v1/curves?configuration=saccon&coefficient=Cm_q&{q}"
                      + ("" if q.startswith("mach") else "&mach=0.147"))
        assert _envelope(r, 422)["details"][0]["field"] == q.split("=")[0]


# 8. messages that name the right thing
def test_messages_name_the_right_field_and_role(server: Server) -> None:
    err = _envelope(httpx.get(server.base + "/api/v1/keys"), 401)
    assert "an admin key" in err["message"] and "--role admin" in err["message"]
    err = _envelope(httpx.get(server.base + "/api/v1/keys", headers={"Authorization": f"Bearer {server.key}"}), 403)
    assert "an admin key" in err["message"] and "a writer key" in err["message"]
    r = httpx.post(server.base + "/api/v1/analysis/modes", content=b'{"inline": {"mass": 5,}}',
                   headers={"content-type": "application/json"})
    err = _envelope(r, 422)
    assert err["details"][0]["field"] == "body" and "not valid JSON at character" in err["message"]


# 9. HEAD on every GET route
def test_head_answers_every_get_route(server: Server) -> None:
    for path in ("/healthz", "/readyz", "/api/v1/configurations", "/api/v1/coefficients", "/openapi.json", "/"):
        get, head = httpx.get(server.base + path), httpx.head(server.base + path)
        assert head.status_code == get.status_code == 200, path
        assert head.content == b"" and head.headers["content-type"] == get.headers["content-type"]
    assert httpx.head(server.base + "/api/v1/analysis/modes").status_code == 405


# 10. replace with identical values is unchanged
def test_replace_with_identical_values_over_http_changes_nothing(server: Server) -> None:
    auth = {"Authorization": f"Bearer {server.key}"}
    csv = b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + b"".join(
        f"saccon,seed001-saccon-fluent,Cl_beta,0.33,{a},0,{-0.01 * a}\n".encode() for a in range(10))
    first = httpx.post(server.base + "/api/v1/ingest", files={"file": ("a.csv", csv)}, headers=auth).json()
    assert first["inserted"] == 10, first
    again = httpx.post(server.base + "/api/v1/ingest", files={"file": ("a2.csv", b"# again\n" + csv)},
                       data={"on_conflict": "replace"}, headers=auth).json()
    assert (again["inserted"], again["replaced"], again["skipped"]) == (0, 0, 10), again


# heavy work cannot stall the server: a full pool answers 503 with Retry-After while /healthz keeps answering
def test_full_analysis_pool_is_503_and_healthz_keeps_answering(server: Server) -> None:
    body = {**navion_inline_nd(), "derivative": "Cm_q", "steps": 10000}
    with ThreadPoolExecutor(6) as pool:
        futures = [pool.submit(httpx.post, server.base + "/api/v1/analysis/root-locus", json=body, timeout=60)
                   for _ in range(6)]
        health = 0
        while not all(f.done() for f in futures):
            assert httpx.get(server.base + "/healthz", timeout=10).status_code == 200
            health += 1
            time.sleep(0.01)
        codes = [f.result().status_code for f in futures]
    busy = [f.result() for f in futures if f.result().status_code == 503]
    assert 200 in codes and busy and health > 0, codes
    assert busy[0].headers["retry-after"] == "1" and busy[0].json()["error"]["code"] == "unavailable"


def test_a_burst_of_analyses_queues_instead_of_failing(tmp_path: Path) -> None:
    """With the default pool (one place, eight waiting, per worker) six users analysing at once all get answers."""
    with serve("sqlite", tmp_path) as s, ThreadPoolExecutor(6) as pool:
        codes = list(pool.map(lambda _: httpx.post(s.base + "/api/v1/analysis/modes", json=navion_inline_nd(),
                                                   timeout=30).status_code, range(6)))
    assert codes == [200] * 6, codes


def test_rate_limit_per_address(tmp_path: Path) -> None:
    with serve("sqlite", tmp_path, STABDB_RATE_LIMIT_PER_MINUTE="12", STABDB_RATE_LIMIT_LOOPBACK="true") as s:
        codes = [httpx.post(s.base + "/api/v1/analysis/modes", json=navion_inline_nd()).status_code for _ in range(4)]
    assert codes[:2] == [200, 200] and codes[-1] == 429, codes

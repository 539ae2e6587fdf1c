"""Hostile clients against a real server: what each costs the server, and whether /healthz keeps answering.

    python bench/hostile_bench.py [--postgres] [--seconds 15]

Part 1, one server (one worker, STABDB_WRITE_AUTH=required, STABDB_MAX_UPLOAD_MB=256): every hostile request of
the issue, each timed to its answer with the growth of the whole server process tree's resident memory (sampled
every 20 ms) — targets: answered or refused within 2 s, growth ≤ 300 MB.

Part 2, two workers: /healthz from a second client (another process) while the heaviest allowed analysis
requests (10,000-step root loci) keep every worker's analysis pool and queue full; the p99 is printed beside the same
client's p99 against the idle server measured in the same run (the raw baseline) — target ≤ 100 ms.
"""

from __future__ import annotations

import argparse
import io
import sys
import tempfile
import threading
import time
import zipfile
from pathlib import Path
from typing import Any

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.common import pct  # noqa: E402
from tests.helpers.models import navion_inline_nd  # noqa: E402
from tests.helpers.server import Server, chunked_post, serve  # noqa: E402

MB = 1024 * 1024
MULTIPART = (b'--xx\r\nContent-Disposition: form-data; name="file"; filename="big.csv"\r\n'
             b"Content-Type: text/csv\r\n\r\nconfiguration,source,coefficient,mach,alpha_deg,beta_deg,value\n")
CLIENTS = 12  # more than the two workers' places and queues take at once: some get 503s
FORM = {"configuration": "saccon", "primary_axis": "pitch", "alpha0_deg": "0", "mach": "0.147", "velocity": "50"}


def _zip_bomb() -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
        z.writestr("run.csv", b"time,theta,Cm\n" + b"0,0,0\n" * (256 * MB // 6))
    return buf.getvalue()


def _long_lines(path: Path, total: int) -> Path:
    line = ("saccon,seed001-saccon-fluent,Cm_q,0.2,1,0," + "9" * (60 * 1024) + "\n").encode()
    with path.open("wb") as fh:
        fh.write(b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n")
        for _ in range(total // len(line)):
            fh.write(line)
    return path


def part1(backend: str, tmp: Path) -> list[tuple[str, int, float, float]]:
    rows: list[tuple[str, int, float, float]] = []
    with serve(backend, tmp / "p1", STABDB_MAX_UPLOAD_MB="256") as s:
        key = {"Authorization": f"Bearer {s.key}"}
        bomb = _zip_bomb()
        big = _long_lines(tmp / "long.csv", 200 * MB)
        flood = ("\n" * 400_000 + "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
                 "saccon,seed001-saccon-fluent,Cm_q,0.2,1,0,-1\n").encode()
        huge_locus = {**navion_inline_nd(), "derivatives": ["Cm_q"] * 50, "steps": 10000}

        def upload(path: Path) -> int:
            with path.open("rb") as fh:
                return httpx.post(s.base + "/api/v1/ingest", files={"file": ("long.csv", fh)}, data={"dry_run": "true"},
                                  headers=key, timeout=600).status_code

        cases: list[tuple[str, Any]] = [
            ("root-locus, 50 derivatives x 10,000 steps", lambda: httpx.post(
                s.base + "/api/v1/analysis/root-locus", json=huge_locus, timeout=60).status_code),
            ("report, 50 derivatives x 10,000 steps", lambda: httpx.post(
                s.base + "/api/v1/analysis/report", json=huge_locus, timeout=60).status_code),
            (f"zip of {len(bomb) / MB:.2f} MB holding a 256 MB CSV (reduction preview)", lambda: httpx.post(
                s.base + "/api/v1/reduction/oscillation", data=FORM, files={"file": ("runs.zip", bomb)},
                timeout=60).status_code),
            ("chunked 3 GB upload to /ingest, no key", lambda: chunked_post(
                s.base, "/api/v1/ingest", {"Content-Type": "multipart/form-data; boundary=xx"}, 3 * 1024 * MB,
                prefix=MULTIPART)[0]),
            ("chunked 3 GB upload to /ingest, writer key (limit 256 MB)", lambda: chunked_post(
                s.base, "/api/v1/ingest", {**key, "Content-Type": "multipart/form-data; boundary=xx"}, 3 * 1024 * MB,
                prefix=MULTIPART)[0]),
            ("chunked 400 MB JSON body to /analysis/modes", lambda: chunked_post(
                s.base, "/api/v1/analysis/modes", {"Content-Type": "application/json"}, 400 * MB)[0]),
            ("400,000 blank lines before a CSV header (dry run)", lambda: httpx.post(
                s.base + "/api/v1/ingest", files={"file": ("flood.csv", flood)}, data={"dry_run": "true"}, headers=key,
                timeout=120).status_code),
            ("200 MB CSV of 60 KB lines (dry run)", lambda: upload(big)),
            ("inline mass.Ixz = 1e308", lambda: httpx.post(s.base + "/api/v1/analysis/modes", json={
                "inline": {**navion_inline_nd()["inline"], "mass": {"mass": 1247, "Ix": 1421, "Iy": 4067, "Iz": 4786,
                                                                     "Ixz": 1e308}}}).status_code),
        ]
        for name, fn in cases:
            with s.peak_rss() as mem:
                t0 = time.perf_counter()
                status = fn()
                dt = time.perf_counter() - t0
            rows.append((name, status, dt, (mem[1] - mem[0]) / MB))
            print(f"  {name:62s} {status}  {dt:7.3f} s  {(mem[1] - mem[0]) / MB:+7.1f} MB", flush=True)
    return rows


def _healthz_p99(s: Server, seconds: float) -> tuple[float, float, int]:
    times: list[float] = []
    with httpx.Client() as c:
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            t0 = time.perf_counter()
            assert c.get(s.base + "/healthz").status_code == 200
            times.append(time.perf_counter() - t0)
            time.sleep(0.005)
    return pct(times, 50), pct(times, 99), len(times)


def _hammer(base: str, clients: int, stop_at: float, out: Any) -> None:
    """In a process of its own (so the measuring client shares no interpreter lock with it): ``clients`` threads
    posting 10,000-step loci until ``stop_at``; the status counts go to ``out``."""
    body = {**navion_inline_nd(), "derivative": "Cm_q", "steps": 10000}
    codes: dict[int, int] = {}
    lock = threading.Lock()

    def run() -> None:
        with httpx.Client(timeout=120) as c:
            while time.time() < stop_at:
                code = c.post(base + "/api/v1/analysis/root-locus", json=body).status_code
                with lock:
                    codes[code] = codes.get(code, 0) + 1
                if code == 503:
                    time.sleep(0.05)  # a client that honours Retry-After a little

    threads = [threading.Thread(target=run) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    out.put(codes)


def part2(backend: str, tmp: Path, seconds: float) -> tuple[tuple[float, float, int], tuple[float, float, int], dict[int, int]]:
    import multiprocessing as mp

    with serve(backend, tmp / "p2", workers=2) as s:
        idle = _healthz_p99(s, seconds / 3)
        q: Any = mp.Queue()
        proc = mp.Process(target=_hammer, args=(s.base, CLIENTS, time.time() + seconds + 2.0, q))
        proc.start()
        time.sleep(1.0)
        loaded = _healthz_p99(s, seconds)
        codes = q.get(timeout=180)
        proc.join(60)
    return idle, loaded, codes


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--postgres", action="store_true", help="PostgreSQL (STABDB_TEST_POSTGRES_URL) instead of SQLite")
    ap.add_argument("--seconds", type=float, default=15.0)
    args = ap.parse_args()
    backend = "postgres" if args.postgres else "sqlite"
    tmp = Path(tempfile.mkdtemp(prefix="stabdb-hostile-"))
    print(f"hostile requests ({backend}, one worker): status, time to the answer, server tree RSS growth")
    rows = part1(backend, tmp)
    worst_t = max(r[2] for r in rows)
    worst_m = max(r[3] for r in rows)
    print(f"  worst: {worst_t:.3f} s (target <= 2 s), {worst_m:+.1f} MB (target <= 300 MB)")
    idle, loaded, codes = part2(backend, tmp, args.seconds)
    print(f"/healthz with every worker's analysis pool full (2 workers, default pool and queue, {CLIENTS} clients "
          "of 10,000-step loci): "
          f"p50 {loaded[0] * 1e3:.1f} ms, p99 {loaded[1] * 1e3:.1f} ms over {loaded[2]} requests (target p99 <= 100 ms)")
    print(f"  idle baseline, same client and run: p50 {idle[0] * 1e3:.2f} ms, p99 {idle[1] * 1e3:.2f} ms; "
          f"ratio of p99s {loaded[1] / idle[1]:.1f}x; analysis answers {dict(sorted(codes.items()))}")


if __name__ == "__main__":
    main()

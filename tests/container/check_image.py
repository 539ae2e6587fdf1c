"""`make container-test`: the Dockerfile's image built and run as an operator runs it, with no Docker engine and no
image registry. docker/base.sh makes a Debian base with mmdebstrap (or finds it cached); buildah builds the image on
it (`--build-arg BASE=`, docker format so that HEALTHCHECK is kept) and runs the image's own ENTRYPOINT in fresh
containers (chroot isolation, the host's network, loopback only, a free port). Each check prints what it saw:
/healthz and the image's HEALTHCHECK command (which must also fail where nothing serves), the server's uid, the
exec'd entrypoint, the seed, the first admin key from STABDB_BOOTSTRAP_ADMIN_KEY_FILE, an anonymous write refused
and a keyed one taken, a SIGTERM stop within docker's 10 s, a restart on the same volume that seeds nothing twice and
makes no second key, and the PostgreSQL URL (a database of its own, dropped after) with the key printed once.

Not part of pytest's run: it needs root, buildah and mmdebstrap, and minutes. Standard library only, so the host's
python3 runs it. STABDB_CHECK_IMAGE=NAME checks an image already built instead (and leaves it). Any failed check,
or a build or start that fails, exits non-zero."""

from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
UID = 10001  # the Dockerfile's user stabdb
STOP_LIMIT = 10.0  # docker stop's grace period before SIGKILL [s]
START_LIMIT = 240.0  # migrate + seed + serve on a loaded 2-core machine [s]
BUILD_LIMIT = 900  # mmdebstrap, or the image's pip install: 6 min each seen at load average 25 [s]
CFG = {"slug": "ctr-check", "name": "container check", "vehicle_kind": "aircraft", "s_ref": 1.0, "b_ref": 1.0,
       "c_ref": 1.0}
RESULTS: list[bool] = []
CONTAINERS: list[str] = []
OPENER = urllib.request.build_opener(urllib.request.ProxyHandler({}))  # loopback: never through a proxy


class Failed(Exception):
    """A step the checks cannot go on without (a build, a start) went wrong."""


def check(name: str, ok: bool, saw: object) -> bool:
    RESULTS.append(ok)
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {saw}", flush=True)
    return ok


def sh(cmd: list[str], timeout: float, log: Path | None = None) -> str:
    """Run cmd; its stdout, or Failed with the end of what it said."""
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if log is not None:
        log.write_text(out.stdout + out.stderr)
    if out.returncode != 0:
        raise Failed(f"{' '.join(cmd[:4])} … exited {out.returncode}:\n{(out.stdout + out.stderr)[-3000:]}")
    return out.stdout


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def http(method: str, url: str, key: str | None = None, body: object = None) -> tuple[int, Any]:
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, method=method)
    if data is not None:
        req.add_header("Content-Type", "application/json")
    if key:
        req.add_header("Authorization", f"Bearer {key}")
    try:
        with OPENER.open(req, timeout=15) as r:
            raw = r.read()
            status = r.status
    except urllib.error.HTTPError as e:
        raw, status = e.read(), e.code
    try:
        return status, json.loads(raw) if raw else None
    except ValueError:
        return status, raw[:200]


def new_container(image: str) -> str:
    ctr = sh(["buildah", "from", "--pull=never", "--quiet", image], 120).strip()
    CONTAINERS.append(ctr)
    return ctr


def remove_container(ctr: str) -> None:
    subprocess.run(["buildah", "rm", ctr], capture_output=True, timeout=120)
    CONTAINERS.remove(ctr)


def run_args(ctr: str, env: dict[str, str], mounts: list[str]) -> list[str]:
    args = ["buildah", "run", "--isolation=chroot", "--network=host"]
    for m in mounts:
        args += ["-v", m]
    for k, v in env.items():
        args += ["-e", f"{k}={v}"]
    return [*args, ctr, "--"]


@dataclass
class Server:
    proc: subprocess.Popen[bytes]
    ctr: str
    base: str  # http://127.0.0.1:PORT
    pid: int  # the server process (the entrypoint, exec'd)
    out: Path
    err: Path
    ready_s: float


def _server_pid(port: int) -> int | None:
    """The process serving on port, found by its command line (`stabdb serve … --port PORT`)."""
    for p in Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            argv = (p / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"serve" in argv and b"--port" in argv and argv[argv.index(b"--port") + 1:][:1] == [str(port).encode()]:
            return int(p.name)
    return None


def start(image: str, entrypoint: list[str], env: dict[str, str], mounts: list[str], logs: Path) -> Server:
    """The image's ENTRYPOINT in a fresh container; returns once /healthz answers."""
    ctr = new_container(image)
    port = free_port()
    env = {"STABDB_HOST": "127.0.0.1", "STABDB_PORT": str(port), **env}
    out, err = logs / f"{ctr}.out", logs / f"{ctr}.err"
    t0 = time.perf_counter()
    with out.open("wb") as o, err.open("wb") as e:
        proc = subprocess.Popen([*run_args(ctr, env, mounts), *entrypoint], stdout=o, stderr=e, stdin=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    while time.perf_counter() - t0 < START_LIMIT:
        if proc.poll() is not None:
            raise Failed(f"the entrypoint exited {proc.returncode}:\n{out.read_text()[-1500:]}\n{err.read_text()[-3000:]}")
        pid = _server_pid(port)
        if pid is not None and _status(base) == 200:
            return Server(proc, ctr, base, pid, out, err, time.perf_counter() - t0)
        time.sleep(0.3)
    proc.kill()
    raise Failed(f"no /healthz within {START_LIMIT:.0f} s:\n{err.read_text()[-3000:]}")


def _status(base: str) -> int:
    try:
        return http("GET", f"{base}/healthz")[0]
    except OSError:
        return 0


def _gone(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] in ("Z", "X")
    except OSError:
        return True


@dataclass
class Stopped:
    took: float  # SIGTERM to the server's end [s]
    out: str
    err: str


def stop(s: Server) -> Stopped:
    """SIGTERM to the server, as `docker stop` sends it to PID 1; seconds until that process has ended (docker's
    measure: the container stops when its PID 1 does), its stdout and stderr. Sent as soon as the checks are done,
    the ingest processes perhaps still starting: they are ended at once (app/ingest/process.py, shutdown)."""
    t0 = time.perf_counter()
    os.kill(s.pid, signal.SIGTERM)
    while not _gone(s.pid) and time.perf_counter() - t0 < STOP_LIMIT + 5:
        time.sleep(0.05)
    took = time.perf_counter() - t0
    try:
        s.proc.wait(timeout=60)  # buildah's own teardown after its process ended
    except subprocess.TimeoutExpired:
        s.proc.kill()
        s.proc.wait(timeout=30)
    remove_container(s.ctr)
    return Stopped(took, s.out.read_text(), s.err.read_text())


def check_stop(what: str, st: Stopped) -> None:
    finished = "Finished server process" in st.err
    if not check(f"{what}: SIGTERM stops it cleanly within {STOP_LIMIT:.0f} s", finished and st.took < STOP_LIMIT,
                 f"{st.took:.2f} s, 'Finished server process' {'logged' if finished else 'NOT logged'}"):
        print(st.err[-2000:])


def build(tmp: Path) -> tuple[str, dict[str, Any]]:
    """The base (made or cached), then the image on it; its name and its docker config."""
    t0 = time.perf_counter()
    base_log = tmp / "base.log"
    proc = subprocess.run(["sh", str(ROOT / "docker" / "base.sh")], capture_output=True, text=True, timeout=BUILD_LIMIT)
    base_log.write_text(proc.stderr)
    if proc.returncode != 0:
        raise Failed(f"docker/base.sh exited {proc.returncode}:\n{proc.stderr[-3000:]}")
    base = proc.stdout.strip().splitlines()[-1]
    made = "making the base" in proc.stderr
    print(f"base {base}: {'made' if made else 'cached'} in {time.perf_counter() - t0:.1f} s", flush=True)
    image = f"localhost/stabdb-check:{secrets.token_hex(6)}"
    t0 = time.perf_counter()
    sh(["buildah", "bud", "--isolation=chroot", "--format=docker", "--pull=never", "--layers=false",
        "--build-arg", f"BASE={base}", "-t", image, str(ROOT)], BUILD_LIMIT, tmp / "build.log")
    took = time.perf_counter() - t0
    size = sh(["buildah", "images", "--format", "{{.Size}}", image], 60).strip()
    print(f"image {image}: built in {took:.1f} s, {size}", flush=True)
    return image, json.loads(sh(["buildah", "inspect", "--type", "image", image], 60))["Docker"]["config"]


def check_config(cfg: dict[str, Any]) -> list[str]:
    hc = (cfg.get("Healthcheck") or {}).get("Test") or []
    check("image config: HEALTHCHECK kept, user stabdb, the entrypoint script",
          hc[:1] == ["CMD"] and cfg.get("User") == "stabdb" and cfg.get("Entrypoint") == ["/srv/stabdb/docker/entrypoint.sh"],
          f"HEALTHCHECK {hc[:2]}…, User {cfg.get('User')!r}, ENTRYPOINT {cfg.get('Entrypoint')}")
    return list(hc[1:])


def check_healthcheck(image: str, health: list[str], port: int) -> None:
    """The HEALTHCHECK command, run in a container of the image as docker runs it: 0 against the server, not 0
    where nothing serves."""
    ctr = new_container(image)
    try:
        codes = []
        for p in (port, free_port()):
            codes.append(subprocess.run([*run_args(ctr, {"STABDB_PORT": str(p)}, []), *health], capture_output=True,
                                        timeout=120).returncode)
    finally:
        remove_container(ctr)
    check("HEALTHCHECK command", codes[0] == 0 and codes[1] != 0,
          f"exit {codes[0]} against the server, {codes[1]} against a port with nothing")


def check_process(s: Server) -> None:
    status = Path(f"/proc/{s.pid}/status").read_text()
    uids = next(line.split()[1:] for line in status.splitlines() if line.startswith("Uid:"))
    check("the server's uid", uids == [str(UID)] * 4, f"Uid {' '.join(uids)} (pid {s.pid})")
    parent = int(next(line.split()[1] for line in status.splitlines() if line.startswith("PPid:")))
    pargv = Path(f"/proc/{parent}/cmdline").read_bytes().split(b"\0")
    argv = Path(f"/proc/{s.pid}/cmdline").read_bytes().replace(b"\0", b" ").decode().strip()
    shell = Path(pargv[0].decode()).name.endswith("sh") or "entrypoint" in argv
    check("the entrypoint execs the server (no shell left above it)", not shell,
          f"server `{argv}`, its parent `{b' '.join(pargv).decode().strip()}`")


def check_writes(what: str, s: Server, key: str) -> None:
    anon = http("POST", f"{s.base}/api/v1/configurations", body=CFG)
    keyed = http("POST", f"{s.base}/api/v1/configurations", key=key, body=CFG)
    check(f"{what}: an anonymous write refused, a keyed one taken", anon[0] == 401 and keyed[0] == 201,
          f"POST /api/v1/configurations: anonymous {anon[0]}, with the admin key {keyed[0]}")


def batches(s: Server) -> int:
    status, body = http("GET", f"{s.base}/api/v1/ingest")
    if status != 200:
        raise Failed(f"GET /api/v1/ingest: {status} {body}")
    return len(body)


def admin_keys(s: Server, key: str) -> tuple[int, list[str]]:
    status, body = http("GET", f"{s.base}/api/v1/keys", key=key)
    return status, [k["role"] for k in body] if status == 200 else []


def sqlite_path(image: str, entry: list[str], health: list[str], tmp: Path) -> None:
    """SQLite in the volume /data, the admin key from a secret file; then a restart on the same volume."""
    vol, sec = tmp / "data", tmp / "secrets"
    vol.mkdir()
    sec.mkdir()
    os.chown(vol, UID, -1)
    key = "sdb_" + secrets.token_urlsafe(32)
    (sec / "admin_key").write_text(key + "\n")
    (sec / "admin_key").chmod(0o444)
    env = {"STABDB_BOOTSTRAP_ADMIN_KEY_FILE": "/run/secrets/admin_key"}
    mounts = [f"{vol}:/data", f"{sec}:/run/secrets:ro"]
    s = start(image, entry, env, mounts, tmp)
    try:
        get, head = http("GET", f"{s.base}/healthz")[0], http("HEAD", f"{s.base}/healthz")[0]
        check("/healthz", get == 200 and head == 200, f"GET {get}, HEAD {head}, {s.ready_s:.1f} s after the start")
        check_healthcheck(image, health, int(s.base.rsplit(":", 1)[1]))
        check_process(s)
        seeded = batches(s)
        check("the seed", seeded > 0, f"{seeded} ingest batches")
        keys = admin_keys(s, key)
        check("the admin key from STABDB_BOOTSTRAP_ADMIN_KEY_FILE", keys == (200, ["admin"]),
              f"GET /api/v1/keys with it: {keys[0]}, roles {keys[1]}")
        check_writes("SQLite", s, key)
    finally:
        st = stop(s)
    check_stop("SQLite", st)
    check("the secret registered, never printed", "registered from STABDB_BOOTSTRAP_ADMIN_KEY_FILE" in st.out
          and key not in st.out + st.err, st.out.strip().splitlines()[-1:] or "nothing on stdout")
    owners = {f.name: f.stat().st_uid for f in vol.iterdir()}
    check("the store in the volume, owned by the image's user", "stabdb.sqlite3" in owners
          and set(owners.values()) == {UID}, owners)
    s = start(image, entry, env, mounts, tmp)
    try:
        again, cfg, keys = batches(s), http("GET", f"{s.base}/api/v1/configurations/{CFG['slug']}")[0], admin_keys(s, key)
    finally:
        st = stop(s)
    check("a restart on the same volume: the data kept, no second seed nor key",
          again == seeded and cfg == 200 and keys == (200, ["admin"]) and "an admin key exists" in st.out,
          f"{again} batches (was {seeded}), {CFG['slug']} {cfg}, keys {keys[1]}, "
          f"stdout {st.out.strip().splitlines()[-1:]}")
    check_stop("SQLite restart", st)


def _psql(admin_url: str, sql: str) -> str:
    return sh(["psql", admin_url, "-v", "ON_ERROR_STOP=1", "-tAc", sql], 60).strip()


def postgres_path(image: str, entry: list[str], tmp: Path) -> None:
    """STABDB_DATABASE_URL naming a PostgreSQL database of this run's own; no secret, so the key is printed once."""
    server = urllib.parse.urlsplit(os.environ.get("STABDB_TEST_POSTGRES_URL",
                                                  "postgresql+psycopg://postgres@127.0.0.1:5432/test"))
    name = f"stabdb_ctr_{secrets.token_hex(4)}"
    admin, db = (urllib.parse.urlunsplit(("postgresql", server.netloc, f"/{d}", "", "")) for d in ("postgres", name))
    env = {"STABDB_DATABASE_URL": urllib.parse.urlunsplit((server.scheme, server.netloc, f"/{name}", "", ""))}
    _psql(admin, f"CREATE DATABASE {name}")
    try:
        s = start(image, entry, env, [], tmp)
        try:
            seeded, in_db = batches(s), _psql(db, "SELECT count(*) FROM ingest_batch")
        finally:
            st = stop(s)
        lines = st.out.strip().splitlines()
        key = lines[-1] if lines else ""
        check("PostgreSQL: migrated and seeded in its own database", seeded > 0 and in_db == str(seeded),
              f"{name}: {seeded} batches by the API, {in_db} rows in ingest_batch by psql")
        check("PostgreSQL, no secret: the first admin key printed, alone on the last line",
              key.startswith("sdb_") and len(key) > 36 and "store it now" in st.out, f"{lines[-2:-1]} then a {key[:4]}… key")
        check_stop("PostgreSQL", st)
        s = start(image, entry, env, [], tmp)
        try:
            keys, again = admin_keys(s, key), batches(s)
            check_writes("PostgreSQL", s, key)
        finally:
            st = stop(s)
        check("PostgreSQL restart: the printed key works, is not printed again, no second seed",
              keys == (200, ["admin"]) and key not in st.out and "an admin key exists" in st.out and again == seeded,
              f"keys {keys}, {again} batches (was {seeded}), stdout {st.out.strip().splitlines()[-1:]}")
        check_stop("PostgreSQL restart", st)
    finally:
        _psql(admin, f"DROP DATABASE IF EXISTS {name} WITH (FORCE)")


def main() -> int:
    t0 = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="stabdb-ctr-"))
    image, given = "", os.environ.get("STABDB_CHECK_IMAGE", "")
    try:
        if given:
            cfg = json.loads(sh(["buildah", "inspect", "--type", "image", given], 60))["Docker"]["config"]
        else:
            image, cfg = build(tmp)
        entry = list(cfg.get("Entrypoint") or [])
        health = check_config(cfg)
        sqlite_path(image or given, entry, health, tmp)
        postgres_path(image or given, entry, tmp)
    except (Failed, subprocess.TimeoutExpired, OSError) as e:
        check("container-test stopped", False, e)
    finally:
        for ctr in list(CONTAINERS):
            remove_container(ctr)
        if image:
            subprocess.run(["buildah", "rmi", image], capture_output=True, timeout=120)
        shutil.rmtree(tmp, ignore_errors=True)
    failed = RESULTS.count(False)
    print(f"container-test took {time.perf_counter() - t0:.1f} s")
    print(f"container: {RESULTS.count(True)} passed, {failed} failed")
    return 1 if failed or not RESULTS else 0


if __name__ == "__main__":
    sys.exit(main())

"""A real nginx (the Debian package's /usr/sbin/nginx) in front of StabDB, as docs/conventions.md's reverse-proxy
example configures it: a foreground child process with its configuration, pid file, logs and temporary files in
a directory of the test's, listening on a free loopback port."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

import pytest

from tests.helpers.server import free_port, stop_process

NGINX = "/usr/sbin/nginx"


def config(tmp: Path, port: int, upstreams: Sequence[str]) -> str:
    """The configuration: StabDB's servers as one upstream, the client's address appended to X-Forwarded-For, and
    request bodies streamed to StabDB as they arrive (it counts their bytes against its own limits)."""
    servers = "".join(f"    server {u};\n" for u in upstreams)
    temp = "".join(f"  {kind}_temp_path {tmp / kind};\n" for kind in ("client_body", "proxy", "fastcgi", "uwsgi", "scgi"))
    user = "user root root;\n" if os.geteuid() == 0 else ""  # else the workers would switch to nobody
    return f"""{user}worker_processes 1;
pid {tmp / "nginx.pid"};
error_log {tmp / "error.log"} warn;
events {{ worker_connections 256; }}
http {{
  access_log off;
{temp}  upstream stabdb {{
{servers}  }}
  server {{
    listen 127.0.0.1:{port};
    client_max_body_size 0;           # no limit here: StabDB refuses a body past its own (413)
    location / {{
      proxy_pass http://stabdb;
      proxy_http_version 1.1;         # a chunked body goes on chunked
      proxy_request_buffering off;    # and as it arrives, not spooled here first
      proxy_set_header Host $host;
      proxy_set_header X-Forwarded-For $proxy_add_x_forwarded_for;
      proxy_set_header Connection "";
    }}
  }}
}}
"""


@contextmanager
def nginx(tmp: Path, upstreams: Sequence[str]) -> Iterator[str]:
    """nginx proxying to ``upstreams`` (host:port); yields its base URL. Stopped on leaving."""
    if not Path(NGINX).exists():
        missing = f"{NGINX} not installed (Debian package nginx: apt-get install nginx)"
        if os.environ.get("CI"):
            pytest.fail(missing)  # in CI a missing nginx is a failure, not a skip
        pytest.skip(missing)
    tmp.mkdir(parents=True, exist_ok=True)
    port = free_port()
    conf = tmp / "nginx.conf"
    conf.write_text(config(tmp, port, upstreams))
    proc = subprocess.Popen([NGINX, "-p", str(tmp), "-c", str(conf), "-e", str(tmp / "error.log"), "-g", "daemon off;"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 10
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError as exc:
                if proc.poll() is not None or time.monotonic() > deadline:
                    log = (tmp / "error.log").read_text() if (tmp / "error.log").exists() else ""
                    said = proc.stderr.read() if proc.stderr and proc.poll() is not None else b""
                    raise RuntimeError(f"nginx did not start: {said!r} {log}") from exc
                time.sleep(0.05)
        yield f"http://127.0.0.1:{port}"
    finally:
        stop_process(proc)
        if proc.stderr:
            proc.stderr.close()
        for kind in ("client_body", "proxy", "fastcgi", "uwsgi", "scgi"):
            shutil.rmtree(tmp / kind, ignore_errors=True)

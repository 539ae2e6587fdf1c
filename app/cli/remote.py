"""A file sent to a running StabDB server's upload route, for ``stabdb ingest --server``: the server's resident
ingest process (``app.ingest.process``, its imports done at start-up) does the work, so the command itself loads
no more than the standard library beyond the CLI (docs/benchmarks_history.md, Session 14).

The file is the whole body of ``POST /api/v1/ingest/stream`` (the options in the query string), streamed from the
file in 1 MiB blocks, its length known in advance: the server counts the bytes as they arrive and refuses a body
over its limit before reading the rest, and its ingest parses and writes the file while it is still being sent
(docs/benchmarks_history.md, Session 15). A server without that route gets the ``multipart/form-data`` upload of
``POST /api/v1/ingest``."""

from __future__ import annotations

import contextlib
import http.client
import json
import secrets
import urllib.parse
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

BLOCK = 1 << 20


class Unreachable(Exception):
    """The server could not be reached, or did not answer HTTP."""


@dataclass(frozen=True)
class Answer:
    status: int
    body: dict[str, Any]


def _part(boundary: str, name: str, extra: str = "") -> bytes:
    return f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"{extra}\r\n'.encode()


def _split(server: str, route: str) -> urllib.parse.SplitResult:
    url = urllib.parse.urlsplit(server.rstrip("/") + route)
    if url.scheme not in ("http", "https") or not url.hostname:
        raise Unreachable(f"--server must be an http:// or https:// URL, not {server!r}")
    return url


def _blocks(path: Path, head: bytes = b"", tail: bytes = b"") -> Iterator[bytes]:
    if head:
        yield head
    with path.open("rb") as fh:
        while block := fh.read(BLOCK):
            yield block
    if tail:
        yield tail


def post_body(server: str, route: str, path: Path, params: dict[str, str], key: str | None = None,
              timeout: float = 3600.0) -> Answer:
    """POST ``path`` as the whole body (``application/octet-stream``) with ``params`` in the query string: the
    server's streamed ingest (``POST /api/v1/ingest/stream``) parses it as it arrives."""
    url = _split(server, route)
    query = urllib.parse.urlencode(params)
    return _post(server, url, f"{url.path}?{query}", _blocks(path), path.stat().st_size,
                 "application/octet-stream", key, timeout)


def post_file(server: str, route: str, path: Path, fields: dict[str, str], key: str | None = None,
              timeout: float = 3600.0) -> Answer:
    """POST ``path`` as the multipart field ``file`` with ``fields`` to ``server`` + ``route``; the JSON answer."""
    url = _split(server, route)
    boundary = "stabdb-" + secrets.token_hex(16)
    head = b"".join(_part(boundary, k) + b"\r\n" + v.encode() + b"\r\n" for k, v in fields.items())
    name = path.name.replace('"', "_")
    head += _part(boundary, "file", f'; filename="{name}"') + b"Content-Type: application/octet-stream\r\n\r\n"
    tail = f"\r\n--{boundary}--\r\n".encode()
    target = url.path + (f"?{url.query}" if url.query else "")
    return _post(server, url, target, _blocks(path, head, tail), len(head) + path.stat().st_size + len(tail),
                 f"multipart/form-data; boundary={boundary}", key, timeout)


def _post(server: str, url: urllib.parse.SplitResult, target: str, body: Iterator[bytes], length: int,
          content_type: str, key: str | None, timeout: float) -> Answer:
    kind = http.client.HTTPSConnection if url.scheme == "https" else http.client.HTTPConnection
    conn = kind(url.hostname or "", url.port, timeout=timeout)
    headers = {"Content-Type": content_type, "Content-Length": str(length), "Accept": "application/json"}
    if key:
        headers["Authorization"] = f"Bearer {key}"
    try:
        # the server may refuse the body before its end (its size limit, a key): then its answer says why
        with contextlib.suppress(BrokenPipeError, ConnectionResetError):
            conn.request("POST", target, body=body, headers=headers)
        response = conn.getresponse()
        raw = response.read()
    except (OSError, http.client.HTTPException) as exc:
        raise Unreachable(f"{server}: {exc}") from exc
    finally:
        conn.close()
    try:
        answer = json.loads(raw)
    except ValueError:
        raise Unreachable(f"{server}: HTTP {response.status}, not a JSON answer") from None
    if not isinstance(answer, dict):
        raise Unreachable(f"{server}: HTTP {response.status}, not a JSON object")
    return Answer(response.status, answer)

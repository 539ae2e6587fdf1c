"""What no client can take from the server: body sizes counted as bytes arrive, the key checked before the body
is read, HEAD on every GET route, and a bounded pool (plus a rate limit) for the heavy endpoints.

``Guard`` is pure ASGI and wraps the whole app; ``heavy`` is the dependency of the analysis and reduction
routers. Every refusal is the one error envelope (``app.errors``).
"""

from __future__ import annotations

import math
import re
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

import anyio
from fastapi import FastAPI, Request
from starlette.exceptions import HTTPException
from starlette.routing import compile_path
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app import errors, metrics
from app.config import get_settings
from app.errors import api_routes

_UPLOAD_TYPES = (b"multipart/", b"text/", b"application/octet-stream", b"application/zip",
                 b"application/vnd.apache.parquet", b"application/xml")
_WRITE_METHODS = frozenset({"POST", "PUT", "PATCH", "DELETE"})
_FRAMING = 1024 * 1024


class BodyTooLarge(HTTPException):
    """Raised from ``receive`` once a body passes its limit; the app's error handler makes it the 413 envelope."""

    def __init__(self, what: str, limit_mb: float) -> None:
        super().__init__(413, f"request body over {what} ({limit_mb:g} MiB)")


def _header(scope: Scope, name: bytes) -> bytes:
    return next((v for k, v in scope.get("headers", ()) if k == name), b"")


def _route_roles(app: FastAPI) -> list[tuple[re.Pattern[str], frozenset[str], str]]:
    """(path pattern, methods, role) for every route whose dependencies need a writer or admin key."""
    from app.auth.deps import admin, writer

    def needs(dependant: Any) -> str | None:
        found: str | None = None
        for dep in dependant.dependencies:
            if dep.call is admin:
                return "admin"
            if dep.call is writer:
                found = "writer"
            inner = needs(dep)
            if inner == "admin":
                return "admin"
            found = found or inner
        return found

    out = []
    for path, route in api_routes(app.router.routes):
        role = needs(route.dependant)
        if role:
            out.append((compile_path(path)[0], frozenset(route.methods or ()), role))
    return out


class Guard:
    """Outer ASGI layer of every HTTP request.

    - HEAD is served as GET without the body, so every GET route answers HEAD.
    - The body limit is STABDB_MAX_UPLOAD_MB for uploads (multipart, CSV, zip, …) and STABDB_MAX_JSON_MB for
      everything else; a declared Content-Length over it is refused before anything is read, and a chunked
      body is counted as it arrives and cut off with a 413 the moment it passes, without spooling the rest.
    - A request to a route that needs a writer (or admin) key is authorised from its headers before its body is
      read, so an anonymous client cannot make the server receive, spool or parse an upload first.
    - A heavy request (analysis, reduction) over its client's rate limit, or arriving while every analysis place
      and queue place is taken, is refused here too (429, 503), before its body is read and parsed: at the rate
      limit's edge most heavy requests are refusals, and each cost the event loop a body, a JSON parse and a
      thread hop that /healthz and reads queued behind (docs/benchmarks.md, /healthz under load).
    """

    def __init__(self, app: ASGIApp, fastapi_app: FastAPI) -> None:
        self.app = app
        self.fastapi_app = fastapi_app
        self._roles: list[tuple[re.Pattern[str], frozenset[str], str]] | None = None
        self._heavy: list[tuple[re.Pattern[str], frozenset[str]]] | None = None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        head = scope["method"] == "HEAD"
        if head:
            scope = dict(scope, method="GET")
            send = _drop_body(send)
        s = get_settings()
        if self._is_heavy(scope):
            refusal = heavy_refusal(Request(scope))
            if refusal is not None:
                await refusal(scope, receive, send)
                return
        upload = any(_header(scope, b"content-type").lower().startswith(t) for t in _UPLOAD_TYPES)
        # an upload may carry its multipart framing on top of the file itself
        limit, what, limit_mb = ((s.max_upload_bytes + _FRAMING, "STABDB_MAX_UPLOAD_MB", s.max_upload_mb) if upload
                                 else (s.max_json_bytes, "STABDB_MAX_JSON_MB", s.max_json_mb))
        declared = _header(scope, b"content-length")
        if declared.isdigit() and int(declared) > limit:
            await errors.envelope(413, "too_large", f"request body over {what} ({limit_mb:g} MiB)")(scope, receive, send)
            return
        refusal = await self._authorise_early(scope, s.read_auth == "required")
        if refusal is not None:
            await refusal(scope, receive, send)
            return
        await self.app(scope, _counting(receive, limit, what, limit_mb), send)

    def _is_heavy(self, scope: Scope) -> bool:
        if self._heavy is None:
            self._heavy = [(compile_path(path)[0], frozenset(route.methods or ()))
                           for path, route in api_routes(self.fastapi_app.router.routes)
                           if any(dep.call is heavy for dep in route.dependant.dependencies)]
        path, method = scope.get("path", ""), scope["method"]
        return any(method in methods and pattern.match(path) for pattern, methods in self._heavy)

    async def _authorise_early(self, scope: Scope, read_keyed: bool) -> Any:
        """Any request to a route that needs a role, and under STABDB_READ_AUTH=required any /api/ request with a
        body, is authorised before its query, form or body is looked at: a missing key is a 401 whatever else
        the request gets wrong (docs/conventions.md, "Strict inputs")."""
        if self._roles is None:
            self._roles = _route_roles(self.fastapi_app)
        path, method = scope.get("path", ""), scope["method"]
        role = next((r for pattern, methods, r in self._roles if method in methods and pattern.match(path)), None)
        if role is None and read_keyed and method in _WRITE_METHODS and path.startswith("/api/"):
            role = "reader"  # a GET has no body to parse: the app-wide read_guard runs before anything else
        if role is None:
            return None
        from app.auth.deps import authorise_request
        from app.db import session_factory
        from app.errors import AppError

        request = Request(scope)

        def check() -> AppError | None:
            try:
                with session_factory()() as db:
                    authorise_request(db, request, role)
            except AppError as exc:
                return exc
            return None

        exc = await anyio.to_thread.run_sync(check)
        if exc is None:
            return None
        return errors.envelope(exc.status, exc.code, exc.message, exc.details)


def _counting(receive: Receive, limit: int, what: str, limit_mb: float) -> Receive:
    seen = 0

    async def counted() -> Message:
        nonlocal seen
        message = await receive()
        if message["type"] == "http.request":
            seen += len(message.get("body", b""))
            if seen > limit:
                raise BodyTooLarge(what, limit_mb)
        return message

    return counted


def _drop_body(send: Send) -> Send:
    async def headers_only(message: Message) -> None:
        if message["type"] == "http.response.body":
            if message.get("more_body", False):
                return
            message = {"type": "http.response.body", "body": b"", "more_body": False}
        await send(message)

    return headers_only


class _Pool:
    """Places for heavy work in this worker process: ``size`` run at once, up to ``queue`` more wait (at most
    ``wait`` seconds each) for a place, and anything beyond is refused at once. Waiting costs no CPU, so a burst
    of analyses from several users queues briefly instead of failing, while a flood cannot pile up."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._busy = 0
        self._waiting = 0

    def acquire(self, size: int, queue: int, wait: float) -> bool:
        with self._cond:
            if self._busy < size:
                self._busy += 1
                self._show()
                return True
            if self._waiting >= queue:
                return False
            self._waiting += 1
            self._show()
            try:
                if not self._cond.wait_for(lambda: self._busy < size, timeout=wait):
                    return False
                self._busy += 1
                return True
            finally:
                self._waiting -= 1
                self._show()

    def _show(self) -> None:
        metrics.ANALYSIS.labels("running").set(self._busy)
        metrics.ANALYSIS.labels("queued").set(self._waiting)

    def full(self, size: int, queue: int) -> bool:
        """Whether ``acquire`` would refuse at once now (every place and every queue place taken)."""
        with self._cond:
            return self._busy >= size and self._waiting >= queue

    def release(self) -> None:
        with self._cond:
            self._busy -= 1
            self._show()
            self._cond.notify()


class _Buckets:
    """Token buckets per client (key prefix or address): ``rate`` requests per minute, bursts of ``rate/6``."""

    def __init__(self, clock: Callable[[], float] = time.monotonic) -> None:
        self._lock = threading.Lock()
        self._state: dict[str, tuple[float, float]] = {}
        self._clock = clock

    def take(self, who: str, rate: float) -> float:
        """0 when a request may go now, else the seconds until it may."""
        burst = max(1.0, rate / 6.0)
        now = self._clock()
        with self._lock:
            tokens, last = self._state.get(who, (burst, now))
            tokens = min(burst, tokens + (now - last) * rate / 60.0)
            if tokens >= 1.0:
                self._state[who] = (tokens - 1.0, now)
                if len(self._state) > 100_000:  # forget the oldest clients rather than grow without bound
                    for k in list(self._state)[:50_000]:
                        del self._state[k]
                return 0.0
            self._state[who] = (tokens, now)
            return (1.0 - tokens) * 60.0 / rate


POOL = _Pool()
QUEUE_WAIT = 2.0  # [s] the longest a queued heavy request waits for a place before its 503
BUCKETS = _Buckets()


def _client(request: Request) -> tuple[str, bool]:
    """(who the rate limit keys, whether local): the client trusted proxies forwarded for (app/proxy.py)."""
    from app.proxy import is_local

    auth = request.headers.get("authorization", "")
    host = request.client.host if request.client else None
    who = f"key {auth.partition(' ')[2].strip()[:16]}" if auth else f"address {host}"
    return who, is_local(request.scope)


def _busy() -> str:
    s = get_settings()
    return (f"the server's {s.analysis_concurrency} analysis places and {s.analysis_queue} queue places are all busy "
            "(STABDB_ANALYSIS_CONCURRENCY, STABDB_ANALYSIS_QUEUE); try again shortly")


def heavy_refusal(request: Request) -> Any:
    """In ``Guard``, before a heavy request's body is read: the client's rate limit (one token taken), then a
    503 when the pool could not even queue it; the refusal's envelope, or None to let the request in."""
    s = get_settings()
    who, loopback = _client(request)
    if s.rate_limit_per_minute > 0 and (s.rate_limit_loopback or not loopback):
        wait = BUCKETS.take(who, s.rate_limit_per_minute)
        if wait > 0:
            metrics.REFUSALS.labels("rate_limit").inc()
            return errors.envelope(429, "too_many_requests", f"more than {s.rate_limit_per_minute:g} heavy requests a "
                                   f"minute from {who} (STABDB_RATE_LIMIT_PER_MINUTE)",
                                   headers={"Retry-After": str(math.ceil(wait))})
    if POOL.full(s.analysis_concurrency, s.analysis_queue):
        metrics.REFUSALS.labels("busy").inc()
        return errors.envelope(503, "unavailable", _busy(), headers={"Retry-After": "1"})
    return None


def heavy(request: Request) -> Iterator[None]:
    """Dependency of the heavy routes (analysis, reduction): a place in the worker's pool of
    STABDB_ANALYSIS_CONCURRENCY (waiting up to QUEUE_WAIT in a queue of STABDB_ANALYSIS_QUEUE), or a 503 with
    Retry-After (the client's rate limit was taken in ``Guard``). The place is held until the response is
    produced, while the worker's analysis process computes it (``app.compute``)."""
    s = get_settings()
    if not POOL.acquire(s.analysis_concurrency, s.analysis_queue, QUEUE_WAIT):
        metrics.REFUSALS.labels("busy").inc()
        raise HTTPException(503, _busy(), headers={"Retry-After": "1"})
    try:
        yield
    finally:
        POOL.release()


_HEALTH_BODY = b'{"status":"ok"}'
_HEALTH_START: Message = {"type": "http.response.start", "status": 200, "headers": [
    (b"content-type", b"application/json"), (b"content-length", str(len(_HEALTH_BODY)).encode())]}


class Health:
    """``GET``/``HEAD /healthz`` answered here, a few microseconds of the event loop, before the body limits, the
    router, the app-wide dependencies and the response model (interpreter time a request, which the loop waits for behind
    analysis threads: docs/benchmarks.md); every other request passes on. The route in the app stays for
    the OpenAPI schema and gives the same answer."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if (scope["type"] == "http" and scope["path"] == "/healthz" and scope["method"] in ("GET", "HEAD")
                and not scope.get("query_string")):  # a query goes the long way, to be refused (app/strict.py)
            await send(dict(_HEALTH_START, headers=list(_HEALTH_START["headers"])))
            await send({"type": "http.response.body", "body": b"" if scope["method"] == "HEAD" else _HEALTH_BODY})
            return
        await self.app(scope, receive, send)

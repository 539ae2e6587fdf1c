"""Request ids, the request log and the log formats (STABDB_LOG_FORMAT), and the request metrics.

Every response carries ``X-Request-ID`` (the caller's, when it sends a sane one, else a new one); every error
envelope repeats it (``app.errors.envelope``), and every log line written while the request is handled carries
it: the access line of the request, and an error logged on its way. ``log_config`` is the logging `stabdb serve`
gives uvicorn: lines for people by default, one JSON object a line with STABDB_LOG_FORMAT=json.
"""

from __future__ import annotations

import copy
import json
import logging
import re
import time
import uuid
from datetime import UTC, datetime
from typing import Any
from weakref import WeakKeyDictionary

from starlette.datastructures import MutableHeaders
from starlette.routing import compile_path
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app import metrics
from app.errors import REQUEST_ID, api_routes

_RID = re.compile(r"^[A-Za-z0-9._-]{1,64}$")
access_log = logging.getLogger("stabdb.access")


_TEMPLATES: WeakKeyDictionary[Any, list[tuple[re.Pattern[str], str]]] = WeakKeyDictionary()


def _route(scope: Scope) -> str:
    """The metric label of a request: its route's template, never its raw path (bounded cardinality). A request
    answered before routing (``app.limits``: /healthz, a refusal from the headers, a HEAD) is matched here."""
    route = scope.get("route")
    path = getattr(route, "path_format", None)
    if isinstance(path, str) and path:
        return path
    if route is not None:
        return "static"  # the dashboard's files (app.main.Frontend)
    if scope.get("path") == "/healthz":
        return "/healthz"
    app = scope.get("app")
    if app is None or not hasattr(app, "router"):
        return "unmatched"
    table = _TEMPLATES.get(app)
    if table is None:
        table = _TEMPLATES[app] = [(compile_path(t)[0], t) for t, _r in api_routes(app.router.routes)]
    found = str(scope.get("path", ""))
    return next((t for pattern, t in table if pattern.match(found)), "unmatched")


class RequestLog:
    """Outermost ASGI layer: the request id (in ``scope["state"]`` and ``REQUEST_ID``) and its response header,
    then, once the response is sent, one line on the ``stabdb.access`` logger and the request's metrics. Pure ASGI,
    so it costs microseconds."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        given = next((v.decode("latin-1") for k, v in scope.get("headers", ()) if k == b"x-request-id"), "")
        rid = given if _RID.match(given) else uuid.uuid4().hex
        scope.setdefault("state", {})["request_id"] = rid
        token = REQUEST_ID.set(rid)  # this request's task and the threads it starts
        status = [500]
        t0 = time.perf_counter()

        async def send_with_id(message: Message) -> None:
            if message["type"] == "http.response.start":
                status[0] = message["status"]
                MutableHeaders(scope=message)["x-request-id"] = rid
            await send(message)

        try:
            await self.app(scope, receive, send_with_id)
        finally:
            elapsed = time.perf_counter() - t0
            route, method = _route(scope), str(scope.get("method"))
            metrics.request_done(route, method, status[0], elapsed)
            if access_log.isEnabledFor(logging.INFO):
                client, peer = scope.get("client"), scope["state"].get("peer")
                fields = {"method": method, "path": scope.get("path"), "route": route, "status": status[0],
                          "ms": round(elapsed * 1e3, 2), "client": client[0] if client else None}
                if peer is not None and client and peer != client[0]:
                    fields["peer"] = peer  # the proxy it came through (app/proxy.py)
                access_log.info("%s %s %s %.2f ms from %s", method, scope.get("path"), status[0], fields["ms"],
                                fields["client"], extra={"request_id": rid, "fields": fields})
            REQUEST_ID.reset(token)


class RequestIdFilter(logging.Filter):
    """Gives every record a ``request_id``: its own, else that of the request being handled, else "-"."""

    def filter(self, record: logging.LogRecord) -> bool:
        if not getattr(record, "request_id", None):
            record.request_id = REQUEST_ID.get() or "-"
        return True


class JsonFormatter(logging.Formatter):
    """One JSON object a line: ts, level, logger, message, request_id, the access line's fields, the traceback."""

    def format(self, record: logging.LogRecord) -> str:
        out: dict[str, Any] = {
            "ts": datetime.fromtimestamp(record.created, UTC).isoformat(timespec="milliseconds"),
            "level": record.levelname.lower(), "logger": record.name, "message": record.getMessage(),
            "request_id": getattr(record, "request_id", None) or REQUEST_ID.get() or "-"}
        out.update(getattr(record, "fields", None) or {})
        if record.exc_info:
            out["exc"] = self.formatException(record.exc_info)
        return json.dumps(out, default=str)


def log_config(log_format: str) -> dict[str, Any]:
    """uvicorn's logging plus ours (uvicorn's own access lines are replaced by ``stabdb.access``): ``text``, its
    lines for people, the request id on each of ours; ``json``, every line of every logger a JSON object."""
    from uvicorn.config import LOGGING_CONFIG

    cfg = copy.deepcopy(LOGGING_CONFIG)
    cfg["filters"] = {"request_id": {"()": f"{__name__}.RequestIdFilter"}}
    if log_format == "json":
        cfg["formatters"] = {name: {"()": f"{__name__}.JsonFormatter"} for name in (*cfg["formatters"], "stabdb")}
    else:
        cfg["formatters"]["stabdb"] = {"()": "uvicorn.logging.DefaultFormatter",
                                       "fmt": "%(levelprefix)s %(message)s  [%(request_id)s]"}
    for handler in cfg["handlers"].values():
        handler["filters"] = ["request_id"]
    cfg["handlers"]["stabdb"] = {"class": "logging.StreamHandler", "formatter": "stabdb", "filters": ["request_id"],
                                 "stream": "ext://sys.stderr"}
    cfg["loggers"]["stabdb"] = {"handlers": ["stabdb"], "level": "INFO", "propagate": False}
    return cfg

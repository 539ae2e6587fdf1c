"""The web edge of read replicas (app/replicas.py): each request's routing, the ``StabDB-Version`` a write's
answer carries and a read sends back, and a request run once more on the primary when a replica failed under it.
"""

from __future__ import annotations

import logging

import anyio
from sqlalchemy.exc import DBAPIError, InterfaceError, OperationalError
from starlette.datastructures import MutableHeaders
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app import errors
from app.db import get_engine
from app.replicas import ROUTING, VERSION, Routing

log = logging.getLogger("stabdb.replicas")

VERSION_HEADER = "StabDB-Version"  # the store version a write answer carries and a read may send back
SOURCE_HEADER = "StabDB-Read-From"  # "replica" or "primary": where a read answer's data came from
REPLAY_MAX_BYTES = 4 * 1024 * 1024  # a request body up to this is kept so the request can run again [bytes]


def _primary_version() -> int | None:
    try:
        with get_engine().connect() as conn:
            return int(conn.execute(VERSION).scalar() or 0)
    except DBAPIError:
        return None


def _wanted(scope: Scope) -> tuple[int | None, str | None]:
    """The StabDB-Version the client sent: (version, None), or (None, what is wrong with it)."""
    raw = next((v.decode("latin-1") for k, v in scope.get("headers", ()) if k == b"stabdb-version"), None)
    if raw is None:
        return None, None
    raw = raw.strip()
    if not raw.isdigit() or len(raw) > 18:
        return None, raw
    return int(raw), None


class ReadRouting:
    """Pure ASGI: sets each request's ``Routing``; adds ``StabDB-Version`` to a write's answer and
    ``StabDB-Read-From`` to an answer that read; runs a request once more on the primary when a replica failed
    under it before its answer started."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        wanted, bad = _wanted(scope)
        if bad is not None:
            reason = "not a store version (a whole number ≥ 0, as a write's answer gave it)"
            await errors.envelope(422, "invalid", f"invalid {VERSION_HEADER} header: {reason}", [
                {"field": VERSION_HEADER, "value": bad[:200], "message": reason}])(scope, receive, send)
            return
        routing = Routing(wanted)
        token = ROUTING.set(routing)
        kept: list[Message] | None = []
        kept_bytes = 0
        started = False

        async def keeping() -> Message:
            nonlocal kept, kept_bytes
            message = await receive()
            if kept is not None:
                kept.append(message)
                kept_bytes += len(message.get("body", b""))
                if kept_bytes > REPLAY_MAX_BYTES:
                    kept = None  # too big to keep: this request cannot run twice
            return message

        async def sending(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
                headers = MutableHeaders(scope=message)
                if routing.write:
                    version = await anyio.to_thread.run_sync(_primary_version)
                    if version is not None:
                        headers[VERSION_HEADER] = str(version)
                if routing.engine is not None:
                    headers[SOURCE_HEADER] = "replica" if routing.replica is not None else "primary"
            await send(message)

        try:
            try:
                await self.app(scope, keeping, sending)
            except DBAPIError as exc:
                failed = routing.replica
                if failed is None or started or kept is None:
                    raise
                if isinstance(exc, (OperationalError, InterfaceError)):
                    failed.failed(exc)
                log.info("a read on replica %s failed (%s): answered from the primary", failed.name,
                         type(exc.orig).__name__ if exc.orig is not None else type(exc).__name__)
                again = list(kept)

                async def replaying() -> Message:
                    return again.pop(0) if again else await receive()

                routing.primary_only, routing.engine, routing.replica = True, None, None
                await self.app(scope, replaying, sending)
        finally:
            ROUTING.reset(token)

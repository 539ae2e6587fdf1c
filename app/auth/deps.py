"""FastAPI dependencies: ``Depends(writer)`` on a route makes it need a writer key (or open-local mode)."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request
from sqlalchemy.orm import Session

from app.auth.service import Principal, authorise
from app.config import get_settings
from app.deps import SessionDep
from app.proxy import is_local
from app.replicas import mark_write


def authorise_request(db: Session, request: Request, role: str) -> Principal:
    """The request's principal for ``role`` under the current settings (its key, or open-local), or 401/403."""
    s = get_settings()
    who = authorise(db, request.headers.get("authorization"), request.client.host if request.client else None,
                    role, s.write_auth, s.read_auth, is_local(request.scope))
    if role != "reader":
        mark_write()  # a write: its reads go to the primary, its answer carries the store version (app/replicas.py)
    return who


def _need(role: str):  # type: ignore[no-untyped-def]
    def dep(request: Request, db: SessionDep) -> Principal:
        return authorise_request(db, request, role)
    dep.__name__ = f"require_{role}"
    return dep


reader = _need("reader")
writer = _need("writer")
admin = _need("admin")

#: The principal of a route that needs a writer key (the full-stack template's ``CurrentUser``).
WriterDep = Annotated[Principal, Depends(writer)]


async def read_guard(request: Request) -> None:
    """App-wide: with STABDB_READ_AUTH=required every /api/ request needs a valid key (any role).

    Async and a no-op in the default open mode, so reads pay nothing for it; the key lookup runs in the
    thread pool only when reads are keyed."""
    if get_settings().read_auth == "open" or not request.url.path.startswith("/api/"):
        return
    from starlette.concurrency import run_in_threadpool

    from app.db import session_factory

    def check() -> None:
        with session_factory()() as db:
            authorise_request(db, request, "reader")

    await run_in_threadpool(check)

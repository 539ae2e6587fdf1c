"""The ASGI app: ``app.main:app``."""

from __future__ import annotations

import gc
import logging
import re
import sys
import threading
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any

import anyio
import plotly
from fastapi import Depends, FastAPI, Request
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from sqlalchemy import text
from starlette.exceptions import HTTPException
from starlette.types import Receive, Scope, Send

from app import __version__, compute, errors, metrics, spool
from app.analysis.router import router as analysis_router
from app.auth.deps import read_guard
from app.auth.router import router as keys_router
from app.auth.service import authorise
from app.config import REPO_ROOT, get_settings
from app.configurations.router import router as configurations_router
from app.db import get_engine
from app.derivatives.router import router as derivatives_router
from app.estimates.router import router as estimates_router
from app.formats.router import router as formats_router
from app.ingest import process as ingest_process
from app.ingest.router import router as ingest_router
from app.limits import Guard, Health
from app.observability import RequestLog
from app.openapi_examples import add_examples
from app.proxy import ClientAddress, is_local
from app.query.router import router as query_router
from app.read_routing import ReadRouting
from app.reduction.router import router as reduction_router
from app.sources.router import router as sources_router
from app.strict import strict_inputs

PLOTLY_JS = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
DOCS_DIR = REPO_ROOT / "docs"  # the repository's docs/, served at /guide/
GUIDE_NAME = re.compile(r"[a-z_]+\.md")
log = logging.getLogger("stabdb")


class Frontend(StaticFiles):
    """The dashboard's files at "/". A path under /api/ that no route took is the API's 404 (or 405 when the
    path exists with other methods), in the error envelope, never a static-file lookup."""

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and str(scope.get("path", "")).startswith("/api/"):
            allowed = errors.allowed_methods(Request(scope))
            raise HTTPException(405 if allowed else 404, "Method Not Allowed" if allowed else "Not Found")
        await super().__call__(scope, receive, send)


def _warm_reads() -> None:
    """Open a connection in each pool and run the first screen's reads once, so that the first page after a start
    does not pay for connecting, the first compilation of each statement and lazy imports (measured in
    docs/benchmarks.md, "Dashboard"). On a thread: the server answers meanwhile."""
    try:
        from app.configurations.service import list_configurations
        from app.db import read_session_scope, session_scope
        from app.query.stored_index import stored_index

        with session_scope() as db:
            slugs = [c.slug for c in list_configurations(db)]
        with read_session_scope() as db:
            if slugs:
                stored_index(db, slugs[0], None)
    except Exception as exc:  # an empty or unmigrated store: the first request does the same and says why
        log.info("warming the read path at start-up failed: %s", str(exc).splitlines()[0][:200])


@asynccontextmanager
async def lifespan(_app: FastAPI) -> AsyncIterator[None]:
    # The event loop waits for the interpreter lock whenever an analysis thread holds it; the default 5 ms hand-over
    # made /healthz wait behind a root locus; 1 ms keeps it answering (bench/hostile_bench.py, measured in
    # docs/benchmarks_history.md, Session 7, "/healthz while every worker's analysis pool is full").
    sys.setswitchinterval(0.001)
    spool.sweep()  # the spool files of a worker that was killed (docs/ingest_crashes.md)
    # A full collection walks every object the imports made with the interpreter lock held, stalling /healthz with
    # everything else whenever load made one due. Frozen, they are never walked again (Python docs, gc.freeze;
    # bench/health_under_load.py, docs/benchmarks_history.md, Session 16).
    gc.freeze()
    ingest_process.warm()  # the first upload should not wait for its ingest process to start
    await anyio.to_thread.run_sync(compute.start)  # nor the first analyses for their process (waited for)
    threading.Thread(target=_warm_reads, name="stabdb-warm-reads", daemon=True).start()
    metrics.worker_started()
    yield
    metrics.worker_stopping()
    compute.shutdown()
    ingest_process.shutdown()
    spool.release()


def create_app() -> FastAPI:
    """The app, in steps: its middleware (``_add_middleware``), the routers, the OpenAPI document with examples,
    the health, metrics and documentation routes (``_add_service_routes``) and the dashboard's files. The error
    envelope's exception handlers are installed first (``errors.install``)."""
    settings = get_settings()
    app = FastAPI(
        lifespan=lifespan,
        title="StabDB",
        version=__version__,
        description="Stability-derivative store, query API and analysis service. Derivatives are per radian; "
                    "angles in the index are degrees; SI units for geometry and mass.",
        docs_url=None, redoc_url=None,  # served below from the vendored Swagger UI (frontend/vendor): no CDN
        dependencies=[Depends(read_guard), Depends(strict_inputs)],  # keys first, then unknown inputs
    )
    if settings.write_auth == "open-local":
        log.warning("STABDB_WRITE_AUTH=open-local: writes from 127.0.0.1/::1 need no key (development mode)")
        if settings.trusted_proxies:
            log.warning("STABDB_TRUSTED_PROXIES: a request from a trusted proxy is local only when the address it "
                        "forwards for is loopback, and not local without X-Forwarded-For or Forwarded")
    errors.install(app)
    metrics.watch_pools()
    _add_middleware(app)
    for r in (configurations_router, sources_router, derivatives_router, ingest_router, analysis_router,
              query_router, reduction_router, formats_router, estimates_router, keys_router):
        app.include_router(r)
    _add_examples(app)
    _add_service_routes(app)
    if settings.frontend_dir.is_dir():
        app.mount("/", Frontend(directory=settings.frontend_dir, html=True), name="frontend")
    return app


def _add_middleware(app: FastAPI) -> None:
    """The middleware, innermost first."""
    app.add_middleware(ReadRouting)  # innermost: reads to a replica, a write's StabDB-Version (app/read_routing.py)
    app.add_middleware(Guard, fastapi_app=app)  # body limits as bytes arrive, early key check, HEAD
    app.add_middleware(Health)  # /healthz answered before everything but the request log (app.limits)
    app.add_middleware(ClientAddress)  # the client trusted proxies forwarded for, before anything looks (app.proxy)
    app.add_middleware(RequestLog)  # outermost: every response, the 413s included, carries its request id


def _add_examples(app: FastAPI) -> None:
    """The generated OpenAPI document, with each POST route's example (app/openapi_examples.py)."""
    generated = app.openapi

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = add_examples(generated())
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]


def _add_service_routes(app: FastAPI) -> None:
    """The routes beside the API: health and readiness, Prometheus metrics, the Swagger UI, docs/ as text and
    the vendored plotly.js."""

    @app.get("/healthz", tags=["health"], summary="The process is up")
    async def healthz() -> dict[str, str]:  # async: never waits for a thread while heavy requests hold them
        return {"status": "ok"}

    @app.get("/readyz", tags=["health"], summary="The database answers")
    def readyz() -> JSONResponse:
        try:
            with get_engine().connect() as conn:
                conn.execute(text("SELECT 1"))
        except Exception as exc:
            log.warning("readiness check failed: %s", exc)
            return errors.envelope(503, "unavailable", "database not reachable")
        return JSONResponse({"status": "ready"})

    @app.get("/metrics", include_in_schema=False)
    def prometheus_metrics(request: Request) -> Response:
        """Prometheus text exposition (app/metrics.py); with STABDB_METRICS_AUTH=required, any valid key."""
        s = get_settings()
        if s.metrics_auth == "required":
            from app.db import session_scope

            with session_scope() as db:
                authorise(db, request.headers.get("authorization"), request.client.host if request.client else None,
                          "reader", s.write_auth, "required", is_local(request.scope))
        body, kind = metrics.render()
        return Response(body, media_type=kind)

    @app.get("/docs", include_in_schema=False)
    def docs() -> HTMLResponse:
        return get_swagger_ui_html(openapi_url=app.openapi_url or "/openapi.json", title="StabDB API",
                                   swagger_js_url="/vendor/swagger-ui/swagger-ui-bundle.js",
                                   swagger_css_url="/vendor/swagger-ui/swagger-ui.css", swagger_favicon_url="/favicon.svg")

    @app.get("/guide/{name}", include_in_schema=False)
    def guide(name: str) -> Response:
        """The repository's docs/ (the tutorial, conventions, formats, estimation) as plain text, linked from the
        dashboard's header: a name of docs/ only, never a path."""
        path = DOCS_DIR / name
        if not GUIDE_NAME.fullmatch(name) or not path.is_file():
            return errors.envelope(404, "not_found", f"no document {name!r} in docs/",
                                   [{"field": "name", "value": name[:200], "message": "not a document of docs/"}])
        return Response(path.read_bytes(), media_type="text/plain; charset=utf-8")

    @app.get("/vendor/plotly.min.js", include_in_schema=False)
    def plotly_js() -> FileResponse:
        return FileResponse(PLOTLY_JS, media_type="application/javascript")


app = create_app()

"""One error envelope for every 4xx and 5xx: ``{"error": {"code", "message", "details"}}``.

The exception classes are plain Python; the web framework is imported only where a response is built
(``envelope``, ``install``), so the CLI's ingest and import paths do not load FastAPI at start-up
(docs/benchmarks_history.md, Session 10, "`stabdb ingest`").
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterator
from contextvars import ContextVar
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, ConfigDict, Field

if TYPE_CHECKING:
    from fastapi import FastAPI, Request
    from fastapi.exceptions import RequestValidationError
    from fastapi.responses import JSONResponse
    from fastapi.routing import APIRoute

log = logging.getLogger("stabdb.errors")
# The id of the request being handled, in its task and the threads it starts (set by app/observability.py's
# RequestLog): every envelope and every log line of the request repeats it.
REQUEST_ID: ContextVar[str | None] = ContextVar("stabdb_request_id", default=None)


class ErrorDetail(BaseModel):
    """One entry of ``details``: what is at fault and where. An entry may carry more keys (the row of a JSON
    body, the route parameter)."""

    model_config = ConfigDict(extra="allow")

    field: str | None = Field(default=None, description="Field (or CSV column) at fault")
    value: Any = Field(default=None, description="The offending value, as received")
    message: str
    line: int | None = Field(default=None, description="1-based line in the uploaded file")
    column: str | None = None


class ErrorBody(BaseModel):
    code: str
    message: str
    details: list[ErrorDetail] = Field(default_factory=list)
    request_id: str | None = Field(default=None, description="The request's id, as its X-Request-ID header gives it")


class ErrorEnvelope(BaseModel):
    error: ErrorBody


ERROR_RESPONSES: dict[int | str, dict[str, Any]] = {
    code: {"model": ErrorEnvelope, "description": desc}
    for code, desc in [
        (400, "Bad request"),
        (401, "No valid API key (writes need a writer key)"),
        (403, "The key's role does not allow this"),
        (404, "Not found"),
        (409, "Conflict with stored data"),
        (413, "Upload too large"),
        (422, "Invalid input: the details name field and value"),
    ]
}
# the analysis and reduction routes also answer these (app/limits.py: rate limit, full pool)
HEAVY_RESPONSES: dict[int | str, dict[str, Any]] = {
    **ERROR_RESPONSES,
    429: {"model": ErrorEnvelope, "description": "Too many heavy requests from this key or address (see Retry-After)"},
    503: {"model": ErrorEnvelope, "description": "Every analysis place of this worker is busy (see Retry-After)"},
}


#: The envelope's ``code`` of every status the API answers: the one table, for the error classes below (each
#: takes its code from its status) and for the HTTP errors FastAPI raises (``http_error``).
STATUS_CODES: dict[int, str] = {
    400: "bad_request", 401: "unauthorized", 403: "forbidden", 404: "not_found", 405: "method_not_allowed",
    409: "conflict", 413: "too_large", 415: "unsupported_media_type", 422: "invalid", 429: "too_many_requests",
    503: "unavailable", 504: "timeout"}


class AppError(Exception):
    status = 400
    code = STATUS_CODES[400]

    def __init_subclass__(cls, **kw: Any) -> None:
        super().__init_subclass__(**kw)
        cls.code = STATUS_CODES[cls.status]

    def __init__(self, message: str, details: list[dict[str, Any]] | None = None, **kw: Any):
        super().__init__(message)
        self.message = message
        self.details = details or []
        self.extra = kw


class NotFound(AppError):
    status = 404


class Conflict(AppError):
    status = 409


class Invalid(AppError):
    status = 422

    @classmethod
    def at(cls, field: str, value: Any, message: str, where: str = "") -> Invalid:
        """A 422 about one field: the message names the field (after ``where``, e.g. a file name) and the details
        carry the field, the offending value and the message."""
        prefix = f"{where}: " if where else ""
        return cls(f"{prefix}{field}: {message}", [{"field": field, "value": value, "message": message}])


class Unauthorized(AppError):
    status = 401


class Forbidden(AppError):
    status = 403


class TooLarge(AppError):
    status = 413

    @classmethod
    def upload(cls, limit: int) -> TooLarge:
        """An upload past STABDB_MAX_UPLOAD_MB (``limit`` [bytes])."""
        return cls(f"upload larger than STABDB_MAX_UPLOAD_MB ({limit // (1024 * 1024)} MiB)")


class Unsupported(AppError):
    status = 415


class TimedOut(AppError):
    """A program the server runs for the request (Digital DATCOM as an estimate's engine) did not finish within
    its time limit and was killed."""

    status = 504


class Unavailable(AppError):
    """Try again shortly; raised with ``headers={"Retry-After": "<s>"}``, which go on the response (``envelope``)."""

    status = 503


def _clean(value: Any) -> Any:
    """JSON-safe copy of an offending value (NaN and ±inf become strings)."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, bytes):
        return value[:200].decode("utf-8", "replace")
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value if not isinstance(value, str) else value[:200]
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in list(value.items())[:20]}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in list(value)[:20]]
    return str(value)[:200]


def envelope(status: int, code: str, message: str, details: list[dict[str, Any]] | None = None,
             headers: dict[str, str] | None = None, request_id: str | None = None, **extra: Any) -> JSONResponse:
    """The error response; ``request_id`` by default that of the request being handled (``REQUEST_ID``)."""
    from fastapi.responses import JSONResponse

    body: dict[str, Any] = {"code": code, "message": message, "details": [_clean(d) for d in details or []]}
    body.update({k: _clean(v) for k, v in extra.items()})
    body["request_id"] = request_id or REQUEST_ID.get()
    return JSONResponse(status_code=status, content={"error": body}, headers=headers)


def _validation_details(exc: RequestValidationError, route: Any = None) -> list[dict[str, Any]]:
    out = []
    for err in exc.errors():
        loc = tuple(err.get("loc") or ())
        if err.get("type") == "json_invalid":  # loc is ("body", character offset), or () from validate_json
            pos = loc[-1] if loc and isinstance(loc[-1], int) else None
            reason = (err.get("ctx") or {}).get("error", "")
            where = f" at character {pos}" if pos is not None else ""
            out.append({"field": "body", "value": None, "message": f"not valid JSON{where}: {reason}"})
            continue
        in_body = bool(loc) and loc[0] == "body"
        if loc and loc[0] in ("body", "query", "path", "form"):  # where it came from; a field may be named "path"
            loc = loc[1:]
        field = ".".join(str(p) for p in loc) or None
        if err.get("type") == "extra_forbidden" and loc:  # a JSON field the model does not have
            from app.known_names import body_type, known_fields, unknown_message

            known = (err.get("ctx") or {}).get("known")
            if known is None:
                known = known_fields(body_type(route), loc[:-1]) if in_body else ()
            out.append({"field": field, "value": err.get("input"),
                        "message": unknown_message(str(loc[-1]), "field", known)})
            continue
        out.append({"field": field, "value": err.get("input"), "message": err.get("msg", "")})
    return out


def api_routes(routes: Any, prefix: str = "") -> Iterator[tuple[str, APIRoute]]:
    """(full path template, route) of every API route, through included routers."""
    from fastapi.routing import APIRoute

    for r in routes:
        if isinstance(r, APIRoute):
            yield prefix + r.path, r
        elif hasattr(r, "original_router"):  # FastAPI's included router
            yield from api_routes(r.original_router.routes, prefix + r.include_context.prefix)


def allowed_methods(req: Request) -> list[str]:
    """The methods of the documented routes that take the request's path (what a 405's Allow must list), matched
    as the router matches them (``/ingest/{batch:int}`` does not take ``/ingest/abc``), a concrete path before its
    templated counterparts, as OpenAPI says: /ingest/stream is not also /ingest/{batch}."""
    from starlette.routing import compile_path

    path = req.url.path
    found: list[tuple[bool, set[str]]] = []
    for template, route in api_routes(req.app.router.routes):
        regex, path_format, _ = compile_path(template)
        if route.include_in_schema and regex.match(path):
            found.append((path_format == path, set(route.methods or ())))
    concrete = [m for exact, m in found if exact]
    methods = set().union(*(concrete or [m for _, m in found])) & {"GET", "PUT", "POST", "DELETE", "PATCH"}
    if "GET" in methods:
        methods.add("HEAD")
    return sorted(methods)


def _is_json(req: Request) -> bool:
    kind = req.headers.get("content-type", "").split(";")[0].strip().lower()
    return kind == "application/json" or (kind.startswith("application/") and kind.endswith("+json"))


def refused_value(exc: Exception) -> Invalid:
    """The 422 for a value the database refused that the schema let through (``sqlalchemy.exc.DataError``: a NUL
    character in text, an out-of-range number)."""
    reason = str(getattr(exc, "orig", exc)).splitlines()[0][:200]
    return Invalid(f"a value could not be stored or compared: {reason}", [{"field": None, "value": None, "message": reason}])


def install(app: FastAPI) -> None:
    from fastapi.exceptions import RequestValidationError
    from sqlalchemy.exc import DataError
    from starlette.exceptions import HTTPException as StarletteHTTPException

    @app.exception_handler(AppError)
    async def _app_error(_req: Request, exc: AppError) -> JSONResponse:
        return envelope(exc.status, exc.code, exc.message, exc.details, **exc.extra)

    @app.exception_handler(RequestValidationError)
    async def _validation(req: Request, exc: RequestValidationError) -> JSONResponse:
        details = _validation_details(exc, req.scope.get("route"))
        # an unknown (misspelt) field first: the "field required" beside it is most likely the same slip
        details.sort(key=lambda d: not str(d.get("message", "")).startswith("unknown "))
        first = details[0] if details else {}
        if str(first.get("message", "")).startswith("unknown "):  # "dry_runn: unknown field; did you mean dry_run?"
            msg = f"{first.get('field')}: {first['message']}"
        else:
            msg = f"invalid {first.get('field') or 'input'}: {first.get('message', '')}".strip()
        return envelope(422, "invalid", msg, details)

    @app.exception_handler(StarletteHTTPException)
    async def _http(req: Request, exc: StarletteHTTPException) -> JSONResponse:
        cause = exc.__cause__
        if exc.status_code == 400 and isinstance(cause, UnicodeError) and _is_json(req):
            # FastAPI's "error parsing the body" for a JSON body that is not even text: malformed JSON, a 422
            reason = f"not valid JSON: not UTF-8 text ({str(cause)[:120]})"
            return envelope(422, "invalid", f"invalid body: {reason}", [{"field": "body", "value": None,
                                                                          "message": reason}])
        code = STATUS_CODES.get(exc.status_code, "error" if exc.status_code >= 500 else "bad_request")
        headers = dict(getattr(exc, "headers", None) or {})
        if exc.status_code == 405:  # Allow lists every method of the path, not only the first matching route's
            headers["Allow"] = ", ".join(allowed_methods(req))
        return envelope(exc.status_code, code, str(exc.detail), headers=headers or None)

    @app.exception_handler(DataError)
    async def _data(req: Request, exc: DataError) -> JSONResponse:
        err = refused_value(exc)
        log.info("database refused a value on %s %s: %s", req.method, req.url.path, err.details[0]["message"])
        return envelope(err.status, err.code, err.message, err.details)

    @app.exception_handler(Exception)
    async def _unhandled(req: Request, exc: Exception) -> JSONResponse:
        # answered by Starlette's outermost layer, outside the request log: the id comes from the scope
        rid = req.scope.get("state", {}).get("request_id", "-")
        log.exception("unhandled error on %s %s (request %s)", req.method, req.url.path, rid, extra={"request_id": rid})
        return envelope(500, "internal", "internal error; the server log has the details", request_id=rid,
                        headers={"X-Request-ID": rid})

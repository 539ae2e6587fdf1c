"""Strict inputs: a request's unknown query parameter, form field or JSON field is a 422 naming it and the nearest
known name, never silently ignored (docs/conventions.md, "Strict inputs").

One mechanism for every route: ``strict_inputs`` is an app-wide dependency that compares the request's query keys
(and, on routes with declared form fields, its form keys) against what the matched route declares, read from the
route's FastAPI dependant (its own parameters and those of every dependency it uses) plus any query parameter the
route documents by hand in ``openapi_extra``. JSON bodies are pydantic models with ``extra="forbid"``; their
``extra_forbidden`` errors get the nearest known name from ``app.known_names``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from fastapi import Request
from fastapi import params as fastapi_params
from fastapi.dependencies.models import Dependant
from fastapi.exceptions import RequestValidationError
from fastapi.routing import APIRoute
from pydantic import BaseModel, ValidationError

from app.errors import Invalid
from app.known_names import known_fields, unknown_message


@dataclass(frozen=True)
class Declared:
    """What one route takes: query parameter names, form field names (None: no form body), JSON body fields."""

    query: frozenset[str]
    form: frozenset[str] | None
    body: frozenset[str]


_DECLARED: dict[int, tuple[APIRoute, Declared]] = {}  # by id (routes are not hashable); the route is kept alive


def _walk(dependant: Dependant) -> Iterable[Dependant]:
    yield dependant
    for sub in dependant.dependencies:
        yield from _walk(sub)


def declared(route: APIRoute) -> Declared:
    """The names ``route`` declares, from its dependant and its ``openapi_extra`` (cached per route)."""
    kept = _DECLARED.get(id(route))
    if kept is not None and kept[0] is route:
        return kept[1]
    query: set[str] = set()
    form: set[str] = set()
    has_form = False
    body: set[str] = set()
    for dep in _walk(route.dependant):
        for f in dep.query_params:
            model = f.field_info.annotation
            if isinstance(model, type) and issubclass(model, BaseModel):  # a query-parameter model
                query.update(fi.alias or n for n, fi in model.model_fields.items())
            else:
                query.add(f.alias)
        for f in dep.body_params:
            if isinstance(f.field_info, fastapi_params.Form):  # File is a Form
                has_form = True
                form.add(f.alias)
            else:
                body |= known_fields(f.field_info.annotation, ())
    extra = route.openapi_extra or {}
    query.update(p["name"] for p in extra.get("parameters", ()) if p.get("in") == "query")
    props = (((extra.get("requestBody") or {}).get("content") or {}).get("multipart/form-data") or {})
    body.update((props.get("schema") or {}).get("properties") or {})  # a form read by hand (its documented fields)
    got = Declared(frozenset(query), frozenset(form) if has_form else None, frozenset(body))
    _DECLARED[id(route)] = (route, got)
    return got


async def strict_inputs(request: Request) -> None:
    """App-wide dependency: refuse a query key (or form key) the matched route does not declare, with a 422 naming
    it. Runs after the key checks (app/limits.py authorises from the headers first), before the route's own work.
    The form it reads is the one FastAPI parsed for the route's declared form fields: nothing is read twice."""
    route = request.scope.get("route")
    if not isinstance(route, APIRoute) or not route.include_in_schema:
        return
    d = declared(route)
    for key, value in request.query_params.multi_items():
        if key not in d.query:
            where = "a form field" if key in (d.form or ()) else "a field of the body" if key in d.body else None
            raise Invalid.at(key, value, unknown_message(key, "parameter", d.query, where))
    if d.form is not None:
        form = await request.form()  # the one FastAPI parsed for the route: Starlette keeps it on the request
        for name, item in form.multi_items():
            if name not in d.form:
                raise unknown_form_field(name, item, d.form)


def unknown_form_field(key: str, value: Any, known: Iterable[str]) -> Invalid:
    """The 422 for a form field the route does not take (its value, or a file's name)."""
    shown = value if isinstance(value, str) else getattr(value, "filename", None)
    return Invalid.at(key, shown, unknown_message(key, "form field", known))


def validation_error(exc: ValidationError, model: Any) -> RequestValidationError:
    """A body validated by hand (``TypeAdapter(model).validate_json``) as the 422 FastAPI gives for a declared body:
    locations under "body", an unknown field's error carrying the names known where it stands."""
    out: list[dict[str, Any]] = []
    for err in exc.errors(include_url=False):
        loc = ("body", *err.get("loc", ()))
        ctx = dict(err.get("ctx") or {})
        if err.get("type") == "extra_forbidden":
            ctx["known"] = sorted(known_fields(model, loc[1:-1]))
        out.append({**err, "loc": loc, "ctx": ctx})
    return RequestValidationError(out)

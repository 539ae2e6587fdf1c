"""The names a request may use, and the nearest of them to one it got wrong (app/strict.py, docs/conventions.md,
"Strict inputs"). Pure pydantic and the standard library: the error handler (app/errors.py) uses it too."""

from __future__ import annotations

import difflib
import types
from collections.abc import Iterable
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel


def nearest(name: str, known: Iterable[str]) -> str | None:
    """The known name closest to ``name`` (difflib's ratio ≥ 0.6, its default cut-off), or None."""
    found = difflib.get_close_matches(name, sorted(set(known)), n=1)
    if not found:  # a case slip ("Units") is close whatever its length
        found = [k for k in sorted(set(known)) if k.lower() == name.lower()][:1]
    return found[0] if found else None


def unknown_message(name: str, kind: str, known: Iterable[str], elsewhere: str | None = None) -> str:
    """``unknown parameter; did you mean units?``, or the known names when none is close. ``elsewhere`` says where
    the name does belong when the route takes it in another part of the request (e.g. ``a form field``)."""
    names = sorted(set(known))
    if elsewhere:
        return f"not a {kind} of this route; send it as {elsewhere}"
    hint = nearest(name, names)
    if hint:
        return f"unknown {kind}; did you mean {hint}?"
    return f"unknown {kind} (known: {', '.join(names)})" if names else f"unknown {kind}; this route takes none"


def members(tp: Any) -> tuple[Any, ...]:
    """The arms of a union (Optional included), else the type itself, with Annotated stripped."""
    while get_origin(tp) is Annotated:
        tp = get_args(tp)[0]
    if get_origin(tp) in (Union, types.UnionType):
        return tuple(a for arm in get_args(tp) for a in members(arm) if a is not type(None))
    return (tp,)


def _tags(model: type[BaseModel]) -> set[str]:
    """Names pydantic may put in an error location for a union arm: the class name and its Literal tag values."""
    out = {model.__name__}
    for f in model.model_fields.values():
        for arm in members(f.annotation):
            if get_origin(arm) is Literal:
                out.update(str(v) for v in get_args(arm))
    return out


def known_fields(tp: Any, path: tuple[Any, ...]) -> frozenset[str]:
    """The field names a JSON body of type ``tp`` takes at ``path`` (a pydantic error location without "body" and
    without the unknown key itself): every arm of a union contributes."""
    out: set[str] = set()
    for arm in members(tp):
        if isinstance(arm, type) and issubclass(arm, BaseModel):
            if path and isinstance(path[0], str) and path[0] in _tags(arm) and path[0] not in arm.model_fields:
                out |= known_fields(arm, path[1:])  # the location names the union arm itself
                continue
            if not path:
                out.update(fi.alias or n for n, fi in arm.model_fields.items())
                continue
            field = next((fi for n, fi in arm.model_fields.items() if path[0] in (n, fi.alias)), None)
            if field is not None:
                out |= known_fields(field.annotation, path[1:])
        elif path and get_origin(arm) in (list, tuple, set, frozenset) and isinstance(path[0], int):
            out |= known_fields(get_args(arm)[0] if get_args(arm) else Any, path[1:])
        elif path and get_origin(arm) is dict and len(get_args(arm)) == 2:
            out |= known_fields(get_args(arm)[1], path[1:])
    return frozenset(out)


def body_type(route: Any) -> Any:
    """The JSON body type of a FastAPI route (None when it has none, or reads its body by hand). FastAPI is imported
    here, not at the top, as in app/errors.py: the CLI loads this module without the web framework."""
    from fastapi import params
    from fastapi.routing import APIRoute

    if not isinstance(route, APIRoute):
        return None
    todo = [route.dependant]
    while todo:
        dep = todo.pop()
        for f in dep.body_params:
            if not isinstance(f.field_info, params.Form):
                return f.field_info.annotation
        todo.extend(dep.dependencies)
    return None

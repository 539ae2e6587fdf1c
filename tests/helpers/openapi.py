"""Walking the app's OpenAPI document: every operation with a concrete URL, and what its request body takes."""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

# a value each path parameter's type accepts (so the route is matched and its other inputs are looked at)
_PATH_VALUES = {"slug": "no-such-slug", "name": "nominal", "batch": "999999", "key_id": "999999", "fmt": "datcom"}


@dataclass(frozen=True)
class Operation:
    method: str  # lower case, as OpenAPI spells it
    path: str  # the template
    url: str  # the template with a value for each path parameter
    spec: dict[str, Any]

    def content(self) -> dict[str, Any]:
        return dict((self.spec.get("requestBody") or {}).get("content") or {})


def operations(schema: dict[str, Any]) -> Iterator[Operation]:
    """Every operation of the document, /healthz and /readyz included."""
    for path, ops in schema["paths"].items():
        url = re.sub(r"\{([^}]+)\}", lambda m: _PATH_VALUES.get(m.group(1), "1"), path)
        for method, spec in ops.items():
            yield Operation(method, path, url, spec)


def resolve(schema: dict[str, Any], node: dict[str, Any]) -> dict[str, Any]:
    """``node`` with its ``$ref`` (if any) followed within the document."""
    while "$ref" in node:
        name = node["$ref"].rsplit("/", 1)[-1]
        node = schema["components"]["schemas"][name]
    return node


def form_files(schema: dict[str, Any], op: Operation) -> list[str]:
    """The multipart fields of ``op`` that are files (``format: binary``)."""
    form = op.content().get("multipart/form-data")
    if form is None:
        return []
    props = resolve(schema, form["schema"]).get("properties", {})
    return [name for name, p in props.items() if resolve(schema, p).get("format") == "binary"]

"""One vocabulary: every option of a `stabdb` command that has an API counterpart is named as that route's query
parameter, form field or JSON field (`--vehicle-class` for `vehicle_class`, `--alpha-deg` for `alpha_deg`), the
older short spellings kept as aliases; the few options with no field of their own say why."""

from __future__ import annotations

from typing import Any

import pytest
import typer.main

from app.cli import cli
from app.main import create_app

COMMAND_ROUTE = {
    ("curve",): ("get", "/api/v1/curves"),
    ("interp",): ("get", "/api/v1/values/interpolate"),
    ("ingest",): ("post", "/api/v1/ingest"),
    ("rollback",): ("delete", "/api/v1/ingest/{batch}"),
    ("import", "datcom"): ("post", "/api/v1/import/{fmt}"),
    ("import", "daveml"): ("post", "/api/v1/import/{fmt}"),
    ("import", "avl"): ("post", "/api/v1/import/{fmt}"),
    ("export",): ("get", "/api/v1/export/{fmt}"),
    ("estimate",): ("post", "/api/v1/estimate/datcom"),
    ("modes",): ("post", "/api/v1/analysis/modes"),
    ("locus",): ("post", "/api/v1/analysis/root-locus"),
    ("sensitivity",): ("post", "/api/v1/analysis/sensitivity"),
    ("uncertainty",): ("post", "/api/v1/analysis/uncertainty"),
    ("response",): ("post", "/api/v1/analysis/response"),
    ("reduce",): ("post", "/api/v1/reduction/oscillation"),
    ("configurations", "create"): ("post", "/api/v1/configurations"),
    ("sources", "create"): ("post", "/api/v1/sources"),
    ("keys", "create"): ("post", "/api/v1/keys"),
    ("suspects", "list"): ("get", "/api/v1/derivatives/suspects"),
    ("suspects", "review"): ("post", "/api/v1/derivatives/suspects/{flag_id}/review"),
}
# Options of the command line's own, with what stands for them in the API.
CLI_ONLY = {
    "json": "the API answers JSON always", "csv": "format=csv", "request": "the whole request body from a file",
    "inline": "the whole request body from a file", "from_json": "the whole request body from a file",
    "server": "the URL of the API itself", "key": "the Authorization header", "output": "the response body",
    "lo": "range[0]", "hi": "range[1]", "nearest": "extrapolate=nearest (the flag of `stabdb interp`)",
    "all": "`stabdb export --all` dumps the whole store for `stabdb restore` (no route does); `stabdb suspects list "
           "--all` is `reviewed` left unset",
    "by": "who reviewed: the API takes it from the writer key's name",
    "allow_missing": "model.allow_missing", "case": "the deck's case number (the route takes one deck)",
    "datcom": "the Digital DATCOM executable: the server's setting STABDB_DATCOM, never a client's path",
}


def _names(node: Any, spec: dict[str, Any], out: set[str]) -> set[str]:
    """Every property name reachable from ``node`` (through $ref), and every parameter name."""
    if isinstance(node, dict):
        ref = node.get("$ref", "")
        if ref.startswith("#/components/schemas/") and ref not in out:
            out.add(ref)  # visited
            _names(spec["components"]["schemas"].get(ref.rsplit("/", 1)[-1], {}), spec, out)  # else in $defs, walked
        out.update(node.get("properties", {}))
        for p in node.get("parameters", []):
            out.add(p["name"])
        for v in node.values():
            _names(v, spec, out)
    elif isinstance(node, list):
        for v in node:
            _names(v, spec, out)
    return out


def _commands() -> dict[tuple[str, ...], Any]:
    root = typer.main.get_command(cli)
    found: dict[tuple[str, ...], Any] = {}
    for name, cmd in root.commands.items():  # type: ignore[attr-defined]
        for sub, c in (cmd.commands.items() if hasattr(cmd, "commands") else [(None, cmd)]):
            found[(name, sub) if sub else (name,)] = c
    return found


OPENAPI = create_app().openapi()


@pytest.mark.parametrize("words", sorted(COMMAND_ROUTE), ids=" ".join)
def test_each_option_is_named_as_its_routes_field(words: tuple[str, ...]) -> None:
    method, path = COMMAND_ROUTE[words]
    fields = _names(OPENAPI["paths"][path][method], OPENAPI, set())
    command = _commands()[words]
    wrong = {}
    for p in command.params:
        if p.param_type_name != "option" or p.name == "help":
            continue
        name = p.opts[0].lstrip("-").replace("-", "_")
        if name not in fields and name not in CLI_ONLY:
            wrong[p.opts[0]] = sorted(f for f in fields if f[:3] == name[:3])
    assert not wrong, f"{' '.join(words)}: options not named as a field of {method.upper()} {path}: {wrong}"


def test_every_command_with_options_that_has_a_route_is_listed() -> None:
    store_commands = {("serve",), ("seed",), ("restore",), ("db", "upgrade"), ("db", "downgrade"), ("keys", "list"),
                      ("keys", "bootstrap"), ("keys", "revoke"), ("configurations", "list"), ("configurations", "show"),
                      ("sources", "list"), ("sources", "show")}
    with_options = {w for w, c in _commands().items() if any(p.param_type_name == "option" and p.name != "help"
                                                            for p in c.params)}
    assert with_options - store_commands - set(COMMAND_ROUTE) == set()


def test_the_old_spellings_still_work() -> None:
    modes = _commands()[("modes",)]
    opts = {o for p in modes.params for o in p.opts}
    assert {"--vehicle-class", "--class", "--alpha-deg", "--alpha", "--gamma-deg", "--gamma"} <= opts

"""``stabdb configurations`` and ``stabdb sources``: create, list and show what values are filed under.

The create commands take the API's own request fields as options (``vehicle_kind`` is ``--vehicle-kind``, ``s_ref``
``--s-ref``), built from the request schema itself (``ConfigurationIn``, ``SourceIn``), and validate through it, so
the command line and ``POST /api/v1/configurations`` / ``POST /api/v1/sources`` accept and refuse the same things
with the same messages. ``--from-json FILE`` takes a whole request body (a configuration's mass cases too); options
given beside it override its fields.
"""

from __future__ import annotations

import contextlib
import inspect
import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.table import Table

from app.cli.app import cli, err, out, refused

if TYPE_CHECKING:
    from pydantic import BaseModel

configurations_cli = typer.Typer(help="Configurations: the vehicles values are filed under", no_args_is_help=True)
cli.add_typer(configurations_cli, name="configurations", rich_help_panel="Data")
sources_cli = typer.Typer(help="Sources: where values come from (tunnel, DATCOM, CFD) and their provenance",
                          no_args_is_help=True)
cli.add_typer(sources_cli, name="sources", rich_help_panel="Data")


# The request fields a single option carries, with their help: every scalar field of ConfigurationIn and SourceIn
# but the slug (the argument). Typed here, not read from the schemas, so that ``stabdb --help`` does not import
# pydantic; tests/test_cli.py checks that they are exactly the schemas' fields.
CONFIGURATION_OPTIONS: dict[str, str] = {
    "name": "name (required)", "vehicle_kind": "aircraft|missile|flying_wing|wind_tunnel_model|rotorcraft|other "
    "(required)", "description": "free text", "s_ref": "reference area S [m^2] (required)",
    "b_ref": "lateral reference length b [m] (a missile: d) (required)",
    "c_ref": "longitudinal reference length c-bar [m] (a missile: d) (required)", "length": "body length [m]",
    "mrp_x": "moment reference point x [m] from the datum", "mrp_y": "[m]", "mrp_z": "[m]",
    "mrp_datum": "what the MRP coordinates are measured from",
}
SOURCE_OPTIONS: dict[str, str] = {
    "kind": "measured|estimated|cfd|illustrative (required)", "name": "name (required)",
    "facility": "tunnel, range or code", "method": "how the values were obtained", "citation": "reference",
    "date": "ISO date or year", "notes": "free text", "default_k": "reduced frequency k = ωℓ/2V of its values",
    "default_amplitude_deg": "oscillation amplitude [deg] of its values", "default_reynolds": "Reynolds number",
}


def option_name(field: str) -> str:
    """The command-line option of a request field: ``s_ref`` → ``--s-ref``."""
    return "--" + field.replace("_", "-")


def _create_command(options: dict[str, str], create: Callable[[dict[str, Any], set[str]], dict[str, Any]],
                    what: str) -> Callable[..., None]:
    """A Typer command whose options are the request's scalar fields (strings: the request schema parses and
    checks them, as the API does), the slug as its argument, and ``--from-json``."""

    def command(**given: Any) -> None:
        body: dict[str, Any] = {}
        source = given.pop("from_json")
        if source is not None:
            try:
                body = json.loads(Path(source).read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                err.print(f"usage: --from-json {source}: {exc}")
                raise typer.Exit(2) from exc
        options = {k: v for k, v in given.items() if v is not None}
        body.update(options)
        with refused():
            made = create(body, set(options) - {"slug"})
        err.print(f"{what} {made['slug']!r} created")
        print(json.dumps(made, indent=2, default=str))

    params = [inspect.Parameter("slug", inspect.Parameter.KEYWORD_ONLY,
                                annotation=Annotated[str, typer.Argument(help=f"the {what}'s slug (lower case, -)")])]
    params += [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None, annotation=Annotated[
        str | None, typer.Option(option_name(name), help=text)]) for name, text in options.items()]
    params.append(inspect.Parameter("from_json", inspect.Parameter.KEYWORD_ONLY, default=None, annotation=Annotated[
        Path | None, typer.Option("--from-json", help="a JSON request body, as the API takes it")]))
    command.__signature__ = inspect.Signature(params)  # type: ignore[attr-defined]
    command.__annotations__ = {p.name: p.annotation for p in params}
    command.__doc__ = f"Create a {what} with the API's fields (POST /api/v1/{what}s); prints it as JSON."
    return command


def _numbers(model: type[BaseModel], body: dict[str, Any], given: set[str]) -> dict[str, Any]:
    """The options' text as numbers where the request field is one (the schemas parse JSON strictly: "0.75" is not
    a number there); text that is not a number is left for the schema to refuse, naming the field."""
    out = dict(body)
    for name in given:
        if "float" in str(model.model_fields[name].annotation) and isinstance(out[name], str):
            with contextlib.suppress(ValueError):
                out[name] = float(out[name])
    return out


def _create_configuration(body: dict[str, Any], given: set[str]) -> dict[str, Any]:
    from app.configurations.schemas import ConfigurationIn, ConfigurationOut
    from app.configurations.service import create_configuration
    from app.db import session_scope

    data = ConfigurationIn.model_validate(_numbers(ConfigurationIn, body, given))  # the API's checks, before the store is touched
    with session_scope() as db:
        return ConfigurationOut.model_validate(create_configuration(db, data)).model_dump(mode="json")


def _create_source(body: dict[str, Any], given: set[str]) -> dict[str, Any]:
    from app.db import session_scope
    from app.sources.schemas import SourceIn, SourceOut
    from app.sources.service import create_source

    data = SourceIn.model_validate(_numbers(SourceIn, body, given))
    with session_scope() as db:
        return SourceOut.model_validate(create_source(db, data)).model_dump(mode="json")


configurations_cli.command("create")(_create_command(CONFIGURATION_OPTIONS, _create_configuration, "configuration"))
sources_cli.command("create")(_create_command(SOURCE_OPTIONS, _create_source, "source"))


@configurations_cli.command("list")
def configurations_list() -> None:
    """Every configuration: slug, name, kind and reference geometry (GET /api/v1/configurations)."""
    from app.configurations.service import list_configurations
    from app.db import session_scope

    table = Table("slug", "name", "vehicle_kind", "s_ref [m²]", "b_ref [m]", "c_ref [m]", "mass cases")
    with session_scope() as db:
        for c in list_configurations(db):
            table.add_row(c.slug, c.name, c.vehicle_kind, f"{c.s_ref:g}", f"{c.b_ref:g}", f"{c.c_ref:g}",
                          ", ".join(m.name for m in c.mass_cases))
    out.print(table)


@configurations_cli.command("show")
def configurations_show(slug: Annotated[str, typer.Argument(help="configuration slug")]) -> None:
    """One configuration as JSON, as GET /api/v1/configurations/{slug} answers it."""
    from app.configurations.schemas import ConfigurationOut
    from app.configurations.service import get_configuration
    from app.db import session_scope

    with refused(), session_scope() as db:
        print(ConfigurationOut.model_validate(get_configuration(db, slug)).model_dump_json(indent=2))


@sources_cli.command("list")
def sources_list() -> None:
    """Every source: slug, kind, name, facility, method (GET /api/v1/sources)."""
    from app.db import session_scope
    from app.sources.service import list_sources

    table = Table("slug", "kind", "name", "facility", "method")
    with session_scope() as db:
        for s in list_sources(db):
            table.add_row(s.slug, s.kind, s.name, s.facility, s.method)
    out.print(table)


@sources_cli.command("show")
def sources_show(slug: Annotated[str, typer.Argument(help="source slug")]) -> None:
    """One source as JSON, as GET /api/v1/sources/{slug} answers it."""
    from app.db import session_scope
    from app.sources.schemas import SourceOut
    from app.sources.service import get_source

    with refused(), session_scope() as db:
        print(SourceOut.model_validate(get_source(db, slug)).model_dump_json(indent=2))

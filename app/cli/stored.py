"""Commands on what is stored: export it (DAVE-ML, JSBSim, or the whole store), review its suspect values, roll an
ingest batch back."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from app.cli.app import JsonOpt, cli, err, out, refused
from app.cli.data import print_suspects


@cli.command("export", rich_help_panel="Data")
def export(
    fmt: Annotated[str | None, typer.Argument(help="daveml | jsbsim (or --all for the whole store)")] = None,
    configuration: Annotated[str | None, typer.Option(help="configuration slug")] = None,
    source: Annotated[str | None, typer.Option(help="source slug")] = None,
    output: Annotated[Path | None, typer.Option("--output", "-o", help="file to write (default: stdout)")] = None,
    everything: Annotated[bool, typer.Option("--all", help="dump the whole store losslessly (JSON Lines)")] = False,
) -> None:
    """Export one configuration/source as DAVE-ML 2.0 or JSBSim, or (--all) dump the whole store for `stabdb restore`."""
    from app.db import get_engine, session_scope
    from app.formats import service

    if everything:
        from app.backup import dump

        if output is None:
            counts = dump(get_engine(), sys.stdout)
        else:
            with output.open("w", encoding="utf-8") as fh:
                counts = dump(get_engine(), fh)
        err.print("dumped " + ", ".join(f"{n} {t}" for t, n in counts.items()))
        return
    if fmt not in ("daveml", "jsbsim") or not configuration or not source:
        err.print("usage: stabdb export daveml|jsbsim --configuration SLUG --source SLUG [-o FILE], or stabdb export --all")
        raise typer.Exit(2)
    with refused(prefix="error"), session_scope() as db:
        xml, notes = (service.export_daveml if fmt == "daveml" else service.export_jsbsim)(db, configuration, source)
    text = service.with_notes(xml, notes)
    if output is None:
        sys.stdout.write(text)
    else:
        output.write_text(text, encoding="utf-8")
        err.print(f"wrote {output}")
    for n in notes:
        err.print(f"note: {n}")


suspects_cli = typer.Typer(help="Suspect stored values (per degree, unconventional sign) and their review",
                           no_args_is_help=True)
cli.add_typer(suspects_cli, name="suspects", rich_help_panel="Data")


@suspects_cli.command("list")
def suspects_list(
    configuration: Annotated[str | None, typer.Option(help="configuration slug (default: every one)")] = None,
    show_all: Annotated[bool, typer.Option("--all", help="reviewed flags too")] = False,
    as_json: JsonOpt = False,
) -> None:
    """The α-sweeps the ingests flagged (open ones; --all: reviewed ones too), newest first."""
    from app.db import read_session_scope
    from app.derivatives.suspects import list_suspects

    with refused(as_json=as_json), read_session_scope() as db:
        flags = list_suspects(db, configuration, None if show_all else False)
    if as_json:
        print(json.dumps(flags, default=str))
    else:
        print_suspects(flags, f"{len(flags)} suspect series")


@suspects_cli.command("review")
def suspects_review(
    flag_id: Annotated[int, typer.Argument(help="flag id (stabdb suspects list)")],
    by: Annotated[str, typer.Option(help="who reviewed it (kept with the flag)")] = "cli",
    as_json: JsonOpt = False,
) -> None:
    """Mark a flag reviewed (who and when): analyses stop warning of it."""
    from app.db import session_scope
    from app.derivatives.suspects import review

    with refused(as_json=as_json), session_scope() as db:
        flag = review(db, flag_id, by)
    if as_json:
        print(json.dumps(flag, default=str))
    else:
        out.print(f"flag {flag['id']} ({flag['coefficient']} from {flag['source']}) reviewed by {flag['reviewed_by']} "
                  f"at {flag['reviewed_at']}")


@cli.command(rich_help_panel="Data")
def rollback(batch: int) -> None:
    """Roll an ingest batch back (its values go to the history, replaced values come back)."""
    from app.ingest.service import rollback_batch

    with refused():
        res = rollback_batch(batch)
    out.print(res)

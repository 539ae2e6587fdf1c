"""The ``stabdb`` command line. Every command honours STABDB_DATABASE_URL."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn
from rich.table import Table

from app.config import REPO_ROOT, get_settings

cli = typer.Typer(help="StabDB: stability-derivative store and analysis service", no_args_is_help=True,
                  pretty_exceptions_enable=False)
db_cli = typer.Typer(help="Database schema (Alembic)", no_args_is_help=True)
cli.add_typer(db_cli, name="db")
err = Console(stderr=True)
out = Console()


def _alembic_config() -> object:
    from alembic.config import Config

    cfg = Config(str(REPO_ROOT / "alembic.ini"))
    cfg.set_main_option("script_location", str(REPO_ROOT / "migrations"))
    return cfg


@db_cli.command("upgrade")
def db_upgrade(revision: str = "head") -> None:
    """Migrate the database to REVISION (default: head)."""
    from alembic import command

    command.upgrade(_alembic_config(), revision)  # type: ignore[arg-type]
    err.print(f"database at {revision}: {_redacted(get_settings().database_url)}")


@db_cli.command("downgrade")
def db_downgrade(revision: str = "base") -> None:
    """Migrate the database down to REVISION (default: base, i.e. empty)."""
    from alembic import command

    command.downgrade(_alembic_config(), revision)  # type: ignore[arg-type]


def _redacted(url: str) -> str:
    from sqlalchemy.engine import make_url

    return make_url(url).render_as_string(hide_password=True)


@cli.command()
def serve(host: str = "127.0.0.1", port: int = 8000, workers: int = 1, reload: bool = False) -> None:
    """Serve the API and the dashboard."""
    import uvicorn

    err.print(f"StabDB on http://{host}:{port}  (database {_redacted(get_settings().database_url)})")
    uvicorn.run("app.main:app", host=host, port=port, workers=workers, reload=reload, log_level="info")


@cli.command()
def seed(directory: Annotated[Path | None, typer.Option("--dir")] = None) -> None:
    """Load seed_data/ (configurations, sources, CSVs); running it again changes nothing."""
    from app.seed import load_seed

    reports = load_seed(directory or get_settings().seed_dir)
    failed = False
    for r in reports:
        err.print(f"{r.file_name}: {r.status} {r.message}")
        failed |= not r.ok
    raise typer.Exit(1 if failed else 0)


@cli.command()
def ingest(
    file: Annotated[Path, typer.Argument(exists=True, dir_okay=False, readable=True)],
    configuration: Annotated[str | None, typer.Option(help="configuration slug (wide files)")] = None,
    source: Annotated[str | None, typer.Option(help="source slug (wide files)")] = None,
    on_conflict: Annotated[str, typer.Option(help="reject | replace | skip")] = "reject",
    units: Annotated[str, typer.Option(help="per_rad | per_deg")] = "per_rad",
    angle_units: Annotated[str, typer.Option(help="deg | rad, for alpha_deg and beta_deg")] = "deg",
    axes: Annotated[str, typer.Option(help="body | stability, for rows without one")] = "body",
    dry_run: Annotated[bool, typer.Option("--dry-run", help="validate and report, write nothing")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="print the report as JSON on stdout")] = False,
) -> None:
    """Ingest a CSV file. Exit 0: committed (or clean dry run); 1: rejected; 2: usage error."""
    from app.errors import AppError
    from app.ingest.service import ingest_file
    from app.ingest.validate import IngestOptions

    opts = IngestOptions(configuration=configuration, source=source, on_conflict=on_conflict, units=units,
                         angle_units=angle_units, axes=axes, dry_run=dry_run)
    try:
        opts.check()
    except AppError as exc:
        err.print(f"usage: {exc.message}")
        raise typer.Exit(2) from exc
    try:
        with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), console=err,
                      transient=True, disable=as_json or not err.is_terminal) as bar, file.open("rb") as fh:
            task = bar.add_task("rows 0", total=None)
            done = [0]

            def tick(n: int) -> None:
                done[0] += n
                bar.update(task, description=f"rows {done[0]:,}")

            report = ingest_file(fh, file.name, opts, created_by="cli", progress=tick)
    except AppError as exc:
        if as_json:
            print(json.dumps({"status": "rejected", "message": exc.message, "errors": exc.details}))
        else:
            err.print(f"rejected: {exc.message}")
        raise typer.Exit(1) from exc
    if as_json:
        print(json.dumps(report.as_dict(), default=str))
    else:
        _print_report(report)
    raise typer.Exit(0 if report.ok else 1)


def _print_report(report: object) -> None:
    from app.ingest.service import IngestReport

    assert isinstance(report, IngestReport)
    console = out if report.ok else err
    console.print(f"{report.file_name}: {report.status} — {report.message} "
                  f"({report.rows_total:,} rows, {report.elapsed_s:.2f} s)")
    if report.errors:
        t = Table("line", "column", "value", "message", title=f"{report.error_count} error(s)")
        for e in report.errors[:50]:
            t.add_row(str(e.get("line")), str(e.get("column") or ""), repr(e.get("value")), e["message"])
        err.print(t)


@cli.command()
def rollback(batch: int) -> None:
    """Roll an ingest batch back (its values go to the history, replaced values come back)."""
    from app.errors import AppError
    from app.ingest.service import rollback_batch

    try:
        res = rollback_batch(batch)
    except AppError as exc:
        err.print(f"refused: {exc.message}")
        raise typer.Exit(1) from exc
    out.print(res)


def main() -> None:
    try:
        cli()
    except KeyboardInterrupt:
        sys.exit(130)

"""Commands that move data in: CSV and Parquet ingest; and how an ingest's report and suspect values are printed
(shared by the commands of ``app.cli.imports`` and ``app.cli.stored``)."""

from __future__ import annotations

import hashlib
import json
import threading
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn
from rich.table import Table

from app.cli.app import arrow_without_pandas, cli, err, out, refused

if TYPE_CHECKING:  # the ingest services load SQLAlchemy: only when a command runs
    from app.ingest.report import IngestReport


@cli.command(rich_help_panel="Data")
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
    server: Annotated[str | None, typer.Option(envvar="STABDB_SERVER", help=(
        "a running StabDB server (http://host:port): the file goes to its POST /api/v1/ingest/stream and its resident "
        "ingest process does the work as the file arrives, instead of this process writing to STABDB_DATABASE_URL"
    ))] = None,
    key: Annotated[str | None, typer.Option(envvar="STABDB_KEY", help="writer key for --server")] = None,
) -> None:
    """Ingest a CSV or Parquet file. Exit 0: committed (or clean dry run); 1: rejected; 2: usage error."""
    if server is not None:  # `--json` with nothing else unusual never gets here (app/cli/quick.py)
        from app.cli.quick import ingest_remote, remote_fields

        fields = remote_fields({"on_conflict": on_conflict, "units": units, "angle_units": angle_units, "axes": axes,
                                "dry_run": dry_run, "configuration": configuration, "source": source})
        raise typer.Exit(ingest_remote(server, file, fields, key, as_json, print_report))
    sha256 = _hash_in_background(file)  # while the services below are imported
    arrow_without_pandas()
    from app.ingest.options import IngestOptions
    from app.ingest.service import ingest_file

    opts = IngestOptions(configuration=configuration, source=source, on_conflict=on_conflict, units=units,
                         angle_units=angle_units, axes=axes, dry_run=dry_run)
    with refused(code=2, prefix="usage"):
        opts.check()
    with refused(prefix="rejected", as_json=as_json), \
            Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), console=err,
                     transient=True, disable=as_json or not err.is_terminal) as bar, file.open("rb") as fh:
        task = bar.add_task("rows 0", total=None)
        done = [0]

        def tick(n: int) -> None:
            done[0] += n
            bar.update(task, description=f"rows {done[0]:,}")

        report = ingest_file(fh, file.name, opts, created_by="cli", progress=tick, sha256=sha256())
    _answer(report, as_json)


def _answer(report: IngestReport, as_json: bool) -> NoReturn:
    """An ingest's report on stdout (JSON, or the table) and its exit code: 0 committed or clean, 1 rejected."""
    if as_json:
        print(json.dumps(report.as_dict(), default=str))
    else:
        print_report(report)
    raise typer.Exit(0 if report.ok else 1)


def _hash_in_background(path: Path) -> Callable[[], str]:
    """Start the file's SHA-256 on a thread (hashlib and file reads release the GIL), so that hashing a large file
    overlaps the imports a command pays at start-up (``bench/ingest_bench.py --big-rows 0``); the returned
    function waits for the digest."""
    result: list[str] = []

    def run() -> None:
        h = hashlib.sha256()
        with path.open("rb") as fh:
            while block := fh.read(1 << 20):
                h.update(block)
        result.append(h.hexdigest())

    worker = threading.Thread(target=run, name="stabdb-hash", daemon=True)
    worker.start()

    def digest() -> str:
        worker.join()
        if not result:
            raise OSError(f"{path}: could not be read")
        return result[0]

    return digest


def print_report(report: object) -> None:
    """An ingest's (or an import's) report as a line, its errors and its suspect series as tables."""
    from app.ingest.report import IngestReport

    assert isinstance(report, IngestReport)
    console = out if report.ok else err
    console.print(f"{report.file_name}: {report.status} — {report.message} "
                  f"({report.rows_total:,} rows, {report.elapsed_s:.2f} s)")
    if report.errors:
        t = Table("line", "column", "value", "message", title=f"{report.error_count} error(s)")
        for e in report.errors[:50]:
            t.add_row(str(e.get("line")), str(e.get("column") or ""), repr(e.get("value")), e["message"])
        err.print(t)
    if report.suspects:
        print_suspects(report.suspects, f"{len(report.suspects)} suspect series (stabdb suspects review ID if right)")


def print_suspects(flags: list[dict[str, object]], title: str) -> None:
    """Suspect-value flags as a table on stdout."""
    t = Table("id", "configuration", "source", "coefficient", "mach", "β [deg]", "check", "ratio", "reason",
              "reviewed", title=title)
    for f in flags:
        ratio = f.get("ratio")
        t.add_row(str(f.get("id") or "—"), str(f.get("configuration")), str(f.get("source")), str(f["coefficient"]),
                  f"{f['mach']:g}", f"{f['beta_deg']:g}", str(f["check"]),
                  f"{ratio:.4g}" if isinstance(ratio, float) else "", str(f["reason"]),
                  f"{f['reviewed_by']} {f['reviewed_at']}" if f.get("reviewed_at") else "")
    out.print(t)

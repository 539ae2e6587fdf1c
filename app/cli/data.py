"""Commands that move data in and out: CSV ingest, file imports, exports, rollback, curves and lookups."""

from __future__ import annotations

import hashlib
import json
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NoReturn

import typer
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn
from rich.table import Table

from app.cli.app import JsonOpt, arrow_without_pandas, cli, err, out, refused

if TYPE_CHECKING:  # the import services load SQLAlchemy: only when a command runs
    from app.formats.common import ImportResult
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
        raise typer.Exit(ingest_remote(server, file, fields, key, as_json, _print_report))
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
        _print_report(report)
    raise typer.Exit(0 if report.ok else 1)


def _hash_in_background(path: Path) -> Callable[[], str]:
    """Start the file's SHA-256 on a thread (hashlib and file reads release the GIL), so that hashing a large file
    overlaps the ~0.5 s of imports a command pays at start-up; the returned function waits for the digest."""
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


import_cli = typer.Typer(help="Import Digital DATCOM output, DAVE-ML models and AVL ST output", no_args_is_help=True)
cli.add_typer(import_cli, name="import", rich_help_panel="Data")


def _import(fmt: str, file: Path, configuration: str | None, source: str | None, on_conflict: str, dry_run: bool,
            as_json: bool, kind: str | None = None, length_unit: str = "m", axes: str | None = None) -> None:
    arrow_without_pandas()
    from app.formats.service import IMPORTERS, ImportOptions

    _check_on_conflict(on_conflict)
    if axes not in (None, "body", "stability"):
        err.print(f"usage: --axes must be body or stability, not {axes!r}")
        raise typer.Exit(2)
    opts = ImportOptions(configuration=configuration, source=source, on_conflict=on_conflict, dry_run=dry_run,
                         kind=kind, length_unit=length_unit, axes=axes)
    _report_import(lambda: IMPORTERS[fmt](file.read_bytes(), file.name, opts, "cli"), as_json)


def _check_on_conflict(on_conflict: str) -> None:
    """A usage error (exit 2) unless ``--on-conflict`` is one of the policies (checked before any import)."""
    if on_conflict not in ("reject", "replace", "skip"):
        err.print(f"usage: --on-conflict must be reject, replace or skip, not {on_conflict!r}")
        raise typer.Exit(2)


def _report_import(run: Callable[[], ImportResult], as_json: bool) -> None:
    """Run an import (or an estimate) and report it as ``stabdb import`` does: exit 0 committed or dry run, 1
    rejected, 2 a usage error (an unknown slug option and the like)."""
    from app.errors import AppError

    try:
        result = run()
    except AppError as exc:
        if as_json:
            print(json.dumps({"status": "rejected", "message": exc.message, "errors": exc.details}))
        else:
            err.print(f"rejected: {exc.message}")
        code = 2 if exc.__class__.__name__ == "Invalid" and any(
            d.get("field") in ("configuration", "length_unit", "kind", "case", "engine") for d in exc.details) else 1
        raise typer.Exit(code) from exc
    if as_json:
        print(json.dumps(result.as_dict(), default=str))
    else:
        _print_report(result.report)
        if result.ok:
            out.print(f"configuration(s): {', '.join(result.configurations)}; source(s): {', '.join(result.sources)}")
        for n in result.notes:
            err.print(f"note: {n}")
    raise typer.Exit(0 if result.ok else 1)


@cli.command(rich_help_panel="Data")
def estimate(
    deck: Annotated[Path, typer.Argument(exists=True, dir_okay=False, readable=True, help=(
        "Digital DATCOM input deck, or a Digital DATCOM output (its input echo is the deck)"))],
    configuration: Annotated[str | None, typer.Option(help="configuration slug (created from the deck when new)")] = None,
    source: Annotated[str | None, typer.Option(help="source slug for the estimate (created when new)")] = None,
    case: Annotated[int | None, typer.Option(min=1, help="the deck's case to estimate (needed when several)")] = None,
    on_conflict: Annotated[str, typer.Option(help="reject | replace | skip")] = "reject",
    dry_run: Annotated[bool, typer.Option("--dry-run", help="answer the tables, store nothing")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="print the report as JSON on stdout")] = False,
    engine: Annotated[str, typer.Option(help="stabdb (our DATCOM methods) | digital-datcom (the program, run on "
                                             "the deck) | both (two estimated sources)")] = "stabdb",
    datcom: Annotated[Path | None, typer.Option(dir_okay=False, help="the Digital DATCOM executable (default: the "
                                                                     "setting STABDB_DATCOM)")] = None,
) -> None:
    """Estimate a deck's derivatives by the DATCOM methods (or by Digital DATCOM itself) and store them as an
    estimated source. Exit 0 committed (or dry run), 1 rejected, 2 usage error."""
    _check_on_conflict(on_conflict)
    from app.config import get_settings
    from app.estimates.digital_datcom import ENGINES, NOT_CONFIGURED

    if engine not in ENGINES:
        err.print(f"usage: --engine must be {', '.join(ENGINES)}, not {engine!r}")
        raise typer.Exit(2)
    exe = datcom or get_settings().datcom
    if engine != "stabdb" and exe is None:
        err.print(f"usage: --engine {engine}: {NOT_CONFIGURED}")
        raise typer.Exit(2)
    arrow_without_pandas()
    from app.estimates.service import estimate_deck
    from app.formats.service import ImportOptions

    opts = ImportOptions(configuration=configuration, source=source, on_conflict=on_conflict, dry_run=dry_run)
    timeout = get_settings().datcom_timeout_s
    _report_import(lambda: estimate_deck(deck.read_bytes(), deck.name, opts, "cli", case, engine, exe, timeout),
                   as_json)


FileArg = Annotated[Path, typer.Argument(exists=True, dir_okay=False, readable=True)]
ConfOpt = Annotated[str | None, typer.Option(help="configuration slug (created from the file when new)")]
SrcOpt = Annotated[str | None, typer.Option(help="source slug (created when new)")]
ConflictOpt = Annotated[str, typer.Option(help="reject | replace | skip")]
DryOpt = Annotated[bool, typer.Option("--dry-run", help="parse and validate, write nothing")]
JsonReportOpt = Annotated[bool, typer.Option("--json", help="print the report as JSON on stdout")]


@import_cli.command("datcom")
def import_datcom(file: FileArg, configuration: ConfOpt = None, source: SrcOpt = None, on_conflict: ConflictOpt = "reject",
                  dry_run: DryOpt = False, as_json: JsonReportOpt = False) -> None:
    """Digital DATCOM print output (for006.dat). Exit 0 committed, 1 rejected, 2 usage error."""
    _import("datcom", file, configuration, source, on_conflict, dry_run, as_json)


@import_cli.command("daveml")
def import_daveml(file: FileArg, configuration: ConfOpt = None, source: SrcOpt = None, on_conflict: ConflictOpt = "reject",
                  dry_run: DryOpt = False, as_json: JsonReportOpt = False,
                  axes: Annotated[str | None, typer.Option(
                      help="body | stability: axes of outputs the file declares none for")] = None) -> None:
    """A DAVE-ML 2.0 model (AIAA S-119): tables over α, β, Mach; build-ups sampled; checkData run first."""
    _import("daveml", file, configuration, source, on_conflict, dry_run, as_json, axes=axes)


@import_cli.command("avl")
def import_avl(file: FileArg, configuration: ConfOpt = None, source: SrcOpt = None, on_conflict: ConflictOpt = "reject",
               dry_run: DryOpt = False, as_json: JsonReportOpt = False,
               kind: Annotated[str | None, typer.Option(help="cfd (default) | estimated")] = None,
               length_unit: Annotated[str, typer.Option(help="unit of the file's Sref, Cref, Bref: m ft in cm mm")] = "m",
               ) -> None:
    """AVL's ST (stability derivatives) output for one run case."""
    _import("avl", file, configuration, source, on_conflict, dry_run, as_json, kind, length_unit)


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


def _print_report(report: object) -> None:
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
        _print_suspects(report.suspects, f"{len(report.suspects)} suspect series (stabdb suspects review ID if right)")


def _print_suspects(flags: list[dict[str, object]], title: str) -> None:
    t = Table("id", "configuration", "source", "coefficient", "mach", "β [deg]", "check", "ratio", "reason",
              "reviewed", title=title)
    for f in flags:
        ratio = f.get("ratio")
        t.add_row(str(f.get("id") or "—"), str(f.get("configuration")), str(f.get("source")), str(f["coefficient"]),
                  f"{f['mach']:g}", f"{f['beta_deg']:g}", str(f["check"]),
                  f"{ratio:.4g}" if isinstance(ratio, float) else "", str(f["reason"]),
                  f"{f['reviewed_by']} {f['reviewed_at']}" if f.get("reviewed_at") else "")
    out.print(t)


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
        _print_suspects(flags, f"{len(flags)} suspect series")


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




@cli.command(rich_help_panel="Data")
def curve(
    configuration: Annotated[str, typer.Argument(help="configuration slug")],
    coefficient: Annotated[list[str], typer.Argument(help="canonical name(s), or DATCOM's, AVL's or JSBSim's spelling")],
    mach: Annotated[float | None, typer.Option(help="Mach number")] = None,
    beta: Annotated[float, typer.Option("--beta-deg", "--beta", help="sideslip [deg]")] = 0.0,
    alpha: Annotated[float | None, typer.Option("--alpha-deg", "--alpha",
                                                help="α [deg], fixed when --x is not alpha_deg")] = None,
    x: Annotated[str, typer.Option(help="alpha_deg | mach | beta_deg | offset_x | offset_y | offset_z")] = "alpha_deg",
    source: Annotated[list[str] | None, typer.Option(help="source slug (repeat)")] = None,
    units: Annotated[str, typer.Option(help="per_rad | per_deg")] = "per_rad",
    axes: Annotated[str, typer.Option(help="stored | body | stability")] = "stored",
    as_csv: Annotated[bool, typer.Option("--csv", help="print CSV")] = False,
) -> None:
    """A derivative curve from the store, one column per source (GET /api/v1/curves)."""
    from app import registry
    from app.db import session_scope
    from app.query.curves import CurveQuery, curves
    from app.query.files import curves_csv

    names = tuple(registry.as_canonical(c) for c in coefficient)  # DATCOM's CMA, AVL's Cma: Cm_alpha
    q = CurveQuery(configuration=configuration, coefficients=names, mach=mach, beta_deg=beta, alpha_deg=alpha,
                   offset=(None, None, None), sources=tuple(source) if source else None, x=x, units=units, axes=axes)
    with refused(), session_scope() as db:
        result = curves(db, q)
    if as_csv:
        print(curves_csv(result), end="")
        return
    for s in result.series:
        t = Table(x, "value", "uncertainty", "batch", title=f"{s.coefficient} — {s.source} ({s.kind}, {s.axes}, {s.units})")
        for p in s.points:
            unc = "" if p.uncertainty is None else f"{p.uncertainty:.4g}"
            t.add_row(f"{getattr(p, x):g}", f"{p.value:.6g}", unc, str(p.batch))
        out.print(t)
    if not result.series:
        err.print("no stored values match")
        for n in result.nearest:
            err.print(f"  {n.source} stores {n.field} " + ", ".join(f"{v:g}" for v in n.stored)
                      + (f" (nearest to {n.asked:g})" if n.asked is not None else ""))
        raise typer.Exit(1)


@cli.command(rich_help_panel="Data")
def interp(
    configuration: Annotated[str, typer.Argument(help="configuration slug")],
    coefficient: Annotated[str, typer.Argument(help="canonical name, or DATCOM's, AVL's or JSBSim's spelling")],
    mach: Annotated[float, typer.Option(help="Mach number")],
    alpha: Annotated[float, typer.Option("--alpha-deg", "--alpha", help="angle of attack [deg]")],
    beta: Annotated[float, typer.Option("--beta-deg", "--beta", help="sideslip [deg]")] = 0.0,
    sources: Annotated[str | None, typer.Option(help="source precedence, comma-separated")] = None,
    nearest: Annotated[bool, typer.Option(help="clamp outside the data instead of refusing")] = False,
    as_json: JsonOpt = False,
) -> None:
    """A coefficient interpolated at (Mach, α, β) with its provenance (GET /api/v1/values/interpolate)."""
    from app.db import session_scope
    from app.derivatives.lookup import Condition
    from app.derivatives.service import interpolate_value

    with refused(), session_scope() as db:
        res = interpolate_value(db, configuration, coefficient, Condition(mach, alpha, beta, None),
                                [s for s in sources.split(",") if s] if sources else None, nearest)
    if as_json:
        print(res.model_dump_json())
        return
    unc = "" if res.uncertainty is None else f" ± {res.uncertainty:.4g}"
    out.print(f"{coefficient} = {res.value:.6g}{unc}  from {res.source} ({res.kind}, {res.axes} axes)"
              + (f"  extrapolated in {', '.join(res.extrapolated)}" if res.extrapolated else ""))
    t = Table("mach", "alpha_deg", "beta_deg", "value", "weight", "batch", title="stored points used")
    for p in res.points_used:
        at = "any" if p.mach is None else f"{p.mach:g}"  # None: a Mach-independent table
        t.add_row(at, f"{p.alpha_deg:g}", f"{p.beta_deg:g}", f"{p.value:.6g}", f"{p.weight:.4f}", str(p.batch))
    out.print(t)


# Options every analysis command shares (a stored model by configuration and condition, or a request file).

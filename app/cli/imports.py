"""Commands that bring files in through the importers: ``stabdb import datcom|daveml|avl`` and ``stabdb estimate``
(a deck through the DATCOM methods or Digital DATCOM)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from app.cli.app import arrow_without_pandas, cli, err, out
from app.cli.data import print_report

if TYPE_CHECKING:  # the import services load SQLAlchemy: only when a command runs
    from app.formats.common import ImportResult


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
        print_report(result.report)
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

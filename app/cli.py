"""The ``stabdb`` command line. Every command honours STABDB_DATABASE_URL."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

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
def restore(file: Annotated[Path, typer.Argument(exists=True, dir_okay=False, readable=True)]) -> None:
    """Load a `stabdb export --all` dump into an empty, migrated store (one transaction; refused otherwise)."""
    from app.backup import restore as do_restore
    from app.db import get_engine
    from app.errors import AppError

    try:
        with file.open(encoding="utf-8") as fh:
            counts = do_restore(get_engine(), fh)
    except AppError as exc:
        err.print(f"refused: {exc.message}")
        raise typer.Exit(1) from exc
    err.print("restored " + ", ".join(f"{n} {t}" for t, n in counts.items()))


keys_cli = typer.Typer(help="API keys (access control)", no_args_is_help=True)
cli.add_typer(keys_cli, name="keys")


@keys_cli.command("create")
def keys_create(role: Annotated[str, typer.Option(help="reader | writer | admin")],
                name: Annotated[str, typer.Option(help="who or what uses the key")] = "") -> None:
    """Create a key; it is printed once, alone on the last line of stdout (only its hash is stored)."""
    from app.auth.models import ROLES
    from app.auth.service import create_key
    from app.db import session_scope

    if role not in ROLES:
        err.print(f"usage: --role must be one of {', '.join(ROLES)}, not {role!r}")
        raise typer.Exit(2)
    with session_scope() as db:
        row, key = create_key(db, role, name)
    print(f"# key {row.id} ({row.role}{', ' + row.name if row.name else ''}); store it now, it is not shown again")
    print(key)


@keys_cli.command("list")
def keys_list() -> None:
    """List keys (id, role, name, prefix, created, revoked)."""
    from app.auth.service import list_keys
    from app.db import session_scope

    table = Table("id", "role", "name", "prefix", "created", "revoked")
    with session_scope() as db:
        for k in list_keys(db):
            table.add_row(str(k.id), k.role, k.name, k.prefix + "…", str(k.created_at), str(k.revoked_at or ""))
    out.print(table)


@keys_cli.command("revoke")
def keys_revoke(key_id: int) -> None:
    """Revoke a key: it stops working at once."""
    from app.auth.service import revoke_key
    from app.db import session_scope
    from app.errors import AppError

    try:
        with session_scope() as db:
            revoke_key(db, key_id)
    except AppError as exc:
        err.print(f"error: {exc.message}")
        raise typer.Exit(1) from exc
    err.print(f"key {key_id} revoked")


@cli.command()
def serve(host: str = "127.0.0.1", port: int = 8000, workers: int = 1, reload: bool = False) -> None:
    """Serve the API and the dashboard. Refuses to start with writes open (open-local) on a non-loopback address."""
    import uvicorn

    from app.auth.service import is_loopback

    settings = get_settings()
    if settings.write_auth == "open-local":
        if not is_loopback(host if host != "localhost" else "127.0.0.1"):
            err.print(f"refusing to serve on {host}: STABDB_WRITE_AUTH=open-local opens writes without a key; "
                      "use STABDB_WRITE_AUTH=required (and `stabdb keys create`) on a non-loopback address")
            raise typer.Exit(2)
        err.print("[bold yellow]development mode: writes from 127.0.0.1 need no key (STABDB_WRITE_AUTH=open-local)[/]")

    err.print(f"StabDB on http://{host}:{port}  (database {_redacted(get_settings().database_url)})")
    uvicorn.run("app.main:app", host=host, port=port, workers=workers, reload=reload, log_level="info",
                log_config=log_config(), access_log=False)  # stabdb.access replaces uvicorn's access lines


def log_config() -> dict[str, Any]:
    """uvicorn's logging plus ours: one JSON line per request on stderr (logger stabdb.access), the rest plain."""
    import copy

    from uvicorn.config import LOGGING_CONFIG

    cfg = copy.deepcopy(LOGGING_CONFIG)
    cfg["formatters"]["json_line"] = {"format": "%(message)s"}
    cfg["handlers"]["stabdb_access"] = {"class": "logging.StreamHandler", "formatter": "json_line",
                                        "stream": "ext://sys.stderr"}
    cfg["loggers"]["stabdb.access"] = {"handlers": ["stabdb_access"], "level": "INFO", "propagate": False}
    cfg["loggers"]["stabdb"] = {"handlers": ["default"], "level": "INFO", "propagate": False}
    return cfg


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


import_cli = typer.Typer(help="Import Digital DATCOM output, DAVE-ML models and AVL ST output", no_args_is_help=True)
cli.add_typer(import_cli, name="import")


def _import(fmt: str, file: Path, configuration: str | None, source: str | None, on_conflict: str, dry_run: bool,
            as_json: bool, kind: str | None = None, length_unit: str = "m", axes: str | None = None) -> None:
    from app.errors import AppError
    from app.formats.service import IMPORTERS, ImportOptions

    if on_conflict not in ("reject", "replace", "skip"):
        err.print(f"usage: --on-conflict must be reject, replace or skip, not {on_conflict!r}")
        raise typer.Exit(2)
    if axes not in (None, "body", "stability"):
        err.print(f"usage: --axes must be body or stability, not {axes!r}")
        raise typer.Exit(2)
    opts = ImportOptions(configuration=configuration, source=source, on_conflict=on_conflict, dry_run=dry_run,
                         kind=kind, length_unit=length_unit, axes=axes)
    try:
        result = IMPORTERS[fmt](file.read_bytes(), file.name, opts, "cli")
    except AppError as exc:
        if as_json:
            print(json.dumps({"status": "rejected", "message": exc.message, "errors": exc.details}))
        else:
            err.print(f"rejected: {exc.message}")
        code = 2 if exc.__class__.__name__ == "Invalid" and any(
            d.get("field") in ("configuration", "length_unit", "kind") for d in exc.details) else 1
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


@cli.command("export")
def export(
    fmt: Annotated[str | None, typer.Argument(help="daveml | jsbsim (or --all for the whole store)")] = None,
    configuration: Annotated[str | None, typer.Option(help="configuration slug")] = None,
    source: Annotated[str | None, typer.Option(help="source slug")] = None,
    output: Annotated[Path | None, typer.Option("--output", "-o", help="file to write (default: stdout)")] = None,
    everything: Annotated[bool, typer.Option("--all", help="dump the whole store losslessly (JSON Lines)")] = False,
) -> None:
    """Export one configuration/source as DAVE-ML 2.0 or JSBSim, or (--all) dump the whole store for `stabdb restore`."""
    from app.db import get_engine, session_scope
    from app.errors import AppError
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
    try:
        with session_scope() as db:
            xml, notes = (service.export_daveml if fmt == "daveml" else service.export_jsbsim)(db, configuration, source)
    except AppError as exc:
        err.print(f"error: {exc.message}")
        raise typer.Exit(1) from exc
    text = service.with_notes(xml, notes)
    if output is None:
        sys.stdout.write(text)
    else:
        output.write_text(text, encoding="utf-8")
        err.print(f"wrote {output}")
    for n in notes:
        err.print(f"note: {n}")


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


@cli.command()
def modes(
    configuration: Annotated[str | None, typer.Option(help="configuration slug (stored model)")] = None,
    mach: Annotated[float | None, typer.Option(help="Mach number")] = None,
    altitude: AltitudeOpt = None,
    alpha: Annotated[float | None, typer.Option("--alpha", help="reference α [deg]; omitted: solved from stored CL")] = None,
    load_factor: Annotated[float, typer.Option(help="n of a level coordinated turn")] = 1.0,
    gamma: Annotated[float, typer.Option(help="climb angle [deg]")] = 0.0,
    mass_case: Annotated[str | None, typer.Option(help="mass case name")] = None,
    sources: Annotated[str | None, typer.Option(help="source precedence, comma-separated slugs")] = None,
    inline: Annotated[Path | None, typer.Option(help="JSON file with a whole modes request (inline or stored)")] = None,
    vehicle_class: Annotated[str | None, typer.Option("--class", help="MIL-F-8785C class (I, II, II-L, II-C, III, IV)")] = None,
    category: Annotated[str | None, typer.Option(help="MIL-F-8785C flight-phase category (A, B, C)")] = None,
    assume_zero: Annotated[list[str] | None, typer.Option("--assume-zero", help="a derivative to take as zero where "
                                                          "nothing gives it (repeat)")] = None,
    allow_missing: Annotated[bool, typer.Option("--allow-missing", help="accept a model lacking decisive derivatives "
                                                "(every mode they affect is then flagged)")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="print the API's JSON answer")] = False,
) -> None:
    """Modal analysis (the same computation as POST /api/v1/analysis/modes), printed as a mode table."""
    from pydantic import ValidationError

    from app.analysis.service import modes as run_modes
    from app.errors import AppError

    if inline is not None:
        request = json.loads(inline.read_text(encoding="utf-8"))
    elif configuration is not None:
        request = {"stored": {"configuration": configuration, "mass_case": mass_case,
                              "condition": {"mach": mach, "altitude": altitude},
                              "motion": {"alpha_deg": alpha, "load_factor": load_factor, "gamma_deg": gamma},
                              "sources": sources.split(",") if sources else None}}
    else:
        err.print("give --configuration (with --mach and --altitude) or --inline FILE")
        raise typer.Exit(2)
    if vehicle_class and category:
        request["criteria"] = {"vehicle_class": vehicle_class, "category": category}
    if assume_zero or allow_missing:
        model = request.get("stored") or request.get("inline")
        if isinstance(model, dict):
            model["assume_zero"] = [*model.get("assume_zero", []), *(assume_zero or [])]
            model["allow_missing"] = model.get("allow_missing", False) or allow_missing
    try:
        result = run_modes(request)
    except ValidationError as exc:
        for e in exc.errors():
            err.print(f"{'.'.join(str(p) for p in e['loc'])}: {e['msg']}")
        raise typer.Exit(2) from exc
    except AppError as exc:
        err.print(f"refused: {exc.message}")
        raise typer.Exit(1) from exc
    if as_json:
        print(result.model_dump_json())
        return
    t = Table("mode", "eigenvalue [1/s]", "ω_n [rad/s]", "ζ", "period [s]", "T½ / T2 [s]", "C½", "long. share",
              title=f"modes at V = {result.trim.V:.1f} m/s, α0 = {result.trim.alpha_deg:.2f}°, φ0 = {result.trim.phi_deg:.1f}°")

    def fmt(x: float | None, spec: str = ".4g") -> str:
        return "—" if x is None else format(x, spec)

    for w in result.warnings:  # above the table, not after it
        err.print("warning: " + w)
    for m in result.modes:
        lam = f"{m.eigenvalue.re:.4g} ± {m.eigenvalue.im:.4g}j" if m.eigenvalue.im else f"{m.eigenvalue.re:.4g}"
        half = fmt(m.t_half) if m.t_half is not None else (f"T2 {fmt(m.t_double)}" if m.t_double is not None else "—")
        name = m.name + (f" (~{m.resembles})" if m.resembles else "") + (" aperiodic" if m.aperiodic else "")
        t.add_row(name + (" [!]" if m.warnings else ""), lam, fmt(m.wn), fmt(m.zeta, ".3f"), fmt(m.period), half,
                  fmt(m.cycles_to_half, ".3g"), f"{m.longitudinal_participation:.2f}")
    out.print(t)
    for m in result.modes:
        for w in m.warnings:
            out.print(f"[!] {m.name}: {w}")
    for v in result.criteria:
        level = f"level {v.level}; " if v.level is not None else ""
        out.print(f"{'PASS' if v.passed else 'FAIL'}  {v.criterion}: {fmt(v.value)} ({level}{v.limits})")
    if result.assumed_zero:
        out.print("assumed zero: " + ", ".join(result.assumed_zero))


@cli.command()
def curve(
    configuration: Annotated[str, typer.Argument(help="configuration slug")],
    coefficient: Annotated[list[str], typer.Argument(help="canonical name(s)")],
    mach: Annotated[float | None, typer.Option(help="Mach number")] = None,
    beta: Annotated[float, typer.Option("--beta", help="sideslip [deg]")] = 0.0,
    alpha: Annotated[float | None, typer.Option("--alpha", help="α [deg], fixed when --x is not alpha_deg")] = None,
    x: Annotated[str, typer.Option(help="alpha_deg | mach | beta_deg | offset_x | offset_y | offset_z")] = "alpha_deg",
    source: Annotated[list[str] | None, typer.Option(help="source slug (repeat)")] = None,
    units: Annotated[str, typer.Option(help="per_rad | per_deg")] = "per_rad",
    axes: Annotated[str, typer.Option(help="stored | body | stability")] = "stored",
    as_csv: Annotated[bool, typer.Option("--csv", help="print CSV")] = False,
) -> None:
    """A derivative curve from the store, one column per source (GET /api/v1/curves)."""
    from app.db import session_scope
    from app.errors import AppError
    from app.query.service import CurveQuery, curves, curves_csv

    q = CurveQuery(configuration=configuration, coefficients=tuple(coefficient), mach=mach, beta_deg=beta, alpha_deg=alpha,
                   offset=(None, None, None), sources=tuple(source) if source else None, x=x, units=units, axes=axes)
    try:
        with session_scope() as db:
            result = curves(db, q)
    except AppError as exc:
        err.print(f"refused: {exc.message}")
        raise typer.Exit(1) from exc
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
        raise typer.Exit(1)


@cli.command()
def interp(
    configuration: Annotated[str, typer.Argument(help="configuration slug")],
    coefficient: Annotated[str, typer.Argument(help="canonical name")],
    mach: Annotated[float, typer.Option(help="Mach number")],
    alpha: Annotated[float, typer.Option("--alpha", help="angle of attack [deg]")],
    beta: Annotated[float, typer.Option("--beta", help="sideslip [deg]")] = 0.0,
    sources: Annotated[str | None, typer.Option(help="source precedence, comma-separated")] = None,
    nearest: Annotated[bool, typer.Option(help="clamp outside the data instead of refusing")] = False,
    as_json: JsonOpt = False,
) -> None:
    """A coefficient interpolated at (Mach, α, β) with its provenance (GET /api/v1/values/interpolate)."""
    from app.db import session_scope
    from app.derivatives.lookup import Condition
    from app.derivatives.service import interpolate_value
    from app.errors import AppError

    try:
        with session_scope() as db:
            res = interpolate_value(db, configuration, coefficient, Condition(mach, alpha, beta, None),
                                    [s for s in sources.split(",") if s] if sources else None, nearest)
    except AppError as exc:
        err.print(f"refused: {exc.message}")
        raise typer.Exit(1) from exc
    if as_json:
        print(res.model_dump_json())
        return
    unc = "" if res.uncertainty is None else f" ± {res.uncertainty:.4g}"
    out.print(f"{coefficient} = {res.value:.6g}{unc}  from {res.source} ({res.kind}, {res.axes} axes)"
              + (f"  extrapolated in {', '.join(res.extrapolated)}" if res.extrapolated else ""))
    t = Table("mach", "alpha_deg", "beta_deg", "value", "weight", "batch", title="stored points used")
    for p in res.points_used:
        t.add_row(f"{p.mach:g}", f"{p.alpha_deg:g}", f"{p.beta_deg:g}", f"{p.value:.6g}", f"{p.weight:.4f}", str(p.batch))
    out.print(t)


# Options every analysis command shares (a stored model by configuration and condition, or a request file).
ConfigOpt = Annotated[str | None, typer.Option(help="configuration slug")]
MachOpt = Annotated[float | None, typer.Option(help="Mach number")]
AltitudeOpt = Annotated[float | None, typer.Option(help="ISA altitude [m]")]
AlphaOpt = Annotated[float | None, typer.Option("--alpha", help="α0 [deg]")]
LoadOpt = Annotated[float, typer.Option(help="n of a level coordinated turn")]
RequestOpt = Annotated[Path | None, typer.Option(help="JSON file with the model part (stored or inline)")]
JsonOpt = Annotated[bool, typer.Option("--json", help="print the API's JSON answer")]


def _model_part(configuration: str | None, mach: float | None, altitude: float | None, alpha: float | None,
                load_factor: float, request: Path | None) -> dict[str, object]:
    if request is not None:
        loaded: dict[str, object] = json.loads(request.read_text(encoding="utf-8"))
        return loaded
    if configuration is None:
        err.print("give --configuration (with --mach and --altitude) or --request FILE")
        raise typer.Exit(2)
    return {"stored": {"configuration": configuration, "condition": {"mach": mach, "altitude": altitude},
                       "motion": {"alpha_deg": alpha, "load_factor": load_factor}}}


def _run_study(kind: str, body: dict[str, object], as_json: bool) -> None:
    from pydantic import ValidationError

    from app.analysis import studies
    from app.errors import AppError

    fns: dict[str, Any] = {"locus": studies.locus, "sensitivity": studies.sensitivities,
                           "uncertainty": studies.monte_carlo_modes, "response": studies.time_response}
    try:
        result = fns[kind](body)
    except ValidationError as exc:
        for e in exc.errors():
            err.print(f"{'.'.join(str(p) for p in e['loc'])}: {e['msg']}")
        raise typer.Exit(2) from exc
    except AppError as exc:
        err.print(f"refused: {exc.message}")
        raise typer.Exit(1) from exc
    data = result if isinstance(result, dict) else result.model_dump()
    if as_json:
        print(json.dumps(data, default=str))
        return
    for w in data.get("warnings", []):
        err.print("note: " + w)
    if kind == "locus":
        for loc in data["loci"] or [data]:
            out.print(f"{loc['derivative']} from {loc['range'][0]:g} to {loc['range'][1]:g} ({loc['steps']} steps), "
                      f"nominal {loc['nominal']['value']:g}")
            for c in loc["neutral"]:
                out.print(f"  {c['mode']} {c['direction']} at {loc['derivative']} = {c['value']:.6g}")
            if not loc["neutral"]:
                out.print("  no mode changes stability over the range")
    elif kind == "sensitivity":
        t = Table("derivative", "value", "verdict", title="which derivatives matter (test change: 10 % or 1 per rad)")
        for d in data["derivatives"]:
            t.add_row(d["name"], f"{d['value']:.4g}", d["verdict"])
        out.print(t)
    elif kind == "uncertainty":
        t = Table("mode", "ζ 5 %", "ζ 50 %", "ζ 95 %", "ω_n 50 %", "P(unstable)", title=f"{data['samples']} samples")
        for m in data["modes"]:
            z, w = m["quantiles"]["zeta"], m["quantiles"]["wn"]
            t.add_row(m["mode"], f"{z[0]:.3f}", f"{z[2]:.3f}", f"{z[4]:.3f}", f"{w[2]:.4g}", f"{m['p_unstable']:.3f}")
        out.print(t)
    else:
        t = Table("t [s]", *data["states"], title="time response (every 10th sample)")
        for i in range(0, len(data["t"]), 10):
            t.add_row(f"{data['t'][i]:.3f}", *[f"{data['states'][s][i]:.4g}" for s in data["states"]])
        out.print(t)


@cli.command()
def locus(
    derivative: Annotated[str, typer.Argument(help="derivative to sweep")],
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    lo: Annotated[float | None, typer.Option(help="range start [per rad]")] = None,
    hi: Annotated[float | None, typer.Option(help="range end [per rad]")] = None,
    steps: Annotated[int, typer.Option()] = 201,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Root locus of one derivative: where does a mode go unstable (POST /api/v1/analysis/root-locus)."""
    body = {**_model_part(configuration, mach, altitude, alpha, load_factor, request), "derivative": derivative, "steps": steps}
    if lo is not None and hi is not None:
        body["range"] = [lo, hi]
    _run_study("locus", body, as_json)


@cli.command()
def sensitivity(
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Eigenvalue sensitivities and verdicts per derivative (POST /api/v1/analysis/sensitivity)."""
    _run_study("sensitivity", _model_part(configuration, mach, altitude, alpha, load_factor, request), as_json)


@cli.command()
def uncertainty(
    sigma: Annotated[list[str] | None, typer.Option(help="NAME=VALUE 1-σ per rad (repeat); default: stored")] = None,
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    samples: Annotated[int, typer.Option()] = 2000,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Monte-Carlo of the modes from derivative uncertainty (POST /api/v1/analysis/uncertainty)."""
    body = {**_model_part(configuration, mach, altitude, alpha, load_factor, request), "samples": samples}
    if sigma:
        try:
            body["uncertainties"] = {k: float(v) for k, v in (item.split("=", 1) for item in sigma)}
        except ValueError as exc:
            err.print("--sigma takes NAME=VALUE")
            raise typer.Exit(2) from exc
    _run_study("uncertainty", body, as_json)


@cli.command()
def response(
    control: Annotated[str, typer.Option(help="de | da | dr")] = "de",
    shape: Annotated[str, typer.Option(help="doublet | step | pulse")] = "doublet",
    amplitude: Annotated[float, typer.Option(help="[deg]")] = 1.0,
    width: Annotated[float, typer.Option(help="[s]")] = 0.5,
    duration: Annotated[float, typer.Option(help="[s]")] = 10.0,
    dt: Annotated[float, typer.Option(help="[s]")] = 0.01,
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Time response to a control doublet, step or pulse (POST /api/v1/analysis/response)."""
    body = {**_model_part(configuration, mach, altitude, alpha, load_factor, request), "duration": duration, "dt": dt,
            "input": {"control": control, "shape": shape, "amplitude_deg": amplitude, "width": width}}
    _run_study("response", body, as_json)


@cli.command()
def reduce(
    paths: Annotated[list[Path], typer.Argument(help="CSV runs, folders of runs or zips (one run per α0)")],
    configuration: Annotated[str, typer.Option(help="configuration slug")],
    axis: Annotated[str, typer.Option(help="primary axis: pitch | yaw | roll")],
    alpha0: Annotated[float, typer.Option(help="mean α [deg] (a run's '# alpha0_deg = …' line overrides it)")] = 0.0,
    beta0: Annotated[float, typer.Option(help="mean β [deg]")] = 0.0,
    mach: Annotated[float, typer.Option()] = 0.0,
    velocity: Annotated[float | None, typer.Option(help="[m/s]")] = None,
    k: Annotated[float | None, typer.Option("--k", help="reduced frequency ωℓ/2V")] = None,
    angle_units: Annotated[str, typer.Option(help="deg | rad")] = "deg",
    frequency: Annotated[float | None, typer.Option(help="[Hz]; default: from the primary")] = None,
    store: Annotated[bool, typer.Option(help="write the derivatives as one ingest batch")] = False,
    source: Annotated[str | None, typer.Option(help="source slug for --store")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Forced-oscillation runs to derivatives (POST /api/v1/reduction/oscillation)."""
    import io
    import zipfile

    from app.db import session_scope
    from app.errors import AppError
    from app.reduction.service import RunMeta, reduce_upload

    files: list[Path] = []
    for p in paths:
        if p.is_dir():
            files += sorted(p.glob("*.csv"))
        elif p.exists():
            files.append(p)
        else:
            err.print(f"no such file: {p}")
            raise typer.Exit(2)
    if len(files) == 1:
        data, name = files[0].read_bytes(), files[0].name
    else:  # several runs: one request, one batch
        buf = io.BytesIO()
        with zipfile.ZipFile(buf, "w") as z:
            for f in files:
                z.writestr(f.name, f.read_bytes())
        data, name = buf.getvalue(), "runs.zip"
    meta = RunMeta(configuration=configuration, primary_axis=axis, alpha0_deg=alpha0, beta0_deg=beta0, mach=mach,
                   velocity=velocity, reduced_frequency=k, frequency_hz=frequency, angle_units=angle_units, source=source)
    try:
        with session_scope() as db:
            res = reduce_upload(db, data, name, meta, store)
    except AppError as exc:
        err.print(f"refused: {exc.message}")
        raise typer.Exit(1) from exc
    if as_json:
        print(res.model_dump_json())
        return
    t = Table("run", "α0 [deg]", "derivative", "kind", "value [per rad]", "± (cycle scatter)", title="reduced derivatives")
    for run in res.runs:
        for d in run.derivatives:
            unc = "" if d.uncertainty is None else f"{d.uncertainty:.3g}"
            t.add_row(run.file_name, f"{run.alpha0_deg:g}", d.name, d.kind, f"{d.value:.5g}", unc)
    out.print(t)
    if res.stored:
        out.print(f"stored as batch {res.stored['batch']}")


def main() -> None:
    try:
        cli()
    except KeyboardInterrupt:
        sys.exit(130)

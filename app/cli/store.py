"""Commands that keep the store: schema migrations, seed, backup restore, API keys, the server."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.table import Table

from app.cli.app import cli, err, out, refused

if TYPE_CHECKING:
    from app.config import Settings

db_cli = typer.Typer(help="Database schema (Alembic)", no_args_is_help=True)
cli.add_typer(db_cli, name="db", rich_help_panel="Store")


def _settings() -> Settings:
    """The settings, imported when a command needs them: pydantic-settings adds start-up time
    (docs/benchmarks_history.md, Session 15) that ``stabdb ingest --server`` and ``--help`` have no use for."""
    from app.config import get_settings

    return get_settings()


@db_cli.command("upgrade")
def db_upgrade(revision: str = "head") -> None:
    """Migrate the database to REVISION (default: head)."""
    from alembic import command

    from app.revisions import alembic_config

    command.upgrade(alembic_config(), revision)
    err.print(f"database at {revision}: {_redacted(_settings().database_url)}")


@db_cli.command("downgrade")
def db_downgrade(revision: str = "base") -> None:
    """Migrate the database down to REVISION (default: base, i.e. empty)."""
    from alembic import command

    from app.revisions import alembic_config

    command.downgrade(alembic_config(), revision)


def _redacted(url: str) -> str:
    from sqlalchemy.engine import make_url

    return make_url(url).render_as_string(hide_password=True)


@cli.command(rich_help_panel="Store")
def restore(file: Annotated[Path, typer.Argument(exists=True, dir_okay=False, readable=True)]) -> None:
    """Load a `stabdb export --all` dump into an empty, migrated store (one transaction; refused otherwise).

    A dump from an earlier schema revision is upgraded on the way in; one from a later revision is refused."""
    from app.backup import restore as do_restore
    from app.db import get_engine

    with refused(), file.open(encoding="utf-8") as fh:
        done = do_restore(get_engine(), fh)
    err.print("restored " + ", ".join(f"{n} {t}" for t, n in done.counts.items()))
    if done.dump_revision != done.revision:
        err.print(f"the dump was of schema revision {done.dump_revision}, upgraded to {done.revision}")


keys_cli = typer.Typer(help="API keys (access control)", no_args_is_help=True)
cli.add_typer(keys_cli, name="keys", rich_help_panel="Store")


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


@keys_cli.command("bootstrap")
def keys_bootstrap() -> None:
    """The first admin key, only while the store has none: the key in STABDB_BOOTSTRAP_ADMIN_KEY_FILE (never
    printed), or a new one printed once, alone on the last line of stdout. Nothing when an admin key exists."""
    from app.auth.service import bootstrap_admin
    from app.db import session_scope

    path = _settings().bootstrap_admin_key_file
    with refused(code=2, prefix="error"):
        try:
            given = path.read_text(encoding="utf-8").strip() if path is not None else None
        except OSError as exc:
            err.print(f"error: STABDB_BOOTSTRAP_ADMIN_KEY_FILE {path}: {exc.strerror}")
            raise typer.Exit(2) from exc
        with session_scope() as db:
            made = bootstrap_admin(db, given)
    if made is None:
        print("# an admin key exists: no key made")
    elif given is not None:
        print(f"# admin key {made[0].id} registered from STABDB_BOOTSTRAP_ADMIN_KEY_FILE")
    else:
        print(f"# admin key {made[0].id} created; store it now, it is not shown again")
        print(made[1])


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

    with refused(prefix="error"), session_scope() as db:
        revoke_key(db, key_id)
    err.print(f"key {key_id} revoked")


@cli.command(rich_help_panel="Store")
def serve(host: str = "127.0.0.1", port: int = 8000, workers: int = 1, reload: bool = False) -> None:
    """Serve the API and the dashboard. Refuses to start with writes open (open-local) on a non-loopback address
    or with trusted proxies on other hosts."""
    import uvicorn

    from app import listening, metrics
    from app.observability import log_config
    from app.proxy import TrustedProxies, open_local_refusal

    with refused(code=2, prefix="error"):  # a setting refused (replicas of SQLite, say): its message, exit 2
        settings = _settings()
    say = _say(settings.log_format)
    if settings.write_auth == "open-local":
        refusal = open_local_refusal(host, TrustedProxies(settings.trusted_proxies))
        if refusal:
            say(refusal, "error")
            raise typer.Exit(2)
        say("[bold yellow]development mode: writes from 127.0.0.1 need no key (STABDB_WRITE_AUTH=open-local)[/]",
            "warning")

    say(f"StabDB on http://{host}:{port}  (database {_redacted(_settings().database_url)})", "info")
    shared, made = metrics.prepare_multiprocess(workers)  # one exposition over every worker (app/metrics.py)
    try:
        # proxy_headers off: which forwarded address to believe is STABDB_TRUSTED_PROXIES's alone (app/proxy.py)
        options: dict[str, Any] = {"log_level": "info", "log_config": log_config(settings.log_format),
                                   "access_log": False, "proxy_headers": False}
        if workers > 1 and not reload and settings.reuse_port and listening.available():
            listening.run_workers("app.main:app", host, port, workers, **options)  # a socket per worker
        else:
            uvicorn.run("app.main:app", host=host, port=port, workers=workers, reload=reload, **options)
    finally:
        metrics.finish_multiprocess(shared, made)


def _say(log_format: str) -> Callable[[str, str], None]:
    """How `serve` tells the operator something: on the console, or as a JSON log line (STABDB_LOG_FORMAT=json)."""
    if log_format != "json":
        return lambda message, _level: err.print(message)
    import logging
    import re
    import sys

    from app.observability import JsonFormatter

    def line(message: str, level: str) -> None:
        record = logging.makeLogRecord({"name": "stabdb.serve", "levelname": level.upper(),
                                        "msg": re.sub(r"\[/?[a-z ]*\]", "", message)})  # without the console's markup
        print(JsonFormatter().format(record), file=sys.stderr, flush=True)

    return line


@cli.command(rich_help_panel="Store")
def seed(directory: Annotated[Path | None, typer.Option("--dir")] = None) -> None:
    """Load seed_data/ (configurations, sources, CSVs); running it again changes nothing."""
    from app.seed import load_seed

    reports = load_seed(directory or _settings().seed_dir)
    failed = False
    for r in reports:
        err.print(f"{r.file_name}: {r.status} {r.message}")
        failed |= not r.ok
    raise typer.Exit(1 if failed else 0)



"""The ``stabdb`` command line. Every command honours STABDB_DATABASE_URL.

Command groups by what they do: ``store`` (schema, seed, restore, keys, serve), the data commands (``data``: ingest;
``imports``: import, estimate; ``stored``: export, suspects, rollback; ``query``: curve, interp), ``catalog``
(configurations, sources) and ``analysis`` (modes, locus, sensitivity, uncertainty, response, reduce).

Each command imports the services it calls inside its own body, on purpose: ``stabdb --help`` and the light
commands then load Typer and Rich only, not the web framework, the ORM and the numerical stack every command
would otherwise pay for at start-up (docs/benchmarks_history.md, Session 9, "CLI start-up"). ``stabdb ingest FILE
--server URL --json`` loads not even those: ``main`` runs it through ``app.cli.quick`` before Typer is imported.

The process ends through ``os._exit`` once the command has returned, its output is flushed and its database
connections are closed (SQLite checkpoints its WAL then): tearing down the interpreter's modules one by one
takes time and frees nothing the operating system does not free anyway (docs/benchmarks_history.md, Session 10,
"`stabdb ingest`").
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import os
import sys
from typing import Any

__all__ = ["cli", "err", "main", "out"]


def __getattr__(name: str) -> Any:
    """``cli``, ``err`` and ``out``: the Typer application with every command registered, imported on first use,
    so that ``main`` can run ``stabdb ingest --server … --json`` without it (``app.cli.quick``)."""
    if name not in ("cli", "err", "out"):
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from app.cli import app

    # importing a group registers its commands, in this order (the order of `stabdb --help`)
    for group in ("store", "data", "imports", "stored", "query", "catalog", "analysis"):
        importlib.import_module(f"app.cli.{group}")
    return getattr(app, name)


def main() -> None:
    from app.cli.quick import fast

    quick = fast(sys.argv[1:], os.environ)
    _exit(quick if quick is not None else _typer())


def _typer() -> int:
    from app.cli import cli

    try:
        cli()
        code = 0
    except KeyboardInterrupt:
        code = 130
    except SystemExit as exc:
        if exc.code is None or isinstance(exc.code, int):
            code = exc.code or 0
        else:  # a message given to sys.exit: printed as the interpreter would
            print(exc.code, file=sys.stderr)
            code = 1
    except Exception as exc:
        if not _unmigrated(exc):
            raise
        print("stabdb: the store has no schema, or an older one (a table is missing): run `stabdb db upgrade` "
              f"first ({_first_line(exc)})", file=sys.stderr)
        code = 2
    return code


def _unmigrated(exc: BaseException) -> bool:
    """Whether ``exc`` is the database saying a table does not exist (SQLite's "no such table", PostgreSQL's
    UndefinedTable): a store that was never migrated, which ``stabdb db upgrade`` creates. Checked by the
    exception's module and message, so that the CLI's start-up need not import SQLAlchemy."""
    if not type(exc).__module__.startswith("sqlalchemy"):
        return False
    text = str(exc)
    return "no such table" in text or "UndefinedTable" in text or ("relation" in text and "does not exist" in text)


def _first_line(exc: BaseException) -> str:
    return str(getattr(exc, "orig", exc)).splitlines()[0][:200]


def _exit(code: int) -> None:
    """Flush, close, and leave without the interpreter's module teardown."""
    db = sys.modules.get("app.db")  # only when a command used the store: importing it here would cost the start-up
    if db is not None:
        db.dispose_engines()
    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # a closed pipe: nothing left to say
            stream.flush()
    os._exit(code)

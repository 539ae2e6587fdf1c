"""The ``stabdb`` command line. Every command honours STABDB_DATABASE_URL.

Command groups by what they do: ``store`` (schema, seed, restore, keys, serve), ``data`` (ingest, import,
export, rollback, curve, interp) and ``analysis`` (modes, locus, sensitivity, uncertainty, response, reduce).

Each command imports the services it calls inside its own body, on purpose: ``stabdb --help`` and the light
commands then load Typer and Rich only, not the web framework, the ORM and the numerical stack every command
would otherwise pay for at start-up (docs/benchmarks.md, Session 9, "CLI start-up").
"""

from __future__ import annotations

import importlib
import sys

from app.cli.app import cli, err, out

for _group in ("store", "data", "analysis"):  # importing a group registers its commands, in this order
    importlib.import_module(f"app.cli.{_group}")

__all__ = ["cli", "err", "main", "out"]


def main() -> None:
    try:
        cli()
    except KeyboardInterrupt:
        sys.exit(130)

"""The ``stabdb`` command line. Every command honours STABDB_DATABASE_URL.

Command groups by what they do: ``store`` (schema, seed, restore, keys, serve), ``data`` (ingest, import,
export, rollback, curve, interp) and ``analysis`` (modes, locus, sensitivity, uncertainty, response, reduce).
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

"""``stabdb ingest FILE --server URL --json``, the scripted way into a running server, run without Typer or Rich.

The command's own work is one HTTP request (``app.cli.remote``); what it paid before that was the interpreter's
and the CLI's start-up (Typer, Rich and the command tree), measured against a 1M-row ingest by
``bench/ingest_bench.py --big-rows 0`` (docs/benchmarks.md, the CLI figure). ``main`` (``app/cli/__init__.py``)
asks ``fast`` first: an argument list made only of the ``ingest`` command's own options, with a server
(``--server`` or ``STABDB_SERVER``), ``--json`` and an existing file, runs here; anything else, ``--help``, a typo,
the human report, goes to Typer as before, which parses it and calls ``ingest_remote`` for the same request.
tests/test_cli_remote.py checks that the options below are the command's, so the two cannot drift apart.

Standard library only."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

# the ``ingest`` command's options (app/cli/data.py): name on the command line -> parameter
VALUED = {"--configuration": "configuration", "--source": "source", "--on-conflict": "on_conflict",
          "--units": "units", "--angle-units": "angle_units", "--axes": "axes", "--server": "server", "--key": "key"}
FLAGS = {"--dry-run": "dry_run", "--json": "as_json"}
DEFAULTS: dict[str, Any] = {"on_conflict": "reject", "units": "per_rad", "angle_units": "deg", "axes": "body",
                            "dry_run": False, "as_json": False}
ENVVARS = {"server": "STABDB_SERVER", "key": "STABDB_KEY"}


def _parse(args: Sequence[str], environ: Mapping[str, str]) -> dict[str, Any] | None:
    got: dict[str, Any] = {}
    files: list[str] = []
    items = iter(args)
    for arg in items:
        name, eq, value = arg.partition("=")
        if name in VALUED:
            if not eq:
                value = next(items, "")
                if not value or value.startswith("--"):
                    return None
            got[VALUED[name]] = value
        elif arg in FLAGS:
            got[FLAGS[arg]] = True
        elif arg.startswith("-"):
            return None  # --help, an option of another command, a typo: Typer says what it is
        else:
            files.append(arg)
    for param, var in ENVVARS.items():
        if param not in got and environ.get(var):
            got[param] = environ[var]
    if len(files) != 1 or not got.get("server") or not got.get("as_json") or not Path(files[0]).is_file():
        return None
    return {**DEFAULTS, **got, "file": Path(files[0])}


def fast(argv: Sequence[str], environ: Mapping[str, str]) -> int | None:
    """The exit code of ``stabdb ingest FILE --server URL --json [options]`` run here, or None for Typer."""
    if not argv or argv[0] != "ingest":
        return None
    p = _parse(argv[1:], environ)
    if p is None:
        return None
    return ingest_remote(p["server"], p["file"], remote_fields(p), p.get("key"), True)


def remote_fields(p: Mapping[str, Any]) -> dict[str, str]:
    """The ingest options as the server's query parameters (``None``: not given)."""
    fields = {k: str(p[k]) for k in ("on_conflict", "units", "angle_units", "axes")}
    fields["dry_run"] = str(bool(p["dry_run"])).lower()
    fields.update({k: p[k] for k in ("configuration", "source") if p.get(k) is not None})
    return fields


def ingest_remote(server: str, file: Path, fields: dict[str, str], key: str | None, as_json: bool,
                  show: Callable[[Any], None] | None = None) -> int:
    """``stabdb ingest --server``: the server's report printed (JSON, or by ``show``) and the exit code of a local
    ingest: 0 committed or clean, 1 rejected; a refusal without a report (no key, a body over the limit) 1, an
    option the server names as invalid 2, an unreachable server 2."""
    from app.cli.remote import Unreachable, post_body, post_file
    from app.ingest.report import IngestReport

    try:
        answer = post_body(server, "/api/v1/ingest/stream", file, {**fields, "file_name": file.name}, key)
        if answer.status == 405:  # a server from before the streamed route (POST /ingest/{batch}: 405)
            answer = post_file(server, "/api/v1/ingest", file, fields, key)
    except Unreachable as exc:
        print(f"usage: {exc}", file=sys.stderr)
        return 2
    error = answer.body.get("error")
    if isinstance(error, dict) and not isinstance(error.get("report"), dict):
        details = error.get("details") or []
        if as_json:
            print(json.dumps({"status": "rejected", "message": error.get("message"), "errors": details}))
        else:
            print(f"rejected: {error.get('message')} (HTTP {answer.status})", file=sys.stderr)
        named = any(isinstance(d, dict) and d.get("field") in fields for d in details)
        return 2 if answer.status in (400, 422) and named else 1
    report = IngestReport.from_dict(error["report"] if isinstance(error, dict) else answer.body)
    if as_json or show is None:
        print(json.dumps(report.as_dict(), default=str))
    else:
        show(report)
    return 0 if report.ok else 1

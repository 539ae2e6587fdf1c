"""Run the ``stabdb`` command in this process (typer's CliRunner) against a test engine: the same commands,
exit codes and output as the installed script, without an interpreter start per call. The one test that
needs a real process (SIGKILL mid-ingest) starts it itself."""

from __future__ import annotations

from dataclasses import dataclass

from sqlalchemy import Engine
from typer.testing import CliRunner

from app.config import get_settings
from app.db import get_engine, set_engine


@dataclass(frozen=True)
class Ran:
    returncode: int
    stdout: str
    stderr: str


def run_cli(engine: Engine, *args: str, **env: str) -> Ran:
    from app.cli import app as cli_app
    from app.cli import cli

    url = engine.url.render_as_string(hide_password=False)
    # Rich reads the terminal width when its consoles are made (at import, in whatever environment the test
    # process had then: 80 columns under pytest-xdist's workers), so the width is set on them, not only in COLUMNS
    width = int(env.get("COLUMNS", "200"))
    cli_app.out.width = cli_app.err.width = width
    before = get_engine()
    get_settings.cache_clear()
    set_engine(engine)
    try:
        res = CliRunner().invoke(cli, list(args), env={"STABDB_DATABASE_URL": url, "COLUMNS": str(width), **env},
                                 catch_exceptions=False)
    finally:
        get_settings.cache_clear()
        set_engine(before)
    return Ran(res.exit_code, res.stdout, res.stderr)

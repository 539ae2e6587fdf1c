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
    from app.cli import cli

    url = engine.url.render_as_string(hide_password=False)
    before = get_engine()
    get_settings.cache_clear()
    set_engine(engine)
    try:
        res = CliRunner().invoke(cli, list(args), env={"STABDB_DATABASE_URL": url, "COLUMNS": "200", **env},
                                 catch_exceptions=False)
    finally:
        get_settings.cache_clear()
        set_engine(before)
    return Ran(res.exit_code, res.stdout, res.stderr)

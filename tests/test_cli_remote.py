"""`stabdb ingest FILE --server URL` (app/cli/remote.py): the file streamed to a real server's upload route, its
report and exit codes those of a local ingest, and nothing of the ingest's own stack loaded by the command."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests.helpers.server import CLI, Server, free_port, serve_param

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    with serve_param(request, tmp_path_factory, "cli-remote") as s:
        yield s


def _ingest(server: str, path: Path, *args: str, key: str | None = None) -> tuple[int, str, str]:
    env = {k: v for k, v in os.environ.items() if k != "STABDB_KEY"} | ({"STABDB_KEY": key} if key else {})
    env["STABDB_DATABASE_URL"] = "sqlite:////nonexistent/never-opened.sqlite3"  # --server writes nothing here
    out = subprocess.run([*CLI, "ingest", str(path), "--server", server, *args], capture_output=True, text=True,
                         env=env, timeout=120)
    return out.returncode, out.stdout, out.stderr


def _curve(server: Server, alpha: float) -> list[float]:
    answer = httpx.get(f"{server.base}/api/v1/curves", params={
        "configuration": "saccon", "coefficient": "Cm_q", "source": "seed001-saccon-fluent", "mach": 0.25}).json()
    return [p["value"] for series in answer["series"] for p in series["points"] if p["alpha_deg"] == alpha]


def test_a_file_sent_to_the_server_is_stored_and_reported(server: Server, tmp_path: Path) -> None:
    good = tmp_path / "good.csv"
    good.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.25,3.5,0,-1.25\n")
    code, out, err = _ingest(server.base, good, "--json", key=server.key)
    assert code == 0, err
    report = json.loads(out)
    assert (report["status"], report["inserted"], report["file_name"]) == ("committed", 1, "good.csv")
    assert _curve(server, 3.5) == [-1.25]
    code, out, _ = _ingest(server.base, good, "--json", key=server.key)
    assert code == 0 and json.loads(out)["status"] == "already_ingested"
    code, out, err = _ingest(server.base, good, key=server.key)  # the human report, as a local ingest prints it
    assert code == 0 and "good.csv: already_ingested" in out, out + err


def test_stabdb_server_in_the_environment_is_the_default_server(server: Server, tmp_path: Path) -> None:
    good = tmp_path / "env.csv"
    good.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.25,8.5,0,-2.5\n")
    env = {**os.environ, "STABDB_SERVER": server.base, "STABDB_KEY": server.key,
           "STABDB_DATABASE_URL": "sqlite:////nonexistent/never-opened.sqlite3"}
    out = subprocess.run([*CLI, "ingest", str(good), "--json"], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["status"] == "committed" and _curve(server, 8.5) == [-2.5]


def test_a_rejected_file_gives_the_servers_report_and_exit_1(server: Server, tmp_path: Path) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.25,4.5,0,oops\n")
    code, out, _ = _ingest(server.base, bad, "--json", key=server.key)
    report = json.loads(out)
    assert code == 1 and report["status"] == "rejected"
    assert (report["errors"][0]["line"], report["errors"][0]["column"], report["errors"][0]["value"]) == \
        (2, "value", "oops")
    assert _curve(server, 4.5) == []


def test_refusals_without_a_report(server: Server, tmp_path: Path) -> None:
    good = tmp_path / "one.csv"
    good.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.25,5.5,0,-1.5\n")
    code, _, err = _ingest(server.base, good)  # no key: the server's 401, exit 1 (refused by the store)
    assert code == 1 and "401" in err, err
    code, out, _ = _ingest(server.base, good, "--json", "--on-conflict", "overwrite", key=server.key)
    assert code == 2 and json.loads(out)["errors"][0]["field"] == "on_conflict"  # the server names the option
    code, _, err = _ingest(f"http://127.0.0.1:{free_port()}", good, key=server.key)  # nobody listening
    assert code == 2 and "usage" in err
    code, _, err = _ingest("ftp://example.org", good, key=server.key)
    assert code == 2 and "http" in err
    assert _curve(server, 5.5) == []


def test_the_command_loads_nothing_of_the_ingest_stack(server: Server, tmp_path: Path) -> None:
    """The server's resident ingest process does the work: the command needs the CLI and the standard library."""
    good = tmp_path / "light.csv"
    good.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.25,6.5,0,-1.75\n")
    code = ("import sys; sys.argv = ['stabdb', 'ingest', sys.argv[1], '--server', sys.argv[2], '--json']\n"
            "import app.cli\ntry:\n    app.cli.cli()\nexcept SystemExit:\n    pass\n"
            "heavy = ('sqlalchemy', 'numpy', 'pyarrow', 'psycopg', 'fastapi', 'pydantic_settings')\n"
            "print(sorted(m for m in heavy if m in sys.modules))")
    env = {**os.environ, "STABDB_KEY": server.key}
    out = subprocess.run([sys.executable, "-c", code, str(good), server.base], capture_output=True, text=True,
                         env=env, timeout=120)
    lines = out.stdout.strip().splitlines()
    assert lines and json.loads(lines[0])["status"] == "committed", out.stdout + out.stderr
    assert lines[-1] == "[]"


def test_the_scripted_form_loads_not_even_typer(server: Server, tmp_path: Path) -> None:
    """`stabdb ingest FILE --server URL --json` runs in app/cli/quick.py before Typer is imported: the process's
    whole import list (``-X importtime``) has the standard library, ``app.cli`` and the report, nothing else."""
    good = tmp_path / "quick.csv"
    good.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.25,9.5,0,-2.75\n")
    env = {**os.environ, "STABDB_KEY": server.key}
    out = subprocess.run([sys.executable, "-X", "importtime", "-m", "app.cli_entry", "ingest", str(good),
                          "--server", server.base, "--json", "--units=per_rad"], capture_output=True, text=True,
                         env=env, timeout=120)
    assert out.returncode == 0 and json.loads(out.stdout)["status"] == "committed", out.stdout + out.stderr[-2000:]
    imported = {line.rsplit("|", 1)[-1].strip().split(".")[0] for line in out.stderr.splitlines()
                if line.startswith("import time:")}
    assert "app" in imported and "http" in imported
    assert not imported & {"typer", "rich", "click", "pydantic", "sqlalchemy", "numpy", "pyarrow", "psycopg"}, \
        sorted(imported)
    assert _curve(server, 9.5) == [-2.75]


def test_the_quick_parser_knows_exactly_the_commands_options() -> None:
    import typer.main

    from app.cli import cli
    from app.cli.quick import DEFAULTS, ENVVARS, FLAGS, VALUED

    command = typer.main.get_command(cli).commands["ingest"]  # type: ignore[attr-defined]
    options = {p.name: p for p in command.params if p.param_type_name == "option"}
    assert {o for p in options.values() for o in p.opts} == set(VALUED) | set(FLAGS)
    assert {p.name for p in options.values() if p.is_flag} == set(FLAGS.values())
    assert {n: p.default for n, p in options.items() if p.default is not None} == DEFAULTS
    assert {n: p.envvar for n, p in options.items() if p.envvar} == ENVVARS


@pytest.mark.parametrize("argv", [
    ["ingest", "{f}", "--server", "http://h", "--help", "--json"],  # help: Typer's
    ["ingest", "{f}", "--server", "http://h"],  # the human report: Typer's, with Rich
    ["ingest", "{f}", "--json"],  # no server: the local ingest
    ["ingest", "{f}", "--server", "http://h", "--json", "--on-conflit", "skip"],  # a typo: Typer names it
    ["ingest", "/nonexistent.csv", "--server", "http://h", "--json"],  # Typer says the file does not exist
    ["ingest", "{f}", "{f}", "--server", "http://h", "--json"],
    ["ingest", "{f}", "--server", "--json"],
    ["import", "{f}", "--server", "http://h", "--json"],
])
def test_anything_else_goes_to_typer(argv: list[str], tmp_path: Path) -> None:
    from app.cli.quick import fast

    f = tmp_path / "x.csv"
    f.write_text(HEAD)
    assert fast([a.format(f=f) for a in argv], {}) is None


def test_the_quick_parser_reads_both_option_forms_and_the_environment(tmp_path: Path) -> None:
    from app.cli.quick import _parse, remote_fields

    f = tmp_path / "x.csv"
    f.write_text(HEAD)
    p = _parse([str(f), "--json", "--units=per_deg", "--source", "wt", "--dry-run"],
               {"STABDB_SERVER": "http://h:1", "STABDB_KEY": "k"})
    assert p is not None and (p["server"], p["key"], p["file"]) == ("http://h:1", "k", f)
    assert remote_fields(p) == {"on_conflict": "reject", "units": "per_deg", "angle_units": "deg", "axes": "body",
                                "dry_run": "true", "source": "wt"}
    p = _parse([str(f), "--json", "--server", "http://given"], {"STABDB_SERVER": "http://env"})
    assert p is not None and p["server"] == "http://given" and "key" not in p


def test_a_parquet_file_goes_through_the_same_door(server: Server, tmp_path: Path) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = tmp_path / "cfd.parquet"
    pq.write_table(pa.table({"configuration": ["saccon"], "source": ["seed001-saccon-fluent"], "coefficient": ["Cm_q"],
                             "mach": [0.25], "alpha_deg": [7.5], "beta_deg": [0.0], "value": [-2.25]}), path)
    code, out, err = _ingest(server.base, path, "--json", key=server.key)
    assert code == 0, err
    assert json.loads(out)["inserted"] == 1 and _curve(server, 7.5) == [-2.25]

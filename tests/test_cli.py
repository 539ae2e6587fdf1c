"""The `stabdb` command on a real database: exit codes, JSON report, and a SIGKILL mid-ingest."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from sqlalchemy import Engine, text

from app.ingest import process as ingest_process
from tests.helpers.api import count_values
from tests.helpers.cli import run_cli

STABDB = [sys.executable, "-m", "app.cli_entry"]
HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"


_run = run_cli  # in process; the SIGKILL test below starts a real process


def test_ingest_exit_codes_and_json(seeded: Engine, tmp_path: Path) -> None:
    good = tmp_path / "good.csv"
    good.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.2,3,0,-1.4\n")
    res = _run(seeded, "ingest", str(good), "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["status"] == "committed"
    bad = tmp_path / "bad.csv"
    bad.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.2,4,0,oops\n")
    res = _run(seeded, "ingest", str(bad), "--json")
    assert res.returncode == 1
    rep = json.loads(res.stdout)
    assert rep["errors"][0]["line"] == 2 and rep["errors"][0]["column"] == "value"
    assert _run(seeded, "ingest", str(bad), "--on-conflict", "overwrite").returncode == 2
    assert _run(seeded, "ingest", str(tmp_path / "missing.csv")).returncode == 2
    dry = _run(seeded, "ingest", str(good), "--dry-run", "--on-conflict", "replace", "--json")
    assert dry.returncode == 0 and json.loads(dry.stdout)["status"] == "dry_run"


def test_seed_twice_changes_nothing(engine: Engine) -> None:
    assert _run(engine, "seed").returncode == 0
    n = count_values(engine)
    # 366 transcribed from the papers + 182 illustrative + the real aircraft of seed_data/real: Navion 167 and
    # Seneca II 196 (DATCOM), F-16 1812 (DAVE-ML: 444 tables over α, β plus the static parts of its six standard
    # outputs: CX 60, Cm 60 over α × δe, CY, Cl, Cn 156 over α × β, CZ 780 over α × β × δe)
    assert n == 548 + 167 + 196 + 1812
    assert _run(engine, "seed").returncode == 0
    assert count_values(engine) == n


def _big_file(path: Path, n_coef: int = 20) -> int:
    coefs = ["Cm_q", "Cm_alpha", "CL_alpha", "Cn_r", "Cl_p", "Cn_beta", "Cl_beta", "CY_beta", "Cm_alphadot", "CL_q",
             "Cn_p", "Cl_r", "CY_p", "CY_r", "Cl_q", "Cn_q", "Cm_p", "Cm_r", "CD_alpha", "Cm_de"][:n_coef]
    lines = [HEAD]
    n = 0
    for c in coefs:
        for m in range(100):
            mach = 0.1 + m * 0.01
            lines.append("".join(f"saccon,seed001-saccon-fluent,{c},{mach:.2f},{a * 0.5},0,{-0.001 * a}\n"
                                 for a in range(200)))
            n += 200
    path.write_text("".join(lines))
    return n


def _writing(engine: Engine, db_path: Path | None) -> bool:
    if db_path is not None:
        wal = Path(str(db_path) + "-wal")
        return wal.exists() and wal.stat().st_size > 4_000_000
    with engine.connect() as conn:
        return bool(conn.execute(text("SELECT count(*) FROM pg_stat_activity WHERE query ILIKE 'COPY derivative_value%' "
                                      "AND state = 'active'")).scalar_one())


def test_sigkill_mid_ingest_leaves_store_as_before(seeded: Engine, tmp_path: Path) -> None:
    big = tmp_path / "big.csv"
    n = _big_file(big)
    before = count_values(seeded)
    with seeded.connect() as conn:
        batches = conn.execute(text("SELECT count(*) FROM ingest_batch")).scalar_one()
    db_path = Path(seeded.url.database) if seeded.dialect.name == "sqlite" and seeded.url.database else None
    env = {**os.environ, "STABDB_DATABASE_URL": seeded.url.render_as_string(hide_password=False),
           "STABDB_INGEST_CHUNK_ROWS": "8192"}
    proc = subprocess.Popen([*STABDB, "ingest", str(big)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not _writing(seeded, db_path):
        assert proc.poll() is None, "ingest finished before it could be killed: make the file larger"
        assert time.monotonic() < deadline
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    time.sleep(0.2)  # PostgreSQL notices the dropped connection and aborts its transaction
    assert count_values(seeded) == before
    with seeded.connect() as conn:
        assert conn.execute(text("SELECT count(*) FROM ingest_batch")).scalar_one() == batches
    res = _run(seeded, "ingest", str(big), "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["inserted"] == n
    assert count_values(seeded) == before + n


def test_modes_command_prints_the_table_and_json(seeded: Engine, tmp_path: Path) -> None:
    res = _run(seeded, "modes", "--configuration", "btt-missile", "--mach", "0.8", "--altitude", "3048", "--alpha", "1.5")
    assert res.returncode == 0, res.stderr
    for name in ("short_p", "dutch_r", "roll", "spiral", "phugoid"):
        assert name in res.stdout
    js = _run(seeded, "modes", "--configuration", "btt-missile", "--mach", "0.8", "--altitude", "3048", "--alpha", "1.5",
              "--json")
    body = json.loads(js.stdout)
    assert {m["name"] for m in body["modes"]} == {"short_period", "phugoid", "dutch_roll", "roll", "spiral"}
    req = tmp_path / "req.json"
    req.write_text(json.dumps({"inline": {"mass": {"mass": 1247, "Ix": 1421, "Iy": 4067, "Iz": 4786},
                                          "reference": {"S": 17.09, "b": 10.18, "c": 1.737},
                                          "condition": {"V": 53.6, "rho": 1.225}, "motion": {"alpha_deg": 0.6},
                                          "coefficients": {"CL": 0.41, "CD": 0.05},
                                          "derivatives": {"CL_alpha": 4.44, "Cm_alpha": -0.683, "Cm_q": -9.96}}}))
    refused = _run(seeded, "modes", "--inline", str(req))  # no silent zeros: the lateral statics and dampings lack
    assert refused.returncode == 1 and "CY_beta" in refused.stderr and "allow_missing" in refused.stderr
    allowed = _run(seeded, "modes", "--inline", str(req), "--allow-missing")
    assert allowed.returncode == 0, allowed.stderr
    assert "warning: assumed zero on request" in allowed.stderr and "[!]" in allowed.stdout
    bad = _run(seeded, "modes", "--configuration", "btt-missile", "--mach", "9", "--altitude", "3048", "--alpha", "1.5")
    assert bad.returncode == 1 and "outside" in bad.stderr
    assert _run(seeded, "modes").returncode == 2


def test_curve_and_interp_commands(seeded: Engine) -> None:
    res = _run(seeded, "curve", "btt-missile", "Cm_q", "--mach", "0.8", "--csv")
    assert res.returncode == 0, res.stderr
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 7 and "-264.9" in lines[1]
    res = _run(seeded, "interp", "btt-missile", "Cm_q", "--mach", "0.8", "--alpha", "3.0", "--json")
    assert res.returncode == 0, res.stderr
    body = json.loads(res.stdout)
    assert body["source"] == "seed003-btt-datcom" and len(body["points_used"]) == 2
    bad = _run(seeded, "interp", "btt-missile", "Cm_q", "--mach", "0.8", "--alpha", "40")
    assert bad.returncode == 1 and "alpha_deg" in bad.stderr


def test_study_commands(seeded: Engine) -> None:
    common = ["--configuration", "btt-missile", "--mach", "0.8", "--altitude", "3048", "--alpha", "1.5"]
    res = _run(seeded, "locus", "Cm_q", *common)
    assert res.returncode == 0 and "short_period destabilising" in res.stdout, res.stderr
    res = _run(seeded, "sensitivity", *common, "--json")
    assert res.returncode == 0 and json.loads(res.stdout)["ranking"]
    res = _run(seeded, "uncertainty", "--sigma", "Cm_q=30", *common, "--samples", "200", "--json")
    assert json.loads(res.stdout)["samples"] == 200
    res = _run(seeded, "response", *common, "--duration", "1", "--json")
    assert max(abs(x) for x in json.loads(res.stdout)["states"]["q"]) > 0  # illustrative Cm_de is in the seed data
    assert _run(seeded, "uncertainty", "--sigma", "oops", *common).returncode == 2


def test_reduce_command(seeded: Engine, tmp_path: Path) -> None:
    from tests.helpers.oscillation import run_csv

    for a in (0, 15):
        (tmp_path / f"run{a}.csv").write_bytes(run_csv("roll", float(a), extra=f"# alpha0_deg = {a}"))
    res = _run(seeded, "reduce", str(tmp_path), "--configuration", "saccon", "--axis", "roll", "--mach", "0.147", "--k", "0.06",
               "--store", "--source", "seed001-saccon-fluent", "--json")
    assert res.returncode == 0, res.stderr
    body = json.loads(res.stdout)
    assert [r["alpha0_deg"] for r in body["runs"]] == [0, 15] and body["stored"]["status"] == "committed"
    bad = _run(seeded, "reduce", str(tmp_path / "run0.csv"), "--configuration", "saccon", "--axis", "pitch", "--k", "0.06")
    assert bad.returncode == 1 and "theta" in bad.stderr


def test_real_process_exit_codes_output_and_closed_store(seeded: Engine, tmp_path: Path) -> None:
    """The installed entry point ends through os._exit (app/cli/__init__.py): the exit code, every byte of the
    JSON report on a pipe, the file's SHA-256 (hashed on a thread during start-up) and, on SQLite, a store whose
    WAL was checkpointed on close must all survive that."""
    import hashlib

    good = tmp_path / "good.csv"
    good.write_text(HEAD + "".join(f"saccon,seed001-saccon-fluent,Cm_q,0.2,{a},0,-1.4\n" for a in range(40, 80)))
    env = {**os.environ, "STABDB_DATABASE_URL": seeded.url.render_as_string(hide_password=False)}
    seeded.dispose()  # this process's pooled connections would keep SQLite's WAL open,
    ingest_process.shutdown()  # and so would the ingest processes an earlier test's upload started
    ok = subprocess.run([*STABDB, "ingest", str(good), "--json"], env=env, capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    rep = json.loads(ok.stdout)
    assert rep["status"] == "committed" and rep["inserted"] == 40
    assert rep["sha256"] == hashlib.sha256(good.read_bytes()).hexdigest()
    if seeded.dialect.name == "sqlite" and seeded.url.database:
        wal = Path(seeded.url.database + "-wal")
        assert not wal.exists() or wal.stat().st_size == 0, "the WAL was not checkpointed on exit"
    bad = tmp_path / "bad.csv"
    bad.write_text(HEAD + "saccon,seed001-saccon-fluent,Cm_q,0.2,4,0,oops\n")
    rej = subprocess.run([*STABDB, "ingest", str(bad), "--json"], env=env, capture_output=True, text=True)
    assert rej.returncode == 1 and json.loads(rej.stdout)["errors"][0]["column"] == "value"
    usage = subprocess.run([*STABDB, "ingest", str(bad), "--on-conflict", "overwrite"], env=env,
                           capture_output=True, text=True)
    assert usage.returncode == 2 and "overwrite" in usage.stderr
    assert count_values(seeded) >= 40


def test_ingest_path_loads_no_web_framework_or_unused_driver() -> None:
    """`stabdb ingest` into SQLite pays for what it uses: importing the CLI and the ingest service loads neither
    FastAPI (app/errors.py builds responses lazily) nor psycopg (docs/benchmarks_history.md, Session 10)."""
    code = ("import sys, app.cli, app.ingest.service; "
            "print(sorted(m for m in ('fastapi', 'starlette', 'psycopg', 'uvicorn') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_arrow_builds_arrays_without_loading_pandas_and_pandas_still_works_after() -> None:
    """`stabdb ingest` and the ingest processes let pyarrow's first array find no pandas (app/arrow_start.py): no
    0.13-0.2 s import in the first chunk. pandas stays importable, and pyarrow converts to and from it when asked."""
    code = ("import sys; from app.arrow_start import arrow_without_pandas; arrow_without_pandas(); import pyarrow as pa; "
            "pa.array([1.0]); pa.scalar('x'); print('pandas' in sys.modules); import pandas as pd; "
            "t = pa.Table.from_pandas(pd.DataFrame({'x': [1.5]})); print(type(t.to_pandas()).__name__, t.num_rows)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split("\n")[:2] == ["False", "DataFrame 1"], out.stdout + out.stderr


def test_cli_ingest_does_not_load_pandas(seeded: Engine, tmp_path: Path) -> None:
    """The real command, end to end: the pandas-free first array is in its path."""
    good = tmp_path / "one.csv"
    good.write_text("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
                    "saccon,seed001-saccon-fluent,Cm_de,0.3,1.25,0,-0.01\n")
    code = ("import sys; sys.argv = ['stabdb', 'ingest', sys.argv[1], '--json']; import app.cli\n"
            "try:\n    app.cli.cli()\nexcept SystemExit:\n    pass\nprint('pandas' in sys.modules)")
    env = {**os.environ, "STABDB_DATABASE_URL": str(seeded.url.render_as_string(hide_password=False))}
    seeded.dispose()
    out = subprocess.run([sys.executable, "-c", code, str(good)], capture_output=True, text=True, env=env)
    lines = out.stdout.strip().splitlines()
    assert lines, out.stderr
    assert json.loads(lines[0])["status"] == "committed", out.stdout + out.stderr
    assert lines[-1] == "False"


def test_a_store_never_migrated_is_named_not_a_traceback(tmp_path: Path) -> None:
    """A data command against a database without the schema (a new SQLite file) says to run `stabdb db upgrade`,
    exit 2, instead of the ORM's traceback; after the upgrade the same command works."""
    good = tmp_path / "good.csv"
    good.write_text(HEAD + "c1,s1,CL_alpha,0.2,0,0,5\n")
    env = {**os.environ, "STABDB_DATABASE_URL": f"sqlite:///{tmp_path / 'new.db'}"}
    ran = subprocess.run([*STABDB, "ingest", str(good)], env=env, capture_output=True, text=True)
    assert ran.returncode == 2, ran.stderr
    assert "stabdb db upgrade" in ran.stderr and "Traceback" not in ran.stderr
    assert subprocess.run([*STABDB, "db", "upgrade"], env=env, capture_output=True, text=True).returncode == 0
    again = subprocess.run([*STABDB, "ingest", str(good), "--json"], env=env, capture_output=True, text=True)
    assert again.returncode in (0, 1) and "Traceback" not in again.stderr

"""`stabdb configurations` and `stabdb sources`: the API's fields and checks on the command line, and an ingest
that names what the store lacks saying so once, with the command that makes it. Both engines, in process."""

from __future__ import annotations

import json
from pathlib import Path

from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.cli.catalog import CONFIGURATION_OPTIONS, SOURCE_OPTIONS
from app.configurations.schemas import ConfigurationIn
from app.sources.schemas import SourceIn
from tests.helpers.cli import run_cli

TUNNEL = ["--name", "Tunnel model A", "--vehicle-kind", "wind_tunnel_model", "--s-ref", "0.75", "--b-ref", "1.5",
          "--c-ref", "0.5"]


def _scalar_fields(model: type[ConfigurationIn] | type[SourceIn]) -> set[str]:
    return {n for n, f in model.model_fields.items() if n != "slug" and "list" not in str(f.annotation)}


def test_the_create_options_are_the_request_schemas_fields() -> None:
    assert set(CONFIGURATION_OPTIONS) == _scalar_fields(ConfigurationIn)
    assert set(SOURCE_OPTIONS) == _scalar_fields(SourceIn)


def test_configurations_create_list_show_as_the_api(engine: Engine, client: TestClient) -> None:
    made = run_cli(engine, "configurations", "create", "model-a", *TUNNEL, "--mrp-x", "0.25")
    assert made.returncode == 0, made.stderr
    assert json.loads(made.stdout) == client.get("/api/v1/configurations/model-a").json()
    assert json.loads(made.stdout)["mrp_x"] == 0.25
    assert "model-a" in run_cli(engine, "configurations", "list").stdout
    assert json.loads(run_cli(engine, "configurations", "show", "model-a").stdout)["s_ref"] == 0.75
    again = run_cli(engine, "configurations", "create", "model-a", *TUNNEL)
    assert again.returncode == 1 and "exists already" in again.stderr
    assert run_cli(engine, "configurations", "show", "nope").returncode == 1


def test_a_bad_field_is_refused_naming_it_as_the_api_does(engine: Engine, client: TestClient) -> None:
    bad = [*TUNNEL[:6], "--b-ref=-1", *TUNNEL[8:]]
    cli = run_cli(engine, "configurations", "create", "model-b", *bad)
    assert cli.returncode == 2 and "b_ref" in cli.stderr
    body = {"slug": "model-b", "name": "Tunnel model A", "vehicle_kind": "wind_tunnel_model", "s_ref": 0.75,
            "b_ref": -1, "c_ref": 0.5}
    api = client.post("/api/v1/configurations", json=body)
    assert api.status_code == 422 and "b_ref" in api.text
    missing = run_cli(engine, "configurations", "create", "model-c", "--name", "x")
    assert missing.returncode == 2 and "vehicle_kind" in missing.stderr and "s_ref" in missing.stderr
    assert client.get("/api/v1/configurations/model-b").status_code == 404


def test_from_json_takes_a_whole_request_body_with_mass_cases(engine: Engine, tmp_path: Path) -> None:
    body = {"name": "Navion copy", "vehicle_kind": "aircraft", "s_ref": 16.7, "b_ref": 10.2, "c_ref": 1.74,
            "mass_cases": [{"name": "nominal", "mass": 1247, "ix": 1421, "iy": 4067, "iz": 4786}]}
    path = tmp_path / "cfg.json"
    path.write_text(json.dumps(body))
    made = run_cli(engine, "configurations", "create", "navion-copy", "--from-json", str(path), "--c-ref", "1.8")
    assert made.returncode == 0, made.stderr
    got = json.loads(made.stdout)
    assert got["c_ref"] == 1.8 and [m["name"] for m in got["mass_cases"]] == ["nominal"]


def test_sources_create_list_show(engine: Engine, client: TestClient) -> None:
    made = run_cli(engine, "sources", "create", "tunnel-2026", "--kind", "measured", "--name", "Tunnel 2026",
                   "--facility", "low-speed tunnel", "--default-k", "0.05")
    assert made.returncode == 0, made.stderr
    assert json.loads(made.stdout) == client.get("/api/v1/sources/tunnel-2026").json()
    assert "tunnel-2026" in run_cli(engine, "sources", "list").stdout
    assert json.loads(run_cli(engine, "sources", "show", "tunnel-2026").stdout)["default_k"] == 0.05
    bad = run_cli(engine, "sources", "create", "t2", "--kind", "guess", "--name", "x")
    assert bad.returncode == 2 and "kind" in bad.stderr


def test_an_ingest_naming_a_missing_configuration_says_so_once_with_the_command(engine: Engine,
                                                                                  tmp_path: Path) -> None:
    assert run_cli(engine, "sources", "create", "tunnel", "--kind", "measured", "--name", "T").returncode == 0
    rows = "".join(f"model-a,tunnel,Cm_alpha,0.2,{a},0,{-0.5 - a / 100}\n" for a in range(13))
    path = tmp_path / "run.csv"
    path.write_text("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + rows)
    first = run_cli(engine, "ingest", str(path), "--json")
    report = json.loads(first.stdout)
    assert first.returncode == 1 and report["error_count"] == 1
    [error] = report["errors"]
    assert error["line"] == 2 and error["column"] == "configuration" and error["value"] == "model-a"
    assert "no configuration with slug 'model-a' (13 rows, from this line on)" in error["message"]
    assert "stabdb configurations create model-a" in error["message"]
    assert run_cli(engine, "configurations", "create", "model-a", *TUNNEL).returncode == 0  # as the message says
    assert json.loads(run_cli(engine, "ingest", str(path), "--json").stdout)["status"] == "committed"


def test_a_missing_slug_is_said_once_across_chunks_and_each_slug_once(engine: Engine, tmp_path: Path) -> None:
    rows = "".join(f"{cfg},{src},Cm_alpha,0.2,{a / 10},0,-0.5\n" for a in range(1500) for cfg, src in
                   (("model-x", "tunnel-x"), ("model-y", "tunnel-x")))
    path = tmp_path / "two.csv"
    path.write_text("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + rows)
    report = json.loads(run_cli(engine, "ingest", str(path), "--json").stdout)  # 3,000 rows: two chunks
    said = sorted((e["column"], e["value"], e["line"]) for e in report["errors"])
    assert said == [("configuration", "model-x", 2), ("configuration", "model-y", 3), ("source", "tunnel-x", 2)]
    assert report["error_count"] == 3
    assert sorted(int(e["message"].split("(")[1].split()[0]) for e in report["errors"]) == [1500, 1500, 3000]

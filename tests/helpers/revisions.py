"""A store with data of every kind, written at any schema revision in plain SQL against that revision's tables.

The models match the head revision only, so a store at an earlier revision is filled here by INSERT statements
whose table and column lists come from the migration files (``ADDED``: what each revision brought). ``fill(conn,
shape, content)`` writes the data of every kind revision ``content`` supports into tables as revision ``shape``
has them: ``fill(conn, R, R)`` is a store as the StabDB of revision R left it, ``fill(conn, head, R)`` the same data
written the head way (value_series and every series_id as the head ingest sets them, a rolled-back series' id
left dangling in the history as a rollback leaves it).

The data: the Navion's non-dimensional derivatives at two α (a modal analysis of stored values), one batch
replacing a value (history ``replaced``), one rolled back (history ``rolled_back``, one of its series gone with
it), a forced-oscillation reduction's batch (k and amplitude), a mass case; from 0002 two API keys (a writer's
and a revoked reader's); from 0008 a DATCOM geometry; from 0009 a suspect flag.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
from datetime import UTC, datetime, timedelta
from typing import Any

from fastapi.testclient import TestClient
from sqlalchemy import Connection, Engine, text

from app.backup import dump
from app.db import make_engine
from tests.helpers import cases

# what each revision added (migrations/versions): a table, or a column of a table that already existed
ADDED: dict[str | tuple[str, str], str] = {
    "api_key": "0002", "store_version": "0003", "value_series": "0006", "configuration_geometry": "0008",
    "suspect_flag": "0009", ("derivative_value", "series_id"): "0006", ("value_history", "series_id"): "0006",
    ("value_series", "mach_independent"): "0010",
}
# rows of these tables are data a revision can hold; value_series is only the index of derivative_value
CONTENT_FROM = {"api_key": "0002", "configuration_geometry": "0008", "suspect_flag": "0009"}

CONFIG, TUNNEL, RIG = "upgrade-navion", "upgrade-tunnel", "upgrade-rig"
MACH = 0.158
ALPHAS = (0.0, 4.0)
WRITER_KEY = "sdb_upgrade-writer-" + "w" * 32
REVOKED_KEY = "sdb_upgrade-reader-" + "r" * 32
REPLACED = ("Cm_q", 0.0)  # the value batch 2 replaced (source TUNNEL)
GEOMETRY = {"format": "datcom", "dim": "FT", "namelists": {"OPTINS": {"SREF": 184.0, "CBARR": 5.7, "BLREF": 33.4}},
            "naca": [], "caseid": "Navion (upgrade test)"}
T0 = datetime(2026, 1, 2, 3, 4, 5, 250000, tzinfo=UTC)
SERIES_FIELDS = ("configuration_id", "coefficient", "mach", "beta_deg", "offset_x", "offset_y", "offset_z", "source_id",
                 "delta_deg", "k", "amplitude_deg", "reynolds")
OPTIONAL = ("offset_x", "offset_y", "offset_z", "delta_deg", "k", "amplitude_deg", "reynolds", "uncertainty")


def navion_values() -> dict[tuple[str, float], float]:
    """(coefficient, α) -> value as batch 1 stored it (per rad; CL and CD absolute), stability axes."""
    derivs, coefs = cases.navion_nondimensional()
    out = {}
    for alpha in ALPHAS:
        for name, v in {**coefs, **derivs}.items():
            if name == "CL":
                v = v + derivs["CL_alpha"] * math.radians(alpha)
            elif alpha:
                v = v * 1.05
            out[(name, alpha)] = v
    return out


def replacement() -> float:
    return navion_values()[REPLACED] * 1.1


def _at(minutes: int) -> datetime:
    return T0 + timedelta(minutes=minutes)


def _value(vid: int, coefficient: str, alpha: float, value: float, batch: int, *, source: int = 1, beta: float = 0.0,
           k: float | None = None, amplitude: float | None = None, minutes: int = 1) -> dict[str, Any]:
    return {"id": vid, "configuration_id": 1, "source_id": source, "coefficient": coefficient, "mach": MACH,
            "alpha_deg": alpha, "beta_deg": beta, "offset_x": None, "offset_y": None, "offset_z": None,
            "delta_deg": None, "k": k, "amplitude_deg": amplitude, "reynolds": None, "axes": "stability",
            "value": value, "uncertainty": 0.01 if source == 1 else None, "batch_id": batch,
            "updated_at": _at(minutes)}


def _batch(bid: int, file_name: str, kind: str, on_conflict: str, counts: tuple[int, int, int, int], minutes: int,
           rolled_back: bool = False) -> dict[str, Any]:
    total, inserted, replaced, skipped = counts
    return {"id": bid, "file_name": file_name, "sha256": hashlib.sha256(file_name.encode()).hexdigest(), "kind": kind,
            "status": "rolled_back" if rolled_back else "committed", "on_conflict": on_conflict,
            "rows_total": total, "rows_inserted": inserted, "rows_replaced": replaced, "rows_skipped": skipped,
            "created_at": _at(minutes), "created_by": "upgrade test", "rolled_back_at": _at(minutes + 1) if rolled_back
            else None, "notes": ""}


def _history(hid: int, value: dict[str, Any], reason: str, replaced_by: int | None, minutes: int) -> dict[str, Any]:
    row = {k: v for k, v in value.items() if k not in ("id", "updated_at")}
    return {"id": hid, "value_id": value["id"], **row, "replaced_by_batch_id": replaced_by, "reason": reason,
            "recorded_at": _at(minutes)}


def rows(content: str) -> dict[str, list[dict[str, Any]]]:
    """Every row of the data revision ``content`` supports, with the head's columns, parents first."""
    m, ref = cases.NAVION_MASS, cases.NAVION_REF
    out: dict[str, list[dict[str, Any]]] = {
        "configuration": [{"id": 1, "slug": CONFIG, "name": "Navion (upgrade test)", "vehicle_kind": "aircraft",
                           "description": "every kind of data, written at each schema revision", "s_ref": ref["S"],
                           "b_ref": ref["b"], "c_ref": ref["c"], "length": 8.38, "mrp_x": 2.1, "mrp_y": 0.0,
                           "mrp_z": None, "mrp_datum": "nose", "created_at": T0, "updated_at": T0}],
        "source": [{"id": 1, "slug": TUNNEL, "kind": "measured", "name": "Tunnel", "facility": "tunnel",
                    "method": "static and rotary balance", "citation": "upgrade test", "date": "2020", "notes": "",
                    "default_k": None, "default_amplitude_deg": None, "default_reynolds": 3.1e6, "created_at": T0},
                   {"id": 2, "slug": RIG, "kind": "measured", "name": "Oscillation rig", "facility": "rig",
                    "method": "forced oscillation", "citation": "upgrade test", "date": "2021", "notes": "",
                    "default_k": 0.05, "default_amplitude_deg": 2.0, "default_reynolds": None, "created_at": T0}],
        "mass_case": [{"id": 1, "configuration_id": 1, "name": "nominal", "mass": m["mass"], "ix": m["Ix"],
                       "iy": m["Iy"], "iz": m["Iz"], "ixz": m["Ixz"], "cg_x": 2.3, "cg_y": 0.0, "cg_z": None,
                       "notes": "Nelson's Navion"}],
    }
    first = [_value(i, c, a, v, 1) for i, ((c, a), v) in enumerate(navion_values().items(), 1)]
    old = next(v for v in first if (v["coefficient"], v["alpha_deg"]) == REPLACED)
    new = _value(101, REPLACED[0], REPLACED[1], replacement(), 2, minutes=10)
    gone = [_value(201, "Cn_r", 8.0, -0.2, 3, minutes=20), _value(202, "Cl_p", 0.0, -0.4, 3, beta=5.0, minutes=20)]
    reduced = [_value(301 + i, c, a, v, 4, source=2, k=0.05, amplitude=2.0, minutes=30)
               for i, (c, a, v) in enumerate([("Cm_q", 0.0, -10.2), ("Cm_q", 4.0, -10.9), ("Cm_alphadot", 0.0, -4.1),
                                              ("Cm_alphadot", 4.0, -4.4)])]
    out["ingest_batch"] = [
        _batch(1, "navion.csv", "csv", "reject", (len(first), len(first), 0, 0), 1),
        _batch(2, "fix.csv", "csv", "replace", (1, 0, 1, 0), 10),
        _batch(3, "wrong.csv", "csv", "reject", (2, 2, 0, 0), 20, rolled_back=True),
        _batch(4, "reduction:runs.csv", "reduction", "reject", (4, 4, 0, 0), 30)]
    out["derivative_value"] = [v for v in first if v is not old] + [new, *reduced]
    out["value_history"] = [_history(1, old, "replaced", 2, 10)] + [_history(2 + i, v, "rolled_back", None, 21)
                                                                    for i, v in enumerate(gone)]
    if content >= CONTENT_FROM["api_key"]:
        out["api_key"] = [
            {"id": 1, "name": "upgrade writer", "role": "writer", "prefix": WRITER_KEY[:12],
             "key_hash": hashlib.sha256(WRITER_KEY.encode()).hexdigest(), "created_at": T0, "revoked_at": None},
            {"id": 2, "name": "old reader", "role": "reader", "prefix": REVOKED_KEY[:12],
             "key_hash": hashlib.sha256(REVOKED_KEY.encode()).hexdigest(), "created_at": T0, "revoked_at": _at(5)}]
    if content >= CONTENT_FROM["configuration_geometry"]:
        out["configuration_geometry"] = [{"id": 1, "configuration_id": 1, "version": 1, "document": GEOMETRY,
                                          "origin": "upgrade test", "created_at": _at(2)}]
    return out


def _series(tables: dict[str, list[dict[str, Any]]], content: str) -> None:
    """value_series and every series_id as the head ingest sets them (the rolled-back Cl_p at β 5 had a series of
    its own, removed with it: its history row keeps the id)."""
    keys: dict[tuple[Any, ...], int] = {}
    for v in tables["derivative_value"]:
        v["series_id"] = keys.setdefault(tuple(v[f] for f in SERIES_FIELDS), len(keys) + 1)
    for h in tables["value_history"]:
        h["series_id"] = keys.get(tuple(h[f] for f in SERIES_FIELDS), 99)
    tables["value_series"] = [{"id": i, **dict(zip(SERIES_FIELDS, key, strict=True)), "mach_independent": False}
                              for key, i in keys.items()]
    if content >= CONTENT_FROM["suspect_flag"]:
        v = next(v for v in tables["derivative_value"] if v["coefficient"] == "Cn_beta")
        tables["suspect_flag"] = [{
            "id": 1, "batch_id": 1, "series_id": v["series_id"], **{f: v[f] for f in SERIES_FIELDS},
            "check_name": "per_degree_bounds", "reason": "upgrade test: looks per degree", "ratio": None,
            "other_source_id": None, "points": 2, "typical": 0.072, "created_at": _at(1), "reviewed_by": None,
            "reviewed_at": None}]


def _stamp(value: Any, sqlite: bool) -> Any:
    """A timestamp as the StabDB of any revision stored it: SQLAlchemy's SQLite text form, or timestamptz."""
    if isinstance(value, datetime):
        return value.strftime("%Y-%m-%d %H:%M:%S.%f") if sqlite else value.isoformat()
    if isinstance(value, dict):
        return json.dumps(value)
    return value


def fill(conn: Connection, shape: str, content: str) -> dict[str, list[dict[str, Any]]]:
    """Write the data of revision ``content`` into a store at revision ``shape`` (plain SQL); returns the rows as
    written (head columns; those ``shape`` lacks were left out)."""
    tables = rows(content)
    if shape >= ADDED["value_series"]:
        _series(tables, content)
    sqlite = conn.dialect.name == "sqlite"
    order = ("configuration", "source", "mass_case", "ingest_batch", "api_key", "configuration_geometry",
             "value_series", "derivative_value", "value_history", "suspect_flag")
    for name in order:
        if not tables.get(name) or ADDED.get(name, "0001") > shape:
            continue
        cols = [c for c in tables[name][0] if ADDED.get((name, c), "0001") <= shape]
        conn.execute(text(f"INSERT INTO {name} ({', '.join(cols)}) VALUES ({', '.join(':' + c for c in cols)})"),
                     [{c: _stamp(r[c], sqlite) for c in cols} for r in tables[name]])
        if not sqlite:  # ids were given: the sequence moves past them, as an ingest's would have
            conn.execute(text(f"SELECT setval(pg_get_serial_sequence('{name}', 'id'), (SELECT max(id) FROM {name}))"))
    return tables


_ALIVE: list[Engine] = []  # every engine made here stays referenced: the read cache keys on id(engine)


def engine_for(url: str) -> Engine:
    """An engine on a store these tests fill and ask, never garbage-collected (its id is never another's)."""
    _ALIVE.append(make_engine(url))
    return _ALIVE[-1]


def content_of(revision: str) -> str:
    """The newest revision at or before ``revision`` that brought a kind of data (the same data, written the
    head way, answers for every revision in between)."""
    return max(r for r in ("0001", *CONTENT_FROM.values()) if r <= revision)


def snapshot(engine: Engine) -> dict[str, list[str]]:
    """Every row of every table (the dump), value_series ids replaced by the series' fields: the migration
    numbers series by its own query, the head ingest in arrival order."""
    buf = io.StringIO()
    dump(engine, buf)
    lines = [json.loads(line) for line in buf.getvalue().splitlines()[1:-1]]
    key = {r["r"]["id"]: [r["r"][f] for f in SERIES_FIELDS] for r in lines if r["t"] == "value_series"}
    out: dict[str, list[str]] = {}
    for rec in lines:
        row = dict(rec["r"])
        if rec["t"] == "value_series":
            row.pop("id")
        elif "series_id" in row:  # a series removed by a rollback: the history keeps its id (head) or none (0006)
            row["series_id"] = key.get(row["series_id"])
        out.setdefault(rec["t"], []).append(json.dumps(row, sort_keys=True))
    return {t: sorted(r) for t, r in out.items()}


def curve(c: TestClient) -> list[tuple[float, float]]:
    r = c.get("/api/v1/curves", params={"configuration": CONFIG, "coefficient": "Cm_q", "mach": MACH,
                                        "source": TUNNEL})
    assert r.status_code == 200, r.text
    (series,) = r.json()["series"]
    return [(p["alpha_deg"], p["value"]) for p in series["points"]]


def answers(engine: Engine, content: str) -> dict[str, Any]:
    """What the store answers through the API: a curve, a modal analysis of stored values, keys, geometry and
    suspect flags, rolling back the replacing batch and the reduction's."""
    from app.auth.service import create_key
    from app.db import session_factory, set_engine
    from app.main import app

    set_engine(engine)
    client = TestClient(app, raise_server_exceptions=False)
    if content >= CONTENT_FROM["api_key"]:
        key = WRITER_KEY
    else:  # no keys before 0002: the operator makes one after upgrading
        with session_factory()() as db:
            _, key = create_key(db, "writer", "after the upgrade")
    auth = {"Authorization": f"Bearer {key}"}
    out: dict[str, Any] = {"curve": curve(client)}
    modes = client.post("/api/v1/analysis/modes", json={"stored": {
        "configuration": CONFIG, "condition": {"mach": MACH, "altitude": 0.0}, "motion": {"alpha_deg": 2.0},
        "sources": [TUNNEL]}})
    assert modes.status_code == 200, modes.text
    out["modes"] = modes.json()
    if content >= CONTENT_FROM["api_key"]:
        revoked = client.delete("/api/v1/ingest/2", headers={"Authorization": f"Bearer {REVOKED_KEY}"})
        out["revoked"] = revoked.status_code, revoked.json()["error"]["code"]
    if content >= CONTENT_FROM["configuration_geometry"]:
        out["geometry"] = client.get(f"/api/v1/configurations/{CONFIG}/geometry").json()
    if content >= CONTENT_FROM["suspect_flag"]:
        out["suspects"] = [{k: v for k, v in f.items() if k != "series_id"}
                           for f in client.get("/api/v1/derivatives/suspects").json()]
    out["rollbacks"] = [client.delete(f"/api/v1/ingest/{b}", headers=auth).json() for b in (2, 4)]
    out["after"] = curve(client)
    with engine.connect() as conn:
        out["history"] = conn.execute(text("SELECT reason, batch_id, count(*) FROM value_history "
                                           "GROUP BY reason, batch_id ORDER BY reason, batch_id")).all()
    return out

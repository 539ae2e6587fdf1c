"""Overlapping writes never answer 5xx: two ingests of overlapping points sent at once to a real
server with two ingest processes, in any row order and under any conflict policy, end as if one had run after the
other. The store is checked against both serial orders worked out here from the files alone (which points each
file brings, with which values, under which policy): the values and batches stored, the history rows and both
answers must be exactly those of one of the two orders. On both engines. And in process, on PostgreSQL: a
deadlock made on purpose is retried whole."""

from __future__ import annotations

import itertools
import logging
import random
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sqlalchemy import Engine, bindparam, create_engine, text

from app.config import get_settings
from app.ingest.options import IngestOptions
from app.ingest.report import IngestReport
from app.ingest.service import ingest_file
from tests.helpers.server import Server, serve_param

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
CONFIGURATION = "saccon"
POLICIES = ("reject", "replace", "skip")
_slugs = itertools.count(1)

Point = tuple[int, int, int]  # (source number, Mach number's index, α's index)


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    with serve_param(request, tmp_path_factory, "overlap") as s:  # STABDB_INGEST_PROCESSES: the default, 2
        yield s


@dataclass(frozen=True)
class Upload:
    name: str
    rows: tuple[tuple[Point, str], ...]  # (point, value as written), in file order
    policy: str
    route: str  # "ingest" (multipart, spooled) or "stream" (ingested as it arrives)

    @property
    def values(self) -> dict[Point, float]:
        return {p: float(v) for p, v in self.rows}


def _mach(m: int) -> float:
    return float(f"{0.1 + m / 100:.2f}")


def _alpha(a: int) -> float:
    return float(f"{a / 10 - 5:.1f}")


def _csv(up: Upload, sources: list[str]) -> bytes:
    body = "".join(f"{CONFIGURATION},{sources[s]},Cm_q,{_mach(m):.2f},{_alpha(a):.1f},0,{v}\n"
                   for (s, m, a), v in up.rows)
    return (f"# {up.name}\n" + HEAD + body).encode()  # the comment keeps two files of the same rows apart (sha256)


def _order(points: list[Point], how: str, rnd: random.Random) -> list[Point]:
    if how == "sorted":
        return sorted(points)
    if how == "reversed":
        return sorted(points, reverse=True)
    out = list(points)
    rnd.shuffle(out)
    return out


@st.composite
def overlapping_pairs(draw: st.DrawFn) -> tuple[Upload, Upload]:
    """Two files over one grid of (source, Mach, α): each a random part of it, in sorted, reversed or shuffled order,
    with a common part, values of their own except for a share the second file repeats unchanged."""
    n_sources = draw(st.integers(1, 2))
    n_mach = draw(st.integers(2, 12))
    n_alpha = draw(st.integers(20, 120))
    rnd = draw(st.randoms(use_true_random=False))
    grid = [(s, m, a) for s in range(n_sources) for m in range(n_mach) for a in range(n_alpha)]
    common = set(rnd.sample(grid, max(1, len(grid) // rnd.randint(2, 10))))
    parts = [common | {p for p in grid if rnd.random() < draw(st.floats(0.0, 1.0))} for _ in range(2)]
    unchanged = draw(st.floats(0.0, 1.0))
    ups = []
    for i, part in enumerate(parts):
        how = draw(st.sampled_from(["sorted", "reversed", "shuffled"]))
        rows = tuple((p, f"{-1.0 - i - rnd.randrange(10**6) / 10**6:.6f}") for p in _order(sorted(part), how, rnd))
        if i == 1:  # some points sent again with the first file's value (replace: skipped, not replaced)
            first = dict(ups[0].rows)
            rows = tuple((p, first[p] if p in first and rnd.random() < unchanged else v) for p, v in rows)
        ups.append(Upload(f"f{i}-{how}.csv", rows, draw(st.sampled_from(POLICIES)),
                          draw(st.sampled_from(["ingest", "stream"]))))
    return ups[0], ups[1]


def _new_sources(server: Server, n: int) -> list[str]:
    slugs = []
    for _ in range(n):
        slug = f"overlap-{next(_slugs)}"
        r = httpx.post(server.base + "/api/v1/sources", json={"slug": slug, "kind": "measured", "name": slug},
                       headers={"Authorization": f"Bearer {server.key}"}, timeout=30)
        assert r.status_code == 201, r.text
        slugs.append(slug)
    return slugs


def _send(server: Server, up: Upload, data: bytes) -> httpx.Response:
    auth = {"Authorization": f"Bearer {server.key}"}
    if up.route == "stream":
        return httpx.post(server.base + "/api/v1/ingest/stream", content=data, timeout=300,
                          params={"file_name": up.name, "on_conflict": up.policy},
                          headers={**auth, "Content-Type": "text/csv"})
    return httpx.post(server.base + "/api/v1/ingest", files={"file": (up.name, data)},
                      data={"on_conflict": up.policy}, headers=auth, timeout=300)


def _at_once(server: Server, ups: tuple[Upload, Upload], sources: list[str]) -> list[httpx.Response]:
    bodies = [_csv(up, sources) for up in ups]
    out: list[httpx.Response | BaseException | None] = [None, None]
    start = threading.Barrier(2)

    def run(i: int) -> None:
        start.wait()
        try:
            out[i] = _send(server, ups[i], bodies[i])
        except BaseException as exc:  # handed to the test's thread
            out[i] = exc

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(600)
    for r in out:
        if not isinstance(r, httpx.Response):
            raise AssertionError(f"no answer: {r!r}")
    return out  # type: ignore[return-value]


@dataclass
class Outcome:
    """What a serial order leaves: per file its answer (status code, inserted, replaced, skipped, conflicts), and
    the store (point → (value, file)) and history ((point, old value, its file, replacing file))."""

    answers: list[tuple[int, int, int, int, int]]
    store: dict[Point, tuple[float, int]]
    history: set[tuple[Point, float, int, int]]


def _serial(ups: tuple[Upload, Upload], first: int) -> Outcome:
    """The outcome when file ``first`` runs alone on the empty store and then the other one (the README: reject
    refuses a file with any conflict, listing each; replace overwrites changed values, keeping the old ones in the
    history, and skips unchanged ones; skip keeps what is stored)."""
    x, y = first, 1 - first
    store = {p: (v, x) for p, v in ups[x].values.items()}
    answers: list[tuple[int, int, int, int, int]] = [(0, 0, 0, 0, 0)] * 2
    answers[x] = (201, len(store), 0, 0, 0)
    history: set[tuple[Point, float, int, int]] = set()
    mine = ups[y].values
    overlap = [p for p in mine if p in store]
    if ups[y].policy == "reject" and overlap:
        answers[y] = (422, 0, 0, 0, len(overlap))
        return Outcome(answers, store, history)
    inserted = replaced = 0
    for p, v in mine.items():
        if p not in store:
            store[p] = (v, y)
            inserted += 1
        elif ups[y].policy == "replace" and v != store[p][0]:
            history.add((p, store[p][0], x, y))
            store[p] = (v, y)
            replaced += 1
    answers[y] = (201, inserted, replaced, len(mine) - inserted - replaced, 0)
    return Outcome(answers, store, history)


def _answer(r: httpx.Response) -> tuple[int, int, int, int, int]:
    body = r.json()
    if r.status_code == 422:
        report = body["error"]["report"]
        assert all("conflicts with the stored" in e["message"] for e in report["errors"]), report["errors"][:3]
        return 422, 0, 0, 0, report["error_count"]
    return r.status_code, body["inserted"], body["replaced"], body["skipped"], 0


def _observed(server: Server, sources: list[str], batches: dict[int, int]) -> tuple[dict[Point, tuple[float, int]],
                                                                                     set[tuple[Point, float, int, int]]]:
    """The store as the database holds it for these sources, with batches turned back into file numbers."""
    eng = create_engine(server.url)
    try:
        with eng.connect() as c:
            src = dict(c.execute(text("SELECT slug, id FROM source WHERE slug IN :s").bindparams(
                bindparam("s", expanding=True)), {"s": sources}).all())
            index = {src[slug]: i for i, slug in enumerate(sources)}
            machs = {_mach(m): m for m in range(100)}
            alphas = {_alpha(a): a for a in range(1000)}

            def point(source_id: int, mach: float, alpha: float) -> Point:
                return index[source_id], machs[mach], alphas[alpha]

            ids = list(index)
            store: dict[Point, tuple[float, int]] = {}
            for r in c.execute(text("SELECT d.source_id, d.mach, d.alpha_deg, d.value, d.batch_id, s.mach AS smach, "
                                    "s.source_id AS ssource FROM derivative_value d JOIN value_series s "
                                    "ON s.id = d.series_id WHERE d.source_id IN :ids").bindparams(
                                        bindparam("ids", expanding=True)), {"ids": ids}):
                assert (r.smach, r.ssource) == (r.mach, r.source_id)  # each value in the series its fields name
                p = point(r.source_id, r.mach, r.alpha_deg)
                assert p not in store, f"{p} stored twice"
                store[p] = (r.value, batches[r.batch_id])
            history = {(point(r.source_id, r.mach, r.alpha_deg), r.value, batches[r.batch_id],
                        batches[r.replaced_by_batch_id])
                       for r in c.execute(text("SELECT source_id, mach, alpha_deg, value, batch_id, replaced_by_batch_id "
                                               "FROM value_history WHERE source_id IN :ids AND reason = 'replaced'")
                                          .bindparams(bindparam("ids", expanding=True)),
                                          {"ids": ids})}
            n_hist = c.execute(text("SELECT count(*) FROM value_history WHERE source_id IN :ids").bindparams(
                bindparam("ids", expanding=True)), {"ids": ids}).scalar_one()
            assert n_hist == len(history), "a history row recorded twice, or one not a replacement"
    finally:
        eng.dispose()
    return store, history


def check_overlapping(server: Server, ups: tuple[Upload, Upload]) -> None:
    sources = _new_sources(server, 1 + max(p[0] for up in ups for p, _ in up.rows))
    responses = _at_once(server, ups, sources)
    assert all(r.status_code < 500 for r in responses), [(r.status_code, r.text[:300]) for r in responses]
    answers = [_answer(r) for r in responses]
    batches = {r.json()["batch"]: i for i, r in enumerate(responses) if r.status_code == 201}
    store, history = _observed(server, sources, batches)
    orders = [_serial(ups, first) for first in (0, 1)]
    seen = Outcome(answers, store, history)
    assert any(seen == o for o in orders), (
        f"answers {answers}; one serial order gives {orders[0].answers}, the other {orders[1].answers}; "
        f"stored {len(store)} points, {len(history)} history rows; expected {[len(o.store) for o in orders]} and "
        f"{[len(o.history) for o in orders]}")


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(ups=overlapping_pairs())
def test_two_overlapping_ingests_end_as_one_after_the_other(server: Server, ups: tuple[Upload, Upload]) -> None:
    check_overlapping(server, ups)


@pytest.mark.parametrize("second", ["reject", "replace"])
def test_200k_points_in_reverse_order_never_deadlock(server: Server, second: str) -> None:
    """The deadlock as it was found: the same 200,000 points, one file in reverse row order, sent at once (PostgreSQL
    answered 500 after a deadlock on the series key, 3 runs of 3)."""
    grid = [(s, m, a) for s in range(4) for m in range(50) for a in range(1000)]
    rows = tuple((p, f"{-0.5 - p[2] / 10**4:.6f}") for p in grid)
    other = tuple((p, f"{-0.7 - p[2] / 10**4:.6f}") for p in reversed(grid))
    check_overlapping(server, (Upload("sorted.csv", rows, "reject", "ingest"),
                               Upload("reversed.csv", other, second, "stream")))


def test_a_deadlock_victim_is_run_again_whole(seeded: Engine, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             caplog: pytest.LogCaptureFixture) -> None:
    """Two files over the same two (configuration, source) pairs, in opposite order, each holding its first pair
    when the other asks for it: PostgreSQL aborts one as a deadlock, and the ingest runs it again with both pairs
    locked first; the two then end as one after the other (SQLite's one writer cannot deadlock)."""
    if seeded.dialect.name != "postgresql":
        pytest.skip("SQLite has one writer at a time")
    monkeypatch.setenv("STABDB_INGEST_CHUNK_ROWS", "1024")
    get_settings.cache_clear()
    pairs = ["seed001-saccon-fluent", "seed001-saccon-dnw-nwb"]
    rows = [f"saccon,{src},Cl_r,{5 + m / 100:.2f},{a / 10:.1f},0," for src in pairs for m in range(5) for a in range(1000)]
    paths = []
    for i, order in enumerate([rows, rows[5000:] + rows[:5000]]):  # the second file starts with the other pair
        path = tmp_path / f"f{i}.csv"
        path.write_text(HEAD + "".join(f"{r}{-1 - i}\n" for r in order))
        paths.append(path)
    both_hold_their_first = threading.Barrier(2, timeout=60)
    reports: list[IngestReport] = []

    def run(path: Path) -> None:
        waited: list[int] = []

        def progress(_rows: int) -> None:  # after the first chunk only: this ingest holds its first pair, not yet the other
            if not waited:
                waited.append(1)
                both_hold_their_first.wait()

        with path.open("rb") as fh:
            reports.append(ingest_file(fh, path.name, IngestOptions(), engine=seeded, progress=progress))

    caplog.set_level(logging.INFO, logger="stabdb.ingest")
    try:
        threads = [threading.Thread(target=run, args=(p,)) for p in paths]
        for t in threads:
            t.start()
        for t in threads:
            t.join(300)
    finally:
        get_settings.cache_clear()
    assert sorted((r.status, r.inserted, r.error_count) for r in reports) == [("committed", 10_000, 0),
                                                                            ("rejected", 0, 10_000)], reports
    assert any("running it again" in r.getMessage() and "deadlock" in r.getMessage() for r in caplog.records)
    winner = next(r for r in reports if r.status == "committed")
    with seeded.connect() as c:
        stored = c.execute(text("SELECT count(*), count(DISTINCT value), min(batch_id), max(batch_id) "
                                "FROM derivative_value WHERE coefficient = 'Cl_r' AND mach >= 5 AND source_id IN "
                                "(SELECT id FROM source WHERE slug LIKE 'seed001-saccon-%')")).one()
    assert tuple(stored) == (10_000, 1, winner.batch, winner.batch)

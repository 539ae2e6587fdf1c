"""STABDB_INGEST_DUTY: an ingest pauses after each COPY batch for (1/duty − 1) times the batch's write, so reads
served from the same cores keep more of them (docs/benchmarks.md, reads during an ingest), while the rest of the
host keeps STABDB_INGEST_BUSY_CORES busy (app/ingest/pacing.py; 0: always); at 1 it never pauses. The pauses are
counted through ``time.sleep`` (the standard library's), not timed."""

from __future__ import annotations

from pathlib import Path

import pytest
from sqlalchemy import Engine

from app.config import get_settings
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file
from tests.helpers.api import count_values

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
ROWS = 3000  # three batches of 1,024 rows


def _ingest_counting_pauses(engine: Engine, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, duty: str,
                            coefficient: str) -> tuple[object, list[float]]:
    monkeypatch.setenv("STABDB_INGEST_CHUNK_ROWS", "1024")
    monkeypatch.setenv("STABDB_INGEST_DUTY", duty)
    monkeypatch.setenv("STABDB_INGEST_BUSY_CORES", "0")  # whatever the host is doing
    get_settings.cache_clear()
    path = tmp_path / f"{coefficient}.csv"
    path.write_text(HEAD + "".join(f"saccon,seed001-saccon-fluent,{coefficient},{3 + i // 1000 * 0.01:.2f},"
                                   f"{(i % 1000) * 0.1:.1f},0,{i}\n" for i in range(ROWS)))
    pauses: list[float] = []
    import app.ingest.pacing as pacing

    real = pacing.time.sleep
    monkeypatch.setattr(pacing.time, "sleep", lambda s: (pauses.append(s), real(0))[1])
    try:
        with path.open("rb") as fh:
            report = ingest_file(fh, path.name, IngestOptions(), engine=engine)
    finally:
        monkeypatch.setattr(pacing.time, "sleep", real)
        get_settings.cache_clear()
    return report, pauses


def test_a_paced_ingest_pauses_after_each_batch_and_commits_everything(seeded: Engine, tmp_path: Path,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    before = count_values(seeded)
    report, pauses = _ingest_counting_pauses(seeded, tmp_path, monkeypatch, "0.25", "Cm_q")
    assert report.status == "committed" and report.inserted == ROWS, report  # type: ignore[attr-defined]
    assert count_values(seeded) == before + ROWS
    assert len(pauses) >= 3 and all(p > 0 for p in pauses)  # one after each batch's write, three times its length


def test_an_unpaced_ingest_never_pauses(seeded: Engine, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    report, pauses = _ingest_counting_pauses(seeded, tmp_path, monkeypatch, "1", "Cn_r")
    assert report.status == "committed" and report.inserted == ROWS, report  # type: ignore[attr-defined]
    assert pauses == []


def test_a_duty_outside_0_to_1_and_negative_busy_cores_are_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    for name, bad in (("DUTY", "0"), ("DUTY", "1.5"), ("DUTY", "-1"), ("BUSY_CORES", "-0.5")):
        monkeypatch.setenv(f"STABDB_INGEST_{name}", bad)
        get_settings.cache_clear()
        with pytest.raises(ValueError, match=f"ingest_{name.lower()}"):
            get_settings()
        monkeypatch.delenv(f"STABDB_INGEST_{name}")
    get_settings.cache_clear()

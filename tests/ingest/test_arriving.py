"""The spool file read while it is written (app/ingest/arriving.py): a reader behind a writer on another thread
gets every byte in order and b"" only at the true end; seeking to the end waits for it; an abandoned or stalled
upload raises instead of looking like a short file."""

from __future__ import annotations

import hashlib
import io
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.ingest.arriving import Abandoned, Arrival, ArrivingFile


def _writer(arrival: Arrival, pieces: list[bytes], pause: float, end: bool = True) -> threading.Thread:
    def run() -> None:
        for p in pieces:
            time.sleep(pause)
            assert arrival.write(p)
        time.sleep(pause)
        arrival.end() if end else arrival.abandon()

    t = threading.Thread(target=run)
    t.start()
    return t


@settings(max_examples=25, deadline=None)
@given(pieces=st.lists(st.binary(min_size=0, max_size=3000), max_size=12),
       read_size=st.integers(min_value=1, max_value=5000))
def test_the_reader_gets_exactly_what_was_written(tmp_path_factory: pytest.TempPathFactory, pieces: list[bytes],
                                                  read_size: int) -> None:
    arrival = Arrival(tmp_path_factory.mktemp("arrive"), limit=1 << 20)
    try:
        reader = ArrivingFile(arrival.path)
        t = _writer(arrival, pieces, 0.001)
        got = bytearray()
        while block := reader.read(read_size):
            got += block
        t.join()
        assert bytes(got) == b"".join(pieces)
        assert reader.sha256() == hashlib.sha256(b"".join(pieces)).hexdigest()
        reader.seek(0)  # and read again from the start, as the ingest's re-read after a duplicate does
        assert reader.read() == b"".join(pieces)
        reader.close()
    finally:
        arrival.close()


@pytest.fixture
def arrival(tmp_path: Path) -> Iterator[Arrival]:
    upload = Arrival(tmp_path, limit=1 << 20)
    yield upload
    upload.close()


def test_seeking_to_the_end_waits_for_it(arrival: Arrival) -> None:
    reader = io.BufferedReader(ArrivingFile(arrival.path))
    t = _writer(arrival, [b"a" * 100, b"b" * 50], 0.05)
    assert reader.seek(-10, io.SEEK_END) == 140  # not 90 or 0: it waited for the end marker
    assert reader.read() == b"b" * 10
    t.join()


def test_an_abandoned_upload_raises_instead_of_ending(arrival: Arrival) -> None:
    reader = ArrivingFile(arrival.path)
    t = _writer(arrival, [b"x" * 1000], 0.01, end=False)
    assert reader.read(1000) == b"x" * 1000
    with pytest.raises(Abandoned):
        reader.read(1000)
    t.join()


def test_a_stalled_upload_raises_after_the_idle_time(arrival: Arrival) -> None:
    assert arrival.write(b"y" * 10)
    reader = ArrivingFile(arrival.path, idle_s=0.2)
    assert reader.read(10) == b"y" * 10
    with pytest.raises(Abandoned, match="neither grew nor ended"):
        reader.read(10)


def test_the_limit_is_counted_before_writing_and_nothing_is_left(tmp_path: Path) -> None:
    arrival = Arrival(tmp_path, limit=100)
    assert arrival.write(b"z" * 60)
    assert not arrival.write(b"z" * 41)  # would pass the limit: refused, not written
    assert arrival.path.stat().st_size == 60 and arrival.size == 60
    assert arrival.write(b"z" * 40, keep=False)  # counted and hashed only
    assert arrival.path.stat().st_size == 60 and arrival.sha256 == hashlib.sha256(b"z" * 100).hexdigest()
    arrival.close()
    assert list(tmp_path.iterdir()) == []


def test_a_writer_gone_without_a_marker_is_abandoned(arrival: Arrival) -> None:
    """The web worker's request was cancelled and its spool directory removed: the reader stops at once."""
    assert arrival.write(b"w" * 10)
    reader = ArrivingFile(arrival.path)
    assert reader.read(10) == b"w" * 10
    arrival.close()
    with pytest.raises(Abandoned, match="removed"):
        reader.read(10)

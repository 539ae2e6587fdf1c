"""Heavy requests are computed in the web worker's analysis process (app/compute.py), on a real server per engine:
a stored model is read there, and an analysis process killed under a request is a 503 with Retry-After, after
which a new process answers the next request as the first one was answered."""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests.helpers.api import assert_envelope
from tests.helpers.models import navion_inline_nd
from tests.helpers.server import Server, pool_processes, serve_param

STORED = {"stored": {"configuration": "f-16", "condition": {"mach": 0.3, "altitude": 3000.0},
                     "motion": {"load_factor": 1}}}
# a Monte-Carlo of about a second: time to kill the process under it
SLOW = {**navion_inline_nd(), "samples": 20_000, "cloud_points": 0,
        "uncertainties": {"Cm_q": 30.0, "Cm_alpha": 1.0, "Cn_r": 6.0, "Cl_p": 6.0, "Cn_beta": 1.0}}


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    with serve_param(request, tmp_path_factory, "compute") as s:
        yield s


def _computing(pid: int) -> bool:
    """The process's main thread (the one that runs the jobs) is running, not waiting for a job."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(") ", 1)[1].split()[0] == "R"
    except (OSError, IndexError):
        return False


def _poll(check: object, seconds: float) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if check():  # type: ignore[operator]
            return True
        time.sleep(0.005)
    return False


def test_a_killed_analysis_process_is_a_503_and_the_next_request_works(server: Server) -> None:
    first = httpx.post(f"{server.base}/api/v1/analysis/modes", json=STORED, timeout=120)
    assert first.status_code == 200, first.text
    processes = pool_processes(server.pid, "stabdb-analysis")
    assert len(processes) == 1 and processes[0] != server.pid, processes
    got: dict[str, httpx.Response] = {}
    sender = threading.Thread(target=lambda: got.update(
        r=httpx.post(f"{server.base}/api/v1/analysis/uncertainty", json=SLOW, timeout=120)))
    sender.start()
    try:
        assert _poll(lambda: _computing(processes[0]), 60), "the analysis process never started computing"
        os.kill(processes[0], signal.SIGKILL)
    finally:
        sender.join(120)
    err = assert_envelope(got["r"], 503)
    assert err["code"] == "unavailable" and "analysis process" in err["message"], err
    assert got["r"].headers.get("retry-after", "").isdigit(), got["r"].headers
    again = httpx.post(f"{server.base}/api/v1/analysis/modes", json=STORED, timeout=120)
    assert again.status_code == 200, again.text
    assert again.json() == first.json()
    assert pool_processes(server.pid, "stabdb-analysis") not in ([], processes)  # a new process answered

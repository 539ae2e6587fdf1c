"""The heavy requests (analysis, reduction) computed in the web worker's analysis processes (``app.processes``),
never on its own threads: numpy's batched solves release the interpreter lock, but the Python between them (the
mode matching, the quantiles, the answer's models and its serialisation) held it in runs that the worker's event
loop, and with it ``/healthz``, waited behind (docs/benchmarks.md, "/healthz under load").

The route keeps its place in the Guard's pool (``app.limits.heavy``: STABDB_ANALYSIS_CONCURRENCY places,
STABDB_ANALYSIS_QUEUE waiting) while its thread waits here for the answer, so what is refused, queued and
budgeted is as before. A job crosses as a module-level function and its arguments (the validated request model,
plain values) and comes back as the finished answer (the JSON or Arrow bytes, or the service's result), so the
worker only parses the request and sends bytes. An application error comes back as itself; a process that dies
under a request is a 503 with Retry-After, and a new process computes the next one. With
STABDB_ANALYSIS_PROCESSES=0 everything is computed on the calling thread, as before.
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import os
from collections.abc import Callable
from typing import Any, TypeVar

from fastapi import Response

from app.config import get_settings
from app.db import engine_url, make_engine, set_engine
from app.errors import AppError, refused_value
from app.processes import Pool, Raised
from app.responses import JSON, to_json

T = TypeVar("T")
log = logging.getLogger("stabdb.compute")
# what each analysis process imports as it starts, so that its first request does not (about a second)
WARM = ("app.analysis.service", "app.analysis.studies", "app.analysis.report", "app.reduction.service", "pyarrow")
NICE = 10  # an analysis process yields a shared CPU to its web worker's event loop (and to reads, ingests)


def _start(url: str) -> None:
    """In each analysis process as it starts: a lower scheduling priority than the web worker's (``NICE``: where
    a worker and its analysis process share a core, the kernel runs the event loop first), its engine on the app's
    database (a stored model is read there), and the imports of every heavy route."""
    from app.arrow_start import arrow_without_pandas

    with contextlib.suppress(OSError):
        os.nice(NICE)

    set_engine(make_engine(url))
    arrow_without_pandas()
    for name in WARM:
        importlib.import_module(name)


POOL = Pool("stabdb-analysis", lambda: get_settings().analysis_processes,
            "the analysis process died while computing this request; try again", _start, lambda: (engine_url(),))
STARTED_S = 60.0  # [s] the longest a starting web worker waits for its analysis processes


def start() -> None:
    """Web app startup: every analysis process started and waited for (their imports), so the worker's first
    analyses do not hold their places, and the queued ones their 2 s, while it imports."""
    if POOL.size() and not POOL.wait_started(STARTED_S):
        log.warning("the analysis processes had not started after %g s; the first analyses wait for them", STARTED_S)


shutdown = POOL.shutdown  # web app shutdown


def _call(fn: Callable[..., T], args: tuple[Any, ...]) -> T | Raised:
    """In the analysis process: ``fn(*args)``, or the application error it raised, as it can cross back."""
    from sqlalchemy.exc import DataError

    try:
        return fn(*args)
    except AppError as exc:
        return Raised.of(exc)
    except DataError as exc:  # the 422 the app's handler makes of it (a stored model's slug the database refused)
        return Raised.of(refused_value(exc))


def compute(fn: Callable[..., T], *args: Any) -> T:
    """``fn(*args)`` in one of this worker's analysis processes (STABDB_ANALYSIS_PROCESSES; 0: here), waited
    for on the calling thread. ``fn`` must be a module-level function, its arguments and result picklable."""
    if get_settings().analysis_processes == 0:
        return fn(*args)
    out: T = POOL.run(_call, fn, args)
    return out


def _as_json(fn: Callable[..., Any], *args: Any) -> bytes:
    return to_json(fn(*args))


def json_answer(fn: Callable[..., Any], *args: Any) -> Response:
    """The JSON response of ``fn(*args)`` (a response model or plain JSON data), computed and serialised by
    ``compute``."""
    return Response(content=compute(_as_json, fn, *args), media_type=JSON)

"""Pools of processes that live and die with the web worker that started them: the ingest processes
(``app.ingest.process``) and the analysis processes (``app.compute``). Each has its own interpreter lock, so the
work sent there neither stalls the worker's event loop and its other requests nor waits for them.

A pool is started as the worker starts (``Pool.warm``: spawning a process and importing what it runs is the slow part
of a first job) and kept. Its processes end with the worker (docs/ingest_crashes.md): on Linux the kernel kills them when
the thread that started them ends (``prctl(PR_SET_PDEATHSIG, SIGKILL)``; they are all started from one thread that
lives as long as the worker, ``_on_keeper``); elsewhere, and as a second guard, a thread in each polls its parent pid
and ends the process when the parent is gone. An application error raised in a pool's process comes back as the
same error class (``Raised``), so the error envelope is the one of in-process work. A process that dies under a
job is answered with a 503 and Retry-After, and a new pool is started for the next job (``Pool.lost``).
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import os
import queue
import signal
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from multiprocessing.context import SpawnContext, SpawnProcess
from multiprocessing.process import BaseProcess
from typing import Any, TypeVar

from app import errors
from app.errors import Unavailable

T = TypeVar("T")
log = logging.getLogger("stabdb.processes")
PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
PR_SET_NAME = 15  # <linux/prctl.h>: the name ps, top and /proc/<pid>/comm show
WATCH_S = 0.05  # [s] how often a pool's process checks that its web worker is still there (the fallback guard)
RETRY_AFTER_S = 1  # [s] a 503 for a lost process: a new pool is ready in about a second
_parent: int | None = None  # in a pool's process: the pid of the web worker that started it


def parent_gone() -> bool:
    """In a pool's process: whether the web worker that started it has ended (False outside a pool's process)."""
    return _parent is not None and os.getppid() != _parent


def _watch_parent(parent: int) -> None:
    """The portable guard (and the one that covers a lost death signal): end this process once its parent is gone
    (the process is then re-parented, so ``getppid`` changes)."""
    while os.getppid() == parent:
        time.sleep(WATCH_S)
    os._exit(70)


def _bind_to_parent(parent: int, name: str) -> None:
    """In each pool's process as it starts: end with the web worker ``parent`` (on Linux the kernel sends SIGKILL
    the moment the parent thread ends, prctl(2), PR_SET_PDEATHSIG), and be called ``name`` in ps and top. A parent
    that died before the signal was asked for is seen by the ``getppid`` check after it."""
    global _parent
    _parent = parent
    if sys.platform == "linux":
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, ctypes.c_ulong(signal.SIGKILL), ctypes.c_ulong(0), ctypes.c_ulong(0),
                      ctypes.c_ulong(0)) != 0:
            log.warning("prctl(PR_SET_PDEATHSIG) failed (errno %d): only the parent watch ends this process",
                        ctypes.get_errno())
        libc.prctl(PR_SET_NAME, ctypes.c_char_p(name.encode()[:15]), 0, 0, 0)
    if os.getppid() != parent:
        os._exit(70)
    threading.Thread(target=_watch_parent, args=(parent,), name="stabdb-parent-watch", daemon=True).start()


def _begin(parent: int, name: str, init: Callable[..., None] | None, args: tuple[Any, ...]) -> None:
    """The initializer of every pool's process: bound to its web worker, then the pool's own start-up."""
    _bind_to_parent(parent, name)
    if init is not None:
        init(*args)


_keeper: threading.Thread | None = None
_keeper_jobs: queue.SimpleQueue[tuple[Callable[[], Any], Future[Any]]] = queue.SimpleQueue()
_keeper_lock = threading.Lock()


def _keep() -> None:
    while True:
        job, done = _keeper_jobs.get()
        try:
            done.set_result(job())
        except BaseException as exc:
            done.set_exception(exc)


def _on_keeper(job: Callable[[], T]) -> T:
    """``job()`` on the one thread that starts every pool's processes. PR_SET_PDEATHSIG fires when the thread that
    started a process ends, not its process (prctl(2)), and request threads come and go (anyio ends a thread idle
    for 10 s), so the processes are all started from this thread, which lives as long as the web worker."""
    global _keeper
    if threading.current_thread() is _keeper:
        return job()
    with _keeper_lock:
        if _keeper is None or not _keeper.is_alive():
            _keeper = threading.Thread(target=_keep, name="stabdb-process-keeper", daemon=True)
            _keeper.start()
    done: Future[T] = Future()
    _keeper_jobs.put((job, done))
    return done.result()


@dataclass(frozen=True)
class Raised:
    """An application error raised in a pool's process, as it crosses back (``errors.AppError`` subclasses do not
    all pickle with their arguments): raised again in the web worker as the same class."""

    kind: str
    message: str
    details: list[dict[str, Any]] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def of(cls, exc: errors.AppError) -> Raised:
        return cls(type(exc).__name__, exc.message, exc.details, exc.extra)

    def error(self) -> errors.AppError:
        cls = getattr(errors, self.kind, errors.AppError)
        return cls(self.message, self.details, **self.extra)  # type: ignore[no-any-return]


def answer(out: T | Raised) -> T:
    """What a job returned, or its application error raised here."""
    if isinstance(out, Raised):
        raise out.error()
    return out


def _ready() -> bool:
    return True


class _Recording(SpawnContext):
    """The spawn start method, keeping every process started through it: ``ProcessPoolExecutor`` launches its
    workers with the context it is given (``mp_context``: "used to launch the workers", concurrent.futures docs), so
    this is a pool's own record of its processes, with no look at the executor's private state."""

    def __init__(self) -> None:
        super().__init__()
        self.processes: list[BaseProcess] = []

    def Process(self, *args: Any, **kwargs: Any) -> SpawnProcess:  # type: ignore[override]
        """A spawn process, as ``SpawnContext.Process`` makes it, recorded (a method here, a class there)."""
        process = SpawnProcess(*args, **kwargs)
        self.processes.append(process)
        return process


class Pool:
    """A pool of ``size()`` processes per web worker, named ``name``, each started by ``init(*init_args())`` (after
    it is bound to the worker); ``lost`` is the 503's message when one dies under a job."""

    def __init__(self, name: str, size: Callable[[], int], lost: str, init: Callable[..., None] | None = None,
                 init_args: Callable[[], tuple[Any, ...]] = tuple) -> None:
        self.name, self.size, self.lost_message = name, size, lost
        self.init, self.init_args = init, init_args
        self.running: ProcessPoolExecutor | None = None
        self._context = _Recording()  # the running pool's processes
        self._started: list[Future[bool]] = []
        self._jobs: set[Future[Any]] = set()  # submitted and not yet done (under _lock)
        self._lock = threading.Lock()

    def _new(self, size: int) -> ProcessPoolExecutor:
        """A pool with its ``size`` processes started (on the keeper thread), not waited for: processes start on
        demand, one per job submitted while none is idle, so ``size`` jobs at once start ``size`` of them, and no
        later submit starts another."""
        self._context = _Recording()
        pool = ProcessPoolExecutor(max_workers=size, mp_context=self._context,
                                   initializer=_begin, initargs=(os.getpid(), self.name, self.init, self.init_args()))
        self._started = [pool.submit(_ready) for _ in range(size)]
        return pool

    def executor(self) -> ProcessPoolExecutor:
        size = self.size()
        with self._lock:
            if self.running is None:
                self.running = _on_keeper(lambda: self._new(size))
            return self.running

    def warm(self) -> None:
        """Start every process now, without waiting for them (web app startup); nothing when ``size()`` is 0."""
        if self.size():
            self.executor()

    def pids(self) -> list[int]:
        """The process ids of the running pool's processes, as they were started (none before ``warm``)."""
        with self._lock:
            running, processes = self.running, list(self._context.processes)
        return [p.pid for p in processes if p.pid is not None] if running is not None else []

    def wait_started(self, timeout: float) -> bool:
        """Start every process (``warm``) and wait, at most ``timeout`` [s], until each has started (its imports
        done): whether they all did in time."""
        self.warm()
        done, pending = wait(self._started, timeout)
        return not pending and all(f.exception() is None for f in done)

    def shutdown(self) -> None:
        """Let running jobs finish, drop queued ones, and stop the processes (web app shutdown). With no job
        running, the processes are ended at once: one still starting (importing, connecting) holds no transaction,
        and waiting for it made a stop right after a start on a loaded machine outlast a container's stop grace
        period."""
        with self._lock:
            pool, self.running, idle = self.running, None, not self._jobs
            procs = [p for p in self._context.processes if p.pid is not None]  # the pool's own record of them
        if pool is None:
            return
        if not idle:
            pool.shutdown(wait=True, cancel_futures=True)
            return
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in procs:
            proc.terminate()
        for proc in procs:
            proc.join(timeout=5)

    def lost(self, broken: ProcessPoolExecutor, exc: BrokenProcessPool) -> Unavailable:
        """A process died under a job (killed, out of memory): a new pool for the next job (unless another request
        has already started it), and the 503 to answer."""
        log.error("a %s process died under a job: %s", self.name, exc)
        with self._lock:
            if self.running is broken:
                self.running = None
        broken.shutdown(wait=False, cancel_futures=True)
        with contextlib.suppress(Exception):  # a pool that cannot start is reported by the next job
            self.warm()
        return Unavailable(self.lost_message, headers={"Retry-After": str(RETRY_AFTER_S)})

    def submit(self, fn: Callable[..., T], *args: Any) -> tuple[ProcessPoolExecutor, Future[T]]:
        """``fn(*args)`` started in one of the processes: the pool it went to (for ``lost``) and its future."""
        pool = self.executor()
        try:
            future = pool.submit(fn, *args)
        except BrokenProcessPool as exc:
            raise self.lost(pool, exc) from exc
        with self._lock:
            self._jobs.add(future)
        future.add_done_callback(self._done)
        return pool, future

    def _done(self, future: Future[Any]) -> None:
        with self._lock:
            self._jobs.discard(future)

    def run(self, fn: Callable[..., T | Raised], *args: Any) -> T:
        """``fn(*args)`` in one of the processes, waited for here: its result, or its application error raised
        here, or the 503 of ``lost``."""
        pool, future = self.submit(fn, *args)
        try:
            return answer(future.result())
        except BrokenProcessPool as exc:
            raise self.lost(pool, exc) from exc

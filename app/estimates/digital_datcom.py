"""Digital DATCOM itself as an estimate's engine (docs/estimation.md, "Estimates on request"): the program the
server's operator names (STABDB_DATCOM, or the CLI's ``--datcom``; never a path from an API client) runs on the
deck in a scratch directory with a time limit (STABDB_DATCOM_TIMEOUT_S), and its print file is read by the same
importer as ``stabdb import datcom``."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from app.errors import Invalid, TimedOut

ENGINES = ("stabdb", "digital-datcom", "both")
NOT_CONFIGURED = ("Digital DATCOM is not configured: set STABDB_DATCOM to its executable (the CLI also takes "
                  "--datcom PATH), or use engine stabdb")


@dataclass(frozen=True)
class Run:
    """One run of the program: its print file (for006, ``datcom.out``) and what names the run."""

    output: bytes
    executable: str  # the executable's file name
    executable_sha256: str
    seconds: float  # wall time of the run [s]


def executable(path: Path | None) -> Path:
    """The configured executable, checked: a 422 on ``engine`` naming STABDB_DATCOM/--datcom when there is none,
    it is not a file, or it may not be run."""
    if path is None:
        raise Invalid.at("engine", "digital-datcom", NOT_CONFIGURED)
    if not path.is_file() or not os.access(path, os.X_OK):
        raise Invalid.at("engine", "digital-datcom", f"STABDB_DATCOM (or --datcom) names {path.name!r}, which is not "
                         "an executable file on this server")
    return path


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run(exe: Path, deck: str, timeout_s: float) -> Run:
    """Run ``exe`` on ``deck`` (its text) in a scratch directory, removed on every path: the program reads the deck
    file whose name it is given on its standard input (``for005.dat``) and writes ``datcom.out`` there. Past
    ``timeout_s`` [s] the program and every process it started are killed (their own process group) and
    ``TimedOut`` (504) is raised; a run that writes no print file is an ``Invalid`` on ``file`` with the tail of
    its console."""
    import time

    with tempfile.TemporaryDirectory(prefix="stabdb-datcom-") as scratch:
        work = Path(scratch)
        (work / "for005.dat").write_text(deck.replace("\r", ""), encoding="utf-8")
        t0 = time.perf_counter()
        with (work / "console.log").open("wb") as console:
            proc = subprocess.Popen([str(exe)], stdin=subprocess.PIPE, stdout=console, stderr=subprocess.STDOUT,
                                    cwd=work, start_new_session=True, env={"PATH": "/usr/bin:/bin", "LC_ALL": "C"})
            try:
                proc.communicate(b"for005.dat\n", timeout=timeout_s)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)  # the program's own group: it and anything it started
                proc.wait()
                raise TimedOut(f"Digital DATCOM did not finish within {timeout_s:g} s (STABDB_DATCOM_TIMEOUT_S) and "
                               "was stopped", [{"field": "engine", "value": "digital-datcom",
                                                "message": f"no answer within {timeout_s:g} s"}]) from None
            finally:
                if proc.poll() is None:  # an error on our side while it ran: it does not outlive the request
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
        seconds = time.perf_counter() - t0
        out = work / "datcom.out"
        if not out.is_file() or out.stat().st_size == 0:
            tail = (work / "console.log").read_bytes()[-400:].decode("utf-8", "replace").strip()
            raise Invalid.at("file", None, f"Digital DATCOM printed no output (exit status {proc.returncode}); its "
                             f"console ends: {tail or '(nothing)'}")
        return Run(out.read_bytes(), exe.name, _sha256(exe), seconds)

"""The time of one complete aircraft's estimate (``app.aerodynamics.estimate``) against reading its deck
(``parse_deck``, the raw baseline): the Navion (its deck rebuilt from tests/formats/data/real/datcom/Navion.out)
and a wing-body-tail deck generated here (example 3's wing, body, horizontal and vertical tails at four Mach
numbers and nine α). Each estimate from cold: the lattices' and sections' caches are cleared before every run, so no run
reuses an earlier one's solve. Prints absolute ms, the ratio and the target (100 ms per complete aircraft).

The table is measured twice, each in a process of its own: with OpenBLAS's threads as the environment leaves them,
and with one thread (OPENBLAS_NUM_THREADS=1, as the container sets it): on a loaded machine the library's threads
contend with every other process and the lattice's small solves slow down by 10-100 times.

Run: ``make bench`` (or ``.venv/bin/python bench/estimate_bench.py``); ``--profile`` prints the cProfile of the
estimates, by cumulative time, instead.
"""

from __future__ import annotations

import cProfile
import os
import pstats
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from app.aerodynamics import canard, estimate, sections, vortex  # noqa: E402
from app.configurations.deck import Case, parse_deck  # noqa: E402
from app.estimates.service import deck_reynolds  # noqa: E402
from app.formats.datcom_echo import deck_from_output  # noqa: E402
from tests.helpers.decks import FIN, ex3  # noqa: E402

TARGET_MS = 100.0
RUNS = 20


def decks() -> dict[str, str]:
    navion = deck_from_output((ROOT / "tests/formats/data/real/datcom/Navion.out").read_text()) or ""
    generated = ex3(("NMACH=1.0, MACH(1)=0.6, NALPHA=5.0,", "NMACH=4.0, MACH(1)=0.2,0.3,0.4,0.5, NALPHA=9.0,"),
                    ("ALSCHD(1)=-2.0,0.0,2.0,4.0,12.0, RNNUB(1)=4.26E6$",
                     "ALSCHD(1)=-4.,-2.,0.,2.,4.,6.,8.,10.,12., RNNUB(1)=4.26E6$"), extra=FIN)
    return {"Navion (Navion.out's deck)": navion, "generated wing-body-tail (ex3 + fin, 4 Mach × 9 α)": generated}


def _cold() -> None:
    """Every result cache of the estimate's methods cleared (the vortex lattices', the sections' aerodynamic
    centres, the canard's vortex table): the chart tables alone stay read, as a server keeps them."""
    for module in (vortex, sections, canard):
        for f in vars(module).values():
            if hasattr(f, "cache_clear"):
                f.cache_clear()


def run(case: Case) -> object:
    reynolds, _ = deck_reynolds(case)
    return estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
                    reynolds_per_m=reynolds)


def median_ms(f: Callable[[], object], runs: int = RUNS) -> float:
    ts = []
    for _ in range(runs):
        _cold()
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts) * 1e3


def main() -> None:
    cases = {name: (text, parse_deck(text).cases[0]) for name, text in decks().items()}
    if "--profile" in sys.argv:
        prof = cProfile.Profile()
        for _, case in cases.values():
            for _ in range(3):
                _cold()
                prof.runcall(run, case)
        pstats.Stats(prof).sort_stats("cumulative").print_stats(25)
        return
    if "--table" not in sys.argv:
        print("| deck | BLAS threads | estimate [ms] | reading the deck [ms] | ratio | target |")
        print("| --- | --- | --- | --- | --- | --- |")
        for threads in (os.environ.get("OPENBLAS_NUM_THREADS"), "1"):
            env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
            subprocess.run([sys.executable, __file__, "--table"], check=True,
                           env=env if threads is None else {**env, "OPENBLAS_NUM_THREADS": threads})
        print(f"\nmedian of {RUNS} runs each, every estimate from cold (the lattice and section caches cleared); load average "
              f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
        return
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "OpenBLAS's default")
    for name, (text, case) in cases.items():
        est = median_ms(lambda case=case: run(case))  # type: ignore[misc]
        read = median_ms(lambda text=text: parse_deck(text))  # type: ignore[misc]
        print(f"| {name} | {threads} | {est:.1f} | {read:.2f} | {est / read:.0f} | "
              f"{'✓' if est <= TARGET_MS else '✗'} < {TARGET_MS:.0f} ms |", flush=True)


if __name__ == "__main__":
    main()

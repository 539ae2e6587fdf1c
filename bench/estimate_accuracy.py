"""The estimate against Digital DATCOM's own printed numbers (the comparison is tests/helpers/datcom_accuracy.py,
shared with tests/aerodynamics/test_accuracy.py): every deck kept with DATCOM's print — the generated families of
tests/aerodynamics/data/datcom-runs (bench/datcom_family.py) and the public print files of
tests/formats/data/real/datcom as the family "public" — is estimated and each derivative compared with the table
DATCOM printed for the case's complete configuration, at every printed α of −2…8° and every Mach ≤ 0.6.

Prints, per family, each derivative's error distribution over all (deck, Mach, α) points — median, 90th percentile,
worst and its deck, the count within the goal — then each family's refusals, the per-case table of the public
decks, and the time of one estimate of a light aircraft against reading its deck (the raw baseline).

Run: ``make bench`` (or ``.venv/bin/python bench/estimate_accuracy.py``). ``--write`` puts the tables into
docs/estimation.md's "Accuracy" section (between its marker comments); ``--ceilings`` rewrites the ratchet
tests/aerodynamics/data/datcom-runs/ceilings.json from today's numbers (after a method improved).
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from app.aerodynamics import estimate  # noqa: E402
from app.aerodynamics.vortex import induced_drag  # noqa: E402
from app.configurations.deck import parse_deck  # noqa: E402
from app.formats.datcom_echo import deck_from_output  # noqa: E402
from tests.helpers import datcom_accuracy as acc  # noqa: E402

DOCS = ROOT / "docs" / "estimation.md"
MARKS = {"families": ("<!-- accuracy-families:begin -->", "<!-- accuracy-families:end -->"),
         "public": ("<!-- accuracy-public:begin -->", "<!-- accuracy-public:end -->")}


def timing() -> tuple[float, float]:
    """(estimate, deck reading) [ms], median of 200 runs each, the Navion's deck; each estimate from cold (the
    lattice's induced-drag cache cleared, so that no run reuses an earlier one's solve)."""
    deck_text = deck_from_output((acc.PUBLIC / "Navion.out").read_text()) or ""
    case = parse_deck(deck_text).cases[0]
    naca = {c.surface: c.designation for c in case.naca}

    def median(f: object) -> float:
        ts = []
        for _ in range(200):
            induced_drag.cache_clear()
            t = time.perf_counter()
            f()  # type: ignore[operator]
            ts.append(time.perf_counter() - t)
        return statistics.median(ts) * 1e3

    return median(lambda: estimate(case.namelists, case.dim, naca=naca)), median(lambda: parse_deck(deck_text))


def blocks(results: dict[str, list[acc.CaseResult]]) -> dict[str, list[str]]:
    fam = [*acc.table(results), "", "Cases by family, and what the estimate refused:", "", *acc.refusals(results)]
    pub = ["| file: case | estimated as | Mach | estimate − DATCOM over the printed α of −2…8° (goal ✓/✗) |",
           "| --- | --- | --- | --- |", *("| " + " | ".join(r) + " |" for r in acc.case_rows(
               results[acc.PUBLIC_FAMILY]))]
    return {"families": fam, "public": pub}


def write_docs(parts: dict[str, list[str]]) -> None:
    text = DOCS.read_text()
    for key, (begin, end) in MARKS.items():
        pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
        if not pattern.search(text):
            sys.exit(f"estimate_accuracy: {DOCS} has no {begin} … {end} markers")
        text = pattern.sub(lambda _m, k=key, b=begin, e=end: "\n".join([b, *parts[k], e]), text)
    DOCS.write_text(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help="write the tables into docs/estimation.md")
    ap.add_argument("--ceilings", action="store_true", help="rewrite the ratchet ceilings.json from today's numbers")
    ap.add_argument("--no-timing", action="store_true")
    a = ap.parse_args()
    t = time.perf_counter()
    results = acc.all_results()
    took = time.perf_counter() - t
    parts = blocks(results)
    print("\n".join(parts["families"]))
    print()
    print("\n".join(parts["public"]))
    n = sum(len(rs) for rs in results.values())
    print(f"\n{n} cases compared in {took:.1f} s")
    if a.write:
        write_docs(parts)
        print(f"written into {DOCS.relative_to(ROOT)}")
    if a.ceilings:
        acc.CEILINGS.write_text(json.dumps(acc.ceilings(results), indent=1, ensure_ascii=False) + "\n")
        print(f"written {acc.CEILINGS.relative_to(ROOT)}")
    if not a.no_timing:
        est, read = timing()
        print(f"\nNavion estimate: {est:.2f} ms (median of 200; the deck's reading alone {read:.2f} ms, ratio "
              f"{est / read:.2f}); target < 100 ms")


if __name__ == "__main__":
    main()

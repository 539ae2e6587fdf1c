"""The estimate against Digital DATCOM's own printed numbers, for every DATCOM print file kept as test data
(tests/formats/data/real/datcom): each case's deck is rebuilt from the file's echo and estimated, and each
derivative is compared with the table DATCOM printed for that case's complete configuration, at every printed α
of the linear range (|α| ≤ 8°) and every Mach the methods take (the deck's higher Mach numbers, which the
methods refuse, are left out here). Prints the markdown table of docs/estimation.md
("Accuracy") and the time of one estimate of a light aircraft against reading its deck (the raw baseline).

Run: ``make bench`` (or ``.venv/bin/python bench/estimate_accuracy.py``).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from app.aerodynamics import LINEAR_ALPHA_DEG, MAX_MACH, Refused, estimate  # noqa: E402
from app.aerodynamics.vortex import induced_drag  # noqa: E402
from app.configurations.deck import parse_deck  # noqa: E402
from app.estimates.service import deck_reynolds  # noqa: E402
from app.formats import datcom  # noqa: E402
from app.formats.datcom_echo import deck_from_output  # noqa: E402
from app.units import RAD_TO_DEG  # noqa: E402

DATA = ROOT / "tests" / "formats" / "data" / "real" / "datcom"
COLUMNS = {"CL_alpha": "CLA", "Cm_alpha": "CMA", "CL_q": "CLQ", "Cm_q": "CMQ", "CL_alphadot": "CLAD",
           "Cm_alphadot": "CMAD", "Cl_p": "CLP", "CY_beta": "CYB", "Cn_beta": "CNB", "Cl_beta": "CLB", "Cn_r": "CNR",
           "Cl_r": "CLR", "CY_p": "CYP", "Cn_p": "CNP", "CD": "CD", "CL": "CL", "Cm": "CM"}
COEFFICIENTS = frozenset({"CD", "CL", "Cm"})  # not per degree in DATCOM's print
ABSOLUTE = frozenset({"CL", "Cm"})  # compared by their difference (they pass through zero in the linear range)
DERIVATIVE_COLUMNS = frozenset(COLUMNS) - COEFFICIENTS
GOAL = {"CL_alpha": 0.05, "CL_q": 0.05, "Cm_q": 0.05, "Cm_alpha": 0.10, "CL_alphadot": 0.10, "Cm_alphadot": 0.10,
        "Cl_p": 0.10, "CY_beta": 0.10, "Cn_beta": 0.10, "Cl_beta": 0.10, "Cn_r": 0.10, "Cl_r": 0.10, "CD": 0.10,
        "CY_p": 0.30, "Cn_p": 0.30}


def rows() -> list[tuple[str, str, str, str]]:
    out = []
    for path in sorted(DATA.glob("*.out")):
        text = path.read_text()
        try:
            parsed = datcom.parse(text)
        except datcom.DatcomError as exc:
            out.append((path.stem, "-", "-", f"not compared: {exc.message}"))
            continue
        for case in parse_deck(deck_from_output(text) or "").cases:
            title = (case.caseid or "").strip()
            label = f"{path.stem}: {title[:40] or '(untitled)'}"
            blocks = [b for b in parsed.blocks if (b.case or "").strip() == title]
            if not blocks:
                continue
            if any(k.startswith("EXPR") for k in case.namelists):
                out.append((label, "-", "-", "not compared: DATCOM substituted experimental data ($EXPR)"))
                continue
            machs = case.namelists.get("FLTCON", {}).get("MACH")
            machs = machs if isinstance(machs, tuple) else (machs,)
            subsonic = tuple(float(m) for m in machs if isinstance(m, float) and m <= MAX_MACH)  # the rest are refused
            reynolds, _ = deck_reynolds(case, subsonic or None)  # a deck without RNNUB: the ISA's at its ALT(1)
            try:
                e = estimate(case.namelists, case.dim, machs=subsonic or None,
                             naca={c.surface: c.designation for c in case.naca}, reynolds_per_m=reynolds)
            except Refused as exc:
                out.append((label, "-", "-", f"refused: {exc}"))
                continue
            top = max(b.components for b in blocks)
            cells = []
            for name, column in COLUMNS.items():
                if name not in e.values:
                    continue
                diffs = []
                for b in blocks:
                    # the printed Mach number is rounded (0.242 for the Seneca II's 0.241885)
                    at = [i for i, m in enumerate(e.machs) if abs(m - b.condition.mach) < 5e-4]
                    if b.components != top or not at or column not in b.table.columns:
                        continue
                    # derivatives per degree to per radian; a coefficient (CD) is one either way
                    per = RAD_TO_DEG if b.table.per == "deg" and name in DERIVATIVE_COLUMNS else 1.0
                    ours = e.values[name][at[0]]
                    for a, v in zip(b.table.alpha_deg, b.table.columns[column], strict=False):
                        if v is None or abs(a) > LINEAR_ALPHA_DEG or a not in e.alphas_deg:
                            continue
                        if name in ABSOLUTE:
                            diffs.append(ours[e.alphas_deg.index(a)] - v)
                        elif abs(v) > 1e-9:
                            diffs.append((ours[e.alphas_deg.index(a)] - v * per) / abs(v * per))
                if diffs and name in ABSOLUTE:
                    cells.append(f"{name} {min(diffs):+.3f}…{max(diffs):+.3f}")
                elif diffs:
                    worst = max(diffs, key=abs)
                    mark = "✓" if all(abs(d) <= GOAL[name] for d in diffs) else "✗"
                    cells.append(f"{name} {100 * min(diffs):+.0f}…{100 * max(diffs):+.0f} % {mark}" if len(diffs) > 1
                                 else f"{name} {100 * worst:+.0f} % {mark}")
            machs_text = ", ".join(f"{m:g}" for m in e.machs)
            out.append((label, e.configuration, machs_text, "; ".join(cells) or "nothing printed to compare"))
    return out


def timing() -> tuple[float, float]:
    """(estimate, deck reading) [ms], median of 200 runs each, the Navion's deck; each estimate from cold (the
    lattice's induced-drag cache cleared, so that no run reuses an earlier one's solve)."""
    deck_text = deck_from_output((DATA / "Navion.out").read_text()) or ""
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


def main() -> None:
    print("| file: case | estimated as | Mach | estimate − DATCOM, over the printed α of the linear range (goal ✓/✗) |")
    print("| --- | --- | --- | --- |")
    for r in rows():
        print("| " + " | ".join(r) + " |")
    est, read = timing()
    print(f"\nNavion estimate: {est:.2f} ms (median of 200; the deck's reading alone {read:.2f} ms, ratio "
          f"{est / read:.2f}); target < 100 ms")


if __name__ == "__main__":
    main()

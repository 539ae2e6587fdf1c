"""The comparison with DATCOM (tests/helpers/datcom_accuracy.py) estimates each printed block at its own flight
condition: a deck that runs one Mach number at several altitudes ($FLTCON LOOP=2, ex2's second and third cases:
Mach 0.6 at 0 and 90 000 ft) is compared block by block with an estimate at that block's altitude, its Reynolds
number the ISA's there. Reads only the committed public print."""

from __future__ import annotations

from typing import Any

import pytest

from app.configurations.deck import parse_deck
from app.formats import datcom
from app.formats.datcom_echo import deck_from_output
from tests.helpers import datcom_accuracy as acc

FT = 0.3048  # [m]


def _ex2() -> tuple[datcom.DatcomFile, list[Any]]:
    text = (acc.PUBLIC / "ex2.out").read_text()
    return datcom.parse(text), list(parse_deck(deck_from_output(text) or "").cases)


@pytest.mark.parametrize("title", ["EXPOSED CRANKED WING SOLUTION", "EXPOSED DOUBLE DELTA WING SOLUTION"])
def test_one_mach_at_two_altitudes_is_compared_with_two_estimates(title: str, monkeypatch: pytest.MonkeyPatch
                                                                  ) -> None:
    parsed, cases = _ex2()
    case = next(c for c in cases if (c.caseid or "").strip().startswith(title))
    blocks = [b for b in parsed.blocks if (b.case or "").strip() == case.caseid.strip()]
    printed = [b for b in blocks if b.condition.mach <= acc.MAX_MACH + 5e-4]
    alts = sorted({b.condition.altitude for b in printed if b.condition.altitude is not None})
    assert [round(a / FT) for a in alts] == [0, 90000]
    seen: list[tuple[float, ...] | None] = []
    real = acc.estimate

    def counting(*args: Any, **kw: Any) -> Any:
        seen.append(kw.get("reynolds_per_m"))
        return real(*args, **kw)

    monkeypatch.setattr(acc, "estimate", counting)
    result = acc.compare_case(acc.PUBLIC_FAMILY, "ex2", case, blocks)
    # two estimates, each at the ISA's Reynolds number of its altitude (90 000 ft: some 60 times lower)
    assert len(seen) == 2 and all(r is not None for r in seen)
    low, high = seen
    assert low is not None and high is not None and low[0] > 40 * high[0]
    # each altitude's printed C_D is met by its own estimate within the goal (one estimate at 0 ft for both
    # missed the 90 000 ft block by 40 to 54 %)
    cd = [p for p in result.points if p.name == "CD"]
    by_alpha: dict[float, list[acc.Point]] = {}
    for p in cd:
        by_alpha.setdefault(p.alpha_deg, []).append(p)
    assert by_alpha and all(len(ps) == 2 for ps in by_alpha.values())
    for ps in by_alpha.values():
        assert ps[0].ours != ps[1].ours
        assert all(p.ours is not None and abs(p.error) <= acc.GOAL["CD"] for p in ps)


def test_one_altitude_per_mach_keeps_one_estimate(monkeypatch: pytest.MonkeyPatch) -> None:
    """ex2's first case (LOOP=1, one altitude per Mach number) is compared with one estimate."""
    parsed, cases = _ex2()
    case = cases[0]
    blocks = [b for b in parsed.blocks if (b.case or "").strip() == case.caseid.strip()]
    calls = []
    real = acc.estimate

    def counting(*args: Any, **kw: Any) -> Any:
        calls.append(1)
        return real(*args, **kw)

    monkeypatch.setattr(acc, "estimate", counting)
    acc.compare_case(acc.PUBLIC_FAMILY, "ex2", case, blocks)
    assert len(calls) == 1

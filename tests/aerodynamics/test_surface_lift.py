"""The horizontal tail in the wing-body-tail as Digital DATCOM's WBTAIL takes it (app/aerodynamics/surface_lift.py),
against the program's dumps (tests/aerodynamics/data/datcom-runs/pitch/README.md): the tail alone's lift table read
along straight lines at α − ε, its arm and height turned through α − ε, its drag in its moment; and the tail alone's
polar with its incidence in it (HT(1…), HT(21…))."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.aerodynamics import estimate, estimate_longitudinal, surface_lift
from app.aerodynamics.estimate_drag import TailPolar
from app.configurations.deck import Case, parse_deck
from app.estimates.service import deck_reynolds

DATA = Path(__file__).parent / "data" / "datcom-runs" / "pitch"


def _arrays(name: str) -> dict[str, dict[int, float]]:
    """The first block of each dumped array of ``pitch/<name>.out`` (its first Mach)."""
    out: dict[str, dict[int, float]] = {}
    for array, index, value in re.findall(r"\b([A-Z]+)\(\s*(\d+)\)=\s*([-+]?\d\.\d+E[-+]\d+)",
                                          (DATA / f"{name}.out").read_text()):
        out.setdefault(array, {}).setdefault(int(index), float(value))
    return out


def _case(name: str) -> Case:
    return parse_deck((DATA / f"{name}.inp").read_text()).cases[0]


def _run(case: Case) -> None:
    estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
             reynolds_per_m=deck_reynolds(case, None)[0])


def _tail_moments(name: str, monkeypatch: pytest.MonkeyPatch) -> list[list[float]]:
    """The estimate's tail C_m over the schedule at each Mach of the deck ``name``: its lift's (``pitch.tail_terms``)
    with its drag's (``surface_lift.tail_drag_moment``)."""
    got: list[list[float]] = []

    def spy(*args: Any) -> tuple[tuple[float, ...], float] | None:
        drag = surface_lift.tail_drag_moment(*args)
        full = args[6]
        got.append([c + d for c, d in zip(full.cm, drag[0] if drag else (0.0,) * len(full.cm), strict=True)])
        return drag

    monkeypatch.setattr(estimate_longitudinal, "tail_drag_moment", spy)
    _run(_case(name))
    return got


@pytest.mark.parametrize(("name", "tolerance"), [("navion_dump", 1e-3), ("wbt25_dump", 6e-4)])
def test_the_tails_moment_is_the_programs(name: str, tolerance: float, monkeypatch: pytest.MonkeyPatch) -> None:
    """The tail's C_m in the wing-body-tail, BWH(41…) − BW(41…) of the program's dump, at α of −2…8°: the Navion's
    within 0.001 (0.004 at −2° with the tail's lift curve itself read at α − ε and its arm turned through α),
    wing-body-tail-25's (a tail at −2° of incidence) within 0.0006."""
    v = _arrays(name)
    schedule = _case(name).namelists["FLTCON"]["ALSCHD"]
    assert isinstance(schedule, tuple)
    ours = _tail_moments(name, monkeypatch)[0]
    for j, alpha in enumerate(schedule):
        if -2.0 <= float(alpha) <= 8.0:  # type: ignore[arg-type]
            assert ours[j] == pytest.approx(v["BWH"][41 + j] - v["BW"][41 + j], abs=tolerance), alpha


def test_the_tail_alones_polar_has_its_incidence_in_it(monkeypatch: pytest.MonkeyPatch) -> None:
    """wing-body-tail-11's tail at −2° of incidence: the tail alone's table over the schedule (−4…12°) lifts from
    zero at α = 2° and has its least drag there, as HT(21…) and HT(1…) of the program's dump do (it squares the tail
    alone's own lift, along 4.1.3.3: within 2 % of HT(21…) at each α)."""
    got: list[TailPolar] = []
    polar = surface_lift.tail_polar

    def spy(*args: Any) -> TailPolar:
        got.append(polar(*args))
        return got[-1]

    monkeypatch.setattr(surface_lift, "tail_polar", spy)
    _run(_case("wbt11_dump"))
    ht, p = _arrays("wbt11_dump")["HT"], got[0]
    lift, drag = [ht[21 + j] for j in range(len(p.cl))], [ht[1 + j] for j in range(len(p.cd))]
    assert int(np.argmin(p.cd)) == int(np.argmin(drag)) == 3  # α = 2°
    assert p.cl[3] == pytest.approx(0.0, abs=1e-9) and lift[3] == 0.0
    for ours, theirs in zip(p.cl, lift, strict=True):
        assert ours == pytest.approx(theirs, rel=0.02, abs=1e-6)

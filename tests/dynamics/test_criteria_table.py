"""MIL-F-8785C verdicts boundary by boundary.

The boundaries are typed here from the specification's tables (MIL-F-8785C, 5 November 1980), independently of
app/dynamics/criteria.py's table, and every one is tried on, just inside and just outside, for every class and
category the requirement covers. Class II without L or C is taken as land-based (II-L), as the code does.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from app.dynamics.criteria import mil_f_8785c
from app.dynamics.modes import EigenComponent, Mode, RealRoot

CLASSES = ("I", "II", "II-L", "II-C", "III", "IV")
CATEGORIES = ("A", "B", "C")
Bound = tuple[float | None, float | None]  # (minimum, maximum); None: no bound at that level

# 3.2.2.1.2 Short-period damping, Table IV (ζ_sp limits, Levels 1, 2, 3)
TABLE_IV: dict[str, dict[int, Bound]] = {
    "A": {1: (0.35, 1.30), 2: (0.25, 2.00), 3: (0.15, None)},
    "B": {1: (0.30, 2.00), 2: (0.20, 2.00), 3: (0.15, None)},
    "C": {1: (0.35, 1.30), 2: (0.25, 2.00), 3: (0.15, None)},
}
# 3.2.1.2 Phugoid stability: Level 1 ζ_p ≥ 0.04, Level 2 ζ_p ≥ 0, Level 3 T2 ≥ 55 s
PHUGOID_ZETA: dict[int, Bound] = {1: (0.04, None), 2: (0.0, None)}
PHUGOID_T2_LEVEL3 = 55.0
# 3.3.1.1 Lateral-directional oscillations (dutch roll), Table VI: minimum ζ_d, ζ_dω_nd [rad/s], ω_nd [rad/s]
TABLE_VI_LEVEL1 = {("A", ("I", "IV")): (0.19, 0.35, 1.0), ("A", ("II", "II-L", "II-C", "III")): (0.19, 0.35, 0.4),
                   ("B", CLASSES): (0.08, 0.15, 0.4),
                   ("C", ("I", "II-C", "IV")): (0.08, 0.15, 1.0), ("C", ("II", "II-L", "III")): (0.08, 0.15, 0.4)}
TABLE_VI_LEVEL2 = (0.02, 0.05, 0.4)
TABLE_VI_LEVEL3 = (0.0, None, 0.4)  # "—": no ζω_n minimum at Level 3
# 3.3.1.2 Roll mode, Table VII: maximum roll-mode time constant τ_R [s], Levels 1, 2, 3
TABLE_VII = {("A", ("I", "IV")): (1.0, 1.4, 10.0), ("A", ("II", "II-L", "II-C", "III")): (1.4, 3.0, 10.0),
             ("B", CLASSES): (1.4, 3.0, 10.0),
             ("C", ("I", "II-C", "IV")): (1.0, 1.4, 10.0), ("C", ("II", "II-L", "III")): (1.4, 3.0, 10.0)}
# 3.3.1.3 Spiral stability, Table VIII: minimum time to double amplitude T2 [s], Levels 1, 2, 3
TABLE_VIII = {(("I", "IV"), ("A",)): (12.0, 8.0, 4.0), (("I", "IV"), ("B", "C")): (20.0, 8.0, 4.0),
              (("II", "II-L", "II-C", "III"), CATEGORIES): (20.0, 8.0, 4.0)}


def _pick(table: dict, cls: str, cat: str) -> tuple:  # type: ignore[type-arg]
    (row,) = [v for (a, b), v in table.items() if (cat == a and cls in b) or (cls in a and cat in b)]
    return row  # type: ignore[no-any-return]


def _expected(bounds: dict[int, Bound], value: float) -> int | None:
    """The best level whose bound holds (a level without a bound holds)."""
    for level in (1, 2, 3):
        lo, hi = bounds.get(level, (None, None))
        if (lo is None or value >= lo) and (hi is None or value <= hi):
            return level
    return None


def _trials(bounds: dict[int, Bound]) -> Iterator[float]:
    """Every bound: on it, and a step of 0.1 % (1e-4 at zero) either side."""
    for lo, hi in bounds.values():
        for b in (lo, hi):
            if b is not None:
                d = max(1e-3 * abs(b), 1e-4)
                yield from (b, b - d, b + d)


def _mode(name: str, *, zeta: float = 0.5, wn: float = 2.0, time_constant: float | None = None,
          t_double: float | None = None) -> Mode:
    """A mode with exactly these figures (the criteria read figures, not eigenvectors). ζ > 1: an overdamped pair."""
    vec = tuple(EigenComponent(s, 1.0 if i == 0 else 0.0, 0.0) for i, s in enumerate(("u/V", "v/V", "w/V", "p", "q", "r",
                                                                                        "phi", "theta")))
    if time_constant is not None or name == "spiral":  # a real root
        lam = -1.0 / time_constant if time_constant is not None else (math.log(2) / t_double if t_double else -0.01)
        return Mode(name, complex(lam, 0.0), abs(lam), 1.0 if lam < 0 else -1.0, None, None, t_double, None,
                    time_constant, 0.0, True, lam < 0, vec)
    sigma = -zeta * wn
    if zeta > 1:
        r = wn * math.sqrt(zeta**2 - 1)
        roots = tuple(RealRoot(x, 1 / abs(x)) for x in (sigma - r, sigma + r))
        return Mode(name, complex(sigma + r, 0.0), wn, zeta, None, math.log(2) / -(sigma + r), None, None, None, 1.0,
                    True, True, vec, roots=roots)
    omega = wn * math.sqrt(1 - zeta**2)
    t2 = t_double if t_double is not None else (math.log(2) / sigma if sigma > 0 else None)
    return Mode(name, complex(sigma, omega), wn, zeta, 2 * math.pi / omega, math.log(2) / -sigma if sigma < 0 else None,
                t2, None, None, 1.0, False, sigma < 0, vec)


def _rows() -> Iterator[tuple[str, str, str, str, Mode, int | None, str]]:
    """(class, category, mode, quantity, the mode, expected level, paragraph)."""
    for cls in CLASSES:
        for cat in CATEGORIES:
            for z in _trials(TABLE_IV[cat]):
                yield cls, cat, "short_period", "zeta", _mode("short_period", zeta=z), _expected(TABLE_IV[cat], z), "3.2.2.1.2"
            for z in _trials(PHUGOID_ZETA):
                yield cls, cat, "phugoid", "zeta", _mode("phugoid", zeta=z, wn=0.2), _expected(PHUGOID_ZETA, z), "3.2.1.2"
            for t2 in (PHUGOID_T2_LEVEL3, PHUGOID_T2_LEVEL3 * 0.999, PHUGOID_T2_LEVEL3 * 1.001):  # ζ < 0: Level 3 or none
                wn = 0.2
                m = _mode("phugoid", zeta=-math.log(2) / t2 / wn, wn=wn, t_double=t2)
                yield cls, cat, "phugoid", "zeta", m, 3 if t2 >= PHUGOID_T2_LEVEL3 else None, "3.2.1.2"
            l1 = _pick(TABLE_VI_LEVEL1, cls, cat)
            for i, q in enumerate(("zeta", "zeta_wn", "wn")):
                bounds: dict[int, Bound] = {1: (l1[i], None), 2: (TABLE_VI_LEVEL2[i], None)}
                if TABLE_VI_LEVEL3[i] is not None:
                    bounds[3] = (TABLE_VI_LEVEL3[i], None)
                for x in _trials(bounds):
                    m = (_mode("dutch_roll", zeta=x) if q == "zeta" else _mode("dutch_roll", zeta=x / 2, wn=2.0)
                         if q == "zeta_wn" else _mode("dutch_roll", zeta=0.5, wn=x))
                    yield cls, cat, "dutch_roll", q, m, _expected(bounds, x), "3.3.1.1"
            tr = _pick(TABLE_VII, cls, cat)
            roll: dict[int, Bound] = {level: (None, tr[level - 1]) for level in (1, 2, 3)}
            for tau in _trials(roll):
                yield cls, cat, "roll", "time_constant", _mode("roll", time_constant=tau), _expected(roll, tau), "3.3.1.2"
            t2s = _pick(TABLE_VIII, cls, cat)
            spiral: dict[int, Bound] = {level: (t2s[level - 1], None) for level in (1, 2, 3)}
            for t2 in _trials(spiral):
                yield cls, cat, "spiral", "t_double", _mode("spiral", t_double=t2), _expected(spiral, t2), "3.3.1.3"
            # a requirement met at every level earns Level 1: a stable spiral has no time to double
            yield cls, cat, "spiral", "t_double", _mode("spiral"), 1, "3.3.1.3"
            # an unstable roll mode has no time constant: no level
            yield cls, cat, "roll", "time_constant", _mode("roll", time_constant=-0.5), None, "3.3.1.2"


ROWS = list(_rows())


def test_the_table_has_every_boundary() -> None:
    assert len(ROWS) == 18 * 68  # class-category pairs × (22 bounds × on/inside/outside, phugoid T2 × 3, 2 extremes)


@pytest.mark.parametrize(("cls", "cat"), [(c, k) for c in CLASSES for k in CATEGORIES])
def test_every_boundary_on_inside_and_outside(cls: str, cat: str) -> None:
    wrong = []
    for c, k, name, quantity, mode, level, paragraph in ROWS:
        if (c, k) != (cls, cat):
            continue
        verdicts = [v for v in mil_f_8785c([mode], cls, cat) if v.quantity == quantity]
        assert len(verdicts) == 1, (name, quantity, verdicts)  # one verdict per requirement (no 'phugoid t_double')
        (v,) = verdicts
        ok = (v.level == level and v.passed == (level == 1) and paragraph in v.paragraph
              and v.sentence.startswith(f"Level {level}:" if level else "No level:") and v.sentence.endswith(v.paragraph))
        if not ok:
            wrong.append((name, quantity, mode.zeta, mode.wn, mode.time_constant, mode.t_double, level, v.level, v.sentence))
    assert not wrong, wrong


def test_each_class_and_category_gets_each_requirement_once() -> None:
    modes = [_mode("short_period"), _mode("phugoid", zeta=0.1, wn=0.2), _mode("dutch_roll", zeta=0.3),
             _mode("roll", time_constant=0.5), _mode("spiral")]
    for cls in CLASSES:
        for cat in CATEGORIES:
            got = sorted((v.mode, v.quantity) for v in mil_f_8785c(modes, cls, cat))
            assert got == sorted([("short_period", "zeta"), ("phugoid", "zeta"), ("dutch_roll", "zeta"),
                                  ("dutch_roll", "zeta_wn"), ("dutch_roll", "wn"), ("roll", "time_constant"),
                                  ("spiral", "t_double")])
            assert all(v.level == 1 for v in mil_f_8785c(modes, cls, cat))


def test_the_sentences_read_as_the_issue_asks() -> None:
    (v,) = [v for v in mil_f_8785c([_mode("dutch_roll", zeta=0.21)], "I", "B") if v.quantity == "zeta"]
    assert v.sentence == "Level 1: ζ 0.210 ≥ 0.08, 3.3.1.1 (Table VI)"
    (v,) = mil_f_8785c([_mode("phugoid", zeta=0.095, wn=0.2)], "I", "B")
    assert v.sentence == "Level 1: ζ 0.0950 ≥ 0.04, 3.2.1.2" and v.level == 1
    (v,) = mil_f_8785c([_mode("short_period", zeta=2.81, wn=5.0)], "I", "B")
    assert v.level == 3 and v.sentence == "Level 3: ζ 2.81 ≥ 0.15 (Level 2 needs 0.20 ≤ ζ ≤ 2.00), 3.2.2.1.2 (Table IV)"
    (v,) = mil_f_8785c([_mode("spiral")], "I", "A")
    assert v.level == 1 and "stable" in v.sentence and v.value is None

"""MIL-F-8785C verdicts boundary by boundary.

The boundaries are typed here from the specification's tables (MIL-F-8785C, 5 November 1980), independently of
app/dynamics/criteria.py's table, and every one is tried on, just inside and just outside, for every class and
category the requirement covers. Class II without L or C is taken as land-based (II-L), as the code does. The
short-period frequency requirement (3.2.2.1.1, Figures 1-3) is typed from the public transcriptions that
docs/conventions.md, Flying-qualities thresholds names: its CAP lines are tried at n/α = 100 g/rad (where no
ω_n minimum binds) and its ω_n minima at n/α = 1 g/rad (CAP ≈ ω_n², inside every Level 1 and 2 CAP band).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.dynamics.criteria import mil_f_8785c
from app.dynamics.load_factor import LoadPerAlpha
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
# 3.2.2.1.1 Short-period frequency, Figures 1-3, every class: CAP = ω_n²/(n/α) [1/(g·s²)] and ω_n [rad/s] bounds.
# Figure 1 (A): Level 3 is the CAP 0.16 line without the ω_n floor; Figures 2-3 (B, C): no Level 3 line carried,
# nor Figure 3's ω_n minima.
FIGURE_CAP: dict[str, dict[int, Bound]] = {
    "A": {1: (0.28, 3.6), 2: (0.16, 10.0), 3: (0.16, None)},
    "B": {1: (0.085, 3.6), 2: (0.038, 10.0)},
    "C": {1: (0.16, 3.6), 2: (0.096, 10.0)},
}
FIGURE_WN: dict[str, dict[int, Bound]] = {"A": {1: (1.0, None), 2: (0.6, None)}, "B": {}, "C": {}}
FIGURE_WN_TRIED = (1.0, 0.6)  # Figure 1's ω_n minima, tried in every category (B and C must not apply them)


def _pick(table: dict, cls: str, cat: str) -> tuple:  # type: ignore[type-arg]
    (row,) = [v for (a, b), v in table.items() if (cat == a and cls in b) or (cls in a and cat in b)]
    return row  # type: ignore[no-any-return]


def _holds(bounds: dict[int, Bound], level: int, value: float) -> bool:
    lo, hi = bounds.get(level, (None, None))
    return (lo is None or value >= lo) and (hi is None or value <= hi)


def _expected(bounds: dict[int, Bound], value: float, lowest: int = 3) -> int | None:
    """The best level whose bound holds (a level without a bound holds), down to ``lowest``, the worst level whose
    boundary is carried: beyond it no level."""
    return next((level for level in (1, 2, 3)[:lowest] if _holds(bounds, level, value)), None)


def expected_frequency_level(category: str, wn: float, n_alpha: float) -> int | None:
    """The best level of 3.2.2.1.1 whose CAP band and ω_n minimum both hold, among the levels whose boundary is
    carried (beyond the last: no level, never Level 3 by default)."""
    cap = wn**2 / n_alpha
    return next((level for level in sorted(FIGURE_CAP[category]) if _holds(FIGURE_CAP[category], level, cap)
                 and _holds(FIGURE_WN[category], level, wn)), None)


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


def _frequency_rows(cat: str) -> Iterator[tuple[str, Mode, int | None, float]]:
    """(quantity, the mode, expected level, n/α [g/rad]) on, inside and outside each line of the category's figure."""
    for n_alpha, wns in ((100.0, [math.sqrt(c * 100.0) for c in _trials(FIGURE_CAP[cat])]),
                         (1.0, [w for b in FIGURE_WN_TRIED for w in (b, b * 0.999, b * 1.001)])):
        for wn in wns:
            yield "cap", _mode("short_period", zeta=0.5, wn=wn), expected_frequency_level(cat, wn, n_alpha), n_alpha


def _rows() -> Iterator[tuple[str, str, str, str, Mode, int | None, str, float | None]]:
    """(class, category, mode, quantity, the mode, expected level, paragraph, n/α [g/rad] or None)."""
    for cls in CLASSES:
        for cat in CATEGORIES:
            for q, m, level, n_alpha in _frequency_rows(cat):
                yield cls, cat, "short_period", q, m, level, "3.2.2.1.1", n_alpha
            for z in _trials(TABLE_IV[cat]):
                yield (cls, cat, "short_period", "zeta", _mode("short_period", zeta=z), _expected(TABLE_IV[cat], z),
                       "3.2.2.1.2", None)
            for z in _trials(PHUGOID_ZETA):
                yield cls, cat, "phugoid", "zeta", _mode("phugoid", zeta=z, wn=0.2), _expected(PHUGOID_ZETA, z), "3.2.1.2", None
            for t2 in (PHUGOID_T2_LEVEL3, PHUGOID_T2_LEVEL3 * 0.999, PHUGOID_T2_LEVEL3 * 1.001):  # ζ < 0: Level 3 or none
                wn = 0.2
                m = _mode("phugoid", zeta=-math.log(2) / t2 / wn, wn=wn, t_double=t2)
                yield cls, cat, "phugoid", "zeta", m, 3 if t2 >= PHUGOID_T2_LEVEL3 else None, "3.2.1.2", None
            l1 = _pick(TABLE_VI_LEVEL1, cls, cat)
            for i, q in enumerate(("zeta", "zeta_wn", "wn")):
                bounds: dict[int, Bound] = {1: (l1[i], None), 2: (TABLE_VI_LEVEL2[i], None)}
                if TABLE_VI_LEVEL3[i] is not None:
                    bounds[3] = (TABLE_VI_LEVEL3[i], None)
                for x in _trials(bounds):
                    m = (_mode("dutch_roll", zeta=x) if q == "zeta" else _mode("dutch_roll", zeta=x / 2, wn=2.0)
                         if q == "zeta_wn" else _mode("dutch_roll", zeta=0.5, wn=x))
                    yield cls, cat, "dutch_roll", q, m, _expected(bounds, x), "3.3.1.1", None
            tr = _pick(TABLE_VII, cls, cat)
            roll: dict[int, Bound] = {level: (None, tr[level - 1]) for level in (1, 2, 3)}
            for tau in _trials(roll):
                yield cls, cat, "roll", "time_constant", _mode("roll", time_constant=tau), _expected(roll, tau), "3.3.1.2", None
            t2s = _pick(TABLE_VIII, cls, cat)
            spiral: dict[int, Bound] = {level: (t2s[level - 1], None) for level in (1, 2, 3)}
            for t2 in _trials(spiral):
                yield cls, cat, "spiral", "t_double", _mode("spiral", t_double=t2), _expected(spiral, t2), "3.3.1.3", None
            # a requirement met at every level earns Level 1: a stable spiral has no time to double
            yield cls, cat, "spiral", "t_double", _mode("spiral"), 1, "3.3.1.3", None
            # an unstable roll mode has no time constant: no level
            yield cls, cat, "roll", "time_constant", _mode("roll", time_constant=-0.5), None, "3.3.1.2", None


ROWS = list(_rows())


def test_the_table_has_every_boundary() -> None:
    # class-category pairs × (22 bounds × on/inside/outside, phugoid T2 × 3, 2 extremes) = 1,224, and the
    # short-period frequency: 5 (A) or 4 (B, C) CAP bounds and 2 ω_n minima, each × 3, over the 6 classes
    assert len(ROWS) == 18 * 68 + 6 * ((5 + 2) * 3 + 2 * (4 + 2) * 3)


@pytest.mark.parametrize(("cls", "cat"), [(c, k) for c in CLASSES for k in CATEGORIES])
def test_every_boundary_on_inside_and_outside(cls: str, cat: str) -> None:
    wrong = []
    for c, k, name, quantity, mode, level, paragraph, n_alpha in ROWS:
        if (c, k) != (cls, cat):
            continue
        given = LoadPerAlpha(n_alpha, "typed") if n_alpha is not None else None
        verdicts = [v for v in mil_f_8785c([mode], cls, cat, given) if v.quantity == quantity]
        assert len(verdicts) == 1, (name, quantity, verdicts)  # one verdict per requirement (no 'phugoid t_double')
        (v,) = verdicts
        ok = (v.level == level and v.passed == (level == 1) and paragraph in v.paragraph
              and v.sentence.startswith(f"Level {level}:" if level else ("No level:", "Beyond Level 2:"))
              and v.sentence.endswith(v.paragraph))
        if not ok:
            wrong.append((name, quantity, mode.zeta, mode.wn, mode.time_constant, mode.t_double, n_alpha, level, v.level,
                          v.sentence))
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
            # with the model's n/α the short-period frequency is judged too (ω_n 2 rad/s, n/α 10 g/rad: CAP 0.4)
            with_cap = mil_f_8785c(modes, cls, cat, LoadPerAlpha(10.0, "typed"))
            assert sorted((v.mode, v.quantity) for v in with_cap) == sorted([*got, ("short_period", "cap")])
            assert all(v.level == 1 for v in with_cap)


def test_the_sentences_read_as_the_issue_asks() -> None:
    (v,) = [v for v in mil_f_8785c([_mode("dutch_roll", zeta=0.21)], "I", "B") if v.quantity == "zeta"]
    assert v.sentence == "Level 1: ζ 0.210 ≥ 0.08, 3.3.1.1 (Table VI)"
    (v,) = mil_f_8785c([_mode("phugoid", zeta=0.095, wn=0.2)], "I", "B")
    assert v.sentence == "Level 1: ζ 0.0950 ≥ 0.04, 3.2.1.2" and v.level == 1
    (v,) = mil_f_8785c([_mode("short_period", zeta=2.81, wn=5.0)], "I", "B")
    assert v.level == 3 and v.sentence == "Level 3: ζ 2.81 ≥ 0.15 (Level 2 needs 0.20 ≤ ζ ≤ 2.00), 3.2.2.1.2 (Table IV)"
    (v,) = mil_f_8785c([_mode("spiral")], "I", "A")
    assert v.level == 1 and "stable" in v.sentence and v.value is None


def test_the_frequency_sentences_say_cap_n_alpha_and_what_is_not_carried() -> None:
    given = LoadPerAlpha(10.9, "q̄SC_Lα/W with C_Lα = 4.44 /rad")
    (v,) = [v for v in mil_f_8785c([_mode("short_period", wn=3.6)], "I", "A", given) if v.quantity == "cap"]
    assert v.level == 1 and v.value == pytest.approx(3.6**2 / 10.9) and v.n_alpha == 10.9
    assert v.sentence == ("Level 1: CAP 1.19 within 0.28-3.6 1/(g·s²); ω_n 3.60 rad/s ≥ 1 rad/s; n/α 10.9 g/rad "
                          "(q̄SC_Lα/W with C_Lα = 4.44 /rad), 3.2.2.1.1 (Figure 1)")
    (v,) = [v for v in mil_f_8785c([_mode("short_period", wn=0.9)], "IV", "A", LoadPerAlpha(1.0, "typed"))
            if v.quantity == "cap"]
    assert v.level == 2 and v.sentence.startswith(
        "Level 2: CAP 0.810 within 0.16-10 1/(g·s²); ω_n 0.900 rad/s ≥ 0.6 rad/s (Level 1 needs ω_n ≥ 1 rad/s)")
    (v,) = [v for v in mil_f_8785c([_mode("short_period", wn=12.0)], "II", "B", LoadPerAlpha(10.0, "typed"))
            if v.quantity == "cap"]
    assert v.level is None and v.sentence.startswith("Beyond Level 2: CAP 14.4 1/(g·s²) > 10 1/(g·s²)")
    assert "no Level 3 boundary carried for Category B" in v.sentence and "no level given" in v.sentence
    assert "no Level 3 boundary carried for Category B" in v.limits
    (v,) = [v for v in mil_f_8785c([_mode("short_period", wn=3.0)], "III", "C", LoadPerAlpha(10.0, "typed"))
            if v.quantity == "cap"]
    assert v.level == 1 and "no ω_n minimum or Level 3 boundary carried for Category C" in v.sentence
    assert v.sentence.endswith("3.2.2.1.1 (Figure 3)")


def test_without_n_alpha_the_verdict_says_why() -> None:
    why = LoadPerAlpha(None, "the model has no C_Lα (nor C_Nα, C_Zα) to form n/α = q̄SC_Lα/W")
    for cat, figure in (("A", 1), ("B", 2), ("C", 3)):
        (v,) = [v for v in mil_f_8785c([_mode("short_period")], "I", cat, why) if v.quantity == "cap"]
        assert v.level is None and not v.passed and not v.judged and v.value is None and v.n_alpha is None
        assert v.sentence == (f"Not judged: {why.basis}, so CAP = ω_n²/(n/α) cannot be formed, 3.2.2.1.1 "
                              f"(Figure {figure})")
    # a short period that is no damped quadratic has no ω_n, whatever n/α is
    split = _mode("short_period", zeta=0.5)
    split = Mode(split.name, complex(-1.0, 0.0), 1.0, 1.0, None, None, None, None, 1.0, 1.0, True, True, split.eigenvector)
    (v,) = [v for v in mil_f_8785c([split], "I", "A", LoadPerAlpha(5.0, "typed")) if v.quantity == "cap"]
    assert v.level is None and v.value is None and "not a damped oscillation" in v.sentence


_RANK = {1: 1, 2: 2, 3: 3, None: 4}


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(CATEGORIES), st.sampled_from(CLASSES), st.floats(0.05, 200.0), st.floats(0.05, 40.0),
       st.floats(0.05, 40.0))
def test_the_level_is_monotone_in_frequency_on_each_side_of_the_cap_band(cat: str, cls: str, n_alpha: float,
                                                                         w1: float, w2: float) -> None:
    """At fixed n/α, a quicker short period is never worse while CAP stays below the Level 1 band's top, and never
    better once CAP is above its bottom and every ω_n minimum holds; the level is the typed figure's."""
    lo_w, hi_w = sorted((w1, w2))
    level = {}
    for w in (lo_w, hi_w):
        (v,) = [v for v in mil_f_8785c([_mode("short_period", wn=w)], cls, cat, LoadPerAlpha(n_alpha, "typed"))
                if v.quantity == "cap"]
        assert v.level == expected_frequency_level(cat, w, n_alpha) and v.value == pytest.approx(w**2 / n_alpha)
        level[w] = _RANK[v.level]
    top, bottom = FIGURE_CAP[cat][1]
    assert bottom is not None and top is not None
    if hi_w**2 / n_alpha <= top:
        assert level[hi_w] <= level[lo_w]
    if lo_w**2 / n_alpha >= bottom and lo_w >= max(FIGURE_WN_TRIED):
        assert level[hi_w] >= level[lo_w]

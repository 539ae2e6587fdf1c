"""The DATCOM input-deck reader (app/configurations/deck.py) on real decks and on the ones real print files echo, and
its refusals, each naming the line and column."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.configurations.deck import DeckError, parse_deck

REAL = Path(__file__).parents[1] / "aerodynamics" / "data" / "real"
OUTPUTS = sorted((Path(__file__).parents[1] / "formats" / "data" / "real" / "datcom").glob("*.out"))


def test_the_seneca_deck() -> None:
    deck = parse_deck((REAL / "SenecaII.dcm").read_text())
    (case,) = deck.cases
    assert case.dim == "FT" and case.deriv == "DEG" and case.caseid is None
    assert case.get("FLTCON", "MACH") == (0.2418852,) and case.get("FLTCON", "NALPHA") == 20.0
    assert case.get("FLTCON", "ALSCHD") == (-8.0, -6.0, -4.0, -2.0, 0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0,
                                             11.0, 12.0, 14.0, 16.0, 18.0, 20.0)
    assert case.get("FLTCON", "ALT") == (0.0, 10000.0, 20000.0) and case.get("FLTCON", "WT") is None  # a comment card
    assert case.get("OPTINS", "SREF") == 208.7 and case.get("OPTINS", "ROUGFC") == 0.30e-3
    # the comment cards inside $SYNTHS are not read: XVF is 19.5 (the live card), not the commented 25.1
    assert case.get("SYNTHS", "XVF") == 19.5 and case.get("SYNTHS", "ZV") == 4.0 and case.get("SYNTHS", "VERTUP") is True
    assert case.get("BODY", "X") == (0.0, 1.54, 6.56, 9.25, 15.7, 26.6)
    assert case.get("BODY", "ZL") == (3.61, 2.82, 2.46, 2.23, 2.07, 3.58)
    assert case.get("PROPWR", "CROT") is False
    assert [(n.surface, n.series, n.designation) for n in case.naca] == [
        ("W", "5", "65415"), ("V", "4", "0009"), ("H", "4", "0009"), ("F", "4", "0009")]
    where = next(a for a in case.given if a.name == "ALSCHD")
    assert (where.line, where.column) == (19, 10)  # the card "         ALSCHD(1)= -8.0, ..." of the file


def test_the_seneca_deck_is_the_one_its_print_file_echoes() -> None:
    from app.formats.datcom_echo import deck_from_output

    own = parse_deck((REAL / "SenecaII.dcm").read_text()).cases[0]
    echoed = parse_deck(deck_from_output((OUTPUTS[0].parent / "SenecaII.out").read_text(errors="replace")) or "").cases[0]
    assert {k: dict(v) for k, v in own.namelists.items()} == {k: dict(v) for k, v in echoed.namelists.items()}
    assert [n.designation for n in own.naca] == [n.designation for n in echoed.naca]


def _case_listings(text: str) -> list[str]:
    """The cards DATCOM lists before each case's output ("LIST OF ALL INPUT CARDS FOR THIS CASE"), up to its
    diagnostics or the dimensions line; the empty listing before END OF JOB is left out."""
    lines = text.splitlines()
    out = []
    for i, line in enumerate(lines):
        if "LIST OF ALL INPUT CARDS FOR THIS CASE" not in line:
            continue
        cards = []
        for card in lines[i + 2:]:
            if card[:1] == "1" or "INPUT DIMENSIONS ARE" in card or card[1:].startswith(("ERROR", "WARNING")):
                break
            cards.append(card[1:])
        if any(c.strip() for c in cards):
            out.append("\n".join(cards))
    return out


@pytest.mark.parametrize("path", OUTPUTS, ids=[p.name for p in OUTPUTS])
def test_every_echoed_deck_reads_as_datcom_read_it(path: Path) -> None:
    """The deck a print file echoes (INPUT DATA CARDS) parses whole, into as many cases as DATCOM ran, and each
    case holds exactly the cards DATCOM listed for it: assignments, CASEID and NACA cards."""
    from app.formats.datcom_echo import deck_from_output

    text = path.read_text(errors="replace")
    deck = parse_deck(deck_from_output(text) or "")
    listed = _case_listings(text)
    assert len(deck.cases) == len(listed) >= 1
    for case, cards in zip(deck.cases, listed, strict=True):
        alone = parse_deck(cards).cases[0]
        mine = {(a.namelist, a.name, a.index, a.values) for a in case.given}
        theirs = {(a.namelist, a.name, a.index, a.values) for a in alone.given}
        if path.name == "Navion.out":  # DATCOM's own case listing leaves out the $BODY ZL card its deck gives
            assert {x[:2] for x in mine - theirs} == {("BODY", "ZL")} and not theirs - mine
        else:
            assert mine == theirs
        assert case.caseid == alone.caseid
        assert [(n.surface, n.designation) for n in case.naca] == [(n.surface, n.designation) for n in alone.naca]
        assert (case.dim, case.deriv, case.damp, case.part) == (alone.dim, alone.deriv, alone.damp, alone.part)


def test_save_carries_a_case_into_the_next_and_next_case_ends_it() -> None:
    deck = parse_deck(" $FLTCON NMACH=1.0, MACH(1)=0.2, NALPHA=2., ALSCHD(1)=0.,4.$\n"
                      " $OPTINS SREF=10.$\n DIM M\n DERIV RAD\n SAVE\n CASEID one\n NEXT CASE\n"
                      " $FLTCON ALSCHD(2)=8.$\n CASEID two\n NEXT CASE\n"
                      " $OPTINS SREF=20.$\n CASEID three\n")
    one, two, three = deck.cases
    assert one.save and not two.save and one.dim == two.dim == three.dim == "M" and three.deriv == "RAD"
    assert two.get("FLTCON", "ALSCHD") == (0.0, 8.0) and two.get("OPTINS", "SREF") == 10.0  # saved, then overridden
    assert three.get("FLTCON", "MACH") is None and three.get("OPTINS", "SREF") == 20.0  # case two did not SAVE
    assert [c.caseid for c in deck.cases] == ["one", "two", "three"]


def test_naca_cards_in_both_spellings() -> None:
    """The series is one character; the designation is the rest, dashes and all (a 6-series with its a = 0.4
    loading, a modified 4-digit section, a supersonic section)."""
    (case,) = parse_deck(" NACA W 4 0012\n NACA-H-6-643-212\n NACA-V-4-0012-25\n NACA-F-S-3-30.0-2.5-20.0\n"
                         " $OPTINS SREF=1.$\n").cases
    assert [(n.surface, n.series, n.designation) for n in case.naca] == [
        ("W", "4", "0012"), ("H", "6", "643-212"), ("V", "4", "0012-25"), ("F", "S", "3-30.0-2.5-20.0")]


def test_fortran_values() -> None:
    (case,) = parse_deck(" $WGPLNF CHRDR=2.897,CHRDTP=.5D0,SSPN=1.E1,TYPE=1.,SAVSI=-.25E+2,\n"
                         "   TWISTA=3*0.0,CHSTAT=0.$\n $SYNTHS VERTUP=.FALSE.,XCG=+4$\n").cases
    assert case.get("WGPLNF", "CHRDTP") == 0.5 and case.get("WGPLNF", "SSPN") == 10.0 and case.get("WGPLNF", "SAVSI") == -25.0
    assert case.get("WGPLNF", "TWISTA") == (0.0, 0.0, 0.0) and case.get("SYNTHS", "VERTUP") is False
    assert case.get("SYNTHS", "XCG") == 4.0


@pytest.mark.parametrize(("deck", "line", "column", "says"), [
    (" $FLTCON NMACH=1.0,\n   MACH(1)=0.2\n", 1, 2, "$FLTCON is not closed"),
    (" $FLTCN NMACH=1.0$\n", 1, 3, "unknown namelist $FLTCN"),
    (" $OPTINS SREF 10.0$\n", 1, 15, "missing '=' after SREF"),
    (" $OPTINS SREF=10.0, CBARR=abc$\n", 1, 27, "expected a number"),
    (" $FLTCON MACH(0)=0.2$\n", 1, 15, "the index must be 1, 2"),
    (" $FLTCON\n   MACH(3)=0.2$\n", 2, 4, "leaves MACH(1) unset"),
    (" $OPTINS SREF=10.0$ junk\n", 1, 21, "text after the end of $OPTINS"),
    (" $OPTINS SREF=10.0$\n DIM YD\n", 2, 6, "DIM takes FT, IN, M or CM"),
    (" $OPTINS SREF=10.0$\n DERIV GRAD\n", 2, 8, "DERIV takes DEG or RAD"),
    (" $OPTINS SREF=10.0$\n NEXTCASE\n", 2, 2, "unknown card"),
    (" $OPTINS SREF=10.0$\n NEXT CAS\n", 2, 2, "expected NEXT CASE"),
    (" NACA W 4\n", 1, 2, "a NACA card is"),
    (" $OPTINS SREF=10.0, CBARR=$\n", 1, 21, "CBARR has no value"),
    ("* only a comment\n\n", 1, 1, "no case"),
])
def test_refusals_name_line_and_column(deck: str, line: int, column: int, says: str) -> None:
    with pytest.raises(DeckError) as err:
        parse_deck(deck)
    assert (err.value.line, err.value.column) == (line, column), err.value
    assert says in err.value.message and str(err.value).startswith(f"line {line}, column {column}: ")


_numbers = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False).map(lambda x: float(f"{x:.6g}"))


@settings(max_examples=60, deadline=None)
@given(st.dictionaries(st.sampled_from(["SREF", "CBARR", "BLREF", "ROUGFC"]), _numbers, min_size=1),
       st.lists(_numbers, min_size=1, max_size=30), st.integers(min_value=1, max_value=6))
def test_any_layout_of_cards_reads_back_the_same_values(scalars: dict[str, float], alphas: list[float], per_card: int) -> None:
    """Values written in any spelling DATCOM takes (E or D exponents, with or without a leading digit) and broken
    over cards anywhere between values read back exactly."""
    def spell(x: float, k: int) -> str:
        s = repr(x)
        return s.replace("e", "D") if k % 3 == 1 else s.replace("0.", ".", 1) if k % 3 == 2 and s.startswith("0.") else s

    def rows(values: list[str], indent: str) -> list[str]:
        """``per_card`` values to a card, fewer where they would run past column 80 (beyond it a card is not
        read), each card ending in a comma."""
        out: list[str] = []
        row: list[str] = []
        for v in values:
            if row and (len(row) >= per_card or len(indent + ",".join([*row, v]) + ",") > 80):
                out.append(indent + ",".join(row) + ",")
                row = []
            row.append(v)
        return [*out, indent + ",".join(row) + ","] if row else out

    items = [f"{k}={spell(v, i)}" for i, (k, v) in enumerate(scalars.items())]
    arr = [spell(a, i) for i, a in enumerate(alphas)]
    cards = [" $OPTINS", *rows(items, "   ")]
    if per_card % 2:  # the namelist's end after its last value, or on a card of its own
        cards[-1] = cards[-1][:-1] + "$"
    else:
        cards.append("   $")
    fl = [" $FLTCON NMACH=1.0,MACH(1)=0.2,NALPHA=" + f"{float(len(alphas))},ALSCHD(1)=", *rows(arr, "      "),
          "      LOOP=1.0$"]
    assert all(len(card) <= 80 for card in cards + fl)
    (case,) = parse_deck("\n".join(cards + fl) + "\n").cases
    assert dict(case.namelists["OPTINS"]) == scalars
    assert case.get("FLTCON", "ALSCHD") == tuple(alphas)

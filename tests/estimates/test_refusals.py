"""A refusal names the nearest input the methods take, where there is one, and that input is taken: the deck
changed as the hint says is estimated."""

from __future__ import annotations

import pytest

from app.aerodynamics import Refused, estimate
from app.configurations.deck import parse_deck
from tests.helpers.decks import ex3

CURVED = ("SAVSI=45.0, CHSTAT=0.25, TWISTA=0.0, TYPE=1.0$\n $WGSCHR",
          "SAVSI=45.0, CHSTAT=0.25, TWISTA=0.0, TYPE=4.0,\n   SSPNOP=0.6, CHRDBP=0.6, SAVSO=30.0$\n $WGSCHR")
CASES = {
    "a Mach above the highest": (("MACH(1)=0.6", "MACH(1)=0.8"), "MACH(1) at most 0.6", ("MACH(1)=0.8", "MACH(1)=0.6")),
    "no α in the linear range": (("ALSCHD(1)=-2.0,0.0,2.0,4.0,12.0", "ALSCHD(1)=-12.,10.,11.,12.,13."),
                                 "an ALSCHD angle between −8° and 8°", ("-12.,10.,", "-12.,0.0,")),
    "a curved planform type": (CURVED, "TYPE=3.0 (cranked)", ("TYPE=4.0", "TYPE=3.0")),
    "a double-delta horizontal tail": (("CHSTAT=0.25, TWISTA=0.0, TYPE=1.0$\n $HTSCHR",
                                        "CHSTAT=0.25, TWISTA=0.0, TYPE=2.0,\n   SSPNOP=0.3, CHRDBP=0.3$\n $HTSCHR"),
                                       "TYPE=3.0 with the same cards", ("TYPE=2.0", "TYPE=3.0")),
}


def _estimate(deck: str) -> object:
    (case,) = parse_deck(deck).cases
    return estimate(case.namelists, case.dim)


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_refusal_names_an_input_that_is_taken(name: str) -> None:
    change, hint, fix = CASES[name]
    deck = ex3(change)
    with pytest.raises(Refused) as refused:
        _estimate(deck)
    assert refused.value.nearest is not None and hint in str(refused.value), str(refused.value)
    assert _estimate(deck.replace(*fix))  # what the hint says is estimated


def test_a_refusal_with_no_nearest_input_says_none() -> None:
    with pytest.raises(Refused) as refused:
        _estimate(ex3(("XH=3.93", "XH=0.5")))  # a canard: no nearest input the methods take
    assert refused.value.nearest is None and "nearest" not in str(refused.value)

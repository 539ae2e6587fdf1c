"""A low-aspect-ratio wing-body given by its overall geometry ($LARWB, a lifting body; app.aerodynamics.lifting_body):
DATCOM 4.8's normal and axial force and centre of pressure and 5.5's lateral derivatives, against what Digital
DATCOM printed for the user's manual's example problem 9 (tests/formats/data/real/datcom/ex9.out)."""

from __future__ import annotations

import numpy as np
import pytest

from app.aerodynamics import Refused
from app.aerodynamics.estimate import estimate
from app.aerodynamics.lifting_body import lateral_derivatives, longitudinal, read_lifting_body
from app.aerodynamics.reader import NamelistReader
from app.units import RAD_TO_DEG
from tests.helpers.datcom import cases, printed

CASE = "LIFTING BODY WITH SHARP LEADING EDGE, EXAMPLE PROBLEM 9"
CONFIGURATION = ""  # the parser reads no configuration name from this block


def test_example_9s_lifting_body_against_datcom() -> None:
    """At every α of the estimate's linear range (−5°, 0°, 5°): C_Lα and C_mα (the local slopes of C_L and C_m along
    the whole schedule, to 20°), C_Yβ, C_nβ and C_lβ within 0.5 % of the print, C_L, C_m within its rounding and C_D
    within 1 % (the skin friction is the estimate's turbulent formula, without a roughness cut-off)."""
    e = estimate(cases("ex9")[0].namelists, "FT")
    assert e.configuration == "LOW ASPECT RATIO WING-BODY" and e.alphas_deg == (-5.0, 0.0, 5.0)
    for name, column in (("CL_alpha", "CLA"), ("Cm_alpha", "CMA"), ("CY_beta", "CYB"), ("Cn_beta", "CNB"),
                         ("Cl_beta", "CLB")):
        table = printed("ex9", CASE, CONFIGURATION, 0.26, column)
        for j, a in enumerate(e.alphas_deg):
            assert e.values[name][0][j] == pytest.approx(table[a], rel=5e-3, abs=1e-6), (name, a)
    for name, column, tol in (("CL", "CL", 6e-4), ("Cm", "CM", 6e-5)):
        table = printed("ex9", CASE, CONFIGURATION, 0.26, column)
        for j, a in enumerate(e.alphas_deg):
            assert e.values[name][0][j] == pytest.approx(table[a], abs=tol), (name, a)
    cd = printed("ex9", CASE, CONFIGURATION, 0.26, "CD")
    assert all(e.values["CD"][0][j] == pytest.approx(cd[a], rel=0.01) for j, a in enumerate(e.alphas_deg))
    assert e.s_ref == pytest.approx(0.989 * 0.3048 ** 2) and e.c_ref == pytest.approx(1.915 * 0.3048)
    assert e.sections["Cl_beta"] == ("5.5.2.1", "5.5.2.2")


def test_a_round_leading_edge_or_nose_is_refused_naming_it() -> None:
    """Only the sharp leading edge and nose are carried: R3LEOB and ROUNDN are refused with the figures they need."""
    nl = {k: dict(v) for k, v in cases("ex9")[0].namelists.items()}
    round_edge = {**nl, "LARWB": {**nl["LARWB"], "R3LEOB": 0.02}}
    with pytest.raises(Refused, match="round leading edge"):
        estimate(round_edge, "FT")
    round_nose = {**nl, "LARWB": {**nl["LARWB"], "ROUNDN": True}}
    with pytest.raises(Refused, match="round nose"):
        estimate(round_nose, "FT")
    with pytest.raises(Refused, match="AR"):
        estimate({**nl, "LARWB": {k: v for k, v in nl["LARWB"].items() if k != "AR"}}, "FT")


def test_example_9s_coefficients_over_its_whole_schedule() -> None:
    """The module's C_N, C_L, C_m, C_D and C_Yβ, C_nβ, C_lβ at every printed α of −5…20° (beyond the estimate's linear
    range) within the print's last digit (C_D within 1 %)."""
    lb = read_lifting_body(NamelistReader(cases("ex9")[0].namelists, "FT"))
    alphas = np.radians([-5.0, 0.0, 5.0, 10.0, 15.0, 20.0])
    cn, cl, cd, cm = longitudinal(lb, 0.26, 1.868e6 / 0.3048, alphas)
    lateral = lateral_derivatives(lb, alphas, cn)
    for ours, column, tol in ((cn, "CN", 6e-4), (cl, "CL", 6e-4), (cm, "CM", 6e-5)):
        table = printed("ex9", CASE, CONFIGURATION, 0.26, column)
        assert list(ours) == pytest.approx([table[a] for a in sorted(table)], abs=tol), column
    assert list(cd) == pytest.approx([v for _, v in sorted(printed("ex9", CASE, CONFIGURATION, 0.26, "CD").items())],
                                     rel=0.01)
    for ours, column in zip(lateral, ("CYB", "CNB", "CLB"), strict=True):
        table = printed("ex9", CASE, CONFIGURATION, 0.26, column)
        assert [x / RAD_TO_DEG for x in ours] == pytest.approx([table[a] / RAD_TO_DEG for a in sorted(table)],
                                                             rel=2e-3, abs=1e-8), column

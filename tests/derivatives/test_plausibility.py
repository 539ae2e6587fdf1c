"""The plausibility rules of app/derivatives/plausibility.py that /compare, /quality and the ingest's suspect check share."""

from __future__ import annotations

import math

import pytest

from app.derivatives.plausibility import bounds_suspect, near_degree_ratio, sign_suspect

DEG = 180.0 / math.pi  # the lost factor, written out here rather than taken from app.units


@pytest.mark.parametrize(("ratio", "flagged"), [
    (DEG, True), (1 / DEG, True), (DEG * 1.45, True), (DEG / 1.45, True), (1 / (DEG * 1.45), True),
    (0.0507 / 0.0012, True),  # DATCOM's Navion C_nβ against the per-degree upload
    (DEG * 1.55, False), (DEG / 1.55, False), (1.0, False), (10.0, False), (0.0, False), (-DEG, False),
    (math.inf, False), (math.nan, False)])
def test_a_ratio_reads_as_a_lost_degree_factor_within_a_factor_1_5(ratio: float, flagged: bool) -> None:
    assert near_degree_ratio(ratio) is flagged


def test_damping_and_lift_slope_signs() -> None:
    assert sign_suspect("Cm_q", positive=3, negative=1) is not None
    assert sign_suspect("Cm_q", positive=2, negative=2) is None  # half and half: beyond the stall, not flagged
    assert sign_suspect("Cl_p", positive=0, negative=9) is None
    assert "> 0" in (sign_suspect("CL_alpha", positive=1, negative=5) or "")
    assert sign_suspect("Cn_beta", positive=0, negative=9) is None  # no expected sign: not checked


def test_a_lift_slope_per_degree_is_below_the_bound_and_per_radian_above() -> None:
    assert bounds_suspect("CL_alpha", 2 * math.pi / DEG) is not None  # thin-aerofoil slope entered per degree
    assert bounds_suspect("CL_alpha", math.pi * 0.4 / 2) is None  # slender wing, A = 0.4, per radian
    assert bounds_suspect("CL_alpha", 0.0) is None and bounds_suspect("Cm_q", 0.001) is None

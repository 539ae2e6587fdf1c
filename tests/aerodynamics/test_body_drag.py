"""A body's drag, DATCOM 4.2.3.1 (app.aerodynamics.drag.body_zero_lift_drag) and a body alone's C_D at α
(app.aerodynamics.body_tail), against what Digital DATCOM printed for the generated bodies kept in
tests/aerodynamics/data/datcom-runs/body (their README gives the provenance) and example 1's body."""

from __future__ import annotations

import math

import pytest

from app.aerodynamics.drag import body_zero_lift_drag
from app.formats import datcom
from tests.helpers.datcom_accuracy import RUNS
from tests.helpers.kept_runs import estimate_run


def test_a_pointed_body_keeps_the_base_drag_of_03_of_its_section() -> None:
    """Digital DATCOM floors the base at 0.3 S_B (a boat-tailed or pointed body): a pointed body and one with a
    base of 0.3 S_B have the same base drag, 0.029 (0.3)^1.5 / sqrt(C_Df) on S_B."""
    pointed = body_zero_lift_drag(0.003, 8.0, 20.0, 1.0, 0.0, 1.0)
    based = body_zero_lift_drag(0.003, 8.0, 20.0, 1.0, 0.3, 1.0)
    assert pointed == based
    friction, pressure, base = pointed
    assert base == pytest.approx(0.029 * 0.3 ** 1.5 / math.sqrt(friction + pressure))
    assert body_zero_lift_drag(0.003, 8.0, 20.0, 1.0, 0.5, 1.0)[2] > base


@pytest.mark.parametrize("name", ["body-01", "body-03", "body-08", "body-12", "body-18", "body-24"])
def test_a_body_alones_drag_against_datcom(name: str) -> None:
    """C_D at every printed α of −2…8° and every Mach within 5 % (C_D printed to three places: 0.018 is ±3 %)."""
    e = estimate_run(RUNS / "body" / f"{name}.inp")
    checked = 0
    for block in datcom.parse((RUNS / "body" / f"{name}.out").read_text()).blocks:
        if block.table.kind != "static":
            continue
        i = next(k for k, m in enumerate(e.machs) if abs(m - block.condition.mach) < 5e-4)
        for alpha, cd in zip(block.table.alpha_deg, block.table.columns["CD"], strict=True):
            if cd is not None and -2.0 <= alpha <= 8.0 and alpha in e.alphas_deg:
                assert e.values["CD"][i][e.alphas_deg.index(alpha)] == pytest.approx(cd, rel=0.05), (alpha, cd)
                checked += 1
    assert checked >= 5

"""The build-up's shared pieces (app/aerodynamics/buildup.py) against Digital DATCOM's intermediate quantities."""

from __future__ import annotations

import pytest

from app.aerodynamics.buildup import twist_zero_lift
from app.aerodynamics.charts import CLAMP, QUADRATIC, chart
from tests.helpers.datcom_accuracy import RUNS
from tests.helpers.kept_runs import dump_blocks


def test_a_twisted_wings_zero_lift_shift_is_the_programs_chart_reading() -> None:
    """4.1.3.1's Δα0/θ as CALCA0 reads its table at the exposed panels' taper A(27), aspect ratio A(7) and
    quarter-chord sweep A(40) (the Citation's wing, 3° of washout: its DUMP's A(135) −0.399651, where the vortex
    lattice gives −0.368); between two tapers and two aspect ratios and two sweeps, so every step of the reading."""
    a = dump_blocks(RUNS / "latstat" / "citation_total_dump.out", "A")[0]
    assert twist_zero_lift(a[27], a[7], a[40]) == pytest.approx(a[135], abs=2e-6)


def test_the_twist_chart_holds_its_ends_and_meets_its_points() -> None:
    """At a tabulated taper, aspect ratio and sweep the reading is the table's own value; beyond the sweeps it holds
    the end column's (taper 1, aspect ratio 10: the table's tenth column, −0.469 at −45°, −0.425 at 60°)."""
    assert twist_zero_lift(1.0, 10.0, -45.0) == pytest.approx(-0.469)
    assert twist_zero_lift(1.0, 10.0, 75.0) == pytest.approx(-0.425)
    assert twist_zero_lift(0.0, 1.5, 0.0) == pytest.approx(-0.400)


def test_a_twisted_wings_zero_lift_moment_is_the_programs_chart() -> None:
    """4.1.4.1's ΔC_m0/θ per degree of twist as CMALPH reads its modified figure 4.1.4.1-5 (TLIN3X at the exposed
    aspect ratio A(7), quarter-chord sweep A(40) and taper A(27)): the Citation's C(4), −3.19164e-4."""
    path = RUNS / "latstat" / "citation_total_dump.out"
    a, c = dump_blocks(path, "A")[0], dump_blocks(path, "C")[0]
    value = chart("4.1.4.1-5_twist_cm0")(a[7], a[40], a[27], below=(QUADRATIC, QUADRATIC, CLAMP),
                                         above=(QUADRATIC, QUADRATIC, CLAMP))
    assert value == pytest.approx(c[4], abs=2e-8)

"""The build-up's shared pieces (app/aerodynamics/buildup.py) against Digital DATCOM's intermediate quantities."""

from __future__ import annotations

from dataclasses import replace

import pytest

from app.aerodynamics import methods as m
from app.aerodynamics.buildup import apparent_mass, twist_zero_lift
from app.aerodynamics.charts import CLAMP, QUADRATIC, chart
from app.aerodynamics.reader import NamelistReader
from app.configurations.deck import parse_deck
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


def test_the_bodys_apparent_mass_is_the_programs_chart_reading() -> None:
    """k₂ − k₁ as BODYRT reads figure 4.2.1.1-20 at the body's l/d (canard/canard-19's body, fineness 7.26,
    between the chart's points at 6 and 8): its BD(9) 0.893365, where the prolate spheroid's own 0.9026 is 1 % more;
    below the chart's first point along the parabola of its first three."""
    path = RUNS / "canard-body" / "canard19_build.inp"
    case = parse_deck(path.read_text()).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    body = rd.body()
    assert body is not None
    assert apparent_mass(rd, body) == pytest.approx(dump_blocks(path.with_suffix(".out"), "BD")[0][9], rel=2e-6)
    assert m.apparent_mass(body.fineness) > 1.008 * apparent_mass(rd, body)
    stubby = replace(body, x=tuple(x * 3.0 / body.fineness for x in body.x))
    assert stubby.fineness == pytest.approx(3.0)
    assert apparent_mass(rd, stubby) == pytest.approx(3 * 0.77 - 3 * 0.825 + 0.865)  # the parabola's 0.70 at l/d 3

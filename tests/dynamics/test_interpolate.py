"""Nested linear interpolation against hand-computed values on known grids; the bracketing a store reads by against
the interpolation over everything."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.dynamics.interpolate import OutOfRange, Point, bracketing, grid_index, interpolate


def _grid() -> list[Point]:
    # value = 2·mach + 0.1·alpha + 0.01·beta on mach {0.5, 0.9} × beta {0, 4} × alpha {0, 10, 20}
    pts = []
    for m in (0.5, 0.9):
        for b in (0.0, 4.0):
            for a in (0.0, 10.0, 20.0):
                pts.append(Point((m, b, None, None, None, a), 2 * m + 0.1 * a + 0.01 * b, 0.1))
    return pts


def test_trilinear_on_a_full_grid_is_exact_for_a_linear_function() -> None:
    res = interpolate(_grid(), (0.62, 1.0, None, None, None, 13.3))
    assert res.value == pytest.approx(2 * 0.62 + 0.1 * 13.3 + 0.01 * 1.0)
    assert len(res.used) == 8 and math.fsum(w for _, w in res.used) == pytest.approx(1.0)
    # hand-computed weight of the (0.5, 0, 10) corner: (1-0.3)·(1-0.25)·(1-0.33)
    w = {p.coords: w for p, w in res.used}
    assert w[(0.5, 0.0, None, None, None, 10.0)] == pytest.approx(0.7 * 0.75 * 0.67)
    # first-order propagation of independent σ = 0.1: sqrt(Σ w²)·0.1
    assert res.uncertainty == pytest.approx(0.1 * math.sqrt(sum(x * x for x in w.values())))


def test_scattered_alpha_tables_per_mach() -> None:
    pts = [Point((0.8, 0.0, None, None, None, a), v) for a, v in ((1.5, -264.9), (5.8, -286.6), (9.8, -301.3))]
    pts += [Point((1.1, 0.0, None, None, None, a), v) for a, v in ((2.0, -200.0), (6.0, -210.0))]
    res = interpolate(pts, (0.95, 0.0, None, None, None, 4.0))
    at08 = -264.9 + (4.0 - 1.5) / (5.8 - 1.5) * (-286.6 + 264.9)
    at11 = -200.0 + (4.0 - 2.0) / 4.0 * (-10.0)
    assert res.value == pytest.approx(0.5 * at08 + 0.5 * at11)


def test_outside_the_data_names_dimension_and_range() -> None:
    with pytest.raises(OutOfRange) as err:
        interpolate(_grid(), (0.7, 0.0, None, None, None, 25.0))
    assert err.value.dimension == "alpha_deg" and err.value.covered == (0.0, 20.0)
    with pytest.raises(OutOfRange) as err:
        interpolate(_grid(), (1.2, 0.0, None, None, None, 5.0))
    assert err.value.dimension == "mach" and err.value.covered == (0.5, 0.9)
    near = interpolate(_grid(), (1.2, 0.0, None, None, None, 25.0), nearest=True)
    assert near.value == pytest.approx(2 * 0.9 + 0.1 * 20.0) and set(near.extrapolated) == {"mach", "alpha_deg"}


def test_formation_offsets_are_a_dimension_and_single_vehicle_is_separate() -> None:
    pts = [Point((0.2, 0.0, 3.0, y, 0.0, 0.0), y) for y in (1.5, 2.0)]
    pts.append(Point((0.2, 0.0, None, None, None, 0.0), 99.0))
    assert interpolate(pts, (0.2, 0.0, 3.0, 1.75, 0.0, 0.0)).value == pytest.approx(1.75)
    assert interpolate(pts, (0.2, 0.0, None, None, None, 0.0)).value == 99.0


_sweeps = st.lists(st.tuples(st.sampled_from([0.3, 0.6, 0.9]), st.sampled_from([-4.0, 0.0, 4.0]),
                             st.sampled_from([-1.0, 0.0, 2.0]), st.sampled_from([1.0, 2.0]), st.just(0.0)),
                   min_size=1, max_size=40, unique=True)
_targets = st.tuples(st.floats(0.2, 1.0), st.floats(-5.0, 5.0), st.sampled_from([-1.0, -0.5, 0.0, 1.0, 2.0, 2.5]),
                     st.sampled_from([1.0, 1.5, 2.0]), st.just(0.0), st.floats(-1.0, 11.0))


@settings(max_examples=300, deadline=None)
@given(_sweeps, _targets, st.booleans())
def test_bracketing_picks_exactly_the_sweeps_the_interpolation_uses(sweeps: list[tuple[float, ...]],
                                                                    target: tuple[float, ...], nearest: bool) -> None:
    """``bracketing`` over the sweeps' leading coordinates, then interpolating over the picked sweeps only, gives
    the interpolation over every point (same value, same points), or refuses when it refuses."""
    points = [Point((*c, a), c[0] + 0.1 * c[1] - c[2] * c[3] + 0.05 * a * c[0], None, i)
              for i, c in enumerate(sweeps) for a in (0.0, 5.0, 10.0)]
    try:
        full = interpolate(points, target, nearest=nearest)
    except OutOfRange:
        full = None
    try:
        picked = set(bracketing(grid_index(sweeps, list(range(len(sweeps)))), target[:5], nearest))
    except OutOfRange:
        assert full is None
        return
    try:
        part = interpolate([p for p in points if p.ref in picked], target, nearest=nearest)
    except OutOfRange:
        assert full is None  # both refuse (α is bracketed by interpolate itself)
        return
    assert full is not None
    assert part.value == full.value and {p.ref for p, _ in part.used} <= picked
    assert sorted((p.coords, w) for p, w in part.used) == sorted((p.coords, w) for p, w in full.used)

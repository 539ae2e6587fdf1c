"""The chart lookup (app/aerodynamics/charts.py) against closed forms, and every carried chart readable."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.aerodynamics.charts import CHARTS, CLAMP, LINEAR, QUADRATIC, chart, read_chart


def _write(tmp: Path, name: str, header: str, rows: list[tuple[float, ...]]) -> Path:
    path = tmp / f"{name}.csv"
    path.write_text("# a test chart\n" + header + "\n" + "\n".join(",".join(repr(v) for v in r) for r in rows) + "\n")
    return path


@settings(max_examples=50, deadline=None)
@given(st.floats(-1, 3), st.floats(-2, 5))
def test_a_plane_on_a_grid_is_read_back_exactly_inside_it(x: float, y: float) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        rows = [(a, b, 2 * a - 3 * b + 1) for a in (-1.0, 0.5, 3.0) for b in (-2.0, 0.0, 1.0, 5.0)]
        c = read_chart(_write(Path(d), "plane", "a,b,z", rows))
    assert c(x, y) == pytest.approx(2 * x - 3 * y + 1, abs=1e-12)


def test_curves_with_their_own_abscissae_interpolate_curve_by_curve(tmp_path: Path) -> None:
    """A figure's curves need not share their abscissae: each is read at x2, then across x1."""
    rows = [(0.0, 0.0, 0.0), (0.0, 1.0, 1.0), (1.0, 0.0, 10.0), (1.0, 0.5, 11.0), (1.0, 2.0, 14.0)]
    c = read_chart(_write(tmp_path, "family", "x1,x2,y", rows))
    assert c(0.0, 0.5) == pytest.approx(0.5)
    assert c(1.0, 1.0) == pytest.approx(11.0 + 3.0 / 1.5 * 0.5)
    assert c(0.5, 0.5) == pytest.approx(0.5 * 0.5 + 0.5 * 11.0)
    assert c(0.0, 3.0) == pytest.approx(1.0)  # held at the curve's end


def test_a_grid_may_list_its_first_argument_fastest(tmp_path: Path) -> None:
    rows = [(a, b, 10 * a + b) for b in (0.0, 1.0, 2.0) for a in (1.0, 2.0)]
    c = read_chart(_write(tmp_path, "columns", "a,b,y", rows))
    assert c(1.5, 0.5) == pytest.approx(15.5) and c.arguments == 2


def test_beyond_the_ends_held_continued_or_along_a_parabola(tmp_path: Path) -> None:
    rows = [(x, x * x) for x in (1.0, 2.0, 3.0, 4.0)]
    c = read_chart(_write(tmp_path, "square", "x,y", rows))
    assert c(6.0) == 16.0 and c(0.0, below=(CLAMP,)) == 1.0
    assert c(5.0, above=(LINEAR,)) == pytest.approx(16.0 + 7.0)
    assert c(6.0, above=(QUADRATIC,)) == pytest.approx(36.0)
    assert c(-1.0, below=(QUADRATIC,)) == pytest.approx(1.0)
    descending = read_chart(_write(tmp_path, "down", "x,y", list(reversed(rows))))
    assert descending(2.5) == pytest.approx(6.5) and descending(9.0) == 16.0


def test_a_malformed_chart_is_refused_naming_it(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="twice"):
        read_chart(_write(tmp_path, "dup", "x,y", [(1.0, 1.0), (1.0, 2.0)]))
    with pytest.raises(ValueError, match="monotonic"):
        read_chart(_write(tmp_path, "zigzag", "x,y", [(0.0, 1.0), (2.0, 1.0), (1.0, 1.0)]))
    with pytest.raises(ValueError, match="arguments expected"):
        read_chart(_write(tmp_path, "one", "x,y", [(0.0, 1.0), (1.0, 2.0)]))(1.0, 2.0)


@pytest.mark.parametrize("path", sorted(CHARTS.glob("*.csv")), ids=lambda p: p.stem)
def test_every_carried_chart_names_its_source_and_reads(path: Path) -> None:
    """Each file says the routine and lines of datcom.f it was transcribed from, and reads as a chart."""
    head = "\n".join(line for line in path.read_text().splitlines() if line.startswith("#"))
    assert "datcom.f" in head or "DATCOM" in head, path.name
    c = chart(path.stem)
    assert c.arguments >= 1 and len(c.rows) >= 2

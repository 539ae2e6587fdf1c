"""DATCOM chart tables as CSV (``app/aerodynamics/charts/``, each file's header naming the Digital DATCOM routine,
the lines of its DATA statements and the figure), read once and interpolated linearly. Pure Python.

The charts of the downwash at the horizontal tail (DATCOM 4.4.1): 4.4.1-68A (the type of the wing's flow
separation) and 4.4.1-68B (the average downwash over the aft surface), as ``app.aerodynamics.downwash`` uses
them.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from functools import cache
from pathlib import Path

CHARTS = Path(__file__).resolve().parent / "charts"


@dataclass(frozen=True)
class Chart:
    """A chart's table: its column names and rows (the last column the value, the others its arguments)."""

    columns: tuple[str, ...]
    rows: tuple[tuple[float, ...], ...]

    def line(self, x: float) -> float:
        """A one-argument chart at ``x``, linear between its points and held at its end values beyond them."""
        xs = [r[0] for r in self.rows]
        ys = [r[1] for r in self.rows]
        return _linear(xs, ys, x)

    def grid(self, x1: float, x2: float) -> float:
        """A two-argument chart (rows sorted by the first argument, then the second) at (x1, x2), bilinear between
        its curves and held at the end values beyond them."""
        curves: dict[float, tuple[list[float], list[float]]] = {}
        for a, b, v in self.rows:
            xs, ys = curves.setdefault(a, ([], []))
            xs.append(b)
            ys.append(v)
        keys = sorted(curves)
        values = [_linear(*curves[k], x2) for k in keys]
        return _linear(keys, values, x1)


def _linear(xs: list[float], ys: list[float], x: float) -> float:
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, x) - 1
    return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])


@cache
def chart(name: str) -> Chart:
    """The chart ``name`` (the CSV's file name without ``.csv``), its ``#`` header lines skipped."""
    lines = [s for s in (CHARTS / f"{name}.csv").read_text().splitlines() if s.strip() and not s.startswith("#")]
    columns = tuple(lines[0].split(","))
    rows = tuple(tuple(float(v) for v in s.split(",")) for s in lines[1:])
    return Chart(columns, rows)

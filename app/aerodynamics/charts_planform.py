"""DATCOM chart tables carried as CSV under ``app/aerodynamics/charts/`` (one file per figure, its header naming the
datcom.f routine, lines and figure it was transcribed from), read with linear interpolation between the tabulated
points and held at the end points beyond them (docs/estimation.md, "Geometry the methods use").

Pure Python: frozen dataclasses in and out.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from functools import cache
from pathlib import Path

CHARTS = Path(__file__).resolve().parent / "charts"


@dataclass(frozen=True)
class Chart:
    """One curve of a DATCOM figure: abscissae ``x`` (increasing) and ordinates ``y``, with the column names."""

    x: tuple[float, ...]
    y: tuple[float, ...]
    x_name: str
    y_name: str

    def __call__(self, x: float) -> float:
        """y at ``x``, linear between the points and the end value beyond them."""
        if x <= self.x[0]:
            return self.y[0]
        if x >= self.x[-1]:
            return self.y[-1]
        i = bisect.bisect_right(self.x, x)
        x0, x1, y0, y1 = self.x[i - 1], self.x[i], self.y[i - 1], self.y[i]
        return y0 + (y1 - y0) * (x - x0) / (x1 - x0)


@cache
def chart(name: str) -> Chart:
    """The chart of file ``name``.csv (two columns after its ``#`` header lines)."""
    lines = [ln for ln in (CHARTS / f"{name}.csv").read_text().splitlines() if ln and not ln.startswith("#")]
    x_name, y_name = lines[0].split(",")
    points = [tuple(float(v) for v in ln.split(",")) for ln in lines[1:]]
    return Chart(tuple(p[0] for p in points), tuple(p[1] for p in points), x_name, y_name)

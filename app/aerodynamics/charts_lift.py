"""DATCOM chart tables (app/aerodynamics/charts/*.csv, each transcribed from the DATA statements of Digital
DATCOM's source, its header naming the routine, the lines and the figure) and their lookup: linear interpolation
on the table's grid in every variable, held at the grid's ends outside it (docs/estimation.md, "The methods").

Pure Python and numpy; a table is read once.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

CHARTS = Path(__file__).parent / "charts"


@dataclass(frozen=True)
class Chart:
    """A chart on a regular grid: the grid of each variable (in the order of the table's columns), the values
    (indexed in that order) and the column names."""

    name: str
    axes: tuple[np.ndarray, ...]
    values: np.ndarray
    columns: tuple[str, ...]

    def __call__(self, *x: float) -> float:
        """The chart at ``x`` (one value per variable), linear in each, held at the grid's ends."""
        if len(x) != len(self.axes):
            raise ValueError(f"chart {self.name} takes {len(self.axes)} variables, not {len(x)}")
        table = self.values
        for axis, value in zip(self.axes, x, strict=True):  # reduce the first axis at a time
            if len(axis) == 1:
                table = table[0]
                continue
            v = min(max(value, float(axis[0])), float(axis[-1]))
            k = min(int(np.searchsorted(axis, v, side="right")) - 1, len(axis) - 2)
            w = (v - axis[k]) / (axis[k + 1] - axis[k])
            table = (1.0 - w) * table[k] + w * table[k + 1]
        return float(table)


@cache
def chart(name: str) -> Chart:
    """The chart of the file ``name`` (without ``.csv``) of app/aerodynamics/charts."""
    lines = [ln for ln in (CHARTS / f"{name}.csv").read_text().splitlines() if ln and not ln.startswith("#")]
    columns = tuple(lines[0].split(","))
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    axes = tuple(np.unique(rows[:, k]) for k in range(len(columns) - 1))
    values = np.full(tuple(len(a) for a in axes), np.nan)
    index = tuple(np.searchsorted(a, rows[:, k]) for k, a in enumerate(axes))
    values[index] = rows[:, -1]
    if np.isnan(values).any():
        raise ValueError(f"chart {name}: not a full grid")
    return Chart(name, axes, values, columns)

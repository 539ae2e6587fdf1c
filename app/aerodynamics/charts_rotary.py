"""DATCOM chart tables of the rotary derivatives (Section 7), carried as CSV under ``app/aerodynamics/charts/`` (one
file per figure, its header naming the datcom.f routine, lines and figure it was transcribed from), read as full
grids with multilinear interpolation (docs/estimation.md, "The rotary derivatives").

Beyond a grid's end, each axis either holds its end value or extrapolates its end interval linearly, as Digital
DATCOM's table look-up (TLIP2X/TLIP3X with their per-end switches, SWITCH at datcom.f lines 38061-38098) does for
that figure: the caller names the axes that hold.

Pure Python and numpy: frozen dataclasses in and out.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

CHARTS = Path(__file__).resolve().parent / "charts"


@dataclass(frozen=True)
class Grid:
    """A figure as a full grid: the axes (each increasing), their names, and the values, shaped by the axes."""

    axes: tuple[tuple[float, ...], ...]
    names: tuple[str, ...]
    values: np.ndarray

    def at(self, *x: float, hold: tuple[tuple[bool, bool], ...] | None = None) -> float:
        """The value at ``x`` (one coordinate per axis), multilinear between the grid points; beyond its low (high)
        end, axis k holds its end value where ``hold[k][0]`` (``hold[k][1]``), else extrapolates its end interval
        (default: every axis holds at both ends)."""
        hold = hold if hold is not None else ((True, True),) * len(self.axes)
        corners: list[tuple[int, float]] = []
        for axis, xk, hk in zip(self.axes, x, hold, strict=True):
            a = np.asarray(axis)
            if len(a) == 1:
                corners.append((0, 0.0))
                continue
            i = int(np.clip(np.searchsorted(a, xk) - 1, 0, len(a) - 2))
            t = (xk - a[i]) / (a[i + 1] - a[i])
            t = max(t, 0.0) if hk[0] else t
            corners.append((i, min(t, 1.0) if hk[1] else float(t)))
        total = 0.0
        for mask in range(2 ** len(corners)):
            weight, index = 1.0, []
            for k, (i, t) in enumerate(corners):
                upper = (mask >> k) & 1
                if len(self.axes[k]) == 1:
                    if upper:
                        weight = 0.0
                    index.append(0)
                    continue
                weight *= t if upper else 1.0 - t
                index.append(i + upper)
            if weight != 0.0:
                total += weight * float(self.values[tuple(index)])
        return total


@cache
def grid(name: str) -> Grid:
    """The chart of file ``name``.csv: after its ``#`` header lines, a header row and one row per grid point, the
    inputs first and the value last, covering every combination of the inputs' tabulated values."""
    lines = [ln for ln in (CHARTS / f"{name}.csv").read_text().splitlines() if ln and not ln.startswith("#")]
    names = tuple(lines[0].split(","))
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    axes = tuple(tuple(sorted(set(rows[:, k].tolist()))) for k in range(len(names) - 1))
    values = np.full(tuple(len(a) for a in axes), np.nan)
    for row in rows:
        values[tuple(axes[k].index(row[k]) for k in range(len(axes)))] = row[-1]
    if np.isnan(values).any():
        raise ValueError(f"chart {name}: not a full grid")
    return Grid(axes, names[:-1], values)


@cache
def columns(name: str) -> dict[str, tuple[float, ...]]:
    """The columns of file ``name``.csv by their header names (a table of several curves on one abscissa)."""
    lines = [ln for ln in (CHARTS / f"{name}.csv").read_text().splitlines() if ln and not ln.startswith("#")]
    names = lines[0].split(",")
    rows = [[float(v) for v in ln.split(",")] for ln in lines[1:]]
    return {n: tuple(r[k] for r in rows) for k, n in enumerate(names)}

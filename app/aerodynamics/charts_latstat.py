"""DATCOM charts as tables (``app/aerodynamics/charts/*.csv``, each transcribed from the DATA statements of Digital
DATCOM's source with the routine and lines in its header), read into a grid and looked up the way the program's
table routines do (TLINEX, TLIN3X: linear between points; off the table, per axis and side, held at the end value,
continued along the last two points, or along the parabola through the last three, as each call's flags say).

Pure Python and numpy.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

CHARTS = Path(__file__).with_name("charts")

CLAMP, LINEAR, QUADRATIC = 0, 1, 2  # what a lookup does beyond a table's end (DATCOM's extrapolation flags)


@dataclass(frozen=True)
class Chart:
    """A chart on a full grid: ``axes`` slowest first as the file lists them, ``values`` of that shape."""

    name: str
    columns: tuple[str, ...]
    axes: tuple[tuple[float, ...], ...]
    values: np.ndarray

    def __call__(self, *x: float, below: tuple[int, ...] | None = None, above: tuple[int, ...] | None = None) -> float:
        """The chart at ``x`` (one value per axis, in the file's order); ``below``/``above`` the extrapolation of
        each axis before its first and after its last point (as the file lists them; CLAMP by default)."""
        n = len(self.axes)
        if len(x) != n:
            raise ValueError(f"{self.name}: {n} arguments expected, got {len(x)}")
        lo = below or (CLAMP,) * n
        hi = above or (CLAMP,) * n
        weights = [_weights(a, float(v), lo[k], hi[k]) for k, (a, v) in enumerate(zip(self.axes, x, strict=True))]
        total = 0.0
        for combo in itertools.product(*weights):
            w = 1.0
            for _, wk in combo:
                w *= wk
            total += w * float(self.values[tuple(i for i, _ in combo)])
        return total


def _weights(axis: tuple[float, ...], x: float, below: int, above: int) -> list[tuple[int, float]]:
    """The points of ``axis`` and their weights at ``x``: linear inside; beyond an end per its mode."""
    n = len(axis)
    if n == 1:
        return [(0, 1.0)]
    ascending = axis[-1] > axis[0]
    before = x < axis[0] if ascending else x > axis[0]
    after = x > axis[-1] if ascending else x < axis[-1]
    if before or after:
        mode = below if before else above
        ends = [0, 1, 2] if before else [n - 1, n - 2, n - 3]
        if mode == CLAMP:
            return [(ends[0], 1.0)]
        pts = ends[: 3 if mode == QUADRATIC and n >= 3 else 2]
        return [(i, _lagrange(axis, pts, i, x)) for i in pts]
    for k in range(n - 1):
        a, b = axis[k], axis[k + 1]
        if min(a, b) <= x <= max(a, b):
            t = (x - a) / (b - a)
            return [(k, 1.0 - t), (k + 1, t)]
    raise ValueError(f"{x} not on {axis}")  # pragma: no cover - the cases above are exhaustive


def _lagrange(axis: tuple[float, ...], pts: list[int], i: int, x: float) -> float:
    w = 1.0
    for j in pts:
        if j != i:
            w *= (x - axis[j]) / (axis[i] - axis[j])
    return w


@functools.cache
def chart(name: str) -> Chart:
    """The chart in ``charts/<name>.csv`` (comment lines ``#``, one header line, then one row per grid point with
    the last axis varying fastest)."""
    path = CHARTS / f"{name}.csv"
    rows = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    columns = tuple(rows[0].split(","))
    data = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    axes = tuple(tuple(dict.fromkeys(float(v) for v in data[:, k])) for k in range(len(columns) - 1))
    shape = tuple(len(a) for a in axes)
    if int(np.prod(shape)) != data.shape[0]:
        raise ValueError(f"{name}: not a full grid")
    return Chart(name, columns, axes, data[:, -1].reshape(shape))

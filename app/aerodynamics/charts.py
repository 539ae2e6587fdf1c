"""DATCOM charts as tables (``app/aerodynamics/charts/*.csv``), read once and looked up as Digital DATCOM's table
routines do (docs/estimation.md, "Charts").

Each file is one figure of the USAF DATCOM, transcribed from the ``DATA`` statements of the public-domain Digital
DATCOM source (PDAS edition, ``lkampoli/DATCOM`` ``DIGITAL/datcom.f`` @52d19e9): ``#`` header lines name the
routine, the source lines and the figure; then one line of column names, the arguments first and the value last;
then one row per tabulated point. A chart's points need not form a full grid: a figure is a family of curves, each
curve (the rows sharing the leading arguments) with its own abscissae, as the program's tables are; the rows may
list a grid's first argument fastest or its last.

A lookup is linear between points along each argument, curve by curve from the last argument to the first (on a
full grid this is multilinear interpolation), as DATCOM's TLINEX/TLIN3X do. Beyond a curve's ends each argument,
per side, is held at the end value (``CLAMP``, the default), continued along the last two points (``LINEAR``) or
along the parabola through the last three (``QUADRATIC``), as each of the program's calls asks.

Pure Python and the standard library: frozen dataclasses in and out.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass
from pathlib import Path

CHARTS = Path(__file__).resolve().parent / "charts"

CLAMP, LINEAR, QUADRATIC = 0, 1, 2  # what a lookup does beyond a curve's end (DATCOM's extrapolation flags)


@dataclass(frozen=True)
class _Node:
    """The curves under one set of leading arguments: ``keys`` the next argument's tabulated values (in the
    file's order, ascending or descending), ``children`` the sub-family at each (a float at the last argument)."""

    keys: tuple[float, ...]
    children: tuple[_Node | float, ...]


@dataclass(frozen=True)
class Chart:
    """One DATCOM figure: its ``name`` (the file's), ``columns`` (arguments, then the value) and ``rows``."""

    name: str
    columns: tuple[str, ...]
    rows: tuple[tuple[float, ...], ...]
    tree: _Node

    @property
    def arguments(self) -> int:
        return len(self.columns) - 1

    def __call__(self, *x: float, below: tuple[int, ...] | None = None, above: tuple[int, ...] | None = None) -> float:
        """The chart at ``x`` (one value per argument, in the file's column order); ``below``/``above`` the
        extrapolation of each argument before its first and after its last point (``CLAMP`` by default)."""
        n = self.arguments
        if len(x) != n:
            raise ValueError(f"{self.name}: {n} arguments expected, got {len(x)}")
        lo = below or (CLAMP,) * n
        hi = above or (CLAMP,) * n
        if len(lo) != n or len(hi) != n:
            raise ValueError(f"{self.name}: one extrapolation flag per argument ({n})")
        return _look(self.tree, tuple(float(v) for v in x), lo, hi, 0)


def _look(node: _Node, x: tuple[float, ...], below: tuple[int, ...], above: tuple[int, ...], k: int) -> float:
    total = 0.0
    for i, w in _weights(node.keys, x[k], below[k], above[k]):
        child = node.children[i]
        total += w * (child if isinstance(child, float) else _look(child, x, below, above, k + 1))
    return total


def _weights(axis: tuple[float, ...], x: float, below: int, above: int) -> list[tuple[int, float]]:
    """The points of ``axis`` and their weights at ``x``: linear inside; beyond an end as its flag says."""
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


def _tree(rows: tuple[tuple[float, ...], ...], k: int, name: str) -> _Node:
    """The family of curves of ``rows`` from argument ``k`` on: the rows grouped by argument ``k`` in the order its
    values first appear (so a grid may list either its first or its last argument fastest), each group's rows in
    the file's order."""
    last = len(rows[0]) - 2
    groups: dict[float, list[tuple[float, ...]]] = {}
    for r in rows:
        groups.setdefault(r[k], []).append(r)
    keys = list(groups)
    if len(keys) > 1 and any((b > a) != (keys[1] > keys[0]) for a, b in itertools.pairwise(keys)):
        raise ValueError(f"{name}: argument {k} is not monotonic: {keys}")
    if k == last:
        if any(len(g) != 1 for g in groups.values()):
            raise ValueError(f"{name}: a point is given twice")
        return _Node(tuple(keys), tuple(g[0][-1] for g in groups.values()))
    return _Node(tuple(keys), tuple(_tree(tuple(g), k + 1, name) for g in groups.values()))


def read_chart(path: Path) -> Chart:
    """The chart in the file ``path`` (the format above)."""
    lines = [s for s in path.read_text().splitlines() if s.strip() and not s.startswith("#")]
    if len(lines) < 2:
        raise ValueError(f"{path.stem}: no rows")
    columns = tuple(c.strip() for c in lines[0].split(","))
    rows = tuple(tuple(float(v) for v in s.split(",")) for s in lines[1:])
    if len(columns) < 2 or any(len(r) != len(columns) for r in rows):
        raise ValueError(f"{path.stem}: every row needs one value per column {columns}")
    return Chart(path.stem, columns, rows, _tree(rows, 0, path.stem))


@functools.cache
def chart(name: str) -> Chart:
    """The chart in ``charts/<name>.csv``, read once."""
    return read_chart(CHARTS / f"{name}.csv")


@functools.cache
def columns(name: str) -> dict[str, tuple[float, ...]]:
    """The columns by name of ``charts/<name>.csv`` when it is a table of several curves on one abscissa (each
    column after the first a curve's values), as some figures' scales are."""
    lines = [s for s in (CHARTS / f"{name}.csv").read_text().splitlines() if s.strip() and not s.startswith("#")]
    names = [c.strip() for c in lines[0].split(",")]
    rows = [[float(v) for v in s.split(",")] for s in lines[1:]]
    return {n: tuple(r[k] for r in rows) for k, n in enumerate(names)}

"""Linear interpolation of stored derivative values in every indexed dimension, never silent extrapolation.

Stored data are tables by breakpoint, not always full grids (DATCOM and AEDC missile sensitivity tabulate α per Mach),
so interpolation is nested one-dimensional linear interpolation: the outer dimensions (Mach, β, offsets)
are bracketed by their stored breakpoints and the inner table (α) is interpolated inside each bracket.
On a full rectilinear grid this is exactly multilinear interpolation. Weights are kept so the answer
lists every stored point used and propagates the stated uncertainties (independent, first order).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import Any, cast

DIMENSIONS = ("mach", "beta_deg", "offset_x", "offset_y", "offset_z", "alpha_deg")  # outermost first


@dataclass(frozen=True)
class Point:
    """One stored value at its coordinates (``None`` offsets for a single vehicle); ``ref`` is caller data."""

    coords: tuple[float | None, ...]  # in DIMENSIONS order
    value: float
    uncertainty: float | None = None
    ref: object = None


@dataclass(frozen=True)
class Interpolated:
    value: float
    uncertainty: float | None
    used: tuple[tuple[Point, float], ...]  # (point, weight); weights sum to 1
    extrapolated: tuple[str, ...]


class OutOfRange(ValueError):
    def __init__(self, dimension: str, requested: float | None, covered: tuple[float | None, float | None]) -> None:
        lo, hi = covered
        super().__init__(f"{dimension} = {requested} is outside the stored data ({lo} to {hi})")
        self.dimension = dimension
        self.requested = requested
        self.covered = covered


def _key(v: float | None) -> float | None:
    return None if v is None else round(v, 9)


Keyed = tuple[tuple[float | None, ...], Point]  # coordinates rounded to 1e-9 once, and the point


def _bracket(keys: Collection[float | None], x: float | None, dim: str, nearest: bool,
             extrapolated: set[str], kx: float | None = None) -> list[tuple[float | None, float]]:
    """The stored breakpoints of one dimension that an interpolation at ``x`` uses, with their weights: the one
    equal to ``x``, the two around it, or (``nearest``, outside the data) the closest end. ``kx`` is ``_key(x)``
    when the caller has it (it brackets many groups at one ``x``)."""
    if kx is None:
        kx = _key(x)
    if kx in keys:
        return [(kx, 1.0)]
    if x is None or None in keys:
        raise OutOfRange(dim, x, (None, None))
    xs = sorted(cast("Collection[float]", keys))  # no None among them here
    lo, hi = xs[0], xs[-1]
    if x < lo or x > hi:
        if not nearest:
            raise OutOfRange(dim, x, (lo, hi))
        extrapolated.add(dim)
        return [(lo if x < lo else hi, 1.0)]
    i = bisect.bisect_left(xs, x)
    left, right = xs[i - 1], xs[i]
    t = (x - left) / (right - left)
    return [(left, 1.0 - t), (right, t)]


def _interp(points: Sequence[Keyed], target: Sequence[float | None], keyed_target: Sequence[float | None], level: int,
            nearest: bool, extrapolated: set[str]) -> list[tuple[Point, float]]:
    if level == len(DIMENSIONS):
        # several stored variants at one coordinate (k, amplitude, Reynolds): equal weights
        w = 1.0 / len(points)
        return [(p, w) for _, p in points]
    groups: dict[float | None, list[Keyed]] = {}
    for kp in points:  # breakpoints of this dimension (stored values, compared to 1e-9)
        groups.setdefault(kp[0][level], []).append(kp)
    out: list[tuple[Point, float]] = []
    for bv, bw in _bracket(groups.keys(), target[level], DIMENSIONS[level], nearest, extrapolated,
                           keyed_target[level]):
        if level + 1 == len(DIMENSIONS) and len(groups[bv]) == 1:
            out.append((groups[bv][0][1], bw))
            continue
        for p, w in _interp(groups[bv], target, keyed_target, level + 1, nearest, extrapolated):
            out.append((p, w * bw))
    return out


GridIndex = dict[float | None, Any]  # nested by dimension: breakpoint → sub-index; the innermost holds the ids


def grid_index(coords: Sequence[Sequence[float | None]], ids: Sequence[int]) -> GridIndex:
    """Stored coordinates (each the leading dimensions of DIMENSIONS, all of one length) nested by dimension, for
    ``bracketing``: build once, bracket many times."""
    root: GridIndex = {}
    for c, i in zip(coords, ids, strict=True):
        node = root
        for v in c[:-1]:
            node = node.setdefault(_key(v), {})
        node.setdefault(_key(c[-1]), []).append(i)
    return root


def bracketing(index: GridIndex, target: Sequence[float | None], nearest: bool = False) -> list[int]:
    """Which stored coordinates an interpolation at ``target`` uses: the ids, from a ``grid_index`` of them, whose
    leading dimensions (DIMENSIONS order, as many as ``target`` gives) the nested brackets pick, by the same rule as
    ``interpolate``. A store reads only these before interpolating in the remaining dimensions. Raises
    OutOfRange as ``interpolate`` would (unless ``nearest``)."""
    def pick(node: Any, level: int) -> list[int]:
        if level == len(target):
            return list(node)
        return [i for bv, _ in _bracket(node.keys(), target[level], DIMENSIONS[level], nearest, set())
                for i in pick(node[bv], level + 1)]

    if not index:
        raise OutOfRange(DIMENSIONS[0], target[0], (None, None))
    return sorted(pick(index, 0))


def keyed(points: Sequence[Point]) -> list[Keyed]:
    """The points with their coordinates rounded once, for ``interpolate_keyed`` (a table interpolated many times)."""
    return [(tuple(map(_key, p.coords)), p) for p in points]


def interpolate(points: Sequence[Point], target: Sequence[float | None], nearest: bool = False) -> Interpolated:
    """Value at ``target`` (DIMENSIONS order). Raises OutOfRange naming the dimension and covered range,
    unless ``nearest`` clamps to the closest stored breakpoint (reported in ``extrapolated``)."""
    return interpolate_keyed(keyed(points), target, nearest)


def interpolate_keyed(keyed: Sequence[Keyed], target: Sequence[float | None], nearest: bool = False) -> Interpolated:
    """``interpolate`` of points already ``keyed``: the same answer, without rounding their coordinates again."""
    if not keyed:
        raise OutOfRange(DIMENSIONS[0], target[0], (None, None))
    extrapolated: set[str] = set()
    keyed_target = tuple(map(_key, target))
    used = [(p, w) for p, w in _interp(keyed, target, keyed_target, 0, nearest, extrapolated) if w > 0.0]
    value = math.fsum(p.value * w for p, w in used)
    if all(p.uncertainty is not None for p, _ in used):
        unc: float | None = math.sqrt(math.fsum((w * (p.uncertainty or 0.0)) ** 2 for p, w in used))
    else:
        unc = None
    return Interpolated(value, unc, tuple(used), tuple(d for d in DIMENSIONS if d in extrapolated))

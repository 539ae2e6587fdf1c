"""Nearest-root matching of a root locus's adjacent steps (app/dynamics/locus.py): where it is a permutation and
every root moves by less than a third of the gap to its nearest neighbour it is the optimal assignment, found
without a solver; vectorised over the steps of a sweep."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

CArray = NDArray[np.complex128]


def unambiguous(prev: CArray, nxt: CArray) -> tuple[NDArray[np.bool_], NDArray[np.int64]]:
    """Vectorised over steps: where nearest-root matching is a permutation and every root moves by less than a
    third of the gap to its nearest neighbour, that permutation is the assignment (no solver needed)."""
    dist = np.abs(prev[:, :, None] - nxt[:, None, :])  # (m, 8, 8)
    return matching(dist, nearest_gap(prev))


def nearest_gap(roots: CArray) -> NDArray[np.float64]:
    """Per step and root, the distance to its nearest other root at that step."""
    gaps = np.abs(roots[:, :, None] - roots[:, None, :])
    gaps[:, np.arange(roots.shape[1]), np.arange(roots.shape[1])] = np.inf
    return np.asarray(gaps.min(axis=2), dtype=np.float64)


def matching(dist: NDArray[np.float64], gap: NDArray[np.float64]) -> tuple[NDArray[np.bool_], NDArray[np.int64]]:
    """``unambiguous`` from the distances [step, root before, root after] and the gaps of the roots before."""
    perm = dist.argmin(axis=2)
    disp = np.take_along_axis(dist, perm[:, :, None], axis=2)[:, :, 0]
    ok = (np.sort(perm, axis=1) == np.arange(dist.shape[1])).all(axis=1) & (disp < gap / 3).all(axis=1)
    return ok, perm


@dataclass(frozen=True, eq=False)
class Adjacent:
    """``unambiguous`` of every pair of adjacent steps of a sweep, both ways (step k to k + 1 in ``forward``, k + 1
    to k in ``backward``, at index k), from one distance tensor: |a − b| = |b − a| exactly, so each equals what
    ``unambiguous`` gives for that pair and direction."""

    forward: tuple[NDArray[np.bool_], NDArray[np.int64]]
    backward: tuple[NDArray[np.bool_], NDArray[np.int64]]

    @classmethod
    def of(cls, raw: CArray) -> Adjacent:
        dist = np.abs(raw[:-1, :, None] - raw[1:, None, :])  # [k, i, j] = |λ_i(k) − λ_j(k + 1)|
        gap = nearest_gap(raw)
        return cls(matching(dist, gap[:-1]), matching(dist.transpose(0, 2, 1), gap[1:]))

"""Models as exact affine functions of their derivatives: E(d) = E0 + Σ dᵢ·Eᵢ, F(d) = F0 + Σ dᵢ·Fᵢ.

Every aerodynamic derivative enters the coefficient matrix D linearly and E, F, G are linear in D (docs/conventions.md,
Linear model), so two builds per derivative give its exact direction; sweeps and Monte-Carlo samples are then
batched linear algebra instead of thousands of rebuilds. Tests rebuild the model at sampled values and
compare, so the affine claim is checked, not assumed.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from app.dynamics.model import LinearModel

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class AffineFamily:
    """Nominal matrices and one direction per derivative (per unit [1/rad] change of that derivative)."""

    names: tuple[str, ...]
    nominal: Array  # nominal values of the derivatives, same order as names
    E: Array  # (8, 8) nominal
    F: Array
    G: Array
    dE: Array  # (k, 8, 8)
    dF: Array
    dG: Array

    def index(self, name: str) -> int:
        return self.names.index(name)

    def matrices(self, deltas: Array) -> tuple[Array, Array]:
        """Batched A and B for changes ``deltas`` (n, k) of the derivatives from nominal."""
        E = self.E[None] + np.einsum("nk,kij->nij", deltas, self.dE)
        F = self.F[None] + np.einsum("nk,kij->nij", deltas, self.dF)
        G = self.G[None] + np.einsum("nk,kij->nij", deltas, self.dG)
        return np.linalg.solve(E, F), np.linalg.solve(E, G)

    def sweep(self, name: str, values: Array) -> Array:
        """Batched state matrices with derivative ``name`` set to each of ``values`` (others nominal)."""
        k = self.index(name)
        deltas = np.zeros((len(values), len(self.names)))
        deltas[:, k] = np.asarray(values, dtype=float) - self.nominal[k]
        return np.asarray(self.matrices(deltas)[0], dtype=np.float64)

    def dA(self, A: Array) -> Array:
        """∂A/∂dᵢ = E⁻¹(∂F/∂dᵢ − ∂E/∂dᵢ·A) for every derivative, at the nominal point: (k, 8, 8)."""
        return np.asarray(np.linalg.solve(self.E[None], self.dF - self.dE @ A[None]), dtype=np.float64)


def affine_family(rebuild: Callable[[Mapping[str, float]], LinearModel], nominal: Mapping[str, float],
                  names: Sequence[str]) -> AffineFamily:
    """Directions of E, F, G per derivative from unit-step rebuilds (exact: the model is affine in each)."""
    base = rebuild(dict(nominal))
    dE, dF, dG = [], [], []
    for name in names:
        step = dict(nominal)
        step[name] = nominal.get(name, 0.0) + 1.0
        m = rebuild(step)
        dE.append(m.E - base.E)
        dF.append(m.F - base.F)
        dG.append(m.G - base.G)
    k = len(names)
    return AffineFamily(
        names=tuple(names), nominal=np.array([nominal.get(n, 0.0) for n in names], dtype=float),
        E=base.E, F=base.F, G=base.G,
        dE=np.array(dE).reshape(k, 8, 8), dF=np.array(dF).reshape(k, 8, 8), dG=np.array(dG).reshape(k, 8, 3),
    )

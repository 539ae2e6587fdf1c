"""The answer of an estimate (docs/estimation.md, "What is estimated"): a frozen dataclass of the derivatives per
Mach and α with the DATCOM sections each came from, the build-up's intermediate quantities and every default and
approximation used."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Estimate:
    """The estimated derivatives [1/rad] at each Mach and each α of ``alphas_deg`` (``values[name][i][j]`` at
    ``machs[i]``, ``alphas_deg[j]``; the longitudinal ones and C_lp are constant over the linear α range, the
    lateral ones vary with it), the DATCOM sections each came from, the intermediate quantities the handbook's
    build-up prints (``parts``, per Mach), and every default and approximation used (``notes``)."""

    configuration: str
    machs: tuple[float, ...]
    alphas_deg: tuple[float, ...]
    values: Mapping[str, tuple[tuple[float, ...], ...]]
    sections: Mapping[str, tuple[str, ...]]
    parts: Mapping[str, tuple[float, ...]]
    s_ref: float  # [m²] the reference area the coefficients are referred to
    b_ref: float  # [m] lateral reference length
    c_ref: float  # [m] longitudinal reference length
    moment_centre: tuple[float, float]  # (x, z) [m] of XCG, ZCG in the deck's axes (x aft from the nose, z up)
    notes: tuple[str, ...] = field(default=())

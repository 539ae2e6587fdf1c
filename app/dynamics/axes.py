"""Body ↔ stability axis transforms of a derivative set (docs/conventions.md, Non-dimensional derivatives; Etkin & Reid ch. 4).

Stability axes are body axes rotated by the reference angle of attack α0 about y. Rolling and yawing
moments rotate together, and so do the roll and yaw rates they are differentiated by:
``(l, n)_s = T (l, n)_b`` and ``(p, r)_s = T (p, r)_b`` with ``T = [[cos α0, sin α0], [-sin α0, cos α0]]``.
A derivative matrix D (rows: coefficients, columns: variables) therefore transforms as
``D_s = T_rows · D_b · T_colsᵀ``. Lift and drag are wind-axis quantities and side force lies along y,
which both systems share, so only the (Cl, Cn) rows and the (p, r) columns change. C_l and C_n share
the reference length b and p̂, r̂ share b/2V, so no length ratio enters.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from typing import Literal, get_args

#: The two axis systems a derivative can be given in (docs/conventions.md); the one spelling of the concept.
AxisSystem = Literal["body", "stability"]
AXIS_SYSTEMS: tuple[AxisSystem, ...] = get_args(AxisSystem)

COEFFICIENTS = ("CL", "CD", "CX", "CZ", "CN", "CA", "CY", "Cl", "Cm", "Cn")
VARIABLES = ("u", "mach", "alpha", "beta", "p", "q", "r", "alphadot", "betadot", "qdot", "de", "da", "dr")
_ROW_PAIR = ("Cl", "Cn")
_COL_PAIR = ("p", "r")


@functools.lru_cache(maxsize=4096)  # pure, and called for every name of every model build
def split_name(name: str) -> tuple[str, str | None]:
    """``"Cl_p"`` → ``("Cl", "p")``, ``"CL"`` → ``("CL", None)``; raise ValueError for anything else."""
    coef, sep, var = name.partition("_")
    if coef not in COEFFICIENTS or (sep and var not in VARIABLES):
        raise ValueError(f"not a plain derivative or coefficient name: {name!r}")
    return coef, (var if sep else None)


def join_name(coef: str, var: str | None) -> str:
    return coef if var is None else f"{coef}_{var}"


Plan = tuple[tuple[str, bool, tuple[tuple[str, float], ...]], ...]  # (target, is an input name, (source, weight)…)


@functools.lru_cache(maxsize=1024)
def _plan(names: tuple[str, ...], alpha0: float, sign: float) -> Plan:
    """Which inputs make up each output of the rotation, with their weights (depends only on the names and α0,
    so the 30-odd model rebuilds of a sensitivity table or a family share one)."""
    c, s = math.cos(alpha0), sign * math.sin(alpha0)
    rot = {(_ROW_PAIR[0], _ROW_PAIR[0]): c, (_ROW_PAIR[0], _ROW_PAIR[1]): s,
           (_ROW_PAIR[1], _ROW_PAIR[0]): -s, (_ROW_PAIR[1], _ROW_PAIR[1]): c}
    crot = {(_COL_PAIR[0], _COL_PAIR[0]): c, (_COL_PAIR[0], _COL_PAIR[1]): s,
            (_COL_PAIR[1], _COL_PAIR[0]): -s, (_COL_PAIR[1], _COL_PAIR[1]): c}
    parsed = {split_name(k): k for k in names}

    def row_weights(coef: str) -> list[tuple[str, float]]:
        if coef in _ROW_PAIR:
            return [(src, rot[(coef, src)]) for src in _ROW_PAIR]
        return [(coef, 1.0)]

    def col_weights(var: str | None) -> list[tuple[str | None, float]]:
        if var in _COL_PAIR:
            return [(src, crot[(var, src)]) for src in _COL_PAIR]
        return [(var, 1.0)]

    targets: set[tuple[str, str | None]] = set()
    for coef, var in parsed:
        for rc in (_ROW_PAIR if coef in _ROW_PAIR else (coef,)):
            for cv in (_COL_PAIR if var in _COL_PAIR else (var,)):
                targets.add((rc, cv))
    plan = []
    for coef, var in sorted(targets, key=lambda t: (t[0], t[1] or "")):
        terms = tuple((parsed[(rsrc, csrc)], rw * cw) for rsrc, rw in row_weights(coef) for csrc, cw in col_weights(var)
                      if (rsrc, csrc) in parsed)
        plan.append((join_name(coef, var), (coef, var) in parsed, terms))
    return tuple(plan)


def _rotate(values: Mapping[str, float], alpha0: float, sign: float) -> dict[str, float]:
    """Apply ``T`` (sign=+1, body→stability) or ``Tᵀ`` (sign=-1, stability→body) to rows and columns."""
    out: dict[str, float] = {}
    for target, given, terms in _plan(tuple(sorted(values)), float(alpha0), sign):
        total = 0.0
        for src, w in terms:
            total += w * float(values[src])
        if given or total != 0.0:
            out[target] = total
    return out


def body_to_stability(values: Mapping[str, float], alpha0_rad: float) -> dict[str, float]:
    """Derivatives and coefficients given in body axes, expressed in stability axes at α0 [rad]."""
    return _rotate(values, alpha0_rad, +1.0)


def stability_to_body(values: Mapping[str, float], alpha0_rad: float) -> dict[str, float]:
    """Derivatives and coefficients given in stability axes, expressed in body axes at α0 [rad]."""
    return _rotate(values, alpha0_rad, -1.0)

"""Where the horizontal tail meets the vertical tail (docs/estimation.md, "The lateral derivatives"): at the fin's
root, its tip, across it (a cruciform tail) or apart from it, the geometry behind DATCOM 5.3.1.1's end-plate effect
of the horizontal tail on the vertical tail (z_H/b_v of its charts of A_v(HB)/A_v(B) and K_H, which
``app.aerodynamics.lateral_static.fin_slope`` reads), for the lateral build-up's notes.

Lengths [m].
"""

from __future__ import annotations

from dataclasses import replace

from app.aerodynamics.planform import Panel

SNAP = 0.03  # a horizontal tail within this fraction of the fin's span of its root or tip is taken as there


def junction(fin: Panel, tail: Panel | None, up: bool = True) -> tuple[Panel | None, float | None, str]:
    """Where the horizontal tail meets the fin: the tail (moved onto the fin's root or tip plane when it lies
    within SNAP of it), the fraction of the fin's span where its plane cuts the fin (None at the root or tip or
    clear of it), and a word for the notes: "root", "tip", "cruciform", "apart" or "none"."""
    if tail is None:
        return None, None, "none"
    direction = 1.0 if up else -1.0
    t = (tail.z - fin.z) * direction / fin.semispan
    if abs(t) <= SNAP:
        return replace(tail, z=fin.z), None, "root"
    if abs(t - 1.0) <= SNAP:
        return replace(tail, z=fin.z + direction * fin.semispan), None, "tip"
    if 0.0 < t < 1.0:
        return tail, t, "cruciform"
    return tail, None, "apart"

"""The vortex lattice (app/aerodynamics/vortex.py) against AVL 3.40 on flat wings: rectangular (A = 6), tapered
(A = 8, λ = 0.5) and 45°-swept (A = 4, λ = 0.5, at Mach 0 and 0.6). AVL's machine-readable ST files and the inputs
that produced them are in tests/aerodynamics/data/avl (README there); its numbers are read with the AVL reader.

Compared where the two models are the same lifting-surface theory: the lift and roll-damping derivatives, the
aerodynamic centre and the pitch damping (at AVL's own chordwise division), and the induced drag in the Trefftz
plane. Not compared: C_lβ/C_L, C_lr/C_L and C_nr/C_L², for which AVL adds the forces of the lateral stream on the
trailing legs over the chord, which DATCOM's charts leave out (docs/estimation.md, "The methods").
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from app.aerodynamics import vortex
from app.aerodynamics.planform import Panel
from app.formats import avl

DATA = Path(__file__).parent / "data" / "avl"
SWEPT = Panel(root_chord=1.0, tip_chord=0.5, semispan=1.5, semispan_exposed=1.5, sweep=math.radians(45.0),
              sweep_chord=0.0)
# name: the planform as the .avl file gives it, its Mach number, and Xref (the quarter-chord point of its MAC)
WINGS = {
    "rect6": (Panel(root_chord=1.0, tip_chord=1.0, semispan=3.0, semispan_exposed=3.0, sweep=0.0, sweep_chord=0.0),
              0.0, 0.25),
    "taper8": (Panel(root_chord=1.0, tip_chord=0.5, semispan=3.0, semispan_exposed=3.0, sweep=0.0, sweep_chord=0.0),
               0.0, 0.194444444444),
    "swept45": (SWEPT, 0.0, 0.861111111111),
    "swept45m06": (SWEPT, 0.6, 0.861111111111),
}


def _avl(name: str) -> dict[str, float]:
    parsed = avl.parse((DATA / name).read_text())
    return {e.name: e.value for e in parsed.entries} | {"mach": parsed.mach}


def _trefftz(name: str) -> tuple[float, float]:
    """(CLff, CDff): the Trefftz-plane lift and induced drag of an AVL machine-readable file."""
    line = next(s for s in (DATA / name).read_text().splitlines() if "| Trefftz Plane:" in s)
    cl, cd = (float(v) for v in line.split("|")[0].split()[:2])
    return cl, cd


@pytest.mark.parametrize("name", sorted(WINGS))
def test_lift_and_roll_damping_agree_with_avl(name: str) -> None:
    panel, mach, x_ref = WINGS[name]
    ref = _avl(f"{name}-a0.mrf")
    assert ref["mach"] == mach and ref["CL"] == pytest.approx(0.0, abs=1e-9)  # the files' own run case: α = 0
    ours = vortex.converged(panel, mach, x_ref)  # the estimate's own division (16 and 32 strips, 4 chordwise)
    assert ours.cl_alpha == pytest.approx(ref["CL_alpha"], rel=0.01)
    assert ours.cl_q == pytest.approx(ref["CL_q"], rel=0.01)
    assert ours.cl_p == pytest.approx(ref["Cl_p"], rel=0.01)


@pytest.mark.parametrize("name", sorted(WINGS))
def test_aerodynamic_centre_and_pitch_damping_agree_with_avl(name: str) -> None:
    """At AVL's own 8 chordwise panels: the pitching moment needs the chordwise division more than the lift does
    (4 panels put the rectangular wing's C_mq 6 % short of 8)."""
    panel, mach, x_ref = WINGS[name]
    ref = _avl(f"{name}-a0.mrf")
    ours = vortex.converged(panel, mach, x_ref, n_chord=8)
    assert -ours.cm_alpha / ours.cl_alpha == pytest.approx(-ref["Cm_alpha"] / ref["CL_alpha"], abs=0.002)  # [c̄]
    assert ours.cm_q == pytest.approx(ref["Cm_q"], rel=0.02)


@pytest.mark.parametrize("name", sorted(WINGS))
def test_induced_drag_agrees_with_avls_trefftz_plane(name: str) -> None:
    panel, mach, _ = WINGS[name]
    cl, cd = _trefftz(f"{name}-cl05.mrf")
    assert cl == pytest.approx(0.5, abs=0.01)  # the run case: CL = 0.5
    assert vortex.induced_drag(panel, mach).per_lift_squared == pytest.approx(cd / cl**2, rel=0.01)

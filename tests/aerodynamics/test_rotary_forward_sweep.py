"""7.1.3.3's yaw damping of a wing whose quarter chord is swept forward, beyond figure 7.1.3.3-6's last sweep (0°;
its sweeps run 60° down to it): SUBRYW reads the figure there along the parabola through its last three sweeps
(TLIP3X's flag 2 at the table's last point, datcom.f line 29905), against the program's DUMP DYN of the generated
wing-09 (tests/aerodynamics/data/datcom-runs/rotary/wing09_dyn.out, README there)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from app.aerodynamics.estimate import estimate
from app.configurations.deck import parse_deck
from tests.helpers.datcom_accuracy import _reynolds

RUNS = Path(__file__).parent / "data" / "datcom-runs"
_DYN = re.compile(r"DYN\(\s*(\d+)\)=\s*(-?[\d.]+E[+-]\d+)")


def test_a_forward_swept_wings_yaw_damping_per_lift_squared_is_datcoms() -> None:
    """wing-09 (Λ_c/4 = −6.07°, A = 2.65, x̄ = 0.215): C_nr/C_L² DYN(182) = 0.01501 (held at 0°, the figure gives
    −0.0049) and C_nr/C_D0 DYN(183) = −0.4078 at both Mach numbers to 0.1 %."""
    text = (RUNS / "rotary" / "wing09_dyn.out").read_text()
    printed = [float(v) for i, v in _DYN.findall(text) if i == "182"]
    per_cd0 = [float(v) for i, v in _DYN.findall(text) if i == "183"]
    case = parse_deck((RUNS / "wing" / "wing-09.inp").read_text()).cases[0]
    machs = (0.52, 0.56)
    e = estimate(case.namelists, case.dim, machs=machs, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=_reynolds(case, machs))
    assert len(printed) == 2
    for ours, theirs in zip(e.parts["Cnr/CL2_wing"], printed, strict=True):
        assert ours == pytest.approx(theirs, rel=1e-3)
    for ours, theirs in zip(e.parts["Cnr/CD0_wing"], per_cd0, strict=True):
        assert ours == pytest.approx(theirs, rel=1e-3)

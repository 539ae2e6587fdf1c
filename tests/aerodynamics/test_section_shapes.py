"""The NACA sections as Digital DATCOM draws them (app.aerodynamics.section_shapes): the modified four-digit 0012-25
against the section the program printed for the B-737 (tests/formats/data/real/datcom/B-737.out, its PART print of
the WING SECTION DEFINITION), the designations read and not read, and the two-part thickness form the modified
four-digit and six-series sections share against its defining conditions."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics.section_shapes import (
    MODIFIED_FOUR_DIGIT_PATTERN,
    MODIFIED_FOUR_DIGIT_SLOPE,
    STATIONS,
    section_shape,
    two_part_thickness,
)
from app.aerodynamics.sections import thickness

B737 = Path(__file__).parents[1] / "formats" / "data" / "real" / "datcom" / "B-737.out"


def _printed_section() -> tuple[np.ndarray, np.ndarray, float]:
    """(x/c, half thickness, leading-edge radius) of the wing's section as DATCOM printed it."""
    text = B737.read_text()
    table = text.split("NACA 0012 - 25")[1].split("WING SECTION DEFINITION")[0]
    rows = [[float(v) for v in line.split()] for line in table.splitlines()
            if re.fullmatch(r"(\s+-?\d*\.\d+){7}\s*", line)]
    radius = re.search(r"LEADING EDGE RADIUS = +([\d.]+)", text)
    assert rows and radius
    x, t = (np.array(c) for c in zip(*[(r[4], r[6]) for r in rows], strict=True))
    return x, t / 2.0, float(radius.group(1))


def test_the_0012_25_as_datcom_draws_it() -> None:
    """Its half thickness at all of DATCOM's 60 stations to the printed digit (the ends closed, as the program sets
    them), its leading-edge radius 1.1019 (0.12 · 2/6)² = 0.00176 and its maximum thickness at half the chord."""
    x, half, radius = _printed_section()
    shape = section_shape("0012-25")
    assert shape is not None
    assert len(x) == 60 and x == pytest.approx(STATIONS)
    assert shape.half_thickness == pytest.approx(half, abs=6e-6)
    assert shape.le_radius == pytest.approx(radius, abs=5e-6)
    assert thickness("0012-25") == (0.12, 0.5)
    assert float(np.max(shape.half_thickness)) == pytest.approx(0.06)


def test_the_modified_sections_read_and_not_read() -> None:
    """A radius index of 6 is the plain four-digit section's radius 1.1019 t², the camber of 2410-63 its four-digit
    mean line's (2 % at 0.4 of the chord); a station X without a trailing-edge slope in Abbott and von Doenhoff's
    table (here 9) is not read, and a plain designation is not a modified one."""
    shape = section_shape("2410-63")
    assert shape is not None
    assert shape.le_radius == pytest.approx(1.1019 * 0.10 ** 2)
    assert float(np.max(shape.camber)) == pytest.approx(0.02) and STATIONS[int(np.argmax(shape.camber))] == 0.4
    assert thickness("2410-63") == (0.10, 0.3)
    assert section_shape("0012-29") is None and MODIFIED_FOUR_DIGIT_PATTERN.fullmatch("0012") is None
    assert set(MODIFIED_FOUR_DIGIT_SLOPE) == {2, 3, 4, 5, 6}


def test_the_two_part_form_meets_its_conditions() -> None:
    """t/2 at x_t with zero slope there, the two parts' curvatures equal, d₀ at the trailing edge, √(2ρ x) at the
    nose; and the six-series section drawn by the same form is t/2 at its thickest."""
    t, x_t, rho, d0, d1 = 0.12, 0.4, 0.0018, 0.0012, 0.19
    h = 1e-5
    x = np.array([x_t - 2 * h, x_t - h, x_t, x_t + h, x_t + 2 * h, 1.0, 1e-8])
    z = two_part_thickness(t, x_t, d0, d1, rho, x)
    assert z[2] == pytest.approx(t / 2.0, abs=1e-12)
    assert (z[3] - z[1]) / (2 * h) == pytest.approx(0.0, abs=1e-6)
    ahead, behind = (z[0] - 2 * z[1] + z[2]) / h ** 2, (z[2] - 2 * z[3] + z[4]) / h ** 2
    assert ahead == pytest.approx(behind, rel=1e-3)
    assert z[5] == pytest.approx(d0)
    assert z[6] == pytest.approx(np.sqrt(2.0 * rho) * 1e-4, rel=1e-3)
    shape = section_shape("65-415")
    assert shape is not None and float(np.max(shape.half_thickness)) == pytest.approx(0.075, abs=1e-4)

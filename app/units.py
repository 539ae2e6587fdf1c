"""The unit constants, defined once (in the manner of AeroSandbox's ``tools/units.py``): every length,
angle and unit-name table the code converts with comes from here. SI inside: multiply a value in the named
unit by its constant to get SI.
"""

from __future__ import annotations

import math
from typing import Literal, get_args

FT = 0.3048  # [m] international foot (exact)
INCH = 0.0254  # [m] (exact)
CM = 0.01  # [m]
MM = 0.001  # [m]
DEG = math.pi / 180.0  # [rad]
RAD_TO_DEG = 180.0 / math.pi  # [deg/rad]
SLUG = 14.59390294  # [kg] (lbf s²/ft)
G0 = 9.80665  # [m/s²] standard gravity (exact)

# length unit names as files and users write them → metres
LengthUnit = Literal["m", "ft", "in", "cm", "mm"]  # the names a request or a command may give
LENGTH_UNITS: dict[str, float] = dict(zip(get_args(LengthUnit), (1.0, FT, INCH, CM, MM), strict=True))

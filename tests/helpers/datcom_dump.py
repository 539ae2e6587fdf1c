"""The arrays a Digital DATCOM run printed with DUMP CASE (routine SUBLAT's STB, STBH and the configuration arrays):
the first value each element took in the print, by (array, index)."""

from __future__ import annotations

import functools
import re
from pathlib import Path

LATSTAT = Path(__file__).resolve().parents[1] / "aerodynamics" / "data" / "datcom-runs" / "latstat"


@functools.cache
def dump(name: str) -> dict[tuple[str, int], float]:
    """The first value each dumped array element took in ``latstat/<name>.out``."""
    text = (LATSTAT / f"{name}.out").read_text()
    out: dict[tuple[str, int], float] = {}
    for hit in re.finditer(r"\b(STBH|STB|BWHV|BWH|BW|VT|VF|HT|BODY|BD)\(\s*(\d+)\)=\s*(\S+)", text):
        out.setdefault((hit.group(1), int(hit.group(2))), float(hit.group(3)))
    return out

"""The geometry of each case of a Digital DATCOM print file, from its input echo (``THE FOLLOWING IS A LIST OF
ALL INPUT CARDS FOR THIS CASE``): two cases with the same cards and reference dimensions are one
configuration (docs/formats.md, Digital DATCOM output). Pure: the file's lines in, keys out."""

from __future__ import annotations

import re
from collections.abc import Sequence

# The namelists that define the vehicle's geometry in DATCOM's input echo (AFFDL-TR-79-3032 Vol. I, the input
# namelists):
# two cases with the same cards (and reference dimensions) are one configuration.
GEOMETRY_NAMELISTS = frozenset({"BODY", "WGPLNF", "WGSCHR", "HTPLNF", "HTSCHR", "VTPLNF", "VTSCHR", "VFPLNF",
                                "VFSCHR", "SYNTHS", "LARWB", "TVTPAN", "OPTINS", "PROPWR", "JETPWR", "GRNDEF"})

_NAMELIST = re.compile(r"\$\s*([A-Z]+)(.*?)\$", re.S)


def echoes(cc: Sequence[str], body: Sequence[str]) -> list[tuple[int, str]]:
    """(line index, geometry key) of every input echo ("THE FOLLOWING IS A LIST OF ALL INPUT CARDS FOR THIS
    CASE"), which DATCOM prints before the case's output. A case with ``SAVE`` hands its cards on to the next
    case, which then overrides only the namelists it gives again (AFFDL-TR-79-3032 Vol. I, the case-control cards)."""
    out: list[tuple[int, str]] = []
    kept: dict[str, str] = {}
    dim = "FT"
    for i in range(len(body)):
        if "LIST OF ALL INPUT CARDS FOR THIS CASE" not in body[i]:
            continue
        cards: list[str] = []
        j = i + 1
        while j < len(body) and cc[j] != "1" and "INPUT DIMENSIONS ARE" not in body[j]:
            cards.append(body[j])
            j += 1
            if cards[-1].strip() == "NEXT CASE":
                break
        text = "\n".join(cards)
        given: dict[str, str] = {}
        for m in _NAMELIST.finditer(text):
            if m.group(1) in GEOMETRY_NAMELISTS:
                given[m.group(1)] = given.get(m.group(1), "") + re.sub(r"\s+", "", m.group(2))
        words = [c.split()[:2] for c in cards if c.strip()]
        dim = next((w[1] for w in words if len(w) == 2 and w[0] == "DIM"), dim)
        merged = {**kept, **{k: f"{kept[k]}|{v}" if k in kept else v for k, v in given.items()}}
        out.append((i, f"DIM {dim}; " + "; ".join(f"{k}:{merged[k]}" for k in sorted(merged))))
        kept = merged if any(w[:1] == ["SAVE"] for w in words) else {}
    return out


ECHO_HEADER = "LIST OF ALL INPUT CARDS FOR THIS CASE"
# What every print file says before its first case: the banner and the input checking (CONERR).
_OUTPUT_MARK = re.compile(r"STABILITY AND CONTROL\s+DIGITAL DATCOM|CONERR - INPUT ERROR CHECKING")


def is_output(text: str) -> bool:
    """A Digital DATCOM print file (for006.dat) rather than an input deck: its banner, its input checking or an
    input echo."""
    head = text[:200_000]
    return ECHO_HEADER in head or _OUTPUT_MARK.search(head) is not None


def deck_from_output(text: str) -> str | None:
    """The input deck a Digital DATCOM print file (for006) was made from, as DATCOM prints it back under ``INPUT DATA
    CARDS`` before anything else: its cards, without the print file's carriage-control column, up to the first
    case's output; None when the file has no such echo. This is the whole deck as read (``SAVE`` and ``NEXT CASE``
    included), more faithful than the per-case listings (``echoes``), which leave out cards such as the Navion's
    ``$BODY ZL`` (docs/estimation.md, "The input deck")."""
    lines = text.splitlines()
    start = next((k for k, line in enumerate(lines) if "INPUT DATA CARDS" in line), None)
    if start is None:
        return None
    out = []
    for line in lines[start + 1:]:
        if line[:1] == "1" or "THE FOLLOWING IS A LIST OF ALL INPUT CARDS" in line or "ERROR" in line[:12]:
            break
        out.append(line[1:].rstrip())
    return "\n".join(out) + "\n"

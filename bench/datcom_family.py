"""A family of Digital DATCOM input decks generated from a seed and run through Digital DATCOM, kept as the
oracle of the estimate's accuracy (tests/aerodynamics/data/datcom-runs, read by tests/helpers/datcom_accuracy.py).

Five families, each of ``--per-family`` decks (default 24): a wing alone (straight-tapered, TYPE=1; cranked,
TYPE=3; double delta, TYPE=2), a body alone (axisymmetric, given by X and R or by X and S), a wing-body, a
wing-body-tail (horizontal and vertical tails sized by volume coefficients, sometimes a ventral fin) and a canard
(body, forward surface, main wing, sometimes a fin). Following the user's manual's example problem 4
(``ex4.inp``), DATCOM reads a canard configuration's forward surface as its "wing" ($WGPLNF, XW, NACA-W) and the
main wing aft of it as its "horizontal tail" ($HTPLNF, XH, NACA-H), the reference area and chord being the main
wing's. Sections are NACA 4-, 5- and 6-series cards, or sometimes a $WGSCHR that gives the thickness, the
leading-edge radius and the sharpness parameter, with a section lift-curve slope CLALPA or (half of them)
without one: DATCOM prints NaN for those (it needs CLALPA when no NACA card is given), so they are dropped.
Flight conditions: one to three Mach numbers of 0.1…0.6, each at its own altitude ($FLTCON LOOP=1, NALT=NMACH:
DATCOM's Reynolds number is the standard atmosphere's there), α schedules covering −2…8° (some to 16°).
``DAMP`` on most decks, ``PART`` on some, ``DUMP`` on a few.

Everything is drawn from ``random.Random(seed)`` in a fixed order, so the same seed gives the same decks. A deck
DATCOM rejects (no output, a print that stops before END OF JOB, an error message, or NaN/asterisks in a printed
table) is dropped, counted and its reason recorded in the manifest; drawing goes on until each family has its
number of kept decks.

Run: ``.venv/bin/python bench/datcom_family.py --out DIR [--seed N] [--per-family K]``. It needs Digital DATCOM
at /work/shared/digital-datcom/run-datcom (or ``--datcom``); without it, it says so and stops.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

VERSION = "4"
DEFAULT_DATCOM = Path("/work/shared/digital-datcom/run-datcom")
FAMILIES = ("wing", "body", "wing-body", "wing-body-tail", "canard")

NACA4 = ("0006", "0009", "0010", "0012", "0015", "1408", "2410", "2412", "2415", "4412", "4415")
NACA5 = ("23009", "23012", "23015", "23018", "43012", "22012", "24012")
NACA6 = ("63-012", "63-210", "64-010", "64-212", "64-415", "65-012", "65-210", "65-415", "642-415", "643-618",
         "631-012", "64A010", "65A006")
TAIL_NACA = ("0009", "0010", "0012", "63-009", "64-010", "65-010", "64A010")
ALPHAS = ((-2.0, 0.0, 2.0, 4.0, 6.0, 8.0),
          (-4.0, -2.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0),
          (-2.0, 0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0),
          (-2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0),
          (-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 8.0, 12.0, 16.0))


def num(v: float) -> str:
    """A real as DATCOM's namelist reader takes it: at most five significant digits, always a decimal point."""
    if abs(v) < 5e-6:
        return "0.0"
    s = f"{v:.5g}"
    if "e" in s:
        s = f"{v:.6f}".rstrip("0")
    return s if "." in s else s + ".0"


def namelist(name: str, items: list[tuple[str, object]]) -> str:
    """`` $NAME A=1.0, X(1)=…$`` wrapped at 72 columns (DATCOM reads 80)."""
    parts = []
    for key, value in items:
        if isinstance(value, bool):
            parts.append(f"{key}={'.TRUE.' if value else '.FALSE.'}")
        elif isinstance(value, (list, tuple)):
            parts.append(f"{key}(1)=" + ",".join(num(float(v)) for v in value))
        else:
            parts.append(f"{key}={num(float(value))}")  # type: ignore[arg-type]
    lines, line = [], f" ${name} "
    for i, p in enumerate(parts):
        tail = "$" if i == len(parts) - 1 else ","
        chunks = [p + tail]
        if len(p) > 60:  # a long array: break it after its commas
            pieces = (p + tail).split(",")
            chunks, cur = [], ""
            for j, piece in enumerate(pieces):
                piece = piece + ("," if j < len(pieces) - 1 else "")
                if len(cur) + len(piece) > 60:
                    chunks.append(cur)
                    cur = ""
                cur += piece
            chunks.append(cur)
        for c in chunks:
            if len(line) + len(c) > 72 and line.strip() not in (f"${name}", ""):
                lines.append(line.rstrip())
                line = "   "
            line += c
        line += " " if not line.endswith(" ") else ""
    lines.append(line.rstrip())
    return "\n".join(lines)


@dataclass
class Plan:
    """One straight-tapered (or two-panel) planform: the theoretical panel of DATCOM's $xxPLNF."""
    span: float            # b [ft], tip to tip (a fin: its height from the body axis)
    root: float            # CHRDR [ft]
    tip: float             # CHRDTP [ft]
    sweep: float           # SAVSI [deg] at chstat
    chstat: float
    dihedral: float = 0.0
    twist: float = 0.0
    kind: int = 1          # TYPE
    break_semi: float = 0.0   # SSPNOP [ft] (outboard panel's semi-span), TYPE 2/3
    break_chord: float = 0.0  # CHRDBP [ft]
    sweep_out: float = 0.0    # SAVSO [deg]
    dihedral_out: float = 0.0

    @property
    def area(self) -> float:
        s = self.span / 2
        if self.kind == 1:
            return s * (self.root + self.tip)
        inner = s - self.break_semi
        return inner * (self.root + self.break_chord) + self.break_semi * (self.break_chord + self.tip)

    @property
    def mac(self) -> float:
        lam = self.tip / self.root
        if self.kind == 1:
            return 2 / 3 * self.root * (1 + lam + lam * lam) / (1 + lam)
        s, so = self.span / 2, self.break_semi
        def part(c0: float, c1: float, w: float) -> tuple[float, float]:
            return w * (c0 + c1) / 2, w * (c0 * c0 + c0 * c1 + c1 * c1) / 3
        a1, m1 = part(self.root, self.break_chord, s - so)
        a2, m2 = part(self.break_chord, self.tip, so)
        return (m1 + m2) / (a1 + a2)

    def le_tan(self) -> float:
        """tan Λ_LE of the (inboard) panel."""
        s = self.span / 2 - (self.break_semi if self.kind != 1 else 0.0)
        c1 = self.break_chord if self.kind != 1 else self.tip
        return math.tan(math.radians(self.sweep)) + self.chstat * (self.root - c1) / s

    def mac_le(self) -> float:
        """x of the mean aerodynamic chord's leading edge behind the root's [ft] (straight-tapered estimate)."""
        lam = self.tip / self.root
        y = self.span / 6 * (1 + 2 * lam) / (1 + lam)
        return y * self.le_tan()

    def items(self, exposed_semi: float | None = None) -> list[tuple[str, object]]:
        out: list[tuple[str, object]] = [("CHRDR", self.root), ("CHRDTP", self.tip), ("SSPN", self.span / 2),
                                         ("SSPNE", self.span / 2 if exposed_semi is None else exposed_semi),
                                         ("SAVSI", self.sweep), ("CHSTAT", self.chstat), ("TWISTA", self.twist),
                                         ("DHDADI", self.dihedral)]
        if self.kind != 1:
            out += [("SSPNOP", self.break_semi), ("CHRDBP", self.break_chord), ("SAVSO", self.sweep_out),
                    ("DHDADO", self.dihedral_out)]
        else:
            out.append(("DHDADO", self.dihedral))
        out.append(("TYPE", float(self.kind)))
        return out


@dataclass
class Body:
    x: list[float]
    r: list[float]
    by_area: bool  # give S (=πR²) instead of R

    @property
    def length(self) -> float:
        return self.x[-1]

    def radius(self, at: float) -> float:
        for i in range(1, len(self.x)):
            if at <= self.x[i]:
                f = (at - self.x[i - 1]) / (self.x[i] - self.x[i - 1])
                return self.r[i - 1] + f * (self.r[i] - self.r[i - 1])
        return self.r[-1]

    def items(self) -> list[tuple[str, object]]:
        out: list[tuple[str, object]] = [("NX", float(len(self.x))), ("X", self.x)]
        if self.by_area:
            out.append(("S", [math.pi * r * r for r in self.r]))
        else:
            out.append(("R", self.r))
        return out


@dataclass
class Deck:
    name: str
    family: str
    text: str
    params: dict[str, object] = field(default_factory=dict)


def r3(v: float) -> float:
    return float(f"{v:.4g}")


def draw_body(rng: random.Random, length: float, radius: float) -> Body:
    """An axisymmetric body of revolution: a nose of power-law profile, a cylinder, a tapering afterbody."""
    nose = rng.uniform(0.15, 0.3) * length
    after = rng.uniform(0.25, 0.4) * length
    base = rng.choice((0.0, rng.uniform(0.1, 0.4))) * radius
    power = rng.uniform(0.45, 0.75)
    n_nose, n_after = rng.randint(4, 7), rng.randint(3, 6)
    xs = [nose * (i / n_nose) ** 1.5 for i in range(n_nose + 1)]
    rs = [radius * (x / nose) ** power for x in xs]
    start = length - after
    for i in range(1, n_after + 1):
        f = i / n_after
        xs.append(start + after * f)
        rs.append(radius - (radius - base) * (3 * f * f - 2 * f * f * f))
    xs.insert(n_nose + 1, (nose + start) / 2)
    rs.insert(n_nose + 1, radius)
    xs.insert(n_nose + 2, start)
    rs.insert(n_nose + 2, radius)
    return Body([r3(x) for x in xs], [r3(r) for r in rs], rng.random() < 0.35)


def draw_wing(rng: random.Random, kinds: tuple[int, ...] = (1, 1, 1, 3, 2)) -> Plan:
    kind = rng.choice(kinds)
    ar = rng.uniform(2.0, 12.0) if kind == 1 else rng.uniform(2.0, 5.0)
    taper = rng.uniform(0.2, 1.0) if kind == 1 else rng.uniform(0.15, 0.4)
    top = 55.0 if ar < 5 else (40.0 if ar < 8 else 25.0)
    sweep = rng.uniform(0.0, top)
    span = rng.uniform(10.0, 60.0)
    area = span * span / ar
    chstat = rng.choice((0.0, 0.25))
    root = 2 * area / (span * (1 + taper))
    plan = Plan(r3(span), r3(root), r3(taper * root), r3(sweep), chstat,
                dihedral=r3(rng.choice((0.0, rng.uniform(-3.0, 8.0)))),
                twist=r3(rng.choice((0.0, 0.0, rng.uniform(-4.0, 0.0)))), kind=kind)
    if kind != 1:  # a two-panel wing: the break at 30…60 % of the semi-span, LE sweep in and out
        s = span / 2
        so = rng.uniform(0.4, 0.7) * s
        if kind == 2:  # double delta: inboard more swept than outboard
            sin, sout = rng.uniform(55.0, 75.0), rng.uniform(30.0, 55.0)
        else:  # cranked
            sin, sout = rng.choice(((rng.uniform(40.0, 65.0), rng.uniform(20.0, 45.0)),
                                    (rng.uniform(10.0, 35.0), rng.uniform(35.0, 55.0))))
        tip = taper * root
        # leading-edge sweeps given (CHSTAT=0): the break chord from a straight trailing edge of sweep te
        te = rng.uniform(-5.0, 10.0)
        cb = root - (s - so) * (math.tan(math.radians(sin)) - math.tan(math.radians(te)))
        tip = cb - so * (math.tan(math.radians(sout)) - math.tan(math.radians(te)))
        if cb <= 0.3 * root or tip <= 0.02 * root:
            tip = max(tip, 0.1 * root)
            cb = max(cb, 0.35 * root)
        plan = Plan(r3(span), r3(root), r3(tip), r3(sin), 0.0, dihedral=plan.dihedral, twist=0.0, kind=kind,
                    break_semi=r3(so), break_chord=r3(cb), sweep_out=r3(sout), dihedral_out=plan.dihedral)
    return plan


def draw_tail(rng: random.Random, area: float, ar: tuple[float, float], taper: tuple[float, float],
              sweep: tuple[float, float], fin: bool = False) -> Plan:
    a = rng.uniform(*ar)
    lam = rng.uniform(*taper)
    if fin:  # a fin's span is its height: aspect ratio h²/S
        span = math.sqrt(a * area)
        root = 2 * area / (span * (1 + lam))
        return Plan(r3(2 * span), r3(root), r3(lam * root), r3(rng.uniform(*sweep)), 0.0)
    span = math.sqrt(a * area)
    root = 2 * area / (span * (1 + lam))
    return Plan(r3(span), r3(root), r3(lam * root), r3(rng.uniform(*sweep)), rng.choice((0.0, 0.25)),
                dihedral=r3(rng.choice((0.0, rng.uniform(0.0, 8.0)))))


def section(rng: random.Random, surface: str, tail: bool = False, plain: bool = True,
            machs: tuple[float, ...] = ()) -> tuple[str, dict[str, object]]:
    """A NACA card, or (``plain`` and sometimes) a $xxSCHR, half of them without CLALPA; the others give it at
    each of the deck's ``machs`` (CLALPA is an array by Mach number: DATCOM ends abnormally at the second Mach
    number of a deck that gives only CLALPA(1)), Prandtl-Glauert-scaled from its incompressible value, with
    CLMAX at each and CLAMO."""
    if plain and rng.random() < 0.15:
        tovc = r3(rng.uniform(0.06, 0.15))
        items: list[tuple[str, object]] = [("TOVC", tovc), ("XOVC", r3(rng.uniform(0.3, 0.4))),
                                           ("LERI", r3(1.1 * tovc * tovc)), ("DELTAY", r3(26.0 * tovc)),
                                           ("CLI", 0.0), ("ALPHAI", 0.0), ("CMO", 0.0)]
        if rng.random() < 0.5:  # half of them with a section lift-curve slope [1/deg], half without
            c0 = rng.uniform(0.095, 0.11)
            items.append(("CLALPA", [r3(c0 / math.sqrt(1 - m * m)) for m in machs]))
            # its maximum lift and the slope at zero lift too: without them DATCOM's nonlinear terms go astray
            # (C_Lα of 0.18, 0.42, −1.49 /rad at α = −2, 0, 2° in one deck)
            items += [("CLMAX", [r3(rng.uniform(1.1, 1.5))] * len(machs)), ("CLAMO", 0.105)]
        prefix = {"W": "WG", "H": "HT", "V": "VT", "F": "VF"}[surface]
        return namelist(prefix + "SCHR", items), {"schr": dict(items)}
    pool = TAIL_NACA if tail else rng.choice((NACA4, NACA5, NACA6))
    d = rng.choice(pool)
    series = "5" if len(d) == 5 and d.isdigit() else ("4" if d.isdigit() else "6")
    return f"NACA-{surface}-{series}-{d}", {"naca": f"{series}-{d}"}


def flight(rng: random.Random) -> tuple[list[tuple[str, object]], dict[str, object]]:
    n = rng.choice((1, 2, 2, 3))
    machs = sorted({round(rng.uniform(0.1, 0.6), 2) for _ in range(n)})
    alts = [float(round(rng.uniform(0.0, 30000.0), -3)) for _ in machs]
    alphas = list(rng.choice(ALPHAS))
    items: list[tuple[str, object]] = [("NMACH", float(len(machs))), ("MACH", machs), ("NALT", float(len(alts))),
                                       ("ALT", alts), ("LOOP", 1.0), ("NALPHA", float(len(alphas))),
                                       ("ALSCHD", alphas)]
    return items, {"mach": machs, "alt_ft": alts, "alpha_deg": alphas}


def controls(rng: random.Random, family: str) -> tuple[list[str], dict[str, object]]:
    cards = []
    damp = rng.random() < 0.8
    part = rng.random() < 0.25
    rad = rng.random() < 0.2
    dump = rng.random() < 0.1
    if damp:
        cards.append("DAMP")
    if part:
        cards.append("PART")
    if rad:
        cards.append("DERIV RAD")
    if dump:
        cards.append("DUMP " + {"wing": "A", "body": "B", "wing-body": "WB", "wing-body-tail": "DYN",
                                "canard": "DYN"}[family])
    return cards, {"damp": damp, "part": part, "deriv_rad": rad, "dump": dump}


def make(rng: random.Random, family: str, name: str) -> Deck:
    cards, p = controls(rng, family)
    fl, pf = flight(rng)
    p.update(pf)
    lines: list[str] = []
    if family == "body":
        length = rng.uniform(10.0, 80.0)
        radius = length / (2 * rng.uniform(5.0, 12.0))
        body = draw_body(rng, length, radius)
        sref = r3(math.pi * radius * radius * rng.choice((1.0, 4.0)))
        optins = [("SREF", sref), ("CBARR", r3(length)), ("BLREF", r3(length))]
        synths = [("XCG", r3(rng.uniform(0.35, 0.6) * length)), ("ZCG", 0.0)]
        p.update(length=length, radius=radius, by_area=body.by_area, sref=sref)
        lines = [namelist("FLTCON", fl), namelist("OPTINS", optins), namelist("SYNTHS", synths),
                 namelist("BODY", body.items())]
        return Deck(name, family, "\n".join([*cards, *lines, f"CASEID {family.upper()} {name}", ""]), p)

    if family == "canard":
        main = draw_wing(rng, kinds=(1,))
        main = Plan(main.span, main.root, main.tip, min(main.sweep, 45.0), main.chstat, main.dihedral, main.twist)
        wing = main
    else:
        wing = draw_wing(rng)
    s, b, cbar = wing.area, wing.span, wing.mac
    p.update(wing={"type": wing.kind, "span": wing.span, "root": wing.root, "tip": wing.tip, "sweep": wing.sweep,
                   "chstat": wing.chstat, "dihedral": wing.dihedral, "twist": wing.twist,
                   "aspect_ratio": round(b * b / s, 3), "taper": round(wing.tip / wing.root, 3),
                   **({"break_semi": wing.break_semi, "break_chord": wing.break_chord, "sweep_out": wing.sweep_out}
                      if wing.kind != 1 else {})})
    optins = [("SREF", r3(s)), ("CBARR", r3(cbar)), ("BLREF", r3(b))]
    wsec, wsp = section(rng, "W", machs=tuple(pf["mach"]))  # type: ignore[arg-type]
    p["wing_section"] = wsp
    if family == "wing":
        xw = 0.0
        xcg = r3(xw + wing.mac_le() + rng.uniform(0.0, 0.12) * cbar)  # ahead of the aerodynamic centre
        synths = [("XCG", xcg), ("ZCG", 0.0), ("XW", xw), ("ZW", 0.0), ("ALIW", r3(rng.choice((0.0, 2.0))))]
        lines = [namelist("FLTCON", fl), namelist("OPTINS", optins), namelist("SYNTHS", synths), wsec,
                 namelist("WGPLNF", wing.items())]
        return Deck(name, family, "\n".join([*cards, *lines, f"CASEID {family.upper()} {name}", ""]), p)

    # a body to carry the surfaces: long enough for the wing's root chord, its radius a fraction of the span
    length = min(max(cbar * rng.uniform(4.0, 8.0), 0.45 * b, wing.root * 2.2), 1.5 * b)
    radius = min(max(length / (2 * rng.uniform(6.0, 11.0)), 0.05 * b / 2), 0.2 * b / 2)
    if family == "canard":
        length = max(length, 2.4 * wing.root)
    body = draw_body(rng, length, radius)
    p.update(body={"length": round(length, 3), "radius": round(radius, 3), "by_area": body.by_area})
    synths: list[tuple[str, object]] = []
    tails: list[str] = []
    if family == "canard":
        # the main wing as DATCOM's horizontal tail, the canard as its wing (ex4.inp)
        xh = r3(length * rng.uniform(0.45, 0.6))
        xh = min(xh, r3(length - 1.05 * wing.root))
        sc = s * rng.uniform(0.1, 0.3)
        canard = draw_tail(rng, sc, (2.5, 6.0), (0.3, 0.9), (0.0, 45.0))
        xc = r3(length * rng.uniform(0.12, 0.25))
        xc = max(xc, r3(0.6 * body.x[next(i for i, r in enumerate(body.r) if r >= 0.99 * radius)]))
        x_ac = xh + wing.mac_le() + 0.25 * cbar
        xcg = r3(x_ac - rng.uniform(0.15, 0.35) * cbar)
        zc, zh = r3(rng.uniform(-0.5, 0.5) * radius), r3(rng.uniform(-0.7, 0.5) * radius)
        synths = [("XCG", xcg), ("ZCG", 0.0), ("XW", xc), ("ZW", zc), ("ALIW", 0.0), ("XH", xh), ("ZH", zh),
                  ("ALIH", 0.0)]
        csec, csp = section(rng, "W", plain=False)
        msec, msp = section(rng, "H", plain=False)
        p.update(canard={"span": canard.span, "root": canard.root, "tip": canard.tip, "sweep": canard.sweep,
                         "area_ratio": round(canard.area / s, 3)}, wing_section=msp, canard_section=csp)
        rc, rm = body.radius(xc + canard.root / 2), body.radius(xh + wing.root / 2)
        lines = [namelist("FLTCON", fl), namelist("OPTINS", optins), namelist("BODY", body.items()), csec, msec,
                 namelist("WGPLNF", canard.items(canard.span / 2 - rc)),
                 namelist("HTPLNF", wing.items(wing.span / 2 - rm))]
        if rng.random() < 0.5:
            sv = rng.uniform(0.03, 0.07) * s * b / max(length * 0.85 - xcg, 0.2 * length)
            fin = draw_tail(rng, sv, (1.0, 2.0), (0.3, 0.8), (20.0, 50.0), fin=True)
            xv = r3(min(length - 1.05 * fin.root, xh + 0.3 * wing.root))
            rv = body.radius(xv + fin.root / 2)
            fin = Plan(r3(fin.span / 2 + 2 * rv), fin.root, fin.tip, fin.sweep, 0.0)
            synths += [("XV", xv), ("ZV", 0.0), ("VERTUP", True)]
            lines += [section(rng, "V", tail=True, plain=False)[0],
                      namelist("VTPLNF", fin.items(fin.span / 2 - rv))]
            p["fin"] = {"height": fin.span / 2, "root": fin.root, "tip": fin.tip, "sweep": fin.sweep}
        lines.insert(2, namelist("SYNTHS", synths))
        return Deck(name, family, "\n".join([*cards, *lines, f"CASEID {family.upper()} {name}", ""]), p)

    xw = r3(length * rng.uniform(0.25, 0.42))
    xw = min(xw, r3(0.88 * length - wing.root))
    zw = r3(rng.uniform(-0.8, 0.8) * radius)
    rw = body.radius(xw + wing.root / 3)
    x_ac = xw + wing.mac_le() + 0.25 * cbar
    xcg = r3(x_ac - rng.uniform(0.0, 0.15) * cbar) if family == "wing-body-tail" else r3(
        x_ac - rng.uniform(0.1, 0.25) * cbar)  # a wing-body: the centre of gravity well ahead of the wing's
    synths = [("XCG", xcg), ("ZCG", r3(rng.choice((0.0, zw)))), ("XW", xw), ("ZW", zw),
              ("ALIW", r3(rng.choice((0.0, 1.0, 2.0))))]
    if family == "wing-body-tail":
        vh, vv = rng.uniform(0.4, 0.9), rng.uniform(0.03, 0.08)
        x_h = length * rng.uniform(0.86, 0.93)
        arm = max(x_h - xcg, 0.3 * length)
        sh = vh * s * cbar / arm
        ht = draw_tail(rng, sh, (3.0, 5.5), (0.4, 1.0), (0.0, 35.0))
        if ht.span > 0.6 * b:  # a tail no larger than a tail
            ht = draw_tail(rng, sh * (0.6 * b / ht.span) ** 2, (3.0, 5.0), (0.4, 1.0), (0.0, 35.0))
        xh = r3(min(x_h - ht.mac_le() - 0.25 * ht.mac, length - 0.7 * ht.root))
        xh = max(xh, r3(xw + wing.root + 0.02 * length))
        zh = r3(rng.uniform(-0.2, 0.6) * radius)
        sv = vv * s * b / arm
        vt = draw_tail(rng, sv, (1.0, 2.0), (0.3, 0.8), (15.0, 50.0), fin=True)
        xv = r3(max(min(x_h - 0.45 * vt.root, length - 0.8 * vt.root), xw + wing.root))
        rv = body.radius(xv + vt.root / 2)
        vt = Plan(r3(vt.span + 2 * rv), vt.root, vt.tip, vt.sweep, 0.0)
        rh = body.radius(xh + ht.root / 2)
        synths += [("XH", xh), ("ZH", zh), ("ALIH", r3(rng.choice((0.0, -1.0, -2.0)))), ("XV", xv), ("ZV", 0.0),
                   ("VERTUP", True)]
        tails = [section(rng, "H", tail=True, plain=False)[0], section(rng, "V", tail=True, plain=False)[0],
                 namelist("HTPLNF", ht.items(ht.span / 2 - rh)), namelist("VTPLNF", vt.items(vt.span / 2 - rv))]
        p.update(horizontal={"span": ht.span, "root": ht.root, "tip": ht.tip, "sweep": ht.sweep,
                             "volume": round(vh, 3)},
                 vertical={"height": vt.span / 2, "root": vt.root, "tip": vt.tip, "sweep": vt.sweep,
                           "volume": round(vv, 3)})
        if rng.random() < 0.3:  # a ventral fin under the afterbody
            vf = draw_tail(rng, sv * rng.uniform(0.1, 0.25), (0.5, 1.2), (0.3, 0.8), (30.0, 60.0), fin=True)
            xvf = r3(min(xv, length - 1.05 * vf.root))
            rvf = body.radius(xvf + vf.root / 2)
            vf = Plan(r3(vf.span + 2 * rvf), vf.root, vf.tip, vf.sweep, 0.0)
            synths += [("XVF", xvf), ("ZVF", r3(-0.5 * rvf))]
            tails += [section(rng, "F", tail=True, plain=False)[0], namelist("VFPLNF", vf.items(vf.span / 2 - rvf))]
            p["ventral"] = {"height": vf.span / 2, "root": vf.root, "tip": vf.tip, "sweep": vf.sweep}
    lines = [namelist("FLTCON", fl), namelist("OPTINS", optins), namelist("SYNTHS", synths),
             namelist("BODY", body.items()), wsec, namelist("WGPLNF", wing.items(wing.span / 2 - rw)), *tails]
    return Deck(name, family, "\n".join([*cards, *lines, f"CASEID {family.upper()} {name}", ""]), p)


_BAD = re.compile(r"\bNaN\b|\bINFINITY\b|\bInf\b", re.IGNORECASE)
_ERRORS = ("ERROR", "ILLEGAL", "UNABLE", "NOT ALLOWED", "CASE TERMINATED")
_NUMBER = re.compile(r"-?\d*\.\d+(E[-+]\d+)?$")


def verdict(text: str) -> str | None:
    """Why DATCOM's print ``text`` is not kept, or None: no table, an error message, NaN, or asterisks (a
    number too large for its field) anywhere in a printed row but the centre-of-pressure column XCP (the 7th of
    the table at angle of attack), which overflows wherever the normal force passes through zero."""
    if "CHARACTERISTICS AT ANGLE OF ATTACK" not in text:
        return "no CHARACTERISTICS AT ANGLE OF ATTACK table printed"
    if "END OF JOB" not in text:
        return "the print stops before END OF JOB (the program ended abnormally mid-case)"
    body = text.split("INPUT DATA CARDS", 1)[-1]
    body = body[body.find("\n1") if "\n1" in body else 0:]  # after the echo of the cards
    for line in body.splitlines():
        tokens = line.split()
        if _BAD.search(line):
            return f"NaN in the print: {line.strip()[:100]}"
        if tokens and _NUMBER.match(tokens[0]):
            stars = [i for i, t in enumerate(tokens) if "**" in t]
            if any(i != 6 for i in stars):
                return f"asterisks in a printed row: {line.strip()[:100]}"
    for word in _ERRORS:
        i = body.find(word)
        if i >= 0:
            return "DATCOM: " + body[i:body.find("\n", i)].strip()[:120]
    return None


def run(datcom: Path, deck: str) -> tuple[str | None, str | None]:
    with tempfile.TemporaryDirectory() as d:
        inp, out = Path(d) / "deck.inp", Path(d) / "deck.out"
        inp.write_text(deck)
        r = subprocess.run([str(datcom), str(inp), str(out)], capture_output=True, text=True, timeout=180)
        if r.returncode != 0 or not out.exists():
            return None, "no output: " + (r.stderr.strip().splitlines() or ["?"])[-1][:160]
        text = out.read_text(errors="replace")
    return text, verdict(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--per-family", type=int, default=24)
    ap.add_argument("--datcom", type=Path, default=DEFAULT_DATCOM)
    a = ap.parse_args()
    if not a.datcom.exists():
        sys.exit(f"datcom_family: Digital DATCOM is not at {a.datcom} (see /work/shared/digital-datcom/README.md);"
                 " nothing generated")
    rng = random.Random(a.seed)
    kept: list[dict[str, object]] = []
    dropped: list[dict[str, object]] = []
    for family in FAMILIES:
        target = a.out / family
        if target.exists():
            shutil.rmtree(target)
        target.mkdir(parents=True)
        n, k = 0, 0
        while n < a.per_family and k < 4 * a.per_family:
            k += 1
            name = f"{family}-{k:02d}"
            deck = make(rng, family, name)
            text, why = run(a.datcom, deck.text)
            entry = {"name": name, "family": family, "params": deck.params}
            if why is not None or text is None:
                dropped.append({**entry, "reason": why, "deck": deck.text})
                print(f"dropped {name}: {why}")
                continue
            (target / f"{name}.inp").write_text(deck.text)
            (target / f"{name}.out").write_text(text)
            kept.append({**entry, "files": [f"{family}/{name}.inp", f"{family}/{name}.out"]})
            n += 1
        print(f"{family}: {n} kept of {k} drawn")
    manifest = {"generator": "bench/datcom_family.py", "version": VERSION, "seed": a.seed,
                "per_family": a.per_family, "datcom": "Digital DATCOM (PDAS edition, lkampoli/DATCOM DIGITAL/datcom.f "
                "commit 52d19e97b6e8c1a5f0eaae06b283271ce76e4df4)",
                "kept": kept, "dropped": dropped,
                "counts": {f: {"kept": sum(1 for e in kept if e["family"] == f),
                               "dropped": sum(1 for e in dropped if e["family"] == f)} for f in FAMILIES}}
    (a.out / "manifest.json").write_text(json.dumps(manifest, indent=1) + "\n")
    print(json.dumps(manifest["counts"]))


if __name__ == "__main__":
    main()

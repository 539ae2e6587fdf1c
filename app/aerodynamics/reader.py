"""Typed access to one case's namelists for the DATCOM methods (docs/estimation.md, "What is estimated"): values
in metres from the deck's DIM unit, each default it falls back on noted, and the refusals that name the namelist
and variable the implemented methods cannot take (``Refused``). Planforms and bodies come out as the frozen
dataclasses of ``app.aerodynamics.planform``."""

from __future__ import annotations

import copy
import itertools
import math
from collections.abc import Mapping

from app.aerodynamics.planform import Body, Crank, Panel
from app.units import CM, FT, INCH

Value = float | bool
Namelists = Mapping[str, Mapping[str, Value | tuple[Value, ...]]]

DIM_METRES = {"FT": FT, "IN": INCH, "M": 1.0, "CM": CM}


# the note of a body given by ZU/ZL wherever its camber is not used (a body alone's is: app.aerodynamics.body_tail)
CAMBER_NOT_USED = ("$BODY ZU/ZL given (a cambered body): its camber is not used, the slopes are those of the straight "
                   "body of the same cross-sections")


class Refused(ValueError):
    """The deck asks for what the implemented methods do not cover (or gives too little to use them); ``nearest``,
    where there is one, the nearest input they do take (said after the message)."""

    def __init__(self, namelist: str, variable: str | None, message: str, nearest: str | None = None) -> None:
        where = f"${namelist}" + (f" {variable}" if variable else "")
        super().__init__(f"{where}: {message}" + (f"; nearest supported: {nearest}" if nearest else ""))
        self.namelist, self.variable, self.message, self.nearest = namelist, variable, message, nearest



class NamelistReader:
    """Typed access to the namelists, in metres, with every default it falls back on noted."""

    def __init__(self, namelists: Namelists, dim: str):
        self.nl = namelists
        self.scale = DIM_METRES[dim]
        self.notes: list[str] = []

    def has(self, namelist: str) -> bool:
        return bool(self.nl.get(namelist))

    def first(self, namelist: str) -> str:
        """The first variable a given namelist sets: what a refusal of the whole namelist names."""
        return next(iter(self.nl[namelist]))

    def raw(self, namelist: str, name: str) -> Value | tuple[Value, ...] | None:
        return self.nl.get(namelist, {}).get(name)

    def number(self, namelist: str, name: str, default: float | None = None, length: bool = False,
               why: str = "", positive: bool = False) -> float:
        """The variable's value (in metres when ``length``), or ``default`` noted as assumed; ``positive``: a value
        that is not above zero is refused (a zero span or chord would divide by zero in the methods)."""
        v = self.raw(namelist, name)
        if isinstance(v, tuple):
            v = v[0] if v else None
        if v is None or isinstance(v, bool):
            if default is None:
                raise Refused(namelist, name, "required by the methods and not given" + (f": {why}" if why else ""))
            self.notes.append(f"${namelist} {name} not given: {default:g} assumed" + (f" ({why})" if why else ""))
            return default * (self.scale if length else 1.0)
        if positive and not float(v) > 0.0:
            raise Refused(namelist, name, f"{float(v):g}: must be positive")
        return float(v) * (self.scale if length else 1.0)

    def array(self, namelist: str, name: str, length: bool = False) -> tuple[float, ...] | None:
        v = self.raw(namelist, name)
        if v is None:
            return None
        vals = v if isinstance(v, tuple) else (v,)
        if any(isinstance(x, bool) for x in vals):
            raise Refused(namelist, name, "a logical where numbers are expected")
        return tuple(float(x) * (self.scale if length else 1.0) for x in vals)

    def substituted(self, namelist: str, values: Mapping[str, Value]) -> NamelistReader:
        """A reader of the same namelists with ``values`` put in ``namelist``'s place, its notes the same list."""
        other = copy.copy(self)
        other.nl = {**self.nl, namelist: {**self.nl.get(namelist, {}), **values}}
        return other

    def panel(self, namelist: str, xname: str, zname: str) -> Panel:
        typ = self.raw(namelist, "TYPE")
        kind = 1
        if typ == 0.0:
            self.notes.append(f"${namelist} TYPE=0 is not one of DATCOM's planform types: read as straight-tapered "
                              "(TYPE=1), as Digital DATCOM goes on after its warning")
        elif typ is not None and float(typ) in (2.0, 3.0):  # type: ignore[arg-type]
            kind = int(float(typ))  # type: ignore[arg-type]
        elif typ is not None and float(typ) != 1.0:  # type: ignore[arg-type]
            raise Refused(namelist, "TYPE", f"planform type {typ:g} (straight-tapered, double-delta and cranked, "
                                            "TYPE=1, 2, 3, are implemented; curved, 4, is not)",
                          "TYPE=3.0 (cranked) with the break the curved planform is nearest to, given by SSPNOP, "
                          "CHRDBP and SAVSO")
        twist = self.raw(namelist, "TWISTA")
        if twist not in (None, 0.0):
            self.notes.append(f"${namelist} TWISTA={twist}: the linear twist's terms of the zero lift (DATCOM "
                              "4.1.3.1: a wing's as Digital DATCOM reads its chart, a tail's by the vortex lattice) "
                              "and the zero-lift moment (4.1.4.1, the program's modified figure 4.1.4.1-5), for the "
                              "wing Cl_r's and Cn_p's by DATCOM's charts 7.1.3.2-11 and 7.1.2.3-12, and the drag "
                              "due to lift (4.1.5.2's figures 4.1.5.2-42 and -48, a straight-tapered surface's); its "
                              "terms of C_lbeta (5.1.2.1) are not included")
        semispan = self.number(namelist, "SSPN", length=True, positive=True)
        exposed = self.number(namelist, "SSPNE", semispan / self.scale, length=True, why="no body inside the panel",
                              positive=True)
        if exposed > semispan:
            raise Refused(namelist, "SSPNE", "the exposed semispan is larger than the theoretical one (SSPN)")
        tip = self.number(namelist, "CHRDTP", length=True)
        if tip < 0.0:
            raise Refused(namelist, "CHRDTP", f"{tip / self.scale:g}: a chord cannot be negative")
        chstat = self.number(namelist, "CHSTAT", 0.0, why="the sweep is the leading edge's, DATCOM's default")
        root = self.number(namelist, "CHRDR", length=True, positive=True)
        sweep = math.radians(self.number(namelist, "SAVSI", length=False))
        outboard = self.raw(namelist, "SSPNOP")
        crank = None
        if isinstance(outboard, float) and outboard > 0.0:  # a break in the planform (SSPNOP = 0: none)
            crank = self._crank(namelist, root, tip, semispan, exposed, sweep, chstat, kind)
        else:
            if kind != 1:
                raise Refused(namelist, "SSPNOP", f"planform type {kind} needs its outboard panel (SSPNOP, CHRDBP)")
            for cranked in ("CHRDBP", "SAVSO"):
                if self.raw(namelist, cranked) not in (None, 0.0):
                    raise Refused(namelist, cranked, "given without an outboard panel (SSPNOP)")
        return Panel(root_chord=root, tip_chord=tip, semispan=semispan, semispan_exposed=exposed, sweep=sweep,
                     sweep_chord=chstat,
                     x_apex=self.number("SYNTHS", xname, 0.0, length=True, why="DATCOM's default"),
                     z=self.number("SYNTHS", zname, 0.0, length=True, why="DATCOM's default"), crank=crank,
                     planform_type=kind)

    def _crank(self, namelist: str, root: float, tip: float, semispan: float, exposed: float, sweep: float,
               chstat: float, kind: int) -> Crank:
        """A cranked planform (an inboard panel to the break, SSPN − SSPNOP from the centreline, with chord CHRDBP
        there and sweep SAVSI, and an outboard panel of semispan SSPNOP and sweep SAVSO, both at CHSTAT): its true
        outline, whose area, aspect ratio, MAC and equivalent sweeps the methods take as DATCOM's planform routine
        computes them (``Panel``; WTGEOM, datcom.f lines 49303-49425)."""
        outboard = self.number(namelist, "SSPNOP", length=True, positive=True)
        if outboard >= semispan:
            raise Refused(namelist, "SSPNOP", "the outboard panel is as long as the whole semispan (SSPN)")
        if outboard < 1e-3 * semispan or semispan - outboard < 1e-3 * semispan:
            raise Refused(namelist, "SSPNOP", f"{outboard / self.scale:g}: a panel of less than 0.1 % of the semispan "
                                              "(SSPN) on one side of the break")
        if outboard > exposed:
            raise Refused(namelist, "SSPNOP", "the outboard panel is longer than the exposed semispan (SSPNE)")
        if kind == 2 and outboard >= exposed:  # 4.1.3.3's double-delta lift divides by the inboard panel's span
            raise Refused(namelist, "SSPNOP", "a double delta's inboard panel ends at the body side (SSPNOP = SSPNE): "
                                              "4.1.3.3's double-delta lift needs an exposed inboard panel")
        brk = semispan - outboard
        chord_b = self.number(namelist, "CHRDBP", length=True, positive=True)
        sweep_o = math.radians(self.number(namelist, "SAVSO", 0.0, why="an unswept outboard panel"))
        # the leading edge's x at the break and at the tip, from each panel's sweep at CHSTAT
        le_b = brk * math.tan(sweep) + chstat * (root - chord_b)
        le_t = le_b + outboard * math.tan(sweep_o) + chstat * (chord_b - tip)
        what = {1: "straight-tapered with a break", 2: "double-delta", 3: "cranked"}[kind]
        self.notes.append(f"${namelist}: a cranked planform ({what}, TYPE={kind}; SSPNOP, CHRDBP, SAVSO): its area, "
                          "aspect ratio, mean aerodynamic chord and its place as the two panels' together, the sweep "
                          "of each chord line the equivalent one of DATCOM's planform routine (the exposed panels' "
                          "cos Λ area-weighted), the vortex lattice on the true outline"
                          + ("; 4.1.3.2's lift-curve slope times figure 4.1.3.2-52's ratio" if kind == 3 else "")
                          + ("; its lift along α by 4.1.3.3's double-delta method (figure 4.1.3.3-56) on "
                             "4.1.3.2's slope" if kind == 2 else "")
                          + "; the aerodynamic centre at the quarter-MAC (4.1.4.2's method for non-straight-tapered "
                            "wings is not applied)")
        return Crank(brk, le_b, chord_b, le_t, tip)

    def body(self) -> Body | None:
        if not self.has("BODY"):
            return None
        x = self.array("BODY", "X", length=True)
        r = self.array("BODY", "R", length=True)
        s = self.array("BODY", "S", length=False)
        if x is None:
            raise Refused("BODY", "X", "body stations are required")
        if r is None and s is not None:
            area = self.scale ** 2
            r = tuple(math.sqrt(max(a, 0.0) * area / math.pi) for a in s)
            self.notes.append("$BODY R not given: radii from the areas S, a body of revolution assumed")
        if r is None:
            raise Refused("BODY", "R", "body radii (R, or areas S) are required")
        n = int(self.number("BODY", "NX", float(len(x))))
        if len(x) < n or len(r) < n or n < 2:
            raise Refused("BODY", "NX", f"NX={n} but X has {len(x)} and R {len(r)} values")
        if any(b <= a for a, b in itertools.pairwise(x[:n])):
            raise Refused("BODY", "X", "stations must increase")
        if any(v < 0.0 for v in r[:n]) or max(r[:n]) <= 0.0:
            raise Refused("BODY", "R" if self.raw("BODY", "R") is not None else "S",
                          "radii must not be negative, and some must be positive")
        areas = None
        if s is not None:
            if len(s) < n or any(a < 0.0 for a in s[:n]) or max(s[:n]) <= 0.0:
                raise Refused("BODY", "S", f"NX={n} areas, none negative and some positive, are required")
            areas = tuple(a * self.scale ** 2 for a in s[:n])
        if self.raw("BODY", "ZU") is not None or self.raw("BODY", "ZL") is not None:
            self.notes.append(CAMBER_NOT_USED)
        perimeters = self.array("BODY", "P", length=True)
        if perimeters is not None and (len(perimeters) < n or any(v < 0.0 for v in perimeters[:n])):
            raise Refused("BODY", "P", f"NX={n} perimeters, none negative, are required")
        return Body(x=x[:n], r=r[:n], s=areas, p=perimeters[:n] if perimeters is not None else None)


def flight_values(rd: NamelistReader, name: str, count: str) -> tuple[float, ...] | None:
    """$FLTCON's ``name`` (MACH, ALSCHD) as Digital DATCOM reads it: its first ``count`` (NMACH, NALPHA) values where
    the count is given, the rest noted as not read; where the count exceeds the values given, those given, noted:
    the program takes the missing ones as unset (10⁻³⁰, printed as NDM rows), and a table it then reads at an α
    above that last, unset one (TBFUNX's upper-end branch, datcom.f lines 39108-39150, for every α > 0) gives the
    slope of the parabola through the last three entries (example 1's NALPHA 11 for 10 angles: its cambered
    body's printed C_Lα 1.495·10⁻³ per degree at 2°, where its C_L table's is 2.82·10⁻³, the estimate's and the
    program's own with NALPHA 10: ``datcom-runs/body/ex1_cambered_nalpha``)."""
    values = rd.array("FLTCON", name)
    given = rd.raw("FLTCON", count)
    if values is None or not isinstance(given, float):
        return values
    n = round(given)
    if n < len(values):
        rd.notes.append(f"$FLTCON {count} = {n}: the first {n} of the {len(values)} {name} values, as Digital DATCOM "
                        f"reads them (the rest, {', '.join(f'{v:g}' for v in values[n:])}, not read)")
        return values[:n]
    if n > len(values):
        rd.notes.append(f"$FLTCON {count} = {n} but {name} gives {len(values)} values: the estimate takes those given; "
                        f"Digital DATCOM takes the other {n - len(values)} as unset (its NDM rows)"
                        + (" and prints its tables' slopes at every α > 0 from the parabola through the schedule's last "
                           "three entries, not its local ones" if name == "ALSCHD" else ""))
    return values


def ventral_fin(rd: NamelistReader, has_fin: bool) -> Panel | None:
    """The ventral fin ($VFPLNF, its apex at $SYNTHS XVF, ZVF), a vertical panel below the body, or None; refused
    without a vertical tail (its C_nr and C_lr are the vertical panels' together)."""
    if not rd.has("VFPLNF"):
        return None
    if not has_fin:
        raise Refused("VFPLNF", rd.first("VFPLNF"), "a ventral fin without a vertical tail ($VTPLNF) is not implemented")
    rd.notes.append("ventral fin ($VFPLNF): a vertical panel below the body; its moments and C_Yp, C_np, C_lp, "
                    "C_nr, C_lr terms as the vertical tail's (5.4.2.1, 5.4.3.1, 7.4.3.3, 7.4.3.2), its C_D0 by 4.1.5.1")
    return _programs_ventral_sweep(rd).panel("VFPLNF", "XVF", "ZVF")


def planform_method_body(rd: NamelistReader) -> bool:
    """Whether Digital DATCOM takes the body by its asymmetric-body routine BODOPT (DATCOM 4.2.1.2's method for
    bodies of arbitrary planform): $BODY gives ZU and ZL and METHOD 1, its default (the program's test, datcom.f
    line 21709, on ZL and METHOD); noted where so, as the body's 7.2.1.x terms then take BODOPT's slopes."""
    method = rd.array("BODY", "METHOD")
    asymmetric = (rd.array("BODY", "ZU") is not None and rd.array("BODY", "ZL") is not None
                  and (not method or method[0] <= 1.5))
    if asymmetric and PLANFORM_PITCH not in rd.notes:
        rd.notes.append(PLANFORM_PITCH)
    return asymmetric


PLANFORM_PITCH = ("body C_Lq, C_mq, C_Lalphadot, C_malphadot (7.2.1.1-7.2.1.3) on the C_Nalpha and C_malpha of the "
                  "body's planform, K_p S_p/S at its potential centre (4.2.1.2), as Digital DATCOM's DYNBOD takes "
                  "BODOPT's for a body given by ZU and ZL")


def body_reference_length(rd: NamelistReader, body: Body) -> float:
    """[m] l_B of the body's 7.2.1.x terms as Digital DATCOM takes it (DYNBOD, datcom.f lines 8926-8927): $BODY BLN
    + BLA, the body's length when neither is given. Where the deck gives only one of them, the program adds the
    other's unset value (10⁻³⁰) and so takes that one alone as the body's length (the B-737: BLA 20 ft of a 90 ft
    body); a slip of the program's that the estimate reproduces, noted."""
    bln, bla = rd.raw("BODY", "BLN"), rd.raw("BODY", "BLA")
    if not isinstance(bln, float) and not isinstance(bla, float):
        return body.length
    if not (isinstance(bln, float) and isinstance(bla, float)):
        given = "BLN" if isinstance(bln, float) else "BLA"
        rd.notes.append(f"body C_Lq, C_mq, C_Lalphadot, C_malphadot on a body length l_B of $BODY {given} alone (the "
                        "other not given): Digital DATCOM's DYNBOD takes l_B = BLN + BLA with the missing one unset "
                        "(10^-30), a slip of the program's reproduced here")
    return sum(rd.number("BODY", k, length=True) for k, v in (("BLN", bln), ("BLA", bla)) if isinstance(v, float))


def _programs_ventral_sweep(rd: NamelistReader) -> NamelistReader:
    """The namelists with the ventral fin swept as Digital DATCOM sweeps it. XNAM20, which reads $VFPLNF, stores the
    fin's SAVSI and SAVSO at A5C(169), A5C(170) of /VTI/ (its IEQU, datcom.f line 50130) but sets the fin's sweeps
    AVF(106), AVF(112) from A5C(7), A5C(8), the vertical tail's (lines 50193-50194). So the fin takes the vertical
    tail's SAVSI (and SAVSO) at its own CHSTAT when $VTPLNF is read before $VFPLNF, and the unset value, 0°, when
    after: DUMP AVF of the Citation II deck gives AVF(106) = 32.3° (the vertical tail's; the deck's fin has 80°)
    and 0° with the two namelists swapped. The estimate reproduces the slip, as it does the program's others, and
    notes the deck's own sweep it set aside (tests/aerodynamics/test_rotary.py, docs/estimation.md "The vertical
    panels"). The order is that of the case's namelists, which a SAVE'd case's come first in."""
    names = list(rd.nl)
    read_first = "VTPLNF" in names and names.index("VTPLNF") < names.index("VFPLNF")
    keys = ["SAVSI"] + (["SAVSO"] if isinstance(rd.raw("VFPLNF", "SSPNOP"), float) else [])
    taken: dict[str, Value] = {}
    for key in keys:
        fin = rd.raw("VTPLNF", key)
        taken[key] = float(fin) if read_first and isinstance(fin, float) else 0.0
    own = {key: rd.raw("VFPLNF", key) for key in keys}
    if any(not isinstance(own[k], float) or abs(float(own[k]) - float(taken[k])) > 1e-9 for k in keys):  # type: ignore[arg-type]
        given = ", ".join(f"{k} = {own[k]:g}°" if isinstance(own[k], float) else f"{k} (not given)" for k in keys)
        source = ("the vertical tail's $VTPLNF " + ", ".join(f"{k} = {taken[k]:g}°" for k in keys) if read_first
                  else "0° (the unset value: $VFPLNF comes before $VTPLNF)")
        rd.notes.append(f"ventral fin's sweep: Digital DATCOM does not take the deck's $VFPLNF {given} but {source} "
                        "(its reader XNAM20, datcom.f lines 50193-50194), and the estimate sweeps the fin as the "
                        "program does; the deck's own sweep would change the ventral fin's share of C_nr, C_lr, "
                        "C_nβ, C_lβ and C_Yβ")
    return rd.substituted("VFPLNF", taken)

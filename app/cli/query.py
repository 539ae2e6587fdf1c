"""Commands that read values: a derivative curve (``stabdb curve``) and a coefficient interpolated with its
provenance (``stabdb interp``)."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.table import Table

from app.cli.app import JsonOpt, cli, err, out, refused


@cli.command(rich_help_panel="Data")
def curve(
    configuration: Annotated[str, typer.Argument(help="configuration slug")],
    coefficient: Annotated[list[str], typer.Argument(help="canonical name(s), or DATCOM's, AVL's or JSBSim's spelling")],
    mach: Annotated[float | None, typer.Option(help="Mach number")] = None,
    beta: Annotated[float, typer.Option("--beta-deg", "--beta", help="sideslip [deg]")] = 0.0,
    alpha: Annotated[float | None, typer.Option("--alpha-deg", "--alpha",
                                                help="α [deg], fixed when --x is not alpha_deg")] = None,
    x: Annotated[str, typer.Option(help="alpha_deg | mach | beta_deg | offset_x | offset_y | offset_z")] = "alpha_deg",
    source: Annotated[list[str] | None, typer.Option(help="source slug (repeat)")] = None,
    units: Annotated[str, typer.Option(help="per_rad | per_deg")] = "per_rad",
    axes: Annotated[str, typer.Option(help="stored | body | stability")] = "stored",
    as_csv: Annotated[bool, typer.Option("--csv", help="print CSV")] = False,
) -> None:
    """A derivative curve from the store, one column per source (GET /api/v1/curves)."""
    from app import registry
    from app.db import session_scope
    from app.query.curves import CurveQuery, curves
    from app.query.files import curves_csv

    names = tuple(registry.as_canonical(c) for c in coefficient)  # DATCOM's CMA, AVL's Cma: Cm_alpha
    q = CurveQuery(configuration=configuration, coefficients=names, mach=mach, beta_deg=beta, alpha_deg=alpha,
                   offset=(None, None, None), sources=tuple(source) if source else None, x=x, units=units, axes=axes)
    with refused(), session_scope() as db:
        result = curves(db, q)
    if as_csv:
        print(curves_csv(result), end="")
        return
    for s in result.series:
        t = Table(x, "value", "uncertainty", "batch", title=f"{s.coefficient} — {s.source} ({s.kind}, {s.axes}, {s.units})")
        for p in s.points:
            unc = "" if p.uncertainty is None else f"{p.uncertainty:.4g}"
            t.add_row(f"{getattr(p, x):g}", f"{p.value:.6g}", unc, str(p.batch))
        out.print(t)
    if not result.series:
        err.print("no stored values match")
        for n in result.nearest:
            err.print(f"  {n.source} stores {n.field} " + ", ".join(f"{v:g}" for v in n.stored)
                      + (f" (nearest to {n.asked:g})" if n.asked is not None else ""))
        raise typer.Exit(1)


@cli.command(rich_help_panel="Data")
def interp(
    configuration: Annotated[str, typer.Argument(help="configuration slug")],
    coefficient: Annotated[str, typer.Argument(help="canonical name, or DATCOM's, AVL's or JSBSim's spelling")],
    mach: Annotated[float, typer.Option(help="Mach number")],
    alpha: Annotated[float, typer.Option("--alpha-deg", "--alpha", help="angle of attack [deg]")],
    beta: Annotated[float, typer.Option("--beta-deg", "--beta", help="sideslip [deg]")] = 0.0,
    sources: Annotated[str | None, typer.Option(help="source precedence, comma-separated")] = None,
    nearest: Annotated[bool, typer.Option(help="clamp outside the data instead of refusing")] = False,
    as_json: JsonOpt = False,
) -> None:
    """A coefficient interpolated at (Mach, α, β) with its provenance (GET /api/v1/values/interpolate)."""
    from app.db import session_scope
    from app.derivatives.lookup import Condition
    from app.derivatives.service import interpolate_value

    with refused(), session_scope() as db:
        res = interpolate_value(db, configuration, coefficient, Condition(mach, alpha, beta, None),
                                [s for s in sources.split(",") if s] if sources else None, nearest)
    if as_json:
        print(res.model_dump_json())
        return
    unc = "" if res.uncertainty is None else f" ± {res.uncertainty:.4g}"
    out.print(f"{coefficient} = {res.value:.6g}{unc}  from {res.source} ({res.kind}, {res.axes} axes)"
              + (f"  extrapolated in {', '.join(res.extrapolated)}" if res.extrapolated else ""))
    t = Table("mach", "alpha_deg", "beta_deg", "value", "weight", "batch", title="stored points used")
    for p in res.points_used:
        at = "any" if p.mach is None else f"{p.mach:g}"  # None: a Mach-independent table
        t.add_row(at, f"{p.alpha_deg:g}", f"{p.beta_deg:g}", f"{p.value:.6g}", f"{p.weight:.4f}", str(p.batch))
    out.print(t)

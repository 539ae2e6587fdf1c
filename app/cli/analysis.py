"""Commands that analyse: modes, root locus, sensitivity, uncertainty, time response, oscillation reduction."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table

from app.cli.app import AlphaOpt, AltitudeOpt, ConfigOpt, JsonOpt, LoadOpt, MachOpt, RequestOpt, cli, err, out, refused


@cli.command(rich_help_panel="Analysis")
def modes(
    configuration: Annotated[str | None, typer.Option(help="configuration slug (stored model)")] = None,
    mach: Annotated[float | None, typer.Option(help="Mach number")] = None,
    altitude: AltitudeOpt = None,
    alpha: Annotated[float | None, typer.Option("--alpha-deg", "--alpha",
                                                help="reference α [deg]; omitted: solved from stored CL")] = None,
    load_factor: Annotated[float, typer.Option(help="n of a level coordinated turn")] = 1.0,
    gamma: Annotated[float, typer.Option("--gamma-deg", "--gamma", help="climb angle [deg]")] = 0.0,
    mass_case: Annotated[str | None, typer.Option(help="mass case name")] = None,
    sources: Annotated[str | None, typer.Option(help="source precedence, comma-separated slugs")] = None,
    inline: Annotated[Path | None, typer.Option(help="JSON file with a whole modes request (inline or stored)")] = None,
    vehicle_class: Annotated[str | None, typer.Option("--vehicle-class", "--class",
                                                      help="MIL-F-8785C class (I, II, II-L, II-C, III, IV)")] = None,
    category: Annotated[str | None, typer.Option(help="MIL-F-8785C flight-phase category (A, B, C)")] = None,
    assume_zero: Annotated[list[str] | None, typer.Option("--assume-zero", help="a derivative to take as zero where "
                                                          "nothing gives it (repeat)")] = None,
    allow_missing: Annotated[bool, typer.Option("--allow-missing", help="accept a model lacking decisive derivatives "
                                                "(every mode they affect is then flagged)")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="print the API's JSON answer")] = False,
) -> None:
    """Modal analysis (the same computation as POST /api/v1/analysis/modes), printed as a mode table."""

    from app.analysis.service import modes as run_modes

    if inline is not None:
        request = json.loads(inline.read_text(encoding="utf-8"))
    elif configuration is not None:
        request = {"stored": {"configuration": configuration, "mass_case": mass_case,
                              "condition": {"mach": mach, "altitude": altitude},
                              "motion": {"alpha_deg": alpha, "load_factor": load_factor, "gamma_deg": gamma},
                              "sources": sources.split(",") if sources else None}}
    else:
        err.print("give --configuration (with --mach and --altitude) or --inline FILE")
        raise typer.Exit(2)
    if vehicle_class and category:
        request["criteria"] = {"vehicle_class": vehicle_class, "category": category}
    if assume_zero or allow_missing:
        model = request.get("stored") or request.get("inline")
        if isinstance(model, dict):
            model["assume_zero"] = [*model.get("assume_zero", []), *(assume_zero or [])]
            model["allow_missing"] = model.get("allow_missing", False) or allow_missing
    with refused():
        result = run_modes(request)
    if as_json:
        print(result.model_dump_json())
        return
    t = Table("mode", "eigenvalue [1/s]", "ω_n [rad/s]", "ζ", "period [s]", "T½ / T2 [s]", "C½", "long. share",
              title=f"modes at V = {result.trim.V:.1f} m/s, α0 = {result.trim.alpha_deg:.2f}°, φ0 = {result.trim.phi_deg:.1f}°")

    def fmt(x: float | None, spec: str = ".4g") -> str:
        return "—" if x is None else format(x, spec)

    for w in result.warnings:  # above the table, not after it
        err.print("warning: " + w)
    for m in result.modes:
        lam = (", ".join(f"{r.re:.4g} (τ {r.time_constant:.3g} s)" for r in m.roots) if m.overdamped else
               f"{m.eigenvalue.re:.4g} ± {m.eigenvalue.im:.4g}j" if m.eigenvalue.im else f"{m.eigenvalue.re:.4g}")
        half = fmt(m.t_half) if m.t_half is not None else (f"T2 {fmt(m.t_double)}" if m.t_double is not None else "—")
        shape = " overdamped" if m.overdamped else " aperiodic" if m.aperiodic else ""
        name = m.name + (f" (~{m.resembles})" if m.resembles else "") + shape
        t.add_row(name + (" [!]" if m.warnings else ""), lam, fmt(m.wn), fmt(m.zeta, ".3f"), fmt(m.period), half,
                  fmt(m.cycles_to_half, ".3g"), f"{m.longitudinal_participation:.2f}")
    out.print(t)
    for m in result.modes:
        for w in m.warnings:
            out.print(f"[!] {m.name}: {w}")
    for v in result.criteria:  # the sentence a reviewer reads
        out.print(f"{'PASS' if v.passed else 'FAIL' if v.judged else 'N/A '}  {v.mode.replace('_', ' ')}: {v.sentence}")
    if result.assumed_zero:
        out.print("assumed zero: " + ", ".join(result.assumed_zero))






def _model_part(configuration: str | None, mach: float | None, altitude: float | None, alpha: float | None,
                load_factor: float, request: Path | None) -> dict[str, object]:
    if request is not None:
        loaded: dict[str, object] = json.loads(request.read_text(encoding="utf-8"))
        return loaded
    if configuration is None:
        err.print("give --configuration (with --mach and --altitude) or --request FILE")
        raise typer.Exit(2)
    return {"stored": {"configuration": configuration, "condition": {"mach": mach, "altitude": altitude},
                       "motion": {"alpha_deg": alpha, "load_factor": load_factor}}}


def _run_study(kind: str, body: dict[str, object], as_json: bool) -> None:

    from app.analysis import studies

    fns: dict[str, Any] = {"locus": studies.root_locus, "sensitivity": studies.sensitivity,
                           "uncertainty": studies.uncertainty, "response": studies.response}
    with refused():
        result = fns[kind](body)
    data = result if isinstance(result, dict) else result.model_dump()
    if as_json:
        print(json.dumps(data, default=str))
        return
    for w in data.get("warnings", []):
        err.print("note: " + w)
    if kind == "locus":
        for loc in data["loci"] or [data]:
            out.print(f"{loc['derivative']} from {loc['range'][0]:g} to {loc['range'][1]:g} ({loc['steps']} steps), "
                      f"nominal {loc['nominal']['value']:g}")
            for c in loc["neutral"]:
                out.print(f"  {c['mode']} {c['direction']} at {loc['derivative']} = {c['value']:.6g}")
            if not loc["neutral"]:
                out.print("  no mode changes stability over the range")
    elif kind == "sensitivity":
        t = Table("derivative", "value", "verdict", title="which derivatives matter (test change: 10 % or 1 per rad)")
        for d in data["derivatives"]:
            t.add_row(d["name"], f"{d['value']:.4g}", d["verdict"])
        out.print(t)
    elif kind == "uncertainty":
        t = Table("mode", "ζ 5 %", "ζ 50 %", "ζ 95 %", "ω_n 50 %", "P(unstable)", title=f"{data['samples']} samples")
        for m in data["modes"]:
            z, w = m["quantiles"]["zeta"], m["quantiles"]["wn"]
            t.add_row(m["mode"], f"{z[0]:.3f}", f"{z[2]:.3f}", f"{z[4]:.3f}", f"{w[2]:.4g}", f"{m['p_unstable']:.3f}")
        out.print(t)
    else:
        t = Table("t [s]", *data["states"], title="time response (every 10th sample)")
        for i in range(0, len(data["t"]), 10):
            t.add_row(f"{data['t'][i]:.3f}", *[f"{data['states'][s][i]:.4g}" for s in data["states"]])
        out.print(t)


@cli.command(rich_help_panel="Analysis")
def locus(
    derivative: Annotated[str, typer.Argument(help="derivative to sweep")],
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    lo: Annotated[float | None, typer.Option(help="range start [per rad]")] = None,
    hi: Annotated[float | None, typer.Option(help="range end [per rad]")] = None,
    steps: Annotated[int, typer.Option()] = 201,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Root locus of one derivative: where does a mode go unstable (POST /api/v1/analysis/root-locus)."""
    body = {**_model_part(configuration, mach, altitude, alpha, load_factor, request), "derivative": derivative, "steps": steps}
    if lo is not None and hi is not None:
        body["range"] = [lo, hi]
    _run_study("locus", body, as_json)


@cli.command(rich_help_panel="Analysis")
def sensitivity(
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Eigenvalue sensitivities and verdicts per derivative (POST /api/v1/analysis/sensitivity)."""
    _run_study("sensitivity", _model_part(configuration, mach, altitude, alpha, load_factor, request), as_json)


@cli.command(rich_help_panel="Analysis")
def uncertainty(
    sigma: Annotated[list[str] | None, typer.Option(help="NAME=VALUE 1-σ per rad (repeat); default: stored")] = None,
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    samples: Annotated[int, typer.Option()] = 2000,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Monte-Carlo of the modes from derivative uncertainty (POST /api/v1/analysis/uncertainty)."""
    body = {**_model_part(configuration, mach, altitude, alpha, load_factor, request), "samples": samples}
    if sigma:
        try:
            body["uncertainties"] = {k: float(v) for k, v in (item.split("=", 1) for item in sigma)}
        except ValueError as exc:
            err.print("--sigma takes NAME=VALUE")
            raise typer.Exit(2) from exc
    _run_study("uncertainty", body, as_json)


@cli.command(rich_help_panel="Analysis")
def response(
    control: Annotated[str, typer.Option(help="de | da | dr")] = "de",
    shape: Annotated[str, typer.Option(help="doublet | step | pulse")] = "doublet",
    amplitude: Annotated[float, typer.Option("--amplitude-deg", "--amplitude", help="[deg]")] = 1.0,
    width: Annotated[float, typer.Option(help="[s]")] = 0.5,
    duration: Annotated[float, typer.Option(help="[s]")] = 10.0,
    dt: Annotated[float, typer.Option(help="[s]")] = 0.01,
    configuration: ConfigOpt = None,
    mach: MachOpt = None,
    altitude: AltitudeOpt = None,
    alpha: AlphaOpt = None,
    load_factor: LoadOpt = 1.0,
    request: RequestOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Time response to a control doublet, step or pulse (POST /api/v1/analysis/response)."""
    body = {**_model_part(configuration, mach, altitude, alpha, load_factor, request), "duration": duration, "dt": dt,
            "input": {"control": control, "shape": shape, "amplitude_deg": amplitude, "width": width}}
    _run_study("response", body, as_json)


@cli.command(rich_help_panel="Analysis")
def reduce(
    paths: Annotated[list[Path], typer.Argument(help="CSV runs, folders of runs or zips (one run per α0)")],
    configuration: Annotated[str, typer.Option(help="configuration slug")],
    axis: Annotated[str, typer.Option("--primary-axis", "--axis", help="primary axis: pitch | yaw | roll")],
    alpha0: Annotated[float, typer.Option("--alpha0-deg", "--alpha0",
                                          help="mean α [deg] (a run's '# alpha0_deg = …' line overrides it)")] = 0.0,
    beta0: Annotated[float, typer.Option("--beta0-deg", "--beta0", help="mean β [deg]")] = 0.0,
    mach: Annotated[float, typer.Option()] = 0.0,
    velocity: Annotated[float | None, typer.Option(help="[m/s]")] = None,
    k: Annotated[float | None, typer.Option("--reduced-frequency", "--k", help="reduced frequency ωℓ/2V")] = None,
    angle_units: Annotated[str, typer.Option(help="deg | rad")] = "deg",
    frequency: Annotated[float | None, typer.Option("--frequency-hz", "--frequency",
                                                    help="[Hz]; default: from the primary")] = None,
    store: Annotated[bool, typer.Option(help="write the derivatives as one ingest batch")] = False,
    source: Annotated[str | None, typer.Option(help="source slug for --store")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Forced-oscillation runs to derivatives (POST /api/v1/reduction/oscillation)."""
    import io
    import zipfile

    from app.db import session_scope
    from app.reduction.service import RunMeta, reduce_upload

    files: list[Path] = []
    for p in paths:
        if p.is_dir():
            files += sorted(p.glob("*.csv"))
        elif p.exists():
            files.append(p)
        else:
            err.print(f"no such file: {p}")
            raise typer.Exit(2)
    if len(files) == 1:
        data, name = files[0].read_bytes(), files[0].name
    else:  # several runs: one request, one batch
        buf = io.BytesIO()
        with zipfile.ZipFile(buf, "w") as z:
            for f in files:
                z.writestr(f.name, f.read_bytes())
        data, name = buf.getvalue(), "runs.zip"
    meta = RunMeta(configuration=configuration, primary_axis=axis, alpha0_deg=alpha0, beta0_deg=beta0, mach=mach,
                   velocity=velocity, reduced_frequency=k, frequency_hz=frequency, angle_units=angle_units, source=source)
    with refused(), session_scope() as db:
        res = reduce_upload(db, data, name, meta, store)
    if as_json:
        print(res.model_dump_json())
        return
    t = Table("run", "α0 [deg]", "derivative", "kind", "value [per rad]", "± (cycle scatter)", title="reduced derivatives")
    for run in res.runs:
        for d in run.derivatives:
            unc = "" if d.uncertainty is None else f"{d.uncertainty:.3g}"
            t.add_row(run.file_name, f"{run.alpha0_deg:g}", d.name, d.kind, f"{d.value:.5g}", unc)
    out.print(t)
    if res.stored:
        out.print(f"stored as batch {res.stored['batch']}")



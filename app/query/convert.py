"""Conversions of derivatives given in the request, no store involved: body ↔ stability axes, per rad ↔ per deg,
the moment reference point, and the combined forms (docs/conventions.md, Non-dimensional derivatives and Combined
forms)."""

from __future__ import annotations

from app import registry
from app.dynamics.axes import body_to_stability, split_name, stability_to_body
from app.dynamics.mrp import transfer
from app.errors import Invalid
from app.query.curves import known
from app.query.schemas import ConvertAxesIn, ConvertCombinedIn, ConvertMrpIn, ConvertOut, ConvertUnitsIn
from app.units import DEG


def _plain(values: dict[str, float], field: str = "derivatives") -> None:
    for name in values:
        try:
            split_name(name)
        except ValueError as exc:
            raise Invalid.at(f"{field}.{name}", name,
                             "not a plain canonical name (combined forms: use /convert/combined)") from exc


def convert_axes(body: ConvertAxesIn) -> ConvertOut:
    _plain(body.derivatives)
    if body.from_axes == body.to_axes:
        return ConvertOut(derivatives=dict(body.derivatives))
    fn = stability_to_body if body.to_axes == "body" else body_to_stability
    out = fn(body.derivatives, body.alpha_deg * DEG)
    notes = [f"rotated {body.from_axes} → {body.to_axes} at α0 = {body.alpha_deg:g}°; absent partners taken as zero"]
    return ConvertOut(derivatives=out, notes=notes)


def convert_units(body: ConvertUnitsIn) -> ConvertOut:
    angle = registry.angle_unit_names()
    factor = 1.0 if body.from_units == body.to_units else (DEG if body.to_units == "per_deg" else 1.0 / DEG)
    out, notes = {}, []
    for name, v in body.derivatives.items():
        known(name, f"derivatives.{name}")
        out[name] = v * factor if name in angle else v
        if name not in angle:
            notes.append(f"{name} is not per angle: unchanged")
    return ConvertOut(derivatives=out, notes=notes)


def convert_mrp(body: ConvertMrpIn) -> ConvertOut:
    _plain(body.derivatives)
    frame_alpha = 0.0 if body.axes == "stability" else body.alpha_deg * DEG
    out = transfer(body.derivatives, body.dx, body.dz, body.b, body.c, body.coefficients, frame_alpha)
    return ConvertOut(derivatives=out, notes=["moment reference moved by (dx, dz) = "
                                              f"({body.dx:g}, {body.dz:g}) m; speed (u) and q̇ terms of the shift neglected"])


def convert_combined(body: ConvertCombinedIn) -> ConvertOut:
    """Form every combined value whose parts are all given; split a combination whose other parts are given."""
    a = body.alpha_deg * DEG
    have = dict(body.derivatives)
    for name in have:
        known(name, f"derivatives.{name}")
    out: dict[str, float] = {}
    notes: list[str] = []
    for c in registry.REGISTRY.values():
        if not c.parts:
            continue
        formed = registry.form_combined(c, have, a, body.k)
        if formed is not None:
            out[c.name] = formed
            notes.append(f"formed {c.name}")
        elif c.name in have:
            split = registry.split_combined(c, have[c.name], have, a, body.k)
            if split is not None:
                out[split[0]] = split[1]
                notes.append(f"split {split[0]} from {c.name}")
    return ConvertOut(derivatives=out, notes=notes)

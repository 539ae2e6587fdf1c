"""One whole-request example for every POST route's OpenAPI entry, on the seeded store (seed_data/): what Swagger UI
offers under "Try it out", and what tests/test_openapi_examples.py sends, so none goes stale.

The analyses use the Navion at its DATCOM flight condition (seed_data/SOURCES.md); the writes name seeded
configurations and sources. Files of the multipart routes are given as their text. The oscillation run is made
here from known derivatives (an illustration of the rig's file, not a measurement): Cm = Cm_α·θ +
(Cm_q + Cm_α̇)·q̂ with q̂ = k·θ̇/ω (docs/conventions.md, Forced-oscillation reduction).
"""

from __future__ import annotations

import math
from typing import Any

_NAVION: dict[str, Any] = {"configuration": "navion", "condition": {"mach": 0.158, "altitude": 609.6},
                           "motion": {"alpha_deg": 0.6}}
_CRITERIA = {"vehicle_class": "I", "category": "B"}
_CSV = ("configuration,source,coefficient,mach,alpha_deg,beta_deg,value,uncertainty\n"
        "saccon,seed001-saccon-fluent,Cm_q,0.3,0,0,-1.10,0.05\n"
        "saccon,seed001-saccon-fluent,Cm_q,0.3,5,0,-1.15,0.05\n"
        "saccon,seed001-saccon-fluent,Cm_q,0.3,10,0,-1.22,0.05\n")
# Example problem 3 of the Digital DATCOM user's manual, a wing-body-tail at Mach 0.6 (its input echo in the
# manual's output; tests/formats/data/real/datcom/ex3.out)
_DECK = """ $FLTCON NMACH=1.0, MACH(1)=0.6, NALPHA=5.0,
   ALSCHD(1)=-2.0,0.0,2.0,4.0,8.0, RNNUB(1)=4.26E6$
 $OPTINS SREF=2.25, CBARR=0.822, BLREF=3.00$
 $SYNTHS XCG=2.60, ZCG=0.0, XW=1.70, ZW=0.0, ALIW=0.0, XH=3.93,
   ZH=0.0, ALIH=0.0, XV=3.34, VERTUP=.TRUE.$
 $BODY NX=10.0, BNOSE=2.0, BTAIL=1.0, BLN=1.46, BLA=1.97,
   X(1)=0.0, .175,.322,.530,.850,1.46,2.5,3.43,3.97,4.57,
   S(1)=0.0,.00547,.022,.0491,.0872,.136,.136,.136,.0993,.0598,
   P(1)=0.0,.262,.523,.785,1.04,1.305,1.305,1.305,1.12,.866,
   R(1)=0.0,.0417,.0833,.125,.1665,.208,.208,.208,.178,.138$
 $WGPLNF CHRDTP=0.346, SSPNE=1.29, SSPN=1.5, CHRDR=1.16,
   SAVSI=45.0, CHSTAT=0.25, TWISTA=0.0, TYPE=1.0$
 $WGSCHR TOVC=.06, CLALPA(1)=0.131$
 $HTPLNF CHRDTP=0.253, SSPNE=0.52, SSPN=0.67, CHRDR=0.42,
   SAVSI=45.0, CHSTAT=0.25, TWISTA=0.0, TYPE=1.0$
 $HTSCHR TOVC=0.06, CLALPA(1)=.131$
CASEID EXAMPLE WING-BODY-TAIL
"""


# A DAVE-ML 2.0 model (AIAA S-119) of one table, C_mq over α, for the configuration named beside it
_DAVEML = """<?xml version="1.0" encoding="UTF-8"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader>
    <author name="StabDB example" org="StabDB"/>
    <creationDate date="2026-12-23"/>
    <description>Example: pitch damping over angle of attack</description>
  </fileHeader>
  <variableDef name="alpha" varID="ALPHA" units="deg"/>
  <variableDef name="Cmq" varID="Cmq" units="nd"/>
  <breakpointDef bpID="ALPHA_PTS"><bpVals>0, 5, 10</bpVals></breakpointDef>
  <function name="Cmq_table">
    <independentVarRef varID="ALPHA"/>
    <dependentVarRef varID="Cmq"/>
    <functionDefn><griddedTableDef><breakpointRefs><bpRef bpID="ALPHA_PTS"/></breakpointRefs>
      <dataTable>-1.10, -1.15, -1.22</dataTable></griddedTableDef></functionDefn>
  </function>
</DAVEfunc>
"""


def _oscillation_run(f_hz: float = 2.0, k: float = 0.06, cycles: int = 4, per_cycle: int = 40) -> str:
    """A pitch oscillation of 1° about α0 as a rig writes it (time [s], θ [deg], Cm), from Cm_α = −0.4 and
    Cm_q + Cm_α̇ = −10."""
    rows = ["time,theta,Cm"]
    for i in range(cycles * per_cycle):
        t = i / (per_cycle * f_hz)
        phase = 2 * math.pi * f_hz * t
        theta = math.radians(1.0) * math.sin(phase)
        q_hat = k * math.radians(1.0) * math.cos(phase)
        rows.append(f"{t:.6f},{math.degrees(theta):.6f},{0.01 - 0.4 * theta - 10.0 * q_hat:.8f}")
    return "\n".join(rows) + "\n"


# (path, media type) -> the example; the review route takes no body
EXAMPLES: dict[tuple[str, str], Any] = {
    ("/api/v1/configurations", "application/json"): {
        "slug": "example-wing", "name": "Example tunnel wing", "vehicle_kind": "wind_tunnel_model", "s_ref": 0.75,
        "b_ref": 1.5, "c_ref": 0.5, "mrp_x": 0.25, "mrp_datum": "wing apex",
        "mass_cases": [{"name": "nominal", "mass": 12.0, "ix": 0.8, "iy": 1.1, "iz": 1.8}]},
    ("/api/v1/sources", "application/json"): {
        "slug": "example-tunnel-2026", "kind": "measured", "name": "Low-speed tunnel, 2026 entry",
        "facility": "3 m low-speed tunnel", "method": "forced oscillation", "date": "2026"},
    ("/api/v1/derivatives", "application/json"): {
        "values": [{"configuration": "saccon", "source": "seed001-saccon-fluent", "coefficient": "Cm_q",
                    "mach": 0.3, "alpha_deg": 2.0, "beta_deg": 0.0, "value": -1.12, "uncertainty": 0.05}],
        "on_conflict": "reject", "dry_run": True},
    ("/api/v1/ingest", "multipart/form-data"): {"file": _CSV, "dry_run": "true"},
    ("/api/v1/ingest/stream", "text/csv"): _CSV,
    ("/api/v1/analysis/modes", "application/json"): {"stored": _NAVION, "criteria": _CRITERIA},
    ("/api/v1/analysis/envelope", "application/json"): {
        "configuration": "navion", "grid": "mach_alpha", "altitude": 609.6, "criteria": _CRITERIA},
    ("/api/v1/analysis/root-locus", "application/json"): {
        "stored": _NAVION, "derivative": "Cm_alpha", "range": [-2.0, 0.5], "steps": 201},
    ("/api/v1/analysis/sensitivity", "application/json"): {"stored": _NAVION, "criteria": _CRITERIA},
    ("/api/v1/analysis/uncertainty", "application/json"): {
        "stored": _NAVION, "uncertainties": {"Cm_q": 2.0, "Cn_beta": 0.01}, "samples": 500, "seed": 1},
    ("/api/v1/analysis/response", "application/json"): {
        "stored": _NAVION, "input": {"control": "de", "shape": "doublet", "amplitude_deg": 1.0, "width": 0.5},
        "duration": 10.0},
    ("/api/v1/analysis/report", "application/json"): {
        "stored": _NAVION, "criteria": _CRITERIA, "derivative": "Cm_alpha", "range": [-2.0, 0.5], "steps": 201},
    ("/api/v1/convert/axes", "application/json"): {
        "alpha_deg": 10.0, "from": "body", "to": "stability", "derivatives": {"Cl_p": -0.45, "Cn_p": -0.06,
                                                                              "Cl_r": 0.15, "Cn_r": -0.3}},
    ("/api/v1/convert/units", "application/json"): {"from": "per_deg", "to": "per_rad",
                                                    "derivatives": {"Cm_alpha": -0.012, "CL_alpha": 0.08}},
    ("/api/v1/convert/mrp", "application/json"): {
        "dx": 0.1, "dz": 0.0, "b": 1.5, "c": 0.5, "axes": "body", "alpha_deg": 0.0,
        "coefficients": {"CZ": -0.4, "CX": -0.02},
        "derivatives": {"CZ_alpha": -4.5, "Cm_alpha": -0.6, "CZ_q": -3.0, "Cm_q": -8.0}},
    ("/api/v1/convert/combined", "application/json"): {
        "alpha_deg": 5.0, "k": 0.06, "derivatives": {"Cm_q": -8.0, "Cm_alphadot": -2.0}},
    ("/api/v1/reduction/oscillation", "multipart/form-data"): {
        "file": _oscillation_run(), "configuration": "saccon", "primary_axis": "pitch", "alpha0_deg": 5.0,
        "mach": 0.15, "reduced_frequency": 0.06, "angle_units": "deg"},
    ("/api/v1/import/{fmt}", "multipart/form-data"): {"file": _DAVEML, "configuration": "saccon",
                                                      "source": "example-daveml", "dry_run": "true"},
    ("/api/v1/estimate/datcom", "multipart/form-data"): {"file": _DECK, "dry_run": "true"},
    ("/api/v1/keys", "application/json"): {"role": "reader", "name": "design review notebook"},
}
# What the example of a path with parameters fills them with.
PATH_PARAMETERS: dict[str, dict[str, str]] = {"/api/v1/import/{fmt}": {"fmt": "daveml"}}


def add_examples(schema: dict[str, Any]) -> dict[str, Any]:
    """``schema`` (an OpenAPI document) with each request body's example put beside its media type."""
    for (path, media), example in EXAMPLES.items():
        content = schema["paths"][path]["post"]["requestBody"]["content"]
        content[media]["example"] = example
    return schema

"""DAVE-ML reading and writing, AVL ST reading and the JSBSim fragment, without a database."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from lxml import etree

from app.formats import avl, daveml, daveml_export, jsbsim, names

DATA = Path(__file__).parent / "data"


def test_uncertain_table_sample_values_and_sigma() -> None:
    m = daveml.parse((DATA / "uncertain_1D_table.dml").read_bytes())
    (fn,) = m.functions
    assert fn.output == "Cm_u" and fn.inputs == ("Alpha_deg",)
    assert [p[0] for p in fn.points] == [0, 5, 10, 15, 20, 25, 30, 35]
    assert fn.values == (5.2, 4.3, 3.1, 1.8, 0.3, 0.1, 0.0, -0.1)
    # multiplicative, 3σ bounds 0.10 at α = 0: σ = 0.10·5.2/3; 0.12 at 35°: σ = 0.12·0.1/3
    assert fn.sigma[0] == pytest.approx(0.10 * 5.2 / 3) and fn.sigma[-1] == pytest.approx(0.12 * 0.1 / 3)
    assert names.dimension("Alpha_deg", "angleOfAttack_d", "d") == ("alpha_deg", 1.0)


def test_cannonball_header_constants_and_checks() -> None:
    m = daveml.parse((DATA / "cannonball_aero.dml").read_bytes())
    assert m.name == "Example cannonball aerodynamic model"
    assert m.author.startswith("Bruce Jackson") and m.created == "2012-10-04"
    assert m.functions == ()
    assert m.variables["CD"].initial == 0.1 and m.variables["SWING"].units == "ft2"


def _doc(body: str) -> bytes:
    return (f'<?xml version="1.0"?><DAVEfunc xmlns="{daveml.NS}"><fileHeader><author name="a" org="b"/>'
            f'<creationDate date="2026-01-01"/></fileHeader>{body}</DAVEfunc>').encode()


VARS = ('<variableDef name="angleOfAttack" varID="ALPHA" units="deg"/><variableDef name="mach" varID="MACH" units="ND"/>'
        '<variableDef name="Cmq" varID="Cmq" units="ND"/>')


def test_two_dimensional_gridded_table_last_breakpoint_fastest() -> None:
    doc = _doc(VARS + '<breakpointDef bpID="M"><bpVals>0.2, 0.8</bpVals></breakpointDef>'
               '<breakpointDef bpID="A"><bpVals>0 10 20</bpVals></breakpointDef>'
               '<function name="Cmq"><independentVarRef varID="MACH"/><independentVarRef varID="ALPHA"/>'
               '<dependentVarRef varID="Cmq"/><functionDefn><griddedTableDef gtID="t"><breakpointRefs>'
               '<bpRef bpID="M"/><bpRef bpID="A"/></breakpointRefs><dataTable>1,2,3,4,5,6</dataTable>'
               '</griddedTableDef></functionDefn></function>')
    (fn,) = daveml.parse(doc).functions
    assert dict(zip(fn.points, fn.values, strict=True))[(0.8, 0.0)] == 4.0
    assert dict(zip(fn.points, fn.values, strict=True))[(0.2, 20.0)] == 3.0
    assert names.canonical("Cmq") == "Cm_q" and names.canonical("CLad") == "CL_alphadot"
    assert names.canonical("Clp") == "Cl_p" and names.canonical("CLp") == "CL_p" and names.canonical("CNB") is None


def test_ungridded_table_and_uniform_bounds() -> None:
    doc = _doc(VARS + '<ungriddedTableDef utID="u"><uncertainty effect="additive"><uniformPDF><bounds>0.3</bounds>'
               '</uniformPDF></uncertainty><dataPoint>0.2, 0, -10</dataPoint><dataPoint>0.5, 5, -11</dataPoint>'
               '</ungriddedTableDef><function name="Cmq"><independentVarRef varID="MACH"/><independentVarRef varID="ALPHA"/>'
               '<dependentVarRef varID="Cmq"/><functionDefn><ungriddedTableRef utID="u"/></functionDefn></function>')
    (fn,) = daveml.parse(doc).functions
    assert fn.points == ((0.2, 0.0), (0.5, 5.0)) and fn.values == (-10.0, -11.0)
    assert fn.sigma == (pytest.approx(0.3 / math.sqrt(3)),) * 2


@pytest.mark.parametrize("body, line, what", [
    (VARS + '<breakpointDef bpID="A"><bpVals>0 10 20</bpVals></breakpointDef><function name="Cmq">'
     '<independentVarRef varID="ALPHA"/><dependentVarRef varID="Cmq"/><functionDefn><griddedTableDef gtID="t">'
     '<breakpointRefs><bpRef bpID="A"/></breakpointRefs>\n<dataTable>1, 2</dataTable></griddedTableDef></functionDefn>'
     '</function>', 2, "need 3"),
    (VARS + '<breakpointDef bpID="A"><bpVals>0 1x 20</bpVals></breakpointDef>', 1, "not a number"),
])
def test_malformed_tables_name_their_line(body: str, line: int, what: str) -> None:
    with pytest.raises(daveml.DaveError) as exc:
        daveml.parse(_doc(body))
    assert exc.value.line == line and what in exc.value.message


def test_truncated_xml_is_refused_with_line() -> None:
    text = (DATA / "uncertain_1D_table.dml").read_bytes()
    with pytest.raises(daveml.DaveError) as exc:
        daveml.parse(text[: len(text) // 2])
    assert exc.value.line is not None and "well-formed" in exc.value.message


def test_entity_expansion_is_refused() -> None:
    bomb = (b'<?xml version="1.0"?><!DOCTYPE d [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;">]>'
            b'<DAVEfunc>&b;</DAVEfunc>')
    with pytest.raises(daveml.DaveError, match="refused"):
        daveml.parse(bomb)
    external = b'<?xml version="1.0"?><!DOCTYPE d [<!ENTITY x SYSTEM "file:///etc/passwd">]><DAVEfunc>&x;</DAVEfunc>'
    with pytest.raises(daveml.DaveError, match="refused"):
        daveml.parse(external)


def _export() -> str:
    header = daveml_export.ExportHeader(name="t", author="StabDB", org="o", created="2026-12-13", description="d",
                                 provenance="p", s_ref=2.0, b_ref=3.0, c_ref=0.5)
    grid = daveml_export.ExportTable("Cm_q+Cm_alphadot", "1/rad", ((0.2, 0.0, 0.0), (0.2, 10.0, 0.0), (0.5, 0.0, 0.0),
                                                           (0.5, 10.0, 0.0)), (-10.0, -11.0, -12.0, -13.0),
                              (0.5, None, 0.25, 0.1))
    sparse = daveml_export.ExportTable("CL", "ND", ((0.2, 0.0, 0.0), (0.5, 4.0, 0.0), (0.5, 8.0, 2.0)), (0.1, 0.5, 0.9),
                                (None, None, None))
    return daveml_export.export(header, [grid, sparse])


def test_export_is_valid_against_the_s119_content_models() -> None:
    xml = _export()
    dtd = etree.DTD(str(DATA / "daveml_subset.dtd"))
    doc = etree.fromstring(xml.split("\n", 3)[3].encode(), etree.XMLParser(resolve_entities=False, no_network=True))
    assert dtd.validate(doc), dtd.error_log.filter_from_errors()


def test_export_reads_back_to_the_same_values() -> None:
    m = daveml.parse(_export().encode())
    by = {f.name: f for f in m.functions}
    g = by["Cm_q+Cm_alphadot"]
    got = {p: (v, s) for p, v, s in zip(g.points, g.values, g.sigma, strict=True)}
    assert got[(0.5, 10.0)] == (-13.0, 0.1) and got[(0.2, 0.0)] == (-10.0, 0.5) and got[(0.2, 10.0)][1] == 0.0
    s = by["CL"]
    assert s.inputs == ("MACH", "ALPHA", "BETA") and s.points[2] == (0.5, 8.0, 2.0) and s.values[2] == 0.9
    assert m.check_cases == 6 and m.variables["SREF"].initial == 2.0


def test_avl_stability_axis_set_with_controls() -> None:
    rc = avl.parse((DATA / "blackcat_st.txt").read_text())
    assert (rc.s_ref, rc.c_ref, rc.b_ref, rc.xref) == (30.690, 1.0058, 33.0, 0.25146)
    assert rc.alpha_deg == 10.98762 and rc.beta_deg == 0.0 and rc.mach == 0.0
    v = {e.name: e.value for e in rc.entries}
    assert v["CL_alpha"] == 5.348051 and v["Cm_q"] == -9.370290 and v["Cn_beta"] == 0.004441
    assert v["Cl_r"] == 0.286591 and v["Cl_q"] == 0.0 and v["Cm_p"] == -0.0 and v["Cn_q"] == -0.0  # cross terms
    assert v["Cm_de"] == pytest.approx(-0.012331 * 180 / math.pi)  # AVL control derivatives are per degree
    assert v["Cn_dr"] == pytest.approx(0.000328 * 180 / math.pi)
    assert v["CL"] == 1.23521 and v["Cm"] == -0.23110
    assert v["CX"] == 0.21849 and v["CZ"] == -1.21585  # body-axis totals, AVL's standard orientation
    assert {e.name: e.axes for e in rc.entries}["CZ"] == "body"
    assert not any(n.startswith("CDff") or n.startswith("e") for n in v)


def test_avl_glued_negative_numbers_and_truncation() -> None:
    text = (DATA / "blackcat_st.txt").read_text()
    glued = text.replace("Cmq =  -9.370290", "Cmq =-19.370290")
    assert {e.name: e.value for e in avl.parse(glued).entries}["Cm_q"] == -19.370290
    cut = text[: text.index(" z' force CL |    CLa")]
    with pytest.raises(avl.AvlError, match="no derivatives"):
        avl.parse(cut)
    with pytest.raises(avl.AvlError, match="not AVL"):
        avl.parse("hello\n")


def _eval(fn: etree._Element, props: dict[str, float], alpha: float, mach: float) -> float:
    """Evaluate one exported JSBSim function at a breakpoint: the product of its properties and its table."""
    prod = math.prod(props[p.text] for p in fn.iter("property"))
    table = fn.find(".//tableData").text.split("\n")  # type: ignore[union-attr]
    rows = [list(map(float, r.split())) for r in table if r.strip()]
    n_ind = len(fn.findall(".//independentVar"))
    if n_ind == 1:
        val = next(r[1] for r in rows if math.isclose(r[0], alpha, rel_tol=1e-7, abs_tol=1e-12))
    else:
        machs = rows[0]
        row = next(r for r in rows[1:] if math.isclose(r[0], alpha, rel_tol=1e-7, abs_tol=1e-12))
        val = row[1 + next(i for i, m in enumerate(machs) if math.isclose(m, mach))]
    return prod * val


def test_jsbsim_rotates_stability_moments_to_body_and_skips_double_counting() -> None:
    a = 8.0
    s = {"Cl_p": (-0.4, "stability"), "Cl_r": (0.2, "stability"), "Cn_p": (-0.07, "stability"),
         "Cn_r": (-0.13, "stability"), "Cm_q": (-14.0, "stability"), "CL": (1.1, "stability"),
         "CL_alpha": (5.4, "stability"), "CN": (1.1, "body")}
    points = {(0.2, a): s, (0.2, 0.0): s, (0.5, a): s, (0.5, 0.0): s}
    xml, notes = jsbsim.aerodynamics(jsbsim.body_moment_tables(points), "t", s_ref=10.0, b_ref=10.0, c_ref=1.0)
    root = etree.fromstring(xml.encode())
    fns = {f.get("name"): f for f in root.iter("function")}
    assert "aero/coefficient/CL_alpha" not in fns and any("CL_alpha" in n for n in notes)
    assert "aero/coefficient/CN" not in fns
    props = {"aero/qbar-psf": 50.0, "metrics/Sw-sqft": 100.0, "metrics/bw-ft": 30.0, "metrics/cbarw-ft": 4.0,
             "aero/bi2vel": 0.1, "aero/ci2vel": 0.02, "velocities/p-aero-rad_sec": 0.5,
             "velocities/r-aero-rad_sec": 0.3, "velocities/q-aero-rad_sec": 0.2}
    c, sn = math.cos(math.radians(a)), math.sin(math.radians(a))
    lp_body = c * c * -0.4 - c * sn * (0.2 + -0.07) + sn * sn * -0.13  # T^T D T, Etkin & Reid ch. 4
    got = _eval(fns["aero/coefficient/Cl_p"], props, math.radians(a), 0.5)
    assert got == pytest.approx(50 * 100 * 30 * 0.1 * 0.5 * lp_body, rel=1e-7)
    assert fns["aero/coefficient/Cl_p"].getparent().get("name") == "ROLL"
    got_mq = _eval(fns["aero/coefficient/Cm_q"], props, math.radians(a), 0.2)
    assert got_mq == pytest.approx(50 * 100 * 4 * 0.02 * 0.2 * -14.0, rel=1e-7)
    assert fns["aero/coefficient/CL"].getparent().get("name") == "LIFT"

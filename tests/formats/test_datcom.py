"""The DATCOM print-file parser on real outputs, numbers checked by hand against the files, and its traps."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from app.formats import datcom

DATA = Path(__file__).parent / "data"


def _parse(name: str) -> datcom.DatcomFile:
    return datcom.parse(datcom.decode((DATA / name).read_bytes()))


def _text(name: str) -> str:
    return (DATA / name).read_text()


def test_seneca_static_table_hand_picked_values() -> None:
    f = _parse("SenecaII.out")
    assert len(f.blocks) == 1
    b = f.blocks[0]
    assert b.case == "TOTAL AIRCRAFT"
    assert b.configuration == "WING-BODY-HORIZONTAL TAIL-VERTICAL TAIL-VENTRAL FIN"
    assert b.table.per == "deg" and b.table.kind == "static"
    # the flight-condition line: 0  .242  .00  270.02 ... 208.700  5.180  38.906  9.460  .000 (ft)
    c = b.condition
    assert c.mach == 0.242 and c.altitude == 0.0
    assert c.s_ref == pytest.approx(208.7 * 0.3048**2)
    assert c.c_ref == pytest.approx(5.18 * 0.3048) and c.b_ref == pytest.approx(38.906 * 0.3048)
    assert c.mrp_x == pytest.approx(9.46 * 0.3048) and c.mrp_z == 0.0
    assert c.reynolds_per_m == pytest.approx(1.7097e6 / 0.3048)
    t = b.table
    assert t.alpha_deg[0] == -8.0 and t.alpha_deg[-1] == 20.0 and len(t.alpha_deg) == 20
    i4 = t.alpha_deg.index(4.0)
    # row "    4.0     .048     .850    -.0810    .851    -.011    -.095    1.050E-01   -3.560E-02 ... -4.635E-03"
    assert t.columns["CD"][i4] == 0.048 and t.columns["CL"][i4] == 0.850 and t.columns["CM"][i4] == -0.0810
    assert t.columns["CLA"][i4] == 0.1050 and t.columns["CMA"][i4] == -0.03560 and t.columns["CLB"][i4] == -4.635e-3
    assert t.lines[i4] == 239


def test_values_printed_only_in_the_first_row_are_carried_to_every_alpha() -> None:
    t = _parse("SenecaII.out").blocks[0].table
    assert set(t.carried) == {"CYB", "CNB"}
    assert set(t.columns["CYB"]) == {-8.926e-03} and set(t.columns["CNB"]) == {1.041e-03}
    nav = _parse("Navion_excerpt.out")
    dyn = next(b.table for b in nav.blocks if b.table.kind == "dynamic")
    assert set(dyn.carried) == {"CLQ", "CMQ"}
    assert set(dyn.columns["CMQ"]) == {-14.87} and set(dyn.columns["CLQ"]) == {7.732}


def test_na_is_no_value_never_zero_nor_a_shifted_column() -> None:
    t = _parse("SenecaII.out").blocks[0].table
    i14 = t.alpha_deg.index(14.0)
    # "   14.0 ... 2.569E-02      NA        (blank)   (blank)   -5.895E-03": CMA is NA, CLB stays CLB
    assert t.columns["CMA"][i14] is None
    assert t.columns["CLA"][i14] == 2.569e-02
    assert t.columns["CLB"][i14] == -5.895e-03
    assert t.columns["CMA"][t.alpha_deg.index(12.0)] == -5.077e-02
    nav = _parse("Navion_excerpt.out").blocks[0].table
    i16 = nav.alpha_deg.index(16.0)
    assert nav.columns["CM"][i16] is None and nav.columns["XCP"][i16] is None
    assert nav.columns["CN"][i16] == 1.684 and nav.columns["CA"][i16] == -0.290  # not shifted left into CM/CN


def test_ndm_cells_are_no_value() -> None:
    text = _text("Navion_excerpt.out").replace("  3.820E+00   -1.021E+01", "    NDM      -1.021E+01", 1)
    dyn = next(b.table for b in datcom.parse(text).blocks if b.table.kind == "dynamic")
    i1 = dyn.alpha_deg.index(1.0)
    assert dyn.columns["CLAD"][i1] is None and dyn.columns["CMAD"][i1] == -10.21


def test_per_radian_file_and_dynamic_table_mapping() -> None:
    f = _parse("Navion_excerpt.out")
    assert [b.table.per for b in f.blocks] == ["rad", "rad"]
    values, notes = datcom.values(f)
    by = {(v.coefficient, v.alpha_deg): v for v in values}
    # dynamic row "     4.00   (blank)  (blank)  3.520E+00  -9.405E+00  -4.777E-01  -2.251E-01  -4.237E-02  -1.219E-01  1.533E-01"
    assert by[("CL_alphadot", 4.0)].value == 3.520 and by[("Cm_alphadot", 4.0)].value == -9.405
    assert by[("Cl_p", 4.0)].value == -0.4777 and by[("CY_p", 4.0)].value == -0.2251
    assert by[("Cn_p", 4.0)].value == -0.04237 and by[("Cn_r", 4.0)].value == -0.1219 and by[("Cl_r", 4.0)].value == 0.1533
    assert by[("Cm_q", 4.0)].value == -14.87 and by[("CL_q", 20.0)].value == 7.732
    assert by[("Cl_p", 4.0)].axes == "stability" and by[("CN", 4.0)].axes == "body"
    assert ("Cm", 16.0) not in by  # NA
    assert any("XCP" in n for n in notes)


def test_carriage_control_in_column_one_is_not_data() -> None:
    # '+' (overprint) and '0' lines inside the page are not table rows, and column 1 never shifts positions
    text = _text("SenecaII.out")
    f = datcom.parse(text.replace("\n0 ALPHA     CD", "\n0 ALPHA     CD", 1))
    assert len(f.blocks[0].table.alpha_deg) == 20
    cut = text.replace("   -6.0     .018", "+   -6.0     .018", 1)  # an overprint line ends the table's rows
    assert datcom.parse(cut).blocks[0].table.alpha_deg == (-8.0,)


def test_two_altitudes_at_one_mach_are_two_conditions() -> None:
    f = _parse("canard_excerpt.out")
    assert [b.condition.altitude for b in f.blocks] == [0.0, pytest.approx(90000 * 0.3048)]
    assert {b.condition.mach for b in f.blocks} == {0.6}


def test_truncated_file_is_refused_with_its_last_line() -> None:
    text = _text("SenecaII.out")
    cut = "\n".join(text.splitlines()[:240])  # ends inside the static table, no END OF JOB
    with pytest.raises(datcom.DatcomError) as exc:
        datcom.parse(cut)
    assert exc.value.line == 240 and "truncated" in exc.value.message
    inside = "\n".join(text.splitlines()[:240]) + "\n1 END OF JOB.\n"  # table cut, then a page line
    f = datcom.parse(inside)
    assert len(f.blocks[0].table.alpha_deg) == 9  # rows up to the cut, and nothing invented


def test_garbage_row_is_refused_with_line_and_column() -> None:
    text = _text("SenecaII.out").replace("    4.0     .048     .850", "    4.0     .048     x.85", 1)
    with pytest.raises(datcom.DatcomError) as exc:
        datcom.parse(text)
    assert exc.value.line == 239 and exc.value.column == "CL" and exc.value.value == "x.85"


def test_misaligned_row_is_refused() -> None:
    # two numbers squeezed under one header: the row does not line up with its columns
    text = _text("SenecaII.out").replace("    4.0     .048     .850", "    4.0  .048 .050 .850", 1)
    with pytest.raises(datcom.DatcomError) as exc:
        datcom.parse(text)
    assert exc.value.line == 239


@pytest.mark.parametrize("data, line", [
    ("x".encode("utf-16"), 1),
    (b" USAF STABILITY AND CONTROL  DIGITAL DATCOM\n ok\n bad \xff\xfe here\n", 3),
])
def test_wrong_encoding_is_refused_with_line(data: bytes, line: int) -> None:
    with pytest.raises(datcom.DatcomError) as exc:
        datcom.decode(data)
    assert exc.value.line == line


def test_not_a_datcom_file() -> None:
    with pytest.raises(datcom.DatcomError, match="not Digital DATCOM"):
        datcom.parse("alpha,CL\n0,0.1\n")


def test_units_line_in_metres_is_honoured() -> None:
    ft = ("             FT       FT/SEC     LB/FT**2       DEG R         1/FT               FT**2        FT        FT"
          "        FT        FT")
    si = ("             M        M/SEC      N/M**2         DEG K         1/M                M**2         M         M "
          "        M         M ")
    text = _text("Navion_excerpt.out").replace(ft, si)
    c = datcom.parse(text).blocks[0].condition
    assert c.s_ref == 184.0 and c.c_ref == 5.7 and c.b_ref == 33.4 and c.mrp_z == -0.47
    assert math.isclose(c.altitude or 0.0, 2000.0)

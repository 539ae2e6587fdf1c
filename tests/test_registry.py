from app import registry
from app.registry import Coupling, Family


def test_spec_names_present_with_their_families() -> None:
    # docs/conventions.md, Non-dimensional derivatives lists these names and groups.
    groups = {
        Family.static: "CL_alpha CD_alpha Cm_alpha CY_beta Cl_beta Cn_beta CL_mach CD_u",
        Family.dynamic_direct: "Cm_q Cm_alphadot CL_q CL_alphadot Cl_p Cn_r CY_r CY_p",
        Family.cross: "Cl_r Cn_p",
        Family.cross_coupling: "Cl_q Cn_q Cm_p Cm_r Cl_alphadot Cn_alphadot Cm_betadot",
        Family.control: "Cm_de Cl_da Cn_da Cl_dr Cn_dr CY_dr CL_de",
        Family.absolute: "CL CD CY Cl Cm Cn",
        Family.combined: "Cm_q+Cm_alphadot Cn_r-Cn_betadot*cos(alpha) Cl_p+Cl_betadot*sin(alpha) "
                         "Cl_q+Cl_alphadot Cm_r-Cm_betadot*cos(alpha) Cm_alpha-k2*Cm_qdot",
    }
    for fam, names in groups.items():
        for n in names.split():
            assert registry.get(n) is not None, n
            assert registry.get(n).family is fam, (n, registry.get(n).family)  # type: ignore[union-attr]


def test_names_are_case_sensitive() -> None:
    assert registry.get("Cn").coupling is Coupling.lateral  # type: ignore[union-attr]
    assert registry.get("CN").coupling is Coupling.longitudinal  # type: ignore[union-attr]
    assert registry.get("cm_q") is None
    assert registry.suggest("cm_q") == "Cm_q"


def test_combined_forms_follow_seed000_tables() -> None:
    # Table 1, yaw/pitch dynamic: M_r - M_betadot cos(alpha0)
    c = registry.get("Cm_r-Cm_betadot*cos(alpha)")
    assert c is not None and c.measured_by == "yaw/pitch"
    assert [(p.name, p.sign, p.factor) for p in c.parts] == [("Cm_r", 1, "1"), ("Cm_betadot", -1, "cos")]
    assert c.coupling is Coupling.cross_coupling
    # Table 2, roll direct: L_p + L_betadot sin(alpha0) is lateral-only
    c = registry.get("Cl_p+Cl_betadot*sin(alpha)")
    assert c is not None and c.coupling is Coupling.lateral
    for comb in registry.REGISTRY.values():
        for part in comb.parts:
            assert part.name in registry.REGISTRY


def test_per_degree_conversion_applies_to_angle_derivatives_only() -> None:
    conv = registry.angle_unit_names()
    assert "Cm_alpha" in conv and "Cm_q" in conv and "Cn_dr" in conv
    assert "CL" not in conv and "CD_mach" not in conv and "Cm_u" not in conv


def test_combined_forms_form_and_split_and_never_assume_k_zero() -> None:
    import math

    from app.registry import REGISTRY, form_combined, split_combined

    c = REGISTRY["Cn_r-Cn_betadot*cos(alpha)"]
    a = math.radians(30)
    assert form_combined(c, {"Cn_r": -0.3, "Cn_betadot": 0.1}, a) == -0.3 - 0.1 * math.cos(a)
    assert split_combined(c, -0.4, {"Cn_r": -0.3}, a) == ("Cn_betadot", (-0.4 + 0.3) / -math.cos(a))
    k2 = REGISTRY["Cm_alpha-k2*Cm_qdot"]
    assert form_combined(k2, {"Cm_alpha": -0.5, "Cm_qdot": 2.0}, 0.0) is None  # k unknown
    assert split_combined(k2, -0.6, {"Cm_qdot": 2.0}, 0.0) is None  # a k² term is not taken as zero
    assert split_combined(k2, -0.6, {"Cm_qdot": 2.0}, 0.0, k=0.1) == ("Cm_alpha", -0.6 + 0.01 * 2.0)


# Digital DATCOM's column heads, as its user's manual defines them (USAF Digital DATCOM user's manual vol. I, the
# output tables "DERIVATIVE (PER DEGREE)" and "DYNAMIC DERIVATIVES"): CLB, CLP and CLR are the ROLLING moment's.
DATCOM_HEADS = {"CM": "Cm", "CLA": "CL_alpha", "CMA": "Cm_alpha", "CYB": "CY_beta", "CNB": "Cn_beta",
                "CLB": "Cl_beta", "CLQ": "CL_q", "CMQ": "Cm_q", "CLAD": "CL_alphadot", "CMAD": "Cm_alphadot",
                "CLP": "Cl_p", "CYP": "CY_p", "CNP": "Cn_p", "CNR": "Cn_r", "CLR": "Cl_r"}
# JSBSim's usual function names (aircraft/*/*.xml: aero/coefficient/CLalpha, Cmadot, Clda, …) and S-119's
# standard names (ANSI/AIAA S-119-2011 Annex A).
OTHER_SPELLINGS = {"CLalpha": "CL_alpha", "Cmalpha": "Cm_alpha", "Cmadot": "Cm_alphadot", "CLadot": "CL_alphadot",
                   "Cmde": "Cm_de", "Clda": "Cl_da", "Cndr": "Cn_dr", "CYb": "CY_beta", "Clb": "Cl_beta",
                   "aeroBodyMomentCoefficient_Pitch": "Cm", "totalCoefficientOfLift": "CL", "Cm_q": "Cm_q"}


def test_the_field_spellings_name_their_canonical_coefficient() -> None:
    for spelling, name in {**DATCOM_HEADS, **OTHER_SPELLINGS}.items():
        assert registry.canonical_name(spelling) == name, spelling
    assert registry.canonical_name("CMX") is None and registry.canonical_name("Cmzz") is None


def test_every_head_of_the_real_datcom_derivative_tables_is_read() -> None:
    """The heads printed above the α tables of the public DATCOM outputs kept in tests/formats/data/real/datcom."""
    from app.config import REPO_ROOT

    heads: set[str] = set()
    for path in (REPO_ROOT / "tests/formats/data/real/datcom").glob("*.out"):
        for line in path.read_text(errors="replace").splitlines():
            words = line.split()
            if len(words) > 2 and words[0] == "0" and words[1] == "ALPHA":
                heads |= {w for w in words[2:] if w.startswith("C") and not w.startswith("CH(")}  # hinge: not stored
    assert {"CLA", "CMA", "CLQ", "CMQ", "CLAD", "CLP", "CNR"} <= heads  # the files print them
    assert {h: registry.canonical_name(h) for h in heads if registry.canonical_name(h) is None} == {}


def test_avl_labels_name_the_row_and_column_they_stand_in() -> None:
    """AVL's ST files print each derivative in a row headed by its coefficient (``y  mom.  Cm |``) under the
    variable it is taken with (``Cma``, ``Cmb``): every one read names that coefficient and variable."""
    import re

    from app.config import REPO_ROOT

    row_coef = {"CL": "CL", "CY": "CY", "Cl'": "Cl", "Cm": "Cm", "Cn'": "Cn"}
    var_of = {"a": "alpha", "b": "beta", "p": "p", "q": "q", "r": "r"}
    seen = 0
    for line in (REPO_ROOT / "tests/formats/data/real/avl/b737.st").read_text().splitlines():
        m = re.match(r"^\s*\S+'?\s+\S+\s+(CL|CY|Cl'|Cm|Cn')\s*\|(.*)$", line)
        if not m:
            continue
        for label in re.findall(r"(\w+)\s*=", m.group(2)):
            name = registry.canonical_name(label)
            if label[-1] not in var_of or (label[-1] == "q" and row_coef[m.group(1)] not in ("CL", "Cm")):
                continue
            if name is None:  # AVL prints cross terms the store has no name for (CYq, Cnq): none of the above
                continue
            assert name == f"{row_coef[m.group(1)]}_{var_of[label[-1]]}", (line, label)
            seen += 1
    assert seen >= 20


def test_a_datcom_head_suggests_its_name_in_any_case() -> None:
    assert registry.suggest("cma") == "Cm_alpha"

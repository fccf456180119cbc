"""BModes main input file (.bmi) and its blade section-property file.

The .bmi (BModes v1.03 and v3 samples: old-NWTC/BModes CertTest/*.bmi) is a fixed sequence of
`value  label  description` lines under section headers: title, Echo, beam_type, rot_rpm (v1:
romg), rpm_mult (romg_mult), radius, hub_rad, precone, bl_thp, hub_conn, modepr, TabDelim,
mid_node_tw; the tip mass (tip_mass, cm_loc, cm_axial [v3 only], ixx_tip, iyy_tip, izz_tip,
ixy_tip, izx_tip, iyz_tip); id_mat, sec_props_file; the ten property multipliers
(sec_mass_mult … tc_offst_mult); nselt and the line of el_loc; tower-support data (not read: a
blade has none).  Fields are matched by their label, in this order; a label that is not a BModes
field is an error, naming it.

The section-property file: a title line, `n_secs  n_secs:…`, the column names, their units, then
n_secs rows of sec_loc str_tw tw_iner mass_den flp_iner edge_iner flp_stff edge_stff tor_stff
axial_stff cg_offst sc_offst tc_offst.  rotblade accepts two more columns, flp_shr_stff and
edge_shr_stff (shear stiffnesses kGA along flap and edge [N]; a rotblade extension — BModes is an
Euler–Bernoulli code and reads only the first 13 numbers of each row); without them the sections
are shear-rigid (models.sections.SHEAR_RIGID_FACTOR).

Conversion (docs/sections.md): the stiffnesses and inertias are about the section's principal
axes, turned by the structural twist str_tw (inertias: tw_iner) — positive to feather, the IEC
sense about −z_blade, so θ = −str_tw about rotblade's +x; the offsets lie along the chord, positive
toward the trailing edge (rotblade's −y before twist).  Mass moments of inertia are taken about
the centre of mass.
"""
import difflib
import math
from pathlib import Path
import re

import numpy as np

from rotblade.models.sections import scalar_section, span_rotation

from .common import HEADER, BladeFile, Lines, TipMass, check_stations, fail, label_of, parse_number, section_table

FORMAT = "bmodes"

#: (name, kind, labels accepted, optional) in the order of the .bmi
FIELDS = [("echo", "bool", ("echo",), False),
          ("beam_type", "int", ("beam_type",), False),
          ("rot_rpm", "float", ("rot_rpm", "romg"), False),
          ("rpm_mult", "float", ("rpm_mult", "romg_mult"), False),
          ("radius", "float", ("radius",), False),
          ("hub_rad", "float", ("hub_rad",), False),
          ("precone", "float", ("precone",), False),
          ("bl_thp", "float", ("bl_thp",), False),
          ("hub_conn", "int", ("hub_conn",), False),
          ("modepr", "int", ("modepr",), False),
          ("TabDelim", "bool", ("tabdelim",), False),
          ("mid_node_tw", "bool", ("mid_node_tw",), False),
          ("tip_mass", "float", ("tip_mass",), False),
          ("cm_loc", "float", ("cm_loc",), False),
          ("cm_axial", "float", ("cm_axial",), True),
          ("ixx_tip", "float", ("ixx_tip",), False),
          ("iyy_tip", "float", ("iyy_tip",), False),
          ("izz_tip", "float", ("izz_tip",), False),
          ("ixy_tip", "float", ("ixy_tip",), False),
          ("izx_tip", "float", ("izx_tip",), False),
          ("iyz_tip", "float", ("iyz_tip",), False),
          ("id_mat", "int", ("id_mat",), False),
          ("sec_props_file", "str", ("sec_props_file",), False)] + \
         [(m, "float", (m,), False) for m in
          ("sec_mass_mult", "flp_iner_mult", "lag_iner_mult", "flp_stff_mult", "edge_stff_mult",
           "tor_stff_mult", "axial_stff_mult", "cg_offst_mult", "sc_offst_mult", "tc_offst_mult")] + \
         [("nselt", "int", ("nselt",), False)]
LABELS = {a: name for name, _, labels, _ in FIELDS for a in labels}

#: the section file's columns, in order; the last two optional (rotblade's extension)
COLUMNS = ("sec_loc", "str_tw", "tw_iner", "mass_den", "flp_iner", "edge_iner", "flp_stff", "edge_stff",
           "tor_stff", "axial_stff", "cg_offst", "sc_offst", "tc_offst")
SHEAR_COLUMNS = ("flp_shr_stff", "edge_shr_stff")
#: multiplier of each column (.bmi)
MULTIPLIERS = {"mass_den": "sec_mass_mult", "flp_iner": "flp_iner_mult", "edge_iner": "lag_iner_mult",
               "flp_stff": "flp_stff_mult", "edge_stff": "edge_stff_mult", "tor_stff": "tor_stff_mult",
               "axial_stff": "axial_stff_mult", "cg_offst": "cg_offst_mult", "sc_offst": "sc_offst_mult",
               "tc_offst": "tc_offst_mult"}
POSITIVE = ("mass_den", "flp_iner", "edge_iner", "flp_stff", "edge_stff", "tor_stff", "axial_stff") + SHEAR_COLUMNS

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_()]*:?$")
_QUOTED = re.compile(r"""^\s*(['"])(.*?)\1\s+(\S+)""")
_BOOL = {"t": True, "true": True, ".true.": True, "f": False, "false": False, ".false.": False}


def looks_like(text):
    head = text[:4000].lower()
    return "bmodes" in head or ("beam_type" in head and "sec_props_file" in head)


def _value_like(token):
    return parse_number(token) is not None or token.lower() in _BOOL or token[:1] in "'\""


def _field_line(text):
    """(value token, label) of a `value label …` line, or None for prose and headers."""
    if HEADER.match(text):
        return None
    q = _QUOTED.match(text)
    if q:
        return q.group(2), label_of(q.group(3))
    tokens = text.split()
    if len(tokens) < 2:
        return None
    label = label_of(tokens[1])
    if label.lower() in LABELS or (_value_like(tokens[0]) and _IDENT.match(tokens[1])):
        return tokens[0], label
    return None


def _convert(f, name, kind, token):
    if kind == "str":
        return token.strip("'\"").replace("\\", "/")
    if kind == "bool":
        if token.lower() not in _BOOL:
            f.fail(name, token, "must be true or false (t, f, true, false)")
        return _BOOL[token.lower()]
    v = parse_number(token.strip("'\""))
    if v is None:
        f.fail(name, token, "must be a finite number")
    if kind == "int":
        if v != int(v):
            f.fail(name, token, "must be an integer")
        return int(v)
    return v


def _main(f):
    values, lines = {}, {}
    i = 0
    while i < len(FIELDS):
        name, kind, labels, optional = FIELDS[i]
        n, text = f.next_line(name)
        parsed = _field_line(text)
        if parsed is None:
            continue                                  # header, prose ("Property scaling factors…")
        token, label = parsed
        key = label.lower()
        if key in labels:
            values[name] = _convert(f, name, kind, token)
            lines[name] = n
            i += 1
            continue
        if key not in LABELS:
            near = difflib.get_close_matches(key, list(LABELS), n=1)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            f.fail(label, token, f"unknown field (expected '{name}' here){hint}")
        if optional:
            f.pos -= 1                                # this line is the next field's
            i += 1
            continue
        f.fail(name, "", f"missing: expected before '{label}' (BModes' order)")
    nselt = values["nselt"]
    if nselt < 1:
        f.fail("nselt", nselt, "must be an integer >= 1", line=lines["nselt"])
    while True:                                       # el_loc: the next line of numbers
        n, text = f.next_line("el_loc")
        tokens = text.split()
        if HEADER.match(text) or parse_number(tokens[0]) is None:
            continue
        el = [parse_number(t) for t in tokens[:nselt + 1]]
        if len(tokens) < nselt + 1 or any(v is None for v in el):
            f.fail("el_loc", text, f"must be {nselt + 1} numbers (nselt + 1 element boundaries)")
        lines["el_loc"] = n
        values["el_loc"] = el
        break
    return values, lines


def _check_main(f, v, lines):
    def bad(name, allowed):
        fail(f.path, lines[name], name, v[name], allowed)
    if v["beam_type"] != 1:
        bad("beam_type", "must be 1 (blade); 2 (tower) is not a blade rotblade can read")
    if v["hub_conn"] != 1:
        bad("hub_conn", "must be 1 (cantilevered root), the only root rotblade models")
    if v["id_mat"] != 1:
        bad("id_mat", "must be 1 (isotropic), the only material type BModes defines")
    if not v["radius"] > 0:
        bad("radius", "must be > 0")
    if not 0 <= v["hub_rad"] < v["radius"]:
        bad("hub_rad", f"must be >= 0 and < radius = {v['radius']:g}")
    for m in MULTIPLIERS.values():
        if v[m] < 0:
            bad(m, "must be >= 0")
    el = v["el_loc"]
    if el[0] != 0.0 or el[-1] != 1.0 or any(b <= a for a, b in zip(el, el[1:])):
        fail(f.path, lines["el_loc"], "el_loc", " ".join(f"{e:g}" for e in el),
             "must increase strictly from 0 to 1")


def read_section_file(path):
    """{column: array} of a BModes section-property file, and the line of each row."""
    f = Lines(path, "BModes section-property file")
    f.next_line("title")
    n, text = f.next_line("n_secs")
    tokens = text.split()
    if len(tokens) < 2 or label_of(tokens[1]).lower() != "n_secs":
        f.fail("n_secs", text, "the line after the title must be 'n_secs  n_secs: …'")
    n_secs = parse_number(tokens[0])
    if n_secs is None or n_secs != int(n_secs) or n_secs < 2:
        f.fail("n_secs", tokens[0], "must be an integer >= 2")
    n_secs = int(n_secs)
    n, text = f.next_line("column names")
    names = [t.lower() for t in text.split()]
    if names and names[0] == "span_loc":
        names[0] = "sec_loc"
    if names[:13] != list(COLUMNS) or names[13:] not in ([], list(SHEAR_COLUMNS)):
        got = next((i for i, (a, b) in enumerate(zip(names, COLUMNS + SHEAR_COLUMNS)) if a != b), len(names))
        shown = text.split()[got] if got < len(text.split()) else ""
        f.fail(f"column {got + 1}", shown, "the columns must be " + " ".join(COLUMNS)
               + " [" + " ".join(SHEAR_COLUMNS) + "]")
    ncol = len(names)
    units_at = f.pos
    n, text = f.next_line("units")
    if not text.split()[0].startswith("("):
        f.pos = units_at                               # no units line
    rows, row_lines = [], []
    for r in range(1, n_secs + 1):
        rows.append(f.numbers(f"row {r} of {n_secs}", ncol))
        row_lines.append(f.line)
    data = np.array(rows)
    cols = {c: data[:, i] for i, c in enumerate(names)}
    for c in POSITIVE:
        if c in cols:
            k = np.nonzero(~(cols[c] > 0))[0]
            if k.size:
                fail(f.path, row_lines[k[0]], c, f"{cols[c][k[0]]:g}", "must be > 0")
    for c in ("str_tw", "tw_iner"):
        k = np.nonzero(np.abs(cols[c]) > 180.0)[0]
        if k.size:
            fail(f.path, row_lines[k[0]], c, f"{cols[c][k[0]]:g}", "must be an angle in degrees within ±180")
    check_stations(f.path, cols["sec_loc"], row_lines, "sec_loc of row")
    return f.path, cols, row_lines


def sections_from_columns(path, cols, row_lines, multipliers=None, length=None):
    """SectionTable of the (multiplied) BModes columns (module docstring: the conversion); `length` [m]
    caps the shear stand-in of a file without shear columns (models.sections.shear_stand_in)."""
    mult = multipliers or {}
    c = {k: v * mult.get(MULTIPLIERS.get(k), 1.0) for k, v in cols.items()}
    twist = -np.radians(c["str_tw"])
    inertia_twist = -np.radians(c["tw_iner"])
    K, M = [], []
    for i in range(c["sec_loc"].size):
        chord = span_rotation(twist[i]) @ np.array([0.0, -1.0, 0.0])     # toward the trailing edge
        at = lambda off: (float(off * chord[1]), float(off * chord[2]))
        k, m = scalar_section(c["mass_den"][i], c["flp_iner"][i], c["edge_iner"][i], c["flp_stff"][i],
                              c["edge_stff"][i], c["tor_stff"][i], c["axial_stff"][i],
                              shear_flap=c["flp_shr_stff"][i] if "flp_shr_stff" in c else None,
                              shear_edge=c["edge_shr_stff"][i] if "edge_shr_stff" in c else None,
                              twist=twist[i], inertia_twist=inertia_twist[i], cg=at(c["cg_offst"][i]),
                              shear_centre=at(c["sc_offst"][i]), tension_centre=at(c["tc_offst"][i]),
                              length=length)
        K.append(k)
        M.append(m)
    return section_table(path, c["sec_loc"], np.array(K), np.array(M), row_lines), twist


def read(path):
    """BladeFile of a BModes .bmi and the section-property file it names."""
    f = Lines(path, "BModes input file")
    if len(f.lines) < 2:
        fail(f.path, len(f.lines), "title", "", "a .bmi starts with a header line and a title line")
    title = f.lines[1].strip()
    f.pos = 2
    v, lines = _main(f)
    _check_main(f, v, lines)
    sec = Path(v["sec_props_file"])
    if not sec.is_absolute():
        sec = Path(path).parent / sec
    if not sec.is_file():
        fail(f.path, lines["sec_props_file"], "sec_props_file", v["sec_props_file"],
             f"no such file ({sec})")
    spath, cols, row_lines = read_section_file(sec)
    table, twist = sections_from_columns(spath, cols, row_lines, v, length=v["radius"] - v["hub_rad"])
    ignored = ["nselt, el_loc (BModes' own mesh; a rotblade model has its resolution)",
               "echo, modepr, TabDelim, mid_node_tw (BModes' output options)"]
    tip = TipMass(v["tip_mass"], v["cm_loc"], v.get("cm_axial", 0.0),
                  tuple(v[k] for k in ("ixx_tip", "iyy_tip", "izz_tip", "ixy_tip", "izx_tip", "iyz_tip")))
    if "flp_shr_stff" not in cols:
        ignored.append("no shear stiffness in the section file: shear-rigid sections (models.sections.shear_stand_in)")
    return BladeFile(path=f.path, format=FORMAT, title=title, sections=table,
                     length=v["radius"] - v["hub_rad"], hub_radius=v["hub_rad"],
                     precone=math.radians(v["precone"]), pitch=math.radians(v["bl_thp"]),
                     rotor_speed=v["rot_rpm"] * v["rpm_mult"] * 2.0 * math.pi / 60.0,
                     tip_mass=tip, structural_twist=twist, ignored=tuple(ignored))


def _num(v):
    return f"{float(v):.17g}"


def rectangle_columns(section, shear=True):
    """The BModes columns of a uniform blade of homogeneous rectangular section (models.sections.
    RectangularSection), two stations; with `shear` its own kGA as the shear columns (SHEAR_COLUMNS),
    without them the sections are shear-rigid stand-ins when read."""
    K = section.stiffness_matrix()
    cols = {"sec_loc": [0.0, 1.0], "str_tw": 0.0, "tw_iner": 0.0, "mass_den": section.mass_per_length(),
            "flp_iner": section.density * section.I_flap, "edge_iner": section.density * section.I_lag,
            "flp_stff": K[4, 4], "edge_stff": K[5, 5], "tor_stff": K[3, 3], "axial_stff": K[0, 0],
            "cg_offst": 0.0, "sc_offst": 0.0, "tc_offst": 0.0}
    if shear:
        cols.update(flp_shr_stff=K[2, 2], edge_shr_stff=K[1, 1])
    return cols


def write(bmi_path, columns, radius, hub_rad=0.0, rot_rpm=0.0, title="rotblade blade",
          sec_props_file=None, precone=0.0):
    """Write a blade .bmi (BModes v3 layout) and its section file from `columns` ({name: values},
    names of COLUMNS [+ SHEAR_COLUMNS]); numbers to 17 digits.  Returns the section file's path."""
    bmi_path = Path(bmi_path)
    sec_name = sec_props_file or bmi_path.stem + "_sec_props.dat"
    names = list(COLUMNS) + [c for c in SHEAR_COLUMNS if c in columns]
    n = len(np.atleast_1d(columns["sec_loc"]))
    cols = {c: np.broadcast_to(np.asarray(columns[c], dtype=float), (n,)) for c in names}
    g = lambda v, label, text: f"{v!s:<25} {label:<16} {text}".rstrip()
    out = ["======================   BModes v3.00 Main Input File  ==================", title, "",
           "--------- General parameters ---------------------------------------------------------------------",
           g("False", "Echo", "Echo input file contents to *.echo file if true."),
           g(1, "beam_type", "1: blade, 2: tower (-)"),
           g(_num(rot_rpm), "rot_rpm:", "rotor speed (rpm)"),
           g("1.0", "rpm_mult:", "rotor speed multiplicative factor (-)"),
           g(_num(radius), "radius:", "rotor tip radius measured along coned blade axis (m)"),
           g(_num(hub_rad), "hub_rad:", "hub radius measured along coned blade axis (m)"),
           g(_num(precone), "precone:", "built-in precone angle (deg)"),
           g("0.", "bl_thp:", "blade pitch setting (deg)"),
           g(1, "hub_conn:", "hub-to-blade connection [1: cantilevered] (-)"),
           g(20, "modepr:", "number of modes to be printed (-)"),
           g("f", "TabDelim", "(true: tab-delimited output tables; false: space-delimited tables)"),
           g("f", "mid_node_tw", "(true: output twist at mid-node of elements; false: no mid-node outputs)"),
           "", "--------- Blade-tip or tower-top mass properties --------------------------------------------"]
    for label in ("tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip", "ixy_tip", "izx_tip", "iyz_tip"):
        out.append(g("0.", label, ""))
    out += ["", "--------- Distributed-property identifiers --------------------------------------------------------",
            g(1, "id_mat:", "material_type [1: isotropic]"),
            g(f"'{sec_name}'", "sec_props_file", "name of beam section properties file (-)"),
            "", "Property scaling factors.............................."]
    for m in MULTIPLIERS.values():
        out.append(g("1.0", m + ":", ""))
    out += ["", "--------- Finite element discretization --------------------------------------------------",
            g(10, "nselt:", "no of blade elements (-)"),
            "Distance of element boundary nodes from blade root (normalized wrt blade length), el_loc()",
            "  ".join(f"{x:g}" for x in np.linspace(0.0, 1.0, 11)), ""]
    bmi_path.write_text("\n".join(out))
    sec_path = bmi_path.parent / sec_name
    rows = [title + " (section properties)", f"{n:<10d}n_secs:     number of blade or tower sections (-)", "",
            " ".join(f"{c:<24}" for c in names),
            " ".join(f"{u:<24}" for u in (["(-)", "(deg)", "(deg)", "(kg/m)", "(kg-m)", "(kg-m)", "(Nm^2)",
                                            "(Nm^2)", "(Nm^2)", "(N)", "(m)", "(m)", "(m)", "(N)", "(N)"][:len(names)]))]
    for i in range(n):
        rows.append(" ".join(f"{_num(cols[c][i]):<24}" for c in names))
    sec_path.write_text("\n".join(rows) + "\n")
    return sec_path

"""OpenFAST ElastoDyn blade input file (the `BldFile(k)` of an ElastoDyn primary file).

The format (r-test glue-codes/openfast/5MW_Baseline/NRELOffshrBsline5MW_Blade.dat): two header
lines; "BLADE PARAMETERS": NBlInpSt, BldFlDmp(1), BldFlDmp(2), BldEdDmp(1) (FAST 7 also
CalcBMode); "BLADE ADJUSTMENT FACTORS": FlStTunr(1), FlStTunr(2), AdjBlMs, AdjFlSt, AdjEdSt;
"DISTRIBUTED BLADE PROPERTIES": a line of column names, one of units, NBlInpSt rows of BlFract
PitchAxis StrcTwst BMassDen FlpStff EdgStff (FAST 7 files add GJStff EAStff Alpha FlpIner EdgIner
PrecrvRef PreswpRef FlpcgOf EdgcgOf FlpEAOf EdgEAOf: read where present); "BLADE MODE SHAPES":
the polynomial coefficients of ElastoDyn's assumed modes, which rotblade ignores (it computes its
own modes).

ElastoDyn is a flap/edge bending model: no extension, no torsion, no shear, no rotary inertia.
Where the file has no value rotblade puts a stand-in (docs/sections.md, "ElastoDyn"): EA =
RIGID_FACTOR × max(EI)/L² (rigid for bending frequencies), the shear stiffnesses
models.sections.shear_stand_in (SHEAR_RIGID_FACTOR × EA, at most that of the EA stand-in), GJ = max(EI), and mass
moments of inertia m · EI/EA (a rigid, light section: its torsion modes far above the bending
ones).  L, the blade length, is not in this file (it is TipRad − HubRad of the primary file): give
it.  Damping and the modal tuners FlStTunr are ignored; AdjBlMs, AdjFlSt, AdjEdSt are applied.
"""
import difflib

import numpy as np

from rotblade.models.sections import AXIAL_RIGID_FACTOR, scalar_section

from .common import HEADER, BladeFile, Lines, check_stations, fail, label_of, parse_number, section_table

FORMAT = "elastodyn"

PARAMETERS = ("NBlInpSt", "CalcBMode", "BldFlDmp(1)", "BldFlDmp(2)", "BldEdDmp(1)", "FlStTunr(1)",
              "FlStTunr(2)", "AdjBlMs", "AdjFlSt", "AdjEdSt")
REQUIRED = ("NBlInpSt", "AdjBlMs", "AdjFlSt", "AdjEdSt")
COLUMNS = ("BlFract", "PitchAxis", "StrcTwst", "BMassDen", "FlpStff", "EdgStff")
COLUMNS_FAST7 = ("GJStff", "EAStff", "Alpha", "FlpIner", "EdgIner", "PrecrvRef", "PreswpRef",
                 "FlpcgOf", "EdgcgOf", "FlpEAOf", "EdgEAOf")
POSITIVE = ("BMassDen", "FlpStff", "EdgStff", "GJStff", "EAStff", "FlpIner", "EdgIner")

#: EA stand-in of a file without it: RIGID_FACTOR × max(EI_flap, EI_edge) / L² (models.sections)
RIGID_FACTOR = AXIAL_RIGID_FACTOR


def looks_like(text):
    head = text[:4000].lower()
    return "elastodyn" in head or ("nblinpst" in head and "bmassden" in head)


def _parameters(f):
    found = {}
    while True:
        if f.pos >= len(f.lines):
            f.fail("DISTRIBUTED BLADE PROPERTIES", "", "missing: the section header", line=len(f.lines))
        text = f.lines[f.pos]
        f.pos += 1
        if not text.strip():
            continue
        if HEADER.match(text):
            if "distributed blade properties" in text.lower():
                break
            continue
        tokens = text.split()
        if len(tokens) < 2:
            f.fail(tokens[0], text, "must be 'value  name  - description'")
        name = label_of(tokens[1])
        if name not in PARAMETERS:
            near = difflib.get_close_matches(name, PARAMETERS, n=1)
            f.fail(name, tokens[0], "unknown field" + (f"; did you mean '{near[0]}'?" if near else
                                                       f"; allowed: {', '.join(PARAMETERS)}"))
        v = parse_number(tokens[0]) if name != "CalcBMode" else 0.0
        if v is None:
            f.fail(name, tokens[0], "must be a finite number")
        found[name] = (v, f.line)
    for name in REQUIRED:
        if name not in found:
            f.fail(name, "", "missing (required in BLADE PARAMETERS / BLADE ADJUSTMENT FACTORS)")
    n, line = found["NBlInpSt"]
    if n != int(n) or n < 2:
        f.fail("NBlInpSt", n, "must be an integer >= 2", line=line)
    for name in ("AdjBlMs", "AdjFlSt", "AdjEdSt"):
        v, line = found[name]
        if not v > 0:
            f.fail(name, v, "must be > 0", line=line)
    return int(n), {k: v for k, (v, _) in found.items()}


def read(path, length=None):
    """BladeFile of an ElastoDyn blade file.  `length` [m] (TipRad − HubRad): needed for the
    stand-in axial and shear stiffnesses (module docstring); without it the file cannot become a
    SectionTable and a SceneError says so."""
    f = Lines(path, "ElastoDyn blade file")
    if len(f.lines) < 2:
        fail(f.path, len(f.lines), "header", "", "an ElastoDyn blade file starts with two header lines")
    title = f.lines[1].strip()
    f.pos = 2
    n, par = _parameters(f)
    _, text = f.next_line("column names")
    names = text.split()
    allowed = COLUMNS + COLUMNS_FAST7
    for i, c in enumerate(names):
        if c not in allowed:
            near = difflib.get_close_matches(c, allowed, n=1)
            f.fail(f"column {i + 1}", c, "unknown column" + (f"; did you mean '{near[0]}'?" if near else
                                                            f"; allowed: {', '.join(allowed)}"))
    missing = [c for c in COLUMNS if c not in names]
    if missing:
        f.fail("column names", text.strip(), f"missing column(s) {', '.join(missing)}")
    units_at = f.pos
    _, text = f.next_line("units")
    if not text.split()[0].startswith("("):
        f.pos = units_at
    rows, row_lines = [], []
    for r in range(1, n + 1):
        rows.append(f.numbers(f"row {r} of NBlInpSt = {n}", len(names)))
        row_lines.append(f.line)
    cols = {c: np.array(rows)[:, i] for i, c in enumerate(names)}
    for c in POSITIVE:
        if c in cols:
            k = np.nonzero(~(cols[c] > 0))[0]
            if k.size:
                fail(f.path, row_lines[k[0]], c, f"{cols[c][k[0]]:g}", "must be > 0")
    check_stations(f.path, cols["BlFract"], row_lines, "BlFract of row")
    if length is None:
        fail(f.path, row_lines[0], "BlFract", "fractions of an unknown length",
             "an ElastoDyn blade file has no blade length (TipRad − HubRad of the primary file): give it")
    if not length > 0:
        fail(f.path, row_lines[0], "length", length, "must be > 0")
    m = cols["BMassDen"] * par["AdjBlMs"]
    EIf = cols["FlpStff"] * par["AdjFlSt"]
    EIe = cols["EdgStff"] * par["AdjEdSt"]
    EImax = np.maximum(EIf, EIe)
    EA = cols.get("EAStff", RIGID_FACTOR * EImax / length ** 2)
    GJ = cols.get("GJStff", EImax)
    i_flap = cols.get("FlpIner", m * EIf / EA)
    i_edge = cols.get("EdgIner", m * EIe / EA)
    twist = -np.radians(cols["StrcTwst"])              # positive to feather: about −z_blade
    K, M = [], []
    for i in range(n):
        # FAST 7 offsets: Flp… along the flap axis (rotblade z), Edg… along the chord (rotblade −y)
        cg = (-cols.get("EdgcgOf", np.zeros(n))[i], cols.get("FlpcgOf", np.zeros(n))[i])
        tc = (-cols.get("EdgEAOf", np.zeros(n))[i], cols.get("FlpEAOf", np.zeros(n))[i])
        k, mm = scalar_section(m[i], i_flap[i], i_edge[i], EIf[i], EIe[i], GJ[i], EA[i],
                               twist=twist[i], cg=cg, tension_centre=tc, length=length)
        K.append(k)
        M.append(mm)
    table = section_table(f.path, cols["BlFract"], np.array(K), np.array(M), row_lines)
    ignored = ["BLADE MODE SHAPES (ElastoDyn's assumed-mode coefficients: rotblade computes its modes)",
               "BldFlDmp, BldEdDmp (damping), FlStTunr (modal stiffness tuners)", "PitchAxis (aerodynamic)"]
    stand_ins = [c for c in ("EAStff", "GJStff", "FlpIner", "EdgIner") if c not in cols]
    if stand_ins:
        ignored.append(f"not in the file, stand-ins used: {', '.join(stand_ins)}, shear stiffnesses")
    return BladeFile(path=f.path, format=FORMAT, title=title, sections=table, length=float(length),
                     structural_twist=twist, ignored=tuple(ignored))

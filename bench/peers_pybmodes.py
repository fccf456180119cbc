"""The pyBModes side of bench/peers.py: runs in the bench's own venv (bench/peers_venv.sh), never
in rotblade's, and imports nothing of rotblade.

It writes a blade of uniform rectangular section as a BModes deck (a .bmi main file and its
section-properties file) and times pyBModes' per-speed solve in its own process, so that the
interpreter's start-up and the imports are not counted.  One JSON request a line on stdin, one
JSON answer a line on stdout (bench/peers.py keeps this process alive and alternates its requests
with rotblade's own timings, pair by pair):

    {"cmd": "deck", "dir": D, "blade": {...}, "elements": N}        -> {"bmi": path, "ndofs": n}
    {"cmd": "solve", "bmi": path, "omega": W, "modes": k, "repeats": r[, "api": true]}
        -> {"seconds": [r wall timings], "cpu_seconds": [r process CPU times], "modes": [{"frequency_rad_s", "flap", "edge", "torsion"}]}
    {"cmd": "example", "name": "nrel5mw"}                          -> {"bmi": path of the deck pyBModes ships}
    {"cmd": "refined", "bmi": path, "elements": N}                  -> {"bmi": key, "ndofs": n, "warnings": [...]}
    {"cmd": "quit"}

"refined" re-grids a shipped deck onto N equispaced elements with pyBModes' own
`refine_deck_mesh` (what `RotatingBlade.refine_mesh` does); the key it returns names that deck in
later "solve" requests.

"One speed" is what pyBModes' own Campbell sweep does per rotor speed
(pybmodes.campbell._sweep): set `rot_rpm` on the parsed deck and call
`pybmodes.models._pipeline.run_fem(bmi, n_modes, sp)` with the section properties read once —
non-dimensionalisation, element properties, assembly of K (with the centrifugal tension) and M,
the eigen solve and the mode shapes.  pyBModes has no Coriolis term.  With "api": true the call is instead pyBModes' documented
`RotatingBlade(bmi).run()` with its defaults (20 modes, input checks, section file re-read).

    python bench/peers_pybmodes.py --check DIR      # write the paper blade's deck, print ω at 0 and ω0
"""
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

NESH = 9                     # global DOFs per node pair of pyBModes' 15-DOF element (cantilever: 9 per element)


def torsion_constant(width, thickness, terms=50):
    """Saint-Venant torsion constant of a solid rectangle (the same series as rotblade's section)."""
    a, b = sorted((float(width), float(thickness)))
    n = 2.0 * np.arange(terms) + 1.0
    s = np.sum(np.tanh(n * np.pi * b / (2.0 * a)) / n ** 5)
    return a ** 3 * b / 3.0 * (1.0 - 192.0 / np.pi ** 5 * (a / b) * s)


def section_row(blade):
    """pyBModes' 13 section columns for a homogeneous w × h rectangle (flap = bending through the thickness)."""
    w, h = blade["width"], blade["thickness"]
    rho, E, nu = blade["density"], blade["youngs_modulus"], blade["poisson_ratio"]
    G = E / (2.0 * (1.0 + nu))
    A, I_flap, I_edge = w * h, w * h ** 3 / 12.0, h * w ** 3 / 12.0
    return dict(str_tw=0.0, tw_iner=0.0, mass_den=rho * A, flp_iner=rho * I_flap, edge_iner=rho * I_edge,
                flp_stff=E * I_flap, edge_stff=E * I_edge, tor_stff=G * torsion_constant(w, h),
                axial_stff=E * A, cg_offst=0.0, sc_offst=0.0, tc_offst=0.0)


def write_deck(folder, blade, elements, title="maqueda2007 paper blade (Maqueda, Bauchau & Shabana 2007, Table 1)"):
    """Write BLADE as `<folder>/blade_<N>el.bmi` + `blade_sec_props.dat`; returns the .bmi path."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    row = section_row(blade)
    cols = ["sec_loc"] + list(row)
    sec = folder / "blade_sec_props.dat"
    lines = [title + " - section properties",
             "2         n_secs:     number of stations at which properties are specified (-)", "",
             "  ".join(cols),
             "(-) (deg) (deg) (kg/m) (kg-m) (kg-m) (Nm^2) (Nm^2) (Nm^2) (N) (m) (m) (m)"]
    for x in (0.0, 1.0):
        lines.append("  ".join([f"{x:.1f}"] + [repr(float(v)) for v in row.values()]))
    sec.write_text("\n".join(lines) + "\n")
    el_loc = " ".join(f"{x:.12g}" for x in np.linspace(0.0, 1.0, elements + 1))
    bmi = folder / f"blade_{elements}el.bmi"
    bmi.write_text(f"""==========================   Main Input File   ==========================
{title}

--------- General parameters ---------------------------------------------------------------------
false     Echo        Echo input file contents to *.echo file if true.
1         beam_type   1: blade, 2: tower (-)
0.0       rot_rpm:    rotor speed (rpm), set per speed by the bench
1.0       rpm_mult:   rotor speed multiplicative factor (-)
{blade['length']!r}  radius:     blade tip radius (m)
0.0       hub_rad:    hub radius (m)
0.        precone:    built-in precone angle (deg)
0.        bl_thp:     blade pitch setting (deg)
1         hub_conn:   1 = cantilevered root
20        modepr:     number of modes to be printed (-)
t         TabDelim    (true: tab-delimited output tables)
f         mid_node_tw  (false: no mid-node twist outputs)

--------- Blade-tip or tower-top mass properties --------------------------------------------
0.        tip_mass    blade-tip mass (kg)
0.        cm_loc      tip-mass c.m. transverse offset (m)
0.        cm_axial    tip-mass c.m. axial offset (m)
0.        ixx_tip     blade lag mass moment of inertia about tip-section x axis (kg-m^2)
0.        iyy_tip     blade flap mass moment of inertia about tip-section y axis (kg-m^2)
0.        izz_tip     torsion mass moment of inertia about tip-section z axis (kg-m^2)
0.        ixy_tip     cross product of inertia about x and y reference axes (kg-m^2)
0.        izx_tip     cross product of inertia about z and x reference axes (kg-m^2)
0.        iyz_tip     cross product of inertia about y and z reference axes (kg-m^2)

--------- Distributed-property identifiers --------------------------------------------------------
1         id_mat:     material_type [1: isotropic]
'{sec.name}' sec_props_file   name of beam section properties file (-)

Property scaling factors..............................
1.0       sec_mass_mult:   mass density multiplier (-)
1.0       flp_iner_mult:   blade flap inertia multiplier (-)
1.0       lag_iner_mult:   blade lag inertia multiplier (-)
1.0       flp_stff_mult:   blade flap bending stiffness multiplier (-)
1.0       edge_stff_mult:  blade lag bending stiffness multiplier (-)
1.0       tor_stff_mult:   torsion stiffness multiplier (-)
1.0       axial_stff_mult: axial stiffness multiplier (-)
1.0       cg_offst_mult:   cg offset multiplier (-)
1.0       sc_offst_mult:   shear center multiplier (-)
1.0       tc_offst_mult:   tension center multiplier (-)

--------- Finite element discretization --------------------------------------------------
{elements}        nselt:     number of beam elements (-)
Distance of element boundary nodes from blade root (normalized wrt blade length), el_loc()
{el_loc}

END of Main Input File Data *********************************************************************
*************************************************************************************************
""")
    return bmi


_LOADED = {}


def load(bmi_path):
    """The parsed deck and its section properties, read once per deck."""
    from pybmodes.io.bmi import read_bmi
    from pybmodes.io.sec_props import read_sec_props
    if bmi_path not in _LOADED:
        bmi = read_bmi(bmi_path)
        _LOADED[bmi_path] = (bmi, read_sec_props(bmi.resolve_sec_props_path()))
    return _LOADED[bmi_path]


#: the decks pyBModes ships that the bench compares on: the NREL 5-MW land-based blade (BModes .bmi and
#: its section file, Table 2-1 of Jonkman et al. 2009 without AdjBlMs)
EXAMPLES = {"nrel5mw": "_examples/sample_inputs/reference_turbines/01_nrel5mw_land/01_nrel5mw_land_blade.bmi"}


def example(name):
    import pybmodes
    path = Path(pybmodes.__file__).parent / EXAMPLES[name]
    if not path.exists():
        raise FileNotFoundError(f"pyBModes ships no {path}")
    return str(path)


def refined(bmi_path, elements):
    """The deck at `bmi_path` on `elements` equispaced elements (pyBModes' refine_deck_mesh), parsed and
    kept under a key of its own; (key, warnings pyBModes gave, e.g. a property step between nodes)."""
    import warnings
    from pybmodes.io.bmi import read_bmi
    from pybmodes.io.sec_props import read_sec_props
    from pybmodes.models._shared import refine_deck_mesh
    key = f"{bmi_path}#{elements}el"
    bmi = read_bmi(bmi_path)
    sp = read_sec_props(bmi.resolve_sec_props_path())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        refine_deck_mesh(bmi, sp, elements + 1)
    _LOADED[key] = (bmi, sp)
    return key, [str(w.message) for w in caught]


def solve_once(bmi, sp, omega, modes):
    from pybmodes.models._pipeline import run_fem
    bmi.rot_rpm = omega * 30.0 / math.pi
    bmi.rpm_mult = 1.0
    return run_fem(bmi, n_modes=modes, sp=sp)


def participation(shape):
    f = float(np.dot(shape.flap_disp, shape.flap_disp))
    e = float(np.dot(shape.lag_disp, shape.lag_disp))
    t = float(np.dot(shape.twist, shape.twist))
    s = f + e + t
    return (f / s, e / s, t / s) if s > 0 else (0.0, 0.0, 0.0)


_BLADES = {}


def solve_api(bmi_path, omega):
    """pyBModes' documented call with its defaults: RotatingBlade(bmi).run() — 20 modes, the input
    checks, the section file read at each call (the blade object built once)."""
    import warnings
    from pybmodes.models import RotatingBlade
    if bmi_path not in _BLADES:
        _BLADES[bmi_path] = RotatingBlade(bmi_path)
    blade = _BLADES[bmi_path]
    blade._bmi.rot_rpm = omega * 30.0 / math.pi
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return blade.run()


def solve(bmi_path, omega, modes=8, repeats=1, api=False):
    bmi, sp = load(bmi_path)
    seconds, cpu = [], []
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        res = solve_api(bmi_path, omega) if api else solve_once(bmi, sp, omega, modes)
        seconds.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    out = []
    for f_hz, shape in zip(res.frequencies, res.shapes):
        fl, ed, tw = participation(shape)
        out.append({"frequency_rad_s": 2.0 * math.pi * float(f_hz), "flap": fl, "edge": ed, "torsion": tw})
    return {"seconds": seconds, "cpu_seconds": cpu, "modes": out}


def families(modes):
    """(flap 1, flap 2, lag 1) [rad/s] by dominant participation."""
    flap = [m["frequency_rad_s"] for m in modes if m["flap"] >= max(m["edge"], m["torsion"])]
    edge = [m["frequency_rad_s"] for m in modes if m["edge"] > max(m["flap"], m["torsion"])]
    return flap[0], flap[1], edge[0]


def serve():
    import importlib.metadata
    print(json.dumps({"ready": True, "pybmodes": importlib.metadata.version("pybmodes"),
                      "numpy": np.__version__}), flush=True)
    for line in sys.stdin:
        req = json.loads(line)
        cmd = req.pop("cmd")
        if cmd == "quit":
            break
        if cmd == "deck":
            bmi = write_deck(req["dir"], req["blade"], req["elements"])
            ans = {"bmi": str(bmi), "ndofs": NESH * req["elements"]}
        elif cmd == "example":
            ans = {"bmi": example(req["name"])}
        elif cmd == "refined":
            key, caught = refined(req["bmi"], req["elements"])
            ans = {"bmi": key, "ndofs": NESH * req["elements"], "warnings": caught}
        elif cmd == "solve":
            ans = solve(req["bmi"], req["omega"], req.get("modes", 8), req.get("repeats", 1), req.get("api", False))
        else:
            ans = {"error": f"unknown command {cmd}"}
        print(json.dumps(ans), flush=True)


PAPER_BLADE = dict(length=8.178698, width=0.33528, thickness=0.033528, density=2699.23,
                   youngs_modulus=7.27777e10, poisson_ratio=0.3)      # a copy for --check only


def check(folder):
    for n in (10, 40, 160):
        bmi = str(write_deck(folder, PAPER_BLADE, n))
        for omega in (0.0, 27.02):
            r = solve(bmi, omega)
            print(n, omega, ["%.5f" % f for f in families(r["modes"])],
                  f"{1e3 * r['seconds'][0]:.2f} ms")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--check":
        check(sys.argv[2])
    else:
        serve()

"""PETSc options: defaults a solver wrapper owns, overridden by whatever the user gave.

A wrapper declares its defaults as a frozen mapping.  While it configures its
PETSc object, each default is inserted into the global options database only if
the user (command line, PETSC_OPTIONS) has not set that key; afterwards the
inserted defaults are removed again, so they cannot leak into another solver.
"""
from contextlib import contextmanager
from functools import lru_cache
from types import MappingProxyType

from petsc4py import PETSc


def frozen(d):
    """A read-only view of a defaults dict."""
    return MappingProxyType(dict(d))


def _text(value):
    if value is True or value is None:
        return ""
    if value is False:
        return "false"
    return str(value)


@contextmanager
def petsc_options(prefix, defaults):
    """Insert `defaults` under `prefix` where the user did not set them; yield the effective options."""
    opts = PETSc.Options()
    inserted = []
    effective = {}
    for key, value in defaults.items():
        name = prefix + key
        if not opts.hasName(name):
            opts.setValue(name, _text(value))
            inserted.append(name)
    for key in defaults:
        name = prefix + key
        effective[name] = opts.getString(name, "")
    try:
        yield effective
    finally:
        for name in inserted:
            opts.delValue(name)


def user_options(prefix=""):
    """All options currently in the database (those given by the user), optionally filtered by prefix."""
    allopts = PETSc.Options().getAll()
    return {k: v for k, v in allopts.items() if k.startswith(prefix)}


@contextmanager
def command_line_options(args):
    """PETSc/SLEPc command-line options (['-pep_type', 'linear', '-pep_view', ...]) in the database
    for the duration of a run; removed afterwards so an in-process caller starts clean."""
    opts = PETSc.Options()
    before = set(opts.getAll())
    if args:
        opts.insertString(" ".join(args))
    added = [k for k in opts.getAll() if k not in before]
    try:
        yield added
    finally:
        for k in added:
            opts.delValue("-" + k)


def _type_classes():
    """Option-name endings whose value names a PETSc/SLEPc type: (ending, what it names, the prefix of
    its names' macros in the headers, the petsc4py/slepc4py class listing them)."""
    from slepc4py import SLEPc
    return (("pc_factor_mat_solver_type", "MatSolverType", "MATSOLVER", PETSc.Mat.SolverType),
            ("ksp_type", "KSP type", "KSP", PETSc.KSP.Type), ("pc_type", "PC type", "PC", PETSc.PC.Type),
            ("snes_type", "SNES type", "SNES", PETSc.SNES.Type), ("st_type", "SLEPc ST type", "ST", SLEPc.ST.Type),
            ("eps_type", "SLEPc EPS type", "EPS", SLEPc.EPS.Type), ("pep_type", "SLEPc PEP type", "PEP", SLEPc.PEP.Type))


#: macros of the same prefix that name something else (line searches, initial guesses, GAMG variants)
_OTHER_MACROS = ("SNESLINESEARCH", "SNESMS", "KSPGUESS", "PCGAMG", "PCMG", "PCFIELDSPLIT")


@lru_cache(maxsize=None)
def _header_names(prefix):
    """The type names #defined as {prefix}NAME "name" in the PETSc and SLEPc headers of this build, where
    they are installed: the names petsc4py's lists lack (PETSc 3.18's SNES newtontrdc) are valid too."""
    import glob
    import os
    import re
    import petsc4py
    petsc = petsc4py.get_config()["PETSC_DIR"]
    slepc = petsc.replace("petscdir", "slepcdir").replace("/petsc", "/slepc")
    pattern = re.compile(r'#define\s+(%s[A-Z0-9_]*)\s+"([A-Za-z0-9_]+)"' % prefix)
    names = set()
    for folder in (os.path.join(petsc, "include"), os.path.join(slepc, "include")):
        for path in glob.glob(os.path.join(folder, "*.h")):
            with open(path, errors="replace") as f:
                names.update(v for m, v in pattern.findall(f.read()) if not m.startswith(_OTHER_MACROS))
    return names


def invalid_types(names):
    """(option, value, what it must be, the usual values) for each of the option names (as
    PETSc.Options().getAll() keys, no dash) that selects a solver, preconditioner, spectral
    transformation or factorisation package by a name PETSc/SLEPc does not know (petsc4py's and
    slepc4py's lists and the build's headers) — checked before anything is computed, whether or not the
    scene configures that solver (PETSc itself would only fail once the solver is set up, at every speed)."""
    given = PETSc.Options().getAll()
    out = []
    for name in names:
        for ending, what, prefix, listing in _type_classes():
            if name == ending or name.endswith("_" + ending):
                listed = sorted({v for k, v in vars(listing).items() if not k.startswith("_") and isinstance(v, str)})
                if given.get(name) not in listed and given.get(name) not in _header_names(prefix):
                    out.append((name, given.get(name), what, listed))
                break
    return out


#: option-name endings whose value must be a number, and what it is: the eigen solvers' targets, the
#: tolerances and the counts of the solvers rotblade configures
_NUMBER_ENDINGS = ((("eps_target", "pep_target"), "a real number (the eigen solver's target)", False),
                   (("_rtol", "_atol", "_stol", "_tol", "_divergence_tolerance"), "a real number (a tolerance)", False),
                   (("_max_it", "_max_funcs", "_nev", "_ncv", "_mpd", "_restart"), "an integer (a count)", True))


def _is_number(text, integer):
    """A number as Python reads it; not PETSc's words for a default ("default", "decide"), which its SNES
    takes for an iteration count and then stops without a converged reason (error 77, PETSc 3.18)."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        return False
    return not integer or value.is_integer()       # inf and nan are no count (int() of them raises)


def invalid_numbers(names):
    """(option, value, what it must be) for each of the option names (PETSc.Options().getAll() keys) that takes
    a number (_NUMBER_ENDINGS) and was given something else (-pep_target abc, -equilibrium_snes_atol 1e-x):
    refused before anything is computed, where PETSc would fail only once the solver is set up, at every speed."""
    given = PETSc.Options().getAll()
    out = []
    for name in names:
        for endings, what, integer in _NUMBER_ENDINGS:
            if name.endswith(endings) and not _is_number(given.get(name), integer):
                out.append((name, given.get(name), what))
                break
    return out


#: prefixes of the options rotblade's solvers read (the fallback where PETSc cannot be asked)
SOLVER_PREFIXES = ("equilibrium_", "eps_", "pep_", "st_", "mat_", "ksp_", "pc_")


def _petsc_used():
    """PETSc's own record of which options were read (PetscOptionsUsed), or None where it cannot
    be reached: petsc4py has no binding for it, so it is called in the libpetsc petsc4py loaded."""
    import ctypes
    try:
        with open("/proc/self/maps") as f:
            libs = sorted({line.split()[-1] for line in f if "/libpetsc" in line and ".so" in line})
        lib = ctypes.CDLL(libs[0])
        fn = lib.PetscOptionsUsed
    except (OSError, IndexError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_int)]
    fn.restype = ctypes.c_int

    def used(name):
        flag = ctypes.c_int(0)
        return fn(None, name.encode(), ctypes.byref(flag)) == 0 and bool(flag.value)
    return used


def unused_options(names):
    """Those of the option names (as PETSc.Options().getAll() keys, no dash) that no PETSc object
    read during the run: a typo, or an option for a solver the scene never configured (e.g.
    -pep_type on beams only, which take the dense path).  Where PETSc cannot be asked, the names
    outside SOLVER_PREFIXES."""
    used = _petsc_used()
    if used is None:
        return [n for n in names if not n.startswith(SOLVER_PREFIXES)]
    return [n for n in names if not used(n)]

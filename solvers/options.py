"""PETSc options: defaults a solver wrapper owns, overridden by whatever the user gave.

A wrapper declares its defaults as a frozen mapping.  While it configures its
PETSc object, each default is inserted into the global options database only if
the user (command line, PETSC_OPTIONS) has not set that key; afterwards the
inserted defaults are removed again, so they cannot leak into another solver.
"""
from contextlib import contextmanager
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
    """Option-name endings whose value names a PETSc/SLEPc type, and that type's class."""
    from slepc4py import SLEPc
    return (("pc_factor_mat_solver_type", "MatSolverType", PETSc.Mat.SolverType),
            ("ksp_type", "KSP type", PETSc.KSP.Type), ("pc_type", "PC type", PETSc.PC.Type),
            ("snes_type", "SNES type", PETSc.SNES.Type), ("st_type", "SLEPc ST type", SLEPc.ST.Type),
            ("eps_type", "SLEPc EPS type", SLEPc.EPS.Type), ("pep_type", "SLEPc PEP type", SLEPc.PEP.Type))


def invalid_types(names):
    """(option, value, what it must be, the allowed values) for each of the option names (as
    PETSc.Options().getAll() keys, no dash) that selects a solver, preconditioner, spectral
    transformation or factorisation package by a name PETSc/SLEPc does not know — checked before
    anything is computed, whether or not the scene configures that solver (PETSc itself would only
    fail once the solver is set up, at every speed)."""
    given = PETSc.Options().getAll()
    out = []
    for name in names:
        for ending, what, kind in _type_classes():
            if name == ending or name.endswith("_" + ending):
                allowed = sorted({v for k, v in vars(kind).items() if not k.startswith("_") and isinstance(v, str)})
                if given.get(name) not in allowed:
                    out.append((name, given.get(name), what, allowed))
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

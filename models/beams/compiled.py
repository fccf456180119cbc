"""GEBT's point derivatives compiled: gebt_points.c, built once with the system's C compiler and loaded
with ctypes (issue 13: the numpy closed forms spend their time in a few hundred small array operations
per energy evaluation, interpreter overhead rather than arithmetic).

The library is built where dolfinx's JIT keeps its own (`$XDG_CACHE_HOME`, default ~/.cache), under
rotblade/, named by a hash of the source, the compiler and the flags: a changed source is a new file,
and concurrent builds (MPI ranks, batch workers) each write a file of their own and rename it into
place, so none waits for another.  Where no library can be had — no compiler, an unwritable cache,
`ROTBLADE_COMPILED=0` in the environment — `library()` returns None and GEBT keeps its numpy closed
forms: the same numbers to round-off (tests/test_gebt_oracle.py), only slower.  `reason()` says why.
"""
import ctypes
import hashlib
import os
import platform
import shutil
import subprocess
import tempfile
from pathlib import Path

SOURCE = Path(__file__).with_name("gebt_points.c")
FLAGS = ("-O3", "-std=c99", "-fPIC", "-shared")     # -O3: 0.78 × -O2's time (a GEBT energy)
#: a compile that takes longer than this is abandoned (the numpy path serves)
BUILD_TIMEOUT = 120.0

_state = {"lib": None, "tried": False, "reason": None}
_P, _I = ctypes.c_void_p, ctypes.c_int
_SIGNATURES = {
    "gebt_strain_elements": [_I, _I, _I, _P, _P, _P, _P, _I, _P, _P, _P, _P, _I, _P, _P],
    "gebt_centrifugal_elements": [_I, _P, _I, _P, _P, _P, _P, _P, _P, _I, _P, _P, _I, _I, ctypes.c_double,
                                  _P, _P],
    "gebt_inertia_elements": [_I, _P, _I, _P, _P, _P, _P, _P, _P, _I, _P, _P, _I, _P],
    "gebt_material_tangent": [_I, _P, _P],
    "gebt_strains": [_I, _P, _P],
}


def cache_dir():
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "rotblade"


def _compiler():
    cc = os.environ.get("CC") or "cc"
    return shutil.which(cc.split()[0]) and cc


def _build(cc):
    text = SOURCE.read_bytes()
    tag = hashlib.sha256(b"\0".join([text, cc.encode(), " ".join(FLAGS).encode(),
                                     platform.machine().encode()])).hexdigest()[:16]
    target = cache_dir() / f"gebt_points-{tag}.so"
    if target.exists():
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=target.name + ".", dir=target.parent)
    os.close(fd)
    try:
        subprocess.run(cc.split() + list(FLAGS) + ["-o", tmp, str(SOURCE)], check=True, capture_output=True,
                       timeout=BUILD_TIMEOUT, stdin=subprocess.DEVNULL)
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return target


#: ROTBLADE_COMPILED's values (read as PETSc reads a boolean; unset is on)
SETTING_ON, SETTING_OFF = ("1", "true", "yes", "on"), ("0", "false", "no", "off")


def setting_error():
    """One line if ROTBLADE_COMPILED holds neither an on nor an off value (bad input: the command line
    refuses it before anything is computed, library() raises it), else None."""
    raw = os.environ.get("ROTBLADE_COMPILED")
    if raw is None or raw.strip().lower() in SETTING_ON + SETTING_OFF:
        return None
    return (f"environment variable ROTBLADE_COMPILED={raw!r}: neither on ({', '.join(SETTING_ON)}) "
            f"nor off ({', '.join(SETTING_OFF)})")


def library():
    """The loaded library (its functions typed), or None (see reason()); ValueError for a
    ROTBLADE_COMPILED that is neither on nor off."""
    bad = setting_error()
    if bad:
        raise ValueError(bad)
    if _state["tried"]:
        return _state["lib"]
    _state["tried"] = True
    if os.environ.get("ROTBLADE_COMPILED", "1").strip().lower() in SETTING_OFF:
        _state["reason"] = "ROTBLADE_COMPILED is off"
        return None
    cc = _compiler()
    if not cc:
        _state["reason"] = "no C compiler (cc, or $CC) on the PATH"
        return None
    try:
        lib = ctypes.CDLL(str(_build(cc)))
        for name, args in _SIGNATURES.items():
            getattr(lib, name).argtypes = args
            getattr(lib, name).restype = None
    except (OSError, subprocess.SubprocessError, AttributeError) as exc:
        detail = getattr(exc, "stderr", None)
        _state["reason"] = f"could not build {SOURCE.name}: " + (
            detail.decode(errors="replace").strip().splitlines()[0] if detail else str(exc))
        return None
    _state["lib"] = lib
    return lib


def reason():
    """Why library() is None (None if it is not, or was not asked yet)."""
    return _state["reason"]


def pointer(a):
    """The address of a C-contiguous float64/int32 array for the library (None: NULL)."""
    return None if a is None else a.ctypes.data

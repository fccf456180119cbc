"""GEBT's compiled point derivatives (models/beams/compiled.py, gebt_points.c): the speed they buy must not
change a result, and where they cannot be had the numpy closed forms serve without a word of difference.
Their agreement with the jets, operator by operator, is tests/test_gebt_oracle.py's."""
import numpy as np
import pytest

from rotblade.examples import OMEGA0, paper_model
from rotblade.models.beams import compiled
from rotblade.models.spec import Effects
from rotblade.study import SpeedSolver


def _frequencies(use_compiled, omega, **kw):
    m = paper_model("gebt", effects=Effects(), resolution=4, degree=3, **kw)
    m.compiled = use_compiled
    res = SpeedSolver(m, 6).solve(omega, None)
    return np.array([md.frequency_rad_s for md in res.modes]), res.equilibrium["iterations"]


@pytest.mark.parametrize("omega", [OMEGA0, 3 * OMEGA0])
@pytest.mark.parametrize("law", ["svk", "linear"])
def test_a_speed_is_the_same_compiled_or_not(omega, law):
    """The paper blade's 6 frequencies at ω0 and 3 ω0 (Newton from rest, Coriolis on): compiled and numpy
    agree to 1e-10 relative (issue 13's bar for the beams), in as many Newton iterations."""
    assert compiled.library() is not None, compiled.reason()
    f1, it1 = _frequencies(True, omega, sectional_law=law)
    f0, it0 = _frequencies(False, omega, sectional_law=law)
    assert it1 == it0
    assert np.max(np.abs(f1 - f0) / f0) <= 1e-10


@pytest.fixture
def fresh(monkeypatch, tmp_path):
    """library() as in a new process, its cache in tmp_path."""
    monkeypatch.setattr(compiled, "_state", {"lib": None, "tried": False, "reason": None})
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return monkeypatch, tmp_path


def test_built_into_the_cache_named_by_its_source(fresh):
    monkeypatch, tmp = fresh
    assert compiled.library() is not None, compiled.reason()
    built = list((tmp / "cache" / "rotblade").iterdir())
    assert len(built) == 1 and built[0].name.startswith("gebt_points-") and built[0].suffix == ".so"


@pytest.mark.parametrize("fault, why", [
    ({"ROTBLADE_COMPILED": "0"}, "ROTBLADE_COMPILED is off"),
    ({"CC": "/nonexistent/cc"}, "no C compiler"),
    ({"CC": "false"}, "could not build gebt_points.c"),
    ("cache is a file", "could not build gebt_points.c"),
])
def test_without_the_library_the_numpy_forms_serve(fresh, fault, why):
    """No library (switched off, no compiler, a compiler that fails, an unwritable cache): library() is
    None with the reason, nothing raises, and GEBT gives the compiled path's frequencies."""
    monkeypatch, tmp = fresh
    if fault == "cache is a file":
        (tmp / "cache").write_text("not a folder\n")
    else:
        for k, v in fault.items():
            monkeypatch.setenv(k, v)
    assert compiled.library() is None
    assert why in compiled.reason()
    f0, _ = _frequencies(True, OMEGA0)                  # asks for it, gets the numpy forms
    monkeypatch.setattr(compiled, "_state", {"lib": None, "tried": False, "reason": None})
    monkeypatch.delenv("ROTBLADE_COMPILED", raising=False)
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp / "other"))
    assert compiled.library() is not None, compiled.reason()
    f1, _ = _frequencies(True, OMEGA0)
    assert np.max(np.abs(f1 - f0) / f0) <= 1e-10


@pytest.mark.parametrize("value, on", [("1", True), ("On", True), (" yes", True), ("off", False), ("FALSE", False)])
def test_the_switch_reads_on_and_off_values_and_refuses_others(fresh, value, on):
    """ROTBLADE_COMPILED: the boolean spellings, any case; any other value is an error naming the variable
    and the values allowed (the command line's exit 2: tests/test_faults.py), not silently "on"."""
    monkeypatch, _ = fresh
    monkeypatch.setenv("ROTBLADE_COMPILED", value)
    assert compiled.setting_error() is None
    assert (compiled.library() is not None) == on
    monkeypatch.setattr(compiled, "_state", {"lib": None, "tried": False, "reason": None})
    monkeypatch.setenv("ROTBLADE_COMPILED", "maybe")
    with pytest.raises(ValueError, match=r"ROTBLADE_COMPILED='maybe': neither on \(1, true, yes, on\) nor off"):
        compiled.library()


@pytest.mark.parametrize("elements", [8, 32])
def test_finer_meshes_agree_to_their_round_off_bound(elements):
    """On finer meshes the lowest frequency is known only to ε‖K‖∞/(ω₁²‖M‖∞) (3.9e-8 at 8 cubic elements,
    6.2e-7 at 32: axial stiffness against the first flap's): any two orders of the same arithmetic differ
    within it (compiled and numpy measured 2.5e-9 and 3.6e-8 at Ω = 0), whatever their agreement at the
    paper's 72 DOFs."""
    out = {}
    for use in (True, False):
        m = paper_model("gebt", effects=Effects(), resolution=elements, degree=3)
        m.compiled = use
        res = SpeedSolver(m, 6).solve(0.0, None)
        out[use] = np.array([md.frequency_rad_s for md in res.modes])
    K, _, M = m.operators(0.0)
    bound = np.finfo(float).eps * np.abs(K).sum(1).max() / np.abs(M).sum(1).max() / out[False] ** 2
    assert np.all(np.abs(out[True] - out[False]) / out[False] <= bound)

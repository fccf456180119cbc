"""Known limitations are warnings of the run (rotblade/limits.py): each appears exactly where the scene
is in the regime, on stderr before computing and in results.json, and nowhere else."""
import json

import pytest

from conftest import run_cli
from rotblade.examples import paper_scene, write_toml
from rotblade.limits import _locked_modulus_excess, regime_warnings
from rotblade.scene import parse

GEBT = {"name": "gebt", "type": "gebt", "resolution": 4, "degree": 3}

#: (id, scene changes, the phrase of the warning, or None: no warning)
LIMIT_CASES = [
    ("paper-blade-beams-clamped", {"model": [GEBT, {"name": "el", "type": "ancf_elastic_line", "resolution": 10},
                                             {"name": "ap", "type": "ancf_plate", "resolution": 10}]}, None),
    ("ancf-root-of-the-paper", {"model": [{"name": "el", "type": "ancf_elastic_line", "resolution": 10,
                                           "root_constraints": "paper"}]}, "tends to a pin"),
    ("ancf-continuum-nu-0.3", {"model": [{"name": "ac", "type": "ancf_continuum", "resolution": 10}]},
     "Poisson locking"),
    ("ancf-continuum-nu-0", {"model": [{"name": "ac", "type": "ancf_continuum", "resolution": 10}],
                             "effects": {"poisson": False}}, None),
    ("ancf-plate-narrow", {"model": [{"name": "ap", "type": "ancf_plate", "resolution": 10}],
                           "blade": {"width": 0.005 * 8.178698}}, "lag) bending locks"),
    ("ancf-plate-narrow-refined", {"model": [{"name": "ap", "type": "ancf_plate", "resolution": 100}],
                                   "blade": {"width": 0.005 * 8.178698}}, None),
    ("solid-q2-nu-0.49", {"model": [{"name": "s", "type": "solid3d", "degree": 2, "resolution": [10, 2, 1]}],
                          "material": {"poisson_ratio": 0.49}}, "volumetric locking"),
    ("solid-q3-nu-0.49", {"model": [{"name": "s", "type": "solid3d", "degree": 3, "resolution": [10, 2, 1]}],
                          "material": {"poisson_ratio": 0.49}}, None),
    ("plate-3d-law", {"model": [{"name": "p", "type": "plate", "degree": 2, "resolution": [10, 2],
                                 "thickness_law": "3d"}]}, "thickness locking"),
    ("gebt-linear-law", {"model": [dict(GEBT, sectional_law="linear")]}, "falls short"),
    ("gebt-linear-law-at-rest", {"model": [dict(GEBT, sectional_law="linear")],
                                 "rotation": {"speed_fractions": [0.0]}}, None),
    ("20-omega0-before-computing", {"model": [GEBT], "rotation": {"speed_fractions": [0.0, 20.0]}}, None),
]


@pytest.mark.parametrize("case", LIMIT_CASES, ids=[c[0] for c in LIMIT_CASES])
def test_warning_exactly_in_its_regime(case):
    _, changes, phrase = case
    found = regime_warnings(parse(paper_scene(**changes)))
    if phrase is None:
        assert found == []
    else:
        assert len(found) == 1 and phrase in found[0], found


def test_locked_modulus_excess_is_the_measured_factor():
    # the ANCF continuum's columns are ×1.1602–1.1612 the GEBT's at ν = 0.3 (40 elements,
    # docs/notes/beams-tables.md); the closed form gives 1.16024
    assert 1 + _locked_modulus_excess(0.3) == pytest.approx(1.1607, abs=6e-4)


def test_the_run_says_it_and_results_json_records_it(tmp_path):
    raw = paper_scene(model=[{"name": "ac", "type": "ancf_continuum", "resolution": 4}],
                      rotation={"speed_fractions": [0.0]}, output={"modes": 3})
    r = run_cli(["run", str(write_toml(tmp_path / "s.toml", raw)), "--out", str(tmp_path / "o"), "--quiet"])
    assert r.returncode == 0, r.stderr
    lines = [l for l in r.stderr.splitlines() if l.startswith("rotblade: warning:")]
    assert len(lines) == 1 and "Poisson locking" in lines[0]
    doc = json.loads((tmp_path / "o" / "results.json").read_text())
    assert len(doc["warnings"]) == 1 and "Poisson locking" in doc["warnings"][0]


@pytest.mark.parametrize("through, advice", [(2, "fewer elements through the thickness (resolution has 2"),
                                             (1, "use the plate or a beam model")])
def test_ill_conditioning_advice_fits_the_mesh(through, advice):
    """A solid far too thin for double precision (h/L = 2.5e-5) is refused, and the advice applies to
    the mesh at hand: fewer elements through the thickness only where there is more than one."""
    from rotblade.examples import run_study
    st = run_study(paper_scene(blade={"thickness": 2.5e-5 * 8.178698}, effects={"poisson": False},
                               rotation={"speed_fractions": [0.0]}, output={"modes": 2},
                               model=[{"name": "s", "type": "solid3d", "degree": 2, "resolution": [10, 1, through]}]))
    (failure,) = st.failures
    assert "ill-conditioned" in failure.error and advice in failure.error, failure.error

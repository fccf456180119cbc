"""The image build (docker/Dockerfile) installs the package layer before the tree is copied in: it makes
the package folders empty from pyproject's [tool.setuptools.package-dir] alone.  A package listed in
`packages` but not mapped there (rotblade.readers, once) stops setuptools with "package directory ...
does not exist", and the image does not build; `./do.sh test` on a checkout cannot see it."""
import re
import subprocess
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _setuptools():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def test_every_package_is_mapped_to_its_folder():
    cfg = _setuptools()
    assert set(cfg["packages"]) == set(cfg["package-dir"])
    for package, folder in cfg["package-dir"].items():
        assert (ROOT / folder / "__init__.py").is_file(), (package, folder)


def test_the_dockerfile_makes_every_package_folder():
    """The Dockerfile's own sed command, run on pyproject.toml, names every mapped folder."""
    dockerfile = (ROOT / "docker" / "Dockerfile").read_text()
    command = re.search(r"mkdir -p \$\((sed .*? pyproject\.toml)\)", dockerfile).group(1)
    folders = subprocess.run(["sh", "-c", command], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout.split()
    assert sorted(folders) == sorted(_setuptools()["package-dir"].values())

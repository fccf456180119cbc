#!/bin/sh
# Install rotblade's prerequisites from Debian and the package itself into a venv.
#
#   scripts/install.sh [VENV]        (default VENV: .venv in the checkout)
#
# Idempotent: packages already present are not reinstalled, an existing venv is
# reused, and the editable install is redone only when pyproject.toml changed.
# Debian 12 (dolfinx 0.5.2) and Debian 13 (dolfinx 0.9.0) are both supported.
set -eu

here=$(cd "$(dirname "$0")/.." && pwd)
venv=${1:-"$here/.venv"}

# Everything numerical comes from Debian: its dolfinx is built against its numpy.
# libopenblas0-serial: Debian's optimised BLAS/LAPACK, one thread, taken by numpy, scipy, PETSc and
# MUMPS through the libblas.so.3/liblapack.so.3 alternatives instead of the reference BLAS that the
# packages above pull in (measured by bench/blas.py: docs/results/blas.md).
pkgs="python3-dolfinx-real python3-petsc4py-real python3-slepc4py-real python3-mpi4py
python3-numpy python3-scipy python3-matplotlib python3-pytest python3-venv python3-pip
python3-setuptools python3-wheel openmpi-bin libopenblas0-serial
python3-h5py python3-meshio"

missing=""
for p in $pkgs; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done

if [ -n "$missing" ]; then
    if [ "$(id -u)" -ne 0 ]; then
        echo "rotblade: missing Debian packages; run as root:" >&2
        echo "  apt-get update && apt-get install -y$missing" >&2
        exit 1
    fi
    echo "rotblade: installing Debian packages:$missing"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q
    # shellcheck disable=SC2086
    apt-get install -y -q --no-install-recommends $missing
fi

if [ ! -x "$venv/bin/python" ]; then
    echo "rotblade: creating venv $venv on /usr/bin/python3 (system site packages)"
    /usr/bin/python3 -m venv --system-site-packages "$venv"
fi

stamp="$venv/.rotblade-installed"
want=$(cat "$here/pyproject.toml" | cksum)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
    echo "rotblade: installing the package (editable) into $venv"
    # No build isolation, no dependencies: pip must never fetch or replace numpy,
    # petsc4py, mpi4py or dolfinx; setuptools and wheel are Debian's.
    "$venv/bin/python" -m pip install -q --no-build-isolation --no-deps --no-index -e "$here"
    echo "$want" > "$stamp"
fi

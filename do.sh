#!/bin/sh
# rotblade's one entry point (needs only /bin/sh, so it works on a fresh Debian):
#
#   ./do.sh demo            install what is missing, run the default study (scenes/maqueda2007.toml) into out/
#   ./do.sh test [ARGS]     install what is missing, run the test suite (ARGS go to pytest)
#   ./do.sh tables          reproduce Tables 2-5 of Maqueda et al. (2007) into out/
#   ./do.sh install         only install
#
# Installing is idempotent: a second run installs nothing (see scripts/install.sh).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
venv=${ROTBLADE_VENV:-"$here/.venv"}
cmd=${1:-}
[ $# -gt 0 ] && shift
sh "$here/scripts/install.sh" "$venv"
cd "$here"
case "$cmd" in
    demo)    exec "$venv/bin/rotblade" run scenes/maqueda2007.toml --out "${ROTBLADE_OUT:-out}" "$@" ;;
    test)    exec "$venv/bin/python" -m pytest -m "not slow" "$@" ;;
    tables)  exec "$venv/bin/rotblade" tables --out "${ROTBLADE_OUT:-out}" "$@" ;;
    install) ;;
    *)       echo "usage: ./do.sh demo|test|tables|install" >&2; exit 2 ;;
esac

# rotblade on Debian 13 trixie (dolfinx 0.9.0), installed by scripts/install.sh exactly as
# ./do.sh does it. The build context is the top of the checkout (see docker/README.md):
#
#   docker build -f docker/Dockerfile -t rotblade .
#   podman build --isolation chroot --storage-driver vfs --pull=never -f docker/Dockerfile -t rotblade .
#
#   mkdir -p out && docker run --rm -v "$PWD/out:/out" rotblade run scenes/maqueda2007.toml --out /out
#
# docker/Dockerfile.dockerignore keeps .git, .venv, out/ ... out of the image (BuildKit and
# buildah/podman read it; the legacy docker builder reads only a top-level .dockerignore).
#
# All metadata comes first and only three steps follow the big package layer: with the
# vfs storage driver every step on top of it copies the whole 2.2 GB root.
FROM debian:trixie-slim

# The user that runs rotblade. uid 1000 is the usual first host user, so a bind-mounted
# output directory made by `mkdir -p out` is writable without --user.
ARG ROTBLADE_UID=1000

# HOME and the caches: dolfinx compiles its forms (JIT, with gcc) into
# $XDG_CACHE_HOME/fenics on first use; matplotlib keeps its font list there. `--user
# UID:GID` (any uid, no passwd entry) works too: the cache is mode 1777, and the home 755
# because ffcx opens ~/.config/ffcx/ffcx_options.json and stops on "permission denied"
# (only a missing file is fine).
# Open MPI 5 inside one container: TCP between ranks on loopback only, which silences the
# per-rank "Unable to find reachable pairing between local and remote interfaces" (the
# container has lo and eth0); and `mpirun -n N` with N above the cores the container sees
# (--cpuset-cpus, a small VM) runs oversubscribed instead of refusing. Override with -e.
ENV HOME=/home/rotblade \
    XDG_CACHE_HOME=/home/rotblade/.cache \
    MPLCONFIGDIR=/home/rotblade/.cache/matplotlib-config \
    LANG=C.UTF-8 \
    OMPI_MCA_btl_tcp_if_include=lo \
    PRTE_MCA_rmaps_default_mapping_policy=:oversubscribe
# The repository, so that scenes/maqueda2007.toml resolves.
WORKDIR /opt/rotblade
ENTRYPOINT ["/opt/rotblade/.venv/bin/rotblade"]
CMD ["--help"]

RUN useradd --create-home --uid "$ROTBLADE_UID" --user-group --shell /bin/bash rotblade \
 && chmod 755 /home/rotblade \
 && install -d -m 1777 /home/rotblade/.cache \
 && install -d -o rotblade -g rotblade /opt/rotblade /out

# Debian packages and the venv, from install.sh and pyproject.toml alone: this layer (2-4
# min, nearly all of the image) is rebuilt only when one of the two changes, not on every
# code edit. install.sh ends with the editable install, and pip needs the package
# directories, so they are made empty here (from [tool.setuptools.package-dir]); that
# install is provisional (setuptools takes empty directories for namespace packages), so
# its stamp is removed and install.sh redoes it below, on the real tree.
COPY --chown=rotblade:rotblade scripts/install.sh /opt/rotblade/scripts/install.sh
COPY --chown=rotblade:rotblade pyproject.toml /opt/rotblade/pyproject.toml
RUN mkdir -p $(sed -n '/^\[tool\.setuptools\.package-dir\]/,/^\[/s/^"[^"]*" *= *"\([^"]*\)".*/\1/p' pyproject.toml) \
 && PIP_NO_CACHE_DIR=1 sh scripts/install.sh /opt/rotblade/.venv \
 && rm /opt/rotblade/.venv/.rotblade-installed \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /root/.cache \
 && chown -R rotblade:rotblade /opt/rotblade

COPY --chown=rotblade:rotblade . /opt/rotblade
USER rotblade
# install.sh again, as rotblade and on the real tree: the Debian packages and the venv are
# there, so it only redoes the editable install (seconds, no network). Then a smoke test,
# which also fails when the ignore file was not applied (.git copied; a host .venv copied
# over the image's breaks the entry point's #! line).
RUN PIP_NO_CACHE_DIR=1 sh scripts/install.sh /opt/rotblade/.venv \
 && if [ -e .git ]; then \
        echo "the ignore file was not applied: copy docker/Dockerfile.dockerignore to .dockerignore" >&2; exit 1; fi \
 && .venv/bin/rotblade --help >/dev/null \
 && .venv/bin/python -c "import dolfinx, rotblade.cli; print('rotblade image: dolfinx', dolfinx.__version__)"

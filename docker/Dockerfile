# rotblade on Debian 13 (dolfinx 0.9). Minimal image: the same install script as ./do.sh.
#   docker build -f docker/Dockerfile -t rotblade .
#   docker run --rm -v "$PWD/out:/out" rotblade run scenes/maqueda2007.toml --out /out
FROM debian:trixie-slim
COPY . /opt/rotblade
RUN sh /opt/rotblade/scripts/install.sh /opt/rotblade/.venv && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/rotblade
ENTRYPOINT ["/opt/rotblade/.venv/bin/rotblade"]

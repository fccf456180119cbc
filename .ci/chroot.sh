#!/bin/bash
# shellcheck disable=SC2317  # functions inside the { } block are called, shellcheck cannot tell
# Debian release chroots for rotblade's CI (used by .ci/run; usable by hand).
#
#   .ci/chroot.sh build REL            build $CACHE/chroot-REL unless a complete one is there
#   .ci/chroot.sh run REL CMD [ARG..]  run CMD as root inside it, with /proc, /sys, /dev,
#                                      /dev/pts, /dev/shm and /tmp mounted, always unmounted after
#   .ci/chroot.sh shell REL            interactive shell inside it
#   .ci/chroot.sh path REL             print the chroot's path
#
# REL is a Debian codename (bookworm, trixie). CACHE is $ROTBLADE_CI_CACHE, default
# /var/cache/rotblade (outside any checkout). A chroot is complete when its marker
# file .rotblade-chroot exists; builds go to chroot-REL.tmp and are renamed at the
# end, so an interrupted build is never reused. Set ROTBLADE_CI_REBUILD=1 to force a
# rebuild, ROTBLADE_CI_MAX_AGE_DAYS (default 30) to refresh old chroots,
# ROTBLADE_CI_MIRROR for another mirror. One flock per chroot serializes builds and runs.
#
# The mounts are made inside a private mount namespace (unshare -m) when possible, so
# they are invisible outside and vanish even if this script is killed; the trap unmounts
# them in any case.
set -eu
# The whole script is one { ... } block: bash parses it completely before running
# it, so editing or replacing this file during a run cannot derail the run.
{

CACHE=${ROTBLADE_CI_CACHE:-/var/cache/rotblade}
MIRROR=${ROTBLADE_CI_MIRROR:-http://deb.debian.org/debian}
MAX_AGE_DAYS=${ROTBLADE_CI_MAX_AGE_DAYS:-30}
MARKER=.rotblade-chroot
# Added to minbase: make (the Makefile is the entry point); ca-certificates for https
# mirrors. Everything else is installed by the project's own scripts/install.sh.
INCLUDE=make,ca-certificates

log() { printf '[chroot] %s\n' "$*" >&2; }
die() { printf '[chroot] error: %s\n' "$*" >&2; exit 1; }

root_of() { printf '%s/chroot-%s' "$CACHE" "$1"; }

check_rel() {
    case "$1" in
        bookworm|trixie) ;;
        *) die "unsupported release '$1' (bookworm or trixie)";;
    esac
}

# Fail (never delete) when anything is mounted below $1: rm -rf through a bind mount
# of /dev would be a disaster.
assert_unmounted() {
    if awk -v r="$1" '$2 == r || index($2, r "/") == 1 {found=1} END {exit !found}' /proc/self/mounts; then
        die "something is still mounted under $1; refusing to delete it"
    fi
}

is_complete() {
    local root=$1
    [ -f "$root/$MARKER" ] || return 1
    if [ "${ROTBLADE_CI_REBUILD:-0}" = 1 ]; then
        log "ROTBLADE_CI_REBUILD=1: rebuilding $root"
        return 1
    fi
    if [ -n "$(find "$root/$MARKER" -mtime +"$MAX_AGE_DAYS" 2>/dev/null)" ]; then
        log "$root is older than $MAX_AGE_DAYS days: rebuilding"
        return 1
    fi
    return 0
}

do_build() {
    local rel=$1 root tmp t0
    root=$(root_of "$rel")
    if is_complete "$root"; then
        log "reusing $root ($(head -n1 "$root/$MARKER"))"
        return 0
    fi
    command -v debootstrap >/dev/null 2>&1 || {
        log "installing debootstrap on the host"
        DEBIAN_FRONTEND=noninteractive apt-get update -q
        DEBIAN_FRONTEND=noninteractive apt-get install -y -q debootstrap
    }
    tmp=$root.tmp
    assert_unmounted "$tmp"
    rm -rf --one-file-system "$tmp"
    log "debootstrap --variant=minbase $rel -> $tmp"
    t0=$(date +%s)
    if ! debootstrap --variant=minbase --include="$INCLUDE" "$rel" "$tmp" "$MIRROR" \
            >"$CACHE/debootstrap-$rel.log" 2>&1; then
        tail -n 30 "$CACHE/debootstrap-$rel.log" >&2
        die "debootstrap $rel failed (log: $CACHE/debootstrap-$rel.log)"
    fi
    log "debootstrap $rel took $(( $(date +%s) - t0 )) s"

    # apt sources: the release, its updates and its security archive.
    cat >"$tmp/etc/apt/sources.list" <<EOF
deb $MIRROR $rel main
deb $MIRROR $rel-updates main
deb http://deb.debian.org/debian-security $rel-security main
EOF
    # No recommends (install.sh passes --no-install-recommends anyway); no daemons
    # started by postinst scripts inside the chroot.
    printf 'APT::Install-Recommends "false";\nAPT::Install-Suggests "false";\n' \
        >"$tmp/etc/apt/apt.conf.d/90rotblade-ci"
    printf '#!/bin/sh\nexit 101\n' >"$tmp/usr/sbin/policy-rc.d"
    chmod 755 "$tmp/usr/sbin/policy-rc.d"
    mkdir -p "$tmp/work"

    assert_unmounted "$root"
    rm -rf --one-file-system "$root"
    mv "$tmp" "$root"
    printf '%s built %s by debootstrap %s from %s\n' "$rel" "$(date -u +%FT%TZ)" \
        "$(dpkg-query -W -f='${Version}' debootstrap 2>/dev/null || echo '?')" "$MIRROR" \
        >"$root/$MARKER"
    log "built $root"
}

# Inside the private mount namespace (or directly, without unshare): mount, run, unmount.
ns_run() {
    local root=$1; shift
    mounted=""   # global: the EXIT trap runs after this function has returned
    umount_all() {
        local m
        for m in ${mounted:-}; do    # most recent first
            umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || log "could not unmount $m"
        done
        mounted=""
    }
    trap umount_all EXIT
    trap 'exit 130' INT
    trap 'exit 143' TERM
    mnt() {  # mnt TARGET MOUNT-ARGS...
        local target=$root$1
        case " ${ROTBLADE_CI_SKIP_MOUNTS:-} " in   # for experiments only
            *" $1 "*) log "not mounting $1 (ROTBLADE_CI_SKIP_MOUNTS)"; return 0;;
        esac
        shift
        mkdir -p "$target"
        mount "$@" "$target"
        mounted="$target $mounted"
    }
    # resolv.conf for apt (copied, not bound: the host's may be a symlink).
    cp -L /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
    mnt /proc -t proc proc                       # ps, MPI, Python, /proc/self/*
    mnt /sys -t sysfs -o ro sysfs                # hwloc (Open MPI) reads the topology here
    mnt /dev --bind /dev                         # /dev/null, /dev/urandom, ...
    mnt /dev/pts --bind /dev/pts                 # ptys (Open MPI's launcher may ask for one)
    mnt /dev/shm -t tmpfs -o mode=1777,nosuid,nodev tmpfs   # POSIX shm/semaphores:
                                                 # multiprocessing and MPI shared memory
    mnt /tmp -t tmpfs -o mode=1777,nosuid,nodev tmpfs       # per-run, discarded after
    local rc=0
    env -i HOME=/root LANG=C.UTF-8 TERM="${TERM:-dumb}" \
        PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
        ${CI:+CI="$CI"} \
        ${OMPI_ALLOW_RUN_AS_ROOT:+OMPI_ALLOW_RUN_AS_ROOT="$OMPI_ALLOW_RUN_AS_ROOT"} \
        ${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:+OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="$OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"} \
        ${OMPI_MCA_rmaps_base_oversubscribe:+OMPI_MCA_rmaps_base_oversubscribe="$OMPI_MCA_rmaps_base_oversubscribe"} \
        ${PRTE_MCA_rmaps_default_mapping_policy:+PRTE_MCA_rmaps_default_mapping_policy="$PRTE_MCA_rmaps_default_mapping_policy"} \
        ${OMPI_MCA_btl_vader_single_copy_mechanism:+OMPI_MCA_btl_vader_single_copy_mechanism="$OMPI_MCA_btl_vader_single_copy_mechanism"} \
        ${PYTEST_ADDOPTS:+PYTEST_ADDOPTS="$PYTEST_ADDOPTS"} \
        DEBIAN_FRONTEND=noninteractive \
        chroot "$root" "$@" || rc=$?
    # Processes this run left behind inside the chroot (e.g. an MPI daemon) would keep
    # the mounts busy: end them, by pid, before unmounting.
    local p pids=""
    for p in /proc/[0-9]*; do
        [ "$(readlink "$p/root" 2>/dev/null)" = "$root" ] && pids="$pids ${p#/proc/}"
    done
    if [ -n "$pids" ]; then
        log "ending processes left in the chroot:$pids"
        # shellcheck disable=SC2086  # a list of pids
        kill $pids 2>/dev/null || true
        sleep 1
        # shellcheck disable=SC2086
        kill -9 $pids 2>/dev/null || true
    fi
    umount_all
    return $rc
}

do_run() {
    local rel=$1; shift
    local root
    root=$(root_of "$rel")
    [ -f "$root/$MARKER" ] || die "$root is not built (run: $0 build $rel)"
    [ $# -gt 0 ] || die "run: no command"
    if [ "${ROTBLADE_CI_NO_UNSHARE:-0}" != 1 ] && unshare --mount --propagation private true 2>/dev/null; then
        unshare --mount --propagation private -- "$0" _ns_run "$root" "$@"
    else
        ns_run "$root" "$@"
    fi
}

with_lock() {  # with_lock REL FUNCTION ARGS...: one user of a chroot at a time
    local rel=$1; shift
    mkdir -p "$CACHE"
    exec 9>"$CACHE/.lock-$rel"
    flock -w 3600 9 || die "timed out waiting for $CACHE/.lock-$rel"
    "$@"
}

[ "$(id -u)" -eq 0 ] || die "must run as root (debootstrap, mount, chroot)"
cmd=${1:-}; [ $# -gt 0 ] && shift
case "$cmd" in
    build) check_rel "${1:-}"; with_lock "$1" do_build "$1";;
    run)   check_rel "${1:-}"; rel=$1; shift; with_lock "$rel" do_run "$rel" "$@";;
    shell) check_rel "${1:-}"; with_lock "$1" do_run "$1" /bin/bash -l;;
    path)  check_rel "${1:-}"; root_of "$1"; echo;;
    _ns_run) ns_run "$@";;   # internal: already inside unshare, lock held by the parent
    *) sed -n '3,20p' "$0" >&2; exit 2;;
esac
exit
}

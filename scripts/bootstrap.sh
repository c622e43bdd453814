#!/bin/sh
# scripts/bootstrap.sh [build|test|bench] — installs the Debian 12 packages hydrorotor needs,
# only those missing (apt-get update + install once). Harmless when everything is there.
#   build: compiler and libraries (make, make run)
#   test:  build + clang-format, Node.js/npm and Chromium for the browser test, clang with its
#          libFuzzer runtime (libclang-rt-14-dev) for make fuzz
#   bench: test + wrk and nginx for the HTTP benchmark, python3-scipy for the paper F one,
#          libarpack2-dev for bench/bench_eig.c's comparison with ARPACK-NG (bench only)
# libpq-dev (build) is the PostgreSQL client library of `--db postgresql://…`; postgresql-15
# (test, bench) only provides the server binaries in /usr/lib/postgresql/15/bin with which
# tests/server/pg_cluster.c and scripts/pg_cluster.sh start their own throw-away clusters.
set -eu
set_name=${1:-build}

pkgs="gcc make libc6-dev binutils libmicrohttpd-dev libcjson-dev libsqlite3-dev sqlite3 \
liblapacke-dev libopenblas-dev libfftw3-dev libudunits2-dev libsodium-dev libpq-dev curl"
case "$set_name" in
build) ;;
test) pkgs="$pkgs clang-format nodejs npm chromium python3-yaml openssl clang libclang-rt-14-dev \
postgresql-15" ;;
bench) pkgs="$pkgs wrk nginx python3-scipy postgresql-15 libarpack2-dev" ;;
*) echo "bootstrap: unknown set '$set_name' (build, test, bench)" >&2; exit 2 ;;
esac

# A package counts as present when dpkg has it, or — for tools that other packagings also
# provide (NodeSource's nodejs bundles npm, which then conflicts with Debian's npm) — when
# its command is on PATH.
command_of() {
    case "$1" in
    npm) echo npm ;;
    nodejs) echo node ;;
    chromium) echo chromium ;;
    clang-format) echo clang-format ;;
    *) echo "" ;;
    esac
}
missing=""
for p in $pkgs; do
    c=$(command_of "$p")
    if [ -n "$c" ] && command -v "$c" >/dev/null 2>&1; then
        continue
    fi
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
[ -z "$missing" ] && exit 0

echo "bootstrap: installing$missing" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
# Debian's postgresql-15 creates and starts a system-wide "main" cluster on port 5432 when it
# is installed first. Nothing here uses one (the tests start their own on a Unix socket in a
# temp dir), so a fresh install creates none: postgresql-common reads this drop-in
# (createcluster.conf includes createcluster.d/). `pg_createcluster 15 main --start` makes one
# by hand. An existing PostgreSQL installation is left as it is.
case " $missing " in
*" postgresql-15 "*)
    $SUDO mkdir -p /etc/postgresql-common/createcluster.d
    echo "create_main_cluster = false # scripts/bootstrap.sh: hydrorotor's tests start their own" |
        $SUDO tee /etc/postgresql-common/createcluster.d/hydrorotor.conf >/dev/null ;;
esac
$SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
# shellcheck disable=SC2086
$SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends $missing >/dev/null

#!/bin/sh
# scripts/pg_cluster.sh — a throw-away PostgreSQL cluster for tests, benchmarks and trying
# `hydrorotor serve --db postgresql://…` by hand (issue 14). tests/server/pg_cluster.c runs
# this script, so the C tests and the shell share one set of settings.
#   bindir          print the directory of the PostgreSQL server binaries; exit 1 when absent
#   start DIR       initdb in DIR (new or empty), start on a Unix socket in DIR, no TCP
#                   (listen_addresses = ''), create database "hydrorotor", print its URL
#   url DIR         print the URL again: postgresql:///hydrorotor?host=DIR&user=hydrorotor
#   stop DIR [MODE] pg_ctl stop -m MODE (default fast); the data stays, `resume` restarts it
#   resume DIR      pg_ctl start on DIR's data again
#   psql DIR ARG... psql on database "hydrorotor" (unaligned, tuples only, stop on error);
#                   a -d DB among the ARGs picks another database of the cluster
#   destroy DIR     stop -m immediate when running, then remove DIR (only a DIR made by start)
# The binaries: $HYDROROTOR_PG_BINDIR, else Debian's /usr/lib/postgresql/<version>/bin (not on
# PATH; newest first), else initdb on PATH. initdb refuses to run as root: as root, the cluster
# belongs to $HYDROROTOR_PG_USER (default postgres, the account Debian's postgresql-common
# creates, else nobody) and its commands run as that user through setpriv (util-linux); DIR
# is chowned to it, so DIR's parent must be traversable (the C helper uses /tmp).
# Speed over durability, for throw-away data only: fsync, synchronous_commit and
# full_page_writes are off (a crash of the machine may corrupt the cluster, never a test's
# logic: a stopped or killed postgres still recovers from its WAL). HYDROROTOR_PG_DURABLE=1
# at start keeps PostgreSQL's durable defaults instead (the benchmark measures both).
set -eu

DB=hydrorotor
ROLE=hydrorotor
MARK=.hydrorotor-pg-cluster

die() { echo "pg_cluster: $*" >&2; exit 1; }

find_bindir() {
    for d in "${HYDROROTOR_PG_BINDIR:-}" $(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -t/ -k5 -rn); do
        [ -n "$d" ] || continue
        if [ -x "$d/initdb" ] && [ -x "$d/pg_ctl" ] && [ -x "$d/postgres" ] && [ -x "$d/psql" ]; then
            echo "$d"
            return 0
        fi
    done
    c=$(command -v initdb 2>/dev/null) || return 1
    d=$(dirname "$c")
    [ -x "$d/pg_ctl" ] && [ -x "$d/postgres" ] && [ -x "$d/psql" ] || return 1
    echo "$d"
}

# Run a server command as the cluster's owner (the owner of DIR when we are root).
as_owner() {
    if [ "$(id -u)" -eq 0 ]; then
        u=$(stat -c %U "$dir")
        setpriv --reuid="$u" --regid="$(id -g "$u")" --clear-groups -- "$@"
    else
        "$@"
    fi
}

url() { echo "postgresql:///$DB?host=$dir&user=$ROLE"; }

psql_db() {
    "$bin/psql" -X -q -A -t -v ON_ERROR_STOP=1 -h "$dir" -U "$ROLE" "$@"
}

cmd=${1:-}
[ -n "$cmd" ] || die "usage: pg_cluster.sh bindir | start|url|stop|resume|psql|destroy DIR"
if [ "$cmd" = bindir ]; then
    find_bindir
    exit $?
fi
[ $# -ge 2 ] || die "$cmd needs DIR"
dir=$2
shift 2
case "$dir" in /*) ;; *) dir=$(pwd)/$dir ;; esac
bin=$(find_bindir) || die "no PostgreSQL server binaries (apt-get install postgresql-15)"

case "$cmd" in
start)
    mkdir -p "$dir"
    [ -z "$(ls -A "$dir")" ] || die "$dir is not empty"
    # a Unix socket path holds at most 107 bytes: DIR/.s.PGSQL.5432
    [ ${#dir} -le 90 ] || die "$dir is too long for a Unix socket path"
    : >"$dir/$MARK"
    chmod 700 "$dir"
    if [ "$(id -u)" -eq 0 ]; then
        owner=${HYDROROTOR_PG_USER:-postgres}
        getent passwd "$owner" >/dev/null || owner=nobody
        chown "$owner:$(id -g "$owner")" "$dir" "$dir/$MARK"
    fi
    as_owner "$bin/initdb" -D "$dir/data" -U "$ROLE" -A trust -E UTF8 --locale=C --no-sync \
        >"$dir/initdb.log" 2>&1 || { cat "$dir/initdb.log" >&2; die "initdb failed"; }
    if [ "${HYDROROTOR_PG_DURABLE:-0}" = 1 ]; then
        sync="# HYDROROTOR_PG_DURABLE=1: fsync, synchronous_commit, full_page_writes as shipped"
    else
        sync="fsync = off
synchronous_commit = off
full_page_writes = off"
    fi
    cat >>"$dir/data/postgresql.conf" <<EOF
# scripts/pg_cluster.sh: socket only, in the cluster's own directory; throw-away data
listen_addresses = ''
unix_socket_directories = '$dir'
$sync
max_connections = 200
EOF
    as_owner "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 start >/dev/null ||
        { tail -n 20 "$dir/server.log" >&2; die "pg_ctl start failed"; }
    psql_db -d postgres -c "CREATE DATABASE $DB" >/dev/null
    url
    ;;
url) url ;;
stop) as_owner "$bin/pg_ctl" -D "$dir/data" -m "${1:-fast}" -w -t 60 stop >/dev/null ;;
resume)
    as_owner "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 start >/dev/null ||
        { tail -n 20 "$dir/server.log" >&2; die "pg_ctl start failed"; }
    ;;
psql) psql_db -d "$DB" "$@" ;;
destroy)
    [ -d "$dir" ] || exit 0
    [ -f "$dir/$MARK" ] || die "$dir was not made by pg_cluster.sh start; not removing it"
    if [ -f "$dir/data/postmaster.pid" ]; then
        as_owner "$bin/pg_ctl" -D "$dir/data" -m immediate -w -t 60 stop >/dev/null 2>&1 || true
    fi
    rm -rf "$dir"
    ;;
*) die "unknown command $cmd" ;;
esac

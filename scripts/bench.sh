#!/bin/sh
# scripts/bench.sh — the benchmarks of `make bench` (issues 2 and 3, "Benchmark").
#   1. $B/release/bench/run: Campbell sweep of examples/kaplan_45mw.json through the core API,
#      per-speed time against the bare LAPACK eigen-solve, and the two-thread speed-up.
#   2. HTTP load with wrk on loopback: GET /api/v1/units/{id} and POST of a tiny modal job (BENCH_ONLY=http)
#      against `$B/hydrorotor serve` (temporary database, free 127.0.0.1 port), beside nginx
#      serving a static file of the same size as the GET response, in the same run.
#   3. the job queue across processes (bench/bench_queue.py): jobs/s and Campbell speeds/s
#      for 1, 2 and 4 workers, PostgreSQL (throw-away cluster) beside SQLite, and the per-job
#      queue overhead against a tiny modal's own compute ($RUN's "queue" part).
#   4. chunks as tasks (bench/bench_queue.py BIN chunks): chunks per second of one 300-chunk
#      Campbell with 1, 2 and 4 worker processes on PostgreSQL beside SQLite's threads, with
#      the CPU per chunk (BENCH_ONLY=chunks runs only this part of the queue benchmarks).
# Prints figures and ratios only — never pass/fail on time. Exits non-zero only when something
# could not be run. Everything runs on 127.0.0.1 and is cleaned up on exit.
# Environment: B (build dir, default build), BENCH_SECONDS (default 10), BENCH_THREADS (wrk
# threads, default 2), BENCH_CONNECTIONS (default 32), BENCH_WORKERS (server workers, default 2),
# BENCH_QUEUE_MAX (server job-queue bound, default 1024: POSTs beyond it get 503). wrk is one
# address standing for many clients: the per-client job cap is off (--max-jobs-per-client 0).
set -eu

B=${B:-build}
SECS=${BENCH_SECONDS:-10}
WT=${BENCH_THREADS:-2}
WC=${BENCH_CONNECTIONS:-32}
WORKERS=${BENCH_WORKERS:-2}
QMAX=${BENCH_QUEUE_MAX:-1024}
BIN=$B/hydrorotor
RUN=$B/release/bench/run
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

tmp=$(mktemp -d "${TMPDIR:-/tmp}/hydrorotor-bench.XXXXXX")
srv_pid=""
ngx_pid=""
cleanup() {
    # only the processes this script started, by their pid
    if [ -n "$srv_pid" ]; then kill "$srv_pid" 2>/dev/null || true; wait "$srv_pid" 2>/dev/null || true; fi
    if [ -n "$ngx_pid" ]; then kill "$ngx_pid" 2>/dev/null || true; wait "$ngx_pid" 2>/dev/null || true; fi
    rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

die() { echo "bench: $*" >&2; exit 1; }

# A TCP port nobody listens on, for nginx (checked in /proc/net/tcp{,6}; LISTEN = state 0A).
port_busy() {
    hex=$(printf '%04X' "$1")
    cat /proc/net/tcp /proc/net/tcp6 2>/dev/null |
        awk -v h=":$hex" '$2 ~ h"$" && $4 == "0A" { f = 1 } END { exit f ? 0 : 1 }'
}
free_port() {
    p=$((20000 + ($$ * 7 + $1 * 131) % 30000))
    while port_busy "$p"; do p=$((p + 1)); done
    echo "$p"
}

# Wait until URL answers (any HTTP status), at most ~10 s.
wait_http() {
    i=0
    while [ $i -lt 100 ]; do
        if curl -s -o /dev/null --max-time 1 "$1"; then return 0; fi
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}

# Summarise one wrk run (its output in $2) under label $1: req/s and latency percentiles.
summarise() {
    awk -v label="$1" '
        /Requests\/sec:/ { rps = $2 }
        /^ +50%/ { p50 = $2 } /^ +75%/ { p75 = $2 } /^ +90%/ { p90 = $2 } /^ +99%/ { p99 = $2 }
        /Non-2xx or 3xx responses:/ { non2xx = $NF }
        /Socket errors:/ { sockerr = $0; sub(/^ +/, "", sockerr) }
        END {
            printf "%-28s %10s req/s   latency p50 %s  p75 %s  p90 %s  p99 %s", label, rps, p50, p75, p90, p99
            if (non2xx != "") printf "   non-2xx %s", non2xx
            if (sockerr != "") printf "   (%s)", sockerr
            printf "\n"
        }' "$2"
}
rps_of() { awk '/Requests\/sec:/ { print $2 }' "$1"; }

# ---- 1. numerics ----------------------------------------------------------------------------
echo "== numerics: Campbell sweep (core API) vs bare LAPACK, one and two threads =="
[ -x "$RUN" ] || die "$RUN is missing (make B=$B $RUN)"
# bench/bench_bifurcation.c writes the reduced paper F equations here for bench/scipy_rub.py.
export BENCH_RUB_EXPORT="$tmp/rub_export.txt"
"$RUN" examples/kaplan_45mw.json || echo "bench: numerics benchmark failed (exit $?)"

# ---- 1b. paper F: one speed of the bifurcation by scipy solve_ivp (DOP853), as a ratio ------
echo
echo "== paper F: one bifurcation speed, core vs scipy solve_ivp DOP853 (same equations, tolerances) =="
PY=${BENCH_PYTHON:-/usr/bin/python3}
if [ ! -s "$BENCH_RUB_EXPORT" ]; then
    echo "bench: no paper F export (the bifurcation benchmark did not run)"
elif ! "$PY" -c 'import scipy' 2>/dev/null; then
    echo "bench: $PY has no scipy (sh scripts/bootstrap.sh bench installs python3-scipy)"
else
    "$PY" bench/scipy_rub.py "$BENCH_RUB_EXPORT" || echo "bench: scipy comparison failed (exit $?)"
fi

# ---- 2. HTTP ----------------------------------------------------------------------------------
echo
echo "== HTTP: wrk -t$WT -c$WC -d${SECS}s on 127.0.0.1 =="
# part 2 as a function: BENCH_ONLY without "http" (e.g. BENCH_ONLY=eig) skips it, as parts 3, 4
http_part() {
[ -x "$BIN" ] || die "$BIN is missing (make B=$B $BIN)"
command -v wrk >/dev/null 2>&1 || die "wrk is not installed (sh scripts/bootstrap.sh bench)"
command -v curl >/dev/null 2>&1 || die "curl is not installed"
NGINX=$(command -v nginx 2>/dev/null || echo /usr/sbin/nginx)
[ -x "$NGINX" ] || die "nginx is not installed (sh scripts/bootstrap.sh bench)"

# Port 0: the kernel picks a free loopback port, the server writes it to --port-file.
"$BIN" serve --db "$tmp/bench.db" --listen 127.0.0.1:0 --port-file "$tmp/port" \
    --workers "$WORKERS" --queue-max "$QMAX" --max-jobs-per-client 0 >"$tmp/server.log" 2>&1 &
srv_pid=$!
i=0
while [ ! -s "$tmp/port" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
[ -s "$tmp/port" ] || { tail -5 "$tmp/server.log" >&2; die "server did not start"; }
port=$(tr -d ' \n' <"$tmp/port")
base="http://127.0.0.1:$port"
wait_http "$base/healthz" || { tail -5 "$tmp/server.log" >&2; die "server did not answer on $base"; }

# The unit read back by GET: the 45 MW Kaplan example. The unit the POSTed jobs run on: the
# 4-DOF 74 MVA generator (a tiny modal job, so the workers drain fast).
create_unit() {
    code=$(curl -s -o "$tmp/created.json" -D "$tmp/created.hdr" -w '%{http_code}' \
        -H 'Content-Type: application/json' --data-binary "@$1" "$base/api/v1/units")
    [ "$code" = 201 ] || { cat "$tmp/created.json" >&2; die "POST /api/v1/units gave $code for $1"; }
    tr -d '\r' <"$tmp/created.hdr" | awk 'tolower($1) == "location:" { n = split($2, a, "/"); print a[n] }'
}
get_id=$(create_unit examples/kaplan_45mw.json)
job_id=$(create_unit examples/generator_74mva.json)
[ -n "$get_id" ] && [ -n "$job_id" ] || die "no Location header in the POST /api/v1/units reply"

curl -s -o "$tmp/unit.json" "$base/api/v1/units/$get_id"
size=$(wc -c <"$tmp/unit.json" | tr -d ' ')
echo "GET /api/v1/units/$get_id: $size bytes; POST jobs on unit $job_id; $WORKERS workers"

# nginx: a static file of exactly the same size, in a temp prefix, no root paths.
mkdir -p "$tmp/nginx/www" "$tmp/nginx/logs"
# nginx started as root serves from its workers as an unprivileged user: let them read.
chmod 755 "$tmp" "$tmp/nginx" "$tmp/nginx/www"
head -c "$size" /dev/zero | tr '\0' ' ' >"$tmp/nginx/www/unit.json"
chmod 644 "$tmp/nginx/www/unit.json"
nport=$(free_port 2)
cat >"$tmp/nginx/nginx.conf" <<EOF
worker_processes $WORKERS;
pid $tmp/nginx/nginx.pid;
error_log $tmp/nginx/logs/error.log warn;
events { worker_connections 1024; }
http {
    access_log $tmp/nginx/logs/access.log;
    client_body_temp_path $tmp/nginx/body;
    proxy_temp_path $tmp/nginx/proxy;
    fastcgi_temp_path $tmp/nginx/fastcgi;
    uwsgi_temp_path $tmp/nginx/uwsgi;
    scgi_temp_path $tmp/nginx/scgi;
    types { application/json json; }
    server {
        listen 127.0.0.1:$nport;
        root $tmp/nginx/www;
    }
}
EOF
"$NGINX" -p "$tmp/nginx" -c "$tmp/nginx/nginx.conf" -e "$tmp/nginx/logs/error.log" \
    -g 'daemon off;' >"$tmp/nginx/logs/stdout.log" 2>&1 &
ngx_pid=$!
wait_http "http://127.0.0.1:$nport/unit.json" ||
    { cat "$tmp/nginx/logs/error.log" >&2; die "nginx did not start on port $nport"; }

cat >"$tmp/post.lua" <<'EOF'
-- POST a tiny modal job; count 202 (accepted) against 503 (queue full) and anything else.
wrk.method = "POST"
wrk.body = '{ "type": "modal", "speed_rpm": 257, "modes": 4 }'
wrk.headers["Content-Type"] = "application/json"
local threads = {}
function setup(thread) table.insert(threads, thread) end
function init(args) n202 = 0; n503 = 0; nother = 0 end
function response(status, headers, body)
    if status == 202 then n202 = n202 + 1
    elseif status == 503 then n503 = n503 + 1
    else nother = nother + 1 end
end
function done(summary, latency, requests)
    local a, b, c = 0, 0, 0
    for _, t in ipairs(threads) do
        a = a + t:get("n202"); b = b + t:get("n503"); c = c + t:get("nother")
    end
    io.write(string.format("POST statuses: 202 accepted %d, 503 queue full %d, other %d\n", a, b, c))
end
EOF

wrk -t"$WT" -c"$WC" -d"${SECS}s" --latency "$base/api/v1/units/$get_id" >"$tmp/get.txt" 2>&1 ||
    die "wrk GET failed: $(cat "$tmp/get.txt")"
wrk -t"$WT" -c"$WC" -d"${SECS}s" --latency "http://127.0.0.1:$nport/unit.json" >"$tmp/nginx.txt" 2>&1 ||
    die "wrk nginx failed: $(cat "$tmp/nginx.txt")"
wrk -t"$WT" -c"$WC" -d"${SECS}s" --latency -s "$tmp/post.lua" "$base/api/v1/units/$job_id/analyses" \
    >"$tmp/post.txt" 2>&1 || die "wrk POST failed: $(cat "$tmp/post.txt")"

summarise "GET  /api/v1/units/{id}" "$tmp/get.txt"
summarise "GET  nginx static ($size B)" "$tmp/nginx.txt"
summarise "POST /api/v1/units/{id}/analyses" "$tmp/post.txt"
grep '^POST statuses' "$tmp/post.txt" || true
g=$(rps_of "$tmp/get.txt")
n=$(rps_of "$tmp/nginx.txt")
awk -v g="$g" -v n="$n" 'BEGIN {
    if (n + 0 > 0) printf "GET/nginx: %.1f %% (target >= 50 %%)\n", 100 * g / n
    else print "GET/nginx: n/a (nginx gave no rate)" }'
}
case ",${BENCH_ONLY:-http}," in
*,http,*) http_part ;;
*) echo "(skipped: BENCH_ONLY=$BENCH_ONLY)" ;;
esac

# ---- 3. the job queue across processes ---------------------------------------------------------
echo
echo "== queue: 1, 2, 4 workers, PostgreSQL (serve --workers 0 + worker processes) and SQLite (serve --workers W) =="
case ",${BENCH_ONLY:-queue}," in *,queue,*) want_queue=1 ;; *) want_queue=0 ;; esac
compute=""
[ "$want_queue" = 0 ] ||
    compute=$(BENCH_ONLY=queue "$RUN" | sed -n 's/^queue: tiny modal compute \([0-9.]*\) ms.*/\1/p')
if [ "$want_queue" = 0 ]; then
    echo "(skipped: BENCH_ONLY=$BENCH_ONLY)"
elif [ -z "$compute" ]; then
    echo "bench: no tiny modal compute time from $RUN (BENCH_ONLY=queue)"
else
    echo "queue: tiny modal compute $compute ms (api_job without any queue, $RUN)"
    "$PY" bench/bench_queue.py "$BIN" "$compute" || echo "bench: queue benchmark incomplete (exit $?)"
fi

# ---- 4. chunks as tasks: one job's chunks on every worker process ---------------------------------
echo
echo "== chunks: one 300-chunk Campbell on 1, 2, 4 worker processes (PostgreSQL) and SQLite threads =="
case ",${BENCH_ONLY:-chunks}," in
*,chunks,*) "$PY" bench/bench_queue.py "$BIN" chunks || echo "bench: chunk benchmark incomplete (exit $?)" ;;
*) echo "(skipped: BENCH_ONLY=$BENCH_ONLY)" ;;
esac

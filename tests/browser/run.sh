#!/bin/sh
# tests/browser/run.sh — the real-browser dashboard test (issue 3), called by `make test`
# (scripts/run_tests.sh) from the repo root after the C tests. Installs playwright-core from
# the lockfile when node_modules is missing (never a browser: it drives Debian's
# /usr/bin/chromium), starts the server on a free loopback port with a temporary database,
# runs every *.test.mjs (dashboard, layout), stops the server. Ends with exactly one line "N passed, N failed"
# and exits non-zero on any failure. Screenshot: tests/browser/artifacts/dashboard.png.
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${HYDROROTOR_BIN:-build/asan/hydrorotor}
case "$bin" in /*) ;; *) bin="$root/$bin" ;; esac

tmp=""
pid=""
cleanup() {
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null
        i=0
        while kill -0 "$pid" 2>/dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
        kill -KILL "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
    fi
    pid=""
    [ -n "$tmp" ] && rm -rf "$tmp"
    tmp=""
}
trap cleanup EXIT
trap 'cleanup; exit 130' INT TERM

fail() {
    echo "browser: $*" >&2
    echo "0 passed, 1 failed"
    exit 1
}

[ -x "$bin" ] || fail "no server binary at $bin (build it first: make asan)"
[ -x "${CHROMIUM:-/usr/bin/chromium}" ] || fail "no chromium at ${CHROMIUM:-/usr/bin/chromium} (sh scripts/bootstrap.sh test)"
command -v node >/dev/null 2>&1 || fail "node not found (sh scripts/bootstrap.sh test)"
command -v curl >/dev/null 2>&1 || fail "curl not found (sh scripts/bootstrap.sh build)"

if [ ! -d "$here/node_modules/playwright-core" ] || [ ! -d "$here/node_modules/axe-core" ]; then
    echo "browser: installing playwright-core and axe-core (npm ci)" >&2
    (cd "$here" && npm ci --no-audit --no-fund >&2) || fail "npm ci in tests/browser failed"
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/hydrorotor-browser.XXXXXX") || fail "mktemp failed"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

# Port 0 lets the kernel pick a free loopback port; the server writes it to --port-file once
# it listens (no race with other tests on the machine).
(cd "$root" && exec "$bin" serve --db "$tmp/hydrorotor.db" --listen 127.0.0.1:0 \
    --port-file "$tmp/port" --web "$root/web" --workers 2) >"$tmp/server.log" 2>&1 &
pid=$!
port=""
i=0
while [ $i -lt 300 ]; do
    if [ -z "$port" ] && [ -s "$tmp/port" ]; then port=$(tr -dc 0-9 <"$tmp/port"); fi
    if [ -n "$port" ] && curl -sf -o /dev/null "http://127.0.0.1:$port/healthz"; then break; fi
    if ! kill -0 "$pid" 2>/dev/null; then port=""; break; fi
    sleep 0.1
    i=$((i + 1))
done
if [ -z "$port" ] || [ $i -ge 300 ]; then
    echo "browser: server log:" >&2
    tail -n 30 "$tmp/server.log" >&2
    port=""
fi
[ -n "$port" ] || fail "server did not start"

# Every *.test.mjs here (dashboard, layout, ...) against the same server; the counts add up.
rc=0
np=0
nf=0
for t in "$here"/*.test.mjs; do
    HYDROROTOR_URL="http://127.0.0.1:$port" timeout 600 node "$t" >"$tmp/test.out" 2>&1
    trc=$?
    grep -v -E '^[0-9]+ passed, [0-9]+ failed$' "$tmp/test.out"
    tline=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$tmp/test.out" | tail -n 1)
    [ -n "$tline" ] || tline="0 passed, 1 failed"
    tp=$(echo "$tline" | sed 's/ passed.*//')
    tf=$(echo "$tline" | sed 's/.*passed, \([0-9]*\) failed/\1/')
    [ $trc -ne 0 ] && [ "$tf" -eq 0 ] && tf=1 # died after a clean count: still a failure
    np=$((np + tp))
    nf=$((nf + tf))
    [ $trc -ne 0 ] && rc=$trc
done
line="$np passed, $nf failed"
if [ $rc -ne 0 ]; then
    echo "browser: server log (last 30 lines):"
    tail -n 30 "$tmp/server.log"
fi
# Access control (issue 11): auth.test.mjs runs its own server with tokens; counts add up.
HYDROROTOR_BIN="$bin" timeout 300 node "$here/auth.test.mjs" >"$tmp/auth.out" 2>&1
rc_a=$?
grep -v -E '^[0-9]+ passed, [0-9]+ failed$' "$tmp/auth.out"
aline=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$tmp/auth.out" | tail -n 1)
ap=$(echo "${aline:-0 passed, 1 failed}" | sed 's/ passed.*//')
af=$(echo "${aline:-0 passed, 1 failed}" | sed 's/.*passed, \([0-9]*\) failed/\1/')
[ $rc_a -ne 0 ] && [ "$af" -eq 0 ] && af=1
if [ -n "$line" ]; then
    line="$(($(echo "$line" | sed 's/ passed.*//') + ap)) passed, $(($(echo "$line" | sed 's/.*passed, \([0-9]*\) failed/\1/') + af)) failed"
fi
[ $rc_a -ne 0 ] && rc=1
cleanup
echo "$line"
[ "$nf" -eq 0 ] && [ $rc -eq 0 ]

#!/bin/sh
# scripts/run_tests.sh — what `make test` runs after building: the C test runner (unit and
# HTTP integration tests, ASan+UBSan build) and the browser test, then one closing line
# "N passed, N failed" summing both (CI reads it).
set -u
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
export HYDROROTOR_SRCDIR="$(pwd)"
export HYDROROTOR_BIN="$(pwd)/${B:-build}/asan/hydrorotor"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
LOGS="${B:-build}/test-logs"
mkdir -p "$LOGS"

${B:-build}/asan/tests/run "$@" >"$LOGS/unit.log" 2>&1
rc_c=$?
cat "$LOGS"/unit.log
line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$LOGS"/unit.log | tail -n 1)
pass=$(echo "${line:-0 passed, 1 failed}" | sed 's/ passed.*//')
failn=$(echo "${line:-0 passed, 1 failed}" | sed 's/.*passed, \([0-9]*\) failed/\1/')
[ "$rc_c" -ne 0 ] && [ "$failn" -eq 0 ] && failn=1   # crashed runner counts as a failure

if [ $# -eq 0 ] && [ -f tests/browser/run.sh ]; then
    sh tests/browser/run.sh >"$LOGS/browser.log" 2>&1
    rc_b=$?
    cat "$LOGS"/browser.log
    bline=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$LOGS"/browser.log | tail -n 1)
    bp=$(echo "${bline:-0 passed, 1 failed}" | sed 's/ passed.*//')
    bf=$(echo "${bline:-0 passed, 1 failed}" | sed 's/.*passed, \([0-9]*\) failed/\1/')
    [ "$rc_b" -ne 0 ] && [ "$bf" -eq 0 ] && bf=1
    pass=$((pass + bp))
    failn=$((failn + bf))
fi
echo "$pass passed, $failn failed"
[ "$failn" -eq 0 ]

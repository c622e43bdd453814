#!/bin/sh
# scripts/check_globals.sh LIB... — STYLE T1: no mutable objects (.data, .bss, .tbss) in the
# release core and api libraries. const tables live in .rodata / .data.rel.ro.
set -eu
fail=0
for lib in "$@"; do
    out=$(objdump -t "$lib" | awk '$0 ~ /[ \t]O[ \t]/ && ($0 ~ /[ \t]\.data[ \t]/ || $0 ~ /[ \t]\.bss[ \t]/ || $0 ~ /[ \t]\.tbss[ \t]/ || $0 ~ /[ \t]\.tdata[ \t]/) {print}')
    if [ -n "$out" ]; then
        echo "check-globals: mutable objects in $lib:"
        echo "$out"
        fail=1
    fi
done
[ "$fail" -eq 0 ] && echo "check-globals: ok"
exit "$fail"

#!/bin/sh
# scripts/check_layers.sh — STYLE L1/L2: includes point server -> api -> core only, are
# path-qualified, and each layer uses only its allowed system headers.
set -eu
fail=0
bad() { echo "check-layers: $1"; fail=1; }

for f in core/*.[ch]; do
    [ -e "$f" ] || continue
    grep -n '#include' "$f" | while IFS= read -r line; do
        case "$line" in
        *'"core/'*) ;;
        *'<lapacke.h>'* | *'<cblas.h>'* | *'<complex.h>'* | *'<fftw3.h>'*) ;;
        *'<'*'>'*)
            h=$(echo "$line" | sed 's/.*<\(.*\)>.*/\1/')
            case "$h" in
            assert.h | ctype.h | errno.h | float.h | inttypes.h | limits.h | math.h | stdarg.h | \
                stdatomic.h | stdbool.h | stddef.h | stdint.h | stdio.h | stdlib.h | string.h) ;;
            *) echo "check-layers: $f: core may not include <$h>: $line"; echo x >>"${TMPDIR:-/tmp}/cl.$$" ;;
            esac
            ;;
        *) echo "check-layers: $f: include must be path-qualified into core/: $line"; echo x >>"${TMPDIR:-/tmp}/cl.$$" ;;
        esac
    done
done
for f in $(find api -name '*.[ch]' | LC_ALL=C sort); do
    [ -e "$f" ] || continue
    if grep -nE '#include *"(server)/' "$f"; then bad "$f: api may not include server/"; fi
    if grep -nE '#include *<(microhttpd|sqlite3|pthread|unistd)\.h>' "$f"; then bad "$f: api may not include server-layer headers"; fi
    if grep -nE '#include *"[^/"]*"' "$f"; then bad "$f: include must be path-qualified"; fi
done
# The plot room (api/plot/, issue 13) draws stored result documents: it includes itself, the
# writers' helpers and core only, never an analysis (api/analysis/, the api/*_int.h seams).
for f in $(find api/plot -name '*.[ch]' 2>/dev/null | LC_ALL=C sort); do
    if grep -nE '#include *"api/' "$f" |
        grep -vE '"api/(plot\.h|plot/[a-z_]+\.h|buf\.h|units\.h|limits\.h)"'; then
        bad "$f: api/plot/ includes only api/plot.h, api/plot/*.h, api/buf.h, api/units.h, api/limits.h and core/ (plot -> analysis is not allowed)"
    fi
done
for f in server/*.[ch]; do
    [ -e "$f" ] || continue
    if grep -nE '#include *"[^/"]*"' "$f"; then bad "$f: include must be path-qualified"; fi
done
# api/ rooms (issue 13, api/README.md): an analysis family (api/analysis/<family>/) includes
# nothing of another family and nothing of the plot room; the common api/ modules include no
# family (only the table, api/analysis.c, sees them all). One exception, with its reason:
# calibration's model_comparison reads measured bearing loads through the measurement
# family's bearing_load job (api/analysis/calibration/calib_job.c).
for f in $(find api/analysis -name '*.[ch]' | LC_ALL=C sort); do
    fam=$(echo "$f" | cut -d/ -f3)
    foreign=$(grep -n '#include "api/analysis/' "$f" | grep -v "\"api/analysis/$fam/" || true)
    if [ "$f" = api/analysis/calibration/calib_job.c ]; then
        foreign=$(echo "$foreign" | grep -v 'api/analysis/measurement/meas_int.h' || true)
    fi
    if [ -n "$foreign" ]; then bad "$f: the $fam family includes another family: $foreign"; fi
    # the design report is a composite: it runs other analyses as jobs and embeds their plots
    # through the public api/plot.h (api/analysis/design/design_report.c)
    if grep -nE '#include "api/plot/' "$f" ||
        { [ "$f" != api/analysis/design/design_report.c ] && grep -n '#include "api/plot\.h"' "$f"; }; then
        bad "$f: an analysis includes the plot room"
    fi
done
for f in api/*.[ch]; do
    [ "$f" = api/analysis.c ] && continue
    if grep -n '#include "api/analysis/' "$f"; then bad "$f: a common api/ module includes an analysis family (only api/analysis.c does)"; fi
done
# core/api do no I/O (STYLE L3): look at the code without its comments.
for f in core/*.c $(find api -name '*.c' | LC_ALL=C sort); do
    [ -e "$f" ] || continue
    if gcc -fpreprocessed -dD -E -P "$f" 2>/dev/null | sed 's/"\([^"\\]\|\\.\)*"/""/g' |
        grep -nE '(^|[^A-Za-z0-9_])(printf|fprintf|puts|fputs|fopen|fwrite|getenv|clock_gettime|time|pthread_[a-z_]+|setlocale|exit|abort) *\(' |
        grep -vE '(sn|vsn)printf'; then
        bad "$f: core/ and api/ do no I/O, clocks, threads or exits (STYLE L3, E4)"
    fi
done
if [ -e "${TMPDIR:-/tmp}/cl.$$" ]; then rm -f "${TMPDIR:-/tmp}/cl.$$"; fail=1; fi
[ "$fail" -eq 0 ] && echo "check-layers: ok"
exit "$fail"

#!/bin/sh
# scripts/check_example_results.sh — every example request (examples/requests/*.json, run on
# the example unit whose file name is the longest prefix of the request's) gives the same
# result JSON and the same plots, to the byte, as the commit recorded in
# tests/golden/examples.sha256. It guards behaviour-preserving work (issue 13's api/ redesign):
# a refactor that changes one digit of one result fails here.
#   sh scripts/check_example_results.sh BIN            compare (CI)
#   sh scripts/check_example_results.sh BIN --update   rewrite the manifest (a deliberate change
#                                                      of results: say why in the commit)
# The digests are of this machine's build (LAPACK/BLAS rounding); see tests/golden/README.md.
set -eu
cd "$(dirname "$0")/.."
bin=${1:?usage: check_example_results.sh BIN [--update]}
mode=${2:-check}
manifest=tests/golden/examples.sha256
out=$(mktemp -d "${TMPDIR:-/tmp}/hr_golden.XXXXXX")
trap 'rm -rf "$out"' EXIT INT TERM
fails=0
for r in examples/requests/*.json; do
    b=$(basename "$r" .json)
    u=""
    for cand in examples/*.json; do
        c=$(basename "$cand" .json)
        case "$b" in "$c"_*) [ ${#c} -gt ${#u} ] && u=$c ;; esac
    done
    if [ -z "$u" ]; then
        echo "check-example-results: $r names no example unit" >&2
        fails=$((fails + 1))
        continue
    fi
    mkdir -p "$out/run/$b"
    if ! "$bin" analyze "examples/$u.json" "$r" -o "$out/run/$b/result.json" --svg "$out/run/$b/svg" \
        >"$out/$b.stdout" 2>"$out/$b.stderr"; then
        echo "check-example-results: $b failed:" >&2
        cat "$out/$b.stdout" >&2
        fails=$((fails + 1))
    fi
done
(cd "$out/run" && find . -type f | sed 's|^\./||' | LC_ALL=C sort |
    xargs sha256sum) >"$out/manifest"
if [ "$mode" = --update ]; then
    cp "$out/manifest" "$manifest"
    echo "check-example-results: wrote $manifest ($(wc -l <"$manifest") files)"
    exit "$fails"
fi
if ! diff -u "$manifest" "$out/manifest" >"$out/diff"; then
    echo "check-example-results: results differ from $manifest (- recorded, + now):" >&2
    grep '^[-+][0-9a-f]' "$out/diff" >&2 || true
    fails=$((fails + 1))
fi
[ "$fails" -eq 0 ] && echo "check-example-results: $(wc -l <"$manifest") results and plots identical"
exit "$fails"

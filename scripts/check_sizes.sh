#!/bin/sh
# scripts/check_sizes.sh — the size rules of api/ (api/README.md "Rules"): no file over 800
# lines; a function over 120 lines needs a comment right above it that says "long" and why it
# stays one function. A function is what clang-format lays out as a definition: a `{` alone in
# column 0 after its signature, closed by a `}` alone in column 0 (make format).
set -eu
max_file=800
max_fn=120
fail=0
for f in $(find api -name '*.[ch]' | LC_ALL=C sort); do
    n=$(wc -l <"$f")
    if [ "$n" -gt "$max_file" ]; then
        echo "check-sizes: $f: $n lines (at most $max_file)"
        fail=1
    fi
    awk -v f="$f" -v max="$max_fn" '
    { line[NR] = $0 }
    $0 == "{" { open = NR }
    $0 == "}" && open {
        # the signature starts at the first line in column 0 above the brace
        s = open - 1
        while (s > 1 && line[s] ~ /^[ \t]/) s--
        len = NR - s + 1
        if (len > max) {
            # the comment block right above the signature
            c = s - 1; why = 0
            if (c >= 1 && line[c] ~ /\*\/[ \t]*$/) {
                while (c >= 1) {
                    if (tolower(line[c]) ~ /(^|[^a-z])long([^a-z]|$)/) why = 1
                    if (line[c] ~ /\/\*/) break
                    c--
                }
            }
            if (!why) {
                name = line[s]
                for (k = s + 1; k < open && name !~ /\(/; k++) name = name " " line[k]
                printf "check-sizes: %s:%d: function of %d lines (at most %d) without a comment saying why it is long: %s\n", f, s, len, max, name
                bad = 1
            }
        }
        open = 0
    }
    END { exit bad }' "$f" || fail=1
done
[ "$fail" -eq 0 ] && echo "check-sizes: ok"
exit $fail

#!/bin/sh
# scripts/openapi.sh [--check] — api/openapi.yaml is the source of the contract; the server
# serves api/openapi.json, its JSON twin. Without arguments: regenerate the twin. With --check:
# fail when the twin is not the YAML's exact JSON rendering (CI runs this).
set -eu
py=/usr/bin/python3
[ -x "$py" ] || py=python3
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
"$py" - api/openapi.yaml "$tmp" <<'PY'
import json, sys, yaml
with open(sys.argv[1]) as f:
    doc = yaml.safe_load(f)
with open(sys.argv[2], "w") as f:
    json.dump(doc, f, indent=1, ensure_ascii=False)
    f.write("\n")
PY
if [ "${1:-}" = "--check" ]; then
    if ! "$py" -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1])) == json.load(open(sys.argv[2])) else 1)' "$tmp" api/openapi.json; then
        echo "check-openapi: api/openapi.json is out of date with api/openapi.yaml (run sh scripts/openapi.sh)"
        exit 1
    fi
    echo "check-openapi: ok"
else
    cp "$tmp" api/openapi.json
    echo "openapi: wrote api/openapi.json"
fi

#!/bin/sh
# scripts/openapi-lint.sh — lints api/openapi.yaml with the @redocly/cli that
# tests/openapi/package.json pins (package-lock.json fixes it to the byte; `npm ci` installs
# it into tests/openapi/node_modules when missing or out of date). Passes only with 0 errors
# and 0 warnings: the warnings accepted for this API are listed with their reasons in
# tests/openapi/.redocly.lint-ignore.yaml. CI runs it (.ci/run); locally `make lint-openapi`.
set -eu
cd "$(dirname "$0")/../tests/openapi"
# @redocly/cli 2.x runs on Node.js >= 20.19 (package.json "engines"); say so plainly.
if ! node -e 'const [a, b] = process.versions.node.split(".").map(Number); process.exit(a > 20 || (a === 20 && b >= 19) ? 0 : 1)'; then
    echo "lint-openapi: needs Node.js 20.19 or later (have $(node --version)); see tests/openapi/package.json" >&2
    exit 1
fi
want=$(node -e 'console.log(require("./package-lock.json").packages["node_modules/@redocly/cli"].version)')
have=$(node -e 'try{console.log(require("./node_modules/@redocly/cli/package.json").version)}catch(e){console.log("none")}')
if [ "$have" != "$want" ]; then
    npm ci --no-audit --no-fund --loglevel=error >&2
fi
out=$(mktemp)
trap 'rm -f "$out"' EXIT
# The CLI's exit status covers errors only; the totals in its JSON report cover both.
node_modules/.bin/redocly lint ../../api/openapi.yaml --config redocly.yaml --format=json \
    >"$out" 2>/dev/null || true
if ! node -e '
const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
const t = r.totals;
for (const p of r.problems)
    console.error(`  ${p.severity} ${p.ruleId}: ${p.message} at ${p.location.map(l => l.pointer).join(", ")}`);
console.log(`lint-openapi: @redocly/cli ${r.version}: ${t.errors} errors, ${t.warnings} warnings, ${t.ignored} accepted (tests/openapi/.redocly.lint-ignore.yaml)`);
process.exit(t.errors === 0 && t.warnings === 0 ? 0 : 1);
' "$out"; then
    echo "lint-openapi: failed (fix api/openapi.yaml, or accept a warning with its reason in tests/openapi/.redocly.lint-ignore.yaml)" >&2
    exit 1
fi

# tests/openapi/redocly.yaml — how scripts/openapi-lint.sh lints api/openapi.yaml with the
# pinned @redocly/cli (package.json here). The recommended rules apply as they are: the
# lint must end with 0 errors and 0 warnings. The few warnings that are right for this API
# are listed, one by one and each with its reason, in .redocly.lint-ignore.yaml beside this
# file; a new warning anywhere else fails the check.
extends:
  - recommended

# tests/openapi/.redocly.lint-ignore.yaml — the warnings of the recommended rules that are
# right for api/openapi.yaml, each with its reason. Anything not listed here fails
# scripts/openapi-lint.sh. The path key is relative to this directory (the script runs here).
../../api/openapi.yaml:
  # No licence has been chosen for hydrorotor: there is no SPDX identifier or URL to give,
  # and inventing one would misstate it.
  info-license-strict:
    - '#/info/license'
  # Plain GETs of fixed resources: no parameters and no body, so no request of the client
  # can be wrong; the only failure is the server's own (5xx, e.g. /healthz's 503 when the
  # database is down). A wrong method gives 405 on every path (components MethodNotAllowed).
  operation-4xx-response:
    - '#/paths/~1healthz/get/responses'
    - '#/paths/~1metrics/get/responses'
    - '#/paths/~1api~1v1~1openapi.json/get/responses'
    - '#/paths/~1/get/responses'
  # `required` inside `not`/`oneOf` names members the enclosing schema defines under
  # `properties` (from/to/steps, measurement_ids/measurements): they say "exactly one of",
  # and the rule only looks at the sub-schema itself, not at its parent.
  no-required-schema-properties-undefined:
    - '#/components/schemas/SweepParameter/allOf/1/oneOf/0/not/anyOf/0/required/0'
    - '#/components/schemas/SweepParameter/allOf/1/oneOf/0/not/anyOf/1/required/0'
    - '#/components/schemas/SweepParameter/allOf/1/oneOf/0/not/anyOf/2/required/0'
    - '#/components/schemas/PullSeparationRequest/oneOf/0/required/0'
    - '#/components/schemas/PullSeparationRequest/oneOf/1/required/0'
  # The 405 reply every path gives for a method it does not have (with Allow): no operation
  # returns it for its own method, so nothing refers to it; it is kept as its documentation.
  no-unused-components:
    - '#/components/responses/MethodNotAllowed'

openapi: 3.1.0
info:
  title: hydrorotor
  version: 1.0.0
  summary: Rotor dynamics of vertical hydropower units (Gustavsson 2008) as a service.
  description: |
    The contract of docs/API.md as OpenAPI 3.1. SI units everywhere; the only non-SI fields carry
    their unit in the name (`*_rpm`, `*_hz`, `*_deg`). Ids of units, jobs and measurements are
    positive integers. Timestamps are RFC 3339 UTC (`2026-12-14T07:18:02.123Z`). Errors are
    `application/problem+json` (RFC 9457) with `errors[]` naming offending fields by JSON
    Pointer. Request bodies are capped at 8 MiB (413; CSV measurement uploads 192 MiB). POST
    and PUT need `Content-Type: application/json` (415); a measurement upload may also be
    `text/csv`. Every response carries `X-Request-Id`.

    Analyses: `POST /api/v1/units/{id}/analyses` with one of the request bodies of
    `AnalysisRequest` (discriminated by `type`) queues a job; its result
    (`GET /api/v1/jobs/{jid}/result`) has the shape of the matching `*Result` schema, and
    `GET /api/v1/jobs/{jid}/plots/{plot}.svg` renders the plots listed per type on that route.
    Lists are envelopes (`{"units": [...], "total", "limit", "offset"}`,
    `{"jobs": [...], "limit", "offset"}`, `{"measurements": [...]}`).

    Access control and conventions (issue 11): once any API token exists, every `/api/v1/`
    operation (and `/metrics` unless `--metrics-open`) needs `Authorization: Bearer TOKEN`;
    any of them may answer 401 (`Unauthorized`, with `WWW-Authenticate: Bearer
    realm="hydrorotor"`), 403 (`Forbidden`, the role is too low: viewer = every GET,
    engineer = also units, measurements, analyses and cancel, admin = also deletes, tokens,
    audit), 429 (`TooManyRequests`, repeated wrong tokens from one address), 406
    (`NotAcceptable`) and 400 for an unknown query argument. Every list (units, jobs,
    measurements, tokens, audit) is paged by `limit`/`offset` with `total` and a
    `Link: <...>; rel="next"` header while rows follow. CORS only for `--cors-origin`
    origins; `OPTIONS` (preflight) answers 204.
  license:
    name: proprietary
servers:
  - url: http://127.0.0.1:8080
security:
  - bearer: []
  - {}
paths:
  /healthz:
    get:
      operationId: healthz
      summary: Liveness and database check
      security: []
      responses:
        "200":
          description: Up, database reachable
          content:
            application/json:
              schema:
                type: object
                required: [status]
                properties:
                  status: { type: string, const: ok }
                  database: { type: string }
                  engine: { type: string, enum: [sqlite, postgresql], description: "the storage engine (--db PATH or postgresql://...)" }
                  queue_depth: { type: integer, minimum: 0, description: "jobs waiting to be claimed" }
                  workers_seen: { type: integer, minimum: 0, description: "worker processes with a heartbeat in the last minute (SQLite: 1 when this process runs workers)" }
                  leases_expired: { type: integer, minimum: 0, description: "jobs claimed again after their worker's lease ran out (PostgreSQL)" }
                  warning: { type: string, description: "anonymous access off loopback (--allow-anonymous)" }
        "503":
          description: |
            The database cannot serve or keep what is accepted: unreachable, full, read-only,
            corrupt (a periodic quick check) or failing I/O; `reason` says which.
          headers:
            Retry-After: { $ref: "#/components/headers/RetryAfter" }
          content:
            application/json:
              schema:
                type: object
                required: [status, reason]
                properties:
                  status: { type: string, const: unavailable }
                  database: { type: string, const: error }
                  reason: { type: string, examples: ["database or disk is full"] }
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus text exposition
      description: |
        hydrorotor_http_requests_total{route,status} (counter), hydrorotor_jobs{state} (gauge),
        hydrorotor_queue_depth (gauge), hydrorotor_job_run_seconds_sum / _count (summary);
        the chunk tasks of the PostgreSQL queue: hydrorotor_chunks{state} (gauge: queued,
        running), hydrorotor_chunks_done_total, hydrorotor_chunk_leases_expired_total (counters).
        Needs a viewer token once tokens exist, unless the server runs with --metrics-open.
      responses:
        "200":
          description: Metrics
          content:
            text/plain:
              schema: { type: string }
        "401": { $ref: "#/components/responses/Unauthorized" }
  /api/v1/openapi.json:
    get:
      operationId: openapi
      summary: This document as JSON
      responses:
        "200":
          description: OpenAPI 3.1 document
          content:
            application/json:
              schema: { type: object }
  /api/v1/analyses:
    get:
      operationId: listAnalyses
      summary: The analysis types this server runs, with their plots
      description: |
        One entry per analysis type, in the order of the server's table of analyses
        (api/analysis.c): its family, a one-line summary, the plots its results offer (the
        `{plot}` names of GET /api/v1/jobs/{jid}/plots/{plot}.svg; some appear only when the
        result has their data), whether `?format=csv` gives a table, whether it reads stored
        measurement records, whether its request takes `bearings` (computed | typed) and
        whether it may run in chunks side by side. The dashboard builds its lists from it.
      responses:
        "200":
          description: the analyses
          content:
            application/json:
              schema: { $ref: "#/components/schemas/AnalysisCatalog" }
        "401": { $ref: "#/components/responses/Unauthorized" }
  /api/v1/units:
    post:
      operationId: createUnit
      summary: Store a unit (revision 1)
      description: |
        Any dimensional number of the unit may also be a `Quantity` string with its unit
        (`"1000 mm"`, `"150 MN/m"`, `"2.3 t"`, `"300 rpm"` for a `*_rpm` member), converted
        with UDUNITS-2 into the field's unit and stored as that number; a unit of the wrong
        dimension is refused at its pointer (422, "expected a length (m), got kg (a mass)").
        The reply's `warnings` lists values that are valid but implausible for a hydro unit
        (a shaft diameter over 10 m, a bearing stiffness outside 1e5-1e12 N/m, ...); they are
        stored as given.

        With `?from=ross` the body is a ROSS rotor file (the JSON of ROSS's `Rotor.save()`):
        it is converted (api/ross_import.c: shaft elements to sections, a tapered element to four
        uniform sections of equal mass, disks to rigid bodies, bearings and seals to bearings,
        coefficients at several speeds to a speed_table; node 0 is the top, z = ROSS's axial
        position) and stored as a unit; the reply's `warnings` also lists every ROSS element
        or field not mapped (`document: ross`, pointer into the ROSS file). A ROSS file that
        cannot be converted is a 422 with pointers into it. `hydrorotor import ross ROTOR.json
        -o UNIT.json` and `hydrorotor export ross UNIT.json -o ROTOR.json` convert offline.
      parameters:
        - { name: from, in: query, required: false, schema: { type: string, enum: [ross] }, description: "the body's format; 400 for another value" }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/Unit" }
      responses:
        "201":
          description: Stored
          headers:
            Location:
              description: /api/v1/units/{id}
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StoredUnit" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "413": { $ref: "#/components/responses/TooLarge" }
        "415": { $ref: "#/components/responses/MediaType" }
        "422": { $ref: "#/components/responses/Unprocessable" }
        "429": { $ref: "#/components/responses/TooManyRequests" }
    get:
      operationId: listUnits
      summary: List units
      parameters:
        - { name: limit, in: query, schema: { type: integer, minimum: 1, maximum: 1000, default: 100 } }
        - { name: offset, in: query, schema: { type: integer, minimum: 0, default: 0 } }
      responses:
        "200":
          description: Units in id order
          content:
            application/json:
              schema:
                type: object
                required: [units, total, limit, offset]
                properties:
                  units:
                    type: array
                    items: { $ref: "#/components/schemas/UnitSummary" }
                  total: { type: integer }
                  limit: { type: integer }
                  offset: { type: integer }
        "400": { $ref: "#/components/responses/BadRequest" }
  /api/v1/units/{id}:
    parameters:
      - { $ref: "#/components/parameters/UnitId" }
    get:
      operationId: getUnit
      summary: Latest revision, or ?revision=N
      parameters:
        - { name: revision, in: query, schema: { type: integer, minimum: 1 } }
        - { name: If-None-Match, in: header, schema: { type: string }, description: 'an ETag of the latest revision: 304 while it is still the latest' }
      responses:
        "200":
          description: The unit
          headers:
            ETag: { $ref: "#/components/headers/ETag" }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StoredUnit" }
        "304": { description: Not modified (If-None-Match names the latest revision) }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
    put:
      operationId: putUnit
      summary: Store a new revision (old revisions stay)
      description: Quantities and `warnings` as for createUnit.
      parameters:
        - { name: If-Match, in: header, schema: { type: string }, description: 'the ETag the change was based on; required with --require-if-match' }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/Unit" }
      responses:
        "200":
          description: The new revision
          headers:
            ETag: { $ref: "#/components/headers/ETag" }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StoredUnit" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "412": { $ref: "#/components/responses/PreconditionFailed" }
        "428": { $ref: "#/components/responses/PreconditionRequired" }
        "413": { $ref: "#/components/responses/TooLarge" }
        "415": { $ref: "#/components/responses/MediaType" }
        "422": { $ref: "#/components/responses/Unprocessable" }
    delete:
      operationId: deleteUnit
      summary: Delete the unit with its revisions, jobs, results and measurements
      responses:
        "204": { description: Deleted }
        "404": { $ref: "#/components/responses/NotFound" }
  /api/v1/units/{id}/analyses:
    parameters:
      - { $ref: "#/components/parameters/UnitId" }
    post:
      operationId: startAnalysis
      summary: Queue an analysis on the latest revision
      description: |
        The body is one of the request types of AnalysisRequest, chosen by `type`. Members not
        listed for the type are refused (422). Speeds are `speed_rpm`: one number (modal,
        static, transient, bearing_coefficients) or a range {from, to, steps} (campbell,
        unbalance_response, reduction, bifurcation, bearing_coefficients). Measurement analyses
        (bearing_load, spectrum, shaft_loads, bearing_identification, model_comparison,
        calibrate, pull_separation) take no speed: the record's own speed_rpm is used. A
        sweep gives its speed in `analysis.speed_rpm`. A request whose estimated work (members
        within their caps, but multiplied: revolutions x speeds x sweep points x model size)
        is over the server's cap is 422 with an error at each member that multiplies it; a
        running job past `serve --job-timeout` ends failed with a problem document saying so.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/AnalysisRequest" }
      responses:
        "202":
          description: Accepted; the job is durable
          headers:
            Location:
              description: /api/v1/jobs/{jid}
              schema: { type: string }
            Retry-After: { $ref: "#/components/headers/PollHint" }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Job" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "413": { $ref: "#/components/responses/TooLarge" }
        "415": { $ref: "#/components/responses/MediaType" }
        "422": { $ref: "#/components/responses/Unprocessable" }
        "429": { $ref: "#/components/responses/ClientCap" }
        "503": { $ref: "#/components/responses/QueueFull" }
  /api/v1/units/{id}/report:
    parameters:
      - { $ref: "#/components/parameters/UnitId" }
    get:
      operationId: getDesignReport
      summary: The design report of the latest revision (HTML), rendered by a worker
      description: |
        One self-contained, printable HTML page (inline SVG and print stylesheet, no external
        assets, no script): modal at rated speed, Campbell to runaway with separation margins,
        the undamped critical speed map, unbalance response and bearing loads, the unit
        drawing, the unit's id and revision and the hydrorotor version. The page is a
        `design_report` job (DesignReportRequest): 200 with the HTML when one has finished on
        the unit's current revision; else the queued or running one, or a new one, is
        answered 202 with its Location (poll it, then GET this again). A report that failed
        answers with its problem document (and the job's Location); `?refresh=1` queues a
        new report. A viewer's plain GET may queue the revision's one report; `refresh`
        needs the engineer role (it renders anew however often it is asked).
      parameters:
        - name: refresh
          in: query
          required: false
          schema: { type: integer, enum: [0, 1], default: 0 }
          description: 1 = render a new report even when one exists (engineer)
      responses:
        "200":
          description: The report
          content:
            text/html:
              schema: { type: string }
        "202":
          description: The report is being rendered
          headers:
            Location:
              description: /api/v1/jobs/{jid}
              schema: { type: string }
            Retry-After: { $ref: "#/components/headers/PollHint" }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Job" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "403": { $ref: "#/components/responses/Forbidden" }
        "404": { $ref: "#/components/responses/NotFound" }
        "422": { $ref: "#/components/responses/Unprocessable" }
        "429": { $ref: "#/components/responses/ClientCap" }
        "503": { $ref: "#/components/responses/QueueFull" }
  /api/v1/units/{id}/measurements:
    parameters:
      - { $ref: "#/components/parameters/UnitId" }
    post:
      operationId: storeMeasurement
      summary: Store a measurement record (JSON, or CSV with metadata in a "meta" part, a first comment line and/or query parameters)
      description: |
        A plain logger CSV (a header row of channel names, then data rows) is uploaded as
        `multipart/form-data` with two parts: `data`, the CSV, and `meta`, the record without
        samples (title, sample_rate_hz, channels describing every column, ...). For example
        `curl -F 'meta=@meta.json;type=application/json' -F 'data=@log.csv;type=text/csv'
        http://127.0.0.1:8080/api/v1/units/1/measurements`. Query parameters win over `meta`,
        `meta` over a first CSV line `# {json}`. What is missing is named (422 at /title,
        /sample_rate_hz, /channels; 400 for a multipart body without a `data` part).
      parameters:
        - { name: title, in: query, description: CSV uploads only; wins over the comment line, schema: { type: string } }
        - { name: time, in: query, schema: { type: string } }
        - { name: notes, in: query, schema: { type: string } }
        - { name: speed_rpm, in: query, schema: { type: number, minimum: 0 } }
        - { name: power_mw, in: query, schema: { type: number } }
        - { name: excitation, in: query, schema: { type: number, minimum: 0, maximum: 1.5 } }
        - { name: sample_rate_hz, in: query, schema: { type: number, exclusiveMinimum: 0 } }
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/Measurement" }
          text/csv:
            schema:
              type: string
              description: >
                Optional first line "# " + the metadata JSON (Measurement without samples;
                channels must describe every column), a header row of channel names (a first
                column t_s or time is ignored), then one row of numbers per sample.
          multipart/form-data:
            schema:
              type: object
              required: [data]
              properties:
                meta:
                  type: object
                  description: >
                    The record without samples (Measurement minus channels[].samples); required
                    unless the CSV starts with a "# {json}" line. Numbers may be Quantity strings.
                data:
                  type: string
                  description: the CSV, as for text/csv
            encoding:
              meta: { contentType: application/json }
              data: { contentType: text/csv }
      responses:
        "201":
          description: Stored
          headers:
            Location:
              description: /api/v1/measurements/{mid}
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/MeasurementMeta" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "413": { $ref: "#/components/responses/TooLarge" }
        "415": { $ref: "#/components/responses/MediaType" }
        "422": { $ref: "#/components/responses/Unprocessable" }
    get:
      operationId: listMeasurements
      summary: The unit's measurement records, oldest first
      responses:
        "200":
          description: List
          content:
            application/json:
              schema:
                type: object
                required: [measurements]
                properties:
                  measurements:
                    type: array
                    items: { $ref: "#/components/schemas/MeasurementSummary" }
        "404": { $ref: "#/components/responses/NotFound" }
  /api/v1/measurements/{mid}:
    parameters:
      - { $ref: "#/components/parameters/MeasurementId" }
    get:
      operationId: getMeasurement
      summary: Metadata with a decimated preview, or ?format=csv the raw data
      parameters:
        - { name: format, in: query, schema: { type: string, enum: [json, csv], default: json } }
      responses:
        "200":
          description: The record
          content:
            application/json:
              schema: { $ref: "#/components/schemas/MeasurementPreview" }
            text/csv:
              schema: { type: string, description: "# {metadata}, header t_s,<names>, one row per sample" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
    delete:
      operationId: deleteMeasurement
      summary: Delete the record
      responses:
        "204": { description: Deleted }
        "404": { $ref: "#/components/responses/NotFound" }
  /api/v1/jobs:
    get:
      operationId: listJobs
      summary: List jobs, newest first
      parameters:
        - { name: unit, in: query, schema: { type: integer, minimum: 1 } }
        - { name: status, in: query, schema: { $ref: "#/components/schemas/JobStatus" } }
        - { name: limit, in: query, schema: { type: integer, minimum: 1, maximum: 1000, default: 100 } }
        - { name: offset, in: query, schema: { type: integer, minimum: 0, default: 0 } }
      responses:
        "200":
          description: Jobs
          content:
            application/json:
              schema:
                type: object
                required: [jobs, total, limit, offset]
                properties:
                  jobs:
                    type: array
                    items: { $ref: "#/components/schemas/Job" }
                  total: { type: integer }
                  limit: { type: integer }
                  offset: { type: integer }
        "400": { $ref: "#/components/responses/BadRequest" }
  /api/v1/jobs/{jid}:
    parameters:
      - { $ref: "#/components/parameters/JobId" }
    get:
      operationId: getJob
      summary: A job
      responses:
        "200":
          description: The job
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Job" }
        "404": { $ref: "#/components/responses/NotFound" }
    delete:
      operationId: cancelJob
      summary: Cancel a queued (204, at once) or running job (202, at the next step)
      responses:
        "202":
          description: Cancellation requested; the job ends 'cancelled' at its next step
          headers:
            Retry-After: { $ref: "#/components/headers/PollHint" }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Job" }
        "204": { description: The queued job is cancelled }
        "404": { $ref: "#/components/responses/NotFound" }
        "409": { $ref: "#/components/responses/Conflict" }
  /api/v1/jobs/{jid}/result:
    parameters:
      - { $ref: "#/components/parameters/JobId" }
    get:
      operationId: getResult
      summary: The result JSON, or ?format=csv for a table
      description: |
        A result whose unit or request holds implausible values (see createUnit) has a member
        `warnings` (array of `Warning`); the computed values are unaffected.
      parameters:
        - { name: format, in: query, schema: { type: string, enum: [json, csv], default: json } }
      responses:
        "200":
          description: Result (shape per analysis type, docs/API.md)
          content:
            application/json:
              schema:
                description: the schema of the job's `type` (the job's `type` member says which)
                anyOf:
                  - { $ref: "#/components/schemas/ModalResult" }
                  - { $ref: "#/components/schemas/CampbellResult" }
                  - { $ref: "#/components/schemas/UnbalanceResponseResult" }
                  - { $ref: "#/components/schemas/StaticResult" }
                  - { $ref: "#/components/schemas/ReductionResult" }
                  - { $ref: "#/components/schemas/TransientResult" }
                  - { $ref: "#/components/schemas/BifurcationResult" }
                  - { $ref: "#/components/schemas/BearingCoefficientsResult" }
                  - { $ref: "#/components/schemas/BearingLoadResult" }
                  - { $ref: "#/components/schemas/SpectrumResult" }
                  - { $ref: "#/components/schemas/ShaftLoadsResult" }
                  - { $ref: "#/components/schemas/IdentificationResult" }
                  - { $ref: "#/components/schemas/SweepResult" }
                  - { $ref: "#/components/schemas/ModelComparisonResult" }
                  - { $ref: "#/components/schemas/CalibrateResult" }
                  - { $ref: "#/components/schemas/PullSeparationResult" }
                  - { $ref: "#/components/schemas/UcsResult" }
                  - { $ref: "#/components/schemas/FrfResult" }
                  - { $ref: "#/components/schemas/MassPropertiesResult" }
            text/csv:
              schema:
                type: string
                description: |
                  ?format=csv: a header row with the unit in each column name (SI, _rpm, _hz,
                  _deg), one row per speed / mode / sample (bearing_coefficients: per bearing
                  and speed; shaft_loads: one row per quantity; sweep: one row per grid point;
                  model_comparison, calibrate: measured and model rows per bearing;
                  pull_separation: one row per bearing and record).
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "409": { $ref: "#/components/responses/Conflict" }
  /api/v1/jobs/{jid}/plots/{plot}.svg:
    parameters:
      - { $ref: "#/components/parameters/JobId" }
      - name: plot
        in: path
        required: true
        description: |
          Plot names per analysis type (another name for the job's type is 404):
          modal: mode-shape (?mode=N), mode-orbits (?mode=N: the whirl orbit at every node in
          an oblique 3-D view of the shaft, arrowheads in the direction of whirl), root-locus
          (damping against natural frequency), s-plane (the eigenvalues, Re λ against Im λ;
          overdamped roots on the real axis);
          campbell: campbell (?fmax_hz= / ?fmax_rpm=: top of the frequency axis, default 1.5
          times the highest order line at the top speed; modes wholly above are named in the
          subtitle), stability and root-locus (?damping=log_decrement: δ instead of ζ),
          s-plane (the root locus proper: Re λ against Im λ of every tracked mode, speed as
          colour);
          unbalance_response: response, response-log, bearing-forces, support-response,
          support-forces (the last two only for a result with a non-empty "supports" member,
          i.e. a unit with bearing supports; 422 "the result has no supports" otherwise:
          support-response = each support's orbit major semi-axis (solid) and x, y amplitudes
          against speed; support-forces = the peak force each support puts on ground (solid)
          beside the peak force its bearing carries (dashed), and below their ratio, > 1 the
          bracket amplifies, < 1 it isolates);
          static: static-deflection;
          reduction: frequencies;
          transient: orbit, time-series, poincare, phase (titled "at N rpm", or for a run-up
          "(ramp A→B rpm)");
          bifurcation: bifurcation, contact-force;
          bearing_coefficients: bearing-coefficients (?mode=N: the N-th bearing of the result),
          pressure, bearing-layout (?mode=N: the N-th bearing, the first when N exceeds the
          bearings; T Fig 4 a: pads and pivots, the load direction and the journal centre at
          the result's highest speed, the radial clearance drawn exaggerated by the factor in
          the subtitle; 422 when the bearing has no "geometry" member, e.g. a result stored
          before it existed);
          bearing_load: load-orbit, load-time;
          spectrum: spectrum (one label per source — the same label within 2 df or 2 % on
          several channels is labelled once, "· N ch" — and only the 8 largest sources);
          bearing_identification: identification;
          shaft_loads: none (?format=csv table only);
          sweep: stability-map (two parameters with two values or more each; B Figs 11–14,
          D Figs 4–7: cells coloured by the margin max Re(λ), no-stationary-point and invalid
          cells marked, the stability boundary drawn heavy), sweep-lines (one parameter: the
          margin, the frequencies and, for static, e′ against the parameter); a one-parameter
          sweep has sweep-lines only (stability-map is 404); axes are titled with the
          parameter's name and unit ("generator rim offset (m)");
          model_comparison, calibrate: model-comparison (measured and model static load
          magnitude and 1x major semi-axis per bearing);
          pull_separation: pull-separation (A Fig 5: the quantity against excitation² with
          the line a + b E²);
          ucs: ucs (log-log critical speed against bearing stiffness per mode, the real
          bearings' kxx, kyy over the speed range overlaid);
          frf: frf (Bode: log amplitude and phase against frequency), frf-nyquist.
          mass_properties: mass-distribution (the mass above z along the shaft: sections
          as slopes, rigid bodies as labelled steps, the centre of gravity dashed).
        schema:
          type: string
          enum: [mode-shape, mode-orbits, root-locus, s-plane, campbell, stability, response, response-log,
                 bearing-forces, support-response, support-forces, static-deflection, frequencies, orbit, time-series, poincare,
                 phase, bifurcation, contact-force, bearing-coefficients, pressure,
                 bearing-layout, load-orbit, load-time, spectrum, identification,
                 stability-map, sweep-lines, model-comparison, pull-separation, ucs, frf,
                 frf-nyquist, mass-distribution]
    get:
      operationId: getPlot
      summary: Server-rendered SVG
      parameters:
        - name: mode
          in: query
          description: "mode-shape, mode-orbits: 1-based mode (default 1); bearing-coefficients, bearing-layout: 1-based bearing of the result"
          schema: { type: integer, minimum: 1 }
        - name: fmax_hz
          in: query
          description: "campbell (the campbell plot only; 400 on another plot): top of the frequency axis in Hz (400 when not a number in (0, 1e5])"
          schema: { type: number, exclusiveMinimum: 0, maximum: 100000 }
        - name: fmax_rpm
          in: query
          description: "campbell: top of the frequency axis in rpm (= fmax_hz × 60)"
          schema: { type: number, exclusiveMinimum: 0, maximum: 6000000 }
        - name: damping
          in: query
          description: "stability, root-locus of a campbell result (400 on another plot): the damping axis; log_decrement plots δ = 2πζ / √(1 − ζ²)"
          schema: { enum: [ratio, log_decrement], default: ratio }
      responses:
        "200":
          description: SVG 1.1
          content:
            image/svg+xml:
              schema: { type: string }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404":
          description: |
            Unknown job, a plot name the job's type does not have, or a plot that does not fit
            the result's shape (stability-map of a one-parameter sweep, sweep-lines of a
            two-parameter one)
          content:
            application/problem+json:
              schema: { $ref: "#/components/schemas/Problem" }
        "409": { $ref: "#/components/responses/Conflict" }
        "422":
          description: the stored result lacks what the plot draws (e.g. ?mode=N beyond the result's modes or bearings, a bearing without `geometry`)
          content:
            application/problem+json:
              schema: { $ref: "#/components/schemas/Problem" }
  /api/v1/whoami:
    get:
      operationId: whoami
      summary: The caller's token name and role (anonymous while no token exists)
      responses:
        "200":
          description: The principal
          content:
            application/json:
              schema:
                type: object
                required: [authenticated, name, role]
                properties:
                  authenticated: { type: boolean }
                  name: { type: [string, "null"] }
                  role: { type: string, enum: [viewer, engineer, admin] }
        "401": { $ref: "#/components/responses/Unauthorized" }
  /api/v1/tokens:
    get:
      operationId: listTokens
      summary: API tokens (admin); never the secret
      parameters:
        - { $ref: "#/components/parameters/Limit" }
        - { $ref: "#/components/parameters/Offset" }
      responses:
        "200":
          description: Tokens by name
          headers:
            Link: { $ref: "#/components/headers/LinkNext" }
          content:
            application/json:
              schema:
                type: object
                required: [tokens, total, limit, offset]
                properties:
                  tokens:
                    type: array
                    items: { $ref: "#/components/schemas/Token" }
                  total: { type: integer }
                  limit: { type: integer }
                  offset: { type: integer }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
    post:
      operationId: createToken
      summary: Create a token (admin); the secret is in this reply only
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [name, role]
              properties:
                name: { type: string, pattern: "^[A-Za-z0-9._-]{1,64}$" }
                role: { type: string, enum: [viewer, engineer, admin] }
                expires_days: { type: integer, minimum: 1, maximum: 3650 }
      responses:
        "201":
          description: Created
          content:
            application/json:
              schema:
                type: object
                required: [name, role, token]
                properties:
                  name: { type: string }
                  role: { type: string }
                  expires_days: { type: integer, description: 0 = never }
                  token: { type: string, description: "hr_ + 64 hex digits (256 random bits)" }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
        "409": { $ref: "#/components/responses/Conflict" }
        "422": { $ref: "#/components/responses/Unprocessable" }
  /api/v1/tokens/{name}:
    delete:
      operationId: revokeToken
      summary: Revoke a token (admin); the row stays, the name is not reused
      parameters:
        - { name: name, in: path, required: true, schema: { type: string } }
      responses:
        "204": { description: Revoked }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
        "404": { $ref: "#/components/responses/NotFound" }
  /api/v1/audit:
    get:
      operationId: listAudit
      summary: The audit log (admin), oldest first; every write and every 401/403
      parameters:
        - { name: since, in: query, schema: { type: string, format: date-time } }
        - { $ref: "#/components/parameters/Limit" }
        - { $ref: "#/components/parameters/Offset" }
      responses:
        "200":
          description: Audit rows (never updated or deleted)
          headers:
            Link: { $ref: "#/components/headers/LinkNext" }
          content:
            application/json:
              schema:
                type: object
                required: [audit, total, limit, offset]
                properties:
                  audit:
                    type: array
                    items: { $ref: "#/components/schemas/AuditRow" }
                  total: { type: integer }
                  limit: { type: integer }
                  offset: { type: integer }
        "400": { $ref: "#/components/responses/BadRequest" }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
  /:
    get:
      operationId: dashboard
      security: []
      summary: The dashboard (web/index.html); other files of web/ at /{file}
      responses:
        "200":
          description: HTML, served with Content-Security-Policy default-src 'self'
          content:
            text/html:
              schema: { type: string }
  /{file}:
    get:
      operationId: staticFile
      security: []
      summary: A file of the dashboard (fixed allowlist of web/)
      parameters:
        - { name: file, in: path, required: true, schema: { type: string, pattern: "^[A-Za-z0-9._-]+$" } }
      responses:
        "200": { description: The file }
        "404": { $ref: "#/components/responses/NotFound" }
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: "An API token (hydrorotor token create, or POST /api/v1/tokens)"
  parameters:
    Limit: { name: limit, in: query, schema: { type: integer, minimum: 1, maximum: 1000, default: 100 } }
    Offset: { name: offset, in: query, schema: { type: integer, minimum: 0, default: 0 } }
    UnitId: { name: id, in: path, required: true, schema: { type: integer, minimum: 1 } }
    JobId: { name: jid, in: path, required: true, schema: { type: integer, minimum: 1 } }
    MeasurementId: { name: mid, in: path, required: true, schema: { type: integer, minimum: 1 } }
  headers:
    RetryAfter:
      description: Seconds to wait before retrying
      schema: { type: integer }
    PollHint:
      description: Seconds until polling the job is worth it (1 + queued jobs per worker, at most 30)
      schema: { type: integer, minimum: 1, maximum: 30 }
    ETag:
      description: The unit's latest revision as an entity tag ("3")
      schema: { type: string }
    LinkNext:
      description: '<same list, next offset>; rel="next" while more rows follow'
      schema: { type: string }
  responses:
    BadRequest:
      description: Malformed JSON or query argument
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    NotFound:
      description: Unknown route or resource
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Conflict:
      description: The job is not in a state that allows this (no result yet, already finished)
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    TooLarge:
      description: Body larger than 8 MiB (CSV measurement uploads 192 MiB, 16 Mi samples)
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    MediaType:
      description: Content-Type is not application/json (nor text/csv or multipart/form-data for a measurement upload)
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Unprocessable:
      description: Well-formed but invalid; errors[] point at each field
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    QueueFull:
      description: The job queue is full
      headers:
        Retry-After: { $ref: "#/components/headers/RetryAfter" }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Unauthorized:
      description: No, unknown, expired or revoked token
      headers:
        WWW-Authenticate:
          schema: { type: string, const: 'Bearer realm="hydrorotor"' }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Forbidden:
      description: The token's role is too low for this operation
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    NotAcceptable:
      description: The Accept header names no type this resource has
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    PreconditionFailed:
      description: If-Match does not name the unit's latest revision (someone else changed it)
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    PreconditionRequired:
      description: The server runs with --require-if-match and the PUT has no If-Match
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    TooManyRequests:
      description: Too many wrong tokens from this address; wait Retry-After seconds
      headers:
        Retry-After: { $ref: "#/components/headers/RetryAfter" }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    ClientCap:
      description: |
        This client (its token, else its remote address) already holds its share: queued or
        running jobs (`serve --max-jobs-per-client`) or open connections per address
        (`--max-conns-per-client`)
      headers:
        Retry-After: { $ref: "#/components/headers/RetryAfter" }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    MethodNotAllowed:
      description: Wrong method for a known path; Allow lists the methods
      headers:
        Allow:
          schema: { type: string }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
  schemas:
    Problem:
      type: object
      required: [type, title, status]
      properties:
        type: { type: string, default: about:blank }
        title: { type: string }
        status: { type: integer }
        detail: { type: string }
        instance: { type: string }
        code: { type: string, description: "API_E_SCHEMA, SRV_E_NOT_FOUND, ..." }
        errors:
          type: array
          items:
            type: object
            required: [pointer, message]
            properties:
              pointer: { type: string, description: JSON Pointer into the request body }
              message: { type: string }
    Matrix2:
      type: array
      minItems: 2
      maxItems: 2
      items: { type: array, minItems: 2, maxItems: 2, items: { type: number } }
    Material:
      type: object
      required: [E, rho]
      properties:
        E: { type: number, exclusiveMinimum: 0, description: Pa }
        nu: { type: number }
        G: { type: number, exclusiveMinimum: 0, description: Pa (wins over nu) }
        rho: { type: number, minimum: 0, description: "kg/m^3; 0 = massless shaft" }
    Section:
      type: object
      required: [length, outer_diameter, material]
      properties:
        length: { type: number, exclusiveMinimum: 0 }
        outer_diameter: { type: number, exclusiveMinimum: 0 }
        inner_diameter: { type: number, minimum: 0, default: 0 }
        material: { type: string }
        elements: { type: integer, minimum: 1 }
    RigidBody:
      type: object
      required: [z, mass]
      properties:
        name: { type: string }
        z: { type: number }
        mass: { type: number, minimum: 0 }
        Jp: { type: number, minimum: 0 }
        Jt: { type: number, minimum: 0 }
        unbalance:
          type: object
          properties:
            eccentricity: { type: number, minimum: 0 }
            phase_deg: { type: number }
    Bearing:
      type: object
      required: [z]
      description: "k, c, m: N/m, N·s/m, kg, acting on the shaft's x, y at z (relative to the support's x, y when the bearing has a support)"
      properties:
        name: { type: string }
        z: { type: number, description: m from the shaft top }
        k: { $ref: "#/components/schemas/Matrix2" }
        c: { $ref: "#/components/schemas/Matrix2" }
        m: { $ref: "#/components/schemas/Matrix2" }
        speed_table:
          type: array
          items:
            type: object
            required: [speed_rpm, k]
            properties:
              speed_rpm: { type: number }
              k: { $ref: "#/components/schemas/Matrix2" }
              c: { $ref: "#/components/schemas/Matrix2" }
              m: { $ref: "#/components/schemas/Matrix2" }
        geometry:
          description: |
            a fluid-film bearing whose k, c (and m) are computed at each analysis speed
            (docs/MODEL.md §10). It may stand alone or beside typed coefficients (k with optional c,
            m; or speed_table), which are validated as without it; a request's "bearings"
            (BearingSource) chooses which set an analysis uses. k and speed_table exclude each
            other; c and m need k (beside a geometry without k they are refused: the geometry
            computes them)
          oneOf:
            - { $ref: "#/components/schemas/PlainBearingGeometry" }
            - { $ref: "#/components/schemas/TiltingPadGeometry" }
          discriminator: { propertyName: type }
        min_speed_rpm: { $ref: "#/components/schemas/BearingMinSpeed" }
        support: { $ref: "#/components/schemas/BearingSupport" }
    Unit:
      type: object
      required: [materials, shaft]
      properties:
        name: { type: string }
        description: { type: string, maxLength: 4096, description: free text (data sources); not used by the numerics }
        rated_speed_rpm: { type: number, exclusiveMinimum: 0 }
        operating_speed_range_rpm:
          type: object
          required: [min, max]
          additionalProperties: false
          description: "speeds the unit runs at continuously (0 < min <= max, holding rated_speed_rpm); Campbell separation margins (docs/separation_margins.md)"
          properties:
            min: { type: number, exclusiveMinimum: 0 }
            max: { type: number, exclusiveMinimum: 0 }
        runaway_speed_rpm: { type: number, exclusiveMinimum: 0, description: "speed with full gate and no load, at least rated_speed_rpm and operating_speed_range_rpm.max" }
        materials:
          type: object
          additionalProperties: { $ref: "#/components/schemas/Material" }
        shaft:
          type: object
          required: [sections]
          properties:
            theory: { type: string, enum: [timoshenko, euler-bernoulli], default: timoshenko }
            rotary_inertia:
              type: boolean
              default: true
              description: false drops the shaft elements' rotary inertia and with it their gyroscopic matrix (the thesis' simplest FE model with theory euler-bernoulli)
            mass:
              type: string
              enum: [consistent, lumped]
              default: consistent
              description: lumped puts half of each element's mass (and, with rotary_inertia, half its rho I L and rho Ip L) on each of its nodes
            sections:
              type: array
              items: { $ref: "#/components/schemas/Section" }
        rigid_bodies:
          type: array
          items: { $ref: "#/components/schemas/RigidBody" }
        bearings:
          type: array
          items: { $ref: "#/components/schemas/Bearing" }
        generator: { $ref: "#/components/schemas/Generator" }
        turbine: { $ref: "#/components/schemas/Turbine" }
        damping:
          type: object
          properties:
            mass_proportional: { type: number }
            stiffness_proportional: { type: number }
    Generator:
      type: object
      required: [hub_z, air_gap]
      properties:
        name: { type: string, description: display name; results call it "generator" }
        hub_z: { type: number, description: m }
        rim_height: { type: number, minimum: 0, description: m }
        rim_offset: { type: number, description: "m, rim centre below the hub" }
        air_gap: { type: number, exclusiveMinimum: 0, description: m }
        magnetic_pull: { $ref: "#/components/schemas/MagneticPull" }
        stator_eccentricity:
          type: object
          description: m
          properties:
            x: { type: number }
            y: { type: number }
    MagneticPull:
      type: object
      required: [model]
      description: |
        Give k_radial, or the machine data (stator_bore_radius, linear_current_density,
        pole_pairs; needs rim_height > 0), not both; k_radial is required unless model = none.
      properties:
        model: { type: string, enum: [none, linear, nonlinear] }
        law: { type: string, enum: [radial, componentwise] }
        k_radial: { type: number, minimum: 0, description: N/m }
        k_tangential: { type: number, description: N/m }
        stator_bore_radius: { type: number, exclusiveMinimum: 0, description: m }
        linear_current_density: { type: number, exclusiveMinimum: 0, description: A/m }
        pole_pairs: { type: integer, minimum: 1, maximum: 10000 }
    Turbine:
      type: object
      required: [z, radius, clearance, contact_stiffness]
      properties:
        name: { type: string, description: display name; results call it "turbine" }
        z: { type: number, description: m }
        radius: { type: number, exclusiveMinimum: 0, description: m }
        clearance: { type: number, exclusiveMinimum: 0, description: "m, radial gap to the discharge ring" }
        contact_stiffness: { type: number, minimum: 0, description: N/m }
        friction: { type: number, minimum: 0, description: Coulomb coefficient }
        lateral_force:
          type: object
          description: N
          properties:
            x: { type: number }
            y: { type: number }
        blades: { type: integer, minimum: 1, maximum: 1000, description: runner blades (blade-passing label of spectra) }
    StoredUnit:
      allOf:
        - { $ref: "#/components/schemas/Unit" }
        - type: object
          required: [id, revision, created_at, updated_at]
          properties:
            id: { type: integer }
            revision: { type: integer, description: this document's revision }
            latest_revision: { type: integer }
            created_at: { type: string, format: date-time }
            updated_at: { type: string, format: date-time, description: time of this revision }
            warnings:
              type: array
              description: in the replies to POST and PUT only (createUnit)
              items: { $ref: "#/components/schemas/Warning" }
            created_by: { type: [string, "null"], description: the token that created the unit }
    Quantity:
      type: string
      description: |
        A number, a space (optional) and a unit in UDUNITS-2 syntax: "600 mm", "150 MN/m",
        "2.3 t", "7.85 g/cm3", "30 mPa.s", "300 rpm", "31.4 rad/s", "0.5 kHz", "30 deg".
        Accepted wherever a unit, an analysis request (also a sweep's values, in the dimension
        of the unit field they set) or a measurement's metadata has a dimensional number; the
        server converts it and stores the number. Rotational speeds need an angle in their
        unit (rpm, rev/s, rad/s): UDUNITS-2 counts 1 Hz and 1/min as radians per time, not
        revolutions; frequencies (`*_hz`) refuse angular units.
      examples: ["1000 mm", "150 MN/m", "300 rpm"]
    Warning:
      type: object
      required: [document, pointer, message]
      properties:
        document: { type: string, enum: [unit, request, ross], description: "ross: an element or field of a ROSS rotor file (?from=ross) that was not mapped or was approximated" }
        pointer: { type: string, description: JSON Pointer into that document }
        value: { type: number, description: "the value, in the field's unit (plausibility warnings; absent for ross)" }
        message: { type: string, description: the plausible range and why }
    UnitSummary:
      type: object
      properties:
        id: { type: integer }
        name: { type: string }
        revision: { type: integer }
        created_at: { type: string, format: date-time }
        updated_at: { type: string, format: date-time }
    SpeedRange:
      type: object
      required: [from, to, steps]
      description: rpm; to > from
      properties:
        from: { type: number, minimum: 0 }
        to: { type: number }
        steps: { type: integer, minimum: 2, maximum: 1001, description: "speed points, both ends included" }
    AnalysisRequest:
      description: |
        Mesh size: every analysis takes meshes up to API_MAX_NODES (2112 nodes, 2000+ shaft
        elements) on band storage, except where the cost is inherently super-linear, which keep
        API_MAX_DENSE_NODES (256 nodes): transient and bifurcation with "model": "full" (explicit
        integration of every DOF, dense right-hand side, a step falling with the element
        length: use "model": "reduced"), modal and campbell with "solver": "dense" (every root:
        use auto or banded) and sweep (each point's stability needs every root of the state
        matrix: run modal, campbell or static at the points of interest). A larger mesh is
        refused with 422 at /shaft/sections naming the limit and what to use instead.
      oneOf:
        - { $ref: "#/components/schemas/ModalRequest" }
        - { $ref: "#/components/schemas/CampbellRequest" }
        - { $ref: "#/components/schemas/UnbalanceResponseRequest" }
        - { $ref: "#/components/schemas/StaticRequest" }
        - { $ref: "#/components/schemas/ReductionRequest" }
        - { $ref: "#/components/schemas/TransientRequest" }
        - { $ref: "#/components/schemas/BifurcationRequest" }
        - { $ref: "#/components/schemas/BearingCoefficientsRequest" }
        - { $ref: "#/components/schemas/MeasBearingLoadRequest" }
        - { $ref: "#/components/schemas/MeasSpectrumRequest" }
        - { $ref: "#/components/schemas/MeasShaftLoadsRequest" }
        - { $ref: "#/components/schemas/MeasIdentificationRequest" }
        - { $ref: "#/components/schemas/SweepRequest" }
        - { $ref: "#/components/schemas/ModelComparisonRequest" }
        - { $ref: "#/components/schemas/CalibrateRequest" }
        - { $ref: "#/components/schemas/PullSeparationRequest" }
        - { $ref: "#/components/schemas/UcsRequest" }
        - { $ref: "#/components/schemas/FrfRequest" }
        - { $ref: "#/components/schemas/DesignReportRequest" }
        - { $ref: "#/components/schemas/MassPropertiesRequest" }
      discriminator:
        propertyName: type
        mapping:
          modal: "#/components/schemas/ModalRequest"
          campbell: "#/components/schemas/CampbellRequest"
          unbalance_response: "#/components/schemas/UnbalanceResponseRequest"
          static: "#/components/schemas/StaticRequest"
          reduction: "#/components/schemas/ReductionRequest"
          transient: "#/components/schemas/TransientRequest"
          bifurcation: "#/components/schemas/BifurcationRequest"
          bearing_coefficients: "#/components/schemas/BearingCoefficientsRequest"
          bearing_load: "#/components/schemas/MeasBearingLoadRequest"
          spectrum: "#/components/schemas/MeasSpectrumRequest"
          shaft_loads: "#/components/schemas/MeasShaftLoadsRequest"
          bearing_identification: "#/components/schemas/MeasIdentificationRequest"
          sweep: "#/components/schemas/SweepRequest"
          model_comparison: "#/components/schemas/ModelComparisonRequest"
          calibrate: "#/components/schemas/CalibrateRequest"
          pull_separation: "#/components/schemas/PullSeparationRequest"
          ucs: "#/components/schemas/UcsRequest"
          frf: "#/components/schemas/FrfRequest"
          design_report: "#/components/schemas/DesignReportRequest"
          mass_properties: "#/components/schemas/MassPropertiesRequest"
    AnalysisCatalog:
      type: object
      required: [analyses]
      properties:
        analyses:
          type: array
          items:
            type: object
            required: [type, family, summary, plots, csv, records, bearings, chunked]
            properties:
              type: { $ref: "#/components/schemas/AnalysisType" }
              family: { type: string, enum: [linear, time, bearing, sweep, design, measurement, calibration] }
              summary: { type: string }
              plots:
                type: array
                items:
                  type: object
                  required: [name, options, optional]
                  properties:
                    name: { type: string, description: "the {plot} of GET /api/v1/jobs/{jid}/plots/{plot}.svg" }
                    options: { type: array, items: { type: string }, description: "query parameters the plot honours (mode, fmax_hz, fmax_rpm, damping)" }
                    optional: { type: boolean, description: "only some results offer it (support plots, a one-parameter sweep's stability map)" }
              csv: { type: boolean }
              records: { type: boolean }
              bearings: { type: boolean }
              chunked: { type: boolean }
    AnalysisType:
      type: string
      enum: [modal, campbell, unbalance_response, static, reduction, transient, bifurcation,
             bearing_coefficients, bearing_load, spectrum, shaft_loads, bearing_identification,
             sweep, model_comparison, calibrate, pull_separation, ucs, frf, design_report,
             mass_properties]
    UcsRequest:
      type: object
      description: |
        undamped critical speed map: every bearing replaced by an isotropic spring k (no
        damping, cross-coupling or added mass; supports, shaft, linear magnetic pull kept; a
        nonlinear pull left out), gyroscopics on; the synchronous forward critical speeds of
        the lowest `modes` at each k. Below 56 DOFs every root of the condensed pencil (zggev);
        beyond, the lowest roots by band Cholesky and block Lanczos (linear in the mesh, up to
        API_MAX_NODES); beyond 1024 DOFs a pull with a tangential stiffness, or one that
        outweighs the springs at some k, fails the job naming why. Plot `ucs`.
      required: [type, stiffness]
      additionalProperties: false
      properties:
        type: { const: ucs }
        bearings: { $ref: "#/components/schemas/BearingSource" }
        stiffness:
          type: object
          required: [from, to, steps]
          additionalProperties: false
          description: N/m, log-spaced, both ends included; to > from
          properties:
            from: { type: number, exclusiveMinimum: 0 }
            to: { type: number, exclusiveMinimum: 0 }
            steps: { type: integer, minimum: 2, maximum: 201 }
        modes: { type: integer, minimum: 1, maximum: 100, default: 4 }
        speed_rpm:
          allOf: [{ $ref: "#/components/schemas/SpeedRange" }]
          description: |
            speeds at which the real bearings' kxx, kyy are reported for the plot's overlay;
            default 0 to runaway_speed_rpm (else operating_speed_range_rpm.max, else
            rated_speed_rpm), 31 steps; required when the unit has none of these
    FrfDof:
      type: object
      required: [at, direction]
      additionalProperties: false
      properties:
        at:
          oneOf:
            - { type: string, description: 'a rigid body or bearing name, "generator" or "turbine"' }
            - { type: integer, minimum: 0, maximum: 255, description: node index }
        direction: { type: string, enum: [x, y, rx, ry] }
    FrfRequest:
      type: object
      description: |
        frequency response functions at a fixed spin: (K - w^2 M + i w (C + Omega G)) H = e_in,
        one direct complex band LU solve per frequency (LAPACK zgbsv; a bearing support's DOFs
        sit beside its journal's, so the band stays narrow), meshes up to API_MAX_NODES
        (2112 nodes). Plots `frf` (Bode) and `frf-nyquist`.
      required: [type, speed_rpm, frequency_hz, input, outputs]
      additionalProperties: false
      properties:
        type: { const: frf }
        bearings: { $ref: "#/components/schemas/BearingSource" }
        speed_rpm: { type: number, minimum: 0, description: spin }
        frequency_hz:
          type: object
          required: [from, to, steps]
          additionalProperties: false
          description: excitation frequencies, linear, both ends included; to > from
          properties:
            from: { type: number, minimum: 0 }
            to: { type: number, minimum: 0 }
            steps: { type: integer, minimum: 2, maximum: 10001 }
        input: { $ref: "#/components/schemas/FrfDof" }
        outputs: { type: array, minItems: 1, maxItems: 16, items: { $ref: "#/components/schemas/FrfDof" } }
    DesignReportRequest:
      type: object
      description: |
        the design report of GET /api/v1/units/{id}/report, rendered as a job (the unit needs
        rated_speed_rpm: else 422 at /rated_speed_rpm). Result {type: design_report, html}; no
        plots, no table.
      required: [type]
      additionalProperties: false
      properties:
        type: { const: design_report }
        source: { type: string, maxLength: 200, description: "the input named in the report's heading" }
    MassPropertiesRequest:
      type: object
      description: |
        the rotor's mass, weight, axial centre of gravity and moments of inertia from the shaft
        sections (hollow cylinders) and the rigid bodies (bearing added masses and support
        masses are not rotor mass). Plot `mass-distribution`.
      required: [type]
      additionalProperties: false
      properties:
        type: { const: mass_properties }
    MassPropertiesResult:
      type: object
      required: [mass, weight, center_of_gravity_z, polar_moment, transverse_moment_cg, sections, rigid_bodies]
      properties:
        mass: { type: number, description: "kg, shaft and rigid bodies" }
        shaft_mass: { type: number, description: kg }
        body_mass: { type: number, description: kg }
        weight: { type: number, description: "N, mass times standard gravity 9.80665 m/s²: what the thrust bearing carries" }
        center_of_gravity_z: { type: number, description: "m, from the shaft top (z down)" }
        polar_moment: { type: number, description: "kg m², about the shaft axis" }
        transverse_moment_cg: { type: number, description: "kg m², about a transverse axis through the centre of gravity" }
        sections:
          type: array
          items:
            type: object
            properties:
              index: { type: integer, description: "0-based, as in the unit" }
              z_from: { type: number, description: m }
              z_to: { type: number, description: m }
              mass: { type: number, description: kg }
        rigid_bodies:
          type: array
          items:
            type: object
            properties:
              name: { type: string }
              z: { type: number, description: m }
              mass: { type: number, description: kg }
              polar_moment: { type: number, description: "kg m²" }
              transverse_moment: { type: number, description: "kg m², about its node" }
    UcsResult:
      type: object
      properties:
        stiffness: { type: array, items: { type: number }, description: N/m }
        modes:
          type: array
          items:
            type: object
            properties:
              index: { type: integer, description: "1-based, ascending critical speed" }
              critical_speed_rpm: { type: array, items: { type: [number, "null"] }, description: parallel to stiffness; null where the unit has fewer forward criticals }
        bearings:
          type: array
          description: the real bearings' direct stiffnesses over the overlay speeds (crossings with the map estimate the criticals)
          items:
            type: object
            properties:
              name: { type: string }
              speed_rpm: { type: array, items: { type: number } }
              kxx: { type: array, items: { type: number }, description: N/m }
              kyy: { type: array, items: { type: number }, description: N/m }
        model: { type: string, description: what the map leaves out }
    FrfResult:
      type: object
      properties:
        speed_rpm: { type: number }
        frequency_hz: { type: array, items: { type: number } }
        input:
          type: object
          properties:
            at: { type: string }
            direction: { type: string }
            node: { type: integer }
        outputs:
          type: array
          items:
            type: object
            properties:
              at: { type: string }
              direction: { type: string }
              node: { type: integer }
              unit: { type: string, enum: [m/N, rad/N, m/(N m), rad/(N m)] }
              re: { type: array, items: { type: number } }
              im: { type: array, items: { type: number } }
              amplitude: { type: array, items: { type: number } }
              phase_deg: { type: array, items: { type: number }, description: "arg H, (-180, 180]; positive = response leads the force" }
        method: { type: string, enum: [direct], description: "the solver that ran: one band LU per frequency, kept over modal superposition by the measurement of docs/frf.md" }
        method_detail: { type: string }
    SeparationMargins:
      type: object
      description: docs/separation_margins.md (API 617 7th ed. Ch. 1 2.6.2.10; API RP 684 2nd ed.)
      properties:
        standard: { type: string }
        operating_speed_range_rpm: { type: object, properties: { min: { type: number }, max: { type: number } } }
        runaway_speed_rpm: { type: [number, "null"] }
        campbell_to_rpm: { type: number }
        covers_runaway: { type: [boolean, "null"], description: the sweep reached the runaway speed (null without one) }
        verdict: { type: string, enum: [pass, fail] }
        critical_speeds:
          type: array
          items:
            type: object
            properties:
              order: { type: number }
              mode: { type: integer }
              whirl: { type: string }
              speed_rpm: { type: number }
              amplification_factor: { type: [number, "null"] }
              region: { type: string, enum: [below, within, above] }
              margin_percent: { type: number }
              required_margin_percent: { type: [number, "null"] }
              verdict: { type: string, enum: [pass, fail, not_assessed] }
    ModalRequest:
      type: object
      description: complex modes at one speed (docs/API.md "Result of modal")
      required: [type, speed_rpm]
      additionalProperties: false
      properties:
        type: { const: modal }
        speed_rpm: { type: number, minimum: 0 }
        modes: { type: integer, minimum: 1, maximum: 100, default: 10, description: lowest modes by damped frequency }
        bearings: { $ref: "#/components/schemas/BearingSource" }
        solver:
          type: string
          enum: [auto, dense, banded]
          default: auto
          description: "eigen-solver: dense (every root, the reference), banded (shift-invert Krylov on band storage, the lowest modes, linear in the mesh; refused with 422 at /shaft/sections beyond API_MAX_DENSE_NODES nodes only for dense), auto (banded from 56 DOFs on, dense below or where banded cannot complete the band); the result says which ran"
    CampbellRequest:
      type: object
      description: modes tracked over a speed range, critical speeds where freq = order × speed
      required: [type, speed_rpm]
      additionalProperties: false
      properties:
        type: { const: campbell }
        bearings: { $ref: "#/components/schemas/BearingSource" }
        speed_rpm: { $ref: "#/components/schemas/SpeedRange" }
        modes: { type: integer, minimum: 1, maximum: 100, default: 10 }
        orders:
          type: array
          minItems: 1
          maxItems: 16
          default: [1]
          items: { type: number, exclusiveMinimum: 0 }
          description: excitation orders (multiples of the running speed)
        solver: { $ref: "#/components/schemas/ModalRequest/properties/solver" }
    UnbalanceResponseRequest:
      type: object
      description: steady-state response to the rigid bodies' unbalance over a speed range
      required: [type, speed_rpm]
      additionalProperties: false
      properties:
        type: { const: unbalance_response }
        bearings: { $ref: "#/components/schemas/BearingSource" }
        speed_rpm: { $ref: "#/components/schemas/SpeedRange" }
        nodes:
          type: array
          minItems: 1
          maxItems: 64
          description: |
            points to report: component names (rigid body, bearing, "generator", "turbine")
            or 0-based node indices; default every rigid body, the generator and turbine
            (when present) and every bearing
          items:
            oneOf:
              - { type: string }
              - { type: integer, minimum: 0, maximum: 255 }
    JobStatus:
      type: string
      enum: [queued, running, succeeded, failed, cancelled]
    Job:
      type: object
      required: [id, unit_id, unit_revision, type, status, progress, created_at, started_at, finished_at, error]
      properties:
        id: { type: integer }
        unit_id: { type: integer }
        unit_revision: { type: integer }
        type: { $ref: "#/components/schemas/AnalysisType" }
        status: { $ref: "#/components/schemas/JobStatus" }
        progress: { type: number, minimum: 0, maximum: 1, description: rises while the job runs }
        created_at: { type: string, format: date-time }
        started_at: { type: [string, "null"], format: date-time }
        finished_at: { type: [string, "null"], format: date-time }
        error:
          oneOf:
            - { type: "null" }
            - { $ref: "#/components/schemas/Problem" }
        attempts: { type: integer, description: times a worker started it }
        cancel_requested: { type: boolean }
        request: { $ref: "#/components/schemas/AnalysisRequest" }
        created_by: { type: [string, "null"], description: the token that started the job }
    Token:
      type: object
      properties:
        name: { type: string }
        role: { type: string, enum: [viewer, engineer, admin] }
        created_at: { type: string, format: date-time }
        created_by: { type: [string, "null"] }
        expires_at: { type: [string, "null"], format: date-time }
        last_used: { type: [string, "null"], format: date-time }
        revoked_at: { type: [string, "null"], format: date-time }
    AuditRow:
      type: object
      properties:
        id: { type: integer }
        time: { type: string, format: date-time }
        token: { type: [string, "null"] }
        role: { type: [string, "null"] }
        remote: { type: string }
        method: { type: string }
        path: { type: string }
        status: { type: integer }
        request_id: { type: string }
    Complex:
      type: object
      properties:
        re: { type: number }
        im: { type: number }
    ResultNode:
      type: object
      properties:
        index: { type: integer, description: "0-based node, as in requests" }
        z: { type: number, description: m }
    BearingSource:
      type: string
      enum: [computed, typed]
      default: computed
      description: |
        Which coefficients bearings with a `geometry` use. `computed` (default): solved from
        the geometry at every speed of the analysis (docs/API.md "Bearings with geometry"); the
        result carries `bearing_coefficients`. `typed`: the bearing's typed `k`/`c`/`m` or
        `speed_table` given beside its geometry; nothing is computed and the result has no
        `bearing_coefficients` member. Bearings without a geometry always use their typed
        coefficients. With `typed`, a geometry bearing without typed coefficients is refused
        at POST: 422, errors[0].pointer "/bearings" (the request member), the message naming
        the bearing and its unit pointer. Any other value: 422 at "/bearings". The
        bearing_coefficients analysis always computes and does not take the member; the
        measurement analyses keep their own "bearings" members.
    BearingCoefficientsUsed:
      type: array
      description: |
        present when the unit has a bearing with a geometry and the request's `bearings` is
        `computed` (the default): the coefficients the analysis used; absent for `typed`
      items: { $ref: "#/components/schemas/BearingCoefficients" }
    BearingSupport:
      type: object
      description: |
        A support (bracket, papers A and C: the spoked brackets) between the bearing and
        ground: a point mass m on a spring k and damper c to ground. The bearing's k, c, m
        (typed, speed_table or computed from a geometry) then act on the journal's
        displacement relative to the support, u_journal − u_support, and the support adds two
        DOFs (x, y) to the model, numbered after all shaft DOFs (4 per node) in bearing order.
        Proportional damping C += a·M + b·K_struct includes the support (its mass in M, its
        k in K_struct). m = 0 is a massless support (exact in modal, Campbell and unbalance
        analyses; an undamped massless support is the series spring (k_b⁻¹ + k_s⁻¹)⁻¹; time
        simulations condense massless DOFs statically, so a damped massless support is
        approximate there).
      required: [k]
      additionalProperties: false
      properties:
        k:
          $ref: "#/components/schemas/Matrix2"
          description: "N/m, [[kxx, kxy], [kyx, kyy]]; kxx, kyy > 0 (422 at /bearings/i/support/k/r/c otherwise)"
        c:
          $ref: "#/components/schemas/Matrix2"
          description: "N·s/m, default 0"
        m: { type: number, minimum: 0, default: 0, description: kg }
    SupportShape:
      type: array
      description: |
        the support DOFs of a mode shape (scaled with the shape; the supports take no part in
        the scaling or the whirl classification); present only when the unit has supports
      items:
        type: object
        required: [bearing, node, z, x, y]
        properties:
          bearing: { type: string, description: the bearing's name }
          node: { type: integer, description: the bearing's node }
          z: { type: number, description: m }
          x: { $ref: "#/components/schemas/Complex" }
          y: { $ref: "#/components/schemas/Complex" }
    UnbalanceSupports:
      type: array
      description: per bearing support, arrays parallel to speed_rpm; present only when the unit has supports
      items:
        type: object
        properties:
          bearing: { type: string }
          node: { type: integer }
          z: { type: number }
          x: { $ref: "#/components/schemas/Harmonic" }
          y: { $ref: "#/components/schemas/Harmonic" }
          major: { type: array, items: { type: number }, description: "support orbit semi-axis, m" }
          minor: { type: array, items: { type: number }, description: "support orbit semi-axis, m" }
          fx:
            $ref: "#/components/schemas/Harmonic"
            description: force the support puts on ground, K_s u_s + C_s u̇_s (N)
          fy: { $ref: "#/components/schemas/Harmonic" }
          max: { type: array, items: { type: number }, description: "peak ground force over a revolution (force-orbit major semi-axis), N" }
    StaticSupports:
      type: array
      description: present only when the unit has supports
      items:
        type: object
        properties:
          bearing: { type: string }
          node: { type: integer }
          z: { type: number }
          x: { type: number, description: "support displacement, m" }
          y: { type: number }
          fx: { type: number, description: "force on ground K_s u_s, N" }
          fy: { type: number }
          magnitude: { type: number }
          direction_deg: { type: number, description: "atan2(fy, fx)" }
    ModalResult:
      type: object
      properties:
        speed_rpm: { type: number }
        stable: { type: boolean, description: "false when any root (overdamped ones too) has Re > 0; on the banded solver: any root inside its verified circle" }
        solver: { type: string, enum: [dense, banded], description: the eigen-solver that ran }
        nodes: { type: array, items: { $ref: "#/components/schemas/ResultNode" } }
        bearing_coefficients: { $ref: "#/components/schemas/BearingCoefficientsUsed" }
        modes:
          type: array
          items:
            type: object
            properties:
              index: { type: integer }
              freq_hz: { type: number }
              freq_rpm: { type: number }
              natural_freq_hz: { type: number }
              damping_ratio: { type: number }
              log_decrement: { type: number }
              whirl: { type: string, enum: [forward, backward, planar, mixed] }
              whirl_ratio: { type: number }
              residual: { type: number, description: "backward error ‖P(λ)x‖ / ((|λ|²‖M‖ + |λ|‖C + ΩG‖ + ‖K‖)‖x‖), Frobenius norms; <= 1e-10 on the banded solver" }
              shape:
                type: array
                items:
                  type: object
                  properties:
                    z: { type: number }
                    x: { $ref: "#/components/schemas/Complex" }
                    y: { $ref: "#/components/schemas/Complex" }
                    rx: { $ref: "#/components/schemas/Complex" }
                    ry: { $ref: "#/components/schemas/Complex" }
                    whirl_ratio: { type: number }
              supports: { $ref: "#/components/schemas/SupportShape" }
        overdamped:
          type: array
          items:
            type: object
            properties:
              sigma: { type: number, description: "Re(λ), 1/s" }
              natural_freq_hz: { type: number }
              damping_ratio: { type: number }
    CampbellResult:
      type: object
      description: arrays parallel to speed_rpm; null where a tracked mode is overdamped
      properties:
        speed_rpm: { type: array, items: { type: number } }
        orders: { type: array, items: { type: number } }
        solver: { type: string, enum: [dense, banded], description: "banded when every speed ran on the banded solver" }
        nodes: { type: array, items: { $ref: "#/components/schemas/ResultNode" } }
        bearing_coefficients: { $ref: "#/components/schemas/BearingCoefficientsUsed" }
        modes:
          type: array
          items:
            type: object
            properties:
              index: { type: integer }
              freq_hz: { type: array, items: { type: [number, "null"] } }
              freq_rpm: { type: array, items: { type: [number, "null"] } }
              damping_ratio: { type: array, items: { type: [number, "null"] } }
              whirl: { type: array, items: { type: [string, "null"] } }
              residual: { type: array, items: { type: [number, "null"] }, description: "as a modal mode's residual" }
        critical_speeds:
          type: array
          items:
            type: object
            properties:
              order: { type: number }
              mode: { type: integer, description: index of the tracked mode }
              whirl: { type: string, enum: [forward, backward, planar, mixed] }
              speed_rpm: { type: number }
              freq_hz: { type: number }
              damping_ratio: { type: number, description: "of the mode at the crossing (-Re λ / |λ|)" }
              amplification_factor:
                type: [number, "null"]
                description: "API 684 half-power estimate 1 / (2 damping_ratio); null for an undamped or unstable mode (damping_ratio <= 1e-9)"
              critically_damped:
                type: boolean
                description: "damping_ratio > 0.2, i.e. amplification factor < 2.5: API 617/684 ask no separation margin from such a crossing"
        separation_margins: { $ref: "#/components/schemas/SeparationMargins" }
    Harmonic:
      type: object
      description: "x(t) = A cos(Ωt + φ): amplitude A (m or N) and phase_deg φ per speed; a lag is negative"
      properties:
        amplitude: { type: array, items: { type: number } }
        phase_deg: { type: array, items: { type: number } }
    UnbalanceResponseResult:
      type: object
      description: steady state; arrays parallel to speed_rpm
      properties:
        speed_rpm: { type: array, items: { type: number } }
        nodes: { type: array, items: { $ref: "#/components/schemas/ResultNode" } }
        points:
          type: array
          items:
            type: object
            properties:
              name: { type: string }
              node: { type: integer }
              z: { type: number }
              x: { $ref: "#/components/schemas/Harmonic" }
              y: { $ref: "#/components/schemas/Harmonic" }
              major: { type: array, items: { type: number }, description: "orbit semi-axis, m" }
              minor: { type: array, items: { type: number }, description: "orbit semi-axis, m" }
              whirl: { type: array, items: { type: string, enum: [forward, backward, planar] } }
        bearings:
          type: array
          description: force the shaft puts on the bearing, K_b u + C_b u̇ (u relative to the bearing's support when it has one)
          items:
            type: object
            properties:
              name: { type: string }
              node: { type: integer }
              z: { type: number }
              fx: { $ref: "#/components/schemas/Harmonic" }
              fy: { $ref: "#/components/schemas/Harmonic" }
              max: { type: array, items: { type: number }, description: "peak force over a revolution (force-orbit major semi-axis), N" }
        supports: { $ref: "#/components/schemas/UnbalanceSupports" }
        bearing_coefficients: { $ref: "#/components/schemas/BearingCoefficientsUsed" }
    StaticRequest:
      type: object
      description: |
        Stationary point of the unit at one speed under its constant loads (stator
        eccentricity, turbine lateral force) and the generator's magnetic pull, by
        Newton-Raphson with load continuation from q = 0 (MODEL §5). With
        magnetic_pull.model = nonlinear the exact pull; linear: the linear problem.
      required: [type, speed_rpm]
      additionalProperties: false
      properties:
        type: { const: static }
        bearings: { $ref: "#/components/schemas/BearingSource" }
        speed_rpm: { type: number, minimum: 0, description: "one speed (a range is refused, 422)" }
        modes:
          type: integer
          minimum: 1
          maximum: 100
          default: 10
          description: lowest modes of the linearization at the stationary point to report
        continuation_steps:
          type: integer
          minimum: 1
          maximum: 1000
          description: |
            at least this many equal load steps (the step is capped at 1/n and starts
            there); omitted = adaptive steps from 0.25
    RimTriple:
      type: object
      required: [hub, rim_top, rim_bottom]
      description: fractions of the air gap ΔR; rim_top is the rim's upper end ξ = l − h/2, rim_bottom ξ = l + h/2
      properties:
        hub: { type: number, minimum: 0 }
        rim_top: { type: number, minimum: 0 }
        rim_bottom: { type: number, minimum: 0 }
    StaticResult:
      type: object
      description: |
        found = false is a result, not an error: there is no stationary point at full load
        (a fold; the rotor is pulled onto the stator) and every value is that of the last
        load factor reached. Eccentricities are 0 for a unit without a generator.
      required: [speed_rpm, found, stable, load_factor, stator_contact, eccentricity,
                 rotor_displacement, magnetic_force, max_real, continuation, nodes,
                 bearing_loads, modes, overdamped]
      properties:
        bearing_coefficients: { $ref: "#/components/schemas/BearingCoefficientsUsed" }
        speed_rpm: { type: number }
        found: { type: boolean, description: a stationary point exists at full load }
        stable: { type: boolean, description: every root of the linearization there has Re < 0 }
        load_factor: { type: number, minimum: 0, maximum: 1, description: 1 when found }
        stator_contact:
          type: boolean
          description: no stationary point (pulled onto the stator), or an air-gap eccentricity ≥ 1 at a rim end
        eccentricity:
          $ref: "#/components/schemas/RimTriple"
          description: air-gap eccentricity |q + u_ie| / ΔR
        rotor_displacement:
          $ref: "#/components/schemas/RimTriple"
          description: the rotor's own displacement |q| / ΔR (paper D's e′)
        magnetic_force:
          type: object
          required: [fx, fy, mx, my]
          description: the pull on the hub, N and N·m
          properties:
            fx: { type: number }
            fy: { type: number }
            mx: { type: number }
            my: { type: number }
        max_real: { type: number, description: "largest Re(λ) of the linearization, 1/s" }
        continuation:
          type: object
          properties:
            steps: { type: integer, description: accepted load steps }
            rejected: { type: integer }
            iterations: { type: integer, description: Newton iterations in all }
        generator:
          type: object
          description: present when the unit has a generator (for plots)
          properties:
            node: { type: integer }
            hub_z: { type: number }
            rim_height: { type: number }
            rim_offset: { type: number }
            air_gap: { type: number }
            stator_eccentricity:
              type: object
              properties:
                x: { type: number }
                y: { type: number }
        turbine:
          type: object
          description: present when the unit has a turbine; contact only flagged (MODEL §5)
          properties:
            node: { type: integer }
            z: { type: number }
            displacement: { type: number, description: "|(x, y)| of the turbine node, m" }
            clearance: { type: number }
            contact: { type: boolean }
        nodes:
          type: array
          items:
            type: object
            required: [index, z, x, y, rx, ry]
            properties:
              index: { type: integer }
              z: { type: number }
              x: { type: number }
              y: { type: number }
              rx: { type: number }
              ry: { type: number }
        bearing_loads:
          type: array
          description: force the shaft puts on each bearing, K_b u (u relative to its support when it has one), N
          items:
            type: object
            required: [name, node, z, fx, fy, magnitude, direction_deg]
            properties:
              name: { type: string }
              node: { type: integer }
              z: { type: number }
              fx: { type: number }
              fy: { type: number }
              magnitude: { type: number }
              direction_deg: { type: number, description: "atan2(fy, fx)" }
        supports: { $ref: "#/components/schemas/StaticSupports" }
        modes:
          description: modes of the linearization at the reported state, as in ModalResult
          $ref: "#/components/schemas/ModalResult/properties/modes"
        overdamped:
          $ref: "#/components/schemas/ModalResult/properties/overdamped"
    RubMasters:
      type: object
      description: |
        Master DOFs of a reduction: every DOF (x, y, rx, ry) of the listed nodes, or the listed
        global DOFs 4 node + (0 x, 1 y, 2 rx, 3 ry); the shaft DOFs among them must be whole
        nodes, a multiple of 4 (the reduced eigen-analysis groups coordinates by node for
        whirl), and bearing-support DOFs (numbered after the shaft's, 2 per support) may be
        added singly (422 at /masters/dofs otherwise). Omitted: all DOFs of every rigid body's
        node and of the turbine node (paper F's generator and turbine nodes).
      additionalProperties: false
      minProperties: 1
      maxProperties: 1
      properties:
        nodes: { type: array, minItems: 1, maxItems: 1024, items: { type: integer, minimum: 0 } }
        dofs: { type: array, minItems: 1, maxItems: 1024, items: { type: integer, minimum: 0 } }
    RubReduction:
      type: object
      additionalProperties: false
      properties:
        method: { enum: [guyan, irs, iterated_irs], default: iterated_irs }
        iterations:
          type: integer
          minimum: 1
          maximum: 100
          description: IRS passes; 1 for irs (only), default 5 for iterated_irs; not for guyan
        masters: { $ref: "#/components/schemas/RubMasters" }
    ReductionRequest:
      type: object
      description: |
        Full vs reduced eigenvalues over a speed range (MODEL §7). The transformation T is formed
        once from M and K at the range's first speed and kept over the range (as paper F);
        C and G are reduced with the same T. Modes are matched by eigenvalue and whirl.
      required: [type, speed_rpm]
      additionalProperties: false
      properties:
        type: { const: reduction }
        bearings: { $ref: "#/components/schemas/BearingSource" }
        speed_rpm: { $ref: "#/components/schemas/SpeedRange" }
        method: { enum: [guyan, irs, iterated_irs], default: iterated_irs }
        iterations: { type: integer, minimum: 1, maximum: 100 }
        masters: { $ref: "#/components/schemas/RubMasters" }
        modes: { type: integer, minimum: 1, maximum: 100, default: 10, description: lowest full-model modes compared }
    RubModeValues:
      type: object
      required: [freq_hz, natural_freq_hz, damping_ratio]
      properties:
        freq_hz: { type: number, description: damped frequency }
        natural_freq_hz: { type: number }
        damping_ratio: { type: number }
    ReductionResult:
      type: object
      required: [speed_rpm, method, iterations, n_dof_full, n_dof_reduced, masters, speeds, max_abs_error]
      properties:
        bearing_coefficients: { $ref: "#/components/schemas/BearingCoefficientsUsed" }
        speed_rpm: { type: array, items: { type: number } }
        method: { enum: [guyan, irs, iterated_irs] }
        iterations: { type: integer, description: 0 for guyan }
        n_dof_full: { type: integer }
        n_dof_reduced: { type: integer }
        masters:
          type: array
          items:
            type: object
            required: [dof, node, z, coordinate]
            properties:
              dof: { type: integer }
              node: { type: integer }
              z: { type: number, description: m }
              coordinate: { enum: [x, y, rx, ry, support_x, support_y], description: "support_x / support_y: a bearing-support DOF (node and z are its bearing's)" }
        speeds:
          type: array
          items:
            type: object
            required: [speed_rpm, modes, unmatched_reduced]
            properties:
              speed_rpm: { type: number }
              unmatched_reduced: { type: integer, description: reduced modes no full mode matched }
              modes:
                type: array
                description: the full model's lowest modes by damped frequency
                items:
                  type: object
                  required: [index, whirl, full, reduced, error]
                  properties:
                    index: { type: integer, minimum: 1 }
                    whirl: { enum: [forward, backward, mixed, planar] }
                    full: { $ref: "#/components/schemas/RubModeValues" }
                    reduced:
                      description: the matched reduced mode (same whirl family, nearest eigenvalue, relative distance < 1), or null
                      oneOf: [{ $ref: "#/components/schemas/RubModeValues" }, { type: "null" }]
                    error:
                      description: |
                        signed relative errors (reduced − full) / full; damping_ratio is the
                        absolute difference when |ζ_full| ≤ 1e-9
                      oneOf:
                        - type: object
                          required: [natural_freq, damped_freq, damping_ratio]
                          properties:
                            natural_freq: { type: number }
                            damped_freq: { type: number }
                            damping_ratio: { type: number }
                        - { type: "null" }
        max_abs_error:
          type: object
          required: [natural_freq, damped_freq, damping_ratio]
          properties:
            natural_freq: { type: number }
            damped_freq: { type: number }
            damping_ratio: { type: number }
    RubIntegration:
      type: object
      description: members shared by transient and bifurcation requests
      properties:
        model: { enum: [full, reduced], default: full }
        reduction: { $ref: "#/components/schemas/RubReduction", description: only with model = reduced }
        sections: { type: integer, minimum: 1, maximum: 10000, default: 200, description: Poincaré points kept (the last ones) }
        rtol: { type: number, minimum: 1.0e-13, maximum: 1.0e-2, default: 1.0e-8 }
        atol: { type: number, exclusiveMinimum: 0, default: 1.0e-12, description: "absolute tolerance on displacements, m (velocities: atol × Ω)" }
        slip_scale: { type: number, minimum: 0, default: 1.0e-3, description: "m/s, smoothed friction sign; 0 = exact sign" }
        events: { type: boolean, default: true, description: locate contact onset / exit r = δ }
        integrator:
          enum: [dop853, dopri5]
          default: dop853
          description: |
            Explicit Runge–Kutta method with step-size control, dense output and event location
            at r = δ (MODEL §8). `dop853`: Dormand–Prince 8(5,3) (Hairer's dop853: 12 stages, 5th-
            and 3rd-order error estimates, 7th-order dense output whose 3 extra stages are only
            evaluated in steps that need it: Poincaré sections, output samples, event location,
            the summary window). `dopri5`: Dormand–Prince 5(4) with Shampine's 4th-order dense
            output (~4x more steps at the same rtol / atol). Same rtol and atol meaning for
            both; any other value is a 422 with pointer `/integrator`.
    TransientRequest:
      type: object
      description: |
        Nonlinear time simulation (MODEL §6, §8): adaptive Dormand–Prince 8(5,3) (default) or
        5(4) (`integrator`) with dense output and event location at r = δ, at constant speed,
        or with `speed_end_rpm` a linear run-up / run-down from `speed_rpm` (a range for
        speed_rpm is refused, 422).
      required: [type, speed_rpm]
      additionalProperties: false
      allOf: [{ $ref: "#/components/schemas/RubIntegration" }]
      properties:
        type: { const: transient }
        speed_rpm: { type: number, exclusiveMinimum: 0, description: "the speed, or the start speed of a ramp" }
        speed_end_rpm:
          type: number
          exclusiveMinimum: 0
          description: |
            Run-up / run-down. When given (and different from speed_rpm), the spin ramps
            linearly from `speed_rpm` (at t = 0) to `speed_end_rpm` (at the end) over
            `revolutions` revolutions of the rotor (duration 4π revolutions / (Ω_start + Ω_end)).
            The speed Ω(t) enters the gyroscopic term, the unbalance force
            m e (φ′² (cos φ, sin φ) − φ″ (−sin φ, cos φ)) with phase φ = ∫Ω dt, and the contact
            slip speed R Ω(t); M, C, K and speed-dependent bearing coefficients stay as
            assembled at `speed_rpm`. The summary and series windows are the last revolutions
            of φ, Poincaré sections are at φ = 2π k. Omit for a constant speed. Result:
            `speed_rpm` is the start speed, `run.duration` the ramp time (s).
          examples: [500]
        revolutions: { type: number, minimum: 1, maximum: 1.0e+6, default: 300 }
        initial:
          default: rest
          oneOf:
            - { enum: [rest, static] }
            - type: object
              required: [q]
              additionalProperties: false
              properties:
                q: { type: array, items: { type: number }, description: "one per model DOF (4 × nodes), m and rad" }
                v: { type: array, items: { type: number }, description: "as q, m/s and rad/s; default 0" }
        summary_revolutions: { type: integer, minimum: 1, default: 20, description: "≤ revolutions" }
        series_revolutions: { type: number, exclusiveMinimum: 0, description: "span of the time series at the end, ≤ revolutions; default summary_revolutions" }
        points:
          type: array
          minItems: 1
          maxItems: 16
          description: component names (rigid body, bearing, "generator", "turbine") or node indices; default turbine, rigid bodies, generator
          items: { oneOf: [{ type: string }, { type: integer, minimum: 0 }] }
        output_points: { type: integer, minimum: 2, maximum: 100000, default: 2000 }
        model: {}
        reduction: {}
        sections: {}
        rtol: {}
        atol: {}
        slip_scale: {}
        events: {}
        integrator: {}
        bearings: { $ref: "#/components/schemas/BearingSource" }
    TransientResult:
      type: object
      required: [speed_rpm, revolutions, initial, model, n_dof_integrated, summary, run, integrator, series, poincare]
      properties:
        bearing_coefficients: { $ref: "#/components/schemas/BearingCoefficientsUsed" }
        speed_rpm: { type: number }
        speed_end_rpm: { type: number, description: "a run-up / run-down: the speed at the end (the request's speed_end_rpm)" }
        revolutions: { type: number }
        initial: { enum: [rest, static, given] }
        model: { enum: [full, reduced] }
        n_dof_integrated: { type: integer }
        summary:
          type: object
          description: over the last summary_revolutions
          required: [revolutions, max_contact_force, radius_max, radius_min, contact_fraction, backward_whirl_fraction]
          properties:
            revolutions: { type: integer }
            max_contact_force: { type: number, description: "N, |normal + friction|" }
            radius_max: { type: number, description: "turbine node orbit radius, m" }
            radius_min: { type: number, description: m }
            contact_fraction: { type: number, minimum: 0, maximum: 1 }
            backward_whirl_fraction: { type: number, minimum: 0, maximum: 1, description: "time with x y′ − y x′ < 0" }
            min_slip_speed: { type: number, description: "m/s, smallest slip speed in contact (only with contact)" }
        run:
          type: object
          required: [duration, max_contact_force, time_in_contact, impacts]
          properties:
            duration: { type: number, description: "s (with speed_end_rpm: the ramp time)" }
            max_contact_force: { type: number, description: "N, whole run" }
            time_in_contact: { type: number, description: s }
            impacts: { type: integer, description: contact onsets }
        integrator:
          type: object
          properties:
            steps: { type: integer }
            rejected: { type: integer }
            rhs_evaluations: { type: integer }
            events: { type: integer }
        turbine:
          type: object
          properties:
            node: { type: integer }
            z: { type: number }
            clearance: { type: number }
        series:
          type: object
          description: |
            output_points equally spaced dense-output samples over the last series_revolutions;
            vx, vy are differences of the samples (central inside, 2nd-order one-sided at the ends)
          properties:
            revolutions: { type: number }
            t: { type: array, items: { type: number }, description: s }
            radius: { type: array, items: { type: number }, description: "turbine orbit radius, m" }
            contact_force: { type: array, items: { type: number }, description: N }
            slip_speed: { type: array, items: { type: number }, description: m/s }
            whirl: { type: array, items: { type: number }, description: "x y′ − y x′ of the turbine, m²/s, > 0 forward" }
            points:
              type: array
              items:
                type: object
                properties:
                  name: { type: string }
                  node: { type: integer }
                  z: { type: number }
                  x: { type: array, items: { type: number } }
                  y: { type: array, items: { type: number } }
                  vx: { type: array, items: { type: number } }
                  vy: { type: array, items: { type: number } }
        poincare:
          type: object
          description: "sections at Ω t = 2π k (the unbalance phase φ = 2π k with a ramp), the last `sections` of them"
          properties:
            t: { type: array, items: { type: number } }
            points:
              type: array
              items:
                type: object
                properties:
                  name: { type: string }
                  node: { type: integer }
                  x: { type: array, items: { type: number } }
                  y: { type: array, items: { type: number } }
                  vx: { type: array, items: { type: number } }
                  vy: { type: array, items: { type: number } }
    BifurcationRequest:
      type: object
      description: |
        Speed stepped up over the range with the previous final state (q, q′) as the next
        start; per speed transient_revolutions are discarded and `sections` Poincaré points of
        the turbine collected. With parallel_segments the range is split into contiguous
        segments (at least 10 speeds each) run in parallel; the first speed of every segment
        starts from `initial` and is run twice (warm-up). Chunked and one-chunk results agree
        wherever the attractor at a segment's first speed is unique; where attractors coexist
        (jump, hysteresis) set parallel_segments false for strict continuation.
      required: [type, speed_rpm]
      additionalProperties: false
      allOf: [{ $ref: "#/components/schemas/RubIntegration" }]
      properties:
        type: { const: bifurcation }
        speed_rpm: { $ref: "#/components/schemas/SpeedRange" }
        transient_revolutions: { type: number, minimum: 0, maximum: 1.0e+6, default: 400 }
        period_tolerance:
          type: number
          exclusiveMinimum: 0
          exclusiveMaximum: 1
          default: 1.0e-3
          description: |
            Poincaré points coincide when x/δ, y/δ, x′/(Ωδ), y′/(Ωδ) all differ by at most
            this; period-n is the smallest n ≤ 12 with P[k+n] ≈ P[k] for every k, else LoC
        initial: { enum: [rest, static], default: rest }
        parallel_segments: { type: boolean, default: true }
        model: {}
        reduction: {}
        sections: {}
        rtol: {}
        atol: {}
        slip_scale: {}
        events: {}
        integrator: {}
        bearings: { $ref: "#/components/schemas/BearingSource" }
    BifurcationResult:
      type: object
      required: [speed_rpm, clearance, transient_revolutions, sections, period_tolerance, model, first_contact_speed_rpm, segments, speeds]
      properties:
        bearing_coefficients: { $ref: "#/components/schemas/BearingCoefficientsUsed" }
        speed_rpm: { type: array, items: { type: number } }
        clearance: { type: number, description: m }
        transient_revolutions: { type: number }
        sections: { type: integer }
        period_tolerance: { type: number }
        model: { enum: [full, reduced] }
        first_contact_speed_rpm: { type: [number, "null"], description: lowest speed with contact in its section window }
        segments:
          type: array
          description: speed index ranges run with continuation (one per chunk)
          items:
            type: object
            properties:
              first: { type: integer }
              last: { type: integer }
        speeds:
          type: array
          items:
            type: object
            required: [speed_rpm, classification, period, max_contact_force, contact_fraction, backward_whirl, backward_whirl_fraction, radius_max, radius_min, poincare]
            properties:
              speed_rpm: { type: number }
              classification: { type: string, pattern: "^(period-([1-9]|1[0-2])|LoC)$" }
              period: { type: [integer, "null"], minimum: 1, maximum: 12 }
              max_contact_force: { type: number, description: "N, over the section window" }
              contact_fraction: { type: number }
              backward_whirl: { type: boolean, description: "rubbing (contact_fraction > 0) and x y′ − y x′ < 0 (about the ring centre) for more than 1 % of the window" }
              backward_whirl_fraction: { type: number }
              radius_max: { type: number, description: m }
              radius_min: { type: number, description: m }
              poincare:
                type: object
                properties:
                  x: { type: array, items: { type: number }, description: turbine x / clearance }
                  y: { type: array, items: { type: number }, description: turbine y / clearance }
    BearingMinSpeed:
      type: number
      exclusiveMinimum: 0
      description: |
        rpm; a fluid film has no stiffness at standstill: speeds below it use the
        coefficients at min_speed_rpm (listed in clamped_speeds_rpm). Default 5 % of the
        unit's rated_speed_rpm, else 1 rpm.
    BearingLoad:
      description: |
        The static load a geometry bearing carries: either a load law (force, direction,
        speed exponent) or "from": "static", the bearing's reaction in the rotor's own
        stationary point.
      oneOf:
        - { $ref: "#/components/schemas/BearingLoadLaw" }
        - { $ref: "#/components/schemas/BearingLoadFromStatic" }
    BearingLoadLaw:
      type: object
      required: [force, direction_deg]
      additionalProperties: false
      description: |
        Static load F(Ω) = force · (Ω / at_speed_rpm)^speed_exponent, the force the journal
        puts on the bearing, in direction direction_deg (from +x towards +y).
      properties:
        force: { type: number, minimum: 0, description: "N (> 0 for the short model)" }
        direction_deg: { type: number }
        at_speed_rpm: { type: number, exclusiveMinimum: 0, description: required when speed_exponent is not 0 }
        speed_exponent: { type: number, default: 0 }
    BearingLoadFromStatic:
      type: object
      required: [from]
      additionalProperties: false
      description: |
        The load is the force the journal puts on this bearing in the rotor's static
        equilibrium at each speed of the analysis: the turbine's lateral_force and the
        generator's magnetic pull with stator eccentricity (linear or nonlinear), shared among
        the guide bearings by their stiffness, which depends on the load. Solved per speed by a
        fixed point on the loads of all such bearings jointly: coefficients at the current
        loads -> stationary point of the rotor with those (linear) coefficients -> new loads
        = K_b (u_journal - u_support), until the loads change by less than 1e-8 of the
        largest (at most 200 iterations; else the job fails naming the bearing and speed).
        Loads are exact static reactions (force and moment balance; two bearings give the
        lever rule whatever the films); for three or more bearings the share depends on the
        films' tangent stiffness at the converged load (standard practice; using each film's
        nonlinear force-eccentricity relation instead would shift the shares by the order of
        the film's nonlinearity).
        force, direction_deg, at_speed_rpm and speed_exponent are refused beside "from".
        A unit with such a bearing has every geometry bearing solved at every speed (no
        adaptive table).
      properties:
        from: { type: string, enum: [static] }
        min_force:
          type: number
          minimum: 0
          description: |
            N. A static load below it is raised to min_force along its own direction (+x
            for an exactly zero load), so a bearing near the zero of the load distribution has
            a defined equilibrium. Default: tilting pads 0 (a zero load is a valid, isotropic
            equilibrium: the preloaded pads centre the journal); plain bearings 1 % of the
            largest static load of any static-load bearing at that speed (the short model
            refuses a zero load; the finite model's unloaded film has no pressure and no
            stiffness). Must be > 0 for the short model when given. With nothing loading the
            rotor a plain bearing needs a positive min_force (else the job is refused, 422 at
            /bearings/i/geometry).
    PlainBearingGeometry:
      type: object
      required: [type, diameter, length, radial_clearance, viscosity, load]
      additionalProperties: false
      properties:
        type: { const: plain }
        model:
          type: string
          enum: [finite, short]
          default: finite
          description: finite-difference Reynolds with Swift–Stieber cavitation, or Ocvirk's short-bearing closed form
        diameter: { type: number, exclusiveMinimum: 0, description: m }
        length: { type: number, exclusiveMinimum: 0, description: m }
        radial_clearance: { type: number, exclusiveMinimum: 0, description: "m, < diameter / 2" }
        viscosity: { type: number, exclusiveMinimum: 0, description: Pa s }
        grooves:
          type: object
          required: [count, arc_deg]
          additionalProperties: false
          description: axial supply grooves (p = 0), equally spaced; finite model only; count × arc_deg < 360
          properties:
            count: { type: integer, minimum: 1, maximum: 64 }
            arc_deg: { type: number, minimum: 0 }
            first_deg: { type: number, default: 0, description: centre of groove 1 from +x towards +y }
        load: { $ref: "#/components/schemas/BearingLoad" }
    TiltingPadGeometry:
      type: object
      required: [type, diameter, length, radial_clearance, pads, pad_arc_deg, pivot_offset, preload, first_pivot_deg, viscosity, load]
      additionalProperties: false
      properties:
        type: { const: tilting_pad }
        diameter: { type: number, exclusiveMinimum: 0, description: m }
        length: { type: number, exclusiveMinimum: 0, description: m }
        radial_clearance: { type: number, exclusiveMinimum: 0, description: "m, the pad's machined clearance C_p, < diameter / 2" }
        pads: { type: integer, minimum: 1, maximum: 64 }
        pad_arc_deg: { type: number, exclusiveMinimum: 0, description: "pads × pad_arc_deg < 360" }
        pivot_offset: { type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: fraction of the arc from the leading edge (0.5 centred) }
        preload: { type: number, minimum: 0, exclusiveMaximum: 1 }
        first_pivot_deg: { type: number, description: pad 1's pivot from +x towards +y }
        viscosity: { type: number, exclusiveMinimum: 0, description: Pa s }
        pad_inertia: { type: number, minimum: 0, default: 0, description: kg m² about the pivot }
        load: { $ref: "#/components/schemas/BearingLoad" }
    BearingCoefficientsRequest:
      type: object
      required: [type, speed_rpm]
      additionalProperties: false
      properties:
        type: { const: bearing_coefficients }
        speed_rpm:
          oneOf:
            - { type: number, minimum: 0 }
            - { $ref: "#/components/schemas/SpeedRange" }
        bearing: { type: string, description: name of a bearing with a geometry; default every one }
        frequency_dependent:
          type: boolean
          default: false
          description: |
            tilting pads: K, C, M from a least-squares fit of the impedance K + iωC − ω²M
            over ω = 0.5 … 1.5 × spin (T Fig 4 d); false: synchronous reduction, M = 0.
            Plain bearings are frequency independent (M = 0 either way).
    Matrix2Series:
      type: array
      description: one 2×2 matrix [[xx, xy], [yx, yy]] per speed
      items: { $ref: "#/components/schemas/Matrix2" }
    BearingCoefficients:
      type: object
      required: [name, type, min_speed_rpm, clamped_speeds_rpm, speed_rpm, load, eccentricity_ratio, attitude_deg, min_film_thickness, max_pressure, power_loss, k, c, m]
      description: |
        One geometry bearing at each speed (sorted ascending, repeats removed). The FE model
        uses exactly these rows at these speeds; between them (critical-speed refinement of a
        Campbell diagram) the coefficients are interpolated linearly, outside clamped. Inside
        an analysis (not bearing_coefficients) tilting-pad rows are solved at an adaptive
        subset of the speeds (solved_speeds_rpm) and interpolated in between to 1e-4 of the
        largest K, C entry of a fresh solve.
      properties:
        name: { type: string }
        type: { type: string, enum: [plain, tilting_pad] }
        model: { type: string, enum: [finite, short], description: plain bearings only }
        min_speed_rpm: { type: number }
        clamped_speeds_rpm: { type: array, items: { type: number }, description: speeds solved at min_speed_rpm instead }
        speed_rpm: { type: array, items: { type: number } }
        load: { type: array, items: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }, description: "N, [x, y] force the journal puts on the bearing" }
        eccentricity_ratio: { type: array, items: { type: number } }
        attitude_deg: { type: array, items: { type: number }, description: "from the load line to the journal centre's displacement, positive in the spin direction" }
        min_film_thickness: { type: array, items: { type: number }, description: m }
        max_pressure: { type: array, items: { type: number }, description: Pa }
        power_loss: { type: array, items: { type: number }, description: W (Petroff shear over the whole film) }
        k: { $ref: "#/components/schemas/Matrix2Series" }
        c: { $ref: "#/components/schemas/Matrix2Series" }
        m: { $ref: "#/components/schemas/Matrix2Series" }
        geometry: { $ref: "#/components/schemas/BearingGeometryEcho" }
        load_from:
          type: string
          enum: [static]
          description: |
            present for bearings with "load": {"from": "static"}: their load rows are the
            computed static loads (N, [x, y] force the journal puts on the bearing)
        solved_speeds_rpm:
          type: array
          items: { type: number }
          description: |
            analyses other than bearing_coefficients: the speeds at which the film was solved;
            the other rows are interpolated (tilting pads: cubic in log speed, adaptive, K and C
            within 1e-4 of the largest entry of a fresh solve, core/bearing_geom.h
            core_bearing_eval_table). Plain bearings and tables of at most 8 speeds are solved
            at every speed.
    BearingGeometryEcho:
      type: object
      description: |
        The bearing's geometry in SI and degrees, as solved (the drawing data of the
        "bearing-layout" plot). Plain bearings give diameter, length, radial_clearance only.
      required: [diameter, length, radial_clearance]
      properties:
        diameter: { type: number, description: m }
        length: { type: number, description: m }
        radial_clearance: { type: number, description: "m (tilting pads: the pad's machined clearance)" }
        pads: { type: integer, description: tilting pads only }
        pad_arc_deg: { type: number, description: tilting pads only }
        pivot_offset: { type: number, description: "tilting pads only; fraction of the arc from the leading edge" }
        preload: { type: number, description: tilting pads only }
        first_pivot_deg: { type: number, description: "tilting pads only; pivot of pad 1 from +x towards +y" }
    BearingPressureFilm:
      type: object
      required: [theta0_deg, arc_deg, n_theta, n_z, p]
      properties:
        theta0_deg: { type: number, description: start of the film (pad leading edge) }
        arc_deg: { type: number }
        n_theta: { type: integer }
        n_z: { type: integer }
        p:
          type: array
          description: "Pa, n_z rows (z from −L/2 to L/2) of n_theta values (angle from theta0_deg over arc_deg)"
          items: { type: array, items: { type: number } }
    BearingCoefficientsResult:
      type: object
      required: [speed_rpm, frequency_dependent, bearings]
      properties:
        speed_rpm: { type: array, items: { type: number } }
        frequency_dependent: { type: boolean }
        bearings: { type: array, items: { $ref: "#/components/schemas/BearingCoefficients" } }
        pressure:
          type: object
          description: the first bearing's film pressure at the highest speed (short model Ocvirk's closed form on a 5° grid)
          required: [bearing, speed_rpm, length, films]
          properties:
            bearing: { type: string }
            speed_rpm: { type: number }
            length: { type: number, description: m }
            films: { type: array, items: { $ref: "#/components/schemas/BearingPressureFilm" } }
    SweepParameter:
      type: object
      description: |
        One swept quantity of the unit, addressed by JSON Pointer (RFC 6901, ~0 for ~, ~1 for /)
        into the unit document; the pointer must address a number of the unit (else 422 at
        /parameters/i/pointer or /parameters/i/pointers/j when the job is posted). "pointers"
        writes the same value at up to 4 places, e.g. the generator hub and the rotor body
        together (paper B's α). Values are either a range (both ends included, the last
        exactly `to`) or a list; give exactly one of pointer / pointers and one of values /
        {from, to, steps}.
      additionalProperties: false
      allOf:
        - oneOf:
            - required: [pointer]
            - required: [pointers]
        - oneOf:
            - required: [values]
              not: { anyOf: [{ required: [from] }, { required: [to] }, { required: [steps] }] }
            - required: [from, to, steps]
      properties:
        pointer: { type: string, pattern: "^/", maxLength: 95, examples: ["/generator/rim_offset", "/bearings/0/k/0/0"] }
        pointers:
          type: array
          minItems: 1
          maxItems: 4
          items: { type: string, pattern: "^/", maxLength: 95 }
        from: { type: number }
        to: { type: number, description: must differ from from }
        steps: { type: integer, minimum: 2, maximum: 1001 }
        values: { type: array, minItems: 1, maxItems: 1001, items: { type: number } }
    SweepRequest:
      type: object
      description: |
        A grid of one or two parameters (at most 40401 points), one static or modal analysis
        per point. Per point the unit document is edited at the pointers and validated again
        exactly as a stored unit; a point whose edited unit is invalid (e.g. hub_z off the
        shaft), or whose model or analysis fails, is reported invalid with the reason — the
        job does not fail. Geometry bearings are solved at the analysis speed per point. Grid
        point (i0, i1) is points[i0 + n0 i1] (the first parameter varies fastest); the job is
        split into chunks by rows (values of the second parameter; points for one parameter)
        for the worker pool. The second parameter must not address a place the first sweeps
        (422 at /parameters/1).
      required: [type, parameters, analysis]
      additionalProperties: false
      properties:
        type: { const: sweep }
        bearings: { $ref: "#/components/schemas/BearingSource", description: "applies to every grid point" }
        parameters:
          type: array
          minItems: 1
          maxItems: 2
          description: two parameters give n0 × n1 ≤ 40401 points
          items: { $ref: "#/components/schemas/SweepParameter" }
        analysis:
          type: object
          required: [type, speed_rpm]
          additionalProperties: false
          properties:
            type:
              enum: [static, modal]
              description: |
                static: stationary point under the pull and constant loads + stability of its
                linearization (as the static analysis); modal: eigenvalues at the speed
                (a nonlinear pull linearized about the stationary point; none = found false)
            speed_rpm: { type: number, minimum: 0 }
            modes: { type: integer, minimum: 1, maximum: 16, default: 4, description: lowest frequencies reported per point }
            continuation_steps: { type: integer, minimum: 1, maximum: 1000, description: "static only (422 with modal), as in StaticRequest" }
    SweepPoint:
      type: object
      required: [index, values, valid]
      description: |
        valid = false: only reason follows. found = false: no stationary point (the rotor is
        pulled onto the stator); then stable = false and, for static, the numbers are those of
        the last load factor reached; for modal max_real and min_damping_ratio are null and
        frequencies_hz is empty.
      properties:
        index: { type: array, items: { type: integer, minimum: 0 }, description: "[i0] or [i0, i1]" }
        values: { type: array, items: { type: number } }
        valid: { type: boolean }
        reason:
          type: string
          description: |
            "<where>: <message>" — where is the validator's JSON Pointer into the edited unit
            for an invalid unit; for a failed model build or analysis the core's location
            (not a JSON Pointer)
        found: { type: boolean }
        stable: { type: boolean }
        max_real: { type: [number, "null"], description: "stability margin max Re(λ), rad/s (< 0 stable)" }
        min_damping_ratio: { type: [number, "null"], description: smallest ζ of the reported modes }
        frequencies_hz: { type: array, items: { type: number }, description: lowest damped frequencies }
        load_factor: { type: number, description: static only }
        rotor_displacement: { type: [number, "null"], description: "static only: |q_hub| / ΔR (paper D's e′)" }
        eccentricity: { type: [number, "null"], description: "static only: air-gap eccentricity at the hub / ΔR" }
        rim_displacement:
          type: object
          description: static only, rotor displacement of the rim ends / ΔR
          properties: { top: { type: [number, "null"] }, bottom: { type: [number, "null"] } }
        bearing_loads: { type: array, items: { type: number }, description: "static only: |load| per bearing, N, unit order (at most 16)" }
    SweepResult:
      type: object
      required: [type, analysis, speed_rpm, modes, parameters, shape, counts, points]
      properties:
        type: { const: sweep }
        analysis: { enum: [static, modal] }
        speed_rpm: { type: number }
        modes: { type: integer }
        parameters:
          type: array
          items:
            type: object
            properties:
              pointer: { type: string }
              pointers: { type: array, items: { type: string } }
              values: { type: array, items: { type: number } }
        shape: { type: array, minItems: 2, maxItems: 2, items: { type: integer }, description: "[n0, n1], n1 = 1 for one parameter" }
        counts:
          type: object
          properties:
            stable: { type: integer }
            unstable: { type: integer }
            no_stationary_point: { type: integer }
            invalid: { type: integer }
        points: { type: array, items: { $ref: "#/components/schemas/SweepPoint" } }
    Measurement:
      type: object
      required: [title, sample_rate_hz, channels]
      properties:
        title: { type: string, minLength: 1, maxLength: 255 }
        time: { type: string, description: RFC 3339 }
        speed_rpm: { type: number, minimum: 0, default: 0 }
        power_mw: { type: number }
        excitation: { type: number, minimum: 0, maximum: 1.5, description: fraction of rated excitation }
        notes: { type: string, maxLength: 4096 }
        sample_rate_hz:
          oneOf: [{ type: number, exclusiveMinimum: 0 }, { $ref: "#/components/schemas/Quantity" }]
        channels:
          type: array
          minItems: 1
          maxItems: 64
          items: { $ref: "#/components/schemas/MeasurementChannel" }
    MeasurementChannel:
      type: object
      required: [name, kind, samples]
      properties:
        name: { type: string, minLength: 1, maxLength: 63, description: "unique; no commas, quotes or line breaks" }
        kind:
          type: string
          enum: [spoke_strain, temperature_strain, load_cell, displacement, shaft_strain_axial,
                 shaft_strain_torsion, shaft_strain_bending, keyphasor]
        bearing: { type: string, description: "a bearing of the unit; required for spoke_strain, load_cell, temperature_strain, displacement" }
        angle_deg: { type: number, description: "spoke / pin / probe direction from x; required for spoke_strain, load_cell, displacement" }
        inclination_deg: { type: number, exclusiveMinimum: -90, exclusiveMaximum: 90, default: 0 }
        E: { type: number, exclusiveMinimum: 0, description: "Pa; required for spoke_strain" }
        area: { type: number, exclusiveMinimum: 0, description: "m^2; required for spoke_strain" }
        k: { type: number, exclusiveMinimum: 0, description: "N per unit strain; required for load_cell" }
        samples: { type: array, minItems: 2, items: { type: number }, description: "SI (strain m/m, displacement m); same count in every channel" }
    MeasurementMeta:
      type: object
      description: Measurement without samples, plus n_samples, id, unit_id, created_at
      properties:
        id: { type: integer }
        unit_id: { type: integer }
        title: { type: string }
        time: { type: string }
        speed_rpm: { type: number }
        power_mw: { type: number }
        excitation: { type: number }
        notes: { type: string }
        sample_rate_hz: { type: number }
        n_samples: { type: integer }
        channels: { type: array, items: { type: object } }
        created_at: { type: string, format: date-time }
        created_by: { type: [string, "null"], description: the token that uploaded it }
    MeasurementPreview:
      allOf:
        - { $ref: "#/components/schemas/MeasurementMeta" }
        - type: object
          properties:
            preview:
              type: object
              properties:
                step: { type: integer, description: every step-th sample (at most 500 points) }
                t_s: { type: array, items: { type: number } }
                channels:
                  type: array
                  items:
                    type: object
                    properties:
                      name: { type: string }
                      min: { type: number }
                      max: { type: number }
                      mean: { type: number }
                      samples: { type: array, items: { type: number } }
    MeasurementSummary:
      type: object
      properties:
        id: { type: integer }
        unit_id: { type: integer }
        title: { type: string }
        time: { type: string }
        speed_rpm: { type: number }
        power_mw: { type: number }
        excitation: { type: number, description: fraction of rated excitation }
        sample_rate_hz: { type: number }
        n_channels: { type: integer }
        n_samples: { type: integer }
        created_at: { type: string, format: date-time }
    MeasRecordRef:
      type: object
      description: one of measurement_id / measurement, and optionally one of reference_measurement_id / reference
      properties:
        measurement_id: { type: integer, minimum: 1, description: a record of the same unit }
        measurement: { $ref: "#/components/schemas/Measurement" }
        reference_measurement_id: { type: integer, minimum: 1, description: the standstill record (pre-load) }
        reference: { $ref: "#/components/schemas/Measurement" }
    MeasBearingLoadRequest:
      allOf:
        - { $ref: "#/components/schemas/MeasRecordRef" }
        - type: object
          required: [type]
          properties:
            type: { const: bearing_load }
            bearings: { type: array, items: { type: string }, maxItems: 32 }
            lowpass_hz: { type: number, minimum: 0, default: 30 }
            bandpass:
              type: object
              required: [from_hz, to_hz]
              properties: { from_hz: { type: number }, to_hz: { type: number } }
            filter_order: { type: integer, minimum: 1, maximum: 8, default: 4 }
            orbit_points: { type: integer, minimum: 16, maximum: 20000, default: 500 }
            orbit_revolutions: { type: number, exclusiveMinimum: 0, default: 5 }
    MeasSpectrumRequest:
      allOf:
        - { $ref: "#/components/schemas/MeasRecordRef" }
        - type: object
          required: [type]
          properties:
            type: { const: spectrum }
            channels: { type: array, items: { type: string } }
            bearings: { type: array, items: { type: string } }
            segment: { type: integer, minimum: 8 }
            overlap: { type: integer, minimum: 0 }
            mains_hz: { type: number, minimum: 0, default: 50 }
            max_peaks: { type: integer, minimum: 1, maximum: 100, default: 10 }
            max_freq_hz: { type: number, exclusiveMinimum: 0 }
            lowpass_hz: { type: number, minimum: 0, default: 0 }
            filter_order: { type: integer, minimum: 1, maximum: 8, default: 4 }
    MeasShaftLoadsRequest:
      allOf:
        - { $ref: "#/components/schemas/MeasRecordRef" }
        - type: object
          required: [type]
          properties:
            type: { const: shaft_loads }
            section:
              type: object
              required: [outer_radius, E, nu]
              properties:
                outer_radius: { type: number, exclusiveMinimum: 0 }
                inner_radius: { type: number, minimum: 0, default: 0 }
                E: { type: number, exclusiveMinimum: 0 }
                nu: { type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5 }
    MeasIdentificationRequest:
      allOf:
        - { $ref: "#/components/schemas/MeasRecordRef" }
        - type: object
          required: [type, bearing]
          properties:
            type: { const: bearing_identification }
            bearing: { type: string }
            lowpass_hz: { type: number, minimum: 0, default: 8 }
            rows: { type: integer, minimum: 3, maximum: 100, default: 3 }
            cond_max: { type: number, exclusiveMinimum: 0, default: 1000 }
            stride: { type: integer, minimum: 1, default: 1 }
            bins: { type: integer, minimum: 1, maximum: 3600, default: 144 }
            filter_order: { type: integer, minimum: 1, maximum: 8, default: 4 }
    XY: { type: object, properties: { x: { type: number }, y: { type: number } } }
    BearingLoadResult:
      type: object
      description: bearing loads (N) from spoke strains / load cells; the force the shaft puts on the bearing
      properties:
        measurement: { type: string }
        speed_rpm: { type: number }
        sample_rate_hz: { type: number }
        lowpass_hz: { type: number }
        notes: { type: array, items: { type: string } }
        bearings:
          type: array
          items:
            type: object
            properties:
              name: { type: string }
              gauges: { type: integer }
              preload_compensated: { type: boolean }
              temperature_compensated: { type: boolean }
              mean: { $ref: "#/components/schemas/XY" }
              std: { $ref: "#/components/schemas/XY" }
              mean_magnitude: { type: number }
              mean_direction_deg: { type: number }
              dynamic:
                type: array
                items:
                  type: object
                  properties:
                    label: { type: string, enum: [1x, 2x, blade_passing] }
                    freq_hz: { type: number }
                    x: { type: object, properties: { amp: { type: number }, phase_deg: { type: number } } }
                    y: { type: object, properties: { amp: { type: number }, phase_deg: { type: number } } }
              band:
                type: object
                properties: { from_hz: { type: number }, to_hz: { type: number }, std: { $ref: "#/components/schemas/XY" } }
              orbit: { type: object, properties: { x: { type: array, items: { type: number } }, y: { type: array, items: { type: number } } } }
              time: { type: object, description: "decimated load time series, s and N", properties: { t_s: { type: array, items: { type: number } }, fx: { type: array, items: { type: number } }, fy: { type: array, items: { type: number } } } }
    SpectrumResult:
      type: object
      description: Welch amplitude spectra with labelled peaks
      properties:
        measurement: { type: string, description: the record's title }
        speed_rpm: { type: number }
        sample_rate_hz: { type: number }
        df_hz: { type: number }
        running_hz: { type: number }
        segment: { type: integer }
        spectra:
          type: array
          items:
            type: object
            properties:
              name: { type: string }
              unit: { type: string, description: "unit of the channel: m/m (strain), m (displacement), 1 (keyphasor), N (derived bearing loads)" }
              segments: { type: integer }
              amp: { type: array, items: { type: number }, description: "bin k at k * df_hz" }
              peaks:
                type: array
                items:
                  type: object
                  properties:
                    freq_hz: { type: number }
                    amp: { type: number }
                    label: { type: string, enum: [1x, 2x, blade_passing, vortex_rope, mains, 2x_mains, unknown] }
    MeasStats:
      type: object
      properties:
        mean: { type: number }
        std: { type: number }
        min: { type: number }
        max: { type: number }
    ShaftLoadsResult:
      type: object
      description: each quantity {mean, std, min, max}; absent when its gauges are missing
      properties:
        measurement: { type: string, description: the record's title }
        speed_rpm: { type: number }
        section:
          type: object
          properties:
            outer_radius: { type: number, description: m }
            inner_radius: { type: number, description: m }
            E: { type: number, description: Pa }
            nu: { type: number }
        axial_force: { $ref: "#/components/schemas/MeasStats", description: N }
        torque: { $ref: "#/components/schemas/MeasStats", description: N·m }
        bending_moment_x: { $ref: "#/components/schemas/MeasStats", description: N·m }
        bending_moment_y: { $ref: "#/components/schemas/MeasStats", description: N·m }
        bending_stress: { $ref: "#/components/schemas/MeasStats", description: Pa }
        power: { $ref: "#/components/schemas/MeasStats", description: W }
    IdentificationResult:
      type: object
      description: bearing stiffness and damping identified from loads and displacements (paper C); medians over the accepted sets
      properties:
        measurement: { type: string, description: the record's title }
        bearing: { type: string }
        k: { type: number, description: N/m }
        c: { type: number, description: N·s/m }
        k_iqr: { type: number }
        c_iqr: { type: number }
        n_sets: { type: integer }
        n_accepted: { type: integer }
        accepted_fraction: { type: number }
        samples_per_rev: { type: number }
        cond_max: { type: number }
        polar:
          type: object
          properties:
            angle_deg: { type: array, items: { type: number } }
            k: { type: array, items: { type: [number, "null"] } }
            c: { type: array, items: { type: [number, "null"] } }
            count: { type: array, items: { type: integer } }
    ModelComparisonRequest:
      description: |
        The unit model's bearing loads at the record's speed — static solution (core/static.h:
        stator eccentricity, turbine lateral force, magnetic pull) plus the unbalance response
        at that speed (the 1x part) — beside the measured ones (the bearing_load analysis of
        the record: pre-load, temperature compensation, low-pass). Units with geometry
        bearings are refused (422; typed coefficients only). Phases are relative to the
        record's first sample (align the record with the keyphasor for a meaningful 1x
        phase). A unit without a stationary point at the speed fails the job.
      allOf:
        - { $ref: "#/components/schemas/MeasRecordRef" }
        - type: object
          required: [type]
          additionalProperties: false
          properties:
            type: { const: model_comparison }
            measurement_id: {}
            measurement: {}
            reference_measurement_id: {}
            reference: {}
            lowpass_hz: { $ref: "#/components/schemas/CalibLowpass" }
    CalibLowpass:
      type: number
      minimum: 0
      description: passed to the bearing_load analysis of the records (default 30 Hz; 0 = no low-pass)
    CalibrateRequest:
      description: |
        Levenberg–Marquardt fit of the chosen parameters to the measured loads: residuals
        model − measured per measured bearing [static x, y, Re/Im of the 1x x and y
        amplitudes] in N; the unbalance fitted as (e cos φ, e sin φ); start at the unit's
        values. Uncertainty from s² (JᵀJ)⁻¹, s² = |r|² / (m − p). Units with geometry
        bearings are refused (422). A parameter the loads do not depend on fails the job
        when it runs (problem status 422, code CORE_E_SINGULAR, pointer /parameters).
      allOf:
        - { $ref: "#/components/schemas/MeasRecordRef" }
        - type: object
          required: [type, parameters]
          additionalProperties: false
          properties:
            type: { const: calibrate }
            measurement_id: {}
            measurement: {}
            reference_measurement_id: {}
            reference: {}
            lowpass_hz: { $ref: "#/components/schemas/CalibLowpass" }
            parameters:
              type: array
              minItems: 1
              uniqueItems: true
              items: { enum: [stator_eccentricity, unbalance, bearing_stiffness_scale] }
              description: stator_eccentricity needs a unit with a generator
            body:
              type: string
              description: rigid body whose unbalance is fitted (required with "unbalance", refused without)
            bearings:
              type: array
              minItems: 1
              items: { type: string }
              description: bearings whose k is scaled (default all; only with bearing_stiffness_scale)
            max_iter: { type: integer, minimum: 1, maximum: 1000, default: 50 }
            tol: { type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 1.0e-10, description: relative step and residual change }
    PullSeparationRequest:
      type: object
      description: |
        Paper A Fig 5: q(E) = a + b E² regressed over the records (least-squares line in E²).
        a (the excitation-independent intercept) is the mechanical part, b E² the magnetic
        part (pull ~ flux² ~ excitation²; the parts are taken to add in phase). Exactly one
        of measurement_ids / measurements (422 at /measurements for both); every record
        needs `excitation` (422 at /measurement_ids/i or /measurements/i otherwise), with at
        least two different excitation levels. A bearing enters the result when every record
        measures it; with quantity 1x a record without a 1x load of it fails the job.
      required: [type]
      additionalProperties: false
      oneOf:
        - required: [measurement_ids]
        - required: [measurements]
      properties:
        type: { const: pull_separation }
        measurement_ids:
          type: array
          minItems: 2
          maxItems: 64
          items: { type: integer, minimum: 1 }
          description: stored records of this unit
        measurements:
          type: array
          minItems: 2
          maxItems: 64
          items: { $ref: "#/components/schemas/Measurement" }
        reference_measurement_id: { type: integer, minimum: 1, description: the standstill record (pre-load) }
        reference: { $ref: "#/components/schemas/Measurement" }
        lowpass_hz: { $ref: "#/components/schemas/CalibLowpass" }
        quantity:
          enum: ["1x", static]
          default: "1x"
          description: the 1x orbit's major semi-axis, or the static load magnitude
    LoadPair:
      type: object
      description: a bearing's load, N (the force the shaft puts on the bearing)
      properties:
        static: { $ref: "#/components/schemas/XY" }
        magnitude: { type: number }
        direction_deg: { type: number }
        1x:
          type: object
          description: present when the record turns
          properties:
            x: { type: object, properties: { amp: { type: number }, phase_deg: { type: number } } }
            y: { type: object, properties: { amp: { type: number }, phase_deg: { type: number } } }
            major: { type: number, description: orbit semi-axis }
            minor: { type: number }
    ComparisonBearing:
      type: object
      properties:
        name: { type: string }
        measured: { $ref: "#/components/schemas/LoadPair" }
        model: { $ref: "#/components/schemas/LoadPair" }
        difference:
          type: object
          description: "static_x, static_y: model − measured; 1x_x, 1x_y: |X_model − X_measured| (N, when the record turns)"
          properties:
            static_x: { type: number }
            static_y: { type: number }
            1x_x: { type: number }
            1x_y: { type: number }
    ModelComparisonResult:
      type: object
      properties:
        measurement: { type: string, description: the record's title }
        speed_rpm: { type: number }
        model:
          type: object
          description: the unit's own constant loads used
          properties:
            stator_eccentricity: { $ref: "#/components/schemas/XY" }
            lateral_force: { $ref: "#/components/schemas/XY" }
        bearings: { type: array, items: { $ref: "#/components/schemas/ComparisonBearing" } }
    CalibrateResult:
      type: object
      properties:
        measurement: { type: string, description: the record's title }
        speed_rpm: { type: number }
        parameters:
          type: array
          items:
            type: object
            properties:
              name: { enum: [stator_eccentricity_x, stator_eccentricity_y, unbalance_x, unbalance_y, bearing_stiffness_scale] }
              unit: { enum: [m, "1"] }
              initial: { type: number }
              value: { type: number }
              std: { type: [number, "null"], description: null when there are no more residuals than parameters }
        unbalance:
          type: object
          description: present when the unbalance is fitted
          properties:
            body: { type: string }
            eccentricity: { type: number, description: m }
            phase_deg: { type: number }
            m_e: { type: number, description: kg m }
            eccentricity_std: { type: number }
            phase_std_deg: { type: number }
        residual:
          type: object
          properties:
            initial_rms: { type: number, description: N }
            rms: { type: number, description: N }
            norm: { type: number, description: N }
            count: { type: integer, description: residuals }
            dof: { type: integer, description: residuals − parameters }
        iterations: { type: integer }
        converged: { type: boolean }
        bearings: { type: array, items: { $ref: "#/components/schemas/ComparisonBearing" }, description: measured beside the fitted model }
    PullSeparationResult:
      type: object
      properties:
        quantity: { enum: ["1x", static] }
        model: { type: string, description: the regression model in words }
        bearings:
          type: array
          items:
            type: object
            properties:
              name: { type: string }
              mechanical: { type: number, description: "a, N" }
              mechanical_std: { type: number, description: "N (0 with two records)" }
              magnetic_coefficient: { type: number, description: "b, N at excitation 1" }
              magnetic_coefficient_std: { type: number }
              r2: { type: number }
              points:
                type: array
                items:
                  type: object
                  properties:
                    measurement: { type: string, description: the record's title }
                    excitation: { type: number }
                    value: { type: number, description: "q, N" }
                    magnetic: { type: number, description: "b E², N" }

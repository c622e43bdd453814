openapi: 3.1.0
info:
  title: hydrorotor
  version: 1.0.0
  summary: Rotor dynamics of vertical hydropower units (Gustavsson 2008) as a service.
  description: |
    The contract of API.md as OpenAPI 3.1. SI units everywhere; the only non-SI fields carry
    their unit in the name (`*_rpm`, `*_hz`, `*_deg`). Ids of units, jobs and measurements are
    positive integers. Timestamps are RFC 3339 UTC (`2026-12-14T07:18:02.123Z`). Errors are
    `application/problem+json` (RFC 9457) with `errors[]` naming offending fields by JSON
    Pointer. Request bodies are capped at 8 MiB (413). POST and PUT need
    `Content-Type: application/json` (415). Every response carries `X-Request-Id`.
  license:
    name: proprietary
servers:
  - url: http://127.0.0.1:8080
paths:
  /healthz:
    get:
      operationId: healthz
      summary: Liveness and database check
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
        "503":
          description: Database unavailable
          headers:
            Retry-After: { $ref: "#/components/headers/RetryAfter" }
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus text exposition
      description: |
        hydrorotor_http_requests_total{route,status} (counter), hydrorotor_jobs{state} (gauge),
        hydrorotor_queue_depth (gauge), hydrorotor_job_run_seconds_sum / _count (summary).
      responses:
        "200":
          description: Metrics
          content:
            text/plain:
              schema: { type: string }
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
  /api/v1/units:
    post:
      operationId: createUnit
      summary: Store a unit (revision 1)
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
      responses:
        "200":
          description: The unit
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StoredUnit" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
    put:
      operationId: putUnit
      summary: Store a new revision (old revisions stay)
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/Unit" }
      responses:
        "200":
          description: The new revision
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StoredUnit" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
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
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Job" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "413": { $ref: "#/components/responses/TooLarge" }
        "415": { $ref: "#/components/responses/MediaType" }
        "422": { $ref: "#/components/responses/Unprocessable" }
        "503": { $ref: "#/components/responses/QueueFull" }
  /api/v1/units/{id}/measurements:
    parameters:
      - { $ref: "#/components/parameters/UnitId" }
    post:
      operationId: storeMeasurement
      summary: Store a measurement record (schema of API.md "Measurements")
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/Measurement" }
      responses:
        "201":
          description: Stored
          headers:
            Location:
              description: /api/v1/units/{id}/measurements/{mid}
              schema: { type: string }
          content:
            application/json:
              schema:
                type: object
                properties:
                  id: { type: integer }
                  unit_id: { type: integer }
                  title: { type: string }
                  time: { type: string }
                  created_at: { type: string, format: date-time }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "415": { $ref: "#/components/responses/MediaType" }
        "422": { $ref: "#/components/responses/Unprocessable" }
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
                required: [jobs]
                properties:
                  jobs:
                    type: array
                    items: { $ref: "#/components/schemas/Job" }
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
      parameters:
        - { name: format, in: query, schema: { type: string, enum: [json, csv], default: json } }
      responses:
        "200":
          description: Result (shape per analysis type, API.md)
          content:
            application/json:
              schema:
                oneOf:
                  - { $ref: "#/components/schemas/ModalResult" }
                  - { $ref: "#/components/schemas/CampbellResult" }
                  - { type: object }
            text/csv:
              schema: { type: string }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "409": { $ref: "#/components/responses/Conflict" }
  /api/v1/jobs/{jid}/plots/{plot}.svg:
    parameters:
      - { $ref: "#/components/parameters/JobId" }
      - name: plot
        in: path
        required: true
        description: campbell, stability, root-locus, mode-shape, response, ... (per analysis type)
        schema: { type: string }
    get:
      operationId: getPlot
      summary: Server-rendered SVG
      parameters:
        - { name: mode, in: query, description: "mode-shape: 1-based mode", schema: { type: integer, minimum: 1 } }
      responses:
        "200":
          description: SVG 1.1
          content:
            image/svg+xml:
              schema: { type: string }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotFound" }
        "409": { $ref: "#/components/responses/Conflict" }
  /:
    get:
      operationId: dashboard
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
      summary: A file of the dashboard (fixed allowlist of web/)
      parameters:
        - { name: file, in: path, required: true, schema: { type: string, pattern: "^[A-Za-z0-9._-]+$" } }
      responses:
        "200": { description: The file }
        "404": { $ref: "#/components/responses/NotFound" }
components:
  parameters:
    UnitId: { name: id, in: path, required: true, schema: { type: integer, minimum: 1 } }
    JobId: { name: jid, in: path, required: true, schema: { type: integer, minimum: 1 } }
  headers:
    RetryAfter:
      description: Seconds to wait before retrying
      schema: { type: integer }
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
      description: Body larger than 8 MiB
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    MediaType:
      description: Content-Type is not application/json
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
      properties:
        name: { type: string }
        z: { type: number }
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
        geometry: { type: object, description: plain or tilting_pad (API.md) }
        min_speed_rpm: { type: number }
    Unit:
      type: object
      required: [materials, shaft]
      properties:
        name: { type: string }
        rated_speed_rpm: { type: number }
        materials:
          type: object
          additionalProperties: { $ref: "#/components/schemas/Material" }
        shaft:
          type: object
          required: [sections]
          properties:
            theory: { type: string, enum: [timoshenko, euler-bernoulli], default: timoshenko }
            sections:
              type: array
              items: { $ref: "#/components/schemas/Section" }
        rigid_bodies:
          type: array
          items: { $ref: "#/components/schemas/RigidBody" }
        bearings:
          type: array
          items: { $ref: "#/components/schemas/Bearing" }
        generator: { type: object }
        turbine: { type: object }
        damping:
          type: object
          properties:
            mass_proportional: { type: number }
            stiffness_proportional: { type: number }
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
      properties:
        from: { type: number }
        to: { type: number }
        steps: { type: integer, minimum: 1, description: speed points, both ends included }
    AnalysisRequest:
      type: object
      required: [type]
      properties:
        type: { type: string, enum: [modal, campbell, unbalance_response] }
        speed_rpm:
          oneOf:
            - { type: number }
            - { $ref: "#/components/schemas/SpeedRange" }
        modes: { type: integer, minimum: 1, default: 10 }
        orders: { type: array, items: { type: number } }
        points: { type: array, items: {} }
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
        type: { type: string }
        status: { $ref: "#/components/schemas/JobStatus" }
        progress: { type: number, minimum: 0, maximum: 1 }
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
    Complex:
      type: object
      properties:
        re: { type: number }
        im: { type: number }
    ModalResult:
      type: object
      properties:
        speed_rpm: { type: number }
        stable: { type: boolean }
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
        overdamped:
          type: array
          items:
            type: object
            properties:
              sigma: { type: number }
              natural_freq_hz: { type: number }
              damping_ratio: { type: number }
    CampbellResult:
      type: object
      properties:
        speed_rpm: { type: array, items: { type: number } }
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
        critical_speeds:
          type: array
          items:
            type: object
            properties:
              order: { type: number }
              mode: { type: integer }
              whirl: { type: string }
              speed_rpm: { type: number }
              freq_hz: { type: number }
    Measurement:
      type: object
      required: [title]
      properties:
        title: { type: string }
        time: { type: string, format: date-time }
        speed_rpm: { type: number }
        power_mw: { type: number }
        excitation: { type: string }
        notes: { type: string }
        sample_rate_hz: { type: number }
        channels: { type: array, items: { type: object } }

openapi: 3.1.0
# The machine-readable contract of `alad serve`. It describes what the daemon does today; where
# docs/api.md says otherwise, the difference is noted in the description concerned ("Today:").
# The daemon embeds this file (converted to JSON at build time) and serves it at
# /api/v1/openapi.json; the black-box suite checks every response it receives against it.
info:
  title: ALA daemon API
  version: 0.1.0
  summary: Training jobs for evolved Elman networks, their statistics, event streams and genomes.
  description: |
    `alad serve` takes training jobs over HTTP/JSON, queues their runs in SQLite, runs them on a
    pool of workers, stores every generation's statistics, streams them live as Server-Sent
    Events and serves the best genomes. The prose version of this contract is docs/api.md; the
    model's rules (job configuration, genome file, life record) are SPEC.md sections 7 to 11.

    Conventions:
    - Request bodies are JSON (`Content-Type: application/json`, else 415), at most 1 MiB (413)
      and 32 levels deep (400), sent with a `Content-Length` (a chunked body is 411). A key
      given twice in one object is `400 invalid_json` with `field` its path (`ga.population`).
    - Ids in paths and integers in query strings are ASCII digits without sign or leading zeros.
    - Timestamps are UTC ISO-8601 strings with milliseconds (`2026-01-31T12:00:00.123Z`).
    - Every error has the shape of `Error`, with the status its `code` maps to.
    - A method that a path does not list is answered `405 method_not_allowed` with an `Allow`
      header (on /api/ routes with a token set, a request without a valid token is answered 401
      first). `HEAD` is answered like `GET` without a body, and `Allow` lists it wherever it
      lists `GET`. Malformed requests (request line, headers) are answered `400 bad_request`, a
      request line over 8 KiB `414 uri_too_long`, a method HTTP does not define `501
      not_implemented`, by the transport, before any route. A request that has not arrived
      whole (head and body) within `--request-timeout` seconds of its first byte is answered
      `408 request_timeout` and closed; a head over 16 KiB or 256 header lines is `431
      headers_too_large`. Header syntax is strict (RFC 9112 section 5): whitespace before a
      colon, a line without one, a bare CR or a control character, or `Transfer-Encoding` with
      `Content-Length`, is `400 bad_request`, and the connection closed. These
      answers, which no operation lists since any request may get them, are declared under
      `components/responses` as `MethodNotAllowed` (405), `RequestTimeout` (408), `UriTooLong`
      (414), `HeadersTooLarge` (431) and `NotImplemented` (501); the connection is closed after
      each.
    - Any /api/v1 route may answer `503 storage_unavailable` when the database cannot be
      reached or written (read-only, gone, replaced; PostgreSQL down); the daemon recovers by
      itself once it can again.
    - Every response a route answers carries `X-Request-Id`: the request's own (when it is at
      most 64 printable characters) or one the daemon made; the access log (debug) names it.
    - A 503 carries `Retry-After` (seconds).
  license:
    name: Proprietary (the ALA project)
    identifier: LicenseRef-ALA
servers:
  - url: http://127.0.0.1:8080
    description: the default bind address and port of `alad serve`
tags:
  - name: jobs
    description: Training jobs, their runs, statistics and events.
  - name: genomes
    description: Best genomes and their lives.
  - name: studies
    description: Studies (variants x seeds) and their results.
  - name: service
    description: Configuration defaults, health, metrics and this description.
  - name: dashboard
    description: The dashboard's static files.
security:
  - {}
  - bearer: []
paths:
  /api/v1/defaults:
    get:
      tags: [service]
      operationId: getDefaults
      summary: The default job configuration
      description: SPEC.md section 9, every field present (Table 1 of the paper).
      responses:
        "200":
          description: The default configuration.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/JobConfig"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/openapi.json:
    get:
      tags: [service]
      operationId: getOpenApi
      summary: This description, as JSON
      description: docs/openapi.yaml converted to JSON when alad was built, with an `ETag`.
      parameters:
        - $ref: "#/components/parameters/IfNoneMatch"
      responses:
        "200":
          description: The OpenAPI document.
          headers:
            ETag: {$ref: "#/components/headers/ETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControl"}
          content:
            application/json:
              schema:
                type: object
                required: [openapi, info, paths]
                properties:
                  openapi: {type: string, pattern: "^3\\.1\\."}
                  info: {type: object}
                  paths: {type: object}
        "304": {$ref: "#/components/responses/NotModified"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/version:
    get:
      tags: [service]
      operationId: getVersion
      summary: The version and git commit alad was built from
      description: The same as `alad --version` and the labels of the `ala_build_info` metric.
      responses:
        "200":
          description: The build.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [version, commit]
                properties:
                  version: {type: string, description: CMake's project version, example: 0.1.0}
                  commit:
                    type: string
                    description: The short git commit CMake was configured from, or `unknown`.
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs:
    get:
      tags: [jobs]
      operationId: listJobs
      summary: List jobs, newest first
      description: |
        Pages by id: pass the `next_before` of a page as `before` to get the next one;
        `next_before` is null on the last page (even when it is full). A query parameter this
        route does not take (`?stauts=failed`) is `400 invalid_parameter` naming it in `field`.
      parameters:
        - name: status
          in: query
          description: Only jobs in this state.
          schema: {$ref: "#/components/schemas/Status"}
        - name: limit
          in: query
          description: Jobs per page.
          schema: {type: integer, minimum: 1, maximum: 100, default: 20}
        - name: before
          in: query
          description: Only jobs with a smaller id.
          schema: {$ref: "#/components/schemas/Id"}
        - name: tag
          in: query
          description: Only jobs whose configuration's `tags` hold this tag.
          schema: {type: string}
        - name: name
          in: query
          description: Only jobs of this name (the whole name).
          schema: {type: string}
        - name: study
          in: query
          description: Only the jobs of this study.
          schema: {$ref: "#/components/schemas/Id"}
        - name: view
          in: query
          description: |
            `summary`: each job at a glance (JobBrief: no configuration, no runs), for long
            lists; `full` (the default): each job as `GET /api/v1/jobs/{id}` shows it.
          schema: {type: string, enum: [full, summary], default: full}
      responses:
        "200":
          description: A page of jobs.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/JobList"}
        "400": {$ref: "#/components/responses/InvalidParameter"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}
    post:
      tags: [jobs]
      operationId: submitJob
      summary: Submit a job
      description: |
        Every field of the configuration is optional and takes its default. With an
        `Idempotency-Key`, a request repeating an earlier one (the same configuration once
        defaults are filled in) creates nothing: it is answered with the original response
        (`201` and the body the first request got, the job as it was then) and
        `Idempotent-Replayed: true`. Keys expire 24 hours after their first use (then the key
        makes a new job); they go with their job when it is deleted.
      parameters:
        - $ref: "#/components/parameters/IdempotencyKey"
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/JobConfigInput"}
            example: {name: quick, runs: 4, ga: {population: 200, max_generations: 300}}
      responses:
        "201":
          description: |
            The job was created and queued; or a replay of that answer (same body, with
            `Idempotent-Replayed: true`).
          headers:
            Location: {$ref: "#/components/headers/Location"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "200":
          description: |
            A repeated request with an `Idempotency-Key` first used before schema version 3
            (no response kept): the job as it is now; nothing was created.
          headers:
            Location: {$ref: "#/components/headers/Location"}
            Idempotent-Replayed:
              description: Always `true`.
              required: true
              schema: {type: string, const: "true"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "400":
          description: |
            `invalid_json` (body empty, not JSON, not an object, too deep; a key given twice in
            one object, a number outside a double's range such as `1e-400`, or NUL in a string:
            `field` names it, e.g. `ga.population`), `invalid_config`
            (a field breaks a rule, or is unknown, at the top level too: `field` names it),
            `invalid_parameter`
            (`Idempotency-Key`), `bad_request`.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_json, invalid_config, invalid_parameter, bad_request]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "409":
          description: The `Idempotency-Key` was used before with another configuration.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {const: idempotency_conflict}
                  field: {const: Idempotency-Key}
        "411": {$ref: "#/components/responses/LengthRequired"}
        "413": {$ref: "#/components/responses/BodyTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [jobs]
      operationId: getJob
      summary: One job
      responses:
        "200":
          description: The job.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "400": {$ref: "#/components/responses/InvalidId"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}
    delete:
      tags: [jobs]
      operationId: deleteJob
      summary: Delete a job that is not running
      description: |
        Removes the job with its runs, statistics, checkpoints, events and idempotency keys.
        Open event streams of the job end. Today the 204 carries `Content-Length: 0` (cpp-httplib 0.11 adds it to every response without a body).
      responses:
        "204":
          description: Deleted.
        "400": {$ref: "#/components/responses/InvalidId"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: The job is running; cancel it first.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {const: job_running}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}/cancel:
    parameters:
      - $ref: "#/components/parameters/JobId"
    post:
      tags: [jobs]
      operationId: cancelJob
      summary: Cancel a job
      description: |
        Queued runs are cancelled at once; running runs stop after their current generation and
        keep their statistics and best genome. Answered once the runs have stopped (waiting up
        to 5 s). Cancelling a cancelled job is harmless. No body is needed; a body sent anyway is
        ignored but must say `Content-Type: application/json` (else 415).
      responses:
        "200":
          description: The job after the cancel.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "400": {$ref: "#/components/responses/InvalidId"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: The job has completed or failed.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {const: job_finished}
        "411": {$ref: "#/components/responses/LengthRequired"}
        "413": {$ref: "#/components/responses/BodyTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}/extend:
    parameters:
      - $ref: "#/components/parameters/JobId"
    post:
      tags: [jobs]
      operationId: extendJob
      summary: Extend a finished job to more generations
      description: |
        A completed or cancelled job goes on to a higher `max_generations`, continuing from its
        checkpoints: its runs that stopped at their limit (or were cancelled) are queued again,
        and the result equals, bit for bit, a job that had the higher `max_generations` from
        the start. Solved runs stay as they are (a lockstep job is extended whole or not at
        all). The job's configuration shows the new limit; its event log goes on after its
        first `end` event, and ends with another.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              required: [max_generations]
              properties:
                max_generations:
                  type: integer
                  maximum: 1000000
                  description: Above the job's own.
      responses:
        "200":
          description: The job, queued again.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "400":
          description: |
            The body is not an object (`invalid_json`), or `max_generations` is missing, not an
            integer, not above the job's, or another member is given (`invalid_parameter`,
            `field` names it).
          content:
            application/problem+json:
              schema: {$ref: "#/components/schemas/Error"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: |
            The job has not finished (`job_running`), or it failed or has no run that stopped at
            its limit (`job_finished`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [job_running, job_finished]}
        "411": {$ref: "#/components/responses/LengthRequired"}
        "413": {$ref: "#/components/responses/BodyTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}/stats:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [jobs]
      operationId: getStats
      summary: Generation records of a job
      description: |
        SPEC.md section 7 records in (run, generation) order. Without `run` and `after`, pages
        through the whole job: pass a page's `next` as `cursor` to get the next page; `next` is
        null on the last page. To page through one run, pass `run` and the last generation seen
        as `after` (then there is no `next`); `after` without `run` applies to every run. A `run`
        the job does not have is `404 not_found` (`field`: `run`), as for `runs/{run}/best`.
        With `format=csv`, every record that `run` and `after` select, as one CSV download
        (`text/csv; charset=utf-8`, RFC 4180 with CRLF line ends, streamed chunked): a header
        line `run,generation,best,mean,min,median,std,solved,agent_steps,elapsed_ms` (plus
        `test_mean,test_survived` for a job with test worlds), then a line a record, numbers as
        in the JSON (whole ages as integers); `limit` and `cursor` are refused with it.
      parameters:
        - name: run
          in: query
          description: Only this run.
          schema: {type: integer, minimum: 0, maximum: 1000000}
        - name: after
          in: query
          description: Only generations after this one.
          schema: {type: integer, minimum: 0, maximum: 1000000000}
        - name: limit
          in: query
          description: Records at most.
          schema: {type: integer, minimum: 1, maximum: 10000, default: 1000}
        - name: cursor
          in: query
          description: The `next` of an earlier page (opaque); not with `run` or `after`.
          schema: {type: string}
        - name: format
          in: query
          description: "`json` (default), or `csv`: every selected record as CSV."
          schema: {type: string, enum: [json, csv], default: json}
      responses:
        "200":
          description: The records (as CSV with `format=csv`).
          headers:
            Content-Disposition:
              description: |
                With `format=csv`: `attachment; filename="job-ID-stats.csv"` (with `run`:
                `job-ID-run-R-stats.csv`).
              schema:
                type: string
                pattern: "^attachment; filename=\"job-[1-9][0-9]*(-run-[0-9]+)?-stats\\.csv\"$"
          content:
            text/csv:
              schema: {type: string}
              example: "run,generation,best,mean,min,median,std,solved,agent_steps,elapsed_ms\r\n0,1,31,14.2,10,12,4.1,0,7100,12.5\r\n"
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [stats]
                properties:
                  stats:
                    type: array
                    items: {$ref: "#/components/schemas/GenerationStats"}
                  next:
                    description: |
                      Paging a whole job: the cursor of the next page, null on the last one.
                      Absent with `run` or `after`.
                    type: [string, "null"]
        "400": {$ref: "#/components/responses/InvalidIdOrParameter"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}/events:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [jobs]
      operationId: streamEvents
      summary: The job's events as Server-Sent Events
      description: |
        The stream starts with `retry: 2000`, replays the job's events from the beginning (or
        after `Last-Event-ID`), then follows new ones live; it closes after the `end` event.
        Each event is `id: N` (increasing), `event: KIND` and `data: JSON` on one line, where
        KIND and the data are one of `x-sse-events`. Idle streams get a `: keepalive` comment
        every 15 s. The browser's EventSource cannot send headers, so this route alone also
        takes the token as `?token=`. Past `--max-streams` open streams, 503 with
        `Retry-After`.
      security:
        - {}
        - bearer: []
        - queryToken: []
      parameters:
        - name: Last-Event-ID
          in: header
          description: Only events after this id (EventSource sends it when it reconnects).
          schema: {type: integer, minimum: 0}
        - name: last_event_id
          in: query
          description: The same as `Last-Event-ID`, for a first connection; the header wins.
          schema: {type: integer, minimum: 0}
      responses:
        "200":
          description: The event stream.
          headers:
            Cache-Control:
              description: Always `no-cache`.
              schema: {type: string, const: no-cache}
            X-Accel-Buffering:
              description: Always `no`, so that a proxy does not hold events back.
              schema: {type: string, const: "no"}
          content:
            text/event-stream:
              schema: {type: string}
              example: |
                retry: 2000

                id: 41
                event: generation
                data: {"agent_steps":53057,"best":31,"elapsed_ms":12.5,"generation":12,"mean":14.2,"median":12,"min":10,"run":0,"solved":0,"std":4.1}

                id: 57
                event: end
                data: {"best":500,"job":7,"status":"completed"}
          x-sse-events:
            generation: {$ref: "#/components/schemas/GenerationStats"}
            status: {$ref: "#/components/schemas/StatusEvent"}
            end: {$ref: "#/components/schemas/EndEvent"}
        "400": {$ref: "#/components/responses/InvalidIdOrParameter"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "500": {$ref: "#/components/responses/Internal"}
        "503":
          description: |
            The event-stream cap (`--max-streams`) is reached (`too_many_streams`), or the
            database cannot be read (`storage_unavailable`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [too_many_streams, storage_unavailable]}

  /api/v1/jobs/{id}/best:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [genomes]
      operationId: getBestGenome
      summary: The job's best genome
      description: |
        The best over its runs (ties to the lower run), as a genome file (SPEC.md section 10),
        with an `ETag`: a client that keeps it asks again with `If-None-Match` and gets `304`
        while it holds.
      parameters:
        - $ref: "#/components/parameters/IfNoneMatch"
      responses:
        "200":
          description: The genome, with `fitness`, `job`, `run` and `generation`.
          headers:
            ETag: {$ref: "#/components/headers/ETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControl"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/StoredGenome"}
        "304": {$ref: "#/components/responses/NotModified"}
        "400": {$ref: "#/components/responses/InvalidId"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotYet"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}/best/life:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [genomes]
      operationId: getBestLife
      summary: The life of the job's best genome
      description: |
        Its life record (SPEC.md section 11) in one of the job's worlds: training world `world`
        (default 0), or with `test=1` test world `world`.
      parameters:
        - name: world
          in: query
          description: The world, from 0 (default 0).
          schema: {type: integer, minimum: 0}
        - name: test
          in: query
          description: |
            `1`: a test world of the job (`invalid_parameter` if it has none); `0` (the default) a
            training world. Anything else is `invalid_parameter`.
          schema: {type: string, enum: ["0", "1"]}
      responses:
        "200":
          description: The life record.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/LifeRecord"}
        "400":
          description: "`invalid_id`, `invalid_parameter` (`world`, `test`) or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, invalid_parameter, bad_request]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotYet"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}/ceiling:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [genomes]
      operationId: getCeiling
      summary: How many of the job's worlds any agent could live in
      description: |
        For the job's test worlds (or with `worlds=training` its training worlds): how many an
        agent that knew each world could live in to `max_age` (an exact search), and how many
        an agent with only the paper's senses could at most (the blind bound; `null` unless
        every world has one size and topology). Computed once per job, then kept in memory.
      parameters:
        - name: worlds
          in: query
          description: "`test` (the default) or `training` (redrawn worlds: their first draw)."
          schema: {type: string, enum: [test, training]}
      responses:
        "200":
          description: The ceiling.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Ceiling"}
        "400":
          description: |
            `invalid_id`, `invalid_parameter` (`worlds`: not `test` or `training`, or the job
            has no test worlds and none were asked for) or `bad_request`.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, invalid_parameter, bad_request]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/jobs/{id}/runs/{run}/best:
    parameters:
      - $ref: "#/components/parameters/JobId"
      - name: run
        in: path
        required: true
        description: The run, from 0.
        schema: {type: integer, minimum: 0, maximum: 1000000}
    get:
      tags: [genomes]
      operationId: getRunBestGenome
      summary: One run's best genome
      description: As the job's best genome, `ETag` and `If-None-Match` included.
      parameters:
        - $ref: "#/components/parameters/IfNoneMatch"
      responses:
        "200":
          description: The genome, with `fitness`, `job`, `run` and `generation`.
          headers:
            ETag: {$ref: "#/components/headers/ETag"}
            Cache-Control: {$ref: "#/components/headers/CacheControl"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/StoredGenome"}
        "304": {$ref: "#/components/responses/NotModified"}
        "400":
          description: "`invalid_id` (field `id` or `run`), or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, bad_request]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotYet"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/studies:
    get:
      tags: [studies]
      operationId: listStudies
      summary: List studies, newest first
      description: |
        Pages by id, as `GET /api/v1/jobs` does. A query parameter this route does not take
        (`?tga=x`) is `400 invalid_parameter` naming it in `field`.
      parameters:
        - name: limit
          in: query
          schema: {type: integer, minimum: 1, maximum: 100, default: 20}
        - name: before
          in: query
          schema: {$ref: "#/components/schemas/Id"}
        - name: tag
          in: query
          description: |
            Only studies whose own `tags` hold this tag (the tags of their jobs' base or
            variants do not count; `GET /api/v1/jobs?tag=` finds the jobs).
          schema: {type: string}
        - name: name
          in: query
          description: Only studies of this name (the whole name).
          schema: {type: string}
      responses:
        "200":
          description: A page of studies.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [studies, next_before]
                properties:
                  studies:
                    type: array
                    items: {$ref: "#/components/schemas/StudySummary"}
                  next_before:
                    oneOf: [{$ref: "#/components/schemas/Id"}, {type: "null"}]
        "400":
          description: "`invalid_parameter` (`limit`, `before`, or a parameter the route does not take), or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_parameter, bad_request]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}
    post:
      tags: [studies]
      operationId: submitStudy
      summary: Submit a study
      description: |
        Checks the whole study (within `--max-study-jobs` and `--max-study-runs`), then queues
        its jobs, ordinary jobs tagged with the study. With an `Idempotency-Key`, a repeated
        request creates nothing and is answered `201`, as a job's is, with the study as it is
        now (not the first answer's body, as a job's replay is) and `Idempotent-Replayed: true`.
      parameters:
        - $ref: "#/components/parameters/IdempotencyKey"
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/StudyInput"}
      responses:
        "201":
          description: |
            The study was created and its jobs queued; or a repeated request with the same
            `Idempotency-Key` (with `Idempotent-Replayed: true`): the study it made.
          headers:
            Location: {$ref: "#/components/headers/StudyLocation"}
            Idempotent-Replayed:
              description: "`true` on a replay; absent otherwise."
              schema: {type: string, const: "true"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Study"}
        "400":
          description: |
            `invalid_json`, `invalid_study` (`field` names the field, e.g.
            `variants.small.ga.population`), `invalid_parameter` (`Idempotency-Key`), `bad_request`.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_json, invalid_study, invalid_parameter, bad_request]}
        "409":
          description: The `Idempotency-Key` was used before with another study.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [idempotency_conflict]}
        "411": {$ref: "#/components/responses/LengthRequired"}
        "413": {$ref: "#/components/responses/BodyTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/studies/{id}:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [studies]
      operationId: getStudy
      summary: A study and its result so far
      parameters:
        - name: compare
          in: query
          description: "`A,B`: the two arms (labels) of the verdict; default the study's `compare`."
          schema: {type: string}
        - name: format
          in: query
          description: "`json` (default), or `csv`: the result, one row per arm."
          schema: {type: string, enum: [json, csv]}
      responses:
        "200":
          description: The study; or its result as CSV.
          headers:
            Content-Disposition: {$ref: "#/components/headers/StudyCsvDisposition"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Study"}
            text/csv:
              schema: {type: string}
        "400":
          description: "`invalid_id`, `invalid_parameter` (`format`), or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, invalid_parameter, bad_request]}
        "404":
          description: No such study (`not_found`, field `id`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [not_found]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}
    delete:
      tags: [studies]
      operationId: deleteStudy
      summary: Delete a study with its jobs
      description: Refused (`409 job_running`) while one of its jobs runs; cancel it first.
      responses:
        "204":
          description: Deleted.
        "400":
          description: "`invalid_id`, or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, bad_request]}
        "404":
          description: No such study (`not_found`, field `id`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [not_found]}
        "409":
          description: A job of the study is running (`job_running`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [job_running]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/studies/{id}/cancel:
    parameters:
      - $ref: "#/components/parameters/JobId"
    post:
      tags: [studies]
      operationId: cancelStudy
      summary: Cancel a study's unfinished jobs
      responses:
        "200":
          description: The study after the cancel.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Study"}
        "400":
          description: "`invalid_id`, or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, bad_request]}
        "404":
          description: No such study (`not_found`, field `id`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [not_found]}
        "409":
          description: The study has already finished (`job_finished`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [job_finished]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/studies/{id}/result.csv:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [studies]
      operationId: getStudyResultCsv
      summary: The study's result, one row per arm
      description: |
        Columns `arm,variant`, one per grid field, `planned,finished,solved,rate,wilson_low,
        wilson_high,generations_min,generations_median,generations_max,wall_ms_min,...,
        failed_best_min,...,agent_steps`; when some arm has test worlds, then `test_lives,
        test_runs,test_mean_min,test_mean_median,test_mean_max,test_survived_min,
        test_survived_median,test_survived_max,test_all_survived`. Absent figures are empty
        cells (every test cell of an arm without test worlds).
      parameters:
        - name: compare
          in: query
          description: "`A,B`: the two arms (labels) of the verdict; default the study's `compare`."
          schema: {type: string}
      responses:
        "200":
          description: CSV with a header row.
          headers:
            Content-Disposition: {$ref: "#/components/headers/StudyCsvDisposition"}
          content:
            text/csv:
              schema: {type: string}
        "400":
          description: "`invalid_id`, or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, bad_request]}
        "404":
          description: No such study (`not_found`, field `id`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [not_found]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/studies/{id}/comparisons.csv:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [studies]
      operationId: getStudyComparisonsCsv
      summary: Fisher's exact test for every pair of arms
      parameters:
        - name: compare
          in: query
          description: "`A,B`: the two arms (labels) of the verdict; default the study's `compare`."
          schema: {type: string}
      responses:
        "200":
          description: CSV with a header row.
          headers:
            Content-Disposition: {$ref: "#/components/headers/StudyCsvDisposition"}
          content:
            text/csv:
              schema: {type: string}
        "400":
          description: "`invalid_id`, or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, bad_request]}
        "404":
          description: No such study (`not_found`, field `id`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [not_found]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/studies/{id}/runs.csv:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [studies]
      operationId: getStudyRunsCsv
      summary: Every run of the study
      description: |
        One row per completed run: `arm,job,run,seed,solved,generations,best,mean,agent_steps,
        wall_ms`; when some arm has test worlds, then `test_mean,test_survived` (its best
        genome in the test worlds at its last generation; empty for a run without them).
      parameters:
        - name: compare
          in: query
          description: "`A,B`: the two arms (labels) of the verdict; default the study's `compare`."
          schema: {type: string}
      responses:
        "200":
          description: CSV with a header row.
          headers:
            Content-Disposition: {$ref: "#/components/headers/StudyCsvDisposition"}
          content:
            text/csv:
              schema: {type: string}
        "400":
          description: "`invalid_id`, or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_id, bad_request]}
        "404":
          description: No such study (`not_found`, field `id`).
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [not_found]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /api/v1/evaluate:
    post:
      tags: [genomes]
      operationId: evaluateGenome
      summary: Live a genome once
      description: |
        The world and agent come from `config` (defaults otherwise); the network is the
        genome's own unless `config` has a `network`, which must then match the genome's
        (`invalid_genome`, field `genome.network`). Errors in the genome are `invalid_genome`
        with fields like `genome.genes`; in the configuration, `invalid_config` with fields like
        `config.ga.population`; an unknown top-level field is `invalid_json`. The answer records
        every step of every life, so an evaluation is limited to 100,000 agent-steps (worlds x
        episodes x `max_age`; about 8 MB of answer at most): past it, `invalid_config` naming
        the factor to reduce (`worlds`, `config.worlds`, `config.episodes` or
        `config.agent.max_age`), before any world is built.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/EvaluateRequest"}
      responses:
        "200":
          description: |
            The life record; with more than one life (several worlds, or `episodes` above 1),
            every life and their mean age and survival.
          content:
            application/json:
              schema:
                oneOf:
                  - $ref: "#/components/schemas/LifeRecord"
                  - $ref: "#/components/schemas/Lives"
        "400":
          description: "`invalid_json`, `invalid_genome`, `invalid_config` or `bad_request`."
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {enum: [invalid_json, invalid_genome, invalid_config, bad_request]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "411": {$ref: "#/components/responses/LengthRequired"}
        "413": {$ref: "#/components/responses/BodyTooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "500": {$ref: "#/components/responses/Internal"}
        "503": {$ref: "#/components/responses/StorageUnavailable"}

  /livez:
    get:
      tags: [service]
      operationId: getLiveness
      summary: Liveness
      description: Answers while the process serves. Never needs a token.
      security: [{}]
      responses:
        "200":
          description: Alive.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [status]
                properties:
                  status: {const: alive}
        "400": {$ref: "#/components/responses/BadRequest"}

  /readyz:
    get:
      tags: [service]
      operationId: getReadiness
      summary: Readiness
      description: |
        Ready once the database is open and the workers run, and while the database can be
        written. Never needs a token.
      security: [{}]
      responses:
        "200":
          description: Ready.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [status]
                properties:
                  status: {const: ready}
        "400": {$ref: "#/components/responses/BadRequest"}
        "503":
          description: |
            Starting or stopping (`detail` is `starting` or `stopping`), or the database cannot
            be written (`detail` says why: read-only, gone, replaced, its disk full until a
            mebibyte is free again), or a PostgreSQL server cannot be reached (`detail` gives
            the connection's error). Carries `Retry-After`.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Error"
                properties:
                  code: {const: not_ready}

  /metrics:
    get:
      tags: [service]
      operationId: getMetrics
      summary: Prometheus metrics
      description: |
        Prometheus text format 0.0.4. With a token set, this route needs it too; as outside
        /api/ generally, the method is checked first (a POST is 405 whatever the token).
        Counted requests are labelled by method, route pattern (never the raw path) and `code`;
        requests the transport refuses (400, 411, 413, 414, 501) are counted under route
        `(transport)` and in `ala_http_refusals_total`. Histograms:
        `ala_http_request_duration_seconds` (by route), `ala_generation_duration_seconds`;
        `ala_build_info{version, commit}` is 1.
      responses:
        "200":
          description: The metrics.
          content:
            text/plain:
              schema: {type: string}
              example: |
                # TYPE ala_jobs gauge
                ala_jobs{status="queued"} 2
                ala_runs_running 4
                ala_queue_depth 12
                ala_generations_total 48213
                ala_agent_steps_total 912345678
                ala_http_requests_total{method="GET",route="/api/v1/jobs/{id}",status="200"} 311
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "500": {$ref: "#/components/responses/Internal"}

  /{file}:
    parameters:
      - name: file
        in: path
        required: true
        description: |
          Any other path (it may hold slashes): a file of the dashboard directory, `/` being
          `index.html`. `..`, hidden names and links out of the directory are never followed.
          Paths under /api/ that name no route are 404 (401 first when a token is set and
          missing).
        schema: {type: string}
    get:
      tags: [dashboard]
      operationId: getStaticFile
      summary: The dashboard's files
      security: [{}]
      responses:
        "200":
          description: The file, with its type (`text/html`, `text/javascript`, ...).
          headers:
            Cache-Control:
              description: "`no-cache` for index.html, `public, max-age=3600` for the rest."
              schema: {type: string}
          content:
            "*/*":
              schema: {type: string, format: binary}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/NotFound"}

components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: |
        Needed by every /api/ route and /metrics when the daemon has a token (`--token-file` or
        `ALA_TOKEN`); without a token, nothing is needed.
    queryToken:
      type: apiKey
      in: query
      name: token
      description: The token in the URL, for the events route only (EventSource sends no headers).

  parameters:
    JobId:
      name: id
      in: path
      required: true
      description: The job's id.
      schema: {$ref: "#/components/schemas/Id"}
    IdempotencyKey:
      name: Idempotency-Key
      in: header
      description: Makes a retried submission safe; 1 to 200 visible ASCII characters.
      schema: {type: string, minLength: 1, maxLength: 200, pattern: "^[!-~]+$"}
    IfNoneMatch:
      name: If-None-Match
      in: header
      description: |
        The `ETag` of an answer kept from before (a list of them, or `*`): when it still holds,
        the answer is `304 Not Modified` without a body.
      schema: {type: string}

  headers:
    ETag:
      description: |
        A strong validator of the body (its FNV-1a 64 hash), to send back as `If-None-Match`.
      required: true
      schema: {type: string, pattern: "^\"[0-9a-f]{16}\"$"}
    CacheControl:
      description: |
        Always `no-cache`, since the answer may change (a running job's best genome): keep it,
        but ask again.
      required: true
      schema: {type: string, const: no-cache}
    Location:
      description: The job's URL, `/api/v1/jobs/{id}`.
      required: true
      schema: {type: string, pattern: "^/api/v1/jobs/[1-9][0-9]*$"}
    StudyLocation:
      description: The study's URL, `/api/v1/studies/{id}`.
      required: true
      schema: {type: string, pattern: "^/api/v1/studies/[1-9][0-9]*$"}
    StudyCsvDisposition:
      description: |
        A download's name: `attachment; filename="study-ID-TABLE.csv"`, TABLE `result`,
        `comparisons` or `runs` (`result` for `?format=csv`). The body is UTF-8
        (`Content-Type: text/csv; charset=utf-8`).
      schema: {type: string, pattern: "^attachment; filename=\"study-[1-9][0-9]*-(result|comparisons|runs)\\.csv\"$"}

  responses:
    NotModified:
      description: The answer kept under the `If-None-Match` tag still holds; no body.
      headers:
        ETag: {$ref: "#/components/headers/ETag"}
        Cache-Control: {$ref: "#/components/headers/CacheControl"}
    BadRequest:
      description: |
        The HTTP request itself is malformed (`bad_request`): among others a header line with
        whitespace before its colon, without a colon, with a bare CR or a control character
        (NUL...), or a request with both `Transfer-Encoding` and `Content-Length`.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: bad_request}
    InvalidId:
      description: "`invalid_id`: the id in the path is not a positive integer; or `bad_request`."
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {enum: [invalid_id, bad_request]}
    InvalidParameter:
      description: "`invalid_parameter` (the `field` names it), or `bad_request`."
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {enum: [invalid_parameter, bad_request]}
    InvalidIdOrParameter:
      description: "`invalid_id`, `invalid_parameter` (the `field` names it), or `bad_request`."
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {enum: [invalid_id, invalid_parameter, bad_request]}
    Unauthorized:
      description: |
        A token is set and the request has none, or a wrong one. `field` names the credential:
        `Authorization`, or `token` when a route that takes `?token=` got only that.
      headers:
        WWW-Authenticate:
          description: Always `Bearer`.
          required: true
          schema: {type: string, const: Bearer}
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: unauthorized}
              field: {enum: [Authorization, token]}
            required: [field]
    NotFound:
      description: No such job (or route, or file).
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: not_found}
    NotYet:
      description: |
        `not_found`: no such job (or run: field `run`); `not_available`: the job has no
        generation stored yet.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {enum: [not_found, not_available]}
    MethodNotAllowed:
      description: The path exists, not with this method (`method_not_allowed`).
      headers:
        Allow:
          description: The methods the path takes (`HEAD` wherever `GET`), comma-separated.
          required: true
          schema: {type: string}
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: method_not_allowed}
    RequestTimeout:
      description: |
        The request (head and body) did not arrive whole within `--request-timeout` seconds of
        its first byte (`request_timeout`); the connection is closed.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: request_timeout}
    UriTooLong:
      description: The request line is over 8 KiB (`uri_too_long`), answered by the transport.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: uri_too_long}
    HeadersTooLarge:
      description: The request head is over 16 KiB (`headers_too_large`), answered by the transport.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: headers_too_large}
    NotImplemented:
      description: A method HTTP does not define (`BREW`; `not_implemented`), answered by the transport.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: not_implemented}
    LengthRequired:
      description: "The body was sent chunked (`field`: `Transfer-Encoding`); send a `Content-Length`."
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: length_required}
              field: {const: Transfer-Encoding}
            required: [field]
    BodyTooLarge:
      description: |
        The body is over 1 MiB. `field` is `Content-Length`, the
        header that declared the body's size (the transport refuses it before reading the body).
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: body_too_large}
              field: {const: Content-Length}
            required: [field]
    UnsupportedMediaType:
      description: "The body's `Content-Type` is not `application/json` (`field`: `Content-Type`)."
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: unsupported_media_type}
              field: {const: Content-Type}
    StorageUnavailable:
      description: The database cannot be reached or written (`storage_unavailable`); try again.
      headers:
        Retry-After:
          description: Seconds.
          schema: {type: string}
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: storage_unavailable}
    Internal:
      description: A bug; the log has the details.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Error"
            properties:
              code: {const: internal}

  schemas:
    Id:
      description: A positive integer id (at most 18 digits).
      type: integer
      minimum: 1
      maximum: 999999999999999999

    Status:
      description: The state of a job or a run.
      type: string
      enum: [queued, running, completed, cancelled, failed]

    Timestamp:
      description: UTC, ISO-8601 with milliseconds.
      type: string
      pattern: "^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\\.[0-9]{3}Z$"

    Error:
      description: |
        The one shape of every error: an RFC 9457 problem details object, served as
        `application/problem+json`. `type` identifies the problem (a URI that is not meant to be
        fetched: `https://ala.invalid/problems/` followed by the code), `title` is the same for
        every occurrence of that type, `status` repeats the HTTP status and `detail` explains this
        occurrence. Two extension members: `code` is stable and always maps to one status;
        `field` names the one field to blame when there is one (a dotted path into the body, a
        query parameter, a header name or a path parameter).
      type: object
      additionalProperties: false
      required: [type, title, status, detail, code]
      properties:
        type: {type: string, pattern: "^https://ala\\.invalid/problems/[a-z_]+$"}
        title: {type: string, minLength: 1}
        status: {type: integer, minimum: 400, maximum: 599}
        detail: {type: string}
        code:
          type: string
          enum: [bad_request, invalid_json, invalid_config, invalid_genome, invalid_study,
                 invalid_parameter, invalid_id, unauthorized, not_found, not_available,
                 method_not_allowed, request_timeout, job_running, job_finished,
                 idempotency_conflict, length_required, body_too_large, uri_too_long,
                 unsupported_media_type, headers_too_large, too_many_streams, not_ready,
                 storage_unavailable, not_implemented, internal]
        field: {type: string, minLength: 1}

    WorldConfigInput:
      description: SPEC.md section 1.
      type: object
      additionalProperties: false
      properties:
        layout:
          description: |
            Rows of `0` or `.` (empty), `H` (home), `E` (energy), all of one length, and the cell
            letters of `agent.variables` (docs/bodies.md); any other letter is refused.
          type: array
          minItems: 1
          maxItems: 64
          items: {type: string, minLength: 1, maxLength: 64, pattern: "^[0.A-Z]+$"}
        topology: {type: string, enum: [torus, bounded]}
        energy_per_cell: {type: number, minimum: 0, maximum: 1000000}
        maintenance_per_home: {type: number, minimum: 0, maximum: 1000000}
        energy_regrowth_delay: {type: integer, minimum: 0, maximum: 1000000}
        start:
          description: "[row, col]: where lives in this world start (only in a list of worlds)."
          type: array
          minItems: 2
          maxItems: 2
          items: {type: integer, minimum: 0}

    WorldGenerator:
      description: "`count` layouts, each a pure function of these numbers."
      type: object
      additionalProperties: false
      properties:
        rows: {type: integer, minimum: 1, maximum: 64}
        cols: {type: integer, minimum: 1, maximum: 64}
        homes: {type: integer, minimum: 1}
        energy: {type: integer, minimum: 1}
        count: {type: integer, minimum: 1, maximum: 1000}
        seed: {type: integer, minimum: 0}
        variables:
          description: |
            Cells of each variable of `agent.variables`, by name (e.g. `{"water": 1}`),
            placed after the homes and energy cells.
          type: object
          additionalProperties: {type: integer, minimum: 0, maximum: 4096}

    WorldListInput:
      description: |
        A list of worlds (a job's `worlds` and `test_worlds`, docs/api.md "Several worlds"): world
        objects, each with an optional `start`, and generators, at most 1000 worlds in all.
      type: array
      minItems: 1
      items:
        oneOf:
          - $ref: "#/components/schemas/WorldConfigInput"
          - type: object
            required: [generate]
            properties:
              generate: {$ref: "#/components/schemas/WorldGenerator"}
              resample_every:
                description: |
                  Training worlds only: the entry's worlds are drawn anew every this many
                  generations (docs/generalisation.md), each draw a pure function of the
                  generator, the run's seed and the draw; a draw never repeats a test world's
                  task. The run's best genome is then the best of its last generation.
                type: integer
                minimum: 1
                maximum: 1000000
              topology: {type: string, enum: [torus, bounded]}
              energy_per_cell: {type: number, minimum: 0, maximum: 1000000}
              maintenance_per_home: {type: number, minimum: 0, maximum: 1000000}
              energy_regrowth_delay: {type: integer, minimum: 0, maximum: 1000000}

    Hidden:
      description: One hidden layer's size, or the sizes of several (the context in the first).
      oneOf:
        - {type: integer, minimum: 1, maximum: 1000}
        - type: array
          minItems: 1
          items: {type: integer, minimum: 1, maximum: 1000}

    AgentConfigInput:
      description: SPEC.md section 2.
      type: object
      additionalProperties: false
      properties:
        start:
          description: "[row, col], inside the world; or `random`: a uniformly drawn empty cell."
          oneOf:
            - type: array
              minItems: 2
              maxItems: 2
              items: {type: integer, minimum: 0}
            - {const: random}
        slip_probability:
          description: The chance that the chosen action is replaced by a random one.
          type: number
          minimum: 0
          maximum: 1
        initial_energy: {type: number, minimum: 0, maximum: 1000000}
        initial_maintenance: {type: number, minimum: 0, maximum: 1000000}
        max_energy: {type: number, exclusiveMinimum: 0, maximum: 1000000}
        max_maintenance: {type: number, exclusiveMinimum: 0, maximum: 1000000}
        energy_cost: {type: number, minimum: 0, maximum: 1000000}
        maintenance_cost: {type: number, minimum: 0, maximum: 1000000}
        max_age: {type: integer, minimum: 1, maximum: 100000}
        variables: {$ref: "#/components/schemas/Variables"}
        senses: {$ref: "#/components/schemas/Senses"}

    Senses:
      description: |
        What the agent senses (docs/generalisation.md): `cell` (the paper's five inputs, always
        first and required), `neighbours` (12 inputs: home, energy cell, full energy cell for
        north, east, south, west), `smell` (15: the scents of full energy cells, of all energy
        cells and of homes, 1 - d / (rows + cols) for the nearest at distance d, here and at
        each neighbour), `last_action` (5: the previous action, one-hot). Inputs follow the
        variables' in that order, whatever the order of the list. Default `["cell"]`.
      type: array
      minItems: 1
      uniqueItems: true
      items: {type: string, enum: [cell, neighbours, smell, drive, last_action]}

    Variables:
      description: |
        Further internal variables beyond energy and maintenance (docs/bodies.md), at most 8:
        each has a cell letter of its own, costs every action, refills on a stay on a full cell
        of it, and kills the agent when it runs out (the death cause is its name). Each adds
        network inputs after the paper's five: on its cell, its cell full (only when
        `regrowth_delay` > 0), its level.
      type: array
      maxItems: 8
      items:
        type: object
        additionalProperties: false
        required: [name, cell]
        properties:
          name:
            description: Unique; not energy, maintenance, brain or max_age.
            type: string
            pattern: "^[a-z][a-z0-9_]{0,31}$"
          cell:
            description: Unique upper-case letter, not H or E.
            type: string
            pattern: "^[A-DF-GI-Z]$"
          initial: {type: number, minimum: 0, maximum: 1000000, default: 1}
          max: {type: number, exclusiveMinimum: 0, maximum: 1000000, default: 1}
          cost: {type: number, minimum: 0, maximum: 1000000, default: 0.1}
          refill: {type: number, minimum: 0, maximum: 1000000, default: 1}
          regrowth_delay:
            description: Steps a used cell stays empty; 0, the default, never runs out.
            type: integer
            minimum: 0
            maximum: 1000000
            default: 0

    NetworkConfigInput:
      description: SPEC.md section 3; `context` at most the first hidden layer.
      type: object
      additionalProperties: false
      properties:
        hidden: {$ref: "#/components/schemas/Hidden"}
        context: {type: integer, minimum: 0, maximum: 1000}
        activation: {$ref: "#/components/schemas/Activations"}

    GaConfigInput:
      description: |
        SPEC.md section 5. The three rates must sum to 1; `tournament_size` at most
        `population`; `elitism` less than `population`.
      type: object
      additionalProperties: false
      properties:
        population: {type: integer, minimum: 2, maximum: 100000}
        max_generations: {type: integer, minimum: 1, maximum: 1000000}
        crossover_rate: {type: number, minimum: 0, maximum: 1}
        mutation_rate: {type: number, minimum: 0, maximum: 1}
        reproduction_rate: {type: number, minimum: 0, maximum: 1}
        tournament_size: {type: integer, minimum: 1, maximum: 100000}
        crossover: {type: string, enum: [one_point, two_point, uniform]}
        gene_mutation_probability: {type: number, minimum: 0, maximum: 1}
        elitism: {type: integer, minimum: 0, maximum: 100000}

    Activation:
      type: string
      enum: [linear, tanh, sigmoid, relu]

    Activations:
      description: |
        One activation for every layer, or one per hidden layer and then one for the output
        layer (so the number of hidden layers plus one; docs/brains.md). A list whose entries
        are all the same is written back as that one name.
      oneOf:
        - {$ref: "#/components/schemas/Activation"}
        - type: array
          minItems: 2
          maxItems: 9
          items: {$ref: "#/components/schemas/Activation"}

    JobConfigInput:
      description: |
        A job configuration (SPEC.md section 9); every field is optional and takes its default.
        Rules across fields (for instance runs x population x genome length within 2 GiB) are
        checked by the daemon and answered `invalid_config` naming the field.
      type: object
      additionalProperties: false
      properties:
        name: {type: string, maxLength: 200}
        tags:
          description: Labels to find the job by (`GET /api/v1/jobs?tag=`); none by default.
          type: array
          maxItems: 32
          uniqueItems: true
          items: {type: string, pattern: "^[A-Za-z0-9._:/+-]{1,64}$"}
        metadata:
          description: A JSON object of your own, at most 4096 bytes as compact JSON; kept and shown, never read.
          type: object
        seed: {type: integer, minimum: 0, maximum: 9007199254740991}
        runs: {type: integer, minimum: 1, maximum: 100}
        stop_when_solved:
          description: "`never`: a run lives its max_generations even when it solves (for worlds redrawn during training)."
          type: string
          enum: [run, job, never]
        world: {$ref: "#/components/schemas/WorldConfigInput"}
        worlds:
          description: Training worlds instead of `world` (not both).
          $ref: "#/components/schemas/WorldListInput"
        test_worlds:
          description: Held-out worlds, never used for fitness.
          $ref: "#/components/schemas/WorldListInput"
        episodes: {type: integer, minimum: 1, maximum: 1000}
        fitness:
          type: object
          additionalProperties: false
          properties:
            aggregate: {type: string, enum: [mean, min]}
        optimiser: {$ref: "#/components/schemas/OptimiserConfig"}
        agent: {$ref: "#/components/schemas/AgentConfigInput"}
        network: {$ref: "#/components/schemas/NetworkConfigInput"}
        ga: {$ref: "#/components/schemas/GaConfigInput"}

    JobConfig:
      description: A job configuration with every default filled in.
      type: object
      additionalProperties: false
      required: [name, seed, runs, stop_when_solved, agent, network, ga]
      oneOf:
        - required: [world]
        - required: [worlds]
      properties:
        name: {type: string, maxLength: 200}
        tags:
          description: Labels to find the job by (`GET /api/v1/jobs?tag=`); none by default.
          type: array
          maxItems: 32
          uniqueItems: true
          items: {type: string, pattern: "^[A-Za-z0-9._:/+-]{1,64}$"}
        metadata:
          description: A JSON object of your own, at most 4096 bytes as compact JSON; kept and shown, never read.
          type: object
        seed: {type: integer, minimum: 0, maximum: 9007199254740991}
        runs: {type: integer, minimum: 1, maximum: 100}
        stop_when_solved:
          description: "`never`: a run lives its max_generations even when it solves (for worlds redrawn during training)."
          type: string
          enum: [run, job, never]
        world: {$ref: "#/components/schemas/WorldConfig"}
        worlds:
          description: |
            The training worlds, generated ones as the layouts used, each with its start; an
            entry redrawn during training (`resample_every`) stays its generator entry.
          type: array
          minItems: 1
          items:
            oneOf:
              - $ref: "#/components/schemas/WorldConfig"
              - $ref: "#/components/schemas/ResampledWorlds"
        test_worlds:
          type: array
          minItems: 1
          items: {$ref: "#/components/schemas/WorldConfig"}
        episodes: {type: integer, minimum: 1, maximum: 1000}
        fitness:
          type: object
          additionalProperties: false
          required: [aggregate]
          properties:
            aggregate: {type: string, enum: [mean, min]}
        optimiser: {$ref: "#/components/schemas/OptimiserConfig"}
        agent: {$ref: "#/components/schemas/AgentConfig"}
        network: {$ref: "#/components/schemas/NetworkConfig"}
        ga: {$ref: "#/components/schemas/GaConfig"}

    ResampledWorlds:
      description: A generator entry of training worlds redrawn every `resample_every` generations.
      type: object
      additionalProperties: false
      required: [generate, resample_every, topology, energy_per_cell, maintenance_per_home,
                 energy_regrowth_delay]
      properties:
        generate: {$ref: "#/components/schemas/WorldGenerator"}
        resample_every: {type: integer, minimum: 1, maximum: 1000000}
        topology: {type: string, enum: [torus, bounded]}
        energy_per_cell: {type: number, minimum: 0}
        maintenance_per_home: {type: number, minimum: 0}
        energy_regrowth_delay: {type: integer, minimum: 0}

    OptimiserConfig:
      description: |
        Absent for the paper's GA. Otherwise `kind` and that kind's settings (docs/api.md); a
        setting of another kind is refused naming the field.
      type: object
      required: [kind]
      properties:
        kind: {type: string}

    WorldConfig:
      description: SPEC.md section 1, every field present (`start` in a list of worlds).
      type: object
      additionalProperties: false
      required: [layout, topology, energy_per_cell, maintenance_per_home,
                 energy_regrowth_delay]
      properties:
        start:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: integer, minimum: 0}
        layout:
          description: |
            Rows of `0` or `.` (empty), `H` (home), `E` (energy), all of one length, and the cell
            letters of `agent.variables` (docs/bodies.md); any other letter is refused.
          type: array
          minItems: 1
          maxItems: 64
          items: {type: string, minLength: 1, maxLength: 64, pattern: "^[0.A-Z]+$"}
        topology: {type: string, enum: [torus, bounded]}
        energy_per_cell: {type: number, minimum: 0, maximum: 1000000}
        maintenance_per_home: {type: number, minimum: 0, maximum: 1000000}
        energy_regrowth_delay: {type: integer, minimum: 0, maximum: 1000000}

    AgentConfig:
      description: SPEC.md section 2, every field present.
      type: object
      additionalProperties: false
      required: [initial_energy, initial_maintenance, max_energy, max_maintenance,
                 energy_cost, maintenance_cost, max_age]
      properties:
        start:
          description: "[row, col], inside the world; or `random`."
          oneOf:
            - type: array
              minItems: 2
              maxItems: 2
              items: {type: integer, minimum: 0}
            - {const: random}
        slip_probability: {type: number, minimum: 0, maximum: 1}
        initial_energy: {type: number, minimum: 0, maximum: 1000000}
        initial_maintenance: {type: number, minimum: 0, maximum: 1000000}
        max_energy: {type: number, exclusiveMinimum: 0, maximum: 1000000}
        max_maintenance: {type: number, exclusiveMinimum: 0, maximum: 1000000}
        energy_cost: {type: number, minimum: 0, maximum: 1000000}
        maintenance_cost: {type: number, minimum: 0, maximum: 1000000}
        max_age: {type: integer, minimum: 1, maximum: 100000}
        variables:
          description: Present only when the job declares further variables; every field given.
          allOf: [{$ref: "#/components/schemas/Variables"}]
        senses:
          description: Present only when the agent senses more than its cell.
          allOf: [{$ref: "#/components/schemas/Senses"}]

    NetworkConfig:
      description: SPEC.md section 3, every field present; `context` at most `hidden`.
      type: object
      additionalProperties: false
      required: [hidden, context, activation]
      properties:
        hidden: {$ref: "#/components/schemas/Hidden"}
        context: {type: integer, minimum: 0, maximum: 1000}
        activation: {$ref: "#/components/schemas/Activations"}

    GaConfig:
      description: |
        SPEC.md section 5. The three rates must sum to 1; `tournament_size` at most
        `population`; `elitism` less than `population`.
      type: object
      additionalProperties: false
      required: [population, max_generations, crossover_rate, mutation_rate,
                 reproduction_rate, tournament_size, crossover, gene_mutation_probability,
                 elitism]
      properties:
        population: {type: integer, minimum: 2, maximum: 100000}
        max_generations: {type: integer, minimum: 1, maximum: 1000000}
        crossover_rate: {type: number, minimum: 0, maximum: 1}
        mutation_rate: {type: number, minimum: 0, maximum: 1}
        reproduction_rate: {type: number, minimum: 0, maximum: 1}
        tournament_size: {type: integer, minimum: 1, maximum: 100000}
        crossover: {type: string, enum: [one_point, two_point, uniform]}
        gene_mutation_probability: {type: number, minimum: 0, maximum: 1}
        elitism: {type: integer, minimum: 0, maximum: 100000}

    Run:
      description: One run of a job.
      type: object
      additionalProperties: false
      required: [run, seed, status, generation, best, mean, solved, started_at, finished_at,
                 wall_ms]
      properties:
        run: {type: integer, minimum: 0}
        seed: {type: integer, minimum: 0}
        status: {$ref: "#/components/schemas/Status"}
        generation:
          description: Generations stored.
          type: integer
          minimum: 0
        best:
          description: |
            The run's best fitness so far (an age; a mean age with several lives); null before
            the first generation.
          type: [number, "null"]
          minimum: 0
        mean:
          description: The mean age of its last generation; null before the first.
          type: [number, "null"]
        solved:
          description: |
            Whether the run reached `max_age` (a boolean here, where a generation record's
            `solved` is a count).
          type: boolean
        started_at:
          description: When a worker first claimed the run.
          oneOf: [{$ref: "#/components/schemas/Timestamp"}, {type: "null"}]
        finished_at:
          oneOf: [{$ref: "#/components/schemas/Timestamp"}, {type: "null"}]
        wall_ms:
          description: |
            From `started_at` to `finished_at` (or now), down-time included; null before the
            run starts. Rounded to the microsecond (3 decimals).
          type: [number, "null"]
          minimum: 0

    Job:
      type: object
      additionalProperties: false
      required: [id, name, status, config, created_at, started_at, finished_at, queue_position,
                 runs, best, best_run]
      properties:
        id: {$ref: "#/components/schemas/Id"}
        name: {type: string}
        status: {$ref: "#/components/schemas/Status"}
        config: {$ref: "#/components/schemas/JobConfig"}
        created_at: {$ref: "#/components/schemas/Timestamp"}
        started_at:
          oneOf: [{$ref: "#/components/schemas/Timestamp"}, {type: "null"}]
        finished_at:
          oneOf: [{$ref: "#/components/schemas/Timestamp"}, {type: "null"}]
        queue_position:
          description: While queued, 1 + the number of older jobs with runs still waiting.
          type: [integer, "null"]
          minimum: 1
        runs:
          type: array
          items: {$ref: "#/components/schemas/Run"}
        best:
          description: The best fitness over the runs so far.
          type: [number, "null"]
          minimum: 0
        best_run:
          description: The run holding `best` (ties to the lower run).
          type: [integer, "null"]
          minimum: 0
        error:
          description: Present on a failed job.
          type: string
        study:
          description: Present on a job a study made (docs/studies.md) - which study and arm.
          allOf:
            - $ref: "#/components/schemas/StudyTag"
          type: object
          required: [id]
          properties:
            id: {$ref: "#/components/schemas/Id"}

    JobList:
      type: object
      additionalProperties: false
      required: [jobs, next_before]
      properties:
        jobs:
          type: array
          items:
            oneOf: [{$ref: "#/components/schemas/Job"}, {$ref: "#/components/schemas/JobBrief"}]
        next_before:
          description: The `before` of the next page; null on the last page.
          oneOf: [{$ref: "#/components/schemas/Id"}, {type: "null"}]

    JobBrief:
      description: A job at a glance (`GET /api/v1/jobs?view=summary`).
      type: object
      additionalProperties: false
      required: [id, name, status, tags, created_at, started_at, finished_at, runs, solved,
                 generation, max_generations, best]
      properties:
        id: {$ref: "#/components/schemas/Id"}
        name: {type: string}
        status: {$ref: "#/components/schemas/Status"}
        tags: {type: array, items: {type: string}}
        created_at: {type: string}
        started_at: {oneOf: [{type: string}, {type: "null"}]}
        finished_at: {oneOf: [{type: string}, {type: "null"}]}
        runs: {type: integer, minimum: 1, description: How many runs.}
        solved: {type: integer, minimum: 0, description: How many runs solved.}
        generation: {type: integer, minimum: 0, description: The furthest run's generation.}
        max_generations: {type: integer, minimum: 1}
        best: {oneOf: [{type: number}, {type: "null"}], description: The best age so far.}
        study: {$ref: "#/components/schemas/StudyTag"}

    GenerationStats:
      description: One generation of one run (SPEC.md section 7).
      type: object
      additionalProperties: false
      required: [run, generation, best, mean, min, median, std, solved, agent_steps, elapsed_ms]
      properties:
        run: {type: integer, minimum: 0}
        generation: {type: integer, minimum: 1}
        best: {type: number, minimum: 0}
        mean: {type: number, minimum: 0}
        min: {type: number, minimum: 0}
        median: {type: number, minimum: 0}
        std: {type: number, minimum: 0}
        solved:
          description: How many genomes of the generation reached `max_age`.
          type: integer
          minimum: 0
        agent_steps: {type: integer, minimum: 0}
        elapsed_ms: {type: number, minimum: 0}
        test_mean:
          description: With test worlds, the mean test age of the run's best genome this generation.
          type: number
          minimum: 0
        test_survived:
          description: With test worlds, the fraction of those lives that reached `max_age`.
          type: number
          minimum: 0
          maximum: 1

    NetworkShape:
      type: object
      additionalProperties: false
      required: [inputs, hidden, context, outputs, activation]
      properties:
        inputs:
          description: 5, plus 2 or 3 for each of agent.variables (docs/bodies.md).
          type: integer
          minimum: 5
          maximum: 29
        hidden: {$ref: "#/components/schemas/Hidden"}
        context: {type: integer, minimum: 0, maximum: 1000}
        outputs: {const: 5}
        activation: {$ref: "#/components/schemas/Activations"}

    GenomeFile:
      description: |
        SPEC.md section 10. `genes` holds H*I + H*C + H + 5*H + 5 + C numbers (I = `inputs`;
        540 for the defaults); `fitness`, `job`, `run` and `generation` may be absent in a genome written by
        hand.
      type: object
      additionalProperties: false
      required: [format, version, network, genes]
      properties:
        format: {const: ala-genome}
        version: {const: 1}
        network: {$ref: "#/components/schemas/NetworkShape"}
        layout:
          description: The blocks of `genes` in order; with several hidden layers `w_2, b_2, ...`
            come before `w_out`.
          type: array
          items: {type: string}
        genes:
          type: array
          items: {type: number}
        fitness: {type: number, minimum: 0, maximum: 100000}
        test_mean: {type: number, minimum: 0}
        test_survived: {type: number, minimum: 0, maximum: 1}
        job: {type: integer, minimum: 0}
        run: {type: integer, minimum: 0, maximum: 100000}
        generation: {type: integer, minimum: 0, maximum: 1000000000}
        agent:
          description: Where it was found (SPEC.md section 13) - the job's agent, senses among it.
            A genome without it lives with the defaults.
          $ref: "#/components/schemas/AgentConfig"
        worlds:
          description: The job's training worlds (as its configuration lists them).
          type: array
          minItems: 1
          items:
            oneOf:
              - $ref: "#/components/schemas/WorldConfig"
              - $ref: "#/components/schemas/ResampledWorlds"
        test_worlds:
          type: array
          minItems: 1
          items: {$ref: "#/components/schemas/WorldConfig"}

    StoredGenome:
      description: A genome file as the daemon serves it, saying where it was found.
      allOf:
        - $ref: "#/components/schemas/GenomeFile"
        - type: object
          required: [layout, fitness, job, run, generation]
          properties:
            layout:
              type: array
              items: {type: string}
            fitness: {type: number, minimum: 0, maximum: 100000}
            job: {$ref: "#/components/schemas/Id"}
            run: {type: integer, minimum: 0, maximum: 100000}
            generation: {type: integer, minimum: 1, maximum: 1000000000}

    Ceiling:
      description: |
        The most of a job's worlds any agent could live in to max_age (GET .../ceiling).
      type: object
      additionalProperties: false
      required: [set, worlds, max_age, survivable, fraction, for_ever, undecided, blind]
      properties:
        set: {type: string, enum: [test, training]}
        worlds: {type: integer, minimum: 1}
        max_age: {type: integer, minimum: 1}
        survivable:
          description: Worlds an agent that knew the world could live in to max_age.
          type: integer
          minimum: 0
        fraction: {type: number, minimum: 0, maximum: 1}
        for_ever:
          description: Of those, the worlds it could live in for ever.
          type: integer
          minimum: 0
        undecided:
          description: Worlds whose search met its state limit (counted as not survivable).
          type: integer
          minimum: 0
        blind:
          description: |
            The blind bound: the most of the worlds an agent with only the paper's senses
            (`cell`) could survive; null unless every world has one size and topology.
          oneOf:
            - type: "null"
            - type: object
              additionalProperties: false
              required: [survivable, fraction, decided]
              properties:
                survivable: {type: integer, minimum: 0}
                fraction: {type: number, minimum: 0, maximum: 1}
                decided:
                  description: false when the search was cut short (still an upper bound).
                  type: boolean

    LifeRecord:
      description: SPEC.md section 11; `steps` has `age` entries.
      type: object
      additionalProperties: false
      required: [age, cause, steps]
      properties:
        inputs:
          description: Only with agent.senses beyond `cell` - the names of each step's `inputs`.
          type: array
          items: {type: string}
        age: {type: integer, minimum: 0}
        cause:
          description: energy, maintenance, brain, max_age, or the name of a variable of
            agent.variables that ran out.
          type: string
        steps:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [t, action, row, col, energy, maintenance]
            properties:
              t: {type: integer, minimum: 1}
              action: {type: string, enum: [stay, north, east, south, west]}
              row: {type: integer, minimum: 0}
              col: {type: integer, minimum: 0}
              energy: {type: number}
              maintenance: {type: number}
              variables:
                description: Only with agent.variables; each variable's level, by name.
                type: object
                additionalProperties: {type: number}
              inputs:
                description: Only with agent.senses beyond `cell` - what the network sensed at
                  this step, before it acted, named by the record's `inputs`.
                type: array
                items: {type: number}

    Lives:
      description: |
        Several lives of one genome: each record with its `world`, `episode` and `start`, their
        mean age, and the fraction that reached `max_age`.
      type: object
      additionalProperties: false
      required: [lives, mean_age, survived]
      properties:
        lives:
          type: array
          minItems: 2
          items:
            type: object
            additionalProperties: false
            required: [age, cause, steps, world, episode, start]
            properties:
              inputs: {$ref: "#/components/schemas/LifeRecord/properties/inputs"}
              age: {type: integer, minimum: 0}
              cause: {$ref: "#/components/schemas/LifeRecord/properties/cause"}
              steps: {$ref: "#/components/schemas/LifeRecord/properties/steps"}
              world: {type: integer, minimum: 0}
              episode: {type: integer, minimum: 0}
              start:
                type: array
                minItems: 2
                maxItems: 2
                items: {type: integer, minimum: 0}
        mean_age: {type: number, minimum: 0}
        survived: {type: number, minimum: 0, maximum: 1}

    StudySummary:
      description: A study (docs/studies.md) as listed; its status is its jobs'.
      type: object
      required: [id, name, status, cancelled, created_at, runs_planned, jobs]
      properties:
        id: {$ref: "#/components/schemas/Id"}
        name: {type: string}
        status: {$ref: "#/components/schemas/Status"}
        cancelled: {type: boolean}
        created_at: {$ref: "#/components/schemas/Timestamp"}
        runs_planned: {type: integer, minimum: 1}
        tags:
          description: |
            The study's labels (`GET /api/v1/studies?tag=`); present only when given. Every job
            of the study carries them, then its own from the base or variant not among them.
          type: array
          maxItems: 32
          uniqueItems: true
          items: {type: string, pattern: "^[A-Za-z0-9._:/+-]{1,64}$"}
        metadata:
          description: The study's JSON object of your own (at most 4096 bytes as compact JSON); present only when given and not empty. Kept and shown, never read; its jobs do not inherit it.
          type: object
        jobs:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [id, job, arm, variant, status]
            properties:
              id: {$ref: "#/components/schemas/Id"}
              job: {type: integer, minimum: 0, description: The job's index in the plan.}
              arm: {type: string}
              variant: {type: string}
              status: {$ref: "#/components/schemas/Status"}

    Study:
      description: A study with its definition (defaults filled in), plan and result so far.
      allOf:
        - $ref: "#/components/schemas/StudySummary"
      type: object
      required: [definition, plan, result]
      properties:
        definition: {$ref: "#/components/schemas/StudyDefinition"}
        plan: {$ref: "#/components/schemas/StudyPlan"}
        result: {$ref: "#/components/schemas/StudyResult"}

    StudyDefinition:
      description: |
        The study as stored, every default filled in (submitting it again makes the same study
        with the same seeds); `seeds` is given per variant.
      type: object
      additionalProperties: false
      required: [name, seed, seeds, runs_per_job, base, variants]
      properties:
        name: {type: string}
        seed: {type: integer, minimum: 0}
        seeds:
          type: object
          additionalProperties: {type: integer, minimum: 1}
        runs_per_job: {type: integer, minimum: 1, maximum: 100}
        base: {type: object, description: "A job configuration without name, seed and runs."}
        variants:
          type: object
          description: Partial job configurations by variant name, in the order written.
          additionalProperties: {type: object}
        grid:
          type: object
          additionalProperties: {type: array}
        compare: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
        tags:
          description: |
            The study's labels (`GET /api/v1/studies?tag=`); present only when given. Every job
            of the study carries them, then its own from the base or variant not among them.
          type: array
          maxItems: 32
          uniqueItems: true
          items: {type: string, pattern: "^[A-Za-z0-9._:/+-]{1,64}$"}
        metadata:
          description: The study's JSON object of your own (at most 4096 bytes as compact JSON); present only when given and not empty. Kept and shown, never read; its jobs do not inherit it.
          type: object

    StudyTag:
      description: Which study, variant, arm and replicates a job of a study holds.
      type: object
      required: [study, variant, arm, arm_index, grid, job, replicates, seeds]
      properties:
        study: {type: string, description: The study's name.}
        variant: {type: string}
        arm: {type: string}
        arm_index: {type: integer, minimum: 0}
        grid: {type: object, description: The arm's grid values by field path.}
        job: {type: integer, minimum: 0, description: The job's index in the plan.}
        replicates:
          description: The first and last replicate of the arm that are this job's runs.
          type: array
          minItems: 2
          maxItems: 2
          items: {type: integer, minimum: 0}
        seeds:
          description: The first and last run seed of this job.
          type: array
          minItems: 2
          maxItems: 2
          items: {type: integer, minimum: 0}

    StudyPlan:
      description: The study's arms and jobs, with their seeds and full job configurations.
      type: object
      additionalProperties: false
      required: [runs, arms, jobs]
      properties:
        runs: {type: integer, minimum: 1}
        arms:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [arm, variant, runs, seeds, jobs]
            properties:
              arm: {type: string}
              variant: {type: string}
              runs: {type: integer, minimum: 1}
              seeds: {type: array, minItems: 2, maxItems: 2, items: {type: integer, minimum: 0}}
              jobs:
                description: The first and last job index of the arm.
                type: array
                minItems: 2
                maxItems: 2
                items: {type: integer, minimum: 0}
        jobs:
          type: array
          items:
            allOf:
              - $ref: "#/components/schemas/StudyTag"
            type: object
            required: [config]
            properties:
              config: {$ref: "#/components/schemas/JobConfig"}

    Spread:
      description: Min, median (the mean of the middle two for an even count) and max.
      type: object
      additionalProperties: false
      required: [min, median, max]
      properties:
        min: {type: number}
        median: {type: number}
        max: {type: number}

    StudyResult:
      description: |
        The study's result from the runs completed so far (docs/studies.md, "The result"): per
        arm, Fisher's exact test between every pair, and the verdict for the compared pair.
      type: object
      additionalProperties: false
      required: [runs_planned, runs_finished, complete, arms, comparisons, verdict]
      properties:
        runs_planned: {type: integer, minimum: 1}
        runs_finished: {type: integer, minimum: 0}
        complete: {type: boolean}
        arms:
          type: array
          items: {$ref: "#/components/schemas/StudyArmResult"}
        comparisons:
          type: array
          items:
            type: object
            additionalProperties: false
            required: [arms, p_value]
            properties:
              arms: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
              p_value: {type: number, minimum: 0, maximum: 1}
        verdict:
          description: "`null` for a study of one arm."
          oneOf:
            - type: "null"
            - type: object
              additionalProperties: false
              required: [arms, p_value, text]
              properties:
                arms: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
                p_value: {type: number, minimum: 0, maximum: 1}
                text: {type: string}

    StudyArmResult:
      description: |
        One arm (a variant at a grid point). A spread is `null` when no run counts towards it
        (none solved, none failed); `test` is `null` when the arm's jobs have no test worlds.
      type: object
      additionalProperties: false
      required: [arm, planned, finished, solved, rate, wilson_95, generations_to_solution,
                 wall_ms_to_solution, failed_best_age, agent_steps, test]
      properties:
        arm: {type: string}
        planned: {type: integer, minimum: 1}
        finished: {type: integer, minimum: 0, description: Runs completed so far.}
        solved: {type: integer, minimum: 0}
        rate: {type: number, minimum: 0, maximum: 1, description: solved / finished (0 with none finished).}
        wilson_95:
          description: The Wilson score 95% interval of the rate, [low, high].
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number, minimum: 0, maximum: 1}
        generations_to_solution:
          description: Over the solved runs.
          oneOf: [{$ref: "#/components/schemas/Spread"}, {type: "null"}]
        wall_ms_to_solution:
          description: Over the solved runs, in milliseconds.
          oneOf: [{$ref: "#/components/schemas/Spread"}, {type: "null"}]
        failed_best_age:
          description: Over the finished runs that did not solve.
          oneOf: [{$ref: "#/components/schemas/Spread"}, {type: "null"}]
        agent_steps: {type: integer, minimum: 0}
        test:
          oneOf: [{$ref: "#/components/schemas/StudyTestFigures"}, {type: "null"}]

    StudyTestFigures:
      description: |
        An arm's best genomes in its held-out test worlds (issue 13's `test_worlds`): for each
        finished run, the best genome (by training fitness) at its last generation, that is the
        run's last `test_mean` and `test_survived` in its statistics.
      type: object
      additionalProperties: false
      required: [lives, runs, mean_age, survived, all_survived]
      properties:
        lives: {type: integer, minimum: 1, description: "Test lives of each run's best genome: test worlds x episodes."}
        runs: {type: integer, minimum: 0, description: Finished runs with test figures.}
        mean_age:
          description: The runs' `test_mean` (mean age over the test lives).
          oneOf: [{$ref: "#/components/schemas/Spread"}, {type: "null"}]
        survived:
          description: The runs' `test_survived` (the fraction of the test lives that reached max_age).
          oneOf: [{$ref: "#/components/schemas/Spread"}, {type: "null"}]
        all_survived: {type: integer, minimum: 0, description: Runs whose best genome reached max_age in every test life.}

    StudyInput:
      description: |
        A study (docs/studies.md): `base` job, `variants` laid over it, an optional `grid`,
        `seeds` per variant, `runs_per_job`, `compare`, and the study's own `tags` and
        `metadata` (the job configuration's rules: at most 32 tags of 1 to 64 letters, digits or
        `. _ : / + -`, no repeats; metadata an object of at most 4096 bytes). Checked whole
        first; a bad one is `invalid_study` naming the field (`tags[2]`, `metadata`; `tags` when
        a job would hold more than 32 with its own).
      type: object
      properties:
        tags:
          description: |
            The study's labels (`GET /api/v1/studies?tag=`); present only when given. Every job
            of the study carries them, then its own from the base or variant not among them.
          type: array
          maxItems: 32
          uniqueItems: true
          items: {type: string, pattern: "^[A-Za-z0-9._:/+-]{1,64}$"}
        metadata:
          description: The study's JSON object of your own (at most 4096 bytes as compact JSON); present only when given and not empty. Kept and shown, never read; its jobs do not inherit it.
          type: object

    EvaluateRequest:
      type: object
      additionalProperties: false
      required: [genome]
      properties:
        genome: {$ref: "#/components/schemas/GenomeFile"}
        config: {$ref: "#/components/schemas/JobConfigInput"}
        worlds:
          description: Worlds to live in instead of the configuration's (world objects and generators).
          $ref: "#/components/schemas/WorldListInput"

    StatusEvent:
      description: |
        The data of a `status` event: a state change of the job (`job`, `status`) or of a run
        (`job`, `run`, `status`, `generation`; a failed run has `error` instead of
        `generation`). A run interrupted by a restart shows `queued`, then `running` again.
      type: object
      additionalProperties: false
      required: [job, status]
      properties:
        job: {$ref: "#/components/schemas/Id"}
        run: {type: integer, minimum: 0}
        status: {$ref: "#/components/schemas/Status"}
        generation: {type: integer, minimum: 0}
        error: {type: string}

    EndEvent:
      description: The data of the `end` event, the last of a stream.
      type: object
      additionalProperties: false
      required: [job, status, best]
      properties:
        job: {$ref: "#/components/schemas/Id"}
        status: {type: string, enum: [completed, cancelled, failed]}
        best:
          type: [number, "null"]
          minimum: 0

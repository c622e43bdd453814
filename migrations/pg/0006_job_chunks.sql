-- pg/0006_job_chunks.sql — chunks as tasks of the shared queue (server/chunks.c): the worker
-- that holds a chunked job (Campbell, sweeps, bifurcation, ...) writes one row per chunk,
-- any worker claims a queued chunk (or one whose lease ran out) with FOR UPDATE SKIP LOCKED,
-- runs it and stores its result (the api_job_save_chunk bytes) while it holds the chunk's
-- lease; the job's holder loads them all and merges. The rows go with the job's final
-- state (server/store_pg.c finish_job) or with the job itself (ON DELETE CASCADE); a job
-- claimed again after its holder died keeps the chunks that were done.
-- attempts counts the claims of a chunk (a chunk run twice shows 2), lease_expiries those
-- of an expired lease. When the rows go at the job's end their sums are added to the job's
-- chunk_runs, chunks_done and chunk_lease_expiries, so /metrics' totals survive the rows.

CREATE TABLE job_chunks (
    job_id      BIGINT           NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
    k           BIGINT           NOT NULL CHECK (k >= 0 AND k < n_chunks),
    n_chunks    BIGINT           NOT NULL CHECK (n_chunks > 1),
    state       TEXT             NOT NULL DEFAULT 'queued'
                CHECK (state IN ('queued', 'running', 'done', 'failed')),
    claimed_by  TEXT,
    lease_until TIMESTAMPTZ,
    attempts    BIGINT           NOT NULL DEFAULT 0,
    lease_expiries BIGINT        NOT NULL DEFAULT 0,
    progress    DOUBLE PRECISION NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
    result      BYTEA,
    error_code  BIGINT,
    error_where TEXT,
    error_text  TEXT,
    claimed_at  TIMESTAMPTZ,
    done_at     TIMESTAMPTZ,
    run_ms      DOUBLE PRECISION,
    PRIMARY KEY (job_id, k)
);
-- a result is float bytes that do not compress: stored out of line as they are, without the
-- CPU of a compression attempt on every chunk
ALTER TABLE job_chunks ALTER COLUMN result SET STORAGE EXTERNAL;
CREATE INDEX job_chunks_claimable ON job_chunks (job_id, k) WHERE state IN ('queued', 'running');

ALTER TABLE jobs ADD COLUMN chunk_runs BIGINT NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN chunks_done BIGINT NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN chunk_lease_expiries BIGINT NOT NULL DEFAULT 0;

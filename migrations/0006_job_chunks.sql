-- 0006_job_chunks.sql — the chunk table of pg/0006_job_chunks.sql (chunks as tasks of the
-- shared queue), kept in SQLite too so that both engines have one numbered sequence and one
-- schema. The SQLite engine serves one process: a job's chunks run on its threads through
-- the in-memory chunk lane (server/queue.h), this table stays empty and the counters 0.

CREATE TABLE job_chunks (
    job_id      INTEGER NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
    k           INTEGER NOT NULL CHECK (k >= 0 AND k < n_chunks),
    n_chunks    INTEGER NOT NULL CHECK (n_chunks > 1),
    state       TEXT    NOT NULL DEFAULT 'queued'
                CHECK (state IN ('queued', 'running', 'done', 'failed')),
    claimed_by  TEXT,
    lease_until TEXT,
    attempts    INTEGER NOT NULL DEFAULT 0,
    lease_expiries INTEGER NOT NULL DEFAULT 0,
    progress    REAL    NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
    result      BLOB,
    error_code  INTEGER,
    error_where TEXT,
    error_text  TEXT,
    claimed_at  TEXT,
    done_at     TEXT,
    run_ms      REAL,
    PRIMARY KEY (job_id, k)
);

ALTER TABLE jobs ADD COLUMN chunk_runs INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN chunks_done INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN chunk_lease_expiries INTEGER NOT NULL DEFAULT 0;

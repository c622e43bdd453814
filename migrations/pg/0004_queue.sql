-- pg/0004_queue.sql — the shared job queue (server/store.h, server/worker.c): a running job
-- is leased by one worker process (claimed_by) until lease_until, renewed by that process's
-- heartbeat; a job whose lease ran out is claimed again (lease_expiries counts those, for
-- /metrics). workers: each worker process's last heartbeat ("workers seen").

ALTER TABLE jobs ADD COLUMN claimed_by TEXT;
ALTER TABLE jobs ADD COLUMN lease_until TIMESTAMPTZ;
ALTER TABLE jobs ADD COLUMN lease_expiries BIGINT NOT NULL DEFAULT 0;
CREATE INDEX jobs_claimable ON jobs (id) WHERE status IN ('queued', 'running');

CREATE TABLE workers (
    name    TEXT        PRIMARY KEY,
    threads BIGINT      NOT NULL,
    seen_at TIMESTAMPTZ NOT NULL
);

-- 0004_queue.sql — the lease columns of the shared queue (pg/0004_queue.sql, where they are
-- used), kept in SQLite too so that both engines have one numbered sequence and one jobs
-- table. The SQLite engine serves one process: its queue is in memory (server/queue.h) and
-- these columns stay NULL / 0.

ALTER TABLE jobs ADD COLUMN claimed_by TEXT;
ALTER TABLE jobs ADD COLUMN lease_until TEXT;
ALTER TABLE jobs ADD COLUMN lease_expiries INTEGER NOT NULL DEFAULT 0;

CREATE TABLE workers (
    name    TEXT    PRIMARY KEY,
    threads INTEGER NOT NULL,
    seen_at TEXT    NOT NULL
);

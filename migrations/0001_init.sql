-- 0001_init.sql — units with revisions, jobs, results, measurements (STYLE D2: forward-only).
-- Timestamps are RFC 3339 UTC text written by the server; JSON documents are stored as text.

CREATE TABLE units (
    id         INTEGER PRIMARY KEY AUTOINCREMENT,
    name       TEXT    NOT NULL,
    revision   INTEGER NOT NULL CHECK (revision >= 1),
    created_at TEXT    NOT NULL,
    updated_at TEXT    NOT NULL
);

CREATE TABLE unit_revisions (
    unit_id    INTEGER NOT NULL REFERENCES units (id) ON DELETE CASCADE,
    revision   INTEGER NOT NULL CHECK (revision >= 1),
    name       TEXT    NOT NULL,
    body       TEXT    NOT NULL,
    created_at TEXT    NOT NULL,
    PRIMARY KEY (unit_id, revision)
);

CREATE TABLE jobs (
    id               INTEGER PRIMARY KEY AUTOINCREMENT,
    unit_id          INTEGER NOT NULL REFERENCES units (id) ON DELETE CASCADE,
    unit_revision    INTEGER NOT NULL,
    type             TEXT    NOT NULL,
    request          TEXT    NOT NULL,
    status           TEXT    NOT NULL DEFAULT 'queued'
                     CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
    progress         REAL    NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
    created_at       TEXT    NOT NULL,
    started_at       TEXT,
    finished_at      TEXT,
    error            TEXT,
    attempts         INTEGER NOT NULL DEFAULT 0,
    cancel_requested INTEGER NOT NULL DEFAULT 0,
    FOREIGN KEY (unit_id, unit_revision) REFERENCES unit_revisions (unit_id, revision)
        ON DELETE CASCADE
);
CREATE INDEX jobs_by_status ON jobs (status, id);
CREATE INDEX jobs_by_unit ON jobs (unit_id, id);

CREATE TABLE results (
    job_id INTEGER PRIMARY KEY REFERENCES jobs (id) ON DELETE CASCADE,
    body   TEXT NOT NULL,
    csv    TEXT
);

CREATE TABLE measurements (
    id         INTEGER PRIMARY KEY AUTOINCREMENT,
    unit_id    INTEGER NOT NULL REFERENCES units (id) ON DELETE CASCADE,
    title      TEXT    NOT NULL,
    time       TEXT,
    meta       TEXT,
    data       BLOB,
    created_at TEXT    NOT NULL
);
CREATE INDEX measurements_by_unit ON measurements (unit_id, id);

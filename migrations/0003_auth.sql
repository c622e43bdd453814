-- 0003_auth.sql — API tokens, the audit log and who created what (issue 11; STYLE D2:
-- forward-only). A token is stored only as its BLAKE2b hash (server/auth.c says why that
-- hash); revoking sets revoked_at and keeps the row, so a name is never reused and the audit
-- rows that name it stay meaningful. Audit rows are append-only: the triggers refuse any
-- UPDATE or DELETE, whoever issues it.

CREATE TABLE tokens (
    name       TEXT    PRIMARY KEY,
    role       TEXT    NOT NULL CHECK (role IN ('viewer', 'engineer', 'admin')),
    hash       BLOB    NOT NULL UNIQUE,
    created_at TEXT    NOT NULL,
    created_by TEXT,
    expires_at TEXT,
    last_used  TEXT,
    revoked_at TEXT
);

CREATE TABLE audit (
    id         INTEGER PRIMARY KEY AUTOINCREMENT,
    time       TEXT    NOT NULL,
    token      TEXT,
    role       TEXT,
    remote     TEXT    NOT NULL,
    method     TEXT    NOT NULL,
    path       TEXT    NOT NULL,
    status     INTEGER NOT NULL,
    request_id TEXT    NOT NULL
);
CREATE INDEX audit_by_time ON audit (time, id);

CREATE TRIGGER audit_no_update BEFORE UPDATE ON audit
BEGIN
    SELECT RAISE(ABORT, 'audit rows are append-only');
END;
CREATE TRIGGER audit_no_delete BEFORE DELETE ON audit
BEGIN
    SELECT RAISE(ABORT, 'audit rows are append-only');
END;

ALTER TABLE units ADD COLUMN created_by TEXT;
ALTER TABLE unit_revisions ADD COLUMN created_by TEXT;
ALTER TABLE jobs ADD COLUMN created_by TEXT;
ALTER TABLE measurements ADD COLUMN created_by TEXT;

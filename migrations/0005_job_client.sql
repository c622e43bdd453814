-- 0005_job_client.sql — the column pg/0005_job_client.sql counts a client's jobs by, kept in
-- SQLite too for one jobs table in both engines; the SQLite engine counts in memory instead
-- (server/admission.h) and leaves it NULL.

ALTER TABLE jobs ADD COLUMN client TEXT;

-- pg/0005_job_client.sql — who a job counts against (the admission key: "token:NAME" or the
-- client's address), so every front end of the shared queue can count a client's queued and
-- running jobs for --max-jobs-per-client (server/handlers_jobs.c).

ALTER TABLE jobs ADD COLUMN client TEXT;
CREATE INDEX jobs_by_client ON jobs (client, status) WHERE status IN ('queued', 'running');

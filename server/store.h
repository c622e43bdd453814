/* server/store.h — everything the server stores, behind one interface with two engines
 * (issue 14): SQLite (server/db*.c, one process, the embedded default) and PostgreSQL
 * (server/store_pg*.c over libpq, shared by any number of serve and worker processes).
 *
 * --db PATH is an SQLite file; --db postgresql://... or postgres://... (a bare
 * "postgresql://" takes libpq's PG* environment variables) picks PostgreSQL. One srv_store
 * is one connection owned by the thread that opened it (STYLE T6), as db.h says for SQLite.
 * Every srv_store_X below is db.h's, auth.h's or measurements.h's srv_db_X with the same
 * contract on either engine; handlers, workers and the CLI call only these.
 *
 * Migrations: dir/NNNN_*.sql for SQLite, dir/pg/NNNN_*.sql for PostgreSQL — one numbered
 * sequence, a number in both folders being the same schema step in each dialect
 * (migrations/README.md). PostgreSQL applies them under pg_advisory_lock, so processes
 * starting together apply each once.
 *
 * An unreachable PostgreSQL fails with SRV_E_DB and err->where = SRV_STORE_DOWN: the HTTP
 * layer answers it 503 + Retry-After (srv_resp_err), never 500; the connection is re-made
 * on the next call. */
#ifndef SRV_STORE_H
#define SRV_STORE_H

#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "api/measurement.h"
#include "core/err.h"
#include "server/auth.h"
#include "server/db.h"

#define SRV_STORE_DOWN   "database unavailable" /* err->where of an unreachable database */
#define SRV_OWNER_MAX    128                    /* a worker process's name (claimed_by) */
#define SRV_PG_NOTIFY    "hydrorotor_jobs"      /* LISTEN/NOTIFY channel of new jobs */
#define SRV_PG_CONNECT_S "5"                    /* libpq connect_timeout unless the URL sets one */

typedef struct srv_store srv_store;
typedef enum srv_engine { SRV_ENGINE_SQLITE = 0, SRV_ENGINE_PG = 1 } srv_engine;

/* 1 when db names a PostgreSQL database (postgresql:// or postgres://). */
int srv_store_is_pg(const char *db);
/* Open db (an SQLite path or a PostgreSQL URL). owner names this process in the queue's
 * claimed_by (NULL = "host:pid"). NULL + err on failure (SRV_STORE_DOWN for PostgreSQL). */
srv_store *srv_store_open(const char *db, const char *owner, core_err *err);
void srv_store_close(srv_store *s); /* NULL is fine */
srv_engine srv_store_engine(const srv_store *s);
const char *srv_store_engine_name(srv_engine e); /* "sqlite" / "postgresql" */
const char *srv_store_owner(const srv_store *s);
/* The SQLite connection (NULL for PostgreSQL): for the SQLite-only checks of db.h. */
sqlite3 *srv_store_sqlite(srv_store *s);

/* Apply the engine's migrations from dir (see above). *applied (may be NULL) counts them. */
core_code srv_store_migrate(srv_store *s, const char *dir, int *applied, core_err *err);
/* /healthz: as srv_db_health; PostgreSQL: a failed ping names the reason. */
core_code srv_store_health(srv_store *s, char *reason, size_t size);

/* Claim queued job id (status running, attempts + 1; PostgreSQL: leased to this process for
 * lease_s seconds). *claimed = 0 when it was not queued any more. */
core_code
srv_store_job_claim(srv_store *s, int64_t id, double lease_s, int *claimed, core_err *err);
/* Progress of a running job; *cancel (may be NULL) = 1 when a cancel was asked for it
 * (PostgreSQL: by any front end) or, on PostgreSQL, when this process no longer holds the
 * job (deleted with its unit, or its lease taken over); SQLite: always 0, the pool is told
 * directly. */
core_code
srv_store_job_progress(srv_store *s, int64_t id, double progress, int *cancel, core_err *err);

/* ---- the shared queue (PostgreSQL; SQLite's is in memory, server/queue.h) ---------------- */

/* Claim the oldest job that is queued or whose lease has expired (SELECT ... FOR UPDATE SKIP
 * LOCKED): *id = its id, 0 when there is none (always 0 on SQLite). */
core_code srv_store_job_claim_next(srv_store *s, double lease_s, int64_t *id, core_err *err);
/* The heartbeat: the leases of jobs ids[0..n) held by this process renewed for lease_s, and
 * this process recorded as a worker with threads threads (workers seen). */
core_code srv_store_heartbeat(
    srv_store *s, const int64_t *ids, size_t n, size_t threads, double lease_s, core_err *err);
/* Forget this process in the workers table (a clean stop). */
core_code srv_store_worker_gone(srv_store *s, core_err *err);
/* /metrics and /healthz: queued jobs, worker processes seen in the last minute, leases that
 * expired and were claimed again (0 on SQLite, where the caller counts its own pool). */
typedef struct srv_queue_stats {
    int64_t depth, workers_seen, leases_expired;
    int64_t threads_seen; /* job threads of those workers (the 202's Retry-After hint) */
    /* chunks as tasks (below): rows queued and running now, chunks stored done and chunk
     * claims of an expired lease since the database was made (0 on SQLite) */
    int64_t chunks_queued, chunks_running, chunks_done_total, chunk_leases_expired;
} srv_queue_stats;
core_code srv_store_queue_stats(srv_store *s, srv_queue_stats *out, core_err *err);
/* LISTEN on SRV_PG_NOTIFY (again after a reconnect); then srv_store_wait blocks up to
 * timeout_ms for a notification: 1 when one came, 0 on time-out or error. */
core_code srv_store_listen(srv_store *s, core_err *err);
int srv_store_wait(srv_store *s, int timeout_ms);

/* ---- chunks as tasks (PostgreSQL; server/chunks.c) ---------------------------------------
 * A chunked job's holder writes one row per chunk; any worker process claims a chunk, runs
 * it and stores its result bytes; the holder loads them and merges. SQLite runs a job's
 * chunks on its own threads (server/queue.h's chunk lane) and never calls these: there each
 * returns CORE_E_INVALID ("chunk tasks need the PostgreSQL engine"). */

typedef struct srv_chunk_task {
    int64_t job_id, k, n_chunks;
    int64_t attempts; /* claims of this chunk so far, this one included */
} srv_chunk_task;
typedef struct srv_chunk_status {
    int64_t n, queued, done, failed; /* rows of the job */
    double running;                  /* summed progress fractions of its running chunks */
    core_err failure;                /* the first failed chunk's error (when failed > 0) */
} srv_chunk_status;

/* By the holder of running job id (claimed_by this process): rows k = 0..n_chunks-1 queued
 * unless present (a job claimed again keeps the done chunks of its predecessor; rows of
 * another n_chunks are dropped first), NOTIFY SRV_PG_NOTIFY; one transaction. *held = 0 when
 * this process does not hold the job (nothing written). */
core_code
srv_store_chunks_open(srv_store *s, int64_t id, int64_t n_chunks, int *held, core_err *err);
/* Claim the first chunk (by job id, k) that is queued or whose lease ran out, of a running
 * job without a cancel; only_job > 0: of that job only. *got = 0 when there is none. */
core_code srv_store_chunk_claim(
    srv_store *s, int64_t only_job, double lease_s, srv_chunk_task *out, int *got, core_err *err);
/* A claimed chunk's progress; *stop = 1 when this process no longer holds it (its lease was
 * taken over, the rows are gone) or the job was cancelled or is not running any more. */
core_code srv_store_chunk_progress(
    srv_store *s, int64_t job_id, int64_t k, double fraction, int *stop, core_err *err);
/* A claimed chunk done with its result bytes (blob, len; run_ms its compute time), or failed
 * with why (blob NULL): written only while this process holds the chunk: *stored = 0 when it
 * does not any more (nothing written). */
core_code srv_store_chunk_done(srv_store *s,
                               int64_t job_id,
                               int64_t k,
                               const unsigned char *blob,
                               size_t len,
                               double run_ms,
                               const core_err *why,
                               int *stored,
                               core_err *err);
/* Back to queued: a chunk this process holds (mine = 1: a run stopped by SIGTERM, at once
 * rather than after its lease), or any chunk of job job_id (mine = 0, by the job's holder: a
 * stored result api_job_load_chunk refused). */
core_code srv_store_chunk_release(srv_store *s, int64_t job_id, int64_t k, int mine, core_err *err);
/* The heartbeat of the chunks this process runs: (job_ids[i], ks[i]) renewed for lease_s. */
core_code srv_store_chunk_heartbeat(srv_store *s,
                                    const int64_t *job_ids,
                                    const int64_t *ks,
                                    size_t n,
                                    double lease_s,
                                    core_err *err);
/* Counts of job id's chunk rows (and the first failure). */
core_code srv_store_chunks_status(srv_store *s, int64_t id, srv_chunk_status *out, core_err *err);
/* fn(ctx, k, blob, len, err) for every done chunk of job id in the order of k; a code other
 * than CORE_OK from fn stops the walk and is returned. */
typedef core_code (*srv_chunk_fn)(
    void *ctx, int64_t k, const unsigned char *blob, size_t len, core_err *err);
core_code
srv_store_chunk_results(srv_store *s, int64_t id, srv_chunk_fn fn, void *ctx, core_err *err);

/* The shared queue's per-client cap (server/handlers_jobs.c): *n = jobs of client (its
 * admission key, srv_req_job_client) queued or running; srv_store_job_client records it on
 * job id. SQLite counts in memory instead (server/admission.h): *n = 0, nothing stored. */
core_code srv_store_client_jobs(srv_store *s, const char *client, int64_t *n, core_err *err);
core_code srv_store_job_client(srv_store *s, int64_t id, const char *client, core_err *err);

/* A process-wide lock across every process on the database (PostgreSQL
 * pg_advisory_lock / pg_advisory_unlock of key; SQLite, one process: nothing). take = 1
 * waits for it, 0 releases it. */
#define SRV_LOCK_EXAMPLES 0x68796578L /* loading the example units on a first start ("hyex") */
core_code srv_store_lock(srv_store *s, int64_t key, int take, core_err *err);

/* Start-up (SQLite only, one process owns the file): srv_db_job_recover; PostgreSQL leaves
 * running jobs to their leases and gives *n = 0. */
core_code srv_store_job_recover(srv_store *s, int64_t **ids, size_t *n, core_err *err);
core_code
srv_store_job_active(srv_store *s, int64_t **ids, int **running, size_t *n, core_err *err);

/* ---- the srv_db_* operations on either engine ------------------------------------------- */

core_code srv_store_ping(srv_store *s, core_err *err);
core_code
srv_store_unit_insert(srv_store *s, const char *name, const char *body, int64_t *id, core_err *err);
core_code srv_store_unit_update(
    srv_store *s, int64_t id, const char *name, const char *body, int64_t *revision, core_err *err);
core_code
srv_store_unit_get(srv_store *s, int64_t id, int64_t revision, srv_unit_row *out, core_err *err);
core_code srv_store_unit_delete(srv_store *s, int64_t id, core_err *err);
core_code srv_store_unit_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err);
core_code srv_store_unit_count(srv_store *s, int64_t *n, core_err *err);
core_code srv_store_job_insert(srv_store *s,
                               int64_t unit_id,
                               int64_t rev,
                               const char *type,
                               const char *request,
                               int64_t *job_id,
                               core_err *err);
core_code srv_store_job_get(srv_store *s, int64_t id, srv_job_row *out, core_err *err);
core_code srv_store_job_list(srv_store *s,
                             int64_t unit_id,
                             const char *status,
                             int64_t limit,
                             int64_t offset,
                             cJSON **out,
                             core_err *err);
core_code srv_store_job_latest(
    srv_store *s, int64_t unit_id, int64_t rev, const char *type, srv_job_row *out, core_err *err);
core_code srv_store_job_cancel(srv_store *s, int64_t id, int *outcome, core_err *err);
core_code srv_store_job_inputs(srv_store *s,
                               int64_t id,
                               char **unit_body,
                               char **request,
                               char *type,
                               size_t type_size,
                               int *cancel_requested,
                               int64_t *attempts,
                               core_err *err);
core_code srv_store_job_requeue(srv_store *s, int64_t id, core_err *err);
core_code srv_store_job_finish(srv_store *s,
                               int64_t id,
                               const char *status,
                               const char *result_json,
                               const char *error_json,
                               core_err *err);
core_code srv_store_job_succeed(
    srv_store *s, int64_t id, const char *result_json, const char *csv, core_err *err);
core_code
srv_store_result_csv(srv_store *s, int64_t job_id, char **csv, size_t *len, core_err *err);
core_code srv_store_unit_exists(srv_store *s, int64_t id, core_err *err);
core_code
srv_store_unit_running_jobs(srv_store *s, int64_t unit_id, int64_t **ids, size_t *n, core_err *err);
core_code
srv_store_result_get(srv_store *s, int64_t job_id, char **body, size_t *len, core_err *err);
core_code srv_store_job_counts(srv_store *s, int64_t counts[5], core_err *err);
core_code srv_store_tokens_exist(srv_store *s, int *exist, core_err *err);
core_code srv_store_token_create(srv_store *s,
                                 const char *name,
                                 const char *role,
                                 int64_t expires_days,
                                 const char *created_by,
                                 char secret[SRV_TOKEN_TEXT],
                                 core_err *err);
core_code srv_store_token_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err);
core_code srv_store_token_revoke(srv_store *s, const char *name, core_err *err);
core_code srv_store_token_check(srv_store *s,
                                const char *secret,
                                char name[SRV_TOKEN_NAME + 1],
                                srv_role *role,
                                const char **why,
                                core_err *err);
core_code srv_store_audit_insert(srv_store *s, const srv_audit_row *row, core_err *err);
core_code srv_store_audit_list(srv_store *s,
                               const char *since,
                               int64_t limit,
                               int64_t offset,
                               cJSON **out,
                               int64_t *total,
                               core_err *err);
core_code srv_store_job_total(
    srv_store *s, int64_t unit_id, const char *status, int64_t *total, core_err *err);
core_code
srv_store_stamp(srv_store *s, const char *table, int64_t id, const char *name, core_err *err);
core_code srv_store_created_by(
    srv_store *s, const char *table, int64_t id, char *out, size_t size, core_err *err);
core_code srv_store_meas_insert(srv_store *s,
                                int64_t unit_id,
                                const api_measurement *m,
                                int64_t *id,
                                char *created_at,
                                core_err *err);
core_code srv_store_meas_list(srv_store *s, int64_t unit_id, cJSON **out, core_err *err);
core_code srv_store_meas_load(srv_store *s,
                              int64_t mid,
                              api_measurement **out,
                              int64_t *unit_id,
                              char *created_at,
                              core_err *err);
core_code srv_store_meas_delete(srv_store *s, int64_t mid, core_err *err);

#endif

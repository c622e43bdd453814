/* server/db.h — the SQLite store (STYLE D1, D2, T6).
 *
 * One connection per thread: srv_db_open gives a connection the calling thread owns (WAL,
 * foreign_keys=ON, busy timeout); no sqlite3 * crosses threads. SQL is prepared with
 * sqlite3_prepare_v2 and parameters bound; every logical write is one transaction
 * (BEGIN IMMEDIATE, so concurrent writers queue on the busy timeout instead of failing an
 * upgrade). All functions return CORE_OK, SRV_E_NOT_FOUND where a row is missing, or
 * SRV_E_DB with SQLite's message copied into err->detail (for the log, never for clients).
 * Strings handed out are malloc'd; the caller frees them with free(). */
#ifndef SRV_DB_H
#define SRV_DB_H

#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>
#include <sqlite3.h>

#include "core/err.h"

#define SRV_DB_BUSY_MS 10000 /* busy timeout of each connection, ms */

/* Open (creating) the database at path (":memory:" allowed) and configure the connection.
 * NULL + err on failure. Close with srv_db_close. */
sqlite3 *srv_db_open(const char *path, core_err *err);
void srv_db_close(sqlite3 *db); /* NULL is fine */

/* Apply migrations dir/NNNN_*.sql with NNNN > PRAGMA user_version, in order, each in one
 * transaction that also sets user_version. *applied (may be NULL) counts the files run. */
core_code srv_db_migrate(sqlite3 *db, const char *dir, int *applied, core_err *err);

/* SELECT 1 (health check). */
core_code srv_db_ping(sqlite3 *db, core_err *err);
/* /healthz: CORE_OK when the database answers and takes writes; else SRV_E_DB and reason
 * (size bytes) says why — "database or disk is full", "database is read-only", "database
 * file is corrupt", "database I/O error" — from a failed ping, a read-only file, or the
 * last storage fault any connection met (cleared by the next successful commit). */
core_code srv_db_health(sqlite3 *db, char *reason, size_t size);
/* While a storage fault (full, read-only, I/O) is remembered: one small real write (the
 * header's user_version, unchanged) whose commit clears it once the file takes writes
 * again, so /healthz recovers without waiting for a client's write. CORE_OK when there is
 * nothing to probe or the write went through. */
core_code srv_db_write_probe(sqlite3 *db, core_err *err);
/* PRAGMA quick_check(1): CORE_OK when the file is sound; a corrupt file is SRV_E_DB and is
 * remembered for srv_db_health. O(database size): run it off the HTTP threads. */
core_code srv_db_quick_check(sqlite3 *db, core_err *err);

/* A stored unit revision. */
typedef struct srv_unit_row {
    int64_t id;
    int64_t revision; /* this row's revision */
    int64_t latest;   /* the unit's latest revision */
    char *name;
    char *body; /* the unit JSON as stored (without id/revision/timestamps) */
    char created_at[40], updated_at[40];
} srv_unit_row;
void srv_unit_row_fini(srv_unit_row *row); /* frees name and body */

/* Store a new unit as revision 1. *id gets the new id. */
core_code
srv_db_unit_insert(sqlite3 *db, const char *name, const char *body, int64_t *id, core_err *err);
/* Store a new revision of unit id; *revision gets its number. SRV_E_NOT_FOUND. */
core_code srv_db_unit_update(
    sqlite3 *db, int64_t id, const char *name, const char *body, int64_t *revision, core_err *err);
/* Revision `revision` of unit id (0 = latest). SRV_E_NOT_FOUND. */
core_code
srv_db_unit_get(sqlite3 *db, int64_t id, int64_t revision, srv_unit_row *out, core_err *err);
/* Delete unit id with its revisions, jobs, results and measurements. SRV_E_NOT_FOUND. */
core_code srv_db_unit_delete(sqlite3 *db, int64_t id, core_err *err);
/* *out = [{id, name, revision, created_at, updated_at}] ordered by id; *total = all units.
 * Caller deletes *out with cJSON_Delete. */
core_code srv_db_unit_list(
    sqlite3 *db, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err);
/* Number of units (start-up example loading). */
core_code srv_db_unit_count(sqlite3 *db, int64_t *n, core_err *err);

/* Jobs. status strings: queued, running, succeeded, failed, cancelled. */
typedef struct srv_job_row {
    int64_t id, unit_id, unit_revision, attempts;
    char type[48];
    char status[16];
    double progress;
    char created_at[40], started_at[40], finished_at[40]; /* "" when NULL */
    char *request;                                        /* JSON text */
    char *error;                                          /* problem JSON or NULL */
    int cancel_requested;
} srv_job_row;
void srv_job_row_fini(srv_job_row *row);
/* The job as docs/API.md's job object; NULL on OOM. Caller deletes with cJSON_Delete. */
cJSON *srv_job_row_json(const srv_job_row *row);

/* Insert a queued job on revision rev of unit_id. *job_id gets the id. SRV_E_NOT_FOUND when
 * the unit (or that revision) no longer exists. */
core_code srv_db_job_insert(sqlite3 *db,
                            int64_t unit_id,
                            int64_t rev,
                            const char *type,
                            const char *request,
                            int64_t *job_id,
                            core_err *err);
core_code srv_db_job_get(sqlite3 *db, int64_t id, srv_job_row *out, core_err *err);
/* Jobs filtered by unit (0 = any) and status (NULL = any), newest first. */
core_code srv_db_job_list(sqlite3 *db,
                          int64_t unit_id,
                          const char *status,
                          int64_t limit,
                          int64_t offset,
                          cJSON **out,
                          core_err *err);
/* The newest job of type on revision rev of unit_id that was not cancelled (queued, running,
 * succeeded or failed) into *out (srv_job_row_fini); SRV_E_NOT_FOUND when there is none. */
core_code srv_db_job_latest(
    sqlite3 *db, int64_t unit_id, int64_t rev, const char *type, srv_job_row *out, core_err *err);
/* Cancel: a queued job becomes 'cancelled' at once (*outcome = 1); a running one is marked
 * cancel_requested (*outcome = 2); a finished one is left alone (*outcome = 3).
 * SRV_E_NOT_FOUND. */
core_code srv_db_job_cancel(sqlite3 *db, int64_t id, int *outcome, core_err *err);
/* Claim a queued job: status running, started_at now, attempts + 1. *claimed = 0 when the job
 * is gone or not queued any more (cancelled, already claimed). */
core_code srv_db_job_claim(sqlite3 *db, int64_t id, int *claimed, core_err *err);
/* The inputs of job id: the unit revision body and the request (malloc'd) and its type. */
core_code srv_db_job_inputs(sqlite3 *db,
                            int64_t id,
                            char **unit_body,
                            char **request,
                            char *type,
                            size_t type_size,
                            int *cancel_requested,
                            int64_t *attempts,
                            core_err *err);
core_code srv_db_job_progress(sqlite3 *db, int64_t id, double progress, core_err *err);
/* A running job goes back to queued (shutdown at a step boundary). */
core_code srv_db_job_requeue(sqlite3 *db, int64_t id, core_err *err);
/* End a running job: status succeeded (result_json stored in the same transaction), failed
 * (error_json) or cancelled. */
core_code srv_db_job_finish(sqlite3 *db,
                            int64_t id,
                            const char *status,
                            const char *result_json,
                            const char *error_json,
                            core_err *err);
/* srv_db_job_finish "succeeded" that also stores the result's table: csv is the CSV text
 * (it always holds a newline: at least its header row) or, when it could not be made, the
 * problem document saying why (one line, no newline); NULL = none (no table for the type). */
core_code srv_db_job_succeed(
    sqlite3 *db, int64_t id, const char *result_json, const char *csv, core_err *err);
/* The stored table of a job (malloc'd): SRV_E_NOT_FOUND when none was stored (a result from
 * before tables were made by the worker, or a type without one). */
core_code srv_db_result_csv(sqlite3 *db, int64_t job_id, char **csv, size_t *len, core_err *err);
/* Start-up: every running job back to queued; *ids (malloc'd, caller frees) = all queued
 * jobs in id order, *n their number. */
core_code srv_db_job_recover(sqlite3 *db, int64_t **ids, size_t *n, core_err *err);
/* Every queued or running job in id order: *ids and *running (1 = running) malloc'd (the
 * caller frees both), *n their number (the reconciler, server/worker.c). */
core_code srv_db_job_active(sqlite3 *db, int64_t **ids, int **running, size_t *n, core_err *err);
/* CORE_OK when unit id exists, else SRV_E_NOT_FOUND (checks before an upload is read). */
core_code srv_db_unit_exists(sqlite3 *db, int64_t id, core_err *err);
/* Ids of the running jobs of unit_id (malloc'd, caller frees; NULL when none). */
core_code
srv_db_unit_running_jobs(sqlite3 *db, int64_t unit_id, int64_t **ids, size_t *n, core_err *err);
/* Stored result body of a job (malloc'd). SRV_E_NOT_FOUND. */
core_code srv_db_result_get(sqlite3 *db, int64_t job_id, char **body, size_t *len, core_err *err);
/* Job counts by status in the order queued, running, succeeded, failed, cancelled. */
core_code srv_db_job_counts(sqlite3 *db, int64_t counts[5], core_err *err);

/* Status names in the order of srv_db_job_counts. */
extern const char *const srv_job_states[5];

#endif

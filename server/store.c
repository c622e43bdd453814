/* server/store.c — the storage interface (server/store.h): opening either engine and
 * sending each operation to the engine of the handle. */
#include "server/store.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "server/log.h"
#include "server/measurements.h"
#include "server/store_int.h"

int srv_store_is_pg(const char *db)
{
    return db && (strncmp(db, "postgresql://", 13) == 0 || strncmp(db, "postgres://", 11) == 0);
}

srv_store *srv_store_open(const char *db, const char *owner, core_err *err)
{
    srv_store *s = calloc(1, sizeof *s);
    if (!s) {
        core_err_set(err, CORE_E_NOMEM, "srv_store_open", "out of memory");
        return NULL;
    }
    if (owner && owner[0]) {
        snprintf(s->owner, sizeof s->owner, "%s", owner);
    } else {
        char host[64] = "localhost";
        gethostname(host, sizeof host - 1);
        host[sizeof host - 1] = '\0';
        snprintf(s->owner, sizeof s->owner, "%s:%ld", host, (long)getpid());
    }
    if (srv_store_is_pg(db)) {
        s->engine = SRV_ENGINE_PG;
        s->pg = srv_pg_connect(db, err);
    } else {
        s->engine = SRV_ENGINE_SQLITE;
        s->lite = srv_db_open(db, err);
    }
    if (!s->pg && !s->lite) {
        free(s);
        return NULL;
    }
    return s;
}

void srv_store_close(srv_store *s)
{
    if (!s)
        return;
    if (s->pg)
        PQfinish(s->pg);
    srv_db_close(s->lite);
    free(s);
}

srv_engine srv_store_engine(const srv_store *s)
{
    return s->engine;
}

const char *srv_store_engine_name(srv_engine e)
{
    return e == SRV_ENGINE_PG ? "postgresql" : "sqlite";
}

const char *srv_store_owner(const srv_store *s)
{
    return s->owner;
}

sqlite3 *srv_store_sqlite(srv_store *s)
{
    return s->lite;
}

core_code srv_store_migrate(srv_store *s, const char *dir, int *applied, core_err *err)
{
    return s->pg ? srv_pg_migrate(s, dir, applied, err)
                 : srv_db_migrate(s->lite, dir, applied, err);
}

core_code srv_store_health(srv_store *s, char *reason, size_t size)
{
    return s->pg ? srv_pg_health(s, reason, size) : srv_db_health(s->lite, reason, size);
}

core_code srv_store_job_claim(srv_store *s, int64_t id, double lease_s, int *claimed, core_err *err)
{
    return s->pg ? srv_pg_job_claim(s, id, lease_s, claimed, err)
                 : srv_db_job_claim(s->lite, id, claimed, err);
}

core_code
srv_store_job_progress(srv_store *s, int64_t id, double progress, int *cancel, core_err *err)
{
    if (cancel)
        *cancel = 0;
    return s->pg ? srv_pg_job_progress(s, id, progress, cancel, err)
                 : srv_db_job_progress(s->lite, id, progress, err);
}

core_code srv_store_job_claim_next(srv_store *s, double lease_s, int64_t *id, core_err *err)
{
    *id = 0;
    return s->pg ? srv_pg_job_claim_next(s, lease_s, id, err) : CORE_OK;
}

core_code srv_store_heartbeat(
    srv_store *s, const int64_t *ids, size_t n, size_t threads, double lease_s, core_err *err)
{
    return s->pg ? srv_pg_heartbeat(s, ids, n, threads, lease_s, err) : CORE_OK;
}

core_code srv_store_worker_gone(srv_store *s, core_err *err)
{
    return s->pg ? srv_pg_worker_gone(s, err) : CORE_OK;
}

core_code srv_store_queue_stats(srv_store *s, srv_queue_stats *out, core_err *err)
{
    memset(out, 0, sizeof *out);
    if (s->pg)
        return srv_pg_queue_stats(s, out, err);
    int64_t counts[5];
    core_code rc = srv_db_job_counts(s->lite, counts, err);
    out->depth = counts[0];
    return rc;
}

core_code srv_store_listen(srv_store *s, core_err *err)
{
    return s->pg ? srv_pg_listen(s, err) : CORE_OK;
}

int srv_store_wait(srv_store *s, int timeout_ms)
{
    return s->pg ? srv_pg_wait(s, timeout_ms) : 0;
}

core_code srv_store_client_jobs(srv_store *s, const char *client, int64_t *n, core_err *err)
{
    *n = 0;
    return s->pg ? srv_pg_client_jobs(s, client, n, err) : CORE_OK;
}

core_code srv_store_job_client(srv_store *s, int64_t id, const char *client, core_err *err)
{
    return s->pg ? srv_pg_job_client(s, id, client, err) : CORE_OK;
}

core_code srv_store_lock(srv_store *s, int64_t key, int take, core_err *err)
{
    if (!s->pg)
        return CORE_OK;
    return srv_pg_q(s, NULL, err,
                    take ? "SELECT pg_advisory_lock($1)" : "SELECT pg_advisory_unlock($1)", "i",
                    key);
}

core_code srv_store_job_recover(srv_store *s, int64_t **ids, size_t *n, core_err *err)
{
    *ids = NULL;
    *n = 0;
    return s->pg ? CORE_OK : srv_db_job_recover(s->lite, ids, n, err);
}

core_code srv_store_job_active(srv_store *s, int64_t **ids, int **running, size_t *n, core_err *err)
{
    return s->pg ? srv_pg_job_active(s, ids, running, n, err)
                 : srv_db_job_active(s->lite, ids, running, n, err);
}

/* ---- the srv_db_* operations: one line each ---------------------------------------------- */

core_code srv_store_ping(srv_store *s, core_err *err)
{
    return s->pg ? srv_pg_ping(s, err) : srv_db_ping(s->lite, err);
}
core_code
srv_store_unit_insert(srv_store *s, const char *name, const char *body, int64_t *id, core_err *err)
{
    return s->pg ? srv_pg_unit_insert(s, name, body, id, err)
                 : srv_db_unit_insert(s->lite, name, body, id, err);
}
core_code srv_store_unit_update(
    srv_store *s, int64_t id, const char *name, const char *body, int64_t *revision, core_err *err)
{
    return s->pg ? srv_pg_unit_update(s, id, name, body, revision, err)
                 : srv_db_unit_update(s->lite, id, name, body, revision, err);
}
core_code
srv_store_unit_get(srv_store *s, int64_t id, int64_t revision, srv_unit_row *out, core_err *err)
{
    return s->pg ? srv_pg_unit_get(s, id, revision, out, err)
                 : srv_db_unit_get(s->lite, id, revision, out, err);
}
core_code srv_store_unit_delete(srv_store *s, int64_t id, core_err *err)
{
    return s->pg ? srv_pg_unit_delete(s, id, err) : srv_db_unit_delete(s->lite, id, err);
}
core_code srv_store_unit_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err)
{
    return s->pg ? srv_pg_unit_list(s, limit, offset, out, total, err)
                 : srv_db_unit_list(s->lite, limit, offset, out, total, err);
}
core_code srv_store_unit_count(srv_store *s, int64_t *n, core_err *err)
{
    return s->pg ? srv_pg_unit_count(s, n, err) : srv_db_unit_count(s->lite, n, err);
}
core_code srv_store_job_insert(srv_store *s,
                               int64_t unit_id,
                               int64_t rev,
                               const char *type,
                               const char *request,
                               int64_t *job_id,
                               core_err *err)
{
    return s->pg ? srv_pg_job_insert(s, unit_id, rev, type, request, job_id, err)
                 : srv_db_job_insert(s->lite, unit_id, rev, type, request, job_id, err);
}
core_code srv_store_job_get(srv_store *s, int64_t id, srv_job_row *out, core_err *err)
{
    return s->pg ? srv_pg_job_get(s, id, out, err) : srv_db_job_get(s->lite, id, out, err);
}
core_code srv_store_job_list(srv_store *s,
                             int64_t unit_id,
                             const char *status,
                             int64_t limit,
                             int64_t offset,
                             cJSON **out,
                             core_err *err)
{
    return s->pg ? srv_pg_job_list(s, unit_id, status, limit, offset, out, err)
                 : srv_db_job_list(s->lite, unit_id, status, limit, offset, out, err);
}
core_code srv_store_job_latest(
    srv_store *s, int64_t unit_id, int64_t rev, const char *type, srv_job_row *out, core_err *err)
{
    return s->pg ? srv_pg_job_latest(s, unit_id, rev, type, out, err)
                 : srv_db_job_latest(s->lite, unit_id, rev, type, out, err);
}
core_code srv_store_job_cancel(srv_store *s, int64_t id, int *outcome, core_err *err)
{
    return s->pg ? srv_pg_job_cancel(s, id, outcome, err)
                 : srv_db_job_cancel(s->lite, id, outcome, err);
}
core_code srv_store_job_inputs(srv_store *s,
                               int64_t id,
                               char **unit_body,
                               char **request,
                               char *type,
                               size_t type_size,
                               int *cancel_requested,
                               int64_t *attempts,
                               core_err *err)
{
    return s->pg ? srv_pg_job_inputs(s, id, unit_body, request, type, type_size, cancel_requested,
                                     attempts, err)
                 : srv_db_job_inputs(s->lite, id, unit_body, request, type, type_size,
                                     cancel_requested, attempts, err);
}
core_code srv_store_job_requeue(srv_store *s, int64_t id, core_err *err)
{
    return s->pg ? srv_pg_job_requeue(s, id, err) : srv_db_job_requeue(s->lite, id, err);
}
core_code srv_store_job_finish(srv_store *s,
                               int64_t id,
                               const char *status,
                               const char *result_json,
                               const char *error_json,
                               core_err *err)
{
    return s->pg ? srv_pg_job_finish(s, id, status, result_json, error_json, err)
                 : srv_db_job_finish(s->lite, id, status, result_json, error_json, err);
}
core_code srv_store_job_succeed(
    srv_store *s, int64_t id, const char *result_json, const char *csv, core_err *err)
{
    return s->pg ? srv_pg_job_succeed(s, id, result_json, csv, err)
                 : srv_db_job_succeed(s->lite, id, result_json, csv, err);
}
core_code srv_store_result_csv(srv_store *s, int64_t job_id, char **csv, size_t *len, core_err *err)
{
    return s->pg ? srv_pg_result_csv(s, job_id, csv, len, err)
                 : srv_db_result_csv(s->lite, job_id, csv, len, err);
}
core_code srv_store_unit_exists(srv_store *s, int64_t id, core_err *err)
{
    return s->pg ? srv_pg_unit_exists(s, id, err) : srv_db_unit_exists(s->lite, id, err);
}
core_code
srv_store_unit_running_jobs(srv_store *s, int64_t unit_id, int64_t **ids, size_t *n, core_err *err)
{
    return s->pg ? srv_pg_unit_running_jobs(s, unit_id, ids, n, err)
                 : srv_db_unit_running_jobs(s->lite, unit_id, ids, n, err);
}
core_code
srv_store_result_get(srv_store *s, int64_t job_id, char **body, size_t *len, core_err *err)
{
    return s->pg ? srv_pg_result_get(s, job_id, body, len, err)
                 : srv_db_result_get(s->lite, job_id, body, len, err);
}
core_code srv_store_job_counts(srv_store *s, int64_t counts[5], core_err *err)
{
    return s->pg ? srv_pg_job_counts(s, counts, err) : srv_db_job_counts(s->lite, counts, err);
}
core_code srv_store_tokens_exist(srv_store *s, int *exist, core_err *err)
{
    return s->pg ? srv_pg_tokens_exist(s, exist, err) : srv_db_tokens_exist(s->lite, exist, err);
}
core_code srv_store_token_create(srv_store *s,
                                 const char *name,
                                 const char *role,
                                 int64_t expires_days,
                                 const char *created_by,
                                 char secret[SRV_TOKEN_TEXT],
                                 core_err *err)
{
    return s->pg ? srv_pg_token_create(s, name, role, expires_days, created_by, secret, err)
                 : srv_db_token_create(s->lite, name, role, expires_days, created_by, secret, err);
}
core_code srv_store_token_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err)
{
    return s->pg ? srv_pg_token_list(s, limit, offset, out, total, err)
                 : srv_db_token_list(s->lite, limit, offset, out, total, err);
}
core_code srv_store_token_revoke(srv_store *s, const char *name, core_err *err)
{
    return s->pg ? srv_pg_token_revoke(s, name, err) : srv_db_token_revoke(s->lite, name, err);
}
core_code srv_store_token_check(srv_store *s,
                                const char *secret,
                                char name[SRV_TOKEN_NAME + 1],
                                srv_role *role,
                                const char **why,
                                core_err *err)
{
    return s->pg ? srv_pg_token_check(s, secret, name, role, why, err)
                 : srv_db_token_check(s->lite, secret, name, role, why, err);
}
core_code srv_store_audit_insert(srv_store *s, const srv_audit_row *row, core_err *err)
{
    return s->pg ? srv_pg_audit_insert(s, row, err) : srv_db_audit_insert(s->lite, row, err);
}
core_code srv_store_audit_list(srv_store *s,
                               const char *since,
                               int64_t limit,
                               int64_t offset,
                               cJSON **out,
                               int64_t *total,
                               core_err *err)
{
    return s->pg ? srv_pg_audit_list(s, since, limit, offset, out, total, err)
                 : srv_db_audit_list(s->lite, since, limit, offset, out, total, err);
}
core_code srv_store_job_total(
    srv_store *s, int64_t unit_id, const char *status, int64_t *total, core_err *err)
{
    return s->pg ? srv_pg_job_total(s, unit_id, status, total, err)
                 : srv_db_job_total(s->lite, unit_id, status, total, err);
}
core_code
srv_store_stamp(srv_store *s, const char *table, int64_t id, const char *name, core_err *err)
{
    return s->pg ? srv_pg_stamp(s, table, id, name, err)
                 : srv_db_stamp(s->lite, table, id, name, err);
}
core_code srv_store_created_by(
    srv_store *s, const char *table, int64_t id, char *out, size_t size, core_err *err)
{
    return s->pg ? srv_pg_created_by(s, table, id, out, size, err)
                 : srv_db_created_by(s->lite, table, id, out, size, err);
}
core_code srv_store_meas_insert(srv_store *s,
                                int64_t unit_id,
                                const api_measurement *m,
                                int64_t *id,
                                char *created_at,
                                core_err *err)
{
    return s->pg ? srv_pg_meas_insert(s, unit_id, m, id, created_at, err)
                 : srv_db_meas_insert(s->lite, unit_id, m, id, created_at, err);
}
core_code srv_store_meas_list(srv_store *s, int64_t unit_id, cJSON **out, core_err *err)
{
    return s->pg ? srv_pg_meas_list(s, unit_id, out, err)
                 : srv_db_meas_list(s->lite, unit_id, out, err);
}
core_code srv_store_meas_load(srv_store *s,
                              int64_t mid,
                              api_measurement **out,
                              int64_t *unit_id,
                              char *created_at,
                              core_err *err)
{
    return s->pg ? srv_pg_meas_load(s, mid, out, unit_id, created_at, err)
                 : srv_db_meas_load(s->lite, mid, out, unit_id, created_at, err);
}
core_code srv_store_meas_delete(srv_store *s, int64_t mid, core_err *err)
{
    return s->pg ? srv_pg_meas_delete(s, mid, err) : srv_db_meas_delete(s->lite, mid, err);
}

/* ---- chunks as tasks: PostgreSQL only (store.h) --------------------------------------------- */

static core_code chunks_need_pg(core_err *err)
{
    return core_err_set(err, CORE_E_INVALID, "srv_store_chunk",
                        "chunk tasks need the PostgreSQL engine");
}

core_code
srv_store_chunks_open(srv_store *s, int64_t id, int64_t n_chunks, int *held, core_err *err)
{
    *held = 0;
    return s->pg ? srv_pg_chunks_open(s, id, n_chunks, held, err) : chunks_need_pg(err);
}

core_code srv_store_chunk_claim(
    srv_store *s, int64_t only_job, double lease_s, srv_chunk_task *out, int *got, core_err *err)
{
    *got = 0;
    return s->pg ? srv_pg_chunk_claim(s, only_job, lease_s, out, got, err) : chunks_need_pg(err);
}

core_code srv_store_chunk_progress(
    srv_store *s, int64_t job_id, int64_t k, double fraction, int *stop, core_err *err)
{
    *stop = 0;
    return s->pg ? srv_pg_chunk_progress(s, job_id, k, fraction, stop, err) : chunks_need_pg(err);
}

core_code srv_store_chunk_done(srv_store *s,
                               int64_t job_id,
                               int64_t k,
                               const unsigned char *blob,
                               size_t len,
                               double run_ms,
                               const core_err *why,
                               int *stored,
                               core_err *err)
{
    *stored = 0;
    return s->pg ? srv_pg_chunk_done(s, job_id, k, blob, len, run_ms, why, stored, err)
                 : chunks_need_pg(err);
}

core_code srv_store_chunk_release(srv_store *s, int64_t job_id, int64_t k, int mine, core_err *err)
{
    return s->pg ? srv_pg_chunk_release(s, job_id, k, mine, err) : chunks_need_pg(err);
}

core_code srv_store_chunk_heartbeat(srv_store *s,
                                    const int64_t *job_ids,
                                    const int64_t *ks,
                                    size_t n,
                                    double lease_s,
                                    core_err *err)
{
    return s->pg ? srv_pg_chunk_heartbeat(s, job_ids, ks, n, lease_s, err) : chunks_need_pg(err);
}

core_code srv_store_chunks_status(srv_store *s, int64_t id, srv_chunk_status *out, core_err *err)
{
    memset(out, 0, sizeof *out);
    return s->pg ? srv_pg_chunks_status(s, id, out, err) : chunks_need_pg(err);
}

core_code
srv_store_chunk_results(srv_store *s, int64_t id, srv_chunk_fn fn, void *ctx, core_err *err)
{
    return s->pg ? srv_pg_chunk_results(s, id, fn, ctx, err) : chunks_need_pg(err);
}

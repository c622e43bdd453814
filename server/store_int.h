/* server/store_int.h — what the engines behind server/store.h share: the handle, the
 * PostgreSQL engine's functions (server/store_pg.c, server/store_pg_auth.c) and the
 * engine-neutral helpers both engines use (token minting and checking, server/db_auth.c;
 * the float32 sample packing, server/db_measurements.c). Only the store files include it. */
#ifndef SRV_STORE_INT_H
#define SRV_STORE_INT_H

#include <libpq-fe.h>

#include "server/store.h"

#define SRV_PG_PREP_MAX 16 /* prepared statements per connection (srv_pg_qprep) */
#define SRV_TOKEN_HASH  32 /* BLAKE2b digest of a token secret (crypto_generichash_BYTES) */

struct srv_store {
    srv_engine engine;
    sqlite3 *lite; /* SQLITE */
    PGconn *pg;    /* PG */
    int listening; /* LISTEN issued on this connection (renewed after a reset) */
    /* the statements srv_pg_qprep prepared on this connection, by their SQL's address (string
     * literals), named "hr<index>"; emptied when the connection is made again */
    const char *prep[SRV_PG_PREP_MAX];
    int n_prep;
    int async_commit; /* this session commits without waiting for the WAL flush (chunk work) */
    char prep_name[16];
    char owner[SRV_OWNER_MAX];
};

/* ---- engine-neutral helpers -------------------------------------------------------------- */

void srv_token_hash(const char *secret, unsigned char out[SRV_TOKEN_HASH]);
/* Check name, role and expires_days (CORE_E_INVALID naming the member), then make a new
 * secret, its hash and the expiry time (expires "" = never). */
core_code srv_token_mint(const char *name,
                         const char *role,
                         int64_t expires_days,
                         char secret[SRV_TOKEN_TEXT],
                         unsigned char hash[SRV_TOKEN_HASH],
                         char expires[40],
                         core_err *err);
/* The verdict on the stored row a secret matched: *role / *why as srv_db_token_check says,
 * now gets the time; 1 when last_used is due to be written (SRV_AUTH_TOUCH_S). */
int srv_token_verdict(const char *found_role,
                      const char *expires,
                      const char *revoked,
                      const char *last_used,
                      srv_role *role,
                      const char **why,
                      char now[40]);
/* NNNN of a migration file name NNNN_name.sql, -1 for any other name; the file's text
 * (malloc'd; NULL + SRV_E_IO naming it). Both engines' migrations (server/db.c). */
int srv_migration_number(const char *name);
char *srv_migration_read(const char *path, core_err *err);
/* One sample as 4 bytes of little-endian IEEE 754 float32, and back. */
void srv_meas_f32_put(unsigned char *p, double v);
double srv_meas_f32_get(const unsigned char *p);

/* ---- the PostgreSQL engine --------------------------------------------------------------- */

PGconn *srv_pg_connect(const char *url, core_err *err);
core_code srv_pg_migrate(srv_store *s, const char *dir, int *applied, core_err *err);
core_code srv_pg_health(srv_store *s, char *reason, size_t size);
core_code srv_pg_job_claim(srv_store *s, int64_t id, double lease_s, int *claimed, core_err *err);
core_code
srv_pg_job_progress(srv_store *s, int64_t id, double progress, int *cancel, core_err *err);
core_code srv_pg_job_claim_next(srv_store *s, double lease_s, int64_t *id, core_err *err);
core_code srv_pg_heartbeat(
    srv_store *s, const int64_t *ids, size_t n, size_t threads, double lease_s, core_err *err);
core_code srv_pg_worker_gone(srv_store *s, core_err *err);
core_code srv_pg_queue_stats(srv_store *s, srv_queue_stats *out, core_err *err);
core_code srv_pg_listen(srv_store *s, core_err *err);
core_code srv_pg_client_jobs(srv_store *s, const char *client, int64_t *n, core_err *err);
core_code srv_pg_job_client(srv_store *s, int64_t id, const char *client, core_err *err);
int srv_pg_wait(srv_store *s, int timeout_ms);
core_code srv_pg_job_active(srv_store *s, int64_t **ids, int **running, size_t *n, core_err *err);
core_code srv_pg_ping(srv_store *s, core_err *err);
/* chunks as tasks (server/store_pg_chunks.c; store.h says what each does) */
core_code srv_pg_chunks_open(srv_store *s, int64_t id, int64_t n_chunks, int *held, core_err *err);
core_code srv_pg_chunk_claim(
    srv_store *s, int64_t only_job, double lease_s, srv_chunk_task *out, int *got, core_err *err);
core_code srv_pg_chunk_progress(
    srv_store *s, int64_t job_id, int64_t k, double fraction, int *stop, core_err *err);
core_code srv_pg_chunk_done(srv_store *s,
                            int64_t job_id,
                            int64_t k,
                            const unsigned char *blob,
                            size_t len,
                            double run_ms,
                            const core_err *why,
                            int *stored,
                            core_err *err);
core_code srv_pg_chunk_release(srv_store *s, int64_t job_id, int64_t k, int mine, core_err *err);
core_code srv_pg_chunk_heartbeat(srv_store *s,
                                 const int64_t *job_ids,
                                 const int64_t *ks,
                                 size_t n,
                                 double lease_s,
                                 core_err *err);
core_code srv_pg_chunks_status(srv_store *s, int64_t id, srv_chunk_status *out, core_err *err);
core_code srv_pg_chunk_results(srv_store *s, int64_t id, srv_chunk_fn fn, void *ctx, core_err *err);
/* The int8[] literal "{1,2,3}" of ids[0..n) (malloc'd; NULL on OOM): our digits, bound as one
 * parameter. */
char *srv_pg_int_array(const int64_t *ids, size_t n);
core_code
srv_pg_unit_insert(srv_store *s, const char *name, const char *body, int64_t *id, core_err *err);
core_code srv_pg_unit_update(
    srv_store *s, int64_t id, const char *name, const char *body, int64_t *revision, core_err *err);
core_code
srv_pg_unit_get(srv_store *s, int64_t id, int64_t revision, srv_unit_row *out, core_err *err);
core_code srv_pg_unit_delete(srv_store *s, int64_t id, core_err *err);
core_code srv_pg_unit_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err);
core_code srv_pg_unit_count(srv_store *s, int64_t *n, core_err *err);
core_code srv_pg_job_insert(srv_store *s,
                            int64_t unit_id,
                            int64_t rev,
                            const char *type,
                            const char *request,
                            int64_t *job_id,
                            core_err *err);
core_code srv_pg_job_get(srv_store *s, int64_t id, srv_job_row *out, core_err *err);
core_code srv_pg_job_list(srv_store *s,
                          int64_t unit_id,
                          const char *status,
                          int64_t limit,
                          int64_t offset,
                          cJSON **out,
                          core_err *err);
core_code srv_pg_job_latest(
    srv_store *s, int64_t unit_id, int64_t rev, const char *type, srv_job_row *out, core_err *err);
core_code srv_pg_job_cancel(srv_store *s, int64_t id, int *outcome, core_err *err);
core_code srv_pg_job_inputs(srv_store *s,
                            int64_t id,
                            char **unit_body,
                            char **request,
                            char *type,
                            size_t type_size,
                            int *cancel_requested,
                            int64_t *attempts,
                            core_err *err);
core_code srv_pg_job_requeue(srv_store *s, int64_t id, core_err *err);
core_code srv_pg_job_finish(srv_store *s,
                            int64_t id,
                            const char *status,
                            const char *result_json,
                            const char *error_json,
                            core_err *err);
core_code srv_pg_job_succeed(
    srv_store *s, int64_t id, const char *result_json, const char *csv, core_err *err);
core_code srv_pg_result_csv(srv_store *s, int64_t job_id, char **csv, size_t *len, core_err *err);
core_code srv_pg_unit_exists(srv_store *s, int64_t id, core_err *err);
core_code
srv_pg_unit_running_jobs(srv_store *s, int64_t unit_id, int64_t **ids, size_t *n, core_err *err);
core_code srv_pg_result_get(srv_store *s, int64_t job_id, char **body, size_t *len, core_err *err);
core_code srv_pg_job_counts(srv_store *s, int64_t counts[5], core_err *err);
core_code srv_pg_tokens_exist(srv_store *s, int *exist, core_err *err);
core_code srv_pg_token_create(srv_store *s,
                              const char *name,
                              const char *role,
                              int64_t expires_days,
                              const char *created_by,
                              char secret[SRV_TOKEN_TEXT],
                              core_err *err);
core_code srv_pg_token_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err);
core_code srv_pg_token_revoke(srv_store *s, const char *name, core_err *err);
core_code srv_pg_token_check(srv_store *s,
                             const char *secret,
                             char name[SRV_TOKEN_NAME + 1],
                             srv_role *role,
                             const char **why,
                             core_err *err);
core_code srv_pg_audit_insert(srv_store *s, const srv_audit_row *row, core_err *err);
core_code srv_pg_audit_list(srv_store *s,
                            const char *since,
                            int64_t limit,
                            int64_t offset,
                            cJSON **out,
                            int64_t *total,
                            core_err *err);
core_code
srv_pg_job_total(srv_store *s, int64_t unit_id, const char *status, int64_t *total, core_err *err);
core_code
srv_pg_stamp(srv_store *s, const char *table, int64_t id, const char *name, core_err *err);
core_code srv_pg_created_by(
    srv_store *s, const char *table, int64_t id, char *out, size_t size, core_err *err);
core_code srv_pg_meas_insert(srv_store *s,
                             int64_t unit_id,
                             const api_measurement *m,
                             int64_t *id,
                             char *created_at,
                             core_err *err);
core_code srv_pg_meas_list(srv_store *s, int64_t unit_id, cJSON **out, core_err *err);
core_code srv_pg_meas_load(srv_store *s,
                           int64_t mid,
                           api_measurement **out,
                           int64_t *unit_id,
                           char *created_at,
                           core_err *err);
core_code srv_pg_meas_delete(srv_store *s, int64_t mid, core_err *err);

/* The statement helper of the PostgreSQL files: run sql with parameters $1, $2, ... from the
 * arguments fmt describes, one letter each — 'i' int64_t, 't' const char * (NULL = NULL),
 * 'd' double, 'b' bytea as (const void *, size_t) — each sent with its type, so no SQL is
 * ever built from data. *res (may be NULL: cleared here) gets the result of a statement that
 * succeeded; a failure is SRV_E_DB (SRV_STORE_DOWN when the server is unreachable). */
core_code
srv_pg_q(srv_store *s, PGresult **res, core_err *err, const char *sql, const char *fmt, ...);
/* srv_pg_q as a statement prepared once per connection (parsed and planned once): for the
 * statements run per chunk (server/store_pg_chunks.c). sql must be a string literal (it is
 * known by its address); fmt the same on every call. */
core_code
srv_pg_qprep(srv_store *s, PGresult **res, core_err *err, const char *sql, const char *fmt, ...);
/* srv_pg_q with every field of the result in binary (bytea as its bytes, int8 as 8 bytes
 * big-endian): for large bytea, which as text would come as hex of twice the size. */
core_code
srv_pg_qbin(srv_store *s, PGresult **res, core_err *err, const char *sql, const char *fmt, ...);
/* Field (row, col) as int64 / double / a copy into dst / a malloc'd string (NULL for NULL or
 * OOM) / a bytea decoded into a malloc'd NUL-terminated buffer (*len its size). */
int64_t srv_pg_int(const PGresult *r, int row, int col);
double srv_pg_dbl(const PGresult *r, int row, int col);
void srv_pg_copy(const PGresult *r, int row, int col, char *dst, size_t size);
char *srv_pg_dup(const PGresult *r, int row, int col);
unsigned char *srv_pg_bytea(const PGresult *r, int row, int col, size_t *len);
/* BEGIN / COMMIT / ROLLBACK (rollback only inside a transaction, errors ignored). */
core_code srv_pg_begin(srv_store *s, core_err *err);
core_code srv_pg_commit(srv_store *s, core_err *err);
void srv_pg_rollback(srv_store *s);
/* The number of rows the last statement changed (PQcmdTuples). */
int srv_pg_changes(const PGresult *r);

#endif

/* server/store_pg_auth.c — the PostgreSQL engine of server/store.h, part two: tokens and the
 * audit log (as server/db_auth.c: only hashes stored, every stored hash compared in constant
 * time), the list totals and created_by, and measurement records (as
 * server/db_measurements.c: samples as bytea of little-endian float32, one row per channel,
 * an insert in one transaction). */
#include <sodium.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/unit.h"
#include "server/log.h"
#include "server/measurements.h"
#include "server/store_int.h"

core_code srv_pg_tokens_exist(srv_store *s, int *exist, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(s, &r, err, "SELECT EXISTS (SELECT 1 FROM tokens)::int", "");
    *exist = rc == CORE_OK && srv_pg_int(r, 0, 0) != 0;
    PQclear(r);
    return rc;
}

core_code srv_pg_token_create(srv_store *s,
                              const char *name,
                              const char *role,
                              int64_t expires_days,
                              const char *created_by,
                              char secret[SRV_TOKEN_TEXT],
                              core_err *err)
{
    unsigned char hash[SRV_TOKEN_HASH];
    char now[40], expires[40];
    PGresult *r = NULL;
    core_code rc = srv_token_mint(name, role, expires_days, secret, hash, expires, err);
    if (rc != CORE_OK)
        return rc;
    srv_log_now_rfc3339(now, sizeof now);
    /* ON CONFLICT DO NOTHING: a name in use is no row, told apart from a failure */
    rc = srv_pg_q(s, &r, err,
                  "INSERT INTO tokens (name, role, hash, created_at, created_by, expires_at) "
                  "VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (name) DO NOTHING",
                  "ttbttt", name, role, hash, sizeof hash, now, created_by,
                  expires[0] ? expires : NULL);
    if (rc == CORE_OK && srv_pg_changes(r) == 0)
        rc = core_err_set(err, SRV_E_CONFLICT, "/name", "a token named %s exists already", name);
    PQclear(r);
    if (rc != CORE_OK)
        sodium_memzero(secret, SRV_TOKEN_TEXT);
    return rc;
}

/* Rows of r as objects with members keys (ints: 'i' for an integer column, else text or
 * null) appended to a new array *out. */
static core_code
rows_json(const PGresult *r, const char *const *keys, const char *ints, cJSON **out, core_err *err)
{
    cJSON *arr = cJSON_CreateArray();
    int ok = arr != NULL;
    for (int i = 0; ok && i < PQntuples(r); i++) {
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            ok = 0;
        }
        for (int k = 0; ok && keys[k]; k++)
            ok = ints[k] == 'i'
                     ? cJSON_AddNumberToObject(o, keys[k], (double)srv_pg_int(r, i, k)) != NULL
                 : PQgetisnull(r, i, k)
                     ? cJSON_AddNullToObject(o, keys[k]) != NULL
                     : cJSON_AddStringToObject(o, keys[k], PQgetvalue(r, i, k)) != NULL;
    }
    if (!ok) {
        cJSON_Delete(arr);
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_list", "out of memory");
    }
    *out = arr;
    return CORE_OK;
}

/* The total of a list: the one integer of *r (r, not *r, is passed so that the call that
 * fills it runs first: arguments are evaluated in no set order). */
static core_code take_total(core_code rc, PGresult **r, int64_t *total)
{
    if (rc == CORE_OK)
        *total = srv_pg_int(*r, 0, 0);
    PQclear(*r);
    *r = NULL;
    return rc;
}

core_code srv_pg_token_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err)
{
    static const char *const keys[] = {"name",       "role",      "created_at", "created_by",
                                       "expires_at", "last_used", "revoked_at", NULL};
    PGresult *r = NULL;
    *out = NULL;
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT name, role, created_at, created_by, expires_at, last_used, "
                            "revoked_at FROM tokens ORDER BY name LIMIT $1 OFFSET $2",
                            "ii", limit, offset);
    if (rc == CORE_OK)
        rc = rows_json(r, keys, "ttttttt", out, err);
    PQclear(r);
    r = NULL;
    if (rc == CORE_OK)
        rc = take_total(srv_pg_q(s, &r, err, "SELECT count(*) FROM tokens", ""), &r, total);
    if (rc != CORE_OK) {
        cJSON_Delete(*out);
        *out = NULL;
    }
    return rc;
}

core_code srv_pg_token_revoke(srv_store *s, const char *name, core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    srv_log_now_rfc3339(now, sizeof now);
    core_code rc = srv_pg_q(s, &r, err,
                            "UPDATE tokens SET revoked_at = $2 WHERE name = $1 AND revoked_at IS "
                            "NULL",
                            "tt", name, now);
    if (rc == CORE_OK && srv_pg_changes(r) == 0)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "name", "no active token named %.64s", name);
    PQclear(r);
    return rc;
}

core_code srv_pg_token_check(srv_store *s,
                             const char *secret,
                             char name[SRV_TOKEN_NAME + 1],
                             srv_role *role,
                             const char **why,
                             core_err *err)
{
    unsigned char want[SRV_TOKEN_HASH];
    char now[40], found_role[16] = "", expires[40] = "", revoked[40] = "", last_used[40] = "";
    PGresult *r = NULL;
    int hit = -1;
    *role = SRV_ROLE_NONE;
    *why = "unknown token";
    name[0] = '\0';
    srv_token_hash(secret, want);
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT name, role, hash, expires_at, revoked_at, last_used FROM "
                            "tokens",
                            "");
    for (int i = 0; rc == CORE_OK && i < PQntuples(r); i++) {
        size_t n = 0;
        unsigned char *h = srv_pg_bytea(r, i, 2, &n);
        int match = h && n == SRV_TOKEN_HASH && sodium_memcmp(h, want, SRV_TOKEN_HASH) == 0;
        free(h);
        if (match && hit < 0)
            hit = i; /* every row is still compared: no early stop */
    }
    if (rc != CORE_OK || hit < 0) {
        PQclear(r);
        return rc;
    }
    srv_pg_copy(r, hit, 0, name, SRV_TOKEN_NAME + 1);
    srv_pg_copy(r, hit, 1, found_role, sizeof found_role);
    srv_pg_copy(r, hit, 3, expires, sizeof expires);
    srv_pg_copy(r, hit, 4, revoked, sizeof revoked);
    srv_pg_copy(r, hit, 5, last_used, sizeof last_used);
    PQclear(r);
    if (srv_token_verdict(found_role, expires, revoked, last_used, role, why, now)) {
        core_err e;
        core_err_clear(&e);
        if (srv_pg_q(s, NULL, &e, "UPDATE tokens SET last_used = $2 WHERE name = $1", "tt", name,
                     now) != CORE_OK)
            srv_log_msg("warn", "token %s: last_used not recorded: %s", name, e.detail);
    }
    return CORE_OK;
}

core_code srv_pg_audit_insert(srv_store *s, const srv_audit_row *row, core_err *err)
{
    char now[40];
    srv_log_now_rfc3339(now, sizeof now);
    return srv_pg_q(s, NULL, err,
                    "INSERT INTO audit (time, token, role, remote, method, path, status, "
                    "request_id) VALUES ($1, $2, $3, $4, $5, $6, $7, $8)",
                    "ttttttit", now, row->token, row->role, row->remote, row->method, row->path,
                    (int64_t)row->status, row->request_id);
}

core_code srv_pg_audit_list(srv_store *s,
                            const char *since,
                            int64_t limit,
                            int64_t offset,
                            cJSON **out,
                            int64_t *total,
                            core_err *err)
{
    static const char *const keys[] = {"id",     "time", "token",  "role",       "remote",
                                       "method", "path", "status", "request_id", NULL};
    PGresult *r = NULL;
    *out = NULL;
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT id, time, token, role, remote, method, path, status, "
                            "request_id FROM audit WHERE ($1::text IS NULL OR time >= $1) ORDER BY "
                            "id LIMIT $2 OFFSET $3",
                            "tii", since, limit, offset);
    if (rc == CORE_OK)
        rc = rows_json(r, keys, "ittttttit", out, err);
    PQclear(r);
    r = NULL;
    if (rc == CORE_OK)
        rc =
            take_total(srv_pg_q(s, &r, err,
                                "SELECT count(*) FROM audit WHERE ($1::text IS NULL OR time >= $1)",
                                "t", since),
                       &r, total);
    if (rc != CORE_OK) {
        cJSON_Delete(*out);
        *out = NULL;
    }
    return rc;
}

core_code
srv_pg_job_total(srv_store *s, int64_t unit_id, const char *status, int64_t *total, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT count(*) FROM jobs WHERE ($1 = 0 OR unit_id = $1) AND "
                            "($2::text IS NULL OR status = $2)",
                            "it", unit_id, status);
    return take_total(rc, &r, total);
}

/* The tables created_by is kept on (names are never taken from a request). */
static const char *table_sql(const char *table, int update)
{
    if (strcmp(table, "units") == 0)
        return update ? "UPDATE units SET created_by = $2 WHERE id = $1"
                      : "SELECT created_by FROM units WHERE id = $1";
    if (strcmp(table, "jobs") == 0)
        return update ? "UPDATE jobs SET created_by = $2 WHERE id = $1"
                      : "SELECT created_by FROM jobs WHERE id = $1";
    if (strcmp(table, "measurements") == 0)
        return update ? "UPDATE measurements SET created_by = $2 WHERE id = $1"
                      : "SELECT created_by FROM measurements WHERE id = $1";
    return NULL;
}

core_code srv_pg_created_by(
    srv_store *s, const char *table, int64_t id, char *out, size_t size, core_err *err)
{
    const char *sql = table_sql(table, 0);
    PGresult *r = NULL;
    out[0] = '\0';
    if (!sql)
        return core_err_set(err, CORE_E_INTERNAL, "srv_pg_created_by", "no such table");
    core_code rc = srv_pg_q(s, &r, err, sql, "i", id);
    if (rc == CORE_OK && PQntuples(r) > 0)
        srv_pg_copy(r, 0, 0, out, size);
    PQclear(r);
    return rc;
}

core_code srv_pg_stamp(srv_store *s, const char *table, int64_t id, const char *name, core_err *err)
{
    const char *sql = table_sql(table, 1);
    if (!sql)
        return core_err_set(err, CORE_E_INTERNAL, "srv_pg_stamp", "no such table");
    return srv_pg_q(s, NULL, err, sql, "it", id, name);
}

/* ---- measurements ---------------------------------------------------------------------------- */

core_code srv_pg_meas_insert(srv_store *s,
                             int64_t unit_id,
                             const api_measurement *m,
                             int64_t *id,
                             char *created_at,
                             core_err *err)
{
    char *meta = NULL;
    unsigned char *blob = NULL;
    PGresult *r = NULL;
    core_code rc = api_measurement_meta_json(m, &meta, err);
    if (rc != CORE_OK)
        return rc;
    if (!(blob = malloc(m->n_samples * 4 + 1))) {
        api_free(meta);
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_meas_insert", "out of memory");
    }
    srv_log_now_rfc3339(created_at, 40);
    if ((rc = srv_pg_begin(s, err)) != CORE_OK)
        goto out;
    if ((rc = srv_pg_q(s, &r, err,
                       "INSERT INTO measurements (unit_id, title, time, meta, created_at, "
                       "n_channels, n_samples, sample_rate_hz) SELECT $1, $2, $3, $4, $5, $6, $7, "
                       "$8 FROM units WHERE id = $1 RETURNING id",
                       "ittttiid", unit_id, m->title, m->time[0] ? m->time : NULL, meta, created_at,
                       (int64_t)m->n_channels, (int64_t)m->n_samples, m->sample_rate_hz)) !=
        CORE_OK)
        goto out;
    if (PQntuples(r) == 0) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist",
                          (long long)unit_id);
        goto out;
    }
    *id = srv_pg_int(r, 0, 0);
    for (size_t k = 0; rc == CORE_OK && k < m->n_channels; k++) {
        const api_channel *c = &m->channels[k];
        for (size_t i = 0; i < m->n_samples; i++)
            srv_meas_f32_put(blob + 4 * i, c->samples[i]);
        rc = srv_pg_q(s, NULL, err,
                      "INSERT INTO measurement_channels (measurement_id, idx, name, kind, data) "
                      "VALUES ($1, $2, $3, $4, $5)",
                      "iittb", *id, (int64_t)k, c->name, api_channel_kind_name(c->kind), blob,
                      m->n_samples * 4);
    }
    if (rc == CORE_OK)
        rc = srv_pg_commit(s, err);
out:
    PQclear(r);
    if (rc != CORE_OK)
        srv_pg_rollback(s);
    free(blob);
    api_free(meta);
    return rc;
}

/* Optional number column i as member key (absent when NULL). */
static int add_opt_num(cJSON *o, const char *key, const PGresult *r, int row, int i)
{
    return PQgetisnull(r, row, i) || cJSON_AddNumberToObject(o, key, srv_pg_dbl(r, row, i)) != NULL;
}

core_code srv_pg_meas_list(srv_store *s, int64_t unit_id, cJSON **out, core_err *err)
{
    PGresult *r = NULL;
    cJSON *arr = NULL;
    *out = NULL;
    core_code rc = srv_pg_unit_exists(s, unit_id, err);
    /* the summary numbers from the metadata JSON, as SQLite's json_extract gives them */
    if (rc != CORE_OK ||
        (rc = srv_pg_q(s, &r, err,
                       "SELECT id, title, time, created_at, n_channels, n_samples, "
                       "sample_rate_hz, (meta::jsonb ->> 'speed_rpm')::float8, (meta::jsonb ->> "
                       "'power_mw')::float8, (meta::jsonb ->> 'excitation')::float8 FROM "
                       "measurements WHERE unit_id = $1 ORDER BY id",
                       "i", unit_id)) != CORE_OK)
        return rc;
    if (!(arr = cJSON_CreateArray()))
        rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_meas_list", "out of memory");
    for (int i = 0; rc == CORE_OK && i < PQntuples(r); i++) {
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_meas_list", "out of memory");
            break;
        }
        if (!cJSON_AddNumberToObject(o, "id", (double)srv_pg_int(r, i, 0)) ||
            !cJSON_AddNumberToObject(o, "unit_id", (double)unit_id) ||
            !cJSON_AddStringToObject(o, "title", PQgetvalue(r, i, 1)) ||
            (!PQgetisnull(r, i, 2) && !cJSON_AddStringToObject(o, "time", PQgetvalue(r, i, 2))) ||
            !add_opt_num(o, "speed_rpm", r, i, 7) || !add_opt_num(o, "power_mw", r, i, 8) ||
            !add_opt_num(o, "excitation", r, i, 9) || !add_opt_num(o, "sample_rate_hz", r, i, 6) ||
            !cJSON_AddNumberToObject(o, "n_channels", (double)srv_pg_int(r, i, 4)) ||
            !cJSON_AddNumberToObject(o, "n_samples", (double)srv_pg_int(r, i, 5)) ||
            !cJSON_AddStringToObject(o, "created_at", PQgetvalue(r, i, 3)))
            rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_meas_list", "out of memory");
    }
    PQclear(r);
    if (rc == CORE_OK)
        *out = arr;
    else
        cJSON_Delete(arr);
    return rc;
}

/* The channel rows of record mid into m (made from its metadata). */
static core_code load_channels(srv_store *s, int64_t mid, api_measurement *m, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT idx, data FROM measurement_channels WHERE measurement_id = $1 "
                            "ORDER BY idx",
                            "i", mid);
    int rows = rc == CORE_OK ? PQntuples(r) : 0;
    for (int j = 0; rc == CORE_OK && j < rows; j++) {
        int64_t k = srv_pg_int(r, j, 0);
        size_t nb = 0;
        unsigned char *b = srv_pg_bytea(r, j, 1, &nb);
        if (k < 0 || (size_t)k >= m->n_channels || nb != 4 * m->n_samples || !b)
            rc = core_err_set(err, SRV_E_DB, "srv_db_meas_load",
                              "measurement %lld: channel %lld has %zu bytes, not %zu",
                              (long long)mid, (long long)k, nb, 4 * m->n_samples);
        for (size_t i = 0; rc == CORE_OK && i < m->n_samples; i++)
            m->channels[k].samples[i] = srv_meas_f32_get(b + 4 * i);
        free(b);
    }
    if (rc == CORE_OK && (size_t)rows != m->n_channels)
        rc = core_err_set(err, SRV_E_DB, "srv_db_meas_load",
                          "measurement %lld: %d of %zu channels stored", (long long)mid, rows,
                          m->n_channels);
    PQclear(r);
    return rc;
}

core_code srv_pg_meas_load(srv_store *s,
                           int64_t mid,
                           api_measurement **out,
                           int64_t *unit_id,
                           char *created_at,
                           core_err *err)
{
    PGresult *r = NULL;
    api_measurement *m = NULL;
    *out = NULL;
    core_code rc = srv_pg_q(
        s, &r, err, "SELECT unit_id, meta, created_at, n_channels FROM measurements WHERE id = $1",
        "i", mid);
    if (rc != CORE_OK)
        return rc;
    if (PQntuples(r) == 0) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "measurement %lld does not exist",
                          (long long)mid);
        goto out;
    }
    *unit_id = srv_pg_int(r, 0, 0);
    if (created_at)
        srv_pg_copy(r, 0, 2, created_at, 40);
    if (srv_pg_int(r, 0, 3) == 0) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "measurement %lld has no stored samples",
                          (long long)mid);
        goto out;
    }
    const char *meta = PQgetisnull(r, 0, 1) ? "" : PQgetvalue(r, 0, 1);
    if ((rc = api_measurement_from_meta(meta, strlen(meta), &m, err)) != CORE_OK) {
        if (rc != CORE_E_NOMEM)
            rc = core_err_set(err, SRV_E_DB, "srv_db_meas_load", "measurement %lld: %s",
                              (long long)mid, err->detail);
        goto out;
    }
    if ((rc = load_channels(s, mid, m, err)) != CORE_OK)
        goto out;
    *out = m;
    m = NULL;
out:
    PQclear(r);
    api_measurement_destroy(m);
    return rc;
}

core_code srv_pg_meas_delete(srv_store *s, int64_t mid, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(s, &r, err, "DELETE FROM measurements WHERE id = $1", "i", mid);
    if (rc == CORE_OK && srv_pg_changes(r) == 0)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "measurement %lld does not exist",
                          (long long)mid);
    PQclear(r);
    return rc;
}

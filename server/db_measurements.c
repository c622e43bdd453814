/* server/db_measurements.c — the measurement store (issue 7, migrations/0002):
 * measurements.meta holds the record's JSON without samples (api_measurement_meta_json),
 * measurement_channels one row per channel whose data BLOB is the samples as little-endian
 * float32, independent of the host's byte order. An insert is one transaction (STYLE D1). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/unit.h"
#include "server/db_int.h"
#include "server/log.h"
#include "server/measurements.h"
#include "server/store_int.h"

void srv_meas_f32_put(unsigned char *p, double v)
{
    float f = (float)v;
    uint32_t u;
    memcpy(&u, &f, 4);
    p[0] = (unsigned char)u;
    p[1] = (unsigned char)(u >> 8);
    p[2] = (unsigned char)(u >> 16);
    p[3] = (unsigned char)(u >> 24);
}

double srv_meas_f32_get(const unsigned char *p)
{
    uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    float f;
    memcpy(&f, &u, 4);
    return (double)f;
}

/* The channel rows of record id (inside the caller's transaction). */
static core_code insert_channels(
    sqlite3 *db, int64_t id, const api_measurement *m, unsigned char *blob, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc = srv_db_prep(db,
                               "INSERT INTO measurement_channels (measurement_id, idx, name, kind, "
                               "data) VALUES (?1, ?2, ?3, ?4, ?5)",
                               &st, err);
    for (size_t k = 0; rc == CORE_OK && k < m->n_channels; k++) {
        const api_channel *c = &m->channels[k];
        for (size_t i = 0; i < m->n_samples; i++)
            srv_meas_f32_put(blob + 4 * i, c->samples[i]);
        sqlite3_reset(st);
        if (sqlite3_bind_int64(st, 1, id) || sqlite3_bind_int64(st, 2, (sqlite3_int64)k) ||
            srv_db_bind_text(st, 3, c->name) ||
            srv_db_bind_text(st, 4, api_channel_kind_name(c->kind)) ||
            sqlite3_bind_blob(st, 5, blob, (int)(m->n_samples * 4), SQLITE_STATIC))
            rc = srv_db_fail(db, err, "sqlite3_bind");
        else
            rc = srv_db_step_done(db, st, err);
    }
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_meas_insert(sqlite3 *db,
                             int64_t unit_id,
                             const api_measurement *m,
                             int64_t *id,
                             char *created_at,
                             core_err *err)
{
    char *meta = NULL;
    unsigned char *blob = NULL;
    core_code rc = api_measurement_meta_json(m, &meta, err);
    if (rc != CORE_OK)
        return rc;
    if (!(blob = malloc(m->n_samples * 4 + 1))) {
        api_free(meta);
        return core_err_set(err, CORE_E_NOMEM, "srv_db_meas_insert", "out of memory");
    }
    srv_log_now_rfc3339(created_at, 40);
    if ((rc = srv_db_begin(db, err)) != CORE_OK)
        goto out;
    if ((rc = srv_db_insert_for_unit(
             db, unit_id, id, err,
             "INSERT INTO measurements (unit_id, title, time, meta, created_at, n_channels, "
             "n_samples, sample_rate_hz) SELECT ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8 FROM units WHERE "
             "id = ?1",
             "ittttiid", unit_id, m->title, m->time[0] ? m->time : NULL, meta, created_at,
             (int64_t)m->n_channels, (int64_t)m->n_samples, m->sample_rate_hz)) != CORE_OK ||
        (rc = insert_channels(db, *id, m, blob, err)) != CORE_OK)
        goto out;
    rc = srv_db_commit(db, err);
out:
    if (rc != CORE_OK)
        srv_db_rollback(db);
    free(blob);
    api_free(meta);
    return rc;
}

static core_code unit_exists(sqlite3 *db, int64_t unit_id, core_err *err)
{
    sqlite3_stmt *st = NULL;
    int found = 0;
    core_code rc =
        srv_db_prep_bound(db, &st, err, "SELECT 1 FROM units WHERE id = ?1", "i", unit_id);
    if (rc == CORE_OK && (rc = srv_db_step_row(db, st, &found, err)) == CORE_OK && !found)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist",
                          (long long)unit_id);
    sqlite3_finalize(st);
    return rc;
}

/* Optional number column i as member key (absent when NULL). */
static int add_opt_num(cJSON *o, const char *key, sqlite3_stmt *st, int i)
{
    return sqlite3_column_type(st, i) == SQLITE_NULL ||
           cJSON_AddNumberToObject(o, key, sqlite3_column_double(st, i)) != NULL;
}

core_code srv_db_meas_list(sqlite3 *db, int64_t unit_id, cJSON **out, core_err *err)
{
    sqlite3_stmt *st = NULL;
    cJSON *arr = NULL;
    int s = SQLITE_ERROR;
    *out = NULL;
    core_code rc = unit_exists(db, unit_id, err);
    if (rc != CORE_OK ||
        (rc = srv_db_prep_bound(db, &st, err,
                                "SELECT id, title, time, created_at, n_channels, n_samples, "
                                "sample_rate_hz, json_extract(meta, '$.speed_rpm'), "
                                "json_extract(meta, '$.power_mw'), json_extract(meta, "
                                "'$.excitation') FROM measurements WHERE unit_id = ?1 ORDER BY id",
                                "i", unit_id)) != CORE_OK)
        return rc;
    if (!(arr = cJSON_CreateArray())) {
        rc = core_err_set(err, CORE_E_NOMEM, "srv_db_meas_list", "out of memory");
        goto out;
    }
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        cJSON *o = cJSON_CreateObject();
        const char *time = (const char *)sqlite3_column_text(st, 2);
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = core_err_set(err, CORE_E_NOMEM, "srv_db_meas_list", "out of memory");
            goto out;
        }
        if (!cJSON_AddNumberToObject(o, "id", (double)sqlite3_column_int64(st, 0)) ||
            !cJSON_AddNumberToObject(o, "unit_id", (double)unit_id) ||
            !cJSON_AddStringToObject(o, "title", (const char *)sqlite3_column_text(st, 1)) ||
            (time && !cJSON_AddStringToObject(o, "time", time)) ||
            !add_opt_num(o, "speed_rpm", st, 7) || !add_opt_num(o, "power_mw", st, 8) ||
            !add_opt_num(o, "excitation", st, 9) || !add_opt_num(o, "sample_rate_hz", st, 6) ||
            !cJSON_AddNumberToObject(o, "n_channels", (double)sqlite3_column_int64(st, 4)) ||
            !cJSON_AddNumberToObject(o, "n_samples", (double)sqlite3_column_int64(st, 5)) ||
            !cJSON_AddStringToObject(o, "created_at", (const char *)sqlite3_column_text(st, 3))) {
            rc = core_err_set(err, CORE_E_NOMEM, "srv_db_meas_list", "out of memory");
            goto out;
        }
    }
    if (s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
out:
    sqlite3_finalize(st);
    if (rc == CORE_OK)
        *out = arr;
    else
        cJSON_Delete(arr);
    return rc;
}

/* The channel BLOBs of record mid into m (made from its metadata). */
static core_code load_channels(sqlite3 *db, int64_t mid, api_measurement *m, core_err *err)
{
    sqlite3_stmt *st = NULL;
    size_t got = 0;
    int s = SQLITE_ERROR;
    core_code rc = srv_db_prep_bound(db, &st, err,
                                     "SELECT idx, data FROM measurement_channels WHERE "
                                     "measurement_id = ?1 ORDER BY idx",
                                     "i", mid);
    if (rc != CORE_OK)
        return rc;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        sqlite3_int64 k = sqlite3_column_int64(st, 0);
        const unsigned char *b = sqlite3_column_blob(st, 1);
        size_t nb = (size_t)sqlite3_column_bytes(st, 1);
        if (k < 0 || (size_t)k >= m->n_channels || nb != 4 * m->n_samples || !b) {
            rc = core_err_set(err, SRV_E_DB, "srv_db_meas_load",
                              "measurement %lld: channel %lld has %zu bytes, not %zu",
                              (long long)mid, (long long)k, nb, 4 * m->n_samples);
            goto out;
        }
        for (size_t i = 0; i < m->n_samples; i++)
            m->channels[k].samples[i] = srv_meas_f32_get(b + 4 * i);
        got++;
    }
    if (s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
    else if (got != m->n_channels)
        rc = core_err_set(err, SRV_E_DB, "srv_db_meas_load",
                          "measurement %lld: %zu of %zu channels stored", (long long)mid, got,
                          m->n_channels);
out:
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_meas_load(sqlite3 *db,
                           int64_t mid,
                           api_measurement **out,
                           int64_t *unit_id,
                           char *created_at,
                           core_err *err)
{
    sqlite3_stmt *st = NULL;
    api_measurement *m = NULL;
    int found = 0;
    *out = NULL;
    core_code rc = srv_db_prep_bound(
        db, &st, err,
        "SELECT unit_id, meta, created_at, n_channels FROM measurements WHERE id = ?1", "i", mid);
    if (rc != CORE_OK || (rc = srv_db_step_row(db, st, &found, err)) != CORE_OK)
        goto out;
    if (!found) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "measurement %lld does not exist",
                          (long long)mid);
        goto out;
    }
    *unit_id = sqlite3_column_int64(st, 0);
    if (created_at)
        srv_db_copy_col(st, 2, created_at, 40);
    if (sqlite3_column_int64(st, 3) == 0) {
        /* a record of the pre-0002 route: metadata only, no samples */
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "measurement %lld has no stored samples",
                          (long long)mid);
        goto out;
    }
    const char *meta = (const char *)sqlite3_column_text(st, 1);
    if ((rc = api_measurement_from_meta(meta ? meta : "", meta ? strlen(meta) : 0, &m, err)) !=
        CORE_OK) {
        if (rc != CORE_E_NOMEM)
            rc = core_err_set(err, SRV_E_DB, "srv_db_meas_load", "measurement %lld: %s",
                              (long long)mid, err->detail);
        goto out;
    }
    if ((rc = load_channels(db, mid, m, err)) != CORE_OK)
        goto out;
    *out = m;
    m = NULL;
out:
    sqlite3_finalize(st);
    api_measurement_destroy(m);
    return rc;
}

core_code srv_db_meas_delete(sqlite3 *db, int64_t mid, core_err *err)
{
    int changes = 0;
    core_code rc =
        srv_db_exec_bound(db, &changes, err, "DELETE FROM measurements WHERE id = ?1", "i", mid);
    if (rc == CORE_OK && changes == 0)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "measurement %lld does not exist",
                          (long long)mid);
    return rc;
}

/* server/jobs.c — making and destroying the api_job of a request (server/measurements.h):
 * the stored records a request names (measurement_id, reference_measurement_id,
 * measurement_ids) loaded from the store, and the creation and destruction of the analyses
 * api_job_type_serialized names (a spectrum job's FFTW plan) under ctx->fft_mu. Used by the
 * analyses handler (validation only) and the worker (the job it runs). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "core/mem.h"
#include "server/measurements.h"
#include "server/store.h"

/* ---- jobs on stored records --------------------------------------------------------------- */

/* Load the record named by member key of the request, if any, into *out. */
static core_code resolve(srv_store *db,
                         const cJSON *req,
                         const char *key,
                         int64_t unit_id,
                         api_measurement **out,
                         api_report *rep)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(req, key);
    char ptr[64];
    core_err e;
    core_err_clear(&e);
    snprintf(ptr, sizeof ptr, "/%s", key);
    if (!cJSON_IsNumber(v) || !(v->valuedouble >= 1) || v->valuedouble > 9e15 ||
        v->valuedouble != floor(v->valuedouble))
        return CORE_OK; /* absent or malformed: api reports it */
    int64_t mid = (int64_t)v->valuedouble, owner = 0;
    core_code rc = srv_store_meas_load(db, mid, out, &owner, NULL, &e);
    if (rc == SRV_E_NOT_FOUND || (rc == CORE_OK && owner != unit_id)) {
        api_measurement_destroy(*out);
        *out = NULL;
        return api_report_add(rep, API_E_SCHEMA, ptr, "unit %lld has no stored measurement %lld",
                              (long long)unit_id, (long long)mid);
    }
    if (rc != CORE_OK)
        return api_report_add_err(rep, &e);
    return CORE_OK;
}

/* The records of "measurement_ids" (pull_separation) into hold->set. An array of the wrong
 * size is left to api, which reports it; a malformed or foreign id is reported here. */
static void
resolve_set(srv_store *db, const cJSON *req, int64_t unit_id, srv_meas_hold *hold, api_report *rep)
{
    const cJSON *ids = cJSON_GetObjectItemCaseSensitive(req, "measurement_ids"), *v;
    int n = cJSON_IsArray(ids) ? cJSON_GetArraySize(ids) : 0;
    if (n < 2 || n > 64)
        return;
    hold->set = core_calloc((size_t)n, sizeof *hold->set);
    if (!hold->set) {
        api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        return;
    }
    hold->n_set = (size_t)n;
    int i = 0;
    cJSON_ArrayForEach(v, ids)
    {
        char ptr[64];
        snprintf(ptr, sizeof ptr, "/measurement_ids/%d", i);
        if (!cJSON_IsNumber(v) || !(v->valuedouble >= 1) || v->valuedouble > 9e15 ||
            v->valuedouble != floor(v->valuedouble)) {
            api_report_add(rep, API_E_SCHEMA, ptr, "must be a measurement id (a positive integer)");
        } else {
            /* resolve() reads a member: wrap the id in a one-member object */
            cJSON *one = cJSON_CreateObject();
            if (!one || !cJSON_AddNumberToObject(one, "id", v->valuedouble))
                api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
            else if (resolve(db, one, "id", unit_id, &hold->set[i], rep) != CORE_OK && rep->n &&
                     strcmp(rep->errors[rep->n - 1].where, "/id") == 0)
                snprintf(rep->errors[rep->n - 1].where, sizeof rep->errors[0].where, "%s", ptr);
            cJSON_Delete(one);
        }
        i++;
    }
}

core_code srv_job_create(srv_ctx *ctx,
                         srv_store *db,
                         int64_t unit_id,
                         int64_t job_id,
                         const char *unit_json,
                         size_t unit_len,
                         const char *request_json,
                         size_t request_len,
                         api_job **out,
                         srv_meas_hold *hold,
                         api_report *rep,
                         int *unit_failed)
{
    const int check = unit_id != 0; /* decided before unit_id is looked up for the worker */
    hold->meas = hold->ref = NULL;
    hold->set = NULL;
    hold->n_set = 0;
    *out = NULL;
    cJSON *req = cJSON_ParseWithLengthOpts(request_json, request_len, NULL, 0);
    const cJSON *type = cJSON_GetObjectItemCaseSensitive(req, "type");
    /* only some analyses hold a process-wide resource (a spectrum job's FFTW plan,
     * core/spectrum.h): api/job.h names them; other jobs are made without the lock */
    int fft = api_job_type_serialized(cJSON_IsString(type) ? type->valuestring : NULL);
    if (cJSON_IsObject(req) && (cJSON_HasObjectItem(req, "measurement_id") ||
                                cJSON_HasObjectItem(req, "reference_measurement_id") ||
                                cJSON_HasObjectItem(req, "measurement_ids"))) {
        core_err e;
        core_err_clear(&e);
        if (unit_id == 0) {
            srv_job_row row;
            if (srv_store_job_get(db, job_id, &row, &e) != CORE_OK) {
                cJSON_Delete(req);
                api_report_init(rep);
                return api_report_add_err(rep, &e);
            }
            unit_id = row.unit_id;
            srv_job_row_fini(&row);
        }
        api_report_init(rep);
        resolve(db, req, "measurement_id", unit_id, &hold->meas, rep);
        resolve(db, req, "reference_measurement_id", unit_id, &hold->ref, rep);
        resolve_set(db, req, unit_id, hold, rep);
        if (rep->n) {
            cJSON_Delete(req);
            srv_job_destroy(ctx, NULL, hold);
            return rep->code;
        }
    }
    cJSON_Delete(req);
    /* The analyses handler (unit_id given) only validates — api_job_check_with_data computes
     * nothing and plans no FFT (STYLE T3); the worker (job_id given) makes the job it runs.
     * FFTW planning happens in the creation of a spectrum job: one thread at a time. */
    core_code rc;
    if (hold->set) {
        /* pull_separation over stored records (no FFTW plan) */
        rc = api_job_create_with_set(unit_json, unit_len, request_json, request_len,
                                     (const api_measurement *const *)hold->set, hold->n_set,
                                     hold->ref, check, out, rep, unit_failed);
    } else if (check) {
        rc = api_job_check_with_data(unit_json, unit_len, request_json, request_len, hold->meas,
                                     hold->ref, out, rep, unit_failed);
    } else {
        if (fft)
            pthread_mutex_lock(&ctx->fft_mu);
        rc = api_job_create_with_data(unit_json, unit_len, request_json, request_len, hold->meas,
                                      hold->ref, out, rep, unit_failed);
        if (fft)
            pthread_mutex_unlock(&ctx->fft_mu);
    }
    if (rc != CORE_OK)
        srv_job_destroy(ctx, NULL, hold);
    return rc;
}

void srv_job_destroy(srv_ctx *ctx, api_job *job, srv_meas_hold *hold)
{
    if (job && api_job_type_serialized(api_job_type(job))) {
        /* frees the FFTW plan (core/spectrum.h) */
        pthread_mutex_lock(&ctx->fft_mu);
        api_job_destroy(job);
        pthread_mutex_unlock(&ctx->fft_mu);
    } else {
        api_job_destroy(job);
    }
    if (hold) {
        api_measurement_destroy(hold->meas);
        api_measurement_destroy(hold->ref);
        hold->meas = hold->ref = NULL;
        for (size_t i = 0; i < hold->n_set; i++)
            api_measurement_destroy(hold->set[i]);
        core_free(hold->set);
        hold->set = NULL;
        hold->n_set = 0;
    }
}

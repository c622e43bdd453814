/* api/analysis/calibration/calib_request.c — requests of model_comparison, calibrate and
 * pull_separation (api/analysis/calibration/calib_int.h). Members: common:      "type",
 * "measurement_id" | "measurement", "reference_measurement_id" | "reference" (standstill record for
 * the pre-load), "lowpass_hz" (passed to bearing_load; default its 30 Hz) calibrate:   "parameters"
 * (non-empty subset of "stator_eccentricity", "unbalance", "bearing_stiffness_scale"), "body"
 * (rigid body of the unbalance; required with "unbalance"), "bearings" (bearings whose k is scaled;
 * default all), "max_iter" (50), "tol" (1e-10, relative step and residual change) pull_separation:
 * "measurement_ids" [ids] | "measurements" [records] (>= 2, each with "excitation"), "quantity"
 * ("1x" default: the 1x orbit's major semi-axis; "static": the static load magnitude), reference as
 * above. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/calibration/calib_int.h"
#include "api/bearing_int.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/record_int.h"
#include "core/mem.h"

static const char *const type_names[] = {"model_comparison", "calibrate", "pull_separation"};

const char *api_calib_type_name(api_calib_type t)
{
    return (unsigned)t < 3 ? type_names[t] : "";
}

int api_calib_request_type(const cJSON *root)
{
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(root, "type");
    int r = -1;
    for (int i = 0; cJSON_IsString(t) && i < 3; i++)
        if (strcmp(t->valuestring, type_names[i]) == 0)
            r = i;
    return r;
}

void api_calib_request_destroy(api_calib_request *r)
{
    if (!r)
        return;
    api_measurement_destroy(r->own_meas);
    api_measurement_destroy(r->own_ref);
    for (size_t i = 0; r->own_set && i < r->n_set; i++)
        api_measurement_destroy(r->own_set[i]);
    core_free(r->own_set);
    core_free(r->set);
    core_free(r->excitation);
    core_free(r);
}

/* One record: inline (parsed, owned) or by id (the caller's). */
static void record(const cJSON *root,
                   const char *inline_key,
                   const char *id_key,
                   int required,
                   const core_unit *u,
                   const api_measurement *given,
                   api_measurement **own,
                   const api_measurement **use,
                   api_report *rep)
{
    const cJSON *in = cJSON_GetObjectItemCaseSensitive(root, inline_key);
    const cJSON *id = cJSON_GetObjectItemCaseSensitive(root, id_key);
    char p[API_PTR_MAX];
    snprintf(p, sizeof p, "/%s", inline_key);
    if (in && id) {
        api_report_add(rep, API_E_SCHEMA, p, "give either %s or %s, not both", id_key, inline_key);
        return;
    }
    if (in) {
        if (api_meas_parse_item(in, p, u, 1, own, rep) == CORE_OK)
            *use = *own;
        return;
    }
    snprintf(p, sizeof p, "/%s", id_key);
    if (id) {
        if (!cJSON_IsNumber(id) || !(id->valuedouble >= 1) ||
            id->valuedouble != floor(id->valuedouble))
            api_report_add(rep, API_E_SCHEMA, p, "must be a measurement id (a positive integer)");
        else if (!given)
            api_report_add(rep, API_E_SCHEMA, p,
                           "stored measurements are resolved by the server; give the record "
                           "inline as \"%s\" here",
                           inline_key);
        else
            *use = given;
        return;
    }
    if (required)
        api_report_add(rep, API_E_SCHEMA, "", "\"%s\" is required (or \"%s\")", inline_key, id_key);
}

static size_t bearing_index(const core_unit *u, const char *name)
{
    for (size_t b = 0; b < u->n_bearings; b++)
        if (strcmp(u->bearings[b].name, name) == 0)
            return b;
    return (size_t)-1;
}

static void
parse_calibrate(const cJSON *root, const api_unit *unit, api_calib_request *r, api_report *rep)
{
    const core_unit *u = api_unit_core(unit);
    const cJSON *ps = cJSON_GetObjectItemCaseSensitive(root, "parameters");
    if (!cJSON_IsArray(ps) || cJSON_GetArraySize(ps) == 0) {
        api_report_add(rep, API_E_SCHEMA, "/parameters",
                       "is required: a non-empty array of \"stator_eccentricity\", "
                       "\"unbalance\", \"bearing_stiffness_scale\"");
        return;
    }
    int i = 0;
    const cJSON *it;
    cJSON_ArrayForEach(it, ps)
    {
        char p[API_PTR_MAX];
        snprintf(p, sizeof p, "/parameters/%d", i++);
        unsigned bit = 0;
        if (cJSON_IsString(it) && strcmp(it->valuestring, "stator_eccentricity") == 0)
            bit = API_CALIB_P_STATOR_ECC;
        else if (cJSON_IsString(it) && strcmp(it->valuestring, "unbalance") == 0)
            bit = API_CALIB_P_UNBALANCE;
        else if (cJSON_IsString(it) && strcmp(it->valuestring, "bearing_stiffness_scale") == 0)
            bit = API_CALIB_P_STIFFNESS;
        if (!bit)
            api_report_add(rep, API_E_SCHEMA, p,
                           "must be \"stator_eccentricity\", \"unbalance\" or "
                           "\"bearing_stiffness_scale\"");
        else if (r->mask & bit)
            api_report_add(rep, API_E_SCHEMA, p, "is given twice");
        r->mask |= bit;
    }
    if ((r->mask & API_CALIB_P_STATOR_ECC) && !u->has_generator)
        api_report_add(rep, API_E_SCHEMA, "/parameters",
                       "stator_eccentricity needs a unit with a generator");
    const cJSON *body = cJSON_GetObjectItemCaseSensitive(root, "body");
    if (r->mask & API_CALIB_P_UNBALANCE) {
        if (!cJSON_IsString(body)) {
            api_report_add(rep, API_E_SCHEMA, "/body",
                           "is required with \"unbalance\": the name of a rigid body");
        } else {
            snprintf(r->body, sizeof r->body, "%s", body->valuestring);
            r->body_index = (size_t)-1;
            for (size_t j = 0; j < u->n_bodies; j++)
                if (strcmp(u->bodies[j].name, body->valuestring) == 0)
                    r->body_index = j;
            if (r->body_index == (size_t)-1)
                api_report_add(rep, API_E_SCHEMA, "/body", "no rigid body '%.60s' in the unit",
                               body->valuestring);
        }
    } else if (body) {
        api_report_add(rep, API_E_SCHEMA, "/body", "is only used with \"unbalance\"");
    }
    r->scaled = u->n_bearings >= 32 ? 0xffffffffu : (1u << u->n_bearings) - 1u;
    const cJSON *bs = cJSON_GetObjectItemCaseSensitive(root, "bearings");
    if (bs) {
        if (!(r->mask & API_CALIB_P_STIFFNESS))
            api_report_add(rep, API_E_SCHEMA, "/bearings",
                           "is only used with \"bearing_stiffness_scale\"");
        else if (!cJSON_IsArray(bs) || cJSON_GetArraySize(bs) == 0)
            api_report_add(rep, API_E_SCHEMA, "/bearings", "must be a non-empty array of names");
        else {
            r->scaled = 0;
            i = 0;
            cJSON_ArrayForEach(it, bs)
            {
                char p[API_PTR_MAX];
                snprintf(p, sizeof p, "/bearings/%d", i++);
                size_t b = cJSON_IsString(it) ? bearing_index(u, it->valuestring) : (size_t)-1;
                if (b == (size_t)-1 || b >= 32)
                    api_report_add(rep, API_E_SCHEMA, p, "must name a bearing of the unit");
                else
                    r->scaled |= 1u << b;
            }
        }
    }
    if (r->mask & API_CALIB_P_STIFFNESS)
        for (size_t b = 0; b < u->n_bearings; b++)
            if (((r->scaled >> b) & 1u) && u->bearings[b].geometry &&
                !api_unit_bearing_typed(unit, b))
                api_report_add(rep, API_E_SCHEMA, "/bearings",
                               "bearing '%.60s' has a geometry and no typed coefficients: only "
                               "typed coefficients can be scaled (give k beside the geometry)",
                               u->bearings[b].name);
    const cJSON *mi = cJSON_GetObjectItemCaseSensitive(root, "max_iter");
    r->max_iter = 50;
    if (mi) {
        if (!cJSON_IsNumber(mi) || mi->valuedouble != floor(mi->valuedouble) ||
            !(mi->valuedouble >= 1 && mi->valuedouble <= 1000))
            api_report_add(rep, API_E_SCHEMA, "/max_iter", "must be an integer in [1, 1000]");
        else
            r->max_iter = (int)mi->valuedouble;
    }
    const cJSON *tol = cJSON_GetObjectItemCaseSensitive(root, "tol");
    r->tol = 1e-10;
    if (tol) {
        if (!cJSON_IsNumber(tol) || !(tol->valuedouble > 0 && tol->valuedouble < 1))
            api_report_add(rep, API_E_SCHEMA, "/tol", "must be a number in (0, 1)");
        else
            r->tol = tol->valuedouble;
    }
}

static void parse_pull(const cJSON *root,
                       const core_unit *u,
                       const api_measurement *const *set,
                       size_t n_set,
                       api_calib_request *r,
                       api_report *rep)
{
    const cJSON *ms = cJSON_GetObjectItemCaseSensitive(root, "measurements");
    const cJSON *ids = cJSON_GetObjectItemCaseSensitive(root, "measurement_ids");
    if (ms && ids) {
        api_report_add(rep, API_E_SCHEMA, "/measurements",
                       "give either measurement_ids or measurements, not both");
        return;
    }
    const cJSON *arr = ms ? ms : ids;
    const char *key = ms ? "measurements" : "measurement_ids";
    if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) < 2 || cJSON_GetArraySize(arr) > 64) {
        api_report_add(rep, API_E_SCHEMA, ms ? "/measurements" : "/measurement_ids",
                       "is required: an array of 2 to 64 records (or ids) at different "
                       "excitation");
        return;
    }
    size_t n = (size_t)cJSON_GetArraySize(arr);
    if (ids && n_set != n) {
        if (n_set == 0)
            api_report_add(rep, API_E_SCHEMA, "/measurement_ids",
                           "stored measurements are resolved by the server; give the records "
                           "inline as \"measurements\" here");
        else
            api_report_add(rep, CORE_E_INTERNAL, "/measurement_ids",
                           "%zu records resolved for %zu ids", n_set, n);
        return;
    }
    r->own_set = core_calloc(n, sizeof *r->own_set);
    r->set = core_calloc(n, sizeof *r->set);
    r->excitation = core_calloc(n, sizeof *r->excitation);
    if (!r->own_set || !r->set || !r->excitation) {
        api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        return;
    }
    r->n_set = n;
    size_t i = 0;
    const cJSON *it;
    cJSON_ArrayForEach(it, arr)
    {
        char p[API_PTR_MAX];
        snprintf(p, sizeof p, "/%s/%zu", key, i);
        if (ms) {
            if (api_meas_parse_item(it, p, u, 1, &r->own_set[i], rep) == CORE_OK)
                r->set[i] = r->own_set[i];
        } else if (!cJSON_IsNumber(it) || !(it->valuedouble >= 1) ||
                   it->valuedouble != floor(it->valuedouble)) {
            api_report_add(rep, API_E_SCHEMA, p, "must be a measurement id (a positive integer)");
        } else {
            r->set[i] = set[i];
        }
        if (r->set[i]) {
            r->excitation[i] = r->set[i]->excitation;
            if (!isfinite(r->excitation[i]))
                api_report_add(rep, API_E_SCHEMA, p,
                               "the record has no \"excitation\": pull separation regresses "
                               "against it");
        }
        i++;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (i = 0; i < n; i++)
        if (isfinite(r->excitation[i])) {
            lo = fmin(lo, r->excitation[i]);
            hi = fmax(hi, r->excitation[i]);
        }
    if (!rep->n && !(hi > lo))
        api_report_add(rep, API_E_SCHEMA, ms ? "/measurements" : "/measurement_ids",
                       "the records need at least two different excitation levels");
    snprintf(r->quantity, sizeof r->quantity, "1x");
    const cJSON *q = cJSON_GetObjectItemCaseSensitive(root, "quantity");
    if (q) {
        if (!cJSON_IsString(q) ||
            (strcmp(q->valuestring, "1x") != 0 && strcmp(q->valuestring, "static") != 0))
            api_report_add(rep, API_E_SCHEMA, "/quantity", "must be \"1x\" or \"static\"");
        else
            snprintf(r->quantity, sizeof r->quantity, "%s", q->valuestring);
    }
}

static const char *const members[3][12] = {
    {"type", "measurement_id", "measurement", "reference_measurement_id", "reference", "lowpass_hz",
     NULL},
    {"type", "measurement_id", "measurement", "reference_measurement_id", "reference", "lowpass_hz",
     "parameters", "body", "bearings", "max_iter", "tol", NULL},
    {"type", "measurement_ids", "measurements", "reference_measurement_id", "reference",
     "lowpass_hz", "quantity", NULL}};

core_code api_calib_request_parse(const cJSON *root,
                                  const api_unit *unit,
                                  const api_measurement *meas,
                                  const api_measurement *ref,
                                  const api_measurement *const *set,
                                  size_t n_set,
                                  api_calib_request **out,
                                  api_report *rep)
{
    *out = NULL;
    const core_unit *u = api_unit_core(unit);
    if (!cJSON_IsObject(root))
        return api_report_add(rep, API_E_SYNTAX, "", "the request is not a JSON object");
    api_calib_request *r = core_calloc(1, sizeof *r);
    if (!r)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    int t = api_calib_request_type(root);
    r->type = (api_calib_type)(t < 0 ? 0 : t);
    /* model_comparison and calibrate read one record, pull_separation a series; calibrate has
     * its parameters to fit, pull_separation its quantity and records */
    static const int series[] = {0, 0, 1};
    r->series = series[r->type];
    const cJSON *it;
    cJSON_ArrayForEach(it, root)
    {
        int ok = 0;
        for (size_t k = 0; members[r->type][k]; k++)
            ok |= strcmp(it->string, members[r->type][k]) == 0;
        if (!ok) {
            char p[API_PTR_MAX];
            api_ptr_key(p, "", it->string);
            api_report_add(rep, API_E_SCHEMA, p, "unknown member of a %s request",
                           type_names[r->type]);
        }
    }
    if (!r->series)
        record(root, "measurement", "measurement_id", 1, u, meas, &r->own_meas, &r->meas, rep);
    record(root, "reference", "reference_measurement_id", 0, u, ref, &r->own_ref, &r->ref, rep);
    r->lowpass_hz = -1;
    const cJSON *lp = cJSON_GetObjectItemCaseSensitive(root, "lowpass_hz");
    if (lp) {
        if (!cJSON_IsNumber(lp) || !(lp->valuedouble >= 0))
            api_report_add(rep, API_E_SCHEMA, "/lowpass_hz", "must be a number >= 0 (Hz)");
        else
            r->lowpass_hz = lp->valuedouble;
    }
    if (r->type == API_CALIB_CALIBRATE) /* its own members: the parameters to fit */
        parse_calibrate(root, unit, r, rep);
    if (r->series)
        parse_pull(root, u, set, n_set, r, rep);
    else
        for (size_t b = 0; b < u->n_bearings; b++)
            if (u->bearings[b].geometry && !api_unit_bearing_typed(unit, b)) {
                /* the comparison runs on the typed coefficients (a geometry beside them is
                 * not solved here): a geometry alone leaves nothing to compare with */
                api_report_add(rep, API_E_SCHEMA, "",
                               "bearing '%.60s' has a geometry and no typed coefficients: %s "
                               "uses typed bearing coefficients (give k or speed_table beside "
                               "the geometry)",
                               u->bearings[b].name, type_names[r->type]);
                break;
            }
    if (rep->n) {
        api_calib_request_destroy(r);
        return rep->code;
    }
    *out = r;
    return CORE_OK;
}

/* api/analysis/sweep/sweep_request.c — the members of a `sweep` request
 * (api/analysis/sweep/sweep_int.h lists them). Errors are reported by JSON Pointer into the
 * request; whether a parameter's pointer addresses a number of the unit is
 * api/analysis/sweep/sweep_job.c's check (it needs the unit document). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis/sweep/sweep_int.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/units.h"
#include "core/mem.h"

void api_sweep_request_destroy(struct api_sweep_request *r)
{
    if (!r)
        return;
    for (size_t i = 0; i < API_SWEEP_MAX_PARAMS; i++)
        core_free(r->p[i].values);
    core_free(r);
}

/* Pointer i of p (checked to be a pointer; where it points is api/analysis/sweep/sweep_job.c's
 * check). */
static void set_pointer(
    api_sweep_param *p, size_t i, const char *s, const char *ptr, const char *key, api_report *rep)
{
    if (s[0] != '/' || !api_utf8_valid(s)) {
        api_json_error(rep, ptr, key,
                       "must be a JSON Pointer into the unit starting with '/' (RFC 6901)");
        return;
    }
    snprintf(p->pointer[i], sizeof p->pointer[i], "%s", s);
    if (i + 1 > p->n_ptr)
        p->n_ptr = i + 1;
}
/* The grid values as the result will state them (api_json_printed): each point is computed at
 * the value the result reports for it, so a reader recomputing one point gets the same numbers.
 * Returns 0, or -1 when out of memory. */
static int as_stated(api_sweep_param *p)
{
    for (size_t i = 0; i < p->n; i++) {
        double v = api_json_printed(p->values[i]);
        if (isnan(v) && !isnan(p->values[i]))
            return -1;
        p->values[i] = v;
    }
    return 0;
}

/* One parameter at pointer ptr: {pointer, from, to, steps} or {pointer, values}. Returns 0,
 * or -1 when out of memory. */
static int parse_param(const cJSON *obj, const char *ptr, api_sweep_param *p, api_report *rep)
{
    static const char *const allowed[] = {"pointer", "pointers", "from", "to", "steps", "values"};
    if (!cJSON_IsObject(obj)) {
        api_json_error(rep, ptr, NULL,
                       "must be an object {\"pointer\", \"from\", \"to\", \"steps\"} or "
                       "{\"pointer\", \"values\"}");
        return 0;
    }
    api_json_check_members(obj, ptr, allowed, 6, rep);
    const cJSON *one = cJSON_GetObjectItemCaseSensitive(obj, "pointer");
    const cJSON *many = cJSON_GetObjectItemCaseSensitive(obj, "pointers");
    if ((one != NULL) == (many != NULL)) {
        api_json_error(rep, ptr, NULL, "must give exactly one of \"pointer\" and \"pointers\"");
    } else if (one) {
        const char *pointer = NULL;
        if (api_json_get_string(obj, ptr, "pointer", API_REQUIRED, API_PTR_MAX - 1, &pointer,
                                rep) == API_GOT_OK)
            set_pointer(p, 0, pointer, ptr, "pointer", rep);
    } else {
        const cJSON *arr = NULL;
        size_t n = 0;
        p->list = 1;
        if (api_json_get_array(obj, ptr, "pointers", API_REQUIRED, API_SWEEP_MAX_LINKED, &arr, &n,
                               rep) == API_GOT_OK) {
            if (n == 0)
                api_json_error(rep, ptr, "pointers", "must have at least one pointer");
            char pp[API_PTR_MAX];
            api_ptr_key(pp, ptr, "pointers");
            size_t i = 0;
            for (const cJSON *e = arr->child; e; e = e->next, i++) {
                char ep[API_PTR_MAX];
                api_ptr_index(ep, pp, i);
                if (!cJSON_IsString(e) || !e->valuestring ||
                    strlen(e->valuestring) >= API_PTR_MAX) {
                    api_json_error(rep, ep, NULL,
                                   "must be a JSON Pointer string of at most %d bytes",
                                   API_PTR_MAX - 1);
                    continue;
                }
                set_pointer(p, i, e->valuestring, ep, NULL, rep);
            }
        }
    }
    const cJSON *vals = cJSON_GetObjectItemCaseSensitive(obj, "values");
    int has_range = cJSON_GetObjectItemCaseSensitive(obj, "from") ||
                    cJSON_GetObjectItemCaseSensitive(obj, "to") ||
                    cJSON_GetObjectItemCaseSensitive(obj, "steps");
    if ((vals != NULL) == (has_range != 0)) {
        api_json_error(rep, ptr, NULL,
                       "must give either \"values\" or the range \"from\", \"to\", \"steps\"");
        return 0;
    }
    if (vals) {
        const cJSON *arr = NULL;
        size_t n = 0;
        if (api_json_get_array(obj, ptr, "values", API_REQUIRED, API_SWEEP_MAX_VALUES, &arr, &n,
                               rep) != API_GOT_OK)
            return 0;
        if (n == 0) {
            api_json_error(rep, ptr, "values", "must have at least one value");
            return 0;
        }
        p->values = core_malloc(n * sizeof *p->values);
        if (!p->values)
            return -1;
        char vp[API_PTR_MAX];
        api_ptr_key(vp, ptr, "values");
        size_t i = 0;
        for (const cJSON *e = arr->child; e; e = e->next, i++) {
            char ep[API_PTR_MAX];
            api_ptr_index(ep, vp, i);
            api_json_number_value(e, ep, API_ANY, &p->values[i], rep);
        }
        p->n = n;
        return as_stated(p);
    }
    double from = 0, to = 0;
    long steps = 0;
    api_got gf = api_json_get_number(obj, ptr, "from", API_REQUIRED, API_ANY, &from, rep);
    api_got gt = api_json_get_number(obj, ptr, "to", API_REQUIRED, API_ANY, &to, rep);
    api_got gs =
        api_json_get_integer(obj, ptr, "steps", API_REQUIRED, 2, API_SWEEP_MAX_VALUES, &steps, rep);
    if (gf != API_GOT_OK || gt != API_GOT_OK || gs != API_GOT_OK)
        return 0;
    if (!(to != from)) {
        api_json_error(rep, ptr, "to", "must differ from from (%g)", from);
        return 0;
    }
    size_t n = (size_t)steps;
    p->values = core_malloc(n * sizeof *p->values);
    if (!p->values)
        return -1;
    /* both ends included; the last is exactly `to`. When to - from overflows (a sweep over
     * +-1e308) the weighted form stays finite */
    int wide = !isfinite(to - from);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / (double)(n - 1);
        p->values[i] = i + 1 == n ? to
                       : wide     ? from * (1 - t) + to * t
                                  : from + (to - from) * (double)i / (double)(n - 1);
    }
    p->n = n;
    return as_stated(p);
}

int api_sweep_request_parse(const cJSON *root, api_request *req, api_report *rep)
{
    static const char *const allowed[] = {"type", "parameters", "analysis"};
    static const char *const an_allowed[] = {"type", "speed_rpm", "modes", "continuation_steps"};
    api_json_check_members(root, "", allowed, 3, rep);
    api_sweep_request *r = core_calloc(1, sizeof *r);
    if (!r)
        return -1;
    req->sweep = r;
    r->n_modes = 4;
    r->analysis = API_ANALYSIS_STATIC;
    const cJSON *arr = NULL;
    size_t n = 0;
    if (api_json_get_array(root, "", "parameters", API_REQUIRED, API_SWEEP_MAX_PARAMS, &arr, &n,
                           rep) == API_GOT_OK) {
        if (n == 0)
            api_json_error(rep, "", "parameters", "must have one or two parameters");
        size_t i = 0;
        for (const cJSON *e = arr->child; e; e = e->next, i++) {
            char p[API_PTR_MAX];
            api_ptr_index(p, "/parameters", i);
            if (parse_param(e, p, &r->p[i], rep) < 0)
                return -1;
        }
        r->n_params = n;
        if (n == 2 && r->p[0].n * r->p[1].n > API_SWEEP_MAX_POINTS)
            api_json_error(rep, "", "parameters", "%zu x %zu points exceed the limit of %d",
                           r->p[0].n, r->p[1].n, API_SWEEP_MAX_POINTS);
        for (size_t a = 0; n == 2 && a < r->p[0].n_ptr; a++)
            for (size_t b = 0; b < r->p[1].n_ptr; b++)
                if (r->p[0].pointer[a][0] && strcmp(r->p[0].pointer[a], r->p[1].pointer[b]) == 0)
                    api_json_error(rep, "/parameters/1", NULL,
                                   "must not address '%.60s' that the first parameter sweeps",
                                   r->p[1].pointer[b]);
    }
    const cJSON *an = NULL;
    if (api_json_get_object(root, "", "analysis", API_REQUIRED, &an, rep) == API_GOT_OK) {
        api_json_check_members(an, "/analysis", an_allowed, 4, rep);
        const char *type = NULL;
        if (api_json_get_string(an, "/analysis", "type", API_REQUIRED, 32, &type, rep) ==
            API_GOT_OK) {
            if (strcmp(type, "modal") == 0)
                r->analysis = API_ANALYSIS_MODAL;
            else if (strcmp(type, "static") != 0)
                api_json_error(rep, "/analysis", "type",
                               "must be \"static\" or \"modal\" (got '%.40s')", type);
        }
        api_json_get_number(an, "/analysis", "speed_rpm", API_REQUIRED, API_NONNEG, &r->speed_rpm,
                            rep);
        long modes = 4;
        api_json_get_integer(an, "/analysis", "modes", API_OPTIONAL, 1, API_SWEEP_MAX_MODES, &modes,
                             rep);
        r->n_modes = (size_t)modes;
        long steps = 0;
        api_got gc = api_json_get_integer(an, "/analysis", "continuation_steps", API_OPTIONAL, 1,
                                          API_MAX_CONTINUATION_STEPS, &steps, rep);
        if (gc == API_GOT_OK && r->analysis != API_ANALYSIS_STATIC)
            api_json_error(rep, "/analysis", "continuation_steps",
                           "applies to a static analysis only");
        r->continuation_steps = gc == API_GOT_OK ? (size_t)steps : 0;
    }
    r->omega = api_rpm_to_rad_s(r->speed_rpm);
    req->n_modes = r->n_modes;
    req->omegas = core_malloc(sizeof *req->omegas);
    req->speeds_rpm = core_malloc(sizeof *req->speeds_rpm);
    if (!req->omegas || !req->speeds_rpm)
        return -1;
    req->omegas[0] = r->omega;
    req->speeds_rpm[0] = r->speed_rpm;
    req->n_speeds = 1;
    return 0;
}

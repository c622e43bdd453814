/* api/analysis/time/rub_request.c — the members of `reduction`, `transient` and `bifurcation`
 * requests (api/analysis/time/rub_int.h lists them with their defaults). speed_rpm and modes are
 * read by api/request.c; everything here reports errors by JSON Pointer into the request. Checks
 * that need the mesh (node indices, the length of a given initial state) are
 * api/analysis/time/rub_job.c's. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis/time/rub_int.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "core/contact.h"
#include "core/mem.h"
#include "core/transient.h"

void api_rub_request_destroy(struct api_rub_request *r)
{
    if (!r)
        return;
    core_free(r->red.list);
    core_free(r->q0);
    core_free(r->v0);
    core_free(r);
}

/* A boolean member (absent: *out unchanged). */
static void get_bool(const cJSON *obj, const char *key, int *out, api_report *rep)
{
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!m)
        return;
    if (!cJSON_IsBool(m)) {
        api_json_error(rep, "", key, "must be true or false");
        return;
    }
    *out = cJSON_IsTrue(m) ? 1 : 0;
}

/* Non-negative integers of an array (node or DOF indices) below max_v into a new list. */
static int
index_list(const cJSON *arr, const char *ptr, size_t n, double max_v, size_t **out, api_report *rep)
{
    *out = core_malloc((n ? n : 1) * sizeof **out);
    if (!*out)
        return -1;
    size_t i = 0;
    for (const cJSON *e = arr->child; e; e = e->next, i++) {
        char p[API_PTR_MAX];
        api_ptr_index(p, ptr, i);
        double v = 0;
        if (api_json_number_value(e, p, API_NONNEG, &v, rep) != API_GOT_OK)
            continue;
        if (v != floor(v) || v >= max_v) {
            api_json_error(rep, p, NULL, "must be an integer in [0, %.0f]", max_v - 1);
            continue;
        }
        (*out)[i] = (size_t)v;
    }
    return 0;
}

/* "method", "iterations", "masters" of obj (the request, or its "reduction" member at ptr). */
static int
parse_reduction(const cJSON *obj, const char *ptr, api_rub_reduction *red, api_report *rep)
{
    static const char *const masters_allowed[] = {"nodes", "dofs"};
    const char *method = "iterated_irs";
    red->method = CORE_REDUCE_IRS;
    red->iterated = 1;
    api_got gm = api_json_get_string(obj, ptr, "method", API_OPTIONAL, 32, &method, rep);
    if (gm != API_GOT_BAD) {
        if (strcmp(method, "guyan") == 0) {
            red->method = CORE_REDUCE_GUYAN;
            red->iterated = 0;
        } else if (strcmp(method, "irs") == 0) {
            red->iterated = 0;
        } else if (strcmp(method, "iterated_irs") != 0) {
            api_json_error(rep, ptr, "method", "must be \"guyan\", \"irs\" or \"iterated_irs\"");
        }
    }
    long it = red->iterated ? 5 : 1;
    api_got gi = api_json_get_integer(obj, ptr, "iterations", API_OPTIONAL, 1,
                                      API_RUB_MAX_ITERATIONS, &it, rep);
    if (gi == API_GOT_OK && red->method == CORE_REDUCE_GUYAN)
        api_json_error(rep, ptr, "iterations", "applies to \"irs\" and \"iterated_irs\" only");
    if (gi == API_GOT_OK && red->method == CORE_REDUCE_IRS && !red->iterated && it != 1)
        api_json_error(rep, ptr, "iterations",
                       "must be 1 for \"irs\" (use \"iterated_irs\" for more passes)");
    red->iterations = (int)it;
    const cJSON *m = NULL;
    char mp[API_PTR_MAX];
    api_ptr_key(mp, ptr, "masters");
    if (api_json_get_object(obj, ptr, "masters", API_OPTIONAL, &m, rep) != API_GOT_OK)
        return 0;
    api_json_check_members(m, mp, masters_allowed, 2, rep);
    const cJSON *nodes = cJSON_GetObjectItemCaseSensitive(m, "nodes");
    const cJSON *dofs = cJSON_GetObjectItemCaseSensitive(m, "dofs");
    if ((nodes != NULL) == (dofs != NULL)) {
        api_json_error(rep, mp, NULL, "must give exactly one of \"nodes\" and \"dofs\"");
        return 0;
    }
    const char *key = nodes ? "nodes" : "dofs";
    const cJSON *arr = NULL;
    size_t n = 0;
    if (api_json_get_array(m, mp, key, API_REQUIRED, API_RUB_MAX_MASTERS, &arr, &n, rep) !=
        API_GOT_OK)
        return 0;
    char ap[API_PTR_MAX];
    api_ptr_key(ap, mp, key);
    if (n == 0) {
        api_json_error(rep, mp, key, "must have at least one entry");
        return 0;
    }
    /* whole shaft nodes (4 DOFs each) plus any bearing-support DOFs: checked against the
     * model in api/analysis/time/rub_job.c make_masters */
    red->masters = nodes ? API_RUB_MASTERS_NODES : API_RUB_MASTERS_DOFS;
    red->n_list = n;
    return index_list(arr, ap, n, nodes ? API_MAX_NODES : API_MAX_NODES * CORE_DOF_PER_NODE,
                      &red->list, rep);
}

/* A finite number array of at most max entries into a new list. */
static int number_list(
    const cJSON *obj, const char *ptr, const char *key, double **out, size_t *n, api_report *rep)
{
    const cJSON *arr = NULL;
    if (api_json_get_array(obj, ptr, key, API_REQUIRED, API_MAX_NODES * CORE_DOF_PER_NODE, &arr, n,
                           rep) != API_GOT_OK)
        return 0;
    *out = core_malloc((*n ? *n : 1) * sizeof **out);
    if (!*out)
        return -1;
    char ap[API_PTR_MAX];
    api_ptr_key(ap, ptr, key);
    size_t i = 0;
    for (const cJSON *e = arr->child; e; e = e->next, i++) {
        char p[API_PTR_MAX];
        api_ptr_index(p, ap, i);
        (*out)[i] = 0;
        api_json_number_value(e, p, API_ANY, &(*out)[i], rep);
    }
    return 0;
}

/* "initial": "rest" | "static" | {"q": [...], "v": [...]} (given only for transient). */
static int parse_initial(const cJSON *root, int given_ok, api_rub_request *r, api_report *rep)
{
    static const char *const given_allowed[] = {"q", "v"};
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(root, "initial");
    r->initial = CORE_TRANSIENT_REST;
    if (!m)
        return 0;
    if (cJSON_IsString(m) && m->valuestring) {
        if (strcmp(m->valuestring, "rest") == 0)
            r->initial = CORE_TRANSIENT_REST;
        else if (strcmp(m->valuestring, "static") == 0)
            r->initial = CORE_TRANSIENT_STATIC;
        else
            api_json_error(rep, "", "initial",
                           given_ok ? "must be \"rest\", \"static\" or {\"q\": [...], \"v\": [...]}"
                                    : "must be \"rest\" or \"static\"");
        return 0;
    }
    if (!given_ok || !cJSON_IsObject(m)) {
        api_json_error(rep, "", "initial",
                       given_ok ? "must be \"rest\", \"static\" or {\"q\": [...], \"v\": [...]}"
                                : "must be \"rest\" or \"static\"");
        return 0;
    }
    api_json_check_members(m, "/initial", given_allowed, 2, rep);
    r->initial = CORE_TRANSIENT_GIVEN;
    size_t nq = 0, nv = 0;
    if (number_list(m, "/initial", "q", &r->q0, &nq, rep) < 0)
        return -1;
    r->n_dof_given = nq;
    if (cJSON_GetObjectItemCaseSensitive(m, "v")) {
        if (number_list(m, "/initial", "v", &r->v0, &nv, rep) < 0)
            return -1;
        if (r->v0 && nv != nq)
            api_json_error(rep, "/initial", "v", "must have as many entries as q (%zu; got %zu)",
                           nq, nv);
    }
    return 0;
}

/* Options shared by transient and bifurcation. */
static int parse_common(const cJSON *root, api_rub_request *r, api_report *rep)
{
    const char *model = "full";
    if (api_json_get_string(root, "", "model", API_OPTIONAL, 16, &model, rep) != API_GOT_BAD) {
        if (strcmp(model, "reduced") == 0)
            r->reduced = 1;
        else if (strcmp(model, "full") != 0)
            api_json_error(rep, "", "model", "must be \"full\" or \"reduced\"");
    }
    const cJSON *red = NULL;
    api_got gr = api_json_get_object(root, "", "reduction", API_OPTIONAL, &red, rep);
    if (gr == API_GOT_OK) {
        static const char *const red_allowed[] = {"method", "iterations", "masters"};
        api_json_check_members(red, "/reduction", red_allowed, 3, rep);
        if (!r->reduced)
            api_json_error(rep, "", "reduction", "applies to \"model\": \"reduced\" only");
        if (parse_reduction(red, "/reduction", &r->red, rep) < 0)
            return -1;
    } else {
        r->red.method = CORE_REDUCE_IRS;
        r->red.iterated = 1;
        r->red.iterations = 5;
    }
    api_got g = api_json_get_number(root, "", "rtol", API_OPTIONAL, API_POSITIVE, &r->rtol, rep);
    if (g == API_GOT_OK && !(r->rtol >= 1e-13 && r->rtol <= 1e-2))
        api_json_error(rep, "", "rtol", "must be within [1e-13, 1e-2]");
    api_json_get_number(root, "", "atol", API_OPTIONAL, API_POSITIVE, &r->atol, rep);
    api_json_get_number(root, "", "slip_scale", API_OPTIONAL, API_NONNEG, &r->slip_scale, rep);
    get_bool(root, "events", &r->events, rep);
    const char *integ = NULL;
    if (api_json_get_string(root, "", "integrator", API_OPTIONAL, 16, &integ, rep) == API_GOT_OK) {
        if (strcmp(integ, "dop853") == 0)
            r->integrator = CORE_ODE_DOP853;
        else if (strcmp(integ, "dopri5") == 0)
            r->integrator = CORE_ODE_DOPRI5;
        else
            api_json_error(rep, "", "integrator", "must be \"dop853\" or \"dopri5\"");
    }
    long sec = (long)r->sections;
    if (api_json_get_integer(root, "", "sections", API_OPTIONAL, 1, API_RUB_MAX_SECTIONS, &sec,
                             rep) == API_GOT_OK)
        r->sections = (size_t)sec;
    return 0;
}

static void get_revs(const cJSON *root, const char *key, double min, double *out, api_report *rep)
{
    double v = 0;
    if (api_json_get_number(root, "", key, API_OPTIONAL, API_NONNEG, &v, rep) != API_GOT_OK)
        return;
    if (v < min || v > API_RUB_MAX_REVOLUTIONS)
        api_json_error(rep, "", key, "must be within [%g, %g] revolutions", min,
                       API_RUB_MAX_REVOLUTIONS);
    else
        *out = v;
}

/* req->rub with the defaults of the three analyses; NULL when out of memory. */
static api_rub_request *new_request(api_request *req)
{
    api_rub_request *r = core_calloc(1, sizeof *r);
    if (!r)
        return NULL;
    req->rub = r;
    r->revolutions = 300;
    r->summary_revolutions = 20;
    r->series_revolutions = -1; /* = summary_revolutions */
    r->output_points = 2000;
    r->sections = 200;
    r->transient_revolutions = 400;
    r->period_tol = 1e-3;
    r->rtol = 1e-8;
    r->atol = 1e-12;
    r->slip_scale = CORE_CONTACT_SLIP_SCALE_DEFAULT;
    r->events = 1;
    r->parallel_segments = 1;
    r->integrator = CORE_ODE_DOP853;
    return r;
}

int api_reduction_request_parse(const cJSON *root,
                                const api_unit *unit,
                                api_request *req,
                                api_report *rep)
{
    static const char *const red_allowed[] = {"type",       "speed_rpm", "method",
                                              "iterations", "masters",   "modes"};
    (void)unit;
    api_rub_request *r = new_request(req);
    if (!r)
        return -1;
    api_json_check_members(root, "", red_allowed, sizeof red_allowed / sizeof *red_allowed, rep);
    return parse_reduction(root, "", &r->red, rep);
}

int api_transient_request_parse(const cJSON *root,
                                const api_unit *unit,
                                api_request *req,
                                api_report *rep)
{
    static const char *const tr_allowed[] = {"type",
                                             "speed_rpm",
                                             "revolutions",
                                             "initial",
                                             "model",
                                             "reduction",
                                             "summary_revolutions",
                                             "series_revolutions",
                                             "points",
                                             "output_points",
                                             "sections",
                                             "rtol",
                                             "atol",
                                             "slip_scale",
                                             "events",
                                             "speed_end_rpm",
                                             "integrator"};
    api_rub_request *r = new_request(req);
    if (!r)
        return -1;
    api_json_check_members(root, "", tr_allowed, sizeof tr_allowed / sizeof *tr_allowed, rep);
    if (parse_common(root, r, rep) < 0 || parse_initial(root, 1, r, rep) < 0)
        return -1;
    get_revs(root, "revolutions", 1, &r->revolutions, rep);
    long sr = 20;
    if (api_json_get_integer(root, "", "summary_revolutions", API_OPTIONAL, 1,
                             (long)API_RUB_MAX_REVOLUTIONS, &sr, rep) == API_GOT_OK) {
        r->summary_revolutions = (size_t)sr;
        if ((double)sr > r->revolutions)
            api_json_error(rep, "", "summary_revolutions", "must not exceed revolutions (%g)",
                           r->revolutions);
    }
    double ser = 0;
    if (api_json_get_number(root, "", "series_revolutions", API_OPTIONAL, API_POSITIVE, &ser,
                            rep) == API_GOT_OK) {
        if (ser > r->revolutions)
            api_json_error(rep, "", "series_revolutions", "must not exceed revolutions (%g)",
                           r->revolutions);
        else
            r->series_revolutions = ser;
    }
    long op = 2000;
    if (api_json_get_integer(root, "", "output_points", API_OPTIONAL, 2, API_RUB_MAX_OUTPUT, &op,
                             rep) == API_GOT_OK)
        r->output_points = (size_t)op;
    api_request_parse_points(root, "points", API_RUB_MAX_POINTS, "omit it for the default", unit,
                             r->points, &r->n_points, rep);
    /* run-up / run-down: the spin ramps linearly from speed_rpm to speed_end_rpm over the
     * revolutions (core_transient_params.omega_end) */
    api_json_get_number(root, "", "speed_end_rpm", API_OPTIONAL, API_POSITIVE, &r->speed_end_rpm,
                        rep);
    return 0;
}

int api_bifurcation_request_parse(const cJSON *root,
                                  const api_unit *unit,
                                  api_request *req,
                                  api_report *rep)
{
    static const char *const bif_allowed[] = {"type",
                                              "speed_rpm",
                                              "transient_revolutions",
                                              "sections",
                                              "period_tolerance",
                                              "initial",
                                              "model",
                                              "reduction",
                                              "rtol",
                                              "atol",
                                              "slip_scale",
                                              "events",
                                              "parallel_segments",
                                              "integrator"};
    (void)unit;
    api_rub_request *r = new_request(req);
    if (!r)
        return -1;
    api_json_check_members(root, "", bif_allowed, sizeof bif_allowed / sizeof *bif_allowed, rep);
    if (parse_common(root, r, rep) < 0 || parse_initial(root, 0, r, rep) < 0)
        return -1;
    get_revs(root, "transient_revolutions", 0, &r->transient_revolutions, rep);
    double tol = 0;
    if (api_json_get_number(root, "", "period_tolerance", API_OPTIONAL, API_POSITIVE, &tol, rep) ==
        API_GOT_OK) {
        if (tol >= 1)
            api_json_error(rep, "", "period_tolerance",
                           "must be below 1 (a fraction of the clearance)");
        else
            r->period_tol = tol;
    }
    get_bool(root, "parallel_segments", &r->parallel_segments, rep);
    return 0;
}

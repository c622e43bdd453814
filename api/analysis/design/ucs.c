/* api/analysis/design/ucs.c — the "ucs" analysis, undamped critical speed map (issue 17;
 * core/ucs.h): request members, the job and its result document (api/analysis/design/design_int.h).
 *
 * Result:
 *   {"stiffness": [k...] (N/m),
 *    "modes": [{"index": 1.., "critical_speed_rpm": [... null where the unit has fewer
 *               forward synchronous criticals at that k]}],
 *    "bearings": [{"name", "speed_rpm": [...], "kxx": [...], "kyy": [...]}]  (N/m; the real
 *               bearings' direct stiffnesses over the overlay speeds: where a bearing's curve
 *               crosses a mode's line is an estimate of that critical speed),
 *    "model": sentence on what the map leaves out}
 * The map uses the unit as it is (a nonlinear magnetic pull is left out; the linear pull and
 * bearing supports are kept), so results do not depend on the "bearings" member except for
 * the overlay. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis/design/design.h"
#include "api/analysis/design/design_int.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/result.h"
#include "api/units.h"
#include "core/mem.h"
#include "core/ucs.h"

#define UCS_DEFAULT_MODES  4
#define UCS_OVERLAY_SPEEDS 31 /* default overlay speeds, 0 to the unit's top speed */

struct api_ucs_job {
    const api_unit *unit;
    const core_model *model; /* with the real bearings, for the overlay */
    const api_request *req;
    core_ucs *ucs;
};

/* {from, to, steps} at ptr/key with from > 0 (or >= 0), to > from, 2 <= steps <= max; 0 on
 * success. */
static int get_range(const cJSON *root,
                     const char *key,
                     api_sign sign,
                     long max_steps,
                     double *from,
                     double *to,
                     long *steps,
                     api_report *rep)
{
    static const char *const allowed[] = {"from", "to", "steps"};
    const cJSON *r = NULL;
    char p[API_PTR_MAX];
    api_ptr_key(p, "", key);
    if (api_json_get_object(root, "", key, API_OPTIONAL, &r, rep) != API_GOT_OK)
        return 1;
    api_json_check_members(r, p, allowed, 3, rep);
    api_got gf = api_json_get_number(r, p, "from", API_REQUIRED, sign, from, rep);
    api_got gt = api_json_get_number(r, p, "to", API_REQUIRED, sign, to, rep);
    api_got gs = api_json_get_integer(r, p, "steps", API_REQUIRED, 2, max_steps, steps, rep);
    if (gf != API_GOT_OK || gt != API_GOT_OK || gs != API_GOT_OK)
        return 1;
    if (!(*to > *from)) {
        api_json_error(rep, p, "to", "must be greater than from (%g; got %g)", *from, *to);
        return 1;
    }
    return 0;
}

int api_ucs_request_parse(const cJSON *root,
                          const api_unit *unit,
                          api_request *req,
                          api_report *rep)
{
    static const char *const allowed[] = {"type", "stiffness", "modes", "speed_rpm"};
    api_design_request *d = req->design;
    api_json_check_members(root, "", allowed, 4, rep);
    if (!cJSON_GetObjectItemCaseSensitive(root, "stiffness"))
        api_json_error(rep, "", "stiffness", "is required: {\"from\", \"to\", \"steps\"} in N/m");
    double k0 = 0, k1 = 0;
    long nk = 0;
    if (get_range(root, "stiffness", API_POSITIVE, API_MAX_UCS_STIFFNESSES, &k0, &k1, &nk, rep) ==
        0) {
        d->k = core_malloc((size_t)nk * sizeof *d->k);
        if (!d->k)
            return -1;
        d->n_k = (size_t)nk;
        for (size_t i = 0; i < d->n_k; i++) /* log-spaced, both ends exact */
            d->k[i] = i == 0            ? k0
                      : i + 1 == d->n_k ? k1
                                        : k0 * pow(k1 / k0, (double)i / (double)(d->n_k - 1));
    }
    long modes = UCS_DEFAULT_MODES;
    api_json_get_integer(root, "", "modes", API_OPTIONAL, 1, API_MAX_MODES, &modes, rep);
    req->n_modes = (size_t)modes;
    /* the overlay's speeds: as given, else 0 to the unit's top speed */
    double s0 = 0, s1 = 0, lo, hi, runaway;
    long ns = UCS_OVERLAY_SPEEDS;
    if (cJSON_GetObjectItemCaseSensitive(root, "speed_rpm")) {
        if (get_range(root, "speed_rpm", API_NONNEG, API_MAX_SPEEDS, &s0, &s1, &ns, rep) != 0)
            return 0;
    } else {
        api_unit_design_speeds(unit, &lo, &hi, &runaway);
        const core_unit *cu = api_unit_core(unit); /* NULL: a request checked on its own */
        double rated = cu ? api_rad_s_to_rpm(cu->rated_speed) : 0;
        s1 = runaway > 0 ? runaway : hi > 0 ? hi : rated;
        if (!(s1 > 0)) {
            api_json_error(rep, "", "speed_rpm",
                           "is required when the unit has no rated_speed_rpm: the speeds of the "
                           "bearing overlay, {\"from\", \"to\", \"steps\"}");
            return 0;
        }
    }
    req->n_speeds = (size_t)ns;
    req->omegas = core_malloc(req->n_speeds * sizeof *req->omegas);
    req->speeds_rpm = core_malloc(req->n_speeds * sizeof *req->speeds_rpm);
    if (!req->omegas || !req->speeds_rpm)
        return -1;
    for (size_t i = 0; i < req->n_speeds; i++) {
        double rpm =
            i + 1 == req->n_speeds ? s1 : s0 + (s1 - s0) * (double)i / (double)(req->n_speeds - 1);
        req->speeds_rpm[i] = rpm;
        req->omegas[i] = api_rpm_to_rad_s(rpm);
    }
    return 0;
}

core_code api_ucs_job_create(const api_unit *unit,
                             const core_model *model,
                             const api_request *req,
                             api_ucs_job **out,
                             api_report *rep)
{
    *out = NULL;
    api_ucs_job *job = core_calloc(1, sizeof *job);
    if (!job)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    job->unit = unit;
    job->model = model;
    job->req = req;
    core_err e;
    core_err_clear(&e);
    core_code rc = core_ucs_create(api_unit_core(unit), req->design->k, req->design->n_k,
                                   req->n_modes, &job->ucs, &e);
    if (rc != CORE_OK) {
        api_report_add(rep, rc, strcmp(e.where, "stiffness") == 0 ? "/stiffness" : "", "%s",
                       e.detail[0] ? e.detail : "the map could not be set up");
        api_ucs_job_destroy(job);
        return rc;
    }
    *out = job;
    return CORE_OK;
}

void api_ucs_job_destroy(api_ucs_job *job)
{
    if (!job)
        return;
    core_ucs_destroy(job->ucs);
    core_free(job);
}

size_t api_ucs_n_items(const api_ucs_job *job)
{
    return core_ucs_n_stiffness(job->ucs);
}

core_code api_ucs_run_range(
    api_ucs_job *job, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    return core_ucs_run_range(job->ucs, i0, i1, progress, ctx, err);
}

void api_ucs_save_range(const api_ucs_job *job, size_t i0, size_t i1, api_buf *w)
{
    size_t nm = core_ucs_n_modes(job->ucs);
    for (size_t i = i0; i < i1; i++)
        api_blob_f64s(w, core_ucs_export_stiffness(job->ucs, i), nm);
}

core_code api_ucs_load_range(
    api_ucs_job *job, size_t i0, size_t i1, api_blob_reader *r, int commit, core_err *err)
{
    double crit[API_MAX_MODES];
    size_t nm = core_ucs_n_modes(job->ucs);
    core_code rc = CORE_OK;
    for (size_t i = i0; i < i1 && !r->bad && rc == CORE_OK; i++) {
        api_blob_get_f64s(r, crit, nm, "a stiffness' critical speeds");
        if (commit && !r->bad)
            rc = core_ucs_import_stiffness(job->ucs, i, crit, nm, err);
    }
    return rc;
}

static void push_num(api_jb *b, cJSON *a, double v, const char *key)
{
    if (b->rc || !a)
        return;
    if (isnan(v)) {
        api_jb_push(b, a, cJSON_CreateNull());
        return;
    }
    if (api_jb_finite_ok(b, v, key))
        api_jb_push(b, a, cJSON_CreateNumber(v));
}

core_code api_ucs_finish(const api_ucs_job *job, cJSON **out, core_err *err)
{
    api_jb b = {CORE_OK, err, "ucs"};
    cJSON *root = cJSON_CreateObject();
    if (!root)
        api_jb_nomem(&b);
    const core_ucs *u = job->ucs;
    size_t nk = core_ucs_n_stiffness(u), nm = core_ucs_n_modes(u);
    cJSON *ks = api_jb_arr(&b, root, "stiffness");
    for (size_t i = 0; i < nk; i++)
        push_num(&b, ks, core_ucs_stiffness(u, i), "stiffness");
    cJSON *modes = api_jb_arr(&b, root, "modes");
    for (size_t m = 0; m < nm; m++) {
        cJSON *mo = api_jb_push_obj(&b, modes);
        api_jb_num(&b, mo, "index", (double)(m + 1));
        cJSON *cs = api_jb_arr(&b, mo, "critical_speed_rpm");
        for (size_t i = 0; i < nk; i++)
            push_num(&b, cs, api_rad_s_to_rpm(core_ucs_critical(u, i, m)), "critical_speed_rpm");
    }
    const core_unit *cu = api_unit_core(job->unit);
    const api_request *req = job->req;
    cJSON *brg = api_jb_arr(&b, root, "bearings");
    for (size_t j = 0; j < cu->n_bearings; j++) {
        char name[64];
        api_component_name(name, sizeof name, cu->bearings[j].name, "bearing", j);
        cJSON *bo = api_jb_push_obj(&b, brg);
        api_jb_str(&b, bo, "name", name);
        cJSON *sp = api_jb_arr(&b, bo, "speed_rpm");
        cJSON *kx = api_jb_arr(&b, bo, "kxx");
        cJSON *ky = api_jb_arr(&b, bo, "kyy");
        for (size_t s = 0; s < req->n_speeds; s++) {
            core_bearing_coef c;
            core_model_bearing_coef(job->model, j, req->omegas[s], &c);
            push_num(&b, sp, req->speeds_rpm[s], "speed_rpm");
            push_num(&b, kx, c.k[0][0], "kxx");
            push_num(&b, ky, c.k[1][1], "kyy");
        }
    }
    api_jb_str(&b, root, "model",
               "every bearing an isotropic spring k without damping, cross-coupling or added "
               "mass; bearing supports, the shaft and a linear magnetic pull as in the unit "
               "(a nonlinear pull is left out); structural damping dropped; gyroscopics on; "
               "synchronous forward whirl");
    return api_jb_take(&b, root, out);
}

/* ---- the row's operations (api/analysis.c) ---------------------------------------------- */

API_DESIGN_ITEMS_ROW(ucs, API_ANALYSIS_UCS, API_SPEEDS_NONE);

/* api/analysis/design/frf.c — the "frf" analysis, frequency response functions at a fixed spin
 * (issue 17; core/frf.h): request members, the job and its result document
 * (api/analysis/design/design_int.h).
 *
 * Result:
 *   {"speed_rpm": spin, "frequency_hz": [...],
 *    "input": {"at", "direction", "node"},
 *    "outputs": [{"at", "direction", "node", "unit" ("m/N", "rad/N", "m/(N m)", "rad/(N m)"),
 *                 "re": [...], "im": [...], "amplitude": [...], "phase_deg": [...]}],
 *    "method": "direct", "method_detail": sentence}
 * "method" names the solver that ran: "direct" (one band LU per frequency) is the only one, kept
 * over modal superposition (core_frf_modal) by the measurement of docs/frf.md.
 * H = X / F for a unit harmonic force (moment for rx, ry) F e^{i w t} at the input; the phase
 * is that of H in degrees (-180, 180], positive = the response leads the force. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis/design/design.h"
#include "api/analysis/design/design_int.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/units.h"
#include "core/frf.h"
#include "core/mem.h"

static const char *const dir_names[] = {"x", "y", "rx", "ry"};

struct api_frf_job {
    const api_request *req;
    size_t in_node;
    size_t out_node[API_MAX_FRF_OUTPUTS];
    core_frf *frf;
};

/* {"at", "direction"} at ptr into ref. */
static void parse_dof(const cJSON *obj, const char *ptr, api_dof_ref *ref, api_report *rep)
{
    static const char *const allowed[] = {"at", "direction"};
    api_json_check_members(obj, ptr, allowed, 2, rep);
    const cJSON *at = cJSON_GetObjectItemCaseSensitive(obj, "at");
    char p[API_PTR_MAX];
    api_ptr_key(p, ptr, "at");
    if (!at) {
        api_json_error(rep, ptr, "at",
                       "is required: a rigid body or bearing name, "
                       "\"generator\", \"turbine\" or a node index");
    } else if (cJSON_IsString(at) && at->valuestring && at->valuestring[0] &&
               api_utf8_valid(at->valuestring) && strlen(at->valuestring) < sizeof ref->at.label) {
        snprintf(ref->at.label, sizeof ref->at.label, "%s", at->valuestring);
        ref->at.is_node = 0;
    } else if (cJSON_IsNumber(at)) {
        double v;
        if (api_json_number_value(at, p, API_NONNEG, &v, rep) == API_GOT_OK) {
            if (v >= API_MAX_NODES || v != floor(v))
                api_json_error(rep, p, NULL, "must be a node index, an integer in [0, %d]",
                               API_MAX_NODES - 1);
            ref->at.is_node = 1;
            ref->at.node = (size_t)v;
            snprintf(ref->at.label, sizeof ref->at.label, "node %zu", ref->at.node);
        }
    } else {
        api_json_error(rep, p, NULL, "must be a component name or a node index");
    }
    const char *d = NULL;
    if (api_json_get_string(obj, ptr, "direction", API_REQUIRED, 8, &d, rep) == API_GOT_OK) {
        ref->dir = -1;
        for (int i = 0; i < 4; i++)
            if (strcmp(d, dir_names[i]) == 0)
                ref->dir = i;
        if (ref->dir < 0)
            api_json_error(rep, ptr, "direction", "must be one of x, y, rx, ry");
    }
}

int api_frf_request_parse(const cJSON *root,
                          const api_unit *unit,
                          api_request *req,
                          api_report *rep)
{
    static const char *const allowed[] = {"type", "speed_rpm", "frequency_hz", "input", "outputs"};
    static const char *const range_allowed[] = {"from", "to", "steps"};
    (void)unit; /* names are resolved against the mesh by the job */
    api_design_request *d = req->design;
    api_json_check_members(root, "", allowed, 5, rep);
    const cJSON *r = NULL;
    const char *p = "/frequency_hz";
    if (api_json_get_object(root, "", "frequency_hz", API_REQUIRED, &r, rep) == API_GOT_OK) {
        double f0 = 0, f1 = 0;
        long n = 0;
        api_json_check_members(r, p, range_allowed, 3, rep);
        api_got gf = api_json_get_number(r, p, "from", API_REQUIRED, API_NONNEG, &f0, rep);
        api_got gt = api_json_get_number(r, p, "to", API_REQUIRED, API_NONNEG, &f1, rep);
        api_got gs =
            api_json_get_integer(r, p, "steps", API_REQUIRED, 2, API_MAX_FRF_FREQUENCIES, &n, rep);
        if (gf == API_GOT_OK && gt == API_GOT_OK && !(f1 > f0))
            api_json_error(rep, p, "to", "must be greater than from (%g Hz; got %g Hz)", f0, f1);
        else if (gf == API_GOT_OK && gt == API_GOT_OK && gs == API_GOT_OK) {
            d->freq_hz = core_malloc((size_t)n * sizeof *d->freq_hz);
            if (!d->freq_hz)
                return -1;
            d->n_freq = (size_t)n;
            for (size_t i = 0; i < d->n_freq; i++)
                d->freq_hz[i] =
                    i + 1 == d->n_freq ? f1 : f0 + (f1 - f0) * (double)i / (double)(n - 1);
        }
    }
    const cJSON *in = NULL;
    if (api_json_get_object(root, "", "input", API_REQUIRED, &in, rep) == API_GOT_OK)
        parse_dof(in, "/input", &d->input, rep);
    const cJSON *outs = NULL;
    size_t n_out = 0;
    if (api_json_get_array(root, "", "outputs", API_REQUIRED, API_MAX_FRF_OUTPUTS, &outs, &n_out,
                           rep) == API_GOT_OK) {
        if (n_out == 0)
            api_json_error(rep, "", "outputs", "must have at least one entry");
        size_t i = 0;
        for (const cJSON *e = outs->child; e; e = e->next, i++) {
            char ep[API_PTR_MAX];
            api_ptr_index(ep, "/outputs", i);
            if (cJSON_IsObject(e))
                parse_dof(e, ep, &d->outputs[i], rep);
            else
                api_json_error(rep, ep, NULL, "must be an object {\"at\", \"direction\"}");
        }
        d->n_out = n_out;
    }
    return 0;
}

core_code api_frf_job_create(const api_unit *unit,
                             const core_model *model,
                             const api_request *req,
                             api_frf_job **out,
                             api_report *rep)
{
    *out = NULL;
    const api_design_request *d = req->design;
    api_frf_job *job = core_calloc(1, sizeof *job);
    double *w = core_malloc(d->n_freq * sizeof *w);
    if (!job || !w) {
        core_free(job);
        core_free(w);
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    }
    job->req = req;
    job->in_node = api_point_node(unit, model, &d->input.at, "/input/at", rep);
    size_t dofs[API_MAX_FRF_OUTPUTS];
    for (size_t o = 0; o < d->n_out; o++) {
        char p[API_PTR_MAX];
        snprintf(p, sizeof p, "/outputs/%zu/at", o);
        job->out_node[o] = api_point_node(unit, model, &d->outputs[o].at, p, rep);
        dofs[o] = core_dof(job->out_node[o], d->outputs[o].dir);
    }
    core_code rc = rep->n || rep->n_dropped ? rep->code : CORE_OK;
    if (rc == CORE_OK) {
        for (size_t i = 0; i < d->n_freq; i++)
            w[i] = api_hz_to_rad_s(d->freq_hz[i]);
        core_err e;
        core_err_clear(&e);
        rc = core_frf_create(model, req->omegas[0], w, d->n_freq,
                             core_dof(job->in_node, d->input.dir), dofs, d->n_out, &job->frf, &e);
        if (rc != CORE_OK)
            api_report_add(rep, rc, "", "%s", e.detail);
    }
    core_free(w);
    if (rc != CORE_OK) {
        api_frf_job_destroy(job);
        return rc;
    }
    *out = job;
    return CORE_OK;
}

void api_frf_job_destroy(api_frf_job *job)
{
    if (!job)
        return;
    core_frf_destroy(job->frf);
    core_free(job);
}

size_t api_frf_n_items(const api_frf_job *job)
{
    return core_frf_n_freq(job->frf);
}

core_code api_frf_run_range(
    api_frf_job *job, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    return core_frf_run_range(job->frf, i0, i1, progress, ctx, err);
}

void api_frf_save_range(const api_frf_job *job, size_t i0, size_t i1, api_buf *w)
{
    size_t n = job->req->design->n_out;
    for (size_t i = i0; i < i1; i++)
        api_blob_c128s(w, core_frf_export_freq(job->frf, i), n);
}

core_code api_frf_load_range(
    api_frf_job *job, size_t i0, size_t i1, api_blob_reader *r, int commit, core_err *err)
{
    double complex h[API_MAX_FRF_OUTPUTS];
    size_t n = job->req->design->n_out;
    core_code rc = CORE_OK;
    for (size_t i = i0; i < i1 && !r->bad && rc == CORE_OK; i++) {
        api_blob_get_c128s(r, h, n, "a frequency's responses");
        if (commit && !r->bad)
            rc = core_frf_import_freq(job->frf, i, h, n, err);
    }
    return rc;
}

static void push(api_jb *b, cJSON *a, double v, const char *key)
{
    if (!b->rc && a && api_jb_finite_ok(b, v, key))
        api_jb_push(b, a, cJSON_CreateNumber(v));
}

static void dof_members(api_jb *b, cJSON *o, const api_dof_ref *ref, size_t node)
{
    api_jb_str(b, o, "at", ref->at.label);
    api_jb_str(b, o, "direction", dir_names[ref->dir]);
    api_jb_num(b, o, "node", (double)node);
}

core_code api_frf_finish(const api_frf_job *job, cJSON **out, core_err *err)
{
    const api_design_request *d = job->req->design;
    api_jb b = {CORE_OK, err, "frf"};
    cJSON *root = cJSON_CreateObject();
    if (!root)
        api_jb_nomem(&b);
    api_jb_num(&b, root, "speed_rpm", job->req->speeds_rpm[0]);
    cJSON *fa = api_jb_arr(&b, root, "frequency_hz");
    for (size_t i = 0; i < d->n_freq; i++)
        push(&b, fa, d->freq_hz[i], "frequency_hz");
    dof_members(&b, api_jb_sub(&b, root, "input"), &d->input, job->in_node);
    int in_rot = d->input.dir >= CORE_DOF_RX;
    cJSON *outs = api_jb_arr(&b, root, "outputs");
    for (size_t o = 0; o < d->n_out; o++) {
        cJSON *oo = api_jb_push_obj(&b, outs);
        dof_members(&b, oo, &d->outputs[o], job->out_node[o]);
        int out_rot = d->outputs[o].dir >= CORE_DOF_RX;
        static const char *const units[2][2] = {{"m/N", "rad/N"}, {"m/(N m)", "rad/(N m)"}};
        api_jb_str(&b, oo, "unit", units[in_rot][out_rot]);
        cJSON *re = api_jb_arr(&b, oo, "re"), *im = api_jb_arr(&b, oo, "im");
        cJSON *amp = api_jb_arr(&b, oo, "amplitude"), *ph = api_jb_arr(&b, oo, "phase_deg");
        for (size_t i = 0; i < d->n_freq; i++) {
            double complex h = core_frf_h(job->frf, i, o);
            push(&b, re, creal(h), "re");
            push(&b, im, cimag(h), "im");
            push(&b, amp, cabs(h), "amplitude");
            /* (x 180) / pi, not api_rad_to_deg's x (180 / pi): the recorded example results
             * (tests/golden) were written with this rounding */
            push(&b, ph, carg(h) * 180.0 / CORE_PI, "phase_deg");
        }
    }
    api_jb_str(&b, root, "method", "direct");
    api_jb_str(&b, root, "method_detail",
               "direct solve per frequency: (K - w^2 M + i w (C + Omega G)) H = e_in, complex "
               "band LU (LAPACK zgbsv; bearing supports' DOFs beside their journal's), all "
               "matrices at the spin speed_rpm; faster than modal superposition at 1e-8 "
               "(docs/frf.md)");
    return api_jb_take(&b, root, out);
}

/* ---- the row's operations (api/analysis.c) ---------------------------------------------- */

API_DESIGN_ITEMS_ROW(frf, API_ANALYSIS_FRF, API_SPEEDS_ONE);

/* api/analysis/sweep/sweep_job.c — running `sweep` jobs (api/analysis/sweep/sweep_int.h).
 *
 * The unit document is parsed once at creation; every chunk works on its own deep copy, in
 * which it overwrites the swept numbers per point (the addressed items are found once per
 * chunk: only their values change), prints the copy and validates it with api_unit_parse
 * exactly as a stored unit would be, so an invalid point (hub off the shaft, a negative
 * stiffness) is reported with the validator's own pointer and message. Then the model is
 * built and the point's analysis runs: `static` (core_static_solve: stationary point and the
 * stability of its linearization) or `modal` (core_eig_modes; a nonlinear pull linearized
 * about the stationary point, core/linearize.h). Chunks are row ranges of the grid and share
 * nothing but read-only request data. No globals (STYLE T1). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis.h"
#include "api/analysis/sweep/sweep_int.h"
#include "api/bearing_int.h"
#include "api/json_check.h"
#include "api/units.h"
#include "core/eig.h"
#include "core/fe.h"
#include "core/linearize.h"
#include "core/mem.h"
#include "core/static.h"

struct api_sweep_job {
    const api_request *req;
    const api_sweep_request *r;
    cJSON *doc; /* the unit document (owned) */
    size_t n0, n1, n_points;
    api_sweep_point *pts; /* n_points (full jobs only) */
};

void api_sweep_job_destroy(api_sweep_job *job)
{
    if (!job)
        return;
    core_free(job->pts);
    cJSON_Delete(job->doc);
    core_free(job);
}

/* Decimal digits (checked by the caller, at most 6) as an index. */
static int atoi_dec(const char *s)
{
    int v = 0;
    for (; *s; s++)
        v = 10 * v + (*s - '0');
    return v;
}

/* RFC 6901: the item of doc at pointer p (NULL when it does not exist). Reference tokens
 * are unescaped (~1 -> '/', ~0 -> '~'); array indices are decimal without leading zeros. */
static cJSON *resolve(cJSON *doc, const char *p)
{
    cJSON *cur = doc;
    if (p[0] == '\0')
        return doc;
    if (p[0] != '/')
        return NULL;
    p++;
    for (;;) {
        char tok[API_PTR_MAX];
        size_t n = 0;
        while (*p && *p != '/') {
            char c = *p++;
            if (c == '~') {
                if (*p == '0')
                    c = '~';
                else if (*p == '1')
                    c = '/';
                else
                    return NULL; /* "~" not followed by 0 or 1 is not a valid pointer */
                p++;
            }
            if (n + 1 >= sizeof tok)
                return NULL;
            tok[n++] = c;
        }
        tok[n] = '\0';
        if (cJSON_IsObject(cur)) {
            cur = cJSON_GetObjectItemCaseSensitive(cur, tok);
        } else if (cJSON_IsArray(cur)) {
            if (n == 0 || (n > 1 && tok[0] == '0') || strspn(tok, "0123456789") != n || n > 6)
                return NULL;
            cur = cJSON_GetArrayItem(cur, atoi_dec(tok));
        } else {
            return NULL;
        }
        if (!cur)
            return NULL;
        if (*p == '\0')
            return cur;
        p++; /* the '/' */
    }
}

core_code api_sweep_job_create(const char *unit_json,
                               size_t unit_len,
                               const api_request *req,
                               int full,
                               api_sweep_job **out,
                               api_report *rep)
{
    *out = NULL;
    const api_sweep_request *r = req->sweep;
    if (!r)
        return api_report_add(rep, CORE_E_INTERNAL, "", "sweep request without its members");
    api_sweep_job *job = core_calloc(1, sizeof *job);
    if (!job)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    core_code rc = CORE_OK;
    job->req = req;
    job->r = r;
    job->doc = api_json_parse(unit_json, unit_len, rep);
    if (!job->doc) {
        rc = rep->code ? rep->code : CORE_E_NOMEM;
        goto fail;
    }
    for (size_t i = 0; i < r->n_params; i++)
        for (size_t j = 0; j < r->p[i].n_ptr; j++) {
            char where[API_PTR_MAX];
            if (!r->p[i].list)
                snprintf(where, sizeof where, "/parameters/%zu/pointer", i);
            else
                snprintf(where, sizeof where, "/parameters/%zu/pointers/%zu", i, j);
            if (!cJSON_IsNumber(resolve(job->doc, r->p[i].pointer[j])))
                api_report_add(rep, API_E_SCHEMA, where,
                               "'%.60s' does not address a number in the unit", r->p[i].pointer[j]);
        }
    if (rep->n || rep->n_dropped) {
        rc = rep->code;
        goto fail;
    }
    job->n0 = r->p[0].n;
    job->n1 = r->n_params == 2 ? r->p[1].n : 1;
    job->n_points = job->n0 * job->n1;
    if (full) {
        job->pts = core_calloc(job->n_points, sizeof *job->pts);
        if (!job->pts) {
            rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
            goto fail;
        }
    }
    *out = job;
    return CORE_OK;
fail:
    api_sweep_job_destroy(job);
    return rc != CORE_OK ? rc : CORE_E_INTERNAL;
}

size_t api_sweep_max_chunks(const api_sweep_job *job, size_t max_chunks)
{
    if (!job || max_chunks == 0)
        return 1;
    return api_chunks_clamp(job->r->n_params == 2 ? job->n1 : job->n0, max_chunks);
}

static void invalid(api_sweep_point *pt, const char *where, const char *detail)
{
    pt->valid = 0;
    /* the detail may carry API_DETAIL_SEP and a sentence: the message part is enough */
    size_t n = strcspn(detail, API_DETAIL_SEP);
    snprintf(pt->reason, sizeof pt->reason, "%s%s%.*s", where, where[0] ? ": " : "", (int)n,
             detail);
}

/* Stability figures of modes into pt. */
static void take_modes(api_sweep_point *pt, const core_modes *m, size_t n_modes)
{
    pt->stable = m->stable;
    pt->max_real = m->max_real;
    pt->min_zeta = NAN;
    pt->n_freq = 0;
    for (size_t i = 0; i < m->n_modes; i++) {
        double z = m->modes[i].zeta;
        if (!(pt->min_zeta <= z))
            pt->min_zeta = z;
        if (pt->n_freq < n_modes && pt->n_freq < API_SWEEP_MAX_MODES)
            pt->freq_hz[pt->n_freq++] = api_rad_s_to_hz(m->modes[i].wd);
    }
}

/* Fatal for the job (not a point result): out of memory, cancelled. */
static int fatal(core_code c)
{
    return c == CORE_E_NOMEM || c == CORE_E_CANCELLED;
}

/* The analysis of one point on model (built from the point's unit). */
static core_code analyse(const api_sweep_job *job,
                         const core_model *model,
                         int nonlinear,
                         api_sweep_point *pt,
                         core_err *err)
{
    const api_sweep_request *r = job->r;
    core_err e;
    core_err_clear(&e);
    core_code rc = CORE_OK;
    core_static_ws *sws = NULL;
    core_static_result *sres = NULL;
    core_linearized *lin = NULL;
    core_eig_ws *ews = NULL;
    core_modes *modes = NULL;
    pt->found = 1;
    pt->load_factor = 1.0;
    pt->disp_hub = pt->ecc_hub = pt->disp_rim_top = pt->disp_rim_bottom = NAN;
    if (r->analysis == API_ANALYSIS_STATIC) {
        sws = core_static_ws_create(model, &e);
        sres = sws ? core_static_result_create(model, r->n_modes, &e) : NULL;
        if (!sres) {
            rc = e.code ? e.code : CORE_E_NOMEM;
            goto done;
        }
        core_static_params par;
        core_static_params_default(&par);
        if (r->continuation_steps > 0) {
            par.step_max = 1.0 / (double)r->continuation_steps;
            par.step_initial = par.step_max;
        }
        rc = core_static_solve(model, r->omega, NULL, &par, sws, NULL, NULL, sres, &e);
        if (rc != CORE_OK)
            goto done;
        take_modes(pt, sres->modes, r->n_modes);
        pt->found = sres->found;
        pt->stable = sres->found && sres->stable;
        pt->load_factor = sres->load_factor;
        pt->disp_hub = sres->disp_hub;
        pt->ecc_hub = sres->ecc_hub;
        pt->disp_rim_top = sres->disp_rim_top;
        pt->disp_rim_bottom = sres->disp_rim_bottom;
        pt->n_brg =
            sres->n_bearings < API_SWEEP_MAX_BEARINGS ? sres->n_bearings : API_SWEEP_MAX_BEARINGS;
        for (size_t b = 0; b < pt->n_brg; b++)
            pt->brg_load[b] = hypot(sres->bearing_load[2 * b], sres->bearing_load[2 * b + 1]);
    } else {
        const core_model *an = model;
        if (nonlinear) {
            rc = core_linearized_create(model, NULL, &lin, &e);
            if (rc != CORE_OK)
                goto done;
            an = core_linearized_model(lin);
        }
        ews = core_eig_ws_create(an, &e);
        modes =
            ews ? core_modes_create(core_model_n_dof(an), core_model_n_nodes(an), r->n_modes, &e)
                : NULL;
        if (!modes) {
            rc = e.code ? e.code : CORE_E_NOMEM;
            goto done;
        }
        rc = core_eig_modes(an, r->omega, ews, modes, &e);
        if (rc == CORE_E_NOCONV && strcmp(e.where, "stationary point") == 0) {
            /* no stationary point (the fold): a result, unstable */
            pt->found = 0;
            pt->stable = 0;
            pt->max_real = pt->min_zeta = NAN;
            rc = CORE_OK;
        } else if (rc == CORE_OK) {
            take_modes(pt, modes, r->n_modes);
        }
    }
done:
    if (rc != CORE_OK) {
        if (fatal(rc)) {
            *err = e;
        } else {
            invalid(pt, e.where, e.detail[0] ? e.detail : "the analysis failed");
            rc = CORE_OK;
        }
    }
    core_modes_destroy(modes);
    core_eig_ws_destroy(ews);
    core_linearized_destroy(lin);
    core_static_result_destroy(sres);
    core_static_ws_destroy(sws);
    return rc;
}

/* One point: the edited document doc -> unit -> model -> analysis. */
static core_code run_point(const api_sweep_job *job, cJSON *doc, api_sweep_point *pt, core_err *err)
{
    core_code rc = CORE_OK;
    api_unit *unit = NULL;
    core_model *model = NULL;
    api_bearing_job *brg = NULL;
    api_report *rep = core_malloc(sizeof *rep);
    core_err e;
    core_err_clear(&e);
    memset(pt, 0, sizeof *pt);
    pt->valid = 1;
    pt->max_real = pt->min_zeta = NAN;
    if (!rep) {
        rc = core_err_set(err, CORE_E_NOMEM, "sweep", "out of memory");
        goto done;
    }
    api_report_init(rep);
    if (api_unit_parse_tree(doc, &unit, rep) != CORE_OK) { /* the edited unit, in memory */
        if (rep->code == CORE_E_NOMEM) {
            rc = core_err_set(err, CORE_E_NOMEM, "sweep", "out of memory");
            goto done;
        }
        invalid(pt, rep->n ? rep->errors[0].where : "",
                rep->n ? rep->errors[0].detail : "the unit is invalid");
        goto done;
    }
    rc = core_model_create(api_unit_core(unit), &model, &e);
    if (rc != CORE_OK) {
        if (fatal(rc)) {
            *err = e;
            goto done;
        }
        invalid(pt, e.where, e.detail);
        rc = CORE_OK;
        goto done;
    }
    /* geometry bearings: coefficients at the analysis speed, the model rebuilt with them */
    api_report_init(rep);
    rc = api_bearing_job_create(unit, job->req, &model, &brg, rep);
    if (rc != CORE_OK) {
        if (fatal(rc)) {
            rc = core_err_set(err, rc, "sweep", "out of memory");
            goto done;
        }
        invalid(pt, rep->n ? rep->errors[0].where : "",
                rep->n ? rep->errors[0].detail : "the bearings could not be evaluated");
        rc = CORE_OK;
        goto done;
    }
    const core_unit *u = api_unit_core(unit);
    rc = analyse(job, model, u->has_generator && u->generator.model == CORE_UMP_NONLINEAR, pt, err);
done:
    if (rc == CORE_OK)
        pt->done = 1;
    api_bearing_job_destroy(brg);
    core_model_destroy(model);
    api_unit_destroy(unit);
    core_free(rep);
    return rc;
}

/* Chunk k's grid points [*p0, *p1): whole rows of the grid. */
static void
chunk_points(const api_sweep_job *job, size_t k, size_t n_chunks, size_t *p0, size_t *p1)
{
    size_t rows = job->r->n_params == 2 ? job->n1 : job->n0;
    size_t per_row = job->n_points / rows;
    size_t r0, r1;
    api_chunk_range(rows, k, n_chunks, &r0, &r1);
    *p0 = r0 * per_row;
    *p1 = r1 * per_row;
}

core_code api_sweep_run_chunk(api_sweep_job *job,
                              size_t k,
                              size_t n_chunks,
                              core_progress_fn progress,
                              void *ctx,
                              core_err *err)
{
    if (!job || !job->pts || n_chunks == 0 || k >= n_chunks)
        return core_err_set(err, CORE_E_INVALID, "api_sweep_run_chunk",
                            "chunk %zu of %zu does not exist", k, n_chunks);
    const api_sweep_request *r = job->r;
    size_t p0, p1;
    chunk_points(job, k, n_chunks, &p0, &p1);
    if (p0 == p1)
        return CORE_OK;
    core_code rc = CORE_OK;
    cJSON *doc = cJSON_Duplicate(job->doc, 1);
    cJSON *item[API_SWEEP_MAX_PARAMS][API_SWEEP_MAX_LINKED] = {{NULL}};
    if (!doc) {
        rc = core_err_set(err, CORE_E_NOMEM, "sweep", "out of memory");
        goto done;
    }
    for (size_t i = 0; i < r->n_params; i++)
        for (size_t j = 0; j < r->p[i].n_ptr; j++)
            item[i][j] = resolve(doc, r->p[i].pointer[j]); /* checked at creation */
    for (size_t p = p0; p < p1 && rc == CORE_OK; p++) {
        size_t idx[2] = {p % job->n0, p / job->n0};
        for (size_t i = 0; i < r->n_params; i++)
            for (size_t j = 0; j < r->p[i].n_ptr; j++)
                cJSON_SetNumberValue(item[i][j], r->p[i].values[idx[i]]);
        rc = run_point(job, doc, &job->pts[p], err);
        if (rc == CORE_OK && progress && progress(ctx, (double)(p + 1 - p0) / (double)(p1 - p0)))
            rc = core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    }
done:
    cJSON_Delete(doc);
    return rc;
}

core_code api_sweep_finish(api_sweep_job *job, cJSON **out, core_err *err)
{
    *out = NULL;
    if (!job || !job->pts)
        return core_err_set(err, CORE_E_INVALID, "api_sweep_finish", "no sweep to finish");
    for (size_t p = 0; p < job->n_points; p++)
        if (!job->pts[p].done)
            return core_err_set(err, CORE_E_INTERNAL, "api_sweep_finish",
                                "grid point %zu has not run", p);
    return api_sweep_result(job->r, job->pts, out, err);
}

/* ---- chunk blobs (api/chunk_blob.h) -------------------------------------------------- */

core_code
api_sweep_save_chunk(const api_sweep_job *job, size_t k, size_t n_chunks, api_buf *w, core_err *err)
{
    size_t p0, p1;
    chunk_points(job, k, n_chunks, &p0, &p1);
    for (size_t p = p0; p < p1; p++)
        if (!job->pts[p].done)
            return api_blob_not_run(err, k, "grid point", p);
    api_blob_u64(w, p0);
    api_blob_u64(w, p1);
    for (size_t p = p0; p < p1; p++) {
        const api_sweep_point *pt = &job->pts[p];
        const uint64_t flags[3] = {(uint64_t)pt->valid, (uint64_t)pt->found, (uint64_t)pt->stable};
        for (int i = 0; i < 3; i++)
            api_blob_u64(w, flags[i]);
        api_blob_str(w, pt->reason);
        const double v[7] = {pt->max_real, pt->min_zeta,     pt->load_factor,    pt->disp_hub,
                             pt->ecc_hub,  pt->disp_rim_top, pt->disp_rim_bottom};
        api_blob_f64s(w, v, 7);
        api_blob_u64(w, pt->n_freq);
        api_blob_f64s(w, pt->freq_hz, pt->n_freq);
        api_blob_u64(w, pt->n_brg);
        api_blob_f64s(w, pt->brg_load, pt->n_brg);
    }
    return CORE_OK;
}

/* One point as api_sweep_save_chunk wrote it, into pt (the caller's scratch). */
static void read_point(api_blob_reader *r, api_sweep_point *pt)
{
    static const char what[] = "a grid point";
    memset(pt, 0, sizeof *pt);
    pt->done = 1;
    pt->valid = (int)api_blob_get_count(r, what, 1);
    pt->found = (int)api_blob_get_count(r, what, 1);
    pt->stable = (int)api_blob_get_count(r, what, 1);
    api_blob_get_str(r, pt->reason, sizeof pt->reason, what);
    double v[7];
    api_blob_get_f64s(r, v, 7, what);
    pt->max_real = v[0];
    pt->min_zeta = v[1];
    pt->load_factor = v[2];
    pt->disp_hub = v[3];
    pt->ecc_hub = v[4];
    pt->disp_rim_top = v[5];
    pt->disp_rim_bottom = v[6];
    pt->n_freq = api_blob_get_count(r, what, API_SWEEP_MAX_MODES);
    api_blob_get_f64s(r, pt->freq_hz, pt->n_freq, what);
    pt->n_brg = api_blob_get_count(r, what, API_SWEEP_MAX_BEARINGS);
    api_blob_get_f64s(r, pt->brg_load, pt->n_brg, what);
}

core_code api_sweep_load_chunk(
    api_sweep_job *job, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err)
{
    if (!job->pts)
        return core_err_set(err, CORE_E_INVALID, "api_sweep_load_chunk", "no sweep to load into");
    size_t p0, p1;
    chunk_points(job, k, n_chunks, &p0, &p1);
    api_blob_expect(r, "the first grid point", p0);
    api_blob_expect(r, "the end grid point", p1);
    for (size_t p = p0; p < p1 && !r->bad; p++) {
        api_sweep_point pt;
        read_point(r, &pt);
        if (commit && !r->bad)
            job->pts[p] = pt;
    }
    return CORE_OK;
}

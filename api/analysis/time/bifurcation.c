/* api/analysis/time/bifurcation.c — "bifurcation": the rub response stepped up in speed with
 * continuation (each speed starts from the last state of the one below), every speed's
 * Poincare section of the turbine node classified (period-n or loss of periodicity, paper F);
 * with "parallel_segments" the speed range is split into segments that start from their own
 * stationary point and run side by side as chunks. The family's job: api/analysis/time/rub_int.h.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis.h"
#include "api/analysis/time/rub_int.h"
#include "api/units.h"
#include "core/mem.h"
#include "core/static.h"
#include "core/transient.h"

/* Progress of one transient run mapped into the chunk's fraction. */
typedef struct sub_progress {
    core_progress_fn fn;
    void *ctx;
    double base, scale;
} sub_progress;

static int sub_cb(void *p, double f)
{
    const sub_progress *s = p;
    return s->fn ? s->fn(s->ctx, s->base + s->scale * f) : 0;
}
/* The requested start state of a segment into q0 (n_dof) / v0: rest (zero), or the static
 * equilibrium at omega. */
static core_code
segment_start(api_rub_job *job, double omega, double *q0, double *v0, core_err *err)
{
    memset(q0, 0, job->n_dof * sizeof *q0);
    memset(v0, 0, job->n_dof * sizeof *v0);
    if (job->r->initial != CORE_TRANSIENT_STATIC)
        return CORE_OK;
    core_static_ws *ws = core_static_ws_create(job->model, err);
    core_static_result *sr = core_static_result_create(job->model, 1, err);
    core_code rc = CORE_OK;
    if (!ws || !sr) {
        rc = err && err->code ? err->code : CORE_E_NOMEM;
        goto done;
    }
    rc = core_static_solve(job->model, omega, NULL, NULL, ws, NULL, NULL, sr, err);
    if (rc == CORE_OK && !sr->found)
        rc = core_err_set(err, CORE_E_NOCONV, "initial",
                          "no static equilibrium under the constant loads at %.6g rad/s", omega);
    if (rc == CORE_OK)
        memcpy(q0, sr->q, job->n_dof * sizeof *q0);
done:
    core_static_result_destroy(sr);
    core_static_ws_destroy(ws);
    return rc;
}
static core_code keep_speed(api_rub_job *job, size_t i, const core_transient_result *res)
{
    api_rub_speed *sp = &job->speeds[i];
    double d = job->clearance, w = job->req->omegas[i];
    size_t n = res->n_sections;
    core_free(sp->sec);
    sp->sec = core_malloc((n ? n : 1) * 2 * sizeof *sp->sec);
    double *pts = core_malloc((n ? n : 1) * 4 * sizeof *pts);
    if (!sp->sec || !pts) {
        core_free(pts);
        return CORE_E_NOMEM;
    }
    /* section rows: x, y (displacements), then x', y' (out DOFs are the turbine's x, y) */
    for (size_t k = 0; k < n; k++) {
        const double *s = res->section + k * 4;
        sp->sec[2 * k] = s[0] / d;
        sp->sec[2 * k + 1] = s[1] / d;
        pts[4 * k] = s[0] / d;
        pts[4 * k + 1] = s[1] / d;
        pts[4 * k + 2] = s[2] / (w * d);
        pts[4 * k + 3] = s[3] / (w * d);
    }
    sp->n_sec = n;
    sp->period = api_rub_period(pts, n, 4, API_RUB_MAX_PERIOD, job->r->period_tol);
    sp->max_contact_force = res->max_contact_force;
    sp->contact_fraction = res->contact_fraction;
    sp->backward_fraction = res->backward_fraction;
    sp->radius_max = res->radius_max;
    sp->radius_min = res->radius_min;
    sp->done = 1;
    core_free(pts);
    return CORE_OK;
}
static core_code run_bifurcation(api_rub_job *job,
                                 size_t k,
                                 size_t i0,
                                 size_t i1,
                                 core_progress_fn progress,
                                 void *ctx,
                                 core_err *err)
{
    const api_request *req = job->req;
    core_reduce *rd = NULL;
    core_transient *own = NULL, *tr = NULL;
    double *q0 = NULL, *v0 = NULL;
    core_code rc = CORE_OK;
    size_t cur = i0; /* the speed being run, for error messages */
    if (i0 >= i1)
        return CORE_OK;
    if (k == 0) {
        tr = job->tr; /* made at creation, at the first speed */
        q0 = job->q0;
        v0 = job->v0;
    } else {
        q0 = core_calloc(job->n_dof, sizeof *q0);
        v0 = core_calloc(job->n_dof, sizeof *v0);
        if (!q0 || !v0) {
            rc = core_err_set(err, CORE_E_NOMEM, "bifurcation", "out of memory");
            goto done;
        }
        if (job->r->reduced) {
            rc = api_rub_compute_reduction(job->model, job->mask, &job->r->red, req->omegas[0], &rd,
                                           err);
            if (rc != CORE_OK)
                goto done;
        }
        core_transient_params p;
        api_rub_transient_params(job, req->omegas[i0], &p);
        p.q0 = q0;
        p.v0 = v0;
        p.revolutions = job->r->transient_revolutions + (double)job->r->sections;
        p.initial = CORE_TRANSIENT_GIVEN;
        p.summary_revolutions = job->r->sections;
        rc = core_transient_create(job->model, rd, &p, &own, err);
        if (rc != CORE_OK)
            goto done;
        tr = own;
    }
    job->seg_start[i0] = 1;
    size_t n = i1 - i0;
    /* the warm-up counts as one more speed for progress */
    double scale = 1.0 / (double)(n + 1);
    for (size_t i = i0; i < i1; i++) {
        cur = i;
        if (i == i0) {
            rc = core_transient_set_speed(tr, req->omegas[i], err);
            if (rc == CORE_OK)
                rc = segment_start(job, req->omegas[i], q0, v0, err);
            if (rc != CORE_OK)
                goto done;
            sub_progress sp = {progress, ctx, 0.0, scale};
            rc = core_transient_run(tr, progress ? sub_cb : NULL, &sp, err);
            if (rc != CORE_OK)
                goto done;
            core_transient_state(tr, q0, v0);
        } else {
            rc = core_transient_set_speed(tr, req->omegas[i], err);
            if (rc != CORE_OK)
                goto done;
        }
        sub_progress sp = {progress, ctx, scale * (double)(i - i0 + 1), scale};
        rc = core_transient_run(tr, progress ? sub_cb : NULL, &sp, err);
        if (rc != CORE_OK)
            goto done;
        if (keep_speed(job, i, core_transient_result_get(tr)) != CORE_OK) {
            rc = core_err_set(err, CORE_E_NOMEM, "bifurcation", "out of memory");
            goto done;
        }
        core_transient_state(tr, q0, v0); /* continuation: the next speed starts here */
    }
    if (progress && progress(ctx, 1.0))
        rc = api_rub_cancelled(err);
done:
    if (rc != CORE_OK && rc != CORE_E_CANCELLED && err && cur < i1) {
        /* say where: a failing speed of a sweep is the first thing a user wants to know */
        char d[sizeof err->detail];
        snprintf(d, sizeof d, "at %.6g rpm: %.200s", req->speeds_rpm[cur], err->detail);
        snprintf(err->detail, sizeof err->detail, "%s", d);
    }
    core_transient_destroy(own);
    core_reduce_destroy(rd);
    if (k != 0) {
        core_free(q0);
        core_free(v0);
    }
    return rc;
}
core_code api_bifurcation_create(const api_job_env *env, api_rub_job **out, api_report *rep)
{
    *out = NULL;
    api_rub_job *job = api_rub_job_new(env, rep);
    if (!job)
        return rep->code;
    core_code rc = api_rub_initial_state(job, rep);
    if (rc != CORE_OK)
        return api_rub_done(job, rc, out);
    const core_unit *u = api_unit_core(job->unit);
    if (!u->has_turbine)
        return api_rub_done(
            job,
            api_report_add(rep, CORE_E_INVALID, "/type",
                           "a bifurcation analysis needs a turbine: its Poincare points "
                           "are the turbine node's, normalised by the clearance"),
            out);
    job->turbine_node = core_model_turbine_node(job->model);
    job->clearance = u->turbine.clearance;
    api_rub_add_pt(job, "turbine", job->turbine_node, 0);
    size_t ns = job->req->n_speeds;
    job->speeds = core_calloc(ns, sizeof *job->speeds);
    job->seg_start = core_calloc(ns, 1);
    if (!job->speeds || !job->seg_start)
        return api_rub_done(job, api_rub_nomem(rep), out);
    /* this simulation serves chunk 0 (other chunks make their own) */
    const api_rub_request *r = job->r;
    core_transient_params p;
    api_rub_transient_params(job, job->req->omegas[0], &p);
    p.revolutions = r->transient_revolutions + (double)r->sections;
    p.initial = CORE_TRANSIENT_GIVEN;
    p.summary_revolutions = r->sections;
    return api_rub_done(job, api_rub_simulation(job, &p, rep), out);
}
size_t api_bifurcation_max_chunks(const api_rub_job *job, size_t max_chunks)
{
    return api_chunks_clamp(
        job->r->parallel_segments ? job->req->n_speeds / API_RUB_SEGMENT_MIN : 1, max_chunks);
}
core_code api_bifurcation_run(api_rub_job *job,
                              size_t k,
                              size_t n_chunks,
                              core_progress_fn progress,
                              void *ctx,
                              core_err *err)
{
    size_t i0, i1;
    api_chunk_range(job->req->n_speeds, k, n_chunks, &i0, &i1);
    return run_bifurcation(job, k, i0, i1, progress, ctx, err);
}
core_code api_bifurcation_finish(api_rub_job *job, cJSON **out, core_err *err)
{
    const api_request *req = job->req;
    const api_rub_request *r = job->r;

    for (size_t i = 0; i < req->n_speeds; i++)
        if (!job->speeds[i].done)
            return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                                "speed %zu of the bifurcation has not run", i);
    api_rub_bifurcation_out o = {
        job->model,     req->n_speeds,  req->speeds_rpm,          job->speeds,
        job->seg_start, job->clearance, r->transient_revolutions, r->sections,
        r->period_tol,  r->reduced};
    return api_rub_result_bifurcation(&o, out, err);
}

/* ---- chunk blobs (api/chunk_blob.h) -------------------------------------------------- */

core_code
api_bifurcation_save(const api_rub_job *job, size_t k, size_t n_chunks, api_buf *w, core_err *err)
{
    size_t i0, i1;
    api_blob_range(w, job->req->n_speeds, k, n_chunks, &i0, &i1);
    for (size_t i = i0; i < i1; i++) {
        const api_rub_speed *sp = &job->speeds[i];
        if (!sp->done)
            return api_blob_not_run(err, k, "speed", i);
        api_blob_u64(w, (uint64_t)sp->period);
        const double v[5] = {sp->max_contact_force, sp->contact_fraction, sp->backward_fraction,
                             sp->radius_max, sp->radius_min};
        api_blob_f64s(w, v, 5);
        api_blob_u64(w, sp->n_sec);
        api_blob_f64s(w, sp->sec, 2 * sp->n_sec);
    }
    return CORE_OK;
}

/* Speed i as api_bifurcation_save wrote it into sp (its sections newly allocated, or NULL on
 * failure); CORE_E_NOMEM or CORE_OK (a reader failure is r's). */
static core_code load_speed(api_blob_reader *r, api_rub_speed *sp)
{
    static const char what[] = "a speed's sections";
    memset(sp, 0, sizeof *sp);
    sp->period = (int)api_blob_get_count(r, what, API_RUB_MAX_PERIOD);
    double v[5];
    api_blob_get_f64s(r, v, 5, what);
    sp->max_contact_force = v[0];
    sp->contact_fraction = v[1];
    sp->backward_fraction = v[2];
    sp->radius_max = v[3];
    sp->radius_min = v[4];
    size_t n = api_blob_get_len(r, what, 16); /* two doubles a section */
    if (r->bad)
        return CORE_OK;
    sp->sec = core_malloc((n ? n : 1) * 2 * sizeof *sp->sec);
    if (!sp->sec)
        return CORE_E_NOMEM;
    api_blob_get_f64s(r, sp->sec, 2 * n, what);
    sp->n_sec = n;
    sp->done = 1;
    return CORE_OK;
}

/* All speeds are read into scratch first and swapped in at the end, so that neither a refused
 * blob nor running out of memory leaves part of a chunk written. */
core_code api_bifurcation_load(
    api_rub_job *job, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err)
{
    size_t i0, i1;
    api_blob_expect_range(r, "speed", job->req->n_speeds, k, n_chunks, &i0, &i1);
    if (r->bad || i0 >= i1)
        return CORE_OK;
    api_rub_speed *tmp = core_calloc(i1 - i0, sizeof *tmp);
    core_code rc = tmp ? CORE_OK : CORE_E_NOMEM;
    for (size_t i = i0; i < i1 && !r->bad && rc == CORE_OK; i++)
        rc = load_speed(r, &tmp[i - i0]);
    int keep = commit && rc == CORE_OK && !r->bad;
    for (size_t i = i0; tmp && i < i1; i++) {
        api_rub_speed *sp = &tmp[i - i0];
        if (keep) { /* swap: the state's old sections are freed below */
            api_rub_speed old = job->speeds[i];
            job->speeds[i] = *sp;
            *sp = old;
        }
        core_free(sp->sec);
    }
    core_free(tmp);
    if (keep)
        job->seg_start[i0] = 1; /* as run_bifurcation marks its segment */
    return rc == CORE_OK ? CORE_OK
                         : core_err_set(err, CORE_E_NOMEM, "bifurcation", "out of memory");
}

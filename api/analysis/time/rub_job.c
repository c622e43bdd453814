/* api/analysis/time/rub_job.c — running `reduction`, `transient` and `bifurcation` jobs
 * (api/analysis/time/rub_int.h).
 *
 * reduction: every chunk makes its own core_reduce (the transformation T is formed from M and
 *   K assembled at the range's first speed and kept over the range, as paper F reduces once;
 *   every chunk forms the same T, so the result does not depend on the split), then per speed
 *   the full model's modes (core_eig_modes) and the reduced system's (core_reduce_assemble +
 *   core_eig_modes_matrices). Modes are matched in api/analysis/time/rub_result.c.
 * transient: one simulation (chunk 0), made at job creation so that setup errors (contact on
 *   a massless turbine node, a singular reduced mass matrix) are refused with 422.
 * bifurcation: per chunk a contiguous speed segment [k n / N, (k + 1) n / N). Within a segment
 *   the speed is stepped up with the previous speed's final state (q, q') as the start
 *   (continuation, core_transient_set_speed + GIVEN); each speed runs transient_revolutions +
 *   sections revolutions and keeps the Poincare points (turbine x, y at omega t = 2 pi k) and
 *   the summary of the last `sections` revolutions. The first speed of every segment (the
 *   first chunk included) starts from the requested initial state and is run twice, the first
 *   run a warm-up whose final state starts the second. So one-chunk and chunked results are
 *   the same wherever the attractor at a segment's first speed is unique (to the integrator's
 *   tolerance); where attractors coexist (jump, hysteresis) a segment start may land on
 *   another branch than continuation would have. "parallel_segments": false gives one chunk
 *   (strict continuation over the whole range). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/analysis.h"
#include "api/analysis/time/rub_int.h"
#include "api/json_check.h"
#include "api/result.h"
#include "api/units.h"
#include "core/eig.h"
#include "core/mem.h"
#include "core/reduce.h"
#include "core/static.h"
#include "core/transient.h"

void api_rub_job_destroy(api_rub_job *job)
{
    if (!job)
        return;
    if (job->speeds)
        for (size_t i = 0; i < job->req->n_speeds; i++)
            core_free(job->speeds[i].sec);
    core_free(job->speeds);
    core_free(job->seg_start);
    core_transient_destroy(job->tr);
    core_reduce_destroy(job->rd);
    core_free(job->q0);
    core_free(job->v0);
    core_free(job->red_done);
    core_free(job->red);
    core_free(job->full);
    core_free(job->n_red);
    core_free(job->n_full);
    core_free(job->master);
    core_free(job->mask);
    core_free(job);
}

core_code api_rub_nomem(api_report *rep)
{
    return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
}

static core_code report_core(api_report *rep, const core_err *e, const char *pointer)
{
    return api_report_add(rep, e->code ? e->code : CORE_E_INTERNAL, pointer, "%s",
                          e->detail[0] ? e->detail : "the analysis could not be set up");
}

/* Master mask of the requested reduction (base: "" for a reduction analysis, "/reduction"
 * for a reduced transient / bifurcation). */
static core_code make_masters(api_rub_job *job, const char *base, api_report *rep)
{
    const api_rub_reduction *red = &job->r->red;
    size_t n = job->n_dof, n_nodes = core_model_n_nodes(job->model);
    core_err e;
    core_err_clear(&e);
    job->mask = core_calloc(n, 1);
    if (!job->mask)
        return api_rub_nomem(rep);
    char lp[API_PTR_MAX], mp[API_PTR_MAX];
    api_ptr_key(mp, base, "masters");
    core_code rc = CORE_OK;
    if (red->masters == API_RUB_MASTERS_DEFAULT) {
        rc = core_reduce_masters_default(job->model, job->mask, &e);
        if (rc != CORE_OK)
            return api_report_add(rep, CORE_E_INVALID, base[0] ? base : "",
                                  "the unit has no rigid body and no turbine for the default "
                                  "masters; give \"masters\"");
    } else {
        int nodes = red->masters == API_RUB_MASTERS_NODES;
        api_ptr_key(lp, mp, nodes ? "nodes" : "dofs");
        size_t lim = nodes ? n_nodes : n;
        for (size_t i = 0; i < red->n_list; i++)
            if (red->list[i] >= lim) {
                char p[API_PTR_MAX];
                api_ptr_index(p, lp, i);
                api_report_add(
                    rep, CORE_E_INVALID, p, "%s %zu does not exist: the model has %s 0 to %zu",
                    nodes ? "node" : "DOF", red->list[i], nodes ? "nodes" : "DOFs", lim - 1);
            }
        if (rep->n)
            return rep->code;
        rc = nodes ? core_reduce_masters_nodes(job->model, red->n_list, red->list, job->mask, &e)
                   : core_reduce_masters_dofs(n, red->n_list, red->list, job->mask, &e);
        if (rc != CORE_OK)
            return report_core(rep, &e, lp);
    }
    /* shaft masters come in whole nodes; bearing-support DOFs (after the shaft's) may join */
    size_t n_shaft = core_model_n_shaft_dof(job->model), n_shaft_master = 0;
    for (size_t i = 0; i < n; i++) {
        job->n_master += job->mask[i] != 0;
        n_shaft_master += i < n_shaft && job->mask[i] != 0;
    }
    if (job->n_master == n)
        return api_report_add(rep, CORE_E_INVALID, mp, "every DOF is a master: nothing to reduce");
    if (n_shaft_master % CORE_DOF_PER_NODE != 0 || n_shaft_master == 0)
        /* the reduced eigen-analysis groups shaft coordinates 4 by 4 for the whirl */
        return api_report_add(rep, CORE_E_INVALID, red->masters == API_RUB_MASTERS_DOFS ? lp : mp,
                              "the shaft DOFs among the masters must be whole nodes, a multiple "
                              "of 4 (x, y, rx, ry; got %zu, duplicates counted once); "
                              "bearing-support DOFs may be added singly",
                              n_shaft_master);
    job->master = core_malloc(job->n_master * sizeof *job->master);
    if (!job->master)
        return api_rub_nomem(rep);
    for (size_t i = 0, j = 0; i < n; i++)
        if (job->mask[i])
            job->master[j++] = i;
    return CORE_OK;
}

/* A reduction computed on model at omega: *out new. */
core_code api_rub_compute_reduction(const core_model *model,
                                    const unsigned char *mask,
                                    const api_rub_reduction *red,
                                    double omega,
                                    core_reduce **out,
                                    core_err *err)
{
    /* dense M, K up to CORE_REDUCE_DENSE_MAX_DOF, band storage beyond (core/reduce.h) */
    core_code rc = core_reduce_create(core_model_n_dof(model), mask, out, err);
    if (rc == CORE_OK)
        rc = core_reduce_compute_auto(*out, model, omega, red->method,
                                      red->method == CORE_REDUCE_GUYAN ? 1 : red->iterations, err);
    if (rc != CORE_OK) {
        core_reduce_destroy(*out);
        *out = NULL;
    }
    return rc;
}

void api_rub_add_pt(api_rub_job *job, const char *name, size_t node, int dedupe)
{
    if (dedupe)
        for (size_t i = 0; i < job->n_pts; i++)
            if (job->pts[i].node == node)
                return;
    api_rub_point *p = &job->pts[job->n_pts++];
    snprintf(p->name, sizeof p->name, "%s", name);
    p->node = node;
    p->z = core_model_node_z(job->model, node);
}

/* Transient points: requested (names resolved), or turbine, rigid bodies, generator. */
static core_code resolve_points(api_rub_job *job, api_report *rep)
{
    const core_unit *u = api_unit_core(job->unit);
    const api_rub_request *r = job->r;
    char name[64];
    if (r->n_points == 0) {
        if (u->has_turbine)
            api_rub_add_pt(job, "turbine", core_model_turbine_node(job->model), 1);
        for (size_t i = 0; i < u->n_bodies && job->n_pts < API_RUB_MAX_POINTS; i++) {
            api_component_name(name, sizeof name, u->bodies[i].name, "rigid body", i);
            api_rub_add_pt(job, name, core_model_body_node(job->model, i), 1);
        }
        if (u->has_generator)
            api_rub_add_pt(job, "generator", core_model_generator_node(job->model), 1);
        if (job->n_pts == 0)
            api_rub_add_pt(job, "node 0", 0, 0);
        return CORE_OK;
    }
    for (size_t k = 0; k < r->n_points; k++) {
        const api_point *pt = &r->points[k];
        char ptr[API_PTR_MAX];
        api_ptr_index(ptr, "/points", k);
        size_t node = api_point_node(job->unit, job->model, pt, ptr, rep);
        if (node != (size_t)-1)
            api_rub_add_pt(job, pt->label, node, 0);
    }
    return rep->n || rep->n_dropped ? rep->code : CORE_OK;
}

/* Pointer of a transient setup error (core_transient_create's where). */
static const char *transient_pointer(const core_err *e)
{
    if (strcmp(e->where, "revolutions") == 0)
        return "/revolutions";
    if (strcmp(e->where, "initial") == 0)
        return "/initial";
    if (strcmp(e->where, "speed") == 0)
        return "/speed_rpm";
    /* the turbine's contact (core/contact.c "turbine.*", core/transient.c "turbine") */
    if (strncmp(e->where, "turbine", 7) == 0)
        return "/model";
    return "";
}

void api_rub_transient_params(const api_rub_job *job, double omega, core_transient_params *p)
{
    const api_rub_request *r = job->r;
    core_transient_params_default(p);
    p->omega = omega;
    p->rtol = r->rtol;
    p->atol_disp = r->atol;
    p->slip_scale = r->slip_scale;
    p->events = r->events;
    p->integrator = (core_ode_method)r->integrator;
    p->n_out = 2 * job->n_pts;
    p->out_dofs = job->out_dofs;
    p->max_sections = r->sections;
    p->q0 = job->q0;
    p->v0 = job->v0;
}

/* A reduction job's state: the masters, per-speed storage of the full and reduced modes, and
 * the reduction formed once here so that a singular K_ii is the request's error (422). */
static core_code create_reduction(api_rub_job *job, api_report *rep)
{
    const api_request *req = job->req;
    const api_rub_request *r = job->r;
    size_t ns = req->n_speeds;
    core_err e;
    core_err_clear(&e);
    core_code rc = make_masters(job, "", rep);
    if (rc != CORE_OK)
        return rc;
    /* the reduced system has n_master / 2 conjugate pairs at most */
    job->cap = req->n_modes;
    job->n_full = core_calloc(ns, sizeof *job->n_full);
    job->n_red = core_calloc(ns, sizeof *job->n_red);
    job->full = core_calloc(ns * job->cap, sizeof *job->full);
    job->red = core_calloc(ns * job->cap, sizeof *job->red);
    job->red_done = core_calloc(ns, 1);
    if (!job->n_full || !job->n_red || !job->full || !job->red || !job->red_done)
        return api_rub_nomem(rep);
    /* the reduction must exist: form it once here so that a singular K_ii is a 422 */
    core_reduce *rd = NULL;
    rc = api_rub_compute_reduction(job->an_model, job->mask, &r->red, req->omegas[0], &rd, &e);
    core_reduce_destroy(rd);
    if (rc != CORE_OK)
        return report_core(rep, &e, rc == CORE_E_NOMEM ? "" : "/masters");
    return CORE_OK;
}

/* A job of the request with its model, before the analysis' own set-up. */
api_rub_job *api_rub_job_new(const api_job_env *env, api_report *rep)
{
    api_rub_job *job = core_calloc(1, sizeof *job);
    if (!job) {
        api_rub_nomem(rep);
        return NULL;
    }
    job->model = env->model;
    job->an_model = env->an_model ? env->an_model : env->model;
    job->unit = env->unit;
    job->req = env->req;
    job->r = env->req->rub;
    job->n_dof = core_model_n_dof(env->model);
    if (!job->r) {
        api_report_add(rep, CORE_E_INTERNAL, "", "the request was not parsed");
        api_rub_job_destroy(job);
        return NULL;
    }
    return job;
}

/* What transient and bifurcation share before their own points: the initial state. */
core_code api_rub_initial_state(api_rub_job *job, api_report *rep)
{
    const api_rub_request *r = job->r;
    if (r->initial == CORE_TRANSIENT_GIVEN && r->n_dof_given != job->n_dof)
        return api_report_add(rep, CORE_E_INVALID, "/initial/q",
                              "must have one entry per DOF of the model (%zu = 4 x %zu nodes; "
                              "got %zu)",
                              job->n_dof, core_model_n_nodes(job->model), r->n_dof_given);
    job->q0 = core_calloc(job->n_dof, sizeof *job->q0);
    job->v0 = core_calloc(job->n_dof, sizeof *job->v0);
    if (!job->q0 || !job->v0)
        return api_rub_nomem(rep);
    if (r->initial == CORE_TRANSIENT_GIVEN) {
        memcpy(job->q0, r->q0, job->n_dof * sizeof *job->q0);
        if (r->v0)
            memcpy(job->v0, r->v0, job->n_dof * sizeof *job->v0);
    }
    return CORE_OK;
}

/* What they share after: the output DOFs, the reduction of "model": "reduced", and the
 * simulation itself with parameters p (setup errors are the request's, 422). */
core_code api_rub_simulation(api_rub_job *job, core_transient_params *p, api_report *rep)
{
    const api_rub_request *r = job->r;
    core_err e;
    core_err_clear(&e);
    for (size_t i = 0; i < job->n_pts; i++) {
        job->out_dofs[2 * i] = core_dof(job->pts[i].node, CORE_DOF_X);
        job->out_dofs[2 * i + 1] = core_dof(job->pts[i].node, CORE_DOF_Y);
    }
    core_code rc;
    if (r->reduced) {
        rc = make_masters(job, "/reduction", rep);
        if (rc != CORE_OK)
            return rc;
        rc = api_rub_compute_reduction(job->model, job->mask, &r->red, job->req->omegas[0],
                                       &job->rd, &e);
        if (rc != CORE_OK)
            return report_core(rep, &e, rc == CORE_E_NOMEM ? "" : "/reduction");
    }
    rc = core_transient_create(job->model, job->rd, p, &job->tr, &e);
    if (rc != CORE_OK)
        return report_core(rep, &e, rc == CORE_E_NOMEM ? "" : transient_pointer(&e));
    return CORE_OK;
}

/* The job, or NULL with *rc and rep when setup (rc_setup) failed. */
core_code api_rub_done(api_rub_job *job, core_code rc, api_rub_job **out)
{
    if (rc != CORE_OK) {
        api_rub_job_destroy(job);
        return rc;
    }
    *out = job;
    return CORE_OK;
}

core_code api_reduction_create(const api_job_env *env, api_rub_job **out, api_report *rep)
{
    *out = NULL;
    api_rub_job *job = api_rub_job_new(env, rep);
    return job ? api_rub_done(job, create_reduction(job, rep), out) : rep->code;
}

core_code api_transient_create(const api_job_env *env, api_rub_job **out, api_report *rep)
{
    *out = NULL;
    api_rub_job *job = api_rub_job_new(env, rep);
    if (!job)
        return rep->code;
    core_code rc = api_rub_initial_state(job, rep);
    if (rc == CORE_OK)
        rc = resolve_points(job, rep);
    if (rc != CORE_OK)
        return api_rub_done(job, rc, out);
    const api_rub_request *r = job->r;
    core_transient_params p;
    api_rub_transient_params(job, job->req->omegas[0], &p);
    p.omega_end = api_rpm_to_rad_s(r->speed_end_rpm);
    p.revolutions = r->revolutions;
    p.initial = (core_transient_initial)r->initial;
    p.summary_revolutions = r->summary_revolutions;
    p.series_revolutions =
        r->series_revolutions > 0 ? r->series_revolutions : (double)r->summary_revolutions;
    p.n_samples = r->output_points;
    return api_rub_done(job, api_rub_simulation(job, &p, rep), out);
}

size_t api_reduction_max_chunks(const api_rub_job *job, size_t max_chunks)
{
    return api_chunks_clamp(job->req->n_speeds / 2, max_chunks);
}

core_code api_rub_cancelled(core_err *err)
{
    return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
}

/* ---- reduction ---------------------------------------------------------------------- */

static void keep_modes(const core_modes *m, size_t cap, size_t *n, api_rub_mode *out)
{
    *n = m->n_modes < cap ? m->n_modes : cap;
    for (size_t j = 0; j < *n; j++) {
        out[j].wd = m->modes[j].wd;
        out[j].wn = m->modes[j].wn;
        out[j].zeta = m->modes[j].zeta;
        out[j].whirl = (int)m->modes[j].whirl;
    }
}

static core_code run_reduction(
    api_rub_job *job, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    const api_request *req = job->req;
    size_t n = job->n_dof, nm = job->n_master;
    core_reduce *rd = NULL;
    core_eig_ws *ws = NULL, *wsr = NULL;
    core_modes *mf = NULL, *mr = NULL;
    double *Mr = NULL, *Cr = NULL, *Gr = NULL, *Kr = NULL;
    core_code rc =
        api_rub_compute_reduction(job->an_model, job->mask, &job->r->red, req->omegas[0], &rd, err);
    if (rc != CORE_OK)
        goto done;
    /* the full model's modes: the banded solver where the reduction is banded */
    ws = core_eig_ws_create_solver(
        job->an_model, n > CORE_REDUCE_DENSE_MAX_DOF ? CORE_EIG_AUTO : CORE_EIG_DENSE, err);
    wsr = core_eig_ws_create_n(nm, err);
    size_t nm_shaft = 0; /* masters ascend: the shaft's come first, supports after */
    for (size_t j = 0; j < nm; j++)
        nm_shaft += job->master[j] < core_model_n_shaft_dof(job->an_model);
    mf = core_modes_create(n, core_model_n_nodes(job->an_model), job->cap, err);
    mr = core_modes_create(nm, nm_shaft / CORE_DOF_PER_NODE, job->cap, err);
    Mr = core_malloc(nm * nm * sizeof *Mr);
    Cr = core_malloc(nm * nm * sizeof *Cr);
    Gr = core_malloc(nm * nm * sizeof *Gr);
    Kr = core_malloc(nm * nm * sizeof *Kr);
    if (!ws || !wsr || !mf || !mr || !Mr || !Cr || !Gr || !Kr) {
        rc = err && err->code ? err->code
                              : core_err_set(err, CORE_E_NOMEM, "reduction", "out of memory");
        goto done;
    }
    for (size_t i = i0; i < i1; i++) {
        if (progress && progress(ctx, (double)(i - i0) / (double)(i1 - i0))) {
            rc = api_rub_cancelled(err);
            goto done;
        }
        double w = req->omegas[i];
        rc = core_eig_modes(job->an_model, w, ws, mf, err);
        if (rc == CORE_OK)
            rc = core_reduce_assemble(rd, job->an_model, w, NULL, Mr, Cr, Gr, Kr, err);
        if (rc == CORE_OK)
            rc = core_eig_modes_matrices(nm, Mr, Cr, Gr, Kr, w, wsr, mr, err);
        if (rc != CORE_OK)
            goto done;
        keep_modes(mf, job->cap, &job->n_full[i], job->full + i * job->cap);
        keep_modes(mr, job->cap, &job->n_red[i], job->red + i * job->cap);
        job->red_done[i] = 1;
    }
    if (progress && progress(ctx, 1.0))
        rc = api_rub_cancelled(err);
done:
    core_free(Kr);
    core_free(Gr);
    core_free(Cr);
    core_free(Mr);
    core_modes_destroy(mr);
    core_modes_destroy(mf);
    core_eig_ws_destroy(wsr);
    core_eig_ws_destroy(ws);
    core_reduce_destroy(rd);
    return rc;
}

/* ---- bifurcation -------------------------------------------------------------------- */

core_code api_reduction_run(api_rub_job *job,
                            size_t k,
                            size_t n_chunks,
                            core_progress_fn progress,
                            void *ctx,
                            core_err *err)
{
    size_t i0, i1;
    api_chunk_range(job->req->n_speeds, k, n_chunks, &i0, &i1);
    return i0 < i1 ? run_reduction(job, i0, i1, progress, ctx, err) : CORE_OK;
}

core_code api_transient_run(api_rub_job *job,
                            size_t k,
                            size_t n_chunks,
                            core_progress_fn progress,
                            void *ctx,
                            core_err *err)
{
    (void)n_chunks;
    if (k != 0) /* one run: chunk 0 does it */
        return CORE_OK;
    if (progress && progress(ctx, 0.0))
        return api_rub_cancelled(err);
    core_code rc = core_transient_run(job->tr, progress, ctx, err);
    if (rc != CORE_OK)
        return rc;
    job->tr_done = 1;
    return CORE_OK;
}

static const char *initial_name(int initial)
{
    return initial == CORE_TRANSIENT_STATIC  ? "static"
           : initial == CORE_TRANSIENT_GIVEN ? "given"
                                             : "rest";
}

core_code api_reduction_finish(api_rub_job *job, cJSON **out, core_err *err)
{
    const api_request *req = job->req;
    const api_rub_request *r = job->r;

    for (size_t i = 0; i < req->n_speeds; i++)
        if (!job->red_done[i])
            return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                                "speed %zu of the reduction has not run", i);
    api_rub_reduction_out o = {job->model,
                               req->n_speeds,
                               req->speeds_rpm,
                               req->n_modes,
                               job->cap,
                               job->n_full,
                               job->n_red,
                               job->full,
                               job->red,
                               r->red.method == CORE_REDUCE_GUYAN ? "guyan"
                               : r->red.iterated                  ? "iterated_irs"
                                                                  : "irs",
                               r->red.method == CORE_REDUCE_GUYAN ? 0 : r->red.iterations,
                               job->n_master,
                               job->master};
    return api_rub_result_reduction(&o, out, err);
}

/* ---- reduction chunk blobs (api/chunk_blob.h) ----------------------------------------- */

static void save_modes(api_buf *w, size_t n, const api_rub_mode *m)
{
    api_blob_u64(w, n);
    for (size_t j = 0; j < n; j++) {
        const double v[3] = {m[j].wd, m[j].wn, m[j].zeta};
        api_blob_f64s(w, v, 3);
        api_blob_u64(w, (uint64_t)m[j].whirl);
    }
}

static size_t load_modes(api_blob_reader *r, size_t cap, api_rub_mode *m)
{
    static const char what[] = "a speed's modes";
    size_t n = api_blob_get_count(r, what, cap);
    for (size_t j = 0; j < n && !r->bad; j++) {
        double v[3];
        api_blob_get_f64s(r, v, 3, what);
        m[j].wd = v[0];
        m[j].wn = v[1];
        m[j].zeta = v[2];
        m[j].whirl = (int)api_blob_get_count(r, what, CORE_WHIRL_PLANAR);
    }
    return r->bad ? 0 : n;
}

core_code
api_reduction_save(const api_rub_job *job, size_t k, size_t n_chunks, api_buf *w, core_err *err)
{
    size_t i0, i1;
    api_blob_range(w, job->req->n_speeds, k, n_chunks, &i0, &i1);
    for (size_t i = i0; i < i1; i++) {
        if (!job->red_done[i])
            return api_blob_not_run(err, k, "speed", i);
        save_modes(w, job->n_full[i], job->full + i * job->cap);
        save_modes(w, job->n_red[i], job->red + i * job->cap);
    }
    return CORE_OK;
}

core_code api_reduction_load(
    api_rub_job *job, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err)
{
    size_t i0, i1, cap = job->cap;
    api_blob_expect_range(r, "speed", job->req->n_speeds, k, n_chunks, &i0, &i1);
    api_rub_mode *tmp = core_malloc(2 * cap * sizeof *tmp);
    if (!tmp)
        return core_err_set(err, CORE_E_NOMEM, "reduction", "out of memory");
    for (size_t i = i0; i < i1 && !r->bad; i++) {
        size_t nf = load_modes(r, cap, tmp), nr = load_modes(r, cap, tmp + cap);
        if (commit && !r->bad) {
            memcpy(job->full + i * cap, tmp, nf * sizeof *tmp);
            memcpy(job->red + i * cap, tmp + cap, nr * sizeof *tmp);
            job->n_full[i] = nf;
            job->n_red[i] = nr;
            job->red_done[i] = 1;
        }
    }
    core_free(tmp);
    return CORE_OK;
}

core_code api_transient_finish(api_rub_job *job, cJSON **out, core_err *err)
{
    const api_request *req = job->req;
    const api_rub_request *r = job->r;

    if (!job->tr_done)
        return core_err_set(err, CORE_E_INTERNAL, "api_job_finish", "the transient has not run");
    api_rub_transient_out o = {job->model,
                               req->speeds_rpm[0],
                               r->speed_end_rpm,
                               initial_name(r->initial),
                               r->reduced,
                               job->n_pts,
                               job->pts,
                               core_transient_result_get(job->tr),
                               r->revolutions,
                               r->summary_revolutions,
                               r->series_revolutions > 0 ? r->series_revolutions
                                                         : (double)r->summary_revolutions};
    return api_rub_result_transient(&o, out, err);
}

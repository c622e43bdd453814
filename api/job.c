/* api/job.c — one analysis job, JSON in to JSON out (see api/job.h).
 *
 * The job owns its unit, request, model and the core objects of its analysis (STYLE O5).
 * Sweeps are split into n_chunks contiguous speed ranges [k n / N, (k + 1) n / N) — the one
 * split formula, used by every sweep type — which the core computes independently, so
 * chunks may run concurrently from different threads; finish merges serially and the
 * result is identical whatever the split. No globals (STYLE T1). */
#include "api/job.h"

#include <stdio.h>
#include <string.h>

#include "api/bearing_int.h"
#include "api/calib_int.h"
#include "api/design_int.h"
#include "api/limits.h"
#include "api/margins.h"
#include "api/meas_int.h"
#include "api/plausible.h"
#include "api/request.h"
#include "api/result.h"
#include "api/rub_int.h"
#include "api/sweep_int.h"
#include "api/unit.h"
#include "core/campbell.h"
#include "core/eig.h"
#include "core/fe.h"
#include "core/linearize.h"
#include "core/mem.h"
#include "core/static.h"
#include "core/unbalance.h"

struct api_job {
    api_unit *unit;
    api_request *req;
    core_model *model;
    /* nonlinear pull: modal, campbell and unbalance_response run on the linearization about
     * the stationary point at each speed (MODEL §5), a model with the same mesh */
    core_linearized *lin;
    const core_model *an_model; /* lin's model, else model */
    /* static */
    core_static_ws *sws; /* made by the (single) chunk */
    core_static_result *sres;
    int static_done;
    /* modal */
    core_eig_ws *ws; /* made by the (single) chunk */
    core_modes *modes;
    int modal_done;
    /* campbell */
    core_campbell *cb;
    int cb_finished;
    /* unbalance_response */
    core_unbalance *ub;
    size_t n_points;
    api_result_point *points;
    /* reduction, transient, bifurcation (api/job_rub.c) */
    api_rub_job *rub;
    /* measurement analyses (api/job_meas.c) */
    api_meas_job *meas;
    /* geometry bearings: coefficient tables, bearing_coefficients (api/job_bearing.c) */
    api_bearing_job *brg;
    /* made by api_job_check*: validated only, nothing prepared to run */
    int check_only;
    const char *check_type; /* measurement analyses in check-only jobs */
    /* sweep: a grid of static / modal analyses (api/job_sweep.c) */
    api_sweep_job *sweep;
    /* model_comparison, calibrate, pull_separation (api/job_calib.c) */
    api_calib_job *calib;
    /* ucs, frf (api/job_design.c) */
    api_design_job *design;
    /* warnings[] of the result: implausible values of unit and request (api/plausible.h) */
    char *warnings;
};

void api_job_destroy(api_job *job)
{
    if (!job)
        return;
    /* Reverse order of creation: core objects before the model they borrow. */
    api_sweep_job_destroy(job->sweep);
    api_design_job_destroy(job->design);
    api_bearing_job_destroy(job->brg);
    api_calib_job_destroy(job->calib);
    api_meas_job_destroy(job->meas);
    api_rub_job_destroy(job->rub);
    core_free(job->points);
    core_unbalance_destroy(job->ub);
    core_campbell_destroy(job->cb);
    core_modes_destroy(job->modes);
    core_eig_ws_destroy(job->ws);
    core_static_result_destroy(job->sres);
    core_static_ws_destroy(job->sws);
    core_linearized_destroy(job->lin);
    core_model_destroy(job->model);
    api_request_destroy(job->req);
    api_unit_destroy(job->unit);
    core_free(job->warnings);
    core_free(job);
}

const char *api_job_type(const api_job *job)
{
    if (job && job->meas)
        return api_meas_job_type(job->meas);
    if (job && job->calib)
        return api_calib_job_type(job->calib);
    if (job && job->check_type)
        return job->check_type;
    return job && job->req ? api_analysis_name(job->req->type) : "";
}

int api_job_type_serialized(const char *type)
{
    return type && strcmp(type, "spectrum") == 0; /* FFTW's planner is not thread-safe */
}

/* ---- model errors -> JSON Pointers into the unit ---------------------------------------- */

/* core_model_create names the component at fault in err->where: its name, or "body N",
 * "bearing N", "section N" (0-based), or a part ("generator", "turbine", "sections",
 * "damping", "theory"). */
static void model_pointer(const core_unit *u, const core_err *e, char *out, size_t n)
{
    const char *w = e->where;
    int pos = strstr(e->detail, "position z") != NULL;
    size_t i = 0;
    char tail[8] = "";
    if (pos)
        snprintf(tail, sizeof tail, "/z");
    for (i = 0; i < u->n_bodies; i++)
        if (u->bodies[i].name[0] && strcmp(u->bodies[i].name, w) == 0) {
            snprintf(out, n, "/rigid_bodies/%zu%s", i, tail);
            return;
        }
    for (i = 0; i < u->n_bearings; i++)
        if (u->bearings[i].name[0] && strcmp(u->bearings[i].name, w) == 0) {
            snprintf(out, n, "/bearings/%zu%s", i, tail);
            return;
        }
    if (sscanf(w, "body %zu", &i) == 1)
        snprintf(out, n, "/rigid_bodies/%zu%s", i, tail);
    else if (sscanf(w, "bearing %zu", &i) == 1)
        snprintf(out, n, "/bearings/%zu%s", i, tail);
    else if (sscanf(w, "section %zu", &i) == 1)
        snprintf(out, n, "/shaft/sections/%zu", i);
    else if (strcmp(w, "sections") == 0)
        snprintf(out, n, "/shaft/sections");
    else if (strcmp(w, "theory") == 0)
        snprintf(out, n, "/shaft/theory");
    else if (strcmp(w, "generator") == 0)
        snprintf(out, n, pos ? "/generator/hub_z" : "/generator");
    else if (strcmp(w, "turbine") == 0)
        snprintf(out, n, pos ? "/turbine/z" : "/turbine");
    else if (strcmp(w, "damping") == 0)
        snprintf(out, n, "/damping");
    else
        snprintf(out, n, "%s", "");
}

static core_code report_core(api_report *rep, const core_err *e, const char *pointer)
{
    return api_report_add(rep, e->code ? e->code : CORE_E_INTERNAL, pointer, "%s",
                          e->detail[0] ? e->detail : "the analysis could not be set up");
}

/* ---- unbalance points ----------------------------------------------------------------- */

static int add_point(api_job *job, const char *name, size_t node, int dedupe)
{
    if (dedupe)
        for (size_t i = 0; i < job->n_points; i++)
            if (job->points[i].node == node)
                return 0;
    api_result_point *p = &job->points[job->n_points++];
    snprintf(p->name, sizeof p->name, "%s", name);
    p->node = node;
    return 1;
}

/* The requested points (names resolved to nodes), or by default every rigid body, the
 * generator hub, the turbine and every bearing, each node once (first name wins). */
static core_code resolve_points(api_job *job, api_report *rep)
{
    const core_unit *u = api_unit_core(job->unit);
    const api_request *req = job->req;
    size_t n_nodes = core_model_n_nodes(job->model);
    size_t cap = req->n_points ? req->n_points : u->n_bodies + u->n_bearings + 2;
    job->points = core_calloc(cap ? cap : 1, sizeof *job->points);
    if (!job->points)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    char name[64];
    if (req->n_points == 0) {
        for (size_t i = 0; i < u->n_bodies; i++) {
            api_component_name(name, sizeof name, u->bodies[i].name, "rigid body", i);
            add_point(job, name, core_model_body_node(job->model, i), 1);
        }
        if (u->has_generator)
            add_point(job, "generator", core_model_generator_node(job->model), 1);
        if (u->has_turbine)
            add_point(job, "turbine", core_model_turbine_node(job->model), 1);
        for (size_t i = 0; i < u->n_bearings; i++) {
            api_component_name(name, sizeof name, u->bearings[i].name, "bearing", i);
            add_point(job, name, core_model_bearing_node(job->model, i), 1);
        }
        return CORE_OK;
    }
    for (size_t k = 0; k < req->n_points; k++) {
        const api_point *pt = &req->points[k];
        char ptr[32];
        snprintf(ptr, sizeof ptr, "/nodes/%zu", k);
        size_t node = (size_t)-1;
        if (pt->is_node) {
            node = pt->node;
            if (node >= n_nodes) {
                api_report_add(rep, CORE_E_INVALID, ptr,
                               "node %zu does not exist: the model has nodes 0 to %zu", node,
                               n_nodes - 1);
                continue;
            }
        } else {
            for (size_t i = 0; i < u->n_bodies && node == (size_t)-1; i++)
                if (strcmp(u->bodies[i].name, pt->label) == 0)
                    node = core_model_body_node(job->model, i);
            for (size_t i = 0; i < u->n_bearings && node == (size_t)-1; i++)
                if (strcmp(u->bearings[i].name, pt->label) == 0)
                    node = core_model_bearing_node(job->model, i);
            if (node == (size_t)-1 && u->has_generator && strcmp(pt->label, "generator") == 0)
                node = core_model_generator_node(job->model);
            if (node == (size_t)-1 && u->has_turbine && strcmp(pt->label, "turbine") == 0)
                node = core_model_turbine_node(job->model);
            if (node == (size_t)-1 || node >= n_nodes) {
                api_report_add(rep, CORE_E_INVALID, ptr, "unknown component '%.60s'", pt->label);
                continue;
            }
        }
        add_point(job, pt->label, node, 0);
    }
    return rep->n || rep->n_dropped ? rep->code : CORE_OK;
}

/* ---- create --------------------------------------------------------------------------- */

core_code api_job_create(const char *unit_json,
                         size_t unit_len,
                         const char *request_json,
                         size_t request_len,
                         api_job **out,
                         api_report *rep,
                         int *unit_failed)
{
    return api_job_create_with_data(unit_json, unit_len, request_json, request_len, NULL, NULL, out,
                                    rep, unit_failed);
}

/* Mesh size against what the analysis stores (api/limits.h): dense n_dof^2 storage up to
 * API_MAX_DENSE_NODES; modal and campbell on the banded solver (auto or banded), the
 * unbalance response and frf (band LU, core/frf.h), static, the reduction and the reduced
 * transient and bifurcation (band storage beyond core/reduce.h's CORE_REDUCE_DENSE_MAX_DOF:
 * only the reduction step sees the full matrices) up to API_MAX_NODES, and a Campbell
 * sweep's shape store up to API_MAX_CAMPBELL_BYTES. req may be NULL (measurement and
 * calibration analyses: dense). */
static core_code check_mesh_size(const api_job *job, const api_request *req, api_report *rep)
{
    size_t nodes = core_model_n_nodes(job->model), n_dof = core_model_n_dof(job->model);
    int banded =
        req && (((req->type == API_ANALYSIS_MODAL || req->type == API_ANALYSIS_CAMPBELL) &&
                 req->solver != CORE_EIG_DENSE) ||
                req->type == API_ANALYSIS_UNBALANCE_RESPONSE || req->type == API_ANALYSIS_FRF ||
                req->type == API_ANALYSIS_STATIC || req->type == API_ANALYSIS_REDUCTION ||
                ((req->type == API_ANALYSIS_TRANSIENT || req->type == API_ANALYSIS_BIFURCATION) &&
                 req->rub && req->rub->reduced));
    if (nodes > API_MAX_DENSE_NODES && !banded)
        return api_report_add(rep, CORE_E_LIMIT, "/shaft/sections",
                              "the mesh has %zu nodes; this analysis stores dense matrices and "
                              "allows at most %d (API_MAX_DENSE_NODES); modal, campbell (not "
                              "\"dense\"), unbalance_response, reduction, \"model\": "
                              "\"reduced\" transient and bifurcation, frf and static allow %d",
                              nodes, API_MAX_DENSE_NODES, API_MAX_NODES);
    if (req && req->type == API_ANALYSIS_CAMPBELL &&
        (double)req->n_speeds * (double)(req->n_modes + 4) * (double)n_dof * 16.0 >
            (double)API_MAX_CAMPBELL_BYTES)
        return api_report_add(rep, CORE_E_LIMIT, "/speed_rpm",
                              "%zu speeds x %zu modes of %zu DOFs exceed the sweep's storage cap "
                              "of %u MiB (API_MAX_CAMPBELL_BYTES): fewer speeds or modes",
                              req->n_speeds, req->n_modes, n_dof,
                              API_MAX_CAMPBELL_BYTES / (1024u * 1024u));
    return CORE_OK;
}

/* full = 0: validate only (api_job_check_with_data) — everything that computes or allocates
 * per-speed storage is left out, so an HTTP handler can afford it (STYLE T3). */
static core_code create_impl(const char *unit_json,
                             size_t unit_len,
                             const char *request_json,
                             size_t request_len,
                             const struct api_measurement *meas,
                             const struct api_measurement *ref,
                             const struct api_measurement *const *set,
                             size_t n_set,
                             int full,
                             api_job **out,
                             api_report *rep,
                             int *unit_failed)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    if (unit_failed)
        *unit_failed = 0;
    if (!out)
        return api_report_add(rep, CORE_E_INVALID, "", "no output pointer");
    *out = NULL;
    core_err e;
    core_err_clear(&e);
    core_code rc = CORE_OK;
    api_job *job = core_calloc(1, sizeof *job);
    if (!job)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    job->check_only = !full;

    /* The unit first: a request is validated against the unit's components. */
    rc = api_unit_parse(unit_json, unit_len, &job->unit, rep);
    if (rc != CORE_OK) {
        if (unit_failed)
            *unit_failed = 1;
        goto fail;
    }
    if (full && api_plausible_warnings_text(unit_json, unit_len, request_json, request_len,
                                            &job->warnings) != CORE_OK) {
        rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        goto fail;
    }
    const core_unit *u = api_unit_core(job->unit);
    /* The model is part of the unit's validity (positions on the mesh, sizes). */
    rc = core_model_create(u, &job->model, &e);
    if (rc != CORE_OK) {
        char ptr[96];
        model_pointer(u, &e, ptr, sizeof ptr);
        report_core(rep, &e, ptr);
        if (unit_failed && rc != CORE_E_NOMEM)
            *unit_failed = 1;
        goto fail;
    }
    if ((api_calib_request_type(request_json, request_len) >= 0 ||
         api_meas_request_type(request_json, request_len) >= 0) &&
        (rc = check_mesh_size(job, NULL, rep)) != CORE_OK)
        goto fail;
    if (api_calib_request_type(request_json, request_len) >= 0) {
        /* model against measurement: api/request_calib.c, api/job_calib.c */
        api_calib_request *creq = NULL;
        rc = api_calib_request_parse(request_json, request_len, job->unit, meas, ref, set, n_set,
                                     &creq, rep);
        if (rc == CORE_OK)
            rc = api_calib_job_create(job->unit, creq, &job->calib, rep);
        if (rc != CORE_OK)
            goto fail;
        if (!full) {
            job->check_type = api_calib_job_type(job->calib);
            api_calib_job_destroy(job->calib);
            job->calib = NULL;
        }
        *out = job;
        return CORE_OK;
    }
    if (api_meas_request_type(request_json, request_len) >= 0) {
        /* measurement analyses: api/request_meas.c, api/job_meas.c */
        api_meas_request *mreq = NULL;
        rc = api_meas_request_parse(request_json, request_len, job->unit, meas, ref, &mreq, rep);
        if (rc == CORE_OK && !full) {
            job->check_type = api_meas_type_name(api_meas_request_type(request_json, request_len));
            api_meas_request_destroy(mreq);
        } else if (rc == CORE_OK) {
            rc = api_meas_job_create(job->unit, mreq, &job->meas, rep);
        }
        if (rc != CORE_OK)
            goto fail;
        *out = job;
        return CORE_OK;
    }
    rc = api_request_parse(request_json, request_len, job->unit, &job->req, rep);
    if (rc == CORE_OK)
        rc = check_mesh_size(job, job->req, rep);
    if (rc != CORE_OK)
        goto fail;
    if (!full) {
        /* checks that need no computation; the rest (coefficients of geometry bearings,
         * stationary points, sweep storage) waits for the worker */
        if (job->req->type == API_ANALYSIS_UNBALANCE_RESPONSE)
            rc = resolve_points(job, rep);
        /* masters and initial states are checked by building the (cheap) reduction */
        if (job->req->type == API_ANALYSIS_REDUCTION || job->req->type == API_ANALYSIS_TRANSIENT ||
            job->req->type == API_ANALYSIS_BIFURCATION)
            rc = api_rub_job_create(job->model, job->model, job->unit, job->req, &job->rub, rep);
        if (job->req->type == API_ANALYSIS_SWEEP)
            rc = api_sweep_job_create(unit_json, unit_len, job->req, 0, &job->sweep, rep);
        if (job->req->type == API_ANALYSIS_UCS || job->req->type == API_ANALYSIS_FRF)
            rc = api_design_job_create(job->unit, job->model, job->req, &job->design, rep);
        if (rc != CORE_OK)
            goto fail;
        *out = job;
        return CORE_OK;
    }
    /* geometry bearings: coefficients at the job's speeds become speed tables; the model is
     * rebuilt with them (api/bearing_int.h) */
    rc = api_bearing_job_create(job->unit, job->req, &job->model, &job->brg, rep);
    if (rc != CORE_OK)
        goto fail;

    const api_request *req = job->req;
    job->an_model = job->model;
    if (req->type != API_ANALYSIS_STATIC && req->type != API_ANALYSIS_TRANSIENT &&
        req->type != API_ANALYSIS_BIFURCATION && u->has_generator &&
        u->generator.model == CORE_UMP_NONLINEAR) {
        rc = core_linearized_create(job->model, NULL, &job->lin, &e);
        if (rc != CORE_OK) {
            report_core(rep, &e, "/generator");
            goto fail;
        }
        job->an_model = core_linearized_model(job->lin);
    }
    switch (req->type) {
    case API_ANALYSIS_STATIC:
        job->sres = core_static_result_create(job->model, req->n_modes, &e);
        if (!job->sres) {
            rc = report_core(rep, &e, "");
            goto fail;
        }
        break;
    case API_ANALYSIS_MODAL:
        job->modes = core_modes_create(core_model_n_dof(job->model), core_model_n_nodes(job->model),
                                       req->n_modes, &e);
        if (!job->modes) {
            rc = report_core(rep, &e, "");
            goto fail;
        }
        break;
    case API_ANALYSIS_CAMPBELL: {
        core_campbell_opts opts = {req->n_modes, req->n_orders, req->orders, 0, 0};
        rc = core_campbell_create(job->an_model, req->omegas, req->n_speeds, &opts, &job->cb, &e);
        if (rc == CORE_OK)
            rc = core_campbell_set_solver(job->cb, req->solver, &e);
        if (rc != CORE_OK) {
            report_core(rep, &e, strstr(e.detail, "n_modes") ? "/modes" : "");
            goto fail;
        }
        break;
    }
    case API_ANALYSIS_UNBALANCE_RESPONSE:
        rc = resolve_points(job, rep);
        if (rc != CORE_OK)
            goto fail;
        rc = core_unbalance_create(job->an_model, req->omegas, req->n_speeds, &job->ub, &e);
        if (rc != CORE_OK) {
            report_core(rep, &e, "");
            goto fail;
        }
        break;
    case API_ANALYSIS_REDUCTION:
    case API_ANALYSIS_TRANSIENT:
    case API_ANALYSIS_BIFURCATION:
        rc = api_rub_job_create(job->model, job->an_model, job->unit, req, &job->rub, rep);
        if (rc != CORE_OK)
            goto fail;
        break;
    case API_ANALYSIS_BEARING_COEFFICIENTS:
        break;
    case API_ANALYSIS_SWEEP:
        rc = api_sweep_job_create(unit_json, unit_len, req, 1, &job->sweep, rep);
        if (rc != CORE_OK)
            goto fail;
        break;
    case API_ANALYSIS_UCS:
    case API_ANALYSIS_FRF:
        rc = api_design_job_create(job->unit, job->an_model, req, &job->design, rep);
        if (rc != CORE_OK)
            goto fail;
        break;
    case API_ANALYSIS_DESIGN_REPORT: /* its analyses are jobs of their own (api/design_report.c) */
        rc = api_design_report_job_create(unit_json, unit_len, req, &job->design, rep);
        if (rc != CORE_OK)
            goto fail;
        break;
    default:
        rc = api_report_add(rep, CORE_E_INVALID, "/type", "unsupported analysis type");
        goto fail;
    }
    *out = job;
    return CORE_OK;
fail:
    api_job_destroy(job);
    return rc != CORE_OK ? rc : CORE_E_INTERNAL;
}

core_code api_job_create_with_data(const char *unit_json,
                                   size_t unit_len,
                                   const char *request_json,
                                   size_t request_len,
                                   const struct api_measurement *meas,
                                   const struct api_measurement *ref,
                                   api_job **out,
                                   api_report *rep,
                                   int *unit_failed)
{
    return create_impl(unit_json, unit_len, request_json, request_len, meas, ref, NULL, 0, 1, out,
                       rep, unit_failed);
}

core_code api_job_check_with_data(const char *unit_json,
                                  size_t unit_len,
                                  const char *request_json,
                                  size_t request_len,
                                  const struct api_measurement *meas,
                                  const struct api_measurement *ref,
                                  api_job **out,
                                  api_report *rep,
                                  int *unit_failed)
{
    return create_impl(unit_json, unit_len, request_json, request_len, meas, ref, NULL, 0, 0, out,
                       rep, unit_failed);
}

core_code api_job_create_with_set(const char *unit_json,
                                  size_t unit_len,
                                  const char *request_json,
                                  size_t request_len,
                                  const struct api_measurement *const *set,
                                  size_t n_set,
                                  const struct api_measurement *ref,
                                  int check_only,
                                  api_job **out,
                                  api_report *rep,
                                  int *unit_failed)
{
    return create_impl(unit_json, unit_len, request_json, request_len, NULL, ref, set, n_set,
                       !check_only, out, rep, unit_failed);
}

/* ---- run ------------------------------------------------------------------------------ */

size_t api_job_max_chunks(const api_job *job, size_t max_chunks)
{
    if (job && (job->meas || job->calib || job->check_only))
        return 1;
    if (job && max_chunks > 0 && job->rub)
        return api_rub_max_chunks(job->rub, max_chunks);
    if (job && job->sweep)
        return api_sweep_max_chunks(job->sweep, max_chunks);
    if (job && job->design)
        return api_design_max_chunks(job->design, max_chunks);
    if (!job || max_chunks == 0 || job->req->type == API_ANALYSIS_MODAL ||
        job->req->type == API_ANALYSIS_STATIC)
        return 1;
    /* At least two speeds per chunk: a chunk costs a workspace, worth it only with work. */
    size_t n = job->req->n_speeds / 2;
    if (n < 1)
        n = 1;
    return n < max_chunks ? n : max_chunks;
}

/* The stationary point at the requested speed (a single-speed job: chunk 0 does the work).
 * continuation_steps n caps the load step at 1/n (and starts there). */
static core_code
run_static(api_job *job, size_t k, core_progress_fn progress, void *ctx, core_err *err)
{
    if (k != 0)
        return CORE_OK;
    if (!job->sws) {
        job->sws = core_static_ws_create(job->model, err);
        if (!job->sws)
            return err && err->code ? err->code : CORE_E_NOMEM;
    }
    core_static_params par;
    core_static_params_default(&par);
    if (job->req->continuation_steps > 0) {
        par.step_max = 1.0 / (double)job->req->continuation_steps;
        par.step_initial = par.step_max;
    }
    core_code rc = core_static_solve(job->model, job->req->omegas[0], NULL, &par, job->sws,
                                     progress, ctx, job->sres, err);
    if (rc != CORE_OK)
        return rc;
    job->static_done = 1;
    if (progress && progress(ctx, 1.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return CORE_OK;
}

core_code api_job_run_chunk(
    api_job *job, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    if (!job || n_chunks == 0 || k >= n_chunks)
        return core_err_set(err, CORE_E_INVALID, "api_job_run_chunk",
                            "chunk %zu of %zu does not exist", k, n_chunks);
    if (job->check_only)
        return core_err_set(err, CORE_E_INVALID, "api_job_run_chunk",
                            "a job made by api_job_check_with_data cannot run");
    if (job->meas)
        return api_meas_job_run(job->meas, k, progress, ctx, err);
    if (job->calib)
        return k ? CORE_OK : api_calib_job_run(job->calib, progress, ctx, err);
    const api_request *req = job->req;
    size_t ns = req->n_speeds;
    size_t i0 = k * ns / n_chunks, i1 = (k + 1) * ns / n_chunks;
    switch (req->type) {
    case API_ANALYSIS_MODAL: {
        if (k != 0) /* a single-speed job: chunk 0 does the work */
            return CORE_OK;
        if (progress && progress(ctx, 0.0))
            return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
        if (!job->ws) {
            job->ws = core_eig_ws_create_solver(job->an_model, req->solver, err);
            if (!job->ws)
                return err && err->code ? err->code : CORE_E_NOMEM;
        }
        core_code rc = core_eig_modes(job->an_model, req->omegas[0], job->ws, job->modes, err);
        if (rc != CORE_OK)
            return rc;
        job->modal_done = 1;
        if (progress && progress(ctx, 1.0))
            return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
        return CORE_OK;
    }
    case API_ANALYSIS_STATIC:
        return run_static(job, k, progress, ctx, err);
    case API_ANALYSIS_CAMPBELL:
        return core_campbell_run_range(job->cb, i0, i1, progress, ctx, err);
    case API_ANALYSIS_UNBALANCE_RESPONSE:
        return core_unbalance_run_range(job->ub, i0, i1, progress, ctx, err);
    case API_ANALYSIS_REDUCTION:
    case API_ANALYSIS_TRANSIENT:
    case API_ANALYSIS_BIFURCATION:
        return api_rub_run_chunk(job->rub, k, n_chunks, progress, ctx, err);
    case API_ANALYSIS_BEARING_COEFFICIENTS:
        return api_bearing_job_run(job->brg, k, progress, ctx, err);
    case API_ANALYSIS_SWEEP:
        return api_sweep_run_chunk(job->sweep, k, n_chunks, progress, ctx, err);
    case API_ANALYSIS_UCS:
    case API_ANALYSIS_FRF:
    case API_ANALYSIS_DESIGN_REPORT:
        return api_design_run_chunk(job->design, k, n_chunks, progress, ctx, err);
    }
    return core_err_set(err, CORE_E_INTERNAL, "api_job_run_chunk", "unknown analysis type");
}

/* A result of rc == CORE_OK gets the "bearing_coefficients" used (api/job_bearing.c). */
static core_code with_bearings(const api_job *job, core_code rc, char **result_json, core_err *err)
{
    return rc == CORE_OK ? api_bearing_job_annotate(job->brg, result_json, err) : rc;
}

static core_code finish(api_job *job, char **result_json, core_err *err);

/* The result of the analysis, with warnings[] when unit or request hold implausible values. */
core_code api_job_finish(api_job *job, char **result_json, core_err *err)
{
    core_code rc = finish(job, result_json, err);
    if (rc == CORE_OK && api_plausible_splice(result_json, job->warnings) != CORE_OK) {
        api_free(*result_json);
        *result_json = NULL;
        return core_err_set(err, CORE_E_NOMEM, "api_job_finish", "out of memory");
    }
    return rc;
}

static core_code finish(api_job *job, char **result_json, core_err *err)
{
    if (!result_json)
        return core_err_set(err, CORE_E_INVALID, "api_job_finish", "no output pointer");
    *result_json = NULL;
    if (!job || job->check_only)
        return core_err_set(err, CORE_E_INVALID, "api_job_finish", "no job to finish");
    if (job->meas)
        return api_meas_job_finish(job->meas, result_json, err);
    if (job->calib)
        return api_calib_job_finish(job->calib, result_json, err);
    const api_request *req = job->req;
    switch (req->type) {
    case API_ANALYSIS_MODAL:
        if (!job->modal_done)
            return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                                "the modal analysis has not run");
        return with_bearings(
            job, api_result_modal(job->modes, job->model, req->speeds_rpm[0], result_json, err),
            result_json, err);
    case API_ANALYSIS_STATIC:
        if (!job->static_done)
            return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                                "the static analysis has not run");
        return with_bearings(
            job, api_result_static(job->sres, job->model, req->speeds_rpm[0], result_json, err),
            result_json, err);
    case API_ANALYSIS_CAMPBELL:
        if (!job->cb_finished) {
            core_code rc = core_campbell_finish(job->cb, err);
            if (rc != CORE_OK)
                return rc;
            job->cb_finished = 1;
        }
        return with_bearings(
            job,
            api_margins_annotate(job->unit, req->speeds_rpm[req->n_speeds - 1], /* api/margins.c */
                                 api_result_campbell(job->cb, job->model, req->speeds_rpm,
                                                     req->n_orders, req->orders, result_json, err),
                                 result_json, err),
            result_json, err);
    case API_ANALYSIS_UNBALANCE_RESPONSE:
        return with_bearings(job,
                             api_result_unbalance(job->ub, job->model, req->speeds_rpm,
                                                  job->n_points, job->points, result_json, err),
                             result_json, err);
    case API_ANALYSIS_REDUCTION:
    case API_ANALYSIS_TRANSIENT:
    case API_ANALYSIS_BIFURCATION:
        return with_bearings(job, api_rub_finish(job->rub, result_json, err), result_json, err);
    case API_ANALYSIS_BEARING_COEFFICIENTS:
        return api_bearing_job_finish(job->brg, result_json, err);
    case API_ANALYSIS_SWEEP:
        return api_sweep_finish(job->sweep, result_json, err);
    case API_ANALYSIS_UCS:
    case API_ANALYSIS_FRF:
        return with_bearings(job, api_design_finish(job->design, result_json, err), result_json,
                             err);
    case API_ANALYSIS_DESIGN_REPORT:
        return api_design_finish(job->design, result_json, err);
    }
    return core_err_set(err, CORE_E_INTERNAL, "api_job_finish", "unknown analysis type");
}

/* api/job.c — the generic analysis job, JSON in to JSON out (see api/job.h).
 *
 * It parses the request once, finds the row of its "type" in the table of analyses
 * (api/analysis.c) and owns {unit, request, model, row, state}: everything specific to an
 * analysis is the row's (its file under api/analysis/). What it does around every row: the
 * unit and its model first, the mesh size against what the row stores, for API_AN_REQUEST rows
 * the common request and the geometry-bearing tables at its speeds, the linearization under a
 * nonlinear pull (API_AN_LINEARIZED), and on the result the bearing coefficients used and the
 * plausibility warnings. Chunks of a row may run concurrently from different threads; finish
 * merges serially. No globals (STYLE T1). */
#include "api/job.h"

#include <stdio.h>
#include <string.h>

#include <sodium.h>

#include "api/analysis.h"
#include "api/bearing_int.h"
#include "api/buf.h"
#include "api/chunk_blob.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/plausible.h"
#include "api/request.h"
#include "api/unit.h"
#include "core/fe.h"
#include "core/linearize.h"
#include "core/mem.h"

struct api_job {
    const api_analysis_row *row;
    void *state; /* the row's */
    api_unit *unit;
    api_request *req; /* API_AN_REQUEST rows */
    core_model *model;
    core_linearized *lin; /* API_AN_LINEARIZED rows under a nonlinear pull (MODEL §5) */
    api_bearing_job *brg; /* geometry-bearing tables (api/job_bearing.c) */
    int check_only;       /* made by api_job_check*: validated only, nothing prepared to run */
    cJSON *warnings;      /* warnings[] of the result (api/plausible.h), or NULL */
    /* portable rows: BLAKE2b of the unit and request as cJSON prints them (whitespace and
     * the text's formatting aside), so a chunk blob is taken only by a job of both */
    unsigned char digest[API_CHUNK_DIGEST];
};

void api_job_destroy(api_job *job)
{
    if (!job)
        return;
    /* Reverse order of creation: the row's state before the model it borrows. */
    if (job->row && job->row->ops->destroy)
        job->row->ops->destroy(job->state);
    api_bearing_job_destroy(job->brg);
    core_linearized_destroy(job->lin);
    core_model_destroy(job->model);
    api_request_destroy(job->req);
    api_unit_destroy(job->unit);
    cJSON_Delete(job->warnings);
    core_free(job);
}

const char *api_job_type(const api_job *job)
{
    return job && job->row ? job->row->name : "";
}

int api_job_type_serialized(const char *type)
{
    const api_analysis_row *row = api_analysis_find(type);
    return row && (row->flags & API_AN_SERIALIZED);
}

/* ---- model errors -> JSON Pointers into the unit ---------------------------------------- */

/* core_model_create says which part of the unit is at fault in err->part / index / at_z
 * (core/err.h); the JSON Pointer into the unit follows from it. */
static void model_pointer(const core_err *e, char *out, size_t n)
{
    const char *tail = e->at_z ? "/z" : "";
    switch (e->part) {
    case CORE_PART_BODY:
        snprintf(out, n, "/rigid_bodies/%zu%s", e->index, tail);
        return;
    case CORE_PART_BEARING:
        snprintf(out, n, "/bearings/%zu%s", e->index, tail);
        return;
    case CORE_PART_SECTION:
        snprintf(out, n, "/shaft/sections/%zu", e->index);
        return;
    case CORE_PART_SECTIONS:
        snprintf(out, n, "/shaft/sections");
        return;
    case CORE_PART_THEORY:
        snprintf(out, n, "/shaft/theory");
        return;
    case CORE_PART_GENERATOR:
        snprintf(out, n, e->at_z ? "/generator/hub_z" : "/generator");
        return;
    case CORE_PART_TURBINE:
        snprintf(out, n, e->at_z ? "/turbine/z" : "/turbine");
        return;
    case CORE_PART_DAMPING:
        snprintf(out, n, "/damping");
        return;
    case CORE_PART_NONE:
        break;
    }
    snprintf(out, n, "%s", "");
}

static core_code report_core(api_report *rep, const core_err *e, const char *pointer)
{
    return api_report_add(rep, e->code ? e->code : CORE_E_INTERNAL, pointer, "%s",
                          e->detail[0] ? e->detail : "the analysis could not be set up");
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

/* Mesh size against what the row stores (api/limits.h): dense n_dof^2 storage up to
 * API_MAX_DENSE_NODES; API_AN_BANDED rows, API_AN_BANDED_SOLVER rows with "solver" auto or
 * banded, and requests the row's shape calls banded (the reduced time analyses) up to
 * API_MAX_NODES (the unit parser's cap). The 422 names the limit, says what to use instead
 * (api_analysis_large_mesh) and lists the rows that keep the cap (from the table's flags). */
static core_code check_mesh_size(const api_job *job, api_report *rep)
{
    size_t nodes = core_model_n_nodes(job->model);
    unsigned f = job->row->flags;
    const api_request_shape *shape = job->row->ops->shape;
    int banded = (f & API_AN_BANDED) ||
                 ((f & API_AN_BANDED_SOLVER) && job->req && job->req->solver != CORE_EIG_DENSE) ||
                 (job->req && shape && shape->banded && shape->banded(job->req));
    if (nodes <= API_MAX_DENSE_NODES || banded)
        return CORE_OK;
    char list[API_ANALYSIS_NAMES_MAX];
    api_analysis_capped_join(list, sizeof list);
    const char *hint = api_analysis_large_mesh(job->row);
    return api_report_add(rep, CORE_E_LIMIT, "/shaft/sections",
                          "the mesh has %zu nodes; %s stores dense matrices and allows at most %d "
                          "(API_MAX_DENSE_NODES)%s%s; only %s keep that cap, the rest takes %d "
                          "(API_MAX_NODES)",
                          nodes, job->row->name, API_MAX_DENSE_NODES, hint ? "; use " : "",
                          hint ? hint : "", list, API_MAX_NODES);
}

/* job->digest from the unit text and the request tree (before reading takes members out).
 * -1: out of memory. */
static int digest(api_job *job, const char *unit_json, size_t unit_len, const cJSON *request)
{
    cJSON *unit = cJSON_ParseWithLength(unit_json, unit_len);
    char *u = unit ? cJSON_PrintUnformatted(unit) : NULL;
    char *r = u ? cJSON_PrintUnformatted(request) : NULL;
    if (r) {
        crypto_generichash_state st;
        crypto_generichash_init(&st, NULL, 0, sizeof job->digest);
        crypto_generichash_update(&st, (const unsigned char *)u, strlen(u) + 1);
        crypto_generichash_update(&st, (const unsigned char *)r, strlen(r));
        crypto_generichash_final(&st, job->digest, sizeof job->digest);
    }
    cJSON_free(r);
    cJSON_free(u);
    cJSON_Delete(unit);
    return r ? 0 : -1;
}

/* The request's row and, for API_AN_REQUEST rows, the common request; the mesh size. With
 * unit_json (full jobs), the digest of a portable row's unit and request. */
static core_code
read_request(api_job *job, cJSON *root, const char *unit_json, size_t unit_len, api_report *rep)
{
    job->row = api_request_row(root, rep);
    if (!job->row)
        return rep->code;
    if (unit_json && api_job_chunks_portable(job) && digest(job, unit_json, unit_len, root) != 0)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    core_code rc = CORE_OK;
    if (job->row->flags & API_AN_REQUEST)
        rc = api_request_parse_tree(root, job->row, job->unit, &job->req, rep);
    return rc == CORE_OK ? check_mesh_size(job, rep) : rc;
}

/* What the row runs on (API_AN_REQUEST rows, full jobs): geometry-bearing tables at the job's
 * speeds, the model rebuilt with them (api/bearing_int.h), and under a nonlinear pull the
 * linearization about the stationary point (MODEL §5) for API_AN_LINEARIZED rows. */
static core_code prepare(api_job *job, const core_model **an_model, api_report *rep)
{
    core_code rc = api_bearing_job_create(job->unit, job->req, &job->model, &job->brg, rep);
    if (rc != CORE_OK)
        return rc;
    const core_unit *u = api_unit_core(job->unit);
    *an_model = job->model;
    if ((job->row->flags & API_AN_LINEARIZED) && u->has_generator &&
        u->generator.model == CORE_UMP_NONLINEAR) {
        core_err e;
        core_err_clear(&e);
        rc = core_linearized_create(job->model, NULL, &job->lin, &e);
        if (rc != CORE_OK)
            return report_core(rep, &e, "/generator");
        *an_model = core_linearized_model(job->lin);
    }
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
    cJSON *root = NULL;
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
    const core_unit *u = api_unit_core(job->unit);
    /* The model is part of the unit's validity (positions on the mesh, sizes). */
    rc = core_model_create(u, &job->model, &e);
    if (rc != CORE_OK) {
        char ptr[96];
        model_pointer(&e, ptr, sizeof ptr);
        report_core(rep, &e, ptr);
        if (unit_failed && rc != CORE_E_NOMEM)
            *unit_failed = 1;
        goto fail;
    }
    root = api_json_parse(request_json, request_len, rep);
    if (!root) {
        rc = rep->code;
        goto fail;
    }
    /* before the request is read: reading takes "bearings" out of the tree */
    if (full && api_plausible_warnings(unit_json, unit_len, root, &job->warnings) != CORE_OK) {
        rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        goto fail;
    }
    rc = read_request(job, root, full ? unit_json : NULL, unit_len, rep);
    if (rc != CORE_OK)
        goto fail;
    api_job_env env = {root,      unit_json,  unit_len,   request_json, request_len,
                       job->unit, job->model, job->model, job->req,     NULL,
                       meas,      ref,        set,        n_set,        full};
    if (full && (job->row->flags & API_AN_REQUEST)) {
        rc = prepare(job, &env.an_model, rep);
        if (rc != CORE_OK)
            goto fail;
        env.model = job->model;
        env.brg = job->brg;
    }
    rc = job->row->ops->create(&env, &job->state, rep);
    if (rc != CORE_OK)
        goto fail;
    cJSON_Delete(root);
    *out = job;
    return CORE_OK;
fail:
    cJSON_Delete(root);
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
    if (!job || job->check_only || max_chunks == 0 || !job->row->ops->max_chunks)
        return 1;
    return job->row->ops->max_chunks(job->state, max_chunks);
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
    return job->row->ops->run_chunk(job->state, k, n_chunks, progress, ctx, err);
}

int api_job_chunks_portable(const api_job *job)
{
    return job && job->row && job->row->ops->save_chunk && job->row->ops->load_chunk;
}

/* What a blob of chunk k of this job must match (api/chunk_blob.h). */
static void chunk_id(const api_job *job, size_t k, size_t n_chunks, api_chunk_id *id)
{
    id->analysis = job->row->name;
    id->k = k;
    id->n_chunks = n_chunks;
    id->n_dof = core_model_n_dof(job->model);
    id->n_nodes = core_model_n_nodes(job->model);
    memcpy(id->digest, job->digest, sizeof id->digest);
}

/* The checks common to save and load; fn names the caller. */
static core_code
chunk_usable(const api_job *job, size_t k, size_t n_chunks, const char *fn, core_err *err)
{
    if (!job || n_chunks == 0 || k >= n_chunks)
        return core_err_set(err, CORE_E_INVALID, fn, "chunk %zu of %zu does not exist", k,
                            n_chunks);
    if (job->check_only)
        return core_err_set(err, CORE_E_INVALID, fn,
                            "a job made by api_job_check_with_data cannot run");
    if (!api_job_chunks_portable(job))
        return core_err_set(err, CORE_E_INVALID, fn,
                            "the chunks of a %s job run in one process only", job->row->name);
    return CORE_OK;
}

core_code api_job_save_chunk(
    api_job *job, size_t k, size_t n_chunks, unsigned char **blob, size_t *len, core_err *err)
{
    static const char fn[] = "api_job_save_chunk";
    if (!blob || !len)
        return core_err_set(err, CORE_E_INVALID, fn, "no output pointer");
    *blob = NULL;
    *len = 0;
    core_code rc = chunk_usable(job, k, n_chunks, fn, err);
    if (rc != CORE_OK)
        return rc;
    api_chunk_id id;
    chunk_id(job, k, n_chunks, &id);
    api_buf b;
    api_buf_init(&b, API_MAX_CHUNK_BLOB_BYTES);
    api_blob_begin(&b, &id);
    rc = job->row->ops->save_chunk(job->state, k, n_chunks, &b, err);
    if (rc != CORE_OK) {
        api_buf_fini(&b);
        return rc;
    }
    return api_blob_end(&b, blob, len, err);
}

core_code api_job_load_chunk(
    api_job *job, size_t k, size_t n_chunks, const unsigned char *blob, size_t len, core_err *err)
{
    core_code rc = chunk_usable(job, k, n_chunks, "api_job_load_chunk", err);
    if (rc != CORE_OK)
        return rc;
    api_chunk_id id;
    chunk_id(job, k, n_chunks, &id);
    api_blob_reader r;
    rc = api_blob_open(blob, len, &id, &r, err);
    /* read and check everything first, then store: a refused blob leaves the state as it was */
    if (rc == CORE_OK)
        rc = job->row->ops->load_chunk(job->state, k, n_chunks, &r, 0, err);
    if (rc == CORE_OK)
        rc = api_blob_done(&r, err);
    if (rc != CORE_OK)
        return rc;
    api_blob_rewind(&r);
    rc = job->row->ops->load_chunk(job->state, k, n_chunks, &r, 1, err);
    return rc == CORE_OK ? api_blob_done(&r, err) : rc;
}

/* The result of the analysis; with the geometry bearings' coefficients used
 * (API_AN_ANNOTATE_BEARINGS, api/job_bearing.c) and warnings[] when unit or request hold
 * implausible values (api/plausible.h). */
core_code api_job_finish(api_job *job, char **result_json, core_err *err)
{
    if (!result_json)
        return core_err_set(err, CORE_E_INVALID, "api_job_finish", "no output pointer");
    *result_json = NULL;
    if (!job || job->check_only)
        return core_err_set(err, CORE_E_INVALID, "api_job_finish", "no job to finish");
    cJSON *result = NULL;
    core_code rc = job->row->ops->finish(job->state, &result, err);
    if (rc == CORE_OK && (job->row->flags & API_AN_ANNOTATE_BEARINGS))
        rc = api_bearing_job_annotate(job->brg, result, err);
    if (rc == CORE_OK && job->warnings) {
        cJSON *w = cJSON_Duplicate(job->warnings, 1);
        if (!w || !cJSON_AddItemToObject(result, "warnings", w)) {
            cJSON_Delete(w);
            rc = core_err_set(err, CORE_E_NOMEM, "api_job_finish", "out of memory");
        }
    }
    /* the one place a result becomes text, under the one non-finite policy (STYLE M4) */
    if (rc == CORE_OK)
        rc = api_json_check_finite(result, err);
    if (rc == CORE_OK)
        return api_json_print_take(result, result_json, "result", err);
    cJSON_Delete(result);
    return rc;
}

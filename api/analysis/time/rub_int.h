/* api/analysis/time/rub_int.h — private seam of the turbine-rub analyses (issue 5, paper F):
 * `reduction`, `transient` and `bifurcation`. api/request.c and api/job.c call these for the three
 * types; everything else lives in api/analysis/time/rub_request.c, api/analysis/time/rub_job.c,
 * api/analysis/time/rub_result.c and api/plot/rub.c. Not for use outside api/ (STYLE L4).
 *
 * Requests (speeds in rpm as everywhere; defaults in brackets):
 *   reduction:   {"type", "speed_rpm": {from, to, steps}, "method": "guyan" | "irs" |
 *                 "iterated_irs" ["iterated_irs"], "iterations" [1 for irs, 5 for iterated],
 *                 "masters": {"nodes": [...]} | {"dofs": [...]} [rigid bodies + turbine node],
 *                 "modes" [10]}
 *                dofs are global indices 4 node + (0 x, 1 y, 2 rx, 3 ry), a multiple of 4 of
 *                them (the reduced eigen-analysis groups coordinates by node for whirl).
 *   transient:   {"type", "speed_rpm": N, "revolutions" [300], "initial": "rest" | "static" |
 *                 {"q": [n_dof], "v"?: [n_dof]} ["rest"], "model": "full" | "reduced"
 *                 ["full"], "reduction"?: {"method", "iterations", "masters"} (as above,
 *                 for "reduced"), "summary_revolutions" [20], "series_revolutions"
 *                 [= summary_revolutions], "points" [turbine, rigid bodies, generator]
 *                 (component names or node indices), "output_points" [2000], "sections"
 *                 [200], "rtol" [1e-8], "atol" [1e-12 m], "slip_scale" [1e-3 m/s],
 *                 "events" [true]}
 *   bifurcation: {"type", "speed_rpm": {from, to, steps}, "transient_revolutions" [400],
 *                 "sections" [200], "period_tolerance" [1e-3, fraction of the clearance],
 *                 "initial": "rest" | "static" ["rest"], "model", "reduction", "rtol",
 *                 "atol", "slip_scale", "events" (as transient), "parallel_segments" [true]}
 * A run-up ramp (speed_rpm {from, to} in a transient) is not offered: core_transient_set_speed
 * restarts the run and its results at every speed change, so a ramp would be a staircase of
 * restarts; a bifurcation request is the stepped version. */
#ifndef API_RUB_INT_H
#define API_RUB_INT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/chunk_blob.h"
#include "api/limits.h"
#include "api/report.h"
#include "api/request.h"
#include "api/unit.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"
#include "core/reduce.h"
#include "core/transient.h"

#define API_RUB_MAX_PERIOD  12 /* period-n classification, n <= 12 */
#define API_RUB_SEGMENT_MIN 10 /* bifurcation: speeds per parallel segment, at least */

typedef enum api_rub_masters {
    API_RUB_MASTERS_DEFAULT = 0,
    API_RUB_MASTERS_NODES,
    API_RUB_MASTERS_DOFS
} api_rub_masters;

/* A reduction as requested (reduction analysis, or "model": "reduced"). */
typedef struct api_rub_reduction {
    core_reduce_method method;
    int iterations; /* IRS passes (1 = IRS); 1 for Guyan (ignored) */
    int iterated;   /* 1 when "iterated_irs" was asked (for the result's "method") */
    api_rub_masters masters;
    size_t n_list; /* masters nodes / dofs entries */
    size_t *list;  /* owned (core_malloc) */
} api_rub_reduction;

/* The parsed rub request, hung on api_request.rub (owned by it). */
typedef struct api_rub_request {
    /* transient + bifurcation */
    double revolutions;         /* transient: duration */
    int initial;                /* core_transient_initial */
    size_t n_dof_given;         /* initial {"q", "v"}: entries given */
    double *q0, *v0;            /* owned; v0 may be NULL */
    int reduced;                /* "model": "reduced" */
    api_rub_reduction red;      /* reduction analysis, or the reduced model */
    size_t summary_revolutions; /* transient */
    double series_revolutions;  /* transient */
    size_t n_points;            /* transient points (0 = default set) */
    api_point points[API_RUB_MAX_POINTS];
    size_t output_points;
    size_t sections;
    double transient_revolutions; /* bifurcation */
    double period_tol;
    double rtol, atol, slip_scale;
    int events;
    int parallel_segments;
    double speed_end_rpm; /* transient: run-up / run-down to this speed (rpm), 0 = constant */
    int integrator;       /* core_ode_method: "integrator" "dop853" (default) / "dopri5" */
} api_rub_request;

/* Parse the members of a reduction, a transient or a bifurcation request (root, an object
 * whose "type" was read; the rows' request-shape parse) into req->rub (new; api_request_destroy
 * frees it via api_rub_request_destroy). speed_rpm and modes are parsed by api/request.c. Errors go
 * to rep with JSON Pointers. Returns 0, or -1 when out of memory. */
int api_reduction_request_parse(const cJSON *root,
                                const api_unit *unit,
                                api_request *req,
                                api_report *rep);
int api_transient_request_parse(const cJSON *root,
                                const api_unit *unit,
                                api_request *req,
                                api_report *rep);
int api_bifurcation_request_parse(const cJSON *root,
                                  const api_unit *unit,
                                  api_request *req,
                                  api_report *rep);
void api_rub_request_destroy(struct api_rub_request *r); /* NULL is fine */

typedef struct api_rub_job api_rub_job;

/* Each analysis' own operations over the one job struct (api/analysis/time/rub_job.c), which
 * api/analysis/time/time.c hands to its rows.
 * create: env's model (the unit's: the transient integrates the nonlinear pull itself) and
 * an_model (what linear analyses use), unit and request are borrowed and must outlive the job.
 * Errors (node indices off the mesh, reduction failures, a bifurcation without a turbine) go
 * to rep with pointers into the request. CORE_OK: *out is new.
 * max_chunks: the reduction two speeds per chunk at least, the bifurcation
 * min(max_chunks, n_speeds / API_RUB_SEGMENT_MIN) with parallel_segments, else 1; the transient
 * is one chunk. run: chunk k of n_chunks (contiguous speed ranges [k n / N, (k + 1) n / N));
 * progress gets the chunk's fraction done, nonzero cancels with CORE_E_CANCELLED. finish: after
 * every chunk, the result tree (api/analysis/time/rub_result.c shapes). */
struct api_job_env;
core_code api_reduction_create(const struct api_job_env *env, api_rub_job **out, api_report *rep);
core_code api_transient_create(const struct api_job_env *env, api_rub_job **out, api_report *rep);
core_code api_bifurcation_create(const struct api_job_env *env, api_rub_job **out, api_report *rep);
void api_rub_job_destroy(api_rub_job *job); /* NULL is fine */
size_t api_reduction_max_chunks(const api_rub_job *job, size_t max_chunks);
size_t api_bifurcation_max_chunks(const api_rub_job *job, size_t max_chunks);
core_code api_reduction_run(api_rub_job *job,
                            size_t k,
                            size_t n_chunks,
                            core_progress_fn progress,
                            void *ctx,
                            core_err *err);
core_code api_transient_run(api_rub_job *job,
                            size_t k,
                            size_t n_chunks,
                            core_progress_fn progress,
                            void *ctx,
                            core_err *err);
core_code api_bifurcation_run(api_rub_job *job,
                              size_t k,
                              size_t n_chunks,
                              core_progress_fn progress,
                              void *ctx,
                              core_err *err);
core_code api_reduction_finish(api_rub_job *job, cJSON **out, core_err *err);
/* Chunk k's results into a chunk blob (CORE_E_INVALID when it has not run), and back instead
 * of running it (api/analysis.h load_chunk: commit 0 reads and checks only): the reduction's
 * per-speed full and reduced modes, the bifurcation's per-speed sections and classification. */
core_code
api_reduction_save(const api_rub_job *job, size_t k, size_t n_chunks, api_buf *w, core_err *err);
core_code api_reduction_load(
    api_rub_job *job, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err);
core_code
api_bifurcation_save(const api_rub_job *job, size_t k, size_t n_chunks, api_buf *w, core_err *err);
core_code api_bifurcation_load(
    api_rub_job *job, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err);
core_code api_transient_finish(api_rub_job *job, cJSON **out, core_err *err);
core_code api_bifurcation_finish(api_rub_job *job, cJSON **out, core_err *err);

/* ---- result documents (api/analysis/time/rub_result.c)
 * --------------------------------------------- */

/* One reported point of a transient: its name, node, z. */
typedef struct api_rub_point {
    char name[64];
    size_t node;
    double z;
} api_rub_point;

/* One bifurcation speed. */
typedef struct api_rub_speed {
    int done;
    int period;               /* 1..12, 0 = LoC */
    double max_contact_force; /* N, over the collected sections */
    double contact_fraction;
    double backward_fraction;
    double radius_max, radius_min; /* m */
    size_t n_sec;
    double *sec; /* n_sec x 2: x / delta, y / delta (owned) */
} api_rub_speed;

/* One eigen-solution, kept small (no shapes) for a reduction sweep. */
typedef struct api_rub_mode {
    double wd, wn, zeta; /* rad/s, rad/s, 1 */
    int whirl;           /* core_whirl */
} api_rub_mode;

/* Reduction result: per speed i, n_full[i] full-model modes full[i * cap + j] (lowest by wd)
 * and n_red[i] reduced ones red[i * cap + j]; masters as DOF indices (ascending). */
typedef struct api_rub_reduction_out {
    const core_model *model;
    size_t n_speeds;
    const double *speeds_rpm;
    size_t n_modes; /* requested */
    size_t cap;     /* per-speed capacity of full / red */
    const size_t *n_full, *n_red;
    const api_rub_mode *full, *red;
    const char *method; /* "guyan", "irs", "iterated_irs" */
    int iterations;
    size_t n_master;
    const size_t *master; /* n_master DOF indices */
} api_rub_reduction_out;
core_code api_rub_result_reduction(const api_rub_reduction_out *o, cJSON **out, core_err *err);

/* Transient result from the finished simulation's result r. */
typedef struct api_rub_transient_out {
    const core_model *model;
    double speed_rpm;
    double speed_end_rpm; /* run-up / run-down: the speed at the end; 0 = constant speed */
    const char *initial;  /* "rest", "static", "given" */
    int reduced;
    size_t n_points;
    const api_rub_point *points; /* out DOFs are x, y of each point, in order */
    const struct core_transient_result *r;
    double revolutions;
    size_t summary_revolutions;
    double series_revolutions;
} api_rub_transient_out;
core_code api_rub_result_transient(const api_rub_transient_out *o, cJSON **out, core_err *err);

/* Bifurcation result. */
typedef struct api_rub_bifurcation_out {
    const core_model *model;
    size_t n_speeds;
    const double *speeds_rpm;
    const struct api_rub_speed *speeds;
    const unsigned char *segment_start; /* n_speeds: 1 where a segment (chunk) starts */
    double clearance;
    double transient_revolutions;
    size_t sections;
    double period_tol;
    int reduced;
} api_rub_bifurcation_out;
core_code api_rub_result_bifurcation(const api_rub_bifurcation_out *o, cJSON **out, core_err *err);

/* Period of the Poincare points pts (n x dim, point-major): the smallest p <= max_p with
 * |pts[k + p] - pts[k]|_inf <= tol for every k, or 0 (LoC) — also when n <= 2 max_p points
 * are too few to tell (then the largest p checked is n / 2). */
int api_rub_period(const double *pts, size_t n, size_t dim, int max_p, double tol);

/* The family's one job struct, shared by its files (rub_job.c: the common set-up, the
 * reduction and the transient; bifurcation.c). */
struct api_rub_job {
    const core_model *model, *an_model;
    const api_unit *unit;
    const api_request *req;
    const api_rub_request *r;
    size_t n_dof;
    unsigned char *mask; /* masters (reduction, reduced model), n_dof */
    size_t n_master;
    size_t *master; /* n_master DOF indices */
    /* reduction */
    size_t cap;
    size_t *n_full, *n_red;
    api_rub_mode *full, *red;
    unsigned char *red_done; /* per speed */
    /* transient */
    core_reduce *rd;
    core_transient *tr;
    size_t n_pts;
    api_rub_point pts[API_RUB_MAX_POINTS + 3];
    size_t out_dofs[2 * (API_RUB_MAX_POINTS + 3)];
    double *q0, *v0; /* full-length given state (n_dof) */
    int tr_done;
    /* bifurcation */
    size_t turbine_node;
    double clearance;
    api_rub_speed *speeds;
    unsigned char *seg_start;
};

/* What the family's files share (api/analysis/time/rub_job.c): out of memory in rep; a
 * cancelled run; the transient parameters of the request at omega; a job of env's request;
 * the given initial state; the output DOFs, the reduced model and the simulation with
 * parameters p; a finished create (the job in *out, or destroyed on rc != CORE_OK); a reported
 * point. */
struct api_job_env;
core_code api_rub_nomem(api_report *rep);
core_code api_rub_cancelled(core_err *err);
void api_rub_transient_params(const api_rub_job *job, double omega, core_transient_params *p);
api_rub_job *api_rub_job_new(const struct api_job_env *env, api_report *rep);
core_code api_rub_initial_state(api_rub_job *job, api_report *rep);
core_code api_rub_simulation(api_rub_job *job, core_transient_params *p, api_report *rep);
core_code api_rub_done(api_rub_job *job, core_code rc, api_rub_job **out);
void api_rub_add_pt(api_rub_job *job, const char *name, size_t node, int dedupe);
/* The reduction onto the mask's masters at omega (dense or band storage by size). */
core_code api_rub_compute_reduction(const core_model *model,
                                    const unsigned char *mask,
                                    const api_rub_reduction *red,
                                    double omega,
                                    core_reduce **out,
                                    core_err *err);

#endif

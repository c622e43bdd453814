/* api/bearing_int.h — fluid-film bearings with a geometry across api/ (docs/API.md "Bearings with
 * geometry", MODEL §10): unit parsing (api/bearing_geom.c), the per-speed coefficient tables
 * of a job and the bearing_coefficients analysis (api/job_bearing.c), result members
 * (api/job_bearing.c) and plots (api/plot/bearing.c). Internal to api/.
 *
 * How computed coefficients reach the FE model: before a job runs, every geometry bearing
 * gets a row at each of the job's speeds (speeds below its min_speed_rpm solved at
 * min_speed_rpm) from core_bearing_eval_table: the film is solved at an adaptive subset of
 * the speeds and the other rows are interpolated, K, C within CORE_BEARING_TABLE_RTOL (1e-4)
 * of the largest entry of a fresh solve (checked at interval midpoints; "solved_speeds_rpm"
 * of the result lists the solved ones). A bearing_coefficients analysis solves every speed.
 * The rows become the bearing's speed table in the unit, from which the model is rebuilt.
 * Anywhere between the job's speeds (critical-speed refinement of a Campbell diagram) the
 * coefficients are interpolated linearly between the two neighbouring rows, and clamped
 * outside the job's range. Each bearing and speed is solved at most once per job; the model
 * stays immutable, so chunks may run concurrently. With a request's "bearings": "typed",
 * nothing is computed and the model keeps the typed coefficients.
 * A unit with a static-load bearing ("load": {"from": "static"}, core/bearing_load.h) has
 * every geometry bearing solved at every speed by the coupled iteration (the loads depend on
 * all bearings jointly: no adaptive table); its rows' "load" is the computed static load. */
#ifndef API_BEARING_INT_H
#define API_BEARING_INT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/report.h"
#include "api/request.h"
#include "api/unit.h"
#include "core/bearing_geom.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"

/* ---- unit (api/bearing_geom.c) ------------------------------------------------------- */

/* Parse bearing item's "geometry" (and its "min_speed_rpm": min_rpm when got_min is
 * API_GOT_OK, else the default 5 % of rated_speed (rad/s, 0 = not given), else 1 rpm) into
 * out; ptr is the bearing's JSON Pointer ("/bearings/1"). Errors go to rep at their
 * pointers. Returns 1 when valid. */
int api_bearing_geom_parse(const cJSON *item,
                           const char *ptr,
                           double rated_speed,
                           int got_min,
                           double min_rpm,
                           core_bearing_geom *out,
                           api_report *rep);

/* Install rows (n > 0, core_malloc memory; the unit takes ownership, also on failure) as
 * bearing b's speed table (api/unit.c). A typed speed table beside a geometry is freed and
 * replaced (computed coefficients win). Returns CORE_OK or CORE_E_INVALID (b out of range,
 * or a bearing without geometry that has a typed speed table). */
core_code api_unit_set_bearing_table(api_unit *unit, size_t b, core_bearing_coef *rows, size_t n);

/* 1 when bearing b of unit was given typed coefficients (k, or speed_table), with or without
 * a geometry beside them (api/unit.c); 0 otherwise or for b out of range / unit NULL. A
 * request's "bearings": "typed" runs on these instead of computing from the geometry. */
int api_unit_bearing_typed(const api_unit *unit, size_t b);

/* ---- "bearings": "computed" | "typed" of a request (api/job_bearing.c) -------------- */

/* Read root's optional "bearings" member into req->bearings and remove it from root (so the
 * analysis-specific member checks need not know it). Called for the rows with
 * API_AN_BEARING_SOURCE (api/analysis.c); bearing_coefficients has none, so there "bearings"
 * stays and is refused as an unknown member. With "typed", every geometry bearing of unit
 * (NULL: unchecked) must have typed coefficients: else an error at "/bearings" naming it.
 * Returns 0. */
int api_bearing_source_parse(cJSON *root, const api_unit *unit, api_request *req, api_report *rep);

/* ---- request (api/job_bearing.c) ----------------------------------------------------- */

/* Members of a bearing_coefficients request besides type and speed_rpm: "bearing" (name of a
 * bearing with a geometry; default every one) and "frequency_dependent" (bool). Checks the
 * member names too. Returns 0 (errors, if any, in rep). */
int api_bearing_request_parse(const cJSON *root,
                              const api_unit *unit,
                              api_request *req,
                              api_report *rep);

/* ---- job (api/job_bearing.c) --------------------------------------------------------- */

/* The tables of a job, one entry per geometry bearing (api/job_bearing.c builds them;
 * api/analysis/bearing/bearing_coefficients.c saves and loads a chunk's entries). */
typedef struct brg_entry {
    size_t bearing;           /* index in the unit */
    core_bearing_result *res; /* per speed row */
    unsigned char *clamped;   /* per speed row: solved at min_speed */
    unsigned char *solved;    /* per speed row: a film solve (else interpolated / copied) */
    int done;                 /* bearing_coefficients: every row solved (run or loaded) */
} brg_entry;

typedef struct brg_film {
    size_t nt, nz;      /* grid nodes along the arc and the length */
    double theta0, arc; /* rad */
    double *p;          /* Pa, p[i + j nt] */
} brg_film;

typedef struct api_bearing_job {
    const api_unit *unit; /* borrowed: names and geometries */
    int analysis;         /* a bearing_coefficients job */
    int added_mass;       /* frequency_dependent */
    size_t n_rows;
    double *omega; /* rad/s, ascending, distinct */
    double *rpm;   /* the same as requested */
    size_t n_ent;
    brg_entry *ent;
    size_t n_films; /* pressure of entry 0 at the last speed (bearing_coefficients) */
    brg_film *films;
    double length; /* m, of entry 0 */
} api_bearing_job;

/* For every analysis but bearing_coefficients: solve each geometry bearing of unit at req's
 * speeds, install the tables (api_unit_set_bearing_table) and rebuild *model from the unit
 * (the old model is destroyed). bearing_coefficients: only set up (the work is done by
 * api_bearing_job_run). *out is NULL when the unit has no geometry bearing and the
 * analysis is not bearing_coefficients. Errors (no equilibrium ...) go to rep at
 * /bearings/i/geometry. Returns CORE_OK or the error code. */
core_code api_bearing_job_create(api_unit *unit,
                                 const api_request *req,
                                 core_model **model,
                                 api_bearing_job **out,
                                 api_report *rep);
void api_bearing_job_destroy(api_bearing_job *bj); /* NULL is fine */

/* bearing_coefficients: chunk k of n_chunks solves its share of the selected bearings
 * (api_chunk_range over the entries) at every speed; with static-load bearings chunk 0 solves
 * them all (coupled) and later chunks have nothing to do. Returns CORE_OK, CORE_E_CANCELLED,
 * or the solver's error. */
core_code api_bearing_job_run(api_bearing_job *bj,
                              size_t k,
                              size_t n_chunks,
                              core_progress_fn progress,
                              void *ctx,
                              core_err *err);
/* bearing_coefficients: chunk k's bearings [*e0, *e1) — api_chunk_range over the entries, or
 * all of them in chunk 0 (none in the others) when static loads couple them. The one split
 * api_bearing_job_run and the chunk blobs (api/analysis/bearing/bearing_coefficients.c) use. */
void api_bearing_job_chunk_entries(
    const api_bearing_job *bj, size_t k, size_t n_chunks, size_t *e0, size_t *e1);
/* bearing_coefficients: chunks worth running side by side, 1 .. max_chunks — one per bearing
 * (each runs its speeds in order, warm-started), 1 when static loads couple the bearings. */
size_t api_bearing_job_max_chunks(const api_bearing_job *bj, size_t max_chunks);
/* 1 when a bearing_coefficients job has every bearing's rows (run or loaded). */
int api_bearing_job_complete(const api_bearing_job *bj);

/* bearing_coefficients result document (after run), a tree the caller deletes. */
core_code api_bearing_job_finish(const api_bearing_job *bj, cJSON **out, core_err *err);

/* Add "bearing_coefficients" (the coefficients used, per geometry bearing) to the result
 * document (a tree, changed in place). bj NULL (or a bearing_coefficients job): no change.
 * CORE_OK, or CORE_E_NOMEM, CORE_E_NONFINITE, CORE_E_INTERNAL for a document that is not an
 * object (the caller drops the document). */
core_code api_bearing_job_annotate(const api_bearing_job *bj, cJSON *result, core_err *err);

#endif

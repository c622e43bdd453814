/* api/analysis.h — the table of analyses: one row per analysis type (api/analysis.c).
 *
 * The generic job (api/job.c) parses a request once, finds its row by "type" and then only
 * calls the row: create, max_chunks, run_chunk, finish, destroy. Everything the rest of the
 * service knows about the analysis types — the "supported types" message, the list served at
 * GET /api/v1/analyses, whether a type needs stored records or a serialized resource — comes
 * from this table, so adding an analysis is its own file plus one row (api/README.md). */
#ifndef API_ANALYSIS_H
#define API_ANALYSIS_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/chunk_blob.h"
#include "api/report.h"
#include "api/request.h"
#include "api/unit.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"

struct api_measurement;
struct api_bearing_job;

/* Flags of a row. */
enum {
    /* parsed into the common api_request by api/request.c with the row's request shape, then
     * set up with geometry-bearing tables at its speeds (api/job_bearing.c) */
    API_AN_REQUEST = 1u << 0,
    /* names stored measurement records ("measurement_id", ...): the server loads them and
     * hands them to api_job_create_with_data / _with_set */
    API_AN_RECORDS = 1u << 1,
    /* creating and destroying a job takes a process-wide resource (FFTW's planner,
     * core/spectrum.h): the server serializes those two calls (api_job_type_serialized) */
    API_AN_SERIALIZED = 1u << 2,
    /* runs on the linearization about the stationary point when the generator's pull is
     * nonlinear (MODEL §5) */
    API_AN_LINEARIZED = 1u << 3,
    /* the result gets "bearing_coefficients": the geometry bearings' coefficients used */
    API_AN_ANNOTATE_BEARINGS = 1u << 4,
    /* stores no dense n_dof^2 matrices: meshes up to API_MAX_NODES, else API_MAX_DENSE_NODES
     * (api/limits.h). API_AN_BANDED_SOLVER: only when "solver" is not "dense". */
    API_AN_BANDED = 1u << 5,
    API_AN_BANDED_SOLVER = 1u << 6,
    /* splits into chunks that may run side by side (max_chunks may return more than 1) */
    API_AN_CHUNKED = 1u << 7,
    /* the request takes "bearings": "computed" (default) or "typed" coefficients of geometry
     * bearings (api/job_bearing.c) */
    API_AN_BEARING_SOURCE = 1u << 8
};

/* What the generic job hands a row's create: the parsed documents and what it built. */
typedef struct api_job_env {
    const cJSON *request;     /* the request body, parsed once */
    const char *unit_json;    /* the unit as given (the sweep re-reads it per point, the */
    size_t unit_len;          /* design report hands it to its sub-jobs) */
    const char *request_json; /* the request as given (the design report's sub-jobs) */
    size_t request_len;
    api_unit *unit;                     /* parsed and validated */
    core_model *model;                  /* the unit's model (with geometry-bearing tables when the
                                           row has API_AN_REQUEST) */
    const core_model *an_model;         /* the model the analysis runs on: the linearization's for
                                           API_AN_LINEARIZED rows under a nonlinear pull, else model */
    const api_request *req;             /* API_AN_REQUEST rows: the parsed request, else NULL */
    struct api_bearing_job *brg;        /* API_AN_REQUEST rows: geometry-bearing tables (or NULL) */
    const struct api_measurement *meas; /* API_AN_RECORDS: borrowed, outlive the job */
    const struct api_measurement *ref;
    const struct api_measurement *const *set;
    size_t n_set;
    int full; /* 0: validate only (api_job_check_with_data): compute and allocate nothing big */
} api_job_env;

/* How api/request.c reads an API_AN_REQUEST row's request. */
typedef enum api_speeds {
    API_SPEEDS_NONE = 0, /* no speed_rpm (the row's parse reads its own grid) */
    API_SPEEDS_ONE,      /* speed_rpm: a number */
    API_SPEEDS_RANGE,    /* speed_rpm: {from, to, steps} */
    API_SPEEDS_ONE_OR_RANGE
} api_speeds;

typedef struct api_request_shape {
    api_analysis id;            /* the common request's type (api/request.h) */
    const char *const *members; /* allowed members, NULL-terminated; NULL: parse checks */
    api_speeds speeds;
    int modes; /* reads "modes" (1 .. API_MAX_MODES, default 10) */
    /* the type's own members; returns < 0 when out of memory (errors go to rep) */
    int (*parse)(const cJSON *root, const api_unit *unit, api_request *req, api_report *rep);
    /* frees what parse added to req (its family's members); NULL: nothing */
    void (*destroy)(api_request *req);
    /* 1 when this request stores no dense n_dof^2 matrices (meshes up to API_MAX_NODES), for
     * rows whose storage depends on the request; NULL: the row's flags say */
    int (*banded)(const api_request *req);
} api_request_shape;

/* What an analysis file exports (one object, api_<name>_ops): how to read its request, build
 * its state, run it in chunks and write its result. */
typedef struct api_analysis_ops {
    const api_request_shape *shape; /* API_AN_REQUEST rows, else NULL */
    /* Build the analysis' state from env (env->full 0: validate only; the state is then only
     * destroyed). CORE_OK and *state, or rep's code with errors at JSON Pointers. */
    core_code (*create)(const api_job_env *env, void **state, api_report *rep);
    /* chunks worth running side by side, 1 .. max_chunks (max_chunks >= 1); NULL: 1 */
    size_t (*max_chunks)(const void *state, size_t max_chunks);
    /* chunk k of n_chunks; chunks run concurrently from different threads for different k */
    core_code (*run_chunk)(void *state,
                           size_t k,
                           size_t n_chunks,
                           core_progress_fn progress,
                           void *ctx,
                           core_err *err);
    /* after every chunk succeeded: the result document as a tree (*result, NULL on error; the
     * generic job adds its members and prints it once). A non-finite number is an error naming
     * the member (CORE_E_NONFINITE, STYLE M4), never a silent null. */
    core_code (*finish)(void *state, cJSON **result, core_err *err);
    void (*destroy)(void *state); /* NULL is fine */
    /* Chunk portability (api/chunk_blob.h; both NULL: the chunks run in one process only).
     * save_chunk: after run_chunk(k) succeeded, chunk k's results — exactly what finish reads
     * of them — as the payload, appended to w. load_chunk: instead of run_chunk(k), the same
     * results from the payload r. With commit 0 it only reads and checks them (nothing is
     * written into the state); with commit 1, called only after a commit-0 pass succeeded on
     * the same bytes, it stores them. Concurrent for different k, as run_chunk. */
    core_code (*save_chunk)(
        const void *state, size_t k, size_t n_chunks, api_buf *w, core_err *err);
    core_code (*load_chunk)(
        void *state, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err);
} api_analysis_ops;

/* One row of the table (api/analysis.c). */
typedef struct api_analysis_row {
    const char *name;    /* the request's "type" */
    const char *family;  /* its folder under api/analysis/ */
    unsigned flags;      /* API_AN_* */
    const char *summary; /* one line, for GET /api/v1/analyses */
    const api_analysis_ops *ops;
} api_analysis_row;

/* The one split of a job's n work items (speeds, grid rows, stiffnesses, frequencies) into
 * n_chunks contiguous ranges: chunk k does [*i0, *i1) = [k n / N, (k + 1) n / N). Chunks are
 * independent, so the merged result is the same whatever the split. */
void api_chunk_range(size_t n, size_t k, size_t n_chunks, size_t *i0, size_t *i1);

/* n chunks worth running, clamped to [1, max_chunks]: a row's max_chunks passes how many its
 * work allows (e.g. n_speeds / 2: a chunk costs a workspace, worth it only with work). */
size_t api_chunks_clamp(size_t n, size_t max_chunks);

/* The row of type `name`, or NULL. */
const api_analysis_row *api_analysis_find(const char *name);

/* Row i of the table (i < api_analysis_count()), in the order of the table. */
size_t api_analysis_count(void);
const api_analysis_row *api_analysis_at(size_t i);

/* "modal, campbell, ..." — every type in table order, for "unknown type" messages, into buf
 * (n bytes, NUL-terminated, cut when short: API_ANALYSIS_NAMES_MAX is enough). */
#define API_ANALYSIS_NAMES_MAX 512
void api_analysis_names_join(char *buf, size_t n);

/* For a row without API_AN_BANDED (some or all of its requests keep dense n_dof^2 matrices):
 * what to use beyond API_MAX_DENSE_NODES, short, for the mesh-size 422 (api/job.c: it must fit
 * a problem document's 256-byte message; api/limits.h says why each keeps the cap). NULL for
 * the other rows. */
const char *api_analysis_large_mesh(const api_analysis_row *row);

/* The same for the rows without API_AN_BANDED (those that keep API_MAX_DENSE_NODES for some or
 * all of their requests), for the mesh-size 422 (api/job.c): derived from the flags, so the
 * message cannot go stale. */
void api_analysis_capped_join(char *buf, size_t n);

#endif

/* api/request.h — analysis request JSON (docs/API.md "Analysis requests") -> api_request. */
#ifndef API_REQUEST_H
#define API_REQUEST_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/limits.h"
#include "api/report.h"
#include "api/unit.h"
#include "core/eig.h"
#include "core/err.h"

typedef enum api_analysis {
    API_ANALYSIS_MODAL = 0,
    API_ANALYSIS_CAMPBELL,
    API_ANALYSIS_UNBALANCE_RESPONSE,
    API_ANALYSIS_STATIC,      /* stationary point under the magnetic pull and constant loads */
    API_ANALYSIS_REDUCTION,   /* full vs reduced eigenvalues (api/analysis/time/rub_int.h) */
    API_ANALYSIS_TRANSIENT,   /* nonlinear time simulation with rub (api/analysis/time/rub_int.h) */
    API_ANALYSIS_BIFURCATION, /* speed-stepped Poincare sections (api/analysis/time/rub_int.h) */
    API_ANALYSIS_BEARING_COEFFICIENTS, /* fluid-film bearing coefficients (api/bearing_int.h) */
    API_ANALYSIS_SWEEP, /* parameter grid of static / modal (api/analysis/sweep/sweep_int.h) */
    API_ANALYSIS_UCS,   /* undamped critical speed map (api/analysis/design/design_int.h) */
    API_ANALYSIS_FRF,   /* frequency response functions (api/analysis/design/design_int.h) */
    API_ANALYSIS_DESIGN_REPORT /* the HTML design report (api/analysis/design/design_report.h) */
} api_analysis;

/* Which coefficients a bearing with a geometry uses ("bearings" of a request, docs/API.md). */
typedef enum api_bearing_source {
    API_BEARINGS_COMPUTED = 0, /* solved from the geometry at the job's speeds */
    API_BEARINGS_TYPED         /* the bearing's typed k / c / m or speed_table */
} api_bearing_source;

/* A reported point of an unbalance response: a node index, or a component by name. */
typedef struct api_point {
    char label[64]; /* the component name, or "node N" */
    int is_node;    /* 1: node index given; 0: component name (resolved by api_job) */
    size_t node;
} api_point;

/* A request's list of reported points, member key of root (optional; at most max entries,
 * an empty list refused with empty_hint): component names (a rigid body, a bearing,
 * "generator", "turbine"; checked against unit when it is not NULL, else resolved by api_job)
 * or node indices (checked against API_MAX_NODES here, against the mesh by api_job). Errors
 * at JSON Pointers under /key. points (room for max) gets the entries, *n_points their number
 * (0 when the member is absent). Returns rep->code. */
core_code api_request_parse_points(const cJSON *root,
                                   const char *key,
                                   size_t max,
                                   const char *empty_hint,
                                   const api_unit *unit,
                                   api_point *points,
                                   size_t *n_points,
                                   api_report *rep);

struct api_request_shape;

typedef struct api_request {
    api_analysis type;
    const struct api_request_shape *shape; /* how it was read (api/analysis.h); its destroy
                                              frees the family members below */
    size_t n_speeds;                       /* 1 for modal */
    double *omegas;                        /* rad/s, ascending for sweeps (owned) */
    double *speeds_rpm;                    /* the same in rpm as requested, for output (owned) */
    size_t n_modes;                        /* modal / campbell: modes to report (default 10) */
    size_t n_orders;                       /* campbell: orders (default {1}) */
    double orders[API_MAX_ORDERS];
    size_t n_points; /* unbalance_response: 0 = every rigid body and bearing */
    api_point points[API_MAX_POINTS];
    size_t continuation_steps;   /* static: at least this many equal load steps (step_max =
                                    1 / n); 0 = the solver's adaptive default */
    struct api_rub_request *rub; /* reduction / transient / bifurcation members (owned;
                                    api/analysis/time/rub_int.h) */
    int brg_all;                 /* bearing_coefficients: every geometry bearing (else brg_index) */
    size_t brg_index;            /* bearing_coefficients: the requested bearing (unit index) */
    int frequency_dependent;     /* bearing_coefficients: tilting pads' K, C, M fit */
    struct api_sweep_request *sweep; /* sweep members (owned; api/analysis/sweep/sweep_int.h) */
    api_bearing_source bearings;     /* "bearings": computed (default) or typed coefficients of
                                        geometry bearings (api/bearing_int.h) */
    struct api_design_request
        *design;            /* ucs / frf members (owned; api/analysis/design/design_int.h) */
    core_eig_solver solver; /* modal / campbell "solver": auto (default), dense,
                               banded (issue 12) */
} api_request;

struct api_analysis_row;

/* The row of root's "type" (api/analysis.h), or NULL with the error in rep (not an object,
 * no "type", an unknown type — the message lists every type of the table). */
const struct api_analysis_row *api_request_row(const cJSON *root, api_report *rep);

/* Parse an API_AN_REQUEST row's request from its parsed body by the row's request shape
 * (api/analysis.h): members, speeds, modes and the row's own parse. root may be changed (the
 * "bearings" member is taken out once read). Returns rep->code; CORE_OK: *out is new. */
core_code api_request_parse_tree(cJSON *root,
                                 const struct api_analysis_row *row,
                                 const api_unit *unit,
                                 api_request **out,
                                 api_report *rep);

/* The own members of the common request types, for their rows' shapes: "solver" (modal),
 * "orders" and "solver" (campbell), "continuation_steps" (static), "nodes"
 * (unbalance_response). Return 0 (errors in rep). */
int api_request_parse_modal(const cJSON *root,
                            const api_unit *unit,
                            api_request *req,
                            api_report *rep);
int api_request_parse_campbell(const cJSON *root,
                               const api_unit *unit,
                               api_request *req,
                               api_report *rep);
int api_request_parse_static(const cJSON *root,
                             const api_unit *unit,
                             api_request *req,
                             api_report *rep);
int api_request_parse_nodes(const cJSON *root,
                            const api_unit *unit,
                            api_request *req,
                            api_report *rep);

/* The node of a reported point on model: its index (checked against the mesh), or the node of
 * the component it names (a rigid body, a bearing, "generator", "turbine"; unit gives their
 * names). (size_t)-1 with an error at JSON Pointer ptr in rep when there is none. One lookup
 * for every analysis that reports or excites points (unbalance_response, transient, frf). */
size_t api_point_node(const api_unit *unit,
                      const core_model *model,
                      const api_point *at,
                      const char *ptr,
                      api_report *rep);

/* Parse and validate a request against unit (component names, speed limits).
 * CORE_OK: *out is new, caller destroys. Else NULL and rep as for api_unit_parse. */
core_code api_request_parse(
    const char *body, size_t len, const api_unit *unit, api_request **out, api_report *rep);
void api_request_destroy(api_request *req); /* NULL is fine */

/* "modal", "campbell", "unbalance_response", "static" (static storage). */
const char *api_analysis_name(api_analysis type);

#endif

/* api/request.c — analysis request JSON (docs/API.md "Analysis requests") -> api_request, checked
 * against the unit it runs on (component names of unbalance-response points). */
#include "api/request.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis.h"
#include "api/bearing_int.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/units.h"
#include "core/mem.h"

const char *api_analysis_name(api_analysis type)
{
    for (size_t i = 0; i < api_analysis_count(); i++) {
        const api_analysis_row *row = api_analysis_at(i);
        if (row->ops->shape && row->ops->shape->id == type)
            return row->name;
    }
    return "unknown";
}

/* Speeds: a number (modal) or a {from, to, steps} range (sweeps). Fills req's arrays. */
static int
parse_speeds(const cJSON *root, const api_analysis_row *row, api_request *req, api_report *rep)
{
    static const char *const range_allowed[] = {"from", "to", "steps"};
    const cJSON *sp = cJSON_GetObjectItemCaseSensitive(root, "speed_rpm");
    const char *tname = row->name;
    if (!sp) {
        api_json_error(rep, "", "speed_rpm", "is required");
        return 1;
    }
    double from = 0, to = 0;
    long steps = 1;
    if (row->ops->shape->speeds == API_SPEEDS_ONE ||
        (row->ops->shape->speeds == API_SPEEDS_ONE_OR_RANGE && cJSON_IsNumber(sp))) {
        if (!cJSON_IsNumber(sp)) {
            api_json_error(rep, "", "speed_rpm", "must be a number for a %s analysis (one speed)",
                           tname);
            return 1;
        }
        if (api_json_number_value(sp, "/speed_rpm", API_NONNEG, &from, rep) != API_GOT_OK)
            return 1;
        to = from;
    } else {
        if (!cJSON_IsObject(sp)) {
            api_json_error(rep, "", "speed_rpm",
                           "must be a range {\"from\", \"to\", \"steps\"} for a %s analysis",
                           tname);
            return 1;
        }
        const char *p = "/speed_rpm";
        api_json_check_members(sp, p, range_allowed, 3, rep);
        api_got gf = api_json_get_number(sp, p, "from", API_REQUIRED, API_NONNEG, &from, rep);
        api_got gt = api_json_get_number(sp, p, "to", API_REQUIRED, API_ANY, &to, rep);
        api_got gs =
            api_json_get_integer(sp, p, "steps", API_REQUIRED, 2, API_MAX_SPEEDS, &steps, rep);
        if (gf == API_GOT_OK && gt == API_GOT_OK && !(to > from)) {
            api_json_error(rep, p, "to", "must be greater than from (%g rpm; got %g rpm)", from,
                           to);
            return 1;
        }
        if (gf != API_GOT_OK || gt != API_GOT_OK || gs != API_GOT_OK)
            return 1;
    }
    if (!(fabs(from) <= API_MAX_SPEED_RPM && fabs(to) <= API_MAX_SPEED_RPM)) {
        /* api/limits.h: beyond it the system is no longer finite */
        api_json_error(rep, cJSON_IsNumber(sp) ? "" : "/speed_rpm",
                       cJSON_IsNumber(sp) ? "speed_rpm"
                                          : (fabs(from) > API_MAX_SPEED_RPM ? "from" : "to"),
                       "must be at most %g rpm", API_MAX_SPEED_RPM);
        return 1;
    }
    size_t n = (size_t)steps;
    req->omegas = core_malloc(n * sizeof *req->omegas);
    req->speeds_rpm = core_malloc(n * sizeof *req->speeds_rpm);
    if (!req->omegas || !req->speeds_rpm)
        return -1;
    for (size_t i = 0; i < n; i++) {
        /* both ends included; the last is exactly `to`, not from + (n-1) * step */
        double rpm =
            n == 1 ? from : (i + 1 == n ? to : from + (to - from) * (double)i / (double)(n - 1));
        req->speeds_rpm[i] = rpm;
        req->omegas[i] = api_rpm_to_rad_s(rpm);
    }
    req->n_speeds = n;
    return 0;
}

static void parse_orders(const cJSON *root, api_request *req, api_report *rep)
{
    const cJSON *arr = NULL;
    size_t n = 0;
    req->n_orders = 1;
    req->orders[0] = 1.0;
    if (api_json_get_array(root, "", "orders", API_OPTIONAL, API_MAX_ORDERS, &arr, &n, rep) !=
        API_GOT_OK)
        return;
    if (n == 0) {
        api_json_error(rep, "", "orders", "must have at least one order");
        return;
    }
    size_t i = 0;
    for (const cJSON *e = arr->child; e; e = e->next, i++) {
        char p[API_PTR_MAX];
        api_ptr_index(p, "/orders", i);
        api_json_number_value(e, p, API_POSITIVE, &req->orders[i], rep);
    }
    req->n_orders = n;
}

/* Is name a component of unit that a point may refer to? */
static int known_component(const core_unit *u, const char *name)
{
    for (size_t i = 0; i < u->n_bodies; i++)
        if (strcmp(u->bodies[i].name, name) == 0)
            return 1;
    for (size_t i = 0; i < u->n_bearings; i++)
        if (strcmp(u->bearings[i].name, name) == 0)
            return 1;
    return (u->has_generator && strcmp(name, "generator") == 0) ||
           (u->has_turbine && strcmp(name, "turbine") == 0);
}

core_code api_request_parse_points(const cJSON *root,
                                   const char *key,
                                   size_t max,
                                   const char *empty_hint,
                                   const api_unit *unit,
                                   api_point *points,
                                   size_t *n_points,
                                   api_report *rep)
{
    const cJSON *arr = NULL;
    size_t n = 0;
    *n_points = 0;
    if (api_json_get_array(root, "", key, API_OPTIONAL, max, &arr, &n, rep) != API_GOT_OK)
        return rep->code;
    if (n == 0)
        return api_json_error(rep, "", key, "must have at least one entry (%s)", empty_hint);
    const core_unit *u = api_unit_core(unit);
    char lp[API_PTR_MAX];
    api_ptr_key(lp, "", key);
    size_t i = 0;
    for (const cJSON *e = arr->child; e; e = e->next, i++) {
        char p[API_PTR_MAX];
        api_ptr_index(p, lp, i);
        api_point *pt = &points[i];
        if (cJSON_IsString(e) && e->valuestring) {
            const char *name = e->valuestring;
            if (!e->valuestring[0] || !api_utf8_valid(name) || strlen(name) >= sizeof pt->label ||
                (u && !known_component(u, name))) {
                api_json_error(rep, p, NULL,
                               "unknown component '%.80s' (give the name of a rigid body or "
                               "bearing, \"generator\", \"turbine\", or a node index)",
                               api_utf8_valid(name) ? name : "?");
                continue;
            }
            snprintf(pt->label, sizeof pt->label, "%s", name);
            pt->is_node = 0;
        } else if (cJSON_IsNumber(e)) {
            double v;
            if (api_json_number_value(e, p, API_NONNEG, &v, rep) != API_GOT_OK)
                continue;
            /* the mesh is api_job's: it checks the index against the actual node count */
            if (v >= API_MAX_NODES || v != floor(v)) {
                api_json_error(rep, p, NULL, "must be a node index, an integer in [0, %d]",
                               API_MAX_NODES - 1);
                continue;
            }
            pt->is_node = 1;
            pt->node = (size_t)v;
            snprintf(pt->label, sizeof pt->label, "node %zu", pt->node);
        } else {
            api_json_error(rep, p, NULL, "must be a component name or a node index");
        }
    }
    *n_points = n;
    return rep->code;
}

/* "solver": "auto" (default) | "dense" | "banded" (modal, campbell; issue 12). */
static void parse_solver(const cJSON *root, api_request *req, api_report *rep)
{
    static const core_eig_solver solvers[] = {CORE_EIG_AUTO, CORE_EIG_DENSE, CORE_EIG_BANDED};
    const char *s = NULL;
    if (api_json_get_string(root, "", "solver", API_OPTIONAL, 0, &s, rep) != API_GOT_OK)
        return;
    for (size_t i = 0; i < sizeof solvers / sizeof solvers[0]; i++)
        if (strcmp(s, core_eig_solver_name(solvers[i])) == 0) {
            req->solver = solvers[i];
            return;
        }
    api_json_error(rep, "", "solver", "unknown solver '%.40s'; supported: auto, dense, banded", s);
}

int api_request_parse_modal(const cJSON *root,
                            const api_unit *unit,
                            api_request *req,
                            api_report *rep)
{
    (void)unit;
    parse_solver(root, req, rep);
    return 0;
}

int api_request_parse_campbell(const cJSON *root,
                               const api_unit *unit,
                               api_request *req,
                               api_report *rep)
{
    (void)unit;
    parse_orders(root, req, rep);
    parse_solver(root, req, rep);
    return 0;
}

/* "continuation_steps" of a static request: at least this many equal load steps. */
int api_request_parse_static(const cJSON *root,
                             const api_unit *unit,
                             api_request *req,
                             api_report *rep)
{
    (void)unit;
    long steps = 0;
    if (api_json_get_integer(root, "", "continuation_steps", API_OPTIONAL, 1,
                             API_MAX_CONTINUATION_STEPS, &steps, rep) == API_GOT_OK)
        req->continuation_steps = (size_t)steps;
    return 0;
}

/* "nodes" of an unbalance_response request: the reported points. */
int api_request_parse_nodes(const cJSON *root,
                            const api_unit *unit,
                            api_request *req,
                            api_report *rep)
{
    api_request_parse_points(root, "nodes", API_MAX_POINTS, "omit it for all", unit, req->points,
                             &req->n_points, rep);
    return 0;
}

core_code api_request_parse_tree(cJSON *root,
                                 const api_analysis_row *row,
                                 const api_unit *unit,
                                 api_request **out,
                                 api_report *rep)
{
    *out = NULL;
    const api_request_shape *shape = row->ops->shape;
    api_request *req = core_calloc(1, sizeof *req);
    if (!req)
        goto oom;
    req->n_modes = 10;
    req->n_orders = 1;
    req->orders[0] = 1.0;
    req->type = shape->id;
    req->shape = shape;
    req->bearings = API_BEARINGS_COMPUTED;
    if (row->flags & API_AN_BEARING_SOURCE)
        api_bearing_source_parse(root, unit, req, rep); /* "bearings" (api/job_bearing.c) */
    if (shape->members) {
        size_t n = 0;
        while (shape->members[n])
            n++;
        api_json_check_members(root, "", shape->members, n, rep);
    }
    if (shape->parse && shape->parse(root, unit, req, rep) < 0)
        goto oom;
    if (shape->modes) {
        long modes = 10;
        api_json_get_integer(root, "", "modes", API_OPTIONAL, 1, API_MAX_MODES, &modes, rep);
        req->n_modes = (size_t)modes;
    }
    if (shape->speeds != API_SPEEDS_NONE && parse_speeds(root, row, req, rep) < 0)
        goto oom;
    if (rep->n > 0 || rep->n_dropped > 0) {
        api_request_destroy(req);
        return rep->code;
    }
    *out = req;
    return CORE_OK;
oom:
    api_request_destroy(req);
    api_report_init(rep);
    return api_report_add(rep, CORE_E_NOMEM, "", "out of memory while reading the request");
}

const api_analysis_row *api_request_row(const cJSON *root, api_report *rep)
{
    if (!cJSON_IsObject(root)) {
        api_report_add(rep, API_E_SCHEMA, "", "an analysis request must be a JSON object");
        return NULL;
    }
    const char *type = NULL;
    if (api_json_get_string(root, "", "type", API_REQUIRED, 0, &type, rep) != API_GOT_OK)
        return NULL;
    const api_analysis_row *row = api_analysis_find(type);
    if (!row) {
        char names[API_ANALYSIS_NAMES_MAX];
        api_analysis_names_join(names, sizeof names);
        api_json_error(rep, "", "type", "unknown analysis type '%.60s'; supported: %s", type,
                       names);
    }
    return row;
}

core_code api_request_parse(
    const char *body, size_t len, const api_unit *unit, api_request **out, api_report *rep)
{
    api_report local;
    if (!rep)
        rep = &local;
    api_report_init(rep);
    if (!out)
        return api_report_add(rep, CORE_E_INVALID, "", "no output pointer");
    *out = NULL;
    cJSON *root = api_json_parse(body, len, rep);
    if (!root)
        return rep->code;
    const api_analysis_row *row = api_request_row(root, rep);
    core_code rc = rep->code;
    if (row && !(row->flags & API_AN_REQUEST))
        rc = api_json_error(rep, "", "type", "'%s' is not read by api_request_parse", row->name);
    else if (row)
        rc = api_request_parse_tree(root, row, unit, out, rep);
    cJSON_Delete(root);
    return rc;
}

size_t api_point_node(const api_unit *unit,
                      const core_model *model,
                      const api_point *at,
                      const char *ptr,
                      api_report *rep)
{
    size_t n_nodes = core_model_n_nodes(model);
    if (at->is_node) {
        if (at->node < n_nodes)
            return at->node;
        api_report_add(rep, CORE_E_INVALID, ptr,
                       "node %zu does not exist: the model has nodes 0 to %zu", at->node,
                       n_nodes - 1);
        return (size_t)-1;
    }
    size_t node = api_unit_component_node(unit, model, at->label); /* api/unit.c */
    if (node == (size_t)-1 || node >= n_nodes)
        api_report_add(rep, CORE_E_INVALID, ptr, "unknown component '%.60s'", at->label);
    return node < n_nodes ? node : (size_t)-1;
}

void api_request_destroy(api_request *req)
{
    if (!req)
        return;
    core_free(req->omegas);
    core_free(req->speeds_rpm);
    if (req->shape && req->shape->destroy)
        req->shape->destroy(req);
    core_free(req);
}

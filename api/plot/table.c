/* api/plot/table.c — the plot room's one table: analysis type -> plot names -> renderer, and
 * its CSV writer (api/plot.h). api_plot_names, api_plot_svg, api_plot_offered, api_result_csv,
 * the option checks and api_plot_describe all look a type up here; no other file of api/plot/
 * knows analysis types. Adding a plot: its renderer in the file of what it draws, declared in
 * api/plot/plots.h, and its name in the type's row below.
 *
 * Every plot renders from the stored result JSON alone; the unit JSON (optional) adds the
 * unit's name, its rated speed and its components. */
#include "api/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/limits.h"
#include "api/plot/plots.h"
#include "api/plot/svg.h"
#include "core/mem.h"

/* The query options a plot honours beyond the result (api_plot_opts; mode is taken by every
 * plot and ignored by those without modes, as the server always did). */
enum {
    TAKES_MODE = 1,   /* ?mode=N: the mode or bearing drawn */
    TAKES_FMAX = 2,   /* ?fmax_hz= / ?fmax_rpm=: the top of the frequency axis */
    TAKES_DAMPING = 4 /* ?damping=log_decrement */
};

#define MAX_PLOTS 6 /* plots of one analysis type; unbalance_response has the most, 5 */

/* One analysis type: names[k] is drawn by render[k], honours takes[k], and is offered for a
 * result r when offered[k] is NULL or offered[k](r) (optional plots: api_plot_offered). */
typedef struct plot_type {
    const char *type;
    const char *names[MAX_PLOTS + 1]; /* NULL-terminated: what api_plot_names returns */
    api_plot_render_fn render[MAX_PLOTS];
    unsigned takes[MAX_PLOTS];
    int (*offered[MAX_PLOTS])(const cJSON *result);
    api_plot_csv_fn csv;
} plot_type;

static const plot_type types[] = {
    {"modal",
     {"mode-shape", "mode-orbits", "root-locus", "s-plane"},
     {api_plot_mode_shape, api_plot_mode_orbits, api_plot_modal_locus, api_plot_modal_splane},
     {TAKES_MODE, TAKES_MODE},
     {NULL},
     api_csv_modal},
    {"campbell",
     {"campbell", "stability", "root-locus", "s-plane"},
     {api_plot_campbell, api_plot_stability, api_plot_campbell_locus, api_plot_campbell_splane},
     {TAKES_FMAX, TAKES_DAMPING, TAKES_DAMPING},
     {NULL},
     api_csv_campbell},
    {"unbalance_response",
     {"response", "response-log", "bearing-forces", "support-response", "support-forces"},
     {api_plot_response, api_plot_response_log, api_plot_bearing_forces, api_plot_support_response,
      api_plot_support_forces},
     {0},
     {NULL, NULL, NULL, api_plot_has_supports, api_plot_has_supports},
     api_csv_unbalance},
    {"static", {"static-deflection"}, {api_plot_static_deflection}, {0}, {NULL}, api_csv_static},
    {"bearing_coefficients",
     {"bearing-coefficients", "pressure", "bearing-layout"},
     {api_plot_bearing_coefficients, api_plot_bearing_pressure, api_plot_bearing_layout},
     {TAKES_MODE, 0, TAKES_MODE},
     {NULL},
     api_csv_bearing},
    {"sweep",
     {"stability-map", "sweep-lines"},
     {api_plot_stability_map, api_plot_sweep_lines},
     {0},
     {api_plot_sweep_has_map, api_plot_sweep_has_lines},
     api_csv_sweep},
    {"reduction",
     {"frequencies"},
     {api_plot_reduction_frequencies},
     {0},
     {NULL},
     api_csv_reduction},
    {"transient",
     {"orbit", "time-series", "poincare", "phase"},
     {api_plot_orbit, api_plot_time_series, api_plot_poincare, api_plot_phase},
     {0},
     {NULL},
     api_csv_transient},
    {"bifurcation",
     {"bifurcation", "contact-force"},
     {api_plot_bifurcation, api_plot_contact_force},
     {0},
     {NULL},
     api_csv_bifurcation},
    {"bearing_load",
     {"load-orbit", "load-time"},
     {api_plot_load_orbit, api_plot_load_time},
     {0},
     {NULL},
     api_csv_bearing_load},
    {"spectrum", {"spectrum"}, {api_plot_spectrum}, {0}, {NULL}, api_csv_spectrum},
    {"shaft_loads", {NULL}, {NULL}, {0}, {NULL}, api_csv_shaft_loads}, /* a table only */
    {"bearing_identification",
     {"identification"},
     {api_plot_identification},
     {0},
     {NULL},
     api_csv_identification},
    {"model_comparison",
     {"model-comparison"},
     {api_plot_model_comparison},
     {0},
     {NULL},
     api_csv_model_comparison},
    {"calibrate",
     {"model-comparison"},
     {api_plot_model_comparison},
     {0},
     {NULL},
     api_csv_model_comparison},
    {"pull_separation",
     {"pull-separation"},
     {api_plot_pull_separation},
     {0},
     {NULL},
     api_csv_pull_separation},
    {"ucs", {"ucs"}, {api_plot_ucs}, {0}, {NULL}, api_csv_ucs},
    {"frf", {"frf", "frf-nyquist"}, {api_plot_frf, api_plot_frf_nyquist}, {0}, {NULL}, api_csv_frf},
    {"mass_properties",
     {"mass-distribution"},
     {api_plot_mass_distribution},
     {0},
     {NULL},
     api_csv_mass},
};

static const char *const query_names[] = {"mode", "fmax_hz", "fmax_rpm", "damping", NULL};

/* The row of type, or NULL (also for type NULL). */
static const plot_type *find_type(const char *type)
{
    for (size_t i = 0; type && i < sizeof types / sizeof types[0]; i++)
        if (strcmp(types[i].type, type) == 0)
            return &types[i];
    return NULL;
}

/* Index of plot in t's names, or -1 (also for t or plot NULL). */
static int find_plot(const plot_type *t, const char *plot)
{
    for (int k = 0; t && plot && t->names[k]; k++)
        if (strcmp(t->names[k], plot) == 0)
            return k;
    return -1;
}

const char *const *api_plot_names(const char *type)
{
    const plot_type *t = find_type(type);
    return t ? t->names : NULL;
}

/* ---- options ------------------------------------------------------------------------- */

void api_plot_opts_init(api_plot_opts *o)
{
    o->mode = 0;
    o->fmax_hz = NAN;
    o->log_decrement = 0;
}

const char *const *api_plot_query_names(void)
{
    return query_names;
}

core_code api_plot_opt_set(api_plot_opts *o, const char *name, const char *value, core_err *err)
{
    const char *v = value ? value : "";
    char *end = NULL;
    if (strcmp(name, "mode") == 0) {
        long long m = *v >= '0' && *v <= '9' ? strtoll(v, &end, 10) : 0;
        if (!end || *end || m < 1 || m > 1000000)
            return core_err_set(err, CORE_E_INVALID, "mode",
                                "mode must be a mode number from 1, got '%.40s'", v);
        o->mode = (size_t)m;
        return CORE_OK;
    }
    if (strcmp(name, "fmax_hz") == 0 || strcmp(name, "fmax_rpm") == 0) {
        int rpm = name[5] == 'r';
        double f = *v ? strtod(v, &end) : NAN;
        double hz = rpm ? f / 60 : f;
        if (!end || *end || !(hz > 0) || !(hz <= API_PLOT_MAX_FMAX_HZ))
            return core_err_set(err, CORE_E_INVALID, name,
                                "%s must be a number > 0 and at most %g, got '%.40s'", name,
                                rpm ? API_PLOT_MAX_FMAX_HZ * 60 : API_PLOT_MAX_FMAX_HZ, v);
        o->fmax_hz = hz;
        return CORE_OK;
    }
    if (strcmp(name, "damping") == 0) {
        if (strcmp(v, "ratio") != 0 && strcmp(v, "log_decrement") != 0)
            return core_err_set(err, CORE_E_INVALID, "damping",
                                "damping must be 'ratio' or 'log_decrement', got '%.40s'", v);
        o->log_decrement = v[0] == 'l';
        return CORE_OK;
    }
    return core_err_set(err, CORE_E_INVALID, "plot", "plots take no parameter '%.40s'", name);
}

core_code
api_plot_opts_check(const char *type, const char *plot, const api_plot_opts *o, core_err *err)
{
    const plot_type *t = find_type(type);
    int k = find_plot(t, plot);
    unsigned takes = k >= 0 ? t->takes[k] : 0;
    if (isfinite(o->fmax_hz) && !(takes & TAKES_FMAX))
        return core_err_set(
            err, CORE_E_INVALID, "fmax_hz",
            "fmax_hz / fmax_rpm apply to the campbell plot of a campbell result only");
    if (o->log_decrement && !(takes & TAKES_DAMPING))
        return core_err_set(err, CORE_E_INVALID, "damping",
                            "damping applies to the stability and root-locus plots of a campbell "
                            "result only");
    return CORE_OK;
}

core_code api_plot_svg(const char *type,
                       const char *result_json,
                       size_t result_len,
                       const char *unit_json,
                       size_t unit_len,
                       const char *plot,
                       size_t mode,
                       char **svg,
                       core_err *err)
{
    api_plot_opts o;
    api_plot_opts_init(&o);
    o.mode = mode;
    return api_plot_svg_opts(type, result_json, result_len, unit_json, unit_len, plot, &o, svg,
                             err);
}

core_code api_plot_svg_opts(const char *type,
                            const char *result_json,
                            size_t result_len,
                            const char *unit_json,
                            size_t unit_len,
                            const char *plot,
                            const api_plot_opts *opts,
                            char **svg,
                            core_err *err)
{
    *svg = NULL;
    api_plot_opts defaults;
    api_plot_opts_init(&defaults);
    if (!opts)
        opts = &defaults;
    const plot_type *t = find_type(type);
    if (!t)
        return core_err_set(err, CORE_E_INVALID, "type", "no plots for analysis type '%.40s'",
                            type ? type : "");
    int k = find_plot(t, plot);
    if (k < 0)
        return core_err_set(err, CORE_E_INVALID, "plot", "a %s result has no plot '%.40s'", type,
                            plot ? plot : "");
    if (api_plot_opts_check(type, plot, opts, err) != CORE_OK)
        return CORE_E_INVALID;

    core_code rc = CORE_OK;
    cJSON *res = NULL, *unit_doc = NULL;
    api_plot_unit *unit = core_calloc(1, sizeof *unit);
    if (!unit) {
        rc = core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
        goto done;
    }
    res = api_plot_parse(result_json, result_len, "result", err);
    if (!res) {
        rc = CORE_E_INVALID;
        goto done;
    }
    if (unit_json && unit_len) {
        unit_doc = api_plot_parse(unit_json, unit_len, "unit", err);
        if (!unit_doc) {
            rc = CORE_E_INVALID;
            goto done;
        }
        api_plot_read_unit(unit_doc, unit);
    }
    api_plot_in in = {res, unit, opts};
    rc = t->render[k](&in, svg, err);
done:
    cJSON_Delete(unit_doc);
    cJSON_Delete(res);
    core_free(unit);
    return rc;
}

int api_plot_offered(const char *type, const char *plot, const char *result_json, size_t result_len)
{
    const plot_type *t = find_type(type);
    int k = find_plot(t, plot);
    if (k < 0)
        return 0;
    if (!t->offered[k])
        return 1;
    cJSON *res = api_plot_parse(result_json, result_len, "result", NULL);
    int ok = res && t->offered[k](res);
    cJSON_Delete(res);
    return ok;
}

core_code api_result_csv(
    const char *type, const char *result_json, size_t result_len, char **csv, core_err *err)
{
    *csv = NULL;
    const plot_type *t = find_type(type);
    if (!t)
        return core_err_set(err, CORE_E_INVALID, "type", "no table for analysis type '%.40s'",
                            type ? type : "");
    cJSON *res = api_plot_parse(result_json, result_len, "result", err);
    if (!res)
        return CORE_E_INVALID;
    core_code rc = t->csv(res, csv, err);
    cJSON_Delete(res);
    return rc;
}

/* ---- the table described (GET /api/v1/analyses) --------------------------------------- */

const char *api_plot_type_at(size_t i)
{
    return i < sizeof types / sizeof types[0] ? types[i].type : NULL;
}

/* The query names of takes, in query_names' order ("mode", "fmax_hz", "fmax_rpm",
 * "damping"), into the array opts. Returns 0, or -1 when out of memory. */
static int add_options(cJSON *opts, unsigned takes)
{
    static const unsigned flag[] = {TAKES_MODE, TAKES_FMAX, TAKES_FMAX, TAKES_DAMPING};
    for (size_t q = 0; query_names[q]; q++)
        if ((takes & flag[q]) && !cJSON_AddItemToArray(opts, cJSON_CreateString(query_names[q])))
            return -1;
    return 0;
}

core_code api_plot_describe(const char *type, cJSON *obj, core_err *err)
{
    const plot_type *t = find_type(type);
    cJSON *plots = cJSON_AddArrayToObject(obj, "plots");
    if (!plots || !cJSON_AddBoolToObject(obj, "csv", t && t->csv))
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory describing the plots");
    for (size_t k = 0; t && t->names[k]; k++) {
        cJSON *p = cJSON_CreateObject(), *opts = NULL;
        if (!p || !cJSON_AddItemToArray(plots, p) ||
            !cJSON_AddStringToObject(p, "name", t->names[k]) ||
            !(opts = cJSON_AddArrayToObject(p, "options")) || add_options(opts, t->takes[k]) != 0 ||
            !cJSON_AddBoolToObject(p, "optional", t->offered[k] != NULL))
            return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory describing the plots");
    }
    return CORE_OK;
}

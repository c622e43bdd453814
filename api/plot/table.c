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

/* ---- JSON readers --------------------------------------------------------------------- */

const cJSON *api_json_first(const cJSON *arr)
{
    return cJSON_IsArray(arr) ? arr->child : NULL;
}

double api_csv_next(const cJSON **cur)
{
    const cJSON *v = *cur;
    if (!v)
        return NAN;
    *cur = v->next;
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

double api_json_num(const cJSON *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

const char *api_json_str(const cJSON *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

const cJSON *api_json_arr(const cJSON *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    return cJSON_IsArray(v) ? v : NULL;
}

double *api_json_numbers(const cJSON *arr, size_t n, core_err *err)
{
    double *v = core_malloc((n ? n : 1) * sizeof *v);
    if (!v) {
        core_err_set(err, CORE_E_NOMEM, "plot", "out of memory reading the result");
        return NULL;
    }
    size_t i = 0;
    const cJSON *e = arr ? arr->child : NULL;
    for (; i < n && e; i++, e = e->next)
        v[i] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
    for (; i < n; i++)
        v[i] = NAN;
    return v;
}

int api_whirl_family(const char *whirl)
{
    if (whirl && strcmp(whirl, "forward") == 0)
        return 0;
    if (whirl && strcmp(whirl, "backward") == 0)
        return 1;
    return 2;
}

core_code api_plot_bad_result(core_err *err, const char *what)
{
    return core_err_set(err, CORE_E_INVALID, "result", "the result document has no valid %s", what);
}

/* Light red band below zeta = 0, the emphasised zero line, its label. */
void api_plot_zero_line(api_svg *s, const api_panel *p, int log_decrement)
{
    double pz = api_panel_py(p, 0);
    if (isnan(pz))
        return;
    if (p->y.lo < 0) {
        api_style band = {NULL, 0, NULL, "#fbe3e0", 0};
        api_svg_rect_px(s, p->x0, pz, p->w, p->y0 + p->h - pz, &band);
        if (p->y0 + p->h - pz >= 16) {
            api_svg_text_px(s, p->x0 + 6, p->y0 + p->h - 6, 10.5, API_ANCHOR_START, "#b03030", 0, 0,
                            log_decrement ? "unstable (\xCE\xB4 < 0)" : "unstable (\xCE\xB6 < 0)");
            api_svg_reserve(s, p->x0 + 4, p->y0 + p->h - 18, p->x0 + 100, p->y0 + p->h);
        }
    }
    api_svg_line_px(s, p->x0, pz, p->x0 + p->w, pz, "#000000", 1.8, NULL);
}

void api_plot_modes_by_whirl(api_svg *s,
                             const api_panel *p,
                             const cJSON *modes,
                             void (*xy)(const cJSON *mode, double *x, double *y),
                             api_legend *lg)
{
    static const api_marker mk[3] = {API_MARKER_CIRCLE, API_MARKER_SQUARE, API_MARKER_TRIANGLE};
    static const char *const names[3] = {"forward", "backward", "mixed / planar"};
    int seen[3] = {0, 0, 0};
    size_t k = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, modes)
    {
        double x, y, idx = api_json_num(e, "index");
        xy(e, &x, &y);
        int fam = api_whirl_family(api_json_str(e, "whirl"));
        seen[fam] = 1;
        char lab[24];
        snprintf(lab, sizeof lab, "%d", isfinite(idx) ? (int)idx : (int)k + 1);
        api_svg_group_begin(s, "mode");
        if (api_svg_marker(s, p, x, y, mk[fam], 9, "#222222", api_color((api_family)fam, 0)))
            api_svg_label(s, p, api_panel_px(p, x), api_panel_py(p, y), 10, "#222222", lab);
        api_svg_group_end(s);
        k++;
    }
    for (int f = 0; f < 3; f++)
        if (seen[f])
            api_legend_add(lg, names[f], &(api_style){"#222222", 1, NULL, NULL, 0}, mk[f],
                           api_color((api_family)f, 0));
}

/* ---- documents ------------------------------------------------------------------------ */

static cJSON *parse(const char *json, size_t len, const char *where, core_err *err)
{
    if (!json) {
        core_err_set(err, CORE_E_INVALID, where, "no %s document", where);
        return NULL;
    }
    const char *end = NULL;
    /* cJSON_ParseWithLengthOpts with return_parse_end: no global error pointer (STYLE E3). */
    cJSON *doc = cJSON_ParseWithLengthOpts(json, len, &end, 0);
    if (!doc)
        core_err_set(err, CORE_E_INVALID, where, "the %s document is not valid JSON", where);
    return doc;
}

static void add_comp(api_plot_unit *u, api_comp_kind kind, const char *name, double z)
{
    if (!isfinite(z) || u->n_comp >= API_PLOT_MAX_COMPONENTS)
        return;
    api_comp *c = &u->comp[u->n_comp++];
    c->kind = kind;
    c->z = z;
    snprintf(c->name, sizeof c->name, "%s", name);
}

/* Components as api/result.c names them in results: the given name, else "bearing N",
 * "rigid body N" (1-based), "generator", "turbine". */
static void read_unit(const cJSON *doc, api_plot_unit *u)
{
    const char *name = api_json_str(doc, "name");
    snprintf(u->name, sizeof u->name, "%s", name ? name : "");
    double rated = api_json_num(doc, "rated_speed_rpm");
    u->rated_rpm = isfinite(rated) && rated > 0 ? rated : 0;
    char def[64];
    size_t i = 0;
    const cJSON *e;
    const cJSON *arr = api_json_arr(doc, "bearings");
    cJSON_ArrayForEach(e, arr)
    {
        const char *n = api_json_str(e, "name");
        snprintf(def, sizeof def, "bearing %zu", ++i);
        add_comp(u, API_COMP_BEARING, n && *n ? n : def, api_json_num(e, "z"));
    }
    i = 0;
    arr = api_json_arr(doc, "rigid_bodies");
    cJSON_ArrayForEach(e, arr)
    {
        const char *n = api_json_str(e, "name");
        snprintf(def, sizeof def, "rigid body %zu", ++i);
        add_comp(u, API_COMP_BODY, n && *n ? n : def, api_json_num(e, "z"));
    }
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(doc, "generator");
    if (cJSON_IsObject(g)) {
        const char *n = api_json_str(g, "name");
        add_comp(u, API_COMP_GENERATOR, n && *n ? n : "generator", api_json_num(g, "hub_z"));
    }
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(doc, "turbine");
    if (cJSON_IsObject(t)) {
        const char *n = api_json_str(t, "name");
        add_comp(u, API_COMP_TURBINE, n && *n ? n : "turbine", api_json_num(t, "z"));
    }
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
    res = parse(result_json, result_len, "result", err);
    if (!res) {
        rc = CORE_E_INVALID;
        goto done;
    }
    if (unit_json && unit_len) {
        unit_doc = parse(unit_json, unit_len, "unit", err);
        if (!unit_doc) {
            rc = CORE_E_INVALID;
            goto done;
        }
        read_unit(unit_doc, unit);
    }
    api_plot_in in = {res, unit, opts->mode, opts};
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
    cJSON *res = parse(result_json, result_len, "result", NULL);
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
    cJSON *res = parse(result_json, result_len, "result", err);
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

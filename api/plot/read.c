/* api/plot/read.c — the plot room's reader of result and unit documents (api/plot/read.h). */
#include "api/plot/read.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/mem.h"

/* ---- documents ------------------------------------------------------------------------ */

cJSON *api_plot_parse(const char *json, size_t len, const char *where, core_err *err)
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

void api_plot_read_unit(const cJSON *doc, api_plot_unit *u)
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

/* ---- members --------------------------------------------------------------------------- */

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
    api_json_fill(arr, n, v);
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

const cJSON *api_json_obj(const cJSON *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    return cJSON_IsObject(v) ? v : NULL;
}

size_t api_json_len(const cJSON *a)
{
    return a ? (size_t)cJSON_GetArraySize(a) : 0;
}

void api_json_fill(const cJSON *a, size_t n, double *dst)
{
    size_t i = 0;
    const cJSON *e = a ? a->child : NULL;
    for (; i < n && e; i++, e = e->next)
        dst[i] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
    for (; i < n; i++)
        dst[i] = NAN;
}

void api_csv_cell(api_buf *b, double v)
{
    api_buf_puts(b, ",");
    if (isfinite(v))
        api_buf_exact(b, v);
}

/* api/plot/ucs.c — the "ucs" plot and table of the design-review analysis ucs
 * (api/analysis/design/ucs.c).
 *
 * "ucs": log-log map of the forward synchronous critical speeds over the spring stiffness,
 * one line per mode, with each real bearing's kxx (solid) and kyy (dashed; legend "kxx NAME") over
 * the overlay speeds drawn as speed-against-stiffness curves: where a bearing curve crosses a mode
 * line is the estimate of that critical speed with the real bearings (the classic UCS reading); the
 * unit's rated speed is a dotted horizontal line. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/limits.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/mem.h"

/* Range of the positive finite entries of arr into [*lo, *hi]. */
static void widen(const cJSON *arr, double *lo, double *hi)
{
    const cJSON *e;
    cJSON_ArrayForEach(e, arr)
    {
        if (cJSON_IsNumber(e) && isfinite(e->valuedouble) && e->valuedouble > 0) {
            *lo = fmin(*lo, e->valuedouble);
            *hi = fmax(*hi, e->valuedouble);
        }
    }
}

core_code api_plot_ucs(const api_plot_in *in, char **svg, core_err *err)
{
    *svg = NULL;
    const cJSON *ks = api_json_arr(in->result, "stiffness");
    const cJSON *modes = api_json_arr(in->result, "modes");
    const cJSON *brg = api_json_arr(in->result, "bearings");
    size_t nk = (size_t)cJSON_GetArraySize(ks);
    if (!ks || nk < 2 || !modes)
        return api_plot_bad_result(err, "stiffness and modes arrays");
    double xlo = INFINITY, xhi = 0, ylo = INFINITY, yhi = 0;
    widen(ks, &xlo, &xhi);
    const cJSON *e;
    cJSON_ArrayForEach(e, modes) widen(api_json_arr(e, "critical_speed_rpm"), &ylo, &yhi);
    if (in->unit->rated_rpm > 0) {
        ylo = fmin(ylo, in->unit->rated_rpm);
        yhi = fmax(yhi, in->unit->rated_rpm);
    }
    if (!(xhi > 0))
        return api_plot_bad_result(err, "positive stiffness");
    if (!(yhi > 0)) { /* no critical at all: still a valid (empty) map */
        ylo = 1;
        yhi = 1000;
    }
    core_code rc = CORE_OK;
    double *k = api_json_numbers(ks, nk, err);
    double *v = k ? core_malloc((nk + API_MAX_SPEEDS) * 2 * sizeof *v) : NULL;
    if (!v) {
        core_free(k);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    }
    api_legend lg;
    api_legend_init(&lg);
    api_panel p = {.x0 = 84, .y0 = 60, .w = API_SVG_WIDTH - 84 - 200, .h = 372};
    api_axis_log(&p.x, xlo, xhi);
    api_axis_log(&p.y, ylo, yhi);
    char title[200];
    snprintf(title, sizeof title, "Undamped critical speed map");
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, in->unit->name);
    api_svg_axes(&s, &p, "bearing stiffness k (N/m)", "critical speed (rpm)");
    api_svg_clip_begin(&s, &p, "ucs", NULL, NULL);
    size_t m = 0;
    cJSON_ArrayForEach(e, modes)
    {
        double *cs = api_json_numbers(api_json_arr(e, "critical_speed_rpm"), nk, err);
        if (!cs) {
            rc = CORE_E_NOMEM;
            break;
        }
        api_style st = {api_color(API_FAMILY_FORWARD, m), 2.2, NULL, NULL, 0};
        api_svg_polyline(&s, &p, nk, k, cs, &st, 0);
        core_free(cs);
        char lab[72];
        snprintf(lab, sizeof lab, "mode %zu (forward)", ++m);
        api_legend_add(&lg, lab, &st, API_MARKER_NONE, NULL);
    }
    size_t b = 0;
    cJSON_ArrayForEach(e, brg)
    {
        const cJSON *sp = api_json_arr(e, "speed_rpm");
        size_t ns = (size_t)cJSON_GetArraySize(sp);
        if (ns > API_MAX_SPEEDS)
            ns = API_MAX_SPEEDS;
        const char *name = api_json_str(e, "name");
        for (int dir = 0; dir < 2 && rc == CORE_OK; dir++) {
            const cJSON *ka = api_json_arr(e, dir ? "kyy" : "kxx");
            size_t n = 0;
            const cJSON *a = sp ? sp->child : NULL, *c = ka ? ka->child : NULL;
            for (; a && c && n < ns; a = a->next, c = c->next) {
                if (!cJSON_IsNumber(a) || !cJSON_IsNumber(c) || !(a->valuedouble > 0) ||
                    !(c->valuedouble > 0))
                    continue; /* standstill and a bearing without stiffness have no place */
                v[n] = c->valuedouble;
                v[ns + n] = a->valuedouble;
                n++;
            }
            api_style st = {api_color(API_FAMILY_BACKWARD, b), 1.6, dir ? "6 4" : NULL, NULL, 0};
            api_svg_polyline(&s, &p, n, v, v + ns, &st, 0);
            char lab[72];
            snprintf(lab, sizeof lab, "%s %.56s", dir ? "kyy" : "kxx", name ? name : "bearing");
            if (n > 0)
                api_legend_add(&lg, lab, &st, API_MARKER_NONE, NULL);
        }
        b++;
    }
    if (in->unit->rated_rpm > 0) {
        api_style st = {"#333333", 1.2, "2 3", NULL, 0};
        api_svg_line(&s, &p, p.x.lo, in->unit->rated_rpm, p.x.hi, in->unit->rated_rpm, &st);
        api_legend_add(&lg, "rated speed", &st, API_MARKER_NONE, NULL);
    }
    api_svg_group_end(&s);
    api_svg_legend(&s, &lg, p.x0 + p.w + 12, p.y0, 180, p.h);
    core_free(v);
    core_free(k);
    if (rc != CORE_OK) {
        api_svg_fini(&s);
        return core_err_set(err, rc, "plot", "out of memory");
    }
    return api_svg_end(&s, svg, err);
}

static void cell(api_buf *b, const cJSON *arr, size_t i)
{
    const cJSON *v = cJSON_GetArrayItem(arr, (int)i);
    api_buf_puts(b, ",");
    if (cJSON_IsNumber(v) && isfinite(v->valuedouble))
        api_buf_exact(b, v->valuedouble);
}

core_code api_csv_ucs(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *ks = api_json_arr(res, "stiffness");
    const cJSON *modes = api_json_arr(res, "modes");
    if (!ks || !modes)
        return api_plot_bad_result(err, "stiffness and modes arrays");
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "stiffness_N_per_m");
    const cJSON *e;
    size_t m = 0;
    cJSON_ArrayForEach(e, modes) api_buf_printf(&b, ",mode_%zu_rpm", ++m);
    api_buf_puts(&b, "\r\n");
    size_t nk = (size_t)cJSON_GetArraySize(ks);
    for (size_t i = 0; i < nk; i++) {
        const cJSON *k = cJSON_GetArrayItem(ks, (int)i);
        if (cJSON_IsNumber(k))
            api_buf_exact(&b, k->valuedouble);
        cJSON_ArrayForEach(e, modes) cell(&b, api_json_arr(e, "critical_speed_rpm"), i);
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

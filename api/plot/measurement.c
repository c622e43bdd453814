/* api/plot/measurement.c — plots and tables of the measurement analyses, from the stored result:
 *   bearing_load:           "load-orbit" (paper A Fig 3: filtered load orbit per bearing with
 *                           the static load as an arrow from the origin), "load-time"
 *   spectrum:               "spectrum" (paper A Fig 4: amplitude spectra, peaks labelled by
 *                           source)
 *   bearing_identification: "identification" (paper C Figs 8–9: k and c against angular
 *                           position, polar, with the medians as circles)
 *   shaft_loads:            table only */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/buf.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/const.h"
#include "core/mem.h"

/* Array member key of obj as numbers (core_malloc, *n its length); NULL when absent. */
static double *nums(const cJSON *obj, const char *key, size_t *n, core_err *err)
{
    const cJSON *a = api_json_arr(obj, key);
    *n = a ? (size_t)cJSON_GetArraySize(a) : 0;
    return a ? api_json_numbers(a, *n, err) : NULL;
}

static void scale(double *v, size_t n, double f)
{
    for (size_t i = 0; i < n; i++)
        v[i] *= f;
}

#define M_X0 86.0
#define M_Y0 58.0
#define M_H  380.0

static core_code
plot_orbit(const cJSON *res, const char *unit_name, int time, char **svg, core_err *err)
{
    const cJSON *bs = api_json_arr(res, "bearings"), *b;
    if (!bs || cJSON_GetArraySize(bs) == 0)
        return api_plot_bad_result(err, "bearings array");
    double amax = 0, tmax = 0;
    cJSON_ArrayForEach(b, bs)
    {
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(b, time ? "time" : "orbit"), *e;
        const char *keys[2] = {time ? "fx" : "x", time ? "fy" : "y"};
        for (int k = 0; k < 2; k++)
            cJSON_ArrayForEach(e, api_json_arr(o, keys[k])) if (cJSON_IsNumber(e)) amax =
                fmax(amax, fabs(e->valuedouble));
        cJSON_ArrayForEach(e, api_json_arr(o, "t_s")) if (cJSON_IsNumber(e)) tmax =
            fmax(tmax, e->valuedouble);
    }
    if (!(amax > 0))
        amax = 1;
    double fac = 1;
    const char *pre = "";
    api_si_prefix(amax, &fac, &pre);
    char title[200], xt[64], yt[64];
    snprintf(title, sizeof title, "%s at %.4g rpm",
             time ? "Bearing load against time" : "Bearing load orbit",
             api_json_num(res, "speed_rpm"));
    api_legend lg;
    api_legend_init(&lg);
    api_panel p = {.x0 = M_X0, .y0 = M_Y0, .h = M_H};
    if (time) {
        p.w = API_SVG_WIDTH - M_X0 - 200;
        api_axis_nice(&p.x, 0, tmax > 0 ? tmax : 1, 7);
        api_axis_nice(&p.y, -1.05 * amax * fac, 1.05 * amax * fac, 7);
        snprintf(xt, sizeof xt, "t (s)");
        snprintf(yt, sizeof yt, "load (%sN)", pre);
    } else {
        p.w = M_H; /* square: equal scales in x and y */
        api_axis_nice(&p.x, -1.05 * amax * fac, 1.05 * amax * fac, 7);
        p.y = p.x;
        snprintf(xt, sizeof xt, "fx (%sN)", pre);
        snprintf(yt, sizeof yt, "fy (%sN)", pre);
    }
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, unit_name);
    api_svg_axes(&s, &p, xt, yt);
    size_t i = 0;
    core_code rc = CORE_OK;
    cJSON_ArrayForEach(b, bs)
    {
        const char *nm = api_json_str(b, "name");
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(b, time ? "time" : "orbit");
        size_t nx = 0, ny = 0, nt = 0;
        double *x = nums(o, time ? "fx" : "x", &nx, err), *y = nums(o, time ? "fy" : "y", &ny, err);
        double *t = time ? nums(o, "t_s", &nt, err) : NULL;
        if (!x || !y || (time && !t)) {
            core_free(x);
            core_free(y);
            core_free(t);
            rc = api_plot_bad_result(err, time ? "time series" : "orbit");
            break;
        }
        scale(x, nx, fac);
        scale(y, ny, fac);
        api_style st = {api_color(API_FAMILY_SERIES, i), 1.6, NULL, NULL, 0};
        api_style st2 = {api_color(API_FAMILY_SERIES, i), 1.3, "5 3", NULL, 0};
        char lab[96];
        api_svg_clip_begin(&s, &p, "bearing", "data-bearing", nm ? nm : "");
        if (time) {
            size_t m = nt < nx ? nt : nx;
            api_svg_polyline(&s, &p, m, t, x, &st, 0);
            api_svg_polyline(&s, &p, nt < ny ? nt : ny, t, y, &st2, 0);
            snprintf(lab, sizeof lab, "%.60s fx", nm ? nm : "bearing");
            api_legend_add(&lg, lab, &st, API_MARKER_NONE, NULL);
            snprintf(lab, sizeof lab, "%.60s fy", nm ? nm : "bearing");
            api_legend_add(&lg, lab, &st2, API_MARKER_NONE, NULL);
        } else {
            api_svg_polyline(&s, &p, nx < ny ? nx : ny, x, y, &st, 0);
            const cJSON *mean = cJSON_GetObjectItemCaseSensitive(b, "mean");
            double mx = api_json_num(mean, "x") * fac, my = api_json_num(mean, "y") * fac;
            double x0 = api_panel_px(&p, 0), y0 = api_panel_py(&p, 0);
            double x1 = api_panel_px(&p, mx), y1 = api_panel_py(&p, my);
            if (isfinite(x1) && isfinite(y1)) {
                api_svg_line_px(&s, x0, y0, x1, y1, st.stroke, 2.0, NULL);
                api_svg_arrow_px(&s, x0, y0, x1, y1, 9, st.stroke);
            }
            snprintf(lab, sizeof lab, "%.60s (static %.3g %sN at %.0f\xC2\xB0)",
                     nm ? nm : "bearing", api_json_num(b, "mean_magnitude") * fac, pre,
                     api_json_num(b, "mean_direction_deg"));
            api_legend_add(&lg, lab, &st, API_MARKER_NONE, NULL);
        }
        api_svg_group_end(&s);
        core_free(x);
        core_free(y);
        core_free(t);
        i++;
    }
    if (rc != CORE_OK) {
        api_svg_fini(&s);
        return rc;
    }
    double lw = api_legend_width(&lg, 150, API_SVG_WIDTH - (p.x0 + p.w) - 20);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, M_Y0, lw, M_H);
    return api_svg_end(&s, svg, err);
}

#define SPEC_LABELS 8 /* peak labels on a spectrum: the largest distinct sources */

typedef struct spec_peak {
    const char *label;
    double f, a; /* Hz, amplitude in plot units */
    size_t spectrum;
    size_t group; /* index of its group's leader in the sorted array */
} spec_peak;

static int cmp_peak(const void *x, const void *y)
{
    const spec_peak *a = x, *b = y;
    return a->a > b->a ? -1 : a->a < b->a ? 1 : 0;
}

/* The peaks of all spectra with a known label, one label per source: peaks with the same label
 * within max(2 df, 2 %) of each other are one source (the same 50 Hz pick-up on eight
 * channels), labelled once at its largest peak ("mains 50 Hz \xC2\xB7 8 ch"), and only the
 * SPEC_LABELS largest sources are marked and labelled. */
static core_code spectrum_peaks(
    api_svg *s, const api_panel *p, const cJSON *sp, double df, double fac, core_err *err)
{
    size_t n = 0, k = 0, i = 0;
    const cJSON *e, *pk;
    cJSON_ArrayForEach(e, sp) n += (size_t)cJSON_GetArraySize(api_json_arr(e, "peaks"));
    spec_peak *v = core_malloc((n ? n : 1) * sizeof *v);
    if (!v)
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    cJSON_ArrayForEach(e, sp)
    {
        cJSON_ArrayForEach(pk, api_json_arr(e, "peaks"))
        {
            const char *l = api_json_str(pk, "label");
            double pf = api_json_num(pk, "freq_hz"), pa = api_json_num(pk, "amp") * fac;
            if (l && strcmp(l, "unknown") != 0 && isfinite(pf) && isfinite(pa) && k < n)
                v[k++] = (spec_peak){l, pf, pa, i, 0};
        }
        i++;
    }
    qsort(v, k, sizeof *v, cmp_peak);
    size_t n_groups = 0, count[SPEC_LABELS] = {0}, leader[SPEC_LABELS];
    for (i = 0; i < k; i++) {
        v[i].group = (size_t)-1;
        for (size_t g = 0; g < n_groups && v[i].group == (size_t)-1; g++) {
            const spec_peak *L = &v[leader[g]];
            if (strcmp(L->label, v[i].label) == 0 &&
                fabs(L->f - v[i].f) <= fmax(2 * df, 0.02 * L->f))
                v[i].group = g;
        }
        if (v[i].group == (size_t)-1 && n_groups < SPEC_LABELS) {
            leader[n_groups] = i;
            v[i].group = n_groups++;
        }
        if (v[i].group != (size_t)-1)
            count[v[i].group]++;
    }
    api_svg_group_begin(s, "peaks");
    for (i = 0; i < k; i++) {
        double px = api_panel_px(p, v[i].f), py = api_panel_py(p, v[i].a);
        if (v[i].group == (size_t)-1 || !isfinite(px) || !isfinite(py))
            continue;
        const char *col = api_color(API_FAMILY_SERIES, v[i].spectrum);
        api_svg_marker_px(s, px, py, API_MARKER_TRIANGLE, 6, col, col);
        api_svg_reserve(s, px - 3, py - 3, px + 3, py + 3);
    }
    for (size_t g = 0; g < n_groups; g++) {
        const spec_peak *L = &v[leader[g]];
        char lab[80], name[32]; /* the result's label as it is ("vortex_rope"): the CSV's */
        snprintf(name, sizeof name, "%.30s", L->label);
        if (count[g] > 1)
            snprintf(lab, sizeof lab, "%s %.3g Hz \xC2\xB7 %zu ch", name, L->f, count[g]);
        else
            snprintf(lab, sizeof lab, "%s %.3g Hz", name, L->f);
        api_svg_label(s, p, api_panel_px(p, L->f), api_panel_py(p, L->a), 10, "#333333", lab);
    }
    api_svg_group_end(s);
    core_free(v);
    return CORE_OK;
}

static core_code plot_spectrum(const cJSON *res, const char *unit_name, char **svg, core_err *err)
{
    const cJSON *sp = api_json_arr(res, "spectra"), *e;
    double df = api_json_num(res, "df_hz");
    if (!sp || cJSON_GetArraySize(sp) == 0 || !(df > 0))
        return api_plot_bad_result(err, "spectra array");
    double amax = 0, fmax_ = 0;
    cJSON_ArrayForEach(e, sp)
    {
        size_t n = 0;
        const cJSON *a = api_json_arr(e, "amp"), *v;
        cJSON_ArrayForEach(v, a)
        {
            if (cJSON_IsNumber(v) && n > 0)
                amax = fmax(amax, v->valuedouble);
            n++;
        }
        fmax_ = fmax(fmax_, (double)(n ? n - 1 : 0) * df);
    }
    if (!(amax > 0))
        amax = 1;
    double fac = 1;
    const char *pre = "";
    api_si_prefix(amax, &fac, &pre);
    char title[160], yt[64];
    snprintf(title, sizeof title, "Amplitude spectrum at %.4g rpm (running speed %.3g Hz)",
             api_json_num(res, "speed_rpm"), api_json_num(res, "running_hz"));
    const char *unit = api_json_str(sp->child, "unit");
    snprintf(yt, sizeof yt, "amplitude (%s%s)", pre, unit ? unit : "");
    api_panel p = {.x0 = M_X0, .y0 = M_Y0, .h = M_H, .w = API_SVG_WIDTH - M_X0 - 200};
    api_axis_nice(&p.x, 0, fmax_ > 0 ? fmax_ : 1, 8);
    api_axis_nice(&p.y, 0, 1.15 * amax * fac, 6);
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, unit_name);
    api_svg_axes(&s, &p, "frequency (Hz)", yt);
    api_legend lg;
    api_legend_init(&lg);
    size_t i = 0;
    core_code rc;
    cJSON_ArrayForEach(e, sp)
    {
        size_t n = 0;
        double *a = nums(e, "amp", &n, err);
        double *f = core_malloc((n ? n : 1) * sizeof *f);
        if (!a || !f) {
            core_free(a);
            core_free(f);
            api_svg_fini(&s);
            return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
        }
        for (size_t k = 0; k < n; k++)
            f[k] = (double)k * df;
        scale(a, n, fac);
        api_style st = {api_color(API_FAMILY_SERIES, i), 1.4, NULL, NULL, 0};
        const char *nm = api_json_str(e, "name");
        api_svg_clip_begin(&s, &p, "spectrum", "data-channel", nm ? nm : "");
        api_svg_polyline(&s, &p, n, f, a, &st, 0);
        api_svg_group_end(&s);
        api_legend_add(&lg, nm ? nm : "channel", &st, API_MARKER_NONE, NULL);
        core_free(a);
        core_free(f);
        i++;
    }
    rc = spectrum_peaks(&s, &p, sp, df, fac, err);
    if (rc != CORE_OK) {
        api_svg_fini(&s);
        return rc;
    }
    double lw = api_legend_width(&lg, 150, 190);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, M_Y0, lw, M_H);
    return api_svg_end(&s, svg, err);
}

/* Polar panels of k(theta) and c(theta). */
static core_code plot_ident(const cJSON *res, const char *unit_name, char **svg, core_err *err)
{
    const cJSON *po = cJSON_GetObjectItemCaseSensitive(res, "polar");
    size_t na = 0, nk = 0, nc = 0;
    double *ang = nums(po, "angle_deg", &na, err), *k = nums(po, "k", &nk, err),
           *c = nums(po, "c", &nc, err);
    core_code rc = CORE_OK;
    double *px = core_malloc((na + 1) * 2 * sizeof *px);
    if (!ang || !k || !c || !px || nk != na || nc != na || na == 0) {
        rc = px ? api_plot_bad_result(err, "polar data")
                : core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
        goto out;
    }
    char title[160];
    snprintf(title, sizeof title, "Bearing '%.60s': k = %.4g N/m, c = %.4g N s/m (medians)",
             api_json_str(res, "bearing") ? api_json_str(res, "bearing") : "",
             api_json_num(res, "k"), api_json_num(res, "c"));
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, unit_name);
    for (int q = 0; q < 2; q++) {
        double *v = q ? c : k, vmax = 0, med = api_json_num(res, q ? "c" : "k");
        for (size_t i = 0; i < na; i++)
            if (isfinite(v[i]))
                vmax = fmax(vmax, v[i]);
        if (!(vmax > 0))
            vmax = 1;
        double fac = 1;
        const char *pre = "";
        api_si_prefix(vmax, &fac, &pre);
        api_panel p = {.x0 = 60 + q * 390.0, .y0 = M_Y0 + 10, .w = 330, .h = 330};
        api_axis_nice(&p.x, -1.1 * vmax * fac, 1.1 * vmax * fac, 5);
        p.y = p.x;
        char xt[64];
        snprintf(xt, sizeof xt, q ? "c (%sN s/m)" : "k (%sN/m)", pre);
        api_svg_axes(&s, &p, xt, NULL);
        double *x = px, *y = px + na + 1;
        for (size_t i = 0; i < na; i++) {
            double th = ang[i] * CORE_PI / 180.0;
            x[i] = v[i] * fac * cos(th);
            y[i] = v[i] * fac * sin(th);
        }
        x[na] = x[0];
        y[na] = y[0];
        api_style st = {api_color(API_FAMILY_SERIES, (size_t)q), 1.8, NULL, NULL, 0};
        api_style ms = {"#555555", 1.0, "4 3", NULL, 0};
        api_svg_clip_begin(&s, &p, q ? "damping" : "stiffness", NULL, NULL);
        api_svg_polyline(&s, &p, na + 1, x, y, &st, 0);
        if (isfinite(med)) {
            for (size_t i = 0; i <= na; i++) {
                double th = 2 * CORE_PI * (double)i / (double)na;
                x[i] = med * fac * cos(th);
                y[i] = med * fac * sin(th);
            }
            api_svg_polyline(&s, &p, na + 1, x, y, &ms, 0);
        }
        api_svg_group_end(&s);
    }
    rc = api_svg_end(&s, svg, err);
out:
    core_free(ang);
    core_free(k);
    core_free(c);
    core_free(px);
    return rc;
}

core_code api_plot_load_orbit(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_orbit(in->result, in->unit->name, 0, svg, err);
}

core_code api_plot_load_time(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_orbit(in->result, in->unit->name, 1, svg, err);
}

core_code api_plot_spectrum(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_spectrum(in->result, in->unit->name, svg, err);
}

core_code api_plot_identification(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_ident(in->result, in->unit->name, svg, err);
}

/* ---- tables ----------------------------------------------------------------------------- */

core_code api_csv_bearing_load(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *e;
    api_buf_puts(&b, "bearing,mean_x_N,mean_y_N,std_x_N,std_y_N,mean_magnitude_N,"
                     "mean_direction_deg\r\n");
    cJSON_ArrayForEach(e, api_json_arr(res, "bearings"))
    {
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(e, "mean");
        const cJSON *s = cJSON_GetObjectItemCaseSensitive(e, "std");
        api_buf_csv(&b, api_json_str(e, "name"));
        api_csv_cell(&b, api_json_num(m, "x"));
        api_csv_cell(&b, api_json_num(m, "y"));
        api_csv_cell(&b, api_json_num(s, "x"));
        api_csv_cell(&b, api_json_num(s, "y"));
        api_csv_cell(&b, api_json_num(e, "mean_magnitude"));
        api_csv_cell(&b, api_json_num(e, "mean_direction_deg"));
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

core_code api_csv_spectrum(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *e;
    const cJSON *sp = api_json_arr(res, "spectra");
    double df = api_json_num(res, "df_hz");
    size_t n = 0, n_sp = (size_t)cJSON_GetArraySize(sp), j = 0;
    /* one cursor per spectrum: linear in the table's size (plot_int.h) */
    const cJSON **cur = core_malloc((n_sp ? n_sp : 1) * sizeof *cur);
    if (!cur) {
        api_buf_fini(&b);
        return core_err_set(err, CORE_E_NOMEM, "csv", "out of memory");
    }
    api_buf_puts(&b, "freq_hz");
    cJSON_ArrayForEach(e, sp)
    {
        api_buf_puts(&b, ",");
        api_buf_csv(&b, api_json_str(e, "name"));
        size_t m = (size_t)cJSON_GetArraySize(api_json_arr(e, "amp"));
        n = m > n ? m : n;
        cur[j++] = api_json_first(api_json_arr(e, "amp"));
    }
    api_buf_puts(&b, "\r\n");
    for (size_t i = 0; i < n && b.code == CORE_OK; i++) {
        api_buf_exact(&b, (double)i * df);
        for (size_t k = 0; k < n_sp; k++)
            api_csv_cell(&b, api_csv_next(&cur[k]));
        api_buf_puts(&b, "\r\n");
    }
    core_free(cur);
    return api_buf_take(&b, csv, "csv", err);
}

core_code api_csv_shaft_loads(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    static const char *const q[] = {"axial_force",      "torque",         "bending_moment_x",
                                    "bending_moment_y", "bending_stress", "power"};
    api_buf_puts(&b, "quantity,mean,std,min,max\r\n");
    for (size_t i = 0; i < 6; i++) {
        const cJSON *o = cJSON_GetObjectItemCaseSensitive(res, q[i]);
        if (!o)
            continue;
        api_buf_puts(&b, q[i]);
        api_csv_cell(&b, api_json_num(o, "mean"));
        api_csv_cell(&b, api_json_num(o, "std"));
        api_csv_cell(&b, api_json_num(o, "min"));
        api_csv_cell(&b, api_json_num(o, "max"));
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

core_code api_csv_identification(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *po = cJSON_GetObjectItemCaseSensitive(res, "polar");
    const cJSON *a = api_json_arr(po, "angle_deg"), *k = api_json_arr(po, "k"),
                *c = api_json_arr(po, "c"), *n = api_json_arr(po, "count");
    api_buf_puts(&b, "angle_deg,k_N_per_m,c_N_s_per_m,count\r\n");
    int m = a ? cJSON_GetArraySize(a) : 0;
    const cJSON *ca = api_json_first(a), *ck = api_json_first(k), *cc = api_json_first(c),
                *cn = api_json_first(n);
    for (int i = 0; i < m && b.code == CORE_OK; i++) {
        double va = api_csv_next(&ca);
        api_buf_exact(&b, isfinite(va) ? va : 0);
        api_csv_cell(&b, api_csv_next(&ck));
        api_csv_cell(&b, api_csv_next(&cc));
        api_csv_cell(&b, api_csv_next(&cn));
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

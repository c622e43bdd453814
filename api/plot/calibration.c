/* api/plot/calibration.c — plots and tables of model_comparison, calibrate and pull_separation
 * (api/analysis/calibration/calib_int.h): "model-comparison" (measured and model static load
 * magnitude and 1x major semi-axis per bearing) and "pull-separation" (paper A Fig 5: the load
 * quantity against excitation^2 with the regression line q = a + b E^2). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/buf.h"
#include "api/limits.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/mem.h"

static double get(const cJSON *o, const char *a, const char *b)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, a);
    if (b)
        x = cJSON_GetObjectItemCaseSensitive(x, b);
    return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

static double get3(const cJSON *o, const char *a, const char *b, const char *c)
{
    return get(cJSON_GetObjectItemCaseSensitive(o, a), b, c);
}

static core_code plot_comparison(const cJSON *res, const char *unit_name, char **svg, core_err *err)
{
    const cJSON *bs = cJSON_GetObjectItemCaseSensitive(res, "bearings"), *b;
    size_t nb = (size_t)cJSON_GetArraySize(bs);
    if (!cJSON_IsArray(bs) || nb == 0 || nb > API_MAX_BEARINGS)
        return core_err_set(err, CORE_E_INVALID, "result", "the result has no bearings");
    double lo = 0, hi = 0, f;
    const char *pre;
    cJSON_ArrayForEach(b, bs)
    {
        double v[4] = {get(b, "measured", "magnitude"), get(b, "model", "magnitude"),
                       get3(b, "measured", "1x", "major"), get3(b, "model", "1x", "major")};
        for (int i = 0; i < 4; i++)
            if (isfinite(v[i]))
                hi = fmax(hi, v[i]);
    }
    api_si_prefix(hi > 0 ? hi : 1, &f, &pre);
    char title[160], ytitle[64];
    snprintf(title, sizeof title, "Bearing loads: model and measurement%s%.80s",
             unit_name && *unit_name ? " \xe2\x80\x94 " : "", unit_name ? unit_name : "");
    snprintf(ytitle, sizeof ytitle, "load (%sN)", pre);
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, "model_comparison");
    api_panel p;
    memset(&p, 0, sizeof p);
    p.x0 = 80;
    p.y0 = 70;
    p.w = 520;
    p.h = 360;
    p.x.lo = 0;
    p.x.hi = 2.0 * (double)nb;
    p.x.step = 1;
    p.x.no_labels = 1; /* categories, labelled below: "static", "1x" and the bearing */
    api_axis_nice(&p.y, lo, hi * f * 1.1, 6);
    api_svg_axes(&s, &p, NULL, ytitle);
    api_svg_clip_begin(&s, &p, "loads", NULL, NULL);
    size_t i = 0;
    cJSON_ArrayForEach(b, bs)
    {
        double xs = 2.0 * (double)i + 0.5, xd = xs + 1;
        api_svg_marker(&s, &p, xs - 0.12, get(b, "measured", "magnitude") * f, API_MARKER_CIRCLE, 9,
                       api_color(API_FAMILY_SERIES, 0), api_color(API_FAMILY_SERIES, 0));
        api_svg_marker(&s, &p, xs + 0.12, get(b, "model", "magnitude") * f, API_MARKER_SQUARE, 9,
                       api_color(API_FAMILY_SERIES, 1), NULL);
        api_svg_marker(&s, &p, xd - 0.12, get3(b, "measured", "1x", "major") * f, API_MARKER_CIRCLE,
                       9, api_color(API_FAMILY_SERIES, 0), api_color(API_FAMILY_SERIES, 0));
        api_svg_marker(&s, &p, xd + 0.12, get3(b, "model", "1x", "major") * f, API_MARKER_SQUARE, 9,
                       api_color(API_FAMILY_SERIES, 1), NULL);
        i++;
    }
    api_svg_group_end(&s);
    i = 0;
    cJSON_ArrayForEach(b, bs)
    {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(b, "name");
        double cw = p.w / (2.0 * (double)nb); /* px per category */
        char lab[96];
        for (int k = 0; k < 2; k++) {
            snprintf(lab, sizeof lab, "%s", k ? "1\xC3\x97" : "static");
            api_svg_fit_text(lab, 11, cw - 6);
            api_svg_text_px(&s, api_panel_px(&p, 2.0 * (double)i + 0.5 + k), p.y0 + p.h + 18, 11,
                            API_ANCHOR_MIDDLE, "#333", 0, 0, lab);
        }
        /* the bearing's name centred under its pair, shortened to the pair's width */
        snprintf(lab, sizeof lab, "%.90s", cJSON_IsString(nm) ? nm->valuestring : "?");
        api_svg_fit_text(lab, 12, 2 * cw - 10);
        api_svg_text_px(&s, api_panel_px(&p, 2.0 * (double)i + 1), p.y0 + p.h + 36, 12,
                        API_ANCHOR_MIDDLE, "#222", 1, 0, lab);
        i++;
    }
    api_legend lg;
    api_legend_init(&lg);
    api_legend_add(&lg, "measured", NULL, API_MARKER_CIRCLE, api_color(API_FAMILY_SERIES, 0));
    api_legend_add(&lg, "model", NULL, API_MARKER_SQUARE, NULL);
    api_svg_legend(&s, &lg, p.x0 + p.w + 15, p.y0, api_legend_width(&lg, 90, 180), 200);
    return api_svg_end(&s, svg, err);
}

static core_code plot_pull(const cJSON *res, const char *unit_name, char **svg, core_err *err)
{
    const cJSON *bs = cJSON_GetObjectItemCaseSensitive(res, "bearings"), *b, *pt;
    if (!cJSON_IsArray(bs) || cJSON_GetArraySize(bs) == 0)
        return core_err_set(err, CORE_E_INVALID, "result", "the result has no bearings");
    double xhi = 0, yhi = 0, f;
    const char *pre;
    cJSON_ArrayForEach(b, bs)
    {
        cJSON_ArrayForEach(pt, cJSON_GetObjectItemCaseSensitive(b, "points"))
        {
            double e = get(pt, "excitation", NULL), v = get(pt, "value", NULL);
            if (isfinite(e))
                xhi = fmax(xhi, e * e);
            if (isfinite(v))
                yhi = fmax(yhi, v);
        }
    }
    api_si_prefix(yhi > 0 ? yhi : 1, &f, &pre);
    const cJSON *q = cJSON_GetObjectItemCaseSensitive(res, "quantity");
    int is1x = cJSON_IsString(q) && strcmp(q->valuestring, "1x") == 0;
    char title[160], ytitle[80];
    snprintf(title, sizeof title, "Pull separation%s%.80s",
             unit_name && *unit_name ? " \xe2\x80\x94 " : "", unit_name ? unit_name : "");
    snprintf(ytitle, sizeof ytitle, "%s (%sN)", is1x ? "1x load amplitude" : "static load", pre);
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title,
                  "q = a + b E\xc2\xb2: a mechanical, b E\xc2\xb2 magnetic");
    api_panel p;
    memset(&p, 0, sizeof p);
    p.x0 = 80;
    p.y0 = 70;
    p.w = 520;
    p.h = 360;
    api_axis_nice(&p.x, 0, xhi > 0 ? xhi : 1, 6);
    api_axis_nice(&p.y, 0, yhi * f * 1.1, 6);
    api_svg_axes(&s, &p, "excitation\xc2\xb2 (fraction of rated, squared)", ytitle);
    api_legend lg;
    api_legend_init(&lg);
    size_t i = 0;
    cJSON_ArrayForEach(b, bs)
    {
        const char *col = api_color(API_FAMILY_SERIES, i);
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(b, "name");
        api_svg_clip_begin(&s, &p, "bearing", "data-bearing",
                           cJSON_IsString(nm) ? nm->valuestring : "");
        cJSON_ArrayForEach(pt, cJSON_GetObjectItemCaseSensitive(b, "points"))
        {
            double e = get(pt, "excitation", NULL);
            api_svg_marker(&s, &p, e * e, get(pt, "value", NULL) * f, API_MARKER_CIRCLE, 8, col,
                           col);
        }
        double a = get(b, "mechanical", NULL), sl = get(b, "magnetic_coefficient", NULL);
        api_style st = {col, 1.5, NULL, NULL, 0};
        api_svg_line(&s, &p, 0, a * f, p.x.hi, (a + sl * p.x.hi) * f, &st);
        api_style mech = {col, 1, "6 4", NULL, 0};
        api_svg_line(&s, &p, 0, a * f, p.x.hi, a * f, &mech);
        api_svg_group_end(&s);
        api_legend_add(&lg, cJSON_IsString(nm) ? nm->valuestring : "?", &st, API_MARKER_CIRCLE,
                       col);
        i++;
    }
    api_style mech = {"#555", 1, "6 4", NULL, 0};
    api_legend_add(&lg, "mechanical part", &mech, API_MARKER_NONE, NULL);
    api_svg_legend(&s, &lg, p.x0 + p.w + 15, p.y0, api_legend_width(&lg, 90, 180), 300);
    return api_svg_end(&s, svg, err);
}

core_code api_plot_model_comparison(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_comparison(in->result, in->unit->name, svg, err);
}

core_code api_plot_pull_separation(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_pull(in->result, in->unit->name, svg, err);
}

core_code api_csv_pull_separation(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *bs = cJSON_GetObjectItemCaseSensitive(res, "bearings"), *o, *pt;
    api_buf_puts(&b, "bearing,excitation,value_N,magnetic_N,mechanical_N\n");
    cJSON_ArrayForEach(o, bs)
    {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(o, "name");
        cJSON_ArrayForEach(pt, cJSON_GetObjectItemCaseSensitive(o, "points"))
        {
            api_buf_csv(&b, cJSON_IsString(nm) ? nm->valuestring : "");
            api_csv_cell(&b, get(pt, "excitation", NULL));
            api_csv_cell(&b, get(pt, "value", NULL));
            api_csv_cell(&b, get(pt, "magnetic", NULL));
            api_csv_cell(&b, get(o, "mechanical", NULL));
            api_buf_puts(&b, "\n");
        }
    }
    return api_buf_take(&b, csv, "csv", err);
}

core_code api_csv_model_comparison(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *bs = cJSON_GetObjectItemCaseSensitive(res, "bearings"), *o;
    api_buf_puts(&b, "bearing,source,static_x_N,static_y_N,x1_amp_N,x1_phase_deg,y1_amp_N,"
                     "y1_phase_deg\n");
    cJSON_ArrayForEach(o, bs)
    {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(o, "name");
        for (int k = 0; k < 2; k++) {
            const char *src = k ? "model" : "measured";
            api_buf_csv(&b, cJSON_IsString(nm) ? nm->valuestring : "");
            api_buf_puts(&b, ",");
            api_buf_puts(&b, src);
            api_csv_cell(&b, get3(o, src, "static", "x"));
            api_csv_cell(&b, get3(o, src, "static", "y"));
            const cJSON *d =
                cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(o, src), "1x");
            api_csv_cell(&b, get(cJSON_GetObjectItemCaseSensitive(d, "x"), "amp", NULL));
            api_csv_cell(&b, get(cJSON_GetObjectItemCaseSensitive(d, "x"), "phase_deg", NULL));
            api_csv_cell(&b, get(cJSON_GetObjectItemCaseSensitive(d, "y"), "amp", NULL));
            api_csv_cell(&b, get(cJSON_GetObjectItemCaseSensitive(d, "y"), "phase_deg", NULL));
            api_buf_puts(&b, "\n");
        }
    }
    return api_buf_take(&b, csv, "csv", err);
}

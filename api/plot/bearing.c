/* api/plot/bearing.c — plots and table of a bearing_coefficients result (api/job_bearing.c):
 *   "bearing-coefficients": kxx, kxy, kyx, kyy (top panel) and cxx, cxy, cyx, cyy (bottom)
 *   against speed for one bearing (?mode=N picks the N-th bearing of the result, default the
 *   first), as T Fig 4 (b, c);
 *   "pressure": the film pressure of the result's "pressure" member (one bearing at one
 *   speed) as coloured cells over angle (deg, from +x towards +y) and axial position. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/buf.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/mem.h"

/* Entry [r][c] of every 2x2 matrix of arr (n speeds) into out (NAN when missing). */
static void matrix_series(const cJSON *arr, size_t n, int r, int c, double *out)
{
    size_t i = 0;
    const cJSON *m;
    cJSON_ArrayForEach(m, arr)
    {
        if (i >= n)
            break;
        const cJSON *row = cJSON_GetArrayItem(m, r);
        const cJSON *v = row ? cJSON_GetArrayItem(row, c) : NULL;
        out[i++] = cJSON_IsNumber(v) ? v->valuedouble : NAN;
    }
    for (; i < n; i++)
        out[i] = NAN;
}

static void range_of(const double *v, size_t n, double *lo, double *hi)
{
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i])) {
            *lo = fmin(*lo, v[i]);
            *hi = fmax(*hi, v[i]);
        }
}

/* One panel of four matrix entries against speed. */
static void coef_panel(api_svg *s,
                       api_panel *p,
                       const double *speed,
                       size_t n,
                       double *ser, /* 4 n values, scaled in place */
                       const char *what,
                       const char *unit)
{
    double lo = INFINITY, hi = -INFINITY;
    range_of(ser, 4 * n, &lo, &hi);
    if (!(lo <= hi)) {
        lo = 0;
        hi = 1;
    }
    double fac = 1;
    const char *pre = "";
    api_si_prefix(fmax(fabs(lo), fabs(hi)) > 0 ? fmax(fabs(lo), fabs(hi)) : 1, &fac, &pre);
    for (size_t i = 0; i < 4 * n; i++)
        ser[i] *= fac;
    if (hi * fac - lo * fac < 1e-12)
        hi = lo + 1 / fac;
    double slo = INFINITY, shi = -INFINITY;
    range_of(speed, n, &slo, &shi);
    if (!(shi > slo))
        shi = slo + 1;
    api_axis_nice(&p->x, slo, shi, 8);
    api_axis_nice(&p->y, lo * fac, hi * fac, 5);
    char yt[64];
    snprintf(yt, sizeof yt, "%s (%s%s)", what, pre, unit);
    api_svg_axes(s, p, p->y0 > 200 ? "speed (rpm)" : NULL, yt);
    api_svg_clip_begin(s, p, "coefficients", "data-quantity", what);
    static const char *const dash[4] = {NULL, "6 3", "2 3", NULL};
    for (int k = 0; k < 4; k++) {
        api_style st = {api_color(API_FAMILY_SERIES, (size_t)k), k == 3 ? 2.4 : 1.8, dash[k], NULL,
                        0};
        api_svg_polyline(s, p, n, speed, ser + (size_t)k * n, &st, 0);
        for (size_t i = 0; i < n && n <= 40; i++)
            api_svg_marker(s, p, speed[i], ser[(size_t)k * n + i], API_MARKER_CIRCLE, 3.0,
                           st.stroke, "#ffffff");
    }
    api_svg_group_end(s);
}

static core_code plot_coefficients(const cJSON *res, size_t which, char **svg, core_err *err)
{
    const cJSON *brgs = api_json_arr(res, "bearings");
    size_t nb = brgs ? (size_t)cJSON_GetArraySize(brgs) : 0;
    if (nb == 0)
        return api_plot_bad_result(err, "bearings array");
    size_t idx = which > 0 ? which - 1 : 0;
    if (idx >= nb)
        return core_err_set(err, CORE_E_INVALID, "mode", "the result has %zu bearings (got %zu)",
                            nb, which);
    const cJSON *b = cJSON_GetArrayItem(brgs, (int)idx);
    const cJSON *sp = api_json_arr(b, "speed_rpm");
    size_t n = sp ? (size_t)cJSON_GetArraySize(sp) : 0;
    if (n == 0)
        return api_plot_bad_result(err, "speed_rpm array");
    double *v = core_malloc(9 * n * sizeof *v);
    if (!v)
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    double *speed = v, *ks = v + n, *cs = v + 5 * n;
    size_t i = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, sp)
    {
        if (i < n)
            speed[i++] = cJSON_IsNumber(e) ? e->valuedouble : NAN;
    }
    static const int rc[4][2] = {{0, 0}, {0, 1}, {1, 0}, {1, 1}};
    for (int k = 0; k < 4; k++) {
        matrix_series(api_json_arr(b, "k"), n, rc[k][0], rc[k][1], ks + (size_t)k * n);
        matrix_series(api_json_arr(b, "c"), n, rc[k][0], rc[k][1], cs + (size_t)k * n);
    }
    const char *nm = api_json_str(b, "name");
    char title[160], sub[160];
    snprintf(title, sizeof title, "Bearing coefficients: %.80s", nm ? nm : "bearing");
    const cJSON *cl = api_json_arr(b, "clamped_speeds_rpm");
    size_t ncl = cl ? (size_t)cJSON_GetArraySize(cl) : 0;
    snprintf(sub, sizeof sub, "%s%s%s; %zu speed%s solved at min_speed_rpm %.4g",
             api_json_str(b, "type") ? api_json_str(b, "type") : "",
             api_json_str(b, "model") ? " " : "",
             api_json_str(b, "model") ? api_json_str(b, "model") : "", ncl, ncl == 1 ? "" : "s",
             api_json_num(b, "min_speed_rpm"));

    api_legend lg;
    api_legend_init(&lg);
    static const char *const lab[4] = {"xx", "xy", "yx", "yy"};
    static const char *const dash[4] = {NULL, "6 3", "2 3", NULL};
    for (int k = 0; k < 4; k++) {
        api_style st = {api_color(API_FAMILY_SERIES, (size_t)k), k == 3 ? 2.4 : 1.8, dash[k], NULL,
                        0};
        api_legend_add(&lg, lab[k], &st, API_MARKER_NONE, NULL);
    }
    double lw = api_legend_width(&lg, 70, 120);
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_panel top = {.x0 = 90, .y0 = 58, .h = 165};
    top.w = API_SVG_WIDTH - top.x0 - 16 - lw - 6;
    api_panel bot = top;
    bot.y0 = 268; /* room for the top panel's tick labels */
    coef_panel(&s, &top, speed, n, ks, "stiffness k", "N/m");
    coef_panel(&s, &bot, speed, n, cs, "damping c", "N s/m");
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, 58, lw, 165);
    core_free(v);
    return api_svg_end(&s, svg, err);
}

/* White -> blue -> red for t in [0, 1]. */
static void heat(double t, char *out, size_t n)
{
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double r, g, b;
    if (t < 0.5) {
        double u = t / 0.5;
        r = 255 * (1 - u) + 40 * u;
        g = 255 * (1 - u) + 90 * u;
        b = 255 * (1 - u) + 200 * u;
    } else {
        double u = (t - 0.5) / 0.5;
        r = 40 * (1 - u) + 200 * u;
        g = 90 * (1 - u) + 30 * u;
        b = 200 * (1 - u) + 30 * u;
    }
    snprintf(out, n, "#%02x%02x%02x", (unsigned)lround(r), (unsigned)lround(g),
             (unsigned)lround(b));
}

static core_code plot_pressure(const cJSON *res, char **svg, core_err *err)
{
    const cJSON *pr = cJSON_GetObjectItemCaseSensitive(res, "pressure");
    const cJSON *films = api_json_arr(pr, "films");
    double L = api_json_num(pr, "length");
    if (!films || cJSON_GetArraySize(films) == 0 || !(L > 0))
        return api_plot_bad_result(err, "pressure field");
    double pmax = 0, tlo = INFINITY, thi = -INFINITY;
    const cJSON *f;
    cJSON_ArrayForEach(f, films)
    {
        double t0 = api_json_num(f, "theta0_deg"), arc = api_json_num(f, "arc_deg");
        if (!isfinite(t0) || !isfinite(arc))
            return api_plot_bad_result(err, "pressure film");
        tlo = fmin(tlo, t0);
        thi = fmax(thi, t0 + arc);
        const cJSON *row, *v;
        for (row = api_json_arr(f, "p") ? api_json_arr(f, "p")->child : NULL; row; row = row->next)
            for (v = row->child; v; v = v->next)
                if (cJSON_IsNumber(v))
                    pmax = fmax(pmax, v->valuedouble);
    }
    if (!(pmax > 0))
        pmax = 1;
    double fac = 1;
    const char *pre = "";
    api_si_prefix(pmax, &fac, &pre);
    char title[160], sub[128], xt[64];
    const char *nm = api_json_str(pr, "bearing");
    snprintf(title, sizeof title, "Film pressure: %.80s at %.4g rpm", nm ? nm : "bearing",
             api_json_num(pr, "speed_rpm"));
    snprintf(sub, sizeof sub, "peak %.4g %sPa; white 0, blue half, red the peak", pmax * fac, pre);
    snprintf(xt, sizeof xt, "angle from +x towards +y (deg)");
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_panel p = {.x0 = 90, .y0 = 70, .w = API_SVG_WIDTH - 90 - 30, .h = 360};
    api_axis_nice(&p.x, tlo, thi, 9);
    api_axis_nice(&p.y, -0.5 * L, 0.5 * L, 5);
    api_svg_axes(&s, &p, xt, "axial position z (m)");
    api_svg_clip_begin(&s, &p, "pressure", NULL, NULL);
    cJSON_ArrayForEach(f, films)
    {
        double t0 = api_json_num(f, "theta0_deg"), arc = api_json_num(f, "arc_deg");
        const cJSON *rows = api_json_arr(f, "p");
        size_t nz = rows ? (size_t)cJSON_GetArraySize(rows) : 0;
        if (nz < 2)
            continue;
        /* at most ~90 x 20 cells per film: the SVG stays small on fine meshes */
        size_t j = 0;
        const cJSON *row;
        cJSON_ArrayForEach(row, rows)
        {
            size_t nt = (size_t)cJSON_GetArraySize(row);
            if (nt < 2 || j + 1 >= nz) {
                j++;
                continue;
            }
            size_t st = nt / 90 + 1, sz = nz / 20 + 1;
            if (j % sz != 0) {
                j++;
                continue;
            }
            size_t j1 = j + sz < nz ? j + sz : nz - 1;
            double y0 = api_panel_py(&p, -0.5 * L + L * (double)j / (double)(nz - 1));
            double y1 = api_panel_py(&p, -0.5 * L + L * (double)j1 / (double)(nz - 1));
            for (size_t i = 0; i + 1 < nt; i += st) {
                size_t i1 = i + st < nt ? i + st : nt - 1;
                /* the cell's colour: the mean of its four corner nodes */
                const cJSON *nxt = cJSON_GetArrayItem(rows, (int)j1);
                double val = 0;
                const cJSON *corner[4] = {
                    cJSON_GetArrayItem(row, (int)i), cJSON_GetArrayItem(row, (int)i1),
                    cJSON_GetArrayItem(nxt, (int)i), cJSON_GetArrayItem(nxt, (int)i1)};
                for (int q = 0; q < 4; q++)
                    val += cJSON_IsNumber(corner[q]) ? 0.25 * corner[q]->valuedouble : 0;
                double x0 = api_panel_px(&p, t0 + arc * (double)i / (double)(nt - 1));
                double x1 = api_panel_px(&p, t0 + arc * (double)i1 / (double)(nt - 1));
                char col[8];
                heat(val / pmax, col, sizeof col);
                api_style cs = {NULL, 0, NULL, col, 0};
                api_svg_rect_px(&s, fmin(x0, x1), fmin(y0, y1), fabs(x1 - x0) + 0.3,
                                fabs(y1 - y0) + 0.3, &cs);
            }
            j++;
        }
    }
    api_svg_group_end(&s);
    return api_svg_end(&s, svg, err);
}

core_code api_plot_bearing_coefficients(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_coefficients(in->result, in->opts->mode, svg, err);
}

core_code api_plot_bearing_pressure(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_pressure(in->result, svg, err);
}

core_code api_csv_bearing(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *brgs = api_json_arr(res, "bearings");
    if (!brgs)
        return api_plot_bad_result(err, "bearings array");
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "bearing,speed_rpm,eccentricity_ratio,attitude_deg,min_film_thickness,"
                     "max_pressure,power_loss,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy,mxx,mxy,myx,myy\r\n");
    const cJSON *e;
    cJSON_ArrayForEach(e, brgs)
    {
        const cJSON *sp = api_json_arr(e, "speed_rpm");
        size_t n = sp ? (size_t)cJSON_GetArraySize(sp) : 0;
        static const char *const cols[] = {"eccentricity_ratio", "attitude_deg",
                                           "min_film_thickness", "max_pressure", "power_loss"};
        /* cursors per column (plot_int.h): linear in the table's size */
        const cJSON *cs = api_json_first(sp), *cc[5], *cm[3];
        for (size_t c = 0; c < 5; c++)
            cc[c] = api_json_first(api_json_arr(e, cols[c]));
        static const char *const mats[] = {"k", "c", "m"};
        for (size_t m = 0; m < 3; m++)
            cm[m] = api_json_first(api_json_arr(e, mats[m]));
        for (size_t i = 0; i < n && b.code == CORE_OK; i++) {
            const char *nm = api_json_str(e, "name");
            api_buf_csv(&b, nm ? nm : "");
            api_csv_cell(&b, api_csv_next(&cs));
            for (size_t c = 0; c < 5; c++)
                api_csv_cell(&b, api_csv_next(&cc[c]));
            for (size_t m = 0; m < 3; m++) {
                const cJSON *mat = cm[m];
                if (cm[m])
                    cm[m] = cm[m]->next;
                for (int r = 0; r < 2; r++)
                    for (int c = 0; c < 2; c++) {
                        const cJSON *row = mat ? cJSON_GetArrayItem(mat, r) : NULL;
                        const cJSON *v = row ? cJSON_GetArrayItem(row, c) : NULL;
                        api_csv_cell(&b, cJSON_IsNumber(v) ? v->valuedouble : NAN);
                    }
            }
            api_buf_puts(&b, "\r\n");
        }
    }
    return api_buf_take(&b, csv, "csv", err);
}

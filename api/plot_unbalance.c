/* api/plot_unbalance.c — plots and CSV of an unbalance_response result (shape at the top
 * of api/result.c).
 *
 * "response": orbit major semi-axis against speed per reported point (top panel, linear),
 * and the phase of x against speed (bottom panel, -180..180 deg, a line is broken where the
 * phase wraps). "response-log": the same with a log amplitude axis. "bearing-forces": the
 * peak force each bearing carries over a revolution against speed. Amplitudes are shown
 * with an SI prefix (um, kN, ...) chosen from the data; the rated speed is marked when the
 * unit gives it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/buf.h"
#include "api/plot_int.h"
#include "api/svg.h"
#include "core/mem.h"

#define U_X0 80.0

/* Plot width when the legend needs lw px. */
static double plot_w(double lw)
{
    return API_SVG_WIDTH - U_X0 - 20 - lw - 6;
}

typedef struct series {
    const char *name;
    double *y; /* n_speeds */
} series;

static const api_style rated_style = {"#333333", 1.4, "10 3 2 3", NULL, 0};

static int rated_shown(const api_axis *x, double rpm)
{
    return rpm > 0 && rpm >= x->lo && rpm <= x->hi;
}

static void rated(api_svg *s, const api_panel *p, double rpm, int label)
{
    if (!rated_shown(&p->x, rpm))
        return;
    api_svg_group_begin(s, "rated-speed");
    double px = api_panel_px(p, rpm);
    api_svg_line_px(s, px, p->y0, px, p->y0 + p->h, rated_style.stroke, rated_style.width,
                    rated_style.dash);
    if (label) {
        char lab[48];
        snprintf(lab, sizeof lab, "rated %.4g rpm", rpm);
        api_svg_text_px(s, px - 4, p->y0 + 12, 10.5, API_ANCHOR_END, "#333333", 0, 0, lab);
        api_svg_reserve(s, px - 6 - api_svg_text_width(lab, 10.5), p->y0 + 1, px, p->y0 + 16);
    }
    api_svg_group_end(s);
}

/* Polylines of y against x, broken where y jumps by more than half the period (a phase
 * wrap), so no vertical line crosses the panel. */
static void draw_wrapped(
    api_svg *s, const api_panel *p, size_t n, const double *x, const double *y, const api_style *st)
{
    size_t i = 0;
    while (i < n) {
        size_t j = i + 1;
        while (j < n && !(isfinite(y[j]) && isfinite(y[j - 1]) && fabs(y[j] - y[j - 1]) > 180))
            j++;
        api_svg_polyline(s, p, j - i, x + i, y + i, st, 0);
        i = j;
    }
}

/* Speeds and the per-series arrays of one member path (e.g. "major" or "x"/"phase_deg")
 * of every entry of `list`. Returns the number of series (<= max) or 0 with err set. */
static size_t read_series(const cJSON *list,
                          const char *key,
                          const char *sub_key,
                          size_t ns,
                          series *out,
                          size_t max,
                          core_err *err)
{
    size_t n = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, list)
    {
        if (n >= max)
            break;
        const cJSON *a = sub_key ? api_json_arr(cJSON_GetObjectItemCaseSensitive(e, key), sub_key)
                                 : api_json_arr(e, key);
        out[n].name = api_json_str(e, "name");
        out[n].y = api_json_numbers(a, ns, err);
        if (!out[n].y) {
            for (size_t k = 0; k < n; k++)
                core_free(out[k].y);
            return (size_t)-1;
        }
        n++;
    }
    return n;
}

static void free_series(series *sr, size_t n)
{
    for (size_t k = 0; k < n; k++)
        core_free(sr[k].y);
}

/* Scale every series by a prefix factor chosen from their largest magnitude. */
static const char *scale_series(series *sr, size_t n, size_t ns, double *lo, double *hi)
{
    double m = 0;
    *lo = INFINITY;
    *hi = 0;
    for (size_t k = 0; k < n; k++)
        for (size_t i = 0; i < ns; i++)
            if (isfinite(sr[k].y[i]))
                m = fmax(m, fabs(sr[k].y[i]));
    double f;
    const char *prefix;
    api_si_prefix(m, &f, &prefix);
    for (size_t k = 0; k < n; k++) {
        for (size_t i = 0; i < ns; i++) {
            sr[k].y[i] *= f;
            if (isfinite(sr[k].y[i])) {
                *hi = fmax(*hi, sr[k].y[i]);
                if (sr[k].y[i] > 0)
                    *lo = fmin(*lo, sr[k].y[i]);
            }
        }
    }
    return prefix;
}

#define U_MAX_SERIES 64

core_code api_plot_response(const api_plot_in *in, int log_y, char **svg, core_err *err)
{
    const cJSON *speeds = api_json_arr(in->result, "speed_rpm");
    const cJSON *points = api_json_arr(in->result, "points");
    if (!speeds || !points)
        return api_plot_bad_result(err, "speed_rpm and points arrays");
    size_t ns = (size_t)cJSON_GetArraySize(speeds);
    double *x = api_json_numbers(speeds, ns, err);
    if (!x)
        return CORE_E_NOMEM;
    series amp[U_MAX_SERIES], ph[U_MAX_SERIES];
    size_t na = read_series(points, "major", NULL, ns, amp, U_MAX_SERIES, err);
    if (na == (size_t)-1) {
        core_free(x);
        return CORE_E_NOMEM;
    }
    size_t np = read_series(points, "x", "phase_deg", ns, ph, U_MAX_SERIES, err);
    if (np == (size_t)-1) {
        free_series(amp, na);
        core_free(x);
        return CORE_E_NOMEM;
    }
    double xlo = INFINITY, xhi = -INFINITY;
    for (size_t i = 0; i < ns; i++)
        if (isfinite(x[i])) {
            xlo = fmin(xlo, x[i]);
            xhi = fmax(xhi, x[i]);
        }
    double ylo, yhi;
    const char *prefix = scale_series(amp, na, ns, &ylo, &yhi);

    api_legend lg;
    api_legend_init(&lg);
    for (size_t k = 0; k < na; k++)
        api_legend_add(&lg, amp[k].name ? amp[k].name : "point",
                       &(api_style){api_color(API_FAMILY_SERIES, k), 2, NULL, NULL, 0},
                       API_MARKER_NONE, NULL);
    api_panel top = {.x0 = U_X0, .y0 = 58, .h = 232};
    api_panel bot = {.x0 = U_X0, .y0 = 334, .h = 114};
    api_axis_nice(&top.x, isfinite(xlo) ? xlo : 0, isfinite(xhi) ? xhi : 1, 8);
    if (rated_shown(&top.x, in->unit->rated_rpm))
        api_legend_add(&lg, "rated speed", &rated_style, API_MARKER_NONE, NULL);
    double lw = api_legend_width(&lg, 110, 220);
    top.w = bot.w = plot_w(lw);
    bot.x = top.x;
    if (log_y)
        api_axis_log(&top.y, isfinite(ylo) ? ylo : 1, yhi > 0 ? yhi : 10);
    else
        api_axis_nice(&top.y, 0, yhi > 0 ? yhi * 1.04 : 1, 6);
    bot.y = (api_axis){-180, 180, 90, 0, 0};

    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, "Unbalance response", in->unit->name);
    char ytitle[64];
    snprintf(ytitle, sizeof ytitle, "orbit major semi-axis (%sm)", prefix);
    api_svg_axes(&s, &top, NULL, ytitle);
    api_svg_axes(&s, &bot, "rotational speed (rpm)", "phase of x (deg)");
    for (size_t k = 0; k < na; k++) {
        const char *c = api_color(API_FAMILY_SERIES, k);
        api_style st = {c, 2, NULL, NULL, 0};
        char idx[24];
        snprintf(idx, sizeof idx, "%zu", k);
        api_svg_clip_begin(&s, &top, "point", "point", idx);
        api_svg_polyline(&s, &top, ns, x, amp[k].y, &st, 0);
        api_svg_group_end(&s);
        if (k < np) {
            api_svg_clip_begin(&s, &bot, "phase", "point", idx);
            draw_wrapped(&s, &bot, ns, x, ph[k].y, &(api_style){c, 1.5, NULL, NULL, 0});
            api_svg_group_end(&s);
        }
    }
    rated(&s, &top, in->unit->rated_rpm, 1);
    rated(&s, &bot, in->unit->rated_rpm, 0);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, top.y0, lw, 390);
    free_series(amp, na);
    free_series(ph, np);
    core_free(x);
    return api_svg_end(&s, svg, err);
}

core_code api_plot_bearing_forces(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *speeds = api_json_arr(in->result, "speed_rpm");
    const cJSON *bearings = api_json_arr(in->result, "bearings");
    if (!speeds || !bearings)
        return api_plot_bad_result(err, "speed_rpm and bearings arrays");
    size_t ns = (size_t)cJSON_GetArraySize(speeds);
    double *x = api_json_numbers(speeds, ns, err);
    if (!x)
        return CORE_E_NOMEM;
    series f[U_MAX_SERIES];
    size_t nf = read_series(bearings, "max", NULL, ns, f, U_MAX_SERIES, err);
    if (nf == (size_t)-1) {
        core_free(x);
        return CORE_E_NOMEM;
    }
    double xlo = INFINITY, xhi = -INFINITY;
    for (size_t i = 0; i < ns; i++)
        if (isfinite(x[i])) {
            xlo = fmin(xlo, x[i]);
            xhi = fmax(xhi, x[i]);
        }
    double ylo, yhi;
    const char *prefix = scale_series(f, nf, ns, &ylo, &yhi);
    api_legend lg;
    api_legend_init(&lg);
    for (size_t k = 0; k < nf; k++)
        api_legend_add(&lg, f[k].name ? f[k].name : "bearing",
                       &(api_style){api_color(API_FAMILY_SERIES, k), 2, NULL, NULL, 0},
                       API_MARKER_NONE, NULL);
    api_panel p = {.x0 = U_X0, .y0 = 58, .h = 382};
    api_axis_nice(&p.x, isfinite(xlo) ? xlo : 0, isfinite(xhi) ? xhi : 1, 8);
    if (rated_shown(&p.x, in->unit->rated_rpm))
        api_legend_add(&lg, "rated speed", &rated_style, API_MARKER_NONE, NULL);
    double lw = api_legend_width(&lg, 110, 220);
    p.w = plot_w(lw);
    api_axis_nice(&p.y, 0, yhi > 0 ? yhi * 1.04 : 1, 7);

    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, "Bearing forces from unbalance",
                  in->unit->name);
    char ytitle[80];
    snprintf(ytitle, sizeof ytitle, "peak bearing force over a revolution (%sN)", prefix);
    api_svg_axes(&s, &p, "rotational speed (rpm)", ytitle);
    for (size_t k = 0; k < nf; k++) {
        api_style st = {api_color(API_FAMILY_SERIES, k), 2, NULL, NULL, 0};
        char idx[24];
        snprintf(idx, sizeof idx, "%zu", k);
        api_svg_clip_begin(&s, &p, "bearing", "bearing", idx);
        api_svg_polyline(&s, &p, ns, x, f[k].y, &st, 0);
        api_svg_group_end(&s);
    }
    rated(&s, &p, in->unit->rated_rpm, 1);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, p.y0, lw, p.h);
    free_series(f, nf);
    core_free(x);
    return api_svg_end(&s, svg, err);
}

/* ---- CSV ------------------------------------------------------------------------------ */

typedef struct pcur {
    const cJSON *v[8]; /* x amp, x phase, y amp, y phase, major, minor, whirl */
    const cJSON *pt;
} pcur;

static const cJSON *first(const cJSON *obj, const char *key, const char *sub_key)
{
    const cJSON *a = sub_key ? api_json_arr(cJSON_GetObjectItemCaseSensitive(obj, key), sub_key)
                             : api_json_arr(obj, key);
    return a ? a->child : NULL;
}

core_code api_csv_unbalance(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *speeds = api_json_arr(res, "speed_rpm");
    const cJSON *points = api_json_arr(res, "points");
    if (!speeds || !points)
        return api_plot_bad_result(err, "speed_rpm and points arrays");
    size_t np = (size_t)cJSON_GetArraySize(points);
    pcur *cur = core_calloc(np ? np : 1, sizeof *cur);
    if (!cur)
        return core_err_set(err, CORE_E_NOMEM, "csv", "out of memory");
    size_t k = 0;
    const cJSON *p;
    cJSON_ArrayForEach(p, points)
    {
        pcur *c = &cur[k++];
        c->pt = p;
        c->v[0] = first(p, "x", "amplitude");
        c->v[1] = first(p, "x", "phase_deg");
        c->v[2] = first(p, "y", "amplitude");
        c->v[3] = first(p, "y", "phase_deg");
        c->v[4] = first(p, "major", NULL);
        c->v[5] = first(p, "minor", NULL);
        c->v[6] = first(p, "whirl", NULL);
    }
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "speed_rpm,point,node,z_m,x_amplitude_m,x_phase_deg,y_amplitude_m,"
                     "y_phase_deg,major_m,minor_m,whirl\r\n");
    const cJSON *sp;
    cJSON_ArrayForEach(sp, speeds)
    {
        for (size_t j = 0; j < np; j++) {
            pcur *c = &cur[j];
            if (cJSON_IsNumber(sp))
                api_buf_exact(&b, sp->valuedouble);
            api_buf_puts(&b, ",");
            api_buf_csv(&b, api_json_str(c->pt, "name"));
            double node = api_json_num(c->pt, "node"), z = api_json_num(c->pt, "z");
            api_buf_puts(&b, ",");
            if (isfinite(node))
                api_buf_exact(&b, node);
            api_buf_puts(&b, ",");
            if (isfinite(z))
                api_buf_exact(&b, z);
            for (int q = 0; q < 6; q++) {
                api_buf_puts(&b, ",");
                if (cJSON_IsNumber(c->v[q]))
                    api_buf_exact(&b, c->v[q]->valuedouble);
            }
            api_buf_puts(&b, ",");
            if (cJSON_IsString(c->v[6]))
                api_buf_csv(&b, c->v[6]->valuestring);
            api_buf_puts(&b, "\r\n");
            for (int q = 0; q < 7; q++)
                c->v[q] = c->v[q] ? c->v[q]->next : NULL;
        }
    }
    core_free(cur);
    return api_buf_take(&b, csv, "csv", err);
}

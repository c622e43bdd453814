/* api/plot/unbalance.c — plots and CSV of an unbalance_response result (shape at the top
 * of api/result.c).
 *
 * "response": orbit major semi-axis against speed per reported point (top panel, linear),
 * and the phase of x against speed (bottom panel, -180..180 deg, a line is broken where the
 * phase wraps). "response-log": the same with a log amplitude axis. "bearing-forces": the
 * peak force each bearing carries over a revolution against speed. Amplitudes are shown
 * with an SI prefix (um, kN, ...) chosen from the data; the rated speed is marked when the
 * unit gives it.
 *
 * Results of units with bearing supports (the "supports" member) also have
 * "support-response": each support's orbit major semi-axis (solid) and its x and y
 * amplitudes (thin dashed, dotted) against speed, one colour per support; and
 * "support-forces": the peak force each support puts on ground (solid) beside the peak force
 * its bearing carries (dashed, same colour; top panel), and their ratio (bottom panel), so
 * the bracket's amplification (> 1) or isolation (< 1) reads directly. A support has its
 * bearing's colour of "bearing-forces". Both refuse a result without supports. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/buf.h"
#include "api/limits.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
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

/* The one-panel layout of a quantity >= 0 against speed: x over [xlo, xhi] (rpm), y from 0
 * to a little above yhi, the rated-speed legend entry when the line is in range; the panel's
 * width leaves room for the legend, whose width is returned. */
static double single_panel(
    const api_plot_in *in, api_legend *lg, double xlo, double xhi, double yhi, api_panel *p)
{
    *p = (api_panel){.x0 = U_X0, .y0 = 58, .h = 382};
    api_axis_nice(&p->x, isfinite(xlo) ? xlo : 0, isfinite(xhi) ? xhi : 1, 8);
    if (rated_shown(&p->x, in->unit->rated_rpm))
        api_legend_add(lg, "rated speed", &rated_style, API_MARKER_NONE, NULL);
    double lw = api_legend_width(lg, 110, 220);
    p->w = plot_w(lw);
    api_axis_nice(&p->y, 0, yhi > 0 ? yhi * 1.04 : 1, 7);
    return lw;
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

/* The per-series arrays of one member path (e.g. "major" or "x"/"phase_deg") of every entry
 * of `list`, named by the entry's member name_key. Returns the number of series (<= max) or
 * (size_t)-1 with err set (out of memory). */
static size_t read_named_series(const cJSON *list,
                                const char *name_key,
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
        out[n].name = api_json_str(e, name_key);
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

static size_t read_series(const cJSON *list,
                          const char *key,
                          const char *sub_key,
                          size_t ns,
                          series *out,
                          size_t max,
                          core_err *err)
{
    return read_named_series(list, "name", key, sub_key, ns, out, max, err);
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

static core_code response(const api_plot_in *in, int log_y, char **svg, core_err *err)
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
    bot.y = (api_axis){-180, 180, 90, 0, 0, 0};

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

core_code api_plot_response(const api_plot_in *in, char **svg, core_err *err)
{
    return response(in, 0, svg, err);
}

core_code api_plot_response_log(const api_plot_in *in, char **svg, core_err *err)
{
    return response(in, 1, svg, err);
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
    api_panel p;
    double lw = single_panel(in, &lg, xlo, xhi, yhi, &p);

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

/* ---- bearing supports ----------------------------------------------------------------- */

#define U_MAX_SUPPORTS API_MAX_BEARINGS /* every bearing may sit on a support */

/* Line keys of the support plots: the colour says which support, the line kind what. The
 * secondary lines (x, y; the bearing's force) are drawn thin on top of the main one in a
 * darker shade of its colour, so they stay visible where they coincide with it (circular
 * orbits, stiff brackets). */
static const api_style key_main = {"#555555", 2.2, NULL, NULL, 0};
static const api_style key_x = {"#333333", 1.2, "6 3", NULL, 0};
static const api_style key_y = {"#333333", 1.2, "1.5 2.5", NULL, 0};
static const api_style key_bearing = {"#333333", 1.5, "7 4", NULL, 0};

int api_plot_has_supports(const cJSON *result)
{
    const cJSON *sup = api_json_arr(result, "supports");
    return sup && sup->child;
}

/* Speeds of the result and its supports list; CORE_E_INVALID when either is missing. */
static core_code support_input(
    const cJSON *res, const cJSON **speeds, const cJSON **supports, size_t *ns, core_err *err)
{
    *speeds = api_json_arr(res, "speed_rpm");
    if (!*speeds)
        return api_plot_bad_result(err, "speed_rpm array");
    if (!api_plot_has_supports(res))
        return core_err_set(err, CORE_E_INVALID, "result", "the result has no supports");
    *supports = api_json_arr(res, "supports");
    *ns = (size_t)cJSON_GetArraySize(*speeds);
    return CORE_OK;
}

static void finite_range(const double *x, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i])) {
            *lo = fmin(*lo, x[i]);
            *hi = fmax(*hi, x[i]);
        }
}

/* The entry of the result's bearings named `name` and its position (*index), or NULL and
 * *index = fallback. A support takes its bearing's colour, as in "bearing-forces". */
static const cJSON *
bearing_named(const cJSON *bearings, const char *name, size_t fallback, size_t *index)
{
    size_t j = 0;
    const cJSON *e;
    *index = fallback;
    cJSON_ArrayForEach(e, bearings)
    {
        const char *bn = api_json_str(e, "name");
        if (name && bn && strcmp(bn, name) == 0) {
            *index = j;
            return e;
        }
        j++;
    }
    return NULL;
}

/* "#rrggbb" darkened to 55 % into out[16] (the colour itself if it is not that form). */
static const char *darker(const char *c, char out[16])
{
    unsigned r, g, b;
    if (strlen(c) != 7 || sscanf(c, "#%2x%2x%2x", &r, &g, &b) != 3) {
        snprintf(out, 16, "%s", c);
        return out;
    }
    snprintf(out, 16, "#%02x%02x%02x", (r & 0xffu) * 55 / 100, (g & 0xffu) * 55 / 100,
             (b & 0xffu) * 55 / 100);
    return out;
}

/* Clipped group with class cls and data-<cls> = k (the support's index in the result). */
static void support_group(api_svg *s, const api_panel *p, const char *cls, size_t k)
{
    char idx[24];
    snprintf(idx, sizeof idx, "%zu", k);
    api_svg_clip_begin(s, p, cls, cls, idx);
}

core_code api_plot_support_response(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *speeds = NULL, *supports = NULL;
    size_t ns = 0;
    core_code rc = support_input(in->result, &speeds, &supports, &ns, err);
    if (rc != CORE_OK)
        return rc;
    const cJSON *bearings = api_json_arr(in->result, "bearings");
    double *x = api_json_numbers(speeds, ns, err);
    if (!x)
        return CORE_E_NOMEM;
    /* majors in sr[0, n), x amplitudes in sr[n, 2n), y amplitudes in sr[2n, 3n): one scale. */
    series sr[3 * U_MAX_SUPPORTS];
    size_t n = read_named_series(supports, "bearing", "major", NULL, ns, sr, U_MAX_SUPPORTS, err);
    size_t got = 0;
    if (n == (size_t)-1) {
        rc = CORE_E_NOMEM;
        goto done;
    }
    got = n;
    for (int q = 0; q < 2 && rc == CORE_OK; q++) {
        size_t m = read_named_series(supports, "bearing", q == 0 ? "x" : "y", "amplitude", ns,
                                     sr + got, n, err);
        if (m == (size_t)-1)
            rc = CORE_E_NOMEM;
        else
            got += m;
    }
    if (rc != CORE_OK)
        goto done;
    double xlo, xhi, ylo, yhi;
    finite_range(x, ns, &xlo, &xhi);
    const char *prefix = scale_series(sr, got, ns, &ylo, &yhi);
    size_t col[U_MAX_SUPPORTS];
    for (size_t k = 0; k < n; k++)
        bearing_named(bearings, sr[k].name, k, &col[k]);

    api_legend lg;
    api_legend_init(&lg);
    for (size_t k = 0; k < n; k++)
        api_legend_add(&lg, sr[k].name ? sr[k].name : "support",
                       &(api_style){api_color(API_FAMILY_SERIES, col[k]), 2.2, NULL, NULL, 0},
                       API_MARKER_NONE, NULL);
    api_legend_add(&lg, "orbit major semi-axis", &key_main, API_MARKER_NONE, NULL);
    api_legend_add(&lg, "x amplitude", &key_x, API_MARKER_NONE, NULL);
    api_legend_add(&lg, "y amplitude", &key_y, API_MARKER_NONE, NULL);
    api_panel p;
    double lw = single_panel(in, &lg, xlo, xhi, yhi, &p);

    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, "Bearing-support response to unbalance",
                  in->unit->name);
    char ytitle[64];
    snprintf(ytitle, sizeof ytitle, "support displacement amplitude (%sm)", prefix);
    api_svg_axes(&s, &p, "rotational speed (rpm)", ytitle);
    for (size_t k = 0; k < n; k++) {
        const char *c = api_color(API_FAMILY_SERIES, col[k]);
        char dark[16];
        darker(c, dark);
        support_group(&s, &p, "support", k);
        api_svg_polyline(&s, &p, ns, x, sr[k].y, &(api_style){c, key_main.width, NULL, NULL, 0}, 0);
        if (n + k < got)
            api_svg_polyline(&s, &p, ns, x, sr[n + k].y,
                             &(api_style){dark, key_x.width, key_x.dash, NULL, 0}, 0);
        if (2 * n + k < got)
            api_svg_polyline(&s, &p, ns, x, sr[2 * n + k].y,
                             &(api_style){dark, key_y.width, key_y.dash, NULL, 0}, 0);
        api_svg_group_end(&s);
    }
    rated(&s, &p, in->unit->rated_rpm, 1);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, p.y0, lw, p.h);
    rc = api_svg_end(&s, svg, err);
done:
    free_series(sr, got);
    core_free(x);
    return rc;
}

core_code api_plot_support_forces(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *speeds = NULL, *supports = NULL;
    size_t ns = 0;
    core_code rc = support_input(in->result, &speeds, &supports, &ns, err);
    if (rc != CORE_OK)
        return rc;
    const cJSON *bearings = api_json_arr(in->result, "bearings");
    double *x = api_json_numbers(speeds, ns, err);
    if (!x)
        return CORE_E_NOMEM;
    /* Ground forces in sr[0, n), the force of the same-named bearing in sr[n, 2n) (all NAN
     * and not drawn when the result has no such bearing), on one scale; the ratio of the two
     * (before scaling) in ratio[0, n). */
    series sr[2 * U_MAX_SUPPORTS];
    series ratio[U_MAX_SUPPORTS];
    int has_bearing[U_MAX_SUPPORTS] = {0};
    size_t col[U_MAX_SUPPORTS];
    size_t n = read_named_series(supports, "bearing", "max", NULL, ns, sr, U_MAX_SUPPORTS, err);
    size_t got = 0, nr = 0;
    if (n == (size_t)-1) {
        rc = CORE_E_NOMEM;
        goto done;
    }
    got = n;
    for (size_t k = 0; k < n; k++) {
        const cJSON *b = bearing_named(bearings, sr[k].name, k, &col[k]);
        has_bearing[k] = b != NULL;
        sr[n + k].name = sr[k].name;
        sr[n + k].y = api_json_numbers(b ? api_json_arr(b, "max") : NULL, ns, err);
        if (!sr[n + k].y) {
            rc = CORE_E_NOMEM;
            goto done;
        }
        got++;
    }
    double rlo = INFINITY, rhi = -INFINITY;
    for (size_t k = 0; k < n; k++) {
        ratio[k].name = sr[k].name;
        ratio[k].y = api_json_numbers(NULL, ns, err); /* all NAN */
        if (!ratio[k].y) {
            rc = CORE_E_NOMEM;
            goto done;
        }
        nr++;
        for (size_t i = 0; i < ns; i++) {
            double fb = sr[n + k].y[i];
            if (fb > 0 && isfinite(sr[k].y[i])) {
                ratio[k].y[i] = sr[k].y[i] / fb;
                rlo = fmin(rlo, ratio[k].y[i]);
                rhi = fmax(rhi, ratio[k].y[i]);
            }
        }
    }
    double xlo, xhi, ylo, yhi;
    finite_range(x, ns, &xlo, &xhi);
    const char *prefix = scale_series(sr, got, ns, &ylo, &yhi);

    api_legend lg;
    api_legend_init(&lg);
    for (size_t k = 0; k < n; k++)
        api_legend_add(&lg, sr[k].name ? sr[k].name : "support",
                       &(api_style){api_color(API_FAMILY_SERIES, col[k]), 2.2, NULL, NULL, 0},
                       API_MARKER_NONE, NULL);
    api_legend_add(&lg, "support on ground", &key_main, API_MARKER_NONE, NULL);
    api_legend_add(&lg, "shaft on bearing", &key_bearing, API_MARKER_NONE, NULL);
    api_panel top = {.x0 = U_X0, .y0 = 58, .h = 232};
    api_panel bot = {.x0 = U_X0, .y0 = 334, .h = 114};
    api_axis_nice(&top.x, isfinite(xlo) ? xlo : 0, isfinite(xhi) ? xhi : 1, 8);
    if (rated_shown(&top.x, in->unit->rated_rpm))
        api_legend_add(&lg, "rated speed", &rated_style, API_MARKER_NONE, NULL);
    double lw = api_legend_width(&lg, 110, 220);
    top.w = bot.w = plot_w(lw);
    bot.x = top.x;
    api_axis_nice(&top.y, 0, yhi > 0 ? yhi * 1.04 : 1, 6);
    /* The ratio axis always shows 1 (no amplification) and at least 0.95..1.05, so a stiff
     * bracket's ratio of 1.003 reads as the flat line it is, not as a trend. */
    api_axis_nice(&bot.y, fmin(isfinite(rlo) ? rlo : 1, 0.95), fmax(isfinite(rhi) ? rhi : 1, 1.05),
                  4);

    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, "Bearing-support forces from unbalance",
                  in->unit->name);
    char ytitle[80];
    snprintf(ytitle, sizeof ytitle, "peak force over a revolution (%sN)", prefix);
    api_svg_axes(&s, &top, NULL, ytitle);
    api_svg_axes(&s, &bot, "rotational speed (rpm)", "ground / bearing");
    api_svg_line(&s, &bot, bot.x.lo, 1, bot.x.hi, 1, &(api_style){"#000000", 1, NULL, NULL, 0});
    for (size_t k = 0; k < n; k++) {
        const char *c = api_color(API_FAMILY_SERIES, col[k]);
        char dark[16];
        darker(c, dark);
        support_group(&s, &top, "support", k);
        api_svg_polyline(&s, &top, ns, x, sr[k].y, &(api_style){c, key_main.width, NULL, NULL, 0},
                         0);
        api_svg_group_end(&s);
        if (has_bearing[k]) {
            support_group(&s, &top, "bearing", k);
            api_svg_polyline(&s, &top, ns, x, sr[n + k].y,
                             &(api_style){dark, key_bearing.width, key_bearing.dash, NULL, 0}, 0);
            api_svg_group_end(&s);
            support_group(&s, &bot, "ratio", k);
            api_svg_polyline(&s, &bot, ns, x, ratio[k].y, &(api_style){c, 1.8, NULL, NULL, 0}, 0);
            api_svg_group_end(&s);
        }
    }
    rated(&s, &top, in->unit->rated_rpm, 1);
    rated(&s, &bot, in->unit->rated_rpm, 0);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, top.y0, lw, 390);
    rc = api_svg_end(&s, svg, err);
done:
    free_series(ratio, nr);
    free_series(sr, got);
    core_free(x);
    return rc;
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

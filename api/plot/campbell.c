/* api/plot/campbell.c — plots and CSV of a campbell result: "campbell" (damped frequency
 * against speed with excitation-order lines, critical speeds and the rated speed; the
 * frequency axis ends at ?fmax_hz= / ?fmax_rpm=, by default at CB_FMAX_FACTOR times the
 * highest order line at the top speed), "stability" (damping ratio, or with
 * ?damping=log_decrement the logarithmic decrement, against speed) and "root-locus" (the same
 * damping against natural frequency, one line per tracked mode, arrowhead towards increasing
 * speed; the s-plane locus is api/plot/splane.c). The CSV lists the critical speeds after
 * the per-speed table.
 *
 * Colours follow the whirl at each speed (forward: blues, backward: reds, mixed/planar:
 * greys), so a line that changes whirl changes hue; the legend shows each mode's
 * predominant whirl. Each tracked mode is one <g class="mode" data-mode="N">. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/buf.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "api/units.h"
#include "core/const.h"
#include "core/mem.h"

#define CB_MAX_ORDERS 32 /* excitation lines drawn */
/* Default top of the Campbell frequency axis: 1.5 times the highest excitation order's
 * frequency at the top speed, so every crossing (critical speed) lies in the lower two thirds
 * and modes far above the excitation (a 2000 rpm mode of a 250 rpm unit) do not squash it. */
#define CB_FMAX_FACTOR 1.5

/* Layout of a single-panel plot with a right axis and a legend (800 x 500). */
#define L_X0 80.0
#define L_Y0 58.0
#define L_H  382.0
#define L_RA 64.0 /* room for the right axis */
static const api_style rated_style = {"#333333", 1.4, "10 3 2 3", NULL, 0};
static const api_style ex_style = {"#444444", 1.1, "2 3", NULL, 0};

/* Width of the plot area and legend position when the legend needs lw px. */
static double plot_w(double lw, double right_axis)
{
    return API_SVG_WIDTH - L_X0 - right_axis - 14 - lw - 6;
}

typedef struct cb_data {
    size_t n_speeds, n_modes, n_crit, n_orders;
    double *speed;      /* rpm, n_speeds */
    double *freq;       /* Hz, n_modes x n_speeds (row per mode) */
    double *zeta;       /* n_modes x n_speeds */
    unsigned char *fam; /* whirl family per mode and speed */
    int *index;         /* the result's mode index (1-based) */
    int *pred;          /* predominant whirl family per mode */
    size_t *rank;       /* colour rank of a mode within its predominant family */
    double *crit;       /* per critical speed (CB_CRIT values): order, mode, speed_rpm, freq_hz,
                           family, critically damped (1/0) */
    double orders[CB_MAX_ORDERS];
    double speed_lo, speed_hi; /* finite speed range */
} cb_data;

#define CB_CRIT 6 /* values per critical speed in cb_data.crit */

static void cb_free(cb_data *d)
{
    core_free(d->speed);
    core_free(d->freq);
    core_free(d->zeta);
    core_free(d->fam);
    core_free(d->index);
    core_free(d->pred);
    core_free(d->rank);
    core_free(d->crit);
}

static int have_order(const cb_data *d, double k)
{
    for (size_t i = 0; i < d->n_orders; i++)
        if (d->orders[i] == k)
            return 1;
    return 0;
}

static core_code cb_read(const cJSON *res, cb_data *d, core_err *err)
{
    memset(d, 0, sizeof *d);
    const cJSON *speeds = api_json_arr(res, "speed_rpm");
    const cJSON *modes = api_json_arr(res, "modes");
    if (!speeds)
        return api_plot_bad_result(err, "speed_rpm array");
    if (!modes)
        return api_plot_bad_result(err, "modes array");
    d->n_speeds = (size_t)cJSON_GetArraySize(speeds);
    d->n_modes = (size_t)cJSON_GetArraySize(modes);
    const cJSON *crits = api_json_arr(res, "critical_speeds");
    d->n_crit = crits ? (size_t)cJSON_GetArraySize(crits) : 0;
    size_t nm = d->n_modes ? d->n_modes : 1, ns = d->n_speeds ? d->n_speeds : 1;
    if (nm > ((size_t)-1) / ns / sizeof(double))
        return core_err_set(err, CORE_E_LIMIT, "result", "the result is too large to plot");
    d->speed = api_json_numbers(speeds, d->n_speeds, err);
    d->freq = core_malloc(nm * ns * sizeof *d->freq);
    d->zeta = core_malloc(nm * ns * sizeof *d->zeta);
    d->fam = core_malloc(nm * ns);
    d->index = core_malloc(nm * sizeof *d->index);
    d->pred = core_malloc(nm * sizeof *d->pred);
    d->rank = core_malloc(nm * sizeof *d->rank);
    d->crit = core_malloc((d->n_crit ? d->n_crit : 1) * CB_CRIT * sizeof *d->crit);
    if (!d->speed || !d->freq || !d->zeta || !d->fam || !d->index || !d->pred || !d->rank ||
        !d->crit) {
        cb_free(d);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory reading the result");
    }
    d->speed_lo = INFINITY;
    d->speed_hi = -INFINITY;
    for (size_t i = 0; i < d->n_speeds; i++) {
        if (isfinite(d->speed[i])) {
            d->speed_lo = fmin(d->speed_lo, d->speed[i]);
            d->speed_hi = fmax(d->speed_hi, d->speed[i]);
        }
    }
    size_t count[3] = {0, 0, 0};
    size_t m = 0;
    const cJSON *mo;
    cJSON_ArrayForEach(mo, modes)
    {
        double idx = api_json_num(mo, "index");
        d->index[m] = isfinite(idx) ? (int)idx : (int)m + 1;
        const cJSON *f = api_json_arr(mo, "freq_hz"), *z = api_json_arr(mo, "damping_ratio");
        const cJSON *w = api_json_arr(mo, "whirl");
        const cJSON *fe = f ? f->child : NULL, *ze = z ? z->child : NULL;
        const cJSON *we = w ? w->child : NULL;
        size_t fc[3] = {0, 0, 0};
        for (size_t i = 0; i < d->n_speeds; i++) {
            double fv = cJSON_IsNumber(fe) ? fe->valuedouble : NAN;
            double zv = cJSON_IsNumber(ze) ? ze->valuedouble : NAN;
            int fam = api_whirl_family(cJSON_IsString(we) ? we->valuestring : NULL);
            d->freq[m * ns + i] = fv;
            d->zeta[m * ns + i] = zv;
            d->fam[m * ns + i] = (unsigned char)fam;
            if (isfinite(fv))
                fc[fam]++;
            fe = fe ? fe->next : NULL;
            ze = ze ? ze->next : NULL;
            we = we ? we->next : NULL;
        }
        int p = fc[0] >= fc[1] && fc[0] >= fc[2] && fc[0] > 0 ? 0
                : fc[1] >= fc[2] && fc[1] > 0                 ? 1
                                                              : 2;
        d->pred[m] = p;
        d->rank[m] = count[p]++;
        m++;
    }
    size_t c = 0;
    const cJSON *ce;
    cJSON_ArrayForEach(ce, crits)
    {
        double *r = d->crit + CB_CRIT * c++;
        r[0] = api_json_num(ce, "order");
        r[1] = api_json_num(ce, "mode");
        r[2] = api_json_num(ce, "speed_rpm");
        r[3] = api_json_num(ce, "freq_hz");
        r[4] = api_whirl_family(api_json_str(ce, "whirl"));
        r[5] = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(ce, "critically_damped"));
    }
    /* Excitation orders: as requested (the result's "orders"), else those with crossings,
     * else the unbalance order 1. */
    const cJSON *ords = api_json_arr(res, "orders");
    const cJSON *oe;
    cJSON_ArrayForEach(oe, ords)
    {
        if (cJSON_IsNumber(oe) && oe->valuedouble > 0 && isfinite(oe->valuedouble) &&
            d->n_orders < CB_MAX_ORDERS && !have_order(d, oe->valuedouble))
            d->orders[d->n_orders++] = oe->valuedouble;
    }
    for (size_t i = 0; !ords && i < d->n_crit; i++) {
        double k = d->crit[CB_CRIT * i];
        if (isfinite(k) && k > 0 && d->n_orders < CB_MAX_ORDERS && !have_order(d, k))
            d->orders[d->n_orders++] = k;
    }
    if (!ords && d->n_orders == 0)
        d->orders[d->n_orders++] = 1;
    return CORE_OK;
}

static const char *whirl_abbrev(int fam)
{
    return fam == 0 ? "fwd" : fam == 1 ? "bwd" : "mixed";
}

/* Backward whirl is also dashed: lines that coincide (an isotropic rotor's forward and
 * backward translation) stay visible, and the diagram reads without colour. */
static const char *whirl_dash(int fam)
{
    return fam == 1 ? "8 4" : NULL;
}

static const char *seg_color(const cb_data *d, size_t m, int fam)
{
    size_t i = fam == d->pred[m] ? d->rank[m] : m;
    return api_color((api_family)fam, i);
}

/* above: per mode 1 when it lies wholly above the frequency axis (NULL: none do). */
static void legend_modes(const cb_data *d, api_legend *lg, const unsigned char *above)
{
    for (size_t m = 0; m < d->n_modes; m++) {
        char lab[48];
        snprintf(lab, sizeof lab, "mode %d (%s)%s", d->index[m], whirl_abbrev(d->pred[m]),
                 above && above[m] ? " above" : "");
        api_style st = {seg_color(d, m, d->pred[m]), 2, whirl_dash(d->pred[m]), NULL, 0};
        api_legend_add(lg, lab, &st, API_MARKER_NONE, NULL);
    }
}

/* Draw mode m's values y (one row, n_speeds) against x as polylines, one per run of
 * finite points with one whirl; a run starts at the last point of the previous one so the
 * line stays connected where the whirl changes. Nulls (no mode at that speed) are gaps,
 * not "dropped" points: the result says the mode does not exist there. */
static void draw_runs(api_svg *s,
                      const api_panel *p,
                      const cb_data *d,
                      size_t m,
                      const double *x,
                      const double *y,
                      double width,
                      int arrow)
{
    size_t ns = d->n_speeds;
    const unsigned char *fam = d->fam + m * d->n_speeds;
    size_t i = 0, last_run = (size_t)-1, last_len = 0;
    int last_fam = 0;
    while (i < ns) {
        while (i < ns && !(isfinite(x[i]) && isfinite(y[i])))
            i++;
        if (i >= ns)
            break;
        size_t j = i + 1;
        while (j < ns && isfinite(x[j]) && isfinite(y[j]) && fam[j] == fam[i])
            j++;
        /* [i, j) one whirl; extend to j when j continues with another whirl. */
        int joined = j < ns && isfinite(x[j]) && isfinite(y[j]);
        size_t len = j - i + (joined ? 1 : 0);
        api_style st = {seg_color(d, m, fam[i]), width, whirl_dash(fam[i]), NULL, 0};
        api_svg_polyline(s, p, len, x + i, y + i, &st, 0);
        last_run = i;
        last_len = len;
        last_fam = fam[i];
        i = j;
    }
    if (arrow && last_run != (size_t)-1 && last_len >= 2) {
        size_t k = last_run + last_len - 1;
        double x1 = api_panel_px(p, x[k]), y1 = api_panel_py(p, y[k]);
        double x0 = api_panel_px(p, x[k - 1]), y0 = api_panel_py(p, y[k - 1]);
        api_svg_arrow_px(s, x0, y0, x1, y1, 10, seg_color(d, m, last_fam));
    }
}

/* What the plot shows first, then the unit's name: a long name is what gets shortened. */
static void subtitle(const api_plot_unit *u, const char *extra, char *out, size_t n)
{
    if (u->name[0] && extra)
        snprintf(out, n, "%.120s \xC2\xB7 %.100s", extra, u->name);
    else
        snprintf(out, n, "%s", u->name[0] ? u->name : extra ? extra : "");
}

static int rated_shown(const api_axis *x, double rated)
{
    return rated > 0 && rated >= x->lo && rated <= x->hi;
}

static void rated_line(api_svg *s, const api_panel *p, double rated)
{
    if (!rated_shown(&p->x, rated))
        return;
    api_style st = rated_style;
    api_svg_group_begin(s, "rated-speed");
    double px = api_panel_px(p, rated);
    api_svg_line_px(s, px, p->y0, px, p->y0 + p->h, st.stroke, st.width, st.dash);
    char lab[48];
    snprintf(lab, sizeof lab, "rated %.4g rpm", rated);
    api_svg_text_px(s, px - 4, p->y0 + 12, 10.5, API_ANCHOR_END, "#333333", 0, 0, lab);
    double tw = api_svg_text_width(lab, 10.5);
    api_svg_reserve(s, px - 6 - tw, p->y0 + 1, px, p->y0 + 16);
    api_svg_group_end(s);
}

static void x_axis_speed(api_axis *a, const cb_data *d)
{
    api_axis_nice(a, isfinite(d->speed_lo) ? d->speed_lo : 0,
                  isfinite(d->speed_hi) ? d->speed_hi : 1, 7);
}

/* One renderer, long on purpose (one drawing read top to bottom — read, axes, excitation lines,
 * modes, crossings, legend — whose steps share the scaled data, axes and panel; split further they
 * would pass a dozen locals around) */
core_code api_plot_campbell(const api_plot_in *in, char **svg, core_err *err)
{
    cb_data d;
    core_code rc = cb_read(in->result, &d, err);
    if (rc)
        return rc;
    size_t ns = d.n_speeds ? d.n_speeds : 1;
    double *y = core_malloc(ns * sizeof *y);
    unsigned char *above = core_calloc(d.n_modes ? d.n_modes : 1, 1);
    if (!y || !above) {
        core_free(y);
        core_free(above);
        cb_free(&d);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    }
    api_panel p = {.x0 = L_X0, .y0 = L_Y0, .h = L_H};
    x_axis_speed(&p.x, &d);
    double kmax = 0, ymax;
    for (size_t o = 0; o < d.n_orders; o++)
        kmax = fmax(kmax, d.orders[o]);
    if (isfinite(in->opts->fmax_hz)) {
        ymax = api_hz_to_rpm(in->opts->fmax_hz);
        api_axis_nice(&p.y, 0, ymax, 7);
        p.y.hi = ymax; /* exactly what was asked for */
    } else {
        ymax = CB_FMAX_FACTOR * (kmax > 0 ? kmax : 1) *
               (isfinite(d.speed_hi) && d.speed_hi > 0 ? d.speed_hi : 0);
        for (size_t i = 0; i < d.n_crit; i++)
            if (isfinite(d.crit[CB_CRIT * i + 3]))
                ymax = fmax(ymax, api_hz_to_rpm(d.crit[CB_CRIT * i + 3]) * 1.04);
        if (ymax <= 0) /* no speed above 0: the modes set the range */
            for (size_t i = 0; i < d.n_modes * d.n_speeds; i++)
                if (isfinite(d.freq[i]))
                    ymax = fmax(ymax, api_hz_to_rpm(d.freq[i]) * 1.04);
        api_axis_nice(&p.y, 0, ymax > 0 ? ymax : 1, 7);
    }
    /* modes entirely above the axis: said in the subtitle (with how to see them) and in
     * their legend rows */
    size_t n_above = 0;
    for (size_t m = 0; m < d.n_modes; m++) {
        double lo = INFINITY;
        for (size_t i = 0; i < d.n_speeds; i++)
            if (isfinite(d.freq[m * ns + i]))
                lo = fmin(lo, api_hz_to_rpm(d.freq[m * ns + i]));
        above[m] = isfinite(lo) && lo > p.y.hi;
        n_above += above[m];
    }

    api_legend lg;
    api_legend_init(&lg);
    legend_modes(&d, &lg, above);
    if (d.n_orders)
        api_legend_add(&lg, "k\xC3\x97 speed", &ex_style, API_MARKER_NONE, NULL);
    if (rated_shown(&p.x, in->unit->rated_rpm))
        api_legend_add(&lg, "rated speed", &rated_style, API_MARKER_NONE, NULL);
    int n_damped = 0;
    for (size_t i = 0; i < d.n_crit; i++)
        n_damped += d.crit[CB_CRIT * i + 5] != 0;
    if ((size_t)n_damped < d.n_crit)
        api_legend_add(&lg, "critical speed", NULL, API_MARKER_DIAMOND, "#888888");
    if (n_damped) /* API 684: amplification factor < 2.5, no separation margin asked */
        api_legend_add(&lg, "critically damped AF<2.5", NULL, API_MARKER_DIAMOND, "#ffffff");
    double lw = api_legend_width(&lg, 110, 200);
    p.w = plot_w(lw, L_RA);
    api_svg s;
    char sub[240], extra[96];
    snprintf(extra, sizeof extra, "%zu mode%s above %.4g Hz not shown (?fmax_hz= widens)", n_above,
             n_above == 1 ? "" : "s", p.y.hi / 60);
    subtitle(in->unit, n_above ? extra : NULL, sub, sizeof sub);
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, "Campbell diagram", sub);
    api_svg_axes(&s, &p, "rotational speed (rpm)", "damped natural frequency (rpm)");
    api_svg_axis_right(&s, &p, 1.0 / 60, "frequency (Hz)");

    /* Excitation lines w = k * speed, labelled where they leave the plot. */
    api_style ex = ex_style;
    for (size_t o = 0; o < d.n_orders; o++) {
        double k = d.orders[o];
        char cls[32];
        snprintf(cls, sizeof cls, "%g", k);
        api_svg_clip_begin(&s, &p, "excitation", "order", cls);
        api_svg_line(&s, &p, p.x.lo, k * p.x.lo, p.x.hi, k * p.x.hi, &ex);
        api_svg_group_end(&s);
        double xe = fmin(p.x.hi, p.y.hi / k);
        double px = api_panel_px(&p, xe), py = api_panel_py(&p, k * xe);
        char lab[32];
        snprintf(lab, sizeof lab, "%g\xC3\x97", k);
        double tw = api_svg_text_width(lab, 11);
        if (isnan(px) || isnan(py))
            continue;
        /* Inside the plot, on the side of the (rising) line that stays clear of it. */
        if (xe >= p.x.hi && py - 17 >= p.y0 + 1) { /* leaves through the right edge */
            api_svg_text_px(&s, px - 4, py - 5, 11, API_ANCHOR_END, "#444444", 1, 0, lab);
            api_svg_reserve(&s, px - 6 - tw, py - 17, px, py - 2);
        } else if (px + 6 + tw <= p.x0 + p.w) { /* through the top */
            api_svg_text_px(&s, px + 4, py + 13, 11, API_ANCHOR_START, "#444444", 1, 0, lab);
            api_svg_reserve(&s, px + 2, py + 1, px + 6 + tw, py + 16);
        } else { /* through the corner: below the line */
            api_svg_text_px(&s, px - 3, py + 26, 11, API_ANCHOR_END, "#444444", 1, 0, lab);
            api_svg_reserve(&s, px - 5 - tw, py + 14, px, py + 29);
        }
    }

    for (size_t m = 0; m < d.n_modes; m++) {
        char idx[24];
        snprintf(idx, sizeof idx, "%d", d.index[m]);
        for (size_t i = 0; i < d.n_speeds; i++)
            y[i] = api_hz_to_rpm(d.freq[m * ns + i]);
        api_svg_clip_begin(&s, &p, "mode", "mode", idx);
        draw_runs(&s, &p, &d, m, d.speed, y, 2, 0);
        api_svg_group_end(&s);
    }

    rated_line(&s, &p, in->unit->rated_rpm);

    /* Critical speeds on top of the lines; all markers first (their boxes reserved), then
     * the labels where one fits, so no label hides a marker. */
    for (size_t i = 0; i < d.n_crit; i++) {
        const double *c = d.crit + CB_CRIT * i;
        api_svg_group_begin(&s, c[5] != 0 ? "critical-speed critically-damped" : "critical-speed");
        const char *fill = c[5] != 0 ? "#ffffff" : api_color((api_family)(int)c[4], 0);
        if (api_svg_marker(&s, &p, c[2], api_hz_to_rpm(c[3]), API_MARKER_DIAMOND, 10, "#111111",
                           fill)) {
            double px = api_panel_px(&p, c[2]), py = api_panel_py(&p, api_hz_to_rpm(c[3]));
            api_svg_reserve(&s, px - 4, py - 4, px + 4, py + 4);
        }
        api_svg_group_end(&s);
    }
    api_svg_group_begin(&s, "critical-labels");
    for (size_t i = 0; i < d.n_crit; i++) {
        const double *c = d.crit + CB_CRIT * i;
        double px = api_panel_px(&p, c[2]), py = api_panel_py(&p, api_hz_to_rpm(c[3]));
        char lab[40];
        snprintf(lab, sizeof lab, "%.4g rpm", c[2]);
        api_svg_label(&s, &p, px, py, 10, "#111111", lab);
    }
    api_svg_group_end(&s);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, L_Y0, lw, L_H);
    core_free(y);
    core_free(above);
    cb_free(&d);
    return api_svg_end(&s, svg, err);
}

static void zeta_axis(api_axis *a, const cb_data *d)
{
    double lo = 0, hi = 0;
    for (size_t i = 0; i < d->n_modes * d->n_speeds; i++) {
        if (isfinite(d->zeta[i]) && isfinite(d->freq[i])) {
            lo = fmin(lo, d->zeta[i]);
            hi = fmax(hi, d->zeta[i]);
        }
    }
    api_axis_damping(a, lo, hi);
}

/* ?damping=log_decrement: d->zeta becomes delta = 2 pi zeta / sqrt(1 - zeta^2) (MODEL §3; the
 * same definition as the results' "log_decrement"; modes have |zeta| < 1). Returns the axis
 * title. */
static const char *damping_measure(cb_data *d, const api_plot_opts *o)
{
    if (!o->log_decrement)
        return "damping ratio \xCE\xB6 (\xE2\x80\x93)";
    for (size_t i = 0; i < d->n_modes * d->n_speeds; i++) {
        double z = d->zeta[i];
        d->zeta[i] = isfinite(z) && fabs(z) < 1 ? 2 * CORE_PI * z / sqrt(1 - z * z) : NAN;
    }
    return "logarithmic decrement \xCE\xB4 (\xE2\x80\x93)";
}

core_code api_plot_stability(const api_plot_in *in, char **svg, core_err *err)
{
    cb_data d;
    core_code rc = cb_read(in->result, &d, err);
    if (rc)
        return rc;
    size_t ns = d.n_speeds ? d.n_speeds : 1;
    api_legend lg;
    api_legend_init(&lg);
    legend_modes(&d, &lg, NULL);
    api_panel p = {.x0 = L_X0, .y0 = L_Y0, .h = L_H};
    x_axis_speed(&p.x, &d);
    const char *ytitle = damping_measure(&d, in->opts);
    zeta_axis(&p.y, &d);
    if (rated_shown(&p.x, in->unit->rated_rpm))
        api_legend_add(&lg, "rated speed", &rated_style, API_MARKER_NONE, NULL);
    double lw = api_legend_width(&lg, 110, 200);
    p.w = plot_w(lw, 0);

    api_svg s;
    char sub[200];
    subtitle(in->unit, NULL, sub, sizeof sub);
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, "Stability diagram", sub);
    api_svg_axes(&s, &p, "rotational speed (rpm)", ytitle);
    api_plot_zero_line(&s, &p, in->opts->log_decrement);
    for (size_t m = 0; m < d.n_modes; m++) {
        char idx[24];
        snprintf(idx, sizeof idx, "%d", d.index[m]);
        api_svg_clip_begin(&s, &p, "mode", "mode", idx);
        draw_runs(&s, &p, &d, m, d.speed, d.zeta + m * ns, 2, 0);
        api_svg_group_end(&s);
    }
    rated_line(&s, &p, in->unit->rated_rpm);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, L_Y0, lw, L_H);
    cb_free(&d);
    return api_svg_end(&s, svg, err);
}

core_code api_plot_campbell_locus(const api_plot_in *in, char **svg, core_err *err)
{
    cb_data d;
    core_code rc = cb_read(in->result, &d, err);
    if (rc)
        return rc;
    size_t ns = d.n_speeds ? d.n_speeds : 1;
    size_t nm = d.n_modes ? d.n_modes : 1;
    double *wn = core_malloc(nm * ns * sizeof *wn);
    if (!wn) {
        cb_free(&d);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    }
    /* Natural frequency f_n = f_d / sqrt(1 - zeta^2) (modes have zeta < 0.99, docs/API.md). */
    double fmax_ = 0;
    for (size_t i = 0; i < d.n_modes * d.n_speeds; i++) {
        double z = d.zeta[i];
        wn[i] = isfinite(z) && fabs(z) < 1 ? d.freq[i] / sqrt(1 - z * z) : NAN;
        if (isfinite(wn[i]))
            fmax_ = fmax(fmax_, wn[i]);
    }
    const char *ytitle = damping_measure(&d, in->opts);
    api_legend lg;
    api_legend_init(&lg);
    legend_modes(&d, &lg, NULL);
    api_legend_add(&lg, "lowest speed", NULL, API_MARKER_CIRCLE, "#ffffff");
    double lw = api_legend_width(&lg, 110, 200);
    api_panel p = {.x0 = L_X0, .y0 = L_Y0, .w = plot_w(lw, 0), .h = L_H};
    api_axis_nice(&p.x, 0, fmax_ > 0 ? fmax_ * 1.04 : 1, 7);
    zeta_axis(&p.y, &d);

    api_svg s;
    char extra[96], sub[240];
    if (isfinite(d.speed_lo))
        snprintf(extra, sizeof extra,
                 "%.4g \xE2\x86\x92 %.4g rpm: \xE2\x97\x8B lowest speed, arrowhead highest",
                 d.speed_lo, d.speed_hi);
    else
        snprintf(extra, sizeof extra, "no speeds");
    subtitle(in->unit, extra, sub, sizeof sub);
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT,
                  in->opts->log_decrement ? "Damping against natural frequency (log decrement)"
                                          : "Damping against natural frequency",
                  sub);
    api_svg_axes(&s, &p, "natural frequency (Hz)", ytitle);
    api_plot_zero_line(&s, &p, in->opts->log_decrement);
    for (size_t m = 0; m < d.n_modes; m++) {
        char idx[24];
        snprintf(idx, sizeof idx, "%d", d.index[m]);
        api_svg_clip_begin(&s, &p, "mode", "mode", idx);
        /* One colour per locus (its predominant whirl): a locus is read as one curve. */
        unsigned char *fam = d.fam + m * ns;
        for (size_t i = 0; i < d.n_speeds; i++)
            fam[i] = (unsigned char)d.pred[m];
        draw_runs(&s, &p, &d, m, wn + m * ns, d.zeta + m * ns, 1.8, 1);
        for (size_t i = 0; i < d.n_speeds; i++) {
            size_t k = m * ns + i;
            if (isfinite(wn[k]) && isfinite(d.zeta[k])) {
                api_svg_marker(&s, &p, wn[k], d.zeta[k], API_MARKER_CIRCLE, 7,
                               seg_color(&d, m, d.pred[m]), "#ffffff");
                break;
            }
        }
        api_svg_group_end(&s);
    }
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, L_Y0, lw, L_H);
    core_free(wn);
    cb_free(&d);
    return api_svg_end(&s, svg, err);
}

/* ---- CSV ------------------------------------------------------------------------------ */

/* A JSON number exactly, or an empty cell for null / missing. */
static void cell_num(api_buf *b, const cJSON *v)
{
    api_buf_puts(b, ",");
    if (cJSON_IsNumber(v) && isfinite(v->valuedouble))
        api_buf_exact(b, v->valuedouble);
}

core_code api_csv_campbell(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *speeds = api_json_arr(res, "speed_rpm");
    const cJSON *modes = api_json_arr(res, "modes");
    if (!speeds || !modes)
        return api_plot_bad_result(err, "speed_rpm and modes arrays");
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "speed_rpm");
    const cJSON *mo;
    size_t m = 0;
    cJSON_ArrayForEach(mo, modes)
    {
        double idx = api_json_num(mo, "index");
        long k = isfinite(idx) ? (long)idx : (long)m + 1;
        api_buf_printf(&b, ",mode%ld_freq_hz,mode%ld_damping_ratio,mode%ld_whirl", k, k, k);
        m++;
    }
    api_buf_puts(&b, "\r\n");
    /* Walk the arrays with cursors: cJSON_GetArrayItem is O(i) per call. */
    size_t nm = m;
    const cJSON **cur = core_malloc((nm ? nm : 1) * 3 * sizeof *cur);
    if (!cur) {
        api_buf_fini(&b);
        return core_err_set(err, CORE_E_NOMEM, "csv", "out of memory");
    }
    m = 0;
    cJSON_ArrayForEach(mo, modes)
    {
        const cJSON *f = api_json_arr(mo, "freq_hz"), *z = api_json_arr(mo, "damping_ratio");
        const cJSON *w = api_json_arr(mo, "whirl");
        cur[3 * m] = f ? f->child : NULL;
        cur[3 * m + 1] = z ? z->child : NULL;
        cur[3 * m + 2] = w ? w->child : NULL;
        m++;
    }
    const cJSON *sp;
    cJSON_ArrayForEach(sp, speeds)
    {
        if (cJSON_IsNumber(sp))
            api_buf_exact(&b, sp->valuedouble);
        for (size_t j = 0; j < nm; j++) {
            cell_num(&b, cur[3 * j]);
            cell_num(&b, cur[3 * j + 1]);
            api_buf_puts(&b, ",");
            if (cJSON_IsString(cur[3 * j + 2]))
                api_buf_csv(&b, cur[3 * j + 2]->valuestring);
            for (int q = 0; q < 3; q++)
                cur[3 * j + q] = cur[3 * j + q] ? cur[3 * j + q]->next : NULL;
        }
        api_buf_puts(&b, "\r\n");
    }
    core_free(cur);
    /* The critical speeds as a second table after an empty line (one row per crossing). */
    const cJSON *crits = api_json_arr(res, "critical_speeds");
    api_buf_puts(&b, "\r\ncritical_speed_rpm,order,mode,whirl,freq_hz,damping_ratio,"
                     "amplification_factor,critically_damped\r\n");
    const cJSON *ce;
    cJSON_ArrayForEach(ce, crits)
    {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(ce, "speed_rpm");
        if (cJSON_IsNumber(v) && isfinite(v->valuedouble))
            api_buf_exact(&b, v->valuedouble);
        cell_num(&b, cJSON_GetObjectItemCaseSensitive(ce, "order"));
        cell_num(&b, cJSON_GetObjectItemCaseSensitive(ce, "mode"));
        api_buf_puts(&b, ",");
        if (api_json_str(ce, "whirl"))
            api_buf_csv(&b, api_json_str(ce, "whirl"));
        cell_num(&b, cJSON_GetObjectItemCaseSensitive(ce, "freq_hz"));
        cell_num(&b, cJSON_GetObjectItemCaseSensitive(ce, "damping_ratio"));
        cell_num(&b, cJSON_GetObjectItemCaseSensitive(ce, "amplification_factor"));
        const cJSON *cd = cJSON_GetObjectItemCaseSensitive(ce, "critically_damped");
        api_buf_puts(&b, cJSON_IsBool(cd) ? (cJSON_IsTrue(cd) ? ",true" : ",false") : ",");
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

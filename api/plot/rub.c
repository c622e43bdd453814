/* api/plot/rub.c — plots and CSV tables of `reduction`, `transient` and `bifurcation` results
 * (shapes at the top of api/analysis/time/rub_result.c).
 *
 *   transient:   "orbit" (y against x of every reported point over the series window, with
 *                the clearance circle around the turbine), "time-series" (x of every point
 *                against time, and the contact force below), "poincare" (the Poincare points
 *                x, y), "phase" (x' against x of the first point, Poincare points marked)
 *   bifurcation: "bifurcation" (turbine x / clearance of the Poincare points against speed;
 *                a period-n speed shows n dots, LoC a smear), "contact-force" (max contact
 *                force against speed; backward-whirl speeds marked red)
 *   reduction:   "frequencies" (natural frequencies of the full model, lines, and of the
 *                matched reduced modes, markers, against speed)
 * Displacements are shown with an SI prefix chosen from the data. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/buf.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/const.h"
#include "core/mem.h"

#define R_X0         84.0
#define R_Y0         64.0
#define R_MAX_SERIES 24

/* One data series of an x-y panel: lines (style stroke) and/or markers. */
typedef struct xy_series {
    char label[72];
    size_t n;
    double *x, *y; /* owned */
    int line;
    api_marker marker;
    double msize;
    const char *color;
} xy_series;

typedef struct xy_plot {
    size_t n;
    xy_series s[R_MAX_SERIES];
} xy_plot;

static void xy_free(xy_plot *p)
{
    for (size_t k = 0; k < p->n; k++) {
        core_free(p->s[k].x);
        core_free(p->s[k].y);
    }
    p->n = 0;
}

/* A new series with room for n points (NULL when full or out of memory). */
static xy_series *xy_add(xy_plot *p,
                         const char *label,
                         size_t n,
                         const char *color,
                         int line,
                         api_marker m,
                         double msize)
{
    if (p->n >= R_MAX_SERIES)
        return NULL;
    xy_series *s = &p->s[p->n];
    memset(s, 0, sizeof *s);
    s->x = core_malloc((n ? n : 1) * sizeof *s->x);
    s->y = core_malloc((n ? n : 1) * sizeof *s->y);
    if (!s->x || !s->y) {
        core_free(s->x);
        core_free(s->y);
        return NULL;
    }
    snprintf(s->label, sizeof s->label, "%s", label);
    s->n = n;
    s->color = color;
    s->line = line;
    s->marker = m;
    s->msize = msize;
    p->n++;
    return s;
}

static void xy_range(const xy_plot *p, int ax, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t k = 0; k < p->n; k++)
        for (size_t i = 0; i < p->s[k].n; i++) {
            double v = ax ? p->s[k].y[i] : p->s[k].x[i];
            if (isfinite(v)) {
                *lo = fmin(*lo, v);
                *hi = fmax(*hi, v);
            }
        }
    if (!(*lo <= *hi)) {
        *lo = 0;
        *hi = 1;
    }
}

/* Scale coordinate ax of every series by a prefix chosen from its largest magnitude. */
static const char *xy_scale(xy_plot *p, int ax, double extra_max, double *factor)
{
    double lo, hi;
    xy_range(p, ax, &lo, &hi);
    double m = fmax(fmax(fabs(lo), fabs(hi)), extra_max);
    const char *prefix = "";
    *factor = 1;
    if (m > 0)
        api_si_prefix(m, factor, &prefix);
    for (size_t k = 0; k < p->n; k++)
        for (size_t i = 0; i < p->s[k].n; i++) {
            if (ax)
                p->s[k].y[i] *= *factor;
            else
                p->s[k].x[i] *= *factor;
        }
    return prefix;
}

/* Draw the series of pl into panel p of s (axes already drawn). */
static void xy_draw(api_svg *s, const api_panel *p, const xy_plot *pl, const char *cls)
{
    api_svg_clip_begin(s, p, cls, NULL, NULL);
    for (size_t k = 0; k < pl->n; k++) {
        const xy_series *e = &pl->s[k];
        if (e->line) {
            api_style st = {e->color, 1.6, NULL, NULL, 0};
            api_svg_polyline(s, p, e->n, e->x, e->y, &st, 0);
        }
        if (e->marker != API_MARKER_NONE)
            for (size_t i = 0; i < e->n; i++)
                api_svg_marker(s, p, e->x[i], e->y[i], e->marker, e->msize, e->color, e->color);
    }
    api_svg_group_end(s);
}

static void xy_legend(api_legend *lg, const xy_plot *pl)
{
    api_legend_init(lg);
    for (size_t k = 0; k < pl->n; k++) {
        api_style st = {pl->s[k].color, 1.6, NULL, NULL, 0};
        api_legend_add(lg, pl->s[k].label, pl->s[k].line ? &st : NULL, pl->s[k].marker,
                       pl->s[k].color);
    }
}

/* A whole one-panel plot. equal: same px per unit on both axes (orbits). circle_r > 0: a
 * dashed circle of that radius (scaled units) about the origin. */
static core_code xy_render(xy_plot *pl,
                           const char *title,
                           const char *subtitle,
                           const char *xt,
                           const char *yt,
                           int equal,
                           double circle_r,
                           char **svg,
                           core_err *err)
{
    api_legend lg;
    xy_legend(&lg, pl);
    double lw = api_legend_width(&lg, 110, 190);
    api_panel p = {.x0 = R_X0, .y0 = R_Y0, .h = API_SVG_HEIGHT - R_Y0 - 56};
    p.w = API_SVG_WIDTH - R_X0 - 16 - lw - 6;
    double xlo, xhi, ylo, yhi;
    xy_range(pl, 0, &xlo, &xhi);
    xy_range(pl, 1, &ylo, &yhi);
    if (circle_r > 0) {
        xlo = fmin(xlo, -circle_r);
        xhi = fmax(xhi, circle_r);
        ylo = fmin(ylo, -circle_r);
        yhi = fmax(yhi, circle_r);
    }
    if (equal) {
        double m = fmax(fmax(fabs(xlo), fabs(xhi)), fmax(fabs(ylo), fabs(yhi))) * 1.05;
        if (!(m > 0))
            m = 1;
        api_axis_nice(&p.y, -m, m, 7);
        double side = fmin(p.w, p.h);
        p.w = p.h = side;
        p.x = p.y;
    } else {
        api_axis_nice(&p.x, xlo, xhi, 7);
        api_axis_nice(&p.y, ylo, yhi, 6);
    }
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, subtitle);
    api_svg_axes(&s, &p, xt, yt);
    if (circle_r > 0) {
        double cx[181], cy[181];
        for (int i = 0; i <= 180; i++) {
            cx[i] = circle_r * cos(i * 2 * CORE_PI / 180);
            cy[i] = circle_r * sin(i * 2 * CORE_PI / 180);
        }
        api_style cs = {"#444444", 1.4, "6 3", NULL, 0};
        api_svg_clip_begin(&s, &p, "clearance", NULL, NULL);
        api_svg_polyline(&s, &p, 181, cx, cy, &cs, 0);
        api_svg_group_end(&s);
        api_style cl = cs;
        api_legend_add(&lg, "clearance", &cl, API_MARKER_NONE, NULL);
    }
    xy_draw(&s, &p, pl, "data");
    /* square panels (orbits) leave room: the legend goes next to the panel */
    api_svg_legend(&s, &lg, equal ? p.x0 + p.w + 16 : API_SVG_WIDTH - 6 - lw, R_Y0, lw, p.h);
    return api_svg_end(&s, svg, err);
}

/* What ran: "at 300 rpm", or for a run-up / run-down "(ramp 300\xE2\x86\x92500 rpm)". */
static void speed_of(const cJSON *res, char *out, size_t n)
{
    double a = api_json_num(res, "speed_rpm"), b = api_json_num(res, "speed_end_rpm");
    if (isfinite(b) && b > 0)
        snprintf(out, n, "(ramp %.5g\xE2\x86\x92%.5g rpm)", a, b);
    else
        snprintf(out, n, "at %.5g rpm", a);
}

static void subtitle_of(const api_plot_in *in, const char *what, char *out, size_t n)
{
    snprintf(out, n, "%.100s%s%.120s", in->unit->name, in->unit->name[0] ? " \xC2\xB7 " : "", what);
}

/* ---- transient ------------------------------------------------------------------------ */

/* What the transient's plots read from its result: the series, the Poincare points, what ran
 * and the turbine's clearance. */
typedef struct transient_doc {
    const cJSON *series, *t, *pts, *ppts;
    size_t ns;    /* samples of the series */
    char ran[64]; /* "at 300 rpm" */
    double clear; /* turbine clearance, m (NAN: none) */
} transient_doc;

static core_code read_transient(const api_plot_in *in, transient_doc *d, core_err *err)
{
    const cJSON *res = in->result;
    const cJSON *series = api_json_obj(res, "series"), *po = api_json_obj(res, "poincare");
    if (!series || !po)
        return api_plot_bad_result(err, "series / poincare");
    d->series = series;
    d->t = api_json_arr(series, "t");
    d->pts = api_json_arr(series, "points");
    d->ppts = api_json_arr(po, "points");
    d->ns = api_json_len(d->t);
    speed_of(res, d->ran, sizeof d->ran);
    const cJSON *tu = api_json_obj(res, "turbine");
    d->clear = tu ? api_json_num(tu, "clearance") : NAN;
    return CORE_OK;
}

/* "orbit" (orbit 1) or "poincare" (0): every point's x-y, the clearance circle with the
 * turbine. */
static core_code transient_xy(const api_plot_in *in, int orbit, char **svg, core_err *err)
{
    transient_doc d;
    if (read_transient(in, &d, err) != CORE_OK)
        return CORE_E_INVALID;
    const cJSON *pts = d.pts, *ppts = d.ppts;
    const char *ran = d.ran;
    double clear = d.clear;
    char title[160], sub[256], xt[64], yt[64];
    xy_plot pl = {0};
    core_code rc = CORE_OK;
    size_t k = 0;
    const cJSON *e;
    const cJSON *list = orbit ? pts : ppts;
    cJSON_ArrayForEach(e, list)
    {
        const cJSON *x = api_json_arr(e, "x"), *y = api_json_arr(e, "y");
        size_t n = api_json_len(x);
        const char *name = api_json_str(e, "name");
        xy_series *s = xy_add(&pl, name ? name : "point", n, api_color(API_FAMILY_SERIES, k++),
                              orbit, orbit ? API_MARKER_NONE : API_MARKER_CIRCLE, 3.0);
        if (!s)
            break;
        api_json_fill(x, n, s->x);
        api_json_fill(y, n, s->y);
    }
    double f = 1;
    double cm = isfinite(clear) ? clear : 0;
    const char *pre = xy_scale(&pl, 0, cm, &f);
    for (size_t j = 0; j < pl.n; j++)
        for (size_t i = 0; i < pl.s[j].n; i++)
            pl.s[j].y[i] *= f;
    snprintf(xt, sizeof xt, "x (%sm)", pre);
    snprintf(yt, sizeof yt, "y (%sm)", pre);
    snprintf(title, sizeof title, "%s %s", orbit ? "Orbits" : "Poincar\xC3\xA9 map", ran);
    subtitle_of(in,
                orbit ? "last revolutions of the run"
                      : "at the unbalance phase, 2\xCF\x80 per revolution",
                sub, sizeof sub);
    /* the clearance circle belongs to the turbine: drawn when the turbine is shown */
    int has_turb = 0;
    cJSON_ArrayForEach(e, list)
    {
        const char *name = api_json_str(e, "name");
        has_turb |= name && strcmp(name, "turbine") == 0;
    }
    rc = xy_render(&pl, title, sub, xt, yt, 1, has_turb && isfinite(clear) ? clear * f : 0, svg,
                   err);
    xy_free(&pl);
    return rc;
}

/* "phase": x' against x of the first point, its Poincare points marked. */
static core_code transient_phase(const api_plot_in *in, char **svg, core_err *err)
{
    transient_doc d;
    if (read_transient(in, &d, err) != CORE_OK)
        return CORE_E_INVALID;
    const cJSON *pts = d.pts, *ppts = d.ppts;
    const char *ran = d.ran;
    char title[160], sub[256], xt[64], yt[64];
    xy_plot pl = {0};
    core_code rc = CORE_OK;
    const cJSON *p0 = pts ? pts->child : NULL;
    if (!p0) {
        rc = api_plot_bad_result(err, "series points");
        goto done;
    }
    const cJSON *x = api_json_arr(p0, "x"), *v = api_json_arr(p0, "vx");
    const char *name = api_json_str(p0, "name");
    size_t n = api_json_len(x);
    xy_series *s =
        xy_add(&pl, "trajectory", n, api_color(API_FAMILY_SERIES, 0), 1, API_MARKER_NONE, 0);
    const cJSON *pp0 = ppts ? ppts->child : NULL;
    size_t np = pp0 ? api_json_len(api_json_arr(pp0, "x")) : 0;
    xy_series *s2 = xy_add(&pl, "Poincar\xC3\xA9 points", np, "#d62728", 0, API_MARKER_CIRCLE, 4.0);
    if (!s || !s2) {
        rc = core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
        goto done;
    }
    api_json_fill(x, n, s->x);
    api_json_fill(v, n, s->y);
    if (pp0) {
        api_json_fill(api_json_arr(pp0, "x"), np, s2->x);
        api_json_fill(api_json_arr(pp0, "vx"), np, s2->y);
    }
    double fx = 1, fv = 1;
    const char *px = xy_scale(&pl, 0, 0, &fx);
    const char *pv = xy_scale(&pl, 1, 0, &fv);
    snprintf(xt, sizeof xt, "x (%sm)", px);
    snprintf(yt, sizeof yt, "x\xE2\x80\xB2 (%sm/s)", pv);
    snprintf(title, sizeof title, "Phase portrait of %.60s %s", name ? name : "point", ran);
    subtitle_of(in, "x\xE2\x80\xB2 from the samples by central differences", sub, sizeof sub);
    rc = xy_render(&pl, title, sub, xt, yt, 0, 0, svg, err);
done:
    xy_free(&pl);
    return rc;
}

/* "time-series": two panels, the points' x (top) and the contact force (bottom). */
static core_code transient_series(const api_plot_in *in, char **svg, core_err *err)
{
    transient_doc d;
    if (read_transient(in, &d, err) != CORE_OK)
        return CORE_E_INVALID;
    const cJSON *series = d.series, *t = d.t, *pts = d.pts;
    size_t ns = d.ns;
    const char *ran = d.ran;
    char title[160], sub[256], yt[64];
    xy_plot pl = {0};
    core_code rc = CORE_OK;
    size_t k = 0;
    const cJSON *e;
    double *tt = core_malloc((ns ? ns : 1) * sizeof *tt);
    double *fc = core_malloc((ns ? ns : 1) * sizeof *fc);
    if (!tt || !fc) {
        core_free(tt);
        core_free(fc);
        rc = core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
        goto done;
    }
    api_json_fill(t, ns, tt);
    api_json_fill(api_json_arr(series, "contact_force"), ns, fc);
    cJSON_ArrayForEach(e, pts)
    {
        const char *name = api_json_str(e, "name");
        char lab[72];
        snprintf(lab, sizeof lab, "%.60s x", name ? name : "point");
        xy_series *s =
            xy_add(&pl, lab, ns, api_color(API_FAMILY_SERIES, k++), 1, API_MARKER_NONE, 0);
        if (!s)
            break;
        memcpy(s->x, tt, ns * sizeof *tt);
        api_json_fill(api_json_arr(e, "x"), ns, s->y);
    }
    double f = 1;
    const char *pre = xy_scale(&pl, 1, 0, &f);
    api_legend lg;
    xy_legend(&lg, &pl);
    double lw = api_legend_width(&lg, 110, 190);
    double W = API_SVG_WIDTH - R_X0 - 16 - lw - 6, H = (API_SVG_HEIGHT - R_Y0 - 90) / 2;
    api_panel p1 = {.x0 = R_X0, .y0 = R_Y0, .w = W, .h = H};
    api_panel p2 = {.x0 = R_X0, .y0 = R_Y0 + H + 40, .w = W, .h = H};
    double lo, hi, flo = INFINITY, fhi = -INFINITY;
    xy_range(&pl, 0, &lo, &hi);
    if (ns)
        lo = tt[0], hi = tt[ns - 1];
    api_axis_nice(&p1.x, lo, hi, 7);
    p1.x.lo = lo;
    p1.x.hi = hi > lo ? hi : lo + 1;
    p2.x = p1.x;
    double ylo, yhi;
    xy_range(&pl, 1, &ylo, &yhi);
    api_axis_nice(&p1.y, ylo, yhi, 5);
    for (size_t i = 0; i < ns; i++)
        if (isfinite(fc[i])) {
            flo = fmin(flo, fc[i]);
            fhi = fmax(fhi, fc[i]);
        }
    double ff = 1;
    const char *fpre = "";
    if (fhi > 0)
        api_si_prefix(fhi, &ff, &fpre);
    for (size_t i = 0; i < ns; i++)
        fc[i] *= ff;
    api_axis_nice(&p2.y, 0, fhi > 0 ? fhi * ff : 1, 4);
    snprintf(title, sizeof title, "Time series %s", ran);
    subtitle_of(in, "displacements (top) and contact force (bottom)", sub, sizeof sub);
    snprintf(yt, sizeof yt, "x (%sm)", pre);
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_svg_axes(&s, &p1, NULL, yt);
    xy_draw(&s, &p1, &pl, "displacement");
    snprintf(yt, sizeof yt, "contact force (%sN)", fpre);
    api_svg_axes(&s, &p2, "time (s)", yt);
    api_svg_clip_begin(&s, &p2, "contact-force", NULL, NULL);
    api_style st = {"#b03030", 1.6, NULL, NULL, 0};
    api_svg_polyline(&s, &p2, ns, tt, fc, &st, 0);
    api_svg_group_end(&s);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, R_Y0, lw, H);
    rc = api_svg_end(&s, svg, err);
    core_free(tt);
    core_free(fc);
done:
    xy_free(&pl);
    return rc;
}

/* ---- bifurcation ---------------------------------------------------------------------- */

static core_code
plot_bifurcation(const api_plot_in *in, const char *plot, char **svg, core_err *err)
{
    const cJSON *sp = api_json_arr(in->result, "speeds");
    if (!sp)
        return api_plot_bad_result(err, "speeds array");
    size_t n = api_json_len(sp), total = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, sp) total += api_json_len(api_json_arr(api_json_obj(e, "poincare"), "x"));
    xy_plot pl = {0};
    char title[160], sub[256];
    core_code rc;
    if (strcmp(plot, "bifurcation") == 0) {
        xy_series *s = xy_add(&pl, "Poincar\xC3\xA9 points (x)", total,
                              api_color(API_FAMILY_SERIES, 0), 0, API_MARKER_CIRCLE, 1.6);
        if (!s) {
            rc = core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
            goto done;
        }
        size_t j = 0;
        cJSON_ArrayForEach(e, sp)
        {
            double rpm = api_json_num(e, "speed_rpm");
            const cJSON *x = api_json_arr(api_json_obj(e, "poincare"), "x");
            const cJSON *v;
            cJSON_ArrayForEach(v, x)
            {
                if (j >= total)
                    break;
                s->x[j] = rpm;
                s->y[j++] = cJSON_IsNumber(v) ? v->valuedouble : NAN;
            }
        }
        snprintf(title, sizeof title, "Bifurcation diagram (%zu speeds)", n);
        subtitle_of(in, "turbine x at the unbalance phase / clearance", sub, sizeof sub);
        rc = xy_render(&pl, title, sub, "speed (rpm)", "x / clearance", 0, 0, svg, err);
    } else {
        xy_series *f = xy_add(&pl, "max contact force", n, api_color(API_FAMILY_SERIES, 0), 1,
                              API_MARKER_CIRCLE, 3.0);
        size_t nb = 0;
        cJSON_ArrayForEach(e, sp) nb +=
            cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "backward_whirl"));
        xy_series *b =
            nb ? xy_add(&pl, "backward whirl", nb, "#d62728", 0, API_MARKER_SQUARE, 5.0) : NULL;
        if (!f || (nb && !b)) {
            rc = core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
            goto done;
        }
        size_t i = 0, jb = 0;
        cJSON_ArrayForEach(e, sp)
        {
            f->x[i] = api_json_num(e, "speed_rpm");
            f->y[i] = api_json_num(e, "max_contact_force");
            if (b && cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "backward_whirl"))) {
                b->x[jb] = f->x[i];
                b->y[jb++] = f->y[i];
            }
            i++;
        }
        double fy = 1;
        const char *pre = xy_scale(&pl, 1, 0, &fy);
        char yt[64];
        snprintf(yt, sizeof yt, "max contact force (%sN)", pre);
        snprintf(title, sizeof title, "Maximum contact force against speed");
        subtitle_of(in, "over the collected revolutions at each speed", sub, sizeof sub);
        rc = xy_render(&pl, title, sub, "speed (rpm)", yt, 0, 0, svg, err);
    }
done:
    xy_free(&pl);
    return rc;
}

/* ---- reduction ------------------------------------------------------------------------ */

core_code api_plot_reduction_frequencies(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *sp = api_json_arr(in->result, "speeds");
    if (!sp)
        return api_plot_bad_result(err, "speeds array");
    size_t n = api_json_len(sp), nm = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, sp)
    {
        size_t m = api_json_len(api_json_arr(e, "modes"));
        nm = m > nm ? m : nm;
    }
    if (nm > R_MAX_SERIES / 2)
        nm = R_MAX_SERIES / 2;
    xy_plot pl = {0};
    core_code rc = CORE_OK;
    for (size_t j = 0; j < nm; j++) {
        char lab[72];
        snprintf(lab, sizeof lab, "mode %zu full", j + 1);
        const char *c = api_color(API_FAMILY_SERIES, j);
        xy_series *f = xy_add(&pl, lab, n, c, 1, API_MARKER_NONE, 0);
        snprintf(lab, sizeof lab, "mode %zu reduced", j + 1);
        xy_series *r = xy_add(&pl, lab, n, c, 0, API_MARKER_DIAMOND, 4.5);
        if (!f || !r) {
            rc = core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
            goto done;
        }
        size_t i = 0;
        cJSON_ArrayForEach(e, sp)
        {
            const cJSON *m = cJSON_GetArrayItem(api_json_arr(e, "modes"), (int)j);
            f->x[i] = r->x[i] = api_json_num(e, "speed_rpm");
            f->y[i] = api_json_num(api_json_obj(m, "full"), "natural_freq_hz");
            r->y[i] = api_json_num(api_json_obj(m, "reduced"), "natural_freq_hz");
            i++;
        }
    }
    char title[160], sub[256];
    snprintf(title, sizeof title, "Full vs reduced natural frequencies (%.20s)",
             api_json_str(in->result, "method") ? api_json_str(in->result, "method") : "");
    const cJSON *me = api_json_obj(in->result, "max_abs_error");
    char what[120];
    snprintf(what, sizeof what, "largest error: natural frequency %.3g %%, damping ratio %.3g %%",
             100 * api_json_num(me, "natural_freq"), 100 * api_json_num(me, "damping_ratio"));
    subtitle_of(in, what, sub, sizeof sub);
    rc = xy_render(&pl, title, sub, "speed (rpm)", "natural frequency (Hz)", 0, 0, svg, err);
done:
    xy_free(&pl);
    return rc;
}

core_code api_plot_orbit(const api_plot_in *in, char **svg, core_err *err)
{
    return transient_xy(in, 1, svg, err);
}

core_code api_plot_poincare(const api_plot_in *in, char **svg, core_err *err)
{
    return transient_xy(in, 0, svg, err);
}

core_code api_plot_phase(const api_plot_in *in, char **svg, core_err *err)
{
    return transient_phase(in, svg, err);
}

core_code api_plot_time_series(const api_plot_in *in, char **svg, core_err *err)
{
    return transient_series(in, svg, err);
}

/* The bifurcation's two plots share their reader: told the plot by name. */
core_code api_plot_bifurcation(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_bifurcation(in, "bifurcation", svg, err);
}

core_code api_plot_contact_force(const api_plot_in *in, char **svg, core_err *err)
{
    return plot_bifurcation(in, "contact-force", svg, err);
}

/* ---- CSV ------------------------------------------------------------------------------ */

core_code api_csv_transient(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *e;
    const cJSON *se = api_json_obj(res, "series");
    const cJSON *t = api_json_arr(se, "t"), *pts = api_json_arr(se, "points");
    if (!t || !pts)
        return api_plot_bad_result(err, "series");
    static const char *const cols[] = {"radius", "contact_force", "slip_speed", "whirl"};
    static const char *const head[] = {"radius_m", "contact_force_n", "slip_speed_m_s",
                                       "whirl_m2_s"};
    api_buf_puts(&b, "t_s");
    for (size_t c = 0; c < 4; c++) {
        api_buf_puts(&b, ",");
        api_buf_puts(&b, head[c]);
    }
    cJSON_ArrayForEach(e, pts)
    {
        char h[96];
        const char *name = api_json_str(e, "name");
        snprintf(h, sizeof h, "%.60s x_m", name ? name : "point");
        api_buf_puts(&b, ",");
        api_buf_csv(&b, h);
        snprintf(h, sizeof h, "%.60s y_m", name ? name : "point");
        api_buf_puts(&b, ",");
        api_buf_csv(&b, h);
    }
    api_buf_puts(&b, "\r\n");
    /* one cursor per column: 4 series columns, then x and y of every point */
    size_t n_pts = (size_t)cJSON_GetArraySize(pts), n_cur = 4 + 2 * n_pts;
    const cJSON **cur = core_malloc(n_cur * sizeof *cur);
    if (!cur) {
        api_buf_fini(&b);
        return core_err_set(err, CORE_E_NOMEM, "csv", "out of memory");
    }
    for (size_t c = 0; c < 4; c++)
        cur[c] = api_json_first(api_json_arr(se, cols[c]));
    size_t j = 4;
    cJSON_ArrayForEach(e, pts)
    {
        cur[j++] = api_json_first(api_json_arr(e, "x"));
        cur[j++] = api_json_first(api_json_arr(e, "y"));
    }
    const cJSON *tv;
    cJSON_ArrayForEach(tv, t)
    {
        if (b.code != CORE_OK)
            break; /* over the cap: stop the work, not just the output */
        if (cJSON_IsNumber(tv))
            api_buf_exact(&b, tv->valuedouble);
        for (size_t c = 0; c < n_cur; c++)
            api_csv_cell(&b, api_csv_next(&cur[c]));
        api_buf_puts(&b, "\r\n");
    }
    core_free(cur);
    return api_buf_take(&b, csv, "csv", err);
}

core_code api_csv_bifurcation(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *e;
    const cJSON *sp = api_json_arr(res, "speeds");
    if (!sp)
        return api_plot_bad_result(err, "speeds array");
    api_buf_puts(&b, "speed_rpm,classification,period,max_contact_force_n,contact_fraction,"
                     "backward_whirl,section,x_over_clearance,y_over_clearance\r\n");
    cJSON_ArrayForEach(e, sp)
    {
        const cJSON *po = api_json_obj(e, "poincare");
        const cJSON *xa = api_json_arr(po, "x"), *ya = api_json_arr(po, "y");
        int n = xa ? cJSON_GetArraySize(xa) : 0;
        const cJSON *cx = api_json_first(xa), *cy = api_json_first(ya);
        for (int k = 0; k < (n ? n : 1) && b.code == CORE_OK; k++) {
            api_buf_exact(&b, api_json_num(e, "speed_rpm"));
            api_buf_puts(&b, ",");
            api_buf_csv(&b, api_json_str(e, "classification"));
            api_csv_cell(&b, api_json_num(e, "period"));
            api_csv_cell(&b, api_json_num(e, "max_contact_force"));
            api_csv_cell(&b, api_json_num(e, "contact_fraction"));
            api_buf_puts(&b, cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "backward_whirl"))
                                 ? ",true"
                                 : ",false");
            if (n) {
                api_csv_cell(&b, (double)(k + 1));
                api_csv_cell(&b, api_csv_next(&cx));
                api_csv_cell(&b, api_csv_next(&cy));
            } else {
                api_buf_puts(&b, ",,,");
            }
            api_buf_puts(&b, "\r\n");
        }
    }
    return api_buf_take(&b, csv, "csv", err);
}

core_code api_csv_reduction(const cJSON *res, char **csv, core_err *err)
{
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    const cJSON *e;
    const cJSON *sp = api_json_arr(res, "speeds");
    if (!sp)
        return api_plot_bad_result(err, "speeds array");
    api_buf_puts(&b, "speed_rpm,mode,whirl,full_natural_freq_hz,full_freq_hz,"
                     "full_damping_ratio,reduced_natural_freq_hz,reduced_freq_hz,"
                     "reduced_damping_ratio,error_natural_freq,error_damped_freq,"
                     "error_damping_ratio\r\n");
    cJSON_ArrayForEach(e, sp)
    {
        const cJSON *m;
        cJSON_ArrayForEach(m, api_json_arr(e, "modes"))
        {
            const cJSON *f = api_json_obj(m, "full"), *r = api_json_obj(m, "reduced"),
                        *er = api_json_obj(m, "error");
            api_buf_exact(&b, api_json_num(e, "speed_rpm"));
            api_csv_cell(&b, api_json_num(m, "index"));
            api_buf_puts(&b, ",");
            api_buf_csv(&b, api_json_str(m, "whirl"));
            api_csv_cell(&b, api_json_num(f, "natural_freq_hz"));
            api_csv_cell(&b, api_json_num(f, "freq_hz"));
            api_csv_cell(&b, api_json_num(f, "damping_ratio"));
            api_csv_cell(&b, api_json_num(r, "natural_freq_hz"));
            api_csv_cell(&b, api_json_num(r, "freq_hz"));
            api_csv_cell(&b, api_json_num(r, "damping_ratio"));
            api_csv_cell(&b, api_json_num(er, "natural_freq"));
            api_csv_cell(&b, api_json_num(er, "damped_freq"));
            api_csv_cell(&b, api_json_num(er, "damping_ratio"));
            api_buf_puts(&b, "\r\n");
        }
    }
    return api_buf_take(&b, csv, "csv", err);
}

/* api/plot/sweep.c — plots and table of a sweep result (api/analysis/sweep/sweep_result.c shapes):
 *   "stability-map" (B Figs 11-14, D Figs 4-7; two parameters only: a one-parameter sweep has
 *     no second axis, its lines are "sweep-lines"): one cell per grid point, coloured by the
 * stability margin max Re(lambda) on a diverging scale (blue stable, white at 0, red unstable; each
 * side scaled to its own extreme, the legend's colour bar gives both), points without a stationary
 * point dark grey, invalid points light grey, and the stability boundary (edges between stable and
 * not stable cells) drawn heavy. "sweep-lines": the margin, the chosen frequencies and, for static
 * sweeps, the rotor displacement e' against the first parameter, in stacked panels; with two
 * parameters one line per value of the second (at most 6, spread evenly; lowest frequency only).
 * Both render from the stored result alone. Axes are titled with the parameter's name and
 * unit ("generator rim offset (m)", param_label), the CSV keeps the JSON Pointers. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/buf.h"
#include "api/limits.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/mem.h"

#define M_STABLE_RGB   0x2166ac /* deep end of the stable side */
#define M_UNSTABLE_RGB 0xb2182b /* deep end of the unstable side */
#define M_NOSTAT       "#4d4d4d"
#define M_INVALID      "#d9d9d9"
#define M_BOUNDARY     "#000000"
#define L_MAX_FREQ     API_SWEEP_MAX_MODES

/* The grid of a result: values of both axes, n0 x n1, the points array. */
typedef struct grid {
    size_t n0, n1;
    double *v0, *v1; /* owned */
    const cJSON *points;
    char name0[API_PTR_MAX + 8], name1[API_PTR_MAX + 8];
    char label0[API_PTR_MAX + 40], label1[API_PTR_MAX + 40]; /* "name (unit)" for axes */
    int is_static;
} grid;

/* Units of the unit document's numeric members by member name (the schema in
 * api/openapi.yaml, UnitDocument); a name not listed gets no unit. */
static const char *member_unit(const char *parent, const char *key)
{
    static const char *const metre[] = {"z",
                                        "hub_z",
                                        "rim_offset",
                                        "rim_height",
                                        "air_gap",
                                        "length",
                                        "diameter",
                                        "radius",
                                        "clearance",
                                        "radial_clearance",
                                        "inner_diameter",
                                        "outer_diameter",
                                        "pivot_offset",
                                        "eccentricity",
                                        NULL};
    for (size_t i = 0; metre[i]; i++)
        if (strcmp(key, metre[i]) == 0)
            return "m";
    if ((strcmp(key, "x") == 0 || strcmp(key, "y") == 0) &&
        strcmp(parent, "stator_eccentricity") == 0)
        return "m";
    if ((strcmp(key, "x") == 0 || strcmp(key, "y") == 0) && strcmp(parent, "lateral_force") == 0)
        return "N";
    if (strcmp(key, "k") == 0 || strcmp(key, "k_radial") == 0 || strcmp(key, "k_tangential") == 0 ||
        strcmp(key, "contact_stiffness") == 0)
        return "N/m";
    if (strcmp(key, "c") == 0)
        return "N\xC2\xB7s/m";
    if (strcmp(key, "m") == 0 || strcmp(key, "mass") == 0)
        return "kg";
    if (strcmp(key, "Jp") == 0 || strcmp(key, "Jt") == 0)
        return "kg\xC2\xB7m\xC2\xB2";
    if (strcmp(key, "E") == 0)
        return "Pa";
    if (strcmp(key, "rho") == 0)
        return "kg/m\xC2\xB3";
    if (strcmp(key, "viscosity") == 0)
        return "Pa\xC2\xB7s";
    if (strcmp(key, "force") == 0)
        return "N";
    if (strcmp(key, "mass_proportional") == 0)
        return "1/s";
    if (strcmp(key, "stiffness_proportional") == 0)
        return "s";
    size_t n = strlen(key);
    if (n > 4 && strcmp(key + n - 4, "_rpm") == 0)
        return "rpm";
    if (n > 4 && strcmp(key + n - 4, "_deg") == 0)
        return "\xC2\xB0";
    return NULL;
}

/* A readable name for a JSON Pointer into the unit: "/generator/rim_offset" -> "generator rim
 * offset (m)", "/bearings/0/k/0/1" -> "bearing 1 k xy (N/m)", "/rigid_bodies/0/z" -> "rigid
 * body 1 z (m)"; "+ n linked" when more pointers move with it. */
static void param_label(const char *ptr, size_t n_more, char *out, size_t n)
{
    char tok[8][48];
    size_t nt = 0;
    for (const char *t = ptr[0] == '/' ? ptr + 1 : ptr; *t && nt < 8;) {
        size_t len = strcspn(t, "/");
        snprintf(tok[nt++], sizeof tok[0], "%.*s", (int)(len < 47 ? len : 47), t);
        t += len + (t[len] == '/');
    }
    char words[API_PTR_MAX + 40] = "";
    const char *key = "", *parent = "";
    size_t used = 0;
    for (size_t i = 0; i < nt; i++) {
        const char *t = tok[i];
        int idx = t[0] >= '0' && t[0] <= '9';
        char w[64];
        if (idx && i + 1 < nt && tok[i + 1][0] >= '0' && tok[i + 1][0] <= '9' && i + 2 == nt) {
            /* a 2 x 2 matrix entry: xx, xy, yx, yy */
            snprintf(w, sizeof w, "%c%c", t[0] == '0' ? 'x' : 'y',
                     tok[i + 1][0] == '0' ? 'x' : 'y');
            i++;
        } else if (idx) {
            continue; /* the index went with its array's name */
        } else if (i + 1 < nt && tok[i + 1][0] >= '0' && tok[i + 1][0] <= '9' &&
                   (strcmp(t, "bearings") == 0 || strcmp(t, "rigid_bodies") == 0 ||
                    strcmp(t, "sections") == 0)) {
            const char *one = t[0] == 'b' ? "bearing" : t[0] == 'r' ? "rigid body" : "section";
            snprintf(w, sizeof w, "%s %ld", one, strtol(tok[i + 1], NULL, 10) + 1);
        } else {
            if (strcmp(t, "shaft") == 0 || strcmp(t, "materials") == 0)
                continue; /* "section 2 length" says it */
            snprintf(w, sizeof w, "%s", t);
            for (char *c = w; *c; c++)
                if (*c == '_')
                    *c = ' ';
            parent = key;
            key = t;
        }
        used += (size_t)snprintf(words + used, used < sizeof words ? sizeof words - used : 0,
                                 "%s%s", used ? " " : "", w);
        if (used >= sizeof words)
            break;
    }
    const char *unit = member_unit(parent, key);
    char more[32] = "";
    if (n_more)
        snprintf(more, sizeof more, " + %zu linked", n_more);
    if (unit)
        snprintf(out, n, "%.*s (%s)%s", (int)(n > 60 ? n - 60 : 1), words, unit, more);
    else
        snprintf(out, n, "%.*s%s", (int)(n > 60 ? n - 60 : 1), words, more);
}

static void param_name(const cJSON *p, char *out, size_t n, char *label, size_t nl)
{
    const char *s = api_json_str(p, "pointer");
    const cJSON *pl = api_json_arr(p, "pointers");
    if (!s && pl && cJSON_IsString(cJSON_GetArrayItem(pl, 0)))
        s = cJSON_GetArrayItem(pl, 0)->valuestring;
    int more = pl && cJSON_GetArraySize(pl) > 1;
    snprintf(out, n, "%s%s", s ? s : "parameter", more ? " (+ linked)" : "");
    param_label(s ? s : "parameter", more ? (size_t)cJSON_GetArraySize(pl) - 1 : 0, label, nl);
}

static core_code read_grid(const cJSON *res, grid *g, core_err *err)
{
    memset(g, 0, sizeof *g);
    const cJSON *params = api_json_arr(res, "parameters");
    const cJSON *shape = api_json_arr(res, "shape");
    g->points = api_json_arr(res, "points");
    if (!params || !shape || !g->points || cJSON_GetArraySize(shape) != 2)
        return api_plot_bad_result(err, "sweep parameters, shape and points");
    double a = cJSON_GetArrayItem(shape, 0)->valuedouble;
    double b = cJSON_GetArrayItem(shape, 1)->valuedouble;
    if (!(a >= 1 && b >= 1 && a * b <= API_SWEEP_MAX_POINTS) ||
        (double)cJSON_GetArraySize(g->points) != a * b)
        return api_plot_bad_result(err, "a sweep grid matching its points");
    g->n0 = (size_t)a;
    g->n1 = (size_t)b;
    const cJSON *p0 = cJSON_GetArrayItem(params, 0), *p1 = cJSON_GetArrayItem(params, 1);
    g->v0 = api_json_numbers(api_json_arr(p0, "values"), g->n0, err);
    g->v1 = api_json_numbers(p1 ? api_json_arr(p1, "values") : NULL, g->n1, err);
    if (!g->v0 || !g->v1) {
        core_free(g->v0);
        core_free(g->v1);
        g->v0 = g->v1 = NULL;
        return CORE_E_NOMEM;
    }
    if (!p1)
        g->v1[0] = 0.0; /* one parameter: a single row */
    param_name(p0, g->name0, sizeof g->name0, g->label0, sizeof g->label0);
    if (p1)
        param_name(p1, g->name1, sizeof g->name1, g->label1, sizeof g->label1);
    const char *an = api_json_str(res, "analysis");
    g->is_static = an && strcmp(an, "static") == 0;
    return CORE_OK;
}

static void free_grid(grid *g)
{
    core_free(g->v0);
    core_free(g->v1);
}

/* 0 stable, 1 unstable (found), 2 no stationary point, 3 invalid. */
static int cell_state(const cJSON *pt)
{
    if (!cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(pt, "valid")))
        return 3;
    if (!cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(pt, "found")))
        return 2;
    return cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(pt, "stable")) ? 0 : 1;
}

/* White -> deep colour rgb at t in [0, 1]. */
static void ramp(char out[8], unsigned rgb, double t)
{
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    unsigned c[3] = {(rgb >> 16) & 255u, (rgb >> 8) & 255u, rgb & 255u};
    for (int i = 0; i < 3; i++)
        c[i] = (unsigned)lround(255.0 + (c[i] - 255.0) * (0.12 + 0.88 * t));
    snprintf(out, 8, "#%02x%02x%02x", c[0] & 255u, c[1] & 255u, c[2] & 255u);
}

/* Edges of cell i of n values v: midpoints to the neighbours (half a spacing at the ends). */
static void cell_edges(const double *v, size_t n, size_t i, double *lo, double *hi)
{
    double d = n > 1 ? (i + 1 < n ? v[i + 1] - v[i] : v[i] - v[i - 1]) : 1.0;
    double dl = n > 1 ? (i > 0 ? v[i] - v[i - 1] : v[i + 1] - v[i]) : 1.0;
    *lo = v[i] - 0.5 * dl;
    *hi = v[i] + 0.5 * d;
}

static void minmax(const double *v, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double a, b;
        cell_edges(v, n, i, &a, &b);
        *lo = fmin(*lo, fmin(a, b));
        *hi = fmax(*hi, fmax(a, b));
    }
}

/* The colour bar of the margin max Re(lambda) at (lx, by): neg .. 0 .. pos, the stable ramp
 * below the boundary line, the unstable one above. */
static void margin_bar(api_svg *s, double lx, double by, double neg, double pos)
{
    double bh = 150, bw = 18;
    api_svg_text_px(s, lx, by - 8, 10.5, API_ANCHOR_START, "#333333", 0, 0,
                    "max Re(\xCE\xBB) (rad/s)");
    for (int t = 0; t < 30; t++) {
        double f = 1.0 - (t + 0.5) / 30.0; /* top = most unstable */
        char col[8];
        if (f >= 0.5)
            ramp(col, M_UNSTABLE_RGB, (f - 0.5) * 2);
        else
            ramp(col, M_STABLE_RGB, (0.5 - f) * 2);
        api_style cs = {NULL, 0, NULL, col, 0};
        api_svg_rect_px(s, lx, by + bh * t / 30.0, bw, bh / 30.0 + 0.3, &cs);
    }
    api_style frame = {"#555555", 0.8, NULL, NULL, 0};
    api_svg_rect_px(s, lx, by, bw, bh, &frame);
    char tl[48];
    snprintf(tl, sizeof tl, "%.3g", pos);
    api_svg_text_px(s, lx + bw + 5, by + 4, 10, API_ANCHOR_START, "#333333", 0, 0, tl);
    api_svg_text_px(s, lx + bw + 5, by + bh / 2 + 4, 10, API_ANCHOR_START, "#333333", 0, 0, "0");
    snprintf(tl, sizeof tl, "%.3g", neg);
    api_svg_text_px(s, lx + bw + 5, by + bh + 4, 10, API_ANCHOR_START, "#333333", 0, 0, tl);
    api_svg_line_px(s, lx - 3, by + bh / 2, lx + bw + 3, by + bh / 2, M_BOUNDARY, 1.6, NULL);
}

/* One renderer, long on purpose (one drawing read top to bottom — read the grid, legend, cells,
 * boundary, colour bar — whose steps share the scaled data, axes and panel; split further they
 * would pass a dozen locals around) */
core_code api_plot_stability_map(const api_plot_in *in, char **svg, core_err *err)
{
    grid g;
    core_code rc = read_grid(in->result, &g, err);
    if (rc != CORE_OK)
        return rc;
    if (!g.name1[0]) { /* api_plot_sweep_has_map says no */
        free_grid(&g);
        return core_err_set(err, CORE_E_INVALID, "plot",
                            "a one-parameter sweep has no stability map: see its sweep-lines");
    }
    size_t np = g.n0 * g.n1;
    int *st = core_malloc(np * sizeof *st);
    double *mr = core_malloc(np * sizeof *mr);
    if (!st || !mr) {
        core_free(st);
        core_free(mr);
        free_grid(&g);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    }
    double neg = 0, pos = 0;
    size_t k = 0, count[4] = {0};
    const cJSON *e;
    cJSON_ArrayForEach(e, g.points)
    {
        st[k] = cell_state(e);
        mr[k] = api_json_num(e, "max_real");
        count[st[k]]++;
        if (st[k] < 2 && isfinite(mr[k])) {
            neg = fmin(neg, mr[k]);
            pos = fmax(pos, mr[k]);
        }
        k++;
    }
    api_legend lg;
    api_legend_init(&lg);
    api_style s_bd = {M_BOUNDARY, 2.6, NULL, NULL, 0};
    char lab[72];
    snprintf(lab, sizeof lab, "stable (%zu)", count[0]);
    api_legend_add(&lg, lab, NULL, API_MARKER_SQUARE, "#4f8bc0");
    snprintf(lab, sizeof lab, "unstable (%zu)", count[1]);
    api_legend_add(&lg, lab, NULL, API_MARKER_SQUARE, "#d05a55");
    snprintf(lab, sizeof lab, "no stat. point (%zu)", count[2]);
    api_legend_add(&lg, lab, NULL, API_MARKER_SQUARE, M_NOSTAT);
    if (count[3]) {
        snprintf(lab, sizeof lab, "invalid (%zu)", count[3]);
        api_legend_add(&lg, lab, NULL, API_MARKER_SQUARE, M_INVALID);
    }
    api_legend_add(&lg, "stability boundary", &s_bd, API_MARKER_NONE, NULL);
    double lw = api_legend_width(&lg, 150, 200);

    char title[160], sub[200];
    const char *an = api_json_str(in->result, "analysis");
    snprintf(title, sizeof title, "Stability map (%s at %.4g rpm)", an ? an : "analysis",
             api_json_num(in->result, "speed_rpm"));
    snprintf(sub, sizeof sub, "%s%scolour: stability margin max Re(\xCE\xBB) (rad/s)",
             in->unit->name, in->unit->name[0] ? " \xC2\xB7 " : "");
    api_svg_fit_text(sub, 11, API_SVG_WIDTH - 40);
    api_panel p = {.x0 = 84, .y0 = 60, .h = 372};
    p.w = API_SVG_WIDTH - p.x0 - 24 - lw - 10;
    double x0, x1, y0, y1;
    minmax(g.v0, g.n0, &x0, &x1);
    minmax(g.v1, g.n1, &y0, &y1);
    api_axis_nice(&p.x, x0, x1, 7);
    api_axis_nice(&p.y, y0, y1, 7);
    /* the cells fill the plot area exactly (no loose labelling margin) */
    p.x.lo = x0;
    p.x.hi = x1;
    p.y.lo = y0;
    p.y.hi = y1;

    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_svg_axes(&s, &p, g.label0, g.label1);
    api_svg_clip_begin(&s, &p, "cells", NULL, NULL);
    for (size_t j = 0; j < g.n1; j++)
        for (size_t i = 0; i < g.n0; i++) {
            size_t c = i + g.n0 * j;
            double a0, a1, b0, b1;
            cell_edges(g.v0, g.n0, i, &a0, &a1);
            cell_edges(g.v1, g.n1, j, &b0, &b1);
            double px0 = api_panel_px(&p, a0), px1 = api_panel_px(&p, a1);
            double py0 = api_panel_py(&p, b0), py1 = api_panel_py(&p, b1);
            char col[8] = "#ffffff";
            const char *fill = col;
            if (st[c] == 3)
                fill = M_INVALID;
            else if (st[c] == 2)
                fill = M_NOSTAT;
            else if (isfinite(mr[c]) && mr[c] < 0)
                ramp(col, M_STABLE_RGB, neg < 0 ? mr[c] / neg : 0);
            else if (isfinite(mr[c]))
                ramp(col, M_UNSTABLE_RGB, pos > 0 ? mr[c] / pos : 0);
            api_style cs = {NULL, 0, NULL, fill, 0};
            /* a hair of overlap hides anti-aliasing seams between cells */
            api_svg_rect_px(&s, fmin(px0, px1) - 0.25, fmin(py0, py1) - 0.25, fabs(px1 - px0) + 0.5,
                            fabs(py1 - py0) + 0.5, &cs);
        }
    api_svg_group_end(&s);
    /* boundary: edges between a stable cell and a valid cell that is not */
    api_svg_clip_begin(&s, &p, "stability-boundary", NULL, NULL);
    for (size_t j = 0; j < g.n1; j++)
        for (size_t i = 0; i < g.n0; i++) {
            size_t c = i + g.n0 * j;
            double a0, a1, b0, b1;
            cell_edges(g.v0, g.n0, i, &a0, &a1);
            cell_edges(g.v1, g.n1, j, &b0, &b1);
            if (i + 1 < g.n0 && st[c] != 3 && st[c + 1] != 3 && (st[c] == 0) != (st[c + 1] == 0))
                api_svg_line(&s, &p, a1, b0, a1, b1, &s_bd);
            if (j + 1 < g.n1 && st[c] != 3 && st[c + g.n0] != 3 &&
                (st[c] == 0) != (st[c + g.n0] == 0))
                api_svg_line(&s, &p, a0, b1, a1, b1, &s_bd);
        }
    api_svg_group_end(&s);
    double lx = p.x0 + p.w + 14;
    double used = api_svg_legend(&s, &lg, lx, p.y0, lw, 200);
    margin_bar(&s, lx, p.y0 + used + 28, neg, pos);
    rc = api_svg_end(&s, svg, err);
    core_free(st);
    core_free(mr);
    free_grid(&g);
    return rc;
}

#define L_MAX_ROWS 6 /* lines drawn for a two-parameter result (rows spread evenly) */

/* The top panel of the sweep lines: the margin max Re(lambda) of every row drawn against the
 * first parameter, the unstable side shaded, crosses where a static point has none. */
static void margin_panel(api_svg *s,
                         api_panel *pm,
                         const grid *g,
                         const size_t *rows,
                         size_t n_rows,
                         const double *mr,
                         const int *stv,
                         const api_style *row_style)
{
    size_t n = g->n0;
    api_svg_axes(s, pm, NULL, "max Re(\xCE\xBB) (rad/s)");
    /* unstable is above zero here: a light red band there and an emphasised zero line */
    double yz = api_panel_py(pm, 0.0);
    if (yz > pm->y0) {
        api_style band = {NULL, 0, NULL, "#f6d5d0", 0.6};
        api_svg_rect_px(s, pm->x0, pm->y0, pm->w, yz - pm->y0, &band);
        api_svg_text_px(s, pm->x0 + 6, pm->y0 + 13, 10, API_ANCHOR_START, "#b03030", 0, 0,
                        "unstable (Re \xCE\xBB > 0)");
    }
    api_svg_line_px(s, pm->x0, yz, pm->x0 + pm->w, yz, "#333333", 1.4, NULL);
    size_t n_nostat = 0;
    api_svg_clip_begin(s, pm, "margin", NULL, NULL);
    for (size_t r = 0; r < n_rows; r++) {
        const double *row = mr + n * rows[r];
        api_svg_polyline(s, pm, n, g->v0, row, &row_style[r], 0);
        for (size_t i = 0; i < n; i++)
            if (stv[i + n * rows[r]] == 2) { /* no stationary point: a cross on the zero line */
                api_svg_marker(s, pm, g->v0[i], 0.0, API_MARKER_CROSS, 7, "#b03030", NULL);
                n_nostat++;
            }
    }
    api_svg_group_end(s);
    if (n_nostat) {
        char note[96];
        snprintf(note, sizeof note, "\xC3\x97 no stationary point (%zu)", n_nostat);
        api_svg_text_px(s, pm->x0 + pm->w - 6, pm->y0 + 13, 10, API_ANCHOR_END, "#b03030", 0, 0,
                        note);
    }
}

/* One renderer, long on purpose (one drawing read top to bottom — read the rows, scale, margin,
 * frequency and displacement panels — whose steps share the scaled data, axes and panel; split
 * further they would pass a dozen locals around) */
core_code api_plot_sweep_lines(const api_plot_in *in, char **svg, core_err *err)
{
    grid g;
    core_code rc = read_grid(in->result, &g, err);
    if (rc != CORE_OK)
        return rc;
    size_t n = g.n0, np = g.n0 * g.n1;
    double *v = core_malloc((2 + L_MAX_FREQ) * np * sizeof *v);
    int *stv = core_malloc(np * sizeof *stv);
    if (!v || !stv) {
        core_free(v);
        core_free(stv);
        free_grid(&g);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    }
    double *mr = v, *ed = v + np, *fr = v + 2 * np; /* fr[q * np + p] */
    /* rows drawn: all of a one-parameter sweep, else up to L_MAX_ROWS spread evenly */
    size_t rows[L_MAX_ROWS], n_rows = g.n1 < L_MAX_ROWS ? g.n1 : L_MAX_ROWS;
    for (size_t r = 0; r < n_rows; r++)
        rows[r] = n_rows > 1 ? r * (g.n1 - 1) / (n_rows - 1) : 0;
    size_t nf = 0, p = 0;
    double mlo = 0, mhi = 0, fhi = 0, ehi = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, g.points)
    {
        stv[p] = cell_state(e);
        /* without a stationary point the state at the fold is no result to draw */
        mr[p] = stv[p] < 2 ? api_json_num(e, "max_real") : NAN;
        ed[p] = stv[p] < 2 ? api_json_num(e, "rotor_displacement") : NAN;
        const cJSON *f = api_json_arr(e, "frequencies_hz");
        size_t m = f ? (size_t)cJSON_GetArraySize(f) : 0;
        if (m > L_MAX_FREQ)
            m = L_MAX_FREQ;
        nf = m > nf ? m : nf;
        for (size_t q = 0; q < L_MAX_FREQ; q++) {
            const cJSON *x = q < m ? cJSON_GetArrayItem(f, (int)q) : NULL;
            fr[q * np + p] = cJSON_IsNumber(x) && stv[p] < 2 ? x->valuedouble : NAN;
        }
        p++;
    }
    /* a two-parameter result shows the lowest frequency per row only */
    size_t nf_drawn = g.n1 > 1 && nf > 1 ? 1 : nf;
    for (size_t r = 0; r < n_rows; r++)
        for (size_t i = 0; i < n; i++) {
            size_t c = i + n * rows[r];
            if (isfinite(mr[c])) {
                mlo = fmin(mlo, mr[c]);
                mhi = fmax(mhi, mr[c]);
            }
            if (isfinite(ed[c]))
                ehi = fmax(ehi, ed[c]);
            for (size_t q = 0; q < nf_drawn; q++)
                if (isfinite(fr[q * np + c]))
                    fhi = fmax(fhi, fr[q * np + c]);
        }
    int panels = g.is_static ? 3 : 2;
    double top = 60, gap = 36, ph = (API_SVG_HEIGHT + 140 - top - 50 - gap * (panels - 1)) / panels;
    api_legend lg;
    api_legend_init(&lg);
    api_style row_style[L_MAX_ROWS];
    for (size_t r = 0; r < n_rows; r++) {
        row_style[r] = (api_style){api_color(API_FAMILY_SERIES, r), 2.0, NULL, NULL, 0};
        if (g.n1 > 1) {
            char lab[72];
            snprintf(lab, sizeof lab, "%.4g", g.v1[rows[r]]);
            api_legend_add(&lg, lab, &row_style[r], API_MARKER_NONE, NULL);
        }
    }
    double lw = g.n1 > 1 ? api_legend_width(&lg, 90, 150) : 0;
    api_panel pm = {
        .x0 = 84, .y0 = top, .w = API_SVG_WIDTH - 84 - 30 - (lw > 0 ? lw + 10 : 0), .h = ph};
    api_panel pf = pm, pe = pm;
    pf.y0 = top + ph + gap;
    pe.y0 = top + 2 * (ph + gap);
    double x0 = g.v0[0], x1 = g.v0[n - 1];
    for (size_t i = 0; i < n; i++) {
        x0 = fmin(x0, g.v0[i]);
        x1 = fmax(x1, g.v0[i]);
    }
    api_axis_nice(&pm.x, x0, x1, 7);
    pf.x = pe.x = pm.x;
    api_axis_nice(&pm.y, mlo, mhi > 0 ? mhi : 0.1 * fabs(mlo), 5);
    api_axis_nice(&pf.y, 0, fhi > 0 ? fhi : 1, 5);
    api_axis_nice(&pe.y, 0, ehi > 0 ? ehi : 1, 5);

    char title[160];
    const char *an = api_json_str(in->result, "analysis");
    snprintf(title, sizeof title, "Sweep of %.100s (%.20s at %.4g rpm)", g.label0,
             an ? an : "analysis", api_json_num(in->result, "speed_rpm"));
    api_svg_fit_text(title, 15, API_SVG_WIDTH - 40);
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT + 140, title, in->unit->name);
    margin_panel(&s, &pm, &g, rows, n_rows, mr, stv, row_style);
    api_svg_axes(&s, &pf, panels == 2 ? g.label0 : NULL,
                 nf_drawn == 1 && nf > 1 ? "lowest frequency (Hz)" : "frequency (Hz)");
    api_svg_clip_begin(&s, &pf, "frequencies", NULL, NULL);
    for (size_t r = 0; r < n_rows; r++)
        for (size_t q = 0; q < nf_drawn; q++) {
            api_style sf = g.n1 > 1
                               ? row_style[r]
                               : (api_style){api_color(API_FAMILY_SERIES, q), 1.8, NULL, NULL, 0};
            api_svg_polyline(&s, &pf, n, g.v0, fr + q * np + n * rows[r], &sf, 0);
        }
    api_svg_group_end(&s);
    if (panels == 3) {
        api_svg_axes(&s, &pe, g.label0, "e\xE2\x80\xB2 = |q_hub| / \xCE\x94R");
        api_svg_clip_begin(&s, &pe, "displacement", NULL, NULL);
        for (size_t r = 0; r < n_rows; r++) {
            api_style se = g.n1 > 1
                               ? row_style[r]
                               : (api_style){api_color(API_FAMILY_SERIES, 0), 2.0, NULL, NULL, 0};
            api_svg_polyline(&s, &pe, n, g.v0, ed + n * rows[r], &se, 0);
        }
        api_svg_group_end(&s);
    }
    if (g.n1 > 1) {
        char head[API_PTR_MAX + 40];
        snprintf(head, sizeof head, "%s", g.label1);
        api_svg_fit_text(head, 10, lw + 10);
        double lx = pm.x0 + pm.w + 10;
        api_svg_text_px(&s, lx, pm.y0 - 4, 10, API_ANCHOR_START, "#333333", 0, 0, head);
        api_svg_legend(&s, &lg, lx, pm.y0 + 2, lw, ph * 2);
    }
    rc = api_svg_end(&s, svg, err);
    core_free(v);
    core_free(stv);
    free_grid(&g);
    return rc;
}

int api_plot_sweep_has_map(const cJSON *result)
{
    const cJSON *params = api_json_arr(result, "parameters");
    return params && cJSON_GetArraySize(params) == 2;
}

int api_plot_sweep_has_lines(const cJSON *result)
{
    (void)result; /* every sweep result that parses */
    return 1;
}

core_code api_csv_sweep(const cJSON *result, char **csv, core_err *err)
{
    *csv = NULL;
    grid g;
    core_code rc = read_grid(result, &g, err);
    if (rc != CORE_OK)
        return rc;
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_csv(&b, g.name0);
    if (g.name1[0]) {
        api_buf_puts(&b, ",");
        api_buf_csv(&b, g.name1);
    }
    api_buf_puts(&b, ",valid,found,stable,max_real_rad_s,min_damping_ratio,f1_hz,"
                     "rotor_displacement,reason\n");
    size_t k = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, g.points)
    {
        size_t i = k % g.n0, j = k / g.n0;
        /* a parameter value that is not finite (null in the result) is an empty cell */
        if (isfinite(g.v0[i]))
            api_buf_num(&b, g.v0[i]);
        if (g.name1[0]) {
            api_buf_puts(&b, ",");
            if (isfinite(g.v1[j]))
                api_buf_num(&b, g.v1[j]);
        }
        int st = cell_state(e);
        const cJSON *f = api_json_arr(e, "frequencies_hz");
        const cJSON *f1 = f ? cJSON_GetArrayItem(f, 0) : NULL;
        api_buf_printf(&b, ",%d,%d,%d,", st < 3, st < 2, st == 0);
        double vals[4] = {api_json_num(e, "max_real"), api_json_num(e, "min_damping_ratio"),
                          cJSON_IsNumber(f1) ? f1->valuedouble : NAN,
                          api_json_num(e, "rotor_displacement")};
        for (int c = 0; c < 4; c++) {
            if (isfinite(vals[c]))
                api_buf_num(&b, vals[c]);
            api_buf_puts(&b, ",");
        }
        const char *why = api_json_str(e, "reason");
        if (why)
            api_buf_csv(&b, why);
        api_buf_puts(&b, "\n");
        k++;
    }
    free_grid(&g);
    return api_buf_take(&b, csv, "csv", err);
}

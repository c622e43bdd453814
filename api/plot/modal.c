/* api/plot/modal.c — plots and CSV of a modal result.
 *
 * "mode-shape": the mode's x and y real parts (the shape at phase 0, i.e. t = 0 of
 * Re(S e^{i w t})) and the orbit envelope +-a (a = orbit major semi-axis per node) against
 * z. Units are vertical, so z is the VERTICAL axis pointing DOWN (top of the shaft at the
 * top of the plot, as the machine stands); displacement is horizontal, normalised so the
 * largest translational amplitude is 1 (docs/API.md). The unit's bearings, rigid bodies,
 * generator and turbine are drawn at their z with their names on the right.
 * "mode-orbits": the whirl orbits at the nodes in an oblique 3-D view (api_plot_mode_orbits).
 * "root-locus": damping ratio against natural frequency of every mode at that speed,
 * markers by whirl, labelled with the mode index (overdamped roots only counted in a note);
 * the eigenvalues in the s-plane are api/plot/splane.c. */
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

#define M_X0   80.0
#define M_Y0   58.0
#define M_H    382.0
#define M_CW   200.0 /* most room for component labels */
#define SUBDIV 12    /* points per element on the drawn shape */

static const char *whirl_label(const char *w)
{
    return w ? w : "unknown whirl";
}

/* Orbit semi-axes of x = Re(X e^{iwt}), y = Re(Y e^{iwt}): the singular values of
 * [[Xr, -Xi], [Yr, -Yi]] — S = |X|^2 + |Y|^2, D = Xi Yr - Xr Yi,
 * a^2, b^2 = (S +- sqrt(S^2 - 4 D^2)) / 2. */
static double orbit_major(double xr, double xi, double yr, double yi)
{
    double S = xr * xr + xi * xi + yr * yr + yi * yi;
    double D = xi * yr - xr * yi;
    double disc = S * S - 4 * D * D;
    return sqrt(0.5 * (S + sqrt(disc > 0 ? disc : 0)));
}

static const char *comp_color(api_comp_kind k)
{
    switch (k) {
    case API_COMP_BEARING:
        return "#444444";
    case API_COMP_BODY:
        return "#8c564b";
    case API_COMP_GENERATOR:
        return "#7b3fa0";
    default:
        return "#2a8a3a";
    }
}

static const char *comp_kind_name(api_comp_kind k)
{
    switch (k) {
    case API_COMP_BEARING:
        return "bearing";
    case API_COMP_BODY:
        return "rigid body";
    case API_COMP_GENERATOR:
        return "generator hub";
    default:
        return "turbine";
    }
}

/* The symbol of a component on the shaft axis at (x, y) px. */
static void comp_symbol(api_svg *s, api_comp_kind k, double x, double y)
{
    const char *c = comp_color(k);
    switch (k) {
    case API_COMP_BEARING: /* a pad on each side of the journal */
        api_svg_rect_px(s, x - 16, y - 5, 8, 10, &(api_style){c, 1, NULL, "#bbbbbb", 0});
        api_svg_rect_px(s, x + 8, y - 5, 8, 10, &(api_style){c, 1, NULL, "#bbbbbb", 0});
        break;
    case API_COMP_BODY:
        api_svg_rect_px(s, x - 22, y - 4, 44, 8, &(api_style){c, 1, NULL, c, 0.55});
        break;
    case API_COMP_GENERATOR:
        api_svg_rect_px(s, x - 34, y - 7, 68, 14, &(api_style){c, 1.4, "4 2", NULL, 0});
        break;
    default:
        api_svg_marker_px(s, x, y, API_MARKER_TRIANGLE, 14, c, "#d9f0d3");
        break;
    }
}

static int cmp_z(const void *a, const void *b)
{
    const api_comp *ca = a, *cb = b;
    return ca->z < cb->z ? -1 : ca->z > cb->z ? 1 : (int)ca->kind - (int)cb->kind;
}

static void comp_label(const api_comp *c, char *lab, size_t n)
{
    snprintf(lab, n, "%s (z = %.4g m)", c->name, c->z);
}

/* Legend rows for the component kinds present, and the width their labels want. */
static double comp_legend(const api_plot_unit *u, api_legend *lg)
{
    int seen[4] = {0, 0, 0, 0};
    double w = 0;
    for (size_t i = 0; i < u->n_comp; i++) {
        const api_comp *c = &u->comp[i];
        char lab[112];
        comp_label(c, lab, sizeof lab);
        w = fmax(w, api_svg_text_width(lab, 10.5));
        if (!seen[c->kind]) {
            seen[c->kind] = 1;
            api_style st = {comp_color(c->kind), 0.7, "2 4", NULL, 0};
            api_legend_add(lg, comp_kind_name(c->kind), &st, API_MARKER_NONE, NULL);
        }
    }
    return w;
}

/* Components at their z: a faint line across the plot, the symbol on the axis, the name
 * on the right with a leader (at most label_w px wide), names pushed apart so they never
 * overlap. */
static void draw_components(api_svg *s, const api_panel *p, const api_plot_unit *u, double label_w)
{
    size_t n = u->n_comp;
    if (n == 0)
        return;
    api_comp sorted[API_PLOT_MAX_COMPONENTS];
    memcpy(sorted, u->comp, n * sizeof sorted[0]);
    qsort(sorted, n, sizeof sorted[0], cmp_z);
    double ly[API_PLOT_MAX_COMPONENTS];
    const double gap = 13, top = p->y0 + 8, bottom = p->y0 + p->h + 30;
    for (size_t i = 0; i < n; i++) {
        double py = api_panel_py(p, sorted[i].z);
        ly[i] = (isnan(py) ? top : py) + 4;
        if (i > 0 && ly[i] < ly[i - 1] + gap)
            ly[i] = ly[i - 1] + gap;
    }
    for (size_t i = n; i-- > 0;) {
        double lim = i + 1 < n ? ly[i + 1] - gap : bottom;
        if (ly[i] > lim)
            ly[i] = lim;
    }
    double px0 = api_panel_px(p, 0);
    api_svg_group_begin(s, "components");
    for (size_t i = 0; i < n; i++) {
        const api_comp *c = &sorted[i];
        double py = api_panel_py(p, c->z);
        if (isnan(py))
            continue;
        const char *col = comp_color(c->kind);
        api_svg_line_px(s, p->x0, py, p->x0 + p->w, py, col, 0.7, "2 4");
        comp_symbol(s, c->kind, px0, py);
        double lx = p->x0 + p->w + 14;
        api_svg_line_px(s, p->x0 + p->w, py, lx - 3, ly[i] - 4, col, 0.7, NULL);
        /* Shorten the name, never the position. */
        char name[sizeof c->name], lab[112], pos[40];
        snprintf(pos, sizeof pos, " (z = %.4g m)", c->z);
        snprintf(name, sizeof name, "%s", c->name);
        api_svg_fit_text(name, 10.5, label_w - api_svg_text_width(pos, 10.5));
        snprintf(lab, sizeof lab, "%s%s", name, pos);
        api_svg_text_px(s, lx, ly[i], 10.5, API_ANCHOR_START, col, 0, 0, lab);
    }
    api_svg_group_end(s);
}

/* A shaft plot (mode-shape, mode-orbits): the document, the axes with z down, the shaft line
 * and the unit's components; opens the mode's clipped group <g class="mode" data-mode="want">. */
static void shaft_begin(api_svg *s,
                        api_panel *p,
                        const api_plot_unit *u,
                        const char *title,
                        const char *sub,
                        const char *x_title,
                        double zmax,
                        double cw,
                        size_t want)
{
    api_svg_begin(s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_svg_axes(s, p, x_title, "z, down from the shaft top (m)");
    api_svg_clip_begin(s, p, "shaft", NULL, NULL);
    double p0 = api_panel_px(p, 0);
    api_svg_line_px(s, p0, api_panel_py(p, 0), p0, api_panel_py(p, zmax), "#9a9a9a", 3, NULL);
    api_svg_group_end(s);
    draw_components(s, p, u, cw);
    char idx[24];
    snprintf(idx, sizeof idx, "%zu", want);
    api_svg_clip_begin(s, p, "mode", "mode", idx);
}

/* Mode `want` (1-based) of a modal result and its shape array. */
static core_code
mode_of(const cJSON *res, size_t want, const cJSON **mo, const cJSON **shape, core_err *err)
{
    const cJSON *modes = api_json_arr(res, "modes");
    if (!modes)
        return api_plot_bad_result(err, "modes array");
    size_t n_modes = (size_t)cJSON_GetArraySize(modes);
    if (want > n_modes)
        return core_err_set(err, CORE_E_INVALID, "mode",
                            "mode %zu does not exist: the result has %zu mode%s", want, n_modes,
                            n_modes == 1 ? "" : "s");
    *mo = cJSON_GetArrayItem(modes, (int)(want - 1));
    *shape = api_json_arr(*mo, "shape");
    return *shape ? CORE_OK : api_plot_bad_result(err, "mode shape");
}

core_code api_plot_mode_shape(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *mo, *shape;
    size_t want = in->opts->mode ? in->opts->mode : 1;
    core_code rc = mode_of(in->result, want, &mo, &shape, err);
    if (rc != CORE_OK)
        return rc;
    size_t n = (size_t)cJSON_GetArraySize(shape);
    size_t nn = n ? n : 1;
    /* Per node: z, X, Y and their slopes dX/dz = ry, dY/dz = -rx (MODEL §1), complex. */
    size_t nsub = n > 1 ? (n - 1) * SUBDIV + 1 : n, ns = nsub ? nsub : 1;
    double *v = core_malloc((nn * 9 + ns * 8) * sizeof *v);
    if (!v)
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    double *z = v, *q = v + nn; /* q: 8 per node, re/im of X, Y, X', Y' */
    double *zs = v + 9 * nn, *xs = zs + ns, *ys = xs + ns, *env = ys + ns;
    double *bx = env + ns, *bz = bx + 2 * ns; /* band polygon: 2 ns points */
    size_t i = 0;
    double zmax = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, shape)
    {
        const cJSON *X = cJSON_GetObjectItemCaseSensitive(e, "x");
        const cJSON *Y = cJSON_GetObjectItemCaseSensitive(e, "y");
        const cJSON *RX = cJSON_GetObjectItemCaseSensitive(e, "rx");
        const cJSON *RY = cJSON_GetObjectItemCaseSensitive(e, "ry");
        z[i] = api_json_num(e, "z");
        double *qi = q + 8 * i;
        qi[0] = api_json_num(X, "re");
        qi[1] = api_json_num(X, "im");
        qi[2] = api_json_num(Y, "re");
        qi[3] = api_json_num(Y, "im");
        qi[4] = api_json_num(RY, "re");
        qi[5] = api_json_num(RY, "im");
        qi[6] = -api_json_num(RX, "re");
        qi[7] = -api_json_num(RX, "im");
        if (isfinite(z[i]))
            zmax = fmax(zmax, z[i]);
        i++;
    }
    /* The FE shape between nodes (api_plot_hermite), rather than straight chords. */
    size_t k = 0;
    for (size_t j = 0; j < n; j++) {
        size_t steps = j + 1 < n ? SUBDIV : 1;
        for (size_t t = 0; t < steps; t++, k++) {
            const double *a0 = q + 8 * j, *a1 = j + 1 < n ? a0 + 8 : a0;
            double h = j + 1 < n ? z[j + 1] - z[j] : 0, u = (double)t / SUBDIV;
            double f[4];
            for (int c = 0; c < 4; c++)
                f[c] = api_plot_hermite(u, h, a0[c], a0[4 + c], a1[c], a1[4 + c]);
            zs[k] = z[j] + u * h;
            xs[k] = f[0];
            ys[k] = f[2];
            env[k] = orbit_major(f[0], f[1], f[2], f[3]);
        }
    }
    for (size_t c = 0; c < in->unit->n_comp; c++)
        zmax = fmax(zmax, in->unit->comp[c].z);
    for (k = 0; k < nsub; k++) {
        bx[k] = env[k];
        bz[k] = zs[k];
        bx[2 * nsub - 1 - k] = -env[k];
        bz[2 * nsub - 1 - k] = zs[k];
    }

    const char *whirl = api_json_str(mo, "whirl");
    int fam = api_whirl_family(whirl);
    const char *cx = api_color((api_family)fam, 0), *cy = api_color((api_family)fam, 2);
    char title[160], sub[200];
    snprintf(title, sizeof title, "Mode %zu: %.4g Hz (%.4g rpm), \xCE\xB6 = %.3g, %s", want,
             api_json_num(mo, "freq_hz"), api_json_num(mo, "freq_rpm"),
             api_json_num(mo, "damping_ratio"), whirl_label(whirl));
    double speed = api_json_num(in->result, "speed_rpm");
    if (in->unit->name[0])
        snprintf(sub, sizeof sub, "%s \xC2\xB7 at %.4g rpm", in->unit->name, speed);
    else
        snprintf(sub, sizeof sub, "at %.4g rpm", speed);

    api_legend lg;
    api_legend_init(&lg);
    api_style sx = {cx, 2.2, NULL, NULL, 0}, sy = {cy, 1.8, "7 4", NULL, 0};
    api_style band = {cx, 0.8, NULL, cx, 0.13};
    api_legend_add(&lg, "x, real part", &sx, API_MARKER_CIRCLE, "#ffffff");
    api_legend_add(&lg, "y, real part", &sy, API_MARKER_NONE, NULL);
    api_legend_add(&lg, "orbit envelope", &(api_style){NULL, 0, NULL, cx, 0.25}, API_MARKER_NONE,
                   NULL);
    double cw = fmin(comp_legend(in->unit, &lg), M_CW);
    double lw = api_legend_width(&lg, 110, 170);
    /* plot | 14 px leader | component labels | 10 px | legend | 6 px */
    api_panel p = {.x0 = M_X0, .y0 = M_Y0, .h = M_H};
    p.w = API_SVG_WIDTH - M_X0 - 14 - cw - 10 - lw - 6;
    p.x = (api_axis){-1.25, 1.25, 0.5, 0, 0, 0};
    api_axis_nice(&p.y, 0, zmax > 0 ? zmax : 1, 7);
    p.y.reversed = 1;

    api_svg s;
    shaft_begin(&s, &p, in->unit, title, sub, "normalised displacement (\xE2\x80\x93)", zmax, cw,
                want);
    api_svg_polygon(&s, &p, 2 * nsub, bx, bz, &band);
    api_svg_polyline(&s, &p, nsub, ys, zs, &sy, 0);
    api_svg_polyline(&s, &p, nsub, xs, zs, &sx, 0);
    for (k = 0; k < n; k++) /* the nodes */
        if (isfinite(q[8 * k]) && isfinite(z[k]))
            api_svg_marker(&s, &p, q[8 * k], z[k], API_MARKER_CIRCLE, 4.5, cx, "#ffffff");
    api_svg_group_end(&s);

    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, M_Y0, lw, M_H);
    core_free(v);
    return api_svg_end(&s, svg, err);
}

static void locus_xy(const cJSON *mode, double *x, double *y)
{
    *x = api_json_num(mode, "natural_freq_hz");
    *y = api_json_num(mode, "damping_ratio");
}

core_code api_plot_modal_locus(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *modes = api_json_arr(in->result, "modes");
    if (!modes)
        return api_plot_bad_result(err, "modes array");
    const cJSON *od = api_json_arr(in->result, "overdamped");
    double fmax_ = 0, zlo = 0, zhi = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, modes)
    {
        double f = api_json_num(e, "natural_freq_hz"), z = api_json_num(e, "damping_ratio");
        if (isfinite(f) && isfinite(z)) {
            fmax_ = fmax(fmax_, f);
            zlo = fmin(zlo, z);
            zhi = fmax(zhi, z);
        }
    }
    const double lw = 130; /* three short rows at most */
    api_panel p = {.x0 = M_X0, .y0 = M_Y0, .w = API_SVG_WIDTH - M_X0 - 20 - lw - 6, .h = M_H};
    api_axis_nice(&p.x, 0, fmax_ > 0 ? fmax_ * 1.05 : 1, 7);
    api_axis_damping(&p.y, zlo, zhi);

    char sub[200];
    double speed = api_json_num(in->result, "speed_rpm");
    if (in->unit->name[0])
        snprintf(sub, sizeof sub, "%s \xC2\xB7 at %.4g rpm", in->unit->name, speed);
    else
        snprintf(sub, sizeof sub, "at %.4g rpm", speed);
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, "Damping against natural frequency", sub);
    api_svg_axes(&s, &p, "natural frequency (Hz)", "damping ratio \xCE\xB6 (\xE2\x80\x93)");
    api_plot_zero_line(&s, &p, 0);
    /* Overdamped roots (zeta >= 0.99) are no vibrations: they would squash the modes into
     * a corner, so they are counted in a note rather than drawn. */
    size_t n_od = od ? (size_t)cJSON_GetArraySize(od) : 0;
    if (n_od) {
        char note[96];
        snprintf(note, sizeof note, "%zu overdamped root%s (\xCE\xB6 \xE2\x89\xA5 0.99) not shown",
                 n_od, n_od == 1 ? "" : "s");
        api_svg_text_px(&s, p.x0 + p.w - 6, p.y0 + 14, 10.5, API_ANCHOR_END, "#555555", 0, 0, note);
        api_svg_reserve(&s, p.x0 + p.w - 8 - api_svg_text_width(note, 10.5), p.y0 + 2, p.x0 + p.w,
                        p.y0 + 18);
    }
    api_legend lg;
    api_legend_init(&lg);
    api_plot_modes_by_whirl(&s, &p, modes, locus_xy, &lg);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, M_Y0, lw, M_H);
    return api_svg_end(&s, svg, err);
}

/* ---- CSV ------------------------------------------------------------------------------ */

core_code api_csv_modal(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *modes = api_json_arr(res, "modes");
    if (!modes)
        return api_plot_bad_result(err, "modes array");
    double speed = api_json_num(res, "speed_rpm");
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "speed_rpm,mode,freq_hz,freq_rpm,natural_freq_hz,damping_ratio,"
                     "log_decrement,whirl,whirl_ratio\r\n");
    const cJSON *e;
    cJSON_ArrayForEach(e, modes)
    {
        if (isfinite(speed))
            api_buf_exact(&b, speed);
        api_csv_cell(&b, api_json_num(e, "index"));
        api_csv_cell(&b, api_json_num(e, "freq_hz"));
        api_csv_cell(&b, api_json_num(e, "freq_rpm"));
        api_csv_cell(&b, api_json_num(e, "natural_freq_hz"));
        api_csv_cell(&b, api_json_num(e, "damping_ratio"));
        api_csv_cell(&b, api_json_num(e, "log_decrement"));
        api_buf_puts(&b, ",");
        api_buf_csv(&b, api_json_str(e, "whirl"));
        api_csv_cell(&b, api_json_num(e, "whirl_ratio"));
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

/* ---- mode-orbits ---------------------------------------------------------------------- */

#define ORB_PTS 48   /* points per orbit ellipse */
#define ORB_KX  0.35 /* oblique view: the y axis recedes to the right ... */
#define ORB_KY  0.25 /* ... and up, foreshortened (cabinet-like projection) */

/* "mode-orbits": the mode's whirl orbit x = Re(X e^{i theta}), y = Re(Y e^{i theta}) at every
 * node, drawn in an oblique view of the horizontal plane (x across, y receding at
 * (ORB_KX, ORB_KY)) at the node's height on the vertical shaft, with the deflected centreline
 * at theta = 0 (the dots) and an arrowhead in the direction of whirl; forward orbits blue,
 * backward red (-Im(conj(X) Y) = Xi Yr - Xr Yi > 0: forward, MODEL §3). */
core_code api_plot_mode_orbits(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *mo, *shape;
    size_t want = in->opts->mode ? in->opts->mode : 1;
    core_code rc = mode_of(in->result, want, &mo, &shape, err);
    if (rc != CORE_OK)
        return rc;
    size_t n = (size_t)cJSON_GetArraySize(shape), nn = n ? n : 1;
    double *v = core_malloc((nn * 5 + 2 * (ORB_PTS + 1) + 2 * nn) * sizeof *v);
    if (!v)
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    double *z = v, *q = v + nn, *ox = q + 4 * nn, *oz = ox + ORB_PTS + 1, *cx = oz + ORB_PTS + 1;
    double *cz = cx + nn;
    double zmax = 0, amax = 0;
    size_t i = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, shape)
    {
        const cJSON *X = cJSON_GetObjectItemCaseSensitive(e, "x");
        const cJSON *Y = cJSON_GetObjectItemCaseSensitive(e, "y");
        z[i] = api_json_num(e, "z");
        q[4 * i] = api_json_num(X, "re");
        q[4 * i + 1] = api_json_num(X, "im");
        q[4 * i + 2] = api_json_num(Y, "re");
        q[4 * i + 3] = api_json_num(Y, "im");
        if (isfinite(z[i]))
            zmax = fmax(zmax, z[i]);
        double a = orbit_major(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
        if (isfinite(a))
            amax = fmax(amax, a);
        i++;
    }
    for (size_t c = 0; c < in->unit->n_comp; c++)
        zmax = fmax(zmax, in->unit->comp[c].z);
    double sc = amax > 0 ? 1 / amax : 1; /* the largest orbit reaches 1 */

    const char *whirl = api_json_str(mo, "whirl");
    char title[160], sub[200];
    snprintf(title, sizeof title, "Mode %zu orbits: %.4g Hz, \xCE\xB6 = %.3g, %s", want,
             api_json_num(mo, "freq_hz"), api_json_num(mo, "damping_ratio"), whirl_label(whirl));
    double speed = api_json_num(in->result, "speed_rpm");
    snprintf(sub, sizeof sub,
             "%.100s%sat %.4g rpm \xC2\xB7 oblique view, y receding; "
             "dots: t = 0",
             in->unit->name, in->unit->name[0] ? " \xC2\xB7 " : "", speed);
    api_legend lg;
    api_legend_init(&lg);
    const char *cf = api_color(API_FAMILY_FORWARD, 0), *cb = api_color(API_FAMILY_BACKWARD, 0);
    api_legend_add(&lg, "forward orbit", &(api_style){cf, 1.6, NULL, NULL, 0}, API_MARKER_NONE,
                   NULL);
    api_legend_add(&lg, "backward orbit", &(api_style){cb, 1.6, "5 3", NULL, 0}, API_MARKER_NONE,
                   NULL);
    api_legend_add(&lg, "centreline, t = 0", &(api_style){"#333333", 1.8, NULL, NULL, 0},
                   API_MARKER_CIRCLE, "#333333");
    double cw = fmin(comp_legend(in->unit, &lg), M_CW);
    double lw = api_legend_width(&lg, 110, 170);
    api_panel p = {.x0 = M_X0, .y0 = M_Y0, .h = M_H};
    p.w = API_SVG_WIDTH - M_X0 - 14 - cw - 10 - lw - 6;
    p.x = (api_axis){-1.5, 1.5, 0.5, 0, 0, 0};
    api_axis_nice(&p.y, 0, zmax > 0 ? zmax : 1, 7);
    p.y.lo = -0.06 * (p.y.hi - p.y.lo); /* room for the top node's orbit */
    p.y.reversed = 1;
    /* data z per px: the receding y axis goes up the page by ORB_KY px per px of x */
    double zpp = (p.y.hi - p.y.lo) / p.h, xpp = (p.x.hi - p.x.lo) / p.w;

    api_svg s;
    shaft_begin(&s, &p, in->unit, title, sub, "x + 0.35 y, normalised (\xE2\x80\x93)", zmax, cw,
                want);
    size_t nc = 0;
    for (i = 0; i < n; i++) {
        const double *a = q + 4 * i;
        if (!isfinite(z[i]) || !isfinite(a[0] + a[1] + a[2] + a[3]))
            continue;
        int fwd = a[1] * a[2] - a[0] * a[3] > 0;
        for (int t = 0; t <= ORB_PTS; t++) {
            double th = 2 * CORE_PI * t / ORB_PTS;
            double x = sc * (a[0] * cos(th) - a[1] * sin(th));
            double y = sc * (a[2] * cos(th) - a[3] * sin(th));
            ox[t] = x + ORB_KX * y;
            oz[t] = z[i] - ORB_KY * y / xpp * zpp; /* up the page is smaller z */
        }
        api_style st = {fwd ? cf : cb, 1.3, fwd ? NULL : "5 3", NULL, 0};
        api_svg_polyline(&s, &p, ORB_PTS + 1, ox, oz, &st, 0);
        /* arrowhead a quarter turn after t = 0, pointing along the whirl */
        api_style arr = {fwd ? cf : cb, 1.3, NULL, NULL, 0};
        api_svg_polyline(&s, &p, 4, ox + ORB_PTS / 4 - 3, oz + ORB_PTS / 4 - 3, &arr, 1);
        cx[nc] = ox[0];
        cz[nc++] = oz[0];
    }
    api_svg_polyline(&s, &p, nc, cx, cz, &(api_style){"#333333", 1.8, NULL, NULL, 0}, 0);
    for (i = 0; i < nc; i++)
        api_svg_marker(&s, &p, cx[i], cz[i], API_MARKER_CIRCLE, 4, "#333333", "#333333");
    api_svg_group_end(&s);
    /* the view's x and y directions, bottom left inside the plot */
    double gx = p.x0 + 16, gy = p.y0 + p.h - 16, gl = 30,
           gn = sqrt(ORB_KX * ORB_KX + ORB_KY * ORB_KY);
    api_svg_group_begin(&s, "view-axes");
    double ex[2] = {gx + gl, gx + gl * ORB_KX / gn}, ey[2] = {gy, gy - gl * ORB_KY / gn};
    for (int a = 0; a < 2; a++) {
        api_svg_line_px(&s, gx, gy, ex[a], ey[a], "#555555", 1.2, NULL);
        api_svg_arrow_px(&s, gx, gy, ex[a], ey[a], 7, "#555555");
    }
    api_svg_text_px(&s, gx + gl + 3, gy + 4, 10.5, API_ANCHOR_START, "#555555", 0, 0, "x");
    api_svg_text_px(&s, gx + gl * ORB_KX / gn + 3, gy - gl * ORB_KY / gn - 2, 10.5,
                    API_ANCHOR_START, "#555555", 0, 0, "y");
    api_svg_group_end(&s);
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, M_Y0, lw, M_H);
    core_free(v);
    return api_svg_end(&s, svg, err);
}

/* api/plot/splane.c — "s-plane": the root locus proper, the eigenvalues
 * lambda = sigma + i omega_d (MODEL §3: sigma = -zeta omega_n, omega_d = omega_n sqrt(1 - zeta^2))
 * with Re(lambda) (1/s) across and Im(lambda) (rad/s, Hz on the right) up. Roots come in
 * conjugate pairs; the one with Im(lambda) > 0 is drawn (the results' damped frequencies).
 * Re(lambda) > 0 is unstable: shaded, the imaginary axis emphasised.
 *   campbell: every tracked mode over the speeds, one thin line per mode through markers
 *             coloured by speed (a sequential scale, colour bar on the right), the mode number
 *             at its lowest-speed root.
 *   modal:    the modes at the result's speed, markers by whirl, labelled with the mode
 *             number; overdamped roots (real, "overdamped[].sigma") inside the modes' range
 *             as crosses on the real axis, those further out counted in a note. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/const.h"
#include "core/mem.h"

#define S_X0    84.0
#define S_Y0    58.0
#define S_H     382.0
#define S_BAR   90.0 /* colour bar / legend column */
#define S_MARKS 101  /* speed markers drawn per mode at most */

/* Viridis (matplotlib, perceptually uniform, readable in grey) at t in [0, 1], 5 stops. */
static void viridis(double t, char out[8])
{
    static const unsigned char st[5][3] = {
        {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    t = !(t > 0) ? 0 : t > 1 ? 1 : t;
    double u = t * 4;
    int k = u >= 4 ? 3 : (int)u;
    double f = u - k;
    unsigned c[3];
    for (int i = 0; i < 3; i++)
        c[i] = (unsigned)lround(st[k][i] + f * (st[k + 1][i] - st[k][i]));
    snprintf(out, 8, "#%02x%02x%02x", c[0] & 255u, c[1] & 255u, c[2] & 255u);
}

/* sigma, omega_d of a root from its damped frequency (Hz) and damping ratio; NAN if either is
 * missing or |zeta| >= 1. */
static void root_of(double fd, double zeta, double *re, double *im)
{
    if (!isfinite(fd) || !isfinite(zeta) || fabs(zeta) >= 1) {
        *re = *im = NAN;
        return;
    }
    double wd = 2 * CORE_PI * fd, wn = wd / sqrt(1 - zeta * zeta);
    *re = -zeta * wn;
    *im = wd;
}

/* The panel's axes around the roots: Re always includes 0 (the stability boundary), Im from 0. */
static void splane_axes(api_panel *p, double rlo, double rhi, double ihi)
{
    double span = fmax(rhi - rlo, 1e-3);
    api_axis_nice(&p->x, fmin(rlo, 0) - 0.05 * span, fmax(rhi, 0) + 0.05 * span, 7);
    api_axis_nice(&p->y, 0, ihi > 0 ? ihi * 1.05 : 1, 7);
}

/* Unstable half plane shaded, the imaginary axis heavy. */
static void stability_boundary(api_svg *s, const api_panel *p)
{
    double px = api_panel_px(p, 0);
    if (isnan(px))
        return;
    if (p->x.hi > 0) {
        api_style band = {NULL, 0, NULL, "#fbe3e0", 0};
        api_svg_rect_px(s, px, p->y0, p->x0 + p->w - px, p->h, &band);
        if (p->x0 + p->w - px > 100) {
            api_svg_text_px(s, px + 6, p->y0 + 14, 10.5, API_ANCHOR_START, "#b03030", 0, 0,
                            "unstable (Re \xCE\xBB > 0)");
            api_svg_reserve(s, px + 4, p->y0 + 2, px + 110, p->y0 + 18);
        }
    }
    api_svg_line_px(s, px, p->y0, px, p->y0 + p->h, "#000000", 1.8, NULL);
}

/* The document with its title, the unit and `what` below it, the axes (Hz on the right) and
 * the stability boundary. */
static void
splane_begin(api_svg *s, api_panel *p, const api_plot_unit *u, const char *title, const char *what)
{
    char sub[260];
    snprintf(sub, sizeof sub, "%.100s%s%.120s", u->name, u->name[0] ? " \xC2\xB7 " : "", what);
    api_svg_begin(s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_svg_axes(s, p, "Re \xCE\xBB = \xE2\x88\x92\xCE\xB6\xCF\x89\xE2\x82\x99 (1/s)",
                 "Im \xCE\xBB = \xCF\x89\xE1\xB5\x88 (rad/s)");
    api_svg_axis_right(s, p, 1 / (2 * CORE_PI), "damped frequency (Hz)");
    stability_boundary(s, p);
}

/* One renderer, long on purpose (one drawing read top to bottom — read, scale, roots coloured by
 * speed, colour bar — whose steps share the scaled data, axes and panel; split further they would
 * pass a dozen locals around) */
core_code api_plot_campbell_splane(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *speeds = api_json_arr(in->result, "speed_rpm");
    const cJSON *modes = api_json_arr(in->result, "modes");
    if (!speeds || !modes)
        return api_plot_bad_result(err, "speed_rpm and modes arrays");
    size_t ns = (size_t)cJSON_GetArraySize(speeds), nm = (size_t)cJSON_GetArraySize(modes);
    size_t n1 = ns ? ns : 1;
    if (nm > ((size_t)-1) / n1 / (2 * sizeof(double)))
        return core_err_set(err, CORE_E_LIMIT, "result", "the result is too large to plot");
    double *sp = api_json_numbers(speeds, ns, err);
    double *re = core_malloc((nm ? nm : 1) * n1 * 2 * sizeof *re);
    if (!sp || !re) {
        core_free(sp);
        core_free(re);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory reading the result");
    }
    double *im = re + (nm ? nm : 1) * n1;
    double slo = INFINITY, shi = -INFINITY, rlo = 0, rhi = 0, ihi = 0;
    for (size_t i = 0; i < ns; i++)
        if (isfinite(sp[i])) {
            slo = fmin(slo, sp[i]);
            shi = fmax(shi, sp[i]);
        }
    size_t m = 0;
    const cJSON *mo;
    cJSON_ArrayForEach(mo, modes)
    {
        double *fd = api_json_numbers(api_json_arr(mo, "freq_hz"), ns, err);
        double *z = api_json_numbers(api_json_arr(mo, "damping_ratio"), ns, err);
        if (!fd || !z) {
            core_free(fd);
            core_free(z);
            core_free(sp);
            core_free(re);
            return CORE_E_NOMEM;
        }
        for (size_t i = 0; i < ns; i++) {
            root_of(fd[i], z[i], &re[m * n1 + i], &im[m * n1 + i]);
            if (isfinite(re[m * n1 + i])) {
                rlo = fmin(rlo, re[m * n1 + i]);
                rhi = fmax(rhi, re[m * n1 + i]);
                ihi = fmax(ihi, im[m * n1 + i]);
            }
        }
        core_free(fd);
        core_free(z);
        m++;
    }
    api_panel p = {.x0 = S_X0, .y0 = S_Y0, .h = S_H};
    p.w = API_SVG_WIDTH - S_X0 - 64 - 14 - S_BAR;
    splane_axes(&p, rlo, rhi, ihi);

    char what[120];
    if (isfinite(slo))
        snprintf(what, sizeof what, "%zu modes, %.4g \xE2\x86\x92 %.4g rpm (colour)", nm, slo, shi);
    else
        snprintf(what, sizeof what, "no speeds");
    api_svg s;
    splane_begin(&s, &p, in->unit, "Root locus in the s-plane", what);
    double span = shi > slo ? shi - slo : 1;
    for (m = 0; m < nm; m++) {
        char idx[24];
        snprintf(idx, sizeof idx, "%zu", m + 1);
        api_svg_clip_begin(&s, &p, "mode", "mode", idx);
        api_style line = {"#9a9a9a", 1, NULL, NULL, 0};
        /* one line per run of existing roots: a null (no mode at that speed) is a gap the
         * result states, not a dropped point */
        for (size_t i = 0, j; i < ns; i = j) {
            while (i < ns && !isfinite(re[m * n1 + i]))
                i++;
            for (j = i; j < ns && isfinite(re[m * n1 + j]);)
                j++;
            if (j > i)
                api_svg_polyline(&s, &p, j - i, re + m * n1 + i, im + m * n1 + i, &line, 0);
        }
        /* at most S_MARKS markers per mode (every stride-th speed and the last): 1001 speeds
         * x 100 modes would otherwise be 100 000 circles, past the document cap */
        size_t stride = ns > S_MARKS ? (ns + S_MARKS - 1) / S_MARKS : 1;
        for (size_t i = 0; i < ns; i++) {
            if (i % stride != 0 && i + 1 != ns)
                continue;
            char col[8];
            viridis((sp[i] - slo) / span, col);
            if (isfinite(re[m * n1 + i]))
                api_svg_marker(&s, &p, re[m * n1 + i], im[m * n1 + i], API_MARKER_CIRCLE, 5.5, col,
                               col);
        }
        api_svg_group_end(&s);
    }
    /* mode numbers at the lowest-speed root, after all markers so they avoid each other */
    api_svg_group_begin(&s, "mode-labels");
    for (m = 0; m < nm; m++)
        for (size_t i = 0; i < ns; i++)
            if (isfinite(re[m * n1 + i])) {
                char lab[24];
                snprintf(lab, sizeof lab, "%zu", m + 1);
                api_svg_label(&s, &p, api_panel_px(&p, re[m * n1 + i]),
                              api_panel_py(&p, im[m * n1 + i]), 10, "#222222", lab);
                break;
            }
    api_svg_group_end(&s);
    /* colour bar: speed */
    double bx = API_SVG_WIDTH - S_BAR + 4, by = S_Y0 + 22, bh = 200, bw = 16;
    api_svg_group_begin(&s, "colour-bar");
    api_svg_text_px(&s, bx, by - 10, 11, API_ANCHOR_START, "#222222", 0, 0, "speed (rpm)");
    for (int t = 0; t < 40; t++) {
        char col[8];
        viridis(1.0 - (t + 0.5) / 40.0, col);
        api_svg_rect_px(&s, bx, by + bh * t / 40.0, bw, bh / 40.0 + 0.3,
                        &(api_style){NULL, 0, NULL, col, 0});
    }
    api_svg_rect_px(&s, bx, by, bw, bh, &(api_style){"#555555", 0.8, NULL, NULL, 0});
    char tl[32];
    snprintf(tl, sizeof tl, "%.4g", isfinite(shi) ? shi : 0);
    api_svg_text_px(&s, bx + bw + 5, by + 4, 10, API_ANCHOR_START, "#333333", 0, 0, tl);
    snprintf(tl, sizeof tl, "%.4g", isfinite(slo) ? slo : 0);
    api_svg_text_px(&s, bx + bw + 5, by + bh + 4, 10, API_ANCHOR_START, "#333333", 0, 0, tl);
    api_svg_group_end(&s);
    core_free(sp);
    core_free(re);
    return api_svg_end(&s, svg, err);
}

static void splane_xy(const cJSON *mode, double *x, double *y)
{
    root_of(api_json_num(mode, "freq_hz"), api_json_num(mode, "damping_ratio"), x, y);
}

core_code api_plot_modal_splane(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *modes = api_json_arr(in->result, "modes");
    if (!modes)
        return api_plot_bad_result(err, "modes array");
    const cJSON *od = api_json_arr(in->result, "overdamped");
    double rlo = 0, rhi = 0, ihi = 0, re, im;
    const cJSON *e;
    cJSON_ArrayForEach(e, modes)
    {
        root_of(api_json_num(e, "freq_hz"), api_json_num(e, "damping_ratio"), &re, &im);
        if (isfinite(re)) {
            rlo = fmin(rlo, re);
            rhi = fmax(rhi, re);
            ihi = fmax(ihi, im);
        }
    }
    api_panel p = {.x0 = S_X0, .y0 = S_Y0, .h = S_H};
    p.w = API_SVG_WIDTH - S_X0 - 64 - 14 - S_BAR - 40;
    splane_axes(&p, rlo, rhi, ihi);
    char what[64];
    snprintf(what, sizeof what, "at %.4g rpm", api_json_num(in->result, "speed_rpm"));
    api_svg s;
    splane_begin(&s, &p, in->unit, "Eigenvalues in the s-plane", what);
    api_legend lg;
    api_legend_init(&lg);
    api_plot_modes_by_whirl(&s, &p, modes, splane_xy, &lg);
    /* Overdamped roots (real) inside the modes' range are crosses on the real axis; the others
     * (often hundreds of 1/s out) would squash the modes into a corner: a note. */
    size_t n_od = 0, n_out = 0;
    double far = 0;
    api_svg_group_begin(&s, "overdamped");
    cJSON_ArrayForEach(e, od)
    {
        double sg = api_json_num(e, "sigma");
        if (isfinite(sg) && sg >= p.x.lo && sg <= p.x.hi) {
            api_svg_marker(&s, &p, sg, 0, API_MARKER_CROSS, 9, "#555555", NULL);
            n_od++;
        } else if (isfinite(sg)) {
            far = n_out++ ? fmin(far, sg) : sg;
        }
    }
    api_svg_group_end(&s);
    if (n_out) {
        char note[120];
        if (n_out == 1)
            snprintf(note, sizeof note,
                     "1 overdamped root (real, \xCF\x83 = \xE2\x88\x92%.4g 1/s) not shown", -far);
        else
            snprintf(
                note, sizeof note,
                "%zu overdamped roots (real, down to \xCF\x83 = \xE2\x88\x92%.4g 1/s) not shown",
                n_out, -far);
        api_svg_text_px(&s, p.x0 + 6, p.y0 + 14, 10.5, API_ANCHOR_START, "#555555", 0, 0, note);
        api_svg_reserve(&s, p.x0 + 4, p.y0 + 2, p.x0 + 8 + api_svg_text_width(note, 10.5),
                        p.y0 + 18);
    }
    if (n_od)
        api_legend_add(&lg, "overdamped (real)", NULL, API_MARKER_CROSS, NULL);
    double lw = S_BAR + 36;
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, S_Y0, lw, S_H);
    return api_svg_end(&s, svg, err);
}

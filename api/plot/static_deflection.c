/* api/plot/static_deflection.c — plots and table of a static result (api/result.c "static"):
 *   "static-deflection": the rotor's lateral displacements x(z) and y(z) at the stationary
 *   point (cubic Hermite between the nodes with the nodal slopes dx/dz = ry, dy/dz = -rx,
 *   MODEL §1), the generator rim's axial extent, the stator's centre (stator eccentricity) and
 *   its bore (air gap) along the rim, and the bearings; z runs down the page as on the unit.
 * The air gap is usually much larger than the deflection: the stator bore is drawn when it
 * lies within 4 times the deflection range, else a note gives it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/buf.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/mem.h"

#define S_X0   90.0
#define S_Y0   58.0
#define S_H    382.0
#define S_SUB  12 /* drawn points per element */
#define S_BORE 4.0

/* The deflection line between the nodes (n, at z[i], q: x, y, x', y' per node), the element's
 * shape (api_plot_hermite); S_SUB points per element into zs, xs, ys ((n - 1) S_SUB + 1
 * each). Returns the largest |x|, |y| drawn. */
static double
deflection_line(size_t n, const double *z, const double *q, double *zs, double *xs, double *ys)
{
    double dmax = 0;
    size_t k = 0;
    for (size_t j = 0; j < n; j++) {
        size_t steps = j + 1 < n ? S_SUB : 1;
        for (size_t t = 0; t < steps; t++, k++) {
            const double *a0 = q + 4 * j, *a1 = j + 1 < n ? a0 + 4 : a0;
            double h = j + 1 < n ? z[j + 1] - z[j] : 0, u = (double)t / S_SUB;
            double f[2];
            for (int c = 0; c < 2; c++)
                f[c] = api_plot_hermite(u, h, a0[c], a0[2 + c], a1[c], a1[2 + c]);
            zs[k] = z[j] + u * h;
            xs[k] = f[0];
            ys[k] = f[1];
            if (isfinite(f[0]))
                dmax = fmax(dmax, fabs(f[0]));
            if (isfinite(f[1]))
                dmax = fmax(dmax, fabs(f[1]));
        }
    }
    return dmax;
}

/* The eccentricities always; the unit's name before them, shortened to what fits. */
static void subtitle(const cJSON *res, const char *unit_name, char *sub, size_t n)
{
    const cJSON *ecc = cJSON_GetObjectItemCaseSensitive(res, "eccentricity");
    char et[160], uname[128];
    snprintf(et, sizeof et, "air-gap eccentricity hub %.3g, rim top %.3g, rim bottom %.3g",
             api_json_num(ecc, "hub"), api_json_num(ecc, "rim_top"),
             api_json_num(ecc, "rim_bottom"));
    snprintf(uname, sizeof uname, "%s", unit_name);
    double room =
        API_SVG_WIDTH - 40 - api_svg_text_width(et, 11) - api_svg_text_width(" \xC2\xB7 ", 11);
    if (uname[0] && room > 60)
        api_svg_fit_text(uname, 11, room);
    else
        uname[0] = '\0';
    snprintf(sub, n, "%s%s%s", uname, uname[0] ? " \xC2\xB7 " : "", et);
}

/* The bearings at their z on the panel's left edge, each with its load. */
static void draw_bearings(api_svg *s, const api_panel *p, const cJSON *bl)
{
    const cJSON *e;
    api_svg_group_begin(s, "bearings");
    cJSON_ArrayForEach(e, bl)
    {
        double bz = api_json_num(e, "z");
        if (!isfinite(bz))
            continue;
        double py = api_panel_py(p, bz);
        api_svg_marker_px(s, p->x0 + 8, py, API_MARKER_TRIANGLE, 9, "#2f6f2f", "#2f6f2f");
        char lab[96];
        const char *nm = api_json_str(e, "name");
        snprintf(lab, sizeof lab, "%s: %.4g kN", nm ? nm : "bearing",
                 api_json_num(e, "magnitude") / 1e3);
        api_svg_fit_text(lab, 10, p->w / 2);
        api_svg_text_px(s, p->x0 + 16, py + 4, 10, API_ANCHOR_START, "#2f6f2f", 0, 0, lab);
    }
    api_svg_group_end(s);
}

/* One renderer, long on purpose (one drawing read top to bottom — read the nodes, scale, rim and
 * stator, deflection, bearings, legend — whose steps share the scaled data, axes and panel; split
 * further they would pass a dozen locals around) */
core_code api_plot_static_deflection(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *res = in->result;
    const cJSON *nodes = api_json_arr(res, "nodes");
    size_t n = nodes ? (size_t)cJSON_GetArraySize(nodes) : 0;
    if (n == 0)
        return api_plot_bad_result(err, "nodes array");
    size_t ns = (n - 1) * S_SUB + 1;
    double *v = core_malloc((5 * n + 3 * ns) * sizeof *v);
    if (!v)
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    double *z = v, *q = v + n; /* q: x, y, x', y' per node */
    double *zs = v + 5 * n, *xs = zs + ns, *ys = xs + ns;
    size_t i = 0;
    double zmax = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, nodes)
    {
        z[i] = api_json_num(e, "z");
        q[4 * i] = api_json_num(e, "x");
        q[4 * i + 1] = api_json_num(e, "y");
        q[4 * i + 2] = api_json_num(e, "ry");
        q[4 * i + 3] = -api_json_num(e, "rx");
        if (isfinite(z[i]))
            zmax = fmax(zmax, z[i]);
        i++;
    }
    double dmax = deflection_line(n, z, q, zs, xs, ys);
    size_t k;
    /* generator rim and stator */
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(res, "generator");
    const cJSON *se = cJSON_GetObjectItemCaseSensitive(g, "stator_eccentricity");
    double hub = api_json_num(g, "hub_z"), rh = api_json_num(g, "rim_height");
    double rl = api_json_num(g, "rim_offset"), gap = api_json_num(g, "air_gap");
    double ex = api_json_num(se, "x"), ey = api_json_num(se, "y");
    int has_gen = isfinite(hub) && isfinite(rh) && isfinite(rl);
    double rz0 = hub + rl - 0.5 * rh, rz1 = hub + rl + 0.5 * rh;
    double esmax = fmax(isfinite(ex) ? fabs(ex) : 0, isfinite(ey) ? fabs(ey) : 0);
    if (has_gen) {
        zmax = fmax(zmax, rz1);
        dmax = fmax(dmax, esmax);
    }
    if (!(dmax > 0))
        dmax = isfinite(gap) && gap > 0 ? gap : 1e-3;
    int bore = has_gen && isfinite(gap) && gap > 0 && gap + esmax <= S_BORE * dmax;
    double range = bore ? gap + esmax : dmax;
    double fac = 1;
    const char *pre = "";
    api_si_prefix(1.1 * range, &fac, &pre);
    for (k = 0; k < ns; k++) {
        xs[k] *= fac;
        ys[k] *= fac;
    }

    char title[160], sub[320], xt[64];
    int found = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(res, "found"));
    double speed = api_json_num(res, "speed_rpm"), lam = api_json_num(res, "load_factor");
    if (found)
        snprintf(title, sizeof title, "Static deflection at %.4g rpm (%s)", speed,
                 cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(res, "stable")) ? "stable"
                                                                               : "unstable");
    else
        snprintf(title, sizeof title,
                 "No stationary point at %.4g rpm: state at load factor %.4g (fold)", speed, lam);
    subtitle(res, in->unit->name, sub, sizeof sub);
    snprintf(xt, sizeof xt, "lateral displacement (%sm)", pre);

    api_legend lg;
    api_legend_init(&lg);
    api_style sx = {api_color(API_FAMILY_SERIES, 0), 2.2, NULL, NULL, 0};
    api_style sy = {api_color(API_FAMILY_SERIES, 1), 1.8, "7 4", NULL, 0};
    api_style rim = {"#8c6d1f", 0.8, NULL, "#e8d9a8", 0.6};
    api_style stc = {"#555555", 1.2, "2 3", NULL, 0};
    api_style stb = {"#b03030", 1.6, "6 3", NULL, 0};
    api_legend_add(&lg, "x", &sx, API_MARKER_CIRCLE, "#ffffff");
    api_legend_add(&lg, "y", &sy, API_MARKER_NONE, NULL);
    if (has_gen) {
        /* which way the rim sits (rim_offset > 0: below the hub, docs/rim_offset.md) */
        char rl_lbl[64] = "generator rim";
        if (rl != 0)
            snprintf(rl_lbl, sizeof rl_lbl, "generator rim, centre %.3g m %s hub", fabs(rl),
                     rl > 0 ? "below" : "above");
        api_legend_add(&lg, rl_lbl, &rim, API_MARKER_NONE, NULL);
        api_legend_add(&lg, "stator centre x, y", &stc, API_MARKER_NONE, NULL);
        if (bore)
            api_legend_add(&lg, "stator bore (air gap)", &stb, API_MARKER_NONE, NULL);
    }
    api_legend_add(&lg, "bearing", NULL, API_MARKER_TRIANGLE, "#2f6f2f");
    double lw = api_legend_width(&lg, 120, 180);
    api_panel p = {.x0 = S_X0, .y0 = S_Y0, .h = S_H};
    p.w = API_SVG_WIDTH - S_X0 - 16 - lw - 6;
    api_axis_nice(&p.x, -1.1 * range * fac, 1.1 * range * fac, 7);
    api_axis_nice(&p.y, 0, zmax > 0 ? zmax : 1, 7);
    p.y.reversed = 1;

    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_svg_axes(&s, &p, xt, "z, down from the shaft top (m)");
    api_svg_clip_begin(&s, &p, "unit", NULL, NULL);
    if (has_gen) {
        double bx[4] = {p.x.lo, p.x.hi, p.x.hi, p.x.lo}, bz[4] = {rz0, rz0, rz1, rz1};
        if (rh > 0)
            api_svg_polygon(&s, &p, 4, bx, bz, &rim);
        else
            api_svg_line(&s, &p, p.x.lo, rz0, p.x.hi, rz0, &rim);
        double cx = isfinite(ex) ? ex * fac : 0, cy = isfinite(ey) ? ey * fac : 0;
        api_svg_line(&s, &p, cx, rz0, cx, rz1, &stc);
        api_svg_line(&s, &p, cy, rz0, cy, rz1, &stc);
        if (bore) {
            double gg = gap * fac;
            api_svg_line(&s, &p, cx - gg, rz0, cx - gg, rz1, &stb);
            api_svg_line(&s, &p, cx + gg, rz0, cx + gg, rz1, &stb);
        }
    }
    double p0 = api_panel_px(&p, 0);
    api_svg_line_px(&s, p0, api_panel_py(&p, 0), p0, api_panel_py(&p, zmax), "#9a9a9a", 1, "3 3");
    api_svg_group_end(&s);

    api_svg_clip_begin(&s, &p, "deflection", NULL, NULL);
    api_svg_polyline(&s, &p, ns, ys, zs, &sy, 0);
    api_svg_polyline(&s, &p, ns, xs, zs, &sx, 0);
    for (k = 0; k < n; k++)
        if (isfinite(q[4 * k]) && isfinite(z[k]))
            api_svg_marker(&s, &p, q[4 * k] * fac, z[k], API_MARKER_CIRCLE, 4.0, sx.stroke,
                           "#ffffff");
    api_svg_group_end(&s);

    draw_bearings(&s, &p, api_json_arr(res, "bearing_loads"));
    if (has_gen && !bore && isfinite(gap) && gap > 0) {
        char note[96];
        snprintf(note, sizeof note, "air gap %.4g mm: the stator bore is off scale", gap * 1e3);
        api_svg_text_px(&s, p.x0 + p.w - 6, p.y0 + p.h - 8, 10.5, API_ANCHOR_END, "#b03030", 0, 0,
                        note);
    }
    api_svg_legend(&s, &lg, API_SVG_WIDTH - 6 - lw, S_Y0, lw, S_H);
    core_free(v);
    return api_svg_end(&s, svg, err);
}

/* One row per node: z and the four displacements at the stationary point. */
core_code api_csv_static(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *nodes = api_json_arr(res, "nodes");
    if (!nodes)
        return api_plot_bad_result(err, "nodes array");
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "node,z,x,y,rx,ry\r\n");
    const cJSON *e;
    cJSON_ArrayForEach(e, nodes)
    {
        double idx = api_json_num(e, "index");
        if (isfinite(idx))
            api_buf_exact(&b, idx);
        api_csv_cell(&b, api_json_num(e, "z"));
        api_csv_cell(&b, api_json_num(e, "x"));
        api_csv_cell(&b, api_json_num(e, "y"));
        api_csv_cell(&b, api_json_num(e, "rx"));
        api_csv_cell(&b, api_json_num(e, "ry"));
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

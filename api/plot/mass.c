/* api/plot/mass.c — plot and table of a mass_properties result
 * (api/analysis/design/mass_properties.c shapes):
 *   "mass-distribution": the rotor's mass accumulated from the shaft top down, z along the
 *   shaft: each section adds its mass uniformly over its length, each rigid body a step at its
 *   z (labelled); the centre of gravity a dashed line. The slope is the shaft's mass per metre,
 *   the steps the bodies: a wrong density, diameter or body mass shows at a glance.
 * CSV: one row per section and rigid body. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/buf.h"
#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/mem.h"

#define M_X0 80.0
#define M_Y0 58.0
#define M_H  380.0

/* Mass of everything above z: the sections' share (uniform over each) and the bodies at
 * z' < z (at_or_below 0) or z' <= z (1). */
static double mass_above(const cJSON *secs, const cJSON *bodies, double z, int at_or_below)
{
    double m = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, secs)
    {
        double z0 = api_json_num(e, "z_from"), z1 = api_json_num(e, "z_to");
        double ms = api_json_num(e, "mass");
        if (!(z1 > z0) || !isfinite(ms))
            continue;
        double f = z <= z0 ? 0 : z >= z1 ? 1 : (z - z0) / (z1 - z0);
        m += f * ms;
    }
    cJSON_ArrayForEach(e, bodies)
    {
        double zb = api_json_num(e, "z"), mb = api_json_num(e, "mass");
        if (isfinite(zb) && isfinite(mb) && (zb < z || (at_or_below && zb == z)))
            m += mb;
    }
    return m;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

core_code api_plot_mass_distribution(const api_plot_in *in, char **svg, core_err *err)
{
    const cJSON *res = in->result;
    const cJSON *secs = api_json_arr(res, "sections"), *bodies = api_json_arr(res, "rigid_bodies");
    double total = api_json_num(res, "mass"), zcg = api_json_num(res, "center_of_gravity_z");
    if (!secs || !bodies || !(total > 0) || !isfinite(zcg))
        return api_plot_bad_result(err, "mass, center_of_gravity_z, sections and rigid_bodies");
    size_t ns = (size_t)cJSON_GetArraySize(secs), nb = (size_t)cJSON_GetArraySize(bodies);
    /* breakpoints: section ends and body positions; a body gives two points (before, after) */
    size_t nz = 2 * ns + nb;
    double *zs = core_malloc((nz + 1) * sizeof *zs);
    double *px = core_malloc(2 * (nz + 1) * sizeof *px), *py = px ? px + nz + 1 : NULL;
    if (!zs || !px) {
        core_free(zs);
        core_free(px);
        return core_err_set(err, CORE_E_NOMEM, "plot", "out of memory");
    }
    size_t k = 0;
    double zmax = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, secs)
    {
        zs[k++] = api_json_num(e, "z_from");
        zs[k++] = api_json_num(e, "z_to");
        zmax = fmax(zmax, api_json_num(e, "z_to"));
    }
    cJSON_ArrayForEach(e, bodies) zs[k++] = api_json_num(e, "z");
    qsort(zs, k, sizeof *zs, cmp_double);
    size_t n = 0;
    for (size_t i = 0; i < k; i++) {
        if (!isfinite(zs[i]) || (i && zs[i] == zs[i - 1]))
            continue;
        double m0 = mass_above(secs, bodies, zs[i], 0), m1 = mass_above(secs, bodies, zs[i], 1);
        px[n] = zs[i];
        py[n++] = m0 / 1e3;
        if (m1 != m0) {
            px[n] = zs[i];
            py[n++] = m1 / 1e3;
        }
    }
    char title[160], sub[320];
    snprintf(title, sizeof title, "Mass distribution: %.4g t, centre of gravity at z = %.4g m",
             total / 1e3, zcg);
    snprintf(sub, sizeof sub,
             "%s%sweight %.4g kN \xC2\xB7 Jp %.4g t m\xC2\xB2 \xC2\xB7 Jt(CG) %.4g t m\xC2\xB2",
             in->unit->name, in->unit->name[0] ? " \xC2\xB7 " : "",
             api_json_num(res, "weight") / 1e3, api_json_num(res, "polar_moment") / 1e3,
             api_json_num(res, "transverse_moment_cg") / 1e3);
    api_panel p = {.x0 = M_X0, .y0 = M_Y0, .w = API_SVG_WIDTH - M_X0 - 24, .h = M_H};
    api_axis_nice(&p.x, 0, zmax > 0 ? zmax : 1, 8);
    api_axis_nice(&p.y, 0, 1.05 * total / 1e3, 7);
    api_style line = {api_color(API_FAMILY_SERIES, 0), 2.2, NULL, NULL, 0};
    api_style cg = {"#b03030", 1.4, "6 4", NULL, 0};
    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    api_svg_axes(&s, &p, "z, down from the shaft top (m)", "mass above z (t)");
    api_svg_clip_begin(&s, &p, "mass", NULL, NULL);
    api_svg_polyline(&s, &p, n, px, py, &line, 0);
    api_svg_line(&s, &p, zcg, p.y.lo, zcg, p.y.hi, &cg);
    api_svg_group_end(&s);
    api_svg_text_px(&s, api_panel_px(&p, zcg) + 4, p.y0 + 14, 10.5, API_ANCHOR_START, "#b03030", 0,
                    0, "centre of gravity");
    /* each rigid body at its step, mass in t */
    cJSON_ArrayForEach(e, bodies)
    {
        double zb = api_json_num(e, "z"), mb = api_json_num(e, "mass");
        const char *nm = api_json_str(e, "name");
        if (!isfinite(zb) || !(mb > 0))
            continue;
        char lab[96];
        snprintf(lab, sizeof lab, "%s %.4g t", nm ? nm : "rigid body", mb / 1e3);
        api_svg_fit_text(lab, 10, p.w / 3);
        double y = api_panel_py(&p, mass_above(secs, bodies, zb, 1) / 1e3);
        api_svg_label(&s, &p, api_panel_px(&p, zb), y, 10, "#333333", lab);
    }
    core_free(zs);
    core_free(px);
    return api_svg_end(&s, svg, err);
}

core_code api_csv_mass(const cJSON *res, char **csv, core_err *err)
{
    const cJSON *secs = api_json_arr(res, "sections"), *bodies = api_json_arr(res, "rigid_bodies");
    if (!secs || !bodies)
        return api_plot_bad_result(err, "sections and rigid_bodies arrays");
    api_buf b;
    api_buf_init(&b, API_BUF_MAX_DOC);
    api_buf_puts(&b, "part,name,z_from_m,z_to_m,mass_kg\r\n");
    const cJSON *e;
    cJSON_ArrayForEach(e, secs)
    {
        api_buf_printf(&b, "section,%.0f,", api_json_num(e, "index") + 1);
        api_buf_exact(&b, api_json_num(e, "z_from"));
        api_buf_puts(&b, ",");
        api_buf_exact(&b, api_json_num(e, "z_to"));
        api_buf_puts(&b, ",");
        api_buf_exact(&b, api_json_num(e, "mass"));
        api_buf_puts(&b, "\r\n");
    }
    cJSON_ArrayForEach(e, bodies)
    {
        api_buf_puts(&b, "rigid_body,");
        api_buf_csv(&b, api_json_str(e, "name") ? api_json_str(e, "name") : "");
        api_buf_puts(&b, ",");
        api_buf_exact(&b, api_json_num(e, "z"));
        api_buf_puts(&b, ",");
        api_buf_exact(&b, api_json_num(e, "z"));
        api_buf_puts(&b, ",");
        api_buf_exact(&b, api_json_num(e, "mass"));
        api_buf_puts(&b, "\r\n");
    }
    return api_buf_take(&b, csv, "csv", err);
}

/* api/plot/bearing_layout.c — "bearing-layout" of a bearing_coefficients result, as T Fig 4 (a):
 * the journal inside its pads (tilting pad: each pad as a ring sector with its pivot; plain: the
 * bush), the static load direction and the journal centre at the result's highest speed.
 *
 * Drawing units: journal radius 1. The radial clearance is drawn as GAP journal radii, i.e.
 * exaggerated by GAP R / C (stated in the subtitle), and the journal centre sits at
 * e = eccentricity_ratio x clearance on that same exaggerated scale, in the direction
 * load_direction + attitude (core/bearing_film.h: attitude from the load line to e, positive
 * in the spin sense +x -> +y). Pads are drawn at zero tilt: the result has no pad tilts. The
 * pad's bore follows the preloaded film thickness h = C_p (1 - m cos(theta - theta_p)) of
 * core/bearing_tilt.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/const.h"

#define LAYOUT_GAP 0.2  /* drawn radial clearance, journal radii */
#define LAYOUT_PAD 0.18 /* drawn pad thickness, journal radii */
#define LAYOUT_ARC 48   /* polygon points per pad arc */
#define LAYOUT_MAX (2 * LAYOUT_ARC + 2)

static double deg2rad(double d)
{
    return d * CORE_PI / 180.0;
}

/* Entry i of array member key of o (NAN when missing). */
static double at(const cJSON *o, const char *key, int i)
{
    const cJSON *v = cJSON_GetArrayItem(api_json_arr(o, key), i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* One ring sector from angle a0 over arc (rad): bore radius 1 + GAP (1 - m cos(t - tp)),
 * outer radius bore + PAD. */
static void pad_shape(
    api_svg *s, const api_panel *p, double a0, double arc, double tp, double m, const api_style *st)
{
    double x[LAYOUT_MAX], y[LAYOUT_MAX];
    size_t n = 0;
    for (int i = 0; i <= LAYOUT_ARC; i++) {
        double t = a0 + arc * i / LAYOUT_ARC;
        double r = 1.0 + LAYOUT_GAP * (1.0 - m * cos(t - tp));
        x[n] = r * cos(t);
        y[n++] = r * sin(t);
    }
    for (int i = LAYOUT_ARC; i >= 0; i--) {
        double t = a0 + arc * i / LAYOUT_ARC;
        double r = 1.0 + LAYOUT_GAP * (1.0 - m * cos(t - tp)) + LAYOUT_PAD;
        x[n] = r * cos(t);
        y[n++] = r * sin(t);
    }
    api_svg_polygon(s, p, n, x, y, st);
}

/* Circle of radius r about (cx, cy) as a closed polyline. */
static void
circle(api_svg *s, const api_panel *p, double cx, double cy, double r, const api_style *st)
{
    double x[97], y[97];
    for (int i = 0; i <= 96; i++) {
        x[i] = cx + r * cos(2 * CORE_PI * i / 96);
        y[i] = cy + r * sin(2 * CORE_PI * i / 96);
    }
    api_svg_polyline(s, p, 97, x, y, st, 0);
}

/* One renderer, long on purpose (one drawing read top to bottom — read the geometry and
 * equilibrium, title, bush or pads, journal, load arrow — whose steps share the scaled data, axes
 * and panel; split further they would pass a dozen locals around) */
core_code api_plot_bearing_layout(const api_plot_in *in, char **svg, core_err *err)
{
    *svg = NULL;
    const cJSON *result = in->result;
    size_t which = in->opts->mode;
    const cJSON *arr = api_json_arr(result, "bearings");
    int nb = arr ? cJSON_GetArraySize(arr) : 0;
    if (nb == 0)
        return api_plot_bad_result(err, "bearings");
    const cJSON *b = cJSON_GetArrayItem(arr, which >= 1 && (int)which <= nb ? (int)which - 1 : 0);
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(b, "geometry");
    const char *type = api_json_str(b, "type");
    int ns = cJSON_GetArraySize(api_json_arr(b, "speed_rpm"));
    double dia = api_json_num(g, "diameter"), cl = api_json_num(g, "radial_clearance");
    if (!cJSON_IsObject(g) || !type || ns < 1 || !(dia > 0) || !(cl > 0))
        return api_plot_bad_result(err, "bearing geometry");
    int tilt = strcmp(type, "tilting_pad") == 0;
    double pads = tilt ? api_json_num(g, "pads") : 0, arc = api_json_num(g, "pad_arc_deg");
    double alpha = api_json_num(g, "pivot_offset"), m = api_json_num(g, "preload");
    double first = api_json_num(g, "first_pivot_deg");
    if (tilt && (!(pads >= 1 && pads <= 360) || !(arc > 0) || !(alpha > 0 && alpha < 1) ||
                 !(m >= 0 && m < 1) || !isfinite(first)))
        return api_plot_bad_result(err, "tilting-pad geometry");

    int last = ns - 1;
    double rpm = at(b, "speed_rpm", last), eps = at(b, "eccentricity_ratio", last);
    double att = deg2rad(at(b, "attitude_deg", last));
    const cJSON *ld = cJSON_GetArrayItem(api_json_arr(b, "load"), last);
    double fx = NAN, fy = NAN;
    if (cJSON_GetArraySize(ld) == 2 && cJSON_IsNumber(ld->child) &&
        cJSON_IsNumber(ld->child->next)) {
        fx = ld->child->valuedouble;
        fy = ld->child->next->valuedouble;
    }
    double fmag = hypot(fx, fy);
    if (!isfinite(eps) || !isfinite(att) || !isfinite(fmag))
        return api_plot_bad_result(err, "bearing equilibrium");
    double ldir = fmag > 0 ? atan2(fy, fx) : 0;
    double ex = LAYOUT_GAP * eps * cos(ldir + att), ey = LAYOUT_GAP * eps * sin(ldir + att);

    char title[160], sub[200];
    const char *nm = api_json_str(b, "name");
    if (tilt)
        snprintf(title, sizeof title, "Bearing layout: %.70s, %d tilting pads", nm ? nm : "bearing",
                 (int)pads);
    else
        snprintf(title, sizeof title, "Bearing layout: %.70s, plain bush", nm ? nm : "bearing");
    snprintf(sub, sizeof sub,
             "D %.4g m, C %.3g mm; at %.4g rpm: load %.4g kN, eccentricity %.3f, attitude "
             "%.1f deg; clearance drawn x%.0f",
             dia, cl * 1e3, rpm, fmag * 1e-3, eps, at(b, "attitude_deg", last) + 0.0,
             LAYOUT_GAP * 0.5 * dia / cl);

    api_svg s;
    api_svg_begin(&s, API_SVG_WIDTH, API_SVG_HEIGHT, title, sub);
    double side = API_SVG_HEIGHT - 90;
    api_panel p = {.x0 = 0.5 * (API_SVG_WIDTH - side), .y0 = 70, .w = side, .h = side};
    double ext = 1.0 + LAYOUT_GAP + LAYOUT_PAD + 0.12;
    p.x.lo = p.y.lo = -ext;
    p.x.hi = p.y.hi = ext;
    p.x.step = p.y.step = 0.5;

    api_svg_group_begin(&s, "bearing-layout");
    /* axes through the bearing centre */
    api_style ax = {"#999999", 1.0, "4 4", NULL, 0};
    api_svg_line(&s, &p, -ext, 0, ext, 0, &ax);
    api_svg_line(&s, &p, 0, -ext, 0, ext, &ax);
    api_svg_text_px(&s, api_panel_px(&p, ext) + 4, api_panel_py(&p, 0) + 4, 12, API_ANCHOR_START,
                    "#555555", 0, 0, "+x");
    api_svg_text_px(&s, api_panel_px(&p, 0) + 6, api_panel_py(&p, ext) + 12, 12, API_ANCHOR_START,
                    "#555555", 0, 0, "+y");

    circle(&s, &p, 0, 0, 1.0 + LAYOUT_GAP, &ax); /* the machined pad clearance */
    api_style pad_st = {"#1f3b57", 1.2, NULL, "#9ecae1", 0.9};
    if (tilt) {
        double beta = deg2rad(arc);
        for (int k = 0; k < (int)pads; k++) {
            double tp = deg2rad(first) + 2 * CORE_PI * k / pads;
            pad_shape(&s, &p, tp - alpha * beta, beta, tp, m, &pad_st);
            /* pivot: a dot on the pad's back with a short radial stem to ground */
            double r0 = 1.0 + LAYOUT_GAP * (1.0 - m) + LAYOUT_PAD, r1 = r0 + 0.07;
            api_style stem = {"#333333", 2.0, NULL, NULL, 0};
            api_svg_line(&s, &p, r0 * cos(tp), r0 * sin(tp), r1 * cos(tp), r1 * sin(tp), &stem);
            api_svg_marker(&s, &p, r0 * cos(tp), r0 * sin(tp), API_MARKER_CIRCLE, 6, "#333333",
                           "#d62728");
            char lab[16];
            snprintf(lab, sizeof lab, "%d", k + 1);
            double rl = r1 + 0.05;
            api_svg_text_px(&s, api_panel_px(&p, rl * cos(tp)), api_panel_py(&p, rl * sin(tp)) + 4,
                            11, API_ANCHOR_MIDDLE, "#333333", 0, 0, lab);
        }
    } else {
        pad_shape(&s, &p, 0, 2 * CORE_PI, 0, 0, &pad_st);
    }

    /* journal (exaggerated eccentricity) and its centre */
    api_style jr = {"#444444", 1.5, NULL, "#eeeeee", 0.8};
    double jx[97], jy[97];
    for (int i = 0; i <= 96; i++) {
        jx[i] = ex + cos(2 * CORE_PI * i / 96);
        jy[i] = ey + sin(2 * CORE_PI * i / 96);
    }
    api_svg_polygon(&s, &p, 96, jx, jy, &jr);
    api_svg_marker(&s, &p, 0, 0, API_MARKER_CROSS, 8, "#999999", NULL);
    api_style ev = {"#444444", 1.5, NULL, NULL, 0};
    api_svg_line(&s, &p, 0, 0, ex, ey, &ev); /* the eccentricity vector */
    api_svg_marker(&s, &p, ex, ey, API_MARKER_CIRCLE, 5, "#444444", "#444444");

    /* spin sense: an arc arrow +x -> +y inside the journal */
    api_style spin = {"#2ca02c", 1.5, NULL, NULL, 0};
    double sx[25], sy[25];
    for (int i = 0; i < 25; i++) {
        double t = deg2rad(200 + 100.0 * i / 24);
        sx[i] = ex + 0.35 * cos(t);
        sy[i] = ey + 0.35 * sin(t);
    }
    api_svg_polyline(&s, &p, 25, sx, sy, &spin, 1);

    /* load: from the journal centre in the direction of the force on the bearing */
    if (fmag > 0) {
        double x1 = ex + 0.75 * cos(ldir), y1 = ey + 0.75 * sin(ldir);
        api_style la = {"#d62728", 3.0, NULL, NULL, 0};
        api_svg_line(&s, &p, ex, ey, x1, y1, &la);
        api_svg_arrow_px(&s, api_panel_px(&p, ex), api_panel_py(&p, ey), api_panel_px(&p, x1),
                         api_panel_py(&p, y1), 12, "#d62728");
        char lab[48];
        snprintf(lab, sizeof lab, "load %.3g kN", fmag * 1e-3);
        api_svg_text_px(&s, api_panel_px(&p, ex + 0.45 * cos(ldir)) + 6,
                        api_panel_py(&p, ey + 0.45 * sin(ldir)) - 8, 12, API_ANCHOR_START,
                        "#d62728", 1, 0, lab);
    }
    api_svg_group_end(&s);
    return api_svg_end(&s, svg, err);
}

/* api/plot/modes.c — what the plots of modes and shapes share (api/plot/plots.h): the damping
 * panels' unstable band and the modes of one speed as markers by whirl (campbell, modal,
 * s-plane), and the element shape between nodes (mode shapes, static deflection). */
#include <math.h>
#include <stdio.h>

#include "api/plot/plots.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"

/* Light red band below zeta = 0, the emphasised zero line, its label. */
void api_plot_zero_line(api_svg *s, const api_panel *p, int log_decrement)
{
    double pz = api_panel_py(p, 0);
    if (isnan(pz))
        return;
    if (p->y.lo < 0) {
        api_style band = {NULL, 0, NULL, "#fbe3e0", 0};
        api_svg_rect_px(s, p->x0, pz, p->w, p->y0 + p->h - pz, &band);
        if (p->y0 + p->h - pz >= 16) {
            api_svg_text_px(s, p->x0 + 6, p->y0 + p->h - 6, 10.5, API_ANCHOR_START, "#b03030", 0, 0,
                            log_decrement ? "unstable (\xCE\xB4 < 0)" : "unstable (\xCE\xB6 < 0)");
            api_svg_reserve(s, p->x0 + 4, p->y0 + p->h - 18, p->x0 + 100, p->y0 + p->h);
        }
    }
    api_svg_line_px(s, p->x0, pz, p->x0 + p->w, pz, "#000000", 1.8, NULL);
}

void api_plot_modes_by_whirl(api_svg *s,
                             const api_panel *p,
                             const cJSON *modes,
                             void (*xy)(const cJSON *mode, double *x, double *y),
                             api_legend *lg)
{
    static const api_marker mk[3] = {API_MARKER_CIRCLE, API_MARKER_SQUARE, API_MARKER_TRIANGLE};
    static const char *const names[3] = {"forward", "backward", "mixed / planar"};
    int seen[3] = {0, 0, 0};
    size_t k = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, modes)
    {
        double x, y, idx = api_json_num(e, "index");
        xy(e, &x, &y);
        int fam = api_whirl_family(api_json_str(e, "whirl"));
        seen[fam] = 1;
        char lab[24];
        snprintf(lab, sizeof lab, "%d", isfinite(idx) ? (int)idx : (int)k + 1);
        api_svg_group_begin(s, "mode");
        if (api_svg_marker(s, p, x, y, mk[fam], 9, "#222222", api_color((api_family)fam, 0)))
            api_svg_label(s, p, api_panel_px(p, x), api_panel_py(p, y), 10, "#222222", lab);
        api_svg_group_end(s);
        k++;
    }
    for (int f = 0; f < 3; f++)
        if (seen[f])
            api_legend_add(lg, names[f], &(api_style){"#222222", 1, NULL, NULL, 0}, mk[f],
                           api_color((api_family)f, 0));
}

double api_plot_hermite(double u, double h, double y0, double s0, double y1, double s1)
{
    if (!isfinite(s0) || !isfinite(s1))
        return (1 - u) * y0 + u * y1;
    double h1 = 2 * u * u * u - 3 * u * u + 1, h2 = u * u * u - 2 * u * u + u;
    double h3 = -2 * u * u * u + 3 * u * u, h4 = u * u * u - u * u;
    return h1 * y0 + h2 * h * s0 + h3 * y1 + h4 * h * s1;
}

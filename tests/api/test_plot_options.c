/* tests/api/test_plot_options.c — the plot query options (api_plot_opt_set: ?fmax_hz=,
 * ?fmax_rpm=, ?damping=, ?mode=) and the plots of issue 15: the Campbell frequency range,
 * the log-decrement axis, the s-plane root locus, the mode orbits, one label per spectrum
 * source. Fixtures: tests/data/results (closed forms in its README). Axis ranges are read back
 * from the tick labels the SVG carries (text-anchor "end": the left axis; "middle" inside the
 * axes group: the bottom axis). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/plot.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

static char *fixture_svg(const char *type, const char *plot, const api_plot_opts *o)
{
    char rel[128];
    snprintf(rel, sizeof rel, "results/%s.json", type);
    size_t len = 0;
    char *res = t_read_data(rel, &len);
    char *svg = NULL;
    core_err e;
    core_err_clear(&e);
    if (!res || api_plot_svg_opts(type, res, len, NULL, 0, plot, o, &svg, &e) != CORE_OK)
        t_fail(__FILE__, __LINE__, plot, "%s %s: %s", type, plot, res ? e.detail : "no fixture");
    if (getenv("HYDROROTOR_PLOT_DUMP") && svg) {
        char path[512];
        snprintf(path, sizeof path, "%s/fixture-%s-%s.svg", getenv("HYDROROTOR_PLOT_DUMP"), type,
                 plot);
        FILE *f = fopen(path, "w");
        if (f) {
            fputs(svg, f);
            fclose(f);
        }
    }
    free(res);
    return svg;
}

/* Smallest and largest numeric tick label of the left (anchor "end") or bottom (anchor
 * "middle") axis of the first panel's <g class="axes">; how many there are. */
static size_t ticks(const char *svg, const char *anchor, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    const char *g = svg ? strstr(svg, "<g class=\"axes\">") : NULL;
    const char *end = g ? strstr(g, "</g>") : NULL;
    char key[48];
    snprintf(key, sizeof key, "text-anchor=\"%s\"", anchor);
    size_t n = 0;
    for (const char *p = g ? strstr(g, key) : NULL; p && p < end; p = strstr(p + 1, key)) {
        const char *gt = strchr(p, '>');
        char *e = NULL;
        double v = strtod(gt + 1, &e);
        if (e && *e == '<' && e != gt + 1) {
            *lo = fmin(*lo, v);
            *hi = fmax(*hi, v);
            n++;
        }
    }
    return n;
}

T_TEST(plot_options_parse)
{
    api_plot_opts o;
    api_plot_opts_init(&o);
    core_err e;
    T_CHECK(isnan(o.fmax_hz) && o.mode == 0 && o.log_decrement == 0);
    T_CHECK_EQ(api_plot_opt_set(&o, "fmax_rpm", "600", &e), CORE_OK);
    T_CHECK_REL(o.fmax_hz, 10.0, 1e-15); /* 600 rpm = 10 Hz */
    T_CHECK_EQ(api_plot_opt_set(&o, "fmax_hz", "12.5", &e), CORE_OK);
    T_CHECK_REL(o.fmax_hz, 12.5, 0);
    T_CHECK_EQ(api_plot_opt_set(&o, "damping", "log_decrement", &e), CORE_OK);
    T_CHECK_EQ(o.log_decrement, 1);
    T_CHECK_EQ(api_plot_opt_set(&o, "damping", "ratio", &e), CORE_OK);
    T_CHECK_EQ(o.log_decrement, 0);
    T_CHECK_EQ(api_plot_opt_set(&o, "mode", "3", &e), CORE_OK);
    T_CHECK_EQ(o.mode, 3);
    static const char *const bad[][2] = {
        {"fmax_hz", "0"}, {"fmax_hz", "-5"},  {"fmax_hz", "abc"},  {"fmax_hz", "1e6"},
        {"fmax_hz", ""},  {"fmax_hz", "5Hz"}, {"fmax_rpm", "nan"}, {"damping", "zeta"},
        {"mode", "0"},    {"mode", "zero"},   {"mode", "-1"},      {"mode", "2.5"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        core_err_clear(&e);
        T_CHECK_EQ(api_plot_opt_set(&o, bad[i][0], bad[i][1], &e), CORE_E_INVALID);
        T_CHECK_STR(e.where, bad[i][0]); /* the error names the parameter */
    }
    T_CHECK_EQ(o.mode, 3); /* refused values change nothing */
    T_CHECK_REL(o.fmax_hz, 12.5, 0);
    /* an option the plot does not take is refused, naming it */
    api_plot_opts x;
    api_plot_opts_init(&x);
    x.fmax_hz = 10;
    core_err_clear(&e);
    T_CHECK_EQ(api_plot_opts_check("campbell", "stability", &x, &e), CORE_E_INVALID);
    T_CHECK_STR(e.where, "fmax_hz");
    T_CHECK_EQ(api_plot_opts_check("campbell", "campbell", &x, NULL), CORE_OK);
    T_CHECK_EQ(api_plot_opts_check("modal", "campbell", &x, NULL), CORE_E_INVALID);
    api_plot_opts_init(&x);
    x.log_decrement = 1;
    core_err_clear(&e);
    T_CHECK_EQ(api_plot_opts_check("modal", "root-locus", &x, &e), CORE_E_INVALID);
    T_CHECK_STR(e.where, "damping");
    T_CHECK_EQ(api_plot_opts_check("campbell", "root-locus", &x, NULL), CORE_OK);
    T_CHECK_EQ(api_plot_opts_check("campbell", "stability", &x, NULL), CORE_OK);
    x.mode = 3; /* ignored where there are no modes, as before */
    T_CHECK_EQ(api_plot_opts_check("campbell", "stability", &x, NULL), CORE_OK);
    const char *const *q = api_plot_query_names();
    T_CHECK_STR(q[0], "mode");
    T_CHECK(q[4] == NULL);
}

/* campbell.json: orders 1, 2 up to 500 rpm; modes up to 17 Hz (1020 rpm). */
T_TEST(plot_options_campbell_fmax)
{
    api_plot_opts o;
    api_plot_opts_init(&o);
    double lo, hi;
    char *svg = fixture_svg("campbell", "campbell", &o);
    T_CHECK(ticks(svg, "end", &lo, &hi) >= 4);
    /* default: 1.5 x the order-2 line at 500 rpm = 1500 rpm, above every mode (1020 rpm) */
    T_CHECK_REL(hi, 1500, 0);
    T_CHECK(strstr(svg, "not shown") == NULL);
    api_free(svg);
    o.fmax_hz = 10; /* 600 rpm: mode 4 (12 + 0.01 s Hz, >= 12 Hz) lies wholly above */
    svg = fixture_svg("campbell", "campbell", &o);
    ticks(svg, "end", &lo, &hi);
    T_CHECK_REL(hi, 600, 0);
    T_CHECK(strstr(svg, "1 mode above 10 Hz not shown") != NULL);
    T_CHECK(strstr(svg, ">mode 4 (fwd) above<") != NULL);
    T_CHECK_EQ(t_count(svg, ") above<"), 1);
    char *same = NULL;
    api_plot_opts r;
    api_plot_opts_init(&r);
    api_plot_opt_set(&r, "fmax_rpm", "600", NULL);
    same = fixture_svg("campbell", "campbell", &r);
    T_CHECK(svg && same && strcmp(svg, same) == 0); /* ?fmax_rpm=600 is ?fmax_hz=10 */
    api_free(svg);
    api_free(same);
}

/* delta = 2 pi zeta / sqrt(1 - zeta^2): the fixture's largest zeta 0.05 (mode 4 at 0 rpm)
 * gives 0.3146; the zeta axis ends near 0.05. */
T_TEST(plot_options_log_decrement)
{
    cJSON *doc = NULL;
    size_t len = 0;
    char *txt = t_read_data("results/campbell.json", &len);
    doc = cJSON_Parse(txt);
    free(txt);
    double zmax = 0;
    const cJSON *m, *z;
    cJSON_ArrayForEach(m, cJSON_GetObjectItem(doc, "modes"))
    {
        cJSON_ArrayForEach(z, cJSON_GetObjectItem(m, "damping_ratio"))
        {
            if (cJSON_IsNumber(z))
                zmax = fmax(zmax, z->valuedouble);
        }
    }
    cJSON_Delete(doc);
    double dmax = 2 * 3.14159265358979323846 * zmax / sqrt(1 - zmax * zmax);
    T_CHECK_REL(dmax, 0.31455, 1e-4);
    api_plot_opts o;
    api_plot_opts_init(&o);
    double lo, hi;
    for (int plot = 0; plot < 2; plot++) {
        const char *name = plot ? "root-locus" : "stability";
        o.log_decrement = 0;
        char *svg = fixture_svg("campbell", name, &o);
        ticks(svg, "end", &lo, &hi);
        T_CHECK(hi >= zmax && hi < 2 * zmax);
        T_CHECK(strstr(svg, "damping ratio") != NULL);
        api_free(svg);
        o.log_decrement = 1;
        svg = fixture_svg("campbell", name, &o);
        ticks(svg, "end", &lo, &hi);
        T_CHECK(hi >= dmax && hi < 1.5 * dmax);
        T_CHECK(strstr(svg, "logarithmic decrement \xCE\xB4") != NULL);
        api_free(svg);
    }
}

/* The s-plane: Re lambda = -zeta omega_n, Im lambda = omega_d = 2 pi f_d. modal.json: the
 * most damped root is mode 3 (11.35 Hz, zeta 0.061): sigma = -0.061 * 2 pi 11.35 /
 * sqrt(1 - 0.061^2) = -4.36 1/s, Im = 71.3 rad/s. */
T_TEST(plot_options_s_plane)
{
    api_plot_opts o;
    api_plot_opts_init(&o);
    double lo, hi, wd = 2 * 3.14159265358979323846 * 11.35;
    double sigma = -0.061 * wd / sqrt(1 - 0.061 * 0.061);
    T_CHECK_REL(sigma, -4.3579, 1e-3);
    char *svg = fixture_svg("modal", "s-plane", &o);
    T_CHECK(svg && t_svg_well_formed(svg));
    T_CHECK(ticks(svg, "middle", &lo, &hi) >= 3);
    T_CHECK(lo <= sigma && lo > sigma - 2); /* nice 1-2-5 steps of 1 or 2 */
    T_CHECK(hi >= 0);                       /* the imaginary axis is in the plot */
    ticks(svg, "end", &lo, &hi);
    T_CHECK(hi >= wd && hi < wd * 1.5);
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 3);
    /* the overdamped root (sigma = -310.5 1/s) would squash the modes: a note, not drawn */
    T_CHECK(strstr(svg, "1 overdamped root (real, \xCF\x83 = \xE2\x88\x92"
                        "310.5 1/s) not shown") != NULL);
    api_free(svg);
    /* campbell: one marker per finite root (4 modes x 11 speeds, mode 4 null at 2 speeds) */
    svg = fixture_svg("campbell", "s-plane", &o);
    T_CHECK(svg && t_svg_well_formed(svg));
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 4);
    const char *a = svg ? strstr(svg, "data-mode=\"1\"") : NULL;
    const char *b = svg ? strstr(svg, "class=\"mode-labels\"") : NULL;
    size_t circles = 0;
    for (const char *p = a ? strstr(a, "<circle") : NULL; p && p < b; p = strstr(p + 1, "<circle"))
        circles++;
    T_CHECK_EQ(circles, 4 * 11 - 2);
    T_CHECK(strstr(svg, "0 \xE2\x86\x92 500 rpm") != NULL);
    T_CHECK(strstr(svg, "not drawn") == NULL); /* mode 4's nulls are gaps, not dropped points */
    api_free(svg);
}

/* modal.json mode 1: six nodes, forward circular orbits (y = -i x, README) — six forward
 * orbits, each drawn with an arrowhead, and the centreline through six dots. */
T_TEST(plot_options_mode_orbits)
{
    api_plot_opts o;
    api_plot_opts_init(&o);
    o.mode = 1;
    char *svg = fixture_svg("modal", "mode-orbits", &o);
    T_CHECK(svg && t_svg_well_formed(svg));
    T_CHECK(strstr(svg, "Mode 1 orbits") != NULL);
    const char *g = svg ? strstr(svg, "data-mode=\"1\"") : NULL;
    T_CHECK(g != NULL);
    if (g) {
        const char *e = strstr(g, "</g>");
        size_t poly = 0, dots = 0;
        for (const char *p = strstr(g, "<polyline"); p && p < e; p = strstr(p + 1, "<polyline"))
            poly++;
        for (const char *p = strstr(g, "<circle"); p && p < e; p = strstr(p + 1, "<circle"))
            dots++;
        T_CHECK_EQ(poly, 6 * 2 + 1); /* orbit + arrow arc per node, one centreline */
        T_CHECK_EQ(dots, 6);
    }
    api_free(svg);
    o.mode = 9;
    core_err e;
    core_err_clear(&e);
    char *none = NULL;
    size_t len = 0;
    char *res = t_read_data("results/modal.json", &len);
    T_CHECK_EQ(api_plot_svg_opts("modal", res, len, NULL, 0, "mode-orbits", &o, &none, &e),
               CORE_E_INVALID);
    T_CHECK_STR(e.where, "mode");
    T_CHECK(none == NULL);
    free(res);
}

/* Three channels with the same 50 Hz pick-up and 1x, plus ten other labelled peaks: "mains"
 * is labelled once ("... 3 ch"), and only the 8 largest sources get a label. */
T_TEST(plot_options_spectrum_labels)
{
    cJSON *res = cJSON_CreateObject();
    cJSON_AddNumberToObject(res, "df_hz", 0.5);
    cJSON_AddNumberToObject(res, "speed_rpm", 125);
    cJSON_AddNumberToObject(res, "running_hz", 2.0833);
    cJSON *sp = cJSON_AddArrayToObject(res, "spectra");
    for (int c = 0; c < 3; c++) {
        cJSON *s = cJSON_CreateObject();
        cJSON_AddItemToArray(sp, s);
        char name[8];
        snprintf(name, sizeof name, "ch%d", c);
        cJSON_AddStringToObject(s, "name", name);
        cJSON_AddStringToObject(s, "unit", "m/m");
        cJSON *amp = cJSON_AddArrayToObject(s, "amp");
        for (int k = 0; k <= 200; k++)
            cJSON_AddItemToArray(amp, cJSON_CreateNumber(k == 100 ? 4e-7 : 1e-9));
        cJSON *pk = cJSON_AddArrayToObject(s, "peaks");
        struct {
            double f, a;
            const char *l;
        } v[] = {{50, 3e-7, "mains"}, {2.08, 2e-7 + c * 1e-8, "1x"}, {0.5, 1e-6, "unknown"}};
        for (size_t i = 0; i < 3; i++) {
            cJSON *p = cJSON_CreateObject();
            cJSON_AddNumberToObject(p, "freq_hz", v[i].f + 0.01 * c); /* within 2 df */
            cJSON_AddNumberToObject(p, "amp", v[i].a);
            cJSON_AddStringToObject(p, "label", v[i].l);
            cJSON_AddItemToArray(pk, p);
        }
        for (int i = 0; c == 0 && i < 10; i++) { /* ten more sources, smaller */
            cJSON *p = cJSON_CreateObject();
            cJSON_AddNumberToObject(p, "freq_hz", 5 + 8 * i);
            cJSON_AddNumberToObject(p, "amp", 1e-7 - 5e-9 * i);
            cJSON_AddStringToObject(p, "label", "blade_passing");
            cJSON_AddItemToArray(pk, p);
        }
    }
    char *txt = cJSON_PrintUnformatted(res);
    cJSON_Delete(res);
    char *svg = NULL;
    T_CHECK_EQ(api_plot_svg("spectrum", txt, strlen(txt), NULL, 0, "spectrum", 0, &svg, NULL),
               CORE_OK);
    T_CHECK(svg && t_svg_well_formed(svg));
    FILE *f = getenv("HYDROROTOR_PLOT_DUMP") ? fopen("/tmp/dump/fixture-spectrum.svg", "w") : NULL;
    if (f) {
        fputs(svg, f);
        fclose(f);
    }
    T_CHECK_EQ(t_count(svg, ">mains 50 Hz \xC2\xB7 3 ch<"), 1);
    T_CHECK_EQ(t_count(svg, ">1x 2.1 Hz \xC2\xB7 3 ch<"), 1);
    T_CHECK_EQ(t_count(svg, "mains"), 1);
    /* 8 sources labelled: mains, 1x and the 6 largest blade-passing ones (5 ... 45 Hz) */
    T_CHECK_EQ(t_count(svg, ">blade_passing "), 6);
    T_CHECK(strstr(svg, ">blade_passing 45 Hz<") != NULL);
    T_CHECK(strstr(svg, ">blade_passing 53 Hz<") == NULL);
    T_CHECK(strstr(svg, "unknown") == NULL);
    api_free(svg);
    cJSON_free(txt);
}

/* The layout check itself (tests/api/svg_check.c) finds what it must: a tick label over an
 * axis title, a data label over a legend row, a title off the page — and not a clean plot. */
T_TEST(plot_options_layout_check_finds_collisions)
{
    const char *clean = "<svg width=\"800\" height=\"500\"><g class=\"axes\">"
                        "<text x=\"80\" y=\"458\" font-size=\"11\" text-anchor=\"middle\">0</text>"
                        "<text x=\"300\" y=\"478\" font-size=\"13\" text-anchor=\"middle\">speed "
                        "(rpm)</text></g></svg>";
    T_CHECK_EQ(t_svg_text_overlaps(clean, 0, 0, 0, NULL, 0), 0);
    /* the x title 10 px lower than the tick label's baseline: 0.8 em x 13 px above it */
    const char *tick =
        "<svg width=\"800\" height=\"500\"><g class=\"axes\">"
        "<text x=\"300\" y=\"458\" font-size=\"11\" text-anchor=\"middle\">250</text>"
        "<text x=\"300\" y=\"468\" font-size=\"13\" text-anchor=\"middle\">speed "
        "(rpm)</text></g></svg>";
    char rep[256];
    T_CHECK_EQ(t_svg_text_overlaps(tick, 0, 0, 1, rep, sizeof rep), 1);
    T_CHECK(strstr(rep, "[250] overlaps [speed (rpm)]") != NULL);
    /* two data labels (no axis text): only the all-pairs check sees them */
    const char *data = "<svg width=\"800\" height=\"500\"><text x=\"100\" y=\"100\" "
                       "font-size=\"10\">mains 50 Hz</text><text x=\"120\" y=\"104\" "
                       "font-size=\"10\">1x 2.08 Hz</text></svg>";
    T_CHECK_EQ(t_svg_text_overlaps(data, 0, 0, 1, NULL, 0), 0);
    T_CHECK_EQ(t_svg_text_overlaps(data, 0, 0, 0, NULL, 0), 1);
    /* a rotated y title (rotate(-90)) runs up from its anchor: 100 px of text centred at
     * y = 250 covers y 200..300 at x 42..52 — a tick label at x 40..56, y 241..252 hits it */
    const char *rot = "<svg width=\"800\" height=\"500\"><g class=\"axes\"><text x=\"50\" "
                      "y=\"250\" font-size=\"12.5\" text-anchor=\"middle\" transform=\"rotate(-90 "
                      "50,250)\">0123456789abcd</text><text x=\"56\" y=\"250\" font-size=\"11\" "
                      "text-anchor=\"end\">0.25</text></g></svg>";
    T_CHECK_EQ(t_svg_text_overlaps(rot, 0, 0, 1, NULL, 0), 1);
    /* a title wider than the page */
    const char *wide =
        "<svg width=\"200\" height=\"100\"><text x=\"100\" y=\"24\" font-size=\"15\" "
        "text-anchor=\"middle\">a title far too long for this page</text></svg>";
    T_CHECK_EQ(t_svg_text_overlaps(wide, 0, 0, 0, rep, sizeof rep), 1);
    T_CHECK(strstr(rep, "outside the document") != NULL);
}

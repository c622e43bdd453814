/* tests/api/test_plot.c — plots and CSV from stored result documents (api/plot/).
 * Fixtures: the JSON files in tests/data/results, hand-written from the closed forms described in
 * tests/data/results/README.md. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/plot.h"
#include "core/mem.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

typedef struct doc {
    char *text;
    size_t len;
} doc;

static doc load(const char *name)
{
    char rel[128];
    snprintf(rel, sizeof rel, "results/%s", name);
    doc d = {NULL, 0};
    d.text = t_read_data(rel, &d.len);
    return d;
}

/* Render plot of type from fixture result (and unit, may be NULL); NULL on failure. */
static char *render(const char *type,
                    const char *result,
                    const char *unit,
                    const char *plot,
                    size_t mode,
                    core_code *rc,
                    core_err *err)
{
    doc r = load(result), u = unit ? load(unit) : (doc){NULL, 0};
    char *svg = NULL;
    core_err local;
    core_err_clear(&local);
    if (!err)
        err = &local;
    if (!r.text || (unit && !u.text)) {
        *rc = CORE_E_INTERNAL;
    } else {
        *rc = api_plot_svg(type, r.text, r.len, u.text, u.len, plot, mode, &svg, err);
    }
    free(r.text);
    free(u.text);
    return svg;
}

T_TEST(plot_names_per_type)
{
    const char *const *n = api_plot_names("campbell");
    T_CHECK(n != NULL);
    T_CHECK_STR(n[0], "campbell");
    T_CHECK_STR(n[1], "stability");
    T_CHECK_STR(n[2], "root-locus");
    T_CHECK_STR(n[3], "s-plane");
    T_CHECK(n[4] == NULL);
    n = api_plot_names("modal");
    T_CHECK_STR(n[0], "mode-shape");
    T_CHECK_STR(n[1], "mode-orbits");
    T_CHECK_STR(n[2], "root-locus");
    T_CHECK_STR(n[3], "s-plane");
    n = api_plot_names("unbalance_response");
    T_CHECK_STR(n[0], "response");
    T_CHECK_STR(n[2], "bearing-forces");
    T_CHECK(api_plot_names("sweeps") == NULL);
    T_CHECK(api_plot_names(NULL) == NULL);
}

T_TEST(plot_campbell_lines_markers_rated)
{
    core_code rc;
    char *svg = render("campbell", "campbell.json", "unit.json", "campbell", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 4);           /* four tracked modes */
    T_CHECK_EQ(t_count(svg, "class=\"critical-speed\""), 6); /* six crossings */
    T_CHECK_EQ(t_count(svg, "class=\"excitation\""), 2);     /* orders 1 and 2 */
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 1);
    T_CHECK(strstr(svg, "rated 333.3 rpm") != NULL);
    T_CHECK(strstr(svg, ">1\xC3\x97<") != NULL && strstr(svg, ">2\xC3\x97<") != NULL);
    T_CHECK(strstr(svg, "Fixture unit &lt;a&amp;b&gt;") != NULL); /* escaped unit name */
    /* Mode 3 is "mixed" at 0 rpm, then backward: two runs (grey, then red), joined. */
    const char *g3 = strstr(svg, "data-mode=\"3\"");
    T_CHECK(g3 != NULL);
    if (g3) {
        size_t len = (size_t)(strstr(g3, "</g>") - g3);
        char *grp = malloc(len + 1);
        memcpy(grp, g3, len);
        grp[len] = '\0';
        T_CHECK_EQ(t_count(grp, "<polyline"), 2);
        free(grp);
    }
    T_CHECK(strstr(svg, "frequency (Hz)") != NULL); /* the secondary axis */
    api_free(svg);

    svg = render("campbell", "campbell.json", "unit_norated.json", "campbell", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 0);
    api_free(svg);
    svg = render("campbell", "campbell.json", NULL, "campbell", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 0);
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 4);
    api_free(svg);
}

/* Without "orders" in the result, the excitation lines come from the critical speeds. */
T_TEST(plot_campbell_orders_from_crossings)
{
    const char *res = "{\"speed_rpm\":[0,100],\"modes\":[{\"index\":1,\"freq_hz\":[2,2],"
                      "\"damping_ratio\":[0.01,0.01],\"whirl\":[\"forward\",\"forward\"]}],"
                      "\"critical_speeds\":[{\"order\":1,\"mode\":1,\"whirl\":\"forward\","
                      "\"speed_rpm\":120,\"freq_hz\":2},{\"order\":3,\"mode\":1,\"whirl\":"
                      "\"forward\",\"speed_rpm\":40,\"freq_hz\":2}]}";
    char *svg = NULL;
    T_CHECK_EQ(api_plot_svg("campbell", res, strlen(res), NULL, 0, "campbell", 0, &svg, NULL),
               CORE_OK);
    T_CHECK_EQ(t_count(svg, "class=\"excitation\""), 2);
    T_CHECK(strstr(svg, ">3\xC3\x97<") != NULL);
    api_free(svg);
}

/* A critically damped crossing (API 684: AF < 2.5) is a hollow marker with its own legend
 * entry; an ordinary one keeps the filled marker; results without the flag draw as before. */
T_TEST(plot_campbell_critically_damped_marker)
{
    const char *res = "{\"speed_rpm\":[0,100],\"modes\":[{\"index\":1,\"freq_hz\":[2,2],"
                      "\"damping_ratio\":[0.3,0.3],\"whirl\":[\"forward\",\"forward\"]}],"
                      "\"critical_speeds\":[{\"order\":1,\"mode\":1,\"whirl\":\"forward\","
                      "\"speed_rpm\":120,\"freq_hz\":2,\"damping_ratio\":0.3,"
                      "\"critically_damped\":true},{\"order\":3,\"mode\":1,\"whirl\":"
                      "\"forward\",\"speed_rpm\":40,\"freq_hz\":2,\"critically_damped\":false}]}";
    char *svg = NULL;
    T_CHECK_EQ(api_plot_svg("campbell", res, strlen(res), NULL, 0, "campbell", 0, &svg, NULL),
               CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"critical-speed critically-damped\""), 1);
    T_CHECK_EQ(t_count(svg, "class=\"critical-speed\""), 1);
    T_CHECK_EQ(t_count(svg, "critically damped AF&lt;2.5"), 1);
    api_free(svg);
    /* all crossings critically damped: no "critical speed" legend entry for filled markers */
    const char *all = "{\"speed_rpm\":[0,100],\"modes\":[{\"index\":1,\"freq_hz\":[2,2],"
                      "\"damping_ratio\":[0.3,0.3],\"whirl\":[\"forward\",\"forward\"]}],"
                      "\"critical_speeds\":[{\"order\":1,\"mode\":1,\"whirl\":\"forward\","
                      "\"speed_rpm\":120,\"freq_hz\":2,\"critically_damped\":true}]}";
    T_CHECK_EQ(api_plot_svg("campbell", all, strlen(all), NULL, 0, "campbell", 0, &svg, NULL),
               CORE_OK);
    T_CHECK(strstr(svg, ">critical speed<") == NULL);
    T_CHECK_EQ(t_count(svg, "class=\"critical-speed critically-damped\""), 1);
    api_free(svg);
}

T_TEST(plot_stability_and_campbell_locus)
{
    core_code rc;
    char *svg = render("campbell", "campbell.json", "unit.json", "stability", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 4);
    /* Mode 3's zeta = 0.01 - 5e-5 speed turns negative above 200 rpm: the band is drawn. */
    T_CHECK(strstr(svg, "unstable (\xCE\xB6 &lt; 0)") != NULL);
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 1);
    api_free(svg);

    svg = render("campbell", "campbell.json", "unit.json", "root-locus", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 4);
    T_CHECK_EQ(t_count(svg, "class=\"arrow\""), 4); /* one arrowhead per locus */
    T_CHECK(strstr(svg, "natural frequency (Hz)") != NULL);
    api_free(svg);
}

T_TEST(plot_mode_shape_components)
{
    core_code rc;
    char *svg = render("modal", "modal.json", "unit.json", "mode-shape", 2, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK(strstr(svg, "Mode 2: 5.288 Hz") != NULL);
    T_CHECK(strstr(svg, "forward") != NULL);
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 1);
    T_CHECK_EQ(t_count(svg, "class=\"components\""), 1);
    T_CHECK(strstr(svg, "upper guide (z = 0 m)") != NULL);
    T_CHECK(strstr(svg, "turbine guide (z = 2.3 m)") != NULL);
    T_CHECK(strstr(svg, "generator rotor (z = 1.2 m)") != NULL);
    T_CHECK(strstr(svg, "rigid body 2 (z = 2.5 m)") != NULL); /* unnamed: default name */
    T_CHECK(strstr(svg, "turbine (z = 2.5 m)") != NULL);
    T_CHECK(strstr(svg, "generator (z = 1.2 m)") != NULL);
    T_CHECK_EQ(t_count(svg, "<polygon points"), 2); /* envelope band + turbine symbol */
    api_free(svg);

    /* mode 0 = the first mode; without a unit there are no components. */
    svg = render("modal", "modal.json", NULL, "mode-shape", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK(strstr(svg, "Mode 1: 4.712 Hz") != NULL);
    T_CHECK_EQ(t_count(svg, "class=\"components\""), 0);
    api_free(svg);

    core_err err;
    core_err_clear(&err);
    svg = render("modal", "modal.json", NULL, "mode-shape", 4, &rc, &err);
    T_CHECK_EQ(rc, CORE_E_INVALID);
    T_CHECK(svg == NULL);
    T_CHECK_STR(err.where, "mode");
}

T_TEST(plot_modal_root_locus)
{
    core_code rc;
    char *svg = render("modal", "modal.json", "unit.json", "root-locus", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"mode\""), 3);
    T_CHECK(strstr(svg, "1 overdamped root") != NULL);
    api_free(svg);
}

T_TEST(plot_unbalance_response_and_forces)
{
    core_code rc;
    char *svg =
        render("unbalance_response", "unbalance.json", "unit.json", "response", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"point\""), 2);
    T_CHECK_EQ(t_count(svg, "class=\"phase\""), 2);
    /* Amplitudes up to ~1e-4 m read in micrometres. */
    T_CHECK(strstr(svg, "orbit major semi-axis (\xC2\xB5m)") != NULL);
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 2); /* both panels */
    T_CHECK(strstr(svg, "generator rotor") != NULL);
    api_free(svg);

    svg = render("unbalance_response", "unbalance.json", NULL, "response-log", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK(strstr(svg, "<tspan") != NULL); /* decade labels */
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 0);
    api_free(svg);

    svg =
        render("unbalance_response", "unbalance.json", "unit.json", "bearing-forces", 0, &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"bearing\""), 2);
    T_CHECK(strstr(svg, "(kN)") != NULL); /* forces up to ~1e4 N */
    T_CHECK(strstr(svg, "turbine guide") != NULL);
    api_free(svg);
}

T_TEST(plot_errors)
{
    core_err err;
    core_err_clear(&err);
    core_code rc;
    char *svg = render("campbell", "campbell.json", NULL, "bode", 0, &rc, &err);
    T_CHECK_EQ(rc, CORE_E_INVALID);
    T_CHECK(svg == NULL);
    T_CHECK_STR(err.where, "plot");
    core_err_clear(&err);
    svg = render("modal", "modal.json", NULL, "campbell", 0, &rc, &err); /* wrong type */
    T_CHECK_EQ(rc, CORE_E_INVALID);
    T_CHECK_STR(err.where, "plot");
    core_err_clear(&err);
    svg = render("sweeps", "modal.json", NULL, "response", 0, &rc, &err);
    T_CHECK_EQ(rc, CORE_E_INVALID);
    T_CHECK_STR(err.where, "type");
    core_err_clear(&err);
    svg = render("campbell", "campbell.json", NULL, NULL, 0, &rc, &err);
    T_CHECK_EQ(rc, CORE_E_INVALID);

    /* Not JSON / missing members / a broken unit document. */
    const char *bad = "{\"speed_rpm\": [1, 2";
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("campbell", bad, strlen(bad), NULL, 0, "campbell", 0, &svg, &err),
               CORE_E_INVALID);
    T_CHECK_STR(err.where, "result");
    const char *empty = "{}";
    const char *types[] = {"campbell", "campbell",           "campbell",          "modal",
                           "modal",    "unbalance_response", "unbalance_response"};
    const char *plots[] = {"campbell",   "stability", "root-locus",    "mode-shape",
                           "root-locus", "response",  "bearing-forces"};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        core_err_clear(&err);
        svg = (char *)"x";
        T_CHECK_EQ(api_plot_svg(types[i], empty, 2, NULL, 0, plots[i], 0, &svg, &err),
                   CORE_E_INVALID);
        T_CHECK(svg == NULL);
        T_CHECK_STR(err.where, "result");
    }
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("campbell", empty, 2, "{", 1, "campbell", 0, &svg, &err),
               CORE_E_INVALID);
    T_CHECK_STR(err.where, "unit");
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("campbell", NULL, 0, NULL, 0, "campbell", 0, &svg, &err),
               CORE_E_INVALID);
    /* A modal result with no modes has no mode shape to draw. */
    const char *none = "{\"speed_rpm\": 100, \"modes\": []}";
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("modal", none, strlen(none), NULL, 0, "mode-shape", 0, &svg, &err),
               CORE_E_INVALID);
    T_CHECK_STR(err.where, "mode");
    /* The CSV side. */
    char *csv = NULL;
    core_err_clear(&err);
    T_CHECK_EQ(api_result_csv("sweep", empty, 2, &csv, &err), CORE_E_INVALID);
    T_CHECK_EQ(api_result_csv("campbell", bad, strlen(bad), &csv, &err), CORE_E_INVALID);
    T_CHECK_EQ(api_result_csv("campbell", empty, 2, &csv, &err), CORE_E_INVALID);
    T_CHECK_EQ(api_result_csv("modal", empty, 2, &csv, &err), CORE_E_INVALID);
    T_CHECK_EQ(api_result_csv("unbalance_response", empty, 2, &csv, &err), CORE_E_INVALID);
    T_CHECK(csv == NULL);
}

/* Every plot of every fixture with each core_malloc failing in turn: CORE_E_NOMEM, no leak
 * (ASan), then success once the fault count passes the last allocation. */
T_TEST(plot_oom_each_allocation)
{
    static const struct {
        const char *type, *result, *plot;
    } cases[] = {{"campbell", "campbell.json", "campbell"},
                 {"campbell", "campbell.json", "stability"},
                 {"campbell", "campbell.json", "root-locus"},
                 {"campbell", "campbell.json", "s-plane"},
                 {"modal", "modal.json", "mode-shape"},
                 {"modal", "modal.json", "mode-orbits"},
                 {"modal", "modal.json", "root-locus"},
                 {"modal", "modal.json", "s-plane"},
                 {"unbalance_response", "unbalance.json", "response"},
                 {"unbalance_response", "unbalance.json", "bearing-forces"}};
    doc u = load("unit.json");
    T_CHECK(u.text != NULL);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        doc r = load(cases[c].result);
        int ok = 0;
        for (long n = 1; n < 200 && !ok; n++) {
            char *svg = NULL;
            core_fault_arm(n);
            core_code rc = api_plot_svg(cases[c].type, r.text, r.len, u.text, u.len, cases[c].plot,
                                        1, &svg, NULL);
            int hit = core_fault_hit();
            core_fault_arm(0);
            if (hit) {
                T_CHECK_EQ(rc, CORE_E_NOMEM);
                T_CHECK(svg == NULL);
            } else {
                T_CHECK_EQ(rc, CORE_OK);
                ok = 1;
            }
            api_free(svg);
        }
        T_CHECK(ok);
        for (long n = 1; n < 50; n++) {
            char *csv = NULL;
            core_fault_arm(n);
            core_code rc = api_result_csv(cases[c].type, r.text, r.len, &csv, NULL);
            int hit = core_fault_hit();
            core_fault_arm(0);
            api_free(csv);
            if (!hit) {
                T_CHECK_EQ(rc, CORE_OK);
                break;
            }
            T_CHECK_EQ(rc, CORE_E_NOMEM);
        }
        free(r.text);
    }
    free(u.text);
}

static char *csv_of(const char *type, const char *result)
{
    doc r = load(result);
    char *csv = NULL;
    core_code rc = r.text ? api_result_csv(type, r.text, r.len, &csv, NULL) : CORE_E_INTERNAL;
    free(r.text);
    return rc == CORE_OK ? csv : NULL;
}

/* The line (without CRLF) number `line` (0-based) of text into out. */
static void line_of(const char *text, size_t line, char *out, size_t n)
{
    const char *p = text;
    for (size_t i = 0; i < line && p; i++) {
        p = strchr(p, '\n');
        if (p)
            p++;
    }
    out[0] = '\0';
    if (!p)
        return;
    size_t len = strcspn(p, "\r\n");
    if (len >= n)
        len = n - 1;
    memcpy(out, p, len);
    out[len] = '\0';
}

T_TEST(plot_csv_campbell)
{
    char *csv = csv_of("campbell", "campbell.json");
    T_CHECK(csv != NULL);
    char l[512];
    line_of(csv, 0, l, sizeof l);
    T_CHECK_STR(l, "speed_rpm,mode1_freq_hz,mode1_damping_ratio,mode1_whirl,mode2_freq_hz,"
                   "mode2_damping_ratio,mode2_whirl,mode3_freq_hz,mode3_damping_ratio,"
                   "mode3_whirl,mode4_freq_hz,mode4_damping_ratio,mode4_whirl");
    /* Fixture at 0 rpm: f = 5, 5, 12, 12 Hz; zeta 0.02, 0.03, 0.01, 0.05. */
    line_of(csv, 1, l, sizeof l);
    T_CHECK_STR(l, "0,5,0.02,backward,5,0.03,forward,12,0.01,mixed,12,0.05,forward");
    /* 450 rpm: mode 4 does not exist there (null -> empty cells). */
    line_of(csv, 10, l, sizeof l);
    T_CHECK(strncmp(l, "450,4.1,0.0155,backward,", 24) == 0);
    T_CHECK(strstr(l, ",backward,,,") != NULL);
    /* header + 11 speeds, an empty line, the critical speeds' header and its 6 rows */
    T_CHECK_EQ(t_count(csv, "\r\n"), 20);
    line_of(csv, 12, l, sizeof l);
    T_CHECK_STR(l, "");
    line_of(csv, 13, l, sizeof l);
    T_CHECK_STR(l, "critical_speed_rpm,order,mode,whirl,freq_hz,damping_ratio,"
                   "amplification_factor,critically_damped");
    /* closed form s = 60 a / (k - 60 b): mode 1 (a = 5 Hz, b = -0.002 Hz/rpm), order 1:
     * 300 / 1.12 = 267.857 rpm at 4.464 Hz; the fixture has no damping data for crossings */
    line_of(csv, 14, l, sizeof l);
    T_CHECK_STR(l, "267.857143,1,1,backward,4.464286,,,");
    T_CHECK(strtod(l, NULL) * 1.12 / 300 > 1 - 1e-6 && strtod(l, NULL) * 1.12 / 300 < 1 + 1e-6);
    line_of(csv, 19, l, sizeof l); /* order 2, mode 3: 720 / 2.6 = 276.923 rpm */
    T_CHECK(strncmp(l, "276.923077,2,3,backward,9.230769", 32) == 0);
    api_free(csv);
}

T_TEST(plot_csv_modal_and_unbalance)
{
    char *csv = csv_of("modal", "modal.json");
    T_CHECK(csv != NULL);
    char l[512];
    line_of(csv, 0, l, sizeof l);
    T_CHECK_STR(l, "speed_rpm,mode,freq_hz,freq_rpm,natural_freq_hz,damping_ratio,"
                   "log_decrement,whirl,whirl_ratio");
    line_of(csv, 2, l, sizeof l);
    T_CHECK(strncmp(l, "150,2,5.288,", 12) == 0);
    T_CHECK(strstr(l, ",forward,1") != NULL);
    T_CHECK_EQ(t_count(csv, "\r\n"), 4); /* header + 3 modes */
    api_free(csv);

    csv = csv_of("unbalance_response", "unbalance.json");
    T_CHECK(csv != NULL);
    line_of(csv, 0, l, sizeof l);
    T_CHECK_STR(l, "speed_rpm,point,node,z_m,x_amplitude_m,x_phase_deg,y_amplitude_m,"
                   "y_phase_deg,major_m,minor_m,whirl");
    line_of(csv, 2, l, sizeof l); /* speed 100, second point */
    T_CHECK(strncmp(l, "100,turbine,5,2.5,", 18) == 0);
    T_CHECK(strstr(l, ",forward") != NULL);
    T_CHECK_EQ(t_count(csv, "\r\n"), 11); /* header + 5 speeds x 2 points */
    api_free(csv);

    /* A name with a comma and quotes is quoted (RFC 4180). */
    const char *res = "{\"speed_rpm\":[1],\"points\":[{\"name\":\"a,\\\"b\\\"\",\"node\":0,"
                      "\"z\":0,\"major\":[1e-6]}]}";
    char *c2 = NULL;
    T_CHECK_EQ(api_result_csv("unbalance_response", res, strlen(res), &c2, NULL), CORE_OK);
    T_CHECK(strstr(c2, "1,\"a,\"\"b\"\"\",0,0,,,,,1e-06,,") != NULL);
    api_free(c2);
}

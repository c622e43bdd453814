/* tests/api/test_plot_support.c — the bearing-support plots of unbalance_response results
 * ("support-response", "support-forces" in api/plot/unbalance.c).
 *
 * Two inputs: examples/kaplan_45mw_brackets.json run through api_job (two supported bearings
 * of three), whose plots are checked against the numbers parsed back from the result JSON in
 * the test; and a hand-made result whose values (written below) give known ground/bearing
 * force ratios 1.25, 0.9 and 1.4. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/plot.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

static char *ps_read(const char *rel)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", t_srcdir(), rel);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *s = NULL;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0)
        n = ftell(f);
    if (n >= 0 && fseek(f, 0, SEEK_SET) == 0)
        s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s)
        s[n] = '\0';
    fclose(f);
    return s;
}

static char *
ps_render(const char *result, const char *unit, const char *plot, core_code *rc, core_err *err)
{
    char *svg = NULL;
    core_err local;
    core_err_clear(&local);
    *rc = api_plot_svg("unbalance_response", result, strlen(result), unit, unit ? strlen(unit) : 0,
                       plot, 0, &svg, err ? err : &local);
    return svg;
}

/* The text of the nth (from 0) group <g ... class="cls" ...> of svg up to its first "</g>" (a
 * copy, free with free; our writer nests no groups in these); NULL when absent. */
static char *ps_group(const char *svg, const char *cls, size_t nth)
{
    char needle[64];
    snprintf(needle, sizeof needle, " class=\"%s\"", cls);
    const char *a = svg;
    for (size_t i = 0; a && i <= nth; i++) {
        a = strstr(a, needle);
        if (a && i < nth)
            a++;
    }
    if (!a)
        return NULL;
    const char *b = strstr(a, "</g>");
    if (!b)
        return NULL;
    size_t n = (size_t)(b - a);
    char *out = malloc(n + 1);
    if (out) {
        memcpy(out, a, n);
        out[n] = '\0';
    }
    return out;
}

/* Largest and smallest left-axis tick label (text-anchor end) in one axes group. */
static int ps_tick_range(const char *axes, double *lo, double *hi)
{
    int n = 0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (const char *p = strstr(axes, "<text"); p; p = strstr(p + 1, "<text")) {
        const char *close = strchr(p, '>');
        const char *end = strstr(p, "</text>");
        if (!close || !end)
            break;
        /* Tick labels of the left axis are the end-anchored texts without a rotation. */
        size_t head = (size_t)(close - p);
        char tag[256];
        snprintf(tag, sizeof tag, "%.*s", (int)(head < 255 ? head : 255), p);
        if (!strstr(tag, "text-anchor=\"end\"") || strstr(tag, "rotate"))
            continue;
        char *stop = NULL;
        double v = strtod(close + 1, &stop);
        if (stop == close + 1 || stop != end)
            continue;
        *lo = fmin(*lo, v);
        *hi = fmax(*hi, v);
        n++;
    }
    return n;
}

/* Largest finite value of arr (a JSON array of numbers). */
static double ps_arr_max(const cJSON *arr)
{
    double m = -INFINITY;
    const cJSON *e;
    cJSON_ArrayForEach(e, arr)
    {
        if (cJSON_IsNumber(e))
            m = fmax(m, e->valuedouble);
    }
    return m;
}

static const cJSON *ps_bearing(const cJSON *res, const char *name)
{
    const cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(res, "bearings"))
    {
        const cJSON *n = cJSON_GetObjectItemCaseSensitive(e, "name");
        if (cJSON_IsString(n) && strcmp(n->valuestring, name) == 0)
            return e;
    }
    return NULL;
}

/* Prefix factor of a y-axis title "(... (<prefix>N)" or "(<prefix>m)": value in SI = label *
 * factor. */
static double ps_prefix_factor(const char *svg, const char *unit)
{
    static const struct {
        const char *p;
        double f;
    } pre[] = {{"G", 1e9},  {"M", 1e6},         {"k", 1e3}, {"", 1},
               {"m", 1e-3}, {"\xC2\xB5", 1e-6}, {"n", 1e-9}};
    for (size_t i = 0; i < sizeof pre / sizeof pre[0]; i++) {
        char t[16];
        snprintf(t, sizeof t, "(%s%s)</text>", pre[i].p, unit);
        if (strstr(svg, t))
            return pre[i].f;
    }
    return NAN;
}

/* The example: supports on the two generator guides, none on the turbine guide. */
T_TEST(plot_support_example_lines_legend_axis)
{
    char *unit = ps_read("examples/kaplan_45mw_brackets.json");
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    const char *req = "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 10, \"to\": "
                      "240, \"steps\": 24}, \"nodes\": [\"generator rotor\"]}";
    char *result = t_job_run(unit, req, 1, 0, NULL);
    T_CHECK(result != NULL);
    cJSON *res = result ? cJSON_ParseWithLengthOpts(result, strlen(result), NULL, 0) : NULL;
    const cJSON *sup = cJSON_GetObjectItemCaseSensitive(res, "supports");
    T_CHECK_EQ(cJSON_GetArraySize(sup), 2);
    if (!res || cJSON_GetArraySize(sup) != 2)
        goto done;

    /* Largest displacement (major, x, y) and force (ground and bearing) in the JSON. */
    double umax = 0, fmax_ = 0;
    const cJSON *s;
    cJSON_ArrayForEach(s, sup)
    {
        umax = fmax(umax, ps_arr_max(cJSON_GetObjectItemCaseSensitive(s, "major")));
        umax = fmax(umax, ps_arr_max(cJSON_GetObjectItemCaseSensitive(
                              cJSON_GetObjectItemCaseSensitive(s, "x"), "amplitude")));
        umax = fmax(umax, ps_arr_max(cJSON_GetObjectItemCaseSensitive(
                              cJSON_GetObjectItemCaseSensitive(s, "y"), "amplitude")));
        fmax_ = fmax(fmax_, ps_arr_max(cJSON_GetObjectItemCaseSensitive(s, "max")));
        const cJSON *b =
            ps_bearing(res, cJSON_GetObjectItemCaseSensitive(s, "bearing")->valuestring);
        T_CHECK(b != NULL);
        if (b)
            fmax_ = fmax(fmax_, ps_arr_max(cJSON_GetObjectItemCaseSensitive(b, "max")));
    }
    T_CHECK(umax > 0 && fmax_ > 0);

    static const char *const plots[] = {"support-response", "support-forces"};
    for (int q = 0; q < 2; q++) {
        core_code rc;
        char *svg = ps_render(result, unit, plots[q], &rc, NULL);
        T_CHECK_EQ(rc, CORE_OK);
        if (!svg)
            continue;
        T_CHECK_EQ(t_svg_well_formed(svg), 1);
        /* One line group per support; the force plot adds the bearing's line and the ratio. */
        T_CHECK_EQ(t_count(svg, "class=\"support\""), 2);
        T_CHECK_EQ(t_count(svg, "class=\"bearing\""), q == 1 ? 2 : 0);
        T_CHECK_EQ(t_count(svg, "class=\"ratio\""), q == 1 ? 2 : 0);
        T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), q == 1 ? 2 : 1); /* 125 rpm */
        /* Legend rows are the supports' bearing names; the unsupported turbine guide is not
         * in the plot at all. */
        char *lg = ps_group(svg, "legend", 0);
        T_CHECK(lg != NULL);
        cJSON_ArrayForEach(s, sup)
        {
            const char *name = cJSON_GetObjectItemCaseSensitive(s, "bearing")->valuestring;
            T_CHECK(lg && strstr(lg, name) != NULL);
        }
        T_CHECK(lg && strstr(lg, "upper generator guide") && strstr(lg, "lower generator guide"));
        T_CHECK(strstr(svg, "turbine guide") == NULL);
        free(lg);
        /* The (top) y axis covers the largest value of the JSON, within one nice step. */
        char *axes = ps_group(svg, "axes", 0);
        double lo, hi;
        T_CHECK(axes && ps_tick_range(axes, &lo, &hi) >= 3);
        double f = ps_prefix_factor(svg, q == 0 ? "m" : "N");
        double want = q == 0 ? umax : fmax_;
        T_CHECK(isfinite(f));
        T_CHECK_ABS(lo, 0.0, 0.0);
        T_CHECK(hi * f >= want);
        T_CHECK(hi * f <= 2 * want);
        free(axes);
        api_free(svg);
    }
    /* Displacements of ~1e-6 m read in micrometres, forces of ~1e3 N in kN. */
    core_code rc;
    char *svg = ps_render(result, unit, "support-response", &rc, NULL);
    T_CHECK(svg && strstr(svg, "support displacement amplitude (\xC2\xB5m)") != NULL);
    api_free(svg);
    svg = ps_render(result, unit, "support-forces", &rc, NULL);
    T_CHECK(svg && strstr(svg, "peak force over a revolution (kN)") != NULL);
    api_free(svg);
    T_CHECK_EQ(api_plot_offered("unbalance_response", "support-forces", result, strlen(result)), 1);
done:
    cJSON_Delete(res);
    api_free(result);
    free(unit);
}

/* Hand-made: bracket A (ground 1250, 4500, 9800 N over bearing 1000, 5000, 7000 N: ratios
 * 1.25, 0.9, 1.4) and bracket B, whose bearing is missing from "bearings" (a ground line, no
 * bearing line, no ratio). Displacements up to 3.75e-4 m (x of B). */
static const char hand[] =
    "{\"speed_rpm\": [60, 150, 240],"
    " \"bearings\": [{\"name\": \"bracket A\", \"max\": [1000, 5000, 7000]},"
    "               {\"name\": \"other\", \"max\": [1, 2, 3]}],"
    " \"supports\": ["
    "  {\"bearing\": \"bracket A\", \"node\": 1, \"z\": 0.5,"
    "   \"x\": {\"amplitude\": [1.5e-5, 9.25e-5, 2.0e-4], \"phase_deg\": [0, -10, -20]},"
    "   \"y\": {\"amplitude\": [1.0e-5, 8.0e-5, 1.5e-4], \"phase_deg\": [-90, -100, -110]},"
    "   \"major\": [1.6e-5, 9.5e-5, 2.1e-4], \"minor\": [0.9e-5, 7.5e-5, 1.4e-4],"
    "   \"max\": [1250, 4500, 9800]},"
    "  {\"bearing\": \"bracket B\", \"node\": 3, \"z\": 2.5,"
    "   \"x\": {\"amplitude\": [2.0e-5, 1.0e-4, 3.75e-4], \"phase_deg\": [0, 0, 0]},"
    "   \"y\": {\"amplitude\": [2.0e-5, 1.0e-4, 3.5e-4], \"phase_deg\": [0, 0, 0]},"
    "   \"major\": [2.0e-5, 1.0e-4, 3.7e-4], \"minor\": [2.0e-5, 1.0e-4, 3.4e-4],"
    "   \"max\": [300, 600, 900]}]}";

T_TEST(plot_support_hand_made_ratio_and_missing_bearing)
{
    core_code rc;
    char *svg = ps_render(hand, NULL, "support-forces", &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK(svg != NULL);
    if (!svg)
        return;
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"support\""), 2);
    T_CHECK_EQ(t_count(svg, "class=\"bearing\""), 1); /* bracket B has no bearing entry */
    T_CHECK_EQ(t_count(svg, "class=\"ratio\""), 1);
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 0); /* no unit: no rated speed */
    T_CHECK(strstr(svg, "(kN)</text>") != NULL);
    T_CHECK(strstr(svg, ">other<") == NULL); /* bearings without a support are not drawn */
    /* Force axis: 0 .. at least 9.8 kN (the largest value, a ground force); ratio axis covers
     * 0.9 .. 1.4 and 1. */
    char *axes = ps_group(svg, "axes", 0);
    double lo, hi;
    T_CHECK(axes && ps_tick_range(axes, &lo, &hi) >= 3);
    T_CHECK_ABS(lo, 0.0, 0.0);
    T_CHECK(hi >= 9.8 && hi <= 2 * 9.8);
    free(axes);
    axes = ps_group(svg, "axes", 1);
    T_CHECK(axes && ps_tick_range(axes, &lo, &hi) >= 2);
    T_CHECK(lo <= 0.9 && hi >= 1.4);
    free(axes);
    /* The ratio line: three points, data 1.25, 0.9, 1.4 on the ratio axis (pixels increase
     * downwards, so the second point is lowest, the third highest). */
    char *ratio = ps_group(svg, "ratio", 0);
    double py[3] = {NAN, NAN, NAN};
    const char *pts = ratio ? strstr(ratio, "points=\"") : NULL;
    if (pts) {
        pts += 8;
        for (int i = 0; i < 3; i++) {
            double px;
            int used = 0;
            if (sscanf(pts, "%lf,%lf%n", &px, &py[i], &used) != 2)
                break;
            pts += used;
        }
    }
    T_CHECK(py[1] > py[0] && py[0] > py[2]);
    /* Linear axis: (py0 - py1) / (py2 - py1) = (1.25 - 0.9) / (1.4 - 0.9) = 0.7. */
    T_CHECK_REL((py[0] - py[1]) / (py[2] - py[1]), 0.7, 1e-4);
    free(ratio);
    api_free(svg);

    svg = ps_render(hand, NULL, "support-response", &rc, NULL);
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(t_svg_well_formed(svg), 1);
    T_CHECK_EQ(t_count(svg, "class=\"support\""), 2);
    /* Three lines per support: major, x, y. */
    char *g = ps_group(svg, "support", 0);
    T_CHECK(g && t_count(g, "<polyline") == 3);
    free(g);
    char *lg = ps_group(svg, "legend", 0);
    T_CHECK(lg && strstr(lg, "bracket A") && strstr(lg, "bracket B"));
    free(lg);
    /* 3.75e-4 m (x amplitude of B, above its major 3.7e-4 in this made-up data) in um. */
    T_CHECK(strstr(svg, "(\xC2\xB5m)</text>") != NULL);
    axes = ps_group(svg, "axes", 0);
    T_CHECK(axes && ps_tick_range(axes, &lo, &hi) >= 3);
    T_CHECK(hi >= 375 && hi <= 750);
    free(axes);
    api_free(svg);

    /* With a unit: the rated speed is marked. */
    const char *unit = "{\"name\": \"test unit\", \"rated_speed_rpm\": 187.5}";
    svg = ps_render(hand, unit, "support-forces", &rc, NULL);
    T_CHECK_EQ(t_count(svg, "class=\"rated-speed\""), 2);
    T_CHECK(strstr(svg, "rated 187.5 rpm") != NULL);
    api_free(svg);
}

T_TEST(plot_support_refused_without_supports)
{
    const char *const *n = api_plot_names("unbalance_response");
    int has_r = 0, has_f = 0;
    for (size_t i = 0; n && n[i]; i++) {
        has_r |= strcmp(n[i], "support-response") == 0;
        has_f |= strcmp(n[i], "support-forces") == 0;
    }
    T_CHECK(has_r && has_f);

    const char *none[] = {
        "{\"speed_rpm\": [60, 150], \"bearings\": [{\"name\": \"a\", \"max\": [1, 2]}]}",
        "{\"speed_rpm\": [60, 150], \"supports\": []}",
        "{\"speed_rpm\": [60, 150], \"supports\": null}"};
    static const char *const plots[] = {"support-response", "support-forces"};
    for (size_t i = 0; i < sizeof none / sizeof none[0]; i++) {
        for (int q = 0; q < 2; q++) {
            core_err err;
            core_err_clear(&err);
            core_code rc;
            char *svg = ps_render(none[i], NULL, plots[q], &rc, &err);
            T_CHECK_EQ(rc, CORE_E_INVALID);
            T_CHECK(svg == NULL);
            T_CHECK_STR(err.where, "result");
            T_CHECK_STR(err.detail, "the result has no supports");
            T_CHECK_EQ(api_plot_offered("unbalance_response", plots[q], none[i], strlen(none[i])),
                       0);
        }
        /* The other unbalance plots stay offered. */
        T_CHECK_EQ(api_plot_offered("unbalance_response", "response", none[i], strlen(none[i])), 1);
    }
    /* No speeds: a bad result, as for the other plots. */
    const char *nospeed = "{\"supports\": [{\"bearing\": \"a\", \"max\": [1]}]}";
    core_err err;
    core_err_clear(&err);
    core_code rc;
    char *svg = ps_render(nospeed, NULL, "support-forces", &rc, &err);
    T_CHECK_EQ(rc, CORE_E_INVALID);
    T_CHECK(svg == NULL);
    T_CHECK_STR(err.where, "result");
    T_CHECK(strstr(err.detail, "speed_rpm") != NULL);
    /* api_plot_offered: unknown plot, type, or a result that is not JSON. */
    T_CHECK_EQ(api_plot_offered("unbalance_response", "bode", hand, strlen(hand)), 0);
    T_CHECK_EQ(api_plot_offered("sweeps", "response", hand, strlen(hand)), 0);
    T_CHECK_EQ(api_plot_offered("unbalance_response", NULL, hand, strlen(hand)), 0);
    T_CHECK_EQ(api_plot_offered("unbalance_response", "support-response", "{", 1), 0);
    T_CHECK_EQ(api_plot_offered("unbalance_response", "support-response", hand, strlen(hand)), 1);
    T_CHECK_EQ(api_plot_offered("modal", "mode-shape", "{", 1), 1); /* names only */
}

/* Each core_malloc failing in turn: CORE_E_NOMEM and no leak (ASan), then success. */
T_TEST(plot_support_oom_each_allocation)
{
    static const char *const plots[] = {"support-response", "support-forces"};
    const char *unit = "{\"rated_speed_rpm\": 187.5}";
    for (int q = 0; q < 2; q++) {
        int ok = 0;
        long hits = 0;
        for (long n = 1; n < 200 && !ok; n++) {
            char *svg = NULL;
            core_fault_arm(n);
            core_code rc = api_plot_svg("unbalance_response", hand, strlen(hand), unit,
                                        strlen(unit), plots[q], 0, &svg, NULL);
            int hit = core_fault_hit();
            core_fault_arm(0);
            if (hit) {
                T_CHECK_EQ(rc, CORE_E_NOMEM);
                T_CHECK(svg == NULL);
                hits++;
            } else {
                T_CHECK_EQ(rc, CORE_OK);
                ok = 1;
            }
            api_free(svg);
        }
        T_CHECK(ok);
        T_CHECK(hits >= 4); /* speeds, the series, the document buffer */
    }
}

/* tests/api/test_plot_layout.c — every plot of every example result is laid out so that no
 * text intersects another (axis titles and tick labels above all, but data labels, legends and
 * notes too) and none leaves the document (tests/api/svg_check.c estimates text boxes from
 * font size x character count).
 *
 * The examples: each examples/requests/NAME.json on the examples/UNIT.json whose name is the
 * longest prefix of NAME (as examples/README.md pairs them; the bifurcation cut to 21 speeds
 * to keep the suite fast — the plots are the same kinds), and the measurement analyses of
 * examples/README.md on examples/measurements (records inline). Every plot name the result
 * offers is rendered, every mode of a mode shape, every bearing of a bearing plot, and the
 * query options (?fmax_hz=, ?damping=log_decrement); then a static and a bracket-supported
 * unbalance case for the plots no example request shows. HYDROROTOR_PLOT_DUMP=DIR writes the SVGs
 * there, to look at them. */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/plot.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

/* Count of items of the result's array `key` (modes, bearings). */
static size_t count_of(const char *result, const char *key)
{
    cJSON *doc = cJSON_Parse(result);
    int n = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, key));
    cJSON_Delete(doc);
    return n > 0 ? (size_t)n : 0;
}

static size_t n_plots_checked;

static void check_one(const char *what,
                      const char *type,
                      const char *result,
                      const char *unit,
                      const char *plot,
                      const api_plot_opts *o)
{
    char *svg = NULL;
    core_err err;
    core_err_clear(&err);
    core_code rc =
        api_plot_svg_opts(type, result, strlen(result), unit, strlen(unit), plot, o, &svg, &err);
    if (rc != CORE_OK) {
        t_fail(__FILE__, __LINE__, plot, "%s: %s", what, err.detail);
        return;
    }
    char report[2048];
    size_t bad = t_svg_text_overlaps(svg, 0, 0, 0, report, sizeof report);
    if (bad)
        t_fail(__FILE__, __LINE__, plot, "%s %s: %zu text collisions: %s", what, plot, bad, report);
    else
        t_pass();
    n_plots_checked++;
    const char *dump = getenv("HYDROROTOR_PLOT_DUMP");
    if (dump && *dump) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s-%s%s%zu%s.svg", dump, what, plot, o->mode ? "-" : "",
                 o->mode,
                 isfinite(o->fmax_hz) ? "-fmax"
                 : o->log_decrement   ? "-logdec"
                                      : "");
        FILE *f = fopen(path, "w");
        if (f) {
            fputs(svg, f);
            fclose(f);
        }
    }
    api_free(svg);
}

/* Every offered plot of a result (and its per-mode / per-bearing / option variants). */
static void check_result(const char *what, const char *type, const char *result, const char *unit)
{
    const char *const *names = api_plot_names(type);
    for (size_t i = 0; names && names[i]; i++) {
        if (!api_plot_offered(type, names[i], result, strlen(result)))
            continue;
        api_plot_opts o;
        api_plot_opts_init(&o);
        int per_mode = strcmp(names[i], "mode-shape") == 0 || strcmp(names[i], "mode-orbits") == 0;
        int per_bearing =
            strcmp(type, "bearing_coefficients") == 0 && strcmp(names[i], "pressure") != 0;
        size_t n = per_mode      ? count_of(result, "modes")
                   : per_bearing ? count_of(result, "bearings")
                                 : 1;
        for (size_t m = 1; m <= n; m++) {
            o.mode = per_mode || per_bearing ? m : 0;
            check_one(what, type, result, unit, names[i], &o);
        }
        api_plot_opts_init(&o);
        if (strcmp(names[i], "campbell") == 0) {
            o.fmax_hz = 12.5;
            check_one(what, type, result, unit, names[i], &o);
        }
        if (strcmp(names[i], "stability") == 0 ||
            (strcmp(type, "campbell") == 0 && strcmp(names[i], "root-locus") == 0)) {
            o.log_decrement = 1;
            check_one(what, type, result, unit, names[i], &o);
        }
    }
}

/* The texts that say what ran, on the examples that exercise them. */
static void check_titles(const char *what, const char *type, const char *result, const char *unit)
{
    static const struct {
        const char *what, *plot, *text;
    } want[] = {
        /* kaplan_45mw_runup.json: speed_rpm 300, speed_end_rpm 500 */
        {"kaplan_45mw_runup", "orbit",
         "Orbits (ramp 300\xE2\x86\x92"
         "500 rpm)"},
        {"kaplan_45mw_runup", "time-series",
         "Time series (ramp 300\xE2\x86\x92"
         "500 rpm)"},
        {"kaplan_45mw_transient", "orbit", "Orbits at 430 rpm"},
        /* sweep axes: names and units, not JSON Pointers */
        {"generator_70mw_stability_map", "stability-map", ">generator hub z (m) + 1 linked<"},
        {"generator_70mw_stability_map", "stability-map", ">generator rim offset (m)<"},
        {"generator_74mva_pull_lines", "sweep-lines", ">generator magnetic pull k radial (N/m)<"},
    };
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        if (strcmp(want[i].what, what) != 0)
            continue;
        char *svg = NULL;
        T_CHECK_EQ(api_plot_svg(type, result, strlen(result), unit, strlen(unit), want[i].plot, 0,
                                &svg, NULL),
                   CORE_OK);
        if (!svg || !strstr(svg, want[i].text))
            t_fail(__FILE__, __LINE__, want[i].plot, "%s: no \"%s\"", what, want[i].text);
        else
            t_pass();
        T_CHECK(svg && !strstr(svg, ">/generator/"));
        api_free(svg);
    }
    /* a one-parameter sweep: lines only */
    if (strcmp(what, "generator_70mw_d_5pct_offset_lines") == 0) {
        T_CHECK_EQ(api_plot_offered(type, "stability-map", result, strlen(result)), 0);
        T_CHECK_EQ(api_plot_offered(type, "sweep-lines", result, strlen(result)), 1);
        char *svg = NULL;
        core_err e;
        core_err_clear(&e);
        T_CHECK_EQ(api_plot_svg(type, result, strlen(result), unit, strlen(unit), "stability-map",
                                0, &svg, &e),
                   CORE_E_INVALID);
        T_CHECK_STR(e.where, "plot");
        T_CHECK(svg == NULL);
    }
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

T_TEST(plot_layout_every_example_request)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/examples/requests", t_srcdir());
    DIR *d = opendir(dir);
    T_CHECK(d != NULL);
    if (!d)
        return;
    char *req_names[128];
    size_t nr = 0;
    struct dirent *de;
    while ((de = readdir(d)) && nr < 128) {
        size_t l = strlen(de->d_name);
        if (l > 5 && strcmp(de->d_name + l - 5, ".json") == 0)
            req_names[nr++] = strdup(de->d_name);
    }
    closedir(d);
    qsort(req_names, nr, sizeof req_names[0], cmp_str);
    /* units: the examples/ directory's .json files */
    snprintf(dir, sizeof dir, "%s/examples", t_srcdir());
    d = opendir(dir);
    char *units[64];
    size_t nu = 0;
    while (d && (de = readdir(d)) && nu < 64) {
        size_t l = strlen(de->d_name);
        if (l > 5 && strcmp(de->d_name + l - 5, ".json") == 0)
            units[nu++] = strndup(de->d_name, l - 5);
    }
    if (d)
        closedir(d);
    size_t before = n_plots_checked, n_run = 0;
    for (size_t r = 0; r < nr; r++) {
        const char *best = NULL;
        for (size_t u = 0; u < nu; u++) {
            size_t l = strlen(units[u]);
            if (strncmp(req_names[r], units[u], l) == 0 && req_names[r][l] == '_' &&
                (!best || l > strlen(best)))
                best = units[u];
        }
        char rel[512];
        snprintf(rel, sizeof rel, "examples/requests/%s", req_names[r]);
        char *req = t_read_file(rel, NULL);
        snprintf(rel, sizeof rel, "examples/%s.json", best ? best : "");
        char *unit = best ? t_read_file(rel, NULL) : NULL;
        if (!req || !unit) {
            t_fail(__FILE__, __LINE__, req_names[r], "no unit for this example request");
            free(req);
            free(unit);
            continue;
        }
        cJSON *rq = cJSON_Parse(req);
        const char *type = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(rq, "type"));
        char type_buf[64];
        snprintf(type_buf, sizeof type_buf, "%s", type ? type : "");
        if (strcmp(type_buf, "bifurcation") == 0) {
            cJSON *sp = cJSON_GetObjectItemCaseSensitive(rq, "speed_rpm");
            cJSON_ReplaceItemInObjectCaseSensitive(sp, "steps", cJSON_CreateNumber(21));
            free(req);
            req = cJSON_PrintUnformatted(rq);
        }
        cJSON_Delete(rq);
        char *res = t_job_run(unit, req, 2, 0, NULL);
        if (res) {
            char what[128];
            snprintf(what, sizeof what, "%.*s", (int)(strlen(req_names[r]) - 5), req_names[r]);
            check_result(what, type_buf, res, unit);
            check_titles(what, type_buf, res, unit);
            n_run++;
        }
        api_free(res);
        free(req);
        free(unit);
    }
    /* plots no example request shows: a static deflection, bearing supports' plots */
    static const char *const extra[][2] = {
        {"generator_70mw", "{\"type\":\"static\",\"speed_rpm\":125,\"modes\":4}"},
        {"kaplan_45mw_brackets",
         "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":5,\"to\":250,\"steps\":50}}"},
        {"kaplan_45mw_brackets", "{\"type\":\"static\",\"speed_rpm\":125}"},
    };
    for (size_t x = 0; x < sizeof extra / sizeof extra[0]; x++) {
        char rel[256];
        snprintf(rel, sizeof rel, "examples/%s.json", extra[x][0]);
        char *unit = t_read_file(rel, NULL);
        cJSON *rq = cJSON_Parse(extra[x][1]);
        char type[32];
        snprintf(type, sizeof type, "%s", cJSON_GetStringValue(cJSON_GetObjectItem(rq, "type")));
        cJSON_Delete(rq);
        char *res = unit ? t_job_run(unit, extra[x][1], 1, 0, NULL) : NULL;
        T_CHECK(res != NULL);
        if (res)
            check_result(extra[x][0], type, res, unit);
        if (res && strcmp(type, "unbalance_response") == 0) /* the bracket example has supports */
            T_CHECK_EQ(api_plot_offered(type, "support-forces", res, strlen(res)), 1);
        api_free(res);
        free(unit);
    }
    T_CHECK(nr >= 20); /* the examples are there */
    T_CHECK_EQ(n_run, nr);
    T_CHECK(n_plots_checked - before >= 3 * nr);
    for (size_t r = 0; r < nr; r++)
        free(req_names[r]);
    for (size_t u = 0; u < nu; u++)
        free(units[u]);
}

/* A request of type with the records named (examples/measurements/NAME.json) inline. */
static char *meas_request(const char *type, const char *meas, const char *ref, const char *extra)
{
    cJSON *rq = extra ? cJSON_Parse(extra) : cJSON_CreateObject();
    cJSON_AddStringToObject(rq, "type", type);
    char rel[256];
    const char *names[2] = {meas, ref}, *keys[2] = {"measurement", "reference"};
    for (int i = 0; i < 2; i++) {
        if (!names[i])
            continue;
        snprintf(rel, sizeof rel, "examples/measurements/%s.json", names[i]);
        char *t = t_read_file(rel, NULL);
        cJSON_AddItemToObject(rq, keys[i], t ? cJSON_Parse(t) : cJSON_CreateNull());
        free(t);
    }
    char *s = cJSON_PrintUnformatted(rq);
    cJSON_Delete(rq);
    return s;
}

T_TEST(plot_layout_every_measurement_example)
{
    char *unit = t_read_file("examples/measurements/porsi_unit.json", NULL);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    struct {
        const char *type, *meas, *ref, *extra;
    } cases[] = {
        {"bearing_load", "porsi_operating", "porsi_standstill", NULL},
        {"spectrum", "porsi_operating", NULL, NULL},
        {"model_comparison", "porsi_operating", "porsi_standstill", NULL},
        {"calibrate", "porsi_operating", "porsi_standstill",
         "{\"parameters\":[\"stator_eccentricity\",\"unbalance\"],\"body\":\"generator rotor\"}"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char *req = meas_request(cases[c].type, cases[c].meas, cases[c].ref, cases[c].extra);
        char *res = t_job_run(unit, req, 1, 0, NULL);
        if (res)
            check_result(cases[c].type, cases[c].type, res, unit);
        api_free(res);
        cJSON_free(req);
    }
    /* pull_separation: the three excitation records */
    cJSON *rq = cJSON_CreateObject();
    cJSON_AddStringToObject(rq, "type", "pull_separation");
    cJSON *arr = cJSON_AddArrayToObject(rq, "measurements");
    static const char *const ex[] = {"040", "070", "100"};
    for (int i = 0; i < 3; i++) {
        char rel[128];
        snprintf(rel, sizeof rel, "examples/measurements/porsi_excitation_%s.json", ex[i]);
        char *t = t_read_file(rel, NULL);
        cJSON_AddItemToArray(arr, t ? cJSON_Parse(t) : cJSON_CreateNull());
        free(t);
    }
    char *req = cJSON_PrintUnformatted(rq);
    cJSON_Delete(rq);
    char *res = t_job_run(unit, req, 1, 0, NULL);
    if (res)
        check_result("pull_separation", "pull_separation", res, unit);
    api_free(res);
    cJSON_free(req);
    free(unit);
}

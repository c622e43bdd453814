/* tests/api/test_plot_table.c — the plot room's one table (api/plot/table.c): every analysis
 * type with plots is listed once, every plot name has its renderer, and api_plot_describe
 * tells the dashboard what api_plot_names, api_plot_opts_check, api_plot_offered and
 * api_result_csv do (the list web/api.js keeps by hand today). */
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plot.h"
#include "tests/t.h"

/* The plots per type as the dashboard's copy lists them (web/api.js PLOTS, 16 types) plus the
 * design-review types ucs and frf (tests/api/test_design.c) and mass_properties, in the
 * table's order. */
static const char *const expected[][2] = {
    {"modal", "mode-shape,mode-orbits,root-locus,s-plane"},
    {"campbell", "campbell,stability,root-locus,s-plane"},
    {"unbalance_response", "response,response-log,bearing-forces,support-response,support-forces"},
    {"static", "static-deflection"},
    {"bearing_coefficients", "bearing-coefficients,pressure,bearing-layout"},
    {"sweep", "stability-map,sweep-lines"},
    {"reduction", "frequencies"},
    {"transient", "orbit,time-series,poincare,phase"},
    {"bifurcation", "bifurcation,contact-force"},
    {"bearing_load", "load-orbit,load-time"},
    {"spectrum", "spectrum"},
    {"shaft_loads", ""},
    {"bearing_identification", "identification"},
    {"model_comparison", "model-comparison"},
    {"calibrate", "model-comparison"},
    {"pull_separation", "pull-separation"},
    {"ucs", "ucs"},
    {"frf", "frf,frf-nyquist"},
    {"mass_properties", "mass-distribution"}, /* tests/api/test_mass_properties.c */
};

T_TEST(plot_table_lists_every_type_once)
{
    size_t n = 0, n_expected = sizeof expected / sizeof expected[0];
    for (const char *t; (t = api_plot_type_at(n)) != NULL; n++) {
        if (n >= n_expected)
            break;
        T_CHECK_STR(t, expected[n][0]);
        char joined[256] = "";
        const char *const *names = api_plot_names(t);
        T_CHECK(names != NULL);
        for (size_t k = 0; names && names[k]; k++)
            snprintf(joined + strlen(joined), sizeof joined - strlen(joined), "%s%s", k ? "," : "",
                     names[k]);
        T_CHECK_STR(joined, expected[n][1]);
    }
    T_CHECK_EQ(n, n_expected);
    T_CHECK(api_plot_type_at(n_expected) == NULL);
    T_CHECK(api_plot_names("design_report") == NULL); /* an HTML report, no plots */
    T_CHECK(api_plot_names("spectrm") == NULL);
    T_CHECK(api_plot_names(NULL) == NULL);
}

/* Every listed plot reaches a renderer: on an empty result each names what the result lacks
 * (where "result" or "plot"), never "no plot" for a name the table lists. */
T_TEST(plot_table_every_name_has_a_renderer)
{
    for (size_t i = 0; api_plot_type_at(i); i++) {
        const char *t = api_plot_type_at(i);
        const char *const *names = api_plot_names(t);
        for (size_t k = 0; names[k]; k++) {
            char *svg = NULL;
            core_err e;
            core_err_clear(&e);
            core_code rc = api_plot_svg(t, "{}", 2, NULL, 0, names[k], 0, &svg, &e);
            if (rc == CORE_OK) {
                T_CHECK(svg != NULL && strstr(svg, "<svg") != NULL);
            } else {
                T_CHECK(strstr(e.detail, "has no plot") == NULL);
                if (strstr(e.detail, "has no plot"))
                    printf("  %s %s: %s\n", t, names[k], e.detail);
            }
            api_free(svg);
        }
    }
}

/* The JSON form of one type's description: plots in order with their options, csv. */
static cJSON *describe(const char *type)
{
    cJSON *o = cJSON_CreateObject();
    core_err e;
    core_err_clear(&e);
    T_CHECK(o != NULL && api_plot_describe(type, o, &e) == CORE_OK);
    return o;
}

static const cJSON *plot_at(const cJSON *d, int k)
{
    return cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(d, "plots"), k);
}

static const char *option_at(const cJSON *p, int k)
{
    const cJSON *o = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(p, "options"), k);
    return cJSON_IsString(o) ? o->valuestring : "";
}

T_TEST(plot_table_describe)
{
    cJSON *d = describe("campbell");
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(d, "plots")), 4);
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(d, "csv")));
    T_CHECK_STR(cJSON_GetObjectItemCaseSensitive(plot_at(d, 0), "name")->valuestring, "campbell");
    T_CHECK_STR(option_at(plot_at(d, 0), 0), "fmax_hz");
    T_CHECK_STR(option_at(plot_at(d, 0), 1), "fmax_rpm");
    T_CHECK_STR(option_at(plot_at(d, 1), 0), "damping"); /* stability */
    T_CHECK_STR(option_at(plot_at(d, 2), 0), "damping"); /* root-locus */
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(plot_at(d, 3), "options")), 0);
    T_CHECK(cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(plot_at(d, 0), "optional")));
    cJSON_Delete(d);

    /* the options described are the ones api_plot_opts_check lets through */
    api_plot_opts o;
    api_plot_opts_init(&o);
    o.log_decrement = 1;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(api_plot_opts_check("campbell", "root-locus", &o, &e), CORE_OK);
    T_CHECK_EQ(api_plot_opts_check("campbell", "s-plane", &o, &e), CORE_E_INVALID);
    T_CHECK_STR(e.where, "damping");
    T_CHECK_EQ(api_plot_opts_check("modal", "root-locus", &o, &e), CORE_E_INVALID);

    d = describe("modal");
    T_CHECK_STR(cJSON_GetObjectItemCaseSensitive(plot_at(d, 0), "name")->valuestring, "mode-shape");
    T_CHECK_STR(option_at(plot_at(d, 0), 0), "mode");
    T_CHECK_STR(option_at(plot_at(d, 1), 0), "mode"); /* mode-orbits */
    cJSON_Delete(d);

    d = describe("unbalance_response"); /* the support plots need a result with supports */
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(d, "plots")), 5);
    T_CHECK(cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(plot_at(d, 2), "optional")));
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(plot_at(d, 3), "optional")));
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(plot_at(d, 4), "optional")));
    T_CHECK_EQ(api_plot_offered("unbalance_response", "support-forces", "{}", 2), 0);
    T_CHECK_EQ(api_plot_offered("unbalance_response", "bearing-forces", "{}", 2), 1);
    cJSON_Delete(d);

    d = describe("sweep"); /* a one-parameter sweep has no stability map */
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(plot_at(d, 0), "optional")));
    T_CHECK_EQ(api_plot_offered("sweep", "stability-map", "{\"parameters\":[{}]}", 20), 0);
    T_CHECK_EQ(api_plot_offered("sweep", "stability-map", "{\"parameters\":[{},{}]}", 23), 1);
    cJSON_Delete(d);

    d = describe("shaft_loads"); /* a table only */
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(d, "plots")), 0);
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(d, "csv")));
    cJSON_Delete(d);

    d = describe("design_report");
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(d, "plots")), 0);
    T_CHECK(cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(d, "csv")));
    cJSON_Delete(d);
}

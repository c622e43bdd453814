/* tests/api/test_analysis.c — the table of analyses (api/analysis.c) is the one list: the
 * OpenAPI document's AnalysisType enum and plot-name enum equal what the table and the plot
 * table give, the "unknown type" message names every type, GET /api/v1/analyses' document
 * (api/catalog.c) has one entry per row with that row's plots, and the serialized-resource
 * flag is what the server's FFTW lock follows. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis.h"
#include "api/catalog.h"
#include "api/job.h"
#include "api/json_build.h"
#include "api/plot.h"
#include "api/request.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

/* The enum of schema `name` in api/openapi.json (components/schemas/NAME/enum). */
static const cJSON *schema_enum(const cJSON *doc, const char *name)
{
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(doc, "components"),
                                         "schemas"),
        name);
    return cJSON_GetObjectItemCaseSensitive(s, "enum");
}

static int in_array(const cJSON *arr, const char *s)
{
    const cJSON *e;
    cJSON_ArrayForEach(e, arr)
    {
        if (cJSON_IsString(e) && strcmp(e->valuestring, s) == 0)
            return 1;
    }
    return 0;
}

T_TEST(analysis_table_matches_openapi_types)
{
    char *text = t_read_file("api/openapi.json", NULL);
    T_CHECK(text != NULL);
    cJSON *doc = cJSON_Parse(text);
    const cJSON *types = schema_enum(doc, "AnalysisType");
    T_CHECK(cJSON_IsArray(types));
    T_CHECK_EQ(cJSON_GetArraySize(types), (long long)api_analysis_count());
    for (size_t i = 0; i < api_analysis_count(); i++) {
        const api_analysis_row *row = api_analysis_at(i);
        if (!in_array(types, row->name))
            t_fail(__FILE__, __LINE__, "AnalysisType", "'%s' is in the table, not the enum",
                   row->name);
        T_CHECK(api_analysis_find(row->name) == row);
        T_CHECK(row->ops && row->ops->create && row->ops->run_chunk && row->ops->finish);
        /* a row read through the common request has a request shape, and only those */
        T_CHECK_EQ(!!(row->flags & API_AN_REQUEST), row->ops->shape != NULL);
    }
    T_CHECK(api_analysis_find("spectrm") == NULL);
    T_CHECK(api_analysis_at(api_analysis_count()) == NULL);
    cJSON_Delete(doc);
    free(text);
}

T_TEST(analysis_unknown_type_lists_every_type)
{
    api_report rep;
    api_report_init(&rep);
    cJSON *root = cJSON_Parse("{\"type\":\"spectrm\"}");
    T_CHECK(api_request_row(root, &rep) == NULL);
    T_CHECK_EQ(rep.n, 1);
    T_CHECK_STR(rep.errors[0].where, "/type");
    for (size_t i = 0; i < api_analysis_count(); i++)
        if (!strstr(rep.errors[0].detail, api_analysis_at(i)->name))
            t_fail(__FILE__, __LINE__, "detail", "'%s' missing from: %s", api_analysis_at(i)->name,
                   rep.errors[0].detail);
    cJSON_Delete(root);
}

T_TEST(analysis_catalog_has_every_row_and_its_plots)
{
    char *json = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_catalog_json(&json, &err), CORE_OK);
    cJSON *doc = cJSON_Parse(json);
    const cJSON *list = cJSON_GetObjectItemCaseSensitive(doc, "analyses");
    T_CHECK_EQ(cJSON_GetArraySize(list), (long long)api_analysis_count());
    char *text = t_read_file("api/openapi.json", NULL);
    cJSON *spec = cJSON_Parse(text);
    /* every plot a row offers is a name the OpenAPI plot parameter allows */
    const cJSON *plot_path = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(spec, "paths"), "/api/v1/jobs/{jid}/plots/{plot}.svg");
    const cJSON *plot_param = NULL, *p;
    cJSON_ArrayForEach(p, cJSON_GetObjectItemCaseSensitive(plot_path, "parameters"))
    {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(p, "name");
        if (cJSON_IsString(nm) && strcmp(nm->valuestring, "plot") == 0)
            plot_param = cJSON_GetObjectItemCaseSensitive(p, "schema");
    }
    const cJSON *plot_enum = cJSON_GetObjectItemCaseSensitive(plot_param, "enum");
    size_t i = 0;
    const cJSON *e;
    cJSON_ArrayForEach(e, list)
    {
        const api_analysis_row *row = api_analysis_at(i++);
        T_CHECK_STR(cJSON_GetObjectItemCaseSensitive(e, "type")->valuestring, row->name);
        const cJSON *plots = cJSON_GetObjectItemCaseSensitive(e, "plots");
        const char *const *names = api_plot_names(row->name);
        size_t n = 0;
        while (names && names[n])
            n++;
        T_CHECK_EQ(cJSON_GetArraySize(plots), (long long)n);
        for (size_t k = 0; k < n; k++) {
            const cJSON *pk = cJSON_GetArrayItem(plots, (int)k);
            const cJSON *pn = cJSON_GetObjectItemCaseSensitive(pk, "name");
            T_CHECK(cJSON_IsString(pn) && strcmp(pn->valuestring, names[k]) == 0);
            if (plot_enum && !in_array(plot_enum, names[k]))
                t_fail(__FILE__, __LINE__, "PlotName", "plot '%s' of %s is not in the enum",
                       names[k], row->name);
        }
        T_CHECK_EQ(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "records")),
                   !!(row->flags & API_AN_RECORDS));
        /* a table exactly for the types the plot room writes CSV for */
        char *csv = NULL;
        core_err ce;
        core_err_clear(&ce);
        int has_csv = api_result_csv(row->name, "{}", 2, &csv, &ce) != CORE_OK
                          ? strcmp(ce.where, "type") != 0
                          : 1;
        api_free(csv);
        T_CHECK_EQ(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(e, "csv")), has_csv);
    }
    T_CHECK(plot_enum != NULL);
    cJSON_Delete(spec);
    free(text);
    cJSON_Delete(doc);
    api_free(json);
}

T_TEST(analysis_serialized_flag)
{
    T_CHECK_EQ(api_job_type_serialized("spectrum"), 1);
    T_CHECK_EQ(api_job_type_serialized("modal"), 0);
    T_CHECK_EQ(api_job_type_serialized("bearing_load"), 0);
    T_CHECK_EQ(api_job_type_serialized(NULL), 0);
    T_CHECK_EQ(api_job_type_serialized("no such type"), 0);
}

/* STYLE M4 at the generic job's print: the first non-finite number fails the result, named
 * by its JSON Pointer; an explicit null is a value. */
T_TEST(analysis_result_nonfinite_named)
{
    cJSON *doc = cJSON_Parse("{\"a\":[1,{\"b\":2,\"c\":null}],\"d\":3}");
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_json_check_finite(doc, &err), CORE_OK);
    cJSON_SetNumberValue(
        cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "a"), 1), "b"), NAN);
    T_CHECK_EQ(api_json_check_finite(doc, &err), CORE_E_NONFINITE);
    T_CHECK_STR(err.where, "/a/1/b");
    T_CHECK(strstr(err.detail, "/a/1/b") != NULL);
    cJSON_Delete(doc);
}

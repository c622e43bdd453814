/* api/catalog.c — the analyses the service offers, as served at GET /api/v1/analyses: the
 * table of analyses (api/analysis.c) joined with the plot table (api/plot.h), so clients (the
 * dashboard, web/api.js) ask instead of keeping copies of either list. */
#include "api/catalog.h"

#include <cjson/cJSON.h>

#include "api/analysis.h"
#include "api/json_build.h"
#include "api/plot.h"

static int add_row(cJSON *list, const api_analysis_row *row)
{
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(list, o))
        return cJSON_Delete(o), 0;
    const char *const *plots = api_plot_names(row->name);
    cJSON *p = cJSON_AddArrayToObject(o, "plots");
    for (size_t i = 0; p && plots && plots[i]; i++)
        if (!cJSON_AddItemToArray(p, cJSON_CreateString(plots[i])))
            return 0;
    return cJSON_AddStringToObject(o, "type", row->name) &&
           cJSON_AddStringToObject(o, "family", row->family) &&
           cJSON_AddStringToObject(o, "summary", row->summary) && p &&
           cJSON_AddBoolToObject(o, "csv", plots != NULL) &&
           cJSON_AddBoolToObject(o, "records", (row->flags & API_AN_RECORDS) != 0) &&
           cJSON_AddBoolToObject(o, "bearings", (row->flags & API_AN_BEARING_SOURCE) != 0) &&
           cJSON_AddBoolToObject(o, "chunked", (row->flags & API_AN_CHUNKED) != 0);
}

core_code api_catalog_json(char **json, core_err *err)
{
    *json = NULL;
    cJSON *root = cJSON_CreateObject();
    cJSON *list = root ? cJSON_AddArrayToObject(root, "analyses") : NULL;
    int ok = list != NULL;
    for (size_t i = 0; ok && i < api_analysis_count(); i++)
        ok = add_row(list, api_analysis_at(i));
    if (!ok) {
        cJSON_Delete(root);
        return core_err_set(err, CORE_E_NOMEM, "analyses", "out of memory");
    }
    return api_json_print_take(root, json, "analyses", err);
}

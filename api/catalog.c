/* api/catalog.c — the analyses the service offers, as served at GET /api/v1/analyses: the
 * table of analyses (api/analysis.c) joined with the plot table (api/plot.h), so clients (the
 * dashboard, web/api.js) ask instead of keeping copies of either list. */
#include "api/catalog.h"

#include <cjson/cJSON.h>

#include "api/analysis.h"
#include "api/json_build.h"
#include "api/plot.h"

/* The row's entry; its "plots" and "csv" are the plot room's own description
 * (api_plot_describe). CORE_OK or CORE_E_NOMEM. */
static core_code add_row(cJSON *list, const api_analysis_row *row, core_err *err)
{
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(list, o)) {
        cJSON_Delete(o);
        return core_err_set(err, CORE_E_NOMEM, "analyses", "out of memory");
    }
    if (!cJSON_AddStringToObject(o, "type", row->name) ||
        !cJSON_AddStringToObject(o, "family", row->family) ||
        !cJSON_AddStringToObject(o, "summary", row->summary))
        return core_err_set(err, CORE_E_NOMEM, "analyses", "out of memory");
    core_code rc = api_plot_describe(row->name, o, err);
    if (rc == CORE_OK &&
        (!cJSON_AddBoolToObject(o, "records", (row->flags & API_AN_RECORDS) != 0) ||
         !cJSON_AddBoolToObject(o, "bearings", (row->flags & API_AN_BEARING_SOURCE) != 0) ||
         !cJSON_AddBoolToObject(o, "chunked", (row->flags & API_AN_CHUNKED) != 0)))
        rc = core_err_set(err, CORE_E_NOMEM, "analyses", "out of memory");
    return rc;
}

core_code api_catalog_json(char **json, core_err *err)
{
    *json = NULL;
    cJSON *root = cJSON_CreateObject();
    cJSON *list = root ? cJSON_AddArrayToObject(root, "analyses") : NULL;
    core_code rc = list ? CORE_OK : core_err_set(err, CORE_E_NOMEM, "analyses", "out of memory");
    for (size_t i = 0; rc == CORE_OK && i < api_analysis_count(); i++)
        rc = add_row(list, api_analysis_at(i), err);
    if (rc != CORE_OK) {
        cJSON_Delete(root);
        return rc;
    }
    return api_json_print_take(root, json, "analyses", err);
}

/* api/catalog.h — the list of analyses with their plots, for GET /api/v1/analyses. */
#ifndef API_CATALOG_H
#define API_CATALOG_H

#include "core/err.h"

/* {"analyses": [{"type", "family", "summary", "plots": [{"name", "options", "optional"}],
 * "csv", "records", "bearings", "chunked"}, ...]} in table order (api/analysis.c): "plots" and
 * "csv" as the plot room describes them (api_plot_describe), "records" the analysis reads
 * stored measurement records, "bearings" its request takes "bearings" (computed | typed),
 * "chunked" it may run in chunks side by side. CORE_OK: *json, freed with api_free. */
core_code api_catalog_json(char **json, core_err *err);

#endif

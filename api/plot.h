/* api/plot.h — server-rendered SVG plots and CSV tables from a stored result document.
 * Rendering reads the result JSON (and the unit JSON for component drawings), so plots can
 * be served for any stored job without recomputation. */
#ifndef API_PLOT_H
#define API_PLOT_H

#include <stddef.h>

#include "core/err.h"

/* Names of the plots a result of analysis type `type` offers ("campbell", "stability",
 * "root-locus", "mode-shape", "response", ...), NULL-terminated static array; NULL for an
 * unknown type. */
const char *const *api_plot_names(const char *type);

/* Render plot `plot` of a result. result_json/unit_json need not be NUL-terminated.
 * mode: 1-based mode index for "mode-shape" (0 = first). CORE_OK: *svg is a NUL-terminated
 * SVG 1.1 document, caller frees with api_free. CORE_E_INVALID (unknown plot for this type,
 * where = "plot") or CORE_E_NOMEM / CORE_E_LIMIT. */
core_code api_plot_svg(const char *type,
                       const char *result_json,
                       size_t result_len,
                       const char *unit_json,
                       size_t unit_len,
                       const char *plot,
                       size_t mode,
                       char **svg,
                       core_err *err);

/* The result as a CSV table (header row, SI/rpm/Hz units in the column names). CORE_OK:
 * *csv NUL-terminated, caller frees with api_free. */
core_code api_result_csv(
    const char *type, const char *result_json, size_t result_len, char **csv, core_err *err);

#endif

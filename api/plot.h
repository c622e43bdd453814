/* api/plot.h — server-rendered SVG plots and CSV tables from a stored result document.
 * Rendering reads the result JSON (and the unit JSON for component drawings), so plots can
 * be served for any stored job without recomputation. */
#ifndef API_PLOT_H
#define API_PLOT_H

#include <stddef.h>

#include "core/err.h"

struct cJSON; /* <cjson/cJSON.h>: api_plot_describe fills one */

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

/* Options of a plot, from the query of GET /api/v1/jobs/{jid}/plots/{name}.svg
 * (api_plot_query_names; api_plot_opt_set checks each). */
typedef struct api_plot_opts {
    size_t mode;       /* ?mode=N: 1-based mode (mode-shape, mode-orbits) or bearing; 0 = first */
    double fmax_hz;    /* ?fmax_hz= or ?fmax_rpm= (/60): top of the Campbell frequency axis;
                          NAN = the default (api/plot/campbell.c) */
    int log_decrement; /* ?damping=log_decrement: stability / root-locus damping as the
                          logarithmic decrement delta = 2 pi zeta / sqrt(1 - zeta^2) */
} api_plot_opts;

/* Defaults: mode 0, fmax_hz NAN, damping ratio. */
void api_plot_opts_init(api_plot_opts *o);

/* The query parameters a plot takes, NULL-terminated: "mode", "fmax_hz", "fmax_rpm",
 * "damping". */
const char *const *api_plot_query_names(void);

/* Set option `name` from its query text `value`: CORE_OK, or CORE_E_INVALID with where =
 * name and a detail saying what is allowed (mode: an integer from 1; fmax_hz / fmax_rpm: a
 * number > 0 up to API_PLOT_MAX_FMAX_HZ; damping: "ratio" or "log_decrement"). */
core_code api_plot_opt_set(api_plot_opts *o, const char *name, const char *value, core_err *err);

/* CORE_OK when plot `plot` of a `type` result takes the options set in o: fmax_hz only
 * campbell's "campbell", log_decrement only campbell's "stability" and "root-locus"; else
 * CORE_E_INVALID with where = the parameter ("fmax_hz", "damping") saying which plot takes it.
 * (mode is ignored by plots without modes, as before.) */
core_code
api_plot_opts_check(const char *type, const char *plot, const api_plot_opts *o, core_err *err);

/* api_plot_svg with options (opts NULL: the defaults); options a plot does not take are
 * refused as by api_plot_opts_check. */
core_code api_plot_svg_opts(const char *type,
                            const char *result_json,
                            size_t result_len,
                            const char *unit_json,
                            size_t unit_len,
                            const char *plot,
                            const api_plot_opts *opts,
                            char **svg,
                            core_err *err);

/* 1 when a result of type `type` offers plot `plot`: the name is one of api_plot_names(type)
 * and the result has what the plot needs ("support-response" and "support-forces" of
 * unbalance_response need a non-empty "supports" array; a sweep's "stability-map" needs two
 * parameters, "sweep-lines" one: so for them a result that is not JSON, or cannot be parsed
 * for lack of memory, gives 0);
 * else 0. For callers that render every plot of a result (the CLI's --svg), so optional
 * plots are skipped rather than failing; api_plot_svg still refuses them (CORE_E_INVALID). */
int api_plot_offered(const char *type,
                     const char *plot,
                     const char *result_json,
                     size_t result_len);

/* The analysis types with plots or a table, in the plot table's order (api/plot/table.c): the
 * i-th type's name, NULL past the last. With api_plot_names and api_plot_describe, what the
 * dashboard needs to know of a type's plots (GET /api/v1/analyses). */
const char *api_plot_type_at(size_t i);

/* Add the plot room's part of a type's description to the JSON object obj:
 *   "plots": [{"name": "campbell", "options": ["fmax_hz", "fmax_rpm"], "optional": false},
 *             ...]  (api_plot_names' order; "options": the query parameters the plot honours,
 *                   of api_plot_query_names; "optional": only some results offer it, as
 *                   api_plot_offered tells for a stored result: support plots, stability map),
 *   "csv": true     (api_result_csv gives a table for the type)
 * A type without plots or table (unknown, design_report) gets "plots": [] and "csv": false.
 * CORE_OK, or CORE_E_NOMEM (obj may then hold part of the description; the caller deletes it). */
core_code api_plot_describe(const char *type, struct cJSON *obj, core_err *err);

/* The result as a CSV table (header row, SI/rpm/Hz units in the column names). CORE_OK:
 * *csv NUL-terminated, caller frees with api_free. */
core_code api_result_csv(
    const char *type, const char *result_json, size_t result_len, char **csv, core_err *err);

#endif

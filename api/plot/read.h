/* api/plot/read.h — the one reader of result and unit documents for the plot room: numbers,
 * strings, arrays and objects out of a parsed result, the column cursors and cells of a CSV
 * table, the document parser, and what a plot needs of the unit JSON. Plot files read results
 * through these only (no analysis headers: a plot knows its result by its member names). */
#ifndef API_PLOT_READ_H
#define API_PLOT_READ_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "api/buf.h"
#include "core/err.h"

/* ---- documents ------------------------------------------------------------------------ */

/* Parse a result or unit document (json need not be NUL-terminated; where: "result" or
 * "unit", the member errors name). NULL and CORE_E_INVALID ("no result document", "the
 * result document is not valid JSON") in err (err may be NULL). Caller frees with
 * cJSON_Delete. */
cJSON *api_plot_parse(const char *json, size_t len, const char *where, core_err *err);

#define API_PLOT_MAX_COMPONENTS 128 /* components drawn on a mode shape */

typedef enum api_comp_kind {
    API_COMP_BEARING = 0,
    API_COMP_BODY,
    API_COMP_GENERATOR,
    API_COMP_TURBINE
} api_comp_kind;

typedef struct api_comp {
    api_comp_kind kind;
    char name[64];
    double z; /* m */
} api_comp;

/* What a plot needs from the unit JSON (all optional). */
typedef struct api_plot_unit {
    char name[128];   /* "" when none */
    double rated_rpm; /* 0 when not given */
    size_t n_comp;    /* components with a finite z, at most API_PLOT_MAX_COMPONENTS */
    api_comp comp[API_PLOT_MAX_COMPONENTS];
} api_plot_unit;

/* The unit document's name, rated speed and components, as api/result.c names them in
 * results: the given name, else "bearing N", "rigid body N" (1-based), "generator",
 * "turbine". Components without a finite z, and beyond API_PLOT_MAX_COMPONENTS, are left
 * out. */
void api_plot_read_unit(const cJSON *doc, api_plot_unit *u);

/* ---- members --------------------------------------------------------------------------- */

/* Member `key` of obj as a number; NAN when missing, null or not a number. */
double api_json_num(const cJSON *obj, const char *key);
/* Member `key` of obj as a string; NULL when missing or not a string. */
const char *api_json_str(const cJSON *obj, const char *key);
/* Array member `key` of obj (NULL when missing or not an array). */
const cJSON *api_json_arr(const cJSON *obj, const char *key);

/* CSV columns are walked with one cursor per array (STYLE O6: an export is linear in its
 * size; cJSON_GetArrayItem walks the list from its head, so indexing row i is O(i)).
 * api_json_first: the first element of array arr (NULL when arr is NULL or empty).
 * api_csv_next: the number at *cur (NAN when it is not a number or *cur is NULL), then
 * *cur moves to the next element. */
const cJSON *api_json_first(const cJSON *arr);
double api_csv_next(const cJSON **cur);

/* n numbers from array arr into a new array (nulls and non-numbers NAN; missing entries
 * NAN). NULL + CORE_E_NOMEM on failure; n == 0 gives a valid 1-element allocation. Caller
 * frees with core_free. */
double *api_json_numbers(const cJSON *arr, size_t n, core_err *err);

/* Object member `key` of obj (NULL when missing or not an object). */
const cJSON *api_json_obj(const cJSON *obj, const char *key);
/* Entries of array a (0 for NULL). */
size_t api_json_len(const cJSON *a);
/* n numbers of array a into dst (nulls, non-numbers and missing entries NAN). */
void api_json_fill(const cJSON *a, size_t n, double *dst);

/* One CSV cell after a comma: v in full precision (api_buf_exact), empty when not finite. */
void api_csv_cell(api_buf *b, double v);

/* Whirl family of a whirl name: 0 forward, 1 backward, 2 mixed/planar/unknown. */
int api_whirl_family(const char *whirl);

/* The result document lacks something it needs: CORE_E_INVALID, where = "result". */
core_code api_plot_bad_result(core_err *err, const char *what);

#endif

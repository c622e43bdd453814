/* api/json_build.h — a cJSON document builder with one sticky error, for the result writers
 * (api/result.c, api/analysis/time/rub_result.c). After the first failure every call is a no-op, so
 * a writer builds its whole document and checks once at the end (api_jb_finish). Items are consumed
 * on every path (STYLE O2: cJSON_AddItemToArray alone takes ownership only on success). */
#ifndef API_JSON_BUILD_H
#define API_JSON_BUILD_H

#include <cjson/cJSON.h>

#include "core/err.h"

typedef struct api_jb {
    core_code rc;  /* CORE_OK until the first failure */
    core_err *err; /* where the first failure is recorded (may be NULL) */
    char ctx[64];  /* what is being written, for the error sentence ("mode 3") */
} api_jb;

/* Record CORE_E_NOMEM (first error wins). */
void api_jb_nomem(api_jb *b);
/* 1 when v is finite; else records CORE_E_NONFINITE naming key and b->ctx (STYLE M4: cJSON
 * would print null silently) and returns 0. */
int api_jb_finite_ok(api_jb *b, double v, const char *key);
/* Members of obj (no-ops when obj is NULL or an error is recorded). num refuses non-finite v. */
void api_jb_num(api_jb *b, cJSON *obj, const char *key, double v);
void api_jb_str(api_jb *b, cJSON *obj, const char *key, const char *s);
void api_jb_bool(api_jb *b, cJSON *obj, const char *key, int v);
void api_jb_null(api_jb *b, cJSON *obj, const char *key);
/* New array / object member of obj; NULL after an error. */
cJSON *api_jb_arr(api_jb *b, cJSON *obj, const char *key);
cJSON *api_jb_sub(api_jb *b, cJSON *obj, const char *key);
/* Append item to array a (item consumed on every path); returns it, or NULL. */
cJSON *api_jb_push(api_jb *b, cJSON *a, cJSON *item);
/* Append a new empty object to a. */
cJSON *api_jb_push_obj(api_jb *b, cJSON *a);
/* Print root unformatted into core_malloc memory (*json; api_free frees it) and delete root.
 * Returns b->rc: CORE_OK, or the first error recorded while building (then *json is NULL). */
core_code api_jb_finish(api_jb *b, cJSON *root, char **json);

/* Hand root over as the result (*out; the caller deletes it) when the build recorded no error,
 * else delete it and return the error: what a result writer returns to the generic job, which
 * adds its members and prints once (api/job.c). NULL root counts as a failed create. */
core_code api_jb_take(api_jb *b, cJSON *root, cJSON **out);

/* x as a result document states it: cJSON prints 15 significant digits when they read back
 * within its tolerance, else 17, so the printed number may differ from x in the last bits.
 * Quantities computed from numbers a result reports (Campbell separation margins from its
 * critical speeds, a sweep's grid point at its reported parameter value) use this, so a reader
 * recomputing them from the document gets the same numbers. NAN when out of memory. */
double api_json_printed(double x);

/* STYLE M4, at the one place a result becomes text (api/job.c): CORE_OK when every number in
 * root is finite, else CORE_E_NONFINITE with where = the JSON Pointer of the first one and a
 * detail naming it (cJSON would print it as a silent null). An explicit null stays a null. */
core_code api_json_check_finite(const cJSON *root, core_err *err);

/* Print root (read-only; NULL counts as a failed create) unformatted into core_malloc memory
 * (*json, caller frees with api_free): cJSON's own allocations are not covered by the fault
 * injection of core_malloc, the copy is. Returns CORE_OK or CORE_E_NOMEM (*json NULL). */
core_code api_json_print(const cJSON *root, char **json, const char *where, core_err *err);
/* The same, and delete root — consumed on every path, also NULL (then CORE_E_NOMEM: a failed
 * create). where goes into the error's where. Returns CORE_OK or CORE_E_NOMEM (*json NULL). */
core_code api_json_print_take(cJSON *root, char **json, const char *where, core_err *err);

#endif

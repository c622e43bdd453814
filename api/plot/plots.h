/* api/plot/plots.h — private parts shared by api/plot*.c (STYLE L4): the parsed documents a
 * plot renders from, and small JSON readers. Not for use outside api/plot*.c. */
#ifndef API_PLOT_INT_H
#define API_PLOT_INT_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "api/plot.h"
#include "api/plot/svg.h"
#include "core/err.h"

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

/* Input of one plot: the parsed result (owned by the caller of the renderer) and unit. */
typedef struct api_plot_in {
    const cJSON *result;
    const api_plot_unit *unit;
    size_t mode;               /* 1-based mode for "mode-shape"; 0 = first */
    const api_plot_opts *opts; /* never NULL */
} api_plot_in;

/* Renderers: CORE_OK and *svg (caller frees with api_free), or an error. */
core_code api_plot_campbell(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_stability(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_campbell_locus(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_mode_shape(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_modal_locus(const api_plot_in *in, char **svg, core_err *err);
/* "s-plane": the eigenvalues lambda = sigma + i omega_d in the complex plane (api/plot/splane.c),
 * of every tracked mode over the speeds (campbell, speed as colour) or at one speed (modal). */
core_code api_plot_campbell_splane(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_modal_splane(const api_plot_in *in, char **svg, core_err *err);
/* "mode-orbits": the mode's whirl orbit at every node, drawn on the shaft (api/plot/modal.c). */
core_code api_plot_mode_orbits(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_response(const api_plot_in *in, int log_y, char **svg, core_err *err);
core_code api_plot_bearing_forces(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_static_deflection(const api_plot_in *in, char **svg, core_err *err);
/* unbalance_response of a unit with bearing supports (api/plot/unbalance.c):
 * "support-response" and "support-forces"; CORE_E_INVALID (where "result", "the result has
 * no supports") for a result without a non-empty "supports" array. */
core_code api_plot_support_response(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_support_forces(const api_plot_in *in, char **svg, core_err *err);
/* 1 when result has a non-empty "supports" array, else 0. */
int api_plot_has_supports(const cJSON *result);

core_code api_csv_campbell(const cJSON *result, char **csv, core_err *err);
core_code api_csv_modal(const cJSON *result, char **csv, core_err *err);
core_code api_csv_unbalance(const cJSON *result, char **csv, core_err *err);
core_code api_csv_static(const cJSON *result, char **csv, core_err *err); /* node table */

/* ---- JSON readers --------------------------------------------------------------------- */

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

/* Whirl family of a whirl name: 0 forward, 1 backward, 2 mixed/planar/unknown. */
int api_whirl_family(const char *whirl);

/* Damping panels: a light red band below zero ("unstable", labelled with zeta, or delta when
 * log_decrement) and an emphasised zero line. */
void api_plot_zero_line(api_svg *s, const api_panel *p, int log_decrement);

/* The modes of a one-speed result (modal) as markers by whirl (circle forward, square
 * backward, triangle mixed / planar) at xy(mode), each labelled with its index; a legend row
 * per whirl drawn goes into lg. */
void api_plot_modes_by_whirl(api_svg *s,
                             const api_panel *p,
                             const cJSON *modes,
                             void (*xy)(const cJSON *mode, double *x, double *y),
                             api_legend *lg);

/* The result document lacks something it needs: CORE_E_INVALID, where = "result". */
core_code api_plot_bad_result(core_err *err, const char *what);

#endif

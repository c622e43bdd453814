/* api/plot/plots.h — the renderers and CSV writers of the plot room, the input they draw from,
 * and the drawing the plots of modes share (STYLE L4): what api/plot/table.c points at. Not
 * for use outside api/plot/. */
#ifndef API_PLOT_PLOTS_H
#define API_PLOT_PLOTS_H

#include <cjson/cJSON.h>
#include <stddef.h>

#include "api/plot.h"
#include "api/plot/read.h"
#include "api/plot/svg.h"
#include "core/err.h"

/* Input of one plot: the parsed result (owned by the caller of the renderer), the unit and
 * the query options (opts->mode: the 1-based mode or bearing drawn, 0 = the first). */
typedef struct api_plot_in {
    const cJSON *result;
    const api_plot_unit *unit;
    const api_plot_opts *opts; /* never NULL */
} api_plot_in;

/* A renderer draws one plot: CORE_OK and *svg (caller frees with api_free), or an error.
 * A CSV writer turns a result into its table: CORE_OK and *csv (api_free). The table of
 * api/plot/table.c points at one renderer per plot name, one CSV writer per type and, for a
 * plot only some results offer, its test (api_plot_has_supports, api_plot_sweep_has_*): the
 * plot files' only entry points besides the shared drawing at the end. */
typedef core_code (*api_plot_render_fn)(const api_plot_in *in, char **svg, core_err *err);
typedef core_code (*api_plot_csv_fn)(const cJSON *result, char **csv, core_err *err);

/* campbell (api/plot/campbell.c, api/plot/splane.c): "campbell", "stability", "root-locus",
 * "s-plane" (the eigenvalues lambda = sigma + i omega_d of every tracked mode over the speeds,
 * speed as colour). */
core_code api_plot_campbell(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_stability(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_campbell_locus(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_campbell_splane(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_campbell(const cJSON *result, char **csv, core_err *err);

/* modal (api/plot/modal.c, api/plot/splane.c): "mode-shape", "mode-orbits" (the mode's whirl
 * orbit at every node, drawn on the shaft), "root-locus", "s-plane" (at one speed). */
core_code api_plot_mode_shape(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_mode_orbits(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_modal_locus(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_modal_splane(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_modal(const cJSON *result, char **csv, core_err *err);

/* unbalance_response (api/plot/unbalance.c): "response", "response-log", "bearing-forces",
 * and for a unit with bearing supports "support-response" and "support-forces" (CORE_E_INVALID,
 * where "result", "the result has no supports", for a result without a non-empty "supports"
 * array: api_plot_has_supports says whether it has one). */
core_code api_plot_response(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_response_log(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_bearing_forces(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_support_response(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_support_forces(const api_plot_in *in, char **svg, core_err *err);
int api_plot_has_supports(const cJSON *result); /* 1: a non-empty "supports" array */
core_code api_csv_unbalance(const cJSON *result, char **csv, core_err *err);

/* mass_properties (api/plot/mass.c): "mass-distribution" (the mass above z along the shaft,
 * bodies as labelled steps, the centre of gravity); CSV: one row per section and body. */
core_code api_plot_mass_distribution(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_mass(const cJSON *result, char **csv, core_err *err);

/* static (api/plot/static_deflection.c): "static-deflection"; CSV: the node table. */
core_code api_plot_static_deflection(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_static(const cJSON *result, char **csv, core_err *err);

/* bearing_coefficients (api/plot/bearing.c, api/plot/bearing_layout.c): "bearing-coefficients"
 * (bearing opts->mode, 1-based, 0 = first), "pressure", "bearing-layout" (bearing opts->mode drawn
 * with its pads, pivots, load direction and the journal centre at the result's highest speed,
 * T Fig 4 a; needs the bearing's "geometry": else CORE_E_INVALID, where "plot"). CSV: one row
 * per bearing and speed. */
core_code api_plot_bearing_coefficients(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_bearing_pressure(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_bearing_layout(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_bearing(const cJSON *result, char **csv, core_err *err);

/* sweep (api/plot/sweep.c): "stability-map" (cell grid over the two parameters coloured by the
 * margin max Re(lambda) on a diverging scale, no-stationary-point and invalid cells marked, the
 * stability boundary emphasised; a one-parameter result has none: CORE_E_INVALID, where
 * "plot") and "sweep-lines" (margin, frequencies, e' against the first parameter, one line per
 * value of the second, at most 6). CSV: one row per point. */
core_code api_plot_stability_map(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_sweep_lines(const api_plot_in *in, char **svg, core_err *err);
int api_plot_sweep_has_map(const cJSON *result);   /* 1: two parameters */
int api_plot_sweep_has_lines(const cJSON *result); /* 1: any sweep result */
core_code api_csv_sweep(const cJSON *result, char **csv, core_err *err);

/* reduction, transient, bifurcation (api/plot/rub.c). */
core_code api_plot_reduction_frequencies(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_orbit(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_time_series(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_poincare(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_phase(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_bifurcation(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_contact_force(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_reduction(const cJSON *result, char **csv, core_err *err);
core_code api_csv_transient(const cJSON *result, char **csv, core_err *err);
core_code api_csv_bifurcation(const cJSON *result, char **csv, core_err *err);

/* bearing_load, spectrum, shaft_loads (a table only), bearing_identification
 * (api/plot/measurement.c). */
core_code api_plot_load_orbit(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_load_time(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_spectrum(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_identification(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_bearing_load(const cJSON *result, char **csv, core_err *err);
core_code api_csv_spectrum(const cJSON *result, char **csv, core_err *err);
core_code api_csv_shaft_loads(const cJSON *result, char **csv, core_err *err);
core_code api_csv_identification(const cJSON *result, char **csv, core_err *err);

/* model_comparison, calibrate, pull_separation (api/plot/calibration.c); CSV: per bearing the
 * measured and model rows, or the regression points. */
core_code api_plot_model_comparison(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_pull_separation(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_model_comparison(const cJSON *result, char **csv, core_err *err);
core_code api_csv_pull_separation(const cJSON *result, char **csv, core_err *err);

/* ucs, frf (api/plot/ucs.c, api/plot/frf.c): "ucs"; "frf" (Bode), "frf-nyquist". */
core_code api_plot_ucs(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_frf(const api_plot_in *in, char **svg, core_err *err);
core_code api_plot_frf_nyquist(const api_plot_in *in, char **svg, core_err *err);
core_code api_csv_ucs(const cJSON *result, char **csv, core_err *err);
core_code api_csv_frf(const cJSON *result, char **csv, core_err *err);

/* ---- drawing shared by the plots of modes (api/plot/modes.c) ------------------------- */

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

/* ---- the shape of an element (api/plot/modes.c) ------------------------------------------ */

/* A beam element's value at u in [0, 1] of its length h from the values y0, y1 and slopes s0,
 * s1 at its ends: cubic Hermite interpolation (the Euler-Bernoulli element's shape functions,
 * MODEL §2; the Timoshenko element's differ by the shear parameter only), so mode shapes and
 * deflection lines are drawn as curves rather than chords; linear where a slope is not
 * finite. */
double api_plot_hermite(double u, double h, double y0, double s0, double y1, double s1);

#endif

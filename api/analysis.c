/* api/analysis.c — the table of analyses (api/analysis.h): one row per request "type".
 *
 * A row names the analysis, its family (its folder under api/analysis/), what the generic job
 * must do around it (flags) and the operations its file exports. Adding an analysis is its
 * file, one row here, its plot file and one row of the plot table, and api/openapi.yaml
 * (api/README.md). Order: the order of the "supported types" message and of
 * GET /api/v1/analyses. */
#include "api/analysis.h"

#include <stdio.h>
#include <string.h>

#include "api/analysis/bearing/bearing.h"
#include "api/analysis/calibration/calibration.h"
#include "api/analysis/design/design.h"
#include "api/analysis/linear/linear.h"
#include "api/analysis/measurement/measurement.h"
#include "api/analysis/sweep/sweep.h"
#include "api/analysis/time/time.h"

/* The common request analyses all get geometry-bearing tables at their speeds, and all but
 * bearing_coefficients (whose point is to compute them) read "bearings". Under a
 * nonlinear pull every one of them but static, transient and bifurcation (which solve the
 * nonlinear model themselves) is set up on the linearization about the stationary point, as
 * before the table existed (bearing_coefficients, sweep and design_report do not use it). */
#define REQ  (API_AN_REQUEST | API_AN_BEARING_SOURCE)
#define LIN  API_AN_LINEARIZED
#define ANN  API_AN_ANNOTATE_BEARINGS
#define CHK  API_AN_CHUNKED
#define RECS API_AN_RECORDS
/* Rows that take any mesh the unit parser does (issue 12, docs/eigen_banded.md "Which analysis
 * takes which mesh"): the measurement analyses and pull_separation read only the records and
 * the unit's sections and bearing names; bearing_coefficients, model_comparison and calibrate
 * solve stationary points (band LU beyond core/static.h's CORE_STATIC_DENSE_MAX_DOF) and the 1x
 * response (band LU, core/unbalance.c). */
#define BAND API_AN_BANDED

static const api_analysis_row rows[] = {
    {"modal", "linear", REQ | LIN | ANN | API_AN_BANDED_SOLVER,
     "damped eigenvalues and mode shapes at one speed", &api_modal_ops},
    {"campbell", "linear", REQ | LIN | ANN | API_AN_BANDED_SOLVER | CHK,
     "damped eigenvalues over a speed range, modes tracked; separation margins", &api_campbell_ops},
    {"unbalance_response", "linear", REQ | LIN | ANN | API_AN_BANDED | CHK,
     "steady unbalance orbits over a speed range", &api_unbalance_ops},
    {"static", "linear", REQ | ANN | API_AN_BANDED,
     "stationary point under magnetic pull and constant loads", &api_static_ops},
    {"reduction", "time", REQ | LIN | ANN | API_AN_BANDED | CHK,
     "full against reduced model eigenvalues (Guyan, IRS)", &api_reduction_ops},
    {"transient", "time", REQ | ANN, "nonlinear time simulation with rub on the reduced model",
     &api_transient_ops},
    {"bifurcation", "time", REQ | ANN | CHK, "speed-stepped Poincare sections of the rub response",
     &api_bifurcation_ops},
    {"bearing_coefficients", "bearing", API_AN_REQUEST | LIN | BAND | CHK, /* always computed */
     "fluid-film bearing coefficients of geometry bearings", &api_bearing_coefficients_ops},
    {"sweep", "sweep", REQ | LIN | CHK, "grid of static or modal analyses over unit parameters",
     &api_sweep_ops},
    {"ucs", "design", REQ | LIN | ANN | BAND | CHK, "undamped critical speed map", &api_ucs_ops},
    {"frf", "design", REQ | LIN | ANN | API_AN_BANDED | CHK,
     "frequency response functions between DOFs", &api_frf_ops},
    {"design_report", "design", REQ | LIN | BAND, "the unit's HTML design report",
     &api_design_report_ops},
    {"mass_properties", "design", API_AN_BANDED,
     "rotor mass, weight, centre of gravity and moments of inertia", &api_mass_properties_ops},
    {"bearing_load", "measurement", RECS | BAND,
     "guide bearing loads from measured shaft displacements", &api_bearing_load_ops},
    {"spectrum", "measurement", RECS | BAND | API_AN_SERIALIZED, "spectra of measured channels",
     &api_spectrum_ops},
    {"shaft_loads", "measurement", RECS | BAND, "shaft loads from measured strains",
     &api_shaft_loads_ops},
    {"bearing_identification", "measurement", RECS | BAND,
     "bearing stiffness identified from measured loads and orbits",
     &api_bearing_identification_ops},
    {"model_comparison", "calibration", RECS | BAND, "model prediction against a measured record",
     &api_model_comparison_ops},
    {"calibrate", "calibration", RECS | BAND, "least-squares fit of unit parameters to records",
     &api_calibrate_ops},
    {"pull_separation", "calibration", RECS | BAND,
     "magnetic pull separated from records at several excitations", &api_pull_separation_ops},
};
#define N_ROWS (sizeof rows / sizeof rows[0])

/* What a refused large mesh is told to use (api_analysis_large_mesh; api/limits.h
 * API_MAX_DENSE_NODES says why these keep the cap). A table beside the rows, not a member of
 * them, so adding a row stays one line. */
static const struct {
    const char *name, *use;
} large_mesh[] = {
    {"modal", "\"solver\": \"auto\" or \"banded\""},
    {"campbell", "\"solver\": \"auto\" or \"banded\""},
    {"transient", "\"model\": \"reduced\""},
    {"bifurcation", "\"model\": \"reduced\""},
    {"sweep", "modal or static at the points of interest"},
};

const char *api_analysis_large_mesh(const api_analysis_row *row)
{
    for (size_t i = 0; row && i < sizeof large_mesh / sizeof large_mesh[0]; i++)
        if (strcmp(large_mesh[i].name, row->name) == 0)
            return large_mesh[i].use;
    return NULL;
}

void api_chunk_range(size_t n, size_t k, size_t n_chunks, size_t *i0, size_t *i1)
{
    *i0 = k * n / n_chunks;
    *i1 = (k + 1) * n / n_chunks;
}

size_t api_chunks_clamp(size_t n, size_t max_chunks)
{
    n = n < 1 ? 1 : n;
    return n < max_chunks ? n : max_chunks;
}

size_t api_analysis_count(void)
{
    return N_ROWS;
}

const api_analysis_row *api_analysis_at(size_t i)
{
    return i < N_ROWS ? &rows[i] : NULL;
}

const api_analysis_row *api_analysis_find(const char *name)
{
    for (size_t i = 0; name && i < N_ROWS; i++)
        if (strcmp(rows[i].name, name) == 0)
            return &rows[i];
    return NULL;
}

/* "a, b, ..." of the rows whose flags hold none of `without` (0: every row), cut at n bytes. */
static void join(char *buf, size_t n, unsigned without)
{
    size_t len = 0;
    if (n)
        buf[0] = '\0';
    for (size_t i = 0; i < N_ROWS && len < n; i++) {
        if (rows[i].flags & without)
            continue;
        int w = snprintf(buf + len, n - len, "%s%s", len ? ", " : "", rows[i].name);
        if (w < 0)
            break;
        len += (size_t)w;
    }
}

void api_analysis_names_join(char *buf, size_t n)
{
    join(buf, n, 0);
}

void api_analysis_capped_join(char *buf, size_t n)
{
    join(buf, n, API_AN_BANDED);
}

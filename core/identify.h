/* core/identify.h — isotropic guide-bearing stiffness k and damping c from measured bearing
 * force and shaft displacement (paper C eqs 1–6, MODEL §9).
 *
 * With f = k u + c u' (C eq 1 with k_xx = k_yy = k, c_xx = c_yy = c, no cross terms), every
 * sample s gives (C eq 2)
 *   |f_s|^2 = |u_s|^2 k^2 + |u'_s|^2 c^2 + 2 |u_s| |u'_s| cos(theta_s) kc,
 * theta_s the angle between u_s and u'_s, i.e. |u_s| |u'_s| cos(theta_s) = u_s . u'_s. A set
 * stacks m >= 3 such rows taken one revolution apart (C: m = 3, rows s, s+rev, s+2rev, so that
 * the shaft is at the same angular position), R p = f_s with p = [k^2, c^2, kc] (C eqs 5–6),
 * solved by least squares (LAPACK dgels, QR). Rows that repeat (a purely synchronous orbit)
 * make R singular; C Fig 7 shows that sets with a high condition number give unphysical k, so
 * a set is rejected when cond(R) exceeds cond_max. Deviation from C, documented: the
 * condition number (2-norm, singular values by dgesvd) is that of R with its columns scaled to
 * unit length, so the threshold is dimensionless and does not depend on the units of u and f.
 * Sets with k^2 <= 0 or c^2 <= 0 are rejected as unphysical. k = sqrt(p0), c = sqrt(p1).
 *
 * Velocity: when it is not measured, core_identify_velocity differentiates the displacement
 * by second-order central differences, whose gain |sin(w h)| / h (up to fs) amplifies noise,
 * so low-pass the displacement first with the zero-phase filter of core/filter.h (C: 8 Hz).
 * The central difference has no phase error and an amplitude error 1 - sin(w h) / (w h),
 * about (w h)^2 / 6, at angular frequency w, step h = 1/fs. */
#ifndef CORE_IDENTIFY_H
#define CORE_IDENTIFY_H

#include <stddef.h>

#include "core/err.h"

typedef struct core_identify_params {
    size_t n_rows;          /* rows per set, >= 3 (default 3, as C) */
    double samples_per_rev; /* samples per revolution (fs 2 pi / omega or from the keyphasor);
                             * row j of the set starting at s is sample s + round(j * this);
                             * must be >= 1 (no default) */
    double cond_max;        /* reject sets above this condition number (default 1e3) */
    size_t stride;          /* samples between set starts (default 1: every sample) */
} core_identify_params;

/* Defaults as documented; samples_per_rev is left 0 and must be set. */
void core_identify_params_init(core_identify_params *p);

typedef enum core_identify_status {
    CORE_IDENTIFY_ACCEPTED = 0,
    CORE_IDENTIFY_ILL_CONDITIONED, /* cond > cond_max (or a zero column) */
    CORE_IDENTIFY_UNPHYSICAL       /* k^2 <= 0 or c^2 <= 0 */
} core_identify_status;

typedef struct core_identify_set {
    size_t sample; /* first row's sample index */
    double phase;  /* rad in [0, 2 pi): 2 pi (sample mod rev) / rev, the rotor's
                    * angular position relative to sample 0 (or the keyphasor
                    * mark if the record starts there) */
    double alpha;  /* rad: direction atan2(uy, ux) of the displacement at sample */
    double cond;   /* condition number of the column-scaled R (Inf if singular) */
    double k;      /* N/m; NaN unless accepted */
    double c;      /* N s/m; NaN unless accepted */
    core_identify_status status;
} core_identify_set;

typedef struct core_identify_summary {
    double k, c;         /* medians over accepted sets, N/m and N s/m */
    double k_iqr, c_iqr; /* spread: interquartile ranges (linear-interpolated quantiles) */
    size_t n_accepted;
    double accepted_fraction; /* n_accepted / n_sets */
} core_identify_summary;

typedef struct core_identify_ws core_identify_ws;

/* Number of sets core_identify_run produces for a record of n samples: the sets start at
 * 0, stride, 2 stride, ... while the last row (start + round((n_rows - 1) samples_per_rev))
 * stays below n. 0 when the record is shorter than that or p is invalid. */
size_t core_identify_n_sets(size_t n, const core_identify_params *p);

/* Workspace for sets of n_rows rows and summaries of up to n_sets_max sets: LAPACK workspace
 * (queried once) and sorting scratch. NULL + err (CORE_E_INVALID: n_rows < 3; CORE_E_LIMIT;
 * CORE_E_NOMEM) on failure. Caller destroys with core_identify_ws_destroy. */
core_identify_ws *core_identify_ws_create(size_t n_rows, size_t n_sets_max, core_err *err);

/* NULL is fine. */
void core_identify_ws_destroy(core_identify_ws *ws);

/* Identification over a record: bearing force fx, fy (N), displacement ux, uy (m) and
 * velocity vx, vy (m/s), all n samples, read only. sets (caller array of at least
 * core_identify_n_sets(n, p) entries, n_sets_cap its size) is overwritten; *n_sets = count.
 * Returns CORE_OK (even if no set is accepted: see the statuses), CORE_E_INVALID (bad params,
 * NULL arrays, ws for another n_rows), CORE_E_DIM (record shorter than one set: too short;
 * sets too small), CORE_E_NONFINITE (NaN/Inf input), CORE_E_INTERNAL (LAPACK argument error). */
core_code core_identify_run(const double *fx,
                            const double *fy,
                            const double *ux,
                            const double *uy,
                            const double *vx,
                            const double *vy,
                            size_t n,
                            const core_identify_params *p,
                            core_identify_ws *ws,
                            core_identify_set *sets,
                            size_t n_sets_cap,
                            size_t *n_sets,
                            core_err *err);

/* Medians and interquartile ranges of k and c over the accepted sets of sets[0..n) (n at most
 * the workspace's n_sets_max). Returns CORE_OK, CORE_E_DIM (n == 0 or too many sets),
 * CORE_E_SINGULAR (no set accepted; out then has n_accepted 0 and NaN values). */
core_code core_identify_summarize(const core_identify_set *sets,
                                  size_t n,
                                  core_identify_ws *ws,
                                  core_identify_summary *out,
                                  core_err *err);

/* Polar data (C Figs 8–9: means over 2.5 degree intervals): bins of width 2 pi / n_bins over
 * phase; k_mean, c_mean (n_bins each) get the means of accepted sets in each bin (NaN when a bin
 * is empty) and count (n_bins) their numbers. Returns CORE_OK, CORE_E_INVALID (n_bins 0,
 * NULL outputs). */
core_code core_identify_polar(const core_identify_set *sets,
                              size_t n,
                              size_t n_bins,
                              double *k_mean,
                              double *c_mean,
                              size_t *count,
                              core_err *err);

/* Velocity v[0..n) (m/s) of displacement u[0..n) (m) sampled at fs (1/s): central differences
 * (u[i+1] - u[i-1]) fs / 2 inside, second-order one-sided differences (-3 u0 + 4 u1 - u2) fs / 2
 * at the ends (exact for quadratics). v must not alias u. Returns CORE_OK, CORE_E_INVALID (fs
 * not > 0), CORE_E_DIM (n < 3), CORE_E_NONFINITE. */
core_code core_identify_velocity(const double *u, size_t n, double fs, double *v, core_err *err);

#endif

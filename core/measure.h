/* core/measure.h — bearing loads from bracket strain gauges and load cells, shaft loads from
 * strain telemetry, load statistics (MODEL §9; T 38–45; paper A eqs 1–3; paper C eqs 3–4).
 *
 * Bracket spokes. Spoke i runs from the bearing hub outward along the unit vector
 * e_i = (cos phi_i, sin phi_i) in the bearing plane, inclined by beta_i to that plane. A spoke
 * carries axial force N_i = E_i A_i eps_i (tension > 0) whose in-plane part N_i cos beta_i
 * pulls the hub along e_i, so equilibrium of the hub under the bearing load F gives
 *   F = -sum_i E_i A_i cos(beta_i) eps_i e_i                    (T 38–39, A 1–2, MODEL §9).
 * This is statics only: it is exact for ANY spoke arrangement (spacing, count, per-spoke E A)
 * as long as the spokes carry axial force only (pin-jointed, bending removed from the gauge
 * reading as T §3.1 requires) and eps_i is the force-dependent strain. What needs the
 * arrangement is the compensation: a thermal strain eps_t common to all spokes adds
 * -E A cos(beta) eps_t sum_i e_i, which vanishes only when sum_i e_i = 0 (equally spaced
 * spokes, n >= 2, or any centrally symmetric set: A eq 3 "if the bracket is symmetric").
 * The thesis brackets (12 and 8 spokes at Porsi, 18 at Porjus) are equally spaced.
 *
 * Compensation (A eq 3 eps_i = eps_f + eps_t, A/C text): the force strain is
 *   eps_f,i(t) = eps_i(t) - eps_temp,i(t) - offset_i,
 * eps_temp,i the reading of the spoke's temperature-compensation gauge (a gauge on an unloaded
 * dummy block beside it; NULL when there is none) and offset_i the pre-load: the mean over a
 * standstill reference record of (eps_i - eps_temp,i), core_measure_preload. */
#ifndef CORE_MEASURE_H
#define CORE_MEASURE_H

#include <stddef.h>

#include "core/err.h"

/* One strain channel of a bracket spoke or a bearing load cell. The arrays are borrowed. */
typedef struct core_gauge {
    double angle;              /* phi, rad from the x axis, hub -> outer end of the spoke */
    double inclination;        /* beta, rad, spoke axis to the bearing plane (spokes only) */
    double gain;               /* spokes: E * A (N); load cells: calibration k (N per strain) */
    double offset;             /* pre-load strain subtracted (core_measure_preload), 0 if none */
    const double *strain;      /* n_samples apparent strain, m/m */
    const double *temp_strain; /* n_samples temperature-compensation gauge strain, or NULL */
} core_gauge;

/* Pre-load offset of one gauge: mean over ref[0..n) of (ref_strain - ref_temp) recorded at
 * standstill (ref_temp may be NULL). Returns CORE_OK, CORE_E_DIM (n == 0), CORE_E_NONFINITE. */
core_code core_measure_preload(
    const double *ref_strain, const double *ref_temp, size_t n, double *offset, core_err *err);

/* Bearing load from bracket spokes: for every sample t,
 *   fx = -sum_i gain_i cos(beta_i) eps_f,i cos phi_i,  fy = -sum_i gain_i cos(beta_i) eps_f,i
 *   sin phi_i   (N), eps_f as in the file comment.
 * fx, fy: caller arrays of n_samples, overwritten. Returns CORE_OK, CORE_E_INVALID (NULL
 * arrays, gain not finite), CORE_E_DIM (no gauges or samples), CORE_E_NONFINITE (NaN strain;
 * where names the gauge). No allocation. */
core_code core_measure_spoke_load(
    const core_gauge *g, size_t n_gauges, size_t n_samples, double *fx, double *fy, core_err *err);

/* Bearing load from load-cell pins behind the pads (T 40–41): fx = sum_i k_i eps_f,i cos phi_i,
 * fy = sum_i k_i eps_f,i sin phi_i with k_i = gain_i (inclination ignored; the sign convention
 * of T 40–41: a cell reads positive strain for load along +e_i). Arguments and codes as
 * core_measure_spoke_load. */
core_code core_measure_cell_load(
    const core_gauge *g, size_t n_gauges, size_t n_samples, double *fx, double *fy, core_err *err);

/* Measured shaft section (a hollow circle). */
typedef struct core_shaft_section {
    double r_outer; /* m, > 0 */
    double r_inner; /* m, 0 <= r_inner < r_outer */
    double e;       /* Young's modulus, Pa */
    double nu;      /* Poisson's ratio, (-1, 0.5) */
} core_shaft_section;

/* Output arrays of core_measure_shaft_loads (caller storage of n samples each; a NULL member
 * is skipped, as is an output whose input strain is NULL). */
typedef struct core_shaft_loads {
    double *f_axial;    /* N, T 42: eps_ax E pi (ro^2 - ri^2) */
    double *m_torsion;  /* N m, T 43: eps_v E pi (ro^4 - ri^4) / (2 ro (1 + nu)); eps_v is the
                         * strain of a gauge at 45 deg to the axis (half the shear strain) */
    double *m_bend_x;   /* N m, T 44: E pi (ro^4 - ri^4) eps_b / (4 ro) from the x gauge */
    double *m_bend_y;   /* N m, same from the y gauge */
    double *sigma_bend; /* Pa, c sqrt(Mbx^2 + Mby^2) / I, c = ro, I = pi (ro^4 - ri^4) / 4 */
    double *power;      /* W, T 45: P = Mv omega */
} core_shaft_loads;

/* Shaft loads from strain telemetry: eps_ax, eps_v, eps_bx, eps_by each n samples or NULL;
 * omega the spin speed (rad/s) for the power. sigma_bend needs both bending inputs, power the
 * torsion input. Returns CORE_OK, CORE_E_INVALID (section out of range, omega not finite),
 * CORE_E_DIM (n == 0), CORE_E_NONFINITE (NaN strain). */
core_code core_measure_shaft_loads(const core_shaft_section *sec,
                                   size_t n,
                                   const double *eps_ax,
                                   const double *eps_v,
                                   const double *eps_bx,
                                   const double *eps_by,
                                   double omega,
                                   core_shaft_loads *out,
                                   core_err *err);

/* Statistics of a load record (fx, fy). std is the sample standard deviation (n - 1). */
typedef struct core_load_stats {
    double mean_x, mean_y; /* N: the static load */
    double std_x, std_y;   /* N */
    double mean_magnitude; /* N, |mean| */
    double mean_direction; /* rad, atan2(mean_y, mean_x) in (-pi, pi] */
} core_load_stats;

/* Returns CORE_OK, CORE_E_DIM (n < 2), CORE_E_NONFINITE. */
core_code core_measure_load_stats(
    const double *fx, const double *fy, size_t n, core_load_stats *out, core_err *err);

#endif

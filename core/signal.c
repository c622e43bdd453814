/* core/signal.c — sine fit and keyphasor marks (core/signal.h). */
#include "core/signal.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>

#include "core/const.h"

core_code
core_sine_fit_run(const double *x, size_t n, double fs, double w, core_sine_fit *out, core_err *err)
{
    if (n < 3 || !(fs > 0) || !isfinite(fs) || !(w > 0) || !isfinite(w))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "needs n >= 3 samples and finite fs, w > 0 (n = %zu, fs = %g Hz, "
                            "w = %g rad/s)",
                            n, fs, w);
    /* normal equations S p = r of the design rows f = (1, cos w t, sin w t) */
    double s[9] = {0}, r[3] = {0};
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs, f[3] = {1, cos(w * t), sin(w * t)};
        for (int a = 0; a < 3; a++) {
            r[a] += f[a] * x[i];
            for (int b = 0; b < 3; b++)
                s[a + 3 * b] += f[a] * f[b];
        }
    }
    /* Cholesky, then the reciprocal condition number: rounding leaves a dependent column
     * (sin at the Nyquist frequency is ~1e-16 i, not 0) slightly positive definite */
    double norm1 = 0;
    for (int b = 0; b < 3; b++)
        norm1 = fmax(norm1, fabs(s[3 * b]) + fabs(s[1 + 3 * b]) + fabs(s[2 + 3 * b]));
    double rcond = 0, work[9];
    lapack_int iwork[3];
    lapack_int info = LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', 3, s, 3);
    if (info == 0)
        info = LAPACKE_dpocon_work(LAPACK_COL_MAJOR, 'L', 3, s, 3, norm1, &rcond, work, iwork);
    if (info != 0 || !(rcond > 1e3 * DBL_EPSILON))
        return core_err_set(err, CORE_E_SINGULAR, __func__,
                            "a sine of %g Hz cannot be fitted to %zu samples at %g Hz (the "
                            "constant, cosine and sine are not independent)",
                            w / (2 * CORE_PI), n, fs);
    LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'L', 3, 1, s, 3, r, 3);
    out->offset = r[0];
    out->c = r[1];
    out->s = r[2];
    out->amp = hypot(r[1], r[2]);
    out->phase = atan2(-r[2], r[1]);
    return CORE_OK;
}

void core_keyphasor_scan(
    const double *x, size_t n, size_t *marks, size_t max_marks, core_keyphasor *kp)
{
    kp->n_marks = kp->first = kp->last = 0;
    kp->samples_per_rev = 0;
    if (n == 0)
        return;
    double lo = x[0], hi = x[0];
    for (size_t j = 0; j < n; j++) {
        lo = x[j] < lo ? x[j] : lo;
        hi = x[j] > hi ? x[j] : hi;
    }
    double mid = 0.5 * (lo + hi);
    for (size_t j = 1; j < n; j++)
        if (x[j - 1] < mid && x[j] >= mid) {
            if (!kp->n_marks)
                kp->first = j;
            kp->last = j;
            if (kp->n_marks < max_marks)
                marks[kp->n_marks] = j;
            kp->n_marks++;
        }
    if (kp->n_marks >= 2)
        kp->samples_per_rev = (double)(kp->last - kp->first) / (double)(kp->n_marks - 1);
}

double core_keyphasor_speed(const core_keyphasor *kp, double fs)
{
    return kp->samples_per_rev > 0 ? 2 * CORE_PI * fs / kp->samples_per_rev : 0;
}

core_code core_probe_displacement(const double *d1,
                                  const double *d2,
                                  size_t n,
                                  double a1,
                                  double a2,
                                  double *ux,
                                  double *uy,
                                  core_err *err)
{
    double c1 = cos(a1), s1 = sin(a1);
    double c2 = cos(a2), s2 = sin(a2), det = c1 * s2 - s1 * c2;
    if (!(fabs(det) > 1e-6))
        return core_err_set(err, CORE_E_SINGULAR, __func__,
                            "the probes at %g and %g rad are parallel", a1, a2);
    for (size_t i = 0; i < n; i++) {
        ux[i] = (d1[i] * s2 - d2[i] * s1) / det;
        uy[i] = (c1 * d2[i] - c2 * d1[i]) / det;
    }
    return CORE_OK;
}

void core_series_stats_of(const double *v, size_t n, core_series_stats *out)
{
    double s = 0, s2 = 0, lo = v[0], hi = v[0];
    for (size_t i = 0; i < n; i++) {
        s += v[i];
        lo = v[i] < lo ? v[i] : lo;
        hi = v[i] > hi ? v[i] : hi;
    }
    double mean = s / (double)n;
    for (size_t i = 0; i < n; i++)
        s2 += (v[i] - mean) * (v[i] - mean);
    out->mean = mean;
    out->std = sqrt(s2 / (double)(n > 1 ? n - 1 : 1));
    out->min = lo;
    out->max = hi;
}

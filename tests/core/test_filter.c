/* tests/core/test_filter.c — zero-phase Butterworth filters (core/filter.h).
 * Reference: the bilinear-transformed Butterworth response has the closed form
 *   low-pass  |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^(2N))
 *   band-pass |H(f)|^2 = 1 / (1 + ((W^2 - W0^2) / (B W))^(2N)),  W = tan(pi f/fs) (prewarped),
 *             W0^2 = W_lo W_hi, B = W_hi - W_lo
 * (Oppenheim & Schafer, Discrete-Time Signal Processing, §7.1: bilinear transform maps the
 * analog response at Omega = 2 fs tan(w/2); Butterworth |H_a|^2 = 1/(1 + (Omega/Omega_c)^2N);
 * the band-pass by s -> (s^2 + W0^2)/(B s)). Paper A: 30 Hz low-pass against 50 Hz mains,
 * 1.8–2.2 Hz band-pass around 2.08 Hz. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "core/filter.h"
#include "core/mem.h"
#include "tests/t.h"

static const double tpi = 6.283185307179586477;

static double lp_mag2(double f, double fc, double fs, int n)
{
    double r = tan(0.5 * tpi * f / fs) / tan(0.5 * tpi * fc / fs);
    return 1.0 / (1.0 + pow(r, 2.0 * n));
}

static double bp_mag2(double f, double flo, double fhi, double fs, int n)
{
    double w = tan(0.5 * tpi * f / fs), wl = tan(0.5 * tpi * flo / fs),
           wh = tan(0.5 * tpi * fhi / fs);
    double r = (w * w - wl * wh) / ((wh - wl) * w);
    return 1.0 / (1.0 + pow(r, 2.0 * n));
}

T_TEST(filter_lowpass_response_closed_form)
{
    const double fs = 1000.0, fc = 30.0;
    for (int order = 1; order <= 7; order++) {
        core_filter *f = core_filter_lowpass_create(order, fc, fs, NULL);
        T_CHECK(f != NULL);
        if (!f)
            return;
        T_CHECK_REL(cabs(core_filter_response(f, fc)), 1.0 / sqrt(2.0), 1e-12);
        T_CHECK_REL(cabs(core_filter_response(f, 0.0)), 1.0, 1e-13);
        const double freqs[] = {3.17, 18.4, 29.3, 41.9, 50.0, 100.0, 273.6};
        for (size_t i = 0; i < sizeof freqs / sizeof freqs[0]; i++) {
            double h = cabs(core_filter_response(f, freqs[i]));
            T_CHECK_REL(h * h, lp_mag2(freqs[i], fc, fs, order), 1e-9);
        }
        core_filter_destroy(f);
    }
}

T_TEST(filter_bandpass_response_closed_form)
{
    const double fs = 200.0, flo = 1.8, fhi = 2.2;
    for (int order = 1; order <= 5; order++) {
        core_filter *f = core_filter_bandpass_create(order, flo, fhi, fs, NULL);
        T_CHECK(f != NULL);
        if (!f)
            return;
        T_CHECK_REL(cabs(core_filter_response(f, flo)), 1.0 / sqrt(2.0), 1e-9);
        T_CHECK_REL(cabs(core_filter_response(f, fhi)), 1.0 / sqrt(2.0), 1e-9);
        double w0 = sqrt(tan(0.5 * tpi * flo / fs) * tan(0.5 * tpi * fhi / fs));
        double f0 = atan(w0) * fs / (0.5 * tpi);
        T_CHECK_REL(cabs(core_filter_response(f, f0)), 1.0, 1e-10);
        const double freqs[] = {0.65, 1.63, 1.97, 2.08, 2.41, 4.16, 10.4, 50.0};
        for (size_t i = 0; i < sizeof freqs / sizeof freqs[0]; i++) {
            double h = cabs(core_filter_response(f, freqs[i]));
            double want = bp_mag2(freqs[i], flo, fhi, fs, order);
            /* Deep stop band: compare absolutely (the closed form's own rounding dominates). */
            if (want > 1e-8)
                T_CHECK_REL(h * h, want, 1e-7);
            else
                T_CHECK_ABS(h * h, want, 1e-12);
        }
        core_filter_destroy(f);
    }
}

/* Zero phase: a passband sine comes out unshifted (cross-correlation peak at lag 0) and scaled
 * by |H|^2; 50 Hz mains pick-up is attenuated by exactly |H(50)|^2 of the 30 Hz design. */
T_TEST(filter_filtfilt_zero_phase_and_mains_rejection)
{
    const double fs = 1000.0, fc = 30.0, a1 = 2.385, a2 = 0.731, f1 = 7.31, f2 = 50.0;
    const int order = 5;
    const size_t n = 8000;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *m = malloc(n * sizeof *m);
    core_filter *f = core_filter_lowpass_create(order, fc, fs, NULL);
    core_filter_ws *ws = core_filter_ws_create(f, n, NULL);
    T_CHECK(x && y && m && f && ws);
    if (!x || !y || !m || !f || !ws)
        goto out;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        x[i] = a1 * sin(tpi * f1 * t + 0.37);
        m[i] = a2 * sin(tpi * f2 * t + 1.91);
    }
    T_CHECK_EQ(core_filter_filtfilt(f, x, n, y, ws, NULL), CORE_OK);
    double g1 = lp_mag2(f1, fc, fs, order);
    /* Lag of the cross-correlation maximum over the interior. */
    int best_lag = 99;
    double best = -1e300;
    for (int lag = -6; lag <= 6; lag++) {
        double s = 0.0;
        for (size_t i = 1000; i < n - 1000; i++)
            s += x[i] * y[(size_t)((long)i + lag)];
        if (s > best) {
            best = s;
            best_lag = lag;
        }
    }
    T_CHECK_EQ(best_lag, 0);
    double maxerr = 0.0;
    for (size_t i = 1000; i < n - 1000; i++)
        maxerr = fmax(maxerr, fabs(y[i] - g1 * x[i]));
    T_CHECK(maxerr < 1e-3 * a1);
    T_CHECK(fabs(1.0 - g1) < 2e-5); /* a passband sine keeps its amplitude to 1e-3 */
    /* Mains: steady-state amplitude |H(50)|^2 a2, in place (y == x allowed). */
    T_CHECK_EQ(core_filter_filtfilt(f, m, n, m, ws, NULL), CORE_OK);
    double peak = 0.0;
    for (size_t i = 2000; i < n - 2000; i++)
        peak = fmax(peak, fabs(m[i]));
    double g2 = lp_mag2(f2, fc, fs, order);
    T_CHECK_REL(peak, g2 * a2, 2e-3);
    T_CHECK(20.0 * log10(g2) < -40.0); /* 5th order at 50/30: about -45 dB zero-phase */
out:
    core_filter_ws_destroy(ws);
    core_filter_destroy(f);
    free(x);
    free(y);
    free(m);
}

/* The 1.8–2.2 Hz band-pass of A isolates 2.08 Hz from the 0.65 Hz rope and 10.4 Hz blade
 * passing; a constant passes a low-pass unchanged to the very edges (steady-state start). */
T_TEST(filter_bandpass_isolates_running_speed_and_edges)
{
    const double fs = 100.0;
    const size_t n = 12000;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    core_filter *bp = core_filter_bandpass_create(2, 1.8, 2.2, fs, NULL);
    core_filter *lp = core_filter_lowpass_create(4, 8.0, fs, NULL);
    core_filter_ws *ws = core_filter_ws_create(bp, n, NULL);
    T_CHECK(x && y && bp && lp && ws);
    if (!x || !y || !bp || !lp || !ws)
        goto out;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        x[i] = 3.71 + 1.93 * cos(tpi * 2.08 * t + 0.4) + 2.61 * sin(tpi * 0.65 * t) +
               0.87 * sin(tpi * 10.4 * t + 2.2);
    }
    T_CHECK_EQ(core_filter_filtfilt(bp, x, n, y, ws, NULL), CORE_OK);
    double g = bp_mag2(2.08, 1.8, 2.2, fs, 2), maxerr = 0.0;
    for (size_t i = 3000; i < n - 3000; i++) {
        double t = (double)i / fs;
        maxerr = fmax(maxerr, fabs(y[i] - g * 1.93 * cos(tpi * 2.08 * t + 0.4)));
    }
    /* Leakage of the others: 2.61 |H(0.65)|^2 + 0.87 |H(10.4)|^2 + transients, below 2e-3. */
    T_CHECK(maxerr < 2e-3);
    for (size_t i = 0; i < n; i++)
        x[i] = -4.173;
    T_CHECK_EQ(core_filter_filtfilt(lp, x, n, y, ws, NULL), CORE_OK);
    double cerr = 0.0;
    for (size_t i = 0; i < n; i++)
        cerr = fmax(cerr, fabs(y[i] + 4.173));
    T_CHECK(cerr < 1e-12);
out:
    core_filter_ws_destroy(ws);
    core_filter_destroy(bp);
    core_filter_destroy(lp);
    free(x);
    free(y);
}

T_TEST(filter_errors)
{
    core_err e;
    core_err_clear(&e);
    T_CHECK(core_filter_lowpass_create(0, 30.0, 1000.0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK(core_filter_lowpass_create(CORE_FILTER_MAX_ORDER + 1, 30.0, 1000.0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK(core_filter_lowpass_create(4, 30.0, 0.0, &e) == NULL); /* zero sample rate */
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK(core_filter_lowpass_create(4, 500.0, 1000.0, &e) == NULL); /* at Nyquist */
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK(core_filter_lowpass_create(4, NAN, 1000.0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_NONFINITE);
    core_err_clear(&e);
    T_CHECK(core_filter_bandpass_create(2, 2.2, 1.8, 100.0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK(core_filter_bandpass_create(2, 1.8, 2.2, 0.0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK(core_filter_bandpass_create(2, 1.8, INFINITY, 100.0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_NONFINITE);

    core_filter *f = core_filter_lowpass_create(3, 30.0, 1000.0, NULL);
    T_CHECK(f != NULL);
    if (!f)
        return;
    core_err_clear(&e);
    T_CHECK(core_filter_ws_create(f, 0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_filter_ws *ws = core_filter_ws_create(f, 64, NULL);
    T_CHECK(ws != NULL);
    double x[100], y[100];
    for (size_t i = 0; i < 100; i++)
        x[i] = sin(0.173 * (double)i);
    size_t pad = core_filter_padlen(f);
    T_CHECK_EQ(pad, 3 * (2 * 2 + 1 - 1)); /* 3rd order: one biquad + one first-order section */
    core_err_clear(&e);
    T_CHECK_EQ(core_filter_filtfilt(f, x, pad, y, ws, &e), CORE_E_DIM); /* too short */
    core_err_clear(&e);
    T_CHECK_EQ(core_filter_filtfilt(f, x, 100, y, ws, &e), CORE_E_DIM); /* beyond workspace */
    x[17] = NAN;
    core_err_clear(&e);
    T_CHECK_EQ(core_filter_filtfilt(f, x, 60, y, ws, &e), CORE_E_NONFINITE);
    core_err_clear(&e);
    T_CHECK_EQ(core_filter_filtfilt(f, NULL, 60, y, ws, &e), CORE_E_INVALID);
    core_filter_ws_destroy(ws);
    core_filter_destroy(f);
}

T_TEST(filter_oom)
{
    int ok = 0;
    for (long n = 1; n < 20 && !ok; n++) {
        core_fault_arm(n);
        core_err e;
        core_err_clear(&e);
        core_filter *lp = core_filter_lowpass_create(5, 30.0, 1000.0, &e);
        core_filter *bp = lp ? core_filter_bandpass_create(3, 1.8, 2.2, 100.0, &e) : NULL;
        core_filter_ws *ws = bp ? core_filter_ws_create(bp, 500, &e) : NULL;
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK(ws == NULL);
            T_CHECK_EQ(e.code, CORE_E_NOMEM);
        } else {
            T_CHECK(ws != NULL);
            ok = 1;
        }
        core_filter_ws_destroy(ws);
        core_filter_destroy(bp);
        core_filter_destroy(lp);
    }
    T_CHECK(ok);
}

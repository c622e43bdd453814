/* tests/core/test_signal.c — sine fit and keyphasor marks (core/signal.h).
 * References: closed forms. A record x = a0 + A cos(w t + phi) is fitted exactly (a linear
 * least-squares problem with a zero residual) over any length; a second tone at another
 * whole number of periods per record is orthogonal to the first and leaves its fit alone.
 * Keyphasor pulses rising at sample 100 + k P (P samples per revolution) are marked at the
 * first sample at or after each rise, ceil(100 + k P). */
#include <math.h>

#include "core/signal.h"
#include "tests/t.h"

static const double tpi = 6.283185307179586477;

T_TEST(signal_sine_fit_known_tone)
{
    enum { N = 2000 };
    static double x[N];
    const double fs = 200, f = 2.0833333333333335, a0 = -3.1, amp = 7279.0, phi = 0.3977;
    /* 20.83 periods: not whole, the fit is still exact */
    for (int i = 0; i < N; i++)
        x[i] = a0 + amp * cos(tpi * f * i / fs + phi);
    core_sine_fit s;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_sine_fit_run(x, N, fs, tpi * f, &s, &e), CORE_OK);
    T_CHECK_REL(s.amp, amp, 1e-12);
    T_CHECK_ABS(s.phase, phi, 1e-12);
    T_CHECK_REL(s.offset, a0, 1e-9);
    T_CHECK_REL(s.c, amp * cos(phi), 1e-12);
    T_CHECK_REL(s.s, -amp * sin(phi), 1e-12);
    /* a phase past pi/2 and a negative one come back in (-pi, pi] */
    for (int i = 0; i < N; i++)
        x[i] = amp * cos(tpi * f * i / fs - 2.9);
    T_CHECK_EQ(core_sine_fit_run(x, N, fs, tpi * f, &s, &e), CORE_OK);
    T_CHECK_ABS(s.phase, -2.9, 1e-12);
    T_CHECK_ABS(s.offset, 0, 1e-9 * amp);
}

T_TEST(signal_sine_fit_ignores_orthogonal_tone)
{
    /* 4032 samples at 200 Hz = 42 periods of 2.0833 Hz and 210 of 10.4167 Hz: over whole
     * periods the blade-passing tone is orthogonal to 1, cos and sin of the 1x */
    enum { N = 4032 };
    static double x[N];
    const double fs = 200, f1 = 125.0 / 60, f5 = 5 * f1;
    for (int i = 0; i < N; i++) {
        double t = i / fs;
        x[i] = 12.5 + 3.0 * cos(tpi * f1 * t + 1.1) + 40.0 * sin(tpi * f5 * t + 0.2);
    }
    core_sine_fit s;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_sine_fit_run(x, N, fs, tpi * f1, &s, &e), CORE_OK);
    T_CHECK_REL(s.amp, 3.0, 1e-10);
    T_CHECK_ABS(s.phase, 1.1, 1e-10);
    T_CHECK_REL(s.offset, 12.5, 1e-10);
    T_CHECK_EQ(core_sine_fit_run(x, N, fs, tpi * f5, &s, &e), CORE_OK);
    T_CHECK_REL(s.amp, 40.0, 1e-10);
    T_CHECK_ABS(s.phase, 0.2 - tpi / 4, 1e-10); /* sin(u) = cos(u - pi/2) */
}

T_TEST(signal_sine_fit_refuses_dependent_columns)
{
    double x[64];
    for (int i = 0; i < 64; i++)
        x[i] = (i % 2) ? 1.0 : -1.0;
    core_sine_fit s;
    core_err e;
    /* at the Nyquist frequency sin(pi i) vanishes (to rounding) at every sample */
    core_err_clear(&e);
    T_CHECK_EQ(core_sine_fit_run(x, 64, 100, tpi * 50, &s, &e), CORE_E_SINGULAR);
    /* a period 10^6 times the record: 1, cos, sin barely differ over it */
    core_err_clear(&e);
    T_CHECK_EQ(core_sine_fit_run(x, 64, 100, tpi * 1e-6, &s, &e), CORE_E_SINGULAR);
    core_err_clear(&e);
    T_CHECK_EQ(core_sine_fit_run(x, 2, 100, tpi, &s, &e), CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK_EQ(core_sine_fit_run(x, 64, 100, NAN, &s, &e), CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK_EQ(core_sine_fit_run(x, 64, 0, tpi, &s, &e), CORE_E_INVALID);
}

/* pulses of `width` samples at level 5 V (on 0.2 V) rising at 100 + k p */
static void pulses(double *x, size_t n, double p, double width)
{
    for (size_t j = 0; j < n; j++) {
        double ph = (double)j - 100;
        x[j] = ph >= 0 && fmod(ph, p) < width ? 5.0 : 0.2;
    }
}

T_TEST(signal_keyphasor_revolutions_and_speed)
{
    enum { N = 5000 };
    static double x[N];
    size_t marks[16];
    core_keyphasor kp;
    /* 125 rpm at 1 kHz: 480 samples per revolution, marks at 100, 580, ..., 4900 */
    pulses(x, N, 480, 10);
    core_keyphasor_scan(x, N, marks, 16, &kp);
    T_CHECK_EQ(kp.n_marks, 11);
    for (size_t k = 0; k < 11; k++)
        T_CHECK_EQ(marks[k], 100 + 480 * k);
    T_CHECK_EQ(kp.first, 100);
    T_CHECK_EQ(kp.last, 100 + 480 * 10);
    T_CHECK_REL(kp.samples_per_rev, 480, 1e-15);
    T_CHECK_REL(core_keyphasor_speed(&kp, 1000), 125.0 * tpi / 60, 1e-15);
    /* 479.5 samples per revolution: marks at ceil(100 + 479.5 k), mean spacing
     * (ceil(100 + 479.5 * 10) - 100) / 10 = 479.5 */
    pulses(x, N, 479.5, 10);
    core_keyphasor_scan(x, N, marks, 4, &kp);
    T_CHECK_EQ(kp.n_marks, 11);
    for (size_t k = 0; k < 4; k++)
        T_CHECK_EQ(marks[k], (size_t)ceil(100 + 479.5 * (double)k));
    T_CHECK_EQ(kp.last, (size_t)ceil(100 + 479.5 * 10));
    T_CHECK_REL(kp.samples_per_rev, 479.5, 1e-15);
    T_CHECK_REL(core_keyphasor_speed(&kp, 1000), tpi * 1000 / 479.5, 1e-15);
}

T_TEST(signal_keyphasor_too_few_marks)
{
    double x[500];
    core_keyphasor kp;
    /* one rise (at 100; the next would be at 580): a mark, no spacing, no speed */
    pulses(x, 500, 480, 10);
    core_keyphasor_scan(x, 500, NULL, 0, &kp);
    T_CHECK_EQ(kp.n_marks, 1);
    T_CHECK_EQ(kp.first, 100);
    T_CHECK_EQ(kp.samples_per_rev, 0);
    T_CHECK_EQ(core_keyphasor_speed(&kp, 1000), 0);
    /* a constant signal: none */
    for (int j = 0; j < 500; j++)
        x[j] = 2.5;
    core_keyphasor_scan(x, 500, NULL, 0, &kp);
    T_CHECK_EQ(kp.n_marks, 0);
    core_keyphasor_scan(x, 0, NULL, 0, &kp);
    T_CHECK_EQ(kp.n_marks, 0);
}

T_TEST(signal_probe_displacement_closed_form)
{
    /* an orbit u = (3 cos t, 2 sin t) read by probes at 45 and 135 degrees: d = u . e(a) */
    enum { N = 16 };
    double d1[N], d2[N], ux[N], uy[N], a1 = tpi / 8, a2 = 3 * tpi / 8;
    for (int i = 0; i < N; i++) {
        double t = tpi * i / N, x = 3 * cos(t), y = 2 * sin(t);
        d1[i] = x * cos(a1) + y * sin(a1);
        d2[i] = x * cos(a2) + y * sin(a2);
    }
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_probe_displacement(d1, d2, N, a1, a2, ux, uy, &e), CORE_OK);
    for (int i = 0; i < N; i++) {
        double t = tpi * i / N;
        T_CHECK_ABS(ux[i], 3 * cos(t), 1e-14);
        T_CHECK_ABS(uy[i], 2 * sin(t), 1e-14);
    }
    /* x and y probes read the components themselves */
    T_CHECK_EQ(core_probe_displacement(d1, d2, N, 0, tpi / 4, ux, uy, &e), CORE_OK);
    T_CHECK_ABS(ux[3], d1[3], 1e-15);
    T_CHECK_ABS(uy[3], d2[3], 1e-15);
    /* parallel (and anti-parallel) probes */
    core_err_clear(&e);
    T_CHECK_EQ(core_probe_displacement(d1, d2, N, 0.3, 0.3, ux, uy, &e), CORE_E_SINGULAR);
    core_err_clear(&e);
    T_CHECK_EQ(core_probe_displacement(d1, d2, N, 0.3, 0.3 + tpi / 2, ux, uy, &e), CORE_E_SINGULAR);
}

T_TEST(signal_series_stats_closed_form)
{
    /* 1e9 + k, k = 1..100: mean 1e9 + 50.5, std sqrt(n (n + 1) / 12) = 29.011..., the
     * offset tests the two-pass mean (a one-pass sum of squares would lose ~7 digits) */
    double v[100];
    for (int k = 0; k < 100; k++)
        v[k] = 1e9 + (double)(k + 1);
    core_series_stats st;
    core_series_stats_of(v, 100, &st);
    T_CHECK_REL(st.mean, 1e9 + 50.5, 1e-15);
    T_CHECK_REL(st.std, sqrt(100.0 * 101.0 / 12.0), 1e-12);
    T_CHECK_EQ(st.min, 1e9 + 1);
    T_CHECK_EQ(st.max, 1e9 + 100);
    core_series_stats_of(v + 7, 1, &st);
    T_CHECK_EQ(st.mean, 1e9 + 8);
    T_CHECK_EQ(st.std, 0);
}

/* tests/core/test_spectrum.c — Welch spectra, peaks and labels (core/spectrum.h).
 * References: the Welch estimator and its scalings (Welch, IEEE Trans. Audio Electroacoust. 15,
 * 1967; Heinzel, Rüdiger & Schilling, "Spectrum and spectral density estimation by the DFT",
 * 2002, §9: amplitude 2|X|/S1, PSD 2|X|^2/(fs S2)); Parseval's theorem; paper A Fig 4 for the
 * sources (vortex rope 0.65 Hz, running speed 2.08 Hz, blade passing 10.4 Hz = 5 blades). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "core/mem.h"
#include "core/spectrum.h"
#include "tests/t.h"

static const double tpi = 6.283185307179586477;

/* Independent Gaussian source for the tests: 64-bit LCG (Knuth MMIX) + Box–Muller. */
static double uniform01(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(uint64_t *s)
{
    double u1 = uniform01(s), u2 = uniform01(s);
    return sqrt(-2.0 * log(u1)) * cos(tpi * u2);
}

/* A Fig 4-like record: rope, 1x, 2x, blade passing, mains and 2x mains pick-up, static part. */
T_TEST(spectrum_welch_sines_amplitudes_frequencies_labels)
{
    const double fs = 512.0, frun = 2.08;
    const size_t seg = 8192, n = 512 * 180;
    const double f[6] = {0.65, frun, 2.0 * frun, 5.0 * frun, 50.0, 100.0};
    const double a[6] = {9.13, 4.27, 0.538, 1.73, 0.613, 0.389};
    const core_peak_label want[6] = {CORE_PEAK_VORTEX_ROPE, CORE_PEAK_1X,    CORE_PEAK_2X,
                                     CORE_PEAK_BLADE_PASS,  CORE_PEAK_MAINS, CORE_PEAK_MAINS_2X};
    double *x = malloc(n * sizeof *x);
    core_spectrum_ws *ws = core_spectrum_ws_create(seg, NULL);
    size_t nb = ws ? core_spectrum_n_bins(ws) : 0;
    double *amp = malloc((nb + 1) * sizeof *amp);
    T_CHECK(x && ws && amp);
    if (!x || !ws || !amp)
        goto out;
    T_CHECK_EQ(nb, seg / 2 + 1);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        x[i] = 3.31;
        for (size_t c = 0; c < 6; c++)
            x[i] += a[c] * cos(tpi * f[c] * t + 0.7 * (double)c + 0.2);
    }
    size_t nseg = 0;
    T_CHECK_EQ(core_spectrum_welch(x, n, fs, seg / 2, CORE_SPECTRUM_DETREND_MEAN, ws, amp, NULL,
                                   &nseg, NULL),
               CORE_OK);
    T_CHECK_EQ(nseg, 1 + (n - seg) / (seg / 2));
    double df = fs / (double)seg;
    core_peak pk[12], pp[12];
    size_t np = 0, npp = 0;
    T_CHECK_EQ(core_spectrum_peaks(amp, nb, df, 0.1, CORE_PEAK_INTERP_HANN, 12, pk, &np, NULL),
               CORE_OK);
    T_CHECK_EQ(
        core_spectrum_peaks(amp, nb, df, 0.1, CORE_PEAK_INTERP_PARABOLIC, 12, pp, &npp, NULL),
        CORE_OK);
    T_CHECK_EQ(np, 6);
    T_CHECK_EQ(npp, 6);
    core_peak_sources src;
    core_peak_sources_init(&src);
    src.omega = tpi * frun;
    src.blades = 5;
    src.mains_freq = 50.0;
    src.tol = 2.0 * df;
    T_CHECK_EQ(core_spectrum_label_peaks(&src, pk, np, NULL), CORE_OK);
    for (size_t c = 0; c < 6; c++) {
        /* Peaks come sorted by amplitude; find the one near f[c]. */
        size_t j = 0, jp = 0;
        for (size_t i = 0; i < np; i++)
            if (fabs(pk[i].freq - f[c]) < fabs(pk[j].freq - f[c]))
                j = i;
        for (size_t i = 0; i < npp; i++)
            if (fabs(pp[i].freq - f[c]) < fabs(pp[jp].freq - f[c]))
                jp = i;
        T_CHECK_REL(pk[j].amp, a[c], 0.01);        /* coherent gain + Hann kernel corrected */
        T_CHECK_ABS(pk[j].freq, f[c], 0.02 * df);  /* a small fraction of a bin */
        T_CHECK_ABS(pp[jp].freq, f[c], 0.02 * df); /* log-parabolic: within 0.015 bin */
        T_CHECK_REL(pp[jp].amp, a[c], 0.04);       /* log-parabolic reads up to 3.8 % high */
        T_CHECK_EQ(pk[j].label, want[c]);
    }
    /* Sorted by decreasing amplitude; a cap keeps the largest. */
    T_CHECK_REL(pk[0].amp, 9.13, 0.01);
    T_CHECK_REL(pk[1].amp, 4.27, 0.01);
    core_peak top[2];
    size_t nt = 0;
    T_CHECK_EQ(core_spectrum_peaks(amp, nb, df, 0.1, CORE_PEAK_INTERP_HANN, 2, top, &nt, NULL),
               CORE_OK);
    T_CHECK_EQ(nt, 2);
    T_CHECK_REL(top[0].amp, pk[0].amp, 1e-15);
    T_CHECK_REL(top[1].amp, pk[1].amp, 1e-15);
out:
    free(x);
    free(amp);
    core_spectrum_ws_destroy(ws);
}

/* White noise of variance s^2: one-sided PSD level 2 s^2 / fs; sum psd df = variance. */
T_TEST(spectrum_white_noise_psd_level)
{
    const double fs = 1000.0, sigma = 0.0237;
    const size_t seg = 1024, n = 400000;
    double *x = malloc(n * sizeof *x);
    core_spectrum_ws *ws = core_spectrum_ws_create(seg, NULL);
    size_t nb = seg / 2 + 1;
    double *psd = malloc(nb * sizeof *psd);
    T_CHECK(x && ws && psd);
    if (!x || !ws || !psd)
        goto out;
    uint64_t s = 0x9e3779b97f4a7c15ULL;
    for (size_t i = 0; i < n; i++)
        x[i] = sigma * gauss(&s);
    T_CHECK_EQ(core_spectrum_welch(x, n, fs, seg / 2, CORE_SPECTRUM_DETREND_MEAN, ws, NULL, psd,
                                   NULL, NULL),
               CORE_OK);
    double level = 0.0, total = 0.0;
    for (size_t k = 2; k + 1 < nb; k++)
        level += psd[k];
    level /= (double)(nb - 3);
    for (size_t k = 0; k < nb; k++)
        total += psd[k] * fs / (double)seg;
    T_CHECK_REL(level, 2.0 * sigma * sigma / fs, 0.03);
    T_CHECK_REL(total, sigma * sigma, 0.03);
out:
    free(x);
    free(psd);
    core_spectrum_ws_destroy(ws);
}

/* One segment, no detrend: sum_k psd_k df = sum (x w)^2 / sum w^2 exactly (Parseval), and a
 * constant c reads amp[0] = c; a tone on a bin centre reads its amplitude exactly. */
T_TEST(spectrum_parseval_and_dc_exact)
{
    const size_t seg = 250; /* even, not a power of two */
    const double fs = 37.9;
    double x[250], psd[126], amp[126];
    uint64_t s = 12345;
    for (size_t i = 0; i < seg; i++)
        x[i] = gauss(&s) + 0.4;
    core_spectrum_ws *ws = core_spectrum_ws_create(seg, NULL);
    T_CHECK(ws != NULL);
    if (!ws)
        return;
    T_CHECK_EQ(
        core_spectrum_welch(x, seg, fs, 0, CORE_SPECTRUM_DETREND_NONE, ws, amp, psd, NULL, NULL),
        CORE_OK);
    double sw2 = 0.0, sxw2 = 0.0, tot = 0.0;
    for (size_t j = 0; j < seg; j++) {
        double w = 0.5 - 0.5 * cos(tpi * (double)j / (double)seg);
        sw2 += w * w;
        sxw2 += x[j] * w * x[j] * w;
    }
    for (size_t k = 0; k < seg / 2 + 1; k++)
        tot += psd[k] * fs / (double)seg;
    T_CHECK_REL(tot, sxw2 / sw2, 1e-12);
    for (size_t i = 0; i < seg; i++)
        x[i] = -2.713 + 1.37 * sin(tpi * 31.0 * (double)i / (double)seg + 0.3);
    T_CHECK_EQ(
        core_spectrum_welch(x, seg, fs, 0, CORE_SPECTRUM_DETREND_NONE, ws, amp, NULL, NULL, NULL),
        CORE_OK);
    T_CHECK_REL(amp[0], 2.713, 1e-12);
    T_CHECK_REL(amp[31], 1.37, 1e-12);
    core_spectrum_ws_destroy(ws);
}

T_TEST(spectrum_label_rules)
{
    core_peak_sources src;
    core_peak_sources_init(&src);
    T_CHECK_REL(src.rope_lo, 0.2, 0);
    T_CHECK_REL(src.rope_hi, 0.4, 0);
    src.omega = tpi * 83.3 / 60.0; /* Porjus, C: 1.3883 Hz */
    src.blades = 13;
    src.mains_freq = 50.0;
    src.tol = 0.02;
    double f1 = 83.3 / 60.0;
    core_peak p[7] = {{f1 + 0.013, 1, 0, 0},       {2.0 * f1 - 0.019, 1, 0, 0},
                      {13.0 * f1, 1, 0, 0},        {0.27 * f1, 1, 0, 0},
                      {0.5 * f1, 1, 0, 0},         {99.99, 1, 0, 0},
                      {50.013, 1, 0, CORE_PEAK_1X}};
    T_CHECK_EQ(core_spectrum_label_peaks(&src, p, 7, NULL), CORE_OK);
    T_CHECK_EQ(p[0].label, CORE_PEAK_1X);
    T_CHECK_EQ(p[1].label, CORE_PEAK_2X);
    T_CHECK_EQ(p[2].label, CORE_PEAK_BLADE_PASS);
    T_CHECK_EQ(p[3].label, CORE_PEAK_VORTEX_ROPE);
    T_CHECK_EQ(p[4].label, CORE_PEAK_UNKNOWN); /* 0.5x: outside the rope band */
    T_CHECK_EQ(p[5].label, CORE_PEAK_MAINS_2X);
    T_CHECK_EQ(p[6].label, CORE_PEAK_MAINS);
    src.mains_freq = 0.0; /* no mains given: no mains labels */
    T_CHECK_EQ(core_spectrum_label_peaks(&src, p + 5, 2, NULL), CORE_OK);
    T_CHECK_EQ(p[5].label, CORE_PEAK_UNKNOWN);
    core_err e;
    core_err_clear(&e);
    src.omega = 0.0;
    T_CHECK_EQ(core_spectrum_label_peaks(&src, p, 7, &e), CORE_E_INVALID);
    src.omega = 8.7;
    src.rope_lo = 0.5;
    src.rope_hi = 0.4;
    core_err_clear(&e);
    T_CHECK_EQ(core_spectrum_label_peaks(&src, p, 7, &e), CORE_E_INVALID);
}

T_TEST(spectrum_errors)
{
    core_err e;
    core_err_clear(&e);
    T_CHECK(core_spectrum_ws_create(7, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_spectrum_ws *ws = core_spectrum_ws_create(64, NULL);
    T_CHECK(ws != NULL);
    if (!ws)
        return;
    double x[200], amp[33];
    for (size_t i = 0; i < 200; i++)
        x[i] = cos(0.31 * (double)i);
    core_err_clear(&e);
    T_CHECK_EQ(
        core_spectrum_welch(x, 200, 0.0, 32, CORE_SPECTRUM_DETREND_MEAN, ws, amp, NULL, NULL, &e),
        CORE_E_INVALID); /* zero sample rate */
    core_err_clear(&e);
    T_CHECK_EQ(
        core_spectrum_welch(x, 200, 10.0, 64, CORE_SPECTRUM_DETREND_MEAN, ws, amp, NULL, NULL, &e),
        CORE_E_INVALID); /* overlap >= segment */
    core_err_clear(&e);
    T_CHECK_EQ(
        core_spectrum_welch(x, 63, 10.0, 32, CORE_SPECTRUM_DETREND_MEAN, ws, amp, NULL, NULL, &e),
        CORE_E_DIM); /* too short */
    core_err_clear(&e);
    T_CHECK_EQ(
        core_spectrum_welch(x, 200, 10.0, 32, (core_spectrum_detrend)7, ws, amp, NULL, NULL, &e),
        CORE_E_INVALID);
    x[150] = NAN;
    core_err_clear(&e);
    T_CHECK_EQ(
        core_spectrum_welch(x, 200, 10.0, 32, CORE_SPECTRUM_DETREND_MEAN, ws, amp, NULL, NULL, &e),
        CORE_E_NONFINITE);
    core_peak pk[4];
    size_t np = 9;
    double sp[5] = {1.0, 2.0, 3.0, 2.0, 1.0};
    core_err_clear(&e);
    T_CHECK_EQ(core_spectrum_peaks(sp, 2, 0.1, 0.0, CORE_PEAK_INTERP_HANN, 4, pk, &np, &e),
               CORE_E_DIM);
    T_CHECK_EQ(np, 0);
    core_err_clear(&e);
    T_CHECK_EQ(core_spectrum_peaks(sp, 5, 0.0, 0.0, CORE_PEAK_INTERP_HANN, 4, pk, &np, &e),
               CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK_EQ(core_spectrum_peaks(sp, 5, 0.1, 0.0, (core_peak_interp)5, 4, pk, &np, &e),
               CORE_E_INVALID);
    sp[3] = NAN;
    core_err_clear(&e);
    T_CHECK_EQ(core_spectrum_peaks(sp, 5, 0.1, 0.0, CORE_PEAK_INTERP_HANN, 4, pk, &np, &e),
               CORE_E_NONFINITE);
    core_spectrum_ws_destroy(ws);
}

T_TEST(spectrum_oom)
{
    int ok = 0;
    for (long n = 1; n < 20 && !ok; n++) {
        core_fault_arm(n);
        core_err e;
        core_err_clear(&e);
        core_spectrum_ws *ws = core_spectrum_ws_create(128, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK(ws == NULL);
            T_CHECK_EQ(e.code, CORE_E_NOMEM);
        } else {
            T_CHECK(ws != NULL);
            ok = 1;
        }
        core_spectrum_ws_destroy(ws);
    }
    T_CHECK(ok);
}

/* core/spectrum.c — Welch spectra with FFTW, peaks and their labels (see core/spectrum.h). */
#include "core/spectrum.h"

#include <complex.h> /* before fftw3.h: fftw_complex is then double complex */
#include <fftw3.h>
#include <math.h>
#include <stdint.h>

#include "core/const.h"
#include "core/mem.h"

struct core_spectrum_ws {
    size_t seg;        /* segment length */
    size_t n_bins;     /* seg / 2 + 1 */
    double s1, s2;     /* window sums: sum w, sum w^2 */
    double *win;       /* seg Hann weights */
    double *in;        /* seg windowed samples (planned array) */
    fftw_complex *out; /* n_bins transform (planned array) */
    double *pow;       /* n_bins accumulated |X_k|^2 */
    fftw_plan plan;
};

core_spectrum_ws *core_spectrum_ws_create(size_t seg_len, core_err *err)
{
    if (seg_len < 8 || seg_len > (size_t)INT32_MAX) {
        core_err_set(err, CORE_E_INVALID, __func__,
                     "segment length must be between 8 and 2^31-1 samples");
        return NULL;
    }
    core_spectrum_ws *ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto nomem;
    ws->seg = seg_len;
    ws->n_bins = seg_len / 2 + 1;
    ws->win = core_malloc(seg_len * sizeof *ws->win);
    ws->in = core_malloc(seg_len * sizeof *ws->in);
    ws->out = core_malloc(ws->n_bins * sizeof *ws->out);
    ws->pow = core_malloc(ws->n_bins * sizeof *ws->pow);
    if (!ws->win || !ws->in || !ws->out || !ws->pow)
        goto nomem;
    /* FFTW_ESTIMATE: no trial transforms, input untouched; the planner's global state is why
     * creation must be serialized by the caller. */
    ws->plan = fftw_plan_dft_r2c_1d((int)seg_len, ws->in, ws->out, FFTW_ESTIMATE);
    if (!ws->plan)
        goto nomem;
    ws->s1 = 0.0;
    ws->s2 = 0.0;
    for (size_t j = 0; j < seg_len; j++) {
        double w = 0.5 - 0.5 * cos(2.0 * CORE_PI * (double)j / (double)seg_len);
        ws->win[j] = w;
        ws->s1 += w;
        ws->s2 += w * w;
    }
    return ws;
nomem:
    core_spectrum_ws_destroy(ws);
    core_err_set(err, CORE_E_NOMEM, "core_spectrum_ws_create",
                 "out of memory for the spectrum workspace");
    return NULL;
}

void core_spectrum_ws_destroy(core_spectrum_ws *ws)
{
    if (!ws)
        return;
    if (ws->plan)
        fftw_destroy_plan(ws->plan);
    core_free(ws->win);
    core_free(ws->in);
    core_free(ws->out);
    core_free(ws->pow);
    core_free(ws);
}

size_t core_spectrum_n_bins(const core_spectrum_ws *ws)
{
    return ws->n_bins;
}

core_code core_spectrum_welch(const double *x,
                              size_t n,
                              double fs,
                              size_t overlap,
                              core_spectrum_detrend detrend,
                              core_spectrum_ws *ws,
                              double *amp,
                              double *psd,
                              size_t *n_segments,
                              core_err *err)
{
    if (!x || !ws)
        return core_err_set(err, CORE_E_INVALID, __func__, "record and workspace needed");
    if (!isfinite(fs) || !(fs > 0.0))
        return core_err_set(err, CORE_E_INVALID, __func__, "sample rate must be > 0");
    size_t seg = ws->seg;
    if (overlap >= seg)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "overlap %zu must be below the segment length %zu", overlap, seg);
    if (detrend != CORE_SPECTRUM_DETREND_MEAN && detrend != CORE_SPECTRUM_DETREND_NONE)
        return core_err_set(err, CORE_E_INVALID, __func__, "unknown detrend mode");
    if (n < seg)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "record of %zu samples is shorter than one segment (%zu)", n, seg);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return core_err_set(err, CORE_E_NONFINITE, __func__,
                                "sample %zu of the record is not finite", i);
    size_t step = seg - overlap;
    size_t n_seg = 1 + (n - seg) / step;
    for (size_t k = 0; k < ws->n_bins; k++)
        ws->pow[k] = 0.0;
    for (size_t s = 0; s < n_seg; s++) {
        const double *xs = x + s * step;
        double mean = 0.0;
        if (detrend == CORE_SPECTRUM_DETREND_MEAN) {
            for (size_t j = 0; j < seg; j++)
                mean += xs[j];
            mean /= (double)seg;
        }
        for (size_t j = 0; j < seg; j++)
            ws->in[j] = (xs[j] - mean) * ws->win[j];
        fftw_execute_dft_r2c(ws->plan, ws->in, ws->out);
        for (size_t k = 0; k < ws->n_bins; k++) {
            double re = creal(ws->out[k]), im = cimag(ws->out[k]);
            ws->pow[k] += re * re + im * im;
        }
    }
    for (size_t k = 0; k < ws->n_bins; k++) {
        double p = ws->pow[k] / (double)n_seg;
        /* One-sided: every bin but DC and (even seg) Nyquist has a mirror at -f. */
        int single = k == 0 || (seg % 2 == 0 && k == seg / 2);
        double side = single ? 1.0 : 2.0;
        if (amp)
            amp[k] = (single ? 1.0 : 2.0) * sqrt(p) / ws->s1;
        if (psd)
            psd[k] = side * p / (fs * ws->s2);
    }
    if (n_segments)
        *n_segments = n_seg;
    return CORE_OK;
}

/* Hann kernel magnitude at d bins from the tone, normalised to 1 at d = 0. */
static double hann_kernel(double d)
{
    if (fabs(d) < 1e-12)
        return 1.0;
    return fabs(sin(CORE_PI * d) / (CORE_PI * d) / (1.0 - d * d));
}

core_code core_spectrum_peaks(const double *spec,
                              size_t n_bins,
                              double df,
                              double min_level,
                              core_peak_interp interp,
                              size_t max_peaks,
                              core_peak *peaks,
                              size_t *n_peaks,
                              core_err *err)
{
    if (!spec || !n_peaks || (max_peaks > 0 && !peaks))
        return core_err_set(err, CORE_E_INVALID, __func__, "spectrum and output needed");
    *n_peaks = 0;
    if (!isfinite(df) || !(df > 0.0))
        return core_err_set(err, CORE_E_INVALID, __func__, "bin spacing must be > 0");
    if (interp != CORE_PEAK_INTERP_PARABOLIC && interp != CORE_PEAK_INTERP_HANN)
        return core_err_set(err, CORE_E_INVALID, __func__, "unknown peak interpolation");
    if (n_bins < 3)
        return core_err_set(err, CORE_E_DIM, __func__, "need at least 3 bins");
    for (size_t k = 0; k < n_bins; k++)
        if (!isfinite(spec[k]))
            return core_err_set(err, CORE_E_NONFINITE, __func__, "bin %zu is not finite", k);
    size_t cnt = 0;
    for (size_t k = 1; k + 1 < n_bins; k++) {
        double b = spec[k];
        if (!(b > spec[k - 1] && b >= spec[k + 1] && b >= min_level && b > 0.0))
            continue;
        core_peak pk = {(double)k * df, b, k, CORE_PEAK_UNKNOWN};
        if (interp == CORE_PEAK_INTERP_HANN) {
            int up = spec[k + 1] >= spec[k - 1];
            double r = (up ? spec[k + 1] : spec[k - 1]) / b;
            double d = (2.0 * r - 1.0) / (1.0 + r);
            /* r < 1/2 cannot come from a lone Hann tone (|delta| >= 0); keep the bin then. */
            d = d < 0.0 ? 0.0 : d;
            d = up ? d : -d;
            pk.freq = ((double)k + d) * df;
            pk.amp = b / hann_kernel(d);
        } else if (spec[k - 1] > 0.0 && spec[k + 1] > 0.0) {
            double la = log(spec[k - 1]), lb = log(b), lc = log(spec[k + 1]);
            double den = la - 2.0 * lb + lc;
            if (den < 0.0) {
                double d = 0.5 * (la - lc) / den;
                pk.freq = ((double)k + d) * df;
                pk.amp = exp(lb - 0.25 * (la - lc) * d);
            }
        }
        /* Keep the max_peaks largest, sorted by decreasing amplitude (insertion). */
        size_t pos = cnt;
        while (pos > 0 && peaks[pos - 1].amp < pk.amp)
            pos--;
        if (pos >= max_peaks)
            continue;
        size_t last = cnt < max_peaks ? cnt : max_peaks - 1;
        for (size_t j = last; j > pos; j--)
            peaks[j] = peaks[j - 1];
        peaks[pos] = pk;
        if (cnt < max_peaks)
            cnt++;
    }
    *n_peaks = cnt;
    return CORE_OK;
}

void core_peak_sources_init(core_peak_sources *src)
{
    src->omega = 0.0;
    src->blades = 0;
    src->mains_freq = 0.0;
    src->tol = 0.0;
    src->rope_lo = 0.2;
    src->rope_hi = 0.4;
}

core_code
core_spectrum_label_peaks(const core_peak_sources *src, core_peak *peaks, size_t n, core_err *err)
{
    if (!src || (n > 0 && !peaks))
        return core_err_set(err, CORE_E_INVALID, __func__, "sources and peaks needed");
    if (!isfinite(src->omega) || !(src->omega > 0.0) || !isfinite(src->tol) || !(src->tol > 0.0) ||
        src->blades < 0 || !isfinite(src->mains_freq) || src->mains_freq < 0.0 ||
        !isfinite(src->rope_lo) || !isfinite(src->rope_hi) ||
        !(src->rope_lo >= 0.0 && src->rope_lo < src->rope_hi))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "need running speed > 0, tolerance > 0, blades >= 0, mains >= 0 and "
                            "a rope band lo < hi");
    double f1 = src->omega / (2.0 * CORE_PI);
    struct {
        double f;
        core_peak_label label;
    } cand[5] = {{f1, CORE_PEAK_1X},
                 {2.0 * f1, CORE_PEAK_2X},
                 {src->blades > 0 ? (double)src->blades * f1 : -1.0, CORE_PEAK_BLADE_PASS},
                 {src->mains_freq > 0.0 ? src->mains_freq : -1.0, CORE_PEAK_MAINS},
                 {src->mains_freq > 0.0 ? 2.0 * src->mains_freq : -1.0, CORE_PEAK_MAINS_2X}};
    for (size_t i = 0; i < n; i++) {
        core_peak_label best = CORE_PEAK_UNKNOWN;
        double best_d = src->tol;
        for (size_t c = 0; c < sizeof cand / sizeof cand[0]; c++) {
            if (cand[c].f <= 0.0)
                continue;
            double d = fabs(peaks[i].freq - cand[c].f);
            if (d <= best_d) {
                best_d = d;
                best = cand[c].label;
            }
        }
        if (best == CORE_PEAK_UNKNOWN && peaks[i].freq >= src->rope_lo * f1 - src->tol &&
            peaks[i].freq <= src->rope_hi * f1 + src->tol)
            best = CORE_PEAK_VORTEX_ROPE;
        peaks[i].label = best;
    }
    return CORE_OK;
}

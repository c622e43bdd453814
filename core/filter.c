/* core/filter.c — Butterworth design by bilinear transform and zero-phase filtering (see
 * core/filter.h). Sections are normalised one by one (unit DC gain for the low-pass, unit
 * magnitude at the centre for the band-pass), so the cascade's gain is exact and no section
 * carries a huge or tiny factor. */
#include "core/filter.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/const.h"
#include "core/mem.h"

typedef struct section {
    double b0, b1, b2, a1, a2; /* H(z) = (b0 + b1/z + b2/z^2) / (1 + a1/z + a2/z^2) */
} section;

struct core_filter {
    size_t n_sec;
    double fs; /* sample rate of the design, 1/s */
    section *sec;
};

struct core_filter_ws {
    size_t cap;     /* doubles in ext */
    size_t max_sec; /* sections of the filter it was made for */
    double *ext;    /* padded record */
    double *zi;     /* 2 * max_sec steady-state states for a unit input */
};

static double complex bilinear(double complex s, double k)
{
    return (k + s) / (k - s);
}

static double complex section_eval(const section *q, double complex zinv)
{
    return (q->b0 + zinv * (q->b1 + zinv * q->b2)) / (1.0 + zinv * (q->a1 + zinv * q->a2));
}

/* Poles z1, z2 with real sum and product (a conjugate pair or two reals). */
static void set_poles(section *q, double complex z1, double complex z2)
{
    q->a1 = -creal(z1 + z2);
    q->a2 = creal(z1 * z2);
}

static void scale_b(section *q, double g)
{
    q->b0 *= g;
    q->b1 *= g;
    q->b2 *= g;
}

static core_filter *filter_alloc(size_t n_sec, double fs, core_err *err)
{
    core_filter *f = core_malloc(sizeof *f);
    if (!f) {
        core_err_set(err, CORE_E_NOMEM, "core_filter_create", "out of memory for the filter");
        return NULL;
    }
    f->n_sec = n_sec;
    f->fs = fs;
    f->sec = core_calloc(n_sec, sizeof *f->sec);
    if (!f->sec) {
        core_free(f);
        core_err_set(err, CORE_E_NOMEM, "core_filter_create", "out of memory for the filter");
        return NULL;
    }
    return f;
}

static int check_freq(double f, double fs)
{
    return isfinite(f) && f > 0.0 && f < 0.5 * fs;
}

core_filter *core_filter_lowpass_create(int order, double fc, double fs, core_err *err)
{
    if (!isfinite(fc) || !isfinite(fs)) {
        core_err_set(err, CORE_E_NONFINITE, "core_filter_lowpass_create",
                     "cutoff and sample rate must be finite");
        return NULL;
    }
    if (order < 1 || order > CORE_FILTER_MAX_ORDER || !(fs > 0.0) || !check_freq(fc, fs)) {
        core_err_set(err, CORE_E_INVALID, "core_filter_lowpass_create",
                     "need order 1..%d, sample rate > 0 and 0 < cutoff < half the sample rate",
                     CORE_FILTER_MAX_ORDER);
        return NULL;
    }
    size_t n = (size_t)order;
    core_filter *f = filter_alloc((n + 1) / 2, fs, err);
    if (!f)
        return NULL;
    double k = 2.0 * fs;
    double wc = k * tan(CORE_PI * fc / fs); /* prewarped so that the digital cutoff is exactly fc */
    for (size_t j = 0; j < n / 2; j++) {
        double complex p = wc * cexp(I * CORE_PI * (double)(2 * j + n + 1) / (double)(2 * n));
        double complex z = bilinear(p, k);
        section *q = &f->sec[j];
        q->b0 = 1.0;
        q->b1 = 2.0;
        q->b2 = 1.0;
        set_poles(q, z, conj(z));
    }
    if (n % 2) {
        section *q = &f->sec[n / 2];
        double z = creal(bilinear(-wc, k));
        q->b0 = 1.0;
        q->b1 = 1.0;
        q->b2 = 0.0;
        q->a1 = -z;
        q->a2 = 0.0;
    }
    for (size_t j = 0; j < f->n_sec; j++)
        scale_b(&f->sec[j], 1.0 / cabs(section_eval(&f->sec[j], 1.0)));
    return f;
}

core_filter *
core_filter_bandpass_create(int order, double f_lo, double f_hi, double fs, core_err *err)
{
    if (!isfinite(f_lo) || !isfinite(f_hi) || !isfinite(fs)) {
        core_err_set(err, CORE_E_NONFINITE, "core_filter_bandpass_create",
                     "band edges and sample rate must be finite");
        return NULL;
    }
    if (order < 1 || order > CORE_FILTER_MAX_ORDER || !(fs > 0.0) || !check_freq(f_lo, fs) ||
        !check_freq(f_hi, fs) || !(f_lo < f_hi)) {
        core_err_set(err, CORE_E_INVALID, "core_filter_bandpass_create",
                     "need order 1..%d, sample rate > 0 and 0 < low edge < high edge < half the "
                     "sample rate",
                     CORE_FILTER_MAX_ORDER);
        return NULL;
    }
    size_t n = (size_t)order;
    core_filter *f = filter_alloc(n, fs, err);
    if (!f)
        return NULL;
    double k = 2.0 * fs;
    double w1 = k * tan(CORE_PI * f_lo / fs), w2 = k * tan(CORE_PI * f_hi / fs);
    double w0sq = w1 * w2, bw = w2 - w1;
    size_t is = 0;
    /* Each upper-half-plane prototype pole q maps (s -> (s^2 + w0^2)/(bw s)) to two poles;
     * each pairs with its conjugate (from conj(q)) into one section. The real prototype pole of
     * an odd order gives one section whose two poles are conjugate or both real. */
    for (size_t j = 0; j < (n + 1) / 2; j++) {
        double complex qp = cexp(I * CORE_PI * (double)(2 * j + n + 1) / (double)(2 * n));
        double complex h = 0.5 * qp * bw;
        double complex r = csqrt(h * h - w0sq);
        double complex s1 = h + r, s2 = h - r;
        double complex z1 = bilinear(s1, k), z2 = bilinear(s2, k);
        if (n % 2 && j == n / 2) {
            set_poles(&f->sec[is++], z1, z2);
        } else {
            set_poles(&f->sec[is++], z1, conj(z1));
            set_poles(&f->sec[is++], z2, conj(z2));
        }
    }
    double w0d = 2.0 * atan(sqrt(w0sq) / k); /* digital centre, rad/sample */
    double complex zinv0 = cexp(-I * w0d);
    for (size_t j = 0; j < f->n_sec; j++) {
        section *q = &f->sec[j];
        q->b0 = 1.0;
        q->b1 = 0.0;
        q->b2 = -1.0;
        scale_b(q, 1.0 / cabs(section_eval(q, zinv0)));
    }
    return f;
}

void core_filter_destroy(core_filter *f)
{
    if (!f)
        return;
    core_free(f->sec);
    core_free(f);
}

double complex core_filter_response(const core_filter *f, double freq)
{
    double complex zinv = cexp(-I * 2.0 * CORE_PI * freq / f->fs);
    double complex h = 1.0;
    for (size_t j = 0; j < f->n_sec; j++)
        h *= section_eval(&f->sec[j], zinv);
    return h;
}

size_t core_filter_padlen(const core_filter *f)
{
    size_t b2z = 0, a2z = 0;
    for (size_t j = 0; j < f->n_sec; j++) {
        b2z += f->sec[j].b2 == 0.0;
        a2z += f->sec[j].a2 == 0.0;
    }
    return 3 * (2 * f->n_sec + 1 - (b2z < a2z ? b2z : a2z));
}

core_filter_ws *core_filter_ws_create(const core_filter *f, size_t n_max, core_err *err)
{
    if (!f || n_max == 0) {
        core_err_set(err, CORE_E_INVALID, "core_filter_ws_create",
                     "need a filter and a record length > 0");
        return NULL;
    }
    size_t pad = core_filter_padlen(f);
    if (n_max > (SIZE_MAX / sizeof(double)) - 2 * pad) {
        core_err_set(err, CORE_E_LIMIT, "core_filter_ws_create", "record too long");
        return NULL;
    }
    core_filter_ws *ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto nomem;
    ws->cap = n_max + 2 * pad;
    ws->max_sec = f->n_sec;
    ws->ext = core_malloc(ws->cap * sizeof *ws->ext);
    ws->zi = core_malloc(2 * f->n_sec * sizeof *ws->zi);
    if (!ws->ext || !ws->zi)
        goto nomem;
    return ws;
nomem:
    core_filter_ws_destroy(ws);
    core_err_set(err, CORE_E_NOMEM, "core_filter_ws_create", "out of memory for the workspace");
    return NULL;
}

void core_filter_ws_destroy(core_filter_ws *ws)
{
    if (!ws)
        return;
    core_free(ws->ext);
    core_free(ws->zi);
    core_free(ws);
}

/* Steady-state transposed-direct-form-II states of every section for a unit constant input
 * to the cascade (scipy.signal.sosfilt_zi). */
static void steady_state(const core_filter *f, double *zi)
{
    double level = 1.0;
    for (size_t j = 0; j < f->n_sec; j++) {
        const section *q = &f->sec[j];
        double g = (q->b0 + q->b1 + q->b2) / (1.0 + q->a1 + q->a2);
        double s2 = (q->b2 - q->a2 * g) * level;
        double s1 = (q->b1 - q->a1 * g) * level + s2;
        zi[2 * j] = s1;
        zi[2 * j + 1] = s2;
        level *= g;
    }
}

/* Cascade over x[0..n) in place, stepping by dir (+1 forward from x[0], -1 backward from
 * x[n-1]); states start at zi times the first sample met. */
static void run_cascade(const core_filter *f, const double *zi, double *x, size_t n, int dir)
{
    double x0 = dir > 0 ? x[0] : x[n - 1];
    for (size_t j = 0; j < f->n_sec; j++) {
        const section *q = &f->sec[j];
        double s1 = zi[2 * j] * x0, s2 = zi[2 * j + 1] * x0;
        for (size_t i = 0; i < n; i++) {
            double *p = dir > 0 ? &x[i] : &x[n - 1 - i];
            double in = *p;
            double out = q->b0 * in + s1;
            s1 = q->b1 * in - q->a1 * out + s2;
            s2 = q->b2 * in - q->a2 * out;
            *p = out;
        }
    }
}

core_code core_filter_filtfilt(
    const core_filter *f, const double *x, size_t n, double *y, core_filter_ws *ws, core_err *err)
{
    if (!f || !x || !y || !ws)
        return core_err_set(err, CORE_E_INVALID, __func__, "filter, record and workspace needed");
    size_t pad = core_filter_padlen(f);
    if (n <= pad)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "record of %zu samples is too short for the filter (needs more than "
                            "%zu)",
                            n, pad);
    if (n + 2 * pad > ws->cap || f->n_sec > ws->max_sec)
        return core_err_set(err, CORE_E_DIM, __func__, "record longer than the workspace");
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return core_err_set(err, CORE_E_NONFINITE, __func__,
                                "sample %zu of the record is not finite", i);
    double *e = ws->ext;
    /* Odd reflection about the end samples keeps value and slope continuous at the edges. */
    for (size_t i = 0; i < pad; i++) {
        e[i] = 2.0 * x[0] - x[pad - i];
        e[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
    }
    memmove(e + pad, x, n * sizeof *x);
    size_t m = n + 2 * pad;
    steady_state(f, ws->zi);
    run_cascade(f, ws->zi, e, m, +1);
    run_cascade(f, ws->zi, e, m, -1);
    memmove(y, e + pad, n * sizeof *y);
    return CORE_OK;
}

/* api/plot/axis.c — the axis arithmetic of the SVG writer (api/plot/svg.h): nice ranges and
 * ticks, log decades, tick labels, SI prefixes, damping axes. No drawing. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/plot/svg.h"

/* ---- axes ----------------------------------------------------------------------------- */

double api_nice_num(double x, int round)
{
    if (!(x > 0) || !isfinite(x))
        return 0;
    double e = floor(log10(x));
    double p = pow(10, e);
    double f = x / p;
    double nf;
    if (round)
        nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    else
        nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
    return nf * p;
}

void api_axis_nice(api_axis *a, double lo, double hi, int n_ticks)
{
    if (!isfinite(lo) || !isfinite(hi) || !isfinite(hi - lo)) {
        lo = 0;
        hi = 1;
    }
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    double mag = fmax(fabs(lo), fabs(hi));
    if (hi - lo <= 1e-12 * mag || hi == lo) {
        if (mag == 0) {
            lo = 0;
            hi = 1;
        } else {
            lo -= 0.1 * mag;
            hi += 0.1 * mag;
        }
    }
    if (n_ticks < 2)
        n_ticks = 2;
    double range = api_nice_num(hi - lo, 0);
    double d = api_nice_num(range / (n_ticks - 1), 1);
    /* Heckbert's step can leave much of the axis empty ([5, 250] -> [0, 300] by 100); the
     * next smaller 1-2-5 step is taken when it covers the data more tightly with at most
     * two more ticks than asked for. The 1e-9 slack keeps a bound that is a multiple of the
     * step up to rounding (500 / 100 = 5.000000001) from growing an extra empty step. */
    double m = d / pow(10, floor(log10(d) + 1e-9));
    double d2 = m < 1.5 ? d / 2 : m < 3 ? d / 2 : d * 2 / 5;
    double lo1 = floor(lo / d + 1e-9) * d, hi1 = ceil(hi / d - 1e-9) * d;
    double lo2 = floor(lo / d2 + 1e-9) * d2, hi2 = ceil(hi / d2 - 1e-9) * d2;
    double n2 = round((hi2 - lo2) / d2) + 1;
    if (n2 <= n_ticks + 2 && hi2 - lo2 < (hi1 - lo1) * (1 - 1e-9)) {
        d = d2;
        lo1 = lo2;
        hi1 = hi2;
    }
    a->lo = lo1;
    a->hi = hi1;
    if (a->hi <= a->lo)
        a->hi = a->lo + d;
    a->step = d;
    a->log = 0;
    a->reversed = 0;
}

void api_axis_log(api_axis *a, double lo, double hi)
{
    if (!(lo > 0) || !(hi > 0) || !isfinite(lo) || !isfinite(hi)) {
        lo = 1;
        hi = 10;
    }
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    double elo = floor(log10(lo) + 1e-9);
    double ehi = ceil(log10(hi) - 1e-9);
    if (ehi <= elo)
        ehi = elo + 1;
    double ndec = ehi - elo;
    a->lo = pow(10, elo);
    a->hi = pow(10, ehi);
    a->step = ceil(ndec / 8);
    a->log = 1;
    a->reversed = 0;
}

size_t api_axis_ticks(const api_axis *a, double *ticks, size_t max)
{
    size_t n = 0;
    if (a->log) {
        double elo = round(log10(a->lo)), ehi = round(log10(a->hi));
        double st = a->step >= 1 ? a->step : 1;
        for (double e = elo; e <= ehi + 1e-9 && n < max; e += st)
            ticks[n++] = pow(10, e);
        return n;
    }
    if (!(a->step > 0))
        return 0;
    double k0 = ceil(a->lo / a->step - 1e-9);
    double k1 = floor(a->hi / a->step + 1e-9);
    for (double k = k0; k <= k1 && n < max; k++) {
        double t = k * a->step;
        if (fabs(t) < 1e-9 * a->step)
            t = 0;
        ticks[n++] = t;
    }
    return n;
}

void api_axis_label(const api_axis *a, double v, char *out, size_t n)
{
    if (v == 0)
        v = 0; /* no "-0" */
    if (a->log || !(a->step > 0)) {
        snprintf(out, n, "%g", v);
        return;
    }
    double mag = fmax(fabs(a->lo), fabs(a->hi));
    double lstep = floor(log10(a->step) + 1e-9);
    if (mag >= 1e6 || a->step < 1e-4) {
        int sig = (int)(floor(log10(mag) + 1e-9) - lstep) + 1;
        if (sig < 1)
            sig = 1;
        if (sig > 17)
            sig = 17;
        snprintf(out, n, "%.*g", sig, v);
        return;
    }
    int nfrac = lstep < 0 ? (int)-lstep : 0;
    snprintf(out, n, "%.*f", nfrac, v);
}

void api_si_prefix(double maxabs, double *factor, const char **prefix)
{
    static const struct {
        double f;
        const char *p;
    } tab[] = {{1e-9, "G"}, {1e-6, "M"},       {1e-3, "k"}, {1, ""},
               {1e3, "m"},  {1e6, "\xC2\xB5"}, {1e9, "n"}};
    *factor = 1;
    *prefix = "";
    if (!(maxabs > 0) || !isfinite(maxabs))
        return;
    /* The largest prefix with which maxabs reads at least 1. */
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
        if (maxabs * tab[i].f >= 1 - 1e-12) {
            *factor = tab[i].f;
            *prefix = tab[i].p;
            return;
        }
    }
    *factor = tab[sizeof tab / sizeof tab[0] - 1].f;
    *prefix = tab[sizeof tab / sizeof tab[0] - 1].p;
}

void api_axis_damping(api_axis *a, double lo, double hi)
{
    const double roundoff = 1e-9, min_span = 0.01;
    lo = lo > -roundoff ? 0 : lo;
    hi = hi < roundoff ? 0 : hi;
    if (hi - lo < min_span) {
        if (lo < 0 && hi <= 0)
            lo = hi - min_span;
        else
            hi = lo + min_span;
    }
    double pad = 0.05 * (hi - lo);
    api_axis_nice(a, lo < 0 ? lo - pad : 0, hi + pad, 7);
}

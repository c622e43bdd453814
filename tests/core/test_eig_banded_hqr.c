/* tests/core/test_eig_banded_hqr.c — the banded solver's projection kernels (core/eig_banded.c,
 * core/eig_int.h): the Hessenberg eigenvalues of core_eigb_hqr against the closed form of a
 * tridiagonal Toeplitz matrix and against LAPACK's dhseqr on a pseudo-random Hessenberg
 * matrix, and the inverse-iteration vectors of core_eigb_invit by their residual. */
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/eig_int.h"
#include "tests/t.h"

#define HQ_N  52 /* the size of a sweep's projection (12 modes) */
#define HQ_PI 3.14159265358979323846

/* Tridiagonal Toeplitz: a on the diagonal, b above, c below (column-major, n x n). */
static void hq_toeplitz(double *h, size_t n, double a, double b, double c)
{
    memset(h, 0, n * n * sizeof *h);
    for (size_t i = 0; i < n; i++) {
        h[i + i * n] = a;
        if (i + 1 < n) {
            h[i + (i + 1) * n] = b;
            h[i + 1 + i * n] = c;
        }
    }
}

/* The largest distance from a computed eigenvalue (wr, wi) to the nearest of want[]. */
static double
hq_match(size_t n, const double *wr, const double *wi, const double *want_r, const double *want_i)
{
    double worst = 0;
    for (size_t j = 0; j < n; j++) {
        double best = INFINITY;
        for (size_t k = 0; k < n; k++) {
            double d = hypot(wr[j] - want_r[k], wi[j] - want_i[k]);
            if (d < best)
                best = d;
        }
        if (best > worst)
            worst = best;
    }
    return worst;
}

/* Every eigenvalue of a tridiagonal Toeplitz matrix is a + 2 sqrt(b c) cos(k pi / (n + 1)),
 * k = 1 .. n: real for b = c (symmetric), complex pairs a +- 2 i cos(.) for b = -c (normal, so
 * both are perfectly conditioned). Complex pairs must come as (wr, +wi), (wr, -wi). */
T_TEST(eig_banded_hqr_toeplitz_closed_form)
{
    static double h[HQ_N * HQ_N];
    double wr[HQ_N], wi[HQ_N], er[HQ_N], ei[HQ_N];
    for (int kind = 0; kind < 2; kind++) {
        double a = 0.3, b = 1, c = kind == 0 ? 1 : -1;
        hq_toeplitz(h, HQ_N, a, b, c);
        for (size_t k = 0; k < HQ_N; k++) {
            double t = 2 * cos((double)(k + 1) * HQ_PI / (HQ_N + 1));
            er[k] = kind == 0 ? a + t : a;
            ei[k] = kind == 0 ? 0 : t;
        }
        T_CHECK_EQ(core_eigb_hqr(HQ_N, h, HQ_N, wr, wi), 0);
        T_CHECK(hq_match(HQ_N, wr, wi, er, ei) <= 1e-13);
        size_t pairs = 0;
        for (size_t j = 0; j < HQ_N; j++)
            if (wi[j] > 0) {
                T_CHECK(j + 1 < HQ_N && wr[j + 1] == wr[j] && wi[j + 1] == -wi[j]);
                pairs++;
            }
        T_CHECK_EQ(pairs, kind == 0 ? 0 : HQ_N / 2);
    }
}

/* A pseudo-random upper Hessenberg matrix (its spectrum has real roots and complex pairs):
 * the same eigenvalues as dhseqr to 1e-12 |H|, and for each of them an inverse-iteration
 * vector with |(H - theta I) y| <= 1e-12 |H| |y|. */
T_TEST(eig_banded_hqr_random_against_dhseqr)
{
    static double h[HQ_N * HQ_N], a[HQ_N * HQ_N], ar[HQ_N * HQ_N], ai[HQ_N * HQ_N];
    double wr[HQ_N], wi[HQ_N], lr[HQ_N], li[HQ_N], yr[HQ_N], yi[HQ_N], work[HQ_N];
    uint64_t s = 88172645463325252ULL;
    memset(h, 0, sizeof h);
    double hn = 0;
    for (size_t j = 0; j < HQ_N; j++) {
        double col = 0;
        for (size_t i = 0; i <= j + 1 && i < HQ_N; i++) {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            h[i + j * HQ_N] = (double)(s >> 11) / 9007199254740992.0 - 0.5;
            col += fabs(h[i + j * HQ_N]);
        }
        hn = col > hn ? col : hn;
    }
    memcpy(a, h, sizeof a);
    T_CHECK_EQ(core_eigb_hqr(HQ_N, a, HQ_N, wr, wi), 0);
    memcpy(a, h, sizeof a);
    T_CHECK_EQ(LAPACKE_dhseqr_work(LAPACK_COL_MAJOR, 'E', 'N', HQ_N, 1, HQ_N, a, HQ_N, lr, li, NULL,
                                   1, work, HQ_N),
               0);
    T_CHECK(hq_match(HQ_N, wr, wi, lr, li) <= 1e-12 * hn);
    T_CHECK(hq_match(HQ_N, lr, li, wr, wi) <= 1e-12 * hn);
    size_t n_complex = 0;
    for (size_t j = 0; j < HQ_N; j++) {
        n_complex += wi[j] != 0;
        T_CHECK_EQ(core_eigb_invit(HQ_N, h, HQ_N, wr[j], wi[j], 2.2e-16 * hn, ar, ai, yr, yi), 0);
        double r2 = 0, y2 = 0;
        for (size_t i = 0; i < HQ_N; i++) {
            double sr = -(wr[j] * yr[i] - wi[j] * yi[i]), si = -(wr[j] * yi[i] + wi[j] * yr[i]);
            for (size_t k = i > 0 ? i - 1 : 0; k < HQ_N; k++) {
                sr += h[i + k * HQ_N] * yr[k];
                si += h[i + k * HQ_N] * yi[k];
            }
            r2 += sr * sr + si * si;
            y2 += yr[i] * yr[i] + yi[i] * yi[i];
        }
        T_CHECK(sqrt(r2) <= 1e-12 * hn * sqrt(y2));
    }
    T_CHECK(n_complex >= 2); /* the case of complex pairs is exercised */
    T_CHECK(n_complex < HQ_N);
}

/* tests/core/test_eig_banded_lu.c — the banded solver's written-out real band LU
 * (core_eigb_band_lu, core/eig_banded.c) against LAPACK's dgbtrf on the same matrices: the
 * same pivots, the same info at a zero pivot, factors equal to rounding, and the factors
 * solving A x = b through dgbtrs. Matrices: diagonally dominant (no row swaps, like a
 * stiffness matrix), general (a row swap at most columns), and ones with zero tails in their
 * columns (the elimination stops at a column's last multiplier, which must not change a
 * factor). */
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/eig_int.h"
#include "tests/t.h"

#define LU_N  300
#define LU_KD 7

static double lu_rand(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) / 9007199254740992.0 - 0.5;
}

/* A band matrix in dgbtrf's layout (ldab = 3 kd + 1, the first kd rows zero): kind 0
 * diagonally dominant, 1 general, 2 general with every third column's lowest 3 band entries
 * and every fifth column's highest 2 zero. */
static void lu_matrix(double *ab, size_t n, size_t kd, int kind, uint64_t seed)
{
    size_t ldab = 3 * kd + 1;
    memset(ab, 0, ldab * n * sizeof *ab);
    for (size_t j = 0; j < n; j++)
        for (size_t i = j > kd ? j - kd : 0; i < n && i <= j + kd; i++) {
            double v = lu_rand(&seed);
            if (kind == 0 && i == j)
                v += 4 * (double)kd;
            if (kind == 2 && ((j % 3 == 0 && i + 3 > j + kd) || (j % 5 == 0 && i + kd < j + 2)))
                v = 0;
            ab[2 * kd + i - j + j * ldab] = v;
        }
}

/* The largest |difference| between the two factors, relative to the largest |entry|. */
static double lu_diff(const double *a, const double *b, size_t count)
{
    double d = 0, big = 0;
    for (size_t i = 0; i < count; i++) {
        d = fabs(a[i] - b[i]) > d ? fabs(a[i] - b[i]) : d;
        big = fabs(b[i]) > big ? fabs(b[i]) : big;
    }
    return big > 0 ? d / big : d;
}

T_TEST(eig_banded_lu_matches_dgbtrf)
{
    size_t n = LU_N, kd = LU_KD, ldab = 3 * kd + 1;
    double *a = malloc(ldab * n * sizeof *a), *b = malloc(ldab * n * sizeof *b);
    double *x = malloc(n * sizeof *x), *r = malloc(n * sizeof *r), *a0 = NULL;
    lapack_int *pa = malloc(n * sizeof *pa), *pb = malloc(n * sizeof *pb);
    a0 = malloc(ldab * n * sizeof *a0);
    T_CHECK(a && b && x && r && pa && pb && a0);
    if (!(a && b && x && r && pa && pb && a0))
        goto out;
    for (int kind = 0; kind < 3; kind++) {
        lu_matrix(a0, n, kd, kind, 0x9E3779B97F4A7C15ULL + (uint64_t)kind);
        memcpy(a, a0, ldab * n * sizeof *a);
        memcpy(b, a0, ldab * n * sizeof *b);
        lapack_int ia = core_eigb_band_lu(n, kd, a, ldab, pa);
        lapack_int ib =
            LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, (lapack_int)kd,
                                (lapack_int)kd, b, (lapack_int)ldab, pb);
        T_CHECK_EQ(ia, 0);
        T_CHECK_EQ(ib, 0);
        size_t same = 0, swaps = 0;
        for (size_t j = 0; j < n; j++) {
            same += pa[j] == pb[j];
            swaps += pa[j] != (lapack_int)(j + 1);
        }
        T_CHECK_EQ(same, n);
        /* kind 0 needs no row swap; the general ones swap at most columns */
        T_CHECK(kind == 0 ? swaps == 0 : swaps > n / 2);
        T_CHECK(lu_diff(a, b, ldab * n) <= 1e-13);
        /* the factors solve A x = b: x = 1 .. n back from b = A x */
        for (size_t i = 0; i < n; i++)
            r[i] = 0;
        for (size_t j = 0; j < n; j++)
            for (size_t i = j > kd ? j - kd : 0; i < n && i <= j + kd; i++)
                r[i] += a0[2 * kd + i - j + j * ldab] * (double)(j + 1);
        memcpy(x, r, n * sizeof *x);
        T_CHECK_EQ(LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)kd,
                                       (lapack_int)kd, 1, a, (lapack_int)ldab, pa, x,
                                       (lapack_int)n),
                   0);
        double err = 0;
        for (size_t i = 0; i < n; i++)
            err = fabs(x[i] - (double)(i + 1)) > err ? fabs(x[i] - (double)(i + 1)) : err;
        T_CHECK(err <= 1e-9 * (double)n);
    }
    /* a zero column (no elimination step reaches it: every pivot row is zero there), so the
     * pivot of column 40 is zero: info 41 from both, as dgbtrf's first zero pivot */
    lu_matrix(a0, n, kd, 1, 7);
    for (size_t i = 0; i < ldab; i++)
        a0[i + 40 * ldab] = 0;
    memcpy(a, a0, ldab * n * sizeof *a);
    memcpy(b, a0, ldab * n * sizeof *b);
    lapack_int ia = core_eigb_band_lu(n, kd, a, ldab, pa);
    lapack_int ib = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n,
                                        (lapack_int)kd, (lapack_int)kd, b, (lapack_int)ldab, pb);
    T_CHECK_EQ(ib, 41);
    T_CHECK_EQ(ia, ib);
out:
    free(a0);
    free(pb);
    free(pa);
    free(r);
    free(x);
    free(b);
    free(a);
}

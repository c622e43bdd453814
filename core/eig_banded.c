/* core/eig_banded.c — the lowest roots of det(lambda^2 M + lambda D + K) = 0, D = C + omega G,
 * for meshes too large for the dense 2n x 2n eigen-solve (issue 12; MODEL §3).
 *
 * Shift-invert on the first-order pencil A s = lambda B s, A = [[0, I], [-K, -D]],
 * B = [[I, 0], [0, M]] (core/eig.c's pencil): OP = (A - sigma B)^-1 B has the eigenvalues
 * theta = 1 / (lambda - sigma), so the roots nearest the real shift sigma are OP's largest, and
 * the infinite roots of a singular M (massless DOFs) go to theta = 0, out of the way. OP is
 * applied without forming it: for s = OP y, y = [y1; y2],
 *   P(sigma) s1 = -(M y2 + (D + sigma M) y1),   s2 = y1 + sigma s1,
 * with P(sigma) = sigma^2 M + sigma D + K factored once per speed by a real band LU (dgbtf2's
 * algorithm written out, core_eigb_band_lu, O(n kd^2); so are the solves with its factors,
 * lu_solve) and M, D, K kept in band storage (core_model_assemble_band): every step is O(n kd),
 * memory O(n (kd + basis)).
 *
 * The Krylov solver is a block Krylov–Schur iteration (Stewart, SIAM J. Matrix Anal. Appl. 23
 * (2001) 601; block size 2 so that the double roots of an isotropic rotor at rest, one per
 * plane, are both found: a single-vector Krylov space holds one vector of a multiple
 * eigenvalue; block size 1 first, 2 after a count shows a missed root). OP is real, so the
 * whole iteration runs in real arithmetic: the restart keeps a real Schur form (dgees,
 * dtrsen), the Ritz pairs come from dtrevc. The first run without a restart, where the
 * projection is upper Hessenberg, takes a shortcut: its eigenvalues by a written-out hqr,
 * the wanted vectors by inverse iteration (ritz_hessenberg). ARPACK-NG (the library scipy
 * and ROSS use) is not used: its Fortran SAVE variables make dnaupd/znaupd non-reentrant
 * (opencollab/arpack-ng issue 162; scipy wraps it in a process-wide lock, scipy PR 5848),
 * while core runs Campbell ranges concurrently and may hold no global lock (STYLE T1); with
 * the same operator it takes ~2.6x the CPU time per speed (98 operator applications instead
 * of 52, bench/bench_eig.c). The other small dense kernels are LAPACK's, the large ones BLAS
 * dgemv/dgemm.
 *
 * Completeness: the converged roots are the ones nearest sigma; the count of roots inside the
 * circle |lambda - sigma| = R (R in a gap of the converged moduli) is checked independently by
 * the argument principle on det P(lambda) = +-prod of a band LU's pivots (zband_lu_arg; real
 * coefficients: the upper half circle gives half the winding), so a root the Krylov space missed
 * shows as a count mismatch and is searched again (a block of 2, a larger basis) instead of leaving
 * a silent gap. The determinant is divided by every found root and by the other Ritz values
 * outside the circle (approximations of the roots beyond; a factor without a zero inside leaves
 * the winding number as it is), which flattens its phase so that 5 samples typically suffice.
 * Only the roots that can end up inside the circle are converged to 1e-13 (the 2 want nearest
 * sigma); the few beyond them only show the gap the circle is placed in (LOOSE_TOL).
 *
 * No warm start across speeds: each solve starts from the same pseudo-random vector, so its
 * result depends on (model, speed, modes) only and a Campbell sweep is bit-identical however
 * it is split into ranges (core/campbell.h). Starting from the previous speed's Ritz vectors
 * was measured to save 6 % at 2048 elements and nothing at 128 (the first Krylov expansion
 * dominates either way), not worth results that depend on the worker count. Where the time goes
 * and what each change saved: docs/eigen_banded.md. */
#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/const.h"
#include "core/eig_int.h"
#include "core/mem.h"

/* Fortran BLAS (every libblas provides these; LAPACKE has no BLAS entry points). */
extern void dgemv_(const char *trans,
                   const int *m,
                   const int *n,
                   const double *alpha,
                   const double *a,
                   const int *lda,
                   const double *x,
                   const int *incx,
                   const double *beta,
                   double *y,
                   const int *incy);
extern void dgemm_(const char *ta,
                   const char *tb,
                   const int *m,
                   const int *n,
                   const int *k,
                   const double *alpha,
                   const double *a,
                   const int *lda,
                   const double *b,
                   const int *ldb,
                   const double *beta,
                   double *c,
                   const int *ldc);

#define BLOCK 2 /* Krylov block size (file comment) */
/* Ritz residual (relative to |theta|) of the converged roots beyond the tight ones
 * (krylov_schur): enough to place a circle in a 1e-3 relative gap of the moduli. */
#define LOOSE_TOL 1e-8
/* Roots sought beyond the 2 want of the wanted modes: the ones that show the gap the count's
 * circle lies in (core_eigb_roots). */
#define NEV_EXTRA 4

struct core_eigb_ws {
    size_t n, kd, ld, ldlu, N; /* N = 2 n: the first-order state */
    size_t *pos;               /* DOF -> band row */
    double *M, *C, *G, *K, *D; /* band storage, ld x n */
    double *lu;                /* dgbtrf factors of P(sigma), ldlu x n */
    lapack_int *ipiv;
    double *udinv; /* 1 / U_jj of the dgbtrf factors (lu_solve multiplies: no division chain) */
    /* Where the bands' columns are nonzero (band_profile, factor_real): column j of M, D and K
     * has its nonzeros in rows mv_lo[j] .. mv_hi[j] - 1, L's column j its last nonzero multiplier
     * at row j + l_len[j], U's column j its first nonzero above the diagonal at row u_lo[j]. The
     * band is as wide as the widest column (bearing and support couplings); a shaft element's
     * column has ~11 of the 15 rows of kd = 7, and with the few row swaps of a stiffness
     * matrix U's columns reach ~5 of their 14 rows above the diagonal (bench/bench_eig.c's
     * 45 MW unit): the passes over the zeros were ~half the operator's work. Skipping exact
     * zeros leaves every result the same bits. */
    size_t *mv_lo, *mv_hi, *l_len, *u_lo;
    double *zlu; /* 2 ldlu n: P(lambda) on the counting circle, its real parts, then its
                    imaginary parts (split, so that the elimination's loops vectorize),
                    eliminated in place (arg_det) */
    double sigma;
    double nM, nD, nK; /* Frobenius norms (residuals) */
    /* Krylov basis and projected matrices, for up to mcap expanded vectors */
    size_t mcap;
    double *V, *W; /* N x (mcap + BLOCK), scratch N x (mcap + BLOCK) */
    double *H;     /* (mcap + BLOCK) x mcap, ld mcap + BLOCK */
    double *S, *Q; /* mcap x mcap */
    double *wr, *wi, *Y, *h, *dwork;
    lapack_int *iwork, *sel;
    size_t ldwork, liwork;
    uint64_t rng;
    /* results: roots and displacement vectors (original DOF order) */
    size_t cap, n_roots;
    size_t n_tight; /* the first n_tight of lam by |lambda - sigma| are converged to the tight
                       tolerance, the others to LOOSE_TOL (krylov_schur) */
    double complex *lam;
    double complex *vec; /* cap x n */
    double *res;
    /* the other Ritz values of the last run (not converged, or not wanted): approximations of
     * the roots beyond the converged ones, divided out of the count where they lie outside its
     * circle (count_roots) */
    size_t n_far, n_div;
    double complex *far; /* mcap */
    double radius;
    int exhausted; /* the last Krylov-Schur run met theta ~ 0: every finite root is in */
    size_t blk;    /* block size of the current run: 1, or BLOCK after a count found a root
                      the single-vector space missed (a double root at rest) */
};

static double urand(uint64_t *s)
{
    /* xorshift64*: a deterministic start per solve (the same input gives the same output) */
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) / 9007199254740992.0 - 0.5;
}

void core_eigb_ws_destroy(core_eigb_ws *ws)
{
    if (!ws)
        return;
    core_free(ws->far);
    core_free(ws->res);
    core_free(ws->vec);
    core_free(ws->lam);
    core_free(ws->sel);
    core_free(ws->iwork);
    core_free(ws->dwork);
    core_free(ws->h);
    core_free(ws->Y);
    core_free(ws->wi);
    core_free(ws->wr);
    core_free(ws->Q);
    core_free(ws->S);
    core_free(ws->H);
    core_free(ws->W);
    core_free(ws->V);
    core_free(ws->zlu);
    core_free(ws->udinv);
    core_free(ws->mv_lo);
    core_free(ws->ipiv);
    core_free(ws->lu);
    core_free(ws->D);
    core_free(ws->K);
    core_free(ws->G);
    core_free(ws->C);
    core_free(ws->M);
    core_free(ws->pos);
    core_free(ws);
}

/* (Re)allocate the Krylov arrays for mcap expanded vectors and cap roots. */
static int ks_alloc(core_eigb_ws *ws, size_t mcap)
{
    size_t N = ws->N, mb = mcap + BLOCK;
    core_free(ws->V);
    core_free(ws->W);
    core_free(ws->H);
    core_free(ws->S);
    core_free(ws->Q);
    core_free(ws->wr);
    core_free(ws->wi);
    core_free(ws->Y);
    core_free(ws->h);
    core_free(ws->dwork);
    core_free(ws->iwork);
    core_free(ws->sel);
    core_free(ws->lam);
    core_free(ws->vec);
    core_free(ws->res);
    core_free(ws->far);
    ws->mcap = mcap;
    ws->cap = mcap;
    ws->ldwork = 8 * mb + mb * mb;
    ws->liwork = mb * mb + 8;
    ws->V = core_malloc(N * mb * sizeof *ws->V);
    ws->W = core_malloc(N * mb * sizeof *ws->W);
    ws->H = core_calloc(mb * mcap, sizeof *ws->H);
    ws->S = core_malloc(mcap * mcap * sizeof *ws->S);
    ws->Q = core_malloc(mcap * mcap * sizeof *ws->Q);
    ws->wr = core_malloc(mcap * sizeof *ws->wr);
    ws->wi = core_malloc(mcap * sizeof *ws->wi);
    ws->Y = core_malloc(mcap * mcap * sizeof *ws->Y);
    ws->h = core_malloc(mb * sizeof *ws->h);
    ws->dwork = core_malloc(ws->ldwork * sizeof *ws->dwork);
    ws->iwork = core_malloc(ws->liwork * sizeof *ws->iwork);
    ws->sel = core_malloc(mcap * sizeof *ws->sel);
    ws->lam = core_malloc(mcap * sizeof *ws->lam);
    ws->vec = core_malloc(mcap * ws->n * sizeof *ws->vec);
    ws->res = core_malloc(mcap * sizeof *ws->res);
    ws->far = core_malloc(mcap * sizeof *ws->far);
    return ws->V && ws->W && ws->H && ws->S && ws->Q && ws->wr && ws->wi && ws->Y && ws->h &&
           ws->dwork && ws->iwork && ws->sel && ws->lam && ws->vec && ws->res && ws->far;
}

core_eigb_ws *core_eigb_ws_create(const core_model *model, core_err *err)
{
    size_t n = core_model_n_dof(model), kd = core_model_band_kd(model);
    if (n == 0 || n > INT_MAX / 4 / (3 * kd + 1)) {
        core_err_set(err, CORE_E_LIMIT, "core_eigb_ws_create",
                     "%zu DOFs are too many for the banded eigen-solver", n);
        return NULL;
    }
    core_eigb_ws *ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto nomem;
    ws->n = n;
    ws->kd = kd;
    ws->ld = 2 * kd + 1;
    ws->ldlu = 3 * kd + 1;
    ws->N = 2 * n;
    size_t band = ws->ld * n;
    ws->pos = core_malloc(n * sizeof *ws->pos);
    ws->M = core_malloc(band * sizeof *ws->M);
    ws->C = core_malloc(band * sizeof *ws->C);
    ws->G = core_malloc(band * sizeof *ws->G);
    ws->K = core_malloc(band * sizeof *ws->K);
    ws->D = core_malloc(band * sizeof *ws->D);
    ws->lu = core_malloc(ws->ldlu * n * sizeof *ws->lu);
    ws->zlu = core_malloc(2 * ws->ldlu * n * sizeof *ws->zlu);
    ws->ipiv = core_malloc(n * sizeof *ws->ipiv);
    ws->udinv = core_malloc(n * sizeof *ws->udinv);
    ws->mv_lo = core_malloc(4 * n * sizeof *ws->mv_lo);
    if (!ws->pos || !ws->M || !ws->C || !ws->G || !ws->K || !ws->D || !ws->lu || !ws->zlu ||
        !ws->ipiv || !ws->udinv || !ws->mv_lo)
        goto nomem;
    ws->mv_hi = ws->mv_lo + n;
    ws->l_len = ws->mv_hi + n;
    ws->u_lo = ws->l_len + n;
    for (size_t j = 0; j < n; j++) { /* the whole band until band_profile runs */
        ws->mv_lo[j] = j > kd ? j - kd : 0;
        ws->mv_hi[j] = j + kd < n ? j + kd + 1 : n;
    }
    core_model_band_order(model, ws->pos);
    return ws;
nomem:
    core_err_set(err, CORE_E_NOMEM, "core_eigb_ws_create",
                 "out of memory for the banded eigen-solver workspace");
    core_eigb_ws_destroy(ws);
    return NULL;
}

/* ---- band operations ------------------------------------------------------------------ */

/* The Frobenius norm of a band (M, D or K), over each column's nonzero rows (band_profile,
 * which must have run): the zeros add nothing, so the same bits as over the whole band. */
static double band_fro(const core_eigb_ws *ws, const double *a)
{
    double s = 0;
    for (size_t j = 0; j < ws->n; j++)
        for (size_t i = ws->mv_lo[j]; i < ws->mv_hi[j]; i++) {
            double x = a[ws->kd - j + i + j * ws->ld];
            s += x * x;
        }
    return sqrt(s);
}

/* y[0:len] -= t x[0:len]. The loops of the band passes split so that GCC's -O2 vectorizes them
 * (its very cheap cost model takes a loop only when the trip count is a multiple of the vector
 * length and no aliasing check is needed: hence the even count and restrict); elementwise
 * products and differences in the same order, so the results are bit for bit those of the
 * plain loop (-std=c11 contracts no multiply-add). The band passes were ~25 % of a banded
 * Campbell sweep at 128 elements (perf, bench/bench_eig.c). */
static inline void sub_scaled(size_t len, double *restrict y, const double *restrict x, double t)
{
    size_t l2 = len & ~(size_t)1;
    for (size_t i = 0; i < l2; i++)
        y[i] -= x[i] * t;
    if (l2 < len)
        y[l2] -= x[l2] * t;
}

/* y[0:len] -= a[0:len] s + b[0:len] t, vectorized as sub_scaled. */
static inline void sub_scaled2(size_t len,
                               double *restrict y,
                               const double *restrict a,
                               double s,
                               const double *restrict b,
                               double t)
{
    size_t l2 = len & ~(size_t)1;
    for (size_t i = 0; i < l2; i++)
        y[i] -= a[i] * s + b[i] * t;
    if (l2 < len)
        y[l2] -= a[l2] * s + b[l2] * t;
}

/* The LU factors of the band matrix in ab (dgbtrf layout, kl = ku = kd, the first kd rows
 * zero) with partial pivoting, in place, and the pivots (1-based) into ipiv: dgbtf2's
 * algorithm (the first largest |entry| as idamax, row swaps over the columns reached so far,
 * the multipliers scaled by the reciprocal of the pivot as dscal, the rank-1 update of the
 * band as dger), written out because dgbtf2's BLAS call per column on ~9 entries (idamax,
 * dswap, dscal, dger) was ~6 % of a banded Campbell sweep at 128 elements, mostly call
 * overhead (perf, bench/bench_eig.c); dgbtrf takes dgbtf2 for every kd below its block size
 * 32. Returns 0, or j + 1 at the first zero pivot j (the factors are then unfinished: every
 * caller gives up on them, as dgbtrf's info > 0). */
int core_eigb_band_lu(size_t n, size_t kd, double *ab, size_t ldab, lapack_int *ipiv)
{
    size_t kv = 2 * kd, ju = 0;
    for (size_t j = 0; j < n; j++) {
        size_t km = kd < n - 1 - j ? kd : n - 1 - j, jp = 0;
        double *cj = ab + kv + j * ldab; /* cj[i] = A(j + i, j) */
        double best = fabs(cj[0]);
        for (size_t i = 1; i <= km; i++)
            if (fabs(cj[i]) > best) {
                best = fabs(cj[i]);
                jp = i;
            }
        ipiv[j] = (lapack_int)(j + jp + 1);
        if (cj[jp] == 0)
            return (lapack_int)(j + 1);
        size_t jmax = j + kd + jp < n - 1 ? j + kd + jp : n - 1;
        if (jmax > ju)
            ju = jmax;
        if (jp != 0)
            for (size_t c = j; c <= ju; c++) { /* rows j and j + jp, columns j..ju */
                double *x = ab + kv + j - c + c * ldab, t = x[0];
                x[0] = x[jp];
                x[jp] = t;
            }
        while (km > 0 && cj[km] == 0) /* the column's zeros below its last entry: no work */
            km--;
        if (km == 0)
            continue;
        double r = 1 / cj[0];
        for (size_t i = 1; i <= km; i++)
            cj[i] *= r;
        for (size_t c = j + 1; c <= ju; c++) {
            double *x = ab + kv + j - c + c * ldab; /* x[i] = A(j + i, c) */
            if (x[0] != 0)
                sub_scaled(km, x + 1, cj + 1, x[0]);
        }
    }
    return 0;
}

/* P(x) for a real x into ab (dgbtrf layout, ldlu x n), factored by core_eigb_band_lu with the
 * pivots into ipiv. Returns core_eigb_band_lu's info. */
static lapack_int band_factor(const core_eigb_ws *ws, double x, double *ab, lapack_int *ipiv)
{
    size_t n = ws->n, kd = ws->kd, ld = ws->ld, ldlu = ws->ldlu;
    for (size_t j = 0; j < n; j++) {
        double *dst = ab + j * ldlu;
        for (size_t r = 0; r < kd; r++)
            dst[r] = 0;
        for (size_t r = 0; r < ld; r++) {
            size_t q = r + j * ld;
            dst[kd + r] = ws->K[q] + x * (ws->D[q] + x * ws->M[q]);
        }
    }
    return core_eigb_band_lu(n, kd, ab, ldlu, ipiv);
}

/* Factor P(sigma) (real), with 1 / U_jj and where L's and U's columns are nonzero (ws->l_len,
 * ws->u_lo). Returns core_eigb_band_lu's info. */
static lapack_int factor_real(core_eigb_ws *ws, double sigma)
{
    lapack_int info = band_factor(ws, sigma, ws->lu, ws->ipiv);
    if (info != 0)
        return info;
    size_t n = ws->n, kd = ws->kd, kv = 2 * kd, ldlu = ws->ldlu;
    for (size_t j = 0; j < n; j++) {
        const double *col = ws->lu + kv + j * ldlu; /* col[i] = A(j + i, j), i in -kv .. kd */
        ws->udinv[j] = 1.0 / col[0];
        size_t lm = kd < n - 1 - j ? kd : n - 1 - j, u = j > kv ? j - kv : 0;
        while (lm > 0 && col[lm] == 0)
            lm--;
        while (u < j && col[(ptrdiff_t)u - (ptrdiff_t)j] == 0)
            u++;
        ws->l_len[j] = lm;
        ws->u_lo[j] = u;
    }
    return 0;
}

/* Rows mv_lo[j] .. mv_hi[j] - 1: where column j of M, D or K is nonzero (the struct's
 * comment). */
static void band_profile(core_eigb_ws *ws)
{
    size_t n = ws->n, kd = ws->kd, ld = ws->ld;
    for (size_t j = 0; j < n; j++) {
        size_t i0 = j > kd ? j - kd : 0, i1 = j + kd < n ? j + kd + 1 : n, lo = i1, hi = i0;
        for (size_t i = i0; i < i1; i++) {
            size_t q = kd - j + i + j * ld;
            if (ws->M[q] != 0 || ws->D[q] != 0 || ws->K[q] != 0) {
                lo = i < lo ? i : lo;
                hi = i + 1;
            }
        }
        ws->mv_lo[j] = lo < hi ? lo : j;
        ws->mv_hi[j] = lo < hi ? hi : j;
    }
}

/* P(sigma) x = b in place from dgbtrf's factors: the operations of dgbtrs with one right-hand
 * side (row swaps and L by columns, then U by dtbsv's column-oriented back substitution), in
 * one pass without a BLAS call per column, and multiplying by 1 / U_jj instead of dividing
 * (the division's latency is on the substitution's dependency chain: the sweep 8 % faster at
 * 128 elements, 3 % at 2048). With kd ~ 9 each call works on 9 entries, and the
 * call overhead of dgbtrs' n dger calls and dtbsv's n daxpy calls was ~20 % of a banded
 * Campbell sweep at 128 elements (perf, bench/bench_eig.c). */
static void lu_solve(const core_eigb_ws *ws, double *b)
{
    size_t n = ws->n, kd = ws->kd, ldlu = ws->ldlu, ku = 2 * kd; /* U's superdiagonals */
    const double *ab = ws->lu;
    const lapack_int *ipiv = ws->ipiv;
    /* Each step's pivot entry (the next row swapped in, then the next diagonal of U) is also
     * computed into a register beside the update loop that stores it: the chain from one
     * step to the next is then a multiply and a subtraction, not a store and a reload
     * (the same operations, so the same bits). */
    double bj = n > 1 ? b[ipiv[0] - 1] : b[0];
    for (size_t j = 0; j + 1 < n; j++) {
        size_t lm = ws->l_len[j], l = (size_t)ipiv[j] - 1;
        if (l != j)
            b[l] = b[j];
        b[j] = bj;
        const double *col = ab + ku + 1 + j * ldlu; /* L's multipliers, rows j + 1 .. j + lm */
        if (j + 2 < n) {
            size_t q = (size_t)ipiv[j + 1] - 1 - (j + 1); /* the next pivot row, q <= kd */
            bj = q < lm ? b[j + 1 + q] - col[q] * bj : b[j + 1 + q];
        }
        sub_scaled(lm, b + j + 1, col, b[j]);
    }
    bj = b[n - 1];
    for (size_t j = n; j-- > 0;) {
        if (bj == 0.0) {
            b[j] = bj;
            bj = j > 0 ? b[j - 1] : 0;
            continue;
        }
        double t = bj * ws->udinv[j];
        b[j] = t;
        const double *col = ab + ku - j + j * ldlu; /* U(i, j) at col[i] */
        size_t i0 = ws->u_lo[j];
        if (j > 0)
            bj = b[j - 1] - t * col[j - 1];
        sub_scaled(j - i0, b + i0, col + i0, t);
    }
}

/* s = OP y (file comment), y and s of length N, band order. */
static void apply_op(core_eigb_ws *ws, const double *y, double *s)
{
    size_t n = ws->n, kd = ws->kd, ld = ws->ld;
    const double *y1 = y, *y2 = y + n;
    double *s1 = s, *s2 = s + n, sg = ws->sigma;
    /* s1 = -(M (y2 + sigma y1) + D y1), one pass over both bands */
    memset(s1, 0, n * sizeof *s1);
    for (size_t j = 0; j < n; j++) {
        double xm = y2[j] + sg * y1[j], xd = y1[j];
        size_t i0 = ws->mv_lo[j], i1 = ws->mv_hi[j];
        sub_scaled2(i1 - i0, s1 + i0, ws->M + kd - j + j * ld + i0, xm,
                    ws->D + kd - j + j * ld + i0, xd);
    }
    lu_solve(ws, s1);
    for (size_t i = 0; i < n; i++)
        s2[i] = y1[i] + sg * s1[i];
}

/* ---- block Krylov–Schur ------------------------------------------------------------------ */

/* Four partial sums: one sum's chain of dependent additions (~4 cycles each) made the norms
 * of orth ~4 % of a banded Campbell sweep at 128 elements (perf, bench/bench_eig.c). */
static double dot(size_t n, const double *a, const double *b)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; i++)
        s0 += a[i] * b[i];
    return (s0 + s1) + (s2 + s3);
}

/* Orthogonalize w against V[:, 0:k] by classical Gram-Schmidt, a second pass only when the
 * first cancelled much of w (|w| dropped below 1/sqrt 2 of its norm: the DGKS criterion,
 * Daniel, Gragg, Kaufman, Stewart, Math. Comp. 30 (1976) 772); h[0:k] = the coefficients;
 * returns |w|. */
static double orth(core_eigb_ws *ws, size_t k, double *w, double *h)
{
    int N = (int)ws->N, ik = (int)k, one = 1;
    double d1 = 1, d0 = 0, dm = -1;
    for (size_t i = 0; i < k; i++)
        h[i] = 0;
    if (k > 0) {
        double *t = ws->dwork; /* k entries */
        double before = sqrt(dot(ws->N, w, w));
        for (int pass = 0; pass < 3; pass++) {
            dgemv_("T", &N, &ik, &d1, ws->V, &N, w, &one, &d0, t, &one);
            dgemv_("N", &N, &ik, &dm, ws->V, &N, t, &one, &d1, w, &one);
            for (size_t i = 0; i < k; i++)
                h[i] += t[i];
            double after = sqrt(dot(ws->N, w, w));
            if (after > 0.7071 * before)
                return after;
            before = after;
        }
    }
    return sqrt(dot(ws->N, w, w));
}

/* A random unit vector orthogonal to V[:, 0:k] into w. */
static void random_orth(core_eigb_ws *ws, size_t k, double *w)
{
    for (int tries = 0; tries < 4; tries++) {
        for (size_t i = 0; i < ws->N; i++)
            w[i] = urand(&ws->rng);
        double nrm = orth(ws, k, w, ws->h);
        if (nrm > 1e-8) {
            for (size_t i = 0; i < ws->N; i++)
                w[i] /= nrm;
            return;
        }
    }
}

static int cmp_abs(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* Largest-|theta| ordering of the real Schur form's eigenvalues: keep[] marks the p largest
 * (a complex pair counts as two and is kept whole). Returns the number marked. */
static size_t mark_largest(size_t m,
                           const double *wr,
                           const double *wi,
                           size_t p,
                           lapack_int *sel,
                           double *mod /* m, scratch */)
{
    size_t got = 0;
    for (size_t i = 0; i < m; i++) {
        sel[i] = 0;
        mod[i] = hypot(wr[i], wi[i]); /* once, not per pass (it was 1.4 % of a sweep) */
    }
    while (got < p) {
        size_t best = m;
        double bm = -1;
        for (size_t i = 0; i < m; i++)
            if (!sel[i] && mod[i] > bm) {
                bm = mod[i];
                best = i;
            }
        if (best == m)
            break;
        sel[best] = 1;
        got++;
        if (wi[best] != 0) { /* its partner is the neighbour with the opposite wi */
            size_t q = wi[best] > 0 ? best + 1 : best - 1;
            if (q < m && !sel[q]) {
                sel[q] = 1;
                got++;
            }
        }
    }
    return got;
}

/* The ntight-th largest |theta| among the selected of the first p Ritz values: those at or
 * above it are converged to the tight tolerance, the others of the nev to LOOSE_TOL (they only
 * have to place the count's circle in a gap beyond the tight ones, core_eigb_roots, and the
 * count checks that placement). Both members of a pair share |theta|. 0 when all are tight. */
static double tight_threshold(core_eigb_ws *ws, size_t p, size_t ntight)
{
    double *ths = ws->res; /* scratch */
    size_t nt = 0;
    for (size_t j = 0; j < p; j++)
        if (ws->sel[j])
            ths[nt++] = hypot(ws->wr[j], ws->wi[j]);
    qsort(ths, nt, sizeof *ths, cmp_abs);
    return ws->exhausted || ntight >= nt ? 0 : ths[nt - ntight];
}

/* Whether the Ritz pair j with residual^2 r2 and vector norm^2 y2 has converged. */
static int
ritz_converged(const core_eigb_ws *ws, size_t j, double r2, double y2, double th_tight, double tol)
{
    double th = hypot(ws->wr[j], ws->wi[j]);
    return sqrt(r2) <= (th >= th_tight ? tol : LOOSE_TOL) * th * sqrt(y2);
}

/* The converged roots lambda = sigma + 1 / theta of the selected j < p into ws->lam, their
 * vectors x = V[:, 0:m] Z[:, col[j]] (+ i Z[:, col[j] + 1] for a pair; conjugate for its
 * second member), displacement rows only, into ws->vec; the other Ritz values of the m into
 * ws->far (the count's divisors outside its circle; theta ~ 0 is an infinite root). Z is
 * m x nz. */
static void ritz_store(core_eigb_ws *ws,
                       size_t m,
                       size_t p,
                       const double *Z,
                       size_t nz,
                       const lapack_int *col,
                       double th_tight,
                       double thmax)
{
    int iN = (int)ws->N, im = (int)m, iz = (int)nz, in = (int)ws->n;
    double d1 = 1, d0 = 0;
    double *X = ws->W; /* n x nz */
    dgemm_("N", "N", &in, &iz, &im, &d1, ws->V, &iN, Z, &im, &d0, X, &in);
    size_t r = 0, nt = 0;
    for (size_t j = 0; j < p; j++) {
        if (!ws->sel[j])
            continue;
        double complex th = ws->wr[j] + I * ws->wi[j];
        ws->lam[r] = ws->sigma + 1.0 / th;
        if (hypot(ws->wr[j], ws->wi[j]) >= th_tight)
            nt++;
        double complex *v = ws->vec + r * ws->n;
        size_t c = (size_t)col[j];
        double sgn = ws->wi[j] >= 0 ? 1 : -1; /* conj for the second of a pair */
        for (size_t d = 0; d < ws->n; d++) {
            size_t q = ws->pos[d];
            double re = X[q + c * ws->n];
            double imv = ws->wi[j] != 0 ? X[q + (c + 1) * ws->n] : 0;
            v[d] = re + I * sgn * imv;
        }
        r++;
    }
    ws->n_roots = r;
    ws->n_tight = nt;
    ws->n_far = 0;
    for (size_t j = 0; j < m; j++)
        if ((j >= p || !ws->sel[j]) && hypot(ws->wr[j], ws->wi[j]) > 1e-9 * thmax)
            ws->far[ws->n_far++] = ws->sigma + 1.0 / (ws->wr[j] + I * ws->wi[j]);
}

/* theta ~ 0 among the first p Ritz values are the infinite roots of a singular M: not
 * wanted, and a sign that the finite spectrum is exhausted (ws->exhausted). Returns the
 * largest |theta|. */
static double unselect_infinite(core_eigb_ws *ws, size_t p)
{
    double thmax = 0;
    for (size_t j = 0; j < p; j++)
        if (hypot(ws->wr[j], ws->wi[j]) > thmax)
            thmax = hypot(ws->wr[j], ws->wi[j]);
    ws->exhausted = 0;
    for (size_t j = 0; j < p; j++)
        if (ws->sel[j] && hypot(ws->wr[j], ws->wi[j]) <= 1e-9 * thmax) {
            ws->sel[j] = 0;
            ws->exhausted = 1;
        }
    return thmax;
}

/* Eigenvalues of the upper Hessenberg a (n x n, leading dimension lda; destroyed) by the
 * Francis double-shift QR iteration without accumulating transformations, EISPACK's hqr
 * (Wilkinson & Reinsch, Handbook for Automatic Computation II (1971), contribution II/14;
 * Golub & Van Loan, Matrix Computations, 4th ed., algorithm 7.5.2) with its deflation and
 * exceptional-shift rules: what LAPACK's dlahqr does for job = 'E', without the calls to
 * dlarfg / dnrm2 / dlamch in every bulge step, which made dhseqr ~11 % of a banded Campbell
 * sweep at 128 elements (~240 us per 52 x 52 projection; docs/eigen_banded.md). Each root is
 * stored at the row where it deflated, a complex pair as (wr, +wi), (wr, -wi) in two
 * consecutive places, as dhseqr stores them (dhsein relies on it). 0, or -1 when a root
 * takes more than 30 iterations (the caller then asks dhseqr). */
int core_eigb_hqr(size_t n, double *a, size_t lda, double *wr, double *wi)
{
#define A_(i, j) a[(i) + (j)*lda]
    double norm = 0, t = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i > 0 ? i - 1 : 0; j < n; j++)
            norm += fabs(A_(i, j));
    size_t en = n; /* one past the active block's last row */
    int its = 0;
    while (en > 0) {
        size_t e = en - 1, l;
        /* a negligible subdiagonal entry: the active block is l .. e */
        for (l = e; l > 0; l--) {
            double s = fabs(A_(l - 1, l - 1)) + fabs(A_(l, l));
            if (s == 0)
                s = norm;
            if (s + fabs(A_(l, l - 1)) == s)
                break;
        }
        double x = A_(e, e);
        if (l == e) { /* one root */
            wr[e] = x + t;
            wi[e] = 0;
            en = e;
            its = 0;
            continue;
        }
        double y = A_(e - 1, e - 1), w = A_(e, e - 1) * A_(e - 1, e);
        if (l == e - 1) { /* two roots */
            double p = 0.5 * (y - x), q = p * p + w, z = sqrt(fabs(q));
            x += t;
            if (q >= 0) {
                z = p + copysign(z, p);
                wr[e - 1] = wr[e] = x + z;
                if (z != 0)
                    wr[e] = x - w / z;
                wi[e - 1] = wi[e] = 0;
            } else {
                wr[e - 1] = wr[e] = x + p;
                wi[e - 1] = z;
                wi[e] = -z;
            }
            en = e - 1;
            its = 0;
            continue;
        }
        if (its == 30)
            return -1;
        if (its == 10 || its == 20) { /* exceptional shift */
            t += x;
            for (size_t i = l; i <= e; i++)
                A_(i, i) -= x;
            double s = fabs(A_(e, e - 1)) + fabs(A_(e - 1, e - 2));
            x = y = 0.75 * s;
            w = -0.4375 * s * s;
        }
        its++;
        /* two consecutive small subdiagonal entries: the double step starts at m */
        size_t m;
        double p = 0, q = 0, r = 0;
        for (m = e - 2;; m--) {
            double z = A_(m, m), rr = x - z, ss = y - z;
            p = (rr * ss - w) / A_(m + 1, m) + A_(m, m + 1);
            q = A_(m + 1, m + 1) - z - rr - ss;
            r = A_(m + 2, m + 1);
            double s = fabs(p) + fabs(q) + fabs(r);
            p /= s;
            q /= s;
            r /= s;
            if (m == l)
                break;
            double t1 = fabs(p) * (fabs(A_(m - 1, m - 1)) + fabs(z) + fabs(A_(m + 1, m + 1)));
            if (t1 + fabs(A_(m, m - 1)) * (fabs(q) + fabs(r)) == t1)
                break;
        }
        for (size_t i = m + 2; i <= e; i++) {
            A_(i, i - 2) = 0;
            if (i != m + 2)
                A_(i, i - 3) = 0;
        }
        /* the double QR step on rows and columns l .. e */
        for (size_t k = m; k + 1 <= e; k++) {
            int notlast = k + 1 != e;
            double xk = 0;
            if (k != m) {
                p = A_(k, k - 1);
                q = A_(k + 1, k - 1);
                r = notlast ? A_(k + 2, k - 1) : 0;
                xk = fabs(p) + fabs(q) + fabs(r);
                if (xk == 0)
                    continue;
                p /= xk;
                q /= xk;
                r /= xk;
            }
            double s = copysign(sqrt(p * p + q * q + r * r), p);
            if (k == m) {
                if (l != m)
                    A_(k, k - 1) = -A_(k, k - 1);
            } else {
                A_(k, k - 1) = -s * xk;
            }
            p += s;
            double hx = p / s, hy = q / s, hz = r / s;
            q /= p;
            r /= p;
            for (size_t j = k; j <= e; j++) { /* rows k .. k + 2 */
                double pp = A_(k, j) + q * A_(k + 1, j);
                if (notlast) {
                    pp += r * A_(k + 2, j);
                    A_(k + 2, j) -= pp * hz;
                }
                A_(k + 1, j) -= pp * hy;
                A_(k, j) -= pp * hx;
            }
            size_t imax = e < k + 3 ? e : k + 3;
            for (size_t i = l; i <= imax; i++) { /* columns k .. k + 2 */
                double pp = hx * A_(i, k) + hy * A_(i, k + 1);
                if (notlast) {
                    pp += hz * A_(i, k + 2);
                    A_(i, k + 2) -= pp * r;
                }
                A_(i, k + 1) -= pp * q;
                A_(i, k) -= pp;
            }
        }
    }
    return 0;
#undef A_
}

/* A right eigenvector y = yr + i yi of the upper Hessenberg H (m x m, leading dimension ldh)
 * for its eigenvalue theta = tr + i ti by one step of inverse iteration as LAPACK's dlaein does
 * it (Hessenberg LU of H - theta I with partial pivoting, a zero pivot replaced by eps3, then
 * U y = eps3 (1, ..., 1), so that y solves (H - theta I) y = P L e), in real arithmetic with
 * ar, ai (m x m each) as scratch. 0 when |y|_1 >= 0.1 / sqrt(m) (dlaein's acceptance; y is
 * then scaled to |y|_1 = 1), -1 otherwise (the caller then asks dhsein). */
int core_eigb_invit(size_t m,
                    const double *H,
                    size_t ldh,
                    double tr,
                    double ti,
                    double eps3,
                    double *ar,
                    double *ai,
                    double *yr,
                    double *yi)
{
    /* row-major: row i of H - theta I at ar[i m] (the elimination and the substitution run
     * along rows) */
    for (size_t i = 0; i < m; i++) {
        size_t j0 = i > 0 ? i - 1 : 0;
        for (size_t j = j0; j < m; j++) {
            ar[j + i * m] = H[i + j * ldh];
            ai[j + i * m] = 0;
        }
        ar[i + i * m] -= tr;
        ai[i + i * m] -= ti;
    }
    for (size_t k = 0; k + 1 < m; k++) {
        double *r0 = ar + k * m, *i0 = ai + k * m, *r1 = r0 + m, *i1 = i0 + m;
        if (fabs(r1[k]) + fabs(i1[k]) > fabs(r0[k]) + fabs(i0[k]))
            for (size_t c = k; c < m; c++) { /* swap rows k and k + 1 */
                double tr0 = r0[c], ti0 = i0[c];
                r0[c] = r1[c];
                i0[c] = i1[c];
                r1[c] = tr0;
                i1[c] = ti0;
            }
        if (r0[k] == 0 && i0[k] == 0)
            r0[k] = eps3;
        /* l = A(k + 1, k) / A(k, k), scaled by |re| + |im| so that no square overflows */
        double sc = fabs(r0[k]) + fabs(i0[k]), ur = r0[k] / sc, ui = i0[k] / sc;
        double u2 = ur * ur + ui * ui, xr = r1[k] / sc, xi = i1[k] / sc;
        double lr = (xr * ur + xi * ui) / u2, li = (xi * ur - xr * ui) / u2;
        for (size_t c = k + 1; c < m; c++) {
            double vr = r0[c], vi = i0[c];
            r1[c] -= lr * vr - li * vi;
            i1[c] -= lr * vi + li * vr;
        }
    }
    if (ar[m * m - 1] == 0 && ai[m * m - 1] == 0)
        ar[m * m - 1] = eps3;
    double n1 = 0;
    for (size_t i = m; i-- > 0;) {
        const double *ri = ar + i * m, *ii = ai + i * m;
        double sr = eps3, si = 0;
        for (size_t c = i + 1; c < m; c++) {
            sr -= ri[c] * yr[c] - ii[c] * yi[c];
            si -= ri[c] * yi[c] + ii[c] * yr[c];
        }
        double dr = ri[i], di = ii[i], sc = fabs(dr) + fabs(di);
        dr /= sc;
        di /= sc;
        double d2 = (dr * dr + di * di) * sc;
        yr[i] = (sr * dr + si * di) / d2;
        yi[i] = (si * dr - sr * di) / d2;
        n1 += fabs(yr[i]) + fabs(yi[i]);
    }
    if (!(n1 >= 0.1 / sqrt((double)m)) || !isfinite(n1))
        return -1;
    double r = 1 / n1;
    for (size_t i = 0; i < m; i++) {
        yr[i] *= r;
        yi[i] *= r;
    }
    return 0;
}

/* The first run's shortcut (block size 1, no restart yet): H[0:m, 0:m] is upper Hessenberg,
 * so its eigenvalues come from dhseqr without Schur vectors and only the wanted ones'
 * eigenvectors from dhsein (inverse iteration on H), instead of dgees + dtrsen + dtrevc on the
 * whole projection (~3.5x less work on the ~52 x 52 of a sweep's 12 modes, whose Schur form
 * was ~15 % of a banded Campbell sweep at 128 elements; docs/eigen_banded.md). The Ritz
 * residual of (theta, y) is |h(m+1, m) y(m)| (Arnoldi relation). Returns 1 with the roots
 * stored when every wanted Ritz pair has converged, 0 otherwise (then the caller's Schur
 * form and restart take over from the same H). */
static int ritz_hessenberg(core_eigb_ws *ws, size_t nev, size_t ntight, size_t m, double tol)
{
    size_t mb = ws->mcap + BLOCK;
    const double *H = ws->H;
    for (size_t j = 0; j < m; j++)
        memcpy(ws->S + j * m, H + j * mb, m * sizeof *ws->S);
    lapack_int info = 0;
    if (core_eigb_hqr(m, ws->S, m, ws->wr, ws->wi) != 0) {
        for (size_t j = 0; j < m; j++)
            memcpy(ws->S + j * m, H + j * mb, m * sizeof *ws->S);
        info = LAPACKE_dhseqr_work(LAPACK_COL_MAJOR, 'E', 'N', (lapack_int)m, 1, (lapack_int)m,
                                   ws->S, (lapack_int)m, ws->wr, ws->wi, NULL, 1, ws->dwork,
                                   (lapack_int)ws->ldwork);
        if (info != 0)
            return 0;
    }
    mark_largest(m, ws->wr, ws->wi, nev, ws->sel, ws->res);
    double thmax = unselect_infinite(ws, m);
    /* dhsein's selection (one member of a pair stands for both) and column map */
    lapack_int *hsel = ws->iwork, *col = ws->iwork + m, *ifl = col + m, *ifr = ifl + m;
    size_t nz = 0;
    for (size_t j = 0; j < m; j++) {
        hsel[j] = ws->sel[j];
        if (ws->wi[j] > 0 && j + 1 < m) {
            hsel[j] = ws->sel[j] || ws->sel[j + 1];
            hsel[j + 1] = 0;
            col[j] = col[j + 1] = (lapack_int)nz;
            nz += hsel[j] ? 2 : 0;
            j++;
        } else {
            col[j] = (lapack_int)nz;
            nz += hsel[j] ? 1 : 0;
        }
    }
    /* the vectors by core_eigb_invit; by dhsein (which perturbs close eigenvalues to get
     * independent vectors) when two wanted ones lie within 1e-10 of each other or one is not
     * accepted */
    double hnorm = 0; /* |H|_1 */
    for (size_t j = 0; j < m; j++) {
        double cs = 0;
        for (size_t i = 0; i < m && i <= j + 1; i++)
            cs += fabs(H[i + j * mb]);
        hnorm = cs > hnorm ? cs : hnorm;
    }
    int own = 1; /* squared distances: theta is bounded (1 / |lambda - sigma|), no overflow */
    for (size_t j = 0; j < m && own; j++) {
        double tj = ws->wr[j] * ws->wr[j] + ws->wi[j] * ws->wi[j];
        for (size_t q = j + 1; q < m && own && hsel[j]; q++) {
            double dr = ws->wr[j] - ws->wr[q], di = ws->wi[j] - ws->wi[q];
            if (hsel[q] && dr * dr + di * di <= 1e-20 * tj)
                own = 0;
        }
    }
    for (size_t j = 0; j < m && own; j++) {
        if (!hsel[j])
            continue;
        double *y = ws->Y + (size_t)col[j] * m, *yim = ws->wi[j] > 0 ? y + m : ws->h;
        if (core_eigb_invit(m, H, mb, ws->wr[j], ws->wi[j], DBL_EPSILON * hnorm, ws->S, ws->Q, y,
                            yim) != 0)
            own = 0;
    }
    if (!own) {
        double *wr = ws->h; /* dhsein may perturb close eigenvalues: a copy */
        memcpy(wr, ws->wr, m * sizeof *wr);
        lapack_int mout = 0;
        info = LAPACKE_dhsein_work(LAPACK_COL_MAJOR, 'R', 'Q', 'N', hsel, (lapack_int)m, H,
                                   (lapack_int)mb, wr, ws->wi, NULL, 1, ws->Y, (lapack_int)m,
                                   (lapack_int)nz, &mout, ws->dwork, ifl, ifr);
        if (info != 0 || (size_t)mout != nz)
            return 0;
    }
    double th_tight = tight_threshold(ws, m, ntight);
    double beta = fabs(H[m + (m - 1) * mb]);
    for (size_t j = 0; j < m; j++) {
        if (!ws->sel[j])
            continue;
        const double *y = ws->Y + (size_t)col[j] * m;
        double r2 = y[m - 1] * y[m - 1], y2 = dot(m, y, y);
        if (ws->wi[j] != 0) {
            r2 += y[2 * m - 1] * y[2 * m - 1];
            y2 += dot(m, y + m, y + m);
        }
        if (!ritz_converged(ws, j, beta * beta * r2, y2, th_tight, tol))
            return 0;
    }
    ritz_store(ws, m, m, ws->Y, nz, col, th_tight, thmax);
    return 1;
}

/* Krylov–Schur for the nev largest |theta| of OP with m expanded vectors at most; on
 * CORE_OK, ws->lam / ws->vec / ws->n_roots hold the converged roots lambda = sigma + 1/theta
 * (both members of a complex pair), vectors only for Im lambda >= 0. */
static core_code
krylov_schur(core_eigb_ws *ws, size_t nev, size_t ntight, size_t m, double tol, core_err *err)
{
    static const char fn[] = "core_eig_modes (banded)";
    size_t N = ws->N, mb = ws->mcap + BLOCK; /* H's leading dimension */
    size_t bs = ws->blk;                     /* block size of this run, <= BLOCK */
    int iN = (int)N;
    double *V = ws->V, *H = ws->H;
    memset(H, 0, mb * ws->mcap * sizeof *H);
    /* start block: pseudo-random, the same sequence at every solve (file comment) */
    for (size_t b = 0; b < bs; b++) {
        double *v = V + b * N;
        for (size_t i = 0; i < N; i++)
            v[i] = urand(&ws->rng);
        double nrm = orth(ws, b, v, ws->h);
        if (!(nrm > 0))
            random_orth(ws, b, v);
        else
            for (size_t i = 0; i < N; i++)
                v[i] /= nrm;
    }
    size_t k = 0; /* expanded vectors: OP V[:, 0:k] = V[:, 0:k+B] H[0:k+B, 0:k] */
    int max_restarts = 60;
    for (int it = 0; it < max_restarts; it++) {
        for (; k < m; k++) {
            double *w = V + (k + bs) * N;
            apply_op(ws, V + k * N, w);
            double nrm = orth(ws, k + bs, w, ws->h);
            double hn = sqrt(dot(k + bs, ws->h, ws->h));
            memcpy(H + k * mb, ws->h, (k + bs) * sizeof *H);
            if (!(nrm > 1e-12 * hn)) { /* invariant subspace: continue with a fresh direction */
                H[k + bs + k * mb] = 0;
                random_orth(ws, k + bs, w);
            } else {
                H[k + bs + k * mb] = nrm;
                /* times the reciprocal: N divisions were ~3 % of a sweep at 128 elements */
                double rn = 1 / nrm;
                for (size_t i = 0; i < N; i++)
                    w[i] *= rn;
            }
        }
        if (it == 0 && bs == 1 && ritz_hessenberg(ws, nev, ntight, m, tol))
            return CORE_OK;
        /* real Schur form S = Q T Q^T of the projected m x m matrix */
        for (size_t j = 0; j < m; j++)
            memcpy(ws->S + j * m, H + j * mb, m * sizeof *ws->S);
        lapack_int sdim = 0, info;
        info = LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'N', NULL, (lapack_int)m, ws->S,
                                  (lapack_int)m, &sdim, ws->wr, ws->wi, ws->Q, (lapack_int)m,
                                  ws->dwork, (lapack_int)ws->ldwork, NULL);
        if (info != 0)
            return core_err_set(err, CORE_E_NOCONV, fn, "dgees failed (info %d)", (int)info);
        /* wanted first: the nev largest |theta|, then the rest kept for the restart */
        size_t p = nev + (m - nev) / 2;
        if (p + 2 > m)
            p = m > 2 ? m - 2 : m;
        size_t nk = mark_largest(m, ws->wr, ws->wi, p, ws->sel, ws->res);
        double sep;
        info = LAPACKE_dtrsen_work(LAPACK_COL_MAJOR, 'N', 'V', ws->sel, (lapack_int)m, ws->S,
                                   (lapack_int)m, ws->Q, (lapack_int)m, ws->wr, ws->wi, &sdim, NULL,
                                   &sep, ws->dwork, (lapack_int)ws->ldwork, ws->iwork,
                                   (lapack_int)ws->liwork);
        if (info != 0)
            return core_err_set(err, CORE_E_NOCONV, fn, "dtrsen failed (info %d)", (int)info);
        p = (size_t)sdim;
        (void)nk;
        /* wanted among the leading p: the nev largest again (the order inside is kept) */
        size_t nw = mark_largest(p, ws->wr, ws->wi, nev, ws->sel, ws->res);
        double thmax = unselect_infinite(ws, p);
        /* eigenvectors of the leading p x p block of T (upper quasi-triangular) */
        lapack_int mout = 0;
        info = LAPACKE_dtrevc_work(LAPACK_COL_MAJOR, 'R', 'A', NULL, (lapack_int)p, ws->S,
                                   (lapack_int)m, NULL, 1, ws->Y, (lapack_int)p, (lapack_int)p,
                                   &mout, ws->dwork);
        if (info != 0)
            return core_err_set(err, CORE_E_INTERNAL, fn, "dtrevc failed (info %d)", (int)info);
        /* Ritz residuals |B Q y| / |y| with B = H[m:m+B, 0:m] */
        double th_tight = tight_threshold(ws, p, ntight);
        double *QB = ws->dwork; /* bs x p: B Q[:, 0:p] */
        for (size_t j = 0; j < p; j++)
            for (size_t b = 0; b < bs; b++) {
                double s = 0;
                for (size_t l = 0; l < m; l++)
                    s += H[m + b + l * mb] * ws->Q[l + j * m];
                QB[b + j * bs] = s;
            }
        int all = 1;
        for (size_t j = 0; j < p && all; j++) {
            if (!ws->sel[j])
                continue;
            double r2 = 0, y2 = 0;
            if (ws->wi[j] == 0) {
                for (size_t b = 0; b < bs; b++) {
                    double s = 0;
                    for (size_t l = 0; l < p; l++)
                        s += QB[b + l * bs] * ws->Y[l + j * p];
                    r2 += s * s;
                }
                y2 = dot(p, ws->Y + j * p, ws->Y + j * p);
            } else {
                size_t c = ws->wi[j] > 0 ? j : j - 1; /* re in column c, im in c + 1 */
                for (size_t b = 0; b < bs; b++) {
                    double sr = 0, si = 0;
                    for (size_t l = 0; l < p; l++) {
                        sr += QB[b + l * bs] * ws->Y[l + c * p];
                        si += QB[b + l * bs] * ws->Y[l + (c + 1) * p];
                    }
                    r2 += sr * sr + si * si;
                }
                y2 = dot(p, ws->Y + c * p, ws->Y + c * p) +
                     dot(p, ws->Y + (c + 1) * p, ws->Y + (c + 1) * p);
            }
            all = ritz_converged(ws, j, r2, y2, th_tight, tol);
        }
        (void)nw;
        if (all) {
            /* Z = Q[:, 0:p] Y (m x p) over T (no longer needed); the root j's vector is
             * V Z[:, c], c = j, or j - 1 for the second of a pair */
            int im = (int)m, ip = (int)p;
            double d1 = 1, d0 = 0;
            double *Z = ws->S;
            dgemm_("N", "N", &im, &ip, &ip, &d1, ws->Q, &im, ws->Y, &ip, &d0, Z, &im);
            lapack_int *col = ws->iwork;
            for (size_t j = 0; j < p; j++)
                col[j] = (lapack_int)(ws->wi[j] >= 0 ? j : j - 1);
            ritz_store(ws, m, p, Z, p, col, th_tight, thmax);
            return CORE_OK;
        }
        /* restart: keep the leading p Schur vectors */
        {
            int im = (int)m, ip = (int)p;
            double d1 = 1, d0 = 0;
            dgemm_("N", "N", &iN, &ip, &im, &d1, V, &iN, ws->Q, &im, &d0, ws->W, &iN);
            memcpy(V, ws->W, N * p * sizeof *V);
            memmove(V + p * N, V + m * N, bs * N * sizeof *V);
            double *QBk = ws->W; /* bs x p, recomputed (dwork was reused) */
            for (size_t j = 0; j < p; j++)
                for (size_t b = 0; b < bs; b++) {
                    double s = 0;
                    for (size_t l = 0; l < m; l++)
                        s += H[m + b + l * mb] * ws->Q[l + j * m];
                    QBk[b + j * bs] = s;
                }
            memset(H, 0, mb * ws->mcap * sizeof *H);
            for (size_t j = 0; j < p; j++) {
                for (size_t i = 0; i < p; i++)
                    H[i + j * mb] = ws->S[i + j * m];
                for (size_t b = 0; b < bs; b++)
                    H[p + b + j * mb] = QBk[b + j * bs];
            }
            k = p;
        }
    }
    return core_err_set(err, CORE_E_NOCONV, fn,
                        "the Krylov-Schur iteration did not converge in %d restarts (%zu roots)",
                        max_restarts, nev);
}

/* ---- counting roots: the argument principle on det P --------------------------------------- */

/* z *= re + i im, then scaled by a positive real back to |Re| + |Im| = 1: the phase of a
 * product of many factors with one atan2 at the end instead of one per factor (they were
 * ~2 % of a banded Campbell sweep at 128 elements). A zero factor is left out (carg(0) = 0). */
static void phase_mul(double z[2], double re, double im)
{
    double zr = z[0] * re - z[1] * im, zi = z[0] * im + z[1] * re;
    double s = fabs(zr) + fabs(zi);
    if (s > 0) {
        double r = 1 / s;
        z[0] = zr * r;
        z[1] = zi * r;
    }
}

/* y -= l u for complex l = lr + i li, u = ur + i ui, split into real and imaginary parts:
 * the complex product's real arithmetic (in C a complex product calls __muldc3, Annex G),
 * vectorized as sub_scaled. */
static inline void sub_cscaled(size_t len,
                               double *restrict yr,
                               double *restrict yi,
                               const double *restrict lr,
                               const double *restrict li,
                               double ur,
                               double ui)
{
    size_t l2 = len & ~(size_t)1;
    for (size_t i = 0; i < l2; i++) {
        yr[i] -= lr[i] * ur - li[i] * ui;
        yi[i] -= lr[i] * ui + li[i] * ur;
    }
    if (l2 < len) {
        yr[l2] -= lr[l2] * ur - li[l2] * ui;
        yi[l2] -= lr[l2] * ui + li[l2] * ur;
    }
}

/* arg det of the complex band matrix in ws->zlu (real parts, then imaginary parts; dgbtrf
 * layout, kl = ku = kd, the first kd rows zero) by Gaussian elimination with partial pivoting
 * in place: zgbtf2's algorithm (pivot by |re| + |im| as izamax, row swaps over the columns
 * reached so far, rank-1 update of the band), det = prod U_jj times -1 per swap. Only the
 * determinant's phase is needed, so the factors are not kept; written out because zgbtrf's
 * per-column BLAS calls (izamax, zswap, zscal, zgeru on ~9 entries) were ~25 % of a banded
 * Campbell sweep at 128 elements, mostly call overhead (perf, bench/bench_eig.c), and with
 * the parts split because the interleaved complex update did not vectorize (~7 % of the
 * sweep). 0, or -1 when a pivot is zero. */
static int zband_lu_arg(core_eigb_ws *ws, double *arg)
{
    size_t n = ws->n, kl = ws->kd, kv = 2 * ws->kd, ldab = ws->ldlu, ju = 0;
    double *are = ws->zlu, *aim = ws->zlu + ldab * n;
    double a = 0, zr = 1, zi = 0; /* a: pi per row swap; z: the pivots' product, rescaled */
    for (size_t j = 0; j < n; j++) {
        size_t km = kl < n - 1 - j ? kl : n - 1 - j, jp = 0;
        double *cr = are + kv + j * ldab, *ci = aim + kv + j * ldab; /* A(j + i, j) at [i] */
        double best = -1;
        for (size_t i = 0; i <= km; i++) {
            double v = fabs(cr[i]) + fabs(ci[i]);
            if (v > best) {
                best = v;
                jp = i;
            }
        }
        if (!(best > 0))
            return -1;
        size_t jmax = j + kv - kl + jp < n - 1 ? j + kv - kl + jp : n - 1; /* j + ku + jp */
        if (jmax > ju)
            ju = jmax;
        if (jp != 0) {
            a += CORE_PI;
            for (size_t c = j; c <= ju; c++) { /* rows j and j + jp, columns j..ju */
                size_t q = kv + j - c + c * ldab;
                double tr = are[q], ti = aim[q];
                are[q] = are[q + jp];
                aim[q] = aim[q + jp];
                are[q + jp] = tr;
                aim[q + jp] = ti;
            }
        }
        /* the pivot / best, |re| + |im| = 1: z *= it keeps |z| >= 2^(-j/2), rescaled every 64
         * rows (phase_mul's division at every row was on z's dependency chain) */
        double qr = cr[0] / best, qi = ci[0] / best, zt = zr;
        zr = zt * qr - zi * qi;
        zi = zt * qi + zi * qr;
        if (j % 64 == 63) {
            double rs = 1 / (fabs(zr) + fabs(zi));
            zr *= rs;
            zi *= rs;
        }
        while (km > 0 && cr[km] == 0 && ci[km] == 0) /* as core_eigb_band_lu */
            km--;
        if (km == 0)
            continue;
        /* 1 / pivot, scaled by best > 0 so that no square overflows */
        double q2 = qr * qr + qi * qi;
        double rr = qr / q2 / best, ri = -qi / q2 / best;
        for (size_t i = 1; i <= km; i++) {
            double xr = cr[i], xi = ci[i];
            cr[i] = xr * rr - xi * ri;
            ci[i] = xr * ri + xi * rr;
        }
        for (size_t c = j + 1; c <= ju; c++) {
            size_t q = kv + j - c + c * ldab; /* A(j + i, c) at [q + i] */
            double ur = are[q], ui = aim[q];
            if (ur != 0 || ui != 0)
                sub_cscaled(km, are + q + 1, aim + q + 1, cr + 1, ci + 1, ur, ui);
        }
    }
    *arg = a + atan2(zi, zr);
    return 0;
}

/* arg det P(lambda) (any branch) from a complex band LU; 0 on success, -1 when P(lambda) is
 * singular (lambda is a root). */
static int arg_det(core_eigb_ws *ws, double complex lam, double *arg)
{
    /* divided by the found roots' factors (count_roots), so that the phase varies slowly */
    double z[2] = {1, 0}; /* prod conj(lam - lam_j), rescaled (phase_mul) */
    for (size_t j = 0; j < ws->n_roots; j++)
        phase_mul(z, creal(lam - ws->lam[j]), -cimag(lam - ws->lam[j]));
    for (size_t j = 0; j < ws->n_div; j++)
        phase_mul(z, creal(lam - ws->far[j]), -cimag(lam - ws->far[j]));
    double known = -atan2(z[1], z[0]);
    size_t n = ws->n, kd = ws->kd, ld = ws->ld, ldlu = ws->ldlu;
    if (cimag(lam) == 0) {
        /* the circle's two real points: det P is real, its phase 0 or pi from the signs of a
         * real band LU (core_eigb_band_lu, a quarter of the complex elimination's arithmetic; the
         * two were ~2 % of a sweep at 128 elements), in zlu's storage: the band in its first half,
         * the pivots after it (factor_real's are still in use) */
        double *ab = ws->zlu;
        lapack_int *piv = (lapack_int *)(void *)(ab + ldlu * n);
        if (band_factor(ws, creal(lam), ab, piv) != 0)
            return -1;
        size_t neg = 0;
        for (size_t j = 0; j < n; j++)
            neg += (ab[2 * kd + j * ldlu] < 0) + (piv[j] != (lapack_int)(j + 1));
        *arg = CORE_PI * (double)(neg % 2) - known;
        return 0;
    }
    /* K + lam (D + lam M), lam = lr + i li, in the real arithmetic of C's complex product */
    double lr = creal(lam), li = cimag(lam);
    double *are = ws->zlu, *aim = ws->zlu + ldlu * n;
    for (size_t j = 0; j < n; j++) {
        double *cr = are + j * ldlu, *ci = aim + j * ldlu;
        size_t r0 = 2 * kd + ws->mv_lo[j] - j, r1 = 2 * kd + ws->mv_hi[j] - j;
        memset(cr, 0, r0 * sizeof *cr);
        memset(ci, 0, r0 * sizeof *ci);
        for (size_t r = r0; r < r1; r++) {
            size_t q = r - kd + j * ld; /* band row r - kd of M, D, K */
            double x = ws->D[q] + lr * ws->M[q], y = li * ws->M[q];
            cr[r] = ws->K[q] + (lr * x - li * y);
            ci[r] = lr * y + li * x;
        }
        memset(cr + r1, 0, (ldlu - r1) * sizeof *cr);
        memset(ci + r1, 0, (ldlu - r1) * sizeof *ci);
    }
    double a = 0;
    if (zband_lu_arg(ws, &a) != 0)
        return -1;
    *arg = a - known;
    return 0;
}

static double wrap(double a)
{
    a = fmod(a, 2 * CORE_PI);
    if (a > CORE_PI)
        a -= 2 * CORE_PI;
    if (a < -CORE_PI)
        a += 2 * CORE_PI;
    return a;
}

/* Number of roots with |lambda - c0| < R, by the argument principle: the winding number of
 * g(lambda) = det P(lambda) / prod_j (lambda - lambda_j) over the roots found so far (a
 * conjugate-closed set, so g has real-coefficient symmetry and the upper half circle gives
 * half the winding), plus the found roots inside. Dividing out the known roots leaves g's
 * phase slowly varying unless a root was missed, so few samples suffice; a missed root near
 * the circle turns the phase fast and the bisection below resolves it. -1 when the count is
 * not clean (a root on the circle, an unresolved phase step). */
static long count_roots(core_eigb_ws *ws, double c0, double R, size_t found_inside)
{
    enum { MAX_DEPTH = 16, STACK = 64, COARSE = 4 };
    /* the other Ritz values well outside the circle: dividing g by them leaves its winding
     * number unchanged (no zero or pole inside) and flattens its phase, so that 4 coarse
     * steps stay below pi / 4 on the bench's meshes (12 steps and ~6 bisections without) */
    ws->n_div = 0;
    for (size_t j = 0; j < ws->n_far; j++)
        if (cabs(ws->far[j] - c0) > 1.1 * R)
            ws->far[ws->n_div++] = ws->far[j];
    double total = 0;
    double t0 = 0, a0;
    if (arg_det(ws, c0 + R, &a0) != 0)
        return -1;
    for (int s = 1; s <= COARSE; s++) {
        double t1 = CORE_PI * s / COARSE, a1;
        /* the last sample is the real point c0 - R exactly (arg_det's real path) */
        double complex l1 = s == COARSE ? c0 - R : c0 + R * cexp(I * t1);
        if (arg_det(ws, l1, &a1) != 0)
            return -1;
        /* bisect [t0, t1] until each step turns the phase by less than pi / 4 */
        double st_t[STACK], st_a[STACK];
        int st_d[STACK], sp = 0;
        st_t[sp] = t1;
        st_a[sp] = a1;
        st_d[sp] = 0;
        sp++;
        double ta = t0, aa = a0;
        while (sp > 0) {
            double tb = st_t[sp - 1], ab = st_a[sp - 1];
            int depth = st_d[sp - 1];
            double d = wrap(ab - aa);
            if (fabs(d) <= CORE_PI / 4 || depth >= MAX_DEPTH || sp >= STACK - 1) {
                if (fabs(d) > CORE_PI / 2)
                    return -1;
                total += d;
                ta = tb;
                aa = ab;
                sp--;
                continue;
            }
            double tm = 0.5 * (ta + tb), am;
            if (arg_det(ws, c0 + R * cexp(I * tm), &am) != 0)
                return -1;
            st_t[sp] = tm;
            st_a[sp] = am;
            st_d[sp] = depth + 1;
            st_d[sp - 1] = depth + 1;
            sp++;
        }
        t0 = t1;
        a0 = a1;
    }
    double c = total / CORE_PI;
    long k = lround(c);
    if (fabs(c - (double)k) > 0.05)
        return -1;
    return k + (long)found_inside;
}

/* ---- the solve ----------------------------------------------------------------------------- */

/* y += P(lam) x column by column, y and x split into real and imaginary parts: P's entries
 * K + lam D + lam^2 M formed on the fly, one pass over the three bands (three complex band
 * products were ~6 % of a banded Campbell sweep at 128 elements); vectorized as sub_scaled. */
static inline void residual_col(size_t len,
                                double *restrict yr,
                                double *restrict yi,
                                const double *restrict k,
                                const double *restrict d,
                                const double *restrict m,
                                const double l[4], /* lam, lam^2 */
                                double xr,
                                double xi)
{
    size_t l2 = len & ~(size_t)1;
    for (size_t i = 0; i < l2; i++) {
        double pr = k[i] + l[0] * d[i] + l[2] * m[i], pi = l[1] * d[i] + l[3] * m[i];
        yr[i] += pr * xr - pi * xi;
        yi[i] += pr * xi + pi * xr;
    }
    if (l2 < len) {
        double pr = k[l2] + l[0] * d[l2] + l[2] * m[l2], pi = l[1] * d[l2] + l[3] * m[l2];
        yr[l2] += pr * xr - pi * xi;
        yi[l2] += pr * xi + pi * xr;
    }
}

double core_eigb_residual(core_eigb_ws *ws, double complex lam, const double complex *x)
{
    size_t n = ws->n, kd = ws->kd, ld = ws->ld;
    double *yr = ws->W, *yi = yr + n, *xr = yi + n, *xi = xr + n;
    double rx = 0, ry = 0;
    for (size_t d = 0; d < n; d++) {
        xr[ws->pos[d]] = creal(x[d]);
        xi[ws->pos[d]] = cimag(x[d]);
        rx += creal(x[d]) * creal(x[d]) + cimag(x[d]) * cimag(x[d]);
    }
    memset(yr, 0, 2 * n * sizeof *yr);
    double complex l2 = lam * lam;
    const double l[4] = {creal(lam), cimag(lam), creal(l2), cimag(l2)};
    for (size_t j = 0; j < n; j++) {
        size_t i0 = ws->mv_lo[j], i1 = ws->mv_hi[j], q = kd - j + j * ld + i0;
        residual_col(i1 - i0, yr + i0, yi + i0, ws->K + q, ws->D + q, ws->M + q, l, xr[j], xi[j]);
    }
    for (size_t i = 0; i < n; i++)
        ry += yr[i] * yr[i] + yi[i] * yi[i];
    double a = cabs(lam);
    double nP = a * a * ws->nM + a * ws->nD + ws->nK;
    return nP > 0 && rx > 0 ? sqrt(ry) / (nP * sqrt(rx)) : 0;
}

core_code core_eigb_roots(const core_model *model,
                          double omega,
                          size_t want,
                          core_eigb_ws *ws,
                          size_t *n_roots,
                          const double complex **lambda,
                          const double complex **vecs,
                          double *radius,
                          core_err *err)
{
    static const char fn[] = "core_eig_modes (banded)";
    core_code rc = core_model_assemble_band(model, omega, ws->M, ws->C, ws->G, ws->K, err);
    if (rc != CORE_OK)
        return rc;
    size_t band = ws->ld * ws->n;
    for (size_t i = 0; i < band; i++)
        ws->D[i] = ws->C[i] + omega * ws->G[i];
    band_profile(ws);
    ws->nM = band_fro(ws, ws->M);
    ws->nD = band_fro(ws, ws->D);
    ws->nK = band_fro(ws, ws->K);
    /* the shift: 0 (P(0) = K) unless K is singular (a free rotor), then a small real one
     * below the spectrum's scale */
    double scale = ws->nM > 0 ? sqrt(ws->nK / ws->nM) : 1;
    double shifts[3] = {0, -1e-3 * scale, 1.7e-3 * scale};
    int ok = 0;
    for (int s = 0; s < 3 && !ok; s++) {
        ws->sigma = shifts[s];
        ok = factor_real(ws, ws->sigma) == 0;
    }
    if (!ok)
        return core_err_set(err, CORE_E_SINGULAR, fn, "the pencil is singular at every shift");
    ws->rng = 0x9E3779B97F4A7C15ULL;
    ws->blk = 1;
    size_t N = ws->N;
    size_t nev = 2 * want + NEV_EXTRA;
    size_t nev_cap = 12 * want + 40;
    if (nev_cap > N - 2)
        nev_cap = N - 2;
    if (N < 8)
        return core_err_set(err, CORE_E_LIMIT, fn,
                            "the model is too small for the banded solver; use \"dense\"");
    for (int round = 0; round < 8; round++) {
        int last = nev >= nev_cap;
        if (last)
            nev = nev_cap;
        /* enough that the tight roots converge without a restart on the bench's meshes
         * (2 nev + 8 before the loose tolerance), and at least 18 beyond nev: the few modes of
         * a critical speed's refinement solves (nev 10 - 14, core/campbell.c) restarted in
         * 19 of 19 solves at 8 - 512 elements with 3 nev / 4 + 3, in none with 18 (a restart's
         * Schur form costs more than the few vectors) */
        size_t extra = nev * 3 / 4 + 3 > 18 ? nev * 3 / 4 + 3 : 18;
        size_t m = nev + extra;
        if (m > N)
            m = N;
        if (m > ws->mcap && !ks_alloc(ws, m + 16 < N ? m + 16 : N))
            return core_err_set(err, CORE_E_NOMEM, fn, "out of memory for the Krylov basis");
        rc = krylov_schur(ws, nev, last ? nev : nev - NEV_EXTRA, m, 1e-13, err);
        if (rc != CORE_OK)
            return rc;
        /* the verified disk: a gap in the converged moduli (both members of a pair share one) */
        double *mods = ws->res; /* scratch, sorted |lambda - sigma| */
        size_t nr = ws->n_roots;
        for (size_t i = 0; i < nr; i++)
            mods[i] = cabs(ws->lam[i] - ws->sigma);
        qsort(mods, nr, sizeof *mods, cmp_abs);
        /* the circle: among the gaps of the moduli that leave `want` complete modes inside,
         * the widest (relative), so that the count's samples stay far from every root */
        double R = 0, wcut = 0, best_gap = -1;
        size_t inside = 0, good = 0;
        for (size_t q = nr > 1 ? nr - 1 : 0; q > 0; q--) {
            if (q > ws->n_tight)
                continue; /* a loosely converged root would be inside */
            double gap = (mods[q] - mods[q - 1]) / mods[q];
            if (!(gap > 1e-3))
                continue;
            /* nearer the inner root than the outer: the found roots are divided out of the
             * count's determinant, the phase left is from roots beyond, and it grows with R^2 */
            double Rq = mods[q - 1] + 0.3 * (mods[q] - mods[q - 1]);
            double wq = ws->exhausted ? Rq : Rq * sqrt(1 - CORE_EIGB_ZETA_C * CORE_EIGB_ZETA_C);
            size_t gq = 0;
            for (size_t i = 0; i < nr; i++) {
                double complex l = ws->lam[i];
                if (cimag(l) > 0 && cabs(l - ws->sigma) < Rq && cimag(l) <= wq &&
                    -creal(l) / cabs(l) < CORE_EIG_ZETA_MAX)
                    gq++;
            }
            int ok_q = gq >= want, ok_best = good >= want;
            if (best_gap < 0 || (ok_q && !ok_best) || (ok_q == ok_best && ok_q && gap > best_gap)) {
                best_gap = gap;
                R = Rq;
                wcut = wq;
                inside = q;
                good = gq;
            }
        }
        if (ws->exhausted && nr > 0) {
            /* every finite root found: the circle well outside them all */
            R = 2 * mods[nr - 1];
            inside = nr;
            wcut = R;
            good = want;
        }
        long cnt = -2;
        if (inside > 0 && (good >= want || ws->exhausted))
            cnt = count_roots(ws, ws->sigma, R, inside);
        if (inside > 0 && (good >= want || ws->exhausted)) {
            if (cnt == (long)inside) {
                if (ws->exhausted)
                    wcut = INFINITY;
                /* keep the roots inside the verified circle, vectors along */
                size_t r = 0;
                for (size_t i = 0; i < nr; i++) {
                    if (!(cabs(ws->lam[i] - ws->sigma) < R))
                        continue;
                    if (r != i) {
                        ws->lam[r] = ws->lam[i];
                        memcpy(ws->vec + r * ws->n, ws->vec + i * ws->n, ws->n * sizeof *ws->vec);
                    }
                    r++;
                }
                ws->n_roots = r;
                ws->radius = R;
                *radius = wcut;
                *n_roots = r;
                *lambda = ws->lam;
                *vecs = ws->vec;
                return CORE_OK;
            }
            /* a root inside was missed (cnt > inside) or the count failed: a block space
             * first (a double root has one vector in a single-vector Krylov space), then
             * wider */
            if (ws->blk < BLOCK) {
                ws->blk = BLOCK;
                continue;
            }
        }
        if (last)
            break;
        nev = nev + nev / 2 + 4;
    }
    return core_err_set(err, CORE_E_NOCONV, fn,
                        "the banded eigen-solver could not find a complete set of %zu modes", want);
}

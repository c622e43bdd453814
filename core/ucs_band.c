/* core/ucs_band.c — the banded path of the undamped critical speed map (core/ucs.h,
 * core_ucs_create_solver BANDED; issue 12).
 *
 * At stiffness k the pencil K(k) Q = mu (M - iG) Q is Hermitian (M, K symmetric, G skew). With
 * K(k) = L L^T positive definite (band Cholesky, dpbtrf) it is the standard Hermitian problem
 * C y = theta y, C = L^-1 (M - iG) L^-T, theta = 1 / mu, Q = L^-T y: the lowest positive roots
 * mu are the largest positive theta, the extreme end of C's spectrum, which Lanczos finds
 * first. Massless DOFs make M - iG singular: theta = 0, no root (the dense path condenses them
 * out instead). C is applied by two triangular band solves (dtbtrs) and one band product, so
 * every step is O(n kd) and the basis O(n m) memory, no n x n matrix.
 *
 * The Krylov space grows one column at a time with a lag of BLK = 2 columns behind the basis
 * (block Lanczos from two random start vectors, fully reorthogonalized by classical
 * Gram-Schmidt twice): a double root — a forward and a backward mode gyroscopics do not split,
 * which the map counts once — gets both its vectors. The projection H = V^H C V is read from
 * the orthogonalization coefficients; its Ritz values theta with residual |C y - theta y| =
 * |H(p:m, 0:p) s| <= CORE_UCS_BAND_RTOL max|theta| are converged. The roots are taken in order
 * (theta descending) while every one is converged, and the map is accepted once n_modes forward
 * criticals are found with at least one converged root beyond the last one used (so a cluster
 * is never cut), or once a converged Ritz value at or below zero follows the converged roots
 * (the positive spectrum is exhausted: a unit with few masses has fewer criticals, NaN as on the
 * dense path). Random starts come from a generator seeded by the stiffness index: a map does
 * not depend on how its stiffnesses are split among workers. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/fe.h"
#include "core/mem.h"
#include "core/ucs_int.h"

/* Fortran BLAS (every libblas provides it; LAPACKE has no BLAS entry points). */
extern void zgemv_(const char *trans,
                   const int *m,
                   const int *n,
                   const double complex *alpha,
                   const double complex *a,
                   const int *lda,
                   const double complex *x,
                   const int *incx,
                   const double complex *beta,
                   double complex *y,
                   const int *incy);

#define BLK 2 /* block size: double roots (file comment) */
/* Krylov columns at most: 8 per wanted critical (about half the positive roots are backward,
 * Lanczos needs ~2-3 columns per converged root) plus 64; the first Ritz check after
 * FIRST_CHECK applied columns, then every quarter more. */
#define BASIS_PER_MODE 8
#define BASIS_EXTRA    64
#define FIRST_CHECK    24
/* theta <= THETA_ZERO max|theta| is a massless direction (mu infinite), no root. */
#define THETA_ZERO 1e-12
/* A new column whose norm fell below this fraction by orthogonalization spans nothing new: an
 * invariant subspace, continued from a random vector. */
#define BREAKDOWN 1e-13

typedef struct bws {
    size_t n, kd, mcap, m, p; /* DOFs, half-bandwidth, basis capacity, columns, applied */
    double *L;                /* (kd + 1) x n: K(k) = L L^T, LAPACK's lower band layout */
    double *re;               /* 2 n: real and imaginary parts for the real triangular solves */
    double complex *V;        /* n x mcap, orthonormal */
    double complex *H;        /* mcap x mcap: C V(:, j) = sum_i H(i, j) V(:, i) */
    double complex *P;        /* packed Hermitian part of H(0:p, 0:p) */
    double complex *T;        /* mcap x mcap: its eigenvectors (ld mcap) */
    double *theta, *res;      /* mcap: Ritz values (ascending) and their residuals */
    double complex *w, *h;    /* n, mcap */
    core_ucs_root *roots;     /* mcap */
    double complex *qb;       /* 2 n: shapes for core_ucs_pick */
    uint64_t seed;
} bws;

static void bws_free(bws *b)
{
    core_free(b->L);
    core_free(b->re);
    core_free(b->V);
    core_free(b->H);
    core_free(b->T);
    core_free(b->P);
    core_free(b->theta);
    core_free(b->res);
    core_free(b->w);
    core_free(b->h);
    core_free(b->roots);
    core_free(b->qb);
}

static core_code bws_init(const core_ucs *u, bws *b, core_err *err)
{
    memset(b, 0, sizeof *b);
    b->n = u->n_dof;
    b->kd = u->kd;
    size_t cap = BASIS_PER_MODE * u->n_modes + BASIS_EXTRA;
    b->mcap = cap < b->n ? cap : b->n;
    size_t n = b->n, mc = b->mcap;
    if (n > INT32_MAX / 2 || mc > 46340)
        return core_err_set(err, CORE_E_LIMIT, "core_ucs_run_range",
                            "%zu DOFs exceed LAPACK's range.", n);
    b->L = core_malloc((b->kd + 1) * n * sizeof *b->L);
    b->re = core_malloc(2 * n * sizeof *b->re);
    b->V = core_malloc(n * mc * sizeof *b->V);
    b->H = core_malloc(mc * mc * sizeof *b->H);
    b->T = core_malloc(mc * mc * sizeof *b->T);
    b->P = core_malloc(mc * (mc + 1) / 2 * sizeof *b->P);
    b->theta = core_malloc(mc * sizeof *b->theta);
    b->res = core_malloc(mc * sizeof *b->res);
    b->w = core_malloc(n * sizeof *b->w);
    b->h = core_malloc(mc * sizeof *b->h);
    b->roots = core_malloc(mc * sizeof *b->roots);
    b->qb = core_malloc(2 * n * sizeof *b->qb);
    if (!b->L || !b->re || !b->V || !b->H || !b->T || !b->P || !b->theta || !b->res || !b->w ||
        !b->h || !b->roots || !b->qb)
        return core_err_set(err, CORE_E_NOMEM, "core_ucs_run_range", "Out of memory.");
    return CORE_OK;
}

/* y = (M - iG) x, band storage (core/fe.h: entry (i, j) at a[kd + i - j + j ld]). */
static void apply_b(const core_ucs *u, const double complex *x, double complex *y)
{
    size_t n = u->n_dof, kd = u->kd, ld = 2 * kd + 1;
    for (size_t i = 0; i < n; i++)
        y[i] = 0;
    for (size_t j = 0; j < n; j++) {
        size_t i0 = j > kd ? j - kd : 0, i1 = j + kd < n ? j + kd : n - 1;
        const double *mc = u->Mb + kd + j * ld - j, *gc = u->Gb + kd + j * ld - j;
        for (size_t i = i0; i <= i1; i++)
            y[i] += (mc[i] - I * gc[i]) * x[j];
    }
}

/* x = L^-T x (trans 'T') or L^-1 x ('N'), in place, x complex, L real. */
static void tri_solve(bws *b, char trans, double complex *x)
{
    size_t n = b->n;
    for (size_t i = 0; i < n; i++) {
        b->re[i] = creal(x[i]);
        b->re[n + i] = cimag(x[i]);
    }
    /* the diagonal is positive (dpbtrf succeeded): dtbtrs cannot fail */
    LAPACKE_dtbtrs(LAPACK_COL_MAJOR, 'L', trans, 'N', (lapack_int)n, (lapack_int)b->kd, 2, b->L,
                   (lapack_int)(b->kd + 1), b->re, (lapack_int)n);
    for (size_t i = 0; i < n; i++)
        x[i] = b->re[i] + I * b->re[n + i];
}

/* K(k) = K0 + k Kb into LAPACK's lower symmetric band layout and its Cholesky factor. */
static core_code factor(const core_ucs *u, size_t i, bws *b, core_err *err)
{
    size_t n = b->n, kd = b->kd, ld = 2 * kd + 1;
    for (size_t j = 0; j < n; j++)
        for (size_t d = 0; d <= kd; d++) {
            size_t g = kd + d + j * ld;
            b->L[d + j * (kd + 1)] = j + d < n ? u->K0b[g] + u->k[i] * u->Kbb[g] : 0.0;
        }
    lapack_int info = LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'L', (lapack_int)n, (lapack_int)kd, b->L,
                                     (lapack_int)(kd + 1));
    if (info > 0)
        return CORE_E_SINGULAR; /* the caller says so, or falls back to the dense path */
    if (info < 0)
        return core_err_set(err, CORE_E_INTERNAL, "dpbtrf", "Bad argument %d.", (int)-info);
    return CORE_OK;
}

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

static double vnorm(size_t n, const double complex *x)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
    return sqrt(s);
}

/* w -= V(:, 0:m) (V^H w), twice; the coefficients summed into hcol (m entries) if not NULL. */
static void orth(bws *b, double complex *w, double complex *hcol)
{
    int n = (int)b->n, m = (int)b->m, one = 1;
    const double complex z1 = 1, z0 = 0, zm1 = -1;
    if (m == 0)
        return;
    for (int pass = 0; pass < 2; pass++) {
        zgemv_("C", &n, &m, &z1, b->V, &n, w, &one, &z0, b->h, &one);
        zgemv_("N", &n, &m, &zm1, b->V, &n, b->h, &one, &z1, w, &one);
        for (int j = 0; hcol && j < m; j++)
            hcol[j] += b->h[j];
    }
}

/* Append w / |w| as column m (after orth); a random direction when w spans nothing new.
 * Returns |w| (0 for a random column). */
static double append(bws *b, double complex *w, double before)
{
    double beta = vnorm(b->n, w);
    int random = !(beta > BREAKDOWN * before);
    for (int tries = 0; random && tries < 3; tries++) {
        for (size_t i = 0; i < b->n; i++)
            w[i] = urand(&b->seed) + I * urand(&b->seed);
        orth(b, w, NULL);
        before = 1;
        beta = vnorm(b->n, w);
        if (beta > 1e-8 * sqrt((double)b->n))
            break;
    }
    for (size_t i = 0; i < b->n; i++)
        b->V[i + b->m * b->n] = w[i] / beta;
    b->m++;
    return random ? 0.0 : beta;
}

/* Ritz values and vectors of H(0:p, 0:p) and their residuals |H(p:m, 0:p) s|. */
static core_code ritz(bws *b, core_err *err)
{
    size_t p = b->p, mc = b->mcap;
    /* packed upper triangle of the Hermitian part; zhpev, not zheev: this machine's OpenBLAS
     * zgemv kernel with a strided x crashes inside zheev's blocked tridiagonalization (zlatrd,
     * from 32 columns on), zhpev's unblocked zhptrd does not use it */
    size_t e = 0;
    for (size_t j = 0; j < p; j++)
        for (size_t i = 0; i <= j; i++)
            b->P[e++] = 0.5 * (b->H[i + j * mc] + conj(b->H[j + i * mc]));
    lapack_int info = LAPACKE_zhpev(LAPACK_COL_MAJOR, 'V', 'U', (lapack_int)p, b->P, b->theta, b->T,
                                    (lapack_int)mc);
    if (info != 0)
        return core_err_set(err, CORE_E_NOCONV, "zhpev", "Ritz values did not converge (%d).",
                            (int)info);
    for (size_t k = 0; k < p; k++) {
        double s = 0;
        for (size_t r = p; r < b->m; r++) {
            double complex t = 0;
            for (size_t j = 0; j < p; j++)
                t += b->H[r + j * mc] * b->T[j + k * mc];
            s += creal(t * conj(t));
        }
        b->res[k] = sqrt(s);
    }
    return CORE_OK;
}

typedef struct shape_ctx {
    const core_ucs *u;
    bws *b;
} shape_ctx;

/* core_ucs_shape_fn: Q = L^-T V s_k in the original DOF order. */
static void band_shape(void *ctx, size_t col, double complex *q)
{
    shape_ctx *c = ctx;
    bws *b = c->b;
    int n = (int)b->n, p = (int)b->p, one = 1;
    const double complex z1 = 1, z0 = 0;
    zgemv_("N", &n, &p, &z1, b->V, &n, b->T + col * b->mcap, &one, &z0, b->w, &one);
    tri_solve(b, 'T', b->w);
    for (size_t d = 0; d < b->n; d++)
        q[d] = b->w[c->u->pos[d]];
}

/* The roots in order while converged; 1 when the map at stiffness i is complete. */
static int accept(core_ucs *u, size_t i, bws *b)
{
    double tmax = 0;
    for (size_t k = 0; k < b->p; k++)
        tmax = fmax(tmax, fabs(b->theta[k]));
    size_t nc = 0;
    int complete = b->p == b->n; /* the whole space: every Ritz pair is exact */
    for (size_t k = b->p; k-- > 0;) {
        if (b->res[k] > CORE_UCS_BAND_RTOL * tmax)
            break;
        if (!(b->theta[k] > THETA_ZERO * tmax)) {
            /* a converged Ritz value at or below 0 with every larger one converged: the
             * positive spectrum is exhausted (only massless or negative roots are left) */
            complete = 1;
            break;
        }
        b->roots[nc++] = (core_ucs_root){1.0 / b->theta[k], k};
    }
    for (size_t m = 0; m < u->n_modes; m++)
        u->crit[i * u->n_modes + m] = NAN;
    shape_ctx c = {u, b};
    size_t found, used = core_ucs_pick(u, i, b->roots, nc, b->qb, band_shape, &c, &found);
    return complete || (found == u->n_modes && used < nc);
}

static core_code solve_one(core_ucs *u, size_t i, bws *b, core_err *err)
{
    core_code rc = factor(u, i, b, err);
    if (rc == CORE_E_SINGULAR && u->M) /* AUTO keeps dense storage up to 1024 DOFs */
        return core_ucs_dense_one(u, i, err);
    if (rc == CORE_E_SINGULAR)
        return core_err_set(err, CORE_E_SINGULAR, "stiffness",
                            "The stiffness at k = %g N/m is not positive definite (the magnetic "
                            "pull outweighs the bearing springs): the banded map needs it so.",
                            u->k[i]);
    if (rc != CORE_OK)
        return rc;
    size_t n = b->n, mc = b->mcap;
    b->seed = 0x9e3779b97f4a7c15ULL ^ (uint64_t)(i + 1);
    b->m = b->p = 0;
    memset(b->H, 0, mc * mc * sizeof *b->H);
    for (int c = 0; c < BLK; c++) {
        for (size_t r = 0; r < n; r++)
            b->w[r] = urand(&b->seed) + I * urand(&b->seed);
        double before = vnorm(n, b->w);
        orth(b, b->w, NULL);
        append(b, b->w, before);
    }
    size_t next = FIRST_CHECK;
    while (b->p < b->m) {
        /* a column applied without room for its continuation would hide part of its
         * residual: stop at a full basis (unless it spans the whole space) */
        int full = b->m == mc && mc < n;
        if (!full) {
            double complex *w = b->w, *hcol = b->H + b->p * mc;
            memcpy(w, b->V + b->p * n, n * sizeof *w);
            tri_solve(b, 'T', w);
            apply_b(u, w, b->qb);
            memcpy(w, b->qb, n * sizeof *w);
            tri_solve(b, 'N', w);
            double before = vnorm(n, w);
            orth(b, w, hcol);
            if (b->m < mc) {
                size_t row = b->m;
                hcol[row] = append(b, w, before);
            }
            b->p++;
        }
        if (full || b->p >= next || b->p == b->m) {
            next = b->p + (b->p / 4 > BLK ? b->p / 4 : BLK);
            rc = ritz(b, err);
            if (rc != CORE_OK)
                return rc;
            if (accept(u, i, b))
                return CORE_OK;
            if (full)
                break;
        }
    }
    return core_err_set(err, CORE_E_NOCONV, "core_ucs_run_range",
                        "The banded critical-speed solve did not converge at k = %g N/m within %zu "
                        "Krylov vectors.",
                        u->k[i], mc);
}

core_code core_ucs_band_run(
    core_ucs *u, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    bws b;
    core_code rc = bws_init(u, &b, err);
    for (size_t i = i0; i < i1 && rc == CORE_OK; i++) {
        rc = solve_one(u, i, &b, err);
        if (rc == CORE_OK && progress && progress(ctx, (double)(i + 1 - i0) / (double)(i1 - i0)))
            rc = core_err_set(err, CORE_E_CANCELLED, "core_ucs_run_range", "Cancelled.");
    }
    bws_free(&b);
    return rc;
}

/* core/ucs.c — undamped critical speed map (core/ucs.h, MODEL §3). */
#include "core/ucs.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/condense.h"
#include "core/fe.h"
#include "core/mem.h"
#include "core/ucs_int.h"

/* A root mu = alpha / beta counts as real when |Im mu| <= MU_IMAG_RTOL |mu|: the pencil is
 * Hermitian, so its finite roots are real up to rounding (zggev does not know that). */
#define MU_IMAG_RTOL 1e-7
/* |beta| <= BETA_ATOL max|beta| marks an infinite root (a DOF without inertia left). */
#define BETA_ATOL 1e-13
/* Roots within this relative distance form one cluster (a forward and a backward mode with
 * the same frequency: gyroscopics do not act on it, any mix of the two is an eigenvector). */
#define CLUSTER_RTOL 1e-8

static void free_band(core_ucs *u)
{
    core_free(u->Mb);
    core_free(u->Gb);
    core_free(u->K0b);
    core_free(u->Kbb);
    core_free(u->pos);
    u->Mb = u->Gb = u->K0b = u->Kbb = NULL;
    u->pos = NULL;
}

const double *core_ucs_export_stiffness(const core_ucs *u, size_t i)
{
    return u && i < u->n_k ? u->crit + i * u->n_modes : NULL;
}

core_code
core_ucs_import_stiffness(core_ucs *u, size_t i, const double *crit, size_t n_modes, core_err *err)
{
    if (!u || !crit)
        return core_err_set(err, CORE_E_INVALID, __func__, "missing argument");
    if (i >= u->n_k || n_modes != u->n_modes)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "stiffness %zu of %zu modes does not fit [0, %zu) x %zu modes", i,
                            n_modes, u->n_k, u->n_modes);
    memcpy(u->crit + i * n_modes, crit, n_modes * sizeof *crit);
    return CORE_OK;
}

void core_ucs_destroy(core_ucs *u)
{
    if (!u)
        return;
    core_free(u->k);
    core_free(u->crit);
    core_free(u->M);
    core_free(u->G);
    core_free(u->K0);
    core_free(u->Kb);
    core_free(u->massless);
    free_band(u);
    core_free(u);
}

/* unit with bearing springs k (isotropic, no c, no m, no table) and no structural damping. */
/* unit with bearing springs k (isotropic, no c, no m, no table) and no structural damping,
 * assembled into the storage the map keeps (first: decides it, M, G and K0; else Kb). */
static core_code assemble_with(
    const core_unit *unit, core_bearing *brg, double k, core_ucs *u, int first, core_err *err)
{
    core_unit v = *unit;
    for (size_t b = 0; b < unit->n_bearings; b++) {
        brg[b] = unit->bearings[b];
        memset(&brg[b].coef, 0, sizeof brg[b].coef);
        brg[b].coef.k[0][0] = brg[b].coef.k[1][1] = k;
        brg[b].n_table = 0;
        brg[b].table = NULL;
        brg[b].geometry = NULL;
    }
    v.bearings = brg;
    v.damping_mass = v.damping_stiffness = 0.0;
    core_model *m = NULL;
    core_code rc = core_model_create(&v, &m, err);
    if (rc != CORE_OK)
        return rc;
    if (first) {
        size_t n = u->n_dof = core_model_n_dof(m);
        u->n_nodes = core_model_n_nodes(m);
        int autos = u->solver == CORE_EIG_AUTO;
        int band = u->solver == CORE_EIG_BANDED || (autos && n >= CORE_UCS_AUTO_MIN_DOF);
        int dense = u->solver == CORE_EIG_DENSE || (autos && n <= CORE_UCS_DENSE_MAX_DOF);
        int ok = 1;
        if (dense) {
            u->M = core_malloc(n * n * sizeof *u->M);
            u->G = core_malloc(n * n * sizeof *u->G);
            u->K0 = core_malloc(n * n * sizeof *u->K0);
            u->Kb = core_malloc(n * n * sizeof *u->Kb);
            u->massless = core_malloc(n);
            ok = u->M && u->G && u->K0 && u->Kb && u->massless;
        }
        if (band) {
            u->kd = core_model_band_kd(m);
            size_t nb = (2 * u->kd + 1) * n;
            u->Mb = core_malloc(nb * sizeof *u->Mb);
            u->Gb = core_malloc(nb * sizeof *u->Gb);
            u->K0b = core_malloc(nb * sizeof *u->K0b);
            u->Kbb = core_malloc(nb * sizeof *u->Kbb);
            u->pos = core_malloc(n * sizeof *u->pos);
            ok = ok && u->Mb && u->Gb && u->K0b && u->Kbb && u->pos;
        }
        if (!ok) {
            core_model_destroy(m);
            return core_err_set(err, CORE_E_NOMEM, "core_ucs_create", "Out of memory.");
        }
        if (band)
            core_model_band_order(m, u->pos);
        if (dense)
            u->n_massless = core_model_massless_dofs(m, u->massless);
    }
    if (u->M)
        rc = core_model_assemble(m, 0.0, first ? u->M : NULL, NULL, first ? u->G : NULL,
                                 first ? u->K0 : u->Kb, err);
    if (rc == CORE_OK && u->Mb)
        rc = core_model_assemble_band(m, 0.0, first ? u->Mb : NULL, NULL, first ? u->Gb : NULL,
                                      first ? u->K0b : u->Kbb, err);
    core_model_destroy(m);
    return rc;
}

/* 1 when the band-stored matrix (core/fe.h layout) is symmetric to rounding: the banded map's
 * Hermitian pencil (core/ucs_band.c) needs it; a tangential pull stiffness is skew. */
static int band_symmetric(size_t n, size_t kd, const double *a)
{
    size_t ld = 2 * kd + 1;
    double amax = 0, dmax = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t d = 1; d <= kd && j + d < n; d++) {
            double lo = a[kd + d + j * ld], up = a[kd - d + (j + d) * ld]; /* (j+d, j), (j, j+d) */
            amax = fmax(amax, fmax(fabs(lo), fabs(up)));
            dmax = fmax(dmax, fabs(lo - up));
        }
    for (size_t j = 0; j < n; j++)
        amax = fmax(amax, fabs(a[kd + j * ld]));
    return dmax <= 1e-13 * amax;
}

core_code core_ucs_create(const core_unit *unit,
                          const double *k,
                          size_t n_k,
                          size_t n_modes,
                          core_ucs **out,
                          core_err *err)
{
    return core_ucs_create_solver(unit, k, n_k, n_modes, CORE_EIG_AUTO, out, err);
}

core_code core_ucs_create_solver(const core_unit *unit,
                                 const double *k,
                                 size_t n_k,
                                 size_t n_modes,
                                 core_eig_solver solver,
                                 core_ucs **out,
                                 core_err *err)
{
    if (!out || !unit || !k || n_k == 0 || n_modes == 0)
        return core_err_set(err, CORE_E_INVALID, __func__, "Missing unit, stiffnesses or modes.");
    *out = NULL;
    for (size_t i = 0; i < n_k; i++)
        if (!isfinite(k[i]) || k[i] <= 0)
            return core_err_set(err, CORE_E_INVALID, "stiffness",
                                "Stiffness %zu must be a positive finite number.", i);
    if (n_k > SIZE_MAX / sizeof(double) / n_modes)
        return core_err_set(err, CORE_E_LIMIT, __func__, "Too many stiffnesses.");
    core_ucs *u = core_calloc(1, sizeof *u);
    core_bearing *brg = core_calloc(unit->n_bearings ? unit->n_bearings : 1, sizeof *brg);
    core_code rc = CORE_OK;
    if (!u || !brg) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto fail;
    }
    u->n_k = n_k;
    u->n_modes = n_modes;
    u->solver = solver;
    u->k = core_malloc(n_k * sizeof *u->k);
    u->crit = core_malloc(n_k * n_modes * sizeof *u->crit);
    if (!u->k || !u->crit) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto fail;
    }
    memcpy(u->k, k, n_k * sizeof *k);
    for (size_t i = 0; i < n_k * n_modes; i++)
        u->crit[i] = NAN;
    rc = assemble_with(unit, brg, 0.0, u, 1, err);
    if (rc == CORE_OK && u->M && u->n_dof > 46340)
        rc = core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs exceed LAPACK's range.", u->n_dof);
    if (rc == CORE_OK)
        rc = assemble_with(unit, brg, 1.0, u, 0, err);
    if (rc != CORE_OK)
        goto fail;
    for (size_t i = 0; u->M && i < u->n_dof * u->n_dof; i++)
        u->Kb[i] -= u->K0[i];
    for (size_t i = 0; u->Mb && i < (2 * u->kd + 1) * u->n_dof; i++)
        u->Kbb[i] -= u->K0b[i];
    if (u->Mb && !band_symmetric(u->n_dof, u->kd, u->K0b)) {
        if (!u->M) {
            rc = core_err_set(err, CORE_E_INVALID, __func__,
                              "The banded map needs a symmetric stiffness; the magnetic pull's "
                              "tangential stiffness (or a cross-coupled support) makes it "
                              "non-symmetric: the dense map takes at most %d DOFs.",
                              CORE_UCS_DENSE_MAX_DOF);
            goto fail;
        }
        free_band(u); /* AUTO: the dense map */
    }
    u->solver = u->Mb ? CORE_EIG_BANDED : CORE_EIG_DENSE;
    core_free(brg);
    *out = u;
    return CORE_OK;
fail:
    core_free(brg);
    core_ucs_destroy(u);
    return rc;
}

/* Per-call scratch (STYLE M5: disjoint ranges on different threads). */
typedef struct ws {
    size_t n, nm;             /* all DOFs, masters */
    core_condense *cd;        /* NULL without massless DOFs */
    double *K, *Kr, *Mr, *Gr; /* n^2, nm^2 x 3 */
    double complex *A, *B, *alpha, *beta, *V, *q;
} ws;

static void ws_free(ws *w)
{
    core_condense_destroy(w->cd);
    core_free(w->K);
    core_free(w->Kr);
    core_free(w->Mr);
    core_free(w->Gr);
    core_free(w->A);
    core_free(w->B);
    core_free(w->alpha);
    core_free(w->beta);
    core_free(w->V);
    core_free(w->q);
}

static core_code ws_init(const core_ucs *u, ws *w, core_err *err)
{
    memset(w, 0, sizeof *w);
    w->n = u->n_dof;
    w->nm = u->n_dof - u->n_massless;
    if (w->nm == 0)
        return core_err_set(err, CORE_E_INVALID, "core_ucs_run_range", "The unit has no mass.");
    if (u->n_massless) {
        core_code rc = core_condense_create(w->n, u->massless, &w->cd, err);
        if (rc != CORE_OK)
            return rc;
    }
    size_t nn = w->n * w->n, mm = w->nm * w->nm;
    w->K = core_malloc(nn * sizeof *w->K);
    w->Kr = core_malloc(mm * sizeof *w->Kr);
    w->Mr = core_malloc(mm * sizeof *w->Mr);
    w->Gr = core_malloc(mm * sizeof *w->Gr);
    w->A = core_malloc(mm * sizeof *w->A);
    w->B = core_malloc(mm * sizeof *w->B);
    w->alpha = core_malloc(w->nm * sizeof *w->alpha);
    w->beta = core_malloc(w->nm * sizeof *w->beta);
    w->V = core_malloc(mm * sizeof *w->V);
    w->q = core_malloc(2 * w->n * sizeof *w->q);
    if (!w->K || !w->Kr || !w->Mr || !w->Gr || !w->A || !w->B || !w->alpha || !w->beta || !w->V ||
        !w->q)
        return core_err_set(err, CORE_E_NOMEM, "core_ucs_run_range", "Out of memory.");
    return CORE_OK;
}

/* Full-DOF shape of reduced vector v (nm) into q (n): q = T v. */
static void expand(const ws *w, const double complex *v, double complex *q)
{
    if (!w->cd) {
        memcpy(q, v, w->n * sizeof *q);
        return;
    }
    const double *T = core_condense_transform(w->cd);
    for (size_t i = 0; i < w->n; i++)
        q[i] = 0;
    for (size_t j = 0; j < w->nm; j++)
        for (size_t i = 0; i < w->n; i++)
            q[i] += T[i + j * w->n] * v[j];
}

/* Largest forward share over the span of the c (1 or 2) shapes q[0..c): the maximum of
 * sum|X + iY|^2 / (2 sum(|X|^2 + |Y|^2)) over the shaft nodes — the generalized Rayleigh
 * quotient of two Hermitian c x c matrices, in closed form for c = 2. *second gets the
 * smaller root for c = 2 (else 0). */
static double forward_share(const double complex *const *q, int c, size_t n_nodes, double *second)
{
    double complex a[2][2] = {{0}}, b[2][2] = {{0}};
    for (size_t nd = 0; nd < n_nodes; nd++) {
        double complex f[2], x[2], y[2];
        for (int r = 0; r < c; r++) {
            x[r] = q[r][core_dof(nd, CORE_DOF_X)];
            y[r] = q[r][core_dof(nd, CORE_DOF_Y)];
            f[r] = x[r] + I * y[r];
        }
        for (int r = 0; r < c; r++)
            for (int s = 0; s < c; s++) {
                a[r][s] += conj(f[r]) * f[s];
                b[r][s] += 2.0 * (conj(x[r]) * x[s] + conj(y[r]) * y[s]);
            }
    }
    *second = 0;
    if (c == 1)
        return creal(b[0][0]) > 0 ? creal(a[0][0]) / creal(b[0][0]) : 0;
    /* det(a - l b) = 0: p l^2 - s l + t = 0 */
    double a11 = creal(a[0][0]), a22 = creal(a[1][1]), b11 = creal(b[0][0]), b22 = creal(b[1][1]);
    double p = b11 * b22 - creal(b[0][1] * conj(b[0][1]));
    double s = a11 * b22 + a22 * b11 - 2.0 * creal(a[0][1] * conj(b[0][1]));
    double t = a11 * a22 - creal(a[0][1] * conj(a[0][1]));
    if (!(p > 0))
        return 0;
    double disc = s * s - 4.0 * p * t;
    double r = sqrt(disc > 0 ? disc : 0);
    *second = (s - r) / (2.0 * p);
    return (s + r) / (2.0 * p);
}

typedef core_ucs_root root;

static int root_cmp(const void *a, const void *b)
{
    double x = ((const root *)a)->mu, y = ((const root *)b)->mu;
    return (x > y) - (x < y);
}

size_t core_ucs_pick(core_ucs *u,
                     size_t i,
                     const core_ucs_root *roots,
                     size_t nr,
                     double complex *qb,
                     core_ucs_shape_fn shape,
                     void *ctx,
                     size_t *found_out)
{
    size_t n = u->n_dof, found = 0, j = 0;
    while (j < nr && found < u->n_modes) {
        size_t c = 1;
        while (j + c < nr && c < 2 && roots[j + c].mu - roots[j].mu <= CLUSTER_RTOL * roots[j].mu)
            c++;
        const double complex *q[2] = {qb, qb + n};
        for (size_t r = 0; r < c; r++)
            shape(ctx, roots[j + r].col, qb + r * n);
        double second;
        double first = forward_share(q, (int)c, u->n_nodes, &second);
        int n_fwd = (first > 0.5) + (c == 2 && second > 0.5);
        for (int r = 0; r < n_fwd && found < u->n_modes; r++)
            u->crit[i * u->n_modes + found++] = sqrt(roots[j + (size_t)r].mu);
        j += c;
    }
    *found_out = found;
    return j;
}

/* core_ucs_shape_fn of the dense path: column col of the condensed eigenvectors, expanded. */
static void dense_shape(void *ctx, size_t col, double complex *q)
{
    const ws *w = ctx;
    expand(w, w->V + col * w->nm, q);
}

static core_code solve_one(core_ucs *u, size_t i, ws *w, root *roots, core_err *err)
{
    size_t n = w->n, nm = w->nm, nn = n * n;
    for (size_t e = 0; e < nn; e++)
        w->K[e] = u->K0[e] + u->k[i] * u->Kb[e];
    const double *Kr = w->K, *Mr = u->M, *Gr = u->G;
    if (w->cd) {
        core_code rc = core_condense_stiffness(w->cd, w->K, w->Kr, err);
        if (rc == CORE_OK)
            rc = core_condense_apply(w->cd, u->M, w->Mr, err);
        if (rc == CORE_OK)
            rc = core_condense_apply(w->cd, u->G, w->Gr, err);
        if (rc != CORE_OK)
            return rc;
        Kr = w->Kr;
        Mr = w->Mr;
        Gr = w->Gr;
    }
    for (size_t e = 0; e < nm * nm; e++) {
        w->A[e] = Kr[e];
        w->B[e] = Mr[e] - I * Gr[e];
    }
    lapack_int info =
        LAPACKE_zggev(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)nm, w->A, (lapack_int)nm, w->B,
                      (lapack_int)nm, w->alpha, w->beta, NULL, 1, w->V, (lapack_int)nm);
    if (info > 0)
        return core_err_set(err, CORE_E_NOCONV, "zggev", "No convergence at k = %g N/m.", u->k[i]);
    if (info < 0)
        return core_err_set(err, CORE_E_INTERNAL, "zggev", "Bad argument %d.", (int)-info);
    double bmax = 0;
    for (size_t j = 0; j < nm; j++)
        bmax = fmax(bmax, cabs(w->beta[j]));
    size_t nr = 0;
    for (size_t j = 0; j < nm; j++) {
        if (cabs(w->beta[j]) <= BETA_ATOL * bmax)
            continue;
        double complex mu = w->alpha[j] / w->beta[j];
        if (creal(mu) > 0 && fabs(cimag(mu)) <= MU_IMAG_RTOL * cabs(mu))
            roots[nr++] = (root){creal(mu), j};
    }
    qsort(roots, nr, sizeof *roots, root_cmp);
    size_t found;
    core_ucs_pick(u, i, roots, nr, w->q, dense_shape, w, &found);
    return CORE_OK;
}

core_code core_ucs_dense_one(core_ucs *u, size_t i, core_err *err)
{
    ws w;
    core_code rc = ws_init(u, &w, err);
    root *roots = core_malloc((w.nm ? w.nm : 1) * sizeof *roots);
    if (rc == CORE_OK && !roots)
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    if (rc == CORE_OK)
        rc = solve_one(u, i, &w, roots, err);
    core_free(roots);
    ws_free(&w);
    return rc;
}

core_code core_ucs_run_range(
    core_ucs *u, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    if (!u || i0 > i1 || i1 > u->n_k)
        return core_err_set(err, CORE_E_DIM, __func__, "Stiffness range [%zu, %zu) out of range.",
                            i0, i1);
    if (i0 == i1)
        return CORE_OK;
    if (u->solver == CORE_EIG_BANDED)
        return core_ucs_band_run(u, i0, i1, progress, ctx, err);
    ws w;
    core_code rc = ws_init(u, &w, err);
    root *roots = core_malloc((w.nm ? w.nm : 1) * sizeof *roots);
    if (rc == CORE_OK && !roots)
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    for (size_t i = i0; i < i1 && rc == CORE_OK; i++) {
        rc = solve_one(u, i, &w, roots, err);
        if (rc == CORE_OK && progress && progress(ctx, (double)(i + 1 - i0) / (double)(i1 - i0)))
            rc = core_err_set(err, CORE_E_CANCELLED, __func__, "Cancelled.");
    }
    core_free(roots);
    ws_free(&w);
    return rc;
}

size_t core_ucs_n_stiffness(const core_ucs *u)
{
    return u->n_k;
}

size_t core_ucs_n_modes(const core_ucs *u)
{
    return u->n_modes;
}

double core_ucs_stiffness(const core_ucs *u, size_t i)
{
    return i < u->n_k ? u->k[i] : NAN;
}

double core_ucs_critical(const core_ucs *u, size_t i, size_t mode)
{
    return i < u->n_k && mode < u->n_modes ? u->crit[i * u->n_modes + mode] : NAN;
}

core_eig_solver core_ucs_solver(const core_ucs *u)
{
    return u->solver;
}

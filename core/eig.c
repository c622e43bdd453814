/* core/eig.c — state-space eigen-analysis and whirl classification (MODEL §3, docs/API.md "modal").
 *
 * Regular M: dgeev on A = [[0, I], [-M^-1 K, -M^-1 D]], D = C + omega G (M^-1 by dgetrf/dgetrs
 * straight into A's lower block rows). M with exactly zero rows/columns (massless DOFs), or M
 * singular in dgetrf: dggev on the pencil A s = lambda B s, A = [[0, I], [-K, -D]],
 * B = [[I, 0], [0, M]], first made dimensionless (velocity scaled by sigma = sqrt(|K|/|M|), the
 * lower block row by 1/|M|, |.| = largest entry) so that both blocks are O(1) and the infinite
 * roots are told apart from the finite ones by one relative test (CORE_EIG_INF_RTOL).
 *
 * Degenerate pairs (roots equal to CORE_EIG_DEGEN_RTOL): with a, b spanning the eigenspace and
 * v = c1 a + c2 b, the orbit's angular momentum summed over the nodes is
 *   h(v) = sum_n -Im(conj(X_n) Y_n) = c^H W c,
 *   W_pq = sum_n (i/2) (conj(X_pn) Y_qn - conj(Y_pn) X_qn)   (Hermitian),
 * and the amplitude sum_n |X_n|^2 + |Y_n|^2 = c^H N c. The stationary points of h / amplitude
 * are W c = mu N c; the largest mu (+1/2 for a circle) gives the forward circular mode, the
 * smallest the backward one. Translations of all nodes are used (nodes of small translation
 * weigh little by construction); for a pure tilting eigenspace (translations below
 * CORE_EIG_TILT_RTOL times the rotations) the slope vectors (ry, -rx) take their place. */
#include "core/eig.h"

#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/const.h"
#include "core/eig_int.h"
#include "core/mem.h"

typedef struct cand {
    double complex lambda;
    size_t col;                 /* column of the real part in VR; imaginary part in col + 1 */
    const double complex *zvec; /* banded solver: the displacement vector (else NULL) */
} cand;

struct core_eig_ws {
    const core_model *model; /* NULL for core_eig_ws_create_n */
    size_t n, n2;
    double *M, *C, *G, *K; /* assembled matrices (model workspaces only) */
    double *D;             /* C + omega G */
    double *Mlu;           /* LU factors of M */
    lapack_int *ipiv;
    double *A, *B, *VR;     /* n2 x n2 */
    double *wr, *wi, *beta; /* n2 */
    double *work;
    lapack_int lwork;
    cand *cands;            /* n2 (banded: n_cands) */
    double complex *vtmp;   /* 3 n: partner of a split pair beyond the cut, split results */
    core_eig_solver solver; /* DENSE or BANDED */
    core_eigb_ws *bws;      /* BANDED: the band workspace (no dense arrays then) */
    int is_auto;            /* AUTO chose BANDED: fall back to dense where banded cannot */
    core_eig_ws *fallback;  /* the dense workspace of that fallback, made on first use */
    size_t n_cands;
};

typedef struct modes_alloc {
    core_modes pub; /* first member: core_modes_destroy casts back */
    double complex *shapes;
    double *ratios;
} modes_alloc;

const char *core_eig_solver_name(core_eig_solver s)
{
    switch (s) {
    case CORE_EIG_AUTO:
        return "auto";
    case CORE_EIG_DENSE:
        return "dense";
    case CORE_EIG_BANDED:
        return "banded";
    }
    return "auto";
}

const char *core_whirl_name(core_whirl w)
{
    switch (w) {
    case CORE_WHIRL_FORWARD:
        return "forward";
    case CORE_WHIRL_BACKWARD:
        return "backward";
    case CORE_WHIRL_MIXED:
        return "mixed";
    case CORE_WHIRL_PLANAR:
        return "planar";
    }
    return "mixed";
}

double core_whirl_ratio(double complex X, double complex Y)
{
    double a =
        creal(X) * creal(X) + cimag(X) * cimag(X) + creal(Y) * creal(Y) + cimag(Y) * cimag(Y);
    if (!(a > 0))
        return 0;
    double r = 2 * (-cimag(conj(X) * Y)) / a;
    /* roundoff can overshoot the Cauchy-Schwarz bound by an ulp */
    return r > 1 ? 1 : (r < -1 ? -1 : r);
}

double core_mac_norm(size_t n, const double complex *a)
{
    double aa = 0;
    for (size_t i = 0; i < n; i++)
        aa += creal(a[i]) * creal(a[i]) + cimag(a[i]) * cimag(a[i]);
    return aa;
}

double
core_mac_normed(size_t n, const double complex *a, const double complex *b, double aa, double bb)
{
    if (!(aa > 0) || !(bb > 0))
        return 0;
    double complex ab = 0;
    for (size_t i = 0; i < n; i++)
        ab += conj(a[i]) * b[i];
    double m = (creal(ab) * creal(ab) + cimag(ab) * cimag(ab)) / (aa * bb);
    return m > 1 ? 1 : m;
}

double core_mac(size_t n, const double complex *a, const double complex *b)
{
    return core_mac_normed(n, a, b, core_mac_norm(n, a), core_mac_norm(n, b));
}

void core_modes_bind(core_modes *m,
                     size_t n_dof,
                     size_t n_nodes,
                     size_t max_modes,
                     core_mode *modes,
                     double complex *shapes,
                     double *ratios,
                     double complex *overdamped)
{
    memset(m, 0, sizeof *m);
    m->n_dof = n_dof;
    m->n_nodes = n_nodes;
    m->max_modes = max_modes;
    m->modes = modes;
    m->overdamped = overdamped;
    m->stable = 1;
    for (size_t i = 0; i < max_modes; i++) {
        memset(&modes[i], 0, sizeof modes[i]);
        modes[i].shape = shapes + i * n_dof;
        modes[i].node_whirl_ratio = ratios + i * n_nodes;
    }
}

core_modes *core_modes_create(size_t n_dof, size_t n_nodes, size_t max_modes, core_err *err)
{
    modes_alloc *ma = NULL;
    core_mode *modes = NULL;
    double complex *shapes = NULL, *over = NULL;
    double *ratios = NULL;
    if (n_dof == 0 || n_nodes == 0 || n_dof > SIZE_MAX / 64 || max_modes > SIZE_MAX / 64 / n_dof) {
        core_err_set(err, CORE_E_LIMIT, __func__, "modes of %zu DOFs x %zu modes are too large",
                     n_dof, max_modes);
        return NULL;
    }
    ma = core_calloc(1, sizeof *ma);
    modes = core_calloc(max_modes, sizeof *modes);
    shapes = core_calloc(max_modes * n_dof, sizeof *shapes);
    ratios = core_calloc(max_modes * n_nodes, sizeof *ratios);
    over = core_calloc(2 * n_dof, sizeof *over);
    if (!ma || !modes || !shapes || !ratios || !over) {
        core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for %zu modes of %zu DOFs",
                     max_modes, n_dof);
        goto fail;
    }
    core_modes_bind(&ma->pub, n_dof, n_nodes, max_modes, modes, shapes, ratios, over);
    ma->shapes = shapes;
    ma->ratios = ratios;
    return &ma->pub;
fail:
    core_free(over);
    core_free(ratios);
    core_free(shapes);
    core_free(modes);
    core_free(ma);
    return NULL;
}

void core_modes_destroy(core_modes *modes)
{
    if (!modes)
        return;
    modes_alloc *ma = (modes_alloc *)modes;
    core_free(ma->pub.overdamped);
    core_free(ma->ratios);
    core_free(ma->shapes);
    core_free(ma->pub.modes);
    core_free(ma);
}

core_code core_modes_copy(core_modes *dst, const core_modes *src, core_err *err)
{
    if (!dst || !src || dst->n_dof != src->n_dof || dst->n_nodes != src->n_nodes ||
        dst->max_modes < src->n_modes)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "destination modes do not match the source's size");
    for (size_t i = 0; i < src->n_modes; i++) {
        double complex *shape = dst->modes[i].shape;
        double *ratio = dst->modes[i].node_whirl_ratio;
        dst->modes[i] = src->modes[i];
        dst->modes[i].shape = shape;
        dst->modes[i].node_whirl_ratio = ratio;
        memcpy(shape, src->modes[i].shape, src->n_dof * sizeof *shape);
        memcpy(ratio, src->modes[i].node_whirl_ratio, src->n_nodes * sizeof *ratio);
    }
    if (src->n_overdamped)
        memcpy(dst->overdamped, src->overdamped, src->n_overdamped * sizeof *dst->overdamped);
    dst->omega = src->omega;
    dst->n_modes = src->n_modes;
    dst->n_overdamped = src->n_overdamped;
    dst->stable = src->stable;
    dst->max_real = src->max_real;
    dst->solver = src->solver;
    return CORE_OK;
}

/* ---- workspace ----------------------------------------------------------------------- */

void core_eig_ws_destroy(core_eig_ws *ws)
{
    if (!ws)
        return;
    core_eigb_ws_destroy(ws->bws);
    core_eig_ws_destroy(ws->fallback);
    core_free(ws->vtmp);
    core_free(ws->cands);
    core_free(ws->work);
    core_free(ws->beta);
    core_free(ws->wi);
    core_free(ws->wr);
    core_free(ws->VR);
    core_free(ws->B);
    core_free(ws->A);
    core_free(ws->ipiv);
    core_free(ws->Mlu);
    core_free(ws->D);
    core_free(ws->K);
    core_free(ws->G);
    core_free(ws->C);
    core_free(ws->M);
    core_free(ws);
}

core_eig_ws *core_eig_ws_create_n(size_t n_dof, core_err *err)
{
    core_eig_ws *ws = NULL;
    if (n_dof == 0 || n_dof > INT_MAX / 2 || (size_t)(2 * n_dof) > SIZE_MAX / sizeof(double) ||
        (2 * n_dof) > SIZE_MAX / sizeof(double) / (2 * n_dof)) {
        core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs are too many for the eigen-solver",
                     n_dof);
        return NULL;
    }
    size_t n = n_dof, n2 = 2 * n_dof;
    ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto nomem;
    ws->n = n;
    ws->n2 = n2;
    ws->D = core_malloc(n * n * sizeof *ws->D);
    ws->Mlu = core_malloc(n * n * sizeof *ws->Mlu);
    ws->ipiv = core_malloc(n * sizeof *ws->ipiv);
    ws->A = core_malloc(n2 * n2 * sizeof *ws->A);
    ws->B = core_malloc(n2 * n2 * sizeof *ws->B);
    ws->VR = core_malloc(n2 * n2 * sizeof *ws->VR);
    ws->wr = core_malloc(n2 * sizeof *ws->wr);
    ws->wi = core_malloc(n2 * sizeof *ws->wi);
    ws->beta = core_malloc(n2 * sizeof *ws->beta);
    ws->cands = core_malloc(n2 * sizeof *ws->cands);
    ws->vtmp = core_malloc(3 * n * sizeof *ws->vtmp);
    if (!ws->D || !ws->Mlu || !ws->ipiv || !ws->A || !ws->B || !ws->VR || !ws->wr || !ws->wi ||
        !ws->beta || !ws->cands || !ws->vtmp)
        goto nomem;

    /* lwork queries, once (STYLE M3): the larger of dgeev's and dggev's optimum. */
    lapack_int ln2 = (lapack_int)n2;
    double q1 = 0, q2 = 0;
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', ln2, ws->A, ln2, ws->wr,
                                         ws->wi, NULL, 1, ws->VR, ln2, &q1, -1);
    if (info != 0) {
        core_err_set(err, CORE_E_INTERNAL, __func__, "dgeev workspace query failed (info %d)",
                     (int)info);
        goto fail;
    }
    info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'V', ln2, ws->A, ln2, ws->B, ln2, ws->wr,
                              ws->wi, ws->beta, NULL, 1, ws->VR, ln2, &q2, -1);
    if (info != 0) {
        core_err_set(err, CORE_E_INTERNAL, __func__, "dggev workspace query failed (info %d)",
                     (int)info);
        goto fail;
    }
    double q = q1 > q2 ? q1 : q2;
    if (q < 8.0 * (double)n2)
        q = 8.0 * (double)n2;
    if (q > (double)INT_MAX) {
        core_err_set(err, CORE_E_LIMIT, __func__, "LAPACK workspace too large");
        goto fail;
    }
    ws->lwork = (lapack_int)q;
    ws->work = core_malloc((size_t)ws->lwork * sizeof *ws->work);
    if (!ws->work)
        goto nomem;
    return ws;
nomem:
    core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for the eigen-solver workspace");
fail:
    core_eig_ws_destroy(ws);
    return NULL;
}

core_eig_ws *core_eig_ws_create(const core_model *model, core_err *err)
{
    if (!model) {
        core_err_set(err, CORE_E_INVALID, __func__, "no model");
        return NULL;
    }
    size_t n = core_model_n_dof(model);
    core_eig_ws *ws = core_eig_ws_create_n(n, err);
    if (!ws)
        return NULL;
    ws->M = core_malloc(n * n * sizeof *ws->M);
    ws->C = core_malloc(n * n * sizeof *ws->C);
    ws->G = core_malloc(n * n * sizeof *ws->G);
    ws->K = core_malloc(n * n * sizeof *ws->K);
    if (!ws->M || !ws->C || !ws->G || !ws->K) {
        core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for the assembled matrices");
        core_eig_ws_destroy(ws);
        return NULL;
    }
    ws->model = model;
    ws->solver = CORE_EIG_DENSE;
    return ws;
}

core_eig_solver core_eig_solver_auto(const core_model *model, core_eig_solver requested)
{
    if (requested != CORE_EIG_AUTO)
        return requested;
    return core_model_n_dof(model) >= CORE_EIG_AUTO_MIN_DOF ? CORE_EIG_BANDED : CORE_EIG_DENSE;
}

core_eig_ws *
core_eig_ws_create_solver(const core_model *model, core_eig_solver solver, core_err *err)
{
    if (!model) {
        core_err_set(err, CORE_E_INVALID, __func__, "no model");
        return NULL;
    }
    if (core_eig_solver_auto(model, solver) == CORE_EIG_DENSE)
        return core_eig_ws_create(model, err);
    size_t n = core_model_n_dof(model);
    core_eig_ws *ws = core_calloc(1, sizeof *ws);
    if (!ws) {
        core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for the eigen-solver workspace");
        return NULL;
    }
    ws->model = model;
    ws->solver = CORE_EIG_BANDED;
    ws->is_auto = solver == CORE_EIG_AUTO;
    ws->n = n;
    ws->n2 = 2 * n;
    ws->vtmp = core_malloc(3 * n * sizeof *ws->vtmp);
    ws->bws = core_eigb_ws_create(model, err);
    if (!ws->vtmp || !ws->bws) {
        if (!ws->vtmp)
            core_err_set(err, CORE_E_NOMEM, __func__,
                         "out of memory for the eigen-solver workspace");
        core_eig_ws_destroy(ws);
        return NULL;
    }
    return ws;
}

core_eig_solver core_eig_ws_solver(const core_eig_ws *ws)
{
    return ws->solver;
}

/* ---- helpers ------------------------------------------------------------------------- */

static core_code check_finite(size_t n, const double *a, const char *name, core_err *err)
{
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            if (!isfinite(a[i + j * n]))
                return core_err_set(err, CORE_E_NONFINITE, name,
                                    "matrix %s has a non-finite entry at (%zu, %zu)", name, i, j);
    return CORE_OK;
}

static double max_abs(size_t count, const double *a)
{
    double m = 0;
    for (size_t i = 0; i < count; i++)
        if (fabs(a[i]) > m)
            m = fabs(a[i]);
    return m;
}

static int cmp_cand(const void *pa, const void *pb)
{
    const cand *a = pa, *b = pb;
    if (cimag(a->lambda) != cimag(b->lambda))
        return cimag(a->lambda) < cimag(b->lambda) ? -1 : 1;
    if (creal(a->lambda) != creal(b->lambda))
        return creal(a->lambda) < creal(b->lambda) ? -1 : 1;
    return a->col < b->col ? -1 : (a->col > b->col);
}

static int cmp_over(const void *pa, const void *pb)
{
    const double complex *a = pa, *b = pb;
    double ma = cabs(*a), mb = cabs(*b);
    if (ma != mb)
        return ma < mb ? -1 : 1;
    if (creal(*a) != creal(*b))
        return creal(*a) < creal(*b) ? -1 : 1;
    if (cimag(*a) != cimag(*b))
        return cimag(*a) < cimag(*b) ? -1 : 1;
    return 0;
}

static double sq(double complex z)
{
    return creal(z) * creal(z) + cimag(z) * cimag(z);
}

/* Largest node translation and rotation amplitudes of a displacement vector. */
static void amp_max(size_t n_nodes, const double complex *v, double *tmax, double *rmax)
{
    *tmax = 0;
    *rmax = 0;
    for (size_t k = 0; k < n_nodes; k++) {
        double t = sqrt(sq(v[core_dof(k, CORE_DOF_X)]) + sq(v[core_dof(k, CORE_DOF_Y)]));
        double r = sqrt(sq(v[core_dof(k, CORE_DOF_RX)]) + sq(v[core_dof(k, CORE_DOF_RY)]));
        if (t > *tmax)
            *tmax = t;
        if (r > *rmax)
            *rmax = r;
    }
}

/* (X, Y) of node k: translations, or the slope vector (ry, -rx) when slope != 0. */
static void
node_xy(const double complex *v, size_t k, int slope, double complex *X, double complex *Y)
{
    if (slope) {
        *X = v[core_dof(k, CORE_DOF_RY)];
        *Y = -v[core_dof(k, CORE_DOF_RX)];
    } else {
        *X = v[core_dof(k, CORE_DOF_X)];
        *Y = v[core_dof(k, CORE_DOF_Y)];
    }
}

/* Split the eigenspace span(a, b) into its backward (bw) and forward (fw) circular parts (file
 * comment). Returns 0 when the basis is degenerate or already circular-indistinct (no split). */
static int split_pair(size_t n,
                      size_t n_nodes,
                      const double complex *a,
                      const double complex *b,
                      double complex *bw,
                      double complex *fw)
{
    double ta, ra, tb, rb;
    amp_max(n_nodes, a, &ta, &ra);
    amp_max(n_nodes, b, &tb, &rb);
    int slope = (ta > tb ? ta : tb) <= CORE_EIG_TILT_RTOL * (ra > rb ? ra : rb);
    double complex W12 = 0;
    double W11 = 0, W22 = 0, N11 = 0, N22 = 0;
    double complex N12 = 0;
    for (size_t k = 0; k < n_nodes; k++) {
        double complex Xa, Ya, Xb, Yb;
        node_xy(a, k, slope, &Xa, &Ya);
        node_xy(b, k, slope, &Xb, &Yb);
        W11 += -cimag(conj(Xa) * Ya);
        W22 += -cimag(conj(Xb) * Yb);
        W12 += 0.5 * I * (conj(Xa) * Yb - conj(Ya) * Xb);
        N11 += sq(Xa) + sq(Ya);
        N22 += sq(Xb) + sq(Yb);
        N12 += conj(Xa) * Xb + conj(Ya) * Yb;
    }
    double detN = N11 * N22 - sq(N12);
    if (!(detN > 1e-12 * N11 * N22))
        return 0;
    double bq = W11 * N22 + W22 * N11 - 2 * creal(W12 * conj(N12));
    double cq = W11 * W22 - sq(W12);
    double disc = bq * bq - 4 * detN * cq;
    if (disc < 0)
        disc = 0;
    double mus[2] = {(bq - sqrt(disc)) / (2 * detN), (bq + sqrt(disc)) / (2 * detN)};
    if (!(mus[1] - mus[0] > 1e-12)) /* mu in [-1/2, 1/2]: no circular preference */
        return 0;
    double complex *outs[2] = {bw, fw};
    for (int s = 0; s < 2; s++) {
        double mu = mus[s];
        double complex c1a = -(W12 - mu * N12), c2a = W11 - mu * N11;
        double complex c1b = W22 - mu * N22, c2b = -(conj(W12) - mu * conj(N12));
        double complex c1 = c1a, c2 = c2a;
        if (sq(c1b) + sq(c2b) > sq(c1a) + sq(c2a)) {
            c1 = c1b;
            c2 = c2b;
        }
        for (size_t i = 0; i < n; i++)
            outs[s][i] = c1 * a[i] + c2 * b[i];
    }
    return 1;
}

/* Scale mode->shape (n entries, raw eigenvector) and classify its whirl (docs/API.md). Only the
 * n_nodes shaft nodes' blocks (the first 4 n_nodes entries) scale and classify: extra DOFs
 * (bearing supports) are scaled along but decide nothing. */
static void finish_mode(core_mode *mode, size_t n, size_t n_nodes)
{
    double complex *v = mode->shape;
    double tmax, rmax;
    amp_max(n_nodes, v, &tmax, &rmax);
    int tilt = tmax <= CORE_EIG_TILT_RTOL * rmax;
    /* scale: largest translational (rotational for a tilting mode) entry -> 1, phase 0; among
     * entries equal to roundoff the lowest index, so circular modes scale on x */
    double big2 = 0; /* the largest squared modulus */
    size_t n_shaft = n_nodes * CORE_DOF_PER_NODE;
    for (size_t i = 0; i < n_shaft; i++) {
        int d = (int)(i % CORE_DOF_PER_NODE);
        int trans = d == CORE_DOF_X || d == CORE_DOF_Y;
        if (trans != !tilt)
            continue;
        if (sq(v[i]) > big2)
            big2 = sq(v[i]); /* squared moduli: a hypot per entry was ~2 % of a banded sweep */
    }
    if (big2 > 0) {
        size_t p = 0;
        for (size_t i = 0; i < n_shaft; i++) {
            int d = (int)(i % CORE_DOF_PER_NODE);
            int trans = d == CORE_DOF_X || d == CORE_DOF_Y;
            if (trans == !tilt && sq(v[i]) >= big2 * ((1 - 1e-9) * (1 - 1e-9))) {
                p = i;
                break;
            }
        }
        double complex s = v[p];
        for (size_t i = 0; i < n; i++)
            v[i] /= s;
        v[p] = 1;
    }
    amp_max(n_nodes, v, &tmax, &rmax);
    double amax = tilt ? rmax : tmax;
    double wsum = 0, rsum = 0;
    int all_f = 1, all_b = 1, all_p = 1, any = 0;
    for (size_t k = 0; k < n_nodes; k++) {
        double t = sqrt(sq(v[core_dof(k, CORE_DOF_X)]) + sq(v[core_dof(k, CORE_DOF_Y)]));
        double r = sqrt(sq(v[core_dof(k, CORE_DOF_RX)]) + sq(v[core_dof(k, CORE_DOF_RY)]));
        int slope = tilt || t < CORE_EIG_AMP_FRAC * tmax;
        double complex X, Y;
        node_xy(v, k, slope, &X, &Y);
        double ratio = core_whirl_ratio(X, Y);
        mode->node_whirl_ratio[k] = ratio;
        double amp = tilt ? r : t;
        wsum += amp;
        rsum += amp * ratio;
        if (amax > 0 && amp >= CORE_EIG_AMP_FRAC * amax) {
            any = 1;
            if (!(ratio > CORE_EIG_WHIRL_TOL))
                all_f = 0;
            if (!(ratio < -CORE_EIG_WHIRL_TOL))
                all_b = 0;
            if (!(fabs(ratio) <= CORE_EIG_WHIRL_TOL))
                all_p = 0;
        }
    }
    mode->whirl_ratio = wsum > 0 ? rsum / wsum : 0;
    if (!any || all_p)
        mode->whirl = CORE_WHIRL_PLANAR;
    else if (all_f)
        mode->whirl = CORE_WHIRL_FORWARD;
    else if (all_b)
        mode->whirl = CORE_WHIRL_BACKWARD;
    else
        mode->whirl = CORE_WHIRL_MIXED;
}

static void set_lambda(core_mode *mode, double complex lambda)
{
    mode->lambda = lambda;
    mode->wd = cimag(lambda);
    mode->wn = cabs(lambda);
    mode->zeta = mode->wn > 0 ? -creal(lambda) / mode->wn : 0;
    mode->logdec = 2 * CORE_PI * mode->zeta / sqrt(1 - mode->zeta * mode->zeta);
}

static void raw_vector(const core_eig_ws *ws, const cand *c, double complex *v)
{
    if (c->zvec) {
        memcpy(v, c->zvec, ws->n * sizeof *v);
        return;
    }
    size_t col = c->col;
    const double *re = ws->VR + col * ws->n2, *im = ws->VR + (col + 1) * ws->n2;
    for (size_t i = 0; i < ws->n; i++)
        v[i] = re[i] + I * im[i];
}

static int close_roots(double complex a, double complex b)
{
    return cabs(a - b) <= CORE_EIG_DEGEN_RTOL * cabs(a);
}

/* From the candidates ws->cands[0, n_cand): sort by wd, keep the lowest out->max_modes, split
 * degenerate pairs into their circular parts (backward first; a group of 3+ is left as is),
 * scale and classify. Sets out->n_modes. */
static void select_modes(core_eig_ws *ws, size_t n_cand, core_modes *out)
{
    size_t n = ws->n;
    qsort(ws->cands, n_cand, sizeof *ws->cands, cmp_cand);
    size_t keep = n_cand < out->max_modes ? n_cand : out->max_modes;
    size_t n_nodes = out->n_nodes;
    for (size_t i = 0; i < keep; i++) {
        raw_vector(ws, &ws->cands[i], out->modes[i].shape);
        set_lambda(&out->modes[i], ws->cands[i].lambda);
    }
    double complex *extra = ws->vtmp, *bw = ws->vtmp + n, *fw = ws->vtmp + 2 * n;
    for (size_t i = 0; i + 1 < n_cand && i < keep;) {
        if (!close_roots(ws->cands[i].lambda, ws->cands[i + 1].lambda)) {
            i++;
            continue;
        }
        size_t g = i + 1;
        while (g + 1 < n_cand && close_roots(ws->cands[g].lambda, ws->cands[g + 1].lambda))
            g++;
        if (g == i + 1) {
            const double complex *b = extra;
            if (i + 1 < keep)
                b = out->modes[i + 1].shape;
            else
                raw_vector(ws, &ws->cands[i + 1], extra);
            if (split_pair(n, n_nodes, out->modes[i].shape, b, bw, fw)) {
                memcpy(out->modes[i].shape, bw, n * sizeof *bw);
                if (i + 1 < keep)
                    memcpy(out->modes[i + 1].shape, fw, n * sizeof *fw);
            }
        }
        i = g + 1;
    }
    for (size_t i = 0; i < keep; i++)
        finish_mode(&out->modes[i], n, n_nodes);
    out->n_modes = keep;
}

static double fro(size_t count, const double *a)
{
    double s = 0;
    for (size_t i = 0; i < count; i++)
        s += a[i] * a[i];
    return sqrt(s);
}

/* Every kept mode's residual (core_mode.residual) from the dense M, D = C + omega G, K. */
static void
dense_residuals(size_t n, const double *M, const double *D, const double *K, core_modes *out)
{
    double nM = fro(n * n, M), nD = fro(n * n, D), nK = fro(n * n, K);
    for (size_t m = 0; m < out->n_modes; m++) {
        core_mode *md = &out->modes[m];
        double complex l = md->lambda;
        const double complex *x = md->shape;
        double ry = 0, rx = 0;
        for (size_t i = 0; i < n; i++) {
            double complex y = 0;
            for (size_t j = 0; j < n; j++)
                y += (K[i + j * n] + l * (D[i + j * n] + l * M[i + j * n])) * x[j];
            ry += sq(y);
            rx += sq(x[i]);
        }
        double a = cabs(l), nP = a * a * nM + a * nD + nK;
        md->residual = nP > 0 && rx > 0 ? sqrt(ry) / (nP * sqrt(rx)) : 0;
    }
}

/* ---- the analysis -------------------------------------------------------------------- */

core_code core_eig_modes_matrices(size_t n_dof,
                                  const double *M,
                                  const double *C,
                                  const double *G,
                                  const double *K,
                                  double omega,
                                  core_eig_ws *ws,
                                  core_modes *out,
                                  core_err *err)
{
    static const char fn[] = "core_eig_modes_matrices";
    if (!ws || !out || !M || !K)
        return core_err_set(err, CORE_E_INVALID, fn, "missing argument");
    if (ws->solver == CORE_EIG_BANDED)
        return core_err_set(err, CORE_E_INVALID, fn, "a banded workspace needs a model");
    out->n_modes = out->n_overdamped = 0;
    /* shaft nodes' 4-DOF blocks first; any further DOFs (bearing supports) follow them */
    if (n_dof != ws->n || out->n_dof != n_dof || out->n_nodes == 0 ||
        out->n_nodes > n_dof / CORE_DOF_PER_NODE)
        return core_err_set(err, CORE_E_DIM, fn,
                            "%zu DOFs do not match the workspace (%zu) or the result (%zu)", n_dof,
                            ws->n, out->n_dof);
    if (!isfinite(omega))
        return core_err_set(err, CORE_E_NONFINITE, fn, "spin speed is not finite");
    core_code rc;
    if ((rc = check_finite(n_dof, M, "M", err)) != CORE_OK ||
        (rc = check_finite(n_dof, K, "K", err)) != CORE_OK ||
        (C && (rc = check_finite(n_dof, C, "C", err)) != CORE_OK) ||
        (G && (rc = check_finite(n_dof, G, "G", err)) != CORE_OK))
        return rc;

    size_t n = n_dof, n2 = ws->n2, nn = n * n;
    lapack_int ln = (lapack_int)n, ln2 = (lapack_int)n2, info;
    for (size_t i = 0; i < nn; i++)
        ws->D[i] = (C ? C[i] : 0) + (G ? omega * G[i] : 0);
    if (!isfinite(max_abs(nn, ws->D)))
        return core_err_set(err, CORE_E_NONFINITE, "C + omega G", "damping matrix overflows");

    /* a DOF with an exactly zero row (or column) in M, D and K makes det(lambda^2 M +
     * lambda D + K) vanish identically: no eigenvalues to speak of */
    for (size_t i = 0; i < n; i++) {
        int zr = 1, zc = 1;
        for (size_t j = 0; j < n && (zr || zc); j++) {
            zr = zr && M[i + j * n] == 0 && K[i + j * n] == 0 && ws->D[i + j * n] == 0;
            zc = zc && M[j + i * n] == 0 && K[j + i * n] == 0 && ws->D[j + i * n] == 0;
        }
        if (zr || zc)
            return core_err_set(err, CORE_E_SINGULAR, fn,
                                "DOF %zu has neither mass, damping nor stiffness", i);
    }
    /* massless DOFs: an exactly zero row and column of M */
    int pencil = 0;
    for (size_t i = 0; i < n && !pencil; i++) {
        int zero = 1;
        for (size_t j = 0; j < n && zero; j++)
            zero = M[i + j * n] == 0 && M[j + i * n] == 0;
        pencil = zero;
    }
    if (!pencil) {
        memcpy(ws->Mlu, M, nn * sizeof *M);
        info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, ln, ln, ws->Mlu, ln, ws->ipiv);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, fn, "dgetrf argument %d", (int)-info);
        pencil = info > 0; /* singular but without zero rows: the pencil copes */
    }

    memset(ws->A, 0, n2 * n2 * sizeof *ws->A);
    for (size_t i = 0; i < n; i++)
        ws->A[i + (n + i) * n2] = 1;
    double sigma = 1;
    if (!pencil) {
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                ws->A[n + i + j * n2] = K[i + j * n];
                ws->A[n + i + (n + j) * n2] = ws->D[i + j * n];
            }
        /* M^-1 [K, D] in place on A's lower block row (rows n.., ld n2) */
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', ln, ln2, ws->Mlu, ln, ws->ipiv, ws->A + n,
                                   ln2);
        if (info != 0)
            return core_err_set(err, CORE_E_INTERNAL, fn, "dgetrs argument %d", (int)-info);
        for (size_t j = 0; j < n2; j++)
            for (size_t i = n; i < n2; i++)
                ws->A[i + j * n2] = -ws->A[i + j * n2];
        /* A destroyed (Schur form); VR = right eigenvectors */
        info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', ln2, ws->A, ln2, ws->wr, ws->wi, NULL,
                                  1, ws->VR, ln2, ws->work, ws->lwork);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, fn, "dgeev argument %d", (int)-info);
        if (info > 0)
            return core_err_set(err, CORE_E_NOCONV, fn, "QR algorithm did not converge (dgeev)");
        for (size_t j = 0; j < n2; j++)
            ws->beta[j] = 1;
    } else {
        double sk = max_abs(nn, K), sm = max_abs(nn, M);
        if (!(sk > 0))
            sk = 1;
        if (!(sm > 0))
            sm = 1;
        sigma = sqrt(sk / sm);
        memset(ws->B, 0, n2 * n2 * sizeof *ws->B);
        for (size_t i = 0; i < n; i++)
            ws->B[i + i * n2] = 1;
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                ws->A[n + i + j * n2] = -K[i + j * n] / sk;
                ws->A[n + i + (n + j) * n2] = -ws->D[i + j * n] / (sigma * sm);
                ws->B[n + i + (n + j) * n2] = M[i + j * n] / sm;
            }
        /* A, B destroyed (generalized Schur form) */
        info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'V', ln2, ws->A, ln2, ws->B, ln2, ws->wr,
                                  ws->wi, ws->beta, NULL, 1, ws->VR, ln2, ws->work, ws->lwork);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, fn, "dggev argument %d", (int)-info);
        if (info > 0)
            return core_err_set(err, CORE_E_NOCONV, fn, "QZ algorithm did not converge (dggev)");
    }

    /* roots: finite ones in wr + i wi (rad/s), beta = 1 marks finite, 0 infinite */
    double rho = 0;
    for (size_t j = 0; j < n2; j++) {
        if (pencil) {
            double alpha = hypot(ws->wr[j], ws->wi[j]);
            double b = fabs(ws->beta[j]);
            if (alpha == 0 && b == 0)
                return core_err_set(err, CORE_E_SINGULAR, fn,
                                    "singular pencil: a DOF has neither mass nor stiffness");
            if (b <= CORE_EIG_INF_RTOL * alpha) {
                ws->beta[j] = 0;
                continue;
            }
            ws->wr[j] = sigma * ws->wr[j] / ws->beta[j];
            ws->wi[j] = sigma * ws->wi[j] / ws->beta[j];
            ws->beta[j] = 1;
        }
        double m = hypot(ws->wr[j], ws->wi[j]);
        if (m > rho)
            rho = m;
    }
    size_t n_cand = 0, n_over = 0;
    int stable = 1, any = 0;
    double max_real = 0;
    for (size_t j = 0; j < n2; j++) {
        if (ws->beta[j] == 0)
            continue;
        double complex lam = ws->wr[j] + I * ws->wi[j];
        double mag = cabs(lam);
        if (!any || creal(lam) > max_real)
            max_real = creal(lam);
        any = 1;
        if (creal(lam) > CORE_EIG_STAB_RTOL * mag + CORE_EIG_STAB_ATOL * rho)
            stable = 0;
        if (ws->wi[j] == 0) {
            out->overdamped[n_over++] = lam;
            continue;
        }
        if (ws->wi[j] < 0 || j + 1 >= n2)
            continue; /* second of a pair, handled with the first */
        double zeta = mag > 0 ? -creal(lam) / mag : 0;
        if (zeta >= CORE_EIG_ZETA_MAX)
            out->overdamped[n_over++] = lam;
        else {
            ws->cands[n_cand].lambda = lam;
            ws->cands[n_cand].col = j;
            ws->cands[n_cand].zvec = NULL;
            n_cand++;
        }
    }
    qsort(out->overdamped, n_over, sizeof *out->overdamped, cmp_over);
    select_modes(ws, n_cand, out);
    dense_residuals(n, M, ws->D, K, out);
    out->omega = omega;
    out->n_overdamped = n_over;
    out->stable = stable;
    out->max_real = max_real;
    out->solver = CORE_EIG_DENSE;
    return CORE_OK;
}

/* The banded path: the lowest roots inside a verified circle (core/eig_banded.c), then the
 * same selection, pair splitting and whirl classification as the dense path. */
static core_code
banded_modes(const core_model *model, double omega, core_eig_ws *ws, core_modes *out, core_err *err)
{
    static const char fn[] = "core_eig_modes (banded)";
    out->n_modes = out->n_overdamped = 0;
    size_t nr = 0;
    const double complex *lam = NULL, *vec = NULL;
    double wcut = 0;
    core_code rc =
        core_eigb_roots(model, omega, out->max_modes, ws->bws, &nr, &lam, &vec, &wcut, err);
    if (rc != CORE_OK)
        return rc;
    if (nr > ws->n_cands) {
        core_free(ws->cands);
        ws->cands = core_malloc(nr * sizeof *ws->cands);
        ws->n_cands = ws->cands ? nr : 0;
        if (!ws->cands)
            return core_err_set(err, CORE_E_NOMEM, fn, "out of memory");
    }
    size_t n_cand = 0, n_over = 0;
    int stable = 1, any = 0;
    double max_real = 0, rho = 0;
    for (size_t j = 0; j < nr; j++)
        if (cabs(lam[j]) > rho)
            rho = cabs(lam[j]);
    for (size_t j = 0; j < nr; j++) {
        double complex l = lam[j];
        double mag = cabs(l);
        if (!any || creal(l) > max_real)
            max_real = creal(l);
        any = 1;
        if (creal(l) > CORE_EIG_STAB_RTOL * mag + CORE_EIG_STAB_ATOL * rho)
            stable = 0;
        if (cimag(l) < 0)
            continue;
        double zeta = mag > 0 ? -creal(l) / mag : 0;
        if (cimag(l) == 0 || zeta >= CORE_EIG_ZETA_MAX) {
            if (n_over < 2 * ws->n)
                out->overdamped[n_over++] = l;
            continue;
        }
        if (cimag(l) > wcut)
            continue; /* above the complete band */
        ws->cands[n_cand].lambda = l;
        ws->cands[n_cand].col = 0;
        ws->cands[n_cand].zvec = vec + j * ws->n;
        n_cand++;
    }
    qsort(out->overdamped, n_over, sizeof *out->overdamped, cmp_over);
    select_modes(ws, n_cand, out);
    for (size_t m = 0; m < out->n_modes; m++) {
        core_mode *md = &out->modes[m];
        md->residual = core_eigb_residual(ws->bws, md->lambda, md->shape);
        if (!(md->residual <= CORE_EIGB_RESIDUAL_MAX)) {
            out->n_modes = out->n_overdamped = 0;
            return core_err_set(err, CORE_E_NOCONV, fn,
                                "mode %zu (%.6g rad/s) has the residual %.3g > %.0e", m + 1, md->wd,
                                md->residual, CORE_EIGB_RESIDUAL_MAX);
        }
    }
    out->omega = omega;
    out->n_overdamped = n_over;
    out->stable = stable;
    out->max_real = max_real;
    out->solver = CORE_EIG_BANDED;
    return CORE_OK;
}

core_code core_eig_modes(
    const core_model *model, double omega, core_eig_ws *ws, core_modes *out, core_err *err)
{
    if (!model || !ws || !out)
        return core_err_set(err, CORE_E_INVALID, __func__, "missing argument");
    if (ws->model != model || (!ws->M && !ws->bws))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "workspace was not made for this model (core_eig_ws_create)");
    if (ws->bws) {
        core_err le;
        core_err_clear(&le);
        core_code rc = banded_modes(model, omega, ws, out, &le);
        /* AUTO on a model where the lowest modes hide behind a cluster the banded solver
         * cannot pass (a massless, stiffness-damped shaft: a root -1/b per massless DOF) or
         * beyond all finite roots: the dense solve, when its memory is affordable */
        if (rc == CORE_E_NOCONV && ws->is_auto && ws->n <= CORE_EIG_FALLBACK_MAX_DOF) {
            if (!ws->fallback)
                ws->fallback = core_eig_ws_create(model, err);
            if (!ws->fallback)
                return err && err->code ? err->code : CORE_E_NOMEM;
            return core_eig_modes(model, omega, ws->fallback, out, err);
        }
        if (rc != CORE_OK)
            core_err_set(err, le.code, le.where, "%s", le.detail);
        return rc;
    }
    core_code rc = core_model_assemble(model, omega, ws->M, ws->C, ws->G, ws->K, err);
    if (rc != CORE_OK) {
        out->n_modes = out->n_overdamped = 0;
        return rc;
    }
    return core_eig_modes_matrices(ws->n, ws->M, ws->C, ws->G, ws->K, omega, ws, out, err);
}

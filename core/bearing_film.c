/* core/bearing_film.c — Reynolds equation on one film region (see bearing_film.h). */
#include "core/bearing_film.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/const.h"
#include "core/mem.h"

/* Largest band storage accepted, in doubles (128 MB): keeps the mesh parameters honest. */
#define FILM_MAX_BAND_DOUBLES ((size_t)1 << 24)
#define NO_NODE               SIZE_MAX

struct core_film_ws {
    size_t nt, nz; /* intervals along the arc, over the half length */
    int periodic;
    size_t ni;         /* free theta lines (periodic: nt, else nt - 1) */
    size_t n;          /* unknowns ni * nz */
    size_t kd;         /* half bandwidth of the ordered system (set by assemble) */
    size_t kd_ring;    /* periodic: with the ring order (the storage's bandwidth) */
    size_t max_active; /* active-set sweeps */
    size_t *pos;       /* ordering position of line i */
    size_t *ord;       /* ordering position of natural unknown u (from pos) */
    size_t cut;        /* periodic: the dry line the order starts after (ni: ring order) */
    double *ab;        /* (kd + 1) x n upper band (LAPACK 'U'), factored after a solve */
    double *rhs;       /* n, ordered */
    double *p;         /* n, natural index i * nz + j */
    unsigned char *act;
    unsigned char *oact; /* act in the ordered numbering (made by assemble) */
    double *h;           /* 2 nt + 1 samples */
    double *h3;          /* their cubes (face conductances), made once per static solve */
    double *dh3;         /* 3 h^2 g of the current perturbation g (perturb scratch) */
    double dth, dz, arc, half_length;
    int solved;
    int subgrid;              /* linearized problems with the sub-grid boundary (default 1) */
    int vertex;               /* sub-grid boundary of theta faces by the vertex fit (default 0) */
    int pert_ready;           /* ab holds the factor of the linearized (sub-grid) matrix */
    int static_ready;         /* ab holds the factor of the last static solve's matrix */
    struct stencil *sten;     /* n cells, valid for sten_dth, sten_dz (mesh only) */
    double sten_dth, sten_dz; /* 0: not built */
};

/* The four faces of a cell: neighbour index (natural) or NO_NODE for a p = 0 boundary, and
 * for each face which h sample carries its conductance. */
struct stencil {
    size_t nb[4];
    size_t hs[4];  /* h sample index of the face */
    double geo[4]; /* geometric factor: coefficient = H^3(face) * geo */
    int exists[4]; /* 0: no face (symmetry plane) */
    size_t s;      /* h sample of the node */
    double dzj;    /* cell width in zeta */
};
typedef struct stencil stencil;

void core_bearing_opts_defaults(core_bearing_opts *opts, int tilt)
{
    /* plain: 300 x 4 with the axial Richardson step and the vertex boundary is within 0.2 %
     * of converged at about the cost of the former 120 x 10 (docs/bearing_mesh.md) */
    if (opts->n_theta == 0)
        opts->n_theta = tilt ? 24 : 300;
    if (opts->n_z == 0)
        opts->n_z = tilt ? 8 : 4;
    if (opts->richardson == 0)
        opts->richardson = tilt ? -1 : 1;
    if (!(opts->tol > 0))
        opts->tol = 1e-10;
    if (opts->max_iter == 0)
        opts->max_iter = 100;
    if (opts->max_active == 0)
        opts->max_active = 200;
    if (!(opts->min_film > 0))
        opts->min_film = 1e-3;
}

/* ord from pos (line positions): unknown (i, j) sits at pos[i] n_z + j. */
static void set_order(core_film_ws *ws)
{
    for (size_t i = 0, u = 0; i < ws->ni; i++)
        for (size_t j = 0; j < ws->nz; j++, u++)
            ws->ord[u] = ws->pos[i] * ws->nz + j;
}

void core_film_track_push(core_film_track *t, double omega, double X, double Y)
{
    double x = log(omega);
    if (t->n > 0 && !(x > t->x[t->n - 1]))
        t->n = 0;
    if (t->n == 3) {
        memmove(t->x, t->x + 1, 2 * sizeof t->x[0]);
        memmove(t->X, t->X + 1, 2 * sizeof t->X[0]);
        memmove(t->Y, t->Y + 1, 2 * sizeof t->Y[0]);
        t->n = 2;
    }
    t->x[t->n] = x;
    t->X[t->n] = X;
    t->Y[t->n] = Y;
    t->n++;
}

int core_film_track_predict(
    const core_film_track *t, double omega, double r_max, double *X, double *Y)
{
    if (t->n < 2 || !(omega > 0))
        return 0;
    size_t a = t->n - 2, b = t->n - 1;
    double x = log(omega), step = t->x[b] - t->x[a];
    if (!(x > t->x[b]) || !(x - t->x[b] <= 2 * step))
        return 0;
    size_t k0 = t->n == 3 ? 0 : a;
    double px = 0, py = 0;
    for (size_t i = k0; i < t->n; i++) { /* Lagrange through the held points */
        double l = 1;
        for (size_t j = k0; j < t->n; j++)
            if (j != i)
                l *= (x - t->x[j]) / (t->x[i] - t->x[j]);
        px += l * t->X[i];
        py += l * t->Y[i];
    }
    if (!isfinite(px) || !isfinite(py) || !(hypot(px, py) < r_max))
        return 0;
    *X = px;
    *Y = py;
    return 1;
}

core_film_ws *
core_film_ws_create(size_t n_theta, size_t n_z, int periodic, size_t max_active, core_err *err)
{
    core_film_ws *ws = NULL;
    if (n_theta < 4 || n_z < 2 || max_active < 1) {
        core_err_set(err, CORE_E_INVALID, __func__,
                     "film mesh needs n_theta >= 4, n_z >= 2 and max_active >= 1 (got %zu, %zu, "
                     "%zu)",
                     n_theta, n_z, max_active);
        return NULL;
    }
    size_t ni = periodic ? n_theta : n_theta - 1;
    size_t kd = periodic ? 2 * n_z : n_z;
    if (ni > FILM_MAX_BAND_DOUBLES / n_z || ni * n_z > FILM_MAX_BAND_DOUBLES / (kd + 1) ||
        n_theta > FILM_MAX_BAND_DOUBLES) {
        core_err_set(err, CORE_E_LIMIT, __func__,
                     "film mesh %zu x %zu is too large for the banded solver", n_theta, n_z);
        return NULL;
    }
    ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto oom;
    ws->nt = n_theta;
    ws->nz = n_z;
    ws->periodic = periodic != 0;
    ws->subgrid = 1;
    ws->ni = ni;
    ws->n = ni * n_z;
    ws->kd = kd;
    ws->kd_ring = kd;
    ws->max_active = max_active;
    ws->pos = core_malloc(ni * sizeof *ws->pos);
    ws->ord = core_malloc(ni * n_z * sizeof *ws->ord);
    if (!ws->pos || !ws->ord)
        goto oom;
    ws->ab = core_malloc((kd + 1) * ws->n * sizeof *ws->ab);
    if (!ws->ab)
        goto oom;
    ws->rhs = core_malloc(ws->n * sizeof *ws->rhs);
    if (!ws->rhs)
        goto oom;
    ws->p = core_calloc(ws->n, sizeof *ws->p);
    if (!ws->p)
        goto oom;
    ws->act = core_malloc(ws->n);
    ws->oact = core_malloc(ws->n);
    if (!ws->act || !ws->oact)
        goto oom;
    ws->h = core_malloc((2 * n_theta + 1) * sizeof *ws->h);
    if (!ws->h)
        goto oom;
    ws->sten = core_malloc(ws->n * sizeof *ws->sten);
    ws->h3 = core_malloc((2 * n_theta + 1) * sizeof *ws->h3);
    ws->dh3 = core_malloc((2 * n_theta + 1) * sizeof *ws->dh3);
    if (!ws->sten || !ws->h3 || !ws->dh3)
        goto oom;
    memset(ws->act, 1, ws->n); /* first solve starts fully pressurised */
    if (ws->periodic) {
        /* ring order 0, N-1, 1, N-2, ...: ring neighbours end up at most 2 positions apart */
        for (size_t o = 0; o < ni; o++) {
            size_t line = (o % 2 == 0) ? o / 2 : ni - 1 - (o - 1) / 2;
            ws->pos[line] = o;
        }
    } else {
        for (size_t i = 0; i < ni; i++)
            ws->pos[i] = i;
    }
    ws->cut = ni;
    set_order(ws);
    return ws;
oom:
    core_film_ws_destroy(ws);
    core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for a %zu x %zu film mesh", n_theta,
                 n_z);
    return NULL;
}

void core_film_set_subgrid(core_film_ws *ws, int on)
{
    ws->subgrid = on != 0;
    ws->pert_ready = 0; /* a factor made with the other boundary is not reused */
}

void core_film_set_vertex(core_film_ws *ws, int on)
{
    ws->vertex = on != 0;
    ws->pert_ready = 0;
}

void core_film_ws_destroy(core_film_ws *ws)
{
    if (!ws)
        return;
    core_free(ws->dh3);
    core_free(ws->h3);
    core_free(ws->sten);
    core_free(ws->h);
    core_free(ws->oact);
    core_free(ws->act);
    core_free(ws->p);
    core_free(ws->rhs);
    core_free(ws->ab);
    core_free(ws->ord);
    core_free(ws->pos);
    core_free(ws);
}

size_t core_film_n_samples(const core_film_ws *ws)
{
    return 2 * ws->nt + 1;
}

static size_t ordered(const core_film_ws *ws, size_t nat)
{
    return ws->ord[nat];
}

/* Cell of natural unknown u: faces theta-, theta+, zeta-, zeta+. */
static void make_stencil(const core_film_ws *ws, size_t u, stencil *st)
{
    size_t i = u / ws->nz, j = u % ws->nz;
    size_t k = ws->periodic ? i : i + 1; /* mesh node along the arc */
    size_t ns = 2 * ws->nt;              /* periodic sample wrap */
    st->s = 2 * k;
    st->dzj = (j == 0) ? 0.5 * ws->dz : ws->dz;
    /* theta- */
    st->exists[0] = 1;
    st->hs[0] = (st->s == 0) ? ns - 1 : st->s - 1;
    st->geo[0] = st->dzj / ws->dth;
    if (ws->periodic)
        st->nb[0] = ((i + ws->ni - 1) % ws->ni) * ws->nz + j;
    else
        st->nb[0] = (i == 0) ? NO_NODE : u - ws->nz;
    /* theta+ */
    st->exists[1] = 1;
    st->hs[1] = st->s + 1;
    st->geo[1] = st->dzj / ws->dth;
    if (ws->periodic)
        st->nb[1] = ((i + 1) % ws->ni) * ws->nz + j;
    else
        st->nb[1] = (i + 1 == ws->ni) ? NO_NODE : u + ws->nz;
    /* zeta- (none on the symmetry plane) */
    st->exists[2] = j > 0;
    st->hs[2] = st->s;
    st->geo[2] = ws->dth / ws->dz;
    st->nb[2] = j > 0 ? u - 1 : NO_NODE;
    /* zeta+ (p = 0 beyond the last free node) */
    st->exists[3] = 1;
    st->hs[3] = st->s;
    st->geo[3] = ws->dth / ws->dz;
    st->nb[3] = (j + 1 == ws->nz) ? NO_NODE : u + 1;
}

static double cube(double x)
{
    return x * x * x;
}

/* Distance (in mesh spacings, 0.02 .. 1; 0.02 .. 2 with the vertex fit) from pressurised
 * node u to the film rupture or reformation boundary across face f, whose neighbour is dry.
 * The pressure behind u (across the opposite face) fixes it: near the Reynolds rupture
 * boundary p ~ s^2 (p = dp/dn = 0), near reformation (face theta-, upstream) p ~ s. With
 * ws->vertex, a theta face takes the vertex (dp/dtheta = 0) of the parabola through u and the
 * two nodes behind it: the solution of the complementarity problem is C^1 at both ends of
 * the film (p = dp/dn = 0), and near its edge the discrete solution is that parabola shifted
 * by O(h^2), so the vertex locates the edge to O(h^2) where the ratio rules above carry an
 * O(h) bias (p at the last wet node is itself O(h^2); docs/bearing_mesh.md). The vertex may
 * lie beyond the first dry node. Without a usable profile: 1 (the node). */
static double boundary_fraction(const core_film_ws *ws, const stencil *st, size_t u, int f)
{
    static const int opposite[4] = {1, 0, 3, 2};
    int o = opposite[f];
    if (!st->exists[o] || st->nb[o] == NO_NODE || !ws->act[st->nb[o]])
        return 1.0;
    double pu = ws->p[u], pw = ws->p[st->nb[o]];
    if (!(pu > 0) || !(pw > pu))
        return 1.0;
    if (ws->vertex && f < 2) {
        const stencil *sw = &ws->sten[st->nb[o]];
        if (!sw->exists[o] || sw->nb[o] == NO_NODE || !ws->act[sw->nb[o]])
            return 1.0;
        /* p(t) = pu + beta t + gam t^2 through t = 0, -1, -2 (towards the wet side) */
        double p2 = ws->p[sw->nb[o]], gam = 0.5 * (p2 - 2 * pw + pu), beta = pu + gam - pw;
        double d = gam > 0 ? -beta / (2 * gam) : INFINITY;
        if (d <= 2)
            return d < 0.02 ? 0.02 : d;
        /* no vertex near: the profile runs straight into the edge (a short film, where
         * the axial term dominates), so the ratio rule below */
    }
    double r = (f == 0) ? pu / pw : sqrt(pu / pw);
    double d = r / (1 - r);
    return d < 0.02 ? 0.02 : (d > 1 ? 1 : d);
}

/* Ordering of a periodic film for the current active set. A theta line that is dry over the
 * whole length cuts the ring (its nodes are identity rows, coupled to nothing), so the lines
 * after it are numbered in natural order round to it: half bandwidth n_z instead of the ring
 * order's 2 n_z, a quarter of the factor's work (a cavitated plain bearing nearly always has
 * such a line). The same system, ordered differently: equal to rounding. */
static void order_lines(core_film_ws *ws)
{
    size_t cut = ws->ni;
    for (size_t i = 0; i < ws->ni && cut == ws->ni; i++) {
        size_t j = 0;
        while (j < ws->nz && !ws->act[i * ws->nz + j])
            j++;
        if (j == ws->nz)
            cut = i;
    }
    ws->kd = cut == ws->ni ? ws->kd_ring : ws->nz;
    if (cut == ws->cut)
        return; /* the order of the last assembly */
    ws->cut = cut;
    if (cut == ws->ni) {
        for (size_t o = 0; o < ws->ni; o++) {
            size_t line = (o % 2 == 0) ? o / 2 : ws->ni - 1 - (o - 1) / 2;
            ws->pos[line] = o;
        }
    } else {
        for (size_t i = 0; i < ws->ni; i++)
            ws->pos[i] = (i + ws->ni - cut - 1) % ws->ni;
    }
    set_order(ws);
}

/* Band storage of A over the current active set; inactive rows are identity. With subgrid,
 * a dry neighbour's p = 0 is imposed at the estimated boundary instead of at the dry node
 * (a diagonal change only, so A stays symmetric): the linearized problems then see a
 * boundary that moves continuously with the film instead of node by node. */
static void assemble(core_film_ws *ws, int subgrid)
{
    if (ws->periodic)
        order_lines(ws);
    size_t ldab = ws->kd + 1;
    memset(ws->ab, 0, ldab * ws->n * sizeof *ws->ab);
    for (size_t u = 0; u < ws->n; u++) {
        size_t ou = ordered(ws, u);
        ws->oact[ou] = ws->act[u];
        if (!ws->act[u]) {
            ws->ab[ws->kd + ou * ldab] = 1.0;
            continue;
        }
        const stencil *st = &ws->sten[u];
        double diag = 0;
        for (int f = 0; f < 4; f++) {
            if (!st->exists[f])
                continue;
            double cf = ws->h3[st->hs[f]] * st->geo[f];
            diag += cf;
            size_t v = st->nb[f];
            if (v == NO_NODE)
                continue;
            if (!ws->act[v]) {
                if (subgrid)
                    diag += cf * (1.0 / boundary_fraction(ws, st, u, f) - 1.0);
                continue;
            }
            size_t ov = ordered(ws, v);
            if (ov > ou) /* upper triangle only; the symmetric twin is set from row v */
                ws->ab[ws->kd + ou - ov + ov * ldab] = -cf;
        }
        ws->ab[ws->kd + ou * ldab] = diag;
    }
}

/* Static source b of cell u (converging wedge gives b > 0). */
static double static_source(const core_film_ws *ws, const stencil *st)
{
    return -(ws->h[st->s + 1] - ws->h[st->hs[0]]) * st->dzj;
}

/* Banded Cholesky A = U^T U in LAPACK's upper band layout (ab[kd + i - j + j ldab] = A(i, j),
 * i <= j), done here rather than by dpbtrf/dpbtrs: with half bandwidths of 8 .. 40 the
 * LAPACK/OpenBLAS routines spend most of their time in per-column BLAS calls (measured:
 * ~40 % of a tilting-pad sweep). Column j of U is contiguous, so this up-looking form
 * streams through memory. Overwrites ab with U, except that the diagonal slots hold
 * 1 / U(j, j) (band_solve multiplies instead of dividing). live[j] = 0 marks a dry node: its
 * row and column of A are the identity's (assemble), so U's are too and the node is skipped
 * (every term skipped is an exact zero: the factor is the same to the bit, and a cavitated
 * half film costs half). Returns 0, or j + 1 if the pivot of column j is not positive. */
static size_t band_cholesky(double *ab, size_t n, size_t kd, const unsigned char *live)
{
    size_t ldab = kd + 1;
    for (size_t j = 0; j < n; j++) {
        double *cj = ab + j * ldab; /* cj[kd + k - j] = U(k, j) */
        if (!live[j])
            continue; /* U(j, j) = 1 = its reciprocal, the column above it zero */
        size_t k0 = j > kd ? j - kd : 0;
        for (size_t k = k0; k < j; k++) {
            if (!live[k])
                continue;                     /* U(k, j) = 0 */
            const double *ck = ab + k * ldab; /* ck[kd + m - k] = U(m, k) */
            size_t m0 = k > kd ? k - kd : 0;
            if (m0 < k0)
                m0 = k0;
            double sum = cj[kd + k - j];
            for (size_t m = m0; m < k; m++)
                sum -= ck[kd + m - k] * cj[kd + m - j];
            cj[kd + k - j] = sum * ck[kd]; /* ck[kd] holds 1 / U(k, k) */
        }
        double d = cj[kd];
        for (size_t k = k0; k < j; k++)
            d -= cj[kd + k - j] * cj[kd + k - j];
        if (!(d > 0))
            return j + 1;
        cj[kd] = 1.0 / sqrt(d); /* reciprocal: multiplications instead of divisions */
    }
    return 0;
}

/* Solve U^T U x = b in place with the factor of band_cholesky (dry nodes: x = b). */
static void band_solve(const double *ab, size_t n, size_t kd, const unsigned char *live, double *b)
{
    size_t ldab = kd + 1;
    for (size_t j = 0; j < n; j++) { /* U^T y = b */
        if (!live[j])
            continue;
        const double *cj = ab + j * ldab;
        size_t k0 = j > kd ? j - kd : 0;
        double sum = b[j];
        for (size_t k = k0; k < j; k++)
            sum -= cj[kd + k - j] * b[k];
        b[j] = sum * cj[kd];
    }
    for (size_t j = n; j-- > 0;) { /* U x = y, column-oriented */
        if (!live[j])
            continue;
        const double *cj = ab + j * ldab;
        size_t k0 = j > kd ? j - kd : 0;
        b[j] *= cj[kd];
        double xj = b[j];
        for (size_t k = k0; k < j; k++)
            b[k] -= cj[kd + k - j] * xj;
    }
}

static core_code factor_solve(core_film_ws *ws, int factor, core_err *err)
{
    if (factor) {
        size_t bad = band_cholesky(ws->ab, ws->n, ws->kd, ws->oact);
        if (bad != 0)
            return core_err_set(err, CORE_E_INTERNAL, "core_film_solve",
                                "Reynolds matrix not positive definite (pivot %zu)", bad);
    }
    band_solve(ws->ab, ws->n, ws->kd, ws->oact, ws->rhs);
    return CORE_OK;
}

/* Does a pressurised node have a dry neighbour (where the sub-grid boundary applies)? */
static int wet_dry_edge(const core_film_ws *ws)
{
    for (size_t u = 0; u < ws->n; u++) {
        if (!ws->act[u])
            continue;
        const stencil *st = &ws->sten[u];
        for (int f = 0; f < 4; f++)
            if (st->exists[f] && st->nb[f] != NO_NODE && !ws->act[st->nb[f]])
                return 1;
    }
    return 0;
}

core_code
core_film_solve(core_film_ws *ws, const double *h, double arc, double half_length, core_err *err)
{
    size_t ns = 2 * ws->nt + 1;
    if (ws->periodic)
        arc = 2 * CORE_PI;
    if (!(arc > 0 && arc <= 2 * CORE_PI + 1e-12) || !(half_length > 0) || !isfinite(half_length))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "film arc %g rad and half length %g must be positive", arc,
                            half_length);
    for (size_t s = 0; s < ns; s++) {
        if (!(h[s] > 0) || !isfinite(h[s]))
            return core_err_set(err, CORE_E_INVALID, __func__,
                                "film thickness must be positive and finite (sample %zu is %g)", s,
                                h[s]);
    }
    memcpy(ws->h, h, ns * sizeof *h);
    for (size_t s = 0; s < ns; s++)
        ws->h3[s] = cube(h[s]);
    ws->arc = arc;
    ws->half_length = half_length;
    ws->dth = arc / (double)ws->nt;
    ws->dz = half_length / (double)ws->nz;
    ws->solved = 0;
    ws->pert_ready = 0;
    ws->static_ready = 0;
    if (ws->dth != ws->sten_dth || ws->dz != ws->sten_dz) {
        /* the cells depend on the mesh only: built once per arc and length, not per sweep */
        for (size_t u = 0; u < ws->n; u++)
            make_stencil(ws, u, &ws->sten[u]);
        ws->sten_dth = ws->dth;
        ws->sten_dz = ws->dz;
    }
    for (size_t sweep = 0; sweep < ws->max_active; sweep++) {
        assemble(ws, 0);
        for (size_t u = 0; u < ws->n; u++) {
            const stencil *st = &ws->sten[u];
            ws->rhs[ordered(ws, u)] = ws->act[u] ? static_source(ws, st) : 0.0;
        }
        core_code rc = factor_solve(ws, 1, err);
        if (rc != CORE_OK)
            return rc;
        for (size_t u = 0; u < ws->n; u++)
            ws->p[u] = ws->act[u] ? ws->rhs[ordered(ws, u)] : 0.0;
        /* primal–dual active-set update: keep nodes with p > 0, add dry nodes whose
         * complementarity multiplier w = (A p - b) is negative (they want pressure) */
        size_t changed = 0;
        for (size_t u = 0; u < ws->n; u++) {
            int keep;
            if (ws->act[u]) {
                keep = ws->p[u] > 0;
            } else {
                const stencil *st = &ws->sten[u];
                double w = -static_source(ws, st);
                for (int f = 0; f < 4; f++)
                    if (st->exists[f] && st->nb[f] != NO_NODE)
                        w -= ws->h3[st->hs[f]] * st->geo[f] * ws->p[st->nb[f]];
                keep = w < 0;
            }
            if (keep != ws->act[u]) {
                changed++;
            }
            ws->act[u] = (unsigned char)keep;
        }
        if (changed == 0) {
            for (size_t u = 0; u < ws->n; u++)
                if (ws->p[u] < 0)
                    ws->p[u] = 0;
            ws->solved = 1;
            /* without a pressurised node next to a dry one the sub-grid matrix of the
             * linearized problems is this one (assemble): its factor, in ab, serves them
             * (a tilting pad is often pressurised all over, or dry all over) */
            ws->pert_ready = !ws->subgrid || !wet_dry_edge(ws);
            ws->static_ready = 1;
            return CORE_OK;
        }
        /* nodes that left the set carry p = 0 for the multiplier test of the next sweep */
        for (size_t u = 0; u < ws->n; u++)
            if (!ws->act[u])
                ws->p[u] = 0;
    }
    memset(ws->act, 1, ws->n); /* no useful warm start after a failure */
    return core_err_set(err, CORE_E_NOCONV, __func__,
                        "cavitation active set did not settle within %zu sweeps", ws->max_active);
}

/* Integration weights over both halves of the film: 2 dth dz, half that on the symmetry
 * plane's cells (j = 0); integrate and perturb inline them. */
static double integrate(const core_film_ws *ws, const double *p, const double *g)
{
    double sum = 0, w0 = 2.0 * ws->dth * (0.5 * ws->dz), w1 = 2.0 * ws->dth * ws->dz;
    for (size_t i = 0, u = 0; i < ws->ni; i++) {
        double gi = g[2 * (ws->periodic ? i : i + 1)];
        for (size_t j = 0; j < ws->nz; j++, u++)
            if (p[u] != 0)
                sum += p[u] * gi * (j == 0 ? w0 : w1); /* weight(ws, u) */
    }
    return sum;
}

void core_film_forces(
    const core_film_ws *ws, size_t n_dof, const double *g, size_t ld, double *q_out)
{
    for (size_t q = 0; q < n_dof; q++)
        q_out[q] = ws->solved ? integrate(ws, ws->p, g + q * ld) : 0.0;
}

/* One linearized solve: kind 0 = displacement of q_r, 1 = velocity of q_r; out[q] receives
 * -dQ_q/d(.) for the n_dof integrands g. */
static core_code perturb(core_film_ws *ws,
                         int static_matrix,
                         const double *gr,
                         int kind,
                         size_t n_dof,
                         const double *g,
                         size_t ld,
                         double *out,
                         size_t stride,
                         core_err *err)
{
    if (static_matrix) {
        if (!ws->static_ready)
            return core_err_set(err, CORE_E_INTERNAL, "core_film_static_stiffness_column",
                                "the static factor was replaced by the linearized one");
    } else if (!ws->pert_ready) {
        /* factor of the linearized problems, with the sub-grid boundary; made on first use
         * so that static-only evaluations (pad tilt iterations) skip it */
        assemble(ws, ws->subgrid);
        size_t bad = band_cholesky(ws->ab, ws->n, ws->kd, ws->oact);
        if (bad != 0)
            return core_err_set(err, CORE_E_INTERNAL, "core_film_coefficients",
                                "linearized Reynolds matrix not positive definite (pivot %zu)",
                                bad);
        ws->pert_ready = 1;
        ws->static_ready = 0;
    }
    if (kind == 0) /* 3 H^2 g per sample, shared by the faces (same rounding as per face) */
        for (size_t k = 0; k < 2 * ws->nt + 1; k++)
            ws->dh3[k] = 3.0 * ws->h[k] * ws->h[k] * gr[k];
    for (size_t u = 0; u < ws->n; u++) {
        double b = 0;
        if (ws->act[u]) {
            const stencil *st = &ws->sten[u];
            if (kind == 0) {
                /* d/dq of the discrete residual at fixed P: conductance change 3 H^2 g on
                 * every face, and the wedge term's change */
                for (int f = 0; f < 4; f++) {
                    if (!st->exists[f])
                        continue;
                    double cg = ws->dh3[st->hs[f]] * st->geo[f];
                    double pn = st->nb[f] == NO_NODE ? 0.0 : ws->p[st->nb[f]];
                    b += cg * (pn - ws->p[u]);
                }
                b -= (gr[st->s + 1] - gr[st->hs[0]]) * st->dzj;
            } else {
                b = -2.0 * gr[st->s] * ws->dth * st->dzj;
            }
        }
        ws->rhs[ordered(ws, u)] = b;
    }
    core_code rc = factor_solve(ws, 0, err);
    if (rc != CORE_OK)
        return rc;
    double w0 = 2.0 * ws->dth * (0.5 * ws->dz), w1 = 2.0 * ws->dth * ws->dz;
    for (size_t q = 0; q < n_dof; q++) {
        const double *gq = g + q * ld;
        double sum = 0;
        for (size_t i = 0, u = 0; i < ws->ni; i++) {
            double gi = gq[2 * (ws->periodic ? i : i + 1)];
            for (size_t j = 0; j < ws->nz; j++, u++)
                if (ws->act[u])
                    sum += ws->rhs[ws->ord[u]] * gi * (j == 0 ? w0 : w1); /* weight(ws, u) */
        }
        out[q * stride] = -sum;
    }
    return CORE_OK;
}

static core_code check_dof(const core_film_ws *ws, size_t n_dof, size_t ld, core_err *err)
{
    if (n_dof == 0 || n_dof > CORE_FILM_MAX_DOF || ld < 2 * ws->nt + 1)
        return core_err_set(err, CORE_E_DIM, "core_film_coefficients",
                            "n_dof %zu must be 1..%d and ld %zu >= %zu samples", n_dof,
                            CORE_FILM_MAX_DOF, ld, 2 * ws->nt + 1);
    if (!ws->solved)
        return core_err_set(err, CORE_E_INTERNAL, "core_film_coefficients",
                            "no static film solution yet");
    return CORE_OK;
}

core_code core_film_coefficients(
    core_film_ws *ws, size_t n_dof, const double *g, size_t ld, double *k, double *c, core_err *err)
{
    core_code rc = check_dof(ws, n_dof, ld, err);
    for (size_t r = 0; rc == CORE_OK && r < n_dof; r++) {
        rc = perturb(ws, 0, g + r * ld, 0, n_dof, g, ld, k + r * n_dof, 1, err);
        if (rc == CORE_OK)
            rc = perturb(ws, 0, g + r * ld, 1, n_dof, g, ld, c + r * n_dof, 1, err);
    }
    return rc;
}

/* Column r of a coefficient matrix by perturb (velocity 0: displacement of q_r, 1: its
 * velocity; stat: on the static problem's factor), with the argument checks of the public
 * column functions (fn names the caller in errors). */
static core_code one_column(core_film_ws *ws,
                            int stat,
                            int velocity,
                            size_t n_dof,
                            const double *g,
                            size_t ld,
                            size_t r,
                            double *col,
                            const char *fn,
                            core_err *err)
{
    core_code rc = check_dof(ws, n_dof, ld, err);
    if (rc == CORE_OK && r >= n_dof)
        rc = core_err_set(err, CORE_E_DIM, fn, "column %zu of %zu", r, n_dof);
    if (rc == CORE_OK)
        rc = perturb(ws, stat, g + r * ld, velocity, n_dof, g, ld, col, 1, err);
    return rc;
}

core_code core_film_stiffness_column(core_film_ws *ws,
                                     size_t n_dof,
                                     const double *g,
                                     size_t ld,
                                     size_t r,
                                     double *k_col,
                                     core_err *err)
{
    return one_column(ws, 0, 0, n_dof, g, ld, r, k_col, __func__, err);
}

core_code core_film_static_stiffness_column(core_film_ws *ws,
                                            size_t n_dof,
                                            const double *g,
                                            size_t ld,
                                            size_t r,
                                            double *k_col,
                                            core_err *err)
{
    return one_column(ws, 1, 0, n_dof, g, ld, r, k_col, __func__, err);
}

core_code core_film_damping_column(core_film_ws *ws,
                                   size_t n_dof,
                                   const double *g,
                                   size_t ld,
                                   size_t r,
                                   double *c_col,
                                   core_err *err)
{
    return one_column(ws, 0, 1, n_dof, g, ld, r, c_col, __func__, err);
}

double core_film_max_pressure(const core_film_ws *ws)
{
    double m = 0;
    if (!ws->solved)
        return 0;
    for (size_t u = 0; u < ws->n; u++)
        if (ws->p[u] > m)
            m = ws->p[u];
    return m;
}

double core_film_petroff(const core_film_ws *ws)
{
    size_t ns = 2 * ws->nt; /* intervals of the sample grid */
    double hs = ws->arc / (double)ns, sum = 0;
    if (ws->periodic) {
        for (size_t s = 0; s < ns; s++)
            sum += 1.0 / ws->h[s];
        sum *= hs;
    } else {
        /* Simpson over an even number of sample intervals */
        for (size_t s = 0; s <= ns; s++) {
            double w = (s == 0 || s == ns) ? 1.0 : (s % 2 ? 4.0 : 2.0);
            sum += w / ws->h[s];
        }
        sum *= hs / 3.0;
    }
    return sum * 2.0 * ws->half_length;
}

void core_film_grid(const core_film_ws *ws, size_t *n_theta_nodes, size_t *n_z_nodes)
{
    if (n_theta_nodes)
        *n_theta_nodes = ws->nt + 1;
    if (n_z_nodes)
        *n_z_nodes = 2 * ws->nz + 1;
}

core_code core_film_pressure_field(const core_film_ws *ws,
                                   double scale,
                                   double *out,
                                   size_t ld,
                                   size_t *n_theta_nodes,
                                   size_t *n_z_nodes,
                                   core_err *err)
{
    size_t nth, nzn;
    core_film_grid(ws, &nth, &nzn);
    if (n_theta_nodes)
        *n_theta_nodes = nth;
    if (n_z_nodes)
        *n_z_nodes = nzn;
    if (!out)
        return CORE_OK;
    if (ld < nth)
        return core_err_set(err, CORE_E_DIM, __func__, "ld %zu < %zu theta nodes", ld, nth);
    core_film_pressure(ws, out, ld);
    for (size_t j = 0; j < nzn; j++)
        for (size_t i = 0; i < nth; i++)
            out[i + j * ld] *= scale;
    return CORE_OK;
}

void core_film_pressure(const core_film_ws *ws, double *out, size_t ld)
{
    size_t nzn = 2 * ws->nz + 1;
    for (size_t jz = 0; jz < nzn; jz++) {
        size_t j = jz > ws->nz ? jz - ws->nz : ws->nz - jz; /* mirror about mid-plane */
        for (size_t k = 0; k <= ws->nt; k++) {
            double v = 0;
            if (ws->solved && j < ws->nz) {
                if (ws->periodic)
                    v = ws->p[(k % ws->nt) * ws->nz + j];
                else if (k > 0 && k < ws->nt)
                    v = ws->p[(k - 1) * ws->nz + j];
            }
            out[k + jz * ld] = v;
        }
    }
}

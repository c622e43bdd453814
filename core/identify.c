/* core/identify.c — bearing k, c identification from force and displacement (see
 * core/identify.h). */
#include "core/identify.h"

#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "core/const.h"
#include "core/mem.h"

struct core_identify_ws {
    size_t m;          /* rows per set */
    size_t n_sets_max; /* capacity of scratch */
    lapack_int lwork;
    double *a;       /* m x 3 scaled R (column-major) for the SVD (destroyed by it) */
    double *a2;      /* m x 3 copy for the least-squares solve (destroyed by it) */
    double *b;       /* m right-hand side, then the solution */
    double *work;    /* lwork */
    double *scratch; /* n_sets_max values for the medians */
};

void core_identify_params_init(core_identify_params *p)
{
    p->n_rows = 3;
    p->samples_per_rev = 0.0;
    p->cond_max = 1e3;
    p->stride = 1;
}

static int params_ok(const core_identify_params *p)
{
    return p && p->n_rows >= 3 && isfinite(p->samples_per_rev) && p->samples_per_rev >= 1.0 &&
           p->samples_per_rev < 1e15 && isfinite(p->cond_max) && p->cond_max >= 1.0 &&
           p->stride >= 1;
}

static size_t row_offset(const core_identify_params *p, size_t j)
{
    return (size_t)llround((double)j * p->samples_per_rev);
}

size_t core_identify_n_sets(size_t n, const core_identify_params *p)
{
    if (!params_ok(p))
        return 0;
    size_t span = row_offset(p, p->n_rows - 1);
    if (n <= span)
        return 0;
    return (n - 1 - span) / p->stride + 1;
}

core_identify_ws *core_identify_ws_create(size_t n_rows, size_t n_sets_max, core_err *err)
{
    if (n_rows < 3) {
        core_err_set(err, CORE_E_INVALID, __func__, "a set needs at least 3 rows");
        return NULL;
    }
    if (n_rows > (size_t)INT32_MAX / 3 || n_sets_max > SIZE_MAX / sizeof(double)) {
        core_err_set(err, CORE_E_LIMIT, __func__, "too many rows or sets");
        return NULL;
    }
    core_identify_ws *ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto nomem;
    ws->m = n_rows;
    ws->n_sets_max = n_sets_max;
    ws->a = core_malloc(3 * n_rows * sizeof *ws->a);
    ws->a2 = core_malloc(3 * n_rows * sizeof *ws->a2);
    ws->b = core_malloc(n_rows * sizeof *ws->b);
    ws->scratch = core_malloc(n_sets_max * sizeof *ws->scratch);
    if (!ws->a || !ws->a2 || !ws->b || !ws->scratch)
        goto nomem;
    {
        lapack_int m = (lapack_int)n_rows;
        double q1 = 0.0, q2 = 0.0, s[3];
        lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'N', m, 3, ws->a, m, s, NULL,
                                              1, NULL, 1, &q1, -1);
        if (info == 0)
            info = LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', m, 3, 1, ws->a2, m, ws->b, m, &q2, -1);
        if (info != 0) {
            core_identify_ws_destroy(ws);
            core_err_set(err, CORE_E_INTERNAL, __func__, "LAPACK workspace query failed (%d)",
                         (int)info);
            return NULL;
        }
        double q = q1 > q2 ? q1 : q2;
        ws->lwork = (lapack_int)q;
        if (ws->lwork < 1)
            ws->lwork = 1;
    }
    ws->work = core_malloc((size_t)ws->lwork * sizeof *ws->work);
    if (!ws->work)
        goto nomem;
    return ws;
nomem:
    core_identify_ws_destroy(ws);
    core_err_set(err, CORE_E_NOMEM, "core_identify_ws_create",
                 "out of memory for the identification workspace");
    return NULL;
}

void core_identify_ws_destroy(core_identify_ws *ws)
{
    if (!ws)
        return;
    core_free(ws->a);
    core_free(ws->a2);
    core_free(ws->b);
    core_free(ws->work);
    core_free(ws->scratch);
    core_free(ws);
}

/* One set: fills st from rows idx[j] = s + row_offset(j). */
static core_code solve_set(const double *fx,
                           const double *fy,
                           const double *ux,
                           const double *uy,
                           const double *vx,
                           const double *vy,
                           size_t s,
                           const core_identify_params *p,
                           core_identify_ws *ws,
                           core_identify_set *st,
                           core_err *err)
{
    size_t m = ws->m;
    lapack_int lm = (lapack_int)m;
    double norm[3] = {0.0, 0.0, 0.0};
    for (size_t j = 0; j < m; j++) {
        size_t r = s + row_offset(p, j);
        double row[3] = {ux[r] * ux[r] + uy[r] * uy[r], vx[r] * vx[r] + vy[r] * vy[r],
                         2.0 * (ux[r] * vx[r] + uy[r] * vy[r])};
        for (size_t c = 0; c < 3; c++) {
            ws->a[j + c * m] = row[c];
            norm[c] += row[c] * row[c];
        }
        ws->b[j] = fx[r] * fx[r] + fy[r] * fy[r];
    }
    st->sample = s;
    st->phase = 2.0 * CORE_PI * fmod((double)s, p->samples_per_rev) / p->samples_per_rev;
    st->alpha = atan2(uy[s], ux[s]);
    st->k = NAN;
    st->c = NAN;
    st->cond = INFINITY;
    st->status = CORE_IDENTIFY_ILL_CONDITIONED;
    for (size_t c = 0; c < 3; c++) {
        norm[c] = sqrt(norm[c]);
        if (!(norm[c] > 0.0))
            return CORE_OK;
    }
    /* Unit columns: the condition number no longer depends on the units of u and f. */
    for (size_t c = 0; c < 3; c++)
        for (size_t j = 0; j < m; j++) {
            ws->a[j + c * m] /= norm[c];
            ws->a2[j + c * m] = ws->a[j + c * m];
        }
    double sv[3];
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'N', 'N', lm, 3, ws->a, lm, sv, NULL, 1,
                                          NULL, 1, ws->work, ws->lwork);
    if (info < 0)
        return core_err_set(err, CORE_E_INTERNAL, "core_identify_run", "dgesvd argument %d",
                            (int)-info);
    if (info > 0 || !(sv[2] > 0.0))
        return CORE_OK; /* no SVD convergence or exactly singular: reject the set */
    st->cond = sv[0] / sv[2];
    if (st->cond > p->cond_max)
        return CORE_OK;
    /* a2 and b are destroyed: b's first 3 entries become the scaled solution. */
    info = LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', lm, 3, 1, ws->a2, lm, ws->b, lm, ws->work,
                              ws->lwork);
    if (info < 0)
        return core_err_set(err, CORE_E_INTERNAL, "core_identify_run", "dgels argument %d",
                            (int)-info);
    if (info > 0)
        return CORE_OK;
    double k2 = ws->b[0] / norm[0], c2 = ws->b[1] / norm[1];
    if (!(k2 > 0.0 && c2 > 0.0 && isfinite(k2) && isfinite(c2))) {
        st->status = CORE_IDENTIFY_UNPHYSICAL;
        return CORE_OK;
    }
    st->k = sqrt(k2);
    st->c = sqrt(c2);
    st->status = CORE_IDENTIFY_ACCEPTED;
    return CORE_OK;
}

core_code core_identify_run(const double *fx,
                            const double *fy,
                            const double *ux,
                            const double *uy,
                            const double *vx,
                            const double *vy,
                            size_t n,
                            const core_identify_params *p,
                            core_identify_ws *ws,
                            core_identify_set *sets,
                            size_t n_sets_cap,
                            size_t *n_sets,
                            core_err *err)
{
    if (!fx || !fy || !ux || !uy || !vx || !vy || !ws || !sets || !n_sets)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "force, displacement, velocity, workspace and outputs needed");
    *n_sets = 0;
    if (!params_ok(p))
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "need rows >= 3, samples per revolution >= 1, condition limit >= 1 "
                            "and stride >= 1");
    if (p->n_rows != ws->m)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "workspace made for %zu rows, parameters ask %zu", ws->m, p->n_rows);
    size_t total = core_identify_n_sets(n, p);
    if (total == 0)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "record of %zu samples is shorter than %zu revolutions", n,
                            p->n_rows - 1);
    if (total > n_sets_cap)
        return core_err_set(err, CORE_E_DIM, __func__, "output holds %zu sets, need %zu",
                            n_sets_cap, total);
    const double *ch[6] = {fx, fy, ux, uy, vx, vy};
    static const char *const names[6] = {"fx", "fy", "ux", "uy", "vx", "vy"};
    for (size_t c = 0; c < 6; c++)
        for (size_t i = 0; i < n; i++)
            if (!isfinite(ch[c][i]))
                return core_err_set(err, CORE_E_NONFINITE, __func__, "%s sample %zu is not finite",
                                    names[c], i);
    for (size_t t = 0; t < total; t++) {
        core_code rc = solve_set(fx, fy, ux, uy, vx, vy, t * p->stride, p, ws, &sets[t], err);
        if (rc != CORE_OK)
            return rc;
    }
    *n_sets = total;
    return CORE_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double quantile(const double *x, size_t m, double q)
{
    double h = (double)(m - 1) * q;
    size_t lo = (size_t)floor(h);
    size_t hi = lo + 1 < m ? lo + 1 : lo;
    return x[lo] + (h - (double)lo) * (x[hi] - x[lo]);
}

core_code core_identify_summarize(const core_identify_set *sets,
                                  size_t n,
                                  core_identify_ws *ws,
                                  core_identify_summary *out,
                                  core_err *err)
{
    if (!sets || !ws || !out)
        return core_err_set(err, CORE_E_INVALID, __func__, "sets, workspace and output needed");
    out->k = out->c = out->k_iqr = out->c_iqr = NAN;
    out->n_accepted = 0;
    out->accepted_fraction = 0.0;
    if (n == 0 || n > ws->n_sets_max)
        return core_err_set(err, CORE_E_DIM, __func__, "%zu sets for a workspace of %zu", n,
                            ws->n_sets_max);
    double res[4];
    for (size_t pass = 0; pass < 2; pass++) {
        size_t m = 0;
        for (size_t i = 0; i < n; i++)
            if (sets[i].status == CORE_IDENTIFY_ACCEPTED)
                ws->scratch[m++] = pass == 0 ? sets[i].k : sets[i].c;
        out->n_accepted = m;
        if (m == 0)
            return core_err_set(err, CORE_E_SINGULAR, __func__,
                                "no row set is well conditioned (all %zu rejected)", n);
        qsort(ws->scratch, m, sizeof *ws->scratch, cmp_double);
        res[2 * pass] = quantile(ws->scratch, m, 0.5);
        res[2 * pass + 1] = quantile(ws->scratch, m, 0.75) - quantile(ws->scratch, m, 0.25);
    }
    out->k = res[0];
    out->k_iqr = res[1];
    out->c = res[2];
    out->c_iqr = res[3];
    out->accepted_fraction = (double)out->n_accepted / (double)n;
    return CORE_OK;
}

core_code core_identify_polar(const core_identify_set *sets,
                              size_t n,
                              size_t n_bins,
                              double *k_mean,
                              double *c_mean,
                              size_t *count,
                              core_err *err)
{
    if ((n > 0 && !sets) || !k_mean || !c_mean || !count || n_bins == 0)
        return core_err_set(err, CORE_E_INVALID, __func__, "sets, outputs and bins > 0 needed");
    for (size_t b = 0; b < n_bins; b++) {
        k_mean[b] = 0.0;
        c_mean[b] = 0.0;
        count[b] = 0;
    }
    for (size_t i = 0; i < n; i++) {
        if (sets[i].status != CORE_IDENTIFY_ACCEPTED)
            continue;
        size_t b = (size_t)(sets[i].phase / (2.0 * CORE_PI) * (double)n_bins);
        if (b >= n_bins)
            b = n_bins - 1;
        k_mean[b] += sets[i].k;
        c_mean[b] += sets[i].c;
        count[b]++;
    }
    for (size_t b = 0; b < n_bins; b++) {
        k_mean[b] = count[b] ? k_mean[b] / (double)count[b] : NAN;
        c_mean[b] = count[b] ? c_mean[b] / (double)count[b] : NAN;
    }
    return CORE_OK;
}

core_code core_identify_velocity(const double *u, size_t n, double fs, double *v, core_err *err)
{
    if (!u || !v)
        return core_err_set(err, CORE_E_INVALID, __func__, "displacement and output needed");
    if (!isfinite(fs) || !(fs > 0.0))
        return core_err_set(err, CORE_E_INVALID, __func__, "sample rate must be > 0");
    if (n < 3)
        return core_err_set(err, CORE_E_DIM, __func__, "need at least 3 samples");
    for (size_t i = 0; i < n; i++)
        if (!isfinite(u[i]))
            return core_err_set(err, CORE_E_NONFINITE, __func__,
                                "displacement sample %zu is not finite", i);
    double h2 = 0.5 * fs;
    v[0] = (-3.0 * u[0] + 4.0 * u[1] - u[2]) * h2;
    v[n - 1] = (3.0 * u[n - 1] - 4.0 * u[n - 2] + u[n - 3]) * h2;
    for (size_t i = 1; i + 1 < n; i++)
        v[i] = (u[i + 1] - u[i - 1]) * h2;
    return CORE_OK;
}

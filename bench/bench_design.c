/* bench/bench_design.c — the design-review analyses (issue 17 "Benchmark"):
 * 1. frf with 1000 frequencies (0.1 ... 20 Hz, three outputs) on the 45 MW example through
 *    api_job on one chunk, per frequency against one bare LAPACK zgesv of the same size in the
 *    same run (the overhead of assembly, copies and the result document), and core_frf (banded
 *    zgbsv) on a 512-element refinement of the same unit (core API; api/ takes such a mesh for
 *    frf up to API_MAX_NODES), per frequency, against one dense zgesv of that size.
 *    Then direct banded against modal superposition (core_frf_modal, docs/frf.md) on both, 1000
 *    frequencies each: times, ratio and max relative error in the same run (the refinement's
 *    all-roots dense eigen-solve takes about a minute).
 * 2. ucs with 61 stiffnesses (1e7 ... 1e11 N/m) on the 45 MW example through api_job, per
 *    stiffness against one modal analysis (core_eig_modes at rated speed) of the same unit.
 * 3. The design report (api/analysis/design/design_report.h) of the 45 MW example: target < 2 s.
 * Medians of DSN_REPS runs after a warm-up; figures and ratios only. Run from the repository
 * root. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/analysis/design/design_report.h"
#include "api/job.h"
#include "api/unit.h"
#include "bench/bench.h"
#include "core/eig.h"
#include "core/fe.h"
#include "core/frf.h"

#define DSN_REPS 3
#define DSN_UNIT "examples/kaplan_45mw.json"
#define DSN_FRF                                                                                    \
    "{\"type\":\"frf\",\"speed_rpm\":125,\"frequency_hz\":{\"from\":0.1,\"to\":20,\"steps\":"      \
    "1000},\"input\":{\"at\":\"turbine runner\",\"direction\":\"x\"},\"outputs\":[{\"at\":"        \
    "\"turbine runner\",\"direction\":\"x\"},{\"at\":\"turbine runner\",\"direction\":\"y\"},"     \
    "{\"at\":\"upper generator guide\",\"direction\":\"x\"}]}"
#define DSN_UCS                                                                                    \
    "{\"type\":\"ucs\",\"stiffness\":{\"from\":1e7,\"to\":1e11,\"steps\":61},\"modes\":4}"
#define DSN_FINE_ELEMENTS 512

static double dsn_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int dsn_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static char *dsn_read(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = malloc(1 << 20);
    *len = buf ? fread(buf, 1, (1 << 20) - 1, f) : 0;
    fclose(f);
    if (buf)
        buf[*len] = '\0';
    return buf;
}

/* One api_job on one chunk: seconds, < 0 on failure. */
static double dsn_job(const char *unit, const char *req)
{
    api_job *job = NULL;
    api_report rep;
    core_err err;
    core_err_clear(&err);
    char *out = NULL;
    double t0 = dsn_now(), t = -1;
    if (api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL) == CORE_OK &&
        api_job_run_chunk(job, 0, 1, NULL, NULL, &err) == CORE_OK &&
        api_job_finish(job, &out, &err) == CORE_OK)
        t = dsn_now() - t0;
    else
        fprintf(stderr, "bench_design: job failed: %s %s\n", rep.n ? rep.errors[0].detail : "",
                err.detail);
    api_free(out);
    api_job_destroy(job);
    return t;
}

static double dsn_job_median(const char *unit, const char *req)
{
    double t[DSN_REPS];
    if (dsn_job(unit, req) < 0)
        return -1;
    for (int r = 0; r < DSN_REPS; r++)
        if ((t[r] = dsn_job(unit, req)) < 0)
            return -1;
    qsort(t, DSN_REPS, sizeof t[0], dsn_cmp);
    return t[DSN_REPS / 2];
}

/* Seconds per bare dense zgesv of the model's dynamic stiffness at 5 Hz (median of reps). */
static double dsn_bare_zgesv(const core_model *m, int reps)
{
    size_t n = core_model_n_dof(m), nn = n * n;
    double *r = malloc(4 * nn * sizeof *r);
    double complex *a = malloc(nn * sizeof *a), *x = malloc(n * sizeof *x);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    double t[20], res = -1, w = 2 * 3.14159265358979323846 * 5;
    reps = reps < 1 ? 1 : reps > 20 ? 20 : reps;
    if (r && a && x && ipiv &&
        core_model_assemble(m, 13.09, r, r + nn, r + 2 * nn, r + 3 * nn, NULL) == CORE_OK) {
        for (int k = 0; k < reps; k++) {
            double t0 = dsn_now();
            for (size_t e = 0; e < nn; e++)
                a[e] = r[3 * nn + e] - w * w * r[e] + I * w * (r[nn + e] + 13.09 * r[2 * nn + e]);
            memset(x, 0, n * sizeof *x);
            x[0] = 1;
            LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, a, (lapack_int)n, ipiv, x,
                               (lapack_int)n);
            t[k] = dsn_now() - t0;
        }
        qsort(t, (size_t)reps, sizeof t[0], dsn_cmp);
        res = t[reps / 2];
    }
    free(r);
    free(a);
    free(x);
    free(ipiv);
    return res;
}

/* The unit refined to about `elements` shaft elements (NULL on failure). */
static core_model *dsn_refined(const core_unit *u, size_t elements)
{
    size_t total = 0;
    for (size_t i = 0; i < u->n_sections; i++)
        total += u->sections[i].elements;
    core_section *s = malloc(u->n_sections * sizeof *s);
    core_model *m = NULL;
    if (s && total > 0) {
        for (size_t i = 0; i < u->n_sections; i++) {
            s[i] = u->sections[i];
            s[i].elements = (s[i].elements * elements + total / 2) / total;
            s[i].elements = s[i].elements ? s[i].elements : 1;
        }
        core_unit fine = *u;
        fine.sections = s;
        if (core_model_create(&fine, &m, NULL) != CORE_OK)
            m = NULL;
    }
    free(s);
    return m;
}

static size_t dsn_input(const core_model *m)
{
    size_t t = core_model_turbine_node(m);
    return core_dof(t == (size_t)-1 ? 0 : t, CORE_DOF_X);
}

/* Seconds per frequency of core_frf (100 frequencies) on the unit refined to about
 * DSN_FINE_ELEMENTS shaft elements; *n_dof gets its size, *dense one dense zgesv's seconds. */
static double dsn_fine_frf(const core_unit *u, size_t *n_dof, double *dense)
{
    core_model *m = dsn_refined(u, DSN_FINE_ELEMENTS);
    core_frf *f = NULL;
    double w[100], res = -1;
    for (int i = 0; i < 100; i++)
        w[i] = 2 * 3.14159265358979323846 * (0.1 + 0.2 * i);
    if (m) {
        *n_dof = core_model_n_dof(m);
        size_t in = dsn_input(m);
        if (core_frf_create(m, 13.09, w, 100, in, &in, 1, &f, NULL) == CORE_OK) {
            double t0 = dsn_now();
            if (core_frf_run_range(f, 0, 100, NULL, NULL, NULL) == CORE_OK)
                res = (dsn_now() - t0) / 100;
            *dense = dsn_bare_zgesv(m, 1);
        }
    }
    core_frf_destroy(f);
    core_model_destroy(m);
    return res;
}

/* Direct banded (core_frf) against modal superposition (core_frf_modal) at the rated spin on
 * model, 1000 frequencies 0.1 ... 20 Hz, input runner x, outputs runner x, y and the first
 * guide x: times (medians of DSN_REPS on small models; one run where the modal dense O(n^3)
 * eigen-solve takes seconds), the error of all roots and, with search, the fewest roots
 * (doubling from 8, static residual on) reaching 1e-8. Without search (the refinement): a
 * truncated sum costs the same dense eigen-solve in core_frf_modal, so it cannot be faster. */
static int dsn_frf_modal(const core_model *m, const char *label, int search)
{
    enum { NF = 1000, NO = 3 };
    double *w = malloc(NF * sizeof *w);
    double complex *d = malloc(2 * NF * NO * sizeof *d), *h = d ? d + NF * NO : NULL;
    size_t in = dsn_input(m);
    size_t outs[NO] = {in, in + 1, core_dof(core_model_bearing_node(m, 0), CORE_DOF_X)};
    size_t n2 = 2 * core_model_n_dof(m), used = 0, reach = 0;
    core_frf *f = NULL;
    int rc = -1;
    if (!w || !d)
        goto out;
    for (int i = 0; i < NF; i++)
        w[i] = 2 * 3.14159265358979323846 * (0.1 + 19.9 * i / (NF - 1));
    int reps = n2 <= 1000 ? DSN_REPS : 1;
    double td[DSN_REPS], tm[DSN_REPS], ts[DSN_REPS];
    for (int r = 0; r < reps; r++) {
        core_frf_destroy(f);
        f = NULL;
        double t0 = dsn_now();
        if (core_frf_create(m, 13.09, w, NF, in, outs, NO, &f, NULL) != CORE_OK ||
            core_frf_run_range(f, 0, NF, NULL, NULL, NULL) != CORE_OK)
            goto out;
        td[r] = dsn_now() - t0;
        t0 = dsn_now();
        if (core_frf_modal(m, 13.09, w, NF, in, outs, NO, 0, 0, h, &used, NULL) != CORE_OK)
            goto out;
        tm[r] = dsn_now() - t0;
    }
    qsort(td, (size_t)reps, sizeof td[0], dsn_cmp);
    qsort(tm, (size_t)reps, sizeof tm[0], dsn_cmp);
    double t_direct = td[reps / 2], t_all = tm[reps / 2];
    for (size_t i = 0; i < NF; i++)
        for (size_t o = 0; o < NO; o++)
            d[i * NO + o] = core_frf_h(f, i, o);
    double e_all = core_frf_error(h, d, NF, NO), t_n = -1, e_n = -1;
    for (size_t nm = 8; search && nm < n2 && !reach; nm *= 2) {
        for (int r = 0; r < reps; r++) {
            double t0 = dsn_now();
            if (core_frf_modal(m, 13.09, w, NF, in, outs, NO, nm, 1, h, &used, NULL) != CORE_OK)
                goto out;
            ts[r] = dsn_now() - t0;
        }
        qsort(ts, (size_t)reps, sizeof ts[0], dsn_cmp);
        t_n = ts[reps / 2];
        e_n = core_frf_error(h, d, NF, NO);
        if (e_n <= 1e-8)
            reach = used;
    }
    printf("design frf %s (%zu DOF, 1000 frequencies): direct banded %.4f s; modal all %zu roots "
           "%.4f s (ratio modal/direct %.2f, error %.2g)",
           label, n2 / 2, t_direct, n2, t_all, t_all / t_direct, e_all);
    if (reach)
        printf("; modal %zu roots + static residual %.4f s (ratio %.2f, error %.2g)\n", reach, t_n,
               t_n / t_direct, e_n);
    else
        printf(search ? "; no truncation below all roots reaches 1e-8\n"
                      : "; truncation: the same dense eigen-solve, not timed\n");
    rc = 0;
out:
    core_frf_destroy(f);
    free(d);
    free(w);
    return rc;
}

int bench_design(void)
{
    size_t len = 0;
    char *unit = dsn_read(DSN_UNIT, &len);
    api_unit *au = NULL;
    core_model *m = NULL;
    api_report rep;
    int status = 1;
    if (!unit || api_unit_parse(unit, len, &au, &rep) != CORE_OK ||
        core_model_create(api_unit_core(au), &m, NULL) != CORE_OK) {
        fprintf(stderr, "bench_design: cannot load %s\n", DSN_UNIT);
        goto done;
    }
    double t_frf = dsn_job_median(unit, DSN_FRF), bare = dsn_bare_zgesv(m, 20);
    size_t fine_n = 0;
    double dense = -1, fine = dsn_fine_frf(api_unit_core(au), &fine_n, &dense);
    if (t_frf < 0 || bare < 0 || fine < 0 || dense < 0)
        goto done;
    printf("design frf: 1000 frequencies x 3 outputs on %zu DOF in %.3f s (%.3f ms/frequency); "
           "bare zgesv %.3f ms: ratio %.2f\n",
           core_model_n_dof(m), t_frf, t_frf, bare * 1e3, t_frf / 1000 / bare);
    printf("design frf: %d-element refinement, %zu DOF: %.3f ms/frequency (banded zgbsv; "
           "%.2f s for 1000 frequencies); one dense zgesv %.1f ms: speed-up %.0f\n",
           DSN_FINE_ELEMENTS, fine_n, fine * 1e3, fine * 1000, dense * 1e3, dense / fine);
    if (dsn_frf_modal(m, "45 MW example", 1) != 0)
        goto done;
    core_model *fm = dsn_refined(api_unit_core(au), DSN_FINE_ELEMENTS);
    int frc = fm ? dsn_frf_modal(fm, "512-element refinement", 0) : -1;
    core_model_destroy(fm);
    if (frc != 0)
        goto done;
    double t_ucs = dsn_job_median(unit, DSN_UCS);
    core_eig_ws *ws = core_eig_ws_create(m, NULL);
    core_modes *md = core_modes_create(core_model_n_dof(m), core_model_n_nodes(m), 10, NULL);
    double tm[DSN_REPS];
    for (int r = 0; ws && md && r < DSN_REPS; r++) {
        double t0 = dsn_now();
        core_eig_modes(m, 13.09, ws, md, NULL);
        tm[r] = dsn_now() - t0;
    }
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
    if (t_ucs < 0)
        goto done;
    qsort(tm, DSN_REPS, sizeof tm[0], dsn_cmp);
    printf("design ucs: 61 stiffnesses x 4 modes in %.3f s (%.2f ms/stiffness); one modal "
           "analysis %.2f ms: ratio %.2f\n",
           t_ucs, t_ucs / 61 * 1e3, tm[DSN_REPS / 2] * 1e3, t_ucs / 61 / tm[DSN_REPS / 2]);
    double tr[DSN_REPS];
    for (int r = 0; r < DSN_REPS; r++) {
        char *html = NULL;
        double t0 = dsn_now();
        if (api_design_report(unit, strlen(unit), DSN_UNIT, &html, &rep) != CORE_OK)
            goto done;
        tr[r] = dsn_now() - t0;
        api_free(html);
    }
    qsort(tr, DSN_REPS, sizeof tr[0], dsn_cmp);
    printf("design report: %.3f s (target < 2 s)\n", tr[DSN_REPS / 2]);
    status = 0;
done:
    core_model_destroy(m);
    api_unit_destroy(au);
    free(unit);
    return status;
}

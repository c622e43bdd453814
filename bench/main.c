/* bench/main.c — numerics benchmark of `make bench` (issue 2, "Benchmark").
 *
 * Campbell sweep of a unit (default examples/kaplan_45mw.json) at 101 speeds from 0 to twice
 * the rated speed through the core API, on one thread, timed per speed and compared with the
 * bare LAPACK eigen-solve (dgeev_work, right eigenvectors, as the core needs them) of the same
 * state matrices in the same run. Then the same sweep split into two chunks that this program
 * runs on two pthreads (core itself is thread-free), reported as speed-up over one thread,
 * with a check that the merged result is bit-identical to the one-thread result.
 *
 * Prints figures and ratios only; the exit status reports errors, never timing.
 * $BENCH_ONLY=part,part (campbell, bifurcation, bearing, sweep, measure, csv, design, eig,
 * mesh, queue) runs just those.
 *   usage: run [UNIT.json] [repetitions]      (run with OPENBLAS_NUM_THREADS=1) */
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/report.h"
#include "api/unit.h"
#include "bench/bench.h"
#include "core/campbell.h"
#include "core/eig.h"
#include "core/err.h"
#include "core/fe.h"

#define N_SPEEDS     101
#define DEFAULT_REPS 5
#define MAX_REPS     50
#define PI           3.14159265358979323846

static const double orders[] = {1.0, 2.0};

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

char *bench_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0) {
        long n = ftell(f);
        if (n >= 0 && fseek(f, 0, SEEK_SET) == 0) {
            buf = malloc((size_t)n + 1);
            if (buf && fread(buf, 1, (size_t)n, f) == (size_t)n) {
                buf[n] = '\0';
                if (len)
                    *len = (size_t)n;
            } else {
                free(buf);
                buf = NULL;
            }
        }
    }
    fclose(f);
    return buf;
}

static void print_err(const char *what, const core_err *err)
{
    fprintf(stderr, "bench: %s: %s (%s): %s\n", what, core_code_name(err->code), err->where,
            err->detail);
}

static core_campbell_opts campbell_opts(void)
{
    core_campbell_opts o;
    memset(&o, 0, sizeof o);
    o.n_modes = BENCH_TRACK_MODES;
    o.n_orders = sizeof orders / sizeof orders[0];
    o.orders = orders;
    return o;
}

/* ---- Campbell through the core API ------------------------------------------------------ */

typedef struct chunk {
    core_campbell *cb;
    size_t i0, i1;
    core_code rc;
    core_err err;
} chunk;

static void *chunk_main(void *arg)
{
    chunk *c = arg;
    core_err_clear(&c->err);
    c->rc = core_campbell_run_range(c->cb, c->i0, c->i1, NULL, NULL, &c->err);
    return NULL;
}

core_code bench_campbell_sweep(const core_model *model,
                               const double *omegas,
                               size_t n,
                               core_eig_solver solver,
                               int n_threads,
                               core_campbell **out,
                               double *seconds,
                               core_err *err)
{
    core_campbell_opts opts = campbell_opts();
    core_campbell *cb = NULL;
    chunk ch[2];
    pthread_t tid[2];
    core_code rc;
    double t0 = bench_now();

    *out = NULL;
    rc = core_campbell_create(model, omegas, n, &opts, &cb, err);
    if (rc == CORE_OK)
        rc = core_campbell_set_solver(cb, solver, err);
    if (rc != CORE_OK)
        goto done;
    if (n_threads <= 1) {
        rc = core_campbell_run_range(cb, 0, n, NULL, NULL, err);
    } else {
        int started = 0;
        for (int k = 0; k < 2; k++) {
            ch[k].cb = cb;
            ch[k].i0 = k * n / 2;
            ch[k].i1 = (k + 1) * n / 2;
            ch[k].rc = CORE_E_INTERNAL;
            if (pthread_create(&tid[k], NULL, chunk_main, &ch[k]) != 0)
                break;
            started++;
        }
        for (int k = 0; k < started; k++)
            pthread_join(tid[k], NULL);
        rc = CORE_OK;
        if (started < 2)
            rc = core_err_set(err, CORE_E_INTERNAL, __func__, "pthread_create failed");
        for (int k = 0; k < started && rc == CORE_OK; k++) {
            if (ch[k].rc != CORE_OK) {
                *err = ch[k].err;
                rc = ch[k].rc;
            }
        }
    }
    if (rc != CORE_OK)
        goto done;
    rc = core_campbell_finish(cb, err);
done:
    *seconds = bench_now() - t0;
    if (rc != CORE_OK) {
        core_campbell_destroy(cb);
        return rc;
    }
    *out = cb;
    return CORE_OK;
}

size_t bench_campbell_differences(const core_campbell *a, const core_campbell *b)
{
    size_t nt = core_campbell_n_tracks(a), ns = core_campbell_n_speeds(a), d = 0;
    if (nt != core_campbell_n_tracks(b) || ns != core_campbell_n_speeds(b))
        return (size_t)-1;
    for (size_t t = 0; t < nt; t++) {
        for (size_t s = 0; s < ns; s++) {
            double wa = core_campbell_wd(a, t, s), wb = core_campbell_wd(b, t, s);
            double za = core_campbell_zeta(a, t, s), zb = core_campbell_zeta(b, t, s);
            int same_w = (isnan(wa) && isnan(wb)) || memcmp(&wa, &wb, sizeof wa) == 0;
            int same_z = (isnan(za) && isnan(zb)) || memcmp(&za, &zb, sizeof za) == 0;
            if (!same_w || !same_z || core_campbell_whirl(a, t, s) != core_campbell_whirl(b, t, s))
                d++;
        }
    }
    if (core_campbell_n_critical(a) != core_campbell_n_critical(b))
        d++;
    return d;
}

/* ---- the bare eigen-solve ---------------------------------------------------------------- */

typedef struct bare {
    size_t n, nn;      /* n_dof, state size 2 n_dof */
    double *a_all;     /* n_speeds state matrices, nn x nn column-major each */
    double *a_work;    /* copies handed to dgeev (destroyed by it) */
    double *wr, *wi;   /* nn eigenvalues per speed (kept for the cross-check) */
    double *vr, *work; /* right eigenvectors (scratch), LAPACK workspace */
    lapack_int lwork;
} bare;

static void bare_free(bare *b)
{
    free(b->a_all);
    free(b->a_work);
    free(b->wr);
    free(b->wi);
    free(b->vr);
    free(b->work);
}

/* A = [[0, I], [-M^-1 K, -M^-1 (C + omega G)]] at each speed, assembled once. Returns 1 when
 * M is singular (massless DOFs: no plain dgeev form), 0 on success, -1 on other failures. */
static int bare_build(bare *b, const core_model *model, const double *omegas, size_t n_speeds)
{
    size_t n = core_model_n_dof(model), nn = 2 * n;
    double *M = malloc(n * n * sizeof *M), *C = malloc(n * n * sizeof *C);
    double *G = malloc(n * n * sizeof *G), *K = malloc(n * n * sizeof *K);
    lapack_int *ipiv = malloc(n * sizeof *ipiv);
    int status = -1;
    core_err err;

    memset(b, 0, sizeof *b);
    b->n = n;
    b->nn = nn;
    b->a_all = calloc(n_speeds * nn * nn, sizeof *b->a_all);
    b->a_work = malloc(n_speeds * nn * nn * sizeof *b->a_work);
    b->wr = malloc(n_speeds * nn * sizeof *b->wr);
    b->wi = malloc(n_speeds * nn * sizeof *b->wi);
    b->vr = malloc(nn * nn * sizeof *b->vr);
    if (!M || !C || !G || !K || !ipiv || !b->a_all || !b->a_work || !b->wr || !b->wi || !b->vr)
        goto done;
    for (size_t s = 0; s < n_speeds; s++) {
        double *A = b->a_all + s * nn * nn;
        double w = omegas[s];
        core_err_clear(&err);
        if (core_model_assemble(model, w, M, C, G, K, &err) != CORE_OK) {
            print_err("core_model_assemble", &err);
            goto done;
        }
        for (size_t j = 0; j < n * n; j++)
            C[j] += w * G[j];
        if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, M, (lapack_int)n,
                                ipiv) != 0) {
            status = 1;
            goto done;
        }
        if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)n, M,
                                (lapack_int)n, ipiv, K, (lapack_int)n) != 0 ||
            LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)n, M,
                                (lapack_int)n, ipiv, C, (lapack_int)n) != 0)
            goto done;
        for (size_t i = 0; i < n; i++)
            A[i + (n + i) * nn] = 1.0;
        for (size_t j = 0; j < n; j++) {
            for (size_t i = 0; i < n; i++) {
                A[(n + i) + j * nn] = -K[i + j * n];
                A[(n + i) + (n + j) * nn] = -C[i + j * n];
            }
        }
    }
    {
        double q = 0.0;
        memcpy(b->a_work, b->a_all, nn * nn * sizeof *b->a_work);
        if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)nn, b->a_work,
                               (lapack_int)nn, b->wr, b->wi, NULL, 1, b->vr, (lapack_int)nn, &q,
                               -1) != 0)
            goto done;
        b->lwork = (lapack_int)q;
        b->work = malloc((size_t)b->lwork * sizeof *b->work);
        if (!b->work)
            goto done;
    }
    status = 0;
done:
    free(M);
    free(C);
    free(G);
    free(K);
    free(ipiv);
    return status;
}

/* dgeev_work on fresh copies of every speed's A; returns the seconds spent in dgeev alone,
 * or a negative value on failure. */
static double bare_solve_all(bare *b, size_t n_speeds)
{
    size_t nn = b->nn;
    double t = 0.0;
    memcpy(b->a_work, b->a_all, n_speeds * nn * nn * sizeof *b->a_work);
    for (size_t s = 0; s < n_speeds; s++) {
        double t0 = bench_now();
        lapack_int info = LAPACKE_dgeev_work(
            LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)nn, b->a_work + s * nn * nn, (lapack_int)nn,
            b->wr + s * nn, b->wi + s * nn, NULL, 1, b->vr, (lapack_int)nn, b->work, b->lwork);
        t += bench_now() - t0;
        if (info != 0)
            return -1.0;
    }
    return t;
}

/* Largest relative distance from a core mode's eigenvalue to the nearest bare eigenvalue. */
static double bare_cross_check(const bare *b, const core_campbell *cb)
{
    double worst = 0.0;
    for (size_t s = 0; s < core_campbell_n_speeds(cb); s++) {
        const core_modes *m = core_campbell_modes_at(cb, s);
        for (size_t k = 0; m && k < m->n_modes; k++) {
            double complex l = m->modes[k].lambda;
            double best = INFINITY;
            for (size_t i = 0; i < b->nn; i++) {
                double complex e = b->wr[s * b->nn + i] + I * b->wi[s * b->nn + i];
                double d = cabs(l - e) / fmax(cabs(l), 1e-300);
                if (d < best)
                    best = d;
            }
            if (best > worst)
                worst = best;
        }
    }
    return worst;
}

/* ---- main ---------------------------------------------------------------------------- */

/* $BENCH_ONLY (comma-separated part names: campbell, bifurcation, bearing, sweep, measure, csv,
 * design, eig, mesh, queue)
 * restricts the run to those parts; unset or empty runs them all. */
static int wanted(const char *part)
{
    const char *only = getenv("BENCH_ONLY");
    size_t n = strlen(part);
    if (!only || !*only)
        return 1;
    for (const char *p = only; (p = strstr(p, part)) != NULL; p += n)
        if ((p == only || p[-1] == ',') && (p[n] == '\0' || p[n] == ','))
            return 1;
    return 0;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "examples/kaplan_45mw.json";
    int reps = argc > 2 ? atoi(argv[2]) : DEFAULT_REPS;
    double omegas[N_SPEEDS], t1[MAX_REPS], t2[MAX_REPS], tb[MAX_REPS];
    size_t len = 0;
    char *json = NULL;
    api_unit *unit = NULL;
    core_model *model = NULL;
    core_campbell *cb1 = NULL, *cb2 = NULL;
    bare b;
    int bare_status = -1, status = 1;
    api_report rep;
    core_err err;

    memset(&b, 0, sizeof b);
    if (reps < 1 || reps > MAX_REPS)
        reps = DEFAULT_REPS;
    json = bench_read_file(path, &len);
    if (!json) {
        fprintf(stderr, "bench: cannot read %s\n", path);
        goto done;
    }
    api_report_init(&rep);
    if (api_unit_parse(json, len, &unit, &rep) != CORE_OK) {
        fprintf(stderr, "bench: %s is not a valid unit:\n", path);
        for (size_t i = 0; i < rep.n; i++)
            fprintf(stderr, "  %s: %s\n", rep.errors[i].where, rep.errors[i].detail);
        goto done;
    }
    core_err_clear(&err);
    if (core_model_create(api_unit_core(unit), &model, &err) != CORE_OK) {
        print_err("core_model_create", &err);
        goto done;
    }
    {
        double rated = api_unit_core(unit)->rated_speed;
        double top = rated > 0.0 ? 2.0 * rated : 250.0 * PI / 30.0;
        for (size_t s = 0; s < N_SPEEDS; s++)
            omegas[s] = top * (double)s / (double)(N_SPEEDS - 1);
        printf("bench: unit '%s' (%s), %zu DOF, %d speeds 0 ... %.1f rpm, %zu tracked modes, "
               "orders 1, 2; %d repetitions, medians reported\n",
               api_unit_name(unit), path, core_model_n_dof(model), N_SPEEDS, top * 30.0 / PI,
               (size_t)BENCH_TRACK_MODES, reps);
    }

    if (!wanted("campbell")) {
        status = 0;
        goto parts;
    }
    bare_status = bare_build(&b, model, omegas, N_SPEEDS);
    if (bare_status < 0) {
        fprintf(stderr, "bench: building the state matrices failed\n");
        goto done;
    }

    /* One warm-up of each, then the timed repetitions interleaved, so drifts of a shared
     * machine hit all three alike. */
    for (int r = -1; r < reps; r++) {
        double s1 = 0.0, s2 = 0.0, sb = 0.0;
        core_campbell_destroy(cb1);
        core_campbell_destroy(cb2);
        cb1 = cb2 = NULL;
        core_err_clear(&err);
        if (bench_campbell_sweep(model, omegas, N_SPEEDS, CORE_EIG_AUTO, 1, &cb1, &s1, &err) !=
            CORE_OK) {
            print_err("campbell (1 thread)", &err);
            goto done;
        }
        if (bench_campbell_sweep(model, omegas, N_SPEEDS, CORE_EIG_AUTO, 2, &cb2, &s2, &err) !=
            CORE_OK) {
            print_err("campbell (2 threads)", &err);
            goto done;
        }
        if (bare_status == 0) {
            sb = bare_solve_all(&b, N_SPEEDS);
            if (sb < 0.0) {
                fprintf(stderr, "bench: dgeev failed\n");
                goto done;
            }
        }
        if (r >= 0) {
            t1[r] = s1;
            t2[r] = s2;
            tb[r] = sb;
        }
    }

    {
        double m1 = median(t1, (size_t)reps) * 1e3 / N_SPEEDS;
        double m2 = median(t2, (size_t)reps) * 1e3 / N_SPEEDS;
        size_t diff = bench_campbell_differences(cb1, cb2);
        if (bare_status == 0) {
            double mb = median(tb, (size_t)reps) * 1e3 / N_SPEEDS;
            printf("campbell: %.3f ms/speed, bare dgeev: %.3f ms/speed, ratio %.2f "
                   "(target <= 1.3)\n",
                   m1, mb, m1 / mb);
            printf("bench: eigenvalue cross-check core vs bare dgeev: max relative distance "
                   "%.2e over all reported modes\n",
                   bare_cross_check(&b, cb1));
        } else {
            printf("campbell: %.3f ms/speed, bare dgeev: n/a (singular mass matrix: massless "
                   "DOFs), ratio n/a\n",
                   m1);
        }
        printf("campbell 2 threads (2 chunks): %.3f ms/speed, speed-up %.2f over one thread; "
               "merged result identical to one thread: %s\n",
               m2, m1 / m2, diff == 0 ? "yes" : "NO");
        printf("bench: %zu tracks, %zu critical speeds\n", core_campbell_n_tracks(cb1),
               core_campbell_n_critical(cb1));
        status = diff == 0 ? 0 : 1;
    }
parts:
    if (wanted("bifurcation"))
        status |= bench_bifurcation();
    if (wanted("bearing"))
        status |= bench_bearing();
    if (wanted("sweep"))
        status |= bench_sweep();
    if (wanted("measure"))
        status |= bench_measure();
    if (wanted("csv"))
        status |= bench_csv();
    if (wanted("design"))
        status |= bench_design();
    if (wanted("eig"))
        status |= bench_eig();
    if (wanted("mesh"))
        status |= bench_mesh();
    if (wanted("queue"))
        status |= bench_queue();
done:
    core_campbell_destroy(cb1);
    core_campbell_destroy(cb2);
    bare_free(&b);
    core_model_destroy(model);
    api_unit_destroy(unit);
    free(json);
    return status;
}

/* bench/bench_sweep.c — stability-map benchmark (issue 4 "Benchmark").
 *
 * A 101 x 101 sweep (alpha = hub_z / L in [0, 1], the hub and the rotor body moved together,
 * x l/h in [-0.5, 0.5]) of the B/D generator with the nonlinear pull and 5 % stator
 * eccentricity (examples/generator_70mw_d_5pct.json): a static analysis (stationary point by
 * continuation + eigenvalues of its linearization) per point, through api_job (create, run,
 * finish). Total time and time per point on one chunk (one thread) and on two chunks run on
 * two pthreads, with a check that both results are byte-identical. Target: < 2 s on two
 * cores. Prints figures and ratios, never pass/fail on time; returns nonzero only when
 * something could not be run. Run from the repository root. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/job.h"
#include "api/report.h"
#include "bench/bench.h"
#include "core/err.h"

#define SWP_UNIT "examples/generator_70mw_d_5pct.json"
#define SWP_N    101
#define SWP_REQ                                                                                    \
    "{\"type\":\"sweep\",\"parameters\":[{\"pointers\":[\"/generator/hub_z\","                     \
    "\"/rigid_bodies/0/z\"],\"from\":0,\"to\":6.5,\"steps\":101},{\"pointer\":"                    \
    "\"/generator/rim_offset\",\"from\":-1.5,\"to\":1.5,\"steps\":101}],\"analysis\":{"            \
    "\"type\":\"static\",\"speed_rpm\":125,\"modes\":4}}"

static double swp_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *swp_slurp(const char *path)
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
            } else {
                free(buf);
                buf = NULL;
            }
        }
    }
    fclose(f);
    return buf;
}

typedef struct swp_arg {
    api_job *job;
    size_t k, n;
    core_code rc;
    core_err err;
    double cpu; /* thread CPU time, s */
} swp_arg;

static void *swp_thread(void *p)
{
    swp_arg *a = p;
    struct timespec t0, t1;
    core_err_clear(&a->err);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
    a->rc = api_job_run_chunk(a->job, a->k, a->n, NULL, NULL, &a->err);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
    a->cpu = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    return NULL;
}

/* One map on n_threads chunks (each on its own pthread when > 1): the result, or NULL. */
static char *swp_run(const char *unit, size_t n_threads, double *seconds, double *cpu)
{
    api_job *job = NULL;
    api_report rep;
    char *out = NULL;
    double t0 = swp_now();
    if (api_job_create(unit, strlen(unit), SWP_REQ, strlen(SWP_REQ), &job, &rep, NULL) != CORE_OK) {
        fprintf(stderr, "sweep bench: %s: %s\n", rep.n ? rep.errors[0].where : "",
                rep.n ? rep.errors[0].detail : "");
        return NULL;
    }
    size_t n = api_job_max_chunks(job, n_threads);
    swp_arg args[2];
    pthread_t th[2];
    int ok = 1;
    for (size_t k = 0; k < n && k < 2; k++) {
        args[k] = (swp_arg){job, k, n, CORE_OK, {0}, 0.0};
        if (n == 1)
            swp_thread(&args[k]);
        else if (pthread_create(&th[k], NULL, swp_thread, &args[k]) != 0)
            ok = 0;
    }
    for (size_t k = 0; n > 1 && k < n && k < 2; k++)
        pthread_join(th[k], NULL);
    *cpu = 0;
    for (size_t k = 0; k < n && k < 2; k++)
        *cpu += args[k].cpu;
    for (size_t k = 0; k < n && k < 2; k++)
        if (args[k].rc != CORE_OK) {
            fprintf(stderr, "sweep bench: chunk %zu: %s: %s\n", k, args[k].err.where,
                    args[k].err.detail);
            ok = 0;
        }
    core_err err;
    core_err_clear(&err);
    if (ok && api_job_finish(job, &out, &err) != CORE_OK)
        fprintf(stderr, "sweep bench: finish: %s\n", err.detail);
    api_job_destroy(job);
    *seconds = swp_now() - t0;
    return out;
}

int bench_sweep(void)
{
    char *unit = swp_slurp(SWP_UNIT);
    if (!unit) {
        fprintf(stderr, "sweep bench: cannot read %s\n", SWP_UNIT);
        return 1;
    }
    double t1 = 0, t2 = 0, c1 = 0, c2 = 0;
    char *r1 = swp_run(unit, 1, &t1, &c1);
    char *r2 = r1 ? swp_run(unit, 2, &t2, &c2) : NULL;
    int status = r1 && r2 ? 0 : 1;
    if (!status) {
        const double np = SWP_N * SWP_N;
        const char *c = strstr(r1, "\"counts\"");
        printf("sweep: %d x %d stability map (nonlinear pull, 5 %% stator eccentricity, static "
               "+ stability per point)\n",
               SWP_N, SWP_N);
        printf("  1 thread : %.3f s total, %.1f us per point (%.3f s CPU)\n", t1, 1e6 * t1 / np,
               c1);
        printf("  2 threads: %.3f s total, %.1f us per point, speed-up %.2f (target < 2 s; "
               "%.3f s CPU in the two threads)\n",
               t2, 1e6 * t2 / np, t1 / t2, c2);
        printf("  results identical: %s; %.80s\n", strcmp(r1, r2) == 0 ? "yes" : "NO", c ? c : "");
        if (strcmp(r1, r2) != 0)
            status = 1;
    }
    api_free(r1);
    api_free(r2);
    free(unit);
    return status;
}

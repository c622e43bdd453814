/* bench/bench_bearing.c — guide-bearing benchmark (issue 6 "Benchmark").
 *
 * 1. Coefficients of the 12-pad bearing of T Fig 4 (examples/generator_tilting_pad.json,
 *    bearing 1) at 100 speeds 3 ... 300 rpm through api_job (create + run + finish), on one
 *    core at the default mesh (24 x 8 intervals per pad). Target < 1 s in total. Also prints
 *    how far the default mesh is from a twice finer one (kxx, cxx at 150 rpm, core API), the
 *    meaning of "converged default mesh".
 * 2. Campbell diagram (examples/requests/kaplan_45mw_campbell.json: 0 ... 250 rpm, 101 speeds,
 *    8 modes, orders 1, 2) of the 45 MW unit with typed bearings (examples/kaplan_45mw.json)
 *    and with bearings computed from their geometry
 *    (examples/kaplan_45mw_computed_bearings.json), each through api_job on one chunk.
 *    Target: computed / typed < 2.
 * Medians of BRG_REPS runs after one warm-up. Prints figures and ratios, never pass/fail on
 * time; returns nonzero only when something could not be run. Run from the repository root. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/job.h"
#include "api/report.h"
#include "bench/bench.h"
#include "core/bearing_tilt.h"
#include "core/err.h"

#define BRG_PI    3.14159265358979323846
#define BRG_REPS  3
#define BRG_TFIG4 "examples/generator_tilting_pad.json"
#define BRG_TYPED "examples/kaplan_45mw.json"
#define BRG_COMP  "examples/kaplan_45mw_computed_bearings.json"
#define BRG_CAMPB "examples/requests/kaplan_45mw_campbell.json"
#define BRG_COEF                                                                                   \
    "{\"type\":\"bearing_coefficients\",\"bearing\":\"upper generator guide (T Fig "               \
    "4)\",\"speed_rpm\":{\"from\":3,\"to\":300,\"steps\":100}}"

static double brg_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *brg_slurp(const char *path)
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

/* One job, create + every chunk on this thread + finish; seconds, or < 0 on failure. */
static double brg_job(const char *unit, const char *req)
{
    api_job *job = NULL;
    api_report rep;
    core_err err;
    char *out = NULL;
    double t0 = brg_now(), t = -1;
    core_err_clear(&err);
    if (api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL) != CORE_OK) {
        fprintf(stderr, "bench_bearing: job refused: %s %s\n", rep.n ? rep.errors[0].where : "",
                rep.n ? rep.errors[0].detail : "");
        return -1;
    }
    size_t n = api_job_max_chunks(job, 1);
    for (size_t k = 0; k < n; k++)
        if (api_job_run_chunk(job, k, n, NULL, NULL, &err) != CORE_OK)
            goto done;
    if (api_job_finish(job, &out, &err) != CORE_OK)
        goto done;
    t = brg_now() - t0;
done:
    if (t < 0)
        fprintf(stderr, "bench_bearing: %s: %s\n", core_code_name(err.code), err.detail);
    api_free(out);
    api_job_destroy(job);
    return t;
}

static int brg_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of BRG_REPS timed runs after one warm-up; < 0 on failure. */
static double brg_median(const char *unit, const char *req)
{
    double t[BRG_REPS];
    if (brg_job(unit, req) < 0)
        return -1;
    for (int r = 0; r < BRG_REPS; r++)
        if ((t[r] = brg_job(unit, req)) < 0)
            return -1;
    qsort(t, BRG_REPS, sizeof t[0], brg_cmp);
    return t[BRG_REPS / 2];
}

/* kxx, cxx of the T Fig 4 bearing at 150 rpm, 30 kN, with n_theta x n_z per pad. */
static int brg_mesh(size_t n_theta, size_t n_z, double *kxx, double *cxx)
{
    core_tilt_geom g = {1.1, 0.3, 2.5e-4, 0.028, 12, 26 * BRG_PI / 180, 0.6, 0.0, 15 * BRG_PI / 180,
                        0.0, 0};
    core_bearing_opts o;
    memset(&o, 0, sizeof o);
    o.n_theta = n_theta;
    o.n_z = n_z;
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, &o, NULL);
    core_bearing_result res;
    double load[2] = {30000, 0};
    int ok = ws && core_bearing_tilt_solve(ws, 150 * BRG_PI / 30, load, &res, NULL) == CORE_OK;
    if (ok) {
        *kxx = res.coef.k[0][0];
        *cxx = res.coef.c[0][0];
    }
    core_bearing_tilt_ws_destroy(ws);
    return ok;
}

int bench_bearing(void)
{
    int status = 1;
    char *tfig4 = brg_slurp(BRG_TFIG4), *typed = brg_slurp(BRG_TYPED);
    char *comp = brg_slurp(BRG_COMP), *campb = brg_slurp(BRG_CAMPB);
    if (!tfig4 || !typed || !comp || !campb) {
        fprintf(stderr, "bench_bearing: cannot read the example files (run from the repo root)\n");
        goto done;
    }
    double t_coef = brg_median(tfig4, BRG_COEF);
    if (t_coef < 0)
        goto done;
    double k1 = 0, c1 = 0, k2 = 0, c2 = 0;
    if (!brg_mesh(0, 0, &k1, &c1) || !brg_mesh(48, 16, &k2, &c2))
        goto done;
    printf("bearing: 12-pad T Fig 4 bearing, 100 speeds through api_job: %.3f s total, %.2f ms "
           "per speed (target < 1 s); default mesh 24 x 8 per pad vs 48 x 16 at 150 rpm: kxx "
           "%+.2f %%, cxx %+.2f %%\n",
           t_coef, t_coef * 10, 100 * (k1 / k2 - 1), 100 * (c1 / c2 - 1));
    double t_typed = brg_median(typed, campb), t_comp = brg_median(comp, campb);
    if (t_typed < 0 || t_comp < 0)
        goto done;
    printf("bearing: 45 MW Campbell 101 speeds through api_job: typed bearings %.3f s, computed "
           "bearings %.3f s, ratio %.2f (target < 2)\n",
           t_typed, t_comp, t_comp / t_typed);
    status = 0;
done:
    free(tfig4);
    free(typed);
    free(comp);
    free(campb);
    return status;
}

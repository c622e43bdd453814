/* bench/bench_measure.c — issue 7 benchmark: bearing_load + spectrum of a 10-minute,
 * 18-channel record at 1 kHz (paper C's Porjus bracket: 18 spokes, A = 27 300 mm^2,
 * 83.3 rpm; made in memory by api/synth.c) through api_job, as the worker runs them.
 * Figures: generation, bearing_load and spectrum times (target: the two analyses < 2 s) and
 * peak memory over the raw data (18 x 600 000 doubles; target < 4x), from getrusage's
 * ru_maxrss before and after. It runs in a forked child so that the high-water mark is not
 * that of the benchmarks before it (Linux starts a child's ru_maxrss at its RSS at fork). */
#define _POSIX_C_SOURCE 200809L
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "api/job.h"
#include "api/measurement.h"
#include "api/synth.h"
#include "bench/bench.h"
#include "core/mem.h"

static const char unit_json[] =
    "{\"name\":\"Porjus-like\",\"rated_speed_rpm\":83.3,\"materials\":{\"s\":{\"E\":2.06e11,"
    "\"nu\":0.29,\"rho\":7850}},\"shaft\":{\"sections\":[{\"length\":8.0,\"outer_diameter\":"
    "0.8,\"inner_diameter\":0.2,\"material\":\"s\",\"elements\":8}]},\"bearings\":[{\"name\":"
    "\"upper\",\"z\":0.5,\"k\":[[1e9,0],[0,1e9]]},{\"name\":\"lower\",\"z\":7.5,\"k\":[[1e9,0],"
    "[0,1e9]]}],\"turbine\":{\"z\":8.0,\"radius\":1.5,\"clearance\":0.002,"
    "\"contact_stiffness\":1e10,\"blades\":5}}";

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double maxrss_mb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_maxrss / 1024.0; /* Linux: kB */
}

static int run_one(const char *req, const api_measurement *m, double *secs)
{
    api_job *job = NULL;
    api_report rep;
    core_err e;
    char *out = NULL;
    core_err_clear(&e);
    double t0 = now();
    core_code rc = api_job_create_with_data(unit_json, strlen(unit_json), req, strlen(req), m, NULL,
                                            &job, &rep, NULL);
    if (rc == CORE_OK)
        rc = api_job_run_chunk(job, 0, 1, NULL, NULL, &e);
    if (rc == CORE_OK)
        rc = api_job_finish(job, &out, &e);
    *secs = now() - t0;
    if (rc != CORE_OK)
        printf("  measure: job failed: %s\n", rep.n ? rep.errors[0].detail : e.detail);
    api_free(out);
    api_job_destroy(job);
    return rc == CORE_OK ? 0 : 1;
}

static int child(void)
{
    const double fs = 1000, rpm = 83.3, f1 = rpm / 60;
    const size_t n = 600000; /* 10 min */
    api_synth_bracket b;
    memset(&b, 0, sizeof b);
    snprintf(b.bearing, sizeof b.bearing, "upper");
    snprintf(b.prefix, sizeof b.prefix, "s");
    b.n_spokes = 18;
    b.e = 2.06e11;
    b.area = 0.0273;
    b.mean_x = 23400;
    b.mean_y = -9100;
    b.n_tones = 3;
    b.tones[0].freq_hz = f1;
    b.tones[0].x = 6100;
    b.tones[0].y = -6100 * I;
    b.tones[1].freq_hz = 0.3 * f1;
    b.tones[1].x = 2300;
    b.tones[2].freq_hz = 5 * f1;
    b.tones[2].x = 900;
    b.preload = 2e-5;
    b.thermal0 = 3e-6;
    b.mains_hz = 50;
    b.mains_strain = 3e-7;
    b.noise_strain = 2e-8;
    b.seed = 99;
    double raw_mb = (double)(n * b.n_spokes * sizeof(double)) / (1024.0 * 1024.0);
    double rss0 = maxrss_mb(), t0 = now();
    api_measurement *m = NULL;
    core_err e;
    if (api_synth_record("10 min, 1 kHz", fs, n, rpm, NAN, &b, 1, 0, &m, &e) != CORE_OK) {
        printf("  measure: synthesis failed: %s\n", e.detail);
        return 1;
    }
    double tgen = now() - t0, rss_gen = maxrss_mb();
    char req[2048];
    int k = snprintf(req, sizeof req,
                     "{\"type\":\"spectrum\",\"measurement_id\":1,\"bearings\":[\"upper\"],"
                     "\"channels\":[");
    for (size_t i = 0; i < b.n_spokes; i++)
        k += snprintf(req + k, sizeof req - (size_t)k, "%s\"s%zu\"", i ? "," : "", i);
    snprintf(req + k, sizeof req - (size_t)k, "]}");
    double tl = 0, ts = 0;
    int st = run_one("{\"type\":\"bearing_load\",\"measurement_id\":1}", m, &tl);
    st |= run_one(req, m, &ts);
    double rss1 = maxrss_mb();
    printf("measure: %zu channels x %zu samples at %.0f Hz (raw %.1f MiB as doubles)\n", b.n_spokes,
           n, fs, raw_mb);
    printf("measure: synthesis %.3f s; bearing_load %.3f s; spectrum (18 channels + fx, fy) "
           "%.3f s; total %.3f s (target < 2 s: %.2fx of it)\n",
           tgen, tl, ts, tl + ts, (tl + ts) / 2.0);
    printf("measure: peak RSS %.1f MiB before, %.1f MiB with the record, %.1f MiB after the "
           "analyses: peak growth %.2fx the raw data (target < 4x); analyses alone %.2fx\n",
           rss0, rss_gen, rss1, (rss1 - rss0) / raw_mb, (rss1 - rss_gen) / raw_mb);
    api_measurement_destroy(m);
    return st;
}

int bench_measure(void)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        int st = child();
        fflush(stdout);
        _exit(st);
    }
    if (pid < 0)
        return child(); /* no fork: the peak may then be an earlier benchmark's */
    int status = 0;
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status))
        return 1;
    return WEXITSTATUS(status);
}

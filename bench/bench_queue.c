/* bench/bench_queue.c — the compute side of the queue benchmark (issue 14 "Benchmark"): what
 * one tiny modal job costs a worker without any queue — api_job_create (parse, validate, build
 * the model), one chunk, api_job_finish (serialise the result) — on examples/kaplan_45mw.json,
 * median of QUE_REPS runs after a warm-up. bench/bench_queue.py subtracts it from the time a
 * worker process spends per job drained from the queue to get the queue's own overhead (claim,
 * heartbeat, result write), and reads it from the line "queue: tiny modal compute X ms". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/job.h"
#include "bench/bench.h"

#define QUE_REPS 101
#define QUE_UNIT "examples/kaplan_45mw.json"
/* the same request as bench/bench_queue.py's jobs */
#define QUE_MODAL "{\"type\":\"modal\",\"speed_rpm\":150,\"modes\":4}"

static double que_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int que_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int bench_queue(void)
{
    static double t[QUE_REPS];
    FILE *f = fopen(QUE_UNIT, "rb");
    char *unit = malloc(1 << 20);
    size_t len = unit && f ? fread(unit, 1, (1 << 20) - 1, f) : 0;
    int failed = 0;
    if (f)
        fclose(f);
    if (!len) {
        fprintf(stderr, "bench_queue: cannot read %s\n", QUE_UNIT);
        free(unit);
        return 1;
    }
    unit[len] = '\0';
    for (int r = -1; r < QUE_REPS && !failed; r++) { /* r = -1: warm-up */
        api_job *job = NULL;
        api_report rep;
        core_err err;
        char *out = NULL;
        core_err_clear(&err);
        double t0 = que_now();
        failed =
            api_job_create(unit, len, QUE_MODAL, strlen(QUE_MODAL), &job, &rep, NULL) != CORE_OK ||
            api_job_run_chunk(job, 0, 1, NULL, NULL, &err) != CORE_OK ||
            api_job_finish(job, &out, &err) != CORE_OK;
        if (r >= 0)
            t[r] = que_now() - t0;
        api_free(out);
        api_job_destroy(job);
    }
    free(unit);
    if (failed) {
        fprintf(stderr, "bench_queue: the tiny modal job failed\n");
        return 1;
    }
    qsort(t, QUE_REPS, sizeof t[0], que_cmp);
    printf("queue: tiny modal compute %.3f ms (api_job create + 1 chunk + finish, median of %d)\n",
           1e3 * t[QUE_REPS / 2], QUE_REPS);
    return 0;
}

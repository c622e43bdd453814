/* tests/api/job_run.c — see job_run.h. */
#include "tests/api/job_run.h"

#include <pthread.h>
#include <string.h>

#include "api/job.h"
#include "api/report.h"
#include "core/err.h"
#include "core/mem.h"
#include "tests/t.h"

#define MAX_THREADS 8

typedef struct chunk_arg {
    api_job *job;
    size_t k, n;
    core_code rc;
    core_err err;
} chunk_arg;

static void *chunk_main(void *p)
{
    chunk_arg *a = p;
    core_err_clear(&a->err);
    a->rc = api_job_run_chunk(a->job, a->k, a->n, NULL, NULL, &a->err);
    return NULL;
}

char *t_job_run_at(const char *file,
                   int line,
                   const char *unit,
                   const char *req,
                   size_t chunks,
                   int threads,
                   size_t *n_run)
{
    api_job *job = NULL;
    api_report rep;
    if (api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL) != CORE_OK) {
        t_fail(file, line, "api_job_create", "%s: %s", rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
        return NULL;
    }
    size_t n = api_job_max_chunks(job, threads && chunks > MAX_THREADS ? MAX_THREADS : chunks);
    if (n_run)
        *n_run = n;
    chunk_arg args[MAX_THREADS];
    pthread_t th[MAX_THREADS];
    int started[MAX_THREADS] = {0}, ok = 1;
    for (size_t k = 0; k < n; k++) {
        chunk_arg *a = &args[threads ? k : 0];
        *a = (chunk_arg){job, k, n, CORE_OK, {0}};
        if (threads)
            started[k] = pthread_create(&th[k], NULL, chunk_main, a) == 0;
        if (!threads || !started[k])
            chunk_main(a); /* serial, or no thread could be made */
        if (!threads && a->rc != CORE_OK) {
            t_fail(file, line, "api_job_run_chunk", "chunk %zu: %s", k, a->err.detail);
            ok = 0;
        }
    }
    for (size_t k = 0; threads && k < n; k++) {
        if (started[k])
            pthread_join(th[k], NULL);
        if (args[k].rc != CORE_OK) {
            t_fail(file, line, "api_job_run_chunk", "chunk %zu: %s", k, args[k].err.detail);
            ok = 0;
        }
    }
    char *out = NULL;
    core_err err;
    core_err_clear(&err);
    if (ok && api_job_finish(job, &out, &err) != CORE_OK)
        t_fail(file, line, "api_job_finish", "%s: %s", err.where, err.detail);
    api_job_destroy(job);
    return out;
}

void t_job_refused_at(const char *file,
                      int line,
                      const char *unit,
                      const char *req,
                      const char *pointer,
                      const char *msg)
{
    api_job *job = NULL;
    api_report rep;
    core_code rc = api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL);
    int found = 0;
    for (size_t i = 0; rc != CORE_OK && i < rep.n; i++)
        if (strcmp(rep.errors[i].where, pointer) == 0 && strstr(rep.errors[i].detail, msg))
            found = 1;
    if (rc == CORE_OK || job != NULL || !found)
        t_fail(file, line, "t_job_refused", "want %s '%s'; got %s, %zu errors, first %s '%s'",
               pointer, msg, rc == CORE_OK ? "a job" : "refusal", rc == CORE_OK ? 0 : rep.n,
               rc != CORE_OK && rep.n ? rep.errors[0].where : "",
               rc != CORE_OK && rep.n ? rep.errors[0].detail : "");
    else
        t_pass(); /* counted as one check */
    api_job_destroy(job);
}

long t_job_oom_at(const char *file,
                  int line,
                  const char *unit,
                  const char *req,
                  const api_measurement *meas,
                  const api_measurement *ref,
                  size_t chunks,
                  long max_n)
{
    long hits = 0;
    for (long n = 1; n < max_n; n++) {
        api_job *job = NULL;
        api_report rep;
        core_err err;
        core_err_clear(&err);
        char *out = NULL;
        core_fault_arm(n);
        core_code rc = api_job_create_with_data(unit, strlen(unit), req, strlen(req), meas, ref,
                                                &job, &rep, NULL);
        size_t nc = rc == CORE_OK ? api_job_max_chunks(job, chunks) : 0;
        for (size_t k = 0; k < nc && rc == CORE_OK; k++)
            rc = api_job_run_chunk(job, k, nc, NULL, NULL, &err);
        if (rc == CORE_OK)
            rc = api_job_finish(job, &out, &err);
        int hit = core_fault_hit();
        core_fault_arm(0);
        api_free(out);
        api_job_destroy(job);
        const char *why = rep.n ? rep.errors[0].detail : err.detail;
        if (hit && rc != CORE_E_NOMEM) {
            t_fail(file, line, "t_job_oom",
                   "allocation %ld failed: code %d, not out of memory (%s)", n, (int)rc, why);
            return hits;
        }
        if (!hit) {
            if (rc != CORE_OK)
                t_fail(file, line, "t_job_oom", "without a fault (%ld allocations): code %d (%s)",
                       n - 1, (int)rc, why);
            else
                t_pass();
            return hits;
        }
        hits++;
    }
    t_fail(file, line, "t_job_oom", "still allocating after %ld faults", max_n - 1);
    return hits;
}

/* tests/api/job_run.h — running an api_job the way the server's worker pool does, for tests
 * that compare chunked, threaded and serial runs. */
#ifndef TESTS_API_JOB_RUN_H
#define TESTS_API_JOB_RUN_H

#include <stddef.h>

#include "api/measurement.h"

/* Create the job (unit and request JSON texts), run it in api_job_max_chunks(job, chunks)
 * chunks — each on its own thread when threads != 0 (at most 8), else one after another —
 * and finish it; *n_run (may be NULL) gets the number of chunks run. Returns the result
 * document (free with api_free), or NULL after reporting the failing step as a test failure at
 * the caller's file and line. */
char *t_job_run_at(const char *file,
                   int line,
                   const char *unit,
                   const char *req,
                   size_t chunks,
                   int threads,
                   size_t *n_run);
#define t_job_run(unit, req, chunks, threads, n_run)                                               \
    t_job_run_at(__FILE__, __LINE__, (unit), (req), (chunks), (threads), (n_run))

/* The job of unit and req must be refused at creation (no job made) with an error at JSON
 * Pointer `pointer` whose detail contains msg; else a test failure at the caller's line
 * listing what was reported. */
void t_job_refused_at(const char *file,
                      int line,
                      const char *unit,
                      const char *req,
                      const char *pointer,
                      const char *msg);
#define t_job_refused(unit, req, pointer, msg)                                                     \
    t_job_refused_at(__FILE__, __LINE__, (unit), (req), (pointer), (msg))

/* Fault injection through a whole job: for n = 1, 2, ... the n-th allocation fails
 * (core_fault_arm) while the job of unit and req (meas / ref: records borrowed as if the
 * server resolved them, may be NULL) is created, run in `chunks` chunks one after another and
 * finished. Every run that hit its fault must end with CORE_E_NOMEM (ASan checks that nothing
 * leaks), and the first run that needs fewer than n allocations must succeed; it must come
 * before n = max_n. Failures are reported at the caller's line. Returns the number of runs
 * that hit their fault (> 0 unless the job allocates nothing). */
long t_job_oom_at(const char *file,
                  int line,
                  const char *unit,
                  const char *req,
                  const api_measurement *meas,
                  const api_measurement *ref,
                  size_t chunks,
                  long max_n);
#define t_job_oom(unit, req, meas, ref, chunks, max_n)                                             \
    t_job_oom_at(__FILE__, __LINE__, (unit), (req), (meas), (ref), (chunks), (max_n))

#endif

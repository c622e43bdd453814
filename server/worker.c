/* server/worker.c — job execution on the pool (see worker.h). No srv_store * crosses threads:
 * every thread that runs a chunk writes progress through its own connection (STYLE T6). */
#include "server/worker.h"

#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api/job.h"
#include "api/plot.h"
#include "api/problem.h"
#include "server/admission.h"
#include "server/chunks.h"
#include "server/log.h"
#include "server/measurements.h"
#include "server/metrics.h"
#include "server/queue.h"
#include "server/store.h"

enum { CANCEL_NONE = 0, CANCEL_USER = 1, CANCEL_SHUTDOWN = 2, CANCEL_TIMEOUT = 3 };

typedef struct run run;

typedef struct chunk {
    run *run;
    size_t k;
    _Atomic long frac_ppm; /* fraction done, parts per million */
    int pushed;            /* in the queue's chunk lane */
    core_code rc;
    core_err err;
} chunk;

struct run {
    int64_t job_id;
    api_job *job;
    _Atomic int cancel;
    size_t n_chunks;
    chunk *chunks;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    size_t n_done;
    _Atomic long long last_write_ms;
    double deadline_ms; /* srv_log_mono_ms() past which the job is stopped; 0 = none */
    run *next;
};

typedef struct worker {
    srv_pool *pool;
    pthread_t thread;
    int started;
} worker;

struct srv_pool {
    srv_ctx *ctx;
    size_t n;
    worker *workers;
    pthread_mutex_t reg_mu; /* guards runs and stopping */
    run *runs;
    int stopping;
    pthread_cond_t rec_cv; /* wakes the reconciler at shutdown (with reg_mu) */
    pthread_t rec_thread;
    int rec_started;
    srv_chunks *chunks; /* chunks as tasks (shared queue only; server/chunks.h) */
};

/* ---- registry of running jobs ----------------------------------------------------------- */

static int reg_add(srv_pool *p, run *r)
{
    int ok;
    pthread_mutex_lock(&p->reg_mu);
    ok = !p->stopping;
    if (ok) {
        r->next = p->runs;
        p->runs = r;
    }
    pthread_mutex_unlock(&p->reg_mu);
    return ok;
}

static void reg_remove(srv_pool *p, run *r)
{
    pthread_mutex_lock(&p->reg_mu);
    for (run **pp = &p->runs; *pp; pp = &(*pp)->next) {
        if (*pp == r) {
            *pp = r->next;
            break;
        }
    }
    pthread_mutex_unlock(&p->reg_mu);
}

/* 1 when job_id runs in this process (the reconciler's "held by a worker"). */
static int reg_holds(srv_pool *p, int64_t job_id)
{
    int found = 0;
    pthread_mutex_lock(&p->reg_mu);
    for (run *r = p->runs; r && !found; r = r->next)
        found = r->job_id == job_id;
    pthread_mutex_unlock(&p->reg_mu);
    return found;
}

int srv_pool_cancel(srv_pool *pool, int64_t job_id)
{
    int found = 0;
    if (!pool)
        return 0;
    pthread_mutex_lock(&pool->reg_mu);
    for (run *r = pool->runs; r; r = r->next) {
        if (r->job_id == job_id) {
            int expected = CANCEL_NONE;
            atomic_compare_exchange_strong(&r->cancel, &expected, CANCEL_USER);
            found = 1;
        }
    }
    pthread_mutex_unlock(&pool->reg_mu);
    return found;
}

/* ---- chunks -------------------------------------------------------------------------------- */

typedef struct progress_ctx {
    chunk *c;
    srv_store *db;
} progress_ctx;

static int on_progress(void *vctx, double fraction)
{
    progress_ctx *pc = vctx;
    run *r = pc->c->run;
    double now = srv_log_mono_ms();
    long long last;
    if (!(fraction >= 0))
        fraction = 0;
    if (fraction > 1)
        fraction = 1;
    atomic_store(&pc->c->frac_ppm, (long)(fraction * 1e6));
    if (r->deadline_ms > 0 && now > r->deadline_ms) {
        int expected = CANCEL_NONE;
        atomic_compare_exchange_strong(&r->cancel, &expected, CANCEL_TIMEOUT);
    }
    last = atomic_load(&r->last_write_ms);
    if (now - (double)last >= SRV_PROGRESS_MS &&
        atomic_compare_exchange_strong(&r->last_write_ms, &last, (long long)now)) {
        double sum = 0;
        for (size_t i = 0; i < r->n_chunks; i++)
            sum += (double)atomic_load(&r->chunks[i].frac_ppm) / 1e6;
        /* a failed progress write is harmless: the next one or the final state wins; a
         * cancel asked on another front end (the shared queue) comes back with it */
        int cancel = 0;
        srv_store_job_progress(pc->db, r->job_id, sum / (double)r->n_chunks, &cancel, NULL);
        if (cancel) {
            int expected = CANCEL_NONE;
            atomic_compare_exchange_strong(&r->cancel, &expected, CANCEL_USER);
        }
    }
    return atomic_load(&r->cancel) != CANCEL_NONE;
}

/* Run chunk c on the calling thread, then count it done. After the unlock the owner may free
 * the run: c is not touched again. */
static void run_chunk(chunk *c, srv_store *db)
{
    run *r = c->run;
    progress_ctx pc = {c, db};
    core_err_clear(&c->err);
    c->rc = api_job_run_chunk(r->job, c->k, r->n_chunks, on_progress, &pc, &c->err);
    if (c->rc == CORE_OK)
        atomic_store(&c->frac_ppm, 1000000L);
    pthread_mutex_lock(&r->mu);
    r->n_done++;
    pthread_cond_broadcast(&r->cv);
    pthread_mutex_unlock(&r->mu);
}

/* ---- one job ------------------------------------------------------------------------------- */

int srv_job_error_status(core_code code)
{
    switch (code) {
    case CORE_E_NOMEM:
    case CORE_E_INTERNAL:
    case SRV_E_DB:
    case SRV_E_IO:
        return 500;
    case CORE_E_SINGULAR:
    case CORE_E_NOCONV:
    case CORE_E_NONFINITE:
    case CORE_E_DIM:
        return 422;
    default:
        return api_http_status(code);
    }
}

/* The job's error member: the problem object of a failure (STYLE E6). */
static char *failure_doc(const core_err *err)
{
    api_report rep;
    api_report_init(&rep);
    /* errors[].pointer must be a JSON Pointer (docs/API.md): a core error names the function at
     * fault in `where` instead, which is for the log, not the client — then the entry points
     * at the request document as a whole ("") */
    core_err entry = *err;
    if (entry.where[0] != '/')
        entry.where[0] = '\0';
    api_report_add_err(&rep, &entry);
    return api_problem_json(srv_job_error_status(err->code), err->code,
                            err->detail[0] ? err->detail : "the analysis failed", NULL, &rep);
}

/* After a failed write: 1 (having slept SRV_DB_BACKOFF_MS << *attempt) when it is worth
 * another try — a storage error, fewer than SRV_DB_TRIES tries so far — else 0. A busy
 * database already waited SRV_DB_BUSY_MS inside SQLite; this is for full disks and I/O. */
static int retry_again(const core_err *e, int *attempt)
{
    if (e->code != SRV_E_DB || *attempt + 1 >= SRV_DB_TRIES)
        return 0;
    long ms = SRV_DB_BACKOFF_MS << *attempt;
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR)
        ;
    (*attempt)++;
    return 1;
}

/* srv_store_job_finish (srv_store_job_succeed with a result) with retries; CORE_OK,
 * SRV_E_NOT_FOUND (the job was deleted with its unit) or the last failure. */
static core_code store_final(srv_store *db,
                             int64_t id,
                             const char *status,
                             const char *result,
                             const char *csv,
                             const char *doc,
                             core_err *e)
{
    core_code rc;
    int attempt = 0;
    do {
        core_err_clear(e);
        rc = result ? srv_store_job_succeed(db, id, result, csv, e)
                    : srv_store_job_finish(db, id, status, NULL, doc, e);
    } while (rc != CORE_OK && retry_again(e, &attempt));
    return rc;
}

/* The result's CSV table, made here so that no HTTP thread renders one (a 100 000-point
 * transient is ~0.5 s of work): the text, or the problem document of why there is none
 * (e.g. over the 16 MiB document cap), or NULL for a type without a table. api_free. */
static char *make_table(const char *type, const char *result)
{
    char *csv = NULL;
    core_err e;
    core_err_clear(&e);
    if (!api_plot_names(type) || api_result_csv(type, result, strlen(result), &csv, &e) == CORE_OK)
        return csv;
    int status = api_http_status(e.code);
    return api_problem_json(status, e.code, status < 500 ? e.detail : NULL, NULL, NULL);
}

/* A job that cannot reach a final state stays 'running' in SQLite with no worker holding
 * it: the reconciler (below) finds it and runs it again. */
static void finish_failed(srv_store *db, int64_t id, const char *doc)
{
    core_err e;
    if (store_final(db, id, "failed", NULL, NULL, doc, &e) != CORE_OK && e.code != SRV_E_NOT_FOUND)
        srv_log_msg("error", "job %lld: cannot store failure (left to the reconciler): %s",
                    (long long)id, e.detail);
}

/* Fail job id with a problem document of code and detail (logged too). */
static void fail_with(srv_store *db, int64_t id, core_code code, const char *detail)
{
    core_err e;
    core_err_clear(&e); /* core_err_set keeps a first error: e must start empty */
    core_err_set(&e, code, "", "%s", detail);
    char *doc = failure_doc(&e);
    finish_failed(db, id, doc);
    srv_log_msg("error", "job %lld: %s", (long long)id, detail);
    api_free(doc);
}

/* Run r's chunks on this process's threads: the owner pushes all but the first to the
 * queue's chunk lane, runs the first, takes back what no idle worker started (the owner never
 * waits on an unclaimed chunk) and waits for the rest. */
static void run_here(srv_ctx *ctx, run *r, srv_store *db)
{
    for (size_t k = 1; k < r->n_chunks; k++)
        r->chunks[k].pushed = srv_queue_push_chunk(ctx->queue, &r->chunks[k], NULL) == CORE_OK;
    run_chunk(&r->chunks[0], db);
    for (size_t k = 1; k < r->n_chunks; k++)
        if (!r->chunks[k].pushed || srv_queue_take_chunk(ctx->queue, &r->chunks[k]))
            run_chunk(&r->chunks[k], db);
    pthread_mutex_lock(&r->mu);
    while (r->n_done < r->n_chunks)
        pthread_cond_wait(&r->cv, &r->mu);
    pthread_mutex_unlock(&r->mu);
}

/* Run r's n_tasks chunks as tasks of the shared queue (server/chunks.h); its one progress
 * slot r->chunks[0] gets the job's fraction done and its outcome. A job this process does
 * not hold any more ends like a cancel (the final write then finds it is not ours). */
static void run_tasks(srv_pool *p, run *r, srv_store *db, size_t n_tasks)
{
    chunk *c = &r->chunks[0];
    progress_ctx pc = {c, db};
    core_err_clear(&c->err);
    c->rc =
        srv_chunks_run_job(p->chunks, db, r->job_id, r->job, n_tasks, on_progress, &pc, &c->err);
    if (c->rc == SRV_E_NOT_FOUND) {
        int expected = CANCEL_NONE;
        atomic_compare_exchange_strong(&r->cancel, &expected, CANCEL_USER);
    }
    r->n_done = 1;
}

/* Run job id; claimed: it was claimed already (the shared queue's srv_store_job_claim_next). */
static void run_job(srv_pool *p, srv_store *db, int64_t id, int claimed)
{
    srv_ctx *ctx = p->ctx;
    run r;
    char *unit = NULL, *request = NULL, *result = NULL, *doc = NULL, *table = NULL;
    char type[48];
    int cancel_req = 0, registered = 0, sync_ok = 0, pre_claimed = claimed;
    int64_t attempts = 0;
    core_err err;
    api_report rep;
    srv_meas_hold hold = {NULL, NULL, NULL, 0};
    double t0 = srv_log_mono_ms();
    core_code rc = CORE_OK;

    memset(&r, 0, sizeof r);
    r.job_id = id;
    atomic_init(&r.cancel, CANCEL_NONE);
    atomic_init(&r.last_write_ms, 0);
    core_err_clear(&err);
    if (pthread_mutex_init(&r.mu, NULL) != 0)
        return;
    if (pthread_cond_init(&r.cv, NULL) != 0) {
        pthread_mutex_destroy(&r.mu);
        return;
    }
    sync_ok = 1;
    /* register before claiming, so a DELETE that sees 'running' always finds the flag */
    if (!(registered = reg_add(p, &r))) {
        /* shutting down: the job stays queued (a claimed one goes back) */
        if (pre_claimed && srv_store_job_requeue(db, id, &err) != CORE_OK)
            srv_log_msg("error", "job %lld: requeue failed: %s", (long long)id, err.detail);
        goto out;
    }
    {
        int attempt = 0;
        rc = CORE_OK;
        while (!pre_claimed) {
            core_err_clear(&err);
            rc = srv_store_job_claim(db, id, p->ctx->cfg.lease_s, &claimed, &err);
            if (rc == CORE_OK || !retry_again(&err, &attempt))
                break;
        }
        if (rc != CORE_OK) {
            /* still 'queued' in SQLite: the reconciler enqueues it again */
            srv_log_msg("error", "job %lld: claim failed: %s", (long long)id, err.detail);
            goto out_pending;
        }
        if (!claimed)
            goto out; /* cancelled while queued, or deleted with its unit */
        attempt = 0;
        do {
            core_err_clear(&err);
            rc = srv_store_job_inputs(db, id, &unit, &request, type, sizeof type, &cancel_req,
                                      &attempts, &err);
        } while (rc != CORE_OK && retry_again(&err, &attempt));
        if (rc != CORE_OK) {
            srv_log_msg("error", "job %lld: cannot read inputs: %s", (long long)id, err.detail);
            if (err.code == SRV_E_NOT_FOUND)
                goto out;
            fail_with(db, id, SRV_E_DB, "the job's inputs could not be read from the database");
            goto out_counted;
        }
        rc = CORE_OK;
    }
    if (ctx->cfg.job_timeout_s > 0)
        r.deadline_ms = t0 + 1e3 * ctx->cfg.job_timeout_s;
    if (cancel_req)
        atomic_store(&r.cancel, CANCEL_USER);
    if (attempts > SRV_MAX_ATTEMPTS) {
        /* a job that keeps taking the process down must not loop forever */
        char detail[96];
        snprintf(detail, sizeof detail, "the job was interrupted %lld times; giving up",
                 (long long)attempts - 1);
        fail_with(db, id, CORE_E_INTERNAL, detail);
        goto out_counted;
    }
    srv_log_msg("info", "job %lld: %s started (attempt %lld)", (long long)id, type,
                (long long)attempts);
    api_report_init(&rep);
    if (srv_job_create(ctx, db, 0, id, unit, strlen(unit), request, strlen(request), &r.job, &hold,
                       &rep, NULL) != CORE_OK) {
        doc = api_problem_json(api_http_status(rep.code), rep.code, NULL, NULL, &rep);
        finish_failed(db, id, doc);
        goto out_counted;
    }
    /* the shared queue spreads a portable job's chunks over every worker process, in a
     * count of the job's own (server/chunks.h); else this process's threads run them */
    size_t n_tasks = p->chunks && api_job_chunks_portable(r.job)
                         ? api_job_max_chunks(r.job, SRV_CHUNK_TASKS_MAX)
                         : 0;
    r.n_chunks = n_tasks > 1 ? 1 : api_job_max_chunks(r.job, p->n);
    if (r.n_chunks < 1)
        r.n_chunks = 1;
    r.chunks = calloc(r.n_chunks, sizeof *r.chunks);
    if (!r.chunks) {
        core_err_set(&err, CORE_E_NOMEM, "run_job", "out of memory");
        doc = failure_doc(&err);
        finish_failed(db, id, doc);
        goto out_counted;
    }
    for (size_t k = 0; k < r.n_chunks; k++) {
        r.chunks[k].run = &r;
        r.chunks[k].k = k;
        atomic_init(&r.chunks[k].frac_ppm, 0);
    }
    if (n_tasks > 1)
        run_tasks(p, &r, db, n_tasks);
    else
        run_here(ctx, &r, db);

    for (size_t k = 0; k < r.n_chunks && rc == CORE_OK; k++)
        if (r.chunks[k].rc != CORE_OK) {
            rc = r.chunks[k].rc;
            err = r.chunks[k].err;
        }
    /* a cancelled chunk (or any chunk failing after a cancel) ends the job by the flag */
    if (rc != CORE_OK && atomic_load(&r.cancel) == CANCEL_SHUTDOWN) {
        core_err e;
        core_err_clear(&e);
        if (srv_store_job_requeue(db, id, &e) != CORE_OK)
            srv_log_msg("error", "job %lld: requeue failed: %s", (long long)id, e.detail);
        srv_log_msg("info", "job %lld: interrupted by shutdown, back to queued", (long long)id);
        goto out;
    }
    if (rc != CORE_OK && atomic_load(&r.cancel) == CANCEL_TIMEOUT) {
        char detail[160];
        snprintf(detail, sizeof detail,
                 "the job ran longer than the server's wall-time limit of %g s (serve "
                 "--job-timeout) and was stopped",
                 ctx->cfg.job_timeout_s);
        fail_with(db, id, CORE_E_LIMIT, detail);
        goto out_counted;
    }
    if (rc == CORE_E_CANCELLED || (rc != CORE_OK && atomic_load(&r.cancel) == CANCEL_USER)) {
        core_err e;
        if (store_final(db, id, "cancelled", NULL, NULL, NULL, &e) != CORE_OK &&
            e.code != SRV_E_NOT_FOUND)
            srv_log_msg("error", "job %lld: cannot store cancel: %s", (long long)id, e.detail);
        srv_log_msg("info", "job %lld: cancelled", (long long)id);
        goto out_counted;
    }
    if (rc == CORE_OK)
        rc = api_job_finish(r.job, &result, &err);
    if (rc != CORE_OK) {
        doc = failure_doc(&err);
        finish_failed(db, id, doc);
        srv_log_msg("info", "job %lld: failed in %s: %s", (long long)id, err.where, err.detail);
        goto out_counted;
    }
    table = make_table(type, result);
    if (store_final(db, id, "succeeded", result, table, NULL, &err) != CORE_OK &&
        err.code != SRV_E_NOT_FOUND) {
        /* e.g. a full disk: the large result does not fit, the small problem may */
        srv_log_msg("error", "job %lld: cannot store result: %s", (long long)id, err.detail);
        fail_with(db, id, SRV_E_DB,
                  "the result could not be stored (the database refused the write); run the "
                  "analysis again");
    } else
        srv_log_msg("info", "job %lld: succeeded in %.0f ms", (long long)id,
                    srv_log_mono_ms() - t0);
out_counted:
    srv_metrics_count_job(&ctx->metrics, (srv_log_mono_ms() - t0) / 1e3);
out:
    srv_adm_job_done(ctx->adm, id);
out_pending:
    if (registered)
        reg_remove(p, &r);
    srv_job_destroy(ctx, r.job, &hold);
    free(r.chunks);
    api_free(result);
    api_free(table);
    api_free(doc);
    free(unit);
    free(request);
    if (sync_ok) {
        pthread_cond_destroy(&r.cv);
        pthread_mutex_destroy(&r.mu);
    }
}

/* ---- reconciler ----------------------------------------------------------------------------
 * SQLite is the source of truth, the queue and the registry are what this process does about
 * it. A write that failed for good (claim, result, failure) leaves a job 'queued' that no
 * queue holds or 'running' that no worker holds; every SRV_RECONCILE_MS the reconciler lists
 * the active jobs and, for one seen unheld in two passes in a row (a job between pop and
 * registration is unheld for a moment), enqueues a queued job again and puts a running one
 * back to queued first (a new attempt: SRV_MAX_ATTEMPTS still ends a job that cannot run).
 * It also runs PRAGMA quick_check every SRV_CHECK_PASSES passes, so /healthz reports a
 * corrupt file without an HTTP thread reading the whole database, and while a write fault
 * is remembered, a probe write that clears it once the disk takes writes again. */

static int has_id(const int64_t *ids, size_t n, int64_t id)
{
    for (size_t i = 0; i < n; i++)
        if (ids[i] == id)
            return 1;
    return 0;
}

static void
reconcile_pass(srv_pool *p, srv_store *db, int64_t **prev, size_t *n_prev, unsigned pass)
{
    int64_t *ids = NULL, *unheld = NULL;
    int *running = NULL;
    size_t n = 0, n_unheld = 0;
    core_err err;
    core_err_clear(&err);
    if (pass % SRV_CHECK_PASSES == 0 && srv_db_quick_check(srv_store_sqlite(db), &err) != CORE_OK)
        srv_log_msg("error", "database check: %s", err.detail);
    core_err_clear(&err);
    /* a full disk: is there room again? */
    if (srv_db_write_probe(srv_store_sqlite(db), &err) != CORE_OK)
        srv_log_msg("warn", "database still refuses writes: %s", err.detail);
    core_err_clear(&err);
    if (srv_store_job_active(db, &ids, &running, &n, &err) != CORE_OK) {
        srv_log_msg("error", "reconciler: cannot list jobs: %s", err.detail);
        return;
    }
    unheld = malloc((n ? n : 1) * sizeof *unheld);
    for (size_t i = 0; unheld && i < n; i++) {
        int64_t id = ids[i];
        if (reg_holds(p, id) || (!running[i] && srv_queue_has_job(p->ctx->queue, id)))
            continue;
        if (!has_id(*prev, *n_prev, id)) {
            unheld[n_unheld++] = id; /* look again next pass */
            continue;
        }
        core_err_clear(&err);
        if (running[i] && srv_store_job_requeue(db, id, &err) != CORE_OK) {
            unheld[n_unheld++] = id;
            continue;
        }
        if (srv_queue_push_job_uncapped(p->ctx->queue, id, &err) == CORE_OK)
            srv_log_msg("warn", "reconciler: job %lld was %s with no worker: queued again",
                        (long long)id, running[i] ? "running" : "queued");
    }
    free(*prev);
    *prev = unheld;
    *n_prev = unheld ? n_unheld : 0;
    free(ids);
    free(running);
}

static void *reconciler_main(void *arg)
{
    srv_pool *p = arg;
    core_err err;
    int64_t *prev = NULL;
    size_t n_prev = 0;
    unsigned pass = 0;
    double ms = p->ctx->cfg.reconcile_ms > 0 ? (double)p->ctx->cfg.reconcile_ms : SRV_RECONCILE_MS;
    core_err_clear(&err);
    srv_store *db = srv_store_open(p->ctx->cfg.db_path, p->ctx->cfg.worker_name, &err);
    if (!db) {
        srv_log_msg("error", "reconciler: cannot open the database: %s", err.detail);
        return NULL;
    }
    pthread_mutex_lock(&p->reg_mu);
    while (!p->stopping) {
        pthread_mutex_unlock(&p->reg_mu);
        reconcile_pass(p, db, &prev, &n_prev, pass++);
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        long long ns = (long long)ts.tv_nsec + (long long)(ms * 1e6);
        ts.tv_sec += (time_t)(ns / 1000000000LL);
        ts.tv_nsec = (long)(ns % 1000000000LL);
        pthread_mutex_lock(&p->reg_mu);
        if (!p->stopping)
            pthread_cond_timedwait(&p->rec_cv, &p->reg_mu, &ts);
    }
    pthread_mutex_unlock(&p->reg_mu);
    free(prev);
    srv_store_close(db);
    return NULL;
}

/* ---- threads ------------------------------------------------------------------------------ */

/* 1 once srv_pool_stop began. */
static int pool_stopping(srv_pool *p)
{
    pthread_mutex_lock(&p->reg_mu);
    int stop = p->stopping;
    pthread_mutex_unlock(&p->reg_mu);
    return stop;
}

/* The shared queue (PostgreSQL): claim from the database until none is left, run the chunk
 * lane's chunks of this process's running jobs meanwhile, and sleep until the lease thread's
 * NOTIFY kick or SRV_POLL_MS, whichever comes first (polling covers a lost notification). */
static void shared_loop(srv_pool *p, srv_store *db)
{
    srv_task t;
    core_err err;
    double quiet_until = 0; /* after a failed claim: log again only after this */
    while (!pool_stopping(p)) {
        int64_t id = 0;
        core_err_clear(&err);
        /* the chunks of started jobs first, on any machine: they finish what is begun */
        int got = srv_chunks_run_one(p->chunks, db, 0, &err);
        if (got > 0)
            continue;
        if (got < 0 && srv_log_mono_ms() > quiet_until) {
            srv_log_msg("warn", "worker: cannot claim a chunk: %s", err.detail);
            quiet_until = srv_log_mono_ms() + 10e3;
        }
        core_err_clear(&err);
        if (srv_store_job_claim_next(db, p->ctx->cfg.lease_s, &id, &err) != CORE_OK &&
            srv_log_mono_ms() > quiet_until) {
            srv_log_msg("warn", "worker: cannot claim from the queue: %s", err.detail);
            quiet_until = srv_log_mono_ms() + 10e3;
        }
        if (id) {
            run_job(p, db, id, 1);
            continue;
        }
        got = srv_queue_pop_wait(p->ctx->queue, &t, SRV_POLL_MS);
        if (got == 0)
            break;
        if (got == 1 && t.chunk)
            run_chunk(t.chunk, db);
    }
}

static void *worker_main(void *arg)
{
    worker *w = arg;
    srv_pool *p = w->pool;
    core_err err;
    srv_task t;
    srv_store *db;
    core_err_clear(&err);
    db = srv_store_open(p->ctx->cfg.db_path, p->ctx->cfg.worker_name, &err);
    if (!db) {
        srv_log_msg("error", "worker: cannot open the database: %s", err.detail);
        return NULL;
    }
    if (p->ctx->cfg.shared_queue)
        shared_loop(p, db);
    else
        while (srv_queue_pop(p->ctx->queue, &t)) {
            if (t.chunk)
                run_chunk(t.chunk, db);
            else
                run_job(p, db, t.job_id, 0);
        }
    srv_store_close(db);
    return NULL;
}

/* ---- the lease thread (shared queue) ---------------------------------------------------------
 * Instead of the reconciler: every lease_s / 3 it renews the leases of the jobs this process
 * runs and records the process in the workers table (srv_store_heartbeat); between beats it
 * waits on LISTEN for new jobs and kicks the idle workers. A process that dies stops beating:
 * its leases run out and any other worker claims the jobs again (srv_store_job_claim_next). */

static void *lease_main(void *arg)
{
    srv_pool *p = arg;
    core_err err;
    double beat_ms = 1e3 * p->ctx->cfg.lease_s / 3, next = 0;
    core_err_clear(&err);
    srv_store *db = srv_store_open(p->ctx->cfg.db_path, p->ctx->cfg.worker_name, &err);
    if (!db) {
        srv_log_msg("error", "lease thread: cannot open the database: %s", err.detail);
        return NULL;
    }
    if (srv_store_listen(db, &err) != CORE_OK)
        srv_log_msg("warn", "LISTEN failed (polling every %d ms instead): %s", SRV_POLL_MS,
                    err.detail);
    while (!pool_stopping(p)) {
        double now = srv_log_mono_ms();
        if (now >= next) {
            int64_t ids[SRV_HEARTBEAT_MAX];
            size_t n = 0;
            pthread_mutex_lock(&p->reg_mu);
            for (run *r = p->runs; r && n < SRV_HEARTBEAT_MAX; r = r->next)
                ids[n++] = r->job_id;
            pthread_mutex_unlock(&p->reg_mu);
            core_err_clear(&err);
            if (srv_store_heartbeat(db, ids, n, p->n, p->ctx->cfg.lease_s, &err) != CORE_OK)
                srv_log_msg("warn", "heartbeat failed (leases may run out): %s", err.detail);
            /* and the chunks this process runs for any job's holder */
            int64_t ks[SRV_HEARTBEAT_MAX];
            n = srv_chunks_leases(p->chunks, ids, ks, SRV_HEARTBEAT_MAX);
            core_err_clear(&err);
            if (n &&
                srv_store_chunk_heartbeat(db, ids, ks, n, p->ctx->cfg.lease_s, &err) != CORE_OK)
                srv_log_msg("warn", "chunk heartbeat failed (leases may run out): %s", err.detail);
            next = now + beat_ms;
        }
        double left = next - srv_log_mono_ms();
        int wait_ms = left < 0 ? 0 : left > SRV_POLL_MS ? SRV_POLL_MS : (int)left;
        if (srv_store_wait(db, wait_ms))
            srv_queue_kick(p->ctx->queue);
    }
    core_err_clear(&err);
    srv_store_worker_gone(db, &err);
    srv_store_close(db);
    return NULL;
}

srv_pool *srv_pool_create(srv_ctx *ctx, size_t n, core_err *err)
{
    srv_pool *p = calloc(1, sizeof *p);
    if (n < 1)
        n = 1;
    if (!p || !(p->workers = calloc(n, sizeof *p->workers))) {
        free(p);
        core_err_set(err, CORE_E_NOMEM, "srv_pool_create", "out of memory");
        return NULL;
    }
    p->ctx = ctx;
    p->n = n;
    if (ctx->cfg.shared_queue && !(p->chunks = srv_chunks_create(ctx, err))) {
        free(p->workers);
        free(p);
        return NULL;
    }
    if (pthread_mutex_init(&p->reg_mu, NULL) != 0) {
        srv_chunks_destroy(p->chunks);
        free(p->workers);
        free(p);
        core_err_set(err, CORE_E_NOMEM, "srv_pool_create", "cannot create a mutex");
        return NULL;
    }
    if (pthread_cond_init(&p->rec_cv, NULL) != 0) {
        pthread_mutex_destroy(&p->reg_mu);
        srv_chunks_destroy(p->chunks);
        free(p->workers);
        free(p);
        core_err_set(err, CORE_E_NOMEM, "srv_pool_create", "cannot create a condition");
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        p->workers[i].pool = p;
        if (pthread_create(&p->workers[i].thread, NULL, worker_main, &p->workers[i]) != 0) {
            core_err_set(err, CORE_E_NOMEM, "srv_pool_create", "cannot start worker %zu", i);
            srv_pool_stop(p);
            srv_pool_destroy(p);
            return NULL;
        }
        p->workers[i].started = 1;
    }
    if (pthread_create(&p->rec_thread, NULL, ctx->cfg.shared_queue ? lease_main : reconciler_main,
                       p) != 0) {
        core_err_set(err, CORE_E_NOMEM, "srv_pool_create", "cannot start the reconciler");
        srv_pool_stop(p);
        srv_pool_destroy(p);
        return NULL;
    }
    p->rec_started = 1;
    return p;
}

void srv_pool_stop(srv_pool *pool)
{
    if (!pool)
        return;
    pthread_mutex_lock(&pool->reg_mu);
    pool->stopping = 1;
    for (run *r = pool->runs; r; r = r->next)
        atomic_store(&r->cancel, CANCEL_SHUTDOWN);
    pthread_cond_broadcast(&pool->rec_cv);
    pthread_mutex_unlock(&pool->reg_mu);
    srv_chunks_stop(pool->chunks); /* running chunks back to the queue now */
    if (pool->rec_started) {
        pthread_join(pool->rec_thread, NULL);
        pool->rec_started = 0;
    }
    srv_queue_close(pool->ctx->queue);
    for (size_t i = 0; i < pool->n; i++) {
        if (pool->workers[i].started) {
            pthread_join(pool->workers[i].thread, NULL);
            pool->workers[i].started = 0;
        }
    }
}

void srv_pool_destroy(srv_pool *pool)
{
    if (!pool)
        return;
    pthread_cond_destroy(&pool->rec_cv);
    pthread_mutex_destroy(&pool->reg_mu);
    srv_chunks_destroy(pool->chunks);
    free(pool->workers);
    free(pool);
}

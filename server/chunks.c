/* server/chunks.c — chunks as tasks of the shared queue (see chunks.h). No srv_store crosses
 * threads: every function works with the calling thread's own connection (STYLE T6). One
 * mutex guards the cache of built jobs and the list of running chunks; no database call and
 * no computation runs under it. */
#include "server/chunks.h"

#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "server/log.h"
#include "server/measurements.h"
#include "server/store.h"
#include "server/worker.h"

/* One built job: the holder's own (owned; its run_job made it and destroys it) or one made
 * here from the stored unit and request for the chunks this process runs of another
 * worker's job. */
typedef struct entry {
    int64_t job_id;
    size_t n_chunks;
    api_job *job;
    srv_meas_hold hold;
    int owned;
    int building; /* one thread makes it; the others wait on cv */
    int closed;   /* no new run on it (the holder loads results into it, or is done) */
    int failed;   /* could not be made: why */
    core_err why;
    int users;           /* chunk runs on it now */
    _Atomic int stop;    /* the holder ended its wait: runs on the owned job stop */
    unsigned char *ran;  /* ran[k]: chunk k was computed into job here */
    unsigned char *busy; /* busy[k]: chunk k is being computed into job now */
    unsigned long used;  /* last use (least recently used goes first) */
    struct entry *next;
} entry;

/* A chunk running in this process (for the heartbeat). */
typedef struct running {
    int64_t job_id, k;
    struct running *next;
} running;

struct srv_chunks {
    srv_ctx *ctx;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    entry *entries;
    running *runs;
    unsigned long tick;
    _Atomic int stopping;
};

static void nap_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR)
        ;
}

srv_chunks *srv_chunks_create(srv_ctx *ctx, core_err *err)
{
    srv_chunks *c = calloc(1, sizeof *c);
    if (!c) {
        core_err_set(err, CORE_E_NOMEM, "srv_chunks_create", "out of memory");
        return NULL;
    }
    c->ctx = ctx;
    atomic_init(&c->stopping, 0);
    if (pthread_mutex_init(&c->mu, NULL) != 0) {
        free(c);
        core_err_set(err, CORE_E_NOMEM, "srv_chunks_create", "cannot create a mutex");
        return NULL;
    }
    if (pthread_cond_init(&c->cv, NULL) != 0) {
        pthread_mutex_destroy(&c->mu);
        free(c);
        core_err_set(err, CORE_E_NOMEM, "srv_chunks_create", "cannot create a condition");
        return NULL;
    }
    return c;
}

/* Free e and, unless owned, its job. Outside the lock (a job's destruction may take the
 * FFTW lock, server/measurements.h). */
static void entry_free(srv_chunks *c, entry *e)
{
    if (!e)
        return;
    if (!e->owned)
        srv_job_destroy(c->ctx, e->job, &e->hold);
    free(e->ran);
    free(e->busy);
    free(e);
}

void srv_chunks_destroy(srv_chunks *c)
{
    if (!c)
        return;
    for (entry *e = c->entries, *nx; e; e = nx) {
        nx = e->next;
        entry_free(c, e);
    }
    pthread_cond_destroy(&c->cv);
    pthread_mutex_destroy(&c->mu);
    free(c);
}

void srv_chunks_stop(srv_chunks *c)
{
    if (c)
        atomic_store(&c->stopping, 1);
}

size_t srv_chunks_leases(srv_chunks *c, int64_t *job_ids, int64_t *ks, size_t max)
{
    size_t n = 0;
    if (!c)
        return 0;
    pthread_mutex_lock(&c->mu);
    for (running *r = c->runs; r && n < max; r = r->next, n++) {
        job_ids[n] = r->job_id;
        ks[n] = r->k;
    }
    pthread_mutex_unlock(&c->mu);
    return n;
}

/* ---- the cache of built jobs (under c->mu) ------------------------------------------------- */

static entry *entry_new(int64_t job_id, size_t n_chunks)
{
    entry *e = calloc(1, sizeof *e);
    if (!e)
        return NULL;
    e->job_id = job_id;
    e->n_chunks = n_chunks;
    atomic_init(&e->stop, 0);
    e->ran = calloc(n_chunks, 1);
    e->busy = calloc(n_chunks, 1);
    if (!e->ran || !e->busy) {
        free(e->ran);
        free(e->busy);
        free(e);
        return NULL;
    }
    return e;
}

static void unlink_entry(srv_chunks *c, entry *e)
{
    for (entry **pp = &c->entries; *pp; pp = &(*pp)->next)
        if (*pp == e) {
            *pp = e->next;
            return;
        }
}

/* Unlink the unused jobs made here beyond keep (keep 0: all of them, the process is idle) onto
 * *out, least recently used first. */
static void evict(srv_chunks *c, size_t keep, entry **out)
{
    for (;;) {
        size_t n = 0;
        entry *oldest = NULL;
        for (entry *e = c->entries; e; e = e->next) {
            if (e->owned)
                continue;
            n++;
            if (e->users == 0 && !e->building && (!oldest || e->used < oldest->used))
                oldest = e;
        }
        if (n <= keep || !oldest)
            return;
        unlink_entry(c, oldest);
        oldest->next = *out;
        *out = oldest;
    }
}

static void free_list(srv_chunks *c, entry *list)
{
    for (entry *e = list, *nx; e; e = nx) {
        nx = e->next;
        entry_free(c, e);
    }
}

/* Make job t->job_id for e from its stored unit and request (outside the lock). */
static void build(srv_chunks *c, srv_store *db, entry *e)
{
    char *unit = NULL, *request = NULL, type[48];
    int cancel = 0;
    int64_t attempts = 0;
    api_report rep;
    core_err_clear(&e->why);
    if (srv_store_job_inputs(db, e->job_id, &unit, &request, type, sizeof type, &cancel, &attempts,
                             &e->why) != CORE_OK) {
        e->failed = 1;
        return;
    }
    api_report_init(&rep);
    if (srv_job_create(c->ctx, db, 0, e->job_id, unit, strlen(unit), request, strlen(request),
                       &e->job, &e->hold, &rep, NULL) != CORE_OK) {
        /* the holder made the same job from the same rows: only a fault gets here */
        e->failed = 1;
        core_err_set(&e->why, rep.code ? rep.code : CORE_E_INTERNAL, "",
                     "the job could not be made again for its chunks in worker %s: %s",
                     srv_store_owner(db), rep.n ? rep.errors[0].detail : "no detail");
    } else if (api_job_max_chunks(e->job, SRV_CHUNK_TASKS_MAX) != e->n_chunks) {
        e->failed = 1; /* a build that splits differently from the holder's */
        core_err_set(&e->why, CORE_E_INTERNAL, "",
                     "worker %s splits the job into %zu chunks, its holder into %zu",
                     srv_store_owner(db), api_job_max_chunks(e->job, SRV_CHUNK_TASKS_MAX),
                     e->n_chunks);
    }
    free(unit);
    free(request);
}

/* The built job for chunk task t, in use by the caller until release(); NULL + *why when it
 * cannot be made here. */
static entry *acquire(srv_chunks *c, srv_store *db, const srv_chunk_task *t, core_err *why)
{
    entry *e, *drop = NULL;
    pthread_mutex_lock(&c->mu);
    for (e = c->entries; e; e = e->next)
        if (e->job_id == t->job_id && e->n_chunks == (size_t)t->n_chunks && !e->closed)
            break;
    if (!e) {
        if ((e = entry_new(t->job_id, (size_t)t->n_chunks)) == NULL) {
            pthread_mutex_unlock(&c->mu);
            core_err_set(why, CORE_E_NOMEM, "srv_chunks", "out of memory");
            return NULL;
        }
        e->building = 1;
        e->next = c->entries;
        c->entries = e;
        evict(c, SRV_CHUNK_CACHE, &drop);
        e->users = 1;
        pthread_mutex_unlock(&c->mu);
        free_list(c, drop);
        build(c, db, e);
        pthread_mutex_lock(&c->mu);
        e->building = 0;
        pthread_cond_broadcast(&c->cv);
    } else {
        e->users++;
        while (e->building)
            pthread_cond_wait(&c->cv, &c->mu);
    }
    e->used = ++c->tick;
    if (e->failed) {
        *why = e->why;
        e->users--;
        pthread_cond_broadcast(&c->cv);
        e = NULL;
    }
    pthread_mutex_unlock(&c->mu);
    return e;
}

static void release(srv_chunks *c, entry *e)
{
    pthread_mutex_lock(&c->mu);
    e->users--;
    pthread_cond_broadcast(&c->cv);
    pthread_mutex_unlock(&c->mu);
}

/* ---- one chunk ------------------------------------------------------------------------------ */

typedef struct run_ctx {
    srv_chunks *c;
    entry *e;
    srv_store *db;
    const srv_chunk_task *t;
    double last_ms;
    int stopped; /* the database said stop (lease lost, job cancelled or ended) */
} run_ctx;

/* The chunk's progress: SIGTERM and the holder's end are seen at once, the database (a
 * cancel on any front end, a lease taken over) at most every SRV_PROGRESS_MS. */
static int chunk_progress(void *vctx, double fraction)
{
    run_ctx *rc = vctx;
    if (atomic_load(&rc->c->stopping) || atomic_load(&rc->e->stop))
        return 1;
    double now = srv_log_mono_ms();
    if (now - rc->last_ms >= SRV_PROGRESS_MS) {
        core_err e;
        int stop = 0;
        core_err_clear(&e);
        rc->last_ms = now;
        /* a failed write is harmless: the next one or the result write decides */
        if (srv_store_chunk_progress(rc->db, rc->t->job_id, rc->t->k, fraction, &stop, &e) ==
                CORE_OK &&
            stop)
            rc->stopped = 1;
    }
    return rc->stopped;
}

/* Store chunk t's outcome: done with its bytes, or failed with why. */
static void store_outcome(srv_store *db,
                          const srv_chunk_task *t,
                          const unsigned char *blob,
                          size_t len,
                          double run_ms,
                          const core_err *why)
{
    core_err e;
    int stored = 0;
    core_err_clear(&e);
    if (srv_store_chunk_done(db, t->job_id, t->k, blob, len, run_ms, why, &stored, &e) != CORE_OK)
        srv_log_msg("warn",
                    "job %lld: chunk %lld: cannot store its result (its lease runs out, "
                    "another worker runs it again): %s",
                    (long long)t->job_id, (long long)t->k, e.detail);
    else if (!stored)
        srv_log_msg("info", "job %lld: chunk %lld was taken over or its job ended: result dropped",
                    (long long)t->job_id, (long long)t->k);
}

/* Run claimed chunk t into e's job and store the outcome. */
static void run_task(srv_chunks *c, srv_store *db, entry *e, const srv_chunk_task *t)
{
    run_ctx rc = {c, e, db, t, srv_log_mono_ms(), 0};
    running me = {t->job_id, t->k, NULL};
    core_err err;
    size_t k = (size_t)t->k, n = (size_t)t->n_chunks;
    pthread_mutex_lock(&c->mu);
    int twice = e->busy[k];
    if (!twice) {
        e->busy[k] = 1;
        me.next = c->runs;
        c->runs = &me;
    }
    pthread_mutex_unlock(&c->mu);
    if (twice)
        return; /* its lease ran out while it runs here: the run under way stores it */
    double t0 = srv_log_mono_ms();
    core_err_clear(&err);
    core_code code = api_job_run_chunk(e->job, k, n, chunk_progress, &rc, &err);
    double run_ms = srv_log_mono_ms() - t0;
    if (code == CORE_OK) {
        unsigned char *blob = NULL;
        size_t len = 0;
        pthread_mutex_lock(&c->mu);
        e->ran[k] = 1;
        pthread_mutex_unlock(&c->mu);
        code = api_job_save_chunk(e->job, k, n, &blob, &len, &err);
        if (code == CORE_OK)
            store_outcome(db, t, blob ? blob : (const unsigned char *)"", len, run_ms, NULL);
        api_free(blob);
    }
    if (code == CORE_E_CANCELLED) {
        core_err e2;
        core_err_clear(&e2);
        /* SIGTERM: back to the queue now, not after the lease; a lost lease or an ended job:
         * the release finds no row of ours and changes nothing */
        if (srv_store_chunk_release(db, t->job_id, t->k, 1, &e2) != CORE_OK)
            srv_log_msg("warn",
                        "job %lld: chunk %lld: cannot give it back (its lease runs out): %s",
                        (long long)t->job_id, (long long)t->k, e2.detail);
        else if (atomic_load(&c->stopping))
            srv_log_msg("info", "job %lld: chunk %lld back to the queue (stopping)",
                        (long long)t->job_id, (long long)t->k);
    } else if (code != CORE_OK)
        store_outcome(db, t, NULL, 0, run_ms, &err);
    pthread_mutex_lock(&c->mu);
    e->busy[k] = 0;
    for (running **pp = &c->runs; *pp; pp = &(*pp)->next)
        if (*pp == &me) {
            *pp = me.next;
            break;
        }
    pthread_mutex_unlock(&c->mu);
}

int srv_chunks_run_one(srv_chunks *c, srv_store *db, int64_t only_job, core_err *err)
{
    srv_chunk_task t;
    int got = 0;
    if (!c || atomic_load(&c->stopping))
        return 0;
    if (srv_store_chunk_claim(db, only_job, c->ctx->cfg.lease_s, &t, &got, err) != CORE_OK)
        return -1;
    if (!got) {
        if (only_job == 0) { /* idle: the jobs made here are not worth their memory now */
            entry *drop = NULL;
            pthread_mutex_lock(&c->mu);
            evict(c, 0, &drop);
            pthread_mutex_unlock(&c->mu);
            free_list(c, drop);
        }
        return 0;
    }
    core_err why;
    core_err_clear(&why);
    entry *e = acquire(c, db, &t, &why);
    if (!e) {
        store_outcome(db, &t, NULL, 0, 0, &why);
        return 1;
    }
    run_task(c, db, e, &t);
    release(c, e);
    return 1;
}

/* ---- the holder ----------------------------------------------------------------------------- */

typedef struct load_ctx {
    api_job *job;
    size_t n;
    srv_store *db;
    int64_t id;
    unsigned char *have, *refused;
    size_t requeued;
} load_ctx;

static core_code
load_one(void *vctx, int64_t k, const unsigned char *blob, size_t len, core_err *err)
{
    load_ctx *l = vctx;
    core_err e;
    if (k < 0 || (size_t)k >= l->n || l->have[k])
        return CORE_OK;
    core_err_clear(&e);
    if (api_job_load_chunk(l->job, (size_t)k, l->n, blob, len, &e) == CORE_OK) {
        l->have[k] = 1;
        return CORE_OK;
    }
    if (l->refused[k])
        return core_err_set(err, CORE_E_INTERNAL, "",
                            "chunk %lld of %zu: its stored result was refused twice (%s)",
                            (long long)k, l->n, e.detail);
    /* once more from the start: a damaged row is run again, a second refusal ends the job */
    l->refused[k] = 1;
    srv_log_msg("warn", "job %lld: chunk %lld's stored result was refused (%s): run again",
                (long long)l->id, (long long)k, e.detail);
    l->requeued++;
    return srv_store_chunk_release(l->db, l->id, k, 0, err);
}

/* Close e to new runs and wait until those under way are over; then e's job is the
 * caller's alone. */
static void close_wait(srv_chunks *c, entry *e, int stop)
{
    pthread_mutex_lock(&c->mu);
    e->closed = 1;
    if (stop)
        atomic_store(&e->stop, 1);
    while (e->users > 0)
        pthread_cond_wait(&c->cv, &c->mu);
    pthread_mutex_unlock(&c->mu);
}

/* All chunks are done: load those computed elsewhere into job. CORE_OK with l->requeued > 0
 * when some went back to the queue (the wait goes on). */
static core_code load_all(srv_chunks *c, entry *e, load_ctx *l, core_err *err)
{
    close_wait(c, e, 0);
    pthread_mutex_lock(&c->mu);
    for (size_t k = 0; k < l->n; k++)
        l->have[k] |= e->ran[k];
    pthread_mutex_unlock(&c->mu);
    l->requeued = 0;
    core_code rc = srv_store_chunk_results(l->db, l->id, load_one, l, err);
    size_t missing = 0;
    for (size_t k = 0; k < l->n; k++)
        missing += !l->have[k];
    if (rc == CORE_OK && missing && !l->requeued)
        rc = core_err_set(err, CORE_E_INTERNAL, "",
                          "%zu of %zu chunks were counted done but have no stored result", missing,
                          l->n);
    pthread_mutex_lock(&c->mu);
    e->closed = 0;
    pthread_mutex_unlock(&c->mu);
    return rc;
}

core_code srv_chunks_run_job(srv_chunks *c,
                             srv_store *db,
                             int64_t id,
                             api_job *job,
                             size_t n_chunks,
                             core_progress_fn progress,
                             void *pctx,
                             core_err *err)
{
    entry *e = entry_new(id, n_chunks);
    load_ctx l = {job, n_chunks, db, id, calloc(n_chunks, 1), calloc(n_chunks, 1), 0};
    core_code rc = CORE_OK;
    int held = 0;
    double down_since = 0;
    size_t ran_here = 0;
    if (!e || !l.have || !l.refused) {
        entry_free(c, e);
        free(l.have);
        free(l.refused);
        return core_err_set(err, CORE_E_NOMEM, "srv_chunks_run_job", "out of memory");
    }
    e->owned = 1;
    e->job = job;
    pthread_mutex_lock(&c->mu);
    e->next = c->entries;
    c->entries = e;
    pthread_mutex_unlock(&c->mu);
    if ((rc = srv_store_chunks_open(db, id, (int64_t)n_chunks, &held, err)) == CORE_OK && !held)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "", "job %lld is not held here any more",
                          (long long)id);
    double next_look = 0;
    while (rc == CORE_OK) {
        if (atomic_load(&c->stopping)) {
            rc = core_err_set(err, CORE_E_CANCELLED, "", "stopping");
            break;
        }
        core_err ce;
        core_err_clear(&ce);
        /* the holder's thread runs its own job's chunks while others remain */
        int got = srv_chunks_run_one(c, db, id, &ce);
        ran_here += got > 0;
        /* busy with its own job's chunks, it looks at the rows (and writes progress) as
         * often as progress is written; idle, every SRV_CHUNK_POLL_MS (below) */
        double now = srv_log_mono_ms();
        if (got > 0 && now < next_look)
            continue;
        next_look = now + SRV_PROGRESS_MS;
        srv_chunk_status st;
        if (srv_store_chunks_status(db, id, &st, &ce) != CORE_OK) {
            /* the database away: look again for as long as the job's lease can last (then
             * it is another worker's once the database is back: this run ends as a lost
             * lease, never as a failure of the job) */
            if (down_since == 0)
                down_since = srv_log_mono_ms();
            if (srv_log_mono_ms() - down_since > 1e3 * c->ctx->cfg.lease_s) {
                rc = core_err_set(err, SRV_E_NOT_FOUND, "",
                                  "job %lld: the database was away longer than its lease",
                                  (long long)id);
                break;
            }
            nap_ms((long)SRV_CHUNK_POLL_MS * 10);
            continue;
        }
        down_since = 0;
        if (st.failed > 0) {
            *err = st.failure;
            rc = err->code != CORE_OK ? err->code : CORE_E_INTERNAL;
            break;
        }
        if (st.n != (int64_t)n_chunks) {
            /* rows gone: the job ended elsewhere (then it is not held here), or they were
             * lost with the database: made again while the job is still this process's */
            if ((rc = srv_store_chunks_open(db, id, (int64_t)n_chunks, &held, err)) == CORE_OK &&
                !held)
                rc = core_err_set(err, SRV_E_NOT_FOUND, "", "job %lld's chunks are gone",
                                  (long long)id);
            continue;
        }
        if (st.done == st.n) {
            if ((rc = load_all(c, e, &l, err)) != CORE_OK || l.requeued == 0)
                break;
            continue;
        }
        if (progress && progress(pctx, ((double)st.done + st.running) / (double)st.n)) {
            rc = core_err_set(err, CORE_E_CANCELLED, "", "cancelled");
            break;
        }
        if (got == 0)
            nap_ms((long)SRV_CHUNK_POLL_MS);
    }
    close_wait(c, e, 1);
    pthread_mutex_lock(&c->mu);
    unlink_entry(c, e);
    pthread_mutex_unlock(&c->mu);
    if (rc == CORE_OK)
        srv_log_msg("info", "job %lld: %zu chunks as tasks, %zu of them run by this thread",
                    (long long)id, n_chunks, ran_here);
    entry_free(c, e);
    free(l.have);
    free(l.refused);
    return rc;
}

/* server/queue.c — mutex + condvar FIFO of job ids and chunk pointers (Redis src/bio.c
 * keeps one list per background job type behind one mutex; here two lanes share one lock so
 * a worker waits on a single condition). */
#include "server/queue.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CHUNK_LANE_MAX 65536 /* chunks of all running jobs; 8 bytes each: 512 KiB */

struct srv_queue {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int closed;
    /* job lane: ring buffer of `ring_cap` ids (cap plus room for uncapped recovery) */
    int64_t *ring;
    size_t ring_cap, head, count;
    size_t cap, reserved;
    /* chunk lane: array, FIFO by index */
    void **chunks;
    size_t n_chunks, chunk_cap;
    unsigned long kicks; /* srv_queue_kick calls (ends a srv_queue_pop_wait early) */
};

srv_queue *srv_queue_create(size_t cap, core_err *err)
{
    srv_queue *q = NULL;
    if (cap < 1)
        cap = 1;
    q = calloc(1, sizeof *q);
    if (!q)
        goto fail;
    q->cap = cap;
    q->ring_cap = cap;
    q->ring = calloc(q->ring_cap, sizeof *q->ring);
    if (!q->ring)
        goto fail;
    if (pthread_mutex_init(&q->mu, NULL) != 0)
        goto fail;
    if (pthread_cond_init(&q->cv, NULL) != 0) {
        pthread_mutex_destroy(&q->mu);
        goto fail;
    }
    return q;
fail:
    if (q)
        free(q->ring);
    free(q);
    core_err_set(err, CORE_E_NOMEM, "srv_queue_create", "out of memory creating the job queue");
    return NULL;
}

void srv_queue_destroy(srv_queue *q)
{
    if (!q)
        return;
    pthread_cond_destroy(&q->cv);
    pthread_mutex_destroy(&q->mu);
    free(q->ring);
    free(q->chunks);
    free(q);
}

/* Caller holds the lock and has checked the cap. */
static core_code ring_append(srv_queue *q, int64_t job_id, core_err *err)
{
    if (q->count == q->ring_cap) {
        size_t ncap = q->ring_cap * 2;
        int64_t *nr = calloc(ncap, sizeof *nr);
        if (!nr)
            return core_err_set(err, CORE_E_NOMEM, "srv_queue", "out of memory growing the queue");
        for (size_t i = 0; i < q->count; i++)
            nr[i] = q->ring[(q->head + i) % q->ring_cap];
        free(q->ring);
        q->ring = nr;
        q->ring_cap = ncap;
        q->head = 0;
    }
    q->ring[(q->head + q->count) % q->ring_cap] = job_id;
    q->count++;
    pthread_cond_signal(&q->cv);
    return CORE_OK;
}

core_code srv_queue_push_job(srv_queue *q, int64_t job_id, core_err *err)
{
    core_code rc;
    pthread_mutex_lock(&q->mu);
    if (q->closed)
        rc = core_err_set(err, CORE_E_INVALID, "srv_queue", "the server is shutting down");
    else if (q->count + q->reserved >= q->cap)
        rc = core_err_set(err, SRV_E_QUEUE_FULL, "srv_queue", "the job queue is full (%zu jobs)",
                          q->cap);
    else
        rc = ring_append(q, job_id, err);
    pthread_mutex_unlock(&q->mu);
    return rc;
}

core_code srv_queue_push_job_uncapped(srv_queue *q, int64_t job_id, core_err *err)
{
    core_code rc;
    pthread_mutex_lock(&q->mu);
    if (q->closed)
        rc = core_err_set(err, CORE_E_INVALID, "srv_queue", "the server is shutting down");
    else
        rc = ring_append(q, job_id, err);
    pthread_mutex_unlock(&q->mu);
    return rc;
}

core_code srv_queue_reserve(srv_queue *q, core_err *err)
{
    core_code rc = CORE_OK;
    pthread_mutex_lock(&q->mu);
    if (q->closed)
        rc = core_err_set(err, SRV_E_QUEUE_FULL, "srv_queue", "the server is shutting down");
    else if (q->count + q->reserved >= q->cap)
        rc = core_err_set(err, SRV_E_QUEUE_FULL, "srv_queue", "the job queue is full (%zu jobs)",
                          q->cap);
    else
        q->reserved++;
    pthread_mutex_unlock(&q->mu);
    return rc;
}

void srv_queue_fill_reserved(srv_queue *q, int64_t job_id)
{
    pthread_mutex_lock(&q->mu);
    if (q->reserved > 0)
        q->reserved--;
    /* the slot was reserved, so the ring cannot be full unless recovery overfilled it;
     * ring_append grows then. A failure here leaves the job 'queued' in SQLite, where the
     * next start-up finds it: accepted jobs are never lost. */
    if (!q->closed)
        ring_append(q, job_id, NULL);
    pthread_mutex_unlock(&q->mu);
}

void srv_queue_release_reserved(srv_queue *q)
{
    pthread_mutex_lock(&q->mu);
    if (q->reserved > 0)
        q->reserved--;
    pthread_mutex_unlock(&q->mu);
}

core_code srv_queue_push_chunk(srv_queue *q, void *chunk, core_err *err)
{
    core_code rc = CORE_OK;
    pthread_mutex_lock(&q->mu);
    if (q->n_chunks == q->chunk_cap) {
        size_t ncap = q->chunk_cap ? q->chunk_cap * 2 : 16;
        void **nc = ncap <= CHUNK_LANE_MAX ? realloc(q->chunks, ncap * sizeof *nc) : NULL;
        if (!nc) {
            rc = core_err_set(err, CORE_E_NOMEM, "srv_queue", "the chunk lane is full");
            goto out;
        }
        q->chunks = nc;
        q->chunk_cap = ncap;
    }
    q->chunks[q->n_chunks++] = chunk;
    pthread_cond_signal(&q->cv);
out:
    pthread_mutex_unlock(&q->mu);
    return rc;
}

int srv_queue_take_chunk(srv_queue *q, void *chunk)
{
    int found = 0;
    pthread_mutex_lock(&q->mu);
    for (size_t i = 0; i < q->n_chunks; i++) {
        if (q->chunks[i] == chunk) {
            memmove(q->chunks + i, q->chunks + i + 1, (q->n_chunks - i - 1) * sizeof *q->chunks);
            q->n_chunks--;
            found = 1;
            break;
        }
    }
    pthread_mutex_unlock(&q->mu);
    return found;
}

int srv_queue_pop(srv_queue *q, srv_task *out)
{
    return srv_queue_pop_wait(q, out, -1);
}

int srv_queue_pop_wait(srv_queue *q, srv_task *out, long timeout_ms)
{
    int got = 0;
    struct timespec until;
    if (timeout_ms >= 0) {
        clock_gettime(CLOCK_REALTIME, &until);
        long long ns = (long long)until.tv_nsec + (long long)timeout_ms * 1000000LL;
        until.tv_sec += (time_t)(ns / 1000000000LL);
        until.tv_nsec = (long)(ns % 1000000000LL);
    }
    pthread_mutex_lock(&q->mu);
    unsigned long kicks = q->kicks;
    for (;;) {
        if (q->closed)
            break;
        if (q->n_chunks > 0) {
            out->job_id = 0;
            out->chunk = q->chunks[0];
            memmove(q->chunks, q->chunks + 1, (q->n_chunks - 1) * sizeof *q->chunks);
            q->n_chunks--;
            got = 1;
            break;
        }
        if (q->count > 0) {
            out->job_id = q->ring[q->head];
            out->chunk = NULL;
            q->head = (q->head + 1) % q->ring_cap;
            q->count--;
            got = 1;
            break;
        }
        if (timeout_ms < 0) {
            pthread_cond_wait(&q->cv, &q->mu);
            continue;
        }
        if (q->kicks != kicks || pthread_cond_timedwait(&q->cv, &q->mu, &until) == ETIMEDOUT) {
            got = -1;
            break;
        }
    }
    pthread_mutex_unlock(&q->mu);
    return got;
}

void srv_queue_kick(srv_queue *q)
{
    pthread_mutex_lock(&q->mu);
    q->kicks++;
    pthread_cond_broadcast(&q->cv);
    pthread_mutex_unlock(&q->mu);
}

void srv_queue_close(srv_queue *q)
{
    pthread_mutex_lock(&q->mu);
    q->closed = 1;
    pthread_cond_broadcast(&q->cv);
    pthread_mutex_unlock(&q->mu);
}

size_t srv_queue_depth(srv_queue *q)
{
    size_t n;
    pthread_mutex_lock(&q->mu);
    n = q->count;
    pthread_mutex_unlock(&q->mu);
    return n;
}

int srv_queue_has_job(srv_queue *q, int64_t job_id)
{
    int found = 0;
    pthread_mutex_lock(&q->mu);
    for (size_t i = 0; i < q->count && !found; i++)
        found = q->ring[(q->head + i) % q->ring_cap] == job_id;
    pthread_mutex_unlock(&q->mu);
    return found;
}

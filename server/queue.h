/* server/queue.h — the capped job queue feeding the worker pool (STYLE T4).
 *
 * One mutex and one condition variable guard two lanes:
 *  - the job lane: a FIFO of job ids, capped at `cap` (a full lane refuses new jobs, which
 *    the HTTP layer turns into 503 + Retry-After); SQLite stays the source of truth.
 *  - the chunk lane: in-memory chunks of sweep jobs already running, served before any new
 *    job so that idle workers help finish a started job first. Chunks are opaque pointers
 *    owned by the job's owner; a chunk is claimed by removing it from the lane, under the
 *    lock, either by a worker (srv_queue_pop) or by its owner (srv_queue_take_chunk). */
#ifndef SRV_QUEUE_H
#define SRV_QUEUE_H

#include <stddef.h>
#include <stdint.h>

#include "core/err.h"

typedef struct srv_queue srv_queue;

typedef struct srv_task {
    int64_t job_id; /* > 0 for a job task */
    void *chunk;    /* non-NULL for a chunk task (then job_id is 0) */
} srv_task;

/* A queue holding at most cap (>= 1) waiting job ids. NULL + err on failure. */
srv_queue *srv_queue_create(size_t cap, core_err *err);
/* Frees the queue; no thread may be waiting in it. NULL is fine. */
void srv_queue_destroy(srv_queue *q);

/* Append a job id. SRV_E_QUEUE_FULL when cap ids (plus reservations) are waiting,
 * CORE_E_INVALID after srv_queue_close. */
core_code srv_queue_push_job(srv_queue *q, int64_t job_id, core_err *err);
/* Append a job id ignoring the cap (start-up recovery of jobs already accepted). */
core_code srv_queue_push_job_uncapped(srv_queue *q, int64_t job_id, core_err *err);

/* Reserve one slot of the job lane before a job row is committed, so that a committed job
 * always finds room: SRV_E_QUEUE_FULL when none is free. Then exactly one of
 * srv_queue_fill_reserved (the row committed) or srv_queue_release_reserved (it did not). */
core_code srv_queue_reserve(srv_queue *q, core_err *err);
void srv_queue_fill_reserved(srv_queue *q, int64_t job_id);
void srv_queue_release_reserved(srv_queue *q);

/* Append a chunk to the chunk lane (borrowed; the caller keeps it alive until it is popped
 * or taken back). CORE_E_NOMEM when the lane cannot grow. */
core_code srv_queue_push_chunk(srv_queue *q, void *chunk, core_err *err);
/* Remove chunk from the lane if it is still there: 1 when removed (the caller now runs it),
 * 0 when a worker already popped it. */
int srv_queue_take_chunk(srv_queue *q, void *chunk);

/* Wait for a task: chunks first, then jobs in FIFO order. Returns 1 with *out filled, or 0
 * once the queue is closed (pending job ids stay in SQLite as 'queued'). */
int srv_queue_pop(srv_queue *q, srv_task *out);
/* srv_queue_pop for at most timeout_ms (< 0: no limit): 1 with *out filled, 0 once closed,
 * -1 on time-out or a srv_queue_kick (the shared queue's workers: look in the database). */
int srv_queue_pop_wait(srv_queue *q, srv_task *out, long timeout_ms);
/* End every srv_queue_pop_wait now with -1 (a NOTIFY of a new job came). */
void srv_queue_kick(srv_queue *q);

/* Wake every waiter; later pops return 0 and pushes fail. */
void srv_queue_close(srv_queue *q);

/* 1 when job_id waits in the job lane (the reconciler, server/worker.c). */
int srv_queue_has_job(srv_queue *q, int64_t job_id);

/* Job ids waiting (for /metrics). */
size_t srv_queue_depth(srv_queue *q);

#endif

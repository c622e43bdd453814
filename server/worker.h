/* server/worker.h — the worker pool: N threads popping the job queue (STYLE T4).
 *
 * A worker claims a job atomically in SQLite (UPDATE ... WHERE status = 'queued'), runs it
 * through api_job and commits the result with the status change in one transaction. A sweep
 * job is split into api_job_max_chunks(job, N) chunks; the owner pushes all but the first to
 * the queue's chunk lane, where idle workers pick them up, runs the first itself, takes back
 * any chunk nobody started, waits for the rest and merges (api_job_finish). Progress is the
 * mean of the chunk fractions, written at most every SRV_PROGRESS_MS. Cancellation is an
 * _Atomic flag per running job checked in the progress callback: a user cancel ends the job
 * 'cancelled', a shutdown puts it back to 'queued' for the next start. */
#ifndef SRV_WORKER_H
#define SRV_WORKER_H

#include <stddef.h>
#include <stdint.h>

#include "core/err.h"
#include "server/srv.h"

#define SRV_PROGRESS_MS  200.0 /* minimum interval between progress writes, ms */
#define SRV_MAX_ATTEMPTS 5     /* starts of one job (crash recovery) before it is failed */

/* Start n (>= 1) workers on ctx->queue; each opens its own connection to ctx->cfg.db_path.
 * NULL + err on failure (no thread left running). */
srv_pool *srv_pool_create(srv_ctx *ctx, size_t n, core_err *err);
/* Flag running job job_id for cancellation: 1 when it is running here, else 0. */
int srv_pool_cancel(srv_pool *pool, int64_t job_id);
/* Shutdown: running jobs stop at their next step boundary and go back to 'queued', the
 * queue is closed, the threads are joined. Then srv_pool_destroy. */
void srv_pool_stop(srv_pool *pool);
void srv_pool_destroy(srv_pool *pool); /* NULL is fine */

#endif

/* server/worker.h — the worker pool: N threads popping the job queue (STYLE T4).
 *
 * A worker claims a job atomically in SQLite (UPDATE ... WHERE status = 'queued'), runs it
 * through api_job and commits the result with the status change in one transaction. A sweep
 * job is split into api_job_max_chunks(job, N) chunks; the owner pushes all but the first to
 * the queue's chunk lane, where idle workers pick them up, runs the first itself, takes back
 * any chunk nobody started, waits for the rest and merges (api_job_finish). Progress is the
 * mean of the chunk fractions, written at most every SRV_PROGRESS_MS. Cancellation is an
 * _Atomic flag per running job checked in the progress callback: a user cancel ends the job
 * 'cancelled', a shutdown puts it back to 'queued' for the next start, a job past
 * cfg.job_timeout_s ends 'failed' with a problem document saying so.
 *
 * Durability: a failed claim or final write is tried SRV_DB_TRIES times with backoff; a
 * result that cannot be stored fails the job instead; whatever still fails is left to the
 * reconciler thread, which enqueues again every active job no queue or worker holds. */
#ifndef SRV_WORKER_H
#define SRV_WORKER_H

#include <stddef.h>
#include <stdint.h>

#include "core/err.h"
#include "server/srv.h"

#define SRV_PROGRESS_MS   200.0 /* minimum interval between progress writes, ms */
#define SRV_MAX_ATTEMPTS  5     /* starts of one job (crash recovery) before it is failed */
#define SRV_DB_TRIES      5     /* tries of a job's claim / final write (backoff 50..400 ms) */
#define SRV_DB_BACKOFF_MS 50L   /* first wait between tries, doubled each time */
#define SRV_RECONCILE_MS  5000  /* default interval of the reconciler (cfg.reconcile_ms) */
#define SRV_CHECK_PASSES  120   /* quick_check every this many passes (10 min by default) */
/* The shared queue (PostgreSQL, server/store.h): a claimed job is leased for cfg.lease_s
 * (SRV_LEASE_S unless --lease says otherwise), renewed every third of it; a killed worker's
 * jobs are claimed again after at most one lease. Idle workers look for new jobs at once on
 * NOTIFY and every SRV_POLL_MS without one. */
#define SRV_LEASE_S       30.0
#define SRV_LEASE_MIN_S   1
#define SRV_LEASE_MAX_S   3600
#define SRV_POLL_MS       1000
#define SRV_HEARTBEAT_MAX 1024 /* leases renewed per beat (jobs running in one process) */

/* HTTP status of a job's failure code: the numeric ones (singular, no convergence, not
 * finite, dimensions) are the request's values at fault, 422; memory, database and internal
 * errors 500; else api_http_status. Also used at POST, where api_job_create already runs. */
int srv_job_error_status(core_code code);

/* Start n (>= 1) workers on ctx->queue; each opens its own connection to ctx->cfg.db_path.
 * With cfg.shared_queue they claim from the database instead, chunk tasks of any worker's
 * jobs before new jobs (server/chunks.h; a job whose analysis is not portable still runs its
 * chunks on this process's threads, through ctx->queue's chunk lane), beside a lease thread
 * in place of the reconciler. NULL + err on failure (no thread left running). */
srv_pool *srv_pool_create(srv_ctx *ctx, size_t n, core_err *err);
/* Flag running job job_id for cancellation: 1 when it is running here, else 0. */
int srv_pool_cancel(srv_pool *pool, int64_t job_id);
/* Shutdown: running jobs stop at their next step boundary and go back to 'queued', the
 * queue is closed, the threads are joined. Then srv_pool_destroy. */
void srv_pool_stop(srv_pool *pool);
void srv_pool_destroy(srv_pool *pool); /* NULL is fine */

#endif

/* server/chunks.h — chunks as tasks of the shared queue (issue 14; PostgreSQL only): the
 * chunks of one job run side by side on the workers of every machine.
 *
 * The worker that holds a job whose analysis can run its chunks in other processes
 * (api_job_chunks_portable) splits it into api_job_max_chunks(job, SRV_CHUNK_TASKS_MAX)
 * chunks — a count that depends on the job alone, never on how many workers exist, so the
 * result cannot depend on the fleet — writes one row per chunk (srv_store_chunks_open) and
 * then runs chunks of its job like any other worker while it waits. Any idle worker thread
 * claims a chunk (srv_chunks_run_one), builds the job from its stored unit and request once
 * per process (a small cache), runs api_job_run_chunk and stores api_job_save_chunk's bytes
 * while it holds the chunk's lease. When every chunk is done the holder loads the results it
 * did not compute itself (api_job_load_chunk) and api_job_finish merges them into the bytes
 * of a one-process run. Leases of running chunks are renewed with the job leases
 * (srv_chunks_leases, server/worker.c's lease thread); a chunk whose worker died is claimed
 * again once its lease runs out; srv_chunks_stop (SIGTERM) gives the running chunks back at
 * once. The SQLite engine and the analyses that are not portable run as before: all chunks
 * on the threads of the one process (server/worker.c, server/queue.h). */
#ifndef SRV_CHUNKS_H
#define SRV_CHUNKS_H

#include <stddef.h>
#include <stdint.h>

#include "api/job.h"
#include "core/err.h"
#include "core/progress.h"
#include "server/srv.h"

/* Chunks of one job on the shared queue. Enough for every core of a large fleet to get
 * several (a 600-speed Campbell: 300 chunks of two speeds), few enough that the queue's work
 * per chunk (claim, result write, about 1 ms of database CPU) stays small beside the compute
 * of a chunk, and a job's rows stay a few hundred. */
#define SRV_CHUNK_TASKS_MAX 300
/* The holder's look at its job's chunk rows while other workers run them, ms: the delay
 * between the last chunk done and the merge. */
#define SRV_CHUNK_POLL_MS 20
/* Jobs one process keeps built for the chunks it runs (each up to a job's model and per-speed
 * storage); the least recently used unused one goes first. */
#define SRV_CHUNK_CACHE 4

typedef struct srv_chunks srv_chunks;

/* The chunk runner of one process (ctx: configuration, job creation). NULL + err. */
srv_chunks *srv_chunks_create(srv_ctx *ctx, core_err *err);
/* Every chunk run is over (srv_chunks_stop, then the threads joined). NULL is fine. */
void srv_chunks_destroy(srv_chunks *c);
/* Shutdown: running chunk runs stop at their next progress call and go back to queued at
 * once; later srv_chunks_run_one claim nothing. */
void srv_chunks_stop(srv_chunks *c);

/* Claim one chunk (only_job > 0: of that job only) and run it on the calling thread with its
 * own connection db. 1 when one was claimed, 0 when none was queued, -1 when the claim
 * failed (err says why; try again later). */
int srv_chunks_run_one(srv_chunks *c, srv_store *db, int64_t only_job, core_err *err);

/* The holder of job id (claimed, job built from it) with n_chunks > 1: run the job's chunks
 * as tasks and wait until all of them are in job. progress(pctx, fraction done) is called
 * every SRV_CHUNK_POLL_MS; a nonzero return ends the wait with CORE_E_CANCELLED. CORE_OK: job
 * holds every chunk, api_job_finish may run. Else the first failed chunk's code and err,
 * CORE_E_CANCELLED, or SRV_E_NOT_FOUND when this process does not hold the job any more. */
core_code srv_chunks_run_job(srv_chunks *c,
                             srv_store *db,
                             int64_t id,
                             api_job *job,
                             size_t n_chunks,
                             core_progress_fn progress,
                             void *pctx,
                             core_err *err);

/* The chunks this process runs now into job_ids[i], ks[i] (at most max): the heartbeat's. */
size_t srv_chunks_leases(srv_chunks *c, int64_t *job_ids, int64_t *ks, size_t max);

#endif

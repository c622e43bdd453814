/* server/store_pg_chunks.c — chunks as tasks of the shared queue (server/store.h, the rows
 * of migrations/pg/0006_job_chunks.sql). A chunk is claimed like a job (the first queued row,
 * or one whose lease ran out, FOR UPDATE SKIP LOCKED: claimers on any machine never wait for
 * each other or take the same row) and every write after the claim checks claimed_by, so a
 * worker that lost a chunk's lease cannot store over the one that took it over. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "server/log.h"
#include "server/store_int.h"

#define SRV_PG_CHUNK_BATCH 8 /* chunk results fetched per statement by the holder */

core_code srv_pg_chunks_open(srv_store *s, int64_t id, int64_t n_chunks, int *held, core_err *err)
{
    PGresult *r = NULL;
    core_code rc;
    *held = 0;
    if ((rc = srv_pg_begin(s, err)) != CORE_OK)
        return rc;
    /* FOR UPDATE: the lease cannot change hands while the rows are written */
    if ((rc = srv_pg_q(s, &r, err,
                       "SELECT 1 FROM jobs WHERE id = $1 AND status = 'running' AND claimed_by = "
                       "$2 FOR UPDATE",
                       "it", id, s->owner)) != CORE_OK)
        goto out;
    if (PQntuples(r) == 0)
        goto out; /* rolled back: nothing was written */
    /* the chunk count is the job's own (server/chunks.c), so a row of another count is from
     * an older build: its result would not fit this split */
    if ((rc = srv_pg_q(s, NULL, err, "DELETE FROM job_chunks WHERE job_id = $1 AND n_chunks <> $2",
                       "ii", id, n_chunks)) != CORE_OK ||
        (rc = srv_pg_q(s, NULL, err,
                       "INSERT INTO job_chunks (job_id, k, n_chunks) SELECT $1, g, $2 FROM "
                       "generate_series(0, $2 - 1) g ON CONFLICT (job_id, k) DO NOTHING",
                       "ii", id, n_chunks)) != CORE_OK ||
        (rc = srv_pg_q(s, NULL, err, "SELECT pg_notify('" SRV_PG_NOTIFY "', $1)", "t", "chunks")) !=
            CORE_OK)
        goto out;
    if ((rc = srv_pg_commit(s, err)) == CORE_OK)
        *held = 1;
out:
    PQclear(r);
    if (rc != CORE_OK || !*held)
        srv_pg_rollback(s);
    return rc;
}

core_code srv_pg_chunk_claim(
    srv_store *s, int64_t only_job, double lease_s, srv_chunk_task *out, int *got, core_err *err)
{
    PGresult *r = NULL;
    /* chunk rows can always be computed again: a claim or a result lost with a crash of the
     * database only means a chunk runs once more, so this session's commits need not wait
     * for the WAL flush (two per chunk: on a disk of 3-5 ms fsyncs that, not the compute,
     * would bound a job's chunks); the job's final write asks for the flush again */
    core_err e;
    core_err_clear(&e);
    if (!s->async_commit && srv_pg_q(s, NULL, &e, "SET synchronous_commit = off", "") == CORE_OK)
        s->async_commit = 1;
    /* OF c: only the chunk row is locked, never the job row its holder keeps writing */
    core_code rc = srv_pg_qprep(
        s, &r, err,
        "WITH o AS (SELECT c.job_id, c.k, c.state FROM job_chunks c JOIN jobs j ON j.id = "
        "c.job_id WHERE (c.state = 'queued' OR (c.state = 'running' AND c.lease_until < now())) "
        "AND j.status = 'running' AND j.cancel_requested = 0 AND ($1 = 0 OR c.job_id = $1) "
        "ORDER BY c.job_id, c.k LIMIT 1 FOR UPDATE OF c SKIP LOCKED) UPDATE job_chunks c SET "
        "state = 'running', claimed_by = $2, lease_until = now() + make_interval(secs => $3), "
        "attempts = c.attempts + 1, lease_expiries = c.lease_expiries + CASE WHEN o.state = "
        "'running' THEN 1 ELSE 0 END, progress = 0, claimed_at = now() FROM o WHERE c.job_id = "
        "o.job_id AND c.k = o.k RETURNING c.job_id, c.k, c.n_chunks, c.attempts, o.state",
        "itd", only_job, s->owner, lease_s);
    *got = 0;
    if (rc == CORE_OK && PQntuples(r) > 0) {
        out->job_id = srv_pg_int(r, 0, 0);
        out->k = srv_pg_int(r, 0, 1);
        out->n_chunks = srv_pg_int(r, 0, 2);
        out->attempts = srv_pg_int(r, 0, 3);
        *got = 1;
        if (strcmp(PQgetvalue(r, 0, 4), "running") == 0)
            srv_log_msg("warn", "job %lld: chunk %lld's lease expired (worker gone): claimed again",
                        (long long)out->job_id, (long long)out->k);
    }
    PQclear(r);
    return rc;
}

core_code srv_pg_chunk_progress(
    srv_store *s, int64_t job_id, int64_t k, double fraction, int *stop, core_err *err)
{
    PGresult *r = NULL;
    if (!(fraction >= 0))
        fraction = 0;
    if (fraction > 1)
        fraction = 1;
    core_code rc = srv_pg_qprep(
        s, &r, err,
        "UPDATE job_chunks c SET progress = greatest(c.progress, $4) FROM jobs j WHERE "
        "c.job_id = $1 AND c.k = $2 AND c.claimed_by = $3 AND c.state = 'running' AND "
        "j.id = c.job_id RETURNING j.status, j.cancel_requested",
        "iitd", job_id, k, s->owner, fraction);
    /* no row: the chunk went to another worker, or the job ended and took its rows along */
    *stop = rc == CORE_OK && (PQntuples(r) == 0 || strcmp(PQgetvalue(r, 0, 0), "running") != 0 ||
                              srv_pg_int(r, 0, 1) != 0);
    PQclear(r);
    return rc;
}

core_code srv_pg_chunk_done(srv_store *s,
                            int64_t job_id,
                            int64_t k,
                            const unsigned char *blob,
                            size_t len,
                            double run_ms,
                            const core_err *why,
                            int *stored,
                            core_err *err)
{
    PGresult *r = NULL;
    core_code rc;
    if (blob)
        rc = srv_pg_qprep(
            s, &r, err,
            "UPDATE job_chunks SET state = 'done', result = $4, run_ms = $5, progress = "
            "1, lease_until = NULL, done_at = now() WHERE job_id = $1 AND k = $2 AND "
            "claimed_by = $3 AND state = 'running'",
            "iitbd", job_id, k, s->owner, (const char *)blob, len, run_ms);
    else
        rc = srv_pg_qprep(
            s, &r, err,
            "UPDATE job_chunks SET state = 'failed', error_code = $4, error_where = $5, "
            "error_text = $6, run_ms = $7, lease_until = NULL, done_at = now() WHERE "
            "job_id = $1 AND k = $2 AND claimed_by = $3 AND state = 'running'",
            "iitittd", job_id, k, s->owner, (int64_t)why->code, why->where, why->detail, run_ms);
    *stored = rc == CORE_OK && srv_pg_changes(r) > 0;
    PQclear(r);
    return rc;
}

core_code srv_pg_chunk_release(srv_store *s, int64_t job_id, int64_t k, int mine, core_err *err)
{
    /* the NOTIFY (only when a row went back) wakes idle workers for it at once */
    if (mine)
        return srv_pg_q(
            s, NULL, err,
            "WITH u AS (UPDATE job_chunks SET state = 'queued', claimed_by = NULL, "
            "lease_until = NULL, progress = 0 WHERE job_id = $1 AND k = $2 AND "
            "claimed_by = $3 AND state = 'running' RETURNING k) SELECT pg_notify('" SRV_PG_NOTIFY
            "', 'chunks') FROM u",
            "iit", job_id, k, s->owner);
    return srv_pg_q(s, NULL, err,
                    "WITH u AS (UPDATE job_chunks SET state = 'queued', claimed_by = NULL, "
                    "lease_until = NULL, progress = 0, result = NULL WHERE job_id = $1 AND k = $2 "
                    "RETURNING k) SELECT pg_notify('" SRV_PG_NOTIFY "', 'chunks') FROM u",
                    "ii", job_id, k);
}

core_code srv_pg_chunk_heartbeat(srv_store *s,
                                 const int64_t *job_ids,
                                 const int64_t *ks,
                                 size_t n,
                                 double lease_s,
                                 core_err *err)
{
    core_code rc = CORE_OK;
    if (n == 0)
        return CORE_OK;
    char *a = srv_pg_int_array(job_ids, n), *b = srv_pg_int_array(ks, n);
    if (!a || !b)
        rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_chunk_heartbeat", "out of memory");
    else
        /* the chunks this process runs now, not every row with its name: a worker restarted
         * under the same --name must not keep the dead one's chunks alive */
        rc = srv_pg_q(s, NULL, err,
                      "UPDATE job_chunks SET lease_until = now() + make_interval(secs => $4) "
                      "WHERE claimed_by = $1 AND state = 'running' AND (job_id, k) IN (SELECT * "
                      "FROM unnest($2::bigint[], $3::bigint[]))",
                      "tttd", s->owner, a, b, lease_s);
    free(a);
    free(b);
    return rc;
}

core_code srv_pg_chunks_status(srv_store *s, int64_t id, srv_chunk_status *out, core_err *err)
{
    PGresult *r = NULL;
    core_code rc =
        srv_pg_qprep(s, &r, err,
                     "SELECT count(*), count(*) FILTER (WHERE state = 'queued'), count(*) "
                     "FILTER (WHERE state = 'done'), count(*) FILTER (WHERE state = "
                     "'failed'), coalesce(sum(progress) FILTER (WHERE state = 'running'), "
                     "0) FROM job_chunks WHERE job_id = $1",
                     "i", id);
    if (rc == CORE_OK) {
        out->n = srv_pg_int(r, 0, 0);
        out->queued = srv_pg_int(r, 0, 1);
        out->done = srv_pg_int(r, 0, 2);
        out->failed = srv_pg_int(r, 0, 3);
        out->running = srv_pg_dbl(r, 0, 4);
    }
    PQclear(r);
    core_err_clear(&out->failure);
    if (rc != CORE_OK || out->failed == 0)
        return rc;
    rc = srv_pg_q(s, &r, err,
                  "SELECT error_code, coalesce(error_where, ''), coalesce(error_text, '') FROM "
                  "job_chunks WHERE job_id = $1 AND state = 'failed' ORDER BY k LIMIT 1",
                  "i", id);
    if (rc == CORE_OK && PQntuples(r) > 0)
        core_err_set(&out->failure, (core_code)srv_pg_int(r, 0, 0), PQgetvalue(r, 0, 1), "%s",
                     PQgetvalue(r, 0, 2));
    PQclear(r);
    return rc;
}

/* Field (row, col) of a binary result holding an int8: 8 bytes, network order. */
static int64_t bin_int8(const PGresult *r, int row, int col)
{
    const unsigned char *p = (const unsigned char *)PQgetvalue(r, row, col);
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v = v << 8 | p[i];
    return (int64_t)v;
}

core_code srv_pg_chunk_results(srv_store *s, int64_t id, srv_chunk_fn fn, void *ctx, core_err *err)
{
    core_code rc = CORE_OK;
    int64_t after = -1;
    /* SRV_PG_CHUNK_BATCH results at a time: a fine-mesh Campbell's chunk is megabytes
     * (api/README.md), all 300 in one result would hold them all in memory at once; binary:
     * a result as its own bytes, not as hex text of twice the size to decode */
    for (int rows = SRV_PG_CHUNK_BATCH; rc == CORE_OK && rows == SRV_PG_CHUNK_BATCH;) {
        PGresult *r = NULL;
        rc =
            srv_pg_qbin(s, &r, err,
                        "SELECT k, result FROM job_chunks WHERE job_id = $1 AND state = 'done' AND "
                        "result IS NOT NULL AND k > $2 ORDER BY k LIMIT $3",
                        "iii", id, after, (int64_t)SRV_PG_CHUNK_BATCH);
        rows = rc == CORE_OK ? PQntuples(r) : 0;
        for (int i = 0; rc == CORE_OK && i < rows; i++) {
            if (PQgetlength(r, i, 0) != 8) {
                rc = core_err_set(err, SRV_E_DB, "srv_pg_chunk_results", "k is not an int8");
                break;
            }
            after = bin_int8(r, i, 0);
            rc = fn(ctx, after, (const unsigned char *)PQgetvalue(r, i, 1),
                    (size_t)PQgetlength(r, i, 1), err);
        }
        PQclear(r);
    }
    return rc;
}

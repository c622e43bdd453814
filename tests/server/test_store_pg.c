/* tests/server/test_store_pg.c — the PostgreSQL engine's queue (server/store.h) on a
 * throw-away cluster (tests/server/pg_cluster.h): claims by two processes' connections never
 * take the same job (FOR UPDATE SKIP LOCKED), an expired lease is claimed again and counted,
 * only the lease holder stores a result, a cancel reaches the running worker through its
 * progress write, migrations applied once, the same rows on both engines. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "server/store.h"
#include "tests/server/pg_cluster.h"
#include "tests/t.h"

static const char unit_body[] = "{\"name\":\"u\"}";

/* Two connections as two worker processes ("w1", "w2"), migrated, with one unit. */
static int open_two(pgc_cluster *c, srv_store **a, srv_store **b, int64_t *unit)
{
    char mig[1024];
    int applied = -1;
    core_err err;
    core_err_clear(&err);
    snprintf(mig, sizeof mig, "%s/migrations", t_srcdir());
    *a = srv_store_open(c->url, "w1", &err);
    *b = srv_store_open(c->url, "w2", &err);
    if (!*a || !*b || srv_store_migrate(*a, mig, &applied, &err) != CORE_OK) {
        printf("open/migrate: %s\n", err.detail);
        return -1;
    }
    T_CHECK(applied >= 5); /* every file of migrations/pg */
    /* the second process finds everything applied */
    T_CHECK_EQ(srv_store_migrate(*b, mig, &applied, &err), CORE_OK);
    T_CHECK_EQ(applied, 0);
    T_CHECK_EQ(srv_store_engine(*a), SRV_ENGINE_PG);
    return srv_store_unit_insert(*a, "u", unit_body, unit, &err) == CORE_OK ? 0 : -1;
}

/* The test's fresh cluster, its two stores and the unit (open_two): 1 to run the test; 0 when
 * it is skipped (no PostgreSQL here, pgc_skip) or could not start (a failed check, and
 * everything started is torn down). */
static int two_stores(const char *name, pgc_cluster *c, srv_store **a, srv_store **b, int64_t *unit)
{
    *a = *b = NULL;
    if (!pgc_skip(name))
        return 0;
    if (pgc_start(c) != 0) {
        T_CHECK(0);
        return 0;
    }
    if (open_two(c, a, b, unit) != 0) {
        T_CHECK(0);
        srv_store_close(*a);
        srv_store_close(*b);
        pgc_destroy(c);
        return 0;
    }
    return 1;
}

static void sleep_s(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL);
}

T_TEST(srv_store_pg_queue_claims_leases_cancel)
{
    pgc_cluster c;
    srv_store *a = NULL, *b = NULL;
    int64_t unit = 0, ids[6], got_a[6], got_b[6];
    size_t na = 0, nb = 0;
    core_err err;
    core_err_clear(&err);
    if (!two_stores("srv_store_pg_queue_claims_leases_cancel", &c, &a, &b, &unit))
        return;
    for (int i = 0; i < 6; i++)
        T_CHECK_EQ(srv_store_job_insert(a, unit, 1, "modal", "{\"type\":\"modal\"}", &ids[i], &err),
                   CORE_OK);
    /* alternate claims of the two "processes": each job once, oldest first, then none */
    for (int i = 0; i < 6; i++) {
        int64_t id = 0;
        T_CHECK_EQ(srv_store_job_claim_next(i % 2 ? b : a, 30, &id, &err), CORE_OK);
        T_CHECK_EQ(id, ids[i]);
        if (i % 2)
            got_b[nb++] = id;
        else
            got_a[na++] = id;
    }
    {
        int64_t id = -1;
        T_CHECK_EQ(srv_store_job_claim_next(a, 30, &id, &err), CORE_OK);
        T_CHECK_EQ(id, 0);
    }
    srv_queue_stats qs;
    T_CHECK_EQ(srv_store_queue_stats(a, &qs, &err), CORE_OK);
    T_CHECK_EQ(qs.depth, 0);
    T_CHECK_EQ(qs.leases_expired, 0);

    /* only the lease holder ends a job: w2 cannot finish w1's job, w1 can */
    T_CHECK_EQ(srv_store_job_succeed(b, got_a[0], "{\"r\":1}", NULL, &err), SRV_E_NOT_FOUND);
    T_CHECK_EQ(srv_store_job_succeed(a, got_a[0], "{\"r\":1}", "h\n1\n", &err), CORE_OK);
    {
        char *body = NULL, *csv = NULL;
        size_t len = 0, clen = 0;
        T_CHECK_EQ(srv_store_result_get(b, got_a[0], &body, &len, &err), CORE_OK);
        T_CHECK_STR(body, "{\"r\":1}");
        T_CHECK_EQ(len, 7);
        T_CHECK_EQ(srv_store_result_csv(b, got_a[0], &csv, &clen, &err), CORE_OK);
        T_CHECK_STR(csv, "h\n1\n");
        free(body);
        free(csv);
    }

    /* a cancel asked through any connection reaches the worker at its next progress write */
    int outcome = 0, cancel = -1;
    T_CHECK_EQ(srv_store_job_progress(b, got_b[0], 0.25, &cancel, &err), CORE_OK);
    T_CHECK_EQ(cancel, 0);
    T_CHECK_EQ(srv_store_job_cancel(a, got_b[0], &outcome, &err), CORE_OK);
    T_CHECK_EQ(outcome, 2); /* running: flagged */
    T_CHECK_EQ(srv_store_job_progress(b, got_b[0], 0.5, &cancel, &err), CORE_OK);
    T_CHECK_EQ(cancel, 1);
    {
        srv_job_row row;
        T_CHECK_EQ(srv_store_job_get(a, got_b[0], &row, &err), CORE_OK);
        T_CHECK_STR(row.status, "running");
        T_CHECK_REL(row.progress, 0.5, 0);
        T_CHECK_EQ(row.cancel_requested, 1);
        srv_job_row_fini(&row);
    }

    /* a lease that is not renewed runs out: w1 holds got_a[1] for 1 s, w2's heartbeat keeps
     * its own; after 1.5 s w2 claims got_a[1] again, counted once as an expired lease: its
     * third start (the first claim, the claim after the requeue, this one) */
    {
        int64_t id = 0, hold[1] = {got_b[1]};
        T_CHECK_EQ(srv_store_job_requeue(a, got_a[1], &err), CORE_OK); /* back, then lease 1 s */
        T_CHECK_EQ(srv_store_job_claim_next(a, 1, &id, &err), CORE_OK);
        T_CHECK_EQ(id, got_a[1]);
        T_CHECK_EQ(srv_store_heartbeat(b, hold, 1, 2, 30, &err), CORE_OK);
        sleep_s(1.5);
        T_CHECK_EQ(srv_store_job_claim_next(b, 30, &id, &err), CORE_OK);
        T_CHECK_EQ(id, got_a[1]);
        T_CHECK_EQ(srv_store_queue_stats(a, &qs, &err), CORE_OK);
        T_CHECK_EQ(qs.leases_expired, 1);
        T_CHECK_EQ(qs.workers_seen, 1); /* w2's heartbeat */
        T_CHECK_EQ(qs.threads_seen, 2);
        srv_job_row row;
        T_CHECK_EQ(srv_store_job_get(a, got_a[1], &row, &err), CORE_OK);
        T_CHECK_EQ(row.attempts, 3);
        srv_job_row_fini(&row);
        /* the old holder lost it: its next progress write tells it to stop, its result is
         * refused, w2's is kept */
        int stop = 0;
        T_CHECK_EQ(srv_store_job_progress(a, got_a[1], 0.1, &stop, &err), CORE_OK);
        T_CHECK_EQ(stop, 1);
        T_CHECK_EQ(srv_store_job_progress(b, got_a[1], 0.1, &stop, &err), CORE_OK);
        T_CHECK_EQ(stop, 0);
        T_CHECK_EQ(srv_store_job_finish(a, got_a[1], "failed", NULL, "{}", &err), SRV_E_NOT_FOUND);
        T_CHECK_EQ(srv_store_job_succeed(b, got_a[1], "{\"r\":2}", NULL, &err), CORE_OK);
    }
    {
        int64_t counts[5];
        T_CHECK_EQ(srv_store_job_counts(a, counts, &err), CORE_OK);
        T_CHECK_EQ(counts[0], 0);
        T_CHECK_EQ(counts[1], 4); /* running */
        T_CHECK_EQ(counts[2], 2); /* succeeded */
    }
    T_CHECK_EQ(srv_store_worker_gone(b, &err), CORE_OK);
    T_CHECK_EQ(srv_store_queue_stats(a, &qs, &err), CORE_OK);
    T_CHECK_EQ(qs.workers_seen, 0);
    srv_store_close(a);
    srv_store_close(b);
    pgc_destroy(&c);
}

/* The database stopped: a call fails as SRV_STORE_DOWN (the 503 of srv_resp_err), without
 * waiting; once it is back the same handle works again (reconnected). */
T_TEST(srv_store_pg_down_then_back)
{
    pgc_cluster c;
    srv_store *a = NULL, *b = NULL;
    int64_t unit = 0, n = 0;
    core_err err;
    core_err_clear(&err);
    if (!two_stores("srv_store_pg_down_then_back", &c, &a, &b, &unit))
        return;
    /* a statement prepared on the old session (srv_pg_qprep) is prepared again on the new */
    srv_chunk_status st;
    T_CHECK_EQ(srv_store_chunks_status(a, 1, &st, &err), CORE_OK);
    T_CHECK_EQ(pgc_stop(&c, "fast"), 0);
    T_CHECK_EQ(srv_store_unit_count(a, &n, &err), SRV_E_DB);
    T_CHECK_STR(err.where, SRV_STORE_DOWN);
    {
        char why[96] = "";
        T_CHECK_EQ(srv_store_health(b, why, sizeof why), SRV_E_DB);
        T_CHECK_STR(why, SRV_STORE_DOWN);
    }
    T_CHECK_EQ(pgc_resume(&c), 0);
    core_err_clear(&err);
    T_CHECK_EQ(srv_store_unit_count(a, &n, &err), CORE_OK);
    T_CHECK_EQ(n, 1);
    T_CHECK_EQ(srv_store_chunks_status(a, 1, &st, &err), CORE_OK);
    T_CHECK_EQ(st.n, 0);
    srv_store_close(a);
    srv_store_close(b);
    pgc_destroy(&c);
}

/* Results walked by srv_store_chunk_results: k and first byte of each, in order. */
typedef struct walk {
    int n;
    int64_t k[8];
    unsigned char first[8];
    size_t len[8];
} walk;

static core_code
walk_one(void *ctx, int64_t k, const unsigned char *blob, size_t len, core_err *err)
{
    walk *w = ctx;
    (void)err;
    if (w->n < 8) {
        w->k[w->n] = k;
        w->first[w->n] = len ? blob[0] : 0;
        w->len[w->n++] = len;
    }
    return CORE_OK;
}

/* Chunks as tasks (server/store.h): rows made once by the job's holder, claimed by two
 * "processes" without overlap, results stored only under the chunk's lease, an expired chunk
 * lease claimed again and counted, a chunk given back, and the job's final write takes the
 * rows along with their counts into the job. SQLite refuses every chunk call. */
T_TEST(srv_store_pg_chunk_tasks)
{
    pgc_cluster c;
    srv_store *a = NULL, *b = NULL;
    int64_t unit = 0, jid = 0, id = 0;
    int held = 0, got = 0, stored = 0, stop = 0;
    srv_chunk_task t1, t2, t3;
    srv_chunk_status st;
    core_err err;
    core_err_clear(&err);
    if (!two_stores("srv_store_pg_chunk_tasks", &c, &a, &b, &unit))
        return;
    T_CHECK_EQ(srv_store_job_insert(a, unit, 1, "campbell", "{}", &jid, &err), CORE_OK);
    /* only the job's holder writes the rows */
    T_CHECK_EQ(srv_store_chunks_open(a, jid, 4, &held, &err), CORE_OK);
    T_CHECK_EQ(held, 0);
    T_CHECK_EQ(srv_store_job_claim_next(a, 30, &id, &err), CORE_OK);
    T_CHECK_EQ(id, jid);
    T_CHECK_EQ(srv_store_chunks_open(b, jid, 4, &held, &err), CORE_OK);
    T_CHECK_EQ(held, 0);
    T_CHECK_EQ(srv_store_chunks_open(a, jid, 4, &held, &err), CORE_OK);
    T_CHECK_EQ(held, 1);
    T_CHECK_EQ(srv_store_chunks_status(b, jid, &st, &err), CORE_OK);
    T_CHECK_EQ(st.n, 4);
    T_CHECK_EQ(st.queued, 4);
    /* two claimers: chunks 0 and 1, in order, each once */
    T_CHECK_EQ(srv_store_chunk_claim(a, 0, 30, &t1, &got, &err), CORE_OK);
    T_CHECK_EQ(got, 1);
    T_CHECK_EQ(srv_store_chunk_claim(b, 0, 1, &t2, &got, &err), CORE_OK); /* a 1 s lease */
    T_CHECK_EQ(got, 1);
    T_CHECK_EQ(t1.k, 0);
    T_CHECK_EQ(t2.k, 1);
    T_CHECK_EQ(t1.n_chunks, 4);
    T_CHECK_EQ(t1.attempts, 1);
    /* a result only from the chunk's holder */
    T_CHECK_EQ(
        srv_store_chunk_done(b, jid, 0, (const unsigned char *)"B", 1, 1.0, NULL, &stored, &err),
        CORE_OK);
    T_CHECK_EQ(stored, 0);
    T_CHECK_EQ(
        srv_store_chunk_done(a, jid, 0, (const unsigned char *)"A\0z", 3, 1.0, NULL, &stored, &err),
        CORE_OK);
    T_CHECK_EQ(stored, 1);
    /* chunk 1's lease (1 s) runs out without a heartbeat; w1 claims it again, counted */
    sleep_s(1.5);
    T_CHECK_EQ(srv_store_chunk_claim(a, jid, 30, &t3, &got, &err), CORE_OK);
    T_CHECK_EQ(t3.k, 1);
    T_CHECK_EQ(t3.attempts, 2);
    T_CHECK_EQ(srv_store_chunk_progress(b, jid, 1, 0.5, &stop, &err), CORE_OK);
    T_CHECK_EQ(stop, 1); /* w2 lost it */
    T_CHECK_EQ(srv_store_chunk_progress(a, jid, 1, 0.5, &stop, &err), CORE_OK);
    T_CHECK_EQ(stop, 0);
    T_CHECK_EQ(srv_store_chunk_heartbeat(a, &jid, &t3.k, 1, 30, &err), CORE_OK);
    /* chunk 2 claimed by w2 and given back (SIGTERM): queued again at once, not after a lease */
    T_CHECK_EQ(srv_store_chunk_claim(b, 0, 30, &t2, &got, &err), CORE_OK);
    T_CHECK_EQ(t2.k, 2);
    T_CHECK_EQ(srv_store_chunk_release(b, jid, 2, 1, &err), CORE_OK);
    T_CHECK_EQ(srv_store_chunks_status(a, jid, &st, &err), CORE_OK);
    T_CHECK_EQ(st.done, 1);
    T_CHECK_EQ(st.queued, 2); /* 2 and 3 */
    T_CHECK_REL(st.running, 0.5, 0);
    srv_queue_stats qs;
    T_CHECK_EQ(srv_store_queue_stats(b, &qs, &err), CORE_OK);
    T_CHECK_EQ(qs.chunks_queued, 2);
    T_CHECK_EQ(qs.chunks_running, 1);
    T_CHECK_EQ(qs.chunks_done_total, 1);
    T_CHECK_EQ(qs.chunk_leases_expired, 1);
    /* a failed chunk: its error comes back through the status */
    T_CHECK_EQ(srv_store_chunk_claim(b, 0, 30, &t2, &got, &err), CORE_OK);
    T_CHECK_EQ(t2.k, 2);
    core_err why;
    core_err_clear(&why);
    core_err_set(&why, CORE_E_NOCONV, "/speed_rpm", "no convergence at 123 rpm");
    T_CHECK_EQ(srv_store_chunk_done(b, jid, 2, NULL, 0, 2.0, &why, &stored, &err), CORE_OK);
    T_CHECK_EQ(stored, 1);
    T_CHECK_EQ(
        srv_store_chunk_done(a, jid, 1, (const unsigned char *)"C", 1, 1.0, NULL, &stored, &err),
        CORE_OK);
    T_CHECK_EQ(srv_store_chunks_status(a, jid, &st, &err), CORE_OK);
    T_CHECK_EQ(st.failed, 1);
    T_CHECK_EQ(st.failure.code, CORE_E_NOCONV);
    T_CHECK_STR(st.failure.where, "/speed_rpm");
    T_CHECK_STR(st.failure.detail, "no convergence at 123 rpm");
    /* the done results, bytes intact (a zero byte inside), in the order of k */
    walk w = {0};
    T_CHECK_EQ(srv_store_chunk_results(b, jid, walk_one, &w, &err), CORE_OK);
    T_CHECK_EQ(w.n, 2);
    T_CHECK_EQ(w.k[0], 0);
    T_CHECK_EQ(w.len[0], 3);
    T_CHECK_EQ(w.first[0], 'A');
    T_CHECK_EQ(w.k[1], 1);
    T_CHECK_EQ(w.first[1], 'C');
    /* a re-opened job keeps its rows (done stays done) */
    T_CHECK_EQ(srv_store_chunks_open(a, jid, 4, &held, &err), CORE_OK);
    T_CHECK_EQ(srv_store_chunks_status(a, jid, &st, &err), CORE_OK);
    T_CHECK_EQ(st.done, 2);
    /* the job's end: rows gone, their counts kept for /metrics */
    T_CHECK_EQ(srv_store_job_finish(a, jid, "failed", NULL, "{}", &err), CORE_OK);
    T_CHECK_EQ(srv_store_chunks_status(a, jid, &st, &err), CORE_OK);
    T_CHECK_EQ(st.n, 0);
    T_CHECK_EQ(srv_store_queue_stats(b, &qs, &err), CORE_OK);
    T_CHECK_EQ(qs.chunks_queued + qs.chunks_running, 0);
    T_CHECK_EQ(qs.chunks_done_total, 2);
    T_CHECK_EQ(qs.chunk_leases_expired, 1);
    T_CHECK_EQ(pgc_sql_long(&c, "SELECT chunk_runs FROM jobs"), 5); /* 0, 1 twice, 2 twice */
    /* SQLite: never called, refused if it were */
    {
        srv_store *lite = srv_store_open(":memory:", "w3", &err);
        T_CHECK(lite != NULL);
        core_err_clear(&err);
        T_CHECK_EQ(srv_store_chunk_claim(lite, 0, 30, &t1, &got, &err), CORE_E_INVALID);
        T_CHECK_EQ(got, 0);
        T_CHECK_STR(err.detail, "chunk tasks need the PostgreSQL engine");
        srv_store_close(lite);
    }
    srv_store_close(a);
    srv_store_close(b);
    pgc_destroy(&c);
}

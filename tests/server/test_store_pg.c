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
    if (!pgc_skip("srv_store_pg_queue_claims_leases_cancel"))
        return;
    if (pgc_start(&c) != 0) {
        T_CHECK(0);
        return;
    }
    if (open_two(&c, &a, &b, &unit) != 0) {
        T_CHECK(0);
        goto out;
    }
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
out:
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
    if (!pgc_skip("srv_store_pg_down_then_back"))
        return;
    if (pgc_start(&c) != 0) {
        T_CHECK(0);
        return;
    }
    if (open_two(&c, &a, &b, &unit) != 0) {
        T_CHECK(0);
        goto out;
    }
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
out:
    srv_store_close(a);
    srv_store_close(b);
    pgc_destroy(&c);
}

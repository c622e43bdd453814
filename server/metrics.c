/* server/metrics.c — counters and their Prometheus text format. */
#include "server/metrics.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "server/queue.h"
#include "server/store.h"

/* The status codes counted one by one; anything else lands in the last slot. */
static const int statuses[SRV_METRIC_STATUS] = {200, 201, 202, 204, 304, 400, 404, 405,
                                                409, 413, 415, 422, 500, 503, 0,   -1};

static size_t status_slot(int status)
{
    for (size_t i = 0; i < SRV_METRIC_STATUS - 1; i++)
        if (statuses[i] == status)
            return i;
    return SRV_METRIC_STATUS - 1;
}

void srv_metrics_count_request(srv_metrics *m, size_t route, int status)
{
    if (route > SRV_ROUTES_MAX)
        route = SRV_ROUTES_MAX;
    atomic_fetch_add(&m->requests[route][status_slot(status)], 1);
}

void srv_metrics_count_job(srv_metrics *m, double seconds)
{
    atomic_fetch_add(&m->job_runs, 1);
    atomic_fetch_add(&m->job_run_us, (unsigned long long)(seconds * 1e6 + 0.5));
}

typedef struct tbuf {
    char *p;
    size_t len, cap;
    int oom;
} tbuf;

static void tb_printf(tbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void tb_printf(tbuf *b, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (b->oom)
        return;
    for (;;) {
        va_start(ap, fmt);
        n = vsnprintf(b->p + b->len, b->cap - b->len, fmt, ap);
        va_end(ap);
        if (n < 0) {
            b->oom = 1;
            return;
        }
        if ((size_t)n < b->cap - b->len) {
            b->len += (size_t)n;
            return;
        }
        size_t ncap = b->cap * 2 + (size_t)n;
        char *np = realloc(b->p, ncap);
        if (!np) {
            b->oom = 1;
            return;
        }
        b->p = np;
        b->cap = ncap;
    }
}

core_code srv_metrics_text(srv_ctx *ctx, srv_store *db, char **text, size_t *len, core_err *err)
{
    tbuf b = {malloc(8192), 0, 8192, 0};
    int64_t counts[5];
    core_code rc;
    *text = NULL;
    if (!b.p)
        return core_err_set(err, CORE_E_NOMEM, "srv_metrics_text", "out of memory");
    srv_queue_stats qs;
    if ((rc = srv_store_job_counts(db, counts, err)) != CORE_OK ||
        (rc = srv_store_queue_stats(db, &qs, err)) != CORE_OK) {
        free(b.p);
        return rc;
    }
    tb_printf(&b, "# HELP hydrorotor_http_requests_total HTTP requests by route and status.\n"
                  "# TYPE hydrorotor_http_requests_total counter\n");
    for (size_t r = 0; r <= SRV_ROUTES_MAX; r++) {
        if (r >= srv_routes_count() && r != SRV_ROUTES_MAX)
            continue;
        for (size_t s = 0; s < SRV_METRIC_STATUS; s++) {
            unsigned long v = atomic_load(&ctx->metrics.requests[r][s]);
            if (v == 0)
                continue;
            if (statuses[s] > 0)
                tb_printf(&b, "hydrorotor_http_requests_total{route=\"%s\",status=\"%d\"} %lu\n",
                          srv_routes_name(r), statuses[s], v);
            else
                tb_printf(&b, "hydrorotor_http_requests_total{route=\"%s\",status=\"other\"} %lu\n",
                          srv_routes_name(r), v);
        }
    }
    tb_printf(&b, "# HELP hydrorotor_jobs Jobs in the database by state.\n"
                  "# TYPE hydrorotor_jobs gauge\n");
    for (int i = 0; i < 5; i++)
        tb_printf(&b, "hydrorotor_jobs{state=\"%s\"} %lld\n", srv_job_states[i],
                  (long long)counts[i]);
    /* SQLite: this process's in-memory queue and pool; PostgreSQL: the shared queue as every
     * front end sees it (server/store.h) */
    if (!ctx->cfg.shared_queue) {
        qs.depth = ctx->queue ? (int64_t)srv_queue_depth(ctx->queue) : 0;
        qs.workers_seen = ctx->pool ? 1 : 0;
    }
    tb_printf(&b,
              "# HELP hydrorotor_store_info The storage engine (label engine).\n"
              "# TYPE hydrorotor_store_info gauge\n"
              "hydrorotor_store_info{engine=\"%s\"} 1\n",
              srv_store_engine_name(srv_store_engine(db)));
    tb_printf(&b,
              "# HELP hydrorotor_queue_depth Jobs waiting to be claimed.\n"
              "# TYPE hydrorotor_queue_depth gauge\n"
              "hydrorotor_queue_depth %lld\n",
              (long long)qs.depth);
    tb_printf(&b,
              "# HELP hydrorotor_workers_seen Worker processes with a heartbeat in the last "
              "minute.\n"
              "# TYPE hydrorotor_workers_seen gauge\n"
              "hydrorotor_workers_seen %lld\n",
              (long long)qs.workers_seen);
    tb_printf(&b,
              "# HELP hydrorotor_leases_expired_total Jobs claimed again after their worker's "
              "lease ran out.\n"
              "# TYPE hydrorotor_leases_expired_total counter\n"
              "hydrorotor_leases_expired_total %lld\n",
              (long long)qs.leases_expired);
    /* chunks as tasks (PostgreSQL, server/chunks.c; 0 on SQLite, whose chunks stay in the
     * process that runs the job) */
    tb_printf(&b,
              "# HELP hydrorotor_chunks Chunk tasks of running jobs by state.\n"
              "# TYPE hydrorotor_chunks gauge\n"
              "hydrorotor_chunks{state=\"queued\"} %lld\n"
              "hydrorotor_chunks{state=\"running\"} %lld\n",
              (long long)qs.chunks_queued, (long long)qs.chunks_running);
    tb_printf(&b,
              "# HELP hydrorotor_chunks_done_total Chunk tasks run and stored.\n"
              "# TYPE hydrorotor_chunks_done_total counter\n"
              "hydrorotor_chunks_done_total %lld\n",
              (long long)qs.chunks_done_total);
    tb_printf(&b,
              "# HELP hydrorotor_chunk_leases_expired_total Chunk tasks claimed again after "
              "their worker's lease ran out.\n"
              "# TYPE hydrorotor_chunk_leases_expired_total counter\n"
              "hydrorotor_chunk_leases_expired_total %lld\n",
              (long long)qs.chunk_leases_expired);
    tb_printf(&b,
              "# HELP hydrorotor_job_run_seconds Wall time of job runs.\n"
              "# TYPE hydrorotor_job_run_seconds summary\n"
              "hydrorotor_job_run_seconds_sum %.6f\n"
              "hydrorotor_job_run_seconds_count %lu\n",
              (double)atomic_load(&ctx->metrics.job_run_us) / 1e6,
              atomic_load(&ctx->metrics.job_runs));
    if (b.oom) {
        free(b.p);
        return core_err_set(err, CORE_E_NOMEM, "srv_metrics_text", "out of memory");
    }
    *text = b.p;
    *len = b.len;
    return CORE_OK;
}

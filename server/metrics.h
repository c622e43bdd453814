/* server/metrics.h — Prometheus text exposition of the server's _Atomic counters
 * (STYLE T4: fields of the server context, no free globals). */
#ifndef SRV_METRICS_H
#define SRV_METRICS_H

#include <sqlite3.h>

#include "server/srv.h"

/* Count one finished request of route index `route` (SRV_ROUTES_MAX = unmatched). */
void srv_metrics_count_request(srv_metrics *m, size_t route, int status);
/* Count one job run of `seconds`. */
void srv_metrics_count_job(srv_metrics *m, double seconds);
/* The exposition text (malloc'd, caller frees): hydrorotor_http_requests_total{route,status},
 * hydrorotor_jobs{state} (from db), hydrorotor_queue_depth, hydrorotor_job_run_seconds_sum /
 * _count. */
core_code srv_metrics_text(srv_ctx *ctx, srv_store *db, char **text, size_t *len, core_err *err);

#endif

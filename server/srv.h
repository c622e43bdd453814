/* server/srv.h — the server context shared by the HTTP threads and the worker pool, and the
 * handler interface of the route table. One context per process, made in main (no free
 * globals, STYLE T4): configuration, queue, pool, static files, metrics counters. */
#ifndef SRV_SRV_H
#define SRV_SRV_H

#include <pthread.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "api/report.h"
#include "core/err.h"

#define SRV_PATH_MAX       4096
#define SRV_ROUTES_MAX     32 /* entries of the route table (metrics array size) */
#define SRV_METRIC_STATUS  16 /* distinct status codes counted per route */
#define SRV_RETRY_AFTER_S  2  /* Retry-After of a 503 for a full queue, s */
#define SRV_LIST_LIMIT_DEF 100
#define SRV_LIST_LIMIT_MAX 1000

typedef struct srv_queue srv_queue;
typedef struct srv_pool srv_pool;
typedef struct srv_static srv_static;
typedef struct srv_auth srv_auth;
typedef struct srv_store srv_store; /* server/store.h */

#define SRV_CORS_MAX 16 /* --cors-origin entries */

typedef struct srv_adm srv_adm;

typedef struct srv_config {
    char db_path[SRV_PATH_MAX]; /* an SQLite path or a PostgreSQL URL (server/store.h) */
    int shared_queue;           /* PostgreSQL: the queue is the jobs table, not ctx->queue */
    char worker_name[128];      /* claimed_by of this process's jobs ("" = host:pid) */
    double lease_s;             /* lease of a claimed job (PostgreSQL), s */
    char listen_host[64];
    unsigned port;
    size_t workers;
    size_t http_threads;
    size_t queue_max;
    size_t body_max;
    char examples_dir[SRV_PATH_MAX]; /* "" = none */
    char web_dir[SRV_PATH_MAX];
    char migrations_dir[SRV_PATH_MAX];
    char openapi_path[SRV_PATH_MAX];
    char port_file[SRV_PATH_MAX]; /* "" = none */
    /* access control and conventions (issue 11; server/auth.h, server/conventions.h) */
    int allow_anonymous;  /* serve without tokens on a non-loopback address */
    int metrics_open;     /* /metrics without a token */
    int require_if_match; /* PUT of a unit without If-Match: 428 */
    char cors_origins[SRV_CORS_MAX][256];
    size_t n_cors;
    char tls_cert[SRV_PATH_MAX], tls_key[SRV_PATH_MAX]; /* "" = plain HTTP */
    /* faults and exhaustion (server/admission.h, server/worker.h); 0 = no limit */
    double job_timeout_s;    /* wall time of one job (serve --job-timeout) */
    size_t reconcile_ms;     /* reconciler interval; 0 = SRV_RECONCILE_MS */
    size_t conns_per_client; /* open connections of one client */
    size_t jobs_per_client;  /* queued or running jobs of one client */
    size_t body_budget;      /* bytes of all request bodies being read at once */
} srv_config;

typedef struct srv_metrics {
    _Atomic unsigned long requests[SRV_ROUTES_MAX + 1][SRV_METRIC_STATUS];
    _Atomic unsigned long job_runs;        /* jobs that reached a final state in a worker */
    _Atomic unsigned long long job_run_us; /* their summed run time, microseconds */
} srv_metrics;

typedef struct srv_ctx {
    srv_config cfg;
    srv_queue *queue;
    srv_pool *pool;
    srv_static *web;
    char *openapi_json; /* served as is; NULL when the file was missing */
    size_t openapi_len;
    pthread_key_t db_key; /* the calling HTTP thread's own store connection */
    int db_key_ok;
    _Atomic unsigned long next_req_id;
    srv_metrics metrics;
    srv_adm *adm; /* per-client caps, body budget (server/admission.h); NULL = none */
    /* serializes api job creation and destruction, where FFTW plans are made and freed
     * (core/spectrum.h; server/measurements.h); initialised in main */
    pthread_mutex_t fft_mu;
    /* the UDUNITS-2 unit system for quantity strings (server/quantities.h); NULL if absent */
    struct srv_units *units;
    srv_auth *auth;        /* tokens, failure slow-down, audit (server/auth.h) */
    int tls;               /* serving HTTPS (Strict-Transport-Security on every reply) */
    int anonymous_exposed; /* --allow-anonymous took effect: said at start and in /healthz */
} srv_ctx;

/* The calling thread's database connection, opened on first use and closed when the thread
 * exits (STYLE T6). NULL + err when it cannot be opened. */
srv_store *srv_ctx_db(srv_ctx *ctx, core_err *err);

/* ---- requests and responses (http.c) ---------------------------------------------------- */

typedef struct srv_req srv_req; /* one HTTP request, owned by http.c */

const char *srv_req_id(const srv_req *req);
const char *srv_req_method(const srv_req *req);
const char *srv_req_path(const srv_req *req);
/* Query argument or request header; NULL when absent. */
const char *srv_req_query(const srv_req *req, const char *key);
const char *srv_req_header(const srv_req *req, const char *name);
/* The client address the request's connection counts against (srv_client_key,
 * server/admission.h), and the client its jobs count against: "token:NAME" when the request
 * carries a token, else that address. */
const char *srv_req_client(const srv_req *req);
const char *srv_req_job_client(const srv_req *req);
/* The request body (complete, within the cap); *len its size; "" when none. */
const char *srv_req_body(const srv_req *req, size_t *len);
/* Who is asking (server/auth.h): the token name, or NULL when anonymous (no tokens exist, or
 * a path that needs none). Per-token caps key on it. */
const char *srv_req_principal(const srv_req *req);
int srv_req_role(const srv_req *req); /* an srv_role */
void srv_req_set_principal(srv_req *req, const char *name, int role);
/* The client's address as text ("127.0.0.1"). */
const char *srv_req_remote(const srv_req *req);
/* The names of the query arguments, in order, into keys (at most max); their number. */
size_t srv_req_query_keys(const srv_req *req, const char **keys, size_t max);

#define SRV_CSP_REPORT                                                                             \
    2 /* srv_resp.security_headers of the design report (server/conventions.c)                     \
       */

/* What a handler produces; http.c sends it. body is malloc'd (freed after sending) unless
 * body_static is set (then it must outlive the daemon). */
typedef struct srv_resp {
    int status;
    const char *content_type; /* static storage */
    char *body;
    size_t len;
    int body_static;
    int security_headers; /* CSP + nosniff (static files; always added for HTML); SRV_CSP_REPORT:
                             the design report's CSP (inline styles, no script) */
    char location[128];
    char allow[64];
    int retry_after; /* seconds; 0 = no header */
    const char *cache_control;
    char etag[40];  /* ETag value with its quotes; "" = none (server/conventions.h) */
    char link[512]; /* Link header (paging); "" = none */
    /* a streamed body instead of body/len (large downloads, so no HTTP thread renders one
     * whole): reader writes the next bytes into buf (at most max) and returns their count,
     * 0 at the end, < 0 on failure; reader_free(reader_cls) once the reply is done */
    long (*reader)(void *cls, char *buf, size_t max);
    void (*reader_free)(void *cls);
    void *reader_cls;
} srv_resp;

/* Respond with a JSON document (printed unformatted; json is deleted). 500 on OOM. */
void srv_resp_json_take(srv_resp *resp, int status, cJSON *json);
/* Respond with a problem document (STYLE E6); rep may be NULL. */
void srv_resp_problem(srv_resp *resp,
                      const srv_req *req,
                      int status,
                      core_code code,
                      const char *detail,
                      const api_report *rep);
/* Respond to a failed operation: the HTTP status from err->code; 5xx replies get a generic
 * detail with the request id while err->detail goes to the log only. */
void srv_resp_err(srv_resp *resp, const srv_req *req, const core_err *err);
/* Respond with text copied into a new buffer. */
void srv_resp_text(
    srv_resp *resp, int status, const char *content_type, const char *text, size_t len);

/* A route handler: params are the {placeholders} of the matched pattern, in order. */
typedef void (*srv_handler)(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);

/* ---- routes (routes.c) ------------------------------------------------------------------- */

/* Find the route of method + path and run its handler; 404 / 405 + Allow otherwise.
 * *route_index gets the route's index for metrics (SRV_ROUTES_MAX when none matched). */
void srv_routes_dispatch(srv_ctx *ctx,
                         srv_req *req,
                         const char *method,
                         const char *path,
                         srv_resp *resp,
                         size_t *route_index);
/* 1 when a route of this method matches path (so 415 is only given to real routes). */
int srv_routes_accepts_body(srv_ctx *ctx, const char *method, const char *path);
size_t srv_routes_count(void);
/* The methods path has routes for ("GET, DELETE") into allow; their number (0 = no route). */
size_t srv_routes_allow(srv_ctx *ctx, const char *path, char *allow, size_t size);
/* "METHOD pattern" of route i, e.g. "GET /api/v1/units/{id}" (static storage). */
const char *srv_routes_name(size_t i);
const char *srv_routes_pattern(size_t i);
const char *srv_routes_method(size_t i);

/* ---- handlers (handlers_*.c) -------------------------------------------------------------- */

void srv_h_units_create(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_units_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_units_get(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_units_put(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_units_delete(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_units_report(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_analyses_create(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_measurements_create(srv_ctx *ctx,
                               srv_req *req,
                               const char *const *params,
                               srv_resp *resp);
void srv_h_measurements_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_measurement_get(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_measurement_delete(srv_ctx *ctx,
                              srv_req *req,
                              const char *const *params,
                              srv_resp *resp);
void srv_h_jobs_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_jobs_get(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_jobs_delete(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_jobs_result(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_jobs_plot(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
/* access control (handlers_auth.c) */
void srv_h_whoami(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_tokens_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_tokens_create(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_tokens_revoke(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_audit_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_healthz(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_metrics(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_openapi(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_analyses(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);
void srv_h_static(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp);

/* Parse a positive decimal id ("12"); 0 when it is not one. */
int64_t srv_parse_id(const char *s);
/* srv_parse_id of a path's {id}; 0 with a 404 "no such <what>" filled in when it is none. */
int64_t srv_path_id(srv_req *req, srv_resp *resp, const char *s, const char *what);

#endif

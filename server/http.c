/* server/http.c — libmicrohttpd glue: per-request state created on the first access-handler
 * call in *req_cls and freed only in the NOTIFY_COMPLETED callback (STYLE O5, as
 * src/examples/post_example.c); bodies into a buffer capped at cfg.body_max (413, checked
 * against Content-Length before any upload and again while streaming); one access-log line
 * and one metrics count per request. */
#include "server/http.h"

#include <arpa/inet.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <sodium.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "api/job.h"
#include "api/problem.h"
#include "server/admission.h"
#include "server/auth.h"
#include "server/conventions.h"
#include "server/log.h"
#include "server/measurements.h"
#include "server/metrics.h"
#include "server/store.h"

struct srv_http {
    struct MHD_Daemon *d;
    unsigned port;
    char *tls_cert, *tls_key; /* PEM, kept for the daemon's life */
};

struct srv_req {
    srv_ctx *ctx;
    struct MHD_Connection *conn;
    char id[24];
    char method[16];
    char path[1024];
    double t0;
    char *body;
    size_t len, alloc;
    int too_large;
    int status;
    size_t bytes;
    size_t route;
    int answered;                       /* replied before the body (auth, preflight) */
    char principal[SRV_TOKEN_NAME + 1]; /* "" = anonymous (server/auth.h) */
    int role;
    char client[SRV_CLIENT_KEY]; /* srv_client_key: the address (connection caps) */
    char job_client[SRV_CLIENT_KEY + SRV_TOKEN_NAME]; /* "token:NAME", else the address */
    size_t budget;                                    /* bytes of the in-flight body budget taken */
    int over_budget;
    srv_spool spool; /* a large body (server/admission.h); body then points into its map */
};

/* ---- per-thread database connection ------------------------------------------------------ */

srv_store *srv_ctx_db(srv_ctx *ctx, core_err *err)
{
    srv_store *db;
    if (!ctx->db_key_ok) {
        core_err_set(err, SRV_E_DB, "srv_ctx_db", "no per-thread connection key");
        return NULL;
    }
    db = pthread_getspecific(ctx->db_key);
    if (db)
        return db;
    db = srv_store_open(ctx->cfg.db_path, ctx->cfg.worker_name, err);
    if (db && pthread_setspecific(ctx->db_key, db) != 0) {
        srv_store_close(db);
        core_err_set(err, SRV_E_DB, "srv_ctx_db", "cannot keep the connection");
        return NULL;
    }
    return db;
}

/* ---- request accessors ------------------------------------------------------------------- */

const char *srv_req_id(const srv_req *req)
{
    return req->id;
}

const char *srv_req_method(const srv_req *req)
{
    return req->method;
}

const char *srv_req_path(const srv_req *req)
{
    return req->path;
}

const char *srv_req_query(const srv_req *req, const char *key)
{
    return MHD_lookup_connection_value(req->conn, MHD_GET_ARGUMENT_KIND, key);
}

const char *srv_req_header(const srv_req *req, const char *name)
{
    return MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, name);
}

const char *srv_req_client(const srv_req *req)
{
    return req->client;
}

const char *srv_req_job_client(const srv_req *req)
{
    return req->job_client[0] ? req->job_client : req->client;
}

const char *srv_req_body(const srv_req *req, size_t *len)
{
    *len = req->len;
    return req->body ? req->body : "";
}

const char *srv_req_principal(const srv_req *req)
{
    return req->principal[0] ? req->principal : NULL;
}

int srv_req_role(const srv_req *req)
{
    return req->role;
}

void srv_req_set_principal(srv_req *req, const char *name, int role)
{
    snprintf(req->principal, sizeof req->principal, "%s", name ? name : "");
    req->role = role;
}

const char *srv_req_remote(const srv_req *req)
{
    return req->client;
}

typedef struct key_list {
    const char **keys;
    size_t n, max;
} key_list;

static enum MHD_Result add_key(void *cls, enum MHD_ValueKind kind, const char *key, const char *v)
{
    key_list *l = cls;
    (void)kind;
    (void)v;
    if (l->n < l->max)
        l->keys[l->n] = key;
    l->n++;
    return MHD_YES;
}

size_t srv_req_query_keys(const srv_req *req, const char **keys, size_t max)
{
    key_list l = {keys, 0, max};
    MHD_get_connection_values(req->conn, MHD_GET_ARGUMENT_KIND, add_key, &l);
    return l.n < max ? l.n : max;
}

/* ---- responses ----------------------------------------------------------------------------- */

static char *dup_mem(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

static void resp_static(srv_resp *resp, int status, const char *type, const char *text)
{
    free(resp->body);
    resp->status = status;
    resp->content_type = type;
    resp->body = (char *)(uintptr_t)text; /* body_static: never freed nor written */
    resp->len = strlen(text);
    resp->body_static = 1;
}

void srv_resp_text(
    srv_resp *resp, int status, const char *content_type, const char *text, size_t len)
{
    char *b = dup_mem(text, len);
    if (!b) {
        resp_static(
            resp, 500, "application/problem+json",
            "{\"type\":\"about:blank\",\"title\":\"Internal Server Error\",\"status\":500}");
        return;
    }
    if (!resp->body_static)
        free(resp->body);
    resp->status = status;
    resp->content_type = content_type;
    resp->body = b;
    resp->len = len;
    resp->body_static = 0;
}

void srv_resp_json_take(srv_resp *resp, int status, cJSON *json)
{
    char *text = json ? cJSON_PrintUnformatted(json) : NULL;
    cJSON_Delete(json);
    if (!text) {
        resp_static(
            resp, 500, "application/problem+json",
            "{\"type\":\"about:blank\",\"title\":\"Internal Server Error\",\"status\":500}");
        return;
    }
    srv_resp_text(resp, status, "application/json", text, strlen(text));
    cJSON_free(text);
}

void srv_resp_problem(srv_resp *resp,
                      const srv_req *req,
                      int status,
                      core_code code,
                      const char *detail,
                      const api_report *rep)
{
    char *doc = api_problem_json(status, code, detail, req ? req->path : NULL, rep);
    if (!doc) {
        resp_static(
            resp, 500, "application/problem+json",
            "{\"type\":\"about:blank\",\"title\":\"Internal Server Error\",\"status\":500}");
        return;
    }
    srv_resp_text(resp, status, "application/problem+json", doc, strlen(doc));
    api_free(doc);
    if (status == 503 && resp->retry_after == 0)
        resp->retry_after = SRV_RETRY_AFTER_S;
}

void srv_resp_err(srv_resp *resp, const srv_req *req, const core_err *err)
{
    int status = api_http_status(err->code);
    if (err->code == SRV_E_DB && strcmp(err->where, SRV_STORE_DOWN) == 0) {
        /* the database server is unreachable (server/store.h): a retry later will work, so
         * 503 + Retry-After rather than 500; nothing was accepted */
        srv_log_msg("warn", "request %s: %s", req ? req->id : "-", err->detail);
        srv_resp_problem(resp, req, 503, err->code,
                         "the database is unavailable; try again in a few seconds", NULL);
        resp->retry_after = SRV_RETRY_AFTER_S;
        return;
    }
    if (status >= 500 && err->code != SRV_E_QUEUE_FULL) {
        char detail[128];
        /* the real text (SQL, paths) goes to the log only (STYLE E6) */
        srv_log_msg("error", "request %s: %s: %s: %s", req ? req->id : "-",
                    core_code_name(err->code), err->where, err->detail);
        snprintf(detail, sizeof detail, "internal error; quote request id %s", req ? req->id : "-");
        srv_resp_problem(resp, req, status, err->code, detail, NULL);
        return;
    }
    if (status == 422 || status == 400) {
        api_report rep;
        api_report_init(&rep);
        api_report_add_err(&rep, err);
        srv_resp_problem(resp, req, status, err->code, err->detail, &rep);
        return;
    }
    srv_resp_problem(resp, req, status, err->code, err->detail, NULL);
}

/* ---- libmicrohttpd callbacks ----------------------------------------------------------- */

static int is_json_type(const char *ct)
{
    size_t n = strlen("application/json");
    if (!ct)
        return 0;
    while (*ct == ' ')
        ct++;
    return strncasecmp(ct, "application/json", n) == 0 &&
           (ct[n] == '\0' || ct[n] == ';' || ct[n] == ' ');
}

/* A POST or PUT to a route that takes a body, with a Content-Type it does not take. */
static int wrong_type(srv_ctx *ctx, const char *method, const char *url, const char *ct)
{
    return (strcmp(method, "POST") == 0 || strcmp(method, "PUT") == 0) && !is_json_type(ct) &&
           !srv_meas_accepts_type(url, ct) && srv_routes_accepts_body(ctx, method, url);
}

/* A streamed reply (srv_resp.reader) in libmicrohttpd's terms: called on the connection's
 * thread whenever the socket takes more, one piece at a time. */
typedef struct stream {
    long (*reader)(void *cls, char *buf, size_t max);
    void (*reader_free)(void *cls);
    void *cls;
} stream;

static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max)
{
    stream *st = cls;
    long n = st->reader(st->cls, buf, max);
    (void)pos;
    return n > 0    ? (ssize_t)n
           : n == 0 ? MHD_CONTENT_READER_END_OF_STREAM
                    : MHD_CONTENT_READER_END_WITH_ERROR;
}

static void stream_free(void *cls)
{
    stream *st = cls;
    if (st->reader_free)
        st->reader_free(st->cls);
    free(st);
}

static enum MHD_Result send_resp(srv_req *r, srv_resp *resp)
{
    struct MHD_Response *mr;
    enum MHD_Result ret;
    char num[32];
    stream *st = resp->reader ? malloc(sizeof *st) : NULL;
    if (st) {
        *st = (stream){resp->reader, resp->reader_free, resp->reader_cls};
        mr = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 64 * 1024, stream_read, st,
                                               stream_free);
        if (!mr)
            stream_free(st);
        resp->reader = NULL;
        if (!mr)
            return MHD_NO;
    } else if (resp->reader) {
        if (resp->reader_free)
            resp->reader_free(resp->reader_cls);
        return MHD_NO;
    } else if (resp->body_static || !resp->body)
        mr = MHD_create_response_from_buffer(resp->len, resp->body ? resp->body : (void *)"",
                                             MHD_RESPMEM_PERSISTENT);
    else
        mr = MHD_create_response_from_buffer_with_free_callback(resp->len, resp->body, free);
    if (!mr) {
        if (!resp->body_static)
            free(resp->body);
        resp->body = NULL;
        return MHD_NO;
    }
    resp->body = NULL; /* owned by the response now */
    if (resp->content_type && resp->status != 204)
        MHD_add_response_header(mr, MHD_HTTP_HEADER_CONTENT_TYPE, resp->content_type);
    MHD_add_response_header(mr, "X-Request-Id", r->id);
    if (resp->location[0])
        MHD_add_response_header(mr, MHD_HTTP_HEADER_LOCATION, resp->location);
    if (resp->allow[0])
        MHD_add_response_header(mr, MHD_HTTP_HEADER_ALLOW, resp->allow);
    if (resp->retry_after > 0) {
        snprintf(num, sizeof num, "%d", resp->retry_after);
        MHD_add_response_header(mr, MHD_HTTP_HEADER_RETRY_AFTER, num);
    }
    if (resp->cache_control)
        MHD_add_response_header(mr, MHD_HTTP_HEADER_CACHE_CONTROL, resp->cache_control);
    /* every reply: no sniffing, CSP, CORS, ETag, Link, HSTS... (server/conventions.h) */
    srv_conv_headers(r->ctx, r, resp, mr);
    r->status = resp->status;
    r->bytes = resp->len;
    ret = MHD_queue_response(r->conn, (unsigned)resp->status, mr);
    MHD_destroy_response(mr);
    return ret;
}

static enum MHD_Result respond_problem(srv_req *r, int status, core_code code, const char *detail)
{
    srv_resp resp;
    memset(&resp, 0, sizeof resp);
    srv_resp_problem(&resp, r, status, code, detail, NULL);
    return send_resp(r, &resp);
}

static enum MHD_Result on_request(void *cls,
                                  struct MHD_Connection *conn,
                                  const char *url,
                                  const char *method,
                                  const char *version,
                                  const char *upload_data,
                                  size_t *upload_data_size,
                                  void **req_cls)
{
    srv_ctx *ctx = cls;
    srv_req *r = *req_cls;
    (void)version;
    if (!r) {
        const char *cl;
        r = calloc(1, sizeof *r);
        if (!r)
            return MHD_NO;
        r->ctx = ctx;
        r->conn = conn;
        r->spool.fd = -1;
        r->t0 = srv_log_mono_ms();
        r->route = SRV_ROUTES_MAX;
        snprintf(r->id, sizeof r->id, "r%08lx",
                 (unsigned long)atomic_fetch_add(&ctx->next_req_id, 1) + 1);
        snprintf(r->method, sizeof r->method, "%s", method);
        snprintf(r->path, sizeof r->path, "%s", url);
        *req_cls = r;
        srv_client_key(conn, r->client, sizeof r->client);
        {
            /* preflight and access control before any body is read (server/auth.h) */
            srv_resp early;
            memset(&early, 0, sizeof early);
            if (!srv_conv_preflight(ctx, r, &early) || !srv_auth_request(ctx, r, &early)) {
                r->answered = 1;
                return send_resp(r, &early);
            }
        }
        /* job caps follow the token when there is one (one plant system behind a NAT is one
         * client; two systems on one host with their own tokens are two), else the address */
        if (r->principal[0])
            snprintf(r->job_client, sizeof r->job_client, "token:%s", r->principal);
        else
            snprintf(r->job_client, sizeof r->job_client, "%s", r->client);
        cl = MHD_lookup_connection_value(conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
        if (cl) {
            char *end;
            unsigned long long n = strtoull(cl, &end, 10);
            const char *ct =
                MHD_lookup_connection_value(conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_TYPE);
            if (end != cl && n > srv_body_max(ctx, method, url, ct)) {
                /* refuse before the upload: libmicrohttpd discards the body */
                r->too_large = 1;
                return respond_problem(r, 413, API_E_TOO_LARGE, "request body too large");
            }
        }
        {
            /* refused before any body is read: 415 here, 429/404/503 in server/admission.c */
            srv_resp resp;
            memset(&resp, 0, sizeof resp);
            if ((cl || srv_req_header(r, MHD_HTTP_HEADER_TRANSFER_ENCODING)) &&
                wrong_type(ctx, method, url, srv_req_header(r, MHD_HTTP_HEADER_CONTENT_TYPE)))
                srv_resp_problem(&resp, r, 415, API_E_MEDIA_TYPE,
                                 "Content-Type must be application/json", NULL);
            else
                srv_adm_precheck(ctx, r, conn, cl, &r->budget, &resp);
            if (resp.status) {
                r->too_large = 1; /* read no body */
                return send_resp(r, &resp);
            }
        }
        return MHD_YES;
    }
    if (*upload_data_size > 0) {
        size_t n = *upload_data_size;
        *upload_data_size = 0;
        if (r->too_large || r->answered)
            return MHD_YES;
        size_t cap =
            srv_body_max(ctx, r->method, r->path, srv_req_header(r, MHD_HTTP_HEADER_CONTENT_TYPE));
        if (r->len + n > r->budget && !r->over_budget) {
            /* a body without Content-Length takes its budget as it comes */
            size_t more = r->len + n - r->budget;
            if (srv_adm_body_take(ctx->adm, more))
                r->budget += more;
            else
                r->over_budget = 1;
        }
        if (r->len + n > cap || r->over_budget) {
            r->too_large = 1; /* keep reading to the end, storing nothing */
            free(r->body);
            srv_spool_close(&r->spool);
            r->body = NULL;
            r->len = r->alloc = 0;
            return MHD_YES;
        }
        if (r->spool.fd >= 0 || r->len + n > SRV_SPOOL_BYTES) {
            /* to the file: what the heap holds so far first, then every later piece */
            if ((r->spool.fd < 0 &&
                 srv_spool_write(&r->spool, ctx->cfg.db_path, r->body, r->len)) ||
                srv_spool_write(&r->spool, ctx->cfg.db_path, upload_data, n))
                return MHD_NO;
            free(r->body);
            r->body = NULL;
            r->alloc = 0;
            r->len += n;
            return MHD_YES;
        }
        if (r->len + n + 1 > r->alloc) {
            size_t na = r->alloc ? r->alloc : 4096;
            while (na < r->len + n + 1)
                na *= 2;
            if (na > cap + 1)
                na = cap + 1;
            char *nb = realloc(r->body, na);
            if (!nb)
                return MHD_NO;
            r->body = nb;
            r->alloc = na;
        }
        memcpy(r->body + r->len, upload_data, n);
        r->len += n;
        r->body[r->len] = '\0';
        return MHD_YES;
    }
    if (r->answered)
        return MHD_YES;
    if (r->over_budget)
        return respond_problem(r, 503, SRV_E_QUEUE_FULL,
                               "too many request bodies are being read; try again");
    if (r->too_large)
        return respond_problem(r, 413, API_E_TOO_LARGE, "request body too large");
    if (r->spool.fd >= 0 && !(r->body = (char *)(uintptr_t)srv_spool_map(&r->spool)))
        return respond_problem(r, 503, SRV_E_IO, "the upload could not be kept; try again");
    {
        srv_resp resp;
        memset(&resp, 0, sizeof resp);
        if (wrong_type(ctx, method, url, srv_req_header(r, MHD_HTTP_HEADER_CONTENT_TYPE))) {
            srv_resp_problem(&resp, r, 415, API_E_MEDIA_TYPE,
                             "Content-Type must be application/json", NULL);
        } else {
            srv_routes_dispatch(ctx, r, method, url, &resp, &r->route);
        }
        if (resp.status == 0)
            srv_resp_problem(&resp, r, 500, CORE_E_INTERNAL, "no response", NULL);
        return send_resp(r, &resp);
    }
}

static void on_completed(void *cls,
                         struct MHD_Connection *conn,
                         void **req_cls,
                         enum MHD_RequestTerminationCode toe)
{
    srv_ctx *ctx = cls;
    srv_req *r = *req_cls;
    (void)conn;
    (void)toe;
    if (!r)
        return;
    srv_log_access(r->id, r->method, r->path, r->status, r->bytes, srv_log_mono_ms() - r->t0);
    srv_metrics_count_request(&ctx->metrics, r->route, r->status);
    srv_auth_audit(ctx, r, r->status);
    srv_adm_body_give(ctx->adm, r->budget);
    if (r->spool.fd >= 0)
        r->body = NULL; /* it was the spool's map */
    srv_spool_close(&r->spool);
    free(r->body);
    free(r);
    *req_cls = NULL;
}

/* Per-client connection counts (server/admission.h): the key lives in the socket context. */
static void on_connection(void *cls,
                          struct MHD_Connection *conn,
                          void **socket_context,
                          enum MHD_ConnectionNotificationCode toe)
{
    srv_ctx *ctx = cls;
    if (toe == MHD_CONNECTION_NOTIFY_STARTED) {
        char *key = malloc(SRV_CLIENT_KEY);
        if (key) {
            srv_client_key(conn, key, SRV_CLIENT_KEY);
            srv_adm_conn_open(ctx->adm, key);
        }
        *socket_context = key;
    } else if (*socket_context) {
        srv_adm_conn_close(ctx->adm, *socket_context);
        free(*socket_context);
        *socket_context = NULL;
    }
}

static enum MHD_Result on_accept(void *cls, const struct sockaddr *addr, socklen_t addrlen)
{
    srv_ctx *ctx = cls;
    (void)addrlen;
    return srv_adm_conn_accept(ctx->adm, addr) ? MHD_YES : MHD_NO;
}

static void mhd_log(void *cls, const char *fmt, va_list ap)
{
    char msg[512];
    (void)cls;
    vsnprintf(msg, sizeof msg, fmt, ap);
    srv_log_msg("mhd", "%s", msg);
}

srv_http *srv_http_start(srv_ctx *ctx, core_err *err)
{
    srv_http *h = calloc(1, sizeof *h);
    struct sockaddr_in addr;
    unsigned int flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_ERROR_LOG;
    const union MHD_DaemonInfo *info;
    if (!h) {
        core_err_set(err, CORE_E_NOMEM, "srv_http_start", "out of memory");
        return NULL;
    }
    memset(&addr, 0, sizeof addr);
    addr.sin_family = AF_INET;
    addr.sin_port = htons((uint16_t)ctx->cfg.port);
    if (inet_pton(AF_INET,
                  strcmp(ctx->cfg.listen_host, "localhost") == 0 ? "127.0.0.1"
                                                                 : ctx->cfg.listen_host,
                  &addr.sin_addr) != 1) {
        core_err_set(err, CORE_E_INVALID, "--listen", "not an IPv4 address: %s",
                     ctx->cfg.listen_host);
        free(h);
        return NULL;
    }
    /* HTTPS through libmicrohttpd's GnuTLS: TLS 1.2+ only (server/conventions.h) */
    struct MHD_OptionItem tls[4] = {{MHD_OPTION_END, 0, NULL}};
    if (ctx->cfg.tls_cert[0]) {
        if (srv_conv_tls_load(ctx, &h->tls_cert, &h->tls_key, err) != CORE_OK) {
            free(h);
            return NULL;
        }
        flags |= MHD_USE_TLS;
        tls[0] = (struct MHD_OptionItem){MHD_OPTION_HTTPS_MEM_KEY, 0, h->tls_key};
        tls[1] = (struct MHD_OptionItem){MHD_OPTION_HTTPS_MEM_CERT, 0, h->tls_cert};
        tls[2] = (struct MHD_OptionItem){MHD_OPTION_HTTPS_PRIORITIES, 0,
                                         (void *)(uintptr_t)SRV_TLS_PRIORITIES};
        tls[3] = (struct MHD_OptionItem){MHD_OPTION_END, 0, NULL};
        ctx->tls = 1;
    }
    /* epoll where available (Linux), else poll: never thread-per-connection (STYLE T3) */
    flags |= MHD_is_feature_supported(MHD_FEATURE_EPOLL) == MHD_YES ? MHD_USE_EPOLL : MHD_USE_POLL;
    /* the logger first, so every daemon message goes through it */
    h->d = MHD_start_daemon(
        flags, (uint16_t)ctx->cfg.port, on_accept, ctx, on_request, ctx, MHD_OPTION_EXTERNAL_LOGGER,
        mhd_log, NULL, MHD_OPTION_SOCK_ADDR, (struct sockaddr *)&addr, MHD_OPTION_THREAD_POOL_SIZE,
        (unsigned int)ctx->cfg.http_threads, MHD_OPTION_NOTIFY_COMPLETED, on_completed, ctx,
        MHD_OPTION_CONNECTION_TIMEOUT, (unsigned int)60, MHD_OPTION_NOTIFY_CONNECTION,
        on_connection, ctx, MHD_OPTION_CONNECTION_MEMORY_LIMIT, SRV_HEAD_POOL, MHD_OPTION_ARRAY,
        tls, MHD_OPTION_END);
    if (!h->d) {
        free(h->tls_cert);
        free(h->tls_key);
        core_err_set(err, SRV_E_IO, "srv_http_start", "cannot listen on %s:%u",
                     ctx->cfg.listen_host, ctx->cfg.port);
        free(h);
        return NULL;
    }
    info = MHD_get_daemon_info(h->d, MHD_DAEMON_INFO_BIND_PORT);
    h->port = info ? info->port : ctx->cfg.port;
    return h;
}

unsigned srv_http_port(const srv_http *http)
{
    return http->port;
}

void srv_http_stop(srv_http *http)
{
    if (!http)
        return;
    MHD_stop_daemon(http->d);
    free(http->tls_cert);
    if (http->tls_key)
        sodium_memzero(http->tls_key, strlen(http->tls_key));
    free(http->tls_key);
    free(http);
}

/* server/conventions.c — see conventions.h. */
#include "server/conventions.h"
#include "server/store.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "api/plot.h"
#include "api/problem.h"
#include "server/auth.h"
#include "server/cli.h"
#include "server/queue.h"

/* The dashboard's policy: only our own scripts, styles and images (plots fetched with the
 * token become blob: URLs, web/auth.js), never framed (clickjacking), no plugins, no <base>. */
#define CSP_DASHBOARD                                                                              \
    "default-src 'self'; img-src 'self' blob: data:; object-src 'none'; base-uri 'none'; "         \
    "form-action 'self'; frame-ancestors 'none'"
/* The design report (GET /units/{id}/report): a document with inline styles and inline SVG,
 * nothing to fetch and no script. */
#define CSP_REPORT                                                                                 \
    "default-src 'none'; style-src 'unsafe-inline'; img-src data:; base-uri 'none'; "              \
    "form-action 'none'; frame-ancestors 'none'"
/* Everything else is data, never a document to render. */
#define CSP_DATA "default-src 'none'; frame-ancestors 'none'"

/* ---- CORS --------------------------------------------------------------------------------- */

static int origin_allowed(const srv_ctx *ctx, const char *origin)
{
    if (!origin)
        return 0;
    for (size_t i = 0; i < ctx->cfg.n_cors; i++)
        if (strcmp(ctx->cfg.cors_origins[i], origin) == 0)
            return 1;
    return 0;
}

int srv_conv_preflight(srv_ctx *ctx, srv_req *req, srv_resp *resp)
{
    if (strcmp(srv_req_method(req), "OPTIONS") != 0)
        return 1;
    /* preflights carry no credentials (Fetch standard): answered before access control, with
     * the path's methods; the CORS headers are added by srv_conv_headers for allowed origins
     * only. A path without routes stays 404. */
    if (srv_routes_allow(ctx, srv_req_path(req), resp->allow, sizeof resp->allow) == 0) {
        srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, "no such resource", NULL);
        return 0;
    }
    resp->status = 204;
    return 0;
}

/* ---- query arguments and Accept ------------------------------------------------------------ */

/* The query arguments each API route takes (one place; any other is a 400). Routes outside
 * /api/v1/ (static files, /healthz, /metrics) ignore theirs. */
static const struct {
    const char *method, *pattern, *keys;
} route_args[] = {
    {"GET", "/api/v1/units", " limit offset "},
    {"POST", "/api/v1/units", " from "}, /* ?from=ross (api/ross.h) */
    {"GET", "/api/v1/units/{id}", " revision "},
    {"GET", "/api/v1/units/{id}/report", " refresh "},
    {"POST", "/api/v1/units/{id}/measurements",
     " title time notes speed_rpm power_mw excitation sample_rate_hz "},
    {"GET", "/api/v1/units/{id}/measurements", " limit offset "},
    {"GET", "/api/v1/measurements/{mid}", " format "},
    {"GET", "/api/v1/jobs", " unit status limit offset "},
    {"GET", "/api/v1/jobs/{jid}/result", " format "},
    /* the plot route's arguments are the plot options' own list (api_plot_query_names) */
    {"GET", "/api/v1/audit", " since limit offset "},
    {"GET", "/api/v1/tokens", " limit offset "},
};

static const char *allowed_args(const char *method, const char *pattern)
{
    for (size_t i = 0; i < sizeof route_args / sizeof route_args[0]; i++)
        if (strcmp(route_args[i].method, method) == 0 &&
            strcmp(route_args[i].pattern, pattern) == 0)
            return route_args[i].keys;
    return " ";
}

static int plot_arg(const char *method, const char *pattern, const char *key)
{
    if (strcmp(method, "GET") != 0 || strcmp(pattern, "/api/v1/jobs/{jid}/plots/{plot}.svg") != 0)
        return 0;
    for (const char *const *q = api_plot_query_names(); q && *q; q++)
        if (strcmp(*q, key) == 0)
            return 1;
    return 0;
}

static int arg_listed(const char *list, const char *key)
{
    size_t n = strlen(key);
    for (const char *p = list; (p = strstr(p, key)) != NULL; p++)
        if (p[-1] == ' ' && p[n] == ' ')
            return 1;
    return 0;
}

/* q of the media range of Accept that matches type exactly (-1 when none does), and via
 * *any the best q of a range matching it at all (type/any or any/any). */
static double accept_q(const char *accept, const char *type, double *any)
{
    double exact = -1;
    const char *p = accept;
    size_t tl = strlen(type);
    const char *slash = strchr(type, '/');
    *any = -1;
    while (p && *p) {
        const char *end = strchr(p, ','), *semi;
        size_t n;
        double q = 1;
        while (*p == ' ')
            p++;
        n = end ? (size_t)(end - p) : strlen(p);
        semi = memchr(p, ';', n);
        if (semi) {
            const char *qs = strstr(semi, "q=");
            if (qs && qs < p + n)
                q = strtod(qs + 2, NULL);
        }
        size_t ml = semi ? (size_t)(semi - p) : n;
        while (ml > 0 && p[ml - 1] == ' ')
            ml--;
        int is_exact = ml == tl && strncasecmp(p, type, tl) == 0;
        int is_wild = (ml == 3 && strncmp(p, "*/*", 3) == 0) ||
                      (slash && ml == (size_t)(slash - type) + 2 &&
                       strncasecmp(p, type, (size_t)(slash - type) + 1) == 0 && p[ml - 1] == '*');
        if (is_exact && q > exact)
            exact = q;
        if ((is_exact || is_wild) && q > *any)
            *any = q;
        p = end ? end + 1 : NULL;
    }
    return exact;
}

/* The media types route pattern can answer with (NULL: anything, no negotiation). */
static const char *const *produces(const char *pattern)
{
    static const char *const json[] = {"application/json", "application/problem+json", NULL};
    static const char *const json_csv[] = {"application/json", "text/csv",
                                           "application/problem+json", NULL};
    static const char *const svg[] = {"image/svg+xml", "application/problem+json", NULL};
    static const char *const text[] = {"text/plain", NULL};
    static const char *const html[] = {"text/html", "application/json", "application/problem+json",
                                       NULL}; /* 200, 202 */
    if (strcmp(pattern, "/metrics") == 0)
        return text;
    if (strncmp(pattern, "/api/v1/", 8) != 0)
        return NULL;
    if (strcmp(pattern, "/api/v1/jobs/{jid}/result") == 0 ||
        strcmp(pattern, "/api/v1/measurements/{mid}") == 0)
        return json_csv;
    if (strcmp(pattern, "/api/v1/units/{id}/report") == 0)
        return html;
    if (strstr(pattern, ".svg"))
        return svg;
    return json;
}

int srv_conv_check(srv_ctx *ctx, srv_req *req, size_t route, srv_resp *resp)
{
    const char *pattern = srv_routes_pattern(route), *method = srv_routes_method(route);
    const char *accept = srv_req_header(req, "Accept");
    const char *const *types = produces(pattern);
    (void)ctx;
    if (strncmp(pattern, "/api/v1/", 8) == 0) {
        const char *keys[32], *list = allowed_args(method, pattern);
        size_t n = srv_req_query_keys(req, keys, 32);
        char detail[256] = "";
        size_t used = 0;
        for (size_t i = 0; i < n; i++)
            if (!arg_listed(list, keys[i]) && !plot_arg(method, pattern, keys[i]) &&
                used < sizeof detail) {
                int k = snprintf(detail + used, sizeof detail - used, "%s%.48s",
                                 used ? ", " : "unknown query argument(s): ", keys[i]);
                used += k > 0 ? (size_t)k : 0;
            }
        if (detail[0]) {
            api_report rep;
            api_report_init(&rep);
            api_report_add(&rep, API_E_SYNTAX, "", "%s", detail);
            srv_resp_problem(resp, req, 400, API_E_SYNTAX, detail, &rep);
            return 0;
        }
    }
    if (types && accept && *accept) {
        double any = -1;
        for (size_t i = 0; types[i]; i++) {
            double a;
            accept_q(accept, types[i], &a);
            if (a > any)
                any = a;
        }
        if (!(any > 0)) {
            char detail[200];
            snprintf(detail, sizeof detail, "this resource is available as %s%s%s", types[0],
                     types[1] && strcmp(types[1], "text/csv") == 0 ? " or " : "",
                     types[1] && strcmp(types[1], "text/csv") == 0 ? types[1] : "");
            srv_resp_problem(resp, req, 406, SRV_E_NOT_ACCEPTABLE, detail, NULL);
            return 0;
        }
    }
    return 1;
}

const char *srv_conv_format(srv_req *req, srv_resp *resp)
{
    const char *format = srv_req_query(req, "format"), *accept = srv_req_header(req, "Accept");
    double any;
    if (format) {
        if (strcmp(format, "json") == 0 || strcmp(format, "csv") == 0)
            return format;
        srv_resp_problem(resp, req, 400, API_E_SYNTAX, "format must be json or csv", NULL);
        return NULL;
    }
    if (accept && accept_q(accept, "text/csv", &any) > 0 &&
        accept_q(accept, "text/csv", &any) > accept_q(accept, "application/json", &any))
        return "csv";
    return "json";
}

/* ---- headers ------------------------------------------------------------------------------- */

void srv_conv_headers(srv_ctx *ctx, srv_req *req, const srv_resp *resp, struct MHD_Response *mr)
{
    const char *path = srv_req_path(req), *origin = srv_req_header(req, "Origin");
    int api = strncmp(path, "/api/v1/", 8) == 0 || strcmp(path, "/metrics") == 0;
    char num[64];
    MHD_add_response_header(mr, "X-Content-Type-Options", "nosniff");
    MHD_add_response_header(mr, "Referrer-Policy", "no-referrer");
    MHD_add_response_header(mr, "Content-Security-Policy",
                            resp->security_headers == SRV_CSP_REPORT ? CSP_REPORT
                            : resp->security_headers                 ? CSP_DASHBOARD
                                                                     : CSP_DATA);
    if (resp->security_headers)
        MHD_add_response_header(mr, "X-Frame-Options", "DENY");
    if (ctx->tls) {
        snprintf(num, sizeof num, "max-age=%d", SRV_HSTS_MAX_AGE_S);
        MHD_add_response_header(mr, "Strict-Transport-Security", num);
    }
    if (resp->etag[0])
        MHD_add_response_header(mr, MHD_HTTP_HEADER_ETAG, resp->etag);
    if (resp->link[0])
        MHD_add_response_header(mr, "Link", resp->link);
    if (resp->status == 401)
        MHD_add_response_header(mr, MHD_HTTP_HEADER_WWW_AUTHENTICATE,
                                srv_req_header(req, "Authorization")
                                    ? "Bearer realm=\"hydrorotor\", error=\"invalid_token\""
                                    : "Bearer realm=\"hydrorotor\"");
    /* a reply to a token holder is theirs alone: no shared or browser cache keeps it */
    if (api && srv_req_principal(req) && !resp->cache_control)
        MHD_add_response_header(mr, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    if (ctx->cfg.n_cors) {
        MHD_add_response_header(mr, MHD_HTTP_HEADER_VARY, "Origin");
        /* the origin echoed, never "*": credentials (the Authorization header) are allowed */
        if (origin_allowed(ctx, origin)) {
            MHD_add_response_header(mr, "Access-Control-Allow-Origin", origin);
            MHD_add_response_header(mr, "Access-Control-Expose-Headers",
                                    "ETag, Location, Link, Retry-After, X-Request-Id, "
                                    "WWW-Authenticate");
            if (strcmp(srv_req_method(req), "OPTIONS") == 0) {
                MHD_add_response_header(mr, "Access-Control-Allow-Methods",
                                        "GET, HEAD, POST, PUT, DELETE");
                MHD_add_response_header(mr, "Access-Control-Allow-Headers",
                                        "Authorization, Content-Type, If-Match, If-None-Match, "
                                        "Accept");
                snprintf(num, sizeof num, "%d", SRV_CORS_MAX_AGE_S);
                MHD_add_response_header(mr, "Access-Control-Max-Age", num);
            }
        }
    }
}

/* ---- ETag ------------------------------------------------------------------------------------ */

void srv_conv_etag(srv_resp *resp, int64_t revision)
{
    snprintf(resp->etag, sizeof resp->etag, "\"%lld\"", (long long)revision);
}

/* 1 when the comma-separated entity-tag list names revision (or is "*"); weak: W/ ignored. */
static int tag_listed(const char *list, int64_t revision, int weak)
{
    char want[40];
    const char *p = list;
    size_t n = (size_t)snprintf(want, sizeof want, "\"%lld\"", (long long)revision);
    while (*p) {
        while (*p == ' ' || *p == ',')
            p++;
        if (*p == '*')
            return 1;
        if (weak && strncmp(p, "W/", 2) == 0)
            p += 2;
        if (strncmp(p, want, n) == 0 && (p[n] == '\0' || p[n] == ',' || p[n] == ' '))
            return 1;
        while (*p && *p != ',')
            p++;
    }
    return 0;
}

int srv_conv_not_modified(srv_req *req, srv_resp *resp, int64_t revision)
{
    const char *inm = srv_req_header(req, MHD_HTTP_HEADER_IF_NONE_MATCH);
    if (!inm || !tag_listed(inm, revision, 1))
        return 0;
    resp->status = 304;
    resp->len = 0;
    srv_conv_etag(resp, revision);
    return 1;
}

int srv_conv_if_match(srv_ctx *ctx, srv_req *req, srv_resp *resp, int64_t revision)
{
    const char *im = srv_req_header(req, MHD_HTTP_HEADER_IF_MATCH);
    if (!im) {
        if (!ctx->cfg.require_if_match)
            return 1;
        srv_resp_problem(resp, req, 428, SRV_E_PRECONDITION,
                         "this server requires If-Match with the unit's ETag on PUT (GET the "
                         "unit first)",
                         NULL);
        return 0;
    }
    if (tag_listed(im, revision, 0))
        return 1;
    {
        char detail[160];
        snprintf(detail, sizeof detail,
                 "the unit changed: its current revision is %lld (ETag \"%lld\"); GET it and "
                 "apply your change again",
                 (long long)revision, (long long)revision);
        srv_resp_problem(resp, req, 412, SRV_E_PRECONDITION, detail, NULL);
        srv_conv_etag(resp, revision);
    }
    return 0;
}

/* ---- paging ------------------------------------------------------------------------------------
 */

static int
arg_int(srv_req *req, srv_resp *resp, const char *key, int64_t lo, int64_t hi, int64_t *v)
{
    const char *s = srv_req_query(req, key);
    char *end;
    long long x;
    if (!s)
        return 1;
    x = strtoll(s, &end, 10);
    if (end == s || *end || x < lo || x > hi) {
        char detail[128];
        api_report rep;
        snprintf(detail, sizeof detail, "query argument %s must be an integer in [%lld, %lld]", key,
                 (long long)lo, (long long)hi);
        api_report_init(&rep);
        api_report_add(&rep, API_E_SYNTAX, "", "%s", detail);
        srv_resp_problem(resp, req, 400, API_E_SYNTAX, detail, &rep);
        return 0;
    }
    *v = x;
    return 1;
}

int srv_conv_page_args(srv_req *req, srv_resp *resp, int64_t *limit, int64_t *offset)
{
    *limit = SRV_LIST_LIMIT_DEF;
    *offset = 0;
    return arg_int(req, resp, "limit", 1, SRV_LIST_LIMIT_MAX, limit) &&
           arg_int(req, resp, "offset", 0, INT64_MAX / 2, offset);
}

/* Append s percent-encoded (RFC 3986 unreserved kept) to buf at *used. */
static void put_enc(char *buf, size_t size, size_t *used, const char *s)
{
    static const char hex[] = "0123456789ABCDEF";
    for (; *s && *used + 4 < size; s++) {
        unsigned char c = (unsigned char)*s;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
            c == '-' || c == '.' || c == '_' || c == '~') {
            buf[(*used)++] = (char)c;
        } else {
            buf[(*used)++] = '%';
            buf[(*used)++] = hex[c >> 4];
            buf[(*used)++] = hex[c & 15];
        }
    }
    buf[*used] = '\0';
}

void srv_conv_page(
    srv_req *req, srv_resp *resp, cJSON *o, int64_t total, int64_t limit, int64_t offset)
{
    const char *keys[32];
    size_t n = srv_req_query_keys(req, keys, 32), used = 0;
    char link[sizeof resp->link], num[64];
    cJSON_AddNumberToObject(o, "total", (double)total);
    cJSON_AddNumberToObject(o, "limit", (double)limit);
    cJSON_AddNumberToObject(o, "offset", (double)offset);
    if (offset + limit >= total)
        return;
    /* list paths are ours and plain (/api/v1/units/12/measurements): copied as they are */
    used = (size_t)snprintf(link, sizeof link, "<%.400s", srv_req_path(req));
    const size_t base = used;
    for (size_t i = 0; i < n; i++) {
        const char *v = srv_req_query(req, keys[i]);
        if (strcmp(keys[i], "limit") == 0 || strcmp(keys[i], "offset") == 0 || !v)
            continue;
        if (used + 2 < sizeof link) {
            char sep = used == base ? '?' : '&';
            link[used++] = sep;
        }
        put_enc(link, sizeof link, &used, keys[i]);
        if (used + 2 < sizeof link)
            link[used++] = '=';
        put_enc(link, sizeof link, &used, v);
    }
    snprintf(num, sizeof num, "%climit=%lld&offset=%lld>; rel=\"next\"", used == base ? '?' : '&',
             (long long)limit, (long long)(offset + limit));
    if (used + strlen(num) < sizeof link) {
        memcpy(link + used, num, strlen(num) + 1);
        snprintf(resp->link, sizeof resp->link, "%s", link);
    }
}

void srv_conv_list_all(srv_ctx *ctx, srv_req *req, srv_resp *resp, const char *key, srv_list_fn fn)
{
    int64_t limit, offset, total = 0;
    cJSON *arr = NULL;
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!srv_conv_page_args(req, resp, &limit, &offset))
        return;
    if (!(db = srv_ctx_db(ctx, &err)) || fn(db, limit, offset, &arr, &total, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    srv_conv_list(req, resp, key, arr, total, limit, offset);
}

void srv_conv_list(srv_req *req,
                   srv_resp *resp,
                   const char *key,
                   cJSON *arr,
                   int64_t total,
                   int64_t limit,
                   int64_t offset)
{
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToObject(o, key, arr)) {
        cJSON_Delete(arr);
        cJSON_Delete(o);
        srv_resp_json_take(resp, 500, NULL);
        return;
    }
    srv_conv_page(req, resp, o, total, limit, offset);
    srv_resp_json_take(resp, 200, o);
}

/* ---- 202 hint and TLS ----------------------------------------------------------------------- */

int srv_conv_poll_hint(srv_ctx *ctx)
{
    size_t depth = ctx->queue ? srv_queue_depth(ctx->queue) : 0;
    size_t workers = ctx->cfg.workers ? ctx->cfg.workers : 1;
    if (ctx->cfg.shared_queue) {
        /* the shared queue: every front end's jobs and every worker's threads */
        srv_queue_stats qs;
        core_err err;
        srv_store *db = srv_ctx_db(ctx, &err);
        if (db && srv_store_queue_stats(db, &qs, &err) == CORE_OK) {
            depth = (size_t)qs.depth;
            workers = qs.threads_seen > 0 ? (size_t)qs.threads_seen : 1;
        }
    }
    size_t hint = 1 + depth / workers;
    return hint > SRV_POLL_HINT_MAX_S ? SRV_POLL_HINT_MAX_S : (int)hint;
}

core_code srv_conv_tls_load(const srv_ctx *ctx, char **cert, char **key, core_err *err)
{
    struct stat sb;
    size_t len;
    *cert = *key = NULL;
    if (stat(ctx->cfg.tls_key, &sb) != 0)
        return core_err_set(err, SRV_E_IO, "--tls-key", "cannot read %s", ctx->cfg.tls_key);
    if (sb.st_mode & S_IROTH)
        return core_err_set(err, CORE_E_INVALID, "--tls-key",
                            "%s is readable by every user: chmod 600 it (or 640 with a group "
                            "the server runs in)",
                            ctx->cfg.tls_key);
    if (srv_cli_read_file(ctx->cfg.tls_cert, 1u << 20, cert, &len, err) != CORE_OK ||
        srv_cli_read_file(ctx->cfg.tls_key, 1u << 20, key, &len, err) != CORE_OK) {
        free(*cert);
        *cert = NULL;
        return err->code;
    }
    return CORE_OK;
}

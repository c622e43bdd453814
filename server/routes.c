/* server/routes.c — THE route table (STYLE H1): method + pattern -> handler. A pattern is a
 * path of literal segments and {placeholders}; a placeholder may carry a literal suffix
 * ("{plot}.svg"). An unknown path is 404; a known path with another method is 405 with Allow.
 * The static-file route matches only names of the web/ allowlist, so any other path stays 404.
 * HEAD is served as GET (libmicrohttpd drops the body). */
#include <stdio.h>
#include <string.h>

#include "server/auth.h"
#include "server/conventions.h"
#include "server/srv.h"
#include "server/static.h"

#define MAX_PARAMS 3
#define PARAM_LEN  128

typedef struct route {
    const char *method;
    const char *pattern;
    srv_handler handler;
    int static_file; /* the single placeholder must name a file of the allowlist */
} route;

static const route routes[] = {
    {"GET", "/healthz", srv_h_healthz, 0},
    {"GET", "/metrics", srv_h_metrics, 0},
    {"GET", "/api/v1/openapi.json", srv_h_openapi, 0},
    {"GET", "/api/v1/analyses", srv_h_analyses, 0},
    {"POST", "/api/v1/units", srv_h_units_create, 0},
    {"GET", "/api/v1/units", srv_h_units_list, 0},
    {"GET", "/api/v1/units/{id}", srv_h_units_get, 0},
    {"PUT", "/api/v1/units/{id}", srv_h_units_put, 0},
    {"DELETE", "/api/v1/units/{id}", srv_h_units_delete, 0},
    {"POST", "/api/v1/units/{id}/analyses", srv_h_analyses_create, 0},
    {"GET", "/api/v1/units/{id}/report", srv_h_units_report, 0},
    {"POST", "/api/v1/units/{id}/measurements", srv_h_measurements_create, 0},
    {"GET", "/api/v1/units/{id}/measurements", srv_h_measurements_list, 0},
    {"GET", "/api/v1/measurements/{mid}", srv_h_measurement_get, 0},
    {"DELETE", "/api/v1/measurements/{mid}", srv_h_measurement_delete, 0},
    {"GET", "/api/v1/jobs", srv_h_jobs_list, 0},
    {"GET", "/api/v1/jobs/{jid}", srv_h_jobs_get, 0},
    {"DELETE", "/api/v1/jobs/{jid}", srv_h_jobs_delete, 0},
    {"GET", "/api/v1/jobs/{jid}/result", srv_h_jobs_result, 0},
    {"GET", "/api/v1/jobs/{jid}/plots/{plot}.svg", srv_h_jobs_plot, 0},
    {"GET", "/api/v1/whoami", srv_h_whoami, 0},
    {"GET", "/api/v1/tokens", srv_h_tokens_list, 0},
    {"POST", "/api/v1/tokens", srv_h_tokens_create, 0},
    {"DELETE", "/api/v1/tokens/{name}", srv_h_tokens_revoke, 0},
    {"GET", "/api/v1/audit", srv_h_audit_list, 0},
    {"GET", "/", srv_h_static, 0},
    {"GET", "/{file}", srv_h_static, 1},
};
#define N_ROUTES (sizeof routes / sizeof routes[0])

_Static_assert(N_ROUTES <= SRV_ROUTES_MAX, "raise SRV_ROUTES_MAX");

size_t srv_routes_count(void)
{
    return N_ROUTES;
}

const char *srv_routes_pattern(size_t i)
{
    return i < N_ROUTES ? routes[i].pattern : "unmatched";
}

const char *srv_routes_method(size_t i)
{
    return i < N_ROUTES ? routes[i].method : "";
}

const char *srv_routes_name(size_t i)
{
    static const char *const names[] = {
        "GET /healthz",
        "GET /metrics",
        "GET /api/v1/openapi.json",
        "GET /api/v1/analyses",
        "POST /api/v1/units",
        "GET /api/v1/units",
        "GET /api/v1/units/{id}",
        "PUT /api/v1/units/{id}",
        "DELETE /api/v1/units/{id}",
        "POST /api/v1/units/{id}/analyses",
        "GET /api/v1/units/{id}/report",
        "POST /api/v1/units/{id}/measurements",
        "GET /api/v1/units/{id}/measurements",
        "GET /api/v1/measurements/{mid}",
        "DELETE /api/v1/measurements/{mid}",
        "GET /api/v1/jobs",
        "GET /api/v1/jobs/{jid}",
        "DELETE /api/v1/jobs/{jid}",
        "GET /api/v1/jobs/{jid}/result",
        "GET /api/v1/jobs/{jid}/plots/{plot}.svg",
        "GET /api/v1/whoami",
        "GET /api/v1/tokens",
        "POST /api/v1/tokens",
        "DELETE /api/v1/tokens/{name}",
        "GET /api/v1/audit",
        "GET /",
        "GET /{file}",
    };
    _Static_assert(sizeof names / sizeof names[0] == N_ROUTES, "one name per route");
    return i < N_ROUTES ? names[i] : "unmatched";
}

/* Match path against pattern; fills params. 1 on a match. */
static int match(const char *pattern, const char *path, char params[MAX_PARAMS][PARAM_LEN])
{
    size_t np = 0;
    const char *p = pattern, *s = path;
    if (strcmp(pattern, "/") == 0)
        return strcmp(path, "/") == 0;
    while (*p && *s) {
        if (*p != '/' || *s != '/')
            return 0;
        p++;
        s++;
        const char *pe = strchr(p, '/'), *se = strchr(s, '/');
        size_t pl = pe ? (size_t)(pe - p) : strlen(p);
        size_t sl = se ? (size_t)(se - s) : strlen(s);
        if (pl > 0 && p[0] == '{') {
            const char *close = memchr(p, '}', pl);
            size_t suffix_len, vlen;
            if (!close || np == MAX_PARAMS)
                return 0;
            suffix_len = pl - (size_t)(close + 1 - p);
            if (sl <= suffix_len || memcmp(s + sl - suffix_len, close + 1, suffix_len) != 0)
                return 0;
            vlen = sl - suffix_len;
            if (vlen == 0 || vlen >= PARAM_LEN)
                return 0;
            memcpy(params[np], s, vlen);
            params[np][vlen] = '\0';
            np++;
        } else if (pl != sl || memcmp(p, s, pl) != 0) {
            return 0;
        }
        p += pl;
        s += sl;
    }
    return *p == '\0' && *s == '\0';
}

int srv_routes_accepts_body(srv_ctx *ctx, const char *method, const char *path)
{
    char params[MAX_PARAMS][PARAM_LEN];
    (void)ctx;
    for (size_t i = 0; i < N_ROUTES; i++)
        if (!routes[i].static_file && strcmp(routes[i].method, method) == 0 &&
            match(routes[i].pattern, path, params))
            return 1;
    return 0;
}

size_t srv_routes_allow(srv_ctx *ctx, const char *path, char *allow, size_t size)
{
    char params[MAX_PARAMS][PARAM_LEN];
    size_t n = 0;
    allow[0] = '\0';
    for (size_t i = 0; i < N_ROUTES; i++) {
        size_t used = strlen(allow);
        if (!match(routes[i].pattern, path, params) ||
            (routes[i].static_file && !srv_static_find(ctx->web, params[0])) ||
            strstr(allow, routes[i].method))
            continue;
        snprintf(allow + used, size - used, "%s%s", used ? ", " : "", routes[i].method);
        n++;
    }
    return n;
}

void srv_routes_dispatch(srv_ctx *ctx,
                         srv_req *req,
                         const char *method,
                         const char *path,
                         srv_resp *resp,
                         size_t *route_index)
{
    char params[MAX_PARAMS][PARAM_LEN];
    const char *pv[MAX_PARAMS + 1];
    char allow[64] = "";
    const char *m = strcmp(method, "HEAD") == 0 ? "GET" : method;

    *route_index = SRV_ROUTES_MAX;
    for (size_t i = 0; i < N_ROUTES; i++) {
        if (!match(routes[i].pattern, path, params))
            continue;
        if (routes[i].static_file && !srv_static_find(ctx->web, params[0]))
            continue;
        if (strcmp(routes[i].method, m) != 0) {
            size_t n = strlen(allow);
            if (!strstr(allow, routes[i].method))
                snprintf(allow + n, sizeof allow - n, "%s%s", n ? ", " : "", routes[i].method);
            continue;
        }
        for (size_t k = 0; k < MAX_PARAMS; k++)
            pv[k] = params[k];
        pv[MAX_PARAMS] = NULL;
        *route_index = i;
        /* the route's role (403), query arguments (400) and Accept (406): auth.h, conventions.h */
        if (!srv_auth_allow(ctx, req, i, resp) || !srv_conv_check(ctx, req, i, resp))
            return;
        routes[i].handler(ctx, req, pv, resp);
        return;
    }
    if (allow[0]) {
        char detail[160];
        snprintf(resp->allow, sizeof resp->allow, "%s", allow);
        snprintf(detail, sizeof detail, "method %s is not allowed here; allowed: %s", method,
                 allow);
        srv_resp_problem(resp, req, 405, SRV_E_METHOD, detail, NULL);
        return;
    }
    srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, "no such resource", NULL);
}

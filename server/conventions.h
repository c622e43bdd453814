/* server/conventions.h — the HTTP conventions other systems rely on (issue 11): CORS from an
 * allow-list and preflight, security headers, ETag / If-Match / If-None-Match on units,
 * content negotiation (Accept), unknown query arguments, paging with total and
 * Link rel="next", the Retry-After polling hint on 202, and the TLS key files. */
#ifndef SRV_CONVENTIONS_H
#define SRV_CONVENTIONS_H

#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>
#include <microhttpd.h>

#include "core/err.h"
#include "server/srv.h"

/* Access-Control-Max-Age of a preflight, s: browsers cap it at 600 (Chromium) anyway. */
#define SRV_CORS_MAX_AGE_S 600
/* Strict-Transport-Security max-age with TLS on: one year (RFC 6797 §11.2's example). */
#define SRV_HSTS_MAX_AGE_S 31536000
/* The Retry-After hint of a 202, s: [1, SRV_POLL_HINT_MAX_S]. */
#define SRV_POLL_HINT_MAX_S 30
/* TLS versions: 1.2 and 1.3 only (GnuTLS priority string, via libmicrohttpd). */
#define SRV_TLS_PRIORITIES "NORMAL:-VERS-ALL:+VERS-TLS1.3:+VERS-TLS1.2"

/* OPTIONS (a CORS preflight or a plain OPTIONS): fills a 204 with Allow and returns 0;
 * 1 for any other method. */
int srv_conv_preflight(srv_ctx *ctx, srv_req *req, srv_resp *resp);
/* After route i matched, before its handler: unknown query arguments (400 naming them) and
 * an Accept the route cannot produce (406). 1 = go on. */
int srv_conv_check(srv_ctx *ctx, srv_req *req, size_t route, srv_resp *resp);
/* The headers every reply gets (security, CORS, ETag, Link, HSTS, WWW-Authenticate, the
 * no-store of authenticated API replies). */
void srv_conv_headers(srv_ctx *ctx, srv_req *req, const srv_resp *resp, struct MHD_Response *mr);

/* "csv" when ?format=csv or the Accept header asks for text/csv (and not JSON), "json" when
 * ?format=json or nothing asked; NULL + a 400 in resp for another format. */
const char *srv_conv_format(srv_req *req, srv_resp *resp);

/* ETag of a unit revision: "\"<revision>\"" into resp->etag. */
void srv_conv_etag(srv_resp *resp, int64_t revision);
/* GET: 1 when If-None-Match names this revision (then resp is a 304). */
int srv_conv_not_modified(srv_req *req, srv_resp *resp, int64_t revision);
/* PUT preconditions against the unit's current revision: 412 for an If-Match that does not
 * name it, 428 when --require-if-match and none was sent. 1 = go on. */
int srv_conv_if_match(srv_ctx *ctx, srv_req *req, srv_resp *resp, int64_t revision);
/* Serialises the If-Match check and the write of a PUT (one process owns the database). */
void srv_conv_put_lock(srv_ctx *ctx);
void srv_conv_put_unlock(srv_ctx *ctx);

/* Paging: limit (1..SRV_LIST_LIMIT_MAX, default SRV_LIST_LIMIT_DEF) and offset (>= 0) from
 * the query; 0 and a 400 naming the argument when malformed. */
int srv_conv_page_args(srv_req *req, srv_resp *resp, int64_t *limit, int64_t *offset);
/* Add total/limit/offset to list o, and Link rel="next" to resp when more rows follow (the
 * other query arguments of the request are kept). */
void srv_conv_page(
    srv_req *req, srv_resp *resp, cJSON *o, int64_t total, int64_t limit, int64_t offset);

/* Reply 200 with the list envelope {key: arr, total, limit, offset} (+ Link); arr is taken. */
void srv_conv_list(srv_req *req,
                   srv_resp *resp,
                   const char *key,
                   cJSON *arr,
                   int64_t total,
                   int64_t limit,
                   int64_t offset);

/* A store's paged list: rows [offset, offset + limit) into *out, all rows' count in *total. */
typedef core_code (*srv_list_fn)(
    srv_store *db, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err);

/* The whole GET of a paged collection without filters: ?limit/?offset read (400 when bad),
 * rows from fn, the envelope {key: [...], total, limit, offset} + Link (units, tokens). */
void srv_conv_list_all(srv_ctx *ctx, srv_req *req, srv_resp *resp, const char *key, srv_list_fn fn);

/* Retry-After for a 202: how long the queue ahead of a new job takes, roughly. */
int srv_conv_poll_hint(srv_ctx *ctx);

/* TLS: read the PEM files of cfg.tls_cert / cfg.tls_key (malloc'd). The key must not be
 * readable by others (mode & 0004): CORE_E_INVALID naming the file. */
core_code srv_conv_tls_load(const srv_ctx *ctx, char **cert, char **key, core_err *err);

#endif

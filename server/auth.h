/* server/auth.h — access control (issue 11): API tokens with roles, the per-request
 * principal, failure slow-down, the listen-address decision and the audit log. The SQL is in
 * server/db_auth.c; the HTTP conventions (CORS, ETag, paging, headers) in
 * server/conventions.h. */
#ifndef SRV_AUTH_H
#define SRV_AUTH_H

#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>
#include <sqlite3.h>

#include "core/err.h"
#include "server/srv.h"

/* Roles, ordered: each one may do everything of the ones below it. */
typedef enum srv_role {
    SRV_ROLE_NONE = 0,
    SRV_ROLE_VIEWER = 1,   /* every GET */
    SRV_ROLE_ENGINEER = 2, /* + create/replace units, upload measurements, start/cancel jobs */
    SRV_ROLE_ADMIN = 3     /* + delete units and measurements, audit log, tokens */
} srv_role;

/* Token secrets: 32 random bytes (256 bits, randombytes_buf) as 64 hex digits after the
 * prefix "hr_", so a leaked one is recognisable in logs and scanners. */
#define SRV_TOKEN_BYTES  32
#define SRV_TOKEN_PREFIX "hr_"
#define SRV_TOKEN_TEXT   (3 + 2 * SRV_TOKEN_BYTES + 1)
#define SRV_TOKEN_NAME   64 /* longest token name, bytes (names are [A-Za-z0-9._-]) */
/* Failure slow-down: after SRV_AUTH_FAIL_MAX wrong tokens from one address within
 * SRV_AUTH_FAIL_WINDOW_S seconds, that address gets 429 for the rest of the window — at
 * most 10 guesses a minute against a 2^256 space, and no global lock-out of other clients. */
#define SRV_AUTH_FAIL_MAX      10
#define SRV_AUTH_FAIL_WINDOW_S 60
#define SRV_AUTH_FAIL_SLOTS    256 /* addresses remembered at once (oldest replaced) */
/* last_used is written at most once per this many seconds per token, so reading clients do
 * not turn every GET into a database write. */
#define SRV_AUTH_TOUCH_S          60
#define SRV_AUTH_EXPIRES_DAYS_MAX 3650

typedef struct srv_auth srv_auth;

/* The process's auth state (failure table, the "tokens exist" latch). NULL on OOM. */
srv_auth *srv_auth_create(void);
void srv_auth_destroy(srv_auth *a); /* NULL is fine */

/* 1 once a token has been seen (access control is on for good). */
int srv_auth_active(const srv_auth *a);

/* "viewer" / "engineer" / "admin" <-> srv_role; SRV_ROLE_NONE for anything else. */
srv_role srv_role_parse(const char *s);
const char *srv_role_name(srv_role r);

/* 1 when host (an IPv4 literal or "localhost") is a loopback address (127.0.0.0/8). */
int srv_auth_is_loopback(const char *host);
/* The start-up decision: may the server listen on host? Always with tokens; without, only
 * on loopback or when allow_anonymous. On refusal msg gets the reason and how to create a
 * token. 1 = start. */
int srv_auth_listen_ok(
    const char *host, int have_tokens, int allow_anonymous, char *msg, size_t size);

/* ---- per request (called from server/http.c and server/routes.c) ------------------------ */

/* Before routing: who is asking. With no token in the database everyone is anonymous and
 * allowed (loopback or --allow-anonymous); else a path that needs a principal (/api/v1/...,
 * /metrics unless --metrics-open) must carry a valid Bearer token: 401 (+ the failure count),
 * or 429 while the address is slowed down. Returns 1 to go on, 0 when resp is filled. */
int srv_auth_request(srv_ctx *ctx, srv_req *req, srv_resp *resp);
/* After matching route i: 403 when the principal's role is below the route's. 1 = allowed. */
int srv_auth_allow(srv_ctx *ctx, srv_req *req, size_t route, srv_resp *resp);
/* The role a route needs (by its method and pattern). */
srv_role srv_auth_route_role(const char *method, const char *pattern);
/* After the response: one audit row for every write and every 401/403. */
void srv_auth_audit(srv_ctx *ctx, srv_req *req, int status);
/* Stamp created_by = the request's principal on row id of table ("units", "jobs",
 * "measurements"); nothing when anonymous. Failures go to the log (the row stays). */
void srv_auth_stamp(srv_ctx *ctx, srv_req *req, const char *table, int64_t id);

/* ---- tokens (server/db_auth.c) ----------------------------------------------------------- */

/* 1 when the tokens table has any row (revoked and expired ones count: revoking the last
 * token must not open the server). */
core_code srv_db_tokens_exist(sqlite3 *db, int *exist, core_err *err);
/* Create token name with role, expiring after expires_days (0 = never); secret gets the
 * text to hand out (SRV_TOKEN_TEXT bytes). CORE_E_INVALID for a bad name or role,
 * SRV_E_CONFLICT for a name in use. */
core_code srv_db_token_create(sqlite3 *db,
                              const char *name,
                              const char *role,
                              int64_t expires_days,
                              const char *created_by,
                              char secret[SRV_TOKEN_TEXT],
                              core_err *err);
/* [{name, role, created_at, created_by, expires_at, last_used, revoked_at}] by name, paged;
 * *total = all rows. Never the hash. */
core_code srv_db_token_list(
    sqlite3 *db, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err);
/* Revoke token name (SRV_E_NOT_FOUND when there is none or it is revoked already). */
core_code srv_db_token_revoke(sqlite3 *db, const char *name, core_err *err);
/* Look the secret up among all tokens (every stored hash compared in constant time).
 * *role = SRV_ROLE_NONE when it is unknown, expired or revoked; *why says which. */
core_code srv_db_token_check(sqlite3 *db,
                             const char *secret,
                             char name[SRV_TOKEN_NAME + 1],
                             srv_role *role,
                             const char **why,
                             core_err *err);

/* ---- audit ----------------------------------------------------------------------------- */

typedef struct srv_audit_row {
    const char *token, *role, *remote, *method, *path, *request_id; /* token/role may be NULL */
    int status;
} srv_audit_row;
core_code srv_db_audit_insert(sqlite3 *db, const srv_audit_row *row, core_err *err);
/* Rows with time >= since (NULL = all), oldest first, paged; *total = all such rows. */
core_code srv_db_audit_list(sqlite3 *db,
                            const char *since,
                            int64_t limit,
                            int64_t offset,
                            cJSON **out,
                            int64_t *total,
                            core_err *err);
/* COUNT(*) of jobs (unit 0 = any, status NULL = any) and measurements of a unit: the list
 * totals (server/conventions.h). */
core_code
srv_db_job_total(sqlite3 *db, int64_t unit_id, const char *status, int64_t *total, core_err *err);
/* Set created_by = name on row id of table ("units", "jobs", "measurements"). */
core_code srv_db_stamp(sqlite3 *db, const char *table, int64_t id, const char *name, core_err *err);
/* created_by of row id of table ("units", "jobs", "measurements"); *out "" when none. */
core_code srv_db_created_by(
    sqlite3 *db, const char *table, int64_t id, char *out, size_t size, core_err *err);

/* ---- command line ------------------------------------------------------------------------- */

/* hydrorotor token create --db DB --role ROLE --name NAME [--expires-days N]
 *            token list --db DB | token revoke NAME --db DB
 * argv[0] is "token". The new secret is the last stdout line. Exit 0, 1 (database), 2
 * (usage). */
int srv_cli_token(int argc, char **argv, const char *migrations_dir);

/* token's option table, for `hydrorotor --help` and `token --help` (server/cli_opt.h). */
extern const struct srv_cmd srv_cli_token_cmd;

#endif

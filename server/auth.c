/* server/auth.c — see auth.h: the per-request access decision, the failure slow-down, the
 * audit hook, the listen-address decision and `hydrorotor token`. */
#include "server/auth.h"
#include "server/cli_opt.h"

#include <arpa/inet.h>
#include <pthread.h>
#include <sodium.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "api/problem.h"
#include "server/conventions.h"
#include "server/log.h"
#include "server/store.h"

typedef struct fail_slot {
    char addr[64];
    int count;        /* wrong tokens in the window */
    double window_ms; /* start of the window (monotonic) */
    double last_ms;   /* for replacing the oldest slot */
} fail_slot;

struct srv_auth {
    _Atomic int on; /* latched once a token exists: tokens are never deleted */
    pthread_mutex_t mu;
    fail_slot slots[SRV_AUTH_FAIL_SLOTS];
    pthread_mutex_t put_mu; /* srv_conv_put_lock (server/conventions.h) */
};

srv_auth *srv_auth_create(void)
{
    srv_auth *a = calloc(1, sizeof *a);
    if (!a)
        return NULL;
    if (sodium_init() < 0 || pthread_mutex_init(&a->mu, NULL) != 0) {
        free(a);
        return NULL;
    }
    if (pthread_mutex_init(&a->put_mu, NULL) != 0) {
        pthread_mutex_destroy(&a->mu);
        free(a);
        return NULL;
    }
    return a;
}

void srv_auth_destroy(srv_auth *a)
{
    if (!a)
        return;
    pthread_mutex_destroy(&a->mu);
    pthread_mutex_destroy(&a->put_mu);
    free(a);
}

void srv_conv_put_lock(srv_ctx *ctx)
{
    if (ctx->auth)
        pthread_mutex_lock(&ctx->auth->put_mu);
}

void srv_conv_put_unlock(srv_ctx *ctx)
{
    if (ctx->auth)
        pthread_mutex_unlock(&ctx->auth->put_mu);
}

int srv_auth_active(const srv_auth *a)
{
    return a && atomic_load(&a->on);
}

srv_role srv_role_parse(const char *s)
{
    if (!s)
        return SRV_ROLE_NONE;
    if (strcmp(s, "viewer") == 0)
        return SRV_ROLE_VIEWER;
    if (strcmp(s, "engineer") == 0)
        return SRV_ROLE_ENGINEER;
    if (strcmp(s, "admin") == 0)
        return SRV_ROLE_ADMIN;
    return SRV_ROLE_NONE;
}

const char *srv_role_name(srv_role r)
{
    switch (r) {
    case SRV_ROLE_VIEWER:
        return "viewer";
    case SRV_ROLE_ENGINEER:
        return "engineer";
    case SRV_ROLE_ADMIN:
        return "admin";
    default:
        return NULL;
    }
}

/* ---- the listen decision ------------------------------------------------------------------ */

int srv_auth_is_loopback(const char *host)
{
    struct in_addr a;
    if (strcmp(host, "localhost") == 0)
        return 1;
    if (inet_pton(AF_INET, host, &a) != 1)
        return 0;
    return (ntohl(a.s_addr) >> 24) == 127;
}

int srv_auth_listen_ok(
    const char *host, int have_tokens, int allow_anonymous, char *msg, size_t size)
{
    if (have_tokens || srv_auth_is_loopback(host) || allow_anonymous) {
        if (size)
            msg[0] = '\0';
        return 1;
    }
    snprintf(msg, size,
             "refusing to serve %s without access control: there is no API token yet. Create "
             "one with `hydrorotor token create --db DB --role admin --name NAME`, listen on "
             "127.0.0.1, or pass --allow-anonymous to serve everyone without a token",
             host);
    return 0;
}

/* ---- which routes need what ----------------------------------------------------------------- */

srv_role srv_auth_route_role(const char *method, const char *pattern)
{
    if (strcmp(pattern, "/metrics") == 0)
        return SRV_ROLE_VIEWER;
    if (strncmp(pattern, "/api/v1/", 8) != 0)
        return SRV_ROLE_NONE;
    if (strncmp(pattern, "/api/v1/tokens", 14) == 0 || strcmp(pattern, "/api/v1/audit") == 0)
        return SRV_ROLE_ADMIN;
    if (strcmp(method, "GET") == 0 || strcmp(method, "HEAD") == 0)
        return SRV_ROLE_VIEWER;
    /* deleting data is for admins; cancelling a job (DELETE /jobs/{jid}) for engineers */
    if (strcmp(method, "DELETE") == 0 && (strcmp(pattern, "/api/v1/units/{id}") == 0 ||
                                          strcmp(pattern, "/api/v1/measurements/{mid}") == 0))
        return SRV_ROLE_ADMIN;
    return SRV_ROLE_ENGINEER;
}

/* Does this path need a principal at all (before routing: unknown /api/v1/ paths too, so a
 * 404 does not tell a stranger which ids exist)? */
static int needs_principal(const srv_ctx *ctx, const char *path)
{
    if (strcmp(path, "/metrics") == 0)
        return !ctx->cfg.metrics_open;
    return strncmp(path, "/api/v1/", 8) == 0 || strcmp(path, "/api/v1") == 0;
}

/* ---- the failure slow-down ------------------------------------------------------------------- */

/* Seconds this address must wait (0 = not slowed); with count_failure, one more failure. */
static int fail_wait(srv_auth *a, const char *addr, int count_failure)
{
    double now = srv_log_mono_ms(), window = SRV_AUTH_FAIL_WINDOW_S * 1000.0;
    fail_slot *s = NULL, *oldest = &a->slots[0];
    int wait = 0;
    pthread_mutex_lock(&a->mu);
    for (size_t i = 0; i < SRV_AUTH_FAIL_SLOTS; i++) {
        if (a->slots[i].addr[0] && strcmp(a->slots[i].addr, addr) == 0) {
            s = &a->slots[i];
            break;
        }
        if (a->slots[i].last_ms < oldest->last_ms || !a->slots[i].addr[0])
            oldest = &a->slots[i];
    }
    if (s && now - s->window_ms >= window) {
        s->count = 0; /* the window is over */
        s->window_ms = now;
    }
    if (!s && count_failure) {
        s = oldest;
        snprintf(s->addr, sizeof s->addr, "%s", addr);
        s->count = 0;
        s->window_ms = now;
    }
    if (s && count_failure) {
        s->count++;
        s->last_ms = now;
    }
    if (s && !count_failure && s->count >= SRV_AUTH_FAIL_MAX)
        wait = (int)((s->window_ms + window - now) / 1000.0) + 1;
    pthread_mutex_unlock(&a->mu);
    return wait;
}

static void problem_401(srv_req *req, srv_resp *resp, const char *detail)
{
    srv_resp_problem(resp, req, 401, SRV_E_UNAUTHORIZED, detail, NULL);
}

int srv_auth_request(srv_ctx *ctx, srv_req *req, srv_resp *resp)
{
    srv_auth *a = ctx->auth;
    const char *path = srv_req_path(req), *hdr, *why = NULL;
    char name[SRV_TOKEN_NAME + 1];
    srv_role role = SRV_ROLE_NONE;
    core_err err;
    srv_store *db;
    int wait;
    core_err_clear(&err);
    srv_req_set_principal(req, NULL, SRV_ROLE_NONE);
    if (!a || !needs_principal(ctx, path))
        return 1;
    if (!atomic_load(&a->on)) {
        int exist = 0;
        if (!(db = srv_ctx_db(ctx, &err)) || srv_store_tokens_exist(db, &exist, &err) != CORE_OK) {
            srv_resp_err(resp, req, &err);
            return 0;
        }
        if (!exist) {
            /* no token yet: the start-up decision allowed anonymous use (loopback or
             * --allow-anonymous), with every right, as before access control existed */
            srv_req_set_principal(req, NULL, SRV_ROLE_ADMIN);
            return 1;
        }
        atomic_store(&a->on, 1);
    }
    if ((wait = fail_wait(a, srv_req_remote(req), 0)) > 0) {
        char detail[128];
        snprintf(detail, sizeof detail, "too many wrong tokens from %s: try again in %d s",
                 srv_req_remote(req), wait);
        srv_resp_problem(resp, req, 429, SRV_E_RATE_LIMITED, detail, NULL);
        resp->retry_after = wait;
        return 0;
    }
    hdr = srv_req_header(req, "Authorization");
    if (!hdr) {
        problem_401(req, resp, "this server needs an API token: send Authorization: Bearer TOKEN");
        return 0;
    }
    if (strncasecmp(hdr, "Bearer ", 7) != 0) {
        problem_401(req, resp, "the Authorization header must be Bearer TOKEN");
        return 0;
    }
    hdr += 7;
    while (*hdr == ' ')
        hdr++;
    if (strlen(hdr) >= 256) {
        why = "unknown token";
    } else {
        if (!(db = srv_ctx_db(ctx, &err)) ||
            srv_store_token_check(db, hdr, name, &role, &why, &err) != CORE_OK) {
            srv_resp_err(resp, req, &err);
            return 0;
        }
    }
    if (role == SRV_ROLE_NONE) {
        char detail[128];
        fail_wait(a, srv_req_remote(req), 1);
        snprintf(detail, sizeof detail, "%s", why ? why : "unknown token");
        problem_401(req, resp, detail);
        if (strcmp(why ? why : "", "unknown token") != 0)
            srv_req_set_principal(req, name, SRV_ROLE_NONE); /* audited under its name */
        return 0;
    }
    srv_req_set_principal(req, name, role);
    return 1;
}

int srv_auth_allow(srv_ctx *ctx, srv_req *req, size_t route, srv_resp *resp)
{
    const char *pattern = srv_routes_pattern(route);
    srv_role need = srv_auth_route_role(srv_routes_method(route), pattern);
    char detail[160];
    if (need == SRV_ROLE_NONE || (strcmp(pattern, "/metrics") == 0 && ctx->cfg.metrics_open))
        return 1;
    if (srv_req_role(req) >= (int)need)
        return 1;
    snprintf(detail, sizeof detail, "%s %s needs the %s role; token %s is %s",
             srv_routes_method(route), pattern, srv_role_name(need),
             srv_req_principal(req) ? srv_req_principal(req) : "-",
             srv_role_name((srv_role)srv_req_role(req)) ? srv_role_name((srv_role)srv_req_role(req))
                                                        : "nothing");
    srv_resp_problem(resp, req, 403, SRV_E_FORBIDDEN, detail, NULL);
    return 0;
}

/* ---- audit and created_by -----------------------------------------------------------------------
 */

void srv_auth_audit(srv_ctx *ctx, srv_req *req, int status)
{
    const char *m = srv_req_method(req);
    int write = strcmp(m, "GET") != 0 && strcmp(m, "HEAD") != 0 && strcmp(m, "OPTIONS") != 0;
    srv_audit_row row;
    core_err err;
    srv_store *db;
    if (!status || (!write && status != 401 && status != 403))
        return;
    core_err_clear(&err);
    row.token = srv_req_principal(req);
    row.role = srv_role_name((srv_role)srv_req_role(req));
    if (!row.token)
        row.role = NULL; /* anonymous: the role is "everything", not a token's */
    row.remote = srv_req_remote(req);
    row.method = m;
    row.path = srv_req_path(req);
    row.status = status;
    row.request_id = srv_req_id(req);
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_audit_insert(db, &row, &err) != CORE_OK)
        srv_log_msg("error", "audit row for %s %s (%s) not written: %s", m, row.path,
                    row.request_id, err.detail);
}

void srv_auth_stamp(srv_ctx *ctx, srv_req *req, const char *table, int64_t id)
{
    const char *who = srv_req_principal(req);
    core_err err;
    srv_store *db;
    if (!who || id <= 0)
        return;
    core_err_clear(&err);
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_stamp(db, table, id, who, &err) != CORE_OK)
        srv_log_msg("warn", "created_by of %s %lld not recorded: %s", table, (long long)id,
                    err.detail);
}

/* ---- hydrorotor token
 * ----------------------------------------------------------------------------- */

/* token's options (server/cli_opt.h): a new option is a row here and a case below. */
enum { TOKEN_DB = 1, TOKEN_ROLE, TOKEN_NAME, TOKEN_EXPIRES, TOKEN_MIGRATIONS };
static const srv_opt token_opts[] = {
    {TOKEN_DB, "--db", "PATH", "the SQLite database the server uses (required)"},
    {TOKEN_ROLE, "--role", "ROLE",
     "create: viewer (every GET), engineer (also writes and "
     "analyses) or admin (also deletes, audit, tokens)"},
    {TOKEN_NAME, "--name", "NAME",
     "create: the token's name, unique (recorded as created_by "
     "and in the audit log)"},
    {TOKEN_EXPIRES, "--expires-days", "N", "create: expire after N days, 1..3650 (default never)"},
    {TOKEN_MIGRATIONS, "--migrations", "DIR",
     "SQL migrations (default: migrations/ beside the binary)"},
    {0, NULL, NULL, NULL},
};
const srv_cmd srv_cli_token_cmd = {
    "token",
    "create|list|revoke [NAME]",
    "Create, list or revoke the API tokens (access control, README \"Access control and TLS\").",
    "create prints the new secret once, as the last line of stdout; only its hash is stored. "
    "list shows name, role, created, last used, expiry and revocation, never a secret. Once any "
    "token exists every /api/v1 request needs one (Authorization: Bearer ...).",
    token_opts,
    "hydrorotor token create --db var/hydrorotor.db --role admin --name ops\n"
    "hydrorotor token list --db var/hydrorotor.db\n"
    "hydrorotor token revoke ops --db var/hydrorotor.db",
    "0 done; 1 database error; 2 bad command line or a name already taken",
};

static int token_usage(const char *msg)
{
    return srv_cmd_usage_error(&srv_cli_token_cmd, msg);
}

int srv_cli_token(int argc, char **argv, const char *migrations_dir)
{
    const char *sub = NULL, *dbp = NULL, *role = NULL, *name = NULL;
    const char *mig = migrations_dir;
    long long days = 0;
    srv_store *db = NULL;
    core_err err;
    int status = 1;
    for (int i = 1;;) {
        const char *v;
        char msg[160];
        int id = srv_opt_next(&srv_cli_token_cmd, argc, argv, &i, &v, msg, sizeof msg);
        if (id == SRV_OPT_END)
            break;
        switch (id) {
        case SRV_OPT_HELP:
            srv_cmd_help(&srv_cli_token_cmd, stdout);
            return 0;
        case SRV_OPT_ERROR:
            return token_usage(msg);
        case SRV_OPT_POSITIONAL:
            if (!sub)
                sub = v;
            else if (strcmp(sub, "revoke") == 0 && !name)
                name = v;
            else
                return token_usage("too many arguments");
            break;
        case TOKEN_DB:
            dbp = v;
            break;
        case TOKEN_ROLE:
            role = v;
            break;
        case TOKEN_NAME:
            name = v;
            break;
        case TOKEN_MIGRATIONS:
            mig = v;
            break;
        case TOKEN_EXPIRES: {
            char *end;
            days = strtoll(v, &end, 10);
            if (*end || days < 1 || days > SRV_AUTH_EXPIRES_DAYS_MAX)
                return token_usage("--expires-days wants an integer in [1, 3650]");
            break;
        }
        default:
            return token_usage("unhandled option");
        }
    }
    if (!sub)
        sub = "";
    if (!dbp)
        return token_usage("--db PATH is required");
    if (strcmp(sub, "create") == 0 && (!role || !name))
        return token_usage("token create needs --role and --name");
    if (strcmp(sub, "revoke") == 0 && !name)
        return token_usage("token revoke needs the token's NAME");
    if (strcmp(sub, "create") != 0 && strcmp(sub, "list") != 0 && strcmp(sub, "revoke") != 0)
        return token_usage("token wants create, list or revoke");
    if (sodium_init() < 0) {
        fprintf(stderr, "hydrorotor: libsodium cannot start\n");
        return 1;
    }
    core_err_clear(&err);
    if (!(db = srv_store_open(dbp, NULL, &err)) ||
        srv_store_migrate(db, mig, NULL, &err) != CORE_OK) {
        fprintf(stderr, "hydrorotor: database %s: %s\n", dbp, err.detail);
        goto out;
    }
    if (strcmp(sub, "create") == 0) {
        char secret[SRV_TOKEN_TEXT];
        if (srv_store_token_create(db, name, role, days, NULL, secret, &err) != CORE_OK) {
            fprintf(stderr, "hydrorotor: %s\n", err.detail);
            status = err.code == SRV_E_DB ? 1 : 2;
            goto out;
        }
        if (days)
            printf("created %s token %s, expiring in %lld day(s)\n", role, name, days);
        else
            printf("created %s token %s (no expiry)\n", role, name);
        printf("it is shown only now; keep it secret:\n%s\n", secret);
        sodium_memzero(secret, sizeof secret);
        status = 0;
    } else if (strcmp(sub, "list") == 0) {
        cJSON *arr = NULL, *t;
        int64_t total = 0;
        if (srv_store_token_list(db, SRV_LIST_LIMIT_MAX, 0, &arr, &total, &err) != CORE_OK) {
            fprintf(stderr, "hydrorotor: %s\n", err.detail);
            goto out;
        }
        printf("%-24s %-9s %-24s %-24s %-20s %s\n", "NAME", "ROLE", "CREATED", "LAST USED",
               "EXPIRES", "REVOKED");
        cJSON_ArrayForEach(t, arr)
        {
            const char *k[] = {"name",      "role",       "created_at",
                               "last_used", "expires_at", "revoked_at"};
            const char *v[6];
            for (int i = 0; i < 6; i++) {
                const cJSON *x = cJSON_GetObjectItemCaseSensitive(t, k[i]);
                v[i] = cJSON_IsString(x) ? x->valuestring : "-";
            }
            printf("%-24s %-9s %-24s %-24s %-20s %s\n", v[0], v[1], v[2], v[3], v[4], v[5]);
        }
        cJSON_Delete(arr);
        status = 0;
    } else {
        if (srv_store_token_revoke(db, name, &err) != CORE_OK) {
            fprintf(stderr, "hydrorotor: %s\n", err.detail);
            status = err.code == SRV_E_NOT_FOUND ? 2 : 1;
            goto out;
        }
        printf("revoked token %s\n", name);
        status = 0;
    }
out:
    srv_store_close(db);
    return status;
}

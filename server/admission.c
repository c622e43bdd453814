/* server/admission.c — per-client caps and the in-flight body budget (see admission.h).
 * Small tables behind one mutex: a service has few distinct clients at a time, and each
 * operation is a scan of at most (clients + jobs held) entries, microseconds. */
#include "server/admission.h"
#include "server/auth.h"

#include <arpa/inet.h>
#include <errno.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "api/problem.h"
#include "server/store.h"

typedef struct conn_count {
    char key[SRV_CLIENT_KEY];
    size_t n;
} conn_count;

typedef struct job_slot {
    char key[SRV_CLIENT_KEY];
    int64_t job_id; /* 0 while admitted but not yet stored */
} job_slot;

struct srv_adm {
    pthread_mutex_t mu;
    size_t conns_cap, jobs_cap, body_budget;
    conn_count *conns;
    size_t n_conns, conns_alloc;
    job_slot *jobs;
    size_t n_jobs, jobs_alloc;
    size_t body_used;
};

srv_adm *
srv_adm_create(size_t conns_per_client, size_t jobs_per_client, size_t body_budget, core_err *err)
{
    srv_adm *a = calloc(1, sizeof *a);
    if (!a || pthread_mutex_init(&a->mu, NULL) != 0) {
        free(a);
        core_err_set(err, CORE_E_NOMEM, "srv_adm_create", "out of memory");
        return NULL;
    }
    a->conns_cap = conns_per_client;
    a->jobs_cap = jobs_per_client;
    a->body_budget = body_budget;
    return a;
}

void srv_adm_destroy(srv_adm *a)
{
    if (!a)
        return;
    pthread_mutex_destroy(&a->mu);
    free(a->conns);
    free(a->jobs);
    free(a);
}

/* ---- client keys ----------------------------------------------------------------------- */

void srv_client_key_addr(const struct sockaddr *addr, char *key, size_t size)
{
    snprintf(key, size, "unknown");
    if (!addr)
        return;
    if (addr->sa_family == AF_INET)
        inet_ntop(AF_INET, &((const struct sockaddr_in *)(const void *)addr)->sin_addr, key,
                  (socklen_t)size);
    else if (addr->sa_family == AF_INET6)
        inet_ntop(AF_INET6, &((const struct sockaddr_in6 *)(const void *)addr)->sin6_addr, key,
                  (socklen_t)size);
}

void srv_client_key(struct MHD_Connection *conn, char *key, size_t size)
{
    const union MHD_ConnectionInfo *ci =
        conn ? MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CLIENT_ADDRESS) : NULL;
    srv_client_key_addr(ci ? ci->client_addr : NULL, key, size);
}

/* ---- connections ----------------------------------------------------------------------- */

/* The counter of key (created with n = 0 when create is set); NULL when absent or on OOM.
 * Caller holds the lock. */
static conn_count *conn_find(srv_adm *a, const char *key, int create)
{
    for (size_t i = 0; i < a->n_conns; i++)
        if (strcmp(a->conns[i].key, key) == 0)
            return &a->conns[i];
    if (!create)
        return NULL;
    if (a->n_conns == a->conns_alloc) {
        size_t na = a->conns_alloc ? a->conns_alloc * 2 : 16;
        conn_count *nc = realloc(a->conns, na * sizeof *nc);
        if (!nc)
            return NULL;
        a->conns = nc;
        a->conns_alloc = na;
    }
    conn_count *c = &a->conns[a->n_conns++];
    snprintf(c->key, sizeof c->key, "%s", key);
    c->n = 0;
    return c;
}

static size_t conn_n(srv_adm *a, const char *key)
{
    pthread_mutex_lock(&a->mu);
    conn_count *c = conn_find(a, key, 0);
    size_t n = c ? c->n : 0;
    pthread_mutex_unlock(&a->mu);
    return n;
}

int srv_adm_conn_accept(srv_adm *a, const struct sockaddr *addr)
{
    char key[SRV_CLIENT_KEY];
    if (!a || !a->conns_cap)
        return 1;
    srv_client_key_addr(addr, key, sizeof key);
    return conn_n(a, key) < 2 * a->conns_cap;
}

void srv_adm_conn_open(srv_adm *a, const char *key)
{
    if (!a)
        return;
    pthread_mutex_lock(&a->mu);
    conn_count *c = conn_find(a, key, 1);
    if (c)
        c->n++;
    pthread_mutex_unlock(&a->mu);
}

void srv_adm_conn_close(srv_adm *a, const char *key)
{
    if (!a)
        return;
    pthread_mutex_lock(&a->mu);
    conn_count *c = conn_find(a, key, 0);
    if (c && c->n > 0 && --c->n == 0)
        *c = a->conns[--a->n_conns]; /* forget idle clients: the table stays small */
    pthread_mutex_unlock(&a->mu);
}

int srv_adm_conn_over(srv_adm *a, const char *key)
{
    return a && a->conns_cap && conn_n(a, key) > a->conns_cap;
}

/* ---- jobs ------------------------------------------------------------------------------ */

int srv_adm_job_admit(srv_adm *a, const char *key)
{
    int ok = 1;
    if (!a)
        return 1;
    pthread_mutex_lock(&a->mu);
    size_t held = 0;
    for (size_t i = 0; i < a->n_jobs; i++)
        held += strcmp(a->jobs[i].key, key) == 0;
    if (a->jobs_cap && held >= a->jobs_cap)
        ok = 0;
    else if (a->n_jobs == a->jobs_alloc) {
        size_t na = a->jobs_alloc ? a->jobs_alloc * 2 : 64;
        job_slot *nj = realloc(a->jobs, na * sizeof *nj);
        if (nj) {
            a->jobs = nj;
            a->jobs_alloc = na;
        }
    }
    if (ok && a->n_jobs < a->jobs_alloc) {
        job_slot *s = &a->jobs[a->n_jobs++];
        snprintf(s->key, sizeof s->key, "%s", key);
        s->job_id = 0;
    }
    /* out of memory for the table: admit without counting rather than refuse the job */
    pthread_mutex_unlock(&a->mu);
    return ok;
}

/* Remove the first slot of key holding job_id (0 = a pending one), or any key when key is
 * NULL; with bind_to set, bind it instead. Caller holds the lock. */
static void slot_update(srv_adm *a, const char *key, int64_t job_id, int64_t bind_to)
{
    for (size_t i = 0; i < a->n_jobs; i++) {
        job_slot *s = &a->jobs[i];
        if (s->job_id != job_id || (key && strcmp(s->key, key) != 0))
            continue;
        if (bind_to)
            s->job_id = bind_to;
        else
            *s = a->jobs[--a->n_jobs];
        return;
    }
}

void srv_adm_job_bind(srv_adm *a, const char *key, int64_t job_id)
{
    if (!a)
        return;
    pthread_mutex_lock(&a->mu);
    slot_update(a, key, 0, job_id);
    pthread_mutex_unlock(&a->mu);
}

void srv_adm_job_unadmit(srv_adm *a, const char *key)
{
    if (!a)
        return;
    pthread_mutex_lock(&a->mu);
    slot_update(a, key, 0, 0);
    pthread_mutex_unlock(&a->mu);
}

void srv_adm_job_done(srv_adm *a, int64_t job_id)
{
    if (!a || job_id <= 0)
        return;
    pthread_mutex_lock(&a->mu);
    slot_update(a, NULL, job_id, 0);
    pthread_mutex_unlock(&a->mu);
}

/* ---- bodies ---------------------------------------------------------------------------- */

int srv_adm_body_take(srv_adm *a, size_t n)
{
    int ok = 1;
    if (!a || !a->body_budget || n == 0)
        return 1;
    pthread_mutex_lock(&a->mu);
    if (n > a->body_budget - a->body_used)
        ok = 0;
    else
        a->body_used += n;
    pthread_mutex_unlock(&a->mu);
    return ok;
}

void srv_adm_body_give(srv_adm *a, size_t n)
{
    if (!a || !a->body_budget || n == 0)
        return;
    pthread_mutex_lock(&a->mu);
    a->body_used = n < a->body_used ? a->body_used - n : 0;
    pthread_mutex_unlock(&a->mu);
}

/* ---- spooled bodies ------------------------------------------------------------------- */

int srv_spool_write(srv_spool *s, const char *db_path, const char *data, size_t n)
{
    if (s->fd < 0) {
        char path[SRV_PATH_MAX + 32];
        const char *slash = strrchr(db_path, '/');
        if (slash)
            snprintf(path, sizeof path, "%.*s/.upload-XXXXXX", (int)(slash - db_path), db_path);
        else
            snprintf(path, sizeof path, ".upload-XXXXXX");
        if ((s->fd = mkstemp(path)) < 0)
            return -1;
        unlink(path); /* the open descriptor keeps it until close */
        s->len = 0;
    }
    while (n > 0) {
        ssize_t w = write(s->fd, data, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        data += w;
        n -= (size_t)w;
        s->len += (size_t)w;
    }
    return 0;
}

const char *srv_spool_map(srv_spool *s)
{
    if (s->map)
        return s->map;
    if (s->fd < 0 || srv_spool_write(s, "", "", 1) != 0) /* the NUL; the fd exists */
        return NULL;
    void *m = mmap(NULL, s->len, PROT_READ, MAP_PRIVATE, s->fd, 0);
    s->len--; /* the body, without its NUL */
    s->map = m == MAP_FAILED ? NULL : m;
    return s->map;
}

void srv_spool_close(srv_spool *s)
{
    if (s->map)
        munmap(s->map, s->len + 1);
    if (s->fd >= 0)
        close(s->fd);
    s->map = NULL;
    s->fd = -1;
    s->len = 0;
}

/* ---- hooks of server/http.c ------------------------------------------------------------ */

/* Unit id of POST /api/v1/units/{id}/measurements or /analyses, else 0. */
static int64_t upload_unit(const char *method, const char *path)
{
    static const char prefix[] = "/api/v1/units/";
    char id[24];
    size_t n = 0;
    if (strcmp(method, "POST") != 0 || strncmp(path, prefix, sizeof prefix - 1) != 0)
        return 0;
    path += sizeof prefix - 1;
    while (path[n] >= '0' && path[n] <= '9' && n + 1 < sizeof id)
        n++;
    if (!n || (strcmp(path + n, "/measurements") != 0 && strcmp(path + n, "/analyses") != 0))
        return 0;
    memcpy(id, path, n);
    id[n] = '\0';
    return srv_parse_id(id);
}

static enum MHD_Result add_len(void *cls, enum MHD_ValueKind kind, const char *k, const char *v)
{
    size_t *sum = cls;
    (void)kind;
    *sum += strlen(k) + (v ? strlen(v) : 0) + 4; /* ": " and CRLF, or "=" and "&" */
    return MHD_YES;
}

int srv_adm_precheck(srv_ctx *ctx,
                     srv_req *req,
                     struct MHD_Connection *conn,
                     const char *cl,
                     size_t *taken,
                     srv_resp *resp)
{
    const char *client = srv_req_client(req);
    size_t uri = strlen(srv_req_path(req)), head = 0;
    *taken = 0;
    MHD_get_connection_values(conn, MHD_GET_ARGUMENT_KIND, add_len, &uri);
    MHD_get_connection_values(conn, MHD_HEADER_KIND, add_len, &head);
    if (uri > SRV_URI_MAX || head > SRV_HEADERS_MAX) {
        char detail[128];
        snprintf(detail, sizeof detail, "the request %s is longer than %d bytes",
                 uri > SRV_URI_MAX ? "target (path and query)" : "header",
                 uri > SRV_URI_MAX ? SRV_URI_MAX : SRV_HEADERS_MAX);
        srv_resp_problem(resp, req, uri > SRV_URI_MAX ? 414 : 431, API_E_TOO_LARGE, detail, NULL);
        return 1;
    }
    if (srv_adm_conn_over(ctx->adm, client)) {
        char detail[160];
        snprintf(detail, sizeof detail,
                 "client %.60s holds more than %zu open connections; close some and retry", client,
                 ctx->cfg.conns_per_client);
        srv_resp_problem(resp, req, 429, SRV_E_QUEUE_FULL, detail, NULL);
        resp->retry_after = SRV_RETRY_AFTER_S;
        return 1;
    }
    char *end = NULL;
    unsigned long long n = cl ? strtoull(cl, &end, 10) : 0;
    if (!cl || end == cl || n == 0)
        return 0;
    int64_t unit = upload_unit(srv_req_method(req), srv_req_path(req));
    if (unit) {
        /* a role too low hears 403 from the dispatcher, never whether the unit exists */
        const char *pat = strstr(srv_req_path(req), "/analyses")
                              ? "/api/v1/units/{id}/analyses"
                              : "/api/v1/units/{id}/measurements";
        srv_role need = srv_auth_route_role("POST", pat);
        if (need != SRV_ROLE_NONE && srv_req_role(req) < (int)need)
            unit = 0;
    }
    if (unit) {
        core_err err;
        core_err_clear(&err);
        srv_store *db = srv_ctx_db(ctx, &err);
        if (!db || srv_store_unit_exists(db, unit, &err) != CORE_OK) {
            srv_resp_err(resp, req, &err);
            return 1;
        }
    }
    if (!srv_adm_body_take(ctx->adm, (size_t)n)) {
        srv_resp_problem(resp, req, 503, SRV_E_QUEUE_FULL,
                         "too many request bodies are being read; try again", NULL);
        return 1;
    }
    *taken = (size_t)n;
    return 0;
}

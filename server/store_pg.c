/* server/store_pg.c — the PostgreSQL engine of server/store.h over libpq (PostgreSQL's own
 * client library): the connection, the statement helper, migrations under an advisory lock,
 * units, jobs and the shared queue. Tokens, audit and measurements: server/store_pg_auth.c.
 *
 * Every statement goes through srv_pg_q: PQexecParams with each parameter's type given, so
 * no SQL is ever pasted from data (STYLE D1). A write of several statements is one
 * transaction. The queue is the jobs table itself: a claim takes the oldest queued job (or
 * one whose lease ran out) with SELECT ... FOR UPDATE SKIP LOCKED, so claimers on any number
 * of machines never wait for each other or take the same row; claimed_by / lease_until say
 * who runs it until when, and every final write checks claimed_by so a worker that lost its
 * lease cannot overwrite the result of the worker that took the job over. */
#include <dirent.h>
#include <errno.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "server/log.h"
#include "server/store_int.h"

#define PG_MAX_PARAMS   16
#define PG_MIGRATE_LOCK 0x6879726fL /* pg_advisory_lock key of the migrations ("hyro") */

/* ---- connection and statements ------------------------------------------------------------ */

/* A failure that means "the server is not there" (connection lost, shutting down, cannot
 * connect): SQLSTATE class 08, 57P01..57P03, or a connection libpq marks bad. */
static int server_down(const srv_store *s, const char *state)
{
    if (PQstatus(s->pg) == CONNECTION_BAD)
        return 1;
    return state && (strncmp(state, "08", 2) == 0 || strncmp(state, "57P", 3) == 0);
}

static core_code fail(srv_store *s, const PGresult *r, core_err *err, const char *what)
{
    const char *state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : NULL;
    const char *msg = r ? PQresultErrorMessage(r) : PQerrorMessage(s->pg);
    char text[200];
    /* the message ends in a newline and is overwritten by the next call: copy it now */
    snprintf(text, sizeof text, "%s", msg && msg[0] ? msg : "no answer");
    text[strcspn(text, "\n")] = '\0';
    if (server_down(s, state))
        return core_err_set(err, SRV_E_DB, SRV_STORE_DOWN, "%s: %s", what, text);
    return core_err_set(err, SRV_E_DB, what, "%s", text);
}

/* The server's notices ("relation exists, skipping") are not ours to print. */
static void no_notice(void *arg, const char *msg)
{
    (void)arg;
    (void)msg;
}

PGconn *srv_pg_connect(const char *url, core_err *err)
{
    /* a bare "postgresql://" leaves everything to libpq's PG* environment variables */
    const char *keys[] = {"dbname", "connect_timeout", "application_name", NULL};
    const char *vals[] = {url, SRV_PG_CONNECT_S, "hydrorotor", NULL};
    /* expand_dbname: the URL's own settings (including connect_timeout) win over ours */
    PGconn *c = PQconnectdbParams(keys, vals, 1);
    if (!c) {
        core_err_set(err, CORE_E_NOMEM, "srv_pg_connect", "out of memory");
        return NULL;
    }
    if (PQstatus(c) != CONNECTION_OK) {
        char text[200];
        snprintf(text, sizeof text, "%s", PQerrorMessage(c));
        text[strcspn(text, "\n")] = '\0';
        core_err_set(err, SRV_E_DB, SRV_STORE_DOWN, "cannot connect: %s", text);
        PQfinish(c);
        return NULL;
    }
    PQsetNoticeProcessor(c, no_notice, NULL);
    return c;
}

/* A lost connection is made again before the next statement (the server restarted). */
static core_code ensure_conn(srv_store *s, core_err *err)
{
    if (PQstatus(s->pg) == CONNECTION_OK)
        return CORE_OK;
    PQreset(s->pg);
    s->n_prep = 0; /* a new session: nothing is prepared there, commits wait for flushes */
    s->async_commit = 0;
    if (PQstatus(s->pg) != CONNECTION_OK)
        return fail(s, NULL, err, "reconnect");
    PQsetNoticeProcessor(s->pg, no_notice, NULL);
    if (s->listening) {
        PGresult *r = PQexec(s->pg, "LISTEN " SRV_PG_NOTIFY);
        PQclear(r);
    }
    return CORE_OK;
}

/* The name of sql prepared on s's connection (PQprepare once, types from the first call), or
 * NULL when it cannot be (the cache is full, or the prepare failed: then it runs unprepared). */
static const char *prepared(srv_store *s, const char *sql, int n, const Oid *types)
{
    int i = 0;
    while (i < s->n_prep && s->prep[i] != sql)
        i++;
    snprintf(s->prep_name, sizeof s->prep_name, "hr%d", i);
    if (i < s->n_prep)
        return s->prep_name;
    if (i == SRV_PG_PREP_MAX)
        return NULL;
    PGresult *r = PQprepare(s->pg, s->prep_name, sql, n, types);
    int ok = r && PQresultStatus(r) == PGRES_COMMAND_OK;
    PQclear(r);
    if (!ok)
        return NULL;
    s->prep[s->n_prep++] = sql;
    return s->prep_name;
}

/* srv_pg_q, srv_pg_qbin and srv_pg_qprep: the result's fields as text (binary 0) or binary
 * (1); prep: a prepared statement. */
static core_code query(srv_store *s,
                       PGresult **res,
                       core_err *err,
                       int binary,
                       int prep,
                       const char *sql,
                       const char *fmt,
                       va_list ap)
{
    const char *vals[PG_MAX_PARAMS];
    int lens[PG_MAX_PARAMS], fmts[PG_MAX_PARAMS];
    Oid types[PG_MAX_PARAMS];
    char num[PG_MAX_PARAMS][32];
    int n = (int)strlen(fmt);
    if (res)
        *res = NULL;
    if (n > PG_MAX_PARAMS)
        return core_err_set(err, CORE_E_INTERNAL, "srv_pg_q", "too many parameters");
    core_code rc = ensure_conn(s, err);
    if (rc != CORE_OK)
        return rc;
    for (int i = 0; i < n; i++) {
        lens[i] = 0;
        fmts[i] = 0;
        switch (fmt[i]) {
        case 'i':
            types[i] = 20; /* int8 */
            snprintf(num[i], sizeof num[i], "%lld", (long long)va_arg(ap, int64_t));
            vals[i] = num[i];
            break;
        case 'd':
            types[i] = 701; /* float8: 17 digits read back to the same double */
            snprintf(num[i], sizeof num[i], "%.17g", va_arg(ap, double));
            vals[i] = num[i];
            break;
        case 'b':
            types[i] = 17; /* bytea, sent as binary */
            vals[i] = va_arg(ap, const char *);
            lens[i] = (int)va_arg(ap, size_t);
            fmts[i] = 1;
            break;
        default:
            types[i] = 25; /* text */
            vals[i] = va_arg(ap, const char *);
            break;
        }
    }
    const char *name = prep ? prepared(s, sql, n, types) : NULL;
    PGresult *r = name ? PQexecPrepared(s->pg, name, n, vals, lens, fmts, binary)
                       : PQexecParams(s->pg, sql, n, types, vals, lens, fmts, binary);
    ExecStatusType st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
    if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
        rc = fail(s, r, err, "postgresql");
        PQclear(r);
        return rc;
    }
    if (res)
        *res = r;
    else
        PQclear(r);
    return CORE_OK;
}

core_code
srv_pg_q(srv_store *s, PGresult **res, core_err *err, const char *sql, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    core_code rc = query(s, res, err, 0, 0, sql, fmt, ap);
    va_end(ap);
    return rc;
}

core_code
srv_pg_qbin(srv_store *s, PGresult **res, core_err *err, const char *sql, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    core_code rc = query(s, res, err, 1, 0, sql, fmt, ap);
    va_end(ap);
    return rc;
}

core_code
srv_pg_qprep(srv_store *s, PGresult **res, core_err *err, const char *sql, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    core_code rc = query(s, res, err, 0, 1, sql, fmt, ap);
    va_end(ap);
    return rc;
}

int64_t srv_pg_int(const PGresult *r, int row, int col)
{
    return strtoll(PQgetvalue(r, row, col), NULL, 10);
}

double srv_pg_dbl(const PGresult *r, int row, int col)
{
    return strtod(PQgetvalue(r, row, col), NULL);
}

void srv_pg_copy(const PGresult *r, int row, int col, char *dst, size_t size)
{
    snprintf(dst, size, "%s", PQgetisnull(r, row, col) ? "" : PQgetvalue(r, row, col));
}

char *srv_pg_dup(const PGresult *r, int row, int col)
{
    return PQgetisnull(r, row, col) ? NULL : strdup(PQgetvalue(r, row, col));
}

unsigned char *srv_pg_bytea(const PGresult *r, int row, int col, size_t *len)
{
    size_t n = 0;
    unsigned char *raw, *out;
    if (PQgetisnull(r, row, col))
        return NULL;
    raw = PQunescapeBytea((const unsigned char *)PQgetvalue(r, row, col), &n);
    if (!raw || !(out = malloc(n + 1))) {
        PQfreemem(raw);
        return NULL;
    }
    memcpy(out, raw, n);
    out[n] = '\0';
    PQfreemem(raw);
    if (len)
        *len = n;
    return out;
}

int srv_pg_changes(const PGresult *r)
{
    return atoi(PQcmdTuples((PGresult *)r));
}

core_code srv_pg_begin(srv_store *s, core_err *err)
{
    return srv_pg_q(s, NULL, err, "BEGIN", "");
}

core_code srv_pg_commit(srv_store *s, core_err *err)
{
    return srv_pg_q(s, NULL, err, "COMMIT", "");
}

void srv_pg_rollback(srv_store *s)
{
    if (PQstatus(s->pg) == CONNECTION_OK && PQtransactionStatus(s->pg) != PQTRANS_IDLE)
        PQclear(PQexec(s->pg, "ROLLBACK"));
}

/* After srv_pg_q of a query giving at most one row: *found = 1 when it gave one (else *r is
 * cleared). */
static core_code found_row(core_code rc, PGresult **r, int *found)
{
    *found = rc == CORE_OK && PQntuples(*r) > 0;
    if (rc == CORE_OK && !*found) {
        PQclear(*r);
        *r = NULL;
    }
    return rc;
}
#define one_row(s, r, found, err, ...)                                                             \
    found_row(srv_pg_q((s), (r), (err), __VA_ARGS__), (r), (found))

/* All rows' first column as int64 into a new array (NULL when none). */
static core_code collect_ids(const PGresult *r, int64_t **ids, size_t *n, core_err *err)
{
    int rows = PQntuples(r);
    *ids = NULL;
    *n = 0;
    if (rows == 0)
        return CORE_OK;
    if (!(*ids = malloc((size_t)rows * sizeof **ids)))
        return core_err_set(err, CORE_E_NOMEM, "srv_pg", "out of memory");
    for (int i = 0; i < rows; i++)
        (*ids)[i] = srv_pg_int(r, i, 0);
    *n = (size_t)rows;
    return CORE_OK;
}

core_code srv_pg_ping(srv_store *s, core_err *err)
{
    return srv_pg_q(s, NULL, err, "SELECT 1", "");
}

core_code srv_pg_health(srv_store *s, char *reason, size_t size)
{
    core_err err;
    core_err_clear(&err);
    if (srv_pg_ping(s, &err) == CORE_OK)
        return CORE_OK;
    snprintf(reason, size, "%s",
             strcmp(err.where, SRV_STORE_DOWN) == 0 ? SRV_STORE_DOWN : err.detail);
    return SRV_E_DB;
}

/* ---- migrations ----------------------------------------------------------------------------- */

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* One migration file: a whole script of several statements, so PQexec (no parameters: the
 * file is ours, not data), then its number recorded, in one transaction. */
static core_code apply_one(srv_store *s, const char *path, int num, core_err *err)
{
    char *sql = srv_migration_read(path, err);
    core_code rc;
    if (!sql)
        return SRV_E_IO;
    if ((rc = srv_pg_begin(s, err)) == CORE_OK) {
        PGresult *r = PQexec(s->pg, sql);
        if (PQresultStatus(r) != PGRES_COMMAND_OK && PQresultStatus(r) != PGRES_TUPLES_OK)
            rc = fail(s, r, err, "migration");
        PQclear(r);
    }
    if (rc == CORE_OK)
        rc = srv_pg_q(s, NULL, err, "INSERT INTO schema_migrations (version) VALUES ($1)", "i",
                      (int64_t)num);
    if (rc == CORE_OK)
        rc = srv_pg_commit(s, err);
    if (rc != CORE_OK)
        srv_pg_rollback(s);
    free(sql);
    return rc;
}

core_code srv_pg_migrate(srv_store *s, const char *dir, int *applied, core_err *err)
{
    char pgdir[4096];
    char **names = NULL;
    size_t n = 0, cap = 0;
    int n_applied = 0;
    int64_t current = 0;
    PGresult *r = NULL;
    DIR *d;
    struct dirent *de;
    core_code rc;
    if (applied)
        *applied = 0;
    snprintf(pgdir, sizeof pgdir, "%s/pg", dir);
    if (!(d = opendir(pgdir)))
        return core_err_set(err, SRV_E_IO, "srv_pg_migrate", "cannot open migrations dir %s: %s",
                            pgdir, strerror(errno));
    while ((de = readdir(d)) != NULL) {
        if (srv_migration_number(de->d_name) < 0)
            continue;
        if (n == cap) {
            char **nn = realloc(names, (cap = cap ? 2 * cap : 16) * sizeof *nn);
            if (!nn)
                break;
            names = nn;
        }
        if (!(names[n] = strdup(de->d_name)))
            break;
        n++;
    }
    closedir(d);
    qsort(names, n, sizeof *names, cmp_str);
    /* one process at a time from here: the others wait, then find nothing left to apply */
    rc = srv_pg_q(s, NULL, err, "SELECT pg_advisory_lock($1)", "i", (int64_t)PG_MIGRATE_LOCK);
    if (rc == CORE_OK)
        rc = srv_pg_q(s, NULL, err,
                      "CREATE TABLE IF NOT EXISTS schema_migrations (version BIGINT PRIMARY KEY)",
                      "");
    if (rc == CORE_OK &&
        (rc = srv_pg_q(s, &r, err, "SELECT coalesce(max(version), 0) FROM schema_migrations",
                       "")) == CORE_OK)
        current = srv_pg_int(r, 0, 0);
    PQclear(r);
    for (size_t i = 0; rc == CORE_OK && i < n; i++) {
        int num = srv_migration_number(names[i]);
        char path[8192];
        if (num <= current)
            continue;
        snprintf(path, sizeof path, "%s/%s", pgdir, names[i]);
        if ((rc = apply_one(s, path, num, err)) != CORE_OK) {
            srv_log_msg("error", "migration pg/%s failed", names[i]);
            break;
        }
        current = num;
        n_applied++;
    }
    {
        core_err e;
        core_err_clear(&e);
        srv_pg_q(s, NULL, &e, "SELECT pg_advisory_unlock($1)", "i", (int64_t)PG_MIGRATE_LOCK);
    }
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
    if (rc == CORE_OK && applied)
        *applied = n_applied;
    return rc;
}

/* ---- units ---------------------------------------------------------------------------------- */

core_code
srv_pg_unit_insert(srv_store *s, const char *name, const char *body, int64_t *id, core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    srv_log_now_rfc3339(now, sizeof now);
    /* one statement, one transaction: the unit row and its first revision */
    core_code rc = srv_pg_q(s, &r, err,
                            "WITH u AS (INSERT INTO units (name, revision, created_at, updated_at) "
                            "VALUES ($1, 1, $2, $2) RETURNING id) INSERT INTO unit_revisions "
                            "(unit_id, revision, name, body, created_at) SELECT id, 1, $1, $3, $2 "
                            "FROM u RETURNING unit_id",
                            "ttt", name, now, body);
    if (rc == CORE_OK)
        *id = srv_pg_int(r, 0, 0);
    PQclear(r);
    return rc;
}

core_code srv_pg_unit_update(
    srv_store *s, int64_t id, const char *name, const char *body, int64_t *revision, core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    int found = 0;
    core_code rc;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_pg_begin(s, err)) != CORE_OK)
        return rc;
    /* FOR UPDATE: two front ends updating one unit get consecutive revisions */
    if ((rc = one_row(s, &r, &found, err, "SELECT revision FROM units WHERE id = $1 FOR UPDATE",
                      "i", id)) != CORE_OK)
        goto out;
    if (!found) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist", (long long)id);
        goto out;
    }
    int64_t rev = srv_pg_int(r, 0, 0) + 1;
    if ((rc = srv_pg_q(s, NULL, err,
                       "INSERT INTO unit_revisions (unit_id, revision, name, body, created_at) "
                       "VALUES ($1, $2, $3, $4, $5)",
                       "iittt", id, rev, name, body, now)) != CORE_OK ||
        (rc = srv_pg_q(s, NULL, err,
                       "UPDATE units SET name = $2, revision = $3, updated_at = $4 WHERE id = $1",
                       "itit", id, name, rev, now)) != CORE_OK)
        goto out;
    if ((rc = srv_pg_commit(s, err)) == CORE_OK)
        *revision = rev;
out:
    PQclear(r);
    if (rc != CORE_OK)
        srv_pg_rollback(s);
    return rc;
}

core_code
srv_pg_unit_get(srv_store *s, int64_t id, int64_t revision, srv_unit_row *out, core_err *err)
{
    PGresult *r = NULL;
    int found = 0;
    memset(out, 0, sizeof *out);
    core_code rc =
        one_row(s, &r, &found, err,
                "SELECT r.revision, u.revision, r.name, r.body, u.created_at, "
                "CASE WHEN $2 = 0 THEN u.updated_at ELSE r.created_at END "
                "FROM units u JOIN unit_revisions r ON r.unit_id = u.id "
                "WHERE u.id = $1 AND r.revision = CASE WHEN $2 = 0 THEN u.revision ELSE $2 END",
                "ii", id, revision);
    if (rc != CORE_OK)
        return rc;
    if (!found)
        return revision ? core_err_set(err, SRV_E_NOT_FOUND, "revision",
                                       "unit %lld has no revision %lld", (long long)id,
                                       (long long)revision)
                        : core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist",
                                       (long long)id);
    out->id = id;
    out->revision = srv_pg_int(r, 0, 0);
    out->latest = srv_pg_int(r, 0, 1);
    out->name = srv_pg_dup(r, 0, 2);
    out->body = srv_pg_dup(r, 0, 3);
    srv_pg_copy(r, 0, 4, out->created_at, sizeof out->created_at);
    srv_pg_copy(r, 0, 5, out->updated_at, sizeof out->updated_at);
    PQclear(r);
    if (!out->name || !out->body) {
        srv_unit_row_fini(out);
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_unit_get", "out of memory");
    }
    return CORE_OK;
}

core_code srv_pg_unit_delete(srv_store *s, int64_t id, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(s, &r, err, "DELETE FROM units WHERE id = $1", "i", id);
    if (rc == CORE_OK && srv_pg_changes(r) == 0)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist", (long long)id);
    PQclear(r);
    return rc;
}

core_code srv_pg_unit_count(srv_store *s, int64_t *n, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(s, &r, err, "SELECT count(*) FROM units", "");
    if (rc == CORE_OK)
        *n = srv_pg_int(r, 0, 0);
    PQclear(r);
    return rc;
}

core_code srv_pg_unit_list(
    srv_store *s, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err)
{
    PGresult *r = NULL;
    cJSON *arr = cJSON_CreateArray();
    *out = NULL;
    if (!arr)
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_unit_list", "out of memory");
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT id, name, revision, created_at, updated_at FROM units ORDER BY "
                            "id LIMIT $1 OFFSET $2",
                            "ii", limit, offset);
    for (int i = 0; rc == CORE_OK && i < PQntuples(r); i++) {
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_unit_list", "out of memory");
            break;
        }
        if (!cJSON_AddNumberToObject(o, "id", (double)srv_pg_int(r, i, 0)) ||
            !cJSON_AddStringToObject(o, "name", PQgetvalue(r, i, 1)) ||
            !cJSON_AddNumberToObject(o, "revision", (double)srv_pg_int(r, i, 2)) ||
            !cJSON_AddStringToObject(o, "created_at", PQgetvalue(r, i, 3)) ||
            !cJSON_AddStringToObject(o, "updated_at", PQgetvalue(r, i, 4)))
            rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_unit_list", "out of memory");
    }
    PQclear(r);
    if (rc == CORE_OK)
        rc = srv_pg_unit_count(s, total, err);
    if (rc == CORE_OK)
        *out = arr;
    else
        cJSON_Delete(arr);
    return rc;
}

core_code srv_pg_unit_exists(srv_store *s, int64_t id, core_err *err)
{
    PGresult *r = NULL;
    int found = 0;
    core_code rc = one_row(s, &r, &found, err, "SELECT 1 FROM units WHERE id = $1", "i", id);
    PQclear(r);
    if (rc == CORE_OK && !found)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist", (long long)id);
    return rc;
}

/* ---- jobs ----------------------------------------------------------------------------------- */

#define JOB_COLS                                                                                   \
    "id, unit_id, unit_revision, type, status, progress, created_at, started_at, finished_at, "    \
    "request, error, attempts, cancel_requested"

static core_code read_job(const PGresult *r, int i, srv_job_row *out, core_err *err)
{
    memset(out, 0, sizeof *out);
    out->id = srv_pg_int(r, i, 0);
    out->unit_id = srv_pg_int(r, i, 1);
    out->unit_revision = srv_pg_int(r, i, 2);
    srv_pg_copy(r, i, 3, out->type, sizeof out->type);
    srv_pg_copy(r, i, 4, out->status, sizeof out->status);
    out->progress = srv_pg_dbl(r, i, 5);
    srv_pg_copy(r, i, 6, out->created_at, sizeof out->created_at);
    srv_pg_copy(r, i, 7, out->started_at, sizeof out->started_at);
    srv_pg_copy(r, i, 8, out->finished_at, sizeof out->finished_at);
    out->request = srv_pg_dup(r, i, 9);
    out->error = srv_pg_dup(r, i, 10);
    out->attempts = srv_pg_int(r, i, 11);
    out->cancel_requested = (int)srv_pg_int(r, i, 12);
    if (!out->request || (!PQgetisnull(r, i, 10) && !out->error)) {
        srv_job_row_fini(out);
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_job", "out of memory");
    }
    return CORE_OK;
}

core_code srv_pg_job_insert(srv_store *s,
                            int64_t unit_id,
                            int64_t rev,
                            const char *type,
                            const char *request,
                            int64_t *job_id,
                            core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    srv_log_now_rfc3339(now, sizeof now);
    /* one statement: no row when the revision vanished (a concurrent DELETE); the NOTIFY
     * wakes idle workers when, and only when, the row is committed */
    core_code rc = srv_pg_q(s, &r, err,
                            "WITH j AS (INSERT INTO jobs (unit_id, unit_revision, type, request, "
                            "status, progress, created_at) SELECT $1, $2, $3, $4, 'queued', 0, $5 "
                            "FROM unit_revisions WHERE unit_id = $1 AND revision = $2 RETURNING "
                            "id) SELECT id, pg_notify('" SRV_PG_NOTIFY "', id::text) FROM j",
                            "iittt", unit_id, rev, type, request, now);
    if (rc == CORE_OK && PQntuples(r) == 0)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist",
                          (long long)unit_id);
    else if (rc == CORE_OK)
        *job_id = srv_pg_int(r, 0, 0);
    PQclear(r);
    return rc;
}

core_code srv_pg_job_get(srv_store *s, int64_t id, srv_job_row *out, core_err *err)
{
    PGresult *r = NULL;
    int found = 0;
    memset(out, 0, sizeof *out);
    core_code rc =
        one_row(s, &r, &found, err, "SELECT " JOB_COLS " FROM jobs WHERE id = $1", "i", id);
    if (rc == CORE_OK)
        rc = found ? read_job(r, 0, out, err)
                   : core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld does not exist",
                                  (long long)id);
    PQclear(r);
    return rc;
}

core_code srv_pg_job_list(srv_store *s,
                          int64_t unit_id,
                          const char *status,
                          int64_t limit,
                          int64_t offset,
                          cJSON **out,
                          core_err *err)
{
    PGresult *r = NULL;
    cJSON *arr = cJSON_CreateArray();
    *out = NULL;
    if (!arr)
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_job_list", "out of memory");
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT " JOB_COLS " FROM jobs WHERE ($1 = 0 OR unit_id = $1) AND "
                            "($2::text IS NULL OR status = $2) ORDER BY id DESC LIMIT $3 OFFSET $4",
                            "itii", unit_id, status, limit, offset);
    for (int i = 0; rc == CORE_OK && i < PQntuples(r); i++) {
        srv_job_row row;
        cJSON *o;
        if ((rc = read_job(r, i, &row, err)) != CORE_OK)
            break;
        o = srv_job_row_json(&row);
        srv_job_row_fini(&row);
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_job_list", "out of memory");
        }
    }
    PQclear(r);
    if (rc == CORE_OK)
        *out = arr;
    else
        cJSON_Delete(arr);
    return rc;
}

core_code srv_pg_job_latest(
    srv_store *s, int64_t unit_id, int64_t rev, const char *type, srv_job_row *out, core_err *err)
{
    PGresult *r = NULL;
    int found = 0;
    core_code rc = one_row(s, &r, &found, err,
                           "SELECT " JOB_COLS " FROM jobs WHERE unit_id = $1 AND unit_revision = "
                           "$2 AND type = $3 AND status != 'cancelled' ORDER BY id DESC LIMIT 1",
                           "iit", unit_id, rev, type);
    if (rc == CORE_OK)
        rc = found ? read_job(r, 0, out, err)
                   : core_err_set(err, SRV_E_NOT_FOUND, "jid", "no %s job on this revision", type);
    PQclear(r);
    return rc;
}

core_code srv_pg_job_cancel(srv_store *s, int64_t id, int *outcome, core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    srv_log_now_rfc3339(now, sizeof now);
    /* one statement decides from the row as it is: queued -> cancelled, running -> flagged
     * (the worker, wherever it runs, sees the flag at its next progress write) */
    core_code rc = srv_pg_q(s, &r, err,
                            "WITH o AS (SELECT id, status FROM jobs WHERE id = $1 FOR UPDATE), "
                            "u AS (UPDATE jobs j SET status = CASE WHEN o.status = 'queued' THEN "
                            "'cancelled' ELSE j.status END, finished_at = CASE WHEN o.status = "
                            "'queued' THEN $2 ELSE j.finished_at END, cancel_requested = CASE "
                            "WHEN o.status = 'running' THEN 1 ELSE j.cancel_requested END FROM o "
                            "WHERE j.id = o.id) SELECT status FROM o",
                            "it", id, now);
    if (rc == CORE_OK && PQntuples(r) == 0)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld does not exist", (long long)id);
    else if (rc == CORE_OK) {
        const char *st = PQgetvalue(r, 0, 0);
        *outcome = strcmp(st, "queued") == 0 ? 1 : strcmp(st, "running") == 0 ? 2 : 3;
    }
    PQclear(r);
    return rc;
}

core_code srv_pg_job_claim(srv_store *s, int64_t id, double lease_s, int *claimed, core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    srv_log_now_rfc3339(now, sizeof now);
    core_code rc = srv_pg_q(s, &r, err,
                            "UPDATE jobs SET status = 'running', started_at = $2, progress = 0, "
                            "attempts = attempts + 1, claimed_by = $3, lease_until = now() + "
                            "make_interval(secs => $4) WHERE id = $1 AND status = 'queued'",
                            "ittd", id, now, s->owner, lease_s);
    *claimed = rc == CORE_OK ? srv_pg_changes(r) : 0;
    PQclear(r);
    return rc;
}

core_code srv_pg_job_claim_next(srv_store *s, double lease_s, int64_t *id, core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    srv_log_now_rfc3339(now, sizeof now);
    /* SKIP LOCKED: a row another claimer holds is passed over, never waited for */
    core_code rc = srv_pg_q(
        s, &r, err,
        "WITH c AS (SELECT id, status FROM jobs WHERE status = 'queued' OR (status = 'running' "
        "AND lease_until < now()) ORDER BY id LIMIT 1 FOR UPDATE SKIP LOCKED) UPDATE jobs j SET "
        "status = 'running', started_at = $1, progress = 0, attempts = j.attempts + 1, "
        "claimed_by = $2, lease_until = now() + make_interval(secs => $3), lease_expiries = "
        "j.lease_expiries + CASE WHEN c.status = 'running' THEN 1 ELSE 0 END FROM c WHERE j.id = "
        "c.id RETURNING j.id, c.status",
        "ttd", now, s->owner, lease_s);
    *id = 0;
    if (rc == CORE_OK && PQntuples(r) > 0) {
        *id = srv_pg_int(r, 0, 0);
        if (strcmp(PQgetvalue(r, 0, 1), "running") == 0)
            srv_log_msg("warn", "job %lld: its lease expired (worker gone): claimed again",
                        (long long)*id);
    }
    PQclear(r);
    return rc;
}

core_code srv_pg_job_inputs(srv_store *s,
                            int64_t id,
                            char **unit_body,
                            char **request,
                            char *type,
                            size_t type_size,
                            int *cancel_requested,
                            int64_t *attempts,
                            core_err *err)
{
    PGresult *r = NULL;
    int found = 0;
    *unit_body = *request = NULL;
    core_code rc = one_row(s, &r, &found, err,
                           "SELECT r.body, j.request, j.type, j.cancel_requested, j.attempts FROM "
                           "jobs j JOIN unit_revisions r ON r.unit_id = j.unit_id AND r.revision = "
                           "j.unit_revision WHERE j.id = $1",
                           "i", id);
    if (rc != CORE_OK)
        return rc;
    if (!found)
        return core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld does not exist", (long long)id);
    *unit_body = srv_pg_dup(r, 0, 0);
    *request = srv_pg_dup(r, 0, 1);
    srv_pg_copy(r, 0, 2, type, type_size);
    *cancel_requested = (int)srv_pg_int(r, 0, 3);
    *attempts = srv_pg_int(r, 0, 4);
    PQclear(r);
    if (!*unit_body || !*request) {
        free(*unit_body);
        free(*request);
        *unit_body = *request = NULL;
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_job_inputs", "out of memory");
    }
    return CORE_OK;
}

core_code srv_pg_job_progress(srv_store *s, int64_t id, double progress, int *cancel, core_err *err)
{
    PGresult *r = NULL;
    if (progress < 0)
        progress = 0;
    if (progress > 1)
        progress = 1;
    core_code rc = srv_pg_q(s, &r, err,
                            "UPDATE jobs SET progress = greatest(progress, $2) WHERE id = $1 AND "
                            "status = 'running' AND claimed_by = $3 RETURNING cancel_requested",
                            "idt", id, progress, s->owner);
    /* no row: the job is gone (its unit deleted) or its lease went to another worker after
     * this one was cut off — either way this run is wasted work: stop it like a cancel */
    if (rc == CORE_OK && cancel)
        *cancel = PQntuples(r) == 0 || srv_pg_int(r, 0, 0) != 0;
    PQclear(r);
    return rc;
}

core_code srv_pg_job_requeue(srv_store *s, int64_t id, core_err *err)
{
    return srv_pg_q(s, NULL, err,
                    "UPDATE jobs SET status = 'queued', started_at = NULL, progress = 0, "
                    "claimed_by = NULL, lease_until = NULL WHERE id = $1 AND status = 'running' "
                    "AND claimed_by = $2",
                    "it", id, s->owner);
}

static core_code finish_job(srv_store *s,
                            int64_t id,
                            const char *status,
                            const char *result_json,
                            const char *csv,
                            const char *error_json,
                            core_err *err)
{
    char now[40];
    PGresult *r = NULL;
    core_code rc;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_pg_begin(s, err)) != CORE_OK)
        return rc;
    /* a session that runs chunks commits without waiting for the flush (store_pg_chunks.c):
     * a job's end is written durably all the same */
    if (s->async_commit &&
        (rc = srv_pg_q(s, NULL, err, "SET LOCAL synchronous_commit = on", "")) != CORE_OK)
        goto out;
    /* claimed_by: only the lease holder ends the job (a worker that lost its lease to
     * another after a network cut must not write a second result) */
    if ((rc = srv_pg_q(s, &r, err,
                       "UPDATE jobs SET status = $2, finished_at = $3, progress = CASE WHEN $2 = "
                       "'succeeded' THEN 1 ELSE progress END, error = $4, lease_until = NULL "
                       "WHERE id = $1 AND status = 'running' AND claimed_by = $5",
                       "itttt", id, status, now, error_json, s->owner)) != CORE_OK)
        goto out;
    if (srv_pg_changes(r) == 0) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld is gone", (long long)id);
        goto out;
    }
    /* a final state ends the job's chunk tasks (server/chunks.c): their rows go, their
     * counts join the job's totals for /metrics */
    if ((rc = srv_pg_q(s, NULL, err,
                       "WITH d AS (DELETE FROM job_chunks WHERE job_id = $1 RETURNING state, "
                       "attempts, lease_expiries) UPDATE jobs SET chunk_runs = chunk_runs + "
                       "(SELECT coalesce(sum(attempts), 0) FROM d), chunks_done = chunks_done + "
                       "(SELECT count(*) FROM d WHERE state = 'done'), chunk_lease_expiries = "
                       "chunk_lease_expiries + (SELECT coalesce(sum(lease_expiries), 0) FROM d) "
                       "WHERE id = $1",
                       "i", id)) != CORE_OK)
        goto out;
    if (result_json &&
        (rc = srv_pg_q(s, NULL, err,
                       "INSERT INTO results (job_id, body, csv) VALUES ($1, $2, $3) ON CONFLICT "
                       "(job_id) DO UPDATE SET body = excluded.body, csv = excluded.csv",
                       "ibb", id, result_json, strlen(result_json), csv,
                       csv ? strlen(csv) : (size_t)0)) != CORE_OK)
        goto out;
    rc = srv_pg_commit(s, err);
out:
    PQclear(r);
    if (rc != CORE_OK)
        srv_pg_rollback(s);
    return rc;
}

core_code srv_pg_job_finish(srv_store *s,
                            int64_t id,
                            const char *status,
                            const char *result_json,
                            const char *error_json,
                            core_err *err)
{
    return finish_job(s, id, status, result_json, NULL, error_json, err);
}

core_code srv_pg_job_succeed(
    srv_store *s, int64_t id, const char *result_json, const char *csv, core_err *err)
{
    return finish_job(s, id, "succeeded", result_json, csv, NULL, err);
}

/* The stored text of column col of results (bytea) for job_id; what names it in a 404. */
static core_code result_text(srv_store *s,
                             const char *sql,
                             int64_t job_id,
                             char **out,
                             size_t *len,
                             const char *what,
                             core_err *err)
{
    PGresult *r = NULL;
    int found = 0;
    *out = NULL;
    core_code rc = one_row(s, &r, &found, err, sql, "i", job_id);
    if (rc == CORE_OK && !found)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld has no %s", (long long)job_id,
                          what);
    else if (rc == CORE_OK && !(*out = (char *)srv_pg_bytea(r, 0, 0, len)))
        rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_result", "out of memory");
    PQclear(r);
    return rc;
}

core_code srv_pg_result_get(srv_store *s, int64_t job_id, char **body, size_t *len, core_err *err)
{
    return result_text(s, "SELECT body FROM results WHERE job_id = $1", job_id, body, len, "result",
                       err);
}

core_code srv_pg_result_csv(srv_store *s, int64_t job_id, char **csv, size_t *len, core_err *err)
{
    return result_text(s, "SELECT csv FROM results WHERE job_id = $1 AND csv IS NOT NULL", job_id,
                       csv, len, "stored table", err);
}

core_code srv_pg_job_counts(srv_store *s, int64_t counts[5], core_err *err)
{
    PGresult *r = NULL;
    for (int i = 0; i < 5; i++)
        counts[i] = 0;
    core_code rc = srv_pg_q(s, &r, err, "SELECT status, count(*) FROM jobs GROUP BY status", "");
    for (int k = 0; rc == CORE_OK && k < PQntuples(r); k++)
        for (int i = 0; i < 5; i++)
            if (strcmp(PQgetvalue(r, k, 0), srv_job_states[i]) == 0)
                counts[i] = srv_pg_int(r, k, 1);
    PQclear(r);
    return rc;
}

core_code
srv_pg_unit_running_jobs(srv_store *s, int64_t unit_id, int64_t **ids, size_t *n, core_err *err)
{
    PGresult *r = NULL;
    *ids = NULL;
    *n = 0;
    core_code rc = srv_pg_q(
        s, &r, err, "SELECT id FROM jobs WHERE unit_id = $1 AND status = 'running'", "i", unit_id);
    if (rc == CORE_OK)
        rc = collect_ids(r, ids, n, err);
    PQclear(r);
    return rc;
}

core_code srv_pg_job_active(srv_store *s, int64_t **ids, int **running, size_t *n, core_err *err)
{
    PGresult *r = NULL;
    *ids = NULL;
    *running = NULL;
    *n = 0;
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT id, (status = 'running')::int FROM jobs WHERE status IN "
                            "('queued', 'running') ORDER BY id",
                            "");
    if (rc == CORE_OK && (rc = collect_ids(r, ids, n, err)) == CORE_OK && *n) {
        if (!(*running = malloc(*n * sizeof **running))) {
            free(*ids);
            *ids = NULL;
            *n = 0;
            rc = core_err_set(err, CORE_E_NOMEM, "srv_pg_job_active", "out of memory");
        }
        for (size_t i = 0; *running && i < *n; i++)
            (*running)[i] = (int)srv_pg_int(r, (int)i, 1);
    }
    PQclear(r);
    return rc;
}

/* ---- the shared queue: heartbeat, workers seen, LISTEN/NOTIFY -------------------------------- */

char *srv_pg_int_array(const int64_t *ids, size_t n)
{
    size_t cap = 2 + 21 * n + 1;
    char *arr = malloc(cap), *p = arr;
    if (!arr)
        return NULL;
    *p++ = '{';
    for (size_t i = 0; i < n; i++)
        p += snprintf(p, cap - (size_t)(p - arr), "%s%lld", i ? "," : "", (long long)ids[i]);
    *p++ = '}';
    *p = '\0';
    return arr;
}

core_code srv_pg_heartbeat(
    srv_store *s, const int64_t *ids, size_t n, size_t threads, double lease_s, core_err *err)
{
    char *arr = srv_pg_int_array(ids, n);
    core_code rc;
    if (!arr)
        return core_err_set(err, CORE_E_NOMEM, "srv_pg_heartbeat", "out of memory");
    rc = srv_pg_q(s, NULL, err,
                  "WITH l AS (UPDATE jobs SET lease_until = now() + make_interval(secs => $3) "
                  "WHERE id = ANY ($2::bigint[]) AND status = 'running' AND claimed_by = $1) "
                  "INSERT INTO workers (name, threads, seen_at) VALUES ($1, $4, now()) ON "
                  "CONFLICT (name) DO UPDATE SET threads = excluded.threads, seen_at = now()",
                  "ttdi", s->owner, arr, lease_s, (int64_t)threads);
    free(arr);
    return rc;
}

core_code srv_pg_worker_gone(srv_store *s, core_err *err)
{
    return srv_pg_q(s, NULL, err, "DELETE FROM workers WHERE name = $1", "t", s->owner);
}

core_code srv_pg_queue_stats(srv_store *s, srv_queue_stats *out, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(
        s, &r, err,
        "SELECT (SELECT count(*) FROM jobs WHERE status = 'queued'), (SELECT count(*) FROM "
        "workers WHERE seen_at > now() - interval '1 minute'), (SELECT coalesce(sum("
        "lease_expiries), 0) FROM jobs), (SELECT coalesce(sum(threads), 0) FROM workers WHERE "
        "seen_at > now() - interval '1 minute'), (SELECT count(*) FROM job_chunks WHERE state = "
        "'queued'), (SELECT count(*) FROM job_chunks WHERE state = 'running'), (SELECT "
        "coalesce(sum(chunks_done), 0) FROM jobs) + (SELECT count(*) FROM job_chunks WHERE state "
        "= 'done'), (SELECT coalesce(sum(chunk_lease_expiries), 0) FROM jobs) + (SELECT "
        "coalesce(sum(lease_expiries), 0) FROM job_chunks)",
        "");
    if (rc == CORE_OK) {
        out->depth = srv_pg_int(r, 0, 0);
        out->workers_seen = srv_pg_int(r, 0, 1);
        out->leases_expired = srv_pg_int(r, 0, 2);
        out->threads_seen = srv_pg_int(r, 0, 3);
        out->chunks_queued = srv_pg_int(r, 0, 4);
        out->chunks_running = srv_pg_int(r, 0, 5);
        out->chunks_done_total = srv_pg_int(r, 0, 6);
        out->chunk_leases_expired = srv_pg_int(r, 0, 7);
    }
    PQclear(r);
    return rc;
}

core_code srv_pg_client_jobs(srv_store *s, const char *client, int64_t *n, core_err *err)
{
    PGresult *r = NULL;
    core_code rc = srv_pg_q(s, &r, err,
                            "SELECT count(*) FROM jobs WHERE client = $1 AND status IN ('queued', "
                            "'running')",
                            "t", client);
    if (rc == CORE_OK)
        *n = srv_pg_int(r, 0, 0);
    PQclear(r);
    return rc;
}

core_code srv_pg_job_client(srv_store *s, int64_t id, const char *client, core_err *err)
{
    return srv_pg_q(s, NULL, err, "UPDATE jobs SET client = $2 WHERE id = $1", "it", id, client);
}

core_code srv_pg_listen(srv_store *s, core_err *err)
{
    core_code rc = srv_pg_q(s, NULL, err, "LISTEN " SRV_PG_NOTIFY, "");
    if (rc == CORE_OK)
        s->listening = 1;
    return rc;
}

int srv_pg_wait(srv_store *s, int timeout_ms)
{
    PGnotify *nf;
    int got = 0;
    struct pollfd pfd;
    if (PQstatus(s->pg) != CONNECTION_OK) {
        core_err e;
        core_err_clear(&e);
        if (ensure_conn(s, &e) != CORE_OK) {
            poll(NULL, 0, timeout_ms); /* the database is down: poll again later */
            return 0;
        }
    }
    PQconsumeInput(s->pg);
    while ((nf = PQnotifies(s->pg)) != NULL) {
        got = 1;
        PQfreemem(nf);
    }
    if (got)
        return 1;
    pfd.fd = PQsocket(s->pg);
    pfd.events = POLLIN;
    pfd.revents = 0;
    if (pfd.fd < 0 || poll(&pfd, 1, timeout_ms) <= 0)
        return 0;
    PQconsumeInput(s->pg);
    while ((nf = PQnotifies(s->pg)) != NULL) {
        got = 1;
        PQfreemem(nf);
    }
    return got;
}

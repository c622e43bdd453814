/* server/db.c — SQLite access: prepared statements with bound parameters only, every rc
 * checked, one transaction per logical write (STYLE D1), migrations by user_version (D2). */
#include "server/db.h"

#include <dirent.h>
#include <errno.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "server/db_int.h"
#include "server/log.h"
#include "server/store_int.h"

const char *const srv_job_states[5] = {"queued", "running", "succeeded", "failed", "cancelled"};

/* The storage fault of the last failed statement (full, read-only, corrupt, I/O), 0 = none,
 * for /healthz: a fault belongs to the database file every connection shares, so it is kept
 * once per process rather than per connection; the next commit that succeeds clears it. */
static _Atomic int db_fault;

static int storage_fault(int code)
{
    switch (code & 0xff) {
    case SQLITE_FULL:
    case SQLITE_READONLY:
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN:
        return code & 0xff;
    default:
        return 0;
    }
}

core_code srv_db_fail(sqlite3 *db, core_err *err, const char *where)
{
    int f = db ? storage_fault(sqlite3_extended_errcode(db)) : 0;
    if (f)
        atomic_store(&db_fault, f);
    /* sqlite3_errmsg is overwritten by the next call (STYLE E3): copy it at once */
    return core_err_set(err, SRV_E_DB, where, "%s", db ? sqlite3_errmsg(db) : "no database");
}

static const char *fault_name(int f)
{
    switch (f) {
    case SQLITE_FULL:
        return "database or disk is full";
    case SQLITE_READONLY:
        return "database is read-only";
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
        return "database file is corrupt";
    case SQLITE_CANTOPEN:
        return "database file cannot be opened";
    default:
        return "database I/O error";
    }
}

core_code srv_db_health(sqlite3 *db, char *reason, size_t size)
{
    core_err err;
    int f;
    core_err_clear(&err);
    if (srv_db_ping(db, &err) != CORE_OK)
        f = db ? storage_fault(sqlite3_extended_errcode(db)) : SQLITE_CANTOPEN;
    else
        f = sqlite3_db_readonly(db, "main") == 1 ? SQLITE_READONLY : atomic_load(&db_fault);
    if (!f && err.code == CORE_OK)
        return CORE_OK;
    snprintf(reason, size, "%s", f ? fault_name(f) : "database unavailable");
    return SRV_E_DB;
}

core_code srv_db_write_probe(sqlite3 *db, core_err *err)
{
    int f = atomic_load(&db_fault);
    if (!f || f == SQLITE_CORRUPT)
        return CORE_OK;
    sqlite3_stmt *st = NULL;
    core_code rc = srv_db_prep(db, "PRAGMA user_version", &st, err);
    int v = rc == CORE_OK && sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int(st, 0) : -1;
    sqlite3_finalize(st);
    if (rc != CORE_OK || v < 0)
        return rc != CORE_OK ? rc : srv_db_fail(db, err, "srv_db_write_probe");
    /* writing the header page back unchanged: a real write, and the commit clears the fault */
    char pragma[48];
    snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", v);
    if ((rc = srv_db_begin(db, err)) == CORE_OK && (rc = srv_db_exec(db, pragma, err)) == CORE_OK)
        rc = srv_db_commit(db, err);
    if (rc != CORE_OK)
        srv_db_rollback(db);
    return rc;
}

core_code srv_db_quick_check(sqlite3 *db, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc = srv_db_prep(db, "PRAGMA quick_check(1)", &st, err);
    if (rc != CORE_OK)
        return rc;
    int s = sqlite3_step(st);
    const unsigned char *t = s == SQLITE_ROW ? sqlite3_column_text(st, 0) : NULL;
    if (s != SQLITE_ROW)
        rc = srv_db_fail(db, err, "quick_check");
    else if (!t || strcmp((const char *)t, "ok") != 0) {
        atomic_store(&db_fault, SQLITE_CORRUPT);
        rc = core_err_set(err, SRV_E_DB, "quick_check", "%s", t ? (const char *)t : "corrupt");
    } else {
        int was = SQLITE_CORRUPT;
        atomic_compare_exchange_strong(&db_fault, &was, 0); /* sound again (restored file) */
    }
    sqlite3_finalize(st);
    return rc;
}

static char *dup_str(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s);
    char *d = malloc(n + 1);
    if (d)
        memcpy(d, s, n + 1);
    return d;
}

void srv_db_copy_col(sqlite3_stmt *st, int i, char *dst, size_t size)
{
    const unsigned char *t = sqlite3_column_text(st, i);
    snprintf(dst, size, "%s", t ? (const char *)t : "");
}

char *srv_db_dup_col(sqlite3_stmt *st, int i)
{
    const unsigned char *t = sqlite3_column_text(st, i);
    return t ? dup_str((const char *)t) : NULL;
}

core_code srv_db_exec(sqlite3 *db, const char *sql, core_err *err)
{
    char *msg = NULL;
    if (sqlite3_exec(db, sql, NULL, NULL, &msg) != SQLITE_OK) {
        int f = storage_fault(sqlite3_extended_errcode(db));
        if (f)
            atomic_store(&db_fault, f);
        core_err_set(err, SRV_E_DB, "srv_db", "%s", msg ? msg : sqlite3_errmsg(db));
        sqlite3_free(msg);
        return SRV_E_DB;
    }
    return CORE_OK;
}

core_code srv_db_begin(sqlite3 *db, core_err *err)
{
    return srv_db_exec(db, "BEGIN IMMEDIATE", err);
}

core_code srv_db_commit(sqlite3 *db, core_err *err)
{
    core_code rc = srv_db_exec(db, "COMMIT", err);
    if (rc == CORE_OK && atomic_load(&db_fault) != SQLITE_CORRUPT)
        atomic_store(&db_fault, 0); /* the file takes writes again */
    return rc;
}

void srv_db_rollback(sqlite3 *db)
{
    /* after a failed statement SQLite may already have rolled back: ignore "no transaction" */
    if (!sqlite3_get_autocommit(db))
        sqlite3_exec(db, "ROLLBACK", NULL, NULL, NULL);
}

core_code srv_db_prep(sqlite3 *db, const char *sql, sqlite3_stmt **st, core_err *err)
{
    if (sqlite3_prepare_v2(db, sql, -1, st, NULL) != SQLITE_OK) {
        *st = NULL;
        return srv_db_fail(db, err, "sqlite3_prepare_v2");
    }
    return CORE_OK;
}

/* Bind helpers: any bind failure is an internal error (wrong index or OOM). */
int srv_db_bind_text(sqlite3_stmt *st, int i, const char *s)
{
    if (!s)
        return sqlite3_bind_null(st, i);
    return sqlite3_bind_text(st, i, s, -1, SQLITE_TRANSIENT);
}

core_code srv_db_scalar(sqlite3 *db, const char *sql, int64_t *out, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc = srv_db_prep(db, sql, &st, err);
    if (rc != CORE_OK)
        return rc;
    if (sqlite3_step(st) != SQLITE_ROW)
        rc = srv_db_fail(db, err, "sqlite3_step");
    else
        *out = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_step_done(sqlite3 *db, sqlite3_stmt *st, core_err *err)
{
    int rc = sqlite3_step(st);
    if (rc != SQLITE_DONE)
        return srv_db_fail(db, err, "sqlite3_step");
    return CORE_OK;
}

/* Bind ?1, ?2, ... of st from the arguments fmt describes, one letter each: 'i' int64_t,
 * 't' const char * (NULL binds NULL), 'd' double. Nonzero on a bind failure. */
static int bind_va(sqlite3_stmt *st, const char *fmt, va_list ap)
{
    int r = SQLITE_OK;
    for (int i = 0; fmt[i] && r == SQLITE_OK; i++) {
        if (fmt[i] == 'i')
            r = sqlite3_bind_int64(st, i + 1, va_arg(ap, int64_t));
        else if (fmt[i] == 't')
            r = srv_db_bind_text(st, i + 1, va_arg(ap, const char *));
        else if (fmt[i] == 'd')
            r = sqlite3_bind_double(st, i + 1, va_arg(ap, double));
        else
            r = SQLITE_MISUSE;
    }
    return r;
}

/* bind_va on an already prepared statement (the hot cache's). */
static core_code bind_all(sqlite3 *db, sqlite3_stmt *st, core_err *err, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int b = bind_va(st, fmt, ap);
    va_end(ap);
    return b ? srv_db_fail(db, err, "sqlite3_bind") : CORE_OK;
}

static core_code vprep_bound(
    sqlite3 *db, sqlite3_stmt **st, core_err *err, const char *sql, const char *fmt, va_list ap)
{
    core_code rc = srv_db_prep(db, sql, st, err);
    if (rc == CORE_OK && bind_va(*st, fmt, ap)) {
        rc = srv_db_fail(db, err, "sqlite3_bind");
        sqlite3_finalize(*st);
        *st = NULL;
    }
    return rc;
}

/* Prepare sql with its parameters bound as fmt says (bind_va); *st is NULL on failure. */
core_code srv_db_prep_bound(
    sqlite3 *db, sqlite3_stmt **st, core_err *err, const char *sql, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    core_code rc = vprep_bound(db, st, err, sql, fmt, ap);
    va_end(ap);
    return rc;
}

/* One statement that returns no rows: prepare, bind (fmt as bind_va), step, finalize.
 * *changes (may be NULL) gets sqlite3_changes. */
core_code
srv_db_exec_bound(sqlite3 *db, int *changes, core_err *err, const char *sql, const char *fmt, ...)
{
    sqlite3_stmt *st = NULL;
    va_list ap;
    va_start(ap, fmt);
    core_code rc = vprep_bound(db, &st, err, sql, fmt, ap);
    va_end(ap);
    if (rc == CORE_OK && (rc = srv_db_step_done(db, st, err)) == CORE_OK && changes)
        *changes = sqlite3_changes(db);
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_insert_for_unit(
    sqlite3 *db, int64_t unit_id, int64_t *id, core_err *err, const char *sql, const char *fmt, ...)
{
    sqlite3_stmt *st = NULL;
    va_list ap;
    va_start(ap, fmt);
    core_code rc = vprep_bound(db, &st, err, sql, fmt, ap);
    va_end(ap);
    if (rc == CORE_OK && (rc = srv_db_step_done(db, st, err)) == CORE_OK) {
        if (sqlite3_changes(db) == 0)
            rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist",
                              (long long)unit_id);
        else
            *id = sqlite3_last_insert_rowid(db);
    }
    sqlite3_finalize(st);
    return rc;
}

/* Step a statement expected to give at most one row: CORE_OK with *found = 1 (row ready) or
 * 0 (no row), else the SQLite error. */
core_code srv_db_step_row(sqlite3 *db, sqlite3_stmt *st, int *found, core_err *err)
{
    int s = sqlite3_step(st);
    *found = s == SQLITE_ROW;
    return s == SQLITE_ROW || s == SQLITE_DONE ? CORE_OK : srv_db_fail(db, err, "sqlite3_step");
}

/* All rows' first column (int64) into a new array *ids (caller frees; NULL when empty). */
static core_code collect_ids(sqlite3 *db, sqlite3_stmt *st, int64_t **ids, size_t *n, core_err *err)
{
    size_t cap = 0;
    int s;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        if (*n == cap) {
            size_t ncap = cap ? cap * 2 : 16;
            int64_t *ni = realloc(*ids, ncap * sizeof *ni);
            if (!ni)
                return core_err_set(err, CORE_E_NOMEM, "srv_db", "out of memory");
            *ids = ni;
            cap = ncap;
        }
        (*ids)[(*n)++] = sqlite3_column_int64(st, 0);
    }
    return s == SQLITE_DONE ? CORE_OK : srv_db_fail(db, err, "sqlite3_step");
}

/* Hot statements (GET unit, GET job, health) stay prepared per thread: the first connection a
 * thread opens owns the cache, which srv_db_close finalizes. Thread-local, so no statement
 * ever crosses threads (STYLE T6); other connections of the thread prepare as usual. */
enum { HOT_UNIT_GET, HOT_JOB_GET, HOT_PING, HOT_N };
typedef struct hot_cache {
    sqlite3 *db;
    sqlite3_stmt *st[HOT_N];
} hot_cache;
static _Thread_local hot_cache hot;

static core_code hot_prep(sqlite3 *db, int slot, const char *sql, sqlite3_stmt **st, core_err *err)
{
    if (!hot.db)
        hot.db = db;
    if (hot.db != db)
        return srv_db_prep(db, sql, st, err);
    if (!hot.st[slot]) {
        core_code rc = srv_db_prep(db, sql, &hot.st[slot], err);
        if (rc != CORE_OK)
            return rc;
    }
    *st = hot.st[slot];
    return CORE_OK;
}

static void hot_done(sqlite3 *db, sqlite3_stmt *st)
{
    for (int i = 0; st && hot.db == db && i < HOT_N; i++) {
        if (hot.st[i] == st) {
            sqlite3_reset(st);
            sqlite3_clear_bindings(st);
            return;
        }
    }
    sqlite3_finalize(st);
}

sqlite3 *srv_db_open(const char *path, core_err *err)
{
    sqlite3 *db = NULL;
    int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
    if (sqlite3_open_v2(path, &db, flags, NULL) != SQLITE_OK) {
        srv_db_fail(db, err, "sqlite3_open_v2");
        goto fail;
    }
    if (sqlite3_busy_timeout(db, SRV_DB_BUSY_MS) != SQLITE_OK) {
        srv_db_fail(db, err, "sqlite3_busy_timeout");
        goto fail;
    }
    if (srv_db_exec(db, "PRAGMA foreign_keys = ON", err) != CORE_OK)
        goto fail;
    /* WAL: readers never block the writer; :memory: keeps its own journal mode */
    if (strcmp(path, ":memory:") != 0) {
        if (srv_db_exec(db, "PRAGMA journal_mode = WAL", err) != CORE_OK)
            goto fail;
        /* FULL: every commit behind a 201/202 is on disk before the reply. With WAL, NORMAL
         * would keep the database consistent on power loss but may roll back the last
         * commits — an accepted job or a stored unit the client was told about */
        if (srv_db_exec(db, "PRAGMA synchronous = FULL", err) != CORE_OK)
            goto fail;
    }
    return db;
fail:
    sqlite3_close_v2(db);
    return NULL;
}

void srv_db_close(sqlite3 *db)
{
    if (!db)
        return;
    if (hot.db == db) {
        for (int i = 0; i < HOT_N; i++)
            sqlite3_finalize(hot.st[i]);
        memset(&hot, 0, sizeof hot);
    }
    sqlite3_close_v2(db);
}

core_code srv_db_ping(sqlite3 *db, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc = hot_prep(db, HOT_PING, "SELECT count(*) FROM units", &st, err);
    if (rc == CORE_OK && sqlite3_step(st) != SQLITE_ROW)
        rc = srv_db_fail(db, err, "srv_db_ping");
    hot_done(db, st);
    return rc;
}

/* ---- migrations ------------------------------------------------------------------------ */

int srv_migration_number(const char *name)
{
    /* NNNN_name.sql: four digits, underscore, ends in .sql */
    size_t n = strlen(name);
    if (n < 10 || strcmp(name + n - 4, ".sql") != 0 || name[4] != '_')
        return -1;
    int v = 0;
    for (int i = 0; i < 4; i++) {
        if (name[i] < '0' || name[i] > '9')
            return -1;
        v = v * 10 + (name[i] - '0');
    }
    return v;
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

char *srv_migration_read(const char *path, core_err *err)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (!f) {
        core_err_set(err, SRV_E_IO, "srv_db_migrate", "cannot open %s: %s", path, strerror(errno));
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0)
        goto fail;
    buf = malloc((size_t)n + 1);
    if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n)
        goto fail;
    buf[n] = '\0';
    fclose(f);
    return buf;
fail:
    core_err_set(err, SRV_E_IO, "srv_db_migrate", "cannot read %s", path);
    free(buf);
    fclose(f);
    return NULL;
}

core_code srv_db_migrate(sqlite3 *db, const char *dir, int *applied, core_err *err)
{
    core_code rc = CORE_OK;
    DIR *d = NULL;
    char **names = NULL;
    size_t n = 0, cap = 0;
    int current = 0, n_applied = 0;
    sqlite3_stmt *st = NULL;
    struct dirent *de;

    if (applied)
        *applied = 0;
    if ((rc = srv_db_prep(db, "PRAGMA user_version", &st, err)) != CORE_OK)
        goto out;
    if (sqlite3_step(st) != SQLITE_ROW) {
        rc = srv_db_fail(db, err, "srv_db_migrate");
        goto out;
    }
    current = sqlite3_column_int(st, 0);
    d = opendir(dir);
    if (!d) {
        rc = core_err_set(err, SRV_E_IO, "srv_db_migrate", "cannot open migrations dir %s: %s", dir,
                          strerror(errno));
        goto out;
    }
    while ((de = readdir(d)) != NULL) {
        if (srv_migration_number(de->d_name) < 0)
            continue;
        if (n == cap) {
            size_t ncap = cap ? cap * 2 : 16;
            char **nn = realloc(names, ncap * sizeof *nn);
            if (!nn) {
                rc = core_err_set(err, CORE_E_NOMEM, "srv_db_migrate", "out of memory");
                goto out;
            }
            names = nn;
            cap = ncap;
        }
        if (!(names[n] = dup_str(de->d_name))) {
            rc = core_err_set(err, CORE_E_NOMEM, "srv_db_migrate", "out of memory");
            goto out;
        }
        n++;
    }
    qsort(names, n, sizeof *names, cmp_names);
    for (size_t i = 0; i < n; i++) {
        int num = srv_migration_number(names[i]);
        char path[4096], pragma[64];
        char *sql;
        if (num <= current)
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (!(sql = srv_migration_read(path, err))) {
            rc = SRV_E_IO;
            goto out;
        }
        /* user_version cannot be bound; num is our own parsed integer, not user data */
        snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", num);
        rc = srv_db_begin(db, err);
        if (rc == CORE_OK)
            rc = srv_db_exec(db, sql, err);
        if (rc == CORE_OK)
            rc = srv_db_exec(db, pragma, err);
        if (rc == CORE_OK)
            rc = srv_db_commit(db, err);
        free(sql);
        if (rc != CORE_OK) {
            srv_db_rollback(db);
            srv_log_msg("error", "migration %s failed", names[i]);
            goto out;
        }
        current = num;
        n_applied++;
    }
    if (applied)
        *applied = n_applied;
out:
    sqlite3_finalize(st);
    if (d)
        closedir(d);
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
    return rc;
}

/* ---- units ----------------------------------------------------------------------------- */

void srv_unit_row_fini(srv_unit_row *row)
{
    if (!row)
        return;
    free(row->name);
    free(row->body);
    row->name = row->body = NULL;
}

core_code
srv_db_unit_insert(sqlite3 *db, const char *name, const char *body, int64_t *id, core_err *err)
{
    char now[40];
    core_code rc;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_db_begin(db, err)) != CORE_OK)
        return rc;
    if ((rc = srv_db_exec_bound(
             db, NULL, err,
             "INSERT INTO units (name, revision, created_at, updated_at) VALUES (?1, "
             "1, ?2, ?2)",
             "tt", name, now)) != CORE_OK)
        goto out;
    *id = sqlite3_last_insert_rowid(db);
    if ((rc = srv_db_exec_bound(
             db, NULL, err,
             "INSERT INTO unit_revisions (unit_id, revision, name, body, created_at) "
             "VALUES (?1, 1, ?2, ?3, ?4)",
             "ittt", *id, name, body, now)) != CORE_OK)
        goto out;
    rc = srv_db_commit(db, err);
out:
    if (rc != CORE_OK)
        srv_db_rollback(db);
    return rc;
}

core_code srv_db_unit_update(
    sqlite3 *db, int64_t id, const char *name, const char *body, int64_t *revision, core_err *err)
{
    sqlite3_stmt *st = NULL;
    char now[40];
    core_code rc;
    int found = 0;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_db_begin(db, err)) != CORE_OK)
        return rc;
    if ((rc = srv_db_prep_bound(db, &st, err, "SELECT revision FROM units WHERE id = ?1", "i",
                                id)) != CORE_OK ||
        (rc = srv_db_step_row(db, st, &found, err)) != CORE_OK)
        goto out;
    if (!found) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist", (long long)id);
        goto out;
    }
    int64_t rev = sqlite3_column_int64(st, 0) + 1;
    if ((rc = srv_db_exec_bound(
             db, NULL, err,
             "INSERT INTO unit_revisions (unit_id, revision, name, body, created_at) "
             "VALUES (?1, ?2, ?3, ?4, ?5)",
             "iittt", id, rev, name, body, now)) != CORE_OK ||
        (rc = srv_db_exec_bound(
             db, NULL, err,
             "UPDATE units SET name = ?2, revision = ?3, updated_at = ?4 WHERE id = ?1", "itit", id,
             name, rev, now)) != CORE_OK)
        goto out;
    if ((rc = srv_db_commit(db, err)) == CORE_OK)
        *revision = rev;
out:
    sqlite3_finalize(st);
    if (rc != CORE_OK)
        srv_db_rollback(db);
    return rc;
}

core_code
srv_db_unit_get(sqlite3 *db, int64_t id, int64_t revision, srv_unit_row *out, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc;
    int found = 0;
    memset(out, 0, sizeof *out);
    if ((rc = hot_prep(
             db, HOT_UNIT_GET,
             "SELECT r.revision, u.revision, r.name, r.body, u.created_at, "
             "CASE WHEN ?2 = 0 THEN u.updated_at ELSE r.created_at END "
             "FROM units u JOIN unit_revisions r ON r.unit_id = u.id "
             "WHERE u.id = ?1 AND r.revision = CASE WHEN ?2 = 0 THEN u.revision ELSE ?2 END",
             &st, err)) != CORE_OK)
        return rc;
    if ((rc = bind_all(db, st, err, "ii", id, revision)) != CORE_OK ||
        (rc = srv_db_step_row(db, st, &found, err)) != CORE_OK)
        goto out;
    if (!found) {
        rc = revision
                 ? core_err_set(err, SRV_E_NOT_FOUND, "revision", "unit %lld has no revision %lld",
                                (long long)id, (long long)revision)
                 : core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist",
                                (long long)id);
        goto out;
    }
    out->id = id;
    out->revision = sqlite3_column_int64(st, 0);
    out->latest = sqlite3_column_int64(st, 1);
    out->name = srv_db_dup_col(st, 2);
    out->body = srv_db_dup_col(st, 3);
    srv_db_copy_col(st, 4, out->created_at, sizeof out->created_at);
    srv_db_copy_col(st, 5, out->updated_at, sizeof out->updated_at);
    if (!out->name || !out->body) {
        srv_unit_row_fini(out);
        rc = core_err_set(err, CORE_E_NOMEM, "srv_db_unit_get", "out of memory");
    }
out:
    hot_done(db, st);
    return rc;
}

core_code srv_db_unit_delete(sqlite3 *db, int64_t id, core_err *err)
{
    int changes = 0;
    core_code rc;
    if ((rc = srv_db_begin(db, err)) != CORE_OK)
        return rc;
    if ((rc = srv_db_exec_bound(db, &changes, err, "DELETE FROM units WHERE id = ?1", "i", id)) !=
        CORE_OK)
        goto out;
    if (changes == 0) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist", (long long)id);
        goto out;
    }
    rc = srv_db_commit(db, err);
out:
    if (rc != CORE_OK)
        srv_db_rollback(db);
    return rc;
}

core_code srv_db_unit_list(
    sqlite3 *db, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err)
{
    sqlite3_stmt *st = NULL;
    cJSON *arr = cJSON_CreateArray();
    core_code rc = CORE_OK;
    int s;
    *out = NULL;
    if (!arr)
        return core_err_set(err, CORE_E_NOMEM, "srv_db_unit_list", "out of memory");
    if ((rc = srv_db_prep_bound(
             db, &st, err,
             "SELECT id, name, revision, created_at, updated_at FROM units ORDER BY "
             "id LIMIT ?1 OFFSET ?2",
             "ii", limit, offset)) != CORE_OK)
        goto out;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = core_err_set(err, CORE_E_NOMEM, "srv_db_unit_list", "out of memory");
            goto out;
        }
        if (!cJSON_AddNumberToObject(o, "id", (double)sqlite3_column_int64(st, 0)) ||
            !cJSON_AddStringToObject(o, "name", (const char *)sqlite3_column_text(st, 1)) ||
            !cJSON_AddNumberToObject(o, "revision", (double)sqlite3_column_int64(st, 2)) ||
            !cJSON_AddStringToObject(o, "created_at", (const char *)sqlite3_column_text(st, 3)) ||
            !cJSON_AddStringToObject(o, "updated_at", (const char *)sqlite3_column_text(st, 4))) {
            rc = core_err_set(err, CORE_E_NOMEM, "srv_db_unit_list", "out of memory");
            goto out;
        }
    }
    if (s != SQLITE_DONE) {
        rc = srv_db_fail(db, err, "sqlite3_step");
        goto out;
    }
    rc = srv_db_unit_count(db, total, err);
out:
    sqlite3_finalize(st);
    if (rc == CORE_OK)
        *out = arr;
    else
        cJSON_Delete(arr);
    return rc;
}

core_code srv_db_unit_count(sqlite3 *db, int64_t *n, core_err *err)
{
    return srv_db_scalar(db, "SELECT count(*) FROM units", n, err);
}

/* ---- jobs ------------------------------------------------------------------------------ */

void srv_job_row_fini(srv_job_row *row)
{
    if (!row)
        return;
    free(row->request);
    free(row->error);
    row->request = row->error = NULL;
}

static cJSON *parse_doc(const char *text)
{
    if (!text)
        return NULL;
    return cJSON_ParseWithLengthOpts(text, strlen(text), NULL, 0);
}

static int add_time(cJSON *o, const char *key, const char *t)
{
    return t[0] ? cJSON_AddStringToObject(o, key, t) != NULL
                : cJSON_AddNullToObject(o, key) != NULL;
}

cJSON *srv_job_row_json(const srv_job_row *row)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *req = NULL, *e = NULL;
    if (!o)
        return NULL;
    if (!cJSON_AddNumberToObject(o, "id", (double)row->id) ||
        !cJSON_AddNumberToObject(o, "unit_id", (double)row->unit_id) ||
        !cJSON_AddNumberToObject(o, "unit_revision", (double)row->unit_revision) ||
        !cJSON_AddStringToObject(o, "type", row->type) ||
        !cJSON_AddStringToObject(o, "status", row->status) ||
        !cJSON_AddNumberToObject(o, "progress", row->progress) ||
        !add_time(o, "created_at", row->created_at) ||
        !add_time(o, "started_at", row->started_at) ||
        !add_time(o, "finished_at", row->finished_at) ||
        !cJSON_AddNumberToObject(o, "attempts", (double)row->attempts) ||
        !cJSON_AddBoolToObject(o, "cancel_requested", row->cancel_requested))
        goto fail;
    e = parse_doc(row->error);
    if (e) {
        if (!cJSON_AddItemToObject(o, "error", e))
            goto fail;
        e = NULL;
    } else if (!cJSON_AddNullToObject(o, "error")) {
        goto fail;
    }
    req = parse_doc(row->request);
    if (req) {
        if (!cJSON_AddItemToObject(o, "request", req))
            goto fail;
        req = NULL;
    }
    return o;
fail:
    cJSON_Delete(e);
    cJSON_Delete(req);
    cJSON_Delete(o);
    return NULL;
}

#define JOB_COLS                                                                                   \
    "id, unit_id, unit_revision, type, status, progress, created_at, started_at, finished_at, "    \
    "request, error, attempts, cancel_requested"

static core_code read_job(sqlite3_stmt *st, srv_job_row *out, core_err *err)
{
    memset(out, 0, sizeof *out);
    out->id = sqlite3_column_int64(st, 0);
    out->unit_id = sqlite3_column_int64(st, 1);
    out->unit_revision = sqlite3_column_int64(st, 2);
    srv_db_copy_col(st, 3, out->type, sizeof out->type);
    srv_db_copy_col(st, 4, out->status, sizeof out->status);
    out->progress = sqlite3_column_double(st, 5);
    srv_db_copy_col(st, 6, out->created_at, sizeof out->created_at);
    srv_db_copy_col(st, 7, out->started_at, sizeof out->started_at);
    srv_db_copy_col(st, 8, out->finished_at, sizeof out->finished_at);
    out->request = srv_db_dup_col(st, 9);
    out->error = srv_db_dup_col(st, 10);
    out->attempts = sqlite3_column_int64(st, 11);
    out->cancel_requested = sqlite3_column_int(st, 12);
    if (!out->request || (sqlite3_column_type(st, 10) != SQLITE_NULL && !out->error)) {
        srv_job_row_fini(out);
        return core_err_set(err, CORE_E_NOMEM, "srv_db_job", "out of memory");
    }
    return CORE_OK;
}

core_code srv_db_job_insert(sqlite3 *db,
                            int64_t unit_id,
                            int64_t rev,
                            const char *type,
                            const char *request,
                            int64_t *job_id,
                            core_err *err)
{
    char now[40];
    srv_log_now_rfc3339(now, sizeof now);
    core_code rc = srv_db_begin(db, err);
    if (rc != CORE_OK)
        return rc;
    /* no row when the unit revision vanished (a concurrent DELETE) */
    if ((rc = srv_db_insert_for_unit(db, unit_id, job_id, err,
                                     "INSERT INTO jobs (unit_id, unit_revision, type, request, "
                                     "status, progress, created_at) SELECT ?1, ?2, ?3, ?4, "
                                     "'queued', 0, ?5 FROM unit_revisions WHERE unit_id = ?1 AND "
                                     "revision = ?2",
                                     "iittt", unit_id, rev, type, request, now)) == CORE_OK)
        rc = srv_db_commit(db, err);
    if (rc != CORE_OK)
        srv_db_rollback(db);
    return rc;
}

core_code srv_db_job_get(sqlite3 *db, int64_t id, srv_job_row *out, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc;
    int found = 0;
    memset(out, 0, sizeof *out);
    if ((rc = hot_prep(db, HOT_JOB_GET, "SELECT " JOB_COLS " FROM jobs WHERE id = ?1", &st, err)) !=
        CORE_OK)
        return rc;
    if ((rc = bind_all(db, st, err, "i", id)) == CORE_OK &&
        (rc = srv_db_step_row(db, st, &found, err)) == CORE_OK)
        rc = found ? read_job(st, out, err)
                   : core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld does not exist",
                                  (long long)id);
    hot_done(db, st);
    return rc;
}

core_code srv_db_job_list(sqlite3 *db,
                          int64_t unit_id,
                          const char *status,
                          int64_t limit,
                          int64_t offset,
                          cJSON **out,
                          core_err *err)
{
    sqlite3_stmt *st = NULL;
    cJSON *arr = cJSON_CreateArray();
    core_code rc;
    int s;
    *out = NULL;
    if (!arr)
        return core_err_set(err, CORE_E_NOMEM, "srv_db_job_list", "out of memory");
    if ((rc = srv_db_prep_bound(db, &st, err,
                                "SELECT " JOB_COLS " FROM jobs WHERE (?1 = 0 OR unit_id = ?1) AND "
                                "(?2 IS NULL OR status = ?2) ORDER BY id DESC LIMIT ?3 OFFSET ?4",
                                "itii", unit_id, status, limit, offset)) != CORE_OK)
        goto out;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        srv_job_row row;
        cJSON *o;
        if ((rc = read_job(st, &row, err)) != CORE_OK)
            goto out;
        o = srv_job_row_json(&row);
        srv_job_row_fini(&row);
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = core_err_set(err, CORE_E_NOMEM, "srv_db_job_list", "out of memory");
            goto out;
        }
    }
    if (s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
out:
    sqlite3_finalize(st);
    if (rc == CORE_OK)
        *out = arr;
    else
        cJSON_Delete(arr);
    return rc;
}

core_code srv_db_job_latest(
    sqlite3 *db, int64_t unit_id, int64_t rev, const char *type, srv_job_row *out, core_err *err)
{
    sqlite3_stmt *st = NULL;
    int found = 0;
    core_code rc = srv_db_prep_bound(db, &st, err,
                                     "SELECT " JOB_COLS " FROM jobs WHERE unit_id = ?1 AND "
                                     "unit_revision = ?2 AND type = ?3 AND status != 'cancelled' "
                                     "ORDER BY id DESC LIMIT 1",
                                     "iit", unit_id, rev, type);
    if (rc == CORE_OK && (rc = srv_db_step_row(db, st, &found, err)) == CORE_OK)
        rc = found ? read_job(st, out, err)
                   : core_err_set(err, SRV_E_NOT_FOUND, "jid", "no %s job on this revision", type);
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_job_cancel(sqlite3 *db, int64_t id, int *outcome, core_err *err)
{
    char now[40];
    int changes = 0;
    core_code rc;
    srv_job_row row;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_db_begin(db, err)) != CORE_OK)
        return rc;
    if ((rc = srv_db_exec_bound(
             db, &changes, err,
             "UPDATE jobs SET status = 'cancelled', finished_at = ?2 WHERE id = ?1 "
             "AND status = 'queued'",
             "it", id, now)) != CORE_OK)
        goto out;
    if (changes) {
        *outcome = 1;
        rc = srv_db_commit(db, err);
        goto out;
    }
    if ((rc = srv_db_exec_bound(db, &changes, err,
                                "UPDATE jobs SET cancel_requested = 1 WHERE id = ?1 AND status = "
                                "'running'",
                                "i", id)) != CORE_OK)
        goto out;
    if (changes) {
        *outcome = 2;
        rc = srv_db_commit(db, err);
        goto out;
    }
    if ((rc = srv_db_job_get(db, id, &row, err)) != CORE_OK)
        goto out;
    srv_job_row_fini(&row);
    *outcome = 3;
    rc = srv_db_commit(db, err);
out:
    if (rc != CORE_OK)
        srv_db_rollback(db);
    return rc;
}

core_code srv_db_job_claim(sqlite3 *db, int64_t id, int *claimed, core_err *err)
{
    char now[40];
    srv_log_now_rfc3339(now, sizeof now);
    /* one statement is its own transaction: the WHERE makes the claim atomic */
    return srv_db_exec_bound(db, claimed, err,
                             "UPDATE jobs SET status = 'running', started_at = ?2, progress = 0, "
                             "attempts = attempts + 1 WHERE id = ?1 AND status = 'queued'",
                             "it", id, now);
}

core_code srv_db_job_inputs(sqlite3 *db,
                            int64_t id,
                            char **unit_body,
                            char **request,
                            char *type,
                            size_t type_size,
                            int *cancel_requested,
                            int64_t *attempts,
                            core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc;
    int found = 0;
    *unit_body = *request = NULL;
    if ((rc = srv_db_prep_bound(
             db, &st, err,
             "SELECT r.body, j.request, j.type, j.cancel_requested, j.attempts FROM jobs j JOIN "
             "unit_revisions r ON r.unit_id = j.unit_id AND r.revision = j.unit_revision "
             "WHERE j.id = ?1",
             "i", id)) != CORE_OK ||
        (rc = srv_db_step_row(db, st, &found, err)) != CORE_OK)
        goto out;
    if (!found) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld does not exist", (long long)id);
        goto out;
    }
    *unit_body = srv_db_dup_col(st, 0);
    *request = srv_db_dup_col(st, 1);
    srv_db_copy_col(st, 2, type, type_size);
    *cancel_requested = sqlite3_column_int(st, 3);
    *attempts = sqlite3_column_int64(st, 4);
    if (!*unit_body || !*request) {
        free(*unit_body);
        free(*request);
        *unit_body = *request = NULL;
        rc = core_err_set(err, CORE_E_NOMEM, "srv_db_job_inputs", "out of memory");
    }
out:
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_job_progress(sqlite3 *db, int64_t id, double progress, core_err *err)
{
    if (progress < 0)
        progress = 0;
    if (progress > 1)
        progress = 1;
    return srv_db_exec_bound(
        db, NULL, err,
        "UPDATE jobs SET progress = max(progress, ?2) WHERE id = ?1 AND status = "
        "'running'",
        "id", id, progress);
}

core_code srv_db_job_requeue(sqlite3 *db, int64_t id, core_err *err)
{
    return srv_db_exec_bound(
        db, NULL, err,
        "UPDATE jobs SET status = 'queued', started_at = NULL, progress = 0 WHERE id "
        "= ?1 AND status = 'running'",
        "i", id);
}

static core_code finish_job(sqlite3 *db,
                            int64_t id,
                            const char *status,
                            const char *result_json,
                            const char *csv,
                            const char *error_json,
                            core_err *err)
{
    char now[40];
    int changes = 0;
    core_code rc;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_db_begin(db, err)) != CORE_OK)
        return rc;
    if ((rc = srv_db_exec_bound(
             db, &changes, err,
             "UPDATE jobs SET status = ?2, finished_at = ?3, progress = CASE WHEN ?2 "
             "= 'succeeded' THEN 1 ELSE progress END, error = ?4 WHERE id = ?1 AND "
             "status = 'running'",
             "ittt", id, status, now, error_json)) != CORE_OK)
        goto out;
    if (changes == 0) {
        /* the job was deleted with its unit meanwhile: nothing to store */
        rc = core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld is gone", (long long)id);
        goto out;
    }
    if (result_json &&
        (rc = srv_db_exec_bound(
             db, NULL, err,
             "INSERT OR REPLACE INTO results (job_id, body, csv) VALUES (?1, ?2, ?3)", "itt", id,
             result_json, csv)) != CORE_OK)
        goto out;
    rc = srv_db_commit(db, err);
out:
    if (rc != CORE_OK)
        srv_db_rollback(db);
    return rc;
}

core_code srv_db_job_finish(sqlite3 *db,
                            int64_t id,
                            const char *status,
                            const char *result_json,
                            const char *error_json,
                            core_err *err)
{
    return finish_job(db, id, status, result_json, NULL, error_json, err);
}

core_code
srv_db_job_succeed(sqlite3 *db, int64_t id, const char *result_json, const char *csv, core_err *err)
{
    return finish_job(db, id, "succeeded", result_json, csv, NULL, err);
}

core_code srv_db_job_recover(sqlite3 *db, int64_t **ids, size_t *n, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc;
    *ids = NULL;
    *n = 0;
    if ((rc = srv_db_begin(db, err)) != CORE_OK)
        return rc;
    if ((rc = srv_db_exec(db,
                          "UPDATE jobs SET status = 'queued', started_at = NULL, progress = 0 "
                          "WHERE status = 'running'",
                          err)) != CORE_OK ||
        (rc = srv_db_prep(db, "SELECT id FROM jobs WHERE status = 'queued' ORDER BY id", &st,
                          err)) != CORE_OK ||
        (rc = collect_ids(db, st, ids, n, err)) != CORE_OK)
        goto out;
    sqlite3_finalize(st);
    st = NULL;
    rc = srv_db_commit(db, err);
out:
    sqlite3_finalize(st);
    if (rc != CORE_OK) {
        srv_db_rollback(db);
        free(*ids);
        *ids = NULL;
        *n = 0;
    }
    return rc;
}

core_code srv_db_result_get(sqlite3 *db, int64_t job_id, char **body, size_t *len, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc;
    int found = 0;
    *body = NULL;
    if ((rc = srv_db_prep_bound(db, &st, err, "SELECT body FROM results WHERE job_id = ?1", "i",
                                job_id)) != CORE_OK ||
        (rc = srv_db_step_row(db, st, &found, err)) != CORE_OK)
        goto out;
    if (!found) {
        rc = core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld has no result", (long long)job_id);
        goto out;
    }
    *body = srv_db_dup_col(st, 0);
    if (!*body)
        rc = core_err_set(err, CORE_E_NOMEM, "srv_db_result_get", "out of memory");
    else if (len)
        *len = strlen(*body);
out:
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_result_csv(sqlite3 *db, int64_t job_id, char **csv, size_t *len, core_err *err)
{
    sqlite3_stmt *st = NULL;
    int found = 0;
    *csv = NULL;
    core_code rc = srv_db_prep_bound(
        db, &st, err, "SELECT csv FROM results WHERE job_id = ?1 AND csv IS NOT NULL", "i", job_id);
    if (rc == CORE_OK && (rc = srv_db_step_row(db, st, &found, err)) == CORE_OK) {
        if (!found)
            rc = core_err_set(err, SRV_E_NOT_FOUND, "jid", "job %lld has no stored table",
                              (long long)job_id);
        else if (!(*csv = srv_db_dup_col(st, 0)))
            rc = core_err_set(err, CORE_E_NOMEM, "srv_db_result_csv", "out of memory");
        else
            *len = strlen(*csv);
    }
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_job_counts(sqlite3 *db, int64_t counts[5], core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc;
    int s;
    for (int i = 0; i < 5; i++)
        counts[i] = 0;
    if ((rc = srv_db_prep(db, "SELECT status, count(*) FROM jobs GROUP BY status", &st, err)) !=
        CORE_OK)
        return rc;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        const char *name = (const char *)sqlite3_column_text(st, 0);
        for (int i = 0; i < 5; i++)
            if (name && strcmp(name, srv_job_states[i]) == 0)
                counts[i] = sqlite3_column_int64(st, 1);
    }
    if (s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
    sqlite3_finalize(st);
    return rc;
}

core_code
srv_db_unit_running_jobs(sqlite3 *db, int64_t unit_id, int64_t **ids, size_t *n, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc;
    *ids = NULL;
    *n = 0;
    if ((rc = srv_db_prep_bound(db, &st, err,
                                "SELECT id FROM jobs WHERE unit_id = ?1 AND status = "
                                "'running'",
                                "i", unit_id)) == CORE_OK)
        rc = collect_ids(db, st, ids, n, err);
    sqlite3_finalize(st);
    if (rc != CORE_OK) {
        free(*ids);
        *ids = NULL;
        *n = 0;
    }
    return rc;
}

core_code srv_db_job_active(sqlite3 *db, int64_t **ids, int **running, size_t *n, core_err *err)
{
    sqlite3_stmt *st = NULL;
    size_t cap = 0;
    core_code rc;
    int s;
    *ids = NULL;
    *running = NULL;
    *n = 0;
    if ((rc = srv_db_prep(db,
                          "SELECT id, status = 'running' FROM jobs WHERE status IN ('queued', "
                          "'running') ORDER BY id",
                          &st, err)) != CORE_OK)
        return rc;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        if (*n == cap) {
            size_t ncap = cap ? cap * 2 : 64;
            int64_t *ni = realloc(*ids, ncap * sizeof *ni);
            if (ni)
                *ids = ni;
            int *nr = ni ? realloc(*running, ncap * sizeof *nr) : NULL;
            if (!nr) {
                rc = core_err_set(err, CORE_E_NOMEM, "srv_db_job_active", "out of memory");
                break;
            }
            *running = nr;
            cap = ncap;
        }
        (*ids)[*n] = sqlite3_column_int64(st, 0);
        (*running)[(*n)++] = sqlite3_column_int(st, 1);
    }
    if (rc == CORE_OK && s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
    sqlite3_finalize(st);
    if (rc != CORE_OK) {
        free(*ids);
        free(*running);
        *ids = NULL;
        *running = NULL;
        *n = 0;
    }
    return rc;
}

core_code srv_db_unit_exists(sqlite3 *db, int64_t id, core_err *err)
{
    sqlite3_stmt *st = NULL;
    int found = 0;
    core_code rc = srv_db_prep_bound(db, &st, err, "SELECT 1 FROM units WHERE id = ?1", "i", id);
    if (rc == CORE_OK && (rc = srv_db_step_row(db, st, &found, err)) == CORE_OK && !found)
        rc = core_err_set(err, SRV_E_NOT_FOUND, "id", "unit %lld does not exist", (long long)id);
    sqlite3_finalize(st);
    return rc;
}

/* server/db_auth.c — the SQL of access control (server/auth.h): tokens, audit rows, the list
 * totals and created_by (migrations/0003_auth.sql).
 *
 * Why BLAKE2b (crypto_generichash) and not crypto_pwhash_str: a token is 256 random bits, not
 * a password a person chose, so there is no dictionary to slow down — a preimage search over
 * 2^256 is out of reach at any hash speed. A memory-hard password hash would cost every API
 * request ~0.1 s and 64 MiB (an easy denial of service) and buys nothing here. The lookup
 * compares the presented hash with every stored one by sodium_memcmp (constant time) and never
 * stops early, so neither which byte differs nor which row matched shows in the timing. */
#include <sodium.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "server/auth.h"
#include "server/db_int.h"
#include "server/log.h"
#include "server/store_int.h"

#define HASH_BYTES crypto_generichash_BYTES /* 32 */

void srv_token_hash(const char *secret, unsigned char out[SRV_TOKEN_HASH])
{
    crypto_generichash(out, HASH_BYTES, (const unsigned char *)secret, strlen(secret), NULL, 0);
}

core_code srv_db_tokens_exist(sqlite3 *db, int *exist, core_err *err)
{
    int64_t n = 0;
    core_code rc = srv_db_scalar(db, "SELECT EXISTS (SELECT 1 FROM tokens)", &n, err);
    *exist = rc == CORE_OK && n != 0;
    return rc;
}

static int name_ok(const char *name)
{
    size_t n = name ? strlen(name) : 0;
    if (n == 0 || n > SRV_TOKEN_NAME)
        return 0;
    for (size_t i = 0; i < n; i++) {
        char c = name[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '.' || c == '_' || c == '-'))
            return 0;
    }
    return 1;
}

/* RFC 3339 UTC (seconds) of now + days. */
static void time_plus_days(int64_t days, char *buf, size_t size)
{
    time_t t = time(NULL) + (time_t)days * 86400;
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, size, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

core_code srv_token_mint(const char *name,
                         const char *role,
                         int64_t expires_days,
                         char secret[SRV_TOKEN_TEXT],
                         unsigned char hash[SRV_TOKEN_HASH],
                         char expires[40],
                         core_err *err)
{
    unsigned char raw[SRV_TOKEN_BYTES];
    if (!name_ok(name))
        return core_err_set(err, CORE_E_INVALID, "/name",
                            "a token name is 1 to %d characters of A-Z a-z 0-9 . _ -",
                            SRV_TOKEN_NAME);
    if (srv_role_parse(role) == SRV_ROLE_NONE)
        return core_err_set(err, CORE_E_INVALID, "/role",
                            "role must be one of viewer, engineer, admin");
    if (expires_days < 0 || expires_days > SRV_AUTH_EXPIRES_DAYS_MAX)
        return core_err_set(err, CORE_E_INVALID, "/expires_days",
                            "expires_days must be an integer in [1, %d] (0 or absent: never)",
                            SRV_AUTH_EXPIRES_DAYS_MAX);
    randombytes_buf(raw, sizeof raw);
    memcpy(secret, SRV_TOKEN_PREFIX, strlen(SRV_TOKEN_PREFIX));
    sodium_bin2hex(secret + strlen(SRV_TOKEN_PREFIX), 2 * SRV_TOKEN_BYTES + 1, raw, sizeof raw);
    sodium_memzero(raw, sizeof raw);
    srv_token_hash(secret, hash);
    expires[0] = '\0';
    if (expires_days > 0)
        time_plus_days(expires_days, expires, 40);
    return CORE_OK;
}

core_code srv_db_token_create(sqlite3 *db,
                              const char *name,
                              const char *role,
                              int64_t expires_days,
                              const char *created_by,
                              char secret[SRV_TOKEN_TEXT],
                              core_err *err)
{
    unsigned char hash[HASH_BYTES];
    char now[40], expires[40];
    sqlite3_stmt *st = NULL;
    int s;
    core_code rc = srv_token_mint(name, role, expires_days, secret, hash, expires, err);
    if (rc != CORE_OK)
        return rc;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_db_prep_bound(db, &st, err,
                                "INSERT INTO tokens (name, role, hash, created_at, created_by, "
                                "expires_at) VALUES (?1, ?2, ?6, ?3, ?4, ?5)",
                                "ttttt", name, role, now, created_by,
                                expires[0] ? expires : NULL)) != CORE_OK)
        return rc;
    /* the hash is a BLOB: bound here rather than through the text formats */
    if (sqlite3_bind_blob(st, 6, hash, sizeof hash, SQLITE_TRANSIENT) != SQLITE_OK) {
        rc = srv_db_fail(db, err, "sqlite3_bind_blob");
        goto out;
    }
    s = sqlite3_step(st);
    if (s == SQLITE_CONSTRAINT)
        rc = core_err_set(err, SRV_E_CONFLICT, "/name", "a token named %s exists already", name);
    else if (s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
out:
    sqlite3_finalize(st);
    if (rc != CORE_OK)
        sodium_memzero(secret, SRV_TOKEN_TEXT);
    return rc;
}

/* Add column i as a string member, or null when the column is NULL. */
static int add_col(cJSON *o, const char *key, sqlite3_stmt *st, int i)
{
    const unsigned char *t = sqlite3_column_text(st, i);
    return t ? cJSON_AddStringToObject(o, key, (const char *)t) != NULL
             : cJSON_AddNullToObject(o, key) != NULL;
}

/* Run a paged SELECT whose columns are all text (but for the integer ones named in ints)
 * into an array of objects with the member names keys; then *total from count_sql. */
static core_code list_rows(sqlite3 *db,
                           sqlite3_stmt *st,
                           const char *const *keys,
                           size_t n_keys,
                           const char *ints,
                           cJSON **out,
                           core_err *err)
{
    cJSON *arr = cJSON_CreateArray();
    core_code rc = CORE_OK;
    int s;
    *out = NULL;
    if (!arr)
        return core_err_set(err, CORE_E_NOMEM, "list_rows", "out of memory");
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        cJSON *o = cJSON_CreateObject();
        int ok = o != NULL;
        if (ok && !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            ok = 0;
        }
        for (size_t i = 0; ok && i < n_keys; i++)
            ok = ints[i] == 'i' ? cJSON_AddNumberToObject(
                                      o, keys[i], (double)sqlite3_column_int64(st, (int)i)) != NULL
                                : add_col(o, keys[i], st, (int)i);
        if (!ok) {
            cJSON_Delete(arr);
            return core_err_set(err, CORE_E_NOMEM, "list_rows", "out of memory");
        }
    }
    if (s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
    if (rc == CORE_OK)
        *out = arr;
    else
        cJSON_Delete(arr);
    return rc;
}

static core_code count_rows(sqlite3 *db, sqlite3_stmt *st, int64_t *total, core_err *err)
{
    core_code rc = CORE_OK;
    if (!st)
        return SRV_E_DB;
    if (sqlite3_step(st) != SQLITE_ROW)
        rc = srv_db_fail(db, err, "sqlite3_step");
    else
        *total = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_token_list(
    sqlite3 *db, int64_t limit, int64_t offset, cJSON **out, int64_t *total, core_err *err)
{
    static const char *const keys[] = {"name",       "role",      "created_at", "created_by",
                                       "expires_at", "last_used", "revoked_at"};
    sqlite3_stmt *st = NULL;
    core_code rc;
    *out = NULL;
    if ((rc = srv_db_prep_bound(db, &st, err,
                                "SELECT name, role, created_at, created_by, expires_at, last_used, "
                                "revoked_at FROM tokens ORDER BY name LIMIT ?1 OFFSET ?2",
                                "ii", limit, offset)) != CORE_OK)
        return rc;
    rc = list_rows(db, st, keys, 7, "ttttttt", out, err);
    sqlite3_finalize(st);
    st = NULL;
    if (rc == CORE_OK && srv_db_prep(db, "SELECT count(*) FROM tokens", &st, err) == CORE_OK)
        rc = count_rows(db, st, total, err);
    else if (rc == CORE_OK)
        rc = SRV_E_DB;
    if (rc != CORE_OK) {
        cJSON_Delete(*out);
        *out = NULL;
    }
    return rc;
}

core_code srv_db_token_revoke(sqlite3 *db, const char *name, core_err *err)
{
    char now[40];
    int changes = 0;
    core_code rc;
    srv_log_now_rfc3339(now, sizeof now);
    if ((rc = srv_db_exec_bound(db, &changes, err,
                                "UPDATE tokens SET revoked_at = ?2 WHERE name = ?1 AND "
                                "revoked_at IS NULL",
                                "tt", name, now)) != CORE_OK)
        return rc;
    if (!changes)
        return core_err_set(err, SRV_E_NOT_FOUND, "name", "no active token named %.64s", name);
    return CORE_OK;
}

core_code srv_db_token_check(sqlite3 *db,
                             const char *secret,
                             char name[SRV_TOKEN_NAME + 1],
                             srv_role *role,
                             const char **why,
                             core_err *err)
{
    unsigned char want[HASH_BYTES];
    char now[40], found_name[SRV_TOKEN_NAME + 1] = "", found_role[16] = "";
    char expires[40] = "", revoked[40] = "", last_used[40] = "";
    sqlite3_stmt *st = NULL;
    core_code rc;
    int s, hit = 0;
    *role = SRV_ROLE_NONE;
    *why = "unknown token";
    name[0] = '\0';
    srv_token_hash(secret, want);
    if ((rc = srv_db_prep(db,
                          "SELECT name, role, hash, expires_at, revoked_at, last_used FROM tokens",
                          &st, err)) != CORE_OK)
        return rc;
    while ((s = sqlite3_step(st)) == SQLITE_ROW) {
        const void *h = sqlite3_column_blob(st, 2);
        int match = h && sqlite3_column_bytes(st, 2) == HASH_BYTES &&
                    sodium_memcmp(h, want, HASH_BYTES) == 0;
        if (match && !hit) {
            hit = 1;
            srv_db_copy_col(st, 0, found_name, sizeof found_name);
            srv_db_copy_col(st, 1, found_role, sizeof found_role);
            srv_db_copy_col(st, 3, expires, sizeof expires);
            srv_db_copy_col(st, 4, revoked, sizeof revoked);
            srv_db_copy_col(st, 5, last_used, sizeof last_used);
        }
    }
    if (s != SQLITE_DONE)
        rc = srv_db_fail(db, err, "sqlite3_step");
    sqlite3_finalize(st);
    if (rc != CORE_OK || !hit)
        return rc;
    snprintf(name, SRV_TOKEN_NAME + 1, "%s", found_name);
    if (srv_token_verdict(found_role, expires, revoked, last_used, role, why, now)) {
        core_err e;
        core_err_clear(&e);
        if (srv_db_exec_bound(db, NULL, &e, "UPDATE tokens SET last_used = ?2 WHERE name = ?1",
                              "tt", found_name, now) != CORE_OK)
            srv_log_msg("warn", "token %s: last_used not recorded: %s", found_name, e.detail);
    }
    return CORE_OK;
}

int srv_token_verdict(const char *found_role,
                      const char *expires,
                      const char *revoked,
                      const char *last_used,
                      srv_role *role,
                      const char **why,
                      char now[40])
{
    srv_log_now_rfc3339(now, 40);
    if (revoked[0]) {
        *why = "the token was revoked";
        return 0;
    }
    /* both are RFC 3339 UTC text of the same shape up to the seconds: compare as text */
    if (expires[0] && strncmp(now, expires, 19) >= 0) {
        *why = "the token has expired";
        return 0;
    }
    *role = srv_role_parse(found_role);
    *why = NULL;
    /* last_used at most every SRV_AUTH_TOUCH_S: a read-only client writes rarely */
    time_t t = time(NULL) - SRV_AUTH_TOUCH_S;
    struct tm tm;
    char cut[40];
    gmtime_r(&t, &tm);
    strftime(cut, sizeof cut, "%Y-%m-%dT%H:%M:%S", &tm);
    return !last_used[0] || strncmp(last_used, cut, 19) < 0;
}

core_code srv_db_audit_insert(sqlite3 *db, const srv_audit_row *row, core_err *err)
{
    char now[40];
    srv_log_now_rfc3339(now, sizeof now);
    return srv_db_exec_bound(db, NULL, err,
                             "INSERT INTO audit (time, token, role, remote, method, path, status, "
                             "request_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
                             "ttttttit", now, row->token, row->role, row->remote, row->method,
                             row->path, (int64_t)row->status, row->request_id);
}

core_code srv_db_audit_list(sqlite3 *db,
                            const char *since,
                            int64_t limit,
                            int64_t offset,
                            cJSON **out,
                            int64_t *total,
                            core_err *err)
{
    static const char *const keys[] = {"id",     "time", "token",  "role",      "remote",
                                       "method", "path", "status", "request_id"};
    sqlite3_stmt *st = NULL;
    core_code rc;
    *out = NULL;
    if ((rc = srv_db_prep_bound(db, &st, err,
                                "SELECT id, time, token, role, remote, method, path, status, "
                                "request_id FROM audit WHERE (?1 IS NULL OR time >= ?1) ORDER BY "
                                "id LIMIT ?2 OFFSET ?3",
                                "tii", since, limit, offset)) != CORE_OK)
        return rc;
    rc = list_rows(db, st, keys, 9, "ittttttit", out, err);
    sqlite3_finalize(st);
    st = NULL;
    if (rc == CORE_OK &&
        (rc = srv_db_prep_bound(db, &st, err,
                                "SELECT count(*) FROM audit WHERE (?1 IS NULL OR time >= ?1)", "t",
                                since)) == CORE_OK)
        rc = count_rows(db, st, total, err);
    if (rc != CORE_OK) {
        cJSON_Delete(*out);
        *out = NULL;
    }
    return rc;
}

core_code
srv_db_job_total(sqlite3 *db, int64_t unit_id, const char *status, int64_t *total, core_err *err)
{
    sqlite3_stmt *st = NULL;
    core_code rc = srv_db_prep_bound(db, &st, err,
                                     "SELECT count(*) FROM jobs WHERE (?1 = 0 OR unit_id = ?1) AND "
                                     "(?2 IS NULL OR status = ?2)",
                                     "it", unit_id, status);
    return rc == CORE_OK ? count_rows(db, st, total, err) : rc;
}

/* The tables created_by is kept on (names are never taken from a request). */
static const char *table_sql(const char *table, int update)
{
    if (strcmp(table, "units") == 0)
        return update ? "UPDATE units SET created_by = ?2 WHERE id = ?1"
                      : "SELECT created_by FROM units WHERE id = ?1";
    if (strcmp(table, "jobs") == 0)
        return update ? "UPDATE jobs SET created_by = ?2 WHERE id = ?1"
                      : "SELECT created_by FROM jobs WHERE id = ?1";
    if (strcmp(table, "measurements") == 0)
        return update ? "UPDATE measurements SET created_by = ?2 WHERE id = ?1"
                      : "SELECT created_by FROM measurements WHERE id = ?1";
    return NULL;
}

core_code
srv_db_created_by(sqlite3 *db, const char *table, int64_t id, char *out, size_t size, core_err *err)
{
    const char *sql = table_sql(table, 0);
    sqlite3_stmt *st = NULL;
    core_code rc;
    int found = 0;
    out[0] = '\0';
    if (!sql)
        return core_err_set(err, CORE_E_INTERNAL, "srv_db_created_by", "no such table");
    if ((rc = srv_db_prep_bound(db, &st, err, sql, "i", id)) != CORE_OK)
        return rc;
    if ((rc = srv_db_step_row(db, st, &found, err)) == CORE_OK && found)
        srv_db_copy_col(st, 0, out, size);
    sqlite3_finalize(st);
    return rc;
}

core_code srv_db_stamp(sqlite3 *db, const char *table, int64_t id, const char *name, core_err *err)
{
    const char *sql = table_sql(table, 1);
    if (!sql)
        return core_err_set(err, CORE_E_INTERNAL, "srv_db_stamp", "no such table");
    return srv_db_exec_bound(db, NULL, err, sql, "it", id, name);
}

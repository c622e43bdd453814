/* tests/server/test_db.c — migrations on :memory: (STYLE D2) and the store's transactions
 * (server/db.c). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "server/db.h"
#include "tests/t.h"

static sqlite3 *fresh_db(void)
{
    char dir[1024];
    core_err err;
    int applied = -1;
    sqlite3 *db = srv_db_open(":memory:", &err);
    if (!db)
        return NULL;
    snprintf(dir, sizeof dir, "%s/migrations", t_srcdir());
    core_err_clear(&err);
    if (srv_db_migrate(db, dir, &applied, &err) != CORE_OK || applied < 1) {
        printf("migrate: %s\n", err.detail);
        srv_db_close(db);
        return NULL;
    }
    return db;
}

static int64_t scalar(sqlite3 *db, const char *sql)
{
    sqlite3_stmt *st = NULL;
    int64_t v = -1;
    if (sqlite3_prepare_v2(db, sql, -1, &st, NULL) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
        v = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return v;
}

T_TEST(srv_db_migrations_apply_once)
{
    char dir[1024];
    core_err err;
    int applied = -1;
    sqlite3 *db = fresh_db();
    T_CHECK(db != NULL);
    if (!db)
        return;
    T_CHECK(scalar(db, "PRAGMA user_version") >= 1);
    T_CHECK_EQ(scalar(db, "PRAGMA foreign_keys"), 1);
    T_CHECK_EQ(scalar(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                          "('units', 'unit_revisions', 'jobs', 'results', 'measurements')"),
               5);
    snprintf(dir, sizeof dir, "%s/migrations", t_srcdir());
    T_CHECK_EQ(srv_db_migrate(db, dir, &applied, NULL), CORE_OK);
    T_CHECK_EQ(applied, 0);
    core_err_clear(&err);
    T_CHECK_EQ(srv_db_migrate(db, "/nonexistent/migrations", NULL, &err), SRV_E_IO);
    srv_db_close(db);
}

T_TEST(srv_db_unit_revisions_and_cascade)
{
    sqlite3 *db = fresh_db();
    int64_t id = 0, rev = 0, jid = 0, n = -1;
    srv_unit_row row;
    core_err err;
    cJSON *list = NULL;
    T_CHECK(db != NULL);
    if (!db)
        return;
    T_CHECK_EQ(srv_db_unit_insert(db, "Kaplan 7", "{\"name\":\"Kaplan 7\"}", &id, NULL), CORE_OK);
    T_CHECK(id > 0);
    T_CHECK_EQ(srv_db_unit_update(db, id, "Kaplan 7b", "{\"name\":\"Kaplan 7b\"}", &rev, NULL),
               CORE_OK);
    T_CHECK_EQ(rev, 2);
    T_CHECK_EQ(srv_db_unit_get(db, id, 1, &row, NULL), CORE_OK);
    T_CHECK_STR(row.name, "Kaplan 7");
    T_CHECK_EQ(row.latest, 2);
    srv_unit_row_fini(&row);
    T_CHECK_EQ(srv_db_unit_get(db, id, 0, &row, NULL), CORE_OK);
    T_CHECK_STR(row.body, "{\"name\":\"Kaplan 7b\"}");
    T_CHECK_EQ(row.revision, 2);
    srv_unit_row_fini(&row);
    core_err_clear(&err);
    T_CHECK_EQ(srv_db_unit_get(db, id, 3, &row, &err), SRV_E_NOT_FOUND);
    T_CHECK_EQ(srv_db_unit_update(db, id + 40, "x", "{}", &rev, NULL), SRV_E_NOT_FOUND);
    T_CHECK_EQ(srv_db_unit_list(db, 10, 0, &list, &n, NULL), CORE_OK);
    T_CHECK_EQ(cJSON_GetArraySize(list), 1);
    T_CHECK_EQ(n, 1);
    cJSON_Delete(list);

    T_CHECK_EQ(srv_db_job_insert(db, id, 1, "modal", "{\"type\":\"modal\"}", &jid, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_job_insert(db, id, 7, "modal", "{}", &rev, NULL), SRV_E_NOT_FOUND);
    T_CHECK_EQ(scalar(db, "SELECT count(*) FROM jobs"), 1);
    int claimed = 0;
    T_CHECK_EQ(srv_db_job_claim(db, jid, &claimed, NULL), CORE_OK);
    T_CHECK_EQ(claimed, 1);
    T_CHECK_EQ(srv_db_job_claim(db, jid, &claimed, NULL), CORE_OK);
    T_CHECK_EQ(claimed, 0); /* atomic: the second claim loses */
    T_CHECK_EQ(srv_db_job_finish(db, jid, "succeeded", "{\"speed_rpm\":150}", NULL, NULL), CORE_OK);
    T_CHECK_EQ(scalar(db, "SELECT count(*) FROM results"), 1);
    T_CHECK_EQ(srv_db_unit_delete(db, id, NULL), CORE_OK);
    T_CHECK_EQ(scalar(db, "SELECT count(*) FROM jobs"), 0);
    T_CHECK_EQ(scalar(db, "SELECT count(*) FROM results"), 0);
    T_CHECK_EQ(scalar(db, "SELECT count(*) FROM unit_revisions"), 0);
    T_CHECK_EQ(srv_db_unit_delete(db, id, NULL), SRV_E_NOT_FOUND);
    srv_db_close(db);
}

T_TEST(srv_db_job_cancel_and_recover)
{
    sqlite3 *db = fresh_db();
    int64_t id = 0, j1 = 0, j2 = 0, j3 = 0, *ids = NULL;
    size_t n = 0;
    int outcome = 0, claimed = 0;
    srv_job_row row;
    T_CHECK(db != NULL);
    if (!db)
        return;
    T_CHECK_EQ(srv_db_unit_insert(db, "u", "{}", &id, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_job_insert(db, id, 1, "modal", "{}", &j1, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_job_insert(db, id, 1, "modal", "{}", &j2, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_job_insert(db, id, 1, "campbell", "{}", &j3, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_job_cancel(db, j1, &outcome, NULL), CORE_OK);
    T_CHECK_EQ(outcome, 1);
    T_CHECK_EQ(srv_db_job_claim(db, j2, &claimed, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_job_progress(db, j2, 0.4375, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_job_cancel(db, j2, &outcome, NULL), CORE_OK);
    T_CHECK_EQ(outcome, 2);
    T_CHECK_EQ(srv_db_job_cancel(db, j1, &outcome, NULL), CORE_OK);
    T_CHECK_EQ(outcome, 3);
    T_CHECK_EQ(srv_db_job_cancel(db, j3 + 100, &outcome, NULL), SRV_E_NOT_FOUND);
    T_CHECK_EQ(srv_db_job_get(db, j2, &row, NULL), CORE_OK);
    T_CHECK_STR(row.status, "running");
    T_CHECK_REL(row.progress, 0.4375, 1e-15);
    T_CHECK_EQ(row.cancel_requested, 1);
    srv_job_row_fini(&row);
    /* a crash: the running job goes back to queued, both queued jobs are listed in order */
    T_CHECK_EQ(srv_db_job_recover(db, &ids, &n, NULL), CORE_OK);
    T_CHECK_EQ(n, 2);
    if (n == 2) {
        T_CHECK_EQ(ids[0], j2);
        T_CHECK_EQ(ids[1], j3);
    }
    free(ids);
    T_CHECK_EQ(srv_db_job_get(db, j2, &row, NULL), CORE_OK);
    T_CHECK_STR(row.status, "queued");
    T_CHECK_EQ(row.attempts, 1);
    srv_job_row_fini(&row);
    int64_t counts[5];
    T_CHECK_EQ(srv_db_job_counts(db, counts, NULL), CORE_OK);
    T_CHECK_EQ(counts[0], 2);
    T_CHECK_EQ(counts[4], 1);
    T_CHECK_EQ(srv_db_ping(db, NULL), CORE_OK);
    srv_db_close(db);
}

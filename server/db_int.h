/* server/db_int.h — the statement helpers the server's SQL files share (server/db.c,
 * server/db_measurements.c). Only those files include it: handlers call srv_db_* of db.h and
 * measurements.h, never SQL. Every helper reports SQLite failures as SRV_E_DB with a copy of
 * sqlite3_errmsg (STYLE E3). */
#ifndef SRV_DB_INT_H
#define SRV_DB_INT_H

#include <stddef.h>
#include <stdint.h>

#include <sqlite3.h>

#include "core/err.h"

/* SRV_E_DB with db's current error message (where = the failing call). */
core_code srv_db_fail(sqlite3 *db, core_err *err, const char *where);

/* Column i of the current row as text: copied into dst (size bytes, "" for NULL), or as a new
 * malloc'd string (NULL for NULL or out of memory). */
void srv_db_copy_col(sqlite3_stmt *st, int i, char *dst, size_t size);
char *srv_db_dup_col(sqlite3_stmt *st, int i);

/* sqlite3_exec of parameter-free sql (schema, BEGIN/COMMIT). */
core_code srv_db_exec(sqlite3 *db, const char *sql, core_err *err);
/* BEGIN IMMEDIATE / COMMIT / ROLLBACK (rollback ignores "no transaction is active"). */
core_code srv_db_begin(sqlite3 *db, core_err *err);
core_code srv_db_commit(sqlite3 *db, core_err *err);
void srv_db_rollback(sqlite3 *db);

/* Prepare sql (*st NULL on failure). */
core_code srv_db_prep(sqlite3 *db, const char *sql, sqlite3_stmt **st, core_err *err);
/* Bind text s (NULL binds NULL) to parameter i; the SQLite code. */
int srv_db_bind_text(sqlite3_stmt *st, int i, const char *s);
/* Step st once, expecting SQLITE_DONE. */
core_code srv_db_step_done(sqlite3 *db, sqlite3_stmt *st, core_err *err);
/* The one integer the single-row, single-column query sql returns, into *out. */
core_code srv_db_scalar(sqlite3 *db, const char *sql, int64_t *out, core_err *err);

/* The bound forms: fmt has one letter per parameter ?1, ?2, ... in order — 'i' int64_t,
 * 't' const char * (NULL binds NULL), 'd' double — and the arguments follow it. Pass int64_t
 * exactly (cast counts and sizes). */
/* Prepare and bind; *st NULL on failure. */
core_code srv_db_prep_bound(
    sqlite3 *db, sqlite3_stmt **st, core_err *err, const char *sql, const char *fmt, ...);
/* A statement that returns no rows: prepare, bind, step, finalize. *changes (may be NULL)
 * gets sqlite3_changes. */
core_code
srv_db_exec_bound(sqlite3 *db, int *changes, core_err *err, const char *sql, const char *fmt, ...);
/* An INSERT ... SELECT ... WHERE <unit unit_id exists> (no transaction of its own): no row
 * inserted (a concurrent DELETE of the unit) is SRV_E_NOT_FOUND "unit N does not exist";
 * else *id gets the new row id. */
core_code srv_db_insert_for_unit(sqlite3 *db,
                                 int64_t unit_id,
                                 int64_t *id,
                                 core_err *err,
                                 const char *sql,
                                 const char *fmt,
                                 ...);

/* Step a statement expected to give at most one row: CORE_OK with *found = 1 (the row is
 * ready to read) or 0 (no row), else the SQLite error. */
core_code srv_db_step_row(sqlite3 *db, sqlite3_stmt *st, int *found, core_err *err);

#endif

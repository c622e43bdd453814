/* tests/server/pg_cluster.h — a throw-away PostgreSQL cluster for the server tests (issue 14):
 * initdb in a fresh directory under /tmp, postgres on a Unix socket in that directory (no TCP
 * port), database "hydrorotor", removed at the end. The work is done by scripts/pg_cluster.sh
 * (one set of settings for C tests, benchmark and shell; its header says which and why), found
 * under HYDROROTOR_SRCDIR.
 *
 * Clean-up survives a crashed test: pgc_start forks a guard process that holds the read end of
 * a pipe whose write end only this process has (close-on-exec); when this process closes it
 * (pgc_destroy) or dies in any way (abort, SIGKILL), the guard stops postgres (-m immediate)
 * and removes the directory. */
#ifndef TESTS_SERVER_PG_CLUSTER_H
#define TESTS_SERVER_PG_CLUSTER_H

#include <stddef.h>
#include <sys/types.h>

typedef struct pgc_cluster {
    char dir[128]; /* the cluster's directory: data/, the socket, server.log */
    char url[256]; /* postgresql:///hydrorotor?host=DIR&user=hydrorotor */
    pid_t guard;   /* the clean-up guard (0: none) */
    int guard_fd;  /* write end of the guard's pipe (-1: none) */
} pgc_cluster;

/* 1 when the PostgreSQL server binaries are installed (scripts/pg_cluster.sh bindir); 0 only
 * when they are truly absent. Tests then print "SKIPPED: no PostgreSQL" (pgc_skip). */
int pgc_available(void);
/* pgc_available(), else prints "SKIPPED: no PostgreSQL (<test>)" and returns 0. */
int pgc_skip(const char *test);

/* initdb + start + CREATE DATABASE; c->url filled. 0 on success; on failure everything made
 * is removed again and the script's error is on stderr. */
int pgc_start(pgc_cluster *c);
/* pg_ctl stop -m MODE ("fast", "immediate"); the data stays. 0 on success. */
int pgc_stop(pgc_cluster *c, const char *mode);
/* pg_ctl start on the same data again (after pgc_stop). 0 on success. */
int pgc_resume(pgc_cluster *c);
/* Stop (immediate) and remove the directory; waits for the guard. Safe to call twice. */
void pgc_destroy(pgc_cluster *c);

/* psql -c SQL on the cluster's database; *out (malloc'd, may be NULL) gets the unaligned,
 * tuples-only output without the trailing newline. Returns psql's exit status (0 = ok). */
int pgc_sql(const pgc_cluster *c, const char *sql, char **out);
/* The same in another database of the cluster. */
int pgc_sql_in(const pgc_cluster *c, const char *db, const char *sql, char **out);
/* The first row's first column of SQL as a number; -1 on any error. */
long pgc_sql_long(const pgc_cluster *c, const char *sql);
/* Print the tail of the cluster's server.log to stdout (on failures). */
void pgc_dump_log(const pgc_cluster *c);

/* Run a command (argv[0] a path) with stdout captured into *out (malloc'd, may be NULL);
 * stderr goes to the runner's stderr. Returns the exit status, -1 when it could not run. */
int pgc_run(const char *const *argv, char **out);

#endif

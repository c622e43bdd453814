/* tests/server/test_http_pg.c — the HTTP integration suite again on PostgreSQL (issue 14): a
 * throw-away cluster (tests/server/pg_cluster.h), then this runner re-executed on the HTTP
 * tests with TC_PG_ENV set, so every tc_server_init gets a fresh database of the cluster and
 * the same assertions run against `serve --db postgresql://…` (tests/server/http_client.h).
 * The child's output is printed whole: a failure there names its file and line. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tests/server/http_client.h"
#include "tests/server/pg_cluster.h"
#include "tests/t.h"

T_TEST(srv_pg_http_suite)
{
    pgc_cluster c;
    char exe[1024];
    char *out = NULL;
    long passed = -1, failed = -1;
    if (tc_engine_pg() || !pgc_skip("srv_pg_http_suite"))
        return; /* already the PostgreSQL child, or no PostgreSQL */
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    T_CHECK(n > 0);
    if (n <= 0)
        return;
    exe[n] = '\0';
    if (pgc_start(&c) != 0) {
        T_CHECK(0);
        return;
    }
    /* the suites that start a server through tc_server_start: units, jobs, results, plots,
     * measurements, conventions, access control, reports, ROSS import/export */
    const char *argv[] = {exe,         "srv_http_",   "conv_",     "auth_", "meas_http",
                          "pull_http", "report_http", "ross_http", NULL};
    setenv(TC_PG_ENV, c.url, 1);
    int st = pgc_run(argv, &out);
    unsetenv(TC_PG_ENV);
    const char *line = out ? strstr(out, " passed, ") : NULL;
    while (line && strstr(line + 1, " passed, "))
        line = strstr(line + 1, " passed, ");
    if (line) {
        const char *start = line;
        while (start > out && start[-1] != '\n')
            start--;
        sscanf(start, "%ld passed, %ld failed", &passed, &failed);
    }
    printf("---- the HTTP suite on PostgreSQL ----\n%s\n---- end ----\n", out ? out : "");
    T_CHECK_EQ(st, 0);
    T_CHECK_EQ(failed, 0);
    /* hundreds of checks ran (the SQLite run of the same tests has ~1000) */
    T_CHECK(passed > 500);
    if (failed != 0)
        pgc_dump_log(&c);
    free(out);
    pgc_destroy(&c);
}

/* tests/server/test_cli_worker.c — the command line of the shared queue (issue 14):
 * `hydrorotor worker` (its option table and help, refused without a PostgreSQL URL), serve's
 * --workers 0 / --lease / --name, and `hydrorotor --help` naming the worker command. */
#include <stdlib.h>
#include <string.h>

#include "tests/server/http_client.h"
#include "tests/t.h"

static int run(const char *const *args, char **out)
{
    size_t len = 0;
    *out = NULL;
    return tc_run(args, out, &len);
}

T_TEST(srv_cli_worker_command_line)
{
    char *out = NULL;
    {
        const char *args[] = {"worker", "--help", NULL};
        T_CHECK_EQ(run(args, &out), 0);
        T_CHECK(out && strstr(out, "--threads N") && strstr(out, "--name NAME") &&
                strstr(out, "--lease SECONDS") && strstr(out, "SKIP LOCKED"));
        free(out);
    }
    {
        const char *args[] = {"--help", NULL};
        T_CHECK_EQ(run(args, &out), 0);
        T_CHECK(out && strstr(out, "\n  worker "));
        free(out);
    }
    /* usage errors: exit 2 before anything is opened */
    const char *const bad[][8] = {
        {"worker", "--db", "var/x.db", NULL},                        /* an SQLite file */
        {"worker", NULL},                                            /* no --db at all */
        {"worker", "--db", "postgresql://", "--threads", "0", NULL}, /* threads 1..256 */
        {"worker", "--db", "postgresql://", "--lease", "0", NULL},   /* lease 1..3600 s */
        {"worker", "--db", "postgresql://", "stray", NULL},
        {"serve", "--workers", "257", NULL},
        {"serve", "--lease", "3601", NULL},
        {"serve", "--name", "", NULL},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        T_CHECK_EQ(run(bad[i], &out), 2);
        free(out);
    }
    /* serve --workers 0 is accepted: HTTP only, answering /healthz with its engine */
    tc_server s;
    tc_resp r;
    const char *extra[] = {"--workers", "0", NULL};
    T_CHECK_EQ(tc_server_init(&s), 0);
    if (tc_server_start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_dump_log(&s);
        tc_server_cleanup(&s);
        return;
    }
    T_CHECK_EQ(tc_get(s.port, "/healthz", &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(
        r.body &&
        strstr(r.body, tc_engine_pg() ? "\"engine\":\"postgresql\"" : "\"engine\":\"sqlite\"") &&
        strstr(r.body, "\"workers_seen\":0") && strstr(r.body, "\"queue_depth\":0"));
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);
}

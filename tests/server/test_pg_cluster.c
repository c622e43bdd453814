/* tests/server/test_pg_cluster.c — the throw-away PostgreSQL helper itself (issue 14): it
 * starts, libpq connects through its URL and answers, data survives a fast stop and a resume,
 * settings are the ones scripts/pg_cluster.sh promises (socket only, fsync off), and nothing
 * is left behind: neither after pgc_destroy nor when the process that started it is killed. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "tests/server/pg_cluster.h"
#include "tests/t.h"

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static int dir_exists(const char *d)
{
    struct stat sb;
    return stat(d, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* The postmaster's pid (first line of data/postmaster.pid); 0 when unreadable. */
static long postmaster_pid(const pgc_cluster *c)
{
    char path[192];
    long pid = 0;
    snprintf(path, sizeof path, "%s/data/postmaster.pid", c->dir);
    FILE *f = fopen(path, "r");
    if (f) {
        if (fscanf(f, "%ld", &pid) != 1)
            pid = 0;
        fclose(f);
    }
    return pid;
}

/* A process is alive when /proc has it in a state other than zombie (a postmaster whose
 * parent does not reap it stays a zombie here, but it has exited). */
static int alive(long pid)
{
    char path[64], state = 0;
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    if (fscanf(f, "%*d (%*[^)]) %c", &state) != 1)
        state = 0;
    fclose(f);
    return state != 0 && state != 'Z' && state != 'X';
}

/* libpq itself (through psql, a libpq program) connects with the helper's URL. */
static char *psql_url(const char *url, const char *sql)
{
    char *bindir = NULL, *out = NULL, psql[300], script[512];
    snprintf(script, sizeof script, "%s/scripts/pg_cluster.sh", t_srcdir());
    const char *args[] = {"/bin/sh", script, "bindir", NULL};
    if (pgc_run(args, &bindir) != 0 || !bindir) {
        free(bindir);
        return NULL;
    }
    snprintf(psql, sizeof psql, "%s/psql", bindir);
    free(bindir);
    const char *q[] = {psql, "-X", "-A", "-t", "-d", url, "-c", sql, NULL};
    if (pgc_run(q, &out) != 0) {
        free(out);
        return NULL;
    }
    return out;
}

T_TEST(srv_pg_cluster_lifecycle)
{
    pgc_cluster c;
    char *out = NULL;
    char dir[128], want_url[300];
    if (!pgc_skip("srv_pg_cluster_lifecycle"))
        return;
    T_CHECK_EQ(pgc_start(&c), 0);
    if (!c.url[0]) {
        pgc_destroy(&c);
        return;
    }
    snprintf(dir, sizeof dir, "%s", c.dir);
    snprintf(want_url, sizeof want_url, "postgresql:///hydrorotor?host=%s&user=hydrorotor", dir);
    T_CHECK_STR(c.url, want_url);
    T_CHECK(dir_exists(dir));
    long pm = postmaster_pid(&c);
    T_CHECK(pm > 0 && alive(pm));

    T_CHECK_EQ(pgc_sql_long(&c, "SELECT 1"), 1);
    out = psql_url(c.url, "SELECT current_database() || ' ' || current_user");
    T_CHECK_STR(out, "hydrorotor hydrorotor");
    free(out);
    /* socket only, in the cluster's directory; the throw-away speed settings */
    T_CHECK_EQ(pgc_sql(&c, "SHOW listen_addresses", &out), 0);
    T_CHECK_STR(out, "");
    free(out);
    T_CHECK_EQ(pgc_sql(&c, "SHOW unix_socket_directories", &out), 0);
    T_CHECK_STR(out, dir);
    free(out);
    T_CHECK_EQ(pgc_sql(&c, "SHOW fsync", &out), 0);
    T_CHECK_STR(out, "off");
    free(out);

    /* a fast stop keeps the data; while down nothing answers; resume brings it back */
    T_CHECK_EQ(pgc_sql(&c, "CREATE TABLE t (x int); INSERT INTO t VALUES (41), (1)", NULL), 0);
    T_CHECK_EQ(pgc_stop(&c, "fast"), 0);
    T_CHECK(!alive(pm));
    T_CHECK(pgc_sql_long(&c, "SELECT 1") == -1);
    T_CHECK_EQ(pgc_resume(&c), 0);
    T_CHECK_EQ(pgc_sql_long(&c, "SELECT sum(x) FROM t"), 42);
    pm = postmaster_pid(&c);
    T_CHECK(pm > 0 && alive(pm));

    pgc_destroy(&c);
    T_CHECK(!dir_exists(dir));
    T_CHECK(!alive(pm));
    pgc_destroy(&c); /* twice is harmless */
}

/* The process that started the cluster dies without cleaning up (SIGKILL): its guard stops
 * postgres and removes the directory anyway. */
T_TEST(srv_pg_cluster_guard_cleans_after_kill)
{
    int p[2], st;
    char dir[128] = "";
    long pm = 0;
    if (!pgc_skip("srv_pg_cluster_guard_cleans_after_kill"))
        return;
    T_CHECK_EQ(pipe(p), 0);
    fflush(stdout);
    pid_t child = fork();
    if (child == 0) {
        pgc_cluster c;
        char msg[160];
        close(p[0]);
        if (pgc_start(&c) != 0)
            _exit(1);
        snprintf(msg, sizeof msg, "%ld %s\n", postmaster_pid(&c), c.dir);
        if (write(p[1], msg, strlen(msg)) < 0)
            _exit(1);
        for (;;)
            pause();
    }
    close(p[1]);
    {
        char buf[160] = "";
        ssize_t n = read(p[0], buf, sizeof buf - 1);
        if (n > 0) {
            buf[n] = '\0';
            if (sscanf(buf, "%ld %127s", &pm, dir) != 2)
                dir[0] = '\0';
        }
    }
    close(p[0]);
    T_CHECK(dir[0] == '/' && dir_exists(dir) && pm > 0 && alive(pm));
    kill(child, SIGKILL);
    waitpid(child, &st, 0);
    for (int i = 0; i < 300 && dir[0] && (dir_exists(dir) || alive(pm)); i++)
        sleep_ms(100);
    T_CHECK(dir[0] && !dir_exists(dir));
    T_CHECK(pm > 0 && !alive(pm));
}

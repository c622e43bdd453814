/* tests/server/pg_cluster.c — see pg_cluster.h. */
#include "tests/server/pg_cluster.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/t.h"

/* The guard closes every descriptor it inherited but its pipe, up to this one. */
#define PGC_MAX_FD 1024

extern char **environ;

static const char *script(void)
{
    static _Thread_local char path[512];
    snprintf(path, sizeof path, "%s/scripts/pg_cluster.sh", t_srcdir());
    return path;
}

int pgc_run(const char *const *argv, char **out)
{
    int p[2], st;
    size_t len = 0, got;
    char *buf = NULL, piece[4096];
    FILE *f;
    pid_t pid;
    if (out)
        *out = NULL;
    if (pipe(p) != 0)
        return -1;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, p[1], 1);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addclose(&fa, p[0]);
    posix_spawn_file_actions_addclose(&fa, p[1]);
    fflush(stdout);
    int rc = posix_spawn(&pid, argv[0], &fa, NULL, (char *const *)argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(p[1]);
    if (rc != 0 || !(f = fdopen(p[0], "r"))) {
        close(p[0]);
        if (rc == 0)
            waitpid(pid, &st, 0);
        return -1;
    }
    /* the whole output, grown piece by piece (psql answers are small) */
    while ((got = fread(piece, 1, sizeof piece, f)) > 0) {
        char *nb = realloc(buf, len + got + 1);
        if (!nb)
            break;
        buf = nb;
        memcpy(buf + len, piece, got);
        len += got;
    }
    fclose(f);
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    while (buf && len && (buf[len - 1] == '\n' || buf[len - 1] == '\r'))
        len--;
    if (buf)
        buf[len] = '\0';
    if (out)
        *out = buf;
    else
        free(buf);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* sh scripts/pg_cluster.sh CMD [DIR [ARG...]] (up to four ARGs, the list ends at a NULL) */
static int run_script4(const char *cmd,
                       const char *dir,
                       const char *a,
                       const char *b,
                       const char *c,
                       const char *d,
                       char **out)
{
    const char *argv[] = {"/bin/sh", script(), cmd, dir, a, b, c, d, NULL};
    return pgc_run(argv, out);
}

static int run_script(const char *cmd, const char *dir, const char *a, const char *b, char **out)
{
    return run_script4(cmd, dir, a, b, NULL, NULL, out);
}

int pgc_available(void)
{
    return run_script("bindir", NULL, NULL, NULL, NULL) == 0;
}

int pgc_skip(const char *test)
{
    if (pgc_available())
        return 1;
    printf("SKIPPED: no PostgreSQL (%s: scripts/pg_cluster.sh bindir found no server binaries)\n",
           test);
    return 0;
}

/* The guard: wait for EOF on fd (our parent closed it or died), then destroy dir. */
static void guard_main(int fd, const char *dir)
{
    char c;
    ssize_t k;
    setsid(); /* no terminal signals: Ctrl-C on the runner must not skip the clean-up */
    signal(SIGINT, SIG_IGN);
    signal(SIGTERM, SIG_IGN);
    signal(SIGHUP, SIG_IGN);
    for (int i = 3; i < PGC_MAX_FD; i++)
        if (i != fd)
            close(i);
    do
        k = read(fd, &c, 1);
    while (k < 0 && errno == EINTR);
    {
        int nul = open("/dev/null", O_RDWR);
        if (nul >= 0)
            dup2(nul, 1);
        const char *argv[] = {"/bin/sh", script(), "destroy", dir, NULL};
        execv(argv[0], (char *const *)argv);
    }
    _exit(127);
}

int pgc_start(pgc_cluster *c)
{
    int p[2];
    char *url = NULL;
    memset(c, 0, sizeof *c);
    c->guard_fd = -1;
    snprintf(c->dir, sizeof c->dir, "/tmp/hydrorotor-pg-XXXXXX");
    if (!mkdtemp(c->dir)) {
        c->dir[0] = '\0';
        return -1;
    }
    if (pipe(p) != 0) {
        rmdir(c->dir);
        return -1;
    }
    fcntl(p[1], F_SETFD, FD_CLOEXEC); /* servers and workers we exec must not hold it */
    fflush(stdout);
    c->guard = fork();
    if (c->guard == 0) {
        close(p[1]);
        guard_main(p[0], c->dir);
    }
    close(p[0]);
    if (c->guard < 0) {
        close(p[1]);
        rmdir(c->dir);
        c->guard = 0;
        return -1;
    }
    c->guard_fd = p[1];
    if (run_script("start", c->dir, NULL, NULL, &url) != 0 || !url ||
        strncmp(url, "postgresql://", 13) != 0 || strlen(url) >= sizeof c->url) {
        free(url);
        pgc_destroy(c);
        return -1;
    }
    snprintf(c->url, sizeof c->url, "%s", url);
    free(url);
    return 0;
}

int pgc_stop(pgc_cluster *c, const char *mode)
{
    return run_script("stop", c->dir, mode, NULL, NULL);
}

int pgc_resume(pgc_cluster *c)
{
    return run_script("resume", c->dir, NULL, NULL, NULL);
}

void pgc_destroy(pgc_cluster *c)
{
    int st;
    if (c->guard_fd >= 0) {
        close(c->guard_fd); /* the guard stops postgres and removes the directory */
        c->guard_fd = -1;
    }
    if (c->guard > 0) {
        while (waitpid(c->guard, &st, 0) < 0 && errno == EINTR)
            ;
        c->guard = 0;
    }
}

int pgc_sql(const pgc_cluster *c, const char *sql, char **out)
{
    return run_script("psql", c->dir, "-c", sql, out);
}

int pgc_sql_in(const pgc_cluster *c, const char *db, const char *sql, char **out)
{
    return run_script4("psql", c->dir, "-d", db, "-c", sql, out); /* psql: the last -d wins */
}

long pgc_sql_long(const pgc_cluster *c, const char *sql)
{
    char *out = NULL, *end;
    long v = -1;
    if (pgc_sql(c, sql, &out) == 0 && out && *out) {
        v = strtol(out, &end, 10);
        if (end == out || (*end && *end != '\n' && *end != '|'))
            v = -1;
    }
    free(out);
    return v;
}

void pgc_dump_log(const pgc_cluster *c)
{
    char path[192], line[1024];
    snprintf(path, sizeof path, "%s/server.log", c->dir);
    FILE *f = fopen(path, "r");
    int n = 0;
    if (!f)
        return;
    printf("---- postgres log %s ----\n", path);
    while (fgets(line, sizeof line, f) && n++ < 200)
        fputs(line, stdout);
    fclose(f);
}

/* tests/server/http_client.c — see http_client.h. */
#include "tests/server/http_client.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <libpq-fe.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* In a forked child before exec: be killed when the test process dies (a crashed or killed
 * test run must not leave servers and workers behind, holding ports and polling a database
 * that is gone); parent is the test's pid before the fork, in case it died already. */
static void die_with(pid_t parent)
{
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
        _exit(127);
}

static int connect_port(unsigned port)
{
    struct sockaddr_in a;
    struct timeval tv = {120, 0};
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0)
        return -1;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons((unsigned short)port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    if (connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

static int send_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t k = send(fd, p, n, MSG_NOSIGNAL);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

/* Decode a chunked body in place; returns the new length. */
static size_t unchunk(char *b, size_t n)
{
    size_t in = 0, out = 0;
    while (in < n) {
        char *end;
        unsigned long sz = strtoul(b + in, &end, 16);
        char *crlf = strstr(b + in, "\r\n");
        if (!crlf || end == b + in)
            break;
        in = (size_t)(crlf - b) + 2;
        if (sz == 0 || in + sz > n)
            break;
        memmove(b + out, b + in, sz);
        out += sz;
        in += sz + 2;
    }
    b[out] = '\0';
    return out;
}

static int read_resp(int fd, tc_resp *out)
{
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap + 1), *sep;
    memset(out, 0, sizeof *out);
    if (!buf)
        return -1;
    for (;;) {
        if (n == cap) {
            char *nb = realloc(buf, cap * 2 + 1);
            if (!nb) {
                free(buf);
                return -1;
            }
            buf = nb;
            cap *= 2;
        }
        ssize_t k = recv(fd, buf + n, cap - n, 0);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            break;
        n += (size_t)k;
    }
    buf[n] = '\0';
    sep = strstr(buf, "\r\n\r\n");
    if (!sep) {
        free(buf);
        return -1;
    }
    size_t hl = (size_t)(sep - buf);
    out->head = malloc(hl + 1);
    out->len = n - hl - 4;
    out->body = malloc(out->len + 1);
    if (!out->head || !out->body) {
        free(buf);
        tc_resp_fini(out);
        return -1;
    }
    memcpy(out->head, buf, hl);
    out->head[hl] = '\0';
    memcpy(out->body, sep + 4, out->len);
    out->body[out->len] = '\0';
    free(buf);
    sscanf(out->head, "HTTP/1.%*d %d", &out->status);
    {
        char te[64];
        if (tc_header(out, "Transfer-Encoding", te, sizeof te) && strcasecmp(te, "chunked") == 0)
            out->len = unchunk(out->body, out->len);
    }
    return out->status ? 0 : -1;
}

int tc_request(unsigned port,
               const char *method,
               const char *path,
               const char *content_type,
               const char *body,
               size_t len,
               tc_resp *out)
{
    char head[2048];
    int fd, rc;
    memset(out, 0, sizeof *out);
    if (content_type)
        snprintf(head, sizeof head,
                 "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Type: "
                 "%s\r\nContent-Length: %zu\r\n\r\n",
                 method, path, content_type, len);
    else if (body)
        snprintf(head, sizeof head,
                 "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Length: "
                 "%zu\r\n\r\n",
                 method, path, len);
    else
        snprintf(head, sizeof head,
                 "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n", method, path);
    if ((fd = connect_port(port)) < 0)
        return -1;
    rc = send_all(fd, head, strlen(head));
    if (rc == 0 && body && len)
        rc = send_all(fd, body, len);
    if (rc == 0)
        rc = read_resp(fd, out);
    close(fd);
    return rc;
}

int tc_get(unsigned port, const char *path, tc_resp *out)
{
    return tc_request(port, "GET", path, NULL, NULL, 0, out);
}

int tc_json(unsigned port, const char *method, const char *path, const char *json, tc_resp *out)
{
    return tc_request(port, method, path, "application/json", json, strlen(json), out);
}

int tc_raw(unsigned port, const char *raw, size_t len, tc_resp *out)
{
    int fd, rc;
    memset(out, 0, sizeof *out);
    if ((fd = connect_port(port)) < 0)
        return -1;
    rc = send_all(fd, raw, len);
    if (rc == 0)
        rc = read_resp(fd, out);
    close(fd);
    return rc;
}

int tc_raw_stream(unsigned port, const char *head, size_t body_len, int chunked, tc_resp *out)
{
    static const size_t piece = 65536;
    char *fill = malloc(piece + 32);
    int fd, rc = 0;
    memset(out, 0, sizeof *out);
    if (!fill)
        return -1;
    memset(fill, ' ', piece + 32);
    if ((fd = connect_port(port)) < 0) {
        free(fill);
        return -1;
    }
    rc = send_all(fd, head, strlen(head));
    for (size_t sent = 0; rc == 0 && sent < body_len; sent += piece) {
        size_t n = body_len - sent < piece ? body_len - sent : piece;
        if (chunked) {
            char h[32];
            snprintf(h, sizeof h, "%zx\r\n", n);
            rc = send_all(fd, h, strlen(h));
            if (rc == 0)
                rc = send_all(fd, fill, n);
            if (rc == 0)
                rc = send_all(fd, "\r\n", 2);
        } else {
            rc = send_all(fd, fill, n);
        }
    }
    if (rc == 0 && chunked)
        rc = send_all(fd, "0\r\n\r\n", 5);
    /* the server may answer early and close; read what came either way */
    rc = read_resp(fd, out);
    close(fd);
    free(fill);
    return rc;
}

const char *tc_header(const tc_resp *r, const char *name, char *buf, size_t size)
{
    size_t nl = strlen(name);
    const char *p = r->head;
    while (p && (p = strstr(p, "\r\n")) != NULL) {
        p += 2;
        if (strncasecmp(p, name, nl) == 0 && p[nl] == ':') {
            const char *v = p + nl + 1, *e;
            while (*v == ' ')
                v++;
            e = strstr(v, "\r\n");
            size_t n = e ? (size_t)(e - v) : strlen(v);
            if (n >= size)
                n = size - 1;
            memcpy(buf, v, n);
            buf[n] = '\0';
            return buf;
        }
    }
    return NULL;
}

void tc_resp_fini(tc_resp *r)
{
    free(r->head);
    free(r->body);
    r->head = r->body = NULL;
}

/* ---- server process ---------------------------------------------------------------------- */

const char *tc_bin(void)
{
    const char *b = getenv("HYDROROTOR_BIN");
    return b && *b ? b : "build/asan/hydrorotor";
}

int tc_server_init(tc_server *s)
{
    const char *tmp = getenv("TMPDIR");
    memset(s, 0, sizeof *s);
    snprintf(s->dir, sizeof s->dir, "%s/hydrorotor-test-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(s->dir))
        return -1;
    snprintf(s->db, sizeof s->db, "%s/test.db", s->dir);
    snprintf(s->log, sizeof s->log, "%s/server.log", s->dir);
    if (tc_engine_pg() && tc_pg_fresh_db(s->db, sizeof s->db) != 0) {
        tc_server_cleanup(s);
        return -1;
    }
    return 0;
}

const char *tc_engine_pg(void)
{
    const char *url = getenv(TC_PG_ENV);
    return url && *url ? url : NULL;
}

int tc_sqlite_only(const char *test)
{
    if (!tc_engine_pg())
        return 0;
    printf("SKIPPED on PostgreSQL: %s reads or writes the SQLite file itself\n", test);
    return 1;
}

int tc_pg_fresh_db(char *out, size_t size)
{
    static int counter; /* one database per server of this test process */
    const char *url = tc_engine_pg();
    const char *slash = url ? strstr(url, ":///") : NULL, *query = url ? strchr(url, '?') : NULL;
    char name[64], sql[96];
    int ok;
    if (!slash || !query)
        return -1;
    snprintf(name, sizeof name, "hrt_%ld_%d", (long)getpid(), ++counter);
    PGconn *c = PQconnectdb(url);
    /* the name is two integers of ours: CREATE DATABASE takes no parameters */
    snprintf(sql, sizeof sql, "CREATE DATABASE %s", name);
    PGresult *r = PQstatus(c) == CONNECTION_OK ? PQexec(c, sql) : NULL;
    ok = r && PQresultStatus(r) == PGRES_COMMAND_OK;
    if (!ok)
        printf("tc_pg_fresh_db: %s", PQerrorMessage(c));
    PQclear(r);
    PQfinish(c);
    if (!ok)
        return -1;
    snprintf(out, size, "%.*s%s%s", (int)(slash + 4 - url), url, name, query);
    return 0;
}

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

int tc_server_start(tc_server *s, const char *const *extra)
{
    char port_file[340], web[300];
    const char *argv[48];
    size_t n = 0;
    const char *src = getenv("HYDROROTOR_SRCDIR");
    snprintf(port_file, sizeof port_file, "%s/port", s->dir);
    snprintf(web, sizeof web, "%s/web", src && *src ? src : ".");
    unlink(port_file);
    argv[n++] = tc_bin();
    argv[n++] = "serve";
    argv[n++] = "--db";
    argv[n++] = s->db;
    argv[n++] = "--listen";
    argv[n++] = "127.0.0.1:0";
    argv[n++] = "--port-file";
    argv[n++] = port_file;
    argv[n++] = "--web";
    argv[n++] = web;
    for (size_t i = 0; extra && extra[i] && n < 46; i++)
        argv[n++] = extra[i];
    argv[n] = NULL;
    fflush(stdout);
    pid_t parent = getpid();
    s->pid = fork();
    if (s->pid < 0)
        return -1;
    if (s->pid == 0) {
        die_with(parent);
        int fd = open(s->log, O_WRONLY | O_CREAT | O_APPEND, 0644);
        int nul = open("/dev/null", O_RDWR);
        if (fd >= 0)
            dup2(fd, 2);
        if (nul >= 0) {
            dup2(nul, 1);
            dup2(nul, 0);
        }
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    for (int i = 0; i < 600; i++) { /* 60 s: ASan start-up on a busy machine */
        FILE *f = fopen(port_file, "r");
        int st;
        if (f) {
            unsigned p = 0;
            int ok = fscanf(f, "%u", &p) == 1;
            fclose(f);
            if (ok && p) {
                s->port = p;
                return 0;
            }
        }
        if (waitpid(s->pid, &st, WNOHANG) == s->pid) {
            s->pid = 0;
            return -1;
        }
        sleep_ms(100);
    }
    return -1;
}

int tc_server_stop(tc_server *s)
{
    int st = 0;
    if (s->pid <= 0)
        return -1;
    kill(s->pid, SIGTERM);
    for (int i = 0; i < 600; i++) {
        pid_t r = waitpid(s->pid, &st, WNOHANG);
        if (r == s->pid) {
            s->pid = 0;
            return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        }
        sleep_ms(100);
    }
    kill(s->pid, SIGKILL);
    waitpid(s->pid, &st, 0);
    s->pid = 0;
    return -1;
}

void tc_server_kill(tc_server *s)
{
    int st;
    if (s->pid <= 0)
        return;
    kill(s->pid, SIGKILL);
    waitpid(s->pid, &st, 0);
    s->pid = 0;
}

void tc_server_dump_log(const tc_server *s)
{
    FILE *f = fopen(s->log, "r");
    char line[1024];
    int n = 0;
    if (!f)
        return;
    printf("---- server log %s ----\n", s->log);
    while (fgets(line, sizeof line, f) && n++ < 400)
        fputs(line, stdout);
    fclose(f);
}

void tc_server_cleanup(tc_server *s)
{
    char cmd[400];
    if (s->pid > 0)
        tc_server_kill(s);
    if (!s->dir[0])
        return;
    /* only our own mkdtemp directory */
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", s->dir);
    if (system(cmd) != 0)
        fprintf(stderr, "cannot remove %s\n", s->dir);
    s->dir[0] = '\0';
}

int tc_run(const char *const *args, char **out, size_t *out_len)
{
    const char *argv[32];
    int p[2], st;
    size_t n = 0, cap = 65536, len = 0;
    char *buf;
    pid_t pid;
    argv[n++] = tc_bin();
    for (size_t i = 0; args[i] && n < 31; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    *out = NULL;
    if (out_len)
        *out_len = 0;
    if (pipe(p) != 0)
        return -1;
    fflush(stdout);
    pid_t parent = getpid();
    pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        die_with(parent);
        int nul = open("/dev/null", O_RDWR);
        dup2(p[1], 1);
        if (nul >= 0)
            dup2(nul, 0);
        close(p[0]);
        close(p[1]);
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    close(p[1]);
    buf = malloc(cap + 1);
    for (;;) {
        ssize_t k;
        if (!buf)
            break;
        if (len == cap) {
            char *nb = realloc(buf, cap * 2 + 1);
            if (!nb)
                break;
            buf = nb;
            cap *= 2;
        }
        k = read(p[0], buf + len, cap - len);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            break;
        len += (size_t)k;
    }
    close(p[0]);
    waitpid(pid, &st, 0);
    if (buf)
        buf[len] = '\0';
    *out = buf;
    if (out_len)
        *out_len = len;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int tc_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fputs(text, f);
    return fclose(f) == 0 ? 0 : -1;
}

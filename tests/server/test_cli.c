/* tests/server/test_cli.c — the command line as a newcomer meets it (issue 15): --help of the
 * program and of each subcommand (exit 0, every option described, an example), --version
 * (version, git describe, the libraries actually loaded), errors naming the JSON Pointer,
 * progress on a terminal redrawn at most ~10 times a second, and the served OpenAPI document
 * byte-identical to api/openapi.json. Runs the real binary (tc_bin()). */
#define _XOPEN_SOURCE 700 /* posix_openpt, grantpt, unlockpt, ptsname: the progress test's tty */
#include <cjson/cJSON.h>
#include <ctype.h>
#include <fcntl.h>
#include <poll.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "server/auth.h"
#include "server/cli.h"
#include "server/version.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

typedef struct run_out {
    int status; /* exit status, -1 when it could not run or was killed */
    char *out;  /* stdout, NUL-terminated */
    char *err;  /* stderr (or what the terminal received), NUL-terminated */
    size_t err_len;
    double seconds; /* wall time of the run */
} run_out;

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int append(char **buf, size_t *len, size_t *cap, const char *data, size_t n)
{
    if (*len + n + 1 > *cap) {
        size_t ncap = (*len + n + 1) * 2;
        char *nb = realloc(*buf, ncap);
        if (!nb)
            return -1;
        *buf = nb;
        *cap = ncap;
    }
    memcpy(*buf + *len, data, n);
    *len += n;
    (*buf)[*len] = '\0';
    return 0;
}

/* Run the binary with args (NULL-terminated); stdout and stderr captured separately. With
 * tty, stderr is the slave side of a pseudo-terminal, so isatty(2) holds in the child. */
static int run(const char *const *args, int tty, run_out *r)
{
    const char *argv[32];
    int po[2], pe[2] = {-1, -1}, master = -1, st;
    size_t n = 0, lo = 0, le = 0, co = 0, ce = 0;
    double t0 = mono_s();
    pid_t pid;
    memset(r, 0, sizeof *r);
    r->status = -1;
    argv[n++] = tc_bin();
    for (size_t i = 0; args[i] && n < 31; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    if (pipe(po) != 0)
        return -1;
    if (tty) {
        if ((master = posix_openpt(O_RDWR | O_NOCTTY)) < 0 || grantpt(master) != 0 ||
            unlockpt(master) != 0)
            return -1;
    } else if (pipe(pe) != 0) {
        return -1;
    }
    fflush(stdout);
    if ((pid = fork()) < 0)
        return -1;
    if (pid == 0) {
        int nul = open("/dev/null", O_RDWR), errfd;
        errfd = tty ? open(ptsname(master), O_RDWR | O_NOCTTY) : pe[1];
        dup2(po[1], 1);
        dup2(errfd, 2);
        if (nul >= 0)
            dup2(nul, 0);
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    close(po[1]);
    if (!tty)
        close(pe[1]);
    {
        struct pollfd fds[2] = {{po[0], POLLIN, 0}, {tty ? master : pe[0], POLLIN, 0}};
        int open_fds = 2;
        char buf[65536];
        while (open_fds > 0) {
            if (poll(fds, 2, 60000) <= 0)
                break; /* 60 s without output: give up (the checks then fail) */
            for (int k = 0; k < 2; k++) {
                ssize_t got;
                if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR)))
                    continue;
                got = read(fds[k].fd, buf, sizeof buf);
                if (got <= 0) { /* EOF, or EIO on a pty whose slave closed */
                    fds[k].fd = -1;
                    open_fds--;
                } else if (k == 0) {
                    append(&r->out, &lo, &co, buf, (size_t)got);
                } else {
                    append(&r->err, &le, &ce, buf, (size_t)got);
                }
            }
        }
    }
    close(po[0]);
    close(tty ? master : pe[0]);
    if (waitpid(pid, &st, 0) == pid && WIFEXITED(st))
        r->status = WEXITSTATUS(st);
    r->seconds = mono_s() - t0;
    r->err_len = le;
    if (!r->out)
        r->out = calloc(1, 1);
    if (!r->err)
        r->err = calloc(1, 1);
    return 0;
}

static void run_fini(run_out *r)
{
    free(r->out);
    free(r->err);
}

static char *srcpath(const char *rel, char *buf, size_t size)
{
    snprintf(buf, size, "%s/%s", t_srcdir(), rel);
    return buf;
}

/* Every option of a subcommand's table appears in its --help, the help has a synopsis, an
 * example and exit statuses, and the exit status is 0. */
static void check_cmd_help(const srv_cmd *cmd)
{
    const char *args[] = {cmd->name, "--help", NULL};
    run_out r;
    T_CHECK_EQ(run(args, 0, &r), 0);
    T_CHECK_EQ(r.status, 0);
    T_CHECK(strstr(r.out, "usage: hydrorotor ") != NULL);
    T_CHECK(strstr(r.out, "\nexamples:\n  hydrorotor ") != NULL);
    T_CHECK(strstr(r.out, "\nexit status:\n") != NULL);
    for (const srv_opt *o = cmd->opts; o->name; o++) {
        char want[80];
        snprintf(want, sizeof want, "\n  %s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
        if (!strstr(r.out, want))
            printf("%s --help lacks %s\n", cmd->name, o->name);
        T_CHECK(strstr(r.out, want) != NULL);
        T_CHECK(o->help && strlen(o->help) > 10);
    }
    T_CHECK_EQ(r.err[0], '\0');
    run_fini(&r);
}

T_TEST(srv_cli_help_exits_0_and_describes_every_option)
{
    const char *top[] = {"--help", NULL}, *top_h[] = {"-h", NULL};
    run_out r;
    check_cmd_help(&srv_cli_analyze_cmd);
    check_cmd_help(&srv_cli_validate_cmd);
    check_cmd_help(&srv_cli_token_cmd);

    /* the program's help lists the four subcommands, with an example */
    T_CHECK_EQ(run(top, 0, &r), 0);
    T_CHECK_EQ(r.status, 0);
    T_CHECK(strstr(r.out, "\n  serve ") && strstr(r.out, "\n  analyze ") &&
            strstr(r.out, "\n  validate ") && strstr(r.out, "\n  token "));
    T_CHECK(strstr(r.out, "--version") != NULL);
    T_CHECK(strstr(r.out, "examples:\n  hydrorotor validate examples/") != NULL);
    run_fini(&r);
    T_CHECK_EQ(run(top_h, 0, &r), 0);
    T_CHECK_EQ(r.status, 0);
    run_fini(&r);

    /* serve's table lives in main.c: every option its help lists is one the parser knows
     * (given without its value it is "needs a value", never "unknown option") */
    {
        const char *sh[] = {"serve", "--help", NULL};
        const char *p;
        int n_opts = 0;
        T_CHECK_EQ(run(sh, 0, &r), 0);
        T_CHECK_EQ(r.status, 0);
        T_CHECK(strstr(r.out, "\nexamples:\n  hydrorotor serve ") != NULL);
        for (p = r.out; (p = strstr(p, "\n  --")) != NULL; p++) {
            char opt[40];
            const char *args[] = {"serve", opt, NULL};
            size_t k = strcspn(p + 3, " \n");
            run_out e;
            if (k >= sizeof opt)
                continue;
            memcpy(opt, p + 3, k);
            opt[k] = '\0';
            if (p[3 + k] == ' ' && isupper((unsigned char)p[4 + k])) {
                T_CHECK_EQ(run(args, 0, &e), 0);
                T_CHECK_EQ(e.status, 2);
                if (!strstr(e.err, "needs a value"))
                    printf("serve %s: %s\n", opt, e.err);
                T_CHECK(strstr(e.err, "needs a value") != NULL);
            } else {
                /* a switch (no value): known, so an unknown option after it is the error */
                const char *flag[] = {"serve", opt, "--no-such-option", NULL};
                T_CHECK_EQ(run(flag, 0, &e), 0);
                T_CHECK_EQ(e.status, 2);
                if (!strstr(e.err, "unknown option '--no-such-option'"))
                    printf("serve %s: %s\n", opt, e.err);
                T_CHECK(strstr(e.err, "unknown option '--no-such-option'") != NULL);
            }
            run_fini(&e);
            n_opts++;
        }
        T_CHECK(n_opts >= 9); /* --db … --port-file */
        run_fini(&r);
    }

    /* what the issue found: --help was a usage error or a file name */
    {
        const char *bad[] = {"serve", "--no-such-option", NULL};
        T_CHECK_EQ(run(bad, 0, &r), 0);
        T_CHECK_EQ(r.status, 2);
        T_CHECK(strstr(r.err, "unknown option '--no-such-option'") != NULL);
        T_CHECK(strstr(r.err, "hydrorotor serve --help") != NULL);
        run_fini(&r);
    }
}

T_TEST(srv_cli_version_names_git_and_loaded_libraries)
{
    const char *args[] = {"--version", NULL};
    char line[256], want[256];
    run_out r;
    T_CHECK_EQ(run(args, 0, &r), 0);
    T_CHECK_EQ(r.status, 0);
    snprintf(want, sizeof want, "hydrorotor %s (git %s)\n", SRV_VERSION, srv_version_git());
    T_CHECK(strncmp(r.out, want, strlen(want)) == 0);
    /* the libraries' own version calls, as this (same-linked) test process sees them */
    snprintf(line, sizeof line, "\n  SQLite %s\n", sqlite3_libversion());
    T_CHECK(strstr(r.out, line) != NULL);
    snprintf(line, sizeof line, "\n  cJSON %s\n", cJSON_Version());
    T_CHECK(strstr(r.out, line) != NULL);
    T_CHECK(strstr(r.out, "\n  libmicrohttpd 0.9.") != NULL);
    T_CHECK(strstr(r.out, "\n  LAPACK 3.") != NULL);
    T_CHECK(strstr(r.out, "\n  BLAS ") != NULL);
    T_CHECK(strstr(r.out, "\n  FFTW fftw-3.") != NULL);
    run_fini(&r);

    /* the baked-in description is git's own for this checkout (up to "-dirty", which edits
     * after the build may change); "unknown" only where there is no git checkout */
    {
        char cmd[1200], got[128] = "";
        FILE *p;
        snprintf(cmd, sizeof cmd, "git -C '%s' describe --always 2>/dev/null", t_srcdir());
        if ((p = popen(cmd, "r")) != NULL) {
            if (!fgets(got, sizeof got, p))
                got[0] = '\0';
            pclose(p);
        }
        got[strcspn(got, "\n")] = '\0';
        if (got[0])
            T_CHECK(strncmp(srv_version_git(), got, strlen(got)) == 0);
        else
            T_CHECK_STR(srv_version_git(), "unknown");
    }

    /* SRV_VERSION is the contract's version (api/openapi.json info.version) */
    {
        char path[1024], *text = NULL;
        size_t len = 0;
        core_err err;
        cJSON *doc;
        core_err_clear(&err);
        T_CHECK_EQ(srv_cli_read_file(srcpath("api/openapi.json", path, sizeof path), 1 << 22, &text,
                                     &len, &err),
                   CORE_OK);
        doc = text ? cJSON_ParseWithLength(text, len) : NULL;
        T_CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(
                        cJSON_GetObjectItemCaseSensitive(doc, "info"), "version")),
                    SRV_VERSION);
        cJSON_Delete(doc);
        free(text);
    }
}

T_TEST(srv_cli_errors_name_the_json_pointer)
{
    char dir[] = "/tmp/hr_cli_XXXXXX", req[128], unit[1024];
    run_out r;
    T_CHECK(mkdtemp(dir) != NULL);
    snprintf(req, sizeof req, "%s/req.json", dir);
    T_CHECK_EQ(tc_write_file(req, "{\"type\":\"bearing_load\",\"measurement\":{\"sample_rate_hz\":"
                                  "100,\"channels\":[]}}"),
               0);
    {
        const char *args[] = {"analyze", srcpath("examples/kaplan_45mw.json", unit, sizeof unit),
                              req, NULL};
        T_CHECK_EQ(run(args, 0, &r), 0);
        T_CHECK_EQ(r.status, 2);
        /* the message of the issue: "hydrorotor: is required" without the pointer */
        T_CHECK(strstr(r.err, "hydrorotor: /measurement/title: is required\n") != NULL);
        T_CHECK(strstr(r.out, "\"pointer\":\"/measurement/title\"") != NULL);
        run_fini(&r);
    }
    /* validate: one stderr line per error, each with its pointer */
    snprintf(req, sizeof req, "%s/unit.json", dir);
    T_CHECK_EQ(tc_write_file(req, "{\"name\":\"u\",\"materials\":{\"s\":{\"E\":2e11,\"nu\":0.3,"
                                  "\"rho\":7850}},\"shaft\":{\"sections\":[{\"length\":2,"
                                  "\"outer_diameter\":0.5,\"material\":\"s\"}]},\"bearings\":[{"
                                  "\"z\":0,\"k\":[[1e8,0],[0,1e8]],\"stiffnes\":1},{\"z\":7,"
                                  "\"k\":[[1e8,0],[0,1e8]]}]}"),
               0);
    {
        const char *args[] = {"validate", req, NULL};
        T_CHECK_EQ(run(args, 0, &r), 0);
        T_CHECK_EQ(r.status, 2);
        T_CHECK(strstr(r.err, "hydrorotor: /bearings/0/stiffnes: unknown member") != NULL);
        T_CHECK(strstr(r.err, "\nhydrorotor: /bearings/1/z: must be within [0, 2]") != NULL);
        T_CHECK(strchr(r.err, '\x1f') == NULL); /* the detail separator is not printed raw */
        run_fini(&r);
    }
    unlink(req);
    snprintf(req, sizeof req, "%s/req.json", dir);
    unlink(req);
    rmdir(dir);
}

/* On a terminal, analyze redraws "analyze: NN%" at most every 0.1 s (server/cli.c); before
 * issue 15 a 3 s run redrew it 61 202 times, and this 0.2 s transient (release build) 302
 * times, once per progress report. */
T_TEST(srv_cli_progress_on_a_tty_is_rate_limited)
{
    char unit[1024], req[1024];
    const char *args[] = {"analyze", srcpath("examples/kaplan_45mw.json", unit, sizeof unit),
                          srcpath("examples/requests/kaplan_45mw_transient.json", req, sizeof req),
                          NULL};
    size_t draws = 0;
    run_out r;
    T_CHECK_EQ(run(args, 1, &r), 0);
    T_CHECK_EQ(r.status, 0);
    for (const char *p = r.err; (p = strstr(p, "analyze: ")) != NULL; p++)
        draws++;
    printf("progress: %zu draws in %.2f s, %zu bytes\n", draws, r.seconds, r.err_len);
    T_CHECK(draws >= 2); /* the first value and the final 100 % */
    T_CHECK((double)draws <= 10.0 * r.seconds + 2.0);
    T_CHECK(strstr(r.err, "analyze: 100%") != NULL);
    T_CHECK(strstr(r.out, "\"max_contact_force\"") != NULL);
    run_fini(&r);
}

/* Walk a JSON document: 1 when some object member is null (a YAML plain scalar with a comma
 * in a flow mapping became a stray key, issue 15). */
static int has_null_member(const cJSON *o, char *where, size_t size)
{
    const cJSON *c;
    cJSON_ArrayForEach(c, o)
    {
        if (cJSON_IsNull(c) && c->string) {
            snprintf(where, size, "%s", c->string);
            return 1;
        }
        if ((cJSON_IsObject(c) || cJSON_IsArray(c)) && has_null_member(c, where, size))
            return 1;
    }
    return 0;
}

T_TEST(srv_cli_served_openapi_is_the_file)
{
    char path[1024], *text = NULL, where[128] = "";
    size_t len = 0;
    core_err err;
    tc_server s;
    tc_resp resp;
    const char *extra[] = {"--workers", "1", NULL};
    core_err_clear(&err);
    T_CHECK_EQ(srv_cli_read_file(srcpath("api/openapi.json", path, sizeof path), 1 << 22, &text,
                                 &len, &err),
               CORE_OK);
    if (tc_server_init(&s) != 0 || tc_server_start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_dump_log(&s);
        tc_server_cleanup(&s);
        free(text);
        return;
    }
    T_CHECK_EQ(tc_get(s.port, "/api/v1/openapi.json", &resp), 0);
    T_CHECK_EQ(resp.status, 200);
    T_CHECK_EQ(resp.len, len);
    T_CHECK(text && resp.body && resp.len == len && memcmp(resp.body, text, len) == 0);
    {
        cJSON *doc = resp.body ? cJSON_ParseWithLength(resp.body, resp.len) : NULL;
        T_CHECK(doc != NULL);
        if (has_null_member(doc, where, sizeof where))
            printf("openapi.json: null member '%s'\n", where);
        T_CHECK(!has_null_member(doc, where, sizeof where));
        cJSON_Delete(doc);
    }
    tc_resp_fini(&resp);
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);
    free(text);
}

/* The option parser of server/cli_opt.c on its own: the forms it accepts and the sentences
 * of its refusals. */
T_TEST(srv_cli_option_parser_forms)
{
    enum { O_OUT = 1, O_FLAG };
    static const srv_opt opts[] = {{O_OUT, "--out", "PATH", "where to write the result"},
                                   {O_FLAG, "--flag", NULL, "a switch without a value"},
                                   {0, NULL, NULL, NULL}};
    static const srv_cmd cmd = {"demo", "FILE", "demo", NULL, opts, NULL, NULL};
    /* argv of writable strings, as main() gets them (-Wwrite-strings makes literals const) */
    char w[][16] = {"demo", "--out", "a.json", "--out=b.json", "--flag",   "x.json",
                    "-",    "--",    "--flag", "-h",           "--flag=1", "--outx"};
    char *argv[] = {w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7], w[8], w[9], NULL};
    const int argc = 10;
    const char *v;
    char msg[128];
    int i = 1;
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), O_OUT);
    T_CHECK_STR(v, "a.json");
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), O_OUT);
    T_CHECK_STR(v, "b.json");
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), O_FLAG);
    T_CHECK(v == NULL);
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), SRV_OPT_POSITIONAL);
    T_CHECK_STR(v, "x.json");
    /* "-" (stdin by convention) is a positional argument, not an option */
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), SRV_OPT_POSITIONAL);
    T_CHECK_STR(v, "-");
    /* after "--" even option-looking words are positional */
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), SRV_OPT_POSITIONAL);
    T_CHECK_STR(v, "--flag");
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), SRV_OPT_HELP);
    T_CHECK_EQ(srv_opt_next(&cmd, argc, argv, &i, &v, msg, sizeof msg), SRV_OPT_END);
    {
        char *bad1[] = {w[0], w[1], NULL}, *bad2[] = {w[0], w[10], NULL},
             *bad3[] = {w[0], w[11], NULL};
        i = 1;
        T_CHECK_EQ(srv_opt_next(&cmd, 2, bad1, &i, &v, msg, sizeof msg), SRV_OPT_ERROR);
        T_CHECK_STR(msg, "--out needs a value (PATH)");
        i = 1;
        T_CHECK_EQ(srv_opt_next(&cmd, 2, bad2, &i, &v, msg, sizeof msg), SRV_OPT_ERROR);
        T_CHECK_STR(msg, "--flag takes no value");
        i = 1; /* a prefix of a name is not that option */
        T_CHECK_EQ(srv_opt_next(&cmd, 2, bad3, &i, &v, msg, sizeof msg), SRV_OPT_ERROR);
        T_CHECK_STR(msg, "unknown option '--outx' for 'demo'");
    }
}

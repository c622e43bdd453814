/* server/main.c — the only main(): `hydrorotor serve | analyze | validate` (API.md "Command
 * line"). Process-wide setup happens here once, before any thread starts (STYLE T2). */
#include <dirent.h>
#include <errno.h>
#include <lapacke.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api/limits.h"
#include "api/unit.h"
#include "server/cli.h"
#include "server/cli_design.h"
#include "server/db.h"
#include "server/http.h"
#include "server/log.h"
#include "server/quantities.h"
#include "server/queue.h"
#include "server/srv.h"
#include "server/static.h"
#include "server/worker.h"

#define QUEUE_MAX_DEFAULT 1024

static int is_dir(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* Where the data directory `name` (web, migrations, api) lives: ../name or ../../name of the
 * binary (build/hydrorotor, build/asan/hydrorotor), else ./name. */
static void find_dir(const char *name, char *out, size_t size)
{
    static const char *const ups[] = {"/..", "/../.."};
    char exe[1024];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        char *slash;
        exe[n] = '\0';
        if ((slash = strrchr(exe, '/')) != NULL) {
            *slash = '\0';
            for (size_t i = 0; i < 2; i++) {
                snprintf(out, size, "%s%s/%s", exe, ups[i], name);
                if (is_dir(out))
                    return;
            }
        }
    }
    snprintf(out, size, "./%s", name);
}

static int parse_size(const char *s, size_t lo, size_t hi, size_t *out)
{
    char *end;
    unsigned long long v;
    if (!s || !*s)
        return 0;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno || *end || v < lo || v > hi)
        return 0;
    *out = (size_t)v;
    return 1;
}

static int parse_listen(const char *s, srv_config *cfg)
{
    const char *colon = strrchr(s, ':');
    size_t port;
    if (!colon || colon == s || (size_t)(colon - s) >= sizeof cfg->listen_host)
        return 0;
    if (!parse_size(colon + 1, 0, 65535, &port))
        return 0;
    memcpy(cfg->listen_host, s, (size_t)(colon - s));
    cfg->listen_host[colon - s] = '\0';
    cfg->port = (unsigned)port;
    return 1;
}

static int serve_usage(const char *msg)
{
    fprintf(stderr,
            "hydrorotor: %s\nusage: hydrorotor serve [--db PATH] [--listen ADDR:PORT] "
            "[--workers N] [--queue-max N] [--http-threads N] [--examples DIR] [--web DIR] "
            "[--migrations DIR] [--port-file PATH]\n",
            msg);
    return 2;
}

static void close_thread_db(void *p)
{
    srv_db_close(p);
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* First start only (no units yet): store every .json file of dir that validates. */
static void load_examples(sqlite3 *db, const char *dir)
{
    int64_t n_units = 0;
    core_err err;
    DIR *d;
    struct dirent *de;
    char *names[256];
    size_t n = 0;
    core_err_clear(&err);
    if (srv_db_unit_count(db, &n_units, &err) != CORE_OK || n_units > 0)
        return;
    if (!(d = opendir(dir))) {
        srv_log_msg("warn", "examples dir %s: %s", dir, strerror(errno));
        return;
    }
    while ((de = readdir(d)) != NULL && n < 256) {
        size_t len = strlen(de->d_name);
        if (len > 5 && strcmp(de->d_name + len - 5, ".json") == 0 && de->d_name[0] != '.')
            if ((names[n] = strdup(de->d_name)) != NULL)
                n++;
    }
    closedir(d);
    qsort(names, n, sizeof *names, cmp_str);
    for (size_t i = 0; i < n; i++) {
        char path[SRV_PATH_MAX + 256], *body = NULL;
        size_t len = 0;
        api_unit *u = NULL;
        api_report rep;
        int64_t id = 0;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        core_err_clear(&err);
        api_report_init(&rep);
        if (srv_cli_read_file(path, API_MAX_BODY_BYTES, &body, &len, &err) != CORE_OK)
            srv_log_msg("warn", "example %s: %s", path, err.detail);
        else if (api_unit_parse(body, len, &u, &rep) != CORE_OK)
            srv_log_msg("warn", "example %s is not a valid unit: %s %s", path,
                        rep.n ? rep.errors[0].where : "", rep.n ? rep.errors[0].detail : "");
        else if (srv_db_unit_insert(db, api_unit_name(u), body, &id, &err) != CORE_OK)
            srv_log_msg("warn", "example %s: %s", path, err.detail);
        else
            srv_log_msg("info", "loaded example unit %lld from %s", (long long)id, names[i]);
        api_unit_destroy(u);
        free(body);
        free(names[i]);
    }
}

static void load_openapi(srv_ctx *ctx)
{
    core_err err;
    core_err_clear(&err);
    if (srv_cli_read_file(ctx->cfg.openapi_path, API_MAX_BODY_BYTES, &ctx->openapi_json,
                          &ctx->openapi_len, &err) != CORE_OK)
        srv_log_msg("warn", "openapi document: %s", err.detail);
}

static void write_port_file(const char *path, const char *host, unsigned port)
{
    char tmp[SRV_PATH_MAX + 8];
    FILE *f;
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    f = fopen(tmp, "w");
    if (!f || fprintf(f, "%u\n", port) < 0 || fclose(f) != 0 || rename(tmp, path) != 0)
        srv_log_msg("warn", "cannot write port file %s", path);
    (void)host;
}

static int serve(int argc, char **argv)
{
    static srv_ctx ctx; /* large (metrics arrays); lives for the whole process */
    char api_dir[2048];
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    sigset_t sigs;
    int sig = 0, status = 1;
    sqlite3 *db = NULL;
    srv_http *http = NULL;
    core_err err;
    int64_t *ids = NULL;
    size_t n_ids = 0;
    int applied = 0;

    memset(&ctx, 0, sizeof ctx);
    core_err_clear(&err);
    snprintf(ctx.cfg.db_path, sizeof ctx.cfg.db_path, "var/hydrorotor.db");
    snprintf(ctx.cfg.listen_host, sizeof ctx.cfg.listen_host, "127.0.0.1");
    ctx.cfg.port = 8080;
    ctx.cfg.workers = cores > 0 ? (size_t)cores : 1;
    ctx.cfg.http_threads = cores > 2 ? (size_t)cores : 2;
    ctx.cfg.queue_max = QUEUE_MAX_DEFAULT;
    ctx.cfg.body_max = API_MAX_BODY_BYTES;
    find_dir("web", ctx.cfg.web_dir, sizeof ctx.cfg.web_dir);
    find_dir("migrations", ctx.cfg.migrations_dir, sizeof ctx.cfg.migrations_dir);
    find_dir("api", api_dir, sizeof api_dir);
    snprintf(ctx.cfg.openapi_path, sizeof ctx.cfg.openapi_path, "%s/openapi.json", api_dir);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v)
            return serve_usage("option without a value");
        if (strcmp(a, "--db") == 0)
            snprintf(ctx.cfg.db_path, sizeof ctx.cfg.db_path, "%s", v);
        else if (strcmp(a, "--listen") == 0) {
            if (!parse_listen(v, &ctx.cfg))
                return serve_usage("--listen wants ADDR:PORT");
        } else if (strcmp(a, "--workers") == 0) {
            if (!parse_size(v, 1, 256, &ctx.cfg.workers))
                return serve_usage("--workers wants an integer in [1, 256]");
        } else if (strcmp(a, "--http-threads") == 0) {
            if (!parse_size(v, 1, 256, &ctx.cfg.http_threads))
                return serve_usage("--http-threads wants an integer in [1, 256]");
        } else if (strcmp(a, "--queue-max") == 0) {
            if (!parse_size(v, 1, 1000000, &ctx.cfg.queue_max))
                return serve_usage("--queue-max wants an integer in [1, 1000000]");
        } else if (strcmp(a, "--examples") == 0)
            snprintf(ctx.cfg.examples_dir, sizeof ctx.cfg.examples_dir, "%s", v);
        else if (strcmp(a, "--web") == 0)
            snprintf(ctx.cfg.web_dir, sizeof ctx.cfg.web_dir, "%s", v);
        else if (strcmp(a, "--migrations") == 0)
            snprintf(ctx.cfg.migrations_dir, sizeof ctx.cfg.migrations_dir, "%s", v);
        else if (strcmp(a, "--port-file") == 0)
            snprintf(ctx.cfg.port_file, sizeof ctx.cfg.port_file, "%s", v);
        else
            return serve_usage("unknown option");
        i++;
    }

    /* process-wide setup before any thread (STYLE T2) */
    if (sqlite3_config(SQLITE_CONFIG_MULTITHREAD) != SQLITE_OK ||
        sqlite3_initialize() != SQLITE_OK) {
        fprintf(stderr, "hydrorotor: cannot configure SQLite\n");
        return 1;
    }
    sigemptyset(&sigs);
    sigaddset(&sigs, SIGINT);
    sigaddset(&sigs, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &sigs, NULL); /* inherited by every thread; main sigwaits */
    signal(SIGPIPE, SIG_IGN);
    if (pthread_mutex_init(&ctx.fft_mu, NULL) != 0) {
        fprintf(stderr, "hydrorotor: cannot create a mutex\n");
        return 1;
    }
    if (!(ctx.units = srv_units_open(&err)))
        srv_log_msg("warn", "%s", err.detail); /* quantity strings are then refused */
    if (pthread_key_create(&ctx.db_key, close_thread_db) != 0)
        return 1;
    ctx.db_key_ok = 1;

    {
        /* the database's directory (var/ by default) is made on the first start */
        char dir[SRV_PATH_MAX];
        char *slash;
        snprintf(dir, sizeof dir, "%s", ctx.cfg.db_path);
        if ((slash = strrchr(dir, '/')) != NULL && slash != dir) {
            *slash = '\0';
            if (!is_dir(dir) && mkdir(dir, 0755) != 0)
                srv_log_msg("warn", "cannot create %s: %s", dir, strerror(errno));
        }
    }
    if (!(db = srv_db_open(ctx.cfg.db_path, &err))) {
        srv_log_msg("error", "cannot open database %s: %s", ctx.cfg.db_path, err.detail);
        goto out;
    }
    if (srv_db_migrate(db, ctx.cfg.migrations_dir, &applied, &err) != CORE_OK) {
        srv_log_msg("error", "migrations from %s: %s", ctx.cfg.migrations_dir, err.detail);
        goto out;
    }
    if (applied)
        srv_log_msg("info", "applied %d migration(s)", applied);
    if (ctx.cfg.examples_dir[0])
        load_examples(db, ctx.cfg.examples_dir);
    if (!(ctx.web = srv_static_load(ctx.cfg.web_dir, &err))) {
        srv_log_msg("error", "web dir %s: %s", ctx.cfg.web_dir, err.detail);
        goto out;
    }
    load_openapi(&ctx);
    if (!(ctx.queue = srv_queue_create(ctx.cfg.queue_max, &err)))
        goto out;
    /* jobs accepted before a crash or stop: running ones back to queued, all re-enqueued */
    if (srv_db_job_recover(db, &ids, &n_ids, &err) != CORE_OK) {
        srv_log_msg("error", "job recovery: %s", err.detail);
        goto out;
    }
    for (size_t i = 0; i < n_ids; i++)
        srv_queue_push_job_uncapped(ctx.queue, ids[i], NULL);
    if (n_ids)
        srv_log_msg("info", "re-queued %zu job(s) from the database", n_ids);
    free(ids);
    if (!(ctx.pool = srv_pool_create(&ctx, ctx.cfg.workers, &err))) {
        srv_log_msg("error", "worker pool: %s", err.detail);
        goto out;
    }
    if (!(http = srv_http_start(&ctx, &err))) {
        srv_log_msg("error", "%s", err.detail);
        goto out_pool;
    }
    fprintf(stderr, "listening on %s:%u\n", ctx.cfg.listen_host, srv_http_port(http));
    srv_log_msg("info", "%zu workers, %zu http threads, queue max %zu, db %s, web %s (%zu files)",
                ctx.cfg.workers, ctx.cfg.http_threads, ctx.cfg.queue_max, ctx.cfg.db_path,
                ctx.cfg.web_dir, srv_static_count(ctx.web));
    if (ctx.cfg.port_file[0])
        write_port_file(ctx.cfg.port_file, ctx.cfg.listen_host, srv_http_port(http));

    while (sigwait(&sigs, &sig) != 0)
        ;
    srv_log_msg("info", "signal %d: stopping", sig);
    srv_http_stop(http); /* stop accepting, finish in-flight requests */
    status = 0;
out_pool:
    srv_pool_stop(ctx.pool); /* running jobs stop at a step boundary, back to queued */
    srv_pool_destroy(ctx.pool);
out:
    srv_queue_destroy(ctx.queue);
    srv_static_destroy(ctx.web);
    free(ctx.openapi_json);
    srv_db_close(db);
    srv_units_close(ctx.units);
    if (status == 0)
        srv_log_msg("info", "stopped cleanly");
    return status;
}

/* BLAS must run single-threaded beside the worker pool (STYLE T5), but OpenBLAS reads
 * OPENBLAS_NUM_THREADS when the library loads, before main: when it is unset, set it and
 * re-execute ourselves once. A failed exec just runs on. */
static void pin_blas_threads(char **argv)
{
    if (getenv("OPENBLAS_NUM_THREADS"))
        return;
    setenv("OPENBLAS_NUM_THREADS", "1", 1);
    if (!getenv("OMP_NUM_THREADS"))
        setenv("OMP_NUM_THREADS", "1", 1);
    execv("/proc/self/exe", argv);
}

int main(int argc, char **argv)
{
    const char *cmd = argc > 1 ? argv[1] : "";
    if (strcmp(cmd, "serve") == 0 || strcmp(cmd, "analyze") == 0 || strcmp(cmd, "report") == 0)
        pin_blas_threads(argv);
    /* LAPACKE's NaN check is one process-wide static: set once, before threads (STYLE M4);
     * core checks finiteness itself before every LAPACK call. */
    LAPACKE_set_nancheck(0);
    if (strcmp(cmd, "serve") == 0)
        return serve(argc - 1, argv + 1);
    if (strcmp(cmd, "analyze") == 0) {
        sqlite3_config(SQLITE_CONFIG_MULTITHREAD);
        return srv_cli_analyze(argc - 1, argv + 1);
    }
    if (strcmp(cmd, "validate") == 0)
        return srv_cli_validate(argc - 1, argv + 1);
    if (strcmp(cmd, "import") == 0 || strcmp(cmd, "export") == 0) /* server/cli_design.c */
        return srv_cli_ross(argc - 1, argv + 1);
    if (strcmp(cmd, "report") == 0)
        return srv_cli_report(argc - 1, argv + 1);
    fprintf(stderr,
            "usage: hydrorotor serve [--db PATH] [--listen ADDR:PORT] [--workers N] ...\n"
            "       hydrorotor analyze UNIT.json REQUEST.json [-o RESULT.json] [--svg DIR]\n"
            "       hydrorotor validate UNIT.json\n"
            "       hydrorotor import ross ROTOR.json [-o UNIT.json]\n"
            "       hydrorotor export ross UNIT.json [-o ROTOR.json]\n"
            "       hydrorotor report UNIT.json [-o REPORT.html]\n");
    return 2;
}

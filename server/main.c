/* server/main.c — the only main(): `hydrorotor serve | analyze | validate`, `--help`,
 * `--version` (docs/API.md "Command line"). Process-wide setup happens here once, before any
 * thread starts (STYLE T2). */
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
#include "api/measurement.h"
#include "api/unit.h"
#include "server/admission.h"
#include "server/auth.h"
#include "server/cli.h"
#include "server/cli_design.h"
#include "server/cli_opt.h"
#include "server/http.h"
#include "server/log.h"
#include "server/quantities.h"
#include "server/queue.h"
#include "server/srv.h"
#include "server/static.h"
#include "server/store.h"
#include "server/version.h"
#include "server/worker.h"

#define QUEUE_MAX_DEFAULT 1024    /* jobs waiting before POSTs get 503 */
#define QUEUE_MAX_LIMIT   1000000 /* largest --queue-max */
#define THREADS_LIMIT     256     /* largest --workers and --http-threads */
#define JOB_TIMEOUT_LIMIT 2592000 /* largest --job-timeout: 30 days */
/* per-client caps (server/admission.h): libmicrohttpd takes ~1020 connections in all, so
 * one address may hold 64 (refused at accept past 128); 64 jobs queued or running; all
 * bodies being read share two maximal measurement uploads */
#define CONNS_PER_CLIENT_DEFAULT 64
#define JOBS_PER_CLIENT_DEFAULT  64
#define BODY_BUDGET_DEFAULT      (2 * (size_t)API_MAX_MEAS_CSV_BYTES)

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

/* --lease SECONDS (lease = 1) or --name NAME of serve and worker into cfg; 0 + msg when bad. */
static int queue_opt(srv_config *cfg, int lease, const char *v, char *msg, size_t size)
{
    size_t t;
    if (lease && parse_size(v, SRV_LEASE_MIN_S, SRV_LEASE_MAX_S, &t)) {
        cfg->lease_s = (double)t;
        return 1;
    }
    if (!lease && v[0] && strlen(v) < sizeof cfg->worker_name) {
        snprintf(cfg->worker_name, sizeof cfg->worker_name, "%s", v);
        return 1;
    }
    snprintf(msg, size,
             lease ? "--lease wants seconds in [" SRV_STR(SRV_LEASE_MIN_S) ", " SRV_STR(
                         SRV_LEASE_MAX_S) "]"
                   : "--name wants 1 to 127 characters");
    return 0;
}

/* serve's options (server/cli_opt.h): a new option is a row here and a case in serve(). */
enum {
    SERVE_DB = 1,
    SERVE_LISTEN,
    SERVE_WORKERS,
    SERVE_HTTP_THREADS,
    SERVE_QUEUE_MAX,
    SERVE_EXAMPLES,
    SERVE_WEB,
    SERVE_MIGRATIONS,
    SERVE_PORT_FILE,
    SERVE_TLS_CERT,
    SERVE_TLS_KEY,
    SERVE_CORS_ORIGIN,
    SERVE_ALLOW_ANONYMOUS,
    SERVE_METRICS_OPEN,
    SERVE_REQUIRE_IF_MATCH,
    SERVE_JOB_TIMEOUT,
    SERVE_CONNS_PER_CLIENT,
    SERVE_JOBS_PER_CLIENT,
    SERVE_BODY_BUDGET,
    SERVE_LEASE,
    SERVE_NAME
};
static const srv_opt serve_opts[] = {
    {SERVE_DB, "--db", "PATH|URL",
     "SQLite database file, created with its directory on the first start "
     "(default var/hydrorotor.db), or a PostgreSQL database postgresql://USER@HOST:PORT/DB "
     "(also postgres://; a bare postgresql:// takes libpq's PG* variables) shared by any "
     "number of serve and worker processes"},
    {SERVE_LISTEN, "--listen", "ADDR:PORT",
     "address and TCP port to serve on (default 127.0.0.1:8080; port 0 picks a free one)"},
    {SERVE_WORKERS, "--workers", "N",
     "analysis worker threads, 0.." SRV_STR(THREADS_LIMIT) " (default: one per core; 0 = HTTP "
                                                           "only, jobs run in `hydrorotor "
                                                           "worker` processes)"},
    {SERVE_HTTP_THREADS, "--http-threads", "N",
     "HTTP threads of libmicrohttpd's pool, 1.." SRV_STR(
         THREADS_LIMIT) " (default: one per core, at least 2)"},
    {SERVE_QUEUE_MAX, "--queue-max", "N",
     "queued jobs accepted before POSTs get 503 + Retry-After, 1.." SRV_STR(
         QUEUE_MAX_LIMIT) " (default " SRV_STR(QUEUE_MAX_DEFAULT) ")"},
    {SERVE_EXAMPLES, "--examples", "DIR",
     "on the first start (no units stored yet) store every unit DIR/*.json that validates"},
    {SERVE_WEB, "--web", "DIR", "the dashboard's files (default: web/ beside the binary)"},
    {SERVE_MIGRATIONS, "--migrations", "DIR",
     "SQL migrations applied at start-up (default: migrations/ beside the binary)"},
    {SERVE_PORT_FILE, "--port-file", "PATH",
     "write the port actually bound to PATH once listening (for --listen ADDR:0)"},
    {SERVE_TLS_CERT, "--tls-cert", "FILE",
     "serve HTTPS (TLS 1.2+) with this PEM certificate chain; needs --tls-key"},
    {SERVE_TLS_KEY, "--tls-key", "FILE",
     "the certificate's PEM private key; refused when others may read it"},
    {SERVE_CORS_ORIGIN, "--cors-origin", "ORIGIN",
     "allow browser calls from this exact origin (https://host:port); repeatable, at most "
     "16, no wildcard"},
    {SERVE_ALLOW_ANONYMOUS, "--allow-anonymous", NULL,
     "serve without tokens on a non-loopback address (anyone who reaches it may write; "
     "warned at every start and in /healthz)"},
    {SERVE_METRICS_OPEN, "--metrics-open", NULL, "serve /metrics without a token"},
    {SERVE_REQUIRE_IF_MATCH, "--require-if-match", NULL,
     "a PUT of a unit without If-Match is refused (428)"},
    {SERVE_JOB_TIMEOUT, "--job-timeout", "SECONDS",
     "wall-time limit of one job, 0.." SRV_STR(
         JOB_TIMEOUT_LIMIT) "; a job past it fails with a "
                            "problem document saying so (default 0: none)"},
    {SERVE_CONNS_PER_CLIENT, "--max-conns-per-client", "N",
     "open connections of one client address before 429 (refused at accept past twice that), "
     "0 = no cap (default " SRV_STR(CONNS_PER_CLIENT_DEFAULT) ")"},
    {SERVE_JOBS_PER_CLIENT, "--max-jobs-per-client", "N",
     "queued or running jobs of one client before 429, 0 = no cap (default " SRV_STR(
         JOBS_PER_CLIENT_DEFAULT) ")"},
    {SERVE_BODY_BUDGET, "--body-budget", "BYTES",
     "bytes of all request bodies being read at once before 503, 0 = no cap (default: two "
     "maximal measurement uploads)"},
    {SERVE_LEASE, "--lease", "SECONDS",
     "PostgreSQL: how long a claimed job stays leased without a heartbeat before another "
     "worker claims it, " SRV_STR(SRV_LEASE_MIN_S) ".." SRV_STR(SRV_LEASE_MAX_S) " (default 30)"},
    {SERVE_NAME, "--name", "NAME",
     "PostgreSQL: this process's name in the queue (claimed_by; default HOST:PID)"},
    {0, NULL, NULL, NULL},
};
static const srv_cmd serve_cmd = {
    "serve",
    "",
    "Serve the HTTP API (/api/v1, docs/API.md) and the dashboard until SIGINT or SIGTERM.",
    "Jobs run on a pool of worker threads; every accepted job is stored in the database first, "
    "so jobs that were running when the server stopped are queued again at the next start. "
    "Logs are JSON lines on stderr. BLAS runs single-threaded (OPENBLAS_NUM_THREADS=1).",
    serve_opts,
    "hydrorotor serve --db var/hydrorotor.db --listen 127.0.0.1:8080 --examples examples\n"
    "curl -s http://127.0.0.1:8080/healthz",
    "0 stopped cleanly by a signal; 1 could not start (database, migrations, port);\n"
    "2 bad command line",
};

static void close_thread_db(void *p)
{
    srv_store_close(p);
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* First start only (no units yet): store every .json file of dir that validates. */
static void load_examples(srv_store *db, const char *dir)
{
    int64_t n_units = 0;
    core_err err;
    DIR *d;
    struct dirent *de;
    char *names[256];
    size_t n = 0;
    core_err_clear(&err);
    if (srv_store_unit_count(db, &n_units, &err) != CORE_OK || n_units > 0)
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
        else if (srv_store_unit_insert(db, api_unit_name(u), body, &id, &err) != CORE_OK)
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

/* The store of cfg->db_path, migrated (server/store.h): an SQLite file's directory (var/ by
 * default) is made on the first start; a PostgreSQL URL makes the queue the shared one.
 * NULL when it cannot be opened or migrated (logged). */
static srv_store *open_store(srv_config *cfg)
{
    core_err err;
    srv_store *db;
    int applied = 0;
    core_err_clear(&err);
    cfg->shared_queue = srv_store_is_pg(cfg->db_path);
    if (cfg->lease_s <= 0)
        cfg->lease_s = SRV_LEASE_S;
    if (!cfg->shared_queue) {
        char dir[SRV_PATH_MAX];
        char *slash;
        snprintf(dir, sizeof dir, "%s", cfg->db_path);
        if ((slash = strrchr(dir, '/')) != NULL && slash != dir) {
            *slash = '\0';
            if (!is_dir(dir) && mkdir(dir, 0755) != 0)
                srv_log_msg("warn", "cannot create %s: %s", dir, strerror(errno));
        }
    }
    if (!(db = srv_store_open(cfg->db_path, cfg->worker_name, &err))) {
        /* a URL may carry a password: the log names the engine, not the URL */
        srv_log_msg("error", "cannot open the %s database%s%s: %s",
                    srv_store_engine_name(cfg->shared_queue ? SRV_ENGINE_PG : SRV_ENGINE_SQLITE),
                    cfg->shared_queue ? "" : " ", cfg->shared_queue ? "" : cfg->db_path,
                    err.detail);
        return NULL;
    }
    if (srv_store_migrate(db, cfg->migrations_dir, &applied, &err) != CORE_OK) {
        srv_log_msg("error", "migrations from %s: %s", cfg->migrations_dir, err.detail);
        srv_store_close(db);
        return NULL;
    }
    if (applied)
        srv_log_msg("info", "applied %d migration(s)", applied);
    return db;
}

static int serve(int argc, char **argv)
{
    static srv_ctx ctx; /* large (metrics arrays); lives for the whole process */
    char api_dir[2048];
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    sigset_t sigs;
    int sig = 0, status = 1;
    srv_store *db = NULL;
    srv_http *http = NULL;
    core_err err;
    int64_t *ids = NULL;
    size_t n_ids = 0;

    memset(&ctx, 0, sizeof ctx);
    core_err_clear(&err);
    snprintf(ctx.cfg.db_path, sizeof ctx.cfg.db_path, "var/hydrorotor.db");
    snprintf(ctx.cfg.listen_host, sizeof ctx.cfg.listen_host, "127.0.0.1");
    ctx.cfg.port = 8080;
    ctx.cfg.workers = cores > 0 ? (size_t)cores : 1;
    ctx.cfg.http_threads = cores > 2 ? (size_t)cores : 2;
    ctx.cfg.queue_max = QUEUE_MAX_DEFAULT;
    ctx.cfg.body_max = API_MAX_BODY_BYTES;
    ctx.cfg.conns_per_client = CONNS_PER_CLIENT_DEFAULT;
    ctx.cfg.jobs_per_client = JOBS_PER_CLIENT_DEFAULT;
    ctx.cfg.body_budget = BODY_BUDGET_DEFAULT;
    find_dir("web", ctx.cfg.web_dir, sizeof ctx.cfg.web_dir);
    find_dir("migrations", ctx.cfg.migrations_dir, sizeof ctx.cfg.migrations_dir);
    find_dir("api", api_dir, sizeof api_dir);
    snprintf(ctx.cfg.openapi_path, sizeof ctx.cfg.openapi_path, "%s/openapi.json", api_dir);
    for (int i = 1;;) {
        const char *v;
        char msg[160];
        int id = srv_opt_next(&serve_cmd, argc, argv, &i, &v, msg, sizeof msg);
        if (id == SRV_OPT_END)
            break;
        switch (id) {
        case SRV_OPT_HELP:
            srv_cmd_help(&serve_cmd, stdout);
            return 0;
        case SRV_OPT_ERROR:
            return srv_cmd_usage_error(&serve_cmd, msg);
        case SRV_OPT_POSITIONAL:
            snprintf(msg, sizeof msg, "serve takes no arguments ('%.60s')", v);
            return srv_cmd_usage_error(&serve_cmd, msg);
        case SERVE_DB:
            snprintf(ctx.cfg.db_path, sizeof ctx.cfg.db_path, "%s", v);
            break;
        case SERVE_LISTEN:
            if (!parse_listen(v, &ctx.cfg))
                return srv_cmd_usage_error(&serve_cmd, "--listen wants ADDR:PORT");
            break;
        case SERVE_WORKERS:
            if (!parse_size(v, 0, THREADS_LIMIT, &ctx.cfg.workers))
                return srv_cmd_usage_error(
                    &serve_cmd, "--workers wants an integer in [0, " SRV_STR(THREADS_LIMIT) "]");
            break;
        case SERVE_LEASE:
        case SERVE_NAME:
            if (!queue_opt(&ctx.cfg, id == SERVE_LEASE, v, msg, sizeof msg))
                return srv_cmd_usage_error(&serve_cmd, msg);
            break;
        case SERVE_HTTP_THREADS:
            if (!parse_size(v, 1, THREADS_LIMIT, &ctx.cfg.http_threads))
                return srv_cmd_usage_error(
                    &serve_cmd,
                    "--http-threads wants an integer in [1, " SRV_STR(THREADS_LIMIT) "]");
            break;
        case SERVE_QUEUE_MAX:
            if (!parse_size(v, 1, QUEUE_MAX_LIMIT, &ctx.cfg.queue_max))
                return srv_cmd_usage_error(
                    &serve_cmd,
                    "--queue-max wants an integer in [1, " SRV_STR(QUEUE_MAX_LIMIT) "]");
            break;
        case SERVE_JOB_TIMEOUT: {
            size_t t;
            if (!parse_size(v, 0, JOB_TIMEOUT_LIMIT, &t))
                return srv_cmd_usage_error(&serve_cmd,
                                           "--job-timeout wants seconds in [0, " SRV_STR(
                                               JOB_TIMEOUT_LIMIT) "] (0 = none)");
            ctx.cfg.job_timeout_s = (double)t;
            break;
        }
        case SERVE_CONNS_PER_CLIENT:
            if (!parse_size(v, 0, 100000, &ctx.cfg.conns_per_client))
                return srv_cmd_usage_error(
                    &serve_cmd, "--max-conns-per-client wants an integer in [0, 100000]");
            break;
        case SERVE_JOBS_PER_CLIENT:
            if (!parse_size(v, 0, 1000000, &ctx.cfg.jobs_per_client))
                return srv_cmd_usage_error(
                    &serve_cmd, "--max-jobs-per-client wants an integer in [0, 1000000]");
            break;
        case SERVE_BODY_BUDGET:
            if (!parse_size(v, 0, (size_t)1 << 40, &ctx.cfg.body_budget))
                return srv_cmd_usage_error(&serve_cmd,
                                           "--body-budget wants bytes in [0, 2^40] (0 = none)");
            break;
        case SERVE_EXAMPLES:
            snprintf(ctx.cfg.examples_dir, sizeof ctx.cfg.examples_dir, "%s", v);
            break;
        case SERVE_WEB:
            snprintf(ctx.cfg.web_dir, sizeof ctx.cfg.web_dir, "%s", v);
            break;
        case SERVE_MIGRATIONS:
            snprintf(ctx.cfg.migrations_dir, sizeof ctx.cfg.migrations_dir, "%s", v);
            break;
        case SERVE_PORT_FILE:
            snprintf(ctx.cfg.port_file, sizeof ctx.cfg.port_file, "%s", v);
            break;
        case SERVE_TLS_CERT:
            snprintf(ctx.cfg.tls_cert, sizeof ctx.cfg.tls_cert, "%s", v);
            break;
        case SERVE_TLS_KEY:
            snprintf(ctx.cfg.tls_key, sizeof ctx.cfg.tls_key, "%s", v);
            break;
        case SERVE_CORS_ORIGIN:
            /* an exact origin (scheme://host[:port]); "*" is never allowed with credentials */
            if (ctx.cfg.n_cors == SRV_CORS_MAX || strlen(v) >= sizeof ctx.cfg.cors_origins[0] ||
                strstr(v, "://") == NULL || strchr(v, '*'))
                return srv_cmd_usage_error(&serve_cmd,
                                           "--cors-origin wants an origin such as "
                                           "https://host:port (at most 16, no wildcard)");
            snprintf(ctx.cfg.cors_origins[ctx.cfg.n_cors++], sizeof ctx.cfg.cors_origins[0], "%s",
                     v);
            break;
        case SERVE_ALLOW_ANONYMOUS:
            ctx.cfg.allow_anonymous = 1;
            break;
        case SERVE_METRICS_OPEN:
            ctx.cfg.metrics_open = 1;
            break;
        case SERVE_REQUIRE_IF_MATCH:
            ctx.cfg.require_if_match = 1;
            break;
        default:
            return srv_cmd_usage_error(&serve_cmd, "unhandled option");
        }
    }

    if (!ctx.cfg.tls_cert[0] != !ctx.cfg.tls_key[0])
        return srv_cmd_usage_error(&serve_cmd, "--tls-cert and --tls-key go together");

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
    /* a file-size limit (ulimit -f) must fail the write (SQLite reports it), not kill us */
    signal(SIGXFSZ, SIG_IGN);
    if (pthread_mutex_init(&ctx.fft_mu, NULL) != 0) {
        fprintf(stderr, "hydrorotor: cannot create a mutex\n");
        return 1;
    }
    if (!(ctx.units = srv_units_open(&err)))
        srv_log_msg("warn", "%s", err.detail); /* quantity strings are then refused */
    if (pthread_key_create(&ctx.db_key, close_thread_db) != 0)
        return 1;
    ctx.db_key_ok = 1;

    if (!(db = open_store(&ctx.cfg)))
        goto out;
    {
        /* secure by default (server/auth.h): no token, no anonymous service off loopback */
        int have_tokens = 0;
        char msg[512];
        if (!(ctx.auth = srv_auth_create()) ||
            srv_store_tokens_exist(db, &have_tokens, &err) != CORE_OK) {
            srv_log_msg("error", "access control: %s", err.detail[0] ? err.detail : "no memory");
            goto out;
        }
        if (!srv_auth_listen_ok(ctx.cfg.listen_host, have_tokens, ctx.cfg.allow_anonymous, msg,
                                sizeof msg)) {
            fprintf(stderr, "hydrorotor: %s\n", msg);
            goto out;
        }
        if (!have_tokens && !srv_auth_is_loopback(ctx.cfg.listen_host)) {
            ctx.anonymous_exposed = 1;
            srv_log_msg("warn",
                        "--allow-anonymous: anyone who reaches %s can read, change and "
                        "delete everything; create a token to turn access control on",
                        ctx.cfg.listen_host);
        }
    }
    if (ctx.cfg.examples_dir[0]) {
        /* front ends starting together on one empty database: one of them loads them */
        core_err lk;
        core_err_clear(&lk);
        if (srv_store_lock(db, SRV_LOCK_EXAMPLES, 1, &lk) == CORE_OK) {
            load_examples(db, ctx.cfg.examples_dir);
            srv_store_lock(db, SRV_LOCK_EXAMPLES, 0, &lk);
        } else
            srv_log_msg("warn", "examples not loaded: %s", lk.detail);
    }
    if (!(ctx.web = srv_static_load(ctx.cfg.web_dir, &err))) {
        srv_log_msg("error", "web dir %s: %s", ctx.cfg.web_dir, err.detail);
        goto out;
    }
    load_openapi(&ctx);
    if (!(ctx.queue = srv_queue_create(ctx.cfg.queue_max, &err)))
        goto out;
    if (!(ctx.adm = srv_adm_create(ctx.cfg.conns_per_client, ctx.cfg.jobs_per_client,
                                   ctx.cfg.body_budget, &err)))
        goto out;
    /* jobs accepted before a crash or stop: running ones back to queued, all re-enqueued */
    if (srv_store_job_recover(db, &ids, &n_ids, &err) != CORE_OK) {
        srv_log_msg("error", "job recovery: %s", err.detail);
        goto out;
    }
    for (size_t i = 0; i < n_ids; i++)
        srv_queue_push_job_uncapped(ctx.queue, ids[i], NULL);
    if (n_ids)
        srv_log_msg("info", "re-queued %zu job(s) from the database", n_ids);
    free(ids);
    if (ctx.cfg.workers > 0 && !(ctx.pool = srv_pool_create(&ctx, ctx.cfg.workers, &err))) {
        srv_log_msg("error", "worker pool: %s", err.detail);
        goto out;
    }
    if (!(http = srv_http_start(&ctx, &err))) {
        srv_log_msg("error", "%s", err.detail);
        goto out_pool;
    }
    fprintf(stderr, "listening on %s:%u\n", ctx.cfg.listen_host, srv_http_port(http));
    srv_log_msg("info", "%zu workers, %zu http threads, queue max %zu, db %s, web %s (%zu files)",
                ctx.cfg.workers, ctx.cfg.http_threads, ctx.cfg.queue_max,
                ctx.cfg.shared_queue ? "postgresql" : ctx.cfg.db_path, ctx.cfg.web_dir,
                srv_static_count(ctx.web));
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
    srv_adm_destroy(ctx.adm);
    srv_static_destroy(ctx.web);
    free(ctx.openapi_json);
    srv_auth_destroy(ctx.auth);
    srv_store_close(db);
    srv_units_close(ctx.units);
    if (status == 0)
        srv_log_msg("info", "stopped cleanly");
    return status;
}

/* ---- hydrorotor worker: jobs from the shared queue, no HTTP --------------------------------- */

enum {
    WORKER_DB = 1,
    WORKER_THREADS,
    WORKER_NAME,
    WORKER_LEASE,
    WORKER_MIGRATIONS,
    WORKER_TIMEOUT
};
static const srv_opt worker_opts[] = {
    {WORKER_DB, "--db", "URL",
     "the shared PostgreSQL database, postgresql://USER@HOST:PORT/DB (also postgres://; a "
     "bare postgresql:// takes libpq's PG* variables); required"},
    {WORKER_THREADS, "--threads", "N",
     "job threads, 1.." SRV_STR(THREADS_LIMIT) " (default: one per core)"},
    {WORKER_NAME, "--name", "NAME",
     "this worker's name in the queue (claimed_by; default HOST:PID)"},
    {WORKER_LEASE, "--lease", "SECONDS",
     "how long a claimed job stays leased without a heartbeat, " SRV_STR(
         SRV_LEASE_MIN_S) ".." SRV_STR(SRV_LEASE_MAX_S) " (default 30)"},
    {WORKER_MIGRATIONS, "--migrations", "DIR",
     "SQL migrations applied at start-up (default: migrations/ beside the binary)"},
    {WORKER_TIMEOUT, "--job-timeout", "SECONDS",
     "wall-time limit of one job, 0.." SRV_STR(JOB_TIMEOUT_LIMIT) " (default 0: none)"},
    {0, NULL, NULL, NULL},
};
static const srv_cmd worker_cmd = {
    "worker",
    "",
    "Run analysis jobs from a shared PostgreSQL queue (no HTTP) until SIGINT or SIGTERM.",
    "Claims jobs with SELECT ... FOR UPDATE SKIP LOCKED, holds each under a lease renewed by "
    "a heartbeat, and wakes on LISTEN/NOTIFY (polling every second as a fallback). A job whose "
    "worker dies is claimed again by another once its lease runs out. SIGTERM stops claiming, "
    "puts the running jobs back in the queue at their next step and exits 0.",
    worker_opts,
    "hydrorotor worker --db postgresql://hydrorotor@db:5432/hydrorotor --threads 4 --name node-2",
    "0 stopped cleanly by a signal; 1 could not start (database, migrations); 2 bad command line",
};

static int worker(int argc, char **argv)
{
    static srv_ctx ctx;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    sigset_t sigs;
    int sig = 0, status = 1;
    srv_store *db = NULL;
    core_err err;
    memset(&ctx, 0, sizeof ctx);
    core_err_clear(&err);
    ctx.cfg.workers = cores > 0 ? (size_t)cores : 1;
    find_dir("migrations", ctx.cfg.migrations_dir, sizeof ctx.cfg.migrations_dir);
    for (int i = 1;;) {
        const char *v;
        char msg[160];
        size_t t;
        int id = srv_opt_next(&worker_cmd, argc, argv, &i, &v, msg, sizeof msg);
        if (id == SRV_OPT_END)
            break;
        switch (id) {
        case SRV_OPT_HELP:
            srv_cmd_help(&worker_cmd, stdout);
            return 0;
        case SRV_OPT_ERROR:
            return srv_cmd_usage_error(&worker_cmd, msg);
        case SRV_OPT_POSITIONAL:
            snprintf(msg, sizeof msg, "worker takes no arguments ('%.60s')", v);
            return srv_cmd_usage_error(&worker_cmd, msg);
        case WORKER_DB:
            snprintf(ctx.cfg.db_path, sizeof ctx.cfg.db_path, "%s", v);
            break;
        case WORKER_THREADS:
            if (!parse_size(v, 1, THREADS_LIMIT, &ctx.cfg.workers))
                return srv_cmd_usage_error(
                    &worker_cmd, "--threads wants an integer in [1, " SRV_STR(THREADS_LIMIT) "]");
            break;
        case WORKER_NAME:
        case WORKER_LEASE:
            if (!queue_opt(&ctx.cfg, id == WORKER_LEASE, v, msg, sizeof msg))
                return srv_cmd_usage_error(&worker_cmd, msg);
            break;
        case WORKER_MIGRATIONS:
            snprintf(ctx.cfg.migrations_dir, sizeof ctx.cfg.migrations_dir, "%s", v);
            break;
        case WORKER_TIMEOUT:
            if (!parse_size(v, 0, JOB_TIMEOUT_LIMIT, &t))
                return srv_cmd_usage_error(&worker_cmd,
                                           "--job-timeout wants seconds in [0, " SRV_STR(
                                               JOB_TIMEOUT_LIMIT) "] (0 = none)");
            ctx.cfg.job_timeout_s = (double)t;
            break;
        default:
            return srv_cmd_usage_error(&worker_cmd, "unhandled option");
        }
    }
    /* an SQLite file belongs to one serve process: workers elsewhere cannot share it */
    if (!srv_store_is_pg(ctx.cfg.db_path))
        return srv_cmd_usage_error(&worker_cmd,
                                   "worker needs --db postgresql://... (the shared queue)");
    sigemptyset(&sigs);
    sigaddset(&sigs, SIGINT);
    sigaddset(&sigs, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &sigs, NULL);
    signal(SIGPIPE, SIG_IGN);
    if (pthread_mutex_init(&ctx.fft_mu, NULL) != 0)
        return 1;
    if (!(ctx.units = srv_units_open(&err)))
        srv_log_msg("warn", "%s", err.detail);
    if (!(db = open_store(&ctx.cfg)))
        goto out;
    /* the chunk lane of this process's jobs; no job ids go through it (the queue is shared) */
    if (!(ctx.queue = srv_queue_create(1, &err)) ||
        !(ctx.pool = srv_pool_create(&ctx, ctx.cfg.workers, &err))) {
        srv_log_msg("error", "worker pool: %s", err.detail);
        goto out;
    }
    srv_log_msg("info", "worker %s: %zu threads on the shared queue, lease %.0f s",
                srv_store_owner(db), ctx.cfg.workers, ctx.cfg.lease_s);
    while (sigwait(&sigs, &sig) != 0)
        ;
    srv_log_msg("info", "signal %d: stopping (running jobs go back to the queue)", sig);
    status = 0;
out:
    srv_pool_stop(ctx.pool);
    srv_pool_destroy(ctx.pool);
    srv_queue_destroy(ctx.queue);
    srv_store_close(db);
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

/* The subcommands, in the order `hydrorotor --help` lists them. */
static const srv_cmd *const commands[] = {
    &serve_cmd,          &worker_cmd,         &srv_cli_analyze_cmd, &srv_cli_validate_cmd,
    &srv_cli_report_cmd, &srv_cli_import_cmd, &srv_cli_export_cmd,  &srv_cli_token_cmd};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void program_help(FILE *f)
{
    fprintf(f, "usage: hydrorotor COMMAND [OPTIONS] [ARGUMENTS]\n"
               "       hydrorotor COMMAND --help | --help | --version\n\n"
               "Rotor dynamics of vertical hydropower units: the same JSON over HTTP (serve) and\n"
               "on the command line (analyze, validate). Units are SI; see docs/API.md.\n\n"
               "commands:\n");
    for (size_t i = 0; i < N_COMMANDS; i++)
        fprintf(f, "  %-10s  %s\n", commands[i]->name, commands[i]->summary);
    fprintf(f, "\noptions:\n"
               "  -h, --help      show this help and exit 0 (COMMAND --help: that command's)\n"
               "  -V, --version   version, git revision and library versions; exit 0\n\n"
               "examples:\n"
               "  hydrorotor validate examples/kaplan_45mw.json\n"
               "  hydrorotor analyze examples/kaplan_45mw.json "
               "examples/requests/kaplan_45mw_campbell.json \\\n"
               "      -o campbell.json --svg plots\n"
               "  hydrorotor serve --examples examples\n");
}

int main(int argc, char **argv)
{
    const char *cmd = argc > 1 ? argv[1] : "";
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        if (argc > 2 && strcmp(cmd, "help") == 0) /* hydrorotor help COMMAND */
            for (size_t i = 0; i < N_COMMANDS; i++)
                if (strcmp(argv[2], commands[i]->name) == 0) {
                    srv_cmd_help(commands[i], stdout);
                    return 0;
                }
        program_help(stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0 || strcmp(cmd, "version") == 0) {
        srv_version_print(stdout);
        return 0;
    }
    if (strcmp(cmd, "serve") == 0 || strcmp(cmd, "worker") == 0 || strcmp(cmd, "analyze") == 0 ||
        strcmp(cmd, "report") == 0)
        pin_blas_threads(argv);
    /* LAPACKE's NaN check is one process-wide static: set once, before threads (STYLE M4);
     * core checks finiteness itself before every LAPACK call. */
    LAPACKE_set_nancheck(0);
    if (strcmp(cmd, "serve") == 0)
        return serve(argc - 1, argv + 1);
    if (strcmp(cmd, "worker") == 0)
        return worker(argc - 1, argv + 1);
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
    if (strcmp(cmd, "token") == 0) {
        char mig[SRV_PATH_MAX];
        find_dir("migrations", mig, sizeof mig);
        return srv_cli_token(argc - 1, argv + 1, mig);
    }
    if (cmd[0])
        fprintf(stderr, "hydrorotor: unknown command '%.60s'\n", cmd);
    else
        fprintf(stderr, "hydrorotor: a command is needed\n");
    fprintf(stderr, "usage: hydrorotor COMMAND [OPTIONS] [ARGUMENTS] (COMMAND: ");
    for (size_t i = 0; i < N_COMMANDS; i++)
        fprintf(stderr, "%s%s", i ? ", " : "", commands[i]->name);
    fprintf(stderr, "); hydrorotor --help for more\n");
    return 2;
}

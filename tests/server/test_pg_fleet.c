/* tests/server/test_pg_fleet.c — several processes on one PostgreSQL database (issue 14): two
 * `serve --workers 0` front ends and three `worker` processes, each a real HYDROROTOR_BIN
 * process on a throw-away cluster (tests/server/pg_cluster.h):
 *  - 200 tiny modal jobs submitted through both front ends all succeed, each exactly once
 *    (one "succeeded" line in all worker logs together, one attempt in the jobs table), with
 *    the result of the one-process CLI to the byte;
 *  - chunks as tasks (server/chunks.h): a 300-chunk Campbell runs on several workers at once
 *    with the CLI's result to the byte; kill -9 of a chunk runner or of the job's holder
 *    mid-run, SIGTERM of a chunk runner and a cancel leave the job right (same bytes,
 *    done chunks not run again, no lease waited for, no row left);
 *  - the database restarted mid-run (pg_ctl stop -m fast, start): 503 while it is down,
 *    every job accepted before and after succeeds;
 *  - two processes migrating one empty database at once apply each migration once (counted
 *    in PostgreSQL's own statement log, not in the server's bookkeeping).
 * Skipped with "SKIPPED: no PostgreSQL" only when the server binaries are absent. */
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "tests/server/http_client.h"
#include "tests/server/pg_cluster.h"
#include "tests/t.h"

extern char **environ;

enum { FRONTS = 2, WORKERS = 3 };

static const char modal_req[] = "{\"type\":\"modal\",\"speed_rpm\":150,\"modes\":4}";
/* 600 speeds: the 300 chunks of two speeds, queue tasks of their own
 * (server/chunks.h, SRV_CHUNK_TASKS_MAX) that every worker runs */
static const char campbell_600[] =
    "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":250,\"steps\":600},\"modes\":4}";
/* 1000 speeds (API_MAX_SPEEDS 1001): 300 chunks of three or four, a longer job to stop a worker in
 */
static const char campbell_1000[] =
    "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":250,\"steps\":1000},\"modes\":4}";
enum { N_TASKS = 300 };

typedef struct fleet_worker {
    pid_t pid;
    char name[16];
    char log[300];
} fleet_worker;

typedef struct fleet {
    pgc_cluster pg;
    tc_server front[FRONTS];
    fleet_worker w[WORKERS];
    char *unit; /* examples/kaplan_45mw.json */
} fleet;

static void nap_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *b = NULL;
    long n;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (b = malloc((size_t)n + 1)) != NULL) {
        size_t got = fread(b, 1, (size_t)n, f);
        b[got] = '\0';
    }
    fclose(f);
    return b;
}

/* `hydrorotor worker --db URL --threads 1 --name NAME [--lease S]`, stderr to its log. */
static int worker_start(fleet_worker *w, const char *url, const char *dir, int i, const char *lease)
{
    posix_spawn_file_actions_t fa;
    snprintf(w->name, sizeof w->name, "w%d", i);
    snprintf(w->log, sizeof w->log, "%s/worker-%d.log", dir, i);
    const char *argv[] = {tc_bin(), "worker", "--db",    url,   "--threads", "1",
                          "--name", w->name,  "--lease", lease, NULL};
    if (!lease)
        argv[8] = NULL; /* the default lease (server/worker.h) */
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, w->log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    fflush(stdout);
    int rc = posix_spawn(&w->pid, argv[0], &fa, NULL, (char *const *)argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        w->pid = 0;
    return rc == 0 ? 0 : -1;
}

/* SIGTERM (the clean stop: running chunks go back to the queue); the exit status, -1 when it
 * had to be killed or was already gone. */
static int worker_stop(fleet_worker *w)
{
    int st;
    if (w->pid <= 0)
        return -1;
    kill(w->pid, SIGTERM);
    for (int i = 0; i < 600; i++, nap_ms(100))
        if (waitpid(w->pid, &st, WNOHANG) == w->pid) {
            w->pid = 0;
            return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        }
    kill(w->pid, SIGKILL);
    waitpid(w->pid, &st, 0);
    w->pid = 0;
    return -1;
}

static void worker_dump(const fleet_worker *w)
{
    char *t = slurp(w->log);
    size_t n = t ? strlen(t) : 0;
    printf("---- %s (%s), last bytes ----\n%s\n", w->name, w->log,
           t ? t + (n > 4000 ? n - 4000 : 0) : "");
    free(t);
}

/* Cluster, `fronts` front ends and `workers` worker processes. 0 on success; on failure the
 * logs are printed and whatever started is stopped by fleet_down. */
static int fleet_up(fleet *f, int fronts, int workers, const char *lease)
{
    char path[300];
    /* HTTP only; this one test address stands for the many clients of a fleet, so no
     * per-client cap on queued jobs (docs/API.md) */
    const char *extra[] = {"--workers", "0", "--max-jobs-per-client", "0", NULL};
    memset(f, 0, sizeof *f);
    snprintf(path, sizeof path, "%s/examples/kaplan_45mw.json", t_srcdir());
    f->unit = slurp(path);
    if (!f->unit || pgc_start(&f->pg) != 0) {
        printf("cannot start PostgreSQL (or read %s)\n", path);
        return -1;
    }
    for (int i = 0; i < fronts; i++) {
        if (tc_server_init(&f->front[i]) != 0)
            return -1;
        snprintf(f->front[i].db, sizeof f->front[i].db, "%s", f->pg.url);
        if (tc_server_start(&f->front[i], extra) != 0) {
            printf("front end %d did not start\n", i);
            tc_server_dump_log(&f->front[i]);
            return -1;
        }
    }
    for (int i = 0; i < workers; i++)
        if (worker_start(&f->w[i], f->pg.url, f->front[0].dir, i, lease) != 0)
            return -1;
    return 0;
}

/* Stop everything: workers by SIGTERM (exit 0 expected when clean), front ends, cluster. */
static void fleet_down(fleet *f, int expect_clean)
{
    for (int i = 0; i < WORKERS; i++) {
        if (f->w[i].pid <= 0)
            continue;
        int rc = worker_stop(&f->w[i]);
        if (expect_clean) {
            T_CHECK_EQ(rc, 0);
            if (rc != 0)
                worker_dump(&f->w[i]);
        }
    }
    for (int i = FRONTS - 1; i >= 0; i--) {
        if (f->front[i].pid > 0) {
            int rc = tc_server_stop(&f->front[i]);
            if (expect_clean) {
                T_CHECK_EQ(rc, 0);
                if (rc != 0)
                    tc_server_dump_log(&f->front[i]);
            }
        }
        tc_server_cleanup(&f->front[i]);
    }
    pgc_destroy(&f->pg);
    free(f->unit);
}

static cJSON *resp_json(const tc_resp *r)
{
    return r->body ? cJSON_ParseWithLength(r->body, r->len) : NULL;
}

static long json_long(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? (long)v->valuedouble : 0;
}

/* POST body to path; the new id on `want` (201 unit, 202 job), else 0 (*status = the code). */
static long post_id(unsigned port, const char *path, const char *body, int want, int *status)
{
    tc_resp r;
    long id = 0;
    if (tc_json(port, "POST", path, body, &r) == 0 && r.status == want) {
        cJSON *o = resp_json(&r);
        id = json_long(o, "id");
        cJSON_Delete(o);
    }
    if (status)
        *status = r.status;
    tc_resp_fini(&r);
    return id;
}

static long submit(unsigned port, long unit, const char *req, int *status)
{
    char path[80];
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    return post_id(port, path, req, 202, status);
}

/* GET path's body when 200 (caller frees), else NULL. A 503 is asked again a few times:
 * after a database restart each HTTP thread's connection fails once before it reconnects. */
static char *get_body(unsigned port, const char *path)
{
    char *b = NULL;
    for (int tries = 0; tries < 20 && !b; tries++) {
        tc_resp r;
        int got = tc_get(port, path, &r) == 0 ? r.status : 0;
        if (got == 200) {
            b = r.body;
            r.body = NULL;
        }
        tc_resp_fini(&r);
        if (got != 503)
            break;
        nap_ms(100);
    }
    return b;
}

/* The job's status through this front end into buf ("" when unreadable). */
static const char *status_of(unsigned port, long jid, char *buf, size_t size)
{
    char path[64];
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    char *b = get_body(port, path);
    cJSON *o = b ? cJSON_Parse(b) : NULL;
    const cJSON *s = cJSON_GetObjectItemCaseSensitive(o, "status");
    snprintf(buf, size, "%s", cJSON_IsString(s) ? s->valuestring : "");
    cJSON_Delete(o);
    free(b);
    return buf;
}

static char *result_of(unsigned port, long jid)
{
    char path[64];
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result", jid);
    return get_body(port, path);
}

/* Count of jobs in the database with this status; waits until it reaches want or timeout_s. */
static long wait_db_count(const pgc_cluster *pg, const char *where, long want, double timeout_s)
{
    char sql[200];
    long n = -1;
    snprintf(sql, sizeof sql, "SELECT count(*) FROM jobs WHERE %s", where);
    for (double t = 0; t < timeout_s; t += 0.2, nap_ms(200))
        if ((n = pgc_sql_long(pg, sql)) == want)
            break;
    return n;
}

/* How many lines "job <jid>: succeeded" all worker logs hold together. */
static int succeeded_lines(const fleet *f, long jid, int *per_worker)
{
    char needle[48];
    int total = 0;
    snprintf(needle, sizeof needle, "job %ld: succeeded", jid);
    for (int i = 0; i < WORKERS; i++) {
        char *t = slurp(f->w[i].log);
        for (char *p = t; p && (p = strstr(p, needle)) != NULL; p += strlen(needle)) {
            /* whole id: "job 12: succeeded" must not count inside "job 112: succeeded" */
            if (p == t || p[-1] == ' ' || p[-1] == '\n') {
                total++;
                if (per_worker)
                    per_worker[i]++;
            }
        }
        free(t);
    }
    return total;
}

/* The one-process CLI result (SQLite-free, one chunk) for unit + request (caller frees). */
static char *cli_result(const char *dir, const char *unit, const char *req)
{
    char up[300], rp[300], *out = NULL;
    snprintf(up, sizeof up, "%s/unit.json", dir);
    snprintf(rp, sizeof rp, "%s/request.json", dir);
    if (tc_write_file(up, unit) != 0 || tc_write_file(rp, req) != 0)
        return NULL;
    const char *args[] = {"analyze", up, rp, "--chunks", "1", NULL};
    if (tc_run(args, &out, NULL) != 0) {
        free(out);
        return NULL;
    }
    for (size_t n = strlen(out); n && out[n - 1] == '\n'; n--)
        out[n - 1] = '\0';
    return out;
}

/* The job's result through port equals the CLI's to the byte (and, when count_key is set,
 * has count entries under it). */
static int same_as_cli(
    const fleet *f, unsigned port, long jid, const char *req, const char *count_key, int count)
{
    char *cli = cli_result(f->front[0].dir, f->unit, req), *got = result_of(port, jid);
    int same = cli && got && strcmp(cli, got) == 0;
    if (same && count_key) {
        cJSON *o = cJSON_Parse(got);
        same = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, count_key)) == count;
        cJSON_Delete(o);
    }
    if (!same)
        printf("job %ld: result differs from the CLI's (%zu against %zu bytes)\n", jid,
               got ? strlen(got) : 0, cli ? strlen(cli) : 0);
    free(cli);
    free(got);
    return same;
}

static int fleet_skip(const char *test)
{
    return !pgc_skip(test);
}

/* A test's fleet, up: 1, or 0 when PostgreSQL is absent (skipped) or the fleet did not start
 * (a failed check; what started is stopped). */
static int fleet_start(fleet *f, const char *test, int fronts, int workers, const char *lease)
{
    if (fleet_skip(test))
        return 0;
    if (fleet_up(f, fronts, workers, lease) != 0) {
        T_CHECK(0);
        fleet_down(f, 0);
        return 0;
    }
    return 1;
}

/* ---- 200 jobs through two front ends, three workers ---------------------------------------- */

enum { N_JOBS = 200, SUBMITTERS = 4 };

typedef struct submitter {
    unsigned port;
    long unit;
    int n;
    long ids[N_JOBS];
    int accepted, other;
} submitter;

static void *submit_main(void *arg)
{
    submitter *s = arg;
    for (int i = 0; i < s->n; i++) {
        int status = 0;
        long id = submit(s->port, s->unit, modal_req, &status);
        if (id > 0)
            s->ids[s->accepted++] = id;
        else
            s->other++;
    }
    return NULL;
}

T_TEST(srv_pg_fleet_200_jobs_once)
{
    fleet f;
    submitter sub[SUBMITTERS];
    pthread_t th[SUBMITTERS];
    int accepted = 0, per_worker[WORKERS] = {0}, once = 0, twice = 0, ok_both = 0;
    if (!fleet_start(&f, "srv_pg_fleet_200_jobs_once", FRONTS, WORKERS, NULL))
        return;
    long unit = post_id(f.front[0].port, "/api/v1/units", f.unit, 201, NULL);
    T_CHECK(unit > 0);
    /* submitters 0, 2 on front end 0, 1, 3 on front end 1 */
    for (int i = 0; i < SUBMITTERS; i++) {
        sub[i] =
            (submitter){.port = f.front[i % FRONTS].port, .unit = unit, .n = N_JOBS / SUBMITTERS};
        pthread_create(&th[i], NULL, submit_main, &sub[i]);
    }
    for (int i = 0; i < SUBMITTERS; i++) {
        pthread_join(th[i], NULL);
        accepted += sub[i].accepted;
        T_CHECK_EQ(sub[i].other, 0);
    }
    T_CHECK_EQ(accepted, N_JOBS);
    T_CHECK_EQ(pgc_sql_long(&f.pg, "SELECT count(*) FROM jobs"), N_JOBS); /* 202 = committed */
    T_CHECK_EQ(wait_db_count(&f.pg, "status = 'succeeded'", N_JOBS, 600), N_JOBS);
    /* every job: succeeded as seen by the other front end, run to completion exactly once */
    for (int i = 0; i < SUBMITTERS; i++)
        for (int k = 0; k < sub[i].accepted; k++) {
            char st[32];
            long jid = sub[i].ids[k];
            int n = succeeded_lines(&f, jid, per_worker);
            once += n == 1;
            twice += n > 1;
            ok_both += strcmp(status_of(f.front[(i + 1) % FRONTS].port, jid, st, sizeof st),
                              "succeeded") == 0;
        }
    T_CHECK_EQ(once, N_JOBS);
    T_CHECK_EQ(twice, 0);
    T_CHECK_EQ(ok_both, N_JOBS);
    T_CHECK_EQ(pgc_sql_long(&f.pg, "SELECT count(*) FROM jobs WHERE attempts <> 1"), 0);
    T_CHECK_EQ(pgc_sql_long(&f.pg, "SELECT count(*) FROM results"), N_JOBS);
    printf("jobs run per worker: %d %d %d\n", per_worker[0], per_worker[1], per_worker[2]);
    for (int i = 0; i < WORKERS; i++)
        T_CHECK(per_worker[i] > 0); /* the queue is shared: every worker took some */
    /* the result through the other front end equals the one-process CLI's, to the byte */
    T_CHECK(same_as_cli(&f, f.front[1].port, sub[0].ids[0], modal_req, NULL, 0));
    fleet_down(&f, 1);
}

/* ---- chunks as tasks: one job's chunks on every worker ----------------------------------- */

/* A short lease so the killed worker's job is claimed again within seconds, long enough that a
 * busy ASan worker still renews it in time (heartbeat every third of it). */
#define KILL_LEASE_S "5"

/* The first row's first column of printf-formatted SQL as a number (-1 on any error). */
static long sql_long(const pgc_cluster *pg, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static long sql_long(const pgc_cluster *pg, const char *fmt, ...)
{
    char sql[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sql, sizeof sql, fmt, ap);
    va_end(ap);
    return pgc_sql_long(pg, sql);
}

static int worker_index(const fleet *f, const char *name)
{
    for (int i = 0; i < WORKERS && name; i++)
        if (f->w[i].pid > 0 && strcmp(name, f->w[i].name) == 0)
            return i;
    return -1;
}

/* The first worker that the printf-formatted query names, as an index; -1 after timeout_s. */
static int wait_worker(const fleet *f, double timeout_s, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int wait_worker(const fleet *f, double timeout_s, const char *fmt, ...)
{
    char sql[400];
    int idx = -1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sql, sizeof sql, fmt, ap);
    va_end(ap);
    for (double t = 0; t < timeout_s && idx < 0; t += 0.02, nap_ms(20)) {
        char *name = NULL;
        if (pgc_sql(&f->pg, sql, &name) == 0)
            idx = worker_index(f, name);
        free(name);
    }
    return idx;
}

/* Freeze (SIGSTOP) a worker that is not job jid's lease holder while it runs a chunk of jid:
 * the frozen process then holds that chunk's lease for certain. Its index, -1 on time-out. */
static int freeze_chunk_runner(const fleet *f, long jid)
{
    for (int tries = 0; tries < 500; tries++) {
        int v = wait_worker(f, 60,
                            "SELECT c.claimed_by FROM job_chunks c JOIN jobs j ON j.id = c.job_id "
                            "WHERE c.job_id = %ld AND c.state = 'running' AND c.claimed_by <> "
                            "j.claimed_by LIMIT 1",
                            jid);
        if (v < 0)
            return -1;
        kill(f->w[v].pid, SIGSTOP);
        char sql[300];
        snprintf(
            sql, sizeof sql,
            "SELECT count(*) FROM job_chunks c JOIN jobs j ON j.id = c.job_id WHERE c.job_id = "
            "%ld AND c.state = 'running' AND c.claimed_by = '%s' AND j.claimed_by <> '%s'",
            jid, f->w[v].name, f->w[v].name);
        if (pgc_sql_long(&f->pg, sql) > 0)
            return v;
        kill(f->w[v].pid, SIGCONT); /* it had just finished that chunk: another go */
    }
    return -1;
}

static void kill_9(fleet_worker *w)
{
    int wst;
    kill(w->pid, SIGKILL);
    waitpid(w->pid, &wst, 0);
    w->pid = 0;
}

/* The metric's value in the front end's /metrics (-1 when absent). */
static long metric(unsigned port, const char *name)
{
    char needle[96];
    long v = -1;
    char *m = get_body(port, "/metrics");
    snprintf(needle, sizeof needle, "\n%s ", name);
    const char *p = m ? strstr(m, needle) : NULL;
    if (p)
        v = atol(p + strlen(needle));
    free(m);
    return v;
}

/* Job jid succeeded (seen through port) with the CLI's result for req (count speeds), every
 * chunk row gone with it. */
static void check_succeeded(const fleet *f, unsigned port, long jid, const char *req, int count)
{
    char st[32];
    T_CHECK_EQ(wait_db_count(&f->pg, "status IN ('succeeded', 'failed', 'cancelled')", 1, 600), 1);
    T_CHECK_STR(status_of(port, jid, st, sizeof st), "succeeded");
    T_CHECK_EQ(sql_long(&f->pg, "SELECT count(*) FROM job_chunks WHERE job_id = %ld", jid), 0);
    T_CHECK_EQ(sql_long(&f->pg, "SELECT chunks_done FROM jobs WHERE id = %ld", jid), N_TASKS);
    T_CHECK(same_as_cli(f, port, jid, req, "speed_rpm", count));
}

/* (a) 300 chunks on three workers: at least two of them run chunks of the one job, each chunk
 * runs once, the result is the one-process CLI's to the byte. */
T_TEST(srv_pg_chunks_spread_identical)
{
    fleet f;
    long most = 0, n_rows = 0;
    if (!fleet_start(&f, "srv_pg_chunks_spread_identical", 1, WORKERS, NULL))
        return;
    unsigned port = f.front[0].port;
    long unit = post_id(port, "/api/v1/units", f.unit, 201, NULL);
    long jid = submit(port, unit, campbell_600, NULL);
    T_CHECK(jid > 0);
    /* while it runs: how many workers have claimed chunks of it (done rows keep their name) */
    for (int i = 0; i < 30000; i++, nap_ms(10)) {
        long d = sql_long(
            &f.pg, "SELECT count(DISTINCT claimed_by) FROM job_chunks WHERE job_id = %ld", jid);
        long n = sql_long(&f.pg, "SELECT count(*) FROM job_chunks WHERE job_id = %ld", jid);
        most = d > most ? d : most;
        n_rows = n > n_rows ? n : n_rows;
        if (sql_long(&f.pg,
                     "SELECT count(*) FROM jobs WHERE id = %ld AND status <> 'running' "
                     "AND status <> 'queued'",
                     jid) != 0)
            break;
    }
    printf("job %ld: %ld chunk rows, claimed by %ld workers at most\n", jid, n_rows, most);
    T_CHECK_EQ(n_rows, N_TASKS);
    T_CHECK(most >= 2);
    check_succeeded(&f, port, jid, campbell_600, 600);
    /* no fault: each chunk claimed once, no lease ran out */
    T_CHECK_EQ(sql_long(&f.pg, "SELECT chunk_runs FROM jobs WHERE id = %ld", jid), N_TASKS);
    T_CHECK_EQ(sql_long(&f.pg, "SELECT chunk_lease_expiries FROM jobs WHERE id = %ld", jid), 0);
    T_CHECK(metric(port, "hydrorotor_chunks_done_total") >= N_TASKS);
    T_CHECK_EQ(metric(port, "hydrorotor_chunk_leases_expired_total"), 0);
    fleet_down(&f, 1);
}

/* (b) kill -9 of a worker while it holds a chunk lease of a job it does not hold: the chunk
 * is claimed again once its lease runs out, the job succeeds with the same bytes. */
T_TEST(srv_pg_chunks_kill_chunk_runner)
{
    fleet f;
    if (!fleet_start(&f, "srv_pg_chunks_kill_chunk_runner", 1, WORKERS, KILL_LEASE_S))
        return;
    unsigned port = f.front[0].port;
    long unit = post_id(port, "/api/v1/units", f.unit, 201, NULL);
    long jid = submit(port, unit, campbell_1000, NULL);
    T_CHECK(jid > 0);
    int v = freeze_chunk_runner(&f, jid);
    T_CHECK(v >= 0);
    if (v >= 0) {
        printf("job %ld: killing chunk runner '%s'\n", jid, f.w[v].name);
        kill_9(&f.w[v]);
    }
    check_succeeded(&f, port, jid, campbell_1000, 1000);
    /* its chunk came back through the expired lease; the job's own lease never ran out */
    T_CHECK(sql_long(&f.pg, "SELECT chunk_lease_expiries FROM jobs WHERE id = %ld", jid) >= 1);
    T_CHECK_EQ(sql_long(&f.pg, "SELECT lease_expiries FROM jobs WHERE id = %ld", jid), 0);
    T_CHECK(metric(port, "hydrorotor_chunk_leases_expired_total") >= 1);
    fleet_down(&f, 1);
}

/* (c) kill -9 of the job's lease holder mid-job: its lease runs out, another worker claims
 * the job again and keeps the chunks that were done (counted by their attempts: at most the
 * one chunk the holder was running is run twice), the result is the CLI's. */
T_TEST(srv_pg_fleet_kill_worker_mid_job)
{
    fleet f;
    if (!fleet_start(&f, "srv_pg_fleet_kill_worker_mid_job", 1, WORKERS, KILL_LEASE_S))
        return;
    unsigned port = f.front[0].port;
    long unit = post_id(port, "/api/v1/units", f.unit, 201, NULL);
    long jid = submit(port, unit, campbell_1000, NULL);
    T_CHECK(jid > 0);
    /* wait until some worker holds it and chunks are done, then freeze and kill that one */
    int victim = wait_worker(&f, 600,
                             "SELECT j.claimed_by FROM jobs j WHERE j.id = %ld AND j.status = "
                             "'running' AND (SELECT count(*) FROM job_chunks c WHERE c.job_id = "
                             "j.id AND c.state = 'done') >= 20",
                             jid);
    T_CHECK(victim >= 0);
    long done_before = -1;
    if (victim >= 0) {
        kill(f.w[victim].pid, SIGSTOP);
        done_before = sql_long(
            &f.pg, "SELECT count(*) FROM job_chunks WHERE job_id = %ld AND state = 'done'", jid);
        printf("job %ld held by '%s', %ld chunks done: kill -9\n", jid, f.w[victim].name,
               done_before);
        kill_9(&f.w[victim]);
    }
    T_CHECK(done_before >= 20);
    check_succeeded(&f, port, jid, campbell_1000, 1000);
    T_CHECK(sql_long(&f.pg, "SELECT lease_expiries FROM jobs WHERE id = %ld", jid) >= 1);
    T_CHECK(sql_long(&f.pg, "SELECT attempts FROM jobs WHERE id = %ld", jid) == 2);
    /* done chunks not run again: one run each, plus at most the one the frozen holder ran */
    long runs = sql_long(&f.pg, "SELECT chunk_runs FROM jobs WHERE id = %ld", jid);
    printf("chunk runs: %ld for %d chunks\n", runs, N_TASKS);
    T_CHECK(runs >= N_TASKS && runs <= N_TASKS + 1);
    T_CHECK(metric(port, "hydrorotor_leases_expired_total") >= 1);
    fleet_down(&f, 1);
}

/* (d) SIGTERM of a chunk runner: its chunk goes back to the queue at once (the lease, 30 s,
 * never runs out), the worker exits 0, the job succeeds with the same bytes. */
T_TEST(srv_pg_chunks_sigterm_runner)
{
    fleet f;
    if (!fleet_start(&f, "srv_pg_chunks_sigterm_runner", 1, WORKERS, "30"))
        return;
    unsigned port = f.front[0].port;
    long unit = post_id(port, "/api/v1/units", f.unit, 201, NULL);
    long jid = submit(port, unit, campbell_1000, NULL);
    T_CHECK(jid > 0);
    int v = freeze_chunk_runner(&f, jid);
    T_CHECK(v >= 0);
    if (v >= 0) {
        char name[16];
        snprintf(name, sizeof name, "%s", f.w[v].name);
        kill(f.w[v].pid, SIGTERM);
        kill(f.w[v].pid, SIGCONT);
        T_CHECK_EQ(worker_stop(&f.w[v]), 0);
        char sql[200];
        snprintf(sql, sizeof sql,
                 "SELECT count(*) FROM job_chunks WHERE claimed_by = '%s' AND state = 'running'",
                 name);
        T_CHECK_EQ(pgc_sql_long(&f.pg, sql), 0);
    }
    check_succeeded(&f, port, jid, campbell_1000, 1000);
    T_CHECK_EQ(sql_long(&f.pg, "SELECT chunk_lease_expiries FROM jobs WHERE id = %ld", jid), 0);
    fleet_down(&f, 1);
}

/* (e) cancel of a chunked job: cancelled, its chunk rows gone, not every chunk run, and the
 * workers free for the next job. */
T_TEST(srv_pg_chunks_cancel)
{
    fleet f;
    char path[64], st[32];
    if (!fleet_start(&f, "srv_pg_chunks_cancel", 1, WORKERS, NULL))
        return;
    unsigned port = f.front[0].port;
    long unit = post_id(port, "/api/v1/units", f.unit, 201, NULL);
    long jid = submit(port, unit, campbell_1000, NULL);
    T_CHECK(jid > 0);
    T_CHECK(wait_worker(&f, 600,
                        "SELECT claimed_by FROM job_chunks WHERE job_id = %ld AND state = 'done' "
                        "LIMIT 1 OFFSET 9",
                        jid) >= 0);
    tc_resp r;
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    T_CHECK_EQ(tc_request(port, "DELETE", path, NULL, NULL, 0, &r), 0);
    T_CHECK(r.status == 202 || r.status == 200 || r.status == 204);
    tc_resp_fini(&r);
    T_CHECK_EQ(wait_db_count(&f.pg, "status = 'cancelled'", 1, 600), 1);
    T_CHECK_STR(status_of(port, jid, st, sizeof st), "cancelled");
    T_CHECK_EQ(sql_long(&f.pg, "SELECT count(*) FROM job_chunks WHERE job_id = %ld", jid), 0);
    long runs = sql_long(&f.pg, "SELECT chunk_runs FROM jobs WHERE id = %ld", jid);
    printf("job %ld cancelled after %ld chunk runs of %d\n", jid, runs, N_TASKS);
    T_CHECK(runs >= 10 && runs < N_TASKS);
    /* the runners stopped: a new job runs at once and no chunk row is left anywhere */
    long next = submit(port, unit, modal_req, NULL);
    T_CHECK(next > 0);
    T_CHECK_EQ(wait_db_count(&f.pg, "status = 'succeeded'", 1, 600), 1);
    T_CHECK_EQ(pgc_sql_long(&f.pg, "SELECT count(*) FROM job_chunks"), 0);
    fleet_down(&f, 1);
}

/* (f) a stored chunk result the holder's api_job_load_chunk refuses (a trigger spoils every
 * first result): the chunk is queued once more, run again, and the job still gets the CLI's
 * bytes. */
T_TEST(srv_pg_chunks_refused_result_rerun)
{
    fleet f;
    if (!fleet_start(&f, "srv_pg_chunks_refused_result_rerun", 1, WORKERS, NULL))
        return;
    unsigned port = f.front[0].port;
    /* the front end applied the migrations: job_chunks exists */
    T_CHECK_EQ(pgc_sql(&f.pg,
                       "CREATE FUNCTION spoil() RETURNS trigger LANGUAGE plpgsql AS $$ BEGIN IF "
                       "NEW.state = 'done' AND NEW.attempts = 1 THEN NEW.result := "
                       "'\\x00'::bytea; END IF; RETURN NEW; END $$",
                       NULL),
               0);
    T_CHECK_EQ(pgc_sql(&f.pg,
                       "CREATE TRIGGER spoil BEFORE UPDATE ON job_chunks FOR EACH ROW EXECUTE "
                       "FUNCTION spoil()",
                       NULL),
               0);
    long unit = post_id(port, "/api/v1/units", f.unit, 201, NULL);
    long jid = submit(port, unit, campbell_600, NULL);
    T_CHECK(jid > 0);
    check_succeeded(&f, port, jid, campbell_600, 600);
    /* the holder's own chunks are never loaded, the others' were refused and run again */
    long runs = sql_long(&f.pg, "SELECT chunk_runs FROM jobs WHERE id = %ld", jid);
    printf("job %ld: %ld chunk runs for %d chunks\n", jid, runs, N_TASKS);
    T_CHECK(runs > N_TASKS && runs <= 2 * N_TASKS);
    fleet_down(&f, 1);
}

/* (g) the database restarted while a chunked job runs: the holder waits (up to its lease),
 * a chunk whose result could not be written runs again after its lease, and the job ends
 * with the CLI's bytes. */
T_TEST(srv_pg_chunks_database_restart)
{
    fleet f;
    if (!fleet_start(&f, "srv_pg_chunks_database_restart", 1, 2,
                     "10")) /* 10 s: longer than the outage */
        return;
    unsigned port = f.front[0].port;
    long unit = post_id(port, "/api/v1/units", f.unit, 201, NULL);
    long jid = submit(port, unit, campbell_1000, NULL);
    T_CHECK(jid > 0);
    T_CHECK(wait_worker(&f, 600,
                        "SELECT claimed_by FROM job_chunks WHERE job_id = %ld AND state = 'done' "
                        "LIMIT 1 OFFSET 19",
                        jid) >= 0);
    T_CHECK_EQ(pgc_stop(&f.pg, "fast"), 0);
    nap_ms(1500);
    T_CHECK_EQ(pgc_resume(&f.pg), 0);
    check_succeeded(&f, port, jid, campbell_1000, 1000);
    T_CHECK_EQ(sql_long(&f.pg, "SELECT attempts FROM jobs WHERE id = %ld", jid), 1);
    fleet_down(&f, 1);
}

/* ---- the database restarted mid-run ---------------------------------------------------------- */

T_TEST(srv_pg_fleet_database_restart)
{
    enum { BEFORE = 20, AFTER = 20 };
    fleet f;
    long ids[BEFORE + AFTER];
    int n = 0, status = 0;
    char st[32], ra[16];
    if (!fleet_start(&f, "srv_pg_fleet_database_restart", FRONTS, 2,
                     "10")) /* 10 s: longer than the outage */
        return;
    long unit = post_id(f.front[0].port, "/api/v1/units", f.unit, 201, NULL);
    for (int i = 0; i < BEFORE; i++)
        if ((ids[n] = submit(f.front[i % FRONTS].port, unit, modal_req, NULL)) > 0)
            n++;
    T_CHECK_EQ(n, BEFORE);
    T_CHECK_EQ(pgc_stop(&f.pg, "fast"), 0);
    /* down: both front ends answer 503 (with Retry-After), to writes and to /healthz */
    for (int i = 0; i < FRONTS; i++) {
        tc_resp r;
        T_CHECK_EQ(submit(f.front[i].port, unit, modal_req, &status), 0);
        T_CHECK_EQ(status, 503);
        T_CHECK_EQ(tc_get(f.front[i].port, "/healthz", &r), 0);
        T_CHECK_EQ(r.status, 503);
        tc_resp_fini(&r);
        char path[64];
        snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
        T_CHECK_EQ(tc_json(f.front[i].port, "POST", path, modal_req, &r), 0);
        T_CHECK(tc_header(&r, "Retry-After", ra, sizeof ra) && atoi(ra) > 0);
        tc_resp_fini(&r);
    }
    nap_ms(1500); /* workers find it gone too */
    T_CHECK_EQ(pgc_resume(&f.pg), 0);
    /* back: the front ends reconnect on their own */
    for (int i = 0; i < AFTER; i++) {
        long id = 0;
        for (int t = 0; t < 300 && id == 0; t++)
            if ((id = submit(f.front[i % FRONTS].port, unit, modal_req, NULL)) == 0)
                nap_ms(100);
        if (id > 0)
            ids[n++] = id;
    }
    T_CHECK_EQ(n, BEFORE + AFTER);
    /* nothing accepted is lost, nothing refused was stored */
    T_CHECK_EQ(pgc_sql_long(&f.pg, "SELECT count(*) FROM jobs"), BEFORE + AFTER);
    T_CHECK_EQ(wait_db_count(&f.pg, "status = 'succeeded'", BEFORE + AFTER, 600), BEFORE + AFTER);
    for (int i = 0; i < n; i++)
        T_CHECK_STR(status_of(f.front[(i + 1) % FRONTS].port, ids[i], st, sizeof st), "succeeded");
    fleet_down(&f, 1);
}

/* ---- migrations applied by two processes at once ----------------------------------------------
 */

/* Occurrences of needle in the cluster's server.log. */
static int log_count(const pgc_cluster *pg, const char *needle)
{
    char path[200];
    int n = 0;
    snprintf(path, sizeof path, "%s/server.log", pg->dir);
    char *t = slurp(path);
    for (char *p = t; p && (p = strstr(p, needle)) != NULL; p += strlen(needle))
        n++;
    free(t);
    return n;
}

T_TEST(srv_pg_fleet_concurrent_migrations)
{
    enum { ROUNDS = 3 };
    pgc_cluster pg;
    const char *extra[] = {"--workers", "0", NULL};
    if (fleet_skip("srv_pg_fleet_concurrent_migrations"))
        return;
    T_CHECK_EQ(pgc_start(&pg), 0);
    /* every DDL statement into server.log: the count of CREATE TABLE units is the number of
     * times migration 0001 ran, whatever the server records about it */
    T_CHECK_EQ(pgc_sql(&pg, "ALTER SYSTEM SET log_statement = 'ddl'", NULL), 0);
    T_CHECK_EQ(pgc_sql(&pg, "SELECT pg_reload_conf()", NULL), 0);
    for (int round = 0; round < ROUNDS; round++) {
        tc_server s[2];
        char sql[64], url[300], *out = NULL;
        snprintf(sql, sizeof sql, "CREATE DATABASE mig%d", round);
        T_CHECK_EQ(pgc_sql(&pg, sql, NULL), 0);
        /* the cluster URL with the database name replaced */
        snprintf(url, sizeof url, "postgresql:///mig%d%s", round, strchr(pg.url, '?'));
        int before = log_count(&pg, "CREATE TABLE units");
        for (int i = 0; i < 2; i++) {
            T_CHECK_EQ(tc_server_init(&s[i]), 0);
            snprintf(s[i].db, sizeof s[i].db, "%s", url);
        }
        /* tc_server_start waits for the port: start the second while the first migrates by
         * forking the two waits */
        pid_t other = fork();
        if (other == 0)
            _exit(tc_server_start(&s[1], extra) == 0 && tc_server_stop(&s[1]) == 0 ? 0 : 1);
        int up = tc_server_start(&s[0], extra) == 0, ost = 0;
        waitpid(other, &ost, 0);
        up = up && WIFEXITED(ost) && WEXITSTATUS(ost) == 0;
        T_CHECK(up);
        if (!up) { /* both logs; no further rounds */
            tc_server_dump_log(&s[0]);
            tc_server_dump_log(&s[1]);
        }
        T_CHECK_EQ(log_count(&pg, "CREATE TABLE units") - before, 1);
        /* and the server's own record: each version once, the last one in migrations/pg */
        snprintf(sql, sizeof sql, "mig%d", round);
        T_CHECK_EQ(pgc_sql_in(&pg, sql,
                              "SELECT count(*) - count(DISTINCT version) FROM schema_migrations",
                              &out),
                   0);
        T_CHECK_STR(out, "0");
        free(out);
        if (up)
            T_CHECK_EQ(tc_server_stop(&s[0]), 0);
        for (int i = 0; i < 2; i++)
            tc_server_cleanup(&s[i]);
        if (!up)
            break;
    }
    pgc_destroy(&pg);
}

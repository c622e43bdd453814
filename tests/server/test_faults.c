/* tests/server/test_faults.c — faults of the store (issue 11 "one failed database write never
 * strands an accepted job"): the worker pool and its reconciler run in this process on a
 * database whose writes fail on demand (a SQLite VFS shim over the default one), and every
 * accepted job must still end succeeded or failed; /healthz's reasons for a full and a
 * corrupt file; a real server under a file-size limit (ulimit -f) keeps running and says
 * why it is unhealthy. */
#include <fcntl.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <sqlite3.h>

#include "server/db.h"
#include "server/queue.h"
#include "server/srv.h"
#include "server/worker.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

/* ---- the VFS shim: the default VFS with xWrite failing (SQLITE_FULL) on demand ---------- */

static sqlite3_vfs *base_vfs;
static sqlite3_vfs shim_vfs;
/* the default VFS gives files one of a few method tables (the database file locks, the WAL
 * does not): each gets its copy with shim_write */
enum { N_IO = 4 };
static const sqlite3_io_methods *base_io[N_IO];
static sqlite3_io_methods shim_io[N_IO];
static _Atomic int fail_mode;       /* 0 none, 1 every write, 2 every third write */
static _Atomic long writes, failed; /* writes seen, writes refused */

static int shim_write(sqlite3_file *f, const void *buf, int amt, sqlite3_int64 off)
{
    long k = atomic_fetch_add(&writes, 1);
    int mode = atomic_load(&fail_mode);
    if (mode == 1 || (mode == 2 && k % 3 == 0)) {
        atomic_fetch_add(&failed, 1);
        return SQLITE_FULL;
    }
    for (int i = 0; i < N_IO; i++)
        if (f->pMethods == &shim_io[i])
            return base_io[i]->xWrite(f, buf, amt, off);
    return SQLITE_IOERR_WRITE;
}

/* The file object is the default VFS's own; only its method table is swapped for a copy
 * with shim_write (every other method gets the same object it would have got). Files are
 * opened before worker threads race on them only in svc_start's thread or under SQLite's
 * own open path; the table fills on the first opens. */
static pthread_mutex_t shim_mu = PTHREAD_MUTEX_INITIALIZER;
static int shim_open(sqlite3_vfs *vfs, const char *name, sqlite3_file *f, int flags, int *out)
{
    (void)vfs;
    int rc = base_vfs->xOpen(base_vfs, name, f, flags, out);
    if (rc != SQLITE_OK || !f->pMethods)
        return rc;
    pthread_mutex_lock(&shim_mu);
    for (int i = 0; i < N_IO; i++) {
        if (!base_io[i]) {
            base_io[i] = f->pMethods;
            shim_io[i] = *f->pMethods;
            shim_io[i].xWrite = shim_write;
        }
        if (base_io[i] == f->pMethods) {
            f->pMethods = &shim_io[i];
            break;
        }
    }
    pthread_mutex_unlock(&shim_mu);
    return rc;
}

static void shim_install(void)
{
    base_vfs = sqlite3_vfs_find(NULL);
    shim_vfs = *base_vfs;
    shim_vfs.zName = "hydrorotor-faulty";
    shim_vfs.pNext = NULL;
    shim_vfs.xOpen = shim_open;
    sqlite3_vfs_register(&shim_vfs, 1);
    atomic_store(&fail_mode, 0);
}

static void shim_remove(void)
{
    atomic_store(&fail_mode, 0);
    sqlite3_vfs_unregister(&shim_vfs);
    sqlite3_vfs_register(base_vfs, 1);
}

/* ---- an in-process service: store, queue, pool --------------------------------------- */

static const char unit_json[] =
    "{\"name\":\"Jeffcott\",\"materials\":{\"steel\":{\"E\":2.11e11,\"G\":8.12e10,"
    "\"rho\":0}},\"shaft\":{\"theory\":\"euler-bernoulli\",\"sections\":[{\"length\":0.3,"
    "\"outer_diameter\":0.02,\"material\":\"steel\",\"elements\":1},{\"length\":0.3,"
    "\"outer_diameter\":0.02,\"material\":\"steel\",\"elements\":1}]},\"rigid_bodies\":[{"
    "\"name\":\"disk\",\"z\":0.3,\"mass\":5,\"Jp\":0.02,\"Jt\":0.01}],\"bearings\":[{\"name\":"
    "\"top\",\"z\":0,\"k\":[[2.385e9,0],[0,2.385e9]],\"c\":[[0,0],[0,0]]},{\"name\":\"bottom\","
    "\"z\":0.6,\"k\":[[2.385e9,0],[0,2.385e9]],\"c\":[[0,0],[0,0]]}]}";
static const char campbell_req[] =
    "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":3000,\"steps\":201},\"modes\":2}";

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

typedef struct svc {
    srv_ctx ctx;
    char dir[256];
    sqlite3 *db; /* the test's own connection */
} svc;

static int svc_start(svc *s, size_t workers)
{
    char mig[1024];
    core_err err;
    memset(s, 0, sizeof *s);
    core_err_clear(&err);
    snprintf(s->dir, sizeof s->dir, "/tmp/hydrorotor-faults-XXXXXX");
    if (!mkdtemp(s->dir))
        return -1;
    snprintf(s->ctx.cfg.db_path, sizeof s->ctx.cfg.db_path, "%s/db", s->dir);
    snprintf(mig, sizeof mig, "%s/migrations", t_srcdir());
    s->ctx.cfg.reconcile_ms = 100;
    if (pthread_mutex_init(&s->ctx.fft_mu, NULL) != 0)
        return -1;
    if (!(s->db = srv_db_open(s->ctx.cfg.db_path, &err)) ||
        srv_db_migrate(s->db, mig, NULL, &err) != CORE_OK ||
        !(s->ctx.queue = srv_queue_create(256, &err)) ||
        !(s->ctx.pool = srv_pool_create(&s->ctx, workers, &err))) {
        printf("svc_start: %s\n", err.detail);
        return -1;
    }
    return 0;
}

static void svc_stop(svc *s)
{
    char path[400];
    atomic_store(&fail_mode, 0);
    srv_pool_stop(s->ctx.pool);
    srv_pool_destroy(s->ctx.pool);
    srv_queue_destroy(s->ctx.queue);
    srv_db_close(s->db);
    pthread_mutex_destroy(&s->ctx.fft_mu);
    static const char *const files[] = {"db", "db-wal", "db-shm"};
    for (size_t i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/%s", s->dir, files[i]);
        unlink(path);
    }
    rmdir(s->dir);
}

/* Jobs of the store by state (srv_job_states order), -1 each on a read failure. */
static void counts(svc *s, int64_t c[5])
{
    if (srv_db_job_counts(s->db, c, NULL) != CORE_OK)
        for (int i = 0; i < 5; i++)
            c[i] = -1;
}

/* Wait (up to ms) until no job is queued or running; 1 when that happened. */
static int wait_settled(svc *s, long ms)
{
    int64_t c[5];
    for (long t = 0; t < ms; t += 50) {
        counts(s, c);
        if (c[0] == 0 && c[1] == 0)
            return 1;
        sleep_ms(50);
    }
    return 0;
}

/* Accept n jobs as the HTTP handler does: a committed row, then the queue. */
static int accept_jobs(svc *s, int64_t unit, int n)
{
    int ok = 0;
    for (int i = 0; i < n; i++) {
        int64_t jid = 0;
        if (srv_db_job_insert(s->db, unit, 1, "campbell", campbell_req, &jid, NULL) == CORE_OK &&
            srv_queue_push_job(s->ctx.queue, jid, NULL) == CORE_OK)
            ok++;
    }
    return ok;
}

/* Short bursts (every third write refused for 150 ms: the retries ride them out), then
 * outages longer than the retries (every write refused for 1 s: claims and results are given
 * up and left to the reconciler), then short bursts again: 4.6 s in all. */
static void *fault_bursts(void *arg)
{
    static const struct {
        int mode, ms, times;
    } plan[] = {{2, 150, 4}, {0, 100, 0}, {1, 1000, 2}, {0, 300, 0}, {2, 150, 4}, {0, 100, 0}};
    (void)arg;
    for (size_t p = 0; p + 1 < sizeof plan / sizeof plan[0]; p += 2)
        for (int k = 0; k < plan[p].times; k++) {
            atomic_store(&fail_mode, plan[p].mode);
            sleep_ms(plan[p].ms);
            atomic_store(&fail_mode, 0);
            sleep_ms(plan[p + 1].ms);
        }
    return NULL;
}

/* Writes fail (fault_bursts) while 60 jobs are submitted 70 ms apart and run: inserts,
 * claims, progress, results and failures all meet refusals. Every accepted job must end
 * succeeded or failed — none queued, running or cancelled — and no refused one be stored. */
T_TEST(srv_faults_no_accepted_job_stranded)
{
    svc s;
    int64_t unit = 0, c[5];
    pthread_t th;
    shim_install();
    if (svc_start(&s, 2) != 0 ||
        srv_db_unit_insert(s.db, "Jeffcott", unit_json, &unit, NULL) != CORE_OK) {
        T_CHECK(0);
        svc_stop(&s);
        shim_remove();
        return;
    }
    atomic_store(&failed, 0);
    atomic_store(&writes, 0);
    int accepted = 0;
    pthread_create(&th, NULL, fault_bursts, NULL);
    for (int i = 0; i < 60; i++) {
        accepted += accept_jobs(&s, unit, 1);
        sleep_ms(70);
    }
    pthread_join(th, NULL);
    printf("accepted %d of 60; writes refused: %ld of %ld\n", accepted, atomic_load(&failed),
           atomic_load(&writes));
    T_CHECK(atomic_load(&failed) > 20); /* the faults really happened */
    T_CHECK(accepted > 0);
    T_CHECK(wait_settled(&s, 60000));
    counts(&s, c);
    printf("succeeded %lld, failed %lld, cancelled %lld\n", (long long)c[2], (long long)c[3],
           (long long)c[4]);
    T_CHECK_EQ(c[2] + c[3], accepted);
    T_CHECK_EQ(c[4], 0);
    svc_stop(&s);
    shim_remove();
}

/* (also run by `make tsan`: worker, reconciler and queue threads together)
 * Every write fails while the only worker pops a job: its claim is tried SRV_DB_TRIES times
 * and given up, leaving the job 'queued' in SQLite and in no queue. Once writes work again,
 * the reconciler must enqueue it again and it must succeed. */
T_TEST(srv_faults_tsan_failed_claim_reconciled)
{
    svc s;
    int64_t unit = 0, jid = 0, c[5];
    shim_install();
    if (svc_start(&s, 1) != 0 ||
        srv_db_unit_insert(s.db, "Jeffcott", unit_json, &unit, NULL) != CORE_OK ||
        srv_db_job_insert(s.db, unit, 1, "campbell", campbell_req, &jid, NULL) != CORE_OK) {
        T_CHECK(0);
        svc_stop(&s);
        shim_remove();
        return;
    }
    atomic_store(&fail_mode, 1);
    T_CHECK_EQ(srv_queue_push_job(s.ctx.queue, jid, NULL), CORE_OK);
    /* the tries take 50 + 100 + 200 + 400 ms; the job has left the queue by then */
    sleep_ms(1500);
    T_CHECK_EQ(srv_queue_has_job(s.ctx.queue, jid), 0);
    counts(&s, c);
    T_CHECK_EQ(c[0], 1); /* still queued in the store: nothing was lost */
    atomic_store(&fail_mode, 0);
    T_CHECK(wait_settled(&s, 30000));
    counts(&s, c);
    T_CHECK_EQ(c[2], 1);
    svc_stop(&s);
    shim_remove();
}

/* srv_db_health: a refused write (SQLITE_FULL) makes the store unhealthy with that reason
 * until a commit succeeds again; a read-only file is reported; zeroed pages are found by
 * the quick check. */
T_TEST(srv_faults_health_reasons)
{
    svc s;
    char why[96] = "";
    int64_t id = 0;
    core_err err;
    shim_install();
    if (svc_start(&s, 1) != 0) {
        T_CHECK(0);
        svc_stop(&s);
        shim_remove();
        return;
    }
    T_CHECK_EQ(srv_db_health(s.db, why, sizeof why), CORE_OK);
    atomic_store(&fail_mode, 1);
    core_err_clear(&err);
    /* larger than the page cache keeps back, so the write reaches the file */
    char *big = malloc(200000);
    if (!big) {
        T_CHECK(0);
        svc_stop(&s);
        shim_remove();
        return;
    }
    memset(big, 'x', 199999);
    big[199999] = '\0';
    T_CHECK_EQ(srv_db_unit_insert(s.db, "big", big, &id, &err), SRV_E_DB);
    T_CHECK_EQ(srv_db_health(s.db, why, sizeof why), SRV_E_DB);
    T_CHECK_STR(why, "database or disk is full");
    /* the probe write fails as long as the file refuses writes, and clears the fault after */
    T_CHECK_EQ(srv_db_write_probe(s.db, NULL), SRV_E_DB);
    T_CHECK_EQ(srv_db_health(s.db, why, sizeof why), SRV_E_DB);
    atomic_store(&fail_mode, 0);
    T_CHECK_EQ(srv_db_write_probe(s.db, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_health(s.db, why, sizeof why), CORE_OK);
    T_CHECK_EQ(srv_db_unit_insert(s.db, "big", big, &id, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_health(s.db, why, sizeof why), CORE_OK);
    free(big);
    /* a file the process may not write (a read-only mount, permissions): SQLite opens it
     * read-only, and /healthz says so */
    sqlite3 *ro = NULL;
    T_CHECK_EQ(sqlite3_open_v2(s.ctx.cfg.db_path, &ro, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    T_CHECK_EQ(srv_db_health(ro, why, sizeof why), SRV_E_DB);
    T_CHECK_STR(why, "database is read-only");
    sqlite3_close(ro);
    svc_stop(&s);
    shim_remove();

    /* a file whose data pages are zeroed */
    char dir[] = "/tmp/hydrorotor-corrupt-XXXXXX", path[128], mig[1024];
    sqlite3 *db = NULL;
    T_CHECK(mkdtemp(dir) != NULL);
    snprintf(path, sizeof path, "%s/db", dir);
    snprintf(mig, sizeof mig, "%s/migrations", t_srcdir());
    core_err_clear(&err);
    db = srv_db_open(path, &err);
    T_CHECK(db && srv_db_migrate(db, mig, NULL, &err) == CORE_OK);
    for (int i = 0; i < 200 && db; i++)
        srv_db_unit_insert(db, "u", unit_json, &id, NULL);
    T_CHECK_EQ(srv_db_quick_check(db, NULL), CORE_OK);
    sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE)", NULL, NULL, NULL);
    srv_db_close(db);
    int fd = open(path, O_WRONLY);
    struct stat sb;
    T_CHECK(fd >= 0 && fstat(fd, &sb) == 0 && sb.st_size > 8 * 4096);
    if (fd >= 0) {
        static char zero[4096];
        /* the second half: the units' data pages, past the schema (whose pages grow with
         * every migration, and a zeroed schema page fails the open itself) */
        for (off_t off = sb.st_size / 2 / 4096 * 4096; off + 4096 < sb.st_size; off += 4096)
            T_CHECK_EQ(pwrite(fd, zero, sizeof zero, off), (ssize_t)sizeof zero);
        close(fd);
    }
    db = srv_db_open(path, &err);
    T_CHECK(db != NULL);
    T_CHECK_EQ(srv_db_quick_check(db, NULL), SRV_E_DB);
    T_CHECK_EQ(srv_db_health(db, why, sizeof why), SRV_E_DB);
    T_CHECK_STR(why, "database file is corrupt");
    srv_db_close(db);
    static const char *const files[] = {"db", "db-wal", "db-shm"};
    for (size_t i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        unlink(path);
    }
    rmdir(dir);
    /* a sound file clears the remembered corruption (the process-wide state of db.c) */
    db = srv_db_open(":memory:", NULL);
    T_CHECK(db && srv_db_migrate(db, mig, NULL, NULL) == CORE_OK);
    T_CHECK_EQ(srv_db_quick_check(db, NULL), CORE_OK);
    T_CHECK_EQ(srv_db_health(db, why, sizeof why), CORE_OK);
    srv_db_close(db);
}

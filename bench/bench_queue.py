"""bench/bench_queue.py — the job queue across processes (issue 14 "Benchmark"), run by
scripts/bench.sh after bench/run's "queue" part:

    bench_queue.py BIN COMPUTE_MS
    bench_queue.py BIN chunks          (scripts/bench.sh part "chunks"; see main_chunks)

For 1, 2 and 4 workers, PostgreSQL and SQLite side by side in one run:
  * jobs per second: N tiny modal jobs (examples/kaplan_45mw.json, the request of
    bench/bench_queue.c) POSTed by 8 client threads while the workers run, timed from the first
    POST until the front end counts them all succeeded (GET /api/v1/jobs?status=succeeded
    every 20 ms: lighter on the two shared cores than a database client per poll);
  * chunk throughput: Campbell speeds per second (S speeds a job) from the POST to "succeeded",
    for one job (its chunks run side by side on all workers only where chunks are queue tasks
    of their own; else on the threads of the one worker that claimed it) and for W jobs at once
    (one per worker: how the workers' compute adds up).
PostgreSQL: a throw-away cluster (scripts/pg_cluster.sh), one `serve --workers 0` front end and
W `hydrorotor worker --threads 1` processes; "postgresql" with PostgreSQL's durable defaults
(every commit waits for its WAL fsync, as SQLite's synchronous=FULL does), "pg-nosync" with
fsync and synchronous_commit off (the queue's CPU cost alone). SQLite: one `serve --workers W`
(one process owns the file; its queue is in memory). Per-job queue overhead = the one-worker
time per job minus COMPUTE_MS, the job's own compute without any queue (bench/bench_queue.c,
same request), in wall time and in CPU time of the worker and of PostgreSQL's processes (from
/proc: unlike wall time, it does not grow with the other load of a shared machine).
Targets (issue 14): overhead < 5 ms; two workers >= 1.8x one worker's chunk throughput.
Figures and ratios only; the exit status is nonzero only when something could not be run.
Each figure is the best of BENCH_QUEUE_REPS runs (default 3): the machine is shared, and
other load only ever slows a run down.
Environment: BENCH_QUEUE_JOBS (default 100), BENCH_QUEUE_SPEEDS (default 600),
BENCH_QUEUE_REPS (default 3).
"""
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

BIN = os.path.abspath(sys.argv[1])
CHUNKS_PART = sys.argv[2] == "chunks"
COMPUTE_MS = 0.0 if CHUNKS_PART else float(sys.argv[2])
N_JOBS = int(os.environ.get("BENCH_QUEUE_JOBS", "100"))
REPS = int(os.environ.get("BENCH_QUEUE_REPS", "3"))
SPEEDS = int(os.environ.get("BENCH_QUEUE_SPEEDS", "600"))
COUNTS = (1, 2, 4)
MODAL = b'{"type":"modal","speed_rpm":150,"modes":4}'
CAMPBELL = json.dumps({"type": "campbell", "speed_rpm": {"from": 0, "to": 250, "steps": SPEEDS},
                       "modes": 4}).encode()
UNIT = open("examples/kaplan_45mw.json", "rb").read()
PGC = ["sh", "scripts/pg_cluster.sh"]
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
# one address stands for many clients: no per-client cap, a queue bound above N_JOBS
SERVE_OPTS = ["--max-jobs-per-client", "0", "--queue-max", str(max(1024, 4 * N_JOBS))]

tmp = tempfile.mkdtemp(prefix="hydrorotor-bench-queue.", dir="/tmp")
os.chmod(tmp, 0o755)  # as root the cluster in tmp/pg belongs to the postgres user (pg_cluster.sh)
procs = []  # every process this script started, stopped by pid at the end


def spawn(args, log):
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=open(log, "w"), env=ENV)
    procs.append(p)
    return p


def stop(p):
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def serve(db, workers, name):
    port_file = os.path.join(tmp, name + ".port")
    p = spawn([BIN, "serve", "--db", db, "--listen", "127.0.0.1:0", "--port-file", port_file,
               "--workers", str(workers)] + SERVE_OPTS, os.path.join(tmp, name + ".log"))
    for _ in range(300):
        if os.path.exists(port_file) and open(port_file).read().strip():
            return p, int(open(port_file).read())
        if p.poll() is not None:
            break
        time.sleep(0.05)
    raise RuntimeError(f"{name} did not start: " + open(os.path.join(tmp, name + ".log")).read()[-400:])


TICK_MS = 1e3 / os.sysconf("SC_CLK_TCK")


def cpu_ms(pid, children=False):
    """CPU time (user + system) of process pid so far, ms; children: plus its reaped children."""
    try:
        f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    ticks = int(f[11]) + int(f[12]) + (int(f[13]) + int(f[14]) if children else 0)
    return ticks * TICK_MS


def db_cpu_ms(cluster):
    """CPU of a cluster: the postmaster with its reaped children, plus its live children."""
    try:
        pm = int(open(os.path.join(cluster, "data", "postmaster.pid")).readline())
    except (OSError, ValueError):
        return 0.0
    total = cpu_ms(pm, children=True)
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                ppid = int(open(f"/proc/{d}/stat").read().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            if ppid == pm:
                total += cpu_ms(int(d))
    return total


def post(port, path, body):
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", data=body, method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return r.status, json.load(r)


class Setup:
    """One engine with W workers: .port of the front end, .count(status) from the database."""

    def __init__(self, engine, w, cluster):
        self.engine, self.w, self.procs, self.cluster, self.polls = engine, w, [], cluster, 0
        name = f"{engine}-{w}"
        if not cluster:
            path = os.path.join(tmp, name + ".db")
            p, self.port = serve(path, w, name)
            self.procs.append(p)
        else:
            db = f"b{w}"
            subprocess.run(PGC + ["psql", cluster, "-c", f"CREATE DATABASE {db}"], check=True,
                           stdout=subprocess.DEVNULL)
            self.pgdb = db
            url = subprocess.run(PGC + ["url", cluster], check=True, capture_output=True,
                                 text=True).stdout.strip().replace("///hydrorotor?", f"///{db}?")
            p, self.port = serve(url, 0, name)
            self.procs.append(p)
            for i in range(w):
                self.procs.append(spawn([BIN, "worker", "--db", url, "--threads", "1", "--name",
                                         f"{name}-w{i}"], os.path.join(tmp, f"{name}-w{i}.log")))
        status, u = post(self.port, "/api/v1/units", UNIT)
        self.unit = u["id"]

    def cpu(self):
        """(front end, workers, database) CPU so far, ms."""
        front = cpu_ms(self.procs[0].pid)
        workers = sum(cpu_ms(p.pid) for p in self.procs[1:])
        return front, workers, db_cpu_ms(self.cluster) if self.cluster else 0.0

    def poll_cost(self, n=50):
        """(front end, workers, database) CPU of one count() with nothing else happening, ms."""
        c0 = self.cpu()
        for _ in range(n):
            self.count("succeeded")
        return tuple((b - a) / n for a, b in zip(c0, self.cpu()))

    def count(self, status):
        self.polls += 1
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/api/v1/jobs?unit={self.unit}"
                                    f"&status={status}&limit=1", timeout=60) as r:
            return json.load(r)["total"]

    def wait_done(self, n, t0, timeout=600):
        polls = 0
        while time.monotonic() - t0 < timeout:
            if self.count("succeeded") >= n:
                return time.monotonic() - t0
            polls += 1
            if polls % 25 == 0 and self.count("failed") > 0:
                raise RuntimeError(f"{self.engine}: a job failed")
            time.sleep(0.02)
        raise RuntimeError(f"{self.engine}: jobs not done in {timeout} s")

    def close(self):
        for p in reversed(self.procs):
            stop(p)


def jobs_per_second(s):
    path = f"/api/v1/units/{s.unit}/analyses"
    errors = []

    def client(k):
        for _ in range(k):
            try:
                status, _ = post(s.port, path, MODAL)
                if status != 202:
                    errors.append(status)
            except (urllib.error.URLError, OSError) as e:
                errors.append(str(e))

    per = [N_JOBS // 8 + (1 if i < N_JOBS % 8 else 0) for i in range(8)]
    before = s.count("succeeded")
    per_poll = s.poll_cost()
    c0, polls0 = s.cpu(), s.polls
    t0 = time.monotonic()
    th = [threading.Thread(target=client, args=(k,)) for k in per]
    for t in th:
        t.start()
    for t in th:
        t.join()
    if errors:
        raise RuntimeError(f"{len(errors)} POSTs refused: {errors[:3]}")
    rate = N_JOBS / s.wait_done(before + N_JOBS, t0)
    c1, polls = s.cpu(), s.polls - polls0
    # the CPU of our own polling (measured just before, idle) is not the jobs'
    return rate, tuple(max(0.0, b - a - polls * q) / N_JOBS for a, b, q in zip(c0, c1, per_poll))


def campbell_speeds_per_second(s, jobs):
    """Campbell speeds per second for `jobs` Campbell jobs of SPEEDS speeds submitted at once."""
    before = s.count("succeeded")
    t0 = time.monotonic()
    for _ in range(jobs):
        post(s.port, f"/api/v1/units/{s.unit}/analyses", CAMPBELL)
    return jobs * SPEEDS / s.wait_done(before + jobs, t0)


ENGINES = ("postgresql", "pg-nosync", "sqlite")


def each_setup(label, measure):
    """measure(s, w) for every engine and worker count w (s: its Setup) on throw-away
    PostgreSQL clusters (durable and not, destroyed after) and SQLite: {(engine, w): its value},
    and whether a part could not be run (said on stdout after `label`)."""
    out, failed, clusters = {}, False, {}
    for engine, durable in (("postgresql", "1"), ("pg-nosync", "0")):
        d = os.path.join(tmp, engine)
        env = dict(os.environ, HYDROROTOR_PG_DURABLE=durable)
        if subprocess.run(PGC + ["start", d], stdout=subprocess.DEVNULL, env=env).returncode == 0:
            clusters[engine] = d
        else:
            print(f"{label}: no PostgreSQL cluster for {engine} (scripts/pg_cluster.sh start)")
            failed = True
    try:
        for engine in ENGINES:
            if engine != "sqlite" and engine not in clusters:
                continue
            for w in COUNTS:
                s = None
                try:
                    s = Setup(engine, w, clusters.get(engine))
                    out[engine, w] = measure(s, w)
                except (RuntimeError, OSError, ValueError, subprocess.CalledProcessError) as e:
                    print(f"{label}: {engine} with {w} worker(s) could not be run: {e}")
                    failed = True
                finally:
                    if s:
                        s.close()
    finally:
        for d in clusters.values():
            subprocess.run(PGC + ["destroy", d])
    return out, failed


def main():
    def measure(s, w):
        runs = [jobs_per_second(s) for _ in range(REPS)]
        return ((max(r[0] for r in runs),
                 max(campbell_speeds_per_second(s, 1) for _ in range(REPS)),
                 max(campbell_speeds_per_second(s, w) for _ in range(REPS))),
                tuple(min(r[1][i] for r in runs) for i in range(3)))
    both, failed = each_setup("queue", measure)
    rows = {k: v[0] for k, v in both.items()}
    cpu = {k: v[1] for k, v in both.items()}
    print(f"{'engine':11s} {'workers':>7s} {'jobs/s':>8s} {'ms/job':>7s} {'speeds/s':>9s} "
          f"{'W jobs':>8s}   x 1 worker (jobs, speeds of 1 job, of W jobs)")
    for (engine, w), (jps, sps, spw) in sorted(rows.items(),
                                               key=lambda r: (ENGINES.index(r[0][0]), r[0][1])):
        one = rows.get((engine, 1))
        ratio = f"{jps / one[0]:.2f}x {sps / one[1]:.2f}x {spw / one[2]:.2f}x" if one else "n/a"
        print(f"{engine:11s} {w:7d} {jps:8.1f} {1e3 / jps:7.2f} {sps:9.1f} {spw:8.1f}   {ratio}")
    print("CPU per tiny modal job, ms (least of the runs; CPU time, so other load does not count;"
          " the benchmark's own polling subtracted):")
    print(f"{'engine':11s} {'workers':>7s} {'front end':>10s} {'workers':>8s} {'database':>9s}")
    for (engine, w), (f, wk, d) in sorted(cpu.items(), key=lambda r: (ENGINES.index(r[0][0]), r[0][1])):
        print(f"{engine:11s} {w:7d} {f:10.2f} {wk:8.2f} {d:9.2f}")
    for engine in ENGINES:
        one = rows.get((engine, 1))
        if not one:
            continue
        f, wk, d = cpu[engine, 1]
        run = wk if engine != "sqlite" else f  # the process that runs the job
        print(f"queue: {engine} CPU overhead per job (claim + heartbeat + result write, one worker): "
              f"{run - COMPUTE_MS:.2f} ms in the worker beyond its {COMPUTE_MS:.2f} ms compute"
              + (f" + {d:.2f} ms in PostgreSQL = {run - COMPUTE_MS + d:.2f} ms (target < 5 ms)"
                 if engine != "sqlite" else " (target < 5 ms; the front end's own share included)"))
        over = 1e3 / one[0] - COMPUTE_MS
        print(f"queue: {engine} wall time per job beyond the compute, one worker: "
              f"{over:.2f} ms = {1e3 / one[0]:.2f} ms - {COMPUTE_MS:.2f} ms "
              f"({over / COMPUTE_MS:.2f}x the compute; includes waiting for fsync and for the cores)")
        two = rows.get((engine, 2))
        if two:
            print(f"queue: {engine} chunk throughput 2 workers / 1 worker: one Campbell "
                  f"{two[1] / one[1]:.2f}x, one Campbell per worker {two[2] / one[2]:.2f}x "
                  f"(target >= 1.8x)")
    pg, lite = rows.get(("postgresql", 2)), rows.get(("sqlite", 2))
    if pg and lite:
        print(f"queue: PostgreSQL / SQLite with 2 workers: jobs {pg[0] / lite[0]:.2f}x, "
              f"speeds {pg[1] / lite[1]:.2f}x")
    return 1 if failed else 0


CHUNK_SPEEDS = int(os.environ.get("BENCH_CHUNK_SPEEDS", "1000"))
CHUNK_JOB = json.dumps({"type": "campbell", "speed_rpm": {"from": 0, "to": 250,
                                                           "steps": CHUNK_SPEEDS}, "modes": 4})
N_CHUNKS = min(CHUNK_SPEEDS, 300)  # api_job_max_chunks(job, SRV_CHUNK_TASKS_MAX) of a Campbell


def chunk_run(s, per_poll):
    """One Campbell of CHUNK_SPEEDS speeds: (chunks per second from POST to succeeded, CPU ms
    per chunk of the workers and of the database while it ran, the CPU of our own polling,
    per_poll = Setup.poll_cost(), taken off)."""
    before = s.count("succeeded")
    c0, polls0 = s.cpu(), s.polls
    t0 = time.monotonic()
    post(s.port, f"/api/v1/units/{s.unit}/analyses", CHUNK_JOB.encode())
    wall = s.wait_done(before + 1, t0)
    c1, polls = s.cpu(), s.polls - polls0
    used = [max(0.0, b - a - polls * q) for a, b, q in zip(c0, c1, per_poll)]
    # SQLite: the one serve process is front end and workers
    work = used[1] if s.cluster else used[0]
    return N_CHUNKS / wall, work / N_CHUNKS, used[2] / N_CHUNKS


def cli_cpu_ms():
    """CPU of the same job in one process, one chunk, no queue (hydrorotor analyze), ms."""
    req = os.path.join(tmp, "chunk_job.json")
    open(req, "w").write(CHUNK_JOB)
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([BIN, "analyze", "examples/kaplan_45mw.json", req, "--chunks", "1"],
                   stdout=subprocess.DEVNULL, env=ENV, check=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return 1e3 * (r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)


def main_chunks():
    """Chunk throughput of one big chunked job (issue 14, chunks as tasks): a Campbell of
    CHUNK_SPEEDS speeds in N_CHUNKS chunks, on PostgreSQL with 1, 2 and 4 `hydrorotor worker
    --threads 1` processes (their chunks are rows of the shared queue, claimed by all), beside
    SQLite's one `serve --workers W` process (W threads through the in-memory chunk lane). Best
    of BENCH_QUEUE_REPS runs; CPU per chunk (workers, database) so that a figure can be judged
    on a machine shared with other load. Target: 2 workers >= 1.8x one on 2 cores."""
    compute = min(cli_cpu_ms() for _ in range(REPS)) / N_CHUNKS

    def measure(s, w):
        per_poll = s.poll_cost()
        chunk_run(s, per_poll)  # warm: the first start of every process
        runs = [chunk_run(s, per_poll) for _ in range(REPS)]
        best = max(runs, key=lambda r: r[0])
        return (best[0], min(r[1] for r in runs), min(r[2] for r in runs))
    rows, failed = each_setup("chunks", measure)
    print(f"chunks: one Campbell of {CHUNK_SPEEDS} speeds in {N_CHUNKS} chunks; its compute in one "
          f"process without a queue: {compute:.2f} ms CPU per chunk")
    print(f"{'engine':11s} {'workers':>7s} {'chunks/s':>9s} {'x 1':>6s} {'CPU ms/chunk':>13s} "
          f"{'of it DB':>9s} {'queue CPU/chunk':>16s}")
    for (engine, w), (cps, wk, db) in sorted(rows.items(),
                                             key=lambda r: (ENGINES.index(r[0][0]), r[0][1])):
        one = rows.get((engine, 1))
        ratio = f"{cps / one[0]:5.2f}x" if one else "  n/a"
        print(f"{engine:11s} {w:7d} {cps:9.1f} {ratio:>6s} {wk + db:13.2f} {db:9.2f} "
              f"{wk + db - compute:16.2f}")
    for engine in ENGINES:
        one, two = rows.get((engine, 1)), rows.get((engine, 2))
        if one and two:
            print(f"chunks: {engine} 2 workers / 1 worker: {two[0] / one[0]:.2f}x (target >= 1.8x)")
    return 1 if failed else 0


try:
    rc = main_chunks() if CHUNKS_PART else main()
finally:
    for p in procs:
        if p.poll() is None:
            p.kill()
            p.wait()
    shutil.rmtree(tmp, ignore_errors=True)
sys.exit(rc)

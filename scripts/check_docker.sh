#!/bin/sh
# scripts/check_docker.sh [BINARY] — what can be checked of docker/ without a container daemon
# (none runs where hydrorotor is developed and tested; CI runs this after `make`):
#  1. every shared library `ldd BINARY` shows (default build/hydrorotor) comes from a Debian
#     package (`dpkg -S`) that the runtime stage of docker/Dockerfile installs, or that one of
#     those depends on (recursively, from dpkg's own records); the libraries the binary names
#     itself (NEEDED) must come from a listed package. The list is read from the Dockerfile,
#     so the check and the image cannot drift: a new library is one line there.
#  2. the runtime list has no -dev package and each entry is a package of this Debian;
#  3. the Dockerfile has two stages, a non-root USER, a VOLUME, a HEALTHCHECK on /healthz;
#     docker/compose.yaml has PostgreSQL (postgres:15, a named volume, a healthcheck), an
#     HTTP-only serve that publishes the EXPOSEd port and workers, all on that database;
#  4. the image's layout works: the binary copied as /opt/hydrorotor/bin/hydrorotor is laid
#     out in a temporary directory with the files the Dockerfile copies, served with the
#     image's CMD arguments (port and paths rewritten), and the HEALTHCHECK command itself
#     (port rewritten) must pass against it and fail once it has stopped;
#  5. compose's serve and worker commands, with its PG* environment pointed at a throw-away
#     PostgreSQL (scripts/pg_cluster.sh), run a modal job and stop cleanly (skipped, with a
#     line saying so, when the PostgreSQL server binaries are absent).
set -eu
cd "$(dirname "$0")/.."
exec python3 - "${1:-build/hydrorotor}" <<'PY'
import json, os, re, shlex, shutil, signal, subprocess, sys, tempfile, time, urllib.request

import yaml

binary = sys.argv[1]
fails = []
def fail(msg):
    fails.append(msg)
    print("check-docker: FAIL " + msg)

# ---- the Dockerfile: stages, runtime package list, USER, VOLUME, HEALTHCHECK, CMD ----------
text = open("docker/Dockerfile").read()
lines = text.replace("\\\n", "\\\n").split("\n")
stages, cur = {}, None
for ln in lines:
    m = re.match(r"FROM\s+\S+(?:\s+AS\s+(\S+))?", ln, re.I)
    if m:
        cur = (m.group(1) or str(len(stages))).lower()
        stages[cur] = []
    elif cur is not None:
        stages[cur].append(ln)
if "build" not in stages or "runtime" not in stages or list(stages)[-1] != "runtime":
    fail("docker/Dockerfile must have a 'build' stage and end with a 'runtime' stage")
rt = stages.get("runtime", [])
pkgs, in_install = [], False
for ln in rt:
    if "apt-get install" in ln:
        in_install = True
        continue
    if in_install:
        m = re.match(r"\s+([a-z0-9][a-z0-9.+-]+)\s*\\$", ln)
        if m:
            pkgs.append(m.group(1))
        else:
            break
if not pkgs:
    fail("no runtime package list found (apt-get install in the runtime stage, one package a line)")
print("check-docker: runtime packages (docker/Dockerfile): " + " ".join(pkgs))
for p in pkgs:
    if p.endswith("-dev"):
        fail(f"runtime stage installs the -dev package {p}")
    st = subprocess.run(["dpkg-query", "-W", "-f=${Status}", p], capture_output=True, text=True)
    if "install ok installed" not in st.stdout:
        fail(f"runtime package {p} is not an installed package of this Debian (a typo, or not what the build links?)")

def instr(stage, name):
    """Instructions of a stage with their continuation lines joined."""
    out, buf = [], None
    for ln in stage:
        if buf is not None:
            buf += " " + ln.strip()
        elif re.match(rf"\s*{name}\b", ln, re.I):
            buf = ln.strip()[len(name):].strip()
        else:
            continue
        if buf.endswith("\\"):
            buf = buf[:-1]
        else:
            out.append(buf)
            buf = None
    return out

users = instr(rt, "USER")
if not users or users[-1] in ("root", "0"):
    fail("the runtime stage must end with a non-root USER")
volumes = [v for x in instr(rt, "VOLUME") for v in (json.loads(x) if x.startswith("[") else x.split())]
if not volumes:
    fail("no VOLUME for the database")
exposes = [e.split("/")[0] for x in instr(rt, "EXPOSE") for e in x.split()]
hc = instr(rt, "HEALTHCHECK")
hc_cmd = None
if not hc or "/healthz" not in hc[0]:
    fail("no HEALTHCHECK on /healthz")
else:
    m = re.search(r"CMD\s+(\[.*\])\s*$", hc[0])
    hc_cmd = json.loads(m.group(1)) if m else None
    if not hc_cmd:
        fail("HEALTHCHECK CMD must be in exec form (a JSON array)")
entry = instr(rt, "ENTRYPOINT")
cmd = instr(rt, "CMD")
cmd = [c for c in cmd if not c.startswith("--")]  # HEALTHCHECK's CMD is not an instruction
try:
    entry = json.loads(entry[-1]) if entry else []
    cmd = json.loads(cmd[-1]) if cmd else []
except ValueError:
    fail("ENTRYPOINT and CMD must be in exec form (JSON arrays)")
    entry, cmd = [], []

# ---- docker/compose.yaml -------------------------------------------------------------------
# PostgreSQL (postgres:15, its data on a named volume, a healthcheck), one `serve --workers 0`
# and a `worker` service, both built from docker/Dockerfile, on the database service through
# a postgresql:// URL, started once it is healthy. An SQLite serve instead must mount the
# Dockerfile's VOLUME (its database lives there).
comp = yaml.safe_load(open("docker/compose.yaml"))
services = comp.get("services") or {}
def arg_after(args, flag):
    return args[args.index(flag) + 1] if flag in args[:-1] else None
db = services.get("db")
if not db:
    fail("docker/compose.yaml has no 'db' service")
else:
    if not str(db.get("image", "")).startswith("postgres:15"):
        fail("compose's db service must run the postgres:15 image")
    named = [v.split(":")[0] for v in db.get("volumes", []) if str(v).endswith(":/var/lib/postgresql/data")]
    if not named or named[0] not in (comp.get("volumes") or {}):
        fail("compose's db service must keep /var/lib/postgresql/data on a named volume")
    if not (db.get("healthcheck") or {}).get("test"):
        fail("compose's db service has no healthcheck")
for name, sub in (("serve", "serve"), ("worker", "worker")):
    svc = services.get(name)
    if not svc:
        fail(f"docker/compose.yaml has no '{name}' service")
        continue
    if svc.get("build", {}).get("dockerfile") != "docker/Dockerfile":
        fail(f"compose's {name} service must build docker/Dockerfile")
    ccmd = [str(c) for c in svc.get("command", [])]
    if not ccmd or ccmd[0] != sub:
        fail(f"compose's {name} service must run `hydrorotor {sub}`")
        continue
    url = arg_after(ccmd, "--db") or ""
    if url.startswith(("postgresql://", "postgres://")):
        if (svc.get("depends_on") or {}).get("db", {}).get("condition") != "service_healthy":
            fail(f"compose's {name} service must wait for a healthy db")
        env = svc.get("environment") or {}
        if "@db" not in url and env.get("PGHOST") != "db":
            fail(f"compose's {name} service does not reach the db service (URL host or PGHOST)")
    elif name == "serve":
        targets = [v.split(":")[1] for v in svc.get("volumes", []) if ":" in v]
        for v in volumes:
            if v not in targets:
                fail(f"compose does not mount the Dockerfile's VOLUME {v} for the SQLite database")
    if name == "serve":
        if url.startswith(("postgresql://", "postgres://")) and arg_after(ccmd, "--workers") != "0":
            fail("compose's serve service must be HTTP only (--workers 0) beside the workers")
        ports = [str(p).split(":")[-1] for p in svc.get("ports", [])]
        for e in exposes:
            if e not in ports:
                fail(f"compose does not publish the EXPOSEd port {e}")
    elif not (svc.get("healthcheck") or {}).get("disable"):
        # the image's HEALTHCHECK asks /healthz, which a worker (no HTTP) never answers
        fail("compose's worker service must disable the image's /healthz HEALTHCHECK")

# ---- 1. ldd: every library from a runtime package or its dependencies ----------------------
def owner(path):
    for p in (os.path.realpath(path), path, "/usr" + path if not path.startswith("/usr") else path):
        r = subprocess.run(["dpkg", "-S", p], capture_output=True, text=True)
        if r.returncode == 0:
            return r.stdout.split(":")[0].strip()
    return None

status = subprocess.run(["dpkg-query", "-W", "-f=${Package}\t${Provides}\t${Pre-Depends}\t${Depends}\n"],
                        capture_output=True, text=True).stdout
deps, providers = {}, {}
def names(field):
    return [re.sub(r"[:\s(].*", "", alt.strip()) for group in field.split(",") if group.strip()
            for alt in group.split("|")]
for row in status.splitlines():
    pkg, prov, pre, dep = (row.split("\t") + ["", "", ""])[:4]
    deps[pkg] = names(pre) + names(dep)
    for v in names(prov):
        providers.setdefault(v, []).append(pkg)
closure, via, todo = set(pkgs), {p: p for p in pkgs}, list(pkgs)
while todo:
    p = todo.pop()
    for d in deps.get(p, []):
        for q in [d] + providers.get(d, []):
            if q in deps and q not in closure:
                closure.add(q)
                via[q] = via[p]
                todo.append(q)

if not os.path.exists(binary):
    fail(f"{binary} does not exist (run make first)")
else:
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]",
                            subprocess.run(["readelf", "-d", binary], capture_output=True, text=True).stdout))
    ldd = subprocess.run(["ldd", binary], capture_output=True, text=True).stdout
    for ln in ldd.splitlines():
        m = re.match(r"\s*(\S+)\s+=>\s+(/\S+)", ln)
        if not m:
            continue
        soname, path = m.groups()
        pkg = owner(path)
        if pkg is None:
            fail(f"{soname} ({path}) belongs to no Debian package")
        elif soname in needed and pkg not in pkgs and pkg != "libc6":
            fail(f"{soname} is linked directly but its package {pkg} is not in the runtime list of docker/Dockerfile")
        elif pkg not in closure and pkg != "libc6":
            fail(f"{soname} comes from {pkg}, which the runtime stage neither installs nor depends on")
        else:
            how = "listed" if pkg in pkgs else ("base image" if pkg == "libc6" else f"dependency of {via[pkg]}")
            print(f"check-docker: {soname:24s} {pkg:22s} {how}")

# ---- 4. the image's layout and its HEALTHCHECK, without a daemon ---------------------------
def lay_out(root):
    """The files the Dockerfile copies, under root/opt/hydrorotor (returned)."""
    opt = os.path.join(root, "opt/hydrorotor")
    os.makedirs(opt + "/bin")
    os.makedirs(opt + "/api")
    shutil.copy(binary, opt + "/bin/hydrorotor")
    shutil.copy("api/openapi.json", opt + "/api/")
    for d in ("web", "migrations", "examples"):
        shutil.copytree(d, os.path.join(opt, d))
    return opt

if os.path.exists(binary) and hc_cmd and entry and cmd:
    root = tempfile.mkdtemp(prefix="hr_docker_")
    srv = None
    try:
        opt = lay_out(root)
        os.makedirs(root + "/var/lib/hydrorotor")
        port_file = root + "/port"
        args = [a.replace("/opt/hydrorotor", opt).replace("/var/lib/hydrorotor", root + "/var/lib/hydrorotor")
                .replace("0.0.0.0:8080", "127.0.0.1:0") for a in entry + cmd]
        args += ["--port-file", port_file]
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
        log = open(root + "/log", "w")
        srv = subprocess.Popen(args, stdout=log, stderr=log, env=env)
        for _ in range(200):
            if os.path.exists(port_file) or srv.poll() is not None:
                break
            time.sleep(0.05)
        port = open(port_file).read().strip() if os.path.exists(port_file) else None
        if not port:
            fail("the server laid out as in the image did not start: " + open(root + "/log").read()[-500:])
        else:
            hc_port = [a.replace("8080", port) for a in hc_cmd]
            if subprocess.run(hc_port).returncode != 0:
                fail("the HEALTHCHECK command fails against a healthy server")
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/v1/units") as r:
                units = json.load(r)
            served = urllib.request.urlopen(f"http://127.0.0.1:{port}/api/v1/openapi.json").read()
            if served != open("api/openapi.json", "rb").read():
                fail("the image layout does not serve api/openapi.json")
            if not units.get("units"):
                fail("the image's --examples loaded no unit")
            print(f"check-docker: image layout served /healthz, {len(units['units'])} example units, the OpenAPI document")
            srv.send_signal(signal.SIGTERM)
            if srv.wait(timeout=30) != 0:
                fail("the server did not stop cleanly on SIGTERM (docker stop)")
            if subprocess.run(hc_port, stderr=subprocess.DEVNULL).returncode == 0:
                fail("the HEALTHCHECK command passes with no server")
            if not os.path.exists(root + "/var/lib/hydrorotor/hydrorotor.db"):
                fail("the database is not in the VOLUME directory")
    finally:
        if srv and srv.poll() is None:
            srv.kill()
            srv.wait()
        shutil.rmtree(root, ignore_errors=True)

# ---- 5. compose's serve and worker commands on a throw-away PostgreSQL ----------------------
# The db service stands in as scripts/pg_cluster.sh's cluster: compose's PG* environment with
# PGHOST rewritten to the cluster's socket directory (no password: the cluster trusts local
# connections), the image layout of section 4, the commands exactly as compose gives them
# (listen address and paths rewritten). A modal job POSTed to serve must be run by the worker,
# the HEALTHCHECK must pass against serve, and both must stop cleanly on SIGTERM.
def compose_run():
    have_pg = subprocess.run(["sh", "scripts/pg_cluster.sh", "bindir"], capture_output=True).returncode == 0
    sv, wk = services.get("serve") or {}, services.get("worker") or {}
    if not have_pg:
        print("check-docker: compose commands not run: no PostgreSQL server binaries")
        return
    root = tempfile.mkdtemp(prefix="hr_compose_", dir="/tmp")
    os.chmod(root, 0o755)  # as root the cluster belongs to the postgres user (pg_cluster.sh)
    pg, procs = os.path.join(root, "pg"), []
    try:
        if subprocess.run(["sh", "scripts/pg_cluster.sh", "start", pg], capture_output=True).returncode != 0:
            fail("compose check: the throw-away PostgreSQL did not start")
            return
        opt = lay_out(root)
        port_file = root + "/port"
        def argv(svc):
            return [opt + "/bin/hydrorotor"] + [str(a).replace("/opt/hydrorotor", opt)
                                               .replace("0.0.0.0:8080", "127.0.0.1:0")
                                               for a in svc.get("command", [])]
        def env_of(svc):
            e = {k: str(v) for k, v in (svc.get("environment") or {}).items() if k != "PGPASSWORD"}
            e["PGHOST"] = pg
            return dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", **e)
        log = open(root + "/log", "w")
        procs.append(subprocess.Popen(argv(sv) + ["--port-file", port_file], stdout=log, stderr=log, env=env_of(sv)))
        procs.append(subprocess.Popen(argv(wk), stdout=log, stderr=log, env=env_of(wk)))
        for _ in range(200):
            if os.path.exists(port_file) or procs[0].poll() is not None:
                break
            time.sleep(0.05)
        port = open(port_file).read().strip() if os.path.exists(port_file) else None
        if not port:
            fail("compose's serve command did not start: " + open(root + "/log").read()[-500:])
            return
        base = f"http://127.0.0.1:{port}"
        health = json.load(urllib.request.urlopen(base + "/healthz"))
        if health.get("engine") != "postgresql":
            fail(f"compose's serve does not run on PostgreSQL: /healthz {health}")
        if subprocess.run([a.replace("8080", port) for a in hc_cmd]).returncode != 0:
            fail("the HEALTHCHECK command fails against compose's serve")
        def post(path, body):
            req = urllib.request.Request(base + path, data=body, method="POST",
                                         headers={"Content-Type": "application/json"})
            return json.load(urllib.request.urlopen(req))
        unit = post("/api/v1/units", open("examples/kaplan_45mw.json", "rb").read())["id"]
        job = post(f"/api/v1/units/{unit}/analyses", open("examples/requests/kaplan_45mw_modal.json", "rb").read())["id"]
        status = None
        for _ in range(600):
            status = json.load(urllib.request.urlopen(f"{base}/api/v1/jobs/{job}"))["status"]
            if status in ("succeeded", "failed", "cancelled"):
                break
            time.sleep(0.1)
        if status != "succeeded":
            fail(f"compose's worker did not run the job (status {status}): " + open(root + "/log").read()[-500:])
        else:
            print(f"check-docker: compose's serve + worker on PostgreSQL ran modal job {job}")
        for p, name in zip(reversed(procs), ("worker", "serve")):
            p.send_signal(signal.SIGTERM)
            if p.wait(timeout=60) != 0:
                fail(f"compose's {name} did not stop cleanly on SIGTERM")
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
        subprocess.run(["sh", "scripts/pg_cluster.sh", "destroy", pg], capture_output=True)
        shutil.rmtree(root, ignore_errors=True)

if os.path.exists(binary) and hc_cmd:
    compose_run()

if fails:
    print(f"check-docker: {len(fails)} problem(s)")
    sys.exit(1)
print("check-docker: ok (the image itself is not built here: no container daemon)")
PY

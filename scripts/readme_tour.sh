#!/bin/sh
# scripts/readme_tour.sh — runs the commands of README.md's "A short tour" as a
# newcomer would paste them, so the README cannot drift from the program (issue 15: its first
# command once did nothing). The commands are read from the README itself: every ```sh block
# of that section, in order.
#  * A block that talks to a server (it sets B=http://127.0.0.1:8080) runs against a server
#    started here on a free port (B is rewritten to it), in a scratch directory.
#  * Every other block runs as it is, except that /tmp/ becomes a private scratch directory
#    (CI shares the machine). `ls DIR  # a b c` lines also check that a, b, c exist in DIR.
# Each block runs under bash -euo pipefail with a time limit; any failing command fails CI.
set -eu
cd "$(dirname "$0")/.."
exec python3 -u - <<'PY'
import json, os, re, shutil, signal, subprocess, sys, tempfile, time

readme = open("README.md", encoding="utf-8").read()
m = re.search(r"^## A short tour\n(.*?)(?=^## )", readme, re.S | re.M)
if not m:
    sys.exit("readme-tour: README.md has no '## A short tour' section")
blocks = re.findall(r"^```sh\n(.*?)^```", m.group(1), re.S | re.M)
if not blocks:
    sys.exit("readme-tour: no ```sh block in the tour")
scratch = tempfile.mkdtemp(prefix="hr_tour_")
repo = os.getcwd()
fails = 0
server = None

def run_block(i, code, cwd):
    print(f"readme-tour: block {i + 1}:\n" + "".join("  $ " + l + "\n" for l in code.strip().split("\n")))
    r = subprocess.run(["timeout", "600", "bash", "-euo", "pipefail", "-c", code], cwd=cwd)
    return r.returncode

try:
    for i, code in enumerate(blocks):
        if re.search(r"^B=http://127\.0\.0\.1:8080\s*$", code, re.M):
            d = os.path.join(scratch, f"http{i}")
            os.makedirs(d)
            port_file = os.path.join(d, "port")
            log = open(os.path.join(d, "server.log"), "w")
            server = subprocess.Popen(
                ["build/hydrorotor", "serve", "--db", os.path.join(d, "db"), "--listen",
                 "127.0.0.1:0", "--port-file", port_file, "--workers", "2"],
                stdout=log, stderr=log,
                env=dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1"))
            for _ in range(200):
                if os.path.exists(port_file) or server.poll() is not None:
                    break
                time.sleep(0.05)
            port = open(port_file).read().strip()
            code = re.sub(r"^B=http://127\.0\.0\.1:8080\s*$", f"B=http://127.0.0.1:{port}", code,
                          flags=re.M)
            # the block's relative paths (examples/…) are the repository's
            for p in re.findall(r"@(examples/\S+)", code):
                os.makedirs(os.path.join(d, os.path.dirname(p)), exist_ok=True)
                shutil.copy(p, os.path.join(d, p))
            rc = run_block(i, code, d)
            # what it downloads must be the real thing, not an error document
            for o in re.findall(r"-o\s+(\S+)\s", code):
                if o == "/dev/null":
                    continue
                f = os.path.join(d, o)
                body = open(f, "rb").read() if os.path.exists(f) else b""
                ok = len(body) > 0 and b"about:blank" not in body[:200]
                if o.endswith(".svg"):
                    ok = ok and b"<svg" in body[:300]
                elif o.endswith(".json"):
                    try:
                        json.loads(body)
                    except ValueError:
                        ok = False
                print(f"readme-tour: block {i + 1} wrote {o} ({len(body)} bytes)" + ("" if ok else ": BAD"))
                if not ok:
                    rc = rc or 1
            server.send_signal(signal.SIGTERM)
            server.wait(timeout=60)
            server = None
        else:
            code = code.replace("/tmp/", scratch + "/")
            rc = run_block(i, code, repo)
            for d, names in re.findall(r"^ls\s+(\S+)\s+#\s*(.+)$", code, re.M):
                for n in names.split():
                    if not os.path.exists(os.path.join(d, n)):
                        print(f"readme-tour: block {i + 1}: {d}/{n} is missing (the README says ls shows it)")
                        rc = rc or 1
        if rc != 0:
            print(f"readme-tour: block {i + 1} FAILED (exit {rc})")
            fails += 1
finally:
    if server and server.poll() is None:
        server.kill()
    shutil.rmtree(scratch, ignore_errors=True)
if fails:
    sys.exit(f"readme-tour: {fails} of {len(blocks)} blocks failed")
print(f"readme-tour: ok ({len(blocks)} blocks of README.md's tour)")
PY

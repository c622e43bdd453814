#!/bin/sh
# scripts/check_docs.sh — every document and comment cites files that exist in the repository
# (issue 15). Fails when a tracked file
#  * refers to the design sources kept beside the repository (their relative or absolute path),
#    which a clone does not contain;
#  * cites docs/NAME.md that does not exist, or (outside docs/) names API.md, MODEL.md, STYLE.md
#    or benchmarks.md without their directory;
#  * cites "STYLE X1" (a rule label) that docs/STYLE.md does not define as **X1**;
#  * cites "MODEL §n" / "docs/MODEL.md §n" that docs/MODEL.md has no heading "## n." for,
#    or "docs/benchmarks.md §n.m" without a heading "n.m" there;
#  * cites a section of docs/API.md by its title in quotes ("Measurements") that no heading
#    of docs/API.md contains;
#  * is a Markdown file whose relative link points at no file.
# CI runs it (.ci/run); it reads only what git tracks (plus docs/ being added).
set -eu
cd "$(dirname "$0")/.."
exec python3 - <<'PY'
import os, re, subprocess, sys

files = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"],
                       capture_output=True, text=True, check=True).stdout.split("\n")
files = [f for f in files if f and os.path.isfile(f)]
# Documents another branch of the same change adds (issue 15: the fidelity work writes these
# two); linked from docs/README.md already. Drop an entry once its file is in.
pending = {"docs/rim_offset.md", "docs/bearing_mesh.md"}
fails = []
def fail(msg):
    fails.append(msg)
    print("check-docs: " + msg)

def read(f):
    try:
        return open(f, encoding="utf-8").read()
    except (UnicodeDecodeError, OSError):
        return None

outside = re.compile(r"\.\./" + "shared|/work/" + "shared")
texts = {}
for f in files:
    t = read(f)
    if t is None:
        continue
    texts[f] = t
    for n, line in enumerate(t.split("\n"), 1):
        if outside.search(line):
            fail(f"{f}:{n}: refers outside the repository: {line.strip()[:100]}")

def headings(path, pattern):
    t = texts.get(path) or read(path) or ""
    return set(re.findall(pattern, t, re.M))

style_rules = headings("docs/STYLE.md", r"\*\*([A-Z][0-9]+)\*\*")
model_secs = headings("docs/MODEL.md", r"^## ([0-9]+)\.")
api_titles = [h.lower() for h in headings("docs/API.md", r"^#+ (.+)$")]
bench_secs = headings("docs/benchmarks.md", r"^##+ ([0-9]+(?:\.[0-9]+)*)\.? ")
if not style_rules:
    fail("docs/STYLE.md defines no rule labels (**X1**)")
if not model_secs:
    fail("docs/MODEL.md has no numbered sections (## 1. …)")

bare = re.compile(r"(?<![\w./-])(?:API|MODEL|STYLE|benchmarks)\.md")
docname = re.compile(r"(?<![\w./-])docs/([A-Za-z0-9_-]+\.md)")
style_ref = re.compile(r"STYLE ((?:[A-Z][0-9]+)(?:(?:[,/]| and |–|-| ?, ?)[A-Z]?[0-9]+)*)")
model_ref = re.compile(r"MODEL(?:\.md)? (§ ?[0-9]+(?:(?:, | and |–|-|/)§? ?[0-9]+)*)")
api_ref = re.compile(r"docs/API\.md(?:'s)? [\"“]([^\"”]+)[\"”]")
bench_ref = re.compile(r"benchmarks\.md (§ ?[0-9]+(?:\.[0-9]+)*)")
for f, t in texts.items():
    if f.startswith("scripts/check_docs.sh"):
        continue
    for n, line in enumerate(t.split("\n"), 1):
        if not f.startswith("docs/"):
            for m in bare.finditer(line):
                fail(f"{f}:{n}: names {m.group(0)} without its directory (docs/{m.group(0)})")
        for m in docname.finditer(line):
            if not os.path.exists("docs/" + m.group(1)) and "docs/" + m.group(1) not in pending:
                fail(f"{f}:{n}: cites docs/{m.group(1)}, which does not exist")
        for m in style_ref.finditer(line):
            first = m.group(1)[0]
            for part in re.split(r"[,/]| and |–|-", m.group(1)):
                part = part.strip()
                if not part:
                    continue
                label = part if part[0].isalpha() else first + part
                first = label[0]
                if label not in style_rules:
                    fail(f"{f}:{n}: cites STYLE {label}, which docs/STYLE.md does not define")
        for m in model_ref.finditer(line):
            for sec in re.findall(r"[0-9]+", m.group(1)):
                if sec not in model_secs:
                    fail(f"{f}:{n}: cites MODEL §{sec}, which docs/MODEL.md does not have")
        for m in api_ref.finditer(line):
            if not any(m.group(1).lower() in h for h in api_titles):
                fail(f"{f}:{n}: cites docs/API.md \"{m.group(1)}\", which is no section title there")
        for m in bench_ref.finditer(line):
            sec = m.group(1).lstrip("§ ")
            if sec not in bench_secs and sec.split(".")[0] not in bench_secs:
                fail(f"{f}:{n}: cites docs/benchmarks.md §{sec}, which it does not have")
    if f.endswith(".md"):
        for m in re.finditer(r"\]\(([^)#\s]+)(#[^)]*)?\)", t):
            target = m.group(1)
            if re.match(r"[a-z]+:", target):
                continue
            p = os.path.normpath(os.path.join(os.path.dirname(f), target))
            if not os.path.exists(p) and p not in pending:
                fail(f"{f}: links to {target}, which does not exist")

print(f"check-docs: {len(texts)} files read; {len(style_rules)} STYLE rules, "
      f"{len(model_secs)} MODEL sections, {len(bench_secs)} benchmark sections")
if fails:
    sys.exit(f"check-docs: {len(fails)} problem(s)")
print("check-docs: ok")
PY

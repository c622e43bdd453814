#!/usr/bin/env python3
"""Tables of examples/README.md and docs/rim_offset.md, computed by running the examples.

Every table lives between two marker lines

    <!-- BEGIN TABLE name (scripts/example_tables.py) -->
    ...
    <!-- END TABLE name -->

and is rewritten from `hydrorotor analyze` runs of the example units and requests, so that the
documentation cannot drift from the code (issue 16 item 6). Text outside the markers is not
touched; prose that quotes a number should quote it from a table.

    python3 scripts/example_tables.py            # rewrite the tables (run from anywhere)
    python3 scripts/example_tables.py --check    # exit 1 and show a diff when one is stale
    python3 scripts/example_tables.py --only porsi_loads,rim_offset_d

The binary is $HYDROROTOR, else build/hydrorotor (`make` builds it). The bifurcation table
runs five bifurcations of paper F's unit (about 7 s each, release build); everything else
takes a few seconds. Deterministic: the same build gives the same text.
"""
import argparse
import difflib
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("HYDROROTOR", os.path.join(ROOT, "build", "hydrorotor"))
EX = os.path.join(ROOT, "examples")
TONNE = 9.80665e3  # N per metric ton-force (paper A gives loads in tons)


def load(rel):
    with open(os.path.join(ROOT, rel)) as f:
        return json.load(f)


def analyze(unit, req):
    """Run `hydrorotor analyze` on two JSON values; the result document."""
    with tempfile.TemporaryDirectory() as d:
        up, rp, op = (os.path.join(d, n) for n in ("unit.json", "req.json", "out.json"))
        with open(up, "w") as f:
            json.dump(unit, f)
        with open(rp, "w") as f:
            json.dump(req, f)
        p = subprocess.run([BIN, "analyze", up, rp, "-o", op], capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("example_tables: hydrorotor analyze failed: %s%s" % (p.stdout, p.stderr))
        with open(op) as f:
            return json.load(f)


def md_table(head, rows):
    """A Markdown table; negative numbers in the cells get a true minus sign."""
    minus = lambda c: re.sub(r"(?<![\w.])-(?=\d)", "\u2212", c)
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(minus(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def pct(a, b):
    return "%+.0f %%" % (100.0 * (a / b - 1.0))


def force(v):
    return "%.2f MN" % (v / 1e6) if v >= 1e6 else "%.0f kN" % (v / 1e3)


# ---- paper F: bifurcation of the 45 MW Kaplan unit ------------------------------------------

BIF_CASES = [("fT 41.25 kN", "kaplan_45mw_ft41.json"), ("fT 55 kN, 1.0C", "kaplan_45mw.json"),
             ("fT 68.75 kN", "kaplan_45mw_ft69.json"), ("0.75C (55 kN)", "kaplan_45mw_c075.json"),
             ("1.25C (55 kN)", "kaplan_45mw_c125.json")]


def short_class(s):
    c = s["classification"]
    return "p%d" % s["period"] if c.startswith("period-") else c


def runs(speeds):
    """'p1 300–398; p4 400; LoC 402–404; ...' (consecutive speeds of one class merged)."""
    out, i = [], 0
    while i < len(speeds):
        j = i
        while j + 1 < len(speeds) and short_class(speeds[j + 1]) == short_class(speeds[i]):
            j += 1
        a, b = speeds[i]["speed_rpm"], speeds[j]["speed_rpm"]
        out.append("%s %g" % (short_class(speeds[i]), a) if i == j
                   else "%s %g–%g" % (short_class(speeds[i]), a, b))
        i = j + 1
    return "; ".join(out)


def table_bifurcation():
    req = load("examples/requests/kaplan_45mw_bifurcation.json")
    res = [(name, analyze(load("examples/" + f), req)) for name, f in BIF_CASES]
    # F's Omega_0 is not printed: matched so that the 55 kN first contact is F's 1.84 Omega_0
    w0 = res[1][1]["first_contact_speed_rpm"] / 1.84
    rows = []
    for name, r in res:
        sp = r["speeds"]
        first = r["first_contact_speed_rpm"]
        if first is None:
            rows.append([name, "none", runs(sp), "—", "—", "—"])
            continue
        k = next(i for i, s in enumerate(sp) if s["speed_rpm"] == first)
        after = sp[min(k + 3, len(sp) - 1)]
        top = max(sp, key=lambda s: s["max_contact_force"])
        back = [s for s in sp if s["backward_whirl"]]
        if back:
            bw = "from %g rpm (%d speeds), ≤ %.0f %% of the time" % (
                back[0]["speed_rpm"], len(back),
                100 * max(s["backward_whirl_fraction"] for s in back))
            full = [s for s in back if s["backward_whirl_fraction"] >= 0.995]
            if full:
                bw += "; 100 %% from %g rpm" % full[0]["speed_rpm"]
        else:
            bw = "not flagged at any speed"
        rows.append([name, "%g rpm (%.2f Ω0,F)" % (first, first / w0), runs(sp),
                     "%s at %g, %s at %g" % (force(sp[k]["max_contact_force"]), first,
                                             force(after["max_contact_force"]), after["speed_rpm"]),
                     "%s at %g" % (force(top["max_contact_force"]), top["speed_rpm"]), bw])
    head = ["case", "first contact", "motion (rpm; pN = period N, LoC = no period found)",
            "fC,max at first contact and 6 rpm later", "fC,max overall",
            "backward whirl (in contact)"]
    return md_table(head, rows) + "\n\nΩ0,F = %.0f rpm (the 55 kN first contact / 1.84)." % w0


# ---- papers B and D: the 70 MW generator rotor, alpha and rim offset --------------------------

def rotor_at(base, alpha, offset, **gen):
    """Copy of a 70 MW unit with the hub (and the rotor) at alpha L and rim_offset `offset`."""
    u = json.loads(json.dumps(base))
    L = sum(s["length"] for s in u["shaft"]["sections"])
    u["shaft"]["sections"][0]["length"] = alpha * L
    u["shaft"]["sections"][1]["length"] = (1 - alpha) * L
    u["rigid_bodies"][0]["z"] = alpha * L
    u["generator"]["hub_z"] = alpha * L
    u["generator"]["rim_offset"] = offset
    for k, v in gen.items():
        if k == "stator_x":
            u["generator"]["stator_eccentricity"]["x"] = v
        else:
            u["generator"]["magnetic_pull"][k] = v
    return u


def b_freqs(alpha, offset, pull=True):
    """Lowest and highest undamped frequency (Hz) at 0 rpm of generator_70mw at alpha."""
    base = load("examples/generator_70mw.json")
    base["damping"] = {"mass_proportional": 0, "stiffness_proportional": 0}
    u = rotor_at(base, alpha, offset, **({} if pull else {"k_radial": 0}))
    m = analyze(u, {"type": "modal", "speed_rpm": 0, "modes": 4})["modes"]
    return m[0]["freq_hz"], m[-1]["freq_hz"]


def fpair(f):
    return "%.3f / %.3f" % f


def table_generator_70mw_b():
    h = load("examples/generator_70mw.json")["generator"]["rim_height"]
    rows, drop_pull, drop_rim = [], [], []
    for a in (0.5, 0.6, 0.7, 0.8):
        off = b_freqs(a, 0.0, pull=False)
        f0, f2, f4 = b_freqs(a, 0.0), b_freqs(a, -0.2 * h), b_freqs(a, -0.4 * h)
        drop_pull.append((f0[0] / off[0] - 1, a))
        drop_rim.append((f4[0] / f0[0] - 1, a))
        rows.append(["%.1f" % a, fpair(off), fpair(f0), fpair(f2), fpair(f4),
                     pct(f0[0], off[0]), pct(f4[0], f0[0])])
    head = ["α", "EMP = 0", "l/h = 0", "l/h = −0.2 (`rim_offset` −0.6)",
            "l/h = −0.4 (−1.2)", "lower, pull on vs off (l = 0)", "lower, l/h = −0.4 vs 0"]
    p, r = min(drop_pull), min(drop_rim)
    return (md_table(head, rows) +
            "\n\nLower / upper undamped natural frequency (Hz) at Ω = 0 (`modal`, damping set to "
            "0), l/h in B's sign. The largest drop of the lower frequency from switching the "
            "pull on is %.0f %% (α = %.1f); from moving the rim to l/h = −0.4 with the pull on, "
            "%.0f %% (α = %.1f)." % (-100 * p[0], p[1], -100 * r[0], r[1]))


def table_rim_offset_b():
    rows = []
    for typed in (0.0, -0.6, -1.2, 0.6, 1.2):
        lo, hi = b_freqs(0.7, typed)
        rows.append(["%+g" % typed if typed else "0", "%.3f" % lo, "%.3f" % hi,
                     "at" if typed == 0 else "%g m %s" % (abs(typed),
                                                          "above" if typed < 0 else "below")])
    return md_table(["`rim_offset` typed (m)", "lower (Hz)", "upper (Hz)", "rim centre"], rows) + \
        ("\n\nα = 0.7, h = 3 m. B's l/h = −0.2, −0.4 are the rows −0.6, −1.2: the lower frequency "
         "falls, the upper rises; typed with the other sign (+0.6, +1.2) the trend reverses.")


def d_response(offset, u0):
    base = load("examples/generator_70mw_d_5pct.json")
    u = rotor_at(base, 0.7, offset, stator_x=u0 * base["generator"]["air_gap"])
    r = analyze(u, {"type": "static", "speed_rpm": 125, "modes": 4})
    return r["rotor_displacement"]["hub"] if r["found"] else None


def table_rim_offset_d():
    rows = []
    for u0 in (0.01, 0.02, 0.03, 0.036, 0.04, 0.05):
        e0, ed, ew = d_response(0.0, u0), d_response(-0.6, u0), d_response(0.6, u0)
        cell = lambda e: "—" if e is None else ("%.4f (%s)" % (e, pct(e, e0)) if e0 else "%.4f" % e)
        rows.append(["%.1f %%" % (100 * u0), "—" if e0 is None else "%.4f" % e0, cell(ed), cell(ew)])
    return md_table(["u0 = stator eccentricity / ΔR", "e′, l = 0",
                     "e′, D's lifted l/h = 0.2 typed −0.6 m", "e′, D's 0.2 typed +0.6 m (wrong)"],
                    rows) + "\n\nα = 0.7, h = 3 m, `static` at 125 rpm; e′ = |q_hub| / ΔR."


# ---- paper A: the synthetic Porsi record read back ---------------------------------------------

def table_porsi_loads():
    meas = "examples/measurements/"
    r = analyze(load(meas + "porsi_unit.json"),
                {"type": "bearing_load", "measurement": load(meas + "porsi_operating.json"),
                 "reference": load(meas + "porsi_standstill.json")})
    rows = []
    for b in r["bearings"]:
        one = next((d for d in b["dynamic"] if d["label"] == "1x"), None)
        rows.append([b["name"], "(%.0f, %.0f)" % (b["mean"]["x"], b["mean"]["y"]),
                     "%.2f kN = %.2f t" % (b["mean_magnitude"] / 1e3, b["mean_magnitude"] / TONNE),
                     "—" if one is None else "%.0f / %.0f" % (one["x"]["amp"], one["y"]["amp"])])
    return md_table(["bracket", "static load read back (x, y) N", "magnitude",
                     "1× amplitude x / y (N)"], rows) + \
        ("\n\n`bearing_load` of `porsi_operating.json` with `porsi_standstill.json` as the "
         "pre-load reference; paper A: \"approximately 4 and 2 metric tons\" upper and lower.")


TABLES = {
    "bifurcation": table_bifurcation,
    "generator_70mw_b": table_generator_70mw_b,
    "porsi_loads": table_porsi_loads,
    "rim_offset_b": table_rim_offset_b,
    "rim_offset_d": table_rim_offset_d,
}
FILES = ["examples/README.md", "docs/rim_offset.md"]
BLOCK = re.compile(r"(<!-- BEGIN TABLE (\w+) \(scripts/example_tables.py\) -->\n)(.*?)"
                   r"(<!-- END TABLE \2 -->)", re.S)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true", help="do not write; exit 1 when stale")
    ap.add_argument("--only", help="comma-separated table names")
    a = ap.parse_args()
    only = set(a.only.split(",")) if a.only else None
    if not os.access(BIN, os.X_OK):
        sys.exit("example_tables: no binary %s (run make, or set HYDROROTOR)" % BIN)
    cache, stale, seen = {}, False, set()

    def fill(m):
        name = m.group(2)
        seen.add(name)
        if name not in TABLES:
            sys.exit("example_tables: unknown table %r" % name)
        if only is not None and name not in only:
            return m.group(0)
        if name not in cache:
            cache[name] = TABLES[name]()
        return m.group(1) + cache[name] + "\n" + m.group(4)

    for rel in FILES:
        path = os.path.join(ROOT, rel)
        with open(path) as f:
            old = f.read()
        new = BLOCK.sub(fill, old)
        if new != old:
            stale = True
            if a.check:
                sys.stdout.writelines(difflib.unified_diff(
                    old.splitlines(True), new.splitlines(True), rel, rel + " (regenerated)"))
            else:
                with open(path, "w") as f:
                    f.write(new)
                print("example_tables: rewrote %s" % rel)
    missing = set(TABLES) - seen
    if missing:
        sys.exit("example_tables: no markers for %s" % ", ".join(sorted(missing)))
    if a.check and stale:
        sys.exit("example_tables: tables are stale; run python3 scripts/example_tables.py")


if __name__ == "__main__":
    main()

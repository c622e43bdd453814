#!/usr/bin/env python3
"""bench/scipy_rub.py EXPORT — the reference integration of issue 5's benchmark.

Reads the reduced paper F system written by bench/bench_bifurcation.c ($BENCH_RUB_EXPORT):
    M q'' + (C + omega G) q' + K q = Re(F e^{i omega t}) + F0 + fC(q, q')
with the discharge-ring contact fC on the turbine DOFs (docs/MODEL.md section 6, core/contact.h:
smoothed sign v / sqrt(v^2 + vs^2)), integrates it from rest over the same revolutions with
scipy.integrate.solve_ivp(method="DOP853") at the same rtol and atol (displacements atol_disp,
velocities atol_vel) as the core run, samples the Poincare sections omega t = 2 pi k from the
dense output (t_eval), and prints the wall time, the ratio to the core's time measured in the
same run, and the largest difference between the two sets of Poincare points (turbine x, y)
relative to the clearance. Equal accuracy: a reference integration by solve_ivp at rtol 1e-12
(atol 1e-4 times the benchmark's) gives each integrator's Poincare-point error: scipy's, the
core's DOP853 and Dormand-Prince 5(4) at the benchmark tolerances, and the core's own reference
(rtol 1e-13), so the ratio is read at the accuracy each one reaches. The scipy time is the
median of $SCIPY_RUB_REPS runs (default 3), the core's the median of 5 in the bench. No events (solve_ivp's event location would only add cost; the
contact force is continuous at r = delta). Prints figures only.
"""
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def load(path):
    d = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if parts:
                d[parts[0]] = parts[1:]
    return d


def main():
    d = load(sys.argv[1])
    n = int(d["n"][0])
    w = float(d["omega"][0])
    rtol, atol_d, atol_v = (float(d[k][0]) for k in ("rtol", "atol_disp", "atol_vel"))
    revs, nsec = int(d["revolutions"][0]), int(d["sections"][0])
    jx, jy = (int(v) for v in d["turbine"])
    delta, kc, mu, R, vs = (float(v) for v in d["contact"])
    mat = {k: np.array([float(v) for v in d[k]]).reshape((n, n), order="F") for k in "MCGK"}
    fre, fim, f0 = (np.array([float(v) for v in d[k]]) for k in ("Fre", "Fim", "F0"))
    minv = np.linalg.inv(mat["M"])
    a_k = minv @ mat["K"]
    a_c = minv @ (mat["C"] + w * mat["G"])
    b_re, b_im, b_0 = minv @ fre, minv @ fim, minv @ f0
    m_x, m_y = minv[:, jx].copy(), minv[:, jy].copy()

    def rhs(t, y):
        q, v = y[:n], y[n:]
        c, s = np.cos(w * t), np.sin(w * t)
        acc = b_re * c - b_im * s + b_0 - a_k @ q - a_c @ v
        x, yy = q[jx], q[jy]
        r = np.hypot(x, yy)
        if r >= delta:
            vc = R * w + (x * v[jy] - yy * v[jx]) / r
            sg = vc / np.sqrt(vc * vc + vs * vs) if vs > 0 else np.sign(vc)
            g = -kc * (1 - delta / r)
            acc = acc + m_x * (g * (x - mu * yy * sg)) + m_y * (g * (yy + mu * x * sg))
        return np.concatenate((v, acc))

    period = 2 * np.pi / w
    t_end = revs * period
    t_eval = period * np.arange(revs - nsec + 1, revs + 1)

    def run(rt, ad, av):
        atol = np.concatenate((np.full(n, ad), np.full(n, av)))
        t0, c0 = time.perf_counter(), time.thread_time()
        sol = solve_ivp(rhs, (0.0, t_end), np.zeros(2 * n), method="DOP853", rtol=rt, atol=atol,
                        t_eval=t_eval, max_step=0.25 * period)
        return sol, time.perf_counter() - t0, time.thread_time() - c0

    reps = int(os.environ.get("SCIPY_RUB_REPS", "3"))
    times, cpus = [], []
    for _ in range(max(1, reps)):
        sol, ts, tc = run(rtol, atol_d, atol_v)
        if not sol.success:
            print("scipy_rub: solve_ivp failed:", sol.message)
            return 1
        times.append(ts)
        cpus.append(tc)
    ts, tcpu = float(np.median(times)), float(np.median(cpus))
    # Reference: scipy at rtol 1e-12 (independent of the core), atol scaled alike.
    ref_rtol = 1e-12
    ref, _, _ = run(ref_rtol, atol_d * 1e-4, atol_v * 1e-4)
    if not ref.success:
        print("scipy_rub: reference solve_ivp failed:", ref.message)
        return 1

    def pts(prefix):
        return (np.array([float(v) for v in d[prefix + "_x"]]),
                np.array([float(v) for v in d[prefix + "_y"]]),
                np.array([float(v) for v in d[prefix + "_t"]]))

    def err(ax, ay, bx, by):
        k = min(len(ax), len(bx))
        if not k:
            return float("nan")
        return max(np.max(np.abs(ax[-k:] - bx[-k:])), np.max(np.abs(ay[-k:] - by[-k:])))

    def align(prefix):
        """The core's points on scipy's t_eval grid (section k = round(omega t / 2 pi)): the
        core may keep the section at t_end or end one revolution earlier by round-off."""
        x, y, t = pts(prefix)
        kc = np.rint(t / period).astype(int)
        ks = np.rint(t_eval / period).astype(int)
        pos = {k: i for i, k in enumerate(kc)}
        idx = [pos[k] for k in ks if k in pos]
        return x[idx], y[idx], t[idx], np.array([k in pos for k in ks])

    cx, cy, ct, sel = align("core")
    c5x, c5y, _, sel5 = align("core5")
    crx, cry, _, selr = align("coreref")
    if not (np.array_equal(sel, sel5) and np.array_equal(sel, selr)):
        print("scipy_rub: the core runs kept different sections")
        return 1
    px, py = sol.y[jx][sel], sol.y[jy][sel]
    rx, ry = ref.y[jx][sel], ref.y[jy][sel]
    core_s, core_c = float(d["core_seconds"][0]), float(d["core_cpu"][0])
    core5_s, core5_c = float(d["core5_seconds"][0]), float(d["core5_cpu"][0])
    k = min(len(cx), len(px))
    dt = np.max(np.abs(ct[-k:] - sol.t[sel][-k:])) if k else float("nan")
    spread = max(np.ptp(rx[-k:]), np.ptp(ry[-k:])) / delta if k else float("nan")
    print("scipy solve_ivp DOP853 (%d DOF, %d revolutions, rtol %g, atol %g): %.3f s (median of %d;"
          " CPU %.3f s), %d rhs; core DOP853 %.4f s (CPU %.4f s, %s rhs): core is %.0fx faster per"
          " speed (CPU time %.0fx; target >= 100x); core Dormand-Prince 5(4) %.4f s: %.0fx (CPU %.0fx)"
          % (n, revs, rtol, atol_d, ts, len(times), tcpu, sol.nfev, core_s, core_c,
             d["core_rhs"][0], ts / core_s, tcpu / core_c, core5_s, ts / core5_s, tcpu / core5_c))
    print("Poincare points (%d, turbine x, y) vs scipy DOP853 rtol %g (independent reference): "
          "scipy %.2e delta, core DOP853 %.2e delta, core Dormand-Prince 5(4) %.2e delta, core "
          "reference (rtol %s) %.2e delta"
          % (k, ref_rtol, err(px, py, rx, ry) / delta, err(cx, cy, rx, ry) / delta,
             err(c5x, c5y, rx, ry) / delta, d["ref_rtol"][0], err(crx, cry, rx, ry) / delta))
    print("Poincare points: max |core DOP853 - scipy| = %.2e delta at the same tolerances (section"
          " times agree to %.1e s; spread of the points %.2e delta)"
          % (err(cx, cy, px, py) / delta, dt, spread))
    if spread > 1e-3:
        # Not period-1: when even the two references (core rtol 1e-13, scipy rtol 1e-12) part
        # by about the spread, the motion is chaotic and point-by-point errors say nothing;
        # compare the extent of the sets of points (radius r / delta) instead.
        def extent(x, y):
            r = np.hypot(x, y) / delta
            return "%.4f .. %.4f" % (r.min(), r.max())

        print("not period-1 (the references differ by %.2e delta, the points spread %.2e delta):"
              " pointwise errors are meaningless; Poincare radius r / delta: scipy ref %s, scipy"
              " %s, core ref %s, core DOP853 %s, core Dormand-Prince 5(4) %s"
              % (err(crx, cry, rx, ry) / delta, spread, extent(rx, ry), extent(px, py),
                 extent(crx, cry), extent(cx, cy), extent(c5x, c5y)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

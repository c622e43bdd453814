#!/usr/bin/env python3
"""bench/scipy_rub.py EXPORT — the reference integration of issue 5's benchmark.

Reads the reduced paper F system written by bench/bench_bifurcation.c ($BENCH_RUB_EXPORT):
    M q'' + (C + omega G) q' + K q = Re(F e^{i omega t}) + F0 + fC(q, q')
with the discharge-ring contact fC on the turbine DOFs (MODEL.md section 6, core/contact.h:
smoothed sign v / sqrt(v^2 + vs^2)), integrates it from rest over the same revolutions with
scipy.integrate.solve_ivp(method="DOP853") at the same rtol and atol (displacements atol_disp,
velocities atol_vel) as the core run, samples the Poincare sections omega t = 2 pi k from the
dense output (t_eval), and prints the wall time, the ratio to the core's time measured in the
same run, and the largest difference between the two sets of Poincare points (turbine x, y)
relative to the clearance. No events (solve_ivp's event location would only add cost; the
contact force is continuous at r = delta). Prints figures only.
"""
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
    atol = np.concatenate((np.full(n, atol_d), np.full(n, atol_v)))
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_end), np.zeros(2 * n), method="DOP853", rtol=rtol, atol=atol,
                    t_eval=t_eval, max_step=0.25 * period)
    ts = time.perf_counter() - t0
    if not sol.success:
        print("scipy_rub: solve_ivp failed:", sol.message)
        return 1
    core_s = float(d["core_seconds"][0])
    cx = np.array([float(v) for v in d["core_x"]])
    cy = np.array([float(v) for v in d["core_y"]])
    ct = np.array([float(v) for v in d["core_t"]])
    px, py = sol.y[jx], sol.y[jy]
    k = min(len(cx), len(px))
    dt = np.max(np.abs(ct[-k:] - sol.t[-k:])) if k else float("nan")
    diff = max(np.max(np.abs(cx[-k:] - px[-k:])), np.max(np.abs(cy[-k:] - py[-k:]))) if k else float("nan")
    spread = max(np.ptp(px[-k:]), np.ptp(py[-k:])) / delta if k else float("nan")
    print("scipy solve_ivp DOP853 (%d DOF, %d revolutions, rtol %g): %.2f s, %d rhs; core %.3f s;"
          " core is %.0fx faster (target >= 100x)" % (n, revs, rtol, ts, sol.nfev, core_s, ts / core_s))
    print("Poincare points (%d, turbine x, y): max |core - scipy| = %.2e m = %.2e delta"
          " (section times agree to %.1e s; spread of the points %.2e delta)"
          % (k, diff, diff / delta, dt, spread))
    return 0


if __name__ == "__main__":
    sys.exit(main())

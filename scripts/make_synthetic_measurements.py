#!/usr/bin/env python3
"""Synthetic measurement records for examples/measurements/ (issue 7 "Test data").

Same forward model as api/synth.c (independent of core/measure.c): n equally spaced
pin-jointed spokes at phi_i = phi_0 + 360 i / n, inclined beta, E A each, hold a rigid hub;
a bearing load F shortens spoke i by cos(beta) (u . e_i), so

    eps_i = -(2 / (n E A cos beta)) (F . e_i)

Apparent strain (paper A eq 3) = eps_i + pre-load p_i + thermal strain theta(t) (read also by
the temperature-compensation gauge) + 50 Hz pick-up + noise. Loads as in paper A Fig 4: a
static load (A: "the maximum static forces acting on the upper and lower bearings respectively
... approximately 4 and 2 metric tons", i.e. 39.2 kN upper, 19.6 kN lower), the 2.08 Hz running
speed (125 rpm), the 10.4 Hz blade passing (5 blades) and a
0.65 Hz draft-tube vortex-rope load; paper C's Porjus unit turns at 83.3 rpm.

Units: paper A's Porsi unit, upper bracket 12 spokes A = 25 040 mm^2, lower bracket 8 spokes
inclined 5 deg A = 42 620 mm^2; paper C's Porjus unit, 18 spokes A = 27 300 mm^2.
Run from the repository root: python3 scripts/make_synthetic_measurements.py
Deterministic (fixed seeds); rewrites the files.
"""
import json
import math
import os
import random

E = 2.06e11
OUT = os.path.join("examples", "measurements")


def bracket(name, bearing, n, area, incl_deg, phi0_deg, rng, t, load, preload, theta,
            mains=3e-7, noise=2e-8):
    """Channels of one bracket: spokes, then its temperature-compensation gauge."""
    chans = []
    cb = math.cos(math.radians(incl_deg))
    g = -2.0 / (n * E * area * cb)
    for i in range(n):
        phi = phi0_deg + 360.0 * i / n
        c, s = math.cos(math.radians(phi)), math.sin(math.radians(phi))
        p = preload * (1 + 0.6 * math.cos(math.radians(phi) - 0.7) + 0.3 * math.sin(1.7 * i + 0.3))
        samples = []
        for k, tk in enumerate(t):
            fx, fy = load(tk)
            v = (g * (fx * c + fy * s) + p + theta(tk)
                 + mains * math.sin(2 * math.pi * 50 * tk + 0.2 + 0.5 * i)
                 + noise * rng.uniform(-1, 1))
            samples.append(float("%.6e" % v))
        ch = {"name": "%s%d" % (name, i), "kind": "spoke_strain", "bearing": bearing,
              "angle_deg": round(phi, 4), "E": E, "area": area, "samples": samples}
        if incl_deg:
            ch["inclination_deg"] = incl_deg
        chans.append(ch)
    chans.append({"name": "%s_temp" % name, "kind": "temperature_strain", "bearing": bearing,
                  "samples": [float("%.6e" % theta(tk)) for tk in t]})
    return chans


def tones(static, parts):
    """F(t) = static + sum of Re((X, Y) e^{i 2 pi f t})."""
    def f(t):
        fx, fy = static
        for freq, x, y in parts:
            e = complex(math.cos(2 * math.pi * freq * t), math.sin(2 * math.pi * freq * t))
            fx += (x * e).real
            fy += (y * e).real
        return fx, fy
    return f


def record(title, fs, seconds, rpm, chans, **meta):
    r = {"title": title, "sample_rate_hz": fs, "speed_rpm": rpm}
    r.update(meta)
    r["channels"] = chans
    return r


def write(name, obj):
    path = os.path.join(OUT, name)
    with open(path, "w") as f:
        json.dump(obj, f, separators=(",", ":"))
        f.write("\n")
    print("wrote %s (%d bytes)" % (path, os.path.getsize(path)))


def porsi(fs=200.0, seconds=20.0):
    n = int(fs * seconds)
    t = [k / fs for k in range(n)]
    f1 = 125.0 / 60.0  # 2.08 Hz
    # A's 4 t upper / 2 t lower static loads (39.2 / 19.6 kN), directions as before
    up = tones((35500.0, -16700.0),
               [(f1, 7300 * complex(math.cos(0.4), math.sin(0.4)),
                 -1j * 7300 * complex(math.cos(0.4), math.sin(0.4))),
                (0.65, 2100, 0), (5 * f1, 1500 * complex(math.cos(1.1), math.sin(1.1)), 0)])
    lo = tones((-17950.0, 7900.0),
               [(f1, 5200 * complex(math.cos(-0.9), math.sin(-0.9)),
                 -1j * 5200 * complex(math.cos(-0.9), math.sin(-0.9))),
                (0.65, 3400, 1200), (5 * f1, 2600, -2600j)])
    drift = lambda t0, rate: (lambda tk: t0 + rate * tk)
    rng = random.Random(2008)
    op = (bracket("u", "upper guide bearing", 12, 0.02504, 0.0, 15.0, rng, t, up, 1.2e-5,
                  drift(4.0e-6, 1.25e-7))
          + bracket("l", "lower guide bearing", 8, 0.04262, 5.0, 22.5, rng, t, lo, 2.3e-5,
                    drift(2.5e-6, 0.8e-7)))
    write("porsi_operating.json",
          record("Porsi G2, 125 rpm, 10 MW (synthetic, paper A Fig 4 sources)", fs, seconds,
                 125.0, op, power_mw=10.0, excitation=0.85,
                 notes="static upper (35500, -16700) N = 4.0 t, lower (-17950, 7900) N = 2.0 t; 1x 7300 / 5200 N "
                       "forward; 0.65 Hz rope 2100 / 3400 N; 10.4 Hz blade passing 1500 / 2600 N; "
                       "50 Hz pick-up 3e-7; noise 2e-8; thermal drift"))
    ns = int(fs * 5)
    ts = [k / fs for k in range(ns)]
    zero = lambda tk: (0.0, 0.0)
    rng = random.Random(77)
    ref = (bracket("u", "upper guide bearing", 12, 0.02504, 0.0, 15.0, rng, ts, zero, 1.2e-5,
                   lambda tk: 1.4e-6)
           + bracket("l", "lower guide bearing", 8, 0.04262, 5.0, 22.5, rng, ts, zero, 2.3e-5,
                     lambda tk: 0.9e-6))
    write("porsi_standstill.json",
          record("Porsi G2 at standstill (pre-load reference)", fs, 5, 0.0, ref))
    # excitation series for pull_separation: 1x = 3100 + 6400 E^2 N on the upper bracket
    for ex in (0.4, 0.7, 1.0):
        amp = 3100 + 6400 * ex * ex
        load = tones((9000 + 14000 * ex * ex, 0.0), [(f1, amp, -1j * amp)])
        rng = random.Random(int(ex * 100))
        tt = [k / 100.0 for k in range(1200)]
        ch = bracket("u", "upper guide bearing", 12, 0.02504, 0.0, 15.0, rng, tt, load, 0.0,
                     lambda tk: 0.0, mains=0.0)
        write("porsi_excitation_%03d.json" % int(round(ex * 100)),
              record("Porsi G2, excitation %.1f (synthetic)" % ex, 100.0, 12, 125.0, ch,
                     excitation=ex))


def porjus(fs=200.0, seconds=20.0):
    n = int(fs * seconds)
    t = [k / fs for k in range(n)]
    f1 = 83.3 / 60.0
    load = tones((31200.0, 8700.0), [(f1, 6100, -6100j), (0.3 * f1, 1800, 0)])
    rng = random.Random(1983)
    ch = bracket("s", "generator guide bearing", 18, 0.0273, 0.0, 10.0, rng, t, load, 1.6e-5,
                 lambda tk: 3.1e-6 + 0.9e-7 * tk)
    write("porjus_operating.json",
          record("Porjus U9, 83.3 rpm (synthetic, paper C bracket)", fs, seconds, 83.3, ch,
                 notes="static (31200, 8700) N; 1x 6100 N forward; rope 0.3x 1800 N"))


def units():
    steel = {"steel": {"E": 2.06e11, "nu": 0.29, "rho": 7850}}
    write("porsi_unit.json", {
        "name": "Porsi-like unit (synthetic measurements, paper A)", "rated_speed_rpm": 125,
        "materials": steel,
        "shaft": {"sections": [{"length": 9.0, "outer_diameter": 0.8, "inner_diameter": 0.2,
                                "material": "steel", "elements": 9}]},
        "rigid_bodies": [{"name": "generator rotor", "z": 2.5, "mass": 150000, "Jp": 2.1e6,
                          "Jt": 1.2e6}],
        "bearings": [{"name": "upper guide bearing", "z": 0.5, "k": [[9e8, 0], [0, 9e8]],
                      "c": [[4e6, 0], [0, 4e6]]},
                     {"name": "lower guide bearing", "z": 4.5, "k": [[1.2e9, 0], [0, 1.2e9]],
                      "c": [[5e6, 0], [0, 5e6]]},
                     {"name": "turbine guide bearing", "z": 8.0, "k": [[7e8, 0], [0, 7e8]],
                      "c": [[3e6, 0], [0, 3e6]]}],
        "generator": {"hub_z": 2.5, "rim_height": 1.5, "rim_offset": 0.0, "air_gap": 0.02,
                      "magnetic_pull": {"model": "linear", "k_radial": 2.3e8,
                                        "k_tangential": 0},
                      "stator_eccentricity": {"x": 0, "y": 0}},
        "turbine": {"z": 9.0, "radius": 1.5, "clearance": 0.002, "contact_stiffness": 1e10,
                    "lateral_force": {"x": 20000, "y": 0}, "blades": 5}})
    write("porjus_unit.json", {
        "name": "Porjus-like unit (synthetic measurements, paper C)", "rated_speed_rpm": 83.3,
        "materials": steel,
        "shaft": {"sections": [{"length": 6.0, "outer_diameter": 0.7, "inner_diameter": 0.2,
                                "material": "steel", "elements": 4}]},
        "bearings": [{"name": "generator guide bearing", "z": 0.5, "k": [[1e9, 0], [0, 1e9]]},
                     {"name": "turbine guide bearing", "z": 5.5, "k": [[1e9, 0], [0, 1e9]]}]})


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    units()
    porsi()
    porjus()

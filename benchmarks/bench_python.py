#!/usr/bin/env python3
"""Python's step(n) against C: the cost of driving the co-simulation from
Python in calls of n engine steps (n = 1, 100) beside the same steps taken
in one C call (bw_cosim_step with all of them). Side by side in one run,
CPU time of the process (a loaded machine inflates wall time),
alternating, the minimum of several repeats; prints a table and, with
--json FILE, writes benchmarks/run's records.

  bench_python.py [--json FILE] [--quick]"""
import argparse
import json
import os
import time

import burrow
from burrow import ffi, lib

SRC = os.environ.get("BW_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("--json")
p.add_argument("--quick", action="store_true")
a = p.parse_args()

STEPS = 2000 if a.quick else 8000        # engine steps per measurement (1 s or 4 s simulated)
REPEATS = 3 if a.quick else 11
scn = burrow.load_scenario(os.path.join(SRC, "scenarios", "s_curve.ini"),
                           {"cosim.snapshot_every": 0, "sim.duration_s": 1000})
sim = burrow.Cosim(scn)
err = ffi.new("char[]", 1024)


def c_steps():
    """the steps in one C call: the C loop's own cost per step"""
    t0 = time.process_time()
    st = lib.bw_cosim_step(sim._model, sim._data, STEPS, err, 1024)
    t = time.process_time() - t0
    assert st == lib.BW_OK, ffi.string(err)
    return t


def py_steps(n):
    t0 = time.process_time()
    for _ in range(STEPS // n):
        sim.step(n)
    return time.process_time() - t0


def py_state():
    t0 = time.process_time()
    for _ in range(STEPS):
        sim.state()
    return time.process_time() - t0


best = {"c": float("inf"), 1: float("inf"), 100: float("inf"), "state": float("inf")}
for _ in range(REPEATS):
    # each from the same start, so every variant steps the same stretch of the run
    for key in ("c", 1, 100):
        sim.reset()
        sim.step(1)                      # the t = 0 sample and the first refreshes
        best[key] = min(best[key], c_steps() if key == "c" else py_steps(key))
    best["state"] = min(best["state"], py_state())

c_us = 1e6 * best["c"] / STEPS
rows = [
    ("C", "bw_cosim_step, one call", c_us, "us/step", ""),
    ("python_step_1", "step(1) per engine step", 1e6 * best[1] / STEPS, "us/step", ""),
    ("python_step_1", "overhead over C", 100 * (best[1] / best["c"] - 1), "%", ""),
    ("python_step_100", "step(100) per engine step", 1e6 * best[100] / STEPS, "us/step", ""),
    ("python_step_100", "overhead over C", 100 * (best[100] / best["c"] - 1), "%", ""),
    ("python_state", "state() per call", 1e6 * best["state"] / STEPS, "us/call", ""),
]
note = f"s_curve, {STEPS} steps from t = dt, min of {REPEATS}"
records = []
for name, metric, value, unit, _ in rows:
    print(f"{name:<28} {metric:<34} {value:14.6g} {unit:<10} (n={REPEATS}) {note}")
    records.append({"name": f"bench_python/{name}", "metric": metric, "value": float(f"{value:.9g}"),
                    "unit": unit, "repeats": REPEATS, "note": note})
if a.json:
    with open(a.json, "w") as f:
        f.write("[\n" + ",\n".join("  " + json.dumps(r) for r in records) + "\n]\n")

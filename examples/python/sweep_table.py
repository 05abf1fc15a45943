#!/usr/bin/env python3
"""A sweep into a numpy table: the exact thrust model's mean velocity over
the square wave's frequency and the solenoid's F_max (fig. 6's map, coarser),
with numpy alone (a structured array, written as CSV).

  sweep_table.py [SCENARIO.ini] [--freq 1:20:20] [--fmax 0.5,1,2,3,5] [--out table.csv]
"""
import argparse
import os

import numpy as np

import burrow

here = os.path.dirname(os.path.abspath(__file__))
p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("scenario", nargs="?", default=os.path.join(here, "..", "..", "scenarios", "fig5_thrust.ini"))
p.add_argument("--freq", default="1:20:20", help="LO:HI:N frequencies, Hz")
p.add_argument("--fmax", default="0.5,1,2,3,5", help="solenoid forces F_max, N")
p.add_argument("--out", help="write the table as CSV")
a = p.parse_args()

lo, hi, n = a.freq.split(":")
freqs = np.linspace(float(lo), float(hi), int(n))
fmax = np.array([float(v) for v in a.fmax.split(",")])
# fig. 6 ran 200 cycles and left the first 50 out of the mean
base = burrow.load_scenario(a.scenario, {"sim.cycles": 200, "sim.skip_cycles": 50})

table = np.zeros(len(freqs) * len(fmax), dtype=[("freq_hz", "f8"), ("fmax_n", "f8"),
                                                 ("mean_velocity_mm_s", "f8"),
                                                 ("stick_stick", "f8"), ("diverged", "i4")])
for i, (v, f) in enumerate((v, f) for v in fmax for f in freqs):
    try:
        r = burrow.thrust(base.with_overrides({"actuator.freq_hz": f, "actuator.fmax_n": v}))
        s, div = r.summary, 0
    except burrow.DivergedError:
        s, div = {"mean_velocity_m_s": np.nan, "state_fraction": (np.nan,)}, 1
    table[i] = (f, v, 1e3 * s["mean_velocity_m_s"], s["state_fraction"][0], div)

print(f"stop side {base['robot.stop_side']}: mean velocity over f = {freqs[0]:g} .. {freqs[-1]:g} Hz")
for v in fmax:
    rows = table[(table["fmax_n"] == v) & (table["diverged"] == 0)]
    fwd, back = rows[np.argmax(rows["mean_velocity_mm_s"])], rows[np.argmin(rows["mean_velocity_mm_s"])]
    print(f"  F_max {v:4.1f} N: {fwd['mean_velocity_mm_s']:+.4g} mm/s at {fwd['freq_hz']:.3g} Hz, "
          f"{back['mean_velocity_mm_s']:+.4g} mm/s at {back['freq_hz']:.3g} Hz, "
          f"{np.sum(table['diverged'][table['fmax_n'] == v])} diverged")
if a.out:
    np.savetxt(a.out, table, delimiter=",", header=",".join(table.dtype.names), comments="",
               fmt=["%.9g", "%.9g", "%.9g", "%.9g", "%d"])
    print(f"table: {a.out}")

#!/usr/bin/env python3
"""A closed-loop roll controller: steer the robot back and forth across a
line instead of following the scenario's open-loop schedule.

Every control period the controller reads the nose's lateral offset from the
line y = 0 and its heading, and turns the bevel toward the line: roll 180 deg
(turn toward -y) while the nose is left of the line and heading away from it,
roll 0 (toward +y) when right of it. The result is a weave about the line
whose amplitude the turning radius sets.

  roll_controller.py [SCENARIO.ini] [--duration S] [--period S] [--out trajectory.csv]
"""
import argparse
import math
import os

import numpy as np

import burrow

here = os.path.dirname(os.path.abspath(__file__))
p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("scenario", nargs="?", default=os.path.join(here, "..", "..", "scenarios", "s_curve.ini"))
p.add_argument("--duration", type=float, default=40.0, help="simulated time, s")
p.add_argument("--period", type=float, default=0.5, help="control period, s")
p.add_argument("--band", type=float, default=0.005, help="dead band about the line, m")
p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
               help="more scenario overrides, as burrow --set")
p.add_argument("--out", help="write the trajectory here (trajectory.csv's format)")
a = p.parse_args()

overrides = {"sim.duration_s": a.duration, "steering.schedule": "0:0"}
for s in a.set:
    k, _, v = s.partition("=")
    overrides[k] = v
sim = burrow.Cosim(burrow.load_scenario(a.scenario, overrides))
length = sim.scenario["robot.length_m"]
steps = max(1, round(a.period / sim.scenario["sim.dt_s"]))

roll, flips = 0.0, 0
while not sim.done:
    sim.step(steps)
    st = sim.state()
    yaw = math.radians(st.rpy_deg[2])
    # the nose: length_m ahead of the shell origin along the axis
    nose_y = st.position[1] + length * math.sin(yaw) * math.cos(math.radians(st.rpy_deg[1]))
    want = roll
    if nose_y > a.band and math.sin(yaw) >= 0:
        want = 180.0
    elif nose_y < -a.band and math.sin(yaw) <= 0:
        want = 0.0
    if want != roll:
        roll = want
        flips += 1
        sim.set_roll_deg(roll)

traj = sim.trajectory(summary=True)
y = traj["y_m"]
print(f"{sim.status} at t = {traj['t_s'][-1]:.3g} s: {flips} roll flips, "
      f"x {traj['x_m'][-1] - traj['x_m'][0]:.4g} m, |y| <= {np.max(np.abs(y)):.4g} m, "
      f"net displacement {traj.summary['net_displacement_m']:.4g} m")
if a.out:
    burrow.write_trajectory(traj, a.out)
    print(f"trajectory: {a.out}")

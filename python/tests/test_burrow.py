"""The burrow package against the command line and against physics.

Run by ctest (test `python`) with PYTHONPATH at the build tree's package;
BW_SOURCE_DIR and BW_BINARY_DIR locate the scenarios and the burrow command."""
import hashlib
import json
import math
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import burrow

SRC = os.environ.get("BW_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("BW_BINARY_DIR", os.path.join(SRC, "build"))
BURROW = os.path.join(BIN, "cosim", "burrow")
S_CURVE = os.path.join(SRC, "scenarios", "s_curve.ini")
# the 3D runs' quick settings (the golden s_curve run uses none of them)
QUICK = {"cosim.mesh_edge_m": 0.008, "cosim.snapshot_every": 0, "output.plots": False}


def cli(*args, cwd):
    r = subprocess.run([BURROW, *args], cwd=cwd, capture_output=True, text=True)
    assert r.returncode == 0, f"burrow {' '.join(args)}: {r.stderr}"
    return r


def golden_s_curve():
    with open(os.path.join(SRC, "tests", "golden", "s_curve.sha256")) as f:
        return [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")][0]


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


# ---- the version, scenarios, errors ----

def test_one_version():
    with open(os.path.join(BIN, "core", "include", "version.h")) as f:
        want = [ln.split('"')[1] for ln in f if ln.startswith("#define BW_VERSION ")][0]
    assert burrow.version() == want
    assert burrow.__version__ == want
    out = subprocess.run([BURROW, "--version"], capture_output=True, text=True).stdout
    assert out.splitlines()[0] == f"burrow {want}"


def test_overrides_are_set_assignments():
    scn = burrow.load_scenario(S_CURVE, {"sim.duration_s": 3, "medium.law": "paper",
                                         "robot.start_rpy_deg": (0, 5, 0),
                                         "output.plots": False})
    assert scn.name == "s_curve"
    assert scn["sim.duration_s"] == 3
    assert scn["medium.law"] == "paper"
    assert scn["robot.start_rpy_deg"] == (0.0, 5.0, 0.0)
    assert scn["output.plots"] is False
    assert scn["actuator.freq_hz"] == 5          # from the file
    assert scn.with_overrides({"sim.duration_s": 4})["sim.duration_s"] == 4
    # the defaults alone
    assert burrow.load_scenario()["medium.law"] == "paper"


def test_errors_carry_burrows_messages():
    with pytest.raises(burrow.InputError) as e:
        burrow.load_scenario(S_CURVE, {"robot.radius_m": -0.01})
    assert "robot.radius_m" in str(e.value) and "-0.01" in str(e.value)
    assert e.value.status == "BW_EINPUT"
    with pytest.raises(burrow.InputError) as e:
        burrow.load_scenario(S_CURVE, {"robot.radious_m": 0.01})
    assert "robot.radius_m" in str(e.value)                     # the suggestion
    with pytest.raises(burrow.InputError) as e:
        burrow.load_scenario(os.path.join(SRC, "scenarios", "no_such.ini"))
    assert "no_such.ini" in str(e.value)
    # a bad line in a file names file:line
    bad = os.path.join(BIN, "python-bad.ini")
    with open(bad, "w") as f:
        f.write("[sim]\nduration_s = 1\n[robot]\nradius_m = -2\n")
    with pytest.raises(burrow.InputError) as e:
        burrow.load_scenario(bad)
    assert "python-bad.ini:4" in str(e.value) and "robot.radius_m" in str(e.value)
    with pytest.raises(burrow.InputError):
        burrow.load_scenario(S_CURVE).text("sim.nothing")


# ---- the co-simulation from Python ----

@pytest.fixture(scope="module")
def s_curve_run():
    """s_curve run to its end in one call (its schedule: 0 deg, 180 deg from t = 10 s)"""
    return burrow.Cosim(burrow.load_scenario(S_CURVE)).run()


def test_stepping_to_the_end_is_the_run_byte_for_byte(tmp_path, s_curve_run):
    """Python steps s_curve in chunks of 100: the trajectory written from the
    arrays is the golden trajectory.csv of `burrow run`, and the summary's
    numbers are summary.json's"""
    sim = burrow.Cosim(burrow.load_scenario(S_CURVE))
    n = 0
    while not sim.done:
        sim.step(100)
        n += 1
    assert sim.status == "completed"
    traj = sim.trajectory(summary=True)
    for k in burrow.TRAJECTORY_COLUMNS:
        assert np.array_equal(traj[k], s_curve_run[k]), k
    burrow.write_trajectory(traj, tmp_path / "trajectory.csv")
    assert sha256(tmp_path / "trajectory.csv") == golden_s_curve()
    cli("run", S_CURVE, "--set", "cosim.snapshot_every=0", "--set", "output.plots=false",
        "--out", str(tmp_path / "cli"), "--quiet", cwd=tmp_path)
    assert (tmp_path / "cli" / "trajectory.csv").read_bytes() == (tmp_path / "trajectory.csv").read_bytes()
    with open(tmp_path / "cli" / "summary.json") as f:
        js = json.load(f)
    s = traj.summary
    for key in ("net_displacement_m", "path_length_m", "chord_m", "depth_change_m",
                "disturbed_volume_m3"):
        assert s[key] == js[key], key
    assert s["steps"] == js["steps"]
    assert list(s["final_position_m"]) == js["final_position_m"]
    assert len(s["segments"]) == len(js["segments"]) == 2
    for a, b in zip(s["segments"], js["segments"]):
        assert a["radius_m"] == b["radius_m"]


def test_roll_flip_from_python_is_the_schedule(s_curve_run):
    """the s_curve schedule (0 deg, 180 deg from t = 10 s) replaced by a
    roll set from Python: the same trajectory to the last digit"""
    scn = burrow.load_scenario(S_CURVE, {"steering.schedule": "0:0"})
    sim = burrow.Cosim(scn)
    while sim.time < 9.5:
        sim.step(500)
    st = sim.state()
    assert st.roll_target_deg == 0.0
    sim.set_roll_deg(180, at_s=10.0)
    traj = sim.run()
    for k in burrow.TRAJECTORY_COLUMNS:
        assert np.array_equal(traj[k], s_curve_run[k]), k
    assert traj.summary["segments"] == s_curve_run.summary["segments"]
    assert traj["psi_deg"][-1] == pytest.approx(180, abs=1e-6)


def test_state_is_trajectory_csvs():
    """between steps the state's position and quaternion are the shell's as
    trajectory.csv reports them (the rear face centre, the body's orientation)"""
    sim = burrow.Cosim(burrow.load_scenario(S_CURVE, dict(QUICK, **{"sim.duration_s": 2})))
    steps = round(1 / float(sim.scenario["sim.sample_hz"]) / float(sim.scenario["sim.dt_s"]))
    sim.step(30 * steps)                  # the step ending on the 30th sample time
    st = sim.state()
    traj = sim.trajectory()
    i = len(traj["t_s"]) - 1
    assert st.time == traj["t_s"][i]
    assert list(st.position) == [traj["x_m"][i], traj["y_m"][i], traj["z_m"][i]]
    assert list(st.quaternion) == [traj[k][i] for k in ("qw", "qx", "qy", "qz")]
    assert st.roll_deg == traj["psi_deg"][i]
    assert list(st.rpy_deg) == [traj[k][i] for k in ("roll_deg", "pitch_deg", "yaw_deg")]
    assert abs(np.linalg.norm(st.quaternion) - 1) < 1e-12
    # run() equals stepping one at a time
    rest = sim.run()
    again = burrow.Cosim(sim.scenario)
    while not again.done:
        again.step()
    for k in burrow.TRAJECTORY_COLUMNS:
        assert np.array_equal(rest[k], again.trajectory()[k]), k
    # reset: back to the start, the same run again
    again.reset()
    assert again.time == 0 and not again.done
    third = again.run()
    assert np.array_equal(third["x_m"], rest["x_m"])


def test_actuator_off_stops_the_drive():
    """with the solenoid off from the start nothing drives the robot: it
    stays where it is"""
    sim = burrow.Cosim(burrow.load_scenario(S_CURVE, dict(QUICK, **{"sim.duration_s": 1})))
    sim.set_actuator(on=False)
    traj = sim.run()
    assert np.all(traj["f_solenoid_n"] == 0)
    assert np.max(np.abs(traj["x_m"] - traj["x_m"][0])) < 1e-6


def test_ctrl_c_stops_a_run():
    """SIGINT during run(): the C loop stops at its flag, KeyboardInterrupt
    is raised, the samples so far stay readable"""
    sim = burrow.Cosim(burrow.load_scenario(S_CURVE, dict(QUICK, **{"sim.duration_s": 3600})))
    sim.step(10)
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run()
    finally:
        timer.cancel()
    assert sim.done and sim.status == "failed"
    t = sim.trajectory()["t_s"]
    assert 0 < t[-1] < 3600
    # Python's own handler is back
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# ---- reduced models and the medium ----

def test_thrust_is_burrow_thrust(tmp_path):
    fig5 = os.path.join(SRC, "scenarios", "fig5_thrust.ini")
    r = burrow.thrust(burrow.load_scenario(fig5))
    cli("thrust", fig5, "--set", "output.plots=false", "--out", str(tmp_path), "--quiet", cwd=tmp_path)
    with open(tmp_path / "summary.json") as f:
        js = json.load(f)
    # cJSON writes 15 digits when they read back within an epsilon of the
    # double (its compare_double), so the file may be an ulp off
    for k in ("mean_velocity_m_s", "net_displacement_m"):
        assert r.summary[k] == pytest.approx(js[k], rel=1e-15, abs=0), k
    # the samples: t on the grid, the state codes 0..3, s1 - s2 starts at 0
    assert r["t_s"][0] == 0 and np.all(np.diff(r["t_s"]) > 0)
    assert set(np.unique(r["state"])) <= {0, 1, 2, 3}
    assert r["s1_m"][0] == 0 and r["s2_m"][0] == 0


def test_needle_is_a_circle():
    """the plain needle at a held roll 0 draws a circle of radius 1/kappa in
    the bevel plane (Webster et al.): x = R sin(s/R), y = R (1 - cos(s/R))"""
    scn = burrow.load_scenario(S_CURVE, {"steering.schedule": "0:0"})
    t = np.linspace(0, 20, 201)
    r = burrow.needle(scn, t, speed_m_s=0.01)
    kappa = math.tan(math.radians(scn["steering.phi0_deg"])) / scn["robot.constraint_length_m"]
    R, s = 1 / kappa, 0.01 * t
    x0, y0 = r["x_m"][0], r["y_m"][0]
    assert np.allclose(r["x_m"] - x0, R * np.sin(s / R), atol=1e-12, rtol=0)
    assert np.allclose(r["y_m"] - y0, R * (1 - np.cos(s / R)), atol=1e-12, rtol=0)
    assert np.all(r["z_m"] == r["z_m"][0])


def test_reduced_is_burrow_run_reduced(tmp_path):
    scn = burrow.load_scenario(S_CURVE, {"sim.model": "reduced"})
    r = burrow.reduced(scn)
    burrow.write_trajectory(r, tmp_path / "py.csv")
    cli("run", S_CURVE, "--model", "reduced", "--set", "output.plots=false", "--out",
        str(tmp_path / "cli"), "--quiet", cwd=tmp_path)
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli" / "trajectory.csv").read_bytes()
    assert r.summary["model"] == "reduced"


def test_turn_table_turns_toward_the_sharp_side():
    """at roll 0 the bevel's sharp side is +y and the nose turns toward it
    (turn about +z > 0); at 180 deg the other way (docs/robot.md)"""
    tab = burrow.turn_table(burrow.load_scenario(S_CURVE, dict(QUICK, **{"reduced.table_step_deg": 90})))
    assert list(tab["psi_deg"]) == pytest.approx([0, 90, 180, 270])
    assert tab["turn_z_per_m"][0] > 0 > tab["turn_z_per_m"][2]
    assert np.all(tab["speed"] > 0)


CUBE_OBJ = """v -0.02 -0.02 -0.02
v 0.02 -0.02 -0.02
v 0.02 0.02 -0.02
v -0.02 0.02 -0.02
v -0.02 -0.02 0.02
v 0.02 -0.02 0.02
v 0.02 0.02 0.02
v -0.02 0.02 0.02
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
"""


def test_force_buoyancy_of_a_closed_body(tmp_path):
    """the paper law at rest on a closed body, fully buried and tilted: the
    pressure resultant is exactly gamma rho g V upward, no horizontal part
    (the divergence theorem, exact for a linear stress over flat facets)"""
    cube = tmp_path / "cube.obj"
    cube.write_text(CUBE_OBJ)
    scn = burrow.load_scenario(None, {"medium.law": "paper", "robot.mesh_scale": 1})
    f = burrow.force((0.01, -0.02, -0.1), rpy_deg=(10, 5, 30), mesh=cube, scenario=scn, facets=True)
    g, rho, gam = scn["medium.gravity_m_s2"], scn["medium.density_kg_m3"], scn["medium.gamma"]
    h = float(np.float32(0.02))        # mesh files are read in single precision
    V = (2 * h) ** 3
    assert f["buried_volume_m3"] == pytest.approx(V, rel=1e-12)
    assert f["force_n"][2] == pytest.approx(gam * rho * g * V, rel=1e-12)
    assert np.all(np.abs(f["force_n"][:2]) < 1e-12 * f["force_n"][2])
    assert f["facets"] == 12 and f["facet_force_n"].shape == (12, 3)
    assert np.allclose(f["facet_force_n"].sum(axis=0), f["force_n"], rtol=1e-12, atol=1e-15)
    # the facet centroids are the cube's face centres' thirds, all below the surface
    assert np.all(f["facet_centroid_m"][:, 2] < 0)


def test_force_is_burrow_force(tmp_path):
    """the robot's mesh in the rft medium, moving: the numbers `burrow force` prints"""
    scn = burrow.load_scenario(None, {"medium.law": "rft"})
    f = burrow.force((0.0, 0.0, -0.1), rpy_deg=(10, 5, 30), velocity=(0.01, 0.002, -0.001),
                     omega=(0, 0, 0.05), scenario=scn)
    r = cli("force", "--set", "medium.law=rft", "--position", "0,0,-0.1", "--rpy-deg", "10,5,30",
            "--velocity", "0.01,0.002,-0.001", "--omega", "0,0,0.05", cwd=tmp_path)
    js = json.loads(r.stdout)
    for k in ("force_n", "moment_nm", "pressure_force_n"):
        assert list(f[k]) == js[k], k
    for k in ("buried_area_m2", "axial_fwd_n", "axial_back_n"):
        assert f[k] == js[k], k
    assert f["facets"] == js["facets"]
    with pytest.raises(burrow.InputError):
        burrow.force((0, 0), scenario=scn)
    with pytest.raises(burrow.InputError):
        burrow.force((0, 0, -0.1), mesh=os.path.join(SRC, "no_such.stl"), scenario=scn)


# ---- the examples ----

def run_example(name, *args, cwd):
    import sys
    r = subprocess.run([sys.executable, os.path.join(SRC, "examples", "python", name), *args],
                       cwd=cwd, capture_output=True, text=True)
    assert r.returncode == 0, f"{name}: {r.stderr}"
    return r.stdout


def test_example_roll_controller(tmp_path):
    """the closed-loop controller keeps the nose near the line y = 0"""
    out = run_example("roll_controller.py", S_CURVE, "--duration", "20", "--set",
                      "cosim.mesh_edge_m=0.008", "--out", str(tmp_path / "t.csv"), cwd=tmp_path)
    assert "completed" in out
    t = np.genfromtxt(tmp_path / "t.csv", delimiter=",", names=True)
    assert abs(t["y_m"]).max() < 0.02 and t["x_m"][-1] - t["x_m"][0] > 0.1


def test_example_sweep_table(tmp_path):
    out = run_example("sweep_table.py", "--freq", "5:15:3", "--fmax", "2,3", "--out",
                      str(tmp_path / "tab.csv"), cwd=tmp_path)
    tab = np.genfromtxt(tmp_path / "tab.csv", delimiter=",", names=True)
    assert len(tab) == 6 and "F_max" in out
    # one point against the thrust model called directly
    base = burrow.load_scenario(os.path.join(SRC, "scenarios", "fig5_thrust.ini"),
                                {"sim.cycles": 200, "sim.skip_cycles": 50,
                                 "actuator.freq_hz": 10.0, "actuator.fmax_n": 3.0})
    v = 1e3 * burrow.thrust(base).summary["mean_velocity_m_s"]
    row = tab[(tab["freq_hz"] == 10) & (tab["fmax_n"] == 3)]
    assert row["mean_velocity_mm_s"][0] == pytest.approx(v, rel=1e-8)

"""burrow from Python: the steerable burrowing robot's co-simulation and
reduced models, through the same library the `burrow` command runs
(libburrow.so, bound with cffi).

    import burrow
    sim = burrow.Cosim(burrow.load_scenario("scenarios/s_curve.ini", {"sim.duration_s": 20}))
    while not sim.done:
        sim.step(100)
        st = sim.state()            # .position, .quaternion, .roll_deg, ...
        if st.position[1] > 0.05:
            sim.set_roll_deg(180)
    traj = sim.trajectory()         # trajectory.csv's columns as numpy arrays

Arrays returned are copies: the library's trajectory grows (and moves in
memory) while a run steps and is freed with it, so a view would dangle.
Errors raise BurrowError subclasses carrying burrow's message (InputError,
a ValueError, for bad scenarios and arguments: "file:line: section.key =
value: reason"). Ctrl-C during a call stops the C loop at its next check and
raises KeyboardInterrupt; what the run produced so far stays readable.
The manual: docs/python.md."""
import math
import os
import signal
import threading

import numpy as np

from ._burrow import ffi, lib
from ._version import __version__

__all__ = [
    "BurrowError", "InputError", "FileError", "MeshError", "DivergedError", "SolverError",
    "Scenario", "State", "Result", "Cosim", "load_scenario", "version", "reduced", "thrust",
    "needle", "turn_table", "force", "write_trajectory", "TRAJECTORY_COLUMNS",
]

_ERRLEN = 4096

# the columns of trajectory.csv, in its order
TRAJECTORY_COLUMNS = (
    "t_s", "x_m", "y_m", "z_m", "qw", "qx", "qy", "qz", "roll_deg", "pitch_deg", "yaw_deg",
    "s_rel_m", "v_axial_m_s", "state", "f_solenoid_n", "psi_deg",
)

_DEG = math.pi / 180.0  # the library's BW_DEG, the same double


def version():
    """the library's version ("MAJOR.MINOR.PATCH"), the same as __version__
    and `burrow --version`"""
    return ffi.string(lib.bw_version()).decode()


# ---- errors ----

class BurrowError(RuntimeError):
    """a burrow status other than ok: .status is its name ("BW_EINPUT"),
    .message burrow's message"""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status
        self.message = message


class InputError(BurrowError, ValueError):
    """bad input: a scenario key, an override, an argument (BW_EINPUT)"""


class FileError(BurrowError, OSError):
    """a file could not be read or written (BW_EIO)"""


class MeshError(BurrowError, ValueError):
    """an invalid mesh (BW_EMESH)"""


class DivergedError(BurrowError):
    """the simulation diverged (BW_EDIVERGED); what it produced before stays readable"""


class SolverError(BurrowError):
    """a numerical solver failed (BW_ESOLVER)"""


_ERRORS = {
    lib.BW_EINPUT: InputError,
    lib.BW_EIO: FileError,
    lib.BW_EMESH: MeshError,
    lib.BW_EDIVERGED: DivergedError,
    lib.BW_ESOLVER: SolverError,
    lib.BW_ENOMEM: BurrowError,
}


def _errbuf():
    return ffi.new("char[]", _ERRLEN)


def _raise(st, err):
    msg = ffi.string(err).decode(errors="replace") if err is not None else ""
    if not msg:
        msg = ffi.string(lib.bw_status_text(st)).decode()
    if st == lib.BW_EINTERRUPTED:
        raise KeyboardInterrupt(msg)
    name = ffi.string(lib.bw_status_name(st)).decode()
    raise _ERRORS.get(st, BurrowError)(name, msg)


def _check(st, err):
    if st != lib.BW_OK:
        _raise(st, err)


class _Interruptible:
    """Ctrl-C around one C call: SIGINT sets flag (which the C loop checks)
    instead of raising inside Python, and KeyboardInterrupt is raised once
    the call has returned. Only from the main thread, and only while
    Python's default SIGINT handler is in place (a program's own handler is
    left alone)."""

    def __init__(self, flag):
        self.flag = flag
        self.caught = False

    def __enter__(self):
        self.flag[0] = 0
        if (threading.current_thread() is threading.main_thread()
                and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
            self.caught = lib.bw_sigint_catch(self.flag, ffi.NULL, 0) == lib.BW_OK
        return self

    def __exit__(self, kind, value, tb):
        if self.caught:
            lib.bw_sigint_release()
        if kind is None and self.flag[0]:
            raise KeyboardInterrupt("interrupted")
        return False


# ---- scenarios ----

def _format_value(v):
    """a Python value as `--set` text"""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (list, tuple, np.ndarray)):
        return ", ".join(_format_value(x) for x in v)
    return str(v)


def _parse_value(text):
    """a key's text as a Python value: bool, int, float, a 3-tuple, or str"""
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        pass
    parts = text.split(",")
    if len(parts) == 3:
        try:
            return tuple(float(p) for p in parts)
        except ValueError:
            pass
    return text


class Scenario:
    """a scenario file with overrides, resolved and validated (load_scenario)"""

    def __init__(self, path=None, overrides=None):
        self.path = None if path is None else os.fspath(path)
        self.overrides = dict(overrides or {})
        sets = [f"{k}={_format_value(v)}".encode() for k, v in self.overrides.items()]
        keep = [ffi.new("char[]", s) for s in sets]
        arr = ffi.new("const char *[]", keep) if keep else ffi.NULL
        out = ffi.new("bw_case **")
        err = _errbuf()
        cpath = ffi.NULL if self.path is None else self.path.encode()
        _check(lib.bw_case_open(cpath, len(keep), arr, out, err, _ERRLEN), err)
        self._case = ffi.gc(out[0], lib.bw_case_free)

    @property
    def name(self):
        """scenario.name, else the file's base name (out/<name>/ on the command line)"""
        return ffi.string(lib.bw_case_name(self._case)).decode()

    @property
    def is_cosim(self):
        """True when sim.model = cosim"""
        return bool(lib.bw_case_is_cosim(self._case))

    def text(self, key):
        """key "section.key"'s value as a scenario file writes it"""
        buf = ffi.new("char[]", 2048)
        err = _errbuf()
        _check(lib.bw_case_get(self._case, key.encode(), buf, 2048, err, _ERRLEN), err)
        return ffi.string(buf).decode()

    def __getitem__(self, key):
        """key's value: bool, int, float, a 3-tuple (vectors) or str"""
        return _parse_value(self.text(key))

    def with_overrides(self, overrides):
        """the same file with more overrides (applied after this one's)"""
        merged = dict(self.overrides)
        merged.update(overrides)
        return Scenario(self.path, merged)

    def __repr__(self):
        return f"burrow.Scenario({self.path!r}, {self.overrides!r})"


def load_scenario(path=None, overrides=None):
    """Load a scenario file (None: every key at its default) and apply
    overrides, a dict of "section.key" to values (numbers, booleans, strings,
    3-sequences for vectors), in order, exactly as `burrow --set` applies
    them. Bad input raises InputError with burrow's message."""
    return Scenario(path, overrides)


def _scenario(s):
    if isinstance(s, Scenario):
        return s
    if s is None or isinstance(s, (str, os.PathLike)):
        return Scenario(s)
    raise TypeError(f"expected a burrow.Scenario or a path, not {type(s).__name__}")


# ---- results ----

class Result(dict):
    """columns (numpy arrays) keyed by name, and .summary (a dict)"""

    def __init__(self, columns, summary=None):
        super().__init__(columns)
        self.summary = summary or {}


def _array(ptr, n, count=1, dtype=np.float64):
    if n == 0 or ptr == ffi.NULL:
        return np.zeros((0, count) if count > 1 else 0, dtype=dtype)
    a = np.frombuffer(ffi.buffer(ptr, n * count * np.dtype(dtype).itemsize), dtype=dtype).copy()
    return a.reshape(n, count) if count > 1 else a


def _traj_columns(t):
    """a bw_traj as trajectory.csv's columns (copies), computed as the
    command line writes them"""
    n = t.n
    pos = _array(t.pos, n, 3)
    q = _array(t.quat, n, 4)
    rpy = _array(t.rpy, n, 3)
    cols = {"t_s": _array(t.t, n)}
    for k, name in enumerate(("x_m", "y_m", "z_m")):
        cols[name] = pos[:, k].copy() if n else np.zeros(0)
    for k, name in enumerate(("qw", "qx", "qy", "qz")):
        cols[name] = q[:, k].copy() if n else np.zeros(0)
    for k, name in enumerate(("roll_deg", "pitch_deg", "yaw_deg")):
        cols[name] = rpy[:, k] / _DEG if n else np.zeros(0)
    cols["s_rel_m"] = _array(t.s_rel, n)
    cols["v_axial_m_s"] = _array(t.v_axial, n)
    cols["state"] = _array(t.state, n, dtype=np.intc).astype(np.int64)
    cols["f_solenoid_n"] = _array(t.f_solenoid, n)
    cols["psi_deg"] = _array(t.psi, n) / _DEG
    return {k: cols[k] for k in TRAJECTORY_COLUMNS}


def _cstr(p):
    return None if p == ffi.NULL else ffi.string(p).decode()


def _summary(s):
    """a bw_run_summary as a dict (the fields summary.json holds)"""
    d = {
        "model": _cstr(s.model),
        "duration_s": s.duration_s,
        "net_displacement_m": s.net_displacement_m,
        "mean_axial_speed_m_s": s.mean_axial_speed_m_s,
        "path_length_m": s.path_length_m,
        "chord_m": s.chord_m,
        "final_position_m": tuple(s.final_position_m),
        "final_rpy_deg": tuple(s.final_rpy_deg),
        "depth_change_m": s.depth_change_m,
        "disturbed_volume_m3": s.disturbed_volume_m3,
        "wall_time_s": s.wall_time_s,
        "realtime_factor": s.realtime_factor,
        "steps": s.steps,
        "diverged": bool(s.diverged),
        "stopped": bool(s.stopped),
        "interrupted": bool(s.interrupted),
        "segments": [
            {"t0_s": g.t0_s, "t1_s": g.t1_s, "psi_deg": g.psi_deg, "radius_m": g.radius_m,
             "phi0_deg": g.phi0_deg, "rms_m": g.rms_m, "npoints": g.npoints}
            for g in (s.seg[i] for i in range(s.nseg))
        ],
        "thrust_mean_velocity_m_s": s.thrust_mean_velocity_m_s,
        "drag_source": _cstr(s.drag_source),
        "drag_fwd_n": s.drag_fwd_n,
        "drag_back_n": s.drag_back_n,
        "weight_mode": _cstr(s.weight_mode),
        "axial_mode": _cstr(s.axial_mode),
    }
    d["warnings"] = {
        _cstr(lib.bw_warning_name(w)): {"count": s.warning[w].count,
                                          "first_t_s": s.warning[w].first_t_s,
                                          "first": ffi.string(s.warning[w].first).decode(errors="replace")}
        for w in range(lib.BW_WARN_COUNT) if s.warning[w].count > 0
    }
    if s.diverged:
        d["diverged_msg"] = ffi.string(s.diverged_msg).decode(errors="replace")
    if s.stopped:
        d["stop_msg"] = ffi.string(s.stop_msg).decode(errors="replace")
    return d


def write_trajectory(columns, path):
    """write columns (a Result or dict with TRAJECTORY_COLUMNS) as
    trajectory.csv, byte for byte as `burrow run` writes it (%.9g), under a
    temporary name renamed when complete"""
    path = os.fspath(path)
    cols = [np.asarray(columns[k]) for k in TRAJECTORY_COLUMNS]
    n = len(cols[0])
    fmt = ",".join("%d" if k == "state" else "%.9g" for k in TRAJECTORY_COLUMNS)
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="ascii", newline="\n") as f:
        f.write(",".join(TRAJECTORY_COLUMNS) + "\n")
        for i in range(n):
            f.write(fmt % tuple(int(c[i]) if k == "state" else float(c[i])
                                for k, c in zip(TRAJECTORY_COLUMNS, cols)) + "\n")
    os.replace(tmp, path)


# ---- the 3D co-simulation ----

_STICK = {0: "stick_stick", 1: "slip_stick", 2: "stick_slip", 3: "slip_slip"}
_DONE = {0: "running", 1: "completed", 2: "stopped", 3: "failed"}


def _vec(field):
    """a copy of a cffi array field as a numpy array"""
    return np.frombuffer(ffi.buffer(field), dtype=np.float64).copy()


class State:
    """the co-simulation's state between steps (Cosim.state()): a copy of the
    library's, its arrays made on access (numpy copies).

    position      the shell origin (the rear face centre), world, m      (3,)
    quaternion    the shell's orientation (w, x, y, z), as trajectory.csv (4,)
    roll_deg      the tip's roll angle psi, deg (not wrapped)
    roll_target_deg  the roll the tip motor is driven to, deg
    rpy_deg       the shell's roll, pitch (> 0 nose down), yaw, deg (trajectory.csv's)
    velocity, angular_velocity   the shell's twist (of its origin), world, m/s and rad/s
    inner_position, tip_position, tip_quaternion   the other bodies' frames
    time (s), step (engine steps taken), status ("running", "completed", "stopped", "failed")
    s_rel_m       the inner mass relative to the shell along the axis, m
    v_axial_m_s, solenoid_n, solenoid_on, stick_state ("stick_stick", ...)
    slid_m, net_m the distance slid forward, the integral of the axial velocity, m
    medium_force_n, medium_moment_nm   (2, 3): the medium's last wrench on shell and tip,
                  world, moments about ref_m (the reference point on the axis)"""

    __slots__ = ("_s",)

    def __init__(self, s):
        self._s = s

    time = property(lambda self: self._s.t_s)
    step = property(lambda self: self._s.step)
    status = property(lambda self: _DONE.get(int(self._s.run), "failed"))
    position = property(lambda self: _vec(self._s.pose[0].pos_m))
    quaternion = property(lambda self: _vec(self._s.quat[0]))
    rpy_deg = property(lambda self: _vec(self._s.rpy_rad) / _DEG)
    roll_deg = property(lambda self: self._s.tip_roll_rad / _DEG)
    roll_target_deg = property(lambda self: self._s.tip_roll_target_rad / _DEG)
    velocity = property(lambda self: _vec(self._s.twist[0].v_m_s))
    angular_velocity = property(lambda self: _vec(self._s.twist[0].w_rad_s))
    inner_position = property(lambda self: _vec(self._s.pose[1].pos_m))
    tip_position = property(lambda self: _vec(self._s.pose[2].pos_m))
    tip_quaternion = property(lambda self: _vec(self._s.quat[2]))
    s_rel_m = property(lambda self: self._s.rel_m)
    v_axial_m_s = property(lambda self: self._s.v_axial_m_s)
    solenoid_n = property(lambda self: self._s.solenoid_n)
    solenoid_on = property(lambda self: bool(self._s.solenoid_on))
    stick_state = property(lambda self: _STICK.get(int(self._s.stick), str(self._s.stick)))
    slid_m = property(lambda self: self._s.slid_m)
    net_m = property(lambda self: self._s.net_m)
    medium_force_n = property(lambda self: _vec(self._s.medium_force_n).reshape(2, 3))
    medium_moment_nm = property(lambda self: _vec(self._s.medium_moment_nm).reshape(2, 3))
    ref_m = property(lambda self: _vec(self._s.ref_m))

    def __repr__(self):
        p = ", ".join(f"{v:.6g}" for v in self.position)
        return f"<burrow.State t={self.time:.6g} s position=({p}) m roll={self.roll_deg:.6g} deg>"


# calls of fewer engine steps than this are short (milliseconds): Ctrl-C
# during one is raised by Python as it returns, so they skip the SIGINT catch
_CATCH_STEPS = 256


class Cosim:
    """One 3D co-simulation of a scenario: a model built once and the run's
    data, stepped from Python. Control set between steps (set_roll_deg,
    set_spin_deg_s, set_actuator) overrides the scenario's schedule from then
    on. Samples are recorded at sim.sample_hz as `burrow run` records them."""

    def __init__(self, scenario):
        self.scenario = _scenario(scenario)
        err = _errbuf()
        mp = ffi.new("bw_cosim_model **")
        _check(lib.bw_case_cosim_model(self.scenario._case, mp, err, _ERRLEN), err)
        self._model = mp[0]
        dp = ffi.new("bw_cosim_data **")
        st = lib.bw_cosim_data_create(self._model, dp, err, _ERRLEN)
        if st != lib.BW_OK:
            lib.bw_cosim_model_free(self._model)
            self._model = None
            _raise(st, err)
        self._data = dp[0]
        self._err = _errbuf()
        self._flag = ffi.new("sig_atomic_t *")
        self._hooks = ffi.new("bw_cosim_hooks *")
        self._hooks.stop = self._flag
        lib.bw_cosim_set_hooks(self._data, self._hooks)

    def close(self):
        """free the run and the model (also done when the object goes)"""
        if getattr(self, "_data", None) is not None:
            lib.bw_cosim_data_free(self._data)
            self._data = None
        if getattr(self, "_model", None) is not None:
            lib.bw_cosim_model_free(self._model)
            self._model = None

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _live(self):
        if self._data is None:
            raise InputError("BW_EINPUT", "the co-simulation was closed")

    def step(self, n=1):
        """up to n engine steps of sim.dt_s (fewer when the run ends: the
        duration reached, the robot out of the sand, a failure). A divergence
        raises DivergedError. Ctrl-C stops a call of many steps at the next
        step and raises KeyboardInterrupt (the run has then ended); a short
        call (fewer than 256 steps) finishes and KeyboardInterrupt is raised
        as it returns. The samples so far stay readable either way."""
        self._live()
        n = int(n)
        if n < 1:
            raise InputError("BW_EINPUT", f"step: n = {n}: must be >= 1")
        if n < _CATCH_STEPS:
            st = lib.bw_cosim_step(self._model, self._data, n, self._err, _ERRLEN)
        else:
            with _Interruptible(self._flag):
                st = lib.bw_cosim_step(self._model, self._data, n, self._err, _ERRLEN)
        if st != lib.BW_OK:
            _raise(st, self._err)

    def run(self):
        """step to the end; the trajectory (Result, .summary set)"""
        self._live()
        while lib.bw_cosim_done(self._data) == lib.BW_COSIM_RUNNING:
            self.step(1 << 30)
        return self.trajectory(summary=True)

    @property
    def done(self):
        """True once the run has ended (completed, stopped or failed)"""
        self._live()
        return lib.bw_cosim_done(self._data) != lib.BW_COSIM_RUNNING

    @property
    def status(self):
        """"running", "completed" (the duration reached), "stopped" (the robot
        left the sand) or "failed" (diverged, interrupted)"""
        self._live()
        return _DONE.get(int(lib.bw_cosim_done(self._data)), "failed")

    def _read_state(self):
        s = ffi.new("bw_cosim_state *")
        st = lib.bw_cosim_get_state(self._model, self._data, s, self._err, _ERRLEN)
        if st != lib.BW_OK:
            _raise(st, self._err)
        return s

    def state(self):
        """the state now (State)"""
        self._live()
        return State(self._read_state())

    @property
    def time(self):
        """simulated time, s"""
        self._live()
        return self._read_state().t_s

    def set_roll_deg(self, deg, at_s=None):
        """hold the tip's roll target at deg (absolute, not wrapped) from the
        next step on, or from time at_s (s) when given: the motor feeds the
        target's rate forward over each step from the target at its end, so a
        roll set with at_s = t acts exactly as a schedule point at t"""
        self._live()
        err = _errbuf()
        at = math.nan if at_s is None else float(at_s)
        _check(lib.bw_cosim_set_roll(self._model, self._data, float(deg) * _DEG, at, err,
                                     _ERRLEN), err)

    def set_spin_deg_s(self, rate):
        """spin the tip's roll target at rate deg/s from now on, from the current target"""
        self._live()
        err = _errbuf()
        _check(lib.bw_cosim_set_spin(self._model, self._data, float(rate) * _DEG, err, _ERRLEN),
               err)

    def set_actuator(self, on=True, volts=None):
        """switch the solenoid on or off (off: no force); volts (None: keep
        the supply) sets its supply voltage, F_max through the scenario's
        volts -> force map"""
        self._live()
        err = _errbuf()
        v = 0.0 if volts is None else float(volts)
        if volts is not None and not v > 0:
            raise InputError("BW_EINPUT", f"set_actuator: volts = {volts!r}: must be > 0")
        _check(lib.bw_cosim_set_actuator(self._model, self._data, 1 if on else 0, v, err,
                                         _ERRLEN), err)

    def reset(self):
        """back to the start: t = 0, the scenario's controls, no samples"""
        self._live()
        err = _errbuf()
        _check(lib.bw_cosim_reset(self._model, self._data, err, _ERRLEN), err)

    def trajectory(self, summary=False):
        """the samples so far as trajectory.csv's columns (a Result of numpy
        copies); with summary=True also .summary (summary())"""
        self._live()
        cols = _traj_columns(lib.bw_cosim_traj(self._data))
        return Result(cols, self.summary() if summary else None)

    def summary(self):
        """the run's summary so far (summary.json's numbers: displacement,
        path fits under the roll actually commanded, disturbed volume, ...)"""
        self._live()
        s = ffi.new("bw_run_summary *")
        err = _errbuf()
        _check(lib.bw_cosim_summary(self._model, self._data, s, err, _ERRLEN), err)
        return _summary(s)


# ---- the reduced models ----

def reduced(scenario=None):
    """The scenario's reduced pipeline (`burrow run --model reduced`): the
    thrust model's mean speed, the needle (or bicycle, or tabulated needle)
    model's path under the roll schedule. A Result with trajectory.csv's
    columns and .summary."""
    scn = _scenario(scenario)
    err = _errbuf()
    p = ffi.new("const bw_reduced_def **")
    flag = ffi.new("sig_atomic_t *")
    with _Interruptible(flag):
        st = lib.bw_case_reduced_def(scn._case, p, err, _ERRLEN)
    _check(st, err)
    d = ffi.new("bw_reduced_def *")
    d[0] = p[0][0]
    d.stop = flag
    t = ffi.new("bw_traj *")
    s = ffi.new("bw_run_summary *")
    try:
        with _Interruptible(flag):
            st = lib.bw_reduced_run(d, t, s, err, _ERRLEN)
        if st not in (lib.BW_OK, lib.BW_EDIVERGED):
            _raise(st, err)
        res = Result(_traj_columns(t), _summary(s))
    finally:
        lib.bw_traj_free(t)
    if st != lib.BW_OK:
        _raise(st, err)
    return res


def thrust(scenario=None, cycles=None, skip_cycles=None, sample_hz=None):
    """The exact hybrid stick-slip thrust model (`burrow thrust`): sim.cycles
    square-wave cycles (skip_cycles left out of the mean), samples at
    sim.sample_hz. A Result with columns t_s, s1_m, s2_m (shell and inner
    positions along the axis), v1_m_s, v2_m_s, force_n (the solenoid's on the
    shell), state (0 stick-stick, 1 slip-stick, 2 stick-slip, 3 slip-slip),
    and .summary (mean_velocity_m_s, net_displacement_m, state_fraction,
    events, diverged, ...)."""
    scn = _scenario(scenario)
    err = _errbuf()
    d = ffi.new("bw_thrust_def *")
    src = ffi.new("const char **")
    _check(lib.bw_case_thrust_def(scn._case, d, src, err, _ERRLEN), err)
    o = ffi.new("bw_thrust_run_opts *")
    o[0] = lib.bw_thrust_run_default()
    o.cycles = int(scn["sim.cycles"] if cycles is None else cycles)
    o.skip_cycles = int(scn["sim.skip_cycles"] if skip_cycles is None else skip_cycles)
    o.sample_hz = float(scn["sim.sample_hz"] if sample_hz is None else sample_hz)
    flag = ffi.new("sig_atomic_t *")
    o.stop = flag
    r = ffi.new("bw_thrust_summary *")
    # a first pass counts the samples, so the array is allocated once
    with _Interruptible(flag):
        st = lib.bw_thrust_run(d, o, r, err, _ERRLEN)
    if st not in (lib.BW_OK, lib.BW_EDIVERGED):
        _raise(st, err)
    n = int(r.samples)
    samples = ffi.new("bw_thrust_sample[]", max(n, 1))
    o.samples = samples
    o.sample_cap = n
    with _Interruptible(flag):
        st = lib.bw_thrust_run(d, o, r, err, _ERRLEN)
    if st not in (lib.BW_OK, lib.BW_EDIVERGED):
        _raise(st, err)
    size = ffi.sizeof("bw_thrust_sample")
    names = ("t", "s1", "s2", "v1", "v2", "force")
    fields = {k: (np.float64, ffi.offsetof("bw_thrust_sample", k)) for k in names}
    fields["state"] = (np.dtype(f"i{ffi.sizeof('bw_thrust_state')}"),
                       ffi.offsetof("bw_thrust_sample", "state"))
    dt = np.dtype({"names": list(fields), "formats": [f[0] for f in fields.values()],
                   "offsets": [f[1] for f in fields.values()], "itemsize": size})
    rec = np.frombuffer(ffi.buffer(samples, size * n), dtype=dt) if n else np.zeros(0, dt)
    cols = {"t_s": rec["t"].copy(), "s1_m": rec["s1"].copy(), "s2_m": rec["s2"].copy(),
            "v1_m_s": rec["v1"].copy(), "v2_m_s": rec["v2"].copy(),
            "force_n": rec["force"].copy(), "state": rec["state"].astype(np.int64)}
    summary = {
        "mean_velocity_m_s": r.mean_velocity_m_s,
        "net_displacement_m": r.net_displacement_m,
        "state_fraction": tuple(r.state_fraction),
        "events": int(r.events),
        "samples": int(r.samples),
        "diverged": bool(r.diverged),
        "diverge_time_s": r.diverge_time_s,
        "t_end_s": r.t_end_s,
        "freq_hz": d.freq_hz,
        "fmax_n": d.fmax_n,
        "drag_fwd_n": d.drag_fwd_n,
        "drag_back_n": d.drag_back_n,
        "drag_source": _cstr(src[0]),
    }
    res = Result(cols, summary)
    if st == lib.BW_EDIVERGED:
        _raise(st, err)
    return res


def _reduced_def(scn):
    err = _errbuf()
    p = ffi.new("const bw_reduced_def **")
    flag = ffi.new("sig_atomic_t *")
    with _Interruptible(flag):
        st = lib.bw_case_reduced_def(scn._case, p, err, _ERRLEN)
    _check(st, err)
    return p[0]


def needle(scenario=None, t=None, speed_m_s=None):
    """The 3D needle model (Webster et al. 2006; with reduced.kinematics =
    table the tabulated needle model) of the scenario, sampled in closed form
    at times t (s; default 0 .. sim.duration_s at sim.sample_hz) under its
    roll schedule, from its start pose. speed_m_s: the forward speed (None:
    reduced.speed_m_s when set, else the thrust model's mean velocity, as the
    reduced run takes it). Columns t_s, x_m, y_m, z_m (the body origin),
    qw, qx, qy, qz, roll_deg, pitch_deg, yaw_deg, psi_deg (the tip's roll)."""
    scn = _scenario(scenario)
    rd = _reduced_def(scn)
    if t is None:
        dur, hz = float(scn["sim.duration_s"]), float(scn["sim.sample_hz"])
        t = np.arange(int(math.floor(dur * hz + 1e-9)) + 1) / hz
    t = np.ascontiguousarray(t, dtype=np.float64)
    if t.ndim != 1 or len(t) == 0:
        raise InputError("BW_EINPUT", "needle: t must be a non-empty 1-D array of times")
    if speed_m_s is None:
        speed_m_s = rd.speed_m_s
        if math.isnan(speed_m_s):
            speed_m_s = reduced(scn).summary["thrust_mean_velocity_m_s"]
    d = ffi.new("bw_needle_def *")
    d[0] = rd.needle
    d.speed_m_s = float(speed_m_s)
    out = ffi.new("bw_needle_pose[]", len(t))
    err = _errbuf()
    tp = ffi.cast("const double *", ffi.from_buffer(t))
    _check(lib.bw_needle_sample(d, rd.roll, rd.nroll, tp, len(t), out, err, _ERRLEN), err)
    size = ffi.sizeof("bw_needle_pose")
    dt = np.dtype({"names": ["t", "pos", "quat", "roll", "pitch", "yaw", "psi"],
                   "formats": [np.float64, (np.float64, 3), (np.float64, 4), np.float64,
                               np.float64, np.float64, np.float64],
                   "offsets": [ffi.offsetof("bw_needle_pose", k) for k in
                               ("t_s", "pos_m", "quat", "roll_rad", "pitch_rad", "yaw_rad",
                                "psi_rad")],
                   "itemsize": size})
    rec = np.frombuffer(ffi.buffer(out, size * len(t)), dtype=dt)
    cols = {"t_s": rec["t"].copy()}
    for k, name in enumerate(("x_m", "y_m", "z_m")):
        cols[name] = rec["pos"][:, k].copy()
    for k, name in enumerate(("qw", "qx", "qy", "qz")):
        cols[name] = rec["quat"][:, k].copy()
    cols["roll_deg"] = rec["roll"] / _DEG
    cols["pitch_deg"] = rec["pitch"] / _DEG
    cols["yaw_deg"] = rec["yaw"] / _DEG
    cols["psi_deg"] = rec["psi"] / _DEG
    return Result(cols, {"speed_m_s": float(speed_m_s), "tabulated": rd.needle.ntable > 0})


def turn_table(scenario=None):
    """The tabulated needle model's turn table of the scenario (computed as
    `reduced.kinematics = table` computes it: the co-simulation's steering
    balance at the start pose, one row per reduced.table_step_deg of roll;
    medium.law = rft). Columns psi_deg, speed (relative axial speed), slip_y,
    slip_z (lateral velocity of the shell origin per unit axial speed),
    turn_y_per_m, turn_z_per_m (turn rates per metre slid, rad/m)."""
    scn = _scenario(scenario)
    if scn.text("reduced.kinematics") != "table":
        scn = scn.with_overrides({"reduced.kinematics": "table"})
    rd = _reduced_def(scn)
    n = rd.needle.ntable
    rows = [rd.needle.table[i] for i in range(n)]
    return Result({
        "psi_deg": np.array([r.psi_rad for r in rows]) / _DEG,
        "speed": np.array([r.speed for r in rows]),
        "slip_y": np.array([r.slip[0] for r in rows]),
        "slip_z": np.array([r.slip[1] for r in rows]),
        "turn_y_per_m": np.array([r.turn[0] for r in rows]),
        "turn_z_per_m": np.array([r.turn[1] for r in rows]),
    }, {"table_scale": rd.needle.table_scale})


# ---- the medium on a mesh ----

def _vec3(v, what):
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InputError("BW_EINPUT", f"{what} = {v!r}: expected three finite numbers")
    return a


def force(position, rpy_deg=(0.0, 0.0, 0.0), velocity=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0),
          mesh=None, scenario=None, quaternion=None, facets=False):
    """The granular medium's resistive wrench on a body (`burrow force`): the
    mesh (a file path, STL or OBJ in robot.mesh_scale units; None: the
    scenario's robot) placed with its body origin at position (m) and
    orientation rpy_deg (R = Rz(yaw) Ry(pitch) Rx(roll), deg) or quaternion
    (w, x, y, z), moving with velocity (m/s, of the body origin) and omega
    (rad/s), world frame, in the scenario's medium (None: the defaults).
    A dict: force_n, moment_nm (about the body origin), pressure_force_n,
    pressure_moment_nm, buried_area_m2, buried_volume_m3, friction_bound_n,
    axial_fwd_n, axial_back_n, facets; with facets=True also facet_force_n
    (nfacet, 3) and facet_centroid_m (nfacet, 3, world)."""
    scn = _scenario(scenario)
    pos = _vec3(position, "position")
    vel = _vec3(velocity, "velocity")
    om = _vec3(omega, "omega")
    err = _errbuf()
    med = ffi.new("bw_medium *")
    _check(lib.bw_case_medium(scn._case, med, err, _ERRLEN), err)
    m = ffi.new("bw_mesh *")
    if mesh is None:
        _check(lib.bw_case_robot_mesh(scn._case, m, err, _ERRLEN), err)
    else:
        _check(lib.bw_case_load_mesh(scn._case, os.fspath(mesh).encode(), m, err, _ERRLEN), err)
    work = ffi.new("bw_medium_work *")
    try:
        _check(lib.bw_medium_work_init(work, m, err, _ERRLEN), err)
        try:
            pose = ffi.new("bw_pose *")
            cpos = ffi.new("double[3]", list(pos))
            if quaternion is not None:
                q = np.asarray(quaternion, dtype=np.float64).reshape(-1)
                if q.shape != (4,):
                    raise InputError("BW_EINPUT", f"quaternion = {quaternion!r}: expected (w, x, y, z)")
                _check(lib.bw_pose_from_quat(pose, cpos, ffi.new("double[4]", list(q)), err,
                                             _ERRLEN), err)
            else:
                r = _vec3(rpy_deg, "rpy_deg") * _DEG
                lib.bw_pose_from_rpy(pose, cpos, r[0], r[1], r[2])
            tw = ffi.new("bw_twist *")
            tw.v_m_s = list(vel)
            tw.w_rad_s = list(om)
            ff = np.zeros((m.nfacet, 3))
            res = ffi.new("bw_medium_result *")
            _check(lib.bw_medium_eval(med, m, work, pose, tw, cpos, ffi.NULL, lib.BW_EVAL_AXIAL,
                                      ffi.cast("double *", ffi.from_buffer(ff)), res, err,
                                      _ERRLEN), err)
            out = {
                "force_n": np.array(list(res.force_n)),
                "moment_nm": np.array(list(res.moment_nm)),
                "pressure_force_n": np.array(list(res.pressure_force_n)),
                "pressure_moment_nm": np.array(list(res.pressure_moment_nm)),
                "buried_area_m2": res.buried_area_m2,
                "buried_volume_m3": res.buried_volume_m3,
                "friction_bound_n": res.friction_bound_n,
                "axial_fwd_n": res.axial_fwd_n,
                "axial_back_n": res.axial_back_n,
                "facets": m.nfacet,
            }
            if facets:
                n = m.nfacet
                c = np.stack([_array(m.cx, n), _array(m.cy, n), _array(m.cz, n)], axis=1)
                rot = np.array(list(pose.rot)).reshape(3, 3)
                out["facet_force_n"] = ff
                out["facet_centroid_m"] = c @ rot.T + pos
            return out
        finally:
            lib.bw_medium_work_free(work)
    finally:
        lib.bw_mesh_free(m)

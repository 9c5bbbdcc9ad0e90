"""absim: braking in a turn with and without ABS, from Python.

The binding of libabsim (absim/absim.h), through the same run pipeline as
the absim command:

    import absim
    r = absim.run("fig3-4-abs", sets={"road.mu": 0.5})
    r.summary["stopping_distance_m"]     # the dict `absim run --json` writes
    r.samples["vx_mps"]                  # numpy, one field per CSV column

    s = absim.Sim("fig3-4-abs")          # a live run
    s.step(0.5)                          # advance 0.5 s
    s.set_pedal_kgf(10)
    snap = s.snapshot()
    s.run_to_end(); s.restore(snap)      # back to t = 0.5 s

Units are SI unless a name says otherwise (steer_hw_deg, set_steer_deg,
set_pedal_kgf).  Errors raise absim.Error with absim's own message (a
preset's FILE:LINE and key, or the assignment that set it).
"""

import json
import math

import numpy as np

from ._lib import ffi, lib

__all__ = ["Error", "Result", "Sim", "Snapshot", "columns", "presets", "run", "version"]

_ERRLEN = 2048


class Error(Exception):
    """A preset, an assignment or a run that failed: absim's message."""


def version():
    """absim's version string (the library's)."""
    return ffi.string(lib.absim_version()).decode()


def columns():
    """The CSV's column names, in order (the fields of .samples)."""
    return [ffi.string(lib.absim_sample_column(i)).decode()
            for i in range(lib.absim_sample_columns())]


_DTYPE = None


def _dtype():
    global _DTYPE
    if _DTYPE is None:
        _DTYPE = np.dtype([(c, np.float64) for c in columns()])
    return _DTYPE


def presets():
    """The names of the presets found, sorted (as `absim presets` lists them)."""
    found = []

    @ffi.callback("void(void *, const char *, const char *, const char *)")
    def each(_ctx, name, _desc, _origin):
        found.append(ffi.string(name).decode())

    err = ffi.new("char[]", _ERRLEN)
    if lib.absim_presets(each, ffi.NULL, err, _ERRLEN) < 0:
        raise Error(ffi.string(err).decode())
    return found


def _assignments(sets):
    """sets as "section.key=value" strings: a dict {"road.mu": 0.5} or a
    sequence of "section.key=value"; floats in their shortest exact form."""
    if sets is None:
        return []
    if isinstance(sets, dict):
        out = []
        for k, v in sets.items():
            if isinstance(v, bool):
                v = "on" if v else "off"
            elif isinstance(v, float):
                v = repr(v)
            out.append("%s=%s" % (k, v))
        return out
    if isinstance(sets, str):
        return [sets]
    return [str(s) for s in sets]


class _Config:
    def __init__(self, preset, sets):
        strs = [ffi.new("char[]", s.encode()) for s in _assignments(sets)]
        arr = ffi.new("const char *[]", strs or [ffi.NULL])
        err = ffi.new("char[]", _ERRLEN)
        c = lib.absim_config_load(str(preset).encode(), arr, len(strs), err, _ERRLEN)
        if c == ffi.NULL:
            raise Error(ffi.string(err).decode())
        self.ptr = ffi.gc(c, lib.absim_config_free)
        self.name = ffi.string(lib.absim_config_name(c)).decode()


class Snapshot:
    """A run's full state at one instant (Sim.snapshot)."""

    def __init__(self, ptr):
        self._ptr = ffi.gc(ptr, lib.absim_snapshot_free)

    @property
    def t(self):
        """Its instant, s."""
        return lib.absim_snapshot_time(self._ptr)


class Sim:
    """A run stepped live, as the dashboard steps it (controller: as for
    absim.run).

    Every output sample (every solver.dt_out_s, t = 0 first) is kept;
    .samples is them so far, .sample the current one, .summary the dict of
    `absim run --json` once the run has ended."""

    def __init__(self, preset, sets=None, controller=None):
        self._cfg = _Config(preset, sets)
        self._ctrl_key = None
        if controller is not None:
            from . import controller as _ctrl
            self._ctrl_key = _ctrl.attach(self._cfg.ptr, controller)
            self._controller = controller
        err = ffi.new("char[]", _ERRLEN)
        r = lib.absim_run_new(self._cfg.ptr, err, _ERRLEN)
        if r == ffi.NULL:
            self._raise(ffi.string(err).decode())
        self._ptr = ffi.gc(r, lib.absim_run_free)
        self._rows = []
        self._ncol = lib.absim_sample_columns()
        buf = ffi.new("double[]", self._ncol)
        lib.absim_run_sample(self._ptr, buf)
        self._rows.append(tuple(ffi.unpack(buf, self._ncol)))

        @ffi.callback("int(void *, const double *, int)")
        def on_sample(_ctx, values, n):
            self._rows.append(tuple(ffi.unpack(values, n)))
            return 0

        self._cb = on_sample           # kept alive as long as the run
        lib.absim_run_on_sample(self._ptr, on_sample, ffi.NULL)

    @property
    def preset(self):
        return self._cfg.name

    @property
    def t(self):
        """The run's time now, s."""
        return lib.absim_run_time(self._ptr)

    @property
    def done(self):
        return bool(lib.absim_run_done(self._ptr))

    def _raise(self, msg):
        cause = None
        if self._ctrl_key is not None:
            from . import controller as _ctrl
            cause = _ctrl.failure(self._ctrl_key)
        raise Error(msg) from cause

    def _check(self, state):
        if state < 0:
            self._raise("%s: %s" % (self.preset,
                                    ffi.string(lib.absim_run_error(self._ptr)).decode()))
        return state

    def step(self, dt=None):
        """Advance dt seconds (to the first output sample at or after t +
        dt), or one output interval when dt is None.  Returns "running",
        "stopped" (the car stopped) or "end" (t_end); raises Error when
        the run fails."""
        if dt is None:
            st = lib.absim_run_step(self._ptr)
        else:
            st = lib.absim_run_advance(self._ptr, self.t + float(dt))
        return ("running", "stopped", "end")[self._check(st)]

    def run_to_end(self):
        """Advance to the end (the stop or t_end)."""
        if lib.absim_run_to_end(self._ptr) != 0:
            self._check(-1)
        return self

    @property
    def sample(self):
        """The current sample: a numpy record with the CSV's fields."""
        buf = ffi.new("double[]", self._ncol)
        lib.absim_run_sample(self._ptr, buf)
        return np.array(tuple(ffi.unpack(buf, self._ncol)), dtype=_dtype())[()]

    @property
    def samples(self):
        """The output samples so far: a numpy structured array."""
        return np.array(self._rows, dtype=_dtype())

    @property
    def summary(self):
        """The dict `absim run --json` writes, once the run has ended; else None."""
        p = lib.absim_run_summary_json(self._ptr)
        if p == ffi.NULL:
            return None
        try:
            return json.loads(ffi.string(p).decode())
        finally:
            lib.free(p)

    def set_pedal_kgf(self, kgf):
        """The pedal force from now on (a first-order rise to it), kgf."""
        lib.absim_run_set_pedal_kgf(self._ptr, float(kgf))

    def set_steer_deg(self, deg):
        """The road-wheel steer angle from now on, degrees."""
        lib.absim_run_set_steer_deg(self._ptr, float(deg))

    def set_mu(self, mu):
        """The road friction from now on."""
        lib.absim_run_set_mu(self._ptr, float(mu))

    def set_abs_mode(self, mode):
        """The ABS controller from now on: off, fixed, variable, adaptive."""
        err = ffi.new("char[]", _ERRLEN)
        if lib.absim_run_set_abs_mode(self._ptr, str(mode).encode(), err, _ERRLEN) != 0:
            raise Error(ffi.string(err).decode())

    def snapshot(self):
        """The run's full state now (restore() goes back to it)."""
        err = ffi.new("char[]", _ERRLEN)
        p = lib.absim_run_snapshot(self._ptr, err, _ERRLEN)
        if p == ffi.NULL:
            raise Error(ffi.string(err).decode())
        return Snapshot(p)

    def restore(self, snap):
        """Go back to snap (a snapshot of this run) and go on from there;
        the samples after its instant are dropped."""
        err = ffi.new("char[]", _ERRLEN)
        if lib.absim_run_restore(self._ptr, snap._ptr, err, _ERRLEN) != 0:
            raise Error(ffi.string(err).decode())
        t = snap.t
        self._rows = [r for r in self._rows if r[0] <= t + 1e-9]


class Result:
    """A finished run: .summary (the dict of `absim run --json`), .samples
    (numpy, the CSV's columns), .preset."""

    def __init__(self, preset, summary, samples):
        self.preset = preset
        self.summary = summary
        self.samples = samples

    def __repr__(self):
        d = self.summary.get("stopping_distance_m", math.nan)
        return "<absim.Result %s: %d samples, stopping distance %s m>" % (
            self.preset, len(self.samples), d)


def run(preset, sets=None, controller=None):
    """Run preset (a name or a path) with the assignments sets ({"road.mu":
    0.5} or ["road.mu=0.5"]) to its end.  controller: an ABS controller
    written in Python (absim.controller), in place of the preset's.
    Returns a Result; raises Error with absim's message."""
    s = Sim(preset, sets, controller)
    s.run_to_end()
    return Result(s.preset, s.summary, s.samples)

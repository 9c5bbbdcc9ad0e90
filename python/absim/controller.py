"""ABS controllers written in Python, through the interface of C plugins
(include/absim/controller.h, absim-controller(3)): absim ticks the
controller once per abs.period_s with the ECU's measurements and, when it
asks for them, the truth record; it returns per-wheel valve commands.

    class Bang:
        name = "bang"                       # short, no spaces
        truth = False                       # True: tick gets the truth record
        def start(self, cal):               # optional: the calibration
            self.rw = cal.rw_m
        def tick(self, sensors, truth=None):
            v = max(sensors.omega_radps) * self.rw
            return [DUMP if v > 1 and 1 - w * self.rw / v > 0.2 else APPLY
                    for w in sensors.omega_radps]

    absim.run("fig3-4-abs", controller=Bang())

sensors, truth and cal are the C records themselves (absim_sensors,
absim_truth, absim_calibration: the same field names, SI units), valid
during the call only.  tick returns the four valve commands (FL, FR, RL,
RR), or (valves, phases) or (valves, phases, signals) when the class
declares its phases:

    phases = [("off", "off"), ("armed", "passive"), ("hold", "hold"),
              ("dump", "dump")]             # phase 0 is "off"
    signals = ["threshold"]                 # optional, at most 4

Without a phases list the phases are off, apply (role passive), hold and
dump, taken from each wheel's valve.  An exception in tick ends the run
as failed, with its message (absim.Error).  A Python controller's state
is not plain data, so snapshots of its runs are refused.
"""

from ._lib import ffi, lib

APPLY, FAST, SLOW, HOLD, DUMP = 0, 1, 2, 3, 4
ROLES = {"off": 0, "passive": 1, "apply": 2, "hold": 3, "dump": 4, "reapply": 5,
         "reaccel": 6}
ABI = 1
_DEFAULT_PHASES = [("off", "off"), ("apply", "passive"), ("hold", "hold"), ("dump", "dump")]
_PHASE_OF_VALVE = {APPLY: 1, FAST: 1, SLOW: 1, HOLD: 2, DUMP: 3}

_objects = {}          # args key -> the controller object, while a run may create it
_descriptors = {}      # layout -> (descriptor, the cdata it points to)
_failures = {}         # args key -> the exception a tick raised


def _message(err, errlen, text):
    b = text.encode("utf-8", "replace")[: max(int(errlen) - 1, 0)]
    ffi.memmove(err, b + b"\0", len(b) + 1)


class _Instance:
    __slots__ = ("obj", "key", "default_phases", "nsignals", "wants_truth")


@ffi.callback("void *(const absim_calibration *, const char *, char *, size_t)")
def _create(cal, args, err, errlen):
    key = ffi.string(args).decode()
    obj = _objects.get(key)
    if obj is None:
        _message(err, errlen, "no Python controller for %r" % key)
        return ffi.NULL
    inst = _Instance()
    inst.obj, inst.key = obj, key
    inst.default_phases = getattr(obj, "phases", None) is None
    inst.nsignals = len(getattr(obj, "signals", ()) or ())
    inst.wants_truth = bool(getattr(obj, "truth", False))
    try:
        start = getattr(obj, "start", None)
        if start is not None:
            start(cal)
    except Exception as e:                          # the run fails with it
        _failures[key] = e
        _message(err, errlen, "%s: %s" % (type(e).__name__, e))
        return ffi.NULL
    h = ffi.new_handle(inst)
    _handles[h] = h
    return h


_handles = {}


@ffi.callback("int(void *, const absim_sensors *, const absim_truth *, absim_ctrl_output *,"
              " char *, size_t)")
def _tick(state, sensors, truth, out, err, errlen):
    inst = ffi.from_handle(state)
    try:
        if inst.wants_truth:
            r = inst.obj.tick(sensors, truth if truth != ffi.NULL else None)
        else:
            r = inst.obj.tick(sensors)
        if inst.default_phases:
            valves = r
            for k in range(4):
                v = int(valves[k])
                out.valve[k] = v
                out.phase[k] = _PHASE_OF_VALVE.get(v, 1)
        else:
            valves, phases = r[0], r[1]
            for k in range(4):
                out.valve[k] = int(valves[k])
                out.phase[k] = int(phases[k])
            if len(r) > 2:
                for k in range(4):
                    for j in range(inst.nsignals):
                        out.signal[k][j] = float(r[2][k][j])
        return 0
    except Exception as e:
        _failures[inst.key] = e
        _message(err, errlen, "%s: %s" % (type(e).__name__, e))
        return 1


@ffi.callback("void(void *)")
def _free(state):
    _handles.pop(state, None)


def _descriptor(obj):
    name = str(getattr(obj, "name", type(obj).__name__))
    phases = getattr(obj, "phases", None) or _DEFAULT_PHASES
    signals = list(getattr(obj, "signals", ()) or ())
    layout = (name, tuple((str(n), str(r)) for n, r in phases), tuple(signals))
    if layout in _descriptors:
        return _descriptors[layout][0]
    keep = []
    pn = [ffi.new("char[]", str(n).encode()) for n, _ in phases]
    try:
        roles = [ROLES[str(r)] for _, r in phases]
    except KeyError as e:
        raise ValueError("controller %s: unknown phase role %s (one of %s)"
                         % (name, e, ", ".join(ROLES)))
    sn = [ffi.new("char[]", s.encode()) for s in signals]
    d = ffi.new("absim_controller *")
    keep += [pn, sn]
    names = ffi.new("const char *[]", pn)
    role_arr = ffi.new("int[]", roles)
    sig_arr = ffi.new("const char *[]", sn or [ffi.NULL])
    keep += [names, role_arr, sig_arr, ffi.new("char[]", name.encode())]
    d.abi = ABI
    d.name = keep[-1]
    d.nphases = len(phases)
    d.phase_names = names
    d.phase_roles = role_arr
    d.nsignals = len(signals)
    d.signal_names = sig_arr if signals else ffi.NULL
    d.state_bytes = 0
    d.create = _create
    d.tick = _tick
    d.free = _free
    _descriptors[layout] = (d, keep)
    return d


def attach(config_ptr, obj):
    """Make obj the ABS controller of the config (absim_config_set_controller);
    returns the key that names obj while its runs live."""
    from . import Error
    d = _descriptor(obj)
    key = "py:%x" % id(obj)
    _objects[key] = obj
    _failures.pop(key, None)
    err = ffi.new("char[]", 2048)
    if lib.absim_config_set_controller(config_ptr, d, key.encode(),
                                       1 if getattr(obj, "truth", False) else 0,
                                       err, 2048) != 0:
        raise Error(ffi.string(err).decode())
    return key


def failure(key):
    """The exception a tick or start of the controller named key raised, if any."""
    return _failures.get(key)

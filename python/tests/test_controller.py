"""Controllers written in Python go through the C plugins' interface: the
records are laid out as the C compiler lays them out, and a Python
controller gives the very run its C twin (data/bang.c) gives as a plugin."""

import json
import math
import os
import shutil
import subprocess

import pytest

import absim
from absim._lib import ffi
from absim.controller import APPLY, DUMP, HOLD

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
ABSIM = os.environ.get("ABSIM", "absim")
CC = shutil.which(os.environ.get("CC", "cc")) or shutil.which("cc")

RECORDS = {
    "absim_sensors": ["t_s", "omega_radps", "brake_switch", "P_mc_Pa", "ax_mps2", "ay_mps2",
                      "Pw_Pa", "P_line_Pa"],
    "absim_truth": ["slip", "V_ref_mps", "mu_road", "mu_nominal", "t_analysis_s",
                    "zeta_pair", "spin", "eig_re", "eig_im", "t_brake_s"],
    "absim_calibration": ["period_s", "rw_m", "g_mps2", "V_eps_mps", "V_min_mps", "P_arm_Pa",
                          "a_dec_g", "a_acc_g", "slip_threshold_front", "slip_threshold_rear",
                          "slip_threshold_rear_min", "slip_threshold_rear_max",
                          "slip_trigger_margin", "lam_hi", "kappa5", "rec_frac", "phase4_hold",
                          "reference_true", "ref_decel_g", "zeta_lo", "zeta_hi", "tau_zeta_s",
                          "ebd", "ebd_margin", "tau_h_s", "R_fast_Paps", "R_slow_Paps",
                          "R_dump_Paps", "Pk_Pa", "alpha_p", "mass_kg", "Iw_kgm2", "kT_front",
                          "kT_rear", "Po_front_Pa", "Po_rear_Pa", "wheel_teeth",
                          "analysis_period_s"],
    "absim_ctrl_output": ["valve", "phase", "signal"],
    "absim_controller": ["abi", "name", "nphases", "phase_names", "phase_roles", "nsignals",
                         "signal_names", "state_bytes", "create", "tick", "free"],
}


def compiled(tmp_path, name, source, shared=False):
    src = tmp_path / (name + ".c")
    src.write_text(source)
    out = tmp_path / (name + (".so" if shared else ""))
    args = [CC, "-std=c11", "-O2", "-I" + os.path.join(ROOT, "include")]
    args += ["-shared", "-fPIC"] if shared else []
    subprocess.run(args + ["-o", str(out), str(src)], check=True)
    return str(out)


def test_records_match_the_compiler(tmp_path):
    lines = ['#include <stddef.h>', '#include <stdio.h>', '#include "absim/controller.h"',
             "int main(void) {"]
    for rec, fields in RECORDS.items():
        lines.append('printf("%s %%zu\\n", sizeof(%s));' % (rec, rec))
        for f in fields:
            lines.append('printf("%s.%s %%zu\\n", offsetof(%s, %s));' % (rec, f, rec, f))
    lines.append("return 0; }")
    exe = compiled(tmp_path, "layout", "\n".join(lines) + "\n")
    want = dict(l.split() for l in subprocess.run([exe], capture_output=True, text=True,
                                                  check=True).stdout.splitlines())
    for rec, fields in RECORDS.items():
        assert ffi.sizeof(rec) == int(want[rec]), rec
        for f in fields:
            assert ffi.offsetof(rec, f) == int(want[rec + "." + f]), rec + "." + f
    # every field the header declares is in the list above
    for rec in RECORDS:
        assert [f for f, _ in ffi.typeof(rec).fields] == RECORDS[rec], rec


class Bang:
    """data/bang.c in Python: dump above 20 % slip, hold above 10 %."""
    name = "bang"

    def start(self, cal):
        self.rw = cal.rw_m

    def tick(self, s):
        w = s.omega_radps
        v = max(w[0], w[1], w[2], w[3]) * self.rw
        out = []
        for k in range(4):
            slip = 1 - w[k] * self.rw / v if v > 1 else 0.0
            out.append(DUMP if slip > 0.2 else HOLD if slip > 0.1 else APPLY)
        return out


def comparable(summary):
    d = json.loads(json.dumps(summary))
    d["solver"].pop("wall_s", None)
    d.pop("abs_plugin", None)
    return d


def test_python_controller_equals_its_c_twin(tmp_path):
    so = compiled(tmp_path, "bang", open(os.path.join(HERE, "data", "bang.c")).read(), True)
    p = subprocess.run([ABSIM, "run", "fig3-4-abs", "--set", "abs.mode=plugin",
                        "--set", "abs.plugin=" + so, "--quiet", "--json", "-"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    c = json.loads(p.stdout)
    py = absim.run("fig3-4-abs", controller=Bang()).summary
    assert py["abs_mode"] == "plugin"
    assert py["abs_plugin"] == "(in-process)/bang"
    assert comparable(py) == comparable(c)
    assert sum(py["abs_cycles"].values()) > 0          # it did act


class Phased(Bang):
    name = "phased"
    phases = [("off", "off"), ("armed", "passive"), ("hold", "hold"), ("dump", "dump")]
    signals = ["threshold"]
    truth = True

    def __init__(self):
        self.truths = 0

    def tick(self, s, truth):
        assert truth is not None
        assert -1.5 < truth.slip[0] < 1.5 and truth.mu_nominal > 0
        self.truths += 1
        valves = Bang.tick(self, s)
        phases = [3 if v == DUMP else 2 if v == HOLD else 1 for v in valves]
        return valves, phases, [[0.2], [0.2], [0.25], [0.25]]


def test_declared_phases_signals_and_truth():
    obj = Phased()
    r = absim.run("fig3-4-abs", controller=obj)
    assert obj.truths > 100
    assert r.summary["abs_mode"] == "plugin"
    after = r.samples[r.samples["t_s"] > 3.0]
    assert set(after["phase_fl"]) <= {1.0, 2.0, 3.0}
    assert 3.0 in set(r.samples["phase_fl"])
    # a signal named "threshold" feeds the CSV's slip_thr_* columns
    assert after["slip_thr_front"][5] == pytest.approx(0.2)
    assert after["slip_thr_rear"][5] == pytest.approx(0.25)


class Broken(Bang):
    name = "broken"

    def tick(self, s):
        if s.t_s > 3.0:
            raise RuntimeError("sensor lost")
        return Bang.tick(self, s)


def test_exception_in_tick_fails_the_run():
    with pytest.raises(absim.Error, match="sensor lost") as e:
        absim.run("fig3-4-abs", controller=Broken())
    assert isinstance(e.value.__cause__, RuntimeError)


def test_snapshots_of_a_python_controller_refused():
    s = absim.Sim("fig3-4-abs", controller=Bang())
    s.step(3.0)
    with pytest.raises(absim.Error):
        s.snapshot()

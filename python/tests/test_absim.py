"""The Python binding against the absim command: the same summary, the
same time history, the same messages; live stepping, live inputs and
snapshots behave as the dashboard's do.  $ABSIM names the command
(tests/python.sh sets it)."""

import csv
import io
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import absim

ABSIM = os.environ.get("ABSIM", "absim")


def cli(*args, check=True):
    p = subprocess.run([ABSIM, *args], capture_output=True, text=True)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def cli_json(preset, *sets):
    args = ["run", preset, "--quiet", "--json", "-"]
    for s in sets:
        args += ["--set", s]
    return json.loads(cli(*args).stdout)


def without_timing(d):
    d = json.loads(json.dumps(d))
    d.get("solver", {}).pop("wall_s", None)
    return d


def test_summary_equals_cli_json():
    r = absim.run("fig3-7-abs")
    assert without_timing(r.summary) == without_timing(cli_json("fig3-7-abs"))
    assert r.summary["stopping_distance_m"] == cli_json("fig3-7-abs")["stopping_distance_m"]


def test_sets_as_dict_and_list():
    a = absim.run("fig3-4-abs", sets={"road.mu": 0.5, "maneuver.pedal_kgf": 40})
    b = absim.run("fig3-4-abs", sets=["road.mu=0.5", "maneuver.pedal_kgf=40"])
    want = cli_json("fig3-4-abs", "road.mu=0.5", "maneuver.pedal_kgf=40")
    assert a.summary["stopping_distance_m"] == want["stopping_distance_m"]
    assert b.summary["stopping_distance_m"] == want["stopping_distance_m"]


def test_samples_are_the_csv():
    r = absim.run("fig3-4-abs")
    text = cli("run", "fig3-4-abs", "--quiet", "--csv", "-").stdout
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    assert list(r.samples.dtype.names) == header
    assert absim.columns() == header
    assert len(r.samples) == len(body)
    for i in (0, len(body) // 2, len(body) - 1):
        for j, name in enumerate(header):
            got, field = r.samples[name][i], body[i][j]
            if field == "":
                assert math.isnan(got), (i, name)
            else:                                   # the CSV prints 9 digits
                assert got == pytest.approx(float(field), rel=1e-8, abs=1e-300), (i, name)


def test_frames_equal_whole_run():
    whole = absim.run("fig3-4-abs")
    s = absim.Sim("fig3-4-abs")
    frames = 0
    while not s.done:
        s.step(1 / 30)
        frames += 1
        assert frames < 30 * 60
    assert s.summary["stopping_distance_m"] == whole.summary["stopping_distance_m"]
    assert np.array_equal(s.samples["t_s"], whole.samples["t_s"])
    assert s.step() in ("stopped", "end")           # after the end: the end again


def test_step_one_interval_and_sample():
    s = absim.Sim("fig3-4-abs", {"solver.dt_out_s": 0.01})
    assert s.t == 0.0
    assert s.step() == "running"
    assert s.t == pytest.approx(0.01, abs=1e-12)
    assert s.sample["t_s"] == pytest.approx(0.01, abs=1e-12)
    assert s.summary is None                        # not ended yet
    assert len(s.samples) == 2                      # t = 0 and t = 0.01


def test_live_pedal_release_lengthens_the_stop():
    ref = absim.run("fig3-4-abs").summary
    s = absim.Sim("fig3-4-abs")
    onset = ref["brake_start_s"]
    s.step(onset + 0.3)
    s.set_pedal_kgf(5)
    s.run_to_end()
    assert s.summary["stopping_distance_m"] > ref["stopping_distance_m"] + 1.0


def test_live_mu_and_abs_mode():
    s = absim.Sim("fig3-4-abs")
    s.step(0.2)
    s.set_mu(0.6)
    s.set_abs_mode("off")
    s.step(0.1)
    assert s.sample["mu_fl"] == pytest.approx(0.6)
    with pytest.raises(absim.Error, match="nosuch"):
        s.set_abs_mode("nosuch")


def restore_rerun(preset, sets, t):
    s = absim.Sim(preset, sets)
    s.step(t)
    snap = s.snapshot()
    assert snap.t == pytest.approx(s.t)
    n = len(s.samples)
    s.run_to_end()
    first = without_timing(s.summary)
    s.restore(snap)
    assert s.t == pytest.approx(snap.t)
    assert s.summary is None
    assert len(s.samples) == n
    s.run_to_end()
    return first, without_timing(s.summary)


def test_snapshot_restore_exact_without_solver_history():
    # the analytic wheel variant has no solver history: a restore repeats
    # the run bit for bit, so the rebuilt summary is the whole run's
    for t in (1.0, 3.0):
        first, again = restore_rerun("fig3-4-abs", {"solver.wheel": "analytic"}, t)
        assert again == first


def test_snapshot_restore_ida_to_its_tolerance():
    # IDA restarts at order 1 from the snapshot (absim(1), REPLAY): the
    # ABS cycles amplify that to about 1e-5 of the distance (measured)
    first, again = restore_rerun("fig3-4-abs", None, 1.0)
    assert again["stopping_distance_m"] == pytest.approx(first["stopping_distance_m"], rel=1e-4)


def test_errors_carry_absim_message():
    with pytest.raises(absim.Error) as e:
        absim.run("fig3-7-abs", sets={"road.mu": 7})
    p = cli("run", "fig3-7-abs", "--set", "road.mu=7", check=False)
    assert p.returncode == 2
    assert "absim: " + str(e.value) == p.stderr.strip()
    with pytest.raises(absim.Error, match="no such preset"):
        absim.run("no-such-preset")


def test_failed_run_raises():
    with pytest.raises(absim.Error, match="simulation failed: vehicle reversed"):
        absim.run("default", sets={"road.mu_left": 0.01, "road.mu_right": 2})


def test_presets_and_version():
    names = [line.split()[0] for line in cli("presets").stdout.splitlines()]
    assert absim.presets() == names
    assert "fig3-7-abs" in absim.presets()
    assert cli("--version").stdout.splitlines()[0] == "absim " + absim.version()


def test_example_sweep_runs():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    env = dict(os.environ, PYTHONPATH=os.path.join(root, "python"))
    p = subprocess.run([sys.executable,
                        os.path.join(root, "examples", "python", "mu_sweep.py")],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].split() == ["mu", "off", "fixed", "variable", "adaptive"]
    row = next(l for l in lines if l.startswith("0.30"))
    want = absim.run("fig3-4-abs", sets={"road.mu": 0.3, "abs.mode": "off"})
    assert float(row.split()[1]) == pytest.approx(want.summary["stopping_distance_m"], abs=0.005)

"""The first run on a cold cache: interpreted at once, the compiled loop built meanwhile."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr


def _run(out: Path, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "adaptarm", "run", "--scenario", "paper-5.2",
                           "--set", "simulation.duration=0.5", "--out", str(out),
                           "--no-plots"], capture_output=True, text=True, env=env,
                          timeout=600)


def _built(folder: Path) -> bool:
    """A build has run to its end: its lock file holds the builder's pid (written once
    it held the lock) and no process holds the lock now. The file itself stays."""
    from adaptarm.precompile import _held, _open_lock

    locks = list(folder.glob("adaptarm-compile-*.lock"))
    if not locks:
        return False
    for lock in locks:
        if lock.stat().st_size == 0:
            return False
        fd = _open_lock(lock)
        try:
            if _held(fd):
                return False
        finally:
            os.close(fd)
    return True


#: Four threads call simulate() (compiled) at once, then once more (issue 38: the
#: target's first load from two threads at once broke its typing for the process).
THREADS = """
import threading
import adaptarm
cfg = adaptarm.load_scenario("paper-5.2").with_changes(
    {"simulation.duration": 0.05, "simulation.engine": "compiled"})
out = []
def go():
    try:
        out.append(adaptarm.simulate(cfg).status)
    except Exception as exc:
        out.append(type(exc).__name__)
threads = [threading.Thread(target=go) for _ in range(4)]
[t.start() for t in threads]
[t.join() for t in threads]
out.append(adaptarm.simulate(cfg).status)
print(",".join(out))
"""


@pytest.mark.slow
@pytest.mark.serial
def test_cold_cache_runs_interpreted_then_compiled(tmp_path):
    """An empty Numba cache: the first run is interpreted (and says why) while a detached
    process builds the compiled loop; once it is built a run loads it, and both records
    are the same bit for bit.

    Meanwhile, on the same cache, four threads of another process compile the loop at
    once: every one runs, and so do later runs in that process (one cold build for
    both checks, and a second process writing the cache beside the background build).
    """
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), TMPDIR=str(tmp_path),
               ADAPTARM_BACKGROUND_COMPILE="1")
    first = _run(tmp_path / "a", env)
    assert first.returncode == 0, first.stderr
    assert "built in the background" in first.stderr
    m = json.loads((tmp_path / "a" / "metrics.json").read_text())
    assert m["engine"] == "python"
    threads = subprocess.Popen([sys.executable, "-c", THREADS], env=env, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 500
    while not _built(tmp_path):
        assert time.monotonic() < deadline, "the background build did not finish"
        time.sleep(1)
    said, err = threads.communicate(timeout=600)
    assert said.strip().splitlines()[-1] == ",".join(["ok"] * 5), err[-2000:]
    second = _run(tmp_path / "b", env)
    assert second.returncode == 0, second.stderr
    assert "background" not in second.stderr and "compiling" not in second.stderr
    m = json.loads((tmp_path / "b" / "metrics.json").read_text())
    assert m["engine"] == "compiled" and m["compile_time_s"] < 10
    with xr.open_dataset(tmp_path / "a" / "run.nc") as a, \
            xr.open_dataset(tmp_path / "b" / "run.nc") as b:
        for name in a.data_vars:
            assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name


def test_plan_without_a_cache_interprets_and_builds(monkeypatch):
    """The decision itself: no compiled loop for these structures -> interpreted while
    a build runs; ADAPTARM_BACKGROUND_COMPILE=0 -> compile here; engine 'compiled' ->
    always the compiled loop."""
    import adaptarm
    from adaptarm import precompile
    from adaptarm.engine import plan, plan_for

    cfg = adaptarm.load_scenario("paper-5.2")
    monkeypatch.setenv("ADAPTARM_BACKGROUND_COMPILE", "1")
    monkeypatch.setattr(precompile, "available", lambda dispatcher, args: False)
    monkeypatch.setattr(precompile, "running", lambda sig: False)
    started = []
    monkeypatch.setattr(precompile, "start", lambda config, sig: started.append(sig) or True)
    from adaptarm.inputs import prepare

    model, data, record, _ = prepare(cfg, lean=True)
    args = (model, data, record, 0.0)
    how = plan(cfg, model, args)
    assert (how.engine, how.building, how.compiles_here) == ("python", True, False)
    assert started
    assert plan_for(cfg).building and len(started) == 1  # plan_for starts nothing
    monkeypatch.setenv("ADAPTARM_BACKGROUND_COMPILE", "0")
    how = plan(cfg, model, args)
    assert (how.engine, how.compiles_here) == ("compiled", True)
    monkeypatch.setenv("ADAPTARM_BACKGROUND_COMPILE", "1")
    compiled = cfg.with_changes({"simulation.engine": "compiled"})
    assert plan(compiled, model, args).engine == "compiled"


def test_a_urdf_arm_runs_pinocchio_while_its_loop_builds(monkeypatch):
    """While the compiled loop builds, a URDF run takes Pinocchio's dynamics (the tree
    kernels interpreted cost ~30 ms a sample): every held interval is integrated by
    Pinocchio; its record is the compiled one's to 1e-9. A planar arm keeps its own
    plant (bit for bit, above)."""
    import adaptarm
    from adaptarm import precompile
    from adaptarm.engine import interim_model
    from adaptarm.inputs import prepare
    from adaptarm.plants.pinocchio import PinocchioPlant

    cfg = adaptarm.load_scenario("ur5-payload").with_changes({"simulation.duration": 0.3})
    model, _, _, meta = prepare(cfg, lean=True)
    assert isinstance(interim_model(model, meta["arm"]).plant, PinocchioPlant)
    planar_model, _, _, planar_meta = prepare(adaptarm.load_scenario("paper-5.2"), lean=True)
    assert interim_model(planar_model, planar_meta["arm"]) is planar_model
    compiled = adaptarm.simulate(cfg.with_changes({"simulation.engine": "compiled"}))
    monkeypatch.setenv("ADAPTARM_BACKGROUND_COMPILE", "1")
    monkeypatch.setattr(precompile, "available", lambda dispatcher, args: False)
    monkeypatch.setattr(precompile, "running", lambda sig: True)  # a build is under way
    held, hold = [], PinocchioPlant.hold_torque

    def counted(self, *args):
        held.append(1)
        return hold(self, *args)

    monkeypatch.setattr(PinocchioPlant, "hold_torque", counted)
    interim = adaptarm.simulate(cfg)
    assert (interim.engine, compiled.engine) == ("python", "compiled")
    samples = len(interim.arrays["t"])
    assert samples == len(compiled.arrays["t"]) and len(held) == samples
    assert np.allclose(interim.arrays["q"], compiled.arrays["q"], rtol=0, atol=1e-9)
    assert np.allclose(interim.final_p_hat, compiled.final_p_hat, rtol=1e-9, atol=1e-12)


def test_a_run_under_way_goes_on_compiled_once_the_build_lands(monkeypatch):
    """A planar run begun interpreted while the loop builds is handed over to the
    compiled loop between chunks as soon as the build is cached: its record is the
    compiled run's bit for bit, and it says which engines ran."""
    import adaptarm
    from adaptarm import precompile
    from adaptarm.engine import HANDED_OVER

    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.3})
    ref = adaptarm.simulate(cfg.with_changes({"simulation.engine": "compiled"}))
    asked = []

    def running(sig):  # the build lands after the plan and three chunks' questions
        asked.append(sig)
        return len(asked) <= 4

    monkeypatch.setenv("ADAPTARM_BACKGROUND_COMPILE", "1")
    monkeypatch.setattr(precompile, "running", running)
    monkeypatch.setattr(precompile, "available", lambda dispatcher, args: len(asked) > 4)
    res = adaptarm.simulate(cfg)
    assert res.engine == HANDED_OVER and len(asked) == 5
    assert ref.engine == "compiled"
    for name, ref_values in ref.arrays.items():
        if ref_values is None:
            assert res.arrays[name] is None, name
            continue
        assert np.array_equal(res.arrays[name], ref_values,
                              equal_nan=ref_values.dtype.kind == "f"), name
    assert np.array_equal(res.final_p_hat, ref.final_p_hat)

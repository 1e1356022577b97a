"""Nothing stale, never silently wrong: caches keyed by content, configs changed in place,
work refused before it starts, URDF edge cases, the compiled build from several threads."""

import fcntl
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import adaptarm
from adaptarm.config import readable_errors

ROOT = Path(__file__).resolve().parents[1]
PAPER_URDF = ROOT / "src" / "adaptarm" / "robots" / "urdfs" / "paper_3r.urdf"

INERTIAL = ("<inertial><origin xyz='0.05 0 0.1'/><mass value='{m}'/><inertia ixx='{a}' "
            "ixy='0' ixz='0' iyy='{b}' iyz='0' izz='{c}'/></inertial>")
JOINT = ("<joint name='{n}' type='revolute'><parent link='{p}'/><child link='{c}'/><origin "
         "xyz='0 0 0.2'/><axis xyz='0 1 0'/><limit lower='{lo}' upper='{hi}' effort='9' "
         "velocity='9'/></joint>")


def _two_link(path, *, parent="a", lo="-2", hi="2", mass="0.5", moments=("0.02", "0.03", "0.01")):
    a, b, c = moments
    path.write_text(
        "<robot name='r'><link name='base'/>"
        f"<link name='a'>{INERTIAL.format(m='1.0', a='0.02', b='0.03', c='0.01')}</link>"
        + JOINT.format(n="j1", p="base", c="a", lo=lo, hi=hi)
        + f"<link name='b'>{INERTIAL.format(m=mass, a=a, b=b, c=c)}</link>"
        + JOINT.format(n="j2", p=parent, c="b", lo=lo, hi=hi) + "</robot>")
    return path


def _urdf_config(path, **simulation):
    return adaptarm.Config.model_validate({
        "robot": {"model": "urdf", "urdf": str(path)},
        "simulation": {"duration": 0.05, **simulation}})


def test_a_urdf_edited_between_two_runs_is_read_again(tmp_path):
    """The robot build, Pinocchio's model and the compiled chain are cached by the file's
    stamp, not its name: an edit of a mass between two runs of one process is seen."""
    text = PAPER_URDF.read_text()
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    cfg = _urdf_config(path)
    before = adaptarm.simulate(cfg).metrics["ise"]
    assert adaptarm.simulate(cfg).metrics["ise"] == before  # the cache serves a second run
    path.write_text(text.replace('<mass value="4.6"', '<mass value="9.0"', 1))
    after = adaptarm.simulate(cfg).metrics["ise"]
    assert after != before
    fresh = subprocess.run(
        [sys.executable, "-c", "import adaptarm, sys; c = adaptarm.Config.model_validate("
         "{'robot': {'model': 'urdf', 'urdf': sys.argv[1]}, 'simulation': {'duration': 0.05}})"
         "; print(repr(adaptarm.simulate(c).metrics['ise']))", str(path)],
        capture_output=True, text=True, check=True)
    assert float(fresh.stdout.strip().splitlines()[-1]) == after


def test_a_config_changed_in_place_is_validated_again():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({
        "controller.kp": [100.0, 100.0, 100.0], "simulation.duration": 0.05})
    cfg.controller.kp[0] = -1e9
    with pytest.raises(ValueError, match=r"controller\.kp: .*allowed: each > 0 .*changed in "
                                         "place"):
        adaptarm.simulate(cfg)
    nan = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.05})
    nan.robot.true_values["m1"] = float("nan")
    with pytest.raises(ValueError, match=r"robot\.true_values\.m1"):
        adaptarm.simulate(nan, lean=True)
    valid = adaptarm.load_scenario("paper-5.2").with_changes({
        "controller.kp": [100.0, 100.0, 100.0], "simulation.duration": 0.05})
    valid.controller.kp[2] = 50.0  # a valid change: run as it is now
    expect = valid.with_changes({"controller.kp": [100.0, 100.0, 50.0]})
    assert adaptarm.simulate(valid).metrics["ise"] == adaptarm.simulate(expect).metrics["ise"]


def test_runaway_work_is_refused_before_it_starts():
    with pytest.raises(ValueError) as err:
        adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
            {"simulation.duration": 1e4, "sampling.t0": 1e-6})
    line, = readable_errors(err.value)
    assert line.startswith("simulation.duration: 10000 s at periods down to 1e-06 s is up to "
                           "1e+10 samples, more than simulation.max_samples")
    asked = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"simulation.duration": 1e4, "sampling.t0": 1e-6, "simulation.max_samples": 10**10})
    assert asked.simulation.max_samples == 10**10


def test_a_full_record_over_its_limit_is_refused_before_any_work(tmp_path):
    """A 10,000 s run at 0.5 ms: 2e7 samples, within simulation.max_samples, but a
    6 GiB record (memory peaked at 11.7 GB while its run.nc was written). Refused by
    simulate() and by adaptarm run before the folder is made; a lean run of it is not a
    record; the limit raised, it is asked for."""
    from typer.testing import CliRunner

    from adaptarm.cli import app
    from adaptarm.outpaths import check_record, record_bytes

    long = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 1e4})
    size = record_bytes(long)
    assert size > long.simulation.max_record_bytes
    with pytest.raises(ValueError, match=r"^simulation\.duration: 10000 s at periods down to "
                       r"0\.0005 s \(sampling\.t0, sampling\.t_min\) is a full record of up to "
                       r"2e\+07 samples, .* GiB in "
                       r"memory \(and in run\.nc\), more than simulation\.max_record_bytes"):
        adaptarm.simulate(long)
    r = CliRunner().invoke(app, ["run", "--scenario", "paper-5.2", "--set",
                                 "simulation.duration=10000", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "simulation.max_record_bytes" in r.stderr, r.output
    assert not (tmp_path / "o").exists()
    check_record(long.with_changes({"simulation.max_record_bytes": size}))  # asked for
    check_record(long.with_changes({"simulation.duration": 1.0}))


def test_a_record_that_cannot_be_allocated_is_a_line_not_a_numpy_error(monkeypatch):
    import adaptarm.inputs as inputs

    def no_memory(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(inputs, "Recording", no_memory)
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.05})
    with pytest.raises(ValueError, match=r"simulation\.duration: the full record of \d+ "
                                         "samples does not fit in the memory free now"):
        adaptarm.simulate(cfg)


@pytest.mark.parametrize("case,expect", [
    ({"parent": "b"}, "loop; allowed: a tree"),
    ({"lo": "2", "hi": "-2"}, "<limit lower=2 upper=-2>; allowed: lower <= upper"),
    ({"mass": "1e300"}, "<mass value=1e+300>; allowed: at most 1e+06 kg"),
], ids=["own-parent", "reversed-limits", "huge-mass"])
def test_urdf_edge_cases_are_refused_in_one_line(tmp_path, case, expect):
    path = _two_link(tmp_path / "arm.urdf", **case)
    with pytest.raises(ValueError) as err:
        _urdf_config(path)
    lines = readable_errors(err.value)
    assert len(lines) == 1 and expect in lines[0], lines


def test_an_inertia_no_rigid_body_has_runs_and_says_so(tmp_path):
    """A + B < C (vendors' files have such links): the dynamics are defined, so the arm
    runs as given, and the run's warnings name the link; equal limits read as none."""
    path = _two_link(tmp_path / "arm.urdf", moments=("0.01", "0.01", "0.05"), lo="0", hi="0")
    res = adaptarm.simulate(_urdf_config(path))
    assert res.status == "ok"
    assert any("link 'b': <inertia> principal moments 0.01, 0.01, 0.05 kg m^2 break A + B >= C"
               in w for w in res.warnings), res.warnings


def test_a_compile_lock_left_or_planted_stops_no_build(tmp_path):
    """The background build's lock is an flock held by its process: a file left by a dead
    one, or planted naming a live pid (1), is not a build under way; a held one is."""
    from adaptarm import precompile
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    model, data, record, _ = prepare(adaptarm.load_scenario("paper-5.2"), lean=True)
    sig = precompile.signature(compiled_loop, (model, data, record, 0.0))
    lock = precompile._lock_path(sig)
    lock.write_text("1")
    assert not precompile.running(sig)
    holder = subprocess.Popen([sys.executable, "-c", textwrap.dedent(f"""
        import fcntl, os, sys, time
        fd = os.open({str(lock)!r}, os.O_RDWR | os.O_CREAT)
        fcntl.flock(fd, fcntl.LOCK_EX)
        print("held", flush=True)
        time.sleep(30)
        """)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        assert precompile.running(sig)
    finally:
        holder.kill()
        holder.wait()
    assert not precompile.running(sig)
    fd = os.open(lock, os.O_RDWR)
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # nobody holds it now
    os.close(fd)


# The compiled loop's first build from several threads on a cold cache: in
# tests/test_engine.py (test_cold_cache_runs_interpreted_then_compiled), which shares
# its cold build.


def test_a_lean_result_says_what_it_cannot_give():
    res = adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 0.01}), lean=True)
    from adaptarm.accuracy import replay_intervals

    with pytest.raises(ValueError, match="lean result has no record"):
        replay_intervals(res)
    for method in (res.plot, res.to_dataset, res.to_pandas):  # each says why, in a line
        with pytest.raises(ValueError, match=r"a lean result .* has no per-sample record"):
            method()
    assert np.isfinite(res.metrics["ise"]) and res.arrays is None

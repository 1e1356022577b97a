"""The step API is the simulator's controller: same torques, estimates and periods."""

import numpy as np
import pytest
from step_loop import drive

import adaptarm


@pytest.mark.parametrize("scenario,changes", [
    ("paper-5.2", {}),
    ("paper-5.2-lambda", {}),
    ("paper-5.1-unsupervised", {"estimator.acceleration": "difference",
                                "controller.tau_max": [40.0, 30.0, 5.0]}),
    ("paper-5.2-unsupervised", {"controller.kind": "slotine-li",
                                "controller.adapt_gain": [100.0, 100.0, 1.0, 10.0]}),
    ("paper-5.2", {"trajectory": {"kind": "waypoints", "times": [0.0, 0.1, 0.25],
                                  "points_deg": [[0, 30, 20], [5, 0, 0], [10, -50, -20]]}}),
    ("paper-5.2", {"trajectory": {"kind": "fourier", "base_frequency": 2.0,
                                  "a": [[10, 5], [5, 2], [3, 1]],
                                  "b": [[1, 0], [0, 1], [2, 2]]}}),
    ("ur5-payload", {}),  # a URDF arm: the compiled tree kernels
    ("panda-payload", {"simulation.duration": 0.1}),
])
def test_step_api_equals_the_simulator(scenario, changes):
    cfg = adaptarm.load_scenario(scenario).with_changes(
        {"simulation.duration": 0.3, **changes})
    res = adaptarm.simulate(cfg)
    mine = drive(cfg)
    for name in ("tau", "period", "p_hat"):
        np.testing.assert_array_equal(mine[name], res.arrays[name])


def test_warm_up_builds_the_step_and_leaves_the_controller_at_sample_0():
    cfg = adaptarm.load_scenario("paper-5.2")
    warmed, fresh = adaptarm.Controller(cfg), adaptarm.Controller(cfg)
    assert warmed.warm_up() >= 0.0
    assert warmed.last == {} and warmed.status == "ok"
    np.testing.assert_array_equal(warmed.p_hat, fresh.p_hat)
    q0, qd0, qdd0 = np.deg2rad(cfg.trajectory.start_deg), np.zeros(3), np.zeros(3)
    for t in (0.0, 6e-4, 1.2e-3):
        a, ta = warmed.step(t, q0, qd0, qdd0)
        b, tb = fresh.step(t, q0, qd0, qdd0)
        np.testing.assert_array_equal(a, b)
        assert ta == tb
    assert warmed.last == fresh.last


def test_rejected_readings_hold_the_torque_and_reset_restarts():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"estimator.acceleration":
                                                            "difference"})
    ctl = adaptarm.Controller(cfg)
    q0 = np.deg2rad(cfg.trajectory.start_deg)
    tau0, t0 = ctl.step(0.0, q0, np.zeros(3))
    tau1, _ = ctl.step(t0, None, None)
    np.testing.assert_array_equal(tau1, tau0)
    assert ctl.last["fault"] == 1
    tau2, _ = ctl.step(2 * t0, [np.nan, 0, 0], np.zeros(3))
    np.testing.assert_array_equal(tau2, tau0)
    assert ctl.last["fault"] == 2
    ctl.reset()
    again, _ = ctl.step(0.0, q0, np.zeros(3))
    np.testing.assert_array_equal(again, tau0)


def test_step_input_errors():
    ctl = adaptarm.Controller(adaptarm.load_scenario("paper-5.2"))
    q0 = np.deg2rad([0.0, 30.0, 20.0])
    with pytest.raises(ValueError, match="q: shape"):
        ctl.step(0.0, [0.0, 0.0], [0.0, 0.0, 0.0])
    ctl.step(0.0, q0, np.zeros(3))
    with pytest.raises(ValueError, match="qdd"):
        ctl.step(6e-4, q0, np.zeros(3))  # 'ideal' acceleration needs qdd
    with pytest.raises(ValueError, match="t: "):
        ctl.step(-1.0, q0, np.zeros(3), np.zeros(3))


def test_the_mujoco_example_runs_and_tracks():
    """examples/step_api_mujoco.py: the step API driving MuJoCo, end to end."""
    import re
    import subprocess
    import sys
    from pathlib import Path

    pytest.importorskip("mujoco")
    example = Path(__file__).resolve().parents[1] / "examples" / "step_api_mujoco.py"
    r = subprocess.run([sys.executable, str(example)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    error = float(re.search(r"max tracking error ([0-9.]+) deg", r.stdout).group(1))
    assert error < 0.1
    assert len(example.read_text().splitlines()) <= 40


def test_an_absurd_reading_is_refused_and_the_torque_stays_finite():
    """qd = 1e155 is finite but beyond simulation.max_abs_qd: refused as a NaN is (the
    last torque held), even with tau_max set; before, it gave tau = NaN."""
    from adaptarm.enums import Fault

    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"controller.tau_max": 50.0})
    ctl = adaptarm.Controller(cfg)
    q0 = np.deg2rad(cfg.trajectory.start_deg)
    tau0, t0 = ctl.step(0.0, q0, np.zeros(3), np.zeros(3))
    tau1, _ = ctl.step(t0, q0, [0.0, 1e155, 0.0], np.zeros(3))
    assert ctl.last["fault"] == Fault.OUT_OF_RANGE
    np.testing.assert_array_equal(tau1, tau0)
    assert ctl.status == "ok"


def test_a_non_finite_estimate_diverges_the_controller_until_reset():
    """With the bounds opened, qd = 1e100 overflows the estimate: the controller reports
    'diverged', holds its last (finite) torque from then on, and reset() restarts it."""
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"estimator.acceleration": "difference", "simulation.max_abs_qd": 1e300,
         "simulation.max_abs_p": 1e300})
    ctl = adaptarm.Controller(cfg)
    q0 = np.deg2rad(cfg.trajectory.start_deg)
    tau0, t0 = ctl.step(0.0, q0, np.zeros(3))
    held = None
    t = t0
    for _ in range(5):
        tau, period = ctl.step(t, q0, [0.0, 1e100, 0.0])
        assert np.all(np.isfinite(tau))
        t += period
        if ctl.status != "ok":
            held = tau
            break
    assert held is not None and ctl.status.startswith("diverged")
    again, _ = ctl.step(t, q0, np.zeros(3))
    np.testing.assert_array_equal(again, held)  # still holding
    ctl.reset()
    assert ctl.status == "ok"
    fresh, _ = ctl.step(0.0, q0, np.zeros(3))
    np.testing.assert_array_equal(fresh, tau0)


def test_simulate_arguments_are_checked():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.01})
    with pytest.raises(ValueError, match="^lean: "):
        adaptarm.simulate(cfg, lean="yes")
    with pytest.raises(ValueError, match="^progress: "):
        adaptarm.simulate(cfg, progress=3)
    with pytest.raises(ValueError, match="^config: "):
        adaptarm.simulate({"name": "x"})


def test_a_read_only_out_is_refused_before_the_kernel():
    ctl = adaptarm.Controller(adaptarm.load_scenario("paper-5.2"))
    ctl.warm_up()
    out = np.zeros(3)
    out.setflags(write=False)
    with pytest.raises(ValueError, match=r"out: allowed: a writable float64 array of shape "
                                         r"\(3,\)"):
        ctl.step(0.0, np.zeros(3), np.zeros(3), np.zeros(3), out=out)


def test_readings_of_any_strides_dtype_or_kind_give_the_same_step():
    """The compiled step is entered without Numba's dispatch (its argument types fixed):
    strided views, other dtypes, lists and a strided ``out`` are read as the values
    they hold, and a wrong shape is refused before the kernel."""
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.05})
    rec = adaptarm.simulate(cfg.with_changes({"estimator.acceleration": "difference"})).arrays
    ts, qs, qds = rec["t"][:20], rec["q"][:20], rec["qd"][:20]
    cfg = cfg.with_changes({"estimator.acceleration": "difference"})
    plain, odd = adaptarm.Controller(cfg), adaptarm.Controller(cfg)
    wide = np.zeros((2, 6))  # the readings as every other element of a row
    column = np.zeros((3, 2))  # out as a column
    for k in range(len(ts)):
        tau, period = plain.step(ts[k], qs[k].copy(), qds[k].copy())
        wide[0, ::2] = qs[k]
        qd = np.asarray(qds[k], dtype=">f8") if k % 2 else list(qds[k])  # big-endian, a list
        tau_odd, period_odd = odd.step(ts[k], wide[0, ::2], qd, out=column[:, 1])
        assert period_odd == period and np.array_equal(tau_odd, tau)
        assert np.array_equal(column[:, 1], tau) and not column[:, 0].any()
    assert plain.last == odd.last
    tagged = np.zeros(3, dtype=np.dtype(np.float64, metadata={"unit": "N m"}))  # == float64
    t_next = float(ts[-1]) + 1e-3
    tau_a, _ = plain.step(t_next, qs[-1], qds[-1])
    tau_b, _ = odd.step(t_next, qs[-1], qds[-1], out=tagged)
    assert tau_b is tagged and np.array_equal(tagged, tau_a)
    for bad in (np.zeros(4), np.zeros((1, 3)), [0.0, 1.0]):
        with pytest.raises(ValueError, match=r"^q: shape .*; allowed: \(3,\)$"):
            odd.step(1.0, bad, np.zeros(3))


def test_a_copy_or_a_pickle_of_a_stepped_controller_goes_on_by_itself():
    """The held bytes point into the controller's own arrays: a copy (or an unpickled
    controller) must hold its own, not step the original's (it did, then crashed once
    the original was freed)."""
    import copy
    import gc
    import pickle

    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"estimator.acceleration": "difference", "simulation.duration": 0.05})
    rec = adaptarm.simulate(cfg).arrays
    ts, qs, qds = rec["t"], rec["q"], rec["qd"]
    original, alone = adaptarm.Controller(cfg), adaptarm.Controller(cfg)
    for k in range(10):
        original.step(ts[k], qs[k], qds[k])
        alone.step(ts[k], qs[k], qds[k])
    copies = [copy.deepcopy(original), pickle.loads(pickle.dumps(original))]
    before = original.p_hat
    del original
    gc.collect()
    for k in range(10, len(ts)):
        tau, period = alone.step(ts[k], qs[k], qds[k])
        for c in copies:
            tau_c, period_c = c.step(ts[k], qs[k], qds[k])
            assert np.array_equal(tau_c, tau) and period_c == period
    assert all(np.array_equal(c.p_hat, alone.p_hat) for c in copies)
    assert not np.array_equal(before, alone.p_hat)


def test_odd_instants_and_readings_are_refused_or_read_as_they_mean():
    ctl = adaptarm.Controller(adaptarm.load_scenario("paper-5.2"))
    z = np.zeros(3)
    for t in ("0.5", b"0", 10**400, 1j):
        with pytest.raises(ValueError, match=r"^t: .*allowed: a (finite )?real number"):
            ctl.step(t, z, z)
    with pytest.raises(ValueError, match=r"^q: complex values; allowed: real numbers$"):
        ctl.step(0.0, np.array([1j, 0, 0]), z)
    masked = np.ma.masked_array([0.1, 0.2, 0.3], mask=[False, True, False])
    ctl.step(0.0, masked, z)  # the masked angle is NaN: a rejected reading
    assert ctl.last["fault"] != 0 and ctl.status == "ok"

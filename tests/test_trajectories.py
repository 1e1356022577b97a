import numpy as np
import pytest

from adaptarm.trajectories import PointToPoint, paper_reference


@pytest.mark.parametrize("kind", ["cubic", "quintic"])
def test_end_points_rest_and_hold(kind):
    tr = PointToPoint(kind, (0.0, 1.0), (2.0, -1.0), 0.5)
    q, qd, qdd = tr(0.0)
    np.testing.assert_array_equal(q, [0.0, 1.0])
    np.testing.assert_array_equal(qd, [0.0, 0.0])
    for t in (0.5, 0.7, 10.0):
        q, qd, qdd = tr(t)
        np.testing.assert_array_equal(q, [2.0, -1.0])
        assert not qd.any() and not qdd.any()
    np.testing.assert_allclose(tr(0.5 - 1e-9)[1], 0.0, atol=1e-7)
    if kind == "quintic":
        np.testing.assert_allclose(tr(1e-9)[2], 0.0, atol=1e-6)


@pytest.mark.parametrize("kind", ["cubic", "quintic"])
def test_derivatives_consistent(kind):
    tr = PointToPoint(kind, (0.3,), (-0.4,), 0.8)
    h = 1e-6
    for t in np.linspace(0.01, 0.79, 30):
        qd_fd = (tr(t + h)[0] - tr(t - h)[0]) / (2 * h)
        qdd_fd = (tr(t + h)[1] - tr(t - h)[1]) / (2 * h)
        np.testing.assert_allclose(tr(t)[1], qd_fd, rtol=1e-6, atol=1e-8)
        np.testing.assert_allclose(tr(t)[2], qdd_fd, rtol=1e-5, atol=1e-6)


def test_paper_reference_endpoints():
    tr = paper_reference()
    np.testing.assert_allclose(np.rad2deg(tr(0.0)[0]), [0, 30, 20])
    np.testing.assert_allclose(np.rad2deg(tr(0.5)[0]), [10, -50, -20])


def test_bad_trajectory_rejected():
    with pytest.raises(ValueError, match="trajectory.kind"):
        PointToPoint("septic", (0.0,), (1.0,), 1.0)
    with pytest.raises(ValueError, match="t_f"):
        PointToPoint("cubic", (0.0,), (1.0,), 0.0)


def test_start_acceleration_is_the_profiles_own_unless_zeroed():
    """Right-continuous at t = 0 like at t_f: the cubic's 6 (qf - q0) / tf^2 there."""
    q0, qf, tf = (0.0, 1.0), (2.0, -1.0), 0.5
    cubic = PointToPoint("cubic", q0, qf, tf)
    np.testing.assert_allclose(cubic(0.0)[2], 6 * (np.array(qf) - q0) / tf**2)
    np.testing.assert_allclose(cubic(0.0)[2], cubic(1e-12)[2], rtol=1e-9)
    zero = PointToPoint("cubic", q0, qf, tf, start_acceleration="zero")
    assert not zero(0.0)[2].any()
    for t in (1e-6, 0.2):  # only t = 0 differs
        for a, b in zip(cubic(t), zero(t), strict=True):
            np.testing.assert_array_equal(a, b)
    assert not cubic(-1e-3)[2].any()  # before the move: hold
    with pytest.raises(ValueError, match="trajectory.start_acceleration"):
        PointToPoint("cubic", q0, qf, tf, start_acceleration="half")


def test_loop_records_the_chosen_start_acceleration():
    import adaptarm

    cfg = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"simulation.duration": 0.003})
    prof = adaptarm.simulate(cfg.with_changes({"trajectory.start_acceleration": "profile"}))
    zero = adaptarm.simulate(cfg.with_changes({"trajectory.start_acceleration": "zero"}))
    expect = paper_reference()(0.0)[2]
    np.testing.assert_allclose(prof.arrays["qdd_ref"][0], expect)
    np.testing.assert_allclose(np.abs(expect), [4.1888, 33.510, 16.755], rtol=1e-4)
    assert not zero.arrays["qdd_ref"][0].any()
    np.testing.assert_array_equal(prof.arrays["qdd_ref"][1:], zero.arrays["qdd_ref"][1:])
    assert not np.array_equal(prof.arrays["tau"][0], zero.arrays["tau"][0])

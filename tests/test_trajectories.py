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

"""References given as data (waypoints, a file, a Fourier series), against independent ones.

The waypoint spline against SciPy's quintic interpolating spline, the file spline against
the analytic motion it samples, the Fourier series against its closed-form derivatives;
the point-to-point kinds unchanged; refusals naming the field, the row or the limit.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import make_interp_spline

import adaptarm
from adaptarm.config import Config, readable_errors
from adaptarm.enums import Profile
from adaptarm.limits import reference_problems
from adaptarm.references import (
    fourier,
    min_jerk,
    piecewise,
    reference,
    sample_reference,
)

TIMES = [0.0, 0.4, 0.7, 1.5, 2.0]
POINTS = [[0, 30, 20], [5, 10, -10], [20, -20, 0], [0, -50, -20], [10, -50, -20]]


def _waypoints(**extra):
    return Config.model_validate({"trajectory": {"kind": "waypoints", "times": TIMES,
                                                 "points_deg": POINTS, **extra},
                                  "simulation": {"duration": 2.5}})


def test_waypoints_are_hit_at_their_times_and_the_motion_is_c2():
    ref = reference(_waypoints().trajectory, 3)
    q, qd, qdd = sample_reference(ref, TIMES)
    assert np.max(np.abs(q - np.deg2rad(POINTS))) < 1e-12
    # each segment's end values equal the next one's start values: C2 at the knots
    c, h = ref.coeffs, np.diff(ref.breaks)
    powers = h[:-1, None, None] ** np.arange(6)
    end = [(c[:-1] * powers).sum(-1),
           (c[:-1, :, 1:] * np.arange(1, 6) * powers[..., :5]).sum(-1),
           (c[:-1, :, 2:] * np.array([2, 6, 12, 20]) * powers[..., :4]).sum(-1)]
    start = [c[1:, :, 0], c[1:, :, 1], 2 * c[1:, :, 2]]
    for e, s in zip(end, start, strict=True):
        assert np.max(np.abs(e - s)) < 1e-9 * max(1.0, np.max(np.abs(s)))
    # at rest at both ends, and held after the last time
    assert np.all(qd[[0, -1]] == 0) or np.max(np.abs(qd[[0, -1]])) < 1e-12
    assert np.max(np.abs(qdd[[0, -1]])) < 1e-9
    q_after, qd_after, _ = sample_reference(ref, [2.0, 3.0])
    assert np.array_equal(q_after[1], np.deg2rad(POINTS[-1])) and not qd_after[1].any()


def test_minimum_jerk_is_scipys_quintic_spline_with_the_ends_at_rest():
    """The least-jerk C2 quintic through the points is the C4 quintic spline (an
    independent construction: B-splines of degree 5, the ends' rate and acceleration 0)."""
    t = np.array(TIMES)
    q = np.deg2rad(np.array(POINTS, float))
    v, a = min_jerk(t, q, rest=True)
    spline = make_interp_spline(t, q, k=5, bc_type=([(1, np.zeros(3)), (2, np.zeros(3))],
                                                      [(1, np.zeros(3)), (2, np.zeros(3))]))
    assert np.max(np.abs(v - spline(t, 1))) < 1e-10
    assert np.max(np.abs(a - spline(t, 2))) < 1e-9
    ref = piecewise(t, q, rest=True, kind=int(Profile.WAYPOINTS))
    dense = np.linspace(0, 1.999, 997)
    got = sample_reference(ref, dense)
    for d in range(3):
        assert np.max(np.abs(got[d] - spline(dense, d))) < 1e-9


def test_waypoint_velocities_are_kept():
    vel = [[0, 0, 0], [10, -20, 5], [0, 0, 0], [-30, 0, 10], [0, 0, 0]]
    ref = reference(_waypoints(velocities_deg_s=vel).trajectory, 3)
    _, qd, _ = sample_reference(ref, TIMES[:-1])
    assert np.max(np.abs(qd - np.deg2rad(vel[:-1]))) < 1e-12


def _analytic(t):
    w = 2 * np.pi * 0.5
    q = np.stack([0.3 * np.sin(w * t), 0.2 * np.cos(w * t) - 0.2, 0.1 * np.sin(2 * w * t)], 1)
    qd = np.stack([0.3 * w * np.cos(w * t), -0.2 * w * np.sin(w * t),
                   0.2 * w * np.cos(2 * w * t)], 1)
    qdd = np.stack([-0.3 * w**2 * np.sin(w * t), -0.2 * w**2 * np.cos(w * t),
                    -0.4 * w**2 * np.sin(2 * w * t)], 1)
    return q, qd, qdd


def test_a_file_trajectory_is_within_the_splines_error_of_the_analytic_motion(tmp_path):
    """Sampled at h = 10 ms: away from the ends the not-a-knot cubic spline's error is
    that of the complete cubic spline, |q - s| <= 5/384 h^4 max|q''''| (de Boor), and its
    acceleration's within h^2 max|q''''| (an O(h^2) bound, stated in the docs)."""
    h = 0.01
    t = np.arange(0, 4 + h / 2, h)
    q, _, _ = _analytic(t)
    path = tmp_path / "motion.csv"
    head = "t [s]," + ",".join(f"q{i + 1} [deg]" for i in range(3))
    np.savetxt(path, np.column_stack([t, np.rad2deg(q)]), delimiter=",", header=head,
               comments="", fmt="%.17g")
    cfg = Config.model_validate({"trajectory": {"kind": "file", "file": str(path)},
                                 "simulation": {"duration": 1.0}})
    ref = reference(cfg.trajectory, 3)
    inner = np.linspace(0.1, 3.9, 2001)
    got = sample_reference(ref, inner)
    want = _analytic(inner)
    m4 = 0.3 * np.pi**4 + 0.1 * (2 * np.pi) ** 4  # max |q''''| over the joints, bounded
    assert np.max(np.abs(got[0] - want[0])) <= 5 / 384 * h**4 * m4
    assert np.max(np.abs(got[2] - want[2])) <= h**2 * m4
    # with rates in the file: quintic Hermite through q and qd, closer still
    _, qd, qdd = _analytic(t)
    np.savez(tmp_path / "m.npz", t=t, q=q, qd=qd, qdd=qdd)
    cfg = cfg.with_changes({"trajectory.file": str(tmp_path / "m.npz")})
    got = sample_reference(reference(cfg.trajectory, 3), inner)
    assert np.max(np.abs(got[0] - want[0])) < 1e-10
    assert np.max(np.abs(got[2] - want[2])) < 1e-5


@pytest.mark.parametrize(("text", "expected"), [
    ("t [s],q1 [deg],q2 [deg],q3 [deg]\n0,0,0,0\n0.1,nan,0,0\n", "row 3, column 2"),
    ("t [s],q1 [deg],q2 [deg],q3 [deg]\n0,0,0,0\n0.2,1,1,1\n0.1,0,0,0\n", "row 4: t = 0.1"),
    ("t [s],q1 [deg],q2 [deg],q3 [deg]\n0,0,0,0\n0.1,0,0\n", "row 3: 3 columns"),
    ("t,q1,q2,q3\n0,0,0,0\n0.1,0,0,0\n", "row 1, column 1: 't' is not a header cell"),
    ("t [s],q1 [deg],q2 [deg]\n0,0,0\n0.1,0,0\n", "no column q3"),
    ("t [s],q1 [grad],q2 [deg],q3 [deg]\n0,0,0,0\n0.1,0,0,0\n", "unit [grad]"),
])
def test_a_bad_file_is_refused_in_one_line_naming_the_row(tmp_path, text, expected):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError) as exc:
        Config.model_validate({"trajectory": {"kind": "file", "file": str(path)}})
    lines = adaptarm.config.readable_errors(exc.value)
    assert len(lines) == 1 and expected in lines[0] and str(path) in lines[0], lines


def test_the_fourier_series_and_its_derivatives_are_swevers_closed_form():
    rng = np.random.default_rng(3)
    a, b, off = rng.normal(size=(3, 4)), rng.normal(size=(3, 4)), rng.normal(size=3)
    ref = fourier(0.3, a, b, off)
    t = np.linspace(0, 7, 301)
    got = sample_reference(ref, t)
    w = 2 * np.pi * 0.3
    lw = w * np.arange(1, 5)
    arg = t[:, None, None] * lw
    q = off + ((a / lw) * np.sin(arg) - (b / lw) * np.cos(arg)).sum(-1)
    qd = (a * np.cos(arg) + b * np.sin(arg)).sum(-1)
    qdd = (lw * (b * np.cos(arg) - a * np.sin(arg))).sum(-1)
    for g, want in zip(got, (q, qd, qdd), strict=True):
        assert np.max(np.abs(g - want)) < 1e-12 * max(1, np.max(np.abs(want)))
    assert np.allclose(ref.start, q[0], atol=1e-14) and np.allclose(ref.rate0, qd[0])


def test_a_run_on_each_kind_starts_on_its_reference():
    cfgs = [_waypoints(),
            Config.model_validate({"trajectory": {"kind": "fourier", "base_frequency": 0.5,
                                                  "a": [[10, 5], [5, 2], [3, 1]],
                                                  "b": [[1, 0], [0, 1], [2, 2]]},
                                   "simulation": {"duration": 1.2}})]
    for cfg in cfgs:
        res = adaptarm.simulate(cfg)
        assert res.status == "ok"
        assert np.max(np.abs(res.q[0] - res.q_ref[0])) < 1e-12
        assert np.max(np.abs(res.qd[0] - res.qd_ref[0])) < 1e-12
        lean = adaptarm.simulate(cfg, lean=True)
        for key in ("ise", "regressor_condition", "regressor_condition_1s"):
            assert lean.metrics[key] == pytest.approx(res.metrics[key], rel=1e-12), key


def test_the_point_to_point_reference_is_unchanged():
    """The paper's run, bit for bit against the closure over the same kernel."""
    from adaptarm.trajectories import paper_reference

    res = adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 0.7}))
    ref = paper_reference()
    for k in range(0, len(res.t), 37):
        q, qd, qdd = ref(res.t[k])
        assert np.array_equal(q, res.q_ref[k]) and np.array_equal(qd, res.qd_ref[k])


def test_a_reference_past_the_limits_is_refused_naming_joint_time_and_limit():
    cfg = Config.model_validate({"robot": {"model": "ur5"},
                                 "trajectory": {"t_f": 0.5}})
    limits = adaptarm.limits.joint_limits(
        adaptarm.build.build_robot(cfg.robot).arm, None, 6)
    assert np.all(np.isfinite(limits.velocity))  # the URDF's velocity limits are read
    with pytest.raises(ValueError) as exc:
        cfg.with_changes({"robot.limits.acceleration_deg_s2": 100.0})
    line = adaptarm.config.readable_errors(exc.value)[0]
    assert "shoulder_pan_joint's reference acceleration" in line and "at t = 0 s" in line
    assert "[-100, 100] deg/s^2 (robot.limits.acceleration_deg_s2)" in line
    ref = reference(cfg.resolved().trajectory, 6)
    assert reference_problems(ref, limits) == []


def test_fields_of_another_kind_and_derived_fields_that_differ_are_refused():
    with pytest.raises(ValueError, match="trajectory.points_deg: set for trajectory.kind "
                                         "'cubic'; allowed only with kind 'waypoints'"):
        Config.model_validate({"trajectory": {"points_deg": POINTS}})
    with pytest.raises(ValueError, match="trajectory.t_f: 3.0; with kind 'waypoints' it is "
                                         "the reference's own, 2.0"):
        _waypoints(t_f=3.0)
    cfg = _waypoints()
    again = Config.from_toml(cfg.resolved().to_toml())  # what ran, read back, runs
    assert again.resolved().trajectory == cfg.resolved().trajectory


@pytest.mark.parametrize(("trajectory", "expected"), [
    ({"kind": "file"}, "trajectory.file: unset; kind 'file' needs trajectory.file"),
    ({"kind": "waypoints", "times": [0, 0.4, 0.7, 1.5, 1e300], "points_deg": POINTS},
     "allowed: a finite reference"),
    ({"kind": "waypoints", "times": [0, 1], "points_deg": [[0, 0, 0], [1, 1, 1]],
      "velocities_deg_s": [[0, 0, 0], [10, 0, 0]]},
     "trajectory.velocities_deg_s: the last row [10.0, 0.0, 0.0]"),
])
def test_a_reference_that_cannot_run_is_refused_in_one_line(trajectory, expected):
    with pytest.raises(ValueError) as exc:
        Config.model_validate({"trajectory": trajectory})
    lines = adaptarm.config.readable_errors(exc.value)
    assert len(lines) == 1 and expected in lines[0], lines


def test_a_recording_that_ends_in_motion_is_refused_under_an_acceleration_limit(tmp_path):
    t = np.linspace(0, 1, 101)
    q = np.stack([np.rad2deg(0.2 * t)] * 3, 1)  # still moving at its last sample
    path = tmp_path / "moving.csv"
    path.write_text("\ufefft [s],q1 [deg],q2 [deg],q3 [deg]\n" +  # Excel's byte-order mark
                    "".join(f"{a},{b},{c},{d}\n" for a, b, c, d in np.column_stack([t, q])))
    ok = Config.model_validate({"trajectory": {"kind": "file", "file": str(path)}})
    assert ok.resolved().trajectory.t_f == 1.0
    with pytest.raises(ValueError, match="reference rate jumps from 11.4592 deg/s to 0 at "
                                         "t = 1 s"):
        ok.with_changes({"robot.limits.acceleration_deg_s2": 1e4})


def test_a_fragment_merges_its_tables_and_replaces_the_reference(tmp_path):
    from adaptarm.cli.common import load_config

    planar = tmp_path / "planar.toml"
    planar.write_text('[robot]\nmodel = "planar"\nlinks = [{length = 0.5, mass = 1.0}, '
                      '{length = 0.4, mass = 0.5}]\n[trajectory]\nkind = "quintic"\n')
    frag = tmp_path / "frag.toml"
    frag.write_text('[robot.limits]\nvelocity_deg_s = 1000\n[trajectory]\nkind = "fourier"\n'
                    'base_frequency = 1.0\na = [[5], [5]]\n')
    cfg = load_config(planar, None, [], [frag])
    assert cfg.robot.model == "planar" and len(cfg.robot.links) == 2
    assert cfg.robot.limits.velocity_deg_s == 1000 and cfg.trajectory.kind == "fourier"


def test_a_run_that_ends_before_its_reference_moves_says_so():
    cfg = Config.model_validate({"trajectory": {"kind": "waypoints", "times": [1.0, 2.0],
                                                "points_deg": [[0, 30, 20], [5, 0, 0]]},
                                 "simulation": {"duration": 0.5}})
    res = adaptarm.simulate(cfg, lean=True)
    assert any("ends before the reference starts moving (its first time, 1 s)" in w
               for w in res.warnings), res.warnings
    assert not adaptarm.simulate(cfg.with_changes({"simulation.duration": 1.5}),
                                 lean=True).warnings


def test_a_reference_too_large_to_make_names_the_fields_of_its_kind():
    """A subnormal t_f makes the cubic's rate infinite: the line names the fields the
    reference is made of (found by the validation fuzzer, which wants a field named)."""
    with pytest.raises(ValueError) as err:
        adaptarm.load_scenario("paper-5.2").with_changes({"trajectory.t_f": 2.2250738585e-313})
    (line,) = readable_errors(err.value)
    assert line.startswith("trajectory.start_deg, trajectory.goal_deg, trajectory.t_f: "
                           "joint 1's reference rate is inf"), line

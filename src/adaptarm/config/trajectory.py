"""The trajectory section of a run's settings: the reference the arm tracks.

A part of :mod:`adaptarm.config.settings` (same rules: frozen, TOML one to one, every
field's description its unit and range). Five kinds (:class:`~adaptarm.enums.Profile`):
the point-to-point polynomials of the paper (``cubic``, ``quintic``: start, goal,
``t_f``), ``waypoints`` (a C2 piecewise quintic through joint angles at given times),
``file`` (a recorded or planned trajectory, CSV or ``.npz``) and ``fourier`` (Swevers'
finite Fourier series, periodic). How each is built and checked:
:mod:`adaptarm.references`; how the loop evaluates them: :mod:`adaptarm.trajectories`.
"""

from pydantic import Field, field_validator

from adaptarm.config.settings import Frozen
from adaptarm.enums import Profile, StartAcceleration

#: The point-to-point kinds (start, goal, t_f); the others are given by their own fields.
POINT_TO_POINT = ("cubic", "quintic")


class TrajectorySettings(Frozen):
    """The reference: a point-to-point move, waypoints, a file, or a Fourier series."""

    kind: Profile.literal() = Field(
        "cubic", description="'cubic' or 'quintic': a point-to-point polynomial from "
        "start_deg to goal_deg in t_f, zero end velocity, held after; 'waypoints': a C2 "
        "piecewise quintic through points_deg at times (minimum jerk), at rest at both "
        "ends, held after the last time; 'file': the trajectory of trajectory.file, held "
        "after its end; 'fourier': Swevers' finite Fourier series q_i(t) = offset_i + "
        "sum_l a_il/(w l) sin(w l t) - b_il/(w l) cos(w l t), w = 2 pi base_frequency, "
        "periodic.")
    start_deg: float | list[float] | None = Field(
        None, description="Start angles [deg]: one per joint, or a scalar for every "
        "joint; derived when unset: the model's documented pose (paper arm: [0, 30, 20]), "
        "else 0 on every joint (the middle of its limits where 0 is outside them). With "
        "the kinds that are not point-to-point: the reference at t = 0 (leave unset).")
    goal_deg: float | list[float] | None = Field(
        None, description="Goal angles [deg]: one per joint, or a scalar; derived when "
        "unset: the model's documented goal (paper arm: [10, -50, -20]), else the "
        "start + 20 on every joint (- 20 where + would pass its upper limit), clipped "
        "into the joint limits. With the kinds that are not point-to-point: the reference "
        "at t_f (leave unset).")
    t_f: float = Field(
        0.5, gt=0, description="Duration of the move [s], > 0; the metrics 'after t_f' "
        "start there. With 'waypoints' and 'file' it is the last time, with 'fourier' one "
        "period 1 / base_frequency (leave unset).")
    start_acceleration: StartAcceleration.literal() = Field(
        "profile", description="Reference acceleration at t = 0: 'profile', the polynomial's "
        "own (a cubic from rest starts at 6 (goal - start) / t_f^2; the paper's (19) "
        "defines the reference by the polynomial for 0 <= t <= t_f, and the hold after "
        "t_f is taken right-continuously the same way), or 'zero' (replaced by 0 at "
        "t = 0 only; point-to-point kinds). See docs/readings.md.")
    times: list[float] | None = Field(
        None, description="'waypoints': the times of the points [s], at least 2, "
        "increasing, the first >= 0 (the first point is held before it).")
    points_deg: list[list[float]] | None = Field(
        None, description="'waypoints': the joint angles at each time [deg], one list of "
        "n angles per time.")
    velocities_deg_s: list[list[float]] | None = Field(
        None, description="'waypoints', optional: the joint rates at each time [deg/s], "
        "one list of n per time, the last zeros (the last point is held: at rest), the "
        "first too unless the first time is 0; unset: chosen for minimum jerk, zero at "
        "both ends. The acceleration is zero at both ends either way.")
    file: str | None = Field(
        None, description="'file': a CSV with a header row 't [s], q1 [deg], ...' (units "
        "[s]; [deg] or [rad]; rates qd1.. [deg/s] or [rad/s] and accelerations qdd1.. "
        "[deg/s^2] or [rad/s^2] optional, all joints or none; a byte-order mark is "
        "read) or an .npz with arrays t "
        "[s], q [rad] (K, n) and optionally qd [rad/s], qdd [rad/s^2]. Times increasing, "
        "the first >= 0. Without rates: a not-a-knot cubic spline through q; with rates: "
        "a quintic through q and qd (accelerations of minimum jerk, or qdd's). Held at "
        "its last sample, at rest: a recording that ends in motion jumps to rest there "
        "(refused under an acceleration limit). A relative path is read from the config "
        "file's folder.")
    base_frequency: float | None = Field(
        None, gt=0, description="'fourier': the base frequency f [Hz], > 0; the period is "
        "1 / f.")
    a: list[list[float]] | None = Field(
        None, description="'fourier': sine coefficients a_il [deg/s], one list per joint, "
        "one entry per harmonic l = 1..H (the same H for every joint).")
    b: list[list[float]] | None = Field(
        None, description="'fourier': cosine coefficients b_il [deg/s], as a; unset: "
        "zeros.")
    offset_deg: float | list[float] | None = Field(
        None, description="'fourier': the offsets q_i0 [deg], a scalar or one per joint; "
        "unset: 0.")

    @field_validator("file")
    @classmethod
    def _absolute(cls, path: str | None) -> str | None:
        """A relative path made absolute against the working directory, once."""
        from pathlib import Path

        return str(Path(path).resolve()) if path and not Path(path).is_absolute() else path

    @property
    def point_to_point(self) -> bool:
        """Whether the reference is the paper's start-goal polynomial."""
        return self.kind in POINT_TO_POINT

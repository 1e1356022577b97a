"""Every serial arm of example-robot-data, from the config a user writes: right and tracking.

The arms and tolerances are :mod:`adaptarm.experiments.catalog`'s (docs/robots.md is
written from the same). Each arm runs with every default (the error-controlled plant);
its plant must agree with SciPy's DOP853 at rtol 1e-10 on Pinocchio's ABA on every
interval checked, and the controller must track (or, where the catalog says the control
law stalls, still not track: a finding kept in view). The everyday set checks a stiff
arm (Unitree Z1: Coulomb friction on light links), a plain one (UR5) and one selected
inside a mobile manipulator (TIAGo Pro's left arm); the slow set all.
"""

import pytest

from adaptarm.experiments.catalog import ARMS, REPLAY_Q, REPLAY_QD, TRACKING, check_arm

BY_LABEL = {arm.label: arm for arm in ARMS}


#: The intervals replayed: the first ten, then every 60th (28 in a 1 s run).
SAMPLES = list(range(10)) + list(range(10, 1660, 60))


def _check(arm, samples=SAMPLES):
    row = check_arm(arm, samples=samples, timing=False)
    assert row["status"] == "ok", (arm.label, row)
    assert row["replay_q"] < REPLAY_Q and row["replay_qd"] < REPLAY_QD, (arm.label, row)
    if arm.stalls:  # a finding of the control law, kept honest: it must still be so
        assert row["rms_after_tf"] > TRACKING, (arm.label, row)
    else:
        assert row["rms_after_tf"] < TRACKING, (arm.label, row)
    return row


@pytest.mark.parametrize("label", ["Unitree Z1", "UR5", "TIAGo Pro left arm"])
def test_a_stiff_a_plain_and_a_selected_arm_are_right_by_default(label):
    row = _check(BY_LABEL[label])
    if label == "UR5":
        assert row["implicit_fraction"] == 0.0 and row["evals_per_sample"] < 8
    else:  # stiff: the implicit method takes over near rest
        assert row["implicit_fraction"] > 0.2


@pytest.mark.slow
@pytest.mark.parametrize("label", list(BY_LABEL))
def test_every_arm_of_example_robot_data_is_right_by_default(label):
    _check(BY_LABEL[label])

"""Adaptive sampling laws: hand computations, bounds as properties, the laws command."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import adaptarm
from adaptarm.control import sampling as sm
from adaptarm.enums import Law, Schedule

T0, TMIN, TMAX = 6e-4, 5e-4, 7e-4
LAW = {law.label: int(law) for law in Law}
ADAPTIVE = [law.label for law in Law if law not in (Law.CONSTANT, Law.SEQUENCE)]


@pytest.mark.parametrize("law,c,t_prev,d,dd,expected", [
    ("eq14", 1.0, 6e-4, 2e-5, 0.0, 1.0 * 6e-4 / (2e-5 / 6e-4)),
    ("law1", 2.0, 6e-4, 3e-4, 0.0, 7e-4 * 6e-4**2 / (2.0 * 9e-8 + 6e-4**2)),
    ("law2", 0.5, 6e-4, -4e-5, 0.0, 0.5 * 6e-4 / 4e-5),
    ("law3", 1.0, 6e-4, 1e-3, 0.0, 6e-4 ** (2 / 3) / 1e-3 ** (2 / 3)),
    ("law4", 1e-2, 6e-4, 5e-6, 0.0, 7e-4 - 1e-2 * 5e-6 / 6e-4),
    ("law5", 3.0, 6e-4, 1e-4, 0.0, 7e-4 * 6e-4 / (3.0 * 1e-4 + 6e-4)),
    ("law6", 1e-3, 6e-4, 2.0, 0.0, math.sqrt(1e-3 * 6e-4 / 2.0)),
    ("second-difference", 1e-5, 6e-4, 1e-5, -3e-5, 1e-5 * 6e-4 / (1e-5 + 2.0 * 3e-5)),
])
def test_law_raw_hand_computed(law, c, t_prev, d, dd, expected):
    beta = 2.0
    assert sm.law_raw(LAW[law], c, beta, t_prev, d, dd, T0, TMAX) == pytest.approx(
        expected, rel=1e-13)


@pytest.mark.parametrize("law", ["eq14", "law2", "law3", "law6", "second-difference"])
def test_zero_difference_gives_t_max(law):
    assert sm.law_raw(LAW[law], 1.0, 0.0, T0, 0.0, 0.0, T0, TMAX) == TMAX


@pytest.mark.parametrize("law", ADAPTIVE)
def test_nan_gives_t0_and_huge_gives_t_min(law):
    raw = sm.law_raw(LAW[law], 1.0, 1.0, T0, np.nan, 0.0, T0, TMAX)
    assert sm.next_period(raw, 0.1, T0, TMIN, TMAX, Schedule.NONE, 1.0, 1.0) == T0
    for huge in (1e300, np.inf, -np.inf):
        raw = sm.law_raw(LAW[law], 1.0, 1.0, T0, huge, huge, T0, TMAX)
        period = sm.next_period(raw, 0.1, T0, TMIN, TMAX, Schedule.NONE, 1.0, 1.0)
        assert period == TMIN, (law, huge)


def test_schedules():
    # shrink: band closes on T0
    assert sm.next_period(1.0, 0.0, T0, TMIN, TMAX, Schedule.SHRINK, 0.1, 0.0) == TMAX
    late = sm.next_period(1.0, 5.0, T0, TMIN, TMAX, Schedule.SHRINK, 0.1, 0.0)
    assert late == pytest.approx(T0 + (TMAX - T0) * math.exp(-50.0))
    assert sm.next_period(0.0, 0.1, T0, TMIN, TMAX, Schedule.SHRINK, 0.1, 0.0) == pytest.approx(
        T0 - (T0 - TMIN) * math.exp(-1.0))
    # converge: saturated value pulled towards T0
    assert sm.next_period(0.0, 0.2, T0, TMIN, TMAX, Schedule.CONVERGE, 0.1, 0.0) == pytest.approx(
        T0 + (TMIN - T0) * math.exp(-2.0))
    # stop: T0 from t_s on
    assert sm.next_period(0.0, 0.49, T0, TMIN, TMAX, Schedule.STOP, 0.1, 0.5) == TMIN
    assert sm.next_period(0.0, 0.5, T0, TMIN, TMAX, Schedule.STOP, 0.1, 0.5) == T0


def test_driving_error():
    e = np.array([0.1, -0.2, 0.3])
    assert sm.driving_error(e, 2, 1.0) == 0.3
    assert sm.driving_error(e, 2, 180 / np.pi) == pytest.approx(np.rad2deg(0.3))
    assert sm.driving_error(e, -1, 1.0) == pytest.approx(np.linalg.norm(e))


FLOATS = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                   st.sampled_from([0.0, -0.0, 1e-300, 1e300]))


@pytest.mark.slow
@settings(max_examples=2000, deadline=None)
@given(law=st.sampled_from(ADAPTIVE), d=FLOATS, dd=FLOATS,
       c=st.floats(1e-12, 1e12), beta=st.floats(0, 1e6),
       t_min=st.floats(1e-5, 1e-2), width=st.floats(0, 1e-2), frac=st.floats(0, 1),
       schedule=st.sampled_from(list(Schedule)), t=st.floats(0, 100), tau=st.floats(1e-3, 10))
def test_period_always_in_band(law, d, dd, c, beta, t_min, width, frac, schedule, t, tau):
    t_max = t_min + width
    t_0 = t_min + frac * width
    t_prev = t_min + 0.5 * width
    raw = sm.law_raw(LAW[law], c, beta, t_prev, d, dd, t_0, t_max)
    period = sm.next_period(raw, t, t_0, t_min, t_max, schedule, tau, 1.0)
    assert t_min <= period <= t_max


@settings(max_examples=40, deadline=None)
@given(law=st.sampled_from(ADAPTIVE), c=st.floats(1e-8, 10),
       unit=st.sampled_from(["rad", "deg"]), error=st.sampled_from(["joint", "norm"]),
       joint=st.integers(1, 3), schedule=st.sampled_from(["none", "shrink", "converge", "stop"]))
def test_closed_loop_periods_in_band(law, c, unit, error, joint, schedule):
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({
        "sampling.law": law, "sampling.c": c, "sampling.error_unit": unit,
        "sampling.error": error, "sampling.joint": joint, "sampling.schedule": schedule,
        "sampling.schedule_tau": 0.02, "sampling.stop_time": 0.03,
        "simulation.duration": 0.06})
    a = adaptarm.simulate(cfg).arrays
    assert np.all((a["period"] >= TMIN) & (a["period"] <= TMAX))
    np.testing.assert_allclose(np.diff(a["t"]), a["period"][:-1], rtol=0, atol=1e-15)
    assert a["period"][0] == T0


def test_period_law_raw_recorded_and_saturated():
    a = adaptarm.simulate(adaptarm.load_scenario("paper-5.2")).arrays
    raw, period = a["period_law_raw"], a["period"]
    assert raw[0] == T0
    np.testing.assert_array_equal(period[1:], np.clip(raw[1:], TMIN, TMAX))
    assert np.mean(raw > TMAX) > 0.99  # the paper's Law 2, C = 1: at T_max (docs/results.md)


def test_scenarios_of_the_six_laws_run():
    for i in range(1, 7):
        cfg = adaptarm.load_scenario(f"paper-5.2-law{i}").with_changes(
            {"simulation.duration": 0.05})
        assert cfg.sampling.law == f"law{i}"
        assert adaptarm.simulate(cfg).status == "ok"


def test_compare_laws_table():
    from adaptarm.experiments.laws import LAW_ORDER, compare_laws

    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.05})
    rows = compare_laws(cfg)
    assert [r["law"] for r in rows] == list(LAW_ORDER)
    for r in rows:
        assert 0 <= r["frac_t_min"] <= 1 and 0 <= r["frac_t_max"] <= 1
        assert np.isfinite(r["ise"]) and r["samples"] > 0
    const = rows[0]
    assert const["frac_t_min"] == 0 and const["frac_t_max"] == 0


def test_invalid_band_rejected():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="sampling.t0"):
        adaptarm.Config.model_validate({"sampling": {"law": "law2", "t0": 1e-3}})
    with pytest.raises(ValidationError, match="sampling.joint"):
        adaptarm.Config.model_validate({"sampling": {"law": "law2", "joint": 4}})
    adaptarm.Config.model_validate({"sampling": {"law": "constant", "t0": 1e-3}})

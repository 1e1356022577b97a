"""The supervisor: each piece against hand computations, and its bounds as properties."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import adaptarm
from adaptarm.control import supervisor as sv
from adaptarm.enums import Choice, LambdaBound, Prediction, Rule, Supervised, TraceGuard

LITERAL, MEMORY = Rule.LITERAL, Rule.DIRECTION_MEMORY

# ---------------------------------------------------------------- error prediction


def _predict(mode, times, values, t_next):
    out = np.empty(np.asarray(values[0]).shape[0])
    sv.extrapolate(mode, times[0], times[1], times[2], np.asarray(values[0], float),
                   np.asarray(values[1], float), np.asarray(values[2], float), 3, t_next, out,
                   out.shape[0])
    return out


@pytest.mark.parametrize("times", [(0.0, 1.0, 2.0, 3.0), (0.0, 0.5, 1.3, 2.0),
                                   (1e-3, 1.5e-3, 2.2e-3, 2.8e-3)], ids=["uniform", "var", "ms"])
def test_quadratic_prediction_exact_to_degree_two(times):
    rng = np.random.default_rng(0)
    for _ in range(100):
        a, b, c = rng.normal(size=(3, 2))
        f = [a + b * t + c * t * t for t in times]
        got = _predict(Prediction.QUADRATIC, times[:3], f[:3], times[3])
        np.testing.assert_allclose(got, f[3], rtol=1e-12, atol=1e-12 * np.abs(f).max())


@pytest.mark.parametrize("times", [(0.0, 1.0, 2.0, 3.0), (0.0, 0.5, 1.3, 2.0)],
                         ids=["uniform", "var"])
def test_paper_prediction_first_order(times):
    """Exact for lines; on a + b t + c t^2 the error is -c h (t_k - t_{k-1})."""
    rng = np.random.default_rng(1)
    t0, t1, t2, t3 = times
    for _ in range(100):
        a, b, c = rng.normal(size=3)
        lin = [np.array([a + b * t]) for t in times]
        np.testing.assert_allclose(_predict(Prediction.PAPER, times[:3], lin[:3], t3), lin[3],
                                   atol=1e-12)
        quad = [np.array([a + b * t + c * t * t]) for t in times]
        err = _predict(Prediction.PAPER, times[:3], quad[:3], t3) - quad[3]
        np.testing.assert_allclose(err, -c * (t3 - t2) * (t2 - t1), atol=1e-12)


def test_paper_prediction_uniform_formula():
    """On uniform times: f_k + (f_k - f_{k-1}) + (f_k - 2 f_{k-1} + f_{k-2}) / 2."""
    f0, f1, f2 = 0.3, -0.7, 1.9
    got = _predict(Prediction.PAPER, (0.0, 0.6e-3, 1.2e-3), [[f0], [f1], [f2]], 1.8e-3)[0]
    assert got == pytest.approx(f2 + (f2 - f1) + 0.5 * (f2 - 2 * f1 + f0), rel=1e-12)
    got = _predict(Prediction.QUADRATIC, (0.0, 0.6e-3, 1.2e-3), [[f0], [f1], [f2]], 1.8e-3)[0]
    assert got == pytest.approx(3 * f2 - 3 * f1 + f0, rel=1e-12)


# ---------------------------------------------------------------- loss


def test_loss_hand_computed():
    """N1 = 2, N2 = 1, sigma = 0.5, uniform T = 1 on 2 joints."""
    e = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0], [3.0, 0.0]])  # E_{k-3} .. E_k
    t = np.array([0.0, 1.0, 2.0, 3.0])
    qc = np.diag([1.0, 2.0])
    qp = np.diag([3.0, 4.0])
    j, jp = sv.loss(e, t, 4, 2, 1, 0.5, qc, qp, True, True, Prediction.QUADRATIC, 1.0,
                    np.empty((4, 2)))
    e_next = 3 * e[3] - 3 * e[2] + e[1]  # quadratic extrapolation: [4, -1]
    expected_pred = 0.5 * (3 * e_next[0] ** 2 + 4 * e_next[1] ** 2)
    expected = (3 * 9 + 0)  # E_k with Q_p
    expected += 0.5 * (1 * 4 + 2 * 1) + 0.25 * (1 * 1 + 2 * 4)  # E_{k-1}, E_{k-2} with Q_c
    assert jp == pytest.approx(expected_pred)
    assert j == pytest.approx(expected + expected_pred)


def test_loss_horizon_cut_at_start():
    e = np.zeros((4, 1))
    e[-1] = 2.0
    e[-2] = 1.0
    j, jp = sv.loss(e, np.arange(4.0), 2, 3, 0, 0.5, np.eye(1), np.eye(1), True, True,
                    Prediction.PAPER, 1.0,
                    np.empty((4, 1)))
    assert j == pytest.approx(4.0 + 0.5 * 1.0) and jp == 0.0


# ---------------------------------------------------------------- rho rule

DR = 0.1


@pytest.mark.parametrize("j,j_prev,g,expected", [
    (0.5, 1.0, 10.0, 2.1),    # loss fell: floor(-0.5) = -1, repeat the last move (+)
    (2.5, 1.0, 10.0, 1.9),    # loss rose 150 %: floor = 1, reverse by 1 step
    (4.2, 1.0, 10.0, 1.7),    # rose 320 %: floor = 3, reverse by 3 steps
    (4.2, 1.0, 0.25, 1.975),  # ... capped at g_k = 0.25 steps
    (1.5, 1.0, 10.0, 2.0),    # rose 50 %: floor = 0, no move -> the freeze begins
    (1.0, 0.0, 0.5, 1.95),    # J_{k-1} = 0 and J_k > 0: a rise, capped at g_k
])
def test_literal_rule_hand_computed(j, j_prev, g, expected):
    # last move was + (rho went 1.9 -> 2.0)
    rho, _ = sv.rho_step(LITERAL, 2.0, 1.9, 1.0, j, j_prev, g, DR, 1e-6)
    assert rho == pytest.approx(expected, abs=1e-12)


def test_literal_rule_freezes_for_ever():
    """Once rho_k = rho_{k-1}, sign(0) = 0 stops every later move, whatever J does."""
    rho1, rho2 = 2.0, 1.9
    rho, _ = sv.rho_step(LITERAL, rho1, rho2, 1.0, 1.5, 1.0, 10.0, DR, 0.0)  # +50 %: floor 0
    assert rho == rho1
    rho2, rho1 = rho1, rho
    for j, j_prev in [(0.1, 1.5), (100.0, 0.1), (0.5, 100.0), (7.0, 0.5)]:
        new, _ = sv.rho_step(LITERAL, rho1, rho2, 1.0, j, j_prev, 10.0, DR, 0.0)
        assert new == rho1
        rho2, rho1 = rho1, new


def test_direction_memory_moves_again_after_loss_increase():
    """The same sequence that froze the literal rule: direction-memory reverses and goes on."""
    rho1, rho2, direction = 2.0, 1.9, 1.0
    rho, direction = sv.rho_step(MEMORY, rho1, rho2, direction, 1.5, 1.0, 10.0, DR, 1e-6)
    assert rho == pytest.approx(1.9) and direction == -1.0  # rise -> reversed
    rho, direction = sv.rho_step(MEMORY, rho, rho1, direction, 0.1, 1.5, 10.0, DR, 1e-6)
    assert rho == pytest.approx(1.8) and direction == -1.0  # fall -> kept
    rho, direction = sv.rho_step(MEMORY, rho, 1.9, direction, 0.1, 0.1, 10.0, DR, 1e-6)
    assert rho == pytest.approx(1.8)  # flat -> hold, direction remembered
    rho, direction = sv.rho_step(MEMORY, rho, 1.8, direction, 0.05, 0.1, 10.0, DR, 1e-6)
    assert rho == pytest.approx(1.7) and direction == -1.0  # moves again after the hold
    rho, direction = sv.rho_step(MEMORY, rho, 1.8, direction, 0.5, 0.05, 10.0, DR, 1e-6)
    assert rho == pytest.approx(1.7 + 9 * DR) and direction == 1.0  # +900 %: 9 steps


def test_freeze_and_motion_in_a_full_run():
    base = adaptarm.load_scenario("paper-5.1")
    lit = adaptarm.simulate(base.with_changes({"supervisor.rule": "literal"})).arrays
    dm = adaptarm.simulate(base.with_changes({"supervisor.rule": "direction-memory"})).arrays
    moves = np.nonzero(lit["supervisor_action"])[0]
    frozen_from = moves.max() + 1
    assert frozen_from < 20 and np.all(lit["rho"][frozen_from:] == lit["rho"][frozen_from])
    assert np.count_nonzero(dm["supervisor_action"][frozen_from:]) > 1000


# ---------------------------------------------------------------- free parameters


def _settings(**kw):
    from adaptarm.structures import SupervisorModel

    d = dict(parameter=Supervised.C, active=True, n1=1, n2=0, sigma=0.5, q_c=np.eye(3),
             q_p=np.eye(3), q_c_diagonal=True, q_p_diagonal=True,
             prediction=Prediction.PAPER, rule=Rule.DIRECTION_MEMORY,
             rise_tol=1e-6, rho0=2.0, delta_rho=0.1, k_bound=10.0, c_bar=5.0, c_min=5.0,
             c_max=5e7, c0=5e6, lam0=1.0, gamma0=1.0, lam_bar=0.5, lam_min=0.01,
             lam_max=0.99, delta=0.01, trace_bound=4e4, trace_guard=TraceGuard.SCALE,
             gamma_bar=0.5, gamma_min=0.05, gamma_max=1.95, g_offset=5.0,
             lam_bound=LambdaBound.CLOSED)
    d.update(kw)
    return SupervisorModel(**{k: int(v) if isinstance(v, Choice) else v for k, v in d.items()})


def test_free_parameters_hand_computed():
    s = _settings()
    assert sv.free_parameters(Supervised.C, 2.0, 100.0, 0.0, s) == (205.0, 1.0, 1.0)
    assert sv.free_parameters(Supervised.C, -3.0, 100.0, 0.0, s)[0] == 5.0  # clipped at c_min
    assert sv.free_parameters(Supervised.C, 1e9, 100.0, 0.0, s)[0] == 5e7  # clipped at c_max
    c, lam, gamma = sv.free_parameters(Supervised.LAMBDA, 0.9, 1e5, 0.5, s)
    assert lam == pytest.approx(0.95)
    assert c == pytest.approx(0.95 * 1e5 / (4e4 * (1 - 0.95 - 0.01)))
    c, lam, _ = sv.free_parameters(Supervised.LAMBDA, 5.0, 1e5, 0.5, s)
    assert lam == 0.99 and c == 5e7  # at lambda_max the trace rule's gap is 0 -> c_max
    # the half-open domain [delta, 1 - delta): the move that reaches the top is not taken
    op = _settings(lam_bound=LambdaBound.OPEN)
    c, lam, _ = sv.free_parameters(Supervised.LAMBDA, 5.0, 1e6, 0.5, op)
    assert lam == 0.5 and c == pytest.approx(0.5 * 1e6 / (4e4 * (1 - 0.5 - 0.01)))
    c, lam, _ = sv.free_parameters(Supervised.LAMBDA, 0.0, 1e5, 0.99, op._replace(lam_bar=0.99))
    assert 0.99 - 1e-15 < lam < 0.99 and c == 5e7  # just below the top: a finite c_k, clipped
    assert sv.free_parameters(Supervised.LAMBDA, 0.9, 1e5, 0.5, op) == sv.free_parameters(
        Supervised.LAMBDA, 0.9, 1e5, 0.5, s)  # inside the domain the two readings agree
    _, _, gamma = sv.free_parameters(Supervised.GAMMA, 0.5, 1e5, 1.2, s)
    assert gamma == pytest.approx(1.1)
    assert sv.free_parameters(Supervised.GAMMA, 5.0, 1e5, 1.2, s)[2] == 1.95


def test_trace_guard():
    f = np.diag([3.0, 2.0])
    assert not sv.trace_guard(f, 5.0) and f[0, 0] == 3.0
    assert sv.trace_guard(f, 4.0)
    assert np.trace(f) == pytest.approx(4.0) and f[0, 0] == pytest.approx(2.4)


# ---------------------------------------------------------------- properties

LOSSES = st.lists(st.one_of(st.floats(0, 1e6), st.sampled_from([0.0, 1e-300, 1e300])),
                  min_size=2, max_size=60)


@settings(max_examples=300, deadline=None)
@given(losses=LOSSES, rule=st.sampled_from(list(Rule)),
       mode=st.sampled_from([Supervised.C, Supervised.LAMBDA, Supervised.GAMMA]),
       nrms=st.lists(st.floats(0, 1e12), min_size=60, max_size=60),
       oscillate=st.booleans(), rho0=st.floats(-10, 10), drho=st.floats(1e-4, 1.0))
def test_bounds_hold_for_any_loss_sequence(losses, rule, mode, nrms, oscillate, rho0, drho):
    """Whatever the loss does (oscillating, zero, huge), c, lambda, gamma stay in bounds."""
    s = _settings(parameter=mode, rho0=rho0, delta_rho=drho)
    if oscillate:
        losses = [v if i % 2 else 10 * v + 1 for i, v in enumerate(losses)]
    rho1, rho2, direction, prev = rho0, rho0 - drho, 1.0, 0.5
    for k in range(1, len(losses)):
        g = (10.0 - 5.0) / (max(nrms[k], 1e-300) * drho)
        rho, direction = sv.rho_step(rule, rho1, rho2, direction, losses[k], losses[k - 1],
                                     g, drho, 1e-6)
        assert np.isfinite(rho)
        c, lam, gamma = sv.free_parameters(mode, rho, nrms[k], prev, s)
        assert 5.0 <= c <= 5e7
        assert 0.01 <= lam <= 1.0 and (mode != Supervised.LAMBDA or lam <= 0.99)
        assert 0.05 <= gamma <= 1.95
        prev = lam if mode == Supervised.LAMBDA else gamma
        rho2, rho1 = rho1, rho


@st.composite
def supervised_configs(draw):
    parameter = draw(st.sampled_from(["c", "lambda", "gamma"]))
    c_min = draw(st.floats(0.1, 100))
    c_max = c_min * draw(st.floats(2, 1e8))
    delta = draw(st.floats(0.001, 0.2))
    lam_min = draw(st.floats(delta, 0.9))
    lam_max = draw(st.floats(lam_min + 0.01, 1.0))
    gamma_min = draw(st.floats(0.01, 1.0))
    gamma_max = draw(st.floats(gamma_min + 0.01, 1.99))
    kv = draw(st.floats(2.0, 100.0))  # low damping: oscillating errors and losses
    lam_bar = draw(st.floats(0.01, 1.0))
    changes = {
        "supervisor.parameter": parameter,
        "supervisor.n1": draw(st.integers(0, 6)), "supervisor.n2": draw(st.integers(0, 4)),
        "supervisor.sigma": draw(st.floats(0.05, 1.0)),
        "supervisor.rule": draw(st.sampled_from(["literal", "direction-memory"])),
        "supervisor.prediction": draw(st.sampled_from(["paper", "quadratic"])),
        "supervisor.rho0": draw(st.floats(-5, 5)),
        "supervisor.delta_rho": draw(st.floats(1e-3, 1.0)),
        "supervisor.c_min": c_min, "supervisor.c_max": c_max,
        "supervisor.c_bar": c_min, "supervisor.k_bound": max(c_min, lam_bar) * 2,
        "supervisor.delta": delta, "supervisor.lam_min": lam_min,
        "supervisor.lam_max": lam_max, "supervisor.lam_bar": lam_bar,
        "supervisor.gamma_min": gamma_min, "supervisor.gamma_max": gamma_max,
        "supervisor.gamma_bar": draw(st.floats(0.01, 1.5)),
        "supervisor.trace_guard": "scale",
        "estimator.c0": float(np.sqrt(c_min * c_max)),
        "estimator.lam": lam_max if parameter == "lambda" else 1.0,
        "estimator.gamma": gamma_min if parameter == "gamma" else 1.0,
        "estimator.f0": draw(st.floats(1.0, 1e5)),
        "controller.kp": [400.0] * 3, "controller.kv": [kv] * 3,
        "simulation.duration": 0.03, "simulation.record_covariance": True,
    }
    return changes


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(changes=supervised_configs())
def test_bounds_hold_in_closed_loop(changes):
    base = adaptarm.load_scenario("paper-5.2-fixed-period")
    cfg = base.with_changes(changes)
    res = adaptarm.simulate(cfg)
    a = res.arrays
    sup = cfg.supervisor
    lo, hi = sup.bounds()
    assert np.all((a["c"] >= sup.c_min) & (a["c"] <= sup.c_max))
    assert np.all((a["lam"] >= (lo if sup.parameter == "lambda" else 0)) & (a["lam"] <= hi if
                  sup.parameter == "lambda" else a["lam"] <= 1.0))
    assert np.all((a["gamma"] > 0) & (a["gamma"] < 2))
    if sup.parameter == "gamma":
        assert np.all((a["gamma"] >= sup.gamma_min) & (a["gamma"] <= sup.gamma_max))
    ok = np.all(np.isfinite(a["f"]), axis=(1, 2))
    assert np.linalg.eigvalsh(a["f"][ok]).min() > 0
    if sup.parameter == "lambda" and sup.active:  # the bound is the supervisor's claim
        t_r = np.trace(np.asarray(cfg.estimator.f0) * np.eye(4))
        assert np.all(a["trace_f"] <= t_r * (1 + 1e-12))


def test_trace_rule_alone_can_exceed_the_bound():
    """Remark 4's c_k rule without the guard: measured, not assumed (see docs/results.md)."""
    cfg = adaptarm.load_scenario("paper-5.2-lambda").with_changes(
        {"supervisor.trace_guard": "none", "supervisor.lam_bar": 0.5, "supervisor.rho0": 0.0})
    a = adaptarm.simulate(cfg).arrays
    assert a["trace_f"].max() > 4e4  # lambda pinned at 0.5: F / lambda outgrows T_r
    guarded = adaptarm.simulate(cfg.with_changes({"supervisor.trace_guard": "scale"})).arrays
    assert guarded["trace_f"].max() <= 4e4 * (1 + 1e-12)
    assert guarded["trace_guard"].sum() > 0


def test_unsupervised_records_constant_free_parameters():
    a = adaptarm.simulate(adaptarm.load_scenario("paper-5.2-unsupervised")).arrays
    assert np.all(a["c"] == 5e6) and np.all(a["lam"] == 1.0) and np.all(a["gamma"] == 1.0)
    assert np.all(a["supervisor_action"] == 0) and np.all(a["rho"] == a["rho"][0])
    assert np.all(a["loss"] >= 0)


@pytest.mark.parametrize("parameter", ["c", "lambda", "gamma"])
def test_bounds_hold_while_the_loss_oscillates(parameter):
    """Underdamped outer loop (Kp = 1e4, Kv = 3, 16 Hz): the loss swings all run long."""
    cfg = adaptarm.load_scenario("paper-5.2-lambda" if parameter == "lambda" else
                                 "paper-5.2-fixed-period").with_changes(
        {"supervisor.parameter": parameter, "controller.kp": [1e4] * 3,
         "controller.kv": [3.0] * 3, "estimator.gamma": 1.0, "simulation.duration": 1.0})
    a = adaptarm.simulate(cfg).arrays
    swings = np.count_nonzero(np.diff(np.sign(np.diff(a["loss"]))))
    assert swings > 50
    sup = cfg.supervisor
    lo, hi = sup.bounds()
    assert np.all((a["c"] >= sup.c_min) & (a["c"] <= sup.c_max))
    assert np.all((a["gamma"] >= sup.gamma_min) & (a["gamma"] <= sup.gamma_max))
    if parameter == "lambda":
        assert np.all((a["lam"] >= lo) & (a["lam"] <= hi))
        assert a["trace_f"].max() <= 4e4 * (1 + 1e-12)


def test_the_diagonal_quadratic_form_equals_the_full_sum_bit_for_bit():
    """A diagonal weight's e^T Q e skips the off-diagonal zeros: the full (i, j) sum's
    number for finite errors (zeros, signs, tiny and huge ones included)."""
    from adaptarm.control.supervisor import is_diagonal, quad_form

    rng = np.random.default_rng(3)
    for _ in range(2000):
        n = int(rng.integers(1, 8))
        q = np.diag(rng.normal(size=n) * 10.0 ** rng.integers(-3, 4, n))
        e = rng.normal(size=n) * 10.0 ** rng.integers(-150, 150, n)
        e[rng.random(n) < 0.2] = rng.choice([0.0, -0.0])
        assert is_diagonal(q)
        full = quad_form(e, q, False, n)
        got = quad_form(e, q, True, n)
        assert got == full or (np.isnan(got) and np.isnan(full))
        assert np.signbit(got) == np.signbit(full)
        if n > 1:
            q[0, n - 1] = 1e-300
            assert not is_diagonal(q)

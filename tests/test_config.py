import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

import adaptarm
from adaptarm.config import Config, format_validation_error


def test_scenarios_listed_and_load():
    names = adaptarm.scenarios()
    assert {"paper-5.1-unsupervised", "paper-5.2-unsupervised"} <= set(names)
    for name in names:
        cfg = adaptarm.load_scenario(name)
        assert cfg.name == name


def test_toml_round_trip():
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised")
    assert Config.from_toml(cfg.to_toml()) == cfg


def test_with_changes_returns_validated_copy():
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised")
    new = cfg.with_changes({"estimator.c0": 1e3, "simulation.duration": 0.2})
    assert new.estimator.c0 == 1e3 and new.simulation.duration == 0.2
    assert cfg.estimator.c0 == 5e6  # frozen original untouched
    with pytest.raises(ValueError, match="no such config field"):
        cfg.with_changes({"estimator.nope": 1})
    with pytest.raises(ValueError, match="no such config section"):
        cfg.with_changes({"nope.c0": 1})
    with pytest.raises(ValidationError):
        cfg.with_changes({"estimator.lam": 1.5})


def test_frozen():
    cfg = Config()
    with pytest.raises(ValidationError):
        cfg.estimator.c0 = 1.0


@pytest.mark.parametrize("changes,field", [
    ({"estimator": {"c0": 0}}, "estimator.c0"),
    ({"estimator": {"lam": 0}}, "estimator.lam"),
    ({"estimator": {"p0": [1, 2]}}, "estimator.p0"),
    ({"estimator": {"f0": [[1, 2], [3, 4]]}}, "estimator.f0"),
    ({"estimator": {"f0": -1.0}}, "estimator.f0"),
    ({"estimator": {"bogus": 1}}, "estimator.bogus"),
    ({"robot": {"unknown": ["m1", "x"]}}, "robot.unknown"),
    ({"robot": {"model": "scara"}}, "robot.model"),
    ({"controller": {"kp": [1, 2]}}, "controller.kp"),
    ({"controller": {"kv": [1, -2, 3]}}, "controller.kv"),
    ({"sampling": {"law": "sequence"}}, "sampling.periods"),
    ({"sampling": {"t0": 0}}, "sampling.t0"),
    ({"sampling": {"t_min": 1e-320}}, "sampling.t_min"),  # a denormal: duration/T = inf
    ({"sampling": {"law": "sequence", "periods": [5e-4, 1e-9]}}, "sampling.periods"),
    ({"simulation": {"substeps": 0}}, "simulation.substeps"),
    ({"trajectory": {"t_f": -1}}, "trajectory.t_f"),
    ({"robot": {"true_values": {"m1": -1.0}}}, "robot.true_values"),
    ({"robot": {"true_values": {"v2": -0.1}}}, "robot.true_values"),
    ({"robot": {"events": [{"time": 0.1, "true_values": {"m_payload": 1.0}},
                           {"time": 0.2, "true_values": {"m_payload": -0.5}}]}},
     "robot.events.1.true_values"),
])
def test_errors_name_the_field(changes, field):
    with pytest.raises(ValidationError) as exc:
        Config.model_validate(changes)
    text = "\n".join(format_validation_error(exc.value))
    assert field in text, text


def test_planar_robot_config_runs():
    cfg = Config.model_validate({
        "name": "two-link",
        "robot": {"model": "planar", "links": [
            {"length": 0.4, "mass": 2.0, "com": 0.2, "inertia": 0.03, "viscous": 0.2},
            {"length": 0.3, "mass": 1.0, "com": 0.15, "inertia": 0.01, "viscous": 0.2}],
            "unknown": ["m1", "m2", "I2"]},
        "trajectory": {"start_deg": [0, 0], "goal_deg": [30, -20]},
        "controller": {"kp": [100, 100], "kv": [20, 20]},
        "estimator": {"p0": [1.0, 2.0, 0.05], "c0": 1e2},
        # interpreted (bit for bit the compiled loop, tests/test_engine.py): a 2-link
        # loop compiled only for this test cost 3.5 min of the suite
        "simulation": {"duration": 0.3, "engine": "python"}})
    # so fast an estimator (c0 = 100) drives M_hat indefinite at once: the run says so
    res = adaptarm.simulate(cfg)
    assert res.status.startswith("diverged: M_hat(q)")
    # with the estimates projected onto positive masses and inertia it runs
    res = adaptarm.simulate(cfg.with_changes({"estimator.p_min": [0.1, 0.1, 1e-3]}))
    assert res.status == "ok"
    assert np.all(res.arrays["p_hat"] >= [0.1, 0.1, 1e-3])
    assert res.arrays["q"].shape[1] == 2 and res.arrays["p_hat"].shape[1] == 3
    assert np.all(np.isfinite(res.arrays["tau"]))


def _links(*links):
    return {"robot": {"model": "planar", "links": [dict(zip(("length", "mass", "com", "inertia"),
                                                            lk, strict=False)) for lk in links]}}


def _refusal(data) -> list[str]:
    with pytest.raises(ValidationError) as exc:
        Config.model_validate(data)
    return format_validation_error(exc.value)


def test_the_issues_arm_with_masses_at_the_joints_is_refused_in_one_line():
    """Two links with com = 0 and inertia = 0 (the old defaults): link 2 turns moving
    nothing. One line naming the field, before any work; the paper's point masses at
    the links' tips, a rotor and uniform rods are physical."""
    lines = _refusal(_links((0.4, 2.0, 0.0, 0.0), (0.3, 1.0, 0.0, 0.0)))
    assert len(lines) == 1, lines
    assert lines[0].startswith("robot.links.1.inertia: 0 with its mass at its joint (com 0)")
    assert "M(q) is singular at every pose; allowed: inertia > 0" in lines[0]
    Config.model_validate(_links((0.5, 4.6, 0.5, 0.0), (0.5, 3.3, 0.5, 0.0), (0.3, 0.0, 0.0,
                                                                             0.1)))
    Config.model_validate(_links((0.4, 2.0), (0.3, 1.0)))


@pytest.mark.parametrize("data,starts", [
    # massless, inertia-free last link
    (_links((0.4, 2.0), (0.3, 0.0, 0.0, 0.0)), ["robot.links.1.inertia: 0 on a massless"]),
    # two such links with no mass between them, a mass after
    (_links((0.4, 0.0, 0.0, 0.0), (0.4, 0.0, 0.0, 0.0), (0.3, 1.0)),
     ["robot.links.1.inertia: 0 on a massless link, as link 1 before it"]),
    # a point mass at its tip reached through a massless link: singular in line
    (_links((0.4, 0.0, 0.0, 0.0), (0.3, 1.0, 0.3, 0.0)),
     ["robot.links.1.inertia: 0 makes link 2 a point mass, with the massless"]),
    # a mass so small that M(0) is singular to working precision; so large a com or
    # length that m c^2 overflows (a traceback before)
    (_links((0.4, 2.0), (0.3, 1e-300)), ["robot.links.1.mass: 1e-300 leaves M(q)"]),
    (_links((0.4, 2.0, 1e200)), ["robot.links.0: length 0.4, mass 2, com 1e+200"]),
    (_links((1e300, 1e300)), ["robot.links.0: length 1e+300, mass 1e+300"]),
    # the paper's rotor without its inertia; then an event taking it away
    ({"robot": {"true_values": {"Izz": 0.0}}},
     ["robot.true_values: they make the plant degenerate: link 3's inertia 0"]),
    ({"robot": {"events": [{"time": 0.1, "true_values": {"Izz": 0.0}}]}},
     ["robot.events.0.true_values: they make the plant degenerate"]),
    # a rod's inertia about its centre made negative (about its joint still positive)
    ({"robot": {**_links((0.4, 2.0), (0.3, 1.0))["robot"], "true_values": {"I2": -0.01}}},
     ["robot.true_values: the plant would not be a physical arm: inertia of link 2 about "
      "its centre of mass = -0.01"]),
])
def test_degenerate_arms_are_refused_naming_the_field(data, starts):
    lines = _refusal(data)
    assert len(lines) == len(starts), lines
    for line, start in zip(lines, starts, strict=True):
        assert line.startswith(start) and "; allowed: " in line and "\n" not in line, line


def test_a_degenerate_arm_and_other_mistakes_are_all_reported():
    data = _links((0.4, 2.0), (0.3, 1.0, 0.0, 0.0), (0.2, 0.0, 0.0, 0.0))
    data["controller"] = {"kp": [1.0, 2.0]}
    lines = _refusal(data)
    assert [line.split(":")[0] for line in lines] == [
        "robot.links.2.inertia", "robot.links.1.inertia", "controller.kp"], lines


LENGTHS = st.sampled_from([0.2, 0.35, 0.5, 1.0])
LINK = st.tuples(LENGTHS, st.one_of(st.just(0.0), st.floats(0.5, 3.0)),
                 st.sampled_from([None, 0.0, 1.0, 0.5, 0.3, -0.4, 1.5]),  # com / length
                 st.one_of(st.none(), st.just(0.0), st.floats(0.01, 0.2)))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(LINK, min_size=1, max_size=5))
def test_an_arm_is_refused_exactly_when_its_mass_matrix_can_be_singular(links):
    """Over generated link sets (point masses at joints and tips, massless links,
    rotors, rods): refused iff M(q) of the package's kernel is singular somewhere. A
    refusal's motion has no kinetic energy at q = 0; an accepted arm's M(q) is positive
    definite at random poses, near the folded ones too."""
    from adaptarm.build import build_robot
    from adaptarm.config import LinkSettings
    from adaptarm.robots import get_model
    from adaptarm.robots import planar as pl
    from adaptarm.robots.degenerate import singular_motions

    data = _links(*[(lg, m, None if c is None else c * lg, i) for lg, m, c, i in links])
    arm = get_model("planar", [LinkSettings(**lk) for lk in data["robot"]["links"]])
    lengths, pi, n = np.array(arm.lengths), arm.standard(), arm.n_joints
    m0 = pl.mass_matrix(lengths, pi, np.zeros(n))
    eig = np.linalg.eigvalsh(m0)
    singular = eig[0] <= 1e-9 * max(eig[-1], 1e-300)
    try:
        cfg = Config.model_validate(data)
    except ValidationError as exc:
        lines = format_validation_error(exc)
        event("refused")
        assert singular, (lines, eig)
        assert all(line.startswith("robot.links.") for line in lines), lines
        for motion in singular_motions(arm):
            qd = motion.qd
            assert np.linalg.norm(m0 @ qd) <= 1e-12 * np.linalg.norm(m0) * np.linalg.norm(qd)
        return
    event("accepted")
    assert not singular, eig
    assert build_robot(cfg.robot).n_joints == n
    rng = np.random.default_rng(n)
    for q in np.concatenate([rng.uniform(-np.pi, np.pi, (20, n)),
                             rng.choice([0.0, np.pi], (10, n)) + rng.normal(0, 1e-3, (10, n))]):
        eig = np.linalg.eigvalsh(pl.mass_matrix(lengths, pi, q))
        assert eig[0] > 1e-9 * eig[-1], (q, eig)

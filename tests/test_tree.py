"""The compiled rigid-body kernels of URDF chains (adaptarm.robots.tree_*) against
Pinocchio, and the tree plant's runs against the Pinocchio plant and interpreted."""

import numpy as np
import pinocchio as pin
import pytest
from numba import njit

import adaptarm
from adaptarm.inputs import prepare
from adaptarm.loop import compiled_loop, run_loop
from adaptarm.plants.pinocchio import PinocchioPlant
from adaptarm.plants.tree import tree_plant
from adaptarm.robots import tree_dynamics as td
from adaptarm.robots.tree import pin_configuration
from adaptarm.robots.tree_aba import aba_workspace, articulated_forward_dynamics
from adaptarm.robots.tree_regressor import body_regressor
from adaptarm.robots.urdf import SHIPPED, shipped_arm

STATES = 200


@njit(cache=False)
def _all_kernels(tree, pi, qs, qds, qdrs, qdds, taus, rnea, mass, fd, y_id, y_sl, aba):
    """Every kernel at every state (compiled: the loop's code)."""
    n = qs.shape[1]
    ws = td.tree_workspace(n)
    aws = aba_workspace(n)
    for k in range(qs.shape[0]):
        td.rnea(tree, pi, qs[k], qds[k], qdds[k], ws, rnea[k])
        td.mass_matrix(tree, pi, qs[k], ws, mass[k])
        td.forward_dynamics(tree, pi, qs[k], qds[k], taus[k], ws, fd[k])
        body_regressor(tree, qs[k], qds[k], qds[k], qdds[k], ws, y_id[k])
        body_regressor(tree, qs[k], qds[k], qdrs[k], qdds[k], ws, y_sl[k])
        articulated_forward_dynamics(tree, pi, qs[k], qds[k], taus[k], aws, aba[k])


def _random_chain(rng, n):
    """A serial chain of n joints: mixed revolute, continuous and prismatic about random
    (or principal) axes, random placements and positive-definite inertias."""
    model = pin.Model()
    parent = 0
    for i in range(n):
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        kind = rng.integers(7)
        joint = [pin.JointModelRevoluteUnaligned(axis), pin.JointModelPrismaticUnaligned(axis),
                 pin.JointModelRX(), pin.JointModelRY(), pin.JointModelPZ(),
                 pin.JointModelRUBZ(), pin.JointModelRUBX()][kind]
        placement = pin.SE3(pin.exp3(rng.standard_normal(3)), rng.uniform(-0.5, 0.5, 3))
        parent = model.addJoint(parent, joint, placement, f"joint{i}")
        a = rng.standard_normal((3, 3))
        inertia = pin.Inertia(rng.uniform(0.5, 5.0), rng.uniform(-0.2, 0.2, 3),
                              0.05 * (a @ a.T) + 0.01 * np.eye(3))
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
    return model


def _standard(model):
    n = model.nv
    pi = np.zeros(12 * n)
    for b in range(n):
        pi[10 * b:10 * b + 10] = model.inertias[b + 1].toDynamicParameters()
    return pi


def _models():
    out = [(name, shipped_arm(name).pin_model()) for name in sorted(SHIPPED)]
    rng = np.random.default_rng(2024)
    for n in (3, 4, 5, 6, 7, 7):
        out.append((f"random-{n}", _random_chain(rng, n)))
    return out


MODELS = _models()


def _worst(got, ref):
    return np.max(np.abs(got - ref)) / max(1.0, np.max(np.abs(ref)))


@pytest.mark.parametrize("name,model", MODELS, ids=[m[0] for m in MODELS])
def test_kernels_equal_pinocchio(name, model):
    """rnea, crba, aba (by CRBA + Cholesky, and by the articulated-body algorithm; the two
    also against each other), computeJointTorqueRegressor and the Slotine-Li regressor
    with computeCoriolisMatrix, at 200 random states, to 1e-10 relative."""
    n, data = model.nv, model.createData()
    tree = tree_plant(model, mode=1, eps=0.01)
    pi = _standard(model)
    rng = np.random.default_rng(len(name))
    qs, qds, qdrs, qdds, taus = (rng.uniform(-3, 3, (STATES, n)) for _ in range(5))
    rnea, fd, aba = np.zeros((STATES, n)), np.zeros((STATES, n)), np.zeros((STATES, n))
    mass = np.zeros((STATES, n, n))
    y_id, y_sl = np.zeros((STATES, n, 12 * n)), np.zeros((STATES, n, 12 * n))
    _all_kernels(tree, pi, qs, qds, qdrs, qdds, taus, rnea, mass, fd, y_id, y_sl, aba)
    worst = dict.fromkeys(("rnea", "crba", "aba", "articulated", "articulated-crba",
                           "regressor", "slotine-li"), 0.0)
    for k in range(STATES):
        q = pin_configuration(model, qs[k])
        m_ref = pin.crba(model, data, q)
        m_ref = np.triu(m_ref) + np.triu(m_ref, 1).T
        worst["rnea"] = max(worst["rnea"], _worst(rnea[k], pin.rnea(model, data, q, qds[k],
                                                                    qdds[k])))
        worst["crba"] = max(worst["crba"], _worst(mass[k], m_ref))
        a_ref = pin.aba(model, data, q, qds[k], taus[k])
        worst["aba"] = max(worst["aba"], _worst(fd[k], a_ref))
        worst["articulated"] = max(worst["articulated"], _worst(aba[k], a_ref))
        worst["articulated-crba"] = max(worst["articulated-crba"], _worst(aba[k], fd[k]))
        y_ref = pin.computeJointTorqueRegressor(model, data, q, qds[k], qdds[k])
        worst["regressor"] = max(worst["regressor"], _worst(y_id[k][:, :10 * n], y_ref))
        c = pin.computeCoriolisMatrix(model, data, q, qds[k])
        ref = m_ref @ qdds[k] + c @ qdrs[k] + pin.computeGeneralizedGravity(model, data, q)
        worst["slotine-li"] = max(worst["slotine-li"], _worst(y_sl[k][:, :10 * n] @ pi[:10 * n],
                                                              ref))
    assert max(worst.values()) < 1e-10, worst


@pytest.mark.parametrize("name,model", MODELS[:1] + MODELS[-1:], ids=["ur5", "random-7"])
def test_python_kernels_equal_the_compiled_ones_bit_for_bit(name, model):
    """The kernels run as Python (the interpreted engine) round as compiled ones do."""
    n = model.nv
    tree = tree_plant(model, mode=1, eps=0.01)
    pi = _standard(model)
    rng = np.random.default_rng(5)
    qs, qds, qdrs, qdds, taus = (rng.uniform(-3, 3, (3, n)) for _ in range(5))
    outs = [np.zeros((3, n)), np.zeros((3, n, n)), np.zeros((3, n)),
            np.zeros((3, n, 12 * n)), np.zeros((3, n, 12 * n)), np.zeros((3, n))]
    _all_kernels(tree, pi, qs, qds, qdrs, qdds, taus, *outs)
    py = [np.zeros_like(o) for o in outs]
    _all_kernels.py_func(tree, pi, qs, qds, qdrs, qdds, taus, *py)
    for a, b in zip(outs, py, strict=True):
        assert np.array_equal(a, b)


def test_forward_dynamics_of_a_negative_definite_mass_matrix_is_nan():
    """Both forward dynamics (Cholesky, ABA) give NaN, not numbers, when M(q) is not
    positive definite (every body's parameters negated: M negative definite)."""
    model = MODELS[-1][1]
    n = model.nv
    tree = tree_plant(model, mode=1, eps=0.01)
    rng = np.random.default_rng(3)
    states = [rng.uniform(-3, 3, (2, n)) for _ in range(5)]
    outs = [np.zeros((2, n)), np.zeros((2, n, n)), np.zeros((2, n)),
            np.zeros((2, n, 12 * n)), np.zeros((2, n, 12 * n)), np.zeros((2, n))]
    _all_kernels(tree, -_standard(model), *states, *outs)
    assert np.isnan(outs[2]).all() and np.isnan(outs[5]).all()
    assert np.isfinite(outs[0]).all()


@pytest.mark.parametrize("unknown", [["tool_mass"], ["m6", "mx6", "Izz3", "v2", "k5"],
                                     ["payload_m", "payload_mx", "payload_my", "payload_mz"],
                                     [f"m{i}" for i in range(1, 7)]])
def test_regressor_split_reproduces_rnea(unknown):
    """W P + Y pi_K = RNEA + friction at random states, for several unknown/known splits of
    the UR5 with a payload (the standard vector's columns, as the controller uses them)."""
    arm = shipped_arm("ur5").with_values({"tool_mass": 1.3, "payload_m": 0.4,
                                          "payload_mz": 0.02, **{f"v{i}": 0.1 * i
                                                                 for i in range(1, 7)},
                                          **{f"k{i}": 0.05 * i for i in range(1, 7)}})
    a_unknown, pi_known, p_true = arm.split(unknown)
    standard = arm.standard()
    plant = tree_plant(arm, mode=1, eps=0.02)
    ref_plant = PinocchioPlant(arm, 1, 0.02)
    ref_plant.sync(standard)
    n = arm.n_joints
    ws, y = plant.workspace(), np.zeros((n, 12 * n))
    rng = np.random.default_rng(9)
    for _ in range(20):
        q, qd, qdd = (rng.uniform(-2, 2, n) for _ in range(3))
        plant.regressor(q, qd, qd, qdd, ws, y)
        fr = np.zeros(n)
        ref_plant.friction(standard, qd, fr)
        ref = pin.rnea(ref_plant.plant, ref_plant.plant_data, q, qd, qdd) + fr
        assert _worst(y @ a_unknown @ p_true + y @ pi_known, ref) < 1e-10


def _scenario(name, duration):
    return adaptarm.load_scenario(name).with_changes(
        {"simulation.duration": duration, "robot.events.0.time": duration / 2})


def _pinocchio_run(config):
    """The same run through the Pinocchio plant (the loop interpreted)."""
    model, data, record, meta = prepare(config)
    model = model._replace(plant=PinocchioPlant(meta["arm"], model.plant.coulomb,
                                                model.plant.eps))
    with np.errstate(all="ignore"):
        k = run_loop(model, data, record, np.inf)
    return record, k


@pytest.mark.parametrize("name", ["ur5-payload", "panda-payload"])
def test_compiled_urdf_run_equals_the_pinocchio_plant(name):
    """0.2 s with a payload event: the compiled tree loop against Pinocchio's plant, to
    rounding (the two round differently)."""
    config = _scenario(name, 0.2)
    res = adaptarm.simulate(config.with_changes({"simulation.engine": "compiled"}))
    assert res.engine == "compiled" and res.status == "ok"
    ref, k = _pinocchio_run(config)
    assert len(res.arrays["t"]) == k == 200
    for field in ("q", "qd", "tau", "p_hat"):
        a, b = res.arrays[field], getattr(ref, field)[:k]
        assert np.max(np.abs(a - b)) < 1e-9 * max(1.0, np.max(np.abs(b))), field


def test_interpreted_tree_loop_equals_the_compiled_one_bit_for_bit():
    """The tree plant run as Python gives the compiled loop's record bit for bit."""
    config = _scenario("ur5-payload", 0.03)
    records = []
    for loop in (compiled_loop, run_loop):
        model, data, record, _ = prepare(config)
        with np.errstate(all="ignore"):
            loop(model, data, record, np.inf)
        records.append(record)
    for field in records[0]._fields:
        a, b = getattr(records[0], field), getattr(records[1], field)
        if isinstance(a, np.ndarray) and a.dtype.names is None:
            assert np.array_equal(a, b, equal_nan=True), field
        elif isinstance(a, np.ndarray):
            for sub in a.dtype.names:
                assert np.array_equal(a[sub], b[sub], equal_nan=True), (field, sub)


def _link(name, mass=1.0):
    return (f'<link name="{name}"><inertial><origin xyz="0.05 0.02 0.1" rpy="0.1 0.2 0.3"/>'
            f'<mass value="{mass}"/><inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" '
            'iyz="0.002" izz="0.01"/></inertial></link>')


def _joint(name, kind, parent, child, axis="0 0 1", xyz="0 0 0.2", rpy="0 0 0"):
    limit = ('<limit lower="-0.5" upper="0.5" effort="100" velocity="10"/>'
             if kind in ("revolute", "prismatic") else "")
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'{limit}<dynamics damping="0.2" friction="0.1"/></joint>')


def _urdf(tmp_path, body, name="arm"):
    path = tmp_path / f"{name}.urdf"
    path.write_text(f'<?xml version="1.0"?><robot name="{name}"><link name="base"/>{body}'
                    "</robot>")
    return str(path)


def test_continuous_prismatic_and_fixed_joints_run_compiled(tmp_path):
    """A URDF with a continuous joint (Pinocchio's nq = 2), a prismatic one along a tilted
    axis and a fixed link between: the compiled run equals the Pinocchio plant's. (No
    event here: right after a pick-up this small, fast arm's estimator amplifies the two
    plants' last-bit differences to 5e-5 rad, which tells nothing about the joints; the
    UR5 and Panda runs above have their events.)"""
    body = (_link("a") + _joint("spin", "continuous", "base", "a")
            + _link("b", 0.5) + _joint("weld", "fixed", "a", "b", rpy="0.3 0 0")
            + _link("c") + _joint("slide", "prismatic", "b", "c", axis="0.6 0 0.8")
            + _link("d", 0.8) + _joint("elbow", "revolute", "c", "d", axis="0 1 0",
                                       rpy="0 0.4 0"))
    path = _urdf(tmp_path, body)
    config = adaptarm.Config().with_changes({
        "robot.model": "urdf", "robot.urdf": path, "robot.unknown": ["tool_mass"],
        "robot.true_values": {"tool_mass": 0.3},
        "estimator.p0": [0.0], "estimator.f0": 1e2, "trajectory.start_deg": [150.0, 5.0, 10.0],
        "trajectory.goal_deg": [200.0, 15.0, -20.0], "trajectory.t_f": 0.1,
        "controller.kp": [100.0] * 3, "controller.kv": [20.0] * 3,
        "simulation.duration": 0.1})
    res = adaptarm.simulate(config)
    assert res.engine == "compiled" and res.status == "ok"
    assert res.arrays["q"][-1, 0] > np.pi  # the continuous joint went past pi
    ref, k = _pinocchio_run(config)
    assert len(res.arrays["t"]) == k
    for field in ("q", "qd", "tau", "p_hat"):
        a, b = res.arrays[field], getattr(ref, field)[:k]
        assert np.max(np.abs(a - b)) < 1e-9 * max(1.0, np.max(np.abs(b))), field


@pytest.mark.parametrize("body,element", [
    (_link("a") + _joint("free", "floating", "base", "a"), "'free'"),
    (_link("a") + _joint("flat", "planar", "base", "a"), "'flat'"),
    (_link("a") + _joint("j1", "revolute", "base", "a") + _link("b")
     + _joint("j2", "revolute", "base", "b"), "'j2'"),
])
def test_robots_the_kernels_cannot_compile_name_the_joint(tmp_path, body, element):
    """A floating or planar joint, a branched tree: a ValueError naming robot.urdf and the
    URDF joint (the CLI prints that one line, exit 2)."""
    path = _urdf(tmp_path, body)
    with pytest.raises(ValueError) as exc:
        adaptarm.Config().with_changes({"robot.model": "urdf", "robot.urdf": path})
    assert "robot.urdf" in str(exc.value) and element in str(exc.value), str(exc.value)


def test_a_batch_of_planar_and_urdf_arms_equals_the_single_runs():
    """simulate_batch runs a planar arm, the UR5 and the Panda compiled (one parallel call
    per compiled type), each bit for bit its single run."""
    configs = [adaptarm.load_scenario(name).with_changes({"simulation.duration": 0.02})
               for name in ("paper-5.2", "ur5-payload", "panda-payload", "ur5-payload")]
    batch = adaptarm.simulate_batch(configs, threads=2)
    for config, res in zip(configs, batch, strict=True):
        ref = adaptarm.simulate(config)
        assert res.engine == ref.engine == "compiled"
        for name in ("q", "qd", "tau", "p_hat"):
            assert np.array_equal(res.arrays[name], ref.arrays[name]), name

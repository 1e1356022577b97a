"""MuJoCo as an independent plant: the numbers of docs/results.md's section on issue 8.

Usage: ``python examples/results_mujoco.py``. Prints Markdown: MuJoCo's M(q) and bias
forces against adaptarm's analytic paper arm and against Pinocchio's UR5 and Panda (at
random states, with and without a payload), then closed-loop runs on both plants
(``simulation.plant = "mujoco"``) and their largest difference. About 20 s.
"""

import numpy as np

import adaptarm

STATES = 30  # random states a model comparison
NO_COULOMB = {"robot.true_values": {"k1": 0.0, "k2": 0.0, "k3": 0.0}}
UR5_COULOMB = {f"k{i}": 0.5 for i in range(1, 7)}
RK4 = {"simulation.integrator": "rk4"}


def paper_arm_model():
    """Largest relative difference of M and of the bias forces, MuJoCo vs eqs. (17)."""
    import mujoco

    from adaptarm.plants import mujoco as mujoco_plant
    from adaptarm.robots import paper_arm, planar

    mj, data = mujoco_plant.load("paper-3r")
    arm = paper_arm()
    lengths, pi = np.array(arm.lengths), arm.standard()
    smooth = pi.copy()
    smooth[15:] = 0.0  # the Coulomb column: adaptarm's, not MuJoCo's
    rng = np.random.default_rng(0)
    dm = db = 0.0
    for _ in range(STATES):
        q, qd = rng.uniform(-2, 2, (2, 3))
        data.qpos[:], data.qvel[:] = q, qd
        mujoco.mj_forward(mj, data)
        m = np.zeros((3, 3))
        mujoco.mj_fullM(mj, data, m)
        ours = planar.mass_matrix(lengths, pi, q)
        bias = planar.inverse_dynamics(lengths, arm.gravity, 1, 0.01, smooth, q, qd,
                                       np.zeros(3))
        dm = max(dm, np.abs(m - ours).max() / np.abs(ours).max())
        db = max(db, np.abs(data.qfrc_bias - data.qfrc_passive - bias).max()
                 / np.abs(bias).max())
    return dm, db, float(mj.body_inertia[1:3].max())  # links 1, 2: a point mass in eqs. (17)


def urdf_model(name, values):
    """The same against Pinocchio, for a shipped URDF arm with ``values`` set."""
    import mujoco
    import pinocchio as pin

    from adaptarm.inputs import prepare
    from adaptarm.plants.mujoco import MujocoPlant
    from adaptarm.plants.pinocchio import PinocchioPlant

    cfg = adaptarm.load_scenario(f"{name}-payload").with_changes({"robot.true_values": values})
    model, run, _, meta = prepare(cfg)
    plant = MujocoPlant(model.plant, name, arm=meta["arm"])
    plant.sync(run.plant.pi)
    ref = PinocchioPlant(meta["arm"], model.plant.coulomb, model.plant.eps)
    ref.sync(run.plant.pi)
    pdata, n = ref.plant.createData(), meta["arm"].n_joints
    rng = np.random.default_rng(1)
    dm = db = 0.0
    for _ in range(STATES):
        q, qd = rng.uniform(-2, 2, n), rng.standard_normal(n)
        plant.data.qpos[:], plant.data.qvel[:] = q, qd
        mujoco.mj_forward(plant.mj, plant.data)
        m = np.zeros((n, n))
        mujoco.mj_fullM(plant.mj, plant.data, m)
        m_pin = pin.crba(ref.plant, pdata, q)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        bias = pin.nonLinearEffects(ref.plant, pdata, q, qd)
        dm = max(dm, np.abs(m - m_pin).max() / np.abs(m_pin).max())
        db = max(db, np.abs(plant.data.qfrc_bias - bias).max() / np.abs(bias).max())
    return dm, db


def pair(cfg):
    ours = adaptarm.simulate(cfg)
    mj = adaptarm.simulate(cfg.with_changes({"simulation.plant": "mujoco"}))
    same_t = len(ours.t) == len(mj.t)
    return {"status": (ours.status, mj.status), "dq": float(np.abs(ours.q - mj.q).max())
            if same_t else np.nan, "periods": same_t and np.array_equal(ours.period, mj.period),
            "steps": (ours.metrics["plant_steps_per_sample"],
                      mj.metrics["plant_steps_per_sample"]),
            "dp": float(np.abs(ours.p_hat - mj.p_hat).max()) if same_t else np.nan, "cfg": cfg}


def main():
    from adaptarm.robots.urdf import point_mass

    dm, db, tiny = paper_arm_model()
    payload = point_mass(1.2, [0.02, -0.03, 0.05])
    print(f"Models at {STATES} random states (largest difference relative to the largest "
          "entry):")
    print()
    print("| arm | MuJoCo against | M(q) | bias forces |")
    print("|---|---|---|---|")
    print(f"| paper arm (`robots/mjcf/paper_3r.xml`) | eqs. (17) | {dm:.1e} | {db:.1e} |")
    for name in ("ur5", "panda"):
        for label, values in (("", {}), (", 1.2 kg payload on the last body", payload)):
            um, ub = urdf_model(name, values)
            print(f"| {name}{label} | Pinocchio, same URDF | {um:.1e} | {ub:.1e} |")
    print()

    paper = adaptarm.load_scenario("paper-5.2")
    ur5 = adaptarm.load_scenario("ur5-payload").with_changes({"simulation.duration": 1.0})
    runs = [
        ("paper-5.2 (Law 2), no Coulomb", "default", pair(paper.with_changes(NO_COULOMB))),
        ("paper-5.2 (Law 2), no Coulomb", "rk4", pair(paper.with_changes({**NO_COULOMB,
                                                                           **RK4}))),
        ("paper-5.2 (Law 2), Coulomb", "default", pair(paper)),
        ("ur5-payload (pick-up)", "default", pair(ur5)),
        ("ur5-payload (pick-up)", "rk4", pair(ur5.with_changes(RK4))),
        ("ur5-payload, Coulomb 0.5 N m every joint", "default",
         pair(ur5.with_changes({"robot.true_values": UR5_COULOMB,
                                "simulation.duration": 0.5}))),
    ]
    print("Closed loop, the same configuration on adaptarm's plant and on MuJoCo's "
          "(`simulation.plant = \"mujoco\"`); \"default\" is `simulation.integrator = "
          f"\"{paper.simulation.integrator}\"` (rtol {paper.simulation.rtol:g}, atol "
          f"{paper.simulation.atol:g}), \"rk4\" {paper.simulation.substeps} fixed steps a "
          "sample on both:")
    print()
    print("| run | integrator | duration [s] | status (ours / MuJoCo) | plant steps a sample "
          "(ours / MuJoCo) | same periods | largest difference in q [rad] |")
    print("|---|---|---|---|---|---|---|")
    for label, kind, r in runs:
        a, b = r["status"]
        status = a if a == b else f"{a} / {b}"
        print(f"| {label} | {kind} | {r['cfg'].simulation.duration:g} | {status} | "
              f"{r['steps'][0]:.2f} / {r['steps'][1]:.2f} | "
              f"{'yes' if r['periods'] else 'no'} | {r['dq']:.1e} |")
    print()
    default, rk4 = runs[0][2]["dq"], runs[1][2]["dq"]
    same = 0.5 < default / rk4 < 2  # the integrator does not move the difference
    u_def, u_rk4 = runs[3][2], runs[4][2]
    print(f"On the paper arm the difference is {'the same' if same else 'not the same'} "
          f"with both integrators ({default:.1e} and {rk4:.1e} rad): "
          + (f"it comes from the model, the MJCF's {tiny:.0e} kg m^2 link inertias that the "
             "paper's point masses lack, not from the integration." if same else
             "the integration contributes to it.") + " On the "
          f"UR5, rk4 on both is the same method on two engines ({u_rk4['dq']:.1e} rad); "
          f"under the default each plant meets the tolerance its own way ({u_def['dq']:.1e} "
          f"rad), and the two payload estimates differ by {u_def['dp']:.1e} kg at most, with the "
          "pick-up reaching MuJoCo as an inertia added to the last body.")


if __name__ == "__main__":
    main()

"""URDF arms through Pinocchio: the numbers of docs/results.md's section on them.

Usage: ``python examples/results_urdf.py``. Prints Markdown: the regressor W pi against
Pinocchio's rnea (plus friction) at random states for every shipped robot, Slotine-Li's
Y against M qdd_r + C qd_r + G + F with Pinocchio's Coriolis matrix, the paper arm's
URDF against eqs. (17), a closed-loop run of that URDF against the compiled planar arm,
and the base-parameter counts. About 10 s.
"""

import numpy as np
import pinocchio as pin

import adaptarm
from adaptarm.enums import Coulomb
from adaptarm.plants.pinocchio import PinocchioPlant
from adaptarm.robots import paper_arm, planar
from adaptarm.robots.identify import base_parameters
from adaptarm.robots.urdf import SHIPPED, shipped_arm

STATES = 100  # random states a check
H = 1e-6  # the central difference step of dM/dt
SKEW = 1e-6  # a symmetric part below this (relative) is the difference's error
EPS = 0.02  # the tanh Coulomb shape's velocity scale in the checks


def with_friction(arm):
    n = arm.n_joints
    return arm.with_values({**{f"v{i + 1}": 0.1 + 0.05 * i for i in range(n)},
                            **{f"k{i + 1}": 0.4 - 0.03 * i for i in range(n)}})


def full_m(model, data, q):
    m = pin.crba(model, data, q)
    return np.triu(m) + np.triu(m, 1).T


def regressor_checks(name, rng):
    """Largest relative error of W pi vs rnea + friction (both Coulomb shapes), and of
    Slotine-Li's Y vs M qdd_r + C qd_r + G + F, and of dM/dt - 2C's symmetric part."""
    arm = with_friction(shipped_arm(name))
    n, pi, model = arm.n_joints, arm.standard(), arm.pin_model()
    data = model.createData()
    y = np.zeros((n, 12 * n))
    w_err = sl_err = skew = 0.0
    for mode in (Coulomb.TANH, Coulomb.SIGN):
        dyn = PinocchioPlant(arm, mode, EPS)
        for _ in range(STATES):
            q = rng.uniform(-np.pi, np.pi, n)
            qd, qdd, qd_r = rng.standard_normal((3, n))
            dyn.regressor(q, qd, qd, qdd, None, y)
            coul = np.sign(qd) if mode == Coulomb.SIGN else np.tanh(qd / EPS)
            ref = pin.rnea(model, data, q, qd, qdd) + pi[10 * n:11 * n] * qd \
                + pi[11 * n:] * coul
            w_err = max(w_err, np.abs(y @ pi - ref).max() / np.abs(ref).max())
            if mode != Coulomb.TANH:
                continue
            dyn.regressor(q, qd, qd_r, qdd, None, y)
            c = pin.computeCoriolisMatrix(model, data, q, qd)
            fr = np.zeros(n)
            dyn.friction(pi, qd, fr)
            ref = full_m(model, data, q) @ qdd + c @ qd_r \
                + pin.computeGeneralizedGravity(model, data, q) + fr
            sl_err = max(sl_err, np.abs(y @ pi - ref).max() / np.abs(ref).max())
            mdot = (full_m(model, data, q + H * qd) - full_m(model, data, q - H * qd)) / (2 * H)
            s = mdot - 2 * c
            skew = max(skew, np.abs(s + s.T).max() / max(1.0, np.abs(mdot).max()))
    return n, w_err, sl_err, skew


def paper_urdf_against_eqs17(rng):
    """Largest difference of M, V and G, paper_3r.urdf vs the analytic arm, relative."""
    arm, ref = shipped_arm("paper-3r-urdf"), paper_arm()
    model = arm.pin_model()
    data = model.createData()
    lengths, pi = np.array(ref.lengths), ref.standard()
    zero, worst = np.zeros(3), 0.0
    for _ in range(STATES):
        q, qd = rng.uniform(-np.pi, np.pi, 3), rng.standard_normal(3)
        m_ref = planar.mass_matrix(lengths, pi, q)
        g_ref = planar.inverse_dynamics(lengths, ref.gravity, Coulomb.TANH, 0.01, pi, q,
                                        zero, zero)
        fr = pi[12:15] * qd + pi[15:18] * np.tanh(qd / 0.01)
        v_ref = planar.inverse_dynamics(lengths, ref.gravity, Coulomb.TANH, 0.01, pi, q,
                                        qd, zero) - g_ref - fr
        g = pin.computeGeneralizedGravity(model, data, q)
        v = pin.nonLinearEffects(model, data, q, qd) - g
        scale = max(1.0, np.abs(m_ref).max(), np.abs(g_ref).max(), np.abs(v_ref).max())
        worst = max(worst, np.abs(full_m(model, data, q) - m_ref).max() / scale,
                    np.abs(g - g_ref).max() / scale, np.abs(v - v_ref).max() / scale)
    return worst


def closed_loop():
    base = adaptarm.load_scenario("paper-5.2").with_changes(
        {"robot.unknown": ["v1", "v2"], "estimator.p0": [0.2, 0.8],
         "simulation.duration": 0.25})
    ref = adaptarm.simulate(base)
    res = adaptarm.simulate(base.with_changes({"robot.model": "paper-3r-urdf"}))
    same = len(ref.t) == len(res.t) and np.array_equal(ref.period, res.period)
    diff = {k: float(np.abs(getattr(res, k) - getattr(ref, k)).max()
                     / max(1.0, np.abs(getattr(ref, k)).max())) for k in ("q", "tau", "p_hat")}
    return base, ref, res, same, diff


def base_counts(name):
    arm = shipped_arm(name)
    n = arm.n_joints
    names = [p.name for p in arm.parameters if not p.name.startswith(("payload", "tool"))]
    a_u, _, _ = arm.split(names)
    reg = PinocchioPlant(arm, Coulomb.TANH, EPS).inverse_dynamics_regressor
    red = base_parameters(reg, a_u, names, n_joints=n)
    friction = {f"{c}{i + 1}" for c in "vk" for i in range(n)}
    kept = [red.full_names[i] for i in red.independent]
    return n, len(names), len(kept), sum(k in friction for k in kept), red.residual


def main():
    rng = np.random.default_rng(7)
    print(f"At {STATES} random states a robot (relative to the largest torque):")
    print()
    print("| robot | joints | W pi vs rnea + friction (tanh and sign) | Slotine-Li Y vs "
          "M qdd_r + C qd_r + G + F | dM/dt - 2C, symmetric part |")
    print("|---|---|---|---|---|")
    skews = []
    for name in sorted(SHIPPED):
        n, w, sl, skew = regressor_checks(name, rng)
        skews.append(skew)
        print(f"| {name} | {n} | {w:.1e} | {sl:.1e} | {skew:.1e} |")
    print()
    skew_ok = all(k < SKEW for k in skews)
    print(f"(dM/dt by central differences, step {H:g}: its symmetric part is "
          + ("the difference's error, so dM/dt - 2C is skew on every robot.)" if skew_ok
             else "beyond the difference's error on a robot: dM/dt - 2C is not skew.)"))
    print()
    worst = paper_urdf_against_eqs17(rng)
    base, ref, res, same, diff = closed_loop()
    print(f"The paper's arm written as a URDF (`robots/urdfs/paper_3r.urdf`) against the "
          f"analytic model of eqs. (17): M, V and G equal to {worst:.1e} (relative) at "
          f"{STATES} random states. Closed loop ({base.simulation.duration:g} s of "
          f"paper-5.2, Law 2 and the c_k supervisor, unknowns "
          f"{', '.join(base.robot.unknown)}), the Pinocchio path and the compiled planar "
          f"loop give {'the same' if same else 'different'} periods, and angles, torques "
          f"and estimates within {diff['q']:.1e}, {diff['tau']:.1e} and {diff['p_hat']:.1e} "
          f"(relative; status {res.status} / {ref.status}).")
    print()
    print("Base parameters (`robot.base_parameters = true`: pivoted QR of stacked "
          "regressors, `adaptarm.robots.identify`), every inertial and friction parameter "
          "of the arm unknown:")
    print()
    print("| robot | joints | parameters | base parameters | inertial combinations | "
          "friction coefficients | reduced model's torque error at fresh states |")
    print("|---|---|---|---|---|---|---|")
    for name in ("paper-3r-urdf", "ur5", "panda"):
        n, total, kept, fric, residual = base_counts(name)
        print(f"| {name} | {n} | {total} | {kept} | {kept - fric} | {fric} | "
              f"{residual:.1e} |")
    print()
    print("For the planar arm the combinations are the textbook regrouping of link masses "
          "into the first moments and inertias of the links before them (`tests/test_urdf.py` "
          "checks them); list any arm's with `adaptarm config params ... --set "
          "robot.base_parameters=true`.")


if __name__ == "__main__":
    main()

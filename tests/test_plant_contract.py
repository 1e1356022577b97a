"""One plant contract, every family (adaptarm.plant_contract.check_plant), and what breaks it."""

import re

import numpy as np
import pytest

import adaptarm
from adaptarm.config import Config
from adaptarm.inputs import prepare
from adaptarm.plant_contract import check_plant


def _planar(n):
    return {"robot": {"model": "planar", "links": [
        {"length": 0.3 + 0.05 * k, "mass": 1.0 + k, "com": 0.1, "inertia": 0.01}
        for k in range(n)]}}


def _plant(family):
    """A plant of ``family`` and its true standard parameters."""
    name, robot = family.split(":")
    cfg = (Config.model_validate(_planar(int(robot[-1]))) if robot.startswith("planar")
           else adaptarm.load_scenario(robot))
    model, data, _, meta = prepare(cfg)
    if name == "pinocchio":
        from adaptarm.plants.pinocchio import PinocchioPlant

        return PinocchioPlant(meta["arm"], model.plant.coulomb, model.plant.eps), data.plant.pi
    if name == "mujoco":
        from adaptarm.plants.mujoco import MujocoPlant

        return MujocoPlant(model.plant, cfg.robot.model, arm=meta["arm"]), data.plant.pi
    return model.plant, data.plant.pi


#: One plant of each family, two joint counts of the planar one (each count compiles its
#: own hold: 1 to 6 links were checked by hand, all keep the contract).
FAMILIES = ["planar:paper-5.2", "planar:planar-2", "tree:ur5-payload",
            "tree:panda-payload", "pinocchio:ur5-payload", "mujoco:paper-5.2",
            "mujoco:ur5-payload", "mujoco:panda-payload"]  # the Panda: MuJoCo's limits


@pytest.mark.parametrize("family", FAMILIES)
def test_every_plant_family_keeps_the_contract(family):
    plant, pi = _plant(family)
    assert check_plant(plant, pi, states=3) == []


class _Broken:
    """A plant's methods, one of them wrong in the way ``fault`` names."""

    def __init__(self, plant, fault, truth=None):
        self.plant, self.fault, self.n, self.truth = plant, fault, len(plant.lengths), truth
        self._ws = plant.workspace()

    def workspace(self):
        if self.fault == "stale":
            return {}
        return self._ws if self.fault == "workspace" else self.plant.workspace()

    def regressor(self, q, qd, qd_r, qdd, ws, out):
        if self.fault == "stale" and isinstance(ws, dict):  # a memo keyed by nothing
            if "y" not in ws:
                self.plant.regressor(q, qd, qd_r, qdd, self.plant.workspace(), out)
                ws["y"] = out.copy()
            out[:] = ws["y"]
            return
        self.plant.regressor(q, qd, qd_r, qdd, ws, out)
        if self.fault == "nan":
            out[0, 0] = np.nan
        if self.fault == "regressor":
            out += 1e-3 * qd[:, None]  # a velocity term the dynamics do not have

    def mass_matrix(self, pi, q, ws, out):
        self.plant.mass_matrix(self.truth if self.fault == "ignores_pi" else pi, q, ws, out)
        if self.fault == "asymmetric":
            out[0, -1] += 1e-3
        if self.fault == "mass":
            out *= 1.001  # symmetric, positive definite, and not the regressor's

    def forward_dynamics(self, pi, q, qd, tau, ws, out):
        self.plant.forward_dynamics(pi, q, qd, tau, ws, out)

    def hold_torque(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
        if self.fault == "hold":
            period = period * 1.001  # holds the torque a little too long
        return self.plant.hold_torque(pi, x, qdd, tau, period, sim, ws, stages, ode, state,
                                      out)


@pytest.mark.parametrize("fault,said", [
    ("workspace", "workspace: the same object twice"),
    ("regressor", "is not the torque forward dynamics took"),
    ("asymmetric", "not symmetric"),
    ("mass", "M(q) of the true parameters is not the regressor's"),
    ("ignores_pi", "M(q) of other parameters is not the regressor's"),
    ("stale", "a workspace used at another state gives another regressor"),
    ("nan", "not finite"),
    ("hold", "is not the motion of the forward dynamics"),
])
def test_the_check_names_what_a_broken_plant_breaks(fault, said):
    plant, pi = _plant("planar:paper-5.2")
    assert check_plant(_Broken(plant, None), pi, states=2) == []  # the wrapper alone: fine
    problems = check_plant(_Broken(plant, fault, pi), pi, states=2)
    assert problems and said in problems[0], problems  # first, what is wrong itself


def test_a_method_that_raises_is_a_problem_line_and_the_check_goes_on():
    plant, pi = _plant("planar:paper-5.2")
    problems = check_plant(plant, -pi, states=2)  # no physical arm: M not positive definite
    assert problems[0].startswith("state 0: M(q) not positive definite")
    assert any("the hold raised RuntimeError" in line for line in problems), problems


@pytest.mark.parametrize("bad,said", [
    ({"period": float("nan")}, "period: nan; allowed: a finite number > 0"),
    ({"tol": float("nan")}, "tol: nan"), ({"states": 0}, "states: 0; allowed: an integer >= 1"),
    ({"seed": -1}, "seed: -1"), ({"states": 2.5}, "states: 2.5"),
    ({"q_range": (1.0, -1.0)}, "q_range"),
])
def test_arguments_out_of_range_are_one_line(bad, said):
    plant, pi = _plant("planar:planar-2")
    with pytest.raises(ValueError, match=re.escape(said)):
        check_plant(plant, pi, **bad)


def test_the_check_is_deterministic_and_says_what_it_cannot_size():
    plant, pi = _plant("planar:planar-2")
    broken = _Broken(plant, "mass")
    assert check_plant(broken, pi, seed=3) == check_plant(broken, pi, seed=3)
    with pytest.raises(ValueError, match="n_joints"):
        check_plant(object(), np.zeros(4))

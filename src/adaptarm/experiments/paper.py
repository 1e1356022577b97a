"""Every experiment of section 5 as data, and the code that runs them all.

A :class:`RunSpec` names a built-in scenario and the changes that make one run;
:data:`RUNS` is the whole reproduction (figures 5-12, the laws, the comparators and
one run per reading of the paper that the spec leaves open). :func:`run_all` runs
them and returns their results keyed by run id.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: Comparator gains: the best of the coarse scan in ``examples/tune_comparators.py`` on
#: paper-5.1-unsupervised's arm, reference and initial estimates (the paper gives none;
#: the mass gains sit at the edge of that scan). Gamma per parameter [m1, m23, Izz, v1].
COMPARATOR_GAINS = {
    "craig": {"controller.adapt_gain": [100.0, 100.0, 1.0, 10.0], "controller.psi": 10.0},
    "slotine-li": {"controller.adapt_gain": [100.0, 100.0, 1.0, 10.0],
                   "controller.sl_lambda": 30.0, "controller.sl_kd": 100.0},
}

#: Fig. 10's horizons (section 5.2): N1 = 3, N2 = 0.
FIG10 = {"supervisor.n1": 3, "supervisor.n2": 0}


@dataclass(frozen=True)
class RunSpec:
    """One run of the reproduction.

    Attributes
    ----------
    id : str
        File-safe identifier (``runs/<id>.nc``, a row of ``metrics.csv``).
    scenario : str
        Built-in scenario it starts from.
    label : str
        Legend text.
    group : str
        ``"5.1"`` or ``"5.2"``: the experiment whose conditions it keeps.
    changes : dict
        Dotted-field changes applied to the scenario.
    """

    id: str
    scenario: str
    label: str
    group: str
    changes: dict = field(default_factory=dict)


def _comparators(group: str, scenario: str) -> list[RunSpec]:
    base = {"supervisor.parameter": "none", "sampling.law": "constant"}
    return [
        RunSpec(f"{group}-ct-true", scenario, "computed torque, true parameters", group,
                {**base, "controller.kind": "computed-torque", "controller.fixed": "true"}),
        RunSpec(f"{group}-ct-initial", scenario, "computed torque, initial estimates, "
                "no adaptation", group, {**base, "controller.kind": "computed-torque"}),
        RunSpec(f"{group}-craig", scenario, "Craig-Hsu-Sastry adaptive CT", group,
                {**base, "controller.kind": "craig", **COMPARATOR_GAINS["craig"]}),
        RunSpec(f"{group}-craig-gamma-1", scenario, "Craig-Hsu-Sastry, Gamma = 1 "
                "(untuned)", group, {**base, "controller.kind": "craig",
                                     "controller.adapt_gain": 1.0, "controller.psi": 10.0}),
        RunSpec(f"{group}-slotine-li", scenario, "Slotine-Li", group,
                {**base, "controller.kind": "slotine-li", **COMPARATOR_GAINS["slotine-li"]}),
    ]


RUNS: list[RunSpec] = [
    # section 5.1: supervision of c_k (Figs 5-9)
    RunSpec("5.1-unsupervised", "paper-5.1-unsupervised", "unsupervised, c_k = c_0 = 5e6",
            "5.1"),
    RunSpec("5.1-supervised-text", "paper-5.1", "supervised, N1 = 3, N2 = 1 (text)", "5.1"),
    RunSpec("5.1-supervised-captions", "paper-5.1-captions",
            "supervised, N1 = 5, N2 = 2 (captions)", "5.1"),
    RunSpec("5.1-supervised-m1-9.2", "paper-5.1", "supervised, m1_hat(0) = 9.2 (Fig. 9 text)",
            "5.1", {"estimator.p0": [9.2, 5.0, 1.0, 1.0]}),
    *[RunSpec(f"5.1-unsupervised-c0-{c0:g}", "paper-5.1-unsupervised",
              f"unsupervised, constant c_0 = {c0:g}", "5.1", {"estimator.c0": c0})
      for c0 in (1e4, 1e5)],
    *_comparators("5.1", "paper-5.1-unsupervised"),
    # section 5.2: supervision of c_k and of the period (Figs 10-12)
    RunSpec("5.2-unsupervised", "paper-5.2-unsupervised", "unsupervised, constant T_0", "5.2"),
    RunSpec("5.2-fixed-period", "paper-5.2-fixed-period",
            "c_k supervised (N1 = 5, N2 = 2), constant T_0", "5.2"),
    RunSpec("5.2-adaptive", "paper-5.2", "c_k supervised (N1 = 5, N2 = 2), Law 2", "5.2"),
    RunSpec("5.2-fig10-constant", "paper-5.2", "constant T_0 (N1 = 3, N2 = 0)", "5.2",
            {**FIG10, "sampling.law": "constant"}),
    RunSpec("5.2-fig10-adaptive", "paper-5.2", "adaptive sampling, Law 2 (N1 = 3, N2 = 0)",
            "5.2", FIG10),
    *[RunSpec(f"5.2-fig11-n1-{n1}", "paper-5.2", f"N1 = {n1}, N2 = 0", "5.2",
              {"supervisor.n1": n1, "supervisor.n2": 0}) for n1 in (0, 1, 6)],
    *[RunSpec(f"5.2-fig12-n2-{n2}", "paper-5.2", f"N1 = 5, N2 = {n2}", "5.2",
              {"supervisor.n1": 5, "supervisor.n2": n2}) for n2 in (0, 2, 3)],
    *[RunSpec(f"5.2-law{i}", f"paper-5.2-law{i}", f"Law {i}", "5.2") for i in range(1, 7)],
    RunSpec("5.2-n1-3-n2-1", "paper-5.2", "N1 = 3, N2 = 1 (N2 < N1)", "5.2",
            {"supervisor.n1": 3, "supervisor.n2": 1}),
    RunSpec("5.2-n1-1-n2-3", "paper-5.2", "N1 = 1, N2 = 3 (N2 > N1)", "5.2",
            {"supervisor.n1": 1, "supervisor.n2": 3}),
    RunSpec("5.2-lambda", "paper-5.2-lambda", "lambda_k supervised (Remark 4)", "5.2"),
    *_comparators("5.2", "paper-5.2-unsupervised"),
    # readings of the paper that the spec leaves open (each against its default)
    RunSpec("read-literal-rule", "paper-5.1", "literal rho rule", "5.1",
            {"supervisor.rule": "literal"}),
    RunSpec("read-quadratic-prediction", "paper-5.1-captions", "quadratic prediction", "5.1",
            {"supervisor.prediction": "quadratic"}),
    RunSpec("read-difference-acceleration", "paper-5.1", "finite-difference acceleration",
            "5.1", {"estimator.acceleration": "difference"}),
    RunSpec("read-filtered-acceleration", "paper-5.1", "filtered acceleration (2 ms)", "5.1",
            {"estimator.acceleration": "filtered"}),
    RunSpec("read-sign-coulomb", "paper-5.1", "exact sign Coulomb friction", "5.1",
            {"robot.coulomb": "sign"}),
    RunSpec("read-frobenius-norm", "paper-5.1", "Frobenius norm", "5.1",
            {"estimator.norm": "frobenius"}),
    RunSpec("read-error-in-degrees", "paper-5.2", "sampling error in degrees", "5.2",
            {**FIG10, "sampling.error_unit": "deg"}),
    RunSpec("read-no-trace-guard", "paper-5.2-lambda", "trace rule without the guard", "5.2",
            {"supervisor.trace_guard": "none"}),
]

#: Each open reading: (its run, the default run it is compared with, what differs).
READINGS = [
    ("read-literal-rule", "5.1-supervised-text",
     "rho rule: 'literal' (as printed; freezes once rho stops) vs 'direction-memory'"),
    ("read-quadratic-prediction", "5.1-supervised-captions",
     "error prediction: exact quadratic extrapolation vs the paper's Taylor form"),
    ("read-difference-acceleration", "5.1-supervised-text",
     "acceleration in the estimator's regressor: finite difference vs ideal sensor"),
    ("read-filtered-acceleration", "5.1-supervised-text",
     "acceleration: difference through a 2 ms low-pass vs ideal sensor"),
    ("read-sign-coulomb", "5.1-supervised-text",
     "Coulomb friction: exact sign vs tanh(qd / 0.01 rad/s)"),
    ("read-frobenius-norm", "5.1-supervised-text",
     "norm in ||W F W^T||: Frobenius vs spectral"),
    ("read-error-in-degrees", "5.2-fig10-adaptive",
     "sampling law's error in degrees (the unit of eqs. 19) vs radians"),
    ("read-no-trace-guard", "5.2-lambda",
     "Remark 4 without adaptarm's trace guard vs with it"),
    ("5.1-supervised-captions", "5.1-supervised-text",
     "5.1's horizons: N1 = 5, N2 = 2 (captions) vs N1 = 3, N2 = 1 (text)"),
    ("5.1-supervised-m1-9.2", "5.1-supervised-text",
     "5.1's m1_hat(0): 9.2 (Fig. 9's text) vs 10 (the initial vector)"),
]


#: Duration of every run in quick mode [s]: just past t_f, so every metric is defined.
QUICK_DURATION = 0.6


def configs(quick: bool = False):
    """The config of every run, keyed by run id; ``quick`` shortens each run."""
    from adaptarm.experiments import load_scenario

    out = {}
    for spec in RUNS:
        cfg = load_scenario(spec.scenario).with_changes(
            {**spec.changes, "name": spec.id,
             **({"simulation.duration": QUICK_DURATION} if quick else {})})
        out[spec.id] = cfg
    return out


def run_all(*, quick: bool = False, progress=None) -> dict:
    """Run every :data:`RUNS` entry; returns ``{run id: SimulationResult}``.

    ``progress(i, n, run_id)`` is called after each run.
    """
    from adaptarm.simulate import simulate

    cfgs = configs(quick)
    results = {}
    for i, (rid, cfg) in enumerate(cfgs.items()):
        results[rid] = simulate(cfg)
        if progress is not None:
            progress(i + 1, len(cfgs), rid)
    return results

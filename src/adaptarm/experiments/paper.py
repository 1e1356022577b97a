"""Every experiment of section 5 as data, and the code that runs them all.

A :class:`RunSpec` names a built-in scenario and the changes that make one run;
:data:`RUNS` is the reproduction at adaptarm's defaults (figures 5-12, the laws, the
comparators and their tuning grid, faults and noise, section 5.3's band and horizons,
and one run per reading of the paper that is an option, docs/readings.md).
:func:`all_runs` adds the variants that re-evaluate each verdict under each open
reading (:mod:`adaptarm.experiments.sensitivity`). :func:`run_all` runs them all and
returns their results keyed by run id.
"""

from __future__ import annotations

import functools

from adaptarm.experiments.grid import (
    BANDS,
    GRID,
    GRID_NOISE,
    LONG_N1,
    LONG_N2,
    RunSpec,
    band_id,
    grid_c0,
    grid_gamma,
)
from adaptarm.experiments.sensitivity import variant_specs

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



def _grid(group: str, scenario: str) -> list[RunSpec]:
    base = {"supervisor.parameter": "none", "sampling.law": "constant"}
    return [*[RunSpec(f"{group}-unsupervised-c0-{grid_c0(j):g}", scenario,
                      f"unsupervised, constant c_0 = {grid_c0(j):g}", group,
                      {"estimator.c0": grid_c0(j)}) for j in GRID[1:]],
            *[RunSpec(f"{group}-craig-gamma-{grid_gamma(j):g}", scenario,
                      f"Craig-Hsu-Sastry, Gamma = {grid_gamma(j):g} I" +
                      (" (untuned)" if j == 0 else ""), group,
                      {**base, "controller.kind": "craig", "controller.adapt_gain": grid_gamma(j),
                       "controller.psi": 10.0}) for j in GRID]]


def _comparators(group: str, scenario: str) -> list[RunSpec]:
    base = {"supervisor.parameter": "none", "sampling.law": "constant"}
    return [
        RunSpec(f"{group}-ct-true", scenario, "computed torque, true parameters", group,
                {**base, "controller.kind": "computed-torque", "controller.fixed": "true"}),
        RunSpec(f"{group}-ct-initial", scenario, "computed torque, initial estimates, "
                "no adaptation", group, {**base, "controller.kind": "computed-torque"}),
        RunSpec(f"{group}-craig", scenario, "Craig-Hsu-Sastry adaptive CT (81-set scan)",
                group, {**base, "controller.kind": "craig", **COMPARATOR_GAINS["craig"]}),
        RunSpec(f"{group}-slotine-li", scenario, "Slotine-Li (scan)", group,
                {**base, "controller.kind": "slotine-li", **COMPARATOR_GAINS["slotine-li"]}),
        *_grid(group, scenario),
    ]


#: Remark 4's trace rule alone: c_k unclipped (c_min only keeps it > 0 where
#: ||W F W^T|| = 0, c_max far above any value the rule gives) and no trace guard.
RULE_ALONE = {"supervisor.trace_guard": "none", "supervisor.c_min": 1e-12,
              "supervisor.c_max": 1e300}
#: Sensor noise of the noise runs (issue 9): 5 s, differenced accelerations, seed 1.
NOISE = {"faults.noise_qd": 1e-3, "faults.noise_q": 1e-5, "faults.seed": 1,
         "estimator.acceleration": "difference", "simulation.duration": 5.0}
#: Runs whose record may end early by design (the noise runs show the drift that stops
#: the plain estimator), or that may end "inaccurate" (fixed-step RK4 beyond the
#: tolerance: the plant the runs had before the error-controlled one); every other run
#: must end with status "ok".
MAY_STOP = ("5.2-noise-plain", "5.2-noise-dead-zone", "read-rk4-plant-5.1",
            "read-rk4-plant-5.2")
#: The fixed-step plant of the runs before 2026-12-24: RK4, 4 steps a period.
RK4_PLANT = {"simulation.integrator": "rk4", "simulation.substeps": 4}

def _bands() -> list[RunSpec]:
    return [RunSpec(band_id(b), "paper-5.2", f"Law 2, band T_0 (1 +- {b:.0%}) (N1 = 3, N2 = 0)",
                    "5.2", {**FIG10, "sampling.t_min": 6e-4 * (1 - b),
                            "sampling.t_max": 6e-4 * (1 + b)}) for b in BANDS]


def _long_horizons() -> list[RunSpec]:
    return [*[RunSpec(f"5.2-n1-{n}", "paper-5.2", f"N1 = {n}, N2 = 0", "5.2",
                      {"supervisor.n1": n, "supervisor.n2": 0}) for n in LONG_N1],
            *[RunSpec(f"5.2-n1-2-n2-{m}", "paper-5.2", f"N1 = 2, N2 = {m}", "5.2",
                      {"supervisor.n1": 2, "supervisor.n2": m}) for m in LONG_N2]]


RUNS: list[RunSpec] = [
    # section 5.1: supervision of c_k (Figs 5-9)
    RunSpec("5.1-unsupervised", "paper-5.1-unsupervised", "unsupervised, c_k = c_0 = 5e6",
            "5.1"),
    RunSpec("5.1-supervised-text", "paper-5.1", "supervised, N1 = 3, N2 = 1 (text)", "5.1"),
    RunSpec("5.1-supervised-captions", "paper-5.1-captions",
            "supervised, N1 = 5, N2 = 2 (captions)", "5.1"),
    RunSpec("5.1-supervised-m1-9.2", "paper-5.1", "supervised, m1_hat(0) = 9.2 (Fig. 9 text)",
            "5.1", {"estimator.p0": [9.2, 5.0, 1.0, 1.0]}),
    *_comparators("5.1", "paper-5.1-unsupervised"),
    RunSpec("5.1-ct-true-half-period", "paper-5.1-unsupervised",
            "computed torque, true parameters, T = T_0 / 2", "5.1",
            {"supervisor.parameter": "none", "controller.kind": "computed-torque",
             "controller.fixed": "true", "sampling.t0": 3e-4}),
    # section 5.2: supervision of c_k and of the period (Figs 10-12)
    RunSpec("5.2-unsupervised", "paper-5.2-unsupervised", "unsupervised, constant T_0", "5.2"),
    RunSpec("5.2-fixed-period", "paper-5.2-fixed-period",
            "c_k supervised (N1 = 5, N2 = 2), constant T_0", "5.2"),
    RunSpec("5.2-adaptive", "paper-5.2", "c_k supervised (N1 = 5, N2 = 2), Law 2", "5.2"),
    RunSpec("5.2-fig10-constant", "paper-5.2", "constant T_0 (N1 = 3, N2 = 0)", "5.2",
            {**FIG10, "sampling.law": "constant"}),
    RunSpec("5.2-fig10-adaptive", "paper-5.2", "adaptive sampling, Law 2 (N1 = 3, N2 = 0)",
            "5.2", FIG10),
    *[RunSpec(f"5.2-grid-noise-{t0 * 1e3:g}ms", "paper-5.2",
              f"constant T = {t0 * 1e3:g} ms (N1 = 3, N2 = 0)", "5.2",
              {**FIG10, "sampling.law": "constant", "sampling.t0": t0}) for t0 in GRID_NOISE],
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
    RunSpec("5.2-lambda-4s", "paper-5.2-lambda", "lambda_k supervised (Remark 4), 4 s", "5.2",
            {"simulation.duration": 4.0}),
    # Remark 4's rule alone where lambda_k stays off 1 - delta (c_k finite at every sample)
    RunSpec("5.2-lambda-rule-pinned-0.5", "paper-5.2-lambda",
            "the trace rule alone, lambda_k pinned at 0.5 (lambda_0 = 0.5, lam_max = 0.51)",
            "5.2", {**RULE_ALONE, "supervisor.lam_max": 0.51, "estimator.lam": 0.5}),
    RunSpec("5.2-lambda-rule-lam-bar-0.9", "paper-5.2-lambda",
            "the trace rule alone, lambda_bar = 0.9, 4 s", "5.2",
            {**RULE_ALONE, "supervisor.lam_bar": 0.9, "simulation.duration": 4.0}),
    # the +-20 % band, and horizons longer than six samples (section 5.3)
    *_bands(),
    *_long_horizons(),
    *_comparators("5.2", "paper-5.2-unsupervised"),
    # faults and noise (issue 9): drops and NaN readings, and noise on q, qd
    RunSpec("5.2-faults", "paper-5.2", "5 % dropped, 1 % NaN readings", "5.2",
            {"faults.drop_rate": 0.05, "faults.nonfinite_rate": 0.01}),
    RunSpec("5.2-noise-plain", "paper-5.2-unsupervised", "noise, plain estimator", "5.2", NOISE),
    RunSpec("5.2-noise-dead-zone", "paper-5.2-unsupervised", "noise, dead zone 1 N m", "5.2",
            {**NOISE, "estimator.dead_zone": 1.0}),
    RunSpec("5.2-noise-projection", "paper-5.2-unsupervised", "noise, projection", "5.2",
            {**NOISE, "estimator.p_min": [3.0, 2.0, 0.05, 0.1],
             "estimator.p_max": [6.0, 5.0, 0.2, 1.0]}),
    # readings of the paper that are options (each against its default)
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
    RunSpec("read-start-zero-5.2-unsupervised", "paper-5.2-unsupervised",
            "reference acceleration zeroed at t = 0", "5.2",
            {"trajectory.start_acceleration": "zero"}),
    RunSpec("read-start-zero-5.2", "paper-5.2-fixed-period",
            "reference acceleration zeroed at t = 0", "5.2",
            {"trajectory.start_acceleration": "zero"}),
    RunSpec("read-updated-estimate-5.1", "paper-5.1", "torque with P_hat_(k+1)", "5.1",
            {"estimator.torque_estimate": "updated"}),
    RunSpec("read-updated-estimate-5.2", "paper-5.2-fixed-period",
            "torque with P_hat_(k+1)", "5.2", {"estimator.torque_estimate": "updated"}),
    RunSpec("read-no-trace-guard", "paper-5.2-lambda", "trace rule, c_k clipped, no guard",
            "5.2", {"supervisor.trace_guard": "none"}),
    RunSpec("read-rule-alone", "paper-5.2-lambda", "the paper's trace rule alone", "5.2",
            RULE_ALONE),
    RunSpec("read-rule-alone-4s", "paper-5.2-lambda", "the paper's trace rule alone, 4 s",
            "5.2", {**RULE_ALONE, "simulation.duration": 4.0}),
    RunSpec("read-lambda-g-c-bar", "paper-5.2-lambda", "g_k with c_bar", "5.2",
            {"supervisor.lambda_g": "c_bar"}),
    RunSpec("read-closed-lambda-bound", "paper-5.2-lambda",
            "the trace rule alone, lambda_k = 1 - delta at the top (closed), 4 s", "5.2",
            {**RULE_ALONE, "simulation.duration": 4.0, "supervisor.lambda_bound": "closed"}),
    *[RunSpec(f"read-5.1-period-{t0 * 1e3:g}ms", "paper-5.1", f"5.1 at T = {t0 * 1e3:g} ms",
              "5.1", {"sampling.t0": t0}) for t0 in (5e-4, 7e-4)],
    RunSpec("read-gamma-5.2", "paper-5.2-fixed-period", "gamma_k supervised instead of c_k",
            "5.2", {"supervisor.parameter": "gamma"}),
    RunSpec("read-rk4-plant-5.1", "paper-5.1", "plant by fixed-step RK4 (4 a period)", "5.1",
            RK4_PLANT),
    RunSpec("read-rk4-plant-5.2", "paper-5.2", "plant by fixed-step RK4 (4 a period)", "5.2",
            RK4_PLANT),
]

#: Each open reading: (its run, the default run it is compared with, what differs, the
#: detail computed for it: "" or "trace", "ratio-5.2" (supervised / unsupervised ISE)).
READINGS = [
    ("read-start-zero-5.2-unsupervised", "5.2-unsupervised",
     "reference acceleration at t = 0: zero vs the cubic's own (5.2, unsupervised)", ""),
    ("read-start-zero-5.2", "5.2-fixed-period",
     "reference acceleration at t = 0: zero vs the cubic's own (5.2, c_k supervised)",
     "ratio-5.2"),
    ("read-updated-estimate-5.1", "5.1-supervised-text",
     "torque (2) at t_k with P_hat_{k+1} vs with P_hat_k (5.1, supervised)", ""),
    ("read-updated-estimate-5.2", "5.2-fixed-period",
     "torque (2) at t_k with P_hat_{k+1} vs with P_hat_k (5.2, supervised)", ""),
    ("read-no-trace-guard", "5.2-lambda",
     "Remark 4: c_k clipped to [c_min, c_max], no trace guard vs with the guard", "trace"),
    ("read-rule-alone", "5.2-lambda",
     "Remark 4: the trace rule alone (c_k unclipped, no guard) vs adaptarm's", "trace"),
    ("read-rule-alone-4s", "5.2-lambda-4s",
     "Remark 4: the trace rule alone vs adaptarm's, over 4 s", "trace"),
    ("read-lambda-g-c-bar", "5.2-lambda",
     "Remark 4: g_k with c_bar vs with lambda_bar", ""),
    ("read-closed-lambda-bound", "read-rule-alone-4s",
     "Remark 4, the rule alone over 4 s: lambda_k = 1 - delta at the top (the printed "
     "clip, closed) vs lambda_{k-1} kept there ([delta, 1 - delta), half-open)", "trace"),
    ("read-5.1-period-0.5ms", "5.1-supervised-text",
     "5.1's sampling period (none in the paper): 0.5 ms vs 5.2's T_0 = 0.6 ms", ""),
    ("read-5.1-period-0.7ms", "5.1-supervised-text",
     "5.1's sampling period (none in the paper): 0.7 ms vs 5.2's T_0 = 0.6 ms", ""),
    ("read-gamma-5.2", "5.2-fixed-period",
     "free parameter supervised: gamma_k (the correction's step) vs c_k (5.2)", ""),
    ("read-literal-rule", "5.1-supervised-text",
     "rho rule: 'literal' (as printed; freezes once rho stops) vs 'direction-memory'", ""),
    ("read-quadratic-prediction", "5.1-supervised-captions",
     "error prediction: exact quadratic extrapolation vs the paper's Taylor form", ""),
    ("read-difference-acceleration", "5.1-supervised-text",
     "acceleration in the estimator's regressor: finite difference vs ideal sensor", ""),
    ("read-filtered-acceleration", "5.1-supervised-text",
     "acceleration: difference through a 2 ms low-pass vs ideal sensor", ""),
    ("read-sign-coulomb", "5.1-supervised-text",
     "Coulomb friction: exact sign vs tanh(qd / 0.01 rad/s)", ""),
    ("read-frobenius-norm", "5.1-supervised-text",
     "norm in ||W F W^T||: Frobenius vs spectral", ""),
    ("read-error-in-degrees", "5.2-fig10-adaptive",
     "sampling law's error in degrees (the unit of eqs. 19) vs radians", ""),
    ("5.1-supervised-captions", "5.1-supervised-text",
     "5.1's horizons: N1 = 5, N2 = 2 (captions) vs N1 = 3, N2 = 1 (text)", ""),
    ("5.1-supervised-m1-9.2", "5.1-supervised-text",
     "5.1's m1_hat(0): 9.2 (Fig. 9's text) vs 10 (the initial vector)", ""),
    ("read-rk4-plant-5.1", "5.1-supervised-text",
     "plant between samples: fixed-step RK4, 4 a period, vs error-controlled (5.1)", ""),
    ("read-rk4-plant-5.2", "5.2-adaptive",
     "plant between samples: fixed-step RK4, 4 a period, vs error-controlled (5.2)", ""),
]


#: Duration of every run in quick mode [s]: just past t_f, so every metric is defined.
QUICK_DURATION = 0.6


def _base_configs() -> dict:
    from adaptarm.experiments import load_scenario

    return {spec.id: load_scenario(spec.scenario).with_changes({**spec.changes,
                                                               "name": spec.id})
            for spec in RUNS}


@functools.cache
def all_runs() -> tuple[RunSpec, ...]:
    """:data:`RUNS`, then the readings' variants (ids ``<run>@<reading>``).

    The variants re-evaluate each verdict under each open reading
    (:mod:`adaptarm.experiments.sensitivity`).
    """
    return (*RUNS, *variant_specs(RUNS, _base_configs()))


def configs(quick: bool = False):
    """The config of every run of :func:`all_runs`, keyed by run id; ``quick`` shortens each."""
    from adaptarm.experiments import load_scenario

    return {spec.id: load_scenario(spec.scenario).with_changes(
        {**spec.changes, "name": spec.id,
         **({"simulation.duration": QUICK_DURATION} if quick else {})})
        for spec in all_runs()}


def run_all(*, quick: bool = False, progress=None, each=None) -> dict:
    """Run every :func:`all_runs` entry; returns ``{run id: SimulationResult}``.

    ``progress(done, total)`` (runs) is called after each run (:mod:`adaptarm.progress`);
    run ``done`` was ``all_runs()[done - 1]``. ``each(results)`` is called after each run
    too, with the runs so far (run id -> SimulationResult, in :func:`all_runs` order).
    """
    from adaptarm.simulate import simulate

    cfgs = configs(quick)
    results = {}
    for i, (rid, cfg) in enumerate(cfgs.items()):
        results[rid] = simulate(cfg)
        if progress is not None:
            progress(i + 1, len(cfgs))
        if each is not None:
            each(results)
    return results

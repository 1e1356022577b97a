"""A :class:`~adaptarm.config.Config` made into the loop's structures (model, data, record).

The robot comes from :func:`adaptarm.build.build_robot` (cached: shared by every run
with the same robot section, so the arrays taken from it are copied); everything else
is built per run, or, given a :class:`Memo` (:func:`adaptarm.simulate_batch` keeps one
a batch), taken from the run before where the sections it is made of are the same.
The structures are documented in :mod:`adaptarm.structures`.
"""

from __future__ import annotations

import os

import numpy as np

from adaptarm.build import build_robot, content_key
from adaptarm.control.supervisor import is_diagonal
from adaptarm.enums import (
    Acceleration,
    ControllerKind,
    Integrator,
    LambdaBound,
    Law,
    Norm,
    Prediction,
    Rule,
    Schedule,
    StartAcceleration,
    Status,
    Supervised,
    TorqueEstimate,
    TraceGuard,
)
from adaptarm.metrics import metric_accumulators
from adaptarm.plants.integrators import ode_workspace
from adaptarm.references import as_model, reference
from adaptarm.structures import (
    CLOCK,
    EVENTS,
    INTEGRATOR,
    MEMORY,
    SCALARS,
    ControllerData,
    ControllerModel,
    Data,
    EstimatorModel,
    FaultModel,
    Model,
    Packed,
    PlantData,
    Recording,
    SafetyModel,
    SamplingModel,
    SimulationModel,
    SupervisorModel,
    clone,
    pack,
    records,
    reset,
)
from adaptarm.values import diagonal, initial_gain, square_matrix


def _capacity(cfg, n: int, r: int) -> int:
    """Samples the full record holds: the most the run can take, plus two.

    Raises
    ------
    ValueError
        If those arrays would not fit in this machine's memory.
    """
    from adaptarm.outpaths import record_shape

    sim = cfg.simulation
    cap, floats = record_shape(cfg, n, r)
    need = 8.0 * cap * floats
    try:
        have = float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):  # no sysconf (Windows): no check
        have = np.inf
    if need > have:
        raise ValueError(
            f"simulation.duration: {sim.duration} s at periods down to "
            f"{cfg.sampling.shortest()} s is up to {cap} samples, a full record of "
            f"{need / 2**30:.3g} GiB, more than this machine's {have / 2**30:.3g} GiB; "
            "allowed: a shorter duration, a longer shortest period (sampling.t0, t_min or "
            "periods), or the lean mode (metrics only)")
    return cap


class Memo:
    """The last structures :func:`prepare` made, for the next run to share or copy.

    Each piece of a run's structures is keyed by the robot build and the content of
    the settings sections it is made of (:func:`~adaptarm.build.content_key`, exact): a
    run whose sections are the same as the run before's takes that run's piece: the
    model's (constant: the loop never writes it) as it is, the data's (mutable) as a
    copy. A batch's runs typically differ in a field or two (a seed, a gain), so most
    pieces are shared. One entry a piece, so its memory is that of one run (and, when
    lending, of the runs lent and released). Threads may share one: a race only builds
    a piece again.

    A lean run's data and record are one buffer (:class:`~adaptarm.structures.Packed`).
    With ``lend=True`` (:func:`adaptarm.simulate_batch`'s memo) they are lent: once the
    run's result is out (a lean result keeps copies only), the caller hands them back
    with :meth:`release`, and the next run of the same template takes them reset to it
    (one copy of the buffer, instead of a copy of each of its 25 arrays). Without, each
    run gets a copy of its own and owes nothing.
    """

    def __init__(self, *, lend: bool = False):
        self.lend = bool(lend)
        self._last = {}
        self._lent = {}    # id(data) -> (template, packed), while its run runs
        self._spare = []   # (template, packed) of finished lean runs

    def fresh(self, template: Packed) -> Packed:
        """A copy of ``template``: a released one reset to it, or a new one (lent if lending)."""
        if not self.lend:
            return clone(template)
        while True:
            try:
                was, packed = self._spare.pop()
            except IndexError:  # none left (another thread may have taken the last)
                packed = clone(template)
                break
            if was is template:  # else: of a template no longer in use, dropped
                reset(packed, template)
                break
        self._lent[id(packed.parts[0])] = (template, packed)
        return packed

    def release(self, data) -> None:
        """Take back the lent structures of a finished lean run, ``data`` its :class:`Data`.

        Once, when the run's result is out: nothing of them may be used afterwards, as
        the next run takes them. Structures not lent (or already released) are ignored.
        """
        lent = self._lent.pop(id(data), None)
        if lent is not None:
            self._spare.append(lent)

    def get(self, name: str, rob, key: tuple, make):
        """The piece ``name`` for ``(rob, *key)``: the last one made if its key is the same."""
        hit = self._last.get(name)
        if hit is not None and hit[0] is rob and hit[1] == key:
            return hit[2]
        value = make()
        self._last[name] = (rob, key, value)
        return value


def _fresh(structure):
    """A copy of a structure of arrays (named tuples, nested), for mutable data."""
    return type(structure)(*(v.copy() if isinstance(v, np.ndarray) else
                             _fresh(v) if hasattr(v, "_fields") else v for v in structure))


def _supervisor(cfg, f0, n: int) -> SupervisorModel:
    sv, e = cfg.supervisor, cfg.estimator
    lam_min, lam_max = sv.bounds()
    q_c = square_matrix(sv.q_c, n, "supervisor.q_c")
    q_p = square_matrix(sv.q_p, n, "supervisor.q_p")
    return SupervisorModel(
        parameter=Supervised.of(sv.parameter), active=bool(sv.active), n1=int(sv.n1),
        n2=int(sv.n2), sigma=float(sv.sigma), q_c=q_c, q_p=q_p,
        q_c_diagonal=bool(is_diagonal(q_c)), q_p_diagonal=bool(is_diagonal(q_p)),
        prediction=Prediction.of(sv.prediction), rule=Rule.of(sv.rule),
        rise_tol=float(sv.rise_tol), rho0=float(sv.rho0), delta_rho=float(sv.delta_rho),
        k_bound=float(sv.k_bound), c_bar=float(sv.c_bar), c_min=float(sv.c_min),
        c_max=float(sv.c_max), c0=float(e.c0), lam0=float(e.lam), gamma0=float(e.gamma),
        lam_bar=float(sv.lam_bar), lam_min=float(lam_min), lam_max=float(lam_max),
        delta=float(sv.delta),
        trace_bound=float(sv.trace_bound if sv.trace_bound is not None else np.trace(f0)),
        trace_guard=TraceGuard.of(sv.trace_guard), gamma_bar=float(sv.gamma_bar),
        gamma_min=float(sv.gamma_min), gamma_max=float(sv.gamma_max),
        g_offset=float(sv.lam_bar if sv.parameter == "lambda" and sv.lambda_g == "lam_bar"
                       else sv.c_bar),
        lam_bound=LambdaBound.of(sv.lambda_bound))


def _sampling(cfg) -> SamplingModel:
    smp = cfg.sampling
    periods = smp.periods if smp.law == "sequence" else [smp.t0]
    return SamplingModel(
        law=Law.of(smp.law), periods=np.array(periods, float), t0=float(smp.t0),
        t_min=float(smp.t_min), t_max=float(smp.t_max), c=float(smp.c), beta=float(smp.beta),
        joint=smp.joint - 1 if smp.error == "joint" else -1,
        unit_scale=1.0 if smp.error_unit == "rad" else 180.0 / np.pi,
        schedule=Schedule.of(smp.schedule), schedule_tau=float(smp.schedule_tau),
        stop_time=float(smp.stop_time))


def build_model(cfg, *, lean: bool = False, memo: Memo | None = None) -> tuple[Model, object]:
    """The constant :class:`~adaptarm.structures.Model` of a run, and its robot build.

    Derived fields are filled (:meth:`~adaptarm.config.Config.resolved`) and scalars
    broadcast to every joint. ``memo``: see :class:`Memo`.
    """
    cfg = cfg.checked().resolved()
    rob = build_robot(cfg.robot)
    return _model(cfg, rob, lean, memo, _keys(cfg, memo)), rob


def _keys(cfg, memo) -> dict | None:
    """The content of each of :data:`SECTIONS` (a resolved ``cfg``), where there is a memo."""
    return None if memo is None else {name: content_key(getattr(cfg, name))
                                      for name in SECTIONS}


#: The settings sections the structures are made of, besides the robot's.
SECTIONS = ("trajectory", "controller", "estimator", "supervisor", "sampling", "faults",
            "simulation")


def _model(cfg, rob, lean, memo, keys) -> Model:
    """:func:`build_model`'s model, each piece from ``memo`` where its sections are the same."""
    n, r = rob.n_joints, len(rob.unknown)
    ctl, e, sim, tr, fl = (cfg.controller, cfg.estimator, cfg.simulation, cfg.trajectory,
                           cfg.faults)

    def piece(name, sections, make):
        if memo is None:
            return make()
        return memo.get(name, rob, tuple(keys[s] for s in sections) + (lean,), make)

    return Model(
        plant=piece("plant", (), rob.plant),
        trajectory=piece("trajectory", ("trajectory",), lambda: as_model(
            reference(tr, n), StartAcceleration.of(tr.start_acceleration))),
        controller=piece("controller", ("controller",), lambda: ControllerModel(
            ControllerKind.of(ctl.kind), rob.a_unknown.copy(), rob.pi_known.copy(),
            *(a.copy() for a in rob.split),
            diagonal(ctl.kp, n, "controller.kp"), diagonal(ctl.kv, n, "controller.kv"),
            diagonal(ctl.adapt_gain, r),
            diagonal(ctl.psi, n), diagonal(ctl.sl_lambda, n), diagonal(ctl.sl_kd, n))),
        estimator=piece("estimator", ("estimator",), lambda: EstimatorModel(
            Norm.of(e.norm), Acceleration.of(e.acceleration), float(e.acceleration_filter_tau),
            float(e.dead_zone), TorqueEstimate.of(e.torque_estimate),
            np.array(e.p_min, float) if e.p_min is not None else np.full(r, -np.inf),
            np.array(e.p_max, float) if e.p_max is not None else np.full(r, np.inf))),
        supervisor=piece("supervisor", ("supervisor", "estimator"),
                         lambda: _supervisor(cfg, initial_gain(e.f0, r), n)),
        sampling=piece("sampling", ("sampling",), lambda: _sampling(cfg)),
        faults=piece("faults", ("faults",), lambda: FaultModel(
            int(fl.seed), float(fl.noise_q), float(fl.noise_qd),
            2 * np.pi / fl.encoder_counts if fl.encoder_counts else 0.0,
            float(fl.drop_rate), float(fl.nonfinite_rate))),
        safety=piece("safety", ("controller", "simulation"), lambda: SafetyModel(
            diagonal(ctl.tau_max, n) if ctl.tau_max is not None else np.full(n, np.inf),
            float(sim.max_abs_q), float(sim.max_abs_qd), float(sim.max_abs_p),
            bool(sim.check_mass_matrix))),
        simulation=piece("simulation", ("simulation",), lambda: SimulationModel(
            float(sim.duration), Integrator.of(sim.integrator), float(sim.rtol),
            float(sim.atol), int(sim.max_steps), int(sim.substeps), bool(lean),
            rob.event_times.copy(), rob.event_pis.copy())))


def controller_data(cfg, rob) -> ControllerData:
    """The controller's data at sample 0: initial estimate, gain and supervisor memory."""
    cfg = cfg.resolved()
    n, r = rob.n_joints, len(rob.unknown)
    e, sv, sim = cfg.estimator, cfg.supervisor, cfg.simulation
    clock = records(CLOCK, period=cfg.sampling.t0, status=Status.OK)
    memory = records(MEMORY, rho1=sv.rho0, rho2=sv.rho0 - sv.delta_rho, direction=1.0,
                     prev=e.lam if sv.parameter == "lambda" else e.gamma, c=e.c0,
                     lam=e.lam, gamma=e.gamma)
    p0 = np.array(e.p0, float) if rob.reduction is None else rob.reduction.reduce(e.p0)
    if cfg.controller.kind == "computed-torque" and cfg.controller.fixed == "true":
        p0 = rob.p_true.copy()
    h_len = max(sv.n1, 2) + 1
    # unset: the reference's rate at t = 0 (0 but for a Fourier series or a file in motion)
    qd_init = (diagonal(sim.initial_qd, n, "simulation.initial_qd")
               if sim.initial_qd is not None else reference(cfg.trajectory, n).rate0.copy())
    return ControllerData(clock=clock, memory=memory, p_hat=p0, f=initial_gain(e.f0, r),
                          tau_prev=np.zeros(n), qd_prev=qd_init, acc=np.zeros(n),
                          hist_e=np.zeros((h_len, n)), hist_t=np.zeros(h_len))


def prepare(cfg, *, lean: bool = False,
            memo: Memo | None = None) -> tuple[Model, Data, Recording, dict]:
    """The loop's structures for ``cfg``.

    Parameters
    ----------
    cfg : Config
        The run.
    lean : bool
        Record nothing per sample (a ring of two samples) and keep only the running
        metrics: memory constant in the run's length.
    memo : Memo, optional
        Structures of the run before, shared (the model's) or copied (the data and the
        record) where they are made of the same sections: the same structures, made in
        a fraction of the time (:func:`adaptarm.simulate_batch`). A memo that lends
        (``Memo(lend=True)``) may give a lean run the data and record of a run that
        :meth:`Memo.release` handed back, reset; the caller then releases these once
        the run's result is out.

    Returns
    -------
    model : Model
    data : Data
    record : Recording
    meta : dict
        ``arm`` (the resolved model), ``unknown`` (estimated parameter names), ``base``
        (the base-parameter reduction or None), ``p_true`` (their true values after
        the last event), ``truths`` (the named unknowns' true values from t = 0 and
        from each event, read-only: :attr:`adaptarm.build.RobotBuild.named_truths`),
        ``config`` (``cfg.resolved()``: what runs).
    """
    cfg = cfg.checked().resolved()
    if not lean:  # a record too large for memory, refused before it is allocated
        from adaptarm.outpaths import check_record

        check_record(cfg)
    rob = build_robot(cfg.robot)
    keys = _keys(cfg, memo)
    model = _model(cfg, rob, lean, memo, keys)

    def make():
        return _data_and_record(cfg, rob, lean)

    if memo is None:
        data, record = make()
    else:  # the data are the controller's, the plant's and the record's sections'
        sim = cfg.simulation  # of it, a lean run's data read the initial state only
        key = tuple(keys[name] for name in ("estimator", "supervisor", "sampling",
                                             "controller", "trajectory")) + (
            (sim.initial_q_deg, sim.initial_qd) if lean else keys["simulation"],)
        made = memo.get("data", rob, key + (lean,), (lambda: pack(make())) if lean else make)
        data, record = memo.fresh(made).parts if lean else (_fresh(v) for v in made)
    meta = {"arm": rob.arm, "unknown": rob.unknown, "base": rob.reduction,
            "p_true": rob.p_final.copy(), "truths": rob.named_truths, "config": cfg}
    return model, data, record, meta


def _data_and_record(cfg, rob, lean) -> tuple[Data, Recording]:
    """:func:`prepare`'s data and record at sample 0."""
    n, r = rob.n_joints, len(rob.unknown)
    sim, tr = cfg.simulation, cfg.trajectory
    q_init = (np.deg2rad(diagonal(sim.initial_q_deg, n, "simulation.initial_q_deg"))
              if sim.initial_q_deg is not None else reference(tr, n).start.copy())
    ctl = controller_data(cfg, rob)
    plant = PlantData(x=np.concatenate([q_init, ctl.qd_prev]), qdd=np.zeros(n),
                      pi=rob.standard.copy(), events=records(EVENTS),
                      integrator=records(INTEGRATOR), ode=ode_workspace(n))
    data = Data(controller=ctl, plant=plant, metrics=metric_accumulators(n, r))
    cap = 2 if lean else _capacity(cfg, n, r)
    try:
        record = Recording(np.zeros(cap), *(np.zeros((cap, n)) for _ in range(6)),
                           np.zeros((cap, r)), records(SCALARS, cap),
                           np.zeros((cap if (sim.record_covariance and not lean) else 0, r, r)))
    except MemoryError:  # fits the machine, not the memory free now
        raise ValueError(
            f"simulation.duration: the full record of {cap} samples does not fit in the "
            "memory free now; allowed: a shorter run, a longer period, or the lean mode "
            "(metrics only: simulate(..., lean=True))") from None
    return data, record

"""The record of a run: named arrays, metrics, NetCDF save/load and quick plots.

Schema of :meth:`SimulationResult.to_dataset` (dims ``k`` sample, ``joint``, ``param``):

=============  ===========  ================================================
variable       dims         meaning
=============  ===========  ================================================
``t``          (k)          sample instant t_k [s] (coordinate)
``q, qd``      (k, joint)   measured angle [rad] and rate [rad/s] at t_k
``q_ref`` ...  (k, joint)   reference angle, rate, acceleration at t_k
``tau``        (k, joint)   torque held on [t_k, t_{k+1}) [N m]
``p_hat``      (k, param)   estimate used at t_k [SI]
``period``     (k)          T_k = t_{k+1} - t_k [s]
``period_law_  (k)          T_bar_k, the law's value before saturation [s]
raw``                       (= T_k for the fixed laws)
``c``, ``lam`` (k)          free parameter c_k and forgetting factor lambda_k
``gamma``      (k)          step gamma_k of the parameter correction
``wfw_norm``   (k)          ||W_k F_k W_k^T|| (NaN at k = 0: no update there)
``trace_f``    (k)          trace(F_k)
``loss``       (k)          supervisor loss J_k (computed with the configured
                            horizons, also when supervision is off)
``loss_pred``  (k)          the predicted part of J_k (errors E_{k+1..k+N2})
``rho``        (k)          rho_k of the supervisor
``supervisor_  (k)          move of rho at k: -1, 0, +1
action``
``trace_guard`` (k)         1 where the trace guard rescaled F_{k+1}, else 0
``fault``      (k)          0 reading ok, 1 dropped, 2 non-finite reading rejected
``plant_steps`` (k)         the plant integrator's steps over [t_k, t_{k+1})
``plant_evals`` (k)         its forward-dynamics evaluations there
``plant_implicit`` (k)      how many of the steps were implicit (Rosenbrock)
``plant_error`` (k)         the largest local error estimate of those steps over
                            the tolerance (<= 1: within simulation.rtol/atol)
``plant_stiffness`` (k)     the largest stiffness estimate h lambda of a step
``f``          (k, param,   F_k, only with ``simulation.record_covariance``
               param2)
``information`` (window,    sum of W_k^T W_k (the estimator's regressors) over
               param, p.2)  the run and its first second (regressor_condition)
=============  ===========  ================================================

Attributes: ``config`` (full TOML), ``adaptarm_version``, ``status``, ``warnings``,
``p_true``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from adaptarm.accuracy import undefined_when_stopped
from adaptarm.metrics import compute_metrics
from adaptarm.structures import SCALAR_VARS

#: Per-joint variables of the record, in order.
JOINT_VARS = ("q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau")
#: Variables of the record, in order (``t`` the coordinate; ``f`` optional).
RECORD_VARS = JOINT_VARS + ("p_hat",) + SCALAR_VARS

_LEAN = ("a lean result (simulate(..., lean=True)) has no per-sample record; run without "
         "lean=True to get one")

Array = np.ndarray | None


@dataclass(eq=False)
class SimulationResult:
    """A run's record: named arrays indexed by sample k, plus its config and status.

    Every array of the module schema is an attribute (``res.q``, ``res.period``, ...):
    shape (K,) or (K, n) or (K, r); all None for a lean run, ``f`` None unless
    recorded. :attr:`arrays` gives them as a dict.

    Attributes
    ----------
    config : Config
        The configuration that produced it (:meth:`~adaptarm.config.Config.resolved`).
    param_names : tuple of str
        Names of the estimated parameters.
    p_true : ndarray, shape (r,)
        True values of the estimated parameters (after the plant's last event).
    status : str
        ``"ok"``; or why the run stopped early (``"diverged: ..."``, ``"stopped:
        ..."``); or ``"inaccurate: ..."``, a run that went to its end on a plant whose
        fixed-step integrator (``simulation.integrator = "rk4"``) was unstable or
        missed the tolerance (:func:`adaptarm.accuracy.plant_warnings`).
    warnings : tuple of str
        What the run's numbers may not be, one line each: what reading the robot's URDF
        changed (:attr:`adaptarm.build.RobotBuild.warnings`), the plant integrator's
        problems, and :data:`adaptarm.accuracy.NOTHING_TO_LEARN` where the estimator
        starts at the truth and the truth never changes.
    wall_time : float
        Seconds the run took in :func:`adaptarm.simulate`, without ``compile_time``.
    final_p_hat : ndarray, shape (r,)
        Estimate after the last update.
    engine : str
        ``"compiled"``, ``"python"`` or ``"python, then compiled"`` (:mod:`adaptarm.engine`).
    compile_time : float
        Seconds spent building (or loading from Numba's cache) the compiled loop.
    """

    config: object
    param_names: tuple
    p_true: np.ndarray
    status: str
    wall_time: float
    final_p_hat: np.ndarray
    engine: str = "compiled"
    compile_time: float = 0.0
    warnings: tuple = ()
    t: Array = None                 #: (K,) sample instants t_k [s]
    q: Array = None                 #: (K, n) plant angles at t_k [rad]
    qd: Array = None                #: (K, n) plant rates [rad/s]
    q_ref: Array = None             #: (K, n) reference [rad]
    qd_ref: Array = None            #: (K, n) [rad/s]
    qdd_ref: Array = None           #: (K, n) [rad/s^2]
    tau: Array = None               #: (K, n) torque held on [t_k, t_{k+1}) [N m]
    p_hat: Array = None             #: (K, r) estimate used at t_k
    period: Array = None            #: (K,) T_k [s]
    period_law_raw: Array = None    #: (K,) the law's T_bar_k [s]
    c: Array = None                 #: (K,) c_k
    lam: Array = None               #: (K,) lambda_k
    gamma: Array = None             #: (K,) gamma_k
    wfw_norm: Array = None          #: (K,) ||W_k F_k W_k^T||
    trace_f: Array = None           #: (K,) trace(F_k)
    loss: Array = None              #: (K,) J_k
    loss_pred: Array = None         #: (K,) J_k's predicted part
    rho: Array = None               #: (K,) rho_k
    supervisor_action: Array = None  #: (K,) rho's move: -1, 0, +1
    trace_guard: Array = None       #: (K,) 1 where the trace guard acted
    fault: Array = None             #: (K,) the reading's fault code
    plant_steps: Array = None       #: (K,) the plant integrator's steps on [t_k, t_{k+1})
    plant_evals: Array = None       #: (K,) its forward-dynamics evaluations
    plant_implicit: Array = None    #: (K,) its implicit steps
    plant_error: Array = None       #: (K,) its largest error estimate over the tolerance
    plant_stiffness: Array = None   #: (K,) its largest stiffness estimate h lambda
    f: Array = None                 #: (K, r, r) F_k, with simulation.record_covariance
    #: (2, r, r) sum of W_k^T W_k over the run and its first second (lean runs too)
    information: Array = None
    _metrics: dict | None = field(default=None, repr=False)

    @classmethod
    def from_arrays(cls, arrays: dict | None, **kwargs) -> SimulationResult:
        """A result from a dict of the schema's arrays (None: a lean result)."""
        return cls(**kwargs, **(arrays or {}))

    @property
    def arrays(self) -> dict | None:
        """The record as ``{name: array}`` (``t``, :data:`RECORD_VARS`, ``f``); None if lean."""
        if self.t is None:
            return None
        return {name: getattr(self, name) for name in ("t",) + RECORD_VARS + ("f",)}

    def to_pandas(self):
        """The record as a :class:`pandas.DataFrame`, a row a sample, indexed by ``t``.

        Columns: ``q_1`` ... ``tau_n`` (joints 1-based), ``p_hat_<name>`` per estimated
        parameter, and the per-sample scalars by name (``period``, ``c``, ...). F_k is
        left out (see :meth:`to_dataset`).

        Raises
        ------
        ValueError
            For a lean result (no per-sample record).
        """
        import pandas as pd

        if self.t is None:
            raise ValueError(_LEAN)
        cols = {}
        for name in JOINT_VARS:
            arr = getattr(self, name)
            for j in range(arr.shape[1]):
                cols[f"{name}_{j + 1}"] = arr[:, j]
        for i, pname in enumerate(self.param_names):
            cols[f"p_hat_{pname}"] = self.p_hat[:, i]
        for name in SCALAR_VARS:
            cols[name] = getattr(self, name)
        return pd.DataFrame(cols, index=pd.Index(self.t, name="t"))

    @property
    def metrics(self) -> dict:
        """Metrics dict, as written to ``metrics.json`` (see :func:`compute_metrics`).

        A run that stopped early has its tracking and estimation metrics NaN
        (:func:`adaptarm.accuracy.undefined_when_stopped`), in a lean run's as in a full one's.
        """
        if self._metrics is None:
            a = self.arrays
            m = compute_metrics(t=a["t"], q=a["q"], q_ref=a["q_ref"], tau=a["tau"],
                                period=a["period"], p_final=self.final_p_hat, p_true=self.p_true,
                                param_names=self.param_names,
                                t_f=self.config.trajectory.t_f, plant=a,
                                information=self.information)
            undefined_when_stopped(m, self.status)
            m["wall_time_s"] = float(self.wall_time)
            m["compile_time_s"] = float(self.compile_time)
            m["engine"] = self.engine
            m["status"] = self.status
            m["warnings"] = list(self.warnings)
            m["name"] = self.config.name
            self._metrics = m
        return self._metrics

    def to_dataset(self):
        """The record as an :class:`xarray.Dataset` (module schema)."""
        import xarray as xr

        from adaptarm import __version__

        if self.t is None:
            raise ValueError(_LEAN)
        a = self.arrays
        n = a["q"].shape[1]
        joints = np.arange(1, n + 1)
        data = {}
        for name in RECORD_VARS:
            arr = a[name]
            if arr.ndim == 1:
                dims = ("k",)
            else:
                dims = ("k", "param") if name == "p_hat" else ("k", "joint")
            data[name] = (dims, arr)
        if a.get("f") is not None:
            data["f"] = (("k", "param", "param2"), a["f"])
        ds = xr.Dataset(data, coords={"t": ("k", a["t"]), "joint": joints,
                                      "param": list(self.param_names)})
        if self.information is not None:  # sum W_k^T W_k: the run's, its first second's
            ds["information"] = (("window", "param", "param2"), self.information)
            ds = ds.assign_coords(window=["run", "first_1s"])
        if a.get("f") is not None or self.information is not None:
            ds = ds.assign_coords(param2=list(self.param_names))
        ds["t"].attrs["units"] = "s"
        for nm, unit in (("q", "rad"), ("qd", "rad/s"), ("q_ref", "rad"), ("qd_ref", "rad/s"),
                         ("qdd_ref", "rad/s^2"), ("tau", "N m"), ("period", "s")):
            ds[nm].attrs["units"] = unit
        ds.attrs.update(config=self.config.to_toml(), adaptarm_version=__version__,
                        status=self.status, warnings="\n".join(self.warnings),
                        p_true=np.asarray(self.p_true, float),
                        final_p_hat=np.asarray(self.final_p_hat, float),
                        wall_time_s=float(self.wall_time), engine=self.engine,
                        compile_time_s=float(self.compile_time))
        return ds

    def save(self, out_dir, *, plots: bool = True) -> Path:
        """Write ``run.nc``, ``metrics.json`` and (optionally) PNG plots into ``out_dir``.

        Each file is written atomically (:mod:`adaptarm.fileio`): a reader or a crash
        sees the old file or the new one, never a part; the record comes first, so a
        failure drawing the plots leaves it written.
        """
        from adaptarm.fileio import save_figures, write_json
        from adaptarm.netcdf_io import write_netcdf

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        write_netcdf(self.to_dataset(), out / "run.nc")
        write_json(out / "metrics.json", self.metrics)
        if plots:
            save_figures(self.plot(), out, dpi=110)
        return out

    @classmethod
    def load(cls, path) -> SimulationResult:
        """Read a ``run.nc`` written by :meth:`save`.

        Raises
        ------
        ValueError
            Naming the file, if it is not a run record this version can read.
        """
        import xarray as xr

        from adaptarm.config import Config, readable_errors
        from adaptarm.netcdf_io import netcdf_name

        try:
            with netcdf_name(path) as name, xr.open_dataset(name, engine="netcdf4") as ds:
                ds = ds.load()
        except (OSError, ValueError) as exc:
            raise ValueError(f"{path}: not a NetCDF run record ({exc})") from None
        missing = [v for v in ("t", "param", *RECORD_VARS) if v not in ds.variables]
        missing += [a for a in ("config", "status", "p_true", "final_p_hat")
                    if a not in ds.attrs]
        if missing:
            raise ValueError(f"{path}: not an adaptarm run record (no {', '.join(missing)})")
        try:
            config = Config.from_toml(str(ds.attrs["config"]))
        except ValueError as exc:
            raise ValueError(f"{path}: its config does not validate: "
                             f"{'; '.join(readable_errors(exc))}") from None
        arrays = {"t": ds["t"].values}
        for name in RECORD_VARS:
            arrays[name] = ds[name].values
        arrays["f"] = ds["f"].values if "f" in ds else None
        return cls.from_arrays(
            arrays, information=ds["information"].values if "information" in ds else None,
            config=config, param_names=tuple(str(p) for p in ds["param"].values),
            p_true=np.atleast_1d(ds.attrs["p_true"]), status=str(ds.attrs["status"]),
            wall_time=float(ds.attrs.get("wall_time_s", np.nan)),
            final_p_hat=np.atleast_1d(ds.attrs["final_p_hat"]),
            engine=str(ds.attrs.get("engine", "compiled")),
            compile_time=float(ds.attrs.get("compile_time_s", 0.0)),
            warnings=tuple(w for w in str(ds.attrs.get("warnings", "")).split("\n") if w))

    def truth_steps(self) -> list:
        """The true values of the estimated parameters over time: [(t_from, values)].

        From t = 0 the plant's values, then each ``robot.events`` entry from its time
        (a payload from its pick-up); only the final values if the names cannot be
        resolved (base parameters).
        """
        from adaptarm.robots import robot_model

        robot = self.config.robot
        if not robot.events:
            return [(0.0, np.asarray(self.p_true, float))]
        try:
            arm = robot_model(robot)
            values = dict(robot.true_values)
            steps = [(0.0, arm.with_values(values).split(self.param_names)[2])]
            for ev in robot.events:
                values.update(ev.true_values)
                steps.append((ev.time, arm.with_values(values).split(self.param_names)[2]))
        except (ValueError, KeyError):
            return [(0.0, np.asarray(self.p_true, float))]
        return steps

    def plot(self, *, out_dir=None) -> dict:
        """Quick figures: angles vs reference, errors, torques, estimates, supervisor.

        Matplotlib's object API: no backend is selected (a notebook's stays the
        user's) and saving works headless. The run name is shown literally (``$`` is
        not mathtext). The true value of each estimate is drawn as it was at each time
        (a payload from its pick-up, ``robot.events``).

        Returns
        -------
        dict of str to matplotlib Figure
            Keys ``angles``, ``errors``, ``torques``, ``estimates`` and ``supervisor``
            (T_k, c_k, lambda_k and ||W F W^T|| against time); saved as
            ``<key>.png`` in ``out_dir`` when given.

        Raises
        ------
        ValueError
            For a lean result (no per-sample record to draw).
        """
        from adaptarm.plots import run_figures

        if self.t is None:
            raise ValueError(_LEAN)
        figs = run_figures(self)
        if out_dir is not None:
            for key, fig in figs.items():
                fig.savefig(Path(out_dir) / f"{key}.png", dpi=110)
        return figs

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
``f``          (k, param,   F_k, only with ``simulation.record_covariance``
               param2)
=============  ===========  ================================================

Attributes: ``config`` (full TOML), ``adaptarm_version``, ``status``, ``p_true``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from adaptarm._jit import inline_kernel

#: What the loop's status codes (``adaptarm.control.safety``) mean.
STATUS_MESSAGES = {0: "ok", 1: "diverged: non-finite plant state",
                   2: "diverged: |q| or |qd| beyond simulation.max_abs_q / max_abs_qd",
                   3: "diverged: estimate non-finite or beyond simulation.max_abs_p",
                   4: "diverged: M_hat(q) of the estimate not positive definite"}

#: Per-sample scalar variables, in the loop's column order.
SCALAR_VARS = ("period", "period_law_raw", "c", "lam", "gamma", "wfw_norm", "trace_f",
               "loss", "loss_pred", "rho", "supervisor_action", "trace_guard", "fault")
#: Variables of the record, in order (``f`` optional).
RECORD_VARS = ("q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau", "p_hat") + SCALAR_VARS


def metric_accumulators(n: int) -> np.ndarray:
    """Zeroed accumulators for :func:`accumulate_metrics`, shape (4n + 3,)."""
    return np.zeros(4 * n + 3)


@inline_kernel
def accumulate_metrics(acc, q_ref, x, period, after_tf):
    """Add sample k to the running metrics (the lean record's only memory).

    ``acc`` (4n + 3,): per joint j, ``acc[4j:4j+4]`` = sum e^2 T, sum |e| T, max |e|,
    sum e^2 after t_f; then [max |e| over joints, sum ||e||^2 after t_f, samples
    after t_f]. ``x`` is the true plant state (2n,).
    """
    n = q_ref.shape[0]
    sq_norm = 0.0
    for j in range(n):
        e = q_ref[j] - x[j]
        a = abs(e)
        acc[4 * j] += e * e * period
        acc[4 * j + 1] += a * period
        if a > acc[4 * j + 2]:
            acc[4 * j + 2] = a
        if a > acc[4 * n]:
            acc[4 * n] = a
        if after_tf:
            acc[4 * j + 3] += e * e
        sq_norm += e * e
    if after_tf:
        acc[4 * n + 1] += sq_norm
        acc[4 * n + 2] += 1.0


def metrics_from_accumulators(acc, *, n, samples, p_final, p_true, param_names) -> dict:
    """The :func:`compute_metrics` dict from running accumulators (lean mode)."""
    out: dict = {}
    after = acc[4 * n + 2]
    out["ise"] = float(sum(acc[4 * j] for j in range(n)))
    out["iae"] = float(sum(acc[4 * j + 1] for j in range(n)))
    out["max_abs_error"] = float(acc[4 * n]) if samples else float("nan")
    out["rms_error_after_tf"] = float(np.sqrt(acc[4 * n + 1] / after)) if after else float("nan")
    for j in range(n):
        s = f"_j{j + 1}"
        out["ise" + s] = float(acc[4 * j])
        out["iae" + s] = float(acc[4 * j + 1])
        out["max_abs_error" + s] = float(acc[4 * j + 2]) if samples else float("nan")
        out["rms_error_after_tf" + s] = (float(np.sqrt(acc[4 * j + 3] / after)) if after
                                         else float("nan"))
    out.update(_parameter_metrics(p_final, p_true, param_names))
    out["n_samples"] = int(samples)
    return out


def _parameter_metrics(p_final, p_true, param_names) -> dict:
    out = {}
    p_true = np.asarray(p_true, float)
    scale = np.linalg.norm(p_true)  # relative; absolute when the truth is 0 (no payload)
    out["final_param_error"] = float(np.linalg.norm(p_final - p_true) / (scale if scale > 0
                                                                        else 1.0))
    for name, ph, pt in zip(param_names, p_final, p_true, strict=True):
        out[f"p_hat_final_{name}"] = float(ph)
        out[f"param_error_{name}"] = float(abs(ph - pt) / abs(pt)) if pt != 0 else float(abs(ph))
    return out


def compute_metrics(*, t, q, q_ref, period, p_final, p_true, param_names, t_f) -> dict:
    """Tracking and estimation metrics of a run (flat dict, JSON-ready).

    Errors ``e = q_ref - q`` [rad]. Per joint ``j`` (1-based suffix ``_jN``) and in
    total (sum over joints for integrals, max over joints for the peak):
    ``ise = sum e_k^2 T_k`` [rad^2 s], ``iae = sum |e_k| T_k`` [rad s],
    ``max_abs_error`` [rad], ``rms_error_after_tf`` [rad] over samples with t_k >= t_f
    (total: RMS of the error vector's norm). ``final_param_error`` is
    ``||P_hat_final - P|| / ||P||`` after the last update (``||P_hat_final||`` when
    P = 0), with per-parameter relative errors (absolute where the truth is 0).
    """
    e = q_ref - q
    n = e.shape[1]
    out: dict = {}
    after = t >= t_f
    sq = e**2 * period[:, None]
    ab = np.abs(e) * period[:, None]
    out["ise"] = float(sq.sum())
    out["iae"] = float(ab.sum())
    out["max_abs_error"] = float(np.abs(e).max()) if e.size else float("nan")
    out["rms_error_after_tf"] = (float(np.sqrt(np.mean(np.sum(e[after] ** 2, axis=1))))
                                 if after.any() else float("nan"))
    for j in range(n):
        s = f"_j{j + 1}"
        out["ise" + s] = float(sq[:, j].sum())
        out["iae" + s] = float(ab[:, j].sum())
        out["max_abs_error" + s] = float(np.abs(e[:, j]).max()) if e.size else float("nan")
        out["rms_error_after_tf" + s] = (float(np.sqrt(np.mean(e[after, j] ** 2)))
                                         if after.any() else float("nan"))
    out.update(_parameter_metrics(p_final, p_true, param_names))
    out["n_samples"] = int(len(t))
    return out


@dataclass
class SimulationResult:
    """A run's record: named arrays indexed by sample k, plus its config and status.

    Attributes
    ----------
    config : Config
        The configuration that produced it.
    arrays : dict of str to ndarray
        ``t`` (K,), ``q`` (K, n), ... as in the module schema; ``f`` may be None.
    param_names : tuple of str
        Names of the estimated parameters.
    p_true : ndarray, shape (r,)
        True values of the estimated parameters.
    status : str
        ``"ok"`` or the reason the run stopped early.
    wall_time : float
        Seconds spent in :func:`adaptarm.simulate`.
    final_p_hat : ndarray, shape (r,)
        Estimate after the last update.
    """

    config: object
    arrays: dict
    param_names: tuple
    p_true: np.ndarray
    status: str
    wall_time: float
    final_p_hat: np.ndarray
    _metrics: dict | None = field(default=None, repr=False)

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays") or {}
        if name in arrays:
            return arrays[name]
        raise AttributeError(name)

    @property
    def metrics(self) -> dict:
        """Metrics dict, as written to ``metrics.json`` (see :func:`compute_metrics`)."""
        if self._metrics is None:
            a = self.arrays
            m = compute_metrics(t=a["t"], q=a["q"], q_ref=a["q_ref"], period=a["period"],
                                p_final=self.final_p_hat, p_true=self.p_true,
                                param_names=self.param_names,
                                t_f=self.config.trajectory.t_f)
            m["wall_time_s"] = float(self.wall_time)
            m["status"] = self.status
            m["name"] = self.config.name
            self._metrics = m
        return self._metrics

    def to_dataset(self):
        """The record as an :class:`xarray.Dataset` (module schema)."""
        import xarray as xr

        from adaptarm import __version__

        if self.arrays is None:
            raise ValueError("a lean result (simulate(..., lean=True)) has no per-sample "
                             "record; run without lean=True to get one")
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
        if a.get("f") is not None:
            ds = ds.assign_coords(param2=list(self.param_names))
        ds["t"].attrs["units"] = "s"
        for nm, unit in (("q", "rad"), ("qd", "rad/s"), ("q_ref", "rad"), ("qd_ref", "rad/s"),
                         ("qdd_ref", "rad/s^2"), ("tau", "N m"), ("period", "s")):
            ds[nm].attrs["units"] = unit
        ds.attrs.update(config=self.config.to_toml(), adaptarm_version=__version__,
                        status=self.status, p_true=np.asarray(self.p_true, float),
                        final_p_hat=np.asarray(self.final_p_hat, float),
                        wall_time_s=float(self.wall_time))
        return ds

    def save(self, out_dir, *, plots: bool = True) -> Path:
        """Write ``run.nc``, ``metrics.json`` and (optionally) PNG plots into ``out_dir``.

        Each file is written atomically (:mod:`adaptarm.fileio`): a reader or a crash
        sees the old file or the new one, never a part; the record comes first, so a
        failure drawing the plots leaves it written.
        """
        from adaptarm.fileio import atomic_path, save_figures, write_json

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        with atomic_path(out / "run.nc") as tmp:
            self.to_dataset().to_netcdf(tmp, engine="netcdf4")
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

        try:
            with xr.open_dataset(path, engine="netcdf4") as ds:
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
        return cls(config=config, arrays=arrays,
                   param_names=tuple(str(p) for p in ds["param"].values),
                   p_true=np.atleast_1d(ds.attrs["p_true"]), status=str(ds.attrs["status"]),
                   wall_time=float(ds.attrs.get("wall_time_s", np.nan)),
                   final_p_hat=np.atleast_1d(ds.attrs["final_p_hat"]))

    def plot(self, *, out_dir=None) -> dict:
        """Quick figures: angles vs reference, errors, torques, estimates.

        Returns
        -------
        dict of str to matplotlib Figure
            Keys ``angles``, ``errors``, ``torques``, ``estimates``; saved as
            ``<key>.png`` in ``out_dir`` when given.
        """
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        a = self.arrays
        t = a["t"]
        n = a["q"].shape[1]
        figs = {}
        for key, title in (("angles", "joint angles [deg]"), ("errors", "tracking error [deg]"),
                           ("torques", "held torque [N m]")):
            fig, axes = plt.subplots(n, 1, sharex=True, figsize=(7, 1.8 * n + 1), squeeze=False)
            for j in range(n):
                ax = axes[j, 0]
                if key == "angles":
                    ax.plot(t, np.rad2deg(a["q_ref"][:, j]), "k--", lw=1, label="reference")
                    ax.plot(t, np.rad2deg(a["q"][:, j]), lw=1.2, label="measured")
                elif key == "errors":
                    ax.plot(t, np.rad2deg(a["q_ref"][:, j] - a["q"][:, j]), lw=1.2)
                else:
                    ax.step(t, a["tau"][:, j], where="post", lw=1)
                ax.set_ylabel(f"joint {j + 1}")
                ax.grid(alpha=0.3)
            axes[0, 0].set_title(f"{self.config.name}: {title}")
            if key == "angles":
                axes[0, 0].legend(loc="best", fontsize=8)
            axes[-1, 0].set_xlabel("t [s]")
            figs[key] = fig
        r = len(self.param_names)
        fig, axes = plt.subplots(r, 1, sharex=True, figsize=(7, 1.6 * r + 1), squeeze=False)
        for i, name in enumerate(self.param_names):
            ax = axes[i, 0]
            ax.plot(t, a["p_hat"][:, i], lw=1.2, label="estimate")
            ax.axhline(self.p_true[i], color="k", ls="--", lw=1, label="true")
            ax.set_ylabel(name)
            ax.grid(alpha=0.3)
        axes[0, 0].set_title(f"{self.config.name}: parameter estimates")
        axes[0, 0].legend(loc="best", fontsize=8)
        axes[-1, 0].set_xlabel("t [s]")
        figs["estimates"] = fig
        for fig in figs.values():
            fig.tight_layout()
        if out_dir is not None:
            for key, fig in figs.items():
                fig.savefig(Path(out_dir) / f"{key}.png", dpi=110)
            for fig in figs.values():
                plt.close(fig)
        return figs

"""The reproduction's report: tables, verdicts on the paper's claims, one HTML page.

The page is the Jinja2 template ``templates/report.html.j2`` (package data) filled
from the runs: every number and comparison on it is computed from ``results`` by
:mod:`adaptarm.experiments.verdicts` (claims), :mod:`adaptarm.experiments.notes`
(figure captions) and the functions below (tables). Units are SI throughout (angles
in rad, ISE in rad^2 s, IAE in rad s, periods in s, torques in N m, masses in kg;
relative errors "rel."); figures may use deg or ms on their axes, as labelled.
"""

from __future__ import annotations

import base64
import os
from pathlib import Path

import numpy as np

from adaptarm.units import metric_unit

#: The comparison tables' metrics: key, header, unit (:mod:`adaptarm.units`; "-": none).
METRICS = tuple((key, label, metric_unit(key) or "-") for key, label in (
    ("ise", "ISE"), ("iae", "IAE"), ("max_abs_error", "max |e|"),
    ("rms_error_after_tf", "RMS e after t_f"), ("final_param_error", "final param. error"),
    ("regressor_condition", "regressor condition")))


def comparison_rows(res) -> list[dict]:
    """Metrics of every controller and paper variant (not the reading runs), SI units."""
    from adaptarm.experiments.paper import RUNS

    rows = []
    for spec in RUNS:
        if spec.id.startswith("read-") or spec.id not in res:
            continue
        m = res[spec.id].metrics
        rows.append({"run": spec.id, "group": spec.group, "label": spec.label,
                     **{k: m[k] for k, *_ in METRICS}, "samples": m["n_samples"],
                     "status": m["status"]})
    return rows


def _detail(kind, s, run, base):
    f, b = s[run], s[base]
    if kind == "trace":
        first = (f" from t = {f['first_trace_violation_t']:.4g} s"
                 if f["trace_violations"] else "")
        return (f"trace(F_k) > T_r at {f['trace_violations']} of {f['n_samples']} samples"
                f"{first} (default: {b['trace_violations']}); lambda_k at 1 - delta at "
                f"{f['lam_at_max']:.1%} of samples (default {b['lam_at_max']:.1%})")
    if kind == "ratio-5.2":
        zero = f["ise"] / s["read-start-zero-5.2-unsupervised"]["ise"]
        return (f"supervised / unsupervised ISE {zero:.3g} with the zeroed acceleration, "
                f"{b['ise'] / s['5.2-unsupervised']['ise']:.3g} with the cubic's")
    return ""


def readings(s) -> list[dict]:
    """Each reading of the paper that is an option: ratios against the default run."""
    from adaptarm.experiments.paper import READINGS

    out = []
    for rid, base, what, kind in READINGS:
        if rid not in s or base not in s:
            continue
        f, b = s[rid], s[base]
        out.append({"what": what, "run": rid, "against": base,
                    "ise": f["ise"] / b["ise"],
                    "max_abs_error": f["max_abs_error"] / b["max_abs_error"],
                    "final_param_error": (f["final_param_error"] + 1e-300)
                    / (b["final_param_error"] + 1e-300),
                    "detail": _detail(kind, s, rid, base)})
    return out


def grid_noise(s) -> str:
    """The sentence that measures the sample grid's noise (why the ISE band)."""
    from adaptarm.experiments.grid import GRID_NOISE
    from adaptarm.experiments.outcomes import ISE_NOISE
    from adaptarm.experiments.verdicts import noise_band

    b = s["5.2-fig10-constant"]
    parts = []
    for t0 in GRID_NOISE:
        a = s[f"5.2-grid-noise-{t0 * 1e3:g}ms"]
        d_ise = a["ise_j3"] / b["ise_j3"] - 1
        d_peak = a["max_abs_error_j3"] / b["max_abs_error_j3"] - 1
        parts.append(f"{t0:g} s ({t0 / b['t0'] - 1:+.2%}): ISE {d_ise:+.1%}, peak {d_peak:+.2%}")
    return (f"The ISE band is {noise_band(s):.0%}: the larger of {ISE_NOISE:.0%} and what "
            f"moving the constant period from T_0 = {b['t0']:g} s by a hair alone does to "
            "the supervised loop's joint-3 ISE and peak error (Fig. 10 conditions): "
            + "; ".join(parts) + ".")


def setup(res) -> dict:
    """The common settings of the two experiments, read from their configs."""
    out = {}
    for group, rid in (("5.1", "5.1-unsupervised"), ("5.2", "5.2-unsupervised")):
        cfg, r = res[rid].config, res[rid]
        e, tr, smp, sim = cfg.estimator, cfg.trajectory, cfg.sampling, cfg.simulation
        out[group] = {
            "unknown": ", ".join(r.param_names),
            "p_true": ", ".join(f"{v:g}" for v in r.p_true),
            "p0": ", ".join(f"{v:g}" for v in e.p0),
            "f0": f"{e.f0:g}" if isinstance(e.f0, int | float) else str(e.f0),
            "c0": f"{e.c0:g}",
            "kp": ", ".join(f"{v:g}" for v in cfg.controller.kp),
            "kv": ", ".join(f"{v:g}" for v in cfg.controller.kv),
            "start": ", ".join(f"{v:g}" for v in tr.start_deg),
            "goal": ", ".join(f"{v:g}" for v in tr.goal_deg), "t_f": tr.t_f,
            "t0": smp.t0, "duration": sim.duration, "plant": plant_words(sim),
            "readings": f"start_acceleration = {tr.start_acceleration}, torque_estimate = "
                        f"{e.torque_estimate}, acceleration = {e.acceleration}, norm = "
                        f"{e.norm}, Coulomb = {cfg.robot.coulomb}"}
    return out


def plant_words(sim) -> str:
    """How the plant is integrated between samples, in words (the report's setup)."""
    if sim.integrator == "rk4":
        return f"a fixed-step RK4 plant, {sim.substeps} steps a period"
    names = {"auto": "Dormand-Prince 5(4), Rosenbrock-W ROS34PW2 where stiff",
             "dopri5": "Dormand-Prince 5(4)", "rosenbrock": "Rosenbrock-W ROS34PW2"}
    return (f"an error-controlled plant ({names.get(sim.integrator, sim.integrator)}, "
            f"rtol {sim.rtol:g}, atol {sim.atol:g})")


def _data_uri(path: Path) -> str:
    kind = "gif" if path.suffix == ".gif" else "png"
    return f"data:image/{kind};base64,{base64.b64encode(path.read_bytes()).decode()}"


def _beside(path: Path, out: Path) -> str | None:
    """A relative link from the report ``out`` to the file ``path``, if it exists."""
    if not path.is_file():
        return None
    return Path(os.path.relpath(path.resolve(), out.resolve().parent)).as_posix()


def readings_link(out: Path) -> str | None:
    """A relative link from ``out``'s folder to docs/readings.md, where a source tree has it."""
    doc = Path(__file__).resolve().parents[3] / "docs" / "readings.md"
    if not doc.is_file():
        return None
    return Path(os.path.relpath(doc, out.resolve().parent)).as_posix()


def _fmt(v):
    if isinstance(v, float):
        return "nan" if not np.isfinite(v) else f"{v:.3e}"
    return str(v)


def render(res, s, figures: dict, out: Path, *, animation: Path | None = None,
           wall_s: float | None = None, quick: bool = False) -> str:
    """The report's HTML text (figures embedded as data URIs)."""
    import jinja2

    from adaptarm import __version__
    from adaptarm.experiments.equal_effort import frozen_estimates, frozen_note
    from adaptarm.experiments.notes import figure_notes
    from adaptarm.experiments.outcomes import PEAK_NOISE
    from adaptarm.experiments.verdicts import claims, noise_band

    env = jinja2.Environment(loader=jinja2.PackageLoader("adaptarm.experiments", "templates"),
                             autoescape=True, undefined=jinja2.StrictUndefined,
                             trim_blocks=True, lstrip_blocks=True)
    notes = figure_notes(res, s)
    figs = [{"name": name, "uri": _data_uri(Path(path)), "paper": notes[name][0],
             "ours": notes[name][1], "href": _beside(Path(path), out),
             "svg": _beside(Path(path).with_suffix(".svg"), out)}
            for name, path in figures.items()]
    rows = [[r["run"], r["group"], r["label"], *[_fmt(r[k]) for k, *_ in METRICS],
             r["samples"], r["status"]] for r in comparison_rows(res)]
    return env.get_template("report.html.j2").render(
        version=__version__, n_runs=len(res), wall_s=wall_s, quick=quick,
        setup=setup(res), claims=claims(s), figures=figs,
        animation=_data_uri(Path(animation)) if animation is not None else None,
        animation_href=_beside(Path(animation), out) if animation is not None else None,
        readings=readings(s), readings_href=readings_link(out), ise_noise=noise_band(s),
        peak_noise=PEAK_NOISE, grid_noise=grid_noise(s),
        run_headers=["run", "experiment", "controller / variant",
                     *[f"{h} [{u}]" for _, h, u in METRICS], "samples", "status"],
        run_rows=rows, frozen_note=frozen_note(frozen_estimates(res, s), s))


def write_html(res, s, figures: dict, out, **kw) -> Path:
    """Write the self-contained report to ``out`` (atomically); see :func:`render`."""
    from adaptarm.fileio import write_text

    out = Path(out)
    return write_text(out, render(res, s, figures, out, **kw))

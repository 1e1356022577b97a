"""Each verdict under the paper's open readings: which readings flip it, which only move it.

A verdict rests on runs at adaptarm's defaults. :data:`VERDICT_READINGS` names the open
readings (docs/readings.md) that can move one. For each reading, :func:`variant_specs`
adds a run ``<run id>@<reading>`` of every run the verdicts read (:func:`verdict_runs`)
that the reading changes (where it does not apply, the verdict keeps the default run:
it is the same run). :func:`under` gives the facts with every run replaced by its
variant, and :func:`with_readings` evaluates a claim function on them: the verdict, and
each part whose verdict or numbers differ from the default's.

Left out: fixed-step RK4 for the plant (its runs end "inaccurate", which the verdicts
read as no evidence; its ratios in the readings table are 1 to three digits), and the
comparators' gains (tuned, not read: :mod:`adaptarm.experiments.equal_effort`).
"""

from __future__ import annotations

from adaptarm.experiments.grid import BANDS, LONG_N1, LONG_N2, RunSpec, band_id, grid_ids
from adaptarm.experiments.outcomes import RULE_ALONE_RUNS

#: Separates a run id from the reading its variant changes (``5.1-unsupervised@start-zero``).
SEP = "@"

#: Each open reading a verdict is re-evaluated under: name -> (changes, the reading in
#: words, where it applies: a key of :data:`SCOPES`).
VERDICT_READINGS = {
    "start-zero": ({"trajectory.start_acceleration": "zero"},
                   'trajectory.start_acceleration = "zero"', "all"),
    "updated-estimate": ({"estimator.torque_estimate": "updated"},
                         'estimator.torque_estimate = "updated"', "paper-estimator"),
    "literal-rule": ({"supervisor.rule": "literal"}, 'supervisor.rule = "literal"',
                     "supervised"),
    "quadratic-prediction": ({"supervisor.prediction": "quadratic"},
                             'supervisor.prediction = "quadratic"', "predicting"),
    "difference-acceleration": ({"estimator.acceleration": "difference"},
                                'estimator.acceleration = "difference"', "all"),
    "filtered-acceleration": ({"estimator.acceleration": "filtered"},
                              'estimator.acceleration = "filtered"', "all"),
    "sign-coulomb": ({"robot.coulomb": "sign"}, 'robot.coulomb = "sign"', "all"),
    "frobenius-norm": ({"estimator.norm": "frobenius"}, 'estimator.norm = "frobenius"',
                       "paper-estimator"),
    "error-in-degrees": ({"sampling.error_unit": "deg"}, 'sampling.error_unit = "deg"',
                         "adaptive"),
    "captions-horizons": ({"supervisor.n1": 5, "supervisor.n2": 2},
                          "5.1's horizons N1 = 5, N2 = 2 (the captions)", "5.1-supervised"),
    "m1-9.2": ({"estimator.p0": [9.2, 5.0, 1.0, 1.0]}, "5.1's m1_hat(0) = 9.2 (Fig. 9's text)",
               "5.1"),
    "period-5.1-0.5ms": ({"sampling.t0": 5e-4}, "5.1's period T_0 = 0.5 ms", "5.1"),
    "period-5.1-0.7ms": ({"sampling.t0": 7e-4}, "5.1's period T_0 = 0.7 ms", "5.1"),
    "closed-lambda": ({"supervisor.lambda_bound": "closed"},
                      'supervisor.lambda_bound = "closed"', "lambda"),
    "lambda-g-c-bar": ({"supervisor.lambda_g": "c_bar"}, 'supervisor.lambda_g = "c_bar"',
                       "lambda"),
}

#: Where a reading applies: (the run's spec, its config) -> bool.
SCOPES = {
    "all": lambda spec, cfg: True,
    "paper-estimator": lambda spec, cfg: cfg.controller.kind == "adaptive-ct",
    "supervised": lambda spec, cfg: cfg.supervisor.active,
    "predicting": lambda spec, cfg: cfg.supervisor.active and cfg.supervisor.n2 > 0,
    "adaptive": lambda spec, cfg: cfg.sampling.adaptive,
    "lambda": lambda spec, cfg: cfg.supervisor.active and cfg.supervisor.parameter == "lambda",
    "5.1": lambda spec, cfg: spec.group == "5.1",
    "5.1-supervised": lambda spec, cfg: spec.group == "5.1" and cfg.supervisor.active,
}


def verdict_runs() -> tuple[str, ...]:
    """The runs the verdicts read: those that get a variant per reading.

    Each claim's of :data:`~adaptarm.experiments.verdicts.CLAIMS` (claim 4 reads every
    run; it is re-evaluated on these).
    """
    return tuple(dict.fromkeys([
        "5.1-supervised-text", "5.2-fixed-period", *grid_ids("5.1")[0], *grid_ids("5.2")[0],
        "5.2-fig10-adaptive", "5.2-fig10-constant", "5.2-adaptive",
        *[f"5.2-fig11-n1-{n}" for n in (0, 1, 6)], *[f"5.2-fig12-n2-{n}" for n in (0, 2, 3)],
        "5.2-n1-3-n2-1", "5.2-n1-1-n2-3",
        *[f"5.2-n1-{n}" for n in LONG_N1], *[f"5.2-n1-2-n2-{m}" for m in LONG_N2],
        *[band_id(b) for b in BANDS],
        *grid_ids("5.1")[1], *grid_ids("5.2")[1],
        "5.1-supervised-captions", "5.2-lambda", "5.2-lambda-4s", *RULE_ALONE_RUNS]))


def variant_id(rid: str, reading: str) -> str:
    """The id of run ``rid`` with ``reading`` changed."""
    return f"{rid}{SEP}{reading}"


def variant_specs(specs, cfgs) -> list:
    """The variant runs: each of :func:`verdict_runs` under each reading that changes it.

    ``specs``: the reproduction's :class:`~adaptarm.experiments.grid.RunSpec` list;
    ``cfgs``: their configs by id. A reading that leaves a run's config as it is (5.1's
    captions' horizons on the captions' run) adds no run.
    """
    by_id = {s.id: s for s in specs}
    out = []
    for name, (changes, words, scope) in VERDICT_READINGS.items():
        for rid in verdict_runs():
            spec, cfg = by_id[rid], cfgs[rid]
            if not SCOPES[scope](spec, cfg) or cfg.with_changes(changes) == cfg:
                continue
            out.append(RunSpec(variant_id(rid, name), spec.scenario,
                               f"{spec.label} [{words}]", spec.group,
                               {**spec.changes, **changes}))
    return out


def is_variant(rid: str) -> bool:
    """Whether run ``rid`` is a reading's variant."""
    return SEP in rid


def base(s) -> dict:
    """The facts (or results) of the runs at adaptarm's defaults: no variant."""
    return {rid: f for rid, f in s.items() if not is_variant(rid)}


def under(s, reading: str) -> dict:
    """The default runs' facts, each replaced by its variant under ``reading`` if it has one."""
    return {rid: s.get(variant_id(rid, reading), f) for rid, f in base(s).items()}


class _Seen(dict):
    """Facts that record which runs a claim function reads."""

    def __init__(self, *a):
        super().__init__(*a)
        self.seen = set()
        self.everything = False

    def __getitem__(self, key):
        self.seen.add(key)
        return super().__getitem__(key)

    def __contains__(self, key):
        self.seen.add(key)
        return super().__contains__(key)

    def items(self):
        self.everything = True
        return super().items()


def read_runs(fn, s, noise) -> tuple[dict, set, bool]:
    """``fn``'s claim on the default runs, the run ids it read, and whether it read all."""
    seen = _Seen(base(s))
    found = fn(seen, noise=noise)
    return found, seen.seen, seen.everything


def _changed(default, other) -> list[dict]:
    """The parts of ``other`` whose verdict or numbers differ from ``default``'s."""
    return [p for p, q in zip(other["parts"], default["parts"], strict=True)
            if (p["verdict"], p["numbers"]) != (q["verdict"], q["numbers"])]


def with_readings(fn, s, noise) -> dict:
    """Claim ``fn`` on the default runs, with ``readings``: its verdict under each reading.

    Added keys: ``readings`` (one per reading with a variant among the runs the claim
    reads: ``name``, ``words``, ``effect`` ("flips", "moves": a number or a part's
    verdict changes, the claim's does not; or "none"), ``verdict``, ``parts`` (those
    that changed), ``numbers`` (the claim's own, if they changed, else "")),
    ``reading_lines`` (each flip and move in words, with its numbers) and
    ``readings_summary`` (one sentence: which readings flip it, which move it, with the
    parts whose verdict they change, which change nothing), which also leads
    ``numbers``. Each reading's row also has ``part_flips`` ((part, default verdict,
    verdict under it)), ``runs`` (its variants the claim read) and ``not_ok`` (those that
    end ok at the defaults and not under it).
    """
    found, seen, everything = read_runs(fn, s, noise)
    rows = []
    for name, (_, words, _) in VERDICT_READINGS.items():
        ids = base(s) if everything else seen
        if not any(variant_id(rid, name) in s for rid in ids):
            continue
        sub = under(s, name)
        try:
            other = fn(sub, noise=noise)
        except ValueError:  # best_of: no run of a grid ended ok
            bad = sorted(rid for rid in ids if sub[rid]["status"] != "ok")
            rows.append({"name": name, "words": words, "effect": "undecided",
                         "verdict": "no verdict", "parts": [], "runs": len(bad),
                         "not_ok": bad, "part_flips": [],
                         "numbers": f"{len(bad)} of the runs it reads did not end ok "
                                    f"({', '.join(bad)}), a whole grid among them."})
            continue
        parts = _changed(found, other)
        numbers = other["numbers"] if other["numbers"] != found["numbers"] else ""
        effect = ("flips" if other["verdict"] != found["verdict"] else
                  "moves" if parts or numbers else "none")
        varied = sorted(rid for rid in ids if variant_id(rid, name) in s)
        # runs that end ok at the defaults and not under the reading
        stopped = [rid for rid in varied if sub[rid]["status"] != "ok"
                   and s[rid]["status"] == "ok"]
        flips = [(q["what"], q["verdict"], p["verdict"])
                 for p, q in zip(other["parts"], found["parts"], strict=True)
                 if p["verdict"] != q["verdict"]]
        rows.append({"name": name, "words": words, "effect": effect,
                     "verdict": other["verdict"], "parts": parts, "numbers": numbers,
                     "runs": len(varied), "not_ok": stopped, "part_flips": flips})
    found["readings"] = rows
    found["reading_lines"] = [_line(r) for r in rows if r["effect"] != "none"]
    found["readings_summary"] = summary(rows)
    found["numbers"] = f"{found['readings_summary']} {found['numbers']}".strip()
    return found


def _line(r) -> str:
    head = (f"Under {r['words']}: {r['verdict']}"
            + {"flips": " (flips the verdict).", "moves": " (verdict kept).",
               "undecided": "."}[r["effect"]])
    if r["not_ok"] and r["effect"] != "undecided":
        head += (f" {len(r['not_ok'])} of the {r['runs']} runs it re-ran end ok at the "
                 f"defaults but not under it: {', '.join(r['not_ok'])}.")
    body = [f"{p['what']}: {p['verdict']}. {p['numbers']}" for p in r["parts"]]
    if r["numbers"]:
        body.append(r["numbers"])
    return " ".join([head, *body])


def summary(rows) -> str:
    """Which readings flip a verdict, which move it, which change nothing, in one sentence."""
    if not rows:
        return "No open reading changes the runs this verdict reads."
    by = {e: [r for r in rows if r["effect"] == e]
          for e in ("flips", "moves", "none", "undecided")}
    said = []
    if by["flips"]:
        said.append("flipped by " + "; ".join(
            f"{r['words']} ({r['verdict']}" + (f"; {len(r['not_ok'])} of its runs newly not "
                                               "ok)" if r["not_ok"] else ")")
            for r in by["flips"]))
    else:
        said.append("flipped by none")
    if by["moves"]:
        said.append("moved, verdict kept, by " + "; ".join(
            r["words"] + (" (" + "; ".join(f"{w}: {a} -> {b}" for w, a, b in r["part_flips"])
                          + ")" if r["part_flips"] else "") for r in by["moves"]))
    if by["none"]:
        said.append("unchanged by " + "; ".join(r["words"] for r in by["none"]))
    if by["undecided"]:
        said.append("not decidable under " + "; ".join(r["words"] for r in by["undecided"])
                    + " (runs that did not end ok)")
    return f"Readings ({len(rows)} re-run on this claim's runs): " + ", ".join(said) + "."

"""The numerics fingerprint that every generated block of the docs records.

A generated block (a pasted output, a Markdown block, a generated table or page) carries
the tag ``[numerics F; source S]`` in its opening comment:

- ``F`` hashes the metrics of short canonical runs (the paper arm supervised and
  unsupervised, Remark 4, every sampling law in both units of the error, both
  comparators, the payload, two URDF arms, MuJoCo as the plant, the interpreted engine,
  a sweep point through the batch engine, a tune trial through its evaluator),
  each rounded to 10 significant digits (1e-9 relative), and the defaults of the config
  and of every built-in scenario. A change of default, reading or kernel that moves a
  number moves ``F``; one that moves nothing leaves it alone.
- ``S`` hashes the generator's own source (the scripts the block's command names, or the
  generator file): a generator edited and not run again is noticed too.

``python docs/fingerprint.py`` prints ``F``. ``tests/test_docs_fresh.py`` (everyday set)
recomputes both for every block of README.md and docs/ and fails, naming the block and
the command that regenerates it, where they differ.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The tag in a block's opening comment.
TAG = re.compile(r" ?\[numerics ([0-9a-f]{12}); source ([0-9a-f]{12})\]")
#: The canonical runs: (name, scenario, changes). Short, so the whole set takes seconds.
RUNS = [
    ("paper-5.1 supervised", "paper-5.1", {"simulation.duration": 0.15}),
    ("paper-5.1 unsupervised", "paper-5.1-unsupervised", {"simulation.duration": 0.15}),
    ("paper-5.2 law 2", "paper-5.2", {"simulation.duration": 0.15}),
    ("paper-5.2 lambda_k", "paper-5.2-lambda", {"simulation.duration": 0.15}),
    ("Craig-Hsu-Sastry", "paper-5.2-unsupervised",
     {"simulation.duration": 0.15, "controller.kind": "craig", "controller.adapt_gain": 100.0}),
    ("Slotine-Li", "paper-5.2-unsupervised",
     {"simulation.duration": 0.15, "controller.kind": "slotine-li"}),
    ("paper-5.2 payload", "paper-5.2-payload", {"simulation.duration": 0.3}),
    ("ur5-payload", "ur5-payload", {"simulation.duration": 0.5}),
    ("panda-payload", "panda-payload", {"simulation.duration": 0.2}),
    ("paper-5.2 on MuJoCo", "paper-5.2", {"simulation.duration": 0.05,
                                          "simulation.plant": "mujoco"}),
    ("paper-5.2 interpreted", "paper-5.2", {"simulation.duration": 0.02,
                                            "simulation.engine": "python"}),
    *[(f"paper-5.2 {law}, error in {unit}", "paper-5.2",
       {"simulation.duration": 0.15, "sampling.law": law, "sampling.error_unit": unit})
      for law in ("eq14", "law1", "law3", "law4", "law5", "law6", "second-difference")
      for unit in ("rad", "deg")],
]
SWEEP = """
base = "paper-5.2"
seed = 0
[[grid]]
field = "estimator.c0"
values = [1e4]
[[grid]]
field = "simulation.duration"
values = [0.15]
"""


def _round(x):
    """A metric as a string of 10 significant digits (ints, strings and NaN as they are)."""
    if isinstance(x, bool) or x is None or isinstance(x, (int, str)):
        return x
    if isinstance(x, (list, tuple)) or getattr(x, "ndim", 0):
        return [_round(v) for v in list(x)]
    x = float(x)
    if not math.isfinite(x):
        return repr(x)
    return f"{x:.9e}"


#: What a run reports that is not its numerics (how and where it ran).
NOT_NUMERICS = ("name", "engine", "wall_time_s", "compile_time_s", "seed")


def _metrics(m: dict) -> dict:
    return {k: _round(v) for k, v in sorted(m.items()) if k not in NOT_NUMERICS}


def canonical() -> dict:
    """The canonical runs' rounded metrics and the defaults, by name."""
    import adaptarm
    from adaptarm.experiments import scenarios
    from adaptarm.sweep.chunk import run_chunk
    from adaptarm.tune.evaluate import draw_values, run_configs
    from adaptarm.tune.load import load_tune

    out = {"defaults": adaptarm.Config().model_dump(mode="json"),
           "scenarios": {n: adaptarm.load_scenario(n).model_dump(mode="json")
                         for n in scenarios()}}
    for name, scenario, changes in RUNS:
        res = adaptarm.simulate(adaptarm.load_scenario(scenario).with_changes(changes))
        out[name] = _metrics(res.metrics)
    base = adaptarm.load_scenario("paper-5.2")
    rows = run_chunk(SWEEP, base.to_toml(), [0]).to_dict("records")
    out["sweep point"] = _metrics(rows[0])
    spec, _, tbase = load_tune(ROOT / "examples" / "tune_payload.toml")
    changes = {**draw_values(spec, "train", 0), "simulation.duration": 0.3,
               **{p.fields[0]: (p.low * p.high) ** 0.5 if p.log else (p.low + p.high) / 2
                  for p in spec.search if p.type == "float"}}
    out["tune trial"] = _metrics(run_configs(tbase.to_toml(), [changes])[0])
    return out


def _digest(obj) -> str:
    text = json.dumps(obj, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


@functools.cache
def numerics() -> str:
    """The fingerprint F of the numerics (seconds: the canonical runs)."""
    return _digest(canonical())


def _with_siblings(path: Path, seen: set) -> None:
    """``path`` and, recursively, the modules beside it that it imports."""
    if path in seen or not path.is_file() or path == Path(__file__).resolve():
        return  # this file's own changes move F
    seen.add(path)
    if path.suffix == ".py":
        for name in re.findall(r"^\s*(?:from|import)\s+(\w+)", path.read_text(), re.M):
            _with_siblings(path.parent / f"{name}.py", seen)


def source(command: str) -> str:
    """The fingerprint S of a generator's source.

    The files under the repository that ``command`` names (``python examples/x.py``,
    ``docs/update_tuning.py``) and the modules beside them that they import
    (``examples/results_common.py``), and for an ``adaptarm`` command the command line's
    own modules (``src/adaptarm/cli``: what it prints), hashed.
    """
    seen: set = set()
    for word in re.findall(r"[\w./-]+\.(?:py|toml)", command):
        _with_siblings(ROOT / word, seen)
    if re.search(r"(^|[;&|(]\s*)adaptarm\b", command):  # what the command line prints
        seen.update((ROOT / "src" / "adaptarm" / "cli").glob("*.py"))
    found = [p.relative_to(ROOT).as_posix() + "\n" + p.read_text() for p in seen]
    return hashlib.sha256("\n".join(sorted(found)).encode()).hexdigest()[:12]


def tag(command: str) -> str:
    """The tag a generated block records: ``[numerics F; source S]``."""
    return f"[numerics {numerics()}; source {source(command)}]"


#: The opening comment of a generated block: a pasted output or Markdown block
#: (docs/update_outputs.py), or a block or page a generator writes, which names itself
#: (``<!-- generated by python docs/update_x.py ... -->``, ``<!-- measured: generated by
#: docs/update_x.py ... -->``, ``<!-- tune-results:start ... -->``).
OPENER = re.compile(r"<!-- (output|markdown|measured|tune-results:start|generated)(:| by)?"
                    r" ?(.*?)(?: ?\[numerics ([0-9a-f]{12}); source ([0-9a-f]{12})\])? -->")
#: Where a generator does not name itself in its comment.
GENERATORS = {"tune-results:start": "docs/update_tuning.py"}


def blocks(text: str) -> list[dict]:
    """Each generated block of a page.

    Its ``label`` (the comment), the ``command`` that regenerates it, the command whose
    ``source`` it hashes, and the recorded ``numerics`` and ``source`` fingerprints (None
    where the block has no tag).
    """
    found = []
    for m in OPENER.finditer(text):
        kind, rest = m.group(1), m.group(3)
        if kind in ("output", "markdown"):
            source_of, regenerate = rest, "python docs/update_outputs.py {page}"
        else:
            named = re.search(r"docs/update_\w+\.py", rest)
            script = named.group(0) if named else GENERATORS.get(kind, "")
            source_of, regenerate = script, f"python {script}"
        found.append({"label": f"<!-- {kind} {rest} -->".replace("  ", " "),
                      "command": regenerate, "source_of": source_of,
                      "numerics": m.group(4), "source": m.group(5)})
    return found


if __name__ == "__main__":
    sys.stdout.write(numerics() + "\n")

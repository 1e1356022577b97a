"""Regenerate tests/data/reference_runs.json from the current code.

Run only after a change that is meant to alter the simulated behaviour, and say so
in the commit message: ``python tests/regenerate_references.py``.
"""

import json
from pathlib import Path

import numpy as np

import adaptarm

SCENARIOS = ["paper-5.1-unsupervised", "paper-5.2-unsupervised"]


def main():
    out = {}
    for name in SCENARIOS:
        res = adaptarm.simulate(adaptarm.load_scenario(name))
        idx = np.linspace(0, len(res.arrays["t"]) - 1, 25).astype(int).tolist()
        out[name] = {
            "samples": idx,
            "q": res.arrays["q"][idx].tolist(),
            "p_hat": res.arrays["p_hat"][idx].tolist(),
            "metrics": {k: res.metrics[k] for k in ("ise", "max_abs_error", "final_param_error")},
        }
    path = Path(__file__).parent / "data" / "reference_runs.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()

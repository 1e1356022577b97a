"""The command line's tables: names and numbers whole, an infinite objective explained."""

import io
import re
from types import SimpleNamespace

import numpy as np
import pytest
from rich.console import Console

from adaptarm.cli import output

NAMES = ["computed torque, true parameters", "sampling second-difference",
         "Craig-Hsu-Sastry", "Slotine-Li"]
#: The nine columns of ``adaptarm compare``'s first table.
HEADERS = ["family", "trials (feasible)", "training mean(ise) [rad^2 s]",
           "held-out mean(ise) [rad^2 s]", "held-out median ise [rad^2 s]",
           "held-out max ise [rad^2 s]", "held-out failed draws", "mean period [s]",
           "held-out median regressor condition"]


def _shown(monkeypatch, width):
    buf = io.StringIO()
    monkeypatch.setattr(output, "out", Console(width=width, file=buf, color_system=None))
    rows = [[n, "50 (46)", "7.351e-08", "inf (2 of 32 draws failed)", "3.874e-08",
             "1.549e-06", "2", "0.0005999", "12.5"] for n in NAMES]
    output.show(output.table("families", HEADERS, rows, right=HEADERS[1:]))
    return buf.getvalue()


@pytest.mark.parametrize("width", [120, 100])
def test_a_wide_table_keeps_names_and_numbers_whole(monkeypatch, width):
    text = _shown(monkeypatch, width)
    lines = text.splitlines()
    assert "\u2026" not in text and "..." not in text  # nothing cut with an ellipsis
    assert max(len(ln) for ln in lines) <= width  # nor cropped at the edge
    words = {w for ln in lines for w in re.split(r"[\s│┃]+", ln)}
    for name in NAMES:  # a name wraps between its words, each word whole
        assert set(name.split()) <= words, (width, name)
    for number in ("7.351e-08", "1.549e-06", "0.0005999", "12.5"):
        assert number in words, (width, number)


def test_a_table_too_wide_for_its_words_folds_them(monkeypatch):
    text = _shown(monkeypatch, 60)
    assert "\u2026" not in text and max(len(ln) for ln in text.splitlines()) <= 60
    firsts = "".join(ln.split("│")[1].strip() for ln in text.splitlines()
                     if ln.startswith("│"))
    assert "Craig-Hsu-Sastry" in firsts  # folded onto lines, every letter there


def test_compare_shows_what_an_infinite_held_out_mean_means():
    from adaptarm.tune.compare_out import compare_markdown

    spec = SimpleNamespace(objective=[SimpleNamespace(label="mean(ise)", metric="ise")],
                           scenarios=SimpleNamespace(train=8, holdout=32))
    import pandas as pd

    row = {"family": "Craig-Hsu-Sastry", "trials": 50, "feasible_trials": 46,
           "train:mean(ise)": 7.351e-08, "holdout:mean(ise)": np.inf,
           "holdout_ok:median(ise)": 3.874e-08, "holdout_ok:max(ise)": 1.549e-06,
           "holdout_failed_draws": 2, "holdout:mean(mean_period)": 0.0006,
           "holdout_ok:median(regressor_condition)": 12.5}
    ok = {**row, "family": "Slotine-Li", "holdout:mean(ise)": 5.574e-08,
          "holdout_failed_draws": 0}
    text = compare_markdown(spec, pd.DataFrame([row, ok]))
    cells = {ln.split("|")[1].strip(): [c.strip() for c in ln.split("|")[2:-1]]
             for ln in text.splitlines() if ln.startswith("| ") and "---" not in ln}
    assert "inf (2 of 32 draws failed)" in cells["Craig-Hsu-Sastry"]
    assert "1.549e-06" in cells["Craig-Hsu-Sastry"]  # the max over the draws that ran ok
    assert "5.574e-08" in cells["Slotine-Li"] and not any("inf" in c for c in cells["Slotine-Li"])

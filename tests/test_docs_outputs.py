"""The docs' pasted outputs are what the code prints now (docs/update_outputs.py's blocks).

Slow: each marked command runs again (a reproduce among them). A block that differs,
but for its timings, fails naming its page and command; ``python docs/update_outputs.py``
writes them anew.
"""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("update_outputs", ROOT / "docs" / "update_outputs.py")
outputs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(outputs)


def test_the_volatile_parts_are_masked_and_nothing_else():
    a = "│ ise │ 1e-06 │\n│ wall_time_s │ 0.5 │\nwrote x, 84 runs in 4.7 s\n"
    b = "│ ise │ 1e-06 │\n│ wall_time_s │ 9.1 │\nwrote x, 84 runs in 44.0 s\n"
    assert outputs.steady(a) == outputs.steady(b)
    assert outputs.steady(a) != outputs.steady(a.replace("1e-06", "2e-06"))
    wide = "┃ metric ┃       value ┃\n┡━━━━━━━━╇━━━━━━━━━━━━━┩\n│ ise    │  0.00297081 │\n"
    narrow = "┃ metric ┃      value ┃\n┡━━━━━━━━╇━━━━━━━━━━━━┩\n│ ise    │ 0.00297081 │\n"
    assert outputs.steady(wide) == outputs.steady(narrow)  # a timing row's width, gone
    assert outputs.PROGRESS.search("paper-5.2 ━━━━━━━━━━━━ 100.0% 0:00:01")
    assert outputs.PROGRESS.search("ur5-payload-id                      1.2% 0:00:00")
    assert not outputs.PROGRESS.search("┏━━━━━━━━━━━━━━━━━━┳━━━━━━━━━━━━━┓")


def test_every_page_with_markers_is_found():
    found = {p.relative_to(ROOT).as_posix() for p in outputs.pages()}
    assert {"docs/getting-started.md", "docs/tutorials/urdf-arm.md",
            "docs/tutorials/mujoco.md"} <= found


#: Pages whose commands take minutes (docs/results.md's studies, the motions tutorial's
#: two excitation designs): their staleness is the everyday set's to notice
#: (tests/test_docs_fresh.py: fingerprints of the numerics and of each command's
#: scripts), and ``python docs/update_outputs.py PAGE`` rewrites them.
BY_FINGERPRINT = {"docs/results.md", "docs/tutorials/motions.md"}


@pytest.mark.slow
@pytest.mark.parametrize("page", [p.relative_to(ROOT).as_posix() for p in outputs.pages()
                                  if p.relative_to(ROOT).as_posix() not in BY_FINGERPRINT])
def test_pasted_outputs_are_current(page):
    stale = outputs.stale(ROOT / page)
    assert not stale, (f"{page}: the pasted output of {stale} is not what the code prints "
                       "now; run python docs/update_outputs.py " + page)

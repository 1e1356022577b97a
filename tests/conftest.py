"""Suite-wide set-up: one warm-up of the compiled loop, shared by every test.

The sampled-data loop is compiled by Numba once and cached on disk (``__pycache__``
beside the sources, or ``$NUMBA_CACHE_DIR``). The warm-up below compiles it (cold
cache) or loads it (warm cache) at the start of the session, on a 2 ms run of the
paper's arm, so that the tests after it, and the CLI, sweep and Dask processes they
start, all find it ready and no two processes compile it at the same time. The time it
took is printed at the end of the session; ``--durations`` then shows each test's own
cost. It runs only when a collected test module uses the loop, and not at all with
``ADAPTARM_TEST_WARMUP=0``.

Slow tests (long runs, many processes, the browser, kill -9, anything over about 5 s
on a warm cache) carry ``@pytest.mark.slow`` and are deselected by default
(``[tool.pytest.ini_options]`` in pyproject.toml): ``python -m pytest -m slow`` runs
them alone, ``python -m pytest -m "slow or not slow"`` runs everything (``.ci/run``).
"""

import os
import time

import pytest

# The suite compiles the loop in its own process (the warm-up below), not in a detached
# background build (adaptarm.precompile): tests of that build set the variable back.
os.environ["ADAPTARM_BACKGROUND_COMPILE"] = "0"

#: Source text that marks a test module as a user of the loop (single runs) ...
_LOOP_USERS = ("simulate(", "Controller(", '"-m", "adaptarm"', "CliRunner", "run_sweep")
#: ... and of the URDF arms' compiled family (adaptarm.plants.tree).
_URDF_USERS = ("ur5", "panda", "urdf")
_WARMUP = {}


def _uses(items, needles) -> bool:
    texts = {item.path: None for item in items if item.path is not None}
    for path in texts:
        try:
            text = path.read_text()
        except OSError:
            continue
        if any(needle in text for needle in needles):
            return True
    return False


@pytest.fixture(scope="session", autouse=True)
def compiled_loop(request):
    """Compile or load the paper arm's loop (and the URDF arms' if used) once."""
    items = request.session.items
    if os.environ.get("ADAPTARM_TEST_WARMUP", "1") == "0" or not _uses(items, _LOOP_USERS):
        return
    import adaptarm

    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.002})
    start = time.perf_counter()
    adaptarm.simulate(cfg)
    _WARMUP["loop"] = time.perf_counter() - start
    if _uses(items, _URDF_USERS):  # the URDF arms' loop: one compile for every chain
        start = time.perf_counter()
        adaptarm.simulate(adaptarm.load_scenario("ur5-payload").with_changes(
            {"simulation.duration": 0.002}))
        _WARMUP["URDF loop"] = time.perf_counter() - start


def pytest_terminal_summary(terminalreporter):
    """Say what the warm-up cost (compilation on a cold cache, loading on a warm one)."""
    if _WARMUP:
        parts = ", ".join(f"{name} {sec:.1f} s" for name, sec in _WARMUP.items())
        terminalreporter.write_line(f"adaptarm warm-up (compile or load from Numba's cache): "
                                    f"{parts}")

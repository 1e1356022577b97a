"""Suite-wide set-up: one warm-up of the compiled loop, shared by every test.

The sampled-data loop is compiled by Numba once and cached on disk (``__pycache__``
beside the sources, or ``$NUMBA_CACHE_DIR``). The warm-up below compiles it (cold
cache) or loads it (warm cache) at the start of the session, on a 2 ms run of the
paper's arm, so that the tests after it, and the CLI, sweep and Dask processes they
start, all find it ready and no two processes compile it at the same time. The time it
took is printed at the end of the session; ``--durations`` then shows each test's own
cost. It runs only when a collected test module uses the loop, and not at all with
``ADAPTARM_TEST_WARMUP=0``.

The default run spreads the tests over the machine's cores (pytest-xdist, ``-n auto``
in pyproject.toml; ``-n 0`` runs them in this process). Then the warm-up runs once,
in the controlling process before the workers start, with the paper arm's loop and
the URDF arms' loop built side by side in two processes (a cold cache: about 100 s
instead of 160 s one after the other); each worker's fixture below only loads them.

Slow tests (long runs, many processes, the browser, kill -9, anything over about 5 s
on a warm cache) carry ``@pytest.mark.slow`` and are deselected by default
(``[tool.pytest.ini_options]`` in pyproject.toml): ``python -m pytest -m slow`` runs
them alone, ``python -m pytest -m "slow or not slow"`` runs everything (``.ci/run``).
"""

import os
import subprocess
import sys
import time
from pathlib import Path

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


_WARM_UP_CODE = ("import adaptarm; adaptarm.simulate(adaptarm.load_scenario({name!r})"
                 ".with_changes({{'simulation.duration': 0.002}}))")


def _test_files(args) -> list:
    files = []
    for arg in args:
        path = Path(str(arg).split("::")[0])
        files += sorted(path.rglob("test_*.py")) if path.is_dir() else [path]
    return [f for f in files if f.suffix == ".py"]


def _file_uses(files, needles) -> bool:
    for path in files:
        try:
            if any(needle in path.read_text() for needle in needles):
                return True
        except OSError:
            continue
    return False


def pytest_configure(config):
    """With xdist workers: build (or load) the loops here, side by side, before they start."""
    workers = getattr(config.option, "numprocesses", None)
    if hasattr(config, "workerinput") or not workers or \
            os.environ.get("ADAPTARM_TEST_WARMUP", "1") == "0":
        return
    files = _test_files(config.args or config.getini("testpaths"))
    names = [("loop", "paper-5.2")] if _file_uses(files, _LOOP_USERS) else []
    if names and _file_uses(files, _URDF_USERS):
        names.append(("URDF loop", "ur5-payload"))
    start = time.perf_counter()
    procs = [(label, subprocess.Popen([sys.executable, "-c", _WARM_UP_CODE.format(name=name)]))
             for label, name in names]
    for label, proc in procs:
        if proc.wait() != 0:
            raise pytest.UsageError(f"the warm-up of the {label} failed (exit {proc.returncode})")
        _WARMUP[label] = time.perf_counter() - start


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

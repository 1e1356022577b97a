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
them alone, ``python -m pytest -m "slow or not slow"`` runs everything. Those that time
themselves (or the moments of their kills) carry ``@pytest.mark.serial`` too:
``.ci/run`` spreads the others over the cores, then runs these in one process.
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
#: The warm-ups: (label, a scenario whose 2 ms run builds or loads that loop); the
#: URDF loop's only where the paper arm's is wanted too.
_WARM_UPS = (("loop", "paper-5.2"), ("URDF loop", "ur5-payload"))
_WARM_UP_CHANGES = {"simulation.duration": 0.002}
_WARMUP = {}


def _uses(paths, needles) -> bool:
    """Whether any of the files ``paths`` contains one of ``needles``."""
    for path in dict.fromkeys(paths):
        try:
            text = path.read_text()
        except OSError:
            continue
        if any(needle in text for needle in needles):
            return True
    return False


def _warm_ups(paths) -> tuple:
    """The :data:`_WARM_UPS` the test files ``paths`` need."""
    paths = list(paths)
    if not _uses(paths, _LOOP_USERS):
        return ()
    return _WARM_UPS if _uses(paths, _URDF_USERS) else _WARM_UPS[:1]


def _test_files(args) -> list:
    files = []
    for arg in args:
        path = Path(str(arg).split("::")[0])
        files += sorted(path.rglob("test_*.py")) if path.is_dir() else [path]
    return [f for f in files if f.suffix == ".py"]


def pytest_configure(config):
    """With xdist workers: build (or load) the loops here, side by side, before they start."""
    workers = getattr(config.option, "numprocesses", None)
    if hasattr(config, "workerinput") or not workers or \
            os.environ.get("ADAPTARM_TEST_WARMUP", "1") == "0":
        return
    wanted = _warm_ups(_test_files(config.args or config.getini("testpaths")))
    start = time.perf_counter()
    procs = [(label, subprocess.Popen([sys.executable, "-c", (
        f"import adaptarm; adaptarm.simulate(adaptarm.load_scenario({name!r})"
        f".with_changes({_WARM_UP_CHANGES!r}))")])) for label, name in wanted]
    for label, proc in procs:
        if proc.wait() != 0:
            raise pytest.UsageError(f"the warm-up of the {label} failed (exit {proc.returncode})")
        _WARMUP[label] = time.perf_counter() - start


@pytest.fixture(scope="session", autouse=True)
def compiled_loop(request):
    """Compile or load the paper arm's loop (and the URDF arms' if used) once."""
    if os.environ.get("ADAPTARM_TEST_WARMUP", "1") == "0":
        return
    import adaptarm

    for label, name in _warm_ups(item.path for item in request.session.items
                                 if item.path is not None):
        start = time.perf_counter()
        adaptarm.simulate(adaptarm.load_scenario(name).with_changes(_WARM_UP_CHANGES))
        _WARMUP[label] = time.perf_counter() - start


def pytest_terminal_summary(terminalreporter):
    """Say what the warm-up cost (compilation on a cold cache, loading on a warm one)."""
    if _WARMUP:
        parts = ", ".join(f"{name} {sec:.1f} s" for name, sec in _WARMUP.items())
        terminalreporter.write_line(f"adaptarm warm-up (compile or load from Numba's cache): "
                                    f"{parts}")

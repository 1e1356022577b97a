"""What the explorer's benchmarks share: a free port, and the package at a git revision.

:func:`revision` makes a worktree of a revision with its bytecode written and the
scenario's compiled loop built in the foreground, so that the revision's rounds time
what a warm user's would; :func:`bytecode` writes this tree's own bytecode too.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

#: The repository's root.
ROOT = Path(__file__).resolve().parents[1]
#: The metrics cell of the current run, in the page.
CELL = 'td[data-key="ise"][data-run="now"]'
#: True once the page shows the current run's metrics (``window.__deep``: browser_helpers).
METRICS_SHOWN = f"() => window.__deep && window.__deep('{CELL}') !== null"


def port() -> int:
    """A free local TCP port."""
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def bytecode(src: str) -> None:
    """The package's bytecode written at ``src``.

    A fresh worktree has none, and PYTHONDONTWRITEBYTECODE, if set, keeps a round from
    writing it: each round would compile the sources again.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run([sys.executable, "-m", "compileall", "-q", src], check=True,
                   capture_output=True, env=env)


def built(src: str, scenario: str) -> None:
    """The compiled loop of ``scenario`` built for the package at ``src``, in the
    foreground (a cold cache would make its first rounds run interpreted beside a
    background build)."""
    code = ("import adaptarm, sys; adaptarm.simulate(adaptarm.load_scenario(sys.argv[1])"
            ".with_changes({'simulation.engine': 'compiled'}))")
    subprocess.run([sys.executable, "-c", code, scenario], check=True, capture_output=True,
                   env={**os.environ, "PYTHONPATH": src})


def env_for(src: str | None) -> dict:
    """The environment of a command run from the package at ``src`` (None: the installed)."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([src, *filter(None, [env.get("PYTHONPATH")])])
    return env


@contextmanager
def revision(rev: str | None, scenario: str, tmp: str):
    """The ``src`` folder of a worktree of ``rev``, ready (None if ``rev`` is None);
    this tree's bytecode written too. The worktree is removed afterwards."""
    bytecode(str(ROOT / "src"))
    if rev is None:
        yield None
        return
    tree = str(Path(tmp) / "against")
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", tree, rev],
                   check=True, capture_output=True)
    try:
        src = str(Path(tree) / "src")
        bytecode(src)
        built(src, scenario)
        yield src
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", tree],
                       check=False, capture_output=True)

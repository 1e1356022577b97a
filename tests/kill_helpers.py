"""What the kill -9 tests share: leftovers to look for, and a fork server.

:class:`ForkServer` is one Python process that has imported adaptarm (and what its
commands import) and loaded the compiled loop once; each :meth:`ForkServer.run` forks
it into a fresh process running the command line, which the test kills with SIGKILL
at the moment it chooses. A command started this way is a real process killed for
real, without the two or three seconds of imports a new interpreter pays: that is what
lets a test kill a command at dozens of instants in a minute.
"""

import json
import os
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

from adaptarm.fileio import is_temp

_SERVER = r"""
import json, os, sys, threading, traceback
import adaptarm, matplotlib, optuna, pandas, pyarrow.parquet
matplotlib.use("Agg")
import matplotlib.pyplot
from adaptarm.cli import app
adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
    {"simulation.duration": 0.002}))
assert threading.active_count() == 1  # fork only a process with one thread
print(json.dumps({"ready": True}), flush=True)
for line in sys.stdin:
    request = json.loads(line)
    pid = os.fork()
    if pid == 0:
        code = 1
        try:
            os.chdir(request["cwd"])
            fd = os.open(request["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            os.dup2(os.open(os.devnull, os.O_RDONLY), 0)
            try:
                app(request["argv"], prog_name="adaptarm")
                code = 0
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else int(exc.code is not None)
        except BaseException:
            traceback.print_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    print(json.dumps({"pid": pid}), flush=True)
    _, status = os.waitpid(pid, 0)
    print(json.dumps({"code": os.waitstatus_to_exitcode(status)}), flush=True)
"""


def temps(out: Path) -> list[Path]:
    """Temporary files (:func:`adaptarm.fileio.is_temp`) anywhere under ``out``."""
    return [p for p in out.rglob("*") if is_temp(p)]


class ForkServer:
    """Starts ``adaptarm ARGS`` as a fork of a warm process; see the module."""

    def __init__(self, timeout: float = 180.0):
        env = {**os.environ, "ADAPTARM_BACKGROUND_COMPILE": "0"}
        self.proc = subprocess.Popen([sys.executable, "-c", _SERVER], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, bufsize=0, env=env)
        self._buffer = b""
        assert self._line(timeout) == {"ready": True}

    def _line(self, timeout: float | None):
        """The server's next message, or None if none came within ``timeout`` s."""
        end = None if timeout is None else time.monotonic() + timeout
        while b"\n" not in self._buffer:
            left = None if end is None else max(0.0, end - time.monotonic())
            ready, _, _ = select.select([self.proc.stdout], [], [], left)
            if not ready:
                return None
            chunk = os.read(self.proc.stdout.fileno(), 4096)
            assert chunk, "the fork server ended"
            self._buffer += chunk
        line, self._buffer = self._buffer.split(b"\n", 1)
        return json.loads(line)

    def run(self, argv: list[str], cwd: Path, log: Path, *, kill_after: float | None = None,
            kill_when=None, timeout: float = 120.0) -> tuple[int, float]:
        """Run ``adaptarm argv`` in ``cwd``; SIGKILL it ``kill_after`` s after its start.

        ``kill_when`` (a callable, polled every millisecond) kills it instead as soon
        as it returns True.

        Returns
        -------
        tuple
            Its exit status (``-9`` when killed) and its seconds.

        Raises
        ------
        AssertionError
            It ran past ``timeout`` (a hang: it is killed first).
        """
        log.write_text("")  # a child killed before it opens its log leaves it empty
        t0 = time.monotonic()
        self.proc.stdin.write(json.dumps({"argv": [str(a) for a in argv], "cwd": str(cwd),
                                          "log": str(log)}).encode() + b"\n")
        pid = self._line(30)["pid"]
        wait = timeout if kill_after is None else min(kill_after, timeout)
        done = None
        while done is None and time.monotonic() < t0 + wait:
            done = self._line(0.001 if kill_when else t0 + wait - time.monotonic())
            if done is None and kill_when is not None and kill_when():
                kill_after = wait = 0.0
                break
        if done is None:
            os.kill(pid, signal.SIGKILL)
            done = self._line(30)
            assert kill_after is not None and kill_after <= timeout, (
                f"adaptarm {argv} ran past {timeout} s: {log.read_text()[-2000:]}")
        return done["code"], time.monotonic() - t0

    def close(self) -> None:
        """End the server."""
        self.proc.stdin.close()
        self.proc.wait(timeout=30)

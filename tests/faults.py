"""OS failures for tests, stubbed: a full disk, a read-only folder, refused standard streams.

No mount, no root assumed: a full disk is ``os.fsync`` (and the NetCDF library's
write) refused with ENOSPC (or another errno); a read-only folder is ``chmod 0o555``,
and where that stops nothing (the tests run as root) the calls that create, change,
rename or remove entries in it, and the opens for writing there, are refused with
EROFS instead. Either can start mid-command: a :class:`Switch` turned on by the test,
or after a number of the calls it watches. :func:`refused_case` runs a command under
one such fault and checks what the command line promises (the CLI fuzz tests).
"""

import builtins
import contextlib
import errno
import io
import json
import os
import stat
import sys
from pathlib import Path

import pytest


def refused(code: int, filename=None) -> OSError:
    """The OSError the system gives for ``code``."""
    return OSError(code, os.strerror(code), *(() if filename is None else (filename,)))


class Switch:
    """A fault, off until :meth:`on`, or from the start, or after ``after`` watched calls."""

    def __init__(self, active: bool = False, after: int | None = None):
        self.active, self.after, self.calls, self.hits = active, after, 0, 0
        self.actions = []

    def on(self) -> None:
        if not self.active:
            self.active = True  # first: an action's own calls are not watched again
            for action in self.actions:
                action()

    def hit(self) -> bool:
        """Count a watched call; whether the fault refuses it."""
        self.calls += 1
        if not self.active and self.after is not None and self.calls > self.after:
            self.on()
        self.hits += self.active
        return self.active


def full_disk(monkeypatch, switch: Switch | None = None, *, netcdf: bool = True,
              code: int = errno.ENOSPC) -> Switch:
    """``os.fsync`` (and with ``netcdf`` the NetCDF library's writes) refused with ``code``
    while ``switch`` is on (default: from the start)."""
    import xarray as xr

    switch = Switch(active=True) if switch is None else switch
    real_fsync, real_netcdf = os.fsync, xr.Dataset.to_netcdf

    def fsync(fd):
        if switch.hit():
            raise refused(code)
        return real_fsync(fd)

    def to_netcdf(self, path=None, *args, **kwargs):
        if switch.hit():
            Path(path).write_bytes(b"\x89HDF\r\n\x1a\n")  # what the library had begun
            raise RuntimeError("NetCDF: HDF error")
        return real_netcdf(self, path, *args, **kwargs)

    monkeypatch.setattr(os, "fsync", fsync)
    if netcdf:
        monkeypatch.setattr(xr.Dataset, "to_netcdf", to_netcdf)
    return switch


def _writable(folder: Path) -> bool:
    probe = folder / ".probe-after-chmod"
    try:
        probe.write_text("x")
    except OSError:
        return False
    probe.unlink()
    return True


_WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_APPEND | os.O_TRUNC


def _inside(folder: Path, path) -> bool:
    if isinstance(path, int):
        return False
    real = Path(os.path.realpath(os.fsdecode(os.fspath(path))))
    return real == folder or folder in real.parents


def _stubs(mp, folder: Path, switch: Switch) -> None:
    """EROFS for every write under ``folder`` once the switch is on and chmod did nothing."""
    def erofs(*names):
        return OSError(errno.EROFS, os.strerror(errno.EROFS), *map(os.fspath, names))

    def one(real, writes=lambda *a, **k: True):
        def stub(path, *args, **kwargs):
            if _inside(folder, path) and writes(*args, **kwargs) and switch.hit() \
                    and switch.stub:
                raise erofs(path)
            return real(path, *args, **kwargs)
        return stub

    def two(real):  # symlink, link, rename, replace
        def stub(src, dst, *args, **kwargs):
            if (_inside(folder, dst) or _inside(folder, src)) and switch.hit() \
                    and switch.stub:
                raise erofs(src, dst) if not isinstance(src, int) else erofs(dst)
            return real(src, dst, *args, **kwargs)
        return stub

    def mode(m="r", *a, **k):
        return any(c in m for c in "wax+")

    mp.setattr(os, "open", one(os.open, lambda flags, *a, **k: bool(flags & _WRITE_FLAGS)))
    mp.setattr(builtins, "open", one(builtins.open, mode))
    mp.setattr(io, "open", one(io.open, mode))
    for name in ("mkdir", "unlink", "rmdir", "truncate"):
        mp.setattr(os, name, one(getattr(os, name)))
    for name in ("symlink", "link", "rename", "replace"):
        mp.setattr(os, name, two(getattr(os, name)))


@contextlib.contextmanager
def read_only(folder, switch: Switch | None = None):
    """``folder`` read-only inside the block, from ``switch.on()`` (default: at once).

    Yields the switch; ``switch.how`` says which way it was made read-only ("chmod",
    or "stub" where chmod stopped nothing). After the block the folder is writable.
    """
    folder = Path(os.path.realpath(folder))
    switch = Switch(active=True) if switch is None else switch
    switch.stub, switch.how = False, None
    mode = stat.S_IMODE(folder.stat().st_mode)

    def make_read_only():
        os.chmod(folder, 0o555)
        if _writable(folder):  # root: chmod stops nothing
            switch.stub, switch.how = True, "stub"
        else:
            switch.how = "chmod"

    switch.actions.append(make_read_only)
    mp = pytest.MonkeyPatch()
    _stubs(mp, folder, switch)
    try:
        if switch.active:
            make_read_only()
        yield switch
    finally:
        mp.undo()
        os.chmod(folder, mode)


# ------------------------------------------------------------------ a command under a fault

#: The faults :func:`refused_case` knows.
FAULTS = ("ENOSPC", "EDQUOT", "EIO", "netcdf", "read-only", "stdout closed", "stdout full",
          "stdout pipe", "stderr closed", "stderr full")
#: The commands it runs, each writing into ROOT/out (or printing only).
COMMANDS = ("run", "laws", "sweep", "animate", "config", "scenarios", "tune")
_TUNE = ('base = "paper-5.2-unsupervised"\ntrials = 2\n[set]\n"simulation.duration" = 0.01\n'
         '[[search]]\nfield = "estimator.c0"\nlow = 1.0\nhigh = 1e8\nlog = true\n'
         '[scenarios]\ntrain = 1\nholdout = 1\n[[objective]]\nmetric = "ise"\n')
_SWEEP = ('base = "paper-5.2"\nchunk = 1\n[set]\n"simulation.duration" = 0.005\n'
          '[[grid]]\nfield = "supervisor.n1"\nvalues = [0, 1]\n')


def command_args(which: str, root: Path, record: Path) -> list[str]:
    """The arguments of a short ``which`` writing into ``root/out``."""
    out = root / "out"
    short = ["--set", "simulation.duration=0.005"]
    if which == "run":
        out.mkdir()
        (out / "run.nc").write_bytes(record.read_bytes())  # an earlier run's record
        return ["run", "--scenario", "paper-5.2", *short, "--out", str(out)]
    if which == "laws":
        return ["laws", *short, "--csv", str(out / "laws.csv")]
    if which == "sweep":
        (root / "s.toml").write_text(_SWEEP)
        return ["sweep", str(root / "s.toml"), "--out", str(out)]
    if which == "animate":
        return ["animate", str(record), "--frames", "2", "--out", str(out / "arm.gif")]
    if which == "tune":
        (root / "t.toml").write_text(_TUNE)
        return ["tune", str(root / "t.toml"), "--out", str(out)]
    return ["config", "show", "paper-5.2"] if which == "config" else ["scenarios"]


def stream_of(kind: str):
    """A standard stream refusing writes: "closed" (None), "full" (/dev/full), "pipe"."""
    if kind == "closed":
        return None
    if kind == "full":
        return open("/dev/full", "w")  # noqa: SIM115 - closed by the caller
    read, write = os.pipe()
    os.close(read)
    return open(write, "w")  # noqa: SIM115


def close_quietly(stream) -> None:
    """Close a stream that may refuse its last flush."""
    if stream is not None:
        with contextlib.suppress(OSError):
            stream.close()


def invoke_on(app, args, stdout, stderr) -> int:
    """The command line on these standard streams, as the process would have them."""
    saved = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = stdout, stderr
    try:
        app(args=args, prog_name="adaptarm")
    except SystemExit as exc:
        return exc.code
    finally:
        sys.stdout, sys.stderr = saved
    raise AssertionError("no exit")


def refused_case(app, which: str, fault: str, after: int, root: Path, record: Path):
    """Run ``which`` with ``fault`` from the watched call number ``after`` on; check it.

    Checked: no exception but the exit, an exit status the CLI documents, one error line
    per problem naming an option, a path or the stream (standard error working), no
    temporary file left, every file in ``root/out`` whole (a record loads, a table reads).
    Returns ``(exit status, standard output, standard error)``.
    """
    root.mkdir(parents=True, exist_ok=True)
    args = command_args(which, root, record)
    (root / "out").mkdir(exist_ok=True)
    out, err = io.StringIO(), io.StringIO()
    streams = {"stdout": out, "stderr": err}
    with pytest.MonkeyPatch.context() as mp, contextlib.ExitStack() as stack:
        if fault.startswith("std"):
            name, kind = fault.split()
            opened = streams[name] = stream_of(kind)
            if opened is not None:
                stack.callback(close_quietly, opened)
        elif fault == "read-only":
            stack.enter_context(read_only(root / "out", Switch(after=after)))
        else:
            full_disk(mp, Switch(after=after), netcdf=fault == "netcdf",
                      code=getattr(errno, fault, errno.ENOSPC))
        code = invoke_on(app, args, streams["stdout"], streams["stderr"])
    said = err.getvalue()
    assert "Traceback" not in said + out.getvalue(), (args, fault, said)
    assert code in (0, 2, 3, 4), (args, fault, code, said)
    lines = [ln for ln in said.splitlines() if ln.startswith(("error:", "Error:"))]
    if code == 2 and not fault.startswith("stderr"):
        assert lines, (args, fault, said)
        for line in lines:
            assert any(n in line for n in ("--out", "--csv", "standard output", "RUNS",
                                           str(root))), (args, fault, line)
    if fault.startswith("stdout"):
        assert code != 0, (args, fault, code)  # every command reports on standard output
    _whole(root / "out", temps=fault == "read-only")
    return code, out.getvalue(), said


def _whole(folder: Path, *, temps: bool = False) -> None:
    """Every file a complete one of its kind, and no temporary file (unless ``temps``: a
    folder that turned read-only between a temporary file's creation and its removal
    keeps it; nothing can remove it there)."""
    import pandas as pd
    import xarray as xr

    from adaptarm.fileio import is_temp

    for path in folder.rglob("*"):
        if not path.is_file() or (temps and is_temp(path)):
            continue
        assert not is_temp(path), path
        if path.suffix == ".nc":
            xr.open_dataset(path, engine="netcdf4").close()
        elif path.suffix == ".parquet":
            pd.read_parquet(path)
        elif path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix in (".png", ".gif", ".csv", ".toml", ".md"):
            assert path.stat().st_size > 0, path

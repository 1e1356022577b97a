"""OS failures for tests, stubbed: a full disk, a read-only folder.

No mount, no root assumed: a full disk is ``os.fsync`` (and the NetCDF library's
write) refused with ENOSPC; a read-only folder is ``chmod 0o555``, and where that
stops nothing (the tests run as root) the calls that create, change, rename or remove
entries in it, and the opens for writing there, are refused with EROFS instead.
Either can start mid-command: a :class:`Switch` turned on by the test.
"""

import builtins
import contextlib
import errno
import io
import os
import stat
from pathlib import Path

import pytest


def refused(code: int, filename=None) -> OSError:
    """The OSError the system gives for ``code``."""
    return OSError(code, os.strerror(code), *(() if filename is None else (filename,)))


class Switch:
    """A fault, off until :meth:`on` (or on from the start); counts what it refused."""

    def __init__(self, active: bool = False):
        self.active, self.hits, self.actions = active, 0, []

    def on(self) -> None:
        for action in self.actions:
            action()
        self.active = True

    def hit(self) -> bool:
        self.hits += self.active
        return self.active


def full_disk(monkeypatch, switch: Switch | None = None, *, netcdf: bool = True) -> Switch:
    """``os.fsync`` (and with ``netcdf`` the NetCDF library's writes) refused with ENOSPC
    while ``switch`` is on (default: from the start)."""
    import xarray as xr

    switch = Switch(active=True) if switch is None else switch
    real_fsync, real_netcdf = os.fsync, xr.Dataset.to_netcdf

    def fsync(fd):
        if switch.hit():
            raise refused(errno.ENOSPC)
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
    """EROFS for every write under ``folder`` while ``switch.stub`` is set."""
    def erofs(*names):
        switch.hits += 1
        return OSError(errno.EROFS, os.strerror(errno.EROFS), *map(os.fspath, names))

    def one(real, writes=lambda *a, **k: True):
        def stub(path, *args, **kwargs):
            if switch.stub and _inside(folder, path) and writes(*args, **kwargs):
                raise erofs(path)
            return real(path, *args, **kwargs)
        return stub

    def two(real):  # symlink, link, rename, replace
        def stub(src, dst, *args, **kwargs):
            if switch.stub and (_inside(folder, dst) or _inside(folder, src)):
                raise erofs(src, dst) if not isinstance(src, int) else erofs(dst)
            return real(src, dst, *args, **kwargs)
        return stub

    def mode(m="r", *a, **k):
        return any(c in m for c in "wax+")

    mp.setattr(os, "open", one(os.open, lambda flags, *a, **k: bool(flags & _WRITE_FLAGS)))
    mp.setattr(builtins, "open", one(builtins.open, mode))
    mp.setattr(io, "open", one(io.open, mode))
    for name in ("mkdir", "unlink", "rmdir", "chmod", "truncate"):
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

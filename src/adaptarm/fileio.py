"""Output files that a crash cannot corrupt and a planted link cannot redirect.

Two halves, used by every command that writes (and meant for every writer of the
package):

- **Checks before the work** (:mod:`adaptarm.outpaths`, re-exported here):
  :func:`check_output_dir` and :func:`check_output_file` refuse, naming the option, an
  output that cannot be written, before anything is computed.
- **Atomic writes.** :func:`atomic_path` and :func:`atomic_file` write through a
  temporary file made by :func:`tempfile.mkstemp` in the target's own folder (an
  exclusive create: a name planted there in advance, symlink or not, is never
  followed), move it onto the target with :func:`os.replace` (a reader sees the old
  file or the new one, never half of one; a symlink at the target is replaced, not
  followed), and remove it on any failure. :func:`claim` creates a file that must not
  exist yet, complete or not at all. A temporary name is
  ``.adaptarm-tmp-<target name>.<random><target suffix>`` (:func:`is_temp`, which also
  knows older versions' ``.<target name>.<random>.tmp<target suffix>``); a process
  killed mid-write leaves one behind, which :func:`remove_temps` clears (every command
  does, in its folder, once it holds it: :mod:`adaptarm.ownership`).

Example, for any library that writes to a path or to a file object::

    with atomic_path(out / "arm.gif") as tmp:
        animation.save(tmp)
    with atomic_file(out / "table.csv", "w") as f:
        df.to_csv(f, index=False)

A NetCDF record goes through :func:`adaptarm.netcdf_io.write_netcdf`, which is
``atomic_path`` with a Ctrl-C held until the file is complete (:func:`interrupts_held`).

**When the system refuses** (a full disk, a read-only folder, no permission): the
writers raise :class:`OSError` naming the target (never the temporary name, never no
name at all: ``os.fsync`` and a buffered ``write`` give none), the temporary file is
removed and the file there before, if any, is untouched. The NetCDF library's failed
write (``RuntimeError: NetCDF: HDF error``) is such an ``OSError`` too.
:func:`describe` says what an errno means, in words.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import re
import signal
import sys
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path

from adaptarm.outpaths import (
    check_output_dir,
    check_output_file,
    parse_toml,
    read_text_file,
    record_bytes,
)

__all__ = ["atomic_file", "atomic_path", "check_output_dir", "check_output_file", "claim",
           "describe", "is_temp", "parse_toml", "read_text_file", "record_bytes",
           "remove_temps", "save_figures", "write_bytes", "write_json",
           "write_text"]

#: The prefix of every temporary file adaptarm makes.
TEMP_PREFIX = ".adaptarm-tmp-"
_OLD_TEMP = re.compile(r"^\..+\.[a-z0-9_]{8}\.tmp(\.[^.]*)?$")  # older versions' names


def temp_file(target: Path) -> tuple[int, str]:
    """An exclusive new temporary file next to ``target``: ``(descriptor, name)``.

    A refusal (a full disk, a read-only folder) is an ``OSError`` naming ``target``
    (:func:`naming`), not the temporary name.
    """
    try:
        return tempfile.mkstemp(prefix=f"{TEMP_PREFIX}{target.name}.", suffix=target.suffix,
                                dir=target.parent)
    except OSError as exc:
        raise naming(exc, target) from exc


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(target, *, mode: int | None = None) -> Iterator[Path]:
    """A temporary path next to ``target``; moved onto it when the block succeeds.

    The temporary file exists (empty, created exclusively) when the block starts, has
    ``target``'s suffix (for writers that choose the format by it), and is removed if
    the block raises. Use it for libraries that only write to a name (NetCDF, GIF).

    Parameters
    ----------
    target : path
        The final file; its folder must exist.
    mode : int, optional
        Permission bits of the result (default: as a new file, 0o666 less the umask).

    Yields
    ------
    Path
    """
    target = Path(target)
    fd, name = temp_file(target)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask() if mode is None else mode)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise naming(exc, target) from exc
        raise


@contextlib.contextmanager
def atomic_file(target, mode: str = "wb", *, encoding: str | None = None) -> Iterator:
    """An open file object on a temporary file; moved onto ``target`` on success.

    The file is the one :func:`tempfile.mkstemp` created (never reopened by name), so
    nothing can be swapped in between; it is flushed and synced before the move.

    Parameters
    ----------
    target : path
        The final file; its folder must exist.
    mode : str
        ``"wb"`` or ``"w"`` (text, UTF-8 unless ``encoding``).
    encoding : str, optional
        Text encoding of mode ``"w"``.

    Yields
    ------
    file object
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"mode: {mode!r}; allowed: 'w' or 'wb'")
    with atomic_path(target) as tmp:
        fd = os.open(tmp, os.O_WRONLY | getattr(os, "O_NOFOLLOW", 0))
        kwargs = {} if mode == "wb" else {"encoding": encoding or "utf-8", "newline": ""}
        with os.fdopen(fd, mode, **kwargs) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())


#: What an errno means for the one writing, beyond the system's own words.
_MEANING = {errno.ENOSPC: "the disk is full", errno.EDQUOT: "the disk quota is used up",
            errno.EROFS: "the file system is read-only", errno.EACCES: "no permission",
            errno.EPERM: "no permission", errno.EPIPE: "the reader went away",
            errno.EFBIG: "over a file size limit", errno.EBADF: "it is closed"}


def describe(exc: OSError) -> str:
    """An ``OSError``'s reason in words: the system's, and what it means (one line).

    ``describe(OSError(errno.ENOSPC, "No space left on device"))`` is ``"No space left
    on device: the disk is full"``; an error without an errno gives its message.
    """
    reason = exc.strerror or (str(exc.args[0]) if exc.args else "") or type(exc).__name__
    meaning = _MEANING.get(exc.errno)
    return f"{reason}: {meaning}" if meaning and meaning not in reason else reason


def naming(exc: OSError, target) -> OSError:
    """``exc`` as an ``OSError`` that names ``target``, where it named no file or a temporary one.

    A failure on :func:`atomic_path`'s temporary file (``os.fsync``, a buffered write:
    no file name; ``mkstemp``: the temporary name) is a failure to write ``target``.
    The result has ``exc``'s errno (so its subclass: ``PermissionError``, ...).
    """
    name = exc.filename
    if name is not None and not (is_temp(os.fsdecode(name)) or Path(os.fsdecode(name)) ==
                                 Path(target).parent):
        return exc
    return OSError(exc.errno, exc.strerror or str(exc) or type(exc).__name__, str(target))


def write_bytes(target, data: bytes) -> Path:
    """Write ``data`` to ``target`` atomically; returns the path."""
    with atomic_file(target, "wb") as f:
        f.write(data)
    return Path(target)


def write_text(target, text: str) -> Path:
    """Write UTF-8 ``text`` to ``target`` atomically; returns the path."""
    return write_bytes(target, text.encode("utf-8"))


def write_json(target, obj, *, indent: int = 2) -> Path:
    """Write ``obj`` as JSON to ``target`` atomically; returns the path.

    Strict JSON: a NaN or infinite float (an undefined metric) is written as ``null``.
    """
    return write_text(target, json.dumps(_strict(obj), indent=indent, allow_nan=False)
                      + "\n")


def _strict(obj):
    """``obj`` with its non-finite floats as None, in dicts, lists and tuples."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _strict(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_strict(v) for v in obj]
    return obj


def claim(target, data: bytes) -> bool:
    """Create ``target`` with ``data`` only if it does not exist: complete or not at all.

    The content is written to a temporary file first, then hard-linked to ``target``
    (an exclusive create, atomic); where hard links are not supported, an exclusive
    open writes it in place.

    Returns
    -------
    bool
        True if this call created ``target``; False if it already existed.
    """
    target = Path(target)
    try:
        return _claim(target, data)
    except OSError as exc:
        raise naming(exc, target) from exc


def _claim(target: Path, data: bytes) -> bool:
    fd, name = temp_file(target)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(name, 0o666 & ~_umask())
        try:
            os.link(name, target)
            return True
        except FileExistsError:
            return False
        except OSError as exc:
            if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EXDEV):
                raise
        try:  # no hard links here: an exclusive open
            out = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_EXCL
                          | getattr(os, "O_NOFOLLOW", 0), 0o666)
        except FileExistsError:
            return False
        try:
            with os.fdopen(out, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
        except BaseException:  # complete or not at all: a part is not left there
            with contextlib.suppress(OSError):
                os.unlink(target)
            raise
        return True
    finally:
        with contextlib.suppress(OSError):
            os.unlink(name)


def is_temp(path) -> bool:
    """Whether a file name is one of :func:`atomic_path`'s temporary names (or older)."""
    name = Path(path).name
    return name.startswith(TEMP_PREFIX) or bool(_OLD_TEMP.match(name))


def remove_temps(folder) -> list[Path]:
    """Remove the temporary files a killed writer left in ``folder`` (not recursive).

    Only names of :func:`is_temp`'s pattern are touched; a symlink is removed itself,
    never followed. Call it only while no other process writes into ``folder``.

    Returns
    -------
    list of Path
        The files removed.
    """
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        if is_temp(entry.name) and not entry.is_dir(follow_symlinks=False):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def save_figures(figures: dict, folder, *, dpi: int = 110, formats=("png",)) -> list[Path]:
    """Write matplotlib figures atomically as ``<folder>/<name>.<format>`` and close them.

    A figure made through pyplot is closed through it (pyplot is never imported here: a
    user's backend is never chosen or switched); an object-API Figure needs no closing.

    Parameters
    ----------
    figures : dict of str to matplotlib Figure
        Figures by file stem.
    folder : path
        An existing folder.
    dpi : int
        Resolution of raster formats.
    formats : sequence of str
        File formats (``"png"``, ``"svg"``, ``"pdf"``).

    Returns
    -------
    list of Path
        The files written.
    """
    written = []
    try:
        for name, fig in figures.items():
            for fmt in formats:
                path = Path(folder) / f"{name}.{fmt}"
                with atomic_file(path, "wb") as f:
                    fig.savefig(f, format=fmt, dpi=dpi)
                written.append(path)
    finally:
        plt = sys.modules.get("matplotlib.pyplot")
        if plt is not None:
            for fig in figures.values():
                plt.close(fig)
    return written


@contextlib.contextmanager
def interrupts_held() -> Iterator[None]:
    """Hold a Ctrl-C (SIGINT) until the block has finished, then raise it.

    For a library's write that an interrupt half-way would leave holding its lock
    (xarray's NetCDF writer then deadlocks in its own clean-up). Outside the main
    thread, or where SIGINT has another handler than Python's, the block runs as is.
    """
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield
        return
    caught = []
    signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    if caught:
        raise KeyboardInterrupt

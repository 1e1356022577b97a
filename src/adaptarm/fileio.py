"""Output files that a crash cannot corrupt and a planted link cannot redirect.

Two halves, used by every command that writes (and meant for every writer of the
package):

- **Checks before the work.** :func:`check_output_dir` and :func:`check_output_file`
  refuse, naming the option, an output that cannot be written (an existing file where
  a folder is expected, a path under a file, a folder where a file is expected, a
  location the system refuses, too little free space for an estimated size), so that
  nothing is computed only to be lost at the end. They create the folder (and remove
  what they created if the check then fails).
- **Atomic writes.** :func:`atomic_path` and :func:`atomic_file` write through a
  temporary file made by :func:`tempfile.mkstemp` in the target's own folder (an
  exclusive create: a name planted there in advance, symlink or not, is never
  followed), move it onto the target with :func:`os.replace` (a reader sees the old
  file or the new one, never half of one; a symlink at the target is replaced, not
  followed), and remove it on any failure. :func:`claim` creates a file that must not
  exist yet, complete or not at all. A temporary name is
  ``.<target name>.<random>.tmp<target suffix>`` (:func:`is_temp`); a process killed
  mid-write leaves one behind, which :func:`remove_temps` clears.

Example, for any library that writes to a path or to a file object::

    with atomic_path(out / "run.nc") as tmp:
        ds.to_netcdf(tmp)
    with atomic_file(out / "table.csv", "w") as f:
        df.to_csv(f, index=False)
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import re
import shutil
import tempfile
import tomllib
from collections.abc import Iterator
from pathlib import Path

_TEMP = re.compile(r"^\..+\.[a-z0-9_]{8}\.tmp(\.[^.]*)?$")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _reason(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def _nearest_existing(path: Path) -> Path:
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def _size(n: float) -> str:
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{int(n)} B"


def _probe(folder: Path) -> None:
    """Create and remove a temporary file in ``folder`` (raises OSError if it cannot)."""
    fd, name = tempfile.mkstemp(prefix=".adaptarm-probe.", suffix=".tmp", dir=folder)
    os.close(fd)
    os.unlink(name)


def _check_space(option: str, path: Path, folder: Path, need_bytes: float,
                 what: str) -> None:
    if need_bytes <= 0:
        return
    try:
        free = shutil.disk_usage(folder).free
    except OSError:  # no statvfs there: no check
        return
    if need_bytes > free:
        raise ValueError(f"{option} {path}: {what} needs up to {_size(need_bytes)}, and "
                         f"only {_size(free)} is free there; allowed: a location with more "
                         "free space, or less to write")


def check_output_dir(path, *, option: str = "--out", need_bytes: float = 0,
                     what: str = "the output") -> Path:
    """Make sure ``path`` is (or can be made) a writable folder; create it.

    Parameters
    ----------
    path : path
        The folder to write into.
    option : str
        The option or field named in the messages (``--out``).
    need_bytes : float
        Estimated size of what will be written there; refused if the file system has
        less free space (0: no check).

    Returns
    -------
    Path
        The folder, now existing.

    Raises
    ------
    ValueError
        One line naming ``option`` and the path: a file is in the way (at the path or
        above it), the system refuses to create or write there, or there is too little
        free space. Folders this call created are removed again.
    """
    path = Path(path)
    try:
        return _check_dir(path, option, need_bytes, what)
    except OSError as exc:  # a name too long, a loop of links: the path itself is unusable
        raise ValueError(f"{option} {path}: cannot use this path ({_reason(exc)}); allowed: "
                         "a folder you can write to") from None


def _check_dir(path: Path, option: str, need_bytes: float, what: str) -> Path:
    if path.exists() and not path.is_dir():
        raise ValueError(f"{option} {path}: is a file; allowed: a folder (created if "
                         "missing), e.g. a new name")
    above = _nearest_existing(path)
    if above != path and not above.is_dir():
        raise ValueError(f"{option} {path}: {above} is a file, not a folder; allowed: a "
                         "path whose parents are folders")
    created = [] if path.is_dir() else [p for p in [path, *path.parents]
                                        if not os.path.lexists(p)]
    try:
        path.mkdir(parents=True, exist_ok=True)
        _probe(path)
        _check_space(option, path, path, need_bytes, what)
    except OSError as exc:
        _remove_dirs(created)
        raise ValueError(f"{option} {path}: cannot write there ({_reason(exc)}); allowed: "
                         "a location you can write to") from None
    except ValueError:
        _remove_dirs(created)
        raise
    return path


def _remove_dirs(created: list[Path]) -> None:
    for p in created:  # deepest first
        with contextlib.suppress(OSError):
            p.rmdir()


def check_output_file(path, *, option: str = "--out", need_bytes: float = 0,
                      suffixes: tuple[str, ...] = (), what: str = "the file") -> Path:
    """Make sure a file can be written at ``path``; create its folder.

    Parameters
    ----------
    path : path
        The file to write (an existing file is replaced when the work is done).
    option : str
        The option or field named in the messages (``--csv``).
    need_bytes : float
        Estimated size (0: no check of the free space).
    suffixes : tuple of str
        Allowed suffixes, lower case with the dot (``(".gif",)``); empty: any.
    what : str
        What needs the space, for the message.

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        One line naming ``option`` and the path: a folder at the path, a file above it,
        a wrong suffix, a location the system refuses, too little free space.
    """
    path = Path(path)
    try:
        return _check_file(path, option, need_bytes, suffixes, what)
    except OSError as exc:
        raise ValueError(f"{option} {path}: cannot use this path ({_reason(exc)}); allowed: "
                         "a file you can write") from None


def _check_file(path: Path, option: str, need_bytes: float, suffixes: tuple[str, ...],
                what: str) -> Path:
    if path.is_dir():
        example = path / ("out" + (suffixes[0] if suffixes else ".csv"))
        raise ValueError(f"{option} {path}: is a folder; allowed: a file path, e.g. "
                         f"{example}")
    if suffixes and path.suffix.lower() not in suffixes:
        raise ValueError(f"{option} {path}: suffix {path.suffix or '(none)'!r}; allowed: "
                         f"{', '.join(suffixes)}")
    if os.path.lexists(path) and not (path.is_file() or path.is_symlink()):
        raise ValueError(f"{option} {path}: exists and is not a regular file; allowed: a "
                         "file path")
    above = _nearest_existing(path.parent)
    if not above.is_dir():
        raise ValueError(f"{option} {path}: {above} is a file, not a folder; allowed: a "
                         "path whose parents are folders")
    try:
        check_output_dir(path.parent, option=option, need_bytes=need_bytes, what=what)
    except ValueError as exc:  # name the file, not its folder
        raise ValueError(str(exc).replace(f"{option} {path.parent}:", f"{option} {path}:",
                                          1)) from None
    return path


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
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".tmp{target.suffix}",
                                dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask() if mode is None else mode)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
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


def write_bytes(target, data: bytes) -> Path:
    """Write ``data`` to ``target`` atomically; returns the path."""
    with atomic_file(target, "wb") as f:
        f.write(data)
    return Path(target)


def write_text(target, text: str) -> Path:
    """Write UTF-8 ``text`` to ``target`` atomically; returns the path."""
    return write_bytes(target, text.encode("utf-8"))


def write_json(target, obj, *, indent: int = 2) -> Path:
    """Write ``obj`` as JSON to ``target`` atomically; returns the path."""
    return write_text(target, json.dumps(obj, indent=indent) + "\n")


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
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".tmp{target.suffix}",
                                dir=target.parent)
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
        with os.fdopen(out, "wb") as f:
            f.write(data)
        return True
    finally:
        with contextlib.suppress(OSError):
            os.unlink(name)


def is_temp(path) -> bool:
    """Whether a file name is one of :func:`atomic_path`'s temporary names."""
    return bool(_TEMP.match(Path(path).name))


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
    import matplotlib.pyplot as plt

    written = []
    try:
        for name, fig in figures.items():
            for fmt in formats:
                path = Path(folder) / f"{name}.{fmt}"
                with atomic_file(path, "wb") as f:
                    fig.savefig(f, format=fmt, dpi=dpi)
                written.append(path)
    finally:
        for fig in figures.values():
            plt.close(fig)
    return written


def read_text_file(path, what: str) -> str:
    """A user's text file as a string; refused (one line naming ``what``) if unreadable.

    Raises
    ------
    ValueError
        The path is no file, cannot be read, or is not UTF-8 text.
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError([f"{what} {path}: is a folder; allowed: a TOML file"])
    if not path.is_file():
        why = "exists but is not a regular file" if os.path.lexists(path) else "no such path"
        raise ValueError([f"{what} {path}: is not a file ({why})"])
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ValueError([f"{what} {path}: cannot read it ({exc.strerror or exc})"]) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError([f"{what} {path}: not UTF-8 text (byte 0x{data[exc.start]:02x} at "
                          f"offset {exc.start}); allowed: a UTF-8 TOML file"]) from None


def parse_toml(text: str, what: str) -> dict:
    """TOML text as a dict; a syntax error is one line naming ``what``."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError([f"{what}: not valid TOML: {exc}"]) from None


def record_bytes(cfg) -> float:
    """Upper bound of the size of a run's files (``run.nc``, metrics, plots) [bytes].

    The full record holds at most ``duration / shortest period + 2`` samples of
    ``1 + 6 n + r + 13 (+ r^2 with the covariance)`` float64 values; plus 2 MiB for
    the metrics, the NetCDF header and the plots.
    """
    from adaptarm.results import SCALAR_VARS

    n, r = len(cfg.controller.kp), len(cfg.estimator.p0)
    samples = cfg.simulation.duration / cfg.sampling.shortest() + 2
    floats = 1 + 6 * n + r + len(SCALAR_VARS) + (r * r if cfg.simulation.record_covariance
                                                 else 0)
    return 8.0 * samples * floats + 2 * 2**20

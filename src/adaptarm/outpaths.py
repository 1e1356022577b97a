"""Checks of output paths before the work, and reading the user's input files.

:func:`check_output_dir` and :func:`check_output_file` refuse, naming the option, an
output that cannot be written (an existing file where a folder is expected, a path under
a file, a folder where a file is expected, a location the system refuses, too little
free space for an estimated size), so that nothing is computed only to be lost at the
end. They create the folder (and remove what they created if the check then fails).
:func:`read_text_file` and :func:`parse_toml` read a user's file with one line per
problem. All of it is re-exported by :mod:`adaptarm.fileio`.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
import tomllib
from pathlib import Path

import numpy as np


def _reason(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def _nearest_existing(path: Path) -> Path:
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def _check_need(need_bytes) -> None:
    if not (isinstance(need_bytes, int | float) and need_bytes >= 0):  # NaN fails too
        raise ValueError(f"need_bytes: {need_bytes!r}; allowed: a number of bytes >= 0")


def _check_text(path: Path, option: str) -> None:
    r"""Refuse a path that is not text (a byte the system's encoding could not decode).

    Such a name reaches Python as a lone surrogate (``\udc80``); the NetCDF library
    and others that take the path as UTF-8 fail on it at the end of the work.
    """
    try:
        str(path).encode("utf-8")
    except UnicodeEncodeError:
        shown = str(path).encode("utf-8", "backslashreplace").decode("utf-8")
        raise ValueError(f"{option} {shown}: the path has bytes that are not UTF-8 text; "
                         "allowed: a path of UTF-8 characters") from None


def _size(n: float) -> str:
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{int(n)} B"


def _probe(folder: Path) -> None:
    """Create and remove a temporary file in ``folder`` (raises OSError if it cannot).

    The name is one of :func:`adaptarm.fileio.is_temp`'s, so a sweep cleaning the
    folder at that moment may remove it first: that is no failure.
    """
    fd, name = tempfile.mkstemp(prefix=".adaptarm-tmp-probe.", dir=folder)
    os.close(fd)
    with contextlib.suppress(FileNotFoundError):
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
    _check_need(need_bytes)
    _check_text(path, option)
    try:
        return _check_dir(path, option, need_bytes, what)
    except OSError as exc:  # a name too long, a loop of links: the path itself is unusable
        raise ValueError(f"{option} {path}: cannot use this path ({_reason(exc)}); allowed: "
                         "a folder you can write to") from None


#: Where the system names an open file by its descriptor (Linux).
FD_NAMES = Path("/proc/self/fd")


def netcdf_refusal(path) -> str | None:
    """Why the NetCDF library cannot be given ``path`` here, or None.

    It reads a backslash as a folder separator; :func:`adaptarm.netcdf_io.netcdf_name`
    names such a file by its descriptor, which needs :data:`FD_NAMES`.
    """
    if "\\" in os.fspath(path) and not FD_NAMES.is_dir():
        return ("the NetCDF library reads a backslash in a path as a folder separator; "
                "allowed: a path without one")
    return None


def _check_dir(path: Path, option: str, need_bytes: float, what: str) -> Path:
    refused = netcdf_refusal(path)
    if refused:
        raise ValueError(f"{option} {path}: {refused}")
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
    _check_need(need_bytes)
    _check_text(path, option)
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


#: What a run's files hold besides its record: the metrics, the NetCDF header, the plots.
FILES_MARGIN = 2 * 2**20


def record_shape(cfg, n: int, r: int) -> tuple[int, int]:
    """The full record's samples and float64 values a sample, for n joints, r unknowns.

    The samples: the most the run can take (its duration at its shortest period),
    plus two. A sample: t, six joint arrays (q, qd, their references, qdd_ref, tau),
    the estimate, the scalars of :data:`adaptarm.structures.SCALAR_VARS`, and the
    covariance's r^2 with ``simulation.record_covariance``.
    """
    from adaptarm.structures import SCALAR_VARS

    samples = int(np.ceil(cfg.simulation.duration / cfg.sampling.shortest())) + 2
    floats = 1 + 6 * n + r + len(SCALAR_VARS) + (r * r if cfg.simulation.record_covariance
                                                 else 0)
    return samples, floats


def record_size(cfg) -> float:
    """Upper bound of the size of a run's full record, in memory or in ``run.nc`` [bytes].

    :func:`record_shape`'s samples of its float64 values.
    """
    from adaptarm.build import build_robot

    rob = build_robot(cfg.robot)
    samples, floats = record_shape(cfg, rob.n_joints, len(rob.unknown))
    return 8.0 * samples * floats


def record_bytes(cfg) -> float:
    """Upper bound of the size of a run's files (``run.nc``, metrics, plots) [bytes].

    :func:`record_size` plus :data:`FILES_MARGIN`.
    """
    return record_size(cfg) + FILES_MARGIN


def check_record(cfg) -> None:
    """Refuse a full-record run over ``simulation.max_record_bytes``, before any work.

    Raises
    ------
    ValueError
        One line naming ``simulation.duration``, the record's size and the limit.
    """
    size = record_size(cfg)
    limit = cfg.simulation.max_record_bytes
    if size <= limit:
        return
    samples = cfg.simulation.duration / cfg.sampling.shortest()
    raise ValueError(
        f"simulation.duration: {cfg.simulation.duration:g} s at periods down to "
        f"{cfg.sampling.shortest():g} s (sampling.t0, sampling.t_min) is a full record of "
        f"up to {samples:.3g} samples, "
        f"{_size(size)} in memory (and in run.nc), more than simulation.max_record_bytes "
        f"= {limit:g}; allowed: a shorter run or a longer period, a lean run from Python "
        "(simulate(config, lean=True): the metrics only), or raise "
        "simulation.max_record_bytes to ask for it")

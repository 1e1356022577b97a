"""One writer an output folder, and nothing in it that a writer did not make.

Every command that writes a folder (``run``, ``sweep``, ``tune``, ``compare``,
``reproduce``) holds it through :func:`owned` for its whole life:

- **One writer.** ``DIR/.adaptarm.lock`` is locked with ``flock``, which the system
  drops when its process ends, however it ends (``kill -9`` included), and records the
  holder: pid, host, command, start. A second writer is refused in one line naming the
  folder and the holder. The file of a holder that died stays, unlocked: the next
  writer takes the folder over and says whose it was. Where ``flock`` is missing or
  refused (Windows, some network file systems) the file is created exclusively and a
  holder is dead when its pid no longer runs on this host. A clean exit removes it.
- **One policy for what is there.** A folder is taken when it is new or empty, or holds
  this command's mark (``run.nc``, ``sweep.json``, ``tune.json``, ...: it is this
  command's, to resume or replace); one holding another command's results, or anything
  else, is refused, naming them. The command then checks that a marked folder is
  the same work (a sweep's or a tune's hash).
- **No planted links.** A symbolic link in the folder or one of the command's
  subfolders is refused, never followed (``--out`` itself may be one: it is the
  user's own path).
- **No debris.** Temporary files killed writers left (:func:`adaptarm.fileio.is_temp`)
  and locks of older versions (Optuna's ``study.journal.lock``, which made a resume
  wait for ever, and ``.adaptarm-sweep.lock``) are removed once the folder is ours.

Notes (a folder taken over, a stale Optuna lock removed) go to the ``adaptarm.folders``
logger; the command line prints them as warnings.
"""

from __future__ import annotations

import contextlib
import datetime
import fnmatch
import json
import logging
import os
import socket
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: exclusive creation and pids
    fcntl = None

#: The lock file every command holds in its output folder.
LOCK = ".adaptarm.lock"
#: The lock of older versions' sweeps (flock too, on this name).
OLD_SWEEP_LOCK = ".adaptarm-sweep.lock"

log = logging.getLogger("adaptarm.folders")


@dataclass(frozen=True)
class Kind:
    """What one command's output folder holds.

    Attributes
    ----------
    whose : str
        The command's results in messages (``a sweep's``).
    marks : tuple of str
        Entries that make a folder this command's (any of them).
    subfolders : tuple of str
        Folders inside it that it writes into (checked for links and debris too).
    debris : tuple of str
        Shell patterns of files older versions left, removed with a note.
    again : str
        What rerunning into its folder does, for messages.
    """

    whose: str
    marks: tuple[str, ...]
    subfolders: tuple[str, ...] = ()
    debris: tuple[str, ...] = ()
    again: str = "to resume"


#: The commands' folders, the most telling marks first (a sweep's has runs/ too).
KINDS = {
    "run": Kind("a run's", ("run.nc", "metrics.json"), again="to replace its files"),
    "sweep": Kind("a sweep's", ("sweep.json",), ("parts", "runs")),
    "tune": Kind("a tune's", ("tune.json",), debris=("study.journal.lock*",)),
    "compare": Kind("a comparison's", ("compare.json",), ("families",)),
    "excite": Kind("an excitation's", ("excitation.toml", "excitation.json"),
                   again="to replace its files"),
    "reproduce": Kind("a reproduction's", ("report.html", "metrics.csv", "runs"), ("runs",),
                      again="to replace its files"),
}


class FolderError(ValueError):
    """An output folder that cannot be taken (one line in ``args[0]``)."""


@contextlib.contextmanager
def owned(out, command: str, *, option: str = "--out", need_bytes: float = 0,
          what: str = "the output") -> Iterator[Path]:
    """Hold the output folder ``out`` for ``command`` for the block (see the module).

    Parameters
    ----------
    out : path
        The folder (created, with :func:`adaptarm.outpaths.check_output_dir`'s checks).
    command : str
        A key of :data:`KINDS`.
    option : str
        The option named in messages.
    need_bytes, what
        As for :func:`~adaptarm.outpaths.check_output_dir`.

    Yields
    ------
    Path
        The folder, this process's until the block ends.

    Raises
    ------
    FolderError
        One line naming ``option`` and the folder: another writer holds it (its pid),
        it holds a link, another command's results or other files, or cannot be used.
    """
    from adaptarm.outpaths import check_output_dir

    kind = KINDS[command]
    try:
        out = check_output_dir(out, option=option, need_bytes=need_bytes, what=what)
    except ValueError as exc:
        raise FolderError([str(exc)]) from None
    where = f"{option} {out}"
    held = lock_folder(out, command, option=option)
    try:
        _clear(out, where, _survey(out, where, kind))
        yield out
    finally:
        held.release()


def lock_folder(out, command: str, *, option: str = "--out") -> Held:
    """The lock of the existing folder ``out`` alone, without :func:`owned`'s checks.

    Raises a :class:`FolderError` naming the holder when another process holds it.
    """
    return _take(Path(out), f"{option} {out}", command)


class Held:
    """A taken lock: its descriptor, released by unlinking the file, then closing."""

    def __init__(self, fd: int, path: Path):
        self.fd, self.path = fd, path

    def release(self) -> None:
        """Remove the lock file (still ours), then close it: the lock is given back."""
        with contextlib.suppress(OSError):
            if _same(self.fd, self.path):
                os.unlink(self.path)
        os.close(self.fd)


def _same(fd: int, path: Path) -> bool:
    """Whether ``path`` is still the file open as ``fd`` (not removed or replaced)."""
    try:
        a, b = os.fstat(fd), os.lstat(path)
    except OSError:
        return False
    return (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)


def _open_lock(path: Path, where: str, flags: int) -> int:
    try:
        return os.open(path, flags | os.O_RDWR | getattr(os, "O_NOFOLLOW", 0)
                       | getattr(os, "O_CLOEXEC", 0), 0o644)
    except FileExistsError:
        raise
    except OSError as exc:  # a planted link (never followed), no rights
        if path.is_symlink():
            raise FolderError([_link_line(where, path.parent, [path.name])]) from None
        raise FolderError([f"{where}: cannot open its lock {path.name} "
                           f"({exc.strerror or exc}); allowed: a folder you can write "
                           "to"]) from None


def _take(out: Path, where: str, command: str) -> Held:
    """Lock ``out/LOCK`` (flock), or refuse naming the holder; say when taking it over."""
    path = out / LOCK
    if fcntl is None:
        return _take_exclusive(path, where, command)
    for _ in range(50):  # a holder removing its file as we open it: open again
        fd = _open_lock(path, where, os.O_CREAT)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder, same = _read_info(fd, wait=True), _same(fd, path)
            os.close(fd)
            if same:
                raise FolderError([_busy_line(where, holder)]) from None
            continue
        except OSError:  # no flock on this file system: exclusive creation
            empty = os.fstat(fd).st_size == 0
            os.close(fd)
            if empty:  # the file this open made (or a starter's, killed)
                with contextlib.suppress(OSError):
                    os.unlink(path)
            return _take_exclusive(path, where, command)
        if not _same(fd, path):
            os.close(fd)
            continue
        _took_over(where, _read_info(fd))
        _write_info(fd, command)
        return Held(fd, path)
    raise FolderError([f"{where}: its lock {LOCK} keeps being replaced; allowed: a folder "
                       "no other program changes"])


def _take_exclusive(path: Path, where: str, command: str) -> Held:
    """Create ``path`` exclusively; a holder whose pid is gone from this host is dead."""
    for _ in range(50):
        try:
            fd = _open_lock(path, where, os.O_CREAT | os.O_EXCL)
        except FileExistsError:
            holder = _read_path(path)
            if not _dead(holder, path):
                raise FolderError([_busy_line(where, holder)]) from None
            with contextlib.suppress(OSError):
                os.unlink(path)
            _took_over(where, holder)
            continue
        _write_info(fd, command)
        return Held(fd, path)
    raise FolderError([f"{where}: its lock {LOCK} keeps being replaced; allowed: a folder "
                       "no other program changes"])


def _dead(holder: dict | None, path: Path) -> bool:
    if holder is None:  # a holder killed before it wrote itself down, or one starting
        try:
            return time.time() - os.lstat(path).st_mtime > 5
        except OSError:
            return True
    if holder.get("host") != socket.gethostname():
        return False  # its pid says nothing here
    try:
        os.kill(int(holder["pid"]), 0)
    except ProcessLookupError:
        return True
    except (OSError, ValueError, KeyError, TypeError):
        return False
    return False


def _info(command: str) -> bytes:
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    return json.dumps({"pid": os.getpid(), "host": socket.gethostname(),
                       "command": f"adaptarm {command}", "since": now}).encode() + b"\n"


def _write_info(fd: int, command: str) -> None:
    os.ftruncate(fd, 0)
    os.lseek(fd, 0, os.SEEK_SET)
    os.write(fd, _info(command))


def _parse(data: bytes) -> dict | None:
    try:
        info = json.loads(data.decode("utf-8"))
    except ValueError:
        return None
    return info if isinstance(info, dict) and "pid" in info else None


def _read_info(fd: int, *, wait: bool = False) -> dict | None:
    """The holder recorded in an open lock (waiting up to 0.5 s for one starting)."""
    for _ in range(50 if wait else 1):
        os.lseek(fd, 0, os.SEEK_SET)
        info = _parse(os.read(fd, 4096))
        if info is not None or not wait:
            return info
        time.sleep(0.01)
    return None


def _read_path(path: Path) -> dict | None:
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except OSError:
        return None
    try:
        return _read_info(fd, wait=True)
    finally:
        os.close(fd)


def describe(holder: dict | None) -> str:
    """``adaptarm tune, pid 123 on host h, since ...`` (an unknown holder said so)."""
    if holder is None:
        return "a process starting, not yet written down"
    return (f"{holder.get('command', 'adaptarm')}, pid {holder.get('pid')} on host "
            f"{holder.get('host')}, since {holder.get('since')}")


def _busy_line(where: str, holder: dict | None) -> str:
    return (f"{where}: another adaptarm command is writing into this folder "
            f"({describe(holder)}); allowed: wait for it to end, or another folder")


def _took_over(where: str, holder: dict | None) -> None:
    if holder is not None:
        log.warning(f"{where}: taken over from {describe(holder)}, which is no longer "
                    "running (killed?)")


def _link_line(where: str, out: Path, names: list[str]) -> str:
    shown = ", ".join(f"{n} -> {os.readlink(out / n)}" if os.path.islink(out / n) else n
                      for n in names[:3]) + (", ..." if len(names) > 3 else "")
    return (f"{where}: {shown}: a symbolic link in an output folder (never followed); "
            "allowed: remove it, or another folder")


def _survey(out: Path, where: str, kind: Kind) -> list[str]:
    """The folder's debris (relative names); refused for links and others' files."""
    from adaptarm.fileio import is_temp

    links, foreign, debris, marked, old_lock = [], [], [], False, False
    for entry in sorted(os.scandir(out), key=lambda e: e.name):
        name = entry.name
        if name in (LOCK, OLD_SWEEP_LOCK) and not entry.is_symlink():
            old_lock = old_lock or name == OLD_SWEEP_LOCK
            continue
        if is_temp(name) or any(fnmatch.fnmatchcase(name, p) for p in kind.debris):
            debris.append(name)
        elif entry.is_symlink():
            links.append(name)
        elif name in kind.marks:
            marked = True
        elif not (name in kind.subfolders and entry.is_dir() and not any(os.scandir(entry))):
            foreign.append(name)
    for sub in kind.subfolders:
        if (out / sub).is_dir() and not (out / sub).is_symlink():
            for entry in sorted(os.scandir(out / sub), key=lambda e: e.name):
                if is_temp(entry.name):
                    debris.append(f"{sub}/{entry.name}")
                elif entry.is_symlink():
                    links.append(f"{sub}/{entry.name}")
    if links:
        raise FolderError([_link_line(where, out, links)])
    theirs = [n for n in foreign if n not in kind.subfolders]  # another command's marks
    if (foreign and not marked) or any(n in k.marks for k in KINDS.values() for n in theirs):
        raise FolderError([_foreign_line(where, kind, foreign)])
    if old_lock:
        _old_sweep_lock(out, where)
    return debris


def _foreign_line(where: str, kind: Kind, foreign: list[str]) -> str:
    allowed = f"allowed: a new or empty folder, or {kind.whose} folder ({kind.again})"
    for other in KINDS.values():
        hit = [n for n in foreign if n in other.marks and n not in kind.subfolders]
        if other is not kind and hit:
            return f"{where}: holds {other.whose} results ({', '.join(hit)}); {allowed}"
    shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
    return f"{where}: holds files that are not {kind.whose} ({shown}); {allowed}"


def _old_sweep_lock(out: Path, where: str) -> None:
    """An older version's sweep lock: refused while held, removed when not."""
    path = out / OLD_SWEEP_LOCK
    if fcntl is None or path.is_symlink():
        return
    fd = _open_lock(path, where, 0)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        raise FolderError([f"{where}: a sweep of an older adaptarm is writing into this "
                           f"folder (it holds {OLD_SWEEP_LOCK}); allowed: wait for it to "
                           "end, or another folder"]) from None
    except OSError:
        pass
    finally:
        os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(path)


def _clear(out: Path, where: str, debris: list[str]) -> None:
    """Remove the debris (links themselves, never their targets), noting old locks."""
    from adaptarm.fileio import is_temp

    for name in debris:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(out / name)
        if not is_temp(Path(name).name) and name.startswith("study.journal.lock"):
            log.warning(f"{where}: removed {name}, the journal lock a killed tune of an "
                        "older adaptarm left (it made the resume wait for ever)")

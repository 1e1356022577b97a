"""Standard output and error that a command cannot crash on: closed, full or broken.

While a command runs (:func:`guarded`, entered by the command group's ``main``),
``sys.stdout`` and ``sys.stderr`` are :class:`Guarded` streams: a write the system
refuses (``>&-``, ``2>&-``, ``/dev/full``, a reader that went away) is dropped and
remembered, never raised, so the work and its files are done whatever the terminal.
At the end (:func:`settle`):

- standard output refused a write: one line on standard error naming it (``/dev/full``,
  a pipe, closed) and why, saying the files are written and the report is not; exit
  status :data:`EXIT_STREAM` (2) where the command's own was 0 (a non-zero one is kept);
- standard error refused a write: nothing can be said; the exit status is the command's.

A standard stream closed when the process started is opened on ``/dev/null`` first,
so no file the command opens later takes its number (a library writing to "standard
error" would write into that file).
"""

from __future__ import annotations

import contextlib
import errno
import os
import sys
from collections.abc import Iterator

#: Exit status of a command whose standard output refused its report (its work done).
EXIT_STREAM = 2


class Guarded:
    """A standard stream whose refused writes are dropped and remembered, never raised.

    Parameters
    ----------
    name : str
        ``"stdout"`` or ``"stderr"``.
    stream : file object or None
        The stream written to (None: closed when the process started).
    """

    def __init__(self, name: str, stream):
        self.name, self.stream = name, stream
        self.failure: OSError | None = None

    def _refused(self, exc: BaseException) -> None:
        if self.failure is None:
            self.failure = exc if isinstance(exc, OSError) else OSError(
                errno.EBADF, "Bad file descriptor")

    def write(self, text) -> int:
        """Write ``text``; after a refusal, drop it (the report would have holes)."""
        if isinstance(text, bytes | bytearray):  # a text stream, as the one it stands for
            raise TypeError("write() argument must be str, not bytes")
        if not text or self.failure is not None:
            return len(text)
        if self.stream is None:
            self._refused(OSError(errno.EBADF, "Bad file descriptor"))
            return len(text)
        try:
            self.stream.write(text)
        except (OSError, ValueError) as exc:  # ValueError: a file object closed
            self._refused(exc)
        return len(text)

    def writelines(self, lines) -> None:
        """Write each line."""
        for line in lines:
            self.write(line)

    def flush(self) -> None:
        """Flush the stream (a refusal is remembered)."""
        if self.stream is not None and self.failure is None:
            try:
                self.stream.flush()
            except (OSError, ValueError) as exc:
                self._refused(exc)

    def isatty(self) -> bool:
        """Whether the stream is a terminal (False when closed)."""
        try:
            return self.stream is not None and bool(self.stream.isatty())
        except (OSError, ValueError):
            return False

    def fileno(self) -> int:
        """The stream's file descriptor."""
        if self.stream is None:
            raise OSError(errno.EBADF, f"standard {self.name[3:]} is closed")
        return self.stream.fileno()

    @property
    def encoding(self) -> str:
        """The stream's encoding (UTF-8 when closed)."""
        return getattr(self.stream, "encoding", None) or "utf-8"

    @property
    def errors(self) -> str:
        """The stream's error handler."""
        return getattr(self.stream, "errors", None) or "strict"

    def __getattr__(self, name):
        if name == "stream":  # not yet set: never recurse
            raise AttributeError(name)
        return getattr(self.stream, name)


def _open_closed_descriptors() -> None:
    """Put ``/dev/null`` on standard descriptors 0-2 that are closed."""
    for fd in (0, 1, 2):
        try:
            os.fstat(fd)
        except OSError:
            with contextlib.suppress(OSError):
                new = os.open(os.devnull, os.O_RDWR)
                if new != fd:
                    os.dup2(new, fd)
                    os.close(new)


@contextlib.contextmanager
def guarded() -> Iterator[tuple[Guarded, Guarded]]:
    """``sys.stdout`` and ``sys.stderr`` as :class:`Guarded` streams for the block."""
    _open_closed_descriptors()
    saved = sys.stdout, sys.stderr
    pair = Guarded("stdout", saved[0]), Guarded("stderr", saved[1])
    sys.stdout, sys.stderr = pair
    try:
        yield pair
    finally:
        sys.stdout, sys.stderr = saved


def _what(stream: Guarded) -> str | None:
    """What a refused stream is, as the system says (``/dev/full``, a pipe); None: closed."""
    if stream.stream is None or (stream.failure is not None
                                 and stream.failure.errno == errno.EBADF):
        return None
    try:
        target = os.readlink(f"/proc/self/fd/{stream.stream.fileno()}")
    except (OSError, ValueError, AttributeError):
        return ""
    kind = target.split(":", 1)[0]
    return {"pipe": "a pipe", "socket": "a socket"}.get(kind, target)


def settle(pair: tuple[Guarded, Guarded], code: int) -> int:
    """Report a refused standard output (one line on standard error); the exit status.

    Parameters
    ----------
    pair : (Guarded, Guarded)
        The command's streams (from :func:`guarded`).
    code : int
        The command's exit status.

    Returns
    -------
    int
        ``code``, or :data:`EXIT_STREAM` where standard output refused a write and
        ``code`` is 0.
    """
    from adaptarm.cli.output import say
    from adaptarm.fileio import describe

    out, _ = pair
    if out.failure is not None:  # said through the output boundary, on pair's stderr
        what = _what(out)
        why = " is closed" if what is None else \
            f"{f' ({what})' if what else ''}: cannot write ({describe(out.failure)})"
        say(("error: ", "bold red"), f"standard output{why}; the command's report was not "
            "printed (its files, if any, are written)", stderr=True)
        code = code or EXIT_STREAM
    for stream in pair:  # a flush at exit would fail again, loudly: let it reach nothing
        if stream.failure is not None and stream.stream is not None and \
                stream.stream in (sys.__stdout__, sys.__stderr__):
            _quieten(stream.stream)
    return code


def _quieten(stream) -> None:
    """Point a refused standard stream's descriptor at ``/dev/null`` (its buffer too)."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, stream.fileno())
        os.close(devnull)
        stream.flush()

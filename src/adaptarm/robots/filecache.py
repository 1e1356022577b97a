"""Caches of what is read from a file, keyed by the file as it is now, not by its name.

A robot description read once is kept (a sweep over other settings builds the arm
once), but an edit of the file between two runs of one process must be seen: a cache
keyed by the path alone ran the old arm after a URDF's masses were edited (the same
ISE to every digit, where a fresh process gave another). :func:`file_stamp` is what
changes with the file's content, :func:`by_file` a ``functools.lru_cache`` whose key
holds it.
"""

from __future__ import annotations

import functools
import os


def file_stamp(path: str | None) -> tuple:
    """``(path, ctime_ns, mtime_ns, size, inode)`` of a file; ``(path,)`` if it cannot be read.

    The change time moves with every write to the file and cannot be set back (``touch``
    and ``cp -p`` set the modification time only), so an edit changes the stamp.
    """
    if path is None:
        return (None,)
    try:
        st = os.stat(path)
    except OSError:
        return (path,)
    return (path, st.st_ctime_ns, st.st_mtime_ns, st.st_size, st.st_ino)


def by_file(maxsize: int):
    """``lru_cache(maxsize)`` of ``fn(path, *args)``, keyed by :func:`file_stamp` of ``path``.

    The function is called with the same arguments; its ``cache_clear`` is kept.
    """
    def decorate(fn):
        @functools.lru_cache(maxsize=maxsize)
        def cached(stamp, *args):
            return fn(stamp[0], *args)

        @functools.wraps(fn)
        def call(path, *args):
            return cached(file_stamp(path), *args)

        call.cache_clear = cached.cache_clear
        return call

    return decorate

"""Atomic writes for the tune outputs (a reader sees the whole file or none).

A private helper until the project's shared writer lands; the lead unifies them.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_atomic(path, write) -> Path:
    """Write ``path`` through ``write(tmp_path)`` on a temporary file, then rename.

    Parameters
    ----------
    path : path
        Target file; its folder must exist.
    write : callable
        ``write(tmp)`` writes the content to the temporary path ``tmp`` (a
        :class:`~pathlib.Path` in the same folder, with the target's suffix).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".tmp-{path.stem}-",
                               suffix=path.suffix)
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))

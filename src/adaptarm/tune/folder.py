"""A tune's or a comparison's folder on disk: its record and its study's journal.

``DIR/tune.json`` (``compare.json``) holds the study's hash, written atomically when
the folder is new or empty (:func:`adaptarm.tune.study.check_out_dir`); a record in
the wrong shape (not JSON, not an object, no hash) is refused, naming the file.
``DIR/study.journal`` is Optuna's journal, appended a line a scored trial: a line cut
by a kill is dropped before it is read, Optuna's own lock is none (the folder is held:
:mod:`adaptarm.ownership`), and an append the system refuses (a full disk, a read-only
folder) names the journal.
"""

from __future__ import annotations

import json
from pathlib import Path


def read_record(path: Path, kind: str, out: Path) -> dict:
    """A folder's record (``tune.json``, ``compare.json``): a JSON object with a hash.

    Raises
    ------
    ValueError
        One line naming ``--out`` and the file: unreadable, not UTF-8 JSON, or not an
        object holding a ``hash`` string (not this program's record).
    """
    why = None
    try:
        record = json.loads(path.read_bytes().decode("utf-8"))
    except OSError as exc:
        why = f"cannot be read ({exc.strerror or exc})"
    except ValueError as exc:  # JSON's and UTF-8's errors
        why = f"is not JSON ({str(exc)[:80]})"
    else:
        if not isinstance(record, dict):
            why = f"holds a JSON {type(record).__name__}, not an object"
        elif not isinstance(record.get("hash"), str):
            why = "holds no hash"
    if why is not None:
        raise ValueError([f"--out {out}: {path} {why}; it is not a {kind}'s record of "
                          "this program (written atomically, it is never half written): "
                          "use another folder, or delete this one"])
    return record


def drop_partial_line(path: Path) -> None:
    """Drop a partial last line (a write cut by kill -9) so later appends stay readable."""
    if not path.is_file() or path.stat().st_size == 0:
        return
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        with open(path, "r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)


class FolderHeldLock:
    """Optuna's journal lock, a no-op: the folder's lock makes this process its one writer.

    :func:`adaptarm.ownership.owned` holds the tune's folder (an ``flock`` the system
    drops when the process dies), so no other process appends to its journal. Optuna's
    own file locks (``study.journal.lock``) outlive a ``kill -9`` and made the resume
    wait for ever.
    """

    def acquire(self) -> bool:
        """Nothing to take; True."""
        return True

    def release(self) -> None:
        """Nothing to give back."""


def journal_backend(path: Path):
    """Optuna's journal file at ``path``, for a process holding its folder.

    A partial last line is dropped, Optuna takes no lock of its own
    (:class:`FolderHeldLock`), and refused appends are named.

    (``os.fsync`` on a full disk names no file.)
    """
    drop_partial_line(path)
    from optuna.storages.journal import JournalFileBackend

    from adaptarm.fileio import naming

    class Journal(JournalFileBackend):
        def append_logs(self, logs) -> None:
            try:
                super().append_logs(logs)
            except OSError as exc:
                raise naming(exc, path) from exc

    return Journal(str(path), lock_obj=FolderHeldLock())

"""A tune's or a comparison's folder on disk: its record and its study's journal.

``DIR/tune.json`` (``compare.json``) holds the study's hash, written atomically when
the folder is new or empty (:func:`adaptarm.tune.study.check_out_dir`); a record in
the wrong shape (not JSON, not an object, no hash) is refused, naming the file.
``DIR/study.journal`` is Optuna's journal, appended a line a scored trial: a line cut
by a kill is dropped before it is read, and an append the system refuses (a full
disk, a read-only folder) names the journal.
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


def _repair_journal(path: Path) -> None:
    """Drop a partial last line (a write cut by kill -9) so later appends stay readable."""
    if not path.is_file() or path.stat().st_size == 0:
        return
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        with open(path, "r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)


def journal_backend(path: Path):
    """Optuna's journal file at ``path``: a partial last line dropped, refused appends named.

    (``os.fsync`` on a full disk names no file.)
    """
    _repair_journal(path)
    from optuna.storages.journal import JournalFileBackend

    from adaptarm.fileio import naming

    class Journal(JournalFileBackend):
        def append_logs(self, logs) -> None:
            try:
                super().append_logs(logs)
            except OSError as exc:
                raise naming(exc, path) from exc

    return Journal(str(path))

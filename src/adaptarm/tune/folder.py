"""A tune's folder on disk: its study's journal.

``DIR/study.journal`` is Optuna's journal, appended a line a scored trial: a line cut
by a kill is dropped before it is read, and an append the system refuses (a full
disk, a read-only folder) names the journal.
"""

from __future__ import annotations

from pathlib import Path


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

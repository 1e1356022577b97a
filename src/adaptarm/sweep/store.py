"""A sweep's folder on disk: claimed once, written atomically, resumable after any kill.

Layout of ``DIR``::

    sweep.json                  the sweep file's text and hash (claims the folder)
    .adaptarm.lock              held by the one process writing here (adaptarm.ownership)
    parts/chunk-NNNNN.parquet   finished chunks (the sweep's hash in their metadata)
    parts/failed-NNNNN.parquet  chunks that failed (rows with the reason; retried on
                                the next run)
    metrics.parquet             the union of the parts, sorted by run id
    runs/run-ID.nc              full records of ``--keep`` runs

Every file is written through :mod:`adaptarm.fileio` (temporary file, ``os.replace``);
``sweep.json`` is created exclusively, complete or not at all. The folder is held by
:func:`adaptarm.ownership.owned` while a sweep writes: one writer, no planted links,
and the temporary files a killed writer left removed before anything else.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
from pathlib import Path

from adaptarm.fileio import atomic_file, claim

#: Parquet metadata key holding the sweep's hash in every part.
HASH_KEY = b"adaptarm.sweep_hash"
_PART = re.compile(r"^(chunk|failed)-(\d+)\.parquet$")


class SweepFolderError(ValueError):
    """A folder that cannot take this sweep (lines in ``args[0]``)."""


def read_meta(out: Path) -> dict | None:
    """``DIR/sweep.json`` as a dict, None if absent; a clear error if unreadable."""
    path = out / "sweep.json"
    if not os.path.lexists(path):
        return None
    try:
        meta = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, ValueError) as exc:
        raise SweepFolderError([f"--out {out}: {path} is empty or corrupt ({exc}); it is "
                                "not this program's: written atomically, it is never half "
                                "written. Delete the folder (or that file, if the parts are "
                                "this sweep's) to start over"]) from None
    if not isinstance(meta, dict) or not isinstance(meta.get("hash"), str):
        raise SweepFolderError([f"--out {out}: {path} holds no sweep hash; not a sweep "
                                "folder of this program: use another folder"])
    return meta


def claim_folder(out: Path, digest: str, meta: dict) -> None:
    """Make ``out`` this sweep's (or check it is): its ``sweep.json`` and ``parts/``.

    Call it holding the folder (:func:`adaptarm.ownership.owned`, which refuses a folder
    with other files).

    Raises
    ------
    SweepFolderError
        The folder holds another sweep or a corrupt ``sweep.json``.
    """
    old = read_meta(out)
    if old is None:
        if not claim(out / "sweep.json", json.dumps(meta, indent=1).encode()):
            old = read_meta(out)  # claimed between our look and our claim
    if old is not None and old.get("hash") != digest:
        raise SweepFolderError([f"--out {out}: holds the results of a different sweep file "
                                f"(sha256 {old['hash'][:12]} vs {digest[:12]}); use "
                                "another folder, or delete this one to start over"])
    (out / "parts").mkdir(exist_ok=True)


def part_path(out: Path, ci: int, *, failed: bool = False) -> Path:
    """The part file of chunk ``ci``."""
    return out / "parts" / f"{'failed' if failed else 'chunk'}-{ci:05d}.parquet"


def write_part(df, path: Path, digest: str) -> None:
    """Write a chunk's table atomically, the sweep's hash in its metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta[HASH_KEY] = digest.encode()
    with atomic_file(path, "wb") as f:
        pq.write_table(table.replace_schema_metadata(meta), f)


def finished_parts(out: Path, spec, digest: str) -> tuple[set[int], list[str]]:
    """Chunks already finished, and a line for each part file found unusable.

    A part that cannot be read, holds the wrong number of rows or another sweep's
    hash is removed and its chunk computed again: the runs are deterministic, so the
    new rows equal what the file should have held.
    """
    import pyarrow.parquet as pq

    done, notes = set(), []
    for entry in sorted(os.listdir(out / "parts")):
        m = _PART.match(entry)
        if m is None or m.group(1) != "chunk":
            continue
        ci, path = int(m.group(2)), out / "parts" / entry
        why = None
        if ci >= spec.n_chunks:
            why = f"chunk {ci} is beyond the sweep's {spec.n_chunks} chunks"
        else:
            try:
                md = pq.read_metadata(path)
                kept = (md.metadata or {}).get(HASH_KEY)
                if md.num_rows != len(spec.chunk_ids(ci)):
                    why = f"{md.num_rows} rows, expected {len(spec.chunk_ids(ci))}"
                elif kept is not None and kept.decode() != digest:
                    why = "written by a different sweep file"
            except (OSError, ValueError) as exc:
                why = f"unreadable ({type(exc).__name__}: {exc})"
        if why is None:
            done.add(ci)
        else:
            notes.append(f"{path}: {why}; computing chunk {ci} again")
            with contextlib.suppress(OSError):
                path.unlink()
    return done, notes


def combine(out: Path):
    """Union of the parts (failed chunks' rows included), by run id, as metrics.parquet.

    Returns
    -------
    pandas.DataFrame or None
        The table, or None if no part exists yet.

    Raises
    ------
    SweepFolderError
        Naming a part that cannot be read.
    """
    import pandas as pd

    names = {}
    for entry in os.listdir(out / "parts"):
        m = _PART.match(entry)
        if m is not None:
            ci = int(m.group(2))
            if m.group(1) == "chunk" or ci not in names:  # a finished chunk wins
                names[ci] = entry
    if not names:
        return None
    frames = []
    for ci in sorted(names):
        path = out / "parts" / names[ci]
        try:
            frames.append(pd.read_parquet(path))
        except (OSError, ValueError) as exc:
            raise SweepFolderError([f"--out {out}: {path} is unreadable ({exc}); delete it "
                                    "and rerun the sweep to compute its chunk again"]) from None
    df = pd.concat(frames, ignore_index=True).sort_values("run_id").reset_index(drop=True)
    with atomic_file(out / "metrics.parquet", "wb") as f:
        df.to_parquet(f, index=False)
    return df

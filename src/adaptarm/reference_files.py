"""A recorded or planned trajectory read from a file (``trajectory.kind = "file"``).

CSV: a header row naming every column with its unit, ``t [s]``, ``q1 [deg]`` ..
``qn [deg]`` (or ``[rad]``), optionally ``qd1 [deg/s]`` .. (or ``[rad/s]``) and
``qdd1 [deg/s^2]`` .. (or ``[rad/s^2]``), all joints or none, in any order; then one
row of numbers per sample. ``.npz``: arrays ``t`` [s] (K,), ``q`` [rad] (K, n) and
optionally ``qd`` [rad/s], ``qdd`` [rad/s^2] (K, n). Times increase, the first >= 0;
every value finite. Anything else is refused in one line naming the file and the row
(or the array).
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np

#: Most samples a file may hold (a 2,000 s recording at 1 kHz): beyond, the spline's
#: coefficients alone would take gigabytes; refused before they are made.
MAX_ROWS = 2_000_000
#: A header cell: a name and its unit in brackets.
_CELL = re.compile(r"^\s*(t|q|qd|qdd)(\d*)\s*\[\s*([^\]]*?)\s*\]\s*$")
#: The units a quantity may be given in, and the factor to SI [rad, s].
UNITS = {"t": {"s": 1.0},
         "q": {"deg": math.pi / 180, "rad": 1.0},
         "qd": {"deg/s": math.pi / 180, "rad/s": 1.0},
         "qdd": {"deg/s^2": math.pi / 180, "rad/s^2": 1.0, "deg/s2": math.pi / 180,
                 "rad/s2": 1.0}}


def read_motion(path: str, n: int):
    """``times`` (K,), ``q`` (K, n) [rad], ``qd`` and ``qdd`` (K, n) or None.

    Raises
    ------
    ValueError
        One line naming ``trajectory.file``, the file and what is wrong where.
    """
    where = f"trajectory.file {path}"
    if not Path(path).is_file():
        what = "a folder" if Path(path).is_dir() else "no such file"
        raise ValueError(f"{where}: {what}; allowed: a CSV or .npz file")
    npz = path.endswith(".npz")
    t, cols = _npz(path, n, where) if npz else _csv(path, n, where)

    def row(k):
        return f"array t, row {k + 1}" if npz else f"row {_row(k)}"

    if t.size < 2:
        raise ValueError(f"{where}: {t.size} sample(s); allowed: at least 2")
    if t.size > MAX_ROWS:
        raise ValueError(f"{where}: {t.size} samples; allowed: at most {MAX_ROWS:,} "
                         "(resample the recording)")
    if t[0] < 0:
        raise ValueError(f"{where}: {row(0)}: t = {t[0]:g} s; allowed: times >= 0")
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        k = bad[0] + 1
        raise ValueError(f"{where}: {row(k)}: t = {t[k]:g} s is not after the row "
                         f"before's {t[k - 1]:g} s; allowed: increasing times")
    if cols.get("qdd") is not None and cols.get("qd") is None:
        raise ValueError(f"{where}: accelerations without rates; allowed: q alone, q and "
                         "qd, or q, qd and qdd")
    return t, cols["q"], cols.get("qd"), cols.get("qdd")


def _row(k: int) -> int:
    """The file's row number of sample k (the header is row 1)."""
    return k + 2


def _csv(path, n, where):
    with open(path, newline="", encoding="utf-8-sig", errors="strict") as fh:  # a BOM too
        try:
            rows = list(csv.reader(fh))
        except (UnicodeDecodeError, csv.Error) as exc:
            raise ValueError(f"{where}: not a CSV of UTF-8 text ({exc})") from None
    if not rows:
        raise ValueError(f"{where}: empty; allowed: a header row 't [s], q1 [deg], ...' "
                         "and one row per sample")
    columns = _header(rows[0], n, where)
    while len(rows) > 1 and not any(c.strip() for c in rows[-1]):
        rows.pop()  # blank lines at the end; one inside is a row of the wrong length
    body = rows[1:]
    if len(body) > MAX_ROWS:
        raise ValueError(f"{where}: {len(body)} samples; allowed: at most {MAX_ROWS:,} "
                         "(resample the recording)")
    data = np.empty((len(body), len(rows[0])))
    for k, row in enumerate(body):
        if len(row) != len(rows[0]):
            raise ValueError(f"{where}: row {_row(k)}: {len(row)} columns; allowed: "
                             f"{len(rows[0])}, as the header")
        for j, cell in enumerate(row):
            try:
                data[k, j] = float(cell)
            except ValueError:
                raise ValueError(f"{where}: row {_row(k)}, column {j + 1}: {cell.strip()!r} "
                                 "is not a number") from None
            if not math.isfinite(data[k, j]):
                raise ValueError(f"{where}: row {_row(k)}, column {j + 1}: {cell.strip()}; "
                                 "allowed: a finite number")
    t = data[:, columns["t"][0][0]] * columns["t"][0][1]
    out = {}
    for name in ("q", "qd", "qdd"):
        if name in columns:
            idx = [c for c, _ in columns[name]]
            out[name] = data[:, idx] * np.array([f for _, f in columns[name]])
    return t, out


def _header(cells, n, where):
    """Column index and SI factor of each quantity, joints in order; refusals name the cell."""
    found: dict[str, dict[int, tuple]] = {}
    for j, cell in enumerate(cells):
        m = _CELL.match(cell)
        if not m:
            raise ValueError(f"{where}: row 1, column {j + 1}: {cell.strip()!r} is not a "
                             "header cell; allowed: 't [s]', 'q1 [deg]' (or [rad]), "
                             "'qd1 [deg/s]', 'qdd1 [deg/s^2]': a name and its unit")
        name, index, unit = m.group(1), m.group(2), m.group(3)
        if unit not in UNITS[name]:
            raise ValueError(f"{where}: row 1, column {j + 1}: unit [{unit}] of {name!r}; "
                             f"allowed: {', '.join(f'[{u}]' for u in UNITS[name])}")
        joint = 0 if name == "t" else int(index or 0)
        if (name == "t") != (index == "") or (name != "t" and not 1 <= joint <= n):
            raise ValueError(f"{where}: row 1, column {j + 1}: {cell.strip()!r}; allowed: "
                             f"'t' and joints 1..{n} ({name}1 .. {name}{n})")
        if joint in found.setdefault(name, {}):
            raise ValueError(f"{where}: row 1, column {j + 1}: {cell.strip()!r} twice")
        found[name][joint] = (j, UNITS[name][unit])
    if "t" not in found or "q" not in found:
        raise ValueError(f"{where}: row 1: needs 't [s]' and q1 .. q{n}")
    columns = {}
    for name, by_joint in found.items():
        want = [0] if name == "t" else list(range(1, n + 1))
        missing = [f"{name}{k}" for k in want if k not in by_joint and name != "t"]
        if missing:
            raise ValueError(f"{where}: row 1: no column {', '.join(missing)}; allowed: "
                             f"all {n} joints of {name!r} or none")
        columns[name] = [by_joint[k] for k in want]
    return columns


def _npz(path, n, where):
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: np.asarray(z[k]) for k in z.files}
    except Exception as exc:  # a broken zip, a pickled array: the library's words
        raise ValueError(f"{where}: not a readable .npz ({type(exc).__name__}: {exc})") \
            from None
    extra = sorted(set(arrays) - {"t", "q", "qd", "qdd"})
    if extra or "t" not in arrays or "q" not in arrays:
        raise ValueError(f"{where}: arrays {sorted(arrays)}; allowed: t [s], q [rad] and "
                         "optionally qd [rad/s], qdd [rad/s^2]")
    for name, value in arrays.items():
        if value.dtype.kind not in "iuf":
            raise ValueError(f"{where}: array {name} of dtype {value.dtype}; allowed: real "
                             "numbers")
    if arrays["t"].ndim != 1:
        raise ValueError(f"{where}: array t of shape {arrays['t'].shape}; allowed: (K,), one "
                         "time a sample")
    t = arrays["t"].astype(float)
    out = {}
    for name in ("q", "qd", "qdd"):
        if name not in arrays:
            continue
        value = np.asarray(arrays[name], float)
        if value.ndim == 1 and n == 1:
            value = value[:, None]
        if value.shape != (t.size, n):
            raise ValueError(f"{where}: array {name} of shape {value.shape}; allowed: "
                             f"({t.size}, {n}) (one row per time, one column per joint)")
        out[name] = value
    for name, value in [("t", t)] + list(out.items()):
        bad = np.flatnonzero(~np.isfinite(value.reshape(value.shape[0], -1)).all(axis=1))
        if bad.size:
            raise ValueError(f"{where}: array {name}, row {bad[0] + 1}: not finite; allowed: "
                             "finite numbers")
    return t, out

r"""The one boundary between the command line and the terminal: everything is literal.

Every message, table cell, title and progress label goes through :func:`visible` and
reaches Rich as a :class:`rich.text.Text` (never as markup), so user text (a run name,
a path, a field value) and our own bracketed text (``[c_min, c_max]``) print as
written: no Rich markup, no emoji codes, no hyperlinks, and terminal control
characters (ESC, the other C0 and C1 controls, DEL, bidirectional overrides) shown as
``\xNN`` / ``\uNNNN`` escapes instead of acting on the terminal.

A command module uses :func:`say`, :func:`warn`, :func:`fail`, :func:`table`,
:func:`show` and :func:`progress_bar`; nothing else prints (the library's notes, logged
to ``adaptarm.folders``, reach :func:`warn` through :func:`route_notes`). A write the
system refuses (a full disk, a read-only folder) is one line by :func:`os_line` (or
:func:`os_refusals`): the option, the file, the reason in words, what was kept.
"""

from __future__ import annotations

import logging
import re
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from typing import NoReturn

import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table
from rich.text import Text

# C0 controls but tab and newline, DEL, C1 controls, and the bidirectional and
# zero-width format characters that reorder or hide text on a terminal.
_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u200b-\u200f\u2028-\u202e"
                      "\u2060-\u2069\ufeff]")
_CONTROL_OR_NEWLINE = re.compile(_CONTROL.pattern[:-1] + "\n\t]")



def _terminal(stream) -> bool:
    """Whether ``stream`` is a terminal (False when closed: None, or refusing)."""
    try:
        return stream is not None and bool(stream.isatty())
    except (OSError, ValueError):
        return False


# Off a terminal Rich would wrap at 80 columns and cut numbers in tables: use 120.
# Both write to sys.stdout and sys.stderr as they are at the time (guarded while a
# command runs: adaptarm.cli.streams).
out = Console(width=None if _terminal(sys.stdout) else 120, emoji=False, markup=False,
              highlight=False)
err = Console(stderr=True, width=None if _terminal(sys.stderr) else 120, emoji=False,
              markup=False, highlight=False)


def _escape(match: re.Match) -> str:
    c = match.group()
    if c == "\n":
        return "\\n"
    if c == "\t":
        return "\\t"
    code = ord(c)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def visible(obj, *, one_line: bool = False) -> str:
    """``str(obj)`` with control characters replaced by visible escapes.

    Parameters
    ----------
    obj : object
        Anything; converted with ``str``.
    one_line : bool
        Also escape newlines and tabs (for one-line messages).

    Returns
    -------
    str
    """
    return (_CONTROL_OR_NEWLINE if one_line else _CONTROL).sub(_escape, str(obj))


def literal(obj, *, style: str | None = None, one_line: bool = False) -> Text:
    """A :class:`~rich.text.Text` of ``obj`` printed exactly as written (see module)."""
    return Text(visible(obj, one_line=one_line), style=style or "")


def say(*parts, stderr: bool = False) -> None:
    """Print one line: ``parts`` are strings (literal) or ``(string, style)`` pairs.

    One line it is: a newline or a tab in a part (a path a user named so) is escaped.
    """
    line = Text()
    for p in parts:
        text, style = p if isinstance(p, tuple) else (p, None)
        line.append_text(literal(text, style=style, one_line=True))
    (err if stderr else out).print(line, soft_wrap=True)


def warn(line) -> None:
    """Print ``warning: line`` on stderr."""
    say(("warning: ", "bold yellow"), visible(line, one_line=True), stderr=True)


class _NoteHandler(logging.Handler):
    """Log records of adaptarm's notes, printed as :func:`warn` lines."""

    def emit(self, record: logging.LogRecord) -> None:
        warn(record.getMessage())


def route_notes() -> None:
    """Print the notes of ``adaptarm.folders`` (a folder taken over...) as warnings."""
    notes = logging.getLogger("adaptarm.folders")
    if not any(isinstance(h, _NoteHandler) for h in notes.handlers):
        notes.addHandler(_NoteHandler())
        notes.propagate = False


def problem_lines(problems) -> list[str]:
    """One line per problem from a string, a list of strings or an exception.

    A ``ValueError`` carries a list of lines or one message in ``args[0]``; a pydantic
    ``ValidationError`` gives a line per field; an ``OSError`` gives its file name and
    reason, never a bare errno.
    """
    from pydantic import ValidationError

    from adaptarm.config import readable_errors

    if isinstance(problems, ValidationError):
        return readable_errors(problems)
    if isinstance(problems, OSError):
        where = f"{problems.filename}: " if problems.filename else ""
        return [f"{where}{problems.strerror or type(problems).__name__}"]
    if isinstance(problems, BaseException):
        arg = problems.args[0] if problems.args else type(problems).__name__
        problems = arg if isinstance(arg, list) else str(arg)
    if isinstance(problems, str):
        return [problems]
    return [str(p) for p in problems] or ["invalid input"]


def os_line(exc: OSError, where: str, kept: str) -> str:
    """One line for a write the system refused: where, the file, why, and what was kept.

    ``os_line(exc, "--out o", "the trials already stored are kept")`` reads ``--out o:
    cannot write o/study.journal (No space left on device: the disk is full); the
    trials already stored are kept``.
    """
    from adaptarm.fileio import describe

    name = f" {exc.filename}" if exc.filename else ""
    return f"{where}: cannot write{name} ({describe(exc)}); {kept}"


@contextmanager
def os_refusals(where: str, kept: str) -> Iterator[None]:
    """Turn an ``OSError`` of the block into :func:`os_line`'s one line (exit 2)."""
    try:
        yield
    except OSError as exc:
        fail([os_line(exc, where, kept)])


def fail(problems, *, code: int = 2) -> NoReturn:
    """Print ``error: ...`` for each problem (one line each) and exit with ``code``."""
    for line in problem_lines(problems):
        say(("error: ", "bold red"), visible(line, one_line=True), stderr=True)
    raise typer.Exit(code=code)


@contextmanager
def refusals(what: str) -> Iterator[None]:
    """Turn what the work raises into error lines (exit 2), never a traceback.

    A ``ValueError`` is the input's fault and already says why; anything else (a
    library refusing a config that adaptarm's checks let through) is reported with
    ``what`` (the input it came from) and its type. ``OSError`` (the caller names the
    path) and ``KeyboardInterrupt`` pass.
    """
    try:
        yield
    except ValueError as exc:
        fail(exc)
    except OSError:
        raise
    except Exception as exc:  # noqa: BLE001 - the last line of defence at the boundary
        first = (str(exc).strip().splitlines() or [""])[0]
        fail([f"{what}: refused while running: {type(exc).__name__}: {first} (a check "
              "adaptarm should make when reading the input; please report it)"])


def table(title, columns: Iterable, rows: Iterable[Iterable], *,
          right: Iterable[str] = ()) -> Table:
    """A table whose title, headers and cells are all literal text.

    Parameters
    ----------
    title : object or None
        Title line.
    columns : iterable of str
        Headers.
    rows : iterable of iterables
        Cells (any objects, shown with ``str``).
    right : iterable of str
        Headers of right-aligned columns.

    Returns
    -------
    rich.table.Table
    """
    right = set(right)
    columns = list(columns)
    cells = [[literal(c) for c in row] for row in rows]
    t = _Table(title=None if title is None else literal(title), show_header=True)
    for i, col in enumerate(columns):
        # a word cut is folded onto the next line, never ended with "..."
        t.add_column(literal(col), justify="right" if col in right else "left",
                     overflow="fold")
        texts = [visible(col), *(row[i].plain for row in cells if i < len(row))]
        t.words.append((max(_widest(x.splitlines()) for x in texts),
                        _widest(texts[0].split()),
                        max((_widest(x.split()) for x in texts[1:]), default=0)))
    for row in cells:
        t.add_row(*row)
    return t


class _Table(Table):
    """A :func:`table`: it knows each column's longest line and words, to fit a width."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        #: per column: its longest line, its header's longest word, its cells' longest
        self.words: list[tuple[int, int, int]] = []

    def fit(self, width: int) -> None:
        """Column widths for a table ``width`` wide (its natural ones when they fit).

        Else every column is at least as wide as its longest words, so that names and
        numbers stay whole: those of header and cells, else of the cells (a header
        word may fold); the width left goes to the columns furthest from those, then
        from their natural width. Else (not even that fits) Rich wraps and folds the
        table: nothing is cut.
        """
        frame = 3 * len(self.columns) + 1  # a border and two spaces a column, the edge
        natural = [n for n, _, _ in self.words]
        for col in self.columns:
            col.width = None
        if sum(natural) + frame <= width:
            return
        words = [min(max(h, c), MAX_WORD) for _, h, c in self.words]
        for widths in (list(words), [min(c, MAX_WORD) for _, _, c in self.words]):
            if sum(widths) + frame <= width:
                break
        else:
            return
        spare = width - frame - sum(widths)
        for target in (words, natural):  # the header words first, then whole lines
            while spare > 0:
                gap, i = max((t - w, -i) for i, (t, w) in  # ties: the leftmost first
                             enumerate(zip(target, widths, strict=True)))
                if gap <= 0:
                    break
                widths[-i] += 1
                spare -= 1
        for col, w in zip(self.columns, widths, strict=True):
            col.width = w


#: The widest a :func:`table` column's minimum gets (a longer word folds).
MAX_WORD = 40


def _widest(parts) -> int:
    """The terminal cells of the widest of ``parts`` (the words or lines of a text)."""
    from rich.cells import cell_len

    return max((cell_len(p) for p in parts), default=0)


def show(renderable) -> None:
    """Print a renderable made here (a :func:`table`) on stdout."""
    if isinstance(renderable, _Table):
        renderable.fit(out.width)
    out.print(renderable)


@contextmanager
def progress_bar(label, total: float, *, counts: bool = False) -> Iterator:
    """A progress bar on stderr, shown from the first update; yields ``update(done, total)``.

    ``update`` takes the project's progress shape: ``done`` and ``total`` in the
    operation's units (simulated seconds, runs); a single argument is read as the
    fraction done. ``update.label(text)`` changes the label. Nothing is shown if the
    work fails before its first update (its error lines stand alone).
    """
    shown = (TextColumn("{task.completed:.0f}/{task.total:.0f}") if counts else
             TextColumn("{task.percentage:>5.1f}%"))
    bar = Progress(TextColumn("{task.description}", markup=False, style="bold"), BarColumn(),
                   shown, TimeElapsedColumn(), console=err, transient=False)
    task = bar.add_task(visible(label, one_line=True), total=float(total))
    started = False

    def update(done, of=None, *_):
        nonlocal started
        if of is None:  # a fraction
            done, of = float(done) * total, total
        if not started:
            bar.start()
            started = True
        bar.update(task, completed=float(done), total=float(of))

    def relabel(text):
        bar.update(task, description=visible(text, one_line=True))

    update.label = relabel
    try:
        yield update
    finally:
        if started:
            bar.stop()

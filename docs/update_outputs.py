"""Regenerate the pasted outputs of the docs: every ```text block that a marker names.

``python docs/update_outputs.py [PAGE ...]`` (default: every page with a marker). A
marker is a line ``<!-- output: COMMAND -->`` right before a ```text block; the
command runs in a shell (``bash -c``) in a fresh folder holding the page's titled
files (each ```lang title="NAME"``` block) and the repository's ``examples/``, one
folder a page, the page's commands in order (so a later command can read what an
earlier one wrote), with ``COLUMNS=100``; its output (standard output and error, the
folder's path and progress bars left out) replaces the block, and the marker records
the fingerprints of the numerics and of the command's scripts (docs/fingerprint.py).

A marker ``<!-- markdown: COMMAND -->`` ... ``<!-- /markdown -->`` is the same, but the
command prints Markdown (tables, computed findings), pasted between the two lines as it
is: a page's numbers and the sentences that state them come from the code that ran.
``tests/test_docs_outputs.py`` (slow set) runs the same and fails, naming the page and
the command, where a block differs from what the code prints now, but for what varies
from run to run (:func:`steady`).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "docs"))
from fingerprint import tag  # noqa: E402  (docs/fingerprint.py, beside this file)

#: A block's opening comment ends with its fingerprints (docs/fingerprint.py), which
#: are not part of the command.
_TAG = r"(?: \[numerics [0-9a-f]{12}; source [0-9a-f]{12}\])?"
MARKER = re.compile(r"<!-- output: (.+?)" + _TAG + r" -->\n```text\n(.*?)```", re.S)
MARKDOWN = re.compile(r"<!-- markdown: (.+?)" + _TAG + r" -->\n(.*?)<!-- /markdown -->", re.S)
#: Either kind of marker: (kind, command, pasted block).
ANY = re.compile(f"(?:{MARKER.pattern})|(?:{MARKDOWN.pattern})", re.S)
TITLED = re.compile(r"```\w+ title=\"([^\"]+)\"\n(.*?)```", re.S)
#: Lines of an output that vary from run to run, and the part of a line that does.
VOLATILE_ROWS = re.compile(r"(wall_time_s|compile_time_s|engine) |^the compiled loop is being "
                           r"built|^compiling the loop once")
VOLATILE_PARTS = re.compile(r"\bin \d+(\.\d+)? s\b|\d+(\.\d+)? s wall time|"
                            r"\bestimated \d+(\.\d+)? s\b|\d+(\.\d+)? runs/s\b|"
                            r"\(calibrated on [^)]*\)")
SPACES = re.compile(r" +")
RULES = re.compile(r"([━─═])\1+")
#: A progress bar's last state (rich prints it once when not on a terminal).
#: Its bar may be empty (a run that ends before its first refresh: spaces, no bar).
PROGRESS = re.compile(r"(━|\s)\s*(\d+(\.\d+)?%|\d+/\d+)\s+\d+:\d\d:\d\d\s*$")


def pages() -> list[Path]:
    """The docs pages (and README) that hold a marker."""
    found = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
    return [p for p in found if ANY.search(p.read_text())]


def markers(text: str) -> list[tuple[str, str, str]]:
    """``(kind, command, block)`` of each marker of a page, in order.

    ``kind`` is "output" or "markdown".
    """
    return [("output", m[0], m[1]) if m[0] else ("markdown", m[2], m[3])
            for m in ANY.findall(text)]


def run_page(page: Path) -> list[tuple[str, str]]:
    """``(command, output)`` of each marker of ``page``, run as the module docstring says."""
    text = page.read_text()
    with tempfile.TemporaryDirectory(prefix="adaptarm-docs-") as tmp:
        work = Path(tmp)
        for name, body in TITLED.findall(text):
            if "/" not in name:
                (work / name).write_text(body)
        shutil.copytree(ROOT / "examples", work / "examples")
        env = {**os.environ, "COLUMNS": "100", "TERM": "dumb"}
        out = []
        for _, command, _ in markers(text):
            proc = subprocess.run(["bash", "-c", command], cwd=work, env=env,
                                  capture_output=True, text=True, timeout=900)
            printed = proc.stdout + proc.stderr
            for folder in {str(work), str(work.resolve())}:  # the page's files, as named
                printed = printed.replace(folder + "/", "")
            lines = [line.rstrip() for line in printed.splitlines()
                     if not PROGRESS.search(line)]
            out.append((command, "\n".join(lines).strip("\n") + "\n"))
        return out


def steady(block: str) -> list[str]:
    """The lines of an output that do not vary from run to run (timings masked).

    Spaces and a table's rules are compared by kind, not by count: a timing row left out
    still sets its column's width (a value of 11 characters in one run, 9 in the next).
    """
    return [RULES.sub(r"\1", SPACES.sub(" ", VOLATILE_PARTS.sub("<time>", line))).strip()
            for line in block.splitlines() if not VOLATILE_ROWS.search(line)]


def stale(page: Path) -> list[str]:
    """The commands of ``page`` whose pasted output differs from what they print now."""
    pasted = [block for _, _, block in markers(page.read_text())]
    return [command for (command, now), old in zip(run_page(page), pasted, strict=True)
            if steady(now) != steady(old)]


def update(page: Path) -> None:
    """Rewrite ``page``'s marked blocks with what their commands print now."""
    outputs = iter(run_page(page))

    def replace(match):
        command, now = next(outputs)
        if match.group(1) is not None:
            return f"<!-- output: {command} {tag(command)} -->\n```text\n{now}```"
        return f"<!-- markdown: {command} {tag(command)} -->\n{now}<!-- /markdown -->"

    page.write_text(ANY.sub(replace, page.read_text()))
    print(f"updated {page.relative_to(ROOT)}")


if __name__ == "__main__":
    for path in [Path(p).resolve() for p in sys.argv[1:]] or pages():
        update(path)

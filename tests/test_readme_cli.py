"""The README's command lines against the CLI itself: every command and flag it shows
exists, is optional exactly where the README brackets it, answers ``--help``, and
``--dry-run`` works where there is one."""

import re
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from adaptarm.cli import app, load_config

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
TREE = typer.main.get_command(app)


def _blocks() -> list[list[str]]:
    """The README's shell code blocks (fence with no language, bash or sh)."""
    blocks, current = [], None
    for raw in README.splitlines():
        if raw.startswith("```"):
            if current is None:
                current = [] if raw.strip("`").strip() in ("", "bash", "sh") else False
            else:
                if current is not False:
                    blocks.append(current)
                current = None
        elif current not in (None, False):
            current.append(raw)
    return blocks


def _command_lines() -> list[str]:
    """Lines of the README's shell blocks that start with ``adaptarm``, continuations
    (indented option lines) joined, comments cut."""
    lines = []
    for block in _blocks():
        for raw in block:
            text = raw.split("#", 1)[0].rstrip()
            for part in text.split("&&"):
                part = part.strip()
                if part.startswith("adaptarm"):
                    lines.append(part)
                elif raw.startswith(" ") and part.startswith("[") and lines:
                    lines[-1] += " " + part
    return lines


LINES = _command_lines()


def _resolve(words: list[str]):
    """The click command a line names, and the words after it."""
    cmd, i = TREE, 1
    while i < len(words) and hasattr(cmd, "commands") and words[i] in cmd.commands:
        cmd, i = cmd.commands[words[i]], i + 1
    return cmd, words[i:]


def _flags(rest: str) -> list[tuple[str, bool]]:
    """``(flag, shown optional)`` for each flag of a line."""
    out, depth = [], 0
    for token in re.findall(r"\[|\]|--[a-z][a-z-]*", rest):
        if token == "[":
            depth += 1
        elif token == "]":
            depth -= 1
        else:
            out.append((token, depth > 0))
    return out


def test_the_readme_shows_the_commands():
    assert len(LINES) >= 12
    names = {_resolve(line.split())[0].name for line in LINES}
    assert {"run", "laws", "animate", "sweep", "sweep-plot", "scenarios", "show", "params",
            "reproduce"} <= names


@pytest.mark.parametrize("line", LINES)
def test_every_flag_exists_and_is_optional_as_shown(line):
    cmd, rest = _resolve(line.split())
    if cmd is TREE:  # adaptarm --version
        assert rest == ["--version"]
        r = CliRunner().invoke(app, ["--version"])
        assert r.exit_code == 0 and r.stdout.startswith("adaptarm ")
        return
    params = {opt: p for p in cmd.params for opt in (*p.opts, *p.secondary_opts)}
    synopsis = "[" in line  # a usage line; else an example to parse as written
    for flag, optional in _flags(" ".join(rest)):
        assert flag in params, (line, flag)
        if synopsis:
            assert params[flag].required is not optional, (line, flag, params[flag].required)
    if not synopsis:
        cmd.make_context(cmd.name, list(rest))  # parses: every value of the right type
    r = CliRunner().invoke(app, [*line.split()[1:len(line.split()) - len(rest)], "--help"])
    assert r.exit_code == 0, r.output
    for flag, _ in _flags(" ".join(rest)):
        assert flag in r.stdout, (line, flag)


def test_run_out_is_optional_with_default_out():
    run = TREE.commands["run"]
    out = next(p for p in run.params if "--out" in p.opts)
    assert not out.required and str(out.default) == "out"
    assert "[--out DIR]" in README and "(default ./out)" in README


def test_the_readme_set_examples_are_valid():
    sets = re.findall(r"`--set '?([^`']+)'?`", README)
    assert len(sets) >= 4
    for s in sets:
        load_config(None, "paper-5.2", [s])


def test_dry_run_as_the_readme_shows_it():
    for example in sorted((ROOT / "examples").glob("sweep_n1_n2.toml")):
        r = CliRunner().invoke(app, ["sweep", str(example), "--dry-run"])
        assert r.exit_code == 0, r.output
        assert re.search(r"^\d+ runs in \d+ chunks of \d+; estimated [0-9.]+ s", r.stdout)

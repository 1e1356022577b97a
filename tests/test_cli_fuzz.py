"""The CLI under generated hostile input, in-process (Typer's runner): run, laws, sweep,
animate, config show/params, reproduce --out.

Generated: configs (a scenario's TOML with fields changed, bytes cut or added, markup
and control characters), sweep files, ``--set`` strings, paths (new, files in the way,
folders where a file is expected, unwritable, too long) and file contents. Each case
ends with no traceback and either exit 2 with every error line naming a field, an
option, an argument or the path, or success (exit 0, or 3 for a diverged run). Nothing
printed holds a raw control character. And the system refusing (:func:`test_refused`):
a full disk (ENOSPC, EDQUOT, EIO from ``os.fsync``; the NetCDF library's failed write),
a folder made read-only, standard output closed, full or broken, standard error closed
or full, each from a drawn moment of a writing command: exit 2 (or the command's own
status where only standard error failed), one line naming the path or the stream, every
file left whole (tests/faults.py).

About 5,300 cases by default (2.5 min in one process on our shared 2 cores, the 120
refused ones about 40 s of it); a long run multiplies every count:
``ADAPTARM_FUZZ_SCALE=20 python -m pytest tests/test_cli_fuzz.py``.
"""

import os
import re
import shutil
import tempfile
from pathlib import Path

import pytest
from faults import COMMANDS, FAULTS, refused_case
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel
from typer.testing import CliRunner

import adaptarm
from adaptarm.cli import app
from adaptarm.config import Config

#: Every fuzzer here drives the CLI hundreds of times: the slow set (``.ci/run``).
pytestmark = pytest.mark.slow

SCALE = float(os.environ.get("ADAPTARM_FUZZ_SCALE", "1"))
# Successful cases must stay short: every run is capped by these (given last, they win).
CAP = ["--set", "simulation.duration=0.003", "--set", "simulation.substeps=2"]
SWEEP_CAP = '"simulation.duration" = 0.003\n"simulation.substeps" = 2\n'


def _fields(model, prefix=""):
    out = []
    for name, f in model.model_fields.items():
        ann = f.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            out += [f"{prefix}{name}"] + _fields(ann, f"{prefix}{name}.")
        else:
            out.append(f"{prefix}{name}")
    return out


FIELDS = _fields(Config)
#: A key as written in a file (a misplaced ``model = ...``) is a name too.
LEAVES = sorted({f.rsplit(".", 1)[-1] for f in FIELDS})
OPTIONS = ["--out", "--csv", "--set", "--scenario", "--keep", "--scheduler", "--dask-local",
           "--frames", "--metric", "--axes"]
ARGUMENTS = ["CONFIG", "SWEEP", "RUNS", "NAME", "DIR"]
SWEEP_WORDS = ["grid.", "random.", "set", "base", "config", "seed", "draws", "chunk",
               "sweep"]
CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")

WEIRD_TEXT = st.sampled_from(["[/]", "[bold]x[/bold]", "[link=https://x]y[/link]",
                              "a\x1b[2Jb", "\x07", "\u202eexe", "$x^$", ":smile:", "caf\xe9",
                              "%s%n", "{0}", "' OR 1=1", "\\", ""])
SCALAR = st.one_of(
    st.floats(1e-4, 1e4).map(repr), st.integers(-3, 12).map(str),
    st.sampled_from(["nan", "inf", "-inf", "0", "-0.0", "1e308", "-1", "1e-320", "true",
                     "false", '"x"', '"law2"', '"law44"', '"lambda"', '"c"', '"sign"',
                     '"craig"', '"ur5"', '"planar"', '"mujoco"', '"python"', "[]", "[1, 2]",
                     "[1.0, 2.0, 3.0]", "[1, 2, 3, 4]", "[[1, 2], [3]]",
                     '["m1", "m23"]', '["m1", "nope"]', "[[1, 0], [0, 1]]", "{a = 1}",
                     "[1, [2]]", "1979-05-27", '""', '"[/]"', '"a\\u001b[2J"']))
KEYS = st.one_of(st.sampled_from(FIELDS), st.sampled_from(FIELDS),
                 st.sampled_from(["nope", "robot.nope", "a.b.c", "estimator", ".c0",
                                  "robot..x", "robot.events.0.time", "robot.true_values.m1",
                                  "[/]", "a\x1b[2J", " ", "robot.links.7.mass"]))
SET_STRINGS = st.one_of(
    st.builds(lambda k, v: f"{k}={v}", KEYS, SCALAR), st.builds(lambda k, v: f"{k}={v}",
                                                                KEYS, SCALAR),
    WEIRD_TEXT, st.text(max_size=12), st.builds(lambda v: f"={v}", SCALAR))
SCENARIOS = st.sampled_from(adaptarm.scenarios() + ["paper-9.9", "[/]", "", "a\x1b[2J"])


class Sandbox:
    """A fresh folder per case, with a file, a run record and garbage to point at."""

    RUN = None

    def __init__(self):
        self.root = Path(tempfile.mkdtemp(prefix="fuzz-"))
        (self.root / "FILE").write_text("not a folder")
        (self.root / "dir").mkdir()
        (self.root / "garbage.nc").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\x00" * 40)
        shutil.copy(Sandbox.RUN, self.root / "run.nc")

    def path(self, token: str) -> str:
        return token.replace("ROOT", str(self.root))

    def close(self):
        shutil.rmtree(self.root, ignore_errors=True)


@pytest.fixture(scope="module", autouse=True)
def _one_command_tree():
    """Typer's runner rebuilds the click command tree each call (14 ms): build it once."""
    import typer.testing

    tree = typer.testing._get_command(app)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(typer.testing, "_get_command", lambda _app: tree)
        yield


@pytest.fixture(scope="module", autouse=True)
def _run_record(tmp_path_factory):
    out = tmp_path_factory.mktemp("record")
    adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 0.01})).save(out, plots=False)
    Sandbox.RUN = out / "run.nc"


OUT_DIRS = st.one_of(st.sampled_from([
    "ROOT/new", "ROOT/new/deeper", "ROOT/dir", "ROOT/FILE", "ROOT/FILE/sub", "/proc/x",
    "ROOT/" + "n" * 300, "ROOT/[/]", "ROOT/a\x1b[2Jb", "ROOT/sp ace"]),
    st.text(st.characters(blacklist_characters="\x00/"), min_size=1, max_size=10).map(
        lambda s: f"ROOT/{s}"))
# Refused whatever the tail: under a file, in /proc, or through a name too long.
BAD_DIRS = st.builds(lambda base, tail: base + tail, st.sampled_from(
    ["ROOT/FILE/", "/proc/", "/proc/self/", "ROOT/" + "n" * 300, "ROOT/x/" + "n" * 300 + "/"]),
    st.text(st.characters(blacklist_characters="\x00/"), max_size=8).filter(
        lambda t: t not in (".", "..")))
OUT_FILES = st.sampled_from(["ROOT/t.csv", "ROOT/dir", "ROOT/FILE/x.csv", "/proc/x.csv",
                             "ROOT/new/t.csv", "ROOT/[/].csv", "ROOT/" + "n" * 300 + ".csv",
                             "ROOT/FILE", ""])
GIFS = st.sampled_from(["ROOT/a.gif", "ROOT/dir", "ROOT/a.png", "ROOT/FILE/a.gif",
                        "/proc/x.gif", "ROOT/a", "ROOT/x.GIF", ""])
RUN_PATHS = st.sampled_from(["ROOT/run.nc", "ROOT/garbage.nc", "ROOT/dir", "ROOT/FILE",
                             "ROOT/none.nc", "ROOT/[/].nc"])


def _mutate(text: str, how: str, arg: int, extra: str) -> bytes:
    data = text.encode()
    if how == "cut":
        return data[: arg % (len(data) + 1)]
    if how == "bytes":
        return data[:arg % len(data)] + b"\xff\xfe\x00" + data[arg % len(data):]
    if how == "line":
        lines = text.splitlines()
        del lines[arg % len(lines)]
        return "\n".join(lines).encode()
    if how == "name":
        return (f"name = {extra!r}\n".replace("'", '"') + text.split("\n", 2)[-1]).encode(
            "utf-8", "surrogatepass")
    if how == "append":
        return data + f"\n{extra}\n".encode("utf-8", "surrogatepass")
    return data


CONFIG_FILES = st.builds(
    lambda sc, how, arg, extra: (sc, how, arg, extra),
    st.sampled_from(["paper-5.2", "paper-5.1-unsupervised", "paper-5.2-lambda"]),
    st.sampled_from(["same", "cut", "bytes", "line", "name", "append", "empty"]),
    st.integers(0, 10**6), st.one_of(WEIRD_TEXT, SET_STRINGS))


def _config_args(box: Sandbox, source) -> list[str]:
    kind, value = source
    if kind == "scenario":
        return ["--scenario", value]
    if kind == "none":
        return []
    if kind == "path":
        return [box.path(value)]
    sc, how, arg, extra = value
    text = "" if how == "empty" else adaptarm.scenario_text(sc)
    (box.root / "cfg.toml").write_bytes(_mutate(text, how, arg, extra) if text else b"")
    return [str(box.root / "cfg.toml")]


CONFIG_SOURCES = st.one_of(
    st.tuples(st.just("scenario"), SCENARIOS), st.tuples(st.just("none"), st.none()),
    st.tuples(st.just("file"), CONFIG_FILES),
    st.tuples(st.just("path"), st.sampled_from(["ROOT/dir", "ROOT/none.toml", "ROOT/FILE"])))


def _names(args: list[str]) -> list[str]:
    keys = [a.split("=")[0].strip() for a in args if "=" in a]
    return FIELDS + LEAVES + OPTIONS + ARGUMENTS + SWEEP_WORDS + keys + [a for a in args if a]


def check(args: list[str], box: Sandbox, *, allowed=(0, 2, 3)):
    r = CliRunner().invoke(app, args)
    event(f"exit {r.exit_code}")
    out = r.output
    assert r.exception is None or isinstance(r.exception, SystemExit), (args, repr(r.exception))
    assert "Traceback" not in out, (args, out)
    assert r.exit_code in allowed, (args, r.exit_code, out)
    assert not CONTROL.search(out), (args, out)
    if r.exit_code == 2:
        lines = [ln for ln in r.stderr.splitlines() if ln.startswith(("error:", "Error:"))]
        assert lines, (args, out)
        shown = [n.replace("\x1b", "\\x1b") for n in _names(args)]
        for line in lines:
            assert any(n in line for n in shown if n), (args, line)
    return r


def fuzz(count: int) -> settings:
    """``count`` cases (times ``ADAPTARM_FUZZ_SCALE``), no deadline."""
    return settings(max_examples=max(1, int(count * SCALE)), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


@fuzz(2000)
@given(source=CONFIG_SOURCES, sets=st.lists(SET_STRINGS, max_size=3), out=OUT_DIRS)
def test_run(source, sets, out):
    box = Sandbox()
    try:
        args = ["run", *_config_args(box, source)]
        for s in sets:
            args += ["--set", s]
        args += [*CAP, "--no-plots", "--out", box.path(out)]
        r = check(args, box)
        if r.exit_code in (0, 3):
            assert (Path(box.path(out)) / "run.nc").stat().st_size > 0
            assert (Path(box.path(out)) / "metrics.json").stat().st_size > 0
    finally:
        box.close()


@fuzz(400)
@given(source=CONFIG_SOURCES, sets=st.lists(SET_STRINGS, max_size=2),
       csv=st.one_of(st.none(), OUT_FILES))
def test_laws(source, sets, csv):
    box = Sandbox()
    try:
        args = ["laws", *_config_args(box, source)]
        for s in sets:
            args += ["--set", s]
        args += CAP + ([] if csv is None else ["--csv", box.path(csv)])
        r = check(args, box)
        if r.exit_code == 0 and csv is not None:
            assert Path(box.path(csv)).stat().st_size > 0
    finally:
        box.close()


AXIS_VALUES = st.one_of(
    st.lists(SCALAR, min_size=0, max_size=2).map(lambda v: f"values = [{', '.join(v)}]"),
    st.sampled_from(["range = [0, 1, 1]", "range = [5, 0, 1]", "range = [0, 1, 0]",
                     "range = [0, 1e300, 1e-300]", "range = [1, 2]", "range = [0.5, 1, 0.5]",
                     'range = ["a", 1, 1]', "values = 3", ""]))
GRID = st.builds(lambda f, v: f'[[grid]]\nfield = "{f}"\n{v}\n', KEYS, AXIS_VALUES)
RANDOM = st.builds(
    lambda f, d, lo, hi: f'[[random]]\nfield = "{f}"\ndist = "{d}"\nlow = {lo}\nhigh = {hi}\n'
    f"mean = {lo}\nstd = {hi}\n", KEYS, st.sampled_from(["uniform", "loguniform", "normal",
                                                         "poisson"]),
    st.sampled_from(["0", "1", "-1", "1e-3", "5", '"x"']), st.sampled_from(["1", "2", "0",
                                                                          "1e9", "-2"]))
HEADS = st.sampled_from(['base = "paper-5.2"', 'base = "paper-5.2-lambda"', 'base = "nope"',
                         'config = "cfg.toml"', 'config = "none.toml"', 'config = "dir"',
                         'base = "paper-5.2"\nconfig = "cfg.toml"', "", 'base = 3'])
NUMBERS = st.sampled_from(["", "seed = 1", "seed = -1", "draws = 2", "draws = 0",
                           "draws = 1e8", "chunk = 1", "chunk = 0", "chunk = 2.5",
                           "draws = \"2\"", "nope = 1"])


@fuzz(1500)
@given(head=HEADS, numbers=st.lists(NUMBERS, max_size=2, unique=True),
       sets=st.lists(st.builds(lambda k, v: f'"{k}" = {v}', KEYS, SCALAR), max_size=2),
       axes=st.lists(GRID, max_size=2), rnd=st.lists(RANDOM, max_size=1), out=OUT_DIRS,
       keep=st.sampled_from([None, "best:1", "best:0", "worst:2", "best", "best:1e3"]),
       cluster=st.sampled_from([[], ["--scheduler", "not-an-address"],
                                ["--scheduler", "tcp://127.0.0.1:9"], ["--dask-local", "0"],
                                ["--dask-local", "x"], ["--scheduler", "h:1", "--dask-local",
                                                        "2"]]),
       mangle=st.sampled_from(["", "cut", "bytes"]), pos=st.integers(0, 10**6))
def test_sweep(head, numbers, sets, axes, rnd, out, keep, cluster, mangle, pos):
    box = Sandbox()
    try:
        (box.root / "cfg.toml").write_text(adaptarm.scenario_text("paper-5.2"))
        text = "\n".join([head, *numbers, "[set]", SWEEP_CAP, *sets, *axes, *rnd])
        data = _mutate(text, mangle, pos, "") if mangle and text else text.encode()
        (box.root / "s.toml").write_bytes(data)
        args = ["sweep", str(box.root / "s.toml"), "--out", box.path(out), *cluster]
        args += [] if keep is None else ["--keep", keep]
        r = check(args, box)
        if r.exit_code == 0:
            assert (Path(box.path(out)) / "metrics.parquet").stat().st_size > 0
    finally:
        box.close()


@fuzz(300)
@given(runs=st.lists(RUN_PATHS, min_size=0, max_size=3), out=GIFS,
       frames=st.sampled_from(["2", "1", "0", "2001", "-3", "x", "[/]", None]))
def test_animate(runs, out, frames):
    box = Sandbox()
    try:
        args = ["animate", *(box.path(p) for p in runs), "--out", box.path(out)]
        args += [] if frames is None else ["--frames", frames]
        if frames is None and set(runs) == {"ROOT/run.nc"} and out.endswith("gif"):
            args += ["--frames", "2"]  # keep successful drawings short
        r = check(args, box)
        if r.exit_code == 0:
            assert Path(box.path(out)).stat().st_size > 0
    finally:
        box.close()


@fuzz(600)
@given(which=st.sampled_from(["show", "params", "scenarios"]), name=SCENARIOS,
       source=CONFIG_SOURCES, sets=st.lists(SET_STRINGS, max_size=2))
def test_config(which, name, source, sets):
    box = Sandbox()
    try:
        if which == "show":
            args = ["config", "show", name]
        elif which == "scenarios":
            args = ["scenarios"]
        else:
            args = ["config", "params", *_config_args(box, source)]
            for s in sets:
                args += ["--set", s]
        r = check(args, box)
        if r.exit_code == 0 and which == "show":
            cfg = Config.from_toml(r.stdout.split("\n", 1)[1])
            assert cfg == adaptarm.load_scenario(name)
    finally:
        box.close()


@fuzz(400)
@given(out=BAD_DIRS, quick=st.booleans())
def test_reproduce_out(out, quick):
    """Only outputs that must be refused: a valid one would run the whole paper."""
    box = Sandbox()
    try:
        r = check(["reproduce", "--out", box.path(out), *(["--quick"] * quick)], box,
                  allowed=(2,))
        assert "--out" in r.stderr
    finally:
        box.close()


@fuzz(120)
@given(which=st.sampled_from(COMMANDS), fault=st.sampled_from(FAULTS),
       after=st.integers(0, 12))
def test_refused(which, fault, after):
    root = Path(tempfile.mkdtemp(prefix="fuzz-refused-"))
    try:
        code, _, said = refused_case(app, which, fault, after, root, Sandbox.RUN)
        event(f"{fault}: exit {code}")
    finally:
        shutil.rmtree(root, ignore_errors=True)

"""Issue 17's reproducers of the CLI surface, each a test (in-process, Typer's runner).

Rich markup and terminal escapes in user text and in our messages, output paths checked
before any work, errors one line naming the field or path.
"""

import io
import json
import re

import pytest
import typer
from rich.console import Console
from typer.testing import CliRunner

import adaptarm
from adaptarm.cli import app
from adaptarm.cli import output as output_mod

SHORT = ["--set", "simulation.duration=0.02"]


def invoke(*args):
    r = CliRunner().invoke(app, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


def errors(r) -> list[str]:
    return [line for line in r.stderr.splitlines() if line.startswith("error:")]


@pytest.fixture
def no_simulation(monkeypatch):
    """Any simulation is a test failure: the command must refuse before the work."""
    def boom(*a, **k):
        raise AssertionError("simulated before checking its output path")

    monkeypatch.setattr(adaptarm, "simulate", boom)
    import adaptarm.experiments.reproduce as rep

    monkeypatch.setattr(rep, "reproduce", boom, raising=False)


# ------------------------------------------------------------------ 1. markup, escapes

def test_markup_as_a_config_key_is_an_error_line(tmp_path):
    k = tmp_path / "k.toml"
    k.write_text('"[/]" = 1\n')
    r = invoke("run", k, "--out", tmp_path / "o")
    assert r.exit_code == 2
    assert errors(r) == ["error: [/]: Extra inputs are not permitted (got 1)"]


def test_markup_as_a_name_prints_literally_and_keeps_exit_3(tmp_path):
    cfg = tmp_path / "n.toml"
    cfg.write_text('name = "[/][bold]x[/bold]"\n[controller]\nkp = [1e9, 1e9, 1e9]\n'
                   'kv = [1e9, 1e9, 1e9]\n[simulation]\nsubsteps = 1\nduration = 0.05\n')
    r = invoke("run", cfg, "--out", tmp_path / "o", "--no-plots")
    assert r.exit_code == 3, r.output
    assert "[/][bold]x[/bold]: diverged" in r.stdout
    assert json.loads((tmp_path / "o" / "metrics.json").read_text())["status"].startswith(
        "diverged")


def test_our_own_brackets_survive():
    r = invoke("run", "--scenario", "paper-5.2", "--set", "estimator.c0=1e9")
    assert r.exit_code == 2
    assert "allowed with supervision: [c_min, c_max] = [5.0, 50000000.0]" in r.stderr
    r = invoke("scenarios")
    assert r.exit_code == 0 and "c_bar = 5, [c_min, c_max] = [5, 5e7]" in r.stdout


def test_terminal_escapes_and_links_in_a_name_are_shown_not_acted_on(tmp_path):
    cfg = tmp_path / "e.toml"
    cfg.write_text('name = "a\\u001b[2Jb\\u0007 [link=https://evil.example]y[/link] '
                   '\\u202egnp.exe"\n[simulation]\nduration = 0.02\n')
    r = invoke("run", cfg, "--out", tmp_path / "o", "--no-plots")
    assert r.exit_code == 0, r.output
    assert "\x1b" not in r.output and "\x07" not in r.output and "\u202e" not in r.output
    shown = "a\\x1b[2Jb\\x07 [link=https://evil.example]y[/link] \\u202egnp.exe"
    assert shown in r.stderr  # the progress label
    assert shown.replace(" ", "") in "".join(r.stdout.split())  # the table's title, wrapped


def test_on_a_real_terminal_only_our_styles_are_escape_sequences(monkeypatch):
    buf = io.StringIO()
    monkeypatch.setattr(output_mod, "err", Console(file=buf, force_terminal=True,
                                                   width=200, markup=False, emoji=False))
    with pytest.raises(typer.Exit) as exc:
        output_mod.fail(["a\x1b]8;;https://x\x1b\\link [red]b[/red] :smile: \x9b2J"])
    assert exc.value.exit_code == 2
    text = buf.getvalue()
    sequences = re.findall(r"\x1b[^a-zA-Z]*[a-zA-Z]", text)
    assert all(re.fullmatch(r"\x1b\[[0-9;]*m", s) for s in sequences), sequences  # SGR only
    assert "\x9b" not in text and "]8;" not in text.replace("\\x1b]8;", "")
    assert "[red]b[/red] :smile:" in text


def test_visible_escapes_every_control_character():
    from adaptarm.cli.output import visible

    for code in [*range(0, 9), *range(11, 32), 127, *range(128, 160), 0x202E, 0x2066]:
        shown = visible(f"x{chr(code)}y")
        assert chr(code) not in shown and shown.startswith("x\\") and shown.endswith("y")
    assert visible("a\tb\nc") == "a\tb\nc"
    assert visible("a\tb\nc", one_line=True) == "a\\tb\\nc"


# ------------------------------------------------------------------ 2. mathtext

@pytest.mark.slow
def test_mathtext_in_a_name_never_loses_the_run(tmp_path):
    cfg = tmp_path / "m.toml"
    cfg.write_text('name = "$x^$"\n[simulation]\nduration = 0.02\n')
    r = invoke("run", cfg, "--out", tmp_path / "o")
    assert r.exit_code == 0, r.output
    assert (tmp_path / "o" / "run.nc").stat().st_size > 0
    assert (tmp_path / "o" / "metrics.json").stat().st_size > 0
    assert "$x^$: ok" in r.stdout


# ------------------------------------------------------------------ 3. output paths

@pytest.mark.parametrize("cmd", [["run"], ["reproduce"], ["sweep", "SWEEP"]])
@pytest.mark.parametrize("where,needle", [
    ("FILE", "is a file"), ("FILE/sub", "is a file, not a folder"),
    ("/proc/x", "cannot write there")])
def test_folder_outputs_are_checked_before_the_work(tmp_path, no_simulation, cmd, where,
                                                   needle):
    (tmp_path / "FILE").write_text("mine")
    sweep = tmp_path / "s.toml"
    sweep.write_text('base = "paper-5.2"\n')
    out = where.replace("FILE", str(tmp_path / "FILE"))
    r = invoke(*[str(sweep) if c == "SWEEP" else c for c in cmd], "--out", out)
    assert r.exit_code == 2, r.output
    assert errors(r) == [e for e in errors(r) if f"--out {out}" in e and needle in e]
    assert len(errors(r)) == 1
    assert (tmp_path / "FILE").read_text() == "mine"


def test_file_outputs_are_checked_before_the_work(tmp_path, no_simulation):
    r = invoke("laws", "--csv", tmp_path, *SHORT)
    assert r.exit_code == 2 and f"--csv {tmp_path}: is a folder" in r.stderr
    run = tmp_path / "run.nc"
    run.write_text("x")
    r = invoke("animate", run, "--out", "/proc/x.gif")
    assert r.exit_code == 2 and "--out /proc/x.gif: cannot write there" in r.stderr
    r = invoke("animate", run, "--out", tmp_path)
    assert r.exit_code == 2 and errors(r) == [
        f"error: --out {tmp_path}: is a folder; allowed: a file path, e.g. "
        f"{tmp_path / 'out.gif'}"]
    r = invoke("animate", run, "--out", tmp_path / "a.png")
    assert r.exit_code == 2 and "suffix '.png'; allowed: .gif" in r.stderr


def test_a_failed_check_leaves_no_folder_behind(tmp_path, no_simulation):
    r = invoke("run", "--out", tmp_path / "new" / "deeper", "--set", "simulation.duration=1e4",
               "--set", "sampling.t0=1e-6", "--set", "sampling.t_min=1e-6")
    assert r.exit_code == 2
    assert not (tmp_path / "new").exists()


def test_animate_reads_only_run_records(tmp_path):
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"\x89HDF\r\n garbage")
    r = invoke("animate", bad, "--out", tmp_path / "a.gif")
    assert r.exit_code == 2 and errors(r)[0].startswith(f"error: RUNS {bad}: not a readable")
    r = invoke("animate", tmp_path, "--out", tmp_path / "a.gif")
    assert r.exit_code == 2 and f"RUNS {tmp_path}: is a folder" in r.stderr


# ------------------------------------------------------------------ 4. one line per problem

def test_scheduler_garbage_is_one_line(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text('base = "paper-5.2"\n')
    r = invoke("sweep", sweep, "--out", tmp_path / "D", "--scheduler", "not-an-address")
    assert r.exit_code == 2
    assert errors(r) == ["error: --scheduler 'not-an-address': not a scheduler address; "
                         "allowed: tcp://HOST:PORT (or tls://HOST:PORT), port 1-65535"]
    assert not (tmp_path / "D").exists()


def test_a_missing_sweep_config_file_is_named(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text('config = "nope.toml"\n')
    r = invoke("sweep", sweep, "--dry-run")
    assert r.exit_code == 2
    assert errors(r) == [f"error: SWEEP {sweep}: config = {tmp_path / 'nope.toml'}: is not a "
                         "file (no such path)"]


def test_non_utf8_files_are_named(tmp_path):
    cfg = tmp_path / "latin.toml"
    cfg.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    r = invoke("run", cfg)
    assert r.exit_code == 2 and errors(r) == [
        f"error: CONFIG {cfg}: not UTF-8 text (byte 0xe9 at offset 11); allowed: a UTF-8 "
        "TOML file"]
    sweep = tmp_path / "s.toml"
    sweep.write_text('config = "latin.toml"\n')
    r = invoke("sweep", sweep, "--dry-run")
    assert r.exit_code == 2 and "latin.toml: not UTF-8 text" in r.stderr
    sweep.write_bytes(b'base = "paper-5.2"\n\xff')
    r = invoke("sweep", sweep, "--dry-run")
    assert r.exit_code == 2 and f"SWEEP {sweep}: not UTF-8 text" in r.stderr


@pytest.mark.parametrize("value,field", [
    ("[[1, 2], [3]]", "estimator.f0"), ("[[1, 0, 0, 0], [0, 1]]", "estimator.f0"),
    ("[[1, 2], [3]]", "supervisor.q_c"), ("[[1, 2], [3]]", "controller.psi")])
def test_ragged_matrices_name_the_field_and_the_shapes(value, field):
    r = invoke("run", "--scenario", "paper-5.2", "--set", f"{field}={value}")
    assert r.exit_code == 2
    (line,) = errors(r)
    assert line.startswith(f"error: {field}: ") and "allowed: " in line


def test_usage_errors_are_one_line_and_literal():
    r = invoke("animate", "x.nc", "--frames", "[/]")
    assert r.exit_code == 2
    (line,) = [ln for ln in r.stderr.splitlines() if ln.startswith("Error")]
    assert "--frames" in line
    r = invoke("run", "--\x1b[2J[red]x")
    assert r.exit_code == 2 and "\x1b" not in r.output
    (line,) = [ln for ln in r.stderr.splitlines() if ln.startswith("Error")]
    assert line == "Error: No such option: --\\x1b[2J[red]x"
    r = invoke("config", "\x1b[2Jnope")
    assert r.exit_code == 2 and "\x1b" not in r.output and "\\x1b[2Jnope" in r.stderr


def test_config_and_scenario_errors_name_their_argument(tmp_path):
    r = invoke("config", "show", "[bold]nope")
    assert r.exit_code == 2 and errors(r)[0].startswith("error: NAME: scenario '[bold]nope'")
    r = invoke("run", tmp_path)
    assert r.exit_code == 2 and errors(r) == [
        f"error: CONFIG {tmp_path}: is a folder; allowed: a TOML file"]


def test_version():
    r = invoke("--version")
    assert r.exit_code == 0 and r.stdout == f"adaptarm {adaptarm.__version__}\n"


def test_a_nested_set_table_changes_only_its_fields():
    from adaptarm.cli import load_config

    cfg = load_config(None, "paper-5.2", ["simulation={duration = 0.3}"])
    base = adaptarm.load_scenario("paper-5.2")
    assert cfg.simulation.duration == 0.3
    assert cfg.simulation.substeps == base.simulation.substeps


def test_a_link_inertia_that_is_not_a_rigid_body_is_an_error_line(tmp_path):
    """Found by the fuzz test: the Panda with m1 = 0.0625 leaves link 1's inertia about its
    centre of mass indefinite (Pinocchio refused it at run time); the config is refused,
    one line for the plant and one for its event, naming the URDF link."""
    r = invoke("run", "--scenario", "panda-payload", "--set", "robot.true_values.m1=0.0625",
               "--set", "simulation.duration=0.003", "--no-plots", "--out", tmp_path / "o")
    assert r.exit_code == 2
    lines = errors(r)
    assert [line.split(":")[1].strip() for line in lines] == [
        "robot.true_values", "robot.events.0.true_values"]
    assert all("'panda_link1'" in line and "not positive semi-definite" in line
               for line in lines)


def test_an_interrupted_sweep_says_what_is_kept_and_how_to_resume(tmp_path, monkeypatch):
    """Ctrl-C in a sweep: the KeyboardInterrupt goes on (exit 130 from the console), after
    one line saying the chunks written are kept and the same command resumes."""
    import adaptarm.sweep.runner as runner

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(runner, "run_sweep", interrupted)
    sweep = tmp_path / "s.toml"
    sweep.write_text('base = "paper-5.2"\n[[grid]]\nfield = "faults.seed"\nvalues = [1, 2]\n')
    r = CliRunner().invoke(app, ["sweep", str(sweep), "--out", str(tmp_path / "o[red]x")])
    assert isinstance(r.exception, KeyboardInterrupt) or r.exit_code in (1, 130)
    assert r.stderr.strip().splitlines()[-1] == (
        f"warning: interrupted: the chunks already written to {tmp_path / 'o[red]x'} are "
        "kept; rerun the same command to resume")

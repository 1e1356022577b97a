"""Every output folder has one writer, holds only its command's files, follows no link.

The issue's reproducers: a second writer of run, sweep, tune, compare or reproduce
refused naming the first's pid; a dead writer's lock taken over with a note (flock, and
the exclusive-creation fallback by pid and host); one policy for a folder holding other
files; planted links refused in one line; Optuna's stale journal lock and killed
writers' temporary files cleared on the resume; family names slugged into their folders.
"""

import os
import signal
import socket
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from typer.testing import CliRunner

import adaptarm.ownership as ownership
from adaptarm.cli import app
from adaptarm.fileio import is_temp
from adaptarm.ownership import LOCK, FolderError, owned
from adaptarm.tune.compare import folder_names, slug

#: A process holding a folder's lock: ownership.py loaded alone (no adaptarm import).
HOLDER = textwrap.dedent("""
    import importlib.util, pathlib, sys
    spec = importlib.util.spec_from_file_location("ownership", sys.argv[1])
    m = importlib.util.module_from_spec(spec)
    sys.modules["ownership"] = m
    spec.loader.exec_module(m)
    held = m.lock_folder(pathlib.Path(sys.argv[2]), sys.argv[3])
    print("held", flush=True)
    sys.stdin.read()
    held.release()
""")
SWEEP = 'base = "paper-5.2"\n[set]\n"simulation.duration" = 0.01\n'
TUNE = textwrap.dedent("""
    base = "paper-5.2-unsupervised"
    trials = 2
    [set]
    "simulation.duration" = 0.01
    [[search]]
    field = "estimator.c0"
    low = 1.0
    high = 1e8
    log = true
    [scenarios]
    train = 1
    holdout = 1
    [[objective]]
    metric = "ise"
""")
COMPARE = TUNE.replace("trials = 2", "trials = 1").split("[[search]]")[0] + textwrap.dedent("""
    [scenarios]
    train = 1
    holdout = 1
    [[objective]]
    metric = "ise"
    [[family]]
    name = "Constant c_0"
""")
SHORT = ["--set", "simulation.duration=0.01", "--no-plots"]


def invoke(*args):
    r = CliRunner().invoke(app, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


def errors(r) -> list[str]:
    return [line for line in r.stderr.splitlines() if line.startswith("error:")]


def command(tmp_path, name, out):
    """The command line of ``name`` writing into ``out`` (its input files made)."""
    files = {"sweep": SWEEP, "tune": TUNE, "compare": COMPARE}
    if name in files:
        (tmp_path / f"{name}.toml").write_text(files[name])
        return [name, tmp_path / f"{name}.toml", "--out", out]
    return ["run", *SHORT, "--out", out] if name == "run" else ["reproduce", "--out", out]


def hold(folder: Path, name: str = "tune"):
    """A process holding ``folder`` (created) as ``adaptarm name``, once it says so."""
    folder.mkdir(parents=True, exist_ok=True)
    proc = subprocess.Popen([sys.executable, "-c", HOLDER, ownership.__file__, str(folder),
                             name], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline() == "held\n"
    return proc


COMMANDS = ["run", "sweep", "tune", "compare", "reproduce"]


@pytest.mark.parametrize("name", COMMANDS)
def test_a_second_writer_is_refused_naming_the_first(tmp_path, name):
    out = tmp_path / "shared"
    proc = hold(out)
    try:
        r = invoke(*command(tmp_path, name, out))
    finally:
        proc.communicate("")
    assert r.exit_code == 2, r.output
    assert errors(r) == [
        f"error: --out {out}: another adaptarm command is writing into this folder "
        f"(adaptarm tune, pid {proc.pid} on host {socket.gethostname()}, since "
        + errors(r)[0].split(", since ")[1]]
    assert errors(r)[0].endswith("UTC); allowed: wait for it to end, or another folder")
    assert os.listdir(out) == []  # the holder gave it back: nothing left


def test_a_killed_writers_lock_is_taken_over_with_a_note(tmp_path):
    out = tmp_path / "o"
    proc = hold(out, "run")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert (out / LOCK).is_file()  # left by the killed holder, its flock gone with it
    r = invoke(*command(tmp_path, "run", out))
    assert r.exit_code == 0, r.output
    assert (f"warning: --out {out}: taken over from adaptarm run, pid {proc.pid} on host "
            f"{socket.gethostname()}, since ") in r.stderr
    assert "which is no longer running (killed?)\n" in r.stderr
    assert sorted(os.listdir(out)) == ["metrics.json", "run.nc"]


def test_without_flock_a_holder_is_dead_when_its_pid_is_gone(tmp_path, monkeypatch):
    monkeypatch.setattr(ownership, "fcntl", None)  # Windows, or flock refused
    out = tmp_path / "o"
    with owned(out, "run"):
        with pytest.raises(FolderError, match=f"pid {os.getpid()} on host"):
            ownership.lock_folder(out, "sweep")
    assert os.listdir(out) == []
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    host = socket.gethostname()
    for pid, where, taken in ((gone.pid, host, True), (os.getpid(), host, False),
                              (gone.pid, "elsewhere", False)):
        (out / LOCK).write_text(f'{{"pid": {pid}, "host": "{where}", "command": "x"}}\n')
        if taken:
            ownership.lock_folder(out, "run").release()
            assert os.listdir(out) == []
        else:
            with pytest.raises(FolderError, match=f"pid {pid} on host {where}"):
                ownership.lock_folder(out, "run")


@pytest.mark.parametrize("name", COMMANDS)
def test_one_policy_for_a_folder_holding_other_files(tmp_path, name):
    whose = ownership.KINDS[name].whose
    out = tmp_path / "o"
    out.mkdir()
    (out / "thesis.tex").write_text("mine")
    r = invoke(*command(tmp_path, name, out))
    assert r.exit_code == 2 and errors(r) == [
        f"error: --out {out}: holds files that are not {whose} (thesis.tex); allowed: a "
        f"new or empty folder, or {whose} folder ({ownership.KINDS[name].again})"]
    (out / "thesis.tex").unlink()
    other = "sweep.json" if name != "sweep" else "tune.json"
    (out / other).write_text("{}")
    (out / "runs").mkdir()  # a reproduction's mark, and a sweep's --keep records
    (out / ownership.KINDS[name].marks[0]).mkdir(exist_ok=True)  # even with its own mark
    r = invoke(*command(tmp_path, name, out))
    assert r.exit_code == 2 and f"--out {out}: holds a {'tune' if name == 'sweep' else 'sweep'}" \
        f"'s results ({other})" in errors(r)[0]
    assert other in os.listdir(out) and LOCK not in os.listdir(out)


@pytest.mark.parametrize("name,planted", [
    ("run", "run.nc"), ("sweep", "metrics.parquet"), ("sweep", "parts"),
    ("tune", "study.journal"), ("tune", "evaluations.jsonl"), ("compare", "families"),
    ("reproduce", "runs"), ("run", LOCK)])
def test_a_planted_link_is_refused_in_one_line(tmp_path, name, planted):
    victim = tmp_path / "victim"
    victim.mkdir() if planted in ("parts", "families", "runs") else victim.write_text("")
    out = tmp_path / "o"
    out.mkdir()
    (out / planted).symlink_to(victim)
    r = invoke(*command(tmp_path, name, out))
    assert r.exit_code == 2 and errors(r) == [
        f"error: --out {out}: {planted} -> {victim}: a symbolic link in an output folder "
        "(never followed); allowed: remove it, or another folder"]
    assert (victim.is_dir() and not any(victim.iterdir())) or victim.read_text() == ""


def tune_folder(tmp_path, monkeypatch) -> Path:
    """A finished tiny tune in ``tmp_path/t`` (relative --out, as in the README)."""
    monkeypatch.chdir(tmp_path)
    r = invoke(*command(tmp_path, "tune", "t"))
    assert r.exit_code == 0, r.output
    return Path("t")


def test_a_journal_link_planted_in_a_tune_folder_is_never_followed(tmp_path, monkeypatch):
    out = tune_folder(tmp_path, monkeypatch)
    (tmp_path / "empty").write_text("")
    journal = (out / "study.journal").read_bytes()
    (out / "study.journal").unlink()
    (out / "study.journal").symlink_to(tmp_path / "empty")
    r = invoke(*command(tmp_path, "tune", out))
    assert r.exit_code == 2 and "study.journal -> " in errors(r)[0]
    assert (tmp_path / "empty").read_text() == ""  # nothing appended, nothing cut
    (out / "study.journal").unlink()
    (out / "study.journal").write_bytes(journal)


def test_a_resume_clears_a_stale_optuna_lock_and_killed_writers_temps(tmp_path, monkeypatch):
    out = tune_folder(tmp_path, monkeypatch)
    # what kill -9 of an older adaptarm left: Optuna's symlink lock (relative, dangling
    # from the working directory), its renamed lock, temporary files of the outputs
    (out / "study.journal.lock").symlink_to(out / "study.journal")
    (out / "study.journal.lock2d1f.rename").symlink_to(out / "study.journal")
    debris = [".trials.parquet.abcd1234.tmp.parquet", ".adaptarm-tmp-best.toml.x1y2z3w4.toml",
              ".history.png.k_9s8d7f.tmp.png"]
    for name in debris:
        (out / name).write_bytes(b"half")
    before = sorted(os.listdir(out))
    r = invoke(*command(tmp_path, "tune", out))
    assert r.exit_code == 0, r.output
    assert "0 trials computed now" in r.stdout
    assert (f"warning: --out {out}: removed study.journal.lock, the journal lock a killed "
            "tune of an older adaptarm left (it made the resume wait for ever)") in r.stderr
    left = sorted(os.listdir(out))
    assert left == [n for n in before if n not in debris and "lock" not in n]
    assert not any(is_temp(n) for n in left)


def test_family_names_are_slugged_into_their_own_folders():
    assert [slug(n) for n in ("constant c_0", "Slotine-Li", "A B", " x.. ", "..")] == [
        "constant-c-0", "slotine-li", "a-b", "x", ""]
    assert folder_names(["A", "b c"]) == ["a", "b-c"]
    with pytest.raises(ValueError, match=r"family\[1\].name 'a-b': its folder families/a-b "
                                         r"is also family\[0\]'s \('A B'\)"):
        folder_names(["A B", "a-b"])
    for bad in (".", "..", "", "__"):
        with pytest.raises(ValueError, match=r"family\[0\].name .*names no folder"):
            folder_names([bad])


@pytest.mark.parametrize("names,needle", [
    (["A B", "a-b"], "family[1].name 'a-b': its folder families/a-b is also family[0]'s"),
    (["ok", ".."], "family[1].name '..': names no folder"),
    # a label of the figures and compare.md: matplotlib warned with the raw ESC byte
    (["ok", "x\\u001b[31m"], "family[1].name 'x\\x1b[31m': holds a control character; "
                              "allowed: printable text"),
    (["ab\\u0000"], "family[0].name 'ab\\x00': holds a control character")])
def test_compare_refuses_family_names_sharing_or_leaving_their_folder(tmp_path, names, needle):
    text = COMPARE.split("[[family]]")[0] + "".join(
        f'[[family]]\nname = "{n}"\n' for n in names)
    (tmp_path / "c.toml").write_text(text)
    r = invoke("compare", tmp_path / "c.toml", "--out", tmp_path / "o")
    assert r.exit_code == 2 and len(errors(r)) == 1 and needle in errors(r)[0]
    assert not (tmp_path / "o").exists()

"""The system refusing, at the command line: a full disk, a read-only folder, standard
streams closed, full or broken. Each is one line (exit 2) naming the path, the reason
and what was kept; nothing written before is damaged; never a traceback."""

import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from faults import (
    Switch,
    close_quietly,
    full_disk,
    invoke_on,
    read_only,
    refused_case,
    stream_of,
)
from typer.testing import CliRunner

import adaptarm
from adaptarm.cli import app
from adaptarm.fileio import is_temp

SHORT = ["--set", "simulation.duration=0.02"]
SRC = str(Path(adaptarm.__file__).resolve().parents[1])


def invoke(*args):
    r = CliRunner().invoke(app, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


def errors(r) -> list[str]:
    return [line for line in r.stderr.splitlines() if line.startswith("error:")]


def no_temps(folder: Path) -> bool:
    return not any(is_temp(p) for p in folder.rglob("*"))


def earlier_run(out: Path) -> dict:
    """A folder holding an earlier run's files, to see that nothing of them is damaged."""
    out.mkdir(parents=True, exist_ok=True)
    files = {"run.nc": b"the earlier record", "metrics.json": b'{"ise": 1.0}'}
    for name, data in files.items():
        (out / name).write_bytes(data)
    return files


# ------------------------------------------------------------------ run

def test_run_on_a_full_disk_at_the_record_is_one_line_and_the_folder_intact(tmp_path,
                                                                         monkeypatch):
    out = tmp_path / "o"
    before = earlier_run(out)
    full_disk(monkeypatch)
    r = invoke("run", "--scenario", "paper-5.2", *SHORT, "--out", out, "--no-plots")
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    assert line.startswith(f"error: --out {out}: cannot write {out / 'run.nc'} (the NetCDF "
                           "library could not write it (NetCDF: HDF error; ")
    assert line.endswith("); nothing of this run is written; the files there before, if "
                         "any, are untouched")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_run_on_a_full_disk_at_the_metrics_says_the_record_is_written(tmp_path, monkeypatch):
    out = tmp_path / "o"
    earlier_run(out)
    switch = Switch()
    real = adaptarm.SimulationResult.to_dataset

    def then_full(self):  # the record is written, the disk is full after it
        ds = real(self)
        switch.on()
        return ds

    monkeypatch.setattr(adaptarm.SimulationResult, "to_dataset", then_full)
    full_disk(monkeypatch, switch, netcdf=False)
    r = invoke("run", "--scenario", "paper-5.2", *SHORT, "--out", out, "--no-plots")
    assert r.exit_code == 2, r.output
    assert errors(r) == [f"error: --out {out}: cannot write {out / 'metrics.json'} (No space "
                         "left on device: the disk is full); "
                         f"{out / 'run.nc'} is this run's record; {out / 'metrics.json'} is "
                         "not written (one there is an earlier run's, untouched)"]
    assert (out / "metrics.json").read_bytes() == b'{"ise": 1.0}'
    assert adaptarm.SimulationResult.load(out / "run.nc").metrics["n_samples"] > 10
    assert no_temps(out)


def test_run_whose_plots_meet_a_full_disk_shows_its_table_then_one_line(tmp_path,
                                                                        monkeypatch):
    out = tmp_path / "o"
    switch = Switch()
    import adaptarm.fileio as fileio

    real = fileio.save_figures

    def full_for_plots(*a, **k):
        switch.on()
        return real(*a, **k)

    monkeypatch.setattr(fileio, "save_figures", full_for_plots)
    full_disk(monkeypatch, switch)
    r = invoke("run", "--scenario", "paper-5.2", *SHORT, "--out", out)
    assert r.exit_code == 2, r.output
    assert "paper-5.2: ok" in r.stdout  # the result is shown
    (line,) = errors(r)
    assert line.startswith(f"error: --out {out}: cannot write {out}/") and ".png (No space" \
        in line and line.endswith(f"{out / 'run.nc'} and {out / 'metrics.json'} are written; "
                                  "the plots are not all")
    assert json.loads((out / "metrics.json").read_text())["status"] == "ok"
    assert no_temps(out)


def test_laws_csv_into_a_folder_made_read_only_mid_work(tmp_path, monkeypatch):
    import adaptarm.experiments.laws as laws

    (tmp_path / "ro").mkdir()
    csv = tmp_path / "ro" / "laws.csv"
    csv.write_text("the earlier table")
    real = laws.compare_laws
    with read_only(tmp_path / "ro", Switch()) as ro:
        def then_read_only(*a, **k):
            rows = real(*a, **k)
            ro.on()
            return rows

        monkeypatch.setattr(laws, "compare_laws", then_read_only)
        r = invoke("laws", *SHORT, "--set", "simulation.duration=0.003", "--csv", csv)
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    reason = "Read-only file system" if ro.how == "stub" else "Permission denied"
    assert line.startswith(f"error: --csv {csv}: cannot write {csv} ({reason}")
    assert line.endswith("; the file there before, if any, is untouched")
    assert csv.read_text() == "the earlier table" and no_temps(tmp_path)


# ------------------------------------------------------------------ sweep, tune, compare

def test_a_sweep_on_a_full_disk_keeps_its_chunks_and_resumes(tmp_path, monkeypatch):
    spec = tmp_path / "s.toml"
    spec.write_text('base = "paper-5.2"\nchunk = 1\n[set]\n"simulation.duration" = 0.01\n'
                    '[[grid]]\nfield = "supervisor.n1"\nvalues = [0, 1, 2]\n')
    out = tmp_path / "o"
    import adaptarm.sweep.runner as runner

    switch, real = Switch(), runner._landed
    landed = []

    def land(out_, ci, df, digest):
        if landed:
            switch.on()
        real(out_, ci, df, digest)
        landed.append(ci)

    monkeypatch.setattr(runner, "_landed", land)
    full_disk(monkeypatch, switch)
    r = invoke("sweep", spec, "--out", out)
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    assert line.startswith(f"error: --out {out}: cannot write {out / 'parts'}/chunk-")
    assert line.endswith("(No space left on device: the disk is full); the chunks already "
                         "written are kept: rerun the same command to resume")
    monkeypatch.undo()
    assert len(list((out / "parts").glob("chunk-*.parquet"))) == 1 and no_temps(out)
    r = invoke("sweep", spec, "--out", out)
    assert r.exit_code == 0, r.output
    assert len(pd.read_parquet(out / "metrics.parquet")) == 3


TUNE = """base = "paper-5.2-unsupervised"
seed = 3
trials = 4
[set]
"simulation.duration" = 0.02
[[search]]
field = "estimator.c0"
low = 1.0
high = 1e8
log = true
[scenarios]
train = 2
holdout = 1
[[objective]]
metric = "ise"
"""


def _study(out: Path) -> list:
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    st = optuna.load_study(study_name="adaptarm-tune", storage=JournalStorage(
        JournalFileBackend(str(out / "study.journal"))))
    return [(t.number, t.params, t.values) for t in st.trials]


def _after_first_trial(monkeypatch, switch: Switch) -> None:
    """Turn ``switch`` on once the search has stored its first trial."""
    from adaptarm.tune.study import Evaluator

    real, calls = Evaluator.run, []

    def run(self, *a, **k):
        rows = real(self, *a, **k)
        calls.append(1)
        if len(calls) == 2:
            switch.on()
        return rows

    monkeypatch.setattr(Evaluator, "run", run)


@pytest.mark.parametrize("fault", ["full disk", "read-only folder"])
def test_tune_mid_study_is_one_line_the_study_kept_and_resumed(tmp_path, monkeypatch, fault):
    spec = tmp_path / "t.toml"
    spec.write_text(TUNE)
    out = tmp_path / "o"
    out.mkdir()
    switch = Switch()
    _after_first_trial(monkeypatch, switch)
    if fault == "full disk":
        full_disk(monkeypatch, switch)
        r = invoke("tune", spec, "--out", out)
        reason = "No space left on device: the disk is full"
    else:
        with read_only(out, switch) as ro:
            r = invoke("tune", spec, "--out", out)
        reason = "Read-only file system" if ro.how == "stub" else "Permission denied"
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    assert line.startswith(f"error: --out {out}: cannot write {out / 'study.journal'} "
                           f"({reason}")
    assert line.endswith("; the trials already stored there are kept: rerun the same "
                         "command to resume")
    monkeypatch.undo()
    kept = _study(out)  # the first trial; on a full disk the second's line too (its
    assert len(kept) == (1 if fault != "full disk" else 2)  # fsync failed after the write)
    r = invoke("tune", spec, "--out", out)
    assert r.exit_code == 0, r.output
    assert f"{4 - len(kept)} trials computed now" in r.stdout
    assert invoke("tune", spec, "--out", tmp_path / "straight").exit_code == 0
    assert _study(out) == _study(tmp_path / "straight")


def test_compare_on_a_full_disk_is_one_line(tmp_path, monkeypatch):
    spec = tmp_path / "c.toml"
    head, tail = TUNE.split("[[search]]")
    search, rest = tail.split("[scenarios]")
    spec.write_text(head + '[scenarios]' + rest + '[[family]]\nname = "adaptive"\n'
                    '[[family.search]]' + search)
    out = tmp_path / "o"
    switch = Switch()
    _after_first_trial(monkeypatch, switch)
    full_disk(monkeypatch, switch)
    r = invoke("compare", spec, "--out", out, "--trials", "2")
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    assert line.startswith(f"error: --out {out}: cannot write {out}/families/adaptive/")
    assert line.endswith("the families' trials already stored are kept: rerun the same "
                         "command to resume")


# ------------------------------------------------------------------ standard streams

@pytest.mark.parametrize("stdout,shown", [
    ("closed", "error: standard output is closed; "),
    ("full", "error: standard output (/dev/full): cannot write (No space left on "
             "device: the disk is full); "),
    ("pipe", "error: standard output (a pipe): cannot write (Broken pipe: the reader went "
             "away); ")])
def test_a_refused_standard_output_is_one_line_and_the_work_is_done(tmp_path, stdout, shown):
    stream = stream_of(stdout)
    err = io.StringIO()
    try:
        code = invoke_on(app, ["run", "--scenario", "paper-5.2", *SHORT, "--out",
                               str(tmp_path / "o"), "--no-plots"], stream, err)
    finally:
        close_quietly(stream)
    assert code == 2
    lines = [ln for ln in err.getvalue().splitlines() if ln.startswith("error:")]
    assert lines == [shown + "the command's report was not printed (its files, if any, "
                             "are written)"]
    assert adaptarm.SimulationResult.load(tmp_path / "o" / "run.nc").status == "ok"


@pytest.mark.parametrize("stderr", ["closed", "full"])
def test_a_refused_standard_error_changes_only_what_is_said(stderr):
    stream, out = stream_of(stderr), io.StringIO()
    try:
        assert invoke_on(app, ["run", "--scenario", "nope"], out, stream) == 2
        assert invoke_on(app, ["config", "show", "paper-5.2"], out, stream) == 0
    finally:
        close_quietly(stream)
    assert out.getvalue().startswith("# adaptarm ")


def test_closed_and_full_streams_of_a_real_process():
    """``adaptarm --version >&-``, ``2>&-``, ``>/dev/full``: the descriptors as a shell
    leaves them (a closed one is opened on /dev/null before anything can take its number),
    and the interpreter's last flush of a refused stream quiet."""
    env = {**os.environ, "PYTHONPATH": SRC}
    cmd = [sys.executable, "-m", "adaptarm", "--version"]

    def closing(fd):
        return lambda: os.close(fd)

    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                       env=env, preexec_fn=closing(1), timeout=60)
    assert r.returncode == 2 and r.stderr.startswith("error: standard output is closed;")
    assert len(r.stderr.splitlines()) == 1
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, preexec_fn=closing(2),
                       timeout=60)
    assert r.returncode == 0 and r.stdout.startswith("adaptarm ") and r.stderr == ""
    with open("/dev/full", "w") as full:
        r = subprocess.run(cmd, stdout=full, stderr=subprocess.PIPE, text=True, env=env,
                           timeout=60)
    assert r.returncode == 2 and r.stderr.splitlines() == [
        "error: standard output (/dev/full): cannot write (No space left on device: the "
        "disk is full); the command's report was not printed (its files, if any, are "
        "written)"]


# ------------------------------------------------------------------ every class, once each

@pytest.fixture(scope="module")
def record(tmp_path_factory):
    out = tmp_path_factory.mktemp("record")
    adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 0.01})).save(out, plots=False)
    return out / "run.nc"


#: Each fault class and each writing command at least once (tests/test_cli_fuzz.py draws
#: many more: command, fault and the moment it starts).
SAMPLE = [("run", "ENOSPC", 0), ("run", "netcdf", 0), ("run", "read-only", 3),
          ("laws", "read-only", 0), ("laws", "EIO", 0), ("sweep", "ENOSPC", 2),
          ("sweep", "EDQUOT", 1), ("animate", "read-only", 0), ("tune", "read-only", 6),
          ("tune", "ENOSPC", 4), ("config", "stdout full", 0),
          ("scenarios", "stdout closed", 0), ("run", "stdout pipe", 0),
          ("sweep", "stderr closed", 0), ("tune", "stderr full", 0)]


@pytest.mark.parametrize("which,fault,after", SAMPLE)
def test_every_class_of_refusal_is_a_clear_exit(tmp_path, record, which, fault, after):
    code, _, said = refused_case(app, which, fault, after, tmp_path / "case", record)
    if not fault.startswith("stderr"):
        assert code == 2, said


@pytest.mark.slow
def test_a_real_write_limit_on_the_record_is_one_line(tmp_path):
    """No stub: the process may write files of 100 kB at most (RLIMIT_FSIZE, as a disk
    with 100 kB left), so the NetCDF library really fails on the record."""
    import resource
    import signal

    def limited():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a refused write, not a kill
        resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, 100_000))

    out = tmp_path / "o"
    earlier_run(out)
    r = subprocess.run([sys.executable, "-m", "adaptarm", "run", "--scenario", "paper-5.2",
                        "--set", "simulation.duration=1.0", "--no-plots", "--out", str(out)],
                       capture_output=True, text=True, preexec_fn=limited, timeout=300,
                       env={**os.environ, "PYTHONPATH": SRC})
    assert r.returncode == 2, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert lines[0].startswith(f"error: --out {out}: cannot write {out / 'run.nc'} (the "
                               "NetCDF library could not write it (NetCDF: HDF error; ")
    assert (out / "run.nc").read_bytes() == b"the earlier record" and no_temps(out)


@pytest.mark.parametrize("code,status,err", [(3, 3, ""), (None, 0, ""), ("a message", 1,
                                                                            "a message")])
def test_the_command_ends_after_what_the_interpreter_s_exit_runs(tmp_path, code, status, err):
    """``adaptarm.cli.main`` ends the process with ``os._exit`` (no teardown of the
    interpreter): what an exit runs still runs first, in its order, and nothing
    buffered is lost."""
    script = f'''
import atexit, sys, threading, time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
out = Path({str(tmp_path)!r})
atexit.register(lambda: (out / "atexit").write_text(
    "after the thread" if (out / "thread").exists() else "before the thread"))
def late():
    time.sleep(0.3)
    (out / "thread").write_text("joined")
threading.Thread(target=late).start()
pool = ThreadPoolExecutor(1)
pool.submit(lambda: (time.sleep(0.2), (out / "task").write_text("done")))
sys.stdout.write("no newline, still buffered")
from adaptarm.cli import _end
_end({code!r})
'''
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == status, r.stderr
    assert r.stdout == "no newline, still buffered" and r.stderr.strip() == err
    assert (tmp_path / "thread").read_text() == "joined"
    assert (tmp_path / "task").read_text() == "done"
    assert (tmp_path / "atexit").read_text() == "after the thread"

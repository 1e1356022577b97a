"""Issue 17's sweep reproducers: specs validated in full, huge grids lazily, files that a
kill or a planted link cannot corrupt, Dask failures, the dry run's estimate."""

import json
import os
import threading
import time
import tracemalloc
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from adaptarm.cli import app
from adaptarm.fileio import claim, is_temp
from adaptarm.metrics import TIMING
from adaptarm.sweep import load_spec, run_sweep, run_values
from adaptarm.sweep import runner as runner_mod

HEAD = 'base = "paper-5.2"\nchunk = 2\n[set]\n"simulation.duration" = 0.02\n'
GRID = '[[grid]]\nfield = "supervisor.n1"\nvalues = [0, 2]\n'


def sweep_file(tmp_path, body, name="s.toml"):
    p = tmp_path / name
    p.write_text(HEAD + body)
    return p


def invoke(*args):
    r = CliRunner().invoke(app, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


def refused(tmp_path, body) -> list[str]:
    r = invoke("sweep", sweep_file(tmp_path, body), "--dry-run")
    assert r.exit_code == 2, r.output
    return [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]


# ------------------------------------------------------------------ validated at load time

def test_an_invalid_grid_value_fails_the_dry_run_naming_field_and_reason(tmp_path):
    (line,) = refused(tmp_path, '[[grid]]\nfield = "sampling.law"\nvalues = ["law2", "law44"]\n')
    assert "grid.0 (sampling.law): value 'law44' at values[1]: sampling.law: Input should be" \
        in line


@pytest.mark.parametrize("axis,needle", [
    ("values = []", "values = [] holds no value"),
    ("range = [5, 0, 1]", "holds no value (stop < start)"),
    ("range = [0, 1, 0]", "step > 0"),
    ("range = [0, 1e300, 1e-300]", "holds more than")])
def test_empty_or_endless_axes_are_refused(tmp_path, axis, needle):
    (line,) = refused(tmp_path, f'[[grid]]\nfield = "supervisor.n1"\n{axis}\n')
    assert "grid.0" in line and needle in line


@pytest.mark.parametrize("body,places", [
    (GRID + GRID, ("grid.1.field", "grid.0.field")),
    (GRID + '[[random]]\nfield = "supervisor.n1"\ndist = "uniform"\nlow = 0\nhigh = 3\n',
     ("random.0.field", "grid.0.field")),
    ('"supervisor.n1" = 3\n' + GRID, ("grid.0.field", "set.'supervisor.n1'")),
    ('[[grid]]\nfield = "robot.events.0.time"\nvalues = [1]\n[[grid]]\nfield = '
     '"robot.events.00.time"\nvalues = [2]\n', ("grid.1.field", "grid.0.field")),
    ('[[grid]]\nfield = "simulation"\nvalues = [{duration = 1}]\n',
     ("grid.0.field", "set.'simulation.duration'"))])
def test_a_field_in_two_places_names_both(tmp_path, body, places):
    (line, *_) = refused(tmp_path, body)
    assert all(p in line for p in places), line
    assert "one place only" in line


def test_values_each_validated_even_when_coupled(tmp_path):
    """c0 = 3 is refused by the base (c_min 5) but valid with c_min = 1: accepted, and the
    one invalid combination records why."""
    spec = sweep_file(tmp_path, '[[grid]]\nfield = "estimator.c0"\nvalues = [1e6, 3.0]\n'
                                '[[grid]]\nfield = "supervisor.c_min"\nvalues = [1.0, 5.0]\n')
    df = run_sweep(spec, tmp_path / "o")["table"]
    bad = df[df["status"] != "ok"]
    assert list(bad["run_id"]) == [3]
    assert bad["status"].iloc[0] == ("invalid: estimator.c0: 3.0; allowed with supervision: "
                                     "[c_min, c_max] = [5.0, 50000000.0]")
    lines = refused(tmp_path, '[[grid]]\nfield = "estimator.c0"\nvalues = [1e6, 1e9]\n'
                              '[[grid]]\nfield = "supervisor.c_min"\nvalues = [1.0, 5.0]\n')
    assert len(lines) == 1 and "value 1000000000.0 at values[1]" in lines[0]


def test_random_axes_are_validated_at_their_bounds_and_inside(tmp_path):
    (line,) = refused(tmp_path, '[[random]]\nfield = "estimator.lam"\ndist = "uniform"\n'
                                'low = 0.5\nhigh = 1.5\n')
    assert "random.0 (estimator.lam): high = 1.5" in line
    (line,) = refused(tmp_path, '[[random]]\nfield = "supervisor.n1"\ndist = "uniform"\n'
                                'low = 0\nhigh = 10\n')
    assert "random.0 (supervisor.n1): a draw = 7.07" in line  # an int field: floats drawn


def test_bad_keep_is_refused_before_any_run(tmp_path):
    spec = sweep_file(tmp_path, GRID)
    for keep in ("best", "best:0", "worst:3", "best:-1", "best:x"):
        r = invoke("sweep", spec, "--out", tmp_path / "o", "--keep", keep)
        assert r.exit_code == 2 and f"--keep {keep!r}" in r.stderr
    assert not (tmp_path / "o").exists()


def test_numeric_api_arguments_are_checked():
    from adaptarm.sweep.calibrate import estimate
    from adaptarm.sweep.runner import check_cluster_options, parse_keep

    for bad in (0, 257, 2.0, True, "2"):
        with pytest.raises(ValueError, match="dask_local"):
            check_cluster_options(None, bad)
    with pytest.raises(ValueError, match="--keep"):
        parse_keep("best:10000001")
    spec, text, base = load_spec(Path(__file__).parent.parent / "examples" / "sweep_n1_n2.toml")
    with pytest.raises(ValueError, match="run_id"):
        run_values(spec, spec.n_runs)
    with pytest.raises(ValueError, match="workers"):
        estimate(spec, text, base, workers=0)
    with pytest.raises(ValueError, match="budget_s"):
        estimate(spec, text, base, budget_s=0)


# ------------------------------------------------------------------ huge sweeps

@pytest.mark.slow
@pytest.mark.serial
def test_a_billion_point_grid_is_never_materialized(tmp_path):
    body = "".join(f'[[grid]]\nfield = "{f}"\nrange = [{a}, {a + 999}, 1]\n' for f, a in
                   (("sampling.c", 1), ("faults.seed", 0), ("supervisor.rho0", 0)))
    tracemalloc.start()
    t0 = time.perf_counter()
    spec, _, _ = load_spec(sweep_file(tmp_path, body))
    load_s = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert spec.n_runs == 10**9 and load_s < 20 and peak < 50 * 2**20
    t0 = time.perf_counter()
    ends = [run_values(spec, i) for i in (0, 10**9 - 1)] + [
        run_values(spec, i) for i in range(10**9 - 1000, 10**9)]
    assert (time.perf_counter() - t0) / 1002 < 1e-3  # O(1) a run, wherever it is
    assert ends[0] == {"sampling.c": 1, "faults.seed": 0, "supervisor.rho0": 0}
    assert ends[1] == {"sampling.c": 1000, "faults.seed": 999, "supervisor.rho0": 999}
    big = sweep_file(tmp_path, '[[grid]]\nfield = "sampling.c"\nrange = [1, 1e9, 1]\n', "b.toml")
    spec, _, _ = load_spec(big)
    assert spec.n_runs == 10**9 and run_values(spec, 10**9 - 1) == {"sampling.c": 10**9}


def test_run_values_match_the_materialized_product(tmp_path):
    import itertools

    spec, _, _ = load_spec(sweep_file(tmp_path,
                                      '[[grid]]\nfield = "supervisor.n1"\nrange = [0, 6, 3]\n'
                                      '[[grid]]\nfield = "sampling.c"\nrange = [0.5, 1.5, 0.25]\n'
                                      '[[grid]]\nfield = "sampling.law"\n'
                                      'values = ["law1", "law2"]\n'))
    product = list(itertools.product(*(a.points() for a in spec.grid)))
    assert [tuple(run_values(spec, i).values()) for i in range(spec.n_runs)] == product
    assert spec.grid[0].points() == [0, 3, 6] and spec.grid[1].points()[-1] == 1.5


# ------------------------------------------------------------------ files

def test_sweep_json_empty_or_corrupt_is_a_clear_error(tmp_path):
    spec = sweep_file(tmp_path, GRID)
    out = tmp_path / "o"
    run_sweep(spec, out)
    for content in (b"", b"{not json", b'["a list"]', b"\xff\xfe"):
        (out / "sweep.json").write_bytes(content)
        r = invoke("sweep", spec, "--out", out)
        assert r.exit_code == 2, r.output
        (line,) = [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]
        assert f"--out {out}: " in line and "sweep.json" in line


def test_a_corrupt_chunk_is_computed_again(tmp_path):
    spec = sweep_file(tmp_path, GRID + '[[grid]]\nfield = "sampling.law"\n'
                                       'values = ["law1", "law2"]\n')
    out = tmp_path / "o"
    clean = run_sweep(spec, out)["table"].drop(columns=list(TIMING))
    parts = sorted((out / "parts").glob("chunk-*"))
    parts[0].write_bytes(b"")
    parts[1].write_bytes(parts[1].read_bytes()[:40])
    r = invoke("sweep", spec, "--out", out)
    assert r.exit_code == 0, r.output
    assert r.stderr.count("computing chunk") == 2
    again = pd.read_parquet(out / "metrics.parquet").drop(columns=list(TIMING))
    pd.testing.assert_frame_equal(again, clean)


def test_planted_symlinks_are_refused_never_followed(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    spec = sweep_file(tmp_path, GRID)
    out = tmp_path / "o"
    (out / "parts").mkdir(parents=True)
    for name in ("metrics.parquet", "parts/chunk-00000.parquet"):
        (out / name).symlink_to(victim)
    with pytest.raises(ValueError, match="a symbolic link"):  # a new folder
        run_sweep(spec, out)
    (out / "metrics.parquet").unlink()
    (out / "parts" / "chunk-00000.parquet").unlink()
    run_sweep(spec, out)
    for name in ("metrics.parquet", "parts/chunk-00000.parquet"):  # a sweep's folder
        (out / name).unlink()
        (out / name).symlink_to(victim)
    r = invoke("sweep", spec, "--out", out)
    assert r.exit_code == 2, r.output
    (line,) = [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]
    assert line == (f"error: --out {out}: metrics.parquet -> {victim}, "
                    f"parts/chunk-00000.parquet -> {victim}: a symbolic link in an output "
                    "folder (never followed); allowed: remove it, or another folder")
    for name in ("metrics.parquet", "parts/chunk-00000.parquet"):
        (out / name).unlink()
    (out / "parts" / ".chunk-00001.parquet.abcdefgh.tmp.parquet").symlink_to(victim)
    r = invoke("sweep", spec, "--out", out)  # a killed writer's temporary name: removed
    assert r.exit_code == 0, r.output
    assert victim.read_text() == "precious"
    assert not (out / "metrics.parquet").is_symlink()
    assert not any(is_temp(p) for p in (out / "parts").iterdir())
    assert len(pd.read_parquet(out / "metrics.parquet")) == 2


def test_two_sweeps_started_at_once_cannot_both_claim_a_folder(tmp_path):
    specs = [sweep_file(tmp_path, GRID + f'[[grid]]\nfield = "sampling.c"\nvalues = [{c}]\n',
                        f"s{c}.toml") for c in (1, 2, 3, 4)]
    out = tmp_path / "shared"
    results = []

    def go(spec):
        try:
            run_sweep(spec, out)
            results.append("ok")
        except ValueError as exc:
            results.append(exc.args[0][0])

    threads = [threading.Thread(target=go, args=(s,)) for s in specs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results.count("ok") == 1, results
    assert all("another adaptarm command is writing into this folder (adaptarm sweep, "
               f"pid {os.getpid()} " in r or "different sweep file" in r
               for r in results if r != "ok")
    meta = json.loads((out / "sweep.json").read_text())
    winner = [s for s in specs if s.read_text() == meta["sweep"]]
    assert len(winner) == 1


def test_claim_is_exclusive_under_a_race(tmp_path):
    wins = []
    threads = [threading.Thread(target=lambda i=i: wins.append(
        (i, claim(tmp_path / "sweep.json", f'{{"i": {i}}}'.encode())))) for i in range(16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    winners = [i for i, won in wins if won]
    assert len(winners) == 1
    assert json.loads((tmp_path / "sweep.json").read_text()) == {"i": winners[0]}
    assert sorted(os.listdir(tmp_path)) == ["sweep.json"]


@pytest.mark.parametrize("lock", [".adaptarm.lock", ".adaptarm-sweep.lock"])
def test_a_planted_lock_link_is_refused_not_followed(tmp_path, lock):
    victim = tmp_path / "victim"
    victim.write_text("precious")
    spec = sweep_file(tmp_path, GRID)
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / lock).symlink_to(victim)
    r = invoke("sweep", spec, "--out", tmp_path / "o")
    assert r.exit_code == 2 and f"{lock} -> {victim}: a symbolic link" in r.stderr
    assert victim.read_text() == "precious"


def test_a_foreign_folder_is_not_taken(tmp_path):
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "thesis.tex").write_text("mine")
    r = invoke("sweep", sweep_file(tmp_path, GRID), "--out", tmp_path / "o")
    assert r.exit_code == 2 and "holds files that are not a sweep's (thesis.tex)" in r.stderr


# ------------------------------------------------------------------ failures and plots

def test_a_failing_chunk_is_recorded_the_sweep_goes_on_exit_4(tmp_path, monkeypatch):
    real = runner_mod.run_chunk

    def flaky(text, base, ids, *a):
        if 1 in ids:
            raise MemoryError("out of memory in a test")
        return real(text, base, ids, *a)

    monkeypatch.setattr(runner_mod, "run_chunk", flaky)
    spec = sweep_file(tmp_path, GRID + '[[grid]]\nfield = "sampling.c"\nvalues = [1, 2]\n')
    r = invoke("sweep", spec, "--out", tmp_path / "o")
    assert r.exit_code == 4, r.output
    df = pd.read_parquet(tmp_path / "o" / "metrics.parquet")
    assert list(df["run_id"]) == [0, 1, 2, 3]
    assert list(df["status"]) == ["failed: MemoryError: out of memory in a test"] * 2 + ["ok"] * 2
    monkeypatch.setattr(runner_mod, "run_chunk", real)
    r = invoke("sweep", spec, "--out", tmp_path / "o")  # rerun: the failed chunk retried
    assert r.exit_code == 0, r.output
    df = pd.read_parquet(tmp_path / "o" / "metrics.parquet")
    assert list(df["status"]) == ["ok"] * 4
    assert not list((tmp_path / "o" / "parts").glob("failed-*"))


def test_sweep_plot_on_three_axes(tmp_path):
    spec = sweep_file(tmp_path, GRID + '[[grid]]\nfield = "sampling.c"\nvalues = [1, 2]\n'
                                       '[[grid]]\nfield = "name"\nvalues = ["$x^$", "a_b$"]\n')
    out = tmp_path / "o"
    run_sweep(spec, out)
    r = invoke("sweep-plot", out)
    assert r.exit_code == 2
    assert "3 grid axes (supervisor.n1, sampling.c, name)" in r.stderr and "--axes" in r.stderr
    r = invoke("sweep-plot", out, "--axes", "name,sampling.c", "--metric", "max_abs_error")
    assert r.exit_code == 0, r.output
    assert (out / "heatmap_max_abs_error.png").stat().st_size > 5000
    r = invoke("sweep-plot", out, "--axes", "name,nope")
    assert r.exit_code == 2 and "--axes name,nope" in r.stderr
    r = invoke("sweep-plot", out, "--metric", "status")
    assert r.exit_code == 2 and "--metric 'status'" in r.stderr


def test_sweep_plot_of_one_axis_is_a_line(tmp_path):
    out = tmp_path / "o"
    run_sweep(sweep_file(tmp_path, GRID), out)
    r = invoke("sweep-plot", out)
    assert r.exit_code == 0 and (out / "line_ise.png").stat().st_size > 5000


# ------------------------------------------------------------------ the dry run's estimate

@pytest.mark.slow  # a timing: in the slow set's one process, not beside the other workers
@pytest.mark.serial
def test_the_dry_run_estimate_is_within_2x_of_the_real_time(tmp_path):
    """The estimate is timed at one moment and the sweep at another: under the everyday
    set's parallel workers the machine's load between the two is not the sweep's own."""
    import re

    spec = tmp_path / "e.toml"
    spec.write_text('base = "paper-5.2"\nchunk = 4\ndraws = 3\n'
                    '[[grid]]\nfield = "supervisor.n1"\nvalues = [0, 1, 2, 3, 4, 5]\n'
                    '[[grid]]\nfield = "sampling.law"\nvalues = ["law1", "law2", "law4"]\n'
                    '[[grid]]\nfield = "simulation.duration"\nvalues = [0.3, 0.9]\n'
                    '[[random]]\nfield = "faults.noise_q"\ndist = "loguniform"\n'
                    'low = 1e-7\nhigh = 1e-5\n')
    invoke("sweep", spec, "--dry-run")  # the loop loaded (compiled) in this process
    r = invoke("sweep", spec, "--dry-run")
    assert r.exit_code == 0, r.output
    estimate = float(re.search(r"estimated ([0-9.]+) s", r.stdout).group(1))
    t0 = time.perf_counter()
    run_sweep(spec, tmp_path / "o")
    real = time.perf_counter() - t0
    print(f"estimate {estimate:.2f} s, real {real:.2f} s")
    assert 0.5 <= estimate / real <= 2.0, (estimate, real)


def test_a_dry_run_of_long_runs_times_them_cut_short_and_scales(tmp_path):
    """A dry run of 10,000 s runs ran three of them (66 s) to estimate 55 s. Runs of more
    than CALIBRATION_SAMPLES samples are timed cut to that many and scaled up; a sweep
    that sweeps the duration itself is timed as it is."""
    import tomllib

    from adaptarm.sweep import load_spec
    from adaptarm.sweep.calibrate import CALIBRATION_SAMPLES, estimate
    from adaptarm.sweep.chunk import run_chunk

    ran = []

    def task(text, base_toml, ids, *rest):  # (locally with the sweep's stop and slots)
        ran.append(tomllib.loads(base_toml)["simulation"]["duration"])
        return run_chunk(text, base_toml, ids, *rest)

    spec_file = tmp_path / "long.toml"
    spec_file.write_text('base = "paper-5.2"\n[set]\n"simulation.duration" = 10000.0\n'
                         '[[grid]]\nfield = "supervisor.n1"\nvalues = [1, 2]\n')
    spec, text, base = load_spec(spec_file)
    est = estimate(spec, text, base, task=task, budget_s=0.5)
    period = base.sampling.shortest()
    assert ran and all(d <= CALIBRATION_SAMPLES * period * 1.0001 for d in ran), ran
    cut = base.simulation.duration / ran[0]
    assert cut > 50 and est["run_s"] > 0 and est["seconds"] >= est["run_s"]
    ran.clear()
    spec_file.write_text('base = "paper-5.2"\n[[grid]]\nfield = "simulation.duration"\n'
                         'values = [0.01, 0.02]\n')
    spec, text, base = load_spec(spec_file)
    estimate(spec, text, base, task=task, budget_s=0.2)
    assert set(ran) == {base.simulation.duration}  # not cut: the axis sets the duration

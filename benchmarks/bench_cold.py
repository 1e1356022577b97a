"""A newcomer's first minutes: install, first run and reproduce, from nothing.

Usage: ``python benchmarks/bench_cold.py [--keep DIR] [--system-site-packages]``.

In a temporary folder it copies the working tree (without ``.git``, caches and build
outputs), makes a fresh virtual environment, and times, each in its own process:

1. ``pip install .`` of the copy (pip's own download and wheel cache is used, as a
   user's pip would: a second measurement does not download again);
2. ``adaptarm run --scenario paper-5.2 --out ...`` with an empty Numba cache
   (``NUMBA_CACHE_DIR`` pointed at a new empty folder): the first run after install;
3. the same run again on that cache (warm);
4. ``adaptarm reproduce --out ...`` with another empty Numba cache (cold);
5. ``adaptarm reproduce`` again on that cache (warm).

After each step it waits until the background build that step started (if any) has
finished, so that no build runs beside the next step (their lock files go into the
work folder's own ``TMPDIR``).

It prints the wall time of each step, the CPU time its processes used, and the load
average before and after (the figures mean something only on a quiet machine: 2 cores
are easily shared). ``--system-site-packages`` lets the environment see this
interpreter's packages, so step 1 installs adaptarm alone (no dependency is
installed) -- not a newcomer's install, only quicker to try. ``PYTHONPATH`` is
cleared for every step, so the installed package is the one measured.
"""

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SKIP = shutil.ignore_patterns(".git", "__pycache__", "*.egg-info", "build", "dist", "site",
                              ".venv", "out", "adaptarm-results", "sweep-out", ".pytest_cache",
                              ".hypothesis", ".ruff_cache", "*.nc")


def _children_cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def timed(label, cmd, *, env, cwd, rows):
    """Run ``cmd``; append (label, wall s, CPU s) to ``rows``; raise on failure."""
    print(f"-- {label}: {' '.join(str(c) for c in cmd)}", flush=True)
    cpu0, t0 = _children_cpu(), time.perf_counter()
    r = subprocess.run([str(c) for c in cmd], env=env, cwd=cwd, capture_output=True,
                       text=True)
    wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
    if r.returncode != 0:
        sys.exit(f"{label} failed ({r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    rows.append((label, wall, cpu))
    return r


def wait_for_builds(tmp: Path, timeout: float = 900) -> None:
    """Wait until no background build of the loop (a lock file in ``tmp``) is running."""
    end = time.monotonic() + timeout
    while list(tmp.glob("adaptarm-compile-*.lock")):
        if time.monotonic() > end:
            sys.exit("a background build did not finish")
        time.sleep(1)


def run_steps(work: Path, *, system_site: bool) -> list:
    """Copy, install and run in ``work``; returns the timed rows."""
    src, venv = work / "adaptarm", work / "venv"
    shutil.copytree(ROOT, src, ignore=SKIP)
    venv_cmd = [sys.executable, "-m", "venv", str(venv)]
    if system_site:
        venv_cmd.append("--system-site-packages")
    subprocess.run(venv_cmd, check=True)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "NUMBA_CACHE_DIR")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(venv)
    tmp = work / "tmp"  # the background builds' lock files (adaptarm.precompile) go here
    tmp.mkdir()
    env["TMPDIR"] = str(tmp)
    rows = []
    timed("install: pip install .", [venv / "bin" / "python", "-m", "pip", "install",
                                     "--quiet", "."], env=env, cwd=src, rows=rows)
    adaptarm = venv / "bin" / "adaptarm"
    for name, args in (("run paper-5.2", ["run", "--scenario", "paper-5.2", "--out"]),
                       ("reproduce", ["reproduce", "--out"])):
        cache = work / f"numba-cache-{name.split()[0]}"
        cache.mkdir()
        step_env = {**env, "NUMBA_CACHE_DIR": str(cache)}
        for state in ("cold", "warm"):
            out = work / f"{name.split()[0]}-{state}"
            timed(f"{name}, {state} cache", [adaptarm, *args, out], env=step_env, cwd=work,
                  rows=rows)
            wait_for_builds(tmp)  # a background build left running would share the cores
            if name.startswith("run"):
                metrics = json.loads((out / "metrics.json").read_text())
                rows.append((f"  its wall_time_s ({state})", metrics["wall_time_s"], None))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keep", type=Path, help="work in this (new) folder and keep it")
    ap.add_argument("--system-site-packages", action="store_true",
                    help="let the environment see this interpreter's packages")
    args = ap.parse_args()
    load0 = os.getloadavg()
    if args.keep is not None:
        args.keep.mkdir(parents=True, exist_ok=False)
        rows = run_steps(args.keep, system_site=args.system_site_packages)
    else:
        with tempfile.TemporaryDirectory(prefix="adaptarm-cold-") as tmp:
            rows = run_steps(Path(tmp), system_site=args.system_site_packages)
    load1 = os.getloadavg()
    print()
    print(f"{'step':<34} {'wall [s]':>9} {'CPU [s]':>9}")
    for label, wall, cpu in rows:
        print(f"{label:<34} {wall:>9.1f} {'' if cpu is None else f'{cpu:.1f}':>9}")
    print(f"cores: {os.cpu_count()}; load average (1 min) {load0[0]:.2f} before, "
          f"{load1[0]:.2f} after; python {sys.version.split()[0]}"
          + ("; dependencies from the system site-packages" if args.system_site_packages
             else ""))


if __name__ == "__main__":
    main()

import os
import re
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

from adaptarm.config import reference_markdown

ROOT = Path(__file__).resolve().parents[1]


def test_readme_config_reference_is_current():
    text = (ROOT / "README.md").read_text()
    start = text.index("<!-- config-reference:start -->") + len("<!-- config-reference:start -->\n")
    end = text.index("<!-- config-reference:end -->")
    assert text[start:end] == reference_markdown(), (
        "README config reference is stale: run python docs/update_readme.py")


def test_ruff_lint_and_docstrings():
    """numpydoc docstrings and lint rules, enforced (pyproject [tool.ruff])."""
    try:
        import ruff  # noqa: F401
    except ImportError:
        pytest.skip("ruff not installed (pip install '.[test]')")
    r = subprocess.run([sys.executable, "-m", "ruff", "check", "src", "tests", "benchmarks"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_documentation_site_builds_strict(tmp_path):
    """`mkdocs build --strict` (mkdocs.yml): every page in the nav exists, no broken link
    or anchor, and mkdocstrings renders the API pages from the numpydoc docstrings with
    no warning (a documented parameter missing from the signature fails it)."""
    for module in ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python"):
        pytest.importorskip(module, reason="the docs tools are not installed "
                                           "(pip install '.[docs]')")
    site = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir",
                        str(site)], cwd=ROOT, capture_output=True, text=True, timeout=600,
                       env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert r.returncode == 0, r.stdout + r.stderr
    assert "WARNING" not in r.stderr, r.stderr
    running = (site / "api" / "running" / "index.html").read_text()
    for name in ("adaptarm.simulate_batch", "adaptarm.Controller.step", "adaptarm.load_scenario"):
        assert f'id="{name}"' in running, name  # rendered from the docstrings
    assert "Numba" in (site / "design" / "index.html").read_text()


def _files_in(page):
    """The code blocks of a docs page that carry a file name (```lang title="NAME")."""
    text = (ROOT / "docs" / page).read_text()
    return dict(re.findall(r'^```\w+ title="([^"/]+)"\n(.*?)^```', text, flags=re.S | re.M))


def test_the_tutorials_files_load_and_the_loop_tracks(tmp_path, monkeypatch, capsys):
    """The URDF, config and sweep files of the tutorials are valid as printed, and the
    step-API tutorial's loop prints what its page shows: the simulator's own numbers."""
    from adaptarm.cli import load_config
    from adaptarm.sweep import load_spec

    files = {}
    for page in ("tutorials/urdf-arm.md", "tutorials/sweep.md", "tutorials/step-api.md"):
        files.update(_files_in(page))
    assert set(files) == {"arm.urdf", "my.toml", "my_sweep.toml", "my_loop.py", "pair.py",
                          "same.py", "table.py", "which.py"}
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    monkeypatch.chdir(tmp_path)
    cfg = load_config(Path("my.toml"), None, [])
    assert cfg.robot.model == "urdf" and cfg.robot.unknown == ["tool_mass"]
    assert load_spec(tmp_path / "my_sweep.toml")[0].n_runs == 36
    runpy.run_path(str(tmp_path / "my_loop.py"))
    printed = capsys.readouterr().out
    assert printed.strip() in (ROOT / "docs" / "tutorials" / "step-api.md").read_text()
    import numpy as np

    import adaptarm

    sim = adaptarm.simulate(adaptarm.load_scenario("paper-5.2")).metrics
    assert (f"{sim['n_samples']} samples, max tracking error "
            f"{np.rad2deg(sim['max_abs_error']):.4f} deg") in printed
    runpy.run_path(str(tmp_path / "pair.py"))  # Controller and Simulator: simulate()'s
    mine, theirs = capsys.readouterr().out.strip().splitlines()
    assert mine.split(", ") == theirs.removeprefix("simulate(): ").split(", ")

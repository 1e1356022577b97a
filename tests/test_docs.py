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

"""Rewrite the README's configuration reference from the config field docs.

``python docs/update_readme.py`` (tests/test_docs.py fails when it is stale).
"""

from pathlib import Path

from adaptarm.config import reference_markdown

START, END = "<!-- config-reference:start -->\n", "<!-- config-reference:end -->"

readme = Path(__file__).resolve().parents[1] / "README.md"
text = readme.read_text()
head, rest = text.split(START)
_, tail = rest.split(END)
readme.write_text(head + START + reference_markdown() + END + tail)
print(f"updated {readme}")

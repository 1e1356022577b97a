"""MkDocs hook (mkdocs.yml ``hooks``): Sphinx roles in the docstrings, as links.

The package's numpydoc docstrings cross-reference with Sphinx roles
(``:func:`adaptarm.simulate```, ``:class:`~adaptarm.config.Config```), which Markdown
renders as the role's name followed by inline code. This turns each into an optional
mkdocs-autorefs reference: a link where the object has a page in the API reference,
plain code (and no warning) where it has none, e.g. a private helper. ``~`` keeps the
last name only, as in Sphinx. A paragraph ending in RST's ``::`` before a code block
ends in ``:``.

A page's ``<!-- config-reference -->`` becomes the table of every config field
(defaults, meaning, allowed ranges) that :func:`adaptarm.config.reference_markdown`
builds from the field descriptions, the same table as the README's.
"""

import re
import sys
from pathlib import Path

_ROLE = re.compile(r":(?:py:)?(?:func|class|mod|meth|attr|data|exc|obj|const):"
                   r"<code>(~?)([\w.]+)(\(\))?</code>")
_LITERAL = re.compile(r"::</p>(\s*<div class=\"(?:highlight|language-)[^\"]*\"|\s*<pre)")


def _link(match: re.Match) -> str:
    short, name, call = match.group(1), match.group(2), match.group(3) or ""
    title = name.rsplit(".", 1)[-1] if short else name
    return (f'<autoref identifier="{name}" optional><code>{title}{call}</code>'
            f"</autoref>")


def on_page_markdown(markdown, config, **kwargs):
    """Insert the config reference where a page asks for it."""
    marker = "<!-- config-reference -->"
    if marker not in markdown:
        return markdown
    src = str(Path(config.config_file_path).parent / "src")
    if src not in sys.path:
        sys.path.insert(0, src)
    from adaptarm.config import reference_markdown

    return markdown.replace(marker, reference_markdown())


def on_page_content(html, **kwargs):
    """Rewrite the roles and the ``::`` endings of one page's HTML."""
    return _LITERAL.sub(r":</p>\1", _ROLE.sub(_link, html))

"""``python -m adaptarm``: the command line."""

from adaptarm.cli import app

app(prog_name="adaptarm")

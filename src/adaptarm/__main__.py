"""``python -m adaptarm``: the command line."""

from adaptarm.cli import main

main()

"""``adaptarm explore``: the controller live in the browser (a local Panel server)."""

from __future__ import annotations

import gc
import socket
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer

from adaptarm.cli.common import ConfigArg, SetOption, load_config
from adaptarm.cli.output import fail, say


def _port_problem(port: int) -> str | None:
    """Why ``port`` cannot be listened on at localhost (None: it can)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind(("localhost", port))
        except OSError as exc:
            return f"--port {port}: cannot listen there ({exc.strerror or exc})"
    return None


def _out_problem(out: Path) -> str | None:
    """Why the save buttons could not write into ``out``, or None (checked at start)."""
    import os

    if out.exists() and not out.is_dir():
        return f"--out {out}: not a folder; allowed: a folder, new or existing"
    here = out
    while not here.exists():
        here = here.parent
    if not os.access(here, os.W_OK | os.X_OK):
        return f"--out {out}: {here} is not writable; allowed: a folder you can write into"
    return None


@contextmanager
def _long_lived():
    """Make the objects made inside live as long as the process, out of the collector's way.

    They are the server's imports (Panel, Bokeh, Numba's compiler context): no
    collection runs while they are made, and none scans them after
    (:func:`gc.freeze`). The start-up's full collections took about 0.3 s of its 2 s
    before the server listens (``benchmarks/bench_explore_startup.py``).
    """
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        gc.enable()


def explore(
    config: ConfigArg = None,
    scenario: Annotated[str | None, typer.Option(
        "--scenario", "-s", help="Built-in scenario (instead of CONFIG).")] = None,
    set_: SetOption = None,
    port: Annotated[int, typer.Option(min=1, max=65535, help="Port of the page "
                                      "(http://localhost:PORT/).")] = 5006,
    no_browser: Annotated[bool, typer.Option(
        "--no-browser", help="Do not open a browser; only print the address.")] = False,
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder the page's 'save "
                                      "config' and 'save figures' write into.")] = Path(
        "explore"),
) -> None:
    """Change the controller's settings in the browser and see the run follow, live.

    Starts a local web page (Panel, on Bokeh; served offline from the installed
    packages) with a control for each setting that matters, the plots, the metrics and
    a drawing of the arm, rerun on every change. Ctrl-C stops it (exit status 0).
    """
    with _long_lived():
        try:
            cfg = load_config(config, scenario, set_ or [])
        except ValueError as exc:
            fail(exc)
        problem = _port_problem(port) or _out_problem(out)
        if problem:
            fail([problem])
        try:
            import panel  # noqa: F401
        except ImportError:
            fail(["adaptarm explore needs Panel: pip install 'adaptarm[explore]'"])
        from adaptarm.explore.serve import make_server

        server = make_server(cfg, port=port, out=out, show=not no_browser)
    server.start()
    say(f"adaptarm explore: {cfg.name} at http://localhost:{port}/ (Ctrl-C stops it)")
    try:
        server.io_loop.start()
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    say("stopped", stderr=True)


def register(app: typer.Typer) -> None:
    """Add ``explore`` to ``app``."""
    app.command()(explore)

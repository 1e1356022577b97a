"""The ``adaptarm`` command line.

Commands: reproduce, run, laws, animate, sweep, sweep-plot, explore, scenarios, config show,
config params; ``adaptarm --version``.

Exit status: 0 success; 2 invalid input (one line per problem naming the field, option
or path; no traceback), or the system refused a write (a full disk, a read-only
folder, no permission: one line naming the file, the reason and what was kept; what
was written before is untouched), or standard output refused the report (closed,
full, a reader gone: one line on standard error; the work and its files are done);
3 the run stopped early (diverged), its record still written; 4 a sweep finished but
some of its chunks failed (their rows in metrics.parquet say why; rerun the same
command to retry them); 130 interrupted (Ctrl-C). A closed or full standard error
changes nothing but what is said (nothing).

Layout: one module per command group, each with ``register(app)``; a new group is one
more name in :data:`COMMAND_MODULES`. Everything a command prints goes through
:mod:`adaptarm.cli.output` (literal text, no markup, no terminal escapes), and every
output path is checked before the work by :mod:`adaptarm.fileio`; every output folder
is held by one command at a time (:mod:`adaptarm.ownership`).
"""

from __future__ import annotations

import sys
from contextlib import contextmanager, suppress
from importlib import import_module
from typing import Annotated

import click
import typer
from typer.core import TyperGroup

from adaptarm.cli.common import DEFAULT_SCENARIO, load_config, parse_assignment

__all__ = ["COMMAND_MODULES", "DEFAULT_SCENARIO", "app", "load_config", "main",
           "parse_assignment"]

#: Modules of ``adaptarm.cli`` that add commands, in the order ``--help`` lists them.
COMMAND_MODULES = ("reproduce", "run", "sweep", "tune", "excite", "explore", "info")


@contextmanager
def _literal_errors():
    """Click's own usage errors quote user text: escape it as our messages are."""
    try:
        yield
    except click.ClickException as exc:
        from adaptarm.cli.output import visible

        exc.message = visible(exc.message, one_line=True)
        if isinstance(exc, click.NoSuchOption) and exc.possibilities:
            exc.possibilities = [visible(p, one_line=True) for p in exc.possibilities]
        raise


class _Group(TyperGroup):
    """The command group, with every usage error printed literally (one line)."""

    def make_context(self, *args, **kwargs):  # noqa: D102 - click's
        with _literal_errors():
            return super().make_context(*args, **kwargs)

    def invoke(self, ctx):  # noqa: D102 - click's
        with _literal_errors():
            return super().invoke(ctx)

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        """Click's ``main`` with the standard streams guarded (:mod:`adaptarm.cli.streams`).

        A closed, full or broken standard stream never crashes a command, and an
        ``OSError`` no command caught (the last line of defence) is one error line.
        """
        from adaptarm.cli.streams import guarded, settle

        with guarded() as pair:
            try:
                result = super().main(args, prog_name, complete_var, standalone_mode,
                                      **extra)
                if not standalone_mode:
                    return result
                code = 0
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None
                                                                   else 1)
            except OSError as exc:
                code = _unexpected(exc)
            code = settle(pair, code)
        sys.exit(code)


def _unexpected(exc: OSError) -> int:
    """One line for an ``OSError`` that reached the command group; exit status 2."""
    from adaptarm.cli.output import say
    from adaptarm.fileio import describe

    where = f"{exc.filename}: " if exc.filename else ""
    say(("error: ", "bold red"), f"{where}{describe(exc)} (the work stopped there; the "
        "files written before are kept)", stderr=True)
    return 2


app = typer.Typer(cls=_Group, add_completion=False, no_args_is_help=True,
                  rich_markup_mode=None,
                  pretty_exceptions_show_locals=False,
                  help="Adaptive computed-torque control with on-line supervision "
                       "(De la Sen & Almansa, 2002).")


def _version(value: bool) -> None:
    if value:
        import adaptarm

        typer.echo(f"adaptarm {adaptarm.__version__}")
        raise typer.Exit()


@app.callback()
def _main(version: Annotated[bool, typer.Option(
        "--version", callback=_version, is_eager=True,
        help="Print the version and exit.")] = False) -> None:
    """Adaptive computed-torque control with on-line supervision (De la Sen & Almansa)."""
    from adaptarm.cli.output import route_notes

    route_notes()


for _name in COMMAND_MODULES:
    import_module(f"adaptarm.cli.{_name}").register(app)


def main() -> None:
    """The ``adaptarm`` command: the console script and ``python -m adaptarm``.

    Once the command is done and the process's exit hooks have run (:func:`_end`), the
    process ends at once. The interpreter's own teardown frees every module, Numba's
    and LLVM's machine code among them, and shows nothing to the user; it cost 0.2 s
    after the imports alone and 1.2 s after a warm ``adaptarm run``
    (``benchmarks/bench_cli_run.py``). In-process callers (``CliRunner``, a notebook)
    call :data:`app` and keep their interpreter.

    The objects its imports made (modules, classes, functions: about 300,000 with the
    compiled core's) are moved out of the garbage collector's reach first
    (:func:`gc.freeze`): they live as long as the process, and each full collection
    scanned them all (about 0.1 s each, three or four in a start-up).
    """
    import gc

    gc.freeze()
    try:
        app(prog_name="adaptarm")
        code = 0
    except SystemExit as exc:
        code = exc.code
    _end(code)


def _end(code) -> None:
    """Exit with ``code`` after what the interpreter's exit would run, without its teardown.

    What runs, in the interpreter's order: the threads' exit hooks (an executor's
    workers told to stop) and the join of every non-daemon thread; the ``atexit``
    handlers (``weakref.finalize`` callbacks among them, logging's flush); the flush
    of the standard streams (a closed or broken one ignored, as the command's guard
    does). Then ``os._exit``. Where the interpreter has not those hooks (not CPython),
    the usual ``sys.exit``.
    """
    import atexit
    import os
    import threading

    shutdown = getattr(threading, "_shutdown", None)
    exit_hooks = getattr(atexit, "_run_exitfuncs", None)
    if shutdown is None or exit_hooks is None:
        sys.exit(code)
    if not isinstance(code, int):  # as the interpreter treats SystemExit's argument
        if code is not None:
            with suppress(OSError, ValueError):
                print(code, file=sys.stderr)
        code = 0 if code is None else 1
    shutdown()
    exit_hooks()
    for stream in (sys.stdout, sys.stderr):
        with suppress(OSError, ValueError, AttributeError):
            stream.flush()
    os._exit(code & 0xFF)

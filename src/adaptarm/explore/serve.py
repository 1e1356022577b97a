"""Serving the explorer: a local Panel (Bokeh) server, offline, stopped by Ctrl-C.

Bokeh's and Panel's JavaScript and CSS are served by the server itself from the
installed packages (``/static/...``: Bokeh's "server" resources, Panel's bundled
extension files), never from a CDN, so the page works with no network; the browser
test checks that the page asks for nothing off this server.
"""

from __future__ import annotations

import os

__all__ = ["make_server", "warm"]


def warm(cfg) -> None:
    """Run ``cfg`` once, so that the compiled loop is loaded before the first page."""
    from adaptarm import simulate

    simulate(cfg)


def make_server(cfg, *, port: int, out, address: str = "localhost", show: bool = False):
    """A started-not-yet Bokeh server of the explorer page for ``cfg`` on ``port``.

    Returns
    -------
    bokeh.server.server.Server
        Call ``.start()`` and run ``.io_loop.start()``; ``.stop()`` to end.
    """
    os.environ.setdefault("BOKEH_RESOURCES", "server")
    import panel as pn

    from adaptarm.explore.page import Explorer

    pn.config.inline = False  # "server" resources: the files of the installed packages
    pn.extension(design="native", notifications=False)

    def page():
        ex = Explorer(cfg, out)
        pn.state.on_session_destroyed(lambda _ctx: ex.close())
        return ex.layout

    return pn.serve({"/": page}, port=port, address=address, show=show, start=False,
                    threaded=False, title=f"adaptarm explore: {cfg.name}",
                    websocket_origin=[f"localhost:{port}", f"127.0.0.1:{port}"],
                    verbose=False)

"""Serving the explorer: a local Panel (Bokeh) server, offline, stopped by Ctrl-C.

Bokeh's and Panel's JavaScript and CSS are served by the server itself from the
installed packages (``/static/...``: Bokeh's "server" resources, Panel's bundled
extension files), never from a CDN, so the page works with no network; the browser
test checks that the page asks for nothing off this server.
"""

from __future__ import annotations

import os
import threading

__all__ = ["make_server"]


def make_server(cfg, *, port: int, out, address: str = "localhost", show: bool = False):
    """A started-not-yet Bokeh server of the explorer page for ``cfg`` on ``port``.

    The first visitor's page is built ahead, on a thread started with the server: its
    widgets, its figures and its first run (which loads the compiled loop) are under
    way while the browser asks for the page and loads its scripts. Later visitors'
    pages are built when they ask.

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
    ahead = _Ahead(lambda: Explorer(cfg, out))

    def page():
        ex = ahead.take() or Explorer(cfg, out)
        ex.attach(pn.state.curdoc)
        pn.state.on_session_destroyed(lambda _ctx: ex.close())
        return ex.layout

    server = pn.serve({"/": page}, port=port, address=address, show=show, start=False,
                      threaded=False, title=f"adaptarm explore: {cfg.name}",
                      websocket_origin=[f"localhost:{port}", f"127.0.0.1:{port}"],
                      verbose=False)
    ahead.start()
    return server


class _Ahead:
    """One page built on a thread of its own, for the first session that takes it."""

    def __init__(self, build):
        self._build, self._page, self._error = build, None, None
        self._thread = threading.Thread(target=self._run, name="adaptarm-explore-ahead",
                                        daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _run(self) -> None:
        try:
            self._page = self._build()
        except Exception as exc:  # noqa: BLE001 - raised again by take()
            self._error = exc

    def take(self):
        """The page built ahead, once (None after); its build's exception, raised."""
        self._thread.join()
        page, self._page = self._page, None
        error, self._error = self._error, None
        if error is not None:
            raise error
        return page

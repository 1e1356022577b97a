"""Serving the explorer: a local Panel (Bokeh) server, offline, stopped by Ctrl-C.

Bokeh's and Panel's JavaScript and CSS are served by the server itself from the
installed packages (``/static/...``: Bokeh's "server" resources, Panel's bundled
extension files), never from a CDN, so the page works with no network; the browser
test checks that the page asks for nothing off this server.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

__all__ = ["make_server"]


def make_server(cfg, *, port: int, out, address: str = "localhost", show: bool = False):
    """A started-not-yet Bokeh server of the explorer page for ``cfg`` on ``port``.

    The first visitor's page is built ahead, on a thread started with the server: its
    widgets and its figures, then its first run (which loads the compiled loop), are
    under way while the browser asks for the page and loads its scripts. Later
    visitors' pages are built when they ask.

    Returns
    -------
    bokeh.server.server.Server
        Call ``.start()`` and run ``.io_loop.start()``; ``.stop()`` to end.
    """
    os.environ.setdefault("BOKEH_RESOURCES", "server")
    # Bokeh checks each session's new document for mistakes of the page's making (0.1 s
    # of a start-up); the page's own documents are checked by its tests instead
    # (test_the_pages_documents_pass_bokehs_checks)
    os.environ.setdefault("BOKEH_VALIDATE_DOC", "false")
    import panel as pn

    from adaptarm.explore.page import Explorer

    pn.config.inline = False  # "server" resources: the files of the installed packages
    pn.extension(design="native", notifications=False)
    ahead = []  # the first visitor's page, as a Future (its build's exception raised)

    def page():  # on the server's thread only
        ex = ahead.pop().result() if ahead else Explorer(cfg, out)
        ex.attach(pn.state.curdoc)
        pn.state.on_session_destroyed(lambda _ctx: ex.close())
        return ex.layout

    server = pn.serve({"/": page}, port=port, address=address, show=show, start=False,
                      threaded=False, title=f"adaptarm explore: {cfg.name}",
                      websocket_origin=[f"localhost:{port}", f"127.0.0.1:{port}"],
                      verbose=False)
    pool = ThreadPoolExecutor(1, thread_name_prefix="adaptarm-explore-ahead")
    ahead.append(pool.submit(Explorer, cfg, out))  # the widgets and figures; the first
    pool.shutdown(wait=False)                      # run goes on the page's own worker
    return server
